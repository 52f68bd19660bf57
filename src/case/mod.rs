//! One case end to end, between the method ([`crate::method`]) and the commands: the case's
//! loop from the task ([`setup`]), its analysis ([`analysis`]: Sections 3.1-3.4, 4, 4.1.1), its
//! plan ([`plan`]: Sections 3.1-3.5, the trajectory sampled), the checks of the trajectory
//! against the URDF's limits ([`checks`]) and its highest safe speed ([`safe_speed`]), and a
//! task's cases run as a batch ([`batch`]). Callable from tests and benches without the
//! commands; the reports read its results.

pub(crate) mod analysis;
pub(crate) mod batch;
pub(crate) mod checks;
pub(crate) mod error;
pub(crate) mod plan;
pub(crate) mod safe_speed;
pub(crate) mod setup;

pub use analysis::{analyze_case, StageTimes};
pub use batch::{Batch, Overrides, PlanReport, PlanResult};
pub use checks::LimitKind;
pub use error::CaseError;
pub use plan::{plan_case, CasePlan};
pub use setup::case_setup;
