//! `wristcross inspect`: the chain, the wrist class and offset, the joint-5 angle of ω4 ∥ ω6 and
//! the tool length of a URDF robot (Section 2).

use crate::error::RobotError;
use crate::kinematics::robot::posture::{
    arm_measures, reference_from_angles, singularity_warnings, PostureError,
};
use crate::kinematics::robot::{urdf::LoadOptions, Robot};
use crate::kinematics::wrist::{detect, Tolerance};
use crate::report::inspect::{
    clean, xyz, InspectReport, ReferenceReport, VirtualJoint, VirtualLoop,
};
use std::path::PathBuf;

/// What to inspect.
#[derive(Clone, Debug)]
pub(crate) struct InspectOptions {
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

/// Loads and classifies the robot.
pub(crate) fn inspect(opts: &InspectOptions) -> Result<InspectReport, InspectError> {
    let robot = Robot::load(&LoadOptions {
        root: opts.root.as_deref(),
        tip: opts.tip.as_deref(),
        tool_length_m: opts.tool_length_m,
        ..LoadOptions::file(&opts.urdf)
    })?;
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
    let mut r = InspectReport::new(&robot, wrist, opts.urdf.display().to_string());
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

/// `inspect`: the listing, or its JSON, for standard output.
pub(crate) fn run(
    opts: &InspectOptions,
    json: bool,
) -> Result<super::Finished, super::CommandError> {
    let report = inspect(opts)?;
    Ok(super::Finished::ok(if json {
        report.json()?
    } else {
        report.text()
    }))
}
