#!/usr/bin/env bash
# checkpoint_kill_cycles.sh BIN SCENE: checkpoints against a real magfiltd. Four jobs (the
# e2e scene with other seeds: plain, ABM3, frictional with rotation, cake filtration) on
# two workers, so that two run and two wait; magfiltd is killed with -9 at random moments
# (--checkpoint-every 0.2 s) at least 10 times and restarted on the same database each
# time. At the end every job SUCCEEDED exactly once, its samples and final particles are
# byte-identical to an uninterrupted magfilt-sim run of the same scene and its result
# equal but for the wall-clock figures, PRAGMA integrity_check is ok after every kill,
# and at least one run went on from a checkpoint at step > 0 (the steps saved are
# printed). E2E_SEED=N repeats a sequence of kill moments.
BIN=$1
SCENE=$2
source "$(dirname "$0")/e2e_lib.sh"
command -v sqlite3 >/dev/null || fail "the sqlite3 CLI is not installed (deploy/packages.txt)"
export E2E_WORKERS=2
SEED=${E2E_SEED:-$RANDOM}
RANDOM=$SEED
echo "kill moments from seed $SEED (E2E_SEED=$SEED repeats them)"

# a few cpu seconds each
specs=(
  "--set particles.seed=11 --set stop.end_time_s=4.5"
  "--set particles.seed=12 --set numerics.integrator=ABM3 --set stop.end_time_s=2.2"
  "--set particles.seed=13 --set contact.friction_static=0.3 --set contact.friction_dynamic=0.3 --set contact.rotation=true --set stop.end_time_s=3"
  "--set particles.seed=14 --set process.mode=CONSTANT_PRESSURE --set process.pressure_pa=1e4 --set process.medium_resistance_per_m=1e10 --set stop.end_time_s=1.8"
)
njobs=${#specs[@]}

# cpu seconds (user + system) of a live process
cpu_of() { awk '{ printf "%.2f", ($14 + $15) / 100 }' "/proc/$1/stat" 2>/dev/null || echo 0; }
add() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a + b }'; }

# --- the reference: each scene uninterrupted (magfilt-sim writes what magfiltd stores),
# two at a time
sim() {
  TIMEFORMAT=%U+%S
  # shellcheck disable=SC2086
  { time "$BIN/magfilt-sim" "$SCENE" --out "$WORK/ref$1" ${specs[$1]} 2>"$WORK/sim$1.err" >/dev/null; } 2>"$WORK/sim$1.cpu"
}
for k in $(seq 0 2 $((njobs - 1))); do
  sim "$k" &
  a=$!
  sim $((k + 1)) || fail "magfilt-sim of job $((k + 1)) failed: $(tail -2 "$WORK/sim$((k + 1)).err")"
  wait "$a" || fail "magfilt-sim of job $k failed: $(tail -2 "$WORK/sim$k.err")"
done
ref_cpu=0
for k in $(seq 0 $((njobs - 1))); do
  ref_cpu=$(add "$ref_cpu" "$(tail -1 "$WORK/sim$k.cpu" | awk -F+ '{ print $1 + $2 }')")
done
echo "reference: $njobs uninterrupted runs, $ref_cpu cpu s"

integrity() {
  local r
  r=$(sqlite3 "$WORK/e2e.db" "PRAGMA integrity_check;" 2>&1)
  [[ "$r" == ok ]] || fail "integrity_check after $1: $r"
}

cycle=0
daemon_cpu=0
start_daemon 127.0.0.1:0 "$WORK/daemon0.log" --checkpoint-every 0.2 --max-attempts 100
ids=()
for k in $(seq 0 $((njobs - 1))); do
  # shellcheck disable=SC2086
  ids+=("$(mf submit "$SCENE" --name "ckpt-$k" ${specs[$k]})")
done
all_final() {
  for id in "${ids[@]}"; do
    case $(json_state "$id") in SUCCEEDED | FAILED | CANCELLED) ;; *) return 1 ;; esac
  done
}

# --- kill -9 at random moments, 0.2 to 1.0 s after the daemon listens, until 10 kills
# hit running jobs
killed_running=0
while ((killed_running < 10 && cycle < 40)) && ! all_final; do
  # 0.1-0.6 s between kills: on a fast idle machine the four jobs take ~10 s of running in
  # all, so at least 10 kills land while they run; on a slow one they only run longer
  sleep "$(awk -v r="$RANDOM" 'BEGIN { printf "%.2f", 0.1 + 0.5 * r / 32767 }')"
  running=$(mf list 2>/dev/null | grep -c " RUNNING " || true)
  daemon_cpu=$(add "$daemon_cpu" "$(cpu_of "$DAEMON_PID")")
  kill -9 "$DAEMON_PID"
  wait "$DAEMON_PID" 2>/dev/null || true
  cycle=$((cycle + 1))
  ((running > 0)) && killed_running=$((killed_running + 1))
  integrity "kill $cycle"
  start_daemon "127.0.0.1:$PORT" "$WORK/daemon$cycle.log" --checkpoint-every 0.2 --max-attempts 100
done
echo "killed magfiltd $cycle times ($killed_running with jobs running)"
((killed_running >= 10)) || fail "only $killed_running kills hit running jobs (jobs too short for this machine?)"

# --- the last daemon finishes the jobs
for _ in $(seq 1 1200); do
  all_final && break
  sleep 0.1
done
all_final || fail "jobs not final 120 s after the last restart"
daemon_cpu=$(add "$daemon_cpu" "$(cpu_of "$DAEMON_PID")")
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID" || fail "magfiltd did not stop cleanly"
integrity "the last stop"
start_daemon "127.0.0.1:$PORT" "$WORK/daemon-check.log"

# --- every job once, SUCCEEDED, identical to the reference
[[ $(mf list | grep -c "ckpt-") -eq $njobs ]] || fail "list shows $(mf list | grep -c "ckpt-") jobs, expected $njobs"
resumed_runs=0
steps_saved=0
steps_total=0
for k in $(seq 0 $((njobs - 1))); do
  id=${ids[$k]}
  [[ $(json_state "$id") == SUCCEEDED ]] || fail "job $k ($id) is $(json_state "$id"): $(mf show "$id" | grep error)"
  mf samples "$id" --csv >"$WORK/s$k.csv" || fail "samples of job $k"
  cmp -s "$WORK/s$k.csv" "$WORK/ref$k/samples.csv" || fail "job $k: samples differ from the uninterrupted run"
  mf particles "$id" --csv >"$WORK/p$k.csv" || fail "particles of job $k"
  cmp -s "$WORK/p$k.csv" "$WORK/ref$k/particles.csv" || fail "job $k: final particles differ from the uninterrupted run"
  # result fields, one per line, without the wall-clock ones
  mf show "$id" --json >"$WORK/show$k.json"
  norm() { tr -d ' ,' | grep -v -e wall_time_s -e particle_steps_per_s -e '^[{}]*$' -e '^\]$' | sort; }
  sed -n '/^ "result": {/,/^ },\{0,1\}$/p' "$WORK/show$k.json" | sed '1d;$d' | norm >"$WORK/r$k.show"
  norm <"$WORK/ref$k/result.json" >"$WORK/r$k.ref"
  [[ $(wc -l <"$WORK/r$k.ref") -gt 20 ]] || fail "job $k: reference result has too few fields"
  diff "$WORK/r$k.show" "$WORK/r$k.ref" >"$WORK/r$k.diff" || fail "job $k: result differs: $(head -5 "$WORK/r$k.diff")"
  r=$(tr -d '\n ' <"$WORK/show$k.json")
  field() { echo "$r" | sed -n "s/.*\"$1\":\"\{0,1\}\([0-9.e+-]*\).*/\1/p"; }
  v=$(field resumes)
  resumed_runs=$((resumed_runs + ${v:-0}))
  v=$(field steps_saved)
  steps_saved=$((steps_saved + ${v:-0}))
  steps_total=$((steps_total + $(sed -n 's/^ *"steps": "\{0,1\}\([0-9]*\).*/\1/p' "$WORK/ref$k/result.json")))
  echo "job $k: $(mf show "$id" | grep -e '^runs:' -e '^resumed:' | tr -s ' ' | tr '\n' ' ')"
done
grep -h "resumed from its checkpoint at step [1-9]" "$WORK"/daemon*.log >/dev/null ||
  fail "no run went on from a checkpoint at step > 0"
((resumed_runs > 0 && steps_saved > 0)) || fail "resumes $resumed_runs, steps saved $steps_saved"
echo "compute: the jobs need $steps_total steps; the $resumed_runs resumed runs went on from" \
  "checkpoints and saved $steps_saved steps a restart from t = 0 would have computed again" \
  "($(awk -v a="$steps_saved" -v b="$steps_total" 'BEGIN { printf "%.0f", 100 * a / b }') % of the work)"
echo "cpu: magfiltd $daemon_cpu s over $((cycle + 1)) daemons (start-up included) against $ref_cpu s" \
  "for the uninterrupted runs"
echo "ok: $cycle kill -9 cycles, $njobs jobs SUCCEEDED once each, samples, particles and results" \
  "identical to the uninterrupted runs, integrity ok"
