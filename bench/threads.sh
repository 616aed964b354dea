#!/usr/bin/env bash
# threads.sh: one job on 1 and on 2 threads, alternating, on scenes/settling-bed.json scaled
# to N = 8000 (box 28 mm), medians of the wall time; checks that both give the same
# particles. --busy runs one competing busy process beside it (load ~2); --fixed sets
# numerics.threads_fixed (every step on the pool, no choice); --order BY_ID|SPATIAL sets
# numerics.particle_storage. For an idle-machine figure stop the machine's other work.
# usage: bench/threads.sh [BUILD_DIR] [ROUNDS] [STEPS] [--busy] [--fixed] [--order O]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}; rounds=${2:-3}; steps=${3:-6000}
shift $(( $# < 3 ? $# : 3 ))
busy=0; extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --busy) busy=1 ;;
    --fixed) extra+=(--set numerics.threads_fixed=true) ;;
    --order) shift; extra+=(--set numerics.particle_storage=STORAGE_$1) ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
sim=$(cd "$build" && pwd)/bin/magfilt-sim
work=$(mktemp -d /tmp/magfilt-threads.XXXXXX)
echo "# magfilt $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?'); load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# reproduce: bench/threads.sh $build $rounds $steps$( ((busy)) && echo ' --busy') ${extra[*]:-}"
if ((busy)); then ( while :; do :; done ) & bpid=$!; trap 'kill $bpid' EXIT; fi
for r in $(seq "$rounds"); do
  for t in 1 2; do
    rm -rf "$work/t$t"
    /usr/bin/time -f "%e" -o "$work/w$t.$r" "$sim" "$here/scenes/settling-bed.json" \
      --set particles.count=8000 --set domain.lx_m=0.028 --set domain.ly_m=0.028 \
      --set stop.max_steps="$steps" --set numerics.threads=$t "${extra[@]}" --out "$work/t$t" > /dev/null 2>&1
  done
  cmp -s "$work/t1/particles.csv" "$work/t2/particles.csv" ||
    { echo "1 and 2 threads gave different particles" >&2; exit 1; }
  frac=$(python3 -c "import json; m = json.load(open('$work/t2/result.json'))['metrics']; print(m.get('threads_pool_step_fraction', 1.0))")
  echo "round $r: 1 thread $(cat "$work/w1.$r") s, 2 threads $(cat "$work/w2.$r") s, steps on the pool $frac"
done
python3 - "$work" "$rounds" <<'PY'
import statistics, sys
w, n = sys.argv[1], int(sys.argv[2])
one = [float(open(f"{w}/w1.{r}").read()) for r in range(1, n + 1)]
two = [float(open(f"{w}/w2.{r}").read()) for r in range(1, n + 1)]
print("speed-up 2 threads / 1 thread (median of the rounds' wall ratios): %.2f (rounds %s)" %
      (statistics.median(a / b for a, b in zip(one, two)), ", ".join("%.2f" % (a / b) for a, b in zip(one, two))))
PY
