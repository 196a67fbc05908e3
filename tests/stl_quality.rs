//! Every STL of the thesis template as a reader sees it: stored normals
//! equal to the facets' own, no needle facet, and the toothed bevels free
//! of self-intersections (parry's triangle-triangle test on the re-read
//! mesh).

use ackerforge::export::stl::audit_facets;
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
