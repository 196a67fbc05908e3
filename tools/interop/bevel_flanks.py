#!/usr/bin/env python3
"""OpenCascade's view of the toothed straight bevels' STEP flanks: every
B-spline face of each `bevel-gear-toothed` part (manifest.json), as
OpenCascade reads it, sampled on a 5 x 61 grid of its parameter range,
against the exact spherical involute computed here from report.json's
pair figures (base cone sin(delta_b) = sin(delta) cos(alpha), the heel
circular thickness of the part): the largest distance must stay within
TOLERANCE_MM; there must be 2 z B-spline faces and at most 8 faces per
tooth plus the body's 6 (heel and toe cones, front face, bore, back face,
rim).

usage: bevel_flanks.py [--expect-failure] OUTPUT_DIR [...]
"""

import json
import math
import os
import sys

import numpy as np

import runner

TOLERANCE_MM = 1e-4
BODY_FACES = 6


def involute(base, psi):
    """Spherical involute of base cone angle `base` at rolls `psi` (array),
    unit vectors (axis +z), shape (n, 3)."""
    sb, cb = math.sin(base), math.cos(base)
    s, c = np.sin(psi), np.cos(psi)
    st, ct = np.sin(psi * sb), np.cos(psi * sb)
    return np.stack([ct * sb * c + st * s, ct * sb * s - st * c, ct * cb], axis=-1)


def roll_at(base, gamma):
    return np.arccos(np.clip(np.cos(gamma) / math.cos(base), -1.0, 1.0)) / math.sin(base)


class Gear:
    def __init__(self, pair, member, thickness):
        g = pair[member]
        self.teeth = g["teeth"]
        delta = math.radians(g["pitch_angle_deg"])
        alpha = math.radians(pair["pressure_angle_deg"])
        re = pair["cone_distance_mm"]
        self.apex = g["apex_to_crown_mm"]
        self.base = math.asin(math.sin(delta) * math.cos(alpha))
        half = thickness / (2.0 * re * math.sin(delta))
        p = involute(self.base, np.array([roll_at(self.base, delta)]))[0]
        self.turn = -half - math.atan2(p[1], p[0])
        root, face = math.radians(g["root_angle_deg"]), math.radians(g["face_angle_deg"])
        self.psi = (float(roll_at(self.base, max(root, self.base))), float(roll_at(self.base, face)))

    def flank(self, psi):
        p = involute(self.base, psi)
        c, s = math.cos(self.turn), math.sin(self.turn)
        return np.stack([c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1], p[..., 2]], axis=-1)

    def distance(self, x):
        """Distance (mm, first order) of the points x (n, 3; section frame:
        axis z towards the apex) from the nearest exact flank."""
        d = np.stack([x[:, 0], x[:, 1], self.apex - x[:, 2]], axis=-1)
        length = np.linalg.norm(d, axis=1)
        p = d / length[:, None]
        pitch = 2 * math.pi / self.teeth
        k = np.round(np.arctan2(p[:, 1], p[:, 0]) / pitch)
        a = -k * pitch
        q = np.stack([np.cos(a) * p[:, 0] - np.sin(a) * p[:, 1], np.sin(a) * p[:, 0] + np.cos(a) * p[:, 1], p[:, 2]], axis=-1)
        q[:, 1] = -np.abs(q[:, 1])
        guess = np.clip(roll_at(self.base, np.maximum(np.arccos(np.clip(q[:, 2], -1, 1)), self.base)), *self.psi)
        reach = 0.05 * (self.psi[1] - self.psi[0])
        lo, hi = np.maximum(guess - reach, self.psi[0]), np.minimum(guess + reach, self.psi[1])
        gap = lambda psi: np.linalg.norm(q - self.flank(psi), axis=1)
        r = (math.sqrt(5) - 1) / 2
        for _ in range(60):
            c, e = hi - r * (hi - lo), lo + r * (hi - lo)
            left = gap(c) < gap(e)
            hi = np.where(left, e, hi)
            lo = np.where(left, lo, c)
        return length * gap(0.5 * (lo + hi))


def faces_of(path):
    from OCP.STEPControl import STEPControl_Reader
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopoDS import TopoDS
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.BRepTools import BRepTools
    from OCP.GeomAbs import GeomAbs_BSplineSurface
    reader = STEPControl_Reader()
    if reader.ReadFile(path) != IFSelect_RetDone:
        return None
    reader.TransferRoots()
    shape = reader.OneShape()
    ex = TopExp_Explorer(shape, TopAbs_FACE)
    total, grids = 0, []
    while ex.More():
        face = TopoDS.Face(ex.Current())
        total += 1
        surface = BRepAdaptor_Surface(face)
        if surface.GetType() == GeomAbs_BSplineSurface:
            u0, u1, v0, v1 = BRepTools.UVBounds_s(face)
            points = []
            for u in np.linspace(u0, u1, 5):
                for v in np.linspace(v0, v1, 61):
                    p = surface.Value(u, v)
                    points.append((p.X(), p.Y(), p.Z()))
            grids.append(np.array(points))
        ex.Next()
    return total, grids


def check_root(root):
    manifest = runner.manifest(root)
    report = json.load(open(os.path.join(root, "report.json")))
    pairs = {p["id"]: p for p in report.get("bevel_pairs", [])}
    for part in manifest.get("parts", []):
        if part.get("kind") != "bevel-gear-toothed":
            continue
        rel = part.get("files", {}).get("step")
        if not rel:
            yield part["id"], ["no STEP file listed"]
            continue
        pair_id, member = part["id"].rsplit("-", 2)[0], part["id"].rsplit("-", 2)[1]
        if pair_id not in pairs or member not in ("pinion", "gear"):
            yield part["id"], ["no bevel pair %r in report.json" % pair_id]
            continue
        gear = Gear(pairs[pair_id], member, part["properties"]["heel_circular_thickness_mm"])
        found = faces_of(os.path.join(root, rel))
        if found is None:
            yield rel, ["OpenCascade cannot read the file"]
            continue
        total, grids = found
        problems = []
        if len(grids) != 2 * gear.teeth:
            problems.append("%d B-spline faces, expected %d (two flanks per tooth)" % (len(grids), 2 * gear.teeth))
        if total > 8 * gear.teeth + BODY_FACES:
            problems.append("%d faces: more than 8 per tooth plus the body's %d" % (total, BODY_FACES))
        worst = max((float(gear.distance(g).max()) for g in grids), default=float("inf"))
        if not worst <= TOLERANCE_MM:
            problems.append("a flank is %.3g mm from the exact spherical involute (tolerance %g mm)" % (worst, TOLERANCE_MM))
        label = "%s: %d faces (%.2f per tooth plus %d), %d flanks within %.2e mm of the spherical involute" % (rel, total, (total - BODY_FACES) / gear.teeth, BODY_FACES, len(grids), worst)
        yield label, problems


def main(argv):
    return runner.run(argv, __doc__, check_root, "bevel_flanks", "files")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
