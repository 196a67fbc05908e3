//! Poses over the wheel travel and the figures of each: camber, kingpin,
//! spring length, motion ratio, lateral wheel motion, roll centre.

use super::solver::SolveError;
use super::{Pose, Suspension};

/// The figures of one pose, mm and rad.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    /// Wheel-centre z, mm.
    pub z: f64,
    /// Camber, rad (ISO 8855 sign), of the wheel plane the hardpoints give.
    pub camber: f64,
    /// Camber change from rest, rad (what the thesis' Figs 4.14/4.17 plot).
    pub camber_change: f64,
    /// Kingpin inclination, rad.
    pub kingpin_inclination: Option<f64>,
    /// Kingpin offset at the ground, mm.
    pub kingpin_offset: Option<f64>,
    /// Spring-damper length, mm.
    pub spring_length: Option<f64>,
    /// Motion ratio dLs/dz.
    pub motion_ratio: f64,
    /// Wheel-centre lateral motion from rest, mm, positive outward.
    pub lateral_centre: f64,
    /// Contact-point lateral motion from rest, mm, positive outward (half
    /// the track change of a symmetric axle in heave).
    pub lateral_contact: f64,
    /// Roll-centre height above the ground, mm.
    pub roll_centre_height: f64,
}

/// Figures of a pose against the rest pose.
pub fn figures(s: &Suspension, pose: &Pose, rest: &Pose) -> Figures {
    let (m, n) = (s.roles.wheel_centre, s.roles.contact);
    Figures {
        z: pose.points[m][1],
        camber: s.camber(pose),
        camber_change: s.camber(pose) - s.camber(rest),
        kingpin_inclination: s.kingpin_inclination(pose),
        kingpin_offset: s.kingpin_offset(pose),
        spring_length: s.spring_length(pose),
        motion_ratio: pose.spring_rate,
        lateral_centre: s.outward * (pose.points[m][0] - rest.points[m][0]),
        lateral_contact: s.outward * (pose.points[n][0] - rest.points[n][0]),
        roll_centre_height: s.roll_centre_height(pose),
    }
}

/// Evenly spaced wheel-centre heights over the travel, mm.
pub fn travel_points(travel: [f64; 2], count: usize) -> Vec<f64> {
    (0..count)
        .map(|k| travel[0] + (travel[1] - travel[0]) * k as f64 / (count - 1).max(1) as f64)
        .collect()
}

/// A sweep over the wheel travel.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Poses, in order of z.
    pub poses: Vec<Pose>,
    /// Their figures.
    pub figures: Vec<Figures>,
    /// The rest pose (z = 0).
    pub rest: Pose,
}

/// Sweep `count` poses over `travel` by the Newton route.
pub fn sweep(s: &Suspension, travel: [f64; 2], count: usize) -> Result<Sweep, SolveError> {
    let mut zs = travel_points(travel, count);
    zs.push(0.0);
    let mut poses = s.newton_at_z(&zs)?;
    let rest = poses.pop().ok_or(SolveError::NoAssembly { at: 0.0 })?;
    let figures = poses.iter().map(|p| figures(s, p, &rest)).collect();
    Ok(Sweep {
        poses,
        figures,
        rest,
    })
}

/// Sweep by the closed-form route (the thesis mechanism only): theta3 is
/// found for each z by Newton on eq 5.30, continued from the last pose.
pub fn closed_sweep(s: &Suspension, travel: [f64; 2], count: usize) -> Option<Vec<Figures>> {
    let design_theta = s.design_drive_angle();
    let rest_theta = s.closed_theta_at_z(0.0, design_theta)?;
    let rest = s.closed_at_angle(rest_theta)?;
    let mut theta;
    let zs = travel_points(travel, count);
    let start = zs.partition_point(|&z| z < 0.0);
    let mut out = vec![None; zs.len()];
    for run in [
        (start..zs.len()).collect::<Vec<_>>(),
        (0..start).rev().collect(),
    ] {
        theta = rest_theta;
        for k in run {
            theta = s.closed_theta_at_z(zs[k], theta)?;
            let pose = s.closed_at_angle(theta)?;
            out[k] = Some(figures(s, &pose, &rest));
        }
    }
    out.into_iter().collect()
}

/// Largest outward and inward lateral wheel-centre motion from rest over
/// the poses below and above rest: `(rebound, bound)`, each the largest
/// |lateral| on that side, mm.
pub fn lateral_extent(figures: &[Figures]) -> (f64, f64) {
    let side = |f: &dyn Fn(&&Figures) -> bool| {
        figures
            .iter()
            .filter(f)
            .map(|x| x.lateral_centre.abs())
            .fold(0.0, f64::max)
    };
    (side(&|x| x.z <= 0.0), side(&|x| x.z >= 0.0))
}
