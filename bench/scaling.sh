#!/usr/bin/env bash
# scaling.sh: time per particle-step and peak memory from 1e3 to 1e6 particles, one
# thread, the contact physics of bench/settle.json placed by magfilt itself (random
# sequential addition at solids fraction 0.15, the box growing sideways with N, so every
# N is the same suspension). every N runs the same K steps (the same physical interval,
# K dt = 0.2 ms: the same state at every N; a longer run at small N would let that bed
# reach the floor and measure a denser state). each N runs --explain (compile with the
# placement), then R rounds of 1 step (set-up: placement, lists, output files) and K + 1
# steps, alternating, R large enough for 2e7 particle-steps; the difference of their cpu
# times (the child's user + sys, to the microsecond) over R N K is the cost of a
# particle-step. the state stored in cell order and by id (identical results, checked).
# the mean coordination number of the end state (contacts per particle) is printed
# beside, to show the sizes measured the same state. peak RSS (spatial) of the K-step run.
# the sizes run in P passes (the order reversed every other pass; by id in the first
# only): this virtual machine's cores change speed by up to 1.4x within minutes, so the
# spread of one pass (its largest over its smallest cost) compares sizes measured minutes
# apart, not hours; the summary gives each size's median and the median spread of a pass.
# usage: bench/scaling.sh [BUILD_DIR] [N...]      (default: build 1000 10000 100000 1000000)
#        K=STEPS P=PASSES bench/scaling.sh ...     (default K=1000, P=3)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 10000 100000 1000000)
sim=$(cd "$build" && pwd)/bin/magfilt-sim
work=$(mktemp -d /tmp/magfilt-scaling.XXXXXX)
echo "# magfilt $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?'); work dir $work"
echo "# reproduce: K=${K:-1000} P=${P:-3} bench/scaling.sh $build ${sizes[*]}"
exec python3 - "$here/settle.json" "$sim" "$work" "${K:-1000}" "${P:-3}" "${sizes[@]}" <<'PY'
import json, math, os, statistics, subprocess, sys

settle, sim, work, k, passes = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
sizes = [int(a) for a in sys.argv[6:]]


def run(args, out):
    """cpu seconds (user + sys) and peak RSS [kB] of one magfilt-sim run"""
    p = subprocess.Popen([sim] + args + ["--out", out], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
    _, status, ru = os.wait4(p.pid, 0)
    err = p.stderr.read().decode()
    p.stderr.close()
    if status != 0:
        sys.exit("magfilt-sim failed: %s\n%s" % (" ".join(args), err))
    return ru.ru_utime + ru.ru_stime, ru.ru_maxrss


def coordination(path, lx, ly):
    """contacts per particle in particles.csv (periodic in x and y), on a cell grid"""
    import csv
    rows = list(csv.DictReader(open(path)))
    pts = [(float(r["x_m"]), float(r["y_m"]), float(r["z_m"]), float(r["diameter_m"])) for r in rows]
    h = max(p[3] for p in pts)
    nx, ny = max(1, int(lx / h)), max(1, int(ly / h))
    cells = {}
    for i, (x, y, z, d) in enumerate(pts):
        cells.setdefault((int(x % lx / lx * nx) % nx, int(y % ly / ly * ny) % ny, int(z // h)), []).append(i)
    touching = 0
    for (cx, cy, cz), members in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    other = cells.get(((cx + dx) % nx, (cy + dy) % ny, cz + dz), [])
                    for i in members:
                        xi, yi, zi, di = pts[i]
                        for j in other:
                            if j <= i:
                                continue
                            xj, yj, zj, dj = pts[j]
                            ex = (xi - xj + lx / 2) % lx - lx / 2
                            ey = (yi - yj + ly / 2) % ly - ly / 2
                            if ex * ex + ey * ey + (zi - zj) ** 2 < (0.5 * (di + dj)) ** 2:
                                touching += 1
    return 2.0 * touching / len(pts)


print("| pass | N | steps K | rounds R | compile + placement cpu s | set-up cpu s (1 step) | cpu s (K + 1 steps), spatial / by id | us per particle-step, spatial / by id | contacts per particle at the end | peak RSS MB | bytes per particle | load (1 min) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
cost = {n: [] for n in sizes}  # us per particle-step (spatial), one per pass
rss_of = {}
for ps in range(passes):
  for n in (sizes if ps % 2 == 0 else sizes[::-1]):
    side = 20 * 1e-5 * (n / 2000) ** 0.5
    s = json.load(open(settle))
    s.pop("bench")
    s["name"] = "scaling: %d spheres" % n
    s["domain"] = {"lx_m": side, "ly_m": side}
    s["particles"].update({"count": n, "solids_volume_fraction": 0.15, "seed": 1})
    s["numerics"].update({"dt_s": 2e-7, "sample_interval_s": 1.0})
    s["stop"] = {"end_time_s": 1.0}
    scene = os.path.join(work, "n%d.json" % n)
    json.dump(s, open(scene, "w"))
    load = open("/proc/loadavg").read().split()[0]
    rounds = max(1, math.ceil(2e7 / (n * k)))
    compile_cpu, _ = run([scene, "--explain"], os.path.join(work, "explain"))
    orders = ["SPATIAL", "BY_ID"] if ps == 0 else ["SPATIAL"]
    one, many, rss = 0.0, {o: 0.0 for o in orders}, 0
    for r in range(rounds):
        # alternating: the set-up and the K-step runs in turn, the order swapped each round
        jobs = [("1", None)] + [("K", o) for o in orders]
        for what, order in (jobs if r % 2 == 0 else jobs[::-1]):
            if what == "1":
                c, _ = run([scene, "--set", "stop.max_steps=1"], os.path.join(work, "o1"))
                one += c
            else:
                c, m = run([scene, "--set", "stop.max_steps=%d" % (k + 1), "--set",
                            "numerics.particle_storage=STORAGE_" + order],
                           os.path.join(work, "ok" + order))
                many[order] += c
                if order == "SPATIAL":
                    rss = max(rss, m)
    if ps == 0:
        a = open(os.path.join(work, "okSPATIAL", "particles.csv")).read()
        if a != open(os.path.join(work, "okBY_ID", "particles.csv")).read():
            sys.exit("the two storage orders gave different particles: the comparison is void")
    us = {o: (many[o] - one) / (rounds * n * k) * 1e6 for o in many}
    cost[n].append(us["SPATIAL"])
    # the first pass only, sizes ascending: a child's peak RSS includes this process's at
    # its fork (Linux keeps the high-water mark across exec), and the coordination of a
    # large N grows this process
    if ps == 0:
        rss_of[n] = rss
        z = "%.3f" % coordination(os.path.join(work, "okSPATIAL", "particles.csv"), side, side)
        mem = "%.0f | %.0f" % (rss / 1024, rss * 1024 / n)
    else:
        z, mem = "(pass 1)", "(pass 1) | (pass 1)"
    print("| %d | %d | %d | %d | %.2f | %.3f | %s | %s | %s | %s | %s |" % (
        ps + 1, n, k, rounds, compile_cpu, one / rounds,
        " / ".join("%.2f" % (many[o] / rounds) for o in orders),
        " / ".join("%.4f" % us[o] for o in orders), z, mem, load), flush=True)
spread = [max(cost[n][p] for n in sizes) / min(cost[n][p] for n in sizes) for p in range(passes)]
print("# per size, median over %d passes: " % passes + ", ".join(
    "%d: %.4f us (%s), %.0f B per particle" % (n, statistics.median(cost[n]),
                                               " ".join("%.4f" % c for c in cost[n]),
                                               rss_of[n] * 1024 / n) for n in sizes))
print("# spread of a pass (largest / smallest cost): %s; median %.2fx; of the medians %.2fx" % (
    " ".join("%.2f" % x for x in spread), statistics.median(spread),
    max(statistics.median(cost[n]) for n in sizes) / min(statistics.median(cost[n]) for n in sizes)))
PY
