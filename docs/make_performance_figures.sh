#!/usr/bin/env bash
# make_performance_figures.sh: the speed-vs-accuracy charts of
# docs/performance/speed-accuracy.md.
# step 1 (slow: ~20-30 min on 2 shared cores) measures, step 2 plots; with
# --plot-only the CSVs already in docs/figures/ are plotted again.
# usage: docs/make_performance_figures.sh [BUILD_DIR] [--plot-only]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
fig=docs/figures
bench=$build/bin/magfilt-bench-speed-accuracy
if [[ "${2:-}" != "--plot-only" && "${1:-}" != "--plot-only" ]]; then
  "$bench" --reps 3 --csv $fig/perf_collision.csv | tee $fig/perf_collision.md
  "$bench" --scene scenes/quickstart.json --reps 3 --floor --csv $fig/perf_quickstart.csv | tee $fig/perf_quickstart.md
  "$bench" --scene scenes/settling-bed.json --reps 3 --ref-safety 0.025 --floor --csv $fig/perf_settling.csv \
    | tee $fig/perf_settling.md
fi

# one chart: error (y, log) against cpu seconds (x, log), a line per integrator, each point
# labelled with its dt_safety; the dashed line is the chaos floor (BEEMAN against the velocity
# Verlet reference, both at the reference dt)
plot() {  # csv png title ylabel column [floor]
  local csv=$1 png=$2 title=$3 ylabel=$4 col=$5 floor=${6:-}
  gnuplot <<GP
set terminal pngcairo noenhanced size 900,520 font "Sans,10"
set output "$png"
set datafile separator ","
set datafile columnheaders
set title "$title"
set xlabel "cpu time per run [s] (median)"
set ylabel "$ylabel"
set logscale xy
set grid
set key outside right top
plot for [I in "VELOCITY_VERLET ABM3 BEEMAN EULER"] \
  ("< grep -E '^(integrator|" . I . ",)' $csv") using "cpu_s_median":"$col" with linespoints pt 7 title I, \
  for [I in "VELOCITY_VERLET ABM3 BEEMAN EULER"] \
  ("< grep -E '^(integrator|" . I . ",)' $csv") using "cpu_s_median":"$col":(sprintf("%g", column("dt_safety"))) \
  with labels offset 1.2,0.6 font ",8" notitle$( [[ -n "$floor" ]] && echo ", \\
  $floor with lines dt 2 lw 1.5 lc rgb 'gray40' title 'chaos floor'")
GP
}
floor_of() { sed -n "s/.*floor:.* $2 \([0-9.e+-]*\).*/\1/p" "$1"; }
plot $fig/perf_collision.csv $fig/perf_collision.png \
  "head-on Hertz collisions (e = 0.5, 3 speeds x 4 phases)" "mean |e - 0.5| / 0.5" e_rel_err_mean
for m in porosity_abs_err alpha_rel_err V_at_tstar_rel_err; do
  plot $fig/perf_quickstart.csv $fig/perf_quickstart_$m.png "scenes/quickstart.json: $m vs reference (dt/4)" \
    "${m//_/ }" $m "$(floor_of $fig/perf_quickstart.md $m)"
done
plot $fig/perf_settling.csv $fig/perf_settling.png "scenes/settling-bed.json: interior porosity vs reference" \
  "|interior porosity - reference|" interior_porosity_abs_err "$(floor_of $fig/perf_settling.md interior_porosity_abs_err)"
