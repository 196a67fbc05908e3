//! The layering of ARCHITECTURE.md, read from the source: every
//! `crate::<module>` path in a file of a top-level module must name a
//! module that this module may import. A kernel importing the design, the
//! pipeline or the reports fails here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// What each top-level module may import (besides itself).
fn allowed() -> BTreeMap<&'static str, Vec<&'static str>> {
    let ground = vec!["math", "error"];
    let geometry = vec!["math", "geometry"];
    let kernel = vec!["math", "geometry"];
    let below_design = vec![
        "math",
        "geometry",
        "error",
        "io",
        "gears",
        "steering",
        "suspension",
        "clearance",
    ];
    let below_pipeline = [below_design.clone(), vec!["export", "design"]].concat();
    let below_report = [below_pipeline.clone(), vec!["pipeline"]].concat();
    let below_cli = [below_report.clone(), vec!["report"]].concat();
    BTreeMap::from([
        ("math", ground.clone()),
        ("error", vec![]),
        ("io", vec!["error"]),
        ("geometry", geometry.clone()),
        ("gears", kernel.clone()),
        ("steering", [kernel.clone(), vec!["gears"]].concat()),
        ("suspension", kernel.clone()),
        ("clearance", [kernel.clone(), vec!["suspension"]].concat()),
        ("export", vec!["math", "geometry", "error", "io"]),
        ("design", below_design),
        ("pipeline", below_pipeline),
        ("report", below_report),
        ("cli", below_cli),
    ])
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level modules named by `crate::<name>` in `text`.
fn imports(text: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for (at, _) in text.match_indices("crate::") {
        let rest = &text[at + "crate::".len()..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            found.insert(name);
        }
    }
    found
}

/// The violations in the tree under `src`: (file, module, import).
fn violations(src: &Path) -> Vec<(String, String, String)> {
    let rules = allowed();
    let mut files = Vec::new();
    sources(src, &mut files);
    files.sort();
    let mut bad = Vec::new();
    for file in files {
        let relative = file.strip_prefix(src).unwrap();
        let first = relative.components().next().unwrap();
        let module = first
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        let Some(may) = rules.get(module.as_str()) else {
            // lib.rs and main.rs sit above every layer.
            assert!(
                module == "lib" || module == "main",
                "{}: top-level module `{module}` has no layer in tests/layers.rs",
                relative.display()
            );
            continue;
        };
        let text = std::fs::read_to_string(&file).unwrap();
        for import in imports(&text) {
            if import != module && !may.contains(&import.as_str()) {
                bad.push((relative.display().to_string(), module.clone(), import));
            }
        }
    }
    bad
}

#[test]
fn every_module_imports_only_downward() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let bad = violations(&src);
    assert!(bad.is_empty(), "imports against the layering: {bad:#?}");
}

#[test]
fn a_kernel_importing_the_design_is_caught() {
    let dir = tempfile::tempdir().unwrap();
    let gears = dir.path().join("gears");
    std::fs::create_dir(&gears).unwrap();
    std::fs::write(gears.join("mod.rs"), "use crate::math::jet::Jet;\n").unwrap();
    assert!(violations(dir.path()).is_empty());
    std::fs::write(gears.join("spur.rs"), "use crate::design::Design;\n").unwrap();
    std::fs::write(
        dir.path().join("report.rs"),
        "fn f() { crate::cli::main(); }\n",
    )
    .unwrap();
    let bad = violations(dir.path());
    assert_eq!(
        bad,
        vec![
            ("gears/spur.rs".into(), "gears".into(), "design".into()),
            ("report.rs".into(), "report".into(), "cli".into()),
        ]
    );
}

#[test]
fn the_layers_have_no_cycle() {
    let rules = allowed();
    // Depth-first search for a cycle in "may import".
    fn visit<'a>(
        m: &'a str,
        rules: &BTreeMap<&'a str, Vec<&'a str>>,
        path: &mut Vec<&'a str>,
    ) -> Option<Vec<&'a str>> {
        if path.contains(&m) {
            let mut cycle = path.clone();
            cycle.push(m);
            return Some(cycle);
        }
        path.push(m);
        for &next in rules.get(m).into_iter().flatten() {
            if next != m {
                if let Some(c) = visit(next, rules, path) {
                    return Some(c);
                }
            }
        }
        path.pop();
        None
    }
    for &m in rules.keys() {
        assert_eq!(visit(m, &rules, &mut Vec::new()), None, "cycle from {m}");
    }
}
