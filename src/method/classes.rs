//! Section 4, *Numerical simulations*: the classes of actual path of Tables 2 and 3 (Through,
//! s-curves, Reversal, Inflected, Bifurcated), read from the actual path traced over the
//! analysis window ([`crate::method::trace`]), and the deflections where the class changes.
//!
//! **Classification** ([`PathClass`], DESIGN 7.2), from what was located, with no threshold
//! tuned to the tables: *Bifurcated* when the traced actual path passes a true singularity (the
//! 6×7 matrix of joint screws 1-6 and 9 loses rank: its smallest singular value falls below
//! [`BIFURCATION_SIGMA`], a numerical zero) or the least-maximum deviation is a numerical zero;
//! else *Reversal* when a traced segment returns to the side it came from, *Inflected* if such a
//! segment has slope inflections (d²θ9/dθ4² = 0) besides its turning point; else *s-curves*
//! counted by the segments that turn back and forth while traversing; else *Through*.

use crate::engine::follow::Follower;
use crate::error::SeriesError;
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::{J7, J9};
use crate::method::least_max::{least_max, LeastMax, STATIONARITY_TOL};
use crate::method::locate::locate;
use crate::method::singular::{located, smallest_actual_path_sigma, BIFURCATION_SIGMA};
use crate::method::trace::{
    actual_path_segments, EventKind, Exit, Trace, SINGULAR_INFLECTION_RATIO,
};

/// A least-maximum deviation below this (rad) is a numerical zero: the path meets a true
/// singularity (DESIGN 7.8).
pub(crate) const ZERO_DEVIATION: f64 = 1e-9;

/// Truncation tolerance (rad) of a trace whose only product is the class (DESIGN 7.2): 1e-9,
/// the closure error every path-following step must meet anyway
/// ([`crate::kinematics::closed_loop::CLOSED_AFTER_STEP`]), instead of the 1e-12 rad of the trajectories.
///
/// The class is read from which events a branch has (turning points, slope inflections where
/// |C4/C9| peaks above 1) and from whether σmin falls below [`BIFURCATION_SIGMA`] (1e-7); a
/// path followed to 1e-9 rad instead of 1e-12 moves an event by about that much and so changes
/// the class only at deflections where an event is that close to appearing. The steps are about
/// 1.9× longer (the order-10 step grows as the 11th root of the tolerance). `plan` classifies
/// at this tolerance; `analyze`, whose model fit and peak C4/C9 read the trace's values, traces
/// at the default.
pub(crate) const CLASS_TRUNCATION_TOL_RAD: f64 = 1e-9;

/// `f` with the truncation tolerance of a trace that only classifies
/// ([`CLASS_TRUNCATION_TOL_RAD`]), its other settings (order, located singular point) kept.
pub fn classifying<'a>(f: &Follower<'a>) -> Follower<'a> {
    let mut c = f.clone();
    c.settings.truncation_tol_rad = CLASS_TRUNCATION_TOL_RAD;
    c
}

/// Classes of actual path (DESIGN 7.2, Tables 2 and 3), named in every output and in the
/// paper's tables as [`Display`](std::fmt::Display) writes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

impl std::str::FromStr for PathClass {
    type Err = crate::named::UnknownName;
    /// The class as [`Display`](std::fmt::Display) writes it and the paper's tables name it
    /// (`Through`, `1 s-curve`, `2 s-curves`, `Reversal`, `Inflected`, `Bifurcated`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let named = [
            PathClass::Through,
            PathClass::Reversal,
            PathClass::Inflected,
            PathClass::Bifurcated,
        ];
        if let Some(c) = named.into_iter().find(|c| c.to_string() == s) {
            return Ok(c);
        }
        let n = s
            .strip_suffix(" s-curves")
            .or_else(|| s.strip_suffix(" s-curve"))
            .and_then(|n| n.parse::<usize>().ok())
            .filter(|&n| n >= 1);
        match n {
            Some(n) if PathClass::SCurves(n).to_string() == s => Ok(PathClass::SCurves(n)),
            _ => Err(crate::named::UnknownName {
                what: "class of actual path",
                given: s.to_string(),
                known: vec![
                    "Through",
                    "1 s-curve",
                    "<n> s-curves",
                    "Reversal",
                    "Inflected",
                    "Bifurcated",
                ],
            }),
        }
    }
}

impl serde::Serialize for PathClass {
    /// As its name ([`Display`](std::fmt::Display)).
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for PathClass {
    /// From its name ([`std::str::FromStr`]).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Stage 3: the actual path over θ9ref ± `window` (rad), its class, the smallest singular
/// value of its screw matrix and its peak C4/C9, with `samples_per_step` samples of each step
/// in [`ActualPath::segments`] (its end included).
///
/// The class, the smallest singular value and the peak C4/C9 read the step ends and the
/// located events only (an interior extremum of C4/C9 is an inflection event), so they do not
/// depend on `samples_per_step`: `plan` takes 1, the Section 4.1.1 model fit of `analyze`,
/// which is fitted to the samples, 2.
pub fn actual_path_class(
    f: &Follower,
    lm: &LeastMax,
    window: f64,
    samples_per_step: usize,
) -> Result<ActualPath, SeriesError> {
    let (lo, hi) = (lm.q[J9] - window, lm.q[J9] + window);
    let segments = match actual_path_segments(f, lo, hi, samples_per_step) {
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
                peak_ratio_loop: f64::INFINITY,
            });
        }
        Err(e) => return Err(e),
    };
    let points = segments.iter().flat_map(|seg| {
        seg.samples
            .iter()
            .filter(|s| s.step_end)
            .map(|s| s.q)
            .chain(seg.events.iter().map(|e| e.q))
    });
    let (min_sigma, at) = smallest_actual_path_sigma(f, points).unwrap_or((f64::INFINITY, lm.q));
    let peak_ratio_loop = segments
        .iter()
        .map(|s| s.peak_ratio())
        .fold(0.0_f64, |a, r| if r.abs() > a.abs() { r } else { a });
    let class = classify(&segments, min_sigma, lm.q[J7]);
    Ok(ActualPath {
        segments,
        class,
        min_sigma,
        closest_to_singular: at,
        peak_ratio_loop,
    })
}

/// The class of the actual path at this loop's deflection over θ9ref ± `window` (rad): the
/// stages of Sections 3.1, 3.2 and 3.4 only, the trace at [`CLASS_TRUNCATION_TOL_RAD`].
pub fn path_class(f: &Follower, window: f64) -> Result<PathClass, SeriesError> {
    let q0 = locate(f)?;
    let lm = least_max(f, &q0, STATIONARITY_TOL)?;
    Ok(actual_path_class(&classifying(&located(f, &lm)), &lm, window, 1)?.class)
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
    pub peak_ratio_loop: f64,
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
pub(crate) fn classify(segments: &[Trace], min_sigma: f64, deviation: f64) -> PathClass {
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
                .filter(|e| {
                    e.kind == EventKind::Inflection && e.ratio.abs() > SINGULAR_INFLECTION_RATIO
                })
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
