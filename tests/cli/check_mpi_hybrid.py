#!/usr/bin/python3
"""The hybrid tension tests under mpirun: a lap joint and a plate, each on one process and on two
(process 0 holding the particles and the cells round the overlaps, the rest of the continuum on
process 1), and a joint of two bolts whose particle patches stand apart (one patch on each
process, with the cells round its overlap), give the same run to the last bit: load_displacement.csv, broken_bonds.csv and
particles_final.csv (the joint's bolt_loads.csv too) byte for byte, the same capacity and
automatic time step in summary.json, one summary that says two processes and lists the memory of
each; snapshots whose particles, bonds and mesh (gathered onto process 0, a vertex between two
processes' cells kept once) have the one-process run's sizes. The wave test under mpirun -np 2 is
refused, naming why, and writes nothing; so are checkpoints on two processes.

usage: check_mpi_hybrid.py FDEM MPIEXEC JOINT_SCENE PLATE_SCENE WAVE_SCENE WORKDIR
                           [--set ENTRY=VALUE ...] [--patches ENTRY=VALUE ...]

--set applies to every run; --patches makes the joint scene the two-patch joint.
"""
import argparse
import filecmp
import os
import re
import shutil
import sys

from mpi_runs import one_and_two, refusal_failures


def xdmf_sizes(run):
    xdmf = os.path.join(run, "particles.xdmf")
    if not os.path.isfile(xdmf):
        return None
    with open(xdmf) as f:
        return re.findall(r'(?:Dimensions|NumberOfElements)="([^"]*)"', f.read())


def compare(what, one, two, s1, s2, files, keys):
    """The failures of the two-process run `two` against the one-process `one`."""
    failures = []
    for name in files:
        f1, f2 = os.path.join(one, name), os.path.join(two, name)
        if not os.path.isfile(f1) or not os.path.isfile(f2):
            failures.append(f"{what}: {name} missing")
        elif not filecmp.cmp(f1, f2, shallow=False):
            failures.append(f"{what}: {name} differs between one and two processes")
        else:
            with open(f1) as f:
                print(f"{what}, {name}: the same {sum(1 for _ in f) - 1} rows on one and two "
                      "processes")
    sizes = [xdmf_sizes(one), xdmf_sizes(two)]
    if None in sizes:
        failures.append(f"{what}: particles.xdmf missing")
    elif not sizes[0] or sizes[0] != sizes[1]:
        failures.append(f"{what}: the snapshots' sizes differ: {sizes[0]} on one process, "
                        f"{sizes[1]} on two")
    elif not any(m.endswith(" 8") for m in sizes[0]):
        failures.append(f"{what}: the snapshots hold no mesh")
    else:
        print(f"{what}, particles.xdmf: the same {len(sizes[0])} array sizes on one and two "
              "processes")
    if s1.get("n_processes") != 1 or s2.get("n_processes") != 2:
        failures.append(f"{what}: n_processes {s1.get('n_processes')} and "
                        f"{s2.get('n_processes')}, not 1 and 2")
    memory = s2.get("performance", {}).get("peak_memory_bytes_per_process")
    if not isinstance(memory, list) or len(memory) != 2 or not all(m > 0 for m in memory):
        failures.append(f"{what}: peak_memory_bytes_per_process on two processes: {memory}")
    for key in keys:
        x1, x2 = s1, s2
        for part in key.split("."):
            x1 = x1.get(part) if isinstance(x1, dict) else None
            x2 = x2.get(part) if isinstance(x2, dict) else None
        if x1 is None or x1 != x2:
            failures.append(f"{what}: {key}: {x1} on one process, {x2} on two")
        else:
            print(f"{what}, {key}: {x1!r} on one and two processes")
    total = s1.get("broken_bonds", {}).get("total")
    if not (isinstance(total, int) and total > 0):
        failures.append(f"{what}: the run broke no bond ({total}): it tests no damage")
    return failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fdem")
    ap.add_argument("mpiexec")
    ap.add_argument("joint_scene")
    ap.add_argument("plate_scene")
    ap.add_argument("wave_scene")
    ap.add_argument("workdir")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--patches", action="append", default=[])
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    sets = []
    for s in a.set + ["Solver/threads=1", "Output/snapshots=2", "Output/plots=false"]:
        sets += ["--set", s]
    failures = []
    common = ["load_displacement.csv", "broken_bonds.csv", "particles_final.csv"]
    keys = ["time_step_s", "equilibrium_peak_load_N", "peak_load_N", "broken_bonds.total"]
    patch_sets = []
    for s in a.patches:
        patch_sets += ["--set", s]
    joint_files, joint_keys = common + ["bolt_loads.csv"], ["joint.sections", "joint.bolt_loads"]
    cases = [("the joint", a.joint_scene, joint_files, joint_keys, []),
             ("the plate", a.plate_scene, common, ["first_break"], [])]
    if patch_sets:
        cases.append(("the two-patch joint", a.joint_scene, joint_files,
                      joint_keys + ["particle_patches.balls", "n_particles", "n_bonds",
                                    "n_overlap_particles"], patch_sets))
    for what, scene, files, more, extra in cases:
        work = os.path.join(a.workdir, what.split()[-1] if not extra else "patches")
        os.makedirs(work)
        one, two, s1, s2 = one_and_two(a.fdem, a.mpiexec, scene, work, sets + extra)
        failures += compare(what, one, two, s1, s2, files, keys + more)
        if extra:
            placed = [s.get("particle_patches", {}).get("process") for s in (s1, s2)]
            if placed != [[0, 0], [0, 1]]:
                failures.append(f"{what}: the patches' processes {placed[0]} on one process and "
                                f"{placed[1]} on two, not [0, 0] and [0, 1]")
            else:
                print(f"{what}: its two patches on process 0 alone, then one on each process")
    for scene, extra, what, said in (
            (a.wave_scene, [], "the wave test", "runs on one process"),
            (a.joint_scene, ["--set", "Output/checkpoint interval=60"], "checkpoints",
             "writes no checkpoints")):
        failures += refusal_failures(a.fdem, a.mpiexec, scene, extra, a.workdir, what, said)
    if failures:
        sys.exit("check_mpi_hybrid.py:\n  " + "\n  ".join(failures))
    print("check_mpi_hybrid.py: the same joints and plate to the last bit on one and two "
          "processes")


if __name__ == "__main__":
    main()
