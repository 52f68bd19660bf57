//! The `wristcross` command line: parses the arguments and hands them to
//! [`wristcross::cli::run`], which runs the command and shows its results; exits with the codes
//! of [`wristcross::exit_codes`].

use clap::Parser;
use std::process::ExitCode;
use wristcross::cli::{self, Cli};

fn main() -> ExitCode {
    ignore_file_size_signal();
    match Cli::try_parse() {
        Ok(args) => cli::exit(cli::run(args.command)),
        Err(e) => cli::clap_exit(&e),
    }
}

/// Ignores SIGXFSZ (DESIGN 10): a write beyond the file size limit (`ulimit -f`) then fails
/// with EFBIG, which the writer reports (exit code 3) after removing its temporary file, instead
/// of the signal killing the process with the temporary file left behind.
fn ignore_file_size_signal() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists; SIG_IGN installs no
    // handler, so nothing runs in signal context.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}
