//! Seams in the cell's coordinates (DESIGN 15): the part of the seam a crossing covers, and how
//! close the seam passes to the singularity, as the equivalent deflection.
//!
//! The paper studies tool paths made by its construction, a deflection δ of joint 9 from the
//! path through ω4 ∥ ω6 (Section 3.1). A seam given as an arc or a line has no δ; its closeness
//! to the singularity is what the method measures anyway: the least-maximum deviation θ7*
//! (Section 3.2), the least tilt of the tool that gets past the singularity with joint 4's rate
//! bounded. The *equivalent deflection* of a seam is the deflection of the paper's `tcp`
//! construction, at the same robot, reference posture and pivot, whose least-maximum deviation
//! equals the seam's: it places a seam on the axis of Tables 2 and 3. For a case of the paper's
//! own construction it is its deflection.

use crate::engine::follow::{FollowSettings, Follower};
use crate::error::SeriesError;
use crate::kinematics::closed_loop::{LoopSetup, RobotModel, TiltCentre};
use crate::kinematics::joints::J7;
use crate::kinematics::robot::DOF;
use crate::method::least_max::{least_max, STATIONARITY_TOL};
use crate::method::locate::locate;

/// The first secant step of [`equivalent_deflection`] (rad of deflection): the second point is
/// this far above δ = θ7*. The value is empirical.
const EQUIVALENT_SECANT_STEP_RAD: f64 = 1e-3;

/// Most secant iterations of [`equivalent_deflection`] before it gives up (the deviation is
/// then not monotone there); the value is empirical.
const EQUIVALENT_SECANT_ITERATIONS: usize = 40;

/// [`equivalent_deflection`] has converged when the deviation at its deflection is within this
/// of the seam's (rad of deviation); the value is empirical.
const EQUIVALENT_SECANT_TOL_RAD: f64 = 1e-12;

/// The least-maximum deviation θ7* (rad, signed) of the paper's `tcp` construction at
/// deflection `deflection_rad` with `pivot_m`, at the reference posture `reference` (the
/// model's where `None`).
fn deviation_at(
    model: &RobotModel,
    reference: Option<&[f64; DOF]>,
    settings: FollowSettings,
    pivot_m: f64,
    deflection_rad: f64,
) -> Result<f64, SeriesError> {
    let lp = model.loop_at(
        reference,
        LoopSetup {
            deflection_rad,
            pivot_m,
            tilt: TiltCentre::Tcp,
            seam: None,
        },
    );
    let f = Follower { lp: &lp, settings };
    let q0 = locate(&f)?;
    Ok(least_max(&f, &q0, STATIONARITY_TOL)?.q[J7])
}

/// The equivalent deflection (rad) of a seam whose least-maximum deviation is `deviation_rad`:
/// the `tcp` construction's deflection with that deviation, by secant iteration on
/// deviation(δ) from δ = θ7* (the spherical wrist's answer), to 1e-12 rad of deviation. `None`
/// when the iteration does not settle within 40 steps (the deviation is not monotone there).
pub(crate) fn equivalent_deflection(
    model: &RobotModel,
    reference: Option<&[f64; DOF]>,
    settings: FollowSettings,
    pivot_m: f64,
    deviation_rad: f64,
) -> Result<Option<f64>, SeriesError> {
    let g = |d: f64| -> Result<f64, SeriesError> {
        Ok(deviation_at(model, reference, settings, pivot_m, d)? - deviation_rad)
    };
    let (mut a, mut b) = (deviation_rad, deviation_rad + EQUIVALENT_SECANT_STEP_RAD);
    let (mut ga, mut gb) = (g(a)?, g(b)?);
    for _ in 0..EQUIVALENT_SECANT_ITERATIONS {
        if gb.abs() < EQUIVALENT_SECANT_TOL_RAD {
            return Ok(Some(b));
        }
        if gb == ga {
            break;
        }
        let c = b - gb * (b - a) / (gb - ga);
        if !c.is_finite() || c.abs() >= std::f64::consts::FRAC_PI_2 {
            break;
        }
        (a, ga) = (b, gb);
        b = c;
        gb = g(b)?;
    }
    Ok(None)
}
