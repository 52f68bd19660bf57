//! The highest TCP speed of a crossing within the URDF's velocity limits (DESIGN 14.2).

use crate::kinematics::robot::{Robot, DOF};
use crate::method::maneuver::sample::PeakRate;

/// The highest TCP speed at which every joint stays within its URDF velocity limit through the
/// whole crossing (DESIGN 14.2).
#[derive(Clone, Debug, PartialEq)]
pub struct SafeSpeed {
    /// The speed (m/s), rounded down by a part in 10⁹ and then to the CSV's ten decimals, so
    /// that the value as printed is safe.
    pub speed_m_s: f64,
    /// The URDF name of the joint that binds: at a higher speed it is the first beyond its
    /// velocity limit.
    pub joint: String,
    /// Its peak |dθj/dθ9| over the crossing.
    pub peak: PeakRate,
}

/// The relative margin by which [`SafeSpeed::speed_m_s`] is rounded down before it is rounded
/// to the CSV's decimals: the rates of the samples are computed in floating point from the
/// same series, and where the binding joint's peak is a plateau (joint 4 at a constant C4/C9)
/// many samples reach it exactly.
pub(crate) const SAFE_SPEED_MARGIN: f64 = 1e-9;

/// The highest safe TCP speed of a crossing (m/s) from the joints' peak |dθj/dθ9| and the TCP's
/// travel per radian of θ9 (`travel_m`): joint j's rate is |dθj/dθ9| · C9 and C9 = speed /
/// travel, so it stays within its limit vⱼ up to speed vⱼ · travel / peakⱼ. `None` where no
/// joint with a velocity limit moves.
pub(crate) fn highest_safe_speed(
    robot: &Robot,
    peaks: &[PeakRate; DOF],
    travel_m: f64,
) -> Option<SafeSpeed> {
    let mut best: Option<(f64, usize)> = None;
    for (j, p) in peaks.iter().enumerate() {
        let Some(v) = robot.joints[j].limits.velocity else {
            continue;
        };
        if p.per_theta9.is_nan() || p.per_theta9 <= 0.0 {
            continue;
        }
        let s = v * travel_m / p.per_theta9;
        if best.is_none_or(|(b, _)| s < b) {
            best = Some((s, j));
        }
    }
    let (s, j) = best?;
    let digits = 10f64.powi(crate::io::DECIMALS as i32);
    Some(SafeSpeed {
        speed_m_s: (s * (1.0 - SAFE_SPEED_MARGIN) * digits).floor() / digits,
        joint: robot.joints[j].name.clone(),
        peak: peaks[j],
    })
}
