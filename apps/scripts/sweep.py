#!/usr/bin/env python3
"""Runs one scene for each value of one entry and tabulates the results.

Usage:
    /usr/bin/python3 apps/scripts/sweep.py SCENE.prm --entry "Section/entry" --values v1,v2,...
        [--set "Section/entry=value"]... [--output DIR] [--fdem build/apps/fdem]

For each value, runs `fdem run SCENE --set ENTRY=VALUE [--set ...] --output DIR/<k>_<value> --quiet`
and writes
    DIR/sweep.csv   value, peak_load_N, peak_stress_Pa, displacement_at_peak_m, error_vs_test,
                    error_vs_paper_dem, first_break_class, first_break_mode, first_break_load_N,
                    broken_bonds, steps, wall_time_s, status
    DIR/sweep.png   peak load against the value (the test's and the paper's DEM peak as lines)
Several entries can be swept together by running the script once per combination with --set.
Exit status: 0 when every run completed, 1 otherwise (the CSV still lists every run).
"""

import argparse
import csv
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--entry", required=True, help='entry to vary, "Section/entry"')
    ap.add_argument("--values", required=True, help="comma-separated values")
    ap.add_argument("--set", action="append", default=[], help="extra override, repeatable")
    ap.add_argument("--output", default=None, help="directory (default results/sweep_<scene>_<entry>)")
    ap.add_argument("--fdem", default=os.path.join(os.path.dirname(__file__), "..", "..", "build", "apps", "fdem"))
    args = ap.parse_args()

    values = [v.strip() for v in args.values.split(",") if v.strip()]
    if not values:
        sys.exit("sweep.py: --values is empty")
    scene_name = os.path.splitext(os.path.basename(args.scene))[0]
    slug = args.entry.replace("/", "_").replace(" ", "_")
    out = args.output or os.path.join("results", "sweep_%s_%s" % (scene_name, slug))
    os.makedirs(out, exist_ok=True)

    rows = []
    ok = True
    for k, value in enumerate(values):
        run_dir = os.path.join(out, "%02d_%s" % (k, value.replace("/", "_")))
        cmd = [args.fdem, "run", args.scene, "--quiet", "--output", run_dir, "--set", "%s=%s" % (args.entry, value)]
        for s in args.set:
            cmd += ["--set", s]
        print("sweep: %s = %s" % (args.entry, value), flush=True)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        summary_path = os.path.join(run_dir, "summary.json")
        if proc.returncode != 0 or not os.path.exists(summary_path):
            ok = False
            sys.stderr.write(proc.stdout + proc.stderr)
            rows.append({"value": value, "status": "failed (exit %d)" % proc.returncode})
            continue
        with open(summary_path) as f:
            s = json.load(f)
        fb = s.get("first_break") or {}
        ref = s.get("reference") or {}
        rows.append({
            "value": value,
            "peak_load_N": s["peak_load_N"],
            "peak_stress_Pa": s["peak_stress_Pa"],
            "displacement_at_peak_m": s["displacement_at_peak_m"],
            "error_vs_test": ref.get("error_vs_test"),
            "error_vs_paper_dem": ref.get("error_vs_paper_dem"),
            "first_break_class": fb.get("class"),
            "first_break_mode": fb.get("mode"),
            "first_break_load_N": fb.get("load_N"),
            "broken_bonds": s["broken_bonds"]["total"],
            "steps": s["steps"],
            "wall_time_s": s["wall_time_s"],
            "status": s["status"],
        })
        print("  peak %.4g kN, first break %s %s at %s kN, %.0f s" % (
            s["peak_load_N"] / 1e3, fb.get("class"), fb.get("mode"),
            "%.4g" % (fb["load_N"] / 1e3) if fb else "-", s["wall_time_s"]), flush=True)
        test_ref, paper_ref = ref.get("test_peak_load_N"), ref.get("paper_dem_peak_load_N")

    fields = ["value", "peak_load_N", "peak_stress_Pa", "displacement_at_peak_m", "error_vs_test",
              "error_vs_paper_dem", "first_break_class", "first_break_mode", "first_break_load_N",
              "broken_bonds", "steps", "wall_time_s", "status"]
    csv_path = os.path.join(out, "sweep.csv")
    with open(csv_path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})
    os.replace(csv_path + ".tmp", csv_path)
    print("sweep: wrote", csv_path)

    done = [r for r in rows if "peak_load_N" in r]
    if done:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        try:
            x = [float(r["value"]) for r in done]
            numeric = True
        except ValueError:
            x = list(range(len(done)))
            numeric = False
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        ax.plot(x, [r["peak_load_N"] / 1e3 for r in done], "o-", label="model peak")
        if test_ref:
            ax.axhline(test_ref / 1e3, ls="--", color="k", label="test %.3g kN" % (test_ref / 1e3))
        if paper_ref:
            ax.axhline(paper_ref / 1e3, ls=":", color="tab:red", label="paper DEM %.3g kN" % (paper_ref / 1e3))
        if not numeric:
            ax.set_xticks(x)
            ax.set_xticklabels([r["value"] for r in done])
        ax.set_xlabel(args.entry)
        ax.set_ylabel("peak load (kN)")
        ax.set_title("%s: peak load against %s" % (scene_name, args.entry), fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        png = os.path.join(out, "sweep.png")
        fig.savefig(png, dpi=120)
        print("sweep: wrote", png)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
