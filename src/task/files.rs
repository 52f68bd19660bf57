//! The names of the files `plan` and `analyze` write in a task's output directory (DESIGN 8):
//! the tool's own ([`TOOL_FILES`]) and each case's, built from the case name ([`case_files`]).
//! The writers take their names from here, and the task refuses a case name whose files would
//! be one of the tool's own ([`collision`]), so that the rule and the names cannot drift apart.

use super::ExportFormat;

/// `plan`'s table of every case.
pub(crate) const SUMMARY_CSV: &str = "summary.csv";
/// `analyze`'s table of every case.
pub(crate) const ANALYSIS_CSV: &str = "analysis.csv";
/// `plan --plot`'s figure of the whole task (Tables 2-3).
pub(crate) const SWEEP_SVG: &str = "sweep.svg";
/// The files of the tool's own in an output directory, whatever the cases are named.
pub(crate) const TOOL_FILES: [&str; 3] = [SUMMARY_CSV, ANALYSIS_CSV, SWEEP_SVG];

/// What follows the case name in the name of each file of a case: its trajectory CSV, the two
/// figures of `--plot` (Figs. 4-7 and 8-9) and its export in both conventions and both formats
/// (DESIGN 14.3-14.4). None of them ends another, so two case names that differ (ignoring
/// case) never give the same file.
const CASE_SUFFIXES: [&str; 7] = [
    ".csv",
    "_theta4.svg",
    "_wrist.svg",
    ".trajectory_urdf.json",
    ".trajectory_urdf.yaml",
    ".trajectory_controller.json",
    ".trajectory_controller.yaml",
];

/// A case's trajectory CSV.
pub(crate) fn trajectory_csv(case: &str) -> String {
    format!("{case}{}", CASE_SUFFIXES[0])
}

/// A case's figure of θ4 against θ9 (Figs. 4-7).
pub(crate) fn theta4_svg(case: &str) -> String {
    format!("{case}{}", CASE_SUFFIXES[1])
}

/// A case's wrist map (Figs. 8-9).
pub(crate) fn wrist_svg(case: &str) -> String {
    format!("{case}{}", CASE_SUFFIXES[2])
}

/// A case's trajectory export in `convention` (`urdf` or `controller`) and `format`.
pub(crate) fn export(case: &str, convention: &str, format: ExportFormat) -> String {
    format!("{case}.trajectory_{convention}.{}", format.extension())
}

/// Every file a case named `case` may have.
pub(crate) fn case_files(case: &str) -> impl Iterator<Item = String> + '_ {
    CASE_SUFFIXES.iter().map(move |s| format!("{case}{s}"))
}

/// The first of `case`'s files that has the name of one of the tool's own files, ignoring
/// ASCII case (as the file systems of macOS and Windows compare names), with that file.
pub(crate) fn collision(case: &str) -> Option<(String, &'static str)> {
    case_files(case).find_map(|f| {
        TOOL_FILES
            .iter()
            .find(|t| t.eq_ignore_ascii_case(&f))
            .map(|t| (f, *t))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_writers_names_are_the_listed_ones() {
        let all: Vec<String> = case_files("c").collect();
        assert!(all.contains(&trajectory_csv("c")));
        assert!(all.contains(&theta4_svg("c")));
        assert!(all.contains(&wrist_svg("c")));
        for convention in ["urdf", "controller"] {
            for format in [ExportFormat::Json, ExportFormat::Yaml] {
                assert!(all.contains(&export("c", convention, format)));
            }
        }
    }

    #[test]
    fn distinct_case_names_never_share_a_file() {
        // a + p == b + q with a != b needs one suffix to end the other
        for p in CASE_SUFFIXES {
            for q in CASE_SUFFIXES {
                assert!(
                    p == q || !p.to_ascii_lowercase().ends_with(&q.to_ascii_lowercase()),
                    "{q} ends {p}"
                );
            }
        }
    }

    #[test]
    fn names_of_the_tools_own_files_collide_ignoring_case() {
        assert_eq!(
            collision("summary"),
            Some(("summary.csv".into(), SUMMARY_CSV))
        );
        assert_eq!(
            collision("Analysis"),
            Some(("Analysis.csv".into(), ANALYSIS_CSV))
        );
        for fine in [
            "sweep",
            "summary_1",
            "t3_r08",
            "summary.csv",
            "defl_-8",
            "seam_1",
        ] {
            assert_eq!(collision(fine), None, "{fine}");
        }
    }
}
