//! The presentation layer: every output of the commands as typed rows, and one exporter per
//! format. The rows are the paper-sign, degree view of the results, built once
//! ([`view`]); the exporters render them: [`csv`] (files for programs), [`text`] (aligned tables
//! and listings for the terminal), [`markdown`] (the comparison with the paper), [`json`]
//! (`inspect --json`). Exporters propagate every error of the writer beneath them.
//!
//! Units: angles in degrees, θ9 and C4/C9 in the paper's sign, lengths in metres, times in ms;
//! every CSV column name carries its unit (DESIGN 9).

pub mod csv;
pub mod figures;
pub mod json;
pub mod markdown;
pub mod svg;
pub mod text;
pub mod view;

/// Why an output could not be rendered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The CSV writer refused a row (e.g. a row of another length than the header).
    #[error("cannot write the CSV table: {0}")]
    Csv(#[from] ::csv::Error),
    /// The CSV writer could not hand back its buffer.
    #[error("cannot write the CSV table: {0}")]
    CsvBuffer(String),
    /// The JSON serializer failed.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),
}

impl ReportError {
    /// The process exit code for this error: an internal failure (the rows are ours).
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::INTERNAL
    }
}

/// A number for CSV: ten decimals (trailing zeros trimmed) in the usual range, scientific
/// notation for very small or large magnitudes; `inf`/`-inf` for infinities; empty for NaN.
pub fn num(x: f64) -> String {
    if x.is_nan() {
        return String::new();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e7).contains(&a) {
        let s = format!("{x:.10}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.6e}")
    }
}

/// [`num`] of a value that may be absent (empty cell).
pub fn num_opt(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_round_trip_to_their_precision() {
        for x in [
            1.0,
            -29.71352110243,
            1.661629672422e-15,
            123456.5,
            0.0,
            -2.5e-9,
        ] {
            let back: f64 = num(x).parse().unwrap();
            assert!(
                (back - x).abs() <= 1e-10 * x.abs().max(1e-5),
                "{x} -> {}",
                num(x)
            );
        }
        assert_eq!(num(f64::NAN), "");
        assert_eq!(num(2.5), "2.5");
    }
}
