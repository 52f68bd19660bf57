//! Section 3.3, *Follow paths outward to reduce the tool deviation to zero*, with Section 4.1's
//! intercept paths: from the least-maximum point, adjusted paths at a constant C4/C9 (±6 first,
//! halved on rejection) are followed outward until θ7 = 0, before and after the singularity,
//! and the intercept is accepted or rejected.
//!
//! **Acceptance rule** (DESIGN 7.6). The paper accepts an intercept by the signs of the actual
//! path's slope, curvature and rate of change of curvature there, stated for its Fig. 7 case
//! only. We accept an intercept from which the actual path leads outward to the window edge
//! without a turning point: it lies on the segment the traversal arrives on (before) or leaves
//! by (after). Of two accepted signs of the ratio the nearer intercept is taken (the shorter
//! avoidance).

use crate::closed_loop::LoopPosture;
use crate::error::SeriesError;
use crate::follow::Follower;
use crate::joints::{J7, J9, ROBOT};
use crate::method::singular::Side;
use crate::method::trace::{adjusted_roles, trace_actual, EventKind, Exit};

/// First intercept ratio |C4/C9| (Section 4.1: ±6 worked for every reported case).
pub const INTERCEPT_RATIO: f64 = 6.0;

/// The smallest |C4/C9| tried before the side is given up (the ratio is halved from
/// [`INTERCEPT_RATIO`] on each rejection, Section 4.1).
pub const MIN_INTERCEPT_RATIO: f64 = 0.1;

/// An accepted intercept of the actual path.
#[derive(Clone, Copy, Debug)]
pub struct Intercept {
    /// The posture, on the actual path (θ7 = 0; rad, loop sign).
    pub q: LoopPosture,
    /// The C4/C9 of the adjusted path that reached it (loop sign).
    pub ratio_loop: f64,
}

/// The accepted intercept on `side` of the least-maximum point `lm`, within `window` (rad of
/// θ9): ratios ±[`INTERCEPT_RATIO`], halved while neither sign is accepted. `None` when no ratio
/// down to [`MIN_INTERCEPT_RATIO`] gives one.
pub fn find_intercept(
    f: &Follower,
    lm: &LoopPosture,
    side: Side,
    window: f64,
) -> Result<Option<Intercept>, SeriesError> {
    let end = lm[J9] + side.outward_loop() * window;
    let mut magnitude = INTERCEPT_RATIO;
    while magnitude >= MIN_INTERCEPT_RATIO {
        let mut best: Option<(f64, LoopPosture, f64)> = None;
        for sign in [1.0, -1.0] {
            let ratio = sign * magnitude;
            let Some(q) = intercept(f, lm, end, ratio)? else {
                continue;
            };
            if accepted(f, &q, end)? {
                let dist = (q[J9] - lm[J9]).abs();
                if best.is_none_or(|b| dist < b.0) {
                    best = Some((dist, q, ratio));
                }
            }
        }
        if let Some((_, q, ratio_loop)) = best {
            return Ok(Some(Intercept { q, ratio_loop }));
        }
        magnitude *= 0.5;
    }
    Ok(None)
}

/// The acceptance rule: the actual path from the intercept `q` leads outward to `end` (θ9, rad,
/// loop sign) without turning back; inflections far out (d(θ) of Eq. (5) varying) do not
/// disqualify it.
pub fn accepted(f: &Follower, q: &LoopPosture, end: f64) -> Result<bool, SeriesError> {
    let out = trace_actual(f, q, end, 1)?;
    Ok(out.exit == Exit::End && out.count(EventKind::Turning) == 0)
}

/// The adjusted path at constant `ratio` (loop sign) from `start` towards `end` (θ9, rad,
/// loop sign) until θ7 reaches zero (Appendix B, `findZeroAngleDerivative(0)` on joint 7),
/// then placed exactly on the actual path. `None` if θ7 does not reach zero before `end`.
pub fn intercept(
    f: &Follower,
    start: &LoopPosture,
    end: f64,
    ratio: f64,
) -> Result<Option<LoopPosture>, SeriesError> {
    let rate = (end - start[J9]).signum();
    let roles = |q: &LoopPosture, h_plan: f64| adjusted_roles(q, rate, ratio, h_plan);
    let travel = (end - start[J9]).abs();
    let Some(mut p) = f.find_zero_angle_derivative(start, &roles, J7, 0, 0.0, travel)? else {
        return Ok(None);
    };
    if (p[J9] - start[J9]).abs() < 1e-9 {
        // θ7 is already zero at the start: no intercept away from it
        return Ok(None);
    }
    p[J7] = 0.0;
    Ok(Some(f.correct(&p, &ROBOT)?))
}
