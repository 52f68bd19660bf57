//! Reference postures chosen by the user (DESIGN 13): joint angles by URDF joint name, or a TCP
//! position and tool direction solved by inverse kinematics; the joint-5 angle then moved to the
//! nearby posture where ω4 ∥ ω6 (Section 3.1); the posture checked against the URDF's joint
//! limits and against the arm's own singularities (stretched or folded elbow, wrist centre over
//! the joint-1 axis).
//!
//! Angles in radians, lengths in metres; degrees only in messages.

use super::{Robot, DOF};
use crate::error::Fixed;
use crate::kinematics::screw::{closest_points, Screw};
use nalgebra::{Matrix6, Point3, Vector3, Vector6};
use serde::Serialize;
use std::f64::consts::TAU;

/// Why a posture cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PostureError {
    /// A joint name that is not one of the chain's six moving joints.
    #[error(
        "'{name}' is not a moving joint of the chain (its joints: {known}; or j1 … j6 by number)"
    )]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The chain's moving joints, comma separated.
        known: String,
    },
    /// The same joint named twice (by name and by number).
    #[error("joint '{name}' is given twice")]
    Repeated {
        /// The joint's URDF name.
        name: String,
    },
    /// Inverse kinematics found no posture with the requested TCP and tool direction.
    #[error(
        "no posture reaches TCP {tcp_m:?} m with tool direction {direction:?} from the seed \
         posture: damped Newton stopped after {iterations} iterations, {position_m:.3e} m and \
         {angle_deg:.3e}° from it (out of reach, or start it elsewhere with `near:`)"
    )]
    Unreachable {
        /// The requested TCP (m).
        tcp_m: [f64; 3],
        /// The requested tool direction (unit).
        direction: [f64; 3],
        /// Iterations made.
        iterations: usize,
        /// The TCP's distance from the target at the end (m).
        position_m: f64,
        /// The tool direction's angle from the target at the end (deg).
        angle_deg: f64,
    },
    /// No joint-5 angle makes ω4 ∥ ω6.
    #[error("no joint-5 angle makes the joint-4 and joint-6 axes parallel at this posture")]
    NoParallel,
    /// A joint of the reference posture is beyond its URDF position limit.
    #[error(
        "joint '{joint}' at {}° is beyond its URDF limits [{}°, {}°]{note}",
        Fixed(*value_deg, 6),
        Fixed(*lower_deg, 6),
        Fixed(*upper_deg, 6)
    )]
    BeyondLimit {
        /// The joint's URDF name.
        joint: String,
        /// Its angle (deg).
        value_deg: f64,
        /// Lower limit (deg).
        lower_deg: f64,
        /// Upper limit (deg).
        upper_deg: f64,
        /// For joint 5: that it was moved to ω4 ∥ ω6.
        note: String,
    },
}

/// Slack on the URDF limits for a reference posture (rad): rounding of a value written at a
/// limit in degrees.
pub(crate) const LIMIT_SLACK_RAD: f64 = 1e-9;

/// Two candidate joint-5 angles of [`nearest_parallel_theta5`] as near as each other to the
/// given θ5 within this (rad) are a tie, which goes to the one found first (ω6 = +ω4, then the
/// smaller angle; DESIGN 13.3). The value is empirical.
const THETA5_TIE_RAD: f64 = 1e-12;

/// The index (0-5) of a chain joint named `name`: its URDF name, or `j1` … `j6` by number
/// where no moving joint of the chain has that name.
pub(crate) fn joint_index(robot: &Robot, name: &str) -> Result<usize, PostureError> {
    if let Some(i) = robot.joints.iter().position(|j| j.name == name) {
        return Ok(i);
    }
    let by_number = name
        .strip_prefix('j')
        .or_else(|| name.strip_prefix('J'))
        .and_then(|n| n.parse::<usize>().ok())
        .filter(|n| (1..=DOF).contains(n));
    by_number
        .map(|n| n - 1)
        .ok_or_else(|| PostureError::UnknownJoint {
            name: name.to_string(),
            known: robot.joint_names().join(", "),
        })
}

/// The posture with the named joints at their angles (rad) and every other joint at 0.
pub fn named_posture(robot: &Robot, angles: &[(&str, f64)]) -> Result<[f64; DOF], PostureError> {
    let mut q = [0.0; DOF];
    let mut given = [false; DOF];
    for (name, angle) in angles {
        let i = joint_index(robot, name)?;
        if given[i] {
            return Err(PostureError::Repeated {
                name: robot.joints[i].name.clone(),
            });
        }
        given[i] = true;
        q[i] = *angle;
    }
    Ok(q)
}

/// Where inverse kinematics stops: the TCP within this of its target (m) and the tool direction
/// within this of its own (rad).
pub(crate) const IK_TOLERANCE: f64 = 1e-12;
/// Most damped Newton iterations of [`solve_tcp`].
pub(crate) const IK_MAX_ITERATIONS: usize = 500;
/// The damping λ the Levenberg-Marquardt iteration of [`solve_tcp`] starts from (DESIGN 13.2;
/// in the unit of JᵀJ).
const IK_INITIAL_DAMPING: f64 = 1e-3;
/// λ is multiplied by this after a step that lowers |r| (DESIGN 13.2).
const IK_DAMPING_DECREASE: f64 = 0.1;
/// λ is multiplied by this after a step that does not lower |r|, or whose system is singular
/// (DESIGN 13.2).
const IK_DAMPING_INCREASE: f64 = 10.0;
/// Most increases of λ in one iteration before [`solve_tcp`] gives up (DESIGN 13.2: up to 30).
const IK_DAMPING_TRIES: usize = 30;
/// The least damping λ (same unit as [`IK_INITIAL_DAMPING`]): the decreases stop here; the
/// value is empirical.
const IK_MIN_DAMPING: f64 = 1e-15;

/// Inverse kinematics on position and direction (DESIGN 13.2): the posture nearest `seed` in
/// the sense of damped Newton (Levenberg-Marquardt) from it, whose TCP is `tcp` (m, root frame)
/// and whose tool direction (joint-6 axis out of the flange) is `direction` (normalised here).
///
/// The residual is `(p(q) − p*, u(q) − u*)`, its Jacobian column for joint i
/// `(ωᵢ × p + vᵢ, ωᵢ × u)` from the joint screws (Eq. (A1)). Joint 6 moves neither (the TCP is on
/// its axis), so its angle stays the seed's; the damping keeps every step least-norm.
pub fn solve_tcp(
    robot: &Robot,
    tcp: &Point3<f64>,
    direction: &Vector3<f64>,
    seed: &[f64; DOF],
) -> Result<[f64; DOF], PostureError> {
    let target_u = direction.normalize();
    let residual = |q: &[f64; DOF]| -> Vector6<f64> {
        let x = robot.tcp_frame(q);
        let p = x.translation.vector - tcp.coords;
        let u = x.rotation * Vector3::z() - target_u;
        Vector6::new(p.x, p.y, p.z, u.x, u.y, u.z)
    };
    let mut q = *seed;
    let mut r = residual(&q);
    let mut lambda = IK_INITIAL_DAMPING;
    let mut iterations = 0;
    let done = |r: &Vector6<f64>| {
        r.fixed_rows::<3>(0).norm() < IK_TOLERANCE && r.fixed_rows::<3>(3).norm() < IK_TOLERANCE
    };
    while !done(&r) && iterations < IK_MAX_ITERATIONS {
        iterations += 1;
        let x = robot.tcp_frame(&q);
        let p = x.translation.vector;
        let u = x.rotation * Vector3::z();
        let s = robot.joint_screws(&q);
        let j = Matrix6::from_fn(|row, c| {
            let dp = s[c].w.cross(&p) + s[c].v;
            let du = s[c].w.cross(&u);
            if row < 3 {
                dp[row]
            } else {
                du[row - 3]
            }
        });
        let jt = j.transpose();
        let mut improved = false;
        for _ in 0..IK_DAMPING_TRIES {
            let a = jt * j + Matrix6::identity() * lambda;
            let Some(step) = a.lu().solve(&(jt * r)) else {
                lambda *= IK_DAMPING_INCREASE;
                continue;
            };
            let trial: [f64; DOF] = std::array::from_fn(|i| q[i] - step[i]);
            let rt = residual(&trial);
            if rt.norm() < r.norm() {
                q = trial;
                r = rt;
                lambda = (lambda * IK_DAMPING_DECREASE).max(IK_MIN_DAMPING);
                improved = true;
                break;
            }
            lambda *= IK_DAMPING_INCREASE;
        }
        if !improved {
            break;
        }
    }
    if done(&r) {
        return Ok(q);
    }
    let x = robot.tcp_frame(&q);
    let u = x.rotation * Vector3::z();
    Err(PostureError::Unreachable {
        tcp_m: [tcp.x, tcp.y, tcp.z],
        direction: [target_u.x, target_u.y, target_u.z],
        iterations,
        position_m: r.fixed_rows::<3>(0).norm(),
        angle_deg: u
            .cross(&target_u)
            .norm()
            .atan2(u.dot(&target_u))
            .to_degrees(),
    })
}

/// The joint-5 angles (rad, in (−π, π]) at which ω6 is parallel to ω4 (`+`, ω6 = ω4) or
/// anti-parallel (`−`, ω6 = −ω4), where they exist. They do not depend on joints 1-4 and 6:
/// joints 1-3 carry ω4, ω5 and ω6 together, and ω4 is its own joint's axis.
pub(crate) fn parallel_roots(robot: &Robot, tol_rad: f64) -> Vec<f64> {
    let s = robot.joint_screws(&[0.0; DOF]);
    let (w4, w5, w6) = (s[3].w, s[4].w, s[5].w);
    let mut out = Vec::new();
    for target in [w4, -w4] {
        if (w6.dot(&w5) - target.dot(&w5)).abs() > tol_rad {
            continue;
        }
        let a = w6 - w5 * w6.dot(&w5);
        let b = target - w5 * target.dot(&w5);
        if a.norm() < tol_rad || b.norm() < tol_rad {
            out.push(0.0);
            break;
        }
        out.push(a.cross(&b).dot(&w5).atan2(a.dot(&b)));
    }
    out
}

/// The joint-5 angle of ω4 ∥ ω6 nearest `theta5` (rad), DESIGN 13.3: among the roots of
/// [`parallel_roots`] shifted by whole turns, the nearest to `theta5` within joint 5's URDF
/// limits (any, where none is within them); a tie goes to ω6 = +ω4, then to the smaller angle.
pub fn nearest_parallel_theta5(robot: &Robot, theta5: f64, tol_rad: f64) -> Option<f64> {
    let roots = parallel_roots(robot, tol_rad);
    let l = &robot.joints[4].limits;
    let inside = |v: f64| {
        l.lower.is_none_or(|lo| v >= lo - LIMIT_SLACK_RAD)
            && l.upper.is_none_or(|hi| v <= hi + LIMIT_SLACK_RAD)
    };
    let mut best: Option<(bool, f64, f64)> = None;
    for root in roots {
        let k0 = ((theta5 - root) / TAU).round();
        for k in [k0 - 1.0, k0, k0 + 1.0] {
            let v = root + k * TAU;
            let cand = (!inside(v), (v - theta5).abs(), v);
            let better = match best {
                None => true,
                Some(b) => (!cand.0 && b.0) || (cand.0 == b.0 && cand.1 < b.1 - THETA5_TIE_RAD),
            };
            if better {
                best = Some(cand);
            }
        }
    }
    best.map(|b| b.2)
}

/// The reference posture at `q` (DESIGN 13.3): `q` with joint 5 moved to the nearest angle of
/// ω4 ∥ ω6 ([`nearest_parallel_theta5`]).
pub fn reference_near(
    robot: &Robot,
    q: &[f64; DOF],
    tol_rad: f64,
) -> Result<[f64; DOF], PostureError> {
    let t5 = nearest_parallel_theta5(robot, q[4], tol_rad).ok_or(PostureError::NoParallel)?;
    let mut r = *q;
    r[4] = t5;
    Ok(r)
}

/// The reference posture from a guess `q` (DESIGN 13.3): joint 5 moved to ω4 ∥ ω6
/// ([`reference_near`], within the wrist-detection tolerance), and the result checked against
/// the URDF limits ([`check_limits`]). The one path from a given posture to a reference, for
/// the task's `posture:` and the `--posture` of `inspect` and `trace`.
pub(crate) fn reference_posture(robot: &Robot, q: &[f64; DOF]) -> Result<[f64; DOF], PostureError> {
    let r = reference_near(
        robot,
        q,
        crate::kinematics::wrist::Tolerance::default().angle_rad,
    )?;
    check_limits(robot, &r)?;
    Ok(r)
}

/// [`reference_posture`] from angles (rad) by URDF joint name or `j1` … `j6`
/// ([`named_posture`]; the others at 0): the `--posture` option.
pub(crate) fn reference_from_angles(
    robot: &Robot,
    angles: &[(String, f64)],
) -> Result<[f64; DOF], PostureError> {
    let pairs: Vec<(&str, f64)> = angles.iter().map(|(n, a)| (n.as_str(), *a)).collect();
    reference_posture(robot, &named_posture(robot, &pairs)?)
}

/// Every joint of `q` within its URDF position limits (with [`LIMIT_SLACK_RAD`]); the first
/// beyond them is the error.
pub fn check_limits(robot: &Robot, q: &[f64; DOF]) -> Result<(), PostureError> {
    for (i, j) in robot.joints.iter().enumerate() {
        let (lo, hi) = (
            j.limits.lower.unwrap_or(f64::NEG_INFINITY),
            j.limits.upper.unwrap_or(f64::INFINITY),
        );
        if q[i] < lo - LIMIT_SLACK_RAD || q[i] > hi + LIMIT_SLACK_RAD {
            return Err(PostureError::BeyondLimit {
                joint: j.name.clone(),
                value_deg: q[i].to_degrees(),
                lower_deg: lo.to_degrees(),
                upper_deg: hi.to_degrees(),
                note: if i == 4 {
                    " (joint 5 moved to the nearest angle of ω4 ∥ ω6)".into()
                } else {
                    String::new()
                },
            });
        }
    }
    Ok(())
}

/// How close a posture is to the arm's own singularities (DESIGN 13.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ArmMeasures {
    /// The elbow angle (deg, 0..180) at the joint-3 axis between the joint-2 axis and the wrist
    /// centre, in the plane normal to joint 3: 180° stretched, 0° folded; `None` where joints 2
    /// and 3 are not parallel.
    pub elbow_deg: Option<f64>,
    /// The lever of joint 1 on the wrist centre across the arm's plane (m): |(ω1 × (W − P1))·ω2|,
    /// the rate at which joint 1 moves the wrist centre out of the plane swept by joints 2 and
    /// 3; 0 with the wrist centre over the joint-1 axis (or in the plane of joints 1 and 2).
    pub shoulder_lever_m: f64,
}

/// Warn when the elbow angle is within this of 0° or 180° (deg).
pub(crate) const ELBOW_WARN_DEG: f64 = 10.0;
/// Warn when the shoulder lever is below this (m).
pub(crate) const SHOULDER_WARN_M: f64 = 0.05;
/// Joints 2 and 3 are parallel, and the elbow angle is measured, when the sine of the angle
/// between their axes is below this (dimensionless); the value is empirical.
const ARM_PARALLEL_SINE: f64 = 1e-6;

/// The wrist centre at `q`: the point of the joint-4 axis nearest the joint-5 axis (m).
pub(crate) fn wrist_centre(robot: &Robot, q: &[f64; DOF]) -> Point3<f64> {
    let s = robot.joint_screws(q);
    closest_points(&s[3], &s[4]).map_or_else(|| s[3].point_on_line(), |(on4, _)| on4)
}

/// The measures of [`ArmMeasures`] at `q`.
pub fn arm_measures(robot: &Robot, q: &[f64; DOF]) -> ArmMeasures {
    let s = robot.joint_screws(q);
    let w = wrist_centre(robot, q);
    let (s1, s2, s3) = (s[0], s[1], s[2]);
    let parallel = s2.w.cross(&s3.w).norm() < ARM_PARALLEL_SINE;
    let elbow_deg = parallel.then(|| {
        // in the plane normal to ω3: the feet of the joint-2 axis and of W from the joint-3 axis
        let n = s3.w;
        let e = s3.point_on_line();
        let flat = |v: Vector3<f64>| v - n * v.dot(&n);
        let to_s = flat(s2.point_on_line() - e);
        let to_w = flat(w - e);
        to_s.cross(&to_w).norm().atan2(to_s.dot(&to_w)).to_degrees()
    });
    let lever = s1.w.cross(&(w - s1.point_on_line())).dot(&s2.w).abs();
    ArmMeasures {
        elbow_deg,
        shoulder_lever_m: lever,
    }
}

/// The warnings of DESIGN 13.5 for `q`: one sentence per arm singularity near it.
pub fn singularity_warnings(robot: &Robot, q: &[f64; DOF]) -> Vec<String> {
    let m = arm_measures(robot, q);
    let mut out = Vec::new();
    if let Some(e) = m.elbow_deg {
        if e > 180.0 - ELBOW_WARN_DEG {
            out.push(format!(
                "the elbow is stretched (elbow angle {e:.3}°, within {ELBOW_WARN_DEG}° of 180°): \
                 an arm singularity, where path following fails at full reach; bend the elbow \
                 (`posture:`)"
            ));
        } else if e < ELBOW_WARN_DEG {
            out.push(format!(
                "the elbow is folded (elbow angle {e:.3}°, within {ELBOW_WARN_DEG}° of 0°): an \
                 arm singularity; open the elbow (`posture:`)"
            ));
        }
    }
    if m.shoulder_lever_m < SHOULDER_WARN_M {
        out.push(format!(
            "the wrist centre is over the joint-1 axis (joint 1 moves it {:.4} m/rad across the \
             arm's plane, below {SHOULDER_WARN_M} m/rad): a shoulder singularity",
            m.shoulder_lever_m
        ));
    }
    out
}

/// The joint-screw pair used by tests: ω4 and ω6 at `q` (unit directions).
pub fn axes_4_6(robot: &Robot, q: &[f64; DOF]) -> (Vector3<f64>, Vector3<f64>) {
    let s: [Screw; DOF] = robot.joint_screws(q);
    (s[3].w, s[5].w)
}
