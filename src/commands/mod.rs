//! One module per subcommand, each the same shape: options in, the batch or the robot loaded
//! ([`crate::case`], [`crate::kinematics`]), the reports rendered ([`crate::report`]), the files
//! written ([`crate::io`]), and what the terminal is to show handed back as a [`Finished`]. The
//! command line ([`crate::cli`]) parses the arguments into the options, prints the
//! [`Finished`] and exits with the error's own [`CommandError::exit_code`].

pub(crate) mod analyze;
pub(crate) mod compare;
pub(crate) mod inspect;
pub(crate) mod plan;
pub(crate) mod trace;

pub use analyze::analyze;
pub use plan::plan;

use crate::case::batch::{Batch, BatchError, Overrides};
use crate::io::output::{write_atomic, write_in_dir};
use std::path::{Path, PathBuf};

/// Why a subcommand failed, each kind with its exit code ([`crate::exit_codes`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CommandError {
    /// `analyze`, `plan` or `compare` could not run.
    #[error(transparent)]
    Batch(#[from] BatchError),
    /// `trace` failed.
    #[error(transparent)]
    Trace(#[from] trace::TraceError),
    /// The robot of `inspect` was refused.
    #[error(transparent)]
    Robot(#[from] crate::error::RobotError),
    /// `inspect` failed (the robot, or its `--posture`).
    #[error(transparent)]
    Inspect(#[from] inspect::InspectError),
    /// An output could not be rendered.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
    /// A figure could not be drawn (`plan --plot`).
    #[error(transparent)]
    Figure(#[from] crate::report::svg::FigureError),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] crate::io::output::OutputError),
    /// The output directory could not be created.
    #[error("{}: cannot create the output directory: {source}", dir.display())]
    OutputDir {
        /// The directory.
        dir: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A command-line value is malformed.
    #[error("{option}: {reason}")]
    Option {
        /// The option, e.g. `--theta9`.
        option: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// Some cases of a batch failed; the others were written.
    #[error("{failed} of {total} cases failed")]
    CasesFailed {
        /// Failed cases.
        failed: usize,
        /// All cases.
        total: usize,
    },
    /// Every case of `plan` was planned, but some trajectories exceed a URDF joint limit (their
    /// status is `limits`); all were written.
    #[error("{beyond} of {total} trajectories exceed a URDF joint limit (status `limits`)")]
    LimitsExceeded {
        /// Trajectories beyond a limit.
        beyond: usize,
        /// All cases.
        total: usize,
    },
    /// Some case analyses of `compare` failed (marked in its table).
    #[error("{failed} case analyses failed (marked in the table)")]
    AnalysesFailed {
        /// Failed analyses.
        failed: usize,
    },
}

impl CommandError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        use crate::exit_codes::{BAD_INPUT, CASES_FAILED, LIMITS_EXCEEDED, OUTPUT_FAILED};
        match self {
            CommandError::Batch(e) => e.exit_code(),
            CommandError::Trace(e) => e.exit_code(),
            CommandError::Robot(e) => e.exit_code(),
            CommandError::Inspect(e) => e.exit_code(),
            CommandError::Report(e) => e.exit_code(),
            CommandError::Figure(e) => e.exit_code(),
            CommandError::Output(_) | CommandError::OutputDir { .. } => OUTPUT_FAILED,
            CommandError::Option { .. } => BAD_INPUT,
            CommandError::CasesFailed { .. } | CommandError::AnalysesFailed { .. } => CASES_FAILED,
            CommandError::LimitsExceeded { .. } => LIMITS_EXCEEDED,
        }
    }
}

/// What a command leaves for the terminal once every file it writes is complete: the text for
/// standard output, the lines for standard error after it, and how the command ended (a batch
/// whose cases failed has written its files all the same).
#[derive(Debug)]
pub struct Finished {
    /// For standard output (empty: nothing).
    pub stdout: String,
    /// Lines for standard error, after standard output, in order.
    pub notes: Vec<String>,
    /// How the command ended.
    pub result: Result<(), CommandError>,
}

impl Finished {
    /// A command that succeeded with `stdout` and nothing for standard error.
    pub fn ok(stdout: String) -> Self {
        Finished {
            stdout,
            notes: Vec::new(),
            result: Ok(()),
        }
    }
}

/// What a batch command shows on the terminal besides its files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Show {
    /// The table in the shape of the paper's Tables 2/3.
    Table,
    /// The rows as JSON.
    Json,
    /// Nothing: standard output carries the CSV (`--csv -`).
    Nothing,
}

/// How a batch command runs: where its table's CSV goes, what the terminal shows, and the two
/// channels the command line gives it while it runs.
pub struct BatchIo<'a> {
    /// The table's CSV (`--csv`); `None`: the default name in the task's output directory.
    pub csv: Option<PathBuf>,
    /// What the terminal shows.
    pub show: Show,
    /// Called after each case with (cases done, total).
    pub progress: &'a (dyn Fn(usize, usize) + Sync),
    /// A line for standard error, at once (the warnings about the reference postures).
    pub note: &'a dyn Fn(&str),
}

impl BatchIo<'_> {
    /// The CSV's path: `--csv`, else `default` in `dir` (created).
    fn csv_path(&self, dir: &Path, default: &str) -> Result<PathBuf, CommandError> {
        match &self.csv {
            Some(p) => Ok(p.clone()),
            None => {
                create_dir(dir)?;
                Ok(dir.join(default))
            }
        }
    }

    /// Writes the table's CSV to `path` ([`BatchIo::csv_path`]): a file the user named with
    /// `--csv` by [`write_atomic`], else a file of the output directory `dir` by
    /// [`write_in_dir`]. A reader of standard output that has gone (`--csv - | head -1`:
    /// EPIPE) asked for no more and is not a failure (DESIGN 10), as for the table, `--json`
    /// and `trace --out -`; every other failure is.
    fn write_table(&self, dir: &Path, path: &Path, bytes: &[u8]) -> Result<(), CommandError> {
        match &self.csv {
            Some(_) => match write_atomic(path, bytes) {
                Err(e) if !e.is_broken_pipe() => return Err(e.into()),
                _ => {}
            },
            None => write_in_dir(dir, path, bytes)?,
        }
        Ok(())
    }

    /// The text for standard output: the table, the JSON, or nothing.
    fn shown(
        &self,
        text: impl FnOnce() -> String,
        json: impl FnOnce() -> Result<String, crate::report::ReportError>,
    ) -> Result<String, CommandError> {
        Ok(match self.show {
            Show::Table => text(),
            Show::Json => json()?,
            Show::Nothing => String::new(),
        })
    }
}

/// Refuses a task whose `output` leaves its directory ([`crate::task::Task::confine_output`]),
/// unless the user named the output directory with `--out`: a task file may come from someone
/// else, the command line does not (DESIGN 10).
fn confined(batch: &Batch, overrides: &Overrides) -> Result<(), CommandError> {
    if overrides.out.is_none() {
        batch.task.confine_output().map_err(BatchError::from)?;
    }
    Ok(())
}

/// Creates an output directory and its parents.
fn create_dir(dir: &Path) -> Result<(), CommandError> {
    std::fs::create_dir_all(dir).map_err(|source| CommandError::OutputDir {
        dir: dir.to_path_buf(),
        source,
    })
}

/// Each failed case as a line for standard error, and [`CommandError::CasesFailed`] if any.
fn case_failures<'a, E: std::fmt::Display + 'a>(
    failures: impl Iterator<Item = (&'a String, &'a E)>,
    total: usize,
    notes: &mut Vec<String>,
) -> Result<(), CommandError> {
    let mut failed = 0;
    for (name, e) in failures {
        notes.push(format!("error: case {name}: {e}"));
        failed += 1;
    }
    match failed {
        0 => Ok(()),
        failed => Err(CommandError::CasesFailed { failed, total }),
    }
}
