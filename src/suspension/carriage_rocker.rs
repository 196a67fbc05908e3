//! The thesis' closed-form route for its final suspension (section 5.1,
//! eqs 5.1-5.48): the four-bar G-E-C-A solved by Freudenstein's equation in
//! its tan-half-angle form (eqs 5.12-5.23), the spring-damper three-bar
//! (eqs 5.24-5.29), the wheel path (eq 5.30), and the velocity and
//! acceleration equations (eqs 5.35-5.45).
//!
//! Vector names mirror the thesis: R1 = A->C (theta1), R2 = C->E (theta2),
//! R3 = G->E (theta3, the input), R4 = G->A (theta4, ground), R8 = G->F
//! (theta8, ground), R9 = F->E (theta9, length Ls). Angles from +y towards
//! +z, radians.
//!
//! Deviation from the print: eq 5.44 is printed with theta3 + theta9; the
//! second derivative of eqs 5.26/5.27 gives theta3 - theta9 (derived in
//! `docs/design-notes.md`), which is what is used here.

use super::linkage::Linkage;
use crate::geometry::vec2::{distance, sub};

/// The thesis mechanism's link lengths and fixed angles, from hardpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct CarriageRocker {
    /// Point indices of A, B, C, D, E, F, G, H, I in the linkage.
    pub ids: [usize; 9],
    /// r1 = |AC|, r2 = |CE|, r3 = |GE|, r4 = |GA|, mm.
    pub r: [f64; 4],
    /// theta4, angle of G->A, rad.
    pub theta4: f64,
    /// r8 = |GF|, mm, and theta8, rad.
    pub r8: f64,
    /// theta8, angle of G->F, rad.
    pub theta8: f64,
    /// Angle of C->H minus angle of C->E (zero when E lies on C-H, as the
    /// thesis takes it), rad.
    pub arm_bend: f64,
    /// |CH|, mm.
    pub ch: f64,
    /// D - C (constant: A-B-D-C is a parallelogram), mm.
    pub carriage: [f64; 2],
    /// I - H (constant: C-D-I-H is a parallelogram), mm.
    pub knuckle: [f64; 2],
    /// Every hardpoint's offset from H for points fixed in the knuckle.
    pub knuckle_points: Vec<(usize, [f64; 2])>,
    /// Branch signs of eqs 5.17 and 5.23 that reproduce the design pose.
    pub branch: [f64; 2],
}

/// Joint positions and link angles at one theta3.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedPose {
    /// theta1, theta2, theta3, theta9, rad.
    pub theta: [f64; 4],
    /// Spring-damper length Ls, mm (eq 5.28).
    pub spring_length: f64,
    /// Every hardpoint, mm, in linkage order.
    pub points: Vec<[f64; 2]>,
}

/// Rates of one pose (eqs 5.35-5.45).
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedRates {
    /// omega1, omega2, omega9, rad/s.
    pub omega: [f64; 3],
    /// epsilon1, epsilon2, epsilon9, rad/s^2.
    pub epsilon: [f64; 3],
    /// vLs, mm/s, and aLs, mm/s^2.
    pub spring: [f64; 2],
}

fn angle(p: [f64; 2], q: [f64; 2]) -> f64 {
    (q[1] - p[1]).atan2(q[0] - p[0])
}

/// The quadratic of eqs 5.12/5.19 in tan(x/2), solved with the root of
/// sign `sign` (eqs 5.16/5.17, 5.23). The cancellation-free form is used
/// for the root whose numerator would cancel. None without a real root.
fn half_tangent_root(a: f64, b: f64, c: f64, sign: f64) -> Option<f64> {
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    // (-b + sign*root) / (2a) == 2c / (-b - sign*root)
    let numerator = -b + sign * root;
    let t = if numerator.abs() >= (-b - sign * root).abs() || c == 0.0 {
        numerator / (2.0 * a)
    } else {
        2.0 * c / (-b - sign * root)
    };
    Some(2.0 * t.atan())
}

/// Freudenstein's output and coupler angles (eqs 5.13-5.15, 5.20-5.22).
fn four_bar(r: [f64; 4], theta3: f64, theta4: f64, branch: [f64; 2]) -> Option<(f64, f64)> {
    let [r1, r2, r3, r4] = r;
    let base = r4 * theta4.cos() - r3 * theta3.cos();
    let e = 2.0 * (r3 * theta3.sin() - r4 * theta4.sin());
    let k1 = (r2 * r2 - r1 * r1 - r3 * r3 - r4 * r4) / (2.0 * r1)
        + r3 * r4 / r1 * (theta3 - theta4).cos();
    let theta1 = half_tangent_root(base + k1, e, k1 - base, branch[0])?;
    let k2 = (r1 * r1 - r2 * r2 - r3 * r3 - r4 * r4) / (2.0 * r2)
        + r3 * r4 / r2 * (theta3 - theta4).cos();
    let theta2 = half_tangent_root(base + k2, e, k2 - base, branch[1])?;
    Some((theta1, theta2))
}

impl CarriageRocker {
    /// Read the mechanism from a linkage whose hardpoints carry the thesis
    /// names A..I and whose knuckle is `knuckle`. None when a name is missing
    /// or A-B-D-C, C-D-I-H are not parallelograms.
    pub fn new(linkage: &Linkage, knuckle: usize) -> Option<CarriageRocker> {
        let mut ids = [0; 9];
        for (slot, name) in ids
            .iter_mut()
            .zip(["A", "B", "C", "D", "E", "F", "G", "H", "I"])
        {
            *slot = linkage.point(name)?;
        }
        let p = |k: usize| linkage.points[ids[k]].at;
        let [a, b, c, d, e, f, g, h, i] = std::array::from_fn(p);
        // The route needs both parallelograms: A-B-D-C and C-D-I-H.
        let same = |u: [f64; 2], v: [f64; 2]| distance(u, v) < 1e-6;
        if !same(sub(b, a), sub(d, c)) || !same(sub(h, c), sub(i, d)) {
            return None;
        }
        let r = [
            distance(a, c),
            distance(c, e),
            distance(g, e),
            distance(g, a),
        ];
        let theta4 = angle(g, a);
        let mut mech = CarriageRocker {
            ids,
            r,
            theta4,
            r8: distance(g, f),
            theta8: angle(g, f),
            arm_bend: angle(c, h) - angle(c, e),
            ch: distance(c, h),
            carriage: sub(d, c),
            knuckle: sub(i, h),
            knuckle_points: linkage.bodies[knuckle]
                .points
                .iter()
                .map(|&k| (k, sub(linkage.points[k].at, h)))
                .collect(),
            branch: [1.0, 1.0],
        };
        let theta3 = angle(g, e);
        let want = (angle(a, c), angle(c, e));
        let mut best = (f64::INFINITY, [1.0, 1.0]);
        for s1 in [1.0, -1.0] {
            for s2 in [1.0, -1.0] {
                if let Some((t1, t2)) = four_bar(r, theta3, theta4, [s1, s2]) {
                    let err = wrap(t1 - want.0).abs() + wrap(t2 - want.1).abs();
                    if err < best.0 {
                        best = (err, [s1, s2]);
                    }
                }
            }
        }
        mech.branch = best.1;
        Some(mech)
    }

    /// The same mechanism with other link lengths (r1..r4, r8, theta8 and
    /// |CH|, E on C-H): the thesis' printed lengths, for reproducing its
    /// arithmetic.
    pub fn with_lengths(&self, r: [f64; 4], r8: f64, theta8: f64, ch: f64) -> CarriageRocker {
        CarriageRocker {
            r,
            r8,
            theta8,
            ch,
            arm_bend: 0.0,
            ..self.clone()
        }
    }

    /// theta3 at the design pose, rad.
    pub fn design_theta3(&self, linkage: &Linkage) -> f64 {
        angle(
            linkage.points[self.ids[6]].at,
            linkage.points[self.ids[4]].at,
        )
    }

    /// The pose at theta3 (rad); None where the loop cannot close.
    pub fn pose(&self, linkage: &Linkage, theta3: f64) -> Option<ClosedPose> {
        let [r1, r2, r3, _] = self.r;
        let (theta1, theta2) = four_bar(self.r, theta3, self.theta4, self.branch)?;
        let a = linkage.points[self.ids[0]].at;
        let g = linkage.points[self.ids[6]].at;
        let f = linkage.points[self.ids[5]].at;
        // Eq 5.30: E through the carriage link and the arm.
        let c = [a[0] + r1 * theta1.cos(), a[1] + r1 * theta1.sin()];
        let e = [c[0] + r2 * theta2.cos(), c[1] + r2 * theta2.sin()];
        let arm = theta2 + self.arm_bend;
        let h = [c[0] + self.ch * arm.cos(), c[1] + self.ch * arm.sin()];
        let d = [c[0] + self.carriage[0], c[1] + self.carriage[1]];
        let i = [h[0] + self.knuckle[0], h[1] + self.knuckle[1]];
        // Eqs 5.26-5.29: the spring-damper from F to E.
        let spring = [
            r3 * theta3.cos() - self.r8 * self.theta8.cos(),
            r3 * theta3.sin() - self.r8 * self.theta8.sin(),
        ];
        let spring_length = spring[0].hypot(spring[1]);
        let theta9 = spring[1].atan2(spring[0]);
        let mut points: Vec<[f64; 2]> = linkage.points.iter().map(|p| p.at).collect();
        for (k, at) in [
            (0, a),
            (2, c),
            (3, d),
            (4, e),
            (5, f),
            (6, g),
            (7, h),
            (8, i),
        ] {
            points[self.ids[k]] = at;
        }
        for &(k, off) in &self.knuckle_points {
            points[k] = [h[0] + off[0], h[1] + off[1]];
        }
        Some(ClosedPose {
            theta: [theta1, theta2, theta3, theta9],
            spring_length,
            points,
        })
    }

    /// Angular and spring rates for input rate omega3 and acceleration
    /// epsilon3 (eqs 5.35-5.38, 5.42-5.45).
    pub fn rates(&self, pose: &ClosedPose, omega3: f64, epsilon3: f64) -> ClosedRates {
        let [r1, r2, r3, _] = self.r;
        let [t1, t2, t3, t9] = pose.theta;
        let ls = pose.spring_length;
        let w1 = r3 / r1 * (t2 - t3).sin() / (t2 - t1).sin() * omega3;
        let w2 = r3 / r2 * (t1 - t3).sin() / (t1 - t2).sin() * omega3;
        let w9 = r3 * (t3 - t9).cos() / ls * omega3;
        let v_ls = r3 * (t9 - t3).sin() * omega3;
        let e1 = (r1 * w1 * w1 * (t1 - t2).cos() + r2 * w2 * w2
            - r3 * omega3 * omega3 * (t2 - t3).cos())
            / (r1 * (t2 - t1).sin())
            - r3 * (t3 - t2).sin() / (r1 * (t2 - t1).sin()) * epsilon3;
        let e2 = (r1 * w1 * w1 + r2 * w2 * w2 * (t1 - t2).cos()
            - r3 * omega3 * omega3 * (t1 - t3).cos())
            / (r2 * (t1 - t2).sin())
            - r3 * (t3 - t1).sin() / (r2 * (t1 - t2).sin()) * epsilon3;
        let e9 = (r3 * epsilon3 * (t3 - t9).cos()
            - r3 * omega3 * omega3 * (t3 - t9).sin()
            - 2.0 * v_ls * w9)
            / ls;
        let a_ls =
            ls * w9 * w9 - r3 * omega3 * omega3 * (t3 - t9).cos() - r3 * (t3 - t9).sin() * epsilon3;
        ClosedRates {
            omega: [w1, w2, w9],
            epsilon: [e1, e2, e9],
            spring: [v_ls, a_ls],
        }
    }

    /// Wheel-centre velocity and acceleration (eqs 5.40, 5.41, 5.47, 5.48),
    /// valid because the knuckle translates with H.
    pub fn wheel_motion(&self, pose: &ClosedPose, rates: &ClosedRates) -> ([f64; 2], [f64; 2]) {
        let r1 = self.r[0];
        let arm = self.ch;
        let [t1, t2, _, _] = pose.theta;
        let t2h = t2 + self.arm_bend;
        let [w1, w2, _] = rates.omega;
        let [e1, e2, _] = rates.epsilon;
        let v = [
            -r1 * t1.sin() * w1 - arm * t2h.sin() * w2,
            r1 * t1.cos() * w1 + arm * t2h.cos() * w2,
        ];
        let a = [
            -r1 * (t1.cos() * w1 * w1 + t1.sin() * e1)
                - arm * (t2h.cos() * w2 * w2 + t2h.sin() * e2),
            -r1 * (t1.sin() * w1 * w1 - t1.cos() * e1)
                - arm * (t2h.sin() * w2 * w2 - t2h.cos() * e2),
        ];
        (v, a)
    }
}

/// An angle wrapped to (-pi, pi].
pub fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}
