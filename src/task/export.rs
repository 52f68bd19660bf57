//! What a task asks of the trajectory export (DESIGN 14.3, 14.4): its format, and the
//! controller's conventions for each joint's angle. Part of the task, read by the exporter.

use crate::kinematics::robot::DOF;
use serde::{Deserialize, Serialize};

/// The format of the trajectory export.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExportFormat {
    /// JSON (`serde_json`, compact, one line).
    Json,
    /// YAML (the form `ros2 topic pub` takes).
    Yaml,
}

impl ExportFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Json => "json",
            ExportFormat::Yaml => "yaml",
        }
    }
}

/// Per joint, in chain order: controller angle = `sign` · URDF angle + `offset_rad`
/// (DESIGN 14.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointMap {
    /// +1 or −1 per joint.
    pub sign: [f64; DOF],
    /// The controller's angle at the URDF's zero, per joint (rad).
    pub offset_rad: [f64; DOF],
    /// Whether the task gave a `controller` map (the file name then says `controller`, even
    /// where every entry is the identity).
    pub given: bool,
}

impl JointMap {
    /// The URDF's own convention.
    pub fn identity() -> Self {
        JointMap {
            sign: [1.0; DOF],
            offset_rad: [0.0; DOF],
            given: false,
        }
    }

    /// The name of the URDF's convention, [`JointMap::convention`] without a `controller` map.
    pub const URDF: &'static str = "urdf";
    /// The name of a controller's convention, [`JointMap::convention`] with a `controller` map.
    pub const CONTROLLER: &'static str = "controller";

    /// `urdf` or `controller`: the convention the exported angles are in.
    pub fn convention(&self) -> &'static str {
        if self.given {
            Self::CONTROLLER
        } else {
            Self::URDF
        }
    }
}
