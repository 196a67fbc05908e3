//! General planar loop-closure solver: Newton's method on the pin
//! constraints with their analytic Jacobian, continuation along the driver
//! so the assembly branch of the design pose is kept, and the velocity and
//! acceleration equations (same Jacobian, analytic right-hand sides).
//!
//! State: for each moving body, the position of its reference point and its
//! rotation from the design pose, `[y, z, phi]`.

use super::linkage::{Driver, Linkage};
use crate::geometry::vec2::rotate;
use nalgebra::{DMatrix, DVector};

/// Why a pose could not be solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveError {
    /// Newton did not converge: the loops cannot close at this driver value
    /// (the linkage cannot assemble there).
    NoAssembly {
        /// Driver value where it failed (rad or mm).
        at: f64,
    },
    /// The Jacobian became singular or changed sign: a toggle (dead-centre)
    /// pose lies between the design pose and the target.
    Toggle {
        /// Driver value near the toggle (rad or mm).
        at: f64,
    },
}

/// Convergence tolerance on the constraint residual, mm.
const TOLERANCE: f64 = 1e-11;
/// Newton iterations before giving up.
const MAX_ITERATIONS: usize = 30;

/// A solver for one linkage and one driver.
#[derive(Debug, Clone)]
pub struct Solver<'a> {
    linkage: &'a Linkage,
    driver: Driver,
    /// (point, body a, body b): a pin's two equations.
    pins: Vec<(usize, usize, usize)>,
    /// Local vectors of every (body, point) pair, keyed by body then point.
    local: Vec<Vec<(usize, [f64; 2])>>,
}

/// A solved pose: the state and the driver value it satisfies.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// `[y, z, phi]` per moving body.
    pub q: Vec<f64>,
    /// The driver value.
    pub driver: f64,
    /// Sign of the Jacobian determinant (the assembly branch).
    pub branch: f64,
}

impl<'a> Solver<'a> {
    /// A solver of `linkage` driven by `driver`.
    pub fn new(linkage: &'a Linkage, driver: Driver) -> Self {
        let mut pins = Vec::new();
        for j in &linkage.joints {
            for &b in &j.bodies[1..] {
                pins.push((j.point, j.bodies[0], b));
            }
        }
        let local = (0..linkage.bodies.len())
            .map(|b| {
                linkage.bodies[b]
                    .points
                    .iter()
                    .map(|&p| (p, linkage.local(b, linkage.points[p].at)))
                    .collect()
            })
            .collect();
        Solver {
            linkage,
            driver,
            pins,
            local,
        }
    }

    /// The linkage solved.
    pub fn linkage(&self) -> &Linkage {
        self.linkage
    }

    /// The design pose: every body where the hardpoints put it.
    pub fn design_state(&self) -> State {
        let mut q = vec![0.0; self.linkage.unknowns()];
        for (b, body) in self.linkage.bodies.iter().enumerate() {
            if let Some(s) = self.linkage.slot[b] {
                let r = self.linkage.points[body.points[0]].at;
                q[3 * s] = r[0];
                q[3 * s + 1] = r[1];
            }
        }
        let driver = self.driver_value(&q);
        let branch = self.jacobian(&q).determinant().signum();
        State { q, driver, branch }
    }

    fn s(&self, body: usize, point: usize) -> [f64; 2] {
        self.local[body]
            .iter()
            .find(|(p, _)| *p == point)
            .map(|(_, s)| *s)
            .unwrap_or([0.0, 0.0])
    }

    /// Position of a vector `s` fixed in `body` (from its reference point).
    pub fn at(&self, q: &[f64], body: usize, s: [f64; 2]) -> [f64; 2] {
        match self.linkage.slot[body] {
            None => {
                let r = self.linkage.points[self.linkage.bodies[body].points[0]].at;
                [r[0] + s[0], r[1] + s[1]]
            }
            Some(k) => {
                let v = rotate(s, q[3 * k + 2]);
                [q[3 * k] + v[0], q[3 * k + 1] + v[1]]
            }
        }
    }

    /// Position of a hardpoint.
    pub fn point(&self, q: &[f64], point: usize) -> [f64; 2] {
        let b = self.linkage.owner(point);
        self.at(q, b, self.s(b, point))
    }

    /// Velocity of a vector `s` fixed in `body`.
    pub fn velocity_at(&self, q: &[f64], qd: &[f64], body: usize, s: [f64; 2]) -> [f64; 2] {
        match self.linkage.slot[body] {
            None => [0.0, 0.0],
            Some(k) => {
                let v = rotate(s, q[3 * k + 2]);
                let w = qd[3 * k + 2];
                [qd[3 * k] - w * v[1], qd[3 * k + 1] + w * v[0]]
            }
        }
    }

    /// Acceleration of a vector `s` fixed in `body`.
    pub fn acceleration_at(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        body: usize,
        s: [f64; 2],
    ) -> [f64; 2] {
        match self.linkage.slot[body] {
            None => [0.0, 0.0],
            Some(k) => {
                let v = rotate(s, q[3 * k + 2]);
                let (w, e) = (qd[3 * k + 2], qdd[3 * k + 2]);
                [
                    qdd[3 * k] - e * v[1] - w * w * v[0],
                    qdd[3 * k + 1] + e * v[0] - w * w * v[1],
                ]
            }
        }
    }

    /// Velocity and acceleration of a hardpoint.
    pub fn point_motion(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        point: usize,
    ) -> ([f64; 2], [f64; 2]) {
        let b = self.linkage.owner(point);
        let s = self.s(b, point);
        (
            self.velocity_at(q, qd, b, s),
            self.acceleration_at(q, qd, qdd, b, s),
        )
    }

    fn driver_value(&self, q: &[f64]) -> f64 {
        match self.driver {
            Driver::BodyAngle { body } => self.linkage.slot[body].map_or(0.0, |k| q[3 * k + 2]),
            Driver::PointZ { point } => self.point(q, point)[1],
        }
    }

    fn residual(&self, q: &[f64], target: f64) -> DVector<f64> {
        let n = self.linkage.unknowns();
        let mut r = DVector::zeros(n);
        for (row, &(p, a, b)) in self.pins.iter().enumerate() {
            let pa = self.at(q, a, self.s(a, p));
            let pb = self.at(q, b, self.s(b, p));
            r[2 * row] = pa[0] - pb[0];
            r[2 * row + 1] = pa[1] - pb[1];
        }
        r[n - 1] = self.driver_value(q) - target;
        r
    }

    /// d(position of s in body)/d(state), written into two rows.
    fn point_rows(
        &self,
        jac: &mut DMatrix<f64>,
        row: usize,
        q: &[f64],
        body: usize,
        s: [f64; 2],
        sign: f64,
    ) {
        if let Some(k) = self.linkage.slot[body] {
            let v = rotate(s, q[3 * k + 2]);
            jac[(row, 3 * k)] += sign;
            jac[(row + 1, 3 * k + 1)] += sign;
            jac[(row, 3 * k + 2)] += -sign * v[1];
            jac[(row + 1, 3 * k + 2)] += sign * v[0];
        }
    }

    /// The analytic Jacobian of the constraints.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let n = self.linkage.unknowns();
        let mut jac = DMatrix::zeros(n, n);
        for (row, &(p, a, b)) in self.pins.iter().enumerate() {
            self.point_rows(&mut jac, 2 * row, q, a, self.s(a, p), 1.0);
            self.point_rows(&mut jac, 2 * row, q, b, self.s(b, p), -1.0);
        }
        match self.driver {
            Driver::BodyAngle { body } => {
                if let Some(k) = self.linkage.slot[body] {
                    jac[(n - 1, 3 * k + 2)] = 1.0;
                }
            }
            Driver::PointZ { point } => {
                let b = self.linkage.owner(point);
                if let Some(k) = self.linkage.slot[b] {
                    let v = rotate(self.s(b, point), q[3 * k + 2]);
                    jac[(n - 1, 3 * k + 1)] = 1.0;
                    jac[(n - 1, 3 * k + 2)] = v[0];
                }
            }
        }
        jac
    }

    /// Smallest over largest singular value of the Jacobian with each
    /// rotation column scaled by its body's size (so every column is in
    /// mm): near zero at a toggle (dead-centre) pose.
    pub fn conditioning(&self, q: &[f64]) -> f64 {
        let mut jac = self.jacobian(q);
        for b in 0..self.linkage.bodies.len() {
            let Some(k) = self.linkage.slot[b] else {
                continue;
            };
            let size = self.local[b]
                .iter()
                .map(|(_, s)| s[0].hypot(s[1]))
                .fold(1.0, f64::max);
            jac.column_mut(3 * k + 2).scale_mut(1.0 / size);
        }
        let sv = jac.singular_values();
        let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        if hi > 0.0 {
            lo / hi
        } else {
            0.0
        }
    }

    /// Newton from `guess` to the pose with driver value `target`. The
    /// branch is the determinant sign of the last factorised Jacobian.
    pub fn newton(&self, guess: &[f64], target: f64) -> Result<State, SolveError> {
        let mut q = guess.to_vec();
        let mut branch = None;
        for _ in 0..MAX_ITERATIONS {
            let r = self.residual(&q, target);
            if r.amax() < TOLERANCE {
                let branch = match branch {
                    Some(b) => b,
                    None => self.jacobian(&q).determinant().signum(),
                };
                return Ok(State {
                    q,
                    driver: target,
                    branch,
                });
            }
            let lu = self.jacobian(&q).lu();
            branch = Some(lu.determinant().signum());
            let Some(step) = lu.solve(&r) else {
                return Err(SolveError::Toggle { at: target });
            };
            for (qi, d) in q.iter_mut().zip(step.iter()) {
                *qi -= d;
            }
        }
        Err(SolveError::NoAssembly { at: target })
    }

    /// State rates for a unit driver rate (d state / d driver).
    pub fn tangent(&self, q: &[f64]) -> Option<Vec<f64>> {
        let n = self.linkage.unknowns();
        let mut rhs = DVector::zeros(n);
        rhs[n - 1] = 1.0;
        self.jacobian(q)
            .lu()
            .solve(&rhs)
            .map(|v| v.iter().copied().collect())
    }

    /// Velocities for a driver rate: J qd = (0, ..., rate).
    pub fn velocity(&self, q: &[f64], rate: f64) -> Option<Vec<f64>> {
        self.tangent(q)
            .map(|t| t.into_iter().map(|v| v * rate).collect())
    }

    /// Accelerations for a driver acceleration: J qdd = gamma.
    pub fn acceleration(&self, q: &[f64], qd: &[f64], accel: f64) -> Option<Vec<f64>> {
        let n = self.linkage.unknowns();
        let mut rhs = DVector::zeros(n);
        let centripetal = |body: usize, s: [f64; 2]| -> [f64; 2] {
            match self.linkage.slot[body] {
                None => [0.0, 0.0],
                Some(k) => {
                    let v = rotate(s, q[3 * k + 2]);
                    let w = qd[3 * k + 2];
                    [w * w * v[0], w * w * v[1]]
                }
            }
        };
        for (row, &(p, a, b)) in self.pins.iter().enumerate() {
            let ca = centripetal(a, self.s(a, p));
            let cb = centripetal(b, self.s(b, p));
            rhs[2 * row] = ca[0] - cb[0];
            rhs[2 * row + 1] = ca[1] - cb[1];
        }
        rhs[n - 1] = accel;
        if let Driver::PointZ { point } = self.driver {
            let b = self.linkage.owner(point);
            rhs[n - 1] += centripetal(b, self.s(b, point))[1];
        }
        self.jacobian(q)
            .lu()
            .solve(&rhs)
            .map(|v| v.iter().copied().collect())
    }

    /// March from `from` to the driver value `target` in steps of at most
    /// `max_step`, predicting along the tangent and correcting by Newton;
    /// fails on a toggle (the determinant changes sign or vanishes) or where
    /// the loops cannot close.
    pub fn track(&self, from: &State, target: f64, max_step: f64) -> Result<State, SolveError> {
        let span = target - from.driver;
        let steps = (span.abs() / max_step).ceil().max(1.0) as usize;
        let mut state = from.clone();
        for k in 1..=steps {
            let next = from.driver + span * k as f64 / steps as f64;
            let h = next - state.driver;
            let tangent = self
                .tangent(&state.q)
                .ok_or(SolveError::Toggle { at: state.driver })?;
            let guess: Vec<f64> = state
                .q
                .iter()
                .zip(&tangent)
                .map(|(q, t)| q + t * h)
                .collect();
            let solved = self.newton(&guess, next)?;
            if solved.branch != from.branch || solved.branch == 0.0 {
                return Err(SolveError::Toggle { at: next });
            }
            state = solved;
        }
        Ok(state)
    }
}
