//! Teeth of a straight bevel gear: flanks from spherical involutes (pure
//! geometry).
//!
//! A straight bevel flank is a cone through the pitch apex; its section by
//! a sphere about the apex is the tooth profile on that sphere. The exact
//! conjugate of a crown gear with plane flanks (the octoid) differs from
//! the spherical involute by the octoid's departure, a few micrometres at
//! these sizes; the spherical involute is the profile whose great-circle
//! normals all touch one base cone, so two such gears transmit a constant
//! ratio (the spherical analogue of the involute). Base cone: sin(delta_b) =
//! sin(delta) cos(alpha).
//!
//! Profile on the unit sphere, gear axis z, polar angle gamma from the axis
//! (pitch cone at delta, root cone at delta_f) and azimuth phi. The face
//! cone of a constant-clearance (Gleason) gear is parallel to the mate's
//! root cone, so its apex is not the pitch apex: seen from the pitch apex
//! the tip lies at a larger polar angle at the heel than at the toe, and
//! the tooth is cut by the face cone between them (each flank's tip edge
//! is where the flank meets the face cone). The involute rolled off the base cone by psi:
//!     T = (sin db cos psi, sin db sin psi, cos db), U = (-sin psi, cos psi, 0)
//!     P(psi) = cos(psi sin db) T - sin(psi sin db) U,
//! whose polar angle grows with psi: cos(gamma) = cos(psi sin db) cos(db).
//! Below the base cone (delta_f < delta_b) the flank continues radially
//! (constant azimuth) to the root cone; the root has no fillet (stated).

use std::f64::consts::PI;

/// A direction from the pitch apex: [polar angle from the axis, azimuth], rad.
pub type Direction = [f64; 2];

/// What the teeth are cut to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BevelTeethSpec {
    /// Teeth.
    pub teeth: u32,
    /// Pitch cone angle, rad.
    pub pitch_angle: f64,
    /// Polar angles from the pitch apex of the tip at the heel and at the
    /// toe (where the face cone meets the back and front cones), rad.
    pub tip_angles: [f64; 2],
    /// Root cone angle, rad.
    pub root_angle: f64,
    /// Pressure angle, rad.
    pub pressure_angle: f64,
    /// Circular tooth thickness on the pitch cone at the heel, mm.
    pub thickness: f64,
    /// Outer cone distance, mm.
    pub cone_distance: f64,
    /// Flank points per flank (involute part).
    pub flank_points: usize,
}

/// Flank points are evenly spaced in roll^ROLL_POWER: the involute's arc
/// length grows as roll^2 from the base cone, so even roll steps crowd
/// the points there (a first chord 1.4 um long, whose faces are needles)
/// and even arc steps put the largest chord error at the base; 1.5 lies
/// between.
const ROLL_POWER: f64 = 1.5;

/// A point of the spherical involute of base cone angle `base` at roll `psi`.
pub fn spherical_involute(base: f64, psi: f64) -> [f64; 3] {
    let (sb, cb) = base.sin_cos();
    let (s, c) = psi.sin_cos();
    let (st, ct) = (psi * sb).sin_cos();
    [ct * sb * c + st * s, ct * sb * s - st * c, ct * cb]
}

fn direction_of(p: [f64; 3]) -> Direction {
    [p[2].clamp(-1.0, 1.0).acos(), p[1].atan2(p[0])]
}

/// The roll at which the involute reaches polar angle `gamma` (>= base).
fn roll_at(base: f64, gamma: f64) -> f64 {
    (gamma.cos() / base.cos()).clamp(-1.0, 1.0).acos() / base.sin()
}

/// The left flank of tooth 0 (centred on azimuth 0): the spherical
/// involute of base cone `base` turned about the axis by `turn`, from roll
/// `psi_low` (on the root cone, or on the base cone when the root lies
/// below it) to `psi_tip` (the tip at the heel), passing the tip at the
/// toe at `psi_toe`. The right flank is its mirror
/// in the plane of azimuth 0, tooth k both turned by k 2 pi / z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flank {
    /// Base cone angle, rad.
    pub base: f64,
    /// Turn of the involute about the axis, rad.
    pub turn: f64,
    /// Roll at the flank's lower end.
    pub psi_low: f64,
    /// Roll at the tip's polar angle at the heel.
    pub psi_tip: f64,
    /// Roll at the tip's polar angle at the toe.
    pub psi_toe: f64,
}

impl Flank {
    /// The flank of the teeth `s`.
    pub fn of(s: &BevelTeethSpec) -> Flank {
        let base = (s.pitch_angle.sin() * s.pressure_angle.cos()).asin();
        let half = s.thickness / (2.0 * s.cone_distance * s.pitch_angle.sin());
        // The left flank: the involute turned so it crosses the pitch cone at
        // azimuth -half; its azimuth grows with the polar angle.
        let azimuth = |psi: f64| direction_of(spherical_involute(base, psi))[1];
        let turn = -half - azimuth(roll_at(base, s.pitch_angle));
        let low = s.root_angle.max(base);
        Flank {
            base,
            turn,
            psi_low: roll_at(base, low),
            psi_tip: roll_at(base, s.tip_angles[0]),
            psi_toe: roll_at(base, s.tip_angles[1].max(low)),
        }
    }

    /// The unit direction of the left flank at roll `psi` (axis +z).
    pub fn point(&self, psi: f64) -> [f64; 3] {
        let p = spherical_involute(self.base, psi);
        let (s, c) = self.turn.sin_cos();
        [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]
    }

    /// The roll at which the flank reaches polar angle `gamma`, clamped to
    /// the flank's rolls.
    pub fn roll_at(&self, gamma: f64) -> f64 {
        roll_at(self.base, gamma.max(self.base)).clamp(self.psi_low, self.psi_tip)
    }
}

/// Tooth 0 (centred on azimuth 0) on the unit sphere, in the pieces the
/// heel and toe profiles and the tip land between them are made of.
#[derive(Debug, Clone, PartialEq)]
pub struct Tooth {
    /// Before the left flank: the root arc's interior points from the
    /// previous tooth's right end, then the left radial face's root end
    /// where the root lies below the base cone.
    pub below: Vec<Direction>,
    /// The left flank from its lower end up to the tip at the heel; the
    /// right flank is its mirror (azimuth negated), the right radial
    /// face's root end the mirror of the left's.
    pub left: Vec<Direction>,
    /// The index in `left` of the flank's point at the tip at the toe:
    /// the toe's profile runs up the flank to there, the heel's to the end.
    pub toe_tip: usize,
    /// Segments of each tip arc (at the heel, the toe and across the land).
    pub tip_segments: usize,
    /// Whether the root lies below the base cone (radial faces there).
    pub radial: bool,
}

impl Tooth {
    /// The teeth of `s`, or why they cannot be cut: pointed below the tip,
    /// spaces closed above the root, or the tip at the toe not between the
    /// flank's lower end and the tip at the heel.
    pub fn of(s: &BevelTeethSpec) -> Result<Tooth, String> {
        let z = s.teeth as f64;
        let flank = Flank::of(s);
        let Flank {
            base,
            turn,
            psi_low,
            psi_tip,
            psi_toe,
        } = flank;
        let n = s.flank_points.max(3);
        let mut rolls: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 / (n - 1) as f64;
                (psi_low.powf(ROLL_POWER)
                    + (psi_tip.powf(ROLL_POWER) - psi_low.powf(ROLL_POWER)) * t)
                    .powf(1.0 / ROLL_POWER)
            })
            .collect();
        // The tip at the toe replaces the nearest interior sample.
        let toe_tip = (1..n - 1)
            .min_by(|&a, &b| {
                (rolls[a] - psi_toe)
                    .abs()
                    .total_cmp(&(rolls[b] - psi_toe).abs())
            })
            .unwrap_or(1);
        if !(psi_low < psi_toe && psi_toe < psi_tip) {
            return Err(format!(
                "the bevel teeth ({} teeth): the tip at the toe is not between the flank's lower end and the tip at the heel",
                s.teeth
            ));
        }
        rolls[toe_tip] = psi_toe;
        let left: Vec<Direction> = rolls
            .iter()
            .map(|&psi| {
                let d = direction_of(spherical_involute(base, psi));
                [d[0], d[1] + turn]
            })
            .collect();
        let tip_half = -left[n - 1][1];
        if tip_half <= 0.0 {
            return Err(format!(
                "the bevel teeth ({} teeth) are pointed: the flanks meet below the face cone",
                s.teeth
            ));
        }
        let root_half = -left[0][1];
        let pitch = 2.0 * PI / z;
        if root_half >= pitch / 2.0 {
            return Err(format!(
                "the bevel tooth spaces ({} teeth) close below the root cone",
                s.teeth
            ));
        }
        let segments = |gamma: f64, width: f64| -> usize {
            let r = s.cone_distance * gamma.sin();
            // Chords within 1 um of the arc at the heel.
            let step = 2.0 * (2.0 * 1e-3 / r).sqrt();
            ((width / step).ceil() as usize).max(1)
        };
        let root_count = segments(s.root_angle, pitch - 2.0 * root_half);
        let (from, to) = (root_half - pitch, -root_half);
        let mut below: Vec<Direction> = (1..root_count)
            .map(|k| {
                [
                    s.root_angle,
                    from + (to - from) * k as f64 / root_count as f64,
                ]
            })
            .collect();
        let radial = s.root_angle < base;
        if radial {
            below.push([s.root_angle, -root_half]);
        }
        Ok(Tooth {
            below,
            left,
            toe_tip,
            tip_segments: segments(s.tip_angles[0], 2.0 * tip_half),
            radial,
        })
    }

    /// The tip arc's interior points between the left flank's point `j`
    /// and its mirror, at polar angle `gamma`.
    pub fn tip_arc(&self, j: usize, gamma: f64) -> Vec<Direction> {
        let half = -self.left[j][1];
        let m = self.tip_segments;
        (1..m)
            .map(|k| [gamma, -half + 2.0 * half * k as f64 / m as f64])
            .collect()
    }

    /// One tooth's profile at the heel (`toe` false) or the toe, from its
    /// root arc to its right end (the next tooth's root arc follows).
    pub fn profile_of_one(&self, toe: bool) -> Vec<Direction> {
        let top = if toe {
            self.toe_tip
        } else {
            self.left.len() - 1
        };
        let flank = &self.left[..=top];
        let mut tooth: Vec<Direction> = self.below.clone();
        tooth.extend(flank.iter().copied());
        tooth.extend(self.tip_arc(top, flank[top][0]));
        tooth.extend(flank.iter().rev().map(|d| [d[0], -d[1]]));
        if self.radial {
            let d = self.below[self.below.len() - 1];
            tooth.push([d[0], -d[1]]);
        }
        tooth
    }
}

/// The closed profile of the whole gear at the heel (`toe` false) or the
/// toe on the unit sphere, azimuth non-decreasing: for each tooth, root
/// arc, left flank (up), tip arc, right flank (down). Tooth 0 is centred
/// on azimuth 0.
pub fn profile(s: &BevelTeethSpec, toe: bool) -> Result<Vec<Direction>, String> {
    let tooth = Tooth::of(s)?.profile_of_one(toe);
    let pitch = 2.0 * PI / s.teeth as f64;
    Ok((0..s.teeth)
        .flat_map(|k| {
            let shift = pitch * k as f64;
            tooth.iter().map(move |d| [d[0], d[1] + shift])
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> BevelTeethSpec {
        BevelTeethSpec {
            teeth: 20,
            pitch_angle: PI / 4.0,
            tip_angles: [PI / 4.0 + 0.04, PI / 4.0 + 0.03],
            root_angle: PI / 4.0 - 0.05,
            pressure_angle: 20f64.to_radians(),
            thickness: PI,
            cone_distance: 56.57,
            flank_points: 40,
        }
    }

    #[test]
    fn involute_normals_touch_the_base_cone() {
        // The defining property: the great circle normal to the curve at
        // each point is tangent to the base cone, i.e. its plane's normal
        // makes 90 deg - base with the axis.
        let base = 0.6;
        for k in 1..50 {
            let psi = 0.02 * k as f64;
            let p = spherical_involute(base, psi);
            let h = 1e-6;
            let (a, b) = (
                spherical_involute(base, psi - h),
                spherical_involute(base, psi + h),
            );
            let t = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            // Normal great circle: the plane through p spanned by p and the
            // tangent's normal within the sphere; its pole is t (normalised).
            let l = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            let pole_z = t[2] / l;
            // A plane through the origin touches the cone of half-angle
            // `base` about z when its pole makes 90 deg - base with the axis.
            assert!((pole_z.abs() - base.sin()).abs() < 1e-8, "{psi}");
            assert!((p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn profile_has_the_thickness_and_is_monotone() {
        // Linear interpolation between flank points errs as the step
        // squared: 2.3e-4 mm at 40 points, 2.2e-8 mm at 4000, so the
        // construction itself puts the flank exactly at the thickness.
        for (points, within) in [(40, 3e-4), (4000, 3e-8)] {
            thickness_within(points, within);
        }
        let mut pointed = spec();
        pointed.tip_angles = [pointed.pitch_angle + 0.3, pointed.pitch_angle + 0.29];
        assert!(profile(&pointed, false).unwrap_err().contains("pointed"));
        let mut above = spec();
        above.tip_angles[1] = above.tip_angles[0] + 0.001;
        assert!(profile(&above, true)
            .unwrap_err()
            .contains("tip at the toe"));
    }

    #[test]
    fn the_toe_profile_stops_at_the_tip_at_the_toe() {
        let s = spec();
        let tooth = Tooth::of(&s).unwrap();
        let toe = tooth.profile_of_one(true);
        let heel = tooth.profile_of_one(false);
        let highest = |p: &[Direction]| p.iter().map(|d| d[0]).fold(0.0, f64::max);
        assert!((highest(&toe) - s.tip_angles[1]).abs() < 1e-12);
        assert!((highest(&heel) - s.tip_angles[0]).abs() < 1e-12);
        // Both end where the next tooth's root arc starts.
        assert_eq!(toe.last(), heel.last());
        assert_eq!(
            toe.len() + 2 * (tooth.left.len() - 1 - tooth.toe_tip),
            heel.len()
        );
    }

    /// The sampled profile's tooth thickness on the pitch cone, read by
    /// linear interpolation between flank points, within `within` mm.
    fn thickness_within(points: usize, within: f64) {
        let mut s = spec();
        s.flank_points = points;
        let p = profile(&s, false).unwrap();
        for w in p.windows(2) {
            assert!(w[1][1] >= w[0][1] - 1e-15, "{w:?}");
        }
        assert!(p.last().unwrap()[1] - p[0][1] < 2.0 * PI);
        // Pitch-cone thickness of tooth 0: interpolate both flanks.
        let crossing = |pts: &[Direction]| {
            let i = pts
                .windows(2)
                .position(|w| (w[0][0] - s.pitch_angle) * (w[1][0] - s.pitch_angle) <= 0.0)
                .unwrap();
            let f = (s.pitch_angle - pts[i][0]) / (pts[i + 1][0] - pts[i][0]);
            pts[i][1] + f * (pts[i + 1][1] - pts[i][1])
        };
        let per_tooth = p.len() / 20;
        let tooth = &p[..per_tooth];
        let highest = tooth.iter().map(|d| d[0]).fold(0.0, f64::max);
        assert!((highest - s.tip_angles[0]).abs() < 1e-12, "{highest}");
        let top = tooth.iter().position(|d| d[0] == highest).unwrap();
        let (left, right) = (crossing(&tooth[..=top]), crossing(&tooth[top..]));
        let thickness = (right - left) * s.cone_distance * s.pitch_angle.sin();
        assert!((thickness - s.thickness).abs() < within, "{thickness}");
    }
}
