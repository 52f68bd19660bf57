//! Hostile input, third round (issue 25): each test reproduces one input that was mishandled
//! and asserts the documented outcome — exit code, message, files present or absent.
//! Every run has a generous deadline, so that a regression shows as a failure, not a hang.

mod common;

use assert_cmd::Command;
use common::{repo_file, wristcross};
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
    let text = format!(
        "robot: {}\noutput: {}\n{body}",
        robot.display(),
        dir.join("out").display()
    );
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

/// The names of the files in `dir`, sorted (empty if it does not exist).
fn names(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut v: Vec<String> = entries
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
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
