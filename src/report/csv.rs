//! The CSV exporter and the CSV rows: `analysis.csv` of `analyze` ([`AnalysisRow`]) and the
//! trace of `trace` ([`TraceRow`]). A row type is a `#[derive(Serialize)]` struct whose fields
//! are the columns; the header comes from the same type. A row of another length than the
//! header is an error ([`super::ReportError::Csv`]), never a corrupt file.

use super::view::{CaseView, PlanCaseView, TraceView};
use super::{num, num_opt, sci, ReportError};
use crate::kinematics::joints::J7;
use crate::kinematics::robot::Robot;
use crate::method::maneuver::sample::TrajectorySample;
use serde::Serialize;

/// The field names of a row type, in order, as the CSV writer derives them from a row.
pub fn field_names<R: Serialize>(row: &R) -> Vec<String> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    let bytes = w
        .serialize(row)
        .ok()
        .and_then(|_| w.into_inner().ok())
        .unwrap_or_default();
    let mut r = ::csv::Reader::from_reader(bytes.as_slice());
    r.headers()
        .map(|h| h.iter().map(String::from).collect())
        .unwrap_or_default()
}

/// The rows as CSV text, headed by `header` (one name per column, each with its unit).
pub fn to_csv<R: Serialize>(header: &[String], rows: &[R]) -> Result<String, ReportError> {
    let mut w = ::csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| ReportError::CsvBuffer(e.error().to_string()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// One row of `analysis.csv`: one case (θ9 and C4/C9 in the paper's sign, angles in degrees).
/// Cells are text so that every number has the [`num`] format.
#[derive(Clone, Debug, Default, Serialize)]
pub struct AnalysisRow {
    /// Case name.
    pub case: String,
    /// Tool deflection (deg).
    pub deflection_deg: String,
    /// `ok` or `failed`.
    pub status: String,
    /// Least-maximum deviation θ7* (deg).
    pub deviation_deg: String,
    /// Class of the actual path.
    pub actual_path: String,
    /// θ9ref (deg, paper sign).
    pub theta9_ref_deg: String,
    /// θ4ref (deg).
    pub theta4_ref_deg: String,
    /// θ9sing before (deg, paper sign).
    pub theta9_sing_before_deg: String,
    /// Kind of the singular feature before.
    pub sing_before_kind: String,
    /// θ9sing after (deg, paper sign).
    pub theta9_sing_after_deg: String,
    /// Kind of the singular feature after.
    pub sing_after_kind: String,
    /// Peak C4/C9 on the actual path (paper sign); empty where it is unbounded (see
    /// `peak_actual_note`).
    pub peak_actual_c4_per_c9: String,
    /// Why `peak_actual_c4_per_c9` is empty: `unbounded (turning point)`; empty otherwise.
    pub peak_actual_note: String,
    /// The halving rule's Limit (through paths only).
    pub limit_c4_per_c9_halving_rule: String,
    /// Smallest singular value of the actual path's screw matrix.
    pub min_sigma_actual_path: String,
    /// Model d0 (deg).
    pub model_d0_deg: String,
    /// Model dc (deg).
    pub model_dc_deg: String,
    /// Model ds (deg).
    pub model_ds_deg: String,
    /// Model RMS residual (deg).
    pub model_rms_deg: String,
    /// Model θ4 offset (deg, in [−90, 90)).
    pub model_theta4_offset_deg: String,
    /// Largest number of real roots of Eq. (6).
    pub model_max_real_roots: String,
    /// Largest number of traced points at one θ9.
    pub traced_max_branches: String,
    /// Fraction of θ9 values where the two agree.
    pub model_agreement_fraction: String,
    /// The paper's deviation (deg).
    pub paper_deviation_deg: String,
    /// The paper's class.
    pub paper_actual_path: String,
    /// The paper's Limit.
    pub paper_limit_c4_per_c9: String,
    /// Stage time, locate (ms).
    pub time_locate_ms: String,
    /// Stage time, least maximum (ms).
    pub time_least_max_ms: String,
    /// Stage time, actual path (ms).
    pub time_actual_path_ms: String,
    /// Stage time, intercepts and θ9sing (ms).
    pub time_singularities_ms: String,
    /// Stage time, model (ms).
    pub time_model_ms: String,
    /// Why the case failed.
    pub error: String,
}

impl AnalysisRow {
    /// The header of `analysis.csv`: the field names of this type, in order.
    pub fn header() -> Vec<String> {
        field_names(&AnalysisRow::default())
    }

    /// The row of one case.
    pub fn new(c: &CaseView) -> Self {
        let mut r = AnalysisRow {
            case: c.name.clone(),
            deflection_deg: num(c.deflection_deg),
            status: "failed".into(),
            ..AnalysisRow::default()
        };
        match &c.values {
            Ok(v) => {
                r.status = "ok".into();
                r.deviation_deg = num(v.deviation_deg);
                r.actual_path = v.class.to_string();
                r.theta9_ref_deg = num(v.theta9_ref_deg);
                r.theta4_ref_deg = num(v.theta4_ref_deg);
                r.theta9_sing_before_deg = num_opt(v.theta9_sing_deg[0]);
                r.sing_before_kind = v.sing_kind[0].to_string();
                r.theta9_sing_after_deg = num_opt(v.theta9_sing_deg[1]);
                r.sing_after_kind = v.sing_kind[1].to_string();
                r.peak_actual_c4_per_c9 = num(v.peak_ratio_paper);
                if !v.peak_ratio_paper.is_finite() {
                    r.peak_actual_note = "unbounded (turning point)".into();
                }
                r.limit_c4_per_c9_halving_rule = num_opt(v.limit);
                r.min_sigma_actual_path = sci(v.min_sigma);
                if let Some(m) = &v.model {
                    r.model_d0_deg = num(m.d0_deg);
                    r.model_dc_deg = num(m.dc_deg);
                    r.model_ds_deg = num(m.ds_deg);
                    r.model_rms_deg = num(m.rms_deg);
                    r.model_theta4_offset_deg = num(m.theta4_offset_deg);
                    r.model_max_real_roots = m.max_roots.to_string();
                    r.traced_max_branches = m.max_traced.to_string();
                    r.model_agreement_fraction = num(m.agreement);
                }
                let t = v.times_ms;
                r.time_locate_ms = num(t[0]);
                r.time_least_max_ms = num(t[1]);
                r.time_actual_path_ms = num(t[2]);
                r.time_singularities_ms = num(t[3]);
                r.time_model_ms = num(t[4]);
            }
            Err(e) => r.error = e.clone(),
        }
        if let Some(p) = &c.paper {
            r.paper_deviation_deg = num(p.deviation_deg);
            r.paper_actual_path = p.actual_path.clone();
            r.paper_limit_c4_per_c9 = num(p.limit_c4_c9);
        }
        r
    }
}

/// One sample of `trace`'s CSV (θ9 and C4/C9 in the paper's sign, angles in degrees, joint 6
/// the physical angle). The six joint columns are named by the URDF's joints
/// ([`TraceRow::header`]).
#[derive(Clone, Debug, Serialize)]
pub struct TraceRow {
    /// Segment number, from 1.
    pub segment: usize,
    /// 1 at a step end, 0 inside a step.
    pub step_end: u8,
    /// θ9 (deg, paper sign).
    pub theta9_deg: String,
    /// θ1..θ6 (deg; θ6 physical).
    pub joints_deg: [String; 6],
    /// θ7, the tool deviation (deg).
    pub theta7_deg: String,
    /// C4/C9 (paper sign).
    pub c4_per_c9_rad_per_rad: String,
    /// Closure error, position (m).
    pub closure_position_m: String,
    /// Closure error, angle (deg).
    pub closure_angle_deg: String,
}

impl TraceRow {
    /// The header: the fields' names, the joint columns named `<URDF joint>_deg`.
    pub fn header(joint_names: &[&str; 6]) -> Vec<String> {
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

    /// The rows of a trace, segment by segment.
    pub fn rows(t: &TraceView) -> Vec<TraceRow> {
        let mut rows = Vec::new();
        for (i, seg) in t.segments.iter().enumerate() {
            for s in &seg.samples {
                rows.push(TraceRow {
                    segment: i + 1,
                    step_end: s.step_end as u8,
                    theta9_deg: num(s.theta9_deg),
                    joints_deg: s.joints_deg.map(num),
                    theta7_deg: num(s.theta7_deg),
                    c4_per_c9_rad_per_rad: num(s.c4_per_c9),
                    closure_position_m: sci(s.closure_position_m),
                    closure_angle_deg: sci(s.closure_angle_deg),
                });
            }
        }
        rows
    }
}

/// One row of `plan`'s `summary.csv`: the columns of Table 2 (with the paper's beside them
/// where the task has a reference), then the details. Angles in degrees, θ9 and C4/C9 in the
/// paper's sign, closure errors in 10⁻⁶ m and 10⁻⁶ °, times in ms.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SummaryRow {
    /// Case name.
    pub case: String,
    /// Tool deflection (deg); empty for a seam.
    pub deflection_deg: String,
    /// `deflection`, `arc` or `line` (DESIGN 15).
    pub seam: String,
    /// The equivalent deflection (deg; DESIGN 15.4).
    pub equivalent_deflection_deg: String,
    /// `ok`, `limits` or `failed`.
    pub status: String,
    /// Least-maximum deviation (deg).
    pub deviation_deg: String,
    /// Class of the actual path.
    pub actual_path: String,
    /// The maneuver's peak C4/C9 (Table 2's Limit).
    pub limit_c4_per_c9: String,
    /// Avoidance start θA9 (deg).
    pub start_theta9_deg: String,
    /// Avoidance end θA9 (deg).
    pub end_theta9_deg: String,
    /// Largest closure error of the maneuver, position (10⁻⁶ m).
    #[serde(rename = "closure_position_1e-6_m")]
    pub closure_position_um: String,
    /// Largest closure error of the maneuver, angle (10⁻⁶ °).
    #[serde(rename = "closure_angle_1e-6_deg")]
    pub closure_angle_udeg: String,
    /// The |C4/C9| limit after the halving rule.
    pub rate_limit_used_c4_per_c9: String,
    /// `true` where the peak is the rate limit.
    pub limit_active: String,
    /// Largest |C4/C9| of the maneuver's samples.
    pub peak_c4_per_c9_reached: String,
    /// Largest |joint-4 acceleration| of the maneuver's samples (rad/s²).
    pub peak_joint4_acceleration_rad_s2: String,
    /// Largest tool tilt |θ7| of the trajectory (deg).
    pub peak_deviation_reached_deg: String,
    /// θ9ref (deg).
    pub theta9_ref_deg: String,
    /// θ4ref (deg).
    pub theta4_ref_deg: String,
    /// θ9sing before (deg).
    pub theta9_sing_before_deg: String,
    /// θ9sing after (deg).
    pub theta9_sing_after_deg: String,
    /// TCP travel along the seam from θ9 = 0 to the Start (mm).
    pub start_travel_mm: String,
    /// TCP travel along the seam from θ9 = 0 to θ9ref (mm).
    pub theta9_ref_travel_mm: String,
    /// TCP travel along the seam from θ9 = 0 to the End (mm).
    pub end_travel_mm: String,
    /// Steps of the maneuver.
    pub maneuver_steps: String,
    /// Samples of the trajectory.
    pub samples: String,
    /// Duration of the trajectory (s).
    pub duration_s: String,
    /// The traversal rate C9 of the trajectory (rad/s).
    pub traversal_rate_rad_s: String,
    /// The TCP speed along the path (m/s).
    pub tcp_speed_m_s: String,
    /// The highest TCP speed within every joint's URDF velocity limit (m/s).
    pub highest_safe_speed_m_s: String,
    /// The joint whose velocity limit sets it (URDF name).
    pub binding_joint: String,
    /// The paper's deviation (deg).
    pub paper_deviation_deg: String,
    /// The paper's class.
    pub paper_actual_path: String,
    /// The paper's Limit.
    pub paper_limit_c4_per_c9: String,
    /// The paper's Start (deg).
    pub paper_start_theta9_deg: String,
    /// The paper's End (deg).
    pub paper_end_theta9_deg: String,
    /// The paper's closure error, position (10⁻⁶ m).
    #[serde(rename = "paper_closure_position_1e-6_m")]
    pub paper_closure_position_um: String,
    /// The paper's closure error, angle (10⁻⁶ °).
    #[serde(rename = "paper_closure_angle_1e-6_deg")]
    pub paper_closure_angle_udeg: String,
    /// Time to locate the singularity and the least maximum (ms).
    pub time_locate_ms: String,
    /// Time to plan the maneuver (ms).
    pub time_plan_ms: String,
    /// Time to execute the crossing (ms).
    pub time_execute_ms: String,
    /// Time to classify the actual path (ms).
    pub time_classify_ms: String,
    /// Why the case failed, or the URDF limits it exceeds.
    pub reason: String,
}

impl SummaryRow {
    /// The header: the fields' names.
    pub fn header() -> Vec<String> {
        field_names(&SummaryRow::default())
    }

    /// The row of one case.
    pub fn new(c: &PlanCaseView) -> Self {
        let mut r = SummaryRow {
            case: c.name.clone(),
            deflection_deg: num(c.deflection_deg),
            seam: c.seam.to_string(),
            status: c.status.to_string(),
            ..SummaryRow::default()
        };
        if let Some(p) = &c.paper {
            r.paper_deviation_deg = num(p.deviation_deg);
            r.paper_actual_path = p.actual_path.clone();
            r.paper_limit_c4_per_c9 = num(p.limit_c4_c9);
            r.paper_start_theta9_deg = num(p.avoid_start_deg);
            r.paper_end_theta9_deg = num(p.avoid_end_deg);
            r.paper_closure_position_um = num(p.closure_position_um);
            r.paper_closure_angle_udeg = num(p.closure_angle_udeg);
        }
        match &c.values {
            Ok(v) => {
                r.deviation_deg = num(v.deviation_deg);
                r.actual_path = v.class.to_string();
                r.limit_c4_per_c9 = num(v.limit_c4_per_c9);
                r.start_theta9_deg = num(v.start_theta9_deg);
                r.end_theta9_deg = num(v.end_theta9_deg);
                r.closure_position_um = sci(v.closure_position_um);
                r.closure_angle_udeg = sci(v.closure_angle_udeg);
                r.rate_limit_used_c4_per_c9 = num(v.rate_limit_used);
                r.limit_active = v.limit_active.to_string();
                r.peak_c4_per_c9_reached = num(v.peak_c4_per_c9_reached);
                r.peak_joint4_acceleration_rad_s2 = num(v.peak_joint4_acceleration_rad_s2);
                r.peak_deviation_reached_deg = num(v.peak_deviation_reached_deg);
                r.theta9_ref_deg = num(v.theta9_ref_deg);
                r.theta4_ref_deg = num(v.theta4_ref_deg);
                r.theta9_sing_before_deg = num(v.theta9_sing_deg[0]);
                r.theta9_sing_after_deg = num(v.theta9_sing_deg[1]);
                r.equivalent_deflection_deg = num(v.equivalent_deflection_deg);
                [r.start_travel_mm, r.theta9_ref_travel_mm, r.end_travel_mm] = v.travel_mm.map(num);
                r.maneuver_steps = v.maneuver_steps.to_string();
                r.samples = v.samples.to_string();
                r.duration_s = num(v.duration_s);
                r.traversal_rate_rad_s = num(v.traversal_rate_rad_s);
                r.tcp_speed_m_s = num(v.tcp_speed_m_s);
                r.highest_safe_speed_m_s = num(v.highest_safe_speed_m_s);
                r.binding_joint = v.binding_joint.clone();
                let [a, b, c2, d] = v.times_ms.map(num);
                (
                    r.time_locate_ms,
                    r.time_plan_ms,
                    r.time_execute_ms,
                    r.time_classify_ms,
                ) = (a, b, c2, d);
                r.reason = v.violations.join("; ");
            }
            Err(e) => r.reason = e.clone(),
        }
        r
    }
}

/// One sample of a `plan` trajectory CSV: time, segment, θ9 (paper sign), the six physical
/// joint angles under their URDF names, θ7, C4/C9 (paper sign), joint 4's acceleration, the six
/// joint rates and the TCP in the robot's base frame by forward kinematics
/// ([`TrajectoryRow::header`]).
#[derive(Clone, Debug, Serialize)]
pub struct TrajectoryRow {
    /// Time from the window's start (s).
    pub time_s: String,
    /// `before`, `avoid` or `after`.
    pub segment: &'static str,
    /// θ9 (deg, paper sign).
    pub theta9_deg: String,
    /// θ1..θ6 (deg; θ6 physical, θ6W = θ6 + θ8).
    pub joints_deg: [String; 6],
    /// θ7, the tool deviation (deg).
    pub theta7_deg: String,
    /// dθ4/dθ9 (paper sign).
    pub c4_per_c9: String,
    /// Joint 4's acceleration (rad/s²).
    pub joint4_acceleration_rad_s2: String,
    /// The six joint rates (rad/s).
    pub rates_rad_s: [String; 6],
    /// TCP position in the base frame (m).
    pub tcp_m: [String; 3],
}

impl TrajectoryRow {
    /// The header, the joint columns named `<URDF joint>_deg` and `<URDF joint>_rate_rad_s`.
    ///
    /// For a line seam (`line`), θ9 is the TCP's travel along the line and C4/C9 joint 4's
    /// turn per metre of it: the columns `theta9_mm` and `c4_per_c9_rad_per_m` (DESIGN 15.3).
    pub fn header(joint_names: &[&str; 6], line: bool) -> Vec<String> {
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

    /// The rows of a trajectory of `robot`.
    pub fn rows(robot: &Robot, samples: &[TrajectorySample], line: bool) -> Vec<TrajectoryRow> {
        samples
            .iter()
            .map(|s| {
                let tcp = robot.tcp_point(&s.joints_rad);
                TrajectoryRow {
                    time_s: num(s.time_s),
                    segment: s.segment.name(),
                    theta9_deg: num(if line {
                        s.theta9_paper_rad() * 1e3
                    } else {
                        s.theta9_paper_rad().to_degrees()
                    }),
                    joints_deg: s.joints_rad.map(|x| num(x.to_degrees())),
                    theta7_deg: num(s.q[J7].to_degrees()),
                    c4_per_c9: num(s.c4_per_c9),
                    joint4_acceleration_rad_s2: num(s.joint4_acceleration_rad_s2),
                    rates_rad_s: s.rates_rad_s.map(num),
                    tcp_m: [tcp.x, tcp.y, tcp.z].map(num),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Two {
        a: String,
        b: String,
    }

    #[test]
    fn a_ragged_row_is_an_error_not_a_corrupt_file() {
        let rows = [Two {
            a: "1".into(),
            b: "2".into(),
        }];
        let header = ["a".to_string(), "b".into(), "c".into()];
        let e = to_csv(&header, &rows).expect_err("a row shorter than the header");
        assert!(
            matches!(&e, ReportError::Csv(c) if matches!(c.kind(), ::csv::ErrorKind::UnequalLengths { .. })),
            "{e:?}"
        );
        assert_eq!(to_csv(&header[..2], &rows).unwrap(), "a,b\n1,2\n");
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
}
