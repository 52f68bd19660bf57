//! `wristcross inspect FILE` on URDFs the method cannot use: each is refused with exit code 2
//! (`exit_codes::BAD_INPUT`), nothing on stdout, and one line on stderr naming the file, the
//! joint or link at fault and what is wrong (the messages of `src/error.rs`), never a panic.
//! Also: the shipped models are classified as documented, vendor clutter is ignored, and the
//! help texts work.

mod common;

use common::{append, base_urdf, edit, repo_file, wristcross, write_urdf};
use predicates::prelude::*;
use std::path::Path;
use tempfile::TempDir;
use wristcross::exit_codes;

/// Runs `wristcross inspect PATH ARGS…` and checks the refusal: exit code 2, stdout empty,
/// stderr naming the file and holding every one of `expected`, no panic or backtrace.
/// Returns stderr for further checks.
fn refused(path: &Path, args: &[&str], expected: &[&str]) -> String {
    let mut assert = wristcross()
        .arg("inspect")
        .arg(path)
        .args(args)
        .assert()
        .code(exit_codes::BAD_INPUT)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains(path.display().to_string()))
        .stderr(predicate::str::starts_with("error: "))
        .stderr(predicate::str::contains("panicked").not())
        .stderr(predicate::str::contains("RUST_BACKTRACE").not())
        .stderr(predicate::str::contains("stack backtrace").not());
    for s in expected {
        assert = assert.stderr(predicate::str::contains(*s));
    }
    String::from_utf8(assert.get_output().stderr.clone()).expect("stderr is UTF-8")
}

/// Writes the base URDF edited by `f` and checks that `inspect` refuses it.
fn refuse_edit(name: &str, f: impl Fn(&str) -> String, expected: &[&str]) -> String {
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, name, &f(&base_urdf()));
    refused(&path, &[], expected)
}

const ONLY_KINDS: &str = "the robot chain may hold only revolute, continuous and fixed joints";

#[test]
fn base_urdf_is_accepted() {
    // The refusals below are due to their edits, not to the base.
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, "base.urdf", &base_urdf());
    wristcross()
        .arg("inspect")
        .arg(&path)
        .assert()
        .code(exit_codes::OK)
        .stderr(predicate::str::is_empty())
        .stdout(predicate::str::contains(
            "offset perpendicular to the joint-5 axis",
        ));
}

#[test]
fn prismatic_joint_in_chain() {
    refuse_edit(
        "prismatic.urdf",
        |t| {
            edit(
                t,
                r#"<joint name="joint_3_u" type="revolute">"#,
                r#"<joint name="joint_3_u" type="prismatic">"#,
            )
        },
        &["joint 'joint_3_u' is prismatic", ONLY_KINDS],
    );
}

#[test]
fn planar_joint_in_chain() {
    refuse_edit(
        "planar.urdf",
        |t| {
            edit(
                t,
                r#"<joint name="joint_4_r" type="revolute">"#,
                r#"<joint name="joint_4_r" type="planar">"#,
            )
        },
        &["joint 'joint_4_r' is planar", ONLY_KINDS],
    );
}

#[test]
fn floating_joint_in_chain() {
    refuse_edit(
        "floating.urdf",
        |t| {
            edit(
                t,
                r#"<joint name="joint_2_l" type="revolute">"#,
                r#"<joint name="joint_2_l" type="floating">"#,
            )
        },
        &["joint 'joint_2_l' is floating", ONLY_KINDS],
    );
}

#[test]
fn mimic_joint_in_chain() {
    refuse_edit(
        "mimic.urdf",
        |t| {
            edit(
                t,
                r#"<child link="link_3_u"/>"#,
                r#"<child link="link_3_u"/>
    <mimic joint="joint_2_l" multiplier="-1" offset="0"/>"#,
            )
        },
        &[
            "joint 'joint_3_u' mimics joint 'joint_2_l'",
            "mimic joints are not supported on the robot chain",
        ],
    );
}

#[test]
fn five_moving_joints() {
    refuse_edit(
        "five.urdf",
        |t| {
            edit(
                t,
                r#"<joint name="joint_6_t" type="revolute">"#,
                r#"<joint name="joint_6_t" type="fixed">"#,
            )
        },
        &[
            "the chain from link 'base_link' to link 'tcp' has 5 moving joints \
             (joint_1_s, joint_2_l, joint_3_u, joint_4_r, joint_5_b)",
            "the method needs exactly 6",
        ],
    );
}

#[test]
fn seven_moving_joints() {
    refuse_edit(
        "seven.urdf",
        |t| {
            let t = edit(
                t,
                r#"<parent link="link_6_t"/>"#,
                r#"<parent link="link_7"/>"#,
            );
            append(
                &t,
                r#"  <link name="link_7"/>
  <joint name="joint_7" type="revolute">
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
    <parent link="link_6_t"/>
    <child link="link_7"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="0" velocity="1"/>
  </joint>"#,
            )
        },
        &[
            "the chain from link 'base_link' to link 'tcp' has 7 moving joints \
             (joint_1_s, joint_2_l, joint_3_u, joint_4_r, joint_5_b, joint_6_t, joint_7)",
            "the method needs exactly 6",
        ],
    );
}

#[test]
fn tip_link_that_does_not_exist() {
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, "tip.urdf", &base_urdf());
    refused(
        &path,
        &["--tip", "flange"],
        &[
            "tip link 'flange' does not exist",
            "(links: base_link, link_1_s, link_2_l, link_3_u, link_4_r, link_5_b, link_6_t, tcp)",
        ],
    );
}

#[test]
fn cycle_among_side_links() {
    // Two links each the child of the other, beside a chain with a proper root.
    let stderr = refuse_edit(
        "cycle.urdf",
        |t| {
            append(
                t,
                r#"  <link name="loop_a"/>
  <link name="loop_b"/>
  <joint name="loop_ab" type="fixed">
    <parent link="loop_a"/>
    <child link="loop_b"/>
  </joint>
  <joint name="loop_ba" type="fixed">
    <parent link="loop_b"/>
    <child link="loop_a"/>
  </joint>"#,
            )
        },
        &["the joints form a cycle through link '"],
    );
    assert!(
        stderr.contains("link 'loop_a'") || stderr.contains("link 'loop_b'"),
        "the cycle's link is named: {stderr}"
    );
}

#[test]
fn cycle_through_the_chain() {
    // The root made the child of the tip: the whole chain is a loop.
    let stderr = refuse_edit(
        "cycle_chain.urdf",
        |t| {
            append(
                t,
                r#"  <joint name="close_loop" type="fixed">
    <parent link="tcp"/>
    <child link="base_link"/>
  </joint>"#,
            )
        },
        &["the joints form a cycle through link '"],
    );
    let named = [
        "base_link",
        "link_1_s",
        "link_2_l",
        "link_3_u",
        "link_4_r",
        "link_5_b",
        "link_6_t",
        "tcp",
    ]
    .iter()
    .any(|l| stderr.contains(&format!("link '{l}'")));
    assert!(named, "a link of the cycle is named: {stderr}");
}

#[test]
fn link_with_two_parents() {
    refuse_edit(
        "two_parents.urdf",
        |t| {
            append(
                t,
                r#"  <joint name="extra_joint" type="fixed">
    <parent link="link_1_s"/>
    <child link="link_3_u"/>
  </joint>"#,
            )
        },
        &["link 'link_3_u' has two parents (joints 'joint_3_u' and 'extra_joint')"],
    );
}

#[test]
fn joint_referring_to_an_undefined_link() {
    refuse_edit(
        "unknown_link.urdf",
        |t| edit(t, r#"<child link="tcp"/>"#, r#"<child link="flange"/>"#),
        &["joint 'joint_6_t-tcp' refers to link 'flange', which is not defined"],
    );
}

#[test]
fn malformed_xml_unclosed_element() {
    // `<link name="tcp">` never closed: the XML parser reports improper nesting (it gives no
    // position for this error).
    refuse_edit(
        "unclosed.urdf",
        |t| edit(t, r#"<link name="tcp"/>"#, r#"<link name="tcp">"#),
        &["malformed URDF", "Elements not properly nested"],
    );
}

#[test]
fn malformed_xml_unterminated_tag() {
    // `<link name="tcp"` without `/>`: a parse error with line and column.
    refuse_edit(
        "unterminated.urdf",
        |t| edit(t, r#"<link name="tcp"/>"#, r#"<link name="tcp""#),
        &["malformed URDF", "Parse error; Line: ", "Column: "],
    );
}

#[test]
fn malformed_xml_truncated_file() {
    refuse_edit(
        "truncated.urdf",
        |t| {
            let cut = t.find(r#"<joint name="joint_4_r""#).unwrap();
            t[..cut].to_string()
        },
        &["malformed URDF"],
    );
}

#[test]
fn non_finite_origin_xyz() {
    refuse_edit(
        "nan_origin.urdf",
        |t| {
            edit(
                t,
                r#"<origin xyz="0 0.150 0" rpy="0 0 0"/>"#,
                r#"<origin xyz="nan 0.150 0" rpy="0 0 0"/>"#,
            )
        },
        &["joint 'joint_2_l': origin xyz is not a finite number (NaN 0.15 0)"],
    );
}

#[test]
fn non_finite_axis() {
    refuse_edit(
        "inf_axis.urdf",
        |t| {
            edit(
                t,
                r#"<child link="link_4_r"/>
    <axis xyz="0 1 0"/>"#,
                r#"<child link="link_4_r"/>
    <axis xyz="0 inf 0"/>"#,
            )
        },
        &["joint 'joint_4_r': axis xyz is not a finite number (0 inf 0)"],
    );
}

#[test]
fn non_finite_origin_rpy() {
    refuse_edit(
        "inf_rpy.urdf",
        |t| {
            edit(
                t,
                r#"<origin xyz="0 0.870 0" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 0.870 0" rpy="0 -inf 0"/>"#,
            )
        },
        &["joint 'joint_5_b': origin rpy is not a finite number (0 -inf 0)"],
    );
}

#[test]
fn zero_length_axis() {
    refuse_edit(
        "zero_axis.urdf",
        |t| {
            edit(
                t,
                r#"<child link="link_5_b"/>
    <axis xyz="0 0 1"/>"#,
                r#"<child link="link_5_b"/>
    <axis xyz="0 0 0"/>"#,
            )
        },
        &["joint 'joint_5_b': axis xyz=\"0 0 0\" has zero length"],
    );
}

#[test]
fn missing_file() {
    let dir = TempDir::new().unwrap();
    let path = dir.path().join("no_such_robot.urdf");
    refused(&path, &[], &["cannot read the robot description"]);
}

#[test]
fn tip_off_the_joint6_axis() {
    refuse_edit(
        "off_axis.urdf",
        |t| {
            edit(
                t,
                r#"<origin xyz="0 0.550 0" rpy="-1.5707963267948966 0 0"/>"#,
                r#"<origin xyz="0.010 0.550 0" rpy="-1.5707963267948966 0 0"/>"#,
            )
        },
        &[
            "the tip link 'tcp' origin is 0.010000 m off the joint-6 axis",
            "the method needs the tool contact point on that axis",
        ],
    );
}

#[test]
fn negative_and_nan_tool_length() {
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, "tool.urdf", &base_urdf());
    refused(
        &path,
        &["--tool-length=-0.1"],
        &["tool length -0.1 m is not a finite number"],
    );
    refused(
        &path,
        &["--tool-length", "nan"],
        &["tool length NaN m is not a finite number"],
    );
}

// ---- accepted inputs ----------------------------------------------------------------------

fn inspect_ok(relative: &str, args: &[&str]) -> String {
    let out = wristcross()
        .arg("inspect")
        .arg(repo_file(relative))
        .args(args)
        .assert()
        .code(exit_codes::OK)
        .stderr(predicate::str::is_empty());
    String::from_utf8(out.get_output().stdout.clone()).expect("stdout is UTF-8")
}

#[test]
fn ma1400_offset_perpendicular_to_joint5() {
    let out = inspect_ok("urdf/ma1400.urdf", &[]);
    assert!(
        out.contains("offset perpendicular to the joint-5 axis"),
        "{out}"
    );
    assert!(out.contains("offset       0.045000 m"), "{out}");
}

#[test]
fn m710ic50e_offset_along_joint5() {
    let out = inspect_ok("urdf/m710ic50e.urdf", &[]);
    assert!(out.contains("offset along the joint-5 axis"), "{out}");
    assert!(out.contains("offset       0.170000 m"), "{out}");
}

#[test]
fn ros_industrial_m710ic50_spherical_with_tool() {
    let out = inspect_ok(
        "tests/data/fanuc_m710ic50.urdf",
        &["--tool-length", "0.375"],
    );
    assert!(out.contains("spherical"), "{out}");
    // 0.175 m from the wrist point to the flange (tool0) plus the 0.375 m tool
    assert!(
        out.contains("tool         0.550000 m from the wrist point on the joint-6 axis"),
        "{out}"
    );
    assert!(out.contains("(0.375000 m beyond the tip link)"), "{out}");
}

#[test]
fn ros_industrial_m710ic50_json() {
    let out = inspect_ok(
        "tests/data/fanuc_m710ic50.urdf",
        &["--tool-length", "0.375", "--json"],
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("--json prints JSON");
    assert_eq!(v["wrist"]["class"], "spherical", "{v}");
    assert_eq!(v["tip_link"], "tool0");
    assert_eq!(v["root_link"], "base_link");
    let tool = v["wrist"]["tool_length_m"].as_f64().unwrap();
    assert!((tool - 0.55).abs() < 1e-9, "tool length {tool}");
    assert!((v["tool_length_m"].as_f64().unwrap() - 0.55).abs() < 1e-9);
    assert!((v["tool_beyond_tip_m"].as_f64().unwrap() - 0.375).abs() < 1e-12);
    assert!(v["wrist"]["offset_m"].as_f64().unwrap() < 1e-9);
    // only the six moving joints and the flange's fixed joint: the side branch `base` is not in
    // the chain
    let chain = v["chain"].as_array().unwrap();
    assert_eq!(chain.len(), 7, "{v}");
    assert!(chain.iter().all(|j| j["child"] != "base"));
}

#[test]
fn vendor_clutter_is_ignored() {
    // Comments, a <transmission>, a <gazebo> element, a robot-level material, mesh geometry
    // naming a package:// file that does not exist, and a side branch (with a moving joint) off
    // the chain: none of it stops the chain from loading.
    let t = base_urdf();
    let t = edit(
        &t,
        r#"<link name="link_1_s"/>"#,
        r#"<!-- the turret; its mesh is not shipped -->
  <link name="link_1_s">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://no_such_support/meshes/ma1400/visual/link_1_s.stl"/>
      </geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://no_such_support/meshes/ma1400/collision/link_1_s.stl" scale="0.001 0.001 0.001"/>
      </geometry>
    </collision>
  </link>"#,
    );
    let t = edit(
        &t,
        r#"<joint name="joint_2_l" type="revolute">"#,
        r#"<joint name="joint_2_l" type="revolute">
    <!-- the lower arm -->"#,
    );
    let t = append(
        &t,
        r#"  <material name="blue"><color rgba="0 0 0.8 1"/></material>
  <!-- a camera on the upper arm: a side branch with its own moving joint -->
  <link name="camera_mount"/>
  <link name="camera"/>
  <joint name="camera_pan" type="revolute">
    <origin xyz="0.1 0 0.2" rpy="0 0 0"/>
    <parent link="link_3_u"/>
    <child link="camera_mount"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/>
  </joint>
  <joint name="camera_fixed" type="fixed">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="camera_mount"/>
    <child link="camera"/>
  </joint>
  <transmission name="trans_joint_1_s">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_1_s">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_1">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <gazebo reference="link_1_s">
    <material>Gazebo/Blue</material>
  </gazebo>"#,
    );
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, "cluttered.urdf", &t);
    wristcross()
        .arg("inspect")
        .arg(&path)
        .assert()
        .code(exit_codes::OK)
        .stderr(predicate::str::is_empty())
        .stdout(predicate::str::contains("chain        base_link -> tcp"))
        .stdout(predicate::str::contains(
            "offset perpendicular to the joint-5 axis",
        ))
        .stdout(predicate::str::contains("offset       0.045000 m"))
        .stdout(predicate::str::contains("camera").not());
}

#[test]
fn unsupported_joints_off_the_chain_are_ignored() {
    // Prismatic, floating and mimic joints on a side branch do not touch the 6R chain.
    let t = append(
        &base_urdf(),
        r#"  <link name="slide"/>
  <link name="slide_follower"/>
  <link name="hose"/>
  <joint name="slide_joint" type="prismatic">
    <parent link="link_3_u"/>
    <child link="slide"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" effort="0" velocity="1"/>
  </joint>
  <joint name="slide_mimic" type="revolute">
    <parent link="slide"/>
    <child link="slide_follower"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/>
    <mimic joint="joint_3_u" multiplier="2" offset="0.1"/>
  </joint>
  <joint name="hose_joint" type="floating">
    <parent link="link_1_s"/>
    <child link="hose"/>
  </joint>"#,
    );
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, "side_kinds.urdf", &t);
    wristcross()
        .arg("inspect")
        .arg(&path)
        .assert()
        .code(exit_codes::OK)
        .stderr(predicate::str::is_empty())
        .stdout(predicate::str::contains("chain        base_link -> tcp"))
        .stdout(predicate::str::contains("offset       0.045000 m"));
}

// ---- help --------------------------------------------------------------------------------

#[test]
fn top_level_help() {
    wristcross()
        .arg("--help")
        .assert()
        .code(exit_codes::OK)
        .stdout(predicate::str::contains("inspect"))
        .stdout(predicate::str::contains("Usage"));
}

#[test]
fn inspect_help() {
    wristcross()
        .args(["inspect", "--help"])
        .assert()
        .code(exit_codes::OK)
        .stdout(predicate::str::contains("--tip"))
        .stdout(predicate::str::contains("--tool-length"))
        .stdout(predicate::str::contains("--json"));
}

#[test]
fn revolute_joint_without_limit() {
    refuse_edit(
        "no_limit.urdf",
        |t| {
            edit(
                t,
                r#"<limit lower="-0.7853982" upper="3.1415927" effort="0" velocity="7.1558499"/>"#,
                "",
            )
        },
        &["joint 'joint_5_b' is revolute with no <limit lower upper>"],
    );
}

#[test]
fn duplicate_joint_and_link_names() {
    // a second joint named like the first: the trajectory CSV would get two columns of one name
    refuse_edit(
        "dup_joint.urdf",
        |t| {
            edit(
                t,
                r#"<joint name="joint_2_l" type="revolute">"#,
                r#"<joint name="joint_1_s" type="revolute">"#,
            )
        },
        &["two joints are named 'joint_1_s'"],
    );
    refuse_edit(
        "dup_link.urdf",
        |t| append(t, r#"<link name="link_3_u"/>"#),
        &["two links are named 'link_3_u'"],
    );
}

#[test]
fn inverted_limits_and_negative_velocity() {
    refuse_edit(
        "inverted.urdf",
        |t| {
            edit(
                t,
                r#"<limit lower="-2.6179939" upper="2.6179939" effort="0" velocity="7.1558499"/>"#,
                r#"<limit lower="2.6179939" upper="-2.6179939" effort="0" velocity="7.1558499"/>"#,
            )
        },
        &[
            "joint 'joint_4_r'",
            "limit lower (2.6179939) is above upper (-2.6179939)",
        ],
    );
    refuse_edit(
        "negative_velocity.urdf",
        |t| {
            edit(
                t,
                r#"<limit lower="-2.6179939" upper="2.6179939" effort="0" velocity="7.1558499"/>"#,
                r#"<limit lower="-2.6179939" upper="2.6179939" effort="0" velocity="-7.1558499"/>"#,
            )
        },
        &[
            "joint 'joint_4_r'",
            "limit velocity (-7.1558499) is negative",
        ],
    );
}

#[test]
fn a_root_element_other_than_robot() {
    refuse_edit(
        "not_a_robot.urdf",
        |t| {
            edit(
                t,
                "<robot name=\"motoman_ma1400\">",
                "<world name=\"cell\">",
            )
            .replace("</robot>", "</world>")
        },
        &["the root element is <world>, not <robot>"],
    );
}

#[test]
fn huge_numbers_are_not_the_geometry_of_a_robot() {
    // finite but huge numbers would overflow into NaN later: refused after loading
    refuse_edit(
        "huge_origin.urdf",
        |t| {
            edit(
                t,
                r#"<origin xyz="0 0 0.760" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 0 1e300" rpy="0 0 0"/>"#,
            )
        },
        &[
            "the axis of joint 'joint_3_u' lies",
            "not the geometry of a robot",
        ],
    );
    // an axis with huge components (`0 1e300 1e300`) is no longer refused: it is a direction,
    // normalised without overflow (DESIGN 17.3; tests/fuzz_inputs.rs)
    let dir = TempDir::new().unwrap();
    let path = write_urdf(&dir, "base.urdf", &base_urdf());
    refused(
        &path,
        &["--tool-length", "1e308"],
        &["the TCP lies", "not the geometry of a robot"],
    );
}
