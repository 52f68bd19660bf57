//! The paper-sign, degree view of the results, built once for every exporter: θ9 and C4/C9 with
//! the paper's sign ([`crate::kinematics::joints::theta9_paper`]), angles in degrees, times in ms, the
//! paper's row beside ours where the task has a reference.

use crate::case::analysis::CaseAnalysis;
use crate::case::batch::{AnalysisResult, PlanResult};
use crate::case::plan::CasePlan;
use crate::kinematics::closed_loop::{physical_joints, Seam};
use crate::kinematics::joints::{ratio_paper, theta9_paper, J7, J9};
use crate::method::classes::PathClass;
use crate::method::singular::Side;
use crate::method::trace::{EventKind, Exit, Trace};
use crate::reference::PaperRow;

/// A value serialised as its text (`Display`): the classes of actual path as the tables write
/// them (`1 s-curve`, `Reversal`).
fn as_text<T: std::fmt::Display, S: serde::Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

/// One case of `analyze`, in the paper's sign and degrees.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CaseView {
    /// Case name.
    pub name: String,
    /// Tool deflection (deg).
    pub deflection_deg: f64,
    /// The values, or why the case failed (the error's message).
    pub values: Result<CaseValues, String>,
    /// The paper's row at this deflection.
    pub paper: Option<PaperRow>,
}

/// The values of a case that succeeded.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CaseValues {
    /// Least-maximum deviation θ7* (deg).
    pub deviation_deg: f64,
    /// Class of the actual path.
    #[serde(serialize_with = "as_text")]
    pub class: PathClass,
    /// θ9ref (deg, paper sign).
    pub theta9_ref_deg: f64,
    /// θ4ref (deg).
    pub theta4_ref_deg: f64,
    /// θ9sing before and after (deg, paper sign).
    pub theta9_sing_deg: [Option<f64>; 2],
    /// What the singular feature is, before and after.
    pub sing_kind: [SingKind; 2],
    /// Peak C4/C9 on the actual path (paper sign; `inf` with a turning point).
    pub peak_ratio_paper: f64,
    /// The halving rule's Limit for a through path (paper sign).
    pub limit: Option<f64>,
    /// Smallest singular value of the actual path's screw matrix.
    pub min_sigma: f64,
    /// The Section 4.1.1 model, in degrees.
    pub model: Option<ModelView>,
    /// Stage times: locate, least maximum, actual path, intercepts and θ9sing, model (ms).
    pub times_ms: [f64; 5],
}

/// What was found as θ9sing on one side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SingKind {
    /// An intercept, but no singular feature between it and the window's edge towards the
    /// singularity.
    None,
    /// No intercept of the actual path on this side within the window (Section 4.1).
    NoIntercept,
    /// A turning point (path reversal).
    Turning,
    /// An inflection (the C9 minimum).
    Inflection,
    /// The deviation is zero: θ9sing = θ9ref (Section 3.4.1).
    ZeroDeviation,
}

impl std::fmt::Display for SingKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SingKind::None => "none within the window",
            SingKind::NoIntercept => "no intercept within the window",
            SingKind::Turning => "turning",
            SingKind::Inflection => "inflection",
            SingKind::ZeroDeviation => "at theta9_ref (zero deviation)",
        })
    }
}

/// The fit of Section 4.1.1 in degrees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ModelView {
    /// d0 (deg).
    pub d0_deg: f64,
    /// dc (deg).
    pub dc_deg: f64,
    /// ds (deg).
    pub ds_deg: f64,
    /// RMS residual (deg).
    pub rms_deg: f64,
    /// The offset of θ from θ4 − θ4ref (deg, in [−90, 90)).
    pub theta4_offset_deg: f64,
    /// Largest number of real roots of Eq. (6).
    pub max_roots: usize,
    /// Largest number of traced points at one θ9.
    pub max_traced: usize,
    /// Fraction of θ9 values where the counts agree.
    pub agreement: f64,
}

impl CaseValues {
    /// The view of one analysis.
    pub fn new(a: &CaseAnalysis) -> Self {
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
        let deg = |x: Option<f64>| x.map(f64::to_degrees);
        let t = a.times;
        CaseValues {
            deviation_deg: a.deviation().to_degrees(),
            class: a.class,
            theta9_ref_deg: a.theta9_ref().to_degrees(),
            theta4_ref_deg: a.theta4_ref().to_degrees(),
            theta9_sing_deg: [
                deg(a.theta9_sing(Side::Before)),
                deg(a.theta9_sing(Side::After)),
            ],
            sing_kind: [kind(Side::Before), kind(Side::After)],
            peak_ratio_paper: a.peak_ratio_paper(),
            limit: a.limit_paper,
            min_sigma: a.min_sigma,
            model: a.model.map(|m| ModelView {
                d0_deg: m.d0.to_degrees(),
                dc_deg: m.dc.to_degrees(),
                ds_deg: m.ds.to_degrees(),
                rms_deg: m.rms.to_degrees(),
                theta4_offset_deg: m.theta4_offset.to_degrees(),
                max_roots: m.max_roots,
                max_traced: m.max_traced,
                agreement: m.agreement,
            }),
            times_ms: [
                t.locate_s,
                t.least_max_s,
                t.actual_path_s,
                t.singularities_s,
                t.model_s,
            ]
            .map(|v| v * 1e3),
        }
    }
}

impl CaseView {
    /// The view of one case result.
    pub fn new(c: &AnalysisResult) -> Self {
        CaseView {
            name: c.case.name.clone(),
            deflection_deg: c.case.deflection_rad.to_degrees(),
            values: match &c.outcome {
                Ok(a) => Ok(CaseValues::new(a)),
                Err(e) => Err(e.to_string()),
            },
            paper: c.paper.clone(),
        }
    }

    /// The class as text, or `failed`.
    pub fn class_text(&self) -> String {
        self.values
            .as_ref()
            .map_or("failed".into(), |v| v.class.to_string())
    }
}

/// A traced path, in the paper's sign and degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceView {
    /// The URDF joint names of joints 1-6.
    pub joint_names: [String; 6],
    /// The connected pieces of path.
    pub segments: Vec<SegmentView>,
}

/// One traced segment.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentView {
    /// How it ended.
    pub exit: Exit,
    /// Series steps taken.
    pub steps: usize,
    /// The samples in path order.
    pub samples: Vec<SampleView>,
}

/// One sample of a traced path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleView {
    /// Whether it is a step end.
    pub step_end: bool,
    /// θ9 (deg, paper sign).
    pub theta9_deg: f64,
    /// θ1..θ6 (deg; θ6 the physical angle θ6W = θ6 + θ8).
    pub joints_deg: [f64; 6],
    /// θ7 (deg).
    pub theta7_deg: f64,
    /// C4/C9 (paper sign).
    pub c4_per_c9: f64,
    /// Closure error, position (m).
    pub closure_position_m: f64,
    /// Closure error, angle (deg).
    pub closure_angle_deg: f64,
}

impl TraceView {
    /// The view of traced segments of a robot with joints `joint_names`.
    /// `roll_sign` is the loop's ([`crate::kinematics::closed_loop::ClosedLoop::roll_sign`]).
    pub fn new(joint_names: [&str; 6], segments: &[Trace], roll_sign: f64) -> Self {
        TraceView {
            joint_names: joint_names.map(String::from),
            segments: segments
                .iter()
                .map(|t| SegmentView {
                    exit: t.exit,
                    steps: t.steps,
                    samples: t
                        .samples
                        .iter()
                        .map(|s| SampleView {
                            step_end: s.step_end,
                            theta9_deg: theta9_paper(s.q[J9]).to_degrees(),
                            joints_deg: physical_joints(&s.q, roll_sign).map(f64::to_degrees),
                            theta7_deg: s.q[J7].to_degrees(),
                            c4_per_c9: ratio_paper(s.c4_per_c9),
                            closure_position_m: s.closure.position_m,
                            closure_angle_deg: s.closure.angle_rad.to_degrees(),
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Three synthetic cases, one of each kind of row: with a paper row, without, and failed.
    pub(crate) fn synthetic_case_views() -> Vec<CaseView> {
        let paper = PaperRow {
            deflection_deg: -8.0,
            deviation_deg: -9.476,
            actual_path: "Through".into(),
            limit_c4_c9: 6.0,
            avoid_start_deg: -8.3,
            avoid_end_deg: 7.0,
            closure_position_um: 1.071,
            closure_angle_udeg: 39.637,
        };
        let values = CaseValues {
            deviation_deg: -7.99620125,
            class: PathClass::Through,
            theta9_ref_deg: 1.63381234,
            theta4_ref_deg: 0.2379,
            theta9_sing_deg: [Some(1.39112), Some(1.397)],
            sing_kind: [SingKind::Inflection, SingKind::Inflection],
            peak_ratio_paper: 8.3412,
            limit: Some(6.0),
            min_sigma: 0.0123,
            model: Some(ModelView {
                d0_deg: 1.5,
                dc_deg: -0.25,
                ds_deg: 0.125,
                rms_deg: 0.001,
                theta4_offset_deg: -42.5,
                max_roots: 2,
                max_traced: 2,
                agreement: 0.95,
            }),
            times_ms: [0.05, 0.5, 1.25, 2.0, 0.1],
        };
        let reversal = CaseValues {
            class: PathClass::Reversal,
            deviation_deg: 4.0,
            theta9_sing_deg: [Some(-3.25), None],
            sing_kind: [SingKind::Turning, SingKind::None],
            peak_ratio_paper: f64::INFINITY,
            limit: None,
            model: None,
            ..values.clone()
        };
        vec![
            CaseView {
                name: "t2_r01".into(),
                deflection_deg: -8.0,
                values: Ok(values),
                paper: Some(paper),
            },
            CaseView {
                name: "defl_4".into(),
                deflection_deg: 4.0,
                values: Ok(reversal),
                paper: None,
            },
            CaseView {
                name: "bad".into(),
                deflection_deg: 89.0,
                values: Err("least-maximum deviation (Section 3.2): it failed".into()),
                paper: None,
            },
        ]
    }
}

/// The paper-sign, degree view of one case of `plan`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlanCaseView {
    /// Case name.
    pub name: String,
    /// Tool deflection (deg); NaN for a seam.
    pub deflection_deg: f64,
    /// `deflection` (the paper's construction), `arc` or `line` (DESIGN 15).
    pub seam: &'static str,
    /// `ok`, `limits` (planned, but beyond a URDF joint limit) or `failed`.
    pub status: &'static str,
    /// The values, or why the case failed.
    pub values: Result<PlanValues, String>,
    /// The paper's row, if the task has a reference.
    pub paper: Option<PaperRow>,
}

/// The values of a planned case (angles in degrees, θ9 and C4/C9 in the paper's sign).
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlanValues {
    /// Least-maximum deviation θ7* (deg).
    pub deviation_deg: f64,
    /// Class of the actual path.
    #[serde(serialize_with = "as_text")]
    pub class: PathClass,
    /// The maneuver's peak C4/C9, the Limit of Tables 2-3.
    pub limit_c4_per_c9: f64,
    /// Avoidance start θA9 (deg).
    pub start_theta9_deg: f64,
    /// Avoidance end θA9 (deg).
    pub end_theta9_deg: f64,
    /// Largest closure error of the maneuver, position (µm).
    pub closure_position_um: f64,
    /// Largest closure error of the maneuver, angle (µdeg).
    pub closure_angle_udeg: f64,
    /// The |C4/C9| limit after the halving rule.
    pub rate_limit_used: f64,
    /// Whether the peak is the rate limit (else the halves' matched natural peak).
    pub limit_active: bool,
    /// Largest |C4/C9| of the maneuver's samples.
    pub peak_c4_per_c9_reached: f64,
    /// Largest |joint-4 acceleration| of the maneuver's samples (rad/s²).
    pub peak_joint4_acceleration_rad_s2: f64,
    /// Largest tool tilt |θ7| of the trajectory (deg).
    pub peak_deviation_reached_deg: f64,
    /// θ9ref (deg).
    pub theta9_ref_deg: f64,
    /// θ4ref (deg).
    pub theta4_ref_deg: f64,
    /// θ9sing before and after (deg).
    pub theta9_sing_deg: [f64; 2],
    /// The equivalent deflection (deg; DESIGN 15.4): the deflection itself for the paper's
    /// construction.
    pub equivalent_deflection_deg: f64,
    /// The TCP's travel along the seam from θ9 = 0 to the Start, θ9ref and the End (mm): arc
    /// length for an arc, distance for a line (where the θ9 columns in degrees are empty).
    pub travel_mm: [f64; 3],
    /// Steps of the maneuver.
    pub maneuver_steps: usize,
    /// Samples of the trajectory.
    pub samples: usize,
    /// Duration of the trajectory (s).
    pub duration_s: f64,
    /// The traversal rate C9 of the trajectory (rad/s; DESIGN 14.1).
    pub traversal_rate_rad_s: f64,
    /// The TCP speed along the path (m/s).
    pub tcp_speed_m_s: f64,
    /// The highest TCP speed within every joint's URDF velocity limit (m/s; DESIGN 14.2); NaN
    /// where no joint with a velocity limit moves.
    pub highest_safe_speed_m_s: f64,
    /// The joint that binds at that speed (URDF name; empty where none does).
    pub binding_joint: String,
    /// Stage times: locate, plan, execute, classify (ms).
    pub times_ms: [f64; 4],
    /// The URDF limits exceeded, one sentence each.
    pub violations: Vec<String>,
}

impl PlanValues {
    /// The view of a planned case.
    pub fn new(p: &CasePlan) -> Self {
        let m = &p.plan;
        let cl = p.crossing.maneuver_closure;
        let t = p.times;
        // a line's θ9 is a length: its degree columns are empty, its travel columns filled
        let deg = |x: f64| {
            if p.line {
                f64::NAN
            } else {
                theta9_paper(x).to_degrees()
            }
        };
        let mm = |x: f64| theta9_paper(x) * p.tcp_travel_m_per_rad * 1e3;
        PlanValues {
            equivalent_deflection_deg: p
                .equivalent_deflection_rad
                .map_or(f64::NAN, f64::to_degrees),
            travel_mm: [m.start_theta9_rad(), p.least_max.q[J9], m.end_theta9_rad()].map(mm),
            deviation_deg: p.deviation().to_degrees(),
            class: p.class,
            limit_c4_per_c9: ratio_paper(m.peak_ratio()),
            start_theta9_deg: deg(m.start_theta9_rad()),
            end_theta9_deg: deg(m.end_theta9_rad()),
            closure_position_um: cl.position_m * 1e6,
            closure_angle_udeg: cl.angle_rad.to_degrees() * 1e6,
            rate_limit_used: m.rate_limit,
            limit_active: m.limit_active,
            peak_c4_per_c9_reached: p.peak_ratio_reached,
            peak_joint4_acceleration_rad_s2: p.peak_acceleration_reached,
            peak_deviation_reached_deg: p.peak_deviation_reached.to_degrees(),
            theta9_ref_deg: deg(p.least_max.q[J9]),
            theta4_ref_deg: p.theta4_ref().to_degrees(),
            theta9_sing_deg: m.halves.map(|h| deg(h.start.theta9_sing_rad)),
            maneuver_steps: p.crossing.maneuver_steps,
            samples: p.sample_count,
            duration_s: p.duration_s,
            traversal_rate_rad_s: p.traversal_rate_rad_s,
            tcp_speed_m_s: p.tcp_speed_m_s(),
            highest_safe_speed_m_s: p.highest_safe.as_ref().map_or(f64::NAN, |h| h.speed_m_s),
            binding_joint: p
                .highest_safe
                .as_ref()
                .map_or(String::new(), |h| h.joint.clone()),
            times_ms: [t.locate_s, t.plan_s, t.execute_s, t.classify_s].map(|x| x * 1e3),
            violations: p.violations.iter().map(|v| v.to_string()).collect(),
        }
    }
}

impl PlanCaseView {
    /// The view of one case's result.
    pub fn new(c: &PlanResult) -> Self {
        PlanCaseView {
            name: c.case.name.clone(),
            deflection_deg: match c.case.seam {
                None => c.case.deflection_rad.to_degrees(),
                Some(_) => f64::NAN,
            },
            seam: match c.case.seam.map(|s| s.seam) {
                None => "deflection",
                Some(Seam::Arc { .. }) => "arc",
                Some(Seam::Line { .. }) => "line",
            },
            status: c.status(),
            values: c
                .outcome
                .as_ref()
                .map(PlanValues::new)
                .map_err(|e| e.to_string()),
            paper: c.paper.clone(),
        }
    }
}
