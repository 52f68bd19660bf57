//! Independent forward-kinematics checks of a planned crossing, shared by
//! `tests/plan_crossing.rs` and `tests/properties.rs`: every sample's TCP and tool axis by
//! [`Robot::tcp_frame`](wristcross::kinematics::Robot::tcp_frame) of the robot, against the desired
//! path of the loop ([`ClosedLoop::desired_frame`]) at the sample's θ9. Nothing of the planner's
//! bookkeeping (series, follower, steps) is used.

use nalgebra::{Isometry3, Vector3};
use wristcross::kinematics::joints::{J7, J9};
use wristcross::kinematics::ClosedLoop;
use wristcross::method::TrajectorySample;

/// Angle between two unit vectors (rad), robust near 0 (atan2 of the cross and dot products).
pub fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The FK TCP error (m) and tool-axis angle (rad) of the robot at sample `s` against the
/// desired frame at its θ9.
pub fn fk_errors(lp: &ClosedLoop, s: &TrajectorySample) -> (f64, f64) {
    fk_errors_placed(lp, &Isometry3::identity(), lp, s)
}

/// As [`fk_errors`], with the robot of `robot_loop` placed by `base` in the frame of
/// `path_loop`'s desired path: the TCP frame `base · X(θ)` is compared with
/// `path_loop.desired_frame(θ9)`. With a robot re-expressed in other link frames, `base` is
/// its root frame in the original's, and `path_loop` the original's loop.
pub fn fk_errors_placed(
    robot_loop: &ClosedLoop,
    base: &Isometry3<f64>,
    path_loop: &ClosedLoop,
    s: &TrajectorySample,
) -> (f64, f64) {
    let x = base * robot_loop.robot.tcp_frame(&s.joints_rad);
    let d = path_loop.desired_frame(s.q[J9]);
    let tcp_err = (x.translation.vector - d.translation.vector).norm();
    let z = Vector3::z();
    let tool_angle = angle(&(x.rotation * z), &(d.rotation * z));
    (tcp_err, tool_angle)
}

/// The worst figures of a sampled trajectory ([`check_samples`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct FkWorst {
    /// Largest TCP distance from the desired path (m).
    pub tcp_m: f64,
    /// Largest tool-axis angle from the desired direction (rad).
    pub tool_rad: f64,
    /// Largest |tool angle − |θ7|| (rad): the tool deviates by exactly |θ7| (Section 2).
    pub tool_vs_theta7_rad: f64,
}

/// FK checks of `samples` (see [`fk_errors_placed`]): every value finite, the TCP on the
/// desired path within `tcp_tol_m`, the tool within `deviation_rad + angle_tol_rad` of its
/// desired direction and within `angle_tol_rad` of |θ7|. Returns the worst figures or the first
/// failure as a message.
pub fn check_samples(
    robot_loop: &ClosedLoop,
    base: &Isometry3<f64>,
    path_loop: &ClosedLoop,
    samples: &[TrajectorySample],
    deviation_rad: f64,
    tcp_tol_m: f64,
    angle_tol_rad: f64,
) -> Result<FkWorst, String> {
    let mut w = FkWorst::default();
    if samples.is_empty() {
        return Err("no samples".into());
    }
    for s in samples {
        let finite = s.time_s.is_finite()
            && s.q.iter().all(|v| v.is_finite())
            && s.joints_rad.iter().all(|v| v.is_finite())
            && s.rates_rad_s.iter().all(|v| v.is_finite())
            && s.c4_per_c9.is_finite()
            && s.joint4_acceleration_rad_s2.is_finite();
        if !finite {
            return Err(format!(
                "a non-finite value in the sample at t = {}",
                s.time_s
            ));
        }
        let (tcp, tool) = fk_errors_placed(robot_loop, base, path_loop, s);
        let off = (tool - s.q[J7].abs()).abs();
        w.tcp_m = w.tcp_m.max(tcp);
        w.tool_rad = w.tool_rad.max(tool);
        w.tool_vs_theta7_rad = w.tool_vs_theta7_rad.max(off);
        if tcp > tcp_tol_m {
            return Err(format!(
                "TCP {tcp:e} m off the desired path at t = {} s",
                s.time_s
            ));
        }
        if tool > deviation_rad.abs() + angle_tol_rad {
            return Err(format!(
                "tool {:e}° from its desired direction at t = {} s, above the reported \
                 deviation {:e}°",
                tool.to_degrees(),
                s.time_s,
                deviation_rad.to_degrees()
            ));
        }
        if off > angle_tol_rad {
            return Err(format!(
                "tool angle {:e}° differs from |θ7| {:e}° at t = {} s",
                tool.to_degrees(),
                s.q[J7].abs().to_degrees(),
                s.time_s
            ));
        }
    }
    Ok(w)
}
