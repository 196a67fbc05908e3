//! Ackermann relations (eqs 7.1-7.18), full-lock angles and turning radii.

use super::Mode;

/// A steered axle seen from the turning centre's line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// Track w (kingpin spacing), mm.
    pub track: f64,
    /// Longitudinal distance from the turning centre's line, mm (l in 2WS,
    /// c or d in 4WS).
    pub distance: f64,
}

impl Axle {
    /// w / l (or w / c, w / d): the right-hand side of eqs 7.6, 7.15, 7.16.
    pub fn track_ratio(&self) -> f64 {
        self.track / self.distance
    }

    /// Outer angle for an inner angle: cot(do) = cot(di) + w/l.
    pub fn outer_from_inner(&self, inner: f64) -> f64 {
        let t = inner.tan();
        (t / (1.0 + self.track_ratio() * t)).atan()
    }

    /// Inner angle for an outer angle: cot(di) = cot(do) - w/l.
    pub fn inner_from_outer(&self, outer: f64) -> f64 {
        let t = outer.tan();
        let denominator = 1.0 - self.track_ratio() * t;
        t.atan2(denominator)
    }

    /// Ackermann residual cot(do) - cot(di) - w/l (dimensionless).
    pub fn residual(&self, outer: f64, inner: f64) -> f64 {
        1.0 / outer.tan() - 1.0 / inner.tan() - self.track_ratio()
    }
}

/// Turning radii of one pose, mm (all from the turning centre O).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Radii {
    /// To the centre of the rear axle (thesis R2WS).
    pub rear_axle_centre: f64,
    /// To the centre of gravity (thesis R4WS).
    pub cg: f64,
    /// To the centre of the front axle.
    pub front_axle_centre: f64,
    /// To the inner front wheel.
    pub inner_front: f64,
    /// To the outer front wheel.
    pub outer_front: f64,
    /// To the inner rear wheel.
    pub inner_rear: f64,
    /// To the outer rear wheel.
    pub outer_rear: f64,
    /// Smallest wheel-path radius (thesis R2WSmin, R4WSmin).
    pub min: f64,
    /// Largest wheel-path radius (thesis R2WSmax, R4WSmax).
    pub max: f64,
}

/// Where the turning centre lies, and the geometry that follows from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeGeometry {
    /// The mode.
    pub mode: Mode,
    /// Track w, mm.
    pub track: f64,
    /// Wheelbase l, mm.
    pub wheelbase: f64,
    /// Front axle to CG, mm.
    pub front_axle_to_cg: f64,
    /// Front axle to the turning centre's line c, mm (l in 2WS).
    pub c: f64,
    /// Turning centre's line to the rear axle d, mm (0 in 2WS).
    pub d: f64,
}

impl ModeGeometry {
    /// The geometry of `mode` for a vehicle of `track` w, `wheelbase` l
    /// and front axle to CG `front_axle_to_cg`, mm; in 4WS the turning
    /// centre's line lies `turn_centre_behind_front_axle` (c) behind the
    /// front axle (2WS: on the rear axle).
    pub fn new(
        mode: Mode,
        track: f64,
        wheelbase: f64,
        front_axle_to_cg: f64,
        turn_centre_behind_front_axle: f64,
    ) -> Self {
        let c = match mode {
            Mode::TwoWheel => wheelbase,
            Mode::FourWheel => turn_centre_behind_front_axle,
        };
        ModeGeometry {
            mode,
            track,
            wheelbase,
            front_axle_to_cg,
            c,
            d: wheelbase - c,
        }
    }

    /// The front axle.
    pub fn front(&self) -> Axle {
        Axle {
            track: self.track,
            distance: self.c,
        }
    }

    /// The rear axle (None when it does not steer).
    pub fn rear(&self) -> Option<Axle> {
        (self.mode == Mode::FourWheel).then_some(Axle {
            track: self.track,
            distance: self.d,
        })
    }

    /// Lateral distance from O to the inner wheels when the smallest
    /// wheel-path radius is `min_radius` (that of the axle nearest O).
    pub fn inner_offset_for_min_radius(&self, min_radius: f64) -> f64 {
        let nearest = match self.mode {
            Mode::TwoWheel => 0.0,
            Mode::FourWheel => self.c.min(self.d),
        };
        (min_radius * min_radius - nearest * nearest).sqrt()
    }

    /// Full-lock front (inner, outer) angles for the design's Rmin.
    pub fn front_lock(&self, min_radius: f64) -> (f64, f64) {
        let y = self.inner_offset_for_min_radius(min_radius);
        ((self.c / y).atan(), (self.c / (y + self.track)).atan())
    }

    /// Radii when the inner wheels are `inner_offset` from O laterally.
    pub fn radii(&self, inner_offset: f64) -> Radii {
        let y_in = inner_offset;
        let y_out = y_in + self.track;
        let y_mid = y_in + self.track / 2.0;
        let inner_front = y_in.hypot(self.c);
        let outer_front = y_out.hypot(self.c);
        let inner_rear = y_in.hypot(self.d);
        let outer_rear = y_out.hypot(self.d);
        Radii {
            rear_axle_centre: y_mid.hypot(self.d),
            cg: y_mid.hypot(self.c - self.front_axle_to_cg),
            front_axle_centre: y_mid.hypot(self.c),
            inner_front,
            outer_front,
            inner_rear,
            outer_rear,
            min: inner_front.min(inner_rear),
            max: outer_front.max(outer_rear),
        }
    }

    /// Radii for a front outer wheel angle (as the wheels steer): O lies at
    /// c / tan(do) laterally from the outer front wheel.
    pub fn radii_from_front_outer(&self, outer: f64) -> Radii {
        let y_out = self.c / outer.tan();
        self.radii(y_out - self.track)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inner_outer_are_inverse_and_satisfy_eq_7_6() {
        let axle = Axle {
            track: 2100.0,
            distance: 2800.0,
        };
        for deg in [1.0, 10.0, 31.0, 48.0] {
            let inner = f64::to_radians(deg);
            let outer = axle.outer_from_inner(inner);
            assert!((axle.inner_from_outer(outer) - inner).abs() < 1e-14);
            assert!(axle.residual(outer, inner).abs() < 1e-12);
        }
    }
}
