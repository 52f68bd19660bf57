//! The terminal: standard output and standard error as the commands' [`Finished`] reaches them,
//! the progress bar, and the process's exit code.
//!
//! Files first, then the terminal: every file a command writes is complete before anything is
//! printed on standard output, so a reader that stops early (`| head`) or a failing terminal
//! cannot cost a file. Printing never panics:
//!
//! - standard output whose reader has gone (EPIPE): the reader asked for no more; the command
//!   keeps its own exit code (0 on success);
//! - any other failure to write standard output (a full device, a standard output closed at
//!   start with `>&-`): exit code 3 ([`exit_codes::OUTPUT_FAILED`], over 1), with a message on
//!   standard error; the files written stay as they are;
//! - standard error that cannot be written: ignored (messages are lost, exit codes are not).

use crate::commands::{CommandError, Finished};
use crate::exit_codes;
use crate::io::output::OutputError;
use crate::io::sink::{stdout_open, write_stderr, write_stdout};
use std::process::ExitCode;

/// Shows what a command left for the terminal: its standard output, then its lines on standard
/// error; a failure to print standard output (other than a reader gone) comes before the
/// command's own outcome.
pub(crate) fn show(finished: Finished) -> Result<(), CommandError> {
    let printed = if finished.stdout.is_empty() {
        Ok(())
    } else {
        print(&finished.stdout)
    };
    for line in &finished.notes {
        note(line);
    }
    printed?;
    finished.result
}

/// Prints `text` on standard output. A reader that has gone (EPIPE) asked for no more: not a
/// failure. Any other failure is an [`OutputError::Stdout`] (exit code 3).
fn print(text: &str) -> Result<(), CommandError> {
    stdout_result(write_stdout(text.as_bytes())).map_err(CommandError::from)
}

/// `written` with EPIPE counted as success and other failures as [`OutputError::Stdout`].
fn stdout_result(written: std::io::Result<()>) -> Result<(), OutputError> {
    match written {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(OutputError::Stdout {
            path: None,
            source: e,
        }),
        _ => Ok(()),
    }
}

/// A line on standard error; never panics (a failure to write it is ignored).
pub(crate) fn note(line: &str) {
    write_stderr(&format!("{line}\n"));
}

/// The process's exit: 0 on success, else `error: <what>` on standard error and the error's
/// own exit code.
pub fn exit(result: Result<(), CommandError>) -> ExitCode {
    match result {
        Ok(()) => exit_code(exit_codes::OK),
        Err(e) => fail(&e, e.exit_code()),
    }
}

/// The exit of a command line clap did not accept, or of `--help` / `--version`: clap's own
/// exit code, after its message; [`exit_codes::OUTPUT_FAILED`] if help or version text (which
/// goes to standard output) could not be written, as for any other output.
pub fn clap_exit(e: &clap::Error) -> ExitCode {
    let code = e.exit_code();
    if e.use_stderr() {
        // a usage error: its message goes to standard error, best effort
        let _ = e.print();
        return exit_code(code);
    }
    let printed = stdout_open()
        .and_then(|()| e.print())
        .and_then(|()| std::io::Write::flush(&mut std::io::stdout()));
    match stdout_result(printed) {
        Ok(()) => exit_code(code),
        Err(err) => fail(&err, exit_codes::OUTPUT_FAILED),
    }
}

/// `error: <what>` on standard error, and the exit code.
fn fail(what: &dyn std::fmt::Display, code: i32) -> ExitCode {
    note(&format!("error: {what}"));
    exit_code(code)
}

fn exit_code(code: i32) -> ExitCode {
    ExitCode::from(u8::try_from(code).unwrap_or(u8::MAX))
}

/// A progress bar on standard error while a batch runs, where standard error is a terminal.
pub(crate) struct Progress(Option<indicatif::ProgressBar>);

impl Default for Progress {
    /// A bar if standard error is a terminal, else nothing.
    fn default() -> Self {
        use std::io::IsTerminal;
        Progress(std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(0);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases {elapsed}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        }))
    }
}

impl Progress {
    /// Shows `done` of `total` cases.
    pub(crate) fn update(&self, done: usize, total: usize) {
        if let Some(b) = &self.0 {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
