#!/usr/bin/env python3
"""apps/scripts/fit_interlaminar.py: the paper's rule (the knee of a rising curve that flattens)
on made-up sweeps whose answer is known by construction, and its errors on bad input.

Usage: python3 tests/scripts/test_fit_interlaminar.py   (ctest: scripts.fit_interlaminar)
"""

import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "apps", "scripts", "fit_interlaminar.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import fit_interlaminar  # noqa: E402

COLUMNS = ["value", "peak_load_N", "error_vs_test", "equilibrium_peak_load_N",
           "equilibrium_error_vs_test", "status"]


def write_sweep(path, curve, test, moving_factor=1.08, status="completed"):
    """A sweep CSV with the equilibrium capacities `curve` (strength -> N) against a test of
    `test` N; the moving grip's peak is `moving_factor` times higher (as the joints' grips are
    out of balance at it)."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, COLUMNS)
        w.writeheader()
        for value, load in curve:
            moving = moving_factor * load
            w.writerow({"value": "%g" % value, "peak_load_N": moving,
                        "error_vs_test": moving / test - 1, "equilibrium_peak_load_N": load,
                        "equilibrium_error_vs_test": load / test - 1, "status": status})


def run(*args):
    p = subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


# A Fig. 19 like curve: rises steeply to 60 MPa, then within 1 % (the paper's "maintains almost
# constantly afterwards"); and a Fig. 20 like one whose steep stage ends at 100 MPa.
RISING_19 = [(10e6, 11.0e3), (20e6, 13.5e3), (40e6, 15.6e3), (60e6, 16.5e3), (100e6, 16.6e3),
             (150e6, 16.45e3)]
RISING_20 = [(20e6, 12.0e3), (60e6, 15.0e3), (100e6, 17.0e3), (150e6, 17.3e3)]


class Knee(unittest.TestCase):
    def points(self, curve, test=16.8e3):
        return [(v, c, c / test - 1) for v, c in curve]

    def test_the_knee_is_where_the_curve_flattens(self):
        value, peak, error, how = fit_interlaminar.fit(self.points(RISING_19), 0.03, 60e6)
        self.assertEqual(how, "knee")
        self.assertEqual(value, 60e6)
        self.assertAlmostEqual(peak, 16.5e3)
        self.assertAlmostEqual(error, 16.5 / 16.8 - 1)

    def test_a_tighter_tolerance_moves_the_knee_on(self):
        # within 0.5 % only 100 and 150 MPa agree (16.6 and 16.45 kN are 0.9 % apart: no plateau
        # at 0.5 %); within 1 % the plateau starts at 60 MPa
        self.assertEqual(fit_interlaminar.fit(self.points(RISING_19), 0.01, 60e6)[0], 60e6)
        self.assertEqual(fit_interlaminar.fit(self.points(RISING_19), 0.005, 60e6)[3],
                         "no plateau")

    def test_a_flat_sweep_keeps_the_papers_value(self):
        flat = [(20e6, 16.0e3), (40e6, 16.2e3), (100e6, 16.1e3)]
        value, peak, _, how = fit_interlaminar.fit(self.points(flat), 0.03, 60e6)
        self.assertEqual(how, "flat")
        self.assertEqual(value, 60e6)
        self.assertAlmostEqual(peak, 16.2e3)  # the swept point nearest 60 MPa (40 MPa)

    def test_a_sweep_that_still_rises_has_no_plateau(self):
        still = [(20e6, 12.0e3), (60e6, 14.0e3), (100e6, 16.0e3)]
        value, _, _, how = fit_interlaminar.fit(self.points(still), 0.03, 100e6)
        self.assertEqual(how, "no plateau")
        self.assertEqual(value, 100e6)


class Command(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.fig19 = os.path.join(self.dir.name, "fig19.csv")
        self.fig20 = os.path.join(self.dir.name, "fig20.csv")
        write_sweep(self.fig19, RISING_19, 16.8e3)
        write_sweep(self.fig20, RISING_20, 17.1e3)

    def tearDown(self):
        self.dir.cleanup()

    def test_prints_the_fitted_strengths_as_sets(self):
        rc, out = run(self.fig19, self.fig20)
        self.assertEqual(rc, 0, out)
        self.assertIn('--set "Bond strength/interlaminar/normal strength=6e+07"', out)
        self.assertIn('--set "Bond strength/interlaminar/cohesion=1e+08"', out)
        self.assertIn("16.50 kN", out)  # the equilibrium reading by default

    def test_moving_reads_the_moving_grips_peak(self):
        rc, out = run(self.fig19, self.fig20, "--load", "moving")
        self.assertEqual(rc, 0, out)
        self.assertIn("%.2f kN" % (1.08 * 16.5), out)

    def test_a_missing_file_is_named_with_status_2(self):
        rc, out = run(os.path.join(self.dir.name, "none.csv"), self.fig20)
        self.assertEqual(rc, 2)
        self.assertIn("none.csv", out)
        self.assertNotIn("Traceback", out)

    def test_a_run_without_the_reading_is_named_with_status_2(self):
        with open(self.fig19) as f:
            rows = f.read().splitlines()
        cells = rows[2].split(",")
        cells[COLUMNS.index("equilibrium_peak_load_N")] = ""
        rows[2] = ",".join(cells)
        with open(self.fig19, "w") as f:
            f.write("\n".join(rows) + "\n")
        rc, out = run(self.fig19, self.fig20)
        self.assertEqual(rc, 2)
        self.assertIn("value 2e+07", out)
        self.assertIn("equilibrium_peak_load_N", out)
        self.assertEqual(run(self.fig19, self.fig20, "--load", "moving")[0], 0)

    def test_a_sweep_without_a_completed_run_is_refused(self):
        write_sweep(self.fig20, RISING_20, 17.1e3, status="failed (exit 1)")
        rc, out = run(self.fig19, self.fig20)
        self.assertEqual(rc, 2)
        self.assertIn("no completed run", out)


if __name__ == "__main__":
    unittest.main()
