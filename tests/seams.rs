//! Seams in the cell's coordinates (DESIGN 15): an arc given in base-frame coordinates that is
//! the paper's construction reproduces the deflection case's trajectory; straight-line seams
//! near the singularity are planned and checked by forward kinematics of the robot model,
//! independently of the planner.

mod common;

use common::{plan_task_cases as plan_all, repo_file, write_task};
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};
use wristcross::case::plan_case;
use wristcross::kinematics::joints::J5;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::RobotModel;
use wristcross::task::parse_task;

const ROBOTS: [&str; 2] = ["urdf/ma1400.urdf", "urdf/m710ic50e.urdf"];

/// The paper's `tcp` construction at deflection `deg` written as an arc in the root frame, from
/// the robot's forward kinematics at its reference posture (DESIGN 3.1, 3.3): the TCP, the tool
/// direction ω6 and ω5 there, ω7 = ω6 × ω5; the tilt by δ about ω7 through the TCP; the pivot
/// `pivot` beyond the TCP along the tilted tool direction; the pivot axis along the tilted ω5,
/// negated for the seam's sense (θ9 grows in the right-hand sense about the seam's direction).
fn paper_arc(model: &RobotModel, deg: f64, pivot: f64) -> (Point3<f64>, Vector3<f64>) {
    let x = model.robot.tcp_frame(&model.reference);
    let w6 = x.rotation * Vector3::z();
    let w5 = model.robot.joint_screws(&model.reference)[J5].w;
    let w7 = Unit::new_normalize(w6.cross(&w5));
    let tilt = UnitQuaternion::from_axis_angle(&w7, deg.to_radians());
    let tcp = Point3::from(x.translation.vector);
    (tcp + tilt * w6 * pivot, -(tilt * w5))
}

fn v3(v: &Vector3<f64>) -> String {
    format!("[{:.17e}, {:.17e}, {:.17e}]", v.x, v.y, v.z)
}

#[test]
fn the_paper_construction_as_an_arc_reproduces_the_deflection_case() {
    for urdf in ROBOTS {
        let model = RobotModel::load(&LoadOptions::file(&repo_file(urdf))).unwrap();
        let mut cases = String::from("cases:\n");
        for deg in [-8.0, -1.0, 0.5, 4.0] {
            let (p, a) = paper_arc(&model, deg, 0.3);
            cases += &format!(
                "  - {{name: d{deg}, deflection: {deg}}}\n  - name: a{deg}\n    seam: {{arc: \
                 {{pivot_point: {}, pivot_direction: {}}}}}\n",
                v3(&p.coords),
                v3(&a)
            );
        }
        let plans = plan_all(urdf, &cases);
        for pair in plans.chunks(2) {
            let ((dn, d), (an, a)) = (&pair[0], &pair[1]);
            assert_eq!(d.samples.len(), a.samples.len(), "{urdf} {dn} vs {an}");
            let mut worst = 0.0f64;
            for (x, y) in d.samples.iter().zip(&a.samples) {
                worst = worst.max((x.time_s - y.time_s).abs());
                for j in 0..9 {
                    worst = worst.max((x.q[j] - y.q[j]).abs());
                }
                for j in 0..6 {
                    worst = worst.max((x.joints_rad[j] - y.joints_rad[j]).abs());
                }
            }
            assert!(worst < 1e-9, "{urdf} {dn} vs {an}: {worst:e}");
            let eq = a.equivalent_deflection_rad.expect("equivalent deflection");
            let want = d.equivalent_deflection_rad.unwrap();
            assert!((eq - want).abs() < 1e-9, "{urdf} {an}: {eq} vs {want}");
            eprintln!(
                "{urdf} {dn}: {} samples, worst difference {worst:e}",
                d.samples.len()
            );
        }
    }
}

/// A straight line through the reference TCP along the paper arc's tangent there, the tool
/// held at the reference direction tilted by `deg` about ω7 (the `tcp` construction's tool at
/// θ9 = 0), `half` m either side.
fn line_near(model: &RobotModel, deg: f64, half: f64) -> (Point3<f64>, Point3<f64>, Vector3<f64>) {
    let x = model.robot.tcp_frame(&model.reference);
    let w6 = x.rotation * Vector3::z();
    let w5 = model.robot.joint_screws(&model.reference)[J5].w;
    let w7 = Unit::new_normalize(w6.cross(&w5));
    let tilt = UnitQuaternion::from_axis_angle(&w7, deg.to_radians());
    let tool = tilt * w6;
    let along = (tilt * w5).cross(&tool).normalize();
    let tcp = Point3::from(x.translation.vector);
    (tcp - along * half, tcp + along * half, tool)
}

/// Straight lines on both robots whose equivalent deflection is within 1°, 0.1° and 0.01° of
/// the singularity, on both sides: every case planned; at every sample, by forward kinematics of
/// the robot model from the sampled joint angles alone, the TCP on the line (within its ends)
/// to 1e-6 m and the tool within |θ7| of the line's tool direction; joint 4's rate and
/// acceleration from finite differences of the samples within the limits.
#[test]
fn straight_lines_near_the_singularity_are_planned_and_checked_by_forward_kinematics() {
    let (rate_limit, accel_limit, c9) = (48.0, 5000.0, 0.25);
    for urdf in ROBOTS {
        let model = RobotModel::load(&LoadOptions::file(&repo_file(urdf))).unwrap();
        let mut cases = format!(
            "traversal_rate: {c9}\nrate_limit: {rate_limit}\nacceleration_limit: {accel_limit}\ncases:\n"
        );
        let targets = [-1.0, -0.1, -0.01, 0.01, 0.1, 1.0];
        let mut lines = Vec::new();
        for deg in targets {
            // the tilt a little inside the target: the equivalent deflection differs from it by
            // under 0.1 % on these robots
            let (s, e, t) = line_near(&model, 0.98 * deg, 0.15);
            cases += &format!(
                "  - name: l{deg}\n    seam: {{line: {{start: {}, end: {}, tool_direction: {}}}}}\n",
                v3(&s.coords),
                v3(&e.coords),
                v3(&t)
            );
            lines.push((s, e, t));
        }
        let plans = plan_all(urdf, &cases);
        for ((name, p), (deg, (s, e, t))) in plans.iter().zip(targets.iter().zip(&lines)) {
            let eq = p
                .equivalent_deflection_rad
                .expect("equivalent deflection")
                .to_degrees();
            assert!(
                eq.abs() <= deg.abs() && eq.abs() >= 0.9 * deg.abs() && eq * deg > 0.0,
                "{urdf} {name}: equivalent deflection {eq}° for a target of {deg}°"
            );
            let len = (e - s).norm();
            let u = (e - s) / len;
            let (mut off_line, mut beyond, mut tilt_excess, mut peak_tilt) =
                (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for x in &p.samples {
                let frame = model.robot.tcp_frame(&x.joints_rad);
                let tcp = Point3::from(frame.translation.vector);
                let along = (tcp - s).dot(&u);
                off_line = off_line.max(((tcp - s) - u * along).norm());
                beyond = beyond.max(-along).max(along - len);
                let tool = frame.rotation * Vector3::z();
                let angle = tool.cross(t).norm().atan2(tool.dot(t));
                tilt_excess =
                    tilt_excess.max(angle - x.q[wristcross::kinematics::joints::J7].abs());
                peak_tilt = peak_tilt.max(angle);
            }
            assert!(
                off_line < 1e-6,
                "{urdf} {name}: TCP {off_line:e} m off the line"
            );
            assert!(
                beyond < 1e-9,
                "{urdf} {name}: TCP {beyond:e} m beyond the line's ends"
            );
            assert!(
                tilt_excess < 1e-9,
                "{urdf} {name}: tool {tilt_excess:e} rad beyond |θ7|"
            );
            // the reported peak tilt bounds the tool's, and it is the least maximum θ7* to
            // within 0.1 % (a seam's maneuver may pass a little above it: DESIGN 15.5)
            let peak = p.peak_deviation_reached;
            assert!(
                peak_tilt <= peak + 1e-9,
                "{urdf} {name}: tilt {peak_tilt} above the reported {peak}"
            );
            assert!(
                (peak - p.deviation().abs()).abs() <= 1e-3 * p.deviation().abs() + 1e-12,
                "{urdf} {name}: peak tilt {peak} vs θ7* {}",
                p.deviation()
            );
            // finite differences: a secant never exceeds the peak rate, a second difference
            // never exceeds the peak acceleration (both are averages of them)
            let (mut rate, mut accel) = (0.0f64, 0.0f64);
            for w in p.samples.windows(3) {
                let h = w[1].time_s - w[0].time_s;
                let d1 = (w[1].joints_rad[3] - w[0].joints_rad[3]) / h;
                rate = rate.max(d1.abs());
                if w.iter()
                    .all(|x| x.segment == wristcross::method::Segment::Avoid)
                {
                    let d2 = (w[2].joints_rad[3] - 2.0 * w[1].joints_rad[3] + w[0].joints_rad[3])
                        / (h * h);
                    accel = accel.max(d2.abs());
                }
            }
            assert!(
                rate <= rate_limit * c9 * (1.0 + 1e-9),
                "{urdf} {name}: joint-4 rate {rate}"
            );
            assert!(
                accel <= accel_limit * c9 * c9 * (1.0 + 1e-6),
                "{urdf} {name}: joint-4 acceleration {accel}"
            );
            eprintln!(
                "{urdf} {name}: equivalent {eq:.6}°, deviation {:.6}°, peak tilt {:.6}°, {:?}, {} samples, TCP off the line {off_line:.1e} m, joint 4 ≤ {rate:.3} rad/s, ≤ {accel:.1} rad/s²",
                p.deviation().to_degrees(),
                peak_tilt.to_degrees(),
                p.class,
                p.samples.len()
            );
        }
    }
}

/// The `pivot` construction (the tilt about the pivot: the TCP circle moves) as an arc of radius
/// `pivot` about the tilted ω5 through the pivot point, which the tilt leaves in place.
#[test]
fn the_pivot_construction_as_an_arc_with_its_radius_reproduces_the_deflection_case() {
    for urdf in ROBOTS {
        let model = RobotModel::load(&LoadOptions::file(&repo_file(urdf))).unwrap();
        let x = model.robot.tcp_frame(&model.reference);
        let w6 = x.rotation * Vector3::z();
        let w5 = model.robot.joint_screws(&model.reference)[J5].w;
        let w7 = Unit::new_normalize(w6.cross(&w5));
        let pivot = Point3::from(x.translation.vector) + w6 * 0.3;
        let mut cases = String::from("tilt_about: pivot\ncases:\n");
        for deg in [-4.0, 2.0] {
            let a = -(UnitQuaternion::from_axis_angle(&w7, f64::to_radians(deg)) * w5);
            cases += &format!(
                "  - {{name: d{deg}, deflection: {deg}}}\n  - name: a{deg}\n    seam: {{arc: \
                 {{pivot_point: {}, pivot_direction: {}, radius: 0.3}}}}\n",
                v3(&pivot.coords),
                v3(&a)
            );
        }
        for pair in plan_all(urdf, &cases).chunks(2) {
            let ((dn, d), (an, a)) = (&pair[0], &pair[1]);
            assert_eq!(d.samples.len(), a.samples.len(), "{urdf} {dn} vs {an}");
            let worst = d
                .samples
                .iter()
                .zip(&a.samples)
                .flat_map(|(x, y)| (0..9).map(move |j| (x.q[j] - y.q[j]).abs()))
                .fold(0.0f64, f64::max);
            assert!(worst < 1e-9, "{urdf} {dn} vs {an}: {worst:e}");
        }
    }
}

/// An arc with `from` and `to` is covered from `from` to `to` exactly: the first sample at
/// `from`, the last within one sample period of `to`, θ9 rising; the TCP, by forward
/// kinematics, on the arc's circle about the pivot axis.
#[test]
fn an_arc_with_from_and_to_covers_exactly_that_part() {
    let urdf = ROBOTS[1];
    let model = RobotModel::load(&LoadOptions::file(&repo_file(urdf))).unwrap();
    let (p, a) = paper_arc(&model, 3.0, 0.3);
    let cases = format!(
        "cases:\n  - name: part\n    seam: {{arc: {{pivot_point: {}, pivot_direction: {}, from: \
         -12, to: 20}}}}\n",
        v3(&p.coords),
        v3(&a)
    );
    let plans = plan_all(urdf, &cases);
    let s = &plans[0].1.samples;
    let first = s[0].theta9_paper_rad().to_degrees();
    let last = s[s.len() - 1].theta9_paper_rad().to_degrees();
    // C9 = 1 rad/s and 1 ms samples: 0.0573° of θ9 per sample
    assert!((first + 12.0).abs() < 1e-9, "first sample at {first}°");
    assert!(
        last <= 20.0 + 1e-9 && last > 20.0 - 0.06,
        "last sample at {last}°"
    );
    assert!(s.windows(2).all(|w| w[1].q[8] > w[0].q[8]), "θ9 rises");
    let u = a.normalize();
    let radius = |q: &[f64; 6]| {
        let t = model.robot.tcp_point(q) - p;
        (t - u * t.dot(&u)).norm()
    };
    let r0 = radius(&model.reference);
    let worst = s
        .iter()
        .map(|x| (radius(&x.joints_rad) - r0).abs())
        .fold(0.0f64, f64::max);
    assert!((r0 - 0.3).abs() < 1e-12, "{r0}");
    assert!(worst < 1e-6, "TCP {worst:e} m off the circle");
}

/// A seam that does not contain its closest approach to the singularity, or is too short for
/// the maneuver, is a clear case error naming both spans; the other cases are still planned.
#[test]
fn seams_too_short_or_beside_the_singularity_fail_their_case_clearly() {
    let urdf = ROBOTS[1];
    let model = RobotModel::load(&LoadOptions::file(&repo_file(urdf))).unwrap();
    let (p, a) = paper_arc(&model, -2.0, 0.3);
    let (s, e, t) = line_near(&model, -2.0, 0.003);
    let cases = format!(
        "cases:\n  - name: beside\n    seam: {{arc: {{pivot_point: {}, pivot_direction: {}, \
         from: 10, to: 30}}}}\n  - name: short\n    seam: {{line: {{start: {}, end: {}, \
         tool_direction: {}}}}}\n  - {{name: fine, deflection: -2}}\n",
        v3(&p.coords),
        v3(&a),
        v3(&s.coords),
        v3(&e.coords),
        v3(&t)
    );
    let dir = tempfile::tempdir().unwrap();
    let path = write_task(&dir, urdf, &cases);
    let text = std::fs::read_to_string(&path).unwrap();
    let task = parse_task(&text, &path).unwrap();
    let out: Vec<_> = task
        .cases
        .iter()
        .map(|c| plan_case(&model, &task, c))
        .collect();
    let beside = out[0]
        .as_ref()
        .expect_err("beside the singularity")
        .to_string();
    assert!(
        beside.contains("closest approach") && beside.contains("10.000° to 30.000°"),
        "{beside}"
    );
    let short = out[1].as_ref().expect_err("too short").to_string();
    assert!(
        short.contains("beyond the part of the seam covered") && short.contains(" mm"),
        "{short}"
    );
    assert!(out[2].is_ok());
}

/// Seam keys are checked with the file, line and field named.
#[test]
fn bad_seams_are_refused_with_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let arc = "pivot_point: [0, 0, 1], pivot_direction: [0, 1, 0]";
    for (body, parts) in [
        (
            format!("cases:\n  - deflection: 1\n    seam: {{arc: {{{arc}}}}}\n"),
            vec!["task.yaml:3:5:", "cases[0]", "both `deflection` and `seam`"],
        ),
        (
            "cases:\n  - name: x\n    seam: {}\n".to_string(),
            vec![
                "task.yaml:4:11:",
                "cases[0].seam",
                "neither `arc` nor `line`",
            ],
        ),
        (
            "cases:\n  - seam: {arc: {pivot_point: [0, 0, 1], pivot_direction: [0, 0, 0]}}\n"
                .to_string(),
            vec![
                "task.yaml:3:59:",
                "cases[0].seam.arc.pivot_direction",
                "not all components zero",
            ],
        ),
        (
            format!("cases:\n  - seam: {{arc: {{{arc}, from: 5, to: -5}}}}\n"),
            vec!["cases[0].seam.arc.to", "an end above `from`"],
        ),
        (
            format!("cases:\n  - seam: {{arc: {{{arc}, from: 5}}}}\n"),
            vec!["cases[0].seam", "both `from` and `to`"],
        ),
        (
            "cases:\n  - seam: {line: {start: [1, 0, 1], end: [1, 0, 1]}}\n".to_string(),
            vec!["cases[0].seam.line.end", "at least 1e-9 m from `start`"],
        ),
        (
            "cases:\n  - seam: {line: {start: [1, 0, .nan], end: [1, 0, 1]}}\n".to_string(),
            vec!["cases[0].seam.line.start"],
        ),
        (
            format!("cases:\n  - seam: {{arc: {{{arc}, radius: -1}}}}\n"),
            vec!["cases[0].seam.arc.radius", "> 0 m"],
        ),
        (
            format!("cases:\n  - seam: {{arc: {{{arc}, angle: 3}}}}\n"),
            vec!["unknown field `angle`"],
        ),
    ] {
        let path = write_task(&dir, ROBOTS[0], &body);
        let text = std::fs::read_to_string(&path).unwrap();
        let e = parse_task(&text, &path).expect_err(&body).to_string();
        for part in parts {
            assert!(e.contains(part), "{part:?} missing from: {e}");
        }
    }
}

/// The shipped seam task through the CLI: every case planned, each row says its seam kind and
/// equivalent deflection (near the tilt of its tool for the lines), the line trajectories carry
/// θ9 as TCP travel in mm, and their TCP columns (the CSV's own forward kinematics) lie on the
/// line with the travel column equal to the distance along it from the θ9 = 0 point.
#[test]
fn the_shipped_seam_task_plans_every_case_and_says_what_each_column_holds() {
    let out = tempfile::tempdir().unwrap();
    common::wristcross()
        .args(["plan", "tasks/seams_ma1400.yaml", "--out"])
        .arg(out.path())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .assert()
        .success();
    let mut r = csv::Reader::from_path(out.path().join("summary.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |row: &csv::StringRecord, name: &str| {
        row[h.iter().position(|x| x == name).unwrap()].to_string()
    };
    let rows: Vec<_> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    for row in &rows {
        assert_eq!(col(row, "status"), "ok");
        assert_eq!(col(row, "deflection_deg"), "");
        let eq: f64 = col(row, "equivalent_deflection_deg").parse().unwrap();
        let name = col(row, "case");
        let (kind, near) = match name.as_str() {
            "arc_2deg" => ("arc", 2.0),
            "weld_up_1" => ("line", 0.0175f64.atan().to_degrees()),
            "weld_up_0.1" => ("line", 0.00175f64.atan().to_degrees()),
            _ => ("line", -0.0175f64.atan().to_degrees()),
        };
        assert_eq!(col(row, "seam"), kind, "{name}");
        // the MA1400's equivalent deflection differs from the tilt by its offset δ0 (< 0.01°)
        assert!((eq - near).abs() < 0.01, "{name}: {eq} vs {near}");
        if kind == "line" {
            assert_eq!(col(row, "start_theta9_deg"), "", "{name}");
            let traj = out.path().join(format!("{name}.csv"));
            let mut t = csv::Reader::from_path(traj).unwrap();
            let th = t.headers().unwrap().clone();
            assert_eq!(&th[2], "theta9_mm");
            assert!(th.iter().any(|c| c == "c4_per_c9_rad_per_m"));
            let at = |n: &str| th.iter().position(|x| x == n).unwrap();
            let (x, y, z, s9) = (at("tcp_x_m"), at("tcp_y_m"), at("tcp_z_m"), at("theta9_mm"));
            for rec in t.records().map(Result::unwrap) {
                let v = |i: usize| rec[i].parse::<f64>().unwrap();
                // the line runs along −x through (·, 1.57, 0.98); θ9 = 0 at x = −0.045
                let off = ((v(y) - 1.57).powi(2) + (v(z) - 0.98).powi(2)).sqrt();
                assert!(off < 1e-6, "{name}: TCP {off:e} m off the line");
                assert!(
                    (-(v(x) + 0.045) * 1e3 - v(s9)).abs() < 1e-6,
                    "{name}: travel"
                );
            }
        }
    }
}

/// An arc whose pivot axis passes through the reference TCP has no point nearest the TCP to
/// start from and no direction to aim the tool along (DESIGN 15.1): `plan` refuses it with the
/// task file, the line and the field, exit 2 and nothing written, where it used to plan a
/// circle of radius zero with the tool along an arbitrary normal of the axis. An axis 1 mm
/// away is accepted as a seam (it may still fail its case as too short a circle).
#[test]
fn an_arc_whose_pivot_axis_meets_the_reference_tcp_is_refused() {
    use predicates::prelude::*;
    let model = RobotModel::load(&LoadOptions::file(&repo_file(ROBOTS[0]))).unwrap();
    let tcp = model.robot.tcp_point(&model.reference);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let arc = |offset: f64| {
        format!(
            "output: {:?}\ncases:\n  - name: on_axis\n    seam: {{arc: {{pivot_point: {}, \
             pivot_direction: [0, 0, 1]}}}}\n",
            out.display().to_string(),
            v3(&Vector3::new(tcp.x + offset, tcp.y, tcp.z - 0.3)),
        )
    };
    let path = write_task(&dir, ROBOTS[0], &arc(0.0));
    common::wristcross()
        .args(["plan", "--summary-only"])
        .arg(&path)
        .assert()
        .code(wristcross::exit_codes::BAD_INPUT)
        .stderr(predicate::str::contains("task.yaml:5:31:"))
        .stderr(predicate::str::contains("cases[0].seam.arc.pivot_point"))
        .stderr(predicate::str::contains("from the reference TCP"));
    assert!(!out.exists(), "nothing is written for a refused task");
    let path = write_task(&dir, ROBOTS[0], &arc(1e-3));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut task = parse_task(&text, &path).unwrap();
    wristcross::task::resolve_postures(&mut task, &model).expect("an axis 1 mm away is a seam");
}

/// On a line seam θ9 is a length: a case that fails inside the series engine says where in
/// millimetres, not in degrees (DESIGN 15.3). The case: a line along the reference tool
/// direction through the reference TCP, where the least-maximum search's passive joints
/// (1, 2, 3, 7, 8 and the sliding joint 9) are singular at θ9 = 0.
#[test]
fn a_line_seam_failing_in_the_series_names_theta9_in_millimetres() {
    let model = RobotModel::load(&LoadOptions::file(&repo_file(ROBOTS[0]))).unwrap();
    let x = model.robot.tcp_frame(&model.reference);
    let tcp = Point3::from(x.translation.vector);
    let w6 = x.rotation * Vector3::z();
    let body = format!(
        "cases:\n  - name: along_tool\n    seam: {{line: {{start: {}, end: {}}}}}\n",
        v3(&(tcp - w6 * 0.2).coords),
        v3(&(tcp + w6 * 0.2).coords),
    );
    let dir = tempfile::tempdir().unwrap();
    let path = write_task(&dir, ROBOTS[0], &body);
    let text = std::fs::read_to_string(&path).unwrap();
    let task = parse_task(&text, &path).unwrap();
    let e = plan_case(&model, &task, &task.cases[0])
        .expect_err("a line along the tool axis")
        .to_string();
    let at = e
        .split("θ9 = ")
        .nth(1)
        .unwrap_or_else(|| panic!("no θ9 in: {e}"));
    let value = at.split_whitespace().next().unwrap();
    assert!(value.parse::<f64>().is_ok(), "{e}");
    assert!(at[value.len()..].starts_with(" mm"), "{e}");
    assert!(!at.starts_with(&format!("{value}°")), "{e}");
}
