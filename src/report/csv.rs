//! The CSV exporter: typed rows ([`super::rows`]) written with the number format of
//! [`super::format`], headed by the row type's column names. A row of another length than the
//! header is an error ([`ReportError::Csv`]), never a corrupt file.

use super::format::{Cells, ReportError};
use serde::Serialize;

/// The rows as CSV text, headed by `header` (one name per column, each with its unit). The rows
/// are serialized as they come, so that an iterator of rows made on the fly (a trajectory's)
/// holds no more than its text.
pub(crate) fn to_csv<R: Serialize>(
    header: &[String],
    rows: impl IntoIterator<Item = R>,
) -> Result<String, ReportError> {
    let mut w = ::csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.serialize(Cells::new(&r))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| ReportError::CsvBuffer(e.error().to_string()))?;
    // the cells are text, so the bytes are UTF-8: taken as they are, not copied
    Ok(String::from_utf8(bytes)
        .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Two {
        a: f64,
        b: &'static str,
    }

    #[test]
    fn a_ragged_row_is_an_error_not_a_corrupt_file() {
        let rows = [Two { a: 1.0, b: "2" }];
        let header = ["a".to_string(), "b".into(), "c".into()];
        let e = to_csv(&header, &rows).expect_err("a row shorter than the header");
        assert!(
            matches!(&e, ReportError::Csv(c) if matches!(c.kind(), ::csv::ErrorKind::UnequalLengths { .. })),
            "{e:?}"
        );
        assert_eq!(to_csv(&header[..2], &rows).unwrap(), "a,b\n1,2\n");
    }
}
