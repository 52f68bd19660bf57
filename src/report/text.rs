//! The text exporter: aligned tables and listings for the terminal. `analyze`'s table in the
//! shape of the paper's Tables 2/3 with the paper's values beside ours, `trace`'s one-line
//! summary per segment, and `inspect`'s listing of the chain and wrist.

use super::view::{CaseView, PlanCaseView, TraceView};
use crate::commands::inspect::InspectReport;
use crate::kinematics::wrist::WristClass;
use crate::method::trace::Exit;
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

/// `analyze`'s table: one line per case, the paper's deviation, class and Limit beside ours
/// when the task has a reference. θ9sing is `-` where none was found (the CSV's
/// `sing_*_kind` says why) and the peak `unbounded` at a turning point.
pub fn analyze_table(cases: &[CaseView]) -> String {
    let mut s = String::new();
    let with_paper = cases.iter().any(|c| c.paper.is_some());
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
    for c in cases {
        let paper = match (&c.paper, with_paper) {
            (Some(p), _) => format!(
                " | {:>8} {:<12} {:>7}",
                fixed(p.deviation_deg, 3),
                p.actual_path,
                p.limit_c4_c9
            ),
            (None, true) => " |".to_string(),
            (None, false) => String::new(),
        };
        match &c.values {
            Ok(v) => {
                let f = |x: Option<f64>| x.map_or("-".to_string(), |v| fixed(v, 3));
                let limit = v.limit.map_or("-".into(), |l| format!("{l}"));
                let peak = if v.peak_ratio_paper.is_finite() {
                    fixed(v.peak_ratio_paper, 2)
                } else {
                    "unbounded".into()
                };
                let _ = writeln!(
                    s,
                    "{:<10} {:>9} {:>10}  {:<12} {:>9} {:>9} {:>9} {:>9} {:>10} {:>7}{paper}",
                    c.name,
                    fixed(c.deflection_deg, 3),
                    fixed(v.deviation_deg, 6),
                    v.class.to_string(),
                    fixed(v.theta9_ref_deg, 4),
                    fixed(v.theta4_ref_deg, 3),
                    f(v.theta9_sing_deg[0]),
                    f(v.theta9_sing_deg[1]),
                    peak,
                    limit,
                );
            }
            Err(e) => {
                let _ = writeln!(
                    s,
                    "{:<10} {:>9} FAILED: {e}",
                    c.name,
                    fixed(c.deflection_deg, 3)
                );
            }
        }
    }
    s
}

/// `plan`'s table in the shape of Table 2: deviation, class, Limit, Start, End and the closure
/// errors (10⁻⁶ m, 10⁻⁶ °), the paper's row beside ours where the task has a reference, and
/// under a case the URDF limits its trajectory exceeds.
pub fn plan_table(cases: &[PlanCaseView]) -> String {
    let mut s = String::new();
    let with_paper = cases.iter().any(|c| c.paper.is_some());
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
    for c in cases {
        let paper = match (&c.paper, with_paper) {
            (Some(p), _) => format!(
                " | {:>8} {:<11} {:>6} {:>6} {:>6} {:>7} {:>8}",
                fixed(p.deviation_deg, 3),
                p.actual_path,
                p.limit_c4_c9,
                fixed(p.avoid_start_deg, 1),
                fixed(p.avoid_end_deg, 1),
                fixed(p.closure_position_um, 3),
                fixed(p.closure_angle_udeg, 3)
            ),
            (None, true) => " |".to_string(),
            (None, false) => String::new(),
        };
        match &c.values {
            Ok(v) => {
                // a seam has no deflection: its equivalent one, marked `~`; a line's Start and
                // End are TCP travel in mm (DESIGN 15)
                let defl = if c.deflection_deg.is_finite() {
                    fixed(c.deflection_deg, 3)
                } else {
                    format!("~{}", fixed(v.equivalent_deflection_deg, 3))
                };
                let (start, end) = if c.seam == "line" {
                    let mm = |x: f64| format!("{}mm", fixed(x, 1));
                    (mm(v.travel_mm[0]), mm(v.travel_mm[2]))
                } else {
                    (fixed(v.start_theta9_deg, 3), fixed(v.end_theta9_deg, 3))
                };
                let _ = writeln!(
                    s,
                    "{:<12} {:>8} {:>9} {:<11} {:>8} {:>8} {:>8} {:>10.2e} {:>10.2e} {:>8} {:<10} {:<7}{paper}",
                    c.name,
                    defl,
                    fixed(v.deviation_deg, 4),
                    v.class.to_string(),
                    fixed(v.limit_c4_per_c9, 3),
                    start,
                    end,
                    v.closure_position_um,
                    v.closure_angle_udeg,
                    // rounded down: a speed printed here is within the limits too (DESIGN 14.2)
                    if v.highest_safe_speed_m_s.is_finite() {
                        format!("{:.4}", (v.highest_safe_speed_m_s * 1e4).floor() / 1e4)
                    } else {
                        "-".to_string()
                    },
                    v.binding_joint,
                    c.status,
                );
                for x in &v.violations {
                    let _ = writeln!(s, "{:<12}   beyond a URDF limit: {x}", "");
                }
            }
            Err(e) => {
                let _ = writeln!(
                    s,
                    "{:<12} {:>8} FAILED: {e}",
                    c.name,
                    fixed(c.deflection_deg, 3)
                );
            }
        }
    }
    s
}

/// `trace`'s summary: one line per segment.
pub fn trace_summary(t: &TraceView) -> String {
    let mut s = String::new();
    for (i, seg) in t.segments.iter().enumerate() {
        let first = seg.samples.first().map_or(f64::NAN, |x| x.theta9_deg);
        let last = seg.samples.last().map_or(f64::NAN, |x| x.theta9_deg);
        let max_c = seg
            .samples
            .iter()
            .map(|x| x.closure_position_m)
            .fold(0.0, f64::max);
        let max_r = seg
            .samples
            .iter()
            .map(|x| x.c4_per_c9.abs())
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
    use super::super::view::tests::synthetic_case_views;
    use super::*;

    /// The table's format, pinned on a synthetic report: columns, widths, the paper's values
    /// under headers of their own, absent and unbounded values, a failed case.
    #[test]
    fn analyze_table_snapshot() {
        let got = analyze_table(&synthetic_case_views());
        let want = "\
case           defl°    deviat°  actual path     θ9ref°    θ4ref°  θ9sing-°  θ9sing+°  peakC4/C9   limit |   p.dev° p.class      p.limit
t2_r01        -8.000  -7.996201  Through         1.6338     0.238     1.391     1.397       8.34       6 |   -9.476 Through            6
defl_4         4.000   4.000000  Reversal        1.6338     0.238    -3.250         -  unbounded       - |
bad           89.000 FAILED: least-maximum deviation (Section 3.2): it failed
";
        assert_eq!(got, want, "\n{got}");
    }
}
