#!/usr/bin/env python3
"""OpenSCAD against the exact area of every cutting layer of every DXF an
ackerforge build lists in manifest.json (dxf/ and dxf-r12/ copies).

For each layer that holds closed contours (OUTLINE, BORE, RIM, PINS,
SECTION), OpenSCAD `import()`s the layer, `linear_extrude`s it by 1 mm and
exports an STL; the STL's volume / height must equal the layer's exact area
within 1e-4 relative. The exact area is computed here from the entities as
ezdxf reads them (lines, arcs and bulges exact, contours chained by shared
end points, nested contours even-odd as OpenSCAD fills them), a route that
shares no code with the writer. OpenSCAD draws arcs as chords; its
fragment settings ($fa, $fs) are fine enough that the chord error stays two
orders of magnitude below the bound.

usage: openscad_area.py [--expect-failure] OUTPUT_DIR [OUTPUT_DIR ...]
Exits 1 when a layer fails (or, with --expect-failure, when none does).
"""

import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time

import ezdxf
from ezdxf import recover

import runner

CUTTING_LAYERS = ("OUTLINE", "BORE", "RIM", "PINS", "SECTION")
RELATIVE_TOLERANCE = 1e-4
CHAIN_TOLERANCE = 1e-6
HEIGHT = 1.0


def arc_segment(p, q, bulge):
    """Signed area between the chord p-q and its arc (bulge = tan(sweep/4))."""
    if abs(bulge) < 1e-15:
        return 0.0
    chord = math.dist(p, q)
    sweep = 4.0 * math.atan(bulge)
    radius = chord / (2.0 * math.sin(abs(sweep) / 2.0))
    return 0.5 * radius * radius * (sweep - math.sin(sweep))


def loop_area(points, bulges):
    area = 0.0
    n = len(points)
    for i in range(n):
        p, q = points[i], points[(i + 1) % n]
        area += 0.5 * (p[0] * q[1] - q[0] * p[1]) + arc_segment(p, q, bulges[i])
    return area


def pieces_of(entity):
    """(start, end, bulge) of a LINE or ARC."""
    if entity.dxftype() == "LINE":
        s, e = entity.dxf.start, entity.dxf.end
        return (s.x, s.y), (e.x, e.y), 0.0
    c, r = entity.dxf.center, entity.dxf.radius
    a0, a1 = math.radians(entity.dxf.start_angle), math.radians(entity.dxf.end_angle)
    sweep = (a1 - a0) % (2 * math.pi)
    return (c.x + r * math.cos(a0), c.y + r * math.sin(a0)), (c.x + r * math.cos(a1), c.y + r * math.sin(a1)), math.tan(sweep / 4)


def chain(pieces):
    """Closed loops (points, bulges) from (start, end, bulge) pieces; the
    number of pieces left in no closed loop."""
    left = list(pieces)
    loops, stray = [], 0
    while left:
        a, b, bulge = left.pop(0)
        points, bulges = [a], [bulge]
        end = b
        while math.dist(end, points[0]) > CHAIN_TOLERANCE:
            for k, (p, q, g) in enumerate(left):
                if math.dist(p, end) <= CHAIN_TOLERANCE:
                    points.append(p)
                    bulges.append(g)
                    end = q
                    break
                if math.dist(q, end) <= CHAIN_TOLERANCE:
                    points.append(q)
                    bulges.append(-g)
                    end = p
                    break
            else:
                stray += len(points)
                points = None
                break
            left.pop(k)
        if points:
            loops.append((points, bulges))
    return loops, stray


def polygon(points, bulges, per_arc=16):
    """Points along a loop for the inside test (arcs sampled)."""
    out = []
    n = len(points)
    for i in range(n):
        p, q, b = points[i], points[(i + 1) % n], bulges[i]
        out.append(p)
        if abs(b) > 1e-12:
            sweep = 4 * math.atan(b)
            chord = math.dist(p, q)
            r = chord / (2 * math.sin(abs(sweep) / 2))
            mid = ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2)
            normal = (-(q[1] - p[1]) / chord, (q[0] - p[0]) / chord)
            offset = (r - abs(b) * chord / 2) * math.copysign(1, b)
            c = (mid[0] + normal[0] * offset, mid[1] + normal[1] * offset)
            start = math.atan2(p[1] - c[1], p[0] - c[0])
            for j in range(1, per_arc):
                t = start + sweep * j / per_arc
                out.append((c[0] + r * math.cos(t), c[1] + r * math.sin(t)))
    return out


def inside(point, poly):
    x, y = point
    hit = False
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            hit = not hit
    return hit


def layer_loops(doc):
    """{layer: [(points, bulges)]} of every closed contour, and the stray
    pieces per layer."""
    pieces, loops, stray = {}, {}, {}
    for e in doc.modelspace():
        layer = e.dxf.layer
        kind = e.dxftype()
        if kind in ("LINE", "ARC"):
            pieces.setdefault(layer, []).append(pieces_of(e))
        elif kind == "CIRCLE":
            c, r = e.dxf.center, e.dxf.radius
            loops.setdefault(layer, []).append(([(c.x + r, c.y), (c.x - r, c.y)], [1.0, 1.0]))
        elif kind == "LWPOLYLINE" and e.closed:
            pts = e.get_points("xyb")
            loops.setdefault(layer, []).append(([(x, y) for x, y, _ in pts], [b for _, _, b in pts]))
        elif kind == "POLYLINE" and e.is_closed:
            vs = list(e.vertices)
            loops.setdefault(layer, []).append(([(v.dxf.location.x, v.dxf.location.y) for v in vs], [v.dxf.bulge for v in vs]))
    for layer, list_ in pieces.items():
        found, left = chain(list_)
        loops.setdefault(layer, []).extend(found)
        stray[layer] = left
    return loops, stray


def exact_area(loops):
    """Even-odd area of a layer's loops (as OpenSCAD fills nested paths)."""
    polys = [polygon(p, b) for p, b in loops]
    total = 0.0
    for i, (p, b) in enumerate(loops):
        depth = sum(1 for j, other in enumerate(polys) if j != i and inside(p[0], other))
        total += (-1) ** depth * abs(loop_area(p, b))
    return total


def stl_volume(path):
    data = open(path, "rb").read()
    if data[:5].lower() == b"solid" and b"facet" in data[:400]:
        tris, current = [], []
        for line in data.decode("ascii", "replace").splitlines():
            words = line.split()
            if words and words[0] == "vertex":
                current.append(tuple(float(w) for w in words[1:4]))
                if len(current) == 3:
                    tris.append(current)
                    current = []
    else:
        (n,) = struct.unpack("<I", data[80:84])
        tris = []
        for k in range(n):
            v = struct.unpack("<12f", data[84 + 50 * k: 84 + 50 * k + 48])
            tris.append([v[3:6], v[6:9], v[9:12]])
    volume = 0.0
    for a, b, c in tris:
        volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
    return volume


def openscad_area(path, layer, work):
    scad = os.path.join(work, "extrude.scad")
    out = os.path.join(work, "extrude.stl")
    if os.path.exists(out):
        os.remove(out)
    with open(scad, "w") as f:
        f.write('linear_extrude(height = %r) import(file = %s, layer = %s, $fa = 0.2, $fs = 0.002);\n' % (HEIGHT, json.dumps(os.path.abspath(path)), json.dumps(layer)))
    run = subprocess.run(["openscad", "-o", out, scad], capture_output=True, text=True, timeout=600)
    warnings = [l for l in run.stderr.splitlines() if "WARNING" in l or "ERROR" in l]
    if run.returncode != 0 or not os.path.exists(out):
        return None, warnings or ["openscad exited %d" % run.returncode]
    return stl_volume(out) / HEIGHT, warnings


def check_file(path, work):
    results = []
    try:
        doc, _ = recover.readfile(path)
    except (IOError, ezdxf.DXFStructureError) as e:
        return [(path, ["cannot read: %s" % e])]
    loops, stray = layer_loops(doc)
    layers = [l for l in CUTTING_LAYERS if loops.get(l) or stray.get(l)]
    if not layers:
        return [(path, ["no closed contour on a cutting layer %s" % (CUTTING_LAYERS,)])]
    for layer in layers:
        problems = []
        if stray.get(layer):
            problems.append("%d LINE/ARC entities on %s in no closed contour" % (stray[layer], layer))
        exact = exact_area(loops.get(layer, []))
        started = time.time()
        got, warnings = openscad_area(path, layer, work)
        problems += ["openscad: %s" % w for w in warnings]
        if got is None:
            problems.append("openscad produced no shape")
        elif abs(got - exact) > RELATIVE_TOLERANCE * abs(exact):
            problems.append("OpenSCAD area %.6f mm^2, exact %.6f mm^2 (%.3g relative)" % (got, exact, (got - exact) / exact))
        label = "%s [%s] exact %.4f, OpenSCAD %s mm^2, %.1f s" % (path, layer, exact, "-" if got is None else "%.4f" % got, time.time() - started)
        results.append((label, problems))
    return results


def check_root(root, work):
    """Every cutting DXF the build in `root` lists (the suspension layout is
    a drawing, not a cutting file)."""
    for _, _, path in runner.part_files(root, ("dxf", "dxf-r12"), skip_kinds=("suspension-layout",)):
        yield from check_file(path, work)


def main(argv):
    with tempfile.TemporaryDirectory() as work:
        return runner.run(argv, __doc__, lambda root: check_root(root, work), "openscad", "layers")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
