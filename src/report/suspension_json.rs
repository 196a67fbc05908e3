//! The `suspension` object of report.json: the sweep (thesis frame, mm and
//! deg), the drive-angle poses, the road-input instants and the summary.

use crate::design::SuspensionDesign;
use crate::pipeline::analysis::SuspensionAnalysis;
use crate::suspension::motion::Instant;
use crate::suspension::sweep::Figures;
use crate::suspension::{Pose, Suspension};
use serde_json::{json, Map, Value};

fn pose_json(m: &Suspension, pose: &Pose, f: &Figures, source: &str) -> Value {
    let mut o = Map::new();
    o.insert("source".into(), json!(source));
    for (a, v) in m.roles.angles.iter().zip(&pose.angles) {
        o.insert(a.name.clone(), json!(v.to_degrees()));
    }
    let centre = pose.points[m.roles.wheel_centre];
    o.insert("YM".into(), json!(centre[0]));
    o.insert("ZM".into(), json!(centre[1]));
    if let Some([e, _]) = m.roles.spring {
        o.insert("YE".into(), json!(pose.points[e][0]));
        o.insert("ZE".into(), json!(pose.points[e][1]));
    }
    o.insert("Ls".into(), json!(f.spring_length));
    o.insert("camber".into(), json!(f.camber.to_degrees()));
    o.insert("camber_change".into(), json!(f.camber_change.to_degrees()));
    o.insert(
        "kingpin_inclination".into(),
        json!(f.kingpin_inclination.map(f64::to_degrees)),
    );
    o.insert("kingpin_offset".into(), json!(f.kingpin_offset));
    o.insert("motion_ratio".into(), json!(f.motion_ratio));
    o.insert("lateral_centre".into(), json!(f.lateral_centre));
    o.insert("lateral_contact".into(), json!(f.lateral_contact));
    o.insert("roll_centre_height".into(), json!(f.roll_centre_height));
    let joints: Map<String, Value> = m
        .linkage
        .points
        .iter()
        .zip(&pose.points)
        .map(|(h, p)| (h.name.clone(), json!([p[0], p[1]])))
        .collect();
    o.insert("joints".into(), Value::Object(joints));
    Value::Object(o)
}

fn instant_json(m: &Suspension, i: &Instant) -> Value {
    let bodies: Vec<Value> = m
        .linkage
        .bodies
        .iter()
        .enumerate()
        .filter(|(b, _)| *b != m.linkage.ground)
        .zip(&i.bodies)
        .map(|((_, body), b)| {
            json!({
                "body": body.name,
                "angle_deg": b.angle.to_degrees(),
                "omega_deg_s": b.omega.to_degrees(),
                "epsilon_deg_s2": b.epsilon.to_degrees(),
                "centre_velocity_mm_s": b.velocity,
                "centre_acceleration_mm_s2": b.acceleration,
            })
        })
        .collect();
    json!({
        "t_s": i.t,
        "road_mm": i.road,
        "spring": i.spring.map(|[l, v, a]| json!({"Ls_mm": l, "vLs_mm_s": v, "aLs_mm_s2": a})),
        "bodies": bodies,
    })
}

/// The suspension object.
pub fn suspension_json(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Value {
    let m = &s.mechanism;
    let mut sweep: Vec<Value> = a
        .sweep
        .poses
        .iter()
        .zip(&a.sweep.figures)
        .map(|(p, f)| pose_json(m, p, f, "travel"))
        .collect();
    sweep.extend(
        a.drive
            .iter()
            .map(|(p, f)| pose_json(m, p, f, "drive-angle")),
    );
    json!({
        "frame": "hardpoint frame (thesis -yOz): y lateral, z up, origin at the wheel centre at rest; mm, deg",
        "iso_8855_mapping": "x_iso = x, y_iso = -y (this quarter is the left one, at y < 0), z_iso = z",
        "sign_conventions": {
            "camber": "positive with the wheel top outward (ISO 8855); eq 5.34 as printed has the opposite sign on this quarter; camber_change is camber minus camber at rest",
            "kingpin_inclination": "positive with the upper kingpin point inboard",
            "kingpin_offset": "at the ground line through the contact point, positive with the contact point outboard of the kingpin axis",
            "lateral": "wheel-centre / contact-point y motion from rest, positive outward",
            "motion_ratio": "dLs/dz (spring length per wheel-centre travel)",
        },
        "travel_mm": s.travel,
        "closed_form": m.closed.is_some(),
        "route_difference_mm": a.route_difference,
        "lateral_extent_mm": {"rebound": a.lateral.0, "bound": a.lateral.1},
        "thesis_table": s.thesis_table.map(|t| t.id()),
        "baseline": a.baseline.as_ref().map(|b| json!({
            "name": b.name,
            "file": s.baseline.as_ref().map(|x| x.file.clone()),
            "lateral_extent_mm": {"rebound": b.lateral.0, "bound": b.lateral.1},
        })),
        "sweep": sweep,
        "excitation": s.excitation.as_ref().map(|x| json!({
            "road_mm": x.road_text,
            "instants": a.instants.iter().map(|i| instant_json(m, i)).collect::<Vec<_>>(),
        })),
        "spatial": super::spatial_json::spatial_json(s, &a.spatial),
        "loads": a.loads.as_ref().map(|l| super::spatial_json::loads_json(s, l)),
    })
}
