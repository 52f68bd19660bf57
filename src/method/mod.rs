//! The method of the paper, one module per stage, in the paper's order. Each module opens with
//! the section it implements; all of them are free functions or small types over the stepping
//! engine [`crate::engine::follow::Follower`].
//!
//! | paper | module | what |
//! |---|---|---|
//! | 3.1 | [`locate`] | a closed posture with ω4 ∥ ω6 at the deflection; points on the actual path |
//! | 3.2 | [`least_max`] | the least-maximum deviation (three guiding coefficients), the two saddles, the zero-deviation secant |
//! | 3, 3.4, 4 | [`trace`] | actual paths (θ7 = 0) and adjusted paths (constant C4/C9) over a θ9 interval, with their turning points and inflections |
//! | 3.3, 4.1 | [`intercept`] | adjusted paths outward from the least-maximum point to θ7 = 0; the acceptance rule |
//! | 3.3-3.5 | [`region`] | the two sides of the singularity; the 0.3 step fractions near its located point (Section 3.4) |
//! | 3.4 | [`singular`] | θ9sing from each intercept; true singularities (σ) |
//! | 4 | [`classes`] | Through, s-curves, Reversal, Inflected, Bifurcated; class boundaries |
//! | 4.1.1 | [`model`] | the fit of Eqs. (4)-(5), the real roots of Eq. (6) |
//! | 4 | [`limits`] | the rate-limit rule (48 halved below the peak) |
//! | 3.4.1-3.5 | [`maneuver`] | the avoidance maneuver: start points, profile, limits and matching, execution, samples |
//! | 15 (DESIGN) | [`seam`] | a seam in the cell's coordinates (an arc or a line) as joint 9 |

pub(crate) mod classes;
pub(crate) mod intercept;
pub(crate) mod least_max;
pub(crate) mod limits;
pub(crate) mod locate;
pub(crate) mod maneuver;
pub(crate) mod model;
pub(crate) mod region;
pub(crate) mod seam;
pub(crate) mod singular;
pub(crate) mod trace;

pub use classes::{actual_path_class, class_boundaries, classifying, path_class, PathClass};
pub use intercept::{find_intercept, intercept, verdict, Verdict};
pub use least_max::{
    least_max, least_max_of, least_max_roles, zero_deviation_deflection, LeastMax, Saddle,
    STATIONARITY_TOL,
};
pub use limits::halving_limit;
pub use locate::{actual_path_points, locate};
pub use maneuver::execute::{
    actual_segments, align_virtual_wrist, execute_crossing, execute_maneuver, Crossing, ExecStep,
    Segment, Span,
};
pub use maneuver::plan::{plan_maneuver, ManeuverLimits, ManeuverPlan};
pub use maneuver::profile::HalfProfile;
pub use maneuver::sample::{sample_crossing, TooManySamples, TrajectorySample};
pub use region::Side;
pub use singular::{actual_path_sigma, located, smallest_actual_path_sigma, BIFURCATION_SIGMA};
pub use trace::{
    actual_path_by_j4, actual_path_by_j9, actual_path_segments, adjusted_roles, same_robot_posture,
    trace_actual, trace_actual_to_event, trace_adjusted, EventKind, Exit, Trace,
};
