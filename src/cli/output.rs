//! What the CLI prints and why a command stops: [`emit`] writes standard output, [`message`]
//! standard error, and [`CliError`] is the error every command returns, printed and mapped to its
//! exit code in one place ([`super::run`]).
//!
//! Every byte printed goes through [`emit`], whose failure is a [`CliError`], never a panic: a
//! closed pipe ends the run quietly with exit 1 (ripgrep-style), any other write error (a full
//! disk, `/dev/full`) is exit 1 with a message. Messages on standard error ignore their own
//! write errors: there is nowhere left to report them.
//!
//! Nothing printed carries a raw control character from its input: a file name, a CSV header,
//! a `--condition` or any other text echoed from outside could hold terminal escapes, so
//! [`message`] escapes every control character (`\u{1b}`, `\n`) and [`emit`] every one but the
//! newlines and tabs of its own layout ([`printable`]).

use std::fmt::Display;
use std::io::Write;

use super::{EXIT_COMPUTE, EXIT_INPUT, EXIT_OUTPUT};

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
    Refused(crate::outdir::OutputError),
    /// An output that could not be written (exit 1).
    #[error("{0}")]
    Output(String),
    /// A report that could not be written or published (exit 1).
    #[error(transparent)]
    Write(#[from] crate::outdir::OutputError),
    /// A computation that could not be completed (exit 3).
    #[error("{0}")]
    Compute(String),
    /// The steady point a command was asked for did not solve (exit 3).
    #[error("point not solved: {0}")]
    Point(#[source] crate::plant::steady::SteadyError),
    /// The optimisation found no feasible design (exit 3).
    #[error(transparent)]
    Optimise(#[from] crate::optimise::OptimiseError),
    /// A calibration refused its table or design point (exit 2) or could not fit (exit 3).
    #[error(transparent)]
    Calibrate(#[from] crate::calibrate::CalibrateError),
    /// `new` refused its particulars or output path (exit 2), derived no consistent study
    /// (exit 3) or could not write it (exit 1).
    #[error(transparent)]
    New(#[from] crate::particulars::NewError),
    /// The worker threads could not be started (exit 3).
    #[error("cannot start {threads} worker threads: {source}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// rayon's reason.
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// Standard output closed by its reader: a quiet exit 1 (nothing is printed).
    #[error("standard output closed")]
    BrokenPipe,
}

impl CliError {
    /// The process exit code of the error: 2 bad input or a refused output folder, 1 an output
    /// that could not be written, 3 a computation that could not be completed.
    pub fn exit_code(&self) -> u8 {
        use crate::calibrate::CalibrateError;
        use crate::particulars::NewError;
        match self {
            CliError::Input(_)
            | CliError::File(_)
            | CliError::Refused(_)
            | CliError::Optimise(crate::optimise::OptimiseError::Uncertainty(_))
            | CliError::Calibrate(CalibrateError::Input(_))
            | CliError::New(NewError::Input(_) | NewError::Output(_)) => EXIT_INPUT,
            CliError::Output(_)
            | CliError::Write(_)
            | CliError::BrokenPipe
            | CliError::New(NewError::Write(_)) => EXIT_OUTPUT,
            CliError::Compute(_)
            | CliError::Point(_)
            | CliError::Optimise(_)
            | CliError::Calibrate(CalibrateError::Compute(_))
            | CliError::New(NewError::Derive(_))
            | CliError::Threads { .. } => EXIT_COMPUTE,
        }
    }

    /// [`CliError::Input`] of a displayable error.
    pub fn input(e: impl Display) -> Self {
        Self::Input(e.to_string())
    }

    /// [`CliError::Compute`] of a displayable error.
    pub fn compute(e: impl Display) -> Self {
        Self::Compute(e.to_string())
    }
}

/// `text` with its control characters escaped as Rust writes them (`\u{1b}`, `\r`, `\n`),
/// but for newlines and tabs when `layout` is set (text whose lines and columns are airlube's
/// own layout); every other character is kept.
pub fn printable(text: &str, layout: bool) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() && !(layout && (c == '\n' || c == '\t')) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Writes one line `airlube: MSG` to standard error, its control characters escaped
/// ([`printable`]), ignoring a failure (nowhere is left to report it).
pub fn message(msg: impl Display) {
    let text = printable(&msg.to_string(), false);
    let _ = writeln!(std::io::stderr().lock(), "airlube: {text}");
}

/// `value` as one line of JSON for standard output (the `--json` outputs), newline included,
/// checked to hold finite numbers only ([`crate::outdir::atomic::json_line`]): a NaN or an
/// infinite number is [`CliError::Write`] naming its key, never a `null`.
pub fn json_out<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, CliError> {
    crate::outdir::atomic::json_line(std::path::Path::new("standard output"), value)
        .map(|line| line + "\n")
        .map_err(CliError::Write)
}

/// Writes `text` to standard output, its control characters other than newlines and tabs
/// escaped ([`printable`]), and flushes it: a closed pipe is [`CliError::BrokenPipe`], any
/// other write error [`CliError::Output`].
pub fn emit(text: &str) -> Result<(), CliError> {
    let text = printable(text, true);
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
