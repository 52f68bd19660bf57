//! # wristcross
//!
//! Plans an industrial robot's tool path through the wrist singularity of an offset wrist, after
//! *Optimal path crossing the orientation exclusion zone of a robot with offset wrist*
//! (Milenkovic). Modules follow the method:
//!
//! - [`screw`]: joint screws and the Lie product (Appendix A, Eqs. (A1)-(A2));
//! - [`robot`]: the 6R chain from a URDF, forward kinematics, Jacobian (Section 2);
//! - [`wrist`]: classification of the wrist from the axis lines (Section 2, 4.1.1);
//! - [`closed_loop`]: the 9-joint loop with the virtual wrist and tool-motion joint (Section 2,
//!   3.1);
//! - [`commands`]: the library side of each CLI subcommand.
//!
//! Radians and metres inside; degrees only at the edges (CLI, CSV), where every column name
//! carries its unit.

pub mod closed_loop;
pub mod commands;
pub mod error;
pub mod exit_codes;
pub mod follow;
pub mod method;
pub mod output;
pub mod robot;
pub mod roots;
pub mod screw;
pub mod series;
pub mod task;
pub mod wrist;

// Temporary paths of the moved modules (removed by the next commit).
pub use method::classes as analysis;
pub use method::least_max;
pub use method::trace;
