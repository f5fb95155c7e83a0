#!/usr/bin/env python3
"""Checkpoint and restart: a run killed half way and resumed ends as an uninterrupted one, bit for bit.

A tension test (in ctest: the 25 mm lap joint at 2 layers in the particle model, with its bolt, the
plates' contact and bonds breaking, every kind of state the particle model carries; and the
hybrid 25 mm joint, whose continuum's vectors are saved beside the particles'), run three ways:
  A  uninterrupted;
  B  checkpointing every K steps (about 45 % of A's steps), killed with SIGKILL as soon as its
     first checkpoint is on disk, then `fdem run --resume`;
  C  no checkpoint interval, sent SIGTERM once its progress line has passed about a third of A's
     steps: it must write a checkpoint and summary.json with "status": "interrupted", exit with
     128 + 15, and `fdem run --resume` must finish it, on one thread (A and B run on the
     scene's two).
B and C must give A's load_displacement.csv, broken_bonds.csv, bolt_loads.csv (joints) and
particles_final.csv byte for byte, A's snapshot index (times and steps), and A's summary.json but
for the wall times, the memory, the rates and times per step derived from them (every "*_s" entry
of "performance"), the checkpoint counts and the Output entries that say how a run reports
(checkpoint interval and unit, progress interval). The completed runs must have removed their
checkpoints.

Usage: test_checkpoint_resume.py --fdem build/apps/fdem --scene apps/scenes/joint_e25.prm
       [--work DIR] [--set S/E=V]...
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

CSV_FILES = ["load_displacement.csv", "broken_bonds.csv", "bolt_loads.csv", "particles_final.csv"]
# Keys of summary.json that differ between two runs of one scene: the clocks and what follows
# from them, and the checkpoints themselves.
VOLATILE = {"wall_time_s", "checkpoints"}
VOLATILE_PERFORMANCE = {"time_loop_s", "peak_memory_bytes",
                        "peak_memory_bytes_per_process", "bond_updates_per_s",
                        "contact_updates_per_s"}


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def comparable(summary, threads_may_differ=False):
    s = dict(summary)
    for k in VOLATILE:
        s.pop(k, None)
    if threads_may_differ:
        s.pop("threads", None)
        solver = dict(s.get("parameters", {}).get("Solver", {}))
        solver.pop("threads", None)
        s["parameters"] = dict(s.get("parameters", {}), Solver=solver)
    perf = dict(s.get("performance", {}))
    for k in list(perf):
        if k in VOLATILE_PERFORMANCE or k.endswith("_s"):
            perf.pop(k)
    s["performance"] = perf
    output = dict(s.get("parameters", {}).get("Output", {}))
    for k in list(output):
        # "checkpoint interval", "checkpoint unit", "progress interval": how the run reports,
        # not what it computes
        if "checkpoint" in k or "progress" in k:
            output.pop(k)
    s["parameters"] = dict(s.get("parameters", {}), Output=output)
    return s


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def check_same(reference, other, label, threads_may_differ=False):
    for name in CSV_FILES:
        a, b = os.path.join(reference, name), os.path.join(other, name)
        if not os.path.exists(a):
            if name == "bolt_loads.csv":  # a plate has no bolt
                continue
            fail("%s: the uninterrupted run wrote no %s" % (label, name))
        if not os.path.exists(b):
            fail("%s: no %s" % (label, name))
        with open(a, "rb") as fa, open(b, "rb") as fb:
            if fa.read() != fb.read():
                fail("%s: %s differs from the uninterrupted run's" % (label, name))
    with open(os.path.join(reference, "particles.xdmf")) as fa, \
            open(os.path.join(other, "particles.xdmf")) as fb:
        if fa.read() != fb.read():
            fail("%s: particles.xdmf (the snapshots' times and steps) differs" % label)
    with open(os.path.join(reference, "summary.json")) as fa, \
            open(os.path.join(other, "summary.json")) as fb:
        sa = comparable(json.load(fa), threads_may_differ)
        sb = comparable(json.load(fb), threads_may_differ)
    if sa != sb:
        keys = sorted(k for k in set(sa) | set(sb) if sa.get(k) != sb.get(k))
        fail("%s: summary.json differs in %s" % (label, ", ".join(keys)))
    if os.path.exists(os.path.join(other, "checkpoint")):
        fail("%s: the completed run left its checkpoint behind" % label)
    print("%s: the same results as the uninterrupted run" % label)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fdem", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--work", default="checkpoint_resume_work")
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    sets = []
    for s in args.set:
        sets += ["--set", s]
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    A, B, C = (os.path.join(args.work, n) for n in "ABC")
    base = [args.fdem, "run", args.scene] + sets

    t0 = time.time()
    a = run(base + ["--output", A, "--quiet"])
    if a.returncode != 0:
        fail("the uninterrupted run failed (%d): %s" % (a.returncode, a.stderr[-2000:]))
    with open(os.path.join(A, "summary.json")) as f:
        summary = json.load(f)
    steps = summary["steps"]
    broken = summary["broken_bonds"]["total"]
    if broken == 0:
        fail("the uninterrupted run broke no bond: the test would not cover the damage's state")
    print("A: %d steps, %d broken bonds, %.1f s" % (steps, broken, time.time() - t0))

    # B: SIGKILL right after its first checkpoint.
    every = max(1, int(0.45 * steps))
    b = subprocess.Popen(base + ["--output", B, "--quiet", "--set",
                                 "Output/checkpoint interval=%d" % every,
                                 "--set", "Output/checkpoint unit=steps"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    state = os.path.join(B, "checkpoint", "state.h5")
    while not os.path.exists(state):
        if b.poll() is not None:
            fail("B ended (%d) before its first checkpoint" % b.returncode)
        time.sleep(0.02)
    b.send_signal(signal.SIGKILL)
    b.wait()
    if b.returncode != -signal.SIGKILL:
        fail("B was not killed (exit %d): it had finished before the kill" % b.returncode)
    r = run([args.fdem, "run", "--resume", B])
    if r.returncode != 0:
        fail("resuming B failed (%d): %s" % (r.returncode, r.stderr[-2000:]))
    m = re.search(r"resumed at step (\d+)", r.stderr)
    if not m or int(m.group(1)) != every:
        fail("B did not resume at step %d: %s" % (every, r.stderr[-500:]))
    print("B: killed after the checkpoint at step %d, resumed" % every)
    check_same(A, B, "B (SIGKILL, resumed)")

    # C: SIGTERM once past a third of the run (from its progress lines).
    target = steps // 3
    c = subprocess.Popen(base + ["--output", C, "--set", "Output/progress interval=200"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    for line in c.stderr:
        m = re.match(r"\s*step\s+(\d+)", line)
        if m and int(m.group(1)) >= target:
            c.send_signal(signal.SIGTERM)
            break
    c.stderr.read()
    c.stdout.read()
    c.wait()
    if c.returncode != 128 + signal.SIGTERM:
        fail("C exited with %d after SIGTERM, expected %d" % (c.returncode, 128 + signal.SIGTERM))
    with open(os.path.join(C, "summary.json")) as f:
        interrupted = json.load(f)
    if interrupted.get("status") != "interrupted":
        fail("C's summary.json says status %r, expected 'interrupted'" % interrupted.get("status"))
    if not os.path.exists(os.path.join(C, "checkpoint", "state.h5")):
        fail("C wrote no checkpoint at SIGTERM")
    print("C: SIGTERM at step %d: exit %d, summary interrupted, checkpoint written"
          % (interrupted["steps"], c.returncode))
    # Resumed on one thread: neither model's sums depend on the thread count.
    r = run([args.fdem, "run", "--resume", C, "--quiet", "--set", "Solver/threads=1"])
    if r.returncode != 0:
        fail("resuming C failed (%d): %s" % (r.returncode, r.stderr[-2000:]))
    check_same(A, C, "C (SIGTERM, resumed on one thread)", threads_may_differ=True)
    print("PASS")


if __name__ == "__main__":
    main()
