#!/usr/bin/env python3
"""apps/scripts/calibrate_strengths.py: its search for the strength at which a specimen reads its
test, on made-up curves whose answer is known by construction (a linear one, as the plain plates'
strength in sigma_n; one that rises and falls and tops out short of the target, as the holed
plate's Fig. 14; one that rises slowly and then steeply, as the holed plate against the xx
fracture energy).

Usage: python3 tests/scripts/test_calibrate_strengths.py   (ctest: scripts.calibrate_strengths)
"""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "apps", "scripts"))
import calibrate_strengths  # noqa: E402


def search(curve, start, target, first_factor=(0.8, 1.25), tolerance=0.01, runs=8):
    """The points the script would run, until within tolerance or it stops."""
    points = []
    value = start
    for _ in range(runs):
        points.append((value, curve(value)))
        if abs(points[-1][1] / target - 1) <= tolerance:
            break
        value = calibrate_strengths.next_value(points, target, first_factor)
        if value is None:
            break
    return points


class NextValue(unittest.TestCase):
    def test_linear_curve_takes_one_proportional_step(self):
        # strength proportional to sigma_n: the second run lands on it, to the six digits the
        # material file holds
        pts = search(lambda s: 0.9 * s, 330.0, 293.0)
        self.assertEqual(len(pts), 2)
        self.assertEqual(pts[-1][0], 325.556)

    def test_first_step_is_clamped(self):
        v = calibrate_strengths.next_value([(50.0, 10.0)], 21.6, (0.8, 1.25))
        self.assertAlmostEqual(v, 62.5)

    def test_bracket_interpolates(self):
        v = calibrate_strengths.next_value([(30.0, 18.0), (40.0, 22.0)], 21.0, (0.8, 1.25))
        self.assertAlmostEqual(v, 37.5)

    def test_curve_topping_out_short_of_the_target_stops_at_its_top(self):
        top, height = 40.0, 21.0
        curve = lambda s: height - 0.01 * (s - top) ** 2  # noqa: E731
        pts = search(curve, 50.0, 21.6)
        self.assertLess(max(c for _, c in pts), 21.6)
        best = max(pts, key=lambda p: p[1])
        self.assertLess(abs(best[0] - top), 1.0)
        self.assertLessEqual(len(pts), 8)

    def test_slow_then_steep_curve_is_reached_from_below(self):
        # like the holed plate against the xx fracture energy (kJ/m^2): flat, then rising
        curve = lambda g: 19.0 + (0.0 if g < 25.0 else 0.2 * (g - 25.0))  # noqa: E731
        pts = search(curve, 20.0, 21.6, first_factor=(0.5, 2.0))
        self.assertLessEqual(abs(pts[-1][1] / 21.6 - 1), 0.01)

    def test_values_stay_positive(self):
        v = calibrate_strengths.next_value([(2.0e3, 30.0), (4.0e3, 40.0)], 1.0, (0.8, 1.25))
        self.assertGreater(v, 0.0)



class Scans(unittest.TestCase):
    def test_a_scan_takes_its_own_runs_only_sorted(self):
        # rows as the chain writes them: step, scene, entry, value, capacity, test
        xy = "Bond strength/xy/normal strength"
        energy = "Bond strength/xx/fracture energy"
        rows = [("hole", "plate_hole", xy, 40e6, 19.2e3, 21.6e3),
                ("hole", "plate_hole", xy, 30e6, 17.8e3, 21.6e3),
                ("hole", "plate_hole", energy, 20e3, 19.3e3, 21.6e3),
                ("check", "plate_hole", "", "", 21.4e3, 21.6e3),
                ("xx", "plate_longitudinal", xy, 40e6, 75e3, 75e3)]
        self.assertEqual(calibrate_strengths.scan_points(rows, "hole", "plate_hole", xy),
                         [(30e6, 17.8e3, 21.6e3), (40e6, 19.2e3, 21.6e3)])
        self.assertEqual(calibrate_strengths.scan_points(
            rows, "interlaminar", "joint_e25", "Bond strength/interlaminar/normal strength"), [])



class Reuse(unittest.TestCase):
    """A run is reused only when every entry the scene, its includes and the --set give matches."""

    def setUp(self):
        import json
        import tempfile
        self.dir = tempfile.mkdtemp()
        with open(os.path.join(self.dir, "material.prm"), "w") as f:
            f.write("subsection Bond strength\n  subsection xx\n    set normal strength = 315.509e6"
                    "  # six digits\n  end\n  set calibrated ball radius = 0.64e-3\nend\n")
        self.scene = os.path.join(self.dir, "scene.prm")
        with open(self.scene, "w") as f:
            f.write("include material.prm\nsubsection Scene\n  set name = s\nend\n"
                    "subsection Output\n  set snapshots = 10\nend\n")
        # a summary as fdem writes it: every entry, the strength to full precision, no ball
        # radius entry (an older run), other output settings
        self.summary = os.path.join(self.dir, "summary.json")
        with open(self.summary, "w") as f:
            json.dump({"status": "completed", "parameters": {
                "Scene": {"name": "s"}, "Output": {"snapshots": "0"},
                "Bond strength": {"xx": {"normal strength": "315508846.6945753"},
                                  "interlaminar": {"cohesion": "100000000.0"}}}}, f)

    def test_the_same_entries_reuse_the_run(self):
        entries = calibrate_strengths.read_prm(self.scene)
        self.assertEqual(entries["Bond strength/xx/normal strength"], "315.509e6")
        self.assertEqual(calibrate_strengths.find_reusable(
            [self.summary], self.scene, ["Bond strength/interlaminar/cohesion=1e8"]), self.summary)

    def test_another_value_or_an_entry_the_run_lacks_runs_again(self):
        for sets in (["Bond strength/interlaminar/cohesion=6e7"],
                     ["Bond strength/xx/normal strength=316e6"],
                     ["Bond strength/xy/normal strength=40e6"]):
            self.assertIsNone(calibrate_strengths.find_reusable([self.summary], self.scene, sets))


if __name__ == "__main__":
    unittest.main()
