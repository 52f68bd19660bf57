//! The acceptance rule of intercepts (Section 4.1, Fig. 7(a)) pinned on our geometry, each
//! verdict checked against what the actual path does when traced, independently of the three
//! signs the rule reads at the intercept.

mod common;

use common::loop_of;
use wristcross::engine::Follower;
use wristcross::kinematics::joints::{J7, J9, ROBOT};
use wristcross::kinematics::{ClosedLoop, LoopPosture, TiltCentre};
use wristcross::method::locate;
use wristcross::method::{
    adjusted_roles, same_robot_posture, trace_actual, trace_actual_to_event, trace_adjusted,
    EventKind,
};
use wristcross::method::{find_intercept, intercept, verdict, Verdict};
use wristcross::method::{least_max, LeastMax, STATIONARITY_TOL};
use wristcross::method::{located, Side};

const WINDOW: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// The side whose outward direction is `+1` in the loop sign of θ9 (the cases below are chosen
/// there; which of before and after that is, is the reporting convention's business).
fn plus_side() -> Side {
    if Side::Before.outward_loop() > 0.0 {
        Side::Before
    } else {
        Side::After
    }
}

fn least_max_of(lp: &ClosedLoop) -> LeastMax {
    let f = Follower::new(lp);
    let q0 = locate(&f).unwrap();
    least_max(&f, &q0, STATIONARITY_TOL).unwrap()
}

/// The intercept on `side` at `ratio` (loop sign) and the rule's verdict.
fn at(near: &Follower, lm: &LeastMax, side: Side, ratio: f64) -> Option<(LoopPosture, Verdict)> {
    let end = lm.q[J9] + side.outward_loop() * WINDOW;
    let q = intercept(near, &lm.q, end, ratio).unwrap()?;
    Some((q, verdict(near, &q, side, ratio).unwrap()))
}

/// The actual path from `q` to θ9 = `theta9` (rad, loop sign), through whatever lies between;
/// its end posture.
fn follow_to(near: &Follower, q: &LoopPosture, theta9: f64) -> LoopPosture {
    let t = trace_actual(near, q, theta9, 1).unwrap();
    t.samples.last().unwrap().q
}

#[test]
fn usable_and_wrong_segment_are_the_two_branches_of_a_through_path() {
    // Section 4: the maneuver "joins two branches": it leaves the actual path on one branch
    // before the singularity and meets the other after it. The usable intercept on one side is on
    // the branch the other side's intercept is not; the wrong segment is on the other's branch
    for (urdf, defl) in [("urdf/ma1400.urdf", -8.0), ("urdf/m710ic50e.urdf", -4.0)] {
        let lp = loop_of(urdf, defl, TiltCentre::Tcp);
        let lm = least_max_of(&lp);
        let f = Follower::new(&lp);
        let near = located(&f, &lm);
        let side = plus_side();
        let other = if side == Side::Before {
            Side::After
        } else {
            Side::Before
        };
        let across = find_intercept(&near, &lm.q, other, WINDOW)
            .unwrap()
            .expect("an intercept on the other side");
        let mut seen = Vec::new();
        for ratio in [24.0, -24.0] {
            let (q, v) = at(&near, &lm, side, ratio).expect("an intercept");
            // follow this branch through the singular region to the other intercept's θ9
            let there = follow_to(&near, &q, across.q[J9]);
            let same_branch = same_robot_posture(&there, &across.q, near.lp.roll_sign());
            println!(
                "{urdf} {defl}° ratio {ratio}: {v:?}, on the other side's branch: {same_branch}"
            );
            match v {
                Verdict::Usable => assert!(
                    !same_branch,
                    "{urdf}: usable but on the other side's branch"
                ),
                Verdict::WrongSegment => assert!(same_branch, "{urdf}: wrong segment elsewhere"),
                other => panic!("{urdf} {defl}° ratio {ratio}: {other:?}"),
            }
            seen.push(v);
        }
        assert!(seen.contains(&Verdict::Usable) && seen.contains(&Verdict::WrongSegment));
    }
}

#[test]
fn no_intercept_is_detected_where_the_deviation_never_vanishes() {
    // MA1400 at −8°: the adjusted path at C4/C9 = −3 keeps a nonzero deviation all the way to
    // the window's edge (traced independently of the Appendix B root search)
    let lp = loop_of("urdf/ma1400.urdf", -8.0, TiltCentre::Tcp);
    let lm = least_max_of(&lp);
    let f = Follower::new(&lp);
    let near = located(&f, &lm);
    let side = plus_side();
    assert!(at(&near, &lm, side, -3.0).is_none());
    let end = lm.q[J9] + side.outward_loop() * WINDOW;
    let t = trace_adjusted(&near, &lm.q, end, -3.0).unwrap();
    let sign = lm.q[J7].signum();
    let least = t
        .samples
        .iter()
        .map(|s| s.q[J7] * sign)
        .fold(f64::INFINITY, f64::min);
    assert!(least > 0.0, "θ7 reaches {least} on the way out");
}

#[test]
fn curvature_of_the_wrong_sign_steepens_outward() {
    // MA1400 at −0.196° (an s-curve case): C4/C9 = −12 followed on past the point where θ7
    // turns away from zero (which `intercept` stops at, Appendix B case (e)) meets the branch
    // near θ4 = 180° where θ9(θ4) curves the other way, the paper's "between the inflections";
    // traced outward, |C4/C9| there grows, where on a usable intercept it falls
    let lp = loop_of("urdf/ma1400.urdf", -0.196, TiltCentre::Tcp);
    let lm = least_max_of(&lp);
    let f = Follower::new(&lp);
    let near = located(&f, &lm);
    let side = plus_side();
    let out = side.outward_loop();
    assert!(
        at(&near, &lm, side, -12.0).is_none(),
        "the search stops at case (e)"
    );
    let roles = |q: &LoopPosture, h: f64| adjusted_roles(q, out, -12.0, h);
    let mut q = near
        .find_zero_angle_derivative(&lm.q, &roles, J7, 0, 0.0, WINDOW, false)
        .unwrap()
        .expect("θ7 reaches zero further out");
    q[J7] = 0.0;
    let q = near.correct(&q, &ROBOT).unwrap();
    let trend = |q: &LoopPosture| {
        let t = trace_actual(&near, q, q[J9] + out * 1f64.to_radians(), 4).unwrap();
        let r = |i: usize| t.samples[i].c4_per_c9.abs();
        r(t.samples.len() - 1) - r(1)
    };
    assert_eq!(
        verdict(&near, &q, side, -12.0).unwrap(),
        Verdict::BetweenInflections
    );
    assert!(trend(&q) > 0.0, "|C4/C9| falls outward: {}", trend(&q));
    let (q, v) = at(&near, &lm, side, 6.0).expect("an intercept");
    assert_eq!(v, Verdict::Usable);
    assert!(trend(&q) < 0.0, "|C4/C9| grows outward: {}", trend(&q));
}

#[test]
fn falling_curvature_marks_the_bend_of_a_turning_point() {
    // M-710iC/50E at 12.2° (a reversal): C4/C9 = −33 meets the before segment just outside its
    // turning point, in the bend, and is rejected; −6 meets it on the far field and is used
    let lp = loop_of("urdf/m710ic50e.urdf", 12.2, TiltCentre::Tcp);
    let lm = least_max_of(&lp);
    let f = Follower::new(&lp);
    let near = located(&f, &lm);
    let side = plus_side();
    let toward = lm.q[J9] - side.outward_loop() * WINDOW;
    let to_turn = |q: &LoopPosture| {
        let t = trace_actual_to_event(&near, q, toward).unwrap();
        let e = t.events.iter().find(|e| e.is_singular_feature()).unwrap();
        assert_eq!(e.kind, EventKind::Turning);
        (q[J9] - e.q[J9]).abs().to_degrees()
    };
    let (q, v) = at(&near, &lm, side, -33.0).expect("an intercept");
    assert_eq!(v, Verdict::CurvatureFalls);
    let bend = to_turn(&q);
    let (q, v) = at(&near, &lm, side, -6.0).expect("an intercept");
    assert_eq!(v, Verdict::Usable);
    let far = to_turn(&q);
    println!("turning point {bend:.3}° from the rejected intercept, {far:.3}° from the used one");
    assert!(bend < 0.5 && far > 2.0, "{bend} {far}");
}
