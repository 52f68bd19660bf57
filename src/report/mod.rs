//! The presentation layer: every output of the commands as typed rows ([`rows`], built once
//! from the results of [`crate::case`]), and one exporter per format: [`csv`] (files for
//! programs, in the number format of [`format`]), [`json`], [`text`] (aligned tables and
//! listings for the terminal), [`markdown`] (the comparison with the paper), [`trajectory`]
//! (the ROS 2 `JointTrajectory` export), [`figures`] and [`svg`] (`plan --plot`), and
//! [`inspect`] (the robot listing). Exporters propagate every error of the writer beneath them.
//!
//! Units: angles in degrees, θ9 and C4/C9 in the paper's sign, lengths in metres, times in ms;
//! every CSV column name carries its unit (DESIGN 9).

pub(crate) mod csv;
pub(crate) mod figures;
pub(crate) mod format;
pub(crate) mod inspect;
pub(crate) mod json;
pub(crate) mod markdown;
pub(crate) mod rows;
pub(crate) mod svg;
pub(crate) mod text;
pub(crate) mod trajectory;

pub use svg::{figures_svg, METADATA_NS};

pub use format::ReportError;

use crate::case::batch::{AnalyzeReport, PlanReport};
use crate::case::plan::CasePlan;
use crate::kinematics::robot::Robot;
use rows::{AnalysisRow, SummaryRow, TrajectoryRow};

/// The rows of `analyze`, one per case.
pub fn analysis_rows(report: &AnalyzeReport) -> Vec<AnalysisRow> {
    report
        .cases
        .iter()
        .map(|c| AnalysisRow::new(c, report.timings))
        .collect()
}

/// `analysis.csv`.
pub fn analysis_csv(report: &AnalyzeReport) -> Result<String, ReportError> {
    csv::to_csv(&AnalysisRow::header(), analysis_rows(report))
}

/// `analyze`'s rows as JSON.
pub fn analysis_json(report: &AnalyzeReport) -> Result<String, ReportError> {
    json::to_json(&analysis_rows(report))
}

/// `analyze`'s table for the terminal.
pub fn analysis_text(report: &AnalyzeReport) -> String {
    text::analyze_table(&analysis_rows(report))
}

/// The rows of `plan`'s summary, one per case.
pub fn summary_rows(report: &PlanReport) -> Vec<SummaryRow> {
    report
        .cases
        .iter()
        .map(|c| SummaryRow::new(c, report.timings))
        .collect()
}

/// `summary.csv`.
pub fn summary_csv(report: &PlanReport) -> Result<String, ReportError> {
    csv::to_csv(&SummaryRow::header(), summary_rows(report))
}

/// `plan`'s summary rows as JSON.
pub fn plan_json(report: &PlanReport) -> Result<String, ReportError> {
    json::to_json(&summary_rows(report))
}

/// `plan`'s table for the terminal.
pub fn plan_text(report: &PlanReport) -> String {
    text::plan_table(&summary_rows(report))
}

/// The trajectory CSV of a planned case of `robot`, each row made as it is written: the text
/// is all it holds besides the samples (DESIGN 14.1).
pub fn trajectory_csv(robot: &Robot, p: &CasePlan) -> Result<String, ReportError> {
    let rows = p
        .samples
        .iter()
        .zip(p.tcp_m(robot))
        .map(|(s, tcp)| TrajectoryRow::new(s, tcp, p.line));
    csv::to_csv(&TrajectoryRow::header(&robot.joint_names(), p.line), rows)
}
