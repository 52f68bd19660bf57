//! Exact values of our deflection construction (`tcp`, DESIGN 4), against the values an
//! independent implementation of the same geometry obtained, and the paper's structure
//! (Tables 2 and 3). Each boundary is located by a sweep plus bisection to 0.001°.
//!
//! Tolerances: a boundary is known to the bisection width (≤ 0.001°) and the DESIGN values are
//! rounded to the digits given (half a unit of the last digit), so |ours − DESIGN| must be below
//! their sum.

mod common;

use wristcross::engine::Follower;
use wristcross::kinematics::joints::{angle_diff, J7, J9};
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Robot;
use wristcross::kinematics::{ClosedLoop, LoopSetup, RobotModel, TiltCentre, DEFAULT_PIVOT_M};
use wristcross::method::halving_limit;
use wristcross::method::{actual_path_class, class_boundaries, classifying, path_class, PathClass};
use wristcross::method::{least_max_of, zero_deviation_deflection, Saddle};
use wristcross::method::{located, BIFURCATION_SIGMA};
use wristcross::method::{EventKind, Trace};
use wristcross::{case::Overrides, commands::analyze};

const WINDOW_DEG: f64 = 30.0;

fn model(urdf: &str) -> RobotModel {
    let path = common::repo_file(urdf);
    RobotModel::load(&LoadOptions::file(&path)).expect("model")
}

fn make_loop(m: &RobotModel, deflection: f64) -> ClosedLoop {
    m.closed_loop(LoopSetup {
        deflection_rad: deflection,
        pivot_m: DEFAULT_PIVOT_M,
        tilt: TiltCentre::Tcp,
        seam: None,
    })
}

fn class_at(m: &RobotModel, deflection: f64) -> PathClass {
    let lp = make_loop(m, deflection);
    path_class(&Follower::new(&lp), WINDOW_DEG.to_radians()).expect("classification")
}

fn boundaries(
    m: &RobotModel,
    from: f64,
    to: f64,
    step: f64,
) -> Vec<(PathClass, PathClass, f64, f64)> {
    let f = |d: f64| {
        let lp = make_loop(m, d);
        path_class(&Follower::new(&lp), WINDOW_DEG.to_radians())
    };
    class_boundaries(
        &f,
        from.to_radians(),
        to.to_radians(),
        step.to_radians(),
        1e-3f64.to_radians(),
    )
    .expect("sweep")
    .into_iter()
    .map(|b| {
        (
            b.below,
            b.above,
            b.deflection.to_degrees(),
            b.width.to_degrees(),
        )
    })
    .collect()
}

#[test]
fn m710ic50e_through_below_zero_reversal_to_14_098_through_above() {
    let m = model("urdf/m710ic50e.urdf");
    let b = boundaries(&m, -2.0, 16.0, 0.5);
    eprintln!("50E boundaries: {b:?}");
    assert_eq!(b.len(), 3, "{b:?}");
    // δ = 0: the reference posture is an exact singularity of the 50E (DESIGN 4.2); the sweep
    // lands on it, so the transition shows the Bifurcated point between its two neighbours
    assert_eq!(
        (b[0].0, b[0].1),
        (PathClass::Through, PathClass::Bifurcated)
    );
    assert_eq!(
        (b[1].0, b[1].1),
        (PathClass::Bifurcated, PathClass::Reversal)
    );
    assert!(b[0].2.abs() < 1e-3 && b[1].2.abs() < 1e-3);
    assert_eq!((b[2].0, b[2].1), (PathClass::Reversal, PathClass::Through));
    assert!(
        (b[2].2 - 14.098).abs() < 1e-3 + 5e-4,
        "upper boundary {}",
        b[2].2
    );
    assert!(b.iter().all(|x| x.3 <= 1e-3));
}

#[test]
fn m710ic50e_bifurcations_and_their_postures() {
    let m = model("urdf/m710ic50e.urdf");
    // lower: δ = 0, the least-maximum deviation equals δ (mirror symmetry) and vanishes at the
    // reference posture
    assert_eq!(class_at(&m, 0.0), PathClass::Bifurcated);
    let lp = make_loop(&m, 0.0);
    let lm = least_max_of(&Follower::new(&lp), Saddle::Reference).unwrap();
    assert!(lm.q.iter().all(|x| x.abs() < 1e-12), "{:?}", lm.q);
    // upper: bisect the Reversal|Through boundary to 1e-5° and read the posture where the
    // actual path's screw matrix comes closest to losing rank: the flipped-wrist point
    // (θ4 = 180°, θ5 = 0, θ2 ≈ −2.762°, θ3 ≈ 16.860°). At a distance Δδ from the bifurcation
    // the path misses the singular point by O(√Δδ) (a saddle), about 0.05° here.
    let f = |d: f64| {
        let lp = make_loop(&m, d);
        path_class(&Follower::new(&lp), WINDOW_DEG.to_radians())
    };
    let b = class_boundaries(
        &f,
        14.09f64.to_radians(),
        14.11f64.to_radians(),
        0.01f64.to_radians(),
        1e-5f64.to_radians(),
    )
    .unwrap();
    assert_eq!(b.len(), 1);
    let lp = make_loop(&m, b[0].deflection);
    let f = Follower::new(&lp);
    let lm = least_max_of(&f, Saddle::Reference).unwrap();
    let path = actual_path_class(&f, &lm, WINDOW_DEG.to_radians(), 1).unwrap();
    let q = lp
        .physical_joints(&path.closest_to_singular)
        .map(f64::to_degrees);
    eprintln!(
        "50E upper bifurcation at {:.6}°: σ_min {:.2e}, posture {q:?}",
        b[0].deflection.to_degrees(),
        path.min_sigma
    );
    assert!(
        angle_diff(q[3].to_radians(), std::f64::consts::PI)
            .abs()
            .to_degrees()
            < 0.1
    );
    assert!(q[4].abs() < 0.1);
    assert!((q[1] - -2.762).abs() < 1e-3 + 5e-4, "θ2 {}", q[1]);
    assert!((q[2] - 16.860).abs() < 1e-3 + 5e-4, "θ3 {}", q[2]);
    // and the path there is within a small multiple of the bisection's reach of rank loss,
    // while at δ = 14° it is far from it
    assert!(path.min_sigma < 1e-3);
    let far = make_loop(&m, 14f64.to_radians());
    let ff = Follower::new(&far);
    let lm_far = least_max_of(&ff, Saddle::Reference).unwrap();
    let p_far = actual_path_class(&ff, &lm_far, WINDOW_DEG.to_radians(), 1).unwrap();
    assert!(p_far.min_sigma > 10.0 * path.min_sigma && p_far.min_sigma > BIFURCATION_SIGMA);
}

#[test]
fn ma1400_one_s_curve_between_minus_0_2569_and_0_2842() {
    let m = model("urdf/ma1400.urdf");
    let b = boundaries(&m, -1.0, 1.0, 0.05);
    eprintln!("MA1400 boundaries: {b:?}");
    assert_eq!(b.len(), 2, "{b:?}");
    assert_eq!(
        (b[0].0, b[0].1),
        (PathClass::Through, PathClass::SCurves(1))
    );
    assert!((b[0].2 - -0.2569).abs() < 1e-3 + 5e-5, "lower {}", b[0].2);
    assert_eq!(
        (b[1].0, b[1].1),
        (PathClass::SCurves(1), PathClass::Through)
    );
    assert!((b[1].2 - 0.2842).abs() < 1e-3 + 5e-5, "upper {}", b[1].2);
}

#[test]
fn ma1400_bifurcates_near_0_0001_deg_on_each_branch() {
    let m = model("urdf/ma1400.urdf");
    for (saddle, theta4_deg) in [(Saddle::Reference, 0.0f64), (Saddle::Flipped, 180.0)] {
        let lm_at = |d: f64| {
            let lp = make_loop(&m, d);
            least_max_of(&Follower::new(&lp), saddle)
        };
        let (d, lm) = zero_deviation_deflection(&lm_at, 0.0).unwrap();
        let q = lm.q.map(f64::to_degrees);
        eprintln!(
            "MA1400 {saddle:?}: deviation vanishes at δ = {:.7}°, posture {q:?}",
            d.to_degrees()
        );
        // DESIGN 4.3: "both bifurcations (one per branch) at δ ≈ +0.0001°, with θ5 ≈ 2.967°"
        assert!(
            d.to_degrees() > 0.0 && d.to_degrees() < 0.0002,
            "{}",
            d.to_degrees()
        );
        assert!(lm.q[J7].abs() < 1e-12);
        assert!((q[4] - 2.967).abs() < 5e-4 + 1e-4, "θ5 {}", q[4]);
        assert!(
            angle_diff(lm.q[3], theta4_deg.to_radians())
                .abs()
                .to_degrees()
                < 0.1
        );
        assert_eq!(class_at(&m, d), PathClass::Bifurcated);
    }
}

#[test]
fn paper_tables_structure() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    // Table 3 (M-710iC/50E): every class as the paper's except the rows at or within 0.1° of
    // the paper's bifurcation (0.082-0.084°) and the Inflected row, which need the paper's
    // missing detail of the deflection construction (DESIGN 5).
    let r = analyze(
        &dir.join("tasks/table3_m710ic50e.yaml"),
        &Overrides::default(),
        |_, _| {},
    )
    .unwrap();
    assert_eq!(r.cases.len(), 13);
    for c in &r.cases {
        let a = c.outcome.as_ref().expect("case analysed");
        let p = c.paper.as_ref().expect("paper row");
        let near_paper_bifurcation = (p.deflection_deg - 0.083).abs() <= 0.1;
        if near_paper_bifurcation || p.actual_path == PathClass::Inflected {
            eprintln!(
                "50E {}: ours {} paper {} (excepted)",
                p.deflection_deg, a.class, p.actual_path
            );
            continue;
        }
        assert_eq!(a.class, p.actual_path, "50E row {}", p.deflection_deg);
    }
    // Table 2 (MA1400): the halving rule from 48 gives the paper's Limit for every through row
    let r = analyze(
        &dir.join("tasks/table2_ma1400.yaml"),
        &Overrides::default(),
        |_, _| {},
    )
    .unwrap();
    assert_eq!(r.cases.len(), 16);
    let mut checked = 0;
    for c in &r.cases {
        let a = c.outcome.as_ref().expect("case analysed");
        let p = c.paper.as_ref().expect("paper row");
        if p.actual_path != PathClass::Through {
            continue;
        }
        assert_eq!(
            a.class,
            PathClass::Through,
            "MA1400 row {}",
            p.deflection_deg
        );
        let limit = halving_limit(48.0, a.peak_ratio_paper());
        assert_eq!(
            limit,
            p.limit_c4_c9,
            "MA1400 row {}: peak {}",
            p.deflection_deg,
            a.peak_ratio_paper()
        );
        checked += 1;
    }
    assert_eq!(checked, 7);
}

#[test]
fn the_class_does_not_depend_on_the_window() {
    // An MA1400 with 10 mm of offset along joint 5 (the variant DESIGN 5 names) has a reversal
    // at 0.3° whose far field, 20-40° of θ9 away, has extrema of a gently varying C4/C9: they are
    // not the slope inflections of an Inflected reversal (Fig. 7), so widening the window must
    // not change the class.
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ma1400.urdf"),
    )
    .unwrap();
    let from = r#"<origin xyz="-0.045 0 0" rpy="0 0 0"/>"#;
    assert_eq!(text.matches(from).count(), 1);
    let text = text.replace(from, r#"<origin xyz="-0.045 0 0.010" rpy="0 0 0"/>"#);
    let robot = Robot::load(&LoadOptions::text(&text, "offset.urdf".as_ref())).unwrap();
    let m = RobotModel::from_robot(robot).unwrap();
    let lp = make_loop(&m, 0.3f64.to_radians());
    let f = Follower::new(&lp);
    let classes: Vec<PathClass> = [20.0f64, 30.0, 40.0]
        .iter()
        .map(|w| path_class(&f, w.to_radians()).unwrap())
        .collect();
    eprintln!("offset variant at 0.3°: classes for windows 20, 30, 40°: {classes:?}");
    assert!(
        classes.iter().all(|c| *c == PathClass::Reversal),
        "{classes:?}"
    );
}

/// The bounded search for the smallest σ of the actual path (`smallest_actual_path_sigma`,
/// which skips points whose lower bound ‖M⁻²‖_F^(−1/2) cannot beat the best) returns exactly
/// the point-by-point minimum of `actual_path_sigma`, and the first point reaching it, on
/// through, s-curve and reversal paths of both robots.
#[test]
fn smallest_sigma_equals_the_point_by_point_minimum() {
    use wristcross::method::actual_path_segments;
    use wristcross::method::locate;
    use wristcross::method::{actual_path_sigma, located, smallest_actual_path_sigma};
    use wristcross::method::{least_max, STATIONARITY_TOL};
    for (urdf, deflections) in [
        ("urdf/ma1400.urdf", [-8.0, -1.0, 0.5, 4.0]),
        ("urdf/m710ic50e.urdf", [-4.0, 1.0, 2.0, 8.0]),
    ] {
        let m = model(urdf);
        for d in deflections {
            let lp = make_loop(&m, f64::to_radians(d));
            let f = Follower::new(&lp);
            let lm = least_max(&f, &locate(&f).expect("locate"), STATIONARITY_TOL).expect("lm");
            let near = located(&f, &lm);
            let w = WINDOW_DEG.to_radians();
            let segs = actual_path_segments(&near, lm.q[J9] - w, lm.q[J9] + w, 2).expect("trace");
            let points: Vec<_> = segs
                .iter()
                .flat_map(|s| {
                    s.samples
                        .iter()
                        .filter(|x| x.step_end)
                        .map(|x| x.q)
                        .chain(s.events.iter().map(|e| e.q))
                })
                .collect();
            assert!(points.len() > 10, "{urdf} {d}°: {} points", points.len());
            let mut brute = (f64::INFINITY, points[0]);
            for q in &points {
                let s = actual_path_sigma(&near, q);
                if s < brute.0 {
                    brute = (s, *q);
                }
            }
            let fast = smallest_actual_path_sigma(&near, points.iter().copied()).expect("some");
            assert_eq!(fast.0, brute.0, "{urdf} {d}°");
            assert_eq!(fast.1, brute.1, "{urdf} {d}°");
        }
    }
}

/// `plan` and `path_class` classify from a trace at the classification tolerance (1e-9 rad,
/// `CLASS_TRUNCATION_TOL_RAD`) instead of the trajectories' 1e-12 rad. The class is topology:
/// which branches turn back and which events they have. So, case by case over both robots'
/// class boundaries, the coarser trace must find the same segments with the same exits, the
/// same events in the same order, singular features (turning points, the |C4/C9| peaks above 1)
/// within 1e-6 rad of θ9 of the exact trace's (5.7e-5°, below the 1e-4° the tables give θ9 to),
/// and therefore the same class. (The far-field extrema of a gently varying C4/C9 are flat, so
/// their place is ill-conditioned: only their kind and order are compared. At a true
/// singularity, class Bifurcated, no event is a simple root and only the class is compared.)
#[test]
fn the_classification_tolerance_finds_the_same_events_and_class() {
    let cases: Vec<(&str, Vec<f64>)> = vec![
        (
            "urdf/m710ic50e.urdf",
            (-32..=32).map(|i| f64::from(i) * 0.5).collect(),
        ),
        (
            "urdf/ma1400.urdf",
            (-10..=10)
                .map(|i| f64::from(i) * 0.1)
                .chain([-20.0, -8.0, -4.0, -2.0, 2.0, 4.0, 8.0])
                .collect(),
        ),
    ];
    let mut worst = 0.0_f64;
    let mut compared = 0;
    for (urdf, deflections) in cases {
        let m = model(urdf);
        for d in deflections {
            let lp = make_loop(&m, d.to_radians());
            let f = Follower::new(&lp);
            let Ok(lm) = least_max_of(&f, Saddle::Reference) else {
                continue;
            };
            let near = located(&f, &lm);
            let w = WINDOW_DEG.to_radians();
            let exact = actual_path_class(&near, &lm, w, 1);
            let coarse = actual_path_class(&classifying(&near), &lm, w, 1);
            let (exact, coarse) = match (exact, coarse) {
                (Ok(e), Ok(c)) => (e, c),
                (Err(_), Err(_)) => continue,
                (e, c) => panic!("{urdf} at {d}°: one trace failed: {e:?} / {c:?}"),
            };
            assert_eq!(exact.class, coarse.class, "{urdf} at {d}°");
            compared += 1;
            if exact.class == PathClass::Bifurcated {
                // at a true singularity the trace passes a branch point, where events are not
                // simple roots: only the class is defined there
                continue;
            }
            assert_eq!(
                exact.segments.len(),
                coarse.segments.len(),
                "{urdf} at {d}°"
            );
            for (a, b) in exact.segments.iter().zip(&coarse.segments) {
                assert_eq!(a.exit, b.exit, "{urdf} at {d}°");
                let kinds = |t: &Trace| t.events.iter().map(|e| e.kind).collect::<Vec<_>>();
                assert_eq!(kinds(a), kinds(b), "{urdf} at {d}°");
                for (x, y) in a.events.iter().zip(&b.events) {
                    assert_eq!(
                        x.is_singular_feature(),
                        y.is_singular_feature(),
                        "{urdf} at {d}°"
                    );
                    if x.is_singular_feature() || x.kind == EventKind::Turning {
                        worst = worst.max((x.q[J9] - y.q[J9]).abs());
                    }
                }
            }
        }
    }
    eprintln!("{compared} cases compared; singular features within {worst:.1e} rad of θ9");
    assert!(compared >= 80, "{compared}");
    assert!(worst < 1e-6, "{worst:e}");
}
