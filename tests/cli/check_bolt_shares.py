#!/usr/bin/python3
"""Runs a multi-bolt joint scene elastically and checks how its bolts share the load at the end of
the run (summary.json joint.bolt_loads.shares_at_peak: the shares at the largest load, the last
step of an elastic run) against the classical spring estimate beside it
(joint.bolt_loads.spring_estimate_shares): each end column's bolts within --bound (absolute) of
the estimate, and every inner column's bolt carrying less than each end bolt (the estimate's
ordering, which even shares fail). Prints every bolt's share, the estimate and the part of the
moving grip's load the bolts carry (the rest crosses the lap by friction).

usage: check_bolt_shares.py FDEM SCENE WORKDIR [--bound 0.02] [--set S/E=V]...
"""
import argparse
import json
import os
import shutil
import subprocess
import sys


def main():
    p = argparse.ArgumentParser()
    p.add_argument("fdem")
    p.add_argument("scene")
    p.add_argument("workdir")
    p.add_argument("--bound", type=float, default=0.02)
    p.add_argument("--set", action="append", default=[])
    a = p.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    out = os.path.join(a.workdir, "run")
    cmd = [a.fdem, "run", a.scene, "--output", out, "--quiet", "--set", "Output/snapshots=0",
           "--set", "Output/plots=false"]
    for s in a.set:
        cmd += ["--set", s]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(r.stdout, end="")
    # an elastic run ends at its displacement limit: completed, exit 0
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    loads = s["joint"]["bolt_loads"]
    model, estimate = loads["shares_at_peak"], loads["spring_estimate_shares"]
    failures = []
    if s["broken_bonds"]["total"] != 0:
        failures.append(f"{s['broken_bonds']['total']} bonds broke: the run was not elastic")
    xs = sorted({round(b["axis_m"][0], 9) for b in s["joint"]["bolts"]})
    column = [xs.index(round(b["axis_m"][0], 9)) for b in s["joint"]["bolts"]]
    end = [c in (0, len(xs) - 1) for c in column]
    for k, (m, e) in enumerate(zip(model, estimate)):
        kind = "end" if end[k] else "inner"
        print(f"bolt {k} ({kind} column {column[k]}): share {m:.4f}, spring estimate {e:.4f} "
              f"({m - e:+.4f}" + (f", bound {a.bound:g})" if end[k] else ")"))
        if end[k] and not abs(m - e) <= a.bound:
            failures.append(f"bolt {k}")
    least_end = min(m for m, is_end in zip(model, end) if is_end)
    for k, m in enumerate(model):
        if not end[k] and not m < least_end:
            failures.append(f"inner bolt {k} carries as much as an end bolt")
    carried = sum(loads["at_peak_N"]) / s["peak_load_N"]
    print(f"the bolts carry {carried:.4f} of the moving grip's load at its peak")
    if failures:
        sys.exit("bolt shares: " + ", ".join(failures) + " out of bounds")


if __name__ == "__main__":
    main()
