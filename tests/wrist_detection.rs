//! Wrist detection does not depend on the link frames a URDF happens to use.
//!
//! Each model is re-described with other link frames: every non-root link `L` gets a
//! pseudo-random rigid frame change `X_L` (new frame = old frame · `X_L`), and every joint is
//! rewritten so that the mechanism is the same:
//!
//! - origin' = `X_parent⁻¹ · origin · X_child`,
//! - axis'   = `R_childᵀ · axis`, negated for some joints (which only reverses the joint sense, so
//!   that joint's angle is negated).
//!
//! In URDF a moving joint's axis passes through its child link's origin, so the child frame of
//! a moving joint may move only along that axis (`X_child = (R, s·axis)`): a translation across
//! the axis would move the joint line, i.e. change the mechanism. The tip link's origin is the
//! point the tool is measured from, so the tip gets a pure rotation. Other links (side branches
//! on fixed joints) get any rigid change.
//!
//! The re-framed file is written with `urdf_rs::write_to_string` and loaded like any URDF; the
//! wrist class, offsets, tool length and `θ5*` must come out the same, and so must the TCP
//! position at any posture.

mod common;

use common::{repo_file, Rng};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use urdf_rs::JointType;
use wristcross::error::RobotError;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::{detect, Tolerance, WristClass, WristGeometry};
use wristcross::kinematics::{Robot, DOF};

/// URDF `origin` as a rigid displacement: `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [roll, pitch, yaw] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// Writes `x` into a URDF `origin`, checking that the rpy read back gives the same rotation.
fn set_pose(p: &mut urdf_rs::Pose, x: &Isometry3<f64>) {
    let (roll, pitch, yaw) = x.rotation.euler_angles();
    let back = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    assert!(
        back.angle_to(&x.rotation) < 1e-14,
        "rpy round trip of {:?}: {}",
        x.rotation,
        back.angle_to(&x.rotation)
    );
    let t = x.translation.vector;
    p.xyz = urdf_rs::Vec3([t.x, t.y, t.z]);
    p.rpy = urdf_rs::Vec3([roll, pitch, yaw]);
}

fn is_moving(j: &urdf_rs::Joint) -> bool {
    matches!(j.joint_type, JointType::Revolute | JointType::Continuous)
}

/// A URDF re-described with other link frames; see the module documentation.
struct Reframed {
    /// The re-framed URDF text.
    text: String,
    /// `X_L` of every link (identity for the root).
    frames: HashMap<String, Isometry3<f64>>,
    /// Joints whose axis was negated.
    flipped: HashSet<String>,
}

fn reframe(text: &str, tip: &str, seed: u64, flip: &HashSet<String>) -> Reframed {
    let mut rng = Rng(seed);
    let mut urdf = urdf_rs::read_from_string(text).expect("the model parses");
    let parent_joint: HashMap<String, usize> = urdf
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.child.link.clone(), i))
        .collect();
    let mut frames = HashMap::new();
    for link in &urdf.links {
        let x = match parent_joint.get(&link.name) {
            None => Isometry3::identity(),
            Some(&j) => {
                let joint = &urdf.joints[j];
                let r = rng.rotation();
                let t = if is_moving(joint) {
                    // along the joint axis only: the axis line stays where it was
                    Vector3::from(joint.axis.xyz.0).normalize() * (0.5 * rng.next())
                } else if link.name == tip {
                    Vector3::zeros()
                } else {
                    rng.vector()
                };
                Isometry3::from_parts(Translation3::from(t), r)
            }
        };
        frames.insert(link.name.clone(), x);
    }
    for joint in &mut urdf.joints {
        let xp = frames[&joint.parent.link];
        let xc = frames[&joint.child.link];
        let origin = xp.inverse() * pose(&joint.origin) * xc;
        set_pose(&mut joint.origin, &origin);
        let sign = if flip.contains(&joint.name) {
            -1.0
        } else {
            1.0
        };
        let axis = xc.rotation.inverse() * Vector3::from(joint.axis.xyz.0) * sign;
        joint.axis.xyz = urdf_rs::Vec3([axis.x, axis.y, axis.z]);
    }
    for link in &mut urdf.links {
        let inv = frames[&link.name].inverse();
        let moved = |p: &mut urdf_rs::Pose| {
            let x = inv * pose(p);
            set_pose(p, &x);
        };
        moved(&mut link.inertial.origin);
        link.visual.iter_mut().for_each(|v| moved(&mut v.origin));
        link.collision.iter_mut().for_each(|c| moved(&mut c.origin));
    }
    let text = urdf_rs::write_to_string(&urdf).expect("urdf-rs writes the re-framed model");
    Reframed {
        text,
        frames,
        flipped: flip.clone(),
    }
}

/// Pose of `link` in the root frame at joint angles `q` (by joint name; missing ones 0),
/// walking the URDF tree directly (independent of the library).
fn urdf_link_pose(urdf: &urdf_rs::Robot, link: &str, q: &HashMap<String, f64>) -> Isometry3<f64> {
    let mut x = Isometry3::identity();
    let mut cur = link.to_string();
    while let Some(joint) = urdf.joints.iter().find(|j| j.child.link == cur) {
        let mut step = pose(&joint.origin);
        if is_moving(joint) {
            let axis = Unit::new_normalize(Vector3::from(joint.axis.xyz.0));
            let angle = q.get(&joint.name).copied().unwrap_or(0.0);
            step *= UnitQuaternion::from_axis_angle(&axis, angle);
        }
        x = step * x;
        cur = joint.parent.link.clone();
    }
    x
}

/// Every link of the re-framed model sits where the original's does, in its new frame:
/// `W'_L(q') = W_L(q) · X_L` (a check of the re-framing itself).
fn check_same_mechanism(original: &str, r: &Reframed, rng: &mut Rng) {
    let a = urdf_rs::read_from_string(original).unwrap();
    let b = urdf_rs::read_from_string(&r.text).unwrap();
    for _ in 0..3 {
        let q: HashMap<String, f64> = a
            .joints
            .iter()
            .map(|j| (j.name.clone(), std::f64::consts::PI * rng.next()))
            .collect();
        let q_new: HashMap<String, f64> = q
            .iter()
            .map(|(n, &v)| (n.clone(), if r.flipped.contains(n) { -v } else { v }))
            .collect();
        for link in &a.links {
            let want = urdf_link_pose(&a, &link.name, &q) * r.frames[&link.name];
            let got = urdf_link_pose(&b, &link.name, &q_new);
            let dp = (want.translation.vector - got.translation.vector).norm();
            let dr = want.rotation.angle_to(&got.rotation);
            assert!(
                dp < 1e-12 && dr < 1e-12,
                "link '{}': re-framing moved it by {dp} m, {dr} rad",
                link.name
            );
        }
    }
}

struct Case {
    label: &'static str,
    path: PathBuf,
    text: String,
    tip: Option<&'static str>,
    tool_length: f64,
    class: WristClass,
}

fn load(case: &Case, text: &str) -> Robot {
    Robot::load(&LoadOptions {
        tip: case.tip,
        tool_length_m: case.tool_length,
        ..LoadOptions::text(text, &case.path)
    })
    .unwrap_or_else(|e| panic!("{}: {e}\n{text}", case.label))
}

fn assert_close(label: &str, what: &str, a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol,
        "{label}: {what} {a} vs {b} (differ by {:e})",
        (a - b).abs()
    );
}

fn check_same_geometry(label: &str, g0: &WristGeometry, g: &WristGeometry, j5_flipped: bool) {
    assert_eq!(g.class, g0.class, "{label}: wrist class");
    assert_close(label, "offset_m", g.offset_m, g0.offset_m, 1e-9);
    assert_close(
        label,
        "offset_along_j5_m",
        g.offset_along_j5_m,
        g0.offset_along_j5_m,
        1e-9,
    );
    assert_close(
        label,
        "offset_perpendicular_j5_m",
        g.offset_perpendicular_j5_m,
        g0.offset_perpendicular_j5_m,
        1e-9,
    );
    assert_close(
        label,
        "distance_j4_j5_m",
        g.distance_j4_j5_m,
        g0.distance_j4_j5_m,
        1e-9,
    );
    assert_close(
        label,
        "distance_j5_j6_m",
        g.distance_j5_j6_m,
        g0.distance_j5_j6_m,
        1e-9,
    );
    assert_close(
        label,
        "tool_length_m",
        g.tool_length_m,
        g0.tool_length_m,
        1e-9,
    );
    match (g0.theta5_parallel_rad, g.theta5_parallel_rad) {
        (Some(t0), Some(t)) => {
            assert_close(label, "|theta5_parallel_rad|", t.abs(), t0.abs(), 1e-9);
            // the joint-5 sense decides the sign
            let expected = if j5_flipped { -t0 } else { t0 };
            assert_close(label, "theta5_parallel_rad", t, expected, 1e-9);
        }
        (None, None) => {}
        (a, b) => panic!("{label}: theta5_parallel_rad {a:?} vs {b:?}"),
    }
}

/// Flip patterns, as indices of the moving joints (0-based). Joints 4 and 6 are flipped
/// together or not at all: `θ5*` is where `ω4 = ω6` as signed directions, so reversing only one
/// of them moves `θ5*` by π (to the other posture where the two lines are parallel).
const FLIPS: [&[usize]; 4] = [&[], &[0, 2, 4], &[1, 3, 5], &[0, 1, 2, 3, 4, 5]];

fn check_frame_independence(case: &Case) {
    let original = load(case, &case.text);
    let g0 = detect(&original, Tolerance::default());
    assert_eq!(
        g0.class, case.class,
        "{}: class of the original",
        case.label
    );
    let names = original.joint_names();
    let mut rng = Rng(0x5eed_0000 ^ case.label.len() as u64);
    for (v, flips) in FLIPS.iter().enumerate() {
        let flip: HashSet<String> = flips.iter().map(|&i| names[i].to_string()).collect();
        let label = format!("{} (variant {v}, flipped {flips:?})", case.label);
        let tip = original.tip_link.as_str();
        let seed = 1 + 977 * v as u64 + 31 * case.label.len() as u64;
        let r = reframe(&case.text, tip, seed, &flip);
        check_same_mechanism(&case.text, &r, &mut rng);

        let robot = load(case, &r.text);
        let reframed_urdf = urdf_rs::read_from_string(&r.text).unwrap();
        assert_eq!(robot.tip_link, original.tip_link, "{label}: tip link");
        assert_eq!(robot.root_link, original.root_link, "{label}: root link");
        assert_eq!(robot.joint_names(), names, "{label}: joints");
        let sign: [f64; DOF] = std::array::from_fn(|i| if flips.contains(&i) { -1.0 } else { 1.0 });
        // the same axis lines, the reversed ones with the opposite sense
        for (i, (j0, j)) in original.joints.iter().zip(&robot.joints).enumerate() {
            let a = j0.axis_at_zero * sign[i];
            let b = j.axis_at_zero;
            assert!(
                (a - b).max_abs() < 1e-12,
                "{label}: joint {} line {a:?} vs {b:?}",
                i + 1
            );
        }

        let g = detect(&robot, Tolerance::default());
        check_same_geometry(&label, &g0, &g, flips.contains(&4));

        // the same TCP position at any posture (reversed joints with negated angles); the TCP
        // frame's rotation about the tool follows the tip link frame, which was re-chosen
        for _ in 0..5 {
            let q = rng.posture();
            let q_new: [f64; DOF] = std::array::from_fn(|i| sign[i] * q[i]);
            let p0 = original.tcp_point(&q);
            let p = robot.tcp_point(&q_new);
            assert!(
                (p - p0).norm() < 1e-12,
                "{label}: TCP at {q:?}: {p0} vs {p} ({:e} m)",
                (p - p0).norm()
            );
            // the library's forward kinematics of the tip link agrees with a direct walk of the
            // re-framed URDF tree (so it reads rpy as URDF means it)
            let by_name: HashMap<String, f64> = names
                .iter()
                .zip(q_new)
                .map(|(n, v)| (n.to_string(), v))
                .collect();
            let direct = urdf_link_pose(&reframed_urdf, tip, &by_name);
            let lib = robot.tip_frame(&q_new);
            assert!(
                (direct.translation.vector - lib.translation.vector).norm() < 1e-12
                    && direct.rotation.angle_to(&lib.rotation) < 1e-12,
                "{label}: tip frame at {q_new:?}: {direct} vs {lib}"
            );
            // The tool direction (TCP +z) is the joint-6 axis out of the flange in both, but
            // only to ~1e-8 rad: the loader aligns the tip link's z with the axis by
            // `UnitQuaternion::rotation_between`, whose acos drops angles below ~1e-8 rad, so a
            // vendor rpy rounded to 1e-9 (fanuc tool0: -1.570796327; UR5: -1.570796325) leaves
            // the TCP z that far off the axis in the original but not in the re-framed model.
            let d0 = original.tcp_frame(&q).rotation * Vector3::z();
            let d = robot.tcp_frame(&q_new).rotation * Vector3::z();
            assert!(
                (d - d0).norm() < 1e-12,
                "{label}: tool direction at {q:?}: {d0} vs {d}"
            );
        }
    }
}

fn file_case(label: &'static str, relative: &str, tool_length: f64, class: WristClass) -> Case {
    let path = repo_file(relative);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{relative}: {e}"));
    Case {
        label,
        path,
        text,
        tip: None,
        tool_length,
        class,
    }
}

#[test]
fn ma1400_is_frame_independent() {
    check_frame_independence(&file_case(
        "ma1400",
        "urdf/ma1400.urdf",
        0.0,
        WristClass::OffsetPerpendicularToJ5,
    ));
}

#[test]
fn m710ic50e_is_frame_independent() {
    check_frame_independence(&file_case(
        "m710ic50e",
        "urdf/m710ic50e.urdf",
        0.0,
        WristClass::OffsetAlongJ5,
    ));
}

#[test]
fn ros_industrial_m710ic50_is_frame_independent() {
    let case = file_case(
        "fanuc_m710ic50",
        "tests/data/fanuc_m710ic50.urdf",
        0.375,
        WristClass::Spherical,
    );
    let g = detect(&load(&case, &case.text), Tolerance::default());
    assert_close(
        "fanuc_m710ic50",
        "tool_length_m",
        g.tool_length_m,
        0.55,
        1e-9,
    );
    check_frame_independence(&case);
}

#[test]
fn ma1400_with_shifted_joint5_zero_is_frame_independent() {
    // Joint 5's zero moved by 0.7 rad: θ5* = -0.7 rad, so its sign (which follows the joint-5
    // sense) is really checked.
    let mut case = file_case(
        "ma1400, joint-5 zero shifted",
        "urdf/ma1400.urdf",
        0.0,
        WristClass::OffsetPerpendicularToJ5,
    );
    let from = r#"<origin xyz="0 0.870 0" rpy="0 0 0"/>"#;
    assert_eq!(case.text.matches(from).count(), 1);
    case.text = case
        .text
        .replace(from, r#"<origin xyz="0 0.870 0" rpy="0 0 0.7"/>"#);
    let g = detect(&load(&case, &case.text), Tolerance::default());
    let t5 = g.theta5_parallel_rad.expect("a joint-5 angle with ω4 ∥ ω6");
    assert_close(case.label, "theta5_parallel_rad", t5, -0.7, 1e-12);
    assert_close(case.label, "offset_m", g.offset_m, 0.045, 1e-12);
    check_frame_independence(&case);
}

/// A UR5 (classic `ur_description` numbers): joints 2, 3 and 4 parallel, two leaf links after
/// the six joints (`ee_link` and `tool0`).
const UR5: &str = r#"<?xml version="1.0"?>
<robot name="ur5">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="wrist_1_link"/>
  <link name="wrist_2_link"/>
  <link name="wrist_3_link"/>
  <link name="ee_link"/>
  <link name="tool0"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0.0 0.0 0.089159" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="150.0" velocity="3.15"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0.0 0.13585 0.0" rpy="0.0 1.570796325 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="150.0" velocity="3.15"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.0 -0.1197 0.425" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1415927" upper="3.1415927" effort="150.0" velocity="3.15"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0.0 0.0 0.39225" rpy="0.0 1.570796325 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="28.0" velocity="3.2"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0.0 0.093 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="28.0" velocity="3.2"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0.0 0.0 0.09465" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2831853" upper="6.2831853" effort="28.0" velocity="3.2"/>
  </joint>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0.0 0.0823 0.0" rpy="0.0 0.0 1.570796325"/>
  </joint>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.570796325 0 0"/>
  </joint>
</robot>
"#;

fn ur5_case() -> Case {
    Case {
        label: "ur5",
        path: PathBuf::from("ur5.urdf"),
        text: UR5.to_string(),
        tip: Some("tool0"),
        tool_length: 0.0,
        class: WristClass::ParallelJoints234,
    }
}

#[test]
fn ur5_is_parallel_joints_234() {
    let case = ur5_case();
    let robot = load(&case, UR5);
    assert_eq!(robot.tip_link, "tool0");
    let g = detect(&robot, Tolerance::default());
    assert_eq!(g.class, WristClass::ParallelJoints234, "{g:?}");
    assert!(g.class.has_wrist_singularity());
    // the flange is 0.0823 m beyond joint 5's foot on the joint-6 axis
    assert_close("ur5", "tool_length_m", g.tool_length_m, 0.0823, 1e-9);
    // joints 2, 3, 4 parallel; 1 and 5 not parallel to them
    let w: Vec<Vector3<f64>> = robot.joints.iter().map(|j| j.axis_at_zero.w).collect();
    for (i, k) in [(1, 2), (2, 3), (1, 3)] {
        assert!(
            w[i].cross(&w[k]).norm() < 1e-9,
            "joints {} and {}",
            i + 1,
            k + 1
        );
    }
    assert!(w[0].cross(&w[1]).norm() > 0.5);
    assert!(w[4].cross(&w[3]).norm() > 0.5);
}

#[test]
fn ur5_without_tip_is_ambiguous() {
    // ee_link and tool0 are both leaves after six moving joints.
    match Robot::load(&LoadOptions::text(UR5, Path::new("ur5.urdf"))) {
        Err(e @ RobotError::AmbiguousTip { .. }) => {
            let m = e.to_string();
            assert!(m.contains("'ee_link' (6 moving joints)"), "{m}");
            assert!(m.contains("'tool0' (6 moving joints)"), "{m}");
            assert!(m.contains("name it with --tip LINK"), "{m}");
        }
        other => panic!("expected AmbiguousTip, got {other:?}"),
    }
}

#[test]
fn ur5_is_frame_independent() {
    check_frame_independence(&ur5_case());
}

#[test]
fn urdf_rpy_convention() {
    // URDF rpy: R = Rz(yaw)·Ry(pitch)·Rx(roll); nalgebra's from_euler_angles(roll, pitch, yaw)
    // and euler_angles() -> (roll, pitch, yaw) use the same convention.
    let (roll, pitch, yaw): (f64, f64, f64) = (0.3, -1.1, 2.5);
    let explicit = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
    let q = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    assert!(q.angle_to(&explicit) < 1e-15);
    let (r, p, y) = explicit.euler_angles();
    assert!((r - roll).abs() < 1e-14 && (p - pitch).abs() < 1e-14 && (y - yaw).abs() < 1e-14);
    // the write/read round trip of `set_pose` and `pose`
    let mut rng = Rng(3);
    for _ in 0..20 {
        let x = Isometry3::from_parts(Translation3::from(rng.vector()), rng.rotation());
        let mut p = urdf_rs::Pose::default();
        set_pose(&mut p, &x);
        let y = pose(&p);
        assert!(y.rotation.angle_to(&x.rotation) < 1e-14);
        assert!((y.translation.vector - x.translation.vector).norm() < 1e-15);
    }
}
