//! Named joints of the 9-joint loop (Section 2), the passive sets the method uses, and the one
//! place where joint 9's loop sign becomes the paper's sign.
//!
//! A loop posture ([`crate::kinematics::closed_loop::LoopPosture`]) is indexed by these constants: `q[J4]`
//! is θ4. The paper numbers joints from 1; the constants are the 0-based array indices, and
//! [`number`] gives the paper's number for messages.
//!
//! **Sign of joint 9.** Inside, θ9 has the sign of the plain D-H loop `A1⋯A8·A9(θ9) = I`
//! (DESIGN 3.2). The paper's tables report θ9 and C4/C9 with that same sign: read with its Limit
//! column as the maneuver's own C4/C9, they give the sign of every Limit in Tables 2 and 3
//! (DESIGN 3.4). The reported sign is still set in one place, here: every conversion goes
//! through [`theta9_paper`] / [`theta9_loop`] and [`ratio_paper`] / [`ratio_loop`], and names
//! ending in `_loop` or `_paper` say which convention a value is in.

use std::fmt;

/// Joint 1 (base rotation), grounded.
pub const J1: usize = 0;
/// Joint 2 (shoulder).
pub const J2: usize = 1;
/// Joint 3 (elbow).
pub const J3: usize = 2;
/// Joint 4, the first wrist joint: the one whose rate C4 the maneuver limits.
pub const J4: usize = 3;
/// Joint 5, the wrist bend; θ5 changes sign on each isolated segment of a path reversal.
pub const J5: usize = 4;
/// Joint 6: the combined angle θ6 = θ6W + θ6T of the physical and the virtual joint 6.
pub const J6: usize = 5;
/// Joint 7, virtual: θ7 is the tool deviation angle.
pub const J7: usize = 6;
/// Joint 8, virtual, with joint 6 and 7 the virtual wrist about the TCP.
pub const J8: usize = 7;
/// Joint 9, virtual, grounded: the desired tool motion (θ9 in the loop sign).
pub const J9: usize = 8;

/// Number of joints of the loop.
pub const LOOP_JOINTS: usize = 9;

/// The six physical joints (1-6): the passive set of the actual path driven by joint 9, and of
/// removing the deviation with joint 7 (Section 3.1).
pub const ROBOT: [usize; 6] = [J1, J2, J3, J4, J5, J6];
/// Passive set of the actual path (θ7 = θ8 = 0) driven by joint 9.
pub const ACTUAL_BY_J9: [usize; 6] = ROBOT;
/// Passive set of the actual path driven by joint 4, joint 9 passive (Section 3.4).
pub const ACTUAL_BY_J4: [usize; 6] = [J1, J2, J3, J5, J6, J9];
/// Passive set of an adjusted path: joints 4 and 9 at a constant rate ratio, joint 6 held or
/// guided, the virtual wrist (7, 8) taking up the deviation (Section 3; also the corrections of
/// the `pivot` start and the flipped saddle, with joints 4, 6 and 9 held).
pub const ADJUSTED: [usize; 6] = [J1, J2, J3, J5, J7, J8];
/// Passive set of the least-maximum search, joints 4, 5, 6 guided (Section 3.2), and of its
/// virtual displacements.
pub const LEAST_MAX: [usize; 6] = [J1, J2, J3, J7, J8, J9];
/// Joints 1-6 and 9: the screw matrix whose rank drop is a true singularity of the actual path.
pub const ACTUAL_PATH_SCREWS: [usize; 7] = [J1, J2, J3, J4, J5, J6, J9];

/// The paper's number of the joint at index `j` (1-9).
pub fn number(j: usize) -> usize {
    j + 1
}

/// Six joints, shown by the paper's numbers (`1, 2, 3, 5, 7, 8`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointSet(pub [usize; 6]);

impl fmt::Display for JointSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, &j) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{}", number(j))?;
        }
        Ok(())
    }
}

/// The sign of the paper's θ9 relative to the loop's (DESIGN 3.4): `+1`, the two run together.
pub const PAPER_SIGN: f64 = 1.0;

/// θ9 in the paper's sign (Tables 2, 3: θA9) from the loop sign (rad or deg alike).
pub fn theta9_paper(theta9_loop: f64) -> f64 {
    PAPER_SIGN * theta9_loop
}

/// θ9 in the loop sign from the paper's sign (rad or deg alike).
pub fn theta9_loop(theta9_paper: f64) -> f64 {
    PAPER_SIGN * theta9_paper
}

/// C4/C9 in the paper's sign of θ9 from the loop sign (dimensionless).
pub fn ratio_paper(ratio_loop: f64) -> f64 {
    PAPER_SIGN * ratio_loop
}

/// C4/C9 in the loop sign of θ9 from the paper's sign (dimensionless).
pub fn ratio_loop(ratio_paper: f64) -> f64 {
    PAPER_SIGN * ratio_paper
}

/// The signed difference `a − b` wrapped to (−π, π] (rad).
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (a - b).rem_euclid(tau);
    if d > std::f64::consts::PI {
        d - tau
    } else {
        d
    }
}

/// A loop posture with the wrist rolls, joints 4 and 6, wrapped to (−π, π] (rad).
pub fn wrap_wrist_rolls(mut q: [f64; LOOP_JOINTS]) -> [f64; LOOP_JOINTS] {
    for j in [J4, J6] {
        q[j] = angle_diff(q[j], 0.0);
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_sets_print_the_paper_numbers() {
        assert_eq!(JointSet(ADJUSTED).to_string(), "1, 2, 3, 5, 7, 8");
        assert_eq!(JointSet(ACTUAL_BY_J4).to_string(), "1, 2, 3, 5, 6, 9");
    }

    #[test]
    fn sign_conversions_are_inverse() {
        for x in [-1.5, 0.0, 2.25, f64::INFINITY] {
            assert_eq!(theta9_loop(theta9_paper(x)), x);
            assert_eq!(ratio_loop(ratio_paper(x)), x);
        }
    }
}

/// A θ9 value at the edges with its unit: degrees, or millimetres where joint 9 is prismatic (a
/// line seam, θ9 a length in m inside; DESIGN 15.3). Printed with the unit and the format's
/// precision, 3 decimals by default (`{:.6}` in error messages).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Theta9Display {
    /// The value (deg or mm).
    pub value: f64,
    /// `°` or ` mm`.
    pub unit: &'static str,
}

impl Theta9Display {
    /// `theta9` (rad, or m where `prismatic`) in degrees or mm; signs are the caller's.
    pub fn new(prismatic: bool, theta9: f64) -> Self {
        if prismatic {
            Theta9Display {
                value: theta9 * 1e3,
                unit: " mm",
            }
        } else {
            Theta9Display {
                value: theta9.to_degrees(),
                unit: "°",
            }
        }
    }
}

impl std::fmt::Display for Theta9Display {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.*}{}",
            f.precision().unwrap_or(3),
            self.value,
            self.unit
        )
    }
}
