//! The crossing as a time-stamped joint trajectory (Section 3.5): samples at a fixed period,
//! each evaluated from the series of the step that contains it.
//!
//! Time runs from the window's start at the traversal rate C9: θ9(t) = θ9(0) + σ C9 t, σ the
//! traversal's direction in the loop sign ([`Crossing::traversal`]). With the step parameter τ
//! of a step whose joint 9 turns at `w = ±1` per unit τ, `dτ/dt = σ C9 / w`, so a joint's rate
//! is `dθ/dτ · dτ/dt` and joint 4's acceleration `d²θ4/dτ² · C9²`.

use super::execute::{Crossing, Segment};
use crate::engine::series::{AnglePolynomials, Expansion};
use crate::kinematics::closed_loop::{physical_joints, LoopPosture};
use crate::kinematics::joints::{ratio_paper, theta9_paper, J4, J6, J8, J9};
use crate::kinematics::robot::DOF;

/// One sample of the trajectory.
#[derive(Clone, Copy, Debug)]
pub struct TrajectorySample {
    /// Time from the window's start (s).
    pub time_s: f64,
    /// The part of the crossing.
    pub segment: Segment,
    /// The loop posture (rad, loop sign of θ9; θ6 combined).
    pub q: LoopPosture,
    /// The six physical joint angles (rad), joint 6 as θ6W = θ6 + θ8.
    pub joints_rad: [f64; DOF],
    /// The six physical joint rates (rad/s).
    pub rates_rad_s: [f64; DOF],
    /// dθ4/dθ9 with θ9 in the paper's sign (dimensionless).
    pub c4_per_c9: f64,
    /// Joint 4's acceleration (rad/s²) at the traversal rate.
    pub joint4_acceleration_rad_s2: f64,
}

impl TrajectorySample {
    /// θ9 in the paper's sign (rad).
    pub fn theta9_paper_rad(&self) -> f64 {
        theta9_paper(self.q[J9])
    }
}

/// The memory one case's trajectory may take (bytes; DESIGN 14.1): its samples as planned,
/// and the text of the largest file written from them while it is rendered. 256 MiB holds
/// some 377,000 samples, 6 minutes of motion at the default 1 ms; the shipped tasks' longest
/// trajectory has 13,500.
pub(crate) const CASE_SAMPLE_BUDGET_BYTES: u64 = 256 << 20;

/// The most text one sample becomes in any file written from it (bytes): a trajectory CSV row
/// (about 250 bytes, 21 numbers of at most ten decimals) or a point of the JSON or YAML export
/// (about 350 and 400 bytes; at most some 420 and 480 with 17-digit numbers). The files of a
/// case are rendered one at a time ([`crate::commands::plan`]), so one text is held at once.
pub(crate) const SAMPLE_TEXT_BYTES: u64 = 512;

/// The memory one sample costs while its case is planned and written (bytes): the sample
/// itself and its text ([`SAMPLE_TEXT_BYTES`]).
pub(crate) const BYTES_PER_SAMPLE: u64 =
    std::mem::size_of::<TrajectorySample>() as u64 + SAMPLE_TEXT_BYTES;

/// The most samples one trajectory may have: [`CASE_SAMPLE_BUDGET_BYTES`] at
/// [`BYTES_PER_SAMPLE`] each.
pub(crate) const MAX_SAMPLES: u64 = CASE_SAMPLE_BUDGET_BYTES / BYTES_PER_SAMPLE;

/// Added to the number of sample periods in the crossing's duration before it is rounded down
/// (periods): a duration that is a whole number of periods but for rounding keeps its last
/// sample. The value is empirical.
const SAMPLE_COUNT_SLACK: f64 = 1e-9;

/// A trajectory with more samples than [`MAX_SAMPLES`], refused before any is allocated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TooManySamples {
    /// The trajectory's duration (s).
    pub duration_s: f64,
    /// How many samples it would have (a count; NaN where the duration is not a number).
    pub samples: f64,
}

impl TooManySamples {
    /// The memory those samples would take (bytes, [`BYTES_PER_SAMPLE`] each).
    pub fn bytes(&self) -> f64 {
        self.samples * BYTES_PER_SAMPLE as f64
    }

    /// The shortest sample period (s), at two significant digits, that keeps the trajectory
    /// within [`MAX_SAMPLES`]; NaN where the duration is not a number.
    pub fn fitting_period_s(&self) -> f64 {
        // MAX_SAMPLES - 1 periods give MAX_SAMPLES samples; one period more of slack for the
        // rounding up below
        let least = self.duration_s / (MAX_SAMPLES - 2) as f64;
        round_up_2(least)
    }
}

/// `x` (> 0) rounded up to two significant digits.
fn round_up_2(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = 10f64.powi(x.log10().floor() as i32 - 1);
    let up = (x / scale).ceil() * scale;
    // `scale` may not be exact: the printed value, read back, is at least `x`
    let text: f64 = format!("{up:.1e}").parse().unwrap_or(up);
    if text >= x {
        text
    } else {
        up + scale
    }
}

/// Samples the crossing every `period_s` seconds at traversal rate `c9` (rad/s), from its first
/// step's start to its last step's end; refused, before anything is allocated, where that would
/// be more than [`MAX_SAMPLES`].
pub fn sample_crossing(
    crossing: &Crossing,
    c9: f64,
    period_s: f64,
) -> Result<Vec<TrajectorySample>, TooManySamples> {
    let (Some(first), Some(last)) = (crossing.steps.first(), crossing.steps.last()) else {
        return Ok(Vec::new());
    };
    let sigma = crossing.traversal;
    let theta9_0 = first.entry_exit(sigma).0;
    let theta9_end = last.entry_exit(sigma).1;
    let duration = (theta9_end - theta9_0) * sigma / c9;
    let n = duration / period_s + SAMPLE_COUNT_SLACK;
    // n + 1 samples: the first at t = 0
    if n.is_nan() || n.floor() + 1.0 > MAX_SAMPLES as f64 {
        return Err(TooManySamples {
            duration_s: duration,
            samples: n.floor() + 1.0,
        });
    }
    let n = n.floor() as usize;
    let mut out = Vec::with_capacity(n + 1);
    let mut i = 0;
    // the angle polynomials of step i, formed once for all the samples it holds
    let mut angles = first.step.expansion.angle_polynomials();
    for k in 0..=n {
        let t = k as f64 * period_s;
        let theta9 = theta9_0 + sigma * c9 * t;
        // advance to the step whose θ9 span holds this sample
        let at = i;
        while i + 1 < crossing.steps.len()
            && (theta9 - crossing.steps[i].entry_exit(sigma).1) * sigma > 0.0
        {
            i += 1;
        }
        if i != at {
            angles = crossing.steps[i].step.expansion.angle_polynomials();
        }
        out.push(evaluate(crossing, i, &angles, theta9, t, c9));
    }
    Ok(out)
}

/// The trajectory exactly at the ends of every maneuver step (the Start, each phase change,
/// θ9ref, the End), where joint 4's rate and acceleration change course and a sample period
/// can fall on either side: what the limit checks look at besides the samples.
pub(crate) fn maneuver_step_ends(crossing: &Crossing, c9: f64) -> Vec<TrajectorySample> {
    let sigma = crossing.traversal;
    let Some(first) = crossing.steps.first() else {
        return Vec::new();
    };
    let theta9_0 = first.entry_exit(sigma).0;
    let mut out = Vec::new();
    for (i, s) in crossing.steps.iter().enumerate() {
        if s.segment != Segment::Avoid {
            continue;
        }
        let angles = s.step.expansion.angle_polynomials();
        for theta9 in [s.entry_exit(sigma).0, s.entry_exit(sigma).1] {
            let t = (theta9 - theta9_0) * sigma / c9;
            out.push(evaluate(crossing, i, &angles, theta9, t, c9));
        }
    }
    out
}

/// The trajectory at θ9 = `theta9` (time `t`) from the series of step `i`, whose angle
/// polynomials are `angles`.
fn evaluate(
    crossing: &Crossing,
    i: usize,
    angles: &AnglePolynomials,
    theta9: f64,
    t: f64,
    c9: f64,
) -> TrajectorySample {
    let sigma = crossing.traversal;
    let s = &crossing.steps[i];
    let tau = s.parameter_at(theta9).clamp(0.0, s.step.h);
    let e = &s.step.expansion;
    let mut q = angles.angles_at(&s.step.start, tau);
    q[J9] = theta9;
    let dtau_dt = sigma * c9 / s.theta9_rate;
    let rate = |j: usize| e.rate(j, tau) * dtau_dt;
    let mut rates = [0.0; DOF];
    for (j, r) in rates.iter_mut().enumerate().take(5) {
        *r = rate(j);
    }
    rates[J6] = rate(J6) + crossing.roll_sign * rate(J8);
    // d²θ4/dτ²: the derivative of the rate series
    let c = &e.c[J4];
    let mut d = 0.0;
    for kk in (1..e.order).rev() {
        d = d * tau + c[kk] * kk as f64;
    }
    let r9 = e.rate(J9, tau);
    TrajectorySample {
        time_s: t,
        segment: s.segment,
        q,
        joints_rad: physical_joints(&q, crossing.roll_sign),
        rates_rad_s: rates,
        // dθ4/dθ9 in the loop sign is C4/C9 of the step; reported with the paper's θ9
        c4_per_c9: ratio_paper(e.rate(J4, tau) / r9),
        joint4_acceleration_rad_s2: d * dtau_dt * dtau_dt,
    }
}

/// Points per step at which [`peak_rates_per_theta9`] evaluates the rate series before refining
/// the largest.
pub(crate) const PEAK_SCAN_POINTS: usize = 64;

/// Relative margin (dimensionless) added to `rate_bound`'s `Σ |cₖ| hᵏ`, for the rounding of
/// the bound and of the evaluated rates; the value is empirical.
const RATE_BOUND_MARGIN: f64 = 1e-12;

/// `golden_max` stops once its bracket is this small relative to the interval it started from
/// (dimensionless; DESIGN 14.2).
const GOLDEN_TOL_REL: f64 = 1e-13;

/// Most golden-section iterations of `golden_max` (each shrinks the bracket by 0.618, so some
/// 62 reach [`GOLDEN_TOL_REL`]); the value is empirical.
const GOLDEN_MAX_ITERATIONS: usize = 200;

/// The largest |dθj/dθ9| of a physical joint over the crossing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeakRate {
    /// The peak |dθj/dθ9| (rad per rad of θ9, dimensionless; joint 6 the physical angle).
    pub per_theta9: f64,
    /// θ9 where it is reached (rad, paper sign).
    pub theta9_paper_rad: f64,
}

/// The largest |dθj/dθ9| of each physical joint over the whole crossing, from the series of
/// every step (DESIGN 14.2): a joint's rate is `|dθj/dθ9|·C9`, so these are the joint rates per
/// unit traversal rate, independent of the time base. Each step's rate series is evaluated at
/// [`PEAK_SCAN_POINTS`] + 1 evenly spaced parameters and the largest is refined by golden-section
/// search between its neighbours, so that the peak does not depend on where a sample period
/// happens to fall.
pub(crate) fn peak_rates_per_theta9(crossing: &Crossing) -> [PeakRate; DOF] {
    let mut out = [PeakRate {
        per_theta9: 0.0,
        theta9_paper_rad: f64::NAN,
    }; DOF];
    // joint 9 turns at ±1 per unit τ, so |dθj/dτ| is |dθj/dθ9|
    let per = |e: &Expansion, j: usize, tau: f64| -> f64 {
        if j == J6 {
            (e.rate(J6, tau) + crossing.roll_sign * e.rate(J8, tau)).abs()
        } else {
            e.rate(j, tau).abs()
        }
    };
    let usable = |h: f64| !h.is_nan() && h > 0.0;
    // a floor under each joint's peak, from the step ends: a step whose rate series is bounded
    // below it (Σ|cₖ|hᵏ) cannot hold the peak, and its scan is skipped (the result is the same)
    let mut floor = [0.0_f64; DOF];
    for s in &crossing.steps {
        let (e, h) = (&s.step.expansion, s.step.h);
        if usable(h) {
            for (j, f) in floor.iter_mut().enumerate() {
                *f = f.max(per(e, j, 0.0)).max(per(e, j, h));
            }
        }
    }
    for s in &crossing.steps {
        let e = &s.step.expansion;
        let h = s.step.h;
        if !usable(h) {
            continue;
        }
        let per = |j: usize, tau: f64| per(e, j, tau);
        let n = PEAK_SCAN_POINTS;
        for (j, best) in out.iter_mut().enumerate() {
            if rate_bound(e, j, crossing.roll_sign, h) < floor[j] {
                continue;
            }
            let at = |k: usize| h * k as f64 / n as f64;
            let (mut kmax, mut vmax) = (0, per(j, 0.0));
            for k in 1..=n {
                let v = per(j, at(k));
                if v > vmax {
                    (kmax, vmax) = (k, v);
                }
            }
            let (lo, hi) = (at(kmax.saturating_sub(1)), at((kmax + 1).min(n)));
            let (tau, v) = golden_max(|t| per(j, t), lo, hi);
            let (tau, v) = if v > vmax { (tau, v) } else { (at(kmax), vmax) };
            if v > best.per_theta9 {
                *best = PeakRate {
                    per_theta9: v,
                    theta9_paper_rad: theta9_paper(s.step.start[J9] + s.theta9_rate * tau),
                };
            }
        }
    }
    out
}

/// An upper bound of |dθj/dτ| over a step `[0, h]`: `Σ |cₖ| hᵏ` of the rate series (of joint
/// 6 plus `roll_sign` times joint 8 for the physical joint 6).
fn rate_bound(e: &Expansion, j: usize, roll_sign: f64, h: f64) -> f64 {
    let p = e.order;
    let coefficient = |k: usize| {
        if j == J6 {
            e.c[J6][k] + roll_sign * e.c[J8][k]
        } else {
            e.c[j][k]
        }
    };
    let mut bound = 0.0;
    for k in (0..p).rev() {
        bound = bound * h + coefficient(k).abs();
    }
    bound * (1.0 + RATE_BOUND_MARGIN)
}

/// The maximum of `f` on `[a, b]` by golden-section search (to [`GOLDEN_TOL_REL`] of the interval), with
/// where it is: `f` is taken to be unimodal there (a neighbourhood of the scan's largest value).
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let tol = GOLDEN_TOL_REL * (b - a).abs().max(f64::MIN_POSITIVE);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_MAX_ITERATIONS {
        if (b - a).abs() <= tol {
            break;
        }
        if fc >= fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    if fc >= fd {
        (c, fc)
    } else {
        (d, fd)
    }
}

#[cfg(test)]
mod tests {
    use super::{golden_max, round_up_2, TooManySamples, MAX_SAMPLES, SAMPLE_COUNT_SLACK};

    #[test]
    fn the_period_suggested_rounds_up_and_fits() {
        assert_eq!(round_up_2(3.47e-5), 3.5e-5);
        assert_eq!(round_up_2(1.0), 1.0);
        assert_eq!(round_up_2(0.1234), 0.13);
        assert_eq!(round_up_2(9.91), 10.0);
        for duration_s in [1e-3, 0.7, 13.09, 1234.5, 9.9e6] {
            let e = TooManySamples {
                duration_s,
                samples: f64::INFINITY,
            };
            let p = e.fitting_period_s();
            let samples = (duration_s / p + SAMPLE_COUNT_SLACK).floor() + 1.0;
            assert!(
                samples <= MAX_SAMPLES as f64,
                "{duration_s} s at {p} s: {samples}"
            );
            // and not needlessly long: within 10 % of the least period that fits
            assert!(
                p <= 1.1 * duration_s / (MAX_SAMPLES - 1) as f64 + 1e-300,
                "{p}"
            );
        }
    }

    #[test]
    fn golden_section_finds_an_interior_maximum() {
        let (x, v) = golden_max(|t| 1.0 - (t - 0.3).powi(2), 0.0, 1.0);
        assert!((x - 0.3).abs() < 1e-6 && (v - 1.0).abs() < 1e-12, "{x} {v}");
    }
}
