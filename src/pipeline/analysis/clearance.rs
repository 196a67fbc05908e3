//! The clearance analysis: the quarter's parts and the body keep-outs over
//! the wheel travel x the steer range, every pair searched by branch and
//! bound (`clearance::search`); the parts move with the spatial linkage
//! unless it is the front view mapped to space.

use super::suspension::SuspensionAnalysis;
use super::ModeAnalysis;
use crate::clearance::{self, shapes, KeepOut, PairResult, Quarter, Settings};
use crate::design::{ClearanceDesign, Design, KeepOutShape, Step, SuspensionDesign};
use crate::error::Result;
use crate::suspension::spatial::figures::Roles;
use crate::suspension::spatial::model::Model;
use parry3d_f64::math::{Pose, Rot3, Vector};

/// How fast one part moves (the search's motion bound).
#[derive(Debug, Clone, PartialEq)]
pub struct PartMotion {
    /// Part id.
    pub id: String,
    /// Its group.
    pub group: String,
    /// Turns with the steer.
    pub steered: bool,
    /// mm per mm of wheel travel.
    pub per_mm: f64,
    /// mm per radian of steer.
    pub per_rad: f64,
}

/// Everything the clearance checks found.
#[derive(Debug, Clone)]
pub struct ClearanceAnalysis {
    /// Wheel-centre travel, mm.
    pub travel: [f64; 2],
    /// Steer range, rad.
    pub steer: [f64; 2],
    /// Where the steer range came from.
    pub steer_source: &'static str,
    /// One result per pair.
    pub pairs: Vec<PairResult>,
    /// The parts and their motion bounds.
    pub parts: Vec<PartMotion>,
    /// How much the wheel's convex sectors exceed the annulus, mm.
    pub wheel_oversize: f64,
    /// Search tolerance, mm.
    pub tolerance: f64,
}

impl ClearanceAnalysis {
    /// Part-pair distance queries made.
    pub fn queries(&self) -> usize {
        self.pairs.iter().map(|p| p.queries).sum()
    }
}

/// The steer range of a left wheel over every mode's full lock: +inner in
/// a left turn, -outer in a right turn; a rear wheel (mirrored quarter)
/// has the same form with its own angles.
pub fn lock_range(modes: &[ModeAnalysis]) -> [f64; 2] {
    let mut range = [0.0f64, 0.0f64];
    for m in modes {
        let l = &m.lock;
        for (inner, outer) in [
            (Some(l.front_inner), Some(l.front_outer)),
            (l.rear_inner, l.rear_outer),
        ] {
            if let (Some(i), Some(o)) = (inner, outer) {
                range[0] = range[0].min(-o.abs());
                range[1] = range[1].max(i.abs());
            }
        }
    }
    range
}

fn keep_out(k: &crate::design::KeepOutSpec) -> Option<KeepOut> {
    let v = |p: [f64; 3]| Vector::new(p[0], p[1], p[2]);
    let (solid, pose) = match &k.shape {
        KeepOutShape::Box { min, max } => (
            shapes::cuboid([
                0.5 * (max[0] - min[0]),
                0.5 * (max[1] - min[1]),
                0.5 * (max[2] - min[2]),
            ]),
            Pose::from_translation(0.5 * (v(*min) + v(*max))),
        ),
        KeepOutShape::Cylinder { start, end, radius } => {
            let (a, b) = (v(*start), v(*end));
            (
                shapes::cylinder(*radius, (b - a).length()),
                Pose::from_parts(
                    0.5 * (a + b),
                    Rot3::from_rotation_arc(Vector::Y, (b - a).normalize()),
                ),
            )
        }
        KeepOutShape::Hull(points) => (shapes::hull(points)?, Pose::identity()),
        KeepOutShape::Mesh { triangles, .. } => (shapes::mesh(triangles)?, Pose::identity()),
    };
    Some(KeepOut {
        name: k.name.clone(),
        solid,
        pose,
    })
}

/// Run the clearance checks of a design with `[clearance]`; `progress` is
/// told the cells evaluated so far. A spatial linkage moves its parts by
/// the spatial solver; the front view mapped to space is the planar
/// solver's motion exactly.
pub fn analyse(
    design: &Design,
    c: &ClearanceDesign,
    s: &SuspensionDesign,
    sa: &SuspensionAnalysis,
    modes: &[ModeAnalysis],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Option<ClearanceAnalysis>> {
    let spatial =
        (!super::spatial::is_front_view(s)).then_some((&s.spatial.model, &s.spatial.roles));
    analyse_moving(design, c, (s, sa), modes, spatial, progress)
}

/// [`analyse`] with the parts moved by `spatial` (a spatial model of the
/// linkage and its roles) or, without, by the front view.
pub fn analyse_moving(
    design: &Design,
    c: &ClearanceDesign,
    (s, sa): (&SuspensionDesign, &SuspensionAnalysis),
    modes: &[ModeAnalysis],
    spatial: Option<(&Model, &Roles)>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Option<ClearanceAnalysis>> {
    let Some(solids) = &s.solids else {
        return Ok(None);
    };
    let (steer, steer_source) = match c.steer {
        Some(r) => (r, "clearance.steer_deg"),
        None => (
            lock_range(modes),
            "the steering chain's full lock over every mode",
        ),
    };
    let spring_range = sa.spring_range();
    let keep_outs: Vec<KeepOut> = c.keep_outs.iter().filter_map(keep_out).collect();
    let m = &s.mechanism;
    let quarter = Quarter::new(
        m,
        &solids.sizes,
        spring_range,
        (s.travel, steer),
        keep_outs,
        spatial,
    )
    .map_err(|e| match &e {
        clearance::QuarterError::Layout(l) => super::suspension::layout_error(design, l),
        _ => design.error_at(
            &[Step::Key("clearance")],
            e.to_string(),
            "a suspension whose parts can be laid out and steered over the whole travel",
        ),
    })?;
    let mounts: Vec<String> = match m.roles.spring {
        Some([e, f]) => m
            .linkage
            .bodies
            .iter()
            .filter(|b| b.points.contains(&e) || b.points.contains(&f))
            .map(|b| b.name.clone())
            .collect(),
        None => Vec::new(),
    };
    let spec = &c.spec;
    let required = |category: &str, id: &str| {
        spec.pairs
            .get(id)
            .or_else(|| spec.categories.get(category))
            .copied()
            .unwrap_or(0.0)
    };
    let pairs = clearance::pairs(&quarter, &mounts, &required);
    for id in spec.pairs.keys() {
        if !pairs.iter().any(|p| &p.id == id) {
            let known: Vec<&str> = pairs.iter().map(|p| p.id.as_str()).collect();
            return Err(crate::error::Error::input(
                &spec.source,
                (0, 0),
                "pair_clearance_mm",
                format!("pair {id:?}, which this design does not have"),
                format!("one of {}", known.join(", ")),
            ));
        }
    }
    let settings = Settings {
        tolerance: c.tolerance,
        max_cells: c.max_cells,
    };
    let results = clearance::search(&quarter, &pairs, settings, progress).map_err(|e| {
        design.error_at(
            &[Step::Key("clearance")],
            e.to_string(),
            "a suspension whose parts can be laid out over the whole travel",
        )
    })?;
    Ok(Some(ClearanceAnalysis {
        travel: s.travel,
        steer,
        steer_source,
        pairs: results,
        parts: quarter
            .parts
            .iter()
            .map(|p| PartMotion {
                id: p.id.clone(),
                group: p.group.clone(),
                steered: p.steered,
                per_mm: p.per_mm,
                per_rad: p.per_rad,
            })
            .collect(),
        wheel_oversize: quarter.wheel_oversize(),
        tolerance: c.tolerance,
    }))
}
