//! Benchmark of `analyze` over the 29 cases of the paper's Tables 2 and 3: `cargo bench --bench
//! analyze`. Criterion times the whole batch; the per-stage means (locate, least maximum, actual
//! path, intercepts and θ9sing, model) are the stage timers of the analysis, averaged over the
//! cases of a final pass and printed. The paper's Java: 0.038 ms locate + 0.514 ms plan per case.

// criterion_group! and criterion_main! generate public functions without documentation.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wristcross::case::analyze_case;
use wristcross::case::StageTimes;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::RobotModel;
use wristcross::task::load_task;

fn benches(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut work = Vec::new();
    for t in ["tasks/table2_ma1400.yaml", "tasks/table3_m710ic50e.yaml"] {
        let task = load_task(&dir.join(t)).expect("task");
        let model = RobotModel::load(&LoadOptions {
            tip: task.tip.as_deref(),
            tool_length_m: task.tool_length_m,
            ..LoadOptions::file(&task.robot)
        })
        .expect("robot");
        work.push((task, model));
    }
    let run = || {
        let mut times = Vec::new();
        for (task, model) in &work {
            for case in &task.cases {
                let a = analyze_case(model, task, case).expect("case");
                times.push(a.times);
            }
        }
        times
    };
    c.bench_function("analyze 29 table cases", |b| b.iter(|| black_box(run())));
    let times = run();
    let n = times.len() as f64;
    let mean = |f: fn(&StageTimes) -> f64| times.iter().map(f).sum::<f64>() / n * 1e3;
    eprintln!(
        "per case over {} cases (ms): locate {:.4}, least maximum {:.4}, actual path {:.4}, \
         intercepts and θ9sing {:.4}, model {:.4}",
        times.len(),
        mean(|t| t.locate_s),
        mean(|t| t.least_max_s),
        mean(|t| t.actual_path_s),
        mean(|t| t.singularities_s),
        mean(|t| t.model_s)
    );
}

criterion_group! {
    name = analyze;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(analyze);
