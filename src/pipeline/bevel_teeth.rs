//! The toothed straight bevel gear as a closed STL mesh: the blank of
//! `bevel::section` with its face cone replaced by spherical-involute teeth
//! (`gears::bevel_teeth`) between the back and front cones.
//!
//! Every flank is a cone through the pitch apex, so each quad between two
//! profile rays (heel to toe) is planar: the mesh is exact across the face
//! and the only approximation is the profile's chords (48 flank points
//! evenly spaced in roll^1.5, tip and root arcs to 1 um sagitta at the
//! heel). The back and front cones are triangulated between the profile
//! and the cones' lower circles in their projection on the xy plane, the
//! rest of the blank revolved at the same azimuths. The same gear as an
//! exact STEP B-rep: `export::step_bevel`.

use crate::export::step_bevel::{
    flank_deviation, toothed, FlankCurve, ToothedBevel, FLANK_TOLERANCE,
};
use crate::export::step_brep::FaceCounts;
use crate::export::stl::Mesh;
use crate::export::OutputSet;
use crate::gears::bevel::{BevelGear, BevelPair};
use crate::gears::bevel_teeth::{profile, BevelTeethSpec, Direction, Flank};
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

/// Triangles of the cone face between a closed loop of vertices `outline`
/// and a ring `ring` (indices into `positions`): the back and front cones
/// project one to one on the xy plane, so the face is triangulated there,
/// as the region between the two polygons (ear clipping, then Delaunay
/// flips so that no needle is left where the points allow better). Every
/// triangle stays inside the face: none spans a tooth space.
fn cone_face(positions: &[[f64; 3]], outline: &[usize], ring: &[usize]) -> Vec<[usize; 3]> {
    let vertices: Vec<usize> = outline.iter().chain(ring).copied().collect();
    let flat: Vec<[f64; 2]> = vertices
        .iter()
        .map(|&v| [positions[v][0], positions[v][1]])
        .collect();
    let mut cap: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(flat.iter().copied(), &[outline.len() as u32], &mut cap);
    let mut triangles: Vec<[usize; 3]> = cap
        .chunks(3)
        .map(|t| {
            let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
            let (p, q, r) = (flat[a], flat[b], flat[c]);
            if (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0.0 {
                [a, b, c]
            } else {
                [b, a, c]
            }
        })
        .collect();
    crate::export::cap_flip::delaunay_flips(&flat, &[0, outline.len()], &mut triangles);
    triangles
        .into_iter()
        .map(|t| t.map(|k| vertices[k]))
        .collect()
}

impl FlankCurve for Flank {
    fn point(&self, psi: f64) -> [f64; 3] {
        Flank::point(self, psi)
    }

    fn roll_at(&self, gamma: f64) -> f64 {
        Flank::roll_at(self, gamma)
    }

    fn rolls(&self) -> (f64, f64) {
        (self.psi_low, self.psi_tip)
    }

    fn base(&self) -> f64 {
        self.base
    }
}

/// What the teeth of gear `k` of a pair are cut to.
fn teeth_spec(
    g: &BevelGear,
    pair: &BevelPair,
    (module, alpha, k): (f64, f64, usize),
) -> BevelTeethSpec {
    BevelTeethSpec {
        teeth: g.teeth,
        pitch_angle: g.pitch_angle,
        face_angle: g.face_angle,
        root_angle: g.root_angle,
        pressure_angle: alpha,
        thickness: thickness(pair, module, alpha, k),
        cone_distance: pair.cone_distance,
        flank_points: FLANK_POINTS,
    }
}

/// Write `step/<id>.step` for the toothed gear `k` of a pair (the exact
/// B-rep of `export::step_bevel`: the same teeth and blank as the mesh),
/// checked as written: AP214, one named closed solid, and every flank
/// surface re-read from the text within `FLANK_TOLERANCE` of the exact
/// spherical involute; return the path and the face counts.
pub fn write_step(
    id: &str,
    g: &BevelGear,
    pair: &BevelPair,
    (module, alpha, k): (f64, f64, usize),
    files: &mut OutputSet,
    checks: &mut Vec<Check>,
) -> crate::error::Result<(String, FaceCounts)> {
    let spec = teeth_spec(g, pair, (module, alpha, k));
    let section = super::bevel::section(g, pair.face_width, pair.whole_depth, pair.cone_distance);
    let section: [[f64; 2]; 7] = std::array::from_fn(|i| section[i]);
    let flank = Flank::of(&spec);
    let gear = ToothedBevel {
        teeth: g.teeth,
        flank: &flank,
        root_angle: g.root_angle,
        face_angle: g.face_angle,
        pitch_angle: g.pitch_angle,
        apex: g.apex_to_crown,
        section: &section,
    };
    let path = format!("step/{id}.step");
    let io = |e: String| crate::error::Error::io(&path, e);
    let (text, counts) = toothed(id, &gear).map_err(io)?;
    checks.push(super::solids::step_structure(id, &text));
    let (surfaces, deviation) = flank_deviation(&text, &gear).map_err(io)?;
    let flanks = 2 * g.teeth as usize;
    checks.push(Check::at_most(
        format!("step-flanks-{id}"),
        format!(
            "{path}: the {surfaces} B-spline flank surfaces re-read (of {flanks}) against the exact spherical involutes (largest distance, 3 x 24 points per knot span)"
        ),
        if surfaces == flanks { deviation } else { f64::INFINITY },
        FLANK_TOLERANCE,
        "mm",
    ));
    files.add(&path, text.into_bytes());
    Ok((path, counts))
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
    let spec = teeth_spec(g, pair, (module, alpha, k));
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
    let heel_face = cone_face(&mesh.positions, &back, &rings[0]);
    let toe_face = cone_face(&mesh.positions, &fore, &rings[chain.len() - 1]);
    mesh.triangles.extend(heel_face);
    mesh.triangles.extend(toe_face);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::step_bevel::FIT_TARGET;
    use crate::export::step_brep::edges_paired_in;

    /// A gear of `teeth` with its root `below` the base cone or above it,
    /// and its section (the proportions of the blank's).
    fn gear(teeth: u32, below: bool) -> (BevelTeethSpec, [[f64; 2]; 7], f64) {
        let delta = 0.7f64;
        let re = 60.0;
        let m = 2.0 * re * delta.sin() / teeth as f64;
        let spec = BevelTeethSpec {
            teeth,
            pitch_angle: delta,
            face_angle: delta + m / re,
            root_angle: delta - if below { 0.12 } else { 1.188 * m / re },
            pressure_angle: 20f64.to_radians(),
            thickness: PI * m / 2.0,
            cone_distance: re,
            flank_points: 48,
        };
        let apex = re * delta.cos();
        let b = re / 3.0;
        let heel = |t: f64, depth: f64| {
            [
                apex - t * delta.cos() - depth * delta.sin(),
                t * delta.sin() - depth * delta.cos(),
            ]
        };
        let crown = heel(re, -m);
        let toe = heel(re - b, -m * (re - b) / re);
        let front = heel(re - b, 3.0 * m * (re - b) / re);
        let back_foot = heel(re, 3.0 * m);
        let back = back_foot[0] - 5.0;
        let section = [
            crown,
            toe,
            front,
            [front[0], 8.0],
            [back, 8.0],
            [back, back_foot[1]],
            back_foot,
        ];
        (spec, section, apex)
    }

    #[test]
    fn toothed_bevel_is_closed_with_flanks_on_the_spherical_involute() {
        for (teeth, below) in [(40, false), (13, true)] {
            let (spec, section, apex) = gear(teeth, below);
            let flank = Flank::of(&spec);
            let g = ToothedBevel {
                teeth,
                flank: &flank,
                root_angle: spec.root_angle,
                face_angle: spec.face_angle,
                pitch_angle: spec.pitch_angle,
                apex,
                section: &section,
            };
            assert_eq!(below, spec.root_angle < flank.base);
            let (text, counts) = toothed("t", &g).unwrap();
            assert!(edges_paired_in(&text), "{teeth}");
            let per_tooth = if below { 6 } else { 4 };
            assert_eq!(counts.total(), per_tooth * teeth as usize + 6, "{counts:?}");
            assert_eq!(counts.splines, 2 * teeth as usize);
            assert!(counts.spline_deviation <= FIT_TARGET, "{counts:?}");
            let (surfaces, deviation) = flank_deviation(&text, &g).unwrap();
            assert_eq!(surfaces, 2 * teeth as usize);
            assert!(deviation <= FLANK_TOLERANCE, "{deviation:e}");
            // The measure sees a flank control point moved by 1 um.
            let line = text
                .lines()
                .find(|l| l.contains("=B_SPLINE_SURFACE_WITH_KNOTS("))
                .unwrap();
            let target = line
                .split('#')
                .nth(4)
                .unwrap()
                .split([',', ')'])
                .next()
                .unwrap();
            let prefix = format!("#{target}=CARTESIAN_POINT('',(");
            let moved: String = text
                .lines()
                .map(|l| match l.strip_prefix(&prefix) {
                    Some(rest) => {
                        let (x, rest) = rest.split_once(',').unwrap();
                        let (y, rest) = rest.split_once(',').unwrap();
                        let y: f64 = y.parse().unwrap();
                        format!("{prefix}{x},{:?},{rest}\n", y + 1e-3)
                    }
                    None => format!("{l}\n"),
                })
                .collect();
            assert_ne!(moved, text);
            let (_, moved_deviation) = flank_deviation(&moved, &g).unwrap();
            assert!(
                moved_deviation > 2.0 * FLANK_TOLERANCE,
                "{moved_deviation:e}"
            );
            assert_eq!(text, toothed("t", &g).unwrap().0);
        }
    }

    #[test]
    fn a_skipped_flank_search_never_changes_the_largest_distance() {
        let (spec, section, apex) = gear(20, true);
        let flank = Flank::of(&spec);
        let g = ToothedBevel {
            teeth: 20,
            flank: &flank,
            root_angle: spec.root_angle,
            face_angle: spec.face_angle,
            pitch_angle: spec.pitch_angle,
            apex,
            section: &section,
        };
        let speed = g.flank_speed_bound();
        let (lo, hi) = (flank.psi_low, flank.psi_tip);
        for k in 0..=200 {
            let psi = lo + (hi - lo) * f64::from(k) / 200.0;
            let q = flank.point(psi);
            // Off the flank by 1 nm to 10 um in a direction that turns
            // with k, on rays 40-60 mm from the apex, on tooth k % 20.
            let off = 1e-9 * 10f64.powf(f64::from(k % 5)) / 50.0;
            let turn = f64::from(k) * 0.7;
            let dir = [turn.cos(), turn.sin() * 0.6, turn.sin() * 0.8];
            let p = [
                q[0] + off * dir[0],
                q[1] + off * dir[1],
                q[2] + off * dir[2],
            ];
            let length = 40.0 + f64::from(k % 21);
            let tooth = 2.0 * PI * f64::from(k % 20) / 20.0;
            let (s, c) = tooth.sin_cos();
            let x = [
                length * (c * p[0] - s * p[1]),
                length * (s * p[0] + c * p[1]),
                apex - length * p[2],
            ];
            let exact = g.flank_distance(x);
            for worst in [0.0, 0.5, 0.999, 0.999_999, 1.0, 1.000_001, 1.001, 2.0].map(|f| f * exact)
            {
                let over = g.flank_distance_over(x, worst, speed);
                assert_eq!(
                    over,
                    worst.max(exact),
                    "k {k} worst {worst:e} exact {exact:e}"
                );
            }
        }
    }
}
