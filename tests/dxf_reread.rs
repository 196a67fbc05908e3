//! The re-reader of our own DXF files (`export::dxf_reread`) against the
//! `dxf` crate's reader on every DXF file the templates and the gear
//! commands write: the same contents, and every file parsed by the
//! re-reader itself (not handed to the crate).

mod common;
use ackerforge::export::{dxf, dxf_reread};
use common::{binary, root};
use std::path::{Path, PathBuf};
use std::process::Command;

fn dxf_files(dir: &Path, into: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            dxf_files(&path, into);
        } else if path.extension().is_some_and(|e| e == "dxf") {
            into.push(path);
        }
    }
}

fn run(args: &[&str]) {
    let out = Command::new(binary()).args(args).output().unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_written_drawing_reads_the_same_as_by_the_crate() {
    let work = tempfile::tempdir().unwrap();
    let mut templates: Vec<PathBuf> = std::fs::read_dir(root().join("templates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    templates.sort();
    assert!(templates.len() >= 5, "{templates:?}");
    for t in &templates {
        let out = work.path().join(t.file_stem().unwrap());
        run(&["build", t.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    }
    let commands: [&[&str]; 4] = [
        &[
            "closed-pair",
            "--law",
            "phi-0.08*sin(2*phi)",
            "--teeth",
            "24",
            "--module",
            "1.5",
        ],
        &[
            "gear",
            "spur",
            "--module",
            "1.5",
            "--teeth",
            "90",
            "--face-width",
            "20",
            "--bore",
            "20",
        ],
        &[
            "gear",
            "internal",
            "--module",
            "1.25",
            "--teeth",
            "90",
            "--face-width",
            "20",
            "--mate-teeth",
            "18",
        ],
        &[
            "gear",
            "bevel",
            "--module",
            "2",
            "--teeth",
            "16",
            "--mate-teeth",
            "40",
            "--face-width",
            "12",
        ],
    ];
    for (k, args) in commands.iter().enumerate() {
        let out = work.path().join(format!("command-{k}"));
        let mut all = args.to_vec();
        all.extend(["--out", out.to_str().unwrap()]);
        run(&all);
    }
    let mut files = Vec::new();
    dxf_files(work.path(), &mut files);
    // Every template's gears and every command's gear drawn (R2000 and R12).
    assert!(files.len() >= 30, "{} DXF files", files.len());
    assert!(files
        .iter()
        .any(|f| f.to_string_lossy().contains("dxf-r12")));
    for file in &files {
        let bytes = std::fs::read(file).unwrap();
        let name = file.display().to_string();
        let by_crate = dxf::read(&bytes, &name).unwrap();
        let own = dxf_reread::own(&bytes, &name)
            .unwrap_or_else(|| panic!("{name}: handed to the crate"))
            .unwrap();
        assert_eq!(own, by_crate, "{name}");
        assert!(!own.polylines.is_empty(), "{name}");
    }
}
