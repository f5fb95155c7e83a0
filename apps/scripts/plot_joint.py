#!/usr/bin/env python3
"""Plots of one fdem lap-joint run (Scene/specimen = lap joint), written as PNG files into the run's
results directory. plot_run.py calls these functions after its own plots for a lap joint; the
script can also be run by itself.

Usage:
    /usr/bin/python3 apps/scripts/plot_joint.py RESULTS_DIR [--magnify F] [--magnify-x FX]

Reads RESULTS_DIR/summary.json, broken_bonds.csv and particles_final.csv and writes
    RESULTS_DIR/damage_top.png       the top-surface view: one x-y panel per plate (upper above,
                                     lower below) with both plates' outlines, the lap, the hole and
                                     the washer; that plate's broken bonds coloured by mode,
                                     interlaminar ones as triangles
    RESULTS_DIR/damage_side.png      side view (x-z) of the deformed joint at the end of the run,
                                     ball centres at (x0 + FX ux, z0 + F uz) coloured by plate: the
                                     whole joint seen along y, and the lap +- 15 mm in the plane of
                                     the bolt axis; the undeformed plates and bolt axis for
                                     reference, broken bonds as x marks moved as their nearest ball
    RESULTS_DIR/damage_sections.png  the section cuts of summary.json's joint.sections (the paper's
                                     Fig. 22(e)-(f)): longitudinal cuts (x-z at y) in one row,
                                     transverse cuts (y-z at x) in the next, balls and broken bonds
                                     within one ball radius of the cut at their reference positions,
                                     interlaminar (delamination) bonds in red
    RESULTS_DIR/bolt_loads.png       each bolt's load against the grip displacement (bolt_loads.csv),
                                     with more than one bolt the spring estimate's share of their sum
                                     dashed (summary.json joint.bolt_loads); only where the CSV is
and prints the paths it wrote. F, the magnification of the z displacements in the side view, is
--magnify or by default a round number (1, 2 or 5 times a power of ten) at or below T / max|u_z|,
so that the largest z displacement is drawn about one plate thickness T; FX, that of the x
displacements, is --magnify-x, by default 1 (true size: magnifying the plates' slip, some mm, by F
would pull the lap apart in the picture). The title states both. Exit status 0 on success, 2 when
an input file, a column, a key or a value is missing or cannot be read (the message names which),
1 when matplotlib or numpy is missing.

Inputs (SI units, as the run writes them):
  summary.json           scene, specimen ("lap joint"), peak_load_N, lattice.radius_m (ball
                         radius R), geometry {width_m, thickness_m (T, one plate), hole_diameter_m,
                         lap_length_m, lower_plate_x_m [x0, x1] (z 0..T), upper_plate_x_m [x0, x1]
                         (z T..2T), hole_center_m [x, y] (the bolt axis), washer_diameter_m},
                         joint.sections {longitudinal: [{y_m, broken, interlaminar, rows}],
                         transverse: [{x_m, broken, interlaminar, rows}]}; optional
                         joint.bolt.tilt_final_deg and joint.broken_bonds_by_plate
  broken_bonds.csv       step,x_m,y_m,z_m,class,mode,interlaminar,load_N,plate (bond midpoint in the
                         undeformed configuration; plate 0 lower, 1 upper; may hold only the header)
  particles_final.csv    x0_m,y0_m,z0_m,ux_m,uy_m,uz_m,plate (every ball's reference position and
                         final displacement)

The bonds each section panel draws are those summary.json lists for the cut (joint.sections.*.
rows: rows of broken_bonds.csv, from 0), so the plot shows what fdem counted, by its rule.

matplotlib is run with the Agg backend (no display needed). Debian's /usr/bin/python3 has it and
numpy (packages python3-matplotlib, python3-numpy); a pyenv or venv python3 may not.
"""

import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))

from fdem_plots.cli import plot_joint_main  # noqa: E402  (after the sys.path line)

if __name__ == "__main__":
    sys.exit(plot_joint_main(sys.argv[1:]))
