#!/usr/bin/env bash
# make_drag_figures.sh: when drag, not contact, limits dt (docs/performance/speed-accuracy.md,
# "Drag or contact: what limits dt"; docs/physics.md §5.4).
# 1. over the particle diameter (0.5-50 um, water, the quickstart's contact: paper eq. 10,
#    lambda_0 = 0.01 d, e = 0.5; box, liquid column and the 150 particles scaled with d), from
#    `magfilt-sim --explain` of both drag updates: the contact time pi/omega_0, tau_p, and the
#    stable dt of the drag among the forces and of the exact drag update (the derived dt is
#    numerics.dt_safety times it) -> docs/figures/drag_dt_limits.{csv,png}. cheap (no runs).
# 2. speed and accuracy of the quickstart scaled to d = 1 um, both drag updates at three
#    dt_safety values, alternating, medians, against a small-dt reference ->
#    docs/figures/perf_drag_fine.{md,csv,png}. ~5-10 min on 2 loaded cores.
# usage: docs/make_drag_figures.sh [BUILD_DIR] [--plot-only | --limits-only]
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
mode=
for a in "$@"; do
  case $a in
    --plot-only | --limits-only) mode=$a ;;
    *) build=$a ;;
  esac
done
fig=docs/figures
sim=$build/bin/magfilt-sim
bench=$build/bin/magfilt-bench-speed-accuracy

# the quickstart scaled to diameter d [m]: box 6 d, liquid column 40 d
scaled() {
  local d=$1
  python3 -c "d=$d; print(f'--set particles.diameter_m={d:g} --set domain.lx_m={6*d:g} '
                         f'--set domain.ly_m={6*d:g} --set domain.liquid_height_m={40*d:g}')"
}

if [[ "$mode" != "--plot-only" ]]; then
  csv=$fig/drag_dt_limits.csv
  echo "d_m,tau_p_s,omega0_per_s,contact_time_s,dt_stable_with_forces_s,limited_with_forces,dt_stable_exact_s,limited_exact" >"$csv"
  for d in 5e-7 7e-7 1e-6 1.5e-6 2e-6 3e-6 5e-6 7e-6 1e-5 1.5e-5 2e-5 3e-5 5e-5; do
    row=$d
    for du in WITH_FORCES EXACT; do
      # shellcheck disable=SC2046
      out=$("$sim" scenes/quickstart.json --explain $(scaled "$d") --set numerics.drag_update=$du)
      limit=$(sed -n 's/.*stable limit \([0-9.e+-]*\) s, limited by \([a-z ]*\):.*/\1,\2/p' <<<"$out")
      if [[ $du == WITH_FORCES ]]; then
        tau=$(sed -n 's/^  drag: tau_p \([0-9.e+-]*\) s.*/\1/p' <<<"$out")
        om=$(sed -n 's/^  contact: omega_0 \([0-9.e+-]*\) 1\/s.*/\1/p' <<<"$out")
        tc=$(python3 -c "import math; print(f'{math.pi / $om:.6g}')")
        row="$row,$tau,$om,$tc"
      fi
      row="$row,$limit"
    done
    echo "$row" >>"$csv"
  done
  column -s, -t "$csv"
fi

if [[ -z "$mode" ]]; then
  "$bench" --scene scenes/quickstart.json $(scaled 1e-6) --integrators VELOCITY_VERLET \
    --drag-updates WITH_FORCES,EXACT --safety 0.1,0.2,0.4 --ref-safety 0.025 --reps 3 \
    --floor --floor-with EXACT --csv $fig/perf_drag_fine.csv | tee $fig/perf_drag_fine.md
fi

gnuplot <<GP
set terminal pngcairo noenhanced size 760,520 font "Sans,10"
set output "$fig/drag_dt_limits.png"
set datafile separator ","
set datafile columnheaders
set title "what limits dt: quickstart scaled to d (water, lambda_0 = 0.01 d, e = 0.5, 10 kPa)"
set xlabel "particle diameter d [um]"
set ylabel "time [s]"
set logscale xy
set grid
set key top left
plot "$fig/drag_dt_limits.csv" using (\$1*1e6):"contact_time_s" with linespoints pt 7 lc rgb "black" title "contact time pi/omega_0", \
     "" using (\$1*1e6):"tau_p_s" with linespoints pt 5 lc rgb "gray50" dt 2 title "tau_p", \
     "" using (\$1*1e6):"dt_stable_with_forces_s" with linespoints pt 9 lc rgb "red" title "stable dt, drag among the forces (min(2 tau_p, contact))", \
     "" using (\$1*1e6):"dt_stable_exact_s" with linespoints pt 11 lc rgb "blue" title "stable dt, exact drag (contact only)"
GP

if [[ -f $fig/perf_drag_fine.csv ]]; then
  for m in porosity_abs_err V_at_tstar_rel_err t_end_rel_err; do
    floor=$(sed -n "s/.*floor:.* $m \([0-9.e+-]*\).*/\1/p" $fig/perf_drag_fine.md)
    gnuplot <<GP
set terminal pngcairo noenhanced size 760,520 font "Sans,10"
set output "$fig/perf_drag_fine_$m.png"
set datafile separator ","
set datafile columnheaders
set title "quickstart scaled to d = 1 um: $m vs reference, by drag update"
set xlabel "cpu time per run [s] (median)"
set ylabel "${m//_/ }"
set logscale xy
set grid
set key bottom left
$( [[ -n "$floor" ]] && echo "set arrow from graph 0, first $floor to graph 1, first $floor nohead dt 2 lc rgb 'gray40'
set label 'floor: exact drag at the reference dt' at graph 0.02, first $floor offset 0,0.7 tc rgb 'gray40'" )
plot for [D in "WITH_FORCES EXACT"] \
  ("< grep -E '^(integrator|VELOCITY_VERLET," . D . ",)' $fig/perf_drag_fine.csv") using "cpu_s_median":"$m" with linespoints pt 7 title D, \
  for [D in "WITH_FORCES EXACT"] \
  ("< grep -E '^(integrator|VELOCITY_VERLET," . D . ",)' $fig/perf_drag_fine.csv") using "cpu_s_median":"$m":(sprintf("%g", column("dt_safety"))) \
  with labels offset 1.2,0.6 font ",8" notitle
GP
  done
fi
