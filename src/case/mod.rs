//! One case end to end, between the method ([`crate::method`]) and the commands: the case's
//! loop from the task ([`setup`]), its analysis ([`analysis`]: Sections 3.1-3.4, 4, 4.1.1), its
//! plan ([`plan`]: Sections 3.1-3.5, the trajectory sampled), the checks of the trajectory
//! against the URDF's limits ([`checks`]) and its highest safe speed ([`safe_speed`]), and a
//! task's cases run as a batch ([`batch`]). Callable from tests and benches without the
//! commands; the reports read its results.

pub mod analysis;
pub mod batch;
pub mod checks;
pub mod error;
pub mod plan;
pub mod safe_speed;
pub mod setup;
