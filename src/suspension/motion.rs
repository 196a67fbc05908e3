//! Velocities and accelerations over time for a road input zr(t) under the
//! tyre (eq 5.62: zr = -400 - 250 cos t), by both routes: the Newton
//! solver's velocity and acceleration equations, and the thesis' closed
//! form (eqs 5.35-5.48). Rates in rad/s, mm/s.

use super::solver::{SolveError, State};
use super::Suspension;
use crate::math::expr::Expr;
use crate::math::jet::variable;

/// Motion of one body at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyMotion {
    /// Angle of the body's first-to-second point, rad.
    pub angle: f64,
    /// Angular velocity, rad/s.
    pub omega: f64,
    /// Angular acceleration, rad/s^2.
    pub epsilon: f64,
    /// Mass-centre velocity, mm/s.
    pub velocity: [f64; 2],
    /// Mass-centre acceleration, mm/s^2.
    pub acceleration: [f64; 2],
}

/// The mechanism at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Instant {
    /// Time, s.
    pub t: f64,
    /// Road height under the tyre, mm.
    pub road: f64,
    /// Every moving body, in linkage order (the ground is skipped).
    pub bodies: Vec<BodyMotion>,
    /// Spring-damper length, rate and acceleration, mm, mm/s, mm/s^2.
    pub spring: Option<[f64; 3]>,
}

/// Road height and its first two time derivatives.
pub fn road(expr: &Expr, t: f64) -> [f64; 3] {
    let j = expr.eval(variable(t));
    [j.re, j.v1, j.v2]
}

/// Solve the instants `times` (s) by the Newton route, each continued from
/// the previous one (the first from the design pose).
pub fn newton_motion(
    s: &Suspension,
    expr: &Expr,
    times: &[f64],
) -> Result<Vec<Instant>, SolveError> {
    let solver = s.solver_road();
    let link = &s.linkage;
    let mut state: State = solver.design_state();
    let mut out = Vec::new();
    for &t in times {
        let [z, zd, zdd] = road(expr, t);
        state = solver.track(&state, z, 2.0)?;
        let q = &state.q;
        let qd = solver.velocity(q, zd).ok_or(SolveError::Toggle { at: z })?;
        let qdd = solver
            .acceleration(q, &qd, zdd)
            .ok_or(SolveError::Toggle { at: z })?;
        let mut bodies = Vec::new();
        for (b, body) in link.bodies.iter().enumerate() {
            let Some(k) = link.slot[b] else { continue };
            let (p0, p1) = (body.points[0], body.points[1]);
            let (a, c) = (solver.point(q, p0), solver.point(q, p1));
            let design = {
                let (a0, c0) = (link.points[p0].at, link.points[p1].at);
                (c0[1] - a0[1])
                    .atan2(c0[0] - a0[0])
                    .rem_euclid(std::f64::consts::TAU)
            };
            let now = (c[1] - a[1]).atan2(c[0] - a[0]);
            let centre = link.local(b, body.centre);
            bodies.push(BodyMotion {
                angle: design + super::carriage_rocker::wrap(now - design),
                omega: qd[3 * k + 2],
                epsilon: qdd[3 * k + 2],
                velocity: solver.velocity_at(q, &qd, b, centre),
                acceleration: solver.acceleration_at(q, &qd, &qdd, b, centre),
            });
        }
        let spring = s.roles.spring.map(|[e, f]| {
            let (pe, pf) = (solver.point(q, e), solver.point(q, f));
            let (ve, ae) = solver.point_motion(q, &qd, &qdd, e);
            let u = [pe[0] - pf[0], pe[1] - pf[1]];
            let l = u[0].hypot(u[1]);
            let ld = (u[0] * ve[0] + u[1] * ve[1]) / l;
            let ldd = (ve[0] * ve[0] + ve[1] * ve[1] + u[0] * ae[0] + u[1] * ae[1] - ld * ld) / l;
            [l, ld, ldd]
        });
        out.push(Instant {
            t,
            road: z,
            bodies,
            spring,
        });
    }
    Ok(out)
}

/// The closed-form instants: theta3(t) from the wheel path, omega3 and
/// epsilon3 from the chain rule on z(theta3), then eqs 5.35-5.45.
/// Returns per instant (theta, omega, epsilon) of theta1, theta2, theta3,
/// theta9 and the spring's [Ls, vLs, aLs]; None without the closed form.
pub fn closed_motion(s: &Suspension, expr: &Expr, times: &[f64]) -> Option<Vec<ClosedInstant>> {
    let mech = s.closed.as_ref()?;
    let link = &s.linkage;
    let (m, n) = (s.roles.wheel_centre, s.roles.contact);
    let height = link.points[m].at[1] - link.points[n].at[1];
    let mut theta3 = s.design_drive_angle();
    let mut out = Vec::new();
    for &t in times {
        let [z, zd, zdd] = road(expr, t);
        theta3 = s.closed_theta_at_z(z + height, theta3)?;
        let pose = mech.pose(link, theta3)?;
        let unit = mech.rates(&pose, 1.0, 0.0);
        let (v, a) = mech.wheel_motion(&pose, &unit);
        let omega3 = zd / v[1];
        let epsilon3 = (zdd - a[1] * omega3 * omega3) / v[1];
        let rates = mech.rates(&pose, omega3, epsilon3);
        let [w1, w2, w9] = rates.omega;
        let [e1, e2, e9] = rates.epsilon;
        let [t1, t2, _, t9] = pose.theta;
        out.push(ClosedInstant {
            t,
            theta: [t1, t2, theta3, t9],
            omega: [w1, w2, omega3, w9],
            epsilon: [e1, e2, epsilon3, e9],
            spring: [pose.spring_length, rates.spring[0], rates.spring[1]],
        });
    }
    Some(out)
}

/// One instant of the closed-form route.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedInstant {
    /// Time, s.
    pub t: f64,
    /// theta1, theta2, theta3, theta9, rad.
    pub theta: [f64; 4],
    /// Their rates, rad/s.
    pub omega: [f64; 4],
    /// Their accelerations, rad/s^2.
    pub epsilon: [f64; 4],
    /// Ls, vLs, aLs: mm, mm/s, mm/s^2.
    pub spring: [f64; 3],
}
