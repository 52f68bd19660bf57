//! Convergence order of the series (Appendix A): the closure error after one actual-path step of
//! length h falls as h^(p+1) for an expansion of order p (angles to t^p), measured on the
//! MA1400 at −8° deflection. The error is measured by forward kinematics (the loop closure
//! error), not by the series itself.

mod common;

use wristcross::engine::Follower;
use wristcross::engine::{expand, StepStart};
use wristcross::kinematics::{ClosedLoop, LoopPosture, TiltCentre};
use wristcross::method::actual_path_by_j9;
use wristcross::method::actual_path_points;

fn ma1400(deflection_deg: f64) -> ClosedLoop {
    common::loop_of("urdf/ma1400.urdf", deflection_deg, TiltCentre::Tcp)
}

/// Least-squares slope of log(err) against log(h).
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (h, e)| (a + h.ln(), b + e.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (mut num, mut den) = (0.0, 0.0);
    for (h, e) in points {
        num += (h.ln() - mx) * (e.ln() - my);
        den += (h.ln() - mx).powi(2);
    }
    num / den
}

/// An exact actual-path point well before the singular region (θ9 = +20° loop sign) and the
/// series' start there.
fn actual_path_start(lp: &ClosedLoop) -> (LoopPosture, StepStart) {
    let f = Follower::new(lp);
    let q = actual_path_points(&f, 20f64.to_radians()).expect("start")[0];
    let start = f.step_start(&q, 0.0);
    (q, start)
}

#[test]
fn closure_error_falls_as_h_to_the_p_plus_1() {
    let lp = ma1400(-8.0);
    let (q, start) = actual_path_start(&lp);
    assert!(lp.closure_error(&q).position_m < 1e-14);
    for p in [2usize, 4, 6, 10] {
        let e = expand(&start, &actual_path_by_j9(-1.0), p).expect("expansion");
        // errors between 1e-12 m (well above the 1e-15 round-off floor) and 1e-6 m, where the
        // leading term dominates
        let points: Vec<(f64, f64)> = (0..70)
            .map(|i| 0.4 * 0.9f64.powi(i))
            .map(|h| (h, lp.closure_error(&e.angles_at(&q, h)).position_m))
            .filter(|&(_, err)| (1e-12..1e-6).contains(&err))
            .collect();
        assert!(
            points.len() >= 6,
            "p = {p}: only {} usable points",
            points.len()
        );
        let s = slope(&points);
        eprintln!(
            "order {p}: fitted slope {s:.3} over h = {:.4}..{:.4} ({} points)",
            points.last().unwrap().0,
            points[0].0,
            points.len()
        );
        // a slope within ±0.5 of p+1 separates the orders; the leading error term dominates
        // once h is well inside the radius of convergence
        assert!((s - (p as f64 + 1.0)).abs() < 0.5, "p = {p}: slope {s}");
    }
}

/// The trajectory's samples are evaluated from each step's angle polynomials, formed once
/// (`Expansion::angle_polynomials`); they must be the same numbers as the expansion's own
/// `angles_at`, bit for bit, at every order and anywhere in (and beyond) the step, so that a
/// sample equals the step end it falls on.
#[test]
fn angle_polynomials_equal_angles_at_bit_for_bit() {
    let lp = ma1400(-8.0);
    let (q, start) = actual_path_start(&lp);
    for p in [1usize, 2, 4, 10, 17, 24] {
        let e = expand(&start, &actual_path_by_j9(-1.0), p).expect("expansion");
        let poly = e.angle_polynomials();
        for i in 0..=40 {
            let h = -0.1 + 0.6 * i as f64 / 40.0;
            let (a, b) = (e.angles_at(&q, h), poly.angles_at(&q, h));
            for j in 0..9 {
                assert_eq!(
                    a[j].to_bits(),
                    b[j].to_bits(),
                    "order {p}, h {h}, joint {j}"
                );
            }
        }
    }
}
