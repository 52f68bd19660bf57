//! `wristcross plan TASK --out DIR` on the real binary: the files it writes and their format,
//! every trajectory sample checked by forward kinematics of the URDF model from the CSV's own
//! joint angles (the TCP on the desired circle, the tool within |θ7| of its desired direction,
//! the TCP columns the model's), exit codes for a failing case, for URDF joint limits exceeded
//! and for bad input.

mod common;

use common::Csv;

use common::{loop_of, wristcross, write_task};
use std::collections::HashMap;
use tempfile::TempDir;
use wristcross::exit_codes;
use wristcross::kinematics::joints::theta9_loop;
use wristcross::kinematics::TiltCentre;

fn task(dir: &TempDir, body: &str) -> std::path::PathBuf {
    write_task(dir, "urdf/ma1400.urdf", body)
}

#[test]
fn plan_writes_a_summary_and_trajectories_that_forward_kinematics_confirms() {
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.1\nwindow: 20\nsample_period: 0.01\ncases:\n  - {deflection: -8}\n  \
         - {deflection: 2}\n  - {name: far, deflection: -45}\n",
    );
    let out = dir.path().join("out");
    // one case beyond reach fails; the others are planned and written all the same
    let a = wristcross()
        .args(["plan", t.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .assert()
        .code(exit_codes::CASES_FAILED);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(stderr.contains("error: case far"), "{stderr}");
    let summary = Csv::read(&out.join("summary.csv"));
    assert_eq!(summary.rows.len(), 3);
    let status: HashMap<String, String> = summary
        .rows
        .iter()
        .map(|r| (r[0].clone(), r[summary.col("status")].clone()))
        .collect();
    assert_eq!(status["defl_-8"], "ok");
    assert_eq!(status["defl_2"], "ok");
    assert_eq!(status["far"], "failed");
    assert!(!out.join("far.csv").exists());
    for (i, name, defl) in [(0, "defl_-8", -8.0), (1, "defl_2", 2.0)] {
        let tr = Csv::read(&out.join(format!("{name}.csv")));
        let lp = loop_of("urdf/ma1400.urdf", defl, TiltCentre::Tcp);
        let names = lp.robot.joint_names();
        let mut expected = vec!["time_s", "segment", "theta9_deg"]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
        expected.extend(names.iter().map(|n| format!("{n}_deg")));
        expected
            .extend(["theta7_deg", "c4_per_c9", "joint4_acceleration_rad_s2"].map(String::from));
        expected.extend(names.iter().map(|n| format!("{n}_rate_rad_s")));
        expected.extend(["tcp_x_m", "tcp_y_m", "tcp_z_m"].map(String::from));
        assert_eq!(tr.header, expected);
        // the samples: every 10 ms, the segments in order before → avoid → after, the
        // duration 2 × 20° of θ9 at 0.1 rad/s
        let n = tr.rows.len();
        let duration = tr.num(n - 1, "time_s");
        assert!(
            (duration - 40f64.to_radians() / 0.1).abs() < 0.01,
            "{duration} s"
        );
        let segs: Vec<&str> = tr.rows.iter().map(|r| r[1].as_str()).collect();
        let order = |s: &str| {
            ["before", "avoid", "after"]
                .iter()
                .position(|x| *x == s)
                .unwrap()
        };
        assert!(segs.windows(2).all(|w| order(w[0]) <= order(w[1])));
        assert!(segs.contains(&"avoid") && segs[0] == "before" && segs[n - 1] == "after");
        let (mut worst_tcp, mut worst_tool, mut worst_fk) = (0.0_f64, 0.0_f64, 0.0_f64);
        for k in 0..n {
            assert!((tr.num(k, "time_s") - 0.01 * k as f64).abs() < 1e-9);
            let q: [f64; 6] =
                std::array::from_fn(|j| tr.num(k, &format!("{}_deg", names[j])).to_radians());
            let x = lp.robot.tcp_frame(&q);
            let theta9 = theta9_loop(tr.num(k, "theta9_deg").to_radians());
            let d = lp.desired_frame(theta9);
            worst_tcp = worst_tcp.max((x.translation.vector - d.translation.vector).norm());
            let z = nalgebra::Vector3::z();
            let (a, b) = (x.rotation * z, d.rotation * z);
            let tool = a.cross(&b).norm().atan2(a.dot(&b));
            let theta7 = tr.num(k, "theta7_deg").to_radians();
            worst_tool = worst_tool.max((tool - theta7.abs()).abs());
            let tcp = [
                tr.num(k, "tcp_x_m"),
                tr.num(k, "tcp_y_m"),
                tr.num(k, "tcp_z_m"),
            ];
            worst_fk = worst_fk.max(
                (0..3)
                    .map(|j| (tcp[j] - x.translation.vector[j]).abs())
                    .fold(0.0, f64::max),
            );
        }
        // the CSV's angles carry ten decimals of a degree (2e-12 rad): the TCP follows to 1e-9
        assert!(
            worst_tcp < 1e-9,
            "{name}: TCP off the desired path by {worst_tcp:e} m"
        );
        assert!(
            worst_tool < 1e-9,
            "{name}: tool angle vs |θ7| {worst_tool:e} rad"
        );
        assert!(worst_fk < 1e-9, "{name}: TCP columns vs FK {worst_fk:e} m");
        // the summary row: the maneuver's θ9 range inside the trajectory's, Limit within the
        // rate limit, closure errors tiny
        let start = summary.num(i, "start_theta9_deg");
        let end = summary.num(i, "end_theta9_deg");
        assert!(start < end);
        let avoid: Vec<f64> = (0..n)
            .filter(|&k| tr.rows[k][1] == "avoid")
            .map(|k| tr.num(k, "theta9_deg"))
            .collect();
        assert!(avoid.iter().all(|&t| t >= start - 1e-9 && t <= end + 1e-9));
        assert!(summary.num(i, "limit_c4_per_c9").abs() <= 48.0);
        assert!(summary.num(i, "closure_position_1e-6_m") < 1e-3);
    }
}

#[test]
fn a_trajectory_beyond_a_urdf_velocity_limit_is_marked_and_exits_5() {
    // at C9 = 1 rad/s the paper's rate limit C4/C9 = 48 asks joint 4 for 48 rad/s, beyond the
    // MA1400's 7.16 rad/s
    let dir = TempDir::new().unwrap();
    let t = task(&dir, "traversal_rate: 1\ncases:\n  - {deflection: -1}\n");
    let out = dir.path().join("out");
    let a = wristcross()
        .args(["plan", t.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .assert()
        .code(exit_codes::LIMITS_EXCEEDED);
    let stdout = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    assert!(
        stdout.contains("joint_4_r velocity") && stdout.contains("rad/s"),
        "{stdout}"
    );
    let summary = Csv::read(&out.join("summary.csv"));
    assert_eq!(summary.rows[0][summary.col("status")], "limits");
    let reason = &summary.rows[0][summary.col("reason")];
    assert!(
        reason.contains("joint_4_r velocity") && reason.contains("at t = "),
        "{reason}"
    );
    // the trajectory is written all the same, and its samples do exceed the limit
    let tr = Csv::read(&out.join("defl_-1.csv"));
    let peak = (0..tr.rows.len())
        .map(|k| tr.num(k, "joint_4_r_rate_rad_s").abs())
        .fold(0.0, f64::max);
    assert!(peak > 7.1558499, "{peak}");
}

#[test]
fn plan_refuses_a_missing_task_with_exit_2() {
    let dir = TempDir::new().unwrap();
    let missing = dir.path().join("missing.yaml");
    let a = wristcross()
        .args(["plan", missing.to_str().unwrap()])
        .assert()
        .code(exit_codes::BAD_INPUT);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(stderr.contains("missing.yaml"), "{stderr}");
    assert!(!dir.path().join("out").exists());
}
