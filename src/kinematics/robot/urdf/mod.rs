//! Loading a 6R chain from a URDF (urdf-rs), as vendor files write them: joint frames from
//! `origin xyz/rpy` (not D-H), any axis vector, fixed joints folded into their neighbours, side
//! branches off the chain, unresolved meshes and transmissions ignored.
//!
//! The tip link is, unless named, the link `tcp` if present, otherwise the single leaf link
//! reached through six moving joints. The tool contact point is the tip link origin moved by
//! `tool_length` along the joint-6 axis out of the flange (see [`tool_direction`]).
//!
//! One entry, [`Robot::load`] with its [`LoadOptions`], runs the phases in order, each in its
//! own file, so that a file is refused by the first phase it fails:
//!
//! 1. `precheck`: the text read within [`crate::io::bounded::MAX_URDF_BYTES`], its nesting
//!    within [`crate::io::bounded::MAX_XML_DEPTH`] and its nodes within
//!    [`crate::io::bounded::MAX_XML_NODES`], not xacro, a `<robot>`, parsed; every
//!    joint's numbers finite and its limits a robot's;
//! 2. `tree`: unique names, known links, one parent per link, no cycle; the root link;
//! 3. `chain`: the six moving joints from the root to the tip, fixed joints folded, other joint
//!    types and mimic joints refused, limits;
//! 4. `tool`: the tip link, the TCP on the joint-6 axis `tool_length_m` beyond it, everything
//!    within reach.

mod chain;
mod precheck;
mod tool;
mod tree;

pub(crate) use tool::MAX_REACH_M;

use super::Robot;
use crate::error::RobotError;
use std::path::Path;

/// Where the URDF is read from.
#[derive(Clone, Copy, Debug)]
pub enum UrdfSource<'a> {
    /// A file (`-`: standard input), read no further than
    /// [`crate::io::bounded::MAX_URDF_BYTES`].
    File(&'a Path),
    /// The text of a URDF already read; `path` names it in errors (a name ending in `.xacro`
    /// refuses it as unexpanded xacro).
    Text {
        /// The URDF document.
        text: &'a str,
        /// The name it is given in errors.
        path: &'a Path,
    },
}

/// What [`Robot::load`] loads: the URDF and the chain's two ends, and the tool.
///
/// Build one with [`LoadOptions::file`] or [`LoadOptions::text`] (which give the defaults
/// below) and set the fields that differ, e.g.
/// `LoadOptions { tip: Some("tool0"), ..LoadOptions::file(path) }`.
#[derive(Clone, Copy, Debug)]
pub struct LoadOptions<'a> {
    /// The URDF file or text. No default.
    pub source: UrdfSource<'a>,
    /// The link the chain starts at (DESIGN 13.4): joints above it (a linear track, a world
    /// frame) are outside the chain, and the root frame is that link's. It must be the tip's
    /// ancestor. Default `None`: the root of the URDF's tree.
    pub root: Option<&'a str>,
    /// The tip link, from whose origin the tool is measured. Default `None`: the link `tcp` if
    /// present, otherwise the single leaf link reached through six moving joints.
    pub tip: Option<&'a str>,
    /// How far the TCP lies beyond the tip link origin along the joint-6 axis, out of the
    /// flange (m, finite and ≥ 0). Default 0.
    pub tool_length_m: f64,
}

impl<'a> LoadOptions<'a> {
    /// The URDF file at `path`, with the default root, tip and tool length.
    pub fn file(path: &'a Path) -> Self {
        Self::from_source(UrdfSource::File(path))
    }

    /// The URDF `text`, named `path` in errors, with the default root, tip and tool length.
    pub fn text(text: &'a str, path: &'a Path) -> Self {
        Self::from_source(UrdfSource::Text { text, path })
    }

    fn from_source(source: UrdfSource<'a>) -> Self {
        LoadOptions {
            source,
            root: None,
            tip: None,
            tool_length_m: 0.0,
        }
    }

    /// The path that names the URDF in errors: the file, or the name given with the text.
    pub fn path(&self) -> &'a Path {
        match self.source {
            UrdfSource::File(path) | UrdfSource::Text { path, .. } => path,
        }
    }
}

impl Robot {
    /// Reads the URDF of `opts` and extracts the chain from its root link to its tip link, the
    /// TCP `tool_length_m` beyond the tip along the joint-6 axis (Section 2: the robot part of
    /// the loop). Refusals name the file and, where one is at fault, the joint or link.
    pub fn load(opts: &LoadOptions) -> Result<Robot, RobotError> {
        let path = opts.path();
        let read;
        let text = match opts.source {
            UrdfSource::File(file) => {
                read = precheck::read(file)?;
                read.as_str()
            }
            UrdfSource::Text { text, .. } => text,
        };
        tool::check_length(opts.tool_length_m, path)?;
        let urdf = precheck::parse(text, path)?;
        let tree = tree::Tree::new(&urdf, path)?;
        let tip = tool::tip_link(&tree, opts.tip, path)?;
        let (span, root) = tree.span(opts.root, &tip, path)?;
        let ends = chain::Ends {
            root: &root,
            tip: &tip,
            root_given: opts.root.is_some(),
        };
        let chain = chain::walk(&urdf, span, &ends, path)?;
        let tcp_at_zero = tool::tcp_at_zero(
            &chain.joints,
            &chain.tip_at_zero,
            opts.tool_length_m,
            &tip,
            path,
        )?;
        tool::check_reach(&chain.joints, &tcp_at_zero, path)?;
        Ok(Robot {
            name: urdf.name.clone(),
            root_link: root,
            tip_link: tip,
            joints: chain.joints,
            chain: chain.chain,
            tip_at_zero: chain.tip_at_zero,
            tool_beyond_tip: opts.tool_length_m,
            tcp_at_zero,
        })
    }
}
