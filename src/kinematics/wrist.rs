//! Classification of the wrist from the chain's axis lines (Section 2; Section 4.1.1).
//!
//! Works from the geometry of the joint axis lines in the root frame, never from link frames, so
//! the same robot described with other link frames gets the same answer:
//!
//! 1. At the zero posture: are the axes of joints 2, 3, 4 parallel (UR-style arm, for which the
//!    paper expects no path reversal)?
//! 2. The joint-5 angle `θ5*` that makes `ω6 = ω4` (the notional singularity; 0 for the models of
//!    Table 1), if one exists.
//! 3. At that posture, the offset between the (parallel) joint-4 and joint-6 lines, split into
//!    its part along the joint-5 axis (the M-710iC/50E kind) and perpendicular to it (the MA1400
//!    kind). No offset, with joint 5 meeting both, is a spherical wrist.
//!
//! The tool length is measured along the joint-6 axis from its point nearest the joint-5 axis
//! (the wrist point on that axis) to the TCP.

use crate::kinematics::robot::{Robot, DOF};
use crate::kinematics::screw::{closest_points, line_distance, Screw};
use nalgebra::{Point3, Vector3};
use serde::Serialize;

/// The default [`Tolerance::length_m`] (m): 10 µm (DESIGN 2.4), well below any wrist offset of
/// an industrial robot and well above the rounding of vendor URDFs (`rpy` written to 4-10
/// digits).
const DEFAULT_LENGTH_TOL_M: f64 = 1e-5;

/// The default [`Tolerance::angle_rad`] (rad): 10 µrad (DESIGN 2.4), for the same reasons as
/// [`DEFAULT_LENGTH_TOL_M`].
const DEFAULT_ANGLE_TOL_RAD: f64 = 1e-5;

/// Tolerances of the classification.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Lines closer than this (m) meet; an offset below it is none.
    pub length_m: f64,
    /// Directions closer than this (rad) are parallel.
    pub angle_rad: f64,
}

impl Default for Tolerance {
    /// 10 µm and 10 µrad: well below any wrist offset of an industrial robot and well above
    /// the rounding of vendor URDFs (`rpy` written to 4-10 digits).
    fn default() -> Self {
        Tolerance {
            length_m: DEFAULT_LENGTH_TOL_M,
            angle_rad: DEFAULT_ANGLE_TOL_RAD,
        }
    }
}

/// The families of wrist the method distinguishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WristClass {
    /// Axes 4, 5, 6 meet in one point.
    Spherical,
    /// Joint 6 offset from joint 4 perpendicular to the joint-5 axis (MA1400 kind).
    OffsetPerpendicularToJ5,
    /// Joint 4 offset from joint 6 along the joint-5 axis (M-710iC/50E kind).
    OffsetAlongJ5,
    /// An offset with parts both along and perpendicular to the joint-5 axis.
    OffsetOblique,
    /// Axes 4 and 6 collinear while joint 5 misses them: not a wrist the method knows.
    CollinearSkew,
    /// Joints 2, 3, 4 parallel (UR-style arm with an offset wrist).
    ParallelJoints234,
    /// No joint-5 angle makes the joint-4 and joint-6 axes parallel.
    NoParallelPosture,
}

impl WristClass {
    /// A sentence for the user.
    pub fn describe(&self) -> &'static str {
        match self {
            WristClass::Spherical => "spherical wrist (axes 4, 5, 6 meet in one point)",
            WristClass::OffsetPerpendicularToJ5 => {
                "offset wrist, offset perpendicular to the joint-5 axis (MA1400 kind)"
            }
            WristClass::OffsetAlongJ5 => {
                "offset wrist, offset along the joint-5 axis (M-710iC/50E kind)"
            }
            WristClass::OffsetOblique => {
                "offset wrist, offset oblique to the joint-5 axis (parts along and across it)"
            }
            WristClass::CollinearSkew => {
                "axes 4 and 6 can be collinear but joint 5 does not meet them"
            }
            WristClass::ParallelJoints234 => {
                "joints 2, 3, 4 parallel (UR-style arm): offset wrist compensated by the arm, no \
                 path reversal expected (Section 4.1.1)"
            }
            WristClass::NoParallelPosture => {
                "no joint-5 angle makes the joint-4 and joint-6 axes parallel"
            }
        }
    }

    /// Whether the method of the paper applies (a notional or true wrist singularity exists).
    pub fn has_wrist_singularity(&self) -> bool {
        !matches!(
            self,
            WristClass::NoParallelPosture | WristClass::CollinearSkew
        )
    }
}

/// What detection found.
#[derive(Clone, Debug, Serialize)]
pub struct WristGeometry {
    /// The family.
    pub class: WristClass,
    /// Length of the offset between the joint-4 and joint-6 lines at `θ5*` (m).
    pub offset_m: f64,
    /// Part of the offset along the joint-5 axis (m).
    pub offset_along_j5_m: f64,
    /// Part of the offset perpendicular to the joint-5 axis (m).
    pub offset_perpendicular_j5_m: f64,
    /// Distance between the joint-4 and joint-5 lines (m).
    pub distance_j4_j5_m: f64,
    /// Distance between the joint-5 and joint-6 lines (m).
    pub distance_j5_j6_m: f64,
    /// Joint-5 angle at which `ω4 = ω6` (rad), with joints 1-4 and 6 at zero; `None` if none.
    pub theta5_parallel_rad: Option<f64>,
    /// Tool length from the wrist point on the joint-6 axis to the TCP (m).
    pub tool_length_m: f64,
}

impl WristGeometry {
    /// The reference posture of Section 3.1 (ω4 ∥ ω6): zero but for `θ5*` (rad).
    pub fn reference_posture(&self) -> Option<[f64; DOF]> {
        self.theta5_parallel_rad
            .map(|t5| [0.0, 0.0, 0.0, 0.0, t5, 0.0])
    }
}

/// The joint-5 angle (rad, in (-π, π]) that rotates `w6` onto `w4` about `w5`, if any.
fn angle_to_align(
    w5: &Vector3<f64>,
    w6: &Vector3<f64>,
    w4: &Vector3<f64>,
    tol: f64,
) -> Option<f64> {
    if (w6.dot(w5) - w4.dot(w5)).abs() > tol {
        return None;
    }
    let a = w6 - w5 * w6.dot(w5);
    let b = w4 - w5 * w4.dot(w5);
    if a.norm() < tol || b.norm() < tol {
        // joint 6 or 4 along joint 5: any angle keeps them parallel
        return Some(0.0);
    }
    Some(a.cross(&b).dot(w5).atan2(a.dot(&b)))
}

/// Classifies the wrist of `robot` (see the module documentation).
pub fn detect(robot: &Robot, tol: Tolerance) -> WristGeometry {
    let zero = [0.0; DOF];
    let s0 = robot.joint_screws(&zero);
    let parallel = |a: &Screw, b: &Screw| a.w.cross(&b.w).norm() < tol.angle_rad;
    let ur_style = parallel(&s0[1], &s0[2]) && parallel(&s0[2], &s0[3]);
    let t5 = angle_to_align(&s0[4].w, &s0[5].w, &s0[3].w, tol.angle_rad);
    let posture = t5.map_or(zero, |t| [0.0, 0.0, 0.0, 0.0, t, 0.0]);
    let s = robot.joint_screws(&posture);
    let (s4, s5, s6) = (s[3], s[4], s[5]);
    let p4 = s4.point_on_line();
    let p6 = s6.point_on_line();
    let d = p6 - p4;
    let offset = d - s4.w * d.dot(&s4.w);
    let along = offset.dot(&s5.w).abs();
    let across = (offset - s5.w * offset.dot(&s5.w)).norm();
    let d45 = line_distance(&s4, &s5);
    let d56 = line_distance(&s5, &s6);
    let tcp = robot.tcp_frame(&posture);
    let tcp_point = Point3::from(tcp.translation.vector);
    let wrist_point = closest_points(&s6, &s5).map_or(p6, |(on6, _)| on6);
    let u = tcp.rotation * Vector3::z();
    let tool_length_m = (tcp_point - wrist_point).dot(&u);
    let class = if ur_style {
        WristClass::ParallelJoints234
    } else if t5.is_none() {
        WristClass::NoParallelPosture
    } else if offset.norm() < tol.length_m {
        if d45 < tol.length_m && d56 < tol.length_m {
            WristClass::Spherical
        } else {
            WristClass::CollinearSkew
        }
    } else if across < tol.length_m {
        WristClass::OffsetAlongJ5
    } else if along < tol.length_m {
        WristClass::OffsetPerpendicularToJ5
    } else {
        WristClass::OffsetOblique
    };
    WristGeometry {
        class,
        offset_m: offset.norm(),
        offset_along_j5_m: along,
        offset_perpendicular_j5_m: across,
        distance_j4_j5_m: d45,
        distance_j5_j6_m: d56,
        theta5_parallel_rad: t5,
        tool_length_m,
    }
}
