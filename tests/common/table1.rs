//! Table 1 of the paper, read from its transcription `tests/data/table1_dh.csv`.

use wristcross::kinematics::DhRow;

/// Table 1 rows of one robot, from the transcription of the paper.
pub fn table1(robot: &str) -> Vec<DhRow> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/table1_dh.csv");
    let mut rdr = csv::Reader::from_path(path).expect("table1_dh.csv");
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.expect("csv record");
        if &rec[1] != robot {
            continue;
        }
        let num = |i: usize| -> f64 {
            let s = rec[i].trim();
            if s.is_empty() {
                0.0
            } else {
                s.parse().expect("number")
            }
        };
        rows.push(DhRow {
            offset: num(2).to_radians(),
            d: num(3),
            r: num(4),
            alpha: num(5).to_radians(),
        });
    }
    rows
}
