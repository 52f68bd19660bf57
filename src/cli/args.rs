//! The command line's arguments as clap parses them, and the small value parsers of the options
//! that are more than a number (`--posture`, `--theta9`). Nothing here runs anything: the
//! arguments become the commands' options in [`super::run`].

use crate::engine::series::DEFAULT_ORDER;
use crate::kinematics::closed_loop::DEFAULT_PIVOT_M;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Plans an industrial robot's tool path through the wrist singularity of an offset wrist.
#[derive(Parser, Debug)]
#[command(name = "wristcross", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    /// The subcommand.
    pub command: Command,
}

/// `--tilt-about`: where the deflection tilt is centred (DESIGN 3.3).
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Tilt {
    /// Tilt the tool motion about ω7 through the TCP.
    Tcp,
    /// Tilt it about a line ∥ ω7 through the joint-9 pivot.
    Pivot,
}

/// `plan --export`: the format of the trajectory export.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ExportArg {
    /// JSON.
    Json,
    /// YAML.
    Yaml,
}

/// `trace --path`: which path to trace.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum PathArg {
    /// The actual path, θ7 = 0 (tool exactly at its desired pose).
    Actual,
    /// An adjusted path at constant C4/C9 (--ratio), θ7 free and least for each posture.
    Adjusted,
}

/// The robot of `inspect` and `trace`.
#[derive(clap::Args, Debug)]
pub struct RobotArgs {
    /// The robot description (URDF).
    pub urdf: PathBuf,
    /// Tip link of the chain (default: `tcp`, else the one leaf after six moving joints).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Tool length beyond the tip link origin along the joint-6 axis, in metres.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub tool_length: f64,
    /// Start the chain at this link (joints above it, e.g. a linear track, are left out).
    #[arg(long, value_name = "LINK")]
    pub root: Option<String>,
    /// Reference posture: joint angles in degrees, NAME=DEG,... by URDF joint name or j1 … j6
    /// (the others at 0); joint 5 is moved to the nearest angle of ω4 ∥ ω6.
    #[arg(long, value_name = "NAME=DEG,...", allow_hyphen_values = true, value_parser = parse_posture)]
    pub posture: Option<Posture>,
}

/// Joint angles of `--posture` (rad), by name.
#[derive(Clone, Debug)]
pub struct Posture(pub Vec<(String, f64)>);

/// Parses `--posture NAME=DEG,...` into angles in radians by joint name.
pub(crate) fn parse_posture(s: &str) -> Result<Posture, String> {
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
pub struct BatchArgs {
    /// The task file (YAML); `-` reads it from standard input (relative paths in it are then
    /// resolved against the working directory).
    pub task: PathBuf,
    /// Output directory (default: the task's `output`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Deflection construction, overriding the task's `tilt_about`.
    #[arg(long, value_enum)]
    pub tilt_about: Option<Tilt>,
    /// Write the table's CSV to this file instead of the output directory's (`analysis.csv`,
    /// `summary.csv`); `-`: standard output, and no table on the terminal.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Print the results as JSON on standard output instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Report the stage times (`time_*_ms`); without it they are left empty, so that the
    /// same inputs give byte-identical outputs.
    #[arg(long)]
    pub timings: bool,
    /// Cases computed at once (default: one per core), held to at most one thread per case and
    /// four per core (what can be used); the outputs are the same for any number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print a URDF robot's chain, wrist class and offset, the joint-5 angle of ω4 ∥ ω6 and the
    /// tool length.
    Inspect {
        #[allow(missing_docs)]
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
        #[allow(missing_docs)]
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Plan and execute the crossing of every case of a task: the avoidance maneuver between
    /// the actual path before and after the singularity, as a table in the shape of the paper's
    /// Tables 2/3, `summary.csv` and one trajectory CSV per case (`<case>.csv`) in the task's
    /// output directory.
    Plan {
        #[allow(missing_docs)]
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
        #[allow(missing_docs)]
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

/// The largest |C4/C9| `trace --ratio` takes: a thousand times the paper's highest limit (48)
/// and more than any wrist turns; the task's `rate_limit` has the same bound.
pub(crate) const MAX_RATIO: f64 = crate::task::MAX_RATE_LIMIT;

/// Parses `FROM:TO` (degrees).
pub(crate) fn parse_range(s: &str) -> Result<(f64, f64), String> {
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
        return Err(format!(
            "FROM ({}) must be below TO ({})",
            crate::error::Num(a),
            crate::error::Num(b)
        ));
    }
    Ok((a, b))
}
