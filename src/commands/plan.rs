//! `wristcross plan`: every case of a task crossed (Sections 3.1-3.5; [`crate::case::plan`]),
//! each trajectory written as soon as its case is planned, then `summary.csv`, the figures and
//! the table in the shape of Tables 2/3.
//!
//! One failing case does not stop the others: it is reported with its reason, and the command
//! exits with [`crate::exit_codes::CASES_FAILED`]; a trajectory beyond a URDF joint limit marks
//! its case (status `limits`, the joint, time and value named) and the command exits with
//! [`crate::exit_codes::LIMITS_EXCEEDED`] when nothing failed outright.

use super::{case_failures, confined, create_dir, BatchIo, CommandError, Finished};
use crate::case::batch::{Batch, BatchError, Overrides, PlanReport};
use crate::case::plan::{plan_case, CasePlan};
use crate::io::output::{write_in_dir, OutputError};
use crate::kinematics::robot::Robot;
use crate::report::trajectory::{file_name, JointTrajectory};
use crate::report::{self, ReportError};
use crate::task::{ExportFormat, JointMap};
use std::path::Path;

/// How `plan` treats each case's files.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CaseFiles {
    /// Write each case's trajectory CSV (and export); `false` (`plan --summary-only`): the
    /// trajectories are planned, sampled and checked, then dropped unwritten.
    pub write: bool,
    /// Keep each case's samples, steps and actual path once its files are written (for the
    /// figures of `--plot`); otherwise they are dropped ([`CasePlan::slim`]), so that memory
    /// does not grow with the trajectories of a large batch.
    pub keep: bool,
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
}

impl From<CaseFilesError> for CommandError {
    fn from(e: CaseFilesError) -> Self {
        match e {
            CaseFilesError::Report(e) => e.into(),
            CaseFilesError::Output(e) => e.into(),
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
/// directory as soon as it is planned ([`CaseFiles`]), then `summary.csv` and the figures, then
/// the table for the terminal. The first case file that could not be written fails the
/// command once every case is planned and written that could be.
pub(crate) fn run(
    task: &Path,
    overrides: &Overrides,
    files: CaseFiles,
    plot: bool,
    io: &BatchIo,
) -> Result<Finished, CommandError> {
    let batch = Batch::load(task, overrides)?;
    confined(&batch, overrides)?;
    let joint_map = batch
        .task
        .joint_map(&batch.model.robot.joint_names())
        .map_err(BatchError::from)?;
    let export = overrides.export.or(batch.task.export);
    let dir = batch.task.output.clone();
    let mut files_error = std::fs::create_dir_all(&dir).err().map(|source| {
        CaseFilesError::Output(OutputError::Write {
            path: dir.clone(),
            source,
        })
    });
    let robot = &batch.model.robot;
    let planned = batch.run(
        |case| {
            let mut outcome = plan_case(&batch.model, &batch.task, case);
            let mut written = Ok(());
            if let Ok(p) = outcome.as_mut() {
                if files.write {
                    written = write_case_files(&dir, robot, &joint_map, export, &case.name, p);
                }
                if !files.keep {
                    p.slim();
                }
            }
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
    finish(&report, files, plot, export.is_some(), io)
}

/// `summary.csv` and the figures written, then the table and the notes for the terminal.
fn finish(
    report: &PlanReport,
    files: CaseFiles,
    plot: bool,
    exported: bool,
    io: &BatchIo,
) -> Result<Finished, CommandError> {
    let dir = &report.task.output;
    create_dir(dir)?;
    let planned = if files.write {
        report.cases.len() - report.failures()
    } else {
        0
    };
    let path = io.csv_path(dir, "summary.csv")?;
    io.write_table(dir, &path, report::summary_csv(report)?.as_bytes())?;
    let figures = if plot {
        report::svg::figures_svg(report)?
    } else {
        Vec::new()
    };
    for (name, svg) in &figures {
        write_in_dir(dir, &dir.join(name), svg.as_bytes())?;
    }
    // the files are complete; only now the terminal
    let stdout = io.shown(|| report::plan_text(report), || report::plan_json(report))?;
    let mut figures_note = if plot {
        let lines = match report::figures::undrawn_lines(report) {
            0 => String::new(),
            n => format!(" ({n} line seams not drawn: the case figures' θ9 axis is an angle)"),
        };
        format!(" and {} figures{lines}", figures.len())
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
    // one file's text at a time: each is dropped once written (DESIGN 14.1)
    {
        let csv = report::trajectory_csv(robot, p)?;
        write_in_dir(dir, &dir.join(format!("{name}.csv")), csv.as_bytes())?;
    }
    if let Some(format) = export {
        let t = JointTrajectory::new(&robot.joint_names(), &p.samples, joint_map);
        let file = file_name(name, joint_map, format);
        write_in_dir(dir, &dir.join(file), t.render(format)?.as_bytes())?;
    }
    Ok(())
}
