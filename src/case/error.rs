//! Why one case could not be planned: the method's own errors, and what the case's seam, time
//! base or sampling refuse.

use crate::error::{Num, SeriesError};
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
    /// The sample period is too short for the trajectory's length: its samples would take more
    /// memory than a case may ([`crate::method::maneuver::sample::CASE_SAMPLE_BUDGET_BYTES`]);
    /// refused before they are allocated (DESIGN 14.1).
    #[error(
        "the task's `sample_period` of {period_s:e} s gives this case's trajectory ({duration_s:.3} \
         s) {} samples, {} at {bytes_per_sample} bytes a sample, beyond the limit of {} a case \
         ({limit} samples): choose a longer `sample_period`, at least {fitting_period_s:e} s",
        count_text(*samples),
        size_text(*bytes),
        crate::io::bounded::bytes_text(*budget_bytes)
    )]
    TooManySamples {
        /// The task's sample period (s).
        period_s: f64,
        /// The trajectory's duration (s).
        duration_s: f64,
        /// How many samples it would have.
        samples: f64,
        /// The memory they would take (bytes).
        bytes: f64,
        /// The memory counted per sample (bytes).
        bytes_per_sample: u64,
        /// The memory a case's samples may take (bytes).
        budget_bytes: u64,
        /// The most samples a trajectory may have.
        limit: u64,
        /// The shortest sample period that fits (s, two significant digits).
        fitting_period_s: f64,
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
    /// The task's `speed` gives a traversal rate beyond the bound on `traversal_rate`: the
    /// TCP travels little per radian of θ9 (close to joint 9's axis).
    #[error(
        "the task's `speed` of {} m/s is C9 = {:.3e} rad/s here, where the TCP moves \
         {travel_m:.3e} m per radian of θ9 (close to joint 9's axis): beyond the {limit} rad/s \
         a tool swings at (DESIGN 8); give a lower `speed`, or `traversal_rate`",
        Num(*speed_m_s),
        speed_m_s / travel_m
    )]
    RateTooHigh {
        /// The task's speed (m/s).
        speed_m_s: f64,
        /// |dTCP/dθ9| (m/rad).
        travel_m: f64,
        /// The bound (rad/s).
        limit: f64,
    },
}

/// A count as a whole number, or in scientific notation where it is too large to print whole.
fn count_text(n: f64) -> String {
    if n.is_finite() && n.abs() < 1e15 {
        format!("{n:.0}")
    } else {
        format!("{n:e}")
    }
}

/// A size in bytes ([`crate::io::bounded::bytes_text`]), in scientific notation where it is
/// too large for a whole number.
fn size_text(bytes: f64) -> String {
    if bytes.is_finite() && (0.0..1e18).contains(&bytes) {
        crate::io::bounded::bytes_text(bytes as u64)
    } else {
        format!("{bytes:e} bytes")
    }
}
