//! `--jobs`: cases computed in parallel give the same files and the same table as one at a time
//! (each case is computed alone, and the results are kept in task order).

mod common;

use common::wristcross;
use std::collections::BTreeMap;
use std::path::Path;

/// Every file of `dir` by name, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// Runs `command task --out <tmp> args…` and returns the output files and standard output.
fn run(command: &str, task: &str, args: &[&str]) -> (BTreeMap<String, Vec<u8>>, Vec<u8>) {
    let out = tempfile::tempdir().unwrap();
    let a = wristcross()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([command, task, "--out"])
        .arg(out.path())
        .args(args)
        .assert();
    let stdout = a.get_output().stdout.clone();
    (files(out.path()), stdout)
}

#[test]
fn one_two_and_all_cores_give_byte_identical_outputs() {
    for (command, task) in [
        ("plan", "tasks/table3_m710ic50e.yaml"),
        ("plan", "tasks/seams_ma1400.yaml"),
        ("analyze", "tasks/table2_ma1400.yaml"),
    ] {
        let one = run(command, task, &["--jobs", "1"]);
        assert!(!one.0.is_empty() && !one.1.is_empty(), "{command} {task}");
        for args in [&["--jobs", "2"][..], &["--jobs", "3"][..], &[][..]] {
            let other = run(command, task, args);
            assert_eq!(
                one.0.keys().collect::<Vec<_>>(),
                other.0.keys().collect::<Vec<_>>(),
                "{command} {task} {args:?}"
            );
            for (name, bytes) in &one.0 {
                assert!(
                    other.0[name] == *bytes,
                    "{command} {task} {args:?}: {name} differs"
                );
            }
            assert!(
                one.1 == other.1,
                "{command} {task} {args:?}: the table differs"
            );
        }
    }
}

#[test]
fn zero_jobs_is_refused() {
    wristcross()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["plan", "tasks/table3_m710ic50e.yaml", "--jobs", "0"])
        .assert()
        .code(2);
}

/// `plan --summary-only` writes `summary.csv` alone, the same bytes as a full run's.
#[test]
fn summary_only_writes_the_same_summary_and_no_trajectory() {
    let task = "tasks/table3_m710ic50e.yaml";
    let (full, _) = run("plan", task, &[]);
    let (summary, _) = run("plan", task, &["--summary-only"]);
    assert_eq!(summary.keys().collect::<Vec<_>>(), ["summary.csv"]);
    assert!(summary["summary.csv"] == full["summary.csv"]);
    assert!(full.len() > 1);
}
