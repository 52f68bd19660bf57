//! `wristcross inspect`: the chain, the wrist class and offset, the joint-5 angle of ω4 ∥ ω6 and
//! the tool length of a URDF robot (Section 2).

use crate::error::RobotError;
use crate::robot::{urdf::load_robot, Robot};
use crate::wrist::{detect, Tolerance, WristGeometry};
use nalgebra::Isometry3;
use serde::Serialize;
use std::path::PathBuf;

/// What to inspect.
#[derive(Clone, Debug)]
pub struct InspectOptions {
    /// The URDF file.
    pub urdf: PathBuf,
    /// Tip link, if not the default.
    pub tip: Option<String>,
    /// Tool length beyond the tip link origin along the joint-6 axis (m).
    pub tool_length_m: f64,
}

/// One joint of the chain at the zero posture, in the root frame.
#[derive(Clone, Debug, Serialize)]
pub struct JointLine {
    /// URDF joint name.
    pub name: String,
    /// `revolute`, `continuous` or `fixed`.
    pub kind: String,
    /// Number among the six moving joints (1-6), if moving.
    pub number: Option<usize>,
    /// Child link.
    pub child: String,
    /// Axis direction (unit) for a moving joint.
    pub axis: Option<[f64; 3]>,
    /// Origin of the child link frame at the zero posture (m).
    pub position_m: [f64; 3],
}

/// The result of `inspect`.
#[derive(Clone, Debug, Serialize)]
pub struct InspectReport {
    /// The file read.
    pub file: String,
    /// The URDF robot name.
    pub robot: String,
    /// Root link.
    pub root_link: String,
    /// Tip link.
    pub tip_link: String,
    /// The chain, root to tip.
    pub chain: Vec<JointLine>,
    /// The wrist classification.
    pub wrist: WristGeometry,
    /// A sentence describing the class.
    pub wrist_description: String,
    /// Joint-5 angle at which ω4 ∥ ω6 (deg).
    pub theta5_parallel_deg: Option<f64>,
    /// Tool length from the wrist point on the joint-6 axis to the TCP (m).
    pub tool_length_m: f64,
    /// Tool length beyond the tip link origin, as given (m).
    pub tool_beyond_tip_m: f64,
    /// TCP position at the zero posture (m).
    pub tcp_at_zero_m: [f64; 3],
    /// Tool direction (joint-6 axis out of the flange) at the zero posture.
    pub tool_direction_at_zero: [f64; 3],
}

/// Loads and classifies the robot.
pub fn inspect(opts: &InspectOptions) -> Result<InspectReport, RobotError> {
    let robot = load_robot(&opts.urdf, opts.tip.as_deref(), opts.tool_length_m)?;
    let wrist = detect(&robot, Tolerance::default());
    Ok(report(&robot, wrist, opts.urdf.display().to_string()))
}

fn xyz(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [clean(v.x), clean(v.y), clean(v.z)]
}

/// Rounds away float noise below 1e-12 so listings read as the file does.
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        0.0
    } else {
        x
    }
}

fn report(robot: &Robot, wrist: WristGeometry, file: String) -> InspectReport {
    let mut chain = Vec::new();
    let mut frame = Isometry3::identity();
    let mut moving = 0;
    // positions: moving joints lie on their axis lines; fixed joints at their child's origin,
    // which at zero we know only for the tip; list the axis line points for moving joints.
    for cj in &robot.chain {
        let (number, axis, position) = if cj.kind == "fixed" {
            let p = if cj.child == robot.tip_link {
                robot.tip_at_zero.translation.vector
            } else {
                frame.translation.vector
            };
            (None, None, p)
        } else {
            let j = &robot.joints[moving];
            moving += 1;
            let line = j.axis_at_zero;
            // the point of the axis line nearest the previous joint position
            let prev = nalgebra::Point3::from(frame.translation.vector);
            let foot = line.point_on_line() + line.w * (prev - line.point_on_line()).dot(&line.w);
            frame = Isometry3::translation(foot.x, foot.y, foot.z);
            (Some(moving), Some(xyz(&line.w)), foot.coords)
        };
        chain.push(JointLine {
            name: cj.name.clone(),
            kind: cj.kind.clone(),
            number,
            child: cj.child.clone(),
            axis,
            position_m: xyz(&position),
        });
    }
    InspectReport {
        file,
        robot: robot.name.clone(),
        root_link: robot.root_link.clone(),
        tip_link: robot.tip_link.clone(),
        chain,
        wrist_description: wrist.class.describe().to_string(),
        theta5_parallel_deg: wrist.theta5_parallel_rad.map(f64::to_degrees),
        tool_length_m: wrist.tool_length_m,
        tool_beyond_tip_m: robot.tool_beyond_tip,
        tcp_at_zero_m: xyz(&robot.tcp_at_zero.translation.vector),
        tool_direction_at_zero: xyz(&robot.tool_direction_at_zero()),
        wrist,
    }
}

impl InspectReport {
    /// The report as an aligned text listing.
    pub fn text(&self) -> String {
        crate::report::text::inspect_listing(self)
    }

    /// The report as JSON.
    pub fn json(&self) -> Result<String, crate::report::ReportError> {
        crate::report::json::to_json(self)
    }
}
