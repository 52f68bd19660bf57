//! Honest diagnostics and outputs a spreadsheet or a script accepts (issue 11): every CSV cell
//! parses as a finite number or is empty, blanks say why, `-` reads a task from standard input
//! and writes CSV to standard output, `compare` refuses a task without the paper's table, a
//! xacro file is told to be expanded first, and the task file's comments state the ranges the
//! tool accepts.

mod common;

use common::{base_urdf, edit, repo_file, wristcross, write_task, write_urdf};
use std::path::Path;
use tempfile::TempDir;
use wristcross::exit_codes;

/// Columns that hold text, not numbers.
const TEXT_COLUMNS: [&str; 14] = [
    "seam",
    "case",
    "status",
    "actual_path",
    "sing_before_kind",
    "sing_after_kind",
    "peak_actual_note",
    "paper_actual_path",
    "error",
    "segment",
    "reason",
    "limit_active",
    "step_end",
    "binding_joint",
];

/// Every cell of every non-text column of the CSV at `path` parses as a finite number or is
/// empty; no cell is `-0`, `inf` or `NaN`; a column uses one format (an exponent in all its
/// numbers or in none). Returns the header and rows.
fn strict(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    for (c, h) in header.iter().enumerate() {
        if TEXT_COLUMNS.contains(&h.as_str()) {
            continue;
        }
        let mut with_e = None;
        for row in &rows {
            let cell = &row[c];
            if cell.is_empty() {
                continue;
            }
            let v: f64 = cell
                .parse()
                .unwrap_or_else(|_| panic!("{}: {h} = {cell:?} is not a number", path.display()));
            assert!(v.is_finite(), "{}: {h} = {cell}", path.display());
            assert!(
                cell != "-0" && !cell.starts_with("-0.0000000000"),
                "{h} = {cell}"
            );
            let e = cell.contains('e');
            assert!(
                with_e.is_none_or(|w| w == e),
                "{}: column {h} mixes formats ({cell})",
                path.display()
            );
            with_e = Some(e);
        }
    }
    (header, rows)
}

fn task(dir: &TempDir, body: &str) -> std::path::PathBuf {
    write_task(dir, "urdf/m710ic50e.urdf", body)
}

#[test]
fn every_csv_cell_is_a_finite_number_or_empty() {
    let dir = TempDir::new().unwrap();
    // a reversal (unbounded peak) and a through path, at a traversal rate within the limits
    let t = task(
        &dir,
        "traversal_rate: 0.08\nwindow: 20\nsample_period: 0.05\ncases:\n  - {deflection: 4}\n  \
         - {deflection: -4}\n",
    );
    let out = dir.path().join("out");
    for cmd in ["analyze", "plan"] {
        wristcross()
            .args([cmd, t.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .assert()
            .code(exit_codes::OK);
    }
    let (h, rows) = strict(&out.join("analysis.csv"));
    // the reversal's peak is unbounded: an empty cell and the reason beside it
    let peak = h.iter().position(|x| x == "peak_actual_c4_per_c9").unwrap();
    let note = h.iter().position(|x| x == "peak_actual_note").unwrap();
    assert_eq!(rows[0][peak], "");
    assert_eq!(rows[0][note], "unbounded (turning point)");
    assert!(!rows[1][peak].is_empty() && rows[1][note].is_empty());
    strict(&out.join("summary.csv"));
    strict(&out.join("defl_4.csv"));
    strict(&out.join("defl_-4.csv"));
    let trace = dir.path().join("trace.csv");
    wristcross()
        .args(["trace", repo_file("urdf/m710ic50e.urdf").to_str().unwrap()])
        .args(["--deflection", "4", "--out", trace.to_str().unwrap()])
        .assert()
        .success();
    strict(&trace);
}

#[test]
fn a_blank_theta9_sing_says_why() {
    // a 1° window: the intercepts at C4/C9 = ±6 lie farther out, so no θ9sing either side
    let dir = TempDir::new().unwrap();
    let t = task(&dir, "window: 1\ncases:\n  - {deflection: -4}\n");
    let out = dir.path().join("out");
    wristcross()
        .args([
            "analyze",
            t.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .assert()
        .code(exit_codes::OK);
    let (h, rows) = strict(&out.join("analysis.csv"));
    for side in ["before", "after"] {
        let v = h
            .iter()
            .position(|x| *x == format!("theta9_sing_{side}_deg"))
            .unwrap();
        let k = h
            .iter()
            .position(|x| *x == format!("sing_{side}_kind"))
            .unwrap();
        assert_eq!(rows[0][v], "");
        assert_eq!(rows[0][k], "no intercept within the window");
    }
}

#[test]
fn a_task_from_standard_input_and_csv_to_standard_output() {
    let text = format!(
        "robot: {:?}\ncases:\n  - {{deflection: -4}}\n",
        repo_file("urdf/m710ic50e.urdf").display().to_string()
    );
    let dir = TempDir::new().unwrap();
    let a = wristcross()
        .current_dir(dir.path())
        .args(["analyze", "-", "--csv", "-"])
        .write_stdin(text)
        .assert()
        .code(exit_codes::OK);
    let stdout = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    let mut r = csv::Reader::from_reader(stdout.as_bytes());
    assert_eq!(r.headers().unwrap().get(0), Some("case"));
    assert_eq!(r.records().count(), 1, "{stdout}");
    // nothing named `-`, and no output directory: the CSV went to standard output
    assert!(!dir.path().join("-").exists());
    assert!(!dir.path().join("out").exists());
}

#[test]
fn compare_refuses_a_task_without_the_papers_table() {
    let dir = TempDir::new().unwrap();
    let t = task(&dir, "cases:\n  - {deflection: -4}\n");
    let a = wristcross()
        .args(["compare", t.to_str().unwrap()])
        .assert()
        .code(exit_codes::BAD_INPUT);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(
        stderr.contains("task.yaml") && stderr.contains("no `reference`"),
        "{stderr}"
    );
    assert!(a.get_output().stdout.is_empty());
}

/// A `tip` the URDF refuses is reported at the task's `tip` line (line 2: `task` writes
/// `robot` on line 1), with the URDF's own reason after it; nothing is written.
#[test]
fn a_tip_the_urdf_refuses_names_the_tasks_line() {
    for (tip, reason) in [
        ("nosuch", "tip link 'nosuch' does not exist"),
        ("link_1", "has 1 moving joints"),
    ] {
        for command in ["analyze", "plan"] {
            let dir = TempDir::new().unwrap();
            let t = task(
                &dir,
                &format!("tip: {tip}\noutput: out\ncases:\n  - {{deflection: -4}}\n"),
            );
            let a = wristcross()
                .args([command, t.to_str().unwrap()])
                .assert()
                .code(exit_codes::BAD_INPUT);
            let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
            assert!(stderr.contains("task.yaml:2:6: tip: "), "{stderr}");
            assert!(
                stderr.contains("m710ic50e.urdf") && stderr.contains(reason),
                "{stderr}"
            );
            assert!(!dir.path().join("out").exists(), "{command} wrote output");
        }
    }
}

#[test]
fn a_xacro_file_is_told_to_run_xacro_first() {
    let dir = TempDir::new().unwrap();
    let by_name = write_urdf(&dir, "robot.urdf.xacro", &base_urdf());
    let macro_text = edit(
        &base_urdf(),
        "<link name=\"tcp\"/>",
        "<link name=\"tcp\"/>\n  <xacro:include filename=\"tool.xacro\"/>",
    );
    let by_element = write_urdf(&dir, "robot.urdf", &macro_text);
    for (path, what) in [
        (&by_name, "name ends in .xacro"),
        (&by_element, "<xacro:include> element at line"),
    ] {
        let a = wristcross()
            .args(["inspect", path.to_str().unwrap()])
            .assert()
            .code(exit_codes::BAD_INPUT);
        let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
        assert!(
            stderr.contains("run xacro first") && stderr.contains(what),
            "{stderr}"
        );
    }
}

#[test]
fn the_task_comments_state_the_order_range_the_tool_accepts() {
    // the commented example says `integer 4..=24`; both ends are accepted, one beyond each is not
    let text = std::fs::read_to_string(repo_file("tasks/table2_ma1400.yaml")).unwrap();
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("#   order"))
        .unwrap();
    assert!(line.contains("integer 4..=24"), "{line}");
    let dir = TempDir::new().unwrap();
    for (order, ok) in [(3, false), (4, true), (24, true), (25, false)] {
        let t = task(
            &dir,
            &format!("order: {order}\ncases:\n  - {{deflection: -4}}\n"),
        );
        let out = dir.path().join(format!("o{order}"));
        let a = wristcross()
            .args([
                "analyze",
                t.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .assert();
        let code = a.get_output().status.code();
        if ok {
            assert_ne!(code, Some(exit_codes::BAD_INPUT), "order {order}");
        } else {
            assert_eq!(code, Some(exit_codes::BAD_INPUT), "order {order}");
        }
    }
}

#[test]
fn inspect_shows_the_whole_loop() {
    let urdf = repo_file("urdf/ma1400.urdf");
    let a = wristcross()
        .args(["inspect", urdf.to_str().unwrap(), "--deflection", "-8"])
        .assert()
        .code(exit_codes::OK);
    let text = String::from_utf8_lossy(&a.get_output().stdout).into_owned();
    // joint origins and axes as written in the URDF, with the limits
    let j6 = text.lines().find(|l| l.contains("joint_6_t ")).unwrap();
    assert!(
        j6.contains("-0.045 0 0 / 0 0 0") && j6.contains("0 1 0"),
        "{j6}"
    );
    assert!(j6.contains("-200.0 .. 200.0, 10.647"), "{j6}");
    assert!(
        text.contains("virtual joints at the reference posture"),
        "{text}"
    );
    // the same as JSON: joints 7 and 8 through the TCP, joint 9 through the pivot 0.3 m out
    // along the desired tool axis (joint 8) and normal to it
    let a = wristcross()
        .args([
            "inspect",
            urdf.to_str().unwrap(),
            "--deflection",
            "-8",
            "--json",
        ])
        .assert()
        .code(exit_codes::OK);
    let v: serde_json::Value = serde_json::from_slice(&a.get_output().stdout).unwrap();
    let joints = v["virtual_loop"]["joints"].as_array().unwrap();
    let vec3 = |j: &serde_json::Value, k: &str| -> nalgebra::Vector3<f64> {
        let a = j[k].as_array().unwrap();
        nalgebra::Vector3::new(
            a[0].as_f64().unwrap(),
            a[1].as_f64().unwrap(),
            a[2].as_f64().unwrap(),
        )
    };
    let tcp = vec3(&v, "tcp_at_zero_m");
    assert!((vec3(&joints[0], "point_m") - tcp).norm() < 1e-9);
    assert!((vec3(&joints[1], "point_m") - tcp).norm() < 1e-9);
    let pivot = vec3(&joints[2], "point_m");
    let tool = vec3(&joints[1], "axis");
    assert!((pivot - (tcp + 0.3 * tool)).norm() < 1e-9, "pivot {pivot}");
    assert!(vec3(&joints[2], "axis").dot(&tool).abs() < 1e-9);
    // the desired tool axis is the tool's at the reference, tilted by the deflection
    let at_zero = vec3(&v, "tool_direction_at_zero");
    let tilt = tool.dot(&at_zero).clamp(-1.0, 1.0).acos().to_degrees();
    assert!((tilt - 8.0).abs() < 1e-9, "{tilt}");
}

#[test]
fn the_same_inputs_give_byte_identical_outputs_unless_timings_are_asked_for() {
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\nwindow: 10\nsample_period: 0.05\ncases:\n  - {deflection: 4}\n",
    );
    let run = |cmd: &str, out: &str, extra: &[&str]| {
        let out = dir.path().join(out);
        wristcross()
            .args([cmd, t.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .args(extra)
            .assert()
            .code(exit_codes::OK);
        out
    };
    for (cmd, file) in [("analyze", "analysis.csv"), ("plan", "summary.csv")] {
        let a = std::fs::read(run(cmd, "a", &[]).join(file)).unwrap();
        let b = std::fs::read(run(cmd, "b", &[]).join(file)).unwrap();
        assert_eq!(a, b, "{cmd}: two runs differ");
        let (h, rows) = strict(&run(cmd, "c", &["--timings"]).join(file));
        let t0 = h.iter().position(|x| x.starts_with("time_")).unwrap();
        assert!(!rows[0][t0].is_empty(), "{cmd} --timings reports the times");
        let (_, rows) = strict(&dir.path().join("a").join(file));
        assert!(rows[0][t0].is_empty(), "{cmd}: times only with --timings");
    }
}

#[test]
fn numbers_beyond_the_method_are_refused_not_carried_into_nan() {
    // an absurd adjusted-path ratio is refused as bad input
    let a = wristcross()
        .args(["trace", repo_file("urdf/ma1400.urdf").to_str().unwrap()])
        .args([
            "--deflection",
            "2",
            "--path",
            "adjusted",
            "--ratio",
            "1e308",
        ])
        .assert()
        .code(exit_codes::BAD_INPUT);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(stderr.contains("--ratio: 1e308"), "{stderr}");
    // a deflection the series cannot carry: the least-maximum search's steps shrink, and the
    // case fails at the first one below the 1e-10 floor, with that said, before any number
    // stops being finite (it once crept on until the angles were NaN); no NaN reaches the
    // outputs
    let dir = TempDir::new().unwrap();
    let path = write_task(
        &dir,
        "urdf/ma1400.urdf",
        "tilt_about: pivot\ncases:\n  - {deflection: -80}\n",
    );
    let out = dir.path().join("out");
    let a = wristcross()
        .args([
            "analyze",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .assert()
        .code(exit_codes::CASES_FAILED);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(
        stderr.contains("least-maximum deviation")
            && stderr.contains("the series allows only a step of"),
        "{stderr}"
    );
    let (_, rows) = strict(&out.join("analysis.csv"));
    assert_eq!(rows.len(), 1);
    let text = std::fs::read_to_string(out.join("analysis.csv")).unwrap();
    assert!(!text.to_lowercase().contains("nan"), "{text}");
}

#[test]
fn a_sample_period_too_short_for_the_trajectory_is_a_clear_failure() {
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\nsample_period: 1e-9\ncases:\n  - {deflection: -4}\n",
    );
    let out = dir.path().join("out");
    // refused with the task, since its C9 is known (issue 25; before, the case failed)
    let a = wristcross()
        .args(["plan", t.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .assert()
        .code(exit_codes::BAD_INPUT);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(
        stderr.contains("choose a longer `sample_period`"),
        "{stderr}"
    );
}
