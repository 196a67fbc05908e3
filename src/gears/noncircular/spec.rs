//! The parameters of a non-circular pair: rack, backlash, body, bore and
//! the verification limits.

/// Non-circular pair parameters (Tables 7.3/7.4) and the tooth, body and
/// verification assumptions the thesis does not give.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSpec {
    /// Centre distance a12, mm.
    pub center_distance: f64,
    /// Module, mm.
    pub module: f64,
    /// Basic-rack pressure angle, rad.
    pub pressure_angle: f64,
    /// Addendum coefficient ha*.
    pub addendum: f64,
    /// Dedendum coefficient hf*.
    pub dedendum: f64,
    /// Cutter tip radius coefficient rho*.
    pub tip_radius: f64,
    /// Normal backlash of the pair jn, mm (shared by tooth thinning).
    pub normal_backlash: f64,
    /// Face width, mm.
    pub face_width: f64,
    /// Radius of the body arc behind the teeth, mm.
    pub body_radius: f64,
    /// Bore diameter, mm.
    pub bore_diameter: f64,
    /// Keyway width, mm.
    pub keyway_width: f64,
    /// Keyway depth beyond the bore, mm.
    pub keyway_depth: f64,
    /// Pitches of pitch curve beyond each end of travel.
    pub extension_pitches: f64,
    /// Arc-fitting tolerance of tooth outlines, mm.
    pub outline_tolerance: f64,
    /// Drive angles of the mesh simulation.
    pub mesh_steps: usize,
    /// Largest transmission error allowed, deg.
    pub max_transmission_error_deg: f64,
    /// Largest working pressure angle allowed, rad.
    pub max_pressure_angle: f64,
    /// Smallest contact ratio allowed.
    pub min_contact_ratio: f64,
    /// Smallest tip thickness, as a multiple of the module.
    pub min_tip_thickness: f64,
}

impl PairSpec {
    /// The documented defaults (docs/design-file.md) for a centre distance
    /// and module.
    pub fn with_defaults(center_distance: f64, module: f64) -> Self {
        PairSpec {
            center_distance,
            module,
            pressure_angle: 20f64.to_radians(),
            addendum: 1.0,
            dedendum: 1.25,
            tip_radius: 0.38,
            normal_backlash: 0.1,
            face_width: 20.0,
            body_radius: 35.0,
            bore_diameter: 25.0,
            keyway_width: 8.0,
            keyway_depth: 3.3,
            extension_pitches: 2.5,
            outline_tolerance: 1e-4,
            mesh_steps: 2001,
            max_transmission_error_deg: 1e-4,
            max_pressure_angle: 35f64.to_radians(),
            min_contact_ratio: 1.1,
            min_tip_thickness: 0.25,
        }
    }
}
