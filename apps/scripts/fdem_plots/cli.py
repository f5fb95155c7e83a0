"""The two commands: plot_run.py (every run's plots, and the joint's for a lap joint) and
plot_joint.py (the joint's alone, with the side view's magnification)."""

import argparse
import math
import sys
from pathlib import Path

from . import joint as joint_plots
from .plate import check_peak, plot_damage_map, plot_layout, plot_load_displacement
from .results import (EXIT_BAD_INPUT, EXIT_NO_MATPLOTLIB, NUMPY_ERROR_TEXT, InputError, np,
                      read_broken_bonds, read_inputs, read_load_displacement, read_summary)


def pyplot(command):
    """matplotlib's pyplot on the Agg backend, or None (said on stderr)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"{command}: error: matplotlib cannot be imported by {sys.executable} ({e}); "
              "use Debian's /usr/bin/python3 with python3-matplotlib", file=sys.stderr)
        return None
    return plt


def no_numpy(command):
    if np is not None:
        return False
    print(f"{command}: error: numpy cannot be imported by {sys.executable} ({NUMPY_ERROR_TEXT()}); "
          "use Debian's /usr/bin/python3 with python3-numpy", file=sys.stderr)
    return True


def plot_run_main(argv):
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
        if no_numpy("plot_run.py"):
            return EXIT_NO_MATPLOTLIB
        try:
            joint = read_inputs(d)
        except (InputError, OSError, UnicodeDecodeError) as e:
            print(f"plot_run.py: error: {e}", file=sys.stderr)
            return EXIT_BAD_INPUT

    plt = pyplot("plot_run.py")
    if plt is None:
        return EXIT_NO_MATPLOTLIB
    check_peak(summary, curve)
    outputs = (d / "load_displacement.png", d / "damage_map.png")
    plot_load_displacement(plt, summary, curve, outputs[0])
    plot_damage_map(plt, summary, bonds, outputs[1])
    if joint is not None:
        outputs += tuple(joint_plots.plot_all(plt, joint, d))
    if summary["coupling"] is not None:
        plot_layout(plt, summary, d / "layout.png")
        outputs += (d / "layout.png",)
    for p in outputs:
        print(p)
    return 0


def positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"'{text}': expected a number > 0")
    return value



def plot_joint_main(argv):
    parser = argparse.ArgumentParser(
        description="Write damage_top.png, damage_side.png and damage_sections.png for an fdem "
                    "lap-joint results directory.")
    parser.add_argument("results_dir", type=Path, help="directory holding summary.json, "
                        "broken_bonds.csv and particles_final.csv; the PNGs go there too")
    parser.add_argument("--magnify", type=positive_float, default=None, metavar="F",
                        help="displacement magnification of the side view (default: a round "
                             "number near plate thickness / max |u_z|)")
    parser.add_argument("--magnify-x", type=positive_float, default=1.0, metavar="FX",
                        help="magnification of the x displacements in the side view (default 1: "
                             "true size)")
    args = parser.parse_args(argv)
    if no_numpy("plot_joint.py"):
        return EXIT_NO_MATPLOTLIB

    try:
        data = read_inputs(args.results_dir)
    except (InputError, OSError, UnicodeDecodeError) as e:
        print(f"plot_joint.py: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT

    plt = pyplot("plot_joint.py")
    if plt is None:
        return EXIT_NO_MATPLOTLIB

    for p in joint_plots.plot_all(plt, data, args.results_dir, args.magnify, args.magnify_x):
        print(p)
    return 0

