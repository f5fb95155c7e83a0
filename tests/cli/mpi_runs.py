"""What the checks of fdem under mpirun share: the environment (OpenMPI as root, one thread), a
scene run on one process and on two, and a run that two processes must refuse."""
import json
import os
import shutil
import subprocess
import sys

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1")


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ENV)
    print(" ".join(cmd), "->", r.returncode)
    print(r.stdout, end="")
    return r


def two_processes(mpiexec):
    return [mpiexec, "--oversubscribe", "-np", "2"]


def one_and_two(fdem, mpiexec, scene, workdir, args=()):
    """`fdem run scene` on one process into workdir/one and on two into workdir/two (exits if
    either fails); their directories and summaries."""
    one, two = os.path.join(workdir, "one"), os.path.join(workdir, "two")
    if run([fdem, "run", scene, "--output", one, "--quiet"] + list(args)).returncode != 0:
        sys.exit("the one-process run failed")
    if run(two_processes(mpiexec) + [fdem, "run", scene, "--output", two, "--quiet"] +
           list(args)).returncode != 0:
        sys.exit("the two-process run failed")
    summaries = []
    for d in (one, two):
        with open(os.path.join(d, "summary.json")) as f:
            summaries.append(json.load(f))
    return one, two, summaries[0], summaries[1]


def refusal_failures(fdem, mpiexec, scene, extra, workdir, what, said):
    """The run of `scene` (with `extra` arguments) under mpirun -np 2 must fail saying `said`
    and write nothing: the failures, if not."""
    failures = []
    refused_dir = os.path.join(workdir, "refused")
    r = run(two_processes(mpiexec) + [fdem, "run", scene, "--output", refused_dir, "--quiet"] +
            list(extra))
    if r.returncode == 0 or said not in r.stdout:
        failures.append(f"{what} under mpirun -np 2 exited {r.returncode} without saying it "
                        f"{said}")
    if os.path.exists(refused_dir) and os.listdir(refused_dir):
        failures.append(f"the refused run ({what}) wrote {os.listdir(refused_dir)}")
    shutil.rmtree(refused_dir, ignore_errors=True)
    return failures
