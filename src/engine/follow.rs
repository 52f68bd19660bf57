//! The stepping engine: path following with the series of [`crate::engine::series`] (Appendix A):
//! the start of a step, step-length control, the end of a step with its closure check, and the
//! Newton corrector. The stepping loop built from these steps, the single step of its
//! handshake and the moves ([`Follower::move_joint_to`], Appendix B's
//! `findZeroAngleDerivative`) are in [`crate::engine::march`]; the stages of the method that
//! use them are in [`crate::method`].
//!
//! **Corrector.** The closure residual at the start of a step, as a spatial twist `ε`
//! (the displacement from the chain frame to the desired frame), is fed into the expansion as
//! `T_BC[0] = −ε/h_plan` (Eq. (A4)), so that the step removes it while it advances and error
//! does not accumulate. `h_plan` is the previous step length, and a step may grow at most to
//! twice it ([`crate::engine::march::MAX_STEP_GROWTH`]), so the correction never overshoots by
//! more than the error itself. A separate Newton corrector ([`Follower::correct`]) places a
//! guessed posture on the loop.
//!
//! **Step length.** The smallest of: the caller's cap (distance to the goal, or the paper's
//! fractions of the distance to a located singularity, Section 3.4); the step at which the last
//! two angle terms of the series reach the truncation tolerance (a root-test estimate of the
//! radius of convergence); the step that turns any joint by 1 rad, the effective radius of
//! convergence of joint rotation the paper adopts (Section 3.5). If the closure error after the
//! step exceeds the threshold, the step is halved (up to [`CLOSURE_HALVINGS`] times) and then
//! the move fails with [`SeriesError::ClosureExceeded`] rather than drifting.

use crate::engine::series::{Expansion, StepStart, DEFAULT_ORDER, DIVISOR_FLOOR, MAX_ORDER};
use crate::error::SeriesError;
use crate::kinematics::closed_loop::{
    ClosedLoop, ClosureError, ClosureTolerance, LoopPosture, CLOSED_AFTER_NEWTON,
    CLOSED_AFTER_STEP, CLOSED_TO_ROUNDING,
};
use crate::kinematics::joints::{theta9_paper, JointSet, Theta9Display, J9, LOOP_JOINTS};
use crate::kinematics::screw::Screw;
use nalgebra::Matrix6;

/// Lowest series order for path following: the step control estimates the truncation error from
/// the last two series terms, and below 4 the steps that keep it under tolerance are too short
/// to cross a window (the expansion itself works at any order from 1 to
/// [`crate::engine::series::MAX_ORDER`]).
pub(crate) const MIN_FOLLOW_ORDER: usize = 4;

/// Smallest step the series may impose before the path is declared singular for its roles
/// (path parameter, rad of the driving joint at unit rate; DESIGN 6.4): a step this short
/// advances a path of order 1 rad in 1e10 steps, far beyond any step budget, so the series
/// asking for it means the roles meet a singularity they cannot pass.
pub const MIN_STEP: f64 = 1e-10;

/// Default truncation tolerance of a step (rad, [`FollowSettings::truncation_tol_rad`]): the
/// size the last two angle terms of the series may reach at the step's length (DESIGN 6.2), a
/// root-test estimate of the truncation error three orders below the closure error accepted
/// after a step ([`CLOSED_AFTER_STEP`], 1e-9), so that the closure check seldom has to halve.
pub(crate) const TRUNCATION_TOL_RAD: f64 = 1e-12;

/// How many of the last angle terms of a step's series the truncation estimate looks at: the
/// last two (a single term can vanish by symmetry while the series goes on).
pub(crate) const TRUNCATION_TERMS: usize = 2;

/// Default largest change of any joint in one step (rad, [`FollowSettings::max_joint_change_rad`]):
/// Section 3.5, "consider 1 rad (57.3°) to be its effective value where convergence becomes
/// impractically slow" for the sine and cosine of joint rotation.
pub(crate) const MAX_JOINT_CHANGE_RAD: f64 = 1.0;

/// Factor by which [`Follower::allowed_step`] shrinks a step that turns some joint by more
/// than the 1-rad rule allows (dimensionless): cut by 30 % a pass, the step ends within 30 %
/// of the longest one that meets the rule (a halving could lose half of it).
pub(crate) const ONE_RAD_SHRINK: f64 = 0.7;

/// Most shrinks of the 1-rad rule ([`ONE_RAD_SHRINK`]): 0.7⁶⁰ ≈ 5e-10, so a step is cut to
/// below [`MIN_STEP`] before the passes run out.
pub(crate) const ONE_RAD_SHRINK_PASSES: usize = 60;

/// Default largest step in the path parameter (rad of the driving joint at unit rate,
/// [`FollowSettings::max_step_rad`]; DESIGN 6.2): half the 1-rad rule, a bound for paths on
/// which the series itself would allow more.
pub(crate) const MAX_STEP_RAD: f64 = 0.5;

/// Default most steps of one move ([`FollowSettings::max_steps`]): at order 4 a 60° trace
/// takes tens of thousands; the budget is there to end a loop that no longer advances.
pub(crate) const MAX_STEPS: usize = 200_000;

/// Most halvings of a step whose closure error exceeds the threshold (DESIGN 6.2): 2⁻¹⁰ of the
/// step; a path that still does not close is failing, not stepping too long.
pub(crate) const CLOSURE_HALVINGS: usize = 10;

/// Most Newton iterations of [`Follower::correct`] before it accepts [`CLOSED_AFTER_NEWTON`]:
/// the corrections are damped ([`NEWTON_MAX_CHANGE_RAD`]) far from the loop and converge
/// quadratically on it, a few iterations from a guess within the damping.
pub(crate) const NEWTON_ITERATIONS: usize = 50;

/// Largest joint change of one Newton iteration (rad): larger corrections are scaled down to
/// it, to stay where the first-order model of the corrector holds.
pub(crate) const NEWTON_MAX_CHANGE_RAD: f64 = 0.5;

/// A located singular point (θ9ref, θ4ref; Section 3.4), which bounds the region of convergence
/// of actual-path steps ([`crate::method::region::step_fraction_cap`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularPoint {
    /// θ9ref, loop sign (rad).
    pub theta9_loop_rad: f64,
    /// θ4ref (rad).
    pub theta4_rad: f64,
}

/// Numerical settings of path following.
#[derive(Clone, Copy, Debug)]
pub struct FollowSettings {
    /// Series order `p` (angles to `tᵖ`).
    pub order: usize,
    /// Truncation tolerance of one step (rad): the size of the last series terms.
    pub truncation_tol_rad: f64,
    /// Largest closure error accepted after a step.
    pub closure: ClosureTolerance,
    /// Largest change of any joint in one step (rad; Section 3.5: 1 rad).
    pub max_joint_change_rad: f64,
    /// Largest step in the path parameter (rad of the driving joint at unit rate).
    pub max_step_rad: f64,
    /// The located singular point, once known: actual-path steps are then also limited to a
    /// fraction of the distance to it (Section 3.4).
    pub singular_point: Option<SingularPoint>,
    /// Most steps one move may take (a guard against endless loops: at order 10 a 60° trace
    /// takes about 70 steps, at order 4 tens of thousands).
    pub max_steps: usize,
}

impl Default for FollowSettings {
    fn default() -> Self {
        FollowSettings {
            order: DEFAULT_ORDER,
            truncation_tol_rad: TRUNCATION_TOL_RAD,
            closure: CLOSED_AFTER_STEP,
            max_joint_change_rad: MAX_JOINT_CHANGE_RAD,
            max_step_rad: MAX_STEP_RAD,
            max_steps: MAX_STEPS,
            singular_point: None,
        }
    }
}

/// Whether `order` is one path following accepts ([`MIN_FOLLOW_ORDER`] to
/// [`crate::engine::series::MAX_ORDER`]): the one source of the order limits of tasks and options.
pub(crate) fn order_is_followable(order: usize) -> bool {
    (MIN_FOLLOW_ORDER..=MAX_ORDER).contains(&order)
}

/// The result of one step.
#[derive(Clone, Debug)]
pub struct Step {
    /// The expansion at the start of the step, boxed: it is some 2 kB (rate coefficients sized
    /// for the highest order), and steps are moved and collected by the hundred.
    pub expansion: Box<Expansion>,
    /// The posture at the start.
    pub start: LoopPosture,
    /// The step length taken.
    pub h: f64,
    /// The posture at the end.
    pub end: LoopPosture,
    /// Closure error at the end.
    pub closure: ClosureError,
}

/// Path following on one loop.
#[derive(Clone, Debug)]
pub struct Follower<'a> {
    /// The loop.
    pub lp: &'a ClosedLoop,
    /// Settings.
    pub settings: FollowSettings,
}

impl<'a> Follower<'a> {
    /// A follower with default settings.
    pub fn new(lp: &'a ClosedLoop) -> Self {
        Follower {
            lp,
            settings: FollowSettings::default(),
        }
    }

    /// The closure residual as a spatial twist `ε`: the displacement that carries the chain
    /// frame onto the desired frame, `D W⁻¹`, to first order (rad, m).
    pub fn residual_twist(&self, q: &LoopPosture) -> Screw {
        self.twist_to_desired(&self.lp.chain_frame(q), q)
    }

    /// [`Follower::residual_twist`] from the chain frame `w` at `q`.
    fn twist_to_desired(&self, w: &nalgebra::Isometry3<f64>, q: &LoopPosture) -> Screw {
        let d = self.lp.desired_frame(q[J9]);
        let e = d * w.inverse();
        Screw::new(e.rotation.scaled_axis(), e.translation.vector)
    }

    /// θ9 = `theta9` (rad or m, loop sign) as error messages give it: paper sign, with the unit
    /// of this loop's joint 9.
    pub fn theta9_at(&self, theta9: f64) -> Theta9Display {
        Theta9Display::new(self.lp.joint9_prismatic(), theta9_paper(theta9))
    }

    /// The screws of the loop, joint 6p and the corrector term at `q`.
    pub fn step_start(&self, q: &LoopPosture, h_plan: f64) -> StepStart {
        let g = self.lp.geometry(q);
        StepStart {
            screws: g.screws,
            screw_6p: g.screw_6p,
            residual: self.twist_to_desired(&g.chain_frame, q),
            h_plan,
            theta9: self.theta9_at(q[J9]),
        }
    }

    /// The step length allowed by the series (truncation and 1-rad rule), at most `cap`.
    pub fn allowed_step(&self, e: &Expansion, cap: f64) -> f64 {
        let p = e.order;
        let tol = self.settings.truncation_tol_rad;
        let mut h = cap.min(self.settings.max_step_rad);
        for lag in 0..TRUNCATION_TERMS.min(p) {
            let k = p - 1 - lag; // angle term t^(k+1)
            let a = (0..LOOP_JOINTS)
                .map(|j| (e.c[j][k] / (k + 1) as f64).abs())
                .fold(0.0, f64::max);
            if a > 0.0 {
                h = h.min((tol / a).powf(1.0 / (k + 1) as f64));
            }
        }
        // 1 rad rule: shrink until no joint turns more than max_joint_change
        for _ in 0..ONE_RAD_SHRINK_PASSES {
            let worst = (0..LOOP_JOINTS)
                .map(|j| e.displacement(j, h).abs())
                .fold(0.0, f64::max);
            if worst <= self.settings.max_joint_change_rad {
                break;
            }
            h *= ONE_RAD_SHRINK;
        }
        h
    }

    /// [`Follower::allowed_step`], refusing a step below [`MIN_STEP`] that the series (not the
    /// cap) imposes: the path is then at a singularity the roles cannot pass, and stepping on
    /// would only creep towards it.
    pub fn series_step(
        &self,
        e: &Expansion,
        cap: f64,
        q: &LoopPosture,
    ) -> Result<f64, SeriesError> {
        let h = self.allowed_step(e, cap);
        if h < MIN_STEP && cap > MIN_STEP {
            return Err(SeriesError::StepTooSmall {
                step: h,
                theta9: self.theta9_at(q[J9]),
            });
        }
        Ok(h)
    }

    /// Takes a step of length `h` (or shorter, halving on excess closure error) along `e`.
    pub fn finish_step(
        &self,
        q: &LoopPosture,
        expansion: Expansion,
        h: &mut f64,
    ) -> Result<Step, SeriesError> {
        let limit = self.settings.closure;
        for _ in 0..=CLOSURE_HALVINGS {
            let end = expansion.angles_at(q, *h);
            if !end.iter().all(|x| x.is_finite()) {
                return Err(SeriesError::NonFinite {
                    step: *h,
                    theta9: self.theta9_at(q[J9]),
                });
            }
            let closure = self.lp.closure_error(&end);
            if closure.within(limit) {
                return Ok(Step {
                    expansion: Box::new(expansion),
                    start: *q,
                    h: *h,
                    end,
                    closure,
                });
            }
            *h *= 0.5;
        }
        let end = expansion.angles_at(q, *h);
        let closure = self.lp.closure_error(&end);
        Err(SeriesError::ClosureExceeded {
            position_m: closure.position_m,
            angle_deg: closure.angle_rad.to_degrees(),
            limit_m: limit.position_m,
            step: *h,
            theta9: self.theta9_at(q[J9]),
        })
    }

    /// Newton corrector: moves the `passive` joints (six, 0-based) from a guess `q` until the
    /// loop closes to rounding ([`CLOSED_TO_ROUNDING`]); after [`NEWTON_ITERATIONS`] it accepts
    /// `CLOSED_AFTER_NEWTON`. A singular solve is reported with the joints involved, unless
    /// the loop is already closed to `CLOSED_AFTER_NEWTON` there.
    pub fn correct(
        &self,
        q: &LoopPosture,
        passive: &[usize; 6],
    ) -> Result<LoopPosture, SeriesError> {
        let mut q = *q;
        for _ in 0..NEWTON_ITERATIONS {
            let g = self.lp.geometry(&q);
            let e = self.lp.closure_error_of(&g.chain_frame, q[J9]);
            if e.below(CLOSED_TO_ROUNDING) {
                return Ok(q);
            }
            let eps = self.twist_to_desired(&g.chain_frame, &q);
            let s = g.screws;
            let a = Matrix6::from_fn(|r, c| s[passive[c]].to_vector()[r]);
            let Some(dx) = a.lu().solve(&eps.to_vector()) else {
                // no step is possible from here: the iterations left could not move q
                return if e.below(CLOSED_AFTER_NEWTON) {
                    Ok(q)
                } else {
                    Err(SeriesError::SingularCorrector {
                        joints: JointSet(*passive),
                        theta9: self.theta9_at(q[J9]),
                        position_m: e.position_m,
                        angle_deg: e.angle_rad.to_degrees(),
                    })
                };
            };
            // damp large corrections: stay inside the region where first order holds
            let scale = (NEWTON_MAX_CHANGE_RAD / dx.amax().max(DIVISOR_FLOOR)).min(1.0);
            for (i, &j) in passive.iter().enumerate() {
                q[j] += dx[i] * scale;
            }
        }
        let e = self.lp.closure_error(&q);
        if e.below(CLOSED_AFTER_NEWTON) {
            return Ok(q);
        }
        Err(SeriesError::CorrectorFailed {
            position_m: e.position_m,
            angle_deg: e.angle_rad.to_degrees(),
        })
    }
}
