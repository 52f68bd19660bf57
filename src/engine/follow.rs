//! The stepping engine: path following with the series of [`crate::engine::series`] (Appendix A): one
//! predictor-corrector step, step-length control, the moves built from steps, the Newton
//! corrector, and Appendix B's `findZeroAngleDerivative`. The stages of the method that use it
//! are in [`crate::method`].
//!
//! **Corrector.** The closure residual at the start of a step, as a spatial twist `ε`
//! (the displacement from the chain frame to the desired frame), is fed into the expansion as
//! `T_BC[0] = −ε/h_plan` (Eq. (A4)), so that the step removes it while it advances and error
//! does not accumulate. `h_plan` is the previous step length, and a step may grow at most to
//! twice it, so the correction never overshoots by more than the error itself. A separate
//! Newton corrector ([`Follower::correct`]) places a guessed posture on the loop.
//!
//! **Step length.** The smallest of: the caller's cap (distance to the goal, or the paper's
//! fractions of the distance to a located singularity, Section 3.4); the step at which the last
//! two angle terms of the series reach the truncation tolerance (a root-test estimate of the
//! radius of convergence); the step that turns any joint by 1 rad, the effective radius of
//! convergence of joint rotation the paper adopts (Section 3.5). If the closure error after the
//! step exceeds the threshold, the step is halved (up to 10 times) and then the move fails with
//! [`SeriesError::ClosureExceeded`] rather than drifting.

use crate::engine::series::{expand, Expansion, Role, Roles, StepStart, DEFAULT_ORDER, MAX_ORDER};
use crate::error::{Move, SeriesError};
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
pub const MIN_FOLLOW_ORDER: usize = 4;

/// Smallest step the series may impose before the path is declared singular for its roles.
pub const MIN_STEP: f64 = 1e-10;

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
            truncation_tol_rad: 1e-12,
            closure: CLOSED_AFTER_STEP,
            max_joint_change_rad: 1.0,
            max_step_rad: 0.5,
            max_steps: 200_000,
            singular_point: None,
        }
    }
}

/// Whether `order` is one path following accepts ([`MIN_FOLLOW_ORDER`] to
/// [`crate::engine::series::MAX_ORDER`]): the one source of the order limits of tasks and options.
pub fn order_is_followable(order: usize) -> bool {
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
        for lag in 0..2.min(p) {
            let k = p - 1 - lag; // angle term t^(k+1)
            let a = (0..LOOP_JOINTS)
                .map(|j| (e.c[j][k] / (k + 1) as f64).abs())
                .fold(0.0, f64::max);
            if a > 0.0 {
                h = h.min((tol / a).powf(1.0 / (k + 1) as f64));
            }
        }
        // 1 rad rule: shrink until no joint turns more than max_joint_change
        for _ in 0..60 {
            let worst = (0..LOOP_JOINTS)
                .map(|j| e.displacement(j, h).abs())
                .fold(0.0, f64::max);
            if worst <= self.settings.max_joint_change_rad {
                break;
            }
            h *= 0.7;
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

    /// One predictor-corrector step from `q` with `roles`, of length at most `cap`.
    ///
    /// `h_plan` is the step length the corrector plans to remove the residual over (the
    /// previous step); the step is at most `2 h_plan`.
    pub fn step(
        &self,
        q: &LoopPosture,
        roles: &Roles,
        cap: f64,
        h_plan: f64,
    ) -> Result<Step, SeriesError> {
        let start = self.step_start(q, h_plan);
        let expansion = expand(&start, roles, self.settings.order)?;
        let mut h = self.series_step(&expansion, cap.min(2.0 * h_plan), q)?;
        self.finish_step(q, expansion, &mut h)
    }

    /// Takes a step of length `h` (or shorter, halving on excess closure error) along `e`.
    pub fn finish_step(
        &self,
        q: &LoopPosture,
        expansion: Expansion,
        h: &mut f64,
    ) -> Result<Step, SeriesError> {
        let limit = self.settings.closure;
        for _ in 0..=10 {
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
    /// loop closes to rounding ([`CLOSED_TO_ROUNDING`]); after 50 iterations it accepts
    /// [`CLOSED_AFTER_NEWTON`]. A singular solve is reported with the joints involved, unless
    /// the loop is already closed to [`CLOSED_AFTER_NEWTON`] there.
    pub fn correct(
        &self,
        q: &LoopPosture,
        passive: &[usize; 6],
    ) -> Result<LoopPosture, SeriesError> {
        let mut q = *q;
        for _ in 0..50 {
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
            let scale = (0.5 / dx.amax().max(1e-300)).min(1.0);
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

    /// Drives active joint `joint` (its role in `roles` is replaced by a unit rate towards
    /// `target`) until its angle equals `target` (rad). Returns the steps taken.
    pub fn move_joint_to(
        &self,
        q: &LoopPosture,
        roles: &Roles,
        joint: usize,
        target: f64,
    ) -> Result<Vec<Step>, SeriesError> {
        let mut q = *q;
        let mut steps = Vec::new();
        let mut h_plan = self.settings.max_step_rad.min(0.05);
        for _ in 0..self.settings.max_steps {
            let remaining = target - q[joint];
            if remaining.abs() < 1e-15 {
                return Ok(steps);
            }
            let r = roles.clone().set(joint, Role::rate(remaining.signum()));
            let step = self.step(&q, &r, remaining.abs(), h_plan)?;
            h_plan = step.h.max(1e-9);
            q = step.end;
            if (target - q[joint]).abs() < 1e-14 {
                q[joint] = target;
                let mut s = step;
                s.end = q;
                steps.push(s);
                return Ok(steps);
            }
            steps.push(step);
        }
        Err(SeriesError::TooManySteps {
            what: Move::DriveJoint {
                joint,
                target_rad: target,
            },
            steps: self.settings.max_steps,
            theta9: self.theta9_at(q[J9]),
        })
    }

    /// Appendix B, `findZeroAngleDerivative(d)`: follows the path whose roles `roles_at(q,
    /// h_plan)` gives, from `start`, until the `d`-th derivative of joint `joint`'s angle
    /// (d = 0: the angle minus `target`; 1: its rate; 2: its rate derivative) reaches zero,
    /// within a travel of `max_travel` in the path parameter.
    ///
    /// Each step expands the series and finds the first root of the truncated series within the
    /// step the series allows, by repeated lower bounds ([`crate::engine::roots::t_zero_bound`] through
    /// [`crate::engine::roots::first_root_in`]), and steps exactly there (so it never overruns the zero),
    /// otherwise the allowed step; the corrector of the next step removes what the predictor
    /// left. It stops when `value · initial ≤ |initial| · 1e-10` (the value has fallen to 1e-10
    /// or changed sign) or the root is closer than 1e-12 (the paper's conditions). Returns the
    /// posture there, or `None` if the zero is not reached within `max_travel`.
    ///
    /// `receding_stops`: Appendix B's case (e), the value moving away from zero with upward
    /// curvature at a step's start, "is taken to be the absence of a root and the search stops"
    /// (`None` at once); otherwise the search goes on with the next step, as the paper also
    /// allows, up to `max_travel`.
    #[allow(clippy::too_many_arguments)]
    pub fn find_zero_angle_derivative(
        &self,
        start: &LoopPosture,
        roles_at: &dyn Fn(&LoopPosture, f64) -> Roles,
        joint: usize,
        d: usize,
        target: f64,
        max_travel: f64,
        receding_stops: bool,
    ) -> Result<Option<LoopPosture>, SeriesError> {
        let mut q = *start;
        let mut h_plan = self.settings.max_step_rad.min(0.05);
        let mut travelled = 0.0;
        let mut first: Option<f64> = None;
        let mut buf = [0.0; crate::engine::series::MAX_ORDER + 2];
        for _ in 0..self.settings.max_steps {
            let st = self.step_start(&q, h_plan);
            let e = expand(&st, &roles_at(&q, h_plan), self.settings.order)?;
            let n = e.angle_derivative_series(joint, d, &mut buf);
            if d == 0 {
                buf[0] = q[joint] - target;
            }
            let value = buf[0];
            let v0 = *first.get_or_insert(value);
            if value * v0 <= v0.abs() * 1e-10 || value == 0.0 {
                return Ok(Some(q));
            }
            let remaining = max_travel - travelled;
            if remaining <= 0.0 {
                return Ok(None);
            }
            if receding_stops
                && crate::engine::roots::t_zero_bound(&buf[..n]).case
                    == crate::engine::roots::BoundCase::E
            {
                return Ok(None);
            }
            let tx = self.series_step(&e, remaining.min(2.0 * h_plan), &q)?;
            // the first root of the truncated series within the allowed step, by repeated
            // lower bounds (crate::engine::roots::first_root_in), so the step never overruns it
            let mut h = match crate::engine::roots::first_root_in(&buf[..n], tx) {
                Some(t0) if t0 < 1e-12 => return Ok(Some(q)),
                Some(t0) => t0,
                None => tx,
            };
            let step = self.finish_step(&q, e, &mut h)?;
            travelled += step.h;
            h_plan = step.h.max(1e-9);
            q = step.end;
        }
        Err(SeriesError::TooManySteps {
            what: Move::FindZero { joint, d },
            steps: self.settings.max_steps,
            theta9: self.theta9_at(q[J9]),
        })
    }
}
