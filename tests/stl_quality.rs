//! Every STL of the thesis template as a reader sees it: stored normals
//! equal to the facets' own, no needle facet, and the toothed bevels free
//! of self-intersections (parry's triangle-triangle test on the re-read
//! mesh).

use ackerforge::export::stl::{audit_facets, prism, Mesh};
use ackerforge::geometry::arcfit::BulgePolyline;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::Triangle;

#[path = "common.rs"]
mod common;

/// Pairs of facets that share no vertex and intersect, found by sweeping
/// their bounding boxes along x.
fn crossing_pairs(positions: &[[f64; 3]], triangles: &[[usize; 3]]) -> usize {
    let boxes: Vec<([f64; 3], [f64; 3])> = triangles
        .iter()
        .map(|t| {
            let p = t.map(|i| positions[i]);
            let lo = std::array::from_fn(|k| p[0][k].min(p[1][k]).min(p[2][k]));
            let hi = std::array::from_fn(|k| p[0][k].max(p[1][k]).max(p[2][k]));
            (lo, hi)
        })
        .collect();
    let mut order: Vec<usize> = (0..triangles.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0[0].total_cmp(&boxes[b].0[0]));
    let shape = |t: [usize; 3]| {
        let [a, b, c] = t.map(|i| Vector::new(positions[i][0], positions[i][1], positions[i][2]));
        Triangle::new(a, b, c)
    };
    let mut crossings = 0;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].0[0] > boxes[i].1[0] {
                break;
            }
            let overlap =
                (1..3).all(|d| boxes[j].0[d] <= boxes[i].1[d] && boxes[i].0[d] <= boxes[j].1[d]);
            let (ti, tj) = (triangles[i], triangles[j]);
            if !overlap || ti.iter().any(|v| tj.contains(v)) {
                continue;
            }
            let id = Pose::identity();
            if query::intersection_test(&id, &shape(ti), &id, &shape(tj))
                .unwrap()
                .intersecting
            {
                crossings += 1;
            }
        }
    }
    crossings
}

#[test]
fn every_stl_has_its_own_normals_and_no_needle() {
    let (_, build) = common::thesis_build();
    let mut stls = 0;
    for (path, bytes) in build.files.files() {
        if path.extension().is_some_and(|e| e == "stl") {
            stls += 1;
            let audit = audit_facets(bytes).unwrap();
            assert_eq!(
                (audit.normal_mismatches, audit.needles),
                (0, 0),
                "{}: {audit:?}",
                path.display()
            );
        }
    }
    assert!(stls > 50, "{stls} STL files");
}

#[test]
fn toothed_bevels_do_not_cross_themselves() {
    let (design, build) = common::thesis_build();
    let mut toothed = 0;
    for b in &design.bevels {
        for side in ["pinion", "gear"] {
            let path = format!("stl/{}-{side}-toothed.stl", b.id);
            let bytes = build.files.get(&path).unwrap();
            // Re-read with equal vertices merged.
            let read = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
            let positions: Vec<[f64; 3]> = read
                .vertices
                .iter()
                .map(|v| [v[0], v[1], v[2]].map(f64::from))
                .collect();
            let triangles: Vec<[usize; 3]> = read.faces.iter().map(|f| f.vertices).collect();
            assert_eq!(crossing_pairs(&positions, &triangles), 0, "{path}");
            toothed += 1;
            if toothed == 1 {
                // The check finds a tip vertex pulled most of the way to the
                // mesh's centre, its facets through the tooth below.
                let mut broken = positions.clone();
                let r = |p: [f64; 3]| p[0].hypot(p[1]);
                let far = (0..broken.len())
                    .max_by(|&a, &c| r(broken[a]).total_cmp(&r(broken[c])))
                    .unwrap();
                let centre = positions.iter().fold([0.0; 3], |s, p| {
                    std::array::from_fn(|k| s[k] + p[k] / positions.len() as f64)
                });
                let p = &mut broken[far];
                *p = std::array::from_fn(|k| centre[k] + 0.2 * (p[k] - centre[k]));
                assert!(crossing_pairs(&broken, &triangles) > 0);
            }
        }
    }
    assert_eq!(toothed, 2 * design.bevels.len());
}

/// A 100 mm patch of a part 2000 mm from the origin: one side a polyline
/// through points every 0.15 mm of a circle of radius 2000 mm (a middle
/// point lies 6e-6 mm off its neighbours' chord, below single precision's
/// 1.2e-4 mm spacing there), with pairs of points single precision stores
/// as one, the rest straight, round a bore.
fn far_patch() -> (BulgePolyline, BulgePolyline) {
    let r = 2000.0;
    let step = 0.15 / r;
    let mut points: Vec<[f64; 2]> = (0..=666)
        .flat_map(|k| {
            let t = -0.025 + k as f64 * step;
            let p = [r * t.cos(), r * t.sin()];
            // Its neighbour stored at the same point.
            let twin = p.map(|x| f64::from(x as f32));
            if k % 50 == 25 {
                vec![p, twin]
            } else {
                vec![p]
            }
        })
        .collect();
    let last = *points.last().unwrap();
    points.push([last[0] - 60.0, last[1]]);
    points.push([points[0][0] - 60.0, points[0][1]]);
    let bulges = vec![0.0; points.len()];
    let outline = BulgePolyline { points, bulges };
    let bore = BulgePolyline::circle([1970.0, 0.0], 8.0).reversed();
    (outline, bore)
}

/// The STL as read back (stl_io merges equal vertices) and its check.
fn reread(bytes: &[u8]) -> (Mesh, ackerforge::export::stl::MeshFindings) {
    let read = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
    let mesh = Mesh {
        positions: read
            .vertices
            .iter()
            .map(|v| [v[0], v[1], v[2]].map(f64::from))
            .collect(),
        triangles: read.faces.iter().map(|f| f.vertices).collect(),
    };
    let findings = mesh.check();
    (mesh, findings)
}

#[test]
fn a_part_far_from_the_origin_stays_watertight_in_single_precision() {
    let (outline, bore) = far_patch();
    let thickness = 20.0;
    let mesh = prism(&outline, &[&bore], thickness, 0.001);
    let bytes = mesh.stl_bytes();
    let (read, findings) = reread(&bytes);
    assert_eq!(
        (findings.open_or_bad_edges, findings.degenerate),
        (0, 0),
        "{findings:?}"
    );
    // The volume of the sampled contours (shoelace), before rounding.
    let shoelace = |ring: Vec<[f64; 2]>| {
        let n = ring.len();
        (0..n)
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            / 2.0
    };
    let exact =
        (shoelace(outline.sample_closed(0.001)) + shoelace(bore.sample_closed(0.001))) * thickness;
    assert!(
        ((findings.volume - exact) / exact).abs() < 1e-6,
        "{} against {exact}",
        findings.volume
    );
    // Each cap facet faces its own side as stored: none folded over.
    assert_eq!(folded_cap_facets(&bytes), 0);
    let audit = audit_facets(&bytes).unwrap();
    assert_eq!(
        (audit.normal_mismatches, audit.needles),
        (0, 0),
        "{audit:?}"
    );
    // Every sampled point of the contours lies within the sagitta of the
    // stored contours: the walls' bottom edges.
    let walls: Vec<([f64; 3], [f64; 3])> = read
        .triangles
        .iter()
        .filter(|t| t.iter().any(|&i| read.positions[i][2] == thickness))
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(p, q)| (read.positions[p], read.positions[q]))
        .filter(|(p, q)| p[2] == 0.0 && q[2] == 0.0)
        .collect();
    let off = |p: [f64; 2], (a, b): ([f64; 3], [f64; 3])| {
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
        let f = ((u[0] * v[0] + u[1] * v[1]) / (u[0] * u[0] + u[1] * u[1])).clamp(0.0, 1.0);
        (v[0] - f * u[0]).hypot(v[1] - f * u[1])
    };
    let samples = outline.sample_closed(0.001);
    let bore_samples = bore.sample_closed(0.001);
    assert!(
        walls.len() >= samples.len() / 2,
        "{} wall edges",
        walls.len()
    );
    for p in samples.into_iter().chain(bore_samples) {
        let near = walls
            .iter()
            .map(|&w| off(p, w))
            .fold(f64::INFINITY, f64::min);
        assert!(near < 0.001, "{p:?} is {near} mm off the stored contours");
    }
}

/// Cap facets of the binary STL `bytes` (all three vertices on its lowest
/// or highest z) that face the wrong way as stored: folded over, or flat.
fn folded_cap_facets(bytes: &[u8]) -> usize {
    let facets: Vec<[[f64; 3]; 3]> = bytes[84..]
        .chunks_exact(50)
        .map(|f| {
            let value =
                |k: usize| f64::from(f32::from_le_bytes(f[4 * k..4 * k + 4].try_into().unwrap()));
            [1, 2, 3].map(|v| [value(3 * v), value(3 * v + 1), value(3 * v + 2)])
        })
        .collect();
    let zs = facets.iter().flatten().map(|p| p[2]);
    let (low, high) = zs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), z| {
        (l.min(z), h.max(z))
    });
    facets
        .iter()
        .filter(|[a, b, c]| {
            let nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            let on = |z: f64| [a, b, c].iter().all(|p| p[2] == z);
            (on(low) && nz >= 0.0) || (on(high) && nz <= 0.0)
        })
        .count()
}

#[test]
fn gears_3000_mm_apart_keep_their_caps_unfolded_in_single_precision() {
    // The small vehicle's pair at 3000 mm centre distance, module 2.
    let text = r#"schema_version = 1
name = "small"
description = "small vehicle"

[vehicle]
track_mm = 1200
wheelbase_mm = 1800
front_axle_to_cg_mm = 900
rear_axle_to_cg_mm = 900
tyre_diameter_mm = 560
tyre_width_mm = 180
wheel_travel_mm = 120
min_turning_radius_mm = 2000

[steering]
wheel_lock_deg = 540
modes = ["2ws", "4ws"]

[steering.law]
kind = "mean-linear"

[gearbox]
planetary_ratio = 6.0
bevel_split_ratio = 2.5
kingpin_bevel_ratio = 1.0
rear_transfer_ratio = 1.0

[noncircular]
center_distance_mm = 3000
module_mm = 2
max_pressure_angle_deg = 55
body_radius_mm = 20
bore_diameter_mm = 15
keyway_width_mm = 5
keyway_depth_mm = 2.3

[trapezoid]
arm_length_mm = 200
base_angles_deg = [18, 22]
"#;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cd-3000.toml");
    std::fs::write(&path, text).unwrap();
    let design = ackerforge::design::Design::load(&path).unwrap();
    let build = ackerforge::pipeline::run(&design).unwrap();
    let mut stls = 0;
    for (path, bytes) in build.files.files() {
        if path.extension().is_some_and(|e| e == "stl") {
            stls += 1;
            let (_, findings) = reread(bytes);
            let folded = folded_cap_facets(bytes);
            assert_eq!(
                (findings.open_or_bad_edges, findings.degenerate, folded),
                (0, 0, 0),
                "{}: {findings:?}",
                path.display()
            );
        }
    }
    assert_eq!(stls, 6);
}
