//! Hostile input, third round (issue 25): each test reproduces one input that was mishandled
//! and asserts the documented outcome — exit code, message, files present or absent.
//! Every run has a generous deadline, so that a regression shows as a failure, not a hang.

mod common;

use assert_cmd::Command;
use common::{file_names as names, repo_file, wristcross};
use std::path::{Path, PathBuf};
use std::process::{Command as Process, Stdio};
use std::time::Duration;
use tempfile::TempDir;
use wristcross::exit_codes;

/// Deadline of one run: every run here takes well under a second on a release-like build.
const DEADLINE: Duration = Duration::from_secs(60);

/// `wristcross` with the deadline.
fn cmd() -> Command {
    let mut c = wristcross();
    c.timeout(DEADLINE);
    c
}

/// A task file `name` in `dir`: the M-710iC/50E (`robot` as an absolute path), the output
/// directory `out` beside it, then `body`.
fn task_in(dir: &Path, name: &str, body: &str) -> PathBuf {
    let robot = repo_file("urdf/m710ic50e.urdf");
    let path = dir.join(name);
    let text = format!("robot: {}\noutput: out\n{body}", robot.display());
    std::fs::write(&path, text).unwrap();
    path
}

/// `task_in` for `task.yaml`.
fn task(dir: &TempDir, body: &str) -> PathBuf {
    task_in(dir.path(), "task.yaml", body)
}

/// Runs `wristcross ARGS…`, asserts the exit code, and returns standard error.
fn run(args: &[&std::ffi::OsStr], code: i32) -> String {
    let a = cmd().args(args).assert().code(code);
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// `wristcross COMMAND TASK ARGS…`: the exit code asserted, standard error returned.
fn batch(command: &str, task: &Path, args: &[&str], code: i32) -> String {
    let mut all: Vec<&std::ffi::OsStr> = vec![command.as_ref(), task.as_os_str()];
    all.extend(args.iter().map(|a| std::ffi::OsStr::new(*a)));
    run(&all, code)
}

// ---- 4. `--csv -` to a reader that has gone ------------------------------------------------

/// Runs `wristcross COMMAND TASK --csv - ARGS…` with standard output a pipe whose reader is
/// gone before anything is written (as `| head -1` once it has its line), and returns the
/// exit code and standard error.
fn csv_to_a_closed_pipe(command: &str, task: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut child = Process::new(assert_cmd::cargo::cargo_bin("wristcross"))
        .arg(command)
        .arg(task)
        .args(["--csv", "-"])
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn csv_to_standard_output_whose_reader_has_gone_keeps_the_exit_code() {
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\nsweep: {from: -8, to: 8, step: 2}\n",
    );
    for (command, args, code) in [
        ("plan", &["--summary-only"][..], exit_codes::OK),
        ("plan", &[][..], exit_codes::OK),
        ("analyze", &[][..], exit_codes::OK),
    ] {
        let (got, stderr) = csv_to_a_closed_pipe(command, &t, args);
        assert_eq!(got, Some(code), "{command} {args:?}: {stderr}");
        assert!(!stderr.contains("Broken pipe"), "{command}: {stderr}");
    }
    // the trajectories are written all the same
    assert!(names(&dir.path().join("out")).contains(&"defl_-8.csv".to_string()));
    // a task beyond a joint limit keeps its own exit code, 5
    let t = task_in(
        dir.path(),
        "limits.yaml",
        "traversal_rate: 1\ncases:\n  - deflection: 4\n",
    );
    let (got, stderr) = csv_to_a_closed_pipe("plan", &t, &[]);
    assert_eq!(got, Some(exit_codes::LIMITS_EXCEEDED), "{stderr}");
}

// ---- 5. case names that collide with the tool's own files -----------------------------------

#[test]
fn a_case_named_as_one_of_the_tools_own_files_is_refused_at_its_line() {
    for (name, file, tool) in [
        ("summary", "summary.csv", "summary.csv"),
        ("Summary", "Summary.csv", "summary.csv"),
        ("ANALYSIS", "ANALYSIS.csv", "analysis.csv"),
    ] {
        let dir = TempDir::new().unwrap();
        let t = task(
            &dir,
            &format!(
                "traversal_rate: 0.08\ncases:\n  - deflection: 4\n  - {{deflection: 2, name: {name}}}\n"
            ),
        );
        for command in ["plan", "analyze"] {
            let stderr = batch(command, &t, &[], exit_codes::BAD_INPUT);
            assert!(
                stderr.contains(&format!("task.yaml:6:27: cases[1].name: '{name}'"))
                    && stderr.contains(&format!("its file {file} would be the tool's own {tool}")),
                "{command} {name}: {stderr}"
            );
            assert!(
                names(&dir.path().join("out")).is_empty(),
                "{command} {name}"
            );
        }
    }
    // names near them are fine: `sweep` (its files are sweep.csv, sweep_theta4.svg, ...)
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\ncases:\n  - {deflection: 4, name: sweep}\n  - {deflection: 2, name: summary_2}\n",
    );
    batch("plan", &t, &["--plot"], exit_codes::OK);
    let out = names(&dir.path().join("out"));
    for f in [
        "summary.csv",
        "summary_2.csv",
        "sweep.csv",
        "sweep.svg",
        "sweep_theta4.svg",
    ] {
        assert!(out.contains(&f.to_string()), "{f}: {out:?}");
    }
}

// ---- 6. a time base beyond any robot: speed, traversal_rate, samples -----------------------

/// Every cell of every CSV in `dir`: short (no hundreds of digits) and no `NaN` or `inf`.
fn cells_are_short_and_finite(dir: &Path) {
    for name in names(dir) {
        if !name.ends_with(".csv") {
            continue;
        }
        let text = std::fs::read_to_string(dir.join(&name)).unwrap();
        for cell in text.lines().flat_map(|l| l.split(',')) {
            let number = cell.parse::<f64>().is_ok();
            assert!(!number || cell.len() < 30, "{name}: cell {cell}");
            assert!(
                !number || cell.parse::<f64>().unwrap().is_finite(),
                "{name}: {cell}"
            );
            assert!(!cell.to_lowercase().contains("nan"), "{name}: {cell}");
        }
    }
}

#[test]
fn a_speed_or_traversal_rate_beyond_any_robot_is_refused_naming_the_field_and_bound() {
    let dir = TempDir::new().unwrap();
    for (body, expected) in [
        ("speed: 1e308\n", "3:8: speed: 1e308 m/s is out of range: expected a number > 0 m/s and ≤ 10 m/s"),
        ("speed: 10.5\n", "speed: 10.5 m/s is out of range"),
        ("traversal_rate: 1e308\n", "3:17: traversal_rate: 1e308 rad/s is out of range: expected a number > 0 rad/s and ≤ 100 rad/s"),
        ("rate_limit: 1e308\n", "rate_limit: 1e308 is out of range: expected a number > 0 and ≤ 10000"),
    ] {
        let t = task(&dir, &format!("{body}cases:\n  - deflection: 4\n"));
        for command in ["plan", "analyze"] {
            let stderr = batch(command, &t, &[], exit_codes::BAD_INPUT);
            assert!(stderr.contains(expected), "{command} {body}: {stderr}");
        }
        assert!(names(&dir.path().join("out")).is_empty(), "{body}");
    }
    // on a line seam `traversal_rate` is the TCP's speed, in m/s
    let t = task(
        &dir,
        "traversal_rate: 20\ncases:\n  - deflection: 4\n  - seam: {line: {start: [0.1, 1.6, 1], end: [-0.2, 1.6, 1]}}\n",
    );
    let stderr = batch("plan", &t, &[], exit_codes::BAD_INPUT);
    assert!(
        stderr.contains("traversal_rate: 20 m/s is out of range: expected a number ≤ 10 m/s: cases[1] is a line seam"),
        "{stderr}"
    );
}

#[test]
fn the_highest_bounds_plan_with_finite_short_numbers() {
    // at the bounds, with an acceleration limit of 1e308 (never multiplied by C9²): every cell
    // finite and short, every joint beyond its velocity limit (exit 5)
    for body in [
        "speed: 10\nacceleration_limit: 1e308\n",
        "traversal_rate: 100\nacceleration_limit: 1e308\nrate_limit: 10000\n",
    ] {
        let dir = TempDir::new().unwrap();
        let t = task(&dir, &format!("{body}cases:\n  - deflection: 4\n"));
        let stderr = batch(
            "plan",
            &t,
            &["--export", "json", "--plot"],
            exit_codes::LIMITS_EXCEEDED,
        );
        assert!(
            !stderr.contains("NaN") && !stderr.contains("inf "),
            "{stderr}"
        );
        let out = dir.path().join("out");
        cells_are_short_and_finite(&out);
        for f in [
            "defl_4.trajectory_urdf.json",
            "defl_4_theta4.svg",
            "defl_4_wrist.svg",
        ] {
            let text = std::fs::read_to_string(out.join(f)).unwrap();
            assert!(
                !text.contains("null") && !text.contains("NaN"),
                "{body} {f}"
            );
        }
    }
}

#[test]
fn a_sample_count_beyond_the_bound_is_refused_with_the_task_where_the_task_fixes_c9() {
    let dir = TempDir::new().unwrap();
    for (body, expected) in [
        (
            "traversal_rate: 1e-7\ncases:\n  - deflection: 4\n",
            "3:17: traversal_rate: 1e-7 rad/s is out of range: expected at most 377016 samples \
             per trajectory: cases[0] ('defl_4') covers 60° at C9 = 1e-7 rad/s in 10471975.512 s",
        ),
        (
            "speed: 1e-9\ncases:\n  - seam: {line: {start: [0.1, 1.6, 1], end: [-0.2, 1.6, 1]}}\n",
            "speed: 1e-9 m/s is out of range: expected at most 377016 samples per trajectory: \
             cases[0] ('seam_1') covers 0.3 m",
        ),
    ] {
        let t = task(&dir, body);
        let stderr = batch("plan", &t, &[], exit_codes::BAD_INPUT);
        assert!(stderr.contains(expected), "{body}: {stderr}");
    }
    // C9 from `speed` on an arc follows from the loop: the case fails when planned
    for (body, expected) in [
        ("speed: 1e-9\n", "beyond the limit of 268435456 bytes"),
        (
            "speed: 5\npivot: 0.01\n",
            "the task's `speed` of 5 m/s is C9 = 5.000e2 rad/s here, where the TCP moves 1.000e-2 m \
             per radian of θ9",
        ),
    ] {
        let t = task(&dir, &format!("{body}cases:\n  - deflection: 4\n"));
        let stderr = batch("plan", &t, &[], exit_codes::CASES_FAILED);
        assert!(stderr.contains(expected), "{body}: {stderr}");
    }
}

// ---- 7. `--jobs` beyond what can be used ---------------------------------------------------

#[test]
fn jobs_beyond_the_cores_and_the_cases_finish_with_the_same_files() {
    // `--jobs 16000` stalled past 120 s (a thread per job); held to the cases and the cores it
    // finishes within the deadline, and the files are those of `--jobs 1`
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\nsweep: {from: -6, to: 6, step: 1}\n",
    );
    let files = |jobs: &str| {
        let out = dir.path().join(format!("jobs{jobs}"));
        let o = out.to_str().unwrap().to_string();
        batch("plan", &t, &["--out", &o, "--jobs", jobs], exit_codes::OK);
        names(&out)
            .into_iter()
            .map(|n| (std::fs::read(out.join(&n)).unwrap(), n))
            .collect::<Vec<_>>()
    };
    let one = files("1");
    assert_eq!(one.len(), 14);
    for jobs in ["16000", "65535"] {
        assert!(files(jobs) == one, "--jobs {jobs}: the files differ");
    }
    let help = cmd().args(["plan", "--help"]).assert().success();
    let help = String::from_utf8_lossy(&help.get_output().stdout).into_owned();
    assert!(help.contains("four per core"), "{help}");
}

// ---- 11a. huge numbers in messages ---------------------------------------------------------

/// Whether `text` holds a run of 25 digits or more.
fn has_a_long_number(text: &str) -> bool {
    let mut run = 0;
    text.chars().any(|c| {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        run >= 25
    })
}

#[test]
fn huge_numbers_are_echoed_shortest_in_refusals() {
    let dir = TempDir::new().unwrap();
    let d = "cases:\n  - deflection: 2\n";
    for (body, expected) in [
        (
            format!("tool_length: -1e308\n{d}"),
            "tool_length: -1e308 m is out of range",
        ),
        (
            format!("window: 1e308\n{d}"),
            "window: 1e308° is out of range",
        ),
        (
            "cases:\n  - deflection: 1e308\n".into(),
            "cases[0].deflection: 1e308° is out of range",
        ),
        (
            "sweep: {from: 1, to: 2, step: -1e308}\n".into(),
            "step -1e308° runs away from `to`",
        ),
        (
            "sweep: {from: 1, to: 2, step: 1e-300}\n".into(),
            "|step| = 1e-300° is below",
        ),
        (
            format!("controller: {{joint_4: {{sign: 1e308}}}}\n{d}"),
            "1e308 is not a sign",
        ),
        (
            format!("posture: {{joints: {{joint_1: 1e308}}}}\n{d}"),
            "joint 'joint_1' at 1.000000e308° is beyond its URDF limits",
        ),
    ] {
        let t = task(&dir, &body);
        let stderr = batch("analyze", &t, &[], exit_codes::BAD_INPUT);
        assert!(stderr.contains(expected), "{body}: {stderr}");
        assert!(!has_a_long_number(&stderr), "{body}: {stderr}");
    }
    let robot = repo_file("urdf/m710ic50e.urdf");
    for (args, expected) in [
        (
            &["--deflection=1e308"][..],
            "--deflection 1e308° must be finite",
        ),
        (
            &["--deflection=2", "--pivot=-1e308"][..],
            "--pivot -1e308 m must be",
        ),
        (
            &["--deflection=2", "--theta9=1e308:1"][..],
            "FROM (1e308) must be below TO (1)",
        ),
        (
            &["--deflection=2", "--tool-length=-1e308"][..],
            "tool length -1e308 m is not",
        ),
    ] {
        let mut all: Vec<&std::ffi::OsStr> = vec!["trace".as_ref(), robot.as_os_str()];
        all.extend(args.iter().map(|a| std::ffi::OsStr::new(*a)));
        let stderr = run(&all, exit_codes::BAD_INPUT);
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!has_a_long_number(&stderr), "{args:?}: {stderr}");
    }
}

// ---- 11b. "NaN m" in a refusal ------------------------------------------------------------

#[test]
fn huge_points_are_refused_by_coordinate_and_huge_directions_are_directions() {
    let dir = TempDir::new().unwrap();
    let arc = |point: &str, direction: &str| {
        format!(
            "speed: 0.02\ncases:\n  - seam: {{arc: {{pivot_point: {point}, pivot_direction: {direction}, from: -25, to: 25}}}}\n"
        )
    };
    let (p, d) = ("[0.0, 1.75, 1.35]", "[0, 0.0348994967, -0.999390827]");
    for (body, expected) in [
        (
            arc("[1e308, 1e308, 0]", d),
            "cases[0].seam.arc.pivot_point[0]: 1e308 m is out of range: expected |value| ≤ 100 m",
        ),
        (
            "speed: 0.02\ncases:\n  - seam: {line: {start: [1e308, 1.6, 1], end: [-1e308, 1.6, 1]}}\n".into(),
            "cases[0].seam.line.start[0]: 1e308 m is out of range",
        ),
        (
            "posture: {tcp: [0, -1e300, 1], direction: [0, 1, 0]}\ncases:\n  - deflection: 2\n".into(),
            "posture.tcp[1]: -1e300 m is out of range",
        ),
        (
            "speed: 0.02\ncases:\n  - seam: {arc: {pivot_point: [0, 1.75, 1.35], pivot_direction: [0, 0, 1], radius: 1e308}}\n".into(),
            "cases[0].seam.arc.radius: 1e308 m is out of range: expected a number > 0 m and ≤ 100 m",
        ),
        (
            "pivot: 1e308\ncases:\n  - deflection: 2\n".into(),
            "pivot: 1e308 m is out of range: expected a number > 0 m and ≤ 100 m",
        ),
    ] {
        let t = task(&dir, &body);
        let stderr = batch("analyze", &t, &[], exit_codes::BAD_INPUT);
        assert!(stderr.contains(expected), "{body}: {stderr}");
    }
    // a direction's length does not matter: [1e308, 1e308, 0] (whose length overflowed, "a pivot
    // axis NaN m from the reference TCP") is the direction (1, 1, 0) / √2
    for direction in ["[1e308, 1e308, 0]", "[0, 3.48994967e306, -9.99390827e307]"] {
        let t = task(&dir, &arc(p, direction));
        let a = cmd().args(["analyze"]).arg(&t).assert();
        let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
        assert_ne!(
            a.get_output().status.code(),
            Some(exit_codes::BAD_INPUT),
            "{stderr}"
        );
        assert!(!stderr.contains("NaN"), "{direction}: {stderr}");
    }
    let t = task(
        &dir,
        "posture: {tcp: [-0.1, 1.5, 1.0], direction: [0, 1e308, 1e307]}\ncases:\n  - deflection: 2\n",
    );
    let stderr = batch("analyze", &t, &[], exit_codes::OK);
    assert!(!stderr.contains("NaN"), "{stderr}");
}

// ---- 11c. integers in YAML 1.1's hexadecimal, octal and binary notations -------------------

#[test]
fn a_hexadecimal_number_is_refused_as_such_for_every_number_field() {
    let dir = TempDir::new().unwrap();
    for (body, expected) in [
        (
            "cases:\n  - deflection: 0x2\n",
            "4:17: cases[0].deflection: `0x2` is a hexadecimal integer (YAML 1.1 notation), where \
             an angle in degrees is expected; the task's numbers are written in decimal",
        ),
        (
            "cases:\n  - deflection: -0o7\n",
            "cases[0].deflection: `-0o7` is an octal integer",
        ),
        (
            "pivot: 0b1\ncases:\n  - deflection: 2\n",
            "3:8: pivot: `0b1` is a binary integer (YAML 1.1 notation), where a length in metres",
        ),
        (
            // an integer field, which serde_yaml would take: refused the same way
            "order: 0xa\ncases:\n  - deflection: 2\n",
            "3:8: order: `0xa` is a hexadecimal integer (YAML 1.1 notation), where the series \
             order (an integer) is expected",
        ),
    ] {
        let t = task(&dir, body);
        let stderr = batch("analyze", &t, &[], exit_codes::BAD_INPUT);
        assert!(stderr.contains(expected), "{body}: {stderr}");
        assert!(!stderr.contains("invalid type"), "{body}: {stderr}");
    }
    let t = task(&dir, "order: 10\ncases:\n  - deflection: 2\n");
    batch("analyze", &t, &[], exit_codes::OK);
}

// ---- 11d. the task's `export` under `--summary-only` ---------------------------------------

#[test]
fn the_tasks_export_under_summary_only_is_warned_of_and_the_flag_refused() {
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\nexport: json\ncases:\n  - deflection: 4\n",
    );
    let stderr = batch("plan", &t, &["--summary-only"], exit_codes::OK);
    assert!(
        stderr.starts_with("warning: ")
            && stderr.contains(
                "task.yaml:4:9: export: the task's `export: json` writes nothing under \
                 --summary-only"
            ),
        "{stderr}"
    );
    assert_eq!(names(&dir.path().join("out")), ["summary.csv"]);
    // without --summary-only: no warning, the export written
    let stderr = batch("plan", &t, &[], exit_codes::OK);
    assert!(!stderr.contains("warning"), "{stderr}");
    assert!(names(&dir.path().join("out")).contains(&"defl_4.trajectory_urdf.json".into()));
    // both on the command line: refused
    let stderr = batch("plan", &t, &["--summary-only", "--export", "yaml"], 2);
    assert!(stderr.contains("cannot be used with"), "{stderr}");
}

// ---- 11e. empty joint names ----------------------------------------------------------------

#[test]
fn an_empty_joint_name_is_refused_with_its_field() {
    let dir = TempDir::new().unwrap();
    let d = "cases:\n  - deflection: 2\n";
    for (body, expected) in [
        (
            format!("controller: {{joint_4: {{sign: -1}}, \"\": {{sign: -1}}}}\n{d}"),
            "3:35: controller: entry 2 has an empty joint name",
        ),
        (
            format!("controller: {{\" \": {{offset: 90}}}}\n{d}"),
            "3:14: controller: entry 1 has an empty joint name",
        ),
        (
            format!("posture: {{joints: {{\"\": 5}}}}\n{d}"),
            "3:20: posture.joints: entry 1 has an empty joint name",
        ),
        (
            format!(
                "posture: {{tcp: [-0.1, 1.5, 1.0], direction: [0, 1, 0], near: {{joint_1: 1, \"\": 0}}}}\n{d}"
            ),
            "posture.near: entry 2 has an empty joint name",
        ),
        (
            "cases:\n  - deflection: 2\n    posture: {joints: {\"\": 5}}\n".into(),
            "5:24: cases[0].posture.joints: entry 1 has an empty joint name",
        ),
    ] {
        let t = task(&dir, &body);
        for command in ["analyze", "plan"] {
            let stderr = batch(command, &t, &[], exit_codes::BAD_INPUT);
            assert!(stderr.contains(expected), "{command} {body}: {stderr}");
        }
    }
    // a URDF joint without a name, which such a task could name, is refused
    let urdf = common::write_urdf(
        &dir,
        "empty.urdf",
        &common::edit(
            &common::base_urdf(),
            r#"<joint name="joint_4_r" type="revolute">"#,
            r#"<joint name="" type="revolute">"#,
        ),
    );
    let stderr = run(
        &["inspect".as_ref(), urdf.as_os_str()],
        exit_codes::BAD_INPUT,
    );
    assert!(
        stderr.contains("joint 4 of the file (<joint>) has an empty name"),
        "{stderr}"
    );
}

// ---- 11f. an output directory that cannot be created ---------------------------------------

#[test]
fn an_output_directory_that_cannot_be_created_fails_before_any_case_is_computed() {
    // 96,970 cases, which plan for over a minute: refused at once, exit 3 naming the directory
    let dir = TempDir::new().unwrap();
    let t = task(
        &dir,
        "traversal_rate: 0.08\nsweep: {from: -16, to: 16, step: 0.00033}\n",
    );
    let file = dir.path().join("a_file");
    std::fs::write(&file, "").unwrap();
    let out = file.join("out");
    let o = out.to_str().unwrap();
    for (command, args) in [
        ("plan", &["--out", o][..]),
        ("plan", &["--out", o, "--summary-only"][..]),
        ("analyze", &["--out", o][..]),
    ] {
        let stderr = batch(command, &t, args, exit_codes::OUTPUT_FAILED);
        assert!(
            stderr.contains(&format!(
                "{o}: cannot create the output directory: Not a directory"
            )),
            "{command}: {stderr}"
        );
        assert!(!stderr.contains("wrote"), "{command}: {stderr}");
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"");
}
