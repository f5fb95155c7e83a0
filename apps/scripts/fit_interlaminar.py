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
and applies the paper's rule to each: the strength is the smallest one at which the capacity has
reached its flat stage, i.e. comes within --tolerance (default 3 %, the run-to-run scatter of a
brittle joint's peak) of the largest capacity of the sweep. The paper reads 60 MPa off its Fig. 19
and 100 MPa off its Fig. 20 that way (16.4 kN "and maintains almost constantly afterwards").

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


def onset_of_plateau(points, tolerance):
    """The smallest strength whose capacity is within `tolerance` of the sweep's largest."""
    top = max(p[1] for p in points)
    for value, peak, error in points:
        if peak >= (1.0 - tolerance) * top:
            return value, peak, error, top
    raise AssertionError("unreachable")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fig19")
    ap.add_argument("fig20")
    ap.add_argument("--tolerance", type=float, default=0.03)
    args = ap.parse_args()
    fits = []
    for label, path, entry in (("sigma_nzz (Fig. 19, E = 25 mm)", args.fig19,
                                "Bond strength/interlaminar/normal strength"),
                               ("sigma_szz (Fig. 20, E = 40 mm)", args.fig20,
                                "Bond strength/interlaminar/cohesion")):
        value, peak, error, top = onset_of_plateau(read_sweep(path), args.tolerance)
        fits.append((entry, value))
        print("%s = %.0f MPa: capacity %.2f kN (%s the test), flat stage up to %.2f kN" % (
            label, value / 1e6, peak / 1e3,
            "%+.1f %% against" % (100 * error) if error is not None else "no", top / 1e3))
    print("run the scenes with them:")
    print("  " + " ".join('--set "%s=%g"' % f for f in fits))


if __name__ == "__main__":
    main()
