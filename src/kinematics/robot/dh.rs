//! Standard (distal) Denavit-Hartenberg rows, the convention of the paper's Table 1.
//!
//! Row `i` is `Rz(θᵢ + offsetᵢ) · Tz(dᵢ) · Tx(rᵢ) · Rx(αᵢ)`; the z-axis before row `i` is joint
//! `i`'s axis. Used to check the URDF models against Table 1 and the virtual joints 7-8 against
//! its rows 7-8. Angles in radians, lengths in metres.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// One row of a D-H table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// Value added to the joint angle (rad), the table's `+θ` column.
    pub offset: f64,
    /// Offset along the joint's z-axis (m).
    pub d: f64,
    /// Link length along the local x-axis (m).
    pub r: f64,
    /// Twist about the local x-axis (rad).
    pub alpha: f64,
}

impl DhRow {
    /// The displacement of this row at joint angle `theta` (rad).
    pub fn transform(&self, theta: f64) -> Isometry3<f64> {
        let rz = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta + self.offset),
        );
        let rest = Isometry3::from_parts(
            Translation3::new(self.r, 0.0, self.d),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.alpha),
        );
        rz * rest
    }
}

/// The product of the rows at the given joint angles (rad); `frames[i]` is the frame after row
/// `i`, whose z-axis is joint `i + 2`'s axis.
pub fn dh_frames(rows: &[DhRow], theta: &[f64]) -> Vec<Isometry3<f64>> {
    let mut acc = Isometry3::identity();
    rows.iter()
        .zip(theta)
        .map(|(row, &t)| {
            acc *= row.transform(t);
            acc
        })
        .collect()
}
