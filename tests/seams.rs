//! Seams in the cell's coordinates (DESIGN 15): an arc given in base-frame coordinates that is
//! the paper's construction reproduces the deflection case's trajectory; straight-line seams
//! near the singularity are planned and checked by forward kinematics of the robot model,
//! independently of the planner.

mod common;

use common::{repo_file, write_task};
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};
use wristcross::closed_loop::RobotModel;
use wristcross::commands::plan::{plan_case, CasePlan};
use wristcross::joints::J5;
use wristcross::task::parse_task;

const ROBOTS: [&str; 2] = ["urdf/ma1400.urdf", "urdf/m710ic50e.urdf"];

/// The paper's `tcp` construction at deflection `deg` written as an arc in the root frame, from
/// the robot's forward kinematics at its reference posture (DESIGN 3.1, 3.3): the TCP, the tool
/// direction ω6 and ω5 there, ω7 = ω6 × ω5; the tilt by δ about ω7 through the TCP; the pivot
/// `pivot` beyond the TCP along the tilted tool direction; the pivot axis along the tilted ω5,
/// negated for the seam's sense (θ9 grows in the right-hand sense about the seam's direction).
fn paper_arc(model: &RobotModel, deg: f64, pivot: f64) -> (Point3<f64>, Vector3<f64>) {
    let x = model.robot.tcp_frame(&model.reference);
    let w6 = x.rotation * Vector3::z();
    let w5 = model.robot.joint_screws(&model.reference)[J5].w;
    let w7 = Unit::new_normalize(w6.cross(&w5));
    let tilt = UnitQuaternion::from_axis_angle(&w7, deg.to_radians());
    let tcp = Point3::from(x.translation.vector);
    (tcp + tilt * w6 * pivot, -(tilt * w5))
}

fn plan_all(urdf: &str, cases: &str) -> Vec<(String, CasePlan)> {
    let dir = tempfile::tempdir().unwrap();
    let path = write_task(&dir, urdf, cases);
    let text = std::fs::read_to_string(&path).unwrap();
    let task = parse_task(&text, &path).unwrap();
    let model = RobotModel::load(&task.robot, task.tip.as_deref(), task.tool_length_m).unwrap();
    task.cases
        .iter()
        .map(|c| {
            let p =
                plan_case(&model, &task, c).unwrap_or_else(|e| panic!("{urdf} {}: {e}", c.name));
            (c.name.clone(), p)
        })
        .collect()
}

fn v3(v: &Vector3<f64>) -> String {
    format!("[{:.17e}, {:.17e}, {:.17e}]", v.x, v.y, v.z)
}

#[test]
fn the_paper_construction_as_an_arc_reproduces_the_deflection_case() {
    for urdf in ROBOTS {
        let model = RobotModel::load(&repo_file(urdf), None, 0.0).unwrap();
        let mut cases = String::from("cases:\n");
        for deg in [-8.0, -1.0, 0.5, 4.0] {
            let (p, a) = paper_arc(&model, deg, 0.3);
            cases += &format!(
                "  - {{name: d{deg}, deflection: {deg}}}\n  - name: a{deg}\n    seam: {{arc: \
                 {{pivot_point: {}, pivot_direction: {}}}}}\n",
                v3(&p.coords),
                v3(&a)
            );
        }
        let plans = plan_all(urdf, &cases);
        for pair in plans.chunks(2) {
            let ((dn, d), (an, a)) = (&pair[0], &pair[1]);
            assert_eq!(d.samples.len(), a.samples.len(), "{urdf} {dn} vs {an}");
            let mut worst = 0.0f64;
            for (x, y) in d.samples.iter().zip(&a.samples) {
                worst = worst.max((x.time_s - y.time_s).abs());
                for j in 0..9 {
                    worst = worst.max((x.q[j] - y.q[j]).abs());
                }
                for j in 0..6 {
                    worst = worst.max((x.joints_rad[j] - y.joints_rad[j]).abs());
                }
            }
            assert!(worst < 1e-9, "{urdf} {dn} vs {an}: {worst:e}");
            let eq = a.equivalent_deflection_rad.expect("equivalent deflection");
            let want = d.equivalent_deflection_rad.unwrap();
            assert!((eq - want).abs() < 1e-9, "{urdf} {an}: {eq} vs {want}");
            eprintln!(
                "{urdf} {dn}: {} samples, worst difference {worst:e}",
                d.samples.len()
            );
        }
    }
}
