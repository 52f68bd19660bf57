//! The repository explains itself: every "DESIGN x.y" citation in the code, tests, benches and
//! docs names a heading of `docs/DESIGN.md` (`## x.` or `### x.y`), and nothing refers to the
//! workspace folders outside the repository (a relative or absolute path to `shared`).

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The text files below `dir` (recursively), skipping build output.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            files(&p, out);
        } else if p.extension().is_some_and(|x| {
            ["rs", "md", "sh", "yaml", "toml", "snap"].contains(&&*x.to_string_lossy())
        }) {
            out.push(p);
        }
    }
}

/// The section numbers of `docs/DESIGN.md`'s numbered headings: `## 2. Geometry` gives "2",
/// `### 2.3 Tool and TCP` gives "2.3".
fn headings() -> BTreeSet<String> {
    let text = std::fs::read_to_string(common::repo_file("docs/DESIGN.md")).unwrap();
    text.lines()
        .filter(|l| l.starts_with("## ") || l.starts_with("### "))
        .filter_map(|l| {
            let n = l.trim_start_matches('#').trim_start();
            let num: String = n
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let num = num.trim_end_matches('.').to_string();
            (!num.is_empty()).then_some(num)
        })
        .collect()
}

/// Every section number cited as `DESIGN x`, `DESIGN x.y` or `DESIGN x.y-z.w` in `text`.
fn citations(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (i, _) in text.match_indices("DESIGN ") {
        let rest = &text[i + "DESIGN ".len()..];
        let cited: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
            .collect();
        for part in cited.split('-') {
            let part = part.trim_end_matches('.');
            if part.starts_with(|c: char| c.is_ascii_digit()) {
                out.push(part.to_string());
            }
        }
    }
    out
}

fn repository_files() -> Vec<PathBuf> {
    let mut all = Vec::new();
    for dir in ["src", "tests", "docs", "benches", "scripts", "tasks"] {
        files(&common::repo_file(dir), &mut all);
    }
    for f in ["README.md", "Cargo.toml"] {
        all.push(common::repo_file(f));
    }
    all
}

#[test]
fn every_design_citation_has_a_heading() {
    let known = headings();
    assert!(known.contains("2.3") && known.contains("7"), "{known:?}");
    let mut missing = Vec::new();
    let mut count = 0;
    for f in repository_files() {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for c in citations(&text) {
            count += 1;
            if !known.contains(&c) {
                missing.push(format!("{}: DESIGN {c}", f.display()));
            }
        }
    }
    assert!(
        count > 20,
        "only {count} citations found: is the search right?"
    );
    assert!(
        missing.is_empty(),
        "citations without a heading:\n{}",
        missing.join("\n")
    );
}

#[test]
fn nothing_refers_outside_the_repository() {
    let needle = ["..", "/shared"].concat();
    let absolute = ["/work", "/shared"].concat();
    let hits: Vec<String> = repository_files()
        .into_iter()
        .filter(|f| {
            let text = std::fs::read_to_string(f).unwrap_or_default();
            text.contains(&needle) || text.contains(&absolute)
        })
        .map(|f| f.display().to_string())
        .collect();
    assert!(
        hits.is_empty(),
        "files referring outside the repository: {hits:?}"
    );
}

#[test]
fn citation_parsing() {
    assert_eq!(
        citations("see DESIGN 3.1-3.3 and DESIGN 7. Also DESIGN 2.4, DESIGNER 9"),
        ["3.1", "3.3", "7", "2.4"]
    );
}
