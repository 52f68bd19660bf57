//! `plan` with a TCP `speed`, the trajectory export (`--export`, the task's `export`) and the
//! controller conventions (`controller`), on the real binary (DESIGN 14): the export read back
//! with serde_json / serde_yaml reproduces the trajectory CSV's samples to the CSV's printed
//! precision, with a `controller` map its positions are sign · CSV + offset, and bad fields are
//! refused with the field and its line.

mod common;

use common::Csv;

use common::{wristcross, write_task};
use tempfile::TempDir;
use wristcross::exit_codes;

const NAMES: [&str; 6] = [
    "joint_1_s",
    "joint_2_l",
    "joint_3_u",
    "joint_4_r",
    "joint_5_b",
    "joint_6_t",
];

/// Half a unit of the CSV's last decimal (ten decimals), and the rounding of a conversion.
const CSV_HALF_UNIT: f64 = 0.5e-10;

/// The task body shared by the tests: one MA1400 case over a short window, 10 ms samples.
const BODY: &str = "window: 10\nsample_period: 0.01\ncases:\n  - {name: c, deflection: -8}\n";

fn run(dir: &TempDir, extra: &str, args: &[&str]) -> std::path::PathBuf {
    let t = write_task(dir, "urdf/ma1400.urdf", &format!("{extra}{BODY}"));
    let out = dir.path().join("out");
    let mut a = vec!["plan", t.to_str().unwrap(), "--out", out.to_str().unwrap()];
    a.extend_from_slice(args);
    let o = wristcross().args(&a).output().unwrap();
    assert!(
        matches!(o.status.code(), Some(0) | Some(5)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

/// Seconds of a ROS 2 Duration.
fn seconds(d: &serde_json::Value) -> f64 {
    d["sec"].as_f64().unwrap() + d["nanosec"].as_f64().unwrap() * 1e-9
}

/// Checks an export (as a JSON value) against the CSV: time within half a nanosecond (the
/// export's rounding) and half a CSV unit, positions `sign · csv + offset` (rad), velocities
/// `sign · csv`, each to the CSV's printed precision.
fn check_against_csv(jt: &serde_json::Value, csv: &Csv, sign: [f64; 6], offset_deg: [f64; 6]) {
    let names: Vec<&str> = jt["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(names, NAMES);
    assert_eq!(jt["header"]["frame_id"], "");
    let points = jt["points"].as_array().unwrap();
    assert_eq!(points.len(), csv.rows.len());
    assert!(points.len() > 100);
    for (k, p) in points.iter().enumerate() {
        let t = seconds(&p["time_from_start"]);
        assert!(
            (t - csv.num(k, "time_s")).abs() <= 0.5e-9 + CSV_HALF_UNIT + 1e-12,
            "point {k}: {t} s"
        );
        let pos = p["positions"].as_array().unwrap();
        let vel = p["velocities"].as_array().unwrap();
        assert_eq!((pos.len(), vel.len()), (6, 6));
        for j in 0..6 {
            let deg = csv.num(k, &format!("{}_deg", NAMES[j]));
            let want = sign[j] * deg + offset_deg[j];
            let got = pos[j].as_f64().unwrap().to_degrees();
            assert!(
                (got - want).abs() <= CSV_HALF_UNIT + 1e-12 * want.abs().max(1.0),
                "point {k} {}: {got}° against {want}°",
                NAMES[j]
            );
            let rate = csv.num(k, &format!("{}_rate_rad_s", NAMES[j]));
            let got = vel[j].as_f64().unwrap();
            assert!(
                (got - sign[j] * rate).abs() <= CSV_HALF_UNIT + 1e-15,
                "point {k} {}: {got} rad/s against {}",
                NAMES[j],
                sign[j] * rate
            );
        }
    }
}

#[test]
fn the_json_export_reproduces_the_csv_and_the_speed_sets_the_time_base() {
    let dir = TempDir::new().unwrap();
    let out = run(&dir, "speed: 0.02\n", &["--export", "json"]);
    let csv = Csv::read(&out.join("c.csv"));
    let text = std::fs::read_to_string(out.join("c.trajectory_urdf.json")).unwrap();
    let jt: serde_json::Value = serde_json::from_str(&text).unwrap();
    check_against_csv(&jt, &csv, [1.0; 6], [0.0; 6]);
    assert!(!out.join("c.trajectory_controller.json").exists());

    // the speed: 0.02 m/s along the TCP's circle of radius 0.3 m (the pivot), so C9 = 0.02 /
    // 0.3 rad/s and the 20° window lasts 20° / C9
    let summary = Csv::read(&out.join("summary.csv"));
    assert!((summary.num(0, "tcp_speed_m_s") - 0.02).abs() <= CSV_HALF_UNIT);
    let c9 = summary.num(0, "traversal_rate_rad_s");
    assert!((c9 - 0.02 / 0.3).abs() <= CSV_HALF_UNIT, "{c9}");
    let n = csv.rows.len();
    let end = csv.num(n - 1, "time_s");
    let duration = 20f64.to_radians() / (0.02 / 0.3);
    assert!(end <= duration && end > duration - 0.01, "{end} s");
    // and the CSV's TCP moves at it: chords of one sample period
    for k in 1..n {
        let d: f64 = ["tcp_x_m", "tcp_y_m", "tcp_z_m"]
            .iter()
            .map(|c| (csv.num(k, c) - csv.num(k - 1, c)).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (d / 0.01 - 0.02).abs() < 1e-6,
            "sample {k}: {} m/s",
            d / 0.01
        );
    }
    // the highest safe speed and its joint: at −8° joint 4 binds, on the maneuver's plateau
    // at the Limit C4/C9 (6 in Table 2), so the speed is joint 4's URDF velocity limit · 0.3 m
    // per radian of θ9 / Limit
    let safe = summary.num(0, "highest_safe_speed_m_s");
    let col = summary
        .header
        .iter()
        .position(|h| h == "binding_joint")
        .unwrap();
    assert_eq!(summary.rows[0][col], "joint_4_r");
    let lp = common::loop_of(
        "urdf/ma1400.urdf",
        -8.0,
        wristcross::kinematics::TiltCentre::Tcp,
    );
    let v4 = lp.robot.joints[3].limits.velocity.unwrap();
    let limit = summary.num(0, "limit_c4_per_c9").abs();
    assert!((limit - 6.0).abs() < 0.05, "{limit}");
    let want = v4 * 0.3 / limit;
    assert!(
        (safe - want).abs() <= 1e-8 * want,
        "{safe} m/s against {want}"
    );
}

#[test]
fn a_controller_map_gives_sign_times_urdf_plus_offset_in_yaml() {
    let dir = TempDir::new().unwrap();
    let map = "traversal_rate: 0.1\nexport: yaml\ncontroller:\n  joint_4_r: {sign: -1, offset: 90}\n  joint_1_s:\n    \
               offset: -10\n  joint_6_t: {sign: -1}\n";
    let out = run(&dir, map, &[]);
    let csv = Csv::read(&out.join("c.csv"));
    let path = out.join("c.trajectory_controller.yaml");
    assert!(
        !out.join("c.trajectory_urdf.yaml").exists(),
        "the file name says the convention"
    );
    let value: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(path).unwrap()).expect("the export is YAML");
    let jt: serde_json::Value = serde_json::to_value(value).unwrap();
    check_against_csv(
        &jt,
        &csv,
        [1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
        [-10.0, 0.0, 0.0, 90.0, 0.0, 0.0],
    );
    // --export json overrides the task's yaml
    let out = run(&dir, map, &["--export", "json"]);
    assert!(out.join("c.trajectory_controller.json").exists());
}

#[test]
fn without_an_export_only_the_csvs_are_written() {
    let dir = TempDir::new().unwrap();
    let out = run(&dir, "traversal_rate: 0.1\n", &[]);
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["c.csv", "summary.csv"]);
    let summary = Csv::read(&out.join("summary.csv"));
    assert!((summary.num(0, "traversal_rate_rad_s") - 0.1).abs() <= CSV_HALF_UNIT);
    assert!((summary.num(0, "tcp_speed_m_s") - 0.03).abs() <= CSV_HALF_UNIT);
}

/// `plan` refuses the task with exit code 2, writes nothing, and says each of `parts`.
fn refused(extra: &str, args: &[&str], parts: &[&str]) {
    let dir = TempDir::new().unwrap();
    let t = write_task(&dir, "urdf/ma1400.urdf", &format!("{extra}{BODY}"));
    let out = dir.path().join("out");
    let mut a = vec!["plan", t.to_str().unwrap(), "--out", out.to_str().unwrap()];
    a.extend_from_slice(args);
    let o = wristcross().args(&a).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(exit_codes::BAD_INPUT), "{err}");
    for p in parts {
        assert!(err.contains(p), "{p:?} missing from: {err}");
    }
    assert!(!out.exists(), "nothing is written");
}

#[test]
fn bad_speed_export_and_controller_fields_are_refused_at_their_line() {
    // the task file's line 1 is `robot:`
    refused(
        "traversal_rate: 0.1\nspeed: 0.02\n",
        &[],
        &["task.yaml:3:8:", "speed", "traversal_rate", "at most one"],
    );
    refused(
        "speed: -1\n",
        &[],
        &["task.yaml:2:8:", "speed", "-1 m/s", "> 0"],
    );
    refused(
        "speed: .nan\n",
        &[],
        &["task.yaml:2:8:", "speed", "not a finite"],
    );
    refused(
        "export: xml\n",
        &[],
        &["task.yaml:2:9:", "export", "`json`", "`yaml`"],
    );
    refused(
        "controller:\n  joint_4_r: {sign: 1}\n  joint_9: {offset: 3}\n",
        &[],
        &[
            "task.yaml:4:3:",
            "controller.joint_9",
            "no moving joint 'joint_9'",
            "joint_1_s, joint_2_l",
        ],
    );
    refused(
        "controller:\n  joint_4_r: {sign: 2}\n",
        &[],
        &[
            "task.yaml:3:21:",
            "controller.joint_4_r.sign",
            "expected 1 or -1",
        ],
    );
    refused(
        "controller:\n  joint_4_r:\n    offset: .inf\n",
        &[],
        &[
            "task.yaml:4:13:",
            "controller.joint_4_r.offset",
            "not a finite",
        ],
    );
    refused(
        "controller:\n  joint_4_r: {sign: -1}\n  joint_4_r: {offset: 1}\n",
        &[],
        &["task.yaml:4:3:", "controller.joint_4_r", "given twice"],
    );
    refused(
        "controller:\n  joint_4_r: {sign: -1, zero: 1}\n",
        &[],
        &["task.yaml:3:", "unknown field `zero`", "`offset`"],
    );
    refused("", &["--export", "xml"], &["--export", "json", "yaml"]);
}
