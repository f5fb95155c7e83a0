#!/usr/bin/python3
"""The hybrid model against the pure particle model: each study runs its cases with `fdem run` and
writes its table (CSV, Markdown) and, for the error-against-run-time study, a plot (PNG) to
apps/validation/hybrid/<study>.*. The per-run results stay under results/hybrid_studies/.

  plates        the paper's three plates at 5 layers (the scenes' resolution), pure DEM and hybrid
                (the *_hybrid scenes): peak and equilibrium peak, initial stiffness, the first
                bond to break, wall time, the hybrid's errors against the DEM run
  error_runtime the holed plate: DEM at 3, 5 and 7 layers; hybrid at 5 layers with particle bands of
                half-length 10, 15 and 25 mm and overlap elements of 2 and 4 ball spacings (overlap
                8 spacings), and the scene with lumped multipliers; the peak's error against the
                7-layer DEM run and against the test, against wall time
  coupling_cost the holed plate's first 0.3 mm of grip travel (elastic) with overlaps of 2, 4, 8 and
                16 ball spacings (elements of 2), full and lumped: the coupling's time per step
                against the overlap's balls, beside the particles' and the continuum's
  fe_grips      the three hybrid plates held over 50 mm at each end in clamped FE grips (the tests'
                grips, Loading/grip length = 0.05): where they break and what they carry
  joints        the paper's two joints at 5 layers with the one material, pure DEM and hybrid
                (joint_e25_hybrid, joint_e40_hybrid): capacity, stiffness, first break, the failure
                mode by the numbers (broken bonds by class, interlaminar share, each plate's
                cleavage split, the transverse sections), wall time, the hybrid's errors
  joint_error_runtime_e25, joint_error_runtime_e40  one joint each: pure DEM at 3, 5 and 7
                layers; hybrid at 5 layers with three particle bands (JOINT_BANDS) and overlap
                elements of 2 and 4 ball spacings; the capacity's error against the 5-layer DEM
                run (the material's resolution) and the test, against wall time (e25 about 75
                minutes on two cores, e40 about 3 hours)
  three_bolts   three bolts in a row at 5 layers: pure DEM and hybrid with a band over the lap:
                capacity, the bolts' shares at the peak beside the spring estimate, each bolt's
                failure mode per plate, the first break's bolt, wall time, memory, the hybrid's
                errors
  three_bolts_coarse  the same at 3 layers (the strengths at another lattice: a study), and a
                hybrid with a 12.5 mm patch per bolt
  two_by_two    joint_2x2_hybrid and its pure particle twin at 5 layers (the twin about 8 hours
                on two cores)
  two_by_two_coarse  the same at 3 layers (75 minutes, the twin 63 of them)
  cost_growth   hybrid joints with a patch per bolt over the first 0.5 mm of grip travel: 1, 3 and
                4 bolts, and the 2 x 2 joint's plates 0.3, 0.6 and 1.15 m long: time per step
                (particles, coupling, continuum), setup, memory
  waves         the wave test (wave_hybrid): reflected energy at the first overlap and what is left
                behind at the second, against the pulse's half-width (1, 2, 4, 8 elements) and the
                element size (1, 2, 4 ball spacings; overlap 8 spacings), full and lumped
                multipliers, longitudinal and shear pulses; the leapfrog's drift

Usage: apps/scripts/hybrid_studies.py [STUDY...] [--resume] [--fdem PATH]
(default: all; plates takes about 10 minutes on two cores, error_runtime about 15, waves 10,
fe_grips 4, coupling_cost 2). Each finished case's inputs and summary are kept in
apps/validation/hybrid/runs/<study>/<case>.json. --resume reuses a case's results/ directory when
its inputs are those asked for, else the kept record of a run of those inputs (any study's), else
copies the run of another study's case with the same inputs; after a change to the model, delete
the records (and results/) of the cases it touches. Needs the build (./setup.sh)
and matplotlib for the plot.
"""
import argparse
import csv
import glob
import json
import math
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
QUICK = ["Output/snapshots=0", "Output/plots=false"]
# These studies compare the coupling with its pure-DEM twin and were made with the plate scenes'
# own strengths until 2026-12-18 (fitted one by one, brittle; now the one material's,
# materials/extren500.prm): they pin them, so that their tables stay what they say.
PLATES_FIT = ["Bond strength/xx/normal strength=318.6e6", "Bond strength/yy/normal strength=54.4e6",
              "Bond strength/xy/normal strength=44.7e6", "Bond strength/xx/fracture energy=0"]


# The material's strengths are tied to its 5-layer lattice; the resolution study takes them at 3
# and 7 layers as a study.
ANY_LATTICE = "Bond strength/calibrated ball radius=0"


def case(name, scene, sets=(), pinned=PLATES_FIT):
    return {"name": name, "scene": scene, "sets": list(QUICK) + list(pinned) + list(sets)}


def joint_case(name, scene, sets=()):
    """A joint with the one material as shipped (nothing pinned)."""
    return case(name, scene, sets, pinned=())


# The joints' particle bands (Coupling/size, m: the scenes' own, the least that holds the lap, and
# two more), for the error against run time.
JOINT_BANDS = {"e25": (0.027, 0.035, 0.045), "e40": (0.042, 0.05, 0.06)}


# A patch of particles round each bolt (the 2 x 2 scene's own region), and the larger joints.
PATCH = ["Coupling/region=around axis"]
THREE_BOLTS = (
    ("3bolt_dem", "joint_3bolt_hybrid", ["Scene/model=dem"]),
    ("3bolt_band", "joint_3bolt_hybrid", []),
    ("3bolt_patches", "joint_3bolt_hybrid", PATCH + ["Coupling/size=0.0125"]),
)
TWO_BY_TWO = (
    ("2x2_dem", "joint_2x2_hybrid", ["Scene/model=dem"]),
    ("2x2_patches", "joint_2x2_hybrid", []),
)
COARSE = ["Lattice/layers through thickness=3", ANY_LATTICE]


STUDIES = {
    "plates": [
        case("hole_dem", "plate_hole"),
        case("hole_hybrid", "plate_hole_hybrid"),
        case("longitudinal_dem", "plate_longitudinal"),
        case("longitudinal_hybrid", "plate_longitudinal_hybrid"),
        case("transverse_dem", "plate_transverse"),
        case("transverse_hybrid", "plate_transverse_hybrid"),
    ],
    "error_runtime": [
        case("dem_3", "plate_hole", ["Lattice/layers through thickness=3", ANY_LATTICE]),
        case("dem_5", "plate_hole"),
        case("dem_7", "plate_hole", ["Lattice/layers through thickness=7", ANY_LATTICE]),
    ]
    + [
        case(f"hybrid_{int(size * 1e3)}mm_e{e}", "plate_hole_hybrid",
             [f"Coupling/size={size}", f"Coupling/element size={e}", "Coupling/overlap width=8"])
        for size in (0.010, 0.015, 0.025)
        for e in (2, 4)
    ]
    + [case("hybrid_15mm_e2_lumped", "plate_hole_hybrid",
            ["Coupling/multipliers=lumped", "Coupling/weight floor=0.25"])],
    "coupling_cost": [
        case(f"overlap_{w}_{kind}", "plate_hole_hybrid",
             [f"Coupling/overlap width={w}", f"Coupling/multipliers={kind}",
              "Coupling/weight floor=" + ("0.25" if kind == "lumped" else "0.001"),
              "Loading/max grip displacement=0.0003"])
        for kind in ("full", "lumped")
        for w in (2, 4, 8, 16)
    ],
    "fe_grips": [
        case(f"{plate}_hybrid_grips", f"plate_{plate}_hybrid",
             ["Loading/grip length=0.05", "Loading/grip mode=clamped"])
        for plate in ("hole", "longitudinal", "transverse")
    ],
    "joints": [
        joint_case(f"{j}_{model}", f"joint_{j}" + ("_hybrid" if model == "hybrid" else ""))
        for j in ("e25", "e40")
        for model in ("dem", "hybrid")
    ],
    # One study per joint (the 40 mm one's 7-layer twin alone takes about 85 minutes).
    **{f"joint_error_runtime_{j}": [
        joint_case(f"{j}_dem_{n}", f"joint_{j}",
                   [f"Lattice/layers through thickness={n}", ANY_LATTICE] if n != 5 else [])
        for n in (3, 5, 7)
    ] + [
        # The scene's own band (the first, elements of 2 spacings) with no --set: the joints
        # study's run of it, reused under --resume.
        joint_case(f"{j}_hybrid_{int(round(size * 1e3))}mm_e{e}", f"joint_{j}_hybrid",
                   [] if (size, e) == (JOINT_BANDS[j][0], 2)
                   else [f"Coupling/size={size}", f"Coupling/element size={e}"])
        for size in JOINT_BANDS[j]
        for e in (2, 4)
    ] for j in ("e25", "e40")},
    # The larger joints, pure DEM against hybrid: three bolts in a row (a band over the lap, or a
    # patch round each bolt) and 2 x 2 (a patch per bolt), at the material's resolution and at 3
    # layers (a study: the strengths at another lattice).
    # At 5 layers without the 12.5 mm patches: at 3 layers they leave the net section's ligaments
    # in elements and run to the travel limit (an hour and more at 5 layers); patches that hold
    # the ligaments (a radius an element past the 20 mm edge distance) come within an element of
    # the plates' ends (25 mm end distance) or cross them in part, leaving slivers of elements:
    # the band is this joint's region.
    "three_bolts": [joint_case(n, scene, sets) for n, scene, sets in THREE_BOLTS[:2]],
    "three_bolts_coarse": [joint_case(n, scene, sets + COARSE) for n, scene, sets in THREE_BOLTS],
    "two_by_two": [joint_case(n, scene, sets) for n, scene, sets in TWO_BY_TWO],
    "two_by_two_coarse": [joint_case(n, scene, sets + COARSE) for n, scene, sets in TWO_BY_TWO],
    # What a hybrid joint costs against its bolts (1, 3, 4; a patch per bolt) and, at 2 x 2,
    # against its plates' length: the first 0.5 mm of grip travel (elastic), time per step and
    # memory.
    "cost_growth": [
        joint_case(f"{b}bolt_{int(round(length * 1e3))}mm", scene,
                   list(PATCH) + ([f"Coupling/size={size}"] if size else [])
                   + [f"Geometry/length={length}", "Loading/max grip displacement=0.0005"])
        for b, scene, size, length in ((1, "joint_e40_hybrid", 0.0125, 0.166),
                                       (3, "joint_3bolt_hybrid", 0.0125, 0.196),
                                       (4, "joint_2x2_hybrid", None, 0.3),
                                       (4, "joint_2x2_hybrid", None, 0.6),
                                       (4, "joint_2x2_hybrid", None, 1.15))
    ],
    "waves": [
        case(f"{pol}_{kind}_e{e}_w{w}", "wave_hybrid",
             [f"Wave/polarisation={pol}", f"Coupling/multipliers={kind}",
              "Coupling/weight floor=" + ("0.25" if kind == "lumped" else "0.001"),
              f"Coupling/element size={e}", "Coupling/overlap width=8", f"Wave/half width={w}"])
        for pol in ("longitudinal", "shear")
        for kind in ("full", "lumped")
        for e in (1, 2, 4)
        for w in (1, 2, 4, 8)
    ],
}
# The pure-DEM case each tension study's errors are measured against, per case (none: fe_grips).
REFERENCE = {"plates": lambda name: name.split("_")[0] + "_dem",
             "error_runtime": lambda name: "dem_7",
             "joints": lambda name: name.split("_")[0] + "_dem",
             **{f"joint_error_runtime_{j}": (lambda name: name.split("_")[0] + "_dem_5")
                for j in ("e25", "e40")},
             **{study: (lambda name: name.split("_")[0] + "_dem")
                for study in ("three_bolts", "three_bolts_coarse", "two_by_two",
                              "two_by_two_coarse")}}


def same_run(d, asked):
    """True if the results directory d holds a finished run of the inputs asked for."""
    stamp, summary = os.path.join(d, "inputs.json"), os.path.join(d, "summary.json")
    if not (os.path.exists(summary) and os.path.exists(stamp)):
        return False
    with open(stamp) as f:
        return json.load(f) == asked


# Each finished case's inputs and summary.json, kept in the tree (about 12 kB a case), so that a
# study longer than a session can be finished in another, and a table regenerated without its
# runs: --resume takes a case from here when results/ does not hold it.
STORE = os.path.join(ROOT, "apps", "validation", "hybrid", "runs")


def stored_summary(study, name, asked):
    """The stored summary of a run of the inputs asked for (this study's case first, then any
    study's), or None."""
    own = os.path.join(STORE, study, name + ".json")
    for path in [own] + sorted(glob.glob(os.path.join(STORE, "*", "*.json"))):
        if os.path.exists(path):
            with open(path) as f:
                record = json.load(f)
            if record["inputs"] == asked:
                if path != own:
                    print(f"hybrid_studies: {name}: reusing the stored {path}", flush=True)
                return record["summary"]
    return None


def store_summary(study, name, asked, summary):
    os.makedirs(os.path.join(STORE, study), exist_ok=True)
    path = os.path.join(STORE, study, name + ".json")
    with open(path + ".tmp", "w") as f:
        json.dump({"inputs": asked, "summary": summary}, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".tmp", path)


def run_case(fdem, out, c, resume, study):
    d = os.path.join(out, c["name"])
    summary = os.path.join(d, "summary.json")
    stamp = os.path.join(d, "inputs.json")
    asked = {"scene": c["scene"], "sets": c["sets"]}
    if resume and not same_run(d, asked):
        kept = stored_summary(study, c["name"], asked)
        if kept is not None:
            return kept
    if resume:
        if not same_run(d, asked):
            # The same run made for another study (the joints' 5-layer runs serve three studies).
            studies = os.path.dirname(out)
            for other in sorted(glob.glob(os.path.join(studies, "*", "*"))):
                if os.path.abspath(other) != os.path.abspath(d) and same_run(other, asked):
                    print(f"hybrid_studies: {c['name']}: reusing {other}", flush=True)
                    shutil.rmtree(d, ignore_errors=True)
                    shutil.copytree(other, d)
                    break
        if same_run(d, asked):
            with open(summary) as g:
                result = json.load(g)
            store_summary(study, c["name"], asked, result)
            return result
    cmd = [fdem, "run", os.path.join(ROOT, "apps", "scenes", c["scene"] + ".prm"), "--output", d,
           "--quiet"]
    for s in c["sets"]:
        cmd += ["--set", s]
    print("hybrid_studies:", c["name"], flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"hybrid_studies: {c['name']} failed (exit {r.returncode}):\n{r.stdout}")
    with open(stamp, "w") as f:
        json.dump(asked, f)
    with open(summary) as g:
        result = json.load(g)
    store_summary(study, c["name"], asked, result)
    return result


def row_of(name, s):
    fb = s.get("first_break") or {}
    perf = s.get("performance", {})
    cp = s.get("coupling") or {}
    return {
        "case": name,
        "model": s.get("model"),
        "layers": (s.get("lattice", {}).get("balls") or ["", "", ""])[2],
        "particles": s.get("n_particles"),
        "fe_dofs": s.get("n_fe_dofs", 0),
        "peak_kN": s["peak_load_N"] / 1e3,
        "equilibrium_peak_kN": s["equilibrium_peak_load_N"] / 1e3,
        "stiffness_MN_per_m": s["initial_stiffness_N_per_m"] / 1e6,
        "first_break": "{} {} at ({:.1f}, {:.1f}, {:.2f}) mm".format(
            fb.get("class", "-"), fb.get("mode", ""), 1e3 * fb.get("x_m", math.nan),
            1e3 * fb.get("y_m", math.nan), 1e3 * fb.get("z_m", math.nan)),
        "first_break_kN": fb.get("load_N", math.nan) / 1e3,
        "overlap_breaks": s.get("overlap_breaks", 0),
        "band_half_length_mm": (1e3 * (cp["band_x_m"][1] - cp["band_x_m"][0]) / 2
                                if cp.get("band_x_m") else ""),
        "element_spacings": (round(cp["element_size_m"] / (2 * s["lattice"]["radius_m"]))
                             if cp.get("element_size_m") and "radius_m" in s.get("lattice", {})
                             else ""),
        "wall_s": s["wall_time_s"],
        "loop_s": perf.get("time_loop_s", s["wall_time_s"]),
        "coupling_share": (perf["coupling_s"] / perf["time_loop_s"]
                           if "coupling_s" in perf else 0.0),
    }


def joint_row_of(name, s):
    """A joint's row: the tension row and its failure mode by the numbers."""
    r = row_of(name, s)
    j, b = s["joint"], s["broken_bonds"]
    r["layers"] = round(s["geometry"]["thickness_m"] / (2 * s["lattice"]["radius_m"]))
    r["broken_bonds"] = b["total"]
    r["interlaminar_share"] = b["interlaminar"] / max(1, b["total"])
    for plate in ("lower", "upper"):
        c = j["cleavage"][plate]
        r[f"cleavage_{plate}"] = f"{c['split_columns']} of {c['columns']}"
    r["broken_by_class"] = " ".join(f"{k} {v}" for k, v in sorted(b["by_class"].items()) if v)
    r["transverse_sections"] = " ".join(str(t["broken"]) for t in j["sections"]["transverse"])
    return r


def larger_joint_row_of(name, s):
    """A multi-bolt joint's row: the tension row, the bolts' shares at the peak beside the spring
    estimate, each bolt's failure mode in each plate, where it broke first, memory."""
    r = row_of(name, s)
    j, b = s["joint"], s["broken_bonds"]
    loads = j["bolt_loads"]
    r["layers"] = round(s["geometry"]["thickness_m"] / (2 * s["lattice"]["radius_m"]))
    r["bolt_shares"] = " ".join(f"{x:.3f}" for x in loads["shares_at_peak"])
    r["spring_estimate"] = " ".join(f"{x:.3f}" for x in loads["spring_estimate_shares"])
    r["failure_lower_upper"] = ", ".join(
        f"{bolt['failure']['lower']['mode']} / {bolt['failure']['upper']['mode']}"
        for bolt in j["bolts"])
    first = j.get("breaks_first") or {}
    r["breaks_first"] = f"bolt {first['bolt']}, {first['plate']}" if first else ""
    r["broken_bonds"] = b["total"]
    r["interlaminar_share"] = b["interlaminar"] / max(1, b["total"])
    r["memory_MB"] = s["performance"].get("peak_memory_bytes", math.nan) / 2**20
    return r


def wave_row_of(name, s):
    cp = s.get("coupling") or {}
    pol, kind, e, w = name.split("_")
    return {
        "case": name,
        "polarisation": pol,
        "multipliers": kind,
        "element_spacings": int(e[1:]),
        "half_width_elements": float(w[1:]),
        "reflected_energy_fraction": s["reflected_energy_fraction"],
        "second_overlap_reflected_fraction": s["second_overlap_reflected_fraction"],
        "energy_drift": s["energy_drift"],
        "steps": s["steps"],
        "wall_s": s["wall_time_s"],
    }


def cost_row_of(name, s):
    perf = s["performance"]
    steps = s["steps"]
    coupling = perf["coupling_s"] / steps
    continuum = perf["continuum_s"] / steps
    particles = perf["time_per_step_s"] - coupling - continuum
    return {
        "case": name,
        "multipliers": s["coupling"]["multipliers"],
        "overlap_spacings": s["coupling"]["overlap_width_spacings"],
        "overlap_particles": s["n_overlap_particles"],
        "multiplier_rows": s["coupling"]["multiplier_rows"],
        "factor_nonzeros": s["coupling"]["nonzeros_factor"],
        "particles": s["n_particles"],
        "fe_dofs": s["n_fe_dofs"],
        "coupling_us_per_step": 1e6 * coupling,
        "particles_us_per_step": 1e6 * particles,
        "continuum_us_per_step": 1e6 * continuum,
        "coupling_over_particles": coupling / particles,
        "steps": steps,
    }


def growth_row_of(name, s):
    """A hybrid joint's size and cost: bolts, plate length, particles, elements, time per step
    (particles, coupling, continuum), setup and memory."""
    perf = s["performance"]
    steps = s["steps"]
    coupling = perf["coupling_s"] / steps
    continuum = perf["continuum_s"] / steps
    return {
        "case": name,
        "bolts": len(s["joint"]["bolts"]),
        "plate_length_m": s["geometry"]["length_m"],
        "particles": s["n_particles"],
        "overlap_particles": s["n_overlap_particles"],
        "fe_dofs": s["n_fe_dofs"],
        "ms_per_step": 1e3 * perf["time_per_step_s"],
        "particles_ms_per_step": 1e3 * (perf["time_per_step_s"] - coupling - continuum),
        "coupling_ms_per_step": 1e3 * coupling,
        "continuum_ms_per_step": 1e3 * continuum,
        "setup_s": perf["setup_s"],
        "memory_MB": perf.get("peak_memory_bytes", math.nan) / 2**20,
        "time_step_s": s["time_step_s"],
    }


# The rows of the studies that are not tension tests.
ROW_OF = {"waves": wave_row_of, "coupling_cost": cost_row_of, "joints": joint_row_of,
          "joint_error_runtime_e25": joint_row_of, "joint_error_runtime_e40": joint_row_of,
          "three_bolts": larger_joint_row_of,
          "three_bolts_coarse": larger_joint_row_of, "two_by_two": larger_joint_row_of,
          "two_by_two_coarse": larger_joint_row_of, "cost_growth": growth_row_of}
# The studies whose rows are tension tests (their errors against the reference are added).
TENSION_ROWS = (row_of, joint_row_of, larger_joint_row_of)


def add_errors(study, rows, summaries):
    """Each tension row's errors against its pure-DEM reference (if the study has one) and its
    peak's against the test."""
    by_name = {r["case"]: r for r in rows}
    for r in rows:
        if study in REFERENCE:
            ref = by_name[REFERENCE[study](r["case"])]
            r["peak_error"] = r["peak_kN"] / ref["peak_kN"] - 1.0
            r["equilibrium_peak_error"] = r["equilibrium_peak_kN"] / ref["equilibrium_peak_kN"] - 1.0
            r["stiffness_error"] = r["stiffness_MN_per_m"] / ref["stiffness_MN_per_m"] - 1.0
            r["wall_ratio"] = r["wall_s"] / ref["wall_s"]
        test = summaries[r["case"]].get("reference", {}).get("test_peak_load_N", 0.0)
        r["peak_error_vs_test"] = r["peak_kN"] * 1e3 / test - 1.0 if test else ""
        r["equilibrium_peak_error_vs_test"] = (r["equilibrium_peak_kN"] * 1e3 / test - 1.0
                                               if test else "")


def write_tables(study, rows, keep):
    cols = list(rows[0].keys())
    with open(os.path.join(keep, study + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)

    def fmt(v):
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)

    with open(os.path.join(keep, study + ".md"), "w") as f:
        f.write(f"<!-- apps/scripts/hybrid_studies.py {study} -->\n")
        f.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r[c]) for c in cols) + " |\n")


def pyplot():
    """matplotlib's pyplot on the Agg backend, or None (said on stderr) without matplotlib."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("hybrid_studies: no matplotlib, no plot", file=sys.stderr)
        return None
    return plt


def plot_error_runtime(rows, keep):
    plt = pyplot()
    if plt is None:
        return
    by = {r["case"]: r for r in rows}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    # Left: against the 7-layer DEM run (resolution and model together); right: the hybrids
    # against the DEM run of their own resolution (5 layers: the model alone).
    for ax, ref, pick, title in (
            (axes[0], "dem_7", lambda r: True, "against pure DEM at 7 layers"),
            (axes[1], "dem_5", lambda r: r["model"] == "hybrid",
             "hybrid (5 layers) against pure DEM at 5 layers")):
        for model, marker in (("dem", "o"), ("hybrid", "s")):
            pts = [r for r in rows if r["model"] == model and pick(r)]
            if not pts:
                continue
            err = [max(abs(r["peak_kN"] / by[ref]["peak_kN"] - 1.0) * 100, 1e-3) for r in pts]
            ax.scatter([r["wall_s"] for r in pts], err, marker=marker, label=model)
            for r, e in zip(pts, err):
                label = r["case"].replace("hybrid_", "").replace("_lumped", " lumped")
                ax.annotate(label, (r["wall_s"], e), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        ax.set_xscale("log")
        if ref == "dem_5":
            ax.set_yscale("log")
        ax.set_xlabel("wall time (s, two cores)")
        ax.set_ylabel("|peak error| (%)")
        ax.set_title(title, fontsize=10)
        ax.legend()
    fig.suptitle("Holed plate: error against run time")
    fig.tight_layout()
    fig.savefig(os.path.join(keep, "error_runtime.png"), dpi=120)


def plot_joint_error_runtime(rows, keep):
    """Per joint: the capacity's error against the 5-layer pure-DEM run (the material's
    resolution) against wall time, pure DEM at 3, 5, 7 layers and the hybrids."""
    plt = pyplot()
    if plt is None:
        return
    by = {r["case"]: r for r in rows}
    for joint in JOINT_BANDS:
        ref = by.get(f"{joint}_dem_5")
        if not ref:
            continue
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for model, marker in (("dem", "o"), ("hybrid", "s")):
            pts = [r for r in rows if r["case"].startswith(joint + "_") and r["model"] == model]
            err = [max(abs(r["equilibrium_peak_kN"] / ref["equilibrium_peak_kN"] - 1.0) * 100,
                       1e-2) for r in pts]
            ax.scatter([r["wall_s"] for r in pts], err, marker=marker, label=model)
            for r, e in zip(pts, err):
                ax.annotate(r["case"].split("_", 1)[1], (r["wall_s"], e), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time (s, two cores)")
        ax.set_ylabel("|capacity error| against pure DEM at 5 layers (%)")
        ax.set_title(f"joint {joint}: error against run time", fontsize=10)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(keep, f"joint_error_runtime_{joint}.png"), dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("studies", nargs="*", default=list(STUDIES))
    p.add_argument("--resume", action="store_true")
    p.add_argument("--fdem", default=os.path.join(ROOT, "build", "apps", "fdem"))
    a = p.parse_args()
    for s in a.studies:
        if s not in STUDIES:
            sys.exit(f"hybrid_studies: unknown study '{s}' (known: {', '.join(STUDIES)})")
    if not os.access(a.fdem, os.X_OK):
        print(f"hybrid_studies: {a.fdem} not built; run ./setup.sh", file=sys.stderr)
        sys.exit(2)
    keep = os.path.join(ROOT, "apps", "validation", "hybrid")
    os.makedirs(keep, exist_ok=True)
    for study in a.studies:
        out = os.path.join(ROOT, "results", "hybrid_studies", study)
        # The 7-layer twins last (the longest runs: a study cut short keeps the others'); the
        # table in the study's order.
        cases = STUDIES[study]
        done = {c["name"]: run_case(a.fdem, out, c, a.resume, study)
                for c in sorted(cases, key=lambda c: "Lattice/layers through thickness=7"
                                in c["sets"])}
        summaries = {c["name"]: done[c["name"]] for c in cases}
        rows = [ROW_OF.get(study, row_of)(n, s) for n, s in summaries.items()]
        if ROW_OF.get(study, row_of) in TENSION_ROWS:
            add_errors(study, rows, summaries)
        write_tables(study, rows, keep)
        if study == "error_runtime":
            plot_error_runtime(rows, keep)
        if study.startswith("joint_error_runtime_"):
            plot_joint_error_runtime(rows, keep)
        print(f"hybrid_studies: {study}: {os.path.join(keep, study)}.csv / .md")


if __name__ == "__main__":
    main()
