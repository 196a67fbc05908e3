//! The steering law psi of a non-circular pair (docs/design-notes.md, T1
//! and T2).
//!
//! Two identical pairs per axle, driven in opposite senses, give the left
//! wheel psi(theta) and the right wheel -psi(-theta). So psi is not odd: for
//! theta > 0 it is the inner wheel's angle, for theta < 0 minus the outer
//! wheel's, the two linked by Ackermann's cot(do) - cot(di) = w/l. The free
//! choice left is the law of one reference wheel against theta.
//!
//! All functions work on third-order dual numbers so psi', psi'', psi''' are
//! exact (no finite differences).

use super::ackermann::{Axle, ModeGeometry};
use crate::gears::transmission::Transmission;
use crate::math::jet::{compose, variable, Jet};
use crate::math::spline::CubicSpline;
use num_dual::DualNum;

/// The wheel whose angle a steering law prescribes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelRef {
    /// The outer wheel of the turn.
    Outer,
    /// The virtual centre wheel, cot(dc) = (cot(do) + cot(di)) / 2.
    Mean,
    /// The inner wheel of the turn.
    Inner,
}

impl WheelRef {
    /// Identifier used in files.
    pub fn id(self) -> &'static str {
        match self {
            WheelRef::Outer => "outer",
            WheelRef::Mean => "mean",
            WheelRef::Inner => "inner",
        }
    }
}

/// The steering law chosen in the design file.
#[derive(Debug, Clone, PartialEq)]
pub enum LawSpec {
    /// The outer wheel's angle proportional to the drive-gear angle.
    OuterLinear,
    /// The virtual centre wheel's angle proportional to the drive-gear angle.
    MeanLinear,
    /// Eq 7.29 exactly as printed in the thesis (odd; steers both wheels
    /// alike). Kept to demonstrate the failure; never a real design.
    ThesisPrinted,
    /// A user shape: normalised points (u = theta/theta_max, v = delta/delta_max)
    /// of the reference wheel, interpolated by a natural cubic spline.
    Table {
        /// Which wheel the points describe.
        reference: WheelRef,
        /// Points (u, v), u strictly increasing from 0 to 1, v from 0 to 1.
        points: Vec<(f64, f64)>,
    },
}

impl LawSpec {
    /// Identifier used in files and reports.
    pub fn id(&self) -> &'static str {
        match self {
            LawSpec::OuterLinear => "outer-linear",
            LawSpec::MeanLinear => "mean-linear",
            LawSpec::ThesisPrinted => "thesis-printed",
            LawSpec::Table { .. } => "table",
        }
    }
}

/// Shape of the reference wheel's angle against travel, v(u) on [0, 1].
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Linear,
    Spline(CubicSpline),
}

impl Shape {
    fn eval(&self, u: Jet) -> Jet {
        match self {
            Shape::Linear => u,
            Shape::Spline(s) => compose(s.eval(u.re), u),
        }
    }
}

/// What the law prescribes.
#[derive(Debug, Clone, PartialEq)]
enum Kind {
    /// A reference wheel follows `shape`, scaled to its full-lock angle.
    Reference {
        wheel: WheelRef,
        shape: Shape,
        lock: f64,
    },
    /// Eq 7.29 as printed: delta1 = k theta, cot(delta2) = cot(delta1) +- w/l
    /// on each side, which is odd.
    ThesisPrinted { drive_lock: f64 },
}

/// The front wheels' law against the front drive-gear angle.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontLaw {
    kind: Kind,
    axle: Axle,
    /// Drive-gear travel at full steering-wheel lock, rad.
    pub theta_max: f64,
    /// Full-lock inner wheel angle, rad.
    pub inner_lock: f64,
    /// Full-lock outer wheel angle, rad.
    pub outer_lock: f64,
}

/// tan of the (inner, outer) angles for a reference wheel's tan `t`.
fn inner_outer(wheel: WheelRef, t: Jet, w: f64) -> (Jet, Jet) {
    match wheel {
        WheelRef::Outer => (t / (-(t * w) + 1.0), t),
        WheelRef::Inner => (t, t / (t * w + 1.0)),
        WheelRef::Mean => (t / (-(t * (w / 2.0)) + 1.0), t / (t * (w / 2.0) + 1.0)),
    }
}

impl FrontLaw {
    /// The law of `spec` for a mode's front axle; the drive travels
    /// +-`theta_max` and full lock is set by the smallest turning radius.
    pub fn new(spec: &LawSpec, geometry: &ModeGeometry, min_radius: f64, theta_max: f64) -> Self {
        let axle = geometry.front();
        let (inner_lock, outer_lock) = geometry.front_lock(min_radius);
        let w = axle.track_ratio();
        let reference_lock = |wheel| match wheel {
            WheelRef::Outer => outer_lock,
            WheelRef::Inner => inner_lock,
            WheelRef::Mean => {
                let t = inner_lock.tan();
                (t / (1.0 + 0.5 * w * t)).atan()
            }
        };
        let kind = match spec {
            LawSpec::OuterLinear => Kind::Reference {
                wheel: WheelRef::Outer,
                shape: Shape::Linear,
                lock: outer_lock,
            },
            LawSpec::MeanLinear => Kind::Reference {
                wheel: WheelRef::Mean,
                shape: Shape::Linear,
                lock: reference_lock(WheelRef::Mean),
            },
            LawSpec::Table { reference, points } => Kind::Reference {
                wheel: *reference,
                shape: Shape::Spline(CubicSpline::natural(points)),
                lock: reference_lock(*reference),
            },
            LawSpec::ThesisPrinted => Kind::ThesisPrinted {
                drive_lock: outer_lock,
            },
        };
        FrontLaw {
            kind,
            axle,
            theta_max,
            inner_lock,
            outer_lock,
        }
    }

    /// Left front wheel angle (ISO 8855) for the front drive-gear angle.
    pub fn wheel(&self, theta: Jet) -> Jet {
        let positive = theta.re >= 0.0;
        let magnitude = if positive { theta } else { -theta };
        let w = self.axle.track_ratio();
        match &self.kind {
            Kind::Reference { wheel, shape, lock } => {
                let reference = shape.eval(magnitude / self.theta_max) * *lock;
                let (inner, outer) = inner_outer(*wheel, reference.tan(), w);
                if positive {
                    inner.atan()
                } else {
                    -outer.atan()
                }
            }
            Kind::ThesisPrinted { drive_lock } => {
                let t = (magnitude * (*drive_lock / self.theta_max)).tan();
                let driven = (t / (t * w + 1.0)).atan();
                if positive {
                    driven
                } else {
                    -driven
                }
            }
        }
    }

    /// True when psi'' is continuous at theta = 0 (the pitch curve has no
    /// curvature jump there): only the mean-wheel reference has this.
    pub fn smooth_at_zero(&self) -> bool {
        matches!(
            &self.kind,
            Kind::Reference {
                wheel: WheelRef::Mean,
                ..
            }
        )
    }

    /// Drive angles (rad, >= 0) where a derivative of psi may jump.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut points = vec![0.0];
        if let Kind::Reference {
            shape: Shape::Spline(s),
            ..
        } = &self.kind
        {
            points.extend(s.knots().iter().map(|u| u * self.theta_max));
        }
        points.dedup();
        points
    }
}

/// Which axle a pair steers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxleRole {
    /// Front axle: wheel = psi / kingpin ratio.
    Front,
    /// Rear axle (4WS): tan(rear) = (d / c) tan(front), drive turned by the
    /// transfer ratio.
    Rear {
        /// d / c.
        d_over_c: f64,
        /// Front drive angle / rear drive angle.
        transfer_ratio: f64,
    },
}

/// The law psi of one non-circular pair: driven angle for drive angle.
#[derive(Debug, Clone, PartialEq)]
pub struct PairLaw {
    /// The front law the pair derives from.
    pub front: FrontLaw,
    /// Which axle.
    pub role: AxleRole,
    /// Kingpin bevel ratio: the driven gear turns this many times the wheel.
    pub kingpin_ratio: f64,
}

impl PairLaw {
    /// The wheel angle in the psi convention (theta > 0: inner wheel,
    /// theta < 0: minus the outer wheel) for this pair's drive angle.
    pub fn wheel(&self, theta: Jet) -> Jet {
        match self.role {
            AxleRole::Front => self.front.wheel(theta),
            AxleRole::Rear {
                d_over_c,
                transfer_ratio,
            } => (self.front.wheel(theta * transfer_ratio).tan() * d_over_c).atan(),
        }
    }

    /// psi(theta): the driven gear's angle (clockwise when the drive turns
    /// counter-clockwise by theta).
    pub fn psi(&self, theta: Jet) -> Jet {
        self.wheel(theta) * self.kingpin_ratio
    }

    /// psi at a plain angle.
    pub fn psi_at(&self, theta: f64) -> f64 {
        self.psi(Jet::from_re(theta)).re
    }

    /// Drive travel of this pair at full lock, rad.
    pub fn theta_max(&self) -> f64 {
        match self.role {
            AxleRole::Front => self.front.theta_max,
            AxleRole::Rear { transfer_ratio, .. } => self.front.theta_max / transfer_ratio,
        }
    }

    /// Drive angles (rad, >= 0) where a derivative of psi may jump.
    pub fn breakpoints(&self) -> Vec<f64> {
        let scale = match self.role {
            AxleRole::Front => 1.0,
            AxleRole::Rear { transfer_ratio, .. } => 1.0 / transfer_ratio,
        };
        self.front.breakpoints().iter().map(|b| b * scale).collect()
    }
}

impl Transmission for PairLaw {
    fn psi(&self, theta: Jet) -> Jet {
        PairLaw::psi(self, theta)
    }
    fn breakpoints(&self) -> Vec<f64> {
        PairLaw::breakpoints(self)
    }
}

/// psi', psi'' and psi''' must stay finite and psi' positive: the smallest
/// psi' over `samples` drive angles and where it occurs.
pub fn min_slope(law: &PairLaw, samples: usize) -> (f64, f64) {
    let t_max = law.theta_max();
    let mut worst = (0.0, f64::INFINITY);
    for i in 0..samples {
        let theta = -t_max + 2.0 * t_max * i as f64 / (samples - 1) as f64;
        for side in [theta, -theta] {
            let j = law.psi(variable(side));
            let slope = if j.v1.is_finite() && j.v2.is_finite() && j.v3.is_finite() {
                j.v1
            } else {
                f64::NEG_INFINITY
            };
            if slope < worst.1 {
                worst = (side, slope);
            }
        }
    }
    worst
}
