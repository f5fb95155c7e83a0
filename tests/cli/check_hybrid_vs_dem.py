#!/usr/bin/python3
"""Runs a plate's pure-DEM scene and its hybrid twin with the same overrides and checks the hybrid
against the DEM run: initial stiffness within --stiffness, capacity (the equilibrium reading, as
the docs report it) within --peak (relative), the first bond to break of the same class within one
ball spacing of the DEM's or of its mirror image across the plate's mid-planes (the plates are
symmetric). Prints both runs' numbers and wall times.

usage: check_hybrid_vs_dem.py FDEM DEM_SCENE HYBRID_SCENE WORKDIR [--stiffness 0.01] [--peak 0.02]
                              [--set S/E=V]...
"""
import argparse
import itertools
import json
import math
import os
import shutil
import subprocess
import sys


def run(fdem, scene, out, sets):
    cmd = [fdem, "run", scene, "--output", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}")
    print(r.stdout, end="")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("fdem")
    p.add_argument("dem_scene")
    p.add_argument("hybrid_scene")
    p.add_argument("workdir")
    p.add_argument("--stiffness", type=float, default=0.01)
    p.add_argument("--peak", type=float, default=0.02)
    p.add_argument("--set", action="append", default=[])
    a = p.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    sets = ["Output/snapshots=0", "Output/plots=false"] + a.set
    d = run(a.fdem, a.dem_scene, os.path.join(a.workdir, "dem"), sets)
    h = run(a.fdem, a.hybrid_scene, os.path.join(a.workdir, "hybrid"), sets)
    failures = []

    def compare(what, key, bound):
        e = h[key] / d[key] - 1.0
        print(f"{what}: hybrid {h[key]:.6g}, DEM {d[key]:.6g}: {100 * e:+.2f} % (bound {100 * bound:g} %)")
        if not abs(e) <= bound:
            failures.append(what)

    compare("initial stiffness", "initial_stiffness_N_per_m", a.stiffness)
    compare("capacity (equilibrium reading)", "equilibrium_peak_load_N", a.peak)
    fd, fh = d["first_break"], h["first_break"]
    spacing = 2.0 * d["lattice"]["radius_m"]
    # The plates are symmetric about their mid-planes (x = L/2, y = W/2, z = T/2): a bond and its
    # mirror images carry the same stress, and which of them breaks first is round-off's choice.
    g = d["geometry"]
    extent = [g["length_m"], g["width_m"], g["thickness_m"]]
    at_d = [fd["x_m"], fd["y_m"], fd["z_m"]]
    images = [[e - c if m else c for c, e, m in zip(at_d, extent, flips)]
              for flips in itertools.product((False, True), repeat=3)]
    dist = min(math.dist(im, [fh["x_m"], fh["y_m"], fh["z_m"]]) for im in images)
    print(f"first break: hybrid {fh['class']} at ({1e3 * fh['x_m']:.2f}, {1e3 * fh['y_m']:.2f}, "
          f"{1e3 * fh['z_m']:.2f}) mm, DEM {fd['class']} at ({1e3 * fd['x_m']:.2f}, "
          f"{1e3 * fd['y_m']:.2f}, {1e3 * fd['z_m']:.2f}) mm: {dist / spacing:.2f} spacings from it "
          f"or its mirror image")
    if fh["class"] != fd["class"] or dist > spacing * (1 + 1e-9):
        failures.append("first break")
    print(f"wall time: hybrid {h['wall_time_s']:.1f} s, DEM {d['wall_time_s']:.1f} s "
          f"(ratio {h['wall_time_s'] / d['wall_time_s']:.2f})")
    if failures:
        sys.exit("hybrid against DEM: " + ", ".join(failures) + " out of bounds")


if __name__ == "__main__":
    main()
