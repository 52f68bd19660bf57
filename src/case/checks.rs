//! The trajectory against the URDF's joint limits: the wrist rolls shifted by whole turns into
//! their ranges, then every sample and every maneuver step end checked (DESIGN 11.7).

use crate::error::Fixed;
use crate::kinematics::robot::Robot;
use crate::method::maneuver::sample::TrajectorySample;
use crate::named::named_enum;

named_enum! {
    /// Which kind of joint limit.
    pub enum LimitKind {
        /// The joint's angle (URDF `lower`, `upper`; rad).
        Position => "position",
        /// The joint's rate (URDF `velocity`; rad/s).
        Velocity => "velocity",
    }
}

/// A joint limit of the URDF exceeded by a trajectory sample.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// The URDF joint name.
    pub joint: String,
    /// Which limit.
    pub kind: LimitKind,
    /// Time of the first sample beyond the limit (s).
    pub time_s: f64,
    /// The value there (rad or rad/s).
    pub value: f64,
    /// The limit exceeded (rad or rad/s).
    pub limit: f64,
    /// How many of the trajectory's regular samples (the CSV's rows) are beyond it; 0 when
    /// only a maneuver step end between two samples is.
    pub samples: usize,
}

impl std::fmt::Display for LimitViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (v, l, unit) = if self.kind == LimitKind::Position {
            (self.value.to_degrees(), self.limit.to_degrees(), "°")
        } else {
            (self.value, self.limit, " rad/s")
        };
        write!(
            f,
            "{} {} {}{unit} beyond its limit {}{unit} at t = {} s ",
            self.joint,
            self.kind,
            Fixed(v, 4),
            Fixed(l, 4),
            Fixed(self.time_s, 4)
        )?;
        match self.samples {
            0 => write!(f, "(between samples, at a maneuver step end)"),
            n => write!(f, "({n} samples)"),
        }
    }
}

/// Joints 4 and 6 (the wrist rolls) turn freely through a whole turn in the loop; a revolute
/// joint with limits cannot. Each is shifted by the whole number of turns that puts the
/// trajectory's range best into the URDF's `[lower, upper]` (its middle nearest the middle of
/// the range), one shift for the whole trajectory so that it stays continuous.
pub(crate) fn shift_wrist_rolls(
    robot: &Robot,
    samples: &mut [TrajectorySample],
    also: &mut [TrajectorySample],
) {
    let tau = std::f64::consts::TAU;
    for j in [3, 5] {
        let l = &robot.joints[j].limits;
        let (Some(lo), Some(hi)) = (l.lower, l.upper) else {
            continue;
        };
        let (min, max) = samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, s| {
                (a.0.min(s.joints_rad[j]), a.1.max(s.joints_rad[j]))
            });
        if !min.is_finite() {
            continue;
        }
        let k = ((0.5 * (lo + hi) - 0.5 * (min + max)) / tau).round();
        for s in samples.iter_mut().chain(also.iter_mut()) {
            s.joints_rad[j] += k * tau;
        }
    }
}

/// Relative tolerance of [`check_limits`]: a joint planned to run *at* its velocity limit (the
/// maneuver's constant-rate phase at the rate limit, when the traversal rate is chosen from the
/// URDF's velocity limit) lands on it only to rounding, and a sample 1e-15 over it is not a
/// violation. Positions are given the same slack relative to max(1, |limit|) rad.
pub(crate) const LIMIT_CHECK_SLACK: f64 = 1e-9;

/// The URDF position and velocity limits exceeded (by more than [`LIMIT_CHECK_SLACK`]) by the
/// trajectory's regular `samples` (the CSV's rows) or at the maneuver's step `ends`: the first
/// point in time beyond each limit, per joint and kind, in that order, with the number of
/// regular samples beyond it. The step ends find peaks between samples; they are not counted,
/// since how many there are follows the step control, not the trajectory.
pub(crate) fn check_limits(
    robot: &Robot,
    samples: &[TrajectorySample],
    ends: &[TrajectorySample],
) -> Vec<LimitViolation> {
    let mut out: Vec<LimitViolation> = Vec::new();
    for (points, regular) in [(samples, true), (ends, false)] {
        for s in points {
            beyond_limits(robot, s, |joint, kind, value, limit| {
                match out.iter_mut().find(|v| v.joint == joint && v.kind == kind) {
                    Some(v) => {
                        v.samples += usize::from(regular);
                        if s.time_s < v.time_s {
                            (v.time_s, v.value, v.limit) = (s.time_s, value, limit);
                        }
                    }
                    None => out.push(LimitViolation {
                        joint: joint.to_string(),
                        kind,
                        time_s: s.time_s,
                        value,
                        limit,
                        samples: usize::from(regular),
                    }),
                }
            });
        }
    }
    // in the order they first happen
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// Calls `out(joint, kind, value, limit)` for each limit one sample is beyond.
fn beyond_limits(
    robot: &Robot,
    s: &TrajectorySample,
    mut out: impl FnMut(&str, LimitKind, f64, f64),
) {
    let slack = |limit: f64| LIMIT_CHECK_SLACK * limit.abs().max(1.0);
    for (jt, (&x, &r)) in robot
        .joints
        .iter()
        .zip(s.joints_rad.iter().zip(&s.rates_rad_s))
    {
        let name = jt.name.as_str();
        if let Some(lo) = jt.limits.lower.filter(|&lo| x < lo - slack(lo)) {
            out(name, LimitKind::Position, x, lo);
        }
        if let Some(hi) = jt.limits.upper.filter(|&hi| x > hi + slack(hi)) {
            out(name, LimitKind::Position, x, hi);
        }
        let over = |v: f64| r.abs() > v * (1.0 + LIMIT_CHECK_SLACK);
        if let Some(v) = jt.limits.velocity.filter(|&v| over(v)) {
            out(name, LimitKind::Velocity, r, v.copysign(r));
        }
    }
}
