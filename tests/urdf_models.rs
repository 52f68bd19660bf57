//! The shipped URDF models equal the D-H product of the paper's Table 1
//! (`tests/data/table1_dh.csv`, transcribed from the paper) at many random postures.

use nalgebra::{Point3, Vector3};
use wristcross::kinematics::dh_frames;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Robot;
use wristcross::kinematics::Screw;

mod common;
use common::table1::table1;
use common::Rng;

fn check(urdf: &str, robot_id: &str) {
    let path = common::repo_file(urdf);
    let robot = Robot::load(&LoadOptions::file(&path)).expect("model loads");
    let rows = table1(robot_id);
    assert_eq!(rows.len(), 8, "Table 1 has 8 rows per robot");
    let mut rng = Rng(42);
    for _ in 0..200 {
        let q: [f64; 6] = std::array::from_fn(|_| std::f64::consts::PI * rng.next());
        let frames = dh_frames(&rows[..6], &q);
        let screws = robot.joint_screws(&q);
        // joint i's axis is the z-axis before row i
        for i in 0..6 {
            let (origin, z) = if i == 0 {
                (Point3::origin(), Vector3::z())
            } else {
                let f = frames[i - 1];
                (
                    Point3::from(f.translation.vector),
                    f.rotation * Vector3::z(),
                )
            };
            let expected = Screw::line(&origin, &z);
            let diff = (screws[i] - expected).max_abs();
            assert!(
                diff < 1e-12,
                "{urdf}: joint {} screw differs by {diff}",
                i + 1
            );
        }
        let tcp = robot.tcp_frame(&q);
        let dh_tcp = frames[5].translation.vector;
        assert!(
            (tcp.translation.vector - dh_tcp).norm() < 1e-12,
            "{urdf}: TCP differs from the D-H frame 6 origin"
        );
        // the tool points along the joint-6 axis (z of D-H frame 5), away from the wrist
        let z5 = frames[4].rotation * Vector3::z();
        assert!((tcp.rotation * Vector3::z() - z5).norm() < 1e-12);
    }
}

#[test]
fn ma1400_urdf_equals_table1() {
    check("urdf/ma1400.urdf", "ma1400");
}

#[test]
fn m710ic50e_urdf_equals_table1() {
    check("urdf/m710ic50e.urdf", "m710ic50e");
}
