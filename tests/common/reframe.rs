//! A URDF re-expressed in other link frames with the same kinematics: every link's frame is
//! moved by a rigid transform `G` (the link's new frame is `L·G` in its old frame `L`) and the
//! joint origins and axes are rewritten so that every link still moves exactly as before.
//!
//! For a joint from parent `p` to child `c` with origin `O` and motion `M(θ)` (a rotation about
//! the axis `a` through the joint frame's origin), the new origin is `O' = G_p⁻¹·O·G_c` and the
//! new motion `G_c⁻¹·M(θ)·G_c`. That is again a rotation through the new frame's origin, as a
//! URDF joint must be, only when `G_c` moves the origin along `a`: so the child of a moving
//! joint gets a random rotation and a random shift along its axis, the child of a fixed joint
//! any rigid transform. The root link's `G` is the base placement: every position in the new
//! root frame is `G_root⁻¹` of the old one. The `keep` link (the tip, which defines the tool
//! frame) keeps its frame.
//!
//! Links are written bare (visuals, collisions and inertials dropped: the loader reads none of
//! them); joints keep their names, types, limits and mimic-free structure.

use super::Rng;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// A re-expressed URDF and the placement of its root frame in the original root frame.
pub struct Reframed {
    /// The URDF text.
    pub text: String,
    /// `G_root`: positions in the new root frame map to the original's by this transform.
    pub base: Isometry3<f64>,
}

fn parse3(s: Option<&str>) -> [f64; 3] {
    let mut out = [0.0; 3];
    if let Some(s) = s {
        for (o, v) in out.iter_mut().zip(s.split_whitespace()) {
            *o = v.parse().expect("a number in the shipped URDF");
        }
    }
    out
}

fn iso(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

fn origin_tag(t: &Isometry3<f64>) -> String {
    let v = t.translation.vector;
    let (r, p, y) = t.rotation.euler_angles();
    format!(
        "<origin xyz=\"{:?} {:?} {:?}\" rpy=\"{r:?} {p:?} {y:?}\"/>",
        v.x, v.y, v.z
    )
}

/// Re-expresses the URDF `text` in random link frames drawn from `rng` (rotations uniform in
/// angle about random axes, shifts up to `shift_m` along moving axes, the base up to
/// `base_m` away); `keep` (the tip link) keeps its frame.
pub fn reframe(text: &str, keep: &str, rng: &mut Rng, shift_m: f64, base_m: f64) -> Reframed {
    let doc = roxmltree::Document::parse(text).expect("a shipped URDF parses");
    let robot = doc.root_element();
    let links: Vec<&str> = robot
        .children()
        .filter(|n| n.has_tag_name("link"))
        .map(|n| n.attribute("name").expect("link name"))
        .collect();
    let joints: Vec<roxmltree::Node> = robot
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    let child_of = |n: &roxmltree::Node, tag: &str| {
        n.children()
            .find(|c| c.has_tag_name(tag))
            .and_then(|c| c.attribute("link"))
            .expect("parent and child")
            .to_string()
    };
    // each link's G: by the joint of which it is the child, or the base placement for the root
    let mut g: HashMap<String, Isometry3<f64>> = HashMap::new();
    for j in &joints {
        let child = child_of(j, "child");
        let kind = j.attribute("type").unwrap_or("fixed");
        let moving = kind == "revolute" || kind == "continuous";
        let t = if child == keep {
            Isometry3::identity()
        } else if moving {
            let a = Vector3::from(parse3(
                j.children()
                    .find(|c| c.has_tag_name("axis"))
                    .and_then(|c| c.attribute("xyz")),
            ))
            .normalize();
            Isometry3::from_parts(Translation3::from(a * shift_m * rng.next()), rng.rotation())
        } else {
            Isometry3::from_parts(Translation3::from(rng.vector() * shift_m), rng.rotation())
        };
        g.insert(child, t);
    }
    let base = Isometry3::from_parts(Translation3::from(rng.vector() * base_m), rng.rotation());
    for l in &links {
        g.entry(l.to_string()).or_insert(base);
    }
    let mut out = format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n",
        robot.attribute("name").unwrap_or("reframed")
    );
    for l in &links {
        out += &format!("  <link name=\"{l}\"/>\n");
    }
    for j in &joints {
        let parent = child_of(j, "parent");
        let child = child_of(j, "child");
        let o = j.children().find(|c| c.has_tag_name("origin"));
        let origin = iso(
            parse3(o.and_then(|o| o.attribute("xyz"))),
            parse3(o.and_then(|o| o.attribute("rpy"))),
        );
        let (gp, gc) = (g[&parent], g[&child]);
        let kind = j.attribute("type").unwrap_or("fixed");
        out += &format!(
            "  <joint name=\"{}\" type=\"{kind}\">\n    {}\n    <parent link=\"{parent}\"/>\n    \
             <child link=\"{child}\"/>\n",
            j.attribute("name").expect("joint name"),
            origin_tag(&(gp.inverse() * origin * gc)),
        );
        if let Some(axis) = j.children().find(|c| c.has_tag_name("axis")) {
            let a = Vector3::from(parse3(axis.attribute("xyz")));
            let a = gc.rotation.inverse() * a;
            out += &format!("    <axis xyz=\"{:?} {:?} {:?}\"/>\n", a.x, a.y, a.z);
        }
        if let Some(limit) = j.children().find(|c| c.has_tag_name("limit")) {
            out += "    <limit";
            for a in limit.attributes() {
                out += &format!(" {}=\"{}\"", a.name(), a.value());
            }
            out += "/>\n";
        }
        out += "  </joint>\n";
    }
    out += "</robot>\n";
    Reframed { text: out, base }
}
