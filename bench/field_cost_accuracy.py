#!/usr/bin/env python3
"""field_cost_accuracy.py: what the held far dipole part costs in accuracy, and saves in
cpu time, on the paper's fig. 6 scene at 0.1 T (docs/performance/field-cost.md).

Runs scenes/paper-fig6-field-sweep/scene.json at 0.1 T to its stop condition (the liquid
surface meets the cake) for several seeds, at the derived split distance with the far
interval k = 1 (the reference: every pair every step), the derived k and values between
(and beyond it), plus an integrator swap (BEEMAN, k = 1). Per k it reports the cpu time per
particle-step and, paired by seed, the mean |difference| from k = 1 of the cake porosity,
E_S (structure parameter), the filtrate volume at a fixed time t* and the mean moment.
The chaos floor is the scatter the packing has anyway: the seed-to-seed standard
deviation at k = 1, and the mean |BEEMAN - velocity Verlet| at k = 1 (same seed).

usage: bench/field_cost_accuracy.py BUILD [--seeds 6,7,8] [--ks 1,4,8,D,2D,4D] [--out DIR]
       [--plot-only] [--reuse RUNDIR]
writes DIR/field_cost_accuracy.csv (one row per run), prints the summary table
(markdown) and plots docs/figures/field_cost_accuracy.png (gnuplot).
"""
import argparse
import csv
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes/paper-fig6-field-sweep/scene.json")
FIG = os.path.join(ROOT, "docs/figures/field_cost_accuracy.png")
QUANTITIES = ["cake_porosity", "structure_parameter", "v_at_tstar_m3", "mean_moment_a_m2"]


def explain(sim, sets):
    out = subprocess.run([sim, SCENE, "--explain"] + sets, capture_output=True, text=True,
                         check=True).stdout
    split = re.search(r"split in time at \S+ m \((\S+) d", out)
    k = re.search(r"every k = (\d+) steps", out)
    if not split or not k:
        sys.exit("no held far part in --explain:\n" + out)
    return float(split.group(1)), int(k.group(1))


def run(sim, sets, outdir):
    tfile = outdir + ".time"
    subprocess.run(["/usr/bin/time", "-f", "%U %S", "-o", tfile, sim, SCENE, "--out", outdir] +
                   sets, capture_output=True, text=True, check=True)
    return collect(outdir)


def collect(outdir):
    tfile = outdir + ".time"
    with open(tfile) as f:
        user, sys_ = map(float, f.read().split()[-2:])
    with open(os.path.join(outdir, "result.json")) as f:
        res = json.load(f)
    with open(os.path.join(outdir, "samples.csv")) as f:
        samples = [(float(r["t_s"]), float(r["filtrate_volume_m3"])) for r in csv.DictReader(f)]
    with open(os.path.join(outdir, "particles.csv")) as f:
        d3 = [float(r["diameter_m"]) ** 3 for r in csv.DictReader(f)]
    # the moment of a bead is its mass times the specific magnetization (docs/physics.md §3.5)
    rho = 1500.0
    mass = statistics.mean(rho * math.pi / 6 * x for x in d3)
    return {
        "cpu_s": user + sys_,
        "steps": int(res["steps"]),
        "particles": int(res["particles"]),
        "t_end_s": res["t_end_s"],
        "stop": res["stop_reason"],
        "cake_porosity": res["cake_porosity"],
        "structure_parameter": res["structure_parameter"],
        "mean_moment_a_m2": mass * res["metrics"]["specific_magnetization_a_m2_per_kg"],
        "samples": samples,
    }


def volume_at(samples, t):
    for (t0, v0), (t1, v1) in zip(samples, samples[1:]):
        if t0 <= t <= t1:
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0) if t1 > t0 else v1
    return float("nan")


def measure(args, csv_path):
    sim = os.path.join(args.build, "bin/magfilt-sim")
    base = ["--set", "magnetic.b_t=0.1"]
    split, k_derived = explain(sim, base)
    ks = []
    for tok in args.ks.split(","):
        k = k_derived * int(tok[:-1] or 1) if tok.endswith("D") else int(tok)
        if k not in ks:
            ks.append(k)
    rows = []
    tmp = args.reuse or tempfile.mkdtemp(prefix="field_cost_")
    load0 = open("/proc/loadavg").read().split()[:3]
    configs = [(k, "VELOCITY_VERLET") for k in ks] + [(1, "BEEMAN")]
    for seed in args.seeds.split(","):
        for k, integ in configs:
            sets = base + ["--set", f"particles.seed={seed}", "--set",
                           f"numerics.dipole_split_rel={split!r}", "--set",
                           f"numerics.dipole_far_every={k}", "--set",
                           f"numerics.integrator={integ}"]
            outdir = os.path.join(tmp, f"s{seed}_k{k}_{integ}")
            if args.reuse and os.path.exists(os.path.join(outdir, "result.json")):
                r = collect(outdir)  # a run an interrupted measurement left
            else:
                r = run(sim, sets, outdir)
            r.update(seed=int(seed), k=k, integrator=integ, k_derived=k_derived, split_d=split)
            rows.append(r)
            print(f"# seed {seed} k {k:4d} {integ:15s} cpu {r['cpu_s']:7.2f} s, {r['steps']} "
                  f"steps, stop {r['stop']} at {r['t_end_s']:.4g} s, porosity "
                  f"{r['cake_porosity']:.4f}, E_S {r['structure_parameter']:.4f}",
                  file=sys.stderr, flush=True)
    # t*: half the earliest end time of all runs, so every run has samples there
    tstar = 0.5 * min(r["t_end_s"] for r in rows)
    fields = ["seed", "k", "integrator", "k_derived", "split_d", "cpu_s", "steps", "particles",
              "t_end_s", "stop", "tstar_s"] + QUANTITIES
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            r["tstar_s"] = tstar
            r["v_at_tstar_m3"] = volume_at(r["samples"], tstar)
            w.writerow({k: r[k] for k in fields})
    load1 = open("/proc/loadavg").read().split()[:3]
    print(f"# load average at start {' '.join(load0)}, at end {' '.join(load1)}")


def summarise(csv_path):
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for q in QUANTITIES + ["cpu_s", "t_end_s", "tstar_s", "split_d"]:
            r[q] = float(r[q])
        r["k"], r["steps"], r["particles"] = int(r["k"]), int(r["steps"]), int(r["particles"])
    ref = {r["seed"]: r for r in rows if r["k"] == 1 and r["integrator"] == "VELOCITY_VERLET"}
    swap = {r["seed"]: r for r in rows if r["integrator"] == "BEEMAN"}
    floors = {}
    for q in QUANTITIES:
        seeds = [ref[s][q] for s in ref]
        sd = statistics.stdev(seeds) if len(seeds) > 1 else float("nan")
        integ = statistics.mean(abs(swap[s][q] - ref[s][q]) for s in swap if s in ref)
        floors[q] = (sd, integ)
    k_derived = int(rows[0]["k_derived"])
    print(f"split {rows[0]['split_d']:.4g} d (derived), derived k = {k_derived}, "
          f"t* = {rows[0]['tstar_s']:.4g} s, seeds {', '.join(sorted(ref))}\n")
    print("| k | cpu us per particle-step | steps (mean) | |d porosity| | |d E_S| | "
          "|d V(t*)|/V | |d mean moment|/m |")
    print("|---|---|---|---|---|---|---|")
    table = []
    for k in sorted({r["k"] for r in rows if r["integrator"] == "VELOCITY_VERLET"}):
        rk = {r["seed"]: r for r in rows if r["k"] == k and r["integrator"] == "VELOCITY_VERLET"}
        cpu = statistics.mean(r["cpu_s"] / (r["steps"] * r["particles"]) * 1e6 for r in rk.values())
        steps = statistics.mean(r["steps"] for r in rk.values())
        err = {q: statistics.mean(abs(rk[s][q] - ref[s][q]) for s in rk) for q in QUANTITIES}
        rel_v = statistics.mean(abs(rk[s]["v_at_tstar_m3"] / ref[s]["v_at_tstar_m3"] - 1)
                                for s in rk)
        rel_m = statistics.mean(abs(rk[s]["mean_moment_a_m2"] / ref[s]["mean_moment_a_m2"] - 1)
                                for s in rk)
        mark = " (derived)" if k == k_derived else (" (reference)" if k == 1 else "")
        print(f"| {k}{mark} | {cpu:.4f} | {steps:.0f} | {err['cake_porosity']:.4f} | "
              f"{err['structure_parameter']:.4f} | {rel_v:.2e} | {rel_m:.1e} |")
        table.append((k, cpu, err, rel_v))
    print("\nchaos floor (k = 1): | quantity | seed-to-seed sd | mean |BEEMAN - VV| |")
    print("|---|---|---|")
    for q in QUANTITIES:
        sd, integ = floors[q]
        print(f"| {q} | {sd:.4g} | {integ:.4g} |")
    return table, floors, k_derived


def plot(table, floors, k_derived, png):
    dat = png + ".dat"
    with open(dat, "w") as f:
        for k, cpu, err, rel_v in table:
            f.write(f"{k} {cpu} {err['cake_porosity']} {err['structure_parameter']} "
                    f"{err['v_at_tstar_m3']}\n")
    fp, fe, fv = (floors[q][1] for q in ["cake_porosity", "structure_parameter", "v_at_tstar_m3"])
    sp, se, sv = (floors[q][0] for q in ["cake_porosity", "structure_parameter", "v_at_tstar_m3"])
    script = f"""
set terminal pngcairo size 1100,480 font ',10'
set output '{png}'
set multiplot layout 1,2 title 'fig. 6 scene at 0.1 T to the stop condition: held far dipole part every k steps (derived k = {k_derived})'
set logscale x
set xlabel 'far interval k [steps]'
set key top left
set ylabel 'mean |error vs k = 1| / chaos floor (integrator swap)'
set logscale y
set arrow from {k_derived}, graph 0 to {k_derived}, graph 1 nohead dt 3 lc rgb 'gray'
set xrange [1.5:*]
plot '{dat}' u 1:($1>1?$3/{fp}:1/0) w lp pt 7 t 'cake porosity', \\
     '' u 1:($1>1?$4/{fe}:1/0) w lp pt 5 t 'E_S', \\
     '' u 1:($1>1?$5/{fv}:1/0) w lp pt 9 t 'V(t*)', \\
     1 w l dt 2 lc rgb 'black' t 'chaos floor (BEEMAN vs VV, k = 1)', \\
     {sp / fp} w l dt 4 lc rgb 'red' t 'seed-to-seed sd of porosity / floor'
unset logscale y
set xrange [*:*]
set ylabel 'cpu time per particle-step [us]'
set yrange [0:*]
plot '{dat}' u 1:2 w lp pt 7 lc rgb 'blue' t '0.1 T, split at the derived distance'
unset multiplot
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.remove(dat)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--seeds", default="6,7,8")
    ap.add_argument("--ks", default="1,4,8,D,2D,4D",
                    help="far intervals; D = the derived k, 2D = twice it")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/figures"))
    ap.add_argument("--plot-only", action="store_true")
    ap.add_argument("--reuse", default="",
                    help="directory of an earlier measurement: its finished runs are kept")
    args = ap.parse_args()
    csv_path = os.path.join(args.out, "field_cost_accuracy.csv")
    if not args.plot_only:
        measure(args, csv_path)
    table, floors, k_derived = summarise(csv_path)
    plot(table, floors, k_derived, FIG)


if __name__ == "__main__":
    main()
