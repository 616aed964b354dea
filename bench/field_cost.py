#!/usr/bin/env python3
"""field_cost.py: the cost of the magnetic field on the paper's fig. 6 scene, per
particle-step: scenes/paper-fig6-field-sweep/scene.json for 30000 steps at B = 0.1 T and
B = 0, one or more builds, every configuration once per round, alternating (the order
reversed on every other round, so that a drift in the machine's load hits all alike).

cpu time = user + sys of the child process (os.wait4, microseconds: GNU time's 10 ms
would quantise the ~0.25 s B = 0 run by 4 %). Per build it prints the per-round ratios
0.1 T / B = 0 and their median, the median cpu seconds and us per particle-step, and the
1-minute load average of every round (docs/performance/field-cost.md).

usage: bench/field_cost.py BUILD [BUILD...] [--rounds 7] [--steps 30000] [--b 0.1]
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes/paper-fig6-field-sweep/scene.json")


def cpu_seconds(cmd):
    """user + sys seconds of one run of cmd (its output discarded)."""
    with open(os.devnull, "wb") as null:
        p = subprocess.Popen(cmd, stdout=null, stderr=null)
        _, status, ru = os.wait4(p.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}")
    return ru.ru_utime + ru.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("builds", nargs="+")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--steps", type=int, default=30000)
    ap.add_argument("--b", default="0.1", help="the field of the magnetic runs [T]")
    args = ap.parse_args()
    out = tempfile.mkdtemp(prefix="field_cost_")
    configs = [(build, b) for build in args.builds for b in (args.b, "0")]
    cpu = {c: [] for c in configs}
    work = {}  # particle-steps of a run
    loads = []
    print("| round | load (1 min) | " + " | ".join(f"{b} T, {os.path.basename(os.path.normpath(x))} cpu s"
                                             for x, b in configs) + " |")
    print("|---|---|" + "---|" * len(configs))
    for r in range(args.rounds):
        load = open("/proc/loadavg").read().split()[0]
        loads.append(float(load))
        order = configs if r % 2 == 0 else configs[::-1]
        for build, b in order:
            sim = os.path.join(build, "bin/magfilt-sim")
            cmd = [sim, SCENE, "--set", f"magnetic.b_t={b}", "--set",
                   f"stop.max_steps={args.steps}", "--out", os.path.join(out, "run")]
            cpu[(build, b)].append(cpu_seconds(cmd))
            with open(os.path.join(out, "run", "result.json")) as f:
                res = json.load(f)
            work[(build, b)] = int(res["particles"]) * int(res["steps"])
        print(f"| {r + 1} | {load} | " + " | ".join(f"{cpu[c][-1]:.3f}" for c in configs) + " |")
    print(f"# load average over the rounds {min(loads)}-{max(loads)}")
    for build in args.builds:
        mag, zero = cpu[(build, args.b)], cpu[(build, "0")]
        ratios = [a / z for a, z in zip(mag, zero)]
        us_mag = 1e6 * statistics.median(mag) / work[(build, args.b)]
        us_zero = 1e6 * statistics.median(zero) / work[(build, "0")]
        print(f"# {build}: {args.b} T / B = 0 median {statistics.median(ratios):.2f}x "
              f"(rounds {min(ratios):.2f}-{max(ratios):.2f}); ratio of the medians per particle-step "
              f"{us_mag / us_zero:.2f}x; cpu median {statistics.median(mag):.3f} s "
              f"({us_mag:.4f} us per particle-step) against {statistics.median(zero):.3f} s "
              f"({us_zero:.4f} us)")


if __name__ == "__main__":
    main()
