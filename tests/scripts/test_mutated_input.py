#!/usr/bin/env python3
"""Input hardening: fdem run fed many broken scene files must refuse each one cleanly.

Each case is the shipped holed plate (apps/scenes/plate_hole.prm, with its material file beside
it) mutated one way: truncated inside a subsection, a subsection or an entry duplicated, a number
with trailing characters, a number too large for a double or an int, NaN and infinities, an
empty value, binary bytes (a whole file, or a line of them), very long lines (a value, an entry
name, a comment-free garbage line, Scene/name), unbalanced subsections, unknown statements, a
mutated material file. For each: exit status 2, a message on stderr that says `error`, nothing
written (the --output directory does not exist afterwards), never a signal. The mutations are
drawn from a fixed seed, so a failure names a case that can be rerun.

Usage: test_mutated_input.py --fdem build/apps/fdem [--root .] [--keep DIR]
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NUMBER = re.compile(r"^(\s*set\s+[^=]+=\s*)([-+0-9.eE]+)\s*$")
SET = re.compile(r"^(\s*set\s+[^=]+=)(.*)$")
SELECTION_OR_NUMBER = re.compile(r"^[-+0-9.eE]+$|^[a-z]+( [a-z]+)?$")


def depth_after(lines):
    """The subsection depth after each line."""
    depth, out = 0, []
    for line in lines:
        code = line.split("#")[0].strip()
        if code.startswith("subsection "):
            depth += 1
        elif code == "end":
            depth -= 1
        out.append(depth)
    return out


def offsets_inside(lines):
    """The byte offsets of the text `lines` that lie inside a subsection."""
    offsets, pos = [], 0
    for line, depth in zip(lines, depth_after(lines)):
        if depth > 0:
            offsets += list(range(pos, pos + len(line) + 1))
        pos += len(line) + 1
    return offsets


def blocks(lines):
    """(first, last) line index of each top-level subsection."""
    found, start, depth = [], None, 0
    for k, line in enumerate(lines):
        code = line.split("#")[0].strip()
        if code.startswith("subsection "):
            if depth == 0:
                start = k
            depth += 1
        elif code == "end":
            depth -= 1
            if depth == 0:
                found.append((start, k))
    return found


def mutations(scene, material, rng):
    """(name, scene text, material text) for every case."""
    s_lines, m_lines = scene.split("\n"), material.split("\n")
    cases = []

    def add(name, s=None, m=None):
        cases.append((name, scene if s is None else s, material if m is None else m))

    # Truncated: cut at a character inside a subsection (a cut between two subsections leaves a
    # shorter file that may be valid).
    for cut in sorted(rng.sample(offsets_inside(s_lines), 10)):
        add(f"truncated at byte {cut}", s=scene[:cut])
    for cut in sorted(rng.sample(offsets_inside(m_lines), 4)):
        add(f"material truncated at byte {cut}", m=material[:cut])
    # Duplicated: each top-level subsection that sets something, repeated after itself; one entry.
    for first, last in blocks(s_lines):
        body = s_lines[first:last + 1]
        if any(SET.match(x) for x in body):
            add(f"subsection '{s_lines[first].strip()}' duplicated",
                s="\n".join(s_lines[:last + 1] + body + s_lines[last + 1:]))
    sets = [k for k, x in enumerate(s_lines) if SET.match(x)]
    for k in rng.sample(sets, 3):
        add(f"entry on line {k + 1} duplicated",
            s="\n".join(s_lines[:k + 1] + [s_lines[k]] + s_lines[k + 1:]))
    numbers = [k for k, x in enumerate(s_lines) if NUMBER.match(x)]
    m_numbers = [k for k, x in enumerate(m_lines) if NUMBER.match(x)]

    def replaced(lines, k, value):
        m = NUMBER.match(lines[k])
        return "\n".join(lines[:k] + [m.group(1) + value] + lines[k + 1:])

    # Trailing characters, huge numbers, NaN and infinities, empty values.
    for k, tail in zip(rng.sample(numbers, 6), ("x", "e", ".5.5", " 1", "%", "\x01")):
        add(f"line {k + 1}: trailing {tail!r}",
            s=replaced(s_lines, k, NUMBER.match(s_lines[k]).group(2) + tail))
    for k, value in zip(rng.sample(numbers, 6),
                        ("1e999", "-1e999", "1e400", "99999999999999999999999", "1" * 400,
                         "-99999999999999999999")):
        add(f"line {k + 1}: {value[:24]}", s=replaced(s_lines, k, value))
    for k, value in zip(rng.sample(m_numbers, 6), ("nan", "-nan", "NaN", "inf", "-inf",
                                                   "Infinity")):
        add(f"material line {k + 1}: {value}", m=replaced(m_lines, k, value))
    for k in sets:
        value = SET.match(s_lines[k]).group(2).strip()
        # empty is a valid value of a free-text entry (Reference/source): only numbers and
        # selections must have one
        if SELECTION_OR_NUMBER.match(value):
            add(f"line {k + 1}: empty value",
                s="\n".join(s_lines[:k] + [SET.match(s_lines[k]).group(1)] + s_lines[k + 1:]))
    # Binary: whole files, and one line of bytes in a valid file.
    for n in (1, 64, 4096):
        junk = bytes(rng.randrange(256) for _ in range(n))
        add(f"{n} random bytes", s=junk.decode("latin-1"))
    junk = bytes(rng.randrange(256) for _ in range(200)).decode("latin-1").replace("\n", " ")
    k = rng.choice(sets)
    add(f"a line of binary bytes after line {k + 1}",
        s="\n".join(s_lines[:k + 1] + [junk] + s_lines[k + 1:]))
    add("a NUL byte in a value", s=replaced(s_lines, numbers[0], "0.2\x000"))
    # Very long lines.
    k = rng.choice(numbers)
    add(f"line {k + 1}: a value of 200000 digits", s=replaced(s_lines, k, "7" * 200000))
    add("an entry name of 100000 characters",
        s="\n".join(s_lines[:sets[0] + 1] + ["  set " + "q" * 100000 + " = 1"] +
                    s_lines[sets[0] + 1:]))
    add("a line of 300000 characters", s="\n".join(s_lines + ["x" * 300000]))
    add("a subsection name of 100000 characters",
        s=scene + "\nsubsection " + "S" * 100000 + "\nend\n")
    add("Scene/name of 5000 characters",
        s=re.sub(r"set name\s*=.*", "set name = " + "n" * 5000, scene, count=1))
    add("Scene/name '..'", s=re.sub(r"set name\s*=.*", "set name = ..", scene, count=1))
    # Structure.
    add("an end too many", s=scene + "\nend\n")
    add("a subsection never closed", s=scene + "\nsubsection Solver\n  set safety = 0.5\n")
    add("an unknown statement", s=scene + "\nfrobnicate the lattice\n")
    add("an unknown subsection", s=scene + "\nsubsection Fluid\n  set viscosity = 1\nend\n")
    add("set outside a subsection", s="set length = 0.2\n" + scene)
    add("an include of a file that does not exist", s="include no_such_file.prm\n" + scene)
    add("an include of itself", s="include scene.prm\n" + scene)
    add("an empty file", s="")
    add("a material file of binary bytes",
        m=bytes(rng.randrange(256) for _ in range(512)).decode("latin-1"))
    return cases


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--fdem", required=True)
    p.add_argument("--root", default=ROOT)
    p.add_argument("--keep", help="write the failing cases' files here")
    a = p.parse_args()
    with open(os.path.join(a.root, "apps", "scenes", "plate_hole.prm"), encoding="latin-1") as f:
        scene = f.read()
    with open(os.path.join(a.root, "apps", "scenes", "materials", "extren500.prm"),
              encoding="latin-1") as f:
        material = f.read()
    cases = mutations(scene, material, random.Random(2026))
    failures = []
    with tempfile.TemporaryDirectory(prefix="fdem_mutated_") as tmp:
        for n, (name, s, m) in enumerate(cases):
            d = os.path.join(tmp, f"case_{n}")
            os.makedirs(os.path.join(d, "materials"))
            with open(os.path.join(d, "scene.prm"), "w", encoding="latin-1") as f:
                f.write(s)
            with open(os.path.join(d, "materials", "extren500.prm"), "w",
                      encoding="latin-1") as f:
                f.write(m)
            out = os.path.join(d, "out")
            # A mutation that slipped through would run: at most one step, then fail the case.
            try:
                r = subprocess.run([a.fdem, "run", "scene.prm", "--output", out, "--quiet",
                                    "--set", "Loading/max steps=1"],
                                   cwd=d, capture_output=True, timeout=120)
                rc, err = r.returncode, r.stderr.decode("latin-1")
            except subprocess.TimeoutExpired:
                rc, err = "timeout", ""
            problems = []
            if rc != 2:
                problems.append(f"exit status {rc}" + (" (a signal)" if isinstance(rc, int)
                                                        and rc < 0 else ""))
            if "error" not in err:
                problems.append("no error message on stderr")
            if len(err) > 20000:
                problems.append(f"a message of {len(err)} characters")
            if os.path.exists(out) or os.path.exists(os.path.join(d, "results")):
                problems.append("results written")
            first = err.strip().split("\n")[0][:160] if err.strip() else ""
            print(f"{'FAIL' if problems else 'ok  '} {n:3d} {name}: {first}")
            if problems:
                failures.append((n, name, problems))
                if a.keep:
                    shutil.copytree(d, os.path.join(a.keep, f"case_{n}"), dirs_exist_ok=True)
    print(f"{len(cases) - len(failures)} of {len(cases)} mutated scenes refused cleanly")
    for n, name, problems in failures:
        print(f"  case {n} ({name}): {', '.join(problems)}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
