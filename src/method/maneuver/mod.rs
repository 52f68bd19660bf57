//! The avoidance maneuver, Sections 3.4.1-3.5: where it leaves and rejoins the actual path, how
//! the rate and acceleration limits of joint 4 shape it, and its execution as a joint
//! trajectory.
//!
//! - [`profile`]: the joint-4 profile of one half, Eqs. (1)-(3);
//! - [`plan`]: the start point (3.4.1), the limits (3.4.2), before/after matching (3.4.3);
//! - [`execute`]: the maneuver's steps and the whole crossing (3.5);
//! - [`sample`]: the crossing as a time-stamped trajectory.
//!
//! - **3.4.1 Start point**: from the intercept on the "before" segment, advance along the actual
//!   path (θ9 the path variable, steps ±0.3 (min(θ9ref, θ9sing) − θ9)) to
//!   min(θ9ref, θ9sing) − 0.5°; below a deviation of 0.001°, start from θ9ref with
//!   θ9sing = θ9ref.
//! - **3.4.2 Limits**: move the start point away from the singularity until the joint-4 rate and
//!   acceleration limits are met, Eqs. (1)-(2), with the root finding of Appendix B.
//! - **3.4.3 Matching**: the peak joint-4 rate of the "before" half is the rate limit of the
//!   "after" half, repeated until the two agree, else the accelerations are adjusted.
//! - **3.5 Execution**: constant C9; constant joint-4 acceleration until the rate limit, then a
//!   constant C4/C9; steps at most 0.3 of Eq. (3)'s step and 14° of θ4 at constant rate.
//!
//! The stages it builds on: [`super::least_max`] (θ9ref, θ4ref), [`super::intercept`] and
//! [`super::singular`] (intercepts, θ9sing), [`super::limits`] (the rate-limit rules).

pub(crate) mod execute;
pub(crate) mod plan;
pub(crate) mod profile;
pub(crate) mod sample;
