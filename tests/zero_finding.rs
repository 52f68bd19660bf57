//! Appendix B's `findZeroAngleDerivative(d)` along real paths, each zero checked by an
//! independent Newton-Raphson solver on forward kinematics (`tests/common/newton.rs`) and
//! finite differences of its solutions:
//! - d = 1: the turning point of the 50E's reversal at 4° (C9 = 0 with joint 4 driving):
//!   θ9(θ4) is stationary there;
//! - d = 2: the inflection of the MA1400's through path at −8° (d²θ4/dθ9² = 0 with joint 9
//!   driving): the second difference of θ4(θ9) vanishes;
//! - d = 0: the intercept of an adjusted path with the actual path (θ7 = 0).

mod common;

use common::newton;
use wristcross::engine::Follower;
use wristcross::kinematics::joints::{J7, J9};
use wristcross::kinematics::{ClosedLoop, LoopPosture, TiltCentre};
use wristcross::method::actual_path_points;
use wristcross::method::intercept;
use wristcross::method::least_max;
use wristcross::method::{actual_path_by_j4, actual_path_by_j9};

fn make_loop(urdf: &str, deflection_deg: f64) -> ClosedLoop {
    common::loop_of(urdf, deflection_deg, TiltCentre::Tcp)
}

/// θ(driver = x) by Newton from `q`, with `unknowns` solved.
fn at(
    lp: &ClosedLoop,
    q: &LoopPosture,
    driver: usize,
    x: f64,
    unknowns: &[usize; 6],
) -> LoopPosture {
    let mut g = *q;
    g[driver] = x;
    newton::solve(lp, &g, unknowns)
        .expect("independent solver")
        .q
}

#[test]
fn turning_point_of_the_50e_reversal() {
    let lp = make_loop("urdf/m710ic50e.urdf", 4.0);
    let f = Follower::new(&lp);
    // an actual-path point before the turning point (θ9 = −10° paper sign = +10° loop)
    let q0 = actual_path_points(&f, 10f64.to_radians()).unwrap()[0];
    // joint 4 drives towards the turning point: the direction in which θ9 (loop) decreases
    let e =
        wristcross::engine::expand(&f.step_start(&q0, 0.0), &actual_path_by_j4(1.0), 10).unwrap();
    let dir = -e.c[J9][0].signum();
    let roles = |_: &LoopPosture, _: f64| actual_path_by_j4(dir);
    let q = f
        .find_zero_angle_derivative(&q0, &roles, J9, 1, 0.0, std::f64::consts::PI, false)
        .unwrap()
        .expect("a turning point within half a turn of joint 4");
    // independent: θ9 as a function of θ4 is stationary at the found θ4
    let unknowns = [0, 1, 2, 4, 5, J9];
    let h = 1e-3;
    let t9 = |k: f64| at(&lp, &q, 3, q[3] + k * h, &unknowns)[J9];
    let (p1, m1, p2, m2) = (t9(1.0), t9(-1.0), t9(2.0), t9(-2.0));
    // five-point stencil: truncation h⁴ θ9⁽⁵⁾ / 30 ≈ 3e-14, Newton noise (1e-14 residual times
    // a sensitivity of order 10) × 1.5 / h ≈ 2e-10
    let slope = (-p2 + 8.0 * p1 - 8.0 * m1 + m2) / (12.0 * h);
    let curvature = (p1 - 2.0 * q[J9] + m1) / (h * h);
    eprintln!(
        "turning point at θ9 = {:.6}° (paper sign), θ4 = {:.4}°: dθ9/dθ4 = {slope:.2e}, d²θ9/dθ4² = {curvature:.3}",
        -q[J9].to_degrees(),
        q[3].to_degrees()
    );
    assert!(slope.abs() < 1e-8, "slope {slope}");
    assert!(curvature.abs() > 1e-3, "a turning point, not an inflection");
    // it is the reversal of DESIGN 4.2 / Table 3: θ9 turns back between 0° and −10°
    assert!(-q[J9].to_degrees() > -10.0 && -q[J9].to_degrees() < 0.0);
}

#[test]
fn inflection_of_the_ma1400_through_path() {
    let lp = make_loop("urdf/ma1400.urdf", -8.0);
    let f = Follower::new(&lp);
    let q0 = actual_path_points(&f, 10f64.to_radians()).unwrap()[0];
    // joint 9 drives towards the singular region (loop θ9 decreasing)
    let roles = |_: &LoopPosture, _: f64| actual_path_by_j9(-1.0);
    let q = f
        .find_zero_angle_derivative(&q0, &roles, 3, 2, 0.0, 20f64.to_radians(), false)
        .unwrap()
        .expect("an inflection within 20°");
    let unknowns = [0, 1, 2, 3, 4, 5];
    let h = 1e-4;
    let p = at(&lp, &q, J9, q[J9] + h, &unknowns);
    let m = at(&lp, &q, J9, q[J9] - h, &unknowns);
    let second = (p[3] - 2.0 * q[3] + m[3]) / (h * h);
    let first = (p[3] - m[3]) / (2.0 * h);
    eprintln!(
        "inflection at θ9 = {:.6}° (paper sign): dθ4/dθ9 = {first:.4}, d²θ4/dθ9² = {second:.2e}",
        -q[J9].to_degrees()
    );
    // second difference error ~ h² θ4'''' / 12 plus Newton noise 4·1e-14·(sensitivity ~10)/h²
    // ≈ 4e-5: bounded by 1e-4 of the slope
    assert!(
        second.abs() < 1e-4 * first.abs().max(1.0),
        "second derivative {second}"
    );
    // the steepest point of the through path: |dθ4/dθ9| is the path's peak 8.3 (DESIGN 4.5)
    assert!((first.abs() - 8.3).abs() < 0.05, "peak slope {first}");
}

#[test]
fn intercept_of_an_adjusted_path_with_the_actual_path() {
    let lp = make_loop("urdf/ma1400.urdf", -8.0);
    let f = Follower::new(&lp);
    let lm = least_max(&f, &lp.construction_posture(), 1e-12).unwrap();
    let end = lm.q[J9] - 30f64.to_radians();
    // towards smaller θ9 at C4/C9 = +6: at −6 θ7 turns away from zero first, which ends the
    // search as Appendix B's case (e) ("no intercept", Section 4.1)
    assert!(intercept(&f, &lm.q, end, -6.0).unwrap().is_none());
    let q = intercept(&f, &lm.q, end, 6.0)
        .unwrap()
        .expect("θ7 reaches zero");
    // on the actual path: θ7 = 0 and the loop closed (independently: Newton leaves it in place)
    assert_eq!(q[J7], 0.0);
    let closure = lp.closure_error(&q);
    assert!(closure.position_m < 1e-12 && closure.angle_rad < 1e-12);
    let again = at(&lp, &q, J9, q[J9], &[0, 1, 2, 3, 4, 5]);
    let moved = (0..6).map(|j| (again[j] - q[j]).abs()).fold(0.0, f64::max);
    assert!(moved < 1e-10, "Newton moved the intercept by {moved}");
}
