//! Section 3.4, *Locate singularities along the actual path*: from each intercept (Section
//! 3.3) the actual path is followed towards the singular region, with joint 9 passive in place
//! of joint 4 where joint 4 turns fast, until the first singular feature: a minimum of C9 per
//! unit θ4 (an inflection, the spherical kind of near-singularity) or C9 = 0 (a turning point,
//! a path reversal). Its θ9 is θ9sing. Steps are limited to 0.3 of the distance to the
//! least-maximum point, in θ9 (joint 9 driving) or θ4 (joint 4 driving):
//! [`crate::method::region::step_fraction_cap`].
//!
//! Also here: the measure of a *true* singularity met on the actual path, the smallest singular
//! value of the screw matrix of joints 1-6 and 9 (DESIGN 7.9).

use crate::engine::follow::{FollowSettings, Follower, SingularPoint};
use crate::error::SeriesError;
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::{theta9_paper, ACTUAL_PATH_SCREWS, J4, J9};
use crate::method::intercept::{find_intercept, Intercept};
use crate::method::least_max::LeastMax;
use crate::method::trace::{trace_actual_to_event, Event};
use nalgebra::Matrix6;

// The sides and the 0.3 step fractions of this section live below the stages that use them
// (`region`); they are named here too, where callers first looked for them.
pub(crate) use crate::method::region::Side;

/// Smallest singular value of the actual path's screw matrix below which it meets a true
/// singularity (a numerical zero for unit screws with moments of order 1 m).
pub const BIFURCATION_SIGMA: f64 = 1e-7;

/// Relative margin (dimensionless) taken off the Cholesky lower bound on a Gram matrix's
/// smallest eigenvalue in [`smallest_actual_path_sigma`], for the rounding of the
/// factorisation, so that the bound stays below the eigenvalue it skips; the value is
/// empirical.
const GRAM_BOUND_MARGIN: f64 = 1e-9;

/// `f` with the least-maximum point of `lm` as its singular point: its actual-path steps are
/// then limited as Section 3.4 says.
pub fn located<'a>(f: &Follower<'a>, lm: &LeastMax) -> Follower<'a> {
    Follower {
        lp: f.lp,
        settings: FollowSettings {
            singular_point: Some(SingularPoint {
                theta9_loop_rad: lm.q[J9],
                theta4_rad: lm.q[J4],
            }),
            ..f.settings
        },
    }
}

/// The singular feature found on one side (Section 3.4).
#[derive(Clone, Copy, Debug)]
pub struct SideSingularity {
    /// The intercept of the adjusted path with the actual path (θ7 = 0).
    pub intercept: LoopPosture,
    /// The intercept ratio C4/C9 used (loop sign of θ9).
    pub ratio_loop: f64,
    /// The first turning point or inflection from the intercept towards the singularity.
    pub event: Option<Event>,
}

impl SideSingularity {
    /// θ9sing, paper sign (rad), if a singular feature was found.
    pub fn theta9_sing_paper(&self) -> Option<f64> {
        self.event.map(|e| theta9_paper(e.q[J9]))
    }
}

/// The stage of Section 3.4 for one side: the accepted intercept (Section 3.3,
/// [`find_intercept`]) and the first singular feature from there towards the singularity.
/// `None` when no intercept is accepted within `window` (rad of θ9).
pub(crate) fn side_singularity(
    f: &Follower,
    lm: &LoopPosture,
    side: Side,
    window: f64,
) -> Result<Option<SideSingularity>, SeriesError> {
    Ok(side_singularity_traced(f, lm, side, window)?.map(|(s, _)| s))
}

/// [`side_singularity`] with the step ends of the actual path traced from the intercept
/// towards the feature, in path order (the intercept first): θ9 is monotone along them up to
/// the first turning point, which ends the trace.
pub(crate) fn side_singularity_traced(
    f: &Follower,
    lm: &LoopPosture,
    side: Side,
    window: f64,
) -> Result<Option<(SideSingularity, Vec<LoopPosture>)>, SeriesError> {
    let Some(Intercept { q, ratio_loop }) = find_intercept(f, lm, side, window)? else {
        return Ok(None);
    };
    let toward = lm[J9] - side.outward_loop() * window;
    let tr = trace_actual_to_event(f, &q, toward)?;
    let path = tr
        .samples
        .iter()
        .filter(|s| s.step_end)
        .map(|s| s.q)
        .collect();
    Ok(Some((
        SideSingularity {
            intercept: q,
            ratio_loop,
            event: tr.events.iter().find(|e| e.is_singular_feature()).copied(),
        },
        path,
    )))
}

/// Smallest singular value of the 6×7 matrix of joint screws 1-6 and 9 at `q`: zero where the
/// actual path meets a true singularity.
pub fn actual_path_sigma(f: &Follower, q: &LoopPosture) -> f64 {
    sigma_of(&actual_path_gram(f, q))
}

/// The Gram matrix `Σ v vᵀ` of joint screws 1-6 and 9 at `q`: its smallest eigenvalue is
/// [`actual_path_sigma`] squared.
fn actual_path_gram(f: &Follower, q: &LoopPosture) -> Matrix6<f64> {
    let s = f.lp.joint_screws(q);
    let mut m = Matrix6::<f64>::zeros();
    for &c in &ACTUAL_PATH_SCREWS {
        let v = s[c].to_vector();
        m += v * v.transpose();
    }
    m
}

fn sigma_of(gram: &Matrix6<f64>) -> f64 {
    gram.symmetric_eigenvalues().min().max(0.0).sqrt()
}

/// The smallest [`actual_path_sigma`] over `points` and the first point where it is reached.
///
/// Each Gram matrix `M` bounds its smallest eigenvalue from below cheaply:
/// `λmin ≥ ‖M⁻²‖_F^(−1/2)` (as `‖M⁻²‖_F² = Σ λᵢ⁻⁴ ≥ λmin⁻⁴`; within a factor 6^(1/4) of it),
/// from a Cholesky factorisation (0 when it fails). The eigenvalues are then computed in the order of
/// that lower bound, and the search stops at the first point whose bound is not below the
/// smallest σ² found: the others cannot be smaller. The result equals the point-by-point
/// minimum (ties go to the earlier point).
pub fn smallest_actual_path_sigma(
    f: &Follower,
    points: impl Iterator<Item = LoopPosture>,
) -> Option<(f64, LoopPosture)> {
    let points: Vec<LoopPosture> = points.collect();
    let grams: Vec<Matrix6<f64>> = points.iter().map(|q| actual_path_gram(f, q)).collect();
    // (lower bound, index): sorted without moving the postures and matrices
    let mut cands: Vec<(f64, usize)> = grams
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let lower = match m.cholesky() {
                Some(c) => {
                    let inv = c.inverse();
                    let norm = (inv * inv).norm();
                    if norm.is_finite() && norm > 0.0 {
                        norm.sqrt().recip() * (1.0 - GRAM_BOUND_MARGIN)
                    } else {
                        0.0
                    }
                }
                None => 0.0,
            };
            (lower, i)
        })
        .collect();
    cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best: Option<(f64, usize)> = None;
    for (lower, i) in cands {
        if let Some((sigma, _)) = best {
            if lower.max(0.0).sqrt() > sigma {
                break;
            }
        }
        let sigma = sigma_of(&grams[i]);
        let better = match best {
            None => true,
            Some((b, bi)) => sigma < b || (sigma == b && i < bi),
        };
        if better {
            best = Some((sigma, i));
        }
    }
    best.map(|(s, i)| (s, points[i]))
}
