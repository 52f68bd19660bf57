//! The planned crossing (Sections 3.4.1-3.5) checked from outside the planner: every
//! trajectory sample by forward kinematics of the robot (the TCP on the desired circle, the
//! tool within |θ7| of its desired direction), the joint-4 rate and acceleration by finite
//! differences of the samples, and the optimality of the Start and End by an independent
//! search on actual-path points from an FK-only Newton solver.

mod common;

use common::fk::{angle, fk_errors};
use common::{loop_of, newton};
use wristcross::engine::Follower;
use wristcross::kinematics::joints::{J4, J5, J6, J7, J8, J9, ROBOT};
use wristcross::kinematics::{ClosedLoop, LoopPosture, TiltCentre};
use wristcross::method::locate;
use wristcross::method::located;
use wristcross::method::sample_crossing;
use wristcross::method::{execute_crossing, Crossing, ExecStep, Segment, Span};
use wristcross::method::{least_max, LeastMax, STATIONARITY_TOL};
use wristcross::method::{plan_maneuver, ManeuverLimits, ManeuverPlan};

const WINDOW: f64 = 30.0 * std::f64::consts::PI / 180.0;
const PAPER_LIMITS: ManeuverLimits = ManeuverLimits {
    rate_ratio: 48.0,
    acceleration_rad_s2: 5000.0,
};

fn make_loop(urdf: &str, deflection_deg: f64, tilt: TiltCentre) -> ClosedLoop {
    loop_of(urdf, deflection_deg, tilt)
}

struct Planned {
    lm: LeastMax,
    plan: ManeuverPlan,
    crossing: Crossing,
}

fn plan(lp: &ClosedLoop, limits: &ManeuverLimits) -> Planned {
    let f = Follower::new(lp);
    let q0 = locate(&f).unwrap();
    let lm = least_max(&f, &q0, STATIONARITY_TOL).unwrap();
    let near = located(&f, &lm);
    let plan = plan_maneuver(&near, &lm, limits, WINDOW).unwrap();
    let crossing = execute_crossing(&near, &plan, Span::around(lm.q[J9], WINDOW)).unwrap();
    Planned { lm, plan, crossing }
}

/// Checks one crossing by forward kinematics and finite differences; returns the worst TCP
/// error (m) for the report.
fn check_crossing(name: &str, lp: &ClosedLoop, p: &Planned, limits: &ManeuverLimits) -> f64 {
    let c9 = 1.0;
    let period = 1e-3;
    let samples = sample_crossing(&p.crossing, c9, period).unwrap();
    assert!(samples.len() > 100, "{name}: {} samples", samples.len());
    let deviation = p.lm.q[J7].abs();
    let mut worst_tcp: f64 = 0.0;
    let mut worst_tool: f64 = 0.0;
    let mut max_avoid_angle: f64 = 0.0;
    for s in &samples {
        let (tcp, tool) = fk_errors(lp, s);
        worst_tcp = worst_tcp.max(tcp);
        // the tool deviates from its desired direction by exactly |θ7| (Section 2)
        worst_tool = worst_tool.max((tool - s.q[J7].abs()).abs());
        match s.segment {
            Segment::Before | Segment::After => {
                assert!(
                    tool < 1e-9,
                    "{name}: actual path at t = {} has θ7 {tool:e}",
                    s.time_s
                )
            }
            Segment::Avoid => max_avoid_angle = max_avoid_angle.max(tool),
        }
    }
    assert!(
        worst_tcp < 1e-6,
        "{name}: TCP off the desired circle by {worst_tcp:e} m"
    );
    assert!(
        worst_tool < 1e-6f64.to_radians(),
        "{name}: tool angle differs from |θ7| by {:e}°",
        worst_tool.to_degrees()
    );
    // the largest deviation is the least maximum, reached at θ9ref
    assert!(
        max_avoid_angle <= deviation + 1e-9,
        "{name}: maneuver deviates {:.9}° > least maximum {:.9}°",
        max_avoid_angle.to_degrees(),
        deviation.to_degrees()
    );
    let at_ref = p
        .crossing
        .steps
        .iter()
        .find(|s| s.segment == Segment::Avoid && s.step.end[J9] == p.lm.q[J9])
        .expect("a maneuver step ends at θ9ref");
    let q = at_ref.step.end;
    let joints = lp.physical_joints(&q);
    let x = lp.robot.tcp_frame(&joints);
    let d = lp.desired_frame(q[J9]);
    let z = nalgebra::Vector3::z();
    let at_ref_angle = angle(&(x.rotation * z), &(d.rotation * z));
    assert!(
        (at_ref_angle - deviation).abs() < 1e-6f64.to_radians(),
        "{name}: deviation at θ9ref {:.9}° vs least maximum {:.9}°",
        at_ref_angle.to_degrees(),
        deviation.to_degrees()
    );
    // joint-4 rate and acceleration from the samples, inside the maneuver: a secant slope is a
    // mean of the slope (≤ the peak), a second difference a mean of the second derivative
    // (≤ the acceleration limit); what is left is rounding, about 1e-16/T² rad/s²
    // the bound is the rate limit in force (after the halving rule), not the profile's own
    // peak: the ratio may not exceed it anywhere on the maneuver, its ends included
    let peak = p.plan.rate_limit;
    let amax = limits.acceleration_rad_s2 * c9 * c9;
    for w in samples.windows(3) {
        if w.iter().any(|s| s.segment != Segment::Avoid) {
            continue;
        }
        let slope = (w[1].joints_rad[J4] - w[0].joints_rad[J4])
            / (w[1].theta9_paper_rad() - w[0].theta9_paper_rad());
        assert!(
            slope.abs() <= peak * (1.0 + 1e-9) + 1e-9,
            "{name}: secant |C4/C9| {slope} above the rate limit {peak} at t = {}",
            w[1].time_s
        );
        let second = (w[2].joints_rad[J4] - 2.0 * w[1].joints_rad[J4] + w[0].joints_rad[J4])
            / (period * period);
        assert!(
            second.abs() <= amax * (1.0 + 1e-6) + 1e-6,
            "{name}: second difference {second} rad/s² above {amax} at t = {}",
            w[1].time_s
        );
    }
    // θ4 and its rate continuous where the maneuver leaves and rejoins the actual path
    let ratio =
        |s: &ExecStep, tau: f64| s.step.expansion.rate(J4, tau) / s.step.expansion.rate(J9, tau);
    let steps = &p.crossing.steps;
    let first_avoid = steps
        .iter()
        .position(|s| s.segment == Segment::Avoid)
        .unwrap();
    let last_avoid = steps
        .iter()
        .rposition(|s| s.segment == Segment::Avoid)
        .unwrap();
    // the before steps were traced outward from the Start: the one next to it starts there
    let before = &steps[first_avoid - 1];
    let avoid0 = &steps[first_avoid];
    assert!((before.step.start[J4] - avoid0.step.start[J4]).abs() < 1e-12);
    assert!(
        (ratio(before, 0.0) - ratio(avoid0, 0.0)).abs() < 1e-7 * ratio(avoid0, 0.0).abs().max(1.0),
        "{name}: C4/C9 jumps at the Start: {} → {}",
        ratio(before, 0.0),
        ratio(avoid0, 0.0)
    );
    let avoid1 = &steps[last_avoid];
    let after = &steps[last_avoid + 1];
    assert!((avoid1.step.end[J4] - after.step.start[J4]).abs() < 1e-9);
    assert!(
        (ratio(avoid1, avoid1.step.h) - ratio(after, 0.0)).abs()
            < 1e-7 * ratio(after, 0.0).abs().max(1.0),
        "{name}: C4/C9 jumps at the End: {} → {}",
        ratio(avoid1, avoid1.step.h),
        ratio(after, 0.0)
    );
    worst_tcp
}

#[test]
fn crossings_pass_forward_kinematics_and_the_limits() {
    let cases: &[(&str, f64, TiltCentre)] = &[
        ("urdf/ma1400.urdf", -8.0, TiltCentre::Tcp),
        ("urdf/ma1400.urdf", -1.0, TiltCentre::Tcp),
        ("urdf/ma1400.urdf", -0.196, TiltCentre::Tcp),
        ("urdf/ma1400.urdf", 0.15, TiltCentre::Tcp),
        ("urdf/ma1400.urdf", 2.0, TiltCentre::Pivot),
        ("urdf/m710ic50e.urdf", -4.0, TiltCentre::Tcp),
        ("urdf/m710ic50e.urdf", 0.0, TiltCentre::Tcp),
        ("urdf/m710ic50e.urdf", 4.0, TiltCentre::Tcp),
        ("urdf/m710ic50e.urdf", 12.2, TiltCentre::Tcp),
        ("urdf/m710ic50e.urdf", 16.0, TiltCentre::Tcp),
        ("urdf/m710ic50e.urdf", 6.0, TiltCentre::Pivot),
    ];
    for &(urdf, defl, tilt) in cases {
        let lp = make_loop(urdf, defl, tilt);
        let p = plan(&lp, &PAPER_LIMITS);
        let name = format!("{urdf} {defl}° {tilt:?}");
        let tcp = check_crossing(&name, &lp, &p, &PAPER_LIMITS);
        println!(
            "{name}: limit {:.3}, start {:.3}°, end {:.3}°, worst TCP error {tcp:.1e} m",
            p.plan.peak_ratio(),
            p.plan.start_theta9_rad().to_degrees(),
            p.plan.end_theta9_rad().to_degrees()
        );
    }
}

#[test]
fn a_rate_limit_below_the_actual_paths_ratio_moves_the_start_out() {
    // a reversal: 0.5° from the turning point the actual path's C4/C9 is about 17, so a rate
    // limit of 10 (or 4) cannot start there; the Start moves out until the actual path itself
    // is within the limit, and no sample of the maneuver exceeds it
    for (defl, rate) in [(4.0, 10.0), (4.0, 4.0), (8.0, 20.0)] {
        let limits = ManeuverLimits {
            rate_ratio: rate,
            ..PAPER_LIMITS
        };
        let lp = make_loop("urdf/m710ic50e.urdf", defl, TiltCentre::Tcp);
        let p = plan(&lp, &limits);
        assert!(
            p.plan.limit_active && p.plan.rate_limit == rate,
            "δ = {defl}"
        );
        for h in &p.plan.halves {
            assert!(h.profile.ratio_actual.abs() <= rate, "{:?}", h.profile);
            assert!(h.moved_rad > 0.0);
        }
        check_crossing(&format!("50E {defl}° at {rate}"), &lp, &p, &limits);
    }
}

#[test]
fn limit_of_the_ma1400_through_rows_is_the_halving_rule_with_the_papers_sign() {
    // Table 2's through rows: Limit 6, 12, 24, 48 for δ = −8, −4, −2, −1 and −24, −12, −6 for
    // δ = 2, 4, 8; the maneuver's own C4/C9 (θ9 in the loop's sign) must be exactly that
    for (defl, paper) in [
        (-8.0, 6.0),
        (-4.0, 12.0),
        (-2.0, 24.0),
        (-1.0, 48.0),
        (2.0, -24.0),
        (4.0, -12.0),
        (8.0, -6.0),
    ] {
        let lp = make_loop("urdf/ma1400.urdf", defl, TiltCentre::Tcp);
        let p = plan(&lp, &PAPER_LIMITS);
        assert!(p.plan.limit_active, "δ = {defl}");
        assert_eq!(p.plan.peak_ratio(), paper, "δ = {defl}");
    }
}

#[test]
fn halving_the_traversal_rate_doubles_the_duration_and_keeps_the_path() {
    let lp = make_loop("urdf/ma1400.urdf", -1.0, TiltCentre::Tcp);
    let p = plan(&lp, &PAPER_LIMITS);
    // the same θ9 grid: period 1 ms at 1 rad/s, 2 ms at 0.5 rad/s
    let fast = sample_crossing(&p.crossing, 1.0, 1e-3).unwrap();
    let slow = sample_crossing(&p.crossing, 0.5, 2e-3).unwrap();
    assert_eq!(fast.len(), slow.len());
    let (tf, ts) = (fast.last().unwrap().time_s, slow.last().unwrap().time_s);
    assert!((ts - 2.0 * tf).abs() < 1e-9, "{tf} s vs {ts} s");
    for (a, b) in fast.iter().zip(&slow) {
        for j in 0..6 {
            assert!((a.joints_rad[j] - b.joints_rad[j]).abs() < 1e-15);
            assert!((a.rates_rad_s[j] - 2.0 * b.rates_rad_s[j]).abs() < 1e-9);
        }
        assert!((a.joint4_acceleration_rad_s2 - 4.0 * b.joint4_acceleration_rad_s2).abs() < 1e-6);
        assert_eq!(a.c4_per_c9, b.c4_per_c9);
    }
}

#[test]
fn a_lower_acceleration_limit_starts_earlier_and_a_lower_rate_limit_lowers_the_peak() {
    let lp = make_loop("urdf/ma1400.urdf", -1.0, TiltCentre::Tcp);
    let base = plan(&lp, &PAPER_LIMITS);
    let gentle = plan(
        &lp,
        &ManeuverLimits {
            acceleration_rad_s2: 500.0,
            ..PAPER_LIMITS
        },
    );
    let from_ref = |p: &Planned| (p.plan.start_theta9_rad() - p.lm.q[J9]).abs();
    assert!(
        from_ref(&gentle) > from_ref(&base) + 0.1f64.to_radians(),
        "{} vs {}",
        from_ref(&gentle).to_degrees(),
        from_ref(&base).to_degrees()
    );
    check_crossing(
        "gentle",
        &lp,
        &gentle,
        &ManeuverLimits {
            acceleration_rad_s2: 500.0,
            ..PAPER_LIMITS
        },
    );
    let slow = ManeuverLimits {
        rate_ratio: 12.0,
        ..PAPER_LIMITS
    };
    let lower = plan(&lp, &slow);
    let peak = |p: &Planned| {
        sample_crossing(&p.crossing, 1.0, 1e-3)
            .unwrap()
            .iter()
            .filter(|s| s.segment == Segment::Avoid)
            .map(|s| s.c4_per_c9.abs())
            .fold(0.0, f64::max)
    };
    assert!(
        peak(&lower) <= 12.0 + 1e-9 && peak(&base) > 40.0,
        "{} {}",
        peak(&lower),
        peak(&base)
    );
    check_crossing("rate 12", &lp, &lower, &slow);
}

/// An actual-path point at `theta9` (loop sign) by the FK-only Newton solver from `guess`.
fn actual_point(lp: &ClosedLoop, guess: &LoopPosture, theta9: f64) -> LoopPosture {
    let mut g = *guess;
    g[J9] = theta9;
    g[J7] = 0.0;
    newton::solve(lp, &g, &ROBOT).unwrap().q
}

/// (θ4, dθ4/dθ9) of the actual path at `theta9`, the slope by central differences of Newton
/// points (h = 1e-6 rad: truncation ~1e-12 · |θ4'''|, rounding ~1e-14/1e-6).
fn actual_slope(lp: &ClosedLoop, guess: &LoopPosture, theta9: f64) -> (LoopPosture, f64) {
    let h = 1e-6;
    let q = actual_point(lp, guess, theta9);
    let a = actual_point(lp, &q, theta9 + h);
    let b = actual_point(lp, &q, theta9 - h);
    (q, (a[J4] - b[J4]) / (2.0 * h))
}

/// Eqs. (1)-(2) written out independently: whether peak `v` serves the half from the actual
/// point (θ9a, θ4a, ρa) to (θ9ref, θ4ref) within the acceleration limit.
fn serves(a: (f64, f64, f64), reference: (f64, f64), v: f64, amax: f64) -> bool {
    let delta = reference.0 - a.0;
    let mut d4 = (reference.1 - a.1).rem_euclid(std::f64::consts::TAU);
    if d4 > std::f64::consts::PI {
        d4 -= std::f64::consts::TAU;
    }
    let r = 2.0 * (v * delta - d4) / (v - a.2);
    let frac = r / delta;
    frac > 0.0 && frac <= 1.0 + 1e-9 && ((v - a.2) / r).abs() <= amax
}

/// No Start (End) 0.01° nearer the singularity than the planned one meets both limits with any
/// peak that the other half also meets (a grid of peaks 1e-3 apart over ±limit).
fn assert_optimal(name: &str, lp: &ClosedLoop, p: &Planned, limits: &ManeuverLimits) {
    let reference = (p.lm.q[J9], p.lm.q[J4]);
    let step = 0.01f64.to_radians();
    // the rate limit after the halving rule (Section 4)
    let limit = p.plan.rate_limit;
    let n = (2.0 * limit / 1e-3) as i64;
    let peaks: Vec<f64> = (0..=n).map(|i| -limit + 1e-3 * i as f64).collect();
    let amax = limits.acceleration_rad_s2;
    let mut probed = 0;
    for (h, half) in p.plan.halves.iter().enumerate() {
        // only a point the limits moved can move back: the 0.5° rule of Section 3.4.1 binds
        // the others
        if half.moved_rad < step {
            continue;
        }
        probed += 1;
        let other = &p.plan.halves[1 - h];
        let (qo, ro) = actual_slope(lp, &other.actual, other.actual[J9]);
        let inward = (reference.0 - half.actual[J9]).signum();
        let (q, r) = actual_slope(lp, &half.actual, half.actual[J9] + inward * step);
        // the profile runs from the actual path's ratio to the peak: both within the limit
        let shorter = peaks.iter().find(|&&v| {
            r.abs() <= limit
                && ro.abs() <= limit
                && serves((q[J9], q[J4], r), reference, v, amax)
                && serves((qo[J9], qo[J4], ro), reference, v, amax)
        });
        assert!(
            shorter.is_none(),
            "{name}: half {h} could start 0.01° nearer with peak {shorter:?}"
        );
    }
    assert!(
        probed > 0,
        "{name}: no half was moved by the limits; nothing to probe"
    );
}

#[test]
fn start_and_end_are_the_nearest_that_meet_both_limits() {
    let gentle = ManeuverLimits {
        rate_ratio: 48.0,
        acceleration_rad_s2: 300.0,
    };
    for (urdf, defl, limits) in [
        ("urdf/ma1400.urdf", -8.0, PAPER_LIMITS),
        ("urdf/ma1400.urdf", 2.0, PAPER_LIMITS),
        ("urdf/m710ic50e.urdf", -4.0, PAPER_LIMITS),
        // a reversal: at 5000 rad/s² its start stays 0.5° from the turning point; a gentler
        // acceleration limit makes the limits bind
        ("urdf/m710ic50e.urdf", 4.0, gentle),
        // the rate limit binds at the actual path's own ratio
        (
            "urdf/m710ic50e.urdf",
            4.0,
            ManeuverLimits {
                rate_ratio: 10.0,
                ..PAPER_LIMITS
            },
        ),
    ] {
        let lp = make_loop(urdf, defl, TiltCentre::Tcp);
        let p = plan(&lp, &limits);
        assert_optimal(&format!("{urdf} {defl}°"), &lp, &p, &limits);
    }
}

#[test]
fn the_virtual_wrist_is_turned_without_moving_the_robot() {
    // at θ7 = 0 trading θ6 against θ8 leaves the chain frame as it is
    let lp = make_loop("urdf/m710ic50e.urdf", 12.2, TiltCentre::Tcp);
    let mut q = lp.construction_posture();
    q[J7] = 0.0;
    q[J6] += 1.9;
    let a = wristcross::method::align_virtual_wrist(&lp, &q);
    assert!((a[J6] + a[J8] - q[J6] - q[J8]).abs() < 1e-15);
    let (w0, w1) = (lp.chain_frame(&q), lp.chain_frame(&a));
    assert!((w0.translation.vector - w1.translation.vector).norm() < 1e-15);
    assert!(w0.rotation.angle_to(&w1.rotation) < 1e-14);
    // and joint 7 is normal to joints 5 and 6 again
    let s = lp.joint_screws(&a);
    assert!(s[J7].w.dot(&s[J5].w).abs() < 1e-12);
    assert!(s[J7].w.dot(&s[J8].w).abs() < 1e-12);
}

#[test]
fn where_neither_rate_limit_is_active_the_accelerations_are_adjusted() {
    // MA1400 at ±0.15° (an s-curve case): the halves' natural peaks (accelerating all the way)
    // are below the rate limit 48 and differ; both meet at the lower one, the half that could
    // go faster accelerating over part of its length only (Section 3.4.3)
    for defl in [-0.15, 0.15] {
        let lp = make_loop("urdf/ma1400.urdf", defl, TiltCentre::Tcp);
        let p = plan(&lp, &PAPER_LIMITS);
        assert!(!p.plan.limit_active, "δ = {defl}");
        let [b, a] = p.plan.halves.map(|h| h.profile);
        assert_eq!(b.peak_ratio, a.peak_ratio, "δ = {defl}: one peak at θ9ref");
        assert!(b.peak_ratio.abs() < 48.0);
        // one half accelerates over all of its length (R = Δ), the other over part of it
        let frac = |h: &wristcross::method::HalfProfile| {
            h.span_rad / (h.theta9_ref_rad - h.theta9_actual_rad)
        };
        let (fb, fa) = (frac(&b), frac(&a));
        assert!(
            ((fb - 1.0).abs() < 1e-9) != ((fa - 1.0).abs() < 1e-9),
            "δ = {defl}: spans {fb} and {fa}"
        );
        assert!(fb.min(fa) < 1.0 - 1e-3);
        check_crossing(&format!("MA1400 {defl}°"), &lp, &p, &PAPER_LIMITS);
    }
}

/// The ROS-Industrial M-710iC/50 (spherical wrist, joint-6 axis into the flange; tool 0.375 m):
/// every case plans; the actual path is listed once per branch; by forward kinematics of the
/// sampled joint angles, the tool frame on the actual path is the desired frame, roll included,
/// and on the maneuver the TCP is the desired TCP and the tool is |θ7| from the desired
/// direction; the deviation is the deflection (Section 3.2: a spherical wrist's least maximum
/// is at the true singular posture).
#[test]
fn vendor_m710ic50_plans_with_its_roll_and_each_branch_once() {
    let urdf = "tests/data/fanuc_m710ic50.urdf";
    let body = "tool_length: 0.375\ntraversal_rate: 0.08\ncases:\n  - deflection: 2\n  - deflection: -8\n  - deflection: 12\n";
    let lps: Vec<_> = [2.0, -8.0, 12.0]
        .map(|d| common::loop_with_tool(urdf, 0.375, d, TiltCentre::Tcp))
        .into();
    for ((name, p), lp) in common::plan_task_cases(urdf, body).iter().zip(&lps) {
        assert_eq!(p.actual_path.len(), 2, "{name}: one segment per branch");
        let defl = lp.setup.deflection_rad;
        assert!(
            (p.deviation() - defl).abs() < 1e-9,
            "{name}: {} vs {defl}",
            p.deviation()
        );
        let (mut frame_err, mut tcp_err, mut tilt_err) = (0.0f64, 0.0f64, 0.0f64);
        for s in &p.samples {
            let x = lp.robot.tcp_frame(&s.joints_rad);
            let d = lp.desired_frame(s.q[J9]);
            tcp_err = tcp_err.max((x.translation.vector - d.translation.vector).norm());
            let z = nalgebra::Vector3::z();
            tilt_err =
                tilt_err.max((angle(&(x.rotation * z), &(d.rotation * z)) - s.q[J7].abs()).abs());
            if s.segment != Segment::Avoid {
                frame_err = frame_err.max((x.inverse() * d).rotation.angle());
            }
        }
        assert!(tcp_err < 1e-9, "{name}: TCP {tcp_err:e} m");
        assert!(tilt_err < 1e-9, "{name}: tilt {tilt_err:e} rad from |θ7|");
        assert!(
            frame_err < 1e-9,
            "{name}: roll {frame_err:e} rad on the actual path"
        );
    }
}

/// At order 4 the least-maximum search on the MA1400 is forced to ever shorter steps (its
/// restoring length follows them). It must stop at the first step below `follow::MIN_STEP`
/// with that reason, not creep on to steps of 1e-83 and non-finite angles (issue 12).
#[test]
fn order_4_least_maximum_stops_at_the_step_floor() {
    use wristcross::engine::{FollowSettings, MIN_STEP};
    use wristcross::error::SeriesError;
    for d in [-8.0, -1.0, 4.0] {
        let lp = make_loop("urdf/ma1400.urdf", d, TiltCentre::Tcp);
        let f = Follower {
            lp: &lp,
            settings: FollowSettings {
                order: 4,
                ..FollowSettings::default()
            },
        };
        let q0 = locate(&f).expect("locate");
        match least_max(&f, &q0, STATIONARITY_TOL) {
            Err(SeriesError::StepTooSmall { step, .. }) => {
                assert!(
                    step < MIN_STEP && step > MIN_STEP * 1e-3,
                    "{d}°: step {step}"
                )
            }
            Ok(lm) => panic!("{d}°: order 4 reached a least maximum {}", lm.q[J7]),
            Err(e) => panic!("{d}°: {e}"),
        }
    }
}

/// The least-maximum search restores the three virtual rates over exactly the step it takes
/// (DESIGN 6.1): on the MA1400 at order 10 it converges in at most two steps (planned over twice
/// the step, half the rates a step, it took 36). At order 6 the restoring length that the
/// series allows cannot be found (it shrinks the step faster than the length) and the search
/// falls back to the partial restore: it must still converge, to the same deviation as at order
/// 10 within the stationarity tolerance's reach (1e-9 rad), where the exact restore alone
/// crept below the step floor.
#[test]
fn the_least_maximum_search_restores_exactly_and_falls_back_at_low_order() {
    use wristcross::engine::FollowSettings;
    for d in [-8.0, -1.0, 4.0] {
        let lp = make_loop("urdf/ma1400.urdf", d, TiltCentre::Tcp);
        let at = |order: usize| {
            let f = Follower {
                lp: &lp,
                settings: FollowSettings {
                    order,
                    ..FollowSettings::default()
                },
            };
            let q0 = locate(&f).expect("locate");
            least_max(&f, &q0, STATIONARITY_TOL)
                .unwrap_or_else(|e| panic!("{d}°, order {order}: {e}"))
        };
        let (lm10, lm6) = (at(10), at(6));
        assert!(lm10.steps <= 2, "{d}°: {} steps at order 10", lm10.steps);
        assert!(
            (lm10.q[J7] - lm6.q[J7]).abs() < 1e-9,
            "{d}°: θ7* {} at order 10, {} at order 6",
            lm10.q[J7],
            lm6.q[J7]
        );
    }
}
