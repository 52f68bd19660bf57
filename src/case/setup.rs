//! The 9-joint loop of one case of a task (Section 2, DESIGN 3 and 15): its setup from the task
//! and the case, and the part of the path the crossing covers.

use crate::engine::follow::FollowSettings;
use crate::kinematics::closed_loop::{ClosedLoop, LoopSetup, RobotModel, Seam};
use crate::method::maneuver::execute::Span;
use crate::task::{Case, SeamSpan, Task};
use nalgebra::Point3;

/// The loop of one case: the robot model's at the case's reference posture, with the case's
/// setup ([`case_setup`]).
pub(crate) fn case_loop(model: &RobotModel, task: &Task, case: &Case) -> ClosedLoop {
    model.loop_at(case.reference_rad.as_ref(), case_setup(task, case))
}

/// The follower settings of a task: its series order, the defaults otherwise.
pub(crate) fn follow_settings(task: &Task) -> FollowSettings {
    FollowSettings {
        order: task.order,
        ..FollowSettings::default()
    }
}

/// The loop setup of one case of a task: its deflection, the task's pivot and tilt centre, or
/// its seam.
pub fn case_setup(task: &Task, case: &Case) -> LoopSetup {
    LoopSetup {
        deflection_rad: case.deflection_rad,
        pivot_m: task.pivot_m,
        tilt: task.tilt,
        seam: case.seam.map(|s| s.seam),
    }
}

/// The part of a case's seam the crossing covers (loop sign of θ9; DESIGN 15.2): θ9ref ± the
/// task's window for the paper's construction and an arc without `from`/`to`; the arc's
/// `from`..`to`; the line from its start point to its end point.
pub(crate) fn case_span(lp: &ClosedLoop, task: &Task, case: &Case, theta9_ref: f64) -> Span {
    let Some(seam) = case.seam else {
        return Span::around(theta9_ref, task.window_rad);
    };
    match seam.span {
        SeamSpan::Window => Span::around(theta9_ref, task.window_rad),
        SeamSpan::Angles { from_rad, to_rad } => Span {
            first: from_rad,
            last: to_rad,
        },
        SeamSpan::Points { end } => {
            let Seam::Line {
                point, direction, ..
            } = seam.seam
            else {
                return Span::around(theta9_ref, task.window_rad);
            };
            // the desired TCP is tcp0 + θ9·direction (DESIGN 15.1)
            let tcp0 = lp.desired_tcp(0.0);
            let at = |p: Point3<f64>| (p - tcp0).dot(&direction);
            Span {
                first: at(point),
                last: at(Point3::from(end)),
            }
        }
    }
}
