//! Loading a 6R chain from a URDF (urdf-rs), as vendor files write them: joint frames from
//! `origin xyz/rpy` (not D-H), any axis vector, fixed joints folded into their neighbours, side
//! branches off the chain, unresolved meshes and transmissions ignored.
//!
//! The tip link is, unless named, the link `tcp` if present, otherwise the single leaf link
//! reached through six moving joints. The tool contact point is the tip link origin moved by
//! `tool_length` along the joint-6 axis out of the flange (see [`tool_direction`]).

use super::{ChainJoint, JointLimits, RevoluteJoint, Robot, DOF};
use crate::error::RobotError;
use crate::io::bounded::{read_limited, xml_depth, ReadError, MAX_URDF_BYTES, MAX_XML_DEPTH};
use crate::kinematics::screw::{closest_points, Screw};
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;
use urdf_rs::JointType;

/// How far (m) the tip link origin may sit off the joint-6 axis line.
pub const TOOL_AXIS_TOLERANCE_M: f64 = 1e-6;

/// Reads a URDF file and extracts the chain to `tip` (or the default tip).
///
/// `tool_length` (m, ≥ 0) moves the TCP beyond the tip link origin along the joint-6 axis.
/// Files larger than [`MAX_URDF_BYTES`] are refused without being read further.
pub fn load_robot(path: &Path, tip: Option<&str>, tool_length: f64) -> Result<Robot, RobotError> {
    load_robot_rooted(path, None, tip, tool_length)
}

/// As [`load_robot`], the chain starting at link `root` when given (DESIGN 13.4): joints above
/// it (a linear track, a world frame) are outside the chain, and the root frame is that link's.
/// `root` must be the tip's ancestor; without it the chain starts at the tree's root.
pub fn load_robot_rooted(
    path: &Path,
    root: Option<&str>,
    tip: Option<&str>,
    tool_length: f64,
) -> Result<Robot, RobotError> {
    let text = read_limited(path, MAX_URDF_BYTES).map_err(|e| match e {
        ReadError::Io(source) => RobotError::Io {
            path: path.to_path_buf(),
            source,
        },
        ReadError::TooLarge { bytes } => RobotError::TooLarge {
            path: path.to_path_buf(),
            bytes,
            limit: MAX_URDF_BYTES,
        },
    })?;
    load_robot_str_rooted(&text, path, root, tip, tool_length)
}

/// As [`load_robot`], from the text of a URDF; `path` names it in errors.
///
/// Before the XML parser sees the text, its size is checked against [`MAX_URDF_BYTES`] and its
/// element nesting against [`MAX_XML_DEPTH`] ([`xml_depth`], linear time), since the parser
/// recurses once per level and would exhaust the stack on a deeply nested file.
pub fn load_robot_str(
    text: &str,
    path: &Path,
    tip: Option<&str>,
    tool_length: f64,
) -> Result<Robot, RobotError> {
    load_robot_str_rooted(text, path, None, tip, tool_length)
}

/// As [`load_robot_str`], the chain starting at link `root` when given ([`load_robot_rooted`]).
pub fn load_robot_str_rooted(
    text: &str,
    path: &Path,
    root: Option<&str>,
    tip: Option<&str>,
    tool_length: f64,
) -> Result<Robot, RobotError> {
    let p = || path.to_path_buf();
    if !tool_length.is_finite() || tool_length < 0.0 {
        return Err(RobotError::BadToolLength {
            path: p(),
            value: tool_length,
        });
    }
    if text.len() as u64 > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge {
            path: p(),
            bytes: Some(text.len() as u64),
            limit: MAX_URDF_BYTES,
        });
    }
    if let Err(deep) = xml_depth(text, MAX_XML_DEPTH) {
        return Err(RobotError::TooDeep {
            path: p(),
            line: deep.line,
            depth: deep.depth,
            limit: MAX_XML_DEPTH,
        });
    }
    if let Some(what) = xacro_sign(text, path) {
        return Err(RobotError::Xacro { path: p(), what });
    }
    if let Some(found) = root_element(text).filter(|r| *r != "robot") {
        return Err(RobotError::NotARobot {
            path: p(),
            found: found.to_string(),
        });
    }
    let urdf = urdf_rs::read_from_string(text).map_err(|e| RobotError::Malformed {
        path: p(),
        message: e.to_string(),
    })?;
    for joint in &urdf.joints {
        check_finite(joint, path)?;
        check_limits(joint, path)?;
    }
    for (what, names) in [
        (
            "link",
            urdf.links
                .iter()
                .map(|l| l.name.as_str())
                .collect::<Vec<_>>(),
        ),
        (
            "joint",
            urdf.joints.iter().map(|j| j.name.as_str()).collect(),
        ),
    ] {
        let mut seen = HashSet::new();
        if let Some(name) = names.into_iter().find(|n| !seen.insert(*n)) {
            return Err(RobotError::DuplicateName {
                path: p(),
                what,
                name: name.to_string(),
            });
        }
    }
    let links: HashSet<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    // child link -> joint index
    let mut parent_of: HashMap<&str, usize> = HashMap::new();
    for (i, joint) in urdf.joints.iter().enumerate() {
        for link in [&joint.parent.link, &joint.child.link] {
            if !links.contains(link.as_str()) {
                return Err(RobotError::UnknownLink {
                    path: p(),
                    joint: joint.name.clone(),
                    link: link.clone(),
                });
            }
        }
        if let Some(&other) = parent_of.get(joint.child.link.as_str()) {
            return Err(RobotError::TwoParents {
                path: p(),
                link: joint.child.link.clone(),
                first: urdf.joints[other].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_of.insert(&joint.child.link, i);
    }
    // Walk every link to its root once, so that a cycle anywhere in the file is refused.
    let path_to_root = |link: &str| -> Result<Vec<usize>, RobotError> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        let mut cur = link;
        while let Some(&j) = parent_of.get(cur) {
            if !seen.insert(j) {
                return Err(RobotError::Cycle {
                    path: p(),
                    link: cur.to_string(),
                });
            }
            out.push(j);
            cur = &urdf.joints[j].parent.link;
        }
        out.reverse();
        Ok(out)
    };
    let mut chains: HashMap<&str, Vec<usize>> = HashMap::new();
    for link in &urdf.links {
        chains.insert(&link.name, path_to_root(&link.name)?);
    }
    let is_moving = |j: usize| {
        matches!(
            urdf.joints[j].joint_type,
            JointType::Revolute | JointType::Continuous
        )
    };
    let tip_name: String = match tip {
        Some(t) => {
            if !links.contains(t) {
                let mut names: Vec<&str> = links.iter().copied().collect();
                names.sort_unstable();
                return Err(RobotError::NoSuchTip {
                    path: p(),
                    tip: t.to_string(),
                    links: names.join(", "),
                });
            }
            t.to_string()
        }
        None if links.contains("tcp") => "tcp".to_string(),
        None => {
            let has_child: HashSet<&str> =
                urdf.joints.iter().map(|j| j.parent.link.as_str()).collect();
            let mut leaves: Vec<(&str, usize)> = urdf
                .links
                .iter()
                .filter(|l| !has_child.contains(l.name.as_str()))
                .map(|l| {
                    let n = chains[l.name.as_str()]
                        .iter()
                        .filter(|&&j| is_moving(j))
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
                [one] => one.to_string(),
                _ => {
                    let list: Vec<String> = leaves
                        .iter()
                        .map(|(l, n)| format!("'{l}' ({n} moving joints)"))
                        .collect();
                    return Err(RobotError::AmbiguousTip {
                        path: p(),
                        reason: format!(
                            "{} leaf links are reached through six moving joints; leaves: {}",
                            six.len(),
                            list.join(", ")
                        ),
                    });
                }
            }
        }
    };
    let full_chain = &chains[tip_name.as_str()];
    let tree_root = full_chain
        .first()
        .map(|&j| urdf.joints[j].parent.link.clone())
        .unwrap_or_else(|| tip_name.clone());
    // the chosen root (DESIGN 13.4): the chain starts after the joint whose parent it is
    let root_given = root.is_some();
    let (chain_idx, root) = match root {
        None => (full_chain.as_slice(), tree_root),
        Some(r) => {
            if !links.contains(r) {
                let mut names: Vec<&str> = links.iter().copied().collect();
                names.sort_unstable();
                return Err(RobotError::NoSuchRoot {
                    path: p(),
                    root: r.to_string(),
                    links: names.join(", "),
                });
            }
            let start = if r == tip_name {
                Some(full_chain.len())
            } else {
                full_chain
                    .iter()
                    .position(|&j| urdf.joints[j].parent.link == r)
            };
            let Some(start) = start else {
                let mut ancestors = vec![tree_root.as_str()];
                ancestors.extend(
                    full_chain
                        .iter()
                        .map(|&j| urdf.joints[j].child.link.as_str()),
                );
                return Err(RobotError::RootNotAncestor {
                    path: p(),
                    root: r.to_string(),
                    tip: tip_name.clone(),
                    ancestors: ancestors.join(", "),
                });
            };
            (&full_chain[start..], r.to_string())
        }
    };

    let mut frame = Isometry3::identity();
    let mut moving = Vec::new();
    let mut chain = Vec::new();
    for &j in chain_idx {
        let joint = &urdf.joints[j];
        let kind = match joint.joint_type {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Fixed => "fixed",
            JointType::Prismatic => "prismatic",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
            JointType::Spherical => "spherical",
        };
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
                path: p(),
                joint: joint.name.clone(),
                kind: kind.to_string(),
                hint,
            });
        }
        if let Some(m) = &joint.mimic {
            return Err(RobotError::Mimic {
                path: p(),
                joint: joint.name.clone(),
                leader: m.joint.clone(),
            });
        }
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
            let a = Vector3::from(joint.axis.xyz.0);
            if a.norm() < 1e-12 {
                return Err(RobotError::ZeroAxis {
                    path: p(),
                    joint: joint.name.clone(),
                    axis: format!("{} {} {}", a.x, a.y, a.z),
                });
            }
            // scaled by its largest component first: the norm of an axis such as
            // `0 1 -1e308` overflows to ∞ and would normalise it to zero (DESIGN 17.3)
            let direction = frame.rotation * (a / a.amax()).normalize();
            let point = Point3::from(frame.translation.vector);
            let continuous = kind == "continuous";
            let l = &joint.limit;
            if !continuous && l.lower == 0.0 && l.upper == 0.0 {
                return Err(RobotError::MissingLimit {
                    path: p(),
                    joint: joint.name.clone(),
                });
            }
            moving.push(RevoluteJoint {
                name: joint.name.clone(),
                axis_at_zero: Screw::line(&point, &direction),
                limits: JointLimits {
                    lower: (!continuous).then_some(l.lower),
                    upper: (!continuous).then_some(l.upper),
                    velocity: (l.velocity > 0.0).then_some(l.velocity),
                },
            });
        }
    }
    if moving.len() != DOF {
        let names: Vec<&str> = moving.iter().map(|j| j.name.as_str()).collect();
        return Err(RobotError::WrongDof {
            path: p(),
            root,
            tip: tip_name,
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
    let tip_at_zero = frame;
    let tip_point = Point3::from(tip_at_zero.translation.vector);
    let j6 = &joints[5].axis_at_zero;
    let foot = j6.point_on_line() + j6.w * (tip_point - j6.point_on_line()).dot(&j6.w);
    let off = (tip_point - foot).norm();
    if off > TOOL_AXIS_TOLERANCE_M {
        return Err(RobotError::ToolOffAxis {
            path: p(),
            tip: tip_name,
            distance_m: off,
        });
    }
    let u = tool_direction(&joints[4].axis_at_zero, j6, &tip_at_zero);
    let tip_z = tip_at_zero.rotation * Vector3::z();
    let align = align_rotation(&tip_z, &u, &(tip_at_zero.rotation * Vector3::x()));
    let tcp_at_zero = Isometry3::from_parts(
        Translation3::from(foot.coords + u * (tip_point - foot).dot(&u) + u * tool_length),
        align * tip_at_zero.rotation,
    );
    // sane after loading: every axis line and the TCP within reach of a robot, all finite
    // (huge but finite numbers in a file would otherwise overflow into NaN later)
    let far = |what: String, d: f64| {
        (d.is_nan() || d > MAX_REACH_M).then(|| RobotError::Unreachable {
            path: p(),
            what,
            distance_m: d,
            limit_m: MAX_REACH_M,
        })
    };
    for j in &joints {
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
    if let Some(e) = far("the TCP".into(), tcp_at_zero.translation.vector.norm()) {
        return Err(e);
    }
    Ok(Robot {
        name: urdf.name.clone(),
        root_link: root,
        tip_link: tip_name,
        joints,
        chain,
        tip_at_zero,
        tool_beyond_tip: tool_length,
        tcp_at_zero,
    })
}

/// The farthest a joint axis or the TCP may lie from the base at the zero posture (m): ten
/// times the reach of the largest industrial arms.
pub const MAX_REACH_M: f64 = 100.0;

/// The joint-6 axis direction pointing out of the flange, towards the tool.
///
/// Geometric rule, independent of link frames: the direction along the joint-6 line from its
/// point nearest the joint-5 axis (the wrist) to the tip link origin. Where the tip link origin
/// is that point itself, the tip link's +z decides (ROS-Industrial's `tool0` has +z out of the
/// flange); failing that, the URDF's joint-6 axis as written.
pub fn tool_direction(j5: &Screw, j6: &Screw, tip: &Isometry3<f64>) -> Vector3<f64> {
    let tip_point = Point3::from(tip.translation.vector);
    let wrist = match closest_points(j6, j5) {
        Some((on6, _)) => on6,
        None => j6.point_on_line(),
    };
    let along = (tip_point - wrist).dot(&j6.w);
    let tip_z = (tip.rotation * Vector3::z()).dot(&j6.w);
    if along.abs() > 1e-9 {
        j6.w * along.signum()
    } else if tip_z.abs() > 1e-9 {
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
    if sin < 1e-300 && cos > 0.0 {
        return UnitQuaternion::identity();
    }
    let axis = if sin > 1e-12 * cos.abs().max(1.0) || cos > 0.0 {
        Unit::new_normalize(cross)
    } else {
        Unit::new_normalize(*fallback)
    };
    UnitQuaternion::from_axis_angle(&axis, sin.atan2(cos))
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

fn check_finite(joint: &urdf_rs::Joint, path: &Path) -> Result<(), RobotError> {
    let l = &joint.limit;
    let fields: [(&'static str, &[f64]); 6] = [
        ("origin xyz", &joint.origin.xyz.0),
        ("origin rpy", &joint.origin.rpy.0),
        ("axis xyz", &joint.axis.xyz.0),
        ("limit lower", std::slice::from_ref(&l.lower)),
        ("limit upper", std::slice::from_ref(&l.upper)),
        ("limit velocity", std::slice::from_ref(&l.velocity)),
    ];
    for (field, values) in fields {
        if values.iter().any(|v| !v.is_finite()) {
            let value: Vec<String> = values.iter().map(|v| v.to_string()).collect();
            return Err(RobotError::NonFinite {
                path: path.to_path_buf(),
                joint: joint.name.clone(),
                field,
                value: value.join(" "),
            });
        }
    }
    Ok(())
}

/// What shows `text` to be an unexpanded xacro file, if anything: the `.xacro` file name, or an
/// element in the xacro namespace (`<xacro:…`) with its line.
fn xacro_sign(text: &str, path: &Path) -> Option<String> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
    {
        return Some("its name ends in .xacro".into());
    }
    text.lines().enumerate().find_map(|(i, line)| {
        let at = line.find("<xacro:")?;
        let name: String = line[at + 1..]
            .chars()
            .take_while(|c| !c.is_whitespace() && *c != '>' && *c != '/')
            .collect();
        Some(format!("a <{name}> element at line {}", i + 1))
    })
}

/// A moving joint's `<limit>` as a robot can have it: `lower ≤ upper` (for a revolute joint) and
/// a velocity that is not negative (0 is URDF's "none given").
fn check_limits(joint: &urdf_rs::Joint, path: &Path) -> Result<(), RobotError> {
    let l = &joint.limit;
    let bad = |problem: String| RobotError::BadLimit {
        path: path.to_path_buf(),
        joint: joint.name.clone(),
        problem,
    };
    if joint.joint_type == JointType::Revolute && l.lower > l.upper {
        return Err(bad(format!(
            "limit lower ({}) is above upper ({})",
            l.lower, l.upper
        )));
    }
    if l.velocity < 0.0 {
        return Err(bad(format!("limit velocity ({}) is negative", l.velocity)));
    }
    Ok(())
}

/// The name of the document's root element: the first tag that is not a declaration, a
/// processing instruction or a comment.
fn root_element(text: &str) -> Option<&str> {
    let mut rest = text;
    loop {
        let at = rest.find('<')?;
        rest = &rest[at..];
        if let Some(r) = rest.strip_prefix("<!--") {
            rest = &r[r.find("-->")? + 3..];
        } else if rest.starts_with("<?") || rest.starts_with("<!") {
            rest = &rest[rest.find('>')? + 1..];
        } else {
            let name = &rest[1..];
            let end = name
                .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                .unwrap_or(name.len());
            return Some(&name[..end]);
        }
    }
}
