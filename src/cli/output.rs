//! What the CLI prints and why a command stops: [`emit`] writes standard output, [`message`]
//! standard error, and [`CliError`] is the error every command returns, printed and mapped to its
//! exit code in one place ([`super::run`]).
//!
//! Every byte printed goes through [`emit`], whose failure is a [`CliError`], never a panic: a
//! closed pipe ends the run quietly with exit 1 (ripgrep-style), any other write error (a full
//! disk, `/dev/full`) is exit 1 with a message. Messages on standard error ignore their own
//! write errors: there is nowhere left to report them.

use std::fmt::Display;
use std::io::Write;

/// Why a command stopped; the message is printed once, as `airlube: MESSAGE`.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: arguments or an input the command itself checks (exit 2).
    #[error("{0}")]
    Input(String),
    /// A study or profile file refused by its checker (exit 2).
    #[error(transparent)]
    File(#[from] crate::study::InputError),
    /// The output folder refused before any work (exit 2).
    #[error(transparent)]
    Refused(crate::report::OutputError),
    /// An output that could not be written (exit 1).
    #[error("{0}")]
    Output(String),
    /// A report that could not be written or published (exit 1).
    #[error(transparent)]
    Write(#[from] crate::report::OutputError),
    /// A computation that could not be completed (exit 3).
    #[error("{0}")]
    Compute(String),
    /// Standard output closed by its reader: a quiet exit 1 (nothing is printed).
    #[error("standard output closed")]
    BrokenPipe,
}

impl CliError {
    /// [`CliError::Input`] of a displayable error.
    pub fn input(e: impl Display) -> Self {
        Self::Input(e.to_string())
    }

    /// [`CliError::Output`] of a displayable error.
    pub fn output(e: impl Display) -> Self {
        Self::Output(e.to_string())
    }

    /// [`CliError::Compute`] of a displayable error.
    pub fn compute(e: impl Display) -> Self {
        Self::Compute(e.to_string())
    }
}

/// Writes one line `airlube: MSG` to standard error, ignoring a failure (nowhere is left to
/// report it).
pub fn message(msg: impl Display) {
    let _ = writeln!(std::io::stderr().lock(), "airlube: {msg}");
}

/// Writes `text` to standard output and flushes it: a closed pipe is
/// [`CliError::BrokenPipe`], any other write error [`CliError::Output`].
pub fn emit(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(CliError::BrokenPipe),
        Err(e) => Err(CliError::Output(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

/// Prints the evaluation's warnings (bins outside the engine envelope) on standard error.
pub fn warn_all(eval: &crate::evaluate::Evaluation) {
    for w in eval.warnings() {
        message(format!("warning: {w}"));
    }
}
