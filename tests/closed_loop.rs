//! The 9-joint loop (Section 2, DESIGN 3.1-3.3): its virtual joints reproduce Table 1 rows 7-8,
//! it closes exactly at the construction posture, joint 9 sweeps the desired TCP on a circle of
//! the pivot radius, and its screws are consistent with its closure error to first order.

mod common;

use common::table1::table1;
use nalgebra::{DMatrix, Point3, Vector3};
use wristcross::kinematics::dh_frames;
use wristcross::kinematics::joints::J9;
use wristcross::kinematics::TiltCentre;
use wristcross::kinematics::{line_distance, Screw};

const MODELS: [(&str, &str); 2] = [
    ("urdf/ma1400.urdf", "ma1400"),
    ("urdf/m710ic50e.urdf", "m710ic50e"),
];

#[test]
fn virtual_joints_reproduce_table1_rows_7_and_8() {
    for (urdf, id) in MODELS {
        let rows = table1(id);
        for deflection in [0.0, 3.0, -8.0] {
            let lp = common::loop_of(urdf, deflection, TiltCentre::Tcp);
            let q = lp.construction_posture();
            let screws = lp.joint_screws(&q);
            // D-H with θ1..θ6 = 0, θ7 = δ, θ8 = 0: z6 is joint 7, z7 joint 8, z8 joint 9.
            let mut theta = [0.0; 8];
            theta[6] = deflection.to_radians();
            let frames = dh_frames(&rows, &theta);
            for (joint, frame) in [(7, frames[5]), (8, frames[6]), (9, frames[7])] {
                let expected = Screw::line(
                    &Point3::from(frame.translation.vector),
                    &(frame.rotation * Vector3::z()),
                );
                let diff = (screws[joint - 1] - expected).max_abs();
                assert!(
                    diff < 1e-12,
                    "{urdf} δ={deflection}: joint {joint} differs from Table 1 by {diff}"
                );
            }
        }
    }
}

#[test]
fn loop_closes_exactly_at_the_construction_posture() {
    for (urdf, _) in MODELS {
        for deflection in [-8.0, -0.2, 0.0, 2.0, 16.0] {
            let lp = common::loop_of(urdf, deflection, TiltCentre::Tcp);
            let e = lp.closure_error(&lp.construction_posture());
            assert!(e.position_m < 1e-15 && e.angle_rad < 1e-15, "{urdf}: {e:?}");
        }
    }
}

#[test]
fn joint9_moves_the_desired_tcp_on_a_circle_of_pivot_radius() {
    for (urdf, _) in MODELS {
        for tilt in [TiltCentre::Tcp, TiltCentre::Pivot] {
            let lp = common::loop_of(urdf, 5.0, tilt);
            let axis = lp.joint9_line();
            let p0 = lp.desired_tcp(0.0);
            for k in -12..=12 {
                let t9 = (k as f64 * 15.0).to_radians();
                let p = lp.desired_tcp(t9);
                let radius = line_distance(&axis, &Screw::line(&p, &axis.w));
                assert!((radius - 0.3).abs() < 1e-12, "radius {radius}");
                // the circle lies in one plane perpendicular to joint 9
                assert!((p - p0).dot(&axis.w).abs() < 1e-12);
                // and its angle about the axis is θ9 (loop sign: -θ9 about +ω9)
                let c = axis.point_on_line() + axis.w * (p0 - axis.point_on_line()).dot(&axis.w);
                let (a, b) = (p0 - c, p - c);
                let angle = a.cross(&b).dot(&axis.w).atan2(a.dot(&b));
                let tau = 2.0 * std::f64::consts::PI;
                let diff =
                    (angle + t9 + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI;
                assert!(diff.abs() < 1e-12, "angle {angle} for θ9 = {t9}");
            }
        }
    }
}

#[test]
fn pivot_tilt_moves_the_desired_tcp_by_the_chord() {
    for (urdf, _) in MODELS {
        for deflection in [-8.0, 4.0] {
            let tcp = common::loop_of(urdf, deflection, TiltCentre::Tcp);
            let pivot = common::loop_of(urdf, deflection, TiltCentre::Pivot);
            let shift = (pivot.desired_tcp(0.0) - tcp.desired_tcp(0.0)).norm();
            let chord = 2.0 * 0.3 * (deflection.to_radians() / 2.0).sin().abs();
            assert!((shift - chord).abs() < 1e-12, "{shift} vs {chord}");
            // both tilt joint 9 by the same rotation, so the axis directions agree
            assert!((pivot.joint9_line().w - tcp.joint9_line().w).norm() < 1e-12);
        }
    }
}

#[test]
fn loop_screws_keep_closure_to_first_order() {
    // Rates in the null space of A = [T1 .. T9] (Eq. (A4) with T_BC = 0) keep the loop closed:
    // a step h along one leaves a closure error of O(h²).
    for (urdf, _) in MODELS {
        let lp = common::loop_of(urdf, -8.0, TiltCentre::Tcp);
        let mut q = lp.construction_posture();
        q[J9] = 0.0;
        let s = lp.joint_screws(&q);
        let a = DMatrix::from_fn(6, 9, |r, c| s[c].to_vector()[r]);
        let eig = (a.transpose() * &a).symmetric_eigen();
        let mut order: Vec<usize> = (0..9).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        // the eigenvectors of the three zero eigenvalues of AᵀA span the null space of A
        for &n in &order[..3] {
            let rates: Vec<f64> = (0..9).map(|j| eig.eigenvectors[(j, n)]).collect();
            assert!((&a * DMatrix::from_column_slice(9, 1, &rates)).amax() < 1e-12);
            let mut errs = Vec::new();
            for h in [1e-3, 5e-4] {
                let mut qh = q;
                for j in 0..9 {
                    qh[j] += h * rates[j];
                }
                let e = lp.closure_error(&qh);
                errs.push(e.position_m + e.angle_rad);
            }
            // O(h²): halving h quarters the error
            let ratio = errs[0] / errs[1];
            assert!(errs[0] < 1e-5, "error {}", errs[0]);
            assert!((3.0..5.0).contains(&ratio), "{urdf}: ratio {ratio}");
        }
    }
}

/// The physical joint angles of a closed loop posture put the robot's tool frame, roll about the
/// tool axis included, where the loop's chain frame is (forward kinematics of the URDF model
/// against the loop's frame): joint 8 adds to joint 6 with the sign of the URDF's joint-6 axis
/// along the tool (+1 on the shipped models, −1 on the ROS-Industrial FANUC file, whose
/// joint-6 axis points into the flange).
#[test]
fn physical_joints_reproduce_the_tool_frame_roll_included() {
    use wristcross::engine::Follower;
    use wristcross::kinematics::joints::J8;
    use wristcross::method::actual_path_segments;
    for (urdf, tool, sign) in [
        ("urdf/ma1400.urdf", 0.0, 1.0),
        ("urdf/m710ic50e.urdf", 0.0, 1.0),
        ("tests/data/fanuc_m710ic50.urdf", 0.375, -1.0),
    ] {
        let lp = common::loop_with_tool(urdf, tool, 2.0, TiltCentre::Tcp);
        assert_eq!(lp.roll_sign(), sign, "{urdf}");
        let f = Follower::new(&lp);
        let mut rolled = 0.0f64;
        let (a, b) = (-5f64.to_radians(), 5f64.to_radians());
        for trace in actual_path_segments(&f, a, b, 4).unwrap() {
            for q in trace.samples.iter().map(|s| s.q) {
                rolled = rolled.max(q[J8].abs());
                let x = lp.robot.tcp_frame(&lp.physical_joints(&q));
                let w = lp.chain_frame(&q);
                let r = x.inverse() * w;
                assert!(
                    r.rotation.angle() < 1e-12,
                    "{urdf}: {:e} rad",
                    r.rotation.angle()
                );
                assert!(r.translation.vector.norm() < 1e-12, "{urdf}");
            }
        }
        // the check has teeth: joint 8 is far from zero at these postures
        assert!(rolled > 1e-3, "{urdf}: θ8 only {rolled}");
    }
}

/// |dTCP/dθ9| of the loop (the time base of a TCP speed, DESIGN 14.1) against central
/// differences of the desired TCP, and the circle's radius: under `tcp` the TCP is the pivot
/// distance from joint 9 (it lies on the tool axis, joint 9 crosses it at the pivot at right
/// angles), under `pivot` too, the tilt being about a line through the pivot.
#[test]
fn tcp_travel_per_theta9_is_the_rate_of_the_desired_tcp() {
    for (urdf, _) in MODELS {
        for tilt in [TiltCentre::Tcp, TiltCentre::Pivot] {
            for deflection in [0.0, 4.0, -8.0] {
                let lp = common::loop_of(urdf, deflection, tilt);
                for theta9 in [-0.4, 0.0, 0.3] {
                    let travel = lp.tcp_travel_per_theta9(theta9);
                    let h = 1e-6;
                    let fd = (lp.desired_tcp(theta9 + h) - lp.desired_tcp(theta9 - h)).norm()
                        / (2.0 * h);
                    assert!(
                        (travel - fd).abs() < 1e-8,
                        "{urdf} {deflection}: {travel} {fd}"
                    );
                    assert!((travel - 0.3).abs() < 1e-12, "{urdf} {tilt:?}: {travel}");
                }
            }
        }
    }
}
