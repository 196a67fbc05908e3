//! Mutations of every template: each scalar and array field found by
//! parsing the TOML is deleted, duplicated, given another type, set to
//! zero, negative, huge, non-finite, empty, and (for file references)
//! pointed at odd files holding a secret. Every mutant must be refused
//! (exit 2, the file and field named, what is allowed said, the output
//! directory unchanged) or succeed as a documented 0/1 with a complete
//! output set; never panic, abort, hang or echo a referenced file.
//!
//! Each mutant is first validated through the binary (`build` with
//! `--out` naming an existing file, which is refused only after the
//! design has been read and validated); mutants that pass are then built
//! in full into a directory holding a sentinel file. Templates with gear
//! sections take seconds per build, so at most [`HEAVY_BUILDS`] of their
//! valid mutants are built in full.

mod common;

use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};
use toml::{Table, Value};

/// A string that only the referenced files hold; it must never be printed.
const SECRET: &str = "ZQX-mutation-secret-41c7";

/// Longest a validation run may take.
const VALIDATE_LIMIT: Duration = Duration::from_secs(20);

/// Longest a full build may take.
const BUILD_LIMIT: Duration = Duration::from_secs(60);

/// Full builds of valid mutants per template with gear sections.
const HEAVY_BUILDS: usize = 2;

/// Field names that are file references, resolved against the design.
const PATH_FIELDS: [&str; 3] = ["baseline", "law_table", "stl"];

/// One step of a path to a field.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// One mutant design.
struct Case {
    template: String,
    what: String,
    text: String,
    /// Key names any of which the refusal must name.
    names: Vec<String>,
}

/// Paths of every leaf (scalar, or array not of tables) under `table`.
fn leaves(table: &Table, prefix: &[Step], out: &mut Vec<Vec<Step>>) {
    for (k, v) in table {
        let mut path = prefix.to_vec();
        path.push(Step::Key(k.clone()));
        match v {
            Value::Table(t) => leaves(t, &path, out),
            Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_table) => {
                for (i, e) in a.iter().enumerate() {
                    let mut p = path.clone();
                    p.push(Step::Index(i));
                    leaves(e.as_table().unwrap(), &p, out);
                }
            }
            _ => out.push(path),
        }
    }
}

/// The table holding the last step of `path` (a key), and that key.
fn parent<'t>(root: &'t mut Table, path: &[Step]) -> (&'t mut Table, String) {
    let mut table = root;
    let mut i = 0;
    while i + 1 < path.len() {
        let Step::Key(k) = &path[i] else {
            unreachable!()
        };
        let v = table.get_mut(k).unwrap();
        table = match path.get(i + 1) {
            Some(Step::Index(n)) if i + 2 < path.len() => {
                i += 1;
                v.as_array_mut().unwrap()[*n].as_table_mut().unwrap()
            }
            _ => v.as_table_mut().unwrap(),
        };
        i += 1;
    }
    let Step::Key(k) = &path[path.len() - 1] else {
        unreachable!()
    };
    (table, k.clone())
}

/// The TOML header of the table holding `path`'s last key, with the
/// index of that header among equal ones (arrays of tables).
fn header(path: &[Step]) -> Option<(String, usize)> {
    let keys: Vec<&str> = path[..path.len() - 1]
        .iter()
        .filter_map(|s| match s {
            Step::Key(k) => Some(k.as_str()),
            Step::Index(_) => None,
        })
        .collect();
    if keys.is_empty() {
        return None;
    }
    let index = path.iter().rev().find_map(|s| match s {
        Step::Index(n) => Some(*n),
        Step::Key(_) => None,
    });
    match index {
        Some(n) => Some((format!("[[{}]]", keys.join(".")), n)),
        None => Some((format!("[{}]", keys.join(".")), 0)),
    }
}

/// `text` (serialised by `toml`) with the line defining `path`'s key
/// repeated under it; None when the line is not found.
fn duplicated(text: &str, path: &[Step]) -> Option<String> {
    let Step::Key(key) = path.last()? else {
        return None;
    };
    let lines: Vec<&str> = text.lines().collect();
    let start = match header(path) {
        None => 0,
        Some((h, n)) => {
            lines
                .iter()
                .enumerate()
                .filter(|(_, l)| l.trim() == h)
                .nth(n)?
                .0
                + 1
        }
    };
    let at = (start..lines.len())
        .take_while(|&i| i == start || !lines[i].starts_with('['))
        .find(|&i| lines[i].starts_with(&format!("{key} = ")))?;
    let mut out: Vec<&str> = lines.clone();
    out.insert(at + 1, lines[at]);
    Some(out.join("\n") + "\n")
}

/// Replacement values for a field holding `v`.
fn replacements(key: &str, v: &Value) -> Vec<(&'static str, Value)> {
    let mut out = vec![
        ("zero", Value::Integer(0)),
        ("nan string", Value::String("NaN".into())),
        ("empty string", Value::String(String::new())),
        ("empty array", Value::Array(vec![])),
        ("table", Value::Table(Table::new())),
    ];
    let numbers = [
        ("negative", Value::Float(-1.0)),
        ("huge", Value::Float(1e308)),
        ("tiny", Value::Float(1e-300)),
        ("nan", Value::Float(f64::NAN)),
    ];
    match v {
        Value::Integer(_) | Value::Float(_) => out.extend(numbers),
        Value::Array(a) => out.extend(
            numbers.map(|(what, n)| (what, Value::Array(a.iter().map(|_| n.clone()).collect()))),
        ),
        _ => {}
    }
    match v {
        Value::Integer(i) => {
            out.push(("negated", Value::Integer(-i)));
            out.push(("huge integer", Value::Integer(i64::MAX)));
        }
        Value::Float(f) => {
            out.push(("negated", Value::Float(-f)));
            out.push(("times 1000", Value::Float(f * 1000.0)));
        }
        Value::Array(a) => {
            let mut longer = a.clone();
            longer.extend(a.iter().cloned());
            out.push(("doubled array", Value::Array(longer)));
            out.push((
                "strings in array",
                Value::Array(a.iter().map(|_| Value::String("x".into())).collect()),
            ));
            out.push((
                "negated array",
                Value::Array(
                    a.iter()
                        .map(|e| match e {
                            Value::Integer(i) => Value::Integer(-i),
                            Value::Float(f) => Value::Float(-f),
                            other => other.clone(),
                        })
                        .collect(),
                ),
            ));
        }
        Value::String(s) => {
            out.push(("long string", Value::String("w".repeat(5000))));
            out.push((
                "control characters",
                Value::String(format!("{s}\u{1b}[2J\u{0}")),
            ));
        }
        _ => {}
    }
    if PATH_FIELDS.contains(&key) {
        for (what, r) in [
            ("secret text", "secret.txt"),
            ("secret csv", "secret.csv"),
            ("secret toml", "secret.toml"),
            ("absolute secret", "@ABS@/outside/secret.txt"),
            ("outside", "../outside/secret.txt"),
            ("dot-dot inside", "sub/../secret.txt"),
            ("symlink outside", "link-out.txt"),
            ("directory", "sub"),
            ("missing", "missing.toml"),
            ("/dev/zero", "/dev/zero"),
            ("itself", "@SELF@"),
        ] {
            out.push((what, Value::String(r.into())));
        }
    }
    out
}

/// Every mutant of the template `name` (text `text`).
fn mutants(name: &str, text: &str) -> Vec<Case> {
    let doc: Table = text.parse().unwrap();
    let mut paths = Vec::new();
    leaves(&doc, &[], &mut paths);
    let mut cases = Vec::new();
    for path in &paths {
        let mut names: Vec<String> = path
            .iter()
            .filter_map(|s| match s {
                Step::Key(k) => Some(k.clone()),
                Step::Index(_) => None,
            })
            .collect();
        let key = names.last().unwrap().clone();
        let dotted = names.join(".");
        let mut push = |what: String, text: String, names: &[String]| {
            cases.push(Case {
                template: name.into(),
                what: format!("{name}: {dotted}: {what}"),
                text,
                names: names.to_vec(),
            })
        };
        let mut gone = doc.clone();
        let (t, k) = parent(&mut gone, path);
        let old = t.remove(&k).unwrap();
        push("deleted".into(), toml::to_string(&gone).unwrap(), &names);
        if let Some(d) = duplicated(&toml::to_string(&doc).unwrap(), path) {
            push("duplicated key".into(), d, &names);
        }
        for (what, value) in replacements(&key, &old) {
            let mut m = doc.clone();
            let (t, k) = parent(&mut m, path);
            t.insert(k, value);
            push(what.into(), toml::to_string(&m).unwrap(), &names);
        }
        names.clear();
    }
    cases
}

/// The listed cases, as edits of the templates.
fn listed_cases() -> Vec<Case> {
    let tv = std::fs::read_to_string(template()).unwrap();
    let closed = std::fs::read_to_string(root().join("templates/closed-two-lobe.toml")).unwrap();
    let case = |template: &str, text: &str, what: &str, from: &str, to: &str, name: &str| {
        assert!(text.contains(from), "{template} lacks {from:?}");
        Case {
            template: template.into(),
            what: format!("{template}: {what}"),
            text: text.replacen(from, to, 1),
            names: vec![name.into()],
        }
    };
    let deep = format!("{}phi{}", "(".repeat(3000), ")".repeat(3000));
    let terms = format!("phi{}", "+0*phi".repeat(10_000));
    let minus = format!("{}phi", "-".repeat(10_000));
    let law = "law = \"phi - 0.08*sin(2*phi)\"";
    let road = "road_mm = \"-400 - 250*cos(t)\"";
    let c = "closed-two-lobe.toml";
    let t = "terrain-vehicle.toml";
    vec![
        case(
            c,
            &closed,
            "3000 parentheses",
            law,
            &format!("law = \"{deep}\""),
            "law",
        ),
        case(
            c,
            &closed,
            "10 000 terms",
            law,
            &format!("law = \"{terms}\""),
            "law",
        ),
        case(
            c,
            &closed,
            "10 000 minus signs",
            law,
            &format!("law = \"{minus}\""),
            "law",
        ),
        case(
            t,
            &tv,
            "road 3000 parentheses",
            road,
            &format!("road_mm = \"{deep}\""),
            "road_mm",
        ),
        case(
            t,
            &tv,
            "road 10 000 minus signs",
            road,
            &format!("road_mm = \"{minus}\""),
            "road_mm",
        ),
        case(t, &tv, "road 1/0", road, "road_mm = \"1/0\"", "road_mm"),
        case(c, &closed, "law phi/0", law, "law = \"phi/0\"", "law"),
        case(
            c,
            &closed,
            "law with non-ASCII phi",
            law,
            "law = \"φ - 0.08*sin(2*φ)\"",
            "law",
        ),
        case(
            c,
            &closed,
            "law_table /etc/shadow",
            "law_table = \"two-lobe.csv\"",
            "law_table = \"/etc/shadow\"",
            "law_table",
        ),
        case(
            c,
            &closed,
            "law_table /dev/zero",
            "law_table = \"two-lobe.csv\"",
            "law_table = \"/dev/zero\"",
            "law_table",
        ),
        case(
            t,
            &tv,
            "baseline /dev/urandom",
            "baseline = \"concept-equal-arms.toml\"",
            "baseline = \"/dev/urandom\"",
            "baseline",
        ),
        case(
            t,
            &tv,
            "bevel shaft angle 150 deg",
            "id = \"kingpin-bevel\"",
            "id = \"kingpin-bevel\"\nshaft_angle_deg = 150",
            "shaft_angle_deg",
        ),
        case(
            c,
            &closed,
            "module 1e-300",
            "module_mm = 1.5 ",
            "module_mm = 1e-300 ",
            "[0.05, 50] mm",
        ),
        case(
            t,
            &tv,
            "noncircular module 1e-300",
            "module_mm = 3 ",
            "module_mm = 1e-300 ",
            "[0.05, 50] mm",
        ),
        case(
            t,
            &tv,
            "1 MB unknown key",
            "[vehicle]",
            &format!("[vehicle]\n{} = 1", "k".repeat(1_000_000)),
            "vehicle",
        ),
        case(
            t,
            &tv,
            "duplicate table",
            "[trapezoid]",
            "[trapezoid]\narm_length_mm = 1\n[trapezoid]",
            "trapezoid",
        ),
        case(
            c,
            &closed,
            "array of tables as a table",
            "[[gears.closed]]",
            "[gears.closed]",
            "closed",
        ),
    ]
}

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                out.insert(p.clone(), Vec::new());
                stack.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// A fresh directory tree for one case: `design/` holding every template,
/// files holding the secret, a sub-directory, a symlink leaving the tree
/// and the mutant as `design/<template>`; `outside/secret.txt` beside it.
fn case_dir(case: &Case) -> (tempfile::TempDir, PathBuf) {
    let top = tempfile::tempdir().unwrap();
    let design = top.path().join("design");
    let outside = top.path().join("outside");
    std::fs::create_dir_all(design.join("sub")).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    for e in std::fs::read_dir(root().join("templates")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, design.join(p.file_name().unwrap())).unwrap();
    }
    let secret = format!(
        "{}{SECRET}\n{SECRET},{SECRET}\n{SECRET} = 1\n",
        "a".repeat(60)
    );
    for f in ["secret.txt", "secret.csv", "secret.toml"] {
        std::fs::write(design.join(f), &secret).unwrap();
    }
    std::fs::write(outside.join("secret.txt"), &secret).unwrap();
    std::os::unix::fs::symlink(outside.join("secret.txt"), design.join("link-out.txt")).unwrap();
    let text = case
        .text
        .replace("@ABS@", &top.path().display().to_string())
        .replace("@SELF@", &case.template);
    std::fs::write(design.join(&case.template), text).unwrap();
    (top, design)
}

/// The shared assertions on any run: no panic or abort, no secret.
fn assert_sane(what: &str, (code, stdout, stderr): &(i32, String, String)) {
    assert!(
        ![101, 134, -1].contains(code) && !stderr.contains("panicked"),
        "{what}: exit {code}: {}",
        cut(stderr)
    );
    assert!(
        !stdout.contains(SECRET) && !stderr.contains(SECRET),
        "{what}: a referenced file's content was echoed: {}",
        cut(stderr)
    );
}

/// At most 600 characters of `s`, for failure messages.
fn cut(s: &str) -> String {
    s.chars().take(600).collect()
}

/// A refusal of the mutant: exit 2, the file and a field named, what is
/// allowed said, short.
fn assert_refusal(case: &Case, (code, _, stderr): &(i32, String, String)) {
    let what = &case.what;
    assert_eq!(*code, 2, "{what}: exit {code}: {}", cut(stderr));
    assert!(
        stderr.contains(&case.template),
        "{what}: file not named: {}",
        cut(stderr)
    );
    assert!(
        case.names.iter().any(|n| stderr.contains(n.as_str())),
        "{what}: none of {:?} named: {}",
        case.names,
        cut(stderr)
    );
    assert!(
        stderr.contains("allowed"),
        "{what}: what is allowed not said: {}",
        cut(stderr)
    );
    assert!(
        stderr.len() < 2000,
        "{what}: {} bytes of stderr",
        stderr.len()
    );
}

/// Validate `case` through the binary: true when the design was accepted
/// (the refusal is then the `--out` file's).
fn validate(case: &Case) -> bool {
    let (_top, dir) = case_dir(case);
    std::fs::write(dir.join("blocker"), "not a directory").unwrap();
    let before = snapshot(&dir);
    let r = run_bounded_as(
        &dir,
        &["build", &case.template, "--out", "blocker"],
        VALIDATE_LIMIT,
        &case.what,
    );
    assert_sane(&case.what, &r);
    assert_eq!(r.0, 2, "{}: exit {}: {}", case.what, r.0, cut(&r.2));
    assert!(snapshot(&dir) == before, "{}: files changed", case.what);
    if r.2.contains("field `--out`") {
        return true;
    }
    assert_refusal(case, &r);
    false
}

/// Build `case` in full into `out/` holding a sentinel: exit 2 leaves
/// `out/` unchanged, 0 or 1 leaves a complete set beside the sentinel.
fn build(case: &Case) {
    let (_top, dir) = case_dir(case);
    let out = dir.join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("sentinel.txt"), "user file").unwrap();
    let before = snapshot(&out);
    let r = run_bounded_as(
        &dir,
        &["build", &case.template, "--out", "out"],
        BUILD_LIMIT,
        &case.what,
    );
    assert_sane(&case.what, &r);
    let after = snapshot(&out);
    if r.0 == 2 {
        assert_refusal(case, &r);
        assert!(after == before, "{}: exit 2 changed out/", case.what);
        return;
    }
    assert!(r.0 == 0 || r.0 == 1, "{}: exit {}", case.what, r.0);
    assert_eq!(
        std::fs::read(out.join("sentinel.txt")).unwrap(),
        b"user file",
        "{}",
        case.what
    );
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    let listed = manifest["files"].as_array().unwrap();
    assert!(!listed.is_empty(), "{}: empty manifest", case.what);
    for f in listed {
        let p = f["path"].as_str().unwrap();
        assert!(out.join(p).is_file(), "{}: {p} missing", case.what);
    }
    assert!(
        !after
            .keys()
            .any(|p| p.display().to_string().contains("ackerforge-tmp")),
        "{}: temp files left",
        case.what
    );
}

/// Run `work` over `items` on two threads; the messages of the items
/// whose work panicked (failed an assertion).
fn parallel<T: Sync>(items: &[T], work: impl Fn(&T) + Sync) -> Vec<String> {
    let next = Mutex::new(0usize);
    let failures = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = {
                    let mut n = next.lock().unwrap();
                    *n += 1;
                    *n - 1
                };
                let Some(item) = items.get(i) else { break };
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(item)));
                if let Err(e) = r {
                    let m = e
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    failures.lock().unwrap().push(m);
                }
            });
        }
    });
    failures.into_inner().unwrap()
}

#[test]
fn every_mutation_of_every_template_is_refused_or_builds_whole() {
    let start = Instant::now();
    let mut cases = listed_cases();
    let mut templates: Vec<PathBuf> = std::fs::read_dir(root().join("templates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    templates.sort();
    for p in &templates {
        let name = p.file_name().unwrap().to_str().unwrap();
        cases.extend(mutants(name, &std::fs::read_to_string(p).unwrap()));
    }
    assert!(cases.len() >= 300, "{} cases", cases.len());
    let accepted = Mutex::new(Vec::new());
    let mut failures = parallel(&cases, |c| {
        if validate(c) {
            accepted.lock().unwrap().push(c.what.clone());
        }
    });
    let accepted = accepted.into_inner().unwrap();
    let validated = start.elapsed().as_secs_f64();
    let mut per_template: BTreeMap<&str, Vec<&Case>> = BTreeMap::new();
    for c in cases.iter().filter(|c| accepted.contains(&c.what)) {
        per_template.entry(&c.template).or_default().push(c);
    }
    let mut chosen = Vec::new();
    for list in per_template.values() {
        let heavy = list[0].text.contains("[gears") || list[0].text.contains("[noncircular]");
        if heavy && list.len() > HEAVY_BUILDS {
            chosen.extend((0..HEAVY_BUILDS).map(|k| list[k * list.len() / HEAVY_BUILDS]));
        } else {
            chosen.extend(list);
        }
    }
    failures.extend(parallel(&chosen, |c| build(c)));
    eprintln!(
        "{} mutants ({validated:.1} s), {} accepted by validation, {} built in full, {:.1} s",
        cases.len(),
        accepted.len(),
        chosen.len(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {} mutants failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
