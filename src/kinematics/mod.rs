//! Section 2 of the paper: the robot and the loop it closes. The 6R chain from a URDF with its
//! forward kinematics and Jacobian ([`robot`]), the wrist's kind ([`wrist`]), joint screws and
//! their Lie product ([`screw`], Eqs. (A1)-(A2)), the named joints J1-J9 ([`joints`]) and the
//! 9-joint closed loop with its virtual wrist and joint 9 ([`closed_loop`]).

pub(crate) mod closed_loop;
pub mod joints;
pub(crate) mod robot;
pub(crate) mod screw;
pub(crate) mod wrist;

pub use closed_loop::{
    physical_joints, ClosedLoop, LoopPosture, LoopSetup, RobotModel, TiltCentre, DEFAULT_PIVOT_M,
};
pub use robot::dh::{dh_frames, DhRow};
pub use robot::posture::{
    arm_measures, axes_4_6, check_limits, named_posture, nearest_parallel_theta5, reference_near,
    singularity_warnings, solve_tcp, PostureError,
};
pub use robot::urdf::LoadOptions;
pub use robot::{Robot, DOF};
pub use screw::{line_distance, Screw};
pub use wrist::{detect, Tolerance, WristClass, WristGeometry};
