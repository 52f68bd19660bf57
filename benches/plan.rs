//! Benchmark of `plan` over the 29 cases of the paper's Tables 2 and 3: `cargo bench --bench
//! plan`. Per case and stage, as the paper times them (Section 4): *locate* (the singularity and
//! the least-maximum point, Sections 3.1-3.2), *plan* (intercepts, θ9sing, start points,
//! limits and matching, Sections 3.3-3.4.3), *execute* (the maneuver, Section 3.5); the actual
//! path before and after the maneuver is timed on its own. No classification, no sampling, no
//! file output. Criterion times the whole batch; the per-stage mean and worst over the cases
//! (each case's fastest of five final passes) are printed beside the paper's (Java, Intel i5
//! 2.5 GHz): 0.038 / 0.514 / 0.431 ms, mean 0.983 ms, worst 1.335 ms.

#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Instant;
use wristcross::case::case_setup;
use wristcross::engine::{FollowSettings, Follower};
use wristcross::kinematics::joints::J9;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::{ClosedLoop, RobotModel};
use wristcross::method::locate;
use wristcross::method::located;
use wristcross::method::{actual_segments, execute_maneuver, Span};
use wristcross::method::{least_max, STATIONARITY_TOL};
use wristcross::method::{plan_maneuver, ManeuverLimits};
use wristcross::task::load_task;

/// Stage times of one case (s): locate, plan, execute, actual path either side.
type Times = [f64; 4];

fn benches(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut loops = Vec::new();
    for t in ["tasks/table2_ma1400.yaml", "tasks/table3_m710ic50e.yaml"] {
        let task = load_task(&dir.join(t)).expect("task");
        let model = RobotModel::load(&LoadOptions {
            tip: task.tip.as_deref(),
            tool_length_m: task.tool_length_m,
            ..LoadOptions::file(&task.robot)
        })
        .expect("robot");
        for case in &task.cases {
            let lp = model.closed_loop(case_setup(&task, case));
            let limits = ManeuverLimits {
                rate_ratio: case.rate_limit,
                acceleration_rad_s2: case.acceleration_limit_rad_s2,
            };
            loops.push((lp, limits, task.order, task.window_rad));
        }
    }
    let crossing = |lp: &ClosedLoop, limits: &ManeuverLimits, order: usize, window: f64| -> Times {
        let f = Follower {
            lp,
            settings: FollowSettings {
                order,
                ..FollowSettings::default()
            },
        };
        let t0 = Instant::now();
        let q0 = locate(&f).expect("locate");
        let lm = least_max(&f, &q0, STATIONARITY_TOL).expect("least maximum");
        let t1 = Instant::now();
        let near = located(&f, &lm);
        let plan = plan_maneuver(&near, &lm, limits, window).expect("plan");
        let t2 = Instant::now();
        let m = execute_maneuver(&near, &plan).expect("maneuver");
        let t3 = Instant::now();
        black_box(
            actual_segments(
                &near,
                &plan,
                &m.end,
                Span::around(plan.least_max[J9], window),
            )
            .expect("actual path"),
        );
        let t4 = Instant::now();
        [t1 - t0, t2 - t1, t3 - t2, t4 - t3].map(|d| d.as_secs_f64())
    };
    let run = || {
        loops
            .iter()
            .map(|(lp, l, o, w)| crossing(lp, l, *o, *w))
            .collect::<Vec<Times>>()
    };
    c.bench_function("plan 29 table cases", |b| b.iter(|| black_box(run())));
    // per case, the pass of least total time out of five: one pass on a shared machine
    // catches whatever else ran at that moment
    let mut times = run();
    for _ in 1..5 {
        for (best, t) in times.iter_mut().zip(run()) {
            if t[0] + t[1] + t[2] < best[0] + best[1] + best[2] {
                *best = t;
            }
        }
    }
    let n = times.len() as f64;
    let ms = |i: usize| {
        let mean = times.iter().map(|t| t[i]).sum::<f64>() / n * 1e3;
        let worst = times.iter().map(|t| t[i]).fold(0.0, f64::max) * 1e3;
        (mean, worst)
    };
    let total: Vec<f64> = times.iter().map(|t| (t[0] + t[1] + t[2]) * 1e3).collect();
    let (tm, tw) = (
        total.iter().sum::<f64>() / n,
        total.iter().copied().fold(0.0, f64::max),
    );
    eprintln!(
        "per crossing over {} cases (ms), mean / worst, paper beside:",
        times.len()
    );
    for (i, (name, paper)) in [("locate", 0.038), ("plan", 0.514), ("execute", 0.431)]
        .iter()
        .enumerate()
    {
        let (m, w) = ms(i);
        eprintln!("  {name:<8} {m:.4} / {w:.4}   (paper mean {paper})");
    }
    eprintln!("  total    {tm:.4} / {tw:.4}   (paper 0.983 / 1.335)");
    let (m, w) = ms(3);
    eprintln!("  actual path before and after, not in the paper's timing: {m:.4} / {w:.4}");
}

criterion_group! {
    name = plan;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(plan);
