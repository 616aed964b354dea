#!/usr/bin/env bash
# service_overhead.sh: the same job through magfiltd (a real daemon on loopback, its own
# database, one worker) and through magfilt-sim, alternating (sim first in odd rounds,
# daemon first in even ones, so that a drift of the machine's load hits both alike),
# medians with a distribution-free 95 % interval of each median.
#
# Per round, both sides:
#   cpu     user + sys of the whole job: magfilt-sim's process (GNU time), the daemon's
#           process over submit-to-result (/proc/PID/stat), and of that the worker thread
#           that ran it (/proc/PID/task/*, comm job-worker-N): the run and the sink's
#           store writes; the rest of the daemon is gRPC, submit, watch and compile
#   run     the run's own wall time (result wall_time_s: from the run's start to its
#           result; magfilt-sim's includes the compile, the daemon's does not: it compiled
#           at submission)
#   total   magfilt-sim's process wall time, against the daemon's submit-to-result
#   start-up and storing, split from the run: sim process wall - run wall (start, compile,
#           the final analysis, output files); daemon submit (the CLI call: its process
#           start, connect, validate, compile, insert; the run may start before it returns),
#           the store writes on the worker (the daemon's log: sample batches, checkpoints,
#           result and particles), the job's span inside the daemon (create_time to
#           end_time: queue, run, final analysis, store) and the rest, the clients'
#           processes (submit, watch) and the result reaching the watcher
#   result  the accuracy beside the speed: the daemon's stored result against magfilt-sim's
#           result.json, every field but the timings (identical, or how many differ)
# The job is submitted with --recompute: the daemon's result cache would otherwise copy
# the first round's result.
#
# --together runs the two sides of a round at the same time instead (one core each on a
# 2-core machine): both see the same load, which a busy machine changes within seconds, so
# the ratio of a round is steadier than that of two runs one after the other. Each side is
# pinned to one core (taskset: magfilt-sim, every thread of the daemon and its clients), and
# the cores are swapped every round, so a difference between the two cores cancels in
# the median of an even number of rounds.
#
# --same-core runs the two sides of a round at the same time on one core (core r % 2),
# sharing it: this virtual machine's cores change speed by up to 1.4x, each on its own and
# within minutes, so two runs on two cores, or one after the other, differ by that much;
# two runs sharing one core see the same speed at every moment. Their cpu times compare
# then (the wall times do not: each side waits while the other runs).
#
# --instructions adds one run of each side under valgrind (callgrind, no cache
# simulation): instructions executed, which the machine's load does not change (this
# virtual machine has no hardware counters: perf stat -e instructions is "not
# supported"). It runs INSTR_SCENE (default scenes/quickstart.json: ~50x slower under
# valgrind), the daemon's whole life (start, one job, stop) beside its worker thread.
#
# usage: bench/service_overhead.sh [BUILD_DIR] [ROUNDS] [SCENE] [--together]
#                                  [--same-core] [--instructions [INSTR_SCENE]]
#        (default: build 9 bench/service_overhead.json)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
args=() together="" same_core="" instr="" instr_scene=$here/scenes/quickstart.json
while (($#)); do
  case $1 in
    --together) together=1 ;;
    --same-core) together=1 same_core=1 ;;
    --instructions)
      instr=1
      if (($# > 1)) && [[ $2 != --* ]]; then instr_scene=$2; shift; fi ;;
    *) args+=("$1") ;;
  esac
  shift
done
build=$(cd "${args[0]:-build}" && pwd)
rounds=${args[1]:-9}
scene=${args[2]:-$here/bench/service_overhead.json}
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS: a whole number >= 1 (got $rounds)" >&2; exit 2; }
[[ -f $scene ]] || { echo "SCENE: no such file: $scene" >&2; exit 2; }
work=$(mktemp -d /tmp/magfilt-overhead.XXXXXX)
tick=$(getconf CLK_TCK)
now() { date +%s.%N; }
daemon=""
stop_daemon() {
  if [[ -n $daemon ]]; then kill "$daemon" 2> /dev/null || true; wait "$daemon" 2> /dev/null || true; fi
  daemon=""
}
trap 'stop_daemon; rm -rf "$work"' EXIT
start_daemon() {  # start_daemon DB [PREFIX...]: sets daemon, cli
  local db=$1 port=$((52000 + RANDOM % 1000)); shift
  "$@" "$build/bin/magfiltd" --db "$db" --listen "127.0.0.1:$port" --workers 1 \
    > "$work/daemon.log" 2>&1 &
  daemon=$!
  cli=("$build/bin/magfilt" --server "127.0.0.1:$port")
  cli_base=("${cli[@]}")
  for _ in $(seq 600); do "${cli[@]}" list > /dev/null 2>&1 && return; sleep 0.1; done
  echo "magfiltd did not start: $(tail -3 "$work/daemon.log")" >&2
  exit 1
}
proc_cpu() { awk -v t="$tick" '{print ($14 + $15) / t}' "/proc/$daemon/stat"; }
worker_cpu() {  # the worker threads' user + sys [s]
  local s=0 t
  for t in /proc/$daemon/task/*; do
    if [[ $(cat "$t/comm" 2> /dev/null) == job-worker-* ]]; then
      s=$(awk -v s="$s" -v t="$tick" '{print s + ($14 + $15) / t}' "$t/stat")
    fi
  done
  echo "$s"
}
json_field() { python3 -c "import json,sys;d=json.load(sys.stdin);r=d.get('result',d);print(r.get('$1', r.get('$2', 0)))"; }

echo "# magfilt $(git -C "$here" rev-parse --short HEAD 2> /dev/null || echo '?'), $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores"
echo "# scene $scene"
mode=${same_core:+--same-core}
[[ -n $same_core ]] || mode=${together:+--together}
echo "# reproduce: bench/service_overhead.sh ${args[*]:-build 9}${mode:+ $mode}${instr:+ --instructions $instr_scene}"
if [[ -n $same_core ]]; then echo "# rounds: the two sides at once, sharing one core (core r % 2): compare their cpu"
elif [[ -n $together ]]; then echo "# rounds: the two sides at once, each pinned to one core, the cores swapped every round"
else echo "# rounds: alternating, sim first in odd rounds"; fi
start_daemon "$work/bench.db"
echo "| round | load (1 min) | sim cpu s | daemon cpu s (worker) | cpu daemon/sim | sim run s | daemon run s | run daemon/sim | sim process s | daemon submit-to-result s | total daemon/sim | sim start+output s | daemon submit s | daemon store s | daemon created-to-stored s | result daemon = sim |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
: > "$work/rounds"
: > "$work/same"
for ((r = 1; r <= rounds; r++)); do
  sim_run() {  # into $work/sim.out (it may run in the background)
    local t0; t0=$(now)
    rm -rf "$work/sim"
    ${sim_pin[@]+"${sim_pin[@]}"} /usr/bin/time -f "%U %S" -o "$work/sim.time" "$build/bin/magfilt-sim" "$scene" --out "$work/sim" > /dev/null 2>&1
    echo "$(echo "$(now) - $t0" | bc -l) $(awk '{print $1 + $2}' "$work/sim.time") $(json_field wall_time_s wallTimeS < "$work/sim/result.json")" > "$work/sim.out"
  }
  daemon_run() {
    local t0 t1 id c0 w0
    t0=$(now); c0=$(proc_cpu); w0=$(worker_cpu)
    id=$("${cli[@]}" submit --recompute "$scene")
    t1=$(now)
    "${cli[@]}" --timeout 86400 watch "$id" > /dev/null 2>&1 || true
    d_total=$(echo "$(now) - $t0" | bc -l)
    d_submit=$(echo "$t1 - $t0" | bc -l)
    d_cpu=$(echo "$(proc_cpu) - $c0" | bc -l)
    d_worker=$(echo "$(worker_cpu) - $w0" | bc -l)
    "${cli[@]}" show "$id" --json > "$work/d_show.json"
    d_run_s=$(json_field wall_time_s wallTimeS < "$work/d_show.json")
    # the worker's store writes beside the run (job_runner.cc's line at the job's end)
    d_store=$(grep "job $id: the worker beside the run" "$work/daemon.log" |
      grep -oE "stored in [0-9.]+ s" | awk '{s += $3} END {print s + 0}')
    # the job's span inside the daemon: created (submission committed) to its result stored
    d_span=$(python3 -c "
import json, sys
from datetime import datetime
d = json.load(sys.stdin)
t = lambda k: datetime.fromisoformat(d[k].replace('Z', '+00:00')).timestamp()
print(t('end_time') - t('create_time'))" < "$work/d_show.json")
    d_overhead_line=$(grep "job $id: the worker beside the run" "$work/daemon.log" | sed 's/.*the worker/the worker/')
  }
  load=$(cut -d' ' -f1 /proc/loadavg)
  if [[ -n $together ]]; then
    # the sim on core r % 2, the daemon (all its threads) and its clients on the other
    sim_core=$((r % 2)) d_core=$(((r + 1) % 2))
    [[ -z $same_core ]] || d_core=$sim_core
    sim_pin=(taskset -c "$sim_core")
    taskset -a -p -c "$d_core" "$daemon" > /dev/null
    cli=(taskset -c "$d_core" "${cli_base[@]}")
    sim_run & sim_pid=$!
    daemon_run
    wait "$sim_pid"
  elif ((r % 2)); then sim_run; daemon_run; else daemon_run; sim_run; fi
  read -r sim_total sim_cpu sim_run_s < "$work/sim.out"
  # the accuracy beside the speed: the daemon's stored result against magfilt-sim's, every
  # field but the timings (the same scene and code: identical to the bit)
  same=$(python3 - "$work/d_show.json" "$work/sim/result.json" << 'PY'
import json, re, sys
key = lambda k: re.sub(r"_", "", k).lower()
# the timings: wall_time_s, particle_steps_per_s, the metrics' *_wall_s, the thread choice
timing = lambda k: k in ("walltimes", "particlestepspers") or k.endswith("walls") or k.startswith("threads")
def flat(x, p=""):
    if isinstance(x, dict):
        for k, v in x.items():
            if not timing(key(k)): yield from flat(v, p + "/" + key(k))
    elif isinstance(x, list):
        for i, v in enumerate(x): yield from flat(v, f"{p}/{i}")
    else:
        yield p, x
d = json.load(open(sys.argv[1])); d = d.get("result", d)
a, b = dict(flat(d)), dict(flat(json.load(open(sys.argv[2]))))
diff = [k for k in b if k in a and a[k] != b[k]]
print("identical" if not diff and len(a.keys() & b.keys()) > 10 else f"{len(diff)}-fields-differ")
PY
)
  printf "| %d | %s | %.2f | %.2f (%.2f) | %.4f | %.3f | %.3f | %.4f | %.3f | %.3f | %.4f | %.3f | %.3f | %.4f | %.3f | %s |\n" \
    "$r" "$load" "$sim_cpu" "$d_cpu" "$d_worker" "$(echo "$d_cpu / $sim_cpu" | bc -l)" \
    "$sim_run_s" "$d_run_s" "$(echo "$d_run_s / $sim_run_s" | bc -l)" "$sim_total" "$d_total" \
    "$(echo "$d_total / $sim_total" | bc -l)" "$(echo "$sim_total - $sim_run_s" | bc -l)" \
    "$d_submit" "${d_store:-0}" "$d_span" "$same"
  echo "$same" >> "$work/same"
  echo "$load $sim_cpu $d_cpu $d_worker $sim_run_s $d_run_s $sim_total $d_total $d_submit ${d_store:-0} $d_span" >> "$work/rounds"
done
echo "# last daemon job: $d_overhead_line"
echo "# results (every field but the timings): identical in $(grep -c '^identical$' "$work/same") of $rounds rounds"
python3 - "$work/rounds" << 'EOF'
import math, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
n = len(rows)
def med(xs):
    xs = sorted(xs); m = len(xs)
    return xs[m // 2] if m % 2 else 0.5 * (xs[m // 2 - 1] + xs[m // 2])
def ci(xs):
    # distribution-free interval of the median: order statistics k and n + 1 - k with
    # P(Bin(n, 1/2) < k) <= 2.5 % (n < 6: none at 95 %, the range instead)
    xs = sorted(xs); m = len(xs); k = 0
    while k + 1 <= m and sum(math.comb(m, j) for j in range(k + 1)) / 2 ** m <= 0.025: k += 1
    return (xs[k - 1], xs[m - k], "95 %") if k >= 1 else (xs[0], xs[-1], "range")
col = lambda i: [r[i] for r in rows]
for name, a, b in (("cpu (process)", 2, 1), ("run wall (result wall_time_s)", 5, 4),
                   ("total wall (daemon submit-to-result / sim process)", 7, 6)):
    ratios = [r[a] / r[b] for r in rows]
    lo, hi, what = ci(ratios)
    print(f"# {name}: daemon/sim median {med(ratios):.4f}, {what} interval of the median "
          f"{lo:.4f}-{hi:.4f}, rounds {min(ratios):.4f}-{max(ratios):.4f} (n = {n})")
print(f"# medians: sim cpu {med(col(1)):.3f} s, daemon cpu {med(col(2)):.3f} s (its worker "
      f"{med(col(3)):.3f} s, the other threads {med([r[2] - r[3] for r in rows]):.3f} s); "
      f"sim start-up + output {med([r[6] - r[4] for r in rows]):.3f} s, daemon submit "
      f"{med(col(8)):.3f} s, store writes on the worker {med(col(9)):.4f} s, "
      f"submit-to-result - run {med([r[7] - r[5] for r in rows]):.3f} s, of that inside the "
      f"daemon (created-to-stored - run) {med([r[10] - r[5] for r in rows]):.3f} s")
print(f"# load (1 min) {min(col(0)):.2f}-{max(col(0)):.2f}")
EOF

if [[ -n $instr ]]; then
  stop_daemon
  vg=(valgrind --tool=callgrind --cache-sim=no --separate-threads=yes)
  rm -rf "$work/sim"
  "${vg[@]}" --callgrind-out-file="$work/sim.cg" "$build/bin/magfilt-sim" "$instr_scene" --out "$work/sim" > /dev/null 2>&1
  start_daemon "$work/instr.db" "${vg[@]}" --callgrind-out-file="$work/daemon.cg"
  id=$("${cli[@]}" --timeout 3600 submit --recompute "$instr_scene")
  "${cli[@]}" --timeout 86400 watch "$id" > /dev/null 2>&1 || true
  stop_daemon
  python3 - "$work" << 'EOF'
import glob, re, sys
w = sys.argv[1]
def ir(path):
    for line in open(path):
        if line.startswith("summary:") or line.startswith("totals:"):
            return int(line.split()[1])
    return 0
sim = sum(ir(p) for p in glob.glob(w + "/sim.cg*"))
threads = [ir(p) for p in glob.glob(w + "/daemon.cg*")]
worker = max(threads)
total = sum(threads)
print(f"# instructions (callgrind): magfilt-sim {sim:.4e}; magfiltd {total:.4e} over its life "
      f"(start, one job, stop; {len(threads)} threads), its worker thread {worker:.4e}; "
      f"worker/sim {worker / sim:.4f}, daemon/sim {total / sim:.4f}")
EOF
fi
