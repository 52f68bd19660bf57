//! The JSON exporter: the one path by which every report reaches JSON (the rows of `analyze`
//! and `plan`, `inspect`'s listing), pretty-printed, with a final newline. Numbers are numbers;
//! an absent or non-finite value is `null`.

use super::format::ReportError;
use serde::Serialize;

/// `value` as pretty-printed JSON and a newline.
pub(crate) fn to_json<T: Serialize>(value: &T) -> Result<String, ReportError> {
    Ok(format!("{}\n", serde_json::to_string_pretty(value)?))
}
