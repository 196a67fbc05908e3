//! `limits.bump_steer_deg` of a spec (`[clearance.spec.limits]` or
//! `--spec`): the toe change of the spatial sweep from the design pose
//! held to [lo, hi] deg. A tie rod placed off the ideal arc steers the
//! wheel by about 13 deg over the travel: a tight limit fails, a loose one
//! passes, the template (no tie rod, every axis along x) passes the tight
//! one; a malformed limit is refused naming file, field and range (exit 2).

mod common;

use ackerforge::design::Design;
use ackerforge::pipeline::{analysis::Check, run, Outcome};

/// The template with a tie rod whose inner end is off the arc its outer
/// end follows (bump steer of about -13 deg), and `limits` added to its
/// `[clearance.spec.limits]`.
fn tie_rod_text(limits: &str) -> String {
    let text = common::template_with(
        "[suspension.loads]",
        "[suspension.spatial.tie_rod]\ninner = [1100.0, 351.0, -59.0]\nouter = [1100.0, 880.0, -340.0]\n\n[suspension.loads]",
    );
    with_limits(&text, limits)
}

fn with_limits(text: &str, limits: &str) -> String {
    let at = "[clearance.spec.limits]\n";
    assert!(text.contains(at), "template lacks {at:?}");
    text.replacen(at, &format!("{at}{limits}\n"), 1)
}

fn template_text() -> String {
    std::fs::read_to_string(common::template()).unwrap()
}

fn check<'a>(o: &'a Outcome, id: &str) -> &'a Check {
    o.checks
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no check {id}"))
}

/// Smallest and largest toe change of the outcome's spatial sweep, deg.
fn toe_span(o: &Outcome) -> (f64, f64) {
    let f = &o.analysis.suspension.as_ref().unwrap().spatial.figures;
    f.iter()
        .map(|f| f.toe_change.to_degrees())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

#[test]
fn the_tie_rod_design_fails_a_tight_limit_and_passes_a_loose_one() {
    let tight =
        run(&common::design_from(&tie_rod_text("bump_steer_deg = [-1.0, 1.0]")).unwrap()).unwrap();
    let (lo, hi) = toe_span(&tight);
    assert!(lo < -10.0, "the tie rod steers the wheel: {lo}");
    let min = check(&tight, "limits.bump-steer-min");
    let max = check(&tight, "limits.bump-steer-max");
    assert_eq!((min.value, max.value), (lo, hi));
    assert!(!min.pass, "{min:?}");
    assert!(max.pass, "{max:?}");
    assert!(min.description.contains("[suspension.spatial]"), "{min:?}");

    let loose = run(&common::design_from(&tie_rod_text("bump_steer_deg = [-20.0, 20.0]")).unwrap())
        .unwrap();
    assert!(check(&loose, "limits.bump-steer-min").pass);
    assert!(check(&loose, "limits.bump-steer-max").pass);
    assert_eq!(toe_span(&loose), (lo, hi));

    // The template, every pivot axis along x and no tie rod, does not steer.
    let plain = run(&common::design_from(&with_limits(
        &template_text(),
        "bump_steer_deg = [-1.0, 1.0]",
    ))
    .unwrap())
    .unwrap();
    let (a, b) = toe_span(&plain);
    assert!(a.abs() < 1e-6 && b.abs() < 1e-6, "{a} {b}");
    assert!(check(&plain, "limits.bump-steer-min").pass);
    assert!(check(&plain, "limits.bump-steer-max").pass);
}

#[test]
fn a_spec_file_limit_is_checked_and_an_absent_one_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("tight.toml");
    std::fs::write(
        &spec,
        "schema_version = 1\n[limits]\nbump_steer_deg = [-1.0, 1.0]\n",
    )
    .unwrap();
    let mut d = common::design_from(&tie_rod_text("")).unwrap();
    let without = run(&d).unwrap();
    assert!(!without
        .checks
        .iter()
        .any(|c| c.id.starts_with("limits.bump-steer")));
    d.set_spec_file(&spec).unwrap();
    let o = run(&d).unwrap();
    assert!(!check(&o, "limits.bump-steer-min").pass);
}

fn refusal_inline(limit: &str) -> String {
    let Err(e) = common::design_from(&tie_rod_text(limit)) else {
        panic!("{limit}: a refusal expected")
    };
    assert_eq!(e.exit_code(), 2);
    e.to_string()
}

#[test]
fn a_malformed_limit_is_refused_naming_file_field_and_range() {
    for (limit, allowed) in [
        ("bump_steer_deg = [1.0, -1.0]", "[lo, hi] with lo <= hi"),
        ("bump_steer_deg = [-1.0]", "[lo, hi] with lo <= hi"),
        ("bump_steer_deg = [-1.0, 90.0]", "[-45, 45] deg"),
        ("bump_steer_deg = 3.0", "sequence"),
    ] {
        let err = refusal_inline(limit);
        assert!(
            err.contains("test.toml")
                && err.contains("clearance.spec.limits.bump_steer_deg")
                && err.contains(allowed),
            "{limit}: {err}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("bad-spec.toml");
    std::fs::write(
        &spec,
        "schema_version = 1\n[limits]\nbump_steer_deg = [-50.0, 1.0]\n",
    )
    .unwrap();
    let mut d: Design = common::design_from(&template_text()).unwrap();
    let Err(e) = d.set_spec_file(&spec) else {
        panic!("a refusal expected")
    };
    assert_eq!(e.exit_code(), 2);
    let err = e.to_string();
    assert!(
        err.contains("bad-spec.toml")
            && err.contains("limits.bump_steer_deg")
            && err.contains("[-45, 45] deg"),
        "{err}"
    );
}
