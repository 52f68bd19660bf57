//! # wristcross
//!
//! Plans an industrial robot's tool path through the wrist singularity of an offset wrist, after
//! *Optimal path crossing the orientation exclusion zone of a robot with offset wrist*
//! (Milenkovic). The design notes, `docs/DESIGN.md`, give the reading of the paper and every
//! choice made where it is silent; "DESIGN x.y" in the documentation refers to their sections.
//!
//! ## The paper, section by section
//!
//! | paper | file | entry points |
//! |---|---|---|
//! | Section 2, Table 1: the 6R robot, its tool | `kinematics/robot/` (URDF chain in four phases, forward kinematics, D-H rows) | [`kinematics::Robot`], [`kinematics::LoadOptions`], [`kinematics::dh_frames`] |
//! | Section 2, 4.1.1: the wrist's kind and offset | `kinematics/wrist.rs` | [`kinematics::detect`], [`kinematics::WristGeometry`] |
//! | Section 2: the 9-joint loop, virtual wrist, joint 9, tool deflection | `kinematics/closed_loop.rs`, `kinematics/joints.rs` | [`kinematics::RobotModel`], [`kinematics::ClosedLoop`], [`kinematics::joints`] |
//! | Section 3.1: the reference posture (ω4 ∥ ω6) chosen, IK, arm-singularity warnings (DESIGN 13) | `kinematics/robot/posture.rs` | [`kinematics::solve_tcp`], [`kinematics::singularity_warnings`] |
//! | Appendix A, Eqs. (A1)-(A2): joint screws, Lie product | `kinematics/screw.rs` | [`kinematics::Screw`] |
//! | Appendix A, Eqs. (A1)-(A12): series expansion, guided displacement | `engine/series.rs` | [`engine::expand`], [`engine::Roles`] |
//! | Appendix A (predictor-corrector), Appendix B (`findZeroAngleDerivative`), Section 3.5 (1 rad rule) | `engine/follow.rs`, `engine/march.rs` (the one stepping loop) | [`engine::Follower`] |
//! | Appendix B: root bounding of a truncated series | `engine/roots.rs` | used by [`engine::Follower`] |
//! | Section 3.1: place the tool on the path | `method/locate.rs` | [`method::locate()`] |
//! | Section 3.2: least-maximum deviation | `method/least_max.rs` | [`method::least_max()`] |
//! | Sections 3.3, 4.1: intercepts of the actual path | `method/intercept.rs` | [`method::find_intercept`] |
//! | Section 3.4: singularities on the actual path, θ9sing | `method/singular.rs`, `method/trace.rs` | [`method::located`], [`method::trace_actual`] |
//! | Sections 3.4.1-3.5: the avoidance maneuver | `method/maneuver/` (`plan`, `profile`, `execute`, `sample`) | [`method::plan_maneuver`], [`method::execute_crossing`], [`method::sample_crossing`] |
//! | Section 4, Tables 2-3: classes of actual path, rate-limit rule | `method/classes.rs`, `method/limits.rs` | [`method::PathClass`], [`method::halving_limit`] |
//! | Section 4.1.1: kinematic model of path reversal | `method/model.rs` | part of [`case::analyze_case`] |
//! | one case end to end: setup, analysis, plan, execution, URDF limits, highest safe speed; the batch | `case/` (DESIGN 16) | [`case::plan_case`], [`case::analyze_case`], [`case::Batch`] |
//!
//! Around the method, in layers (DESIGN 16): [`task`] (task files) and [`reference`](mod@reference) (the paper's
//! tables) in; [`case`] (one case end to end, the batch); [`report`] (typed rows and one exporter
//! per format); [`commands`] (one per subcommand: options → batch → report → files); [`cli`] (the
//! arguments and the terminal, called by the 14-line `main.rs`). Below them [`io`] (the one writer
//! of files and the standard streams; size, nesting and node limits of the input files),
//! [`error`] and [`exit_codes`].
//!
//! **Public surface.** Each layer is a public module whose files are private to the crate; what
//! the binary, the tests and the benches use is re-exported at the layer (`wristcross::method::
//! least_max`, `wristcross::case::plan_case`), so that a file can be split or renamed without
//! changing a caller. Everything else is `pub(crate)` (`#![warn(unreachable_pub)]`).
//!
//! Radians and metres inside; degrees only at the edges (CLI, CSV), where every column name
//! carries its unit. θ9 inside has the loop sign; [`kinematics::joints`] converts to the paper's.

#![warn(unreachable_pub)]
// The module docs link to the crate-private files they describe: read with
// `cargo doc --document-private-items`, where those links resolve.
#![allow(rustdoc::private_intra_doc_links)]

mod named;

pub mod case;
pub mod cli;
pub mod commands;
pub mod engine;
pub mod error;
pub mod exit_codes;
pub mod io;
pub mod kinematics;
pub mod method;
pub mod reference;
pub mod report;
pub mod task;

pub use named::UnknownName;
