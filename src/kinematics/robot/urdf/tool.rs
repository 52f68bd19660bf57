//! Phase 4 of loading a URDF: the tool. The tip link (named, or `tcp`, or the single leaf
//! reached through six moving joints), the tip link origin on the joint-6 axis, and the tool
//! contact point (TCP) `tool_length` beyond it along that axis, out of the flange
//! ([`tool_direction`]); last, every axis line and the TCP within a robot's reach.

use super::super::{RevoluteJoint, DOF};
use super::tree::Tree;
use crate::error::RobotError;
use crate::kinematics::screw::{closest_points, Screw};
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashSet;
use std::path::Path;

/// How far (m) the tip link origin may sit off the joint-6 axis line.
pub(crate) const TOOL_AXIS_TOLERANCE_M: f64 = 1e-6;

/// The farthest a joint axis or the TCP may lie from the base at the zero posture (m): ten
/// times the reach of the largest industrial arms.
pub(crate) const MAX_REACH_M: f64 = 100.0;

/// [`tool_direction`] takes the tip link origin's side of the wrist along the joint-6 axis when
/// it is farther than this from the wrist point (m); nearer, the tip link's +z decides. The
/// value is empirical.
const TIP_ALONG_MIN_M: f64 = 1e-9;

/// [`tool_direction`] takes the sense of the tip link's +z along the joint-6 axis when their
/// dot product is larger than this in magnitude (dimensionless, unit vectors); smaller, the
/// axis as written. The value is empirical.
const TIP_Z_MIN: f64 = 1e-9;

/// `align_rotation` returns the identity when the cross product of its two unit vectors is
/// shorter than this (dimensionless, the sine of their angle) and they point the same way:
/// near the bottom of the normal `f64` range, a sine that is zero but for rounding. The value
/// is empirical.
const NO_TURN_SINE: f64 = 1e-300;

/// `align_rotation` turns about the cross product of its two unit vectors where its length, the
/// sine of their angle, exceeds this times max(1, |cos|) (dimensionless), or where they point
/// the same way; otherwise (opposite to rounding) about the fallback axis. The value is
/// empirical.
const CROSS_AXIS_MIN_SINE: f64 = 1e-12;

/// A tool length (m) the TCP can be moved by: finite and not negative.
pub(super) fn check_length(tool_length_m: f64, path: &Path) -> Result<(), RobotError> {
    if !tool_length_m.is_finite() || tool_length_m < 0.0 {
        return Err(RobotError::BadToolLength {
            path: path.to_path_buf(),
            value: tool_length_m,
        });
    }
    Ok(())
}

/// The tip link: `tip` where given (it must be a link), otherwise the link `tcp` if present,
/// otherwise the single leaf link reached through six moving joints.
pub(super) fn tip_link(tree: &Tree, tip: Option<&str>, path: &Path) -> Result<String, RobotError> {
    match tip {
        Some(t) if tree.links.contains(t) => Ok(t.to_string()),
        Some(t) => Err(RobotError::NoSuchTip {
            path: path.to_path_buf(),
            tip: t.to_string(),
            links: tree.link_list(),
        }),
        None if tree.links.contains("tcp") => Ok("tcp".to_string()),
        None => single_leaf(tree, path),
    }
}

/// The one leaf link reached through six moving joints, or the leaves listed with their
/// counts.
fn single_leaf(tree: &Tree, path: &Path) -> Result<String, RobotError> {
    let urdf = tree.urdf;
    let has_child: HashSet<&str> = urdf.joints.iter().map(|j| j.parent.link.as_str()).collect();
    let mut leaves: Vec<(&str, usize)> = urdf
        .links
        .iter()
        .filter(|l| !has_child.contains(l.name.as_str()))
        .map(|l| {
            let n = tree.chains[l.name.as_str()]
                .iter()
                .filter(|&&j| tree.is_moving(j))
                .count();
            (l.name.as_str(), n)
        })
        .collect();
    leaves.sort_unstable();
    let six: Vec<&str> = leaves
        .iter()
        .filter(|(_, n)| *n == DOF)
        .map(|(l, _)| *l)
        .collect();
    match six.as_slice() {
        [one] => Ok(one.to_string()),
        _ => {
            let list: Vec<String> = leaves
                .iter()
                .map(|(l, n)| format!("'{l}' ({n} moving joints)"))
                .collect();
            Err(RobotError::AmbiguousTip {
                path: path.to_path_buf(),
                reason: format!(
                    "{} leaf links are reached through six moving joints; leaves: {}",
                    six.len(),
                    list.join(", ")
                ),
            })
        }
    }
}

/// The TCP frame at the zero posture (root frame): the tip link origin, which must lie within
/// [`TOOL_AXIS_TOLERANCE_M`] of the joint-6 axis line, moved `tool_length_m` (m) along that
/// axis out of the flange; +z along the tool direction, x and y following the tip link frame.
pub(super) fn tcp_at_zero(
    joints: &[RevoluteJoint; DOF],
    tip_at_zero: &Isometry3<f64>,
    tool_length_m: f64,
    tip: &str,
    path: &Path,
) -> Result<Isometry3<f64>, RobotError> {
    let tip_point = Point3::from(tip_at_zero.translation.vector);
    let j6 = &joints[5].axis_at_zero;
    let foot = j6.point_on_line() + j6.w * (tip_point - j6.point_on_line()).dot(&j6.w);
    let off = (tip_point - foot).norm();
    if off > TOOL_AXIS_TOLERANCE_M {
        return Err(RobotError::ToolOffAxis {
            path: path.to_path_buf(),
            tip: tip.to_string(),
            distance_m: off,
        });
    }
    let u = tool_direction(&joints[4].axis_at_zero, j6, tip_at_zero);
    let tip_z = tip_at_zero.rotation * Vector3::z();
    let align = align_rotation(&tip_z, &u, &(tip_at_zero.rotation * Vector3::x()));
    Ok(Isometry3::from_parts(
        Translation3::from(foot.coords + u * (tip_point - foot).dot(&u) + u * tool_length_m),
        align * tip_at_zero.rotation,
    ))
}

/// Sane after loading: every axis line and the TCP within [`MAX_REACH_M`] of the base at the
/// zero posture, all finite (huge but finite numbers in a file would otherwise overflow into
/// NaN later).
pub(super) fn check_reach(
    joints: &[RevoluteJoint; DOF],
    tcp_at_zero: &Isometry3<f64>,
    path: &Path,
) -> Result<(), RobotError> {
    let far = |what: String, d: f64| {
        (d.is_nan() || d > MAX_REACH_M).then(|| RobotError::Unreachable {
            path: path.to_path_buf(),
            what,
            distance_m: d,
            limit_m: MAX_REACH_M,
        })
    };
    for j in joints {
        let a = j.axis_at_zero;
        let d = a.point_on_line().coords.norm()
            + if a.w.iter().all(|x| x.is_finite()) {
                0.0
            } else {
                f64::NAN
            };
        if let Some(e) = far(format!("the axis of joint '{}'", j.name), d) {
            return Err(e);
        }
    }
    match far("the TCP".into(), tcp_at_zero.translation.vector.norm()) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The joint-6 axis direction pointing out of the flange, towards the tool.
///
/// Geometric rule, independent of link frames: the direction along the joint-6 line from its
/// point nearest the joint-5 axis (the wrist) to the tip link origin. Where the tip link origin
/// is that point itself, the tip link's +z decides (ROS-Industrial's `tool0` has +z out of the
/// flange); failing that, the URDF's joint-6 axis as written.
pub(crate) fn tool_direction(j5: &Screw, j6: &Screw, tip: &Isometry3<f64>) -> Vector3<f64> {
    let tip_point = Point3::from(tip.translation.vector);
    let wrist = match closest_points(j6, j5) {
        Some((on6, _)) => on6,
        None => j6.point_on_line(),
    };
    let along = (tip_point - wrist).dot(&j6.w);
    let tip_z = (tip.rotation * Vector3::z()).dot(&j6.w);
    if along.abs() > TIP_ALONG_MIN_M {
        j6.w * along.signum()
    } else if tip_z.abs() > TIP_Z_MIN {
        j6.w * tip_z.signum()
    } else {
        j6.w
    }
}

/// The least rotation carrying unit vector `from` onto unit vector `to`, exact for tiny angles
/// (atan2 of the cross and dot products, where `acos` would round angles below ~1e-8 to zero);
/// for opposite vectors, a half turn about `fallback`.
fn align_rotation(
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    fallback: &Vector3<f64>,
) -> UnitQuaternion<f64> {
    let cross = from.cross(to);
    let sin = cross.norm();
    let cos = from.dot(to);
    if sin < NO_TURN_SINE && cos > 0.0 {
        return UnitQuaternion::identity();
    }
    let axis = if sin > CROSS_AXIS_MIN_SINE * cos.abs().max(1.0) || cos > 0.0 {
        Unit::new_normalize(cross)
    } else {
        Unit::new_normalize(*fallback)
    };
    UnitQuaternion::from_axis_angle(&axis, sin.atan2(cos))
}
