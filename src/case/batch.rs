//! A task as a batch of cases: the task file loaded with the command line's overrides, its
//! robot model and the paper's rows, and every case run through one function, several at once
//! (rayon), the results in task order whatever the number of jobs.

use super::analysis::CaseAnalysis;
use super::error::CaseError;
use super::plan::CasePlan;
use crate::error::{LoopError, SeriesError};
use crate::kinematics::closed_loop::{RobotModel, TiltCentre};
use crate::kinematics::robot::urdf::LoadOptions;
use crate::named::named_enum;
use crate::reference::{read_reference, row_at, PaperRow, ReferenceError};
use crate::task::{
    load_task, resolve_postures, Case, ExportFormat, PostureWarning, Task, TaskError,
};
use std::path::{Path, PathBuf};

/// Why a batch could not run at all (nothing was computed).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BatchError {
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

impl BatchError {
    /// The process exit code for this error: bad input, nothing written.
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::BAD_INPUT
    }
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
    pub export: Option<ExportFormat>,
    /// Cases planned at once (`--jobs`, ≥ 1); `None`: one per core. The outputs do not depend
    /// on it: each case is computed alone and the results are kept in task order.
    pub jobs: Option<usize>,
}

/// The result of one case of a batch: the case, what was computed or why it failed, and the
/// paper's row at the same deflection where the task has a reference.
#[derive(Debug)]
pub struct CaseResult<T, E> {
    /// The case.
    pub case: Case,
    /// The result, or why the case failed.
    pub outcome: Result<T, E>,
    /// The paper's row at the same deflection, if the task has a reference.
    pub paper: Option<PaperRow>,
}

/// One case of `analyze`.
pub(crate) type AnalysisResult = CaseResult<CaseAnalysis, SeriesError>;
/// One case of `plan`.
pub type PlanResult = CaseResult<CasePlan, CaseError>;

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
    /// Whether the stage times are reported ([`Overrides::timings`]).
    pub timings: bool,
}

/// A batch once every case has run: the task, its robot model, one result per case in task
/// order, and what the reports need to know.
#[derive(Debug)]
pub struct BatchReport<T, E> {
    /// The task.
    pub task: Task,
    /// The robot's model (its reference posture), from which the loop of each case can be
    /// built again ([`crate::case::setup::case_loop`]).
    pub model: RobotModel,
    /// One result per case, in task order.
    pub cases: Vec<CaseResult<T, E>>,
    /// Whether the stage times are reported ([`Overrides::timings`]).
    pub timings: bool,
    /// Arm singularities near the reference postures (DESIGN 13.5), for standard error.
    pub warnings: Vec<PostureWarning>,
}

/// `analyze`'s results.
pub(crate) type AnalyzeReport = BatchReport<CaseAnalysis, SeriesError>;
/// `plan`'s results.
pub type PlanReport = BatchReport<CasePlan, CaseError>;

impl<T, E> BatchReport<T, E> {
    /// Number of failed cases.
    pub fn failures(&self) -> usize {
        self.cases.iter().filter(|c| c.outcome.is_err()).count()
    }
}

impl PlanReport {
    /// Number of planned cases whose trajectory exceeds a URDF joint limit.
    pub fn beyond_limits(&self) -> usize {
        self.cases
            .iter()
            .filter(|c| c.outcome.as_ref().is_ok_and(|p| !p.violations.is_empty()))
            .count()
    }
}

impl Batch {
    /// Loads the task at `task_path` (`-`: standard input), applies `overrides`, loads the
    /// robot and the reference table.
    pub fn load(task_path: &Path, overrides: &Overrides) -> Result<Batch, BatchError> {
        let mut task = load_task(task_path)?;
        if let Some(o) = &overrides.out {
            task.output = o.clone();
        }
        if let Some(t) = overrides.tilt {
            task.tilt = t;
        }
        let model = load_model(&task)?;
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
            timings: overrides.timings,
        })
    }

    /// The batch with its cases' results.
    pub fn finish<T, E>(self, cases: Vec<CaseResult<T, E>>) -> BatchReport<T, E> {
        BatchReport {
            task: self.task,
            model: self.model,
            cases,
            timings: self.timings,
            warnings: self.warnings,
        }
    }

    /// Runs `f` on every case, [`Batch::jobs`] cases at once (rayon); the results are in task
    /// order whatever the number of jobs. `progress` is called after each case with (cases
    /// done, total), from the thread that did it.
    pub fn run<T: Send>(
        &self,
        f: impl Fn(&Case) -> T + Sync,
        progress: impl Fn(usize, usize) + Sync,
    ) -> Vec<T> {
        use rayon::prelude::*;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let total = self.task.cases.len();
        let done = AtomicUsize::new(0);
        let one = |case: &Case| {
            let out = f(case);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            out
        };
        let all = || self.task.cases.par_iter().map(one).collect();
        match pool_size(self.jobs, total, cores()) {
            1 => self.task.cases.iter().map(one).collect(),
            // a pool that cannot be built leaves rayon's global one (one thread per core)
            n => match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
                Ok(pool) => pool.install(all),
                Err(_) => all(),
            },
        }
    }

    /// Runs `f` on every case ([`Batch::run`]) and keeps each result with its case and the
    /// paper's row.
    pub fn results<T: Send, E: Send>(
        &self,
        f: impl Fn(&Case) -> Result<T, E> + Sync,
        progress: impl Fn(usize, usize) + Sync,
    ) -> Vec<CaseResult<T, E>> {
        self.run(
            |case| CaseResult {
                case: case.clone(),
                outcome: f(case),
                paper: self.paper_row(case),
            },
            progress,
        )
    }

    /// The paper's row at a case's deflection; a seam has no deflection, and no row of the
    /// paper's tables.
    pub fn paper_row(&self, case: &Case) -> Option<PaperRow> {
        match case.seam {
            None => row_at(&self.reference, case.deflection_rad.to_degrees()).cloned(),
            Some(_) => None,
        }
    }
}

/// Most cases computed at once per core (`--jobs`, DESIGN 9). A case is computed alone and
/// keeps its core busy but for the writes of its files (each synced to disk), so a few threads
/// per core cover those waits; beyond, threads only cost their stacks and their start
/// (`--jobs 4000` took 14 s instead of 0.7 s, `--jobs 16000` more than two minutes).
pub(crate) const MAX_JOBS_PER_CORE: usize = 4;

/// The cores this process may use (`std::thread::available_parallelism`; 1 where unknown).
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

/// The threads a batch of `cases` cases runs on: `jobs` (`--jobs`; default one per core),
/// at most one per case and [`MAX_JOBS_PER_CORE`] per core, at least one. The outputs do not
/// depend on it.
fn pool_size(jobs: Option<usize>, cases: usize, cores: usize) -> usize {
    jobs.unwrap_or(cores)
        .min(cases)
        .min(MAX_JOBS_PER_CORE * cores)
        .max(1)
}

/// The robot model of a task: its URDF from its root to its tip with its tool. A root or tip the
/// URDF refuses is the task's `root` or `tip` line at fault, and reported there.
fn load_model(task: &Task) -> Result<RobotModel, BatchError> {
    let loaded = RobotModel::load(&LoadOptions {
        root: task.root.as_deref(),
        tip: task.tip.as_deref(),
        tool_length_m: task.tool_length_m,
        ..LoadOptions::file(&task.robot)
    });
    match loaded {
        Ok(m) => Ok(m),
        Err(LoopError::Robot(e)) if task.root.is_some() && e.concerns_root() => {
            Err(TaskError::Root {
                path: task.file.clone(),
                at: task.root_at,
                source: e,
            }
            .into())
        }
        Err(LoopError::Robot(e)) if task.tip.is_some() && e.concerns_tip() => Err(TaskError::Tip {
            path: task.file.clone(),
            at: task.tip_at,
            source: e,
        }
        .into()),
        Err(e) => Err(e.into()),
    }
}

named_enum! {
    /// How a case of a batch ended.
    pub enum Status {
        /// Computed, and (for `plan`) every sample within the URDF's limits.
        Ok => "ok",
        /// Planned, but the trajectory is beyond a URDF joint limit (`plan`).
        Limits => "limits",
        /// Not computed: the reason is reported.
        Failed => "failed",
    }
}

impl PlanResult {
    /// The status: [`Status::Ok`], [`Status::Limits`] (planned, but beyond a URDF joint limit)
    /// or [`Status::Failed`].
    pub fn status(&self) -> Status {
        match &self.outcome {
            Ok(p) if p.violations.is_empty() => Status::Ok,
            Ok(_) => Status::Limits,
            Err(_) => Status::Failed,
        }
    }
}

impl AnalysisResult {
    /// The status: [`Status::Ok`] or [`Status::Failed`].
    pub fn status(&self) -> Status {
        match &self.outcome {
            Ok(_) => Status::Ok,
            Err(_) => Status::Failed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pool_is_held_to_the_cases_and_the_cores() {
        assert_eq!(pool_size(Some(16_000), 29, 2), 8);
        assert_eq!(pool_size(Some(16_000), 3, 2), 3);
        assert_eq!(pool_size(Some(3), 29, 2), 3);
        assert_eq!(pool_size(None, 29, 2), 2);
        assert_eq!(pool_size(None, 1, 8), 1);
        assert_eq!(pool_size(Some(1), 29, 8), 1);
        assert_eq!(pool_size(Some(5), 0, 2), 1);
    }

    #[test]
    fn the_jobs_help_states_the_bound() {
        use clap::CommandFactory;
        let mut cli = crate::cli::Cli::command();
        for command in ["plan", "analyze"] {
            let help = cli
                .find_subcommand_mut(command)
                .unwrap()
                .render_long_help()
                .to_string();
            let words = ["one", "two", "three", "four", "five", "six"][MAX_JOBS_PER_CORE - 1];
            assert!(help.contains(&format!("{words} per core")), "{help}");
        }
    }
}
