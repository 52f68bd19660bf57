//! The singular region as the stages of Sections 3.3-3.5 see it: its two sides, before and
//! after, and the limit Section 3.4 puts on actual-path steps near its located point.
//!
//! Both are used by the intercepts ([`super::intercept`], Section 3.3), the actual-path traces
//! ([`super::trace`]) and θ9sing ([`super::singular`], Section 3.4), and by the maneuver
//! ([`super::maneuver`]); they sit below all of them so that those stages import in one
//! direction only (intercept → trace, singular → intercept and trace).

use crate::engine::follow::SingularPoint;
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::{angle_diff, J4, J9, PAPER_SIGN};
use serde::Serialize;

/// The fraction of the distance to the singular point that bounds an actual-path step
/// (Section 3.4: "limited to 0.3 (θ9 − θ9ref)", and "0.3 (θ4 − θ4ref)" with joint 4 driving).
pub(crate) const SINGULAR_STEP_FRACTION: f64 = 0.3;

/// Floor of the fractional step limit (rad): the series' own estimate governs closer in, so a
/// trace can pass the point (DESIGN 7.4).
pub(crate) const MIN_FRACTION_STEP: f64 = 1e-3;

/// The step cap (rad) at `q` from the singular point: [`SINGULAR_STEP_FRACTION`] of the
/// distance in θ4 (`by_j4`, joint 4 driving) or in θ9 (joint 9 driving), at least
/// [`MIN_FRACTION_STEP`].
pub(crate) fn step_fraction_cap(point: &SingularPoint, q: &LoopPosture, by_j4: bool) -> f64 {
    let dist = if by_j4 {
        angle_diff(q[J4], point.theta4_rad).abs()
    } else {
        (q[J9] - point.theta9_loop_rad).abs()
    };
    (SINGULAR_STEP_FRACTION * dist).max(MIN_FRACTION_STEP)
}

/// Which side of the singularity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Side {
    /// Before the singularity (smaller θ9, paper sign).
    Before,
    /// After it.
    After,
}

impl Side {
    /// The direction of θ9 in the loop sign that leads away from the singularity on this side:
    /// before is at smaller θ9 in the paper's sign, and the paper's sign is the loop's times
    /// [`crate::kinematics::joints::PAPER_SIGN`] (DESIGN 3.4).
    pub fn outward_loop(&self) -> f64 {
        match self {
            Side::Before => -PAPER_SIGN,
            Side::After => PAPER_SIGN,
        }
    }
}
