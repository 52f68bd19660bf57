//! Typed errors of the library, one enum per concern. Every variant names the file and the
//! element at fault and carries the numbers a user needs to fix the input.

use crate::kinematics::joints::{JointSet, Theta9Display};
use crate::kinematics::wrist::WristClass;
use std::path::PathBuf;

/// Why a robot description could not be turned into a 6R chain with a tool on the joint-6 axis.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// The file could not be read.
    #[error("{path}: cannot read the robot description: {source}")]
    Io {
        /// The URDF file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file is larger than [`crate::io::bounded::MAX_URDF_BYTES`].
    #[error(
        "{path}: the robot description is larger than the limit of {}{}",
        crate::io::bounded::bytes_text(*limit),
        size_note(*bytes)
    )]
    TooLarge {
        /// The URDF file.
        path: PathBuf,
        /// Its size, where known.
        bytes: Option<u64>,
        /// The limit (bytes).
        limit: u64,
    },
    /// XML elements nest deeper than [`crate::io::bounded::MAX_XML_DEPTH`] (checked before
    /// parsing, whose recursion would otherwise exhaust the stack).
    #[error(
        "{path}:{line}: XML elements nested {depth} levels deep; the limit is {limit} (a URDF \
         nests about 5)"
    )]
    TooDeep {
        /// The URDF file.
        path: PathBuf,
        /// The line where the nesting first exceeds the limit.
        line: usize,
        /// The deepest nesting in the file.
        depth: usize,
        /// The limit.
        limit: usize,
    },
    /// The XML holds more nodes than [`crate::io::bounded::MAX_XML_NODES`] (checked before
    /// parsing, whose tree of them would take gigabytes).
    #[error(
        "{path}: the XML holds {nodes} nodes (elements, attributes, text runs, comments); the \
         limit is {limit} (a URDF holds a few hundred)"
    )]
    TooManyNodes {
        /// The URDF file.
        path: PathBuf,
        /// The nodes in the file.
        nodes: usize,
        /// The limit.
        limit: usize,
    },
    /// A xacro file (or a URDF still holding `xacro:` elements) was given where an expanded URDF
    /// is needed.
    #[error(
        "{path}: this is a xacro file ({what}); run xacro first, e.g. `xacro {path} > robot.urdf`, \
         and give the expanded URDF"
    )]
    Xacro {
        /// The file.
        path: PathBuf,
        /// What gave it away, e.g. `an <xacro:macro> element at line 12`.
        what: String,
    },
    /// The XML is malformed or does not follow the URDF schema.
    #[error("{path}: malformed URDF: {message}")]
    Malformed {
        /// The URDF file.
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// A number in a joint is NaN or infinite.
    #[error("{path}: joint '{joint}': {field} is not a finite number ({value})")]
    NonFinite {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
        /// The attribute, e.g. `origin xyz`.
        field: &'static str,
        /// The value as read.
        value: String,
    },
    /// A moving joint's axis is the zero vector.
    #[error("{path}: joint '{joint}': axis xyz=\"{axis}\" has zero length")]
    ZeroAxis {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
        /// The axis as read.
        axis: String,
    },
    /// A joint of a kind the method cannot handle lies on the chain.
    #[error(
        "{path}: joint '{joint}' is {kind}: the robot chain may hold only revolute, continuous \
         and fixed joints{hint}"
    )]
    UnsupportedJoint {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
        /// Its URDF type.
        kind: String,
        /// What to do about it (empty, or a sentence led by "; ").
        hint: String,
    },
    /// The requested root link does not exist.
    #[error("{path}: root link '{root}' does not exist (links: {links})")]
    NoSuchRoot {
        /// The URDF file.
        path: PathBuf,
        /// The requested link.
        root: String,
        /// The links the file has.
        links: String,
    },
    /// The requested root link is not on the path from the tree's root to the tip.
    #[error(
        "{path}: root link '{root}' is not an ancestor of the tip link '{tip}': the chain \
         cannot start there (the tip's ancestors, from the tree's root: {ancestors})"
    )]
    RootNotAncestor {
        /// The URDF file.
        path: PathBuf,
        /// The requested link.
        root: String,
        /// The tip link.
        tip: String,
        /// The links from the tree's root to the tip, comma separated.
        ancestors: String,
    },
    /// A mimic joint lies on the chain.
    #[error(
        "{path}: joint '{joint}' mimics joint '{leader}': mimic joints are not supported on the \
         robot chain"
    )]
    Mimic {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
        /// The joint it follows.
        leader: String,
    },
    /// The chain does not have exactly six moving joints.
    #[error(
        "{path}: the chain from link '{root}' to link '{tip}' has {count} moving joints \
         ({names}); the method needs exactly 6"
    )]
    WrongDof {
        /// The URDF file.
        path: PathBuf,
        /// Root link.
        root: String,
        /// Tip link.
        tip: String,
        /// How many moving joints.
        count: usize,
        /// Their names, comma separated.
        names: String,
    },
    /// The requested tip link does not exist.
    #[error("{path}: tip link '{tip}' does not exist (links: {links})")]
    NoSuchTip {
        /// The URDF file.
        path: PathBuf,
        /// The requested link.
        tip: String,
        /// The links the file has.
        links: String,
    },
    /// No tip link could be chosen automatically.
    #[error("{path}: cannot choose the tip link: {reason}; name it with --tip LINK (in a task: `tip: LINK`)")]
    AmbiguousTip {
        /// The URDF file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The document's root element is not `<robot>`.
    #[error("{path}: the root element is <{found}>, not <robot>: not a URDF robot description")]
    NotARobot {
        /// The file.
        path: PathBuf,
        /// The root element found.
        found: String,
    },
    /// A link or joint has an empty name (the CSV would have a column `_deg`, and a task's
    /// `controller: {"": ...}` would name it).
    #[error(
        "{path}: {what} {number} of the file (<{what}>) has an empty name; every link and joint \
         needs one"
    )]
    EmptyName {
        /// The URDF file.
        path: PathBuf,
        /// `link` or `joint`.
        what: &'static str,
        /// Which of the file's links or joints, from 1.
        number: usize,
    },
    /// Two links or two joints share a name (the CSV would have two columns of one name).
    #[error("{path}: two {what}s are named '{name}'")]
    DuplicateName {
        /// The URDF file.
        path: PathBuf,
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A joint's limits make no sense: lower above upper, or a negative velocity.
    #[error("{path}: joint '{joint}': {problem}")]
    BadLimit {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
        /// What is wrong, with the numbers.
        problem: String,
    },
    /// A link is the child of two joints.
    #[error("{path}: link '{link}' has two parents (joints '{first}' and '{second}')")]
    TwoParents {
        /// The URDF file.
        path: PathBuf,
        /// The link.
        link: String,
        /// One joint.
        first: String,
        /// The other joint.
        second: String,
    },
    /// The joints form a closed cycle.
    #[error("{path}: the joints form a cycle through link '{link}'")]
    Cycle {
        /// The URDF file.
        path: PathBuf,
        /// A link on the cycle.
        link: String,
    },
    /// A joint refers to a link the file does not define.
    #[error("{path}: joint '{joint}' refers to link '{link}', which is not defined")]
    UnknownLink {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// The TCP is not on the joint-6 axis (Section 2 needs it there).
    #[error(
        "{path}: the tip link '{tip}' origin is {distance_m:.6} m off the joint-6 axis; the \
         method needs the tool contact point on that axis (Section 2)"
    )]
    ToolOffAxis {
        /// The URDF file.
        path: PathBuf,
        /// The tip link.
        tip: String,
        /// How far off (m).
        distance_m: f64,
    },
    /// A revolute joint on the chain has no `<limit>` (URDF requires one), or a zero range.
    #[error(
        "{path}: joint '{joint}' is revolute with no <limit lower upper> (or a zero range); give \
         its limits, or make it continuous"
    )]
    MissingLimit {
        /// The URDF file.
        path: PathBuf,
        /// The joint name.
        joint: String,
    },
    /// The tool length given is not usable.
    #[error("{path}: tool length {} m is not a finite number ≥ 0", Num(*value))]
    BadToolLength {
        /// The URDF file.
        path: PathBuf,
        /// The value given.
        value: f64,
    },
    /// The chain's geometry is not that of a robot: a joint axis or the TCP lies farther from
    /// the base than any robot reaches, or is not a finite number (e.g. origins of 1e308).
    #[error(
        "{path}: {what} lies {} from the base, beyond {limit_m} m: not the geometry of a robot \
         (check the origins and the tool length)",
        distance_text(*.distance_m)
    )]
    Unreachable {
        /// The URDF file.
        path: PathBuf,
        /// What, e.g. `the axis of joint 'joint_3_u'` or `the TCP`.
        what: String,
        /// Its distance from the base (m), or NaN where the file's numbers overflow (the message
        /// then says so rather than print NaN: DESIGN 17.3).
        distance_m: f64,
        /// The limit (m).
        limit_m: f64,
    },
}

/// Why the 9-joint loop of a robot could not be built (Section 2; DESIGN 3.1).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoopError {
    /// The robot description was refused.
    #[error(transparent)]
    Robot(Box<RobotError>),
    /// The wrist has no posture with ω4 ∥ ω6, where the virtual joints are constructed.
    #[error("{}; the method needs a posture with ω4 ∥ ω6", class.describe())]
    NoParallelPosture {
        /// What the wrist is.
        class: WristClass,
    },
    /// As [`LoopError::NoParallelPosture`], for the robot of a file.
    #[error("{}: {}; the method needs a posture with ω4 ∥ ω6", urdf.display(), class.describe())]
    NoParallelPostureIn {
        /// The URDF file.
        urdf: PathBuf,
        /// What the wrist is.
        class: WristClass,
    },
}

impl LoopError {
    /// The process exit code for this error: always bad input.
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::BAD_INPUT
    }
}

/// The stages of the method, each with the section of the paper it implements; an error names
/// the stage it happened in ([`SeriesError::InStage`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Locating the singularity (Section 3.1): [`crate::method::locate`].
    Locate,
    /// The least-maximum deviation (Section 3.2): [`crate::method::least_max`].
    LeastMax,
    /// The actual path over the analysis window (Section 3.4): [`crate::method::classes`].
    ActualPath,
    /// Intercepts and θ9sing (Sections 3.3, 3.4, 4.1): [`crate::method::intercept`],
    /// [`crate::method::singular`].
    Intercepts,
    /// Executing the avoidance maneuver and the actual path on either side (Section 3.5):
    /// [`crate::method::maneuver::execute`].
    Execute,
}

impl Stage {
    /// The section(s) of the paper the stage implements.
    pub fn section(&self) -> &'static str {
        match self {
            Stage::Locate => "Section 3.1",
            Stage::LeastMax => "Section 3.2",
            Stage::ActualPath => "Section 3.4",
            Stage::Intercepts => "Sections 3.3, 3.4, 4.1",
            Stage::Execute => "Section 3.5",
        }
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self {
            Stage::Locate => "locating the singularity",
            Stage::LeastMax => "least-maximum deviation",
            Stage::ActualPath => "actual path over the window",
            Stage::Intercepts => "intercepts and θ9sing",
            Stage::Execute => "executing the maneuver",
        };
        write!(f, "{what} ({})", self.section())
    }
}

/// What a path-following move was doing, for [`SeriesError::TooManySteps`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Move {
    /// Driving a joint (0-based index) to a target angle (rad).
    DriveJoint {
        /// The joint.
        joint: usize,
        /// The target (rad).
        target_rad: f64,
    },
    /// `findZeroAngleDerivative(d)` on a joint (0-based index; Appendix B).
    FindZero {
        /// The joint.
        joint: usize,
        /// The order of the derivative.
        d: usize,
    },
    /// The least-maximum search (Section 3.2).
    LeastMax,
    /// Tracing the actual path.
    ActualPath,
    /// Tracing the actual path while joint 4 spins through turns without θ9 advancing.
    ActualPathSpinning,
    /// Tracing an adjusted path.
    AdjustedPath,
    /// Executing the avoidance maneuver (Section 3.5).
    Maneuver,
}

impl std::fmt::Display for Move {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Move::DriveJoint { joint, target_rad } => write!(
                f,
                "driving joint {} to {target_rad:.6} rad",
                crate::kinematics::joints::number(*joint)
            ),
            Move::FindZero { joint, d } => write!(
                f,
                "finding a zero of derivative {d} of joint {}",
                crate::kinematics::joints::number(*joint)
            ),
            Move::LeastMax => f.write_str("the least-maximum search"),
            Move::ActualPath => f.write_str("the actual path"),
            Move::ActualPathSpinning => f.write_str("the actual path (joint 4 spinning)"),
            Move::AdjustedPath => f.write_str("the adjusted path"),
            Move::Maneuver => f.write_str("the avoidance maneuver"),
        }
    }
}

/// `: it is N bytes (x MiB)`, or nothing where the size is unknown (a device, a pipe).
pub(crate) fn size_note(bytes: Option<u64>) -> String {
    bytes.map_or(String::new(), |b| {
        format!(": it is {}", crate::io::bounded::bytes_text(b))
    })
}

/// Why a series expansion or a path-following step failed (Appendix A; Section 3.5).
///
/// Boxed sources keep the enum small enough to pass by value.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum SeriesError {
    /// The roles do not name exactly six passive joints.
    #[error("joint roles: {count} passive joints; the loop closure needs exactly six")]
    PassiveCount {
        /// How many passive joints the roles name.
        count: usize,
    },
    /// The series order is outside what the expansion supports.
    #[error("joint roles: series order {order} is outside 1..={max}")]
    OrderOutOfRange {
        /// The order asked for.
        order: usize,
        /// The highest order supported.
        max: usize,
    },
    /// The number of guided joints and of virtual displacements differ, or exceed the maximum.
    #[error(
        "joint roles: {guided} guided joints but {virtuals} virtual displacements (at most {max})"
    )]
    GuidedMismatch {
        /// Guided joints.
        guided: usize,
        /// Virtual displacements.
        virtuals: usize,
        /// The most supported.
        max: usize,
    },
    /// A guiding coefficient is assigned to two joints, or is out of range.
    #[error("joint roles: guiding coefficient {coefficient} assigned twice or out of range")]
    GuideAssignment {
        /// The coefficient's index.
        coefficient: usize,
    },
    /// The passive joints' screws are (nearly) linearly dependent: a singularity of that set.
    #[error(
        "the passive joints {joints} are singular (smallest pivot {pivot:.3e}) at θ9 = {theta9:.6}"
    )]
    SingularPassive {
        /// The passive joints.
        joints: JointSet,
        /// Smallest |pivot| of the LU factorisation, relative to the largest.
        pivot: f64,
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
    },
    /// The Newton corrector's joints are singular at the posture it reached: it cannot move.
    #[error(
        "corrector: the joints {joints} are singular at θ9 = {theta9:.6} (closure error \
         {position_m:.3e} m, {angle_deg:.3e}°)"
    )]
    SingularCorrector {
        /// The joints the corrector moves.
        joints: JointSet,
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
        /// TCP position error left (m).
        position_m: f64,
        /// Rotation error left (deg).
        angle_deg: f64,
    },
    /// The guiding conditions cannot be met (their matrix is singular).
    #[error("the guiding conditions are singular at θ9 = {theta9:.6}")]
    SingularGuide {
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
    },
    /// The closure error after a step exceeds the threshold even at the smallest step.
    #[error(
        "closure error {position_m:.3e} m, {angle_deg:.3e}° exceeds {limit_m:.1e} m after a step \
         of {step:.3e} at θ9 = {theta9:.6}"
    )]
    ClosureExceeded {
        /// TCP position error (m).
        position_m: f64,
        /// Rotation error (deg).
        angle_deg: f64,
        /// The position threshold (m).
        limit_m: f64,
        /// The step length (in the path parameter).
        step: f64,
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
    },
    /// A step produced a value that is not a finite number: the numbers of the task or the
    /// robot are beyond what the series can carry (the step stops where it first appears).
    #[error(
        "a step of {step:.3e} at θ9 = {theta9:.6} gave non-finite joint angles: the inputs \
         (lengths, limits, ratios) are beyond what the method can carry"
    )]
    NonFinite {
        /// The step length.
        step: f64,
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
    },
    /// A move did not reach its end in the allowed number of steps.
    #[error("{what} did not finish within {steps} steps (reached θ9 = {theta9:.6})")]
    TooManySteps {
        /// What was being followed.
        what: Move,
        /// The step budget.
        steps: usize,
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
    },
    /// The series allows only a vanishing step: the path meets a singularity of the roles.
    #[error(
        "the series allows only a step of {step:.3e} at θ9 = {theta9:.6}: the path meets a \
         singularity it cannot pass with these roles (e.g. the arm at full reach)"
    )]
    StepTooSmall {
        /// The step allowed.
        step: f64,
        /// Where it happened: θ9 (paper sign, with its unit).
        theta9: Theta9Display,
    },
    /// A failure inside one stage of the analysis.
    #[error("{stage}: {source}")]
    InStage {
        /// The stage, with its section of the paper.
        stage: Stage,
        /// What went wrong.
        source: Box<SeriesError>,
    },
    /// A corrector did not converge.
    #[error("corrector did not converge: closure error {position_m:.3e} m, {angle_deg:.3e}°")]
    CorrectorFailed {
        /// TCP position error (m).
        position_m: f64,
        /// Rotation error (deg).
        angle_deg: f64,
    },
}

impl SeriesError {
    /// This error as having happened in `stage`.
    pub fn in_stage(self, stage: Stage) -> SeriesError {
        SeriesError::InStage {
            stage,
            source: Box::new(self),
        }
    }

    /// The process exit code for this error: an internal failure of the method.
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::INTERNAL
    }
}

impl RobotError {
    /// The refusal of `path`'s XML by [`crate::io::bounded::xml_check`], before parsing.
    pub fn refused_xml(path: &std::path::Path, refusal: crate::io::bounded::XmlRefusal) -> Self {
        use crate::io::bounded::{XmlRefusal, MAX_XML_DEPTH, MAX_XML_NODES};
        let path = path.to_path_buf();
        match refusal {
            XmlRefusal::TooDeep(deep) => RobotError::TooDeep {
                path,
                line: deep.line,
                depth: deep.depth,
                limit: MAX_XML_DEPTH,
            },
            XmlRefusal::TooManyNodes { nodes } => RobotError::TooManyNodes {
                path,
                nodes,
                limit: MAX_XML_NODES,
            },
            XmlRefusal::CounterOverflow { line, column } => RobotError::Malformed {
                path,
                message: format!(
                    "line {line}, column {column}: 256 `]` in a row in a CDATA section, more \
                     than the XML parser can count"
                ),
            },
        }
    }

    /// The process exit code for this error: always bad input.
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::BAD_INPUT
    }

    /// Whether a named tip link is what the description refuses: it does not exist, or the
    /// chain to it does not have six moving joints.
    pub fn concerns_tip(&self) -> bool {
        matches!(
            self,
            RobotError::NoSuchTip { .. } | RobotError::WrongDof { .. }
        )
    }

    /// Whether a named root link is what the description refuses: it does not exist or is not
    /// the tip's ancestor.
    pub fn concerns_root(&self) -> bool {
        matches!(
            self,
            RobotError::NoSuchRoot { .. } | RobotError::RootNotAncestor { .. }
        )
    }
}

/// A number from the user (or computed from one) as a message shows it: the shortest text that
/// reads back as the same `f64`, in decimals from 1e-4 to 1e9 (`0.25`, `-8`, `5000`) and in
/// scientific notation beyond (`1e308`, `-1.5e-300`), so that a huge or tiny number never prints
/// as hundreds of digits; `NaN`, `inf` as Rust writes them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let a = self.0.abs();
        if self.0 == 0.0 || !a.is_finite() || (1e-4..1e9).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// A number as a message shows it to `.1` decimals: fixed-point below 1e9 in magnitude, and
/// scientific with as many decimals beyond, so that a huge value (an angle of 1e308°) is not
/// printed as hundreds of digits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixed(pub f64, pub usize);

impl std::fmt::Display for Fixed {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let Fixed(v, decimals) = *self;
        if v.abs() < 1e9 || !v.is_finite() {
            write!(f, "{v:.decimals$}")
        } else {
            write!(f, "{v:.decimals$e}")
        }
    }
}

/// A distance for a message (m): `1.5e3 m`, or where it is not a number (huge numbers in a
/// file that overflow to ∞ − ∞), words instead of `NaN`.
fn distance_text(d: f64) -> String {
    if d.is_nan() {
        "at no finite distance (its numbers overflow)".to_string()
    } else {
        format!("{d:e} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_stay_short() {
        for (v, text) in [
            (0.0, "0"),
            (-8.0, "-8"),
            (0.25, "0.25"),
            (5000.0, "5000"),
            (1e-4, "0.0001"),
            (1e9, "1e9"),
            (1e308, "1e308"),
            (-1e308, "-1e308"),
            (1e-300, "1e-300"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(Num(v).to_string(), text);
        }
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Fixed(12.3456789, 4).to_string(), "12.3457");
        assert_eq!(Fixed(-1e308, 4).to_string(), "-1.0000e308");
        assert_eq!(Fixed(f64::NEG_INFINITY, 4).to_string(), "-inf");
    }

    #[test]
    fn errors_stay_small() {
        // results carry them by value; clippy's result_large_err refuses 128 bytes
        assert!(std::mem::size_of::<SeriesError>() <= 96);
        assert!(std::mem::size_of::<LoopError>() <= 64);
    }

    #[test]
    fn stages_name_their_section() {
        let e = SeriesError::StepTooSmall {
            step: 1e-11,
            theta9: Theta9Display::new(false, 1.0),
        }
        .in_stage(Stage::LeastMax);
        assert!(e
            .to_string()
            .starts_with("least-maximum deviation (Section 3.2): the series allows"));
    }
}
