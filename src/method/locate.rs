//! Section 3.1, *Place the tool on a path encountering the wrist singularity*: a closed posture
//! of the loop with ω4 ∥ ω6 at the case's tool deflection, and points on the actual path
//! (θ7 = 0) from it, on both inverse-kinematic branches.
//!
//! The robot is placed at its reference posture (ω4 ∥ ω6) with the joint-9 axis inclined by the
//! deflection (DESIGN 3.3); rotating joint 9 and then joint 7 to remove the tool deviation puts
//! the tool on the actual path. Angles in radians, θ9 in the loop sign.

use crate::engine::follow::{Follower, Step};
use crate::engine::march::NOTHING_TO_MOVE_RAD;
use crate::engine::series::Roles;
use crate::error::SeriesError;
use crate::kinematics::closed_loop::{LoopPosture, CLOSED_TO_ROUNDING};
use crate::kinematics::joints::{
    angle_diff, wrap_wrist_rolls, ADJUSTED, J4, J5, J6, J7, J9, LEAST_MAX, ROBOT,
};

/// The flipped wrist's point on the actual path is a second inverse-kinematic branch when its
/// θ4 differs from the first's by more than this (rad; the two branches are about π apart);
/// nearer, the Newton corrector has returned to the first branch. The value is empirical.
const DISTINCT_BRANCH_RAD: f64 = 0.5;

/// A closed posture of the loop to start from: the construction posture, which is exact for the
/// `tcp` tilt; for `pivot` it is corrected with joints 1, 2, 3, 5, 7, 8 (joints 4, 6, 9 held),
/// the virtual wrist standing in for the singular physical one.
pub(crate) fn closed_start(f: &Follower) -> Result<LoopPosture, SeriesError> {
    let q = f.lp.construction_posture();
    if f.lp.closure_error(&q).below(CLOSED_TO_ROUNDING) {
        return Ok(q);
    }
    f.correct(&q, &ADJUSTED)
}

/// The stage of Section 3.1: a closed posture with ω4 ∥ ω6 at this deflection. From
/// [`closed_start`], joint 5 is driven back to its reference angle (joints 1, 2, 3, 7, 8, 9
/// passive, 4 and 6 held) where the correction moved it.
pub fn locate(f: &Follower) -> Result<LoopPosture, SeriesError> {
    let q = closed_start(f)?;
    let target = f.lp.reference[J5];
    if (q[J5] - target).abs() < NOTHING_TO_MOVE_RAD {
        return Ok(q);
    }
    let roles = Roles::with_passive(&LEAST_MAX);
    let steps = f.move_joint_to(&q, &roles, J5, target)?;
    Ok(last_end(&q, steps))
}

/// Points on the actual path (θ7 = 0) at `theta9` (rad, loop sign) on both inverse-kinematic
/// branches: from [`closed_start`], rotate joint 9 with joint 4 locked (an adjusted path,
/// C4/C9 = 0, passive 1, 2, 3, 5, 7, 8), then rotate joint 7 to remove the tool deviation
/// (passive 1-6); the second branch from the flipped wrist (θ4 + π, −θ5, θ6 + π) by the Newton
/// corrector. Wrist rolls wrapped to (−π, π].
pub fn actual_path_points(f: &Follower, theta9: f64) -> Result<Vec<LoopPosture>, SeriesError> {
    let q0 = closed_start(f)?;
    let adjusted = Roles::with_passive(&ADJUSTED);
    let q1 = last_end(&q0, f.move_joint_to(&q0, &adjusted, J9, theta9)?);
    let remove = Roles::with_passive(&ROBOT);
    let a = last_end(&q1, f.move_joint_to(&q1, &remove, J7, 0.0)?);
    let a = f.correct(&a, &ROBOT)?;
    let b = f.correct(&flipped_wrist(&a), &ROBOT)?;
    let mut out = vec![wrap_wrist_rolls(a)];
    let b = wrap_wrist_rolls(b);
    if (angle_diff(b[J4], a[J4])).abs() > DISTINCT_BRANCH_RAD {
        out.push(b);
    }
    Ok(out)
}

/// The other inverse-kinematic branch's guess: the wrist flipped, (θ4 + π, −θ5, θ6 + π).
pub(crate) fn flipped_wrist(q: &LoopPosture) -> LoopPosture {
    let mut flipped = *q;
    flipped[J4] += std::f64::consts::PI;
    flipped[J5] = -flipped[J5];
    flipped[J6] += std::f64::consts::PI;
    flipped
}

/// The end of the last step of a move, or `q` if it took none.
pub(crate) fn last_end(q: &LoopPosture, steps: Vec<Step>) -> LoopPosture {
    steps.last().map_or(*q, |s| s.end)
}
