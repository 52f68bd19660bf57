//! The crossing as a time-stamped joint trajectory (Section 3.5): samples at a fixed period,
//! each evaluated from the series of the step that contains it.
//!
//! Time runs from the window's start at the traversal rate C9: θ9(t) = θ9(0) + σ C9 t, σ the
//! traversal's direction in the loop sign ([`Crossing::traversal`]). With the step parameter τ
//! of a step whose joint 9 turns at `w = ±1` per unit τ, `dτ/dt = σ C9 / w`, so a joint's rate
//! is `dθ/dτ · dτ/dt` and joint 4's acceleration `d²θ4/dτ² · C9²`.

use super::execute::{Crossing, Segment};
use crate::closed_loop::{physical_joints, LoopPosture};
use crate::joints::{ratio_paper, theta9_paper, J4, J6, J8, J9};
use crate::robot::DOF;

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

/// The most samples one trajectory may have: at 1 ms, some 28 hours of motion.
pub const MAX_SAMPLES: usize = 100_000_000;

/// Samples the crossing every `period_s` seconds at traversal rate `c9` (rad/s), from its first
/// step's start to its last step's end; `None` where that would be more than [`MAX_SAMPLES`].
pub fn sample_crossing(
    crossing: &Crossing,
    c9: f64,
    period_s: f64,
) -> Option<Vec<TrajectorySample>> {
    let (Some(first), Some(last)) = (crossing.steps.first(), crossing.steps.last()) else {
        return Some(Vec::new());
    };
    let sigma = crossing.traversal;
    let theta9_0 = first.entry_exit(sigma).0;
    let theta9_end = last.entry_exit(sigma).1;
    let duration = (theta9_end - theta9_0) * sigma / c9;
    let n = duration / period_s + 1e-9;
    if n.is_nan() || n >= MAX_SAMPLES as f64 {
        return None;
    }
    let n = n.floor() as usize;
    let mut out = Vec::with_capacity(n + 1);
    let mut i = 0;
    for k in 0..=n {
        let t = k as f64 * period_s;
        let theta9 = theta9_0 + sigma * c9 * t;
        // advance to the step whose θ9 span holds this sample
        while i + 1 < crossing.steps.len()
            && (theta9 - crossing.steps[i].entry_exit(sigma).1) * sigma > 0.0
        {
            i += 1;
        }
        out.push(evaluate(crossing, i, theta9, t, c9));
    }
    Some(out)
}

/// The trajectory exactly at the ends of every maneuver step (the Start, each phase change,
/// θ9ref, the End), where joint 4's rate and acceleration change course and a sample period
/// can fall on either side: what the limit checks look at besides the samples.
pub fn maneuver_step_ends(crossing: &Crossing, c9: f64) -> Vec<TrajectorySample> {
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
        for theta9 in [s.entry_exit(sigma).0, s.entry_exit(sigma).1] {
            let t = (theta9 - theta9_0) * sigma / c9;
            out.push(evaluate(crossing, i, theta9, t, c9));
        }
    }
    out
}

/// The trajectory at θ9 = `theta9` (time `t`) from the series of step `i`.
fn evaluate(crossing: &Crossing, i: usize, theta9: f64, t: f64, c9: f64) -> TrajectorySample {
    let sigma = crossing.traversal;
    let s = &crossing.steps[i];
    let tau = s.parameter_at(theta9).clamp(0.0, s.step.h);
    let e = &s.step.expansion;
    let mut q = e.angles_at(&s.step.start, tau);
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
