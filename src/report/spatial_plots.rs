//! Plots of the spatial sweep against wheel travel: camber and toe change
//! (bump steer), caster and kingpin inclination, the wheel centre's path,
//! track change and roll-centre height, spring length and motion ratio.

use super::svg::{render, Chart, Series};
use crate::pipeline::analysis::spatial::SpatialAnalysis;
use crate::suspension::spatial::figures::Figures;

fn series(name: &str, a: &SpatialAnalysis, y: impl Fn(&Figures) -> Option<f64>) -> Series {
    Series {
        name: name.into(),
        points: a
            .poses
            .iter()
            .zip(&a.figures)
            .filter_map(|(p, f)| y(f).map(|v| (p.driver, v)))
            .collect(),
    }
}

/// The spatial plots as (file name, SVG text); `wheel_centre` is the
/// wheel centre's point index.
pub fn plots(a: &SpatialAnalysis, wheel_centre: usize) -> Vec<(String, String)> {
    let rest_x = a.rest.points[wheel_centre][0];
    let chart = |name: &str, title: &str, y: &str, series: Vec<Series>| {
        let series: Vec<Series> = series
            .into_iter()
            .filter(|s| !s.points.is_empty())
            .collect();
        (!series.is_empty()).then(|| {
            (
                name.to_string(),
                render(&Chart {
                    title,
                    x_label: "wheel-centre z (mm)",
                    y_label: y,
                    series,
                    equal_aspect: false,
                    y_clip: None,
                }),
            )
        })
    };
    [
        chart(
            "spatial-camber-toe.svg",
            "Camber change and bump steer (toe change) against travel, in space",
            "deg (camber + top outboard, toe + toe-in)",
            vec![
                series("camber change", a, |f| Some(f.camber_change.to_degrees())),
                series("toe change (bump steer)", a, |f| {
                    Some(f.toe_change.to_degrees())
                }),
            ],
        ),
        chart(
            "spatial-caster-kingpin.svg",
            "Caster and kingpin inclination against travel, in space",
            "deg",
            vec![
                series("caster", a, |f| f.caster.map(f64::to_degrees)),
                series("kingpin inclination", a, |f| {
                    f.kingpin_inclination.map(f64::to_degrees)
                }),
            ],
        ),
        chart(
            "spatial-wheel-centre.svg",
            "Wheel-centre motion from rest against travel, in space",
            "mm",
            vec![
                series("lateral, + outboard", a, |f| Some(f.wheel_centre_lateral)),
                series("longitudinal, + forward", a, |f| {
                    Some(f.wheel_centre[0] - rest_x)
                }),
            ],
        ),
        chart(
            "spatial-track-roll-centre.svg",
            "Track change, scrub radius and roll-centre height against travel, in space",
            "mm",
            vec![
                series("track change", a, |f| Some(f.track_change)),
                series("scrub radius", a, |f| f.scrub_radius),
                series("roll-centre height", a, |f| Some(f.roll_centre_height)),
            ],
        ),
        chart(
            "spatial-spring.svg",
            "Spring length against travel, in space",
            "Ls (mm)",
            vec![series("spring length", a, |f| f.spring_length)],
        ),
        chart(
            "spatial-motion-ratio.svg",
            "Motion ratio dLs/dz against travel, in space",
            "dLs/dz",
            vec![series("motion ratio", a, |f| f.motion_ratio)],
        ),
    ]
    .into_iter()
    .flatten()
    .collect()
}
