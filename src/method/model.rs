//! Section 4.1.1, *Kinematic model of path reversal*: the fit of Eqs. (4)-(5),
//! `s = d(θ) tan θ` with `d(θ) = d0 + dc cos θ + ds sin θ`, to the traced actual path, and the
//! number of real roots of Eq. (6), the quartic in `t = tan(θ/2)`, against the number of traced
//! points at the same θ9 (DESIGN 7.11). Angles in radians; s and θ9 in the paper's sign.

use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::{theta9_paper, J4, J9};
use crate::method::trace::Trace;
use nalgebra::{Matrix4, Vector4};
use serde::Serialize;

/// The model is fitted over the inner third of the window (DESIGN 7.11): the samples with
/// |s| ≤ window / this (dimensionless), where Fig. 7(b) fits it locally.
const INNER_WINDOW_DIVISOR: f64 = 3.0;

/// The coarse scan of the θ4 offset: this many grid points either side of zero
/// ([`OFFSET_COARSE_GRID_DEG`] apart, so ±90°); the value is empirical.
const OFFSET_COARSE_STEPS: i32 = 18;

/// Spacing of the coarse scan of the θ4 offset (deg); the value is empirical.
const OFFSET_COARSE_GRID_DEG: f64 = 5.0;

/// Spacings of the two refinements of the θ4 offset about the best so far (deg); the values
/// are empirical.
const OFFSET_REFINE_GRIDS_DEG: [f64; 2] = [0.5, 0.05];

/// Grid points either side of the best offset in each refinement of
/// [`OFFSET_REFINE_GRIDS_DEG`] (a refinement spans ± the previous grid's spacing); the value
/// is empirical.
const OFFSET_REFINE_STEPS: i32 = 10;

/// Values of s at which Eq. (6)'s real roots are counted against the traced points (DESIGN
/// 7.11).
const ROOT_COUNT_POINTS: usize = 61;

/// The s values of the root count span this fraction of the inner window either side of zero
/// (dimensionless): just inside it, so that the end samples do not count twice; the value is
/// empirical.
const ROOT_COUNT_SPAN: f64 = 0.98;

/// Samples with |cos θ| below this (dimensionless; θ within about 10° of a pole of tan θ) are
/// left out of the fit; the value is empirical.
const MIN_ABS_COS: f64 = 0.17;

/// Fewest samples a fit of the four coefficients is made from; the value is empirical.
const MIN_FIT_POINTS: usize = 8;

/// A coefficient of Eq. (6) below this in magnitude (rad) is zero: the leading one, s, gives a
/// root t = 0 and a polynomial of lower degree; the value is empirical.
const NEGLIGIBLE_COEFF: f64 = 1e-15;

/// An eigenvalue of the companion matrix of Eq. (6) is a real root when its imaginary part is
/// within this of max(1, |real part|) (dimensionless); the value is empirical.
const REAL_ROOT_IM_REL: f64 = 1e-7;

/// Fit of the kinematic model of Section 4.1.1: `s − s0 = d(θ) tan θ`,
/// `d = d0 + dc cos θ + ds sin θ` (rad), with `θ = θ4 − θ4ref − offset` and `s = θ9 − θ9ref`
/// (paper sign): linear least squares over the inner third of the window for each θ4 offset of
/// a scan, keeping the best.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ModelFit {
    /// d0 (rad).
    pub d0: f64,
    /// dc (rad).
    pub dc: f64,
    /// ds (rad).
    pub ds: f64,
    /// Offset of s (rad): the paper lets the offsets of θ9 and θ4 move too (Fig. 7(b) shifts
    /// θ9 by 6.5° and takes θ4ref = 141.5°); both are fitted here.
    pub s0: f64,
    /// Offset of θ from θ4 − θ4ref (rad), in [−π/2, π/2): an offset π away is the same model
    /// with dc and ds negated, so the offset is folded into that half-turn to make the signs
    /// of dc and ds canonical.
    pub theta4_offset: f64,
    /// RMS residual of s (rad).
    pub rms: f64,
    /// Largest number of real roots of Eq. (6) over the window.
    pub max_roots: usize,
    /// Largest number of traced actual-path points at one θ9 over the window.
    pub max_traced: usize,
    /// Fraction of θ9 grid values where the two counts agree.
    pub agreement: f64,
}

/// An offset of θ folded into [−π/2, π/2) (rad): θ and θ + π give the same model with dc and
/// ds negated (Eq. (5)), so one half-turn holds every fit once.
pub(crate) fn canonical_offset(offset: f64) -> f64 {
    let h = std::f64::consts::FRAC_PI_2;
    (offset + h).rem_euclid(std::f64::consts::PI) - h
}

/// Samples per series step of the traced actual path that the fit is made to (the step end and
/// its midpoint): the fit weighs the path by its samples, so this is part of the model's
/// definition.
pub(crate) const MODEL_SAMPLES_PER_STEP: usize = 2;

/// Least-squares fit of Eqs. (4)-(5) and root counts of Eq. (6) (Section 4.1.1).
pub(crate) fn fit_model(segments: &[Trace], lm: &LoopPosture, window: f64) -> Option<ModelFit> {
    let s_ref = theta9_paper(lm[J9]);
    // the θ4 offset enters nonlinearly: scan it on a 5° grid over ±90°, then refine twice
    // around the best (0.5°, then 0.05°)
    let points = model_points(segments, s_ref, window);
    let mut best: Option<(f64, Vector4<f64>, f64)> = None;
    let consider = |offset: f64, best: &mut Option<(f64, Vector4<f64>, f64)>| {
        let offset = canonical_offset(offset);
        if let Some((x, rms)) = fit_model_at(&points, lm[J4] + offset) {
            if best
                .as_ref()
                .is_none_or(|b| better_fit(offset, rms, b.0, b.2))
            {
                *best = Some((offset, x, rms));
            }
        }
    };
    for k in -OFFSET_COARSE_STEPS..OFFSET_COARSE_STEPS {
        consider((OFFSET_COARSE_GRID_DEG * k as f64).to_radians(), &mut best);
    }
    for grid in OFFSET_REFINE_GRIDS_DEG {
        let centre = best.as_ref()?.0;
        for k in -OFFSET_REFINE_STEPS..=OFFSET_REFINE_STEPS {
            consider(centre + (grid * k as f64).to_radians(), &mut best);
        }
    }
    let (offset, x, rms) = best?;
    let (d0, dc, ds, s0) = (x[0], x[1], x[2], x[3]);
    let n = ROOT_COUNT_POINTS;
    let mut agree = 0;
    let mut max_roots = 0;
    let mut max_traced = 0;
    for i in 0..n {
        // stay just inside the window so the end samples do not count twice
        let s = (-ROOT_COUNT_SPAN + 2.0 * ROOT_COUNT_SPAN * i as f64 / (n - 1) as f64) * window
            / INNER_WINDOW_DIVISOR;
        let roots = quartic_real_roots(s - s0, d0, dc, ds);
        let traced: usize = segments
            .iter()
            .map(|seg| {
                seg.samples
                    .windows(2)
                    .filter(|w| {
                        let a = theta9_paper(w[0].q[J9]) - s_ref - s;
                        let b = theta9_paper(w[1].q[J9]) - s_ref - s;
                        a * b <= 0.0 && a != b
                    })
                    .count()
            })
            .sum();
        max_roots = max_roots.max(roots);
        max_traced = max_traced.max(traced);
        if roots == traced {
            agree += 1;
        }
    }
    Some(ModelFit {
        d0,
        dc,
        ds,
        s0,
        theta4_offset: offset,
        rms,
        max_roots,
        max_traced,
        agreement: agree as f64 / n as f64,
    })
}

/// Relative difference of RMS residuals below which two fits count as equally good
/// ([`better_fit`]): far above the rounding of the sums (1e-14), far below any difference a
/// reader of the table would see.
pub(crate) const FIT_TIE: f64 = 1e-9;

/// Whether the fit at `offset` with residual `rms` beats the one at `best_offset` with
/// `best_rms`. A path symmetric about θ4ref fits equally well at `±offset` (with `ds` negated),
/// and rounding alone then decided which one a run reported (DESIGN 7.11): residuals within
/// [`FIT_TIE`] are a tie, broken by the smaller |offset|, then the non-negative one.
pub(crate) fn better_fit(offset: f64, rms: f64, best_offset: f64, best_rms: f64) -> bool {
    if rms < best_rms * (1.0 - FIT_TIE) {
        return true;
    }
    if rms > best_rms * (1.0 + FIT_TIE) {
        return false;
    }
    (offset.abs(), -offset) < (best_offset.abs(), -best_offset)
}

/// The traced samples the model describes, as `(sin θ4, cos θ4, s)`: the inner third of the
/// window in `s = θ9 − θ9ref` (paper sign), where Fig. 7(b) fits it locally. The sine and
/// cosine are taken once; each offset of the scan turns them by the angle-addition formulas.
fn model_points(segments: &[Trace], s_ref: f64, window: f64) -> Vec<(f64, f64, f64)> {
    segments
        .iter()
        .flat_map(|seg| seg.samples.iter())
        .filter_map(|smp| {
            let s = theta9_paper(smp.q[J9]) - s_ref;
            (s.abs() <= window / INNER_WINDOW_DIVISOR).then(|| {
                let (sin, cos) = smp.q[J4].sin_cos();
                (sin, cos, s)
            })
        })
        .collect()
}

/// Linear least squares of `s = s0 + d0 tan θ + dc sin θ + ds sin θ tan θ` with
/// `θ = θ4 − theta4_ref`, over the [`model_points`] away from the poles of tan θ
/// (|cos θ| ≥ [`MIN_ABS_COS`]); the coefficients `(d0, dc, ds, s0)` and the RMS residual.
fn fit_model_at(points: &[(f64, f64, f64)], theta4_ref: f64) -> Option<(Vector4<f64>, f64)> {
    let (sr, cr) = theta4_ref.sin_cos();
    let mut ata = Matrix4::<f64>::zeros();
    let mut atb = Vector4::<f64>::zeros();
    let mut rows = Vec::with_capacity(points.len());
    for &(sa, ca, s) in points {
        // θ = θ4 − θ4ref: sin θ = sin θ4 cos θ4ref − cos θ4 sin θ4ref, and so on
        let sin = sa * cr - ca * sr;
        let cos = ca * cr + sa * sr;
        if cos.abs() < MIN_ABS_COS {
            continue;
        }
        let tan = sin / cos;
        let row = Vector4::new(tan, sin, sin * tan, 1.0);
        ata += row * row.transpose();
        atb += row * s;
        rows.push((row, s));
    }
    if rows.len() < MIN_FIT_POINTS {
        return None;
    }
    let x = ata.lu().solve(&atb)?;
    let rms = (rows
        .iter()
        .map(|(r, s)| (r.dot(&x) - s).powi(2))
        .sum::<f64>()
        / rows.len() as f64)
        .sqrt();
    Some((x, rms))
}

/// Number of real roots `t` of Eq. (6): `s t⁴ + 2(d0 − dc) t³ + 4 ds t² + 2(d0 + dc) t − s = 0`.
pub(crate) fn quartic_real_roots(s: f64, d0: f64, dc: f64, ds: f64) -> usize {
    let c = [-s, 2.0 * (d0 + dc), 4.0 * ds, 2.0 * (d0 - dc), s];
    // leading coefficient s; for s = 0 the polynomial has a root at t = 0 and lower degree
    let lead = c[4];
    if lead.abs() < NEGLIGIBLE_COEFF {
        // s = 0: t = 0 and the roots of 2(d0 − dc) t² + 4 ds t + 2(d0 + dc)
        let (a, b, cc) = (c[3], c[2], c[1]);
        return 1 + if a.abs() < NEGLIGIBLE_COEFF {
            usize::from(b.abs() > NEGLIGIBLE_COEFF)
        } else if b * b - 4.0 * a * cc >= 0.0 {
            2
        } else {
            0
        };
    }
    // companion matrix of the monic quartic
    #[rustfmt::skip]
    let m = Matrix4::from_row_slice(&[
        0.0, 0.0, 0.0, -c[0] / lead,
        1.0, 0.0, 0.0, -c[1] / lead,
        0.0, 1.0, 0.0, -c[2] / lead,
        0.0, 0.0, 1.0, -c[3] / lead,
    ]);
    let ev = m.complex_eigenvalues();
    ev.iter()
        .filter(|z| z.im.abs() <= REAL_ROOT_IM_REL * z.re.abs().max(1.0))
        .count()
}

#[cfg(test)]
mod tests {
    #[test]
    fn offsets_fold_into_one_half_turn() {
        use super::canonical_offset;
        use std::f64::consts::{FRAC_PI_2, PI};
        for x in [-3.0, -FRAC_PI_2, -0.3, 0.0, 1.2, FRAC_PI_2, 2.0, 7.5] {
            let c = canonical_offset(x);
            assert!((-FRAC_PI_2..FRAC_PI_2).contains(&c), "{x} -> {c}");
            // a whole number of half-turns away
            let k = (x - c) / PI;
            assert!((k - k.round()).abs() < 1e-12, "{x} -> {c}");
        }
    }

    #[test]
    fn equal_fits_prefer_the_smaller_then_the_positive_offset() {
        use super::{better_fit, FIT_TIE};
        // a clearly smaller residual wins wherever it is
        assert!(better_fit(-0.5, 1.0, 0.1, 1.0 + 10.0 * FIT_TIE));
        assert!(!better_fit(0.1, 1.0 + 10.0 * FIT_TIE, -0.5, 1.0));
        // within the tie band: the smaller |offset|, then the non-negative one, whichever comes
        // first and whichever of the two residuals rounding made smaller
        for (a, b) in [(1.0, 1.0 + 0.1 * FIT_TIE), (1.0 + 0.1 * FIT_TIE, 1.0)] {
            assert!(better_fit(0.0113, a, -0.0113, b));
            assert!(!better_fit(-0.0113, a, 0.0113, b));
            assert!(better_fit(-0.01, a, 0.02, b));
        }
    }

    use super::quartic_real_roots;

    #[test]
    fn eq6_root_counts_match_the_spherical_and_reversal_models() {
        // d constant (spherical, Eq. (4)): s = d tan θ has two solutions θ in (−π, π] for every
        // s, i.e. two real t = tan(θ/2)
        for s in [-0.5, -0.01, 0.01, 0.3] {
            assert_eq!(quartic_real_roots(s, 0.1, 0.0, 0.0), 2, "s = {s}");
        }
        // s = 0: θ = 0 and θ = π (t = 0 and t = ∞, the latter not a finite root) plus none
        assert_eq!(quartic_real_roots(0.0, 0.1, 0.0, 0.0), 1);
        // a d(θ) that changes sign (the reversal model of Section 4.1.1, d = d0 + dc cos θ with
        // |dc| > |d0|): four solutions for small s
        assert_eq!(quartic_real_roots(0.001, 0.01, 0.1, 0.0), 4);
    }
}
