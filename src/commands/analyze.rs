//! `wristcross analyze`: the singularity analysis of every case of a task (Sections 3.1, 3.2,
//! 3.4, 4, 4.1.1; [`crate::method::case`]), printed as a table in the shape of Tables 2/3 and
//! written as CSV ([`crate::report`]).
//!
//! One failing case does not stop the others: it is reported with its reason, and the command
//! exits with [`crate::exit_codes::CASES_FAILED`]. With a `reference` table in the task (the
//! paper's Table 2 or 3 as CSV), the paper's values are printed beside ours, row by row.

use crate::engine::follow::{FollowSettings, Follower};
use crate::error::{LoopError, SeriesError};
use crate::kinematics::closed_loop::{RobotModel, TiltCentre};
use crate::method::case::{analyze_loop, AnalysisSettings, CaseAnalysis};
use crate::reference::{read_reference, row_at, PaperRow, ReferenceError};
use crate::report::csv::{to_csv, AnalysisRow};
use crate::report::view::CaseView;
use crate::report::{text, ReportError};
use crate::task::{load_task, resolve_postures, Case, PostureWarning, Task, TaskError};
use std::path::{Path, PathBuf};

/// Why `analyze` could not run at all.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AnalyzeError {
    /// The task file.
    #[error(transparent)]
    Task(#[from] TaskError),
    /// The robot, or its loop.
    #[error(transparent)]
    Loop(#[from] LoopError),
    /// The reference table.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// `compare` was given a task without a `reference` table.
    #[error(
        "{}: the task has no `reference` (the paper's table to compare with); `compare` needs \
         one, `analyze` and `plan` do not",
        task.display()
    )]
    NoReference {
        /// The task file.
        task: PathBuf,
    },
}

impl AnalyzeError {
    /// The process exit code for this error: bad input, nothing written.
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::BAD_INPUT
    }
}

/// The result of one case.
#[derive(Debug)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// The analysis or why it failed.
    pub outcome: Result<CaseAnalysis, SeriesError>,
    /// The paper's row at the same deflection, if a reference was given.
    pub paper: Option<PaperRow>,
}

/// The result of `analyze`.
#[derive(Debug)]
pub struct AnalyzeReport {
    /// The task.
    pub task: Task,
    /// One result per case, in task order.
    pub cases: Vec<CaseResult>,
    /// Whether the stage times are reported ([`Overrides::timings`]).
    pub timings: bool,
    /// Arm singularities near the reference postures (DESIGN 13.5), for standard error.
    pub warnings: Vec<PostureWarning>,
}

impl AnalyzeReport {
    /// Number of failed cases.
    pub fn failures(&self) -> usize {
        self.cases.iter().filter(|c| c.outcome.is_err()).count()
    }

    /// The paper-sign, degree view of every case.
    pub fn views(&self) -> Vec<CaseView> {
        let mut views: Vec<CaseView> = self.cases.iter().map(CaseView::new).collect();
        if !self.timings {
            for v in views.iter_mut().filter_map(|v| v.values.as_mut().ok()) {
                v.times_ms = v.times_ms.map(|_| f64::NAN);
            }
        }
        views
    }

    /// `analysis.csv`.
    pub fn csv(&self) -> Result<String, ReportError> {
        let rows: Vec<AnalysisRow> = self.views().iter().map(AnalysisRow::new).collect();
        to_csv(&AnalysisRow::header(), &rows)
    }

    /// The results as JSON: the paper-sign, degree view of every case (non-finite values as
    /// `null`).
    pub fn json(&self) -> Result<String, ReportError> {
        Ok(serde_json::to_string_pretty(&self.views())?)
    }

    /// The table printed on the terminal.
    pub fn text(&self) -> String {
        text::analyze_table(&self.views())
    }
}

/// Builds the loop of one case of `task` and analyses it.
pub fn analyze_case(
    model: &RobotModel,
    task: &Task,
    case: &Case,
) -> Result<CaseAnalysis, SeriesError> {
    let setup = crate::commands::plan::case_setup(task, case);
    let lp = model.loop_at(case.reference_rad.as_ref(), setup);
    // a seam is analysed over its own span about θ9 = 0 where it gives one (DESIGN 15.2)
    let span = crate::commands::plan::case_span(&lp, task, case, 0.0);
    let window_rad = span.first.abs().max(span.last.abs());
    let f = Follower {
        lp: &lp,
        settings: FollowSettings {
            order: task.order,
            ..FollowSettings::default()
        },
    };
    analyze_loop(&f, &AnalysisSettings { window_rad })
}

/// Command-line settings that override the task file's.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Deflection construction.
    pub tilt: Option<TiltCentre>,
    /// Report the stage times (`time_*_ms`): wall-clock times differ from run to run, so they
    /// are left out (empty cells, JSON `null`) unless asked for, and the outputs proper are
    /// the same for the same inputs.
    pub timings: bool,
    /// The trajectory export of `plan` (`plan --export`), overriding the task's `export`.
    pub export: Option<crate::report::trajectory::ExportFormat>,
    /// Cases planned at once (`--jobs`, ≥ 1); `None`: one per core. The outputs do not depend
    /// on it: each case is computed alone and the results are kept in task order.
    pub jobs: Option<usize>,
}

/// A task as a batch command runs it: the task with the command line's overrides, its robot
/// model and the paper's rows (empty without a `reference`). Shared by `analyze` and `plan`.
#[derive(Debug)]
pub struct Batch {
    /// The task.
    pub task: Task,
    /// Its robot.
    pub model: RobotModel,
    /// The paper's rows.
    pub reference: Vec<PaperRow>,
    /// Arm singularities near the reference postures (DESIGN 13.5), for standard error.
    pub warnings: Vec<PostureWarning>,
    /// Cases run at once ([`Overrides::jobs`]).
    pub jobs: Option<usize>,
}

impl Batch {
    /// Loads the task at `task_path` (`-`: standard input), applies `overrides`, loads the
    /// robot and the reference table.
    pub fn load(task_path: &Path, overrides: &Overrides) -> Result<Batch, AnalyzeError> {
        let mut task = load_task(task_path)?;
        if let Some(o) = &overrides.out {
            task.output = o.clone();
        }
        if let Some(t) = overrides.tilt {
            task.tilt = t;
        }
        let loaded = RobotModel::load_rooted(
            &task.robot,
            task.root.as_deref(),
            task.tip.as_deref(),
            task.tool_length_m,
        );
        let model = match loaded {
            Ok(m) => m,
            // a root the URDF refuses is the task's `root` line at fault
            Err(LoopError::Robot(e)) if task.root.is_some() && e.concerns_root() => {
                return Err(TaskError::Root {
                    path: task.file.clone(),
                    at: task.root_at,
                    source: e,
                }
                .into())
            }
            // a tip the URDF refuses is the task's `tip` line at fault
            Err(LoopError::Robot(e)) if task.tip.is_some() && e.concerns_tip() => {
                return Err(TaskError::Tip {
                    path: task.file.clone(),
                    at: task.tip_at,
                    source: e,
                }
                .into())
            }
            Err(e) => return Err(e.into()),
        };
        // a `controller` entry naming a joint the robot does not have is refused here, by every
        // command, not only where the export uses it
        task.joint_map(&model.robot.joint_names())?;
        let warnings = resolve_postures(&mut task, &model)?;
        let reference = match &task.reference {
            Some(p) => read_reference(p)?,
            None => Vec::new(),
        };
        Ok(Batch {
            task,
            model,
            reference,
            warnings,
            jobs: overrides.jobs,
        })
    }

    /// Runs `f` on every case, with the paper's row at its deflection, [`Batch::jobs`] cases at
    /// once (rayon); the results are in task order whatever the number of jobs. `progress` is
    /// called after each case with (cases done, total), from the thread that did it.
    pub fn run<T: Send>(
        &self,
        f: impl Fn(&Case, Option<PaperRow>) -> T + Sync,
        progress: impl Fn(usize, usize) + Sync,
    ) -> Vec<T> {
        use rayon::prelude::*;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let total = self.task.cases.len();
        let done = AtomicUsize::new(0);
        let one = |case: &Case| {
            // a seam has no deflection, and no row of the paper's tables
            let paper = match case.seam {
                None => row_at(&self.reference, case.deflection_rad.to_degrees()).cloned(),
                Some(_) => None,
            };
            let out = f(case, paper);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            out
        };
        let all = || self.task.cases.par_iter().map(one).collect();
        match self.jobs {
            Some(1) => self.task.cases.iter().map(one).collect(),
            // a pool that cannot be built leaves rayon's global one (one thread per core)
            n => match rayon::ThreadPoolBuilder::new()
                .num_threads(n.unwrap_or(0))
                .build()
            {
                Ok(pool) => pool.install(all),
                Err(_) => all(),
            },
        }
    }
}

/// Runs `analyze` on a task file; `progress` is called after each case with (done, total).
pub fn analyze(
    task_path: &Path,
    overrides: &Overrides,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<AnalyzeReport, AnalyzeError> {
    let batch = Batch::load(task_path, overrides)?;
    let cases = batch.run(
        |case, paper| CaseResult {
            case: case.clone(),
            outcome: analyze_case(&batch.model, &batch.task, case),
            paper,
        },
        progress,
    );
    Ok(AnalyzeReport {
        task: batch.task,
        cases,
        timings: overrides.timings,
        warnings: batch.warnings,
    })
}
