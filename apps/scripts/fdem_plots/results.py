"""Reading an fdem run's results: summary.json and the CSV files, checked, with errors that
name the file, the line, the column or the key (InputError)."""

import bisect
import csv
import json
import math
from pathlib import Path

from .columns import COLUMNS

try:
    import numpy as np
except ImportError as _e:  # the joint readers need it; the command reports it (exit status 1)
    np = None
    NUMPY_ERROR = _e


def NUMPY_ERROR_TEXT():
    """Why numpy could not be imported ('' if it was)."""
    return "" if np is not None else str(NUMPY_ERROR)

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 1

# The columns the plots read (the files hold them all: common/results_columns.txt).
LOAD_COLUMNS = ["step", "time_s", "grip_displacement_m", "gauge_displacement_m", "load_N",
                "stress_Pa", "broken_bonds"]
BROKEN_COLUMNS = ["step", "x_m", "y_m", "z_m", "class", "mode", "interlaminar", "load_N"]
JOINT_BROKEN_COLUMNS = BROKEN_COLUMNS + ["plate"]
PARTICLE_COLUMNS = COLUMNS["particles_final.csv"]
for _needed, _file in ((LOAD_COLUMNS, "load_displacement.csv"),
                       (JOINT_BROKEN_COLUMNS, "broken_bonds.csv")):
    assert set(_needed) <= set(COLUMNS[_file]), (_file, _needed)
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


def check_bond_row(row, where):
    """A broken_bonds.csv row's mode, class and interlaminar flag; InputError naming the column."""
    if row["mode"] not in MODE_COLOURS:
        raise InputError(f"{where}, column mode: '{row['mode']}', expected tension or shear")
    if row["class"] not in BOND_CLASSES:
        raise InputError(f"{where}, column class: '{row['class']}', expected one of "
                         f"{'|'.join(BOND_CLASSES)}")
    if row["interlaminar"] not in ("0", "1"):
        raise InputError(f"{where}, column interlaminar: '{row['interlaminar']}', "
                         "expected 0 or 1")


def read_broken_bonds(path):
    bonds = []
    for line, row in read_csv(path, BROKEN_COLUMNS):
        where = f"{path}, line {line}"
        b = {c: parse_float(row[c], f"{where}, column {c}") for c in ("x_m", "y_m", "z_m")}
        check_bond_row(row, where)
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




PLATE_NAMES = ("lower", "upper")
PLATE_COLOURS = ("#4c72b0", "#dd8452")  # muted blue, muted orange: not the modes' red and blue
INTERLAMINAR_COLOUR = "#d62728"
LAP_MARGIN_M = 0.015  # the section and side-view close-ups show the lap +- this
# The balls a section panel and the side view draw: centres within R (1 + SECTION_TOL) of the cut,
# the tolerance absorbing the CSV files' significant digits. (Which broken bonds a cut holds is
# fdem's to say: summary.json's rows.)
SECTION_TOL = 1e-6
OUTPUTS = ("damage_top.png", "damage_side.png", "damage_sections.png")


def read_joint_summary(path):
    """The keys of summary.json that the joint plots need; InputError naming a key otherwise."""
    s = load_summary_json(path)
    if s.get("specimen") != "lap joint":
        raise InputError(f"{path}: 'specimen' = {json.dumps(s.get('specimen'))}, expected "
                         "\"lap joint\" (these plots are for lap joints)")
    out = {"scene": s["scene"], "peak_load_N": number(s, "peak_load_N", path),
           "equilibrium_peak_load_N": optional_number(s, "equilibrium_peak_load_N", path)}

    lattice = s.get("lattice")
    if not isinstance(lattice, dict):
        raise InputError(f"{path}: key 'lattice' missing or not an object")
    out["radius_m"] = number(lattice, "radius_m", path, "lattice.")
    if out["radius_m"] <= 0:
        raise InputError(f"{path}: 'lattice.radius_m' = {out['radius_m']}, expected > 0")

    geometry = s.get("geometry")
    if not isinstance(geometry, dict):
        raise InputError(f"{path}: key 'geometry' missing or not an object")
    g = {k: number(geometry, k, path, "geometry.")
         for k in ("width_m", "thickness_m", "hole_diameter_m", "lap_length_m",
                   "washer_diameter_m")}
    for k in ("width_m", "thickness_m"):
        if g[k] <= 0:
            raise InputError(f"{path}: 'geometry.{k}' = {g[k]}, expected > 0")
    for k, n in (("lower_plate_x_m", 2), ("upper_plate_x_m", 2), ("hole_center_m", 2)):
        if k not in geometry:
            raise InputError(f"{path}: key 'geometry.{k}' missing")
        g[k] = vector(geometry[k], n, path, f"geometry.{k}")
    for k in ("lower_plate_x_m", "upper_plate_x_m"):
        if not g[k][0] < g[k][1]:
            raise InputError(f"{path}: 'geometry.{k}' = {g[k]}, expected [x0, x1] with x0 < x1")
    out["geometry"] = g

    joint = s.get("joint")
    if not isinstance(joint, dict):
        raise InputError(f"{path}: key 'joint' missing or not an object")
    sections = joint.get("sections")
    if not isinstance(sections, dict):
        raise InputError(f"{path}: key 'joint.sections' missing or not an object")
    for kind, at in (("longitudinal", "y_m"), ("transverse", "x_m")):
        cuts = sections.get(kind)
        if not isinstance(cuts, list):
            raise InputError(f"{path}: key 'joint.sections.{kind}' missing or not a list")
        parsed = []
        for i, cut in enumerate(cuts):
            where = f"joint.sections.{kind}[{i}]."
            if not isinstance(cut, dict):
                raise InputError(f"{path}: 'joint.sections.{kind}[{i}]' is not an object")
            rows = cut.get("rows")
            if not (isinstance(rows, list) and all(isinstance(k, int) and k >= 0 for k in rows)):
                raise InputError(f"{path}: key '{where}rows' (the cut's rows of broken_bonds.csv) "
                                 "missing or not a list of row numbers (a run made before fdem "
                                 "listed them: run it again)")
            parsed.append({"at_m": number(cut, at, path, where),
                           "broken": number(cut, "broken", path, where),
                           "interlaminar": number(cut, "interlaminar", path, where),
                           "rows": rows})
        out[kind] = parsed

    # Every bolt's axis (a pattern's; older summaries have the one hole's centre only).
    g["bolt_axes_m"] = [vector(b["axis_m"], 2, path, f"joint.bolts[{i}].axis_m")
                        for i, b in enumerate(joint.get("bolts") or [])
                        if isinstance(b, dict) and "axis_m" in b] or [g["hole_center_m"]]

    bolt = joint.get("bolt")
    out["tilt_final_deg"] = None
    if isinstance(bolt, dict) and "tilt_final_deg" in bolt:
        out["tilt_final_deg"] = number(bolt, "tilt_final_deg", path, "joint.bolt.", True)
    by_plate = joint.get("broken_bonds_by_plate")
    out["by_plate"] = None
    if isinstance(by_plate, dict) and all(isinstance(by_plate.get(p), dict) for p in PLATE_NAMES):
        out["by_plate"] = {p: {k: number(by_plate[p], k, path, f"joint.broken_bonds_by_plate.{p}.")
                               for k in ("total", "interlaminar")} for p in PLATE_NAMES}
    return out


def read_joint_bonds(path):
    """broken_bonds.csv as numpy arrays: xyz (n, 3), mode, cls (str), interlaminar (bool), plate."""
    xyz, mode, cls, inter, plate = [], [], [], [], []
    for line, row in read_csv(path, JOINT_BROKEN_COLUMNS):
        where = f"{path}, line {line}"
        xyz.append([parse_float(row[c], f"{where}, column {c}") for c in ("x_m", "y_m", "z_m")])
        check_bond_row(row, where)
        if row["plate"] not in ("0", "1"):
            raise InputError(f"{where}, column plate: '{row['plate']}', expected 0 or 1")
        mode.append(row["mode"])
        cls.append(row["class"])
        inter.append(row["interlaminar"] == "1")
        plate.append(int(row["plate"]))
    return {"xyz": np.array(xyz, dtype=float).reshape(-1, 3), "mode": np.array(mode, dtype=str),
            "class": np.array(cls, dtype=str), "interlaminar": np.array(inter, dtype=bool),
            "plate": np.array(plate, dtype=int)}


def read_particles(path):
    """particles_final.csv as numpy arrays: x0 (n, 3), u (n, 3), plate (n)."""
    with open(path) as f:
        first = f.readline()
    header = [h.strip() for h in first.strip().split(",")] if first.strip() else []
    if not header:
        raise InputError(f"{path}: empty file, expected the header line "
                         f"{','.join(PARTICLE_COLUMNS)}")
    missing = [c for c in PARTICLE_COLUMNS if c not in header]
    if missing:
        raise InputError(f"{path}: column{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                         f"missing; the header is {','.join(header)}")
    with open(path) as f:
        f.readline()
        if not any(line.strip() for line in f):
            raise InputError(f"{path}: no data rows, only the header")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2,
                          usecols=[header.index(c) for c in PARTICLE_COLUMNS])
    except (ValueError, IndexError) as e:
        raise InputError(first_bad_line(path, header) or f"{path}: {e}") from None
    bad = ~np.isfinite(data).all(axis=1)
    if bad.any():
        raise InputError(f"{path}, line {int(np.argmax(bad)) + 2}: a value is not finite")
    plate = data[:, 6]
    bad = (plate != 0) & (plate != 1)
    if bad.any():
        raise InputError(f"{path}, line {int(np.argmax(bad)) + 2}, column plate: "
                         f"'{plate[bad][0]:g}', expected 0 or 1")
    return {"x0": data[:, 0:3], "u": data[:, 3:6], "plate": plate.astype(int)}


def first_bad_line(path, header):
    """Where numpy.loadtxt failed, found again line by line: 'PATH, line N: ...' or None."""
    with open(path) as f:
        f.readline()
        for line, text in enumerate(f, start=2):
            if not text.strip():
                continue
            fields = [v.strip() for v in text.rstrip("\r\n").split(",")]
            if len(fields) != len(header):
                return f"{path}, line {line}: {len(fields)} fields, expected {len(header)}"
            for name, value in zip(header, fields):
                if name in PARTICLE_COLUMNS:
                    try:
                        float(value)
                    except ValueError:
                        return f"{path}, line {line}, column {name}: '{value}' is not a number"
    return None


def read_inputs(results_dir):
    """Everything the joint plots need from RESULTS_DIR; InputError (or OSError) otherwise."""
    d = Path(results_dir)
    if not d.is_dir():
        raise InputError(f"{d}: no such directory")
    names = ("summary.json", "broken_bonds.csv", "particles_final.csv")
    missing = [n for n in names if not (d / n).is_file()]
    if "summary.json" in missing:
        raise InputError(f"{d}: missing {', '.join(missing)}")
    summary = read_joint_summary(d / "summary.json")  # first: is it a lap joint?
    if missing:
        raise InputError(f"{d}: missing {', '.join(missing)}")
    return {"summary": summary,
            "bonds": read_joint_bonds(d / "broken_bonds.csv"),
            "particles": read_particles(d / "particles_final.csv")}

