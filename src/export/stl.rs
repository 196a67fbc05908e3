//! Triangle meshes of extruded contours, binary STL (stl_io), and an
//! independent mesh check: every edge shared by exactly two triangles in
//! opposite directions, no degenerate triangle, and the enclosed volume.
//!
//! The prism is meshed directly rather than by tessellating the B-rep:
//! truck-meshalgo 0.4.0 left 1104 unmatched edges on a gear solid (not
//! watertight) and took 1.8 s. Here both caps share one ring of vertices
//! per contour with the side walls, so the mesh is closed by construction;
//! the caps are triangulated by earcut, then flipped to the constrained
//! Delaunay triangulation ([`super::cap_flip`]) so that no needle is left
//! where the contour points allow a better triangle. The file stores
//! single precision: contour points it would make coincident or collinear
//! are dropped first, and a cap it would fold is triangulated on the stored
//! points.

use crate::geometry::arcfit::BulgePolyline;

/// A triangle mesh with shared vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions, mm.
    pub positions: Vec<[f64; 3]>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
}

/// Mesh `outline` (counter-clockwise) with `holes` (clockwise) extruded
/// along +z by `thickness`; arcs sampled with chord sagitta `sagitta`.
pub fn prism(
    outline: &BulgePolyline,
    holes: &[&BulgePolyline],
    thickness: f64,
    sagitta: f64,
) -> Mesh {
    let mut rings: Vec<Vec<[f64; 2]>> = vec![single_precision_ring(outline.sample_closed(sagitta))];
    rings.extend(
        holes
            .iter()
            .map(|h| single_precision_ring(h.sample_closed(sagitta))),
    );
    let flat: Vec<[f64; 2]> = rings.iter().flatten().copied().collect();
    let mut hole_starts = Vec::new();
    let mut at = rings[0].len();
    for ring in &rings[1..] {
        hole_starts.push(at as u32);
        at += ring.len();
    }
    let n = flat.len();
    let mut positions: Vec<[f64; 3]> = flat.iter().map(|p| [p[0], p[1], 0.0]).collect();
    positions.extend(flat.iter().map(|p| [p[0], p[1], thickness]));
    // A cap triangle that single precision turns clockwise or flat is
    // triangulated again on the points as stored.
    let grid: Vec<[f64; 2]> = flat.iter().map(|&p| stored(p)).collect();
    let mut caps = cap_triangles(&flat, &hole_starts);
    if caps
        .iter()
        .any(|t| super::cap_flip::orient(grid[t[0]], grid[t[1]], grid[t[2]]) <= 0.0)
    {
        caps = cap_triangles(&grid, &hole_starts);
    }
    let mut triangles = Vec::with_capacity(2 * caps.len() + 2 * n);
    for [a, b, c] in caps {
        // Bottom faces -z, top faces +z.
        triangles.push([a, c, b]);
        triangles.push([a + n, b + n, c + n]);
    }
    let mut start = 0;
    for ring in &rings {
        let m = ring.len();
        for k in 0..m {
            let (i, j) = (start + k, start + (k + 1) % m);
            // Rings run counter-clockwise round material (holes clockwise),
            // so (i, j, j') faces outward.
            triangles.push([i, j, j + n]);
            triangles.push([i, j + n, i + n]);
        }
        start += m;
    }
    Mesh {
        positions,
        triangles,
    }
}

/// The cap of the rings laid end to end in `flat` (holes from
/// `hole_starts`) by earcut, each triangle counter-clockwise, then flipped
/// to the constrained Delaunay triangulation (no needles where the points
/// allow better).
fn cap_triangles(flat: &[[f64; 2]], hole_starts: &[u32]) -> Vec<[usize; 3]> {
    let mut cap: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(flat.iter().copied(), hole_starts, &mut cap);
    let mut caps: Vec<[usize; 3]> = cap
        .chunks(3)
        .map(|t| {
            let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
            if super::cap_flip::orient(flat[a], flat[b], flat[c]) > 0.0 {
                [a, b, c]
            } else {
                [b, a, c]
            }
        })
        .collect();
    let ring_starts: Vec<usize> = std::iter::once(0)
        .chain(hole_starts.iter().map(|&s| s as usize))
        .collect();
    super::cap_flip::delaunay_flips(flat, &ring_starts, &mut caps);
    caps
}

/// Twice the area of a triangle below which the mesh check counts it as
/// degenerate, mm^2.
pub const DEGENERATE_AREA: f64 = 1e-12;

/// The point `p` as the binary STL stores it (single precision).
fn stored(p: [f64; 2]) -> [f64; 2] {
    p.map(|x| f64::from(x as f32))
}

/// `ring` without the points that single precision makes redundant: a
/// point stored equal to the last one kept, or stored on the straight line
/// between the last one kept and the next (between them), so that no cap
/// or wall triangle collapses when the STL rounds its vertices. A dropped
/// point's stored position lies on the chord that replaces it, so the
/// ring moves by no more than the rounding itself.
fn single_precision_ring(ring: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let redundant = |a: [f64; 2], m: [f64; 2], b: [f64; 2]| {
        let [a, m, b] = [a, m, b].map(stored);
        let (u, v) = ([m[0] - a[0], m[1] - a[1]], [b[0] - a[0], b[1] - a[1]]);
        let cross = u[0] * v[1] - u[1] * v[0];
        let along = u[0] * v[0] + u[1] * v[1];
        m == a
            || (cross.abs() < DEGENERATE_AREA && along >= 0.0 && along <= v[0] * v[0] + v[1] * v[1])
    };
    let mut kept: Vec<[f64; 2]> = Vec::with_capacity(ring.len());
    let n = ring.len();
    for (k, &p) in ring.iter().enumerate() {
        match kept.last() {
            Some(&last) if redundant(last, p, ring[(k + 1) % n]) => {}
            _ => kept.push(p),
        }
    }
    // The ring closes: its first point against the last kept and the second.
    while kept.len() > 3 && redundant(kept[kept.len() - 1], kept[0], kept[1]) {
        kept.remove(0);
    }
    kept
}

/// Mesh the solid of revolution of a closed polygon `profile` of (r, z)
/// points (counter-clockwise in the (r, z) plane, r > 0) about the z axis,
/// in `segments` angular steps.
pub fn revolve(profile: &[[f64; 2]], segments: usize) -> Mesh {
    let n = profile.len();
    let mut positions = Vec::with_capacity(n * segments);
    for k in 0..segments {
        let t = 2.0 * std::f64::consts::PI * k as f64 / segments as f64;
        let (s, c) = t.sin_cos();
        positions.extend(profile.iter().map(|p| [p[0] * c, p[0] * s, p[1]]));
    }
    let at = |k: usize, i: usize| (k % segments) * n + (i % n);
    let mut triangles = Vec::with_capacity(2 * n * segments);
    for k in 0..segments {
        for i in 0..n {
            let (a, b, c, d) = (at(k, i), at(k, i + 1), at(k + 1, i + 1), at(k + 1, i));
            // Counter-clockwise profile, turned counter-clockwise about z:
            // (a, d, c) and (a, c, b) face outward.
            triangles.push([a, d, c]);
            triangles.push([a, c, b]);
        }
    }
    Mesh {
        positions,
        triangles,
    }
}

/// (b - a) x (c - a): the triangle's normal, twice its area long.
fn area_normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let (u, v) = (
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
    );
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// Findings of the mesh check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshFindings {
    /// Triangles.
    pub triangles: usize,
    /// Edges not shared by exactly two oppositely oriented triangles.
    pub open_or_bad_edges: usize,
    /// Triangles of zero area.
    pub degenerate: usize,
    /// Enclosed volume, mm^3 (positive when outward-oriented).
    pub volume: f64,
}

impl Mesh {
    /// Check the mesh (see the module comment).
    pub fn check(&self) -> MeshFindings {
        let mut directed: Vec<(usize, usize)> = Vec::with_capacity(3 * self.triangles.len());
        let mut degenerate = 0;
        let mut volume = 0.0;
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i]);
            let n = area_normal(a, b, c);
            if (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() < DEGENERATE_AREA {
                degenerate += 1;
            }
            volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0;
            directed.extend([(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]);
        }
        // Each distinct directed edge with the number of its uses.
        directed.sort_unstable();
        let mut uses: Vec<((usize, usize), usize)> = Vec::with_capacity(directed.len());
        for e in directed {
            match uses.last_mut() {
                Some((last, count)) if *last == e => *count += 1,
                _ => uses.push((e, 1)),
            }
        }
        let count_of = |e: (usize, usize)| {
            uses.binary_search_by(|(x, _)| x.cmp(&e))
                .map_or(0, |i| uses[i].1)
        };
        let open_or_bad_edges = uses
            .iter()
            .filter(|&&((p, q), count)| count != 1 || count_of((q, p)) != 1)
            .count();
        MeshFindings {
            triangles: self.triangles.len(),
            open_or_bad_edges,
            degenerate,
            volume,
        }
    }

    /// Make the triangles' orientation consistent across shared edges
    /// (flipping neighbours as needed, breadth first) and outward (positive
    /// volume): for meshes assembled from surfaces built separately.
    pub fn orient(&mut self) {
        // (undirected edge, triangle) for every triangle's edges, sorted:
        // each edge's triangles in increasing order.
        let mut by_edge: Vec<((usize, usize), usize)> =
            Vec::with_capacity(3 * self.triangles.len());
        for (k, t) in self.triangles.iter().enumerate() {
            for (p, q) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                by_edge.push(((p.min(q), p.max(q)), k));
            }
        }
        by_edge.sort_unstable();
        let sharing = |e: (usize, usize)| {
            let from = by_edge.partition_point(|(x, _)| *x < e);
            let to = by_edge.partition_point(|(x, _)| *x <= e);
            &by_edge[from..to]
        };
        let has = |t: &[usize; 3], p: usize, q: usize| {
            (t[0], t[1]) == (p, q) || (t[1], t[2]) == (p, q) || (t[2], t[0]) == (p, q)
        };
        let mut seen = vec![false; self.triangles.len()];
        for start in 0..self.triangles.len() {
            if seen[start] {
                continue;
            }
            seen[start] = true;
            let mut queue = std::collections::VecDeque::from([start]);
            while let Some(k) = queue.pop_front() {
                let t = self.triangles[k];
                for (p, q) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    for &(_, other) in sharing((p.min(q), p.max(q))) {
                        if seen[other] {
                            continue;
                        }
                        seen[other] = true;
                        if has(&self.triangles[other], p, q) {
                            self.triangles[other].swap(1, 2);
                        }
                        queue.push_back(other);
                    }
                }
            }
        }
        if self.check().volume < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
    }

    /// Binary STL bytes.
    pub fn stl_bytes(&self) -> Vec<u8> {
        let triangles: Vec<stl_io::Triangle> = self
            .triangles
            .iter()
            .map(|t| {
                // The normal of the triangle as stored (single precision
                // vertices), so that a reader computing it finds the same.
                let [a, b, c] = t.map(|i| self.positions[i].map(|x| x as f32));
                let wide = |p: [f32; 3]| p.map(f64::from);
                let n = area_normal(wide(a), wide(b), wide(c));
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-300);
                let f = stl_io::Vector::new;
                stl_io::Triangle {
                    normal: stl_io::Vector::new([
                        (n[0] / len) as f32,
                        (n[1] / len) as f32,
                        (n[2] / len) as f32,
                    ]),
                    vertices: [f(a), f(b), f(c)],
                }
            })
            .collect();
        let mut out = Vec::new();
        // Writing to memory cannot fail.
        let _ = stl_io::write_stl(&mut out, triangles.iter());
        out
    }
}

/// A facet counts as a needle when its height over its longest edge is
/// below this share of that edge.
pub const NEEDLE_RATIO: f64 = 1e-4;

/// Largest difference in any component between a stored unit normal and
/// the one computed from the stored vertices (admesh rewrites normals off
/// by 1e-3).
pub const NORMAL_TOLERANCE: f64 = 1e-4;

/// What a reader finds facet by facet in a binary STL.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FacetAudit {
    /// Facets.
    pub facets: usize,
    /// Facets whose stored normal differs from the one of their vertices
    /// (right-hand rule) by more than [`NORMAL_TOLERANCE`] in a component.
    pub normal_mismatches: usize,
    /// Facets thinner than [`NEEDLE_RATIO`] of their longest edge.
    pub needles: usize,
    /// The smallest height over longest edge of any facet.
    pub thinnest: f64,
}

/// Audit the binary STL `bytes` facet by facet as stored (single
/// precision), independently of how it was made; `None` when the bytes
/// are not a binary STL of the length its header declares.
pub fn audit_facets(bytes: &[u8]) -> Option<FacetAudit> {
    let count = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?) as usize;
    if bytes.len() != 84 + 50 * count {
        return None;
    }
    let mut audit = FacetAudit {
        facets: count,
        normal_mismatches: 0,
        needles: 0,
        thinnest: f64::INFINITY,
    };
    for facet in bytes[84..].chunks_exact(50) {
        let value = |k: usize| {
            let at = 4 * k;
            f64::from(f32::from_le_bytes([
                facet[at],
                facet[at + 1],
                facet[at + 2],
                facet[at + 3],
            ]))
        };
        let stored = [value(0), value(1), value(2)];
        let [a, b, c] = [1, 2, 3].map(|v| [value(3 * v), value(3 * v + 1), value(3 * v + 2)]);
        let n = area_normal(a, b, c);
        let len = |w: [f64; 3]| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let area2 = len(n);
        let edge = |p: [f64; 3], q: [f64; 3]| len([q[0] - p[0], q[1] - p[1], q[2] - p[2]]);
        let longest = edge(a, b).max(edge(b, c)).max(edge(c, a));
        let ratio = area2 / (longest * longest).max(1e-300);
        audit.thinnest = audit.thinnest.min(ratio);
        if ratio < NEEDLE_RATIO {
            audit.needles += 1;
        }
        let unit = n.map(|x| x / area2.max(1e-300));
        if (0..3).any(|i| (unit[i] - stored[i]).abs() > NORMAL_TOLERANCE) {
            audit.normal_mismatches += 1;
        }
    }
    Some(audit)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tube's section: a circle of radius 10 round a hole of radius 8,
    /// the cap ear clipping fans with needles.
    fn tube() -> Mesh {
        let circle = |r: f64| BulgePolyline {
            points: vec![[r, 0.0], [-r, 0.0]],
            bulges: vec![1.0, 1.0],
        };
        let hole = circle(8.0).reversed();
        prism(&circle(10.0), &[&hole], 300.0, 0.001)
    }

    #[test]
    fn stored_normals_are_the_facets_own_and_caps_hold_no_needle() {
        let mut mesh = tube();
        // Far from the origin, where single precision rounds the vertices.
        for p in &mut mesh.positions {
            *p = [p[0] + 1515.3, p[1] + 917.1, p[2] - 81.4];
        }
        let bytes = mesh.stl_bytes();
        let audit = audit_facets(&bytes).unwrap();
        assert_eq!(audit.facets, mesh.triangles.len());
        assert_eq!(
            (audit.normal_mismatches, audit.needles),
            (0, 0),
            "{audit:?}"
        );
        // Ear clipping alone leaves needles in this cap.
        let rings = [10.0, 8.0].map(|r: f64| {
            let m = 2 * (std::f64::consts::PI / (2.0 * (1.0 - 0.001 / r).acos())).ceil() as usize;
            (0..m).map(move |k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / m as f64;
                [r * t.cos(), r * t.sin()]
            })
        });
        let [outer, inner] = rings;
        let outer: Vec<[f64; 2]> = outer.collect();
        let flat: Vec<[f64; 2]> = outer.iter().copied().chain(inner.rev()).collect();
        let mut cap = Vec::new();
        earcut::Earcut::new().earcut(flat.iter().copied(), &[outer.len() as u32], &mut cap);
        let thinnest = cap
            .chunks(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| {
                    let p = flat[t[k] as usize];
                    [p[0], p[1], 0.0]
                });
                let d = |p: [f64; 3], q: [f64; 3]| (q[0] - p[0]).hypot(q[1] - p[1]);
                let longest = d(a, b).max(d(b, c)).max(d(c, a));
                let n = area_normal(a, b, c);
                n[2].abs() / (longest * longest)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(thinnest < NEEDLE_RATIO, "{thinnest}");
    }

    #[test]
    fn a_flipped_facet_and_a_short_file_are_found() {
        let mut bytes = tube().stl_bytes();
        // Swap the second and third vertex of facet 7, normal kept.
        let at = 84 + 50 * 7;
        let (second, third) = (at + 24, at + 36);
        for k in 0..12 {
            bytes.swap(second + k, third + k);
        }
        let audit = audit_facets(&bytes).unwrap();
        assert_eq!(audit.normal_mismatches, 1, "{audit:?}");
        assert!(audit_facets(&bytes[..bytes.len() - 1]).is_none());
    }
}
