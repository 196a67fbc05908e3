//! An internal spur gear (the planetary ring) as a pinion-type shaper
//! cutter generates it (pure geometry).
//!
//! The cutter is an external involute gear of `cutter_teeth` teeth whose
//! tooth fills the ring's tooth space; its tip circle (r0 + hf m) cuts the
//! ring's root and its tip roundings (radius rho m) the root fillets. The
//! cutter's pitch circle rolls inside the ring's: the flanks it generates
//! are the exact involutes of the ring's base circle (conjugate action), so
//! they are taken analytically; the fillet is the envelope of the tip
//! rounding, the curve at distance rho from the path of the rounding's
//! centre, between the two points where the contact on the rounding leaves
//! it (for the tip circle and for the flank). Where the fillet meets the
//! involute, their positions must agree (checked to 1e-6 mm): a test of the
//! construction itself.
//!
//! Frame: ring centre at the origin, a tooth space centred on +x.

use super::involute::{self, inv, inv_inverse};
use crate::geometry::arcfit::{self, BulgePolyline};
use crate::geometry::vec2::{length, rotate, Point as P};
use std::f64::consts::PI;

/// Largest gap allowed where the generated fillet meets the involute and
/// the root circle, mm: a test of the construction itself.
const FILLET_JOIN: f64 = 1e-6;
/// Resolution of the largest tip rounding a cutter carries, modules.
const TIP_RADIUS_RESOLUTION: f64 = 1e-6;
/// Step of the central difference for the cutter flank's normal, relative
/// to the radius.
const NORMAL_STEP: f64 = 1e-6;
/// Width at which the bisections stop (rad or mm: below f64 resolution of
/// the figures they find).
const BISECTION_WIDTH: f64 = 1e-15;

/// What to cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InternalSpec {
    /// Ring teeth.
    pub teeth: usize,
    /// Module, mm.
    pub module: f64,
    /// Pressure angle, rad.
    pub pressure_angle: f64,
    /// Addendum coefficient (tip circle r - ha m, inside the pitch circle).
    pub addendum: f64,
    /// Dedendum coefficient (root circle r + hf m; the cutter's addendum).
    pub dedendum: f64,
    /// Cutter tip rounding radius coefficient.
    pub tip_radius: f64,
    /// Cutter teeth.
    pub cutter_teeth: usize,
    /// The cutter's tooth width on its pitch circle, mm (pi m / 2 plus
    /// thinning): the ring's tooth-space width on its pitch circle when
    /// unshifted.
    pub space_width: f64,
    /// Profile shift coefficient of the ring x (ISO 21771 sign: its space
    /// widens by 2 x m tan(alpha), tip and root circles move out by x m
    /// give or take the generating centre distance).
    pub shift: f64,
    /// Arc-fit tolerance, mm.
    pub tolerance: f64,
}

/// The generated ring.
#[derive(Debug, Clone, PartialEq)]
pub struct InternalGear {
    /// The toothed contour, closed, counter-clockwise (the ring's hole).
    pub toothed: BulgePolyline,
    /// Pitch radius, mm.
    pub pitch_radius: f64,
    /// Base radius, mm.
    pub base_radius: f64,
    /// Tip radius (inner), mm.
    pub tip_radius: f64,
    /// Root radius (outer), mm.
    pub root_radius: f64,
    /// Where the involute flank ends and the fillet begins, mm.
    pub form_radius: f64,
    /// Root-arc half-angle of a space, rad.
    pub root_half_angle: f64,
    /// Tooth-space width on the pitch circle, mm (the cutter's tooth
    /// widened by the shift).
    pub space_width: f64,
}

/// Why a ring cannot be cut.
#[derive(Debug, Clone, PartialEq)]
pub enum InternalError {
    /// The ring's tip circle lies inside its base circle (no involute there).
    TipInsideBase {
        /// Tip radius, mm.
        tip: f64,
        /// Base radius, mm.
        base: f64,
    },
    /// The cutter's tooth tip is pointed: its roundings overlap.
    CutterPointed,
    /// The generated fillet does not meet the involute (construction error).
    FilletMismatch {
        /// Distance between the fillet's end and the involute, mm.
        gap: f64,
    },
}

impl std::fmt::Display for InternalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InternalError::TipInsideBase { tip, base } => write!(
                f,
                "the ring's tip circle ({tip:.3} mm) lies inside its base circle ({base:.3} mm)"
            ),
            InternalError::CutterPointed => {
                write!(
                    f,
                    "the shaper cutter's tooth tip is pointed: its tip roundings overlap"
                )
            }
            InternalError::FilletMismatch { gap } => write!(
                f,
                "the generated root fillet misses the involute flank by {gap:.2e} mm"
            ),
        }
    }
}

/// Angle from `a` to `b`, in (-pi, pi].
fn turn(a: f64, b: f64) -> f64 {
    (b - a + PI).rem_euclid(2.0 * PI) - PI
}

/// Half-angle of an involute tooth (or space) of width `s` on pitch
/// radius `r`, base radius `rb`, at radius `rho`.
fn half_angle(s: f64, r: f64, rb: f64, rho: f64) -> f64 {
    involute::half_angle(s, r, (rb / r).acos(), rb, rho)
}

/// Measurement between two pins of diameter `pin` in the tooth spaces of an
/// internal gear (opposite spaces; odd z: the nearest), for inspection.
///
/// A pin touching both flanks of a space has its centre on the space's
/// centre line, on the normals of the flanks (tangents to the base
/// circle) a pin radius in from the contact points. With the space's
/// half-angle at the base circle e / d + inv(alpha) (e: space width on the
/// pitch circle d), the pin centre lies on the base-circle tangent at
/// pressure angle phi with inv(phi) = e / d + inv(alpha) - pin / d_b, at
/// radius r_b / cos(phi). Returns (centre radius, measurement, radius of
/// the contact points), mm.
pub fn between_pins(
    teeth: usize,
    module: f64,
    alpha: f64,
    space: f64,
    pin: f64,
) -> (f64, f64, f64) {
    let z = teeth as f64;
    let d = module * z;
    let rb = 0.5 * d * alpha.cos();
    let phi = inv_inverse(space / d + inv(alpha) - pin / (2.0 * rb));
    let centre = rb / phi.cos();
    let measurement = if teeth % 2 == 0 {
        2.0 * centre - pin
    } else {
        2.0 * centre * (PI / (2.0 * z)).cos() - pin
    };
    let roll = phi.tan() + 0.5 * pin / rb;
    (centre, measurement, rb * (1.0 + roll * roll).sqrt())
}

/// The line of action of an internal mesh: a ring of base radius
/// `ring_base` and a pinion of base radius `pinion_base` at centre
/// distance `centre_distance`, pressure angle `pressure_angle` (rad).
/// Positions along it are measured from the ring's base-circle tangent
/// point; the pinion's lies `centre_distance sin(pressure_angle)` inward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfAction {
    /// Ring base radius, mm.
    pub ring_base: f64,
    /// Pinion base radius, mm.
    pub pinion_base: f64,
    /// Centre distance, mm.
    pub centre_distance: f64,
    /// Pressure angle, rad.
    pub pressure_angle: f64,
}

impl LineOfAction {
    /// Where the pinion's circle of `radius` crosses the line, mm.
    fn along_pinion(&self, radius: f64) -> f64 {
        let rbp = self.pinion_base;
        (radius * radius - rbp * rbp).sqrt() + self.centre_distance * self.pressure_angle.sin()
    }

    /// Where the ring's circle of `radius` crosses the line, mm.
    fn along_ring(&self, radius: f64) -> f64 {
        (radius.powi(2) - self.ring_base * self.ring_base).sqrt()
    }

    /// The ring radius met by the pinion's circle of `radius`, mm.
    pub fn ring_radius_meeting(&self, pinion_radius: f64) -> f64 {
        let u = self.along_pinion(pinion_radius);
        (self.ring_base * self.ring_base + u * u).sqrt()
    }

    /// The pinion radius met by the ring's circle of `radius`, mm.
    pub fn pinion_radius_meeting(&self, ring_radius: f64) -> f64 {
        let u = self.along_ring(ring_radius);
        let rbp = self.pinion_base;
        ((u - self.centre_distance * self.pressure_angle.sin()).powi(2) + rbp * rbp).sqrt()
    }

    /// The interference rules of this mesh for a pinion of `teeth` =
    /// (pinion, ring) and tip radii `pinion_tip`, `ring_tip` (mm), KHK's
    /// for internal gears with the line's pressure angle as the working
    /// one.
    pub fn interference(
        &self,
        teeth: (usize, usize),
        pinion_tip: f64,
        ring_tip: f64,
    ) -> Interference {
        let (z1, z2) = (teeth.0 as f64, teeth.1 as f64);
        let (a, alpha_w) = (self.centre_distance, self.pressure_angle);
        let alpha_a1 = (self.pinion_base / pinion_tip).min(1.0).acos();
        let alpha_a2 = (self.ring_base / ring_tip).min(1.0).acos();
        let involute = z1 / z2 - (1.0 - alpha_a2.tan() / alpha_w.tan());
        let (ra1, ra2) = (pinion_tip, ring_tip);
        let c1 = (ra2 * ra2 - ra1 * ra1 - a * a) / (2.0 * a * ra1);
        let c2 = (a * a + ra2 * ra2 - ra1 * ra1) / (2.0 * a * ra2);
        let trochoid = if c1.abs() <= 1.0 && c2.abs() <= 1.0 {
            z1 * (c1.acos() + inv(alpha_a1)) - z2 * (c2.acos() + inv(alpha_a2))
                + (z2 - z1) * inv(alpha_w)
        } else {
            f64::NAN
        };
        Interference {
            involute,
            trochoid,
            tip_overlap: (ra1 - a - ra2, ra1 + a - ra2),
        }
    }

    /// Contact ratio of tip radii `ring_tip` and `pinion_tip` at module
    /// `module`: the path of contact from the ring's tip to the pinion's
    /// over the base pitch.
    pub fn contact_ratio(&self, ring_tip: f64, pinion_tip: f64, module: f64) -> f64 {
        (self.along_pinion(pinion_tip) - self.along_ring(ring_tip))
            / (PI * module * self.pressure_angle.cos())
    }
}

/// KHK's interference rules of an internal mesh (pinion 1 inside ring 2,
/// tip radii r_a1, r_a2, centre distance a, working pressure angle
/// alpha_w, alpha_a the pressure angles at the tips).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interference {
    /// Involute interference (the ring's tip meets the pinion below its
    /// base circle) margin z1 / z2 - (1 - tan alpha_a2 / tan alpha_w);
    /// at least 0 clears.
    pub involute: f64,
    /// Trochoid interference (the pinion's tip corner, leaving the mesh,
    /// cuts into the ring's tooth tip) margin, rad: z1 (theta1 + inv
    /// alpha_a1) - z2 (theta2 + inv alpha_a2) + (z2 - z1) inv alpha_w, the
    /// thetas the angles at each centre to the tip circles' crossing;
    /// at least 0 clears; NaN where the tip circles do not cross.
    pub trochoid: f64,
    /// The pinion's tip circle against the ring's (radial, mm): its
    /// innermost point r_a1 - a and outermost r_a1 + a less r_a2. They
    /// cross (a tooth pair meshes near the line of centres and the teeth
    /// clear elsewhere) when the first is negative and the second
    /// positive.
    pub tip_overlap: (f64, f64),
}

impl Interference {
    /// Whether every rule clears.
    pub fn clears(&self) -> bool {
        self.involute >= 0.0
            && self.trochoid >= 0.0
            && self.tip_overlap.0 < 0.0
            && self.tip_overlap.1 > 0.0
    }
}

/// Where the tip circles of a pinion (tip radius `pinion_tip`, centre at
/// (`centre_distance`, 0)) and a ring (`ring_tip`, centre at the origin)
/// cross, in the upper half plane; None when they do not.
pub fn tip_circles_crossing(centre_distance: f64, pinion_tip: f64, ring_tip: f64) -> Option<P> {
    let a = centre_distance;
    let u = (ring_tip * ring_tip - pinion_tip * pinion_tip + a * a) / (2.0 * a);
    let v2 = ring_tip * ring_tip - u * u;
    (v2 >= 0.0).then(|| [u, v2.sqrt()])
}

impl InternalGear {
    /// Tooth thickness on the tip circle of this ring of `teeth` teeth cut
    /// at `pressure_angle` (rad), mm.
    pub fn tip_thickness(&self, teeth: usize, pressure_angle: f64) -> f64 {
        let h_tip = involute::half_angle(
            self.space_width,
            self.pitch_radius,
            pressure_angle,
            self.base_radius,
            self.tip_radius,
        );
        self.tip_radius * (2.0 * PI / teeth as f64 - 2.0 * h_tip)
    }
}

/// Bisection for a sign change of `f` on [lo, hi].
fn bisect(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < BISECTION_WIDTH {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The cutter's upper tip rounding: its centre (cutter frame) and the
/// directions of its contact with the tip circle and with the flank.
struct Rounding {
    centre: P,
    radius: f64,
    tip_direction: f64,
    flank_direction: f64,
}

fn rounding(s: &InternalSpec) -> Result<Rounding, InternalError> {
    let m = s.module;
    let r0 = m * s.cutter_teeth as f64 / 2.0;
    let rb0 = r0 * s.pressure_angle.cos();
    let ra0 = r0 + s.dedendum * m;
    let rho = s.tip_radius * m;
    let flank = |r: f64| -> P {
        let h = half_angle(s.space_width, r0, rb0, r);
        [r * h.cos(), r * h.sin()]
    };
    // Outward normal of the upper flank (towards larger polar angles).
    let normal = |r: f64| -> P {
        let d = NORMAL_STEP * r;
        let (a, b) = (flank(r - d), flank(r + d));
        let t = [b[0] - a[0], b[1] - a[1]];
        let l = length(t);
        let n = [-t[1] / l, t[0] / l];
        let p = flank(r);
        if n[0] * -p[1] + n[1] * p[0] > 0.0 {
            n
        } else {
            [-n[0], -n[1]]
        }
    };
    let centre_at = |r: f64| {
        let (p, n) = (flank(r), normal(r));
        [p[0] - rho * n[0], p[1] - rho * n[1]]
    };
    let f = |r: f64| length(centre_at(r)) - (ra0 - rho);
    let lo = rb0.max(ra0 - 3.0 * rho - m);
    if f(lo) > 0.0 || f(ra0) < 0.0 {
        return Err(InternalError::CutterPointed);
    }
    let r_tangent = bisect(&f, lo, ra0);
    let centre = centre_at(r_tangent);
    if centre[1] <= 0.0 {
        return Err(InternalError::CutterPointed);
    }
    let n = normal(r_tangent);
    Ok(Rounding {
        centre,
        radius: rho,
        tip_direction: centre[1].atan2(centre[0]),
        flank_direction: n[1].atan2(n[0]),
    })
}

/// The largest tip rounding coefficient the shaper cutter of `s` can carry
/// (larger, its roundings overlap: [`InternalError::CutterPointed`]), to
/// 1e-6 of a module; 0 when even a sharp cutter tooth is pointed.
pub fn largest_cutter_tip_radius(s: &InternalSpec) -> f64 {
    let fits = |rho: f64| {
        rounding(&InternalSpec {
            tip_radius: rho,
            ..*s
        })
        .is_ok()
    };
    let (mut lo, mut hi) = (0.0, s.dedendum);
    if fits(hi) {
        return hi;
    }
    if !fits(TIP_RADIUS_RESOLUTION) {
        return 0.0;
    }
    while hi - lo > TIP_RADIUS_RESOLUTION {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The shaper cutters [`cut_reaching`] tries: teeth from `teeth.0` to
/// `teeth.1` in steps of 2, with each tip rounding of `tip_caps` in turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CutterSearch<'a> {
    /// Fewest and most cutter teeth.
    pub teeth: (usize, usize),
    /// Tip rounding coefficients, tried in this order.
    pub tip_caps: &'a [f64],
    /// Share of the largest rounding a cutter tooth carries that is used
    /// where a cap is larger; None: the cap as it is (a cutter that cannot
    /// carry it is refused as pointed).
    pub tip_share: Option<f64>,
}

/// Cut the ring of `spec` (its cutter teeth and tip rounding replaced)
/// with the smallest cutter of `search` whose form circle reaches
/// `active` (the ring radius the mate's tip meets): a shaper with fewer
/// teeth than the mate ends the ring's involute lower. Where none reaches
/// with the first tip rounding, the same with the next; else the closest
/// miss (the ring with the highest form circle, else the first refusal).
/// Returns the cut and the spec it was cut with.
pub fn cut_reaching(
    spec: &InternalSpec,
    active: f64,
    search: &CutterSearch,
) -> (Result<InternalGear, InternalError>, InternalSpec) {
    let cutter_spec = |cutter_teeth: usize, cap: f64| {
        let sharp = InternalSpec {
            cutter_teeth,
            ..*spec
        };
        let tip_radius = match search.tip_share {
            Some(share) => cap.min(share * largest_cutter_tip_radius(&sharp)),
            None => cap,
        };
        InternalSpec {
            tip_radius,
            ..sharp
        }
    };
    let mut best: Option<(Result<InternalGear, InternalError>, InternalSpec)> = None;
    for &cap in search.tip_caps {
        for cutter_teeth in (search.teeth.0..=search.teeth.1.max(search.teeth.0)).step_by(2) {
            let cutter = cutter_spec(cutter_teeth, cap);
            let cut = generate(&cutter);
            let form = cut.as_ref().map_or(f64::NEG_INFINITY, |g| g.form_radius);
            if form >= active {
                return (cut, cutter);
            }
            let better = match &best {
                None => true,
                Some((Ok(g), _)) => form > g.form_radius,
                Some((Err(_), _)) => cut.is_ok(),
            };
            if better {
                best = Some((cut, cutter));
            }
        }
    }
    best.unwrap_or_else(|| (generate(spec), *spec))
}

/// Generating centre distance of the cutter of `s`: the unshifted cutter
/// meshes tight with the shifted ring at the working pressure angle of
/// inv(alpha_w) = inv(alpha) + 2 tan(alpha) x / (z - z0).
fn generating_centre_distance(s: &InternalSpec) -> f64 {
    let (z, alpha) = (s.teeth as f64, s.pressure_angle);
    let (r2, r0) = (s.module * z / 2.0, s.module * s.cutter_teeth as f64 / 2.0);
    if s.shift == 0.0 {
        r2 - r0
    } else {
        let target = inv(alpha) + 2.0 * alpha.tan() * s.shift / (z - s.cutter_teeth as f64);
        (r2 - r0) * alpha.cos() / inv_inverse(target).cos()
    }
}

/// The path of the cutter's tip rounding in the ring's frame and the
/// envelope it cuts, as the cutter rolls by `tau` (the turn of the line of
/// centres, rad).
struct FilletEnvelope {
    /// Generating centre distance, mm.
    centre_distance: f64,
    /// Cutter rotation per radian of the line of centres (the tooth ratio).
    rate: f64,
    /// The cutter's tip rounding.
    rounding: Rounding,
}

impl FilletEnvelope {
    /// Centre of the rounding.
    fn centre(&self, tau: f64) -> P {
        let c = rotate(self.rounding.centre, self.rate * tau);
        let a0 = self.centre_distance;
        [a0 * tau.cos() + c[0], a0 * tau.sin() + c[1]]
    }

    /// Velocity of the rounding's centre, per radian of `tau`.
    fn velocity(&self, tau: f64) -> P {
        let c = rotate(self.rounding.centre, self.rate * tau + PI / 2.0);
        let a0 = self.centre_distance;
        [
            -a0 * tau.sin() + self.rate * c[0],
            a0 * tau.cos() + self.rate * c[1],
        ]
    }

    /// Envelope normal: perpendicular to the centre's path, away from the
    /// cutter's centre.
    fn normal(&self, tau: f64) -> P {
        let v = self.velocity(tau);
        let l = length(v);
        let n = [-v[1] / l, v[0] / l];
        let c = self.centre(tau);
        let a0 = self.centre_distance;
        let o = [a0 * tau.cos(), a0 * tau.sin()];
        if n[0] * (c[0] - o[0]) + n[1] * (c[1] - o[1]) > 0.0 {
            n
        } else {
            [-n[0], -n[1]]
        }
    }

    /// Point of the envelope (the ring's fillet).
    fn point(&self, tau: f64) -> P {
        let (c, n) = (self.centre(tau), self.normal(tau));
        let rho = self.rounding.radius;
        [c[0] + rho * n[0], c[1] + rho * n[1]]
    }

    /// Contact direction on the rounding, in the cutter's frame.
    fn contact(&self, tau: f64) -> f64 {
        let n = rotate(self.normal(tau), -self.rate * tau);
        n[1].atan2(n[0])
    }

    /// The roll positions where the contact leaves the rounding for the tip
    /// circle (the root) and for the flank (the form point), stepping by
    /// `step`. The contact sits on the tip circle when the tooth is centred
    /// on the line of centres (tau near 0), and moves towards the flank as
    /// the cutter rolls on one way: the tip contact nearest 0, then the
    /// first flank contact from there in the direction the contact moves.
    fn fillet_ends(&self, step: f64) -> Result<(f64, f64), InternalError> {
        let crossing = |target: f64, from: f64, dir: f64| -> Option<f64> {
            let g = |t: f64| turn(target, self.contact(t));
            let mut t = from;
            for _ in 0..40_000 {
                let next = t + dir * step;
                let (a, b) = (g(t), g(next));
                if (a <= 0.0) != (b <= 0.0) && (a - b).abs() < PI {
                    return Some(bisect(&g, t.min(next), t.max(next)));
                }
                t = next;
            }
            None
        };
        let (tip, flank) = (self.rounding.tip_direction, self.rounding.flank_direction);
        let t_root = [1.0, -1.0]
            .iter()
            .filter_map(|&d| crossing(tip, 0.0, d))
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .ok_or(InternalError::CutterPointed)?;
        let towards = {
            let (ahead, behind) = (self.contact(t_root + step), self.contact(t_root - step));
            if turn(ahead, flank).abs() < turn(behind, flank).abs() {
                1.0
            } else {
                -1.0
            }
        };
        let t_flank = crossing(flank, t_root + towards * step, towards)
            .ok_or(InternalError::CutterPointed)?;
        Ok((t_root, t_flank))
    }
}

/// Arc of radius `r` about the origin from polar angle `from` to `to`.
fn arc(r: f64, from: f64, to: f64) -> BulgePolyline {
    BulgePolyline {
        points: vec![
            [r * from.cos(), r * from.sin()],
            [r * to.cos(), r * to.sin()],
        ],
        bulges: vec![((to - from) / 4.0).tan(), 0.0],
    }
}

/// One tooth space as polar angle grows, from the upper halves of its
/// `fillet` (root -> form) and `involute` (tip -> form): lower flank (tip
/// -> form), lower fillet (form -> root), root arc on `root_radius` over
/// +-`root_half_angle`, upper fillet, upper flank (form -> tip).
fn space_outline(
    involute: &BulgePolyline,
    fillet: &BulgePolyline,
    root_radius: f64,
    root_half_angle: f64,
) -> BulgePolyline {
    let mut space = involute.mirrored();
    space.append(&fillet.mirrored().reversed());
    space.append(&arc(root_radius, -root_half_angle, root_half_angle));
    space.append(fillet);
    space.append(&involute.reversed());
    space
}

/// The closed contour of `teeth` copies of `space`, each followed by the
/// tooth tip land on `tip_radius` to the next (the space's flanks end at
/// +-`tip_half_angle`).
fn toothed_contour(
    space: &BulgePolyline,
    teeth: usize,
    tip_radius: f64,
    tip_half_angle: f64,
) -> BulgePolyline {
    let step = 2.0 * PI / teeth as f64;
    let mut toothed = BulgePolyline::default();
    for k in 0..teeth {
        let phi = step * k as f64;
        let placed = BulgePolyline {
            points: space.points.iter().map(|&p| rotate(p, phi)).collect(),
            bulges: space.bulges.clone(),
        };
        toothed.append(&placed);
        toothed.append(&arc(
            tip_radius,
            phi + tip_half_angle,
            phi + step - tip_half_angle,
        ));
    }
    toothed.close()
}

/// Generate the ring.
pub fn generate(s: &InternalSpec) -> Result<InternalGear, InternalError> {
    let m = s.module;
    let z = s.teeth as f64;
    let alpha = s.pressure_angle;
    let r2 = m * z / 2.0;
    let rb2 = r2 * alpha.cos();
    let ra2 = r2 - s.addendum * m;
    if ra2 <= rb2 {
        return Err(InternalError::TipInsideBase {
            tip: ra2,
            base: rb2,
        });
    }
    let r0 = m * s.cutter_teeth as f64 / 2.0;
    let a0 = generating_centre_distance(s);
    let rf2 = a0 + r0 + s.dedendum * m;
    // The ring's tooth-space width on its pitch circle.
    let ring_space = s.space_width + 2.0 * s.shift * m * alpha.tan();
    let envelope = FilletEnvelope {
        centre_distance: a0,
        rate: -(r2 - r0) / r0,
        rounding: rounding(s)?,
    };
    let (t_root, t_flank) = envelope.fillet_ends(PI / z / 2000.0)?;
    let root_point = envelope.point(t_root);
    let root_half_angle = root_point[1].atan2(root_point[0]);
    if root_half_angle < 0.0 || (length(root_point) - rf2).abs() > FILLET_JOIN {
        return Err(InternalError::FilletMismatch {
            gap: (length(root_point) - rf2).abs(),
        });
    }
    let form = envelope.point(t_flank);
    let form_radius = length(form);
    let h_form = half_angle(ring_space, r2, rb2, form_radius);
    let gap = form_radius * turn(h_form, form[1].atan2(form[0])).abs();
    if gap > FILLET_JOIN {
        return Err(InternalError::FilletMismatch { gap });
    }
    // One space's upper half: the fillet from the root to the form point
    // (whichever way tau runs), the involute from the tip to the form
    // circle parameterised by its roll angle (smooth at every radius;
    // arcfit runs with the parameter growing).
    let tol = s.tolerance;
    let along = |u: f64| envelope.point(t_root + u * (t_flank - t_root));
    let fillet = arcfit::fit(&along, 0.0, 1.0, &[], tol);
    let flank = |r: f64| -> P {
        let h = half_angle(ring_space, r2, rb2, r);
        [r * h.cos(), r * h.sin()]
    };
    let roll = |r: f64| ((r / rb2).powi(2) - 1.0).max(0.0).sqrt();
    let by_roll = |u: f64| flank(rb2 * (1.0 + u * u).sqrt());
    let involute = arcfit::fit(&by_roll, roll(ra2), roll(form_radius), &[], tol);
    let space = space_outline(&involute, &fillet, rf2, root_half_angle);
    let h_tip = half_angle(ring_space, r2, rb2, ra2);
    Ok(InternalGear {
        toothed: toothed_contour(&space, s.teeth, ra2, h_tip),
        pitch_radius: r2,
        base_radius: rb2,
        tip_radius: ra2,
        root_radius: rf2,
        form_radius,
        root_half_angle,
        space_width: ring_space,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring() -> InternalSpec {
        InternalSpec {
            teeth: 90,
            module: 1.25,
            pressure_angle: 20f64.to_radians(),
            addendum: 1.0,
            dedendum: 1.25,
            tip_radius: 0.25,
            cutter_teeth: 24,
            space_width: PI * 1.25 / 2.0,
            shift: 0.0,
            tolerance: 1e-4,
        }
    }

    #[test]
    fn ring_radii_and_closed_contour() {
        let g = generate(&ring()).unwrap();
        assert!((g.pitch_radius - 56.25).abs() < 1e-12);
        assert!((g.root_radius - 57.8125).abs() < 1e-12);
        assert!(g.form_radius > g.pitch_radius && g.form_radius < g.root_radius);
        assert!(g.toothed.signed_area() > 0.0);
        // Every point between the tip and the root circles.
        for p in arcfit::sample(&g.toothed, 8) {
            let r = length(p);
            assert!(r > g.tip_radius - 1e-6 && r < g.root_radius + 1e-6, "{r}");
        }
    }

    #[test]
    fn khk_rules_change_sign_where_the_teeth_difference_gets_too_small() {
        // Ring of 60 teeth, m = 2, tip radius 58.28; pinions with tip
        // z1 + 2: KHK's trochoid margin is positive for 52 and negative
        // for 53, where its tip circle still crosses the ring's.
        let alpha = 20f64.to_radians();
        let rules = |z1: usize| {
            let line = LineOfAction {
                ring_base: 60.0 * alpha.cos(),
                pinion_base: z1 as f64 * alpha.cos(),
                centre_distance: (60 - z1) as f64,
                pressure_angle: alpha,
            };
            line.interference((z1, 60), z1 as f64 + 2.0, 58.28)
        };
        let (clear, tight) = (rules(52), rules(53));
        assert!(clear.trochoid > 0.0 && clear.clears(), "{clear:?}");
        assert!(tight.trochoid < 0.0 && !tight.clears(), "{tight:?}");
        // 59 teeth at a = 1: the tip circle (61) encloses the ring's.
        let all_round = rules(59);
        assert!(all_round.trochoid.is_nan() && all_round.tip_overlap.0 > 0.0);
        let x = tip_circles_crossing(8.0, 54.0, 58.28).unwrap();
        assert!((length(x) - 58.28).abs() < 1e-9);
        assert!((length([x[0] - 8.0, x[1]]) - 54.0).abs() < 1e-9);
    }

    #[test]
    fn the_cutter_search_stops_at_the_first_cutter_reaching_the_radius() {
        let s = ring();
        let search = CutterSearch {
            teeth: (24, 60),
            tip_caps: &[0.25],
            tip_share: Some(0.9),
        };
        let form = |n: usize| {
            generate(&InternalSpec {
                cutter_teeth: n,
                ..s
            })
            .unwrap()
            .form_radius
        };
        let (cut, cutter) = cut_reaching(&s, form(30) - 1e-9, &search);
        assert_eq!(cutter.cutter_teeth, 30);
        assert_eq!(cut.unwrap().form_radius, form(30));
        // Out of reach: the highest form circle of those tried.
        let (cut, cutter) = cut_reaching(&s, s.module * 1e3, &search);
        let best = (24..=60).step_by(2).map(form).fold(0.0, f64::max);
        assert_eq!(cut.unwrap().form_radius, best);
        assert!(cutter.cutter_teeth >= 24);
    }
}
