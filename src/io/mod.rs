//! The process's files: inputs bounded before they are parsed ([`bounded`]) and outputs written
//! by one writer ([`sink`], [`output`]).

pub(crate) mod bounded;
pub(crate) mod output;
pub(crate) mod sink;

/// Decimals of every fixed-point number the output files carry ([`crate::report`]): 1e-10 of a
/// degree is 2e-12 rad, below every tolerance the method works to; a value smaller than half a
/// unit of the last decimal prints as `0`. A value the planner rounds for printing (the highest
/// safe speed, rounded down) is rounded to these.
pub const DECIMALS: usize = 10;
