#!/usr/bin/env bash
# scaling.sh: time per particle-step and peak memory from 1e3 to 1e6 particles, one
# thread, the contact physics of bench/settle.json placed by magfilt itself (random
# sequential addition at solids fraction 0.15, the box growing sideways with N, so every
# N is the same suspension). each N runs three times: --explain (compile with the
# placement), 1 step (set-up: placement, lists, output files) and
# K + 1 steps; the difference over N K is the cost of a particle-step in the first K steps
# (the falling suspension: the same physical state at every N), with the state stored in
# cell order and by id (identical results, checked). peak RSS (spatial) from GNU time.
# usage: bench/scaling.sh [BUILD_DIR] [N...]      (default: build 1000 10000 100000 1000000)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 10000 100000 1000000)
sim=$(cd "$build" && pwd)/bin/magfilt-sim
work=$(mktemp -d /tmp/magfilt-scaling.XXXXXX)
echo "# magfilt $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?'); work dir $work"
echo "# reproduce: bench/scaling.sh $build ${sizes[*]}"
echo "| N | steps K | compile + placement cpu s | set-up s (1 step, cpu) | cpu s (K + 1 steps), spatial / by id | us per particle-step, spatial / by id | peak RSS MB | bytes per particle | load (1 min) |"
echo "|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  # at least 1000 steps: at 1e6 the 1-step set-up (~20 s) scatters by seconds, which 200
  # steps' difference (~3 s) cannot resolve
  k=$(( 20000000 / n )); (( k >= 1000 )) || k=1000
  side=$(python3 -c "print(20 * 1e-5 * ($n / 2000) ** 0.5)")
  python3 - "$here/settle.json" "$work/n$n.json" "$n" "$side" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s.pop("bench")
n, side = int(sys.argv[3]), float(sys.argv[4])
s["name"] = "scaling: %d spheres" % n
s["domain"] = {"lx_m": side, "ly_m": side}
s["particles"].update({"count": n, "solids_volume_fraction": 0.15, "seed": 1})
s["numerics"].update({"dt_s": 2e-7, "sample_interval_s": 1.0})
s["stop"] = {"end_time_s": 1.0}
json.dump(s, open(sys.argv[2], "w"))
PY
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S %M" -o "$work/tc" "$sim" "$work/n$n.json" --explain > /dev/null 2>&1
  /usr/bin/time -f "%e %U %S %M" -o "$work/t1" "$sim" "$work/n$n.json" --out "$work/o1" --set stop.max_steps=1 > /dev/null 2>&1
  # the state re-sorted into cell order (numerics.particle_storage SPATIAL) and by id, one
  # after the other: the same run, bit for bit, in two memory layouts
  for order in SPATIAL BY_ID; do
    /usr/bin/time -f "%e %U %S %M" -o "$work/tk$order" "$sim" "$work/n$n.json" --out "$work/ok$order" \
      --set stop.max_steps=$((k + 1)) --set numerics.particle_storage=STORAGE_$order > /dev/null 2>&1
  done
  cmp -s "$work/okSPATIAL/particles.csv" "$work/okBY_ID/particles.csv" ||
    { echo "the two storage orders gave different particles: the comparison is void" >&2; exit 1; }
  read -r wc uc sc mc < "$work/tc"
  read -r w1 u1 s1 m1 < "$work/t1"
  read -r wk uk sk mk < "$work/tkSPATIAL"
  read -r wb ub sb mb < "$work/tkBY_ID"
  python3 -c "
n, k = $n, $k
c1, ck, cb = $u1 + $s1, $uk + $sk, $ub + $sb
print('| %d | %d | %.2f | %.2f | %.2f / %.2f | %.4f / %.4f | %.0f | %.0f | %s |' % (n, k, $uc + $sc, c1, ck, cb, (ck - c1) / (n * k) * 1e6, (cb - c1) / (n * k) * 1e6, $mk / 1024, $mk * 1024 / n, '$load'))"
done
