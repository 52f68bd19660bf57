//! `wristcross plan`: every case of a task crossed (Sections 3.1-3.5; [`crate::case::plan`]),
//! each trajectory written and its figures drawn as soon as its case is planned, then
//! `summary.csv`, `sweep.svg` and the table in the shape of Tables 2/3.
//!
//! One failing case does not stop the others: it is reported with its reason, and the command
//! exits with [`crate::exit_codes::CASES_FAILED`]; a trajectory beyond a URDF joint limit marks
//! its case (status `limits`, the joint, time and value named) and the command exits with
//! [`crate::exit_codes::LIMITS_EXCEEDED`] when nothing failed outright.

use super::{case_failures, confined, create_dir, BatchIo, CommandError, Finished};
use crate::case::batch::{Batch, BatchError, Overrides, PlanReport};
use crate::case::plan::{plan_case, CasePlan};
use crate::io::output::{write_in_dir, OutputError};
use crate::io::sink::remove_stale;
use crate::report::svg::FigureError;
use crate::report::trajectory::{export_names, file_name, JointTrajectory};
use crate::report::{self, ReportError};
use crate::task::{files, Case, ExportFormat, JointMap};
use std::path::{Path, PathBuf};

/// How `plan` treats each case's files.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CaseFiles {
    /// Write each case's trajectory CSV (and export); `false` (`plan --summary-only`): the
    /// trajectories are planned, sampled and checked, then dropped unwritten.
    pub write: bool,
    /// Draw each case's figures (`plan --plot`), from the worker that planned it, once its
    /// trajectory files are written. Either way the case's samples, steps and actual path are
    /// dropped then ([`CasePlan::slim`]), so that memory does not grow with the batch.
    pub plot: bool,
}

/// A case's files that could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum CaseFilesError {
    /// A file could not be rendered.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A figure could not be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
}

impl From<CaseFilesError> for CommandError {
    fn from(e: CaseFilesError) -> Self {
        match e {
            CaseFilesError::Report(e) => e.into(),
            CaseFilesError::Output(e) => e.into(),
            CaseFilesError::Figure(e) => e.into(),
        }
    }
}

/// Plans every case of the task at `task_path`, holding every case's results in memory;
/// `progress` is called after each case with (done, total).
pub fn plan(
    task_path: &Path,
    overrides: &Overrides,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<PlanReport, BatchError> {
    let batch = Batch::load(task_path, overrides)?;
    let cases = batch.results(|c| plan_case(&batch.model, &batch.task, c), progress);
    Ok(batch.finish(cases))
}

/// `plan`: every case planned, its trajectory CSV (and export) written into the task's output
/// directory as soon as it is planned, and its figures drawn there ([`CaseFiles`]), then
/// `summary.csv` and `sweep.svg`, then the table for the terminal. An output directory that
/// cannot be created fails the command before any case is planned; the first case file that
/// could not be made or written fails it once every case is planned and written that could be.
pub(crate) fn run(
    task: &Path,
    overrides: &Overrides,
    files: CaseFiles,
    io: &BatchIo,
) -> Result<Finished, CommandError> {
    let batch = Batch::load(task, overrides)?;
    confined(&batch, overrides)?;
    let joint_map = batch
        .task
        .joint_map(&batch.model.robot.joint_names())
        .map_err(BatchError::from)?;
    let export = overrides.export.or(batch.task.export);
    if let (false, Some(format)) = (files.write, export) {
        // the command line refuses `--export` with `--summary-only`; the task's is not written
        (io.note)(&format!(
            "warning: {}: export: the task's `export: {}` writes nothing under \
             --summary-only, which writes no trajectory",
            crate::task::place(&batch.task.file, &batch.task.export_at),
            format.extension()
        ));
    }
    let out = CaseOutput {
        dir: &batch.task.output,
        batch: &batch,
        joint_map: &joint_map,
        export,
        files,
    };
    // before planning: a directory that cannot be created fails the command at once
    create_dir(out.dir)?;
    let mut files_error: Option<CaseFilesError> = None;
    let planned = batch.run(
        |case| {
            let mut outcome = plan_case(&batch.model, &batch.task, case);
            let mut names = Vec::new();
            let mut written = Ok(());
            if let Ok(p) = outcome.as_mut() {
                written = out.write(case, p, &mut names);
                p.slim();
            }
            // what an earlier run left under this case's names and this run did not write
            let stale = out.remove_stale(&case.name, &names);
            let written = written.and(stale);
            let result = crate::case::batch::CaseResult {
                case: case.clone(),
                outcome,
                paper: batch.paper_row(case),
            };
            (result, written)
        },
        io.progress,
    );
    let mut cases = Vec::with_capacity(planned.len());
    for (c, written) in planned {
        if let (Err(e), None) = (written, &files_error) {
            files_error = Some(e);
        }
        cases.push(c);
    }
    let report = batch.finish(cases);
    for w in &report.warnings {
        (io.note)(&w.to_string());
    }
    // files first, then the terminal
    if let Some(e) = files_error {
        return Err(e.into());
    }
    finish(&report, files, export.is_some(), io)
}

/// `summary.csv` and the figures written, then the table and the notes for the terminal.
fn finish(
    report: &PlanReport,
    files: CaseFiles,
    exported: bool,
    io: &BatchIo,
) -> Result<Finished, CommandError> {
    let plot = files.plot;
    let dir = &report.task.output;
    create_dir(dir)?;
    let planned = if files.write {
        report.cases.len() - report.failures()
    } else {
        0
    };
    let path = io.csv_path(dir, files::SUMMARY_CSV)?;
    io.write_table(dir, &path, report::summary_csv(report)?.as_bytes())?;
    // the cases' figures are written (by `CaseOutput::write`); the sweep's needs every case
    let sweep = if plot {
        report::svg::sweep_file(report)?
    } else {
        None
    };
    match &sweep {
        Some((name, svg)) => write_in_dir(dir, &dir.join(name), svg.as_bytes())?,
        None => {
            remove_stale(&dir.join(report::svg::SWEEP_FILE))?;
        }
    }
    let drawn = report
        .cases
        .iter()
        .filter(|c| c.outcome.as_ref().is_ok_and(|p| !p.line))
        .count();
    let figures = 2 * drawn + usize::from(sweep.is_some());
    // the files are complete; only now the terminal
    let stdout = io.shown(|| report::plan_text(report), || report::plan_json(report))?;
    let mut figures_note = if plot {
        let lines = match report::figures::undrawn_lines(report) {
            0 => String::new(),
            n => format!(" ({n} line seams not drawn: the case figures' θ9 axis is an angle)"),
        };
        format!(" and {figures} figures{lines}")
    } else {
        String::new()
    };
    if exported && planned > 0 {
        figures_note = format!("{figures_note}, {planned} trajectory exports");
    }
    let mut notes = vec![format!(
        "wrote {} and {} trajectories{figures_note} in {}",
        path.display(),
        planned,
        dir.display()
    )];
    let failures = report
        .cases
        .iter()
        .filter_map(|c| c.outcome.as_ref().err().map(|e| (&c.case.name, e)));
    let total = report.cases.len();
    let result = case_failures(failures, total, &mut notes).and(match report.beyond_limits() {
        0 => Ok(()),
        beyond => Err(CommandError::LimitsExceeded { beyond, total }),
    });
    Ok(Finished {
        stdout,
        notes,
        result,
    })
}

/// Where and how `plan` writes each case's files.
struct CaseOutput<'a> {
    /// The output directory.
    dir: &'a PathBuf,
    /// The batch (its robot model and task, for the figures).
    batch: &'a Batch,
    /// The export's controller conventions.
    joint_map: &'a JointMap,
    /// The export asked for.
    export: Option<ExportFormat>,
    /// What is written.
    files: CaseFiles,
}

impl CaseOutput<'_> {
    /// Writes planned case `case`'s files (`p` with its samples): `<case>.csv` and its export
    /// where one is asked for, one file's text at a time (DESIGN 14.1), then its figures with
    /// `--plot`; the name of each file written is added to `names`.
    fn write(
        &self,
        case: &Case,
        p: &CasePlan,
        names: &mut Vec<String>,
    ) -> Result<(), CaseFilesError> {
        let name = &case.name;
        let robot = &self.batch.model.robot;
        let mut put = |file: String, text: &str| {
            write_in_dir(self.dir, &self.dir.join(&file), text.as_bytes())?;
            names.push(file);
            Ok::<(), CaseFilesError>(())
        };
        if self.files.write {
            // each text is dropped once written
            put(csv_name(name), &report::trajectory_csv(robot, p)?)?;
            if let Some(format) = self.export {
                let t = JointTrajectory::new(&robot.joint_names(), &p.samples, self.joint_map);
                put(file_name(name, self.joint_map, format), &t.render(format)?)?;
            }
        }
        if self.files.plot {
            let (model, task) = (&self.batch.model, &self.batch.task);
            if let Some(f) = report::figures::case_figure(model, task, case, p) {
                for (file, svg) in report::svg::case_svgs(name, &f)? {
                    put(file, &svg)?;
                }
            }
        }
        Ok(())
    }

    /// Removes every file of case `name` in the output directory that this run did not write
    /// (`written`, its names; DESIGN 10, stale files): of the names `plan` gives a case's
    /// files ([`case_file_names`]), exactly, and only regular files
    /// ([`crate::io::sink::remove_stale`]). Every one is tried; the first failure is returned.
    fn remove_stale(&self, name: &str, written: &[String]) -> Result<(), CaseFilesError> {
        let mut first = Ok(());
        for file in case_file_names(name) {
            if !written.contains(&file) {
                if let (Err(e), Ok(())) = (remove_stale(&self.dir.join(&file)), &first) {
                    first = Err(e.into());
                }
            }
        }
        first
    }
}

/// The trajectory CSV's name for case `name`: `<case>.csv`.
fn csv_name(name: &str) -> String {
    files::trajectory_csv(name)
}

/// Every name `plan` gives a file of case `name`: its trajectory CSV, its export in either
/// format and convention, its two figures.
fn case_file_names(name: &str) -> Vec<String> {
    let mut v = vec![csv_name(name)];
    v.extend(export_names(name));
    v.extend(report::svg::case_svg_names(name));
    v
}
