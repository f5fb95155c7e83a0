#!/usr/bin/python3
"""The continuum scenes under mpirun: a plate's fem scene on one process and on two (the mesh in
two slabs along x) give the same stiffness, gauge modulus and stress concentration to the static
solve's tolerance (CG stops at 1e-10 of |b|: the readings agree to about 1e-9; --tolerance, relative),
one summary.json that says two processes, one HDF5 file with its XDMF index; a particle scene under
mpirun -np 2 is refused, naming why, and writes nothing.

usage: check_mpi_fem.py FDEM MPIEXEC FEM_SCENE DEM_SCENE WORKDIR [--tolerance 1e-7]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys


def run(cmd, env):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    print(" ".join(cmd), "->", r.returncode)
    print(r.stdout, end="")
    return r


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
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS="1")
    one, two = os.path.join(a.workdir, "one"), os.path.join(a.workdir, "two")
    if run([a.fdem, "run", a.fem_scene, "--output", one, "--quiet"], env).returncode != 0:
        sys.exit("the one-process run failed")
    mpi = [a.mpiexec, "--oversubscribe", "-np", "2"]
    if run(mpi + [a.fdem, "run", a.fem_scene, "--output", two, "--quiet"], env).returncode != 0:
        sys.exit("the two-process run failed")
    with open(os.path.join(one, "summary.json")) as f:
        s1 = json.load(f)
    with open(os.path.join(two, "summary.json")) as f:
        s2 = json.load(f)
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
    refused_dir = os.path.join(a.workdir, "dem")
    r = run(mpi + [a.fdem, "run", a.dem_scene, "--output", refused_dir, "--quiet"], env)
    if r.returncode == 0 or "runs on one process" not in r.stdout:
        failures.append(f"the particle scene under mpirun -np 2 exited {r.returncode} "
                        "without saying it runs on one process")
    if os.path.exists(refused_dir) and os.listdir(refused_dir):
        failures.append(f"the refused run wrote {os.listdir(refused_dir)}")
    if failures:
        sys.exit("check_mpi_fem.py:\n  " + "\n  ".join(failures))
    print("check_mpi_fem.py: the same plate on one and two processes")


if __name__ == "__main__":
    main()
