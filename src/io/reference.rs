//! Files named inside a design file (`law_table`, `suspension.baseline`,
//! `clearance.keep_out[].stl`): resolved relative to the design file's
//! directory and, unless the user allows otherwise, confined to that
//! directory's tree, so a design cannot make a build read other files.

use std::path::{Path, PathBuf};

/// What a confined reference must be, for error messages.
pub const RULE: &str = "a relative path to a file inside the design file's directory tree (absolute paths and `..` leaving it are refused unless --allow-outside-refs is given)";

/// The file `name` refers to from the design file `design_file`: joined to
/// the design file's directory; with `allow_outside` false it must be
/// relative and, with `..` and symlinks resolved, stay inside that
/// directory's tree. The error says which rule failed, quoting only an
/// excerpt of `name`.
pub fn resolve(design_file: &Path, name: &str, allow_outside: bool) -> Result<PathBuf, String> {
    if name.is_empty() {
        return Err("an empty file name".into());
    }
    let base = match design_file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let joined = base.join(name);
    if allow_outside {
        return Ok(joined);
    }
    let shown = crate::error::excerpt(name);
    if Path::new(name).is_absolute() {
        return Err(format!("{shown}, an absolute path"));
    }
    let root = base
        .canonicalize()
        .map_err(|e| format!("{shown}: the design file's directory cannot be resolved: {e}"))?;
    let target = joined
        .canonicalize()
        .map_err(|e| format!("{shown}, which cannot be read: {e}"))?;
    if !target.starts_with(&root) {
        return Err(format!(
            "{shown}, which leaves the design file's directory tree"
        ));
    }
    Ok(joined)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_stay_inside_the_design_directory() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join("a.csv"), "").unwrap();
        std::fs::write(dir.path().join("up.csv"), "").unwrap();
        let design = sub.join("d.toml");
        assert_eq!(resolve(&design, "a.csv", false).unwrap(), sub.join("a.csv"));
        assert!(resolve(&design, "./a.csv", false).is_ok());
        let m = resolve(&design, "../up.csv", false).unwrap_err();
        assert!(m.contains("leaves the design file's directory tree"), "{m}");
        assert!(resolve(&design, "../up.csv", true).is_ok());
        let m = resolve(&design, "/etc/passwd", false).unwrap_err();
        assert!(m.contains("an absolute path"), "{m}");
        std::os::unix::fs::symlink(dir.path().join("up.csv"), sub.join("link.csv")).unwrap();
        let m = resolve(&design, "link.csv", false).unwrap_err();
        assert!(m.contains("leaves"), "{m}");
        assert!(resolve(&design, "none.csv", false)
            .unwrap_err()
            .contains("cannot be read"));
        assert!(resolve(Path::new("d.toml"), "Cargo.toml", false).is_ok());
    }
}
