#!/usr/bin/env python3
"""Runs one scene for each value of one entry and tabulates the results.

Usage:
    /usr/bin/python3 apps/scripts/sweep.py SCENE.prm --entry "Section/entry" --values v1,v2,...
        [--set "Section/entry=value"]... [--output DIR] [--fdem build/apps/fdem]
        [--y load|stress] [--x-scale S] [--x-label TEXT] [--resume]

For each value, runs `fdem run SCENE --set ENTRY=VALUE [--set ...] --output DIR/<k>_<value> --quiet`
and writes
    DIR/sweep.csv   value, peak_load_N, peak_stress_Pa, displacement_at_peak_m, error_vs_test,
                    error_vs_paper_dem, equilibrium_peak_load_N, equilibrium_error_vs_test,
                    grip_imbalance_at_peak, first_break_class, first_break_mode,
                    first_break_load_N, broken_bonds, steps, wall_time_s, status (the
                    equilibrium columns are empty for runs made before fdem wrote them)
    DIR/sweep.md    the same as a Markdown table (kN, MPa, per cent, seconds)
    DIR/sweep.png   peak load (or, with --y stress, peak stress) against the value times --x-scale,
                    and the equilibrium peak where the runs have it (the test's and the paper's
                    DEM peak as lines)
Several entries can be swept together by running the script once per combination with --set.
--resume reuses a run directory DIR/<k>_<value> that already holds a completed summary.json whose
inputs as read have the value and every --set (e.g. after an interrupted sweep); the rest run.
A run made under another index (DIR/<j>_<value>, the value list having changed since) is reused
where it stands when DIR/<k>_<value> holds no such run.
Exit status: 0 when every run completed, 1 otherwise (the CSV still lists every run).
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import textwrap


def write_csv(path, fields, rows):
    """Rows as CSV, atomically (temporary file, then rename); missing values left empty."""
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})
    os.replace(path + ".tmp", path)


def write_markdown(path, args, scene_name, header, lines):
    """A Markdown table: a title naming the sweep, the header row, then the given lines."""
    with open(path + ".tmp", "w") as f:
        f.write("%s, varying `%s`%s\n\n" % (scene_name, args.entry,
                                             "".join(" (with `%s`)" % x for x in args.set)))
        f.write("| " + " | ".join(header) + " |\n")
        f.write("|" + "---|" * len(header) + "\n")
        for line in lines:
            f.write("| " + " | ".join(line) + " |\n")
    os.replace(path + ".tmp", path)


def completed_with(summary_path, entry, value, sets):
    """Whether summary_path holds a completed run whose inputs as read have `entry` = `value` and
    every --set of this sweep (numbers compared as numbers): a run --resume may reuse."""
    try:
        with open(summary_path) as f:
            s = json.load(f)
    except (OSError, ValueError):
        return False
    if s.get("status") != "completed":
        return False
    return has_entries(s.get("parameters") or {}, ["%s=%s" % (entry, value)] + list(sets))


def has_entries(params, items, rtol=0.0):
    """Whether a summary's `parameters` hold every "Sub/section/entry=value" of `items`: numbers
    equal as numbers (within `rtol` relative), anything else as text."""
    for item in items:
        key, _, want = item.partition("=")
        node = params
        for part in key.split("/"):
            node = node.get(part) if isinstance(node, dict) else None
        got = node.get("value") if isinstance(node, dict) else node
        if got is None:
            return False
        try:
            x, y = float(got), float(want)
            if abs(x - y) > rtol * max(abs(x), abs(y)):
                return False
        except ValueError:
            if str(got).strip() != want.strip():
                return False
    return True


def reusable_run(out, k, value, entry, sets):
    """The directory of a completed run of `value` with every --set that --resume may reuse:
    DIR/<k>_<value> first, then DIR/<j>_<value> for any other index j (lowest first), so that
    inserting a value into a study's list does not re-run the runs after it; None if none."""
    slug = value.replace("/", "_")
    own = "%02d_%s" % (k, slug)
    others = sorted((d for d in os.listdir(out)
                     if d != own and d.partition("_")[0].isdigit() and d.partition("_")[2] == slug),
                    key=lambda d: int(d.partition("_")[0]))
    for d in [own] + others:
        if completed_with(os.path.join(out, d, "summary.json"), entry, value, sets):
            return os.path.join(out, d)
    return None


def new_plot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt.subplots(figsize=(6.4, 4.2))


def save_plot(fig, ax, args, title, ylabel, png):
    ax.set_xlabel(args.x_label or args.entry)
    ax.set_ylabel(ylabel)
    ax.set_title(textwrap.fill(title, 72), fontsize=10)  # a long x label would run off the figure
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print("sweep: wrote", png)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--entry", required=True, help='entry to vary, "Section/entry"')
    ap.add_argument("--values", required=True, help="comma-separated values")
    ap.add_argument("--set", action="append", default=[], help="extra override, repeatable")
    ap.add_argument("--output", default=None, help="directory (default results/sweep_<scene>_<entry>)")
    ap.add_argument("--y", choices=["load", "stress"], default="load", help="what the plot shows")
    ap.add_argument("--x-scale", type=float, default=1.0, help="plot the value times this (e.g. 1e-6: Pa to MPa)")
    ap.add_argument("--x-label", default=None, help="x axis label (default: the entry)")
    ap.add_argument("--resume", action="store_true",
                    help="reuse completed runs already in the output directory")
    ap.add_argument("--fdem", default=os.path.join(os.path.dirname(__file__), "..", "..", "build", "apps", "fdem"))
    args = ap.parse_args()

    values = [v.strip() for v in args.values.split(",") if v.strip()]
    if not values:
        sys.exit("sweep.py: --values is empty")
    scene_name = os.path.splitext(os.path.basename(args.scene))[0]
    slug = args.entry.replace("/", "_").replace(" ", "_")
    out = args.output or os.path.join("results", "sweep_%s_%s" % (scene_name, slug))
    os.makedirs(out, exist_ok=True)

    rows = []
    ok = True
    for k, value in enumerate(values):
        run_dir = os.path.join(out, "%02d_%s" % (k, value.replace("/", "_")))
        cmd = [args.fdem, "run", args.scene, "--quiet", "--output", run_dir, "--set", "%s=%s" % (args.entry, value)]
        for s in args.set:
            cmd += ["--set", s]
        reused = reusable_run(out, k, value, args.entry, args.set) if args.resume else None
        if reused:
            run_dir = reused
        summary_path = os.path.join(run_dir, "summary.json")
        if reused:
            print("sweep: %s = %s (reused: %s)" % (args.entry, value, run_dir), flush=True)
            proc = subprocess.CompletedProcess(cmd, 0, "", "")
        else:
            print("sweep: %s = %s" % (args.entry, value), flush=True)
            proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0 or not os.path.exists(summary_path):
            ok = False
            sys.stderr.write(proc.stdout + proc.stderr)
            rows.append({"value": value, "status": "failed (exit %d)" % proc.returncode})
            continue
        with open(summary_path) as f:
            s = json.load(f)
        fb = s.get("first_break") or {}
        ref = s.get("reference") or {}
        if s.get("model") == "fem":
            rows.append({
                "value": value, "model": "fem", "n_fe_dofs": s["n_fe_dofs"],
                "cg_iterations": s["solver"]["cg_iterations"],
                "stiffness_N_per_m": s["initial_stiffness_N_per_m"],
                "gauge_modulus_Pa": s["gauge_modulus_Pa"],
                "stress_concentration_factor": s.get("stress_concentration_factor"),
                "lekhnitskii_infinite_plate": s.get("lekhnitskii_infinite_plate"),
                "lekhnitskii_tan_finite_width": s.get("lekhnitskii_tan_finite_width"),
                "hole_wall_cell_size_m": s.get("hole_wall_cell_size_m"),
                "wall_time_s": s["wall_time_s"], "status": s["status"],
            })
            print("  %d unknowns, stiffness %.5g N/mm, K %s, %.1f s" % (
                s["n_fe_dofs"], s["initial_stiffness_N_per_m"] / 1e6,
                s.get("stress_concentration_factor"), s["wall_time_s"]), flush=True)
            continue
        rows.append({
            "value": value,
            "peak_load_N": s["peak_load_N"],
            "peak_stress_Pa": s["peak_stress_Pa"],
            "displacement_at_peak_m": s["displacement_at_peak_m"],
            "error_vs_test": ref.get("error_vs_test"),
            "error_vs_paper_dem": ref.get("error_vs_paper_dem"),
            "equilibrium_peak_load_N": s.get("equilibrium_peak_load_N"),
            "equilibrium_error_vs_test": ref.get("equilibrium_error_vs_test"),
            "grip_imbalance_at_peak": s.get("grip_imbalance_at_peak"),
            "first_break_class": fb.get("class"),
            "first_break_mode": fb.get("mode"),
            "first_break_load_N": fb.get("load_N"),
            "broken_bonds": s["broken_bonds"]["total"],
            "steps": s["steps"],
            "wall_time_s": s["wall_time_s"],
            "status": s["status"],
        })
        print("  peak %.4g kN, first break %s %s at %s kN, %.0f s" % (
            s["peak_load_N"] / 1e3, fb.get("class"), fb.get("mode"),
            "%.4g" % (fb["load_N"] / 1e3) if fb else "-", s["wall_time_s"]), flush=True)
        test_ref, paper_ref = ref.get("test_peak_load_N"), ref.get("paper_dem_peak_load_N")

    fem = any(r.get("model") == "fem" for r in rows)
    if fem:
        return write_fem_tables(args, out, scene_name, rows, ok)
    fields = ["value", "peak_load_N", "peak_stress_Pa", "displacement_at_peak_m", "error_vs_test",
              "error_vs_paper_dem", "equilibrium_peak_load_N", "equilibrium_error_vs_test",
              "grip_imbalance_at_peak", "first_break_class", "first_break_mode", "first_break_load_N",
              "broken_bonds", "steps", "wall_time_s", "status"]
    csv_path = os.path.join(out, "sweep.csv")
    write_csv(csv_path, fields, rows)
    print("sweep: wrote", csv_path)

    def pct(v):
        return "" if v is None else "%+.2f %%" % (100.0 * v)

    md_path = os.path.join(out, "sweep.md")
    lines = []
    for r in rows:
        if "peak_load_N" not in r:
            lines.append([r["value"]] + [""] * 10 + [r["status"]])
            continue
        fb = ("%s %s at %.4g kN" % (r["first_break_class"], r["first_break_mode"],
                                     r["first_break_load_N"] / 1e3)
              if r["first_break_load_N"] is not None else "none")
        lines.append([r["value"], "%.4g" % (r["peak_load_N"] / 1e3), "%.4g" % (r["peak_stress_Pa"] / 1e6),
                      pct(r["error_vs_test"]), pct(r["error_vs_paper_dem"]),
                      ("%.4g" % (r["equilibrium_peak_load_N"] / 1e3)
                       if r["equilibrium_peak_load_N"] is not None else ""),
                      pct(r["equilibrium_error_vs_test"]), fb, "%d" % r["broken_bonds"],
                      "%d" % r["steps"], "%.0f" % r["wall_time_s"], r["status"]])
    write_markdown(md_path, args, scene_name,
                   ["value", "peak load (kN)", "peak stress (MPa)", "vs test", "vs paper DEM",
                    "equilibrium peak (kN)", "eq. vs test", "first break", "broken bonds", "steps",
                    "wall time (s)", "status"], lines)
    print("sweep: wrote", md_path)

    done = [r for r in rows if "peak_load_N" in r]
    if done:
        try:
            x = [float(r["value"]) * args.x_scale for r in done]
            numeric = True
        except ValueError:
            x = list(range(len(done)))
            numeric = False
        fig, ax = new_plot()
        # stress = load / section: the same factor for every run of one scene
        to_y = ((lambda load: load / 1e3) if args.y == "load" else
                (lambda load: load * done[0]["peak_stress_Pa"] / done[0]["peak_load_N"] / 1e6))
        unit = "kN" if args.y == "load" else "MPa"
        ax.plot(x, [to_y(r["peak_load_N"]) for r in done], "o-", label="model: moving grip's peak")
        eq = [(xi, r["equilibrium_peak_load_N"]) for xi, r in zip(x, done)
              if r.get("equilibrium_peak_load_N") is not None]
        if eq:
            ax.plot([e[0] for e in eq], [to_y(e[1]) for e in eq], "s--", color="tab:orange",
                    label="model: equilibrium peak (both grips, one transit)")
        if test_ref:
            ax.axhline(to_y(test_ref), ls="--", color="k", label="test %.4g %s" % (to_y(test_ref), unit))
        if paper_ref:
            ax.axhline(to_y(paper_ref), ls=":", color="tab:red",
                       label="paper DEM %.4g %s" % (to_y(paper_ref), unit))
        if not numeric:
            ax.set_xticks(x)
            ax.set_xticklabels([r["value"] for r in done])
        save_plot(fig, ax, args, "%s: peak %s against %s" % (scene_name, args.y, args.x_label or args.entry),
                  "peak %s (%s)" % (args.y, unit), os.path.join(out, "sweep.png"))
    return 0 if ok else 1


def write_fem_tables(args, out, scene_name, rows, ok):
    """The continuum runs of a sweep: unknowns, iterations, stiffness, stress concentration."""
    fields = ["value", "n_fe_dofs", "cg_iterations", "stiffness_N_per_m", "gauge_modulus_Pa",
              "hole_wall_cell_size_m", "stress_concentration_factor", "lekhnitskii_infinite_plate",
              "lekhnitskii_tan_finite_width", "wall_time_s", "status"]
    csv_path = os.path.join(out, "sweep.csv")
    write_csv(csv_path, fields, rows)
    md_path = os.path.join(out, "sweep.md")
    lines = []
    for r in rows:
        if "n_fe_dofs" not in r:
            lines.append([r["value"]] + [""] * 8 + [r["status"]])
            continue
        K, K0, Kw = (r["stress_concentration_factor"], r["lekhnitskii_infinite_plate"],
                     r.get("lekhnitskii_tan_finite_width"))
        h = r.get("hole_wall_cell_size_m")
        lines.append([r["value"], "%d" % r["n_fe_dofs"], "%d" % r["cg_iterations"],
                      "%.5g" % (r["stiffness_N_per_m"] / 1e6), "%.4g" % (r["gauge_modulus_Pa"] / 1e9),
                      "%.3g" % (1e3 * h) if h is not None else "",
                      "%.4f" % K if K is not None else "",
                      "%+.2f %%" % (100 * (K / K0 - 1)) if K is not None else "",
                      "%+.2f %%" % (100 * (K / Kw - 1)) if K is not None and Kw else "",
                      "%.1f" % r["wall_time_s"]])
    write_markdown(md_path, args, scene_name,
                   ["value", "unknowns", "CG iterations", "stiffness (N/mm)", "gauge modulus (GPa)",
                    "cell at the hole (mm)", "stress concentration", "vs Lekhnitskii (infinite plate)",
                    "vs Lekhnitskii x Tan (finite width)", "wall time (s)"], lines)
    print("sweep: wrote", csv_path, "and", md_path)
    done = [r for r in rows if r.get("stress_concentration_factor") is not None]
    if done:
        fig, ax = new_plot()
        x = [float(r["value"]) * args.x_scale for r in done]
        ax.plot(x, [r["stress_concentration_factor"] for r in done], "o-", label="FE (thickness average)")
        ax.axhline(done[0]["lekhnitskii_infinite_plate"], ls="--", color="k",
                   label="Lekhnitskii, infinite plate %.4g" % done[0]["lekhnitskii_infinite_plate"])
        if done[0].get("lekhnitskii_tan_finite_width"):
            ax.axhline(done[0]["lekhnitskii_tan_finite_width"], ls=":", color="k",
                       label="with Tan's finite-width factor %.4g"
                       % done[0]["lekhnitskii_tan_finite_width"])
        save_plot(fig, ax, args, "%s: stress concentration at the hole" % scene_name,
                  "stress concentration factor", os.path.join(out, "sweep.png"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
