#!/usr/bin/env python3
"""admesh (Debian's STL checker) on every STL an ackerforge build lists in
manifest.json: it must find nothing to fix.

admesh reads each file and runs all its repairs in memory (exact and
nearby edge matching, unconnected facets, holes, normal directions and
values); every repair count it reports must be 0, every facet connected
and the mesh one part. A stored normal more than 1e-3 off in any
component from the one admesh computes counts as "Normals fixed".

usage: admesh_check.py [--expect-failure] OUTPUT_DIR [OUTPUT_DIR ...]
Exits 1 when a file fails (or, with --expect-failure, when none does).
"""

import re
import subprocess
import sys

import runner

# admesh's result lines that count repairs: each must read 0.
MUST_BE_ZERO = (
    "Facets with 1 disconnected edge",
    "Facets with 2 disconnected edges",
    "Facets with 3 disconnected edges",
    "Total disconnected facets",
    "Degenerate facets",
    "Edges fixed",
    "Facets removed",
    "Facets added",
    "Facets reversed",
    "Backwards edges",
    "Normals fixed",
)


def findings(text):
    """{name: first number} for every "name : number" line admesh printed
    (the Original column where a line has two)."""
    out = {}
    for line in text.splitlines():
        for part in re.split(r"\s{3,}(?=[A-Z])", line.strip()):
            m = re.match(r"([A-Za-z][A-Za-z0-9 ]*?)\s*:\s*(-?[0-9.]+)", part)
            if m and m.group(1) not in out:
                out[m.group(1)] = float(m.group(2))
    return out


def check_file(path):
    """Problems admesh reports for one STL."""
    run = subprocess.run(["admesh", path], capture_output=True, text=True, errors="replace", timeout=300)
    if run.returncode != 0:
        return ["admesh exited %d: %s" % (run.returncode, run.stderr.strip()[:200])]
    found = findings(run.stdout)
    problems = []
    for name in MUST_BE_ZERO:
        if name not in found:
            problems.append("admesh printed no %r line" % name)
        elif found[name] != 0:
            problems.append("%s: %g" % (name, found[name]))
    if found.get("Number of parts") != 1:
        problems.append("parts: %s (one solid expected)" % found.get("Number of parts"))
    return problems


def check_root(root):
    for part, _, path in runner.part_files(root, formats=("stl",)):
        yield "%s %s" % (part["id"], path), check_file(path)


def main(argv):
    return runner.run(argv, __doc__, check_root, "admesh", "files")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
