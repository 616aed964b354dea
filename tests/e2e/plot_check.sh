#!/usr/bin/env bash
# plot_check.sh BIN SCENE REPO: `magfilt plot` against a real daemon: every --what writes a
# valid SVG and PNG with one curve per job and the jobs' names in the legend; bad requests
# exit 2 naming the option.
BIN=$1
SCENE=$2
REPO=$3
source "$(dirname "$0")/e2e_lib.sh"
command -v gnuplot >/dev/null || fail "gnuplot missing (gnuplot-nox, deploy/packages.txt)"
start_daemon 127.0.0.1:0 "$WORK/daemon.log"
a=$(mf submit "$REPO/scenes/quickstart.json" --name "cake at 10 kPa")
b=$(mf submit "$REPO/scenes/quickstart.json" --set process.pressure_pa=2e4 --name "cake at 20 kPa")
mf watch "$a" >/dev/null 2>&1 || fail "job a"
mf watch "$b" >/dev/null 2>&1 || fail "job b"
for w in filtrate ruth cake velocity porosity; do
  expect_rc 0 mf plot "$a" "$b" --what "$w" --out "$WORK/$w.svg"
  head -c 200 "$WORK/$w.svg" | grep -q "<svg" || fail "$w.svg is not SVG"
  tail -c 20 "$WORK/$w.svg" | grep -q "</svg>" || fail "$w.svg is truncated"
  grep -q "cake at 10 kPa" "$WORK/$w.svg" || fail "$w.svg lacks job a's legend"
  grep -q "cake at 20 kPa" "$WORK/$w.svg" || fail "$w.svg lacks job b's legend"
  expect_rc 0 mf plot "$a" "$b" --what "$w" --out "$WORK/$w.png"
  [[ $(head -c 8 "$WORK/$w.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
    fail "$w.png is not PNG"
done
grep -q "Ruth fit" "$WORK/filtrate.svg" || fail "filtrate.svg lacks the Ruth fit"
# bad requests: exit 2 with the option named
expect_rc 2 mf plot "$a" --what pressure --out "$WORK/x.svg"
grep -q -- "--what pressure" "$WORK/err.txt" || fail "bad --what: $(cat "$WORK/err.txt")"
expect_rc 2 mf plot "$a" --out "$WORK/x.pdf"
grep -q -- "--out" "$WORK/err.txt" || fail "bad --out: $(cat "$WORK/err.txt")"
settle=$(mf submit "$SCENE" --set stop.end_time_s=0.05)
mf watch "$settle" >/dev/null 2>&1 || fail "settling job"
expect_rc 2 mf plot "$settle" --what ruth --out "$WORK/x.svg"
grep -q "no filtration" "$WORK/err.txt" || fail "ruth of a NO_FLOW job: $(cat "$WORK/err.txt")"
expect_rc 3 mf plot 0123456789abcdef --out "$WORK/x.svg"
echo "ok: plots"
