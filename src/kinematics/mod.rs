//! Section 2 of the paper: the robot and the loop it closes. The 6R chain from a URDF with its
//! forward kinematics and Jacobian ([`robot`]), the wrist's kind ([`wrist`]), joint screws and
//! their Lie product ([`screw`], Eqs. (A1)-(A2)), the named joints J1-J9 ([`joints`]) and the
//! 9-joint closed loop with its virtual wrist and joint 9 ([`closed_loop`]).

pub mod closed_loop;
pub mod joints;
pub mod robot;
pub mod screw;
pub mod wrist;
