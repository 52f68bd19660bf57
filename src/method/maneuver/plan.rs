//! Planning the avoidance maneuver: the start point (Section 3.4.1), the adjustment of the start
//! and end points to the rate and acceleration limits (Section 3.4.2, Eqs. (1)-(2), Appendix B)
//! and the matching of the before and after halves (Section 3.4.3).
//!
//! **Sides.** "Before" is the half the traversal meets first, at smaller θ9 in the paper's sign,
//! which is the loop's (DESIGN 3.4, [`crate::kinematics::joints::PAPER_SIGN`]): its outward direction is
//! [`Side::outward_loop`], `−1`.
//!
//! **Start point (3.4.1).** On each side, the intercept of Section 3.3 (an adjusted path from the
//! least-maximum point at a limited C4/C9 down to θ7 = 0) puts the plan on the segment of the
//! actual path that the traversal arrives on (before) or leaves by (after); from there the actual
//! path is followed towards the singularity to its first turning point or steep inflection,
//! θ9sing (Section 3.4). The half's actual-path point starts at whichever of θ9ref and θ9sing is
//! met first, less 0.5° (the paper's "min(θ9ref, θ9sing) − 0.5°", mirrored after). For a
//! least-maximum deviation below 0.001° the intercepts are skipped: θ9sing = θ9ref, and the point
//! is reached as in Section 3.1 (joint 9 turned with joint 4 locked, then joint 7 brought to
//! zero).
//!
//! **Limits (3.4.2).** At an actual-path point the profile of [`super::profile`] gives the
//! acceleration that meets the peak ratio without moving θ9 (Eq. (2)). If it exceeds the
//! acceleration limit, or the peak cannot carry joint 4 to θ4ref, the point moves along the
//! actual path, only away from the singularity, to the first place where both hold: within a
//! step, the first root of `F(τ) = (V − ρ)² − 2 A (V Δ − D4)` (the acceleration limit `A` met
//! exactly) is found on the step's series by the lower-bound iteration of Appendix B
//! ([`crate::engine::roots::first_root_in`]).
//!
//! **Matching (3.4.3).** Both halves meet at θ9ref with one ratio, the peak `V`. It starts at the
//! rate limit (after the halving rule, signed like the joint-4 travel the maneuver makes) and is
//! lowered to a half's natural peak whenever that half cannot reach it even accelerating all the
//! way; both halves are then planned again at the lowered peak, which makes the other half's
//! acceleration the adjusted one ("neither rate limit is active"). The paper's "if after reduces
//! the rate limit further, before is repeated" is this loop. The peak used is the case's *Limit*.

use super::profile::{HalfProfile, ProfileShortfall};
use crate::engine::follow::{FollowSettings, Follower, SingularPoint};
use crate::engine::march::March;
use crate::engine::series::{expand, Roles, MAX_ORDER};
use crate::error::SeriesError;
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::Theta9Display;
use crate::kinematics::joints::{angle_diff, ADJUSTED, J4, J7, J9, ROBOT};
use crate::method::least_max::LeastMax;
use crate::method::limits::halving_limit;
use crate::method::region::Side;
use crate::method::singular::{side_singularity_traced, SideSingularity};
use crate::method::trace::{actual_path_by_j9, EventKind};
use std::ops::ControlFlow;

/// Below this least-maximum deviation (rad; 0.001°) the start points are found without
/// intercepts (Section 3.4.1).
pub(crate) const SMALL_DEVIATION_RAD: f64 = 0.001 * std::f64::consts::PI / 180.0;
/// The separation of the initial start point from min(θ9ref, θ9sing) (rad; 0.5°, Section 3.4.1).
pub(crate) const START_SEPARATION_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Relative slack on the acceleration limit for a point placed exactly on it (its Newton
/// correction onto the actual path moves it by rounding).
pub(crate) const LIMIT_SLACK: f64 = 1e-9;
/// Most rounds of the before/after matching (Section 3.4.3); each lowers the peak.
pub(crate) const MAX_MATCHING_PASSES: usize = 16;
/// The matched peak is the rate limit (the plan's `limit_active`) when within this of it,
/// relative (dimensionless): the rounding of a peak clipped to the limit.
pub(crate) const LIMIT_ACTIVE_REL: f64 = 1e-12;
/// The nudges tried past the root of `F(τ)` that `first_feasible` finds by Appendix B's
/// lower-bound iteration, in turn until the point is usable (relative to max(1, h), h the
/// step): the root meets the acceleration limit exactly, and the least nudge past it makes it
/// hold. The values are empirical.
const ROOT_NUDGES: [f64; 4] = [0.0, 1e-14, 1e-12, 1e-10];
/// Most halvings of `first_feasible`'s bisection: about 50 bring the bracket to
/// [`FEASIBLE_BISECTION_REL`] of the step, so the cap does not end it on finite input; the
/// value is empirical.
const FEASIBLE_BISECTIONS: usize = 100;
/// `first_feasible`'s bisection stops at a bracket this small relative to the step h
/// (dimensionless): a few ulps of the step parameter.
const FEASIBLE_BISECTION_REL: f64 = 1e-15;

/// The limits of the maneuver, in the paper's normalised form (Section 4): at a traversal rate
/// C9 = 1 rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ManeuverLimits {
    /// Limit of |C4/C9| (dimensionless), before the halving rule.
    pub rate_ratio: f64,
    /// Limit of the joint-4 acceleration at C9 = 1 rad/s (rad/s²); at a traversal rate C9 the
    /// joint's acceleration is C9² times the normalised value.
    pub acceleration_rad_s2: f64,
}

/// Why a maneuver could not be planned.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// Path following failed.
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// No adjusted path from the least-maximum point reached a usable actual-path segment.
    #[error(
        "no intercept of the actual path {side} the singularity within ±{window} of \
         θ9ref (C4/C9 tried from ±6 down to ±0.1, Section 4.1)"
    )]
    NoIntercept {
        /// `before` or `after`.
        side: &'static str,
        /// The window searched (deg, or mm on a line seam).
        window: Theta9Display,
    },
    /// No actual-path point within the window meets the limits.
    #[error(
        "no start {side} the singularity meets |C4/C9| ≤ {peak:.4} and joint-4 acceleration ≤ \
         {acceleration:.4e} rad/s² within {travel} of θ9 (Section 3.4.2)"
    )]
    NoFeasibleStart {
        /// `before` or `after`.
        side: &'static str,
        /// The peak ratio asked for.
        peak: f64,
        /// The acceleration limit (rad/s² at C9 = 1 rad/s).
        acceleration: f64,
        /// How far the point was moved (deg, or mm on a line seam).
        travel: Theta9Display,
    },
    /// The halves share no peak ratio (Section 3.4.3).
    #[error(
        "the before and after halves share no peak C4/C9 within ±{limit:.4} after {passes} \
         passes: before reaches from {before_mean:.4} to {before_natural:.4}, after from \
         {after_mean:.4} to {after_natural:.4} (loop sign of θ9)"
    )]
    NotMatched {
        /// Passes made.
        passes: usize,
        /// The rate limit.
        limit: f64,
        /// The before half's mean slope D4/Δ (excluded end).
        before_mean: f64,
        /// Its natural peak.
        before_natural: f64,
        /// The after half's mean slope.
        after_mean: f64,
        /// Its natural peak.
        after_natural: f64,
    },
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Before => "before",
        Side::After => "after",
    }
}

/// One side as located (Section 3.4.1), before the limits are applied.
#[derive(Clone, Copy, Debug)]
pub struct SideStart {
    /// Which side.
    pub side: Side,
    /// The intercept and the singular feature found from it (`None` at a small deviation).
    pub intercept: Option<SideSingularity>,
    /// θ9sing (rad, loop sign): the first turning point or steep inflection from the intercept
    /// towards the singularity; θ9ref at a small deviation or when none was found.
    pub theta9_sing_rad: f64,
    /// |C4/C9| at θ9sing on the actual path (infinite at a turning point or a small deviation).
    pub actual_peak: f64,
    /// The actual-path point at min(θ9ref, θ9sing) − 0.5° (mirrored after).
    pub initial: LoopPosture,
}

/// One half of the planned maneuver.
#[derive(Clone, Copy, Debug)]
pub struct HalfPlan {
    /// Where it was located.
    pub start: SideStart,
    /// The actual-path point where the half leaves (before) or rejoins (after) the actual path.
    pub actual: LoopPosture,
    /// The joint-4 profile between that point and the least-maximum point.
    pub profile: HalfProfile,
    /// How far the point was moved away from the singularity to meet the limits (rad of θ9).
    pub moved_rad: f64,
}

/// The planned maneuver of one case.
#[derive(Clone, Copy, Debug)]
pub struct ManeuverPlan {
    /// The least-maximum point (rad, loop sign).
    pub least_max: LoopPosture,
    /// The before half (Start → θ9ref) and the after half (θ9ref → End).
    pub halves: [HalfPlan; 2],
    /// The |C4/C9| limit after the halving rule.
    pub rate_limit: f64,
    /// The peak |C4/C9| of the actual path the rule was applied to (infinite where a side has a
    /// turning point or the deviation is small).
    pub actual_peak: f64,
    /// Whether the peak is the rate limit (false: the halves' matched natural peak).
    pub limit_active: bool,
    /// Matching passes made.
    pub passes: usize,
}

impl ManeuverPlan {
    /// The peak ratio V at θ9ref (signed C4/C9, loop sign of θ9).
    pub fn peak_ratio(&self) -> f64 {
        self.halves[0].profile.peak_ratio
    }
    /// The difference of the halves' peak ratios at θ9ref (zero but where
    /// [`NEGLIGIBLE_PEAK_GAP`] applies).
    pub fn peak_mismatch(&self) -> f64 {
        self.halves[1].profile.peak_ratio - self.halves[0].profile.peak_ratio
    }
    /// θ9 of the Start (rad, loop sign).
    pub fn start_theta9_rad(&self) -> f64 {
        self.halves[0].actual[J9]
    }
    /// θ9 of the End (rad, loop sign).
    pub fn end_theta9_rad(&self) -> f64 {
        self.halves[1].actual[J9]
    }
}

/// The actual path's C4/C9 at `q` (loop sign), from the first series coefficients.
pub(crate) fn actual_ratio(f: &Follower, q: &LoopPosture) -> Result<f64, SeriesError> {
    let e = expand(
        &f.step_start(q, 0.0),
        &actual_path_by_j9(1.0),
        f.settings.order,
    )?;
    Ok(e.c[J4][0] / e.c[J9][0])
}

/// Section 3.4.1 for one side.
pub(crate) fn locate_side(
    f: &Follower,
    lm: &LeastMax,
    side: Side,
    window: f64,
) -> Result<SideStart, PlanError> {
    let out = side.outward_loop();
    let theta9_ref = lm.q[J9];
    if lm.q[J7].abs() < SMALL_DEVIATION_RAD {
        // Section 3.4.1's alternative: from θ9ref, as in Section 3.1
        let target = theta9_ref + out * START_SEPARATION_RAD;
        let adjusted = Roles::with_passive(&ADJUSTED);
        let q1 = last(&lm.q, f.move_joint_to(&lm.q, &adjusted, J9, target)?);
        let q2 = last(
            &q1,
            f.move_joint_to(&q1, &Roles::with_passive(&ROBOT), J7, 0.0)?,
        );
        let initial = f.correct(&q2, &ROBOT)?;
        return Ok(SideStart {
            side,
            intercept: None,
            theta9_sing_rad: theta9_ref,
            actual_peak: f64::INFINITY,
            initial,
        });
    }
    let (s, traced) =
        side_singularity_traced(f, &lm.q, side, window)?.ok_or(PlanError::NoIntercept {
            side: side_name(side),
            window: Theta9Display::new(f.lp.joint9_prismatic(), window),
        })?;
    let (sing, peak) = match s.event {
        Some(e) if e.kind == EventKind::Turning => (e.q[J9], f64::INFINITY),
        Some(e) => (e.q[J9], e.ratio.abs()),
        None => (theta9_ref, f64::INFINITY),
    };
    // whichever of θ9ref and θ9sing the traversal meets first, then 0.5° further out
    let edge = if out * (sing - theta9_ref) > 0.0 {
        sing
    } else {
        theta9_ref
    };
    let target = edge + out * START_SEPARATION_RAD;
    let near = with_singular_point(f, edge, lm.q[J4]);
    // the trace from the intercept has already followed the actual path past the start point
    // (θ9 monotone up to its first turning point): the move starts from its last step end
    // short of the target instead of from the intercept, and lands, after the Newton
    // correction, on the same point of the same branch
    let from = closest_short_of(&traced, s.intercept, target);
    let steps = near.move_joint_to(&from, &Roles::with_passive(&ROBOT), J9, target)?;
    let initial = near.correct(&last(&from, steps), &ROBOT)?;
    Ok(SideStart {
        side,
        intercept: Some(s),
        theta9_sing_rad: sing,
        actual_peak: peak,
        initial,
    })
}

/// Of the postures `path` (θ9 monotone, starting at `first`), the last one that has not passed
/// θ9 = `target` (rad, loop sign) coming from `first`; `first` itself when the path starts
/// beyond the target or does not head towards it.
fn closest_short_of(path: &[LoopPosture], first: LoopPosture, target: f64) -> LoopPosture {
    let toward = (target - first[J9]).signum();
    let mut best = first;
    for q in path {
        let ahead = toward * (q[J9] - best[J9]);
        let short = toward * (target - q[J9]);
        if ahead > 0.0 && short >= 0.0 {
            best = *q;
        } else if short < 0.0 {
            break;
        }
    }
    best
}

/// A follower whose actual-path steps are limited to 0.3 of the distance to θ9 = `edge`
/// (Section 3.4.1: "±0.3 (min(θ9ref, θ9sing) − θ9)").
fn with_singular_point<'a>(f: &Follower<'a>, edge: f64, theta4_ref: f64) -> Follower<'a> {
    Follower {
        lp: f.lp,
        settings: FollowSettings {
            singular_point: Some(SingularPoint {
                theta9_loop_rad: edge,
                theta4_rad: theta4_ref,
            }),
            ..f.settings
        },
    }
}

fn last(q: &LoopPosture, steps: Vec<crate::engine::follow::Step>) -> LoopPosture {
    steps.last().map_or(*q, |s| s.end)
}

/// The peaks one half can meet at θ9ref from an actual-path point (Sections 3.4.2-3.4.3).
///
/// With `m = D4/Δ` the mean slope and `n = 2 D4/Δ − ρa` the natural peak, the profile at peak
/// `V` exists for `V` between `m` (excluded) and `n` (accelerating all the way), and its
/// acceleration `k(V) = (V − ρa)² / (2 Δ (V − m))` falls monotonically from infinity at `m` to
/// its least, `(n − ρa)/Δ`, at `n`. So the usable peaks, within the rate limit `L` and the
/// acceleration limit `A`, form one interval `[lo, hi]` ordered from `m` towards `n`: `hi` is `n`
/// clipped to `±L`, `lo` the root of `|k(V)| = A` between `m` and `hi`; none where `|k(hi)| > A`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PeakRange {
    /// The mean slope `D4/Δ`.
    pub mean: f64,
    /// The natural peak `2 D4/Δ − ρa`.
    pub natural: f64,
    /// The usable peaks `(lo, hi)`, `lo` nearer the mean slope; `None` if there are none.
    pub usable: Option<(f64, f64)>,
}

impl PeakRange {
    /// The usable peaks as an interval `(min, max)`.
    fn interval(&self) -> Option<(f64, f64)> {
        self.usable.map(|(lo, hi)| (lo.min(hi), lo.max(hi)))
    }
}

/// [`PeakRange`] at the actual-path point `q` (θ9 loop sign, rad) where the actual path's
/// ratio is `rho`.
pub(crate) fn peak_range_at(
    q: &LoopPosture,
    rho: f64,
    lm: &LeastMax,
    limit: f64,
    amax: f64,
) -> PeakRange {
    let delta = lm.q[J9] - q[J9];
    let d4 = angle_diff(lm.q[J4], q[J4]);
    let mean = d4 / delta;
    let natural = super::profile::natural_peak(delta, d4, rho);
    let dir = (natural - mean).signum();
    let hi = if dir > 0.0 {
        natural.min(limit)
    } else {
        natural.max(-limit)
    };
    let k = |v: f64| (v - rho).powi(2) / (2.0 * delta * (v - mean));
    // the profile runs from ρa to V: the actual path's own ratio there must be within the rate
    // limit too (Eq. (1) takes C_V4 below C_V4max), else the point moves outward
    let usable =
        (rho.abs() <= limit && (hi - mean) * dir > 0.0 && k(hi).abs() <= amax).then(|| {
            // |k(V)| = A: V² − 2 (ρ + A s Δ) V + ρ² + 2 A s Δ m = 0, s = sign(Δ (V − m))
            let s = (delta * (hi - mean)).signum();
            let b = rho + amax * s * delta;
            let disc = (b * b - rho * rho - 2.0 * amax * s * delta * mean).max(0.0);
            let roots = [b - disc.sqrt(), b + disc.sqrt()];
            let lo = roots
                .into_iter()
                .filter(|r| (r - mean) * dir > 0.0)
                .fold(hi, |best, r| {
                    if (r - mean).abs() < (best - mean).abs() {
                        r
                    } else {
                        best
                    }
                });
            (lo, hi)
        });
    PeakRange {
        mean,
        natural,
        usable,
    }
}

fn profile_at(
    f: &Follower,
    q: &LoopPosture,
    lm: &LeastMax,
    v: f64,
) -> Result<Result<HalfProfile, ProfileShortfall>, SeriesError> {
    let rho = actual_ratio(f, q)?;
    Ok(HalfProfile::solve(
        (q[J9], q[J4], rho),
        (lm.q[J9], lm.q[J4]),
        v,
    ))
}

/// [`peak_range_at`] with the actual path's ratio at `q` from its series.
pub(crate) fn peak_range(
    f: &Follower,
    q: &LoopPosture,
    lm: &LeastMax,
    limits: (f64, f64),
) -> Result<PeakRange, SeriesError> {
    Ok(peak_range_at(
        q,
        actual_ratio(f, q)?,
        lm,
        limits.0,
        limits.1,
    ))
}

/// The common peak of two usable intervals: the largest in magnitude, or `None`.
fn common_peak(a: (f64, f64), b: (f64, f64)) -> Option<f64> {
    let (lo, hi) = (a.0.max(b.0), a.1.min(b.1));
    (lo <= hi).then(|| if hi.abs() >= lo.abs() { hi } else { lo })
}

/// A gap between the halves' usable peaks this small (in C4/C9) is a rounding of a
/// zero-deviation case (the path through a true singularity, where both halves are nearly
/// flat): each half then keeps its own peak, and the mismatch at θ9ref is reported.
pub(crate) const NEGLIGIBLE_PEAK_GAP: f64 = 1e-4;

/// Moves along the actual path from `q0` in direction `out` (loop sign of θ9) to the first
/// point where `usable(q, ρ)` holds (ρ the actual path's C4/C9 there), within `max_travel`
/// (rad of θ9). Within the step where it starts to hold, the point is located on the step's
/// series: by the lower-bound root iteration of Appendix B on `F(τ)` when a fixed peak `v` and
/// only the acceleration limit are at stake ([`first_feasible`]), else by bisection.
#[allow(clippy::too_many_arguments)]
fn move_until(
    f: &Follower,
    q0: &LoopPosture,
    out: f64,
    lm: &LeastMax,
    fixed_peak: Option<(f64, f64)>,
    max_travel: f64,
    usable: &dyn Fn(&LoopPosture, f64) -> bool,
) -> Result<Option<LoopPosture>, SeriesError> {
    let roles = actual_path_by_j9(out);
    let mut m = March::trace(f, q0);
    let mut travelled = 0.0;
    let found = m.run(|m| {
        let remaining = max_travel - travelled;
        if remaining <= 0.0 {
            return Ok(ControlFlow::Break(None));
        }
        let step = m.step(&roles, remaining)?;
        let (q, e) = (&step.start, &step.expansion);
        // ρ = C4/C9 with joint 9 at rate `out`
        if usable(&step.end, out * e.rate(J4, step.h)) {
            let tau = first_feasible(e, q, out, lm, fixed_peak, step.h, usable);
            let mut p = e.angles_at(q, tau);
            p[J7] = 0.0;
            return Ok(ControlFlow::Break(Some(f.correct(&p, &ROBOT)?)));
        }
        travelled += step.h;
        Ok(ControlFlow::Continue(()))
    })?;
    Ok(found.flatten())
}

/// The first step parameter in `(0, h]` at which `usable` holds, on the step's series. With a
/// fixed peak `V` and acceleration limit `A` (`fixed_peak`), and the profile's span of the
/// right sign at the step start, it is the first root of
/// `F(τ) = (V − ρ(τ))² − 2 A σ (V Δ(τ) − D4(τ))` (the acceleration limit met exactly), found by
/// the lower-bound iteration of Appendix B; otherwise, or if that root does not make `usable`
/// hold, bisection of `usable` on the series.
fn first_feasible(
    e: &crate::engine::series::Expansion,
    q: &LoopPosture,
    out: f64,
    lm: &LeastMax,
    fixed_peak: Option<(f64, f64)>,
    h: f64,
    usable: &dyn Fn(&LoopPosture, f64) -> bool,
) -> f64 {
    let ok = |tau: f64| usable(&e.angles_at(q, tau), out * e.rate(J4, tau));
    if let Some((v, amax)) = fixed_peak {
        let p = e.order;
        let delta0 = lm.q[J9] - q[J9];
        let g0 = v * delta0 - angle_diff(lm.q[J4], q[J4]);
        let sigma = (delta0 * (v - out * e.c[J4][0])).signum();
        if sigma * g0 > 0.0 {
            // u = V − ρ(τ); F = u² − 2 A σ (g0 − V out τ + Σ C4[k] τ^{k+1}/(k+1))
            let mut u = [0.0; MAX_ORDER + 2];
            for (uk, ck) in u.iter_mut().zip(&e.c[J4][..p]) {
                *uk = -out * ck;
            }
            u[0] += v;
            let mut fc = [0.0; MAX_ORDER + 2];
            for n in 0..=p {
                fc[n] = (0..=n)
                    .filter(|&i| i < p && n - i < p)
                    .map(|i| u[i] * u[n - i])
                    .sum();
            }
            let c = 2.0 * amax * sigma;
            fc[0] -= c * g0;
            fc[1] += c * v * out;
            for (k, ck) in e.c[J4][..p].iter().enumerate() {
                fc[k + 1] -= c * ck / (k + 1) as f64;
            }
            if let Some(t) = crate::engine::roots::first_root_in(&fc[..=p], h) {
                // the root meets the limit exactly; the least nudge past it makes it hold
                for nudge in ROOT_NUDGES {
                    let t1 = (t + nudge * h.max(1.0)).min(h);
                    if ok(t1) {
                        return t1;
                    }
                }
            }
        }
    }
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..FEASIBLE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= FEASIBLE_BISECTION_REL * h {
            break;
        }
    }
    hi
}

/// Plans the maneuver of one case from its least-maximum point (Sections 3.4.1-3.4.3); `f`
/// must know the singular point ([`crate::method::singular::located`]); `window` bounds every
/// search along θ9 (rad).
pub fn plan_maneuver(
    f: &Follower,
    lm: &LeastMax,
    limits: &ManeuverLimits,
    window: f64,
) -> Result<ManeuverPlan, PlanError> {
    // Section 3.4.1: the start point of each half
    let sides = [
        locate_side(f, lm, Side::Before, window)?,
        locate_side(f, lm, Side::After, window)?,
    ];
    let actual_peak = sides[0].actual_peak.max(sides[1].actual_peak);
    let applied = AppliedLimits::new(limits, actual_peak);
    // Section 3.4.2: each half moved to where some peak meets both limits
    let points = meet_limits(f, lm, &sides, &applied, window)?;
    // Section 3.4.3: one peak for both halves
    match_halves(f, lm, &sides, points, &applied, window, actual_peak)
}

/// The limits as the planning applies them (Sections 3.4.2-3.4.3).
#[derive(Clone, Copy, Debug)]
struct AppliedLimits {
    /// |C4/C9| after the halving rule of Section 4.
    rate_limit: f64,
    /// The acceleration limit (rad/s² at C9 = 1 rad/s).
    amax: f64,
    /// The limits a point is checked against, (rate, acceleration): the acceleration just
    /// outside the limit ([`LIMIT_SLACK`]).
    checked: (f64, f64),
    /// The acceleration a point is placed at, just inside the limit.
    amax_placed: f64,
}

impl AppliedLimits {
    fn new(limits: &ManeuverLimits, actual_peak: f64) -> AppliedLimits {
        // the halving rule of Section 4 (the rate limit below the actual path's peak,
        // "otherwise the avoidance maneuver isn't needed"); unchanged for an infinite peak (a
        // turning point)
        let rate_limit = halving_limit(limits.rate_ratio, actual_peak).abs();
        let amax = limits.acceleration_rad_s2;
        // points are placed just inside the acceleration limit and checked just outside it,
        // so that rounding cannot move a placed point out
        AppliedLimits {
            rate_limit,
            amax,
            checked: (rate_limit, amax * (1.0 + LIMIT_SLACK)),
            amax_placed: amax * (1.0 - LIMIT_SLACK),
        }
    }

    /// Whether the actual path's ratio `rho` is within the rate limit, placed just inside it
    /// as for the acceleration.
    fn rate_placed(&self, rho: f64) -> bool {
        rho.abs() <= self.rate_limit * (1.0 - LIMIT_SLACK)
    }
}

/// Section 3.4.2: each half's start point (from Section 3.4.1) moved away from the
/// singularity to its first point where some peak meets both limits.
fn meet_limits(
    f: &Follower,
    lm: &LeastMax,
    sides: &[SideStart; 2],
    applied: &AppliedLimits,
    window: f64,
) -> Result<[LoopPosture; 2], PlanError> {
    let mut points = [sides[0].initial, sides[1].initial];
    for (h, s) in sides.iter().enumerate() {
        if peak_range(f, &points[h], lm, applied.checked)?
            .usable
            .is_none()
        {
            let usable = |q: &LoopPosture, rho: f64| {
                applied.rate_placed(rho)
                    && peak_range_at(q, rho, lm, applied.rate_limit, applied.amax_placed)
                        .usable
                        .is_some()
            };
            points[h] = move_until(
                f,
                &points[h],
                s.side.outward_loop(),
                lm,
                None,
                window,
                &usable,
            )?
            .ok_or(PlanError::NoFeasibleStart {
                side: side_name(s.side),
                peak: applied.rate_limit,
                acceleration: applied.amax,
                travel: Theta9Display::new(f.lp.joint9_prismatic(), window),
            })?;
        }
    }
    Ok(points)
}

/// Section 3.4.3: one peak for both halves, the largest both can use; where their usable
/// peaks do not meet, the half whose peaks lie beyond the other's moves on until it can use
/// the other's best, and the halves are matched again.
fn match_halves(
    f: &Follower,
    lm: &LeastMax,
    sides: &[SideStart; 2],
    mut points: [LoopPosture; 2],
    applied: &AppliedLimits,
    window: f64,
    actual_peak: f64,
) -> Result<ManeuverPlan, PlanError> {
    let mut ranges = [PeakRange {
        mean: 0.0,
        natural: 0.0,
        usable: None,
    }; 2];
    for pass in 1..=MAX_MATCHING_PASSES {
        ranges = [
            peak_range(f, &points[0], lm, applied.checked)?,
            peak_range(f, &points[1], lm, applied.checked)?,
        ];
        let not_matched = |passes| not_matched(passes, applied.rate_limit, &ranges);
        let (Some(ib), Some(ia)) = (ranges[0].interval(), ranges[1].interval()) else {
            return Err(not_matched(pass));
        };
        let peaks = match common_peak(ib, ia) {
            Some(v) => [v, v],
            None => {
                let gap = (ib.0 - ia.1).max(ia.0 - ib.1);
                if gap <= NEGLIGIBLE_PEAK_GAP {
                    [ranges[0].usable, ranges[1].usable].map(|u| u.map_or(0.0, |u| u.1))
                } else {
                    // the half whose interval lies farther from zero moves, aiming at the
                    // other's end nearest to it
                    let (mover, target) = if ib.0.abs().min(ib.1.abs()) > ia.0.abs().min(ia.1.abs())
                    {
                        (0, if ia.1.abs() >= ia.0.abs() { ia.1 } else { ia.0 })
                    } else {
                        (1, if ib.1.abs() >= ib.0.abs() { ib.1 } else { ib.0 })
                    };
                    if ib.0.signum() != ia.0.signum() {
                        return Err(not_matched(pass));
                    }
                    points[mover] = move_to_peak(
                        f,
                        lm,
                        &sides[mover],
                        &points[mover],
                        target,
                        applied,
                        window,
                    )?
                    .ok_or(not_matched(pass))?;
                    continue;
                }
            }
        };
        let Some(halves) = half_plans(f, lm, sides, &points, peaks, applied.amax)? else {
            return Err(not_matched(pass));
        };
        return Ok(ManeuverPlan {
            least_max: lm.q,
            halves,
            rate_limit: applied.rate_limit,
            actual_peak,
            limit_active: (peaks[0].abs() - applied.rate_limit).abs()
                <= LIMIT_ACTIVE_REL * applied.rate_limit,
            passes: pass,
        });
    }
    Err(not_matched(
        MAX_MATCHING_PASSES,
        applied.rate_limit,
        &ranges,
    ))
}

/// [`PlanError::NotMatched`] after `passes` with the halves' peak ranges `ranges`.
fn not_matched(passes: usize, limit: f64, ranges: &[PeakRange; 2]) -> PlanError {
    PlanError::NotMatched {
        passes,
        limit,
        before_mean: ranges[0].mean,
        before_natural: ranges[0].natural,
        after_mean: ranges[1].mean,
        after_natural: ranges[1].natural,
    }
}

/// The half `s` moved on from `q` (Section 3.4.3) until the peak `target` becomes usable, or
/// until its natural peak falls to the target (the usable band can be narrower than a step):
/// the next matching pass takes the peak there. `None` if neither happens within `window`.
fn move_to_peak(
    f: &Follower,
    lm: &LeastMax,
    s: &SideStart,
    q: &LoopPosture,
    target: f64,
    applied: &AppliedLimits,
    window: f64,
) -> Result<Option<LoopPosture>, SeriesError> {
    let usable = |q: &LoopPosture, rho: f64| {
        applied.rate_placed(rho)
            && match HalfProfile::solve((q[J9], q[J4], rho), (lm.q[J9], lm.q[J4]), target) {
                Ok(p) => p.acceleration.abs() <= applied.amax_placed,
                Err(ProfileShortfall::Unreached { .. }) => true,
                Err(ProfileShortfall::TooSlow) => false,
            }
    };
    move_until(
        f,
        q,
        s.side.outward_loop(),
        lm,
        Some((target, applied.amax_placed)),
        window,
        &usable,
    )
}

/// The two halves' profiles at the matched `peaks` from their actual-path `points`; `None` if
/// one has no profile within the acceleration limit `amax` (checked just outside it).
fn half_plans(
    f: &Follower,
    lm: &LeastMax,
    sides: &[SideStart; 2],
    points: &[LoopPosture; 2],
    peaks: [f64; 2],
    amax: f64,
) -> Result<Option<[HalfPlan; 2]>, SeriesError> {
    let mut halves = Vec::with_capacity(2);
    for (h, s) in sides.iter().enumerate() {
        match profile_at(f, &points[h], lm, peaks[h])? {
            Ok(p) if p.acceleration.abs() <= amax * (1.0 + LIMIT_SLACK) => halves.push(HalfPlan {
                start: *s,
                actual: points[h],
                profile: p,
                moved_rad: (points[h][J9] - s.initial[J9]).abs(),
            }),
            _ => return Ok(None),
        }
    }
    Ok(match halves[..] {
        [before, after] => Some([before, after]),
        _ => None,
    })
}

#[cfg(test)]
mod tests {
    use super::closest_short_of;
    use crate::kinematics::closed_loop::LoopPosture;
    use crate::kinematics::joints::J9;

    fn at(theta9: f64) -> LoopPosture {
        let mut q = [0.0; 9];
        q[J9] = theta9;
        q
    }

    #[test]
    fn the_move_starts_from_the_last_traced_point_short_of_the_target() {
        let path: Vec<LoopPosture> = [0.0, 0.1, 0.25, 0.4, 0.6].map(at).to_vec();
        // heading up: the last point not past 0.3 is 0.25; exactly on it counts as short
        assert_eq!(closest_short_of(&path, path[0], 0.3)[J9], 0.25);
        assert_eq!(closest_short_of(&path, path[0], 0.4)[J9], 0.4);
        // the target behind the intercept: the move starts from the intercept
        assert_eq!(closest_short_of(&path, path[0], -0.2)[J9], 0.0);
        // heading down along a decreasing path
        let down: Vec<LoopPosture> = [0.0, -0.2, -0.5].map(at).to_vec();
        assert_eq!(closest_short_of(&down, down[0], -0.3)[J9], -0.2);
        // an empty trace leaves the intercept
        assert_eq!(closest_short_of(&[], at(0.7), 0.3)[J9], 0.7);
    }
}
