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
use crate::engine::series::{
    expand, Expansion, Role, Roles, SideCondition, VirtualDisplacement, VirtualDriver,
};
use crate::error::{Move, SeriesError};
use crate::kinematics::closed_loop::{physical_joints, ClosureError, LoopPosture};
use crate::kinematics::joints::{angle_diff, ACTUAL_BY_J4, ACTUAL_BY_J9, ADJUSTED, J4, J6, J7, J9};
use crate::method::locate::actual_path_points;
use crate::method::region::step_fraction_cap;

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
pub const SWITCH_TO_J4: f64 = 3.0;
/// Switch back to joint 9 below this |C4/C9|.
pub const SWITCH_TO_J9: f64 = 1.5;
/// Below this |θ7| (rad) the adjusted path's virtual displacement is driven by joint 6p.
pub const USE_6P_BELOW: f64 = 1e-3;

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
            EventKind::Inflection => self.steepest && self.ratio.abs() > 1.0,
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
            let dt = 1e-4 * h.max(1e-9);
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
/// ([`Event::is_singular_feature`]) is located (Section 3.4: θ9sing).
pub fn trace_actual_to_event(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
) -> Result<Trace, SeriesError> {
    trace_actual_with(f, start, theta9_end, 1, true)
}

fn trace_actual_with(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
    sub: usize,
    stop_at_event: bool,
) -> Result<Trace, SeriesError> {
    let dir = (theta9_end - start[J9]).signum();
    let (lo, hi) = if dir > 0.0 {
        (start[J9], theta9_end)
    } else {
        (theta9_end, start[J9])
    };
    let tiny = 1e-12;
    let mut q = *start;
    let mut samples = vec![Sample {
        q,
        c4_per_c9: f64::NAN,
        closure: f.lp.closure_error(&q),
        step_end: true,
    }];
    let mut param = Param::J9(dir);
    let mut switched = false;
    let mut events = Vec::new();
    let mut h_plan = 0.01;
    let mut steps = 0;
    let theta4_start = q[J4];
    while steps < f.settings.max_steps {
        let roles = match param {
            Param::J9(s) => actual_path_by_j9(s),
            Param::J4(s) => actual_path_by_j4(s),
        };
        let st = f.step_start(&q, h_plan);
        let e = crate::engine::series::expand(&st, &roles, f.settings.order)?;
        let r = e.c[J4][0] / e.c[J9][0];
        if samples.len() == 1 {
            samples[0].c4_per_c9 = r;
        }
        // switch the path parameter at most once per step: right at a true singularity the
        // two parameterisations can disagree on the ratio, which would otherwise ping-pong
        if !switched {
            match param {
                Param::J9(_) if r.abs() > SWITCH_TO_J4 => {
                    param = Param::J4(e.c[J4][0].signum());
                    switched = true;
                    continue;
                }
                Param::J4(_) if r.abs() < SWITCH_TO_J9 => {
                    param = Param::J9(e.c[J9][0].signum());
                    switched = true;
                    continue;
                }
                _ => {}
            }
        }
        switched = false;
        let mut cap = f64::INFINITY;
        if let Param::J9(s) = param {
            cap = if s > 0.0 { hi - q[J9] } else { q[J9] - lo };
        }
        // Section 3.4: steps limited to a fraction of the distance to the located singular point
        let mut fraction = f64::INFINITY;
        if let Some(point) = f.settings.singular_point {
            fraction = step_fraction_cap(&point, &q, matches!(param, Param::J4(_)));
        }
        let cap_fraction = cap.min(fraction);
        let mut h = f.series_step(&e, cap_fraction.min(2.0 * h_plan), &q)?;
        let mut done = false;
        if let Param::J4(_) = param {
            if let Some(t) = first_exit(&e, &q, h, lo - tiny, hi + tiny) {
                h = t;
                done = true;
            }
        } else if (h - cap).abs() <= 1e-15 || cap <= 1e-15 {
            done = true;
        }
        let h_try = h;
        let step = f.finish_step(&q, e, &mut h)?;
        if step.h < h_try {
            done = false;
        }
        events.extend(step_events(&step.expansion, &step.start, step.h, param));
        h_plan = step.h.max(1e-9);
        steps += 1;
        push_samples(f, &mut samples, &step, sub.max(1));
        q = step.end;
        if stop_at_event && events.iter().any(Event::is_singular_feature) {
            return Ok(Trace {
                samples,
                exit: Exit::Event,
                steps,
                events,
            });
        }
        if (q[J4] - theta4_start).abs() > 4.0 * std::f64::consts::TAU {
            return Err(SeriesError::TooManySteps {
                what: Move::ActualPathSpinning,
                steps,
                theta9: f.theta9_at(q[J9]),
            });
        }
        let out_hi = q[J9] >= hi - tiny;
        let out_lo = q[J9] <= lo + tiny;
        if done || (steps > 1 && (out_hi || out_lo)) {
            let at_end = if dir > 0.0 { out_hi } else { out_lo };
            return Ok(Trace {
                samples,
                exit: if at_end { Exit::End } else { Exit::Start },
                steps,
                events,
            });
        }
    }
    Err(SeriesError::TooManySteps {
        what: Move::ActualPath,
        steps,
        theta9: f.theta9_at(q[J9]),
    })
}

/// Follows an adjusted path with constant `ratio` = C4/C9 from `start` to `theta9_end`
/// (rad, loop sign).
pub fn trace_adjusted(
    f: &Follower,
    start: &LoopPosture,
    theta9_end: f64,
    ratio: f64,
) -> Result<Trace, SeriesError> {
    let mut q = *start;
    let mut samples = vec![Sample {
        q,
        c4_per_c9: ratio,
        closure: f.lp.closure_error(&q),
        step_end: true,
    }];
    let mut h_plan = 0.01;
    let mut steps = 0;
    while steps < f.settings.max_steps {
        let remaining = theta9_end - q[J9];
        if remaining.abs() < 1e-14 {
            return Ok(Trace {
                samples,
                exit: Exit::End,
                steps,
                events: Vec::new(),
            });
        }
        // size the step with the restoring length planned, then restore over exactly the
        // step taken, so that the side condition is met at every step end
        let rate = remaining.signum();
        let cap = remaining.abs().min(2.0 * h_plan);
        let st = f.step_start(&q, h_plan);
        let e = expand(
            &st,
            &adjusted_roles(&q, rate, ratio, h_plan),
            f.settings.order,
        )?;
        let mut h = f.series_step(&e, cap, &q)?;
        // a shorter restoring length makes the series larger, which may shorten the step
        // again: repeat until the step the series allows is the restoring length
        let mut e = e;
        for _ in 0..8 {
            let st = st.planned_over(h);
            e = expand(&st, &adjusted_roles(&q, rate, ratio, h), f.settings.order)?;
            let h2 = f.allowed_step(&e, h);
            if h2 >= h * (1.0 - 1e-12) {
                break;
            }
            h = h2;
        }
        let step = f.finish_step(&q, e, &mut h)?;
        h_plan = step.h.max(1e-9);
        steps += 1;
        push_samples(f, &mut samples, &step, 4);
        q = step.end;
    }
    Err(SeriesError::TooManySteps {
        what: Move::AdjustedPath,
        steps,
        theta9: f.theta9_at(q[J9]),
    })
}

/// Whether two actual-path postures are the same robot posture (physical joints, θ4 and θ6
/// modulo a turn) at the same θ9, joint 6 by the loop's `roll_sign`
/// ([`crate::kinematics::closed_loop::physical_theta6`]).
pub fn same_robot_posture(a: &LoopPosture, b: &LoopPosture, roll_sign: f64) -> bool {
    let pa = physical_joints(a, roll_sign);
    let pb = physical_joints(b, roll_sign);
    (0..6).all(|j| angle_diff(pa[j], pb[j]).abs() < 1e-6) && (a[J9] - b[J9]).abs() < 1e-9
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
