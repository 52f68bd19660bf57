//! The `wristcross` command line: parses arguments, calls the library, maps errors to the exit
//! codes of [`wristcross::exit_codes`].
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

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use wristcross::commands::analyze::{analyze, Overrides};
use wristcross::commands::compare::compare;
use wristcross::commands::inspect::{inspect, InspectOptions};
use wristcross::commands::plan::{plan_streamed, CaseFiles, CaseFilesError};
use wristcross::commands::trace::{trace, PathKind, TraceOptions};
use wristcross::commands::CommandError;
use wristcross::engine::series::DEFAULT_ORDER;
use wristcross::exit_codes;
use wristcross::io::output::{write_atomic, OutputError};
use wristcross::io::sink::{stdout_open, write_stderr, write_stdout};
use wristcross::kinematics::closed_loop::{TiltCentre, DEFAULT_PIVOT_M};
use wristcross::report::trajectory::ExportFormat;

/// Plans an industrial robot's tool path through the wrist singularity of an offset wrist.
#[derive(Parser, Debug)]
#[command(name = "wristcross", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Tilt {
    /// Tilt the tool motion about ω7 through the TCP.
    Tcp,
    /// Tilt it about a line ∥ ω7 through the joint-9 pivot.
    Pivot,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ExportArg {
    /// JSON.
    Json,
    /// YAML.
    Yaml,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum PathArg {
    /// The actual path, θ7 = 0 (tool exactly at its desired pose).
    Actual,
    /// An adjusted path at constant C4/C9 (--ratio), θ7 free and least for each posture.
    Adjusted,
}

/// The robot of `inspect` and `trace`.
#[derive(clap::Args, Debug)]
struct RobotArgs {
    /// The robot description (URDF).
    urdf: PathBuf,
    /// Tip link of the chain (default: `tcp`, else the one leaf after six moving joints).
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Tool length beyond the tip link origin along the joint-6 axis, in metres.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    tool_length: f64,
    /// Start the chain at this link (joints above it, e.g. a linear track, are left out).
    #[arg(long, value_name = "LINK")]
    root: Option<String>,
    /// Reference posture: joint angles in degrees, NAME=DEG,... by URDF joint name or j1 … j6
    /// (the others at 0); joint 5 is moved to the nearest angle of ω4 ∥ ω6.
    #[arg(long, value_name = "NAME=DEG,...", allow_hyphen_values = true, value_parser = parse_posture)]
    posture: Option<Posture>,
}

/// Joint angles of `--posture` (rad), by name.
#[derive(Clone, Debug)]
struct Posture(Vec<(String, f64)>);

fn parse_posture(s: &str) -> Result<Posture, String> {
    let mut out = Vec::new();
    for item in s.split(',').map(str::trim).filter(|i| !i.is_empty()) {
        let Some((name, deg)) = item.split_once('=') else {
            return Err(format!("'{item}' is not NAME=DEG"));
        };
        let deg: f64 = deg
            .trim()
            .parse()
            .map_err(|_| format!("'{}' in '{item}' is not a number of degrees", deg.trim()))?;
        if !deg.is_finite() {
            return Err(format!("'{item}': the angle must be finite"));
        }
        out.push((name.trim().to_string(), deg.to_radians()));
    }
    if out.is_empty() {
        return Err("give at least one NAME=DEG".into());
    }
    Ok(Posture(out))
}

/// The task and output options of the batch commands, `analyze` and `plan`.
#[derive(clap::Args, Debug)]
struct BatchArgs {
    /// The task file (YAML); `-` reads it from standard input (relative paths in it are then
    /// resolved against the working directory).
    task: PathBuf,
    /// Output directory (default: the task's `output`).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Deflection construction, overriding the task's `tilt_about`.
    #[arg(long, value_enum)]
    tilt_about: Option<Tilt>,
    /// Write the table's CSV to this file instead of the output directory's (`analysis.csv`,
    /// `summary.csv`); `-`: standard output, and no table on the terminal.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Print the results as JSON on standard output instead of the table.
    #[arg(long)]
    json: bool,
    /// Report the stage times (`time_*_ms`); without it they are left empty, so that the
    /// same inputs give byte-identical outputs.
    #[arg(long)]
    timings: bool,
    /// Cases computed at once (default: one per core); the outputs are the same for any number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
}

impl BatchArgs {
    /// The overrides of the task, and where the table goes.
    fn split(self) -> Result<(PathBuf, Overrides, Terminal), CommandError> {
        let terminal = Terminal::new(self.csv, self.json)?;
        let overrides = Overrides {
            out: self.out,
            tilt: self.tilt_about.map(tilt_centre),
            timings: self.timings,
            export: None,
            jobs: self.jobs.map(usize::from),
        };
        Ok((self.task, overrides, terminal))
    }
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a URDF robot's chain, wrist class and offset, the joint-5 angle of ω4 ∥ ω6 and the
    /// tool length.
    Inspect {
        #[command(flatten)]
        robot: RobotArgs,
        /// Print JSON instead of a text listing.
        #[arg(long)]
        json: bool,
        /// Also show the virtual joints 7-9 for this tool deflection (degrees).
        #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
        deflection: Option<f64>,
        /// Distance of the joint-9 pivot beyond the TCP, in metres (with --deflection).
        #[arg(long, value_name = "M", default_value_t = DEFAULT_PIVOT_M)]
        pivot: f64,
        /// Where the deflection tilt is centred (with --deflection).
        #[arg(long, value_enum, default_value = "tcp")]
        tilt_about: Tilt,
    },
    /// Analyse every case of a task: least-maximum deviation, singularities on the actual path
    /// and the class of the actual path, as a table in the shape of the paper's Tables 2/3 and
    /// as CSV (`analysis.csv` in the task's output directory).
    Analyze {
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Plan and execute the crossing of every case of a task: the avoidance maneuver between
    /// the actual path before and after the singularity, as a table in the shape of the paper's
    /// Tables 2/3, `summary.csv` and one trajectory CSV per case (`<case>.csv`) in the task's
    /// output directory.
    Plan {
        #[command(flatten)]
        batch: BatchArgs,
        /// Also write SVG figures beside the CSVs: per case `<case>_theta4.svg` (θ4 against
        /// θ9, the paper's Figs. 4-7) and `<case>_wrist.svg` (the wrist map, Figs. 8-9), and
        /// `sweep.svg` (deviation, class and Limit against deflection, Tables 2-3).
        #[arg(long)]
        plot: bool,
        /// Also write each case's trajectory as a ROS 2 `trajectory_msgs/JointTrajectory`
        /// (`<case>.trajectory_urdf.json`, or `…_controller.json` with the task's `controller`
        /// conventions), overriding the task's `export`.
        #[arg(long, value_enum, value_name = "FORMAT")]
        export: Option<ExportArg>,
        /// Write `summary.csv` only: every trajectory is planned, sampled and checked against
        /// the URDF's limits as usual, but not written (for large sweeps).
        #[arg(long, conflicts_with_all = ["plot", "export"])]
        summary_only: bool,
    },
    /// Compare the analysis of tasks carrying a `reference` (the paper's Tables 2/3) with the
    /// paper, row by row, under both deflection constructions; prints Markdown.
    Compare {
        /// Task files (YAML) with a `reference` table.
        #[arg(required = true)]
        tasks: Vec<PathBuf>,
    },
    /// Trace the actual path (or an adjusted path) at one tool deflection over a θ9 interval,
    /// on every inverse-kinematic branch, as CSV (the curves of the paper's Figs. 4-7).
    Trace {
        #[command(flatten)]
        robot: RobotArgs,
        /// Tool deflection, in degrees (Section 3.1).
        #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
        deflection: f64,
        /// Where the deflection tilt is centred.
        #[arg(long, value_enum, default_value = "tcp")]
        tilt_about: Tilt,
        /// Distance of the joint-9 pivot beyond the TCP, in metres.
        #[arg(long, value_name = "M", default_value_t = DEFAULT_PIVOT_M, allow_hyphen_values = true)]
        pivot: f64,
        /// θ9 interval FROM:TO in degrees (paper sign).
        #[arg(
            long,
            value_name = "FROM:TO",
            default_value = "-30:30",
            allow_hyphen_values = true
        )]
        theta9: String,
        /// Series order (angles to t^P).
        #[arg(long, value_name = "P", default_value_t = DEFAULT_ORDER)]
        order: usize,
        /// Which path.
        #[arg(long, value_enum, default_value = "actual")]
        path: PathArg,
        /// C4/C9 of the adjusted path.
        #[arg(
            long,
            value_name = "R",
            default_value_t = 0.0,
            allow_hyphen_values = true
        )]
        ratio: f64,
        /// Write the CSV here instead of to standard output (a regular file is replaced
        /// atomically; a device or FIFO is written in place; `-` is standard output).
        #[arg(long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    match run(cli.command) {
        Ok(()) => exit_code(exit_codes::OK),
        Err(e) => fail(&e, e.exit_code()),
    }
}

/// Runs one subcommand: its files written, then its report on standard output, its failures
/// as the error returned.
fn run(command: Command) -> Result<(), CommandError> {
    match command {
        Command::Inspect {
            robot,
            json,
            deflection,
            pivot,
            tilt_about,
        } => {
            let report = inspect(&InspectOptions {
                urdf: robot.urdf,
                tip: robot.tip,
                tool_length_m: robot.tool_length,
                deflection_rad: deflection.map(f64::to_radians),
                pivot_m: pivot,
                tilt: tilt_centre(tilt_about),
                root: robot.root,
                posture: robot.posture.map(|p| p.0),
            })?;
            if json {
                print(&report.json()?)
            } else {
                print(&report.text())
            }
        }
        Command::Analyze { batch } => {
            let (task, overrides, terminal) = batch.split()?;
            run_analyze(&task, &overrides, &terminal)
        }
        Command::Plan {
            batch,
            plot,
            export,
            summary_only,
        } => {
            let (task, mut overrides, terminal) = batch.split()?;
            overrides.export = export.map(|e| match e {
                ExportArg::Json => ExportFormat::Json,
                ExportArg::Yaml => ExportFormat::Yaml,
            });
            run_plan(&task, &overrides, &terminal, plot, !summary_only)
        }
        Command::Compare { tasks } => {
            let report = compare(&tasks)?;
            print(&report.markdown())?;
            match report.failures() {
                0 => Ok(()),
                failed => Err(CommandError::AnalysesFailed { failed }),
            }
        }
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
            let range = parse_range(&theta9).map_err(|reason| CommandError::Option {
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
            let report = trace(&TraceOptions {
                urdf: robot.urdf,
                tip: robot.tip,
                tool_length_m: robot.tool_length,
                deflection_rad: deflection.to_radians(),
                tilt: tilt_centre(tilt_about),
                pivot_m: pivot,
                theta9_paper_rad: (range.0.to_radians(), range.1.to_radians()),
                order,
                path: match path {
                    PathArg::Actual => PathKind::Actual,
                    PathArg::Adjusted => PathKind::Adjusted { ratio_paper: ratio },
                },
                root: robot.root,
                posture: robot.posture.map(|p| p.0),
            })?;
            let csv = report.csv()?;
            let written = match out {
                // `--out -` and links to standard output: a reader gone is no failure
                Some(path) => match write_atomic(&path, csv.as_bytes()) {
                    Err(e) if !e.is_broken_pipe() => Err(e.into()),
                    _ => Ok(()),
                },
                None => print(&csv),
            };
            write_stderr(&report.summary());
            written
        }
    }
}

fn tilt_centre(t: Tilt) -> TiltCentre {
    match t {
        Tilt::Tcp => TiltCentre::Tcp,
        Tilt::Pivot => TiltCentre::Pivot,
    }
}

/// A progress bar on standard error when it is a terminal, and its update function.
fn progress_bar() -> (
    Option<indicatif::ProgressBar>,
    impl Fn(&Option<indicatif::ProgressBar>, usize, usize),
) {
    use std::io::IsTerminal;
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let update = |bar: &Option<indicatif::ProgressBar>, done: usize, total: usize| {
        if let Some(b) = bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    (bar, update)
}

/// Where a batch command's table goes: its CSV file (`None`: the output directory's) and what
/// the terminal shows (the text table, JSON, or nothing when the CSV goes to standard output).
struct Terminal {
    csv: Option<PathBuf>,
    json: bool,
}

impl Terminal {
    fn new(csv: Option<PathBuf>, json: bool) -> Result<Self, CommandError> {
        if json && csv.as_deref() == Some(std::path::Path::new("-")) {
            return Err(CommandError::Option {
                option: "--json",
                reason: "standard output already carries the CSV (--csv -)".into(),
            });
        }
        Ok(Terminal { csv, json })
    }

    /// The CSV's path: the option's, else `default` in `dir` (created).
    fn csv_path(&self, dir: &std::path::Path, default: &str) -> Result<PathBuf, CommandError> {
        match &self.csv {
            Some(p) => Ok(p.clone()),
            None => {
                create_dir(dir)?;
                Ok(dir.join(default))
            }
        }
    }

    /// Prints the table or the JSON, unless standard output carries the CSV.
    fn show(
        &self,
        text: impl FnOnce() -> String,
        json: impl FnOnce() -> Result<String, wristcross::report::ReportError>,
    ) -> Result<(), CommandError> {
        if self.json {
            print(&json()?)
        } else if self.csv.as_deref() == Some(std::path::Path::new("-")) {
            Ok(())
        } else {
            print(&text())
        }
    }
}

fn create_dir(dir: &std::path::Path) -> Result<(), CommandError> {
    std::fs::create_dir_all(dir).map_err(|source| CommandError::OutputDir {
        dir: dir.to_path_buf(),
        source,
    })
}

fn run_plan(
    task: &std::path::Path,
    overrides: &Overrides,
    terminal: &Terminal,
    plot: bool,
    trajectories: bool,
) -> Result<(), CommandError> {
    let (bar, update) = progress_bar();
    // each case's trajectory (and export) is written as soon as it is planned; its samples are
    // kept only for the figures
    let files = CaseFiles {
        write: trajectories,
        keep: plot,
    };
    let mut report = plan_streamed(task, overrides, files, |done, total| {
        update(&bar, done, total)
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    for w in &report.warnings {
        note(&w.to_string());
    }
    // files first, then the terminal
    match report.files_error.take() {
        Some(CaseFilesError::Report(e)) => return Err(e.into()),
        Some(CaseFilesError::Output(e)) => return Err(e.into()),
        None => {}
    }
    let dir = &report.task.output;
    create_dir(dir)?;
    let planned = if trajectories {
        report.cases.len() - report.failures()
    } else {
        0
    };
    let exports = if report.export.is_some() { planned } else { 0 };
    let path = terminal.csv_path(dir, "summary.csv")?;
    write_atomic(&path, report.summary_csv()?.as_bytes())?;
    let figures = if plot {
        report.figures_svg()?
    } else {
        Vec::new()
    };
    for (name, svg) in &figures {
        write_atomic(&dir.join(name), svg.as_bytes())?;
    }
    // The files are complete; only now the terminal.
    let printed = terminal.show(|| report.text(), || report.json());
    let mut figures_note = if plot {
        let lines = match report.undrawn_lines() {
            0 => String::new(),
            n => format!(" ({n} line seams not drawn: the case figures' θ9 axis is an angle)"),
        };
        format!(" and {} figures{lines}", figures.len())
    } else {
        String::new()
    };
    if exports > 0 {
        figures_note = format!("{figures_note}, {exports} trajectory exports");
    }
    note(&format!(
        "wrote {} and {} trajectories{figures_note} in {}",
        path.display(),
        planned,
        dir.display()
    ));
    let failures = report
        .cases
        .iter()
        .filter_map(|c| c.outcome.as_ref().err().map(|e| (&c.case.name, e)));
    batch_outcome(printed, failures, report.cases.len())?;
    match report.beyond_limits() {
        0 => Ok(()),
        beyond => Err(CommandError::LimitsExceeded {
            beyond,
            total: report.cases.len(),
        }),
    }
}

fn run_analyze(
    task: &std::path::Path,
    overrides: &Overrides,
    terminal: &Terminal,
) -> Result<(), CommandError> {
    let (bar, update) = progress_bar();
    let report = analyze(task, overrides, |done, total| update(&bar, done, total))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    for w in &report.warnings {
        note(&w.to_string());
    }
    let path = terminal.csv_path(&report.task.output, "analysis.csv")?;
    write_atomic(&path, report.csv()?.as_bytes())?;
    // The file is complete; only now the terminal.
    let printed = terminal.show(|| report.text(), || report.json());
    note(&format!("wrote {}", path.display()));
    let failures = report
        .cases
        .iter()
        .filter_map(|c| c.outcome.as_ref().err().map(|e| (&c.case.name, e)));
    batch_outcome(printed, failures, report.cases.len())
}

/// The end of a batch command, once its files are written and its table printed: each failed
/// case named on standard error, then the printing's own failure, then
/// [`CommandError::CasesFailed`] if any case failed.
fn batch_outcome<'a, E: std::fmt::Display + 'a>(
    printed: Result<(), CommandError>,
    failures: impl Iterator<Item = (&'a String, &'a E)>,
    total: usize,
) -> Result<(), CommandError> {
    let mut failed = 0;
    for (name, e) in failures {
        note(&format!("error: case {name}: {e}"));
        failed += 1;
    }
    printed?;
    if failed > 0 {
        return Err(CommandError::CasesFailed { failed, total });
    }
    Ok(())
}

/// The largest |C4/C9| `trace --ratio` takes: a thousand times the paper's highest limit (48)
/// and more than any wrist turns.
const MAX_RATIO: f64 = 1e4;

/// Parses `FROM:TO` (degrees).
fn parse_range(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("'{s}' is not FROM:TO"))?;
    let parse = |x: &str| {
        x.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{x}' is not a finite number of degrees"))
    };
    let (a, b) = (parse(a)?, parse(b)?);
    if a >= b {
        return Err(format!("FROM ({a}) must be below TO ({b})"));
    }
    Ok((a, b))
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

/// The exit of a command line clap did not accept, or of `--help` / `--version`: clap's own
/// exit code, after its message; [`exit_codes::OUTPUT_FAILED`] if help or version text (which
/// goes to standard output) could not be written, as for any other output.
fn clap_exit(e: &clap::Error) -> ExitCode {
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

/// A line on standard error; never panics (a failure to write it is ignored).
fn note(line: &str) {
    write_stderr(&format!("{line}\n"));
}

/// `error: <what>` on standard error, and the exit code.
fn fail(what: &dyn std::fmt::Display, code: i32) -> ExitCode {
    note(&format!("error: {what}"));
    exit_code(code)
}

fn exit_code(code: i32) -> ExitCode {
    ExitCode::from(u8::try_from(code).unwrap_or(u8::MAX))
}
