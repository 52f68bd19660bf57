//! Appendices A and B of the paper: the power series of the closed loop by algorithmic
//! differentiation of its joint screws ([`series`], Eqs. (A1)-(A12)), the stepping engine that
//! follows a path with it (one step, [`follow`]; the stepping loop every stage drives and the
//! moves built on it, [`march`]) and the root bounding of a truncated series ([`roots`],
//! Appendix B).

pub mod follow;
pub mod march;
pub mod roots;
pub mod series;
