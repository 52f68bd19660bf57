//! Phase 2 of loading a URDF: the kinematic tree. Link and joint names unique, every joint
//! between known links, every link with at most one parent joint and no cycle anywhere in the
//! file; then the span of joints from the chosen root link down to the tip (DESIGN 13.4).

use crate::error::RobotError;
use std::collections::{HashMap, HashSet};
use std::path::Path;
use urdf_rs::JointType;

/// The links of a parsed URDF and, for each, the joints from the tree's root down to it.
pub(super) struct Tree<'u> {
    /// The parsed file.
    pub urdf: &'u urdf_rs::Robot,
    /// The link names.
    pub links: HashSet<&'u str>,
    /// For each link, the indices (into `urdf.joints`) of the joints from the tree's root to it.
    pub chains: HashMap<&'u str, Vec<usize>>,
}

impl<'u> Tree<'u> {
    /// The tree of `urdf` (named `path` in errors), refused on a repeated link or joint name, a
    /// joint naming an unknown link, a link with two parent joints, or a cycle.
    pub(super) fn new(urdf: &'u urdf_rs::Robot, path: &Path) -> Result<Self, RobotError> {
        let p = || path.to_path_buf();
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
            if let Some(i) = names.iter().position(|n| n.trim().is_empty()) {
                return Err(RobotError::EmptyName {
                    path: p(),
                    what,
                    number: i + 1,
                });
            }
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
        let parent_of = parents(urdf, &links, path)?;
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
        Ok(Tree {
            urdf,
            links,
            chains,
        })
    }

    /// Whether joint `j` moves (revolute or continuous).
    pub(super) fn is_moving(&self, j: usize) -> bool {
        matches!(
            self.urdf.joints[j].joint_type,
            JointType::Revolute | JointType::Continuous
        )
    }

    /// The link names, sorted and listed for a message.
    pub(super) fn link_list(&self) -> String {
        let mut names: Vec<&str> = self.links.iter().copied().collect();
        names.sort_unstable();
        names.join(", ")
    }

    /// The joints from link `root` (the tree's root where `None`) down to link `tip`, and the
    /// root link's name (DESIGN 13.4): the span starts after the joint whose parent `root` is,
    /// so that joints above it (a linear track, a world frame) are outside the chain. Refused
    /// where `root` is no link, or not `tip`'s ancestor.
    pub(super) fn span(
        &self,
        root: Option<&str>,
        tip: &str,
        path: &Path,
    ) -> Result<(&[usize], String), RobotError> {
        let joints = &self.urdf.joints;
        let full_chain = &self.chains[tip];
        let tree_root = full_chain
            .first()
            .map(|&j| joints[j].parent.link.clone())
            .unwrap_or_else(|| tip.to_string());
        let Some(r) = root else {
            return Ok((full_chain.as_slice(), tree_root));
        };
        if !self.links.contains(r) {
            return Err(RobotError::NoSuchRoot {
                path: path.to_path_buf(),
                root: r.to_string(),
                links: self.link_list(),
            });
        }
        let start = if r == tip {
            Some(full_chain.len())
        } else {
            full_chain.iter().position(|&j| joints[j].parent.link == r)
        };
        let Some(start) = start else {
            let mut ancestors = vec![tree_root.as_str()];
            ancestors.extend(full_chain.iter().map(|&j| joints[j].child.link.as_str()));
            return Err(RobotError::RootNotAncestor {
                path: path.to_path_buf(),
                root: r.to_string(),
                tip: tip.to_string(),
                ancestors: ancestors.join(", "),
            });
        };
        Ok((&full_chain[start..], r.to_string()))
    }
}

/// For each child link, the index of its joint; refused where a joint names an unknown link or
/// a link has two parent joints.
fn parents<'u>(
    urdf: &'u urdf_rs::Robot,
    links: &HashSet<&str>,
    path: &Path,
) -> Result<HashMap<&'u str, usize>, RobotError> {
    let mut parent_of: HashMap<&str, usize> = HashMap::new();
    for (i, joint) in urdf.joints.iter().enumerate() {
        for link in [&joint.parent.link, &joint.child.link] {
            if !links.contains(link.as_str()) {
                return Err(RobotError::UnknownLink {
                    path: path.to_path_buf(),
                    joint: joint.name.clone(),
                    link: link.clone(),
                });
            }
        }
        if let Some(&other) = parent_of.get(joint.child.link.as_str()) {
            return Err(RobotError::TwoParents {
                path: path.to_path_buf(),
                link: joint.child.link.clone(),
                first: urdf.joints[other].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_of.insert(&joint.child.link, i);
    }
    Ok(parent_of)
}
