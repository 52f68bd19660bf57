//! Mutation fuzzer over the shipped inputs (DESIGN 17.2): deterministic, seeded mutations of
//! `urdf/*.urdf`, `tests/data/*.urdf` and `tasks/*.yaml` (byte flips, numbers replaced by
//! extremes such as 1e308, NaN, -0 and huge exponents, lines deleted, duplicated or swapped,
//! tags and keys swapped, junk inserted, truncation, and the pre-scan bypasses of issue 25: a
//! quote in a tag name, `? >` in a processing instruction, every YAML line break, each with deep
//! nesting after it half the time), each fed to the library loaders and, where it loads,
//! planned (one case, under a watchdog); a sample also goes through the `wristcross` binary.
//! The property: a typed error with a message, or a result; never a panic, a hang, an abort or
//! a signal, and no `NaN` in a message; and the pre-scan's verdict agrees with the parsers' own
//! nesting (RustyXML's events, serde_yaml's `Value`).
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
use wristcross::exit_codes;
use wristcross::kinematics::LoadOptions;
use wristcross::kinematics::Robot;
use wristcross::kinematics::RobotModel;
use wristcross::task::{parse_task, Task, TaskError};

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

/// The line breaks of YAML as libyaml reads them (LF aside): CR, CR LF, NEL, LS, PS. A scanner
/// that ended lines at LF alone read the line after any other as part of a comment (issue 25
/// item 2).
const YAML_BREAKS: &[&str] = &["\r", "\r\n", "\u{85}", "\u{2028}", "\u{2029}"];

/// Processing instructions as the XML parser reads them: it ends one at the first `>` after a
/// `?`, so `<?p ? >` is whole, where a scanner waiting for `?>` read on (issue 25 item 1).
const INSTRUCTIONS: &[&str] = &[
    "<?p ? >",
    "<?p?>",
    "<? ? >",
    "<?p > ?>",
    "<?p ?? >",
    "<?xml version='1.0' ? >",
];

/// Levels of the nesting inserted after a pre-scan bypass: just over the limit of 64, a few
/// hundred, and as deep as overflowed the stack (XML) or took minutes to parse (YAML).
const DEEP_LEVELS: &[usize] = &[65, 300, 5_000, 30_000];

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
    let kind = match below(rng, 11) {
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
            let i = char_at(&s, rng);
            let junk = JUNK[below(rng, JUNK.len())];
            out = format!("{}{junk}{}", &s[..i], &s[i..]).into_bytes();
            "junk"
        }
        9 | 10 => return bypass(&s, is_task, rng),
        _ => {
            out.truncate(below(rng, out.len() + 1));
            "truncate"
        }
    };
    (out, kind)
}

/// A char boundary of `s` at random (up to its length).
fn char_at(s: &str, rng: &mut Rng) -> usize {
    let i = below(rng, s.len() + 1);
    (0..=i).rev().find(|&k| s.is_char_boundary(k)).unwrap_or(0)
}

/// Nesting `DEEP_LEVELS` deep at random: XML elements `<b>` (closed half the time), YAML flow
/// collections or block sequences (`- - - …`).
fn deep(is_task: bool, rng: &mut Rng) -> String {
    let n = DEEP_LEVELS[below(rng, DEEP_LEVELS.len())];
    let closed = below(rng, 2) == 0;
    let (open, close) = match (is_task, below(rng, 3)) {
        (false, _) => ("<b>", "</b>"),
        (true, 0) => ("[", "]"),
        (true, 1) => ("{a: ", "}"),
        (true, _) => ("- ", ""),
    };
    let mut d = open.repeat(n);
    if closed {
        d.push_str(&close.repeat(n));
    }
    d
}

/// A pre-scan bypass of issue 25 (items 1, 2), with nesting `DEEP_LEVELS` deep after it half
/// the time. A URDF: a quote inserted into a tag name (`<lin'k`, the nesting after that tag's
/// `>`), or a processing instruction with `? >` ([`INSTRUCTIONS`]); a task: one of
/// [`YAML_BREAKS`] in place of one LF or of all, or inserted anywhere, or a comment ended by
/// one (`# x` + break).
fn bypass(s: &str, is_task: bool, rng: &mut Rng) -> (Vec<u8>, &'static str) {
    let with_deep = below(rng, 2) == 0;
    let (text, at, kind) = if is_task {
        let br = YAML_BREAKS[below(rng, YAML_BREAKS.len())];
        let lfs: Vec<usize> = s.match_indices('\n').map(|(i, _)| i).collect();
        match below(rng, 4) {
            0 if !lfs.is_empty() => {
                let i = lfs[below(rng, lfs.len())];
                (
                    format!("{}{br}{}", &s[..i], &s[i + 1..]),
                    i + br.len(),
                    "yaml-break",
                )
            }
            1 => {
                let all = s.replace('\n', br);
                let at = all.find(br).map_or(0, |k| k + br.len());
                (all, at, "yaml-break-all")
            }
            2 => {
                let i = char_at(s, rng);
                (
                    format!("{}{br}{}", &s[..i], &s[i..]),
                    i + br.len(),
                    "yaml-break",
                )
            }
            _ => {
                let i = char_at(s, rng);
                let c = format!("# x{br}");
                (
                    format!("{}{c}{}", &s[..i], &s[i..]),
                    i + c.len(),
                    "comment-break",
                )
            }
        }
    } else {
        let tags: Vec<(usize, usize)> = names(s, false)
            .into_iter()
            .filter(|&(a, _)| s.as_bytes()[a - 1] == b'<')
            .collect();
        if below(rng, 2) == 0 && !tags.is_empty() {
            let (a, b) = tags[below(rng, tags.len())];
            let q = ["'", "\""][below(rng, 2)];
            let i = a + below(rng, b - a + 1);
            let text = format!("{}{q}{}", &s[..i], &s[i..]);
            let end = text[i..].find('>').map_or(text.len(), |k| i + k + 1);
            (text, end, "quote-in-tag")
        } else {
            let i = char_at(s, rng);
            let pi = INSTRUCTIONS[below(rng, INSTRUCTIONS.len())];
            (
                format!("{}{pi}{}", &s[..i], &s[i..]),
                i + pi.len(),
                "instruction",
            )
        }
    };
    if !with_deep {
        return (text.into_bytes(), kind);
    }
    let d = deep(is_task, rng);
    let kind = match kind {
        "yaml-break" => "yaml-break+deep",
        "yaml-break-all" => "yaml-break-all+deep",
        "comment-break" => "comment-break+deep",
        "quote-in-tag" => "quote-in-tag+deep",
        _ => "instruction+deep",
    };
    (
        format!("{}{d}{}", &text[..at], &text[at..]).into_bytes(),
        kind,
    )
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

/// The task pre-scan's limit on nesting (DESIGN 10, "Bounded parsing").
const YAML_LIMIT: usize = 64;

/// A differential check of the task pre-scan on a text it let through: the YAML parser's own
/// nesting of collections (the sequences and mappings of the text parsed as a `Value`) must be
/// within [`YAML_LIMIT`], since the pre-scan counts more where unsure, never less; the parser's
/// recursion limit (128) being reached is the same failure. A text with an alias (`*a`) is not
/// checked: the `Value` holds a copy of the anchored node where the text holds a name, deeper
/// than the text nests.
fn parser_nesting_within_limit(text: &str) -> Result<(), String> {
    if text.contains('*') {
        return Ok(());
    }
    match serde_yaml::from_str::<serde_yaml::Value>(text) {
        Ok(v) if value_depth(&v) > YAML_LIMIT => Err(format!(
            "the pre-scan let through YAML that the parser nests {} levels deep (limit \
             {YAML_LIMIT})",
            value_depth(&v)
        )),
        Err(e) if e.to_string().contains("recursion limit exceeded") => Err(format!(
            "the pre-scan let through YAML nested past the parser's recursion limit: {e}"
        )),
        _ => Ok(()),
    }
}

/// Collections nested in `v` (a scalar: 0).
fn value_depth(v: &serde_yaml::Value) -> usize {
    use serde_yaml::Value;
    match v {
        Value::Sequence(s) => 1 + s.iter().map(value_depth).max().unwrap_or(0),
        Value::Mapping(m) => {
            1 + m
                .iter()
                .map(|(k, v)| value_depth(k).max(value_depth(v)))
                .max()
                .unwrap_or(0)
        }
        Value::Tagged(t) => value_depth(&t.value),
        _ => 0,
    }
}

/// Loads (and where it loads, plans) one mutated input in the library; the outcome's kind.
/// The pre-scan's verdict is checked against the parser's own reading of the text
/// ([`parser_nesting_within_limit`], [`xml_prescan_agrees`]).
fn library(text: String, file: String, is_task: bool, rng_pick: usize) -> Result<String, String> {
    let path = repo_file(&file);
    if is_task {
        task_outcome(&text, &path)
    } else {
        let outcome = urdf_outcome(&text, &path, rng_pick)?;
        xml_prescan_agrees(&text, &outcome)?;
        Ok(outcome)
    }
}

/// A mutated task validated, its robot loaded and its first case planned.
fn task_outcome(text: &str, path: &Path) -> Result<String, String> {
    let nan = text.to_ascii_lowercase().contains("nan");
    let task = parse_task(text, path);
    if !matches!(
        task,
        Err(TaskError::TooDeep { .. } | TaskError::TooLarge { .. })
    ) {
        parser_nesting_within_limit(text)?;
    }
    let task = match task {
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
}

/// A mutated URDF loaded (tip and tool length by `rng_pick`), classified and planned at one
/// deflection.
fn urdf_outcome(text: &str, path: &Path, rng_pick: usize) -> Result<String, String> {
    let nan = text.to_ascii_lowercase().contains("nan");
    let tip = [None, Some("tcp"), Some("tool0")][rng_pick % 3];
    let robot = match Robot::load(&LoadOptions {
        tip,
        tool_length_m: 0.1 * (rng_pick % 4) as f64,
        ..LoadOptions::text(text, path)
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

/// The URDF pre-scan's limits (DESIGN 10, "Bounded parsing").
const XML_DEPTH_LIMIT: usize = 64;
const XML_NODES_LIMIT: usize = 100_000;

/// A URDF as RustyXML's own parser reads it (`xml::Parser`, the tokenizer the pre-scan
/// transcribes), event by event, up to its first error.
struct ParserView {
    /// The deepest nesting of its start and end tags (`<a/>` included).
    depth: usize,
    /// Elements, attributes, text runs, comments, CDATA sections, processing instructions.
    nodes: usize,
    /// Whether it read to the end without an error.
    clean: bool,
}

fn parser_view(text: &str) -> ParserView {
    let mut parser = xml::Parser::new();
    parser.feed_str(text);
    let mut v = ParserView {
        depth: 0,
        nodes: 0,
        clean: true,
    };
    let mut open = 0usize;
    for event in parser {
        match event {
            Ok(xml::Event::ElementStart(tag)) => {
                open += 1;
                v.depth = v.depth.max(open);
                v.nodes += 1 + tag.attributes.len();
            }
            Ok(xml::Event::ElementEnd(_)) => open = open.saturating_sub(1),
            Ok(_) => v.nodes += 1,
            Err(_) => {
                v.clean = false;
                break;
            }
        }
    }
    v
}

/// A differential check of the URDF pre-scan against the parser: a text the parser nests more
/// than 64 levels deep is refused as too deep, one it reads as more than 100,000 nodes is
/// refused; and where the parser reads the whole text without an error (so the pre-scan, its
/// transcription, reads the same), a refusal as too deep means the parser nests that deep too.
/// Not checked: a text with 255 `]` in a row, whose parser's counter would overflow (a panic in
/// this build; the pre-scan refuses it).
fn xml_prescan_agrees(text: &str, outcome: &str) -> Result<(), String> {
    if text.contains(&"]".repeat(255)) {
        return Ok(());
    }
    let v = parser_view(text);
    let deep = outcome == "urdf:TooDeep";
    if v.depth > XML_DEPTH_LIMIT && !deep {
        return Err(format!(
            "the parser nests {} levels deep, and the pre-scan let it through ({outcome})",
            v.depth
        ));
    }
    if v.clean && deep && v.depth <= XML_DEPTH_LIMIT {
        return Err(format!(
            "the pre-scan refused as too deep what the parser nests {} levels deep",
            v.depth
        ));
    }
    if v.nodes > XML_NODES_LIMIT && !deep && outcome != "urdf:TooManyNodes" {
        return Err(format!(
            "the parser reads {} nodes, and the pre-scan let it through ({outcome})",
            v.nodes
        ));
    }
    Ok(())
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

/// A task's `../` paths made absolute (from `root`, the crate root), so that it runs from a
/// temporary folder; a URDF as it is.
fn absolute_paths(bytes: &[u8], is_task: bool, root: &str) -> Vec<u8> {
    if is_task {
        String::from_utf8_lossy(bytes)
            .replace("../", &format!("{root}/"))
            .into_bytes()
    } else {
        bytes.to_vec()
    }
}

/// Whether a deep bypass goes through the binary too: every URDF (`inspect` is cheap), and a
/// task the library refused before planning (so `plan` stops as soon).
fn refused_on_load(is_task: bool, outcome: Option<&str>) -> bool {
    !is_task || outcome.is_some_and(|o| o.starts_with("task:") || o.starts_with("robot:"))
}

/// Whether an outcome is a refusal of the pre-scan (the nesting, node or size limits).
fn bound_refusal(outcome: &str) -> bool {
    ["TooDeep", "TooManyNodes", "TooLarge"]
        .iter()
        .any(|v| outcome.ends_with(&format!(":{v}")))
}

/// Runs `work` on a thread named after the mutation's seed, so that a stack overflow, which
/// aborts the process before any report, is printed by the runtime with the seed ("thread
/// 'fuzz seed …' has overflowed its stack").
fn named<T: Send + 'static>(seed: u64, work: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .name(format!("fuzz seed {seed}"))
        .spawn(work)
        .expect("a thread for the mutation")
        .join()
        .unwrap_or_else(|p| std::panic::resume_unwind(p))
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
    let mut deep_codes: BTreeMap<i32, usize> = BTreeMap::new();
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
        let ran = run(DEADLINE, move || {
            named(seed, move || library(text, file, is_task, pick))
        });
        let secs = t.elapsed().as_secs_f64();
        if secs > slowest {
            (slowest, slowest_at) = (secs, seed);
        }
        let what = format!("mutation {i} (seed {seed}) of {} by {kinds:?}", s.file);
        let outcome = match ran {
            Ran::Done(Ok(kind)) => {
                *outcomes.entry(kind.clone()).or_default() += 1;
                Some(kind)
            }
            Ran::Done(Err(m)) => {
                failures.push(format!("{what}: {m}"));
                None
            }
            Ran::Panicked(m) => {
                failures.push(format!("{what}: panicked: {m}"));
                None
            }
            Ran::Hung => {
                failures.push(format!("{what}: no answer within {DEADLINE:?}"));
                None
            }
        };
        let deep = kinds.iter().any(|k| k.ends_with("+deep"));
        if deep && refused_on_load(s.is_task, outcome.as_deref()) {
            // the binary must read it as the library does: what the pre-scan refused, exit 2
            let bounded = outcome.as_deref().is_some_and(bound_refusal);
            let name = Path::new(&s.file).file_name().unwrap_or_default();
            let bytes = absolute_paths(&bytes, s.is_task, &root);
            match cli(&bytes, s.is_task, &name.to_string_lossy()) {
                Ok(c) if bounded && c != exit_codes::BAD_INPUT => failures.push(format!(
                    "{what}: refused by the pre-scan ({outcome:?}), but the binary exited {c}"
                )),
                Ok(c) => *deep_codes.entry(c).or_default() += 1,
                Err(m) => failures.push(format!("{what}, through the binary: {m}")),
            }
        }
        if i % CLI_EVERY == 0 || only.is_some() {
            let bytes = absolute_paths(&bytes, s.is_task, &root);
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
         {cli_codes:?}, of the deep bypasses through it {deep_codes:?}; {} failures",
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
        "yaml-break",
        "yaml-break-all+deep",
        "comment-break+deep",
        "quote-in-tag",
        "quote-in-tag+deep",
        "instruction+deep",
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
