//! Process exit codes, documented in one place so that scripts can branch on them.

/// Everything asked for succeeded.
pub const OK: i32 = 0;
/// Some cases of a batch failed; the others were written (used by `plan` and `analyze`).
pub const CASES_FAILED: i32 = 1;
/// The command line or an input file (URDF, task) is invalid; nothing was written.
pub const BAD_INPUT: i32 = 2;
/// An output could not be written.
pub const OUTPUT_FAILED: i32 = 3;
/// An internal failure of the method (e.g. the series did not converge).
pub const INTERNAL: i32 = 4;
/// Every case was planned, but some trajectory exceeds a URDF joint position or velocity limit
/// (each named in the table and `summary.csv`); the trajectories were written (`plan`).
pub const LIMITS_EXCEEDED: i32 = 5;
