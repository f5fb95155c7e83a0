#!/usr/bin/python3
"""The continuum scenes under mpirun: a plate's fem scene on one process and on two (the mesh in
two slabs along x) give the same stiffness, gauge modulus and stress concentration to the static
solve's tolerance (CG stops at 1e-10 of |b|: the readings agree to about 1e-9; --tolerance, relative),
one summary.json that says two processes, one HDF5 file with its XDMF index; a particle scene under
mpirun -np 2 is refused, naming why, and writes nothing.

usage: check_mpi_fem.py FDEM MPIEXEC FEM_SCENE DEM_SCENE WORKDIR [--tolerance 1e-7]
"""
import argparse
import os
import shutil
import sys

from mpi_runs import one_and_two, refusal_failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fdem")
    ap.add_argument("mpiexec")
    ap.add_argument("fem_scene")
    ap.add_argument("dem_scene")
    ap.add_argument("workdir")
    ap.add_argument("--tolerance", type=float, default=1e-7)
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    _, two, s1, s2 = one_and_two(a.fdem, a.mpiexec, a.fem_scene, a.workdir)
    failures = []
    if s2.get("n_processes") != 2 or s1.get("n_processes") != 1:
        failures.append(f"n_processes {s1.get('n_processes')} and {s2.get('n_processes')}, "
                        "not 1 and 2")
    for key in ("initial_stiffness_N_per_m", "gauge_modulus_Pa", "stress_concentration_factor"):
        x1, x2 = s1.get(key), s2.get(key)
        if x1 is None and x2 is None:
            continue
        if not isinstance(x1, (int, float)) or not isinstance(x2, (int, float)) or x1 == 0:
            failures.append(f"{key}: {x1} and {x2}")
            continue
        d = abs(x2 - x1) / abs(x1)
        print(f"{key}: {x1:.12g} on one process, {x2:.12g} on two ({d:.2e})")
        if not d <= a.tolerance:
            failures.append(f"{key}: {x1} and {x2} differ by {d:.2e} > {a.tolerance}")
    for name in ("fem.h5", "fem.xdmf"):
        if not os.path.isfile(os.path.join(two, name)):
            failures.append(f"{name} missing from the two-process run")
    failures += refusal_failures(a.fdem, a.mpiexec, a.dem_scene, [], a.workdir,
                                 "the particle scene", "runs on one process")
    if failures:
        sys.exit("check_mpi_fem.py:\n  " + "\n  ".join(failures))
    print("check_mpi_fem.py: the same plate on one and two processes")


if __name__ == "__main__":
    main()
