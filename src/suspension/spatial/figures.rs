//! The figures of a spatial pose. Conventions (ISO 8855, x forward, y
//! left, z up), with `s` = +1 for a wheel on the left (wheel centre at
//! y >= 0 at rest) and -1 on the right, so every sign below holds on both
//! sides:
//!
//! - spin axis `a`: unit vector from the inner spin-axis point to the wheel
//!   centre (outboard);
//! - camber: `atan2(-a_z, |(a_x, a_y)|)`, positive with the wheel top
//!   outboard;
//! - toe: `atan2(a_x, s a_y)`, positive toe-in (the wheel's front towards
//!   the centreline); bump steer is its change over travel;
//! - kingpin axis `d`: lower point -> upper point; caster
//!   `atan2(-d_x, d_z)`, positive with the top rearward; kingpin
//!   inclination `atan2(-s d_y, d_z)`, positive with the top inboard;
//! - scrub radius: `s (y_N - y_G)`, G where the kingpin axis meets the
//!   horizontal plane through the contact point N, positive with N
//!   outboard of G; trail `x_G - x_N`, positive with G ahead of N;
//! - track change: `2 s (y_N - y_N,rest)` (both wheels of a symmetric axle
//!   in heave), positive when the track widens;
//! - roll-centre height, above the contact point: the front-view
//!   instant-centre definition. The contact point N (fixed in the knuckle)
//!   moves in heave with velocity v; the line through N perpendicular to
//!   (v_y, v_z) in the transverse plane passes through the knuckle's
//!   front-view instant centre, and meets the centreline y = 0 at height
//!   `y_N v_y / v_z` (a symmetric axle);
//! - spring length: distance between the spring's two points; motion ratio
//!   dLs/dz per unit wheel-centre z (negative when the spring shortens in
//!   bump).

use super::Pose;

/// What the hardpoints mean.
#[derive(Debug, Clone, PartialEq)]
pub struct Roles {
    /// Wheel centre.
    pub wheel_centre: usize,
    /// A second point on the wheel's spin axis, inboard of the centre.
    pub spin_inner: usize,
    /// Tyre contact point, fixed in the knuckle.
    pub contact: usize,
    /// Kingpin (steering) axis: upper and lower point.
    pub kingpin: Option<[usize; 2]>,
    /// Spring-damper: its two end points.
    pub spring: Option<[usize; 2]>,
}

/// The figures of one pose, mm and rad.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    /// Wheel-centre position, mm.
    pub wheel_centre: [f64; 3],
    /// Camber, rad.
    pub camber: f64,
    /// Toe, rad, positive toe-in.
    pub toe: f64,
    /// Caster, rad.
    pub caster: Option<f64>,
    /// Kingpin inclination, rad.
    pub kingpin_inclination: Option<f64>,
    /// Scrub radius (kingpin offset at the ground), mm.
    pub scrub_radius: Option<f64>,
    /// Caster trail at the ground, mm.
    pub trail: Option<f64>,
    /// Spring length, mm.
    pub spring_length: Option<f64>,
    /// Motion ratio dLs/dz.
    pub motion_ratio: Option<f64>,
    /// Roll-centre height above the contact point, mm.
    pub roll_centre_height: f64,
    /// Camber change from rest, rad.
    pub camber_change: f64,
    /// Toe change from rest (bump steer), rad.
    pub toe_change: f64,
    /// Track change from rest, mm.
    pub track_change: f64,
    /// Wheel-centre lateral motion from rest, mm, positive outboard.
    pub wheel_centre_lateral: f64,
}

fn sub(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
}

fn dot(p: [f64; 3], q: [f64; 3]) -> f64 {
    p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
}

/// +1 when the wheel is on the left (its centre at y >= 0), else -1.
pub fn side(roles: &Roles, rest: &Pose) -> f64 {
    if rest.points[roles.wheel_centre][1] >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Camber and toe of a pose, rad.
fn camber_toe(roles: &Roles, pose: &Pose, s: f64) -> (f64, f64) {
    let a = sub(
        pose.points[roles.wheel_centre],
        pose.points[roles.spin_inner],
    );
    ((-a[2]).atan2(a[0].hypot(a[1])), a[0].atan2(s * a[1]))
}

/// The figures of `pose` against the rest pose `rest`.
pub fn figures(roles: &Roles, pose: &Pose, rest: &Pose) -> Figures {
    let s = side(roles, rest);
    let (m, n) = (pose.points[roles.wheel_centre], pose.points[roles.contact]);
    let (camber, toe) = camber_toe(roles, pose, s);
    let (rest_camber, rest_toe) = camber_toe(roles, rest, s);
    let kingpin = roles.kingpin.map(|[j, k]| {
        let (j, k) = (pose.points[j], pose.points[k]);
        let d = sub(j, k);
        let t = (n[2] - k[2]) / d[2];
        let g = [k[0] + t * d[0], k[1] + t * d[1]];
        (
            (-d[0]).atan2(d[2]),
            (-s * d[1]).atan2(d[2]),
            s * (n[1] - g[1]),
            g[0] - n[0],
        )
    });
    let dz = pose.rates[roles.wheel_centre][2];
    let (spring_length, motion_ratio) = match roles.spring {
        Some([e, f]) => {
            let u = sub(pose.points[e], pose.points[f]);
            let length = dot(u, u).sqrt();
            let rate = dot(u, sub(pose.rates[e], pose.rates[f])) / length / dz;
            (Some(length), Some(rate))
        }
        None => (None, None),
    };
    let v = pose.rates[roles.contact];
    Figures {
        wheel_centre: m,
        camber,
        toe,
        caster: kingpin.map(|k| k.0),
        kingpin_inclination: kingpin.map(|k| k.1),
        scrub_radius: kingpin.map(|k| k.2),
        trail: kingpin.map(|k| k.3),
        spring_length,
        motion_ratio,
        roll_centre_height: n[1] * v[1] / v[2],
        camber_change: camber - rest_camber,
        toe_change: toe - rest_toe,
        track_change: 2.0 * s * (n[1] - rest.points[roles.contact][1]),
        wheel_centre_lateral: s * (m[1] - rest.points[roles.wheel_centre][1]),
    }
}
