//! `wristcross plan`: every case of a task crossed (Sections 3.1-3.5): the least-maximum point,
//! the planned maneuver and its execution as a sampled joint trajectory, checked against the
//! URDF's joint limits. Printed as a table in the shape of Tables 2/3; written as
//! `summary.csv` and one trajectory CSV per case.
//!
//! One failing case does not stop the others: it is reported with its reason, and the command
//! exits with [`crate::exit_codes::CASES_FAILED`]; a trajectory beyond a URDF joint limit marks
//! its case (status `limits`, the joint, time and value named) and the command exits with
//! [`crate::exit_codes::LIMITS_EXCEEDED`] when nothing failed outright.
//!
//! **Signs.** θ9 and C4/C9 are reported with the paper's sign of θ9 ([`crate::kinematics::joints`]);
//! `limit_c4_per_c9` is the maneuver's own peak C4/C9 in that sign, as every C4/C9 of the
//! trajectory CSV.

use crate::commands::analyze::{AnalyzeError, Batch};
use crate::engine::follow::{FollowSettings, Follower};
use crate::error::{SeriesError, Stage};
use crate::kinematics::closed_loop::Seam;
use crate::kinematics::closed_loop::{ClosedLoop, LoopSetup, RobotModel};
use crate::kinematics::joints::{Theta9Display, J4, J7, J9};
use crate::kinematics::robot::{Robot, DOF};
use crate::method::classes::{actual_path_class, classifying, PathClass};
use crate::method::least_max::{least_max, LeastMax, STATIONARITY_TOL};
use crate::method::locate::locate;
use crate::method::maneuver::execute::{execute_crossing, Crossing, Segment, Span};
use crate::method::maneuver::plan::{plan_maneuver, ManeuverLimits, ManeuverPlan, PlanError};
use crate::method::maneuver::sample::{
    maneuver_step_ends, peak_rates_per_theta9, sample_crossing, PeakRate, TrajectorySample,
    MAX_SAMPLES,
};
use crate::method::seam::equivalent_deflection;
use crate::method::singular::located;
use crate::method::trace::Trace;
use crate::reference::PaperRow;
use crate::report::csv::{to_csv, SummaryRow, TrajectoryRow};
use crate::report::figures::{CaseFigure, SweepFigure};
use crate::report::svg::{self, FigureError};
use crate::report::trajectory::{self, ExportFormat, JointMap, JointTrajectory};
use crate::report::view::PlanCaseView;
use crate::report::{text, ReportError};
use crate::task::SeamSpan;
use crate::task::{Case, Task};
use nalgebra::Point3;
use std::path::Path;
use std::time::Instant;

/// Why one case could not be planned.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CaseError {
    /// The loop could not be built or followed (locating, least maximum, classification).
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// The maneuver could not be planned (Sections 3.3-3.4.3).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A seam whose closest approach to the singularity lies outside the part covered.
    #[error(
        "the seam's closest approach to the singularity (θ9ref = {theta9_ref}) is not inside \
         the part covered ({first} to {last}): there is no crossing to plan on it"
    )]
    SeamMissesSingularity {
        /// θ9ref (deg, or mm for a line).
        theta9_ref: Theta9Display,
        /// The span's first θ9.
        first: Theta9Display,
        /// Its last θ9.
        last: Theta9Display,
    },
    /// The maneuver needs more of the seam than the part covered.
    #[error(
        "the maneuver runs from θ9 = {start} to {end}, beyond the part of the seam covered \
         ({first} to {last}): lengthen the seam"
    )]
    ManeuverBeyondSeam {
        /// The maneuver's Start (deg, or mm for a line).
        start: Theta9Display,
        /// Its End.
        end: Theta9Display,
        /// The span's first θ9.
        first: Theta9Display,
        /// Its last θ9.
        last: Theta9Display,
    },
    /// The sample period is too short for the trajectory's length.
    #[error(
        "a sample every {period_s:e} s would give the trajectory more than {limit} samples; \
         choose a longer `sample_period`"
    )]
    TooManySamples {
        /// The task's sample period (s).
        period_s: f64,
        /// The most samples a trajectory may have.
        limit: usize,
    },
    /// The task gives a TCP `speed`, but the TCP does not move with joint 9 (it lies on
    /// joint 9's axis), so no traversal rate gives that speed.
    #[error(
        "the TCP moves {travel_m:e} m per radian of θ9 (it is on joint 9's axis): no traversal \
         rate gives the task's `speed`; give `traversal_rate` instead"
    )]
    NoTcpTravel {
        /// |dTCP/dθ9| (m/rad).
        travel_m: f64,
    },
}

/// The highest TCP speed at which every joint stays within its URDF velocity limit through the
/// whole crossing (DESIGN 14.2).
#[derive(Clone, Debug, PartialEq)]
pub struct SafeSpeed {
    /// The speed (m/s), rounded down by a part in 10⁹ and then to the CSV's ten decimals, so
    /// that the value as printed is safe.
    pub speed_m_s: f64,
    /// The URDF name of the joint that binds: at a higher speed it is the first beyond its
    /// velocity limit.
    pub joint: String,
    /// Its peak |dθj/dθ9| over the crossing.
    pub peak: PeakRate,
}

/// The relative margin by which [`SafeSpeed::speed_m_s`] is rounded down before it is rounded
/// to the CSV's decimals: the rates of the samples are computed in floating point from the
/// same series, and where the binding joint's peak is a plateau (joint 4 at a constant C4/C9)
/// many samples reach it exactly.
pub const SAFE_SPEED_MARGIN: f64 = 1e-9;

/// The highest safe TCP speed of a crossing (m/s) from the joints' peak |dθj/dθ9| and the TCP's
/// travel per radian of θ9 (`travel_m`): joint j's rate is |dθj/dθ9| · C9 and C9 = speed /
/// travel, so it stays within its limit vⱼ up to speed vⱼ · travel / peakⱼ. `None` where no
/// joint with a velocity limit moves.
pub fn highest_safe_speed(
    robot: &Robot,
    peaks: &[PeakRate; DOF],
    travel_m: f64,
) -> Option<SafeSpeed> {
    let mut best: Option<(f64, usize)> = None;
    for (j, p) in peaks.iter().enumerate() {
        let Some(v) = robot.joints[j].limits.velocity else {
            continue;
        };
        if p.per_theta9.is_nan() || p.per_theta9 <= 0.0 {
            continue;
        }
        let s = v * travel_m / p.per_theta9;
        if best.is_none_or(|(b, _)| s < b) {
            best = Some((s, j));
        }
    }
    let (s, j) = best?;
    let digits = 10f64.powi(crate::report::DECIMALS as i32);
    Some(SafeSpeed {
        speed_m_s: (s * (1.0 - SAFE_SPEED_MARGIN) * digits).floor() / digits,
        joint: robot.joints[j].name.clone(),
        peak: peaks[j],
    })
}

/// A joint limit of the URDF exceeded by a trajectory sample.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// The URDF joint name.
    pub joint: String,
    /// `position` or `velocity`.
    pub kind: &'static str,
    /// Time of the first sample beyond the limit (s).
    pub time_s: f64,
    /// The value there (rad or rad/s).
    pub value: f64,
    /// The limit exceeded (rad or rad/s).
    pub limit: f64,
    /// How many of the trajectory's regular samples (the CSV's rows) are beyond it; 0 when
    /// only a maneuver step end between two samples is.
    pub samples: usize,
}

impl std::fmt::Display for LimitViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (v, l, unit) = if self.kind == "position" {
            (self.value.to_degrees(), self.limit.to_degrees(), "°")
        } else {
            (self.value, self.limit, " rad/s")
        };
        write!(
            f,
            "{} {} {:.4}{unit} beyond its limit {:.4}{unit} at t = {:.4} s ",
            self.joint, self.kind, v, l, self.time_s
        )?;
        match self.samples {
            0 => write!(f, "(between samples, at a maneuver step end)"),
            n => write!(f, "({n} samples)"),
        }
    }
}

/// Wall-clock time of each stage of one case (s), as the paper times them (Section 4).
#[derive(Clone, Copy, Debug, Default)]
pub struct PlanTimes {
    /// Locate the singularity and the least-maximum point (Sections 3.1, 3.2).
    pub locate_s: f64,
    /// Plan the maneuver (Sections 3.3-3.4.3).
    pub plan_s: f64,
    /// Execute the maneuver and the actual path on either side (Section 3.5).
    pub execute_s: f64,
    /// Classify the actual path over the window (for the table's class column; not part of
    /// the paper's timing).
    pub classify_s: f64,
}

/// A planned case.
#[derive(Clone, Debug)]
pub struct CasePlan {
    /// The least-maximum point.
    pub least_max: LeastMax,
    /// The class of the actual path (Section 4).
    pub class: PathClass,
    /// The actual path traced over θ9ref ± the task's window, every branch (the curves of
    /// Figs. 4-7 that the class is read from; drawn by `plan --plot`).
    pub actual_path: Vec<Trace>,
    /// The planned maneuver.
    pub plan: ManeuverPlan,
    /// The executed crossing.
    pub crossing: Crossing,
    /// The sampled trajectory, joints 4 and 6 shifted by whole turns into their URDF ranges;
    /// empty once written by a streaming `plan` ([`CasePlan::slim`]).
    pub samples: Vec<TrajectorySample>,
    /// How many samples the trajectory has (kept when the samples are dropped).
    pub sample_count: usize,
    /// The trajectory's duration: the time of its last sample (s).
    pub duration_s: f64,
    /// URDF joint limits the trajectory exceeds.
    pub violations: Vec<LimitViolation>,
    /// Largest |C4/C9| of the maneuver's samples.
    pub peak_ratio_reached: f64,
    /// Largest |joint-4 acceleration| of the maneuver's samples (rad/s², at the traversal rate).
    pub peak_acceleration_reached: f64,
    /// Largest tool tilt |θ7| of the trajectory's samples and maneuver step ends (rad): the
    /// least maximum θ7* on the paper's construction, which a seam's maneuver may exceed a
    /// little (DESIGN 15.5).
    pub peak_deviation_reached: f64,
    /// Stage times.
    pub times: PlanTimes,
    /// The part of the seam covered (θ9 of the first and last sample, loop sign; rad, or m for
    /// a line seam).
    pub span: Span,
    /// The equivalent deflection (rad; DESIGN 15.4): the case's deflection for the paper's
    /// construction; for a seam the `tcp` construction's deflection with the same least-maximum
    /// deviation, `None` where it could not be found.
    pub equivalent_deflection_rad: Option<f64>,
    /// Whether the seam is a line (joint 9 prismatic: θ9 in m, C9 in m/s, C4/C9 in rad/m).
    pub line: bool,
    /// The traversal rate C9 the trajectory is sampled at (rad/s; m/s on a line seam): the
    /// task's `traversal_rate`, or its `speed` over the TCP's travel per unit of θ9 (DESIGN
    /// 14.1).
    pub traversal_rate_rad_s: f64,
    /// The TCP's travel per unit of θ9 (m/rad; 1 on a line seam, whose θ9 is itself a length),
    /// |dTCP/dθ9| of the loop.
    pub tcp_travel_m_per_rad: f64,
    /// The peak |dθj/dθ9| of each joint over the crossing (DESIGN 14.2).
    pub peak_rates: [PeakRate; DOF],
    /// The highest safe TCP speed, where some moving joint has a velocity limit.
    pub highest_safe: Option<SafeSpeed>,
}

impl CasePlan {
    /// Drops what only the trajectory files and figures need (the samples, the executed steps
    /// and their series, the traced actual path), keeping every value of the summary: what a
    /// streaming `plan` keeps of a case once its files are written.
    pub fn slim(&mut self) {
        self.samples = Vec::new();
        self.crossing.steps = Vec::new();
        self.actual_path = Vec::new();
    }

    /// The least-maximum deviation θ7* (rad).
    pub fn deviation(&self) -> f64 {
        self.least_max.q[J7]
    }
    /// θ4ref (rad).
    pub fn theta4_ref(&self) -> f64 {
        self.least_max.q[J4]
    }
    /// The TCP speed along the path (m/s): C9 times the travel per radian of θ9.
    pub fn tcp_speed_m_s(&self) -> f64 {
        self.traversal_rate_rad_s * self.tcp_travel_m_per_rad
    }
}

/// The result of one case.
#[derive(Debug)]
pub struct PlanCaseResult {
    /// The case.
    pub case: Case,
    /// The plan or why it failed.
    pub outcome: Result<CasePlan, CaseError>,
    /// The paper's row at the same deflection, if the task has a reference.
    pub paper: Option<PaperRow>,
}

/// The result of `plan`.
#[derive(Debug)]
pub struct PlanReport {
    /// The task.
    pub task: Task,
    /// The robot.
    pub robot: Robot,
    /// The robot's model (its reference posture), from which the loop of each case is built
    /// again for the wrist maps of `plan --plot` ([`PlanReport::case_loop`]).
    pub model: RobotModel,
    /// One result per case, in task order.
    pub cases: Vec<PlanCaseResult>,
    /// Whether the stage times are reported (`Overrides::timings`).
    pub timings: bool,
    /// The trajectory export asked for (`plan --export`, else the task's `export`).
    pub export: Option<ExportFormat>,
    /// The controller conventions of the export (the task's `controller`).
    pub joint_map: JointMap,
    /// Arm singularities near the reference postures (DESIGN 13.5), for standard error.
    pub warnings: Vec<crate::task::PostureWarning>,
    /// The first case file a streaming `plan` could not write ([`plan_streamed`]).
    pub files_error: Option<CaseFilesError>,
}

impl PlanReport {
    /// Number of failed cases.
    pub fn failures(&self) -> usize {
        self.cases.iter().filter(|c| c.outcome.is_err()).count()
    }
    /// Number of planned cases whose trajectory exceeds a URDF joint limit.
    pub fn beyond_limits(&self) -> usize {
        self.cases
            .iter()
            .filter(|c| c.outcome.as_ref().is_ok_and(|p| !p.violations.is_empty()))
            .count()
    }
}

/// Command-line settings that override the task file's (those of `analyze`).
pub type PlanOverrides = crate::commands::analyze::Overrides;

/// Plans one case: locate (3.1), least maximum (3.2), the maneuver (3.3-3.4.3), its execution
/// (3.5), the class of the actual path (Section 4), samples and limit checks.
pub fn plan_case(model: &RobotModel, task: &Task, case: &Case) -> Result<CasePlan, CaseError> {
    let lp = model.loop_at(case.reference_rad.as_ref(), case_setup(task, case));
    let f = Follower {
        lp: &lp,
        settings: FollowSettings {
            order: task.order,
            ..FollowSettings::default()
        },
    };
    let mut times = PlanTimes::default();
    let t = Instant::now();
    let q0 = locate(&f).map_err(|e| e.in_stage(Stage::Locate))?;
    let lm = least_max(&f, &q0, STATIONARITY_TOL).map_err(|e| e.in_stage(Stage::LeastMax))?;
    times.locate_s = t.elapsed().as_secs_f64();
    let near = located(&f, &lm);
    let limits = ManeuverLimits {
        rate_ratio: case.rate_limit,
        acceleration_rad_s2: case.acceleration_limit_rad_s2,
    };
    let t = Instant::now();
    let span = case_span(&lp, task, case, lm.q[J9]);
    let out = |x: f64| f.theta9_at(x);
    let Some(half) = span.half_width_about(lm.q[J9]) else {
        return Err(CaseError::SeamMissesSingularity {
            theta9_ref: out(lm.q[J9]),
            first: out(span.first),
            last: out(span.last),
        });
    };
    // the searches look at least as far as the paper's window would (DESIGN 15.2): its TCP
    // travel, window·pivot, in this loop's θ9 (where the TCP travels at all)
    let travel = lp.tcp_travel_per_theta9(lm.q[J9]);
    let paper_window = task.window_rad * task.pivot_m / travel;
    let window = if paper_window.is_finite() {
        half.max(paper_window)
    } else {
        half
    };
    let plan = plan_maneuver(&near, &lm, &limits, window)?;
    let (start, end) = (plan.start_theta9_rad(), plan.end_theta9_rad());
    if !span.holds(start) || !span.holds(end) {
        return Err(CaseError::ManeuverBeyondSeam {
            start: out(start),
            end: out(end),
            first: out(span.first),
            last: out(span.last),
        });
    }
    times.plan_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let crossing = execute_crossing(&near, &plan, span).map_err(|e| e.in_stage(Stage::Execute))?;
    times.execute_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    // the class alone is read from this trace (and the figures draw it): traced at the
    // classification tolerance, 1e-9 rad
    let actual = actual_path_class(&classifying(&near), &lm, half, 1)
        .map_err(|e| e.in_stage(Stage::ActualPath))?;
    times.classify_s = t.elapsed().as_secs_f64();

    let c9 = match task.speed_m_s {
        None => task.traversal_rate_rad_s,
        // below a micrometre per radian the TCP is on joint 9's axis (to rounding)
        Some(_) if travel.is_nan() || travel <= 1e-6 => {
            return Err(CaseError::NoTcpTravel { travel_m: travel })
        }
        Some(v) => v / travel,
    };
    let mut samples =
        sample_crossing(&crossing, c9, task.sample_period_s).ok_or(CaseError::TooManySamples {
            period_s: task.sample_period_s,
            limit: MAX_SAMPLES,
        })?;
    // the limits are checked at the samples and exactly at the maneuver's step ends, where the
    // rates change course and may peak between two samples
    let mut ends = maneuver_step_ends(&crossing, c9);
    shift_wrist_rolls(&model.robot, &mut samples, &mut ends);
    let violations = check_limits(&model.robot, &samples, &ends);
    // the peaks over both, in any order
    let checked = || samples.iter().chain(&ends);
    let avoid = checked().filter(|s| s.segment == Segment::Avoid);
    let peak_ratio_reached = avoid.clone().map(|s| s.c4_per_c9.abs()).fold(0.0, f64::max);
    let peak_deviation_reached = checked().map(|s| s.q[J7].abs()).fold(0.0, f64::max);
    let peak_acceleration_reached = avoid
        .map(|s| s.joint4_acceleration_rad_s2.abs())
        .fold(0.0, f64::max);
    let equivalent_deflection_rad = match case.seam {
        None => Some(case.deflection_rad),
        Some(_) => equivalent_deflection(
            model,
            case.reference_rad.as_ref(),
            f.settings,
            task.pivot_m,
            lm.q[J7],
        )
        .map_err(|e| e.in_stage(Stage::LeastMax))?,
    };
    let peak_rates = peak_rates_per_theta9(&crossing);
    let highest_safe = highest_safe_speed(&model.robot, &peak_rates, travel);
    Ok(CasePlan {
        sample_count: samples.len(),
        duration_s: samples.last().map_or(0.0, |s| s.time_s),
        line: lp.joint9_prismatic(),
        span,
        equivalent_deflection_rad,
        least_max: lm,
        class: actual.class,
        actual_path: actual.segments,
        plan,
        crossing,
        samples,
        violations,
        peak_ratio_reached,
        peak_acceleration_reached,
        peak_deviation_reached,
        times,
        traversal_rate_rad_s: c9,
        tcp_travel_m_per_rad: travel,
        peak_rates,
        highest_safe,
    })
}

/// The loop setup of one case of a task: its deflection, the task's pivot and tilt centre, or
/// its seam.
pub fn case_setup(task: &Task, case: &Case) -> LoopSetup {
    LoopSetup {
        deflection_rad: case.deflection_rad,
        pivot_m: task.pivot_m,
        tilt: task.tilt,
        seam: case.seam.map(|s| s.seam),
    }
}

/// The part of a case's seam the crossing covers (loop sign of θ9; DESIGN 15.2): θ9ref ± the
/// task's window for the paper's construction and an arc without `from`/`to`; the arc's
/// `from`..`to`; the line from its start point to its end point.
pub fn case_span(lp: &ClosedLoop, task: &Task, case: &Case, theta9_ref: f64) -> Span {
    let Some(seam) = case.seam else {
        return Span::around(theta9_ref, task.window_rad);
    };
    match seam.span {
        SeamSpan::Window => Span::around(theta9_ref, task.window_rad),
        SeamSpan::Angles { from_rad, to_rad } => Span {
            first: from_rad,
            last: to_rad,
        },
        SeamSpan::Points { end } => {
            let Seam::Line {
                point, direction, ..
            } = seam.seam
            else {
                return Span::around(theta9_ref, task.window_rad);
            };
            // the desired TCP is tcp0 + θ9·direction (DESIGN 15.1)
            let tcp0 = lp.desired_tcp(0.0);
            let at = |p: Point3<f64>| (p - tcp0).dot(&direction);
            Span {
                first: at(point),
                last: at(Point3::from(end)),
            }
        }
    }
}

/// Joints 4 and 6 (the wrist rolls) turn freely through a whole turn in the loop; a revolute
/// joint with limits cannot. Each is shifted by the whole number of turns that puts the
/// trajectory's range best into the URDF's `[lower, upper]` (its middle nearest the middle of
/// the range), one shift for the whole trajectory so that it stays continuous.
pub fn shift_wrist_rolls(
    robot: &Robot,
    samples: &mut [TrajectorySample],
    also: &mut [TrajectorySample],
) {
    let tau = std::f64::consts::TAU;
    for j in [3, 5] {
        let l = &robot.joints[j].limits;
        let (Some(lo), Some(hi)) = (l.lower, l.upper) else {
            continue;
        };
        let (min, max) = samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, s| {
                (a.0.min(s.joints_rad[j]), a.1.max(s.joints_rad[j]))
            });
        if !min.is_finite() {
            continue;
        }
        let k = ((0.5 * (lo + hi) - 0.5 * (min + max)) / tau).round();
        for s in samples.iter_mut().chain(also.iter_mut()) {
            s.joints_rad[j] += k * tau;
        }
    }
}

/// Relative tolerance of [`check_limits`]: a joint planned to run *at* its velocity limit (the
/// maneuver's constant-rate phase at the rate limit, when the traversal rate is chosen from the
/// URDF's velocity limit) lands on it only to rounding, and a sample 1e-15 over it is not a
/// violation. Positions are given the same slack relative to max(1, |limit|) rad.
pub const LIMIT_CHECK_SLACK: f64 = 1e-9;

/// The URDF position and velocity limits exceeded (by more than [`LIMIT_CHECK_SLACK`]) by the
/// trajectory's regular `samples` (the CSV's rows) or at the maneuver's step `ends`: the first
/// point in time beyond each limit, per joint and kind, in that order, with the number of
/// regular samples beyond it. The step ends find peaks between samples; they are not counted,
/// since how many there are follows the step control, not the trajectory.
pub fn check_limits(
    robot: &Robot,
    samples: &[TrajectorySample],
    ends: &[TrajectorySample],
) -> Vec<LimitViolation> {
    let mut out: Vec<LimitViolation> = Vec::new();
    for (points, regular) in [(samples, true), (ends, false)] {
        for s in points {
            beyond_limits(robot, s, |joint, kind, value, limit| {
                match out.iter_mut().find(|v| v.joint == joint && v.kind == kind) {
                    Some(v) => {
                        v.samples += usize::from(regular);
                        if s.time_s < v.time_s {
                            (v.time_s, v.value, v.limit) = (s.time_s, value, limit);
                        }
                    }
                    None => out.push(LimitViolation {
                        joint: joint.to_string(),
                        kind,
                        time_s: s.time_s,
                        value,
                        limit,
                        samples: usize::from(regular),
                    }),
                }
            });
        }
    }
    // in the order they first happen
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// Calls `out(joint, kind, value, limit)` for each limit one sample is beyond.
fn beyond_limits(
    robot: &Robot,
    s: &TrajectorySample,
    mut out: impl FnMut(&str, &'static str, f64, f64),
) {
    let slack = |limit: f64| LIMIT_CHECK_SLACK * limit.abs().max(1.0);
    for (jt, (&x, &r)) in robot
        .joints
        .iter()
        .zip(s.joints_rad.iter().zip(&s.rates_rad_s))
    {
        let name = jt.name.as_str();
        if let Some(lo) = jt.limits.lower.filter(|&lo| x < lo - slack(lo)) {
            out(name, "position", x, lo);
        }
        if let Some(hi) = jt.limits.upper.filter(|&hi| x > hi + slack(hi)) {
            out(name, "position", x, hi);
        }
        let over = |v: f64| r.abs() > v * (1.0 + LIMIT_CHECK_SLACK);
        if let Some(v) = jt.limits.velocity.filter(|&v| over(v)) {
            out(name, "velocity", r, v.copysign(r));
        }
    }
}

/// A case's files that could not be made or written by a streaming `plan`.
#[derive(Debug, thiserror::Error)]
pub enum CaseFilesError {
    /// A file could not be rendered.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] crate::io::output::OutputError),
}

/// How a streaming `plan` treats each case's files ([`plan_streamed`]).
#[derive(Clone, Copy, Debug)]
pub struct CaseFiles {
    /// Write each case's trajectory CSV (and export); `false` (`plan --summary-only`): the
    /// trajectories are planned, sampled and checked, then dropped unwritten.
    pub write: bool,
    /// Keep each case's samples, steps and actual path once its files are written (for the
    /// figures of `--plot`); otherwise they are dropped ([`CasePlan::slim`]), so that memory
    /// does not grow with the trajectories of a large batch.
    pub keep: bool,
}

/// Runs `plan` on a task file, holding every case's results; `progress` is called after each
/// case with (done, total).
pub fn plan(
    task_path: &Path,
    overrides: &PlanOverrides,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<PlanReport, AnalyzeError> {
    run_plan(task_path, overrides, None, progress)
}

/// Runs `plan` on a task file and writes each planned case's trajectory CSV (and export) into
/// the task's output directory, created if need be, as soon as the case is planned, each file
/// atomically ([`crate::io::output::write_atomic`]); then, unless `files.keep`, drops the case's
/// samples. The first file that could not be written is in [`PlanReport::files_error`]; the
/// other cases are planned and written all the same.
pub fn plan_streamed(
    task_path: &Path,
    overrides: &PlanOverrides,
    files: CaseFiles,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<PlanReport, AnalyzeError> {
    run_plan(task_path, overrides, Some(files), progress)
}

fn run_plan(
    task_path: &Path,
    overrides: &PlanOverrides,
    files: Option<CaseFiles>,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<PlanReport, AnalyzeError> {
    let batch = Batch::load(task_path, overrides)?;
    let joint_map = batch.task.joint_map(&batch.model.robot.joint_names())?;
    let export = overrides.export.or(batch.task.export);
    let dir = &batch.task.output;
    let mut files_error = None;
    if files.is_some() {
        if let Err(source) = std::fs::create_dir_all(dir) {
            files_error = Some(CaseFilesError::Output(
                crate::io::output::OutputError::Write {
                    path: dir.clone(),
                    source,
                },
            ));
        }
    }
    let robot = &batch.model.robot;
    let results = batch.run(
        |case, paper| {
            let mut outcome = plan_case(&batch.model, &batch.task, case);
            let mut written = Ok(());
            if let (Some(f), Ok(p)) = (files, outcome.as_mut()) {
                if f.write {
                    written = write_case_files(dir, robot, &joint_map, export, &case.name, p);
                }
                if !f.keep {
                    p.slim();
                }
            }
            let result = PlanCaseResult {
                case: case.clone(),
                outcome,
                paper,
            };
            (result, written)
        },
        progress,
    );
    let mut cases = Vec::with_capacity(results.len());
    for (c, written) in results {
        if let (Err(e), None) = (written, &files_error) {
            files_error = Some(e);
        }
        cases.push(c);
    }
    Ok(PlanReport {
        task: batch.task,
        robot: batch.model.robot.clone(),
        model: batch.model,
        cases,
        timings: overrides.timings,
        export,
        joint_map,
        warnings: batch.warnings,
        files_error,
    })
}

/// The trajectory CSV of a planned case of `robot`.
pub fn trajectory_csv(robot: &Robot, p: &CasePlan) -> Result<String, ReportError> {
    let names = robot.joint_names();
    to_csv(
        &TrajectoryRow::header(&names, p.line),
        &TrajectoryRow::rows(robot, &p.samples, p.line),
    )
}

/// Writes a planned case's files into `dir`: `<case>.csv`, and its export where one is asked
/// for.
fn write_case_files(
    dir: &Path,
    robot: &Robot,
    joint_map: &JointMap,
    export: Option<ExportFormat>,
    name: &str,
    p: &CasePlan,
) -> Result<(), CaseFilesError> {
    let csv = trajectory_csv(robot, p)?;
    crate::io::output::write_atomic(&dir.join(format!("{name}.csv")), csv.as_bytes())?;
    if let Some(format) = export {
        let t = JointTrajectory::new(&robot.joint_names(), &p.samples, joint_map);
        let file = trajectory::file_name(name, joint_map, format);
        crate::io::output::write_atomic(&dir.join(file), t.render(format)?.as_bytes())?;
    }
    Ok(())
}

impl PlanReport {
    /// The paper-sign, degree view of every case.
    pub fn views(&self) -> Vec<PlanCaseView> {
        let mut views: Vec<PlanCaseView> = self.cases.iter().map(PlanCaseView::new).collect();
        if !self.timings {
            for v in views.iter_mut().filter_map(|v| v.values.as_mut().ok()) {
                v.times_ms = v.times_ms.map(|_| f64::NAN);
            }
        }
        views
    }

    /// `summary.csv`.
    pub fn summary_csv(&self) -> Result<String, ReportError> {
        let rows: Vec<SummaryRow> = self.views().iter().map(SummaryRow::new).collect();
        to_csv(&SummaryRow::header(), &rows)
    }

    /// The trajectory CSV of one planned case.
    pub fn trajectory_csv(&self, p: &CasePlan) -> Result<String, ReportError> {
        trajectory_csv(&self.robot, p)
    }

    /// The results as JSON: the paper-sign, degree view of every case (non-finite values as
    /// `null`).
    pub fn json(&self) -> Result<String, ReportError> {
        Ok(serde_json::to_string_pretty(&self.views())?)
    }

    /// The table printed on the terminal.
    pub fn text(&self) -> String {
        text::plan_table(&self.views())
    }

    /// The trajectory of one planned case as a ROS 2 `JointTrajectory`, in the controller
    /// conventions of the task (DESIGN 14.3, 14.4).
    pub fn joint_trajectory(&self, p: &CasePlan) -> JointTrajectory {
        JointTrajectory::new(&self.robot.joint_names(), &p.samples, &self.joint_map)
    }

    /// The figures of every planned case (`plan --plot`): (case name, figure). Line seams are
    /// not drawn: the figures' θ9 axes are angles ([`PlanReport::undrawn_lines`]).
    pub fn case_figures(&self) -> Vec<(&str, CaseFigure)> {
        self.cases
            .iter()
            .filter_map(|c| {
                let p = c.outcome.as_ref().ok().filter(|p| !p.line)?;
                let lp = self.case_loop(&c.case);
                Some((
                    c.case.name.as_str(),
                    CaseFigure::new(&self.robot.name, c, p, &lp),
                ))
            })
            .collect()
    }

    /// Planned line seams, which `--plot` does not draw as cases (DESIGN 15.3).
    pub fn undrawn_lines(&self) -> usize {
        self.cases
            .iter()
            .filter(|c| c.outcome.as_ref().is_ok_and(|p| p.line))
            .count()
    }

    /// The figure of the whole task: deviation, class and Limit against deflection.
    pub fn sweep_figure(&self) -> SweepFigure {
        SweepFigure::new(&self.robot.name, &self.views())
    }

    /// Every figure of `plan --plot` as (file name, SVG document): per planned case
    /// `<case>_theta4.svg` and `<case>_wrist.svg`, and `sweep.svg` when a case was planned.
    pub fn figures_svg(&self) -> Result<Vec<(String, String)>, FigureError> {
        let mut out = Vec::new();
        for (name, f) in self.case_figures() {
            out.push((format!("{name}_theta4.svg"), svg::theta4_svg(&f)?));
            out.push((format!("{name}_wrist.svg"), svg::wrist_svg(&f)?));
        }
        let sweep = self.sweep_figure();
        if !sweep.points.is_empty() {
            out.push(("sweep.svg".into(), svg::sweep_svg(&sweep)?));
        }
        Ok(out)
    }

    /// The 9-joint loop of one case, as `plan_case` built it.
    pub fn case_loop(&self, case: &Case) -> ClosedLoop {
        self.model
            .loop_at(case.reference_rad.as_ref(), case_setup(&self.task, case))
    }
}

impl PlanCaseResult {
    /// The status: `ok`, `limits` (planned, but beyond a URDF joint limit) or `failed`.
    pub fn status(&self) -> &'static str {
        match &self.outcome {
            Ok(p) if p.violations.is_empty() => "ok",
            Ok(_) => "limits",
            Err(_) => "failed",
        }
    }
}
