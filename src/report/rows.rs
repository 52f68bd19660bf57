//! The typed rows of every table the commands write, each built once from the results of
//! [`crate::case`] and read by every exporter: `analysis.csv` ([`AnalysisRow`]), `summary.csv`
//! ([`SummaryRow`]), a `plan` trajectory ([`TrajectoryRow`]) and a `trace` ([`TraceRow`]).
//! CSV writes them through the number format of [`super::format`], JSON as they are, and the
//! tables of [`super::text`] and [`super::markdown`] read their fields.
//!
//! Units: angles in degrees, θ9 and C4/C9 in the paper's sign ([`crate::kinematics::joints`]),
//! lengths in metres (mm where the column says so), times in s or ms; every column name carries
//! its unit. A value a case does not have (a failed case, a line seam's angle columns) is
//! `None`: an empty cell, JSON `null`.

use super::format::{finite, Sci};
use crate::case::batch::{AnalysisResult, PlanResult, Status};
use crate::kinematics::closed_loop::physical_joints;
use crate::kinematics::joints::{ratio_paper, theta9_paper, J7, J9};
use crate::kinematics::robot::DOF;
use crate::method::classes::PathClass;
use crate::method::maneuver::execute::Segment;
use crate::method::maneuver::sample::TrajectorySample;
use crate::method::singular::Side;
use crate::method::trace::{EventKind, Trace};
use crate::named::named_enum;
use crate::task::SeamKind;
use serde::Serialize;

named_enum! {
    /// What was found as θ9sing on one side of the singularity (`analyze`).
    pub enum SingKind {
        /// An intercept, but no singular feature between it and the window's edge towards the
        /// singularity.
        None => "none within the window",
        /// No intercept of the actual path on this side within the window (Section 4.1).
        NoIntercept => "no intercept within the window",
        /// A turning point (path reversal).
        Turning => "turning",
        /// An inflection (the C9 minimum).
        Inflection => "inflection",
        /// The deviation is zero: θ9sing = θ9ref (Section 3.4.1).
        ZeroDeviation => "at theta9_ref (zero deviation)",
    }
}

/// The field names of a row type, in order, as the CSV writer derives them from a row.
pub(crate) fn field_names<R: Serialize>(row: &R) -> Vec<String> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    let bytes = w
        .serialize(super::format::Cells::new(row))
        .ok()
        .and_then(|_| w.into_inner().ok())
        .unwrap_or_default();
    let mut r = ::csv::Reader::from_reader(bytes.as_slice());
    r.headers()
        .map(|h| h.iter().map(String::from).collect())
        .unwrap_or_default()
}

/// A stage time (s) in ms, where the batch reports its times.
fn ms(t_s: f64, timings: bool) -> Option<f64> {
    timings.then_some(t_s * 1e3)
}

/// One row of `analysis.csv`: one case of `analyze`.
#[derive(Clone, Debug, Default, Serialize)]
pub struct AnalysisRow {
    /// Case name.
    pub case: String,
    /// Tool deflection (deg).
    pub deflection_deg: f64,
    /// `ok` or `failed`.
    pub status: Option<Status>,
    /// Least-maximum deviation θ7* (deg).
    pub deviation_deg: Option<f64>,
    /// Class of the actual path.
    pub actual_path: Option<PathClass>,
    /// θ9ref (deg, paper sign).
    pub theta9_ref_deg: Option<f64>,
    /// θ4ref (deg).
    pub theta4_ref_deg: Option<f64>,
    /// θ9sing before (deg, paper sign).
    pub theta9_sing_before_deg: Option<f64>,
    /// Kind of the singular feature before.
    pub sing_before_kind: Option<SingKind>,
    /// θ9sing after (deg, paper sign).
    pub theta9_sing_after_deg: Option<f64>,
    /// Kind of the singular feature after.
    pub sing_after_kind: Option<SingKind>,
    /// Peak C4/C9 on the actual path (paper sign); empty where it is unbounded (see
    /// `peak_actual_note`).
    pub peak_actual_c4_per_c9: Option<f64>,
    /// Why `peak_actual_c4_per_c9` is empty: `unbounded (turning point)`.
    pub peak_actual_note: Option<&'static str>,
    /// The halving rule's Limit (through paths only; Section 4).
    pub limit_c4_per_c9_halving_rule: Option<f64>,
    /// Smallest singular value of the actual path's screw matrix.
    pub min_sigma_actual_path: Option<Sci>,
    /// Model d0 (deg; Section 4.1.1, Eq. (5)).
    pub model_d0_deg: Option<f64>,
    /// Model dc (deg).
    pub model_dc_deg: Option<f64>,
    /// Model ds (deg).
    pub model_ds_deg: Option<f64>,
    /// Model RMS residual (deg).
    pub model_rms_deg: Option<f64>,
    /// Model θ4 offset (deg, in [−90, 90)).
    pub model_theta4_offset_deg: Option<f64>,
    /// Largest number of real roots of Eq. (6).
    pub model_max_real_roots: Option<usize>,
    /// Largest number of traced points at one θ9.
    pub traced_max_branches: Option<usize>,
    /// Fraction of θ9 values where the two agree.
    pub model_agreement_fraction: Option<f64>,
    /// The paper's deviation (deg).
    pub paper_deviation_deg: Option<f64>,
    /// The paper's class.
    pub paper_actual_path: Option<PathClass>,
    /// The paper's Limit.
    pub paper_limit_c4_per_c9: Option<f64>,
    /// Stage time, locate (ms).
    pub time_locate_ms: Option<f64>,
    /// Stage time, least maximum (ms).
    pub time_least_max_ms: Option<f64>,
    /// Stage time, actual path (ms).
    pub time_actual_path_ms: Option<f64>,
    /// Stage time, intercepts and θ9sing (ms).
    pub time_singularities_ms: Option<f64>,
    /// Stage time, model (ms).
    pub time_model_ms: Option<f64>,
    /// Why the case failed.
    pub error: Option<String>,
}

impl AnalysisRow {
    /// The header of `analysis.csv`: the field names of this type, in order.
    pub fn header() -> Vec<String> {
        field_names(&AnalysisRow::default())
    }

    /// The row of one case; the stage times only where `timings`.
    pub fn new(c: &AnalysisResult, timings: bool) -> Self {
        let mut r = AnalysisRow {
            case: c.case.name.clone(),
            deflection_deg: c.case.deflection_rad.to_degrees(),
            status: Some(c.status()),
            ..AnalysisRow::default()
        };
        if let Some(p) = &c.paper {
            r.paper_deviation_deg = Some(p.deviation_deg);
            r.paper_actual_path = Some(p.actual_path);
            r.paper_limit_c4_per_c9 = Some(p.limit_c4_c9);
        }
        let a = match &c.outcome {
            Ok(a) => a,
            Err(e) => {
                r.error = Some(e.to_string());
                return r;
            }
        };
        let kind = |side: Side| {
            if a.zero_deviation() {
                return SingKind::ZeroDeviation;
            }
            match a.sides[side as usize].as_ref() {
                None => SingKind::NoIntercept,
                Some(s) => s.event.map_or(SingKind::None, |e| match e.kind {
                    EventKind::Turning => SingKind::Turning,
                    EventKind::Inflection => SingKind::Inflection,
                }),
            }
        };
        let deg = f64::to_degrees;
        r.deviation_deg = Some(deg(a.deviation()));
        r.actual_path = Some(a.class);
        r.theta9_ref_deg = Some(deg(a.theta9_ref()));
        r.theta4_ref_deg = Some(deg(a.theta4_ref()));
        r.theta9_sing_before_deg = a.theta9_sing(Side::Before).map(deg);
        r.sing_before_kind = Some(kind(Side::Before));
        r.theta9_sing_after_deg = a.theta9_sing(Side::After).map(deg);
        r.sing_after_kind = Some(kind(Side::After));
        let peak = a.peak_ratio_paper();
        r.peak_actual_c4_per_c9 = finite(peak);
        r.peak_actual_note = (!peak.is_finite()).then_some("unbounded (turning point)");
        r.limit_c4_per_c9_halving_rule = a.limit_paper;
        r.min_sigma_actual_path = Some(Sci(a.min_sigma));
        if let Some(m) = &a.model {
            r.model_d0_deg = Some(deg(m.d0));
            r.model_dc_deg = Some(deg(m.dc));
            r.model_ds_deg = Some(deg(m.ds));
            r.model_rms_deg = Some(deg(m.rms));
            r.model_theta4_offset_deg = Some(deg(m.theta4_offset));
            r.model_max_real_roots = Some(m.max_roots);
            r.traced_max_branches = Some(m.max_traced);
            r.model_agreement_fraction = Some(m.agreement);
        }
        let t = a.times;
        r.time_locate_ms = ms(t.locate_s, timings);
        r.time_least_max_ms = ms(t.least_max_s, timings);
        r.time_actual_path_ms = ms(t.actual_path_s, timings);
        r.time_singularities_ms = ms(t.singularities_s, timings);
        r.time_model_ms = ms(t.model_s, timings);
        r
    }
}

/// One row of `plan`'s `summary.csv`: the columns of Table 2 (with the paper's beside them
/// where the task has a reference), then the details. Closure errors in 10⁻⁶ m and 10⁻⁶ °.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SummaryRow {
    /// Case name.
    pub case: String,
    /// Tool deflection (deg); empty for a seam.
    pub deflection_deg: Option<f64>,
    /// `deflection`, `arc` or `line` (DESIGN 15).
    pub seam: Option<SeamKind>,
    /// The equivalent deflection (deg; DESIGN 15.4).
    pub equivalent_deflection_deg: Option<f64>,
    /// `ok`, `limits` or `failed`.
    pub status: Option<Status>,
    /// Least-maximum deviation (deg).
    pub deviation_deg: Option<f64>,
    /// Class of the actual path.
    pub actual_path: Option<PathClass>,
    /// The maneuver's peak C4/C9 (Table 2's Limit).
    pub limit_c4_per_c9: Option<f64>,
    /// Avoidance start θA9 (deg).
    pub start_theta9_deg: Option<f64>,
    /// Avoidance end θA9 (deg).
    pub end_theta9_deg: Option<f64>,
    /// Largest closure error of the maneuver, position (10⁻⁶ m).
    #[serde(rename = "closure_position_1e-6_m")]
    pub closure_position_um: Option<Sci>,
    /// Largest closure error of the maneuver, angle (10⁻⁶ °).
    #[serde(rename = "closure_angle_1e-6_deg")]
    pub closure_angle_udeg: Option<Sci>,
    /// The |C4/C9| limit after the halving rule.
    pub rate_limit_used_c4_per_c9: Option<f64>,
    /// Whether the peak is the rate limit.
    pub limit_active: Option<bool>,
    /// Largest |C4/C9| of the maneuver's samples.
    pub peak_c4_per_c9_reached: Option<f64>,
    /// Largest |joint-4 acceleration| of the maneuver's samples (rad/s²).
    pub peak_joint4_acceleration_rad_s2: Option<f64>,
    /// Largest tool tilt |θ7| of the trajectory (deg).
    pub peak_deviation_reached_deg: Option<f64>,
    /// θ9ref (deg).
    pub theta9_ref_deg: Option<f64>,
    /// θ4ref (deg).
    pub theta4_ref_deg: Option<f64>,
    /// θ9sing before (deg).
    pub theta9_sing_before_deg: Option<f64>,
    /// θ9sing after (deg).
    pub theta9_sing_after_deg: Option<f64>,
    /// TCP travel along the seam from θ9 = 0 to the Start (mm).
    pub start_travel_mm: Option<f64>,
    /// TCP travel along the seam from θ9 = 0 to θ9ref (mm).
    pub theta9_ref_travel_mm: Option<f64>,
    /// TCP travel along the seam from θ9 = 0 to the End (mm).
    pub end_travel_mm: Option<f64>,
    /// Steps of the maneuver.
    pub maneuver_steps: Option<usize>,
    /// Samples of the trajectory.
    pub samples: Option<usize>,
    /// Duration of the trajectory (s).
    pub duration_s: Option<f64>,
    /// The traversal rate C9 of the trajectory (rad/s; DESIGN 14.1).
    pub traversal_rate_rad_s: Option<f64>,
    /// The TCP speed along the path (m/s).
    pub tcp_speed_m_s: Option<f64>,
    /// The highest TCP speed within every joint's URDF velocity limit (m/s; DESIGN 14.2).
    pub highest_safe_speed_m_s: Option<f64>,
    /// The joint whose velocity limit sets it (URDF name).
    pub binding_joint: Option<String>,
    /// The paper's deviation (deg).
    pub paper_deviation_deg: Option<f64>,
    /// The paper's class.
    pub paper_actual_path: Option<PathClass>,
    /// The paper's Limit.
    pub paper_limit_c4_per_c9: Option<f64>,
    /// The paper's Start (deg).
    pub paper_start_theta9_deg: Option<f64>,
    /// The paper's End (deg).
    pub paper_end_theta9_deg: Option<f64>,
    /// The paper's closure error, position (10⁻⁶ m).
    #[serde(rename = "paper_closure_position_1e-6_m")]
    pub paper_closure_position_um: Option<f64>,
    /// The paper's closure error, angle (10⁻⁶ °).
    #[serde(rename = "paper_closure_angle_1e-6_deg")]
    pub paper_closure_angle_udeg: Option<f64>,
    /// Time to locate the singularity and the least maximum (ms).
    pub time_locate_ms: Option<f64>,
    /// Time to plan the maneuver (ms).
    pub time_plan_ms: Option<f64>,
    /// Time to execute the crossing (ms).
    pub time_execute_ms: Option<f64>,
    /// Time to classify the actual path (ms).
    pub time_classify_ms: Option<f64>,
    /// Why the case failed, or the URDF limits it exceeds (`; ` between them).
    pub reason: String,
    /// The URDF limits exceeded, one sentence each (the table lists them under the case).
    #[serde(skip)]
    pub violations: Vec<String>,
}

impl SummaryRow {
    /// The header: the fields' names.
    pub fn header() -> Vec<String> {
        field_names(&SummaryRow::default())
    }

    /// The row of one case; the stage times only where `timings`.
    pub fn new(c: &PlanResult, timings: bool) -> Self {
        let mut r = SummaryRow {
            case: c.case.name.clone(),
            deflection_deg: c
                .case
                .seam
                .is_none()
                .then(|| c.case.deflection_rad.to_degrees()),
            seam: Some(c.case.kind()),
            status: Some(c.status()),
            ..SummaryRow::default()
        };
        if let Some(p) = &c.paper {
            r.paper_deviation_deg = Some(p.deviation_deg);
            r.paper_actual_path = Some(p.actual_path);
            r.paper_limit_c4_per_c9 = Some(p.limit_c4_c9);
            r.paper_start_theta9_deg = Some(p.avoid_start_deg);
            r.paper_end_theta9_deg = Some(p.avoid_end_deg);
            r.paper_closure_position_um = Some(p.closure_position_um);
            r.paper_closure_angle_udeg = Some(p.closure_angle_udeg);
        }
        let p = match &c.outcome {
            Ok(p) => p,
            Err(e) => {
                r.reason = e.to_string();
                return r;
            }
        };
        let m = &p.plan;
        let cl = p.crossing.maneuver_closure;
        // a line's θ9 is a length: its degree columns are empty, its travel columns filled
        let deg = |x: f64| (!p.line).then(|| theta9_paper(x).to_degrees());
        let mm = |x: f64| finite(theta9_paper(x) * p.tcp_travel_m_per_rad * 1e3);
        r.equivalent_deflection_deg = p.equivalent_deflection_rad.map(f64::to_degrees);
        r.deviation_deg = Some(p.deviation().to_degrees());
        r.actual_path = Some(p.class);
        r.limit_c4_per_c9 = finite(ratio_paper(m.peak_ratio()));
        r.start_theta9_deg = deg(m.start_theta9_rad());
        r.end_theta9_deg = deg(m.end_theta9_rad());
        r.closure_position_um = Some(Sci(cl.position_m * 1e6));
        r.closure_angle_udeg = Some(Sci(cl.angle_rad.to_degrees() * 1e6));
        r.rate_limit_used_c4_per_c9 = finite(m.rate_limit);
        r.limit_active = Some(m.limit_active);
        r.peak_c4_per_c9_reached = finite(p.peak_ratio_reached);
        r.peak_joint4_acceleration_rad_s2 = finite(p.peak_acceleration_reached);
        r.peak_deviation_reached_deg = Some(p.peak_deviation_reached.to_degrees());
        r.theta9_ref_deg = deg(p.least_max.q[J9]);
        r.theta4_ref_deg = Some(p.theta4_ref().to_degrees());
        [r.theta9_sing_before_deg, r.theta9_sing_after_deg] = m
            .halves
            .map(|h| deg(h.start.theta9_sing_rad).and_then(finite));
        [r.start_travel_mm, r.theta9_ref_travel_mm, r.end_travel_mm] =
            [m.start_theta9_rad(), p.least_max.q[J9], m.end_theta9_rad()].map(mm);
        r.maneuver_steps = Some(p.crossing.maneuver_steps);
        r.samples = Some(p.sample_count);
        r.duration_s = Some(p.duration_s);
        r.traversal_rate_rad_s = Some(p.traversal_rate_rad_s);
        r.tcp_speed_m_s = finite(p.tcp_speed_m_s());
        r.highest_safe_speed_m_s = p.highest_safe.as_ref().map(|h| h.speed_m_s);
        r.binding_joint = p.highest_safe.as_ref().map(|h| h.joint.clone());
        let t = p.times;
        r.time_locate_ms = ms(t.locate_s, timings);
        r.time_plan_ms = ms(t.plan_s, timings);
        r.time_execute_ms = ms(t.execute_s, timings);
        r.time_classify_ms = ms(t.classify_s, timings);
        r.violations = p.violations.iter().map(|v| v.to_string()).collect();
        r.reason = r.violations.join("; ");
        r
    }
}

/// One sample of a `plan` trajectory CSV: time, segment, θ9 (paper sign), the six physical
/// joint angles under their URDF names, θ7, C4/C9 (paper sign), joint 4's acceleration, the six
/// joint rates and the TCP in the robot's base frame ([`TrajectoryRow::header`]).
#[derive(Clone, Debug, Serialize)]
pub(crate) struct TrajectoryRow {
    /// Time from the window's start (s).
    pub time_s: f64,
    /// `before`, `avoid` or `after`.
    pub segment: Segment,
    /// θ9 (deg, paper sign; mm of TCP travel on a line seam).
    pub theta9: f64,
    /// θ1..θ6 (deg; θ6 physical, θ6W = θ6 + θ8).
    pub joints_deg: [f64; DOF],
    /// θ7, the tool deviation (deg).
    pub theta7_deg: f64,
    /// dθ4/dθ9 (paper sign; rad per m on a line seam).
    pub c4_per_c9: f64,
    /// Joint 4's acceleration (rad/s²).
    pub joint4_acceleration_rad_s2: f64,
    /// The six joint rates (rad/s).
    pub rates_rad_s: [f64; DOF],
    /// TCP position in the base frame (m), by forward kinematics of the sampled joint angles.
    pub tcp_m: [f64; 3],
}

impl TrajectoryRow {
    /// The header, the joint columns named `<URDF joint>_deg` and `<URDF joint>_rate_rad_s`.
    ///
    /// For a line seam (`line`), θ9 is the TCP's travel along the line and C4/C9 joint 4's
    /// turn per metre of it: the columns `theta9_mm` and `c4_per_c9_rad_per_m` (DESIGN 15.3).
    pub(crate) fn header(joint_names: &[&str; DOF], line: bool) -> Vec<String> {
        let theta9 = if line { "theta9_mm" } else { "theta9_deg" };
        let mut h = vec!["time_s".into(), "segment".into(), theta9.into()];
        h.extend(joint_names.iter().map(|n| format!("{n}_deg")));
        let ratio = if line {
            "c4_per_c9_rad_per_m"
        } else {
            "c4_per_c9"
        };
        h.extend(["theta7_deg", ratio, "joint4_acceleration_rad_s2"].map(String::from));
        h.extend(joint_names.iter().map(|n| format!("{n}_rate_rad_s")));
        h.extend(["tcp_x_m", "tcp_y_m", "tcp_z_m"].map(String::from));
        h
    }

    /// The row of one sample of a trajectory (`line`: of a line seam) whose TCP is `tcp_m`
    /// ([`crate::case::plan::CasePlan::tcp_m`]).
    pub(crate) fn new(s: &TrajectorySample, tcp_m: [f64; 3], line: bool) -> Self {
        TrajectoryRow {
            time_s: s.time_s,
            segment: s.segment,
            theta9: if line {
                s.theta9_paper_rad() * 1e3
            } else {
                s.theta9_paper_rad().to_degrees()
            },
            joints_deg: s.joints_rad.map(f64::to_degrees),
            theta7_deg: s.q[J7].to_degrees(),
            c4_per_c9: s.c4_per_c9,
            joint4_acceleration_rad_s2: s.joint4_acceleration_rad_s2,
            rates_rad_s: s.rates_rad_s,
            tcp_m,
        }
    }
}

/// One sample of `trace`'s CSV (θ9 and C4/C9 in the paper's sign, angles in degrees, joint 6
/// the physical angle). The six joint columns are named by the URDF's joints
/// ([`TraceRow::header`]).
#[derive(Clone, Debug, Serialize)]
pub(crate) struct TraceRow {
    /// Segment number, from 1.
    pub segment: usize,
    /// 1 at a step end, 0 inside a step.
    pub step_end: u8,
    /// θ9 (deg, paper sign).
    pub theta9_deg: f64,
    /// θ1..θ6 (deg; θ6 physical).
    pub joints_deg: [f64; DOF],
    /// θ7, the tool deviation (deg).
    pub theta7_deg: f64,
    /// C4/C9 (paper sign).
    pub c4_per_c9_rad_per_rad: f64,
    /// Closure error, position (m).
    pub closure_position_m: Sci,
    /// Closure error, angle (deg).
    pub closure_angle_deg: Sci,
}

impl TraceRow {
    /// The header: the fields' names, the joint columns named `<URDF joint>_deg`.
    pub(crate) fn header(joint_names: &[&str; DOF]) -> Vec<String> {
        let mut h = vec!["segment".into(), "step_end".into(), "theta9_deg".into()];
        h.extend(joint_names.iter().map(|n| format!("{n}_deg")));
        h.extend(
            [
                "theta7_deg",
                "c4_per_c9_rad_per_rad",
                "closure_position_m",
                "closure_angle_deg",
            ]
            .map(String::from),
        );
        h
    }

    /// The rows of traced segments, segment by segment; `roll_sign` is the loop's
    /// ([`crate::kinematics::closed_loop::ClosedLoop::roll_sign`]).
    pub(crate) fn rows(segments: &[Trace], roll_sign: f64) -> Vec<TraceRow> {
        let mut rows = Vec::new();
        for (i, t) in segments.iter().enumerate() {
            for s in &t.samples {
                rows.push(TraceRow {
                    segment: i + 1,
                    step_end: u8::from(s.step_end),
                    theta9_deg: theta9_paper(s.q[J9]).to_degrees(),
                    joints_deg: physical_joints(&s.q, roll_sign).map(f64::to_degrees),
                    theta7_deg: s.q[J7].to_degrees(),
                    c4_per_c9_rad_per_rad: ratio_paper(s.c4_per_c9),
                    closure_position_m: Sci(s.closure.position_m),
                    closure_angle_deg: Sci(s.closure.angle_rad.to_degrees()),
                });
            }
        }
        rows
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::reference::PaperRow;

    /// The paper's row of the first of [`synthetic_analysis_rows`].
    pub(crate) fn synthetic_paper_row() -> PaperRow {
        PaperRow {
            deflection_deg: -8.0,
            deviation_deg: -9.476,
            actual_path: PathClass::Through,
            limit_c4_c9: 6.0,
            avoid_start_deg: -8.3,
            avoid_end_deg: 7.0,
            closure_position_um: 1.071,
            closure_angle_udeg: 39.637,
        }
    }

    /// Three synthetic cases, one of each kind of row: with a paper row, without, and failed.
    pub(crate) fn synthetic_analysis_rows() -> Vec<AnalysisRow> {
        let p = synthetic_paper_row();
        let through = AnalysisRow {
            case: "t2_r01".into(),
            deflection_deg: -8.0,
            status: Some(Status::Ok),
            deviation_deg: Some(-7.99620125),
            actual_path: Some(PathClass::Through),
            theta9_ref_deg: Some(1.63381234),
            theta4_ref_deg: Some(0.2379),
            theta9_sing_before_deg: Some(1.39112),
            sing_before_kind: Some(SingKind::Inflection),
            theta9_sing_after_deg: Some(1.397),
            sing_after_kind: Some(SingKind::Inflection),
            peak_actual_c4_per_c9: Some(8.3412),
            limit_c4_per_c9_halving_rule: Some(6.0),
            min_sigma_actual_path: Some(Sci(0.0123)),
            model_d0_deg: Some(1.5),
            model_dc_deg: Some(-0.25),
            model_ds_deg: Some(0.125),
            model_rms_deg: Some(0.001),
            model_theta4_offset_deg: Some(-42.5),
            model_max_real_roots: Some(2),
            traced_max_branches: Some(2),
            model_agreement_fraction: Some(0.95),
            paper_deviation_deg: Some(p.deviation_deg),
            paper_actual_path: Some(p.actual_path),
            paper_limit_c4_per_c9: Some(p.limit_c4_c9),
            time_locate_ms: Some(0.05),
            time_least_max_ms: Some(0.5),
            time_actual_path_ms: Some(1.25),
            time_singularities_ms: Some(2.0),
            time_model_ms: Some(0.1),
            ..AnalysisRow::default()
        };
        let reversal = AnalysisRow {
            case: "defl_4".into(),
            deflection_deg: 4.0,
            actual_path: Some(PathClass::Reversal),
            deviation_deg: Some(4.0),
            theta9_sing_before_deg: Some(-3.25),
            sing_before_kind: Some(SingKind::Turning),
            theta9_sing_after_deg: None,
            sing_after_kind: Some(SingKind::None),
            peak_actual_c4_per_c9: None,
            peak_actual_note: Some("unbounded (turning point)"),
            limit_c4_per_c9_halving_rule: None,
            model_d0_deg: None,
            model_dc_deg: None,
            model_ds_deg: None,
            model_rms_deg: None,
            model_theta4_offset_deg: None,
            model_max_real_roots: None,
            traced_max_branches: None,
            model_agreement_fraction: None,
            paper_deviation_deg: None,
            paper_actual_path: None,
            paper_limit_c4_per_c9: None,
            ..through.clone()
        };
        let failed = AnalysisRow {
            case: "bad".into(),
            deflection_deg: 89.0,
            status: Some(Status::Failed),
            error: Some("least-maximum deviation (Section 3.2): it failed".into()),
            ..AnalysisRow::default()
        };
        vec![through, reversal, failed]
    }

    #[test]
    fn analysis_header_is_the_row_type() {
        let h = AnalysisRow::header();
        assert_eq!(h.len(), 32);
        assert_eq!(h[0], "case");
        assert_eq!(h[31], "error");
        assert!(h
            .iter()
            .filter(|c| c.starts_with("time_"))
            .all(|c| c.ends_with("_ms")));
    }

    #[test]
    fn summary_header_names_the_paper_columns_with_their_units() {
        let h = SummaryRow::header();
        assert!(h.contains(&"closure_position_1e-6_m".to_string()));
        assert!(h.contains(&"paper_closure_angle_1e-6_deg".to_string()));
        assert!(!h.contains(&"violations".to_string()), "{h:?}");
        assert_eq!(h.last().map(String::as_str), Some("reason"));
    }
}
