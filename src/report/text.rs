//! The text exporter: aligned tables and listings for the terminal. `analyze`'s table in the
//! shape of the paper's Tables 2/3 with the paper's values beside ours, `trace`'s one-line
//! summary per segment, and `inspect`'s listing of the chain and wrist.

use super::format::{fixed, Sci};
use super::rows::{AnalysisRow, SummaryRow};
use crate::case::batch::Status;
use crate::kinematics::joints::{ratio_paper, theta9_paper, J9};
use crate::method::trace::{Exit, Sample, Trace};
use crate::task::SeamKind;
use std::fmt::Write as _;

/// [`fixed`] of a value that may be absent (`-`).
fn opt(x: Option<f64>, decimals: usize) -> String {
    x.map_or("-".into(), |v| fixed(v, decimals))
}

/// A number as Rust prints it (the shortest text that reads back), `-` where absent: the
/// paper's Limit and the halving rule's, which are whole or half numbers.
fn plain(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v}"))
}

/// `analyze`'s table: one line per case, the paper's deviation, class and Limit beside ours
/// when the task has a reference. θ9sing is `-` where none was found (the CSV's
/// `sing_*_kind` says why) and the peak `unbounded` at a turning point.
pub(crate) fn analyze_table(rows: &[AnalysisRow]) -> String {
    let mut s = String::new();
    let with_paper = rows.iter().any(|r| r.paper_actual_path.is_some());
    let paper_head = if with_paper {
        format!(" | {:>8} {:<12} {:>7}", "p.dev°", "p.class", "p.limit")
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "{:<10} {:>9} {:>10}  {:<12} {:>9} {:>9} {:>9} {:>9} {:>10} {:>7}{paper_head}",
        "case",
        "defl°",
        "deviat°",
        "actual path",
        "θ9ref°",
        "θ4ref°",
        "θ9sing-°",
        "θ9sing+°",
        "peakC4/C9",
        "limit"
    );
    for r in rows {
        let paper = match (r.paper_actual_path, with_paper) {
            (Some(class), _) => format!(
                " | {:>8} {:<12} {:>7}",
                opt(r.paper_deviation_deg, 3),
                class.to_string(),
                plain(r.paper_limit_c4_per_c9)
            ),
            (None, true) => " |".to_string(),
            (None, false) => String::new(),
        };
        if let Some(e) = &r.error {
            let _ = writeln!(
                s,
                "{:<10} {:>9} FAILED: {e}",
                r.case,
                fixed(r.deflection_deg, 3)
            );
            continue;
        }
        let peak = r
            .peak_actual_c4_per_c9
            .map_or("unbounded".into(), |p| fixed(p, 2));
        let _ = writeln!(
            s,
            "{:<10} {:>9} {:>10}  {:<12} {:>9} {:>9} {:>9} {:>9} {:>10} {:>7}{paper}",
            r.case,
            fixed(r.deflection_deg, 3),
            opt(r.deviation_deg, 6),
            r.actual_path.map_or(String::new(), |c| c.to_string()),
            opt(r.theta9_ref_deg, 4),
            opt(r.theta4_ref_deg, 3),
            opt(r.theta9_sing_before_deg, 3),
            opt(r.theta9_sing_after_deg, 3),
            peak,
            plain(r.limit_c4_per_c9_halving_rule),
        );
    }
    s
}

/// `plan`'s table in the shape of Table 2: deviation, class, Limit, Start, End and the closure
/// errors (10⁻⁶ m, 10⁻⁶ °), the paper's row beside ours where the task has a reference, and
/// under a case the URDF limits its trajectory exceeds.
pub(crate) fn plan_table(rows: &[SummaryRow]) -> String {
    let mut s = String::new();
    let with_paper = rows.iter().any(|r| r.paper_actual_path.is_some());
    let paper_head = if with_paper {
        format!(
            " | {:>8} {:<11} {:>6} {:>6} {:>6} {:>7} {:>8}",
            "p.dev°", "p.actual", "p.lim", "p.st°", "p.end°", "p.pos", "p.ang"
        )
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "{:<12} {:>8} {:>9} {:<11} {:>8} {:>8} {:>8} {:>10} {:>10} {:>8} {:<10} {:<7}{paper_head}",
        "case",
        "defl°",
        "deviat°",
        "actual",
        "limit",
        "start°",
        "end°",
        "pos 1e-6m",
        "ang 1e-6°",
        "safe m/s",
        "binds",
        "status"
    );
    for r in rows {
        let paper = match (r.paper_actual_path, with_paper) {
            (Some(class), _) => format!(
                " | {:>8} {:<11} {:>6} {:>6} {:>6} {:>7} {:>8}",
                opt(r.paper_deviation_deg, 3),
                class.to_string(),
                plain(r.paper_limit_c4_per_c9),
                opt(r.paper_start_theta9_deg, 1),
                opt(r.paper_end_theta9_deg, 1),
                opt(r.paper_closure_position_um, 3),
                opt(r.paper_closure_angle_udeg, 3)
            ),
            (None, true) => " |".to_string(),
            (None, false) => String::new(),
        };
        if r.status == Some(Status::Failed) {
            let _ = writeln!(
                s,
                "{:<12} {:>8} FAILED: {}",
                r.case,
                opt(r.deflection_deg, 3),
                r.reason
            );
            continue;
        }
        // a seam has no deflection: its equivalent one, marked `~`; a line's Start and End are
        // TCP travel in mm (DESIGN 15)
        let defl = match r.deflection_deg {
            Some(d) => fixed(d, 3),
            None => format!("~{}", opt(r.equivalent_deflection_deg, 3)),
        };
        let (start, end) = if r.seam == Some(SeamKind::Line) {
            let mm = |x: Option<f64>| format!("{}mm", opt(x, 1));
            (mm(r.start_travel_mm), mm(r.end_travel_mm))
        } else {
            (opt(r.start_theta9_deg, 3), opt(r.end_theta9_deg, 3))
        };
        let sci = |x: Option<Sci>| x.map_or(f64::NAN, |v| v.0);
        let _ = writeln!(
            s,
            "{:<12} {:>8} {:>9} {:<11} {:>8} {:>8} {:>8} {:>10.2e} {:>10.2e} {:>8} {:<10} {:<7}{paper}",
            r.case,
            defl,
            opt(r.deviation_deg, 4),
            r.actual_path.map_or(String::new(), |c| c.to_string()),
            opt(r.limit_c4_per_c9, 3),
            start,
            end,
            sci(r.closure_position_um),
            sci(r.closure_angle_udeg),
            // rounded down: a speed printed here is within the limits too (DESIGN 14.2)
            r.highest_safe_speed_m_s
                .map_or("-".into(), |v| format!("{:.4}", (v * 1e4).floor() / 1e4)),
            r.binding_joint.as_deref().unwrap_or(""),
            r.status.map_or(String::new(), |x| x.to_string()),
        );
        for x in &r.violations {
            let _ = writeln!(s, "{:<12}   beyond a URDF limit: {x}", "");
        }
    }
    s
}

/// `trace`'s summary: one line per segment.
pub(crate) fn trace_summary(segments: &[Trace]) -> String {
    let mut s = String::new();
    for (i, seg) in segments.iter().enumerate() {
        let theta9 = |x: &Sample| theta9_paper(x.q[J9]).to_degrees();
        let first = seg.samples.first().map_or(f64::NAN, theta9);
        let last = seg.samples.last().map_or(f64::NAN, theta9);
        let max_c = seg
            .samples
            .iter()
            .map(|x| x.closure.position_m)
            .fold(0.0, f64::max);
        let max_r = seg
            .samples
            .iter()
            .map(|x| ratio_paper(x.c4_per_c9).abs())
            .filter(|x| x.is_finite())
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "segment {}: θ9 {:.3}° -> {:.3}° ({}), {} steps, {} samples, peak |C4/C9| {:.2}, max closure {:.2e} m",
            i + 1,
            first,
            last,
            match seg.exit {
                Exit::End => "through to the far end",
                Exit::Start => "turns back: path reversal",
                Exit::Event => "stopped at a located singularity",
            },
            seg.steps,
            seg.samples.len(),
            max_r,
            max_c
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::super::rows::tests::synthetic_analysis_rows;
    use super::*;

    /// The table's format, pinned on a synthetic report: columns, widths, the paper's values
    /// under headers of their own, absent and unbounded values, a failed case.
    #[test]
    fn analyze_table_snapshot() {
        let got = analyze_table(&synthetic_analysis_rows());
        let want = "\
case           defl°    deviat°  actual path     θ9ref°    θ4ref°  θ9sing-°  θ9sing+°  peakC4/C9   limit |   p.dev° p.class      p.limit
t2_r01        -8.000  -7.996201  Through         1.6338     0.238     1.391     1.397       8.34       6 |   -9.476 Through            6
defl_4         4.000   4.000000  Reversal        1.6338     0.238    -3.250         -  unbounded       - |
bad           89.000 FAILED: least-maximum deviation (Section 3.2): it failed
";
        assert_eq!(got, want, "\n{got}");
    }
}
