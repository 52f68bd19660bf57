//! The `wristcross` command line: parses arguments, calls the library, maps errors to the exit
//! codes of [`wristcross::exit_codes`].

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use wristcross::closed_loop::{TiltCentre, DEFAULT_PIVOT_M};
use wristcross::commands::analyze::{analyze, Overrides};
use wristcross::commands::compare::compare;
use wristcross::commands::inspect::{inspect, InspectOptions};
use wristcross::commands::trace::{trace, PathKind, TraceOptions};
use wristcross::commands::CommandError;
use wristcross::exit_codes;
use wristcross::output::write_atomic;
use wristcross::series::DEFAULT_ORDER;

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
    },
    /// Analyse every case of a task: least-maximum deviation, singularities on the actual path
    /// and the class of the actual path, as a table in the shape of the paper's Tables 2/3 and
    /// as CSV (`analysis.csv` in the task's output directory).
    Analyze {
        /// The task file (YAML).
        task: PathBuf,
        /// Output directory (default: the task's `output`).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Deflection construction, overriding the task's `tilt_about`.
        #[arg(long, value_enum)]
        tilt_about: Option<Tilt>,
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
        /// Write the CSV here (atomically) instead of to standard output.
        #[arg(long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::from(exit_codes::OK as u8),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Runs one subcommand: its report on standard output, its files written, its failures as the
/// error returned.
fn run(command: Command) -> Result<(), CommandError> {
    match command {
        Command::Inspect { robot, json } => {
            let report = inspect(&InspectOptions {
                urdf: robot.urdf,
                tip: robot.tip,
                tool_length_m: robot.tool_length,
            })?;
            if json {
                stdout(&report.json()?);
            } else {
                stdout(&report.text());
            }
            Ok(())
        }
        Command::Analyze {
            task,
            out,
            tilt_about,
        } => run_analyze(
            &task,
            &Overrides {
                out,
                tilt: tilt_about.map(tilt_centre),
            },
        ),
        Command::Compare { tasks } => {
            let report = compare(&tasks)?;
            stdout(&report.markdown());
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
            })?;
            let csv = report.csv()?;
            eprint!("{}", report.summary());
            match out {
                Some(path) => write_atomic(&path, csv.as_bytes())?,
                None => stdout(&csv),
            }
            Ok(())
        }
    }
}

fn tilt_centre(t: Tilt) -> TiltCentre {
    match t {
        Tilt::Tcp => TiltCentre::Tcp,
        Tilt::Pivot => TiltCentre::Pivot,
    }
}

fn run_analyze(task: &std::path::Path, overrides: &Overrides) -> Result<(), CommandError> {
    use std::io::IsTerminal;
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let report = analyze(task, overrides, |done, total| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    stdout(&report.text());
    let dir = &report.task.output;
    std::fs::create_dir_all(dir).map_err(|source| CommandError::OutputDir {
        dir: dir.clone(),
        source,
    })?;
    let path = dir.join("analysis.csv");
    write_atomic(&path, report.csv()?.as_bytes())?;
    eprintln!("wrote {}", path.display());
    let failed = report.failures();
    if failed > 0 {
        for c in &report.cases {
            if let Err(e) = &c.outcome {
                eprintln!("error: case {}: {e}", c.case.name);
            }
        }
        return Err(CommandError::CasesFailed {
            failed,
            total: report.cases.len(),
        });
    }
    Ok(())
}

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

/// Writes to standard output; a closed pipe (`wristcross ... | head`) ends the process quietly
/// with success, as the reader asked for no more, instead of a panic.
fn stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(exit_codes::OK);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(exit_codes::OUTPUT_FAILED);
    }
}
