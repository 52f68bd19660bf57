//! The stepping loop: one [`March`] along a path that every path-following stage drives, the
//! single step it takes ([`Follower::step`]), and the engine's two moves built on it,
//! [`Follower::move_joint_to`] and Appendix B's [`Follower::find_zero_angle_derivative`].
//!
//! **The handshake.** Every step of every path is the same four things (Appendix A's combined
//! predictor-corrector):
//!
//! 1. the series is expanded at the current posture with the closure residual `ε` fed in as
//!    `T_BC[0] = −ε/h_plan` (Eq. (A4)), so that the step removes the error the previous one
//!    left while it advances; `h_plan` is the *planned* corrector length, the previous step;
//! 2. the step is the smallest of the stage's cap (the distance to its goal; Section 3.4's
//!    0.3 of the distance to the located singular point; Section 3.5's 14° of θ4 or 0.3 of the
//!    Eq. (3) step), [`MAX_STEP_GROWTH`] times `h_plan` (so the correction applied, at most
//!    twice `ε`, never overshoots by more than `ε` itself), and what the series allows
//!    ([`Follower::series_step`]: its truncation estimate and Section 3.5's 1-rad rule);
//! 3. the series is evaluated at that step, halved on excess closure error
//!    ([`Follower::finish_step`]);
//! 4. the next step's corrector is planned over the step just taken, at least
//!    [`MIN_PLAN_STEP`].
//!
//! A [`March`] owns the posture, `h_plan` and the step count, and runs the step budget
//! ([`crate::engine::follow::FollowSettings::max_steps`]); each stage keeps its own logic: its
//! roles, its cap, where it stops and what it records ([`March::run`]).

use crate::engine::follow::{Follower, Step};
use crate::engine::roots::{first_root_in, t_zero_bound, BoundCase};
use crate::engine::series::{expand, Expansion, Role, Roles, StepStart, MAX_ORDER};
use crate::error::{Move, SeriesError};
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::J9;
use std::ops::ControlFlow;

/// The first corrector length of the engine's own moves ([`Follower::move_joint_to`],
/// [`Follower::find_zero_angle_derivative`]), at most the largest step
/// ([`crate::engine::follow::FollowSettings::max_step_rad`]) (rad of the driving joint at unit
/// rate). A move starts on the loop, so the corrector term is rounding either way; what the
/// value sets is the first step, at most [`MAX_STEP_GROWTH`] times it, 0.1 rad, from which the
/// series' own estimate takes over as the steps double.
pub(crate) const INITIAL_PLAN_STEP: f64 = 0.05;

/// The first corrector length of the method's path traces ([`March::trace`]: the actual and
/// adjusted paths of Sections 3-3.4, the moves of Section 3.4.2, the maneuver's phases of
/// Section 3.5) (rad of the driving joint at unit rate). They start where the path is steep or
/// about to be (an intercept, the least-maximum point, the Start), and take a first step of at
/// most 0.02 rad before the steps double up to what the series allows.
pub(crate) const INITIAL_TRACE_PLAN_STEP: f64 = 0.01;

/// The least corrector length planned after a step (rad of the driving joint at unit rate): a
/// step shortened to rounding (the last step of a move a few ulps short of its goal, or one
/// the closure check halved ten times) would otherwise make `−ε/h_plan` of the next step
/// enormous and its growth limit vanish; at 1e-9 the term stays within 1e9 ε and the next step
/// may still reach 2e-9.
pub(crate) const MIN_PLAN_STEP: f64 = 1e-9;

/// How much longer than the planned corrector length `h_plan` a step may be (dimensionless;
/// Appendix A's corrector, DESIGN 6.2): the step removes `(h/h_plan) ε` of the residual `ε`,
/// so at most twice it, which overshoots by at most `ε` itself.
pub(crate) const MAX_STEP_GROWTH: f64 = 2.0;

/// A path's driving joint within this of its goal has reached it (rad, or m for a prismatic
/// joint 9): some 50 ulps at angles of order 1, the rounding a step's series evaluation at
/// exactly the remaining distance leaves. A move's last step is placed on its target from
/// there; an adjusted path or a maneuver phase that is there takes no more steps.
pub(crate) const GOAL_REACHED: f64 = 1e-14;

/// A move whose joint is within this of its target (rad) takes no step at all: the target is
/// the joint's angle to a few ulps.
pub(crate) const NOTHING_TO_MOVE_RAD: f64 = 1e-15;

/// Appendix B's stop on the value: `findZeroAngleDerivative` has arrived when
/// `θz1 θz0 ≤ |θz0| 10⁻¹⁰`, the value on the side of its initial value no more than 1e-10 (in
/// the unit of the d-th derivative: rad, rad per unit path parameter, …) or past zero.
pub(crate) const ZERO_VALUE_TOL: f64 = 1e-10;

/// Appendix B's stop on the step: `findZeroAngleDerivative` has arrived when the first root of
/// the truncated series is closer than this (`t0 > 10⁻¹²` continues the loop; path parameter,
/// rad of the driving joint at unit rate).
pub(crate) const ZERO_STEP_TOL: f64 = 1e-12;

/// Most re-expansions of a stage that restores a guided side condition over exactly the step
/// it takes (the adjusted paths, the least-maximum search, the maneuver; DESIGN 6.1, 11.5): a
/// shorter restoring length makes the series larger, which may shorten the step again, and
/// where the two do not settle within a few passes the last expansion is taken.
pub(crate) const MAX_RESTORE_PASSES: usize = 8;

/// Relative agreement (dimensionless) at which the step the series allows is the restoring
/// length it was expanded with (`h2 ≥ h (1 − 1e-12)`): a few thousand ulps, far below any
/// change the restoring length makes to the step.
pub(crate) const RESTORE_AGREEMENT: f64 = 1e-12;

/// The smaller of the stage's `cap` and the growth limit, [`MAX_STEP_GROWTH`] `h_plan`.
fn grown(cap: f64, h_plan: f64) -> f64 {
    cap.min(MAX_STEP_GROWTH * h_plan)
}

impl Follower<'_> {
    /// One predictor-corrector step from `q` with `roles`, of length at most `cap` (the
    /// handshake of the [module documentation](self) with an explicit `h_plan`).
    ///
    /// `h_plan` is the step length the corrector plans to remove the residual over (the
    /// previous step); the step is at most [`MAX_STEP_GROWTH`] `h_plan`.
    pub fn step(
        &self,
        q: &LoopPosture,
        roles: &Roles,
        cap: f64,
        h_plan: f64,
    ) -> Result<Step, SeriesError> {
        let start = self.step_start(q, h_plan);
        let expansion = expand(&start, roles, self.settings.order)?;
        let mut h = self.series_step(&expansion, grown(cap, h_plan), q)?;
        self.finish_step(q, expansion, &mut h)
    }
}

/// A march along a path: the posture, the planned corrector length `h_plan` and the steps
/// taken, advanced one step at a time by the stage that drives it (see the
/// [module documentation](self)).
#[derive(Clone, Debug)]
pub(crate) struct March<'f, 'a> {
    f: &'f Follower<'a>,
    q: LoopPosture,
    h_plan: f64,
    steps: usize,
}

impl<'f, 'a> March<'f, 'a> {
    /// An engine move's march from `start` (first corrector length [`INITIAL_PLAN_STEP`], at
    /// most the largest step).
    pub(crate) fn new(f: &'f Follower<'a>, start: &LoopPosture) -> Self {
        Self::planned(f, start, f.settings.max_step_rad.min(INITIAL_PLAN_STEP))
    }

    /// A path trace's march from `start` (first corrector length [`INITIAL_TRACE_PLAN_STEP`]).
    pub(crate) fn trace(f: &'f Follower<'a>, start: &LoopPosture) -> Self {
        Self::planned(f, start, INITIAL_TRACE_PLAN_STEP)
    }

    fn planned(f: &'f Follower<'a>, start: &LoopPosture, h_plan: f64) -> Self {
        March {
            f,
            q: *start,
            h_plan,
            steps: 0,
        }
    }

    /// The follower it steps with.
    pub(crate) fn follower(&self) -> &'f Follower<'a> {
        self.f
    }

    /// The current posture (rad, loop sign): the start, then the end of the last step.
    pub(crate) fn posture(&self) -> &LoopPosture {
        &self.q
    }

    /// The corrector length planned for the next step (the last step, at least
    /// [`MIN_PLAN_STEP`]).
    pub(crate) fn h_plan(&self) -> f64 {
        self.h_plan
    }

    /// Steps taken.
    pub(crate) fn steps(&self) -> usize {
        self.steps
    }

    /// The start of the next step, its corrector planned over `h_plan`.
    pub(crate) fn start(&self) -> StepStart {
        self.start_over(self.h_plan)
    }

    /// The start of the next step, its corrector planned over `over` (a stage that restores a
    /// side condition over exactly the step it takes plans both over that step).
    pub(crate) fn start_over(&self, over: f64) -> StepStart {
        self.f.step_start(&self.q, over)
    }

    /// The series from `start` with `roles`, at the follower's order.
    pub(crate) fn expand(
        &self,
        start: &StepStart,
        roles: &Roles,
    ) -> Result<Expansion, SeriesError> {
        expand(start, roles, self.f.settings.order)
    }

    /// The stage's `cap` within the growth limit, [`MAX_STEP_GROWTH`] `h_plan`.
    pub(crate) fn cap(&self, cap: f64) -> f64 {
        grown(cap, self.h_plan)
    }

    /// The step the series `e` allows from the current posture within the stage's `cap` and
    /// the growth limit ([`Follower::series_step`]).
    pub(crate) fn series_step(&self, e: &Expansion, cap: f64) -> Result<f64, SeriesError> {
        self.f.series_step(e, self.cap(cap), &self.q)
    }

    /// Takes the step of length `h` (or shorter, halved on excess closure error) along `e`
    /// from the current posture, and advances: the posture to its end, `h_plan` to its length
    /// (at least [`MIN_PLAN_STEP`]).
    pub(crate) fn take(&mut self, e: Expansion, h: f64) -> Result<Step, SeriesError> {
        let mut h = h;
        let step = self.f.finish_step(&self.q, e, &mut h)?;
        self.advance(&step);
        Ok(step)
    }

    /// The posture to the end of `step`, `h_plan` to its length (at least [`MIN_PLAN_STEP`]),
    /// one more step.
    fn advance(&mut self, step: &Step) {
        self.h_plan = step.h.max(MIN_PLAN_STEP);
        self.q = step.end;
        self.steps += 1;
    }

    /// One whole step with `roles`, at most `cap`: [`March::series_step`] on the expansion
    /// planned over `h_plan`, then [`March::take`].
    pub(crate) fn step(&mut self, roles: &Roles, cap: f64) -> Result<Step, SeriesError> {
        let step = self.f.step(&self.q, roles, cap, self.h_plan)?;
        self.advance(&step);
        Ok(step)
    }

    /// Places joint `joint` at `value` at the end of the step just taken, `step`, and so at
    /// the current posture (a goal reached to rounding, [`GOAL_REACHED`]).
    pub(crate) fn land(&mut self, step: &mut Step, joint: usize, value: f64) {
        step.end[joint] = value;
        self.q[joint] = value;
    }

    /// Runs `stage` once per step until it breaks with its result, within the step budget
    /// ([`crate::engine::follow::FollowSettings::max_steps`] calls); `None` when the budget
    /// runs out (the stage's error is then [`March::exhausted`], or its own "not found"). Each
    /// call that continues takes one step.
    pub(crate) fn run<T, E>(
        &mut self,
        mut stage: impl FnMut(&mut Self) -> Result<ControlFlow<T>, E>,
    ) -> Result<Option<T>, E> {
        for _ in 0..self.f.settings.max_steps {
            if let ControlFlow::Break(t) = stage(self)? {
                return Ok(Some(t));
            }
        }
        Ok(None)
    }

    /// The error of a march that ran out of its step budget doing `what`, at its posture.
    pub(crate) fn exhausted(&self, what: Move) -> SeriesError {
        SeriesError::TooManySteps {
            what,
            steps: self.f.settings.max_steps,
            theta9: self.f.theta9_at(self.q[J9]),
        }
    }
}

impl Follower<'_> {
    /// Drives active joint `joint` (its role in `roles` is replaced by a unit rate towards
    /// `target`) until its angle equals `target` (rad). Returns the steps taken.
    pub fn move_joint_to(
        &self,
        q: &LoopPosture,
        roles: &Roles,
        joint: usize,
        target: f64,
    ) -> Result<Vec<Step>, SeriesError> {
        let mut m = March::new(self, q);
        let mut steps = Vec::new();
        let arrived = m.run(|m| {
            let remaining = target - m.posture()[joint];
            if remaining.abs() < NOTHING_TO_MOVE_RAD {
                return Ok(ControlFlow::Break(()));
            }
            let r = roles.clone().set(joint, Role::rate(remaining.signum()));
            let mut step = m.step(&r, remaining.abs())?;
            let landed = (target - step.end[joint]).abs() < GOAL_REACHED;
            if landed {
                m.land(&mut step, joint, target);
            }
            steps.push(step);
            Ok(if landed {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            })
        })?;
        match arrived {
            Some(()) => Ok(steps),
            None => Err(m.exhausted(Move::DriveJoint {
                joint,
                target_rad: target,
            })),
        }
    }

    /// Appendix B, `findZeroAngleDerivative(d)`: follows the path whose roles `roles_at(q,
    /// h_plan)` gives, from `start`, until the `d`-th derivative of joint `joint`'s angle
    /// (d = 0: the angle minus `target`; 1: its rate; 2: its rate derivative) reaches zero,
    /// within a travel of `max_travel` in the path parameter.
    ///
    /// Each step expands the series and finds the first root of the truncated series within the
    /// step the series allows, by repeated lower bounds ([`crate::engine::roots::t_zero_bound`]
    /// through [`crate::engine::roots::first_root_in`]), and steps exactly there (so it never
    /// overruns the zero), otherwise the allowed step; the corrector of the next step removes
    /// what the predictor left (the paper limits the steps approaching the zero to fractions
    /// of the allowed step and runs a separate corrector instead; DESIGN 6.3). It stops when
    /// `value · initial ≤ |initial| · 1e-10` ([`ZERO_VALUE_TOL`]: the value has fallen to
    /// 1e-10 or changed sign) or the root is closer than 1e-12 ([`ZERO_STEP_TOL`]), the
    /// paper's conditions. Returns the posture there, or `None` if the zero is not reached
    /// within `max_travel`.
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
        let mut m = March::new(self, start);
        let mut travelled = 0.0;
        let mut first: Option<f64> = None;
        let mut theta_d = [0.0; MAX_ORDER + 2];
        let found = m.run(|m| {
            let q = *m.posture();
            // "Apply corrector; Conduct series expansion for predictor" (the corrector is the
            // T_BC[0] term of the expansion, Eq. (A4))
            let e = m.expand(&m.start(), &roles_at(&q, m.h_plan()))?;
            // "Evaluate θz1^[d] from series coefficients; θz0^[d] ← θz1^[d]" (at the start)
            let n = e.angle_derivative_series(joint, d, &mut theta_d);
            if d == 0 {
                theta_d[0] = q[joint] - target;
            }
            let value = theta_d[0];
            let v0 = *first.get_or_insert(value);
            // "while (t0 > 10⁻¹² && θz1 θz0 > |θz0| 10⁻¹⁰)"
            if value * v0 <= v0.abs() * ZERO_VALUE_TOL || value == 0.0 {
                return Ok(ControlFlow::Break(Some(q)));
            }
            let remaining = max_travel - travelled;
            if remaining <= 0.0 {
                return Ok(ControlFlow::Break(None));
            }
            // case (e) at the step's start: the absence of a root
            if receding_stops && t_zero_bound(&theta_d[..n]).case == BoundCase::E {
                return Ok(ControlFlow::Break(None));
            }
            // "tx ← maxStep()"
            let tx = m.series_step(&e, remaining)?;
            // "t0 ← tZeroBound(θz^[d][0 … p − d])", repeated up to the first root of the
            // truncated series within tx, so the step never overruns it
            let t0 = match first_root_in(&theta_d[..n], tx) {
                Some(t0) if t0 < ZERO_STEP_TOL => return Ok(ControlFlow::Break(Some(q))),
                Some(t0) => t0,
                None => tx,
            };
            // "Update kinematic variables at t0 from series expansion"
            travelled += m.take(e, t0)?.h;
            Ok(ControlFlow::Continue(()))
        })?;
        found.ok_or_else(|| m.exhausted(Move::FindZero { joint, d }))
    }
}
