//! The joint/body formulation: each moving body's reference-point position
//! `r` and rotation `R` from the design pose; a point fixed in the body at
//! `s` (its design offset from the reference point) is at `r + R s`.
//! Newton steps are `(dr, dtheta)` per body, `dtheta` a small rotation in
//! the vehicle frame applied as `R <- exp(dtheta) R`, so the Jacobian is
//! analytic: d(r + R s) = dr + dtheta x (R s).

use super::model::{Driver, Joint, Model, ModelError};
use super::{perpendiculars, vec3, Formulation, Pose, SolveError, MAX_ITERATIONS, TOLERANCE};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

/// Smallest over largest singular value below which the design pose counts
/// as singular.
const SINGULAR_CONDITIONING: f64 = 1e-10;

/// A solved (or trial) state of the body formulation.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyState {
    /// Reference-point position of each moving body (state order), mm.
    pub position: Vec<Vector3<f64>>,
    /// Rotation of each moving body from the design pose.
    pub rotation: Vec<Matrix3<f64>>,
    /// The driver value it satisfies.
    pub driver: f64,
    /// Sign of the Jacobian determinant (the assembly branch).
    pub branch: f64,
    /// The state rates per unit driver rate at this state, when Newton
    /// left them (from its last, converged Jacobian).
    pub rates: Option<Vec<f64>>,
}

/// Newton solver of one model and driver by the body formulation.
#[derive(Debug, Clone)]
pub struct BodySolver<'a> {
    model: &'a Model,
    driver: Driver,
    /// State block of each body (None: the ground).
    slot: Vec<Option<usize>>,
    /// Reference point of each body at the design pose (the ground's is the
    /// origin, so its offsets are absolute positions).
    origin: Vec<Vector3<f64>>,
    moving: usize,
}

impl<'a> BodySolver<'a> {
    /// A solver of `model` driven by `driver`; fails when the driver names
    /// no moving body or point, or the design pose is singular.
    pub fn new(model: &'a Model, driver: Driver) -> Result<Self, ModelError> {
        let mut slot = vec![None; model.bodies.len()];
        let mut moving = 0;
        for (b, s) in slot.iter_mut().enumerate() {
            if b != model.ground {
                *s = Some(moving);
                moving += 1;
            }
        }
        let origin = (0..model.bodies.len())
            .map(|b| {
                if b == model.ground {
                    Vector3::zeros()
                } else {
                    vec3(model.points[model.bodies[b].points[0]].at)
                }
            })
            .collect();
        match driver {
            Driver::PointZ { point } => {
                if point >= model.points.len() || model.owner(point) == model.ground {
                    return Err(ModelError::Unsupported {
                        what: "the driver point must be a hardpoint of a moving body".into(),
                    });
                }
            }
            Driver::BodyRotation { body, axis } => {
                if body >= model.bodies.len()
                    || body == model.ground
                    || axis.iter().any(|&p| p >= model.points.len())
                    || model.distance(axis[0], axis[1]) < 1e-9
                {
                    return Err(ModelError::Unsupported {
                        what: "the driver must be a moving body and an axis of two distinct \
                               hardpoints"
                            .into(),
                    });
                }
            }
        }
        let solver = BodySolver {
            model,
            driver,
            slot,
            origin,
            moving,
        };
        if solver.conditioning(&solver.design_state()) < SINGULAR_CONDITIONING {
            return Err(ModelError::SingularDesignPose);
        }
        Ok(solver)
    }

    /// The model solved.
    pub fn model(&self) -> &Model {
        self.model
    }

    /// Number of unknowns (6 per moving body).
    pub fn unknowns(&self) -> usize {
        6 * self.moving
    }

    fn local(&self, body: usize, point: usize) -> Vector3<f64> {
        vec3(self.model.points[point].at) - self.origin[body]
    }

    /// `(r, R)` of a body (the ground: origin, identity).
    fn frame(&self, state: &BodyState, body: usize) -> (Vector3<f64>, Matrix3<f64>) {
        match self.slot[body] {
            None => (Vector3::zeros(), Matrix3::identity()),
            Some(k) => (state.position[k], state.rotation[k]),
        }
    }

    /// Position of a hardpoint as carried by `body`, and its offset `R s`.
    fn carried(
        &self,
        state: &BodyState,
        body: usize,
        point: usize,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (r, rot) = self.frame(state, body);
        let w = rot * self.local(body, point);
        (r + w, w)
    }

    /// Position of a hardpoint (read from its owner body), mm.
    pub fn point(&self, state: &BodyState, point: usize) -> Vector3<f64> {
        self.carried(state, self.model.owner(point), point).0
    }

    /// The design pose.
    pub fn design_state(&self) -> BodyState {
        let mut state = BodyState {
            position: (0..self.model.bodies.len())
                .filter(|&b| b != self.model.ground)
                .map(|b| self.origin[b])
                .collect(),
            rotation: vec![Matrix3::identity(); self.moving],
            driver: 0.0,
            branch: 0.0,
            rates: None,
        };
        state.driver = self.driver_value(&state);
        state.branch = self.jacobian(&state).determinant().signum();
        state
    }

    /// The state moved by `delta` (`[dr, dtheta]` per moving body).
    pub fn displaced(&self, state: &BodyState, delta: &[f64]) -> BodyState {
        let mut next = state.clone();
        next.rates = None;
        for k in 0..self.moving {
            let d = &delta[6 * k..6 * k + 6];
            next.position[k] += Vector3::new(d[0], d[1], d[2]);
            let turn = Rotation3::new(Vector3::new(d[3], d[4], d[5]));
            next.rotation[k] = turn.matrix() * next.rotation[k];
        }
        next
    }

    fn rotation_axis(&self, axis: [usize; 2]) -> (Vector3<f64>, Vector3<f64>) {
        let u =
            (vec3(self.model.points[axis[1]].at) - vec3(self.model.points[axis[0]].at)).normalize();
        perpendiculars(&u)
    }

    fn driver_value(&self, state: &BodyState) -> f64 {
        match self.driver {
            Driver::PointZ { point } => self.point(state, point).z,
            Driver::BodyRotation { body, axis } => {
                let (n1, n2) = self.rotation_axis(axis);
                let w = self.frame(state, body).1 * n1;
                w.dot(&n2).atan2(w.dot(&n1))
            }
        }
    }

    /// Add `sign * g . d(point)` to a row: the point at offset `w = R s`.
    fn add_point(
        &self,
        jac: &mut DMatrix<f64>,
        row: usize,
        body: usize,
        w: &Vector3<f64>,
        g: &Vector3<f64>,
        sign: f64,
    ) {
        if let Some(k) = self.slot[body] {
            let c = w.cross(g);
            for i in 0..3 {
                jac[(row, 6 * k + i)] += sign * g[i];
                jac[(row, 6 * k + 3 + i)] += sign * c[i];
            }
        }
    }

    /// Add `sign * c . dtheta(body)` to a row.
    fn add_turn(
        &self,
        jac: &mut DMatrix<f64>,
        row: usize,
        body: usize,
        c: &Vector3<f64>,
        sign: f64,
    ) {
        if let Some(k) = self.slot[body] {
            for i in 0..3 {
                jac[(row, 6 * k + 3 + i)] += sign * c[i];
            }
        }
    }

    /// Residual and analytic Jacobian at `state` for the driver value
    /// `target`.
    pub fn assemble(&self, state: &BodyState, target: f64) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.unknowns();
        let mut r = DVector::zeros(n);
        let mut jac = DMatrix::zeros(n, n);
        let mut row = 0;
        let unit = [Vector3::x(), Vector3::y(), Vector3::z()];
        for joint in &self.model.joints {
            let [a, b] = joint.bodies();
            match *joint {
                Joint::Revolute { axis, .. } => {
                    self.coincide(state, [a, b], axis[0], row, &mut r, &mut jac, &unit);
                    row += 3;
                    let (n1, n2) = self.rotation_axis(axis);
                    let u = n1.cross(&n2);
                    let ua = self.frame(state, a).1 * u;
                    let rot_b = self.frame(state, b).1;
                    for n in [n1, n2] {
                        let nb = rot_b * n;
                        r[row] = ua.dot(&nb);
                        let c = ua.cross(&nb);
                        self.add_turn(&mut jac, row, a, &c, 1.0);
                        self.add_turn(&mut jac, row, b, &c, -1.0);
                        row += 1;
                    }
                }
                Joint::Spherical { point, .. } => {
                    self.coincide(state, [a, b], point, row, &mut r, &mut jac, &unit);
                    row += 3;
                }
                Joint::PointOnLine {
                    point, direction, ..
                } => {
                    let (n1, n2) = perpendiculars(&vec3(direction).normalize());
                    let (pa, wa) = self.carried(state, a, point);
                    let (pb, wb) = self.carried(state, b, point);
                    let d = pb - pa;
                    let rot_a = self.frame(state, a).1;
                    for n in [n1, n2] {
                        let na = rot_a * n;
                        r[row] = d.dot(&na);
                        self.add_point(&mut jac, row, b, &wb, &na, 1.0);
                        self.add_point(&mut jac, row, a, &wa, &na, -1.0);
                        self.add_turn(&mut jac, row, a, &na.cross(&d), 1.0);
                        row += 1;
                    }
                }
                Joint::Distance { ends, .. } => {
                    let (p0, w0) = self.carried(state, a, ends[0]);
                    let (p1, w1) = self.carried(state, b, ends[1]);
                    let d = p1 - p0;
                    let length = d.norm();
                    let g = d / length;
                    r[row] = length - self.model.distance(ends[0], ends[1]);
                    self.add_point(&mut jac, row, b, &w1, &g, 1.0);
                    self.add_point(&mut jac, row, a, &w0, &g, -1.0);
                    row += 1;
                }
            }
        }
        r[row] = self.driver_value(state) - target;
        match self.driver {
            Driver::PointZ { point } => {
                let owner = self.model.owner(point);
                let (_, w) = self.carried(state, owner, point);
                self.add_point(&mut jac, row, owner, &w, &unit[2], 1.0);
            }
            Driver::BodyRotation { body, axis } => {
                let (n1, n2) = self.rotation_axis(axis);
                let w = self.frame(state, body).1 * n1;
                let (c, s) = (w.dot(&n1), w.dot(&n2));
                let g = (w.cross(&n2) * c - w.cross(&n1) * s) / (c * c + s * s);
                self.add_turn(&mut jac, row, body, &g, 1.0);
            }
        }
        (r, jac)
    }

    /// Three rows: the point as carried by `bodies[0]` minus as carried by
    /// `bodies[1]`.
    #[allow(clippy::too_many_arguments)]
    fn coincide(
        &self,
        state: &BodyState,
        [a, b]: [usize; 2],
        point: usize,
        row: usize,
        r: &mut DVector<f64>,
        jac: &mut DMatrix<f64>,
        unit: &[Vector3<f64>; 3],
    ) {
        let (pa, wa) = self.carried(state, a, point);
        let (pb, wb) = self.carried(state, b, point);
        for (i, e) in unit.iter().enumerate() {
            r[row + i] = pa[i] - pb[i];
            self.add_point(jac, row + i, a, &wa, e, 1.0);
            self.add_point(jac, row + i, b, &wb, e, -1.0);
        }
    }

    /// d(point as carried by `body`)/d(state), 3 x unknowns: the virtual
    /// displacement of the point, so a force F there does the generalised
    /// force `J^T F`.
    pub fn point_jacobian(&self, state: &BodyState, body: usize, point: usize) -> DMatrix<f64> {
        let mut jac = DMatrix::zeros(3, self.unknowns());
        let (_, w) = self.carried(state, body, point);
        for (i, e) in [Vector3::x(), Vector3::y(), Vector3::z()]
            .iter()
            .enumerate()
        {
            self.add_point(&mut jac, i, body, &w, e, 1.0);
        }
        jac
    }

    /// A hardpoint's position as carried by `body`, mm.
    pub fn carried_point(&self, state: &BodyState, body: usize, point: usize) -> Vector3<f64> {
        self.carried(state, body, point).0
    }

    /// The revolute joint's rotation-row directions `ua x nb` (two per
    /// revolute) at `state`: the moment axes the joint carries.
    pub fn revolute_moment_axes(
        &self,
        state: &BodyState,
        joint: usize,
    ) -> Option<[Vector3<f64>; 2]> {
        let Joint::Revolute {
            bodies: [a, b],
            axis,
        } = self.model.joints[joint]
        else {
            return None;
        };
        let (n1, n2) = self.rotation_axis(axis);
        let ua = self.frame(state, a).1 * n1.cross(&n2);
        let rot_b = self.frame(state, b).1;
        Some([ua.cross(&(rot_b * n1)), ua.cross(&(rot_b * n2))])
    }

    /// The point-on-line joint's two line normals at `state` (fixed in
    /// its first body).
    pub fn line_normals(&self, state: &BodyState, joint: usize) -> Option<[Vector3<f64>; 2]> {
        let Joint::PointOnLine {
            bodies: [a, _],
            direction,
            ..
        } = self.model.joints[joint]
        else {
            return None;
        };
        let (n1, n2) = perpendiculars(&vec3(direction).normalize());
        let rot_a = self.frame(state, a).1;
        Some([rot_a * n1, rot_a * n2])
    }

    /// The constraint residual (joint equations, then the driver's).
    pub fn residual(&self, state: &BodyState, target: f64) -> DVector<f64> {
        self.assemble(state, target).0
    }

    /// The analytic Jacobian d(residual)/d(dr, dtheta).
    pub fn jacobian(&self, state: &BodyState) -> DMatrix<f64> {
        self.assemble(state, state.driver).1
    }

    /// Smallest over largest singular value of the Jacobian with each
    /// rotation column scaled by the model's size (every column in mm).
    pub fn conditioning(&self, state: &BodyState) -> f64 {
        let size = self
            .model
            .points
            .iter()
            .map(|p| vec3(p.at).norm())
            .fold(1.0, f64::max);
        let mut jac = self.jacobian(state);
        for k in 0..self.moving {
            for i in 0..3 {
                jac.column_mut(6 * k + 3 + i).scale_mut(1.0 / size);
            }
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

    /// Newton from `guess` to the pose with driver value `target`; the
    /// branch is the determinant sign of the last factorised Jacobian.
    pub fn newton(&self, guess: &BodyState, target: f64) -> Result<BodyState, SolveError> {
        let mut state = guess.clone();
        let mut branch = None;
        for _ in 0..MAX_ITERATIONS {
            let (r, jac) = self.assemble(&state, target);
            if !r.iter().all(|v| v.is_finite()) {
                return Err(SolveError::NoAssembly { at: target });
            }
            if r.amax() < TOLERANCE {
                let lu = jac.lu();
                state.driver = target;
                state.branch = match branch {
                    Some(b) => b,
                    None => lu.determinant().signum(),
                };
                state.rates = Self::rates_from(&lu, self.unknowns());
                return Ok(state);
            }
            let lu = jac.lu();
            branch = Some(lu.determinant().signum());
            let Some(step) = lu.solve(&r) else {
                return Err(SolveError::Toggle { at: target });
            };
            let delta: Vec<f64> = step.iter().map(|v| -v).collect();
            state = self.displaced(&state, &delta);
        }
        Err(SolveError::NoAssembly { at: target })
    }

    /// State rates `[dr, dtheta]` per unit driver rate (Newton's, when it
    /// left them with the state: the same Jacobian, factorised once).
    pub fn tangent(&self, state: &BodyState) -> Option<Vec<f64>> {
        if let Some(rates) = &state.rates {
            return Some(rates.clone());
        }
        Self::rates_from(&self.jacobian(state).lu(), self.unknowns())
    }

    /// The rates from a factorised Jacobian: J t = e_driver.
    fn rates_from(
        lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
        n: usize,
    ) -> Option<Vec<f64>> {
        let mut rhs = DVector::zeros(n);
        rhs[n - 1] = 1.0;
        lu.solve(&rhs).map(|v| v.iter().copied().collect())
    }

    /// Hardpoints and their rates per unit driver from a state's tangent.
    fn pose_with(&self, state: &BodyState, tangent: &[f64]) -> Pose {
        let mut points = Vec::with_capacity(self.model.points.len());
        let mut rates = Vec::with_capacity(self.model.points.len());
        for p in 0..self.model.points.len() {
            let owner = self.model.owner(p);
            let (at, w) = self.carried(state, owner, p);
            let v = match self.slot[owner] {
                None => Vector3::zeros(),
                Some(k) => {
                    let t = &tangent[6 * k..6 * k + 6];
                    Vector3::new(t[0], t[1], t[2]) + Vector3::new(t[3], t[4], t[5]).cross(&w)
                }
            };
            points.push([at.x, at.y, at.z]);
            rates.push([v.x, v.y, v.z]);
        }
        Pose {
            driver: state.driver,
            points,
            rates,
        }
    }
}

impl Formulation for BodySolver<'_> {
    type State = BodyState;

    fn design_state(&self) -> BodyState {
        BodySolver::design_state(self)
    }

    fn driver_of(&self, state: &BodyState) -> f64 {
        state.driver
    }

    fn track(&self, from: &BodyState, target: f64, max_step: f64) -> Result<BodyState, SolveError> {
        let span = target - from.driver;
        let steps = (span.abs() / max_step).ceil().max(1.0) as usize;
        let mut state = from.clone();
        for k in 1..=steps {
            let next = from.driver + span * k as f64 / steps as f64;
            let h = next - state.driver;
            let tangent = self
                .tangent(&state)
                .ok_or(SolveError::Toggle { at: state.driver })?;
            let step: Vec<f64> = tangent.iter().map(|t| t * h).collect();
            let guess = self.displaced(&state, &step);
            let solved = self.newton(&guess, next)?;
            if solved.branch != from.branch || solved.branch == 0.0 {
                return Err(SolveError::Toggle { at: next });
            }
            state = solved;
        }
        Ok(state)
    }

    fn pose(&self, state: &BodyState) -> Option<Pose> {
        let tangent = self.tangent(state)?;
        Some(self.pose_with(state, &tangent))
    }
}
