//! The toothed straight bevel gear as a closed STL mesh: the blank of
//! `bevel::section` with its face cone replaced by spherical-involute teeth
//! (`gears::bevel_teeth`) between the back and front cones.
//!
//! Every flank is a cone through the pitch apex, so each quad between two
//! profile rays (heel to toe) is planar: the mesh is exact across the face
//! and the only approximation is the profile's chords (flank points every
//! 1/47 of the flank, tip and root arcs to 1 um sagitta at the heel). The
//! back and front cones are fanned between the profile and the cones'
//! lower circles, the rest of the blank revolved at the same azimuths. No
//! STEP: the flanks are not surfaces truck can represent exactly, and a
//! faceted STEP would only repeat the STL.

use crate::export::stl::Mesh;
use crate::export::OutputSet;
use crate::gears::bevel::{BevelGear, BevelPair};
use crate::gears::bevel_teeth::{profile, BevelTeethSpec, Direction};
use crate::pipeline::analysis::Check;
use std::f64::consts::PI;

/// Azimuth samples of the blank's surfaces of revolution.
const SEGMENTS: usize = 720;
/// Involute points per flank.
const FLANK_POINTS: usize = 48;

/// Circular thickness of gear `k` on the heel pitch circle, mm: Gleason's
/// balance by the addendum difference, s_gear = p/2 - (ha_pinion -
/// ha_gear) tan(alpha), s_pinion = p - s_gear, with the thickness factor K
/// taken as 0 (an assumption; KHK's chart gives K <= 0.03 m for these
/// ratios).
pub fn thickness(pair: &BevelPair, module: f64, alpha: f64, k: usize) -> f64 {
    let p = PI * module;
    let gear = p / 2.0 - (pair.gears[0].addendum - pair.gears[1].addendum) * alpha.tan();
    if k == 1 {
        gear
    } else {
        p - gear
    }
}

/// Where the ray from the apex (axial position `apex` in the section frame)
/// at polar angle `gamma` meets the cone line through `at` perpendicular to
/// the pitch cone (the back or front cone): (z, r) in the section frame.
fn on_cone(apex: f64, delta: f64, at: [f64; 2], gamma: f64) -> [f64; 2] {
    let t = (at[1] * delta.sin() - (at[0] - apex) * delta.cos()) / (gamma - delta).cos();
    [apex - t * gamma.cos(), t * gamma.sin()]
}

fn point(zr: [f64; 2], azimuth: f64) -> [f64; 3] {
    [zr[1] * azimuth.cos(), zr[1] * azimuth.sin(), zr[0]]
}

/// Triangles between a closed loop of points `a` (azimuths `az`, non
/// decreasing, spanning one turn from az[0]) and a ring `c` of SEGMENTS
/// points starting half a step past az[0], by azimuth order.
fn zipper(a: &[usize], az: &[f64], c: &[usize], out: &mut Vec<[usize; 3]>) {
    let (n, m) = (a.len(), c.len());
    let next_a = |i: usize| {
        if i + 1 < n {
            az[i + 1]
        } else {
            az[0] + 2.0 * PI
        }
    };
    let next_c = |j: usize| az[0] + 2.0 * PI * (j as f64 + 1.5) / m as f64;
    let (mut i, mut j) = (0, 0);
    // The ring's point before the first one closes the fan at the start.
    let mut last_c = c[m - 1];
    while i < n || j < m {
        if j == m || (i < n && next_a(i) <= next_c(j)) {
            out.push([a[i % n], a[(i + 1) % n], last_c]);
            i += 1;
        } else {
            out.push([a[i % n], c[j], last_c]);
            last_c = c[j];
            j += 1;
        }
    }
}

/// The toothed gear `k` of a pair as a closed, outward-oriented mesh, and
/// the two volumes it must lie between (the blank cut at the root cone and
/// the whole blank), mm^3.
pub fn toothed_mesh(
    g: &BevelGear,
    pair: &BevelPair,
    (module, alpha, k): (f64, f64, usize),
) -> Result<(Mesh, f64, f64), String> {
    let section = super::bevel::section(g, pair.face_width, pair.whole_depth, pair.cone_distance);
    let [crown, toe, front, bore_front, bore_back, back_face, back_foot] = [
        section[0], section[1], section[2], section[3], section[4], section[5], section[6],
    ];
    let spec = BevelTeethSpec {
        teeth: g.teeth,
        pitch_angle: g.pitch_angle,
        face_angle: g.face_angle,
        root_angle: g.root_angle,
        pressure_angle: alpha,
        thickness: thickness(pair, module, alpha, k),
        cone_distance: pair.cone_distance,
        flank_points: FLANK_POINTS,
    };
    let loop_dirs: Vec<Direction> = profile(&spec)?;
    let (apex, delta) = (g.apex_to_crown, g.pitch_angle);
    let mut mesh = Mesh {
        positions: Vec::new(),
        triangles: Vec::new(),
    };
    let add = |p: [f64; 3], mesh: &mut Mesh| {
        mesh.positions.push(p);
        mesh.positions.len() - 1
    };
    let az: Vec<f64> = loop_dirs.iter().map(|d| d[1]).collect();
    let back: Vec<usize> = loop_dirs
        .iter()
        .map(|d| add(point(on_cone(apex, delta, crown, d[0]), d[1]), &mut mesh))
        .collect();
    let fore: Vec<usize> = loop_dirs
        .iter()
        .map(|d| add(point(on_cone(apex, delta, toe, d[0]), d[1]), &mut mesh))
        .collect();
    // Rings of the blank's lower section, from the back cone's foot round
    // the back face and bore to the front cone's foot.
    let chain = [back_foot, back_face, bore_back, bore_front, front];
    let rings: Vec<Vec<usize>> = chain
        .iter()
        .map(|zr| {
            (0..SEGMENTS)
                .map(|j| {
                    let phi = az[0] + 2.0 * PI * (j as f64 + 0.5) / SEGMENTS as f64;
                    add(point(*zr, phi), &mut mesh)
                })
                .collect()
        })
        .collect();
    let n = back.len();
    for i in 0..n {
        let j = (i + 1) % n;
        mesh.triangles.push([back[i], back[j], fore[j]]);
        mesh.triangles.push([back[i], fore[j], fore[i]]);
    }
    zipper(&back, &az, &rings[0], &mut mesh.triangles);
    zipper(&fore, &az, &rings[chain.len() - 1], &mut mesh.triangles);
    for w in rings.windows(2) {
        for j in 0..SEGMENTS {
            let l = (j + 1) % SEGMENTS;
            mesh.triangles.push([w[0][j], w[0][l], w[1][l]]);
            mesh.triangles.push([w[0][j], w[1][l], w[1][j]]);
        }
    }
    mesh.orient();
    // Bounds: the blank with its face cone replaced by the root cone, and
    // the whole blank.
    let to_rz = super::bevel::revolution_profile;
    let root_heel = on_cone(apex, delta, crown, g.root_angle);
    let root_toe = on_cone(apex, delta, toe, g.root_angle);
    let lower = to_rz(&[
        root_heel, root_toe, front, bore_front, bore_back, back_face, back_foot,
    ]);
    Ok((
        mesh,
        super::solids::pappus_volume(&lower),
        super::solids::pappus_volume(&to_rz(&section)),
    ))
}

/// Write `stl/<id>.stl` for the toothed gear, re-read it and check it
/// closed, consistently oriented, and with a volume between the root-cut
/// blank's and the blank's; return the path.
pub fn write(
    id: &str,
    mesh: &Mesh,
    (lower, upper): (f64, f64),
    files: &mut OutputSet,
    checks: &mut Vec<Check>,
) -> crate::error::Result<String> {
    let bytes = mesh.stl_bytes();
    let path = format!("stl/{id}.stl");
    let findings = super::solids::reread_stl(&bytes, &path)?.check();
    checks.push(Check::at_most(
        format!("stl-watertight-{id}"),
        format!(
            "{path}: re-read toothed mesh closed and consistently oriented ({} triangles; bad edges + degenerate)",
            findings.triangles
        ),
        (findings.open_or_bad_edges + findings.degenerate) as f64,
        0.0,
        "",
    ));
    // Where the volume falls between the two bounds (0: the root-cut blank,
    // 1: the whole blank); the teeth fill a bit under half the band.
    let share = (findings.volume - lower) / (upper - lower);
    checks.push(Check::at_most(
        format!("stl-volume-{id}"),
        format!(
            "{path}: volume {:.1} mm^3 between the root-cut blank's {lower:.1} and the blank's {upper:.1} (distance outside the band as a share of it)",
            findings.volume
        ),
        (-share).max(share - 1.0).max(0.0),
        0.0,
        "",
    ));
    files.add(&path, bytes);
    Ok(path)
}
