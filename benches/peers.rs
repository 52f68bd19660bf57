//! Benchmarks side by side with peers (issue 12): `cargo bench --bench peers`. One run times,
//! on the 29 cases of the paper's Tables 2 and 3:
//!
//! 1. **The common task**: following the actual path (θ7 = θ8 = 0 locked) of each case over
//!    θ9ref ± window (the task's window, 30°), from the point of the first inverse-kinematic
//!    branch at θ9ref − window (`actual_path_points`), as the analysis traces it
//!    (`trace_actual`: joint 9 as parameter, joint 4 where |C4/C9| > 3, Section 3.4):
//!    - our series follower at orders 4, 6, 8, 10, 12, 16, 20 (the Section 3.4 step caps of the
//!      located singular point on, as in the method);
//!    - a second-order predictor-corrector written here (Kieffer-style, the paper's ref. [28]):
//!      the joint rates `C` and their derivatives `Ċ` from the loop's joint screws (first and
//!      second order of Eq. (A3)-(A4) by hand), a Taylor predictor `θ + C h + Ċ h²/2`, and a
//!      Newton corrector on the same passive joints, run to the **closure error our order-10
//!      trace reached on that case** (the fairness condition), with the same parameter switch
//!      as ours, in four ways ([`Corrector`]): Newton to the closure error at each step end
//!      (step adapted to a target predictor error, swept), one Newton iteration a step (step
//!      adapted to the closure error), steps of at most 1 mrad of θ9 (a 1 ms sampling), and
//!      the closure error met also at mid-step by the predictor polynomial (dense output);
//!    - the same at a coarser closure error ([`COARSE_TRUNCATION_RAD`] for our series).
//! 2. **The crossing** (locate + plan + execute, as `benches/plan.rs`) at each order.
//! 3. **The `k` crate's `JacobianIkSolver`** solving each point of the exact actual path — the
//!    desired TCP frame `ClosedLoop::desired_frame(θ9)` (θ7 = 0) at Δθ9 = 1 mrad (the default
//!    1 ms sample period at C9 = 1 rad/s) over the same window — from the previous point's
//!    solution, to the same closure error. A point fails when the solver does not converge or
//!    joint 4 jumps by more than [`JUMP_RAD`] from the previous point. Peak |C4/C9| from finite
//!    differences of its solutions; every solution is checked by our forward kinematics.
//!
//! Criterion times each batch; the non-timing figures (closure errors, steps, failures,
//! peaks) are measured in a separate pass and printed to stderr. docs/benchmarks.md has the
//! results of a run.

#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Matrix6, Vector6};
use std::hint::black_box;
use std::time::{Duration, Instant};
use wristcross::case::case_setup;
use wristcross::engine::expand;
use wristcross::engine::{FollowSettings, Follower};
use wristcross::kinematics::joints::{
    theta9_paper, ACTUAL_BY_J4, ACTUAL_BY_J9, J4, J9, LOOP_JOINTS,
};
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Screw;
use wristcross::kinematics::{physical_joints, ClosedLoop, LoopPosture, RobotModel};
use wristcross::method::execute_maneuver;
use wristcross::method::located;
use wristcross::method::{actual_path_by_j4, actual_path_by_j9, trace_actual, Exit, Trace};
use wristcross::method::{actual_path_points, locate};
use wristcross::method::{least_max, STATIONARITY_TOL};
use wristcross::method::{plan_maneuver, ManeuverLimits};
use wristcross::task::load_task;

/// The series orders compared (the list).
const ORDERS: [usize; 7] = [4, 6, 8, 10, 12, 16, 20];
/// Sample spacing of the `k` solver's points in θ9 (rad): 1 ms at C9 = 1 rad/s.
const K_SPACING_RAD: f64 = 1e-3;
/// A `k` point whose joint 4 moved more than this from the previous point (rad) is a failure:
/// 0.5 rad in 1 mrad of θ9 is |C4/C9| = 500, ten times the rate limit and far beyond any finite
/// peak of the table cases; a jump that large is a change of branch (a wrist flip), not tracking.
const JUMP_RAD: f64 = 0.5;
/// Closure errors are floored here for the peers' Newton iterations (m and rad): below it the
/// residual is rounding, and an iteration asked for less might never stop.
const CLOSURE_FLOOR: f64 = 1e-13;
/// The cases the `k` solver is timed on (label prefix, deflection in degrees).
const K_TIMED: [(&str, f64); 3] = [("MA1400", -1.0), ("MA1400", -8.0), ("M-710iC/50E", 4.0)];

/// One table case with everything the timed runs start from (set up untimed).
struct Case {
    label: String,
    robot: &'static str,
    deflection_deg: f64,
    urdf: std::path::PathBuf,
    lp: ClosedLoop,
    limits: ManeuverLimits,
    window: f64,
    /// The located follower's settings at order 10 (Section 3.4 singular point set).
    settings: FollowSettings,
    /// θ9ref (loop sign, rad).
    theta9_ref: f64,
    /// The start of the common task (actual path at θ9ref − window, first branch).
    start: LoopPosture,
}

impl Case {
    fn end_theta9(&self) -> f64 {
        self.theta9_ref + self.window
    }
    fn follower(&self, order: usize) -> Follower<'_> {
        Follower {
            lp: &self.lp,
            settings: FollowSettings {
                order,
                ..self.settings
            },
        }
    }
}

fn cases() -> Vec<Case> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for (t, robot) in [
        ("tasks/table2_ma1400.yaml", "MA1400"),
        ("tasks/table3_m710ic50e.yaml", "M-710iC/50E"),
    ] {
        let task = load_task(&dir.join(t)).expect("task");
        let model = RobotModel::load(&LoadOptions {
            tip: task.tip.as_deref(),
            tool_length_m: task.tool_length_m,
            ..LoadOptions::file(&task.robot)
        })
        .expect("robot");
        for case in &task.cases {
            let lp = model.closed_loop(case_setup(&task, case));
            let f = Follower::new(&lp);
            let q0 = locate(&f).expect("locate");
            let lm = least_max(&f, &q0, STATIONARITY_TOL).expect("least maximum");
            let settings = located(&f, &lm).settings;
            let window = task.window_rad;
            let start = actual_path_points(&Follower { lp: &lp, settings }, lm.q[J9] - window)
                .expect("start")[0];
            let deflection_deg = case.deflection_rad.to_degrees();
            out.push(Case {
                label: format!("{robot} {deflection_deg:+.2}°"),
                robot,
                deflection_deg,
                urdf: task.robot.clone(),
                limits: ManeuverLimits {
                    rate_ratio: case.rate_limit,
                    acceleration_rad_s2: case.acceleration_limit_rad_s2,
                },
                window,
                settings,
                theta9_ref: lm.q[J9],
                start,
                lp,
            });
        }
    }
    out
}

/// The largest closure error (m or rad, whichever is larger) over a trace's samples.
fn trace_closure(t: &Trace) -> f64 {
    t.samples
        .iter()
        .map(|s| s.closure.position_m.max(s.closure.angle_rad))
        .fold(0.0, f64::max)
}

/// Our common task at `order`.
fn ours(c: &Case, order: usize) -> Result<Trace, String> {
    trace_actual(&c.follower(order), &c.start, c.end_theta9(), 1).map_err(|e| e.to_string())
}

/// Our common task at order 10 with the path evaluated at 10 points a step (about 1 ms apart
/// at C9 = 1 rad/s: some 105 steps a case) and each point's closure error computed by forward
/// kinematics, as `trace --sub` does: the counterpart of a sampled output.
fn ours_sampled(c: &Case) -> Result<Trace, String> {
    trace_actual(&c.follower(10), &c.start, c.end_theta9(), 10).map_err(|e| e.to_string())
}

/// Our truncation tolerance of the coarser comparison (rad): closure errors nearer the
/// paper's (1e-8 to 1e-6 m, DESIGN 11.8) than our default 1e-12 gives.
const COARSE_TRUNCATION_RAD: f64 = 1e-9;

/// Our common task at order 10 with [`COARSE_TRUNCATION_RAD`].
fn ours_coarse(c: &Case) -> Result<Trace, String> {
    let mut f = c.follower(10);
    f.settings.truncation_tol_rad = COARSE_TRUNCATION_RAD;
    trace_actual(&f, &c.start, c.end_theta9(), 1).map_err(|e| e.to_string())
}

/// Our crossing at `order`: locate, least maximum, plan, execute (as `benches/plan.rs`).
fn crossing(c: &Case, order: usize) -> Result<(), String> {
    let f = Follower {
        lp: &c.lp,
        settings: FollowSettings {
            order,
            ..FollowSettings::default()
        },
    };
    let err = |e: wristcross::error::SeriesError| e.to_string();
    let q0 = locate(&f).map_err(err)?;
    let lm = least_max(&f, &q0, STATIONARITY_TOL).map_err(err)?;
    let near = located(&f, &lm);
    let plan = plan_maneuver(&near, &lm, &c.limits, c.window).map_err(|e| e.to_string())?;
    black_box(execute_maneuver(&near, &plan).map_err(err)?);
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// The second-order predictor-corrector (Kieffer-style), written for this bench.

/// Which joint is the path parameter, at unit rate with this sign (as `trace_actual`).
#[derive(Clone, Copy)]
enum Param {
    J9(f64),
    J4(f64),
}

impl Param {
    fn passive(self) -> [usize; 6] {
        match self {
            Param::J9(_) => ACTUAL_BY_J9,
            Param::J4(_) => ACTUAL_BY_J4,
        }
    }
}

/// The first and second derivatives of the nine joint angles along the path (`C`, `Ċ`), from
/// the joint screws at `q` alone. First order: `Σ Cᵢ Tᵢ = 0` with the active rate given and the
/// locked joints (7, 8) at zero, solved for the six passive rates. Second order: the derivative
/// of that sum, `Σ Ċᵢ Tᵢ + Σ Cᵢ Ṫᵢ = 0`, with `Ṫᵢ = T_Cᵢ × Tᵢ` (Eq. (A2)), `T_Cᵢ = Σ_{j<i} Cⱼ Tⱼ`
/// the twist of the link carrying joint i (zero for joint 9, fixed to ground), the active rate
/// constant.
fn rates(lp: &ClosedLoop, q: &LoopPosture, param: Param) -> Option<([f64; 9], [f64; 9])> {
    let s = lp.joint_screws(q);
    let passive = param.passive();
    let a = Matrix6::from_fn(|r, col| s[passive[col]].to_vector()[r]);
    let lu = a.lu();
    let mut c = [0.0; LOOP_JOINTS];
    let (active, rate) = match param {
        Param::J9(r) => (J9, r),
        Param::J4(r) => (J4, r),
    };
    c[active] = rate;
    let x = lu.solve(&(-(s[active] * rate).to_vector()))?;
    for (i, &j) in passive.iter().enumerate() {
        c[j] = x[i];
    }
    let mut rhs = Screw::ZERO;
    let mut carried = Screw::ZERO;
    for i in 0..J9 {
        rhs -= carried.lie(&s[i]) * c[i];
        carried += s[i] * c[i];
    }
    let y = lu.solve(&rhs.to_vector())?;
    let mut cd = [0.0; LOOP_JOINTS];
    for (i, &j) in passive.iter().enumerate() {
        cd[j] = y[i];
    }
    Some((c, cd))
}

/// Newton's corrector on the passive joints to closure error `tol` (m and rad). Returns the
/// corrected posture and the iterations, or `None` after `max_iter`.
fn newton(
    f: &Follower,
    q: &LoopPosture,
    passive: &[usize; 6],
    tol: f64,
    max_iter: usize,
) -> Option<(LoopPosture, usize)> {
    let mut q = *q;
    for it in 0..=max_iter {
        let e = f.lp.closure_error(&q);
        if e.position_m <= tol && e.angle_rad <= tol {
            return Some((q, it));
        }
        if it == max_iter {
            break;
        }
        q = newton_step(f, &q, passive)?;
    }
    None
}

/// One Newton iteration on the passive joints: `A Δθ = ε`, the columns of `A` the passive
/// joints' screws, `ε` the closure residual as a twist.
fn newton_step(f: &Follower, q: &LoopPosture, passive: &[usize; 6]) -> Option<LoopPosture> {
    let mut q = *q;
    let eps = f.residual_twist(&q).to_vector();
    let s = f.lp.joint_screws(&q);
    let a = Matrix6::from_fn(|r, col| s[passive[col]].to_vector()[r]);
    let dx: Vector6<f64> = a.lu().solve(&eps)?;
    if !dx.iter().all(|x| x.is_finite()) {
        return None;
    }
    for (i, &j) in passive.iter().enumerate() {
        q[j] += dx[i];
    }
    Some(q)
}

/// How the second-order follower corrects.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Corrector {
    /// Newton to the closure error at every step end (at most 4 iterations); the step adapts
    /// to a target predictor error `delta` (rad, largest joint).
    ToTolerance { delta: f64 },
    /// Kieffer's predictor-corrector pattern: one Newton iteration per step, the step adapted
    /// so that the closure error after it is the target (error ∝ h⁶: the predictor's h³,
    /// squared by the iteration).
    OneIteration,
    /// As `ToTolerance { delta: 1e-2 }` with every step at most [`K_SPACING_RAD`] of θ9: the
    /// corrected points are a 1 ms sampling of the path (at C9 = 1 rad/s), as a controller
    /// reads it.
    Sampled,
    /// As `OneIteration`, and the predictor polynomial must also meet the closure error at
    /// mid-step (error ∝ h³ there): the path between step ends as accurate as our series
    /// gives it (the dense output a 1 ms sampling reads).
    Dense,
}

/// Settings of the second-order follower.
#[derive(Clone, Copy)]
struct PcSettings {
    corrector: Corrector,
    /// Closure error the corrector reaches (m and rad).
    tol: f64,
    /// Measure the closure error of the predictor polynomial at mid-step (its dense output).
    measure_mid: bool,
}

/// What one second-order run did.
#[derive(Clone, Copy, Default)]
struct PcRun {
    steps: usize,
    rejected: usize,
    newton_iterations: usize,
    closure: f64,
    /// Largest closure error of the accepted steps' predictor polynomial at mid-step.
    closure_mid: f64,
    end: LoopPosture,
}

/// Follows the actual path from `start` to θ9 = `end` (rad, loop sign) with the second-order
/// predictor and a Newton corrector, switching the parameter as `trace_actual` does (joint 4
/// above |C4/C9| = 3, back to joint 9 below 1.5). The step: at most twice the last, reduced so
/// that the predictor error (corrected minus predicted, largest joint) stays near `delta`
/// (third-order error: `h ∝ (delta/err)^⅓`); rejected and halved when the corrector needs more
/// than 4 iterations or the error exceeds `4·delta`.
fn second_order(
    f: &Follower,
    start: &LoopPosture,
    end: f64,
    st: PcSettings,
) -> Result<PcRun, String> {
    let (lo, hi) = if end > start[J9] {
        (start[J9], end)
    } else {
        (end, start[J9])
    };
    let dir = (end - start[J9]).signum();
    let mut q = *start;
    let mut param = Param::J9(dir);
    let mut run = PcRun::default();
    let mut h: f64 = 1e-3;
    let tiny = 1e-12;
    while run.steps + run.rejected < 2_000_000 {
        let (c, cd) = rates(f.lp, &q, param).ok_or("singular screw matrix")?;
        let r = c[J4] / c[J9];
        match param {
            Param::J9(_) if r.abs() > 3.0 => {
                param = Param::J4(c[J4].signum());
                continue;
            }
            Param::J4(_) if r.abs() < 1.5 => {
                param = Param::J9(c[J9].signum());
                continue;
            }
            _ => {}
        }
        let mut cap = f64::INFINITY;
        if let Param::J9(s) = param {
            cap = if s > 0.0 { hi - q[J9] } else { q[J9] - lo };
        }
        let mut hs = h.min(cap);
        if st.corrector == Corrector::Sampled {
            // 1 mrad of θ9: in joint-4 parameter that is |C4/C9| mrad of θ4
            hs = hs.min(match param {
                Param::J9(_) => K_SPACING_RAD,
                Param::J4(_) => K_SPACING_RAD * r.abs(),
            });
        }
        loop {
            let predicted: LoopPosture =
                std::array::from_fn(|j| q[j] + c[j] * hs + 0.5 * cd[j] * hs * hs);
            let accept = match st.corrector {
                Corrector::ToTolerance { .. } | Corrector::Sampled => {
                    let delta = match st.corrector {
                        Corrector::ToTolerance { delta } => delta,
                        _ => 1e-2,
                    };
                    newton(f, &predicted, &param.passive(), st.tol, 4).and_then(|(qc, it)| {
                        let err = (0..LOOP_JOINTS)
                            .map(|j| (qc[j] - predicted[j]).abs())
                            .fold(0.0, f64::max);
                        let grow = if err > 0.0 {
                            (0.9 * (delta / err).cbrt()).min(2.0)
                        } else {
                            2.0
                        };
                        (err <= 4.0 * delta).then_some((qc, it, grow))
                    })
                }
                Corrector::OneIteration | Corrector::Dense => {
                    let e = f.lp.closure_error(&predicted);
                    let (qc, it) = if e.position_m.max(e.angle_rad) <= st.tol {
                        (predicted, 0)
                    } else {
                        (
                            newton_step(f, &predicted, &param.passive()).unwrap_or(predicted),
                            1,
                        )
                    };
                    let e = f.lp.closure_error(&qc);
                    let err = e.position_m.max(e.angle_rad);
                    let mut grow = if err > 0.0 {
                        (0.9 * (st.tol / err).powf(1.0 / 6.0)).min(2.0)
                    } else {
                        2.0
                    };
                    let mut ok = err <= st.tol;
                    if st.corrector == Corrector::Dense {
                        let t = 0.5 * hs;
                        let mid: LoopPosture =
                            std::array::from_fn(|j| q[j] + c[j] * t + 0.5 * cd[j] * t * t);
                        let e = f.lp.closure_error(&mid);
                        let em = e.position_m.max(e.angle_rad);
                        if em > 0.0 {
                            grow = grow.min(0.9 * (st.tol / em).cbrt());
                        }
                        ok &= em <= st.tol;
                    }
                    ok.then_some((qc, it, grow))
                }
            };
            match accept {
                Some((qc, it, grow)) => {
                    run.steps += 1;
                    run.newton_iterations += it;
                    let e = f.lp.closure_error(&qc);
                    run.closure = run.closure.max(e.position_m.max(e.angle_rad));
                    if st.measure_mid {
                        let t = 0.5 * hs;
                        let mid: LoopPosture =
                            std::array::from_fn(|j| q[j] + c[j] * t + 0.5 * cd[j] * t * t);
                        let e = f.lp.closure_error(&mid);
                        run.closure_mid = run.closure_mid.max(e.position_m.max(e.angle_rad));
                    }
                    let reached_cap = hs >= cap;
                    h = (hs * grow).max(1e-12);
                    q = qc;
                    if reached_cap && matches!(param, Param::J9(_)) {
                        run.end = q;
                        return Ok(run);
                    }
                    break;
                }
                None => {
                    run.rejected += 1;
                    hs *= 0.5;
                    if hs < 1e-12 {
                        return Err(format!(
                            "step below 1e-12 at θ9 = {:.4}°",
                            theta9_paper(q[J9]).to_degrees()
                        ));
                    }
                }
            }
        }
        // in joint-4 parameter, leaving the interval ends the trace (a path reversal leaves
        // by the side it started from)
        if matches!(param, Param::J4(_)) && (q[J9] > hi + tiny || q[J9] < lo - tiny) {
            run.end = q;
            return Ok(run);
        }
        if matches!(param, Param::J9(_)) && (q[J9] <= lo + tiny) && run.steps > 1 {
            run.end = q;
            return Ok(run);
        }
    }
    Err("too many steps".into())
}

// ---------------------------------------------------------------------------------------------
// The `k` crate.

/// A `k` serial chain of a case's URDF (limits removed: the actual path is followed without
/// them, as ours is) and the fixed offset from its end frame to our TCP frame.
struct KArm {
    arm: k::SerialChain<f64>,
    /// `k` end frame⁻¹ · our TCP frame (constant).
    offset: Isometry3<f64>,
}

fn to_k(x: &Isometry3<f64>) -> k::Isometry3<f64> {
    let t = x.translation.vector;
    let q = x.rotation.quaternion();
    k::Isometry3::from_parts(
        k::Translation3::new(t.x, t.y, t.z),
        k::UnitQuaternion::new_normalize(k::nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

fn from_k(x: &k::Isometry3<f64>) -> Isometry3<f64> {
    let t = x.translation.vector;
    let q = x.rotation.quaternion();
    Isometry3::from_parts(
        nalgebra::Translation3::new(t.x, t.y, t.z),
        nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

fn k_arm(c: &Case) -> KArm {
    let mut urdf = urdf_rs::read_file(&c.urdf).expect("urdf");
    for j in &mut urdf.joints {
        j.limit.lower = 0.0;
        j.limit.upper = 0.0; // k reads equal limits as none
    }
    let chain = k::Chain::<f64>::from(&urdf);
    let tip = &c.lp.robot.tip_link;
    let end = urdf
        .joints
        .iter()
        .find(|j| &j.child.link == tip)
        .expect("joint to the tip link");
    let node = chain.find(&end.name).expect("tip joint in k");
    let arm = k::SerialChain::from_end(node);
    assert_eq!(arm.dof(), 6, "k chain of {}", c.label);
    // the offset, and a check at a second posture that it is constant (same joint conventions)
    let offset_at = |p: [f64; 6]| {
        arm.set_joint_positions_unchecked(&p);
        from_k(&arm.end_transform()).inverse() * c.lp.robot.tcp_frame(&p)
    };
    let offset = offset_at([0.0; 6]);
    let other = offset_at([0.3, -0.2, 0.4, 1.1, -0.7, 2.0]);
    let d = (other.translation.vector - offset.translation.vector).norm()
        + other.rotation.angle_to(&offset.rotation);
    assert!(d < 1e-12, "k and our FK disagree on {} by {d:e}", c.label);
    KArm { arm, offset }
}

/// What the `k` solver did on one case.
#[derive(Clone, Copy, Default)]
struct KRun {
    points: usize,
    not_converged: usize,
    jumps: usize,
    first_failure_deg: Option<f64>,
    peak_ratio: f64,
    closure: f64,
    end_theta4_vs_ours: f64,
}

/// The exact actual path's points: θ9 (loop sign, rad) at [`K_SPACING_RAD`] over the window.
fn k_points(c: &Case) -> Vec<f64> {
    let n = (2.0 * c.window / K_SPACING_RAD).round() as usize;
    let lo = c.theta9_ref - c.window;
    (0..=n)
        .map(|i| lo + 2.0 * c.window * i as f64 / n as f64)
        .collect()
}

/// Solves every point with `k`, each from the previous solution; the figures of [`KRun`] when
/// `measure` (our forward kinematics on each solution; off while timing).
fn k_track(c: &Case, ka: &KArm, solver: &k::JacobianIkSolver<f64>, measure: bool) -> KRun {
    use k::InverseKinematicsSolver;
    let points = k_points(c);
    let start = physical_joints(&c.start, c.lp.roll_sign());
    ka.arm.set_joint_positions_unchecked(&start);
    let inv = ka.offset.inverse();
    let mut run = KRun {
        points: points.len(),
        ..KRun::default()
    };
    let mut prev = start;
    let mut prev_theta9 = points[0];
    for &theta9 in &points[1..] {
        let target = to_k(&(c.lp.desired_frame(theta9) * inv));
        let ok = solver.solve(&ka.arm, &target).is_ok();
        if !measure {
            continue;
        }
        let p = ka.arm.joint_positions();
        let now: [f64; 6] = std::array::from_fn(|i| p[i]);
        let jump = (now[J4] - prev[J4]).abs() > JUMP_RAD;
        if !ok || jump {
            if !ok {
                run.not_converged += 1;
            } else {
                run.jumps += 1;
            }
            run.first_failure_deg
                .get_or_insert(theta9_paper(theta9 - c.theta9_ref).to_degrees());
        } else {
            let r = (now[J4] - prev[J4]) / (theta9 - prev_theta9);
            run.peak_ratio = run.peak_ratio.max(r.abs());
            let x = c.lp.robot.tcp_frame(&now).inverse() * c.lp.desired_frame(theta9);
            run.closure = run
                .closure
                .max(x.translation.vector.norm().max(x.rotation.angle()));
        }
        prev = now;
        prev_theta9 = theta9;
    }
    run.end_theta4_vs_ours = prev[J4];
    run
}

fn k_solver(tol: f64) -> k::JacobianIkSolver<f64> {
    // full Newton steps (multiplier 1), at most 50 iterations a point, to our closure error
    k::JacobianIkSolver::new(tol, tol, 1.0, 50)
}

/// Runs the second-order follower with each corrector setting to the closure errors `tol`
/// (per case), prints its figures (ends compared with ours, `ends`), and returns the fastest
/// Newton-to-tolerance setting that completes every case on our branch.
fn pc_sweep(cases: &[Case], tol: &[f64], ends: &[LoopPosture]) -> Corrector {
    let n = cases.len();
    eprintln!(
        "corrector | ok | steps | rejected | Newton its | max closure | max closure mid-step | \
         ms per case | worst end vs ours (rad)"
    );
    let mut best = (f64::INFINITY, Corrector::ToTolerance { delta: 1e-3 });
    let mut variants: Vec<Corrector> = [3e-2, 1e-2, 3e-3, 1e-3, 3e-4]
        .map(|delta| Corrector::ToTolerance { delta })
        .to_vec();
    variants.push(Corrector::Sampled);
    variants.push(Corrector::OneIteration);
    variants.push(Corrector::Dense);
    for corrector in variants {
        let (mut okc, mut steps, mut rej, mut its, mut cl, mut mid, mut t, mut dev) =
            (0, 0, 0, 0, 0.0_f64, 0.0_f64, 0.0, 0.0_f64);
        for (i, cs) in cases.iter().enumerate() {
            let st = PcSettings {
                corrector,
                tol: tol[i],
                measure_mid: true,
            };
            let f = cs.follower(10);
            if let Ok(r) = second_order(&f, &cs.start, cs.end_theta9(), st) {
                okc += 1;
                steps += r.steps;
                rej += r.rejected;
                its += r.newton_iterations;
                cl = cl.max(r.closure);
                mid = mid.max(r.closure_mid);
                dev = dev.max(
                    (0..LOOP_JOINTS)
                        .map(|j| (r.end[j] - ends[i][j]).abs())
                        .fold(0.0, f64::max),
                );
                let st = PcSettings {
                    measure_mid: false,
                    ..st
                };
                t += time_of(|| second_order(&f, &cs.start, cs.end_theta9(), st));
            }
        }
        let per = t / okc.max(1) as f64 * 1e3;
        eprintln!(
            "{corrector:?} | {okc:>2} | {steps:>6} | {rej:>5} | {its:>6} | {cl:.2e} | {mid:.2e} | \
             {per:.4} | {dev:.1e}"
        );
        if okc == n
            && dev < 1e-6
            && per < best.0
            && matches!(corrector, Corrector::ToTolerance { .. })
        {
            best = (per, corrector);
        }
    }
    let fastest = best.1;
    eprintln!(
        "second order timed with {fastest:?} (the fastest Newton-to-tolerance setting that \
         completes all {n} and ends where ours does) and with OneIteration"
    );
    fastest
}

// ---------------------------------------------------------------------------------------------

fn time_of<T>(mut f: impl FnMut() -> T) -> f64 {
    // the least of a few repetitions: a per-case figure robust to the shared machine
    let mut best = f64::INFINITY;
    let start = Instant::now();
    for _ in 0..5 {
        let t = Instant::now();
        black_box(f());
        best = best.min(t.elapsed().as_secs_f64());
        if start.elapsed() > Duration::from_secs(2) {
            break;
        }
    }
    best
}

fn benches(c: &mut Criterion) {
    let cases = cases();
    let n = cases.len();

    // --- non-timing figures, and which cases each method completes --------------------------
    eprintln!("\n== common task: actual path over θ9ref ± window, {n} cases ==");
    // our traces at each order
    let mut ours_ok = Vec::new();
    let mut closure10 = vec![0.0; n];
    let mut ends10 = vec![[0.0; 9]; n];
    let mut reaches_end10 = vec![false; n];
    eprintln!(
        "order | ok | failures | steps (sum) | max closure (m|rad) | ms per case (min of 5, mean)"
    );
    for &order in &ORDERS {
        let mut ok = Vec::new();
        let (mut steps, mut closure, mut t) = (0, 0.0_f64, 0.0);
        let mut failed = Vec::new();
        for (i, cs) in cases.iter().enumerate() {
            match ours(cs, order) {
                Ok(tr) => {
                    steps += tr.steps;
                    let e = trace_closure(&tr);
                    closure = closure.max(e);
                    if order == 10 {
                        closure10[i] = e;
                        ends10[i] = tr.samples.last().map_or(cs.start, |s| s.q);
                        reaches_end10[i] = tr.exit == Exit::End;
                    }
                    t += time_of(|| ours(cs, order));
                    ok.push(i);
                }
                Err(e) => failed.push(format!("{}: {e}", cs.label)),
            }
        }
        eprintln!(
            "{order:>5} | {:>2} | {:>2} | {steps:>8} | {closure:.2e} | {:.4}",
            ok.len(),
            failed.len(),
            t / ok.len().max(1) as f64 * 1e3
        );
        for f in &failed {
            eprintln!("        failed {f}");
        }
        ours_ok.push(ok);
    }

    // the second-order follower: check its derivatives against the series at order 2, then
    // sweep its target predictor error and keep the fastest
    let mut worst_rel = 0.0_f64;
    for cs in &cases {
        let f = cs.follower(2);
        for param in [Param::J9(1.0), Param::J4(1.0)] {
            let (cc, cd) = rates(&cs.lp, &cs.start, param).expect("rates");
            let roles = match param {
                Param::J9(r) => actual_path_by_j9(r),
                Param::J4(r) => actual_path_by_j4(r),
            };
            let e = expand(&f.step_start(&cs.start, 0.0), &roles, 2).expect("order 2");
            for j in 0..LOOP_JOINTS {
                let scale = 1.0 + cc[j].abs().max(cd[j].abs());
                worst_rel = worst_rel
                    .max((e.c[j][0] - cc[j]).abs() / scale)
                    .max((e.c[j][1] - cd[j]).abs() / scale);
            }
        }
    }
    eprintln!(
        "\nsecond-order rates and their derivatives vs the series at order 2: largest \
         difference {worst_rel:.1e} (relative)"
    );
    let tol10: Vec<f64> = closure10.iter().map(|e| e.max(CLOSURE_FLOOR)).collect();
    let tol = |i: usize| tol10[i];
    let fastest = pc_sweep(&cases, &tol10, &ends10);
    // ours inside the steps: the series evaluated at mid-step (trace with 2 samples a step)
    let mut ours_mid = 0.0_f64;
    for cs in &cases {
        if let Ok(tr) = trace_actual(&cs.follower(10), &cs.start, cs.end_theta9(), 2) {
            for smp in tr.samples.iter().filter(|x| !x.step_end) {
                ours_mid = ours_mid.max(smp.closure.position_m.max(smp.closure.angle_rad));
            }
        }
    }
    eprintln!("ours at order 10, max closure at mid-step: {ours_mid:.2e}");
    let (mut pts, mut cl, mut t) = (0, 0.0_f64, 0.0);
    for cs in &cases {
        if let Ok(tr) = ours_sampled(cs) {
            pts += tr.samples.len();
            cl = cl.max(trace_closure(&tr));
            t += time_of(|| ours_sampled(cs));
        }
    }
    eprintln!(
        "ours at order 10 sampled 10 points a step: {:.0} points per case, max closure {cl:.2e}, \
         {:.4} ms per case",
        pts as f64 / n as f64,
        t / n as f64 * 1e3
    );
    eprintln!(
        "order-10 closure error per case (the peers' target): {:.1e} .. {:.1e}",
        closure10.iter().copied().fold(f64::INFINITY, f64::min),
        closure10.iter().copied().fold(0.0, f64::max)
    );

    // the same comparison at a coarser closure error
    eprintln!(
        "\n== common task, order 10 at truncation tolerance {COARSE_TRUNCATION_RAD:e} rad, \
         the second order to its closure error =="
    );
    let mut tol_coarse = vec![0.0; n];
    let mut ends_coarse = vec![[0.0; 9]; n];
    let (mut steps, mut t, mut mid) = (0, 0.0, 0.0_f64);
    for (i, cs) in cases.iter().enumerate() {
        let tr = ours_coarse(cs).expect("order 10, coarse");
        steps += tr.steps;
        tol_coarse[i] = trace_closure(&tr).max(CLOSURE_FLOOR);
        ends_coarse[i] = tr.samples.last().map_or(cs.start, |s| s.q);
        t += time_of(|| ours_coarse(cs));
        let mut f = cs.follower(10);
        f.settings.truncation_tol_rad = COARSE_TRUNCATION_RAD;
        if let Ok(tr) = trace_actual(&f, &cs.start, cs.end_theta9(), 2) {
            for smp in tr.samples.iter().filter(|x| !x.step_end) {
                mid = mid.max(smp.closure.position_m.max(smp.closure.angle_rad));
            }
        }
    }
    eprintln!(
        "ours: {steps} steps, max closure {:.2e} (mid-step {mid:.2e}), {:.4} ms per case",
        tol_coarse.iter().copied().fold(0.0, f64::max),
        t / n as f64 * 1e3
    );
    let fastest_coarse = pc_sweep(&cases, &tol_coarse, &ends_coarse);

    // the crossing at each order
    eprintln!("\n== crossing (locate + least max + plan + execute), {n} cases ==");
    let mut crossing_ok = Vec::new();
    for &order in &ORDERS {
        let mut ok = Vec::new();
        let mut failed = Vec::new();
        for (i, cs) in cases.iter().enumerate() {
            match crossing(cs, order) {
                Ok(()) => ok.push(i),
                Err(e) => failed.push(format!("{}: {e}", cs.label)),
            }
        }
        eprintln!("order {order:>2}: {} ok, {} failed", ok.len(), failed.len());
        for f in &failed {
            eprintln!("        failed {f}");
        }
        crossing_ok.push(ok);
    }

    // the k solver on every case
    eprintln!("\n== k JacobianIkSolver on the exact actual path, Δθ9 = 1 mrad ==");
    eprintln!("case | points | not converged | jumps | first failure θ9−θ9ref (°) | peak |C4/C9| k | ours (trace) | max closure k | θ4 end k − ours (rad)");
    let arms: Vec<KArm> = cases.iter().map(k_arm).collect();
    for (i, cs) in cases.iter().enumerate() {
        let r = k_track(cs, &arms[i], &k_solver(tol(i)), true);
        let ours_peak = ours(cs, 10).map_or(f64::NAN, |t| t.peak_ratio().abs());
        eprintln!(
            "{} | {} | {} | {} | {} | {:.1} | {:.1} | {:.1e} | {}",
            cs.label,
            r.points,
            r.not_converged,
            r.jumps,
            r.first_failure_deg
                .map_or("-".to_string(), |d| format!("{d:.3}")),
            r.peak_ratio,
            ours_peak,
            r.closure,
            if reaches_end10[i] {
                format!("{:.2e}", r.end_theta4_vs_ours - ends10[i][J4])
            } else {
                "- (ours reverses)".to_string()
            }
        );
    }

    // --- timings --------------------------------------------------------------------------
    {
        let mut g = c.benchmark_group("common task");
        for (o, &order) in ORDERS.iter().enumerate() {
            let ok = &ours_ok[o];
            g.bench_function(
                format!("order {order:>2} ({} of {n} cases)", ok.len()),
                |b| {
                    b.iter(|| {
                        for &i in ok {
                            black_box(ours(&cases[i], order).ok());
                        }
                    })
                },
            );
        }
        g.bench_function(
            format!("order 10, sampled 10 points a step ({n} cases)"),
            |b| {
                b.iter(|| {
                    for cs in &cases {
                        black_box(ours_sampled(cs).ok());
                    }
                })
            },
        );
        second_order_variants(&mut g, &cases, fastest, &tol10);
        g.finish();
    }
    {
        let mut g = c.benchmark_group("common task, coarse");
        g.bench_function(
            format!("order 10, truncation {COARSE_TRUNCATION_RAD:e} ({n} cases)"),
            |b| {
                b.iter(|| {
                    for cs in &cases {
                        black_box(ours_coarse(cs).ok());
                    }
                })
            },
        );
        second_order_variants(&mut g, &cases, fastest_coarse, &tol_coarse);
        g.finish();
    }
    {
        let mut g = c.benchmark_group("crossing");
        for (o, &order) in ORDERS.iter().enumerate() {
            let ok = &crossing_ok[o];
            g.bench_function(
                format!("order {order:>2} ({} of {n} cases)", ok.len()),
                |b| {
                    b.iter(|| {
                        for &i in ok {
                            black_box(crossing(&cases[i], order).ok());
                        }
                    })
                },
            );
        }
        g.finish();
    }
    {
        let mut g = c.benchmark_group("k side by side");
        for (robot, deg) in K_TIMED {
            let Some(i) = cases
                .iter()
                .position(|cs| cs.robot == robot && (cs.deflection_deg - deg).abs() < 1e-9)
            else {
                eprintln!("no case {robot} {deg}°");
                continue;
            };
            let cs = &cases[i];
            let solver = k_solver(tol(i));
            g.bench_function(
                format!("{}: k, {} points", cs.label, k_points(cs).len()),
                |b| b.iter(|| black_box(k_track(cs, &arms[i], &solver, false))),
            );
            g.bench_function(format!("{}: ours order 10", cs.label), |b| {
                b.iter(|| black_box(ours(cs, 10).ok()))
            });
            let pts = ours_sampled(cs).map_or(0, |t| t.samples.len());
            g.bench_function(format!("{}: ours order 10, {pts} points", cs.label), |b| {
                b.iter(|| black_box(ours_sampled(cs).ok()))
            });
            let f = cs.follower(10);
            for (name, corrector) in [
                ("Newton to tolerance", fastest),
                ("sampled", Corrector::Sampled),
                ("one iteration", Corrector::OneIteration),
                ("dense", Corrector::Dense),
            ] {
                let st = PcSettings {
                    corrector,
                    tol: tol(i),
                    measure_mid: false,
                };
                g.bench_function(format!("{}: second order, {name}", cs.label), |b| {
                    b.iter(|| black_box(second_order(&f, &cs.start, cs.end_theta9(), st).ok()))
                });
            }
        }
        g.finish();
    }
}

/// The four ways of using the second-order follower (docs/benchmarks.md), each case
/// run to its closure error `tol[i]`; `fastest` is the swept Newton-to-tolerance setting.
fn second_order_variants(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    cases: &[Case],
    fastest: Corrector,
    tol: &[f64],
) {
    let n = cases.len();
    for (name, corrector) in [
        ("Newton to tolerance", fastest),
        ("sampled", Corrector::Sampled),
        ("one iteration", Corrector::OneIteration),
        ("dense", Corrector::Dense),
    ] {
        g.bench_function(format!("second order, {name} ({n} cases)"), |b| {
            b.iter(|| {
                for (i, cs) in cases.iter().enumerate() {
                    let st = PcSettings {
                        corrector,
                        tol: tol[i],
                        measure_mid: false,
                    };
                    let f = cs.follower(10);
                    black_box(second_order(&f, &cs.start, cs.end_theta9(), st).ok());
                }
            })
        });
    }
}

criterion_group! {
    name = peers;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = benches
}
criterion_main!(peers);
