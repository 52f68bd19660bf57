//! The task's reference postures resolved against its robot (DESIGN 13): joint names looked up,
//! a TCP target solved by inverse kinematics, joint 5 moved to ω4 ∥ ω6, the URDF limits checked,
//! and the arm singularities near each posture collected as warnings.

use super::error::place;
use super::{PostureKind, PostureSpec, Task, TaskError};
use crate::closed_loop::RobotModel;
use crate::robot::posture::{
    named_posture, reference_posture, singularity_warnings, solve_tcp, PostureError,
};
use crate::robot::DOF;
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
pub fn resolve(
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
            crate::robot::posture::joint_index(robot, &a.name)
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
    Ok(warnings)
}
