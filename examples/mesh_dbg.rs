use ackerforge::build::assemble;
use ackerforge::design::Design;
use ackerforge::gears::noncircular::curve::{ArcLengthCurve, Member};
use ackerforge::gears::noncircular::mesh::{simulate, overlaps_at, Contour, MeshSettings};
use ackerforge::gears::noncircular::outline::{sector, BodySpec};
use ackerforge::gears::noncircular::teeth::{Generator, Thinning};
use ackerforge::gears::rack::BasicRack;
fn main() {
    let design = Design::load(std::path::Path::new("templates/terrain-vehicle.toml")).unwrap();
    let b = assemble(&design).unwrap();
    let pair = &b.analysis.pairs[0];
    let a: f64 = std::env::args().nth(2).map(|x| x.parse().unwrap()).unwrap_or(200.0);
    let thin: f64 = std::env::args().nth(1).map(|x| x.parse().unwrap()).unwrap_or(0.0);
    let tol: f64 = std::env::args().nth(3).map(|x| x.parse().unwrap()).unwrap_or(1e-4);
    let t = pair.law.theta_max();
    let build = |tp: [f64; 2], tn: [f64; 2]| -> Vec<Contour> {
        let mut outs = vec![];
        for (i, (member, tooth)) in [(Member::Drive, true), (Member::Driven, false)].into_iter().enumerate() {
            let curve = ArcLengthCurve::new(&pair.law, 200.0, member, -t - 0.5, t + 0.5);
            let g = Generator::new(&curve, BasicRack::iso53a(3.0), tooth, Thinning { plus_flank: tp[i], minus_flank: tn[i] }).unwrap();
            let (lo, hi) = (curve.arc_at(-t) - 2.5 * 9.42, curve.arc_at(t) + 2.5 * 9.42);
            let body = BodySpec { body_radius: 40.0, bore_radius: 12.5, key_width: 8.0, key_depth: 3.3, key_angle: 0.0 };
            outs.push(Contour::new(&sector(&g, lo, hi, &body, tol).unwrap().outline));
        }
        outs
    };
    let st = MeshSettings { center_distance: a, theta_range: (-t, t), steps: 2001, window: 10.0, search: 0.02, cluster: 3.0, contact_tolerance: 1e-7 };
    let f = |v: Vec<f64>| (v.iter().cloned().fold(f64::INFINITY, f64::min).to_degrees(), v.iter().cloned().fold(f64::NEG_INFINITY, f64::max).to_degrees());
    for (name, tp, tn, start) in [("sym", [thin, thin], [thin, thin], 0.0), ("F-", [0.0, thin * 2.0], [thin * 2.0, 0.0], -1e-5), ("B+", [thin * 2.0, 0.0], [0.0, thin * 2.0], 1e-5)] {
        let outs = build(tp, tn);
        let t0 = std::time::Instant::now();
        let steps = simulate(&outs[0], &outs[1], &pair.law, &st, start);
        println!("{name}: sim {:?}", t0.elapsed());
        println!("  fwd-psi {:?}", f(steps.iter().map(|s| s.forward - s.psi).collect()));
        println!("  back-psi {:?}", f(steps.iter().map(|s| s.back - s.psi).collect()));
        println!("  crossings {} contacts fwd mean {:.3}", steps.iter().map(|s| s.crossings).sum::<usize>(), steps.iter().map(|s| s.contacts_forward).sum::<usize>() as f64 / steps.len() as f64);
        if name == "sym" {
            let s0 = &steps[1000];
            println!("  overlap at fwd+1e-6: {} at fwd-1e-6: {}", overlaps_at(&outs[0], &outs[1], &pair.law, &st, s0.theta, s0.forward - s0.psi + 1e-6), overlaps_at(&outs[0], &outs[1], &pair.law, &st, s0.theta, s0.forward - s0.psi - 1e-6));
        }
    }
}
