//! The suspension's analysis: the travel sweep and the drive-angle poses by
//! Newton, the same by the thesis' closed form where the design asks for it
//! (and the largest difference of the two), and the road-input instants.

use super::Check;
use crate::design::{Design, Step, SuspensionDesign};
use crate::error::{Error, Result};
use crate::math::tol;
use crate::suspension::motion::{closed_motion, newton_motion, ClosedInstant, Instant};
use crate::suspension::solver::SolveError;
use crate::suspension::sweep::{self, lateral_extent, Figures, Sweep};
use crate::suspension::{Pose, Suspension};

/// Everything computed for the suspension.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionAnalysis {
    /// The travel sweep (Newton).
    pub sweep: Sweep,
    /// Poses at the design's drive angles (Newton), with their figures.
    pub drive: Vec<(Pose, Figures)>,
    /// Largest joint-position difference between the Newton and the
    /// closed-form routes over the sweep and the drive poses, mm.
    pub route_difference: Option<f64>,
    /// Road-input instants (Newton).
    pub instants: Vec<Instant>,
    /// The same instants by the closed form.
    pub closed_instants: Option<Vec<ClosedInstant>>,
    /// Largest lateral wheel-centre motion from rest: (rebound, bound), mm.
    pub lateral: (f64, f64),
    /// The baseline design's sweep over the same travel, if one is named.
    pub baseline: Option<BaselineAnalysis>,
    /// The linkage in space over the same travel.
    pub spatial: super::spatial::SpatialAnalysis,
    /// Its joint loads for the design's tyre force (None without a spring).
    pub loads: Option<super::spatial::LoadsAnalysis>,
}

/// A baseline suspension swept for comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineAnalysis {
    /// The baseline design's name.
    pub name: String,
    /// Its sweep.
    pub sweep: Sweep,
    /// Its largest lateral wheel-centre motion: (rebound, bound), mm.
    pub lateral: (f64, f64),
}

fn travel_error(design: &Design, e: SolveError, what: &str) -> Error {
    let (kind, at) = match e {
        SolveError::NoAssembly { at } => {
            ("the loops cannot close (the linkage does not assemble)", at)
        }
        SolveError::Toggle { at } => ("the linkage reaches a toggle (dead-centre) pose", at),
    };
    design.error_at(
        &[Step::Key("suspension"), Step::Key("travel_mm")],
        format!("{kind} near {what} {at:.3}"),
        "a travel the mechanism reaches from the design pose without a toggle",
    )
}

fn max_point_difference(a: &Pose, b: &Pose) -> f64 {
    a.points
        .iter()
        .zip(&b.points)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max)
}

/// Analyse the suspension section.
pub fn analyse(
    design: &Design,
    s: &SuspensionDesign,
    checks: &mut Vec<Check>,
) -> Result<SuspensionAnalysis> {
    let m: &Suspension = &s.mechanism;
    let sweep = sweep::sweep(m, s.travel, s.sweep_poses)
        .map_err(|e| travel_error(design, e, "wheel-centre z (mm)"))?;
    let drive_poses = m.newton_at_angle(&s.drive_poses).map_err(|e| {
        let e = match e {
            SolveError::NoAssembly { at } => SolveError::NoAssembly {
                at: (at + m.design_drive_angle()).to_degrees(),
            },
            SolveError::Toggle { at } => SolveError::Toggle {
                at: (at + m.design_drive_angle()).to_degrees(),
            },
        };
        travel_error(design, e, "drive angle (deg)")
    })?;
    let drive: Vec<(Pose, Figures)> = drive_poses
        .into_iter()
        .map(|p| {
            let f = sweep::figures(m, &p, &sweep.rest);
            (p, f)
        })
        .collect();
    let route_difference = m.closed.as_ref().map(|_| {
        let drive_index = m.roles.drive;
        sweep
            .poses
            .iter()
            .chain(drive.iter().map(|(p, _)| p))
            .map(|p| {
                m.closed_at_angle(p.angles[drive_index])
                    .map_or(f64::INFINITY, |c| max_point_difference(p, &c))
            })
            .fold(0.0, f64::max)
    });
    if let Some(d) = route_difference {
        checks.push(Check::at_most(
            "suspension-routes-agree".into(),
            "largest joint-position difference, Newton vs closed form (eqs 5.17, 5.23, 5.30), over the sweep and drive poses".into(),
            d,
            tol::ROUTES_AGREE,
            "mm",
        ));
    }
    checks.push(rates_check(design, m, &sweep)?);
    let (instants, closed_instants) = match &s.excitation {
        None => (Vec::new(), None),
        Some(x) => (
            newton_motion(m, &x.road, &x.times)
                .map_err(|e| travel_error(design, e, "road height (mm)"))?,
            closed_motion(m, &x.road, &x.times),
        ),
    };
    let lateral = lateral_extent(&sweep.figures);
    let baseline = baseline(design, s)?;
    let spatial = super::spatial::analyse(design, s, &sweep, checks)?;
    let loads = super::spatial::analyse_loads(design, s, checks)?;
    Ok(SuspensionAnalysis {
        loads,
        spatial,
        baseline,
        sweep,
        drive,
        route_difference,
        instants,
        closed_instants,
        lateral,
    })
}

/// An independent check of the velocity equations at rest: against
/// central differences of two Newton poses 1 um either side of it.
fn rates_check(design: &Design, m: &Suspension, sweep: &Sweep) -> Result<Check> {
    let h = 1e-3;
    let near = m
        .newton_at_z(&[-h, h])
        .map_err(|e| travel_error(design, e, "wheel-centre z (mm)"))?;
    let rest = &sweep.rest;
    let c = m.roles.wheel_centre;
    let fd_lateral = (near[1].points[c][0] - near[0].points[c][0]) / (2.0 * h);
    let mut fd_error = (fd_lateral - rest.centre_rate[0]).abs();
    if let (Some(l0), Some(l1)) = (m.spring_length(&near[0]), m.spring_length(&near[1])) {
        fd_error = fd_error.max(((l1 - l0) / (2.0 * h) - rest.spring_rate).abs());
    }
    Ok(Check::at_most(
        "suspension-rates-finite-difference".into(),
        "velocity equations at rest against central differences of two Newton poses (dY/dz of the wheel centre, dLs/dz)".into(),
        fd_error,
        tol::NUMERIC_ROUTES_AGREE,
        "mm/mm",
    ))
}

/// The baseline design's sweep over this design's travel, if it names one.
fn baseline(design: &Design, s: &SuspensionDesign) -> Result<Option<BaselineAnalysis>> {
    Ok(match &s.baseline {
        None => None,
        Some(b) => {
            let bs = &b.suspension;
            let sweep = sweep::sweep(&bs.mechanism, s.travel, s.sweep_poses).map_err(|e| {
                let at = match e {
                    SolveError::NoAssembly { at } | SolveError::Toggle { at } => at,
                };
                design.error_at(
                    &[Step::Key("suspension"), Step::Key("baseline")],
                    format!("{}, which cannot reach wheel-centre z = {at:.3} mm of this design's travel", b.file),
                    "a baseline that covers this design's travel",
                )
            })?;
            let lateral = lateral_extent(&sweep.figures);
            Some(BaselineAnalysis {
                name: b.name.clone(),
                sweep,
                lateral,
            })
        }
    })
}

impl SuspensionAnalysis {
    /// Shortest and longest spring-damper length over the travel sweep, mm.
    pub fn spring_range(&self) -> (f64, f64) {
        self.sweep
            .figures
            .iter()
            .filter_map(|f| f.spring_length)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), l| {
                (lo.min(l), hi.max(l))
            })
    }
}

/// The input error of a layout that cannot be built, at the
/// `[suspension.solids]` field to change.
pub fn layout_error(design: &Design, e: &crate::suspension::layout::LayoutError) -> Error {
    use crate::suspension::layout::LayoutError;
    let (key, allowed) = match e {
        LayoutError::TubeTooShort { .. } => (
            "tube_diameter_mm",
            "hardpoints far enough apart, or smaller eyes, for a tube of at least one diameter",
        ),
        LayoutError::TubeOffEye { .. } => {
            ("eye_length_mm", "eyes long enough to carry the tube's end")
        }
        LayoutError::DamperDoesNotFit { .. } => (
            "damper_body_length_mm",
            "a body length inside the range named",
        ),
    };
    design.error_at(
        &[Step::Key("suspension"), Step::Key("solids"), Step::Key(key)],
        e.to_string(),
        allowed,
    )
}
