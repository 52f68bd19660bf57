//! The library side of each CLI subcommand: option handling and report assembly; the method is
//! in [`crate::method`], the rendering in [`crate::report`]. `main.rs` only parses arguments,
//! calls one `run` and exits with the error's own [`CommandError::exit_code`].

pub mod analyze;
pub mod compare;
pub mod inspect;
pub mod plan;
pub mod trace;

/// Why a subcommand failed, each kind with its exit code ([`crate::exit_codes`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CommandError {
    /// `analyze` or `compare` could not run.
    #[error(transparent)]
    Analyze(#[from] analyze::AnalyzeError),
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
        dir: std::path::PathBuf,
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
            CommandError::Analyze(e) => e.exit_code(),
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
