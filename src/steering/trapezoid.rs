//! The trapezoid (Ackermann) linkage of Fig 7.11 and its error against exact
//! Ackermann (eq 7.27), solved exactly by circle intersection and checked by
//! Newton iteration on the loop-closure equation (eq 7.25/7.26).
//!
//! Plan view, ISO axes: kingpins at (0, +-w/2), steering arms of length r
//! behind the axle at angle beta to the x axis, pointing inward; tie rod
//! length w - 2 r sin(beta).

use super::ackermann::Axle;
use crate::geometry::vec2::{cross, rotate, Point as P};
use crate::math::tol;

/// Central-difference step of the closure equation in the right wheel's
/// angle, rad (an error in the derivative slows Newton down but does not
/// move the root it converges to).
const CLOSURE_STEP: f64 = 1e-7;

/// Newton step on the closure equation below which the angle has
/// converged, rad.
const NEWTON_STOP: f64 = 1e-15;

/// One trapezoid linkage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    /// Kingpin spacing w, mm.
    pub track: f64,
    /// Arm length r, mm.
    pub arm: f64,
    /// Base angle beta, rad.
    pub beta: f64,
}

/// Why a trapezoid pose has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrapezoidError {
    /// The tie rod cannot reach the right arm at this left-wheel angle.
    CannotAssemble {
        /// Left wheel angle, rad.
        left: f64,
    },
    /// The two assembly branches meet (toggle): the linkage locks.
    Toggle {
        /// Left wheel angle, rad.
        left: f64,
    },
}

impl Trapezoid {
    /// Tie-rod length w - 2 r sin(beta), mm.
    pub fn tie_rod(&self) -> f64 {
        self.track - 2.0 * self.arm * self.beta.sin()
    }

    fn left_kingpin(&self) -> P {
        [0.0, self.track / 2.0]
    }

    fn right_kingpin(&self) -> P {
        [0.0, -self.track / 2.0]
    }

    /// Left arm end at left wheel angle `left`.
    pub fn left_arm_end(&self, left: f64) -> P {
        let d = rotate([-self.beta.cos(), -self.beta.sin()], left);
        let k = self.left_kingpin();
        [k[0] + self.arm * d[0], k[1] + self.arm * d[1]]
    }

    /// Right arm end at right wheel angle `right`.
    pub fn right_arm_end(&self, right: f64) -> P {
        let d = rotate([-self.beta.cos(), self.beta.sin()], right);
        let k = self.right_kingpin();
        [k[0] + self.arm * d[0], k[1] + self.arm * d[1]]
    }

    /// Loop-closure residual |PL - PR|^2 - t^2 (mm^2): zero on the linkage.
    pub fn closure(&self, left: f64, right: f64) -> f64 {
        let (a, b) = (self.left_arm_end(left), self.right_arm_end(right));
        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
        dx * dx + dy * dy - self.tie_rod().powi(2)
    }

    /// Right wheel angle for a left wheel angle, on the assembly branch of
    /// the straight-ahead pose (closed form: circle intersection).
    pub fn right_angle(&self, left: f64) -> Result<f64, TrapezoidError> {
        let kr = self.right_kingpin();
        let pl = self.left_arm_end(left);
        let (r, t) = (self.arm, self.tie_rod());
        let (dx, dy) = (pl[0] - kr[0], pl[1] - kr[1]);
        let dist = dx.hypot(dy);
        if dist > r + t || dist < (r - t).abs() {
            return Err(TrapezoidError::CannotAssemble { left });
        }
        let along = (r * r - t * t + dist * dist) / (2.0 * dist);
        let h2 = r * r - along * along;
        if h2 <= tol::RELATIVE_ROUNDING * r * r {
            return Err(TrapezoidError::Toggle { left });
        }
        let h = h2.sqrt();
        let (ux, uy) = (dx / dist, dy / dist);
        let base = [kr[0] + along * ux, kr[1] + along * uy];
        // Branch: the straight-ahead pose has the right arm end on the side
        // of the line KR -> PL given by the sign of cross at rest.
        let rest_side = cross(
            [
                self.left_arm_end(0.0)[0] - kr[0],
                self.left_arm_end(0.0)[1] - kr[1],
            ],
            [
                self.right_arm_end(0.0)[0] - kr[0],
                self.right_arm_end(0.0)[1] - kr[1],
            ],
        )
        .signum();
        let candidate = |sign: f64| [base[0] - sign * h * uy, base[1] + sign * h * ux];
        let pr = [candidate(1.0), candidate(-1.0)]
            .into_iter()
            .find(|c| cross([dx, dy], [c[0] - kr[0], c[1] - kr[1]]).signum() == rest_side)
            .unwrap_or(candidate(1.0));
        let rest = [-self.beta.cos(), self.beta.sin()];
        let now = [(pr[0] - kr[0]) / r, (pr[1] - kr[1]) / r];
        Ok(cross(rest, now).atan2(rest[0] * now[0] + rest[1] * now[1]))
    }

    /// Second route: Newton on the closure equation from `guess` (its
    /// derivative by central differences).
    pub fn right_angle_newton(&self, left: f64, guess: f64) -> f64 {
        let mut right = guess;
        for _ in 0..50 {
            let f = self.closure(left, right);
            let h = CLOSURE_STEP;
            let df = (self.closure(left, right + h) - self.closure(left, right - h)) / (2.0 * h);
            let step = f / df;
            right -= step;
            if step.abs() < NEWTON_STOP {
                break;
            }
        }
        right
    }
}

/// Exact Ackermann right-wheel angle for a left-wheel angle (either turn).
pub fn ackermann_right(axle: &Axle, left: f64) -> f64 {
    if left >= 0.0 {
        axle.outer_from_inner(left)
    } else {
        -axle.inner_from_outer(-left)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis(beta_deg: f64) -> Trapezoid {
        Trapezoid {
            track: 2100.0,
            arm: 415.0,
            beta: beta_deg.to_radians(),
        }
    }

    #[test]
    fn straight_ahead_is_a_solution_and_both_routes_agree() {
        let t = thesis(22.0);
        assert!(t.right_angle(0.0).unwrap().abs() < 1e-12);
        for deg in [-30.0, -10.0, 5.0, 28.0, 48.0] {
            let left = f64::to_radians(deg);
            let exact = t.right_angle(left).unwrap();
            assert!(t.closure(left, exact).abs() < 1e-6);
            assert!((t.right_angle_newton(left, left) - exact).abs() < 1e-10);
        }
    }

    #[test]
    fn a_tie_rod_too_short_cannot_assemble() {
        let t = Trapezoid {
            track: 2100.0,
            arm: 1000.0,
            beta: 1.2,
        };
        assert!(t.right_angle(1.2).is_err());
    }
}
