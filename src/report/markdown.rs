//! The Markdown exporter: `compare`'s comparison of the analysis with the paper's Tables 2 and 3,
//! row by row, under both deflection constructions (DESIGN 5). Every finding in it is computed
//! from the reports it is given: nothing about the numerics is written here by hand.

use super::rows::{AnalysisRow, SummaryRow};
use crate::case::batch::Status;
use crate::method::classes::PathClass;
use crate::reference::PaperRow;
use std::fmt::Write as _;

/// One task analysed under both constructions, against its reference table.
#[derive(Clone, Debug)]
pub(crate) struct Comparison {
    /// The robot's file name.
    pub robot: String,
    /// The task file, as given.
    pub task_file: String,
    /// The reference table, as resolved.
    pub reference: String,
    /// The task's |C4/C9| limit the halving rule starts from.
    pub rate_limit: f64,
    /// The paper's row of each case, where it has one.
    pub paper: Vec<Option<PaperRow>>,
    /// The cases under `tcp`.
    pub tcp: Vec<AnalysisRow>,
    /// The same cases under `pivot`.
    pub pivot: Vec<AnalysisRow>,
}

impl Comparison {
    /// The paper's rows of the cases, in case order.
    fn paper_rows(&self) -> Vec<&PaperRow> {
        self.paper.iter().flatten().collect()
    }

    /// Whether the paper's table has s-curve rows (the MA1400's does, the 50E's does not).
    fn paper_has_s_curves(&self) -> bool {
        self.paper_rows()
            .iter()
            .any(|p| matches!(p.actual_path, PathClass::SCurves(_)))
    }

    fn paper_bifurcation(&self) -> Option<f64> {
        let rows: Vec<PaperRow> = self.paper_rows().into_iter().cloned().collect();
        crate::reference::bifurcation_deg(&rows)
    }

    /// The note letters of one row (tcp), where it differs from the paper's row `p`.
    fn notes(&self, c: &AnalysisRow, p: &PaperRow) -> String {
        if c.error.is_some() {
            return String::new();
        }
        let mut out = Vec::new();
        if c.actual_path != Some(p.actual_path) {
            if p.actual_path == PathClass::Inflected {
                out.push("c");
            } else if self.paper_has_s_curves() {
                out.push("a");
            } else if self
                .paper_bifurcation()
                .is_some_and(|b| (p.deflection_deg - b).abs() <= 0.1)
            {
                out.push("b");
            }
        }
        if limit_differs(c, p) {
            out.push("d");
        }
        out.join(", ")
    }

    /// The `tcp` rows with the paper's row each has.
    fn with_paper(&self) -> impl Iterator<Item = (&AnalysisRow, &PaperRow)> {
        self.tcp
            .iter()
            .zip(&self.paper)
            .filter_map(|(c, p)| Some((c, p.as_ref()?)))
    }
}

/// Whether a through row's halving-rule Limit differs from the paper's.
fn limit_differs(c: &AnalysisRow, p: &PaperRow) -> bool {
    c.error.is_none()
        && p.actual_path == PathClass::Through
        && c.limit_c4_per_c9_halving_rule
            .is_some_and(|l| l != p.limit_c4_c9)
}

fn deviation(c: &AnalysisRow) -> String {
    match (&c.error, c.deviation_deg) {
        (None, Some(d)) => format!("{d:.3}"),
        _ => "failed".into(),
    }
}

fn limit(c: &AnalysisRow) -> String {
    match &c.error {
        None => c
            .limit_c4_per_c9_halving_rule
            .map_or("(plan)".into(), |l| format!("{l}")),
        Some(_) => "failed".into(),
    }
}

/// The class as the table writes it, or `failed`.
fn class_text(c: &AnalysisRow) -> String {
    match (&c.error, c.actual_path) {
        (None, Some(class)) => class.to_string(),
        _ => "failed".into(),
    }
}

/// Least-squares line `y = a + b x` through the points; `(a, b)`.
fn line(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (sxx > 0.0).then(|| (my - sxy / sxx * mx, sxy / sxx))
}

/// The slope of deviation over deflection through the origin, over the cases with |δ| ≥ 1°.
fn slope_through_origin(cases: &[AnalysisRow]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = cases
        .iter()
        .filter(|c| c.deflection_deg.abs() >= 1.0 && c.error.is_none())
        .filter_map(|c| Some((c.deflection_deg, c.deviation_deg?)))
        .collect();
    let sxx: f64 = pts.iter().map(|(x, _)| x * x).sum();
    (sxx > 0.0).then(|| pts.iter().map(|(x, y)| x * y).sum::<f64>() / sxx)
}

/// The comparison of each task with its reference table, as Markdown.
pub(crate) fn comparison(tasks: &[Comparison]) -> String {
    let mut s = String::new();
    for t in tasks {
        let _ = writeln!(s, "## {}\n", t.robot);
        let _ = writeln!(
            s,
            "Task `{}`; paper's values from `{}`. Deviation and class depend only on the geometry \
             and the deflection construction; Limit is the paper's rate limit, which for a \
             through path is 48 halved until it is below the path's peak |C4/C9| (for other \
             classes it comes from the planning stage, `plan`).\n",
            t.task_file, t.reference
        );
        let _ = writeln!(
            s,
            "| δ (°) | deviation paper | tcp | pivot | class paper | tcp | pivot | Limit paper | \
             tcp | pivot | note |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
        let mut matches = 0;
        let mut rows = 0;
        for ((a, b), p) in t.tcp.iter().zip(&t.pivot).zip(&t.paper) {
            let Some(p) = p else { continue };
            rows += 1;
            if a.actual_path == Some(p.actual_path) && a.error.is_none() {
                matches += 1;
            }
            let _ = writeln!(
                s,
                "| {} | {:.3} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                p.deflection_deg,
                p.deviation_deg,
                deviation(a),
                deviation(b),
                p.actual_path,
                class_text(a),
                class_text(b),
                p.limit_c4_c9,
                limit(a),
                limit(b),
                t.notes(a, p)
            );
        }
        let _ = writeln!(
            s,
            "\nClasses as the paper's under `tcp`: {matches} of {rows} rows.\n"
        );
    }
    let _ = writeln!(s, "## Notes\n");
    notes(&mut s, tasks);
    s
}

/// The notes: the deviation lines and the reasons behind each letter, from the reports.
fn notes(s: &mut String, tasks: &[Comparison]) {
    let _ = writeln!(
        s,
        "Deviation, by least squares over the rows (ours through the origin, over |δ| ≥ 1°):\n"
    );
    for t in tasks {
        let paper: Vec<(f64, f64)> = t
            .paper_rows()
            .iter()
            .map(|p| (p.deflection_deg, p.deviation_deg))
            .collect();
        let paper_line = line(&paper).map_or("-".into(), |(a, b)| {
            format!("{b:.3} (δ − δ0), δ0 = {:.3}°", -a / b)
        });
        let ours = |cases: &[AnalysisRow]| {
            slope_through_origin(cases).map_or("-".into(), |k| format!("{k:.4} δ"))
        };
        let _ = writeln!(
            s,
            "- {}: paper {paper_line}; `tcp` {}; `pivot` {}.",
            t.robot,
            ours(&t.tcp),
            ours(&t.pivot)
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Reasons for the differences (the construction and the search behind them: DESIGN 5):\n"
    );
    for t in tasks {
        let rows = t.paper_rows();
        let reversal: Vec<f64> = rows
            .iter()
            .filter(|p| p.actual_path == PathClass::Reversal)
            .map(|p| p.deflection_deg)
            .collect();
        let bif = t
            .paper_bifurcation()
            .map_or("-".into(), |b| format!("{b}°"));
        let letters: Vec<String> = t.with_paper().map(|(c, p)| t.notes(c, p)).collect();
        let has = |l: &str| letters.iter().any(|n| n.split(", ").any(|x| x == l));
        if has("a") {
            let lo = reversal.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = reversal.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let _ = writeln!(
                s,
                "- (a) {}: the paper has a reversal window ({lo}°, {hi}°) with s-curves on both \
                 sides and its bifurcation at {bif}; neither construction reproduces it (our \
                 class boundaries: DESIGN 4.3).",
                t.robot
            );
        }
        if has("b") {
            let _ = writeln!(
                s,
                "- (b) {}: within 0.1° of the paper's bifurcation ({bif}); ours is where the \
                 least-maximum deviation vanishes (DESIGN 4.2), the paper's loop differs in a \
                 detail the text does not give.",
                t.robot
            );
        }
        if has("c") {
            let ours: Vec<String> = t
                .with_paper()
                .filter(|(_, p)| p.actual_path == PathClass::Inflected)
                .map(|(c, _)| format!("{} at {}°", class_text(c), c.deflection_deg))
                .collect();
            let _ = writeln!(
                s,
                "- (c) {}: Inflected is a reversal whose segment has slope inflections (Fig. 7); \
                 ours is {} (our reversal range: DESIGN 4.2).",
                t.robot,
                ours.join(", ")
            );
        }
        if has("d") {
            let through = t
                .with_paper()
                .filter(|(c, p)| {
                    p.actual_path == PathClass::Through
                        && c.error.is_none()
                        && c.limit_c4_per_c9_halving_rule.is_some()
                })
                .count();
            let differ = t.with_paper().filter(|(c, p)| limit_differs(c, p)).count();
            let _ = writeln!(
                s,
                "- (d) {}: the halving rule from {} gives the paper's Limit on {} of {through} \
                 through rows; on the others the paper reduced the limit further, which the \
                 analysis does not explain: the paper's limit comes from its planning stage.",
                t.robot,
                t.rate_limit,
                through - differ
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::rows::tests::{synthetic_analysis_rows, synthetic_paper_row};
    use super::*;

    /// The comparison's format, pinned on a synthetic report.
    #[test]
    fn comparison_snapshot() {
        let cases = synthetic_analysis_rows();
        let c = Comparison {
            robot: "robot.urdf".into(),
            task_file: "tasks/t.yaml".into(),
            reference: "tests/data/t.csv".into(),
            rate_limit: 48.0,
            paper: vec![Some(synthetic_paper_row()), None, None],
            tcp: cases.clone(),
            pivot: cases,
        };
        let got = comparison(&[c]);
        let want = "\
## robot.urdf

Task `tasks/t.yaml`; paper's values from `tests/data/t.csv`. Deviation and class depend only on the geometry and the deflection construction; Limit is the paper's rate limit, which for a through path is 48 halved until it is below the path's peak |C4/C9| (for other classes it comes from the planning stage, `plan`).

| δ (°) | deviation paper | tcp | pivot | class paper | tcp | pivot | Limit paper | tcp | pivot | note |
|---|---|---|---|---|---|---|---|---|---|---|
| -8 | -9.476 | -7.996 | -7.996 | Through | Through | Through | 6 | 6 | 6 |  |

Classes as the paper's under `tcp`: 1 of 1 rows.

## Notes

Deviation, by least squares over the rows (ours through the origin, over |δ| ≥ 1°):

- robot.urdf: paper -; `tcp` 0.9996 δ; `pivot` 0.9996 δ.

Reasons for the differences (the construction and the search behind them: DESIGN 5):

";
        assert_eq!(got, want, "\n{got}");
    }
}

/// Half a unit of the last decimal the paper prints its closure errors with (three decimals of
/// 10⁻⁶ m and 10⁻⁶ °).
const PRINTED_HALF_UNIT: f64 = 0.0005;

/// One task planned under both constructions, against its reference table.
#[derive(Clone, Debug)]
pub(crate) struct PlanComparison {
    /// The robot's file name.
    pub robot: String,
    /// The paper's row of each case, where it has one.
    pub paper: Vec<Option<PaperRow>>,
    /// The cases under `tcp`.
    pub tcp: Vec<SummaryRow>,
    /// The same cases under `pivot`.
    pub pivot: Vec<SummaryRow>,
}

/// The avoidance columns of Tables 2 and 3 (Limit, Start, End, closure errors) beside `plan`'s,
/// row by row under both constructions, with the agreement counted.
pub(crate) fn plan_comparison(tasks: &[PlanComparison]) -> String {
    let mut s = String::new();
    let cell = |c: &SummaryRow, f: &dyn Fn(&SummaryRow) -> String| {
        if c.status == Some(Status::Failed) {
            "failed".into()
        } else {
            f(c)
        }
    };
    let value = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let error = |x: Option<super::format::Sci>| x.map_or(f64::NAN, |v| v.0);
    for t in tasks {
        let _ = writeln!(
            s,
            "## {}: the avoidance maneuver (`plan`)
",
            t.robot
        );
        let _ = writeln!(
            s,
            "Limit is the maneuver's peak C4/C9 (the rate limit after the halving rule, or the \
             halves' matched peak where it is not reached); Start and End are θA9 (°); closure \
             errors are the maneuver's largest, in 10⁻⁶ m and 10⁻⁶ °.\n"
        );
        let _ = writeln!(
            s,
            "| δ (°) | Limit paper | tcp | pivot | Start paper | tcp | pivot | End paper | tcp | \
             pivot | pos. paper | tcp | pivot | angle paper | tcp | pivot |"
        );
        let _ = writeln!(s, "|{}", "---|".repeat(16));
        let (mut rows, mut sign, mut equal_through, mut through, mut below) = (0, 0, 0, 0, 0);
        for ((a, b), p) in t.tcp.iter().zip(&t.pivot).zip(&t.paper) {
            let Some(p) = p else { continue };
            rows += 1;
            if a.status != Some(Status::Failed) {
                let limit = value(a.limit_c4_per_c9);
                if limit.signum() == p.limit_c4_c9.signum() {
                    sign += 1;
                }
                if p.actual_path == PathClass::Through {
                    through += 1;
                    if limit == p.limit_c4_c9 {
                        equal_through += 1;
                    }
                }
                // the paper prints three decimals: its 0.000 is anything below 0.0005
                if error(a.closure_position_um) <= p.closure_position_um + PRINTED_HALF_UNIT
                    && error(a.closure_angle_udeg) <= p.closure_angle_udeg + PRINTED_HALF_UNIT
                {
                    below += 1;
                }
            }
            let lim = |v: &SummaryRow| format!("{:.3}", value(v.limit_c4_per_c9));
            let st = |v: &SummaryRow| format!("{:.3}", value(v.start_theta9_deg));
            let en = |v: &SummaryRow| format!("{:.3}", value(v.end_theta9_deg));
            let pos = |v: &SummaryRow| format!("{:.1e}", error(v.closure_position_um));
            let ang = |v: &SummaryRow| format!("{:.1e}", error(v.closure_angle_udeg));
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {} | {} | {:.3} | {} | {} |",
                p.deflection_deg,
                p.limit_c4_c9,
                cell(a, &lim),
                cell(b, &lim),
                p.avoid_start_deg,
                cell(a, &st),
                cell(b, &st),
                p.avoid_end_deg,
                cell(a, &en),
                cell(b, &en),
                p.closure_position_um,
                cell(a, &pos),
                cell(b, &pos),
                p.closure_angle_udeg,
                cell(a, &ang),
                cell(b, &ang),
            );
        }
        let _ = writeln!(
            s,
            "\nUnder `tcp`: the Limit's sign as the paper's on {sign} of {rows} rows; the Limit \
             equal to the paper's on {equal_through} of the paper's {through} through rows; both \
             closure errors at or below the paper's (to its three printed decimals) on {below} \
             of {rows} rows.\n"
        );
    }
    s
}
