//! One case planned end to end (Sections 3.1-3.5): locate (3.1), least maximum (3.2), the
//! maneuver (3.3-3.4.3), its execution (3.5), the class of the actual path (Section 4), the
//! trajectory sampled and checked against the URDF's limits, the highest safe speed.
//!
//! **Signs.** Everything here is in the loop's sign of θ9 and in radians; the reports turn it
//! into the paper's sign and degrees ([`crate::kinematics::joints`]).

use super::checks::{check_limits, shift_wrist_rolls, LimitViolation};
use super::error::CaseError;
use super::safe_speed::{highest_safe_speed, SafeSpeed};
use super::setup::{case_loop, case_span, follow_settings};
use crate::engine::follow::Follower;
use crate::error::SeriesError;
use crate::error::Stage;
use crate::kinematics::closed_loop::RobotModel;
use crate::kinematics::joints::{J4, J7, J9};
use crate::kinematics::robot::{Robot, DOF};
use crate::method::classes::{actual_path_class, classifying, ActualPath, PathClass};
use crate::method::least_max::{least_max, LeastMax, STATIONARITY_TOL};
use crate::method::locate::locate;
use crate::method::maneuver::execute::{execute_crossing, Crossing, Segment, Span};
use crate::method::maneuver::plan::{plan_maneuver, ManeuverLimits, ManeuverPlan};
use crate::method::maneuver::sample::{
    maneuver_step_ends, peak_rates_per_theta9, sample_crossing, PeakRate, TrajectorySample,
    BYTES_PER_SAMPLE, CASE_SAMPLE_BUDGET_BYTES, MAX_SAMPLES,
};
use crate::method::seam::equivalent_deflection;
use crate::method::singular::located;
use crate::method::trace::Trace;
use crate::task::{Case, Task};
use std::time::Instant;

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

    /// The TCP of every sample in `robot`'s base frame (m), by forward kinematics of the
    /// sampled joint angles: what the trajectory's TCP columns carry. Computed when the
    /// trajectory is written, not when it is planned: at a 1 ms period the forward kinematics
    /// of every sample costs more than the crossing itself, and `plan --summary-only` needs none.
    /// Each is computed as it is asked for (no list of them is kept).
    pub fn tcp_m<'a>(&'a self, robot: &'a Robot) -> impl Iterator<Item = [f64; 3]> + 'a {
        self.samples.iter().map(|s| {
            let p = robot.tcp_point(&s.joints_rad);
            [p.x, p.y, p.z]
        })
    }
}

/// Plans one case: locate (3.1), least maximum (3.2), the maneuver (3.3-3.4.3), its execution
/// (3.5), the class of the actual path (Section 4), samples and limit checks.
pub fn plan_case(model: &RobotModel, task: &Task, case: &Case) -> Result<CasePlan, CaseError> {
    let lp = case_loop(model, task, case);
    let f = Follower {
        lp: &lp,
        settings: follow_settings(task),
    };
    let mut times = PlanTimes::default();
    let t = Instant::now();
    let lm = least_max_point(&f)?;
    times.locate_s = t.elapsed().as_secs_f64();
    let near = located(&f, &lm);
    let t = Instant::now();
    let planned = plan_in_span(&f, &near, &lm, task, case)?;
    times.plan_s = t.elapsed().as_secs_f64();
    let (crossing, actual) = execute_and_classify(&near, &lm, &planned, &mut times)?;
    let c9 = traversal_rate(task, planned.travel)?;
    let (samples, ends) = sample(&model.robot, &crossing, c9, task.sample_period_s)?;
    let checks = check(&model.robot, &samples, &ends);
    let equivalent_deflection_rad = deflection_equivalent(model, task, case, &f, lm.q[J7])?;
    let peak_rates = peak_rates_per_theta9(&crossing);
    let highest_safe = highest_safe_speed(&model.robot, &peak_rates, planned.travel);
    Ok(CasePlan {
        sample_count: samples.len(),
        duration_s: samples.last().map_or(0.0, |s| s.time_s),
        line: lp.joint9_prismatic(),
        span: planned.span,
        equivalent_deflection_rad,
        least_max: lm,
        class: actual.class,
        actual_path: actual.segments,
        plan: planned.plan,
        crossing,
        samples,
        violations: checks.violations,
        peak_ratio_reached: checks.peak_ratio,
        peak_acceleration_reached: checks.peak_acceleration,
        peak_deviation_reached: checks.peak_deviation,
        times,
        traversal_rate_rad_s: c9,
        tcp_travel_m_per_rad: planned.travel,
        peak_rates,
        highest_safe,
    })
}

/// The analysis of Sections 3.1-3.2: the singularity located on `f`, then the least-maximum
/// point from it (loop sign, rad).
fn least_max_point(f: &Follower) -> Result<LeastMax, SeriesError> {
    let q0 = locate(f).map_err(|e| e.in_stage(Stage::Locate))?;
    least_max(f, &q0, STATIONARITY_TOL).map_err(|e| e.in_stage(Stage::LeastMax))
}

/// The case's equivalent deflection (rad; DESIGN 15.4): its deflection, or for a seam the
/// `tcp` construction's deflection with the least-maximum deviation `deviation_rad` (rad),
/// `None` where it could not be found.
fn deflection_equivalent(
    model: &RobotModel,
    task: &Task,
    case: &Case,
    f: &Follower,
    deviation_rad: f64,
) -> Result<Option<f64>, SeriesError> {
    match case.seam {
        None => Ok(Some(case.deflection_rad)),
        Some(_) => equivalent_deflection(
            model,
            case.reference_rad.as_ref(),
            f.settings,
            task.pivot_m,
            deviation_rad,
        )
        .map_err(|e| e.in_stage(Stage::LeastMax)),
    }
}

/// A maneuver planned within the part of the seam a case covers.
struct Planned {
    plan: ManeuverPlan,
    span: Span,
    /// The span's larger half width about θ9ref (rad; m on a line seam): the actual path is
    /// traced over θ9ref ± it.
    half: f64,
    /// The TCP's travel per unit of θ9 at θ9ref (m/rad; 1 on a line seam).
    travel: f64,
}

/// Plans the maneuver of `case` about the least maximum `lm` (Sections 3.3-3.4.3) on `near`
/// (the follower `f` told of the singular point): the case's span must hold θ9ref on both sides,
/// the searches look as far as the larger of the span's half width and the paper's window
/// (DESIGN 15.2), and the maneuver must end within the span. θ9 in the loop's sign; the errors
/// report it as the user gives it ([`Follower::theta9_at`]).
fn plan_in_span(
    f: &Follower,
    near: &Follower,
    lm: &LeastMax,
    task: &Task,
    case: &Case,
) -> Result<Planned, CaseError> {
    let limits = ManeuverLimits {
        rate_ratio: case.rate_limit,
        acceleration_rad_s2: case.acceleration_limit_rad_s2,
    };
    let span = case_span(f.lp, task, case, lm.q[J9]);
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
    let travel = f.lp.tcp_travel_per_theta9(lm.q[J9]);
    let paper_window = task.window_rad * task.pivot_m / travel;
    let window = if paper_window.is_finite() {
        half.max(paper_window)
    } else {
        half
    };
    let plan = plan_maneuver(near, lm, &limits, window)?;
    let (start, end) = (plan.start_theta9_rad(), plan.end_theta9_rad());
    if !span.holds(start) || !span.holds(end) {
        return Err(CaseError::ManeuverBeyondSeam {
            start: out(start),
            end: out(end),
            first: out(span.first),
            last: out(span.last),
        });
    }
    Ok(Planned {
        plan,
        span,
        half,
        travel,
    })
}

/// The crossing executed over the span (Section 3.5), then the actual path traced over
/// θ9ref ± the span's half width for its class (Section 4); each stage timed in `times` (s).
fn execute_and_classify(
    near: &Follower,
    lm: &LeastMax,
    planned: &Planned,
    times: &mut PlanTimes,
) -> Result<(Crossing, ActualPath), SeriesError> {
    let t = Instant::now();
    let crossing = execute_crossing(near, &planned.plan, planned.span)
        .map_err(|e| e.in_stage(Stage::Execute))?;
    times.execute_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    // the class alone is read from this trace (and the figures draw it): traced at the
    // classification tolerance, 1e-9 rad
    let actual = actual_path_class(&classifying(near), lm, planned.half, 1)
        .map_err(|e| e.in_stage(Stage::ActualPath))?;
    times.classify_s = t.elapsed().as_secs_f64();
    Ok((crossing, actual))
}

/// The traversal rate C9 the trajectory is sampled at (rad/s; m/s on a line seam): the task's
/// `traversal_rate`, or its `speed` (m/s) over the TCP's travel per unit of θ9 `travel` (m/rad;
/// DESIGN 14.1), refused where the TCP hardly travels or C9 would exceed the bound the task
/// puts on `traversal_rate` ([`crate::task::MAX_TRAVERSAL_RATE`], DESIGN 8).
fn traversal_rate(task: &Task, travel: f64) -> Result<f64, CaseError> {
    match task.speed_m_s {
        None => Ok(task.traversal_rate_rad_s),
        // below a micrometre per radian the TCP is on joint 9's axis (to rounding)
        Some(_) if travel.is_nan() || travel <= 1e-6 => {
            Err(CaseError::NoTcpTravel { travel_m: travel })
        }
        Some(v) if v / travel > crate::task::MAX_TRAVERSAL_RATE => Err(CaseError::RateTooHigh {
            speed_m_s: v,
            travel_m: travel,
            limit: crate::task::MAX_TRAVERSAL_RATE,
        }),
        Some(v) => Ok(v / travel),
    }
}

/// The trajectory of `crossing` sampled every `period_s` (s) at the traversal rate `c9`, and
/// the samples exactly at the maneuver's step ends, joints 4 and 6 of both shifted by whole
/// turns into `robot`'s URDF ranges; refused before any sample is allocated where they would
/// take more than a case's memory (DESIGN 14.1).
fn sample(
    robot: &Robot,
    crossing: &Crossing,
    c9: f64,
    period_s: f64,
) -> Result<(Vec<TrajectorySample>, Vec<TrajectorySample>), CaseError> {
    let mut samples =
        sample_crossing(crossing, c9, period_s).map_err(|e| CaseError::TooManySamples {
            period_s,
            duration_s: e.duration_s,
            samples: e.samples,
            bytes: e.bytes(),
            bytes_per_sample: BYTES_PER_SAMPLE,
            budget_bytes: CASE_SAMPLE_BUDGET_BYTES,
            limit: MAX_SAMPLES,
            fitting_period_s: e.fitting_period_s(),
        })?;
    let mut ends = maneuver_step_ends(crossing, c9);
    shift_wrist_rolls(robot, &mut samples, &mut ends);
    Ok((samples, ends))
}

/// What the checks of a trajectory found.
struct Checks {
    violations: Vec<LimitViolation>,
    /// Largest |C4/C9| on the maneuver.
    peak_ratio: f64,
    /// Largest |joint-4 acceleration| on the maneuver (rad/s²).
    peak_acceleration: f64,
    /// Largest tool tilt |θ7| (rad).
    peak_deviation: f64,
}

/// Checks the trajectory's `samples` and maneuver step `ends` against `robot`'s URDF limits,
/// at both: the rates change course at the step ends and may peak between two samples; and
/// the peaks over both, in any order.
fn check(robot: &Robot, samples: &[TrajectorySample], ends: &[TrajectorySample]) -> Checks {
    let violations = check_limits(robot, samples, ends);
    let checked = || samples.iter().chain(ends);
    let avoid = checked().filter(|s| s.segment == Segment::Avoid);
    Checks {
        violations,
        peak_ratio: avoid.clone().map(|s| s.c4_per_c9.abs()).fold(0.0, f64::max),
        peak_acceleration: avoid
            .map(|s| s.joint4_acceleration_rad_s2.abs())
            .fold(0.0, f64::max),
        peak_deviation: checked().map(|s| s.q[J7].abs()).fold(0.0, f64::max),
    }
}
