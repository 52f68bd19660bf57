//! The paper's Tables 2 and 3 as CSV (`tests/data/table2_ma1400.csv`,
//! `tests/data/table3_m710ic50e.csv`; DESIGN 5), read for a task's `reference`, and the row of a
//! case found by its deflection.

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
    pub actual_path: String,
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
#[error("{}: reference table: {source}", path.display())]
pub struct ReferenceError {
    /// The file.
    pub path: PathBuf,
    /// What the CSV reader said.
    pub source: csv::Error,
}

/// Reads a reference table.
pub fn read_reference(path: &Path) -> Result<Vec<PaperRow>, ReferenceError> {
    let err = |source| ReferenceError {
        path: path.to_path_buf(),
        source,
    };
    let mut rdr = csv::Reader::from_path(path).map_err(err)?;
    rdr.deserialize()
        .collect::<Result<Vec<PaperRow>, _>>()
        .map_err(err)
}

/// The row at `deflection_deg`, if the table has one (within [`SAME_ROW_DEG`]).
pub fn row_at(rows: &[PaperRow], deflection_deg: f64) -> Option<&PaperRow> {
    rows.iter()
        .find(|r| (r.deflection_deg - deflection_deg).abs() < SAME_ROW_DEG)
}

/// The paper's bifurcation deflection (deg): the row its table marks `Bifurcated`.
pub fn bifurcation_deg(rows: &[PaperRow]) -> Option<f64> {
    rows.iter()
        .find(|r| r.actual_path == "Bifurcated")
        .map(|r| r.deflection_deg)
}
