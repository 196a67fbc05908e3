//! Refusals of output paths that would overwrite an input, a directory or
//! the file system's root.

use crate::error::Error;
use std::path::Path;

/// Refuse `dir` as an output directory (`--out`) if it is `/`, the home
/// directory or an existing non-directory.
pub fn check_out_dir(dir: &Path) -> Result<(), Error> {
    match crate::io::output::output_dir_refusal(dir) {
        None => Ok(()),
        Some(why) => Err(Error::input(
            "(command line)",
            (0, 0),
            "--out",
            format!(
                "{}, {why}",
                crate::error::excerpt(&dir.display().to_string())
            ),
            "a directory that is not /, the home directory or an existing file",
        )),
    }
}

/// Refuse `file` as the output of `option` if it is one of `inputs` or a
/// directory.
pub fn check_out_file(option: &str, file: &Path, inputs: &[&Path]) -> Result<(), Error> {
    match crate::io::output::output_file_refusal(file, inputs) {
        None => Ok(()),
        Some(why) => Err(Error::input(
            "(command line)",
            (0, 0),
            option,
            format!(
                "{}, {why}",
                crate::error::excerpt(&file.display().to_string())
            ),
            "a file that is none of the command's inputs",
        )),
    }
}
