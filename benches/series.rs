//! Benchmarks of the series engine (Appendix A) and of path tracing: `cargo bench`.
//!
//! - one order-10 expansion of the 9-joint loop on the actual path (6 passive joints);
//! - one order-10 expansion with three guiding coefficients (the least-maximum search);
//! - a full actual-path trace of the MA1400 at −8° over θ9 = −30°..30° (one branch);
//! - the least-maximum search of the MA1400 at −8° from the construction posture.

// criterion_group! and criterion_main! generate public functions without documentation.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wristcross::engine::expand;
use wristcross::engine::Follower;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::{ClosedLoop, LoopSetup, TiltCentre, DEFAULT_PIVOT_M};
use wristcross::method::actual_path_points;
use wristcross::method::{actual_path_by_j9, trace_actual};
use wristcross::method::{least_max, least_max_roles};

fn ma1400(deflection_deg: f64) -> ClosedLoop {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ma1400.urdf");
    let setup = LoopSetup {
        deflection_rad: deflection_deg.to_radians(),
        pivot_m: DEFAULT_PIVOT_M,
        tilt: TiltCentre::Tcp,
        seam: None,
    };
    ClosedLoop::from_urdf(&LoadOptions::file(&path), setup).expect("loop")
}

fn benches(c: &mut Criterion) {
    let lp = ma1400(-8.0);
    let f = Follower::new(&lp);
    let q = actual_path_points(&f, 10f64.to_radians()).expect("start")[0];
    let start = f.step_start(&q, 0.0);
    let roles = actual_path_by_j9(-1.0);
    c.bench_function("expand order 10, actual path", |b| {
        b.iter(|| expand(black_box(&start), black_box(&roles), 10).expect("expansion"))
    });
    let q0 = lp.construction_posture();
    let start0 = f.step_start(&q0, 1.0);
    let guided = least_max_roles(1.0);
    c.bench_function("expand order 10, 3 guiding coefficients", |b| {
        b.iter(|| expand(black_box(&start0), black_box(&guided), 10).expect("expansion"))
    });
    let from = actual_path_points(&f, 30f64.to_radians()).expect("start")[0];
    c.bench_function("trace actual path MA1400 -8°, 60° of θ9", |b| {
        b.iter(|| trace_actual(&f, black_box(&from), (-30f64).to_radians(), 4).expect("trace"))
    });
    c.bench_function("least-maximum search MA1400 -8°", |b| {
        b.iter(|| least_max(&f, black_box(&q0), 1e-12).expect("least max"))
    });
}

criterion_group!(series, benches);
criterion_main!(series);
