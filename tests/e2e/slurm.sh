#!/usr/bin/env bash
# slurm.sh BIN SCENE DEPLOY: magfiltd --executor slurm on the single-node cluster of
# deploy/slurm-local.sh (started here when it is not running; a cluster that cannot
# start fails the test with the reason). The real CLI submits 4 jobs, two of them a study
# that Slurm runs as one job array; watch streams samples while squeue lists the job;
# cancel reaches Slurm as scancel; kill -9 of the daemon while jobs run, a restart, and
# every job finishes with samples identical to magfilt-sim run here on the same scene;
# a job cancelled from outside (scancel) ends FAILED with Slurm's reason.
BIN=$1
SCENE=$2
DEPLOY=$3
source "$(dirname "$0")/e2e_lib.sh"

started_cluster=0
if ! scontrol ping 2>/dev/null | grep -q "is UP"; then
  bash "$DEPLOY/slurm-local.sh" start >"$WORK/slurm-local.log" 2>&1 ||
    fail "the single-node Slurm cluster did not start (deploy/slurm-local.sh start): $(tail -20 "$WORK/slurm-local.log")"
  started_cluster=1
fi
stop_cluster() { [[ $started_cluster -eq 1 ]] && bash "$DEPLOY/slurm-local.sh" stop >/dev/null 2>&1 || true; }
trap 'stop_cluster; cleanup' EXIT

SLURM_DIR="$WORK/slurm"
start_daemon 127.0.0.1:0 "$WORK/daemon1.log" --executor slurm --slurm-workdir "$SLURM_DIR" \
  --slurm-poll-s 0.3 --slurm-array-throttle 2 --slurm-time-min 5

slurm_id() { mf show "$1" --json | sed -n 's/^ *"slurm_job_id": "\([0-9_]*\)".*/\1/p' | head -1; }
# wait_state ID STATE SECONDS
wait_state() {
  for _ in $(seq 1 $(($3 * 10))); do
    [[ $(json_state "$1") == "$2" ]] && return 0
    sleep 0.1
  done
  fail "job $1 is $(json_state "$1"), not $2 after $3 s"
}

a=$(mf submit "$SCENE" --set stop.end_time_s=5 --name long)
c=$(mf submit "$SCENE" --set stop.end_time_s=100 --name to-cancel)
study=$(mf sweep "$SCENE" --set particles.seed=7,8 --name seeds)
[[ "$study" =~ ^[0-9a-f]{16}$ ]] || fail "sweep printed '$study', not a study id"
mf list --study "$study" >"$WORK/study.txt"
mapfile -t sj < <(tail -n +2 "$WORK/study.txt" | awk '{print $1}' | tac)
[[ ${#sj[@]} -eq 2 ]] || fail "the study has ${#sj[@]} jobs, not 2: $(cat "$WORK/study.txt")"
grep -q "study $study: sbatch --array (2 tasks)" "$WORK/daemon1.log" ||
  fail "the study was not one sbatch --array"
s0=$(slurm_id "${sj[0]}")
s1=$(slurm_id "${sj[1]}")
[[ "$s0" =~ ^[0-9]+_0$ && "$s1" == "${s0%_0}_1" ]] || fail "study tasks are '$s0' and '$s1', not one array"

# watch streams while Slurm runs the job, and squeue lists it.
mf watch "$a" --reconnect 60 >"$WORK/watch.out" 2>"$WORK/watch.log" &
WATCH_PID=$!
for _ in $(seq 1 300); do
  [[ -s "$WORK/watch.out" && $(wc -l <"$WORK/watch.out") -ge 3 ]] && break
  sleep 0.1
done
[[ $(wc -l <"$WORK/watch.out") -ge 3 ]] || fail "watch streamed no samples: $(cat "$WORK/watch.log")"
sa=$(slurm_id "$a")
squeue -h -o '%i %T' | grep -q "^$sa RUNNING" || fail "squeue does not list job $sa as RUNNING: $(squeue)"
echo "watch streams job $a while squeue lists Slurm job $sa RUNNING"

# cancel: magfilt cancel -> scancel -> CANCELLED.
wait_state "$c" RUNNING 60
sc=$(slurm_id "$c")
mf cancel "$c" >/dev/null || fail "cancel failed"
wait_state "$c" CANCELLED 30
grep -q "job $c: scancel $sc" "$WORK/daemon1.log" || fail "no scancel $sc in the daemon's log"
scontrol -o show job "$sc" | grep -q "JobState=CANCELLED" || fail "Slurm does not have $sc CANCELLED"
echo "cancel of $c reached Slurm as scancel $sc"

# kill -9 while the jobs run; Slurm goes on; a restart re-attaches.
wait_state "${sj[0]}" RUNNING 60
[[ $(json_state "$a") == RUNNING ]] || fail "job $a is $(json_state "$a") before the kill"
kill -9 "$DAEMON_PID"
wait "$DAEMON_PID" 2>/dev/null || true
echo "killed magfiltd while $a and ${sj[0]} run"
# the same scenes here, for the comparison (meanwhile Slurm runs on without a daemon).
"$BIN/magfilt-sim" "$SCENE" --set stop.end_time_s=5 --out "$WORK/local-a" 2>/dev/null ||
  fail "local magfilt-sim failed"
# the first study task ends while no daemon runs: the restart imports it from its directory.
for _ in $(seq 1 600); do
  squeue -h -j "$s0" 2>/dev/null | grep -q . || break
  sleep 0.1
done
squeue -h -j "$s0" 2>/dev/null | grep -q . && fail "Slurm job $s0 still runs after 60 s"
start_daemon "127.0.0.1:$PORT" "$WORK/daemon2.log" --executor slurm --slurm-workdir "$SLURM_DIR" \
  --slurm-poll-s 0.3 --slurm-array-throttle 2 --slurm-time-min 5
grep -q "re-attached to Slurm job" "$WORK/daemon2.log" || fail "the restarted daemon did not re-attach"
if grep -q "sbatch" "$WORK/daemon2.log"; then fail "the restarted daemon submitted again"; fi

wait_state "${sj[0]}" SUCCEEDED 30
grep -q "job ${sj[0]}: re-attached to Slurm job $s0" "$WORK/daemon2.log" ||
  fail "${sj[0]} was not re-attached"
echo "job ${sj[0]} ended while the daemon was down; imported after the restart"

# a job that fails inside Slurm: scancel from outside magfilt.
f=$(mf submit "$SCENE" --set stop.end_time_s=100 --name outside-cancel)
wait_state "$f" RUNNING 90
scancel "$(slurm_id "$f")"
wait_state "$f" FAILED 30
mf show "$f" | grep -q "error: .*CANCELLED.*cancelled outside magfilt" ||
  fail "the failed job does not say why: $(mf show "$f" | grep error)"
echo "outside scancel: $(mf show "$f" | sed -n 's/^error: *//p')"

rc=0
wait "$WATCH_PID" || rc=$?
[[ $rc -eq 0 ]] || fail "watch exited $rc: $(tail -3 "$WORK/watch.log")"
for j in "$a" "${sj[@]}"; do wait_state "$j" SUCCEEDED 120; done

# samples identical to magfilt-sim's here (the core is deterministic), none twice.
mf samples "$a" --csv >"$WORK/a.csv"
cmp -s "$WORK/a.csv" "$WORK/local-a/samples.csv" || fail "job $a's samples differ from a local run"
sed -n 's/^#\([0-9]*\) .*/\1/p' "$WORK/watch.out" >"$WORK/watch.seq"
seq 1 "$(wc -l <"$WORK/watch.seq")" | cmp -s - "$WORK/watch.seq" || fail "watch saw gaps or repeats"
[[ $(wc -l <"$WORK/watch.seq") -eq $(($(wc -l <"$WORK/a.csv") - 1)) ]] || fail "watch missed samples"
i=0
for seed in 7 8; do
  "$BIN/magfilt-sim" "$SCENE" --set particles.seed=$seed --out "$WORK/local-$seed" 2>/dev/null
  mf samples "${sj[$i]}" --csv >"$WORK/s$seed.csv"
  cmp -s "$WORK/s$seed.csv" "$WORK/local-$seed/samples.csv" ||
    fail "study job ${sj[$i]} (seed $seed) differs from a local run"
  i=$((i + 1))
done
mf show "$a" | grep -q "runs on: *slurm, Slurm job $sa, on " || fail "show does not say where $a ran"

# magfilt import of a headless run: a finished job with the same samples.
imp=$(mf import "$WORK/local-a" 2>/dev/null) || fail "import failed"
[[ $(json_state "$imp") == SUCCEEDED ]] || fail "imported job is $(json_state "$imp")"
mf samples "$imp" --csv | cmp -s - "$WORK/local-a/samples.csv" || fail "imported samples differ"
echo "ok: 5 jobs on Slurm (one array), cancel, kill -9 and restart, outside scancel, import"
