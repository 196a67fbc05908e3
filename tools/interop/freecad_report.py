"""FreeCAD (FreeCADCmd, headless) on every STEP, STL and DXF file of an
ackerforge build: run by tools/interop/freecad.sh, which passes the output
directory in ACKERFORGE_OUT. Prints one line per file: shape validity,
volume, area and read time.

STEP: Part.read, then isValid() and check(True) (which runs the boolean
operations' checker, BOPAlgo_ArgumentAnalyzer, and raises on any fault).
STL: Mesh.Mesh, then solid, non-manifold and self-intersection tests.
DXF: the built-in importer (Import.readDXF, which keeps no layer
headless), its edges chained into closed contours, the area enclosed by
the largest one (a gear's OUTLINE, without its bore).
"""

import os
import sys
import time

import FreeCAD
import Mesh
import Part

root = os.environ["ACKERFORGE_OUT"]
failures = 0


def report(kind, rel, ok, figures, seconds):
    global failures
    failures += 0 if ok else 1
    print("%-4s %-4s %-60s %s read %.2f s" % ("ok" if ok else "FAIL", kind, rel, figures, seconds), flush=True)


def step(path, rel):
    start = time.time()
    shape = Part.read(path)
    seconds = time.time() - start
    problems = []
    if not shape.isValid():
        problems.append("isValid false")
    try:
        shape.check(True)
    except Exception as e:  # FreeCAD raises a bare ValueError/RuntimeError listing the faults
        problems.append("check(True): %s" % str(e).strip().replace("\n", "; ")[:200])
    figures = "solids %d faces %d volume %.1f mm^3 area %.1f mm^2 %s" % (
        len(shape.Solids), len(shape.Faces), shape.Volume, shape.Area, "; ".join(problems))
    report("STEP", rel, not problems and len(shape.Solids) == 1, figures, seconds)


def stl(path, rel):
    start = time.time()
    mesh = Mesh.Mesh(path)
    seconds = time.time() - start
    problems = []
    if not mesh.isSolid():
        problems.append("not solid")
    if mesh.hasNonManifolds():
        problems.append("non-manifold")
    if mesh.hasSelfIntersections():
        problems.append("self-intersecting")
    figures = "facets %d volume %.1f mm^3 area %.1f mm^2 %s" % (
        mesh.CountFacets, mesh.Volume, mesh.Area, "; ".join(problems))
    report("STL", rel, not problems, figures, seconds)


def dxf(path, rel):
    import Import
    doc = FreeCAD.newDocument("dxf")
    start = time.time()
    Import.readDXF(path, doc.Name, True)
    seconds = time.time() - start
    # The headless importer keeps no layer: one object per entity.
    edges = [e for o in doc.Objects if hasattr(o, "Shape") for e in o.Shape.Edges]
    problems = [] if edges else ["no edges"]
    closed, largest = 0, 0.0
    try:
        for group in Part.sortEdges(edges):
            wire = Part.Wire(group)
            if wire.isClosed():
                closed += 1
                largest = max(largest, Part.Face(wire).Area)
    except Exception as e:
        problems.append("contours: %s" % str(e)[:120])
    figures = "edges %d closed contours %d largest enclosing %.3f mm^2 %s" % (
        len(edges), closed, largest, "; ".join(problems))
    FreeCAD.closeDocument(doc.Name)
    report("DXF", rel, not problems, figures, seconds)


for kind, folder, fn in (("STEP", "step", step), ("STL", "stl", stl), ("DXF", "dxf", dxf)):
    directory = os.path.join(root, folder)
    if not os.path.isdir(directory):
        continue
    for name in sorted(os.listdir(directory)):
        rel = os.path.join(folder, name)
        try:
            fn(os.path.join(directory, name), rel)
        except Exception as e:
            report(kind, rel, False, "error: %s" % str(e)[:200], 0.0)
print("freecad: %d failed" % failures, flush=True)
sys.exit(1 if failures else 0)
