//! Where the teeth of a drawn round gear are: the phase of the outline's
//! radius over the polar angle at the tooth frequency.

use super::arcfit::BulgePolyline;

/// Polar angle of a tooth centre of the round gear of `teeth` teeth
/// centred at the origin whose closed `outline` is drawn, rad, in
/// (-pi / teeth, pi / teeth]: from the phase of the `teeth`-th harmonic of
/// the outline's radius over the polar angle (each tooth is a bump of the
/// radius, symmetric about its centre). Either sense of traversal.
pub fn tooth_centre_angle(outline: &BulgePolyline, teeth: usize) -> f64 {
    let z = teeth as f64;
    let points = outline.sample_closed(1e-5);
    let (mut re, mut im) = (0.0, 0.0);
    for i in 0..points.len() {
        let (p, q) = (points[i], points[(i + 1) % points.len()]);
        let (a, b) = (p[1].atan2(p[0]), q[1].atan2(q[0]));
        let step = (b - a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        let rho = 0.5 * (p[0].hypot(p[1]) + q[0].hypot(q[1]));
        let phi = a + 0.5 * step;
        re += rho * (z * phi).cos() * step.abs();
        im -= rho * (z * phi).sin() * step.abs();
    }
    let centre = -im.atan2(re) / z;
    let pitch = 2.0 * std::f64::consts::PI / z;
    centre - (centre / pitch).round() * pitch
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A star of `z` rounded teeth (radius 10 +- 1) with a tooth centred
    /// at `centre`, as a closed polyline of straight segments.
    fn star(z: usize, centre: f64, clockwise: bool) -> BulgePolyline {
        let n = 40 * z;
        let mut points: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                let r = 10.0 + (z as f64 * (t - centre)).cos().powi(3);
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        if clockwise {
            points.reverse();
        }
        BulgePolyline {
            bulges: vec![0.0; points.len()],
            points,
        }
    }

    #[test]
    fn finds_the_tooth_centre_of_odd_and_even_gears_either_way_round() {
        for (z, centre) in [(21, 0.0), (21, 0.05), (36, -0.03), (7, 0.4)] {
            let pitch = 2.0 * std::f64::consts::PI / z as f64;
            let expected = centre - (centre / pitch).round() * pitch;
            for clockwise in [false, true] {
                let found = tooth_centre_angle(&star(z, centre, clockwise), z);
                assert!((found - expected).abs() < 1e-7, "{z} {centre}: {found}");
            }
        }
    }
}
