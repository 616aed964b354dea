#!/usr/bin/env bash
# shutdown_sigterm.sh BIN SCENE: SIGTERM while a job runs and a watcher follows it: the
# real magfiltd stops within 10 s, the watch stream ends with UNAVAILABLE and a
# "reconnect" message (the watcher keeps reconnecting), the job writes a checkpoint and
# goes back to QUEUED, after a restart on the same database it goes on from that
# checkpoint (step > 0; the only one, at the default 60 s interval), and the watcher
# sees it finish with every sample once.
BIN=$1
SCENE=$2
source "$(dirname "$0")/e2e_lib.sh"

start_daemon 127.0.0.1:0 "$WORK/daemon1.log"
id=$(mf submit "$SCENE" --name e2e-sigterm --set stop.end_time_s=1.0)
mf watch "$id" --reconnect 60 >"$WORK/watch.out" 2>"$WORK/watch.log" &
WATCH_PID=$!
for _ in $(seq 1 200); do
  [[ $(json_latest_seq "$id") -ge 3 ]] && break
  sleep 0.05
done
[[ $(json_state "$id") == RUNNING ]] || fail "job is $(json_state "$id"), expected RUNNING"

t0=$(date +%s.%N)
kill -TERM "$DAEMON_PID"
rc=0
wait "$DAEMON_PID" || rc=$?
t1=$(date +%s.%N)
took=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
echo "magfiltd stopped $took s after SIGTERM (exit $rc)"
[[ $rc -eq 0 ]] || fail "magfiltd exited $rc after SIGTERM"
awk -v t="$took" 'BEGIN { exit !(t < 10) }' || fail "magfiltd took $took s to stop (limit 10 s)"
grep -q "received SIGTERM" "$WORK/daemon1.log" || fail "no SIGTERM line"
grep -q "stopped in" "$WORK/daemon1.log" || fail "no 'stopped in' line"
grep -q "$id: .*re-queued" "$WORK/daemon1.log" || fail "the running job was not re-queued"
grep -q "$id: checkpoint at step [1-9][0-9]* .*before shutdown" "$WORK/daemon1.log" ||
  fail "no checkpoint of the running job at shutdown"

sleep 0.5
kill -0 "$WATCH_PID" 2>/dev/null || fail "watch exited instead of reconnecting: $(cat "$WORK/watch.log")"
grep -q "stream lost (magfiltd is shutting down; reconnect" "$WORK/watch.log" ||
  fail "watch did not get the reconnect message: $(cat "$WORK/watch.log")"

start_daemon "127.0.0.1:$PORT" "$WORK/daemon2.log"
rc=0
wait "$WATCH_PID" || rc=$?
[[ $rc -eq 0 ]] || fail "watch exited $rc after the restart: $(tail -3 "$WORK/watch.log")"
[[ $(json_state "$id") == SUCCEEDED ]] || fail "job is $(json_state "$id") after the restart"
grep -q "$id: resumed from its checkpoint at step [1-9]" "$WORK/daemon2.log" ||
  fail "the job did not go on from its shutdown checkpoint: $(grep "$id" "$WORK/daemon2.log")"
mf show "$id" | grep -q "^resumed: *from t = .* s, step [1-9]" || fail "show does not say where the job resumed"
sed -n 's/^#\([0-9]*\) .*/\1/p' "$WORK/watch.out" >"$WORK/watch.seq"
n=$(wc -l <"$WORK/watch.seq")
seq 1 "$n" | cmp -s - "$WORK/watch.seq" || fail "watch samples are not 1..$n"
echo "ok: SIGTERM stop in $took s; job $id resumed ($(mf show "$id" | sed -n 's/^resumed: *//p')) and SUCCEEDED ($n samples)"
