#!/usr/bin/env python3
"""The paper's interlaminar strength fit (its Section 4.2, Figs. 19 and 20) as a command.

Usage:
    /usr/bin/python3 apps/scripts/fit_interlaminar.py FIG19.csv FIG20.csv [--tolerance 0.03]
        [--load equilibrium|moving]

Reads the two sweeps that apps/scripts/joint_studies.sh writes (sweep.py's CSV: value, peak_load_N,
error_vs_test, equilibrium_peak_load_N, equilibrium_error_vs_test, ...):
  FIG19.csv  the 25 mm joint's capacity against the interlaminar normal strength sigma_nzz, the
             interlaminar shear strength out of the way (the paper: "sufficiently big to maintain
             integrity")
  FIG20.csv  the 40 mm joint's capacity against the interlaminar shear strength sigma_szz
and applies the paper's rule to each. The paper reads its strengths off rising curves that flatten:
"when sigma_nzz increases to 60 MPa, the tension capacity reaches 16.4 kN and maintains almost
constantly afterwards. By taken this value ..." (Fig. 19), and for Fig. 20 a steep stage, where the
strength prevents delamination, then a flat one. So the fitted strength is the knee: the smallest
swept strength from which on every capacity stays within --tolerance (default 3 %, the run-to-run
scatter of a joint's peak) of the plateau (the largest capacity there); its capacity is then
compared with the test. Two cases are said as such: a sweep flat from its first point does not pin
the strength (the paper's value, 60 MPa normal or 100 MPa shear, is kept), and a sweep whose
capacity still changes by more than that at its last point has no plateau (its last value is
printed, marked, and the sweep should be extended). The swept point closest to the test is
printed beside the knee.

--load picks the capacity: `equilibrium` (the default) the equilibrium reading, the mean of both
grips' reactions over one wave transit, which the joint scenes report as their capacity (the
joints' grips differ at the moving grip's peak: docs/validation/quasi_static.md); `moving`
the moving grip's own peak (peak_load_N), for sweeps made before fdem wrote the reading.

Prints the two fitted strengths, the capacities there against the tests, and the --set arguments
that run the scenes with them. Exit status 0, or 2 when a file or a column is missing or a sweep has
no completed run.
"""

import argparse
import csv
import sys


LOAD_COLUMNS = {"equilibrium": ("equilibrium_peak_load_N", "equilibrium_error_vs_test"),
                "moving": ("peak_load_N", "error_vs_test")}


def read_sweep(path, load):
    """Sorted (strength, capacity, error vs test or None) of the sweep's completed runs."""
    load_column, error_column = LOAD_COLUMNS[load]
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print("fit_interlaminar.py: %s: %s" % (path, e.strerror), file=sys.stderr)
        sys.exit(2)
    points = []
    for r in rows:
        for column in ("value", load_column, "status"):
            if column not in r:
                print("fit_interlaminar.py: %s has no column '%s'" % (path, column),
                      file=sys.stderr)
                sys.exit(2)
        if r["status"] != "completed":
            continue
        if not r[load_column]:
            print("fit_interlaminar.py: %s: the run at value %s has no %s (made before fdem wrote "
                  "it?); --load moving fits the moving grip's peak"
                  % (path, r["value"], load_column), file=sys.stderr)
            sys.exit(2)
        points.append((float(r["value"]), float(r[load_column]),
                       float(r[error_column]) if r.get(error_column) else None))
    if not points:
        print("fit_interlaminar.py: %s has no completed run" % path, file=sys.stderr)
        sys.exit(2)
    return sorted(points)


def knee(points, tolerance):
    """Index of the first point from which on every capacity is within `tolerance` of the largest
    capacity from there on (the plateau)."""
    for i in range(len(points)):
        plateau = max(p[1] for p in points[i:])
        if all(p[1] >= (1.0 - tolerance) * plateau for p in points[i:]):
            return i
    return len(points) - 1  # not reached: the last point alone is within tolerance of itself


def fit(points, tolerance, paper_value):
    """(strength, capacity, error vs test, how) by the rule above; how is 'knee', 'flat' (the
    paper's value kept, the capacity that of the swept point nearest it) or 'no plateau'."""
    i = knee(points, tolerance)
    if i == 0 and len(points) > 1:
        near = min(points, key=lambda p: abs(p[0] - paper_value))
        return paper_value, near[1], near[2], "flat"
    how = "no plateau" if i == len(points) - 1 else "knee"
    return points[i][0], points[i][1], points[i][2], how


def closest_to_test(points):
    with_error = [p for p in points if p[2] is not None]
    return min(with_error, key=lambda p: abs(p[2])) if with_error else None


def percent(error):
    return "%+.1f %%" % (100 * error) if error is not None else "no test value"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fig19")
    ap.add_argument("fig20")
    ap.add_argument("--tolerance", type=float, default=0.03)
    ap.add_argument("--load", choices=sorted(LOAD_COLUMNS), default="equilibrium",
                    help="the capacity fitted: the equilibrium reading (default) or the moving "
                         "grip's peak")
    args = ap.parse_args()
    fits = []
    for label, path, entry, paper in (("sigma_nzz (Fig. 19, E = 25 mm)", args.fig19,
                                       "Bond strength/interlaminar/normal strength", 60e6),
                                      ("sigma_szz (Fig. 20, E = 40 mm)", args.fig20,
                                       "Bond strength/interlaminar/cohesion", 100e6)):
        points = read_sweep(path, args.load)
        value, peak, error, how = fit(points, args.tolerance, paper)
        fits.append((entry, value))
        curve = ", ".join("%.0f MPa: %.2f kN" % (v / 1e6, p / 1e3) for v, p, _ in points)
        print("%s: %s" % (label, curve))
        if how == "flat":
            print("  flat within %.0f %% from the first point: the sweep does not pin it; the "
                  "paper's %.0f MPa kept (%.2f kN, %s against the test)" % (
                      100 * args.tolerance, value / 1e6, peak / 1e3, percent(error)))
        elif how == "no plateau":
            print("  no plateau within the sweep: the capacity still changes by more than %.0f %% "
                  "at its last point (%.0f MPa, %.2f kN, %s against the test); extend it" % (
                      100 * args.tolerance, value / 1e6, peak / 1e3, percent(error)))
        else:
            first = points[0][1]
            print("  knee (flat within %.0f %% from there on; the capacity %s %.1f %% up to it): "
                  "%.0f MPa, %.2f kN, %s against the test" % (
                      100 * args.tolerance, "rises" if peak >= first else "falls",
                      100 * abs(peak - first) / first, value / 1e6, peak / 1e3, percent(error)))
        near = closest_to_test(points)
        if near is not None:
            print("  closest to the test: %.0f MPa, %.2f kN (%s)" % (
                near[0] / 1e6, near[1] / 1e3, percent(near[2])))
    print("run the scenes with them:")
    print("  " + " ".join('--set "%s=%g"' % f for f in fits))


if __name__ == "__main__":
    main()
