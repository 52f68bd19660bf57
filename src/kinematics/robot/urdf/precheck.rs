//! Phase 1 of loading a URDF: the text within its bounds, parsed, and the numbers of every
//! joint sane, before any link or joint is looked up.
//!
//! The size is checked against [`MAX_URDF_BYTES`] (a file is read no further), the element
//! nesting against [`crate::io::bounded::MAX_XML_DEPTH`] and the nodes against
//! [`crate::io::bounded::MAX_XML_NODES`] ([`xml_check`], linear time, reading the text as the
//! parser reads it) before the XML parser sees the text, since the parser's tree is recursed
//! over once per level (a deep file exhausts the stack) and takes some 600 bytes per element. An unexpanded xacro file and a document that is not a `<robot>` are named as
//! such instead of the parser's message.

use crate::error::RobotError;
use crate::io::bounded::{read_limited, xml_check, ReadError, MAX_URDF_BYTES};
use std::path::Path;
use urdf_rs::JointType;

/// The text of the URDF file at `path`, at most [`MAX_URDF_BYTES`] read.
pub(super) fn read(path: &Path) -> Result<String, RobotError> {
    read_limited(path, MAX_URDF_BYTES).map_err(|e| match e {
        ReadError::Io(source) => RobotError::Io {
            path: path.to_path_buf(),
            source,
        },
        ReadError::TooLarge { bytes } => RobotError::TooLarge {
            path: path.to_path_buf(),
            bytes,
            limit: MAX_URDF_BYTES,
        },
    })
}

/// The URDF in `text` (named `path` in errors), refused before parsing when over the size or
/// nesting bound, a xacro file or not a `<robot>`, and after parsing when a joint's numbers are
/// not finite or its limits are not a robot's ([`check_finite`], [`check_limits`]).
pub(super) fn parse(text: &str, path: &Path) -> Result<urdf_rs::Robot, RobotError> {
    let p = || path.to_path_buf();
    if text.len() as u64 > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge {
            path: p(),
            bytes: Some(text.len() as u64),
            limit: MAX_URDF_BYTES,
        });
    }
    xml_check(text).map_err(|r| RobotError::refused_xml(path, r))?;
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
    Ok(urdf)
}

/// Every number of `joint` (origin, axis, limits) finite: huge or NaN values in a file would
/// otherwise turn into NaN in the chain's screws.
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
