//! Appendices A and B of the paper: the power series of the closed loop by algorithmic
//! differentiation of its joint screws ([`series`], Eqs. (A1)-(A12)), the stepping engine that
//! follows a path with it (one step, [`follow`]; the stepping loop every stage drives and the
//! moves built on it, [`march`]) and the root bounding of a truncated series ([`roots`],
//! Appendix B).

pub(crate) mod follow;
pub(crate) mod march;
pub(crate) mod roots;
pub(crate) mod series;

pub use follow::{FollowSettings, Follower, MIN_STEP};
pub use series::{expand, Roles, StepStart};
