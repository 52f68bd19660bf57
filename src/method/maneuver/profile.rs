//! The joint-4 profile of one half of the avoidance maneuver (Sections 3.4.2 and 3.5,
//! Eqs. (1) and (2)).
//!
//! θ9 is the path variable. Along a half, between its point on the actual path `a` (the Start
//! of the "before" half, the End of the "after" half) and the least-maximum point `ref`
//! (θ9ref, θ4ref), the rate ratio `ρ = C4/C9 = dθ4/dθ9` changes linearly in θ9 from the actual
//! path's ratio `ρa` to the peak `V` over a span `R` (constant joint-4 acceleration), then stays
//! at `V` (constant ratio) up to θ9ref. With `Δ = θ9ref − θ9a` and `D4 = θ4ref − θ4a`, the area
//! under `ρ` must be the joint-4 travel:
//!
//! `D4 = V Δ − ½ (V − ρa) R`  (Eq. (1) with `θ4limit = D4`, `s = Δ`, `r = R`),
//!
//! so `R = 2 (V Δ − D4) / (V − ρa)` and the acceleration is
//!
//! `k = dρ/dθ9 = (V − ρa) / R = ½ (V − ρa)² / (V Δ − D4)`  (Eq. (2)).
//!
//! `k` is the joint-4 acceleration at a traversal rate C9 = 1 rad/s, in rad/s² (at C9 it is
//! `C9² k`); it does not depend on the direction in which θ9 is traversed, so one formula
//! serves both halves: the "after" half is the same profile run from `ref` towards `a`.
//! The profile exists when `0 < R/Δ ≤ 1`: `R/Δ ≤ 0` means the peak `V` cannot carry joint 4 to
//! θ4ref by θ9ref; `R/Δ > 1` means even accelerating over the whole half stays below `V`,
//! whose largest reachable peak is then the *natural peak* `Vn = 2 D4/Δ − ρa` (`R = Δ`).
//!
//! All angles in radians (θ9 in the loop sign), ratios dimensionless.

/// Relative slack on `R/Δ ≤ 1`, so that a profile solved at its own natural peak is feasible.
const SPAN_SLACK: f64 = 1e-12;

/// Why a half has no profile at the requested peak.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProfileShortfall {
    /// `|V|` is too small (or of the wrong sign) to carry joint 4 from the actual path to θ4ref
    /// within the half (`R/Δ ≤ 0`): the actual-path point must move away from the singularity.
    TooSlow,
    /// Even accelerating over the whole half the ratio stays below `|V|` (`R/Δ > 1`): the half
    /// reaches at most its natural peak.
    Unreached {
        /// The natural peak `2 D4/Δ − ρa` (signed ratio).
        natural_peak: f64,
    },
}

/// The joint-4 profile of one half (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfProfile {
    /// θ9 of the half's actual-path point (rad, loop sign).
    pub theta9_actual_rad: f64,
    /// θ4 there (rad), unwrapped so that `theta4_ref_rad − theta4_actual_rad = D4` is the short
    /// way round.
    pub theta4_actual_rad: f64,
    /// The actual path's C4/C9 there.
    pub ratio_actual: f64,
    /// θ9ref (rad, loop sign).
    pub theta9_ref_rad: f64,
    /// θ4ref (rad).
    pub theta4_ref_rad: f64,
    /// The peak ratio `V` at θ9ref (signed C4/C9, loop sign of θ9).
    pub peak_ratio: f64,
    /// The span `R` of θ9 (rad, signed like `Δ`) from the actual-path point over which the
    /// ratio changes linearly.
    pub span_rad: f64,
    /// `k = dρ/dθ9`: the joint-4 acceleration at C9 = 1 rad/s (rad/s²), Eq. (2).
    pub acceleration: f64,
}

impl HalfProfile {
    /// Solves Eqs. (1)-(2) for the half from the actual-path point (θ9a, θ4a, ρa) to the
    /// least-maximum point (θ9ref, θ4ref) at peak ratio `v` (rad; θ4a and θ4ref are compared the
    /// short way round).
    pub fn solve(
        actual: (f64, f64, f64),
        reference: (f64, f64),
        v: f64,
    ) -> Result<HalfProfile, ProfileShortfall> {
        let (theta9a, theta4a, rho_a) = actual;
        let (theta9_ref, theta4_ref) = reference;
        let delta = theta9_ref - theta9a;
        let d4 = crate::kinematics::joints::angle_diff(theta4_ref, theta4a);
        let span = 2.0 * (v * delta - d4) / (v - rho_a);
        let frac = span / delta;
        // NaN (V at ρa) counts as too slow
        if frac.is_nan() || frac <= 0.0 {
            return Err(ProfileShortfall::TooSlow);
        }
        if frac > 1.0 + SPAN_SLACK {
            return Err(ProfileShortfall::Unreached {
                natural_peak: natural_peak(delta, d4, rho_a),
            });
        }
        let span = if frac > 1.0 { delta } else { span };
        Ok(HalfProfile {
            theta9_actual_rad: theta9a,
            theta4_actual_rad: theta4_ref - d4,
            ratio_actual: rho_a,
            theta9_ref_rad: theta9_ref,
            theta4_ref_rad: theta4_ref,
            peak_ratio: v,
            span_rad: span,
            acceleration: (v - rho_a) / span,
        })
    }

    /// θ9 where the linear change of the ratio meets the constant peak (rad, loop sign).
    pub fn knee_rad(&self) -> f64 {
        self.theta9_actual_rad + self.span_rad
    }

    /// The ratio C4/C9 at θ9 (between the actual-path point and θ9ref).
    pub fn ratio_at(&self, theta9: f64) -> f64 {
        let x = (theta9 - self.theta9_actual_rad) / self.span_rad;
        if x >= 1.0 {
            self.peak_ratio
        } else {
            self.ratio_actual + self.acceleration * (theta9 - self.theta9_actual_rad)
        }
    }

    /// θ4 of the profile at θ9 (rad): the integral of [`HalfProfile::ratio_at`].
    pub fn theta4_at(&self, theta9: f64) -> f64 {
        let u = theta9 - self.theta9_actual_rad;
        let x = u / self.span_rad;
        let r = self.span_rad;
        if x <= 1.0 {
            self.theta4_actual_rad + self.ratio_actual * u + 0.5 * self.acceleration * u * u
        } else {
            self.theta4_actual_rad
                + 0.5 * (self.ratio_actual + self.peak_ratio) * r
                + self.peak_ratio * (u - r)
        }
    }

    /// The length of the half in θ9 (rad, positive).
    pub fn length_rad(&self) -> f64 {
        (self.theta9_ref_rad - self.theta9_actual_rad).abs()
    }
}

/// The largest peak a half reaches when it accelerates all the way (`R = Δ`): `2 D4/Δ − ρa`.
pub(crate) fn natural_peak(delta: f64, d4: f64, rho_a: f64) -> f64 {
    2.0 * d4 / delta - rho_a
}

/// Eq. (3): the step `s` of the path parameter over which joint 4, at rate `c4` and
/// acceleration `c4_dot` (per unit of the parameter), turns by 1 rad, the effective radius of
/// convergence of joint rotation (Section 3.5). Infinite when both vanish.
pub(crate) fn one_radian_step(c4: f64, c4_dot: f64) -> f64 {
    if c4_dot == 0.0 {
        return if c4 == 0.0 {
            f64::INFINITY
        } else {
            1.0 / c4.abs()
        };
    }
    let alpha = (c4 / c4_dot).abs();
    let g = (2.0 / c4_dot).abs();
    // −α + √(α² ± g) written as ±g / (α + √(α² ± g)), which keeps its digits where g ≪ α²
    let s1 = g / (alpha + (alpha * alpha + g).sqrt());
    if alpha * alpha < g {
        s1
    } else {
        s1.min(g / (alpha + (alpha * alpha - g).sqrt()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    #[test]
    fn the_profile_carries_joint_4_exactly_to_theta4_ref() {
        // before half: θ9 from −0.2 up to 0, joint 4 from −1.0 to 0 at slope 0.5 at the start
        let p = HalfProfile::solve((-0.2, -1.0, 0.5), (0.0, 0.0), 6.0).unwrap();
        assert!(close(p.theta4_at(0.0), 0.0, 1e-14), "{}", p.theta4_at(0.0));
        assert!(close(p.ratio_at(0.0), 6.0, 1e-14));
        assert!(close(p.ratio_at(-0.2), 0.5, 1e-14));
        // the ratio is continuous at the knee and the acceleration is the ratio's slope
        let k = p.knee_rad();
        assert!(k > -0.2 && k < 0.0);
        assert!(close(p.ratio_at(k - 1e-9), 6.0, 1e-7));
        assert!(close(p.acceleration, (6.0 - 0.5) / p.span_rad, 1e-14));
        // Eq. (2) in the paper's form: a = ½ (V − ρa)² / (V s − θ4limit)
        let eq2 = 0.5 * (6.0_f64 - 0.5).powi(2) / (6.0 * 0.2 - 1.0);
        assert!(close(p.acceleration, eq2, 1e-12));
    }

    #[test]
    fn after_half_is_the_same_profile_run_backwards() {
        // after half: from ref (0, 0) to the actual point (0.2, 1.0) with slope 0.5 there: the
        // mirror of the test above, same acceleration
        let p = HalfProfile::solve((0.2, 1.0, 0.5), (0.0, 0.0), 6.0).unwrap();
        let q = HalfProfile::solve((-0.2, -1.0, 0.5), (0.0, 0.0), 6.0).unwrap();
        assert!(close(p.acceleration, -q.acceleration, 1e-14));
        assert!(close(p.theta4_at(0.0), 0.0, 1e-14));
        assert!(close(p.theta4_at(0.2), 1.0, 1e-14));
    }

    #[test]
    fn shortfalls_are_told_apart() {
        // the limit 4 cannot carry joint 4 by 1 rad over 0.2 rad of θ9
        assert_eq!(
            HalfProfile::solve((-0.2, -1.0, 0.5), (0.0, 0.0), 4.0),
            Err(ProfileShortfall::TooSlow)
        );
        // at limit 48 the half accelerating all the way reaches only 2·5 − 0.5 = 9.5
        match HalfProfile::solve((-0.2, -1.0, 0.5), (0.0, 0.0), 48.0) {
            Err(ProfileShortfall::Unreached { natural_peak }) => {
                assert!(close(natural_peak, 9.5, 1e-14))
            }
            other => panic!("{other:?}"),
        }
        // at the natural peak itself the profile exists and accelerates all the way
        let p = HalfProfile::solve((-0.2, -1.0, 0.5), (0.0, 0.0), 9.5).unwrap();
        assert!(close(p.span_rad, 0.2, 1e-12));
    }

    #[test]
    fn eq3_keeps_its_digits_where_the_acceleration_is_tiny() {
        // −α + √(α² + g) would cancel to 0 here; the step is 1/|C4| to first order
        for (c4, a) in [(30.0, 1e-15), (-48.0, 1e-13), (6.0, -1e-14)] {
            let s = one_radian_step(c4, a);
            assert!(close(s, 1.0 / f64::abs(c4), 1e-9), "c4 {c4} a {a}: {s}");
        }
    }

    #[test]
    fn eq3_step_is_the_one_radian_turn_or_shorter() {
        // Eq. (3) takes |C4/Ċ4|, as if rate and acceleration agreed in sign: exact where they
        // do, shorter than the first 1-rad turn (conservative) where they do not
        for (c4, a) in [
            (2.0, 5.0),
            (-3.0, -40.0),
            (6.0, -0.5),
            (-3.0, 40.0),
            (0.1, -7.0),
        ] {
            let s = one_radian_step(c4, a);
            let turn = |t: f64| c4 * t + 0.5 * a * t * t;
            // the first time |θ4 change| = 1, by a fine scan and bisection
            let mut t = 0.0;
            while turn(t + 1e-4).abs() < 1.0 {
                t += 1e-4;
            }
            let (mut lo, mut hi) = (t, t + 1e-4);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if turn(m).abs() < 1.0 {
                    lo = m
                } else {
                    hi = m
                }
            }
            assert!(
                s <= hi * (1.0 + 1e-12),
                "c4 {c4} a {a}: {s} > first turn {hi}"
            );
            if c4 * a > 0.0 {
                assert!(
                    close(turn(s).abs(), 1.0, 1e-12),
                    "c4 {c4} a {a}: turns {}",
                    turn(s)
                );
            }
        }
    }
}
