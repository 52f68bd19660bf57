//! Lower bound on the first positive real root of a truncated power series (Appendix B, Fig. 10).
//!
//! A high-order series `f(x) = f[0] + f[1] x + … + f[p] xᵖ` of a targeted quantity (a joint
//! angle, rate or rate derivative along the path) is treated as a polynomial, and the question
//! is where it first crosses zero on `x ≥ 0`. Newton–Raphson on `f` itself can overshoot the
//! first root or wander near an inflection, so Appendix B applies it to a *lower-bound function*
//! instead:
//!
//! * normalise so that `f[0] ≥ 0` (multiplying every coefficient by `−1` moves no root);
//! * the lower-bound polynomial `f̌` keeps `f[0]`, `f[1]`, `f[2]` and every *negative*
//!   coefficient of order `> 2`, and zeroes every positive one. Hence `f̌(x) ≤ f(x)` for
//!   `x ≥ 0`, and as long as `f̌ > 0` on `[0, r)`, so is `f`: **the first root `r` of `f̌` is a
//!   lower bound on the first positive root of `f`**;
//! * `f_{3:p}(x) = Σ_{i>2} min(f[i], 0) xⁱ` is `≤ 0`, non-increasing and concave on `x ≥ 0`;
//! * the case of Fig. 10 is read off the quadratic part `q(x) = f0 + f1 x + f2 x²` (see
//!   [`BoundCase`]), and each case gives an interval holding exactly one root of the bound
//!   function, on which a safeguarded Newton/bisection iteration finds that root from below.
//!
//! [`t_zero_bound`] is the paper's `tZeroBound`; [`first_root_in`] repeats it with exact
//! re-expansions of a known polynomial, as `findZeroAngleDerivative` repeats it with fresh series
//! expansions along the path.
//!
//! Pure numerics on `f64` slices; nothing here depends on the rest of the crate.

/// Machine epsilon `ε = 2u` of `f64`.
const EPS: f64 = f64::EPSILON;

/// Relative width `(hi − lo)/hi` at which the solver stops: "~1e-15 relative" of the brief,
/// about 4.5 ulps, i.e. as tight as a bracket on an `f64` root can usefully be.
const ROOT_REL_TOL: f64 = 1e-15;

/// Iteration cap of the safeguarded solver. Bisection alone needs at most ~2100 halvings to come
/// down from `f64::MAX` to the smallest subnormal scale plus 53 for the mantissa, so the cap is
/// never the reason the solver stops on finite input; it only guards against a logic slip.
const SOLVER_MAX_ITERS: usize = 2200;

/// Cap on doublings when the upper end of a bracket has to be searched for (case e, or an
/// analytic bound that overflowed): 2100 doublings span the whole `f64` exponent range.
const DOUBLING_MAX: usize = 2100;

/// `first_root_in` stops once `|f(t)| ≤ 1e-14 |f(0)|` (the brief's value tolerance); the final
/// lower-bound step taken from there is then far below the 1e-12 relative accuracy the tests ask.
const VALUE_TOL: f64 = 1e-14;

/// `first_root_in` also stops once a step is below `1e-15` of the accumulated root (relative,
/// so the rule is scale-free; ~4.5 ulps, below which steps no longer change the sum).
const STEP_TOL: f64 = 1e-15;

/// Cap on re-expansions in `first_root_in` before it falls back to sampling. Near a simple root
/// the bound steps converge faster than quadratically (the quadratic part is exact, only dropped
/// higher-order terms err), so a few tens of steps are typical; the cap is generous.
const MAX_STEPS: usize = 1000;

/// Samples of `f` on the remaining interval when the bound iteration gives no root.
const SAMPLES: usize = 64;

/// Most roots [`roots_in`] reports in one interval (its caller, the event search of a trace
/// step, looks for turning points and inflections, a few a step at most); the value is
/// empirical.
const MAX_ROOTS_IN: usize = 8;

/// [`roots_in`] restarts its search this far past a root found, relative to the interval's
/// length `h` (dimensionless): far above the rounding of the root, far below the distance
/// between two events of one step; the value is empirical.
const ROOT_RESTART_REL: f64 = 1e-9;

/// The least interval length the restart of [`ROOT_RESTART_REL`] is taken of (in the unit of
/// the series' parameter), so that an interval shortened to rounding still moves the search
/// past its root; the value is empirical.
const ROOT_RESTART_MIN_SPAN: f64 = 1e-12;

/// Most outward moves of an analytic bracket end by `nudge_nonpositive` (each by
/// [`NUDGE_REL`]): a few ulps in all, as its documentation says; the value is empirical.
const NUDGE_PASSES: usize = 8;

/// One outward move of `nudge_nonpositive`, relative to the bracket end (dimensionless): four
/// machine epsilons, a few ulps.
const NUDGE_REL: f64 = 4.0 * EPS;

/// Safety factor on the rounding bound `(n + 1) ε (|f[0]| + Σ |f[i]| limitⁱ)` of the two
/// sides compared by `certainly_no_root` (dimensionless); the value is empirical.
const NO_ROOT_NOISE_FACTOR: f64 = 4.0;

/// Which case of Fig. 10 applied, read from the quadratic part `q(x) = f0 + f1 x + f2 x²` of the
/// normalised polynomial (`f0 > 0`).
///
/// The classification uses the exact signs of `f1` and `f2`: any threshold for "small" would be
/// scale-dependent, and the root of the bound function is continuous across the boundaries
/// between cases a, b, c and d (only the change to e or [`BoundCase::NoRoot`] is a jump, and that
/// is the paper's own heuristic).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BoundCase {
    /// `f[0] == 0` exactly (or the zero polynomial, an empty slice): the root is at `x = 0`.
    AlreadyZero,
    /// (a) `f1 < 0`, `f2 ≤ 0`: negative slope and curvature. `q` is decreasing on `x ≥ 0`, so is
    /// `f̌ = q + f_{3:p}`; one root in `(0, x_q]`, `x_q` the positive root of `q`. Includes the
    /// linear boundary `f2 = 0` (`x_q = f0/|f1|`).
    A,
    /// (b) `f1 ≥ 0`, `f2 < 0`: `f̌` is concave, rises then falls; exactly one positive root, in
    /// `(0, x_q]` with `x_q` the positive root of `q`. Includes `f1 = 0`.
    B,
    /// (c) `f1 < 0`, `f2 > 0` and `q` has real roots (both then positive): `f̌` decreases up to
    /// the first root `x_q` of `q` (which lies before the parabola's minimum); one root in
    /// `(0, x_q]`. A double root of `q` (discriminant exactly zero) is counted here.
    C,
    /// (d) `f1 < 0`, `f2 > 0`, no real root of `q`: the "2–1 bound" `g(x) = q(min(x, x_m)) +
    /// f_{3:p}(x)` with `x_m = −f1/(2 f2)` the parabola's minimum. `g ≤ f̌ ≤ f`, `g` is
    /// decreasing, and concave beyond `x_m`. If `g(x_m) ≤ 0` the root is in `(0, x_m]`; otherwise
    /// one outward Newton step from `x_m` with slope `g'(x_m) = f_{3:p}'(x_m) < 0` overshoots the
    /// root (concavity) and gives `[x_m, x_u]`.
    ///
    /// Degenerate choice: `f1 = 0` *and* `f2 = 0` (flat quadratic) is put here with `x_m = 0`:
    /// then `g = f0 + f_{3:p} = f̌` exactly, nothing trends up, and `g` is monotone down with one
    /// root. The Newton slope at `x_m = 0` is zero, so the upper end comes from the monomial
    /// bound `x_u = min_k (g_m/|c_k|)^{1/k}` over the negative coefficients `c_k` of `f_{3:p}`
    /// (`g(x) ≤ g_m + c_k xᵏ` for every such `k`), which is also the fallback whenever the
    /// Newton step is unusable (zero or non-finite slope). `x_m` itself is rounded; that moves
    /// `g` off a true lower bound only by `f2 δ²` for a rounding `δ` of `x_m`, second order and
    /// far below the margin by which `t0` is certified.
    D,
    /// (e) `f1 ≥ 0`, `f2 ≥ 0` (not both zero) with `f_{3:p} ≢ 0`: slope and curvature up. The
    /// paper takes this as no root and the caller continues with the next step, so `t0` is
    /// `None`. `f̌` does still have exactly one positive root (convex, then concave and
    /// eventually decreasing); `bracket` locates it (searched by doubling), and
    /// [`first_root_in`] uses that root as a safe advance.
    E,
    /// Provably no root of the bound function, hence of `f`, on `x > 0`: nothing trends down
    /// (`f_{3:p} ≡ 0` with case e's signs, or with case d's, or a constant). Also the answer for
    /// non-finite input (a NaN or an infinity anywhere), and for a bound function whose root
    /// would lie beyond the `f64` range.
    NoRoot,
}

/// The result of [`t_zero_bound`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RootBound {
    /// Which case of Fig. 10 applied.
    pub case: BoundCase,
    /// Lower bound on the first positive real root of `f`: the left end of the final bracket on
    /// the bound function's root, so it never exceeds that root, and hence never exceeds the
    /// first root of `f` whenever `f` has one (`f ≥ f̌ > 0` before the bound's root, so `f` has
    /// none there). `None` when the case says no root (e, [`BoundCase::NoRoot`]): the search
    /// continues with the next step. `Some(0.0)` for [`BoundCase::AlreadyZero`].
    pub t0: Option<f64>,
    /// An interval holding exactly one root of the lower-bound function (`f̌`, or the 2–1 bound
    /// `g` in case d), from which `t0` was found; also given in case e. `None` for
    /// [`BoundCase::AlreadyZero`] and [`BoundCase::NoRoot`].
    pub bracket: Option<(f64, f64)>,
}

/// Appendix B's `tZeroBound`: a lower bound on the first positive real root of
/// `f(x) = f[0] + f[1] x + … + f[n] xⁿ`, `x ≥ 0`.
///
/// `t0 ≤` the bound function's root `≤` the first positive root of `f`: since `f ≥ f̌ ≥ g` on
/// `x ≥ 0` and the bound function is positive up to its first root, `f` cannot have a root
/// below the bound's root, so `t0` is a lower bound on `f`'s first positive root whenever `f`
/// has one. The bound function's root is solved to ~1e-15 relative and `t0` is the
/// left end of the final bracket, where the bound function is *certified* positive (its value
/// exceeds a rigorous bound on the rounding error of its Horner evaluation), so rounding cannot
/// push `t0` past the root either.
///
/// Input handling (each a documented choice):
/// * `f` and `−f` give bit-identical results (the normalisation is an exact sign flip);
/// * `f[0] == 0` (also `-0.0`) or an empty slice → [`BoundCase::AlreadyZero`], `t0 = 0`;
/// * fewer than three coefficients are padded with zeros (a constant is
///   [`BoundCase::NoRoot`]; `f0 + f1 x` is case a for `f1 < 0`, else NoRoot); trailing zeros
///   change nothing;
/// * any NaN or infinite coefficient → [`BoundCase::NoRoot`];
/// * very small coefficients are used with their exact sign; the discriminant is formed as
///   `(|f1| − 2√f0√f2)(|f1| + 2√f0√f2)` (or a `hypot`) so neither it nor the roots of `q`
///   overflow or underflow before the quadratic's scale does. An analytic bracket end that still
///   overflows is replaced by a doubling search for a non-positive value of the bound function.
pub(crate) fn t_zero_bound(f: &[f64]) -> RootBound {
    analyse(f).bound
}

/// The first positive root of the full polynomial `f` on `(0, limit]`, by repeated
/// [`t_zero_bound`].
///
/// This mirrors `findZeroAngleDerivative` of Appendix B on an exactly known polynomial: at the
/// accumulated point `t` (initially 0) the polynomial is re-expanded, `f(t + y)` in `y` (a Taylor
/// shift of the original coefficients, exact for a polynomial; each re-expansion is the "next
/// series expansion" of the paper), its lower bound gives a step `t0` that does not overrun the
/// root, and `t += t0`. The loop stops when `|f(t)| ≤ 1e-14 |f(0)|` (then returning `t` plus
/// that last step), when the step is below `1e-15 t`, or when `f(t)` is within the rounding
/// error of its own evaluation (the sign can no longer be trusted; `t` is returned).
///
/// When the bound gives no step (the paper's "search continues with the next step"), or the
/// step would pass `limit`, `f` is sampled at 64 points of `(t, limit]` and the first sign change
/// is bisected. Two refinements of that rule: in case e the single far root of `f̌` is itself a
/// safe advance (it is `≤` the first root of `f`), so it is taken when it lies within `limit`;
/// and a step that passes `limit` already proves there is no root of `f` before `limit` (up to
/// rounding), so the sampling is only a safety net there. Sampling can miss two roots closer
/// together than the sample spacing; the bound iteration does not (in exact arithmetic every
/// step stays below the first root).
///
/// Returns `Some(0.0)` when `f[0] == 0` (the paper: "the first root is already located"),
/// `None` for `limit < 0`, a NaN `limit`, or a non-finite coefficient.
pub(crate) fn first_root_in(f: &[f64], limit: f64) -> Option<f64> {
    if limit.is_nan() || limit < 0.0 || f.iter().any(|c| !c.is_finite()) {
        return None;
    }
    if f.first().is_none_or(|&c| c == 0.0) {
        return Some(0.0);
    }
    // Trailing zeros change neither the polynomial nor, once trimmed, the rounding bounds.
    let f = &f[..=f.iter().rposition(|&c| c != 0.0).unwrap_or(0)];
    let sign0 = f[0].signum();
    let value0 = f[0].abs();
    let degree = f.len() - 1;
    if certainly_no_root(f, limit) {
        return None;
    }
    let mut t = 0.0;
    for _ in 0..MAX_STEPS {
        let g = if t == 0.0 {
            f.to_vec()
        } else {
            taylor_shift(f, t)
        };
        // Value at `t` in the normalised sign: positive until the first root.
        let value = sign0 * g[0];
        if t > 0.0 {
            // g[0] is Horner's value of f at t (the first pass of the shift), whose error is at
            // most γ_{2n} Σ|f_i| tⁱ ≈ n ε Σ|f_i| tⁱ for degree n (Higham, Eq. (5.3)); below
            // this noise floor the sign of f(t) is not known and no step can be trusted.
            let (_, _, abs_sum) = horner(f, t);
            if value <= (degree + 1) as f64 * EPS * abs_sum {
                return Some(t);
            }
        }
        let analysis = analyse(&g);
        let step = match analysis.bound.case {
            BoundCase::AlreadyZero => return Some(t),
            BoundCase::E => analysis.root,
            _ => analysis.bound.t0,
        };
        let Some(s) = step else {
            return sample_then_bisect(f, t, limit);
        };
        if t + s > limit {
            return sample_then_bisect(f, t, limit);
        }
        let next = t + s;
        if value <= VALUE_TOL * value0 || s <= STEP_TOL * next {
            return Some(next);
        }
        t = next;
    }
    sample_then_bisect(f, t, limit)
}

/// Whether `f` certainly has no root on `[0, limit]`: `|f[0]|` exceeds `Σ_{i≥1} |f[i]| limitⁱ`
/// by more than the rounding of both sides. Most steps of a path hold no event, and this
/// settles them without the bound iteration, which would end in the same `None` (its steps
/// stay below the first root, and there is none before `limit`).
fn certainly_no_root(f: &[f64], limit: f64) -> bool {
    let mut rest = 0.0;
    for &c in f[1..].iter().rev() {
        rest = (rest + c.abs()) * limit;
    }
    let f0 = f[0].abs();
    let noise = NO_ROOT_NOISE_FACTOR * (f.len() + 1) as f64 * EPS * (f0 + rest);
    rest.is_finite() && f0 - rest > noise
}

/// Everything [`t_zero_bound`] works out, including the root of the bound function in case e
/// (which the public result withholds as `t0 = None`).
struct Analysis {
    bound: RootBound,
    /// Certified lower end of the final bracket on the bound function's root (cases a–e).
    root: Option<f64>,
}

impl Analysis {
    fn no_root() -> Self {
        Analysis {
            bound: RootBound {
                case: BoundCase::NoRoot,
                t0: None,
                bracket: None,
            },
            root: None,
        }
    }

    fn with_root(case: BoundCase, func: &BoundFn, lo: f64, hi: f64) -> Self {
        let hi = nudge_nonpositive(func, hi);
        let root = solve(func, lo, hi);
        Analysis {
            bound: RootBound {
                case,
                t0: if case == BoundCase::E {
                    None
                } else {
                    Some(root)
                },
                bracket: Some((lo, hi)),
            },
            root: Some(root),
        }
    }
}

/// The lower-bound function: `f̌` (coefficients `c`), or in case d the 2–1 bound with the
/// quadratic frozen beyond `x_m`.
#[derive(Clone, Debug)]
struct BoundFn {
    /// `f̌`'s coefficients, at least three: `f0, f1, f2, min(f3, 0), …`.
    full: Vec<f64>,
    /// `f_{3:p}`: `full` with the first three entries zeroed (only used in case d).
    tail: Vec<f64>,
    /// `Some(x_m)` for the 2–1 bound of case d.
    x_m: Option<f64>,
    /// Rounding-error factor of [`BoundFn::eval`], see there.
    err_factor: f64,
}

impl BoundFn {
    fn new(full: Vec<f64>, x_m: Option<f64>) -> Self {
        let mut tail = full.clone();
        tail[..3].fill(0.0);
        let degree = full.iter().rposition(|&c| c != 0.0).unwrap_or(0);
        let err_factor = (degree + 3) as f64 * EPS;
        BoundFn {
            full,
            tail,
            x_m,
            err_factor,
        }
    }

    /// Value, derivative and a rigorous bound on the rounding error of the value at `x ≥ 0`.
    ///
    /// Horner's error for degree `n` is at most `γ_{2n} Σ|c_i| xⁱ`, `γ_m = mu/(1 − mu)`,
    /// `u = ε/2` (Higham, *Accuracy and Stability of Numerical Algorithms*, Eq. (5.3)); leading
    /// zero coefficients add no error. The 2–1 bound adds the quadratic's `γ_4` term and one
    /// addition, at most `γ_{2n+1}` overall. The factor used, `(n + 3) ε = (2n + 6) u`, exceeds
    /// that by `5u` relative to the sum, which also covers the rounding (`≤ γ_n`) of the computed
    /// `Σ|c_i| xⁱ`. It is kept this tight because it sets how far below the root `t0` stops:
    /// about this bound divided by the slope.
    fn eval(&self, x: f64) -> (f64, f64, f64) {
        let k = self.err_factor;
        match self.x_m {
            None => {
                let (v, d, a) = horner(&self.full, x);
                (v, d, k * a)
            }
            Some(x_m) => {
                let (vq, dq, aq) = horner(&self.full[..3], x.min(x_m));
                let dq = if x < x_m { dq } else { 0.0 };
                let (vt, dt, at) = horner(&self.tail, x);
                (vq + vt, dq + dt, k * (aq + at))
            }
        }
    }

    /// The value is certainly positive (exceeds its rounding-error bound).
    fn certainly_positive(&self, x: f64) -> bool {
        let (v, _, e) = self.eval(x);
        v > e
    }
}

/// The roots in `(0, h]` of the polynomial `f`, root by root with [`first_root_in`], each
/// search restarted just past the previous root (at most `MAX_ROOTS_IN`, 8).
pub(crate) fn roots_in(f: &[f64], h: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut base = 0.0;
    let mut g = f.to_vec();
    for _ in 0..MAX_ROOTS_IN {
        match first_root_in(&g, h - base) {
            Some(r) if r > 0.0 => {
                base += r;
                out.push(base);
                // continue just past this root
                let nudge = ROOT_RESTART_REL * h.max(ROOT_RESTART_MIN_SPAN);
                base += nudge;
                if base >= h {
                    break;
                }
                g = taylor_shift(f, base);
            }
            _ => break,
        }
    }
    out
}

/// Value, derivative and `Σ|c_i| xⁱ` of the polynomial `c` at `x ≥ 0` (Horner).
fn horner(c: &[f64], x: f64) -> (f64, f64, f64) {
    let (mut v, mut d, mut a) = (0.0, 0.0, 0.0);
    for &ci in c.iter().rev() {
        d = d * x + v;
        v = v * x + ci;
        a = a * x + ci.abs();
    }
    (v, d, a)
}

/// Coefficients of `f(a + y)` in `y` (repeated synthetic division; exact up to rounding).
fn taylor_shift(f: &[f64], a: f64) -> Vec<f64> {
    let mut g = f.to_vec();
    let n = g.len();
    for i in 0..n {
        for k in (i..n.saturating_sub(1)).rev() {
            g[k] += a * g[k + 1];
        }
    }
    g
}

/// `min_k (level/|c_k|)^{1/k}` over the negative tail coefficients: at that `x`,
/// `level + c_k xᵏ ≤ 0` for the minimising `k`, hence any function `≤ level + f_{3:p}(x)` is
/// `≤ 0` there. `None` without a negative tail coefficient.
fn monomial_bound(level: f64, tail: &[f64]) -> Option<f64> {
    tail.iter()
        .enumerate()
        .filter(|&(_, &c)| c < 0.0)
        .map(|(k, &c)| (level / -c).powf(1.0 / k as f64))
        .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.min(x))))
}

/// Doubling search from `start` for the first point where `func ≤ 0`; returns `(last point with
/// func > 0 (or `lo`), first point with func ≤ 0)`, `None` if the `f64` range runs out.
fn doubling_bracket(func: &BoundFn, lo: f64, start: f64) -> Option<(f64, f64)> {
    let mut prev = lo;
    let mut h = if start > lo && start.is_finite() {
        start
    } else if lo > 0.0 {
        2.0 * lo
    } else {
        1.0
    };
    for _ in 0..DOUBLING_MAX {
        if !h.is_finite() {
            return None;
        }
        if func.eval(h).0 <= 0.0 {
            return Some((prev, h));
        }
        prev = h;
        h *= 2.0;
    }
    None
}

/// Move an analytic upper end a few ulps outward when rounding left the bound function barely
/// positive there (e.g. `q(x_q)` of a quadratic bound). Every case's bound function stays
/// non-increasing a few ulps past its bracket end (a, b, d: everywhere beyond the root; c: up to
/// the parabola's minimum, which lies beyond `x_q` unless `q` has a double root), so this does
/// not admit a second root.
fn nudge_nonpositive(func: &BoundFn, hi: f64) -> f64 {
    let mut h = hi;
    for _ in 0..NUDGE_PASSES {
        if func.eval(h).0 <= 0.0 {
            return h;
        }
        let next = h * (1.0 + NUDGE_REL);
        if !next.is_finite() {
            break;
        }
        h = next;
    }
    hi
}

/// Safeguarded Newton/bisection for the root of `func` in `[lo0, hi0]`, where `func` is positive
/// on `[0, r)` and non-positive on `[r, hi0]`. Returns the left end of the final bracket, a point
/// where `func` is certified positive, hence `< r` (or 0, where `func = f0 > 0` exactly).
fn solve(func: &BoundFn, lo0: f64, hi0: f64) -> f64 {
    // 0 is always certified: func(0) = f0 > 0, evaluated exactly.
    let mut lo = if lo0 > 0.0 && func.certainly_positive(lo0) {
        lo0
    } else {
        0.0
    };
    let mut hi = hi0;
    let mut x = lo;
    let (mut v, mut d, _) = func.eval(x);
    let mut last_step = hi - lo;
    for _ in 0..SOLVER_MAX_ITERS {
        if hi - lo <= ROOT_REL_TOL * hi {
            break;
        }
        let newton = x - v / d;
        let mid = lo + 0.5 * (hi - lo);
        // Newton while it stays strictly inside the bracket and converges at least as fast as
        // bisection would (the classic rtsafe rule); bisection otherwise.
        let next = if d != 0.0
            && newton.is_finite()
            && newton > lo
            && newton < hi
            && 2.0 * (newton - x).abs() <= last_step.abs()
        {
            newton
        } else {
            mid
        };
        if next <= lo || next >= hi {
            // No representable point left strictly inside the bracket.
            break;
        }
        last_step = next - x;
        x = next;
        let (vx, dx, ex) = func.eval(x);
        v = vx;
        d = dx;
        if vx > ex {
            lo = x;
        } else {
            hi = x;
        }
    }
    lo
}

/// Evaluate `f` in double precision (Horner).
fn value(f: &[f64], x: f64) -> f64 {
    horner(f, x).0
}

/// Sample `f` on `(from, limit]` at 64 points, bisect the first sign change against `f(from)`;
/// returns the left end of the final bisection bracket.
fn sample_then_bisect(f: &[f64], from: f64, limit: f64) -> Option<f64> {
    if limit <= from {
        return None;
    }
    let s = value(f, from).signum();
    if s == 0.0 {
        return Some(from);
    }
    let mut a = from;
    for k in 1..=SAMPLES {
        let b = if k == SAMPLES {
            limit
        } else {
            from + (limit - from) * (k as f64 / SAMPLES as f64)
        };
        if s * value(f, b) <= 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..SOLVER_MAX_ITERS {
                let mid = lo + 0.5 * (hi - lo);
                if hi - lo <= ROOT_REL_TOL * hi || mid <= lo || mid >= hi {
                    break;
                }
                if s * value(f, mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(lo);
        }
        a = b;
    }
    None
}

/// The case analysis of Appendix B.
fn analyse(f: &[f64]) -> Analysis {
    if f.iter().any(|c| !c.is_finite()) {
        return Analysis::no_root();
    }
    if f.first().is_none_or(|&c| c == 0.0) {
        return Analysis {
            bound: RootBound {
                case: BoundCase::AlreadyZero,
                t0: Some(0.0),
                bracket: None,
            },
            root: Some(0.0),
        };
    }
    let sign = if f[0] < 0.0 { -1.0 } else { 1.0 };
    let mut c: Vec<f64> = f.iter().map(|&x| sign * x).collect();
    if c.len() < 3 {
        c.resize(3, 0.0);
    }
    let (f0, f1, f2) = (c[0], c[1], c[2]);
    for ci in c.iter_mut().skip(3) {
        if *ci > 0.0 {
            *ci = 0.0;
        }
    }
    while c.len() > 3 && c[c.len() - 1] == 0.0 {
        c.pop();
    }
    let has_tail = c.iter().skip(3).any(|&x| x < 0.0);
    let tail_only: Vec<f64> = c
        .iter()
        .enumerate()
        .map(|(i, &x)| if i < 3 { 0.0 } else { x })
        .collect();

    if f1 < 0.0 && f2 <= 0.0 {
        // (a) q decreasing on x ≥ 0; positive root f0/Q with Q = (|f1| + √disc)/2,
        // disc = f1² + 4 f0 |f2| (stable form: no cancellation).
        let sd = f1.hypot(2.0 * f0.sqrt() * (-f2).sqrt());
        let x_q = f0 / (0.5 * (-f1 + sd));
        return bracketed(
            BoundCase::A,
            BoundFn::new(c, None),
            0.0,
            x_q,
            f0,
            &tail_only,
        );
    }
    if f1 >= 0.0 && f2 < 0.0 {
        // (b) positive root of the downward parabola: (f1 + √(f1² + 4 f0 |f2|)) / (2|f2|).
        let sd = f1.hypot(2.0 * f0.sqrt() * (-f2).sqrt());
        let x_q = 0.5 * (f1 + sd) / -f2;
        return bracketed(
            BoundCase::B,
            BoundFn::new(c, None),
            0.0,
            x_q,
            f0,
            &tail_only,
        );
    }
    if f1 < 0.0 && f2 > 0.0 {
        let s = 2.0 * f0.sqrt() * f2.sqrt();
        if -f1 >= s {
            // (c) first (smaller) root f0/Q, Q = (|f1| + √disc)/2, disc = (|f1|−s)(|f1|+s).
            let sd = (-f1 - s).sqrt() * (-f1 + s).sqrt();
            let x_q = f0 / (0.5 * (-f1 + sd));
            return bracketed(
                BoundCase::C,
                BoundFn::new(c, None),
                0.0,
                x_q,
                f0,
                &tail_only,
            );
        }
        return two_one_bound(c, f0, f1, f2, has_tail, &tail_only);
    }
    if f1 == 0.0 && f2 == 0.0 {
        // Degenerate (d) with the minimum at the origin: g = f0 + f_{3:p} = f̌.
        return two_one_bound(c, f0, f1, f2, has_tail, &tail_only);
    }
    // (e) f1 ≥ 0, f2 ≥ 0, not both zero.
    if !has_tail {
        // q > 0 for x ≥ 0 and f ≥ q: no root at all.
        return Analysis::no_root();
    }
    let func = BoundFn::new(c, None);
    let start = monomial_bound(f0, &tail_only);
    match start.and_then(|s| doubling_bracket(&func, 0.0, s)) {
        Some((lo, hi)) => Analysis::with_root(BoundCase::E, &func, lo, hi),
        None => Analysis {
            bound: RootBound {
                case: BoundCase::E,
                t0: None,
                bracket: None,
            },
            root: None,
        },
    }
}

/// Cases a–c: the bracket `(lo, hi]` from the quadratic, with a doubling search when the
/// analytic end overflowed.
fn bracketed(
    case: BoundCase,
    func: BoundFn,
    lo: f64,
    hi: f64,
    level: f64,
    tail: &[f64],
) -> Analysis {
    if hi.is_finite() && hi > lo {
        return Analysis::with_root(case, &func, lo, hi);
    }
    let start = monomial_bound(level, tail).unwrap_or(1.0);
    match doubling_bracket(&func, lo, start) {
        Some((a, b)) => Analysis::with_root(case, &func, a, b),
        None => Analysis {
            bound: RootBound {
                case,
                t0: None,
                bracket: None,
            },
            root: None,
        },
    }
}

/// Case d, the "2–1 bound".
fn two_one_bound(c: Vec<f64>, f0: f64, f1: f64, f2: f64, has_tail: bool, tail: &[f64]) -> Analysis {
    if !has_tail {
        // g = q(min(x, x_m)) ≥ q(x_m) > 0: nothing trends down, and f ≥ q > 0.
        return Analysis::no_root();
    }
    // Parabola's minimum; 0 for the flat quadratic f1 = f2 = 0.
    let x_m = if f2 > 0.0 { -f1 / (2.0 * f2) } else { 0.0 };
    if !x_m.is_finite() {
        // Minimum beyond the f64 range: g = f̌ on every representable x.
        let func = BoundFn::new(c, None);
        return bracketed(BoundCase::D, func, 0.0, f64::INFINITY, f0, tail);
    }
    let func = BoundFn::new(c, Some(x_m));
    let (g_m, slope, _) = func.eval(x_m);
    if g_m <= 0.0 {
        return Analysis::with_root(BoundCase::D, &func, 0.0, x_m);
    }
    // q(x_m) = f0 + f1 x_m / 2 (since f2 x_m² = −f1 x_m / 2).
    let q_m = f0 + 0.5 * f1 * x_m;
    let newton = x_m + g_m / -slope;
    let x_u = if slope < 0.0 && newton.is_finite() && newton > x_m {
        newton
    } else {
        match monomial_bound(q_m, tail) {
            Some(x) if x.is_finite() => x.max(x_m),
            _ => f64::INFINITY,
        }
    };
    if x_u.is_finite() {
        Analysis::with_root(BoundCase::D, &func, x_m, x_u)
    } else {
        match doubling_bracket(&func, x_m, 2.0 * x_m.max(1.0)) {
            Some((a, b)) => Analysis::with_root(BoundCase::D, &func, a, b),
            None => Analysis {
                bound: RootBound {
                    case: BoundCase::D,
                    t0: None,
                    bracket: None,
                },
                root: None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coefficients of `scale · Π (x − r)`.
    fn from_roots(scale: f64, roots: &[f64]) -> Vec<f64> {
        let mut c = vec![scale];
        for &r in roots {
            let mut next = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                next[i + 1] += ci;
                next[i] -= r * ci;
            }
            c = next;
        }
        c
    }

    /// Product of two polynomials.
    fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut c = vec![0.0; a.len() + b.len() - 1];
        for (i, &x) in a.iter().enumerate() {
            for (j, &y) in b.iter().enumerate() {
                c[i + j] += x * y;
            }
        }
        c
    }

    fn neg(f: &[f64]) -> Vec<f64> {
        f.iter().map(|&x| -x).collect()
    }

    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        let p = a * b;
        (p, a.mul_add(b, -p))
    }

    /// Compensated Horner (Graillat–Langlois–Louvet): `f(x)` as if in twice the working
    /// precision, with the rigorous error bound `u|f(x)| + γ_{2n}² Σ|f_i| xⁱ`. Returns the value
    /// and that bound's second term (doubled, so the sign test below is conservative).
    fn comp_horner(f: &[f64], x: f64) -> (f64, f64) {
        let n = f.len() - 1;
        let mut s = f[n];
        let mut r = 0.0;
        for &c in f[..n].iter().rev() {
            let (p, pi) = two_prod(s, x);
            let (s2, sigma) = two_sum(p, c);
            s = s2;
            r = r * x + (pi + sigma);
        }
        let g = 2.0 * n as f64 * EPS; // γ_{2n} ≈ 2n u, doubled
        (s + r, 2.0 * g * g * horner(f, x).2)
    }

    /// `f(x) > 0` in the sign that makes `f(0) > 0`, certified by compensated Horner: this is
    /// the exact-arithmetic test that `x` lies before the first root (given `x` below the
    /// second root).
    fn certainly_before_root(f: &[f64], x: f64) -> bool {
        let (v, e) = comp_horner(f, x);
        f[0].signum() * v > e
    }

    /// Number of sign changes of the bound function sampled on `[lo, hi]`, skipping samples
    /// whose sign is within the evaluation's rounding bound.
    fn sign_changes(func: &BoundFn, lo: f64, hi: f64, samples: usize) -> usize {
        let mut last: Option<bool> = None;
        let mut changes = 0;
        for k in 0..=samples {
            let x = if k == samples {
                hi
            } else {
                lo + (hi - lo) * (k as f64 / samples as f64)
            };
            let (v, _, e) = func.eval(x);
            if v.abs() <= e && k != samples {
                continue;
            }
            let pos = v > 0.0;
            if let Some(p) = last {
                if p != pos {
                    changes += 1;
                }
            }
            last = Some(pos);
        }
        changes
    }

    /// The bound function `t_zero_bound` used (rebuilt through the internal analysis).
    fn bound_fn(f: &[f64]) -> BoundFn {
        let sign = if f[0] < 0.0 { -1.0 } else { 1.0 };
        let mut c: Vec<f64> = f.iter().map(|&x| sign * x).collect();
        c.resize(c.len().max(3), 0.0);
        let (f1, f2) = (c[1], c[2]);
        for ci in c.iter_mut().skip(3) {
            if *ci > 0.0 {
                *ci = 0.0;
            }
        }
        let case = t_zero_bound(f).case;
        let x_m = (case == BoundCase::D).then(|| if f2 > 0.0 { -f1 / (2.0 * f2) } else { 0.0 });
        BoundFn::new(c, x_m)
    }

    /// Deterministic 64-bit LCG (Knuth's MMIX constants), top 53 bits as a uniform in [0, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next_u64(&mut self) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            self.0
        }
        fn uniform(&mut self) -> f64 {
            (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Checks every case test makes: the expected case, `t0` before the first root `r`
    /// (certified in twice the working precision) and within `rel` of the bound's analytic root
    /// `expect` when given, one sign change in the bracket, `−f` identical.
    fn check(f: &[f64], case: BoundCase, r: Option<f64>, expect: Option<f64>) -> RootBound {
        let b = t_zero_bound(f);
        assert_eq!(b.case, case, "case of {f:?}: {b:?}");
        assert_eq!(t_zero_bound(&neg(f)), b, "f and -f differ for {f:?}");
        if let (Some(t0), Some(r)) = (b.t0, r) {
            assert!(t0 >= 0.0 && t0 <= r, "t0 {t0} beyond root {r} for {f:?}");
            assert!(
                t0 == 0.0 || certainly_before_root(f, t0),
                "{f:?}: f(t0) not > 0"
            );
        }
        if let (Some(t0), Some(e)) = (b.t0, expect) {
            // The solver brackets to 1e-15 relative and t0 is the bracket's left end; 4e-15
            // allows for the rounding of the analytic reference value itself.
            assert!(
                (t0 - e).abs() <= 4e-15 * e,
                "t0 {t0} vs bound root {e} for {f:?}"
            );
            assert!(t0 <= e, "t0 {t0} above the bound function's root {e}");
        }
        if let Some((lo, hi)) = b.bracket {
            let func = bound_fn(f);
            assert!(lo < hi, "{b:?}");
            assert_eq!(
                sign_changes(&func, lo, hi, 4000),
                1,
                "bracket {b:?} of {f:?}"
            );
        }
        b
    }

    #[test]
    fn case_a_with_kept_and_dropped_cubic() {
        // −(x−1)(x+2)(x+3) = 6 − x − 4x² − x³: f̌ = f (cubic negative, kept), root 1.
        let f = neg(&from_roots(1.0, &[1.0, -2.0, -3.0]));
        assert_eq!(f, vec![6.0, -1.0, -4.0, -1.0]);
        check(&f, BoundCase::A, Some(1.0), Some(1.0));
        // (x−1)(x+2)(x−3) = 6 − 5x − 2x² + x³: the +x³ is dropped, f̌ = q with root
        // (−5 + √73)/4 ≈ 0.886 < 1.
        let f = from_roots(1.0, &[1.0, -2.0, 3.0]);
        assert_eq!(f, vec![6.0, -5.0, -2.0, 1.0]);
        let b = check(
            &f,
            BoundCase::A,
            Some(1.0),
            Some((73f64.sqrt() - 5.0) / 4.0),
        );
        assert_eq!(b.bracket.unwrap().0, 0.0);
    }

    #[test]
    fn case_a_linear_boundary() {
        // f2 = 0, f1 < 0: the linear polynomial 2 − x, root 2 (and with a kept cubic).
        check(&[2.0, -1.0], BoundCase::A, Some(2.0), Some(2.0));
        check(&[2.0, -1.0, 0.0, 0.0], BoundCase::A, Some(2.0), Some(2.0));
        // (x−1)(x−4)(x+5) = 20 − 21x + x³ (f2 = 0); +x³ dropped, f̌ = 20 − 21x.
        let f = from_roots(1.0, &[1.0, 4.0, -5.0]);
        assert_eq!(f, vec![20.0, -21.0, 0.0, 1.0]);
        check(&f, BoundCase::A, Some(1.0), Some(20.0 / 21.0));
    }

    #[test]
    fn case_b() {
        // −(x−1)(x+1)(x+2) = 2 + x − 2x² − x³: rises, then falls through 1; f̌ = f.
        let f = neg(&from_roots(1.0, &[1.0, -1.0, -2.0]));
        assert_eq!(f, vec![2.0, 1.0, -2.0, -1.0]);
        let b = check(&f, BoundCase::B, Some(1.0), Some(1.0));
        // Upper end: positive root of 2 + x − 2x², (1 + √17)/4.
        let hi = b.bracket.unwrap().1;
        assert!((hi - (1.0 + 17f64.sqrt()) / 4.0).abs() <= 1e-15 * hi);
        // f1 = 0 belongs to b: 1 − x² + 2x³ → f̌ = 1 − x², root 1 (f's root is later).
        check(&[1.0, 0.0, -1.0, 2.0], BoundCase::B, None, Some(1.0));
    }

    #[test]
    fn case_c() {
        // (x−1)(x−2)(x+4) = 8 − 10x + x² + x³: disc 68 > 0, +x³ dropped, f̌ = q, first root
        // 5 − √17 ≈ 0.877.
        let f = from_roots(1.0, &[1.0, 2.0, -4.0]);
        assert_eq!(f, vec![8.0, -10.0, 1.0, 1.0]);
        check(&f, BoundCase::C, Some(1.0), Some(5.0 - 17f64.sqrt()));
        // (1−x)(1−x/5)(1−x/6): f1 < 0, f2 > 0, disc > 0, negative cubic kept: f̌ = f, root 1.
        let f = from_roots(-1.0 / 30.0, &[1.0, 5.0, 6.0]);
        assert!(f[1] < 0.0 && f[2] > 0.0 && f[3] < 0.0);
        let b = check(&f, BoundCase::C, Some(1.0), None);
        // The stored coefficients are rounded (1/30 etc.), so 1 is their root only to within
        // the root's condition number, 2·(6/4)·(7/5) = 4.2, times γ_6 ≈ 6.7e-16; t0 stops short
        // of it by at most the certification band (≈ 9ε Σ|f_i| / |f'(1)| ≈ 7e-15). 2e-14 covers
        // both with margin.
        assert!((1.0 - b.t0.unwrap()).abs() <= 2e-14, "{b:?}");
        // Double root of q: (1 − x)² = 1 − 2x + x² (exact discriminant 0) with −x³.
        check(&[1.0, -2.0, 1.0, -1.0], BoundCase::C, None, None);
    }

    #[test]
    fn case_d_root_before_minimum() {
        // 1 − x + x² − 10x³: q has no real root, x_m = 1/2, g(x_m) = 3/4 − 10/8 < 0; on
        // (0, x_m] g = f̌ = f, so t0 is f's own root.
        let f = [1.0, -1.0, 1.0, -10.0];
        let b = check(&f, BoundCase::D, None, None);
        assert_eq!(b.bracket, Some((0.0, 0.5)));
        let r = first_root_in(&f, 1.0).unwrap();
        let t0 = b.t0.unwrap();
        assert!(t0 <= r && (r - t0) <= 1e-14 * r, "{t0} vs {r}");
        assert!(certainly_before_root(&f, t0));
    }

    #[test]
    fn case_d_newton_outward_step() {
        // 1 − x + x² − 2x³: x_m = 1/2, g(x_m) = 3/4 − 1/4 = 1/2 > 0, slope f_{3:p}'(x_m) = −3/2,
        // Newton end x_u = 1/2 + 1/3 = 5/6. Beyond x_m, g = 3/4 − 2x³, root (3/8)^{1/3}.
        let f = [1.0, -1.0, 1.0, -2.0];
        let b = check(&f, BoundCase::D, None, Some(0.375f64.cbrt()));
        let (lo, hi) = b.bracket.unwrap();
        assert_eq!(lo, 0.5);
        assert!((hi - 5.0 / 6.0).abs() <= 1e-15);
        // f's own first root (≈ 0.74) lies beyond the bound's.
        let r = first_root_in(&f, 1.0).unwrap();
        assert!(b.t0.unwrap() < r && certainly_before_root(&f, b.t0.unwrap()));
        // From roots: (1 − x/0.9)(1 + 0.5x + x²), the quadratic factor with complex roots.
        // q part 1 − 0.611x + 0.444x² has no real root; x_m ≈ 0.69, g(x_m) ≈ 0.43 > 0.
        let f = mul(&from_roots(-1.0 / 0.9, &[0.9]), &[1.0, 0.5, 1.0]);
        let b = check(&f, BoundCase::D, Some(0.9), None);
        assert!(b.bracket.unwrap().0 > 0.0, "g(x_m) > 0 expected: {b:?}");
        let r = first_root_in(&f, 2.0).unwrap();
        assert!((r - 0.9).abs() <= 1e-14, "{r}");
    }

    #[test]
    fn case_d_flat_quadratic() {
        // f1 = f2 = 0: g = 1 − x³ = f, root 1; the upper end is the monomial bound (1/1)^{1/3}.
        let b = check(&[1.0, 0.0, 0.0, -1.0], BoundCase::D, Some(1.0), Some(1.0));
        assert_eq!(b.bracket, Some((0.0, 1.0)));
        // 2 + 0x + 0x² − x⁴ + x⁵: the +x⁵ dropped, root 2^{1/4}.
        check(
            &[2.0, 0.0, 0.0, 0.0, -1.0, 1.0],
            BoundCase::D,
            None,
            Some(2f64.powf(0.25)),
        );
    }

    #[test]
    fn case_e_no_root_taken_but_bracketed() {
        // 1 + x + x² − x³: slope and curvature up; the paper stops. f̌ = f has one positive root,
        // the tribonacci constant 1.839286755214161…
        let tribonacci = 1.839_286_755_214_161;
        let f = [1.0, 1.0, 1.0, -1.0];
        let b = check(&f, BoundCase::E, None, None);
        assert_eq!(b.t0, None);
        let (lo, hi) = b.bracket.unwrap();
        assert!(lo < tribonacci && tribonacci < hi);
        // first_root_in continues the search; 4e-15 covers the reference constant's rounding.
        let r = first_root_in(&f, 3.0).unwrap();
        assert!((r - tribonacci).abs() <= 4e-15 * tribonacci, "{r}");
        assert_eq!(first_root_in(&f, 1.5), None);
        // f1 > 0, f2 = 0 is e as well.
        check(&[1.0, 1.0, 0.0, -1.0], BoundCase::E, None, None);
    }

    #[test]
    fn no_root_cases() {
        // 1 + x² + x⁴: nothing trends down (x⁴ dropped, q > 0).
        let f = [1.0, 0.0, 1.0, 0.0, 1.0];
        let b = check(&f, BoundCase::NoRoot, None, None);
        assert_eq!((b.t0, b.bracket), (None, None));
        assert_eq!(first_root_in(&f, 100.0), None);
        // d's signs with f_{3:p} ≡ 0: 1 − x + x² + x⁴.
        check(&[1.0, -1.0, 1.0, 0.0, 1.0], BoundCase::NoRoot, None, None);
        assert_eq!(first_root_in(&[1.0, -1.0, 1.0, 0.0, 1.0], 100.0), None);
        // Constants and a rising line.
        check(&[3.0], BoundCase::NoRoot, None, None);
        check(&[-3.0, 0.0, 0.0], BoundCase::NoRoot, None, None);
        check(&[2.0, 1.0], BoundCase::NoRoot, None, None);
        // Non-finite input.
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(t_zero_bound(&[1.0, bad, -1.0]).case, BoundCase::NoRoot);
            assert_eq!(t_zero_bound(&[bad, -1.0]).case, BoundCase::NoRoot);
            assert_eq!(first_root_in(&[1.0, -1.0, bad], 2.0), None);
        }
    }

    #[test]
    fn already_zero() {
        for f in [&[0.0, 1.0, -1.0][..], &[-0.0, -1.0], &[]] {
            let b = t_zero_bound(f);
            assert_eq!(
                b,
                RootBound {
                    case: BoundCase::AlreadyZero,
                    t0: Some(0.0),
                    bracket: None
                }
            );
            assert_eq!(first_root_in(f, 1.0), Some(0.0));
        }
    }

    #[test]
    fn trailing_zeros_and_padding_change_nothing() {
        let f = [6.0, -1.0, -4.0, -1.0];
        let padded = [6.0, -1.0, -4.0, -1.0, 0.0, 0.0, 0.0];
        assert_eq!(t_zero_bound(&f), t_zero_bound(&padded));
        assert_eq!(first_root_in(&f, 2.0), first_root_in(&padded, 2.0));
        assert_eq!(t_zero_bound(&[2.0, -1.0]), t_zero_bound(&[2.0, -1.0, 0.0]));
    }

    #[test]
    fn tiny_and_huge_coefficients() {
        // Tiny f2 > 0 with f1 < 0: case c, first root → f0/|f1| = 1 as f2 → 0. The deviation of
        // the root from 1 is ~f2 ≤ 1e-300, far below an ulp.
        for f2 in [1e-300, 5e-324] {
            check(&[1.0, -1.0, f2], BoundCase::C, Some(1.0), Some(1.0));
        }
        // Tiny f1 < 0 and f2 > 0 where f1² underflows: the discriminant form keeps this d.
        check(&[1.0, -1e-200, 1e-200, 0.0], BoundCase::NoRoot, None, None);
        check(&[1.0, -1e-200, 1e-200, -1.0], BoundCase::D, Some(1.0), None);
        // Powers of two rescale every operation exactly: identical bounds.
        let f = from_roots(1.0, &[1.0, 2.0, -4.0, 7.0]);
        let base = t_zero_bound(&f);
        for k in [-600, 600] {
            let s = 2f64.powi(k);
            let scaled: Vec<f64> = f.iter().map(|&x| x * s).collect();
            assert_eq!(t_zero_bound(&scaled), base, "scale 2^{k}");
            // x → x/4: roots ×4, again exact in binary.
            let stretched: Vec<f64> = f
                .iter()
                .enumerate()
                .map(|(i, &x)| x * s * 0.25f64.powi(i as i32))
                .collect();
            let b = t_zero_bound(&stretched);
            assert_eq!(b.t0.map(|t| t / 4.0), base.t0, "stretch at scale 2^{k}");
        }
    }

    #[test]
    fn first_root_beyond_limit() {
        // (x−2)(x+1)(x+3): root 2.
        let f = from_roots(1.0, &[2.0, -1.0, -3.0]);
        assert_eq!(first_root_in(&f, 1.5), None);
        assert_eq!(first_root_in(&f, 1.999), None);
        let r = first_root_in(&f, 2.5).unwrap();
        // Well-conditioned simple root: 1e-14 absolute is ~45 ulps of 2.
        assert!((r - 2.0).abs() <= 1e-14, "{r}");
        // Limit exactly at the root.
        let r = first_root_in(&f, 2.0).unwrap();
        assert!((r - 2.0).abs() <= 1e-14, "{r}");
        assert_eq!(first_root_in(&f, -1.0), None);
        assert_eq!(first_root_in(&f, f64::NAN), None);
        // Two close roots (a dip) with a negative third: found by the bound iteration.
        let f = from_roots(1.0, &[1.0, 1.001, -3.0]);
        let r = first_root_in(&f, 10.0).unwrap();
        // Condition number of the root 1 here is ~2·(2.001/0.001)·1 ≈ 4e3, so ~1e-12
        // relative is what the coefficients themselves determine.
        assert!((r - 1.0).abs() <= 1e-11, "{r}");
    }

    #[test]
    fn the_no_root_shortcut_never_hides_a_root() {
        let mut rng = Lcg(0x005e_ed0f_0007);
        let mut settled = 0;
        for _ in 0..20_000 {
            let (f, _roots, first) = random_poly(&mut rng);
            let limit = 20.0 * rng.uniform() * rng.uniform();
            if super::certainly_no_root(&f, limit) {
                settled += 1;
                assert!(first.is_none_or(|r| r > limit), "{f:?} on [0, {limit}]");
            }
        }
        // it must also fire: short limits before a root are the common case on a path
        assert!(settled > 1000, "only {settled} settled");
        // exactly at a root, and just past it, it does not fire
        assert!(!super::certainly_no_root(&[-1.0, 1.0], 1.0));
        assert!(!super::certainly_no_root(&[-1.0, 1.0], 1.0 - 1e-15));
        assert!(super::certainly_no_root(&[-1.0, 1.0], 0.999));
    }

    /// `2 Π_{j≠*} (r + |r_j|)/|r − r_j|`: the relative condition number of the root `r` of
    /// `scale Π(x − r_j)` under relative perturbations of the coefficients of
    /// `|scale| Π(x + |r_j|)` (which bound the rounding of both the product expansion and of
    /// Horner's evaluation, Higham §5.1).
    fn condition(roots: &[f64], r: f64) -> f64 {
        let mut k = 2.0;
        for &rj in roots {
            if rj != r {
                k *= (r + rj.abs()) / (r - rj).abs();
            }
        }
        k
    }

    /// Random polynomial `scale Π(x − r_j)`, degree 3..=10, real roots of either sign with
    /// magnitude in [0.1, 10], scale ±10^[−3, 3]. Polynomials whose first positive root has
    /// condition number above 100 are redrawn: with `γ_{2n} ≤ 20u ≈ 2.2e-15` the root's
    /// rounding-determined uncertainty is then ≤ 100 · 2.2e-15 · (a few) < 1e-12, the
    /// accuracy the tests demand.
    fn random_poly(rng: &mut Lcg) -> (Vec<f64>, Vec<f64>, Option<f64>) {
        loop {
            let deg = 3 + (rng.next_u64() % 8) as usize;
            let roots: Vec<f64> = (0..deg)
                .map(|_| {
                    let m = 0.1 + 9.9 * rng.uniform();
                    if rng.uniform() < 0.5 {
                        -m
                    } else {
                        m
                    }
                })
                .collect();
            let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            let scale = sign * 10f64.powf(6.0 * rng.uniform() - 3.0);
            let first = roots
                .iter()
                .copied()
                .filter(|&r| r > 0.0)
                .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.min(r))));
            if let Some(r) = first {
                if condition(&roots, r) > 100.0 {
                    continue;
                }
            }
            return (from_roots(scale, &roots), roots, first);
        }
    }

    #[test]
    fn random_polynomials_bound_and_first_root() {
        let mut rng = Lcg(0x5eed_1234_abcd_0001);
        let mut with_root = 0;
        let mut t0_count = 0;
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let (f, roots, first) = random_poly(&mut rng);
            let b = t_zero_bound(&f);
            assert_eq!(t_zero_bound(&neg(&f)), b, "poly {i}: f and -f differ");
            let an = analyse(&f);
            match first {
                Some(r) => {
                    with_root += 1;
                    assert_ne!(b.case, BoundCase::NoRoot, "poly {i}: {f:?}");
                    // t0 (and case e's withheld root) lie before the first root: certified
                    // f(t0) > 0 in twice the working precision, and below the second positive
                    // root r2 (condition ≤ 100 forces (r + r2)/(r2 − r) ≤ 50, i.e.
                    // r2 ≥ 1.04 r, so the 1e-9 margin cannot reach past r2).
                    for t in [b.t0, an.root].into_iter().flatten() {
                        assert!(
                            t == 0.0 || certainly_before_root(&f, t),
                            "poly {i}: t0 {t} overshoots root {r}: {f:?} roots {roots:?}"
                        );
                        assert!(t <= r * (1.0 + 1e-9), "poly {i}: {t} vs {r}");
                    }
                    if b.t0.is_some() {
                        t0_count += 1;
                    }
                    let x = first_root_in(&f, 20.0)
                        .unwrap_or_else(|| panic!("poly {i}: no root, expected {r}: {f:?}"));
                    // Condition ≤ 100 (see random_poly): 1e-12 relative is above the
                    // rounding-determined uncertainty of the root.
                    let err = (x - r).abs() / r;
                    worst = worst.max(err);
                    assert!(
                        err <= 1e-12,
                        "poly {i}: {x} vs {r} ({err:e}) roots {roots:?}"
                    );
                    assert_eq!(first_root_in(&f, 0.5 * r), None, "poly {i}");
                }
                None => {
                    assert_eq!(first_root_in(&f, 20.0), None, "poly {i}: roots {roots:?}");
                }
            }
            if let (Some((lo, hi)), false) = (b.bracket, matches!(b.case, BoundCase::E)) {
                let func = bound_fn(&f);
                assert!(
                    func.eval(lo).0 > 0.0 && func.eval(hi).0 <= 0.0,
                    "poly {i}: {b:?}"
                );
                assert!(sign_changes(&func, lo, hi, 256) <= 1, "poly {i}: {b:?}");
            }
        }
        // The family must exercise the property, not skip it.
        assert!(with_root > 1000 && t0_count > 500, "{with_root} {t0_count}");
        assert!(worst <= 1e-12);
    }

    /// Real roots as in [`random_poly`] (degree 1..=8 of them) times one quadratic factor
    /// `(x − α)² + β²` with complex roots, `α ∈ ±[0.1, 10]`, `β ∈ [0.01, 1]`: near `x = α` such
    /// a factor makes `f` dip towards zero without crossing, the situation where a lower bound
    /// must not be fooled into a root and sampling alone could be. Same condition-number
    /// rejection (the quadratic's factor in it is `(r² + 2|α|r + α² + β²)/((r − α)² + β²)`).
    #[test]
    fn random_polynomials_with_a_complex_pair() {
        let mut rng = Lcg(0xc0ff_ee00_1234_5678);
        let mut tested = 0;
        while tested < 1000 {
            let n_real = 1 + (rng.next_u64() % 8) as usize;
            let roots: Vec<f64> = (0..n_real)
                .map(|_| {
                    let m = 0.1 + 9.9 * rng.uniform();
                    if rng.uniform() < 0.5 {
                        -m
                    } else {
                        m
                    }
                })
                .collect();
            let alpha = (0.1 + 9.9 * rng.uniform()) * if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            let beta = 0.01 + 0.99 * rng.uniform();
            let scale = if rng.uniform() < 0.5 { -1.0 } else { 1.0 }
                * 10f64.powf(2.0 * rng.uniform() - 1.0);
            let f = mul(
                &from_roots(scale, &roots),
                &[alpha * alpha + beta * beta, -2.0 * alpha, 1.0],
            );
            let first = roots
                .iter()
                .copied()
                .filter(|&r| r > 0.0)
                .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.min(r))));
            if let Some(r) = first {
                let quad = (r * r + 2.0 * alpha.abs() * r + alpha * alpha + beta * beta)
                    / ((r - alpha).powi(2) + beta * beta);
                if condition(&roots, r) * quad > 100.0 {
                    continue;
                }
            }
            tested += 1;
            let b = t_zero_bound(&f);
            assert_eq!(t_zero_bound(&neg(&f)), b);
            match first {
                Some(r) => {
                    for t in [b.t0, analyse(&f).root].into_iter().flatten() {
                        assert!(
                            t == 0.0 || certainly_before_root(&f, t),
                            "{t} vs {r}: {f:?}"
                        );
                        assert!(t <= r * (1.0 + 1e-9), "{t} vs {r}");
                    }
                    let x = first_root_in(&f, 20.0).expect("root");
                    // Same defence as in the real-root family: condition ≤ 100.
                    assert!((x - r).abs() <= 1e-12 * r, "{x} vs {r}: {f:?}");
                }
                None => assert_eq!(first_root_in(&f, 20.0), None, "{f:?}"),
            }
        }
    }

    #[test]
    fn every_case_occurs_in_the_random_family() {
        let mut rng = Lcg(42);
        let mut seen = std::collections::HashSet::new();
        for _ in 0..2000 {
            let (f, _, _) = random_poly(&mut rng);
            seen.insert(format!("{:?}", t_zero_bound(&f).case));
        }
        for c in ["A", "B", "C", "D", "E", "NoRoot"] {
            assert!(seen.contains(c), "case {c} never drawn: {seen:?}");
        }
    }
}
