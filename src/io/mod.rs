//! The process's files: inputs bounded before they are parsed ([`bounded`]) and outputs written
//! by one writer ([`sink`], [`output`]).

pub mod bounded;
pub mod output;
pub mod sink;
