#!/usr/bin/env python3
"""Check every file an ackerforge build lists in manifest.json with an
independent reader: DXF with ezdxf (recover + audit: zero errors and no
fixes, $INSUNITS = 4 (mm), R2000 or later, closed contours, the entity
counts each part kind must have; R12 copies: AC1009, POLYLINE contours);
STEP with OpenCascade (STEPControl_Reader:
no failed entity, every root transferred, BRepCheck_Analyzer valid, one
solid, a named product); STL with trimesh (watertight, consistent winding,
positive volume, no degenerate triangle); and a part's STEP and STL must
agree in volume and bounding box within 0.5 %.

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
    "closed-noncircular-drive-gear": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "BORE"): (1, True), ("LWPOLYLINE", "PITCH"): (1, True), ("LINE", "CENTER"): (2, None)},
    "closed-noncircular-driven-gear": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "BORE"): (1, True), ("LWPOLYLINE", "PITCH"): (1, True), ("LINE", "CENTER"): (2, None)},
    "closed-noncircular-pair-assembly": {("LWPOLYLINE", "OUTLINE"): (2, True), ("LWPOLYLINE", "BORE"): (2, True), ("LWPOLYLINE", "PITCH"): (2, True), ("LINE", "CENTER"): (4, None)},
    "bevel-blank-section": {("LWPOLYLINE", "SECTION"): (1, True), ("LWPOLYLINE", "AXIS"): (1, False), ("LWPOLYLINE", "PITCH"): (1, False), ("TEXT", "DIMS"): (6, None)},
    # The pin count follows the design: check_carrier compares it with the manifest.
    "planet-carrier": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "BORE"): (1, True), ("LINE", "CENTER"): (2, None)},
    "internal-gear": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "RIM"): (1, True), ("LWPOLYLINE", "PITCH"): (1, True), ("LINE", "CENTER"): (2, None)},
    "spur-gear": {("LWPOLYLINE", "OUTLINE"): (1, True), ("LWPOLYLINE", "BORE"): (1, True), ("LWPOLYLINE", "PITCH"): (1, True), ("LINE", "CENTER"): (2, None)},
    # The layout's counts depend on the linkage: check_layout compares it
    # with report.json instead; here only the tyre outlines are fixed.
    "suspension-layout": {("LWPOLYLINE", "REBOUND-TYRE"): (1, True), ("LWPOLYLINE", "REST-TYRE"): (1, True), ("LWPOLYLINE", "BOUND-TYRE"): (1, True)},
}


def check_carrier(path, part):
    """Pin holes: as many closed circles on PINS as the manifest's planets,
    centred on the pin circle at equal spacing."""
    import math
    problems = []
    props = part.get("properties", {})
    n, radius = props.get("planets"), props.get("pin_circle_radius_mm")
    doc = ezdxf.readfile(path)
    pins = list(doc.modelspace().query("LWPOLYLINE[layer=='PINS']"))
    if len(pins) != n:
        return ["%d pin holes, the manifest says %s planets" % (len(pins), n)]
    angles = []
    for p in pins:
        pts = p.get_points("xy")
        c = ((pts[0][0] + pts[1][0]) / 2, (pts[0][1] + pts[1][1]) / 2)
        if not p.closed or abs(math.hypot(*c) - radius) > 1e-6:
            problems.append("pin hole at (%.4f, %.4f) off the %.4f mm pin circle" % (c[0], c[1], radius))
        angles.append(math.atan2(c[1], c[0]) % (2 * math.pi))
    angles.sort()
    for a, b in zip(angles, angles[1:] + [angles[0] + 2 * math.pi]):
        if abs((b - a) - 2 * math.pi / n) > 1e-9:
            problems.append("pin holes not equally spaced")
            break
    return problems


def check_layout(path, root):
    """The layout drawing against report.json: on each pose's JOINTS layer,
    one closed two-arc circle per joint, centred on a joint of the sweep
    pose at that wheel-centre height (rebound, rest, bound)."""
    problems = []
    doc = ezdxf.readfile(path)
    report = json.load(open(os.path.join(root, "report.json")))
    sweep = [p for p in report["suspension"]["sweep"] if p["source"] == "travel"]
    lo, hi = report["suspension"]["travel_mm"]
    for layer, z in (("REBOUND", lo), ("REST", 0.0), ("BOUND", hi)):
        pose = min(sweep, key=lambda p: abs(p["ZM"] - z))
        if abs(pose["ZM"] - z) > 1e-9:
            problems.append("report.json has no sweep pose at ZM = %g" % z)
            continue
        joints = list(pose["joints"].values())
        circles = [e for e in doc.modelspace().query("LWPOLYLINE[layer=='%s-JOINTS']" % layer)]
        links = doc.modelspace().query("LWPOLYLINE[layer=='%s-LINKS']" % layer)
        if not links:
            problems.append("no links drawn on %s-LINKS" % layer)
        if not circles:
            problems.append("no joint circles on %s-JOINTS" % layer)
        for c in circles:
            pts = c.get_points("xyb")
            if not c.closed or len(pts) != 2 or any(abs(abs(b) - 1.0) > 1e-12 for _, _, b in pts):
                problems.append("%s-JOINTS: an entity that is not a closed two-arc circle" % layer)
                continue
            centre = ((pts[0][0] + pts[1][0]) / 2, (pts[0][1] + pts[1][1]) / 2)
            nearest = min(((centre[0] - j[0]) ** 2 + (centre[1] - j[1]) ** 2) ** 0.5 for j in joints)
            if nearest > 1e-6:
                problems.append("%s-JOINTS: circle at (%.4f, %.4f) is %.3g mm from every joint of the pose" % (layer, centre[0], centre[1], nearest))
    return problems


def check_dxf(path, kind, r12=False):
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
    if r12:
        if doc.dxfversion != "AC1009":
            problems.append("DXF version %s, expected R12 (AC1009)" % doc.dxfversion)
    else:
        if doc.header.get("$INSUNITS") != 4:
            problems.append("$INSUNITS is %r, not 4 (mm)" % doc.header.get("$INSUNITS"))
        if doc.dxfversion < "AC1015":
            problems.append("DXF version %s is older than R2000 (AC1015)" % doc.dxfversion)
    found = {}
    for e in doc.modelspace():
        key = (e.dxftype(), e.dxf.layer)
        found.setdefault(key, []).append(e)
        if e.dxftype() == "POLYLINE":
            key = ("LWPOLYLINE" if r12 else "POLYLINE", e.dxf.layer)
            found.setdefault(key, []).append(e)
            if len(e) < 2:
                problems.append("POLYLINE on %s has %d vertices" % (e.dxf.layer, len(e)))
        if e.dxftype() == "LWPOLYLINE" and len(e) < 2:
            problems.append("%s polyline on %s has %d vertices" % (e.dxftype(), e.dxf.layer, len(e)))
    for key, (count, closed) in EXPECTED.get(kind, {}).items():
        entities = found.get(key, [])
        if len(entities) != count:
            problems.append("%d %s on layer %s, expected %d" % (len(entities), key[0], key[1], count))
        if closed is not None:
            for e in entities:
                is_closed = bool(e.is_closed if e.dxftype() == "POLYLINE" else e.closed)
                if is_closed != closed:
                    problems.append("%s on %s is %s, expected %s" % (key[0], key[1], "closed" if is_closed else "open", "closed" if closed else "open"))
    if kind not in EXPECTED:
        problems.append("unknown part kind %r: no expected entity counts" % kind)
    return problems


def check_stl(path):
    import trimesh
    problems = []
    mesh = trimesh.load(path, force="mesh")
    if not mesh.is_watertight:
        problems.append("not watertight")
    if not mesh.is_winding_consistent:
        problems.append("inconsistent winding")
    if not mesh.volume > 0:
        problems.append("volume %.6g is not positive" % mesh.volume)
    degenerate = int((mesh.area_faces <= 1e-12).sum())
    if degenerate:
        problems.append("%d degenerate triangles" % degenerate)
    return problems, {"volume": float(mesh.volume), "bbox": [list(map(float, b)) for b in mesh.bounds]}


def check_step(path):
    from OCP.STEPControl import STEPControl_Reader
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.GProp import GProp_GProps
    from OCP.BRepGProp import BRepGProp
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopAbs import TopAbs_SOLID
    import re
    problems = []
    reader = STEPControl_Reader()
    if reader.ReadFile(path) != IFSelect_RetDone:
        return ["OpenCascade cannot read the file"], None
    checks = reader.WS().ModelCheckList()
    if not checks.IsEmpty(True):
        problems.append("OpenCascade reports failed entities on load")
    roots = reader.NbRootsForTransfer()
    transferred = reader.TransferRoots()
    if transferred != roots or roots == 0:
        problems.append("%d of %d roots transferred" % (transferred, roots))
    shape = reader.OneShape()
    if shape.IsNull():
        problems.append("no shape transferred")
        return problems, None
    if not BRepCheck_Analyzer(shape).IsValid():
        problems.append("BRepCheck_Analyzer: shape not valid")
    solids = 0
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    while explorer.More():
        solids += 1
        explorer.Next()
    if solids != 1:
        problems.append("%d solids, expected 1" % solids)
    text = open(path, encoding="ascii", errors="replace").read()
    if not re.search(r"PRODUCT\('[^']+'", text):
        problems.append("unnamed PRODUCT")
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props)
    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, box, False, False)
    lo, hi = box.CornerMin(), box.CornerMax()
    return problems, {"volume": props.Mass(), "bbox": [[lo.X(), lo.Y(), lo.Z()], [hi.X(), hi.Y(), hi.Z()]]}


def compare(step, stl):
    problems = []
    if abs(step["volume"] - stl["volume"]) > 0.005 * abs(stl["volume"]):
        problems.append("STEP volume %.6g vs STL %.6g differ by more than 0.5 %%" % (step["volume"], stl["volume"]))
    diagonal = sum((a - b) ** 2 for a, b in zip(stl["bbox"][1], stl["bbox"][0])) ** 0.5
    for corner in range(2):
        for axis in range(3):
            # OpenCascade's box is enlarged by its gap; allow 0.5 % of the diagonal.
            if abs(step["bbox"][corner][axis] - stl["bbox"][corner][axis]) > 0.005 * diagonal:
                problems.append("bounding boxes differ: STEP %s vs STL %s" % (step["bbox"], stl["bbox"]))
                return problems
    return problems


def check_dir(root):
    results = []
    manifest_path = os.path.join(root, "manifest.json")
    try:
        manifest = json.load(open(manifest_path))
    except (IOError, ValueError) as e:
        return [(manifest_path, ["cannot read manifest: %s" % e])]
    for part in manifest.get("parts", []):
        figures = {}
        for fmt, rel in part.get("files", {}).items():
            path = os.path.join(root, rel)
            if not os.path.isfile(path):
                results.append((path, ["listed in the manifest but missing"]))
            elif fmt in ("dxf", "dxf-r12"):
                results.append((path, check_dxf(path, part.get("kind"), r12=(fmt == "dxf-r12"))))
                if part.get("kind") == "planet-carrier":
                    results.append(("%s pins" % path, check_carrier(path, part)))
                if part.get("kind") == "suspension-layout":
                    results.append(("%s against report.json" % path, check_layout(path, root)))
            elif fmt == "stl":
                problems, figures["stl"] = check_stl(path)
                results.append((path, problems))
            elif fmt == "step":
                problems, figures["step"] = check_step(path)
                results.append((path, problems))
            elif fmt == "datasheet-json":
                try:
                    sheet = json.load(open(path))
                    results.append((path, [] if sheet.get("id") == part.get("id") else ["data sheet names %r, not the part" % sheet.get("id")]))
                except ValueError as e:
                    results.append((path, ["not JSON: %s" % e]))
            elif fmt == "datasheet-md":
                text = open(path).read()
                results.append((path, [] if text.startswith("# Data sheet: %s" % part.get("id")) else ["not the part's data sheet"]))
            else:
                results.append((path, ["no reader for format %r" % fmt]))
        if figures.get("step") and figures.get("stl"):
            results.append(("%s: STEP against STL" % part.get("id"), compare(figures["step"], figures["stl"])))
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
