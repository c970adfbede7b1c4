//! `airlube new --particulars FILE --out STUDY.toml`: writes a complete study derived from a
//! short particulars file ([`crate::particulars`]), never replacing a file.

use std::path::Path;
use std::process::ExitCode;

use super::{compute_error, emit_then, input_error, output_error};
use crate::particulars::{new_study, NewError};

/// Runs `airlube new`: exit 2 for a refused particulars file or output path, 3 when no
/// consistent study follows from the particulars, 1 when the file cannot be written.
pub(super) fn new_cmd(particulars: &Path, out: &Path) -> ExitCode {
    match new_study(particulars, out) {
        Ok(made) => emit_then(
            &format!("{}  written to {}\n", made.summary, out.display()),
            ExitCode::SUCCESS,
        ),
        Err(e @ (NewError::Input(_) | NewError::Output(_))) => input_error(e),
        Err(e @ NewError::Derive(_)) => compute_error(e),
        Err(e @ NewError::Write(_)) => output_error(e),
    }
}
