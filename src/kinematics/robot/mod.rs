//! The 6R robot: a serial chain of six revolute joints from a URDF, its tool, forward
//! kinematics, joint screws at any posture and the robot Jacobian (Section 2; Appendix A,
//! Eq. (A1)).
//!
//! The chain is held in product-of-exponentials form: each joint's axis line at the URDF zero
//! posture as a screw `ξᵢ` in the root frame, and the tool frame `M` at zero, so that
//! `X(θ) = e^{ξ₁θ₁} ⋯ e^{ξ₆θ₆} M`. This needs no Denavit-Hartenberg frames: it is built from the
//! URDF's `origin xyz/rpy` and any unit axis (see [`urdf`]). Angles in radians, lengths in metres.

pub(crate) mod dh;
pub(crate) mod posture;
pub(crate) mod urdf;

use crate::kinematics::screw::Screw;
use nalgebra::{Isometry3, Matrix6, Point3, Vector3};
use serde::Serialize;

/// Number of physical joints the method handles.
pub const DOF: usize = 6;

/// Position and velocity limits of a joint, as the URDF gives them (rad, rad/s).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointLimits {
    /// Lower position limit (rad); `None` for a continuous joint.
    pub lower: Option<f64>,
    /// Upper position limit (rad); `None` for a continuous joint.
    pub upper: Option<f64>,
    /// Velocity limit (rad/s); `None` where the URDF gives none (0).
    pub velocity: Option<f64>,
}

/// One revolute joint of the chain.
#[derive(Clone, Debug)]
pub struct RevoluteJoint {
    /// The URDF joint name.
    pub name: String,
    /// The axis line at the zero posture, in the root frame (unit direction).
    pub axis_at_zero: Screw,
    /// Limits from the URDF.
    pub limits: JointLimits,
}

/// A joint of the URDF chain in order from the root, moving or fixed (for listings).
#[derive(Clone, Debug, Serialize)]
pub struct ChainJoint {
    /// URDF joint name.
    pub name: String,
    /// `revolute`, `continuous` or `fixed`.
    pub kind: String,
    /// Child link name.
    pub child: String,
    /// `origin xyz` as written in the URDF (m, in the parent link's frame).
    pub origin_xyz_m: [f64; 3],
    /// `origin rpy` as written in the URDF (rad).
    pub origin_rpy_rad: [f64; 3],
    /// `axis xyz` as written in the URDF (in the joint's frame), for a moving joint.
    pub axis_xyz: Option<[f64; 3]>,
}

/// A serial 6R robot with its tool contact point (TCP) on the joint-6 axis.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The URDF robot name.
    pub name: String,
    /// Root link of the chain.
    pub root_link: String,
    /// Tip link of the chain (the tool is measured from its origin).
    pub tip_link: String,
    /// The six moving joints, root to tip.
    pub joints: [RevoluteJoint; DOF],
    /// Every joint on the root-to-tip path, fixed ones included.
    pub chain: Vec<ChainJoint>,
    /// Tip link frame at the zero posture, in the root frame.
    pub tip_at_zero: Isometry3<f64>,
    /// Extra tool length beyond the tip link origin along the joint-6 axis (m), as given.
    pub tool_beyond_tip: f64,
    /// TCP frame at the zero posture: origin at the TCP, +z along the joint-6 axis out of the
    /// flange (the tool direction); x and y follow the tip link frame.
    pub tcp_at_zero: Isometry3<f64>,
}

impl Robot {
    /// The joint names, root to tip.
    pub fn joint_names(&self) -> [&str; DOF] {
        std::array::from_fn(|i| self.joints[i].name.as_str())
    }

    /// Joint-6 axis direction out of the flange at the zero posture (the tool direction).
    pub fn tool_direction_at_zero(&self) -> Vector3<f64> {
        self.tcp_at_zero.rotation * Vector3::z()
    }

    /// The displacements `e^{ξ₁θ₁}`, `e^{ξ₁θ₁}e^{ξ₂θ₂}`, … of the chain at posture `q` (rad):
    /// entry `i` carries link `i+1` (the one after joint `i+1`) from its zero pose.
    pub fn link_displacements(&self, q: &[f64; DOF]) -> [Isometry3<f64>; DOF] {
        let mut out = [Isometry3::identity(); DOF];
        let mut acc = Isometry3::identity();
        for i in 0..DOF {
            acc *= self.joints[i].axis_at_zero.exp_line(q[i]);
            out[i] = acc;
        }
        out
    }

    /// Forward kinematics: the TCP frame at posture `q` (rad), in the root frame.
    pub fn tcp_frame(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.link_displacements(q)[DOF - 1] * self.tcp_at_zero
    }

    /// Forward kinematics of the tip link frame at posture `q` (rad).
    pub fn tip_frame(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.link_displacements(q)[DOF - 1] * self.tip_at_zero
    }

    /// The joint screws `Tᵢ = (ωᵢ; rᵢ × ωᵢ)` at posture `q`, in the root frame (Appendix A).
    pub fn joint_screws(&self, q: &[f64; DOF]) -> [Screw; DOF] {
        self.screws_and_tcp(q).0
    }

    /// [`Robot::joint_screws`] and [`Robot::tcp_frame`] from one pass along the chain (the
    /// path follower needs both at every step).
    pub fn screws_and_tcp(&self, q: &[f64; DOF]) -> ([Screw; DOF], Isometry3<f64>) {
        let mut out = [Screw::ZERO; DOF];
        let mut acc = Isometry3::identity();
        for i in 0..DOF {
            out[i] = self.joints[i].axis_at_zero.transformed(&acc);
            acc *= self.joints[i].axis_at_zero.exp_line(q[i]);
        }
        (out, acc * self.tcp_at_zero)
    }

    /// The robot Jacobian with the joint screws as columns: the TCP link's twist is
    /// `J(q) · θ̇` (Eq. (A1) with `i = 7`), angular part first.
    pub fn jacobian(&self, q: &[f64; DOF]) -> Matrix6<f64> {
        let s = self.joint_screws(q);
        Matrix6::from_fn(|r, c| s[c].to_vector()[r])
    }

    /// The TCP position at posture `q` (m).
    pub fn tcp_point(&self, q: &[f64; DOF]) -> Point3<f64> {
        Point3::from(self.tcp_frame(q).translation.vector)
    }
}

#[cfg(test)]
mod tests {
    use crate::kinematics::robot::{urdf::LoadOptions, Robot};

    const TWO_JOINT_TAIL: &str = r#"<robot name="t">
      <link name="b"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
      <link name="l5"/><link name="l6"/><link name="tcp"/>
      <joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="2" effort="0"/></joint>
      <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
        <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/><axis xyz="0 1 0"/>
        <limit lower="-3" upper="3" velocity="2" effort="0"/></joint>
      <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
        <origin xyz="0 0 0.7" rpy="0.1 0.2 0.3"/><axis xyz="0 1 1"/></joint>
      <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
        <origin xyz="0.2 0 0.1"/><axis xyz="1 0 0"/>
        <limit lower="-3" upper="3" velocity="2" effort="0"/></joint>
      <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
        <origin xyz="0.5 0 0"/><axis xyz="0 -1 0"/>
        <limit lower="-3" upper="3" velocity="2" effort="0"/></joint>
      <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
        <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/>
        <limit lower="-3" upper="3" velocity="2" effort="0"/></joint>
      <joint name="t" type="fixed"><parent link="l6"/><child link="tcp"/>
        <origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/></joint>
    </robot>"#;

    #[test]
    fn jacobian_columns_give_the_tcp_twist() {
        // Finite differences of forward kinematics against the screw columns: the spatial twist
        // Ẋ X⁻¹ must equal Σ θ̇ᵢ Tᵢ (Eq. (A1)).
        let robot =
            Robot::load(&LoadOptions::text(TWO_JOINT_TAIL, "inline.urdf".as_ref())).unwrap();
        let q = [0.3, -0.4, 0.5, 1.1, -0.7, 0.2];
        let qd = [0.9, -0.3, 0.4, 1.5, 0.8, -1.2];
        let h = 1e-6;
        let step = |s: f64| -> [f64; 6] { std::array::from_fn(|i| q[i] + s * qd[i]) };
        let xp = robot.tcp_frame(&step(h));
        let xm = robot.tcp_frame(&step(-h));
        let x0 = robot.tcp_frame(&q);
        let dw = (xp.rotation * xm.rotation.inverse()).scaled_axis() / (2.0 * h);
        let dp = (xp.translation.vector - xm.translation.vector) / (2.0 * h);
        // velocity of the body point at the origin: ṗ − ω × p
        let v0 = dp - dw.cross(&x0.translation.vector);
        let twist = robot.jacobian(&q) * nalgebra::Vector6::from_column_slice(&qd);
        let fd = nalgebra::Vector6::new(dw.x, dw.y, dw.z, v0.x, v0.y, v0.z);
        assert!((twist - fd).amax() < 1e-7, "{twist} vs {fd}");
    }
}
