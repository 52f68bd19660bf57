//! One case analysed through the stages of the method in the paper's order, each timed: locate
//! (Section 3.1), least maximum (3.2), the actual path over the window and its class (3.4, 4),
//! intercepts and θ9sing (3.3, 4.1, 3.4), the kinematic model (4.1.1), and the rate limit the
//! paper's halving rule gives a through path (Section 4). What `analyze` reports per case.

use super::setup::{case_loop, case_span, follow_settings};
use crate::engine::follow::Follower;
use crate::error::{SeriesError, Stage};
use crate::kinematics::closed_loop::RobotModel;
use crate::kinematics::joints::{ratio_paper, theta9_paper, J4, J7, J9};
use crate::method::classes::{actual_path_class, ActualPath, PathClass, ZERO_DEVIATION};
use crate::method::least_max::{least_max, LeastMax, STATIONARITY_TOL};
use crate::method::limits::halving_limit;
use crate::method::locate::locate;
use crate::method::model::{fit_model, ModelFit, MODEL_SAMPLES_PER_STEP};
use crate::method::singular::{located, side_singularity, Side, SideSingularity};
use crate::task::{Case, Task};
use serde::Serialize;
use std::time::Instant;

/// Settings of the analysis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AnalysisSettings {
    /// Half-width of the θ9 window traced around θ9ref (rad).
    pub window_rad: f64,
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        AnalysisSettings {
            window_rad: 30f64.to_radians(),
        }
    }
}

/// Wall-clock time of each stage (s).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct StageTimes {
    /// Locate the singularity (3.1).
    pub locate_s: f64,
    /// Least-maximum deviation (3.2).
    pub least_max_s: f64,
    /// Actual path over the window (3.4, 4).
    pub actual_path_s: f64,
    /// Intercepts and θ9sing (3.3, 3.4).
    pub singularities_s: f64,
    /// Model fit (4.1.1).
    pub model_s: f64,
}

/// Everything found for one case.
#[derive(Clone, Debug)]
pub struct CaseAnalysis {
    /// Tool deflection (rad).
    pub deflection_rad: f64,
    /// The least-maximum point.
    pub least_max: LeastMax,
    /// The class.
    pub class: PathClass,
    /// Smallest singular value of the actual path's screw matrix met.
    pub min_sigma: f64,
    /// Signed C4/C9 (loop sign) of largest magnitude on the actual path in the window.
    pub peak_ratio_loop: f64,
    /// Before and after singularities.
    pub sides: [Option<SideSingularity>; 2],
    /// The model fit.
    pub model: Option<ModelFit>,
    /// The rate limit of a through path by the paper's rule (Section 4: the case's |C4/C9|
    /// limit halved until it is below the actual path's peak), in the paper's sign; `None` for
    /// any other class (the avoidance maneuver of `plan` finds its own).
    pub limit_paper: Option<f64>,
    /// Stage times.
    pub times: StageTimes,
}

impl CaseAnalysis {
    /// θ9ref, paper sign (rad).
    pub fn theta9_ref(&self) -> f64 {
        theta9_paper(self.least_max.q[J9])
    }
    /// θ4ref (rad).
    pub fn theta4_ref(&self) -> f64 {
        self.least_max.q[J4]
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
        self.sides[side as usize].as_ref()?.theta9_sing_paper()
    }

    /// Whether the least-maximum deviation is a numerical zero (the path meets a true
    /// singularity at the least-maximum point).
    pub fn zero_deviation(&self) -> bool {
        self.deviation().abs() < ZERO_DEVIATION
    }
    /// The peak C4/C9 with the paper's sign of θ9; `+∞` where the actual path has a turning
    /// point (its sign is then meaningless).
    pub fn peak_ratio_paper(&self) -> f64 {
        if self.peak_ratio_loop.is_infinite() {
            f64::INFINITY
        } else {
            ratio_paper(self.peak_ratio_loop)
        }
    }
}

/// Builds the loop of one case of `task` and analyses it; a seam is analysed over its own span
/// about θ9 = 0 where it gives one (DESIGN 15.2).
pub fn analyze_case(
    model: &RobotModel,
    task: &Task,
    case: &Case,
) -> Result<CaseAnalysis, SeriesError> {
    let lp = case_loop(model, task, case);
    let span = case_span(&lp, task, case, 0.0);
    let window_rad = span.first.abs().max(span.last.abs());
    let f = Follower {
        lp: &lp,
        settings: follow_settings(task),
    };
    let mut a = analyze_loop(&f, &AnalysisSettings { window_rad })?;
    a.limit_paper = (a.class == PathClass::Through)
        .then(|| halving_limit(case.rate_limit, a.peak_ratio_paper()));
    Ok(a)
}

/// Analyses one case (all stages) on its loop; [`CaseAnalysis::limit_paper`] is left `None`
/// (it needs the case's rate limit: [`analyze_case`]).
pub(crate) fn analyze_loop(
    f: &Follower,
    settings: &AnalysisSettings,
) -> Result<CaseAnalysis, SeriesError> {
    let mut times = StageTimes::default();
    let t = Instant::now();
    let q0 = locate(f).map_err(|e| e.in_stage(Stage::Locate))?;
    times.locate_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let lm = least_max(f, &q0, STATIONARITY_TOL).map_err(|e| e.in_stage(Stage::LeastMax))?;
    times.least_max_s = t.elapsed().as_secs_f64();

    // from here on the singular point is known (Section 3.4 step limits)
    let located = located(f, &lm);
    let t = Instant::now();
    let w = settings.window_rad;
    let path = actual_path_class(&located, &lm, w, MODEL_SAMPLES_PER_STEP)
        .map_err(|e| e.in_stage(Stage::ActualPath))?;
    let ActualPath {
        segments,
        class,
        min_sigma,
        peak_ratio_loop,
        ..
    } = path;
    times.actual_path_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    // Section 3.4.1: below a numerically zero deviation the least-maximum point is on the
    // actual path at a true singularity; θ9sing = θ9ref and no intercept is sought
    let sides = if lm.q[J7].abs() < ZERO_DEVIATION {
        [None, None]
    } else {
        let stage = Stage::Intercepts;
        [
            side_singularity(&located, &lm.q, Side::Before, w).map_err(|e| e.in_stage(stage))?,
            side_singularity(&located, &lm.q, Side::After, w).map_err(|e| e.in_stage(stage))?,
        ]
    };
    times.singularities_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let model = fit_model(&segments, &lm.q, w);
    times.model_s = t.elapsed().as_secs_f64();

    Ok(CaseAnalysis {
        deflection_rad: f.lp.setup.deflection_rad,
        least_max: lm,
        class,
        min_sigma,
        peak_ratio_loop,
        sides,
        model,
        limit_paper: None,
        times,
    })
}
