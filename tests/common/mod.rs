//! The one toolbox of the integration tests (each test file includes it with `mod common;`):
//!
//! - [`wristcross`]: the command under test; [`repo_file`]: a file of the repository;
//! - [`Rng`]: the one seeded pseudo-random generator;
//! - [`loop_of`]: the 9-joint loop of a shipped model at a deflection;
//! - a valid base URDF (the structure of `urdf/ma1400.urdf`) that tests break by small string
//!   edits, and a writer that puts a URDF into a temporary directory;
//! - [`newton`]: an independent loop solver on forward kinematics; [`table1`]: the paper's
//!   Table 1 from its transcription.

#![allow(dead_code)]

pub mod fk;
pub mod newton;
pub mod reframe;
pub mod table1;
pub mod watchdog;

use assert_cmd::Command;
use nalgebra::{Unit, UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};
use tempfile::TempDir;
use wristcross::kinematics::{ClosedLoop, LoopSetup, TiltCentre, DEFAULT_PIVOT_M};

/// The `wristcross` binary of this build.
pub fn wristcross() -> Command {
    Command::cargo_bin("wristcross").expect("the wristcross binary is built")
}

/// The 9-joint loop of the shipped model `urdf` (a path from the crate root, tool length 0) at
/// `deflection_deg` with the `tilt` construction and the default pivot (0.3 m).
pub fn loop_of(urdf: &str, deflection_deg: f64, tilt: TiltCentre) -> ClosedLoop {
    loop_with_tool(urdf, 0.0, deflection_deg, tilt)
}

/// As [`loop_of`], with the TCP `tool_length_m` beyond the tip link.
pub fn loop_with_tool(
    urdf: &str,
    tool_length_m: f64,
    deflection_deg: f64,
    tilt: TiltCentre,
) -> ClosedLoop {
    let setup = LoopSetup {
        deflection_rad: deflection_deg.to_radians(),
        pivot_m: DEFAULT_PIVOT_M,
        tilt,
        seam: None,
    };
    let path = repo_file(urdf);
    let urdf = wristcross::kinematics::LoadOptions {
        tool_length_m,
        ..wristcross::kinematics::LoadOptions::file(&path)
    };
    ClosedLoop::from_urdf(&urdf, setup).expect("loop")
}

/// A small linear congruential generator (Knuth's MMIX constants): deterministic, no crate.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [-1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// A vector with components uniform in [-1, 1).
    pub fn vector(&mut self) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next())
    }

    /// A rotation about a random axis by an angle uniform in [-π, π).
    pub fn rotation(&mut self) -> UnitQuaternion<f64> {
        loop {
            let axis = self.vector();
            if axis.norm() > 0.1 {
                return UnitQuaternion::from_axis_angle(
                    &Unit::new_normalize(axis),
                    std::f64::consts::PI * self.next(),
                );
            }
        }
    }

    /// Six joint angles uniform in [-π, π) (rad).
    pub fn posture(&mut self) -> [f64; 6] {
        std::array::from_fn(|_| std::f64::consts::PI * self.next())
    }
}

/// A valid 6R URDF with the structure and numbers of `urdf/ma1400.urdf`: links `base_link`,
/// `link_1_s` … `link_6_t`, `tcp`; joints `joint_1_s` … `joint_6_t` (revolute) and the fixed
/// `joint_6_t-tcp`. Every line a test edits is unique in the text.
pub fn base_urdf() -> String {
    r#"<?xml version="1.0"?>
<robot name="motoman_ma1400">
  <link name="base_link"/>
  <link name="link_1_s"/>
  <link name="link_2_l"/>
  <link name="link_3_u"/>
  <link name="link_4_r"/>
  <link name="link_5_b"/>
  <link name="link_6_t"/>
  <link name="tcp"/>

  <joint name="joint_1_s" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1_s"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="0" velocity="3.8397244"/>
  </joint>
  <joint name="joint_2_l" type="revolute">
    <origin xyz="0 0.150 0" rpy="0 0 0"/>
    <parent link="link_1_s"/>
    <child link="link_2_l"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5707963" upper="2.7052603" effort="0" velocity="3.4906585"/>
  </joint>
  <joint name="joint_3_u" type="revolute">
    <origin xyz="0 0 0.760" rpy="0 0 0"/>
    <parent link="link_2_l"/>
    <child link="link_3_u"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.0543262" upper="3.3161256" effort="0" velocity="3.8397244"/>
  </joint>
  <joint name="joint_4_r" type="revolute">
    <origin xyz="0 0 0.220" rpy="0 0 0"/>
    <parent link="link_3_u"/>
    <child link="link_4_r"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6179939" upper="2.6179939" effort="0" velocity="7.1558499"/>
  </joint>
  <joint name="joint_5_b" type="revolute">
    <origin xyz="0 0.870 0" rpy="0 0 0"/>
    <parent link="link_4_r"/>
    <child link="link_5_b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853982" upper="3.1415927" effort="0" velocity="7.1558499"/>
  </joint>
  <joint name="joint_6_t" type="revolute">
    <origin xyz="-0.045 0 0" rpy="0 0 0"/>
    <parent link="link_5_b"/>
    <child link="link_6_t"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.4906585" upper="3.4906585" effort="0" velocity="10.6465084"/>
  </joint>
  <joint name="joint_6_t-tcp" type="fixed">
    <origin xyz="0 0.550 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="link_6_t"/>
    <child link="tcp"/>
  </joint>
</robot>
"#
    .to_string()
}

/// `text` with the single occurrence of `from` replaced by `to`; panics (failing the test) if
/// `from` does not occur exactly once, so that an edit cannot silently miss.
pub fn edit(text: &str, from: &str, to: &str) -> String {
    let n = text.matches(from).count();
    assert_eq!(n, 1, "{from:?} occurs {n} times in the base URDF");
    text.replacen(from, to, 1)
}

/// `text` with `extra` inserted just before the closing `</robot>`.
pub fn append(text: &str, extra: &str) -> String {
    edit(text, "</robot>", &format!("{extra}\n</robot>"))
}

/// Writes `text` as `name` into `dir` and returns its path.
pub fn write_urdf(dir: &TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("write the test URDF");
    path
}

/// Writes the task `robot: <urdf>` + `body` as `task.yaml` into `dir` and returns its path;
/// `urdf` is a file of the repository, by its path from the crate root.
pub fn write_task(dir: &TempDir, urdf: &str, body: &str) -> PathBuf {
    let path = dir.path().join("task.yaml");
    let robot = repo_file(urdf).display().to_string();
    std::fs::write(&path, format!("robot: {robot:?}\n{body}")).expect("write the test task");
    path
}

/// A file of the repository, by its path from the crate root.
pub fn repo_file(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// Plans every case of the task `robot: <urdf>` + `body` (written into a temporary directory)
/// with the library, panicking on a case that fails: (case name, plan).
pub fn plan_task_cases(urdf: &str, body: &str) -> Vec<(String, wristcross::case::CasePlan)> {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = write_task(&dir, urdf, body);
    let text = std::fs::read_to_string(&path).expect("the task just written");
    let task = wristcross::task::parse_task(&text, &path).expect("a valid task");
    let model = wristcross::kinematics::RobotModel::load(&wristcross::kinematics::LoadOptions {
        tip: task.tip.as_deref(),
        tool_length_m: task.tool_length_m,
        ..wristcross::kinematics::LoadOptions::file(&task.robot)
    })
    .expect("the robot loads");
    task.cases
        .iter()
        .map(|c| {
            let p = wristcross::case::plan_case(&model, &task, c)
                .unwrap_or_else(|e| panic!("{urdf} {}: {e}", c.name));
            (c.name.clone(), p)
        })
        .collect()
}

/// A CSV file as text cells: its header and rows (the outputs the CLI tests read back).
pub struct Csv {
    /// The column names.
    pub header: Vec<String>,
    /// The rows, cell by cell.
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    /// Reads the CSV at `path`.
    pub fn read(path: &Path) -> Csv {
        let mut r =
            csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let header = r.headers().unwrap().iter().map(String::from).collect();
        let rows = r
            .records()
            .map(|x| x.unwrap().iter().map(String::from).collect())
            .collect();
        Csv { header, rows }
    }

    /// The index of column `name`.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }

    /// The number in row `row`, column `name`.
    pub fn num(&self, row: usize, name: &str) -> f64 {
        self.rows[row][self.col(name)].parse().unwrap()
    }
}

/// The names of the files in `dir`, sorted (empty if it does not exist).
#[allow(dead_code)]
pub fn file_names(dir: &std::path::Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut v: Vec<String> = entries
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
