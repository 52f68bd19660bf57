//! The method of the paper, stage by stage (Sections 3 and 4).

pub mod classes;
pub mod least_max;
pub mod trace;
