//! Suspension kinematics in the front view (thesis chapters 4 and 5): a
//! general planar linkage solved by Newton with continuation, the thesis'
//! closed-form Freudenstein route for its final design, and the pose
//! figures (camber, kingpin, spring length, motion ratio, roll centre).
//! Pure math: no I/O.
//!
//! Frame: the hardpoints' frame (the thesis' -yOz: y lateral, z up, origin
//! at the wheel centre at rest). Wheel travel z is the wheel centre's z.

pub mod carriage_rocker;
pub mod layout;
pub mod linkage;
pub mod motion;
pub mod solver;
pub mod spatial;
pub mod sweep;

use carriage_rocker::{wrap, CarriageRocker};
use linkage::{Driver, Linkage};
use solver::{SolveError, Solver, State};

/// Conditioning (see `Solver::conditioning`) below which a pose counts as
/// a toggle.
pub const TOGGLE_CONDITIONING: f64 = 1e-6;

/// A named angle: the direction of the vector between two hardpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedAngle {
    /// Name (e.g. `theta3`).
    pub name: String,
    /// From this point...
    pub from: usize,
    /// ...to this one.
    pub to: usize,
}

/// What the hardpoints mean.
#[derive(Debug, Clone, PartialEq)]
pub struct Roles {
    /// The body carrying the wheel.
    pub knuckle: usize,
    /// Wheel centre (M in the thesis).
    pub wheel_centre: usize,
    /// Tyre contact point (N).
    pub contact: usize,
    /// Kingpin axis: upper and lower point (J, K).
    pub kingpin: Option<[usize; 2]>,
    /// Spring-damper: end on the mechanism, end on the body (E, F).
    pub spring: Option<[usize; 2]>,
    /// Angles reported per pose.
    pub angles: Vec<NamedAngle>,
    /// Index into `angles` of the angle that drives angle-given poses; both
    /// its points lie on one moving body.
    pub drive: usize,
}

/// A linkage with its roles, ready to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Suspension {
    /// The mechanism.
    pub linkage: Linkage,
    /// Meaning of its points.
    pub roles: Roles,
    /// The moving body the drive angle belongs to.
    pub drive_body: usize,
    /// The thesis' closed-form route, when the mechanism is the thesis'.
    pub closed: Option<CarriageRocker>,
    /// -1 when outward is -y (the thesis' left quarter), +1 otherwise.
    pub outward: f64,
    /// Design-pose value of every named angle, rad.
    pub design_angles: Vec<f64>,
}

/// Why a suspension cannot be set up.
#[derive(Debug, Clone, PartialEq)]
pub enum SetupError {
    /// The drive angle's points are not both on one moving body.
    DriveNotOnBody,
    /// The closed form was asked for but the mechanism is not the thesis'.
    NotThesisMechanism,
    /// The Jacobian is singular at the design pose itself.
    SingularDesignPose,
}

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SetupError::DriveNotOnBody => {
                "the drive angle's two points must both lie on one moving body"
            }
            SetupError::NotThesisMechanism => {
                "the closed-form route needs the thesis' points A..I with A-B-D-C and C-D-I-H \
                 parallelograms"
            }
            SetupError::SingularDesignPose => {
                "the design pose is a toggle (singular) pose of the linkage"
            }
        })
    }
}

/// One solved pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Every hardpoint, mm, in linkage order.
    pub points: Vec<[f64; 2]>,
    /// Named angles, rad, continuous from their design values.
    pub angles: Vec<f64>,
    /// d(wheel centre)/d(wheel-centre z).
    pub centre_rate: [f64; 2],
    /// d(knuckle rotation)/d(wheel-centre z), rad/mm.
    pub knuckle_spin: f64,
    /// d(spring length)/d(wheel-centre z): the motion ratio.
    pub spring_rate: f64,
}

fn perp(v: [f64; 2]) -> [f64; 2] {
    [-v[1], v[0]]
}

fn angle_of(p: [f64; 2], q: [f64; 2]) -> f64 {
    (q[1] - p[1]).atan2(q[0] - p[0])
}

impl Suspension {
    /// Combine a linkage and roles; `closed_form` asks for the thesis route.
    pub fn new(linkage: Linkage, roles: Roles, closed_form: bool) -> Result<Self, SetupError> {
        let drive = &roles.angles[roles.drive];
        let drive_body = (0..linkage.bodies.len())
            .find(|&b| {
                b != linkage.ground
                    && linkage.bodies[b].points.contains(&drive.from)
                    && linkage.bodies[b].points.contains(&drive.to)
            })
            .ok_or(SetupError::DriveNotOnBody)?;
        let closed = if closed_form {
            Some(
                CarriageRocker::new(&linkage, roles.knuckle)
                    .ok_or(SetupError::NotThesisMechanism)?,
            )
        } else {
            None
        };
        let outward = if linkage.points[roles.wheel_centre].at[0] < 0.0 {
            -1.0
        } else {
            1.0
        };
        let design_angles = roles
            .angles
            .iter()
            .map(|a| {
                angle_of(linkage.points[a.from].at, linkage.points[a.to].at)
                    .rem_euclid(std::f64::consts::TAU)
            })
            .collect();
        let s = Suspension {
            linkage,
            roles,
            drive_body,
            closed,
            outward,
            design_angles,
        };
        for solver in [s.solver_z(), s.solver_angle()] {
            let design = solver.design_state();
            if design.branch == 0.0 || solver.conditioning(&design.q) < TOGGLE_CONDITIONING {
                return Err(SetupError::SingularDesignPose);
            }
        }
        Ok(s)
    }

    /// A Newton solver driven by the wheel centre's z.
    pub fn solver_z(&self) -> Solver<'_> {
        Solver::new(
            &self.linkage,
            Driver::PointZ {
                point: self.roles.wheel_centre,
            },
        )
    }

    /// A Newton solver driven by the drive angle.
    pub fn solver_angle(&self) -> Solver<'_> {
        Solver::new(
            &self.linkage,
            Driver::BodyAngle {
                body: self.drive_body,
            },
        )
    }

    /// A Newton solver driven by the contact point's z (road input).
    pub fn solver_road(&self) -> Solver<'_> {
        Solver::new(
            &self.linkage,
            Driver::PointZ {
                point: self.roles.contact,
            },
        )
    }

    /// Wheel-centre z at the design pose, mm.
    pub fn design_z(&self) -> f64 {
        self.linkage.points[self.roles.wheel_centre].at[1]
    }

    /// Design-pose value of the drive angle, rad.
    pub fn design_drive_angle(&self) -> f64 {
        self.design_angles[self.roles.drive]
    }

    fn unwrap_angles(&self, points: &[[f64; 2]]) -> Vec<f64> {
        self.roles
            .angles
            .iter()
            .zip(&self.design_angles)
            .map(|(a, &d)| d + wrap(angle_of(points[a.from], points[a.to]) - d))
            .collect()
    }

    /// The pose figures of a solved Newton state (any driver).
    pub fn pose_of(&self, solver: &Solver<'_>, state: &State) -> Option<Pose> {
        let q = &state.q;
        let tangent = solver.tangent(q)?;
        let points: Vec<[f64; 2]> = (0..self.linkage.points.len())
            .map(|p| solver.point(q, p))
            .collect();
        let (rate_of, _) = solver.point_motion(q, &tangent, &tangent, self.roles.wheel_centre);
        let dz = rate_of[1];
        let centre_rate = [rate_of[0] / dz, 1.0];
        let knuckle_spin =
            self.linkage.slot[self.roles.knuckle].map_or(0.0, |k| tangent[3 * k + 2]) / dz;
        let spring_rate = match self.roles.spring {
            Some([e, f]) => {
                let (ve, _) = solver.point_motion(q, &tangent, &tangent, e);
                let (vf, _) = solver.point_motion(q, &tangent, &tangent, f);
                let u = [points[e][0] - points[f][0], points[e][1] - points[f][1]];
                let l = u[0].hypot(u[1]);
                (u[0] * (ve[0] - vf[0]) + u[1] * (ve[1] - vf[1])) / l / dz
            }
            None => f64::NAN,
        };
        Some(Pose {
            angles: self.unwrap_angles(&points),
            points,
            centre_rate,
            knuckle_spin,
            spring_rate,
        })
    }

    /// Solve poses at wheel-centre heights `zs` (mm) by Newton, marching
    /// from the design pose; each error carries the failing z.
    pub fn newton_at_z(&self, zs: &[f64]) -> Result<Vec<Pose>, SolveError> {
        let solver = self.solver_z();
        self.march(&solver, zs, 2.0)
    }

    /// Solve poses at drive angles `thetas` (rad) by Newton.
    pub fn newton_at_angle(&self, thetas: &[f64]) -> Result<Vec<Pose>, SolveError> {
        let solver = self.solver_angle();
        let d0 = self.design_drive_angle();
        let rotations: Vec<f64> = thetas.iter().map(|t| t - d0).collect();
        self.march(&solver, &rotations, 0.5f64.to_radians())
    }

    fn march(
        &self,
        solver: &Solver<'_>,
        targets: &[f64],
        step: f64,
    ) -> Result<Vec<Pose>, SolveError> {
        let design = solver.design_state();
        let mut order: Vec<usize> = (0..targets.len()).collect();
        order.sort_by(|&a, &b| targets[a].total_cmp(&targets[b]));
        let mut out: Vec<Option<Pose>> = vec![None; targets.len()];
        let (below, above): (Vec<usize>, Vec<usize>) =
            order.iter().partition(|&&k| targets[k] < design.driver);
        for run in [above, below.into_iter().rev().collect()] {
            let mut state = design.clone();
            for k in run {
                state = solver.track(&state, targets[k], step)?;
                out[k] = Some(
                    self.pose_of(solver, &state)
                        .ok_or(SolveError::Toggle { at: targets[k] })?,
                );
            }
        }
        Ok(out.into_iter().flatten().collect())
    }

    /// Camber, rad, positive with the wheel top outward (ISO 8855): the
    /// lean of contact -> centre from vertical (eq 5.34 up to sign).
    pub fn camber(&self, pose: &Pose) -> f64 {
        let m = pose.points[self.roles.wheel_centre];
        let n = pose.points[self.roles.contact];
        (self.outward * (m[0] - n[0])).atan2(m[1] - n[1])
    }

    /// Kingpin inclination, rad, positive with the upper point inboard.
    pub fn kingpin_inclination(&self, pose: &Pose) -> Option<f64> {
        let [j, k] = self.roles.kingpin?;
        let (j, k) = (pose.points[j], pose.points[k]);
        Some((-self.outward * (j[0] - k[0])).atan2(j[1] - k[1]))
    }

    /// Kingpin offset at the ground (scrub radius), mm: from where the
    /// kingpin axis meets the ground line through the contact point to the
    /// contact point, positive when the contact point is outboard.
    pub fn kingpin_offset(&self, pose: &Pose) -> Option<f64> {
        let [j, k] = self.roles.kingpin?;
        let (j, k) = (pose.points[j], pose.points[k]);
        let n = pose.points[self.roles.contact];
        let t = (n[1] - k[1]) / (j[1] - k[1]);
        let ground_y = k[0] + t * (j[0] - k[0]);
        Some(self.outward * (n[0] - ground_y))
    }

    /// Spring-damper length Ls, mm.
    pub fn spring_length(&self, pose: &Pose) -> Option<f64> {
        let [e, f] = self.roles.spring?;
        let (e, f) = (pose.points[e], pose.points[f]);
        Some((e[0] - f[0]).hypot(e[1] - f[1]))
    }

    /// Roll-centre height above the ground for a symmetric axle in heave,
    /// mm: the line through the contact point perpendicular to its velocity
    /// (it passes through the knuckle's instant centre) meets the
    /// centreline y = 0 there.
    pub fn roll_centre_height(&self, pose: &Pose) -> f64 {
        let m = pose.points[self.roles.wheel_centre];
        let n = pose.points[self.roles.contact];
        let spin = perp([n[0] - m[0], n[1] - m[1]]);
        let v = [
            pose.centre_rate[0] + pose.knuckle_spin * spin[0],
            pose.centre_rate[1] + pose.knuckle_spin * spin[1],
        ];
        n[0] * v[0] / v[1]
    }

    /// The closed-form pose at drive angle theta3 (rad), with its rates
    /// per unit wheel-centre z. None without the closed form or where the
    /// loop cannot close.
    pub fn closed_at_angle(&self, theta3: f64) -> Option<Pose> {
        let mech = self.closed.as_ref()?;
        let pose = mech.pose(&self.linkage, theta3)?;
        let rates = mech.rates(&pose, 1.0, 0.0);
        let (v, _) = mech.wheel_motion(&pose, &rates);
        let dz = v[1];
        Some(Pose {
            angles: self.unwrap_angles(&pose.points),
            points: pose.points,
            centre_rate: [v[0] / dz, 1.0],
            knuckle_spin: 0.0,
            spring_rate: rates.spring[0] / dz,
        })
    }

    /// The closed-form theta3 (rad) where the wheel centre is at `z` (mm):
    /// Newton on z(theta3) with dz/dtheta3 from eq 5.41, from `guess`.
    pub fn closed_theta_at_z(&self, z: f64, guess: f64) -> Option<f64> {
        let mech = self.closed.as_ref()?;
        let mut theta = guess;
        for _ in 0..50 {
            let pose = mech.pose(&self.linkage, theta)?;
            let rates = mech.rates(&pose, 1.0, 0.0);
            let (v, _) = mech.wheel_motion(&pose, &rates);
            let err = pose.points[self.roles.wheel_centre][1] - z;
            if err.abs() < 1e-12 {
                return Some(theta);
            }
            theta -= err / v[1];
        }
        None
    }
}
