#!/usr/bin/env python3
"""The hybrid model on several processes: what this machine measures, and a model of what more
processes would give a fifty-bolt joint. Writes one Markdown page (--output).

Measured here (2 cores), each run a fixed number of steps so that only the step's cost counts:
  - joint_3bolt_hybrid (as shipped, 5 layers) and joint_5x10_hybrid on 1 process x 1 thread,
    1 process x 2 threads and 2 processes x 1 thread (mpirun): time per step, the parts'
    seconds (particles, continuum, handshake), setup, memory per process;
  - fem_bench's allreduce on 2 processes: the latency of one global reduction here.

The model: a step's time on P processes is its slowest process's work plus its communication,
  T(P) = max(particles on the busiest process, all the work / P)
         + R * alpha * ceil(log2 P) + E * (alpha + halo bytes / beta),
with the per-part costs measured at one thread: c_ball (particle model, s per ball and step),
c_dof (continuum, s per unknown and step), c_overlap (handshake, s per overlap ball and step);
R global reductions and gathers a step and E neighbour exchanges a step (counted in the code:
coupling/hybrid_tension.cc, coupling/handshake.cc, fem/elasticity_solver.cc); and an interconnect
of latency alpha and bandwidth beta (named below: assumed, not measured here). A particle patch is
not split, so two joints:
  - joint_5x10_hybrid as shipped: its 31 mm patches meet and the particles are one patch over
    the whole lap (the net-section cracks run from hole to hole), on one process whatever the
    count (apps/commands/hybrid_joint_run.cc puts a patch and the cells round its overlap on one
    process);
  - the same joint with 12 mm patches and an overlap of two spacings (VARIANT: each washer and a
    ball spacing; fifty patches whose overlaps' cells stand apart), which the code spreads over
    the processes, largest first to the least loaded, the continuum balanced round them. Such
    patches hold bearing damage, not the cracks between the holes. It is measured on 1 x 1 and
    on 2 x 1 (a patch set on each process).

Usage: scaling_model.py --fdem build/apps/fdem --bench build/apps/bench/fem_bench
                        [--steps 300] [--output docs/validation/distributed_scaling.md]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1")

# Per step of a distributed hybrid joint (counted in the code, see the module's text).
REDUCTIONS = 8  # grip loads (2 gathers), work's load (gather), gauge, broken count, damage
# gather, the finite check, the interrupt poll
EXCHANGES = 5  # u's ghosts, v's ghosts, the increments (correction, damping), f's rows
# Assumed interconnect beyond this machine: an InfiniBand-class network.
ALPHA = 2e-6  # s a message
BETA = 10e9  # bytes/s
# The joint with separate patches.
VARIANT = ["--set", "Coupling/size=0.012", "--set", "Coupling/overlap width=2"]
VARIANT_NAME = "12 mm patches, overlap 2 spacings"


def run(cmd, what):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ENV)
    if r.returncode != 0:
        sys.exit("scaling_model.py: %s failed (%d):\n%s" % (what, r.returncode, r.stdout[-3000:]))
    return r.stdout


def hybrid_run(fdem, scene, processes, threads, steps, work, extra=()):
    out = os.path.join(work, "%s_%dx%d%s" % (scene, processes, threads, "_variant" if extra else ""))
    cmd = [fdem, "run", os.path.join(ROOT, "apps", "scenes", scene + ".prm"), "--output", out,
           "--quiet", "--set", "Loading/max steps=%d" % steps, "--set",
           "Solver/threads=%d" % threads, "--set", "Output/snapshots=0", "--set",
           "Output/plots=false"] + list(extra)
    if processes > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(processes)] + cmd
    run(cmd, "%s on %d x %d" % (scene, processes, threads))
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def allreduce_latency(bench):
    out = run(["mpirun", "--oversubscribe", "-np", "2", bench, "--benchmark_filter=allreduce",
               "--benchmark_format=json"], "fem_bench allreduce")
    data = json.loads(out[out.index("{"):])
    for b in data["benchmarks"]:
        if b["name"].startswith("allreduce"):
            return b["real_time"] * {"us": 1e-6, "ms": 1e-3, "ns": 1e-9}[b["time_unit"]]
    sys.exit("scaling_model.py: no allreduce in fem_bench's output")


def part_costs(s):
    p = s["performance"]
    steps = s["steps"]
    particles = p["time_loop_s"] - p["continuum_s"] - p["coupling_s"]
    return {"ball": particles / (steps * s["n_particles"]),
            "dof": p["continuum_s"] / (steps * s["n_fe_dofs"]),
            "overlap": p["coupling_s"] / (steps * s["n_overlap_particles"])}


def model_step(P, bolts, balls, overlap, dofs, c, halo_bytes, spread):
    work_balls = balls * c["ball"] + overlap * c["overlap"]
    total = work_balls + dofs * c["dof"]
    if P == 1:
        return total
    if spread:
        busiest = math.ceil(bolts / P) * work_balls / bolts
    else:
        busiest = work_balls
    compute = max(busiest, total / P)
    comm = REDUCTIONS * ALPHA * math.ceil(math.log2(P)) + EXCHANGES * (ALPHA + halo_bytes / BETA)
    return compute + comm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fdem", required=True)
    ap.add_argument("--bench", required=True)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--output", default=os.path.join(ROOT, "docs", "validation",
                                                     "distributed_scaling.md"))
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="scaling_")
    rows = []
    measured = {}
    for scene in ("joint_3bolt_hybrid", "joint_5x10_hybrid"):
        for processes, threads in ((1, 1), (1, 2), (2, 1)):
            s = hybrid_run(a.fdem, scene, processes, threads, a.steps, work)
            measured[(scene, processes, threads)] = s
            p = s["performance"]
            mem = p.get("peak_memory_bytes_per_process", [p["peak_memory_bytes"]])
            rows.append("| %s | %d x %d | %d | %d | %.2f | %.1f | %.1f | %.1f | %.1f | %s |" % (
                scene, processes, threads, s["n_particles"], s["n_fe_dofs"], p["setup_s"],
                1e3 * p["time_per_step_s"],
                1e3 * (p["time_loop_s"] - p["continuum_s"] - p["coupling_s"]) / s["steps"],
                1e3 * p["continuum_s"] / s["steps"], 1e3 * p["coupling_s"] / s["steps"],
                " / ".join("%.0f" % (m / 2**20) for m in mem)))
    for processes in (1, 2):
        s = hybrid_run(a.fdem, "joint_5x10_hybrid", processes, 1, a.steps, work, VARIANT)
        measured[("variant", processes, 1)] = s
        p = s["performance"]
        mem = p.get("peak_memory_bytes_per_process", [p["peak_memory_bytes"]])
        rows.append("| joint_5x10_hybrid, %s (%d patches) | %d x 1 | %d | %d | %.2f | %.1f | "
                    "%.1f | %.1f | %.1f | %s |" % (
                        VARIANT_NAME, s["particle_patches"]["count"], processes, s["n_particles"],
                        s["n_fe_dofs"], p["setup_s"], 1e3 * p["time_per_step_s"],
                        1e3 * (p["time_loop_s"] - p["continuum_s"] - p["coupling_s"]) / s["steps"],
                        1e3 * p["continuum_s"] / s["steps"], 1e3 * p["coupling_s"] / s["steps"],
                        " / ".join("%.0f" % (m / 2**20) for m in mem)))
    small = measured[("variant", 1, 1)]
    alpha_here = allreduce_latency(a.bench)
    big = measured[("joint_5x10_hybrid", 1, 1)]
    bolts = len(big["coupling"]["axes_m"]) or 1
    # a slab's halo: the plates' cross-section in nodes (both plates, 3 components, 8 bytes),
    # from the mesh's unknowns over its length in element sizes
    def joint(s):
        return s["n_particles"], s["n_overlap_particles"], s["n_fe_dofs"], part_costs(s)

    halo_bytes = 8.0 * 3.0 * big["n_fe_dofs"] ** (2.0 / 3.0)
    model_rows = []
    one, sep = joint(big), joint(small)
    t1_one = model_step(1, 1, *one, halo_bytes, False)
    patches = small["particle_patches"]["count"]
    t1_sep = model_step(1, patches, *sep, halo_bytes, True)
    for P in (1, 2, 8, 50, 64, 1024):
        shipped = model_step(P, 1, *one, halo_bytes, False)
        spread = model_step(P, patches, *sep, halo_bytes, True)
        comm = 0.0 if P == 1 else (REDUCTIONS * ALPHA * math.ceil(math.log2(P)) +
                                   EXCHANGES * (ALPHA + halo_bytes / BETA))
        model_rows.append("| %d | %.1f | %.2f | %.2f | %.1f | %.0f %% |" % (
            P, 1e3 * shipped, t1_one / shipped, 1e3 * spread, t1_sep / spread,
            100.0 * comm / spread))
    c = one[3]
    two = measured[("joint_5x10_hybrid", 2, 1)]["performance"]["time_per_step_s"]
    check = model_step(2, 1, *one, halo_bytes, False)
    lines = [
        "# The hybrid model on several processes",
        "",
        "Regenerate: `/usr/bin/python3 apps/scripts/scaling_model.py --fdem build/apps/fdem "
        "--bench build/apps/bench/fem_bench` (about %d steps a run; the machine's 2 cores)." % a.steps,
        "",
        "## Measured here",
        "",
        "Each run %d steps of the shipped scene (`Loading/max steps`), snapshots and plots off. "
        "A particle patch and the cells round its overlap are on one process, the patches spread "
        "over the processes and the rest of the continuum shared out round them "
        "(apps/commands/hybrid_joint_run.cc): the shipped joints' particles are one patch each, "
        "on process 0; the variant's (%s: `%s`) are %d, spread. The parts' ms a step are "
        "process 0's." % (a.steps, VARIANT_NAME, " ".join(VARIANT[1::2]),
                          small["particle_patches"]["count"]),
        "",
        "| scene | processes x threads | balls | FE unknowns | setup s | ms a step | particles "
        "| continuum | handshake | peak memory per process, MiB |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ] + rows + [
        "",
        "One MPI_Allreduce of a double on 2 processes here: %.2f us (fem_bench allreduce)." %
        (1e6 * alpha_here),
        "",
        "## A model for the fifty-bolt joint",
        "",
        "Per-part costs from joint_5x10_hybrid as shipped on 1 process x 1 thread: c_ball = %.3g s "
        "(a ball and a step, its bonds and contacts included), c_dof = %.3g s (an FE unknown and a "
        "step), c_overlap = %.3g s (an overlap ball and a step of the handshake); the variant's "
        "own, measured the same way, for its column. The joint: %d bolts; as shipped "
        "%d balls, %d overlap balls, %d FE unknowns; with separate patches %d, %d, %d." % (
            c["ball"], c["dof"], c["overlap"], bolts, one[0], one[1], one[2], sep[0], sep[1],
            sep[2]),
        "",
        "Assumptions: the costs stay per ball, unknown and overlap ball at any count (each "
        "process's part fits its cache as here); %d global reductions a step, each %.0f us x "
        "ceil(log2 P) (a tree over an interconnect of %.0f us a message: assumed, not measured; "
        "here a reduction costs %.1f us); %d neighbour exchanges a step of a slab's halo, "
        "%.0f kB (the plates' cross-section in nodes), at %.0f GB/s; the continuum balanced round "
        "the particles (a ball's work counts as it costs). A patch is not split, so with spread "
        "patches no process does less than one patch: beyond %d processes only the "
        "continuum spreads further." % (REDUCTIONS, 1e6 * ALPHA, 1e6 * ALPHA, 1e6 * alpha_here,
                                         EXCHANGES, halo_bytes / 1e3, BETA / 1e9, patches),
        "",
        "| processes | as shipped (one patch): ms a step | speed-up | separate patches spread: "
        "ms a step | speed-up | communication share |",
        "|---|---|---|---|---|---|",
    ] + model_rows + [
        "",
        "The model against this machine on 2 processes (2 x 1 above): as shipped %.1f ms a step "
        "modelled, %.1f ms measured; the separate patches spread %.1f ms modelled, %.1f ms "
        "measured." % (1e3 * check, 1e3 * two, 1e3 * model_step(2, patches, *sep, halo_bytes, True),
                       1e3 * measured[("variant", 2, 1)]["performance"]["time_per_step_s"]),
        "",
        "As shipped the joint gains nothing from more processes: its particles, most of the work, "
        "are one patch, which the code keeps on one process. Spreading that needs the particle "
        "region itself decomposed (the particle engine distributed: ghost balls and bonds across "
        "a cut), or separate patches, which hold bearing damage but not the cracks between the "
        "holes. With separate patches the step falls with the processes until each holds one "
        "patch, then stays at one patch's time plus the reductions.",
        "",
    ]
    os.makedirs(os.path.dirname(a.output), exist_ok=True)
    with open(a.output, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
