//! Where a command may write: never over one of its inputs, never into `/`
//! or the home directory, never over an existing non-directory.

use std::path::Path;

/// Why `dir` cannot be an output directory, if it cannot: it exists and is
/// not a directory, or it is `/` or the home directory.
pub fn output_dir_refusal(dir: &Path) -> Option<&'static str> {
    if dir.exists() && !dir.is_dir() {
        return Some("an existing file that is not a directory");
    }
    let canonical = dir.canonicalize().ok()?;
    if canonical.parent().is_none() {
        return Some("the root directory");
    }
    let home = std::env::var_os("HOME").and_then(|h| Path::new(&h).canonicalize().ok());
    if home.is_some_and(|h| h == canonical) {
        return Some("the home directory");
    }
    None
}

/// Why `file` cannot be written as an output file, if it cannot: it is one
/// of `inputs` (compared as canonical paths) or an existing directory.
pub fn output_file_refusal(file: &Path, inputs: &[&Path]) -> Option<&'static str> {
    if file.is_dir() {
        return Some("an existing directory");
    }
    let canonical = file.canonicalize().ok()?;
    inputs
        .iter()
        .any(|i| i.canonicalize().is_ok_and(|c| c == canonical))
        .then_some("one of the command's input files")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_root_home_and_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("d.toml");
        std::fs::write(&input, "").unwrap();
        let same = dir.path().join(".").join("d.toml");
        assert!(output_file_refusal(&same, &[&input]).is_some());
        assert!(output_file_refusal(&dir.path().join("r.json"), &[&input]).is_none());
        assert!(output_file_refusal(dir.path(), &[]).is_some());
        assert!(output_dir_refusal(Path::new("/")).is_some());
        assert!(output_dir_refusal(&input).is_some());
        assert!(output_dir_refusal(&dir.path().join("new")).is_none());
        assert!(output_dir_refusal(dir.path()).is_none());
        if let Some(home) = std::env::var_os("HOME") {
            assert!(output_dir_refusal(Path::new(&home)).is_some());
        }
    }
}
