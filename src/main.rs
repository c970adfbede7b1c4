//! `airlube` command-line entry point: parse, run, map the outcome to an exit code.

#![deny(clippy::unwrap_used, clippy::expect_used)]

use std::process::ExitCode;

fn main() -> ExitCode {
    airlube::cli::run(std::env::args_os())
}
