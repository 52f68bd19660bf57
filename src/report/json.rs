//! The JSON exporter: any serializable report, pretty-printed, with a final newline.

use super::ReportError;
use serde::Serialize;

/// `value` as pretty-printed JSON and a newline.
pub fn to_json<T: Serialize>(value: &T) -> Result<String, ReportError> {
    Ok(format!("{}\n", serde_json::to_string_pretty(value)?))
}
