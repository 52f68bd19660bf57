//! `wristcross trace` end to end: the CSV it writes is checked by forward kinematics of the
//! robot model (the TCP on the desired circle of joint 9), and the path shapes of the paper's
//! Figs. 4(a) (through) and of the 50E's reversal (Table 3) are recognised from the samples.

mod common;

use common::{repo_file as repo, wristcross};
use tempfile::TempDir;
use wristcross::kinematics::{line_distance, Screw};
use wristcross::kinematics::{ClosedLoop, TiltCentre};

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn col(&self, name_prefix: &str) -> usize {
        self.header
            .iter()
            .position(|h| h.starts_with(name_prefix))
            .unwrap_or_else(|| panic!("no column {name_prefix} in {:?}", self.header))
    }
    fn segments(&self) -> Vec<Vec<&Vec<f64>>> {
        let s = self.col("segment");
        let mut out: Vec<Vec<&Vec<f64>>> = Vec::new();
        for r in &self.rows {
            let k = r[s] as usize;
            if out.len() < k {
                out.push(Vec::new());
            }
            out[k - 1].push(r);
        }
        out
    }
}

fn run_trace(args: &[&str]) -> (Csv, String) {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("trace.csv");
    let assert = wristcross()
        .arg("trace")
        .args(args)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    let mut rdr = csv::Reader::from_path(&out).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows = rdr
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|c| c.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (Csv { header, rows }, stderr)
}

fn make_loop(urdf: &str, deflection_deg: f64) -> ClosedLoop {
    common::loop_of(urdf, deflection_deg, TiltCentre::Tcp)
}

/// Every sample's TCP, by forward kinematics of the URDF model from the CSV's joint angles,
/// lies on the desired circle: 0.3 m from the joint-9 axis, in its plane, at the angle θ9.
fn check_tcp_on_the_desired_path(csv: &Csv, lp: &ClosedLoop) {
    let names = lp.robot.joint_names();
    let cols: Vec<usize> = names.iter().map(|n| csv.col(&format!("{n}_deg"))).collect();
    let t9 = csv.col("theta9_deg");
    let axis = lp.joint9_line();
    for r in &csv.rows {
        let q: [f64; 6] = std::array::from_fn(|i| r[cols[i]].to_radians());
        let tcp = lp.robot.tcp_point(&q);
        let radius = line_distance(&axis, &Screw::line(&tcp, &axis.w));
        assert!((radius - 0.3).abs() < 1e-9, "TCP {radius} m from joint 9");
        // θ9 in the paper's sign, converted to the loop's (DESIGN 3.4)
        let desired = lp.desired_tcp(wristcross::kinematics::joints::theta9_loop(
            r[t9].to_radians(),
        ));
        assert!(
            (tcp - desired).norm() < 1e-9,
            "TCP off the desired point by {:e} m at θ9 = {}°",
            (tcp - desired).norm(),
            r[t9]
        );
    }
}

fn turning_points(seg: &[&Vec<f64>], col: usize) -> usize {
    let d: Vec<f64> = seg.windows(2).map(|w| w[1][col] - w[0][col]).collect();
    d.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
}

fn sign_changes(seg: &[&Vec<f64>], col: usize) -> usize {
    seg.windows(2)
        .filter(|w| w[0][col] * w[1][col] < 0.0)
        .count()
}

#[test]
fn ma1400_minus_8_is_a_through_path_on_both_branches() {
    let (csv, stderr) = run_trace(&[
        repo("urdf/ma1400.urdf").to_str().unwrap(),
        "--deflection",
        "-8",
        "--theta9",
        "-30:30",
    ]);
    let closure = csv.col("closure_position_m");
    assert!(
        csv.rows.iter().all(|r| r[closure] < 1e-9),
        "closure over 1e-9 m"
    );
    let lp = make_loop("urdf/ma1400.urdf", -8.0);
    check_tcp_on_the_desired_path(&csv, &lp);
    let segs = csv.segments();
    assert_eq!(segs.len(), 2, "two IK branches: {stderr}");
    let t9 = csv.col("theta9_deg");
    let t4 = csv.col("joint_4_r_deg");
    let ratio = csv.col("c4_per_c9");
    for seg in &segs {
        // through: θ9 monotone from one end of the interval to the other
        assert_eq!(turning_points(seg, t9), 0);
        let (a, b) = (seg[0][t9], seg[seg.len() - 1][t9]);
        assert!(((a - b).abs() - 60.0).abs() < 1e-9, "{a} -> {b}");
        // joint 4 turns through most of a half turn (Fig. 4(a))
        let span = seg.iter().map(|r| r[t4]).fold(f64::MIN, f64::max)
            - seg.iter().map(|r| r[t4]).fold(f64::MAX, f64::min);
        assert!(span > 120.0 && span < 200.0, "θ4 span {span}");
    }
    // DESIGN 4.5 (independent implementation): peak |dθ4/dθ9| 8.3 on the through path; with
    // θ9 in the paper's sign it is negative for a negative deflection, against the sign of the
    // paper's Limit (+6), the maneuver's own C4/C9 (DESIGN 3.4)
    let peak = csv
        .rows
        .iter()
        .map(|r| r[ratio])
        .filter(|x| x.is_finite())
        .fold(0.0_f64, |a, x| if x.abs() > a.abs() { x } else { a });
    assert!((peak + 8.3).abs() < 0.1, "peak C4/C9 {peak}");
}

#[test]
fn m710ic50e_plus_4_reverses_with_one_turning_point_and_one_theta5_sign_change() {
    let (csv, _) = run_trace(&[
        repo("urdf/m710ic50e.urdf").to_str().unwrap(),
        "--deflection",
        "4",
    ]);
    let closure = csv.col("closure_position_m");
    assert!(csv.rows.iter().all(|r| r[closure] < 1e-9));
    let lp = make_loop("urdf/m710ic50e.urdf", 4.0);
    check_tcp_on_the_desired_path(&csv, &lp);
    let t9 = csv.col("theta9_deg");
    let t5 = csv.col("joint_5_deg");
    let segs = csv.segments();
    assert_eq!(segs.len(), 2, "one reversal segment on each side");
    for seg in &segs {
        let (a, b) = (seg[0][t9], seg[seg.len() - 1][t9]);
        assert!(
            (a - b).abs() < 1e-9,
            "a reversal returns to its side: {a} -> {b}"
        );
        assert_eq!(turning_points(seg, t9), 1, "one θ9 turning point");
        assert_eq!(sign_changes(seg, t5), 1, "one θ5 sign change");
    }
}

#[test]
fn bad_trace_options_are_refused() {
    let urdf = repo("urdf/ma1400.urdf");
    for (args, needle) in [
        (vec!["--deflection", "2", "--theta9", "10:-10"], "--theta9"),
        (vec!["--deflection", "2", "--theta9", "a:3"], "--theta9"),
        (vec!["--deflection", "2", "--order", "0"], "--order"),
        (vec!["--deflection", "nan"], "--deflection"),
        (vec!["--deflection", "2", "--pivot", "-1"], "--pivot"),
    ] {
        let assert = wristcross()
            .arg("trace")
            .arg(&urdf)
            .args(&args)
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn unwritable_output_fails_with_code_3_and_leaves_nothing() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("missing-dir").join("t.csv");
    let assert = wristcross()
        .args([
            "trace",
            repo("urdf/ma1400.urdf").to_str().unwrap(),
            "--deflection",
            "-8",
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .code(3);
    let err = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    assert!(err.contains("cannot write"), "{err}");
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// The ROS-Industrial M-710iC/50 (joint-6 axis into the flange) at 2° over −5..5°: each branch
/// of the actual path is reported once, both running −5 → 5°, their wrists flipped
/// (θ4 half a turn apart, θ5 opposite) — not four segments of which two repeat the others
/// backwards with joint 6 rolled by a constant. By forward kinematics of the URDF model, every
/// sample's tool frame is the desired one, roll included.
#[test]
fn vendor_m710ic50_trace_reports_each_branch_once_with_its_roll() {
    let urdf = repo("tests/data/fanuc_m710ic50.urdf");
    let (csv, _) = run_trace(&[
        urdf.to_str().unwrap(),
        "--tool-length",
        "0.375",
        "--deflection",
        "2",
        "--theta9",
        "-5:5",
    ]);
    let segs = csv.segments();
    assert_eq!(segs.len(), 2, "one segment per branch");
    let (t9, j4, j5) = (
        csv.col("theta9_deg"),
        csv.col("joint_4"),
        csv.col("joint_5"),
    );
    for s in &segs {
        assert!((s[0][t9] + 5.0).abs() < 1e-9 && (s[s.len() - 1][t9] - 5.0).abs() < 1e-9);
    }
    let d4 = (segs[0][0][j4] - segs[1][0][j4]).rem_euclid(360.0);
    assert!((d4 - 180.0).abs() < 1e-6, "θ4 apart by {d4}°");
    assert!((segs[0][0][j5] + segs[1][0][j5]).abs() < 1e-6);
    // the whole tool frame from the joint columns, against the loop's desired frame
    let lp = common::loop_with_tool(
        "tests/data/fanuc_m710ic50.urdf",
        0.375,
        2.0,
        TiltCentre::Tcp,
    );
    let j1 = csv.col("joint_1");
    for r in &csv.rows {
        let q: [f64; 6] = std::array::from_fn(|i| r[j1 + i].to_radians());
        let x = lp.robot.tcp_frame(&q);
        let d = lp.desired_frame(r[t9].to_radians());
        let e = x.inverse() * d;
        assert!(
            e.rotation.angle() < 1e-8,
            "{:e} rad at θ9 = {}",
            e.rotation.angle(),
            r[t9]
        );
        assert!(e.translation.vector.norm() < 1e-8);
    }
}
