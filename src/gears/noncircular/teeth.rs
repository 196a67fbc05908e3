//! Teeth of a non-circular gear, generated as a rack cutter (hob) cuts them
//! while rolling without slip along the pitch curve.
//!
//! Method (analytic envelope): at rack position s the cutter's pitch line is
//! tangent to the pitch curve at P(s) and the rack frame is (T(s), N(s)). A
//! cutter profile point (u, v) with normal n touches the generated surface
//! when its normal passes through the pitch point (law of gearing), i.e. at
//! s = u - v nu / nv. The generated point is then
//!     G = P(s) + (u - s) T(s) + v N(s).
//! Sweeping the whole cutter profile (flanks, tip fillets, tip flat) gives
//! the tooth space including the trochoidal root fillet, exactly; on a
//! circle the flank is the involute. Accuracy is that of the pitch-curve
//! frame (dual-number derivatives, arc length by Gauss quadrature: ~1e-12
//! mm).
//!
//! Placement: cutter teeth sit at rack positions u_k = offset + k p with
//! p = pi m. The drive gear has a tooth centred at theta = 0 (offset p/2),
//! the driven gear a space there (offset 0), so the pair meshes as drawn.

use super::curve::{ArcLengthCurve, Frame};
use crate::gears::rack::{BasicRack, CutterTooth};

/// Tangential tooth thinning at the pitch line, per flank, mm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Thinning {
    /// On the flank facing +s (growing arc length).
    pub plus_flank: f64,
    /// On the flank facing -s.
    pub minus_flank: f64,
}

impl Thinning {
    /// Equal thinning of both flanks for a normal backlash `jn` shared by
    /// two gears: each gear's tooth loses jn / 2 normal, jn / (2 cos a)
    /// along the pitch line.
    pub fn symmetric(normal_backlash: f64, pressure_angle: f64) -> Self {
        let each = normal_backlash / (4.0 * pressure_angle.cos());
        Thinning {
            plus_flank: each,
            minus_flank: each,
        }
    }
}

/// A gear being generated along its pitch curve.
pub struct Generator<'c, 'l> {
    curve: &'c ArcLengthCurve<'l>,
    rack: BasicRack,
    cutter: CutterTooth,
    offset: f64,
    /// Profile shift x m, mm: the cutter's reference line sits this far
    /// outside the rolling (pitch) curve.
    shift: f64,
}

/// Figures of one tooth.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToothFigures {
    /// Index along the gear (0 = the tooth or space nearest theta = 0).
    pub index: i64,
    /// Arc position of the tooth centre on the pitch curve, mm.
    pub arc_mm: f64,
    /// Pitch radius at the tooth centre, mm.
    pub pitch_radius_mm: f64,
    /// Radius of curvature of the pitch curve there, mm (positive convex).
    pub curvature_radius_mm: f64,
    /// Largest working pressure angle of its flanks, deg: the rack angle
    /// plus the tilt of the pitch tangent against the radius' normal.
    pub working_pressure_angle_deg: f64,
    /// Tooth thickness along the tip curve, mm.
    pub tip_thickness_mm: f64,
    /// Undercut margin rho sin^2(alpha) - straight-flank depth, mm
    /// (negative: the cutter undercuts).
    pub undercut_margin_mm: f64,
}

fn add(a: [f64; 2], b: [f64; 2], k: f64) -> [f64; 2] {
    [a[0] + k * b[0], a[1] + k * b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl<'c, 'l> Generator<'c, 'l> {
    /// A generator; `tooth_at_zero` puts a tooth (else a space) at s = 0;
    /// `thinning` is the tangential thinning of each tooth at the pitch
    /// line, mm, split between the flank facing +s and the one facing -s.
    pub fn new(
        curve: &'c ArcLengthCurve<'l>,
        rack: BasicRack,
        tooth_at_zero: bool,
        thinning: Thinning,
    ) -> Result<Self, String> {
        let quarter = rack.pitch() / 4.0;
        // Widening the cutter's +u flank thins the tooth after the space
        // on its -s facing flank, and vice versa.
        let cutter = rack.cutter_asymmetric(
            quarter + thinning.minus_flank,
            quarter + thinning.plus_flank,
        )?;
        let offset = if tooth_at_zero {
            rack.pitch() / 2.0
        } else {
            0.0
        };
        Ok(Generator {
            curve,
            rack,
            cutter,
            offset,
            shift: 0.0,
        })
    }

    /// The same generator with the cutter shifted `shift` mm (x m) out from
    /// the pitch curve: teeth thicker by 2 x m tan(alpha) on the pitch
    /// curve, tip and root curves x m further out.
    pub fn shifted(mut self, shift: f64) -> Self {
        self.shift = shift;
        self
    }

    /// The cutter.
    pub fn cutter(&self) -> &CutterTooth {
        &self.cutter
    }

    /// The pitch-curve frame at arc length s.
    pub fn frame(&self, s: f64) -> Frame {
        self.curve.frame(s)
    }

    /// The rack.
    pub fn rack(&self) -> &BasicRack {
        &self.rack
    }

    /// Rack position of cutter tooth (tooth space) k.
    pub fn space_centre(&self, k: i64) -> f64 {
        self.offset + k as f64 * self.rack.pitch()
    }

    /// Point of tooth space k generated by cutter profile parameter w.
    pub fn space_point(&self, k: i64, w: f64) -> [f64; 2] {
        let q = self.cutter.point(w);
        let centre = self.space_centre(k);
        // The law of gearing for the shifted profile point (u, v + x m).
        let v = q.v + self.shift;
        let s = centre + (q.u - v * q.nu / q.nv);
        let f = self.curve.frame(s);
        add(add(f.p, f.t, centre + q.u - s), f.n, v)
    }

    /// Height of a point above the pitch curve and the foot's arc length.
    pub fn height(&self, x: [f64; 2], s_guess: f64) -> (f64, f64) {
        let mut s = s_guess;
        let mut f = self.curve.frame(s);
        for _ in 0..30 {
            let d = [x[0] - f.p[0], x[1] - f.p[1]];
            let h = dot(d, f.n);
            let step = dot(d, f.t) / (1.0 + f.curvature * h);
            s += step;
            f = self.curve.frame(s);
            if step.abs() < 1e-12 {
                break;
            }
        }
        (dot([x[0] - f.p[0], x[1] - f.p[1]], f.n), s)
    }

    /// Tip curve (pitch curve offset by the addendum plus the shift) at arc
    /// length s.
    pub fn tip_point(&self, s: f64) -> [f64; 2] {
        let f = self.curve.frame(s);
        add(f.p, f.n, self.rack.addendum * self.rack.module + self.shift)
    }

    /// Profile parameter where space k's flank meets the tip curve, and the
    /// tip curve's arc parameter there. `right` is the +u flank.
    pub fn flank_top(&self, k: i64, right: bool) -> (f64, f64) {
        let flank_length = self.cutter.flank_length();
        let total = self.cutter.length();
        let tip = self.rack.addendum * self.rack.module + self.shift;
        let to_w = |x: f64| if right { x } else { total - x };
        let (mut lo, mut hi) = (0.0, flank_length);
        let height = |x: f64| {
            let w = to_w(x);
            let q = self.cutter.point(w);
            self.height(self.space_point(k, w), self.space_centre(k) + q.u)
                .0
                - tip
        };
        let (mut f_lo, mut f_hi) = (height(lo), height(hi));
        if f_lo < 0.0 {
            return (
                to_w(0.0),
                self.height(self.space_point(k, to_w(0.0)), self.space_centre(k))
                    .1,
            );
        }
        // Illinois regula falsi: height falls monotonically down the flank.
        let mut x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        for _ in 0..60 {
            let f = height(x);
            if f.abs() < 1e-13 || hi - lo < 1e-13 {
                break;
            }
            if f > 0.0 {
                lo = x;
                f_lo = f;
                f_hi *= 0.5;
            } else {
                hi = x;
                f_hi = f;
                f_lo *= 0.5;
            }
            x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        }
        let w = to_w(x);
        let s = self
            .height(
                self.space_point(k, w),
                self.space_centre(k) + self.cutter.point(w).u,
            )
            .1;
        (w, s)
    }

    /// Figures of the tooth between spaces k and k + 1.
    pub fn tooth_figures(&self, k: i64, index: i64) -> ToothFigures {
        let centre = self.space_centre(k) + self.rack.pitch() / 2.0;
        let f: Frame = self.curve.frame(centre);
        let radius = f.p[0].hypot(f.p[1]);
        let tilt = (dot(f.p, f.t) / radius).asin().abs();
        let rho = 1.0 / f.curvature;
        let alpha = self.rack.pressure_angle;
        let (_, s_a) = self.flank_top(k, true);
        let (_, s_b) = self.flank_top(k + 1, false);
        // Flank tops out of order (or not within a pitch): the flanks meet
        // below the tip curve, the tooth is pointed.
        let pointed = !(s_b > s_a && s_b - s_a < self.rack.pitch());
        let n = 16;
        let mut thickness = 0.0;
        let mut prev = self.tip_point(s_a);
        for i in 1..=n {
            let p = self.tip_point(s_a + (s_b - s_a) * i as f64 / n as f64);
            thickness += (p[0] - prev[0]).hypot(p[1] - prev[1]);
            prev = p;
        }
        if pointed {
            thickness = 0.0;
        }
        ToothFigures {
            index,
            arc_mm: centre,
            pitch_radius_mm: radius,
            curvature_radius_mm: rho,
            working_pressure_angle_deg: (alpha + tilt).to_degrees(),
            tip_thickness_mm: thickness,
            undercut_margin_mm: rho * alpha.sin().powi(2)
                - (self.rack.straight_flank_depth() - self.shift),
        }
    }
}
