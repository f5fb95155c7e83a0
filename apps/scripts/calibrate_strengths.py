#!/usr/bin/env python3
"""The paper's strength calibration (its Sections 3.3 and 3.4) as a command.

Usage:
    /usr/bin/python3 apps/scripts/calibrate_strengths.py [--scenes DIR] [--set "S/e=v"]...
        [--tolerance 0.01] [--output DIR] [--fdem build/apps/fdem]

Fits, in the paper's order,
  1. Bond strength/xx/normal strength  to the longitudinal plate's test strength (293.0 MPa),
  2. Bond strength/yy/normal strength  to the transverse plate's test strength   (95.4 MPa),
  3. Bond strength/xy/normal strength  to the holed plate's test capacity        (21.6 kN),
each by secant iterations on the scene's peak (the paper finds plate strength linear in
sigma_nxx and sigma_nyy, its Fig. 13, and the holed-plate capacity rising with sigma_nxy on the
branch where the xy bonds break first, its Fig. 14), starting from the paper's Table 3. Each fitted
strength is carried into the next fit. The targets are the scenes' `Reference/test peak load`.
Every run is a full `fdem run`; `--set` applies to all of them (e.g. the grip mode, beta, or a
coarser lattice for a quick look).

Writes DIR/calibration.csv (one row per run: step, entry, value, peak, target, relative error),
DIR/fitted_strengths.prm (a Bond strength subsection to include in a scene) and prints a table of
the fitted strengths against the paper's Table 3. Exit status 0 when every fit is within the
tolerance, 1 otherwise.
"""

import argparse
import json
import os
import subprocess
import sys

TABLE3 = {"xx": 330e6, "yy": 55e6, "xy": 50e6}
FITS = [("plate_longitudinal", "xx"), ("plate_transverse", "yy"), ("plate_hole", "xy")]


def run(fdem, scene, sets, out):
    cmd = [fdem, "run", scene, "--quiet", "--output", out]
    for s in sets:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    path = os.path.join(out, "summary.json")
    if proc.returncode != 0 or not os.path.exists(path):
        sys.stderr.write(proc.stdout + proc.stderr)
        raise SystemExit("calibrate_strengths.py: fdem run %s failed" % scene)
    with open(path) as f:
        return json.load(f)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default=os.path.join(here, "..", "scenes"))
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tolerance", type=float, default=0.01, help="relative, on the peak (default 0.01)")
    ap.add_argument("--max-runs", type=int, default=6, help="per strength")
    ap.add_argument("--output", default=os.path.join("results", "strength_calibration"))
    ap.add_argument("--fdem", default=os.path.join(here, "..", "..", "build", "apps", "fdem"))
    args = ap.parse_args()
    os.makedirs(args.output, exist_ok=True)

    fitted = {}
    rows = []
    ok = True
    for scene_name, cls in FITS:
        scene = os.path.join(args.scenes, scene_name + ".prm")
        entry = "Bond strength/%s/normal strength" % cls
        carried = ["Bond strength/%s/normal strength=%r" % (c, v) for c, v in fitted.items()]
        history = []  # (strength, peak)
        value = TABLE3[cls]
        target = None
        for k in range(args.max_runs):
            out = os.path.join(args.output, "%s_%d" % (scene_name, k))
            s = run(args.fdem, scene, args.set + carried + ["%s=%r" % (entry, value)], out)
            target = s["reference"]["test_peak_load_N"]
            if not target:
                raise SystemExit("calibrate_strengths.py: %s has no Reference/test peak load" % scene)
            peak = s["peak_load_N"]
            err = peak / target - 1.0
            rows.append((scene_name, entry, value, peak, target, err))
            print("%-20s %-34s %10.4g Pa -> peak %8.4g kN (target %.4g kN, %+.2f %%)" % (
                scene_name, entry, value, peak / 1e3, target / 1e3, 100 * err), flush=True)
            history.append((value, peak))
            if abs(err) <= args.tolerance:
                break
            if len(history) == 1:
                new = value * target / peak  # proportional: peak ~ strength
            else:
                (s0, p0), (s1, p1) = history[-2], history[-1]
                new = s1 + (target - p1) * (s1 - s0) / (p1 - p0) if p1 != p0 else s1 * target / p1
            value = max(1e5, new)
        else:
            ok = False
        # the fit, or (when the peak cannot reach the target, e.g. on top of the holed plate's
        # non-monotonic xy curve, the paper's Fig. 14) the best try
        best = min((r for r in rows if r[1] == entry), key=lambda r: abs(r[5]))
        fitted[cls] = best[2]

    with open(os.path.join(args.output, "calibration.csv"), "w") as f:
        f.write("scene,entry,value_Pa,peak_load_N,target_N,relative_error\n")
        for r in rows:
            f.write("%s,%s,%r,%r,%r,%r\n" % r)
    with open(os.path.join(args.output, "fitted_strengths.prm"), "w") as f:
        f.write("# Bond strengths fitted by apps/scripts/calibrate_strengths.py to the paper's tests\n")
        f.write("# (with: %s)\n" % (" ".join(args.set) or "the scenes as shipped"))
        f.write("subsection Bond strength\n")
        for cls, v in fitted.items():
            f.write("  subsection %s\n    set normal strength = %.6g\n  end\n" % (cls, v))
        f.write("end\n")
    print("\nfitted strengths against the paper's Table 3:")
    for cls, v in fitted.items():
        print("  sigma_n%s = %7.2f MPa   (Table 3: %5.1f MPa, %+.1f %%)" % (
            cls, v / 1e6, TABLE3[cls] / 1e6, 100 * (v / TABLE3[cls] - 1)))
    print("wrote", os.path.join(args.output, "calibration.csv"), "and fitted_strengths.prm")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
