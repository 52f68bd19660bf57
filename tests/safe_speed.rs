//! The highest safe TCP speed of `plan` (DESIGN 14.2), over every case of every shipped task:
//! planned again at that speed (the task's `speed`), every joint's sampled rate is within its
//! URDF velocity limit, and at 1.1 times that speed the binding joint's sampled rate exceeds
//! it. The rates are read from the trajectory samples (the rate columns of the CSV) and, as a
//! check independent of the series' rates, from central differences of the sampled angles;
//! never from the planner's peak bookkeeping. At the speed given, the TCP's sampled motion
//! (by forward kinematics of the URDF model) has that speed.

mod common;

use common::repo_file;
use wristcross::case::{plan_case, CasePlan};
use wristcross::case::{Batch, Overrides};
use wristcross::kinematics::{Robot, DOF};
use wristcross::task::Task;

/// Relative allowance of a central difference over the rate it approximates: the joint
/// accelerations are at most some 5000·C9² rad/s² (the task's acceleration limit at C9 below
/// 1 rad/s), so over a 1 ms sample period a central difference is within 1e-3 of 4 rad/s; the
/// rate steps where joint 4's acceleration changes (the phase changes) stay under that.
const FD_REL: f64 = 2e-3;

/// Per joint, the largest sampled |rate| (rad/s), the largest |central difference| (rad/s)
/// and the largest change of |rate| between consecutive samples (rad/s).
fn sampled_rates(p: &CasePlan, period_s: f64) -> ([f64; DOF], [f64; DOF], [f64; DOF]) {
    let mut rate = [0.0_f64; DOF];
    let mut fd = [0.0_f64; DOF];
    let mut step = [0.0_f64; DOF];
    for s in &p.samples {
        for (r, x) in rate.iter_mut().zip(s.rates_rad_s) {
            *r = r.max(x.abs());
        }
    }
    for w in p.samples.windows(2) {
        for (j, d) in step.iter_mut().enumerate() {
            *d = d.max((w[1].rates_rad_s[j].abs() - w[0].rates_rad_s[j].abs()).abs());
        }
    }
    for w in p.samples.windows(3) {
        let dt = w[2].time_s - w[0].time_s;
        assert!((dt - 2.0 * period_s).abs() < 1e-9, "samples not uniform");
        for (j, d) in fd.iter_mut().enumerate() {
            *d = d.max(((w[2].joints_rad[j] - w[0].joints_rad[j]) / dt).abs());
        }
    }
    (rate, fd, step)
}

/// The largest TCP speed between consecutive samples by forward kinematics (m/s), and the
/// smallest.
fn tcp_speed_range(robot: &Robot, p: &CasePlan, period_s: f64) -> (f64, f64) {
    let pts: Vec<_> = p
        .samples
        .iter()
        .map(|s| robot.tcp_point(&s.joints_rad))
        .collect();
    let v: Vec<f64> = pts
        .windows(2)
        .map(|w| (w[1] - w[0]).norm() / period_s)
        .collect();
    (
        v.iter().copied().fold(0.0, f64::max),
        v.iter().copied().fold(f64::INFINITY, f64::min),
    )
}

fn at_speed(task: &Task, speed: f64) -> Task {
    let mut t = task.clone();
    t.speed_m_s = Some(speed);
    t
}

#[test]
fn the_highest_safe_speed_is_safe_and_ten_percent_more_is_not_for_every_shipped_task() {
    let mut tasks: Vec<_> = std::fs::read_dir(repo_file("tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    tasks.sort();
    assert!(tasks.len() >= 4, "{tasks:?}");
    let mut checked = 0;
    for path in &tasks {
        let batch = Batch::load(path, &Overrides::default()).unwrap();
        let robot = &batch.model.robot;
        let limits: [f64; DOF] =
            std::array::from_fn(|j| robot.joints[j].limits.velocity.unwrap_or(f64::INFINITY));
        let period = batch.task.sample_period_s;
        let mut planned = 0;
        for case in &batch.task.cases {
            let Ok(p) = plan_case(&batch.model, &batch.task, case) else {
                continue; // a case that fails is reported as failed by `plan`, not here
            };
            planned += 1;
            let what = format!("{} {}", path.display(), case.name);
            let safe = p
                .highest_safe
                .clone()
                .expect("a joint with a velocity limit");
            let binding = robot
                .joints
                .iter()
                .position(|j| j.name == safe.joint)
                .unwrap();
            assert!(safe.speed_m_s > 0.0, "{what}");

            // at the highest safe speed: within every limit, by the rates and by differences
            let at = plan_case(&batch.model, &at_speed(&batch.task, safe.speed_m_s), case)
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            let (rate, fd, step) = sampled_rates(&at, period);
            for j in 0..DOF {
                assert!(
                    rate[j] <= limits[j],
                    "{what}: {} at {} rad/s > {} rad/s at {} m/s",
                    robot.joints[j].name,
                    rate[j],
                    limits[j],
                    safe.speed_m_s
                );
                assert!(
                    fd[j] <= limits[j] * (1.0 + FD_REL),
                    "{what}: {} differences {} rad/s > {} rad/s",
                    robot.joints[j].name,
                    fd[j],
                    limits[j]
                );
            }
            // the binding joint is at its limit there, to the sampling: the speed is the
            // highest, not merely a safe one. Between two samples (or after the last, which
            // is up to a period short of the window's end) the rate exceeds the largest
            // sample by at most about the largest change from one sample to the next: joint 4
            // peaks in a cusp at θ9ref where a half accelerates all the way (Table 3's rows
            // 4-6), the spherical wrist's joint 3 at the very end of the window
            assert!(
                rate[binding] + step[binding] >= limits[binding] * (1.0 - 1e-9),
                "{what}: {} reaches only {} of {} rad/s",
                safe.joint,
                rate[binding],
                limits[binding]
            );
            // the TCP moves at that speed (forward kinematics of the sampled angles): over one
            // sample it covers the chord of an arc of radius r = the travel per radian of θ9,
            // 2r·sin(vT/2r), or on a line seam vT itself
            let (vmax, vmin) = tcp_speed_range(robot, &at, period);
            let r = at.tcp_travel_m_per_rad;
            let arc = safe.speed_m_s * period;
            let chord = if at.line {
                arc
            } else {
                2.0 * r * (arc / (2.0 * r)).sin()
            };
            let want = chord / period;
            assert!(
                (vmax - want).abs() <= 1e-6 * want.max(1.0)
                    && (vmin - want).abs() <= 1e-6 * want.max(1.0),
                "{what}: TCP at {vmin}..{vmax} m/s over a sample, {want} for the speed asked, {}",
                safe.speed_m_s
            );
            assert!(
                (at.tcp_speed_m_s() - safe.speed_m_s).abs() < 1e-12,
                "{what}"
            );

            // at 1.1 times the speed: the binding joint beyond its limit, by both measures
            let over = plan_case(
                &batch.model,
                &at_speed(&batch.task, 1.1 * safe.speed_m_s),
                case,
            )
            .unwrap_or_else(|e| panic!("{what}: {e}"));
            let (rate, fd, _) = sampled_rates(&over, period);
            assert!(
                rate[binding] > limits[binding] && fd[binding] > limits[binding] * (1.0 + FD_REL),
                "{what}: at 1.1 × {} m/s {} reaches {} rad/s (differences {}), limit {}",
                safe.speed_m_s,
                safe.joint,
                rate[binding],
                fd[binding],
                limits[binding]
            );
            let v = over
                .violations
                .iter()
                .find(|v| v.kind == wristcross::case::LimitKind::Velocity && v.joint == safe.joint)
                .unwrap_or_else(|| panic!("{what}: {:?}", over.violations));
            // the count reported is that of the trajectory's own samples beyond the limit
            // (as a reader of the CSV counts them), not of the step ends checked beside them
            let beyond = over
                .samples
                .iter()
                .filter(|s| s.rates_rad_s[binding].abs() > limits[binding] * (1.0 + 1e-9))
                .count();
            assert_eq!(v.samples, beyond, "{what}: {v}");
            checked += 1;
        }
        assert!(planned > 0, "{}: no case planned", path.display());
    }
    assert!(checked >= 4, "{checked}");
}
