//! `wristcross trace`: the actual path (or an adjusted path) of a robot at one tool deflection
//! over a θ9 interval, on every inverse-kinematic branch, as CSV: the curves of Figs. 4-7.
//!
//! θ9 and C4/C9 are reported with the paper's sign of θ9, which is the loop's own sign (DESIGN
//! 3.4, converted in one place, [`crate::kinematics::joints::theta9_paper`]); joint 6 is the
//! physical angle θ6W = θ6 + θ8.

use super::{CommandError, Finished};
use crate::engine::follow::{order_is_followable, FollowSettings, Follower, MIN_FOLLOW_ORDER};
use crate::engine::series::MAX_ORDER;
use crate::error::{LoopError, Num, SeriesError};
use crate::io::output::write_atomic;
use crate::kinematics::closed_loop::{ClosedLoop, LoopSetup, RobotModel, TiltCentre};
use crate::kinematics::joints::{ratio_loop, theta9_loop};
use crate::method::locate::closed_start;
use crate::method::trace::{actual_path_segments, trace_adjusted, Exit, Sample, Trace};
use crate::report::csv::to_csv;
use crate::report::rows::TraceRow;
use crate::report::{text, ReportError};
use std::path::PathBuf;

/// Which path to trace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PathKind {
    /// θ7 = 0.
    Actual,
    /// Constant C4/C9, θ7 free and stationary in θ6.
    Adjusted {
        /// The ratio C4/C9 (paper sign of θ9).
        ratio_paper: f64,
    },
}

/// Options of `trace`.
#[derive(Clone, Debug)]
pub(crate) struct TraceOptions {
    /// The URDF.
    pub urdf: PathBuf,
    /// Tip link.
    pub tip: Option<String>,
    /// Tool length beyond the tip link (m).
    pub tool_length_m: f64,
    /// Tool deflection (rad).
    pub deflection_rad: f64,
    /// Deflection construction.
    pub tilt: TiltCentre,
    /// Joint-9 pivot distance (m).
    pub pivot_m: f64,
    /// θ9 interval, paper sign (rad).
    pub theta9_paper_rad: (f64, f64),
    /// Series order.
    pub order: usize,
    /// Which path.
    pub path: PathKind,
    /// The link the chain starts at (`--root`, DESIGN 13.4).
    pub root: Option<String>,
    /// The reference posture (`--posture`, rad by joint name; DESIGN 13); `None`: the URDF zero
    /// with joint 5 at ω4 ∥ ω6.
    pub posture: Option<Vec<(String, f64)>>,
}

/// Why `trace` failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TraceError {
    /// Bad robot description, or no loop for it.
    #[error(transparent)]
    Loop(#[from] LoopError),
    /// The θ9 interval is empty or not finite.
    #[error("--theta9: FROM must be below TO (got {}:{})", Num(*from_deg), Num(*to_deg))]
    Interval {
        /// FROM (deg).
        from_deg: f64,
        /// TO (deg).
        to_deg: f64,
    },
    /// The series order is one path following cannot use.
    #[error(
        "--order {order} is outside {min}..={max} (path following estimates the truncation \
         error from the last two series terms)"
    )]
    Order {
        /// The order given.
        order: usize,
        /// The lowest accepted.
        min: usize,
        /// The highest accepted.
        max: usize,
    },
    /// The deflection is not finite or not within ±90°.
    #[error("--deflection {}° must be finite and within ±90°", Num(*deg))]
    Deflection {
        /// The deflection given (deg).
        deg: f64,
    },
    /// The pivot distance is not a positive number.
    #[error("--pivot {} m must be a positive number", Num(*m))]
    Pivot {
        /// The distance given (m).
        m: f64,
    },
    /// The ratio is not finite.
    #[error("--ratio {ratio} must be a finite number")]
    Ratio {
        /// The ratio given.
        ratio: f64,
    },
    /// The `--posture` cannot be used.
    #[error("--posture: {0}")]
    Posture(#[from] crate::kinematics::robot::posture::PostureError),
    /// The method failed.
    #[error("tracing failed: {0}")]
    Series(#[from] SeriesError),
    /// The CSV could not be rendered.
    #[error(transparent)]
    Report(#[from] ReportError),
}

impl TraceError {
    /// The process exit code for this error: bad input for the options and the robot, an
    /// internal failure for the method.
    pub fn exit_code(&self) -> i32 {
        match self {
            TraceError::Series(e) => e.exit_code(),
            TraceError::Report(e) => e.exit_code(),
            TraceError::Loop(e) => e.exit_code(),
            _ => crate::exit_codes::BAD_INPUT,
        }
    }
}

/// The result of `trace`.
#[derive(Clone, Debug)]
pub(crate) struct TraceReport {
    /// The loop traced.
    pub lp: ClosedLoop,
    /// Segments, each a connected piece of path.
    pub segments: Vec<Trace>,
}

/// Runs the trace.
pub(crate) fn trace(opts: &TraceOptions) -> Result<TraceReport, TraceError> {
    let (from, to) = opts.theta9_paper_rad;
    if !(from.is_finite() && to.is_finite()) || from >= to {
        return Err(TraceError::Interval {
            from_deg: from.to_degrees(),
            to_deg: to.to_degrees(),
        });
    }
    if !order_is_followable(opts.order) {
        return Err(TraceError::Order {
            order: opts.order,
            min: MIN_FOLLOW_ORDER,
            max: MAX_ORDER,
        });
    }
    if !opts.deflection_rad.is_finite() || opts.deflection_rad.abs() >= std::f64::consts::FRAC_PI_2
    {
        return Err(TraceError::Deflection {
            deg: opts.deflection_rad.to_degrees(),
        });
    }
    if !(opts.pivot_m.is_finite() && opts.pivot_m > 0.0) {
        return Err(TraceError::Pivot { m: opts.pivot_m });
    }
    if let PathKind::Adjusted { ratio_paper } = opts.path {
        if !ratio_paper.is_finite() {
            return Err(TraceError::Ratio { ratio: ratio_paper });
        }
    }
    let setup = LoopSetup {
        deflection_rad: opts.deflection_rad,
        pivot_m: opts.pivot_m,
        tilt: opts.tilt,
        seam: None,
    };
    let model = RobotModel::load(&crate::kinematics::robot::urdf::LoadOptions {
        root: opts.root.as_deref(),
        tip: opts.tip.as_deref(),
        tool_length_m: opts.tool_length_m,
        ..crate::kinematics::robot::urdf::LoadOptions::file(&opts.urdf)
    })?;
    let reference = match &opts.posture {
        Some(angles) => Some(crate::kinematics::robot::posture::reference_from_angles(
            &model.robot,
            angles,
        )?),
        None => None,
    };
    let lp = model.loop_at(reference.as_ref(), setup);
    let settings = FollowSettings {
        order: opts.order,
        ..FollowSettings::default()
    };
    let f = Follower { lp: &lp, settings };
    let (a, b) = (theta9_loop(from), theta9_loop(to));
    let mut segments = Vec::new();
    match opts.path {
        PathKind::Actual => {
            segments = actual_path_segments(&f, a, b, 4)?;
        }
        PathKind::Adjusted { ratio_paper } => {
            let q0 = closed_start(&f)?;
            let ratio = ratio_loop(ratio_paper);
            let back = trace_adjusted(&f, &q0, a, ratio)?;
            let fwd = trace_adjusted(&f, &q0, b, ratio)?;
            let mut samples: Vec<Sample> = back.samples.into_iter().rev().collect();
            samples.extend(fwd.samples.into_iter().skip(1));
            segments.push(Trace {
                samples,
                exit: Exit::End,
                steps: back.steps + fwd.steps,
                events: Vec::new(),
            });
        }
    }
    Ok(TraceReport { lp, segments })
}

impl TraceReport {
    /// The samples as CSV (θ9 in the paper's sign).
    pub(crate) fn csv(&self) -> Result<String, ReportError> {
        let rows = TraceRow::rows(&self.segments, self.lp.roll_sign());
        to_csv(&TraceRow::header(&self.lp.robot.joint_names()), &rows)
    }

    /// A one-line summary per segment.
    pub(crate) fn summary(&self) -> String {
        text::trace_summary(&self.segments)
    }
}

/// `trace`: the CSV written to `out` (a regular file replaced atomically, a device or FIFO in
/// place, `-` standard output) or handed back for standard output, and the summary, one line
/// per segment, for standard error whether or not the CSV could be written.
pub(crate) fn run(
    opts: &TraceOptions,
    out: Option<&std::path::Path>,
) -> Result<Finished, CommandError> {
    let report = trace(opts)?;
    let csv = report.csv()?;
    let notes = report.summary().lines().map(String::from).collect();
    let (stdout, result) = match out {
        // `--out -` and links to standard output: a reader gone is no failure
        Some(path) => match write_atomic(path, csv.as_bytes()) {
            Err(e) if !e.is_broken_pipe() => (String::new(), Err(e.into())),
            _ => (String::new(), Ok(())),
        },
        None => (csv, Ok(())),
    };
    Ok(Finished {
        stdout,
        notes,
        result,
    })
}
