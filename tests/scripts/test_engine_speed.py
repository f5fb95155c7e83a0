#!/usr/bin/env python3
"""apps/scripts/engine_speed.py with a stand-in dem_bench (Google Benchmark's JSON with made-up
rates, each benchmark repeated with one slow and one fast repetition) and a stand-in fdem: each row
takes the best repetition, every ratio is that of the best rates, the scenes' rows read their
summaries, and bad input (no --fdem with --scenes, no repetition, a failing or erroring benchmark)
exits non-zero without writing the table.

Usage: python3 tests/scripts/test_engine_speed.py   (ctest: scripts.engine_speed)
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "apps", "scripts", "engine_speed.py")

# Fast repetitions' rates (M bond updates per second); the slow ones are half of these.
RATES = {"reference_bond_kernel": 20.0, "plate_step_scalar/1": 25.0, "plate_step_scalar/2": 45.0,
         "plate_step/1": 50.0, "plate_step/2": 95.0, "plate_step_held/1": 40.0,
         "plate_step_held/2": 76.0}

FAKE_BENCH = r'''#!%s
import json, os, sys
rates = %r
mode = os.environ.get("FAKE_BENCH_MODE", "")
if mode == "fail":
    sys.exit(3)
rows = []
for name, rate in rates.items():
    for r in (0.5 * rate, rate):  # the slow repetition first
        row = {"name": name + "/real_time", "run_type": "iteration",
               "run_name": name + "/real_time",
               "bond_updates_per_second": r * 1e6, "real_time": 100.0 / r}
        if name != "reference_bond_kernel":
            row["bytes_per_particle"] = 517.4
        if name.startswith("plate_step_held"):  # 2000 of 4000 bonds held: half the updates
            row["held_bonds"] = 2000.0
            row["bonds"] = 4000.0
            row["real_time"] = 50.0 / r
        if mode == "error" and name == "plate_step/2":
            row["error_occurred"] = True
            row["error_message"] = "made-up error"
        rows.append(row)
    rows.append({"name": name + "/real_time_mean", "run_type": "aggregate",
                 "run_name": name + "/real_time",
                 "bond_updates_per_second": 1e12, "real_time": 1.0})
print(json.dumps({"benchmarks": rows}))
'''

FAKE_FDEM = r'''#!%s
import json, os, sys
args = sys.argv[1:]
out = args[args.index("--output") + 1]
scene = os.path.basename(args[1])
os.makedirs(out)
s = {"plate_longitudinal.prm": (61.4, 47374, 75220.0), "joint_e25.prm": (149.6, 105463, 16080.0)}
wall, steps, cap = s[scene]
if "Loading/grip velocity=1" in args:  # the faster grip: half the steps
    wall, steps, cap = 0.5 * wall, steps // 2, cap + 10.0
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump({"wall_time_s": wall, "steps": steps, "equilibrium_peak_load_N": cap}, f)
'''


class EngineSpeed(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.bench = os.path.join(self.dir, "dem_bench")
        self.fdem = os.path.join(self.dir, "fdem")
        for path, text in ((self.bench, FAKE_BENCH % (sys.executable, RATES)),
                           (self.fdem, FAKE_FDEM % sys.executable)):
            with open(path, "w") as f:
                f.write(text)
            os.chmod(path, 0o755)
        self.out = os.path.join(self.dir, "engine_speed.md")

    def run_script(self, *extra, mode=""):
        env = dict(os.environ, FAKE_BENCH_MODE=mode)
        return subprocess.run([sys.executable, SCRIPT, "--bench", self.bench, "--output",
                               self.out] + list(extra), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env)

    def test_best_repetition_and_ratios(self):
        r = self.run_script("--fdem", self.fdem, "--scenes", "--repetitions", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.out) as f:
            text = f.read()
        # the fast repetitions' rates, over the reference's fast 20 M
        self.assertIn("| `reference_bond_kernel` | 20.0 M | 1.00 | 5.00 | - |", text)
        self.assertIn("| `plate_step/1` | 50.0 M | 2.50 | 2.00 | 517 |", text)
        self.assertIn("| `plate_step/2` | 95.0 M | 4.75 | 1.05 | 517 |", text)
        # a held step visits half the bonds: its steps per second from its time, not its rate
        self.assertIn("| `plate_step_held/1` | 40.0 M | 4.00 | 1.25 | 517 |", text)
        self.assertIn("`plate_step_held` skips 2000 of the plate's 4000 bonds (inside its two 50 "
                      "mm clamped grips); the held steps over the others: 1.60 on one thread, "
                      "1.60 on two.", text)
        self.assertIn("Two threads over one: 1.90 (vector path), 1.80 (bond by bond); the vector "
                      "path over bond by bond: 2.00 on one thread, 2.11 on two.", text)
        self.assertIn("| `plate_longitudinal` as shipped | 61 s | 47374 | 75.22 kN |", text)
        self.assertIn("| `plate_longitudinal`, `Loading/grip velocity=1` | 31 s | 23687 | "
                      "75.23 kN |", text)
        self.assertIn("| `joint_e25` as shipped | 150 s | 105463 | 16.08 kN |", text)

    def test_without_scenes_no_scene_rows(self):
        r = self.run_script()
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.out) as f:
            self.assertNotIn("plate_longitudinal", f.read())

    def test_bad_input_writes_nothing(self):
        for extra, mode, said in ((["--scenes"], "", "--scenes needs --fdem"),
                                  (["--repetitions", "0"], "", "at least 1"),
                                  ([], "fail", "dem_bench failed"),
                                  ([], "error", "made-up error")):
            r = self.run_script(*extra, mode=mode)
            self.assertNotEqual(r.returncode, 0, (extra, mode))
            self.assertIn(said, r.stderr, (extra, mode))
            self.assertFalse(os.path.exists(self.out), (extra, mode))


if __name__ == "__main__":
    unittest.main()
