//! Parry shapes of the suspension parts, the wheel and the body keep-outs,
//! each with the extreme points of its convex hull (for motion bounds).
//!
//! Exact where parry is exact: link tubes, eyes, pins and the damper are
//! cylinders; boxes and point hulls are convex. The wheel (tyre and rim,
//! an annulus) is not convex: it is the union of [`WHEEL_SECTORS`] convex
//! sectors that enclose it, so a distance to it is never larger than the
//! true one, and smaller by at most [`wheel_oversize`].

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{
    Compound, ConvexPolyhedron, Cuboid, Cylinder, SharedShape, TriMesh, TriMeshFlags,
};
use std::f64::consts::{PI, TAU};

/// Convex sectors making up the wheel annulus.
pub const WHEEL_SECTORS: usize = 64;
/// Points per end circle of a cylinder's hull samples.
const CIRCLE_POINTS: usize = 24;

/// A solid for distance queries, in its own frame.
#[derive(Clone)]
pub struct Solid {
    /// The parry shape.
    pub shape: SharedShape,
    /// Points whose convex hull contains the solid (local frame).
    pub hull: Vec<Vector>,
    /// A closed triangle mesh: a part whose centre lies inside it is an
    /// interference even when its distance to the surface is positive.
    pub closed_mesh: bool,
}

/// How much the wheel's sectors exceed the annulus, mm: the outer corners
/// at `r_o / cos(pi/n) - r_o` and the inner chords at `r_i (1 - cos(pi/n))`.
pub fn wheel_oversize(outer_radius: f64, inner_radius: f64) -> f64 {
    let c = (PI / WHEEL_SECTORS as f64).cos();
    (outer_radius / c - outer_radius).max(inner_radius * (1.0 - c))
}

/// Points of two circles of radius `r` at y = +-h (the polygon
/// circumscribing each circle, so their hull contains the cylinder).
fn circle_points(r: f64, h: f64, n: usize) -> Vec<Vector> {
    let rc = r / (PI / n as f64).cos();
    let mut out = Vec::with_capacity(2 * n);
    for y in [-h, h] {
        for k in 0..n {
            let a = TAU * k as f64 / n as f64;
            out.push(Vector::new(rc * a.cos(), y, rc * a.sin()));
        }
    }
    out
}

/// A solid cylinder of `radius` and `length` along local y, centred.
pub fn cylinder(radius: f64, length: f64) -> Solid {
    Solid {
        shape: SharedShape::new(Cylinder::new(0.5 * length, radius)),
        hull: circle_points(radius, 0.5 * length, CIRCLE_POINTS),
        closed_mesh: false,
    }
}

/// The wheel: an annulus of radii `inner`..`outer` and `width` along local
/// y, as convex sectors enclosing it.
pub fn wheel(outer: f64, inner: f64, width: f64) -> Option<Solid> {
    let n = WHEEL_SECTORS;
    let ro = outer / (PI / n as f64).cos();
    let h = 0.5 * width;
    let mut pieces = Vec::with_capacity(n);
    for k in 0..n {
        let (a0, a1) = (TAU * k as f64 / n as f64, TAU * (k + 1) as f64 / n as f64);
        let mut pts = Vec::with_capacity(8);
        for y in [-h, h] {
            for (r, a) in [(inner, a0), (inner, a1), (ro, a0), (ro, a1)] {
                pts.push(Vector::new(r * a.cos(), y, r * a.sin()));
            }
        }
        let hull = ConvexPolyhedron::from_convex_hull(&pts)?;
        pieces.push((Pose::identity(), SharedShape::new(hull)));
    }
    Some(Solid {
        shape: SharedShape::new(Compound::new(pieces)),
        hull: circle_points(outer, h, n),
        closed_mesh: false,
    })
}

/// An axis-aligned box of half-extents `half` (centred; place it by pose).
pub fn cuboid(half: [f64; 3]) -> Solid {
    let mut hull = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                hull.push(Vector::new(sx * half[0], sy * half[1], sz * half[2]));
            }
        }
    }
    Solid {
        shape: SharedShape::new(Cuboid::new(Vector::new(half[0], half[1], half[2]))),
        hull,
        closed_mesh: false,
    }
}

/// The convex hull of `points` (None when they span no volume).
pub fn hull(points: &[[f64; 3]]) -> Option<Solid> {
    let pts: Vec<Vector> = points
        .iter()
        .map(|p| Vector::new(p[0], p[1], p[2]))
        .collect();
    let shape = ConvexPolyhedron::from_convex_hull(&pts)?;
    Some(Solid {
        shape: SharedShape::new(shape),
        hull: pts,
        closed_mesh: false,
    })
}

/// A closed triangle mesh (e.g. an imported STL); None when parry rejects it.
pub fn mesh(triangles: &[[[f64; 3]; 3]]) -> Option<Solid> {
    let mut vertices = Vec::with_capacity(3 * triangles.len());
    let mut indices = Vec::with_capacity(triangles.len());
    for t in triangles {
        let base = vertices.len() as u32;
        for p in t {
            vertices.push(Vector::new(p[0], p[1], p[2]));
        }
        indices.push([base, base + 1, base + 2]);
    }
    let hull = vertices.clone();
    let flags = TriMeshFlags::MERGE_DUPLICATE_VERTICES | TriMeshFlags::ORIENTED;
    let shape = TriMesh::with_flags(vertices, indices, flags).ok()?;
    Some(Solid {
        shape: SharedShape::new(shape),
        hull,
        closed_mesh: true,
    })
}

/// Signed gap between two placed solids, mm: the distance when apart, the
/// negative penetration depth when they overlap (0 when parry gives none),
/// and minus the distance when one lies inside a closed mesh.
pub fn gap(a: &Solid, pa: &Pose, b: &Solid, pb: &Pose) -> f64 {
    let d = query::distance(pa, a.shape.as_ref(), pb, b.shape.as_ref())
        .map(|d| d.distance)
        .unwrap_or(0.0);
    if d <= 0.0 {
        return match query::contact(pa, a.shape.as_ref(), pb, b.shape.as_ref(), 0.0) {
            Ok(Some(c)) => c.dist.min(0.0),
            _ => 0.0,
        };
    }
    let inside = |mesh: &Solid, pm: &Pose, p: &Pose| {
        mesh.closed_mesh && {
            let local = pm.inverse_transform_point(p.translation);
            mesh.shape.contains_local_point(local)
        }
    };
    if inside(a, pa, pb) || inside(b, pb, pa) {
        -d
    } else {
        d
    }
}

/// The closest points of two placed solids (world frame), if apart.
pub fn closest_points(a: &Solid, pa: &Pose, b: &Solid, pb: &Pose) -> Option<([f64; 3], [f64; 3])> {
    match query::closest_points(pa, a.shape.as_ref(), pb, b.shape.as_ref(), f64::MAX) {
        Ok(query::ClosestPoints::WithinMargin(p, q)) => Some(([p.x, p.y, p.z], [q.x, q.y, q.z])),
        _ => query::contact(pa, a.shape.as_ref(), pb, b.shape.as_ref(), 0.0)
            .ok()
            .flatten()
            .map(|c| {
                (
                    [c.point1.x, c.point1.y, c.point1.z],
                    [c.point2.x, c.point2.y, c.point2.z],
                )
            }),
    }
}

/// Distance between the world bounding boxes of two placed solids (a lower
/// bound of their gap; 0 when the boxes overlap).
pub fn box_gap(a: &Solid, pa: &Pose, b: &Solid, pb: &Pose) -> f64 {
    let (ba, bb) = (a.shape.compute_aabb(pa), b.shape.compute_aabb(pb));
    let d = (ba.mins - bb.maxs).max(bb.mins - ba.maxs).max(Vector::ZERO);
    d.length()
}
