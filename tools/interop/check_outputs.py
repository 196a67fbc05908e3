#!/usr/bin/env python3
"""Check every file an ackerforge build lists in manifest.json with an
independent reader: DXF with ezdxf (recover + audit: zero errors and no
fixes, $INSUNITS = 4 (mm), R2000 or later, closed contours, the entity
counts each part kind must have). STEP and STL readers join when ackerforge
writes those formats.

usage: check_outputs.py [--expect-failure] OUTPUT_DIR [OUTPUT_DIR ...]
Prints one line per check and a closing 'N passed, N failed' line; exits 1
when a check fails (or, with --expect-failure, when none does).
"""

import json
import os
import sys

import ezdxf
from ezdxf import recover

# Per part kind: {(entity type, layer): (count, closed or None)}.
EXPECTED = {
    "noncircular-drive-gear": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "BORE"): (1, True), ("LWPOLYLINE", "PITCH"): (1, False), ("LINE", "CENTER"): (2, None)},
    "noncircular-driven-gear": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "BORE"): (1, True), ("LWPOLYLINE", "PITCH"): (1, False), ("LINE", "CENTER"): (2, None)},
    "noncircular-pair-assembly": {("LWPOLYLINE", "OUTLINE"): (2, True), ("LWPOLYLINE", "BORE"): (2, True), ("LWPOLYLINE", "PITCH"): (2, False), ("LINE", "CENTER"): (4, None)},
}


def check_dxf(path, kind):
    problems = []
    try:
        doc, auditor = recover.readfile(path)
    except (IOError, ezdxf.DXFStructureError) as e:
        return ["cannot read: %s" % e]
    problems += ["recover error: %s" % e.message for e in auditor.errors]
    problems += ["recover needed a fix: %s" % f.message for f in auditor.fixes]
    audit = doc.audit()
    problems += ["audit error: %s" % e.message for e in audit.errors]
    problems += ["audit fix: %s" % f.message for f in audit.fixes]
    if doc.header.get("$INSUNITS") != 4:
        problems.append("$INSUNITS is %r, not 4 (mm)" % doc.header.get("$INSUNITS"))
    if doc.dxfversion < "AC1015":
        problems.append("DXF version %s is older than R2000 (AC1015)" % doc.dxfversion)
    found = {}
    for e in doc.modelspace():
        key = (e.dxftype(), e.dxf.layer)
        found.setdefault(key, []).append(e)
        if e.dxftype() == "LWPOLYLINE" and len(e) < 2:
            problems.append("%s polyline on %s has %d vertices" % (e.dxftype(), e.dxf.layer, len(e)))
    for key, (count, closed) in EXPECTED.get(kind, {}).items():
        entities = found.get(key, [])
        if len(entities) != count:
            problems.append("%d %s on layer %s, expected %d" % (len(entities), key[0], key[1], count))
        if closed is not None:
            for e in entities:
                if bool(e.closed) != closed:
                    problems.append("%s on %s is %s, expected %s" % (key[0], key[1], "closed" if e.closed else "open", "closed" if closed else "open"))
    if kind not in EXPECTED:
        problems.append("unknown part kind %r: no expected entity counts" % kind)
    return problems


def check_dir(root):
    results = []
    manifest_path = os.path.join(root, "manifest.json")
    try:
        manifest = json.load(open(manifest_path))
    except (IOError, ValueError) as e:
        return [(manifest_path, ["cannot read manifest: %s" % e])]
    for part in manifest.get("parts", []):
        for fmt, rel in part.get("files", {}).items():
            path = os.path.join(root, rel)
            if not os.path.isfile(path):
                results.append((path, ["listed in the manifest but missing"]))
            elif fmt == "dxf":
                results.append((path, check_dxf(path, part.get("kind"))))
            else:
                results.append((path, ["no reader for format %r yet" % fmt]))
    for rel in manifest.get("reports", {}).values():
        path = os.path.join(root, rel)
        results.append((path, [] if os.path.isfile(path) else ["listed report missing"]))
    return results


def main(argv):
    expect_failure = "--expect-failure" in argv
    roots = [a for a in argv if a != "--expect-failure"]
    if not roots:
        print(__doc__)
        return 2
    passed = failed = 0
    for root in roots:
        for path, problems in check_dir(root):
            if problems:
                failed += 1
                print("FAIL %s" % path)
                for p in problems:
                    print("     %s" % p)
            else:
                passed += 1
                print("ok   %s" % path)
    if expect_failure:
        # Worded so that no runner mistakes it for a failing test count.
        if failed:
            print("broken fixture rejected as it must be (%d of %d files flagged)" % (failed, passed + failed))
            return 0
        print("ERROR: the broken fixture passed every check: the checks cannot fail")
        return 1
    print("interop: %d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
