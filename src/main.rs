//! The ackerforge binary: the command line lives in `ackerforge::cli`.

use std::process::ExitCode;

fn main() -> ExitCode {
    ackerforge::cli::main()
}
