//! `inspect`'s listing of a robot (Section 2): its chain at the zero posture, the wrist class
//! and offset, the joint-5 angle of ω4 ∥ ω6, the tool, the reference posture and, for a
//! deflection, the virtual joints 7-9 of its loop.

use super::format::{fixed, short};
use crate::kinematics::closed_loop::TiltCentre;
use crate::kinematics::robot::posture::ArmMeasures;
use crate::kinematics::robot::Robot;
use crate::kinematics::wrist::{WristClass, WristGeometry};
use nalgebra::Isometry3;
use serde::Serialize;
use std::fmt::Write as _;

/// The reference posture (ω4 ∥ ω6) at which the loop is built, and how near the arm's own
/// singularities it is (DESIGN 13.5).
#[derive(Clone, Debug, Serialize)]
pub(crate) struct ReferenceReport {
    /// Whether it was given (`--posture`) rather than the default URDF zero.
    pub given: bool,
    /// The six joint angles (deg) by URDF joint name, joint 5 at ω4 ∥ ω6.
    pub joints_deg: Vec<(String, f64)>,
    /// The TCP there (m, root frame).
    pub tcp_m: [f64; 3],
    /// The tool direction there.
    pub tool_direction: [f64; 3],
    /// The measures of the arm's singularities.
    pub measures: ArmMeasures,
    /// One sentence per arm singularity near it.
    pub warnings: Vec<String>,
}

/// One joint of the chain at the zero posture, in the root frame.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct JointLine {
    /// URDF joint name.
    pub name: String,
    /// `revolute`, `continuous` or `fixed`.
    pub kind: String,
    /// Number among the six moving joints (1-6), if moving.
    pub number: Option<usize>,
    /// Child link.
    pub child: String,
    /// Axis direction (unit) for a moving joint.
    pub axis: Option<[f64; 3]>,
    /// A point of the joint's axis line at the zero posture, in the root frame (m): for a
    /// moving joint the point nearest the previous joint's; for a fixed joint its child's origin.
    pub position_m: [f64; 3],
    /// `origin xyz` as written in the URDF (m, parent link frame).
    pub origin_xyz_m: [f64; 3],
    /// `origin rpy` as written in the URDF (rad).
    pub origin_rpy_rad: [f64; 3],
    /// `axis xyz` as written in the URDF (joint frame).
    pub axis_xyz: Option<[f64; 3]>,
    /// Position limits (deg), where the URDF gives them.
    pub limits_deg: Option<[f64; 2]>,
    /// Velocity limit (rad/s), where the URDF gives one.
    pub velocity_limit_rad_s: Option<f64>,
}

/// A virtual joint of the 9-joint loop (Section 2) at the reference posture, in the root frame.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct VirtualJoint {
    /// 7, 8 or 9.
    pub number: usize,
    /// What it is.
    pub role: &'static str,
    /// A point on its axis line (m).
    pub point_m: [f64; 3],
    /// Its axis direction (unit).
    pub axis: [f64; 3],
}

/// The virtual joints 7-9 for one deflection.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct VirtualLoop {
    /// The tool deflection (deg).
    pub deflection_deg: f64,
    /// The construction.
    pub tilt: TiltCentre,
    /// Distance of the joint-9 pivot beyond the TCP (m).
    pub pivot_m: f64,
    /// Joints 7, 8 (through the TCP) and 9 (through the pivot), at the reference posture.
    pub joints: Vec<VirtualJoint>,
}

/// The result of `inspect`.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct InspectReport {
    /// The file read.
    pub file: String,
    /// The URDF robot name.
    pub robot: String,
    /// Root link.
    pub root_link: String,
    /// Tip link.
    pub tip_link: String,
    /// The chain, root to tip.
    pub chain: Vec<JointLine>,
    /// The wrist classification.
    pub wrist: WristGeometry,
    /// A sentence describing the class.
    pub wrist_description: String,
    /// Joint-5 angle at which ω4 ∥ ω6 (deg).
    pub theta5_parallel_deg: Option<f64>,
    /// Tool length from the wrist point on the joint-6 axis to the TCP (m).
    pub tool_length_m: f64,
    /// Tool length beyond the tip link origin, as given (m).
    pub tool_beyond_tip_m: f64,
    /// TCP position at the zero posture (m).
    pub tcp_at_zero_m: [f64; 3],
    /// Tool direction (joint-6 axis out of the flange) at the zero posture.
    pub tool_direction_at_zero: [f64; 3],
    /// The virtual joints 7-9 (with `--deflection`, where the wrist has a posture with
    /// ω4 ∥ ω6).
    pub virtual_loop: Option<VirtualLoop>,
    /// The reference posture and its warnings (where the wrist has a posture with ω4 ∥ ω6).
    pub reference_posture: Option<ReferenceReport>,
}

/// A vector as `[x, y, z]`, float noise rounded away ([`clean`]).
pub(crate) fn xyz(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [clean(v.x), clean(v.y), clean(v.z)]
}

/// Rounds away float noise below 1e-12 so listings read as the file does.
pub(crate) fn clean(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        0.0
    } else {
        x
    }
}

impl InspectReport {
    /// The listing of `robot` read from `file`, with its wrist classification; the virtual
    /// loop and the reference posture are filled in by the command.
    pub(crate) fn new(robot: &Robot, wrist: WristGeometry, file: String) -> Self {
        let mut chain = Vec::new();
        let mut frame = Isometry3::identity();
        let mut moving = 0;
        // positions: moving joints lie on their axis lines; fixed joints at their child's origin,
        // which at zero we know only for the tip; list the axis line points for moving joints.
        for cj in &robot.chain {
            let (number, axis, position) = if cj.kind == "fixed" {
                let p = if cj.child == robot.tip_link {
                    robot.tip_at_zero.translation.vector
                } else {
                    frame.translation.vector
                };
                (None, None, p)
            } else {
                let j = &robot.joints[moving];
                moving += 1;
                let line = j.axis_at_zero;
                // the point of the axis line nearest the previous joint position
                let prev = nalgebra::Point3::from(frame.translation.vector);
                let foot =
                    line.point_on_line() + line.w * (prev - line.point_on_line()).dot(&line.w);
                frame = Isometry3::translation(foot.x, foot.y, foot.z);
                (Some(moving), Some(xyz(&line.w)), foot.coords)
            };
            let limits = number.map(|n| &robot.joints[n - 1].limits);
            chain.push(JointLine {
                name: cj.name.clone(),
                kind: cj.kind.clone(),
                number,
                child: cj.child.clone(),
                axis,
                position_m: xyz(&position),
                origin_xyz_m: cj.origin_xyz_m,
                origin_rpy_rad: cj.origin_rpy_rad,
                axis_xyz: cj.axis_xyz,
                limits_deg: limits
                    .and_then(|l| Some([l.lower?.to_degrees(), l.upper?.to_degrees()])),
                velocity_limit_rad_s: limits.and_then(|l| l.velocity),
            });
        }
        InspectReport {
            file,
            robot: robot.name.clone(),
            root_link: robot.root_link.clone(),
            tip_link: robot.tip_link.clone(),
            chain,
            wrist_description: wrist.class.describe().to_string(),
            theta5_parallel_deg: wrist.theta5_parallel_rad.map(f64::to_degrees),
            tool_length_m: wrist.tool_length_m,
            tool_beyond_tip_m: robot.tool_beyond_tip,
            tcp_at_zero_m: xyz(&robot.tcp_at_zero.translation.vector),
            tool_direction_at_zero: xyz(&robot.tool_direction_at_zero()),
            wrist,
            virtual_loop: None,
            reference_posture: None,
        }
    }

    /// The report as JSON.
    pub(crate) fn json(&self) -> Result<String, super::format::ReportError> {
        super::json::to_json(self)
    }
}

/// The listing of `inspect` (its text output), one function per block of lines.
impl InspectReport {
    /// The report as an aligned text listing.
    pub(crate) fn text(&self) -> String {
        let mut s = String::new();
        self.chain_lines(&mut s);
        self.wrist_lines(&mut s);
        self.reference_lines(&mut s);
        self.virtual_lines(&mut s);
        s
    }

    /// The robot, its chain as the URDF gives it, and the axis lines of the moving joints.
    fn chain_lines(&self, s: &mut String) {
        let r = self;
        let _ = writeln!(s, "robot        {} ({})", r.robot, r.file);
        let _ = writeln!(s, "chain        {} -> {}", r.root_link, r.tip_link);
        let _ = writeln!(
            s,
            "  {:<3} {:<24} {:<11} {:<44} {:<22} {:<26}",
            "#",
            "joint",
            "type",
            "origin in the URDF: xyz (m) / rpy (rad)",
            "axis in the URDF",
            "limits (°), velocity (rad/s)"
        );
        for j in &r.chain {
            let num = j.number.map_or("-".to_string(), |n| n.to_string());
            let (o, q) = (j.origin_xyz_m, j.origin_rpy_rad);
            let origin = format!(
                "{} {} {} / {} {} {}",
                short(o[0]),
                short(o[1]),
                short(o[2]),
                short(q[0]),
                short(q[1]),
                short(q[2])
            );
            let axis = j.axis_xyz.map_or(String::new(), |a| {
                format!("{} {} {}", short(a[0]), short(a[1]), short(a[2]))
            });
            let limits = match (j.limits_deg, j.velocity_limit_rad_s) {
                (Some([lo, hi]), v) => format!(
                    "{} .. {}{}",
                    fixed(lo, 1),
                    fixed(hi, 1),
                    v.map_or(String::new(), |v| format!(", {}", fixed(v, 3)))
                ),
                (None, Some(v)) => format!("continuous, {}", fixed(v, 3)),
                (None, None) if j.number.is_some() => "continuous".into(),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "  {:<3} {:<24} {:<11} {:<44} {:<22} {:<26}",
                num, j.name, j.kind, origin, axis, limits
            );
        }
        let _ = writeln!(
            s,
            "axis lines at zero (root frame): a point (m) and the direction of each moving joint"
        );
        for j in r.chain.iter().filter(|j| j.number.is_some()) {
            let (p, a) = (j.position_m, j.axis.unwrap_or([0.0; 3]));
            let _ = writeln!(
                s,
                "  {} {:<24} ({:>8.4}, {:>8.4}, {:>8.4})  ({:>7.4}, {:>7.4}, {:>7.4})",
                j.number.unwrap_or(0),
                j.name,
                p[0],
                p[1],
                p[2],
                a[0],
                a[1],
                a[2]
            );
        }
    }

    /// The wrist class and offset, the axis gaps, ω4 ∥ ω6, the tool and the TCP at zero.
    fn wrist_lines(&self, s: &mut String) {
        let r = self;
        let w = &r.wrist;
        let _ = writeln!(s, "wrist        {}", r.wrist_description);
        match w.class {
            WristClass::Spherical => {}
            _ => {
                let _ = writeln!(
                    s,
                    "offset       {:.6} m ({:.6} m along the joint-5 axis, {:.6} m perpendicular)",
                    w.offset_m, w.offset_along_j5_m, w.offset_perpendicular_j5_m
                );
            }
        }
        let _ = writeln!(
            s,
            "axis gaps    joint 4-5: {:.6} m, joint 5-6: {:.6} m",
            w.distance_j4_j5_m, w.distance_j5_j6_m
        );
        match r.theta5_parallel_deg {
            Some(t) => {
                let _ = writeln!(s, "ω4 ∥ ω6      at joint 5 = {t:.6}° (joints 1-4, 6 at 0)");
            }
            None => {
                let _ = writeln!(s, "ω4 ∥ ω6      at no joint-5 angle");
            }
        }
        let _ = writeln!(
        s,
        "tool         {:.6} m from the wrist point on the joint-6 axis to the TCP ({:.6} m beyond \
         the tip link)",
        r.tool_length_m, r.tool_beyond_tip_m
    );
        let d = r.tool_direction_at_zero;
        let t = r.tcp_at_zero_m;
        let _ = writeln!(
            s,
            "TCP at zero  ({:.4}, {:.4}, {:.4}) m, tool direction ({:.4}, {:.4}, {:.4})",
            t[0], t[1], t[2], d[0], d[1], d[2]
        );
    }

    /// The reference posture (when given) and the arm's measures there, and its warnings.
    fn reference_lines(&self, s: &mut String) {
        let r = self;
        if let Some(p) = r.reference_posture.as_ref().filter(|p| p.given) {
            let angles: Vec<String> = p
                .joints_deg
                .iter()
                .map(|(n, a)| format!("{n}={}", fixed(*a, 4)))
                .collect();
            let _ = writeln!(
                s,
                "reference    {} (joint 5 at ω4 ∥ ω6; deg)",
                angles.join(" ")
            );
            let (t, d) = (p.tcp_m, p.tool_direction);
            let _ = writeln!(
                s,
                "TCP there    ({:.4}, {:.4}, {:.4}) m, tool direction ({:.4}, {:.4}, {:.4})",
                t[0], t[1], t[2], d[0], d[1], d[2]
            );
            let elbow = p
                .measures
                .elbow_deg
                .map_or("-".to_string(), |e| format!("{}°", fixed(e, 3)));
            let _ = writeln!(
            s,
            "arm          elbow angle {elbow} (180° stretched, 0° folded), joint-1 lever on the \
             wrist centre {:.4} m/rad",
            p.measures.shoulder_lever_m
        );
        }
        for w in r.reference_posture.iter().flat_map(|p| &p.warnings) {
            let _ = writeln!(s, "warning      {w}");
        }
    }

    /// The virtual joints 7-9 of the loop at a deflection.
    fn virtual_lines(&self, s: &mut String) {
        let r = self;
        if let Some(v) = &r.virtual_loop {
            let _ = writeln!(
            s,
            "virtual joints at the reference posture (ω4 ∥ ω6), deflection {}°, tilt about {}, \
             pivot {} m beyond the TCP:",
            fixed(v.deflection_deg, 4),
            match v.tilt {
                crate::kinematics::closed_loop::TiltCentre::Tcp => "the TCP",
                crate::kinematics::closed_loop::TiltCentre::Pivot => "the pivot",
            },
            fixed(v.pivot_m, 4)
        );
            for j in &v.joints {
                let (p, a) = (j.point_m, j.axis);
                let _ = writeln!(
                s,
                "  {} through ({:>8.4}, {:>8.4}, {:>8.4}) along ({:>7.4}, {:>7.4}, {:>7.4})  {}",
                j.number, p[0], p[1], p[2], a[0], a[1], a[2], j.role
            );
            }
        }
    }
}
