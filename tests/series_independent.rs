//! The series path follower against an independent solver written only for these tests:
//! Newton-Raphson on the closure residual with a finite-difference Jacobian
//! (`tests/common/newton.rs`), which uses nothing of the library but forward kinematics
//! (`ClosedLoop::chain_frame`, `ClosedLoop::desired_frame`).
//!
//! Checked: step ends of the actual path (joint 9 and joint 4 driven), the rate coefficients of
//! the expansion against finite differences of Newton solutions, the guided joint-6 condition of
//! adjusted paths (θ7 stationary in θ6), the three stationarity conditions of the least-maximum
//! point (Section 3.2) and the values of DESIGN 4 from a separate implementation.
//!
//! Angles in radians inside, θ9 in the D-H loop sign (as the library); degrees only for the
//! DESIGN values. Run with `--nocapture` to read the measured errors.

mod common;

use common::newton;
use wristcross::engine::Follower;
use wristcross::engine::{expand, Roles};
use wristcross::kinematics::joints::{angle_diff, J7, J8, J9};
use wristcross::kinematics::{ClosedLoop, LoopPosture, TiltCentre};
use wristcross::method::actual_path_points;
use wristcross::method::least_max;
use wristcross::method::{actual_path_by_j4, actual_path_by_j9, trace_adjusted};

const MA1400: &str = "urdf/ma1400.urdf";
const M50E: &str = "urdf/m710ic50e.urdf";
const VENDOR: &str = "tests/data/fanuc_m710ic50.urdf";

fn make_loop(urdf: &str, tool_length: f64, deflection_deg: f64) -> ClosedLoop {
    common::loop_with_tool(urdf, tool_length, deflection_deg, TiltCentre::Tcp)
}

fn solve(lp: &ClosedLoop, guess: &LoopPosture, unknowns: &[usize; 6]) -> newton::Solution {
    newton::solve(lp, guess, unknowns).unwrap_or_else(|e| panic!("independent solver: {e}"))
}

// ---------------------------------------------------------------------------------------------
// 1. Step ends
// ---------------------------------------------------------------------------------------------

/// Robot joints 1-6: the unknowns of the actual path driven by joint 9.
const BY_J9_UNKNOWNS: [usize; 6] = [0, 1, 2, 3, 4, 5];
/// Joints 1, 2, 3, 5, 6, 9: the unknowns of the actual path driven by joint 4.
const BY_J4_UNKNOWNS: [usize; 6] = [0, 1, 2, 4, 5, J9];

/// Takes `steps` series steps from each actual-path point at θ9 = −10° and compares each step
/// end with the independent solution with the same fixed joints. Returns the worst difference
/// (rad).
fn step_ends_against_newton(
    urdf: &str,
    deflection_deg: f64,
    roles: &Roles,
    unknowns: &[usize; 6],
    steps: usize,
) -> f64 {
    let lp = make_loop(urdf, 0.0, deflection_deg);
    let f = Follower::new(&lp);
    let points = actual_path_points(&f, (-10f64).to_radians()).expect("actual-path points");
    assert!(!points.is_empty());
    let mut worst: f64 = 0.0;
    for (branch, p) in points.iter().enumerate() {
        let mut q = *p;
        let mut h_plan = 0.01;
        let mut travelled = 0.0;
        let mut worst_branch: f64 = 0.0;
        let mut worst_closure: f64 = 0.0;
        for n in 0..steps {
            let step = f
                .step(&q, roles, 0.05, h_plan)
                .unwrap_or_else(|e| panic!("{urdf} δ={deflection_deg}° step {n}: {e}"));
            // the fixed joints at their step-end values, the unknowns from the step start
            let guess: LoopPosture = std::array::from_fn(|j| {
                if unknowns.contains(&j) {
                    step.start[j]
                } else {
                    step.end[j]
                }
            });
            let sol = solve(&lp, &guess, unknowns);
            let diff = (0..9)
                .map(|j| (sol.q[j] - step.end[j]).abs())
                .fold(0.0, f64::max);
            assert!(
                diff < 1e-9,
                "{urdf} δ={deflection_deg}° branch {branch} step {n} (h = {:.3e}): step end \
                 differs from the independent solution by {diff:.3e} rad\n  step  {:?}\n  \
                 newton {:?}",
                step.h,
                step.end,
                sol.q
            );
            worst_branch = worst_branch.max(diff);
            worst_closure = worst_closure
                .max(step.closure.position_m)
                .max(step.closure.angle_rad);
            travelled += step.h;
            h_plan = step.h;
            q = step.end;
        }
        eprintln!(
            "step ends {urdf} δ={deflection_deg}° branch {branch} (θ4 = {:.3}°): {steps} steps, \
             parameter travelled {travelled:.4} rad, worst |step end − Newton| = \
             {worst_branch:.2e} rad, worst step closure {worst_closure:.2e}",
            p[3].to_degrees()
        );
        worst = worst.max(worst_branch);
    }
    worst
}

/// Step ends agree with the independent solution to 1e-9 rad. The follower sizes a step so that
/// the last series terms are at the truncation tolerance 1e-12 rad, so a step end is off the
/// exact loop by O(1e-12) in closure and, with ‖J⁻¹‖ ≈ 10 here (the Newton `sensitivity`), by
/// O(1e-11) rad in the joints; the Newton solution itself is exact to 1e-14·‖J⁻¹‖ ≈ 1e-13 rad.
/// 1e-9 rad is then a margin of 100 over the expected error, and it is deliberately tighter than
/// what the follower's closure acceptance limit (1e-9 m/rad, times ‖J⁻¹‖) would allow.
#[test]
fn step_ends_agree_with_newton() {
    let cases: [(&str, f64, Roles, [usize; 6], &str); 4] = [
        (MA1400, -8.0, actual_path_by_j9(1.0), BY_J9_UNKNOWNS, "J9"),
        (M50E, 4.0, actual_path_by_j9(1.0), BY_J9_UNKNOWNS, "J9"),
        (MA1400, -8.0, actual_path_by_j4(1.0), BY_J4_UNKNOWNS, "J4"),
        (M50E, 4.0, actual_path_by_j4(1.0), BY_J4_UNKNOWNS, "J4"),
    ];
    for (urdf, deflection, roles, unknowns, driver) in cases {
        let worst = step_ends_against_newton(urdf, deflection, &roles, &unknowns, 8);
        eprintln!("step ends {urdf} δ={deflection}° driven by {driver}: worst {worst:.2e} rad");
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Rate coefficients against finite differences
// ---------------------------------------------------------------------------------------------

/// The 7-point central stencils on `f[m + 3] = f(x + m h)`, m = −3..3, with their truncation
/// orders: f' and f'' are O(h⁶), f''' is O(h⁴).
fn derivatives_7pt(f: &[f64; 7], h: f64) -> [f64; 3] {
    let d1 = (-f[0] + 9.0 * f[1] - 45.0 * f[2] + 45.0 * f[4] - 9.0 * f[5] + f[6]) / (60.0 * h);
    let d2 = (2.0 * f[0] - 27.0 * f[1] + 270.0 * f[2] - 490.0 * f[3] + 270.0 * f[4] - 27.0 * f[5]
        + 2.0 * f[6])
        / (180.0 * h * h);
    let d3 =
        (f[0] - 8.0 * f[1] + 13.0 * f[2] - 13.0 * f[4] + 8.0 * f[5] - f[6]) / (8.0 * h.powi(3));
    [d1, d2, d3]
}

/// Sums of the stencil weights' magnitudes over the common denominator: a Newton error ε in
/// every sample gives at most `ROUND_GAIN[d] · ε / h^(d+1)` in derivative `d + 1`.
const ROUND_GAIN: [f64; 3] = [110.0 / 60.0, 1088.0 / 180.0, 44.0 / 8.0];
/// Truncation orders of the 7-point stencils.
const STENCIL_ORDER: [i32; 3] = [6, 6, 4];

/// Independent solutions θ(θ9 + m h), m = −3..3, continuing outward from the centre `p`; with
/// the largest residual norm and sensitivity met.
fn path_samples(lp: &ClosedLoop, p: &LoopPosture, h: f64) -> ([LoopPosture; 7], f64, f64) {
    let mut sols = [[0.0; 9]; 7];
    let centre = solve(lp, p, &BY_J9_UNKNOWNS);
    sols[3] = centre.q;
    let mut sens = centre.sensitivity;
    let mut res = centre.residual;
    for dir in [-1i32, 1] {
        let mut prev = centre.q;
        for m in 1..=3 {
            let mut guess = prev;
            guess[J9] = p[J9] + f64::from(dir * m) * h;
            let s = solve(lp, &guess, &BY_J9_UNKNOWNS);
            sens = sens.max(s.sensitivity);
            res = res.max(s.residual);
            prev = s.q;
            sols[(3 + dir * m) as usize] = s.q;
        }
    }
    (sols, res, sens)
}

/// The rate coefficients against finite differences of the independent solutions, for every
/// robot joint. With `t` the θ9 change and the rate `C(t) = Σ c[k] tᵏ = dθ/dθ9`, the angle is
/// `θ(t) = θ0 + Σ c[k] t^{k+1}/(k+1)` (as `Expansion::angles_at`), so `c[0] = θ'`,
/// `c[1] = θ''` and `c[2] = θ'''/2` (the angle coefficients are `θ''/2` and `θ'''/6`).
///
/// θ(θ9 + m h), m = −3..3, from the independent solver at h = 2e-3 rad, differentiated by the
/// 7-point stencils (truncation O(h⁶) for θ', θ'', O(h⁴) for θ'''). Tolerance, per joint and
/// order, from two error terms measured on the data, each with a factor 3 of margin:
/// - truncation: Richardson's estimate `|D(h) − D(h/2)| · 2ᵖ/(2ᵖ − 1)` for stencil order p,
///   from a second set of samples at h/2 (it also carries their roundoff, so it errs high);
/// - roundoff: Σ|w| ε / hᵈ, with ε = (largest Newton residual) · ‖J⁻¹‖∞ the Newton joint error
///   bound, at h and at h/2.
///
/// So that the test stays meaningful, the tolerance itself must be below 1e-7, 1e-6 and 1e-4
/// of the largest |θ'|, |θ''|, |θ'''| over the joints (an error in a coefficient's recursion
/// shows at O(1) relative).
#[test]
fn rate_coefficients_match_finite_differences() {
    let cases = [(MA1400, -8.0), (MA1400, -1.0), (M50E, 2.0), (M50E, -4.0)];
    let h = 2e-3;
    let meaningful = [1e-7, 1e-6, 1e-4];
    for (urdf, deflection) in cases {
        let lp = make_loop(urdf, 0.0, deflection);
        let f = Follower::new(&lp);
        let points = actual_path_points(&f, (-10f64).to_radians()).expect("actual-path points");
        for (branch, p) in points.iter().enumerate() {
            // the loop is closed here (Newton-corrected to 1e-14): no corrector term
            let st = f.step_start(p, 0.0);
            let e = expand(&st, &actual_path_by_j9(1.0), 10).expect("expansion");
            let (sols, res_h, sens_h) = path_samples(&lp, p, h);
            let (half, res_half, sens_half) = path_samples(&lp, p, h / 2.0);
            let eps = res_h.max(res_half) * sens_h.max(sens_half);
            let mut d_h = [[0.0; 3]; 6];
            let mut d_half = [[0.0; 3]; 6];
            for j in 0..6 {
                d_h[j] = derivatives_7pt(&std::array::from_fn(|m| sols[m][j]), h);
                d_half[j] = derivatives_7pt(&std::array::from_fn(|m| half[m][j]), h / 2.0);
            }
            let scale: [f64; 3] =
                std::array::from_fn(|d| (0..6).map(|j| d_h[j][d].abs()).fold(0.0, f64::max));
            let mut worst = [0.0f64; 3];
            let mut worst_tol = [0.0f64; 3];
            let mut worst_ratio: f64 = 0.0;
            for j in 0..6 {
                let series = [e.c[j][0], e.c[j][1], 2.0 * e.c[j][2]];
                for d in 0..3 {
                    let p2 = 2f64.powi(STENCIL_ORDER[d]);
                    let truncation = (d_h[j][d] - d_half[j][d]).abs() * p2 / (p2 - 1.0);
                    let power = (d + 1) as i32;
                    let round = ROUND_GAIN[d] * eps * (h.powi(-power) + (h / 2.0).powi(-power));
                    let tol = 3.0 * (truncation + round);
                    assert!(
                        tol < meaningful[d] * scale[d],
                        "{urdf} δ={deflection}° branch {branch} joint {}: finite differences \
                         too coarse for derivative {} (tolerance {tol:.2e}, scale {:.2e})",
                        j + 1,
                        d + 1,
                        scale[d]
                    );
                    let err = (series[d] - d_h[j][d]).abs();
                    assert!(
                        err < tol,
                        "{urdf} δ={deflection}° branch {branch} joint {}: derivative {} from \
                         the series {:.12e}, finite differences {:.12e} (h/2: {:.12e}); \
                         |diff| {err:.3e} > {tol:.3e}",
                        j + 1,
                        d + 1,
                        series[d],
                        d_h[j][d],
                        d_half[j][d]
                    );
                    worst[d] = worst[d].max(err / scale[d]);
                    worst_tol[d] = worst_tol[d].max(tol / scale[d]);
                    worst_ratio = worst_ratio.max(err / tol);
                }
            }
            eprintln!(
                "rates {urdf} δ={deflection}° branch {branch} (θ4 = {:.3}°): Newton residual \
                 ≤ {:.1e}, ‖J⁻¹‖ {:.1}; max |θ'|, |θ''|, |θ'''| = {:.3} {:.3} {:.3}; worst \
                 |series − FD| / max: {:.1e} {:.1e} {:.1e} (largest tolerance / max: {:.1e} \
                 {:.1e} {:.1e}); worst |diff| / tolerance {worst_ratio:.2}",
                p[3].to_degrees(),
                res_h.max(res_half),
                sens_h.max(sens_half),
                scale[0],
                scale[1],
                scale[2],
                worst[0],
                worst[1],
                worst[2],
                worst_tol[0],
                worst_tol[1],
                worst_tol[2]
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Finite-difference derivative of θ7 with respect to one joint, by the independent solver
// ---------------------------------------------------------------------------------------------

/// Step of the stationarity derivatives (rad).
const FD_STEP: f64 = 1e-3;

/// `∂θ7/∂θ_joint` at `q` by the 5-point central stencil, holding every joint that is not in
/// `unknowns` (but `joint`) at its value in `q`. Error: `h⁴/30 |θ7⁽⁵⁾|` (≈ 3e-14 per unit fifth
/// derivative at h = 1e-3) plus `1.5 ε/h` for a Newton joint error ε (≈ 1.5e-10 for
/// ε = 1e-13). Returns the 5-point and the 3-point values (the latter, with error
/// `h²/6 |θ7'''|`, as a check of the truncation scale).
fn dtheta7(lp: &ClosedLoop, q: &LoopPosture, joint: usize, unknowns: &[usize; 6]) -> (f64, f64) {
    let h = FD_STEP;
    let at = |m: f64| {
        let mut g = *q;
        g[joint] = q[joint] + m * h;
        solve(lp, &g, unknowns).q[J7]
    };
    let (m2, m1, p1, p2) = (at(-2.0), at(-1.0), at(1.0), at(2.0));
    let d5 = (m2 - 8.0 * m1 + 8.0 * p1 - p2) / (12.0 * h);
    let d3 = (p1 - m1) / (2.0 * h);
    (d5, d3)
}

// ---------------------------------------------------------------------------------------------
// 3. Guided displacement: adjusted paths keep θ7 stationary in θ6
// ---------------------------------------------------------------------------------------------

/// Joints 1, 2, 3, 5, 7, 8: solved when θ6 is perturbed with θ4 and θ9 held.
const ADJUSTED_UNKNOWNS: [usize; 6] = [0, 1, 2, 4, J7, J8];

/// Along adjusted paths (C4/C9 = 0 and −6) from the construction posture to θ9 = ±3°, every
/// step end has ∂θ7/∂θ6 = 0 (θ4, θ9 held) to 1e-8. The FD error is below 1e-9 (see
/// [`dtheta7`]); the guided condition is restored to zero over each step with a series
/// truncated at 1e-12, so what is left is far below 1e-8.
#[test]
fn adjusted_path_keeps_theta7_stationary_in_theta6() {
    let lp = make_loop(MA1400, 0.0, -8.0);
    let f = Follower::new(&lp);
    let q0 = lp.construction_posture();
    let (d0, d0_3) = dtheta7(&lp, &q0, 5, &ADJUSTED_UNKNOWNS);
    eprintln!(
        "adjusted: at the construction posture ∂θ7/∂θ6 = {d0:.3e} (3-point {d0_3:.3e}): \
         {}",
        if d0.abs() < 1e-8 {
            "stationary"
        } else {
            "NOT stationary"
        }
    );
    let mut failures = Vec::new();
    for ratio in [0.0, -6.0] {
        for end_deg in [3.0f64, -3.0] {
            let trace = trace_adjusted(&f, &q0, end_deg.to_radians(), ratio)
                .unwrap_or_else(|e| panic!("adjusted ratio {ratio} to {end_deg}°: {e}"));
            let mut worst: f64 = 0.0;
            let mut first = f64::NAN;
            let mut n = 0;
            for (i, s) in trace.samples.iter().enumerate().skip(1) {
                if !s.step_end {
                    continue;
                }
                let (d, d3) = dtheta7(&lp, &s.q, 5, &ADJUSTED_UNKNOWNS);
                if n == 0 {
                    first = d;
                }
                n += 1;
                worst = worst.max(d.abs());
                if d.abs() >= 1e-8 {
                    failures.push(format!(
                        "ratio {ratio} to {end_deg}°: sample {i} (step end {n}, θ9 = {:.4}°, \
                         θ7 = {:.5}°): ∂θ7/∂θ6 = {d:.3e} (3-point {d3:.3e})",
                        s.q[J9].to_degrees(),
                        s.q[J7].to_degrees()
                    ));
                }
            }
            let last = trace.samples.last().expect("samples").q;
            eprintln!(
                "adjusted ratio {ratio} to {end_deg}°: {} steps, {n} step ends checked, first \
                 ∂θ7/∂θ6 = {first:.3e}, worst {worst:.3e}; end θ7 = {:.5}°, θ4 = {:.4}°",
                trace.steps,
                last[J7].to_degrees(),
                last[3].to_degrees()
            );
            assert!(n > 0, "no step ends");
        }
    }
    for msg in &failures {
        eprintln!("  FAIL {msg}");
    }
    assert!(
        failures.is_empty(),
        "{} step ends with |∂θ7/∂θ6| ≥ 1e-8:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The guided joint-6 condition is restored over one step (`SideCondition::Restore`): from a
/// closed start that is *not* stationary in θ6 (the construction posture with θ6 + 0.02 rad,
/// joints 1, 2, 3, 5, 7, 8 solved, θ4 and θ9 held; ∂θ7/∂θ6 ≈ −2.8e-3 there), the first step
/// removes the residual up to the series' truncation of the virtual displacement (at least a
/// factor 1e3: the restoring condition sets C_V7[1..p] but not the terms beyond order p, which
/// scale with the size of the restoring γ; measured 1.2e-7 and 2.0e-8 at ratio −6, 8e-13 at
/// ratio 0), and every later step end has |∂θ7/∂θ6| < 1e-8 as above ("achieved and
/// maintained", Appendix A).
///
/// This caught a bug: `trace_adjusted` once restored over the previous step length while taking
/// a step of another length, leaving `C_V7(h) = C_V7[0]·(1 − h/h_plan)` at step ends (measured
/// +2.514e-3 after the first step). It now restores over exactly the step it takes.
#[test]
fn adjusted_path_restores_stationarity_from_a_non_stationary_start() {
    let lp = make_loop(MA1400, 0.0, -8.0);
    let f = Follower::new(&lp);
    let mut guess = lp.construction_posture();
    guess[5] += 0.02;
    let q0 = solve(&lp, &guess, &ADJUSTED_UNKNOWNS).q;
    let (d0, _) = dtheta7(&lp, &q0, 5, &ADJUSTED_UNKNOWNS);
    eprintln!("adjusted, non-stationary start: ∂θ7/∂θ6 = {d0:.3e}");
    assert!(d0.abs() > 1e-4, "the start should not be stationary");
    let mut failures = Vec::new();
    for ratio in [0.0, -6.0] {
        for end_deg in [3.0f64, -3.0] {
            let trace = trace_adjusted(&f, &q0, end_deg.to_radians(), ratio)
                .unwrap_or_else(|e| panic!("adjusted ratio {ratio} to {end_deg}°: {e}"));
            let mut previous = q0[J9];
            for (n, s) in trace
                .samples
                .iter()
                .skip(1)
                .filter(|s| s.step_end)
                .enumerate()
            {
                let (d, _) = dtheta7(&lp, &s.q, 5, &ADJUSTED_UNKNOWNS);
                let msg = format!(
                    "ratio {ratio} to {end_deg}°: step end {} (Δθ9 = {:.4e} rad): ∂θ7/∂θ6 = \
                     {d:.3e}",
                    n + 1,
                    s.q[J9] - previous
                );
                eprintln!("  {msg}");
                previous = s.q[J9];
                let limit = if n == 0 { d0.abs() * 1e-3 } else { 1e-8 };
                if d.abs() >= limit {
                    failures.push(msg);
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} step ends over their limit (first 1e-3 of the start, then 1e-8):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The executed maneuver (Section 3.5) keeps the same side condition as the adjusted paths:
/// θ7 stationary with respect to θ6 (θ4 and θ9 held), by the independent solver, to 1e-8 at every
/// step end with |θ7| ≥ 1e-3 rad, where the executor drives the virtual displacement by joint 6
/// (nearer the actual path joints 6 and 8 are nearly collinear, ∂θ7/∂θ6 vanishes trivially, and
/// the executor drives it by joint 6p: its condition there is restored by the first step). Those
/// steps are the ones the executor takes from a single expansion once the condition holds
/// (DESIGN 11.5).
#[test]
fn executed_maneuver_keeps_theta7_stationary_in_theta6() {
    use wristcross::method::Segment;
    let mut failures = Vec::new();
    for (urdf, deflection) in [(MA1400, -8.0), (MA1400, 2.0), (M50E, 4.0)] {
        let lp = make_loop(urdf, 0.0, deflection);
        let body = format!("cases:\n  - {{name: c, deflection: {deflection}}}\n");
        let plans = common::plan_task_cases(urdf, &body);
        let steps: Vec<_> = plans[0]
            .1
            .crossing
            .steps
            .iter()
            .filter(|s| s.segment == Segment::Avoid)
            .collect();
        let (mut checked, mut worst) = (0, 0.0_f64);
        for (n, s) in steps.iter().enumerate() {
            let q = s.step.end;
            if q[J7].abs() < 1e-3 {
                continue;
            }
            let (d, _) = dtheta7(&lp, &q, 5, &ADJUSTED_UNKNOWNS);
            checked += 1;
            worst = worst.max(d.abs());
            if d.abs() >= 1e-8 {
                failures.push(format!(
                    "{urdf} {deflection}°: maneuver step end {} (θ7 = {:.4}°): ∂θ7/∂θ6 = {d:.3e}",
                    n + 1,
                    q[J7].to_degrees()
                ));
            }
        }
        eprintln!(
            "{urdf} {deflection}°: {} maneuver steps, {checked} step ends checked, worst \
             |∂θ7/∂θ6| {worst:.3e}",
            steps.len()
        );
        assert!(
            checked > steps.len() / 2,
            "{urdf} {deflection}°: too few checked"
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------------
// 4. Least-maximum point (Section 3.2)
// ---------------------------------------------------------------------------------------------

/// Joints 1, 2, 3, 7, 8, 9: solved when one of θ4, θ5, θ6 is perturbed with the other two held.
const LEAST_MAX_UNKNOWNS: [usize; 6] = [0, 1, 2, J7, J8, J9];

/// The three derivatives ∂θ7/∂θ4, ∂θ7/∂θ5, ∂θ7/∂θ6 at `q` (5-point values).
fn stationarity(lp: &ClosedLoop, q: &LoopPosture) -> [f64; 3] {
    std::array::from_fn(|i| dtheta7(lp, q, 3 + i, &LEAST_MAX_UNKNOWNS).0)
}

/// Starting postures of the least-maximum search: the construction posture (ω4 ∥ ω6, the
/// search's intended start), and a closed posture off it (θ4 + 0.03, θ5 + 0.02, θ6 + 0.02 rad,
/// joints 1, 2, 3, 7, 8, 9 solved by the independent solver), so that the search has to move
/// even where the construction posture is already stationary.
fn least_max_starts(lp: &ClosedLoop) -> [(&'static str, LoopPosture); 2] {
    let q0 = lp.construction_posture();
    let mut off = q0;
    off[3] += 0.03;
    off[4] += 0.02;
    off[5] += 0.02;
    let off = solve(lp, &off, &LEAST_MAX_UNKNOWNS).q;
    [("construction", q0), ("off-reference", off)]
}

fn least_max_from(lp: &ClosedLoop, start: &LoopPosture) -> wristcross::method::LeastMax {
    least_max(&Follower::new(lp), start, 1e-12).expect("least-max search")
}

/// At the least-maximum point θ7 is stationary in θ4, θ5 and θ6 (each < 1e-8 by the
/// independent solver; FD error below 1e-9, see [`dtheta7`]), and the point agrees with the
/// separate implementation of DESIGN 4 to the digits it gives (θ7* to 6 decimals of a degree
/// → 1e-5°, the others to 4 decimals → 1e-4°).
#[test]
fn least_max_is_stationary_and_matches_design() {
    // (δ, θ7*, Some((θ1..θ5, θ9, θ6))), degrees
    type Expected = (f64, f64, Option<([f64; 5], f64, f64)>);
    let expected: [Expected; 2] = [
        (
            -8.0,
            -7.996201,
            Some(([-1.3491, -0.1390, 0.1261, 0.2379, 2.9665], -1.6338, -0.0072)),
        ),
        (2.0, 1.998936, None),
    ];
    for (deflection, theta7_star, rest) in expected {
        let lp = make_loop(MA1400, 0.0, deflection);
        for (start_name, start) in least_max_starts(&lp) {
            let lm = least_max_from(&lp, &start);
            let q = lm.q;
            let d = stationarity(&lp, &q);
            let deg: Vec<String> = q.iter().map(|x| format!("{:.6}", x.to_degrees())).collect();
            eprintln!(
                "least max MA1400 δ={deflection}° from {start_name}: {} steps, library residual \
             {:.1e}; posture (°) [{}]; ∂θ7/∂θ4,5,6 = {:.2e} {:.2e} {:.2e}",
                lm.steps,
                lm.residual,
                deg.join(", "),
                d[0],
                d[1],
                d[2]
            );
            for (i, di) in d.iter().enumerate() {
                assert!(
                    di.abs() < 1e-8,
                    "δ={deflection}°: ∂θ7/∂θ{} = {di:.3e} at the least-max point",
                    i + 4
                );
            }
            let err7 = (q[J7].to_degrees() - theta7_star).abs();
            eprintln!(
                "  θ7* = {:.7}° (DESIGN {theta7_star}°, |diff| {err7:.1e}°)",
                q[J7].to_degrees()
            );
            assert!(err7 < 1e-5, "δ={deflection}°: θ7* {}°", q[J7].to_degrees());
            if let Some((joints, theta9, theta6)) = rest {
                let mut worst: f64 = 0.0;
                for (j, &want) in joints.iter().enumerate() {
                    let got = angle_diff(q[j], 0.0).to_degrees();
                    worst = worst.max((got - want).abs());
                    assert!(
                        (got - want).abs() < 1e-4,
                        "δ={deflection}°: θ{} = {got:.6}°, DESIGN {want}°",
                        j + 1
                    );
                }
                let got9 = q[J9].to_degrees();
                let got6 = angle_diff(q[5], 0.0).to_degrees();
                eprintln!(
                    "  θ1..θ5 worst |diff| {worst:.1e}°; θ9 = {got9:.6}° (DESIGN {theta9}°), \
                 combined θ6 = {got6:.6}° (DESIGN {theta6}°)"
                );
                assert!((got9 - theta9).abs() < 1e-4, "θ9 = {got9:.6}°");
                assert!((got6 - theta6).abs() < 1e-4, "θ6 = {got6:.6}°");
            }
        }
    }
}

/// The 50E at δ = ±8°: the least max is δ itself, at the reference posture (mirror symmetry,
/// DESIGN 4). The search stops at stationarity residual 1e-12 and closure 1e-13; the
/// stationary point is regular in the unknowns, so the posture is within ~1e-10 rad: checked to
/// 1e-9 rad. Stationarity by the independent solver to 1e-8 as above.
#[test]
fn least_max_of_50e_is_at_the_reference() {
    for deflection in [8.0f64, -8.0] {
        let lp = make_loop(M50E, 0.0, deflection);
        for (start_name, start) in least_max_starts(&lp) {
            let lm = least_max_from(&lp, &start);
            let reference = lp.construction_posture();
            let diff = (0..9)
                .map(|j| angle_diff(lm.q[j], reference[j]).abs())
                .fold(0.0, f64::max);
            let d = stationarity(&lp, &reference);
            eprintln!(
                "least max 50E δ={deflection}° from {start_name}: {} steps, θ7* = {:.9}°, \
             |q − reference| = {diff:.2e} rad; at the reference ∂θ7/∂θ4,5,6 = {:.2e} {:.2e} {:.2e}",
                lm.steps,
                lm.q[J7].to_degrees(),
                d[0],
                d[1],
                d[2]
            );
            assert!(
                reference[..6].iter().all(|&x| x == 0.0),
                "the 50E reference posture is all zero"
            );
            assert!(diff < 1e-9, "δ={deflection}°: least max {:?}", lm.q);
            assert!((lm.q[J7] - deflection.to_radians()).abs() < 1e-9);
            for di in d {
                assert!(
                    di.abs() < 1e-8,
                    "δ={deflection}°: ∂θ7 = {di:.3e} at the reference"
                );
            }
        }
    }
}

/// A spherical wrist has its least max at θ5 = 0 (Section 3.2). The vendor M-710iC/50 (tool
/// 0.375 m) at δ = 5° and −3°: θ5 = 0 to 1e-9 rad (the search stops at stationarity residual
/// 1e-12, and ∂θ7/∂θ5 is O(1) in θ5 near the saddle).
#[test]
fn least_max_of_spherical_wrist_is_at_theta5_zero() {
    for deflection in [5.0f64, -3.0] {
        let lp = make_loop(VENDOR, 0.375, deflection);
        for (start_name, start) in least_max_starts(&lp) {
            let lm = least_max_from(&lp, &start);
            let d = stationarity(&lp, &lm.q);
            eprintln!(
                "least max vendor spherical δ={deflection}° from {start_name}: {} steps, θ5 = \
             {:.3e} rad, θ7* = {:.9}°; ∂θ7/∂θ4,5,6 = {:.2e} {:.2e} {:.2e}",
                lm.steps,
                lm.q[4],
                lm.q[J7].to_degrees(),
                d[0],
                d[1],
                d[2]
            );
            assert!(
                lm.q[4].abs() < 1e-9,
                "δ={deflection}°: θ5 = {:.3e} rad",
                lm.q[4]
            );
            for di in d {
                assert!(
                    di.abs() < 1e-8,
                    "δ={deflection}°: ∂θ7 = {di:.3e} at the least max"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Actual-path points of DESIGN 4
// ---------------------------------------------------------------------------------------------

/// Actual-path points at θ9 = −10° (loop sign) against DESIGN 4.4 (5 decimals of a degree, so
/// 1e-4° is ten times the rounding of the listed digits), θ4 modulo 360°. Each returned point
/// is also checked to be on the actual path (θ7 = 0) and closed by the independent solver.
#[test]
fn actual_path_points_match_design() {
    let cases: [(&str, f64, [[f64; 5]; 2]); 2] = [
        (
            MA1400,
            -1.0,
            [
                [-3.26658, -0.61047, 0.94165, 174.32285, -13.33267],
                [-8.01947, -2.64500, 3.63860, -6.21273, 18.12834],
            ],
        ),
        (
            M50E,
            2.0,
            [
                [-4.22566, -0.82934, 0.27130, 10.10842, 14.45215],
                [1.01722, -3.92972, 18.66451, 125.63378, -15.54639],
            ],
        ),
    ];
    for (urdf, deflection, want) in cases {
        let lp = make_loop(urdf, 0.0, deflection);
        let f = Follower::new(&lp);
        let theta9 = (-10f64).to_radians();
        let points = actual_path_points(&f, theta9).expect("actual-path points");
        assert_eq!(points.len(), 2, "{urdf} δ={deflection}°: two branches");
        for p in &points {
            assert!((p[J9] - theta9).abs() < 1e-12);
            assert!(p[J7].abs() < 1e-12, "θ7 = {}", p[J7]);
            let sol = solve(&lp, p, &BY_J9_UNKNOWNS);
            let moved = (0..6).map(|j| (sol.q[j] - p[j]).abs()).fold(0.0, f64::max);
            assert!(
                moved < 1e-11,
                "{urdf}: Newton moved the point by {moved:.2e} rad"
            );
        }
        let dist = |p: &LoopPosture, w: &[f64; 5]| {
            (0..5)
                .map(|j| {
                    let got = p[j].to_degrees();
                    if j == 3 {
                        let d = (got - w[j]).rem_euclid(360.0);
                        d.min(360.0 - d)
                    } else {
                        (got - w[j]).abs()
                    }
                })
                .fold(0.0, f64::max)
        };
        let mut used = [false; 2];
        for w in &want {
            let (k, err) = points
                .iter()
                .enumerate()
                .map(|(k, p)| (k, dist(p, w)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("points");
            eprintln!(
                "actual path {urdf} δ={deflection}°: DESIGN point {w:?} ↔ branch {k}, worst \
                 |diff| {err:.2e}°"
            );
            assert!(
                err < 1e-4,
                "{urdf} δ={deflection}°: DESIGN point {w:?} nearest returned point {:?}° \
                 differs by {err:.3e}°",
                points[k][..5]
                    .iter()
                    .map(|x| x.to_degrees())
                    .collect::<Vec<_>>()
            );
            assert!(!used[k], "two DESIGN points match one branch");
            used[k] = true;
        }
    }
}
