//! Triangle meshes of extruded contours, binary STL (stl_io), and an
//! independent mesh check: every edge shared by exactly two triangles in
//! opposite directions, no degenerate triangle, and the enclosed volume.
//!
//! The prism is meshed directly rather than by tessellating the B-rep:
//! truck-meshalgo 0.4.0 left 1104 unmatched edges on a gear solid (not
//! watertight) and took 1.8 s. Here both caps share one ring of vertices
//! per contour with the side walls, so the mesh is closed by construction;
//! the caps are triangulated by earcut.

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
    let mut rings: Vec<Vec<[f64; 2]>> = vec![outline.sample_closed(sagitta)];
    rings.extend(holes.iter().map(|h| h.sample_closed(sagitta)));
    let flat: Vec<[f64; 2]> = rings.iter().flatten().copied().collect();
    let mut hole_starts = Vec::new();
    let mut at = rings[0].len();
    for ring in &rings[1..] {
        hole_starts.push(at as u32);
        at += ring.len();
    }
    let mut cap: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(flat.iter().copied(), &hole_starts, &mut cap);
    let n = flat.len();
    let mut positions: Vec<[f64; 3]> = flat.iter().map(|p| [p[0], p[1], 0.0]).collect();
    positions.extend(flat.iter().map(|p| [p[0], p[1], thickness]));
    let mut triangles = Vec::with_capacity(2 * cap.len() / 3 + 2 * n);
    for t in cap.chunks(3) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        // Orient each cap triangle by its own winding: bottom faces -z,
        // top faces +z.
        let (p, q, r) = (flat[a], flat[b], flat[c]);
        let ccw = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0.0;
        let (a, b) = if ccw { (a, b) } else { (b, a) };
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
            if (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() < 1e-12 {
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
                let [a, b, c] = t.map(|i| self.positions[i]);
                let n = area_normal(a, b, c);
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-300);
                let f = |p: [f64; 3]| stl_io::Vector::new([p[0] as f32, p[1] as f32, p[2] as f32]);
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
