#!/usr/bin/env python3
"""Plots of one fdem run, written as PNG files into the run's results directory.

Usage:
    /usr/bin/python3 apps/scripts/plot_run.py RESULTS_DIR

Reads RESULTS_DIR/summary.json, load_displacement.csv and broken_bonds.csv and writes
    RESULTS_DIR/load_displacement.png   load (kN) against gauge displacement (mm), the model's peak,
                                        the test's and the paper's DEM peak as dashed lines
    RESULTS_DIR/damage_map.png          broken bonds seen from the top (x-y) and from the side (x-z),
                                        coloured by mode, interlaminar ones as triangles, the first
                                        break as a star
and, for a hybrid run (summary.json model = "hybrid"), also
    RESULTS_DIR/layout.png              the plate from above: particles only, the overlap, elements
                                        only, the hole (summary.json coupling: region, band_x_m or
                                        axis_m and particle_radius_m, overlap_width_m,
                                        element_size_m)
and, for a lap joint (summary.json specimen = "lap joint"), also what plot_joint.py writes:
    RESULTS_DIR/damage_top.png, damage_side.png, damage_sections.png   (see plot_joint.py; it also
                                        reads particles_final.csv)
and prints the paths it wrote. Exit status 0 on success, 2 when an input file, a column, a key or
a value is missing or cannot be read (the message names which), 1 when matplotlib (or, for a lap
joint, numpy) is missing. Nothing is written when an input is bad.

Inputs (SI units, as the run writes them):
  load_displacement.csv  step,time_s,grip_displacement_m,gauge_displacement_m,load_N,stress_Pa,
                         broken_bonds (one row per recorded step; extra columns are ignored)
  broken_bonds.csv       step,x_m,y_m,z_m,class,mode,interlaminar,load_N (one row per broken bond,
                         position = bond midpoint in the undeformed configuration, class
                         xx|yy|zz|xy|xz|yz, mode tension|shear, interlaminar 0|1; may hold only the
                         header)
  summary.json           scene, model, peak_load_N, displacement_at_peak_m,
                         geometry {length_m, width_m, thickness_m, hole_diameter_m},
                         reference {test_peak_load_N, paper_dem_peak_load_N} (each may be null),
                         first_break (null or {x_m, y_m, z_m, class, mode, load_N})

Where the plate lies: x along the length, y across, z through the thickness, with its lowest corner
at geometry.origin_m = [x, y, z] (default [0, 0, 0]) and the hole centred in the plate unless
geometry.hole_center_m = [x, y] says otherwise. Both keys are optional. A lap joint (specimen
"lap joint"; missing or "plate": a plate) has two plates of the same width and thickness T:
geometry.lower_plate_x_m = [x0, x1] at z 0..T and geometry.upper_plate_x_m = [x0, x1] at z T..2T
(z, y from origin_m), the hole through both at hole_center_m; damage_map.png draws both outlines.

matplotlib is run with the Agg backend (no display needed). Debian's /usr/bin/python3 has it
(package python3-matplotlib); a pyenv or venv python3 may not.
"""

import argparse
import bisect
import csv
import json
import math
import os
import sys
from pathlib import Path

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 1

LOAD_COLUMNS = ["step", "time_s", "grip_displacement_m", "gauge_displacement_m", "load_N",
                "stress_Pa", "broken_bonds"]
BROKEN_COLUMNS = ["step", "x_m", "y_m", "z_m", "class", "mode", "interlaminar", "load_N"]
BOND_CLASSES = ("xx", "yy", "zz", "xy", "xz", "yz")
MODE_COLOURS = {"tension": "#d62728", "shear": "#1f77b4"}  # red, blue
MM = 1.0e3  # m -> mm
KN = 1.0e-3  # N -> kN


class InputError(Exception):
    """Bad or missing input; the message names the file and what is wrong."""


# --- reading -------------------------------------------------------------------------------------

def parse_float(text, where):
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{where}: '{text}' is not a number") from None
    return value


def read_csv(path, columns):
    """The rows of a CSV file as dicts of strings; every name in `columns` must be in the header."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        header = [h.strip() for h in (reader.fieldnames or [])]
        if not header:
            raise InputError(f"{path}: empty file, expected the header line {','.join(columns)}")
        missing = [c for c in columns if c not in header]
        if missing:
            raise InputError(f"{path}: column{'s' if len(missing) > 1 else ''} "
                             f"{', '.join(missing)} missing; the header is {','.join(header)}")
        reader.fieldnames = header
        rows = []
        for line, row in enumerate(reader, start=2):
            if None in row or any(row[c] is None for c in columns):
                raise InputError(f"{path}, line {line}: expected {len(header)} fields")
            rows.append((line, {k: v.strip() for k, v in row.items()}))
        return rows


def read_load_displacement(path):
    rows = read_csv(path, LOAD_COLUMNS)
    if not rows:
        raise InputError(f"{path}: no data rows, only the header")
    data = {"gauge_displacement_m": [], "load_N": [], "broken_bonds": []}
    # the held grip's reaction and the time, for the equilibrium curve (older runs lack them)
    for c in ("time_s", "load_fixed_grip_N"):
        if c in rows[0][1]:
            data[c] = []
    for line, row in rows:
        for c in data:
            data[c].append(parse_float(row[c], f"{path}, line {line}, column {c}"))
    return data


def equilibrium_curve(curve, window_s):
    """The equilibrium reading along the curve: the mean of both grips' reactions averaged over
    `window_s` centred on each row, integrated between the rows as straight lines (the rows are
    a sample of the steps, so this approximates fdem's step-by-step reading). Returns the gauge
    displacements and loads of the rows whose window lies inside the run."""
    t = curve["time_s"]
    mean = [0.5 * (a + b) for a, b in zip(curve["load_N"], curve["load_fixed_grip_N"])]
    cum = [0.0]
    for i in range(1, len(t)):
        cum.append(cum[-1] + 0.5 * (mean[i] + mean[i - 1]) * (t[i] - t[i - 1]))

    def integral(x):  # of the mean from t[0] to x
        i = max(0, min(bisect.bisect_right(t, x) - 1, len(t) - 2))
        a = x - t[i]
        slope = (mean[i + 1] - mean[i]) / (t[i + 1] - t[i]) if t[i + 1] > t[i] else 0.0
        return cum[i] + mean[i] * a + 0.5 * slope * a * a

    u, load = [], []
    for i, ti in enumerate(t):
        if ti - window_s / 2 >= t[0] and ti + window_s / 2 <= t[-1]:
            u.append(curve["gauge_displacement_m"][i])
            load.append((integral(ti + window_s / 2) - integral(ti - window_s / 2)) / window_s)
    return u, load


def read_broken_bonds(path):
    bonds = []
    for line, row in read_csv(path, BROKEN_COLUMNS):
        where = f"{path}, line {line}"
        b = {c: parse_float(row[c], f"{where}, column {c}") for c in ("x_m", "y_m", "z_m")}
        if row["mode"] not in MODE_COLOURS:
            raise InputError(f"{where}, column mode: '{row['mode']}', expected tension or shear")
        if row["class"] not in BOND_CLASSES:
            raise InputError(f"{where}, column class: '{row['class']}', expected one of "
                             f"{'|'.join(BOND_CLASSES)}")
        if row["interlaminar"] not in ("0", "1"):
            raise InputError(f"{where}, column interlaminar: '{row['interlaminar']}', "
                             "expected 0 or 1")
        b["mode"] = row["mode"]
        b["class"] = row["class"]
        b["interlaminar"] = row["interlaminar"] == "1"
        bonds.append(b)
    return bonds


def number(document, key, path, where="", allow_null=False):
    """document[key] as a float; InputError naming the key if it is absent or not a number."""
    name = f"{where}{key}"
    if key not in document:
        raise InputError(f"{path}: key '{name}' missing")
    value = document[key]
    if value is None and allow_null:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"{path}: '{name}' = {json.dumps(value)}, expected a number")
    return float(value)


def optional_number(document, key, path):
    """document[key] as a float, None if absent or null (keys older runs lack)."""
    return number(document, key, path, "", True) if key in document else None


def load_summary_json(path):
    """summary.json as a dict with a string 'scene'; InputError naming what is wrong otherwise."""
    try:
        with open(path) as f:
            s = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(s, dict):
        raise InputError(f"{path}: expected a JSON object")
    if not isinstance(s.get("scene"), str):
        raise InputError(f"{path}: key 'scene' missing or not a string")
    return s


def read_summary(path):
    s = load_summary_json(path)
    model = s.get("model")
    summary = {
        "scene": s["scene"],
        "model": model if isinstance(model, str) else None,
        "peak_load_N": number(s, "peak_load_N", path),
        "displacement_at_peak_m": number(s, "displacement_at_peak_m", path),
        # the mean of both grips over one transit (runs before it was written lack it)
        "equilibrium_peak_load_N": optional_number(s, "equilibrium_peak_load_N", path),
        "displacement_at_equilibrium_peak_m":
            optional_number(s, "displacement_at_equilibrium_peak_m", path),
    }
    window, dt = (optional_number(s, k, path) for k in ("equilibrium_window_steps", "time_step_s"))
    summary["equilibrium_window_s"] = window * dt if window is not None and dt is not None else None

    geometry = s.get("geometry")
    if not isinstance(geometry, dict):
        raise InputError(f"{path}: key 'geometry' missing or not an object")
    g = {k: number(geometry, k, path, "geometry.")
         for k in ("length_m", "width_m", "thickness_m", "hole_diameter_m")}
    for k in ("length_m", "width_m", "thickness_m"):
        if g[k] <= 0:
            raise InputError(f"{path}: 'geometry.{k}' = {g[k]}, expected > 0")
    g["origin_m"] = [0.0, 0.0, 0.0]
    if "origin_m" in geometry:
        g["origin_m"] = vector(geometry["origin_m"], 3, path, "geometry.origin_m")
    g["hole_center_m"] = [g["origin_m"][0] + g["length_m"] / 2, g["origin_m"][1] + g["width_m"] / 2]
    if "hole_center_m" in geometry:
        g["hole_center_m"] = vector(geometry["hole_center_m"], 2, path, "geometry.hole_center_m")
    specimen = s.get("specimen", "plate")
    if specimen not in ("plate", "lap joint"):
        raise InputError(f"{path}: 'specimen' = {json.dumps(specimen)}, expected \"plate\" or "
                         "\"lap joint\"")
    summary["specimen"] = specimen
    # The plates as (x0, length, z0, thickness) boxes of width geometry.width_m from origin_m's y.
    x0, _, z0 = g["origin_m"]
    g["plates"] = [(x0, g["length_m"], z0, g["thickness_m"])]
    if specimen == "lap joint":
        boxes = []
        for i, k in enumerate(("lower_plate_x_m", "upper_plate_x_m")):
            if k not in geometry:
                raise InputError(f"{path}: key 'geometry.{k}' missing (needed for a lap joint)")
            xs = vector(geometry[k], 2, path, f"geometry.{k}")
            if not xs[0] < xs[1]:
                raise InputError(f"{path}: 'geometry.{k}' = {json.dumps(geometry[k])}, expected "
                                 "[x0, x1] with x0 < x1")
            boxes.append((xs[0], xs[1] - xs[0], z0 + i * g["thickness_m"], g["thickness_m"]))
        g["plates"] = boxes
    summary["geometry"] = g

    reference = s.get("reference") or {}
    if not isinstance(reference, dict):
        raise InputError(f"{path}: 'reference' must be an object or null")
    summary["test_peak_load_N"] = (number(reference, "test_peak_load_N", path, "reference.", True)
                                   if "test_peak_load_N" in reference else None)
    summary["paper_dem_peak_load_N"] = (
        number(reference, "paper_dem_peak_load_N", path, "reference.", True)
        if "paper_dem_peak_load_N" in reference else None)

    summary["coupling"] = None
    if summary["model"] == "hybrid":
        summary["coupling"] = read_coupling(s.get("coupling"), path)

    first = s.get("first_break")
    if first is not None:
        if not isinstance(first, dict):
            raise InputError(f"{path}: 'first_break' must be an object or null")
        fb = {k: number(first, k, path, "first_break.") for k in ("x_m", "y_m", "z_m", "load_N")}
        fb["class"] = str(first.get("class", "?"))
        fb["mode"] = str(first.get("mode", "?"))
        first = fb
    summary["first_break"] = first
    return summary


def read_coupling(c, path):
    """The hybrid run's particle region and overlap (summary.json 'coupling')."""
    if not isinstance(c, dict):
        raise InputError(f"{path}: key 'coupling' missing or not an object (a hybrid run has it)")
    region = c.get("region")
    if region not in ("band", "around axis"):
        raise InputError(f"{path}: 'coupling.region' = {json.dumps(region)}, expected \"band\" or "
                         "\"around axis\"")
    out = {"region": region,
           "overlap_width_m": number(c, "overlap_width_m", path, "coupling."),
           "element_size_m": number(c, "element_size_m", path, "coupling.")}
    if region == "band":
        out["band_x_m"] = vector(c.get("band_x_m"), 2, path, "coupling.band_x_m")
    else:
        out["axis_m"] = vector(c.get("axis_m"), 2, path, "coupling.axis_m")
        out["particle_radius_m"] = number(c, "particle_radius_m", path, "coupling.")
    return out


def vector(value, n, path, name):
    if (not isinstance(value, list) or len(value) != n
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise InputError(f"{path}: '{name}' = {json.dumps(value)}, expected {n} numbers")
    return [float(v) for v in value]


# --- plotting ------------------------------------------------------------------------------------

def save(fig, path):
    """Writes the figure next to `path` and renames it into place, so no reader sees half a PNG."""
    tmp = path.with_name(path.name + f".tmp.{os.getpid()}")
    try:
        fig.savefig(tmp, format="png", dpi=150)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def plot_load_displacement(plt, summary, curve, path):
    fig, ax = plt.subplots(figsize=(8.0, 5.5), constrained_layout=True)
    u = [v * MM for v in curve["gauge_displacement_m"]]
    load = [v * KN for v in curve["load_N"]]
    model = summary["model"]
    ax.plot(u, load, color="#1f77b4", lw=1.8,
            label=(f"{model} model" if model else "model") + ": moving grip's reaction")
    window = summary["equilibrium_window_s"]
    if window and len(curve["load_N"]) > 1 and "load_fixed_grip_N" in curve and "time_s" in curve:
        ax.plot(u, [v * KN for v in curve["load_fixed_grip_N"]], color="#9467bd", lw=0.8,
                alpha=0.7, label="held grip's reaction")
        ue, le = equilibrium_curve(curve, window)
        if ue:
            ax.plot([v * MM for v in ue], [v * KN for v in le], color="black", lw=1.3,
                    label="equilibrium reading (both grips, one transit)")

    peak = summary["peak_load_N"] * KN
    u_peak = summary["displacement_at_peak_m"] * MM
    ax.plot([u_peak], [peak], "o", ms=9, mfc="none", mec="#d62728", mew=2,
            label=f"peak {peak:.2f} kN at {u_peak:.3f} mm")
    eq, u_eq = summary["equilibrium_peak_load_N"], summary["displacement_at_equilibrium_peak_m"]
    if eq is not None and u_eq is not None:
        ax.plot([u_eq * MM], [eq * KN], "s", ms=8, mfc="none", mec="#ff7f0e", mew=2,
                label=f"equilibrium peak {eq * KN:.2f} kN (both grips, one transit)")
    top = max(max(load), peak)
    for key, colour, text in (("test_peak_load_N", "black", "test peak"),
                              ("paper_dem_peak_load_N", "#2ca02c", "paper's DEM peak")):
        value = summary[key]
        if value is not None:
            ax.axhline(value * KN, ls="--", lw=1.3, color=colour, label=f"{text} {value * KN:.2f} kN")
            top = max(top, value * KN)

    ax.set_xlabel("gauge displacement (mm)")
    ax.set_ylabel("load (kN)")
    ax.set_title(summary["scene"])
    ax.set_xlim(left=min(0.0, min(u)))
    ax.set_ylim(bottom=min(0.0, min(load)), top=1.12 * top if top > 0 else None)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", framealpha=0.9)
    save(fig, path)
    plt.close(fig)


def plot_damage_map(plt, summary, bonds, path):
    from matplotlib.gridspec import GridSpec
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    g = summary["geometry"]
    y0 = g["origin_m"][1] * MM
    width = g["width_m"] * MM
    plates = [tuple(v * MM for v in p) for p in g["plates"]]  # (x0, length, z0, thickness)
    # The specimen's extent: the plate, or both plates of a lap joint.
    x0 = min(p[0] for p in plates)
    z0 = min(p[2] for p in plates)
    length = max(p[0] + p[1] for p in plates) - x0
    thick = max(p[2] + p[3] for p in plates) - z0
    hole_d = g["hole_diameter_m"] * MM
    hx, hy = (c * MM for c in g["hole_center_m"])
    margin = 0.04 * max(length, width)

    # The top view keeps the plate's true shape; the side view stretches z to a readable height.
    fig_w = 11.0
    top_h = min(6.0, max(1.5, 9.6 * (width + 2 * margin) / (length + 2 * margin)))
    side_h = 1.6
    fig = plt.figure(figsize=(fig_w, top_h + side_h + 2.1), constrained_layout=True)
    grid = GridSpec(2, 1, figure=fig, height_ratios=[top_h, side_h])
    top = fig.add_subplot(grid[0])
    side = fig.add_subplot(grid[1], sharex=top)

    outline = dict(fill=False, ec="0.25", lw=1.2, zorder=4)  # above dense damage
    for px, plength, pz, pthick in plates:
        top.add_patch(Rectangle((px, y0), plength, width, **outline))
        side.add_patch(Rectangle((px, pz), plength, pthick, **outline))
    if hole_d > 0:
        top.add_patch(Circle((hx, hy), hole_d / 2, fill=False, ec="0.25", lw=1.2, zorder=4))
        for xe in (hx - hole_d / 2, hx + hole_d / 2):  # the hole's edges seen from the side
            side.plot([xe, xe], [z0, z0 + thick], color="0.45", lw=1.0, ls=":", zorder=1)

    counts = {}
    # The more numerous mode first, so that the rarer one stays visible on top of it.
    n_mode = {m: sum(1 for b in bonds if b["mode"] == m) for m in MODE_COLOURS}
    for mode in sorted(MODE_COLOURS, key=lambda m: -n_mode[m]):
        colour = MODE_COLOURS[mode]
        for inter, marker in ((False, "o"), (True, "^")):
            sel = [b for b in bonds if b["mode"] == mode and b["interlaminar"] == inter]
            counts[(mode, inter)] = len(sel)
            if not sel:
                continue
            xs = [b["x_m"] * MM for b in sel]
            style = dict(s=16 if inter else 12, c=colour, marker=marker, alpha=0.75,
                         linewidths=0, zorder=3)
            top.scatter(xs, [b["y_m"] * MM for b in sel], **style)
            side.scatter(xs, [b["z_m"] * MM for b in sel], **style)

    handles = []
    for mode, colour in MODE_COLOURS.items():
        n_in, n_inter = counts[(mode, False)], counts[(mode, True)]
        label = f"{mode}: {n_in + n_inter}"
        if n_inter:
            label += f" ({n_inter} interlaminar)"
        handles.append(Line2D([], [], ls="none", marker="o", color=colour, label=label))
    n_inter = counts[("tension", True)] + counts[("shear", True)]
    handles.append(Line2D([], [], ls="none", marker="^", color="0.4",
                          label=f"interlaminar: {n_inter}"))

    first = summary["first_break"]
    if first is not None:
        star = dict(marker="*", s=260, c="gold", edgecolors="black", linewidths=1.0, zorder=5)
        top.scatter([first["x_m"] * MM], [first["y_m"] * MM], **star)
        side.scatter([first["x_m"] * MM], [first["z_m"] * MM], **star)
        handles.append(Line2D([], [], ls="none", marker="*", ms=15, mfc="gold", mec="black",
                              label=f"first break: {first['class']} {first['mode']} at "
                                    f"{first['load_N'] * KN:.2f} kN"))

    # The plate(s), and every broken bond even if one lies outside (a wrong origin_m shows).
    xs = [x0, x0 + length] + [b["x_m"] * MM for b in bonds]
    ys = [y0, y0 + width] + [b["y_m"] * MM for b in bonds]
    zs = [z0, z0 + thick] + [b["z_m"] * MM for b in bonds]
    top.set_xlim(min(xs) - margin, max(xs) + margin)
    top.set_ylim(min(ys) - margin, max(ys) + margin)
    top.set_aspect("equal", adjustable="datalim")
    top.set_ylabel("y (mm)")
    top.set_title("top view (x-y)", fontsize=10, loc="left")
    top.tick_params(labelbottom=False)
    zpad = 0.15 * (max(zs) - min(zs))
    side.set_ylim(min(zs) - zpad, max(zs) + zpad)
    side.set_xlabel("x (mm)")
    side.set_ylabel("z (mm)")
    side.set_title("side view (x-z), z stretched", fontsize=10, loc="left")
    for ax in (top, side):
        ax.grid(True, alpha=0.25)
    if not bonds:
        top.text(0.5, 0.5, "no broken bonds", transform=top.transAxes, ha="center", va="center",
                 fontsize=12, color="0.4")

    fig.suptitle(f"{summary['scene']}: {len(bonds)} broken bonds (undeformed positions)")
    # Below the side view, attached to it so that constrained layout makes room for it.
    one_row = sum(len(h.get_label()) + 6 for h in handles) < 130  # fits 11 in at 10 pt
    side.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.45),
                ncol=len(handles) if one_row else 2, frameon=False)
    save(fig, path)
    plt.close(fig)

    tol = 1e-6 * max(length, width)
    outside = [b for b in bonds
               if not (x0 - tol <= b["x_m"] * MM <= x0 + length + tol
                       and y0 - tol <= b["y_m"] * MM <= y0 + width + tol
                       and z0 - tol <= b["z_m"] * MM <= z0 + thick + tol)]
    if outside:
        what = "the plate" if len(plates) == 1 else "the joint"
        print(f"warning: {len(outside)} of {len(bonds)} broken bonds lie outside {what} "
              f"x {x0:g}..{x0 + length:g}, y {y0:g}..{y0 + width:g}, z {z0:g}..{z0 + thick:g} mm; "
              "is geometry.origin_m right?", file=sys.stderr)


def plot_layout(plt, summary, path):
    """Which part of a hybrid plate is which, from above: particles only, the overlap (both
    models), elements only; the hole, the grips' ends and the gauge's span."""
    g, c = summary["geometry"], summary["coupling"]
    x0, y0, _ = g["origin_m"]
    L, W = g["length_m"], g["width_m"]
    fig, ax = plt.subplots(figsize=(10, 2.6 if W < 0.3 * L else 5))
    colours = {"elements": "#c6dbef", "overlap": "#fdae6b", "particles": "#e6550d"}
    ax.add_patch(plt.Rectangle((x0 * MM, y0 * MM), L * MM, W * MM, facecolor=colours["elements"],
                               edgecolor="black", label="elements only"))
    w = c["overlap_width_m"]
    if c["region"] == "band":
        a, b = c["band_x_m"]
        ax.add_patch(plt.Rectangle(((a - w) * MM, y0 * MM), (b - a + 2 * w) * MM, W * MM,
                                   facecolor=colours["overlap"], edgecolor="none",
                                   label=f"overlap ({w * MM:.3g} mm: both models)"))
        ax.add_patch(plt.Rectangle((a * MM, y0 * MM), (b - a) * MM, W * MM,
                                   facecolor=colours["particles"], edgecolor="none",
                                   label="particles only"))
    else:
        cx, cy = c["axis_m"]
        r = c["particle_radius_m"]
        ax.add_patch(plt.Circle((cx * MM, cy * MM), (r + w) * MM, facecolor=colours["overlap"],
                                edgecolor="none", label=f"overlap ({w * MM:.3g} mm: both models)"))
        ax.add_patch(plt.Circle((cx * MM, cy * MM), r * MM, facecolor=colours["particles"],
                                edgecolor="none", label="particles only"))
    if g["hole_diameter_m"] > 0:
        hx, hy = g["hole_center_m"]
        ax.add_patch(plt.Circle((hx * MM, hy * MM), g["hole_diameter_m"] / 2 * MM, facecolor="white",
                                edgecolor="black", label="hole"))
    ax.set_xlim((x0 - 0.02 * L) * MM, (x0 + 1.02 * L) * MM)
    ax.set_ylim((y0 - 0.1 * W) * MM, (y0 + 1.1 * W) * MM)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{summary['scene']}: the hybrid model's regions (elements of "
                 f"{c['element_size_m'] * MM:.3g} mm at the overlap)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=4, fontsize=8, frameon=False)
    fig.tight_layout()
    save(fig, path)
    plt.close(fig)


def check_peak(summary, curve):
    """The summary's peak should be the curve's maximum; say so if they disagree."""
    loads = curve["load_N"]
    i = max(range(len(loads)), key=loads.__getitem__)
    peak = summary["peak_load_N"]
    if abs(loads[i] - peak) > 0.005 * max(abs(peak), 1e-12):
        print(f"warning: summary.json peak_load_N = {peak:g} N but the largest load_N in "
              f"load_displacement.csv is {loads[i]:g} N", file=sys.stderr)


def main(argv):
    parser = argparse.ArgumentParser(
        description="Write load_displacement.png and damage_map.png for an fdem results directory.")
    parser.add_argument("results_dir", type=Path, help="directory holding summary.json, "
                        "load_displacement.csv and broken_bonds.csv; the PNGs go there too")
    args = parser.parse_args(argv)
    d = args.results_dir

    try:
        if not d.is_dir():
            raise InputError(f"{d}: no such directory")
        names = ("summary.json", "load_displacement.csv", "broken_bonds.csv")
        missing = [n for n in names if not (d / n).is_file()]
        if missing:
            raise InputError(f"{d}: missing {', '.join(missing)}")
        summary = read_summary(d / "summary.json")
        curve = read_load_displacement(d / "load_displacement.csv")
        bonds = read_broken_bonds(d / "broken_bonds.csv")
    except (InputError, OSError, UnicodeDecodeError) as e:
        print(f"plot_run.py: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT

    joint = None
    if summary["specimen"] == "lap joint":
        # plot_joint.py imports this file as `plot_run`: let it find this module, not a second copy
        # (whose InputError would not be the one caught here).
        sys.modules.setdefault("plot_run", sys.modules[__name__])
        sys.dont_write_bytecode = True  # no __pycache__ in the source tree
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        try:
            import plot_joint
        except ImportError as e:
            print(f"plot_run.py: error: plot_joint.py cannot be imported by {sys.executable} ({e})",
                  file=sys.stderr)
            return EXIT_NO_MATPLOTLIB
        if plot_joint.np is None:
            print(f"plot_run.py: error: numpy cannot be imported by {sys.executable} "
                  f"({plot_joint.NUMPY_ERROR}); use Debian's /usr/bin/python3 with python3-numpy",
                  file=sys.stderr)
            return EXIT_NO_MATPLOTLIB
        try:
            joint = plot_joint.read_inputs(d)
        except (InputError, plot_joint.InputError, OSError, UnicodeDecodeError) as e:
            print(f"plot_run.py: error: {e}", file=sys.stderr)
            return EXIT_BAD_INPUT

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_run.py: error: matplotlib cannot be imported by {sys.executable} ({e}); "
              "use Debian's /usr/bin/python3 with python3-matplotlib", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB

    check_peak(summary, curve)
    outputs = (d / "load_displacement.png", d / "damage_map.png")
    plot_load_displacement(plt, summary, curve, outputs[0])
    plot_damage_map(plt, summary, bonds, outputs[1])
    if joint is not None:
        outputs += tuple(plot_joint.plot_all(plt, joint, d))
    if summary["coupling"] is not None:
        plot_layout(plt, summary, d / "layout.png")
        outputs += (d / "layout.png",)
    for p in outputs:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
