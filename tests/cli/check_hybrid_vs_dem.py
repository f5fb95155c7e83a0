#!/usr/bin/python3
"""Runs a plate's pure-DEM scene and its hybrid twin with the same overrides and checks the hybrid
against the DEM run: initial stiffness within --stiffness, capacity (the equilibrium reading, as
the docs report it) within --peak (relative), the first bond to break of the same class within one
ball spacing of the DEM's or of its mirror image across the plate's mid-planes (the plates are
symmetric; a joint: about y = W/2 and under the half turn that swaps its plates); for a lap joint
also the plates' cleavage splits (the more and the less split plate) and the interlaminar share
within --mode (absolute). Prints both runs' numbers and wall times.

usage: check_hybrid_vs_dem.py FDEM DEM_SCENE HYBRID_SCENE WORKDIR [--stiffness 0.01] [--peak 0.02]
                              [--mode 0.1] [--set S/E=V]...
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
    p.add_argument("--mode", type=float, default=0.1)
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
    at_d = [fd["x_m"], fd["y_m"], fd["z_m"]]
    g = d["geometry"]
    if d.get("joint"):
        # A lap joint is symmetric about its mid-plane y = W/2 and, quasi-statically, under the
        # half turn about the bolt's y line at the plates' interface, (x, z) -> (2 x_b - x, 2 T - z),
        # which swaps the plates (and the grips).
        xb, T = g["hole_center_m"][0], g["thickness_m"]
        images = []
        for fy, turn in itertools.product((False, True), repeat=2):
            x, y, z = at_d
            if fy:
                y = g["width_m"] - y
            if turn:
                x, z = 2 * xb - x, 2 * T - z
            images.append([x, y, z])
    else:
        # The plates are symmetric about their mid-planes (x = L/2, y = W/2, z = T/2): a bond and
        # its mirror images carry the same stress, and which of them breaks first is round-off's
        # choice.
        extent = [g["length_m"], g["width_m"], g["thickness_m"]]
        images = [[e - c if m else c for c, e, m in zip(at_d, extent, flips)]
                  for flips in itertools.product((False, True), repeat=3)]
    dist = min(math.dist(im, [fh["x_m"], fh["y_m"], fh["z_m"]]) for im in images)
    print(f"first break: hybrid {fh['class']} at ({1e3 * fh['x_m']:.2f}, {1e3 * fh['y_m']:.2f}, "
          f"{1e3 * fh['z_m']:.2f}) mm, DEM {fd['class']} at ({1e3 * fd['x_m']:.2f}, "
          f"{1e3 * fd['y_m']:.2f}, {1e3 * fd['z_m']:.2f}) mm: {dist / spacing:.2f} spacings from it "
          f"or its mirror image")
    if fh["class"] != fd["class"] or dist > spacing * (1 + 1e-9):
        failures.append("first break")
    if d.get("joint"):
        # The failure mode by the numbers: the cleavage splits and the interlaminar share
        # of the broken bonds, within --mode (absolute) of the DEM's.
        # The half turn swaps the plates, so which one splits is round-off's choice too: the
        # splits are compared as the more and the less split plate's.
        def mode(r):
            j, n = r["joint"], max(1, r["broken_bonds"]["total"])
            splits = sorted(j["cleavage"][p]["split_fraction"] for p in ("lower", "upper"))
            return {"cleavage split, the more split plate": splits[1],
                    "cleavage split, the less split plate": splits[0],
                    "interlaminar share": r["broken_bonds"]["interlaminar"] / n}
        md, mh = mode(d), mode(h)
        for k in md:
            print(f"{k}: hybrid {mh[k]:.3f}, DEM {md[k]:.3f} (bound {a.mode:g})")
            if not abs(mh[k] - md[k]) <= a.mode:
                failures.append(k)
    print(f"wall time: hybrid {h['wall_time_s']:.1f} s, DEM {d['wall_time_s']:.1f} s "
          f"(ratio {h['wall_time_s'] / d['wall_time_s']:.2f})")
    if failures:
        sys.exit("hybrid against DEM: " + ", ".join(failures) + " out of bounds")


if __name__ == "__main__":
    main()
