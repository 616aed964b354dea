#!/usr/bin/env bash
# cli_exit_codes.sh BIN SCENE: the real magfilt binary's exit codes and one-line errors.
BIN=$1
SCENE=$2
source "$(dirname "$0")/e2e_lib.sh"

start_daemon 127.0.0.1:0 "$WORK/daemon.log"
expect_rc 0 mf list
expect_rc 0 mf list --json
expect_rc 2 mf submit "$SCENE" --set particles.diameter_m=-1e-5
grep -q "particles.diameter_m: must be" "$WORK/err.txt" || fail "no field path in: $(cat "$WORK/err.txt")"
[[ $(wc -l <"$WORK/err.txt") -eq 1 ]] || fail "error is not one line"
expect_rc 2 mf submit "$SCENE" --set particles.no_such_field=1
expect_rc 2 mf submit "$SCENE" --set missing_equals_sign
expect_rc 2 mf submit "$WORK/no-such-file.json"
expect_rc 2 mf list --state SLEEPING
expect_rc 2 mf frobnicate
expect_rc 3 mf show 0123456789abcdef
expect_rc 3 mf watch 0123456789abcdef
expect_rc 3 mf cancel 0123456789abcdef
expect_rc 3 mf delete 0123456789abcdef

# a second daemon on the same port refuses to start, with a reason.
rc=0
"$BIN/magfiltd" --listen "$SERVER" --db "$WORK/other.db" >"$WORK/busy.log" 2>&1 || rc=$?
[[ $rc -eq 1 ]] || fail "magfiltd on a busy port exited $rc, expected 1"
grep -q "cannot listen on $SERVER" "$WORK/busy.log" || fail "no reason in: $(cat "$WORK/busy.log")"

# a job runs to the end; submit --watch keeps stdout for the id alone.
expect_rc 0 mf submit "$SCENE" --watch --set stop.end_time_s=0.005
id=$(cat "$WORK/out.txt")
[[ "$id" =~ ^[0-9a-f]{16}$ ]] || fail "submit --watch stdout is '$id', not the id alone"
expect_rc 0 mf show "$id" --json
grep -q '"state": "SUCCEEDED"' "$WORK/out.txt" || fail "show --json: $(head -5 "$WORK/out.txt")"
# provenance: the three binaries report one build, and the job records the build that ran it
v=$("$BIN/magfilt" --version)
[[ "$v" =~ ^[0-9]+\.[0-9]+\.[0-9]+\+g([0-9a-f]{12}|unknown)(\.dirty)?$ ]] || fail "magfilt --version printed '$v'"
[[ $("$BIN/magfiltd" --version) == "$v" ]] || fail "magfiltd --version differs from magfilt's '$v'"
[[ $("$BIN/magfilt-sim" --version) == "$v" ]] || fail "magfilt-sim --version differs from magfilt's '$v'"
expect_rc 0 mf show "$id"
grep -qF "code version: $v" "$WORK/out.txt" || fail "show lacks 'code version: $v': $(grep code "$WORK/out.txt")"
expect_rc 0 mf list --state succeeded
grep -q "$id" "$WORK/out.txt" || fail "list --state succeeded lacks $id"
expect_rc 0 env MAGFILT_SERVER="$SERVER" "$BIN/magfilt" show "$id"
expect_rc 0 mf delete "$id"
expect_rc 3 mf show "$id"

# bad global options: exit 2 with one line naming the option (no dial to port 0, no
# 309-digit deadline)
expect_rc 2 "$BIN/magfilt" --server "$SERVER" --timeout 0 list
grep -q -- "--timeout" "$WORK/err.txt" || fail "--timeout 0: $(cat "$WORK/err.txt")"
expect_rc 2 "$BIN/magfilt" --server 127.0.0.1 list
grep -q -- "--server: must be HOST:PORT" "$WORK/err.txt" || fail "--server without port: $(cat "$WORK/err.txt")"
[[ $(wc -l <"$WORK/err.txt") -eq 1 ]] || fail "--server error is not one line"
expect_rc 2 "$BIN/magfilt" --server 127.0.0.1:70000 list
# magfilt-sim: an unwritable --out is bad input, found before the run, in one line
expect_rc 2 "$BIN/magfilt-sim" "$SCENE" --out /proc/magfilt-forbidden/run
grep -q -- "--out /proc/magfilt-forbidden/run: cannot write there" "$WORK/err.txt" ||
  fail "unwritable --out: $(cat "$WORK/err.txt")"
[[ $(wc -l <"$WORK/err.txt") -eq 1 ]] || fail "unwritable --out error is not one line"
# --explain ends with a newline
expect_rc 0 "$BIN/magfilt-sim" "$SCENE" --explain
[[ -s "$WORK/out.txt" && -z $(tail -c1 "$WORK/out.txt") ]] || fail "--explain output does not end with a newline"

# a job that ends CANCELLED (or FAILED): watch and submit --watch exit 4
long=$(mf submit "$SCENE" --set stop.end_time_s=100)
expect_rc 0 mf cancel "$long"
expect_rc 4 mf watch "$long"
grep -q "CANCELLED" "$WORK/err.txt" || fail "watch of a cancelled job: $(cat "$WORK/err.txt")"
expect_rc 4 mf submit "$SCENE" --watch --set numerics.dt_s=1e-3 --set numerics.allow_unstable=true

# nobody listening: 5, and every call has a deadline.
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID" || fail "magfiltd did not exit 0 on SIGTERM"
expect_rc 5 "$BIN/magfilt" --server "$SERVER" --timeout 2 show 0123456789abcdef
echo "ok: exit codes"
