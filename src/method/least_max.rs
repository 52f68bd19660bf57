//! Section 3.2, *Find the least-maximum tool deviation*: the posture on a path through ω4 ∥ ω6 where
//! θ7 is stationary with respect to θ4, θ5 and θ6 at once, found by a multi-guided displacement
//! (Appendix A, three guiding coefficients).
//!
//! Joints 1, 2, 3, 7, 8, 9 are passive, joints 4, 5, 6 guided. Three virtual displacements,
//! each with passive joints 1, 2, 3, 7, 8, 9, are driven by joint 4 (5, 6 locked), joint 5 (4, 6
//! locked) and joint 6p (4, 5, 6 locked; the substitute for joint 6 of Section 3.2, which stays
//! regular as θ7 → 0). Each step restores their joint-7 virtual rates linearly to zero over the
//! step ("achieved and maintained"); the steps repeat until all three are below tolerance.

//!
//! Also here: the two saddles (the reference posture's and the flipped wrist's, one per
//! inverse-kinematic branch) and the deflection at which a saddle's deviation vanishes (a
//! bifurcation of Tables 2 and 3), by secant iteration.

use crate::engine::follow::{Follower, MIN_STEP};
use crate::engine::march::{MAX_RESTORE_PASSES, MAX_STEP_GROWTH, RESTORE_AGREEMENT};
use crate::engine::series::{
    expand, Expansion, Role, Roles, SideCondition, StepStart, VirtualDisplacement, VirtualDriver,
};
use crate::error::{Move, SeriesError};
use crate::kinematics::closed_loop::{LoopPosture, CLOSED_AT_LEAST_MAX};
use crate::kinematics::joints::{ADJUSTED, J4, J5, J6, J7, J9, LEAST_MAX};
use crate::method::locate::locate;

/// Stationarity residual at which the least-maximum search stops: the largest
/// |∂θ7/∂θ4|, |∂θ7/∂θ5|, |∂θ7/∂θ6p| left (dimensionless).
pub const STATIONARITY_TOL: f64 = 1e-12;

/// The restoring length (and planned corrector length) of the least-maximum search's first
/// step, and the longest it plans for a later one (in the series' parameter); the value is
/// empirical.
const MAX_RESTORE_OVER: f64 = 1.0;

/// [`restored_exactly`] gives up where one pass shortens the step to less than this fraction
/// of the restoring length it was expanded with (dimensionless): the step then shrinks faster
/// than the length (at low orders on the MA1400) and the passes would not settle. The value is
/// empirical.
const RESTORE_MIN_SHRINK: f64 = 0.5;

/// The first secant step of [`zero_deviation_deflection`] (rad of deflection): the second
/// point is this far above the guess. The value is empirical.
const ZERO_DEVIATION_SECANT_STEP_RAD: f64 = 1e-4;

/// Most secant iterations of [`zero_deviation_deflection`]; the value is empirical.
const ZERO_DEVIATION_SECANT_ITERATIONS: usize = 30;

/// [`zero_deviation_deflection`] stops once the least-maximum deviation |θ7| is below this
/// (rad); the value is empirical.
const ZERO_DEVIATION_SECANT_TOL_RAD: f64 = 1e-13;

/// The result of the least-maximum search.
#[derive(Clone, Copy, Debug)]
pub struct LeastMax {
    /// The posture (rad, loop sign); θ7 is the least-maximum deviation.
    pub q: LoopPosture,
    /// The largest |∂θ7/∂θ4|, |∂θ7/∂θ5|, |∂θ7/∂θ6p| left (dimensionless).
    pub residual: f64,
    /// Steps taken.
    pub steps: usize,
}

/// Roles of the least-maximum search at restoring length `over`.
pub fn least_max_roles(over: f64) -> Roles {
    let mut passive = [false; 9];
    for j in LEAST_MAX {
        passive[j] = true;
    }
    let mut roles = Roles::with_passive(&LEAST_MAX)
        .set(J4, Role::Guided(0))
        .set(J5, Role::Guided(1))
        .set(J6, Role::Guided(2));
    for driver in [
        VirtualDriver::Joint(J4),
        VirtualDriver::Joint(J5),
        VirtualDriver::Joint6p,
    ] {
        roles.virtuals.push(VirtualDisplacement {
            driver,
            passive,
            target: J7,
            condition: SideCondition::Restore { over },
        });
    }
    roles
}

/// The expansion restoring the virtual rates over exactly the step it allows, as the adjusted
/// paths do (DESIGN 6.1), from a first expansion planned over `over` that allows `h`; `None`
/// where that one already restores over its step, or where no such length is found: a shorter
/// restoring length makes the series larger, which shortens the step again, and at low orders
/// (4, 6 on the MA1400) it shrinks faster than the length. The step is then taken from the first
/// expansion, removing the fraction `h/over` of the rates. Restored exactly, the search takes
/// one step of three expansions on the MA1400 at order 10 where half the rates a step (`over` =
/// 2h) took 36 for the 1e-12 of [`STATIONARITY_TOL`].
fn restored_exactly(
    f: &Follower,
    st: &StepStart,
    over: f64,
    h: f64,
) -> Result<Option<(Expansion, f64)>, SeriesError> {
    let mut h = h;
    if h >= over * (1.0 - RESTORE_AGREEMENT) {
        return Ok(None);
    }
    for _ in 0..MAX_RESTORE_PASSES {
        let e = expand(&st.planned_over(h), &least_max_roles(h), f.settings.order)?;
        let h2 = f.allowed_step(&e, h);
        if h2 >= h * (1.0 - RESTORE_AGREEMENT) {
            return Ok(Some((e, h)));
        }
        if h2 < RESTORE_MIN_SHRINK * h || h2 < MIN_STEP {
            return Ok(None);
        }
        h = h2;
    }
    Ok(None)
}

/// Finds the least-maximum deviation from `start` (e.g. the located posture, where ω4 ∥ ω6), to
/// stationarity residual `tol`: each step restores the three virtual rates of joint 7 linearly
/// to zero over the step the series allows, until all three are below `tol` and the loop is
/// closed to [`CLOSED_AT_LEAST_MAX`].
pub fn least_max(f: &Follower, start: &LoopPosture, tol: f64) -> Result<LeastMax, SeriesError> {
    let mut q = *start;
    let mut over = MAX_RESTORE_OVER;
    for steps in 0..f.settings.max_steps {
        let st = f.step_start(&q, over);
        let e = expand(&st, &least_max_roles(over), f.settings.order)?;
        let residual = (0..3).map(|r| e.cv0[r][J7].abs()).fold(0.0, f64::max);
        let closure = f.lp.closure_error(&q);
        if residual < tol && closure.below(CLOSED_AT_LEAST_MAX) {
            return Ok(LeastMax { q, residual, steps });
        }
        let h0 = f.allowed_step(&e, over);
        let (e, mut h) = restored_exactly(f, &st, over, h0)?.unwrap_or((e, h0));
        // the restoring length follows the steps (`over` = 2h), so a series that forces ever
        // shorter steps would shrink the cap with them, past any floor the cap-relative test
        // of `series_step` keeps: a step below MIN_STEP is refused here outright (at order 4 on
        // the MA1400 it went down to 1e-83 before the angles became non-finite)
        if h < MIN_STEP {
            return Err(SeriesError::StepTooSmall {
                step: h,
                theta9: f.theta9_at(q[J9]),
            });
        }
        let step = f.finish_step(&q, e, &mut h)?;
        q = step.end;
        // plan the next restore over twice this step (a step may at most double), at most 1
        over = (MAX_STEP_GROWTH * step.h).min(MAX_RESTORE_OVER);
    }
    Err(SeriesError::TooManySteps {
        what: Move::LeastMax,
        steps: f.settings.max_steps,
        theta9: f.theta9_at(q[J9]),
    })
}

/// Which least-maximum saddle: the one at the reference posture (θ4 = θ4*), or the one of the
/// flipped wrist (θ4 + π, θ6 − π), the other inverse-kinematic branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Saddle {
    /// From the located posture.
    Reference,
    /// From the flipped wrist.
    Flipped,
}

/// The least-maximum point of one saddle, from the located posture (Section 3.1).
pub fn least_max_of(f: &Follower, saddle: Saddle) -> Result<LeastMax, SeriesError> {
    let q0 = locate(f)?;
    let start = match saddle {
        Saddle::Reference => q0,
        Saddle::Flipped => {
            let mut q = q0;
            q[J4] += std::f64::consts::PI;
            q[J6] -= std::f64::consts::PI;
            // close the loop again with joints 1, 2, 3, 5, 7, 8 (4, 6, 9 held)
            f.correct(&q, &ADJUSTED)?
        }
    };
    least_max(f, &start, STATIONARITY_TOL)
}

/// The deflection (rad) at which the least-maximum deviation of a saddle vanishes: there the
/// path meets a true singularity (a bifurcation, Tables 2 and 3). Secant iteration from `guess`
/// on `deviation(δ)`; returns the deflection and the least-maximum posture there.
pub fn zero_deviation_deflection(
    least_max_at: &dyn Fn(f64) -> Result<LeastMax, SeriesError>,
    guess: f64,
) -> Result<(f64, LeastMax), SeriesError> {
    let (mut a, mut b) = (guess, guess + ZERO_DEVIATION_SECANT_STEP_RAD);
    let (mut fa, mut lb) = (least_max_at(a)?.q[J7], least_max_at(b)?);
    for _ in 0..ZERO_DEVIATION_SECANT_ITERATIONS {
        let fb = lb.q[J7];
        if fb.abs() < ZERO_DEVIATION_SECANT_TOL_RAD || fb == fa {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        a = b;
        fa = fb;
        b = c;
        lb = least_max_at(b)?;
    }
    Ok((b, lb))
}
