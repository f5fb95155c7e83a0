#!/usr/bin/env python3
"""apps/scripts/sweep.py with a stand-in fdem (a script that records its calls and writes a
summary whose peak is 1 kN per unit of the swept value): the table lists each value's run,
--resume reuses a completed run with the same inputs, also one made under another index when a
value was inserted into the list, re-runs one whose inputs differ, and a failed run makes the
sweep exit 1.

Usage: python3 tests/scripts/test_sweep.py   (ctest: scripts.sweep)
"""

import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "apps", "scripts", "sweep.py")

# The stand-in: `fdem run SCENE --quiet --output DIR --set K=V ...`; it appends "DIR" to
# calls.txt beside itself, fails (exit 3, no summary) for the value 13, and otherwise writes
# DIR/summary.json with the --set entries as read (nested like fdem's "parameters").
FAKE_FDEM = r'''#!%s
import json, os, sys
args = sys.argv[1:]
out = args[args.index("--output") + 1]
sets = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "calls.txt"), "a") as f:
    f.write(os.path.basename(out) + "\n")
params = {"Loading": {"grip velocity": {"value": "0.5"}}}
value = None
for item in sets:
    key, _, v = item.partition("=")
    section, entry = key.split("/")
    params.setdefault(section, {})[entry] = {"value": v}
    if section == "Sweep":
        value = float(v)
if value == 13:
    sys.exit(3)
os.makedirs(out, exist_ok=True)
summary = {"status": "completed", "parameters": params, "peak_load_N": 1e3 * value,
           "peak_stress_Pa": 1e3 * value / 1e-4, "displacement_at_peak_m": 1e-3,
           "reference": {"test_peak_load_N": 2e3, "error_vs_test": value / 2 - 1},
           "broken_bonds": {"total": 7}, "steps": 100, "wall_time_s": 1.5}
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(summary, f)
''' % sys.executable


class Sweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.fdem = os.path.join(self.dir, "fdem")
        with open(self.fdem, "w") as f:
            f.write(FAKE_FDEM)
        os.chmod(self.fdem, 0o755)
        self.out = os.path.join(self.dir, "study")
        self.scene = os.path.join(self.dir, "scene.prm")
        open(self.scene, "w").close()

    def tearDown(self):
        self.tmp.cleanup()

    def sweep(self, values, *extra):
        calls = os.path.join(self.dir, "calls.txt")
        if os.path.exists(calls):
            os.remove(calls)
        p = subprocess.run([sys.executable, SCRIPT, self.scene, "--entry", "Sweep/x", "--values",
                            values, "--output", self.out, "--fdem", self.fdem] + list(extra),
                           capture_output=True, text=True)
        ran = open(calls).read().split() if os.path.exists(calls) else []
        with open(os.path.join(self.out, "sweep.csv")) as f:
            rows = list(csv.DictReader(f))
        return p.returncode, ran, rows, p.stdout + p.stderr

    def test_each_value_runs_and_is_tabulated(self):
        rc, ran, rows, log = self.sweep("1,2")
        self.assertEqual(rc, 0, log)
        self.assertEqual(ran, ["00_1", "01_2"])
        self.assertEqual([r["value"] for r in rows], ["1", "2"])
        self.assertEqual([float(r["peak_load_N"]) for r in rows], [1e3, 2e3])
        self.assertEqual([float(r["error_vs_test"]) for r in rows], [-0.5, 0.0])
        self.assertTrue(os.path.exists(os.path.join(self.out, "sweep.png")))
        self.assertTrue(os.path.exists(os.path.join(self.out, "sweep.md")))

    def test_resume_reuses_completed_runs_with_the_same_inputs(self):
        self.sweep("1,2")
        rc, ran, rows, log = self.sweep("1,2", "--resume")
        self.assertEqual(rc, 0, log)
        self.assertEqual(ran, [])
        self.assertEqual([float(r["peak_load_N"]) for r in rows], [1e3, 2e3])

    def test_resume_after_a_value_is_inserted_runs_only_the_new_one(self):
        self.sweep("1,2")
        rc, ran, rows, log = self.sweep("0.5,1,2", "--resume")
        self.assertEqual(rc, 0, log)
        self.assertEqual(ran, ["00_0.5"])
        self.assertEqual([float(r["peak_load_N"]) for r in rows], [500.0, 1e3, 2e3])
        self.assertIn("reused: %s" % os.path.join(self.out, "00_1"), log)

    def test_resume_reruns_a_run_whose_inputs_differ(self):
        self.sweep("1,2")
        rc, ran, rows, log = self.sweep("1,2", "--resume", "--set", "Loading/grip velocity=0.25")
        self.assertEqual(rc, 0, log)
        self.assertEqual(ran, ["00_1", "01_2"])

    def test_without_resume_every_value_runs_again(self):
        self.sweep("1,2")
        rc, ran, rows, log = self.sweep("1,2")
        self.assertEqual(ran, ["00_1", "01_2"])

    def test_a_failed_run_is_listed_and_the_sweep_exits_1(self):
        rc, ran, rows, log = self.sweep("1,13")
        self.assertEqual(rc, 1, log)
        self.assertEqual(rows[1]["status"], "failed (exit 3)")
        self.assertEqual(float(rows[0]["peak_load_N"]), 1e3)


if __name__ == "__main__":
    unittest.main()
