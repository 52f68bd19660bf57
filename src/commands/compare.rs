//! `wristcross compare`: the analysis of the paper's table tasks beside the paper, row by row,
//! under both deflection constructions (DESIGN 3.3, 5), as Markdown
//! ([`crate::report::markdown`]). `scripts/compare-paper.sh` writes it to
//! `docs/paper-comparison.md`.

use super::analyze::analyze;
use super::plan::plan;
use super::{CommandError, Finished};
use crate::case::batch::{AnalyzeReport, BatchError, Overrides, PlanReport};
use crate::kinematics::closed_loop::TiltCentre;
use crate::report::markdown::{comparison, plan_comparison, Comparison, PlanComparison};
use crate::report::{analysis_rows, summary_rows};
use std::path::PathBuf;

/// The result of `compare`: each task analysed and planned under `tcp` and under `pivot`.
#[derive(Debug)]
pub(crate) struct CompareReport {
    /// Per task, the `tcp` and the `pivot` analysis.
    pub tasks: Vec<[AnalyzeReport; 2]>,
    /// Per task, the `tcp` and the `pivot` plan.
    pub plans: Vec<[PlanReport; 2]>,
}

impl CompareReport {
    /// Number of failed case analyses, over both constructions.
    pub(crate) fn failures(&self) -> usize {
        self.tasks
            .iter()
            .flatten()
            .map(|r| r.failures())
            .sum::<usize>()
            + self
                .plans
                .iter()
                .flatten()
                .map(|r| r.failures())
                .sum::<usize>()
    }

    /// The comparison as Markdown.
    pub(crate) fn markdown(&self) -> String {
        let tasks: Vec<Comparison> = self
            .tasks
            .iter()
            .map(|[tcp, pivot]| Comparison {
                robot: tcp
                    .task
                    .robot
                    .file_name()
                    .map_or(tcp.task.robot.display().to_string(), |n| {
                        n.to_string_lossy().into_owned()
                    }),
                task_file: tcp.task.file.display().to_string(),
                reference: tcp
                    .task
                    .reference
                    .as_ref()
                    .map_or("-".into(), |r| r.display().to_string()),
                rate_limit: tcp.task.rate_limit,
                paper: tcp.cases.iter().map(|c| c.paper.clone()).collect(),
                tcp: analysis_rows(tcp),
                pivot: analysis_rows(pivot),
            })
            .collect();
        let plans: Vec<PlanComparison> = self
            .tasks
            .iter()
            .zip(&self.plans)
            .map(|(t, [tcp, pivot])| PlanComparison {
                robot: t[0]
                    .task
                    .robot
                    .file_name()
                    .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
                paper: tcp.cases.iter().map(|c| c.paper.clone()).collect(),
                tcp: summary_rows(tcp),
                pivot: summary_rows(pivot),
            })
            .collect();
        format!("{}\n{}", comparison(&tasks), plan_comparison(&plans))
    }
}

/// Analyses and plans each task under both deflection constructions.
pub(crate) fn compare(tasks: &[PathBuf]) -> Result<CompareReport, BatchError> {
    let mut out = Vec::new();
    let mut plans = Vec::new();
    for t in tasks {
        // a comparison needs the paper's table: refuse a task without one before any work
        let task = crate::task::load_task(t)?;
        if task.reference.is_none() {
            return Err(BatchError::NoReference { task: t.clone() });
        }
        let o = |tilt| Overrides {
            tilt: Some(tilt),
            ..Overrides::default()
        };
        out.push([
            analyze(t, &o(TiltCentre::Tcp), |_, _| {})?,
            analyze(t, &o(TiltCentre::Pivot), |_, _| {})?,
        ]);
        plans.push([
            plan(t, &o(TiltCentre::Tcp), |_, _| {})?,
            plan(t, &o(TiltCentre::Pivot), |_, _| {})?,
        ]);
    }
    Ok(CompareReport { tasks: out, plans })
}

/// `compare`: the Markdown for standard output; [`CommandError::AnalysesFailed`] where some case
/// analyses failed (they are marked in the table).
pub(crate) fn run(tasks: &[PathBuf]) -> Result<Finished, CommandError> {
    let report = compare(tasks)?;
    let result = match report.failures() {
        0 => Ok(()),
        failed => Err(CommandError::AnalysesFailed { failed }),
    };
    Ok(Finished {
        stdout: report.markdown(),
        notes: Vec::new(),
        result,
    })
}
