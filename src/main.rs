//! The `wristcross` command line: parses the arguments and hands them to
//! [`wristcross::cli::run`], which runs the command and shows its results; exits with the codes
//! of [`wristcross::exit_codes`].

use clap::Parser;
use std::process::ExitCode;
use wristcross::cli::{self, Cli};

fn main() -> ExitCode {
    match Cli::try_parse() {
        Ok(args) => cli::exit(cli::run(args.command)),
        Err(e) => cli::clap_exit(&e),
    }
}
