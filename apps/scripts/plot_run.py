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

import sys
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))

from fdem_plots.cli import plot_run_main  # noqa: E402  (after the sys.path line)

if __name__ == "__main__":
    sys.exit(plot_run_main(sys.argv[1:]))
