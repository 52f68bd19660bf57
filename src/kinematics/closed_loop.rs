//! The 9-joint closed loop of Section 2: the robot (joints 1-6, joint 6 carrying the combined
//! angle θ6 = θ6W + θ6T), the virtual wrist about the TCP (joints 7, 8; Table 1 rows 7-8) and the
//! tool-motion joint 9, tilted by the tool deflection (Section 3.1; DESIGN 3.1-3.3).
//!
//! Construction, for any URDF (it reproduces Table 1 rows 7-8): at the reference posture
//! (ω4 ∥ ω6), joint 7 passes through the TCP along `ω7 = ω6 × ω5`, joint 8 through the TCP along
//! `ω6`, and joint 9 through the pivot `P = TCP + pivot·ω6` along `ω5` (ω6 out of the flange, ω5
//! the URDF's joint-5 axis as written). The virtual axes are carried by the link after the
//! combined joint 6, so they are fixed in the TCP frame.
//!
//! The loop is closed when the frame carried by the robot and joints 7, 8,
//! `W = X(θ1..θ6) · R7(θ7) · R8(θ8)`, equals the desired frame carried by joint 9,
//! `D(θ9) = D0 · e^{-θ9 ξ9}` (ξ9 the joint-9 line in `D0`'s frame). The minus sign is that of the
//! plain D-H loop `A1⋯A8·A9(θ9) = I`, which is also the sign the paper's tables report θ9 in
//! (DESIGN 3.4; the one conversion is [`crate::kinematics::joints::theta9_paper`]). Deflection `δ` (rad) tilts the desired motion:
//!
//! - [`TiltCentre::Tcp`] (DESIGN 3.3 `tcp`): `D0 = X_ref · R7(δ)`, a tilt about ω7 through the TCP.
//!   The loop closes at the reference posture with θ7 = δ, θ8 = θ9 = 0.
//! - [`TiltCentre::Pivot`] (DESIGN 3.3 `pivot`): the tilt about the line ∥ ω7 through the pivot; the
//!   desired TCP circle moves by `2·pivot·sin(δ/2)`, and a closed posture has to be solved for.
//!
//! All angles in radians, lengths in metres.

use crate::error::{LoopError, RobotError};
use crate::kinematics::joints::{J1, J2, J3, J4, J5, J6, J7, J8, J9, LOOP_JOINTS};
use crate::kinematics::robot::{urdf::LoadOptions, Robot, DOF};
use crate::kinematics::screw::Screw;
use crate::kinematics::wrist::{detect, Tolerance, WristGeometry};
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Default distance of the joint-9 pivot beyond the TCP (Table 1, row J8: d = 0.300 m).
pub const DEFAULT_PIVOT_M: f64 = 0.3;

/// An arc seam's circle starts in the direction from its pivot axis to the reference TCP
/// (DESIGN 15.1); where the TCP is nearer the axis than this (m) that direction is undefined and
/// any normal of the axis is taken. (Loading a task refuses a pivot axis within 1e-6 m of the
/// TCP, DESIGN 15.1.) The value is empirical.
const MIN_RADIAL_M: f64 = 1e-12;

/// `any_normal` crosses its vector with the x axis when the vector's |x| component is below
/// this (dimensionless, of a unit vector), else with the y axis, so that the two are never
/// near parallel; the value is empirical.
const ANY_NORMAL_SWITCH: f64 = 0.9;

/// A posture of the loop: θ1..θ5, the combined θ6, θ7, θ8, θ9 (rad, D-H loop sign), indexed by
/// [`crate::kinematics::joints`]' `J1` … `J9`.
pub type LoopPosture = [f64; LOOP_JOINTS];

/// Where the deflection tilt is centred (DESIGN 3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum TiltCentre {
    /// About ω7 through the TCP (the reading the project builds on).
    #[default]
    Tcp,
    /// About a line ∥ ω7 through the joint-9 pivot.
    Pivot,
}

/// The tool-motion set-up of one case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopSetup {
    /// Tool deflection δ (rad).
    pub deflection_rad: f64,
    /// Distance of the joint-9 pivot beyond the TCP along the tool axis (m).
    pub pivot_m: f64,
    /// The deflection construction.
    pub tilt: TiltCentre,
    /// A seam given in the cell's coordinates instead of the deflection construction
    /// (DESIGN 15); `None` for the paper's construction (deflection, pivot, tilt).
    pub seam: Option<Seam>,
}

/// A seam in the root frame of the robot (DESIGN 15): joint 9 is placed in the cell instead of
/// being constructed from a deflection. θ9 = 0 where the seam passes nearest the reference
/// posture's TCP; θ9 grows in the seam's own sense (the arc's right-hand rotation about its
/// pivot direction, the line's direction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seam {
    /// The tool axis swinging about a pivot axis, as the paper's joint 9 (revolute; θ9 in rad):
    /// the TCP on a circle about the pivot point in the plane normal to the axis, the tool
    /// pointing at the pivot point.
    Arc {
        /// The pivot: the circle's centre, on the pivot axis (m, root frame).
        pivot_point: Point3<f64>,
        /// The pivot axis direction (unit, root frame).
        pivot_direction: Vector3<f64>,
        /// Radius of the TCP's circle (m); `None`: the distance from the pivot point to the
        /// reference TCP in the circle's plane.
        radius_m: Option<f64>,
    },
    /// The TCP moving along a straight line with a constant tool direction (joint 9 prismatic;
    /// θ9 in m).
    Line {
        /// A point on the line (m, root frame).
        point: Point3<f64>,
        /// The line's direction (unit, root frame).
        direction: Vector3<f64>,
        /// The tool direction along the seam (unit, root frame); `None`: the reference
        /// posture's.
        tool_direction: Option<Vector3<f64>>,
    },
}

impl Seam {
    /// Whether joint 9 is prismatic (a line: θ9 and C9 are lengths, m and m/s).
    pub fn is_line(&self) -> bool {
        matches!(self, Seam::Line { .. })
    }

    /// The desired tool frame at θ9 = 0 and joint 9's screw in the root frame, for a robot whose
    /// TCP frame at the reference posture is `x_ref` (DESIGN 15.1). The joint-9 screw is that of
    /// the seam's sense negated, so that the loop's θ9 (`D(θ9) = D0·e^{-θ9 ξ9}`) grows along it.
    pub fn placement(&self, x_ref: &Isometry3<f64>) -> (Isometry3<f64>, Screw) {
        let tcp = Point3::from(x_ref.translation.vector);
        let w6 = x_ref.rotation * Vector3::z();
        match *self {
            Seam::Arc {
                pivot_point,
                pivot_direction,
                radius_m,
            } => {
                // the circle about the pivot point in the plane normal to the pivot axis; θ9 = 0
                // at its point nearest the reference TCP, the tool pointing at the pivot
                let a = pivot_direction.normalize();
                let radial = radial_from_axis(&pivot_point, &a, &tcp);
                let r = radius_m.unwrap_or_else(|| radial.norm());
                let out = radial
                    .try_normalize(MIN_RADIAL_M)
                    .unwrap_or_else(|| any_normal(&a));
                let tcp0 = pivot_point + out * r;
                let frame = aim(x_ref, &w6, &(-out), &tcp0);
                (frame, Screw::line(&pivot_point, &(-a)))
            }
            Seam::Line {
                point,
                direction,
                tool_direction,
            } => {
                let d = direction.normalize();
                let tcp0 = point + d * (tcp - point).dot(&d);
                let t = tool_direction.map_or(w6, |t| t.normalize());
                let frame = aim(x_ref, &w6, &t, &tcp0);
                (frame, Screw::prismatic(&(-d)))
            }
        }
    }
}

/// The part of `point − on_axis` normal to the axis direction `axis` (unit): from the axis line
/// to `point` in the plane through `point` normal to it (m). An arc seam's circle starts where
/// this points from its pivot axis to the reference TCP (DESIGN 15.1).
pub(crate) fn radial_from_axis(
    on_axis: &Point3<f64>,
    axis: &Vector3<f64>,
    point: &Point3<f64>,
) -> Vector3<f64> {
    let to_point = point - on_axis;
    to_point - axis * to_point.dot(axis)
}

/// `x_ref` turned by the least rotation that takes `from` (unit) onto `to` (unit) and moved to
/// `origin`: the tool frame with the new direction and the roll nearest the reference's.
fn aim(
    x_ref: &Isometry3<f64>,
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    origin: &Point3<f64>,
) -> Isometry3<f64> {
    let turn = UnitQuaternion::rotation_between(from, to).unwrap_or_else(|| {
        // opposite directions: half a turn about any normal
        UnitQuaternion::from_axis_angle(
            &Unit::new_normalize(any_normal(from)),
            std::f64::consts::PI,
        )
    });
    Isometry3::from_parts(Translation3::from(origin.coords), turn * x_ref.rotation)
}

/// A unit vector normal to `v`.
fn any_normal(v: &Vector3<f64>) -> Vector3<f64> {
    let t = if v.x.abs() < ANY_NORMAL_SWITCH {
        Vector3::x()
    } else {
        Vector3::y()
    };
    v.cross(&t).normalize()
}

/// The loop closure error (DESIGN 3.5): TCP position (m) and rotation (rad) between the frame
/// carried by joints 1-8 and the desired frame carried by joint 9.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClosureError {
    /// Distance between the two TCP positions (m).
    pub position_m: f64,
    /// Angle of the relative rotation (rad).
    pub angle_rad: f64,
}

/// A bound on the closure error, one number per kind of error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosureTolerance {
    /// Largest TCP position error (m).
    pub position_m: f64,
    /// Largest rotation error (rad).
    pub angle_rad: f64,
}

impl ClosureTolerance {
    /// The same number for metres and radians (the tolerances below are of that kind: the
    /// loop's lengths and angles are both of order 1).
    pub const fn both(value: f64) -> Self {
        ClosureTolerance {
            position_m: value,
            angle_rad: value,
        }
    }
}

/// The loop is closed to rounding: Newton's corrector stops, and a construction posture is
/// used as it is (1e-14 m and rad).
pub(crate) const CLOSED_TO_ROUNDING: ClosureTolerance = ClosureTolerance::both(1e-14);
/// The loop is closed well enough to accept Newton's last iterate when it has stalled short of
/// [`CLOSED_TO_ROUNDING`] (1e-12 m and rad).
pub(crate) const CLOSED_AFTER_NEWTON: ClosureTolerance = ClosureTolerance::both(1e-12);
/// The loop is closed well enough for the least-maximum point to be final (1e-13 m and rad).
pub(crate) const CLOSED_AT_LEAST_MAX: ClosureTolerance = ClosureTolerance::both(1e-13);
/// The largest closure error accepted after a path-following step before the step is halved
/// (1e-9 m and rad; DESIGN 6.2).
pub(crate) const CLOSED_AFTER_STEP: ClosureTolerance = ClosureTolerance::both(1e-9);

impl ClosureError {
    /// Whether both errors are strictly below `tol`.
    pub fn below(&self, tol: ClosureTolerance) -> bool {
        self.position_m < tol.position_m && self.angle_rad < tol.angle_rad
    }

    /// Whether both errors are at most `tol`.
    pub fn within(&self, tol: ClosureTolerance) -> bool {
        self.position_m <= tol.position_m && self.angle_rad <= tol.angle_rad
    }
}

/// The physical joint-6 angle from a loop posture: θ6W = θ6 + σ·θ8 under the conjugate
/// condition θ6T = −σ·θ8 (Section 2), σ the loop's [`ClosedLoop::roll_sign`]: joint 8 turns
/// about the tool direction, joint 6 about its URDF axis, which points along the tool (σ = +1,
/// the shipped models) or against it (σ = −1, e.g. the ROS-Industrial FANUC files).
pub(crate) fn physical_theta6(q: &LoopPosture, roll_sign: f64) -> f64 {
    q[J6] + roll_sign * q[J8]
}

/// The six physical joint angles of a loop posture (rad), joint 6 by [`physical_theta6`].
pub fn physical_joints(q: &LoopPosture, roll_sign: f64) -> [f64; DOF] {
    [
        q[J1],
        q[J2],
        q[J3],
        q[J4],
        q[J5],
        physical_theta6(q, roll_sign),
    ]
}

/// The 9-joint loop of one robot and one tool-motion set-up.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    /// The robot.
    pub robot: Robot,
    /// The reference posture (ω4 ∥ ω6) at which the virtual joints are constructed (rad).
    pub reference: [f64; DOF],
    /// The set-up.
    pub setup: LoopSetup,
    /// Joint-7 direction in the TCP frame.
    e7: Vector3<f64>,
    /// Joint-8 direction in the TCP frame at θ7 = 0.
    e8: Vector3<f64>,
    /// Joint-9 line in the frame of `desired0`.
    j9_local: Screw,
    /// Desired tool frame at θ9 = 0.
    desired0: Isometry3<f64>,
    /// Joint-9 line in the root frame (fixed).
    j9: Screw,
    /// +1 where the URDF's joint-6 axis points along the tool direction, −1 against it.
    roll_sign: f64,
}

fn rotation_about(axis: &Vector3<f64>, angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Unit::new_normalize(*axis), angle)
}

impl ClosedLoop {
    /// Appends joints 7, 8, 9 to `robot` at the reference posture of `wrist`.
    ///
    /// Fails with [`LoopError::NoParallelPosture`] when the wrist has no posture with ω4 ∥ ω6.
    pub fn new(robot: Robot, wrist: &WristGeometry, setup: LoopSetup) -> Result<Self, LoopError> {
        let reference = wrist
            .reference_posture()
            .ok_or(LoopError::NoParallelPosture { class: wrist.class })?;
        Ok(Self::at_reference(robot, reference, setup))
    }

    /// The loop of the robot of a URDF (as [`LoadOptions`] say) with `setup`:
    /// [`RobotModel::load`], then [`RobotModel::closed_loop`].
    pub fn from_urdf(urdf: &LoadOptions, setup: LoopSetup) -> Result<Self, LoopError> {
        Ok(RobotModel::load(urdf)?.closed_loop(setup))
    }

    /// Appends joints 7, 8, 9 with `reference` (rad) as the posture where ω4 ∥ ω6.
    pub fn at_reference(robot: Robot, reference: [f64; DOF], setup: LoopSetup) -> Self {
        let x_ref = robot.tcp_frame(&reference);
        let w5 = robot.joint_screws(&reference)[J5].w;
        let w6 = x_ref.rotation * Vector3::z();
        let w7 = w6.cross(&w5).normalize();
        let to_local = x_ref.rotation.inverse();
        let e7 = to_local * w7;
        let e8 = Vector3::z();
        // joint 9 at δ = 0, in the TCP frame: through (0, 0, pivot) along ω5
        let j9_ref = Screw::line(&Point3::new(0.0, 0.0, setup.pivot_m), &(to_local * w5));
        let (desired0, j9_local, j9) = match setup.seam {
            None => {
                let centre = match setup.tilt {
                    TiltCentre::Tcp => Point3::origin(),
                    TiltCentre::Pivot => Point3::new(0.0, 0.0, setup.pivot_m),
                };
                let tilt = Screw::line(&centre, &e7).exp_line(setup.deflection_rad);
                let desired0 = x_ref * tilt;
                // joint 9 is fixed in the frame after joint 8, which at θ9 = 0 is D0: it keeps
                // its undeflected place in that frame and is tilted with it in the root frame
                (desired0, j9_ref, j9_ref.transformed(&desired0))
            }
            Some(seam) => {
                let (desired0, j9) = seam.placement(&x_ref);
                (desired0, j9.transformed(&desired0.inverse()), j9)
            }
        };
        let roll_sign = if robot.joint_screws(&reference)[J6].w.dot(&w6) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        ClosedLoop {
            roll_sign,
            robot,
            reference,
            setup,
            e7,
            e8,
            j9_local,
            desired0,
            j9,
        }
    }

    /// The posture where the `tcp` construction closes exactly: the reference posture with
    /// θ7 = δ, θ8 = θ9 = 0 (Section 3.1). For `pivot` it is only a starting guess.
    ///
    /// For a seam (DESIGN 15.1), θ7 is the signed tilt about ω7 that brings the reference tool
    /// direction nearest the seam's at θ9 = 0: exact where the seam's tool direction lies in
    /// the plane normal to ω7 and its TCP is the reference TCP, a starting guess otherwise.
    pub fn construction_posture(&self) -> LoopPosture {
        let r = self.reference;
        let theta7 = match self.setup.seam {
            None => self.setup.deflection_rad,
            Some(_) => {
                let x_ref = self.robot.tcp_frame(&r);
                let w7 = x_ref.rotation * self.e7;
                let w6 = x_ref.rotation * Vector3::z();
                let d = self.desired0.rotation * Vector3::z();
                let d = d - w7 * d.dot(&w7);
                w6.cross(&d).dot(&w7).atan2(w6.dot(&d))
            }
        };
        [r[J1], r[J2], r[J3], r[J4], r[J5], r[J6], theta7, 0.0, 0.0]
    }

    /// +1 where the URDF's joint-6 axis points along the tool direction (joint 8, about the
    /// tool direction, then turns the flange as joint 6 does), −1 where it points against it:
    /// the physical θ6W = θ6 + σ·θ8 ([`physical_theta6`]).
    pub fn roll_sign(&self) -> f64 {
        self.roll_sign
    }

    /// The six physical joint angles of a loop posture of this loop (rad).
    pub fn physical_joints(&self, q: &LoopPosture) -> [f64; DOF] {
        physical_joints(q, self.roll_sign)
    }

    /// Whether joint 9 is prismatic (a line seam: θ9 in m, C9 in m/s; DESIGN 15).
    pub fn joint9_prismatic(&self) -> bool {
        self.j9.is_prismatic()
    }

    /// The joint-9 line in the root frame (fixed to ground).
    pub fn joint9_line(&self) -> Screw {
        self.j9
    }

    /// Joint-7 and joint-8 directions in the TCP frame (joint 8 at θ7 = 0).
    pub fn virtual_axes_local(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.e7, self.e8)
    }

    /// The rotation of the virtual wrist, `R7(θ7)·R8(θ8)`, in the TCP frame (about the TCP).
    pub fn virtual_wrist(&self, theta7: f64, theta8: f64) -> Isometry3<f64> {
        let r7 = rotation_about(&self.e7, theta7);
        let r8 = rotation_about(&self.e8, theta8);
        Isometry3::from_parts(Translation3::identity(), r7 * r8)
    }

    /// The frame carried by joints 1-8 (robot with the combined θ6, then joints 7, 8).
    pub fn chain_frame(&self, q: &LoopPosture) -> Isometry3<f64> {
        self.robot.tcp_frame(&robot_part(q)) * self.virtual_wrist(q[J7], q[J8])
    }

    /// The desired tool frame carried by joint 9 at `theta9` (rad, loop sign).
    pub fn desired_frame(&self, theta9: f64) -> Isometry3<f64> {
        self.desired0 * self.j9_local.exp(-theta9)
    }

    /// The desired TCP position at `theta9` (rad, loop sign), m.
    pub fn desired_tcp(&self, theta9: f64) -> Point3<f64> {
        Point3::from(self.desired_frame(theta9).translation.vector)
    }

    /// The TCP's travel per unit of θ9 (m per rad of a revolute joint 9, m per m of a prismatic
    /// one) at `theta9` (rad, loop sign): |dTCP/dθ9| = |v + ω × p| of joint 9's screw
    /// ξ9 = (ω, v) in the root frame ([`ClosedLoop::joint9_line`]) at the desired TCP `p`
    /// ([`ClosedLoop::desired_tcp`]). The desired frame is carried by joint 9
    /// (`D(θ9) = e^{-θ9 ξ9} D0` in the root frame), so its TCP moves at `−(v + ω × p)` per unit
    /// θ9: constant along an arc about joint 9 (the distance of the TCP from the axis) and
    /// along a line (ω = 0). The time base of a TCP speed follows: C9 = speed / travel
    /// (DESIGN 14.1).
    pub fn tcp_travel_per_theta9(&self, theta9: f64) -> f64 {
        self.joint9_line()
            .point_velocity(&self.desired_tcp(theta9))
            .norm()
    }

    /// The displacement from the chain frame to the desired frame, `W⁻¹ D` (identity when
    /// closed).
    pub fn residual(&self, q: &LoopPosture) -> Isometry3<f64> {
        self.chain_frame(q).inverse() * self.desired_frame(q[J9])
    }

    /// The loop closure error at `q`.
    pub fn closure_error(&self, q: &LoopPosture) -> ClosureError {
        self.closure_error_of(&self.chain_frame(q), q[J9])
    }

    /// [`ClosedLoop::closure_error`] of the chain frame `w` against the desired frame at
    /// `theta9` (rad, loop sign).
    pub fn closure_error_of(&self, w: &Isometry3<f64>, theta9: f64) -> ClosureError {
        let r = w.inverse() * self.desired_frame(theta9);
        ClosureError {
            position_m: r.translation.vector.norm(),
            angle_rad: r.rotation.angle(),
        }
    }

    /// The nine joint screws of the loop at `q`, in the root frame (Appendix A): joints 1-6 from
    /// the robot (joint 6 the combined axis), joints 7 and 8 through the TCP, joint 9 the fixed
    /// tool-motion line. When the loop is closed, `Σ Cⱼ Tⱼ = 0` for feasible rates (Eq. (A4)).
    pub fn joint_screws(&self, q: &LoopPosture) -> [Screw; LOOP_JOINTS] {
        let (s, x) = self.robot.screws_and_tcp(&robot_part(q));
        self.screws_from(&s, &x, q)
    }

    /// The loop's joint screws ([`ClosedLoop::joint_screws`]), joint 6p and the chain frame
    /// ([`ClosedLoop::chain_frame`]) at `q`, from one pass of forward kinematics: what every
    /// step of the path follower starts from.
    ///
    /// Joint 6p of Section 3.2: axis `ω7 × ω6` through the TCP, fixed in the tool link. It
    /// substitutes for joint 6 in the virtual displacement where θ7 is small and the virtual
    /// wrist (joints 6, 7, 8) is near its own singularity.
    pub fn geometry(&self, q: &LoopPosture) -> LoopGeometry {
        let (s, x) = self.robot.screws_and_tcp(&robot_part(q));
        let w7 = x.rotation * self.e7;
        let w6 = x.rotation * self.e8;
        let tcp = Point3::from(x.translation.vector);
        LoopGeometry {
            screws: self.screws_from(&s, &x, q),
            screw_6p: Screw::line(&tcp, &w7.cross(&w6)),
            chain_frame: x * self.virtual_wrist(q[J7], q[J8]),
        }
    }

    fn screws_from(
        &self,
        s: &[Screw; DOF],
        x: &Isometry3<f64>,
        q: &LoopPosture,
    ) -> [Screw; LOOP_JOINTS] {
        let tcp = Point3::from(x.translation.vector);
        let w7 = x.rotation * self.e7;
        let w8 = x.rotation * (rotation_about(&self.e7, q[J7]) * self.e8);
        [
            s[J1],
            s[J2],
            s[J3],
            s[J4],
            s[J5],
            s[J6],
            Screw::line(&tcp, &w7),
            Screw::line(&tcp, &w8),
            self.j9,
        ]
    }
}

/// The loop at one posture ([`ClosedLoop::geometry`]).
#[derive(Clone, Copy, Debug)]
pub struct LoopGeometry {
    /// The nine joint screws (root frame).
    pub screws: [Screw; LOOP_JOINTS],
    /// Joint 6p's screw (Section 3.2).
    pub screw_6p: Screw,
    /// The frame carried by joints 1-8.
    pub chain_frame: Isometry3<f64>,
}

/// Joints 1-6 of a loop posture (θ6 combined).
pub(crate) fn robot_part(q: &LoopPosture) -> [f64; DOF] {
    [q[J1], q[J2], q[J3], q[J4], q[J5], q[J6]]
}

/// A robot read from a URDF with its wrist classified and its reference posture (ω4 ∥ ω6)
/// found: what every loop of that robot is built from, loaded once per task.
#[derive(Clone, Debug)]
pub struct RobotModel {
    /// The robot chain and tool.
    pub robot: Robot,
    /// Its wrist (Section 2; DESIGN 2.4).
    pub wrist: WristGeometry,
    /// The reference posture, where ω4 ∥ ω6 (rad).
    pub reference: [f64; DOF],
}

impl RobotModel {
    /// Reads the robot of a URDF ([`Robot::load`]: the file or text, root and tip links, tool
    /// length of `urdf`) and classifies its wrist with the default tolerances. Refuses a wrist
    /// with no posture where ω4 ∥ ω6, which the method needs (Section 3.1).
    pub fn load(urdf: &LoadOptions) -> Result<Self, LoopError> {
        let robot = Robot::load(urdf).map_err(LoopError::from)?;
        let wrist = detect(&robot, Tolerance::default());
        let Some(reference) = wrist.reference_posture() else {
            return Err(LoopError::NoParallelPostureIn {
                urdf: urdf.path().to_path_buf(),
                class: wrist.class,
            });
        };
        Ok(RobotModel {
            robot,
            wrist,
            reference,
        })
    }

    /// A robot already loaded (e.g. from text), its wrist classified with the default
    /// tolerances; refused as [`RobotModel::load`] does.
    pub fn from_robot(robot: Robot) -> Result<Self, LoopError> {
        let wrist = detect(&robot, Tolerance::default());
        let Some(reference) = wrist.reference_posture() else {
            return Err(LoopError::NoParallelPosture { class: wrist.class });
        };
        Ok(RobotModel {
            robot,
            wrist,
            reference,
        })
    }

    /// The 9-joint loop of this robot with `setup`.
    pub fn closed_loop(&self, setup: LoopSetup) -> ClosedLoop {
        ClosedLoop::at_reference(self.robot.clone(), self.reference, setup)
    }

    /// The loop with `setup` built at `reference` (rad, ω4 ∥ ω6; DESIGN 13), or at the model's
    /// own reference posture where `None`.
    pub fn loop_at(&self, reference: Option<&[f64; DOF]>, setup: LoopSetup) -> ClosedLoop {
        ClosedLoop::at_reference(
            self.robot.clone(),
            *reference.unwrap_or(&self.reference),
            setup,
        )
    }
}

impl From<RobotError> for LoopError {
    fn from(e: RobotError) -> Self {
        LoopError::Robot(Box::new(e))
    }
}
