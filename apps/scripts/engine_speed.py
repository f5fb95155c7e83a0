#!/usr/bin/env python3
"""The particle engine's speed on this machine, as one table: dem_bench's rates and, with
--scenes, the time to failure of the shipped plate_longitudinal and joint_e25.

Runs `dem_bench` with repetitions in random interleaving (the machine is shared: each row takes
the best of the repetitions, the least disturbed) and writes a Markdown table to --output:
  - reference_bond_kernel: the plain serial kernel (apps/bench/reference_bond_kernel.h);
  - plate_step_scalar/1, /2: the engine bond by bond (SimulationSettings::vector_bonds = false);
  - plate_step/1, /2: the engine's vector path, every bond updated as in the reference;
  - plate_step_held/1, /2: the engine as the scenes run it, the bonds held at rest inside the
    bench plate's clamped grips skipped (SimulationSettings::skip_held_bonds);
with bond updates per second (the bonds visited), each row's steps per second over the
reference's, the two-thread speed-up and the bytes per particle. With --scenes it also runs `fdem run` on the two scenes (two threads, plots
off) as shipped, and plate_longitudinal with the faster grip its scene offers
(`Loading/grip velocity=1`: docs/validation/quasi_static.md), and reports their wall time, steps
and capacity.

Usage: engine_speed.py --bench build/apps/bench/dem_bench [--fdem build/apps/fdem --scenes]
                       [--repetitions 5] [--output apps/validation/engine_speed.md]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def bench_rows(bench, repetitions):
    out = subprocess.run(
        [bench, "--benchmark_filter=reference_bond_kernel|plate_step/|plate_step_scalar/|plate_step_held/",
         "--benchmark_repetitions=%d" % repetitions, "--benchmark_min_time=1",
         "--benchmark_enable_random_interleaving=true", "--benchmark_format=json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if out.returncode != 0:
        sys.exit("engine_speed.py: dem_bench failed (%d): %s" % (out.returncode, out.stderr[-2000:]))
    data = json.loads(out.stdout)
    best = {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        if "error_occurred" in b and b["error_occurred"]:
            sys.exit("engine_speed.py: %s: %s" % (b["name"], b.get("error_message")))
        name = b["run_name"].replace("/real_time", "")
        rate = b["bond_updates_per_second"]
        if name not in best or rate > best[name]["rate"]:
            best[name] = {"rate": rate, "bytes": b.get("bytes_per_particle"),
                          "ms": b["real_time"], "held": b.get("held_bonds"),
                          "bonds": b.get("bonds")}
    return best


# (scene, its --set entries beyond plots off)
SCENES = [("plate_longitudinal", []), ("plate_longitudinal", ["Loading/grip velocity=1"]),
          ("joint_e25", [])]


def scene_row(fdem, scene, sets, out):
    extra = []
    for entry in sets:
        extra += ["--set", entry]
    r = subprocess.run([fdem, "run", os.path.join(ROOT, "apps", "scenes", scene + ".prm"),
                        "--output", out, "--quiet", "--set", "Output/plots=false"] + extra,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("engine_speed.py: %s failed (%d): %s" % (scene, r.returncode, r.stderr[-2000:]))
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench", required=True)
    ap.add_argument("--fdem")
    ap.add_argument("--scenes", action="store_true")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--output", default=os.path.join(ROOT, "apps", "validation",
                                                     "engine_speed.md"))
    args = ap.parse_args()
    if args.scenes and not args.fdem:
        ap.error("--scenes needs --fdem")
    if args.repetitions < 1:
        ap.error("--repetitions must be at least 1, not %d" % args.repetitions)

    best = bench_rows(args.bench, args.repetitions)
    ref_ms = best["reference_bond_kernel"]["ms"]
    lines = ["| dem_bench | bond updates / s | steps / s over the reference | ms per step | "
             "bytes per particle |", "|---|---|---|---|---|"]
    for name in ["reference_bond_kernel", "plate_step_scalar/1", "plate_step_scalar/2",
                 "plate_step/1", "plate_step/2", "plate_step_held/1", "plate_step_held/2"]:
        b = best[name]
        lines.append("| `%s` | %.1f M | %.2f | %.2f | %s |" % (
            name, b["rate"] / 1e6, ref_ms / b["ms"], b["ms"],
            "%.0f" % b["bytes"] if b["bytes"] else "-"))
    lines.append("")
    held = best["plate_step_held/1"]
    lines.append("`plate_step_held` skips %d of the plate's %d bonds (inside its two 50 mm "
                 "clamped grips); the held steps over the others: %.2f on one thread, %.2f on "
                 "two." % (held["held"], held["bonds"],
                           best["plate_step/1"]["ms"] / held["ms"],
                           best["plate_step/2"]["ms"] / best["plate_step_held/2"]["ms"]))
    lines.append("")
    lines.append("Two threads over one: %.2f (vector path), %.2f (bond by bond); the vector path "
                 "over bond by bond: %.2f on one thread, %.2f on two." % (
                     best["plate_step/2"]["rate"] / best["plate_step/1"]["rate"],
                     best["plate_step_scalar/2"]["rate"] / best["plate_step_scalar/1"]["rate"],
                     best["plate_step/1"]["rate"] / best["plate_step_scalar/1"]["rate"],
                     best["plate_step/2"]["rate"] / best["plate_step_scalar/2"]["rate"]))
    if args.scenes:
        lines += ["", "| scene (2 threads) | wall time | steps | capacity (equilibrium reading) |",
                  "|---|---|---|---|"]
        with tempfile.TemporaryDirectory() as work:
            for n, (scene, sets) in enumerate(SCENES):
                s = scene_row(args.fdem, scene, sets, os.path.join(work, "%s_%d" % (scene, n)))
                cap = s.get("equilibrium_peak_load_N")
                lines.append("| `%s`%s | %.0f s | %d | %s |" % (
                    scene, ", `%s`" % "`, `".join(sets) if sets else " as shipped",
                    s["wall_time_s"], s["steps"], "%.2f kN" % (cap / 1e3) if cap else "-"))
    text = "\n".join(lines) + "\n"
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.output)
    print(text, end="")
    print("engine_speed.py: wrote %s" % args.output)


if __name__ == "__main__":
    main()
