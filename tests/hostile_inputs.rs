//! Hostile inputs, third round (issue 25), through the binary:
//!
//! 1. item 12, task files from someone else (DESIGN 10): a task's output directory must stay
//!    inside the task file's directory (an absolute `output`, a `..` climbing out, a planted
//!    link on the way: exit 2 at the field's line and column, nothing written) unless `--out`
//!    names it; inside an output directory a symbolic link is followed only within it (exit 3,
//!    naming the link and its target, the target untouched); paths named on the command line
//!    (`--out`, `--csv`) go anywhere;
//! 2. items 1, 2 and 9, the pre-scan fixes (DESIGN 10, "Bounded parsing"): a quote in a tag
//!    name and `? >` in a processing instruction hide no nesting from the URDF pre-scan, a YAML
//!    comment ended by CR, NEL, LS or PS hides no flow nesting from the task pre-scan, and a
//!    URDF of 200,000 empty elements is refused by its node count; each through `inspect`,
//!    `analyze` and `plan` (the commands that read that kind of file), with exit 2 and a
//!    message naming the file and the limit. The timeout of each run is a generous bound (a
//!    hang or the old minutes of parsing), not a measured time.

mod common;

use common::{repo_file, wristcross};
use std::ffi::OsStr;
use std::fs;
use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::time::Duration;
use tempfile::TempDir;
use wristcross::exit_codes;

/// The bound on one run of the binary: generous, for a loaded machine.
const TIMEOUT: Duration = Duration::from_secs(60);

/// Runs `wristcross ARGS…` (in `cwd`, where given), expecting exit `code` and no panic; returns
/// standard output and standard error.
fn run_in(cwd: Option<&Path>, args: &[&OsStr], code: i32) -> (String, String) {
    let mut cmd = wristcross();
    cmd.args(args).timeout(TIMEOUT);
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    let out = cmd.output().expect("run wristcross");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{args:?}: a panic: {stderr}");
    assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
    (stdout, stderr)
}

/// [`run_in`] in the test's working directory; returns standard error.
fn run(args: &[&OsStr], code: i32) -> String {
    run_in(None, args, code).1
}

/// `[a, b, …]` as the `&OsStr` arguments of [`run`].
macro_rules! args {
    ($($a:expr),* $(,)?) => { &[$(AsRef::<OsStr>::as_ref(&$a)),*] };
}

/// Asserts that `text` holds each of `expected`.
fn holds(text: &str, expected: &[&str]) {
    for e in expected {
        assert!(text.contains(e), "{e:?} missing from: {text}");
    }
}

/// Writes `task.yaml` into `dir`: `robot:` the MA1400 by its absolute path, then `body`.
fn task(dir: &Path, body: &str) -> PathBuf {
    let path = dir.join("task.yaml");
    let robot = repo_file("urdf/ma1400.urdf").display().to_string();
    fs::write(&path, format!("robot: {robot:?}\n{body}")).unwrap();
    path
}

/// One case, a deflection the MA1400 analyses (and plans, beyond a URDF limit: exit 5).
const ONE_CASE: &str = "cases:\n  - deflection: 2\n";

/// `path` resolved, as the messages name a link's target.
fn real(path: &Path) -> PathBuf {
    fs::canonicalize(path).unwrap()
}

fn is_link(path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
}

// ---- 1. item 12: where a task may write --------------------------------------------------------

#[test]
fn an_absolute_output_is_refused_at_its_line_unless_out_names_the_directory() {
    let tmp = TempDir::new().unwrap();
    let (dir, elsewhere) = (tmp.path().join("task"), tmp.path().join("elsewhere"));
    fs::create_dir(&dir).unwrap();
    let t = task(
        &dir,
        &format!("output: {:?}\n{ONE_CASE}", elsewhere.display().to_string()),
    );
    for command in ["analyze", "plan"] {
        let stderr = run(args![command, t], exit_codes::BAD_INPUT);
        holds(
            &stderr,
            &[
                &format!(
                    "{}:2:9: output: '{}' is an absolute path",
                    t.display(),
                    elsewhere.display()
                ),
                &format!(
                    "may write only inside its own directory '{}'",
                    dir.display()
                ),
                "name the directory with --out",
            ],
        );
        assert!(
            !elsewhere.exists(),
            "{command} created {}",
            elsewhere.display()
        );
        assert!(!dir.join("out").exists());
    }
    // analyze --csv FILE writes nothing into the output directory: not checked
    let table = tmp.path().join("table.csv");
    run(args!["analyze", t, "--csv", table], exit_codes::OK);
    assert!(table.is_file() && !elsewhere.exists());
    // the user names the same directory: written there
    run(args!["analyze", t, "--out", elsewhere], exit_codes::OK);
    assert!(elsewhere.join("analysis.csv").is_file());
    let other = tmp.path().join("other");
    run(
        args!["plan", t, "--out", other],
        exit_codes::LIMITS_EXCEEDED,
    );
    assert!(other.join("summary.csv").is_file() && other.join("defl_2.csv").is_file());
}

#[test]
fn a_dot_dot_climbing_out_of_the_task_directory_is_refused_and_one_staying_in_is_not() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path().join("task");
    fs::create_dir(&dir).unwrap();
    for (written, column) in [("../escaped", 9), ("./sub/../../escaped", 9), ("..", 9)] {
        let t = task(&dir, &format!("{ONE_CASE}output: {written}\n"));
        for command in ["analyze", "plan"] {
            let stderr = run(args![command, t], exit_codes::BAD_INPUT);
            holds(
                &stderr,
                &[&format!(
                    "{}:4:{column}: output: '{written}' climbs out of the task file's directory \
                     by '..'",
                    t.display()
                )],
            );
        }
        assert!(!tmp.path().join("escaped").exists());
        assert!(!tmp.path().join("analysis.csv").exists());
    }
    let t = task(&dir, &format!("{ONE_CASE}output: sub/../inside\n"));
    run(args!["analyze", t], exit_codes::OK);
    assert!(dir.join("inside/analysis.csv").is_file());
}

#[test]
fn a_planted_output_link_leading_out_is_refused_the_default_out_too() {
    let tmp = TempDir::new().unwrap();
    let (dir, victim_dir) = (tmp.path().join("task"), tmp.path().join("victim"));
    fs::create_dir(&dir).unwrap();
    fs::create_dir(&victim_dir).unwrap();
    fs::write(victim_dir.join("analysis.csv"), "victim\n").unwrap();
    // as an archive would carry it: `out` a link to a directory outside the task's
    symlink(&victim_dir, dir.join("out")).unwrap();
    let t = task(&dir, ONE_CASE);
    for command in ["analyze", "plan"] {
        let stderr = run(args![command, t], exit_codes::BAD_INPUT);
        holds(
            &stderr,
            &[&format!(
                "{}: output: 'out' resolves through a symbolic link to '{}', outside the task \
                 file's directory",
                t.display(),
                real(&victim_dir).display()
            )],
        );
    }
    // a path through it, written in the task
    let t2 = dir.join("t2.yaml");
    fs::write(&t2, fs::read_to_string(&t).unwrap() + "output: out/sub\n").unwrap();
    let stderr = run(args!["analyze", t2], exit_codes::BAD_INPUT);
    holds(
        &stderr,
        &[&format!("{}:4:9: output: 'out/sub' resolves", t2.display())],
    );
    assert_eq!(
        fs::read_to_string(victim_dir.join("analysis.csv")).unwrap(),
        "victim\n"
    );
    assert_eq!(
        fs::read_dir(&victim_dir).unwrap().count(),
        1,
        "nothing written there"
    );
    // named on the command line, the same link is the user's choice: followed
    run(
        args!["analyze", t, "--out", dir.join("out")],
        exit_codes::OK,
    );
    assert!(fs::read_to_string(victim_dir.join("analysis.csv"))
        .unwrap()
        .starts_with("case,"));
    assert!(is_link(&dir.join("out")));
}

#[test]
fn a_link_in_the_output_directory_leading_out_is_refused_and_its_target_kept() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path().join("task");
    let out = dir.join("out");
    fs::create_dir_all(&out).unwrap();
    let victim = tmp.path().join("victim.txt");
    fs::write(&victim, "victim\n").unwrap();
    let link = out.join("analysis.csv");
    symlink(&victim, &link).unwrap();
    let t = task(&dir, ONE_CASE);
    let refusal = |link: &Path| {
        format!(
            "{}: is a symbolic link to '{}', outside the output directory '{}'",
            link.display(),
            real(&victim).display(),
            out.display()
        )
    };
    let stderr = run(args!["analyze", t], exit_codes::OUTPUT_FAILED);
    holds(&stderr, &[&refusal(&link)]);
    // the directory named with --out: the files in it are still the task's and the program's
    let stderr = run(args!["analyze", t, "--out", out], exit_codes::OUTPUT_FAILED);
    holds(&stderr, &[&refusal(&link)]);
    assert_eq!(fs::read_to_string(&victim).unwrap(), "victim\n");
    assert!(is_link(&link));
    // plan: the trajectory of one case through such a link; the other case is written
    fs::remove_file(&link).unwrap();
    let traj = out.join("defl_2.csv");
    symlink(&victim, &traj).unwrap();
    let t = task(&dir, "cases:\n  - deflection: 2\n  - deflection: -2\n");
    let stderr = run(args!["plan", t], exit_codes::OUTPUT_FAILED);
    holds(&stderr, &[&refusal(&traj)]);
    assert_eq!(fs::read_to_string(&victim).unwrap(), "victim\n");
    assert!(is_link(&traj));
    assert!(
        out.join("defl_-2.csv").is_file(),
        "the other case was written"
    );
}

#[test]
fn a_link_in_the_output_directory_leading_inside_it_is_followed() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path().join("task");
    let out = dir.join("out");
    fs::create_dir_all(out.join("keep")).unwrap();
    symlink("keep/table.csv", out.join("analysis.csv")).unwrap();
    symlink(out.join("keep/traj.csv"), out.join("defl_2.csv")).unwrap();
    let t = task(&dir, ONE_CASE);
    run(args!["analyze", t], exit_codes::OK);
    assert!(fs::read_to_string(out.join("keep/table.csv"))
        .unwrap()
        .starts_with("case,"));
    run(args!["plan", t], exit_codes::LIMITS_EXCEEDED);
    assert!(fs::read_to_string(out.join("keep/traj.csv"))
        .unwrap()
        .starts_with("time_s,"));
    assert!(is_link(&out.join("analysis.csv")) && is_link(&out.join("defl_2.csv")));
}

#[test]
fn paths_named_on_the_command_line_go_anywhere() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path().join("task");
    fs::create_dir(&dir).unwrap();
    let t = task(&dir, &format!("output: /nonexistent/abs\n{ONE_CASE}"));
    // --out outside the task's directory, and through a link to a directory elsewhere
    let far = tmp.path().join("far");
    fs::create_dir(&far).unwrap();
    symlink(&far, tmp.path().join("far_link")).unwrap();
    run(
        args!["analyze", t, "--out", tmp.path().join("far_link/x")],
        exit_codes::OK,
    );
    assert!(far.join("x/analysis.csv").is_file());
    // --csv through a link leading anywhere: the user's file
    let victim = tmp.path().join("mine.csv");
    fs::write(&victim, "old\n").unwrap();
    let csv_link = dir.join("table.csv");
    symlink(&victim, &csv_link).unwrap();
    run(
        args!["analyze", t, "--out", far, "--csv", csv_link],
        exit_codes::OK,
    );
    assert!(fs::read_to_string(&victim).unwrap().starts_with("case,"));
    // --csv /dev/stdout: the CSV on standard output
    let (stdout, _) = run_in(
        None,
        args!["analyze", t, "--out", far, "--csv", "/dev/stdout"],
        exit_codes::OK,
    );
    assert!(stdout.starts_with("case,"), "{stdout}");
}

#[test]
fn a_task_on_standard_input_writes_only_below_the_working_directory() {
    let tmp = TempDir::new().unwrap();
    let work = tmp.path().join("work");
    fs::create_dir(&work).unwrap();
    let robot = repo_file("urdf/ma1400.urdf").display().to_string();
    let text = format!("robot: {robot:?}\noutput: ../up\n{ONE_CASE}");
    let out = wristcross()
        .args(["analyze", "-"])
        .current_dir(&work)
        .write_stdin(text)
        .timeout(TIMEOUT)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(exit_codes::BAD_INPUT), "{stderr}");
    holds(
        &stderr,
        &["-:2:9: output: '../up' climbs out", "its own directory '.'"],
    );
    assert!(!tmp.path().join("up").exists());
}

// ---- 2. items 1, 2, 9: the pre-scan through the binary -------------------------------------

/// Runs `inspect URDF`, and `analyze` and `plan` of a task in `dir` whose robot is `urdf`,
/// each expecting exit 2 with `expected` in standard error and nothing written.
fn urdf_refused_everywhere(dir: &Path, urdf: &Path, expected: &[&str]) {
    run_with_holds(args!["inspect", urdf], expected);
    let t = dir.join("task.yaml");
    fs::write(
        &t,
        format!("robot: {:?}\n{ONE_CASE}", urdf.display().to_string()),
    )
    .unwrap();
    for command in ["analyze", "plan"] {
        run_with_holds(args![command, t], expected);
    }
    assert!(
        !dir.join("out").exists(),
        "a refused input wrote its outputs"
    );
}

/// [`run`] expecting exit 2 and `expected` in standard error.
fn run_with_holds(args: &[&OsStr], expected: &[&str]) {
    holds(&run(args, exit_codes::BAD_INPUT), expected);
}

/// 30,000 `<b>` and their closers.
fn nested(levels: usize) -> String {
    format!("{}{}", "<b>".repeat(levels), "</b>".repeat(levels))
}

#[test]
fn a_quote_in_a_tag_name_hides_no_nesting_item_1() {
    let tmp = TempDir::new().unwrap();
    let urdf = tmp.path().join("quote.urdf");
    let text = format!("<robot name=\"r\"><x'>{}</x'></robot>", nested(30_000));
    fs::write(&urdf, text).unwrap();
    urdf_refused_everywhere(
        tmp.path(),
        &urdf,
        &[
            &format!(
                "{}:1: XML elements nested 30002 levels deep",
                urdf.display()
            ),
            "the limit is 64",
        ],
    );
}

#[test]
fn a_question_mark_and_gt_in_an_instruction_hides_no_nesting_item_1() {
    let tmp = TempDir::new().unwrap();
    let urdf = tmp.path().join("instruction.urdf");
    let text = format!("<robot name=\"r\"><?p ? >{}<?q ?></robot>", nested(30_000));
    fs::write(&urdf, text).unwrap();
    urdf_refused_everywhere(
        tmp.path(),
        &urdf,
        &[
            &format!(
                "{}:1: XML elements nested 30001 levels deep",
                urdf.display()
            ),
            "the limit is 64",
        ],
    );
}

#[test]
fn a_comment_ended_by_any_yaml_line_break_hides_no_nesting_item_2() {
    let tmp = TempDir::new().unwrap();
    let robot = repo_file("urdf/ma1400.urdf").display().to_string();
    for (name, br) in [
        ("cr", "\r"),
        ("nel", "\u{85}"),
        ("ls", "\u{2028}"),
        ("ps", "\u{2029}"),
    ] {
        let t = tmp.path().join(format!("{name}.yaml"));
        fs::write(
            &t,
            format!("robot: {robot:?}\n# x{br}{}", "[".repeat(100_000)),
        )
        .unwrap();
        for command in ["analyze", "plan"] {
            run_with_holds(
                args![command, t],
                &[
                    &format!("{}:3:64: ", t.display()),
                    "the YAML is nested 100001 levels deep; the limit is 64",
                ],
            );
        }
    }
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn a_urdf_of_200000_empty_elements_is_refused_by_its_node_count_item_9() {
    let tmp = TempDir::new().unwrap();
    let urdf = tmp.path().join("wide.urdf");
    let text = format!("<robot name=\"r\">{}</robot>", "<a/>".repeat(200_000));
    fs::write(&urdf, text).unwrap();
    urdf_refused_everywhere(
        tmp.path(),
        &urdf,
        &[
            &format!("{}: the XML holds 200002 nodes", urdf.display()),
            "the limit is 100000",
        ],
    );
}
