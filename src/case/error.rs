//! Why one case could not be planned: the method's own errors, and what the case's seam, time
//! base or sampling refuse.

use crate::error::SeriesError;
use crate::kinematics::joints::Theta9Display;
use crate::method::maneuver::plan::PlanError;

/// Why one case could not be planned.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CaseError {
    /// The loop could not be built or followed (locating, least maximum, classification).
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// The maneuver could not be planned (Sections 3.3-3.4.3).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A seam whose closest approach to the singularity lies outside the part covered.
    #[error(
        "the seam's closest approach to the singularity (θ9ref = {theta9_ref}) is not inside \
         the part covered ({first} to {last}): there is no crossing to plan on it"
    )]
    SeamMissesSingularity {
        /// θ9ref (deg, or mm for a line).
        theta9_ref: Theta9Display,
        /// The span's first θ9.
        first: Theta9Display,
        /// Its last θ9.
        last: Theta9Display,
    },
    /// The maneuver needs more of the seam than the part covered.
    #[error(
        "the maneuver runs from θ9 = {start} to {end}, beyond the part of the seam covered \
         ({first} to {last}): lengthen the seam"
    )]
    ManeuverBeyondSeam {
        /// The maneuver's Start (deg, or mm for a line).
        start: Theta9Display,
        /// Its End.
        end: Theta9Display,
        /// The span's first θ9.
        first: Theta9Display,
        /// Its last θ9.
        last: Theta9Display,
    },
    /// The sample period is too short for the trajectory's length.
    #[error(
        "a sample every {period_s:e} s would give the trajectory more than {limit} samples; \
         choose a longer `sample_period`"
    )]
    TooManySamples {
        /// The task's sample period (s).
        period_s: f64,
        /// The most samples a trajectory may have.
        limit: usize,
    },
    /// The task gives a TCP `speed`, but the TCP does not move with joint 9 (it lies on
    /// joint 9's axis), so no traversal rate gives that speed.
    #[error(
        "the TCP moves {travel_m:e} m per radian of θ9 (it is on joint 9's axis): no traversal \
         rate gives the task's `speed`; give `traversal_rate` instead"
    )]
    NoTcpTravel {
        /// |dTCP/dθ9| (m/rad).
        travel_m: f64,
    },
}
