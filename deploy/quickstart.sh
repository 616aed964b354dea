#!/usr/bin/env bash
# quickstart.sh: install packages, build into build/ (MAGFILT_BUILD_DIR overrides), start
# its own magfiltd on 127.0.0.1:50151 with its own database (MAGFILT_SERVER overrides the
# address) unless that one already answers, submit scenes/quickstart.json, stream its
# progress, print the result and how to stop the daemon.
set -euo pipefail
cd "$(dirname "$0")/.."
source deploy/common.sh

install_packages
BUILD=${MAGFILT_BUILD_DIR:-build}
configure_and_build "$BUILD"

# its own port and database, so it never submits to (or mixes data with) another daemon
SERVER=${MAGFILT_SERVER:-127.0.0.1:50151}
DATA_DIR=${XDG_DATA_HOME:-$HOME/.local/share}/magfilt
DB=$DATA_DIR/quickstart.db
LOG=$DATA_DIR/quickstart-magfiltd.log
PIDFILE=$DATA_DIR/quickstart-magfiltd.pid
MF=("$BUILD"/bin/magfilt --server "$SERVER")

if "${MF[@]}" --timeout 2 list >/dev/null 2>&1; then
  echo "== magfiltd: already answering on $SERVER (pid $(cat "$PIDFILE" 2>/dev/null || echo unknown))"
else
  mkdir -p "$DATA_DIR"
  echo "== magfiltd: starting on $SERVER (database $DB, log $LOG)"
  nohup "$BUILD"/bin/magfiltd --listen "$SERVER" --db "$DB" >>"$LOG" 2>&1 </dev/null &
  echo $! >"$PIDFILE"
  for _ in $(seq 1 50); do
    "${MF[@]}" --timeout 1 list >/dev/null 2>&1 && break
    sleep 0.2
  done
  "${MF[@]}" --timeout 2 list >/dev/null || { echo "magfiltd did not start; see $LOG" >&2; exit 1; }
fi

echo "== submitting scenes/quickstart.json (progress below)"
rc=0
id=$("${MF[@]}" submit scenes/quickstart.json --name quickstart --watch) || rc=$?
[[ -n "$id" ]] || exit "${rc:-1}"
echo
echo "== result of job $id"
"${MF[@]}" show "$id"
echo
echo "== the daemon keeps running: $BUILD/bin/magfilt --server $SERVER list"
echo "   stop it with: kill \$(cat $PIDFILE)   (its jobs and results stay in $DB)"
exit "$rc"
