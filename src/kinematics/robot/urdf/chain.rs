//! Phase 3 of loading a URDF: the joints of the span from the root link to the tip, walked in
//! order. Fixed joints fold into the frame carried along; each revolute or continuous joint
//! becomes the screw of its axis line at the zero posture, in the root frame (Section 2, the
//! product-of-exponentials form of [`super::super`]). Prismatic, planar, floating, spherical
//! and mimic joints are refused, and so is a span without exactly six moving joints.

use super::super::{ChainJoint, JointLimits, RevoluteJoint, DOF};
use crate::error::RobotError;
use crate::kinematics::screw::Screw;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::path::Path;
use urdf_rs::JointType;

/// A joint axis written with a length below this (in the file's numbers) is zero and refused;
/// the value is empirical.
const ZERO_AXIS_NORM: f64 = 1e-12;

/// The six moving joints of the span, every joint of it for listings, and the tip link frame
/// at the zero posture (in the root frame).
pub(super) struct Chain {
    /// The moving joints, root to tip.
    pub joints: [RevoluteJoint; DOF],
    /// Every joint of the span, fixed ones included.
    pub chain: Vec<ChainJoint>,
    /// The tip link frame at the zero posture (m, in the root frame).
    pub tip_at_zero: Isometry3<f64>,
}

/// Where the walk starts and ends, for the messages: the root and tip link names, and whether
/// the root was given (a refused joint above the robot's base then gets no hint to give one).
pub(super) struct Ends<'a> {
    /// The root link.
    pub root: &'a str,
    /// The tip link.
    pub tip: &'a str,
    /// Whether `root` was chosen rather than the tree's root.
    pub root_given: bool,
}

/// Walks `span` (indices into `urdf.joints`, root to tip) into the chain; `path` names the file
/// in errors.
pub(super) fn walk(
    urdf: &urdf_rs::Robot,
    span: &[usize],
    ends: &Ends,
    path: &Path,
) -> Result<Chain, RobotError> {
    let mut frame = Isometry3::identity();
    let mut moving = Vec::new();
    let mut chain = Vec::new();
    for &j in span {
        let joint = &urdf.joints[j];
        let kind = kind_name(&joint.joint_type);
        refuse_unsupported(joint, kind, ends.root_given, path)?;
        frame *= pose(&joint.origin);
        chain.push(ChainJoint {
            name: joint.name.clone(),
            kind: kind.to_string(),
            child: joint.child.link.clone(),
            origin_xyz_m: joint.origin.xyz.0,
            origin_rpy_rad: joint.origin.rpy.0,
            axis_xyz: (kind != "fixed").then_some(joint.axis.xyz.0),
        });
        if kind != "fixed" {
            moving.push(revolute(joint, kind == "continuous", &frame, path)?);
        }
    }
    if moving.len() != DOF {
        let names: Vec<&str> = moving.iter().map(|j| j.name.as_str()).collect();
        return Err(RobotError::WrongDof {
            path: path.to_path_buf(),
            root: ends.root.to_string(),
            tip: ends.tip.to_string(),
            count: moving.len(),
            names: if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            },
        });
    }
    let joints: [RevoluteJoint; DOF] = match moving.try_into() {
        Ok(j) => j,
        Err(_) => unreachable!("length checked above"),
    };
    Ok(Chain {
        joints,
        chain,
        tip_at_zero: frame,
    })
}

/// The URDF's name of a joint type.
fn kind_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Fixed => "fixed",
        JointType::Prismatic => "prismatic",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

/// Refuses a joint of the chain that is neither revolute, continuous nor fixed (with a hint to
/// start the chain below it where no root was given), and a mimic joint.
fn refuse_unsupported(
    joint: &urdf_rs::Joint,
    kind: &str,
    root_given: bool,
    path: &Path,
) -> Result<(), RobotError> {
    if !matches!(kind, "revolute" | "continuous" | "fixed") {
        // below it, the link a chain of six revolute joints could start at
        let below = &joint.child.link;
        let hint = if root_given {
            String::new()
        } else {
            format!(
                "; if it lies above the robot's base (a linear track, a world frame), start \
                 the chain below it: `root: {below}` (or the robot's base link) in the task, \
                 --root on inspect and trace"
            )
        };
        return Err(RobotError::UnsupportedJoint {
            path: path.to_path_buf(),
            joint: joint.name.clone(),
            kind: kind.to_string(),
            hint,
        });
    }
    if let Some(m) = &joint.mimic {
        return Err(RobotError::Mimic {
            path: path.to_path_buf(),
            joint: joint.name.clone(),
            leader: m.joint.clone(),
        });
    }
    Ok(())
}

/// A moving joint whose frame at the zero posture is `frame` (root frame): its axis line there
/// as a screw of unit direction, and its limits (rad, rad/s; none for a continuous joint, no
/// velocity where the URDF gives 0). Refused where the axis is zero or a revolute joint has no
/// `<limit>`.
fn revolute(
    joint: &urdf_rs::Joint,
    continuous: bool,
    frame: &Isometry3<f64>,
    path: &Path,
) -> Result<RevoluteJoint, RobotError> {
    let a = Vector3::from(joint.axis.xyz.0);
    if a.norm() < ZERO_AXIS_NORM {
        return Err(RobotError::ZeroAxis {
            path: path.to_path_buf(),
            joint: joint.name.clone(),
            axis: format!("{} {} {}", a.x, a.y, a.z),
        });
    }
    // scaled by its largest component first: the norm of an axis such as
    // `0 1 -1e308` overflows to ∞ and would normalise it to zero (DESIGN 17.3)
    let direction = frame.rotation * (a / a.amax()).normalize();
    let point = Point3::from(frame.translation.vector);
    let l = &joint.limit;
    if !continuous && l.lower == 0.0 && l.upper == 0.0 {
        return Err(RobotError::MissingLimit {
            path: path.to_path_buf(),
            joint: joint.name.clone(),
        });
    }
    Ok(RevoluteJoint {
        name: joint.name.clone(),
        axis_at_zero: Screw::line(&point, &direction),
        limits: JointLimits {
            lower: (!continuous).then_some(l.lower),
            upper: (!continuous).then_some(l.upper),
            velocity: (l.velocity > 0.0).then_some(l.velocity),
        },
    })
}

/// A URDF `origin` (m, and roll-pitch-yaw in rad) as a rigid displacement.
fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}
