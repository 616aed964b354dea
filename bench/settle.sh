#!/usr/bin/env bash
# settle.sh: magfilt against LIGGGHTS on the same contact-only settling bed, one thread
# each, the same start (bench/settle_setup.py), alternating (A B, B A, ...), medians.
# prints particle-steps/s of both codes (cpu time user + sys of the whole process, and the
# codes' own loop wall times), their ratio, and both settled porosities (bench/
# settle_porosity.py): they must agree within 0.01, or the comparison is void.
# --same-core runs the two codes of a round at the same time on one core (core r % 2),
# sharing it: this virtual machine's cores change speed by up to 1.4x, each on its own and
# within minutes, which scatters the ratio of two runs one after the other by as much; two
# runs sharing one core see the same speed at every moment. their cpu times compare then
# (the loop wall times do not: each code waits while the other runs). they also share the
# core's caches and the L3 cache: where the two states do not fit together (measured from
# N = 8000 on), the code that keeps its state in the cache between passes loses more
# (magfilt, 10-17 %), so the alternating rounds are the fair comparison there.
# usage: bench/settle.sh [BUILD_DIR] [ROUNDS] [N...] [--same-core]
#        (default: build 3 2000 8000 32000)
# needs: the Debian package liggghts (deploy/liggghts.sh installs it)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
same_core=""
pos=()
for a in "$@"; do if [[ $a == --same-core ]]; then same_core=1; else pos+=("$a"); fi; done
set -- ${pos[@]+"${pos[@]}"}
build=${1:-build}
rounds=${2:-3}
shift $(( $# >= 2 ? 2 : $# )) || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(2000 8000 32000)
sim=$(cd "$build" && pwd)/bin/magfilt-sim
command -v liggghts >/dev/null || { echo "settle.sh: liggghts not installed (deploy/liggghts.sh)" >&2; exit 2; }
[ -x "$sim" ] || { echo "settle.sh: $sim not built" >&2; exit 2; }
steps=$(python3 -c "import json;print(json.load(open('$here/settle.json'))['bench']['steps'])")
work=$(mktemp -d /tmp/magfilt-settle.XXXXXX)
echo "# magfilt $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?') against LIGGGHTS $(dpkg-query -W -f '${Version}' liggghts 2>/dev/null); $steps steps; work dir $work"
echo "# reproduce: bench/settle.sh $build $rounds ${sizes[*]}${same_core:+ --same-core}"
[[ -z $same_core ]] || echo "# rounds: both codes at once, sharing one core (core r % 2): compare their cpu"
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
cpu_of() { awk '{print $1 + $2}' "$1"; }
summary=()
for n in "${sizes[@]}"; do
  dir=$work/n$n
  python3 "$here/settle_setup.py" "$n" 1 "$dir" | sed 's/^/# /'
  side=$(python3 -c "import json;print(json.load(open('$dir/scene.json'))['domain']['lx_m'])")
  echo "| N | round | load (1 min) | magfilt cpu s | LIGGGHTS cpu s | magfilt loop s | LIGGGHTS loop s | cpu ratio L/m | loop ratio L/m |"
  echo "|---|---|---|---|---|---|---|---|---|"
  : > "$dir/ratios"
  for ((r = 1; r <= rounds; r++)); do
    pin=()
    [[ -z $same_core ]] || pin=(taskset -c $((r % 2)))
    run_m() {
      ${pin[@]+"${pin[@]}"} /usr/bin/time -f "%U %S" -o "$dir/m.time" "$sim" "$dir/scene.json" --out "$dir/m" > "$dir/m.log" 2>&1
    }
    run_l() {
      (cd "$dir" && ${pin[@]+"${pin[@]}"} /usr/bin/time -f "%U %S" -o "$dir/l.time" liggghts -in settle.in -log none > "$dir/l.log" 2>&1)
    }
    load=$(cut -d' ' -f1 /proc/loadavg)
    if [[ -n $same_core ]]; then
      run_m & pm_=$!
      run_l
      wait "$pm_"
    elif ((r % 2)); then run_m; run_l; else run_l; run_m; fi
    cm=$(cpu_of "$dir/m.time") cl=$(cpu_of "$dir/l.time")
    wm=$(python3 -c "import json;print(json.load(open('$dir/m/result.json'))['wall_time_s'])")
    wl=$(grep -m1 -o 'Loop time of [0-9.e+-]*' "$dir/l.log" | awk '{print $4}')
    rc=$(echo "$cl / $cm" | bc -l) rw=$(echo "$wl / $wm" | bc -l)
    printf "| %d | %d | %s | %.2f | %.2f | %.2f | %.2f | %.3f | %.3f |\n" "$n" "$r" "$load" "$cm" "$cl" "$wm" "$wl" "$rc" "$rw"
    echo "$cm $cl $wm $wl $rc $rw" >> "$dir/ratios"
  done
  pm=$(python3 "$here/settle_porosity.py" "$dir/m/particles.csv" "$side" "$side")
  pl=$(python3 "$here/settle_porosity.py" "$dir/dump.settle" "$side" "$side")
  mc=$(awk '{print $1}' "$dir/ratios" | median) lc=$(awk '{print $2}' "$dir/ratios" | median)
  rcm=$(awk '{print $5}' "$dir/ratios" | median) rwm=$(awk '{print $6}' "$dir/ratios" | median)
  ok=$(python3 -c "print('agree' if abs($pm - $pl) <= 0.01 else 'DISAGREE: comparison void')")
  line=$(printf "N = %d: magfilt %.2f M particle-steps/s (cpu), LIGGGHTS %.2f M; median ratio magfilt/LIGGGHTS cpu %.2fx, loop wall %.2fx; porosity magfilt %s, LIGGGHTS %s (%s)" \
    "$n" "$(echo "$n * $steps / $mc / 1000000" | bc -l)" "$(echo "$n * $steps / $lc / 1000000" | bc -l)" "$rcm" "$rwm" "$pm" "$pl" "$ok")
  echo "# $line"
  summary+=("$line")
done
echo "# summary (medians over $rounds rounds; load at end $(cut -d' ' -f1-3 /proc/loadavg))"
for s in "${summary[@]}"; do echo "#   $s"; done
