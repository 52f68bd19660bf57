//! `wristcross inspect`: the chain, the wrist class and offset, the joint-5 angle of ω4 ∥ ω6 and
//! the tool length of a URDF robot (Section 2).

use crate::error::RobotError;
use crate::kinematics::robot::posture::{
    arm_measures, reference_from_angles, singularity_warnings, ArmMeasures, PostureError,
};
use crate::kinematics::robot::{urdf::load_robot_rooted, Robot};
use crate::kinematics::wrist::{detect, Tolerance, WristGeometry};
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
    /// Show the virtual joints 7-9 for this tool deflection (rad), with the pivot and the
    /// construction below.
    pub deflection_rad: Option<f64>,
    /// Distance of the joint-9 pivot beyond the TCP (m).
    pub pivot_m: f64,
    /// The deflection construction.
    pub tilt: crate::kinematics::closed_loop::TiltCentre,
    /// The link the chain starts at (`--root`, DESIGN 13.4); `None`: the URDF tree's root.
    pub root: Option<String>,
    /// A reference posture to check (`--posture`): angles (rad) by URDF joint name or `j1` …
    /// `j6`, the others at 0; joint 5 is then moved to ω4 ∥ ω6 (DESIGN 13.3).
    pub posture: Option<Vec<(String, f64)>>,
}

/// Why `inspect` failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InspectError {
    /// The robot description was refused.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The `--posture` cannot be used.
    #[error("--posture: {0}")]
    Posture(#[from] PostureError),
}

impl InspectError {
    /// The process exit code: bad input.
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::BAD_INPUT
    }
}

/// The reference posture (ω4 ∥ ω6) at which the loop is built, and how near the arm's own
/// singularities it is (DESIGN 13.5).
#[derive(Clone, Debug, Serialize)]
pub struct ReferenceReport {
    /// Whether it was given (`--posture`) rather than the default URDF zero.
    pub given: bool,
    /// The six joint angles (deg) by URDF joint name, joint 5 at ω4 ∥ ω6.
    pub joints_deg: Vec<(String, f64)>,
    /// The TCP there (m, root frame).
    pub tcp_m: [f64; 3],
    /// The tool direction there.
    pub tool_direction: [f64; 3],
    /// The measures of the arm's singularities.
    pub measures: ArmMeasures,
    /// One sentence per arm singularity near it.
    pub warnings: Vec<String>,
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
    /// A point of the joint's axis line at the zero posture, in the root frame (m): for a
    /// moving joint the point nearest the previous joint's; for a fixed joint its child's origin.
    pub position_m: [f64; 3],
    /// `origin xyz` as written in the URDF (m, parent link frame).
    pub origin_xyz_m: [f64; 3],
    /// `origin rpy` as written in the URDF (rad).
    pub origin_rpy_rad: [f64; 3],
    /// `axis xyz` as written in the URDF (joint frame).
    pub axis_xyz: Option<[f64; 3]>,
    /// Position limits (deg), where the URDF gives them.
    pub limits_deg: Option<[f64; 2]>,
    /// Velocity limit (rad/s), where the URDF gives one.
    pub velocity_limit_rad_s: Option<f64>,
}

/// A virtual joint of the 9-joint loop (Section 2) at the reference posture, in the root frame.
#[derive(Clone, Debug, Serialize)]
pub struct VirtualJoint {
    /// 7, 8 or 9.
    pub number: usize,
    /// What it is.
    pub role: &'static str,
    /// A point on its axis line (m).
    pub point_m: [f64; 3],
    /// Its axis direction (unit).
    pub axis: [f64; 3],
}

/// The virtual joints 7-9 for one deflection.
#[derive(Clone, Debug, Serialize)]
pub struct VirtualLoop {
    /// The tool deflection (deg).
    pub deflection_deg: f64,
    /// The construction.
    pub tilt: crate::kinematics::closed_loop::TiltCentre,
    /// Distance of the joint-9 pivot beyond the TCP (m).
    pub pivot_m: f64,
    /// Joints 7, 8 (through the TCP) and 9 (through the pivot), at the reference posture.
    pub joints: Vec<VirtualJoint>,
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
    /// The virtual joints 7-9 (with `--deflection`, where the wrist has a posture with
    /// ω4 ∥ ω6).
    pub virtual_loop: Option<VirtualLoop>,
    /// The reference posture and its warnings (where the wrist has a posture with ω4 ∥ ω6).
    pub reference_posture: Option<ReferenceReport>,
}

/// Loads and classifies the robot.
pub fn inspect(opts: &InspectOptions) -> Result<InspectReport, InspectError> {
    let robot = load_robot_rooted(
        &opts.urdf,
        opts.root.as_deref(),
        opts.tip.as_deref(),
        opts.tool_length_m,
    )?;
    let tol = Tolerance::default();
    let wrist = detect(&robot, tol);
    let reference = match &opts.posture {
        Some(angles) => Some(reference_from_angles(&robot, angles)?),
        None => wrist.reference_posture(),
    };
    let virtual_loop = match (opts.deflection_rad, reference) {
        (Some(d), Some(reference)) => Some(virtual_loop(&robot, reference, d, opts)),
        _ => None,
    };
    let reference_posture = reference.map(|q| {
        let x = robot.tcp_frame(&q);
        ReferenceReport {
            given: opts.posture.is_some(),
            joints_deg: robot
                .joint_names()
                .iter()
                .zip(q)
                .map(|(n, a)| (n.to_string(), clean(a.to_degrees())))
                .collect(),
            tcp_m: xyz(&x.translation.vector),
            tool_direction: xyz(&(x.rotation * nalgebra::Vector3::z())),
            measures: arm_measures(&robot, &q),
            warnings: singularity_warnings(&robot, &q),
        }
    });
    let mut r = report(&robot, wrist, opts.urdf.display().to_string());
    r.virtual_loop = virtual_loop;
    r.reference_posture = reference_posture;
    Ok(r)
}

/// Joints 7-9 of the loop at the reference posture (Section 2; DESIGN 3.1).
fn virtual_loop(
    robot: &Robot,
    reference: [f64; crate::kinematics::robot::DOF],
    deflection_rad: f64,
    opts: &InspectOptions,
) -> VirtualLoop {
    use crate::kinematics::joints::{J7, J8, J9};
    let setup = crate::kinematics::closed_loop::LoopSetup {
        deflection_rad,
        pivot_m: opts.pivot_m,
        tilt: opts.tilt,
        seam: None,
    };
    let lp =
        crate::kinematics::closed_loop::ClosedLoop::at_reference(robot.clone(), reference, setup);
    let s = lp.joint_screws(&lp.construction_posture());
    let tcp = robot.tcp_point(&reference);
    // each line's point nearest the TCP: the TCP itself for joints 7 and 8, the pivot (the
    // centre of the desired TCP circle) for joint 9
    let joint = |number, role, j: usize| {
        let p0 = s[j].point_on_line();
        let w = s[j].w;
        VirtualJoint {
            number,
            role,
            point_m: xyz(&(p0 + w * (tcp - p0).dot(&w)).coords),
            axis: xyz(&w),
        }
    };
    VirtualLoop {
        deflection_deg: deflection_rad.to_degrees(),
        tilt: opts.tilt,
        pivot_m: opts.pivot_m,
        joints: vec![
            joint(
                7,
                "virtual wrist, through the TCP: θ7 is the tool's deviation",
                J7,
            ),
            joint(
                8,
                "virtual wrist, through the TCP, along the desired tool axis",
                J8,
            ),
            joint(9, "the desired tool motion, through the pivot", J9),
        ],
    }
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
        let limits = number.map(|n| &robot.joints[n - 1].limits);
        chain.push(JointLine {
            name: cj.name.clone(),
            kind: cj.kind.clone(),
            number,
            child: cj.child.clone(),
            axis,
            position_m: xyz(&position),
            origin_xyz_m: cj.origin_xyz_m,
            origin_rpy_rad: cj.origin_rpy_rad,
            axis_xyz: cj.axis_xyz,
            limits_deg: limits.and_then(|l| Some([l.lower?.to_degrees(), l.upper?.to_degrees()])),
            velocity_limit_rad_s: limits.and_then(|l| l.velocity),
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
        virtual_loop: None,
        reference_posture: None,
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

/// `inspect`: the listing, or its JSON, for standard output.
pub fn run(opts: &InspectOptions, json: bool) -> Result<super::Finished, super::CommandError> {
    let report = inspect(opts)?;
    Ok(super::Finished::ok(if json {
        report.json()?
    } else {
        report.text()
    }))
}
