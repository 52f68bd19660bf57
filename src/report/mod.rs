//! The presentation layer: every output of the commands as typed rows, and one exporter per
//! format. The rows are the paper-sign, degree view of the results, built once
//! ([`view`]); the exporters render them: [`csv`] (files for programs), [`text`] (aligned tables
//! and listings for the terminal), [`markdown`] (the comparison with the paper), [`json`]
//! (`inspect --json`). Exporters propagate every error of the writer beneath them.
//!
//! Units: angles in degrees, θ9 and C4/C9 in the paper's sign, lengths in metres, times in ms;
//! every CSV column name carries its unit (DESIGN 9).

use crate::case::batch::{AnalyzeReport, PlanReport};
use crate::case::plan::CasePlan;
use crate::kinematics::robot::Robot;

pub mod csv;
pub mod figures;
pub mod json;
pub mod markdown;
pub mod svg;
pub mod text;
pub mod trajectory;
pub mod view;

/// Why an output could not be rendered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The CSV writer refused a row (e.g. a row of another length than the header).
    #[error("cannot write the CSV table: {0}")]
    Csv(#[from] ::csv::Error),
    /// The CSV writer could not hand back its buffer.
    #[error("cannot write the CSV table: {0}")]
    CsvBuffer(String),
    /// The JSON serializer failed.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The YAML serializer failed.
    #[error("cannot write YAML: {0}")]
    Yaml(#[from] serde_yaml::Error),
}

impl ReportError {
    /// The process exit code for this error: an internal failure (the rows are ours).
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::INTERNAL
    }
}

/// Decimals of [`num`]: 1e-10 of a degree is 2e-12 rad, below every tolerance the method works
/// to; a value smaller than half a unit of the last decimal prints as `0`.
pub const DECIMALS: usize = 10;

/// A number for CSV, in one format for every column it is used in: fixed-point with
/// [`DECIMALS`] decimals, trailing zeros trimmed, never `-0` (a value that rounds to zero is
/// `0`); an empty cell for a value that is not finite (the row's status or note columns say
/// why). Spreadsheets and strict CSV readers parse every such cell.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return String::new();
    }
    let s = format!("{x:.DECIMALS$}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A number for CSV columns of errors and other magnitudes that span many decades (closure
/// errors, singular values), in one format: scientific with six decimals (`1.234567e-15`,
/// zero as `0.000000e0`), an empty cell for a value that is not finite.
pub fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{:.6e}", x + 0.0)
    } else {
        String::new()
    }
}

/// [`num`] of a value that may be absent (empty cell).
pub fn num_opt(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}

/// The paper-sign, degree view of every case of `analyze`, the stage times blanked unless the
/// batch reports them.
pub fn analysis_views(report: &AnalyzeReport) -> Vec<view::CaseView> {
    let mut views: Vec<view::CaseView> = report.cases.iter().map(view::CaseView::new).collect();
    if !report.timings {
        for v in views.iter_mut().filter_map(|v| v.values.as_mut().ok()) {
            v.times_ms = v.times_ms.map(|_| f64::NAN);
        }
    }
    views
}

/// `analysis.csv`.
pub fn analysis_csv(report: &AnalyzeReport) -> Result<String, ReportError> {
    let rows: Vec<csv::AnalysisRow> = analysis_views(report)
        .iter()
        .map(csv::AnalysisRow::new)
        .collect();
    csv::to_csv(&csv::AnalysisRow::header(), &rows)
}

/// `analyze`'s results as JSON: the paper-sign, degree view of every case (non-finite values as
/// `null`).
pub fn analysis_json(report: &AnalyzeReport) -> Result<String, ReportError> {
    Ok(serde_json::to_string_pretty(&analysis_views(report))?)
}

/// `analyze`'s table for the terminal.
pub fn analysis_text(report: &AnalyzeReport) -> String {
    text::analyze_table(&analysis_views(report))
}

/// The paper-sign, degree view of every case of `plan`, the stage times blanked unless the
/// batch reports them.
pub fn plan_views(report: &PlanReport) -> Vec<view::PlanCaseView> {
    let mut views: Vec<view::PlanCaseView> =
        report.cases.iter().map(view::PlanCaseView::new).collect();
    if !report.timings {
        for v in views.iter_mut().filter_map(|v| v.values.as_mut().ok()) {
            v.times_ms = v.times_ms.map(|_| f64::NAN);
        }
    }
    views
}

/// `summary.csv`.
pub fn summary_csv(report: &PlanReport) -> Result<String, ReportError> {
    let rows: Vec<csv::SummaryRow> = plan_views(report)
        .iter()
        .map(csv::SummaryRow::new)
        .collect();
    csv::to_csv(&csv::SummaryRow::header(), &rows)
}

/// `plan`'s results as JSON: the paper-sign, degree view of every case (non-finite values as
/// `null`).
pub fn plan_json(report: &PlanReport) -> Result<String, ReportError> {
    Ok(serde_json::to_string_pretty(&plan_views(report))?)
}

/// `plan`'s table for the terminal.
pub fn plan_text(report: &PlanReport) -> String {
    text::plan_table(&plan_views(report))
}

/// The trajectory CSV of a planned case of `robot`.
pub fn trajectory_csv(robot: &Robot, p: &CasePlan) -> Result<String, ReportError> {
    let names = robot.joint_names();
    csv::to_csv(
        &csv::TrajectoryRow::header(&names, p.line),
        &csv::TrajectoryRow::rows(robot, &p.samples, p.line),
    )
}

#[cfg(test)]
mod tests {
    use super::{num, sci};

    #[test]
    fn numbers_round_trip_to_their_precision() {
        for x in [1.0, -29.71352110243, 123456.5, 0.0, -2.5e-9, 1.5e9] {
            let back: f64 = num(x).parse().unwrap();
            assert!((back - x).abs() <= 0.5e-10, "{x} -> {}", num(x));
        }
        assert_eq!(num(2.5), "2.5");
        // one format: no exponent, no negative zero, non-finite as an empty cell
        assert_eq!(num(3.54e-4), "0.000354");
        assert_eq!(num(-2.640201e-14), "0");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(f64::NAN), "");
        assert_eq!(num(f64::INFINITY), "");
        for x in [1.661629672422e-15, 3.2e-9, -7.0] {
            let back: f64 = sci(x).parse().unwrap();
            assert!((back - x).abs() <= 1e-6 * x.abs(), "{x} -> {}", sci(x));
            assert!(sci(x).contains('e'));
        }
        assert_eq!(sci(0.0), "0.000000e0");
        assert_eq!(sci(-0.0), "0.000000e0");
        assert_eq!(sci(f64::NEG_INFINITY), "");
    }
}
