//! `airlube` command-line entry point: parse, run, map the outcome to an exit code.

use std::process::ExitCode;

fn main() -> ExitCode {
    airlube::cli::run(std::env::args_os())
}
