//! The trajectory of `plan` as a ROS 2 `trajectory_msgs/msg/JointTrajectory` (DESIGN 14.3):
//! header, the URDF's joint names, and one point per sample of the trajectory CSV with the six
//! positions (rad), velocities (rad/s) and `time_from_start` as a ROS 2
//! `builtin_interfaces/msg/Duration` (`sec`, `nanosec`). Written as JSON or YAML, by
//! `plan --export FORMAT` or the task's `export`.
//!
//! Positions and velocities are in the controller's convention when the task gives
//! `controller` (controller = sign · URDF + offset; velocities sign · URDF), else the URDF's;
//! the file name says which: `<case>.trajectory_urdf.json` or
//! `<case>.trajectory_controller.json` (DESIGN 14.4). The trajectory CSV is always in the
//! URDF's convention.

use crate::kinematics::robot::DOF;
use crate::method::maneuver::sample::TrajectorySample;
use crate::task::{ExportFormat, JointMap};
use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time` (ROS 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}

/// `builtin_interfaces/msg/Duration` (ROS 2).
pub(crate) type Duration = Time;

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Header {
    /// Zero: "start when received", as a controller takes a stamp of 0.
    pub stamp: Time,
    /// Empty: a joint trajectory has no Cartesian frame.
    pub frame_id: String,
}

/// `trajectory_msgs/msg/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct JointTrajectoryPoint {
    /// Joint angles (rad), in `joint_names` order.
    pub positions: Vec<f64>,
    /// Joint rates (rad/s).
    pub velocities: Vec<f64>,
    /// Empty: only joint 4's acceleration is tracked (the trajectory CSV has it).
    pub accelerations: Vec<f64>,
    /// Empty.
    pub effort: Vec<f64>,
    /// Time of the point from the trajectory's start.
    pub time_from_start: Duration,
}

/// `trajectory_msgs/msg/JointTrajectory`, its points made from the samples as they are
/// serialized: the export holds no more than its text (DESIGN 14.1).
#[derive(Clone, Debug, Serialize)]
pub(crate) struct JointTrajectory<'a> {
    /// The header.
    pub header: Header,
    /// The URDF's joint names, in chain order.
    pub joint_names: Vec<String>,
    /// One point per sample.
    pub points: Points<'a>,
}

/// The points of a [`JointTrajectory`]: one per sample, in the convention of `map`, serialized
/// as a sequence of [`JointTrajectoryPoint`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Points<'a> {
    samples: &'a [TrajectorySample],
    map: &'a JointMap,
}

impl Points<'_> {
    /// The point of one sample: positions and velocities in the convention of `map`.
    fn point(&self, s: &TrajectorySample) -> JointTrajectoryPoint {
        let map = self.map;
        JointTrajectoryPoint {
            positions: (0..DOF)
                .map(|j| map.sign[j] * s.joints_rad[j] + map.offset_rad[j])
                .collect(),
            velocities: (0..DOF).map(|j| map.sign[j] * s.rates_rad_s[j]).collect(),
            accelerations: Vec::new(),
            effort: Vec::new(),
            time_from_start: duration(s.time_s),
        }
    }
}

impl Serialize for Points<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // as a `Vec` of the points serializes, one point at a time
        serializer.collect_seq(self.samples.iter().map(|s| self.point(s)))
    }
}

/// A time (s, ≥ 0) as a ROS 2 Duration, rounded to the nanosecond.
pub(crate) fn duration(t_s: f64) -> Duration {
    let ns = (t_s.max(0.0) * 1e9).round();
    let sec = (ns / 1e9).floor();
    let nanosec = (ns - sec * 1e9).clamp(0.0, 999_999_999.0);
    Duration {
        sec: sec.min(i32::MAX as f64) as i32,
        nanosec: nanosec as u32,
    }
}

impl<'a> JointTrajectory<'a> {
    /// The message of a sampled trajectory (joints 4 and 6 already shifted into their URDF
    /// ranges, as in the CSV), in the convention of `map`.
    pub(crate) fn new(
        joint_names: &[&str; DOF],
        samples: &'a [TrajectorySample],
        map: &'a JointMap,
    ) -> Self {
        JointTrajectory {
            header: Header {
                stamp: Time { sec: 0, nanosec: 0 },
                frame_id: String::new(),
            },
            joint_names: joint_names.iter().map(|s| s.to_string()).collect(),
            points: Points { samples, map },
        }
    }

    /// The message as text in `format`.
    pub(crate) fn render(&self, format: ExportFormat) -> Result<String, super::ReportError> {
        Ok(match format {
            // compact: a trajectory has some 12 numbers per millisecond of motion
            ExportFormat::Json => serde_json::to_string(self)? + "\n",
            ExportFormat::Yaml => serde_yaml::to_string(self)?,
        })
    }
}

/// The export's file name for a case: `<case>.trajectory_<convention>.<ext>`.
pub(crate) fn file_name(case: &str, map: &JointMap, format: ExportFormat) -> String {
    named(case, map.convention(), format)
}

/// Every name an export of `case` can have: either convention, either format (DESIGN 14.4).
pub(crate) fn export_names(case: &str) -> [String; 4] {
    let (j, y) = (ExportFormat::Json, ExportFormat::Yaml);
    [
        named(case, JointMap::URDF, j),
        named(case, JointMap::URDF, y),
        named(case, JointMap::CONTROLLER, j),
        named(case, JointMap::CONTROLLER, y),
    ]
}

/// `<case>.trajectory_<convention>.<ext>`.
fn named(case: &str, convention: &str, format: ExportFormat) -> String {
    crate::task::files::export(case, convention, format)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_round_to_the_nanosecond_and_carry() {
        assert_eq!(duration(0.0), Duration { sec: 0, nanosec: 0 });
        assert_eq!(
            duration(1.25),
            Duration {
                sec: 1,
                nanosec: 250_000_000
            }
        );
        // 0.1 * 3 is 0.30000000000000004 s: 300 000 000 ns
        assert_eq!(
            duration(0.1 * 3.0),
            Duration {
                sec: 0,
                nanosec: 300_000_000
            }
        );
        // within half a nanosecond of a whole second: the next second, nanosec 0
        assert_eq!(duration(2.9999999999), Duration { sec: 3, nanosec: 0 });
    }
}
