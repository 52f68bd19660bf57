//! Tracing the actual path (θ7 = 0) and adjusted paths over a θ9 interval (Sections 3, 3.4, 4):
//! the curves of the paper's Figs. 4-7, and what the classes (Section 4), the intercepts
//! (Section 3.3) and θ9sing (Section 3.4) are read from.
//!
//! The actual path is followed with joint 9 active while `|C4/C9| ≤ 3`; where joint 4 turns
//! faster, the path parameter switches to joint 4 (joint 9 passive, Section 3.4) and back when
//! `|C4/C9| < 1.5`, so s-curves and turning points (dθ9 → 0) are traced through. A trace ends
//! where θ9 leaves the interval, at either side: leaving by the side it started from is a path
//! reversal.
//!
//! An adjusted path holds `C4/C9` at a constant ratio with θ7 free; joint 6 is guided
//! (Appendix A) so that θ7 is stationary with respect to θ6 (the least deviation for that
//! posture), with joint 6p as the virtual driver where |θ7| is small (Section 3.2).

use crate::engine::follow::{Follower, Step};
use crate::engine::march::{March, GOAL_REACHED, MAX_RESTORE_PASSES, RESTORE_AGREEMENT};
use crate::engine::series::{
    Expansion, Role, Roles, SideCondition, VirtualDisplacement, VirtualDriver,
};
use crate::error::{Move, SeriesError};
use crate::kinematics::closed_loop::{physical_joints, ClosureError, LoopPosture};
use crate::kinematics::joints::{angle_diff, ACTUAL_BY_J4, ACTUAL_BY_J9, ADJUSTED, J4, J6, J7, J9};
use crate::method::locate::actual_path_points;
use crate::method::region::step_fraction_cap;
use std::ops::ControlFlow;

/// Roles of the actual path (θ7 = θ8 = 0 locked) driven by joint 9 at rate `rate`.
pub fn actual_path_by_j9(rate: f64) -> Roles {
    Roles::with_passive(&ACTUAL_BY_J9).set(J9, Role::rate(rate))
}

/// Roles of the actual path driven by joint 4 at rate `rate`, joint 9 passive (Section 3.4).
pub fn actual_path_by_j4(rate: f64) -> Roles {
    Roles::with_passive(&ACTUAL_BY_J4).set(J4, Role::rate(rate))
}

/// Roles of an adjusted path: joint 9 at rate `rate`, joint 4 at `ratio · rate` (C4/C9 in the
/// loop sign), joint 6 guided so that θ7 is stationary with respect to θ6 (restoring over
/// `h_plan`), passive 1, 2, 3, 5, 7, 8; the virtual displacement is driven by joint 6p where
/// |θ7| < [`USE_6P_BELOW`] (Section 3.2).
pub fn adjusted_roles(q: &LoopPosture, rate: f64, ratio: f64, h_plan: f64) -> Roles {
    let mut passive = [false; 9];
    for j in ADJUSTED {
        passive[j] = true;
    }
    let driver = if q[J7].abs() < USE_6P_BELOW {
        VirtualDriver::Joint6p
    } else {
        VirtualDriver::Joint(J6)
    };
    let mut roles = Roles::with_passive(&ADJUSTED)
        .set(J9, Role::rate(rate))
        .set(J4, Role::rate(rate * ratio))
        .set(J6, Role::Guided(0));
    roles.virtuals.push(VirtualDisplacement {
        driver,
        passive,
        target: J7,
        condition: SideCondition::Restore { over: h_plan },
    });
    roles
}

/// Switch the actual path to joint 4 as parameter above this |C4/C9|.
pub(crate) const SWITCH_TO_J4: f64 = 3.0;
/// Switch back to joint 9 below this |C4/C9|.
pub(crate) const SWITCH_TO_J9: f64 = 1.5;
/// Below this |θ7| (rad) the adjusted path's virtual displacement is driven by joint 6p.
pub(crate) const USE_6P_BELOW: f64 = 1e-3;

/// An inflection is a singular feature of Section 3.4 (and counts towards an inflected class)
/// where |C4/C9| peaks above this (dimensionless): joint 4 turning faster than joint 9; the
/// far-field extrema of a gently varying slope stay below it.
pub(crate) const SINGULAR_INFLECTION_RATIO: f64 = 1.0;

/// θ9 within this of an end of a trace's interval is at it (rad, or m on a line seam): a
/// trace driven by joint 4 stops its last step this far outside the interval, and one driven
/// by joint 9 that comes this close has left it; well above the rounding of θ9 (1e-16 at
/// angles of order 1) and below any step the series takes.
pub(crate) const INTERVAL_EDGE: f64 = 1e-12;

/// A joint-9 step within this of its cap, the distance to the interval's end, reaches the end
/// (rad, or m): a few ulps of θ9.
pub(crate) const CAP_REACHED: f64 = 1e-15;

/// The largest turn of joint 4 along an actual-path trace (rad; four turns): beyond it joint 4
/// spins round a singular point without θ9 leaving the interval, and the trace fails
/// ([`crate::error::Move::ActualPathSpinning`]) instead of stepping on.
pub(crate) const MAX_SPIN_RAD: f64 = 4.0 * std::f64::consts::TAU;

/// Samples written per step of an adjusted path (three inside it, then its end), for the
/// `trace` command's curves between step ends.
pub(crate) const ADJUSTED_SAMPLES_PER_STEP: usize = 4;

/// Where an inflection's |C4/C9| is compared with its neighbours, either side of it: this
/// fraction of the step (dimensionless), near enough for the step's series to hold (also a
/// little past its end) and far enough for |C4/C9| to differ from its value at the inflection
/// by more than rounding.
pub(crate) const EVENT_PROBE_FRACTION: f64 = 1e-4;

/// The least step length the inflection probe ([`EVENT_PROBE_FRACTION`]) is taken of (path
/// parameter, rad): keeps the probe away from the root on a step shortened to rounding.
pub(crate) const EVENT_PROBE_MIN_STEP: f64 = 1e-9;

/// Two actual-path postures whose physical joints agree to this (rad), at θ9 within
/// [`SAME_THETA9`], are the same robot posture: far above the closure of the Newton corrector
/// that places them ([`crate::kinematics::closed_loop::CLOSED_AFTER_NEWTON`], 1e-12) and far
/// below the distance between two inverse-kinematic branches (about π in θ4).
pub(crate) const SAME_POSTURE_RAD: f64 = 1e-6;

/// θ9 of two postures within this of each other is the same (rad, or m on a line seam; see
/// [`SAME_POSTURE_RAD`]): both are placed at the same end of an interval, to [`INTERVAL_EDGE`].
pub(crate) const SAME_THETA9: f64 = 1e-9;

/// One sample of a traced path.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// The loop posture (rad, loop sign).
    pub q: LoopPosture,
    /// Rate ratio C4/C9 (dimensionless).
    pub c4_per_c9: f64,
    /// Closure error, computed by forward kinematics at this sample.
    pub closure: ClosureError,
    /// Whether the sample is a step end (otherwise evaluated inside a step).
    pub step_end: bool,
}

/// A singular feature located on the actual path (Section 3.4), by the roots of the series
/// (Appendix B) inside a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// What was found.
    pub kind: EventKind,
    /// The posture there (rad, loop sign).
    pub q: LoopPosture,
    /// C4/C9 there (loop sign; infinite at a turning point).
    pub ratio: f64,
    /// For an inflection: whether |C4/C9| is at a local maximum there (the steepest point, the
    /// C9 minimum of Section 3.4) rather than a minimum.
    pub steepest: bool,
}

impl Event {
    /// Whether this is a singular feature in the sense of Section 3.4: a turning point, or an
    /// inflection where |C4/C9| peaks above 1 (joint 4 turning faster than joint 9; the far-field
    /// extrema of a gently varying slope are not).
    pub fn is_singular_feature(&self) -> bool {
        match self.kind {
            EventKind::Turning => true,
            EventKind::Inflection => self.steepest && self.ratio.abs() > SINGULAR_INFLECTION_RATIO,
        }
    }
}

/// Kinds of [`Event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// `C9 = 0` with joint 4 as parameter: a turning point of θ9 (path reversal, s-curve).
    Turning,
    /// `d²θ9/dθ4² = 0`: an inflection of the path, where |C4/C9| is extremal (a minimum of
    /// |C9| per unit θ4: the spherical-wrist kind of near-singularity, or the inflections of an
    /// inflected reversal, Fig. 7).
    Inflection,
}

/// How a trace ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// θ9 reached the far end of the interval.
    End,
    /// θ9 came back to the side it started from (a path reversal).
    Start,
    /// Stopped at the first located event.
    Event,
}

/// A traced path.
#[derive(Clone, Debug)]
pub struct Trace {
    /// Samples in path order.
    pub samples: Vec<Sample>,
    /// How it ended.
    pub exit: Exit,
    /// Number of series steps.
    pub steps: usize,
    /// Turning points and inflections located along it, in path order.
    pub events: Vec<Event>,
}

impl Trace {
    /// Number of located events of `kind`.
    pub fn count(&self, kind: EventKind) -> usize {
        self.events.iter().filter(|e| e.kind == kind).count()
    }

    /// The signed C4/C9 of largest magnitude over the step ends and events; infinite where the
    /// segment has a turning point (C9 = 0: no finite rate limit follows it). Samples inside a
    /// step add nothing: C4/C9 is extremal inside a step only where d²θ4/dθ9² = 0 (joint 9 the
    /// parameter) or d²θ9/dθ4² = 0 (joint 4), which are the located inflection events.
    pub fn peak_ratio(&self) -> f64 {
        if self.count(EventKind::Turning) > 0 {
            return f64::INFINITY;
        }
        self.samples
            .iter()
            .filter(|s| s.step_end)
            .map(|s| s.c4_per_c9)
            .chain(self.events.iter().map(|e| e.ratio))
            .filter(|r| r.is_finite())
            .fold(0.0_f64, |a, r| if r.abs() > a.abs() { r } else { a })
    }
}

/// The singular features inside a step `h` of expansion `e` from `q0`.
fn step_events(e: &Expansion, q0: &LoopPosture, h: f64, param: Param) -> Vec<Event> {
    let mut buf = [0.0; crate::engine::series::MAX_ORDER + 2];
    let mut found: Vec<(f64, EventKind)> = Vec::new();
    let mut scan = |joint: usize, d: usize, kind: EventKind, found: &mut Vec<(f64, EventKind)>| {
        let n = e.angle_derivative_series(joint, d, &mut buf);
        for t in crate::engine::roots::roots_in(&buf[..n], h) {
            found.push((t, kind));
        }
    };
    match param {
        Param::J4(_) => {
            scan(J9, 1, EventKind::Turning, &mut found);
            scan(J9, 2, EventKind::Inflection, &mut found);
        }
        Param::J9(_) => scan(J4, 2, EventKind::Inflection, &mut found),
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found
        .into_iter()
        .map(|(t, kind)| {
            let r = ratio(e, t);
            // compare |C4/C9| a little either side (the series is valid there)
            let dt = EVENT_PROBE_FRACTION * h.max(EVENT_PROBE_MIN_STEP);
            let steepest = kind == EventKind::Inflection
                && r.abs() >= ratio(e, (t - dt).max(0.0)).abs()
                && r.abs() >= ratio(e, t + dt).abs();
            Event {
                kind,
                q: e.angles_at(q0, t),
                ratio: if kind == EventKind::Turning {
                    f64::INFINITY
                } else {
                    r
                },
                steepest,
            }
        })
        .collect()
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Param {
    J9(f64),
    J4(f64),
}

fn ratio(e: &Expansion, t: f64) -> f64 {
    e.rate(J4, t) / e.rate(J9, t)
}

/// The first `t` in `(0, h]` where `theta9(t)` reaches `lo` or `hi`, if any: the first root
/// of each of the two polynomials `θ9(t) − lo` and `hi − θ9(t)` (Appendix B).
fn first_exit(e: &Expansion, q0: &LoopPosture, h: f64, lo: f64, hi: f64) -> Option<f64> {
    let mut f = [0.0; crate::engine::series::MAX_ORDER + 2];
    let n = e.angle_derivative_series(J9, 0, &mut f);
    let below = {
        f[0] = q0[J9] - lo;
        crate::engine::roots::first_root_in(&f[..n], h)
    };
    let above = {
        let mut g = f;
        g[0] = hi - q0[J9];
        for c in &mut g[1..n] {
            *c = -*c;
        }
        crate::engine::roots::first_root_in(&g[..n], h)
    };
    match (below, above) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// `sub` samples of `step`: `sub − 1` inside it, then its end, whose closure error the step
/// has already measured ([`Step::closure`], the same forward kinematics at the same posture).
fn push_samples(f: &Follower, out: &mut Vec<Sample>, step: &Step, sub: usize) {
    for i in 1..sub {
        let t = step.h * i as f64 / sub as f64;
        let q = step.expansion.angles_at(&step.start, t);
        out.push(Sample {
            q,
            c4_per_c9: ratio(&step.expansion, t),
            closure: f.lp.closure_error(&q),
            step_end: false,
        });
    }
    out.push(Sample {
        q: step.end,
        c4_per_c9: ratio(&step.expansion, step.h),
        closure: step.closure,
        step_end: true,
    });
}

/// Traces the actual path from `start` (on it, θ7 = 0) towards `theta9_end` (rad, loop
/// sign), writing `sub` samples per step.
pub fn trace_actual(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
    sub: usize,
) -> Result<Trace, SeriesError> {
    trace_actual_with(f, start, theta9_end, sub, false)
}

/// As [`trace_actual`], stopping after the step where the first singular feature
/// (`Event::is_singular_feature`) is located (Section 3.4: θ9sing).
pub fn trace_actual_to_event(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
) -> Result<Trace, SeriesError> {
    trace_actual_with(f, start, theta9_end, 1, true)
}

/// The θ9 interval of a trace (rad or m, loop sign): from the start towards the end, in
/// direction `dir` (±1).
#[derive(Clone, Copy, Debug)]
struct Interval {
    dir: f64,
    lo: f64,
    hi: f64,
}

impl Interval {
    fn new(start: f64, end: f64) -> Interval {
        let dir = (end - start).signum();
        let (lo, hi) = if dir > 0.0 {
            (start, end)
        } else {
            (end, start)
        };
        Interval { dir, lo, hi }
    }
}

fn trace_actual_with(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
    sub: usize,
    stop_at_event: bool,
) -> Result<Trace, SeriesError> {
    let span = Interval::new(start[J9], theta9_end);
    let mut samples = vec![Sample {
        q: *start,
        c4_per_c9: f64::NAN,
        closure: f.lp.closure_error(start),
        step_end: true,
    }];
    let mut param = Param::J9(span.dir);
    let mut events = Vec::new();
    let mut m = March::trace(f, start);
    let exit = m.run(|m| {
        let e = actual_expansion(m, &mut param)?;
        if samples.len() == 1 {
            samples[0].c4_per_c9 = e.c[J4][0] / e.c[J9][0];
        }
        let (step, done) = actual_step(m, e, param, &span)?;
        events.extend(step_events(&step.expansion, &step.start, step.h, param));
        push_samples(f, &mut samples, &step, sub.max(1));
        trace_exit(m, &span, start[J4], &events, stop_at_event, done)
    })?;
    match exit {
        Some(exit) => Ok(Trace {
            samples,
            exit,
            steps: m.steps(),
            events,
        }),
        None => Err(m.exhausted(Move::ActualPath)),
    }
}

/// The expansion of the actual path's next step, with the path parameter of Section 3.4:
/// joint 9, switched to joint 4 (joint 9 passive) where |C4/C9| exceeds [`SWITCH_TO_J4`], and
/// back below [`SWITCH_TO_J9`]. The parameter switches at most once per step: right at a true
/// singularity the two parameterisations can disagree on the ratio, which would otherwise
/// ping-pong.
fn actual_expansion(m: &March, param: &mut Param) -> Result<Expansion, SeriesError> {
    let roles = |p: Param| match p {
        Param::J9(s) => actual_path_by_j9(s),
        Param::J4(s) => actual_path_by_j4(s),
    };
    let st = m.start();
    let e = m.expand(&st, &roles(*param))?;
    let r = e.c[J4][0] / e.c[J9][0];
    let switched = match *param {
        Param::J9(_) if r.abs() > SWITCH_TO_J4 => Param::J4(e.c[J4][0].signum()),
        Param::J4(_) if r.abs() < SWITCH_TO_J9 => Param::J9(e.c[J9][0].signum()),
        _ => return Ok(e),
    };
    *param = switched;
    m.expand(&m.start(), &roles(switched))
}

/// Takes the actual path's step along `e`: at most to the interval's end (joint 9 driving) and
/// Section 3.4's fraction of the distance to the located singular point
/// ([`step_fraction_cap`]); with joint 4 driving, up to the first θ9 outside the interval
/// (Appendix B's root of the series, [`first_exit`]). Returns the step and whether it ends the
/// trace (it reached the interval's end, unless the closure check shortened it).
fn actual_step(
    m: &mut March,
    e: Expansion,
    param: Param,
    span: &Interval,
) -> Result<(Step, bool), SeriesError> {
    let q = *m.posture();
    let mut cap = f64::INFINITY;
    if let Param::J9(s) = param {
        cap = if s > 0.0 {
            span.hi - q[J9]
        } else {
            q[J9] - span.lo
        };
    }
    // Section 3.4: steps limited to a fraction of the distance to the located singular point
    let mut fraction = f64::INFINITY;
    if let Some(point) = m.follower().settings.singular_point {
        fraction = step_fraction_cap(&point, &q, matches!(param, Param::J4(_)));
    }
    let mut h = m.series_step(&e, cap.min(fraction))?;
    let mut done = false;
    if let Param::J4(_) = param {
        if let Some(t) = first_exit(&e, &q, h, span.lo - INTERVAL_EDGE, span.hi + INTERVAL_EDGE) {
            h = t;
            done = true;
        }
    } else if (h - cap).abs() <= CAP_REACHED || cap <= CAP_REACHED {
        done = true;
    }
    let step = m.take(e, h)?;
    if step.h < h {
        done = false;
    }
    Ok((step, done))
}

/// How the actual-path trace goes on after a step: it stops at the first singular feature
/// (`stop_at_event`), fails where joint 4 spins ([`MAX_SPIN_RAD`] from `theta4_start`), and
/// ends where the step was its last (`done`) or θ9 has left the interval: at its end, or at
/// its start after a path reversal.
fn trace_exit(
    m: &March,
    span: &Interval,
    theta4_start: f64,
    events: &[Event],
    stop_at_event: bool,
    done: bool,
) -> Result<ControlFlow<Exit>, SeriesError> {
    let q = m.posture();
    if stop_at_event && events.iter().any(Event::is_singular_feature) {
        return Ok(ControlFlow::Break(Exit::Event));
    }
    if (q[J4] - theta4_start).abs() > MAX_SPIN_RAD {
        return Err(SeriesError::TooManySteps {
            what: Move::ActualPathSpinning,
            steps: m.steps(),
            theta9: m.follower().theta9_at(q[J9]),
        });
    }
    let out_hi = q[J9] >= span.hi - INTERVAL_EDGE;
    let out_lo = q[J9] <= span.lo + INTERVAL_EDGE;
    if done || (m.steps() > 1 && (out_hi || out_lo)) {
        let at_end = if span.dir > 0.0 { out_hi } else { out_lo };
        return Ok(ControlFlow::Break(if at_end {
            Exit::End
        } else {
            Exit::Start
        }));
    }
    Ok(ControlFlow::Continue(()))
}

/// Follows an adjusted path with constant `ratio` = C4/C9 from `start` to `theta9_end`
/// (rad, loop sign).
pub fn trace_adjusted(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
    ratio: f64,
) -> Result<Trace, SeriesError> {
    let mut samples = vec![Sample {
        q: *start,
        c4_per_c9: ratio,
        closure: f.lp.closure_error(start),
        step_end: true,
    }];
    let mut m = March::trace(f, start);
    let ended = m.run(|m| {
        let q = *m.posture();
        let remaining = theta9_end - q[J9];
        if remaining.abs() < GOAL_REACHED {
            return Ok(ControlFlow::Break(()));
        }
        // size the step with the restoring length planned, then restore over exactly the
        // step taken, so that the side condition is met at every step end
        let rate = remaining.signum();
        let st = m.start();
        let e = m.expand(&st, &adjusted_roles(&q, rate, ratio, m.h_plan()))?;
        let mut h = m.series_step(&e, remaining.abs())?;
        // a shorter restoring length makes the series larger, which may shorten the step
        // again: repeat until the step the series allows is the restoring length
        let mut e = e;
        for _ in 0..MAX_RESTORE_PASSES {
            let st = st.planned_over(h);
            e = m.expand(&st, &adjusted_roles(&q, rate, ratio, h))?;
            let h2 = f.allowed_step(&e, h);
            if h2 >= h * (1.0 - RESTORE_AGREEMENT) {
                break;
            }
            h = h2;
        }
        let step = m.take(e, h)?;
        push_samples(f, &mut samples, &step, ADJUSTED_SAMPLES_PER_STEP);
        Ok(ControlFlow::Continue(()))
    })?;
    match ended {
        Some(()) => Ok(Trace {
            samples,
            exit: Exit::End,
            steps: m.steps(),
            events: Vec::new(),
        }),
        None => Err(m.exhausted(Move::AdjustedPath)),
    }
}

/// Whether two actual-path postures are the same robot posture (physical joints, θ4 and θ6
/// modulo a turn) at the same θ9, joint 6 by the loop's `roll_sign`
/// ([`crate::kinematics::closed_loop::physical_theta6`]).
pub fn same_robot_posture(a: &LoopPosture, b: &LoopPosture, roll_sign: f64) -> bool {
    let pa = physical_joints(a, roll_sign);
    let pb = physical_joints(b, roll_sign);
    (0..6).all(|j| angle_diff(pa[j], pb[j]).abs() < SAME_POSTURE_RAD)
        && (a[J9] - b[J9]).abs() < SAME_THETA9
}

/// Traces the actual path between θ9 = `first` and θ9 = `second` (rad, loop sign) on every
/// branch: from each branch point at `first` towards `second`, then from the branch points at
/// `second` that no trace has ended on back towards `first`; `sub` samples per step.
pub fn actual_path_segments(
    f: &Follower,
    first: f64,
    second: f64,
    sub: usize,
) -> Result<Vec<Trace>, SeriesError> {
    let ends = [
        actual_path_points(f, first)?,
        actual_path_points(f, second)?,
    ];
    let mut covered = [vec![false; ends[0].len()], vec![false; ends[1].len()]];
    let mut out = Vec::new();
    for (pass, target) in [(0, second), (1, first)] {
        for i in 0..ends[pass].len() {
            if covered[pass][i] {
                continue;
            }
            let s = ends[pass][i];
            let tr = trace_actual(f, &s, target, sub)?;
            let end = tr.samples.last().map_or(s, |x| x.q);
            // the trace ended at one of the two ends: mark the branch point it ended on
            let at = usize::from((end[J9] - first).abs() > (end[J9] - second).abs());
            for (k, p) in ends[at].iter().enumerate() {
                if same_robot_posture(p, &end, f.lp.roll_sign()) {
                    covered[at][k] = true;
                }
            }
            out.push(tr);
        }
    }
    Ok(out)
}
