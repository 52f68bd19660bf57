//! The text exporter: aligned tables and listings for the terminal. `analyze`'s table in the
//! shape of the paper's Tables 2/3 with the paper's values beside ours, `trace`'s one-line
//! summary per segment, and `inspect`'s listing of the chain and wrist.

use super::format::Sci;
use super::inspect::InspectReport;
use super::rows::{AnalysisRow, SummaryRow};
use crate::case::batch::Status;
use crate::kinematics::joints::{ratio_paper, theta9_paper, J9};
use crate::kinematics::wrist::WristClass;
use crate::method::trace::{Exit, Sample, Trace};
use crate::task::SeamKind;
use std::fmt::Write as _;

/// `x` with `decimals` decimals, never `-0.000` (a value that rounds to zero is `0.000`); `-`
/// for a value that is not finite.
pub fn fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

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
pub fn analyze_table(rows: &[AnalysisRow]) -> String {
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
pub fn plan_table(rows: &[SummaryRow]) -> String {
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
pub fn trace_summary(segments: &[Trace]) -> String {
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

/// `inspect`'s listing.
pub fn inspect_listing(r: &InspectReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "robot        {} ({})", r.robot, r.file);
    let _ = writeln!(s, "chain        {} -> {}", r.root_link, r.tip_link);
    let _ = writeln!(
        s,
        "  {:<3} {:<24} {:<11} {:<44} {:<22} {:<26}",
        "#",
        "joint",
        "type",
        "origin in the URDF: xyz (m) / rpy (rad)",
        "axis in the URDF",
        "limits (°), velocity (rad/s)"
    );
    for j in &r.chain {
        let num = j.number.map_or("-".to_string(), |n| n.to_string());
        let (o, q) = (j.origin_xyz_m, j.origin_rpy_rad);
        let origin = format!(
            "{} {} {} / {} {} {}",
            short(o[0]),
            short(o[1]),
            short(o[2]),
            short(q[0]),
            short(q[1]),
            short(q[2])
        );
        let axis = j.axis_xyz.map_or(String::new(), |a| {
            format!("{} {} {}", short(a[0]), short(a[1]), short(a[2]))
        });
        let limits = match (j.limits_deg, j.velocity_limit_rad_s) {
            (Some([lo, hi]), v) => format!(
                "{} .. {}{}",
                fixed(lo, 1),
                fixed(hi, 1),
                v.map_or(String::new(), |v| format!(", {}", fixed(v, 3)))
            ),
            (None, Some(v)) => format!("continuous, {}", fixed(v, 3)),
            (None, None) if j.number.is_some() => "continuous".into(),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "  {:<3} {:<24} {:<11} {:<44} {:<22} {:<26}",
            num, j.name, j.kind, origin, axis, limits
        );
    }
    let _ = writeln!(
        s,
        "axis lines at zero (root frame): a point (m) and the direction of each moving joint"
    );
    for j in r.chain.iter().filter(|j| j.number.is_some()) {
        let (p, a) = (j.position_m, j.axis.unwrap_or([0.0; 3]));
        let _ = writeln!(
            s,
            "  {} {:<24} ({:>8.4}, {:>8.4}, {:>8.4})  ({:>7.4}, {:>7.4}, {:>7.4})",
            j.number.unwrap_or(0),
            j.name,
            p[0],
            p[1],
            p[2],
            a[0],
            a[1],
            a[2]
        );
    }
    let w = &r.wrist;
    let _ = writeln!(s, "wrist        {}", r.wrist_description);
    match w.class {
        WristClass::Spherical => {}
        _ => {
            let _ = writeln!(
                s,
                "offset       {:.6} m ({:.6} m along the joint-5 axis, {:.6} m perpendicular)",
                w.offset_m, w.offset_along_j5_m, w.offset_perpendicular_j5_m
            );
        }
    }
    let _ = writeln!(
        s,
        "axis gaps    joint 4-5: {:.6} m, joint 5-6: {:.6} m",
        w.distance_j4_j5_m, w.distance_j5_j6_m
    );
    match r.theta5_parallel_deg {
        Some(t) => {
            let _ = writeln!(s, "ω4 ∥ ω6      at joint 5 = {t:.6}° (joints 1-4, 6 at 0)");
        }
        None => {
            let _ = writeln!(s, "ω4 ∥ ω6      at no joint-5 angle");
        }
    }
    let _ = writeln!(
        s,
        "tool         {:.6} m from the wrist point on the joint-6 axis to the TCP ({:.6} m beyond \
         the tip link)",
        r.tool_length_m, r.tool_beyond_tip_m
    );
    let d = r.tool_direction_at_zero;
    let t = r.tcp_at_zero_m;
    let _ = writeln!(
        s,
        "TCP at zero  ({:.4}, {:.4}, {:.4}) m, tool direction ({:.4}, {:.4}, {:.4})",
        t[0], t[1], t[2], d[0], d[1], d[2]
    );
    if let Some(p) = r.reference_posture.as_ref().filter(|p| p.given) {
        let angles: Vec<String> = p
            .joints_deg
            .iter()
            .map(|(n, a)| format!("{n}={}", fixed(*a, 4)))
            .collect();
        let _ = writeln!(
            s,
            "reference    {} (joint 5 at ω4 ∥ ω6; deg)",
            angles.join(" ")
        );
        let (t, d) = (p.tcp_m, p.tool_direction);
        let _ = writeln!(
            s,
            "TCP there    ({:.4}, {:.4}, {:.4}) m, tool direction ({:.4}, {:.4}, {:.4})",
            t[0], t[1], t[2], d[0], d[1], d[2]
        );
        let elbow = p
            .measures
            .elbow_deg
            .map_or("-".to_string(), |e| format!("{}°", fixed(e, 3)));
        let _ = writeln!(
            s,
            "arm          elbow angle {elbow} (180° stretched, 0° folded), joint-1 lever on the \
             wrist centre {:.4} m/rad",
            p.measures.shoulder_lever_m
        );
    }
    for w in r.reference_posture.iter().flat_map(|p| &p.warnings) {
        let _ = writeln!(s, "warning      {w}");
    }
    if let Some(v) = &r.virtual_loop {
        let _ = writeln!(
            s,
            "virtual joints at the reference posture (ω4 ∥ ω6), deflection {}°, tilt about {}, \
             pivot {} m beyond the TCP:",
            fixed(v.deflection_deg, 4),
            match v.tilt {
                crate::kinematics::closed_loop::TiltCentre::Tcp => "the TCP",
                crate::kinematics::closed_loop::TiltCentre::Pivot => "the pivot",
            },
            fixed(v.pivot_m, 4)
        );
        for j in &v.joints {
            let (p, a) = (j.point_m, j.axis);
            let _ = writeln!(
                s,
                "  {} through ({:>8.4}, {:>8.4}, {:>8.4}) along ({:>7.4}, {:>7.4}, {:>7.4})  {}",
                j.number, p[0], p[1], p[2], a[0], a[1], a[2], j.role
            );
        }
    }
    s
}

/// A number of the URDF as short as it reads: up to 7 decimals, trailing zeros trimmed.
fn short(x: f64) -> String {
    let s = format!("{:.7}", x + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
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
