//! The data of `plan --plot`'s figures: the paper-sign, degree view of the curves, built once
//! per case and per task and rendered by [`super::svg`] (DESIGN 12).
//!
//! - [`CaseFigure`]: θ4 against θ9 as in the paper's Figs. 4-7 (Section 4): every branch of the
//!   actual path over the task's window, the crossing as sampled in the trajectory CSV (the
//!   maneuver drawn apart, its step ends marked), θ9ref / θ4ref, θ9sing of each side and the
//!   Limit's slope through (θ9ref, θ4ref);
//! - [`WristMap`]: the wrist map of Figs. 8-9 (Section 4.1.1): the pole of joint 6 (and, on the
//!   maneuver, the pole of joint 8) in stereographic projection centred on the pole of joint 4;
//! - [`SweepFigure`]: deviation, class and Limit against deflection, Tables 2-3 at a glance.
//!
//! Units: degrees; θ9 and C4/C9 in the paper's sign ([`crate::kinematics::joints`]); θ4 as in the
//! trajectory CSV (shifted by whole turns into the URDF's range, DESIGN 11.7).

use super::rows::SummaryRow;
use crate::case::batch::PlanReport;
use crate::case::batch::Status;
use crate::case::plan::CasePlan;
use crate::case::setup::case_loop;
use crate::kinematics::closed_loop::{ClosedLoop, LoopPosture, RobotModel};
use crate::kinematics::joints::{ratio_paper, theta9_paper, J3, J4, J6, J8, J9};
use crate::method::classes::PathClass;
use crate::method::maneuver::execute::Segment;
use crate::task::{Case, Task};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// A point of a figure: (abscissa, ordinate), in the figure's units (degrees).
pub(crate) type Point = (f64, f64);

/// Most points kept of one actual-path branch (every n-th sample beyond; the curves are smooth
/// at that density).
pub(crate) const MAX_BRANCH_POINTS: usize = 2000;

/// One case's figures: θ4 against θ9 (Figs. 4-7) and its wrist map (Figs. 8-9).
#[derive(Clone, Debug)]
pub(crate) struct CaseFigure {
    /// Case name.
    pub name: String,
    /// Robot name (the URDF's).
    pub robot: String,
    /// Tool deflection (deg); for a seam its equivalent deflection (DESIGN 15.4).
    pub deflection_deg: f64,
    /// Class of the actual path.
    pub class: PathClass,
    /// Least-maximum deviation θ7* (deg).
    pub deviation_deg: f64,
    /// The Limit: the maneuver's peak C4/C9 (paper sign, dimensionless: deg of θ4 per deg of θ9).
    pub limit_c4_per_c9: f64,
    /// θ9ref (deg, paper sign).
    pub theta9_ref_deg: f64,
    /// θ4ref (deg), shifted by the trajectory's whole turns.
    pub theta4_ref_deg: f64,
    /// θ9sing before and after (deg, paper sign).
    pub theta9_sing_deg: [f64; 2],
    /// Every branch of the actual path, (θ9, θ4) in degrees: unwrapped along the branch and
    /// shifted by the whole turns that bring it nearest the crossing.
    pub branches: Vec<Vec<Point>>,
    /// The crossing's samples, (θ9, θ4) in degrees, exactly as in the trajectory CSV: the actual
    /// path before the maneuver, the maneuver (`avoid`) and the actual path after it.
    pub crossing: [Vec<Point>; 3],
    /// The ends of the maneuver's execution steps (and the start of the first), (θ9, θ4).
    pub step_ends: Vec<Point>,
    /// The wrist map.
    pub wrist: WristMap,
}

/// The wrist map of Figs. 8-9: stereographic projection from the antipode of the pole of
/// joint 4 onto the plane normal to it, in a frame fixed in the link before joint 4 (axes
/// ω4 and the part of ω3 normal to it), turned so that the polar angle of the pole of joint 6
/// reads θ4 at the crossing's sample farthest from the pole of joint 4 (on the other side of
/// the pole, where θ5 has passed its value at ω4 ∥ ω6, it reads θ4 + 180°). A pole at angle α from the pole of joint 4 lies at the
/// radius `2 tan(α/2)` (in degrees: ≈ α near the centre), so joint 5 sets the radius and joint 4
/// the polar angle (Section 4.1.1).
#[derive(Clone, Debug, Default)]
pub(crate) struct WristMap {
    /// The pole of joint 6 along every actual-path branch (map coordinates, deg).
    pub branches: Vec<Vec<Point>>,
    /// The pole of joint 6 along the crossing: before, the maneuver, after.
    pub crossing_j6: [Vec<Point>; 3],
    /// The pole of joint 8 (the desired tool direction) along the maneuver.
    pub maneuver_j8: Vec<Point>,
    /// Arcs of joint 7 from the pole of joint 8 to the pole of joint 6 at the maneuver's step
    /// ends (the tool deviation θ7), each as a few points of the projected great circle.
    pub arcs: Vec<Vec<Point>>,
    /// The arc of the least-maximum deviation θ7* (at θ9ref).
    pub least_max_arc: Vec<Point>,
}

/// The wrist-map projection of one loop (see [`WristMap`]).
struct Projection<'a> {
    lp: &'a ClosedLoop,
    /// Turn of the polar angle (rad).
    offset: f64,
}

impl<'a> Projection<'a> {
    /// The projection of `lp` turned so that the polar angle of the pole of joint 6 reads θ4 at
    /// the crossing's sample of `p` farthest from the pole of joint 4 (at the least-maximum
    /// point the poles of joints 4 and 6 nearly meet: no angle there).
    fn turned(lp: &'a ClosedLoop, p: &CasePlan) -> Self {
        let mut proj = Projection { lp, offset: 0.0 };
        let far = p.samples.iter().max_by(|a, b| {
            let r = |q: &LoopPosture| {
                let (x, y) = proj.pole(q, J6);
                x.hypot(y)
            };
            r(&a.q).total_cmp(&r(&b.q))
        });
        proj.offset = far.map_or(0.0, |s| proj.raw_angle(&s.q) - s.q[J4]);
        proj
    }

    /// The frame (x, y, z) fixed in the link before joint 4 at `q`: z = ω4, x the part of ω3
    /// normal to it.
    fn frame(&self, q: &LoopPosture) -> [Vector3<f64>; 3] {
        let s = self.lp.joint_screws(q);
        let z = s[J4].w.normalize();
        let a = s[J3].w;
        let mut x = a - z * a.dot(&z);
        if x.norm() < 1e-9 {
            // ω3 ∥ ω4 (not a robot of the paper's kind): any normal fixed in ground
            let g = if z.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            x = g - z * g.dot(&z);
        }
        let x = x.normalize();
        [x, z.cross(&x), z]
    }

    /// The map point of direction `v` in the frame `f` (deg).
    fn point(&self, f: &[Vector3<f64>; 3], v: &Vector3<f64>) -> Point {
        let v = v.normalize();
        let alpha = f[2].dot(&v).clamp(-1.0, 1.0).acos();
        let phi = f[1].dot(&v).atan2(f[0].dot(&v)) - self.offset;
        let r = (2.0 * (0.5 * alpha).tan()).to_degrees();
        (r * phi.cos(), r * phi.sin())
    }

    /// The polar angle of the pole of joint 6 at `q`, unturned (rad).
    fn raw_angle(&self, q: &LoopPosture) -> f64 {
        let f = self.frame(q);
        let v = self.lp.joint_screws(q)[J6].w;
        f[1].dot(&v).atan2(f[0].dot(&v))
    }

    /// The map point of the pole of `joint` at `q`.
    fn pole(&self, q: &LoopPosture, joint: usize) -> Point {
        let f = self.frame(q);
        self.point(&f, &self.lp.joint_screws(q)[joint].w)
    }

    /// The arc of joint 7 at `q`: from the pole of joint 8 to the pole of joint 6 along their
    /// great circle, `n` + 1 points.
    fn arc(&self, q: &LoopPosture, n: usize) -> Vec<Point> {
        let f = self.frame(q);
        let s = self.lp.joint_screws(q);
        let (a, b) = (s[J8].w.normalize(), s[J6].w.normalize());
        let omega = a.dot(&b).clamp(-1.0, 1.0).acos();
        (0..=n)
            .map(|i| {
                let t = i as f64 / n as f64;
                let v = if omega < 1e-12 {
                    a
                } else {
                    (a * ((1.0 - t) * omega).sin() + b * (t * omega).sin()) / omega.sin()
                };
                self.point(&f, &v)
            })
            .collect()
    }
}

/// Unwraps a sequence of angles (rad) so that no step exceeds half a turn.
pub(crate) fn unwrap(angles: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for a in angles {
        let v = match out.last() {
            Some(&p) => a - ((a - p) / TAU).round() * TAU,
            None => a,
        };
        out.push(v);
    }
    out
}

/// The whole turns (deg, a multiple of 360) that bring `branch` nearest to any point of
/// `near` (both (θ9, θ4) in degrees), judged on at most 200 points of each; 0 if `near` is empty.
pub(crate) fn nearest_turns(branch: &[Point], near: &[Point]) -> f64 {
    if near.is_empty() || branch.is_empty() {
        return 0.0;
    }
    let thin = |p: &[Point]| -> Vec<Point> {
        let k = p.len().div_ceil(200).max(1);
        p.iter().step_by(k).copied().collect()
    };
    let (b, n) = (thin(branch), thin(near));
    let distance = |shift: f64| {
        b.iter()
            .flat_map(|p| n.iter().map(move |c| (p.0 - c.0).hypot(p.1 + shift - c.1)))
            .fold(f64::INFINITY, f64::min)
    };
    (-3..=3)
        .map(|k| 360.0 * k as f64)
        .min_by(|a, b| {
            distance(*a)
                .total_cmp(&distance(*b))
                .then(a.abs().total_cmp(&b.abs()))
        })
        .unwrap_or(0.0)
}

/// Every `k`-th element of `items` (and the last), at most about `max` of them.
fn thinned<T: Copy>(items: &[T], max: usize) -> Vec<T> {
    let k = items.len().div_ceil(max.max(1)).max(1);
    let mut out: Vec<T> = items.iter().step_by(k).copied().collect();
    if let Some(&last) = items.last() {
        if !(items.len() - 1).is_multiple_of(k) {
            out.push(last);
        }
    }
    out
}

/// The index of a crossing's segment in `[before, avoid, after]`.
fn segment_index(s: Segment) -> usize {
    match s {
        Segment::Before => 0,
        Segment::Avoid => 1,
        Segment::After => 2,
    }
}

impl CaseFigure {
    /// The figures of one planned case `c`; `lp` is the case's loop
    /// ([`crate::case::setup::case_loop`]), `robot` the robot's name.
    pub(crate) fn new(robot: &str, c: &Case, p: &CasePlan, lp: &ClosedLoop) -> Self {
        let deg = f64::to_degrees;
        // the trajectory's whole-turn shift of joint 4 (DESIGN 11.7), the same for every sample
        let turn = p
            .samples
            .first()
            .map_or(0.0, |s| s.joints_rad[J4] - s.q[J4]);
        let crossing = crossing_points(p);
        let theta9_ref = theta9_paper(p.least_max.q[J9]);
        let avoid_steps = avoid_step_ends(p);
        let step_ends = avoid_steps
            .iter()
            .map(|q| (deg(theta9_paper(q[J9])), deg(q[J4] + turn)))
            .collect();
        let all_crossing: Vec<Point> = crossing.iter().flatten().copied().collect();
        let m = &p.plan;
        CaseFigure {
            name: c.name.clone(),
            robot: robot.to_string(),
            // a seam is drawn at its equivalent deflection (DESIGN 15.4), as in the sweep
            deflection_deg: match c.seam {
                None => deg(c.deflection_rad),
                Some(_) => p.equivalent_deflection_rad.map_or(f64::NAN, deg),
            },
            class: p.class,
            deviation_deg: deg(p.deviation()),
            limit_c4_per_c9: ratio_paper(m.peak_ratio()),
            theta9_ref_deg: deg(theta9_ref),
            theta4_ref_deg: deg(theta4_ref(p, theta9_ref)),
            theta9_sing_deg: m.halves.map(|h| deg(theta9_paper(h.start.theta9_sing_rad))),
            branches: branch_points(p, &all_crossing),
            crossing,
            step_ends,
            wrist: WristMap::new(p, lp, &avoid_steps),
        }
    }
}

/// The crossing's samples as (θ9, θ4) in degrees (θ9 in the paper's sign, θ4 as in the
/// trajectory CSV), by segment: before the maneuver, the maneuver (`avoid`), after it.
fn crossing_points(p: &CasePlan) -> [Vec<Point>; 3] {
    let deg = f64::to_degrees;
    let mut crossing: [Vec<Point>; 3] = Default::default();
    for s in &p.samples {
        crossing[segment_index(s.segment)].push((deg(s.theta9_paper_rad()), deg(s.joints_rad[J4])));
    }
    crossing
}

/// θ4ref (rad), shifted by the whole turns of the crossing's sample nearest θ9ref
/// (`theta9_ref`, rad, paper sign).
fn theta4_ref(p: &CasePlan, theta9_ref: f64) -> f64 {
    let lm4 = p.least_max.q[J4];
    let near = p.samples.iter().min_by(|a, b| {
        (a.theta9_paper_rad() - theta9_ref)
            .abs()
            .total_cmp(&(b.theta9_paper_rad() - theta9_ref).abs())
    });
    near.map_or(lm4, |s| {
        lm4 + ((s.joints_rad[J4] - lm4) / TAU).round() * TAU
    })
}

/// The postures at the maneuver's step ends, with the start of its first step.
fn avoid_step_ends(p: &CasePlan) -> Vec<&LoopPosture> {
    let mut v = Vec::new();
    let mut steps = p
        .crossing
        .steps
        .iter()
        .filter(|s| s.segment == Segment::Avoid);
    if let Some(first) = steps.next() {
        v.push(&first.step.start);
        v.push(&first.step.end);
    }
    v.extend(steps.map(|s| &s.step.end));
    v
}

/// Every branch of the actual path as (θ9, θ4) in degrees, at most [`MAX_BRANCH_POINTS`] each:
/// θ4 unwrapped along the branch, then shifted by the whole turns that bring it nearest to
/// `crossing` (the crossing's points, as in [`crossing_points`]).
fn branch_points(p: &CasePlan, crossing: &[Point]) -> Vec<Vec<Point>> {
    let deg = f64::to_degrees;
    p.actual_path
        .iter()
        .map(|t| {
            let samples = thinned(&t.samples, MAX_BRANCH_POINTS);
            let th4 = unwrap(samples.iter().map(|s| s.q[J4]));
            let pts: Vec<Point> = samples
                .iter()
                .zip(th4)
                .map(|(s, a)| (deg(theta9_paper(s.q[J9])), deg(a)))
                .collect();
            let shift = nearest_turns(&pts, crossing);
            pts.into_iter().map(|(x, y)| (x, y + shift)).collect()
        })
        .collect()
}

impl WristMap {
    /// The wrist map of a planned case on its loop `lp`; `avoid_steps` are the maneuver's step
    /// ends ([`avoid_step_ends`]), where the joint-7 arcs are drawn.
    fn new(p: &CasePlan, lp: &ClosedLoop, avoid_steps: &[&LoopPosture]) -> Self {
        let proj = Projection::turned(lp, p);
        let mut crossing_j6: [Vec<Point>; 3] = Default::default();
        let mut maneuver_j8 = Vec::new();
        for s in &p.samples {
            crossing_j6[segment_index(s.segment)].push(proj.pole(&s.q, J6));
            if s.segment == Segment::Avoid {
                maneuver_j8.push(proj.pole(&s.q, J8));
            }
        }
        WristMap {
            branches: p
                .actual_path
                .iter()
                .map(|t| {
                    thinned(&t.samples, MAX_BRANCH_POINTS)
                        .iter()
                        .map(|s| proj.pole(&s.q, J6))
                        .collect()
                })
                .collect(),
            crossing_j6,
            maneuver_j8,
            arcs: avoid_steps.iter().map(|q| proj.arc(q, 8)).collect(),
            least_max_arc: proj.arc(&p.least_max.q, 16),
        }
    }
}

/// One planned case of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SweepPoint {
    /// Case name.
    pub case: String,
    /// Tool deflection (deg).
    pub deflection_deg: f64,
    /// Least-maximum deviation (deg).
    pub deviation_deg: f64,
    /// The Limit (the maneuver's peak C4/C9, paper sign).
    pub limit_c4_per_c9: f64,
    /// Class of the actual path.
    pub class: PathClass,
}

/// Deviation, class and Limit against deflection over a task's cases (Tables 2-3).
#[derive(Clone, Debug)]
pub(crate) struct SweepFigure {
    /// Robot name.
    pub robot: String,
    /// The planned cases, by increasing deflection.
    pub points: Vec<SweepPoint>,
    /// Names of the cases that failed (not drawn).
    pub failed: Vec<String>,
}

impl SweepFigure {
    /// The sweep of a task's rows (the values of `summary.csv`).
    pub(crate) fn new(robot: &str, rows: &[SummaryRow]) -> Self {
        let planned = |r: &&SummaryRow| r.status != Some(Status::Failed);
        let mut points: Vec<SweepPoint> = rows
            .iter()
            .filter(planned)
            .filter_map(|r| {
                // a seam is drawn at its equivalent deflection (DESIGN 15.4)
                let deflection_deg = r.deflection_deg.or(r.equivalent_deflection_deg)?;
                Some(SweepPoint {
                    case: r.case.clone(),
                    deflection_deg,
                    deviation_deg: r.deviation_deg?,
                    limit_c4_per_c9: r.limit_c4_per_c9.unwrap_or(f64::NAN),
                    class: r.actual_path?,
                })
            })
            .collect();
        points.sort_by(|a, b| a.deflection_deg.total_cmp(&b.deflection_deg));
        let failed = rows
            .iter()
            .filter(|r| r.status == Some(Status::Failed))
            .map(|r| r.case.clone())
            .collect();
        SweepFigure {
            robot: robot.to_string(),
            points,
            failed,
        }
    }

    /// The class bands along the deflection axis: (from, to, class), each run of equal class
    /// reaching halfway to its neighbours (half the neighbouring spacing beyond the ends).
    pub(crate) fn bands(&self) -> Vec<(f64, f64, PathClass)> {
        let p = &self.points;
        let mut out: Vec<(f64, f64, PathClass)> = Vec::new();
        for (i, pt) in p.iter().enumerate() {
            let x = pt.deflection_deg;
            let left = if i > 0 {
                0.5 * (p[i - 1].deflection_deg + x)
            } else {
                x - p.get(1).map_or(0.5, |n| 0.5 * (n.deflection_deg - x))
            };
            let right = if i + 1 < p.len() {
                0.5 * (p[i + 1].deflection_deg + x)
            } else {
                x + if i > 0 {
                    0.5 * (x - p[i - 1].deflection_deg)
                } else {
                    0.5
                }
            };
            match out.last_mut() {
                Some(b) if b.2 == pt.class => b.1 = right,
                _ => out.push((left, right, pt.class)),
            }
        }
        out
    }
}

/// The figures of every planned case (`plan --plot`): (case name, figure). Line seams are not
/// drawn: the figures' θ9 axes are angles ([`undrawn_lines`]).
pub(crate) fn case_figures(report: &PlanReport) -> Vec<(&str, CaseFigure)> {
    report
        .cases
        .iter()
        .filter_map(|c| {
            let p = c.outcome.as_ref().ok()?;
            let f = case_figure(&report.model, &report.task, &c.case, p)?;
            Some((c.case.name.as_str(), f))
        })
        .collect()
}

/// The figures of one planned case `c` of `task` on `model` (with its samples, steps and actual
/// path: before [`CasePlan::slim`]); `None` for a line seam, which is not drawn.
pub(crate) fn case_figure(
    model: &RobotModel,
    task: &Task,
    c: &Case,
    p: &CasePlan,
) -> Option<CaseFigure> {
    if p.line {
        return None;
    }
    let lp = case_loop(model, task, c);
    Some(CaseFigure::new(&model.robot.name, c, p, &lp))
}

/// Planned line seams, which `--plot` does not draw as cases (DESIGN 15.3).
pub(crate) fn undrawn_lines(report: &PlanReport) -> usize {
    report
        .cases
        .iter()
        .filter(|c| c.outcome.as_ref().is_ok_and(|p| p.line))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrapping_removes_whole_turns_between_neighbours() {
        let a = unwrap([3.0, -3.0, -2.9, 3.1]);
        for w in a.windows(2) {
            assert!((w[1] - w[0]).abs() < 0.5, "{a:?}");
        }
        assert_eq!(a[0], 3.0);
    }

    #[test]
    fn a_branch_is_shifted_by_the_turns_that_bring_it_nearest() {
        let crossing = [(0.0, 10.0), (1.0, 20.0)];
        let branch = [(0.0, 10.0 - 360.0), (2.0, 30.0 - 360.0)];
        assert_eq!(nearest_turns(&branch, &crossing), 360.0);
        assert_eq!(nearest_turns(&crossing, &crossing), 0.0);
        assert_eq!(nearest_turns(&branch, &[]), 0.0);
    }

    #[test]
    fn thinning_keeps_the_ends() {
        let v: Vec<usize> = (0..10).collect();
        assert_eq!(thinned(&v, 4), vec![0, 3, 6, 9]);
        assert_eq!(thinned(&v, 100), v);
        let t = thinned(&v, 3);
        assert_eq!((t[0], *t.last().unwrap()), (0, 9));
    }
}
