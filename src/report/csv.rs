//! The CSV exporter and the CSV rows: `analysis.csv` of `analyze` ([`AnalysisRow`]) and the
//! trace of `trace` ([`TraceRow`]). A row type is a `#[derive(Serialize)]` struct whose fields
//! are the columns; the header comes from the same type. A row of another length than the
//! header is an error ([`super::ReportError::Csv`]), never a corrupt file.

use super::view::{CaseView, TraceView};
use super::{num, num_opt, ReportError};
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
    /// Peak C4/C9 on the actual path (paper sign).
    pub peak_actual_c4_per_c9: String,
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
                r.limit_c4_per_c9_halving_rule = num_opt(v.limit);
                r.min_sigma_actual_path = num(v.min_sigma);
                if let Some(m) = &v.model {
                    r.model_d0_deg = num(m.d0_deg);
                    r.model_dc_deg = num(m.dc_deg);
                    r.model_ds_deg = num(m.ds_deg);
                    r.model_rms_deg = num(m.rms_deg);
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
                    closure_position_m: num(s.closure_position_m),
                    closure_angle_deg: num(s.closure_angle_deg),
                });
            }
        }
        rows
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
        assert_eq!(h.len(), 30);
        assert_eq!(h[0], "case");
        assert_eq!(h[29], "error");
        assert!(h
            .iter()
            .filter(|c| c.starts_with("time_"))
            .all(|c| c.ends_with("_ms")));
    }
}
