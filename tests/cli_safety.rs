//! The audit of issue 7, one test per hazard, on the real binary: outputs on device nodes,
//! FIFOs, symbolic links and directories; a symbolic link planted at a temporary name; a writer
//! killed mid-run; a closed or full standard output; a full standard error and a closed
//! standard output; deeply nested URDF and task files. Each test checks the documented exit
//! code (README, "Outputs and exit codes") and that the device node, link, FIFO or victim file
//! is left as it was.

mod common;

use common::{append, base_urdf, repo_file, wristcross, write_urdf};
use predicates::prelude::*;
use std::fs::{self, File};
use std::io::{BufRead, BufReader, Read};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command as Process, Stdio};
use std::time::{Duration, Instant};
use tempfile::TempDir;
use wristcross::exit_codes;

/// The binary, for runs that need a plain `std::process::Command` (spawn, kill, pipes).
fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_wristcross"))
}

/// `trace urdf/ma1400.urdf --deflection 2`: the audit's command, about 120 kB of CSV.
fn trace_args() -> Vec<String> {
    vec![
        "trace".into(),
        repo_file("urdf/ma1400.urdf").display().to_string(),
        "--deflection".into(),
        "2".into(),
    ]
}

/// The CSV of [`trace_args`], from standard output.
fn trace_csv() -> String {
    let out = wristcross().args(trace_args()).assert().success();
    String::from_utf8(out.get_output().stdout.clone()).unwrap()
}

/// Runs `wristcross trace … --out OUT` ([`trace_args`]), expecting exit `code` and no panic;
/// returns standard output and standard error.
fn trace_to(out: &Path, code: i32) -> (String, String) {
    let a = wristcross()
        .args(trace_args())
        .arg("--out")
        .arg(out)
        .timeout(Duration::from_secs(120))
        .assert()
        .code(code);
    let stderr = stderr_of(&a);
    (
        String::from_utf8(a.get_output().stdout.clone()).unwrap(),
        stderr,
    )
}

/// `wristcross analyze TASK --out OUT`, to be run with the standard streams a test chooses
/// (null unless set otherwise), spawned, killed.
fn analyze(task: &Path, out: &Path) -> Process {
    let mut c = Process::new(binary());
    c.arg("analyze")
        .arg(task)
        .arg("--out")
        .arg(out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

/// Standard error of a finished `std::process` run, checked to hold no panic and the run to
/// have exited with `code`.
fn exited(done: &std::process::Output, code: i32) -> String {
    let stderr = String::from_utf8_lossy(&done.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "a panic: {stderr}");
    assert_eq!(done.status.code(), Some(code), "{stderr}");
    stderr
}

/// Standard error of a finished run, checked to hold no panic.
fn stderr_of(assert: &assert_cmd::assert::Assert) -> String {
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    assert!(!stderr.contains("panicked"), "a panic: {stderr}");
    stderr
}

fn is_char_device(p: &Path) -> bool {
    fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_char_device())
}

fn is_fifo(p: &Path) -> bool {
    fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_fifo())
}

/// Creates the character device `major:minor` at `path` (`mknod`); `false`, with the reason
/// printed, where that is not allowed (not root, or no CAP_MKNOD).
fn mknod(path: &Path, major: u32, minor: u32) -> bool {
    let out = Process::new("mknod")
        .arg(path)
        .args(["c", &major.to_string(), &minor.to_string()])
        .output()
        .expect("run mknod");
    if !out.status.success() {
        println!(
            "skipped: cannot create a device node (needs root): {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    out.status.success()
}

/// A task for `analyze` in `dir`: the MA1400 over a deflection sweep `from..=to` by `step`.
fn sweep_task(dir: &Path, name: &str, from: f64, to: f64, step: f64) -> PathBuf {
    let path = dir.join(name);
    fs::write(
        &path,
        format!(
            "robot: {:?}\nsweep: {{from: {from}, to: {to}, step: {step}}}\n",
            repo_file("urdf/ma1400.urdf").display().to_string()
        ),
    )
    .unwrap();
    path
}

/// The number of data rows of a complete `analysis.csv`, checked to parse with every row as
/// wide as the header and with one case name per row.
fn complete_rows(path: &Path) -> usize {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(text.ends_with('\n'), "{}: no final newline", path.display());
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let width = rdr.headers().unwrap().len();
    let mut rows = 0;
    for r in rdr.records() {
        let r = r.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(r.len(), width, "{}: a partial row", path.display());
        assert!(r[0].starts_with("defl_"), "{}: {r:?}", path.display());
        rows += 1;
    }
    rows
}

/// `/dev/full`, opened for writing, as a child's stdout or stderr.
fn dev_full() -> Stdio {
    Stdio::from(File::options().write(true).open("/dev/full").unwrap())
}

// ---- 1. --out on device nodes, FIFOs, symbolic links and directories ----------------------

#[test]
fn out_on_a_null_device_writes_it_in_place() {
    let tmp = TempDir::new().unwrap();
    let null = tmp.path().join("null");
    if !mknod(&null, 1, 3) {
        return;
    }
    trace_to(&null, exit_codes::OK);
    assert!(is_char_device(&null), "the device node was replaced");
}

#[test]
fn out_on_a_full_device_fails_with_exit_3_and_keeps_it() {
    let tmp = TempDir::new().unwrap();
    let full = tmp.path().join("full");
    if !mknod(&full, 1, 7) {
        return;
    }
    let (_, stderr) = trace_to(&full, exit_codes::OUTPUT_FAILED);
    let message = format!(
        "error: {}: cannot write: No space left on device",
        full.display()
    );
    assert!(stderr.contains(&message), "{stderr}");
    assert!(is_char_device(&full), "the device node was replaced");
}

#[test]
fn out_on_a_fifo_feeds_its_reader() {
    let tmp = TempDir::new().unwrap();
    let fifo = tmp.path().join("fifo");
    let made = Process::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("run mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            File::open(&fifo)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            text
        })
    };
    trace_to(&fifo, exit_codes::OK);
    // Had the binary not opened the FIFO, the reader would still wait for a writer: be one.
    let deadline = Instant::now() + Duration::from_secs(10);
    while !reader.is_finished() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    if !reader.is_finished() {
        drop(File::options().write(true).open(&fifo));
    }
    let got = reader.join().unwrap();
    assert!(is_fifo(&fifo), "the FIFO was replaced");
    assert_eq!(got, trace_csv(), "the reader got the CSV");
}

#[test]
fn out_through_a_symlink_writes_its_target_and_keeps_the_link() {
    let tmp = TempDir::new().unwrap();
    let target = tmp.path().join("target.csv");
    let link = tmp.path().join("link.csv");
    fs::write(&target, "old\n").unwrap();
    std::os::unix::fs::symlink("target.csv", &link).unwrap();
    trace_to(&link, exit_codes::OK);
    assert_eq!(fs::read_link(&link).unwrap(), Path::new("target.csv"));
    assert_eq!(fs::read_to_string(&target).unwrap(), trace_csv());
}

#[test]
fn out_through_a_link_to_stdout_writes_stdout_and_keeps_the_link() {
    // /dev/stdout itself, privately: a link to /proc/self/fd/1
    let tmp = TempDir::new().unwrap();
    let link = tmp.path().join("stdout");
    std::os::unix::fs::symlink("/proc/self/fd/1", &link).unwrap();
    let (stdout, _) = trace_to(&link, exit_codes::OK);
    assert_eq!(stdout, trace_csv());
    assert_eq!(fs::read_link(&link).unwrap(), Path::new("/proc/self/fd/1"));
}

#[test]
fn out_on_a_directory_is_refused_with_exit_3() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path().join("d");
    fs::create_dir(&dir).unwrap();
    let (_, stderr) = trace_to(&dir, exit_codes::OUTPUT_FAILED);
    let message = format!("error: {}: is a directory", dir.display());
    assert!(stderr.contains(&message), "{stderr}");
    assert!(dir.is_dir());
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 0, "nothing inside");
}

// ---- 2. temporary files: planted links, killed writers -------------------------------------

#[test]
fn a_symlink_planted_at_a_temporary_name_is_not_followed() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    let victim = dir.join("victim.txt");
    fs::write(&victim, "victim\n").unwrap();
    // The old temporary names: `.out.csv.tmp<PID>` for the PID the process will have (the
    // shell's, kept by `exec`), and a few other predictable ones.
    let planted = [
        ".out.csv.tmp",
        ".out.csv.tmp0",
        ".out.csv.tmp1",
        ".out.csv.new",
    ];
    for name in planted {
        std::os::unix::fs::symlink(&victim, dir.join(name)).unwrap();
    }
    let out = dir.join("out.csv");
    let status = Process::new("sh")
        .arg("-c")
        .arg(r#"v=$1 d=$2; shift 2; ln -s "$v" "$d/.out.csv.tmp$$" && exec "$0" "$@" --out "$d/out.csv""#)
        .arg(binary())
        .arg(&victim)
        .arg(dir)
        .args(trace_args())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(exit_codes::OK));
    assert_eq!(
        fs::read_to_string(&victim).unwrap(),
        "victim\n",
        "victim changed"
    );
    assert_eq!(fs::read_to_string(&out).unwrap(), trace_csv());
    assert!(!fs::symlink_metadata(&out).unwrap().file_type().is_symlink());
    for entry in fs::read_dir(dir).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with(".out.csv.") {
            assert!(
                entry.file_type().unwrap().is_symlink(),
                "{name}: a planted link was replaced, or a temporary file was left"
            );
        }
    }
}

#[test]
fn a_killed_writer_leaves_no_partial_file() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("out");
    let csv = out.join("analysis.csv");
    // Mid-run in a larger sweep: nothing, or a complete file.
    let big = sweep_task(tmp.path(), "big.yaml", -12.0, 12.0, 0.25);
    let mut child = analyze(&big, &out).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(500));
    child.kill().unwrap();
    child.wait().unwrap();
    if csv.exists() {
        assert_eq!(complete_rows(&csv), 97);
    }
    // Killed at times spread over whole runs of two tasks of 2 and 3 cases, over the file
    // of the run before: always a complete file of one of them.
    let tasks = [
        sweep_task(tmp.path(), "two.yaml", -2.0, 2.0, 4.0),
        sweep_task(tmp.path(), "three.yaml", -2.0, 4.0, 3.0),
    ];
    let run = |task: &Path| analyze(task, &out).spawn().unwrap();
    let start = Instant::now();
    assert!(run(&tasks[0]).wait().unwrap().success());
    let whole = start.elapsed();
    assert_eq!(complete_rows(&csv), 2);
    for k in 1..=10u32 {
        let mut child = run(&tasks[k as usize % 2]);
        std::thread::sleep(whole * k / 10);
        let _ = child.kill();
        child.wait().unwrap();
        let rows = complete_rows(&csv);
        assert!(rows == 2 || rows == 3, "{rows} rows after a kill");
    }
    for entry in fs::read_dir(&out).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            name == "analysis.csv"
                || (name.starts_with(".analysis.csv.") && name.ends_with(".tmp")),
            "{name}: not the output nor a hidden temporary file"
        );
    }
}

// ---- 3. a closed or full standard output --------------------------------------------------

#[test]
fn a_closed_pipe_keeps_the_file_complete() {
    let tmp = TempDir::new().unwrap();
    let task = sweep_task(tmp.path(), "sweep.yaml", -6.0, 6.0, 0.5);
    let cases = 25;
    // The reader takes one line and goes, as `| head -1` does.
    let out = tmp.path().join("one_line");
    let mut child = analyze(&task, &out).stdout(Stdio::piped()).spawn().unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(!first.is_empty(), "no table on stdout");
    // files first: complete before the first line of the table
    assert_eq!(complete_rows(&out.join("analysis.csv")), cases);
    assert_eq!(child.wait().unwrap().code(), Some(exit_codes::OK));
    assert_eq!(complete_rows(&out.join("analysis.csv")), cases);

    // The reader is gone before anything is written: EPIPE on the first write.
    let out = tmp.path().join("no_reader");
    let mut child = analyze(&task, &out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    exited(&child.wait_with_output().unwrap(), exit_codes::OK);
    assert_eq!(complete_rows(&out.join("analysis.csv")), cases);
}

#[test]
fn a_full_stdout_keeps_the_file_and_exits_3() {
    let tmp = TempDir::new().unwrap();
    let task = sweep_task(tmp.path(), "sweep.yaml", -2.0, 2.0, 1.0);
    let out = tmp.path().join("out");
    let done = analyze(&task, &out)
        .stdout(dev_full())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = exited(&done, exit_codes::OUTPUT_FAILED);
    assert!(
        stderr.contains("error: cannot write to standard output: No space left on device"),
        "{stderr}"
    );
    assert_eq!(complete_rows(&out.join("analysis.csv")), 5);
}

// ---- 4. a full standard error, a closed standard output, help to a full device -------------

#[test]
fn a_full_stderr_never_panics() {
    let tmp = TempDir::new().unwrap();
    let refused = Process::new(binary())
        .arg("inspect")
        .arg(tmp.path().join("missing.urdf"))
        .stderr(dev_full())
        .output()
        .unwrap();
    exited(&refused, exit_codes::BAD_INPUT);

    let task = sweep_task(tmp.path(), "sweep.yaml", -1.0, 1.0, 1.0);
    let out = tmp.path().join("out");
    let done = analyze(&task, &out)
        .stdout(Stdio::piped())
        .stderr(dev_full())
        .output()
        .unwrap();
    exited(&done, exit_codes::OK);
    assert!(String::from_utf8_lossy(&done.stdout).contains("defl_1"));
    assert_eq!(complete_rows(&out.join("analysis.csv")), 3);

    let csv = tmp.path().join("trace.csv");
    let traced = Process::new(binary())
        .args(trace_args())
        .arg("--out")
        .arg(&csv)
        .stderr(dev_full())
        .output()
        .unwrap();
    exited(&traced, exit_codes::OK);
    assert_eq!(fs::read_to_string(&csv).unwrap(), trace_csv());
}

#[test]
fn help_to_a_full_stdout_exits_3() {
    for args in [&["--help"][..], &["--version"], &["trace", "--help"]] {
        let done = Process::new(binary())
            .args(args)
            .stdout(dev_full())
            .output()
            .unwrap();
        let stderr = exited(&done, exit_codes::OUTPUT_FAILED);
        assert!(
            stderr.contains("No space left on device"),
            "{args:?}: {stderr}"
        );
    }
    wristcross()
        .arg("--help")
        .assert()
        .code(exit_codes::OK)
        .stdout(predicate::str::contains("Usage"));
}

/// Runs `wristcross ARGS… >&-` (standard output closed) through the shell.
fn with_stdout_closed(args: &[String]) -> std::process::Output {
    Process::new("sh")
        .arg("-c")
        .arg(r#"exec "$0" "$@" >&-"#)
        .arg(binary())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_closed_stdout_exits_3() {
    let done = with_stdout_closed(&[
        "inspect".into(),
        repo_file("urdf/ma1400.urdf").display().to_string(),
    ]);
    let stderr = exited(&done, exit_codes::OUTPUT_FAILED);
    assert!(stderr.contains("standard output is closed"), "{stderr}");

    // Nothing for standard output: a closed one does not matter.
    let tmp = TempDir::new().unwrap();
    let csv = tmp.path().join("trace.csv");
    let mut args = trace_args();
    args.extend(["--out".into(), csv.display().to_string()]);
    exited(&with_stdout_closed(&args), exit_codes::OK);
    assert_eq!(fs::read_to_string(&csv).unwrap(), trace_csv());
}

// ---- 5. deeply nested inputs ---------------------------------------------------------------

/// Runs `wristcross ARGS…`, expecting the refusal of a deep input: exit 2 and stderr holding
/// every one of `expected`, well within the time bound (1 s in the issue; 5 s here, for a
/// loaded machine). Prints the time taken.
fn refused_quickly(args: &[&std::ffi::OsStr], expected: &[&str]) {
    let start = Instant::now();
    let a = wristcross()
        .args(args)
        .timeout(Duration::from_secs(60))
        .assert()
        .code(exit_codes::BAD_INPUT);
    let took = start.elapsed();
    println!("{args:?}: refused in {took:?}");
    let stderr = stderr_of(&a);
    for e in expected {
        assert!(stderr.contains(e), "{e:?} missing from: {stderr}");
    }
    assert!(took < Duration::from_secs(5), "took {took:?}");
}

#[test]
fn a_30000_deep_urdf_is_refused_quickly() {
    let tmp = TempDir::new().unwrap();
    let n = 30_000;
    let deep = append(
        &base_urdf(),
        &format!("<a>{}{}</a>", "<b>".repeat(n - 1), "</b>".repeat(n - 1)),
    );
    let urdf = write_urdf(&tmp, "deep.urdf", &deep);
    let expected = [
        &format!("{}:", urdf.display())[..],
        "XML elements nested 30001 levels deep",
        "the limit is 64",
    ];
    refused_quickly(&["inspect".as_ref(), urdf.as_os_str()], &expected);
    refused_quickly(
        &[
            "trace".as_ref(),
            urdf.as_os_str(),
            "--deflection".as_ref(),
            "2".as_ref(),
        ],
        &expected,
    );
    let task = tmp.path().join("task.yaml");
    fs::write(
        &task,
        format!(
            "robot: deep.urdf\ncases:\n  - deflection: 2\noutput: {:?}\n",
            tmp.path().join("out").display().to_string()
        ),
    )
    .unwrap();
    refused_quickly(&["analyze".as_ref(), task.as_os_str()], &expected);
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn a_100000_deep_task_is_refused_quickly() {
    let tmp = TempDir::new().unwrap();
    let n = 100_000;
    let robot = format!(
        "robot: {:?}\n",
        repo_file("urdf/ma1400.urdf").display().to_string()
    );
    let flow = tmp.path().join("flow.yaml");
    fs::write(
        &flow,
        format!("{robot}cases: {}{}\n", "[".repeat(n), "]".repeat(n)),
    )
    .unwrap();
    refused_quickly(
        &["analyze".as_ref(), flow.as_os_str()],
        &[
            &format!("{}:2:71: ", flow.display()),
            "the YAML is nested 100001 levels deep",
            "the limit is 64",
        ],
    );
    let block = tmp.path().join("block.yaml");
    fs::write(&block, format!("{robot}cases:\n{}1\n", "- ".repeat(n))).unwrap();
    refused_quickly(
        &["analyze".as_ref(), block.as_os_str()],
        &[&format!("{}:3:", block.display()), "the limit is 64"],
    );
}

#[test]
fn a_huge_task_is_refused_with_its_size() {
    let tmp = TempDir::new().unwrap();
    let task = tmp.path().join("huge.yaml");
    let mut text = format!(
        "robot: {:?}\ncases:\n  - deflection: 2\n",
        repo_file("urdf/ma1400.urdf").display().to_string()
    );
    let padding = 5 << 20;
    text.push_str(&format!("#{}\n", "x".repeat(padding)));
    fs::write(&task, &text).unwrap();
    refused_quickly(
        &["analyze".as_ref(), task.as_os_str()],
        &[
            "the task file is larger than the limit of 4194304 bytes (4.0 MiB)",
            &format!("it is {} bytes", text.len()),
        ],
    );
}
