//! Property tests (DESIGN 17.1): `plan_case` over random deflections (wide, near zero and
//! exactly zero), pivots, tool lengths, tilt centres, traversal rates, windows, rate and
//! acceleration limits and series orders, on the three robots shipped (`urdf/ma1400.urdf`,
//! `urdf/m710ic50e.urdf`, the vendor `tests/data/fanuc_m710ic50.urdf`) **re-expressed in random
//! link frames and a random base placement** (tests/common/reframe.rs): the kinematics is the
//! same, so the planned crossing should be the same.
//!
//! Property, for every case: the original and the re-expressed robot both either
//!
//! - plan a crossing that passes the independent FK checks (tests/common/fk.rs): every sample's
//!   TCP by forward kinematics on the desired path of the *original* robot's loop within 1e-6 m
//!   (the re-expressed robot's TCP mapped by its base placement), the tool within the reported
//!   least-maximum deviation (+1e-8 rad) of its desired direction and within 1e-8 rad of |θ7|,
//!   the same deviation to 1e-7 rad, every number finite, and no `NaN`/`inf` in the CSVs and
//!   the table written from it; or
//! - fail with the same kind of typed error, whose message names something and has no `NaN`;
//!
//! where they disagree (a split: a decision exactly at a limit, taken by rounding), each side
//! must pass on its own, and the split is counted and listed, not failed (DESIGN 17.1);
//! and never panic or hang: each plan runs under a watchdog (tests/common/watchdog.rs) with a
//! deadline of [`DEADLINE`], and its wall time is reported.
//!
//! CI runs [`CI_CASES`] cases from a fixed seed; `PROPTEST_CASES=n` (and `PROPTEST_RNG_SEED`)
//! set a longer run, as README "Property tests and fuzzing" shows.

mod common;

use common::fk::check_samples;
use common::reframe::reframe;
use common::repo_file;
use common::watchdog::{run, Ran};
use nalgebra::Isometry3;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::sync::Arc;
use std::time::{Duration, Instant};
use wristcross::case::{case_setup, plan_case, CasePlan, PlanReport, PlanResult as PlanCaseResult};
use wristcross::engine::{FollowSettings, Follower};
use wristcross::kinematics::joints::J7;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Robot;
use wristcross::kinematics::RobotModel;
use wristcross::method::locate;
use wristcross::method::{least_max, STATIONARITY_TOL};
use wristcross::report;
use wristcross::task::{parse_task, Task};

/// Cases of a CI run (overridden by `PROPTEST_CASES`).
const CI_CASES: u32 = 48;
/// Seed of a CI run (overridden by `PROPTEST_RNG_SEED`).
const CI_SEED: u64 = 0x5eed_0017;
/// Longest a single `plan_case` may take before it counts as a hang. A case takes some 0.02 to
/// 0.5 s at the test profile (the slowest: order 24, low acceleration limits, long windows).
const DEADLINE: Duration = Duration::from_secs(60);

/// The robots: URDF (from the crate root), tip link.
const ROBOTS: [(&str, &str); 3] = [
    ("urdf/ma1400.urdf", "tcp"),
    ("urdf/m710ic50e.urdf", "tcp"),
    ("tests/data/fanuc_m710ic50.urdf", "tool0"),
];

/// FK tolerance on the TCP (m), as tests/plan_crossing.rs.
const TCP_TOL_M: f64 = 1e-6;
/// FK tolerance on the tool angle (rad): the loop closes to ~1e-9 after a step
/// (`CLOSED_AFTER_STEP`), far below this.
const ANGLE_TOL_RAD: f64 = 1e-8;
/// The least-maximum deviation of the original and the re-expressed robot agree to this (rad):
/// both solve the same stationarity to `STATIONARITY_TOL` from rounding-level different data.
const SAME_DEVIATION_RAD: f64 = 1e-7;

/// One random case.
#[derive(Clone, Debug)]
struct Params {
    robot: usize,
    deflection_deg: f64,
    pivot_m: f64,
    tool_length_m: f64,
    tilt_pivot: bool,
    traversal_rate: f64,
    window_deg: f64,
    rate_limit: f64,
    acceleration_limit: f64,
    order: usize,
    frames_seed: u64,
}

fn params() -> impl Strategy<Value = Params> {
    let deflection = prop_oneof![
        6 => -20.0..20.0f64,
        2 => -1e-3..1e-3f64,
        1 => Just(0.0f64),
    ];
    (
        (
            0..ROBOTS.len(),
            deflection,
            0.05..1.0f64,
            0.0..0.6f64,
            any::<bool>(),
        ),
        (
            0.2..2.0f64,
            10.0..45.0f64,
            0.0..5.0f64,
            4.0..11.0f64,
            4..=24usize,
        ),
        any::<u64>(),
    )
        .prop_map(
            |((robot, deflection_deg, pivot_m, tool_length_m, tilt_pivot), b, frames_seed)| {
                let (traversal_rate, window_deg, log_rate, log_acc, order) = b;
                Params {
                    robot,
                    deflection_deg,
                    pivot_m,
                    tool_length_m,
                    tilt_pivot,
                    traversal_rate,
                    window_deg,
                    rate_limit: log_rate.exp(),
                    acceleration_limit: log_acc.exp(),
                    order,
                    frames_seed,
                }
            },
        )
}

/// The task of one case, written as a user would (degrees at the edge) and validated by the
/// task loader. The sample period keeps the sample count near 2000 whatever the rate.
fn task_of(p: &Params) -> Task {
    let (urdf, tip) = ROBOTS[p.robot];
    let robot = repo_file(urdf);
    let text = format!(
        "robot: {robot:?}\ntip: {tip}\ntool_length: {:?}\ntilt_about: {}\npivot: {:?}\n\
         traversal_rate: {:?}\nrate_limit: {:?}\nacceleration_limit: {:?}\norder: {}\n\
         window: {:?}\nsample_period: {:?}\ncases:\n  - {{name: prop, deflection: {:?}}}\n",
        p.tool_length_m,
        if p.tilt_pivot { "pivot" } else { "tcp" },
        p.pivot_m,
        p.traversal_rate,
        p.rate_limit,
        p.acceleration_limit,
        p.order,
        p.window_deg,
        2.0 * p.window_deg.to_radians() / p.traversal_rate / 2000.0,
        p.deflection_deg,
    );
    parse_task(&text, &repo_file("tests/properties.yaml")).expect("a valid generated task")
}

/// Every number of a plan that is not a sample (those [`check_samples`] checks) is finite.
fn plan_numbers_finite(c: &CasePlan) -> bool {
    let lm = c.least_max.q.iter().all(|v| v.is_finite());
    let steps = c.crossing.steps.iter().all(|s| {
        s.step
            .start
            .iter()
            .chain(&s.step.end)
            .all(|v| v.is_finite())
            && s.step.h.is_finite()
    });
    lm && steps
        && c.plan.rate_limit.is_finite()
        && c.plan.start_theta9_rad().is_finite()
        && c.plan.end_theta9_rad().is_finite()
        && c.peak_ratio_reached.is_finite()
        && c.peak_acceleration_reached.is_finite()
}

/// The outputs `plan` writes for a case (summary CSV, trajectory CSV, table, JSON) contain no
/// `NaN` or infinity.
fn outputs_clean(task: &Task, model: &RobotModel, outcome: Result<CasePlan, String>) -> bool {
    let Ok(plan) = outcome else { return true };
    let report = PlanReport {
        task: task.clone(),
        model: model.clone(),
        cases: vec![PlanCaseResult {
            case: task.cases[0].clone(),
            outcome: Ok(plan),
            paper: None,
        }],
        timings: false,
        warnings: Vec::new(),
    };
    let Ok(p) = &report.cases[0].outcome else {
        return false;
    };
    let texts = [
        report::summary_csv(&report).unwrap_or_default(),
        report::trajectory_csv(&model.robot, p).unwrap_or_default(),
        report::plan_text(&report),
        report::plan_json(&report).unwrap_or_default(),
    ];
    texts
        .iter()
        .all(|t| !t.is_empty() && !t.contains("NaN") && !t.contains("inf"))
}

/// A plan's outcome as the property sees it.
enum Outcome {
    Planned(Box<CasePlan>),
    Failed(String, &'static str),
}

/// Plans the task's case on `model` under the watchdog; a panic or hang fails the property.
fn plan_guarded(
    model: &Arc<RobotModel>,
    task: &Arc<Task>,
    what: &str,
) -> Result<(Outcome, f64), TestCaseError> {
    let (m, t) = (Arc::clone(model), Arc::clone(task));
    let start = Instant::now();
    let ran = run(DEADLINE, move || plan_case(&m, &t, &t.cases[0]));
    let secs = start.elapsed().as_secs_f64();
    match ran {
        Ran::Done(Ok(c)) => Ok((Outcome::Planned(Box::new(c)), secs)),
        Ran::Done(Err(e)) => {
            let kind = match &e {
                wristcross::case::CaseError::Series(_) => "series",
                wristcross::case::CaseError::Plan(_) => "plan",
                wristcross::case::CaseError::TooManySamples { .. } => "samples",
                _ => "other",
            };
            Ok((Outcome::Failed(e.to_string(), kind), secs))
        }
        Ran::Panicked(m) => Err(TestCaseError::fail(format!("{what}: panicked: {m}"))),
        Ran::Hung => Err(TestCaseError::fail(format!(
            "{what}: no answer within {DEADLINE:?}"
        ))),
    }
}

fn config() -> Config {
    let mut c = Config::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        c.cases = CI_CASES;
    }
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(CI_SEED);
    }
    // a failing case is shrunk, but each try may take a while
    c.max_shrink_iters = 64;
    c
}

/// The one known split outcome (DESIGN 17.1): where the least-maximum deviation is exactly zero
/// (δ = 0 on the 50E: the desired path runs through the reference posture, and the actual path
/// needs no avoidance), both halves' usable peaks shrink to C4/C9 ≈ ±1e-5 and whether they
/// match is decided by rounding: one frame reports `NotMatched`, the other matches and then
/// plans (or fails later, in execution). Each outcome is a checked crossing or a typed error;
/// only their agreement is lost, and it is counted. The deviation is computed here from the
/// original robot by the method's first two stages alone.
fn zero_deviation(model: &RobotModel, task: &Task, messages: [&str; 2]) -> bool {
    if !messages.iter().any(|m| m.contains("share no peak")) {
        return false;
    }
    let lp = model.closed_loop(case_setup(task, &task.cases[0]));
    let f = Follower {
        lp: &lp,
        settings: FollowSettings {
            order: task.order,
            ..FollowSettings::default()
        },
    };
    let deviation = locate(&f)
        .and_then(|q0| least_max(&f, &q0, STATIONARITY_TOL))
        .map(|lm| lm.q[J7]);
    deviation.is_ok_and(|d| d.abs() < 1e-12)
}

/// Records a split outcome (DESIGN 17.1): the original and the re-expressed robot, each
/// passing the property on its own (a checked crossing or a clear typed error), disagree on
/// which; counted as at zero deviation or elsewhere, with the case, for the report.
fn split(p: &Params, model: &RobotModel, task: &Task, messages: [&str; 2]) {
    let zero = zero_deviation(model, task, messages);
    let note = format!("{p:?}: {} | {}", messages[0], messages[1]);
    tally(|t| {
        if zero {
            t.zero_deviation_split += 1;
        } else {
            t.other_splits.push(note);
        }
    });
}

/// Counts of the outcomes, printed at the end of the run (`--nocapture`).
#[derive(Default)]
struct Tally {
    planned: usize,
    failed: std::collections::BTreeMap<&'static str, usize>,
    /// The failures' messages with their numbers taken out, counted.
    messages: std::collections::BTreeMap<String, usize>,
    zero_deviation_split: usize,
    other_splits: Vec<String>,
    slowest_s: f64,
    total_s: f64,
    worst_tcp_m: f64,
}

static TALLY: std::sync::Mutex<Option<Tally>> = std::sync::Mutex::new(None);

fn tally(f: impl FnOnce(&mut Tally)) {
    let mut t = TALLY.lock().unwrap_or_else(|e| e.into_inner());
    f(t.get_or_insert_with(Tally::default));
}

fn property(p: Params) -> Result<(), TestCaseError> {
    let task = Arc::new(task_of(&p));
    let (urdf, tip) = ROBOTS[p.robot];
    let path = repo_file(urdf);
    let original = RobotModel::load(&LoadOptions {
        tip: Some(tip),
        tool_length_m: p.tool_length_m,
        ..LoadOptions::file(&path)
    })
    .map_err(|e| TestCaseError::fail(format!("the original robot: {e}")))?;
    let text = std::fs::read_to_string(repo_file(urdf)).expect("read the shipped URDF");
    let mut rng = common::Rng(p.frames_seed);
    let re = reframe(&text, tip, &mut rng, 1.0, 2.0);
    let name = std::path::Path::new("reframed.urdf");
    let robot = Robot::load(&LoadOptions {
        tip: Some(tip),
        tool_length_m: p.tool_length_m,
        ..LoadOptions::text(&re.text, name)
    })
    .map_err(|e| TestCaseError::fail(format!("the re-expressed robot: {e}\n{}", re.text)))?;
    let moved = RobotModel::from_robot(robot)
        .map_err(|e| TestCaseError::fail(format!("the re-expressed robot: {e}")))?;
    let (original, moved) = (Arc::new(original), Arc::new(moved));

    let (a, ta) = plan_guarded(&original, &task, "original")?;
    let (b, tb) = plan_guarded(&moved, &task, "re-expressed")?;
    tally(|t| {
        t.slowest_s = t.slowest_s.max(ta).max(tb);
        t.total_s += ta + tb;
    });
    let setup = case_setup(&task, &task.cases[0]);
    let path_loop = original.closed_loop(setup);
    let moved_loop = moved.closed_loop(setup);
    match (a, b) {
        (Outcome::Planned(a), Outcome::Planned(b)) => {
            let checks = [
                ("original", &path_loop, Isometry3::identity(), &a),
                ("re-expressed", &moved_loop, re.base, &b),
            ];
            for (what, lp, base, c) in checks {
                let dev = c.deviation();
                let worst = check_samples(
                    lp,
                    &base,
                    &path_loop,
                    &c.samples,
                    dev,
                    TCP_TOL_M,
                    ANGLE_TOL_RAD,
                )
                .map_err(|m| TestCaseError::fail(format!("{what}: {m}")))?;
                tally(|t| t.worst_tcp_m = t.worst_tcp_m.max(worst.tcp_m));
                prop_assert!(plan_numbers_finite(c), "{what}: a non-finite number");
            }
            prop_assert!(
                (a.deviation().abs() - b.deviation().abs()).abs() <= SAME_DEVIATION_RAD,
                "deviation {:e}° vs {:e}° re-expressed",
                a.deviation().to_degrees(),
                b.deviation().to_degrees()
            );
            prop_assert!(outputs_clean(&task, &original, Ok(*a)), "NaN in an output");
            prop_assert!(outputs_clean(&task, &moved, Ok(*b)), "NaN in an output");
            tally(|t| t.planned += 1);
        }
        (Outcome::Failed(ma, ka), Outcome::Failed(mb, kb)) => {
            for m in [&ma, &mb] {
                prop_assert!(
                    m.len() > 10 && !m.contains("NaN"),
                    "an unclear message: {m:?}"
                );
            }
            if ka != kb {
                split(&p, &original, &task, [&ma, &mb]);
                return Ok(());
            }
            let shape: String = ma
                .split(|c: char| c.is_ascii_digit())
                .filter(|w| !w.is_empty())
                .collect::<Vec<_>>()
                .join("#");
            let shape = format!("{shape} [{}]", ROBOTS[p.robot].0);
            tally(|t| {
                *t.failed.entry(ka).or_default() += 1;
                *t.messages.entry(shape).or_default() += 1;
            });
        }
        (Outcome::Planned(c), Outcome::Failed(m, _)) => {
            // the one that planned still passes the checks
            check_samples(
                &path_loop,
                &Isometry3::identity(),
                &path_loop,
                &c.samples,
                c.deviation(),
                TCP_TOL_M,
                ANGLE_TOL_RAD,
            )
            .map_err(|m| TestCaseError::fail(format!("original: {m}")))?;
            prop_assert!(
                m.len() > 10 && !m.contains("NaN"),
                "an unclear message: {m:?}"
            );
            split(&p, &original, &task, [&m, "(re-expressed: planned)"]);
        }
        (Outcome::Failed(m, _), Outcome::Planned(c)) => {
            check_samples(
                &moved_loop,
                &re.base,
                &path_loop,
                &c.samples,
                c.deviation(),
                TCP_TOL_M,
                ANGLE_TOL_RAD,
            )
            .map_err(|m| TestCaseError::fail(format!("re-expressed: {m}")))?;
            prop_assert!(
                m.len() > 10 && !m.contains("NaN"),
                "an unclear message: {m:?}"
            );
            split(&p, &original, &task, [&m, "(original: planned)"]);
        }
    }
    Ok(())
}

#[test]
fn every_case_is_a_checked_crossing_or_a_clear_error_in_any_link_frames() {
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let cases = runner.config().cases;
    let result = runner.run(&params(), property);
    let t = TALLY
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .take()
        .unwrap_or_default();
    println!(
        "properties: {cases} cases (runs, shrinking included: {}); planned {} (worst TCP {:.1e} \
         m), failed alike {:?}, split at zero deviation {} (elsewhere: below); plan_case {:.1} s in all, slowest \
         {:.2} s",
        t.planned + t.failed.values().sum::<usize>() + t.zero_deviation_split + t.other_splits.len(),
        t.planned,
        t.worst_tcp_m,
        t.failed,
        t.zero_deviation_split,
        t.total_s,
        t.slowest_s
    );
    for (m, n) in &t.messages {
        println!("  {n} × {m}");
    }
    println!("split elsewhere: {}", t.other_splits.len());
    for m in &t.other_splits {
        println!("  {m}");
    }
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn reframing_keeps_the_forward_kinematics() {
    // the re-expression itself, checked directly: the same TCP frame (base-mapped) at random
    // postures, so that a failure of the property above is the planner's, not the rewrite's
    for (urdf, tip) in ROBOTS {
        let text = std::fs::read_to_string(repo_file(urdf)).expect("read");
        let path = repo_file(urdf);
        let a = Robot::load(&LoadOptions {
            tip: Some(tip),
            tool_length_m: 0.1,
            ..LoadOptions::text(&text, &path)
        })
        .expect("original");
        for seed in 1..=20u64 {
            let mut rng = common::Rng(seed);
            let re = reframe(&text, tip, &mut rng, 1.0, 2.0);
            let b = Robot::load(&LoadOptions {
                tip: Some(tip),
                tool_length_m: 0.1,
                ..LoadOptions::text(&re.text, std::path::Path::new("r.urdf"))
            })
            .unwrap_or_else(|e| panic!("{urdf} seed {seed}: {e}\n{}", re.text));
            for _ in 0..10 {
                let q = rng.posture();
                let (xa, xb) = (a.tcp_frame(&q), re.base * b.tcp_frame(&q));
                let dt = (xa.translation.vector - xb.translation.vector).norm();
                let dr = xa.rotation.angle_to(&xb.rotation);
                assert!(
                    dt < 1e-12 && dr < 1e-12,
                    "{urdf} seed {seed}: {dt:e} m, {dr:e} rad"
                );
            }
        }
    }
}
