#!/usr/bin/env python3
"""The material's strength calibration, the paper's chain (Sections 3.3, 3.4, 4.2), as a command.

Usage:
    /usr/bin/python3 apps/scripts/calibrate_strengths.py [--steps coupons interlaminar predict]
        [--scenes DIR] [--set "S/e=v"]... [--tolerance 0.01] [--output DIR] [--fdem build/apps/fdem]
        [--softening xx|xy] [--reuse SUMMARY.json...] [--keep DIR] [--plot CALIBRATION.csv]

From a clean start (every fitted entry set on each run's command line, starting from the paper's
Table 3 and Section 4.2 with brittle bonds, so the material file's current values play no part;
steps run without xx, yy or hole take the material file as shipped):

coupons       1. Bond strength/xx/normal strength   to the longitudinal plate (293.0 MPa),
              2. Bond strength/yy/normal strength   to the transverse plate   (95.4 MPa),
              3. Bond strength/xy/normal strength   to the holed plate        (21.6 kN),
                 brittle, on the paper's Fig. 14 curve (which rises and then falls: when its top
                 lies below the test, xy stays at the top),
              4. Bond strength/xx/fracture energy   to the holed plate, when 3. leaves it more
                 than the tolerance below its test (the xx bonds soften; the plain plates, which
                 fail where their first bonds reach their strength, hardly move; --softening xy
                 fits the xy bonds' fracture energy instead),
              then the three coupons again with everything fitted (a plain plate that left the
              tolerance has its class fitted once more; the holed plate is then only read);
interlaminar  the paper's Figs. 19 and 20 with the fitted in-plane strengths: the 25 mm joint
              against sigma_nzz (20, 40, 60, 100 MPa; sigma_szz out of the way), the 40 mm joint
              against sigma_szz (20, 60, 100, 150 MPa), and the paper's knee rule
              (apps/scripts/fit_interlaminar.py) on each; about an hour a run at one thread.
              The paper weighs the failure modes too: of Fig. 20's plateau (the knee and above)
              sigma_szz is the smallest with which the 25 mm joint keeps its tests' "no visible
              delamination" (at most 15 % of its broken bonds interlaminar), one run each;
predict       the two joints with everything fitted, untouched;
layers        the five at 3 and 7 ball layers with everything fitted (5: the runs above): whether
              the material converges (7-layer joints take hours).

Each reading is the scenes' capacity, the equilibrium reading (summary.json
equilibrium_peak_load_N: the mean of both grips' reactions over one wave transit). Each fit is by
secant steps on a possibly non-monotonic curve: bracketed, it interpolates; beyond the points it
extrapolates from the two nearest the target; a curve that tops out below the target (or bottoms out
above it) is located by a parabola through the best point and its neighbours, and its best point is
kept. The targets are the scenes' `Reference/test peak load`. Every run is a full `fdem run`;
`--set` applies to all of them (a coarser lattice for a quick look, or a candidate's physics).

Writes DIR/calibration.csv (one row per run: step, scene, entry, value, capacity, target, error),
DIR/fitted_strengths.prm (a Bond strength subsection: the material file's block), DIR/table.md (the
fitted values against the paper's, the five targets with the fitted set when `check` and `predict`
ran, the capacities by resolution when `layers` ran), DIR/scans.png (the paper's Figs. 14, 19 and 20
as run: the brittle xy scan, the two interlaminar scans; --plot CSV draws it again from a
calibration.csv) and prints them; --keep copies those and the
predicted joints' pictures and summaries to a second directory. Exit status 0 when every fit is
within the tolerance, 1 otherwise, 2 when a run fails.
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import fit_interlaminar  # noqa: E402
import sweep  # noqa: E402

# The clean start: the paper's Table 3 (in-plane), Section 4.2 (interlaminar), brittle bonds.
START = {
    "Bond strength/xx/normal strength": 330e6,
    "Bond strength/yy/normal strength": 55e6,
    "Bond strength/xy/normal strength": 50e6,
    "Bond strength/xx/fracture energy": 0.0,
    "Bond strength/xy/fracture energy": 0.0,
    "Bond strength/interlaminar/normal strength": 60e6,
    "Bond strength/interlaminar/cohesion": 100e6,
}
PAPER = {"Bond strength/xx/normal strength": "330 MPa (Table 3)",
         "Bond strength/yy/normal strength": "55 MPa (Table 3)",
         "Bond strength/xy/normal strength": "50 MPa (Table 3)",
         "Bond strength/xx/fracture energy": "none (brittle bonds)",
         "Bond strength/xy/fracture energy": "none (brittle bonds)",
         "Bond strength/interlaminar/normal strength": "60 MPa (Section 4.2)",
         "Bond strength/interlaminar/cohesion": "100 MPa (Section 4.2)"}
# The start of the fracture energy's fit (J/m^2 of bond section): the order of glass-fibre
# laminates' translaminar toughness; the fit does not depend on it beyond the runs it takes.
FRACTURE_ENERGY_START = 20e3
# An interlaminar strength "sufficiently big to maintain integrity" (the paper, Fig. 19).
OUT_OF_THE_WAY = 1e10
FIG14 = [30e6, 40e6, 50e6, 60e6]
FIG19 = [20e6, 40e6, 60e6, 100e6]
FIG20 = [20e6, 60e6, 100e6, 150e6]
# The paper's 25 mm joint shows "no visible delamination" (Section 4.3): at most this share of its
# broken bonds interlaminar (the bound tests/cli/cli_tests.cmake's joint_e25_coarse holds it to).
NO_DELAMINATION = 0.15
COUPONS = ["xx", "yy", "hole", "check"]
STEPS = COUPONS + ["interlaminar", "predict", "layers"]
SCENES = ["plate_longitudinal", "plate_transverse", "plate_hole", "joint_e25", "joint_e40"]


class Chain:
    def __init__(self, args):
        self.args = args
        self.values = dict(START)
        self.rows = []
        self.ok = True
        self.readings = {}  # scene -> summary of its run with the final values
        self.by_layers = {}  # scene -> {layers: capacity}
        self.pictures = {}  # scene -> run directory whose pictures --keep copies

    def run(self, step, scene, overrides=None, tag=None, plots=False):
        values = dict(self.values)
        values.update(overrides or {})
        name = "%s_%d" % (scene, len(self.rows))
        out = os.path.join(self.args.output, "runs", name)
        cmd = [self.args.fdem, "run", os.path.join(self.args.scenes, scene + ".prm"), "--quiet",
               "--output", out, "--set", "Output/snapshots=0",
               "--set", "Output/plots=%s" % ("true" if plots else "false")]
        for entry, v in values.items():
            cmd += ["--set", "%s=%r" % (entry, v)]
        for s in self.args.set:
            cmd += ["--set", s]
        sets = ["%s=%r" % kv for kv in values.items()] + list(self.args.set)
        scene_file = os.path.join(self.args.scenes, scene + ".prm")
        reused = find_reusable(self.args.reuse, scene_file, sets)
        if reused:
            out = os.path.dirname(reused)
            print("  reusing %s (the same scene and entries)" % reused)
        else:
            proc = subprocess.run(cmd, capture_output=True, text=True)
        path = reused or os.path.join(out, "summary.json")
        if not reused and (proc.returncode != 0 or not os.path.exists(path)):
            sys.stderr.write(proc.stdout + proc.stderr)
            print("calibrate_strengths.py: fdem run %s failed (%s)" % (scene, " ".join(cmd)),
                  file=sys.stderr)
            sys.exit(2)
        with open(path) as f:
            s = json.load(f)
        capacity = s.get("equilibrium_peak_load_N")
        target = s["reference"]["test_peak_load_N"]
        if capacity is None or not target:
            print("calibrate_strengths.py: %s gave no equilibrium reading or has no "
                  "Reference/test peak load (%s)" % (scene, path), file=sys.stderr)
            sys.exit(2)
        err = capacity / target - 1.0
        entry = tag or ""
        value = values.get(tag, "") if tag else ""
        self.rows.append((step, scene, entry, value, capacity, target, err, s.get("wall_time_s"),
                          out))
        print("%-12s %-18s %-42s %11s -> %8.4g kN (test %.4g kN, %+.2f %%) %5.0f s" % (
            step, scene, entry, "%.4g" % value if value != "" else "", capacity / 1e3,
            target / 1e3, 100 * err, s.get("wall_time_s", 0)), flush=True)
        return capacity, target, s

    def fit(self, step, scene, entry, start, first_factor=(0.8, 1.25), known=None):
        """Fits `entry` so that `scene` reads its test, from `start` or from a point already run
        (`known`: value, capacity, target); keeps the best point."""
        points = []  # (value, capacity)
        value = start
        target = None
        if known is not None:
            points.append(known[:2])
            target = known[2]
            value = next_value(points, target, first_factor)
        for _ in range(self.args.max_runs):
            capacity, target, _s = self.run(step, scene, {entry: value}, tag=entry)
            points.append((value, capacity))
            if self.within(capacity, target):
                break
            value = next_value(points, target, first_factor)
            if value is None:
                break
        best = closest(points, target)
        self.values[entry] = best[0]
        return best, target, self.within(best[1], target)

    def within(self, capacity, target):
        return abs(capacity / target - 1) <= self.args.tolerance

    def xx(self, known=None):
        entry = "Bond strength/xx/normal strength"
        self.ok &= self.fit("xx", "plate_longitudinal", entry, self.values[entry], known=known)[2]

    def yy(self, known=None):
        entry = "Bond strength/yy/normal strength"
        self.ok &= self.fit("yy", "plate_transverse", entry, self.values[entry], known=known)[2]

    def hole(self):
        """xy on the paper's Fig. 14 (a scan, as the curve rises and falls and is flat near its
        top), then the xx bonds' fracture energy when the top lies short of the test."""
        xy = "Bond strength/xy/normal strength"
        energy = "Bond strength/%s/fracture energy" % self.args.softening
        points = []
        target = None
        for v in FIG14:
            capacity, target, _s = self.run("hole", "plate_hole", {xy: v}, tag=xy)
            points.append((v, capacity))
        best = closest(points, target)
        pts = sorted(points)
        bracket = [(a, b) for a, b in zip(pts, pts[1:]) if (a[1] - target) * (b[1] - target) < 0]
        if bracket:
            # the rising branch crosses the test (the paper's case): secant inside the bracket
            self.values[xy] = interpolate(*bracket[0], target)
            self.ok &= self.fit("hole", "plate_hole", xy, self.values[xy])[2]
            return
        self.values[xy] = best[0]
        i = pts.index(best)
        if 0 < i < len(pts) - 1:
            vertex = next_value(pts[i - 1:i + 2], target, (0.8, 1.25))
            if vertex is not None:
                capacity, target, _s = self.run("hole", "plate_hole", {xy: vertex}, tag=xy)
                best = closest([best, (vertex, capacity)], target)
                self.values[xy] = best[0]
        if not self.within(best[1], target):
            # xy sits at the top of Fig. 14; the xx bonds soften to close the rest
            self.ok &= self.fit("hole", "plate_hole", energy, FRACTURE_ENERGY_START,
                                first_factor=(0.5, 2.0))[2]

    def check(self):
        """The three coupons with everything fitted; a plain plate that left the tolerance has its
        class fitted once more."""
        for scene, cls in (("plate_longitudinal", "xx"), ("plate_transverse", "yy")):
            capacity, target, s = self.run("check", scene)
            if not self.within(capacity, target):
                entry = "Bond strength/%s/normal strength" % cls
                getattr(self, cls)(known=(self.values[entry], capacity, target))
                capacity, target, s = self.run("check", scene)
            self.readings[scene] = s
        capacity, target, s = self.run("check", "plate_hole")
        if not self.within(capacity, target):
            # not refitted (that would move the plain plates again): said, and in the exit status
            print("  the holed plate left the tolerance after the plain plates' refit (%+.2f %%)"
                  % (100 * (capacity / target - 1)))
            self.ok = False
        self.readings["plate_hole"] = s

    def interlaminar(self):
        normal = "Bond strength/interlaminar/normal strength"
        shear = "Bond strength/interlaminar/cohesion"
        for scene, entry, sweep, other, paper in (
                ("joint_e25", normal, FIG19, {shear: OUT_OF_THE_WAY}, 60e6),
                ("joint_e40", shear, FIG20, {}, 100e6)):
            points = []
            for v in sweep:
                overrides = dict(other)
                overrides[entry] = v
                capacity, target, _s = self.run("interlaminar", scene, overrides, tag=entry)
                points.append((v, capacity, capacity / target - 1))
            value, capacity, _err, how = fit_interlaminar.fit(points, 0.03, paper)
            print("  %s by the paper's rule: %.0f MPa (%s)" % (entry, value / 1e6, how))
            self.values[entry] = value
            if entry == shear:
                self.values[entry] = self.intact_25mm_joint([v for v, _c, _e in points
                                                             if v >= value])

    def intact_25mm_joint(self, plateau):
        """The paper picks sigma_szz "after comparing both the load capacity and the failure
        modes" (Section 4.2): of Fig. 20's plateau (the knee and the points above it, where the
        40 mm joint's capacity no longer rises), the smallest sigma_szz with which the 25 mm joint
        keeps its tests' mode, no visible delamination (at most NO_DELAMINATION of its broken
        bonds interlaminar). None does: the knee, said."""
        shear = "Bond strength/interlaminar/cohesion"
        for v in plateau:
            _capacity, _target, s = self.run("interlaminar", "joint_e25", {shear: v}, tag=shear)
            b = s["broken_bonds"]
            share = b["interlaminar"] / max(1, b["total"])
            print("  the 25 mm joint at sigma_szz = %.0f MPa: %d of %d broken bonds interlaminar "
                  "(%.1f %%)" % (v / 1e6, b["interlaminar"], b["total"], 100 * share))
            if share <= NO_DELAMINATION:
                print("  %s by the paper's rule with the failure modes: %.0f MPa" % (shear,
                                                                                     v / 1e6))
                return v
        print("  the 25 mm joint delaminates on all of Fig. 20's plateau: the knee stays")
        return plateau[0]

    def predict(self):
        for scene in ("joint_e25", "joint_e40"):
            capacity, target, s = self.run("predict", scene, plots=True)
            self.readings[scene] = s
            self.pictures[scene] = self.rows[-1][-1]

    def layers(self):
        """The five at 3 and 7 ball layers (5 is the calibration's): does the material converge?"""
        entry = "Lattice/layers through thickness"
        for scene in self.args.specimens:
            for n in self.args.layers:
                # the material's strengths are tied to its 5-layer lattice: taken here as a study
                overrides = {entry: n, "Bond strength/calibrated ball radius": 0}
                capacity, _target, _s = self.run("layers", scene, overrides, tag=entry)
                self.by_layers.setdefault(scene, {})[n] = capacity
            if scene in self.readings:
                self.by_layers[scene][5] = self.readings[scene]["equilibrium_peak_load_N"]

    def write_fitted(self, path):
        """The fitted Bond strength block, as the material file holds it."""
        with open(path, "w") as f:
            f.write("# written by apps/scripts/calibrate_strengths.py --steps %s%s%s\n" % (
                " ".join(self.args.steps), "".join(" --start %s" % s for s in self.args.start),
                "".join(' --set "%s"' % s for s in self.args.set)))
            f.write("subsection Bond strength\n")
            by_class = {}
            for entry, v in self.values.items():
                _, cls, name = entry.split("/")
                by_class.setdefault(cls, []).append((name, v))
            for cls, entries in by_class.items():
                f.write("  subsection %s\n" % cls)
                for name, v in entries:
                    f.write("    set %s = %.6g\n" % (name, v))
                f.write("  end\n")
            f.write("end\n")

    def write(self):
        out = self.args.output
        with open(os.path.join(out, "calibration.csv"), "w") as f:
            f.write("step,scene,entry,value,equilibrium_peak_load_N,test_N,relative_error,"
                    "wall_time_s,output\n")
            for r in self.rows:
                f.write(",".join(str(x) for x in r) + "\n")
        fitted = os.path.join(out, "fitted_strengths.prm")
        if not self.values:
            # nothing fitted: the runs took the material file as shipped
            if os.path.exists(fitted):
                os.remove(fitted)
        else:
            self.write_fitted(fitted)
        lines = ["| entry | fitted | paper |", "|---|---|---|"] if self.values else []
        for entry, v in self.values.items():
            unit, scale = ("kJ/m^2", 1e3) if "energy" in entry else ("MPa", 1e6)
            lines.append("| %s | %.4g %s | %s |" % (entry, v / scale, unit, PAPER[entry]))
        if self.readings:
            lines += [""] if lines else []
            lines += ["| specimen | test | paper's DEM | this model | error | broken bonds | "
                      "interlaminar | cleavage split | wall time, steps |",
                      "|---|---|---|---|---|---|---|---|---|"]
            for scene in SCENES:
                if scene in self.readings:
                    lines.append(five_target_row(scene, self.readings[scene]))
        if self.by_layers:
            resolutions = sorted({n for c in self.by_layers.values() for n in c})
            lines += ["", "| specimen | %s | 5 to 7 |" % " | ".join("%d layers" % n
                                                            for n in resolutions),
                      "|---|" + "---|" * (len(resolutions) + 1)]
            for scene, c in self.by_layers.items():
                cells = ["%.2f kN" % (c[n] / 1e3) if n in c else "not run" for n in resolutions]
                change = "%+.1f %%" % (100 * (c[7] / c[5] - 1)) if 5 in c and 7 in c else ""
                lines.append("| %s | %s | %s |" % (scene, " | ".join(cells), change))
        with open(os.path.join(out, "table.md"), "w") as f:
            f.write("\n".join(lines) + "\n")
        print("\n" + "\n".join(lines))
        plotted = plot_scans(self.rows, os.path.join(out, "scans.png"))
        print("wrote %s/{calibration.csv,%stable.md%s}" % (
            out, "fitted_strengths.prm," if self.values else "", ",scans.png" if plotted else ""))
        if self.args.keep:
            os.makedirs(self.args.keep, exist_ok=True)
            for f in ("calibration.csv", "fitted_strengths.prm", "table.md", "scans.png"):
                if not os.path.exists(os.path.join(out, f)):
                    continue
                # a run that fits nothing (the material as shipped) leaves the chain's record
                kept = "prediction.csv" if f == "calibration.csv" and not self.values else f
                shutil.copy(os.path.join(out, f), os.path.join(self.args.keep, kept))
            for scene, run_dir in self.pictures.items():
                for f in ("load_displacement.png", "damage_top.png", "damage_side.png",
                          "damage_sections.png", "bolt_loads.png", "summary.json"):
                    if os.path.exists(os.path.join(run_dir, f)):
                        shutil.copy(os.path.join(run_dir, f),
                                    os.path.join(self.args.keep, "%s_%s" % (scene, f)))
            print("copied the tables and the predicted joints' pictures to", self.args.keep)


def five_target_row(scene, s):
    """One specimen's row of the five-target table, from its summary.json."""
    ref = s["reference"]
    test, paper = ref["test_peak_load_N"], ref.get("paper_dem_peak_load_N")
    c = s["equilibrium_peak_load_N"]
    broken = s["broken_bonds"]
    by_class = ", ".join("%s %d" % kv for kv in sorted(broken["by_class"].items()))
    split = ""
    if s.get("joint"):
        split = ", ".join("%s %d of %d" % (plate, v["split_columns"], v["columns"])
                          for plate, v in sorted(s["joint"]["cleavage"].items()))
    return "| %s | %.2f kN | %s | %.2f kN | %+.1f %% | %d (%s) | %d | %s | %.0f s, %d |" % (
        scene, test / 1e3, "%.2f kN" % (paper / 1e3) if paper else "", c / 1e3,
        100 * (c / test - 1), broken["total"], by_class, broken["interlaminar"], split,
        s.get("wall_time_s", 0), s["steps"])


def read_prm(path, into=None):
    """The entries a parameter file sets, following its includes: {"Sub/section/entry": "value"}
    (the text as written; deal.II's own parsing stays in fdem)."""
    into = {} if into is None else into
    stack = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            word, _, rest = line.partition(" ")
            if word == "include":
                read_prm(os.path.join(os.path.dirname(path), rest.strip()), into)
            elif word == "subsection":
                stack.append(rest.strip())
            elif word == "end":
                stack.pop()
            elif word == "set":
                key, _, value = rest.partition("=")
                into["/".join(stack + [key.strip()])] = value.strip()
    return into


# Entries that do not change a run's result (output, threads, an input check): not compared.
NOT_COMPARED = ("Output/", "Solver/threads", "Bond strength/calibrated ball radius")


def find_reusable(summaries, scene_file, sets):
    """The first of the given summary.json files of a completed run made from this scene with
    every entry that the scene, its includes and `sets` give (output and threads aside; numbers
    to the six digits the material file holds), or None."""
    if not summaries:
        return None
    wanted = read_prm(scene_file)
    for s in sets:
        entry, _, value = s.partition("=")
        wanted[entry] = value
    items = ["%s=%s" % kv for kv in wanted.items() if not kv[0].startswith(NOT_COMPARED)]
    for path in summaries:
        with open(path) as f:
            summary = json.load(f)
        if summary.get("status") == "completed" and sweep.has_entries(
                summary.get("parameters", {}), items, rtol=1e-5):
            return path
    return None


# The paper's figures among the chain's scans: (step, scene, entry) -> figure title.
SCANS = [
    ("hole", "plate_hole", "Bond strength/xy/normal strength",
     "Fig. 14: holed plate, brittle xy scan"),
    ("interlaminar", "joint_e25", "Bond strength/interlaminar/normal strength",
     "Fig. 19: 25 mm joint, sigma_szz out of the way"),
    ("interlaminar", "joint_e40", "Bond strength/interlaminar/cohesion",
     "Fig. 20: 40 mm joint"),
]


def scan_points(rows, step, scene, entry):
    """The (value, capacity, test) of one scan's runs, sorted, from the chain's rows."""
    pts = sorted((float(r[3]), r[4], r[5]) for r in rows
                 if r[0] == step and r[1] == scene and r[2] == entry and r[3] != "")
    return pts


def plot_scans(rows, path):
    """The paper's Figs. 14, 19 and 20 as the chain ran them (capacity against the swept strength,
    the test beside it): one panel per scan that has runs. False when none has, or no matplotlib."""
    scans = [(title, entry, scan_points(rows, step, scene, entry))
             for step, scene, entry, title in SCANS]
    scans = [s for s in scans if s[2]]
    if not scans:
        return False
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("calibrate_strengths.py: no matplotlib, no scans.png", file=sys.stderr)
        return False
    fig, axes = plt.subplots(1, len(scans), figsize=(4.6 * len(scans), 3.8), squeeze=False)
    for ax, (title, entry, pts) in zip(axes[0], scans):
        ax.plot([p[0] / 1e6 for p in pts], [p[1] / 1e3 for p in pts], "o-", label="this model")
        ax.axhline(pts[0][2] / 1e3, color="k", ls="--", lw=1, label="test")
        ax.set_xlabel("%s (MPa)" % entry.replace("Bond strength/", ""))
        ax.set_ylabel("capacity, equilibrium reading (kN)")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def closest(points, target):
    """The (value, capacity) point whose capacity is nearest the target (the first of equals)."""
    return min(points, key=lambda p: abs(p[1] / target - 1))


def interpolate(a, b, target):
    """The value at which the line through points a and b, (value, capacity), reads the target."""
    (x0, c0), (x1, c1) = a, b
    return x0 + (target - c0) * (x1 - x0) / (c1 - c0)


def next_value(points, target, first_factor):
    """The next strength to try, to six digits (as the material file holds it), or None when the
    curve tops (bottoms) out short of the target."""
    v = _next_value(points, target, first_factor)
    return None if v is None else float("%.6g" % v)


def _next_value(points, target, first_factor):
    pts = sorted(points)
    if len(pts) == 1:
        v, c = pts[0]
        lo, hi = first_factor
        return min(hi * v, max(lo * v, v * target / c))
    best = min(range(len(pts)), key=lambda i: abs(pts[i][1] - target))
    # a bracket next to the best point: interpolate
    for i in (best - 1, best):
        if 0 <= i < len(pts) - 1:
            if (pts[i][1] - target) * (pts[i + 1][1] - target) < 0:
                return interpolate(pts[i], pts[i + 1], target)
    below = pts[best][1] < target
    if 0 < best < len(pts) - 1:
        # the best point is an extremum short of the target: locate it, or stop there
        (x0, y0), (x1, y1), (x2, y2) = pts[best - 1:best + 2]
        d = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d
        b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d
        if a == 0 or (a < 0) != below:
            return None
        vertex = min(x2, max(x0, -b / (2 * a)))
        if min(abs(vertex - x) for x, _ in pts) <= 0.01 * abs(x1):
            return None
        return vertex
    # the best point at an end: extrapolate from it and its neighbour, at most doubling the step
    (vb, cb) = pts[best]
    (vn, cn) = pts[1] if best == 0 else pts[-2]
    outward = vb - vn
    if abs(cb - cn) <= 1e-3 * abs(cb):
        # flat between them: go on the way the last run went, twice as far
        (vl, _), (vp, _) = points[-1], points[-2]
        return max(0.25 * vl, vl + 2 * (vl - vp))
    step = interpolate(pts[best], (vn, cn), target) - vb
    if step * outward > 0:
        return max(0.25 * vb, vb + max(-2 * abs(outward), min(2 * abs(outward), step)))
    return max(0.25 * vb, vb + outward)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", nargs="+", choices=STEPS + ["coupons"],
                    default=["coupons", "predict"],
                    help="coupons = xx yy hole check (default: coupons predict)")
    ap.add_argument("--start", action="append", default=[], metavar="ENTRY=VALUE",
                    help="start a fitted entry here instead of the paper's value (to go on from "
                         "an interrupted chain)")
    ap.add_argument("--layers", type=lambda s: [int(x) for x in s.split(",")], default=[3, 7],
                    help="the layers step's resolutions (default 3,7)")
    ap.add_argument("--specimens", nargs="+", choices=SCENES, default=SCENES,
                    help="the layers step's specimens (default: all five)")
    ap.add_argument("--scenes", default=os.path.join(HERE, "..", "scenes"))
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--softening", choices=["xx", "xy"], default="xx",
                    help="the bond class whose fracture energy closes the holed plate's gap to "
                         "its test when Fig. 14's top lies short of it (default xx, the "
                         "material's; xy: the class the holed plate and the 25 mm joint break "
                         "most)")
    ap.add_argument("--plot", metavar="CSV", default=None,
                    help="only draw DIR/scans.png from a calibration.csv already written")
    ap.add_argument("--tolerance", type=float, default=0.01,
                    help="relative, on the capacity (default 0.01)")
    ap.add_argument("--max-runs", type=int, default=6, help="per fitted entry (default 6)")
    ap.add_argument("--output", default=os.path.join("results", "strength_calibration"))
    ap.add_argument("--keep", default=None, metavar="DIR",
                    help="also copy the tables and the predicted joints' pictures and summaries "
                         "there (apps/validation/material, for the docs)")
    ap.add_argument("--reuse", nargs="+", default=[], metavar="SUMMARY",
                    help="summary.json files of runs already made: a run of the chain made from "
                         "the same scene with the same entries (every entry the scene file, its "
                         "includes and the --set give, numbers to 1e-5 relative; output and "
                         "threads aside) is read from there instead of run again")
    ap.add_argument("--fdem", default=os.path.join(HERE, "..", "..", "build", "apps", "fdem"))
    args = ap.parse_args()
    os.makedirs(args.output, exist_ok=True)
    if args.plot:
        with open(args.plot, newline="") as f:
            rows = [(r["step"], r["scene"], r["entry"], r["value"],
                     float(r["equilibrium_peak_load_N"]), float(r["test_N"]))
                    for r in csv.DictReader(f)]
        return 0 if plot_scans(rows, os.path.join(args.output, "scans.png")) else 1
    steps = [s for s in STEPS if s in args.steps or (s in COUPONS and "coupons" in args.steps)]
    chain = Chain(args)
    if not any(s in steps for s in ("xx", "yy", "hole")):
        # nothing to fit in-plane: the runs take the material file as shipped
        chain.values = {}
    for s in args.start:
        entry, _, value = s.partition("=")
        if entry not in START:
            ap.error("--start %s: %s is not a fitted entry (%s)" % (s, entry, ", ".join(START)))
        chain.values[entry] = float(value)
    for step in steps:
        getattr(chain, step)()
    chain.write()
    return 0 if chain.ok else 1


if __name__ == "__main__":
    sys.exit(main())
