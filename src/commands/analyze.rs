//! `wristcross analyze`: the singularity analysis of every case of a task (Sections 3.1, 3.2,
//! 3.4, 4, 4.1.1; [`crate::case::analysis`]), written as `analysis.csv` and shown as a table in
//! the shape of Tables 2/3.
//!
//! One failing case does not stop the others: it is reported with its reason, and the command
//! exits with [`crate::exit_codes::CASES_FAILED`]. With a `reference` table in the task (the
//! paper's Table 2 or 3 as CSV), the paper's values are shown beside ours, row by row.

use super::{case_failures, confined, create_dir, BatchIo, CommandError, Finished};
use crate::case::analysis::analyze_case;
use crate::case::batch::{AnalyzeReport, Batch, BatchError, Overrides};
use crate::report;
use std::path::Path;

/// Analyses every case of the task at `task_path`; `progress` is called after each case with
/// (done, total).
pub fn analyze(
    task_path: &Path,
    overrides: &Overrides,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<AnalyzeReport, BatchError> {
    let batch = Batch::load(task_path, overrides)?;
    let cases = batch.results(|c| analyze_case(&batch.model, &batch.task, c), progress);
    Ok(batch.finish(cases))
}

/// `analyze`: every case analysed, `analysis.csv` written, then the table for the terminal.
/// The output directory, where `analysis.csv` goes into it, is created before any case is
/// analysed, so that one that cannot be created fails the command at once.
pub(crate) fn run(
    task: &Path,
    overrides: &Overrides,
    io: &BatchIo,
) -> Result<Finished, CommandError> {
    let batch = Batch::load(task, overrides)?;
    // with --csv, nothing is written into the output directory
    if io.csv.is_none() {
        confined(&batch, overrides)?;
        create_dir(&batch.task.output)?;
    }
    let cases = batch.results(|c| analyze_case(&batch.model, &batch.task, c), io.progress);
    let report = batch.finish(cases);
    for w in &report.warnings {
        (io.note)(&w.to_string());
    }
    let dir = &report.task.output;
    let path = io.csv_path(dir, crate::task::files::ANALYSIS_CSV)?;
    io.write_table(dir, &path, report::analysis_csv(&report)?.as_bytes())?;
    let stdout = io.shown(
        || report::analysis_text(&report),
        || report::analysis_json(&report),
    )?;
    let mut notes = vec![format!("wrote {}", path.display())];
    let failures = report
        .cases
        .iter()
        .filter_map(|c| c.outcome.as_ref().err().map(|e| (&c.case.name, e)));
    let result = case_failures(failures, report.cases.len(), &mut notes);
    Ok(Finished {
        stdout,
        notes,
        result,
    })
}
