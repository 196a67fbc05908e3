//! The report's "Suspension in space" section: the spatial sweep's ranges
//! and its cross-checks.

use crate::design::SuspensionDesign;
use crate::pipeline::analysis::spatial::SpatialAnalysis;
use crate::suspension::spatial::figures::Figures;
use crate::suspension::spatial::optimise::{spans, Evaluation};
use std::fmt::Write;

fn range(a: &SpatialAnalysis, f: impl Fn(&Figures) -> Option<f64>) -> Option<(f64, f64)> {
    a.figures.iter().filter_map(f).fold(None, |r, v| {
        Some(match r {
            None => (v, v),
            Some((lo, hi)) => (f64::min(lo, v), f64::max(hi, v)),
        })
    })
}

/// Write the section.
pub fn section(w: &mut String, s: &SuspensionDesign, a: &SpatialAnalysis) {
    let source = if s.spatial.given {
        "the hardpoints of `[suspension.spatial]`"
    } else {
        "the front view mapped with every pivot axis along x"
    };
    let _ = writeln!(
        w,
        "\n## Suspension in space (ISO 8855)\n\n{} poses over z = {} .. {} mm from {source}, solved by Newton with continuation (body coordinates); natural coordinates agree to {:.1e} mm{}. Steering: {}.\n",
        a.figures.len(),
        s.travel[0],
        s.travel[1],
        a.formulation_difference,
        match a.planar_difference {
            Some(d) => format!("; every pivot axis runs along x and the front-view solver agrees to {d:.1e} mm"),
            None if s.spatial.tie_rod.is_some() => "; the wheel steers on its tie rod, so there is no planar comparison".into(),
            None => "; the pivot axes are not all along x, so there is no planar comparison".into(),
        },
        super::spatial_json::steering(s),
    );
    let _ = writeln!(w, "| figure over the travel | from | to |\n|---|---:|---:|");
    let deg = |v: Option<f64>| v.map(f64::to_degrees);
    let rows: [(&str, Option<(f64, f64)>); 12] = [
        ("camber (deg)", range(a, |f| Some(f.camber.to_degrees()))),
        (
            "bump steer, toe change (deg)",
            range(a, |f| Some(f.toe_change.to_degrees())),
        ),
        ("caster (deg)", range(a, |f| deg(f.caster))),
        (
            "kingpin inclination (deg)",
            range(a, |f| deg(f.kingpin_inclination)),
        ),
        ("scrub radius (mm)", range(a, |f| f.scrub_radius)),
        ("trail (mm)", range(a, |f| f.trail)),
        ("track change (mm)", range(a, |f| Some(f.track_change))),
        (
            "wheel-centre lateral motion (mm)",
            range(a, |f| Some(f.wheel_centre_lateral)),
        ),
        ("wheel-centre x (mm)", range(a, |f| Some(f.wheel_centre[0]))),
        (
            "roll-centre height (mm)",
            range(a, |f| Some(f.roll_centre_height)),
        ),
        ("spring length (mm)", range(a, |f| f.spring_length)),
        ("motion ratio dLs/dz", range(a, |f| f.motion_ratio)),
    ];
    for (name, r) in rows {
        if let Some((lo, hi)) = r {
            let _ = writeln!(w, "| {name} | {lo:.4} | {hi:.4} |");
        }
    }
    if let Some((initial, optimum)) = &a.table_5_12 {
        table_5_12(w, initial, optimum);
    }
}

/// The thesis' Table 5.12 optimum evaluated in this model.
fn table_5_12(w: &mut String, initial: &Evaluation, optimum: &Evaluation) {
    let reduction = if initial.objective > 0.0 {
        100.0 * (initial.objective - optimum.objective) / initial.objective
    } else {
        0.0
    };
    let _ = writeln!(
        w,
        "\n### The thesis' optimum (Table 5.12) in this model\n\nTable 5.12's b1..b24 moved the pivots as Table 5.11 defines them (20 mm x (b - 1) in y or z from these hardpoints); swept in 3D, the wheel centre's lateral range is {:.3} mm against {:.3} mm for these hardpoints ({reduction:.1} % less), with link lengths changed by up to {:.3} mm. `ackerforge optimise` minimises the same objective.\n\n| figure | unit | these hardpoints: range | Table 5.12: min .. max (range) |\n|---|---|---:|---:|",
        optimum.objective, initial.objective, optimum.link_change
    );
    let before = spans(&initial.figures);
    for s in spans(&optimum.figures) {
        let b = before.iter().find(|x| x.name == s.name);
        let _ = writeln!(
            w,
            "| {} | {} | {} | {:.3} .. {:.3} ({:.3}) |",
            s.name,
            s.unit,
            b.map_or("-".into(), |b| format!("{:.3}", b.max - b.min)),
            s.min + 0.0,
            s.max + 0.0,
            s.max - s.min
        );
    }
}

/// Write the joint-loads section.
pub fn loads_section(
    w: &mut String,
    s: &SuspensionDesign,
    a: &crate::pipeline::analysis::spatial::LoadsAnalysis,
) {
    let [fx, fy, fz] = s.loads.tyre_force;
    let _ = writeln!(
        w,
        "\n## Suspension joint loads\n\nTyre force ({fx}, {fy}, {fz}) N (x, y, z) at every pose of the sweep, held by the spring; reactions by virtual work from the spatial Jacobian, each link's free-body equilibrium to {:.1e} and the spring tension by power balance to {:.1e} (relative). The thesis gives Fw = 8461 N (3 g in bound, Table 5.5) and its joint reactions only as diagrams over time (Figs A.4-A.14), no numbers to compare with. Stress is the axial load on one tube of the link (the solids build two, front and rear, so it is conservative); the three-pin arms and the knuckle carry bending and are not assessed.\n\n| link | pins | length (mm) | max tension (N) | max compression (N) | max stress (MPa) | buckling margin |\n|---|---|---:|---:|---:|---:|---:|",
        a.equilibrium, a.power
    );
    for k in &a.links {
        let _ = writeln!(
            w,
            "| {} | {}-{} | {:.1} | {:.0} | {:.0} | {} | {} |",
            k.body,
            k.pins[0],
            k.pins[1],
            k.length,
            k.tension,
            k.compression,
            k.stress.map_or("-".into(), |v| format!("{v:.1}")),
            k.buckling_margin.map_or("-".into(), |m| if m.is_finite() {
                format!("{m:.1}")
            } else {
                "no compression".into()
            }),
        );
    }
}
