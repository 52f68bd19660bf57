//! The least-maximum tool deviation (Section 3.2): the posture on a path through ω4 ∥ ω6 where
//! θ7 is stationary with respect to θ4, θ5 and θ6 at once, found by a multi-guided displacement
//! (Appendix A, three guiding coefficients).
//!
//! Joints 1, 2, 3, 7, 8, 9 are passive, joints 4, 5, 6 guided. Three virtual displacements,
//! each with passive joints 1, 2, 3, 7, 8, 9, are driven by joint 4 (5, 6 locked), joint 5 (4, 6
//! locked) and joint 6p (4, 5, 6 locked; the substitute for joint 6 of Section 3.2, which stays
//! regular as θ7 → 0). Each step restores their joint-7 virtual rates linearly to zero over the
//! step ("achieved and maintained"); the steps repeat until all three are below tolerance.

use crate::closed_loop::{LoopPosture, J7, J8, J9};
use crate::error::SeriesError;
use crate::follow::Follower;
use crate::series::{expand, Role, Roles, SideCondition, VirtualDisplacement, VirtualDriver};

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

/// Passive set of Section 3.2.
const PASSIVE: [usize; 6] = [0, 1, 2, J7, J8, J9];

/// Roles of the least-maximum search at restoring length `over`.
pub fn least_max_roles(over: f64) -> Roles {
    let mut passive = [false; 9];
    for j in PASSIVE {
        passive[j] = true;
    }
    let mut roles = Roles::with_passive(&PASSIVE)
        .set(3, Role::Guided(0))
        .set(4, Role::Guided(1))
        .set(5, Role::Guided(2));
    for driver in [
        VirtualDriver::Joint(3),
        VirtualDriver::Joint(4),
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

impl Follower<'_> {
    /// Finds the least-maximum deviation from `start` (e.g. the construction posture, where
    /// ω4 ∥ ω6), to stationarity residual `tol`.
    pub fn least_max(&self, start: &LoopPosture, tol: f64) -> Result<LeastMax, SeriesError> {
        let mut q = *start;
        let mut over = 1.0;
        for steps in 0..self.settings.max_steps {
            let st = self.step_start(&q, over);
            let e = expand(&st, &least_max_roles(over), self.settings.order)?;
            let residual = (0..3).map(|r| e.cv[r][J7][0].abs()).fold(0.0, f64::max);
            let closure = self.lp.closure_error(&q);
            if residual < tol && closure.position_m < 1e-13 && closure.angle_rad < 1e-13 {
                return Ok(LeastMax { q, residual, steps });
            }
            let mut h = self.allowed_step(&e, over);
            let step = self.finish_step(&q, e, &mut h)?;
            q = step.end;
            // restore over the next step length the series allows (at most 1)
            over = (2.0 * step.h).min(1.0);
        }
        Err(SeriesError::TooManySteps {
            what: "the least-maximum search".into(),
            steps: self.settings.max_steps,
            theta9_deg: crate::closed_loop::paper_theta9(q[J9]).to_degrees(),
        })
    }
}
