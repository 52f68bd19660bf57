//! Hostile input, third round (issue 25), memory and files: each test reproduces one input that
//! was mishandled and asserts the documented outcome — exit code, message, files present or
//! absent (DESIGN 10, 14.1). Every run has a generous deadline, so that a regression shows as a
//! failure, not a hang; runs that must stay within a memory bound run under `ulimit -v`.

mod common;

use assert_cmd::Command;
use common::{file_names as names, repo_file, wristcross};
use std::path::{Path, PathBuf};
use std::time::Duration;
use tempfile::TempDir;
use wristcross::exit_codes;

/// Deadline of one run: the slowest here (a trajectory at the memory limit, written as YAML)
/// takes some 10 s on a release-like build.
const DEADLINE: Duration = Duration::from_secs(120);

/// Address space a run at the memory limit is given (KiB, for `ulimit -v`): the limit is 256 MiB
/// a case, and the old behaviour asked for 13 GB at once.
const ADDRESS_SPACE_KIB: u64 = 1 << 20;

/// `wristcross` with the deadline.
fn cmd() -> Command {
    let mut c = wristcross();
    c.timeout(DEADLINE);
    c
}

/// `sh -c 'LIMITS; exec wristcross "$@"' ARGS…` with the deadline: `wristcross` under the
/// shell's resource limits `limits` (e.g. `ulimit -v 1048576`).
fn limited(limits: &str) -> Command {
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg(format!("{limits}; exec \"$0\" \"$@\""))
        .arg(assert_cmd::cargo::cargo_bin("wristcross"))
        .timeout(DEADLINE);
    c
}

/// The case of Table 3's first row (the M-710iC/50E at −8°, C9 = 0.08 rad/s: a crossing of
/// 13.09 s).
const T3_R01: &str = "cases:\n  - {name: t3_r01, deflection: -8}\n";

/// A task `task.yaml` in `dir`: the M-710iC/50E at Table 3's traversal rate, output into
/// `out` beside it, then `body`.
fn task(dir: &Path, body: &str) -> PathBuf {
    let robot = repo_file("urdf/m710ic50e.urdf");
    let path = dir.join("task.yaml");
    let text = format!(
        "robot: {}\ntip: tcp\ntraversal_rate: 0.08\noutput: out\n{body}",
        robot.display()
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// Standard error of a finished run, checked for panics and aborts.
fn stderr_of(a: &assert_cmd::assert::Assert) -> String {
    let stderr = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    for bad in ["panicked", "memory allocation", "stack backtrace"] {
        assert!(!stderr.contains(bad), "{stderr}");
    }
    stderr
}

/// The `status` and `reason` cells of `summary.csv`'s row of `case`.
fn summary_status(out: &Path, case: &str) -> (String, String) {
    let mut r = csv::Reader::from_path(out.join("summary.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (status, reason) = (col("status"), col("reason"));
    for row in r.records() {
        let row = row.unwrap();
        if &row[0] == case {
            return (row[status].to_string(), row[reason].to_string());
        }
    }
    panic!("no row {case} in summary.csv");
}

// ---- 3. memory on accepted input ------------------------------------------------------------

#[test]
fn a_sample_period_of_0_2_us_is_refused_before_the_samples_are_allocated() {
    // 13.09 s at 2e-7 s: 65 million samples, which took 13 GB in one allocation and aborted;
    // with C9 fixed by the task (`traversal_rate`) the count is known when the task is read,
    // and refused there, against the same bound a case is planned under (DESIGN 14.1)
    let dir = TempDir::new().unwrap();
    let t = task(dir.path(), &format!("sample_period: 2e-7\n{T3_R01}"));
    let a = limited(&format!("ulimit -v {ADDRESS_SPACE_KIB}"))
        .arg("plan")
        .arg(&t)
        .assert()
        .code(exit_codes::BAD_INPUT);
    let stderr = stderr_of(&a);
    for part in [
        "task.yaml:5:16: sample_period: 2e-7 s is out of range: expected at most 377016 samples",
        "choose a longer `sample_period`",
    ] {
        assert!(stderr.contains(part), "{part}: {stderr}");
    }
    assert!(names(&dir.path().join("out")).is_empty());
}

#[test]
fn the_period_suggested_is_planned_and_written_within_the_bound() {
    // the period the refusal suggests: near the largest trajectory accepted (374,000
    // samples), written as CSV and as the larger export, within the same address space
    let dir = TempDir::new().unwrap();
    let t = task(dir.path(), &format!("sample_period: 3.5e-5\n{T3_R01}"));
    let a = limited(&format!("ulimit -v {ADDRESS_SPACE_KIB}"))
        .arg("plan")
        .arg(&t)
        .args(["--export", "yaml"])
        .assert()
        .code(exit_codes::OK);
    stderr_of(&a);
    let out = dir.path().join("out");
    assert_eq!(
        names(&out),
        ["summary.csv", "t3_r01.csv", "t3_r01.trajectory_urdf.yaml"]
    );
    let rows = std::fs::read_to_string(out.join("t3_r01.csv"))
        .unwrap()
        .lines()
        .count();
    // a header and a sample every 35 µs of the 13.09 s
    assert_eq!(rows, 1 + 374_000, "{rows}");
}

#[test]
fn figures_drawn_case_by_case_are_those_of_the_whole_report() {
    // `--plot` draws each case's figures in the worker that planned it, then drops the case's
    // samples (it kept some 3.4 MB a case for figures drawn at the end); the files are the
    // ones drawn from the whole report, as the library's `figures_svg` still does
    let dir = TempDir::new().unwrap();
    let t = task(
        dir.path(),
        "cases:\n  - {name: a, deflection: -8}\n  - {name: b, deflection: 2}\n  \
         - {name: c, deflection: 89.9}\n",
    );
    let a = cmd()
        .arg("plan")
        .arg(&t)
        .arg("--plot")
        .assert()
        .code(exit_codes::CASES_FAILED);
    let stderr = stderr_of(&a);
    assert!(
        stderr.contains("and 2 trajectories and 5 figures"),
        "{stderr}"
    );
    let out = dir.path().join("out");
    let report = wristcross::commands::plan(&t, &Default::default(), |_, _| {}).unwrap();
    let figures = wristcross::report::figures_svg(&report).unwrap();
    let drawn: Vec<&str> = figures.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        drawn,
        [
            "a_theta4.svg",
            "a_wrist.svg",
            "b_theta4.svg",
            "b_wrist.svg",
            "sweep.svg"
        ]
    );
    for (name, svg) in &figures {
        let written = std::fs::read_to_string(out.join(name)).unwrap();
        assert!(written == *svg, "{name} differs from the report's");
    }
}

// ---- 10. stale files -----------------------------------------------------------------------

/// Two cases of Table 3 (rows 1 and 7), then `extra` task lines before them.
fn two_cases(dir: &Path, extra: &str) -> PathBuf {
    task(
        dir,
        &format!(
            "{extra}cases:\n  - {{name: a, deflection: -8}}\n  - {{name: b, deflection: 2}}\n"
        ),
    )
}

/// `wristcross plan TASK ARGS…`: the exit code asserted, standard error returned.
fn plan(task: &Path, args: &[&str], code: i32) -> String {
    let a = cmd().arg("plan").arg(task).args(args).assert().code(code);
    stderr_of(&a)
}

#[test]
fn a_case_that_now_fails_leaves_no_file_of_the_earlier_run() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("out");
    let t = two_cases(dir.path(), "");
    plan(&t, &["--export", "json", "--plot"], exit_codes::OK);
    let of = |c: &str| {
        [".csv", ".trajectory_urdf.json", "_theta4.svg", "_wrist.svg"].map(|s| format!("{c}{s}"))
    };
    let all: Vec<String> = [of("a"), of("b")].concat();
    for f in &all {
        assert!(out.join(f).is_file(), "{f}");
    }
    // the user's files beside them, under other names
    for f in [
        "a.csv.bak",
        "notes.txt",
        "A.CSV",
        ".a.csv",
        "a.trajectory_ros1.json",
    ] {
        std::fs::write(out.join(f), "the user's").unwrap();
    }
    // both cases now fail (order 4: the series cannot pass the 50E's crossing, docs/benchmarks.md):
    // nothing of theirs may remain
    let t = two_cases(dir.path(), "order: 4\n");
    plan(
        &t,
        &["--export", "json", "--plot"],
        exit_codes::CASES_FAILED,
    );
    assert_eq!(summary_status(&out, "a").0, "failed");
    assert_eq!(
        names(&out),
        [
            ".a.csv",
            "A.CSV",
            "a.csv.bak",
            "a.trajectory_ros1.json",
            "notes.txt",
            "summary.csv"
        ]
    );
}

#[test]
fn files_this_run_does_not_write_are_removed_but_links_are_left() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("out");
    let t = two_cases(dir.path(), "");
    plan(&t, &["--export", "json", "--plot"], exit_codes::OK);
    // a link at one of b's names, to a file outside the directory
    let kept = dir.path().join("kept.json");
    std::fs::write(&kept, "the user's").unwrap();
    std::fs::remove_file(out.join("b.trajectory_urdf.json")).unwrap();
    std::os::unix::fs::symlink(&kept, out.join("b.trajectory_urdf.json")).unwrap();
    // the other format, no figures: the JSON exports and every figure are not this run's
    plan(&t, &["--export", "yaml"], exit_codes::OK);
    assert_eq!(
        names(&out),
        [
            "a.csv",
            "a.trajectory_urdf.yaml",
            "b.csv",
            "b.trajectory_urdf.json",
            "b.trajectory_urdf.yaml",
            "summary.csv"
        ]
    );
    assert!(out.join("b.trajectory_urdf.json").is_symlink());
    assert_eq!(std::fs::read_to_string(&kept).unwrap(), "the user's");
    // `--summary-only` writes no trajectory: none of an earlier run is left beside its summary
    plan(&t, &["--summary-only"], exit_codes::OK);
    assert_eq!(names(&out), ["b.trajectory_urdf.json", "summary.csv"]);
}

#[test]
fn a_write_beyond_the_file_size_limit_fails_with_exit_3_and_leaves_no_temporary_file() {
    // SIGXFSZ killed the process (status 153) with `.a.csv.XXXXXX.tmp` left behind
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("out");
    let t = two_cases(dir.path(), "");
    let a = limited("ulimit -f 1")
        .arg("plan")
        .arg(&t)
        .assert()
        .code(exit_codes::OUTPUT_FAILED);
    let stderr = stderr_of(&a);
    assert!(
        stderr.contains("a.csv: cannot write: File too large"),
        "{stderr}"
    );
    let left = names(&out);
    assert!(!left.iter().any(|n| n.ends_with(".tmp")), "{left:?}");
    // every file is complete or absent: the trajectories are larger than the limit
    assert!(!left.iter().any(|n| n.ends_with(".csv")), "{left:?}");
}
