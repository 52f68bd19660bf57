//! Section 3.3, *Follow paths outward to reduce the tool deviation to zero*, with Section 4.1's
//! intercept paths: from the least-maximum point, adjusted paths at a constant C4/C9 (±6 first,
//! halved on rejection) are followed outward until θ7 = 0, before and after the singularity,
//! and the intercept is accepted or rejected.
//!
//! **Acceptance rule** (Section 4.1; DESIGN 7.6). The paper accepts an intercept by the signs of
//! the actual path's slope, curvature and rate of change of curvature there, stated for its
//! Fig. 7 case (θ9 as a function of θ4: "positive slope and negative curvature" usable, negative
//! slope and positive curvature "the wrong segment", slope and curvature both positive "between
//! the inflections"). Stated so that they hold for either side, either sign of θ9 and of θ4, with
//! `u = dθ9/dθ4`, `c = d²θ9/dθ4²`, `r = d³θ9/dθ4³` on the actual path at the intercept and `σ`
//! the side's outward direction of θ9:
//!
//! 1. *slope*: `u` has the opposite sign to the intercept's C4/C9: the maneuver joins the actual
//!    path against its steep rise (Section 4: "joins two branches with a shallower slope"); the
//!    same sign is the wrong segment;
//! 2. *curvature*: `c` has the sign of `σ`: going outward |dθ9/dθ4| grows, the path flattens
//!    towards its far field; the other sign is a region between inflections;
//! 3. *rate of curvature*: `r` has the sign of `u`: the curvature grows outward, as on the far
//!    field; the other sign is the bend of a turning point or of an inflection (the paper's "in
//!    instances where these tests fail, the actual path could be followed backward to identify
//!    missed inflections").
//!
//! For the spherical model `s = d tan θ` of Section 4.1.1 these are exactly the signs on either
//! side (before: `u > 0, c < 0, r > 0` for `d > 0`). The rule is local: one series expansion at
//! the intercept, no tracing. Of two accepted signs of the ratio the nearer intercept is taken
//! (the shorter avoidance).

use crate::engine::follow::Follower;
use crate::engine::series::expand;
use crate::error::SeriesError;
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::{J7, J9, ROBOT};
use crate::method::region::Side;
use crate::method::trace::{actual_path_by_j4, adjusted_roles};

/// First intercept ratio |C4/C9| (Section 4.1: ±6 worked for every reported case).
pub(crate) const INTERCEPT_RATIO: f64 = 6.0;

/// The smallest |C4/C9| tried before the side is given up (the ratio is halved from
/// [`INTERCEPT_RATIO`] on each rejection, Section 4.1).
pub(crate) const MIN_INTERCEPT_RATIO: f64 = 0.1;

/// An intercept within this of its adjusted path's start in θ9 (rad, or m on a line seam) is
/// the start itself: θ7 was zero there already, and there is no intercept away from it. The
/// value is empirical.
const INTERCEPT_AT_START: f64 = 1e-9;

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
            if verdict(f, &q, side, ratio)? == Verdict::Usable {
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

/// What the acceptance rule says of an intercept (Section 4.1, Fig. 7(a)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// All three signs as on the usable region.
    Usable,
    /// The slope has the intercept's sign: the wrong segment.
    WrongSegment,
    /// The curvature has the wrong sign: a region between inflections.
    BetweenInflections,
    /// The curvature falls outward: the bend of a turning point or an inflection.
    CurvatureFalls,
}

/// The derivatives `(dθ9/dθ4, d²θ9/dθ4², d³θ9/dθ4³)` of the actual path at `q` (θ9 in the loop
/// sign), from the series with joint 4 driving at unit rate, joint 9 passive (Section 3.4).
pub(crate) fn theta9_of_theta4(f: &Follower, q: &LoopPosture) -> Result<[f64; 3], SeriesError> {
    let e = expand(
        &f.step_start(q, 0.0),
        &actual_path_by_j4(1.0),
        f.settings.order,
    )?;
    // θ9(t) = θ9 + Σ C9[k] t^{k+1}/(k+1), t the change of θ4
    Ok([e.c[J9][0], e.c[J9][1], 2.0 * e.c[J9][2]])
}

/// The acceptance rule (see the module documentation) at the intercept `q` on `side`, reached
/// at `ratio_loop`.
pub fn verdict(
    f: &Follower,
    q: &LoopPosture,
    side: Side,
    ratio_loop: f64,
) -> Result<Verdict, SeriesError> {
    let [u, c, r] = theta9_of_theta4(f, q)?;
    Ok(if u * ratio_loop >= 0.0 {
        Verdict::WrongSegment
    } else if c * side.outward_loop() <= 0.0 {
        Verdict::BetweenInflections
    } else if r * u <= 0.0 {
        Verdict::CurvatureFalls
    } else {
        Verdict::Usable
    })
}

/// The adjusted path at constant `ratio` (loop sign) from `start` towards `end` (θ9, rad,
/// loop sign) until θ7 reaches zero (Appendix B, `findZeroAngleDerivative(0)` on joint 7),
/// then placed exactly on the actual path. `None` if θ7 does not reach zero before `end`, or
/// turns away from zero first (Appendix B case (e): "the absence of a root and the search
/// stops", Section 4.1: the intercept path that "does not intercept any branch").
pub fn intercept(
    f: &Follower,
    start: &LoopPosture,
    end: f64,
    ratio: f64,
) -> Result<Option<LoopPosture>, SeriesError> {
    let rate = (end - start[J9]).signum();
    let roles = |q: &LoopPosture, h_plan: f64| adjusted_roles(q, rate, ratio, h_plan);
    let travel = (end - start[J9]).abs();
    let Some(mut p) = f.find_zero_angle_derivative(start, &roles, J7, 0, 0.0, travel, true)? else {
        return Ok(None);
    };
    if (p[J9] - start[J9]).abs() < INTERCEPT_AT_START {
        // θ7 is already zero at the start: no intercept away from it
        return Ok(None);
    }
    p[J7] = 0.0;
    Ok(Some(f.correct(&p, &ROBOT)?))
}
