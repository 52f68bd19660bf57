//! The task's reference postures resolved against its robot (DESIGN 13): joint names looked up,
//! a TCP target solved by inverse kinematics, joint 5 moved to ω4 ∥ ω6, the URDF limits checked,
//! and the arm singularities near each posture collected as warnings.

use super::error::place;
use super::{PostureKind, PostureSpec, Task, TaskError};
use crate::kinematics::closed_loop::{radial_from_axis, RobotModel, Seam};
use crate::kinematics::robot::posture::{
    named_posture, reference_posture, singularity_warnings, solve_tcp, PostureError,
};
use crate::kinematics::robot::DOF;
use nalgebra::{Point3, Vector3};

/// A warning about a reference posture (DESIGN 13.5), printed on standard error by `plan` and
/// `analyze`: it does not stop the task.
#[derive(Clone, Debug, PartialEq)]
pub struct PostureWarning {
    /// `file:line:column: field` of the posture, or `file` for the default one.
    pub place: String,
    /// The sentence.
    pub message: String,
}

impl std::fmt::Display for PostureWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: warning: {}", self.place, self.message)
    }
}

/// The reference posture of `spec` for the robot of `model` (rad): the named or solved posture
/// with joint 5 at the nearest ω4 ∥ ω6, within the URDF limits.
pub(super) fn resolve(
    task: &Task,
    model: &RobotModel,
    spec: &PostureSpec,
) -> Result<[f64; DOF], TaskError> {
    let robot = &model.robot;
    let err = |field: &str, at, e: PostureError| TaskError::Posture {
        path: task.file.clone(),
        at,
        field: field.to_string(),
        source: Box::new(e),
    };
    let named = |angles: &[super::JointAngle]| -> Result<[f64; DOF], TaskError> {
        for a in angles {
            // an unknown name is refused at its own line
            crate::kinematics::robot::posture::joint_index(robot, &a.name)
                .map_err(|e| err(&a.field, a.at, e))?;
        }
        let pairs: Vec<(&str, f64)> = angles
            .iter()
            .map(|a| (a.name.as_str(), a.angle_rad))
            .collect();
        named_posture(robot, &pairs).map_err(|e| err(&spec.field, spec.at, e))
    };
    let q = match &spec.kind {
        PostureKind::Joints(angles) => named(angles)?,
        PostureKind::Tcp {
            position_m,
            direction,
            near,
        } => {
            let seed = named(near)?;
            solve_tcp(
                robot,
                &Point3::from(*position_m),
                &Vector3::from(*direction),
                &seed,
            )
            .map_err(|e| err(&spec.field, spec.at, e))?
        }
    };
    reference_posture(robot, &q).map_err(|e| err(&spec.field, spec.at, e))
}

/// Fills in [`super::Case::reference_rad`] of every case with a posture, solving each distinct
/// posture once, and returns the warnings of DESIGN 13.5: one per arm singularity near a
/// reference posture used (the model's default one included, where a case uses it).
pub fn resolve_postures(
    task: &mut Task,
    model: &RobotModel,
) -> Result<Vec<PostureWarning>, TaskError> {
    let mut solved: Vec<(PostureSpec, [f64; DOF])> = Vec::new();
    let mut warnings = Vec::new();
    let mut default_used = false;
    let mut resolved = Vec::with_capacity(task.cases.len());
    for case in &task.cases {
        let Some(spec) = &case.posture else {
            default_used = true;
            resolved.push(None);
            continue;
        };
        if let Some((_, r)) = solved.iter().find(|(s, _)| s == spec) {
            resolved.push(Some(*r));
            continue;
        }
        let r = resolve(task, model, spec)?;
        for message in singularity_warnings(&model.robot, &r) {
            warnings.push(PostureWarning {
                place: format!("{}: {}", place(&task.file, &spec.at), spec.field),
                message,
            });
        }
        solved.push((spec.clone(), r));
        resolved.push(Some(r));
    }
    if default_used {
        for message in singularity_warnings(&model.robot, &model.reference) {
            warnings.push(PostureWarning {
                place: format!(
                    "{}: the default reference posture (the URDF zero, joint 5 at ω4 ∥ ω6)",
                    task.file.display()
                ),
                message,
            });
        }
    }
    for (case, r) in task.cases.iter_mut().zip(resolved) {
        case.reference_rad = r;
    }
    for (i, case) in task.cases.iter().enumerate() {
        check_arc_reaches_tcp(task, model, i, case)?;
    }
    Ok(warnings)
}

/// Least distance of the reference TCP from an arc seam's pivot axis (m): nearer, the point
/// of the circle nearest the TCP, where θ9 = 0 and the tool aims at the pivot, is undefined
/// (DESIGN 15.1), the radius defaulted from it would be zero, and the tool's direction on the
/// seam would be an arbitrary normal of the axis.
pub(super) const MIN_PIVOT_DISTANCE_M: f64 = 1e-6;

/// Refuses an arc seam whose pivot axis passes through the case's reference TCP
/// ([`MIN_PIVOT_DISTANCE_M`]), at the seam's `pivot_point`.
fn check_arc_reaches_tcp(
    task: &Task,
    model: &RobotModel,
    i: usize,
    case: &super::Case,
) -> Result<(), TaskError> {
    let Some(super::CaseSeam {
        seam:
            Seam::Arc {
                pivot_point,
                pivot_direction,
                ..
            },
        at,
        ..
    }) = case.seam
    else {
        return Ok(());
    };
    let reference = case.reference_rad.unwrap_or(model.reference);
    let tcp = model.robot.tcp_point(&reference);
    let distance = radial_from_axis(&pivot_point, &pivot_direction.normalize(), &tcp).norm();
    if distance >= MIN_PIVOT_DISTANCE_M {
        return Ok(());
    }
    Err(TaskError::OutOfRange {
        path: task.file.clone(),
        at,
        field: format!("cases[{i}].seam.arc.pivot_point"),
        value: format!(
            "a pivot axis {distance:.3e} m from the reference TCP ({:.6}, {:.6}, {:.6}) m",
            tcp.x, tcp.y, tcp.z
        ),
        expected: format!(
            "an axis at least {MIN_PIVOT_DISTANCE_M:e} m from the reference TCP: the arc is \
             the TCP's circle about it, from the circle's point nearest the TCP"
        ),
    })
}
