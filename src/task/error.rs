//! Why a task file was refused: [`TaskError`], every message starting with `file:line:column:`
//! (or `file:`) and naming the field at fault.

use std::path::{Path, PathBuf};

/// A position in the task file (both 1-based; u32 keeps [`TaskError`] small).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub column: u32,
}

impl Position {
    /// Line and column from 1 (saturated at `u32::MAX`).
    pub(super) fn new(line: usize, column: usize) -> Position {
        let n = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        Position {
            line: n(line),
            column: n(column),
        }
    }
}

/// Why a task file was refused. Every message starts with `file:line:column:` (or `file:` where
/// no position applies) and names the field at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TaskError {
    /// The file could not be read.
    #[error("{path}: cannot read the task file: {source}")]
    Io {
        /// The task file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file is larger than [`crate::io::bounded::MAX_TASK_BYTES`].
    #[error(
        "{path}: the task file is larger than the limit of {}{}",
        crate::io::bounded::bytes_text(*limit),
        crate::error::size_note(*bytes)
    )]
    TooLarge {
        /// The task file.
        path: PathBuf,
        /// Its size, where known.
        bytes: Option<u64>,
        /// The limit (bytes).
        limit: u64,
    },
    /// The YAML nests deeper than [`crate::io::bounded::MAX_YAML_DEPTH`] (checked before parsing,
    /// which takes time quadratic in the depth).
    #[error(
        "{}: the YAML is nested {depth} levels deep; the limit is {limit} (a task nests 3 to 6)",
        place(path, at)
    )]
    TooDeep {
        /// The task file.
        path: PathBuf,
        /// Where the nesting first exceeds the limit.
        at: Option<Position>,
        /// The deepest nesting in the file.
        depth: usize,
        /// The limit.
        limit: usize,
    },
    /// YAML syntax error, wrong type, unknown or missing key (the YAML parser's message, which
    /// names the field and, for an unknown key, the key and the keys allowed).
    #[error("{}: {message}", place(path, at))]
    Yaml {
        /// The task file.
        path: PathBuf,
        /// Where, when the parser knows.
        at: Option<Position>,
        /// The parser's message, without its own position suffix.
        message: String,
    },
    /// A number is NaN or infinite.
    #[error("{}: {field}: {value} is not a finite number", place(path, at))]
    NonFinite {
        /// The task file.
        path: PathBuf,
        /// Where the value is.
        at: Option<Position>,
        /// The field, e.g. `cases[3].deflection`.
        field: String,
        /// The value read.
        value: f64,
    },
    /// A number is outside its range.
    #[error(
        "{}: {field}: {value} is out of range: expected {expected}",
        place(path, at)
    )]
    OutOfRange {
        /// The task file.
        path: PathBuf,
        /// Where the value is.
        at: Option<Position>,
        /// The field, e.g. `pivot`.
        field: String,
        /// The value read, with its unit.
        value: String,
        /// The accepted range, with its unit.
        expected: String,
    },
    /// A case or seam gives none, or more than one, of the keys of which it needs exactly one
    /// (`deflection` or `seam`; `arc` or `line`).
    #[error(
        "{}: {field}: {found}; give exactly one of {expected}",
        place(path, at)
    )]
    OneOf {
        /// The task file.
        path: PathBuf,
        /// Where the case or seam is.
        at: Option<Position>,
        /// The case or seam, e.g. `cases[2].seam`.
        field: String,
        /// What was found, e.g. "neither `arc` nor `line`".
        found: String,
        /// The keys, with their meaning.
        expected: String,
    },
    /// A string field is empty.
    #[error("{}: {field}: must not be empty", place(path, at))]
    Empty {
        /// The task file.
        path: PathBuf,
        /// Where the value is.
        at: Option<Position>,
        /// The field.
        field: String,
    },
    /// A file the task names (`robot`, `reference`) is missing, or not a file.
    #[error(
        "{}: {field}: {resolved} {problem} ({})",
        place(path, at),
        file_note(*relative, path)
    )]
    MissingFile {
        /// The task file.
        path: PathBuf,
        /// Where the value is.
        at: Option<Position>,
        /// The field: `robot` or `reference`.
        field: &'static str,
        /// The path, resolved against the task file's directory.
        resolved: PathBuf,
        /// Whether the path was written relative (to the task file's directory).
        relative: bool,
        /// What is wrong with it, e.g. `does not exist`.
        problem: String,
    },
    /// Both `cases` and `sweep` are given.
    #[error(
        "{}: cases, sweep: the task has both `cases` and `sweep`; give exactly one of the two",
        place(path, at)
    )]
    CasesAndSweep {
        /// The task file.
        path: PathBuf,
        /// Where the sweep is.
        at: Option<Position>,
    },
    /// Neither `cases` nor `sweep` is given.
    #[error(
        "{path}: cases, sweep: the task has neither `cases` (a list of deflections) nor `sweep` \
         (from, to, step); give exactly one of the two"
    )]
    NoCases {
        /// The task file.
        path: PathBuf,
    },
    /// `cases` is an empty list.
    #[error(
        "{}: cases: the list is empty; give at least one case",
        place(path, at)
    )]
    EmptyCases {
        /// The task file.
        path: PathBuf,
        /// Where the list is.
        at: Option<Position>,
    },
    /// The sweep cannot generate cases (zero step, step of the wrong sign, too many cases).
    #[error("{}: {field}: {reason}", place(path, at))]
    BadSweep {
        /// The task file.
        path: PathBuf,
        /// Where the value is.
        at: Option<Position>,
        /// The field, e.g. `sweep.step`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A case name cannot be used as a file name.
    #[error(
        "{}: {field}: '{name}' cannot be used as a case name: {reason}",
        place(path, at)
    )]
    BadName {
        /// The task file.
        path: PathBuf,
        /// Where the name is.
        at: Option<Position>,
        /// The field, e.g. `cases[2].name`.
        field: String,
        /// The name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// Two cases have the same name (ignoring case).
    #[error(
        "{}: {field}: case name '{name}'{} is already used by cases[{first}]; case names must be \
         unique, ignoring case, since each names an output file",
        place(path, at),
        if *derived { " (derived from the deflection; set `name` to choose another)" } else { "" }
    )]
    DuplicateName {
        /// The task file.
        path: PathBuf,
        /// Where the second case is.
        at: Option<Position>,
        /// The second case's field, e.g. `cases[3].name`.
        field: String,
        /// The name.
        name: String,
        /// Whether the name is the default one, derived from the deflection.
        derived: bool,
        /// The index of the case that has it first (in `Task::cases`, which is the file's
        /// `cases` list).
        first: usize,
    },
    /// A number written as an integer in YAML 1.1's hexadecimal, octal or binary notation
    /// (`0x2`, `0o7`, `0b1`): the task's numbers are decimal (DESIGN 8).
    #[error(
        "{}: {field}: `{written}` is {notation} integer (YAML 1.1 notation), where \
         {} is expected; the task's numbers are written in decimal",
        place(path, at),
        number_kind(field)
    )]
    NotDecimal {
        /// The task file.
        path: PathBuf,
        /// Where the number is.
        at: Option<Position>,
        /// The field, e.g. `cases[0].deflection`.
        field: String,
        /// The number as written.
        written: String,
        /// `a hexadecimal`, `an octal` or `a binary`.
        notation: &'static str,
    },
    /// Two fields that exclude each other are both given (`traversal_rate` and `speed`).
    #[error(
        "{}: {second}: the task gives both `{first}` and `{second}`; give at most one of the two",
        place(path, at)
    )]
    Exclusive {
        /// The task file.
        path: PathBuf,
        /// Where the second field is.
        at: Option<Position>,
        /// The first field.
        first: &'static str,
        /// The second field, the one located.
        second: &'static str,
    },
    /// An entry of `controller` is refused: a joint the URDF does not have, a joint named
    /// twice, a sign other than ±1 (DESIGN 14.4).
    #[error("{}: {field}: {reason}", place(path, at))]
    BadController {
        /// The task file.
        path: PathBuf,
        /// Where the entry is.
        at: Option<Position>,
        /// The field, e.g. `controller.joint_4_r.sign`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The robot description refuses the task's `tip` (no such link, or a chain from the root
    /// that does not have six moving joints); the URDF's own message follows the task's line.
    #[error("{}: tip: {source}", place(path, at))]
    Tip {
        /// The task file.
        path: PathBuf,
        /// Where `tip` is.
        at: Option<Position>,
        /// What the robot description says.
        source: Box<crate::error::RobotError>,
    },
    /// The robot description refuses the task's `root` (no such link, or not an ancestor of
    /// the tip; DESIGN 13.4).
    #[error("{}: root: {source}", place(path, at))]
    Root {
        /// The task file.
        path: PathBuf,
        /// Where `root` is.
        at: Option<Position>,
        /// What the robot description says.
        source: Box<crate::error::RobotError>,
    },
    /// A `posture` that is not one as written (DESIGN 13.1).
    #[error("{}: {field}: {reason}", place(path, at))]
    BadPosture {
        /// The task file.
        path: PathBuf,
        /// Where the field is.
        at: Option<Position>,
        /// The field, e.g. `cases[2].posture.direction`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A `posture` the robot cannot take: an unknown joint, out of reach, beyond a URDF limit
    /// (DESIGN 13).
    #[error("{}: {field}: {source}", place(path, at))]
    Posture {
        /// The task file.
        path: PathBuf,
        /// Where the field is.
        at: Option<Position>,
        /// The field, e.g. `posture.joints.elbow`.
        field: String,
        /// Why.
        source: Box<crate::kinematics::robot::posture::PostureError>,
    },
    /// The task's `output` leads outside the task file's directory, and no `--out` names the
    /// directory instead (DESIGN 10, "Task files from someone else").
    #[error(
        "{}: output: '{}' {escape}; a task file may write only inside its own directory '{}'; \
         to write there anyway, name the directory with --out",
        place(path, at),
        written.display(),
        shown_dir(path.parent().unwrap_or(Path::new(""))).display()
    )]
    OutputOutside {
        /// The task file.
        path: PathBuf,
        /// Where `output` is; `None` for the default `out`.
        at: Option<Position>,
        /// The value as written (`out` when the task gives none).
        written: PathBuf,
        /// How it leaves the directory.
        escape: OutputEscape,
    },
}

/// How a task's `output` leaves the task file's directory ([`TaskError::OutputOutside`]).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum OutputEscape {
    /// An absolute path: it names the same place wherever the task is unpacked.
    Absolute,
    /// A `..` climbs above the task file's directory.
    ParentDir,
    /// A symbolic link on the way resolves it outside; the directory it resolves to.
    Link {
        /// Where the output directory resolves to.
        resolved: PathBuf,
    },
    /// The task file's directory or a directory on the way cannot be resolved.
    Unresolved {
        /// The operating system's reason.
        reason: String,
    },
}

impl std::fmt::Display for OutputEscape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutputEscape::Absolute => f.write_str("is an absolute path"),
            OutputEscape::ParentDir => {
                f.write_str("climbs out of the task file's directory by '..'")
            }
            OutputEscape::Link { resolved } => write!(
                f,
                "resolves through a symbolic link to '{}', outside the task file's directory",
                resolved.display()
            ),
            OutputEscape::Unresolved { reason } => write!(f, "cannot be resolved ({reason})"),
        }
    }
}

/// `file:line:column`, or `file` without a position.
pub(crate) fn place(path: &Path, at: &Option<Position>) -> String {
    match at {
        Some(p) => format!("{}:{}:{}", path.display(), p.line, p.column),
        None => path.display().to_string(),
    }
}

/// How a path in the task was resolved, for [`TaskError::MissingFile`].
fn file_note(relative: bool, task: &Path) -> String {
    if relative {
        let dir = task.parent().unwrap_or(Path::new(""));
        format!(
            "the path is relative to the task file's directory '{}'",
            shown_dir(dir).display()
        )
    } else {
        "an absolute path".to_string()
    }
}

/// The directory as a user reads it: `.` for the working directory.
fn shown_dir(dir: &Path) -> &Path {
    if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    }
}
/// What a number field holds, for the refusal of a number written in another notation than
/// decimal: by the field's last key (`cases[2].deflection`: degrees).
pub(super) fn number_kind(field: &str) -> &'static str {
    let last = field.rsplit('.').next().unwrap_or(field);
    let key = last.split('[').next().unwrap_or(last);
    if field.contains(".joints.") || field.contains(".near.") {
        return "an angle in degrees";
    }
    match key {
        "deflection" | "window" | "from" | "to" | "step" | "offset" => "an angle in degrees",
        "tool_length" | "pivot" | "radius" => "a length in metres",
        "pivot_point" | "start" | "end" | "tcp" => "a coordinate in metres",
        "pivot_direction" | "tool_direction" | "direction" => "a direction component",
        "traversal_rate" => "a rate in rad/s",
        "speed" => "a speed in m/s",
        "sample_period" => "a period in seconds",
        "rate_limit" => "a ratio |C4/C9|",
        "acceleration_limit" => "an acceleration in rad/s²",
        "sign" => "a sign (1 or -1)",
        "order" => "the series order (an integer)",
        _ => "a number",
    }
}
