//! The cases of a `sweep:` of deflections (deg): `from`, `to` and a `step` that runs from one to
//! the other, each case named after its deflection and taking the task's limits and posture.

use super::super::error::TaskError;
use super::super::locate::{field_name, Seg};
use super::super::schema;
use super::super::*;
use super::cases::{default_case_name, Defaults};
use super::{Blame, Checker};
use crate::error::Num;

/// The deflections (deg) of a sweep: `from + i·step` for i = 0, 1, ..., `count` − 1, computed by
/// index, not by accumulation. A value within 1e-9 of a step of `to`, or past it (only the last
/// one can be, by rounding), is `to` exactly. The caller has checked the values.
pub(super) fn sweep_values(from: f64, to: f64, step: f64, count: usize) -> Vec<f64> {
    (0..count)
        .map(|i| {
            let v = from + i as f64 * step;
            if (v - to) * step.signum() > 0.0 || (v - to).abs() <= 1e-9 * step.abs() {
                to
            } else {
                v
            }
        })
        .collect()
}

/// How many cases the sweep makes: ⌊(to − from)/step + 1e-9⌋ + 1, as a float (it may be huge).
pub(super) fn sweep_count(from: f64, to: f64, step: f64) -> f64 {
    ((to - from) / step + 1e-9).floor() + 1.0
}

impl Checker<'_> {
    fn bad_sweep(&self, key: &'static str, reason: String) -> TaskError {
        let segs = [Seg::Key("sweep"), Seg::Key(key)];
        TaskError::BadSweep {
            path: self.path.to_path_buf(),
            at: self.at(&segs),
            field: field_name(&segs),
            reason,
        }
    }

    /// The cases of `sweep:`: deflections within ±90° (exclusive), a non-zero step towards
    /// `to` of at least [`MIN_SWEEP_STEP_DEG`], at most [`MAX_SWEEP_CASES`] cases.
    pub(super) fn sweep(
        &self,
        s: schema::Sweep,
        defaults: &Defaults,
    ) -> Result<(Vec<Case>, Vec<Blame>), TaskError> {
        let sk = |key| [Seg::Key("sweep"), Seg::Key(key)];
        let from = self.deflection_deg(&sk("from"), s.from)?;
        let to = self.deflection_deg(&sk("to"), s.to)?;
        let step = self.finite(&sk("step"), s.step)?;
        if step == 0.0 {
            return Err(self.bad_sweep("step", "the step is 0; it must not be zero".into()));
        }
        if (to > from && step < 0.0) || (to < from && step > 0.0) {
            return Err(self.bad_sweep(
                "step",
                format!(
                    "step {}° runs away from `to`: a sweep from {}° to {}° needs a step {} 0",
                    Num(step),
                    Num(from),
                    Num(to),
                    if to > from { ">" } else { "<" }
                ),
            ));
        }
        if step.abs() < MIN_SWEEP_STEP_DEG {
            return Err(self.bad_sweep(
                "step",
                format!(
                    "|step| = {}° is below {MIN_SWEEP_STEP_DEG}° (case names carry the \
                     deflection to 9 decimals)",
                    Num(step.abs())
                ),
            ));
        }
        let count = sweep_count(from, to, step);
        if count > MAX_SWEEP_CASES as f64 {
            return Err(self.bad_sweep(
                "step",
                format!(
                    "a sweep from {}° to {}° by {}° makes {} cases; at most \
                     {MAX_SWEEP_CASES} are allowed",
                    Num(from),
                    Num(to),
                    Num(step),
                    Num(count)
                ),
            ));
        }
        let values = sweep_values(from, to, step, count as usize);
        let blame = vec![(true, vec![Seg::Key("sweep")]); values.len()];
        let cases = values
            .into_iter()
            .map(|deg| Case {
                name: default_case_name(deg),
                deflection_rad: deg.to_radians(),
                seam: None,
                rate_limit: defaults.rate_limit,
                acceleration_limit_rad_s2: defaults.acceleration_limit,
                posture: defaults.posture.clone(),
                reference_rad: None,
            })
            .collect();
        Ok((cases, blame))
    }
}
