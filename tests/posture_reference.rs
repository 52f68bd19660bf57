//! Reference postures and root links (DESIGN 13; issue 10): inverse kinematics checked by
//! forward kinematics, joint 5 moved to ω4 ∥ ω6, the arm-singularity measures against geometry
//! worked by hand, the task's `posture:`/`root:` good and bad, a robot on a linear track planned
//! with `root:`, and the UR5 from its vendor URDF planned through a sweep at a bent elbow, every
//! trajectory sample checked by forward kinematics.

mod common;

use common::Csv;

use common::{repo_file, wristcross, write_task, Rng};
use nalgebra::{Point3, Vector3};
use tempfile::TempDir;
use wristcross::exit_codes;
use wristcross::kinematics::joints::theta9_loop;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Robot;
use wristcross::kinematics::{
    arm_measures, axes_4_6, check_limits, named_posture, nearest_parallel_theta5, reference_near,
    singularity_warnings, solve_tcp, PostureError,
};
use wristcross::kinematics::{LoopSetup, RobotModel, TiltCentre, DEFAULT_PIVOT_M};

const UR5: &str = "tests/data/ur5_robot.urdf";
const TOL: f64 = 1e-5;

fn ur5() -> Robot {
    let path = repo_file(UR5);
    Robot::load(&LoadOptions {
        tip: Some("tool0"),
        ..LoadOptions::file(&path)
    })
    .expect("the UR5 loads")
}

fn m710() -> Robot {
    let path = repo_file("urdf/m710ic50e.urdf");
    Robot::load(&LoadOptions::file(&path)).expect("the M-710iC/50E loads")
}

fn deg(q: [f64; 6]) -> [f64; 6] {
    q.map(f64::to_radians)
}

/// Angle between two unit vectors (rad), exact for small angles.
fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

#[test]
fn inverse_kinematics_reaches_the_tcp_and_direction_it_is_given() {
    // Targets made by forward kinematics of postures away from the arm's singularities; the
    // solver starts elsewhere (a perturbed seed), and its answer is checked by forward
    // kinematics again.
    let mut rng = Rng(7);
    for (label, robot, base) in [
        ("ur5", ur5(), deg([10.0, -80.0, 85.0, -30.0, 40.0, 0.0])),
        ("m710", m710(), deg([15.0, 10.0, -10.0, 20.0, -35.0, 0.0])),
    ] {
        for _ in 0..5 {
            let q: [f64; 6] = std::array::from_fn(|i| base[i] + 0.2 * rng.next());
            let x = robot.tcp_frame(&q);
            let p = Point3::from(x.translation.vector);
            // the direction is written unnormalised: the solver normalises it
            let u = x.rotation * Vector3::z() * 3.0;
            let seed: [f64; 6] = std::array::from_fn(|i| q[i] + 0.15 * rng.next());
            let s = solve_tcp(&robot, &p, &u, &seed).expect("reachable");
            let y = robot.tcp_frame(&s);
            let dp = (y.translation.vector - p.coords).norm();
            let du = angle(&(y.rotation * Vector3::z()), &u.normalize());
            assert!(dp < 1e-9, "{label}: TCP off by {dp:e} m");
            assert!(du < 1e-9, "{label}: direction off by {du:e} rad");
        }
    }
}

#[test]
fn a_tcp_out_of_reach_is_refused() {
    let robot = ur5();
    let e = solve_tcp(
        &robot,
        &Point3::new(3.0, 0.0, 0.5),
        &Vector3::z(),
        &[0.0, -1.0, 1.0, 0.0, 0.5, 0.0],
    )
    .expect_err("3 m is beyond the UR5's 0.85 m reach");
    assert!(matches!(e, PostureError::Unreachable { .. }), "{e:?}");
    let m = e.to_string();
    assert!(m.contains("no posture reaches TCP [3.0, 0.0, 0.5]"), "{m}");
}

#[test]
fn joint5_goes_to_the_nearest_angle_of_parallel_axes_4_and_6() {
    // The UR5's ω6 is ω4 at θ5 = 0 and −ω4 at θ5 = 180° (joint 5 perpendicular to both).
    let robot = ur5();
    for (given, expect, sign) in [
        (20.0, 0.0, 1.0),
        (-80.0, 0.0, 1.0),
        (100.0, 180.0, -1.0),
        (-170.0, -180.0, -1.0),
        // 360° would be nearer, but is beyond the URDF's limit of 6.2831853 rad (< 2π)
        (350.0, 180.0, -1.0),
        (-300.0, -180.0, -1.0),
    ] {
        let q = deg([30.0, -70.0, 80.0, -20.0, given, 45.0]);
        let r = reference_near(&robot, &q, TOL).unwrap();
        assert!(
            (r[4].to_degrees() - expect).abs() < 1e-9,
            "θ5 {given}° → {}°, expected {expect}°",
            r[4].to_degrees()
        );
        for i in [0, 1, 2, 3, 5] {
            assert_eq!(r[i], q[i], "joint {} must not move", i + 1);
        }
        let (w4, w6) = axes_4_6(&robot, &r);
        assert!((w6 - w4 * sign).norm() < 1e-12, "ω4 {w4}, ω6 {w6}");
    }
    // the M-710iC/50E: ω4 ∥ ω6 at θ5 = 0 (Table 1), whatever joints 1-4 and 6 are
    let robot = m710();
    let q = deg([40.0, 20.0, -30.0, 70.0, 12.0, -50.0]);
    let r = reference_near(&robot, &q, TOL).unwrap();
    assert!(r[4].abs() < 1e-9, "{}", r[4]);
    let (w4, w6) = axes_4_6(&robot, &r);
    assert!(w4.cross(&w6).norm() < 1e-12);
    assert_eq!(nearest_parallel_theta5(&robot, 0.0, TOL), Some(0.0));
}

#[test]
fn arm_measures_and_their_warnings() {
    let robot = ur5();
    // the URDF zero: upper arm and forearm in line, the elbow stretched
    let m = arm_measures(&robot, &[0.0; 6]);
    assert!((m.elbow_deg.unwrap() - 180.0).abs() < 1e-9, "{m:?}");
    let w = singularity_warnings(&robot, &[0.0; 6]);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("the elbow is stretched"), "{w:?}");
    // bent at a right angle: the measure is the joint angle, no warning
    let bent = deg([0.0, -90.0, 90.0, 0.0, 0.0, 0.0]);
    let m = arm_measures(&robot, &bent);
    assert!((m.elbow_deg.unwrap() - 90.0).abs() < 1e-9, "{m:?}");
    // the wrist centre 0.39225 m (the forearm) beyond the joint-1 axis, across the arm's plane
    assert!((m.shoulder_lever_m - 0.39225).abs() < 1e-9, "{m:?}");
    assert!(singularity_warnings(&robot, &bent).is_empty());
    // folded back to within 5° of itself
    let folded = deg([0.0, -90.0, 175.0, 0.0, 0.0, 0.0]);
    let m = arm_measures(&robot, &folded);
    assert!((m.elbow_deg.unwrap() - 5.0).abs() < 1e-9, "{m:?}");
    let w = singularity_warnings(&robot, &folded);
    assert!(w.iter().any(|s| s.contains("the elbow is folded")), "{w:?}");
    // the arm pointing straight up: stretched, and the wrist centre over the joint-1 axis
    let up = deg([0.0, -90.0, 0.0, 0.0, 0.0, 0.0]);
    let m = arm_measures(&robot, &up);
    // (to the rounding of the URDF's π/2, written 1.570796325: 2e-9 rad over 0.8 m)
    assert!(m.shoulder_lever_m < 1e-8, "{m:?}");
    let w = singularity_warnings(&robot, &up);
    assert!(
        w.iter().any(|s| s.contains("over the joint-1 axis")),
        "{w:?}"
    );
    assert!(w.iter().any(|s| s.contains("stretched")), "{w:?}");
}

#[test]
fn postures_beyond_the_urdf_limits_and_unknown_joints_are_refused() {
    let robot = m710();
    let names = robot.joint_names();
    // joint 2 of the M-710iC/50E stops well short of 170°
    let q = named_posture(&robot, &[(names[1], 170f64.to_radians())]).unwrap();
    let e = check_limits(&robot, &q).expect_err("beyond joint 2's limit");
    assert!(
        e.to_string()
            .starts_with(&format!("joint '{}' at 170.000000° is beyond", names[1])),
        "{e}"
    );
    let e = named_posture(&robot, &[("elbow", 1.0)]).expect_err("no such joint");
    assert!(matches!(e, PostureError::UnknownJoint { .. }), "{e:?}");
    let e = named_posture(&robot, &[(names[2], 0.1), ("j3", 0.2)]).expect_err("twice");
    assert!(matches!(e, PostureError::Repeated { .. }), "{e:?}");
    // by number: j2 is the second joint
    let q = named_posture(&robot, &[("j2", 0.25)]).unwrap();
    assert_eq!(q, [0.0, 0.25, 0.0, 0.0, 0.0, 0.0]);
}

// ---- the task file and the command line ----

fn stderr_of(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8_lossy(&a.get_output().stderr).into_owned()
}

#[test]
fn bad_postures_are_refused_with_file_line_and_field() {
    let dir = TempDir::new().unwrap();
    let cases = "cases:\n  - deflection: 2\n";
    for (body, parts) in [
        (
            "tip: tool0\nposture:\n  joints: {shoulder_lift_joint: -90, elbo_joint: 90}\n",
            vec![
                "task.yaml:4:50: posture.joints.elbo_joint: 'elbo_joint' is not a moving joint",
                "shoulder_pan_joint, shoulder_lift_joint, elbow_joint",
            ],
        ),
        (
            "tip: tool0\nposture:\n  joints: {elbow_joint: 90}\n  tcp: [0.4, 0, 0.3]\n",
            vec!["task.yaml:5:8: posture.tcp: give either `joints` or `tcp`"],
        ),
        (
            "tip: tool0\nposture:\n  tcp: [0.4, 0, 0.3]\n",
            vec!["task.yaml:4:8: posture.tcp: `tcp` needs `direction`"],
        ),
        (
            "tip: tool0\nposture:\n  tcp: [0.4, 0, 0.3]\n  direction: [0, 0, 0]\n",
            vec!["task.yaml:5:14: posture.direction: [0.0, 0.0, 0.0] has length 0e0"],
        ),
        (
            "tip: tool0\nposture:\n  joint: {elbow_joint: 90}\n",
            vec!["task.yaml:4:3: posture: unknown field `joint`"],
        ),
        (
            "tip: tool0\nposture:\n  tcp: [3, 0, 0.3]\n  direction: [0, 0, -1]\n",
            vec!["task.yaml:4:3: posture: no posture reaches TCP [3.0, 0.0, 0.3]"],
        ),
        (
            "tip: tool0\ncases:\n  - deflection: 2\n    posture: {joints: {wrist_1_joint: .nan}}\n",
            vec![
                "task.yaml:5:39: cases[0].posture.joints.wrist_1_joint: NaN is not a finite number",
            ],
        ),
        (
            "tip: tool0\nroot: shoulder\n",
            vec![
                "task.yaml:3:7: root: ",
                "root link 'shoulder' does not exist",
            ],
        ),
        (
            "tip: tool0\nroot: ee_link\n",
            vec![
                "task.yaml:3:7: root: ",
                "root link 'ee_link' is not an ancestor of the tip link 'tool0'",
            ],
        ),
    ] {
        let body = if body.contains("cases:") {
            body.to_string()
        } else {
            format!("{body}{cases}")
        };
        let task = write_task(&dir, UR5, &body);
        let a = wristcross()
            .args(["plan"])
            .arg(&task)
            .arg("--out")
            .arg(dir.path().join("out"))
            .assert()
            .code(exit_codes::BAD_INPUT);
        let e = stderr_of(&a);
        for part in parts {
            assert!(
                e.contains(part),
                "{part:?} missing from:\n{e}\n(task:\n{body})"
            );
        }
    }
}

/// The UR5 URDF with its `world` link carried by a prismatic track along x from a `floor` link.
fn ur5_on_track(dir: &TempDir) -> std::path::PathBuf {
    let text = std::fs::read_to_string(repo_file(UR5)).unwrap();
    let track = r#"<link name="floor"/>
  <joint name="track" type="prismatic">
    <parent link="floor"/>
    <child link="world"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="4" effort="1000" velocity="1"/>
  </joint>
</robot>"#;
    let text = text.replacen("</robot>", track, 1);
    let path = dir.path().join("ur5_track.urdf");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_robot_on_a_linear_track_plans_from_its_base_with_root() {
    let dir = TempDir::new().unwrap();
    let urdf = ur5_on_track(&dir);
    let body = |root: &str| {
        format!(
            "robot: {urdf:?}\ntip: tool0\n{root}traversal_rate: 0.05\nsample_period: 0.01\n\
             posture:\n  joints: {{shoulder_lift_joint: -90, elbow_joint: 90}}\n\
             cases:\n  - deflection: 3\n  - deflection: -6\n"
        )
    };
    // without root: the prismatic track is on the chain, and the message says what to do
    let task = dir.path().join("no_root.yaml");
    std::fs::write(&task, body("")).unwrap();
    let a = wristcross()
        .arg("plan")
        .arg(&task)
        .arg("--out")
        .arg(dir.path().join("out0"))
        .assert()
        .code(exit_codes::BAD_INPUT);
    let e = stderr_of(&a);
    assert!(e.contains("joint 'track' is prismatic"), "{e}");
    assert!(e.contains("`root: world`"), "{e}");

    // with root: the chain starts at base_link, below the track and the world frame
    let task = dir.path().join("root.yaml");
    std::fs::write(&task, body("root: base_link\n")).unwrap();
    let out = dir.path().join("out1");
    wristcross()
        .arg("plan")
        .arg(&task)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(exit_codes::OK);
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 3, "{summary}");
    assert!(
        summary.lines().skip(1).all(|l| l.contains(",ok,")),
        "{summary}"
    );
    // the chain from base_link is the UR5's own: its trajectories are those of the plain file
    let plain = dir.path().join("plain.yaml");
    let text = body("").replace(&format!("{urdf:?}"), &format!("{:?}", repo_file(UR5)));
    std::fs::write(&plain, text).unwrap();
    let out2 = dir.path().join("out2");
    wristcross()
        .arg("plan")
        .arg(&plain)
        .arg("--out")
        .arg(&out2)
        .assert()
        .code(exit_codes::OK);
    for f in ["defl_3.csv", "defl_-6.csv"] {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(out2.join(f)).unwrap(),
            "{f}"
        );
    }
    // and inspect --root lists the chain from there
    let a = wristcross()
        .args(["inspect", "--tip", "tool0", "--root", "base_link"])
        .arg(&urdf)
        .assert()
        .code(exit_codes::OK);
    let listing = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    assert!(
        listing.contains("chain        base_link -> tool0"),
        "{listing}"
    );
    // and trace --root with a --posture traces the actual path there
    let a = wristcross()
        .args([
            "trace",
            "--tip",
            "tool0",
            "--root",
            "base_link",
            "--posture",
        ])
        .arg("shoulder_lift_joint=-90,elbow_joint=90")
        .args(["--deflection", "3", "--theta9", "-5:5"])
        .arg(&urdf)
        .assert()
        .code(exit_codes::OK);
    let csv = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    assert!(csv.lines().count() > 10, "{csv}");
    let robot = Robot::load(&LoadOptions {
        root: Some("base_link"),
        tip: Some("tool0"),
        ..LoadOptions::file(&urdf)
    })
    .unwrap();
    assert_eq!(robot.root_link, "base_link");
    assert!(robot
        .chain
        .iter()
        .all(|j| j.name != "track" && j.name != "world_joint"));
}

#[test]
fn inspect_checks_a_posture_and_warns_of_arm_singularities() {
    let urdf = repo_file(UR5);
    let run = |extra: &[&str]| {
        let a = wristcross()
            .args(["inspect", "--tip", "tool0"])
            .arg(&urdf)
            .args(extra)
            .assert()
            .code(exit_codes::OK);
        String::from_utf8_lossy(&a.get_output().stdout).into_owned()
    };
    let zero = run(&[]);
    assert!(
        zero.contains("warning      the elbow is stretched"),
        "{zero}"
    );
    let bent = run(&[
        "--posture",
        "shoulder_lift_joint=-90,j3=90,wrist_2_joint=30",
    ]);
    assert!(!bent.contains("warning"), "{bent}");
    assert!(
        bent.contains(
            "reference    shoulder_pan_joint=0.0000 shoulder_lift_joint=-90.0000 \
             elbow_joint=90.0000 wrist_1_joint=0.0000 wrist_2_joint=0.0000"
        ),
        "{bent}"
    );
    assert!(bent.contains("elbow angle 90.000°"), "{bent}");
    let a = wristcross()
        .args(["inspect", "--tip", "tool0", "--posture", "knee=3"])
        .arg(&urdf)
        .assert()
        .code(exit_codes::BAD_INPUT);
    assert!(stderr_of(&a).contains("--posture: 'knee' is not a moving joint"));
}

#[test]
fn a_tcp_posture_in_the_task_is_solved_then_joint5_moved() {
    // A TCP and tool direction taken from a posture by forward kinematics, the seed elsewhere:
    // the task's reference has them, to 1e-9, with ω4 ∥ ω6; `plan` plans it.
    let robot = ur5();
    let dir = TempDir::new().unwrap();
    for (label, q, sign) in [
        // θ5 already at ω4 ∥ ω6: the TCP and direction stay as given
        ("parallel", deg([10.0, -90.0, 90.0, -10.0, 0.0, 0.0]), 1.0),
        // θ5 = 160°: solved there, then joint 5 moved to 180° (ω6 = −ω4)
        ("moved", deg([10.0, -90.0, 90.0, -10.0, 160.0, 0.0]), -1.0),
    ] {
        let x = robot.tcp_frame(&q);
        let p = x.translation.vector;
        let u = x.rotation * Vector3::z();
        let body = format!(
            "tip: tool0\ntraversal_rate: 0.05\nsample_period: 0.01\nposture:\n  \
             tcp: [{:.17}, {:.17}, {:.17}]\n  direction: [{:.17}, {:.17}, {:.17}]\n  \
             near: {{shoulder_lift_joint: -80, elbow_joint: 80, wrist_2_joint: {}}}\n\
             cases:\n  - deflection: 4\n",
            p.x,
            p.y,
            p.z,
            u.x,
            u.y,
            u.z,
            q[4].to_degrees() - 10.0
        );
        let task_path = write_task(&dir, UR5, &body);
        let mut task = wristcross::task::load_task(&task_path).unwrap();
        let model = RobotModel::load(&LoadOptions {
            tip: Some("tool0"),
            ..LoadOptions::file(&repo_file(UR5))
        })
        .unwrap();
        let warnings = wristcross::task::resolve_postures(&mut task, &model).unwrap();
        assert!(warnings.is_empty(), "{label}: {warnings:?}");
        let r = task.cases[0].reference_rad.expect("resolved");
        let (w4, w6) = axes_4_6(&robot, &r);
        assert!((w6 - w4 * sign).norm() < 1e-12, "{label}: ω4 {w4}, ω6 {w6}");
        if label == "parallel" {
            let y = robot.tcp_frame(&r);
            let dp = (y.translation.vector - p).norm();
            let du = angle(&(y.rotation * Vector3::z()), &u);
            assert!(dp < 1e-9 && du < 1e-9, "{label}: {dp:e} m, {du:e} rad");
        } else {
            // joint 5 moved by 20° from the solved posture: only joint 5 differs from one
            // whose TCP and direction are the target's
            let mut solved = r;
            solved[4] = q[4];
            let y = robot.tcp_frame(&solved);
            assert!((y.translation.vector - p).norm() < 1e-9, "{label}");
            assert!(angle(&(y.rotation * Vector3::z()), &u) < 1e-9, "{label}");
            assert!(
                (r[4] - std::f64::consts::PI).abs() < 1e-12,
                "{label}: θ5 {}",
                r[4]
            );
        }
        let out = dir.path().join(label);
        wristcross()
            .arg("plan")
            .arg(&task_path)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(exit_codes::OK);
    }
}

// ---- the UR5 sweep ----

#[test]
fn the_ur5_at_a_bent_elbow_plans_every_deflection_without_reversal() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("ur5");
    let a = wristcross()
        .arg("plan")
        .arg(repo_file("tasks/ur5_sweep.yaml"))
        .arg("--out")
        .arg(&out)
        .assert()
        .code(exit_codes::OK);
    assert!(!stderr_of(&a).contains("warning"), "{}", stderr_of(&a));
    let summary = Csv::read(&out.join("summary.csv"));
    assert_eq!(summary.rows.len(), 41, "−10° … 10° by 0.5°");
    // the loop as the task builds it: the UR5 at its bent-elbow posture, joint 5 at ω4 ∥ ω6
    let model = RobotModel::load(&LoadOptions {
        tip: Some("tool0"),
        ..LoadOptions::file(&repo_file(UR5))
    })
    .unwrap();
    let robot = &model.robot;
    let given = named_posture(
        robot,
        &[
            ("shoulder_lift_joint", -90f64.to_radians()),
            ("elbow_joint", 90f64.to_radians()),
        ],
    )
    .unwrap();
    let reference = reference_near(robot, &given, TOL).unwrap();
    let names = robot.joint_names();
    for (i, row) in summary.rows.iter().enumerate() {
        let name = &row[0];
        let status = &row[summary.col("status")];
        let class = &row[summary.col("actual_path")];
        assert_eq!(status, "ok", "{name}: {row:?}");
        // joints 2, 3, 4 parallel: no reversal of the actual path (Section 4.1.1)
        assert!(
            !matches!(class.as_str(), "Reversal" | "Inflected"),
            "{name}: {class}"
        );
        let defl = summary.num(i, "deflection_deg");
        let deviation = summary.num(i, "deviation_deg");
        let lp = model.loop_at(
            Some(&reference),
            LoopSetup {
                deflection_rad: defl.to_radians(),
                pivot_m: DEFAULT_PIVOT_M,
                tilt: TiltCentre::Tcp,
                seam: None,
            },
        );
        let tr = Csv::read(&out.join(format!("{name}.csv")));
        let (mut worst_tcp, mut worst_tool) = (0.0_f64, 0.0_f64);
        for k in 0..tr.rows.len() {
            let q: [f64; 6] =
                std::array::from_fn(|j| tr.num(k, &format!("{}_deg", names[j])).to_radians());
            // forward kinematics of the URDF model from the CSV's own angles
            let x = robot.tcp_frame(&q);
            let d = lp.desired_frame(theta9_loop(tr.num(k, "theta9_deg").to_radians()));
            worst_tcp = worst_tcp.max((x.translation.vector - d.translation.vector).norm());
            let z = Vector3::z();
            worst_tool = worst_tool.max(angle(&(x.rotation * z), &(d.rotation * z)));
        }
        // ten decimals of a degree in the CSV: the TCP on its path to 1e-9 m
        assert!(
            worst_tcp < 1e-9,
            "{name}: TCP off the path by {worst_tcp:e} m"
        );
        // the tool tilts by at most the least-maximum deviation
        assert!(
            worst_tool <= deviation.abs().to_radians() + 1e-9,
            "{name}: tool tilted {}° beyond the deviation {deviation}°",
            worst_tool.to_degrees()
        );
    }
}

#[test]
fn the_ur5_at_its_urdf_zero_fails_the_same_sweep() {
    // The posture matters: at the stretched-out URDF zero, an elbow singularity, path following
    // cannot start (the warning says so first).
    let dir = TempDir::new().unwrap();
    let text = std::fs::read_to_string(repo_file("tasks/ur5_sweep.yaml")).unwrap();
    let text = text
        .replace(
            "../tests/data/ur5_robot.urdf",
            &repo_file(UR5).display().to_string(),
        )
        .replace(
            "posture:\n  joints: {shoulder_lift_joint: -90, elbow_joint: 90}\n",
            "",
        );
    assert!(!text.contains("posture:\n"), "the posture was removed");
    let task = dir.path().join("zero.yaml");
    std::fs::write(&task, text).unwrap();
    let out = dir.path().join("zero");
    let a = wristcross()
        .arg("plan")
        .arg(&task)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(exit_codes::CASES_FAILED);
    let e = stderr_of(&a);
    assert!(e.contains("warning: the elbow is stretched"), "{e}");
    let failed = e.lines().filter(|l| l.starts_with("error: case ")).count();
    assert!(failed >= 40, "{failed} of 41 failed:\n{e}");
}
