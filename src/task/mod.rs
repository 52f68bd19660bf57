//! The task file (DESIGN 8): one robot and a batch of cases, read by `analyze` now and `plan`
//! later.
//!
//! A task is a YAML mapping (every level refuses unknown keys). Lengths are in metres; angles are
//! in degrees in the file and in radians in the validated [`Task`], whose field names carry the
//! unit (`window_rad`, `pivot_m`, `sample_period_s`). Relative paths are resolved
//! against the task file's directory, not the working directory.
//!
//! ```yaml
//! robot: ../urdf/ma1400.urdf   # required
//! tip: tcp                     # optional tip link (default: chosen as `inspect` does)
//! tool_length: 0.0             # m beyond the tip link along the joint-6 axis, ≥ 0, default 0
//! tilt_about: tcp              # tcp | pivot, default tcp (DESIGN 3.3)
//! pivot: 0.3                   # m, 0 < p ≤ 100, default 0.3 (Table 1, row J8)
//! traversal_rate: 1.0          # C9 (rad/s), 0 < C9 ≤ 100, default 1
//! rate_limit: 48               # |C4/C9| limit, 0 < r ≤ 1e4, default 48 (Section 4)
//! acceleration_limit: 5000     # joint-4 acceleration (rad/s²) at C9 = 1 rad/s, > 0, default 5000
//! order: 10                    # series order, integer 4..=24, default 10 (Appendix A)
//! window: 30                   # half-width of the θ9 window (deg), 0 < w ≤ 90, default 30
//! output: out                  # output directory in the task's folder, default "out" (DESIGN 10)
//! sample_period: 0.001         # s, > 0, default 0.001 (trajectory CSV of `plan`)
//! reference: ../tests/data/table2_ma1400.csv   # optional: the paper's rows to compare with
//! speed: 0.25                 # TCP speed, m/s, 0 < v ≤ 10, instead of traversal_rate (DESIGN 14.1)
//! export: json                 # json | yaml: plan also writes ROS 2 JointTrajectory files
//! controller:                  # by URDF joint name: controller = sign · URDF + offset (deg)
//!   joint_4_r: {sign: -1, offset: 90}
//! root: base_link              # optional: the link the chain starts at (DESIGN 13.4)
//! posture:                     # optional reference posture (DESIGN 13); also per case
//!   joints: {joint_2_l: -10}   # deg by URDF joint name, others 0; or `tcp: [x, y, z]` (m)
//!                              # with `direction: [x, y, z]` and an optional seed `near:`
//! cases:                       # either `cases` ...
//!   - deflection: -8           # deg, |δ| < 90, required
//!     name: t2_r01             # optional, default "defl_-8"; [A-Za-z0-9_.+-], unique
//!     rate_limit: 6            # optional per-case override
//!     acceleration_limit: 50   # optional per-case override
//!     posture: {joints: {joint_3_u: 5}}   # optional per-case reference posture
//! # sweep: {from: -16, to: 16, step: 0.5}   # ... or `sweep`, exactly one of the two
//! ```
//!
//! Every refusal is a [`TaskError`] naming the file, the field (`cases[3].deflection`,
//! `sweep.step`, ...) and what is wrong. YAML syntax, type and unknown-key errors carry the
//! line and column (`file:line:column: ...`); so do value errors, located by a second pass over
//! the YAML events. Files over 4 MiB or nested more than 64 levels are refused before parsing
//! ([`crate::io::bounded`]).

//!
//! By concern: `schema.rs` is the file as written (serde types), `validate/` the checks and
//! the defaults, `locate.rs` everything that depends on serde_yaml (parsing, and the position
//! locator that reads serde_yaml's error text), `error.rs` the refusals.

use crate::io::bounded::{read_limited, yaml_depth, ReadError, MAX_TASK_BYTES, MAX_YAML_DEPTH};
use crate::kinematics::closed_loop::TiltCentre;
use crate::named::named_enum;
use std::path::{Path, PathBuf};

mod confine;
mod error;
mod export;
pub(crate) mod files;
mod locate;
mod posture;
mod schema;
mod validate;

pub(crate) use error::place;
pub use error::{OutputEscape, Position, TaskError};
pub use export::{ExportFormat, JointMap};
pub use posture::{resolve_postures, PostureWarning};
pub use validate::default_case_name;

/// Default tool length beyond the tip link (m).
pub const DEFAULT_TOOL_LENGTH_M: f64 = 0.0;
/// Default tool traversal rate C9 (rad/s).
pub const DEFAULT_TRAVERSAL_RATE: f64 = 1.0;
/// Largest `traversal_rate` C9 (rad/s; DESIGN 8): a hundred times the paper's normalised
/// 1 rad/s, 30 m/s of TCP at the default 0.3 m pivot, and some ten times the fastest wrist
/// joint of an industrial robot; on a line seam, where it is the TCP's speed (m/s),
/// [`MAX_SPEED_M_S`] applies.
pub const MAX_TRAVERSAL_RATE: f64 = 100.0;
/// Largest TCP `speed` (m/s; DESIGN 8): the fastest industrial robots, delta pickers, are
/// rated at about 10 m/s; the arms this tool plans for weld, seal, paint and grind at
/// 0.005 to 1 m/s.
pub const MAX_SPEED_M_S: f64 = 10.0;
/// Largest `rate_limit` |C4/C9| (DESIGN 8): the bound `trace --ratio` takes, a thousand times
/// the paper's highest limit (48) and more than any wrist turns.
pub const MAX_RATE_LIMIT: f64 = 1e4;
/// Largest |coordinate| of a point of the task (`pivot_point`, a line's `start` and `end`,
/// `posture.tcp`), and largest `radius` and `pivot` (m; DESIGN 8): the bound on where a URDF's
/// axes and TCP may lie, ten times the reach of the largest industrial arms.
pub const MAX_POINT_M: f64 = crate::kinematics::robot::urdf::MAX_REACH_M;
/// Default limit of |C4/C9| (Section 4 of the paper).
pub const DEFAULT_RATE_LIMIT: f64 = 48.0;
/// Default joint-4 acceleration limit at C9 = 1 rad/s (rad/s², Section 4 of the paper).
pub const DEFAULT_ACCELERATION_LIMIT: f64 = 5000.0;
/// Default order, highest order accepted: those of the series engine (one source).
pub use crate::engine::series::{DEFAULT_ORDER, MAX_ORDER};
/// Lowest series order accepted: path following's ([`crate::engine::follow::MIN_FOLLOW_ORDER`]).
pub const MIN_ORDER: usize = crate::engine::follow::MIN_FOLLOW_ORDER;
/// Default half-width of the θ9 window analysed around the singularity (deg).
pub const DEFAULT_WINDOW_DEG: f64 = 30.0;
/// Largest window half-width accepted (deg).
pub const MAX_WINDOW_DEG: f64 = 90.0;
/// Default output directory, relative to the task file.
pub const DEFAULT_OUTPUT: &str = "out";
/// Default sample period of the trajectory CSV (s).
pub const DEFAULT_SAMPLE_PERIOD_S: f64 = 0.001;
/// Bound on |deflection| (deg, exclusive).
pub const MAX_DEFLECTION_DEG: f64 = 90.0;
/// Largest |from|, |to| of an arc seam (deg).
pub const MAX_SEAM_ANGLE_DEG: f64 = 180.0;
/// Most cases a sweep may generate.
pub const MAX_SWEEP_CASES: usize = 100_000;
/// Smallest |sweep.step| (deg): derived case names carry the deflection to 9 decimals.
pub const MIN_SWEEP_STEP_DEG: f64 = 1e-6;
/// Longest case name accepted (bytes).
pub const MAX_NAME_LEN: usize = 200;

/// A validated task: every default filled in, every path resolved, angles in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The task file, as given.
    pub file: PathBuf,
    /// The robot URDF (`robot`, required), resolved against the task file's directory; it exists.
    pub robot: PathBuf,
    /// The tip link (`tip`); `None` (the default) lets the URDF loader choose, as `inspect` does.
    pub tip: Option<String>,
    /// Where the task gives `tip` (its value's line and column), so that a tip the URDF refuses
    /// is reported at the task's line too ([`TaskError::Tip`]).
    pub tip_at: Option<Position>,
    /// Tool length beyond the tip link along the joint-6 axis (`tool_length`, m, ≥ 0, default 0).
    pub tool_length_m: f64,
    /// Where the deflection tilt is centred (`tilt_about: tcp | pivot`, default `tcp`).
    pub tilt: TiltCentre,
    /// Distance of the joint-9 pivot beyond the TCP (`pivot`, m, > 0, default 0.3).
    pub pivot_m: f64,
    /// Tool traversal rate C9 (`traversal_rate`, rad/s, 0 < C9 ≤ [`MAX_TRAVERSAL_RATE`],
    /// default 1).
    pub traversal_rate_rad_s: f64,
    /// Default limit of |C4/C9| for the cases (`rate_limit`, dimensionless, > 0, default 48).
    pub rate_limit: f64,
    /// Default joint-4 acceleration limit at C9 = 1 rad/s (`acceleration_limit`, rad/s², > 0,
    /// default 5000).
    pub acceleration_limit_rad_s2: f64,
    /// Series order (`order`, 4..=24, default 10).
    pub order: usize,
    /// Half-width of the θ9 window analysed around the singularity (`window`, given in degrees,
    /// 0 < w ≤ 90, default 30; stored in rad).
    pub window_rad: f64,
    /// Output directory (`output`, default `out`), resolved against the task file's directory.
    pub output: PathBuf,
    /// `output` as the task writes it, for the policy on where a task may write
    /// ([`Task::confine_output`], DESIGN 10).
    pub output_field: OutputField,
    /// Sample period of the trajectory CSV (`sample_period`, s, > 0, default 0.001).
    pub sample_period_s: f64,
    /// The paper's table to compare with (`reference`, optional, default none): a CSV with the
    /// columns of `tests/data/table2_ma1400.csv`, resolved against the task file's directory;
    /// it exists.
    pub reference: Option<PathBuf>,
    /// The cases, from `cases` or generated by `sweep`, in file order; never empty.
    pub cases: Vec<Case>,
    // speed, export and controller conventions (DESIGN 14)
    /// TCP speed along the path (`speed`, m/s, 0 < v ≤ [`MAX_SPEED_M_S`]; optional, exclusive
    /// with `traversal_rate`): when given, each case's traversal rate is C9 = speed / the TCP's travel per radian of θ9
    /// ([`crate::kinematics::closed_loop::ClosedLoop::tcp_travel_per_theta9`]) and `traversal_rate_rad_s`
    /// is not used.
    pub speed_m_s: Option<f64>,
    /// The trajectory export of `plan` (`export: json | yaml`, optional; `plan --export`
    /// overrides it): a ROS 2 `trajectory_msgs/JointTrajectory` per case (DESIGN 14.3).
    pub export: Option<ExportFormat>,
    /// Where the task gives `export`, for the warning that `plan --summary-only` writes no
    /// export.
    pub export_at: Option<Position>,
    /// Controller conventions (`controller`, by URDF joint name): controller angle =
    /// sign · URDF angle + offset, for the export only (DESIGN 14.4). File order; the names are
    /// checked against the URDF by [`Task::joint_map`].
    pub controller: Vec<ControllerJoint>,
    // reference posture and root link (DESIGN 13)
    /// The link the chain starts at (`root`, DESIGN 13.4); `None`: the URDF tree's root.
    pub root: Option<String>,
    /// Where the task gives `root`, for a root the URDF refuses ([`TaskError::Root`]).
    pub root_at: Option<Position>,
    /// The task's reference posture (`posture`, DESIGN 13); `None`: the URDF zero with joint 5
    /// at ω4 ∥ ω6. Each case carries the one that applies to it ([`Case::posture`]).
    pub posture: Option<PostureSpec>,
}

/// The task's `output` as written, before it is resolved ([`Task::output`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputField {
    /// The value as written; [`DEFAULT_OUTPUT`] when the task gives none.
    pub written: PathBuf,
    /// Where the value is in the file; `None` when the task gives none.
    pub at: Option<Position>,
}

/// One entry of `controller`: how a controller's angle of one joint relates to the URDF's.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerJoint {
    /// The URDF joint name (the key).
    pub name: String,
    /// +1 or −1 (`sign`, default +1).
    pub sign: f64,
    /// The controller's angle at the URDF's zero (`offset`, given in degrees, default 0;
    /// stored in rad).
    pub offset_rad: f64,
    /// Where the entry's key is in the file.
    pub at: Option<Position>,
}

impl Task {
    /// The controller conventions as a map over the robot's six joints (`joint_names`, the
    /// URDF's, in chain order); a `controller` entry naming a joint not among them is refused
    /// at its line. Joints the task does not name keep sign +1 and offset 0.
    pub fn joint_map(
        &self,
        joint_names: &[&str; crate::kinematics::robot::DOF],
    ) -> Result<JointMap, TaskError> {
        let mut m = JointMap::identity();
        for c in &self.controller {
            let Some(j) = joint_names.iter().position(|n| *n == c.name) else {
                return Err(TaskError::BadController {
                    path: self.file.clone(),
                    at: c.at,
                    field: format!("controller.{}", c.name),
                    reason: format!(
                        "the robot has no moving joint '{}' in its chain; its joints are {}",
                        c.name,
                        joint_names.join(", ")
                    ),
                });
            };
            m.sign[j] = c.sign;
            m.offset_rad[j] = c.offset_rad;
        }
        m.given = !self.controller.is_empty();
        Ok(m)
    }
}

/// A reference posture as the task writes it (DESIGN 13), resolved against the robot once it
/// is loaded ([`resolve_postures`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PostureSpec {
    /// The field: `posture` or `cases[3].posture`.
    pub field: String,
    /// Where it is in the file.
    pub at: Option<Position>,
    /// What it gives.
    pub kind: PostureKind,
}

/// The two ways of giving a reference posture.
#[derive(Clone, Debug, PartialEq)]
pub enum PostureKind {
    /// `joints:` angles by URDF joint name; joints not named are at 0.
    Joints(Vec<JointAngle>),
    /// `tcp:` and `direction:`, solved by inverse kinematics from the seed `near:` (the URDF
    /// zero where empty).
    Tcp {
        /// TCP position in the root link's frame (m).
        position_m: [f64; 3],
        /// Tool direction (unit, normalised from what is written).
        direction: [f64; 3],
        /// The seed posture's angles by name.
        near: Vec<JointAngle>,
    },
}

/// One joint angle of a posture.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAngle {
    /// The joint's name as written (a URDF joint name, or `j1` … `j6`).
    pub name: String,
    /// The angle (given in degrees; rad).
    pub angle_rad: f64,
    /// The field, e.g. `posture.joints.elbow_joint`.
    pub field: String,
    /// Where it is in the file.
    pub at: Option<Position>,
}

/// One case of a task, with the task-level limits already overridden where the case gives its own.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Unique (ignoring case) name, usable as a file name: `[A-Za-z0-9_.+-]`. Default
    /// `defl_<deflection in degrees>`, e.g. `defl_-8`, `defl_0.49`; `seam_<n>` for the n-th
    /// case (from 1) when it is a seam.
    pub name: String,
    /// Tool deflection δ (given in degrees, |δ| < 90; stored in rad); 0 for a seam.
    pub deflection_rad: f64,
    /// The seam in the cell's coordinates (`seam: {arc: ...}` or `{line: ...}`), instead of
    /// the deflection (DESIGN 15).
    pub seam: Option<CaseSeam>,
    /// Limit of |C4/C9| (dimensionless, > 0): the case's `rate_limit` or the task's.
    pub rate_limit: f64,
    /// Joint-4 acceleration limit at C9 = 1 rad/s (rad/s², > 0): the case's
    /// `acceleration_limit` or the task's.
    pub acceleration_limit_rad_s2: f64,
    /// The reference posture that applies (DESIGN 13): the case's `posture` or the task's.
    pub posture: Option<PostureSpec>,
    /// That posture resolved against the robot, joint 5 at ω4 ∥ ω6 (rad): filled in by
    /// [`resolve_postures`]; `None` until then and without a posture (the robot model's
    /// default reference).
    pub reference_rad: Option<[f64; crate::kinematics::robot::DOF]>,
}

named_enum! {
    /// What a case gives its tool path as (DESIGN 15).
    pub enum SeamKind {
        /// A tool deflection: the paper's construction (Section 3.1, Fig. 3).
        Deflection => "deflection",
        /// An arc in the cell's coordinates: joint 9 revolute about the seam's pivot axis.
        Arc => "arc",
        /// A straight line in the cell's coordinates: joint 9 prismatic along it.
        Line => "line",
    }
}

impl Case {
    /// What the case gives its tool path as.
    pub fn kind(&self) -> SeamKind {
        match self.seam.map(|s| s.seam) {
            None => SeamKind::Deflection,
            Some(crate::kinematics::closed_loop::Seam::Arc { .. }) => SeamKind::Arc,
            Some(crate::kinematics::closed_loop::Seam::Line { .. }) => SeamKind::Line,
        }
    }
}

/// A seam case's seam and the part of it to cover (DESIGN 15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseSeam {
    /// The seam, in the robot's root frame.
    pub seam: crate::kinematics::closed_loop::Seam,
    /// The part of the seam the trajectory covers.
    pub span: SeamSpan,
    /// Where the seam's `pivot_point` (arc) or `start` (line) is in the task file, for the
    /// checks made once the reference posture is known.
    pub at: Option<Position>,
}

/// Which part of a seam the trajectory covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SeamSpan {
    /// θ9ref ± the task's window (an arc without `from`/`to`).
    Window,
    /// An arc from `from` to `to` (rad about the pivot direction, from the point nearest the
    /// reference TCP; from < to).
    Angles {
        /// Start (rad).
        from_rad: f64,
        /// End (rad).
        to_rad: f64,
    },
    /// A line from its start point to its end point (the seam's [`crate::kinematics::closed_loop::Seam::Line`]
    /// point is the start).
    Points {
        /// The end point (m, root frame).
        end: [f64; 3],
    },
}

/// Reads and validates a task file. A file larger than [`MAX_TASK_BYTES`] is refused without
/// being read further.
pub fn load_task(path: &Path) -> Result<Task, TaskError> {
    let text = read_limited(path, MAX_TASK_BYTES).map_err(|e| match e {
        ReadError::Io(source) => TaskError::Io {
            path: path.to_path_buf(),
            source,
        },
        ReadError::TooLarge { bytes } => TaskError::TooLarge {
            path: path.to_path_buf(),
            bytes,
            limit: MAX_TASK_BYTES,
        },
    })?;
    parse_task(&text, path)
}

/// Validates the text of a task file. `path` names the file in messages, and relative paths in
/// the task are resolved against its directory; the robot file must exist there.
///
/// Before the YAML parser sees the text, its size is checked against [`MAX_TASK_BYTES`] and its
/// nesting against [`MAX_YAML_DEPTH`] ([`yaml_depth`], linear time), since the parser takes time
/// quadratic in the depth of nested flow collections.
pub fn parse_task(text: &str, path: &Path) -> Result<Task, TaskError> {
    // a byte-order mark, as some Windows editors write one, is not content
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.len() as u64 > MAX_TASK_BYTES {
        return Err(TaskError::TooLarge {
            path: path.to_path_buf(),
            bytes: Some(text.len() as u64),
            limit: MAX_TASK_BYTES,
        });
    }
    if let Err(deep) = yaml_depth(text, MAX_YAML_DEPTH) {
        return Err(TaskError::TooDeep {
            path: path.to_path_buf(),
            at: Some(Position::new(deep.line, deep.column)),
            depth: deep.depth,
            limit: MAX_YAML_DEPTH,
        });
    }
    let raw = locate::parse_yaml(text, path)?;
    validate::task(raw, text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROBOT: &str = "robot: ../urdf/ma1400.urdf\n";

    fn repo() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    /// A task file notionally at `tasks/test.yaml` of the repository, so that
    /// `../urdf/ma1400.urdf` exists.
    fn task_path() -> PathBuf {
        repo().join("tasks").join("test.yaml")
    }

    fn parse(text: &str) -> Result<Task, TaskError> {
        parse_task(text, &task_path())
    }

    /// The refusal of `text`, checked to name the file and contain every `part`.
    fn refusal(text: &str, parts: &[&str]) -> TaskError {
        let e = parse(text).expect_err("the task should be refused");
        let msg = e.to_string();
        assert!(msg.contains("test.yaml"), "no file name in: {msg}");
        for part in parts {
            assert!(msg.contains(part), "{part:?} missing from: {msg}");
        }
        e
    }

    fn one_case(extra: &str) -> String {
        format!("{ROBOT}{extra}cases:\n  - deflection: -8\n")
    }

    #[test]
    fn deep_or_huge_files_are_refused_before_parsing() {
        let deep = format!("{ROBOT}cases: {}{}\n", "[".repeat(100), "]".repeat(100));
        let e = refusal(
            &deep,
            &["test.yaml:2:71:", "101 levels deep", "the limit is 64"],
        );
        assert!(matches!(e, TaskError::TooDeep { depth: 101, .. }), "{e:?}");
        let huge = format!("{}{}", one_case(""), "#".repeat(MAX_TASK_BYTES as usize));
        let e = refusal(&huge, &["larger than the limit of 4194304 bytes (4.0 MiB)"]);
        assert!(matches!(e, TaskError::TooLarge { .. }), "{e:?}");
    }

    #[test]
    fn defaults() {
        let t = parse(&one_case("")).unwrap();
        assert_eq!(t.file, task_path());
        assert_eq!(t.robot, repo().join("tasks").join("../urdf/ma1400.urdf"));
        assert_eq!(t.tip, None);
        assert_eq!(t.tool_length_m, 0.0);
        assert_eq!(t.tilt, TiltCentre::Tcp);
        assert_eq!(t.pivot_m, 0.3);
        assert_eq!(t.traversal_rate_rad_s, 1.0);
        assert_eq!(t.rate_limit, 48.0);
        assert_eq!(t.acceleration_limit_rad_s2, 5000.0);
        assert_eq!(t.order, 10);
        assert_eq!(t.window_rad, 30f64.to_radians());
        assert_eq!(t.output, repo().join("tasks").join("out"));
        assert_eq!(t.sample_period_s, 0.001);
        assert_eq!(t.reference, None);
        assert_eq!(
            t.cases,
            vec![Case {
                name: "defl_-8".into(),
                deflection_rad: (-8f64).to_radians(),
                seam: None,
                rate_limit: 48.0,
                acceleration_limit_rad_s2: 5000.0,
                posture: None,
                reference_rad: None,
            }]
        );
    }

    #[test]
    fn every_field_and_per_case_overrides() {
        let text = format!(
            "{ROBOT}tip: tcp\ntool_length: 0.1\ntilt_about: pivot\npivot: 0.25\n\
             traversal_rate: 2\nrate_limit: 24\nacceleration_limit: 1000\norder: 24\n\
             window: 90\noutput: out/t2\nsample_period: 0.004\n\
             reference: ../tests/data/table2_ma1400.csv\ncases:\n\
             \x20 - deflection: -8\n    name: row_1\n    rate_limit: 6\n\
             \x20 - {{deflection: 0.49, acceleration_limit: 50}}\n"
        );
        let t = parse(&text).unwrap();
        assert_eq!(t.tip.as_deref(), Some("tcp"));
        assert_eq!(t.tool_length_m, 0.1);
        assert_eq!(t.tilt, TiltCentre::Pivot);
        assert_eq!(t.pivot_m, 0.25);
        assert_eq!(t.traversal_rate_rad_s, 2.0);
        assert_eq!(t.order, 24);
        assert_eq!(t.window_rad, 90f64.to_radians());
        assert_eq!(t.output, repo().join("tasks").join("out/t2"));
        assert_eq!(t.sample_period_s, 0.004);
        assert_eq!(
            t.reference,
            Some(repo().join("tasks/../tests/data/table2_ma1400.csv"))
        );
        let c = &t.cases;
        assert_eq!((c[0].name.as_str(), c[0].rate_limit), ("row_1", 6.0));
        assert_eq!(c[0].acceleration_limit_rad_s2, 1000.0);
        assert_eq!((c[1].name.as_str(), c[1].rate_limit), ("defl_0.49", 24.0));
        assert_eq!(c[1].acceleration_limit_rad_s2, 50.0);
        assert_eq!(c[1].deflection_rad, 0.49f64.to_radians());
    }

    #[test]
    fn relative_paths_resolve_against_the_task_directory() {
        let tmp = tempfile::tempdir().unwrap();
        let sub = tmp.path().join("a").join("b");
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(tmp.path().join("a").join("r.urdf"), "").unwrap();
        let abs_out = tmp.path().join("elsewhere");
        let text = format!(
            "robot: ../r.urdf\noutput: {}\ncases:\n  - deflection: 1\n",
            abs_out.display()
        );
        std::fs::write(sub.join("t.yaml"), &text).unwrap();
        let t = load_task(&sub.join("t.yaml")).unwrap();
        assert_eq!(t.robot, sub.join("../r.urdf"));
        assert!(t.robot.is_file());
        assert_eq!(t.output, abs_out, "an absolute output stays as written");

        // A bare file name: its directory is the working directory (the package root here).
        let t = parse_task(
            "robot: urdf/ma1400.urdf\ncases: [{deflection: 1}]\n",
            Path::new("t.yaml"),
        )
        .unwrap();
        assert_eq!(t.robot, Path::new("urdf/ma1400.urdf"));
        assert_eq!(t.output, Path::new("out"));
    }

    #[test]
    fn speed_export_and_controller() {
        let t = parse(&one_case("")).unwrap();
        assert_eq!((t.speed_m_s, t.export, t.controller.len()), (None, None, 0));
        let t = parse(&one_case(
            "speed: 0.25\nexport: yaml\ncontroller:\n  joint_4_r: {sign: -1, offset: 90}\n  \
             joint_1_s:\n    offset: -12.5\n",
        ))
        .unwrap();
        assert_eq!(t.speed_m_s, Some(0.25));
        assert_eq!(t.export, Some(ExportFormat::Yaml));
        assert_eq!(t.controller.len(), 2);
        let (a, b) = (&t.controller[0], &t.controller[1]);
        assert_eq!(
            (a.name.as_str(), a.sign, a.offset_rad),
            ("joint_4_r", -1.0, 90f64.to_radians())
        );
        assert_eq!(a.at, Some(Position::new(5, 3)));
        assert_eq!((b.name.as_str(), b.sign), ("joint_1_s", 1.0));
        assert_eq!(b.offset_rad, (-12.5f64).to_radians());
        // by URDF joint name, onto the chain's order; a joint not named keeps the identity
        let names = [
            "joint_1_s",
            "joint_2_l",
            "joint_3_u",
            "joint_4_r",
            "joint_5_b",
            "joint_6_t",
        ];
        let m = t.joint_map(&names).unwrap();
        assert_eq!(m.sign, [1.0, 1.0, 1.0, -1.0, 1.0, 1.0]);
        assert_eq!(m.offset_rad[0], (-12.5f64).to_radians());
        assert_eq!(m.offset_rad[3], 90f64.to_radians());
        assert!(m.given);
        let e = t
            .joint_map(&["a", "b", "c", "d", "e", "joint_4_r"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("test.yaml:6:3:") && e.contains("controller.joint_1_s"),
            "{e}"
        );
        // the traversal rate alone is as before
        let t = parse(&one_case("traversal_rate: 0.1\n")).unwrap();
        assert_eq!((t.traversal_rate_rad_s, t.speed_m_s), (0.1, None));
    }

    #[test]
    fn bad_speed_export_and_controller() {
        let e = refusal(
            &one_case("speed: 0.25\ntraversal_rate: 0.1\n"),
            &["test.yaml:2:8:", "traversal_rate", "speed", "at most one"],
        );
        assert!(matches!(e, TaskError::Exclusive { .. }), "{e:?}");
        refusal(
            &one_case("speed: 0\n"),
            &["test.yaml:2:8:", "speed", "0 m/s", "> 0 m/s"],
        );
        refusal(
            &one_case("speed: fast\n"),
            &["test.yaml:2:", "speed", "invalid type"],
        );
        refusal(
            &one_case("export: csv\n"),
            &["test.yaml:2:9:", "export", "`json`"],
        );
        refusal(
            &one_case("controller: 3\n"),
            &["test.yaml:2:", "controller"],
        );
        let e = refusal(
            &one_case("controller:\n  joint_4_r: {sign: 0.5}\n"),
            &[
                "test.yaml:3:21:",
                "controller.joint_4_r.sign",
                "0.5 is not a sign",
            ],
        );
        assert!(matches!(e, TaskError::BadController { .. }), "{e:?}");
        refusal(
            &one_case("controller:\n  joint_4_r: {offset: .nan}\n"),
            &[
                "test.yaml:3:23:",
                "controller.joint_4_r.offset",
                "not a finite",
            ],
        );
        refusal(
            &one_case("controller:\n  j: {sign: 1}\n  j: {sign: -1}\n"),
            &["test.yaml:4:3:", "controller.j", "given twice"],
        );
    }

    #[test]
    fn a_duplicate_key_is_reported_where_it_repeats() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.yaml");
        let robot = repo().join("urdf/ma1400.urdf");
        for (text, at) in [
            (
                format!("robot: {robot:?}\npivot: 0.3\npivot: 0.2\ncases: [{{deflection: 1}}]\n"),
                "t.yaml:3:1:",
            ),
            (
                format!(
                    "robot: {robot:?}\ncases:\n  - deflection: 4\n    name: a\n    deflection: 5\n"
                ),
                "t.yaml:5:5:",
            ),
        ] {
            std::fs::write(&p, &text).unwrap();
            let e = load_task(&p).unwrap_err().to_string();
            assert!(e.contains(at) && e.contains("duplicate field"), "{e}");
        }
    }

    #[test]
    fn a_byte_order_mark_is_not_content() {
        let t = parse_task(
            "\u{feff}robot: urdf/ma1400.urdf\ncases: [{deflection: 1}]\n",
            Path::new("t.yaml"),
        )
        .unwrap();
        assert_eq!(t.cases.len(), 1);
    }

    #[test]
    fn unreadable_file() {
        let path = repo().join("tasks").join("no_such_task.yaml");
        let e = load_task(&path).unwrap_err();
        assert!(matches!(e, TaskError::Io { .. }));
        let msg = e.to_string();
        assert!(msg.contains("no_such_task.yaml"), "{msg}");
        assert!(msg.contains("cannot read the task file"), "{msg}");
    }

    #[test]
    fn yaml_syntax_error_has_line_and_column() {
        let e = refusal(
            &format!("{ROBOT}cases:\n  - {{deflection: -8, name: a\n  - {{deflection: 2}}\n"),
            &["test.yaml:4:"],
        );
        assert!(matches!(e, TaskError::Yaml { at: Some(_), .. }));
        let e = refusal(&format!("{ROBOT}pivot: 0.3\n@x: 1\n"), &["test.yaml:3:1:"]);
        assert!(matches!(e, TaskError::Yaml { .. }));
        assert!(
            !e.to_string().contains(" at line 3"),
            "position given twice: {e}"
        );
    }

    #[test]
    fn empty_file_and_not_a_mapping() {
        for text in ["", "# only a comment\n", "~\n"] {
            let e = refusal(text, &["no YAML document"]);
            assert!(matches!(e, TaskError::Yaml { .. }));
        }
        refusal(
            "- robot: a\n",
            &["test.yaml:1:1:", "invalid type: sequence", "struct Task"],
        );
        refusal(
            &format!("{ROBOT}cases: [1]\n"),
            &["cases[0]", "expected struct Case"],
        );
    }

    #[test]
    fn unknown_keys_are_named_with_their_line() {
        refusal(
            &format!("{ROBOT}pivott: 0.3\ncases:\n  - deflection: -8\n"),
            &["test.yaml:2:1:", "unknown field `pivott`", "`pivot`"],
        );
        refusal(
            &format!("{ROBOT}cases:\n  - deflection: -8\n    speed: 2\n"),
            &["test.yaml:4:5:", "cases[0]", "unknown field `speed`"],
        );
        refusal(
            &format!("{ROBOT}sweep: {{from: 0, to: 1, step: 1, by: 2}}\n"),
            &["test.yaml:2:", "sweep", "unknown field `by`"],
        );
    }

    #[test]
    fn missing_keys() {
        refusal("cases:\n  - deflection: -8\n", &["missing field `robot`"]);
        refusal(
            &format!("{ROBOT}cases:\n  - name: a\n"),
            &["cases[0]", "missing field `deflection`"],
        );
        refusal(
            &format!("{ROBOT}sweep:\n  from: 0\n  to: 1\n"),
            &["sweep", "missing field `step`"],
        );
        refusal(
            &format!("{ROBOT}sweep:\n"),
            &["sweep", "missing field `from`"],
        );
    }

    #[test]
    fn wrong_types_have_field_and_line() {
        let text = format!(
            "{ROBOT}cases:\n  - deflection: 1\n  - deflection: 2\n  - deflection: 3\n  - \
             deflection: \"abc\"\n"
        );
        refusal(
            &text,
            &[
                "test.yaml:6:17:",
                "cases[3].deflection",
                "invalid type",
                "\"abc\"",
            ],
        );
        refusal(
            &one_case("order: 2.5\n"),
            &["test.yaml:2:", "order", "invalid type"],
        );
        refusal(&one_case("order: -1\n"), &["test.yaml:2:", "order", "-1"]);
        refusal(
            &one_case("pivot: 0.3m\n"),
            &["test.yaml:2:", "pivot", "invalid type"],
        );
        refusal(
            &one_case("tilt_about: wrist\n"),
            &["test.yaml:2:", "tilt_about", "`tcp`", "`pivot`"],
        );
        refusal(
            &format!("{ROBOT}cases: 3\n"),
            &["test.yaml:2:", "cases", "invalid type"],
        );
    }

    #[test]
    fn non_finite_numbers() {
        for (text, parts) in [
            (
                one_case("pivot: .nan\n"),
                ["test.yaml:2:8:", "pivot", "NaN"],
            ),
            (
                one_case("tool_length: .inf\n"),
                ["test.yaml:2:14:", "tool_length", "inf"],
            ),
            (
                one_case("rate_limit: -.inf\n"),
                ["test.yaml:2:13:", "rate_limit", "-inf"],
            ),
            (
                format!("{ROBOT}cases:\n  - deflection: .nan\n"),
                ["test.yaml:3:17:", "cases[0].deflection", "NaN"],
            ),
            (
                format!("{ROBOT}sweep: {{from: 0, to: 1, step: .nan}}\n"),
                ["test.yaml:2:", "sweep.step", "NaN"],
            ),
        ] {
            let e = refusal(&text, &parts);
            assert!(matches!(e, TaskError::NonFinite { .. }), "{e:?}");
            assert!(e.to_string().contains("is not a finite number"), "{e}");
        }
    }

    #[test]
    fn out_of_range_numbers() {
        let cases: Vec<(String, Vec<&str>)> = vec![
            (
                one_case("pivot: -0.3\n"),
                vec!["test.yaml:2:8:", "pivot", "-0.3 m", "> 0 m"],
            ),
            (one_case("pivot: 0\n"), vec!["pivot", "0 m"]),
            (
                one_case("tool_length: -0.1\n"),
                vec!["tool_length", "-0.1 m", "≥ 0 m"],
            ),
            (
                one_case("traversal_rate: 0\n"),
                vec!["traversal_rate", "rad/s"],
            ),
            (
                one_case("rate_limit: 0\n"),
                vec!["test.yaml:2:13:", "rate_limit", "> 0"],
            ),
            (one_case("rate_limit: -48\n"), vec!["rate_limit", "-48"]),
            (
                one_case("acceleration_limit: 0\n"),
                vec!["acceleration_limit", "rad/s²"],
            ),
            (
                one_case("sample_period: -0.001\n"),
                vec!["sample_period", "-0.001 s"],
            ),
            (
                one_case("order: 0\n"),
                vec!["test.yaml:2:8:", "order", "0", "4 to 24"],
            ),
            (one_case("order: 25\n"), vec!["order", "25", "4 to 24"]),
            (one_case("window: 0\n"), vec!["window", "0°", "≤ 90°"]),
            (one_case("window: 100\n"), vec!["window", "100°", "≤ 90°"]),
            (
                format!("{ROBOT}cases:\n  - deflection: 1\n  - deflection: 90\n"),
                vec!["test.yaml:4:17:", "cases[1].deflection", "90°", "< 90°"],
            ),
            (
                format!("{ROBOT}cases:\n  - deflection: -95\n"),
                vec!["cases[0].deflection", "-95°"],
            ),
            (
                format!("{ROBOT}cases:\n  - deflection: 1\n    rate_limit: 0\n"),
                vec!["test.yaml:4:17:", "cases[0].rate_limit", "> 0"],
            ),
            (
                format!("{ROBOT}cases:\n  - {{deflection: 1, acceleration_limit: -5}}\n"),
                vec!["cases[0].acceleration_limit", "-5 rad/s²"],
            ),
            (
                format!("{ROBOT}sweep: {{from: -90, to: 1, step: 1}}\n"),
                vec!["sweep.from", "-90°"],
            ),
            (
                format!("{ROBOT}sweep: {{from: 0, to: 91, step: 1}}\n"),
                vec!["sweep.to", "91°"],
            ),
        ];
        for (text, parts) in cases {
            let e = refusal(&text, &parts);
            assert!(matches!(e, TaskError::OutOfRange { .. }), "{e:?}");
            assert!(e.to_string().contains("out of range"), "{e}");
        }
    }

    #[test]
    fn empty_strings() {
        refusal(
            &one_case("tip: \"\"\n"),
            &["test.yaml:2:6:", "tip", "must not be empty"],
        );
        refusal(
            &one_case("output: \"\"\n"),
            &["output", "must not be empty"],
        );
        refusal(
            "robot: \"\"\ncases: [{deflection: 1}]\n",
            &["robot", "must not be empty"],
        );
    }

    #[test]
    fn missing_robot_file() {
        let e = refusal(
            "cases: [{deflection: 1}]\nrobot: ../urdf/nope.urdf\n",
            &[
                "test.yaml:2:8:",
                "robot",
                "nope.urdf does not exist",
                "relative to the task file's directory",
                "tasks'",
            ],
        );
        let TaskError::MissingFile { resolved, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(resolved, &repo().join("tasks/../urdf/nope.urdf"));
        assert!(
            e.to_string().contains(&resolved.display().to_string()),
            "{e}"
        );
        refusal(
            "robot: ../urdf\ncases: [{deflection: 1}]\n",
            &["is not a file"],
        );
        refusal(
            "robot: /no/such.urdf\ncases: [{deflection: 1}]\n",
            &["does not exist", "absolute"],
        );
        refusal(
            &one_case("reference: table9.csv\n"),
            &[
                "test.yaml:2:12:",
                "reference",
                "table9.csv does not exist",
                "relative",
            ],
        );
    }

    #[test]
    fn cases_or_sweep_exactly_one() {
        let both =
            format!("{ROBOT}cases:\n  - deflection: 1\nsweep: {{from: 0, to: 1, step: 1}}\n");
        let e = refusal(&both, &["test.yaml:4:", "cases, sweep", "both"]);
        assert!(matches!(e, TaskError::CasesAndSweep { .. }));
        let e = refusal(
            &format!("{ROBOT}pivot: 0.3\n"),
            &["cases, sweep", "neither"],
        );
        assert!(matches!(e, TaskError::NoCases { .. }));
        for text in [format!("{ROBOT}cases: []\n"), format!("{ROBOT}cases:\n")] {
            let e = refusal(&text, &["test.yaml:2:", "cases", "empty"]);
            assert!(matches!(e, TaskError::EmptyCases { .. }), "{e:?}");
        }
    }

    #[test]
    fn bad_sweeps() {
        let sweep = |from: &str, to: &str, step: &str| {
            format!("{ROBOT}sweep:\n  from: {from}\n  to: {to}\n  step: {step}\n")
        };
        for (text, parts) in [
            (
                sweep("-16", "16", "0"),
                vec!["test.yaml:5:9:", "sweep.step", "must not be zero"],
            ),
            (
                sweep("-16", "16", "-0.5"),
                vec!["test.yaml:5:9:", "sweep.step", "step > 0"],
            ),
            (sweep("16", "-16", "0.5"), vec!["sweep.step", "step < 0"]),
            (
                sweep("-16", "16", "0.0001"),
                vec!["sweep.step", "320001 cases", "100000"],
            ),
            (sweep("0", "0.00001", "1e-7"), vec!["sweep.step", "below"]),
        ] {
            let e = refusal(&text, &parts);
            assert!(matches!(e, TaskError::BadSweep { .. }), "{e:?}");
        }
    }

    #[test]
    fn bad_case_names() {
        let named = |name: &str| format!("{ROBOT}cases:\n  - deflection: 1\n    name: {name}\n");
        for (name, reason) in [
            ("\"row 1\"", "' '"),
            ("a/b", "'/'"),
            ("\"a\\\\b\"", "'\\\\'"),
            ("\"\"", "empty"),
            ("..", "starts with '.'"),
            (".hidden", "starts with '.'"),
            ("défl", "'é'"),
        ] {
            let e = refusal(&named(name), &["test.yaml:4:11:", "cases[0].name", reason]);
            assert!(matches!(e, TaskError::BadName { .. }), "{e:?}");
        }
        refusal(
            &named(&"a".repeat(MAX_NAME_LEN + 1)),
            &["cases[0].name", "at most 200"],
        );
        assert!(parse(&named("t2_r01.a+b-c")).is_ok());
    }

    #[test]
    fn duplicate_case_names() {
        let text = format!(
            "{ROBOT}cases:\n  - {{deflection: 1, name: Row_1}}\n  - {{deflection: 2, name: row_1}}\n"
        );
        let e = refusal(
            &text,
            &[
                "test.yaml:4:",
                "cases[1].name",
                "'row_1'",
                "cases[0]",
                "unique",
            ],
        );
        assert!(matches!(e, TaskError::DuplicateName { derived: false, .. }));
        let text = format!("{ROBOT}cases:\n  - deflection: -8\n  - deflection: -8.0\n");
        let e = refusal(
            &text,
            &[
                "test.yaml:4:",
                "cases[1]",
                "'defl_-8'",
                "derived",
                "cases[0]",
            ],
        );
        assert!(matches!(e, TaskError::DuplicateName { derived: true, .. }));
        let text =
            format!("{ROBOT}cases:\n  - {{deflection: 1, name: defl_2}}\n  - deflection: 2\n");
        refusal(&text, &["cases[1]", "'defl_2'", "derived"]);
    }

    /// Command errors wrap a `TaskError`; clippy's `result_large_err` refuses 128 bytes.
    #[test]
    fn error_stays_small() {
        assert!(
            std::mem::size_of::<TaskError>() <= 112,
            "{}",
            std::mem::size_of::<TaskError>()
        );
    }

    #[test]
    fn default_names() {
        assert_eq!(default_case_name(-8.0), "defl_-8");
        assert_eq!(default_case_name(0.49), "defl_0.49");
        assert_eq!(default_case_name(12.270), "defl_12.27");
        assert_eq!(default_case_name(-0.0), "defl_0");
        assert_eq!(default_case_name(0.1 + 0.2), "defl_0.3");
        assert_eq!(default_case_name(-1e-12), "defl_0");
        assert_eq!(default_case_name(1.5e-6), "defl_0.0000015");
    }

    fn sweep_task(from: &str, to: &str, step: &str) -> Task {
        parse(&format!(
            "{ROBOT}rate_limit: 12\nsweep: {{from: {from}, to: {to}, step: {step}}}\n"
        ))
        .unwrap()
    }

    fn degrees(t: &Task) -> Vec<f64> {
        t.cases
            .iter()
            .map(|c| c.deflection_rad.to_degrees())
            .collect()
    }

    #[test]
    fn sweep_generation() {
        let t = sweep_task("-16", "16", "0.5");
        assert_eq!(t.cases.len(), 65);
        assert_eq!(t.cases[0].deflection_rad, (-16f64).to_radians());
        assert_eq!(t.cases[64].deflection_rad, 16f64.to_radians());
        assert_eq!(t.cases[0].name, "defl_-16");
        assert_eq!(t.cases[1].name, "defl_-15.5");
        assert_eq!(t.cases[32].name, "defl_0");
        assert!(t
            .cases
            .iter()
            .all(|c| c.rate_limit == 12.0 && c.acceleration_limit_rad_s2 == 5000.0));

        // Negative step, downwards.
        let t = sweep_task("16", "-16", "-0.5");
        assert_eq!(t.cases.len(), 65);
        assert_eq!(t.cases[0].deflection_rad, 16f64.to_radians());
        assert_eq!(t.cases[64].deflection_rad, (-16f64).to_radians());

        // By index, not by accumulation: 0.1 + 0.1 + 0.1 != 3 * 0.1 ... and the end is exact
        // although 10 * 0.1 rounds.
        let t = sweep_task("0", "1", "0.1");
        assert_eq!(t.cases.len(), 11);
        for (i, c) in t.cases.iter().enumerate().take(10) {
            assert_eq!(c.deflection_rad, (i as f64 * 0.1).to_radians(), "case {i}");
        }
        assert_eq!(t.cases[10].deflection_rad, 1f64.to_radians());
        assert_eq!(t.cases[3].name, "defl_0.3");
        let mut acc = 0.0;
        for _ in 0..8 {
            acc += 0.1;
        }
        assert_ne!(acc, 8.0 * 0.1, "the example must tell the two apart");
        assert_eq!(t.cases[8].deflection_rad, (8.0 * 0.1f64).to_radians());
        assert_eq!(t.cases[8].name, "defl_0.8");

        // An end off the grid is not reached; one within 1e-9 of a step is, exactly.
        assert_eq!(degrees(&sweep_task("0", "1", "0.3")).len(), 4);
        let t = sweep_task("0", "0.9999999999", "0.1");
        assert_eq!(t.cases.len(), 11);
        assert_eq!(t.cases[10].deflection_rad, 0.9999999999f64.to_radians());
        assert_eq!(sweep_task("0", "0.999", "0.1").cases.len(), 10);

        // One case when from = to, whatever the sign of the step.
        assert_eq!(sweep_task("2", "2", "-1").cases.len(), 1);
        // The limit itself: 100000 cases.
        assert_eq!(
            sweep_task("0", "9.9999", "0.0001").cases.len(),
            MAX_SWEEP_CASES
        );
    }

    /// The deflection_deg column of a paper table CSV.
    fn csv_deflections(name: &str) -> Vec<f64> {
        let mut r = csv::Reader::from_path(repo().join("tests/data").join(name)).unwrap();
        let col = r
            .headers()
            .unwrap()
            .iter()
            .position(|h| h == "deflection_deg")
            .unwrap();
        r.records()
            .map(|rec| rec.unwrap()[col].parse::<f64>().unwrap())
            .collect()
    }

    #[test]
    fn shipped_table_tasks_match_the_paper_tables() {
        for (task, csv_name, prefix, count, robot) in [
            (
                "table2_ma1400.yaml",
                "table2_ma1400.csv",
                "t2",
                16,
                "ma1400.urdf",
            ),
            (
                "table3_m710ic50e.yaml",
                "table3_m710ic50e.csv",
                "t3",
                13,
                "m710ic50e.urdf",
            ),
        ] {
            let t = load_task(&repo().join("tasks").join(task)).unwrap();
            let want = csv_deflections(csv_name);
            assert_eq!(want.len(), count);
            assert_eq!(t.cases.len(), count, "{task}");
            assert!(t.robot.ends_with(robot) && t.robot.is_file(), "{task}");
            assert_eq!(t.tilt, TiltCentre::Tcp);
            assert_eq!(
                t.reference,
                Some(repo().join("tasks/../tests/data").join(csv_name))
            );
            for (i, (c, deg)) in t.cases.iter().zip(&want).enumerate() {
                assert_eq!(c.deflection_rad, deg.to_radians(), "{task} row {}", i + 1);
                assert_eq!(c.name, format!("{prefix}_r{:02}", i + 1));
                assert_eq!((c.rate_limit, c.acceleration_limit_rad_s2), (48.0, 5000.0));
            }
        }
        let t = load_task(&repo().join("tasks/sweep_m710ic50e.yaml")).unwrap();
        assert_eq!(t.cases.len(), 65);
        assert!(t.robot.ends_with("m710ic50e.urdf"));
    }

    #[test]
    fn bad_task_files_are_refused() {
        let dir = repo().join("tests/data/tasks");
        for (file, parts) in [
            ("bad_syntax.yaml", vec!["bad_syntax.yaml:5:"]),
            ("unknown_key.yaml", vec!["unknown_key.yaml:3:1:", "pivott"]),
            (
                "wrong_type.yaml",
                vec!["wrong_type.yaml:5:17:", "cases[1].deflection"],
            ),
            (
                "non_finite.yaml",
                vec!["non_finite.yaml:3:8:", "pivot", "not a finite"],
            ),
            (
                "out_of_range.yaml",
                vec!["out_of_range.yaml:5:17:", "cases[1].deflection"],
            ),
            (
                "missing_robot.yaml",
                vec!["missing_robot.yaml:2:8:", "does not exist"],
            ),
            (
                "cases_and_sweep.yaml",
                vec!["cases_and_sweep.yaml:5:", "both"],
            ),
            (
                "bad_sweep_step.yaml",
                vec!["bad_sweep_step.yaml:6:9:", "sweep.step"],
            ),
            (
                "duplicate_name.yaml",
                vec!["duplicate_name.yaml:6:", "cases[1].name", "row_1"],
            ),
            (
                "bad_name.yaml",
                vec!["bad_name.yaml:5:11:", "cases[0].name", "row 1"],
            ),
        ] {
            let e = load_task(&dir.join(file)).expect_err(file);
            let msg = e.to_string();
            for part in parts {
                assert!(msg.contains(part), "{file}: {part:?} missing from: {msg}");
            }
        }
    }

    #[test]
    fn posture_and_root_as_written() {
        let text = format!(
            "{ROBOT}root: base_link\nposture:\n  joints: {{joint_2: -30, j3: 10}}\ncases:\n\
             \x20 - deflection: 1\n\
             \x20 - deflection: 2\n    posture:\n      tcp: [1, 0, 1]\n      \
             direction: [0, 0, -2]\n      near: {{joint_3: 5}}\n"
        );
        let t = parse(&text).unwrap();
        assert_eq!(t.root.as_deref(), Some("base_link"));
        assert_eq!(t.root_at, Some(Position { line: 2, column: 7 }));
        let p = t.posture.clone().expect("task posture");
        assert_eq!(p.field, "posture");
        assert_eq!(p.at.map(|a| a.line), Some(4));
        let PostureKind::Joints(j) = &p.kind else {
            panic!("{p:?}")
        };
        // by name, in name order, in radians, each with its own field and line
        assert_eq!(j.len(), 2);
        assert_eq!(j[0].name, "j3");
        assert_eq!(j[0].angle_rad, 10f64.to_radians());
        assert_eq!(j[0].field, "posture.joints.j3");
        assert_eq!(j[1].name, "joint_2");
        assert_eq!(j[1].angle_rad, (-30f64).to_radians());
        assert_eq!(
            j[1].at,
            Some(Position {
                line: 4,
                column: 21
            })
        );
        // the first case takes the task's posture, the second its own
        assert_eq!(t.cases[0].posture.as_ref(), Some(&p));
        let own = t.cases[1].posture.as_ref().expect("case posture");
        assert_eq!(own.field, "cases[1].posture");
        let PostureKind::Tcp {
            position_m,
            direction,
            near,
        } = &own.kind
        else {
            panic!("{own:?}")
        };
        assert_eq!(*position_m, [1.0, 0.0, 1.0]);
        assert_eq!(*direction, [0.0, 0.0, -1.0], "normalised");
        assert_eq!(near[0].field, "cases[1].posture.near.joint_3");
        assert!(t.cases.iter().all(|c| c.reference_rad.is_none()));
    }

    #[test]
    fn a_joint_given_twice_in_posture_joints_is_refused_at_the_repeat() {
        // as `controller:` refuses a repeated joint: the second entry's line and column, not
        // the last value silently kept
        let e = refusal(
            &one_case("posture:\n  joints:\n    j3: 10\n    joint_2: 5\n    j3: 20\n"),
            &[
                "test.yaml:6:5:",
                "posture.joints.j3",
                "joint 'j3' is given twice",
            ],
        );
        assert!(matches!(e, TaskError::BadPosture { .. }), "{e:?}");
        // distinct names are kept, whatever their order in the file
        let t = parse(&one_case("posture: {joints: {j3: 10, joint_2: 5}}\n")).unwrap();
        let Some(PostureKind::Joints(j)) = t.posture.map(|p| p.kind) else {
            panic!("joints expected")
        };
        assert_eq!(j.len(), 2);
    }

    #[test]
    fn a_joint_given_twice_in_posture_near_is_refused_at_the_repeat() {
        let text = format!(
            "{ROBOT}cases:\n  - deflection: 1\n    posture: {{tcp: [1, 0, 1], direction: \
             [0, 0, 1], near: {{joint_3: 5, joint_3: 6}}}}\n"
        );
        let e = refusal(
            &text,
            &[
                "test.yaml:4:72:",
                "cases[0].posture.near.joint_3",
                "joint 'joint_3' is given twice",
            ],
        );
        assert!(matches!(e, TaskError::BadPosture { .. }), "{e:?}");
    }

    #[test]
    fn bad_postures_name_the_field_and_line() {
        for (extra, parts) in [
            (
                "posture: {joints: {joint_2: 1}, direction: [0, 0, 1]}\n",
                &[
                    "test.yaml:2:",
                    "posture.direction: `direction` goes with `tcp`",
                ][..],
            ),
            (
                "posture: {tcp: [0, 0, 1], direction: [0, 0, 1], joints: {joint_2: 1}}\n",
                &["test.yaml:2:16: posture.tcp: give either"][..],
            ),
            (
                "posture: {}\n",
                &["test.yaml:2:10: posture: give `joints`"][..],
            ),
            (
                "posture: {tcp: [0, .inf, 1], direction: [0, 0, 1]}\n",
                &["posture.tcp[1]", "finite"][..],
            ),
            ("posture: {tcp: [0, 1]}\n", &["test.yaml:2:"][..]),
            ("root: ''\n", &["root"][..]),
        ] {
            refusal(&one_case(extra), parts);
        }
    }
}
