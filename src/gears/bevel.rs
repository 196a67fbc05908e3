//! Straight bevel gear pairs (Gleason system): cone angles, cone distance,
//! face width, long/short addendum, dedendum, face and root angles
//! (constant clearance), outside diameters, crown-to-crossing-point and
//! back-cone distances, virtual (Tredgold) spur gears, their undercut check
//! and contact ratio. Notation as KHK's "Gleason straight bevel gear"
//! table: working depth 2m, whole depth 2.188m.

use std::f64::consts::PI;

/// What a bevel pair is asked to be.
#[derive(Debug, Clone, PartialEq)]
pub struct BevelSpec {
    /// Pinion and gear teeth.
    pub teeth: [u32; 2],
    /// Module at the outer (heel) end, mm.
    pub module: f64,
    /// Pressure angle, rad.
    pub pressure_angle: f64,
    /// Shaft angle, rad.
    pub shaft_angle: f64,
    /// Face width, mm (None: the largest allowed, min(Re/3, 10 m)).
    pub face_width: Option<f64>,
}

/// One gear of the pair.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BevelGear {
    /// Teeth.
    pub teeth: u32,
    /// Pitch diameter, mm.
    pub pitch_diameter: f64,
    /// Pitch cone angle, rad.
    pub pitch_angle: f64,
    /// Addendum, mm.
    pub addendum: f64,
    /// Dedendum, mm.
    pub dedendum: f64,
    /// Dedendum angle, rad.
    pub dedendum_angle: f64,
    /// Addendum angle (the mate's dedendum angle: constant clearance), rad.
    pub addendum_angle: f64,
    /// Face (tip) cone angle, rad.
    pub face_angle: f64,
    /// Root cone angle, rad.
    pub root_angle: f64,
    /// Outside diameter, mm.
    pub outside_diameter: f64,
    /// Pitch apex to crown, mm.
    pub apex_to_crown: f64,
    /// Axial length of the face (crown to the inner edge of the face), mm.
    pub axial_face_width: f64,
    /// Inner outside diameter (at the toe), mm.
    pub inner_outside_diameter: f64,
    /// Virtual spur gear teeth z / cos(delta).
    pub virtual_teeth: f64,
    /// Undercut margin of the virtual gear: zv sin^2(a) / 2 - (2m - ha) / m
    /// (the generating rack reaches 2m - ha below the pitch line: the long
    /// addendum acts as a positive shift).
    pub undercut_margin: f64,
}

/// A designed pair.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BevelPair {
    /// Ratio z2 / z1.
    pub ratio: f64,
    /// Outer cone distance, mm.
    pub cone_distance: f64,
    /// Face width, mm.
    pub face_width: f64,
    /// Largest face width allowed, min(Re / 3, 10 m), mm.
    pub max_face_width: f64,
    /// Whole depth, mm.
    pub whole_depth: f64,
    /// Tip-to-root clearance with the mate, whole depth less working depth
    /// (constant heel to toe: each face cone is parallel to the mate's root
    /// cone), mm.
    pub clearance: f64,
    /// Pinion, gear.
    pub gears: [BevelGear; 2],
    /// Transverse contact ratio of the virtual spur pair.
    pub contact_ratio: f64,
}

/// Why a pair cannot be made.
#[derive(Debug, Clone, PartialEq)]
pub enum BevelError {
    /// The face width exceeds min(Re / 3, 10 m).
    FaceWidth {
        /// Asked.
        asked: f64,
        /// Allowed.
        allowed: f64,
    },
    /// A virtual gear undercuts.
    Undercut {
        /// Which (0 pinion, 1 gear).
        gear: usize,
        /// Virtual teeth.
        virtual_teeth: f64,
    },
}

impl std::fmt::Display for BevelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BevelError::FaceWidth { asked, allowed } => write!(
                f,
                "face width {asked} mm exceeds min(Re / 3, 10 m) = {allowed:.3} mm"
            ),
            BevelError::Undercut { gear, virtual_teeth } => write!(
                f,
                "the {} undercuts: its virtual spur gear has {virtual_teeth:.2} teeth, too few for its addendum",
                if *gear == 0 { "pinion" } else { "gear" }
            ),
        }
    }
}

/// Design a pair.
pub fn design(spec: &BevelSpec) -> Result<BevelPair, BevelError> {
    let [z1, z2] = spec.teeth.map(|z| z as f64);
    let (m, alpha, sigma) = (spec.module, spec.pressure_angle, spec.shaft_angle);
    let delta1 = sigma.sin().atan2(z2 / z1 + sigma.cos());
    let delta2 = sigma - delta1;
    let d = [m * z1, m * z2];
    let re = d[1] / (2.0 * delta2.sin());
    let max_face = (re / 3.0).min(10.0 * m);
    let b = spec.face_width.unwrap_or(max_face);
    if b > max_face + 1e-9 {
        return Err(BevelError::FaceWidth {
            asked: b,
            allowed: max_face,
        });
    }
    // Gleason long/short addendum (equal at 1:1).
    let ha2 = 0.54 * m + 0.46 * m / ((z2 * delta1.cos()) / (z1 * delta2.cos()));
    let ha1 = 2.0 * m - ha2;
    let h = 2.188 * m;
    let hf = [h - ha1, h - ha2];
    let theta_f = hf.map(|x| (x / re).atan());
    let theta_a = [theta_f[1], theta_f[0]];
    let deltas = [delta1, delta2];
    let ha = [ha1, ha2];
    let zs = [z1, z2];
    let gears: [BevelGear; 2] = std::array::from_fn(|k| {
        let delta = deltas[k];
        let face_angle = delta + theta_a[k];
        let root_angle = delta - theta_f[k];
        let outside = d[k] + 2.0 * ha[k] * delta.cos();
        let apex_to_crown = re * delta.cos() - ha[k] * delta.sin();
        let axial = b * face_angle.cos() / theta_a[k].cos();
        let inner = outside - 2.0 * b * face_angle.sin() / theta_a[k].cos();
        let zv = zs[k] / delta.cos();
        BevelGear {
            teeth: spec.teeth[k],
            pitch_diameter: d[k],
            pitch_angle: delta,
            addendum: ha[k],
            dedendum: hf[k],
            dedendum_angle: theta_f[k],
            addendum_angle: theta_a[k],
            face_angle,
            root_angle,
            outside_diameter: outside,
            apex_to_crown,
            axial_face_width: axial,
            inner_outside_diameter: inner,
            virtual_teeth: zv,
            undercut_margin: zv * alpha.sin().powi(2) / 2.0 - (2.0 * m - ha[k]) / m,
        }
    });
    for (k, g) in gears.iter().enumerate() {
        if g.undercut_margin < 0.0 {
            return Err(BevelError::Undercut {
                gear: k,
                virtual_teeth: g.virtual_teeth,
            });
        }
    }
    // Virtual spur pair at the outer end: radii r / cos(delta).
    let rv = [0.5 * d[0] / delta1.cos(), 0.5 * d[1] / delta2.cos()];
    let (rb, ra) = (rv.map(|r| r * alpha.cos()), [rv[0] + ha1, rv[1] + ha2]);
    let contact_ratio = ((ra[0].powi(2) - rb[0].powi(2)).sqrt()
        + (ra[1].powi(2) - rb[1].powi(2)).sqrt()
        - (rv[0] + rv[1]) * alpha.sin())
        / (PI * m * alpha.cos());
    Ok(BevelPair {
        ratio: z2 / z1,
        cone_distance: re,
        face_width: b,
        max_face_width: max_face,
        whole_depth: h,
        clearance: h - ha1 - ha2,
        gears,
        contact_ratio,
    })
}
