//! `wristcross analyze TASK --out DIR`: malformed tasks are refused with exit code 2
//! (`exit_codes::BAD_INPUT`), one `error: ` line naming the task file and the field (the
//! messages of `src/task/`), and nothing written; a tool off the joint-6 axis is refused; the
//! paper's tasks run and write `analysis.csv` in the documented format; one failing case does not
//! lose the others (exit code 1); the spherical wrist of Section 3.2 behaves as the paper says;
//! help and unwritable outputs.

mod common;

use common::{edit, repo_file, wristcross, write_urdf};
use predicates::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use tempfile::TempDir;
use wristcross::exit_codes;

/// The MA1400 model, as an absolute path (tasks written into a temporary directory name it so).
fn ma1400() -> PathBuf {
    repo_file("urdf/ma1400.urdf")
}

/// `robot: "<absolute path of the MA1400>"` and a newline (line 1 of every task built here).
fn robot_line() -> String {
    format!("robot: {:?}\n", ma1400().display().to_string())
}

/// Writes `text` as `name` into `dir` and returns its path.
fn write_task(dir: &TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("write the test task");
    path
}

/// Runs `wristcross analyze TASK --out <fresh tempdir>/out` and checks the refusal: exit code 2,
/// nothing on stdout, stderr starting with `error: `, naming the task file and holding every one
/// of `expected`, no panic; the output directory is not created. Returns stderr.
fn refused(task: &Path, expected: &[&str]) -> String {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("out");
    let assert = wristcross()
        .arg("analyze")
        .arg(task)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(exit_codes::BAD_INPUT)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::starts_with("error: "))
        .stderr(predicate::str::contains(task.display().to_string()))
        .stderr(predicate::str::contains("panicked").not())
        .stderr(predicate::str::contains("RUST_BACKTRACE").not());
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    for part in expected {
        assert!(
            stderr.contains(part),
            "{}: {part:?} missing from stderr: {stderr}",
            task.display()
        );
    }
    assert!(
        !out.exists(),
        "{}: the output directory was created although the task was refused",
        task.display()
    );
    stderr
}

/// Writes `text` as a task into a fresh temporary directory and checks its refusal; `position`
/// is the `line:column` the message must carry (after the file name), if any.
fn refused_text(text: &str, position: Option<&str>, expected: &[&str]) -> String {
    let dir = TempDir::new().unwrap();
    let task = write_task(&dir, "task.yaml", text);
    let stderr = refused(&task, expected);
    if let Some(p) = position {
        let located = format!("error: {}:{p}: ", task.display());
        assert!(
            stderr.starts_with(&located),
            "{located:?} missing from stderr: {stderr}"
        );
    }
    stderr
}

/// A parsed CSV: the header and one map from column name to value per row.
struct Csv {
    header: Vec<String>,
    rows: Vec<HashMap<String, String>>,
}

fn read_csv(path: &Path) -> Csv {
    let mut rdr = csv::Reader::from_path(path)
        .unwrap_or_else(|e| panic!("{}: cannot read: {e}", path.display()));
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows = rdr
        .records()
        .map(|r| {
            let r = r.unwrap();
            assert_eq!(r.len(), header.len(), "{}: ragged row", path.display());
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect();
    Csv { header, rows }
}

/// Runs `wristcross analyze TASK --out OUT`, expecting `code`; returns (stdout, stderr).
fn run_analyze(task: &Path, out: &Path, code: i32) -> (String, String) {
    let assert = wristcross()
        .arg("analyze")
        .arg(task)
        .arg("--out")
        .arg(out)
        .assert()
        .code(code)
        .stderr(predicate::str::contains("panicked").not());
    let o = assert.get_output();
    (
        String::from_utf8(o.stdout.clone()).unwrap(),
        String::from_utf8(o.stderr.clone()).unwrap(),
    )
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|e| panic!("{column} = {:?} in {row:?}: {e}", row[column]))
}

// ---- 1. malformed tasks --------------------------------------------------------------------

#[test]
fn shipped_bad_tasks_are_refused() {
    // Per file: the `line:column` of the fault and what the message must name (the field, or
    // for a syntax error the parser's reason).
    let expected: HashMap<&str, (&str, Vec<&str>)> = [
        (
            "bad_syntax.yaml",
            ("5:5", vec!["did not find expected ',' or '}'"]),
        ),
        ("unknown_key.yaml", ("3:1", vec!["unknown field `pivott`"])),
        (
            "wrong_type.yaml",
            ("5:17", vec!["cases[1].deflection", "invalid type"]),
        ),
        ("non_finite.yaml", ("3:8", vec!["pivot", "not a finite"])),
        (
            "out_of_range.yaml",
            ("5:17", vec!["cases[1].deflection", "90°", "out of range"]),
        ),
        (
            "missing_robot.yaml",
            ("2:8", vec!["robot", "does not exist"]),
        ),
        (
            "cases_and_sweep.yaml",
            ("5:8", vec!["cases, sweep", "both"]),
        ),
        (
            "bad_sweep_step.yaml",
            ("6:9", vec!["sweep.step", "runs away"]),
        ),
        (
            "duplicate_name.yaml",
            ("6:28", vec!["cases[1].name", "'row_1'", "unique"]),
        ),
        ("bad_name.yaml", ("5:11", vec!["cases[0].name", "'row 1'"])),
    ]
    .into_iter()
    .collect();
    let dir = repo_file("tests/data/tasks");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("yaml") {
            continue;
        }
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let (position, parts) = expected
            .get(name.as_str())
            .unwrap_or_else(|| panic!("{name}: a new bad task; add its expected refusal here"));
        let stderr = refused(&path, parts);
        let located = format!("error: {}:{position}: ", path.display());
        assert!(
            stderr.starts_with(&located),
            "{located:?} missing from stderr: {stderr}"
        );
        seen += 1;
    }
    assert_eq!(seen, expected.len(), "every expected file is in {dir:?}");
}

#[test]
fn bad_yaml_syntax() {
    // `name` on line 4 is indented deeper than the `-` of its list item on line 3 but less
    // than the item's `deflection`: neither a new item nor a key of this one.
    let text = format!("{}cases:\n  - deflection: -8\n   name: a\n", robot_line());
    refused_text(
        &text,
        Some("4:4"),
        &["did not find expected '-' indicator", "block collection"],
    );
}

#[test]
fn unknown_key() {
    let text = format!("{}windw: 30\ncases:\n  - deflection: -8\n", robot_line());
    refused_text(
        &text,
        Some("2:1"),
        &["unknown field `windw`", "expected one of", "`window`"],
    );
}

#[test]
fn wrong_type() {
    let text = format!("{}pivot: far\ncases:\n  - deflection: -8\n", robot_line());
    refused_text(&text, Some("2:8"), &["pivot", "invalid type", "\"far\""]);
}

#[test]
fn non_finite_number() {
    let text = format!(
        "{}tool_length: .nan\ncases:\n  - deflection: -8\n",
        robot_line()
    );
    refused_text(
        &text,
        Some("2:14"),
        &["tool_length", "NaN is not a finite number"],
    );
}

#[test]
fn order_out_of_range() {
    let text = format!("{}order: 25\ncases:\n  - deflection: -8\n", robot_line());
    refused_text(
        &text,
        Some("2:8"),
        &["order", "25 is out of range", "4 to 24"],
    );
}

#[test]
fn window_out_of_range() {
    let text = format!("{}window: 0\ncases:\n  - deflection: -8\n", robot_line());
    refused_text(
        &text,
        Some("2:9"),
        &["window", "0° is out of range", "> 0°"],
    );
}

#[test]
fn missing_robot_file() {
    let dir = TempDir::new().unwrap();
    let robot = dir.path().join("no_such_robot.urdf");
    let text = format!(
        "robot: {:?}\ncases:\n  - deflection: -8\n",
        robot.display().to_string()
    );
    let task = write_task(&dir, "task.yaml", &text);
    refused(
        &task,
        &[
            "robot",
            &format!("{} does not exist", robot.display()),
            "an absolute path",
        ],
    );
}

#[test]
fn zero_limit() {
    let text = format!(
        "{}rate_limit: 0\ncases:\n  - deflection: -8\n",
        robot_line()
    );
    refused_text(
        &text,
        Some("2:13"),
        &["rate_limit", "0 is out of range", "> 0"],
    );
}

#[test]
fn negative_limit() {
    let text = format!(
        "{}cases:\n  - deflection: -8\n    acceleration_limit: -5000\n",
        robot_line()
    );
    refused_text(
        &text,
        Some("4:25"),
        &[
            "cases[0].acceleration_limit",
            "-5000 rad/s² is out of range",
        ],
    );
}

#[test]
fn sweep_step_zero() {
    let text = format!("{}sweep: {{from: -16, to: 16, step: 0}}\n", robot_line());
    refused_text(&text, Some("2:34"), &["sweep.step", "must not be zero"]);
}

#[test]
fn sweep_step_of_the_wrong_sign() {
    let text = format!(
        "{}sweep:\n  from: 16\n  to: -16\n  step: 0.5\n",
        robot_line()
    );
    refused_text(
        &text,
        Some("5:9"),
        &["sweep.step", "runs away from `to`", "step < 0"],
    );
}

// ---- 2. tool off the joint-6 axis ----------------------------------------------------------

#[test]
fn tool_off_the_joint_6_axis_is_refused() {
    let dir = TempDir::new().unwrap();
    // The tcp link moved 0.010 m along x, across the joint-6 axis (y at the zero posture).
    let moved = edit(
        &std::fs::read_to_string(ma1400()).unwrap(),
        r#"<origin xyz="0 0.550 0" rpy="-1.5707963267948966 0 0"/>"#,
        r#"<origin xyz="0.010 0.550 0" rpy="-1.5707963267948966 0 0"/>"#,
    );
    let robot = write_urdf(&dir, "ma1400_off_axis.urdf", &moved);
    let task = write_task(
        &dir,
        "task.yaml",
        &format!(
            "robot: {:?}\ncases:\n  - deflection: -8\n",
            robot.display().to_string()
        ),
    );
    let out = dir.path().join("out");
    wristcross()
        .arg("analyze")
        .arg(&task)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(exit_codes::BAD_INPUT)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::starts_with("error: "))
        .stderr(predicate::str::contains(robot.display().to_string()))
        .stderr(predicate::str::contains("off the joint-6 axis"))
        .stderr(predicate::str::contains("0.010000 m"))
        .stderr(predicate::str::contains("panicked").not());
    assert!(!out.exists(), "nothing is written for a refused robot");
}

// ---- 3. Table 3 and the CSV format ---------------------------------------------------------

/// The columns of `analysis.csv`, in order: `analyze_table` in `src/commands/analyze.rs`.
const ANALYSIS_COLUMNS: [&str; 32] = [
    "case",
    "deflection_deg",
    "status",
    "deviation_deg",
    "actual_path",
    "theta9_ref_deg",
    "theta4_ref_deg",
    "theta9_sing_before_deg",
    "sing_before_kind",
    "theta9_sing_after_deg",
    "sing_after_kind",
    "peak_actual_c4_per_c9",
    "peak_actual_note",
    "limit_c4_per_c9_halving_rule",
    "min_sigma_actual_path",
    "model_d0_deg",
    "model_dc_deg",
    "model_ds_deg",
    "model_rms_deg",
    "model_theta4_offset_deg",
    "model_max_real_roots",
    "traced_max_branches",
    "model_agreement_fraction",
    "paper_deviation_deg",
    "paper_actual_path",
    "paper_limit_c4_per_c9",
    "time_locate_ms",
    "time_least_max_ms",
    "time_actual_path_ms",
    "time_singularities_ms",
    "time_model_ms",
    "error",
];

/// The columns of [`ANALYSIS_COLUMNS`] without a unit: names, classes, kinds, counts, the
/// dimensionless ratio C4/C9 and σ_min, and the error text.
const UNITLESS_COLUMNS: [&str; 14] = [
    "case",
    "status",
    "actual_path",
    "sing_before_kind",
    "sing_after_kind",
    "peak_actual_c4_per_c9",
    "peak_actual_note",
    "limit_c4_per_c9_halving_rule",
    "min_sigma_actual_path",
    "model_max_real_roots",
    "traced_max_branches",
    "paper_actual_path",
    "paper_limit_c4_per_c9",
    "error",
];

/// Unit suffixes of CSV column names.
const UNIT_SUFFIXES: [&str; 8] = [
    "_deg",
    "_rad",
    "_ms",
    "_s",
    "_m",
    "_um",
    "_udeg",
    "_fraction",
];

#[test]
fn table3_runs_and_writes_the_csv() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("t3");
    let (stdout, stderr) = run_analyze(
        &repo_file("tasks/table3_m710ic50e.yaml"),
        &out,
        exit_codes::OK,
    );
    let csv_path = out.join("analysis.csv");
    assert!(
        stderr.contains(&format!("wrote {}", csv_path.display())),
        "{stderr}"
    );

    // The CSV: the documented columns, every one with a unit or known to have none.
    let csv = read_csv(&csv_path);
    assert_eq!(csv.header, ANALYSIS_COLUMNS, "analysis.csv header (golden)");
    for h in &csv.header {
        assert!(
            UNIT_SUFFIXES.iter().any(|s| h.ends_with(s)) || UNITLESS_COLUMNS.contains(&h.as_str()),
            "column {h:?} carries no unit and is not a known unitless column"
        );
    }
    assert_eq!(csv.rows.len(), 13, "one row per case of Table 3");
    for (i, row) in csv.rows.iter().enumerate() {
        assert_eq!(row["case"], format!("t3_r{:02}", i + 1));
        assert_eq!(row["status"], "ok", "{row:?}");
        assert_eq!(row["error"], "", "{row:?}");
    }

    // stdout: a header line and one line per case, the paper's class beside ours.
    let paper = read_csv(&repo_file("tests/data/table3_m710ic50e.csv"));
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 14, "header + 13 cases:\n{stdout}");
    assert!(lines[0].starts_with("case"), "{}", lines[0]);
    // the paper's columns under headers of their own, each once
    for h in ["p.dev°", "p.class", "p.limit"] {
        assert_eq!(lines[0].matches(h).count(), 1, "{}", lines[0]);
    }
    for (i, (line, (row, paper_row))) in lines[1..]
        .iter()
        .zip(csv.rows.iter().zip(&paper.rows))
        .enumerate()
    {
        let name = format!("t3_r{:02}", i + 1);
        assert!(line.starts_with(&name), "{line}");
        assert!(line.contains(&row["actual_path"]), "ours missing: {line}");
        assert!(
            line.contains(&paper_row["actual_path"]),
            "paper's class {:?} missing: {line}",
            paper_row["actual_path"]
        );
        assert_eq!(row["paper_actual_path"], paper_row["actual_path"], "{name}");
    }
    let r08 = lines
        .iter()
        .find(|l| l.starts_with("t3_r08"))
        .expect("row t3_r08");
    assert_eq!(
        r08.matches("Reversal").count(),
        2,
        "ours and the paper's: {r08}"
    );
}

#[test]
fn table2_runs() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("t2");
    run_analyze(&repo_file("tasks/table2_ma1400.yaml"), &out, exit_codes::OK);
    let csv = read_csv(&out.join("analysis.csv"));
    assert_eq!(csv.rows.len(), 16);
    assert!(csv.rows.iter().all(|r| r["status"] == "ok"));
}

// ---- 4. one failing case -------------------------------------------------------------------

#[test]
fn a_failing_case_does_not_lose_the_others() {
    // On the MA1400 (tcp tilt) δ = −45° turns the tool about ω7 = ω6 × ω5 so that the wrist
    // rises by 0.55·sin 45° = 0.39 m: the joint-5 point would have to lie ≈ 1.71 m from the
    // shoulder (joint 2) already at θ9 = 0, and ≈ 1.8 m at the end of the default ±30° θ9
    // window, beyond the arm's reach of 0.760 + |(0.870, 0.220)| = 1.657 m. The actual path
    // (θ7 = 0) does not exist there: following it, the arm stretches into its elbow singularity
    // and the analysis fails with "the passive joints 1, 2, 3, 4, 5, 6 are singular". (Measured:
    // failures start between −26° and −27° at the window's end, where this estimate puts the
    // reach limit.) δ = ±8° lower or barely move the wrist and succeed, and +45° (wrist lowered)
    // succeeds too, so it is reach, not the size of the deflection.
    let dir = TempDir::new().unwrap();
    let task = write_task(
        &dir,
        "task.yaml",
        &format!(
            "{}cases:\n  - deflection: -8\n  - deflection: -45\n  - deflection: 8\n",
            robot_line()
        ),
    );
    let out = dir.path().join("out");
    let (stdout, stderr) = run_analyze(&task, &out, exit_codes::CASES_FAILED);
    let csv = read_csv(&out.join("analysis.csv"));
    let names: Vec<&str> = csv.rows.iter().map(|r| r["case"].as_str()).collect();
    assert_eq!(names, ["defl_-8", "defl_-45", "defl_8"]);
    for row in &csv.rows {
        if row["case"] == "defl_-45" {
            assert_eq!(row["status"], "failed", "{row:?}");
            assert!(!row["error"].trim().is_empty(), "{row:?}");
            assert_eq!(row["actual_path"], "", "{row:?}");
        } else {
            assert_eq!(row["status"], "ok", "{row:?}");
            assert_eq!(row["error"], "", "{row:?}");
            assert_eq!(row["actual_path"], "Through", "{row:?}");
        }
    }
    assert!(stderr.contains("error: case defl_-45: "), "{stderr}");
    assert!(!stderr.contains("case defl_-8:"), "{stderr}");
    assert!(!stderr.contains("case defl_8:"), "{stderr}");
    assert!(stderr.contains("1 of 3 cases failed"), "{stderr}");
    let failed_line = stdout
        .lines()
        .find(|l| l.starts_with("defl_-45"))
        .expect("a line for the failed case");
    assert!(failed_line.contains("FAILED"), "{failed_line}");
}

// ---- 5. the spherical wrist (Section 3.2) ----------------------------------------------------

/// Runs `tasks/spherical_m710ic50.yaml` and returns its rows (whatever the exit code, checked
/// by the callers).
fn spherical_rows(out: &Path) -> (i32, Vec<HashMap<String, String>>) {
    let o = wristcross()
        .arg("analyze")
        .arg(repo_file("tasks/spherical_m710ic50.yaml"))
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    (
        o.status.code().expect("an exit code"),
        read_csv(&out.join("analysis.csv")).rows,
    )
}

/// Section 3.2: on a spherical wrist the least-maximum θ7 occurs at θ5 = 0; with the tcp tilt
/// (DESIGN 3.3) the loop closes there with θ7 = δ, so the deviation equals the deflection, and
/// every path passing near the singularity is a through path (Fig. 4(a) text: "The through
/// condition occurs on all paths passing nearby the singularity of a spherical wrist").
#[test]
fn spherical_wrist_deviation_is_the_deflection_and_paths_are_through() {
    let tmp = TempDir::new().unwrap();
    let (_, rows) = spherical_rows(&tmp.path().join("sph"));
    assert_eq!(rows.len(), 65, "-16..16 step 0.5");
    for (i, row) in rows.iter().enumerate() {
        let defl = -16.0 + 0.5 * i as f64;
        assert_eq!(number(row, "deflection_deg"), defl);
        if defl == 0.0 {
            continue; // spherical_wrist_on_the_singularity_is_bifurcated
        }
        assert_eq!(row["status"], "ok", "{row:?}");
        assert_eq!(row["actual_path"], "Through", "{row:?}");
        let dev = number(row, "deviation_deg");
        assert!(
            (dev - defl).abs() <= 1e-6,
            "{}: deviation {dev}° ≠ deflection {defl}°",
            row["case"]
        );
    }
}

/// At δ = 0 the path passes exactly through the singular posture of the spherical wrist: the
/// least-maximum deviation is 0 and the class is Bifurcated (DESIGN 7.9: "a least-maximum
/// deviation below 1e-9 rad"), and the whole sweep succeeds.
#[test]
fn spherical_wrist_on_the_singularity_is_bifurcated() {
    let tmp = TempDir::new().unwrap();
    let (code, rows) = spherical_rows(&tmp.path().join("sph"));
    let zero = rows
        .iter()
        .find(|r| r["case"] == "defl_0")
        .expect("the case at deflection 0");
    assert_eq!(zero["status"], "ok", "{zero:?}");
    assert_eq!(zero["actual_path"], "Bifurcated", "{zero:?}");
    assert!(number(zero, "deviation_deg").abs() <= 1e-6, "{zero:?}");
    assert_eq!(code, exit_codes::OK);
}

// ---- 6. help -------------------------------------------------------------------------------

#[test]
fn analyze_help() {
    wristcross()
        .args(["analyze", "--help"])
        .assert()
        .code(exit_codes::OK)
        .stdout(predicate::str::contains("<TASK>"))
        .stdout(predicate::str::contains("task file"))
        .stdout(predicate::str::contains("--out"));
}

// ---- 7. unwritable output ------------------------------------------------------------------

#[test]
fn output_under_a_regular_file_fails_with_exit_3() {
    let tmp = TempDir::new().unwrap();
    let file = tmp.path().join("file.txt");
    std::fs::write(&file, "not a directory\n").unwrap();
    let out = file.join("out");
    wristcross()
        .arg("analyze")
        .arg(repo_file("tasks/table2_ma1400.yaml"))
        .arg("--out")
        .arg(&out)
        .assert()
        .code(exit_codes::OUTPUT_FAILED)
        .stderr(predicate::str::contains(format!(
            "error: {}: cannot create",
            out.display()
        )))
        .stderr(predicate::str::contains("panicked").not());
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "not a directory\n",
        "the file is left alone"
    );
}
