//! The suspension's parts in 3D at one pose, as cylinders (pure geometry;
//! the B-rep and mesh builders turn each into a solid): link and arm tubes
//! between bushing eyes, the knuckle's upright, kingpin and stub axle, the
//! spring-damper's body and rod, the tyre and the rim.
//!
//! Frame: ISO 8855 (x forward, y left, z up) from the hardpoint frame by
//! x = x, y = -y, z = z (the thesis quarter at y < 0 is the left one).
//! Bodies whose joint points carry two x positions (front and rear pivots,
//! Table 5.11) are built twice, once in each plane; an arm from two x
//! positions to one is a wishbone of two legs. Eyes of the bodies pinned at
//! one joint are stacked side by side along x, centred on the joint.

use super::linkage::Body;
use super::spatial::model::{Joint, Model};
use super::{Pose, Suspension};
use std::collections::BTreeMap;

/// Owner of the tyre, rim and stub axle.
pub const WHEEL: &str = "wheel";
/// Owner of the spring-damper's body and rod.
pub const SPRING_DAMPER: &str = "spring-damper";

/// Sizes of the parts and the longitudinal positions of the hardpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct PartSizes {
    /// x of each hardpoint (one or two values), mm; others take `wheel_x`.
    pub x: BTreeMap<usize, Vec<f64>>,
    /// x of the wheel centre plane, mm.
    pub wheel_x: f64,
    /// Tube outer diameter and wall, mm.
    pub tube_diameter: f64,
    /// Tube wall, mm.
    pub tube_wall: f64,
    /// Eye (bushing housing) outer diameter, bore and length, mm.
    pub eye_diameter: f64,
    /// Eye bore, mm.
    pub eye_bore: f64,
    /// Eye length along x, mm.
    pub eye_length: f64,
    /// Kingpin and stub-axle diameter, mm.
    pub axle_diameter: f64,
    /// Spring-damper body diameter and length, rod diameter, mm.
    pub damper_body_diameter: f64,
    /// Body length, mm.
    pub damper_body_length: f64,
    /// Rod diameter, mm.
    pub damper_rod_diameter: f64,
    /// Rod length left inside the body at full extension, mm.
    pub damper_min_insertion: f64,
    /// Tyre outer diameter and width, rim diameter, mm.
    pub tyre_diameter: f64,
    /// Tyre width, mm.
    pub tyre_width: f64,
    /// Rim (bead seat) diameter, mm.
    pub rim_diameter: f64,
    /// Rim shell thickness, mm.
    pub rim_thickness: f64,
}

/// What a cylinder is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartKind {
    /// A link or arm tube.
    Tube,
    /// A bushing eye.
    Eye,
    /// The kingpin (solid).
    Kingpin,
    /// The stub axle (solid).
    StubAxle,
    /// Spring-damper body (solid).
    DamperBody,
    /// Spring-damper rod (solid).
    DamperRod,
    /// The tyre.
    Tyre,
    /// The rim.
    Rim,
}

impl PartKind {
    /// Manifest kind.
    pub fn id(self) -> &'static str {
        match self {
            PartKind::Tube => "suspension-tube",
            PartKind::Eye => "suspension-eye",
            PartKind::Kingpin => "suspension-kingpin",
            PartKind::StubAxle => "suspension-stub-axle",
            PartKind::DamperBody => "suspension-damper-body",
            PartKind::DamperRod => "suspension-damper-rod",
            PartKind::Tyre => "suspension-tyre",
            PartKind::Rim => "suspension-rim",
        }
    }
}

/// A hollow (or solid, inner radius 0) cylinder from `start` to `end`.
#[derive(Debug, Clone, PartialEq)]
pub struct Cylinder {
    /// Part identifier.
    pub id: String,
    /// What it is.
    pub kind: PartKind,
    /// Axis start, ISO frame, mm.
    pub start: [f64; 3],
    /// Axis end, mm.
    pub end: [f64; 3],
    /// Outer radius, mm.
    pub outer_radius: f64,
    /// Inner radius (0: solid), mm.
    pub inner_radius: f64,
    /// What carries it: a body's name, `wheel` (tyre, rim, stub axle) or
    /// `spring-damper`.
    pub owner: String,
    /// Whether it turns with the wheel about the kingpin when steered.
    pub steered: bool,
}

impl Cylinder {
    /// Axis length, mm.
    pub fn length(&self) -> f64 {
        norm(sub3(self.end, self.start))
    }
}

/// A layout that cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub enum LayoutError {
    /// A tube is shorter than one tube diameter between its eyes.
    TubeTooShort {
        /// Body.
        body: String,
        /// End points.
        ends: (String, String),
        /// Tube length between the eyes, mm.
        length: f64,
        /// Length needed, mm.
        needed: f64,
    },
    /// A tube's end overhangs its eye along the eye's axis.
    TubeOffEye {
        /// Body.
        body: String,
        /// The joint.
        point: String,
        /// Eye length the tube end needs, mm.
        needed: f64,
    },
    /// The damper body length does not fit the spring's travel.
    DamperDoesNotFit {
        /// Allowed body length range, mm (empty when lo > hi).
        range: (f64, f64),
    },
}

impl std::fmt::Display for LayoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LayoutError::TubeTooShort { body, ends, length, needed } => write!(
                f,
                "body `{body}`: the tube from {} to {} is {length:.1} mm between its eyes, shorter than one tube diameter ({needed:.1} mm)",
                ends.0, ends.1
            ),
            LayoutError::TubeOffEye { body, point, needed } => write!(
                f,
                "body `{body}`: at {point} the tube's end overhangs its eye along x; the eye must be at least {needed:.1} mm long"
            ),
            LayoutError::DamperDoesNotFit { range } => write!(
                f,
                "a damper body that keeps the rod inserted at full extension and clear of the top at full compression must be {:.1} .. {:.1} mm long",
                range.0, range.1
            ),
        }
    }
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn along(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    let d = sub3(b, a);
    let l = norm(d);
    [
        a[0] + d[0] * t / l,
        a[1] + d[1] * t / l,
        a[2] + d[2] * t / l,
    ]
}

/// ISO point of a hardpoint-frame (y, z) at longitudinal position x.
fn iso(x: f64, p: [f64; 2]) -> [f64; 3] {
    [x, -p[0], p[1]]
}

/// Where the layout finds the hardpoints.
pub trait Locate {
    /// Hardpoint `p` in its joint plane at longitudinal position `x`, ISO,
    /// mm.
    fn at(&self, p: usize, x: f64) -> [f64; 3];
    /// Unit direction of the pin axis at joint point `p` (its eyes' axis).
    fn axis(&self, p: usize) -> [f64; 3];
    /// z of hardpoint `p` at the design pose, mm.
    fn design_z(&self, p: usize) -> f64;
}

/// The front view at a planar pose: every point at (x, -y, z), every pin
/// axis along x.
struct FrontView<'a> {
    s: &'a Suspension,
    pose: &'a Pose,
}

impl Locate for FrontView<'_> {
    fn at(&self, p: usize, x: f64) -> [f64; 3] {
        iso(x, self.pose.points[p])
    }

    fn axis(&self, _: usize) -> [f64; 3] {
        [1.0, 0.0, 0.0]
    }

    fn design_z(&self, p: usize) -> f64 {
        self.s.linkage.points[p].at[1]
    }
}

/// A spatial model's design pose. A hardpoint in a joint plane at x is
/// on its pin's axis (directed forward) (the line along x through it for a point without
/// one): where the axis crosses the plane x for a point `PartSizes::x`
/// lists, else (a point in the wheel plane, where the model puts it) as
/// far from the point as the plane from the wheel plane, measured in x;
/// an axis within 60 deg of normal to x measures that distance along
/// itself. The model's points are the linkage's, by index, then its added
/// ones.
pub struct InSpace<'a> {
    model: &'a Model,
    listed: Vec<usize>,
    wheel_x: f64,
    axes: BTreeMap<usize, [f64; 3]>,
}

impl<'a> InSpace<'a> {
    /// The design pose of `model` (the spatial model of a linkage with
    /// `linkage_points` points) with the joint planes of `sizes`.
    pub fn new(model: &'a Model, sizes: &PartSizes, linkage_points: usize) -> Self {
        let mut axes = BTreeMap::new();
        for j in &model.joints {
            let (p, d) = match *j {
                Joint::Revolute { axis: [p, q], .. }
                    if p < linkage_points && q >= linkage_points =>
                {
                    (p, sub3(model.points[q].at, model.points[p].at))
                }
                Joint::PointOnLine {
                    point, direction, ..
                } => (point, direction),
                _ => continue,
            };
            // Forward, as the front view's.
            let l = if d[0] < 0.0 { -norm(d) } else { norm(d) };
            axes.entry(p).or_insert([d[0] / l, d[1] / l, d[2] / l]);
        }
        InSpace {
            model,
            listed: sizes.x.keys().copied().collect(),
            wheel_x: sizes.wheel_x,
            axes,
        }
    }
}

impl Locate for InSpace<'_> {
    fn at(&self, p: usize, x: f64) -> [f64; 3] {
        let q = self.model.points[p].at;
        let from = if self.listed.contains(&p) {
            q[0]
        } else {
            self.wheel_x
        };
        if x == from {
            return q;
        }
        let d = self.axis(p);
        let t = if d[0].abs() >= 0.5 {
            (x - from) / d[0]
        } else {
            x - from
        };
        [q[0] + t * d[0], q[1] + t * d[1], q[2] + t * d[2]]
    }

    fn axis(&self, p: usize) -> [f64; 3] {
        self.axes.get(&p).copied().unwrap_or([1.0, 0.0, 0.0])
    }

    fn design_z(&self, p: usize) -> f64 {
        self.model.points[p].at[2]
    }
}

/// How far along a tube of radius `r` and direction `u` (unit) from an eye
/// centre the tube's end circle stays inside the eye's outer cylinder
/// (radius `eye_r`); `u_x = cos` is u's component along the eye's axis.
/// The end circle at distance t has its farthest point from the eye's
/// axis at sqrt(t^2 + r^2) while t |u_x| <= r s, and at t s + r |u_x|
/// beyond (s = sqrt(1 - u_x^2)); both grow with t, so the answer solves
/// one of them for `eye_r`.
fn buried_length(cos: f64, r: f64, eye_r: f64) -> f64 {
    if r >= eye_r {
        return 0.0;
    }
    let ux = cos.abs().min(1.0);
    let s = (1.0 - ux * ux).sqrt();
    let t = (eye_r * eye_r - r * r).sqrt();
    if t * ux <= r * s || s < 1e-12 {
        t
    } else {
        (eye_r - r * ux) / s
    }
}

/// Every part at the planar `pose`.
pub fn layout(
    s: &Suspension,
    pose: &Pose,
    sizes: &PartSizes,
    spring_range: (f64, f64),
) -> Result<Vec<Cylinder>, LayoutError> {
    layout_at(s, &FrontView { s, pose }, sizes, spring_range)
}

/// Every part with the hardpoints where `at` finds them.
pub fn layout_at(
    s: &Suspension,
    at: &dyn Locate,
    sizes: &PartSizes,
    spring_range: (f64, f64),
) -> Result<Vec<Cylinder>, LayoutError> {
    let eye_x = eye_positions(s, sizes);
    let mut out = eyes(s, at, sizes, &eye_x);
    for (b, body) in s.linkage.bodies.iter().enumerate() {
        if b != s.linkage.ground {
            out.extend(tubes(s, at, sizes, &eye_x, b, body)?);
        }
    }
    out.extend(kingpin_and_stub_axle(s, at, sizes));
    if let Some([e, f]) = s.roles.spring {
        let ends = (
            at.at(e, spring_mount_x(sizes, e)),
            at.at(f, spring_mount_x(sizes, f)),
        );
        out.extend(damper(ends, sizes, spring_range)?);
    }
    out.extend(tyre_and_rim(s, at, sizes));
    Ok(out)
}

/// The x of the joint plane a spring-damper end at point `p` sits in.
pub fn spring_mount_x(sizes: &PartSizes, p: usize) -> f64 {
    planes(sizes, p).first().copied().unwrap_or(sizes.wheel_x)
}

/// The x positions of point `p`'s joint planes (the wheel plane unless the
/// sizes give some).
fn planes(sizes: &PartSizes, p: usize) -> Vec<f64> {
    sizes
        .x
        .get(&p)
        .cloned()
        .unwrap_or_else(|| vec![sizes.wheel_x])
}

/// A part-id tag for the plane at `x`.
fn plane_tag(x: f64) -> String {
    format!("x{:.0}", x)
}

/// Per (body, point, plane index) the eye's x: the moving bodies pinned at
/// one joint stacked side by side, centred on the joint's plane.
type EyePositions = BTreeMap<(usize, usize, usize), f64>;

/// Where every moving body's eye at every joint plane sits along x.
fn eye_positions(s: &Suspension, sizes: &PartSizes) -> EyePositions {
    let l = &s.linkage;
    let mut eye_x = EyePositions::new();
    for j in &l.joints {
        let moving: Vec<usize> = j
            .bodies
            .iter()
            .copied()
            .filter(|&b| b != l.ground)
            .collect();
        for (k, &x0) in planes(sizes, j.point).iter().enumerate() {
            let n = moving.len() as f64;
            for (i, &b) in moving.iter().enumerate() {
                let offset = (i as f64 - (n - 1.0) / 2.0) * (sizes.eye_length + 2.0);
                eye_x.insert((b, j.point, k), x0 + offset);
            }
        }
    }
    eye_x
}

/// The bushing eyes, along their pins' axes.
fn eyes(s: &Suspension, at: &dyn Locate, sizes: &PartSizes, eye_x: &EyePositions) -> Vec<Cylinder> {
    let l = &s.linkage;
    let h = 0.5 * sizes.eye_length;
    eye_x
        .iter()
        .map(|(&(b, p, k), &x)| {
            let c = at.at(p, x);
            let a = at.axis(p);
            Cylinder {
                id: format!(
                    "{}-eye-{}-{}",
                    l.bodies[b].name,
                    l.points[p].name,
                    plane_tag(planes(sizes, p)[k])
                ),
                kind: PartKind::Eye,
                start: [c[0] - h * a[0], c[1] - h * a[1], c[2] - h * a[2]],
                end: [c[0] + h * a[0], c[1] + h * a[1], c[2] + h * a[2]],
                outer_radius: 0.5 * sizes.eye_diameter,
                inner_radius: 0.5 * sizes.eye_bore,
                owner: l.bodies[b].name.clone(),
                steered: false,
            }
        })
        .collect()
}

/// The far end of body `b`'s main member from its first point: the second
/// point on the knuckle (its upright), else the farthest joint point in
/// the front view.
fn main_member_end(
    s: &Suspension,
    at: &dyn Locate,
    sizes: &PartSizes,
    eye_x: &EyePositions,
    b: usize,
) -> usize {
    let body = &s.linkage.bodies[b];
    let from = body.points[0];
    if b == s.roles.knuckle {
        return body.points[1];
    }
    let front = |p: usize| at.at(p, planes(sizes, p)[0]);
    let d = |p: usize| {
        let (u, v) = (front(from), front(p));
        (u[1] - v[1]).hypot(u[2] - v[2])
    };
    body.points
        .iter()
        .copied()
        .filter(|&p| eye_x.contains_key(&(b, p, 0)))
        .filter(|&p| p != from)
        .max_by(|&x, &y| d(x).total_cmp(&d(y)))
        .unwrap_or(body.points[1])
}

/// Which planes of a member's two ends are joined, with `nf` and `nt`
/// planes at its ends: plane by plane, or one plane to each of the other's
/// (a wishbone's legs).
fn plane_pairs(nf: usize, nt: usize) -> Vec<(usize, usize)> {
    if nf == nt {
        (0..nf).map(|k| (k, k)).collect()
    } else if nt == 1 {
        (0..nf).map(|k| (k, 0)).collect()
    } else if nf == 1 {
        (0..nt).map(|k| (0, k)).collect()
    } else {
        (0..nf.min(nt)).map(|k| (k, k)).collect()
    }
}

/// Body `b`'s main member: one tube per joined pair of planes, each ending
/// where it meets the eyes, which it must not overhang.
fn tubes(
    s: &Suspension,
    at: &dyn Locate,
    sizes: &PartSizes,
    eye_x: &EyePositions,
    b: usize,
    body: &Body,
) -> Result<Vec<Cylinder>, LayoutError> {
    let l = &s.linkage;
    let name = |p: usize| l.points[p].name.clone();
    let eye_r = 0.5 * sizes.eye_diameter;
    let tube_r = 0.5 * sizes.tube_diameter;
    let from = body.points[0];
    let to = main_member_end(s, at, sizes, eye_x, b);
    let (xs_from, xs_to) = (planes(sizes, from), planes(sizes, to));
    let (nf, nt) = (xs_from.len(), xs_to.len());
    let mut out = Vec::new();
    for (kf, kt) in plane_pairs(nf, nt) {
        let xf = eye_x.get(&(b, from, kf)).copied().unwrap_or(xs_from[kf]);
        let xt = eye_x.get(&(b, to, kt)).copied().unwrap_or(xs_to[kt]);
        let (pa, pb) = (at.at(from, xf), at.at(to, xt));
        let d = sub3(pb, pa);
        let len = norm(d);
        let u = [d[0] / len, d[1] / len, d[2] / len];
        // The tube's direction along each end's eye axis.
        let ca = dot(u, at.axis(from));
        let cb = dot([-u[0], -u[1], -u[2]], at.axis(to));
        let ta = if eye_x.contains_key(&(b, from, kf)) {
            buried_length(ca, tube_r, eye_r)
        } else {
            0.0
        };
        let tb = if eye_x.contains_key(&(b, to, kt)) {
            buried_length(cb, tube_r, eye_r)
        } else {
            0.0
        };
        // The tube's end must also stay within the eye's length.
        let overhang = |t: f64, c: f64| 2.0 * ((t * c).abs() + tube_r * (1.0 - c * c).sqrt());
        for (t, c, p, has) in [(ta, ca, from, ta > 0.0), (tb, cb, to, tb > 0.0)] {
            let needed = overhang(t, c);
            if has && needed > sizes.eye_length + 1e-9 {
                return Err(LayoutError::TubeOffEye {
                    body: body.name.clone(),
                    point: name(p),
                    needed,
                });
            }
        }
        let length = len - ta - tb;
        if length < sizes.tube_diameter {
            return Err(LayoutError::TubeTooShort {
                body: body.name.clone(),
                ends: (name(from), name(to)),
                length,
                needed: sizes.tube_diameter,
            });
        }
        let suffix = if nf.max(nt) > 1 {
            let x = if nf > 1 { xs_from[kf] } else { xs_to[kt] };
            format!("-{}", plane_tag(x))
        } else {
            String::new()
        };
        out.push(Cylinder {
            id: format!("{}-tube{suffix}", body.name),
            kind: PartKind::Tube,
            start: along(pa, pb, ta),
            end: along(pb, pa, tb),
            outer_radius: tube_r,
            inner_radius: tube_r - sizes.tube_wall,
            owner: body.name.clone(),
            steered: false,
        });
    }
    Ok(out)
}

/// The knuckle's kingpin J-K and the stub axle, rigid on the knuckle: from
/// the kingpin axis' point at hub height in the design pose (the hardpoints
/// as given), carried with the knuckle, to the wheel centre (none without a
/// kingpin).
fn kingpin_and_stub_axle(s: &Suspension, at: &dyn Locate, sizes: &PartSizes) -> Vec<Cylinder> {
    let Some([j, k]) = s.roles.kingpin else {
        return Vec::new();
    };
    let l = &s.linkage;
    let knuckle = &l.bodies[s.roles.knuckle].name;
    let wx = sizes.wheel_x;
    let m = at.at(s.roles.wheel_centre, wx);
    let (pj, pk) = (at.at(j, wx), at.at(k, wx));
    let (dj, dk) = (at.design_z(j), at.design_z(k));
    let t = (at.design_z(s.roles.wheel_centre) - dk) / (dj - dk);
    let on_axis = [
        pk[0] + t * (pj[0] - pk[0]),
        pk[1] + t * (pj[1] - pk[1]),
        pk[2] + t * (pj[2] - pk[2]),
    ];
    vec![
        Cylinder {
            id: format!("{knuckle}-kingpin"),
            kind: PartKind::Kingpin,
            start: pk,
            end: pj,
            outer_radius: 0.5 * sizes.axle_diameter,
            inner_radius: 0.0,
            owner: knuckle.clone(),
            steered: false,
        },
        Cylinder {
            id: format!("{knuckle}-stub-axle"),
            kind: PartKind::StubAxle,
            start: on_axis,
            end: m,
            outer_radius: 0.5 * sizes.axle_diameter,
            inner_radius: 0.0,
            owner: WHEEL.into(),
            steered: true,
        },
    ]
}

/// The spring-damper between its ends `(pe, pf)` (ISO, mm): its body
/// from pf and its rod from pe, sized so the rod stays inserted over
/// `spring_range`.
pub fn damper(
    (pe, pf): ([f64; 3], [f64; 3]),
    sizes: &PartSizes,
    spring_range: (f64, f64),
) -> Result<[Cylinder; 2], LayoutError> {
    let (lo, hi) = spring_range;
    let body_range = (hi - lo + sizes.damper_min_insertion, lo);
    if sizes.damper_body_length < body_range.0 || sizes.damper_body_length > body_range.1 {
        return Err(LayoutError::DamperDoesNotFit { range: body_range });
    }
    let rod = hi - sizes.damper_body_length + sizes.damper_min_insertion;
    Ok([
        Cylinder {
            id: "damper-body".into(),
            kind: PartKind::DamperBody,
            start: pf,
            end: along(pf, pe, sizes.damper_body_length),
            outer_radius: 0.5 * sizes.damper_body_diameter,
            inner_radius: 0.0,
            owner: SPRING_DAMPER.into(),
            steered: false,
        },
        Cylinder {
            id: "damper-rod".into(),
            kind: PartKind::DamperRod,
            start: pe,
            end: along(pe, pf, rod),
            outer_radius: 0.5 * sizes.damper_rod_diameter,
            inner_radius: 0.0,
            owner: SPRING_DAMPER.into(),
            steered: false,
        },
    ])
}

/// Tyre and rim about the wheel axis: perpendicular, in the front view, to
/// the wheel plane through the contact point and the centre.
fn tyre_and_rim(s: &Suspension, at: &dyn Locate, sizes: &PartSizes) -> [Cylinder; 2] {
    let centre = at.at(s.roles.wheel_centre, sizes.wheel_x);
    let n = at.at(s.roles.contact, sizes.wheel_x);
    // The front view's (y, z) of the centre less the contact point.
    let w = [(-centre[1]) - (-n[1]), centre[2] - n[2]];
    let wl = w[0].hypot(w[1]);
    let axis = [w[1] / wl, -w[0] / wl];
    let dir = [0.0, -axis[0], axis[1]];
    let half = 0.5 * sizes.tyre_width;
    let ends = (
        [
            centre[0],
            centre[1] - half * dir[1],
            centre[2] - half * dir[2],
        ],
        [
            centre[0],
            centre[1] + half * dir[1],
            centre[2] + half * dir[2],
        ],
    );
    let rim_r = 0.5 * sizes.rim_diameter;
    [
        Cylinder {
            id: "tyre".into(),
            kind: PartKind::Tyre,
            start: ends.0,
            end: ends.1,
            outer_radius: 0.5 * sizes.tyre_diameter,
            inner_radius: rim_r,
            owner: WHEEL.into(),
            steered: true,
        },
        Cylinder {
            id: "rim".into(),
            kind: PartKind::Rim,
            start: ends.0,
            end: ends.1,
            outer_radius: rim_r,
            inner_radius: rim_r - sizes.rim_thickness,
            owner: WHEEL.into(),
            steered: true,
        },
    ]
}
