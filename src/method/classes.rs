//! Singularity analysis of one case (Sections 3.1, 3.2, 3.3, 3.4, 4, 4.1, 4.1.1): where the
//! singularity is, the least-maximum deviation, where the avoidance path meets the actual path
//! before and after, where the actual path's singular features lie (θ9sing), and what kind of
//! actual path the robot faces.
//!
//! Stages, each timed:
//! 1. *locate* (3.1): a closed posture on a path through ω4 ∥ ω6 at the given deflection (the
//!    construction posture; for the `pivot` tilt, corrected by joints 1, 2, 3, 5, 7, 8, then
//!    joint 5 driven back to ω4 ∥ ω6);
//! 2. *least maximum* (3.2): the saddle point of θ7 over θ4, θ5, θ6 ([`crate::least_max`]),
//!    giving θ9ref, θ4ref and the deviation;
//! 3. *actual path* (3.4, 4): the actual path traced over θ9ref ± window on every branch from
//!    both ends, with its turning points and inflections located by the roots of the series
//!    (Appendix B) — the data the classification is derived from;
//! 4. *intercepts and θ9sing* (3.3, 4.1, 3.4): adjusted paths at C4/C9 = ±6 (halved on
//!    rejection) from the least-maximum point outward to θ7 = 0, before and after; from each
//!    intercept the actual path is followed towards the singular region until the first
//!    turning point or inflection, θ9sing;
//! 5. *model* (4.1.1): the fit of Eqs. (4)-(5) and the real roots of Eq. (6).
//!
//! **Classification** ([`PathClass`], DESIGN 3.1), from what was located, with no threshold
//! tuned to the tables: *Bifurcated* when the traced actual path passes a true singularity (the
//! 6×7 matrix of joint screws 1-6 and 9 loses rank: its smallest singular value falls below
//! [`BIFURCATION_SIGMA`], a numerical zero) or the least-maximum deviation is a numerical zero;
//! else *Reversal* when a traced segment returns to the side it came from, *Inflected* if such a
//! segment has slope inflections (d²θ9/dθ4² = 0) besides its turning point; else *s-curves*
//! counted by the segments that turn back and forth while traversing; else *Through*.

use crate::closed_loop::{paper_theta9, LoopPosture, J7, J9};
use crate::error::SeriesError;
use crate::follow::{angle_diff, FollowSettings, Follower};
use crate::least_max::LeastMax;
use crate::trace::{Event, EventKind, Exit, Trace};
use nalgebra::{Matrix4, Matrix6, Vector4};
use serde::Serialize;
use std::time::Instant;

/// Smallest singular value of the actual path's screw matrix below which it meets a true
/// singularity (a numerical zero for unit screws with moments of order 1 m).
pub const BIFURCATION_SIGMA: f64 = 1e-7;
/// A least-maximum deviation below this (rad) is a numerical zero: the path meets a true
/// singularity.
pub const ZERO_DEVIATION: f64 = 1e-9;
/// First intercept ratio |C4/C9| (Section 4.1: ±6 worked for every reported case).
pub const INTERCEPT_RATIO: f64 = 6.0;

/// Classes of actual path (DESIGN 3.1, Tables 2 and 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum PathClass {
    /// θ9 monotone on every branch.
    Through,
    /// The number of branches that turn back and forth while still traversing (1 or 2).
    SCurves(usize),
    /// A turning point isolates segments of the actual path.
    Reversal,
    /// A reversal whose segment has slope inflections (Fig. 7).
    Inflected,
    /// The path meets a true singularity: the transition between classes.
    Bifurcated,
}

impl std::fmt::Display for PathClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PathClass::Through => write!(f, "Through"),
            PathClass::SCurves(1) => write!(f, "1 s-curve"),
            PathClass::SCurves(n) => write!(f, "{n} s-curves"),
            PathClass::Reversal => write!(f, "Reversal"),
            PathClass::Inflected => write!(f, "Inflected"),
            PathClass::Bifurcated => write!(f, "Bifurcated"),
        }
    }
}

/// Settings of the analysis.
#[derive(Clone, Copy, Debug)]
pub struct AnalysisSettings {
    /// Half-width of the θ9 window traced around θ9ref (rad).
    pub window: f64,
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        AnalysisSettings {
            window: 30f64.to_radians(),
        }
    }
}

/// Which side of the singularity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Side {
    /// Before the singularity (smaller θ9, paper sign).
    Before,
    /// After it.
    After,
}

/// The singular feature found on one side (Section 3.4).
#[derive(Clone, Copy, Debug)]
pub struct SideSingularity {
    /// The intercept of the adjusted path with the actual path (θ7 = 0).
    pub intercept: LoopPosture,
    /// The intercept ratio C4/C9 used (loop sign of θ9).
    pub ratio: f64,
    /// The first turning point or inflection from the intercept towards the singularity.
    pub event: Option<Event>,
}

/// Fit of the kinematic model of Section 4.1.1: `s − s0 = d(θ) tan θ`,
/// `d = d0 + dc cos θ + ds sin θ` (rad), with `θ = θ4 − θ4ref − offset` and `s = θ9 − θ9ref`
/// (paper sign): linear least squares over the inner third of the window for each θ4 offset of
/// a scan, keeping the best.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ModelFit {
    /// d0 (rad).
    pub d0: f64,
    /// dc (rad).
    pub dc: f64,
    /// ds (rad).
    pub ds: f64,
    /// Offset of s (rad): the paper lets the offsets of θ9 and θ4 move too (Fig. 7(b) shifts
    /// θ9 by 6.5° and takes θ4ref = 141.5°); both are fitted here.
    pub s0: f64,
    /// Offset of θ from θ4 − θ4ref (rad).
    pub theta4_offset: f64,
    /// RMS residual of s (rad).
    pub rms: f64,
    /// Largest number of real roots of Eq. (6) over the window.
    pub max_roots: usize,
    /// Largest number of traced actual-path points at one θ9 over the window.
    pub max_traced: usize,
    /// Fraction of θ9 grid values where the two counts agree.
    pub agreement: f64,
}

/// Wall-clock time of each stage (s).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct StageTimes {
    /// Locate the singularity (3.1).
    pub locate: f64,
    /// Least-maximum deviation (3.2).
    pub least_max: f64,
    /// Actual path over the window (3.4, 4).
    pub actual_path: f64,
    /// Intercepts and θ9sing (3.3, 3.4).
    pub singularities: f64,
    /// Model fit (4.1.1).
    pub model: f64,
}

/// Everything found for one case.
#[derive(Clone, Debug)]
pub struct CaseAnalysis {
    /// Tool deflection (rad).
    pub deflection: f64,
    /// The least-maximum point.
    pub least_max: LeastMax,
    /// The traced actual path segments.
    pub segments: Vec<Trace>,
    /// The class.
    pub class: PathClass,
    /// Smallest singular value of the actual path's screw matrix met.
    pub min_sigma: f64,
    /// Signed C4/C9 (loop sign) of largest magnitude on the actual path in the window.
    pub peak_ratio: f64,
    /// Before and after singularities.
    pub sides: [Option<SideSingularity>; 2],
    /// The model fit.
    pub model: Option<ModelFit>,
    /// Stage times.
    pub times: StageTimes,
}

impl CaseAnalysis {
    /// θ9ref, paper sign (rad).
    pub fn theta9_ref(&self) -> f64 {
        paper_theta9(self.least_max.q[J9])
    }
    /// θ4ref (rad).
    pub fn theta4_ref(&self) -> f64 {
        self.least_max.q[3]
    }
    /// The least-maximum deviation θ7* (rad).
    pub fn deviation(&self) -> f64 {
        self.least_max.q[J7]
    }
    /// θ9sing of a side, paper sign (rad); θ9ref where the deviation is zero (Section 3.4.1).
    pub fn theta9_sing(&self, side: Side) -> Option<f64> {
        if self.zero_deviation() {
            return Some(self.theta9_ref());
        }
        let s = self.sides[side as usize].as_ref()?;
        s.event.map(|e| paper_theta9(e.q[J9]))
    }

    /// Whether the least-maximum deviation is a numerical zero (the path meets a true
    /// singularity at the least-maximum point).
    pub fn zero_deviation(&self) -> bool {
        self.deviation().abs() < ZERO_DEVIATION
    }
    /// The peak C4/C9 with the paper's sign of θ9; `+∞` where the actual path has a turning
    /// point (its sign is then meaningless).
    pub fn peak_ratio_paper(&self) -> f64 {
        if self.peak_ratio.is_infinite() {
            f64::INFINITY
        } else {
            -self.peak_ratio
        }
    }
}

/// Smallest singular value of the 6×7 matrix of joint screws 1-6 and 9 at `q`.
fn actual_path_sigma(f: &Follower, q: &LoopPosture) -> f64 {
    let s = f.lp.joint_screws(q);
    let cols = [0, 1, 2, 3, 4, 5, J9];
    let mut m = Matrix6::<f64>::zeros();
    for &c in &cols {
        let v = s[c].to_vector();
        m += v * v.transpose();
    }
    m.symmetric_eigenvalues().min().max(0.0).sqrt()
}

/// Whether two actual-path postures are the same robot posture (physical joints, θ4 and θ6
/// modulo a turn) at the same θ9.
pub fn same_robot_posture(a: &LoopPosture, b: &LoopPosture) -> bool {
    let pa = crate::closed_loop::physical_joints(a);
    let pb = crate::closed_loop::physical_joints(b);
    (0..6).all(|j| angle_diff(pa[j], pb[j]).abs() < 1e-6) && (a[J9] - b[J9]).abs() < 1e-9
}

impl Follower<'_> {
    /// Stage 1 (Section 3.1): a closed posture with ω4 ∥ ω6 at this deflection.
    pub fn locate(&self) -> Result<LoopPosture, SeriesError> {
        let q = self.closed_start()?;
        let target = self.lp.reference[4];
        if (q[4] - target).abs() < 1e-15 {
            return Ok(q);
        }
        // drive joint 5 back to ω4 ∥ ω6, joints 1, 2, 3, 7, 8, 9 passive, 4 and 6 held
        let roles = crate::series::Roles::with_passive(&[0, 1, 2, J7, crate::closed_loop::J8, J9]);
        let steps = self.move_joint_to(&q, &roles, 4, target)?;
        Ok(steps.last().map_or(q, |s| s.end))
    }

    /// Traces the actual path between θ9 = `first` and θ9 = `second` (rad, loop sign) on every
    /// branch: from each branch point at `first` towards `second`, then from the branch points
    /// at `second` that no trace has ended on back towards `first`; `sub` samples per step.
    pub fn actual_path_segments(
        &self,
        first: f64,
        second: f64,
        sub: usize,
    ) -> Result<Vec<Trace>, SeriesError> {
        let ends = [
            self.actual_path_points(first)?,
            self.actual_path_points(second)?,
        ];
        let mut covered = [vec![false; ends[0].len()], vec![false; ends[1].len()]];
        let mut out = Vec::new();
        for (pass, target) in [(0, second), (1, first)] {
            for i in 0..ends[pass].len() {
                if covered[pass][i] {
                    continue;
                }
                let s = ends[pass][i];
                let tr = self.trace_actual(&s, target, sub)?;
                let end = tr.samples.last().map_or(s, |x| x.q);
                // the trace ended at one of the two ends: mark the branch point it ended on
                let at = usize::from((end[J9] - first).abs() > (end[J9] - second).abs());
                for (k, p) in ends[at].iter().enumerate() {
                    if same_robot_posture(p, &end) {
                        covered[at][k] = true;
                    }
                }
                out.push(tr);
            }
        }
        Ok(out)
    }

    /// Stage 4 for one side: the intercept at ratio ±6, halved on rejection (Section 4.1), and
    /// the first singular feature from there towards the singularity (Section 3.4).
    pub fn side_singularity(
        &self,
        lm: &LoopPosture,
        side: Side,
        window: f64,
    ) -> Result<Option<SideSingularity>, SeriesError> {
        // paper-sign before = smaller paper θ9 = larger loop θ9
        let outward = match side {
            Side::Before => 1.0,
            Side::After => -1.0,
        };
        let end = lm[J9] + outward * window;
        let mut magnitude = INTERCEPT_RATIO;
        while magnitude >= 0.1 {
            let mut best: Option<(f64, LoopPosture, f64)> = None;
            for sign in [1.0, -1.0] {
                let ratio = sign * magnitude;
                let Some(q) = self.intercept(lm, end, ratio)? else {
                    continue;
                };
                // accept an intercept from which the actual path leads outward to the window
                // edge without turning back: it lies on the segment that the traversal
                // arrives on (before) or leaves by (after), which is what the paper's sign
                // conditions on slope, curvature and its rate of change select (Section 4.1);
                // inflections far out (d(θ) of Eq. (5) varying) do not disqualify it
                let out = self.trace_actual(&q, end, 1)?;
                if out.exit == Exit::End && out.count(EventKind::Turning) == 0 {
                    let dist = (q[J9] - lm[J9]).abs();
                    if best.is_none_or(|b| dist < b.0) {
                        best = Some((dist, q, ratio));
                    }
                }
            }
            if let Some((_, q, ratio)) = best {
                let toward = lm[J9] - outward * window;
                let tr = self.trace_actual_to_event(&q, toward)?;
                return Ok(Some(SideSingularity {
                    intercept: q,
                    ratio,
                    event: tr.events.iter().find(|e| e.is_singular_feature()).copied(),
                }));
            }
            magnitude *= 0.5;
        }
        Ok(None)
    }

    /// The adjusted path at constant `ratio` (loop sign) from `start` towards `end` (θ9, rad,
    /// loop sign) until θ7 reaches zero (Appendix B, `findZeroAngleDerivative(0)` on joint 7),
    /// then placed exactly on the actual path. `None` if θ7 does not reach zero before `end`.
    pub fn intercept(
        &self,
        start: &LoopPosture,
        end: f64,
        ratio: f64,
    ) -> Result<Option<LoopPosture>, SeriesError> {
        let rate = (end - start[J9]).signum();
        let roles = |q: &LoopPosture, h_plan: f64| self.adjusted_roles(q, rate, ratio, h_plan);
        let travel = (end - start[J9]).abs();
        let Some(mut p) = self.find_zero_angle_derivative(start, &roles, J7, 0, 0.0, travel)?
        else {
            return Ok(None);
        };
        if (p[J9] - start[J9]).abs() < 1e-9 {
            // θ7 is already zero at the start: no intercept away from it
            return Ok(None);
        }
        p[J7] = 0.0;
        Ok(Some(self.correct(&p, &crate::follow::ROBOT_JOINTS)?))
    }

    /// Stage 3: the actual path over θ9ref ± `window`, its class, the smallest singular value
    /// of its screw matrix and its peak C4/C9.
    pub fn actual_path_class(&self, lm: &LeastMax, window: f64) -> Result<ActualPath, SeriesError> {
        let (lo, hi) = (lm.q[J9] - window, lm.q[J9] + window);
        let segments = match self.actual_path_segments(lo, hi, 2) {
            Ok(s) => s,
            // at zero deviation the least-maximum point is on the actual path and is a true
            // singularity: a trace that meets it exactly cannot pass in either parameterisation
            Err(SeriesError::SingularPassive { .. } | SeriesError::StepTooSmall { .. })
                if lm.q[J7].abs() < ZERO_DEVIATION =>
            {
                return Ok(ActualPath {
                    segments: Vec::new(),
                    class: PathClass::Bifurcated,
                    min_sigma: 0.0,
                    closest_to_singular: lm.q,
                    peak_ratio: f64::INFINITY,
                });
            }
            Err(e) => return Err(e),
        };
        let mut min_sigma = f64::INFINITY;
        let mut at = lm.q;
        for seg in &segments {
            let points = seg
                .samples
                .iter()
                .filter(|s| s.step_end)
                .map(|s| s.q)
                .chain(seg.events.iter().map(|e| e.q));
            for q in points {
                let sigma = actual_path_sigma(self, &q);
                if sigma < min_sigma {
                    min_sigma = sigma;
                    at = q;
                }
            }
        }
        let peak_ratio = segments
            .iter()
            .map(|s| s.peak_ratio())
            .fold(0.0_f64, |a, r| if r.abs() > a.abs() { r } else { a });
        let class = classify(&segments, min_sigma, lm.q[J7]);
        Ok(ActualPath {
            segments,
            class,
            min_sigma,
            closest_to_singular: at,
            peak_ratio,
        })
    }

    /// The class of the actual path at this loop's deflection (stages 1-3 only).
    pub fn path_class(&self, window: f64) -> Result<PathClass, SeriesError> {
        let q0 = self.locate()?;
        let lm = self.least_max(&q0, 1e-12)?;
        Ok(self.located(&lm).actual_path_class(&lm, window)?.class)
    }

    /// This follower with the singular point of `lm` known (the step limits of Section 3.4).
    pub fn located(&self, lm: &LeastMax) -> Follower<'_> {
        Follower {
            lp: self.lp,
            settings: FollowSettings {
                singular_point: Some((lm.q[J9], lm.q[3])),
                ..self.settings
            },
        }
    }

    /// Analyses one case (all stages).
    pub fn analyze(&self, settings: &AnalysisSettings) -> Result<CaseAnalysis, SeriesError> {
        let mut times = StageTimes::default();
        let t = Instant::now();
        let q0 = self
            .locate()
            .map_err(|e| e.in_stage("locating the singularity (Section 3.1)"))?;
        times.locate = t.elapsed().as_secs_f64();

        let t = Instant::now();
        let lm = self
            .least_max(&q0, 1e-12)
            .map_err(|e| e.in_stage("least-maximum deviation (Section 3.2)"))?;
        times.least_max = t.elapsed().as_secs_f64();

        // from here on the singular point is known (Section 3.4 step limits)
        let located = self.located(&lm);
        let t = Instant::now();
        let w = settings.window;
        let path = located
            .actual_path_class(&lm, w)
            .map_err(|e| e.in_stage("actual path over the window (Section 3.4)"))?;
        let ActualPath {
            segments,
            class,
            min_sigma,
            peak_ratio,
            ..
        } = path;
        times.actual_path = t.elapsed().as_secs_f64();

        let t = Instant::now();
        // Section 3.4.1: below a numerically zero deviation the least-maximum point is on the
        // actual path at a true singularity; θ9sing = θ9ref and no intercept is sought
        let sides = if lm.q[J7].abs() < ZERO_DEVIATION {
            [None, None]
        } else {
            let stage = "intercepts and θ9sing (Sections 3.3, 3.4, 4.1)";
            [
                located
                    .side_singularity(&lm.q, Side::Before, w)
                    .map_err(|e| e.in_stage(stage))?,
                located
                    .side_singularity(&lm.q, Side::After, w)
                    .map_err(|e| e.in_stage(stage))?,
            ]
        };
        times.singularities = t.elapsed().as_secs_f64();

        let t = Instant::now();
        let model = fit_model(&segments, &lm.q, w);
        times.model = t.elapsed().as_secs_f64();

        Ok(CaseAnalysis {
            deflection: self.lp.setup.deflection,
            least_max: lm,
            segments,
            class,
            min_sigma,
            peak_ratio,
            sides,
            model,
            times,
        })
    }
}

/// Which least-maximum saddle: the one at the reference posture (θ4 = θ4*), or the one of the
/// flipped wrist (θ4 + π, θ6 − π), the other inverse-kinematic branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Saddle {
    /// From the construction posture.
    Reference,
    /// From the flipped wrist.
    Flipped,
}

impl Follower<'_> {
    /// The least-maximum point of one saddle.
    pub fn least_max_of(&self, saddle: Saddle) -> Result<LeastMax, SeriesError> {
        let q0 = self.locate()?;
        let start = match saddle {
            Saddle::Reference => q0,
            Saddle::Flipped => {
                let mut q = q0;
                q[3] += std::f64::consts::PI;
                q[5] -= std::f64::consts::PI;
                // close the loop again with joints 1, 2, 3, 5, 7, 8 (4, 6, 9 held)
                self.correct(&q, &[0, 1, 2, 4, J7, crate::closed_loop::J8])?
            }
        };
        self.least_max(&start, 1e-12)
    }
}

/// The deflection (rad) at which the least-maximum deviation of a saddle vanishes: there the
/// path meets a true singularity (a bifurcation, Tables 2 and 3). Secant iteration from `guess`
/// on `deviation(δ)`; returns the deflection and the least-maximum posture there.
pub fn zero_deviation_deflection(
    least_max_at: &dyn Fn(f64) -> Result<LeastMax, SeriesError>,
    guess: f64,
) -> Result<(f64, LeastMax), SeriesError> {
    let (mut a, mut b) = (guess, guess + 1e-4);
    let (mut fa, mut lb) = (least_max_at(a)?.q[J7], least_max_at(b)?);
    for _ in 0..30 {
        let fb = lb.q[J7];
        if fb.abs() < 1e-13 || fb == fa {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        a = b;
        fa = fb;
        b = c;
        lb = least_max_at(b)?;
    }
    Ok((b, lb))
}

/// The actual path of one case over the analysis window.
#[derive(Clone, Debug)]
pub struct ActualPath {
    /// The traced segments.
    pub segments: Vec<Trace>,
    /// The class.
    pub class: PathClass,
    /// Smallest singular value of the 6×7 screw matrix met.
    pub min_sigma: f64,
    /// The step end or event where it was met (rad, loop sign).
    pub closest_to_singular: LoopPosture,
    /// Signed C4/C9 of largest magnitude (loop sign).
    pub peak_ratio: f64,
}

/// A change of class between two deflections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// Class just below.
    pub below: PathClass,
    /// Class just above.
    pub above: PathClass,
    /// The deflection (rad): the middle of the final bracket.
    pub deflection: f64,
    /// Width of the final bracket (rad).
    pub width: f64,
}

/// The class boundaries over `[from, to]` (rad): a sweep at `step`, then bisection of every
/// bracket whose ends differ, to width `tol` (a bracket whose midpoint shows a third class is
/// split in two).
pub fn class_boundaries(
    class_at: &dyn Fn(f64) -> Result<PathClass, SeriesError>,
    from: f64,
    to: f64,
    step: f64,
    tol: f64,
) -> Result<Vec<Boundary>, SeriesError> {
    let n = ((to - from) / step).round().max(1.0) as usize;
    let xs: Vec<f64> = (0..=n)
        .map(|i| from + (to - from) * i as f64 / n as f64)
        .collect();
    let classes: Vec<PathClass> = xs.iter().map(|&x| class_at(x)).collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for i in 0..n {
        if classes[i] != classes[i + 1] {
            bisect(
                class_at,
                xs[i],
                classes[i],
                xs[i + 1],
                classes[i + 1],
                tol,
                &mut out,
            )?;
        }
    }
    Ok(out)
}

fn bisect(
    class_at: &dyn Fn(f64) -> Result<PathClass, SeriesError>,
    a: f64,
    ca: PathClass,
    b: f64,
    cb: PathClass,
    tol: f64,
    out: &mut Vec<Boundary>,
) -> Result<(), SeriesError> {
    if b - a <= tol {
        out.push(Boundary {
            below: ca,
            above: cb,
            deflection: 0.5 * (a + b),
            width: b - a,
        });
        return Ok(());
    }
    let m = 0.5 * (a + b);
    let cm = class_at(m)?;
    if cm == ca {
        bisect(class_at, m, cm, b, cb, tol, out)
    } else if cm == cb {
        bisect(class_at, a, ca, m, cm, tol, out)
    } else {
        bisect(class_at, a, ca, m, cm, tol, out)?;
        bisect(class_at, m, cm, b, cb, tol, out)
    }
}

/// The class from the traced segments (see the module documentation).
pub fn classify(segments: &[Trace], min_sigma: f64, deviation: f64) -> PathClass {
    if min_sigma < BIFURCATION_SIGMA || deviation.abs() < ZERO_DEVIATION {
        return PathClass::Bifurcated;
    }
    let reversal: Vec<&Trace> = segments.iter().filter(|s| s.exit == Exit::Start).collect();
    if !reversal.is_empty() {
        // slope inflections of the singular region (|C4/C9| peaking above 1), not the far-field
        // extrema of a gently varying slope, which would make the class depend on the window
        let inflected = reversal.iter().any(|s| {
            s.events
                .iter()
                .filter(|e| e.kind == EventKind::Inflection && e.ratio.abs() > 1.0)
                .count()
                >= 2
                && s.count(EventKind::Turning) >= 1
        });
        return if inflected {
            PathClass::Inflected
        } else {
            PathClass::Reversal
        };
    }
    let s_curves = segments
        .iter()
        .filter(|s| s.count(EventKind::Turning) >= 2)
        .count();
    if s_curves > 0 {
        PathClass::SCurves(s_curves)
    } else {
        PathClass::Through
    }
}

/// Least-squares fit of Eqs. (4)-(5) and root counts of Eq. (6) (Section 4.1.1).
pub fn fit_model(segments: &[Trace], lm: &LoopPosture, window: f64) -> Option<ModelFit> {
    let s_ref = paper_theta9(lm[J9]);
    // the θ4 offset enters nonlinearly: scan it on a 5° grid over ±90°, then refine twice
    // around the best (0.5°, then 0.05°)
    let mut best: Option<(f64, Vector4<f64>, f64)> = None;
    let consider = |offset: f64, best: &mut Option<(f64, Vector4<f64>, f64)>| {
        if let Some((x, rms)) = fit_model_at(segments, lm[3] + offset, s_ref, window) {
            if best.as_ref().is_none_or(|b| rms < b.2) {
                *best = Some((offset, x, rms));
            }
        }
    };
    for k in -18..=18 {
        consider((5.0 * k as f64).to_radians(), &mut best);
    }
    for grid in [0.5f64, 0.05] {
        let centre = best.as_ref()?.0;
        for k in -10..=10 {
            consider(centre + (grid * k as f64).to_radians(), &mut best);
        }
    }
    let (offset, x, rms) = best?;
    let (d0, dc, ds, s0) = (x[0], x[1], x[2], x[3]);
    let n = 61;
    let mut agree = 0;
    let mut max_roots = 0;
    let mut max_traced = 0;
    for i in 0..n {
        // stay just inside the window so the end samples do not count twice
        let s = (-0.98 + 1.96 * i as f64 / (n - 1) as f64) * window / 3.0;
        let roots = quartic_real_roots(s - s0, d0, dc, ds);
        let traced: usize = segments
            .iter()
            .map(|seg| {
                seg.samples
                    .windows(2)
                    .filter(|w| {
                        let a = paper_theta9(w[0].q[J9]) - s_ref - s;
                        let b = paper_theta9(w[1].q[J9]) - s_ref - s;
                        a * b <= 0.0 && a != b
                    })
                    .count()
            })
            .sum();
        max_roots = max_roots.max(roots);
        max_traced = max_traced.max(traced);
        if roots == traced {
            agree += 1;
        }
    }
    Some(ModelFit {
        d0,
        dc,
        ds,
        s0,
        theta4_offset: offset,
        rms,
        max_roots,
        max_traced,
        agreement: agree as f64 / n as f64,
    })
}

/// Linear least squares of `s = s0 + d0 tan θ + dc sin θ + ds sin θ tan θ` with
/// `θ = θ4 − theta4_ref`; the coefficients `(d0, dc, ds, s0)` and the RMS residual.
fn fit_model_at(
    segments: &[Trace],
    theta4_ref: f64,
    s_ref: f64,
    window: f64,
) -> Option<(Vector4<f64>, f64)> {
    let mut ata = Matrix4::<f64>::zeros();
    let mut atb = Vector4::<f64>::zeros();
    let mut pts = Vec::new();
    for seg in segments {
        for smp in seg.samples.iter() {
            let th = angle_diff(smp.q[3], theta4_ref);
            let s = paper_theta9(smp.q[J9]) - s_ref;
            // the model describes the singular region (Fig. 7(b) fits it locally): the inner
            // third of the window, away from the poles of tan θ
            if th.cos().abs() < 0.17 || s.abs() > window / 3.0 {
                continue;
            }
            let row = Vector4::new(th.tan(), th.sin(), th.sin() * th.tan(), 1.0);
            ata += row * row.transpose();
            atb += row * s;
            pts.push((row, s));
        }
    }
    if pts.len() < 8 {
        return None;
    }
    let x = ata.lu().solve(&atb)?;
    let rms = (pts
        .iter()
        .map(|(r, s)| (r.dot(&x) - s).powi(2))
        .sum::<f64>()
        / pts.len() as f64)
        .sqrt();
    Some((x, rms))
}

/// Number of real roots `t` of Eq. (6): `s t⁴ + 2(d0 − dc) t³ + 4 ds t² + 2(d0 + dc) t − s = 0`.
pub fn quartic_real_roots(s: f64, d0: f64, dc: f64, ds: f64) -> usize {
    let c = [-s, 2.0 * (d0 + dc), 4.0 * ds, 2.0 * (d0 - dc), s];
    // leading coefficient s; for s = 0 the polynomial has a root at t = 0 and lower degree
    let lead = c[4];
    if lead.abs() < 1e-15 {
        // s = 0: t = 0 and the roots of 2(d0 − dc) t² + 4 ds t + 2(d0 + dc)
        let (a, b, cc) = (c[3], c[2], c[1]);
        return 1 + if a.abs() < 1e-15 {
            usize::from(b.abs() > 1e-15)
        } else if b * b - 4.0 * a * cc >= 0.0 {
            2
        } else {
            0
        };
    }
    // companion matrix of the monic quartic
    #[rustfmt::skip]
    let m = Matrix4::from_row_slice(&[
        0.0, 0.0, 0.0, -c[0] / lead,
        1.0, 0.0, 0.0, -c[1] / lead,
        0.0, 1.0, 0.0, -c[2] / lead,
        0.0, 0.0, 1.0, -c[3] / lead,
    ]);
    let ev = m.complex_eigenvalues();
    ev.iter()
        .filter(|z| z.im.abs() <= 1e-7 * z.re.abs().max(1.0))
        .count()
}

#[cfg(test)]
mod tests {
    use super::quartic_real_roots;

    #[test]
    fn eq6_root_counts_match_the_spherical_and_reversal_models() {
        // d constant (spherical, Eq. (4)): s = d tan θ has two solutions θ in (−π, π] for every
        // s, i.e. two real t = tan(θ/2)
        for s in [-0.5, -0.01, 0.01, 0.3] {
            assert_eq!(quartic_real_roots(s, 0.1, 0.0, 0.0), 2, "s = {s}");
        }
        // s = 0: θ = 0 and θ = π (t = 0 and t = ∞, the latter not a finite root) plus none
        assert_eq!(quartic_real_roots(0.0, 0.1, 0.0, 0.0), 1);
        // a d(θ) that changes sign (the reversal model of Section 4.1.1, d = d0 + dc cos θ with
        // |dc| > |d0|): four solutions for small s
        assert_eq!(quartic_real_roots(0.001, 0.01, 0.1, 0.0), 4);
    }
}
