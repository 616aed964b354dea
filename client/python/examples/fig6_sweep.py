#!/usr/bin/env python3
"""The paper's fig. 6 field sweep through magfiltd: cake porosity and structure parameter
E_S against the applied field, one job per field strength, run by the daemon.

usage: fig6_sweep.py [--server 127.0.0.1:50051] [--fields 0 0.02 0.1 0.5] [--csv OUT.csv]
(the token comes from $MAGFILT_TOKEN when the daemon wants one). Prints one row per field
as the jobs end; the columns are Result fields (SI units, proto names).
"""

import argparse
import csv
import pathlib
import sys

here = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(here.parent))
from magfilt_client import Client  # noqa: E402

SCENE = here.parents[2] / "scenes" / "paper-fig6-field-sweep" / "scene.json"
COLUMNS = ["cake_porosity", "cake_porosity_bulk", "structure_parameter", "tortuosity",
           "alpha_fit_m_per_kg", "t_end_s"]

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--server", default="127.0.0.1:50051")
ap.add_argument("--fields", type=float, nargs="+", default=[0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5])
ap.add_argument("--csv", help="write the table here too")
a = ap.parse_args()

with Client(a.server) as c:
    jobs = {b: c.submit(SCENE, set={"magnetic.b_t": b}, name=f"fig. 6 at B = {b:g} T") for b in a.fields}
    print("B_T," + ",".join(COLUMNS))
    rows = []
    for b, job in jobs.items():
        c.wait(job)
        r = c.result(job)
        row = {"B_T": b, **{k: r.get(k, r.get("metrics", {}).get(k, "")) for k in COLUMNS}}
        rows.append(row)
        print(",".join(str(row[k]) for k in ["B_T"] + COLUMNS), flush=True)
if a.csv:
    with open(a.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["B_T"] + COLUMNS)
        w.writeheader()
        w.writerows(rows)
