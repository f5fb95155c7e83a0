#!/usr/bin/env python3
"""The paper's interlaminar strength fit (its Section 4.2, Figs. 19 and 20) as a command.

Usage:
    /usr/bin/python3 apps/scripts/fit_interlaminar.py FIG19.csv FIG20.csv [--tolerance 0.03]

Reads the two sweeps that apps/scripts/joint_studies.sh writes (sweep.py's CSV: value, peak_load_N,
error_vs_test, ...):
  FIG19.csv  the 25 mm joint's capacity against the interlaminar normal strength sigma_nzz, the
             interlaminar shear strength out of the way (the paper: "sufficiently big to maintain
             integrity")
  FIG20.csv  the 40 mm joint's capacity against the interlaminar shear strength sigma_szz
and applies the paper's rule to each: the strength is the one whose capacity comes closest to the
joint's test ("comparable load capacity with the test results"). Where the whole sweep stays within
--tolerance (default 3 %, the run-to-run scatter of a brittle joint's peak) of its mean, the
capacity is flat in that strength and the test does not pin it: the script says so and keeps the
paper's value (60 MPa normal, 100 MPa shear). The paper reads its values off rising curves that
flatten (its Figs. 19 and 20); the sweeps show whether this model's curves do.

Prints the two fitted strengths, the capacities there against the tests, and the --set arguments
that run the scenes with them. Exit status 0, or 2 when a file or a column is missing or a sweep has
no completed run.
"""

import argparse
import csv
import sys


def read_sweep(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit("fit_interlaminar.py: %s: %s" % (path, e.strerror)) from None
    points = []
    for r in rows:
        for column in ("value", "peak_load_N", "status"):
            if column not in r:
                print("fit_interlaminar.py: %s has no column '%s'" % (path, column), file=sys.stderr)
                sys.exit(2)
        if r["status"] == "completed" and r["peak_load_N"]:
            points.append((float(r["value"]), float(r["peak_load_N"]),
                           float(r["error_vs_test"]) if r.get("error_vs_test") else None))
    if not points:
        print("fit_interlaminar.py: %s has no completed run" % path, file=sys.stderr)
        sys.exit(2)
    return sorted(points)


def fit(points, tolerance, paper_value):
    """(strength, capacity, error vs test, flat) by the rule above."""
    peaks = [p[1] for p in points]
    mean = sum(peaks) / len(peaks)
    flat = all(abs(p - mean) <= tolerance * mean for p in peaks)
    if flat:
        near = min(points, key=lambda p: abs(p[0] - paper_value))
        return paper_value, near[1], near[2], True
    with_error = [p for p in points if p[2] is not None]
    if not with_error:
        print("fit_interlaminar.py: the sweep has no error_vs_test (no Reference/test peak load)",
              file=sys.stderr)
        sys.exit(2)
    best = min(with_error, key=lambda p: abs(p[2]))
    return best[0], best[1], best[2], False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fig19")
    ap.add_argument("fig20")
    ap.add_argument("--tolerance", type=float, default=0.03)
    args = ap.parse_args()
    fits = []
    for label, path, entry, paper in (("sigma_nzz (Fig. 19, E = 25 mm)", args.fig19,
                                       "Bond strength/interlaminar/normal strength", 60e6),
                                      ("sigma_szz (Fig. 20, E = 40 mm)", args.fig20,
                                       "Bond strength/interlaminar/cohesion", 100e6)):
        points = read_sweep(path)
        value, peak, error, flat = fit(points, args.tolerance, paper)
        fits.append((entry, value))
        curve = ", ".join("%.0f MPa: %.2f kN" % (v / 1e6, p / 1e3) for v, p, _ in points)
        print("%s: %s" % (label, curve))
        if flat:
            print("  flat within %.0f %%: the test does not pin it; the paper's %.0f MPa kept" % (
                100 * args.tolerance, value / 1e6))
        else:
            print("  closest to the test: %.0f MPa, %.2f kN (%+.1f %%)" % (
                value / 1e6, peak / 1e3, 100 * error))
    print("run the scenes with them:")
    print("  " + " ".join('--set "%s=%g"' % f for f in fits))


if __name__ == "__main__":
    main()
