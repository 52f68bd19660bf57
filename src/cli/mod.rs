//! The command line: the arguments ([`args`], clap) turned into each command's options, the
//! command run, and what it leaves shown on the terminal ([`terminal`]). `main.rs` only parses
//! and hands over.

pub(crate) mod args;
pub(crate) mod terminal;

use crate::case::batch::Overrides;
use crate::commands::{
    self, analyze, compare, inspect, plan, trace, BatchIo, CommandError, Finished, Show,
};
use crate::kinematics::closed_loop::TiltCentre;
use crate::task::ExportFormat;
use args::{BatchArgs, Command, ExportArg, PathArg, RobotArgs, Tilt, MAX_RATIO};
use std::path::{Path, PathBuf};

pub use args::Cli;
pub use terminal::{clap_exit, exit};

/// Runs one subcommand: its files written, then its report on the terminal, its failures as the
/// error returned.
pub fn run(command: Command) -> Result<(), CommandError> {
    terminal::show(dispatch(command)?)
}

fn dispatch(command: Command) -> Result<Finished, CommandError> {
    match command {
        Command::Inspect {
            robot,
            json,
            deflection,
            pivot,
            tilt_about,
        } => inspect::run(&inspect_options(robot, deflection, pivot, tilt_about), json),
        Command::Analyze { batch } => {
            let (task, overrides, csv, show) = batch_options(batch)?;
            with_batch_io(csv, show, |io| analyze::run(&task, &overrides, io))
        }
        Command::Plan {
            batch,
            plot,
            export,
            summary_only,
        } => {
            let (task, mut overrides, csv, show) = batch_options(batch)?;
            overrides.export = export.map(|e| match e {
                ExportArg::Json => ExportFormat::Json,
                ExportArg::Yaml => ExportFormat::Yaml,
            });
            // each case's trajectory (and export) is written, and its figures drawn, as soon
            // as it is planned
            let files = plan::CaseFiles {
                write: !summary_only,
                plot,
            };
            with_batch_io(csv, show, |io| plan::run(&task, &overrides, files, io))
        }
        Command::Compare { tasks } => compare::run(&tasks),
        Command::Trace {
            robot,
            deflection,
            tilt_about,
            pivot,
            theta9,
            order,
            path,
            ratio,
            out,
        } => {
            let range = args::parse_range(&theta9).map_err(|reason| CommandError::Option {
                option: "--theta9",
                reason,
            })?;
            if ratio.is_nan() || ratio.abs() > MAX_RATIO {
                return Err(CommandError::Option {
                    option: "--ratio",
                    reason: format!(
                        "{ratio:e} is not a C4/C9 a wrist turns at (|C4/C9| ≤ {MAX_RATIO:e})"
                    ),
                });
            }
            let opts = trace::TraceOptions {
                urdf: robot.urdf,
                tip: robot.tip,
                tool_length_m: robot.tool_length,
                deflection_rad: deflection.to_radians(),
                tilt: tilt_centre(tilt_about),
                pivot_m: pivot,
                theta9_paper_rad: (range.0.to_radians(), range.1.to_radians()),
                order,
                path: match path {
                    PathArg::Actual => trace::PathKind::Actual,
                    PathArg::Adjusted => trace::PathKind::Adjusted { ratio_paper: ratio },
                },
                root: robot.root,
                posture: robot.posture.map(|p| p.0),
            };
            trace::run(&opts, out.as_deref())
        }
    }
}

/// The options of `inspect`.
fn inspect_options(
    robot: RobotArgs,
    deflection: Option<f64>,
    pivot: f64,
    tilt_about: Tilt,
) -> inspect::InspectOptions {
    inspect::InspectOptions {
        urdf: robot.urdf,
        tip: robot.tip,
        tool_length_m: robot.tool_length,
        deflection_rad: deflection.map(f64::to_radians),
        pivot_m: pivot,
        tilt: tilt_centre(tilt_about),
        root: robot.root,
        posture: robot.posture.map(|p| p.0),
    }
}

/// The task, the overrides of the task, where the table's CSV goes and what the terminal shows.
fn batch_options(
    b: BatchArgs,
) -> Result<(PathBuf, Overrides, Option<PathBuf>, Show), CommandError> {
    let csv_to_stdout = b.csv.as_deref() == Some(Path::new("-"));
    let show = match (b.json, csv_to_stdout) {
        (true, true) => {
            return Err(CommandError::Option {
                option: "--json",
                reason: "standard output already carries the CSV (--csv -)".into(),
            })
        }
        (true, false) => Show::Json,
        (false, true) => Show::Nothing,
        (false, false) => Show::Table,
    };
    let overrides = Overrides {
        out: b.out,
        tilt: b.tilt_about.map(tilt_centre),
        timings: b.timings,
        export: None,
        jobs: b.jobs.map(usize::from),
    };
    Ok((b.task, overrides, b.csv, show))
}

/// Runs a batch command with a progress bar on the terminal and its notes on standard error.
fn with_batch_io(
    csv: Option<PathBuf>,
    show: Show,
    command: impl FnOnce(&BatchIo) -> Result<Finished, CommandError>,
) -> Result<Finished, CommandError> {
    let bar = terminal::Progress::default();
    let progress = |done, total| bar.update(done, total);
    let io = commands::BatchIo {
        csv,
        show,
        progress: &progress,
        note: &terminal::note,
    };
    command(&io)
}

fn tilt_centre(t: Tilt) -> TiltCentre {
    match t {
        Tilt::Tcp => TiltCentre::Tcp,
        Tilt::Pivot => TiltCentre::Pivot,
    }
}
