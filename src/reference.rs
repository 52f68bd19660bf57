//! The paper's Tables 2 and 3 as CSV (`tests/data/table2_ma1400.csv`,
//! `tests/data/table3_m710ic50e.csv`; DESIGN 5), read for a task's `reference`, and the row of a
//! case found by its deflection.

use crate::method::classes::PathClass;
use std::path::{Path, PathBuf};

/// Two deflections closer than this (deg) are the same table row: the tables give three
/// decimals.
pub const SAME_ROW_DEG: f64 = 5e-4;

/// A row of the paper's Tables 2/3.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
pub struct PaperRow {
    /// Tool deflection (deg).
    pub deflection_deg: f64,
    /// Deviation (deg).
    pub deviation_deg: f64,
    /// Actual path class, as the paper writes it (`Through`, `1 s-curve`, ...).
    pub actual_path: PathClass,
    /// Limit C4/C9 (dimensionless, paper sign).
    pub limit_c4_c9: f64,
    /// Avoidance start θA9 (deg, paper sign).
    pub avoid_start_deg: f64,
    /// Avoidance end θA9 (deg, paper sign).
    pub avoid_end_deg: f64,
    /// Closure error, position (µm).
    pub closure_position_um: f64,
    /// Closure error, angle (µdeg).
    pub closure_angle_udeg: f64,
}

/// Why a reference table could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{}: reference table: {problem}", path.display())]
pub struct ReferenceError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub problem: ReferenceProblem,
}

/// What is wrong with a reference table.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceProblem {
    /// The CSV reader's complaint.
    #[error(transparent)]
    Csv(#[from] csv::Error),
    /// No row at all.
    #[error("it has no rows")]
    Empty,
    /// A number that is not finite.
    #[error("row {row} (line {line}): {field} is not a finite number ({value})")]
    NotFinite {
        /// Row number, from 1.
        row: usize,
        /// Line in the file (the header is line 1).
        line: usize,
        /// The column.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// Two rows at one deflection: which to compare with would be a guess.
    #[error("rows {first} and {second} are both at deflection {deflection_deg}°")]
    Duplicate {
        /// The first row, from 1.
        first: usize,
        /// The second.
        second: usize,
        /// Their deflection (deg).
        deflection_deg: f64,
    },
}

/// Reads a reference table: at least one row, every number finite, one row per deflection.
pub fn read_reference(path: &Path) -> Result<Vec<PaperRow>, ReferenceError> {
    let err = |problem| ReferenceError {
        path: path.to_path_buf(),
        problem,
    };
    let mut rdr = csv::Reader::from_path(path).map_err(|e| err(e.into()))?;
    let rows = rdr
        .deserialize()
        .collect::<Result<Vec<PaperRow>, _>>()
        .map_err(|e| err(e.into()))?;
    if rows.is_empty() {
        return Err(err(ReferenceProblem::Empty));
    }
    for (i, r) in rows.iter().enumerate() {
        let fields = [
            ("deflection_deg", r.deflection_deg),
            ("deviation_deg", r.deviation_deg),
            ("limit_c4_c9", r.limit_c4_c9),
            ("avoid_start_deg", r.avoid_start_deg),
            ("avoid_end_deg", r.avoid_end_deg),
            ("closure_position_um", r.closure_position_um),
            ("closure_angle_udeg", r.closure_angle_udeg),
        ];
        if let Some(&(field, value)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Err(err(ReferenceProblem::NotFinite {
                row: i + 1,
                line: i + 2,
                field,
                value,
            }));
        }
        if let Some(j) = rows[..i]
            .iter()
            .position(|o| (o.deflection_deg - r.deflection_deg).abs() < SAME_ROW_DEG)
        {
            return Err(err(ReferenceProblem::Duplicate {
                first: j + 1,
                second: i + 1,
                deflection_deg: r.deflection_deg,
            }));
        }
    }
    Ok(rows)
}

/// The row at `deflection_deg`, if the table has one (within [`SAME_ROW_DEG`]).
pub fn row_at(rows: &[PaperRow], deflection_deg: f64) -> Option<&PaperRow> {
    rows.iter()
        .find(|r| (r.deflection_deg - deflection_deg).abs() < SAME_ROW_DEG)
}

/// The paper's bifurcation deflection (deg): the row its table marks `Bifurcated`.
pub fn bifurcation_deg(rows: &[PaperRow]) -> Option<f64> {
    rows.iter()
        .find(|r| r.actual_path == PathClass::Bifurcated)
        .map(|r| r.deflection_deg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(text: &str) -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("ref.csv");
        std::fs::write(&p, text).unwrap();
        (dir, p)
    }

    const HEADER: &str = "deflection_deg,deviation_deg,actual_path,limit_c4_c9,\
        avoid_start_deg,avoid_end_deg,closure_position_um,closure_angle_udeg\n";

    #[test]
    fn empty_nan_and_duplicate_tables_are_refused() {
        let (_d, p) = write(HEADER);
        assert!(matches!(
            read_reference(&p).unwrap_err().problem,
            ReferenceProblem::Empty
        ));
        let (_d, p) = write(&format!("{HEADER}-8,NaN,Through,6,-8.3,7,1,39\n"));
        let e = read_reference(&p).unwrap_err();
        assert!(
            matches!(
                e.problem,
                ReferenceProblem::NotFinite {
                    row: 1,
                    line: 2,
                    field: "deviation_deg",
                    ..
                }
            ),
            "{e}"
        );
        let (_d, p) = write(&format!(
            "{HEADER}-8,-9.4,Through,6,-8.3,7,1,39\n-4,-4.6,Through,12,-4.3,3.7,0.1,4\n-8,-9.4,Through,6,-8.3,7,1,39\n"
        ));
        let e = read_reference(&p).unwrap_err();
        assert!(
            e.to_string()
                .contains("rows 1 and 3 are both at deflection -8°"),
            "{e}"
        );
        let (_d, p) = write(&format!("{HEADER}-8,-9.4,Through,6,-8.3,7,1,39\n"));
        assert_eq!(read_reference(&p).unwrap().len(), 1);
    }
}
