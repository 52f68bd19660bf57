//! Mutation fuzzer over the shipped inputs (DESIGN 17.2): deterministic, seeded mutations of
//! `urdf/*.urdf`, `tests/data/*.urdf` and `tasks/*.yaml` (byte flips, numbers replaced by
//! extremes such as 1e308, NaN, -0 and huge exponents, lines deleted, duplicated or swapped,
//! tags and keys swapped, junk inserted, truncation), each fed to the library loaders and, where
//! it loads, planned (one case, under a watchdog); a sample also goes through the `wristcross`
//! binary. The property: a typed error with a message, or a result; never a panic, a hang, an
//! abort or a signal, and no `NaN` in a message.
//!
//! CI runs [`CI_ITERATIONS`] mutations; `WRISTCROSS_FUZZ_ITERATIONS=n` sets a longer run and
//! `WRISTCROSS_FUZZ_SEED=s` another sequence (README "Property tests and fuzzing"). Each
//! mutation's seed is printed with any failure, so that one can be replayed alone with
//! `WRISTCROSS_FUZZ_ONLY=<seed>`.

mod common;

use common::watchdog::{run, Ran};
use common::{repo_file, wristcross, Rng};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use wristcross::case::plan_case;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Robot;
use wristcross::kinematics::RobotModel;
use wristcross::task::{parse_task, Task};

/// Mutations of a CI run.
const CI_ITERATIONS: u64 = 400;
/// Every this many mutations, one also goes through the binary.
const CLI_EVERY: u64 = 40;
/// Longest the loading and planning of one mutated input may take before it counts as a hang.
const DEADLINE: Duration = Duration::from_secs(60);
/// Longest one run of the binary may take.
const CLI_DEADLINE: Duration = Duration::from_secs(300);

/// The numbers that replace one of the file's: extremes, non-finite spellings, signed zero,
/// subnormals, exponents beyond f64, and text that only looks numeric.
const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e309",
    "-1e309",
    "1e99999",
    "NaN",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "infinity",
    ".inf",
    "-.inf",
    ".nan",
    "-0",
    "-0.0",
    "0",
    "4.9e-324",
    "1e-320",
    "1e-300",
    "-1",
    "2",
    "1e6",
    "99999999999999999999999",
    "-9223372036854775809",
    "0x10",
    "1_000",
    "+5",
    ".",
    "-",
    "",
    "1e",
    "1..2",
    "3.14.15",
    "25",
    "24",
    "3",
    "100000",
    "0.5",
    "-90",
    "90",
    "89.999999",
];

/// Text inserted at a random place.
const JUNK: &[&str] = &[
    "<",
    ">",
    "\"",
    "'",
    ":",
    "{",
    "}",
    "[",
    "]",
    "&",
    "&amp;",
    "\t",
    "\0",
    "é",
    "\u{feff}",
    "- ",
    "#",
    "*a",
    "&a ",
    "!!binary ",
    "!!float ",
    "<!--",
    "-->",
    "<![CDATA[",
    "<?xml?>",
    "\n  ",
    "%",
    "\\",
    "\r",
];

/// A seed input: its file (from the crate root) and text.
struct Seed {
    file: String,
    text: String,
    is_task: bool,
}

fn seeds() -> Vec<Seed> {
    let mut out = Vec::new();
    for (dir, ext) in [("urdf", "urdf"), ("tests/data", "urdf"), ("tasks", "yaml")] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(repo_file(dir))
            .expect("a shipped input folder")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).expect("read a shipped input");
            let file = format!(
                "{dir}/{}",
                f.file_name().unwrap_or_default().to_string_lossy()
            );
            out.push(Seed {
                file,
                text,
                is_task: ext == "yaml",
            });
        }
    }
    assert!(out.len() >= 7, "the shipped inputs: {}", out.len());
    out
}

fn below(rng: &mut Rng, n: usize) -> usize {
    (((rng.next() + 1.0) * 0.5 * n as f64) as usize).min(n.saturating_sub(1))
}

/// Byte spans of the numbers in `text` (an optional sign, digits, a point, an exponent).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        if b[i] == b'-' || b[i] == b'+' {
            i += 1;
        }
        let digits = i;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
            i += 1;
        }
        if i > digits && b[digits..i].iter().any(u8::is_ascii_digit) {
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                i += 1;
                if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
                    i += 1;
                }
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
            out.push((start, i));
        } else {
            i = start + 1;
        }
    }
    out
}

/// Names that could swap places: XML tag and attribute names, YAML keys.
fn names(text: &str, is_task: bool) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let word = |i: usize| {
        let mut j = i;
        while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
            j += 1;
        }
        j
    };
    for i in 0..b.len() {
        if is_task {
            // a key: a word after a line start, indentation, "- " or "{"/", ", before ":"
            let at_start = i == 0 || matches!(b[i - 1], b'\n' | b' ' | b'{');
            if at_start && b[i].is_ascii_alphabetic() {
                let j = word(i);
                if j < b.len() && b[j] == b':' {
                    out.push((i, j));
                }
            }
        } else if (b[i] == b'<' || b[i] == b' ')
            && i + 1 < b.len()
            && b[i + 1].is_ascii_alphabetic()
        {
            let j = word(i + 1);
            if j < b.len() && matches!(b[j], b'=' | b' ' | b'>' | b'/') {
                out.push((i + 1, j));
            }
        }
    }
    out
}

/// `text` with one random mutation applied; the kind of mutation is returned for the tally.
fn mutate_once(text: &[u8], is_task: bool, rng: &mut Rng) -> (Vec<u8>, &'static str) {
    let s = String::from_utf8_lossy(text).into_owned();
    let lines: Vec<&str> = s.split_inclusive('\n').collect();
    let mut out = text.to_vec();
    let kind = match below(rng, 9) {
        0 if !out.is_empty() => {
            let i = below(rng, out.len());
            out[i] ^= 1 << below(rng, 8);
            "byte-flip"
        }
        1 | 2 => {
            let spans = numbers(&s);
            if spans.is_empty() {
                return (out, "none");
            }
            let (a, b) = spans[below(rng, spans.len())];
            let with = EXTREMES[below(rng, EXTREMES.len())];
            out = format!("{}{with}{}", &s[..a], &s[b..]).into_bytes();
            "number"
        }
        3 if !lines.is_empty() => {
            let i = below(rng, lines.len());
            out = lines
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i)
                .map(|(_, l)| *l)
                .collect::<String>()
                .into_bytes();
            "delete-line"
        }
        4 if !lines.is_empty() => {
            let i = below(rng, lines.len());
            let mut l = lines.clone();
            l.insert(i, lines[i]);
            out = l.concat().into_bytes();
            "duplicate-line"
        }
        5 if lines.len() > 1 => {
            let mut l = lines.clone();
            let (i, j) = (below(rng, l.len()), below(rng, l.len()));
            l.swap(i, j);
            out = l.concat().into_bytes();
            "swap-lines"
        }
        6 => {
            let spans = names(&s, is_task);
            if spans.len() < 2 {
                return (out, "none");
            }
            let (a, b) = spans[below(rng, spans.len())];
            let (c, d) = spans[below(rng, spans.len())];
            let with = &s[c..d];
            out = format!("{}{with}{}", &s[..a], &s[b..]).into_bytes();
            "swap-name"
        }
        7 => {
            let i = below(rng, s.len() + 1);
            let i = (0..=i).rev().find(|&k| s.is_char_boundary(k)).unwrap_or(0);
            let junk = JUNK[below(rng, JUNK.len())];
            out = format!("{}{junk}{}", &s[..i], &s[i..]).into_bytes();
            "junk"
        }
        _ => {
            out.truncate(below(rng, out.len() + 1));
            "truncate"
        }
    };
    (out, kind)
}

/// One to three mutations of `text`.
fn mutate(text: &str, is_task: bool, rng: &mut Rng) -> (Vec<u8>, Vec<&'static str>) {
    let mut bytes = text.as_bytes().to_vec();
    let mut kinds = Vec::new();
    for _ in 0..1 + below(rng, 3) {
        let (b, k) = mutate_once(&bytes, is_task, rng);
        bytes = b;
        kinds.push(k);
    }
    (bytes, kinds)
}

/// The first word of an error's `Debug` form: its variant, for the tally.
fn variant(e: &impl std::fmt::Debug) -> String {
    let d = format!("{e:?}");
    d.split(|c: char| !c.is_alphanumeric() && c != '_')
        .next()
        .unwrap_or("")
        .to_string()
}

/// A stage's error: its display must say something and hold no NaN unless the input has one
/// (`nan_in_input`: then the message may quote it).
fn error(
    stage: &str,
    e: &(impl std::fmt::Display + std::fmt::Debug),
    nan_in_input: bool,
) -> Result<String, String> {
    let m = e.to_string();
    if m.trim().len() < 10 || (m.contains("NaN") && !nan_in_input) {
        return Err(format!("{stage}: an unclear message {m:?}"));
    }
    Ok(format!("{stage}:{}", variant(e)))
}

/// A task that plans one case on any robot: the loader needs an existing robot file, the
/// planner uses the model it is given.
fn probe_task(deflection_deg: f64) -> Task {
    let text = format!(
        "robot: {:?}\ncases:\n  - {{name: fuzz, deflection: {deflection_deg:?}}}\n",
        repo_file("urdf/ma1400.urdf")
    );
    parse_task(&text, &repo_file("tests/fuzz.yaml")).expect("the probe task")
}

/// Plans `task`'s first case on `model`; the outcome for the tally.
fn plan_first(model: &RobotModel, task: &Task) -> Result<String, String> {
    let case = &task.cases[0];
    match plan_case(model, task, case) {
        Ok(p) => {
            let finite = p.samples.iter().all(|s| {
                s.joints_rad
                    .iter()
                    .chain(&s.rates_rad_s)
                    .chain(&s.q)
                    .all(|v| v.is_finite())
            }) && p.deviation().is_finite();
            if finite {
                Ok("planned".into())
            } else {
                Err("a plan with a non-finite number".into())
            }
        }
        Err(e) => error("plan", &e, false),
    }
}

/// Loads (and where it loads, plans) one mutated input in the library; the outcome's kind.
fn library(text: String, file: String, is_task: bool, rng_pick: usize) -> Result<String, String> {
    let path = repo_file(&file);
    let nan = text.to_ascii_lowercase().contains("nan");
    if is_task {
        let task = match parse_task(&text, &path) {
            Ok(t) => t,
            Err(e) => return error("task", &e, nan),
        };
        let model = match RobotModel::load(&LoadOptions {
            tip: task.tip.as_deref(),
            tool_length_m: task.tool_length_m,
            ..LoadOptions::file(&task.robot)
        }) {
            Ok(m) => m,
            Err(e) => return error("robot", &e, nan),
        };
        plan_first(&model, &task)
    } else {
        let tip = [None, Some("tcp"), Some("tool0")][rng_pick % 3];
        let robot = match Robot::load(&LoadOptions {
            tip,
            tool_length_m: 0.1 * (rng_pick % 4) as f64,
            ..LoadOptions::text(&text, &path)
        }) {
            Ok(r) => r,
            Err(e) => return error("urdf", &e, nan),
        };
        let model = match RobotModel::from_robot(robot) {
            Ok(m) => m,
            Err(e) => return error("model", &e, nan),
        };
        plan_first(&model, &probe_task([-4.0, 0.5, 8.0, 0.0][rng_pick % 4]))
    }
}

/// Runs the binary on the mutated bytes: `inspect` a URDF, `plan` a task (paths in the task
/// made absolute first, the output into a temporary folder). Returns the exit code or why it
/// is not acceptable.
fn cli(bytes: &[u8], is_task: bool, name: &str) -> Result<i32, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let file = dir.path().join(name);
    std::fs::write(&file, bytes).map_err(|e| e.to_string())?;
    let mut cmd = wristcross();
    if is_task {
        cmd.arg("plan")
            .arg(&file)
            .arg("--out")
            .arg(dir.path().join("out"));
    } else {
        cmd.arg("inspect").arg(&file);
    }
    let out = cmd
        .timeout(CLI_DEADLINE)
        .output()
        .map_err(|e| e.to_string())?;
    match out.status.code() {
        Some(c @ 0..=5) => Ok(c),
        Some(c) => Err(format!(
            "exit code {c}: {}",
            String::from_utf8_lossy(&out.stderr)
        )),
        None => Err(format!(
            "killed by a signal or the {CLI_DEADLINE:?} timeout: {}",
            String::from_utf8_lossy(&out.stderr)
        )),
    }
}

fn env_u64(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

#[test]
fn mutated_inputs_give_typed_errors_or_results_never_panics() {
    let seeds = seeds();
    let iterations = env_u64("WRISTCROSS_FUZZ_ITERATIONS").unwrap_or(CI_ITERATIONS);
    let base_seed = env_u64("WRISTCROSS_FUZZ_SEED").unwrap_or(0x00f0_2217);
    let only = env_u64("WRISTCROSS_FUZZ_ONLY");
    // relative paths in the tasks, made absolute so that a task run from a temporary folder
    // still finds its robot and reference
    let root = repo_file("").display().to_string();
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let mut mutations: BTreeMap<&str, usize> = BTreeMap::new();
    let mut cli_codes: BTreeMap<i32, usize> = BTreeMap::new();
    let mut failures: Vec<String> = Vec::new();
    let (mut slowest, mut slowest_at) = (0.0f64, 0u64);
    let start = Instant::now();
    for i in 0..iterations {
        let seed = base_seed.wrapping_add(i.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        if only.is_some_and(|o| o != seed) {
            continue;
        }
        let mut rng = Rng(seed);
        let s = &seeds[below(&mut rng, seeds.len())];
        let (bytes, kinds) = mutate(&s.text, s.is_task, &mut rng);
        for k in &kinds {
            *mutations.entry(k).or_default() += 1;
        }
        let pick = below(&mut rng, 12);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        if only.is_some() {
            println!(
                "mutation {i} of {} by {kinds:?}, pick {pick}:\n{text}",
                s.file
            );
        }
        let (file, is_task) = (s.file.clone(), s.is_task);
        let t = Instant::now();
        let ran = run(DEADLINE, move || library(text, file, is_task, pick));
        let secs = t.elapsed().as_secs_f64();
        if secs > slowest {
            (slowest, slowest_at) = (secs, seed);
        }
        let what = format!("mutation {i} (seed {seed}) of {} by {kinds:?}", s.file);
        match ran {
            Ran::Done(Ok(kind)) => *outcomes.entry(kind).or_default() += 1,
            Ran::Done(Err(m)) => failures.push(format!("{what}: {m}")),
            Ran::Panicked(m) => failures.push(format!("{what}: panicked: {m}")),
            Ran::Hung => failures.push(format!("{what}: no answer within {DEADLINE:?}")),
        }
        if i % CLI_EVERY == 0 || only.is_some() {
            let bytes = if s.is_task {
                String::from_utf8_lossy(&bytes)
                    .replace("../", &format!("{root}/"))
                    .into_bytes()
            } else {
                bytes
            };
            let name = Path::new(&s.file).file_name().unwrap_or_default();
            match cli(&bytes, s.is_task, &name.to_string_lossy()) {
                Ok(c) => *cli_codes.entry(c).or_default() += 1,
                Err(m) => failures.push(format!("{what}, through the binary: {m}")),
            }
        }
    }
    println!(
        "fuzz: {iterations} mutations of {} inputs in {:.1} s (slowest {slowest:.2} s, seed \
         {slowest_at}); mutations {mutations:?}; outcomes {outcomes:?}; binary exit codes \
         {cli_codes:?}; {} failures",
        seeds.len(),
        start.elapsed().as_secs_f64(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {iterations} mutations failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_mutations_reach_every_kind_and_find_the_numbers() {
    // the fuzzer's own coverage: every mutation kind occurs, and the number spans it replaces
    // are real numbers of the files
    let seeds = seeds();
    let mut kinds = std::collections::BTreeSet::new();
    let mut rng = Rng(7);
    for _ in 0..500 {
        let s = &seeds[below(&mut rng, seeds.len())];
        for k in mutate(&s.text, s.is_task, &mut rng).1 {
            kinds.insert(k);
        }
    }
    for k in [
        "byte-flip",
        "number",
        "delete-line",
        "duplicate-line",
        "swap-lines",
        "swap-name",
        "junk",
        "truncate",
    ] {
        assert!(kinds.contains(k), "{k} never drawn: {kinds:?}");
    }
    let text = "<origin xyz=\"0 -0.150 1e-3\"/> step: 0.5";
    let spans: Vec<&str> = numbers(text).iter().map(|&(a, b)| &text[a..b]).collect();
    assert_eq!(spans, ["0", "-0.150", "1e-3", "0.5"]);
}

#[test]
fn an_axis_with_a_huge_component_is_its_direction() {
    // regression found by the fuzzer (DESIGN 17.3): an axis such as `0 1 -1e308` (a mutation
    // of joint_6_t's `0 1 0`) was normalised through an overflowing norm to the zero vector,
    // and refused with "the axis of joint 'joint_6_t' lies NaN m from the base"; `0 1e308 1`
    // is the direction +y, the same as `0 1 0`
    let base = common::base_urdf();
    let axis6 = "<axis xyz=\"0 1 0\"/>\n    <limit lower=\"-3.4906585\"";
    let with = |axis: &str| {
        let text = common::edit(
            &base,
            axis6,
            &format!("<axis xyz=\"{axis}\"/>\n    <limit lower=\"-3.4906585\""),
        );
        Robot::load(&LoadOptions::text(&text, Path::new("huge.urdf")))
    };
    let huge = with("0 1e308 1").expect("a valid axis direction");
    let plain = with("0 1 0").expect("the same direction");
    let (a, b) = (huge.joints[5].axis_at_zero, plain.joints[5].axis_at_zero);
    assert!(
        (a.w - b.w).norm() < 1e-15 && (a.v - b.v).norm() < 1e-15,
        "{a:?} vs {b:?}"
    );
}
