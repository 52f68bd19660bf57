//! Executing the maneuver and the whole crossing (Section 3.5).
//!
//! The maneuver runs at a constant traversal rate on joint 9. Joints 4 and 9 are active: on each
//! half, joint 4 follows the planned profile ([`super::profile`]): constant acceleration while
//! the ratio changes, then a constant C4/C9 ratio. Joint 6 is guided so that θ7 is stationary
//! with respect to it (the least deviation for the posture, Appendix A; joint 6p drives the
//! virtual displacement where |θ7| is small), and joints 1, 2, 3, 5, 7, 8 are passive. Step
//! lengths: at most 0.3 of the Eq. (3) step (joint 4 turning by 1 rad) while accelerating, at
//! most 14° of θ4 at a constant ratio, never across a change of phase, and within what the
//! series allows (its truncation estimate and the 1-rad rule of [`crate::engine::follow`]).
//!
//! The whole crossing: the actual path (θ7 = 0) from the window's start to the Start, the
//! maneuver from the Start through θ9ref to the End, the actual path from the End to the
//! window's end. Every step keeps its series, so that the trajectory is sampled at any time
//! from the series of the step that contains it, not re-solved.

use super::plan::ManeuverPlan;
use super::profile::{one_radian_step, HalfProfile};
use crate::engine::follow::{Follower, Step};
use crate::engine::march::{March, GOAL_REACHED, MAX_RESTORE_PASSES, RESTORE_AGREEMENT};
use crate::engine::series::DIVISOR_FLOOR;
use crate::engine::series::{Role, Roles};
use crate::error::SeriesError;
use crate::kinematics::closed_loop::{ClosedLoop, ClosureError, LoopPosture};
use crate::kinematics::joints::{angle_diff, J4, J5, J6, J7, J8, J9, ROBOT};
use crate::kinematics::screw::PARALLEL_SINE;
use crate::method::least_max::STATIONARITY_TOL;
use crate::method::region::Side;
use crate::method::trace::adjusted_roles;
use std::ops::ControlFlow;

/// Largest change of θ4 in one constant-ratio step (rad; 14°, Section 3.5).
pub(crate) const MAX_CONSTANT_RATE_STEP_RAD: f64 = 14.0 * std::f64::consts::PI / 180.0;
/// Fraction of the Eq. (3) step taken while accelerating (Section 3.5: "The step length limit
/// is subsequently set to 0.3 s").
pub(crate) const ACCELERATING_STEP_FRACTION: f64 = 0.3;
/// A phase boundary within this of θ9 is at it (rad, or m on a line seam): a step ending this
/// close to its phase's end is placed on it, and a knee this close to θ9ref (a half that
/// accelerates all the way) is θ9ref; the rounding of the profile's knee and of a step's end,
/// far below any step.
pub(crate) const PHASE_BOUNDARY: f64 = 1e-12;

/// The part of the crossing a step or sample belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Segment {
    /// The actual path before the maneuver.
    Before,
    /// The avoidance maneuver.
    Avoid,
    /// The actual path after it.
    After,
}

impl Segment {
    /// The name used in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Segment::Before => "before",
            Segment::Avoid => "avoid",
            Segment::After => "after",
        }
    }
}

/// One executed series step.
#[derive(Clone, Debug)]
pub struct ExecStep {
    /// The part of the crossing.
    pub segment: Segment,
    /// The step and its series.
    pub step: Step,
    /// Joint 9's rate per unit of the step parameter (±1).
    pub theta9_rate: f64,
}

impl ExecStep {
    /// The step parameter at which joint 9 is at `theta9` (rad, loop sign).
    pub fn parameter_at(&self, theta9: f64) -> f64 {
        (theta9 - self.step.start[J9]) / self.theta9_rate
    }
    /// θ9 where the traversal, running in direction `traversal` (±1, loop sign), enters and
    /// leaves the step (rad, loop sign): steps traced against the traversal (the actual path
    /// before the maneuver, traced outward from the Start) are entered at their end.
    pub fn entry_exit(&self, traversal: f64) -> (f64, f64) {
        let (a, b) = (self.step.start[J9], self.step.end[J9]);
        if (b - a) * traversal >= 0.0 {
            (a, b)
        } else {
            (b, a)
        }
    }
}

/// The executed crossing of one case.
#[derive(Clone, Debug)]
pub struct Crossing {
    /// The direction of the traversal in the loop sign of θ9 (±1): from the before side to
    /// the after side.
    pub traversal: f64,
    /// Steps in execution order.
    pub steps: Vec<ExecStep>,
    /// Largest closure error at the maneuver's step ends.
    pub maneuver_closure: ClosureError,
    /// Largest closure error at any step end.
    pub crossing_closure: ClosureError,
    /// At θ9ref: the largest difference between the executed posture and the least-maximum
    /// posture over joints 1-5, 7 and the physical joint 6 (rad).
    pub ref_mismatch_rad: f64,
    /// At the End: |θ7| of the executed maneuver before it rejoins the actual path (rad).
    pub end_deviation_rad: f64,
    /// At the End: the largest joint change (rad) that places the executed posture exactly on
    /// the actual path (θ7 = 0, Newton corrector): the size of the step in the trajectory there.
    pub end_join_rad: f64,
    /// Number of maneuver steps.
    pub maneuver_steps: usize,
    /// The loop's [`crate::kinematics::closed_loop::ClosedLoop::roll_sign`]: how joint 8 adds to joint 6.
    pub roll_sign: f64,
}

/// Runs one phase of a half: joint 4 on `profile` from the current θ9 to `theta9_to` (rad,
/// loop sign), constant acceleration (`accelerating`) or constant ratio.
fn run_phase(
    f: &Follower,
    q: &mut LoopPosture,
    profile: &HalfProfile,
    theta9_to: f64,
    accelerating: bool,
    out: &mut Vec<ExecStep>,
) -> Result<(), SeriesError> {
    let w = (theta9_to - q[J9]).signum();
    let k = if accelerating {
        profile.acceleration
    } else {
        0.0
    };
    let mut m = March::trace(f, q);
    let ended = m.run(|m| {
        let q = *m.posture();
        let remaining = (theta9_to - q[J9]).abs();
        if remaining < GOAL_REACHED {
            return Ok(ControlFlow::Break(()));
        }
        let rho0 = if accelerating {
            profile.ratio_actual + profile.acceleration * (q[J9] - profile.theta9_actual_rad)
        } else {
            profile.peak_ratio
        };
        // C4(τ) = w ρ(θ9(τ)) = w ρ0 + k τ with θ9 = θ9(0) + w τ
        let c4 = [w * rho0, k, 0.0];
        let phase_cap = if accelerating {
            ACCELERATING_STEP_FRACTION * one_radian_step(c4[0], k)
        } else {
            MAX_CONSTANT_RATE_STEP_RAD / rho0.abs().max(DIVISOR_FLOOR)
        };
        let roles = |q: &LoopPosture, over: f64| -> Roles {
            adjusted_roles(q, w, 0.0, over).set(J4, Role::Active(c4))
        };
        // restore the side condition (and feed the closure residual back) over exactly the
        // step taken: planned at the cap first, which is the step taken whenever the cap binds
        // (one expansion), else shortened to what the series allows and expanded again. Once
        // the side condition holds (the virtual rate of joint 7 below the least-maximum
        // search's STATIONARITY_TOL, every step after the first), restoring it over the cap or
        // over the shorter step is the same to that tolerance: the step is taken from the
        // first expansion (DESIGN 11.5)
        let mut h = m.cap(remaining.min(phase_cap));
        let start = m.start_over(h);
        let mut e = m.expand(&start, &roles(&q, h))?;
        let held = (0..e.virtual_count).all(|v| e.cv0[v][J7].abs() < STATIONARITY_TOL);
        for _ in 0..MAX_RESTORE_PASSES {
            // h is within the growth limit already: the series alone can shorten it
            let h2 = m.series_step(&e, h)?;
            if h2 >= h * (1.0 - RESTORE_AGREEMENT) {
                break;
            }
            h = h2;
            if held {
                break;
            }
            e = m.expand(&start.planned_over(h), &roles(&q, h))?;
        }
        let mut step = m.take(e, h)?;
        if (theta9_to - step.end[J9]).abs() < PHASE_BOUNDARY {
            m.land(&mut step, J9, theta9_to);
        }
        out.push(ExecStep {
            segment: Segment::Avoid,
            step,
            theta9_rate: w,
        });
        Ok(ControlFlow::Continue(()))
    });
    *q = *m.posture();
    match ended? {
        Some(()) => Ok(()),
        None => Err(m.exhausted(crate::error::Move::Maneuver)),
    }
}

/// On the actual path (θ7 = 0) joints 6 and 8 share one axis line, so the combined θ6 and θ8
/// can trade any angle without moving the robot (θ6W = θ6 + σθ8 stays, σ the loop's
/// [`ClosedLoop::roll_sign`]: joint 8 takes −σφ where joint 6 takes φ). This turns the virtual
/// wrist so that joint 7 is again normal to joints 5 and 6, `ω7 ∥ ω6 × ω5` as at the reference
/// posture (Section 3: joints 5, 7, 8 "nearly separated by 90°"), before the maneuver lets θ7
/// grow. Along the actual path θ6 follows joint 4 round; without this, joint 7 could start the
/// maneuver near joint 5 and leave the passive set 1, 2, 3, 5, 7, 8 singular.
pub fn align_virtual_wrist(lp: &ClosedLoop, q: &LoopPosture) -> LoopPosture {
    let s = lp.joint_screws(q);
    let (w5, a6, w7) = (s[J5].w, s[J6].w, s[J7].w);
    let w6 = s[J8].w;
    let target = w6.cross(&w5);
    // joints 5 and 6 parallel to rounding: joint 7's direction target is undefined
    if target.norm() < PARALLEL_SINE {
        return *q;
    }
    let target = target.normalize();
    // rotating the combined joint 6 by φ turns ω7 about joint 6's own axis by φ
    let phi = w7.cross(&target).dot(&a6).atan2(w7.dot(&target));
    let mut out = *q;
    out[J6] += phi;
    out[J8] -= lp.roll_sign() * phi;
    out
}

/// The actual path from `from` to θ9 = `to` (rad, loop sign), joint 9 driving.
fn actual_steps(
    f: &Follower,
    from: &LoopPosture,
    to: f64,
    segment: Segment,
) -> Result<Vec<ExecStep>, SeriesError> {
    let w = (to - from[J9]).signum();
    let steps = f.move_joint_to(from, &Roles::with_passive(&ROBOT), J9, to)?;
    Ok(steps
        .into_iter()
        .map(|step| ExecStep {
            segment,
            step,
            theta9_rate: w,
        })
        .collect())
}

fn worst(a: ClosureError, b: ClosureError) -> ClosureError {
    ClosureError {
        position_m: a.position_m.max(b.position_m),
        angle_rad: a.angle_rad.max(b.angle_rad),
    }
}

/// The executed maneuver alone, Start to End (Section 3.5).
#[derive(Clone, Debug)]
pub struct Maneuver {
    /// Its steps, in execution order.
    pub steps: Vec<ExecStep>,
    /// The posture reached at θ9ref.
    pub at_ref: LoopPosture,
    /// The posture reached at the End, placed exactly on the actual path (θ7 = 0).
    pub end: LoopPosture,
    /// |θ7| reached at the End before it was placed on the actual path (rad).
    pub end_deviation_rad: f64,
    /// The largest joint change of that placement (rad).
    pub end_join_rad: f64,
}

/// Executes the planned maneuver from the Start through θ9ref to the End. `f` is the located
/// follower.
pub fn execute_maneuver(f: &Follower, plan: &ManeuverPlan) -> Result<Maneuver, SeriesError> {
    let [before, after] = &plan.halves;
    let theta9_ref = plan.least_max[J9];
    let mut steps = Vec::new();
    // the before half accelerates, then holds the ratio up to θ9ref
    let mut q = align_virtual_wrist(f.lp, &before.actual);
    // a knee within rounding of θ9ref (a half that accelerates all the way) is θ9ref
    let knee = |p: &HalfProfile| {
        let k = p.knee_rad();
        if (k - theta9_ref).abs() < PHASE_BOUNDARY {
            theta9_ref
        } else {
            k
        }
    };
    run_phase(
        f,
        &mut q,
        &before.profile,
        knee(&before.profile),
        true,
        &mut steps,
    )?;
    run_phase(f, &mut q, &before.profile, theta9_ref, false, &mut steps)?;
    let at_ref = q;
    // the after half: the ratio held to its knee, then decelerating to the End
    run_phase(
        f,
        &mut q,
        &after.profile,
        knee(&after.profile),
        false,
        &mut steps,
    )?;
    run_phase(
        f,
        &mut q,
        &after.profile,
        after.actual[J9],
        true,
        &mut steps,
    )?;
    // rejoin the actual path exactly (θ7 = 0)
    let mut end = q;
    end[J7] = 0.0;
    let end = f.correct(&end, &ROBOT)?;
    Ok(Maneuver {
        steps,
        at_ref,
        end,
        end_deviation_rad: q[J7].abs(),
        end_join_rad: (0..9).map(|j| (end[j] - q[j]).abs()).fold(0.0, f64::max),
    })
}

/// Where the crossing begins and ends: θ9 (rad, or m for a line seam; loop sign) of its first
/// and last sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// θ9 where the trajectory begins (on the before side).
    pub first: f64,
    /// θ9 where it ends (on the after side).
    pub last: f64,
}

impl Span {
    /// θ9ref ± `window` (rad), the span of the paper's construction.
    pub fn around(theta9_ref: f64, window: f64) -> Span {
        Span {
            first: theta9_ref + Side::Before.outward_loop() * window,
            last: theta9_ref + Side::After.outward_loop() * window,
        }
    }

    /// The half-width of the smallest window about `theta9_ref` that holds the span (for the
    /// searches of Sections 3.3-3.4, which look outward from θ9ref); `None` when θ9ref is not
    /// strictly inside the span.
    pub fn half_width_about(&self, theta9_ref: f64) -> Option<f64> {
        let before = (self.first - theta9_ref) * Side::Before.outward_loop();
        let after = (self.last - theta9_ref) * Side::After.outward_loop();
        (before > 0.0 && after > 0.0).then(|| before.max(after))
    }

    /// Whether `theta9` lies within the span (inclusive).
    pub fn holds(&self, theta9: f64) -> bool {
        let (lo, hi) = (self.first.min(self.last), self.first.max(self.last));
        (lo..=hi).contains(&theta9)
    }
}

/// The actual path on either side of the maneuver over `span`: before, from the span's first
/// θ9 to the Start (traced outward from the Start, returned in execution order), and after,
/// from the End to the span's last θ9.
pub fn actual_segments(
    f: &Follower,
    plan: &ManeuverPlan,
    end: &LoopPosture,
    span: Span,
) -> Result<(Vec<ExecStep>, Vec<ExecStep>), SeriesError> {
    let Span { first, last } = span;
    let mut pre = actual_steps(f, &plan.halves[0].actual, first, Segment::Before)?;
    pre.reverse();
    Ok((pre, actual_steps(f, end, last, Segment::After)?))
}

/// Executes the planned maneuver and the actual path on either side of it over `span` (for
/// the paper's construction θ9ref ± the window, [`Span::around`]), in execution order. `f` is
/// the located follower.
pub fn execute_crossing(
    f: &Follower,
    plan: &ManeuverPlan,
    span: Span,
) -> Result<Crossing, SeriesError> {
    let m = execute_maneuver(f, plan)?;
    let (pre, post) = actual_segments(f, plan, &m.end, span)?;
    Ok(Crossing::assemble(plan, pre, m, post, f.lp.roll_sign()))
}

impl Crossing {
    /// The crossing from its three parts, with its closure errors and joins measured.
    pub fn assemble(
        plan: &ManeuverPlan,
        pre: Vec<ExecStep>,
        m: Maneuver,
        post: Vec<ExecStep>,
        roll_sign: f64,
    ) -> Crossing {
        let zero = ClosureError {
            position_m: 0.0,
            angle_rad: 0.0,
        };
        let maneuver_closure = m.steps.iter().fold(zero, |a, s| worst(a, s.step.closure));
        let crossing_closure = pre
            .iter()
            .chain(&post)
            .fold(maneuver_closure, |a, s| worst(a, s.step.closure));
        let lm = plan.least_max;
        let phys = |q| crate::kinematics::closed_loop::physical_joints(q, roll_sign);
        let (pa, pl) = (phys(&m.at_ref), phys(&lm));
        let ref_mismatch_rad = (0..6)
            .map(|j| angle_diff(pa[j], pl[j]).abs())
            .chain([(m.at_ref[J7] - lm[J7]).abs()])
            .fold(0.0, f64::max);
        let maneuver_steps = m.steps.len();
        let mut steps = pre;
        steps.extend(m.steps);
        steps.extend(post);
        Crossing {
            traversal: Side::After.outward_loop(),
            steps,
            maneuver_closure,
            crossing_closure,
            ref_mismatch_rad,
            end_deviation_rad: m.end_deviation_rad,
            end_join_rad: m.end_join_rad,
            maneuver_steps,
            roll_sign,
        }
    }
}
