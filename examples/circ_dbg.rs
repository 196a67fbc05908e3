use ackerforge::gears::noncircular::curve::{ArcLengthCurve, Member};
use ackerforge::gears::noncircular::mesh::{simulate, MeshSettings};
use ackerforge::gears::noncircular::outline::{sector, BodySpec};
use ackerforge::gears::noncircular::teeth::Generator;
use ackerforge::gears::noncircular::ConstantRatio;
use ackerforge::gears::rack::BasicRack;
fn main() {
    let k: f64 = std::env::args().nth(1).map(|x| x.parse().unwrap()).unwrap_or(1.0);
    let law = ConstantRatio(k);
    let t = 0.6;
    let mut outs = vec![];
    for (member, tooth) in [(Member::Drive, true), (Member::Driven, false)] {
        let curve = ArcLengthCurve::new(&law, 200.0, member, -t - 0.5, t + 0.5);
        let g = Generator::new(&curve, BasicRack::iso53a(3.0), tooth, 0.0).unwrap();
        let (lo, hi) = (curve.arc_at(-t) - 2.5 * 9.42, curve.arc_at(t) + 2.5 * 9.42);
        let body = BodySpec { body_radius: 40.0, bore_radius: 12.5, key_width: 8.0, key_depth: 3.3, key_angle: 0.0 };
        outs.push(sector(&g, lo, hi, &body, 1e-5).unwrap());
    }
    let st = MeshSettings { center_distance: 200.0, theta_range: (-t, t), steps: 2001, window: 12.0, search: 0.02, cluster: 3.0, contact_tolerance: 1e-7 };
    let steps = simulate(&outs[0].outline, &outs[1].outline, &law, &st);
    let f = |v: Vec<f64>| (v.iter().cloned().fold(f64::INFINITY, f64::min).to_degrees(), v.iter().cloned().fold(f64::NEG_INFINITY, f64::max).to_degrees());
    println!("fwd {:?}", f(steps.iter().map(|s| s.gap_forward).collect()));
    println!("back {:?}", f(steps.iter().map(|s| s.gap_back).collect()));
}
