//! Regenerates the example figures of `docs/figures/` (see its README): runs `plan` on the
//! figure tasks there and on `tasks/sweep_m710ic50e.yaml`, writes the figures as SVG into
//! `docs/figures/` and renders each to PNG with resvg (twice its pixel size). Ignored in the
//! ordinary run, since it rewrites committed files:
//!
//! `cargo test --release --test docs_figures -- --ignored`

#[path = "common/render.rs"]
#[allow(dead_code)]
mod render;

use std::path::Path;
use wristcross::{case::Overrides as PlanOverrides, commands::plan};

/// (task, figures kept from it: a file name prefix each, `sweep.svg` as `sweep_<name>`).
const TASKS: [(&str, &[&str], Option<&str>); 3] = [
    ("docs/figures/ma1400.yaml", &["ma1400_-8_"], None),
    (
        "docs/figures/m710ic50e.yaml",
        &["50e_4_", "50e_12.2_"],
        None,
    ),
    ("tasks/sweep_m710ic50e.yaml", &[], Some("sweep_m710ic50e")),
];

#[test]
#[ignore = "rewrites docs/figures; run it after a change to the figures"]
fn regenerate_docs_figures() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("docs/figures");
    let scratch = tempfile::tempdir()?;
    for (task, keep, sweep) in TASKS {
        let overrides = PlanOverrides {
            out: Some(scratch.path().to_path_buf()),
            ..PlanOverrides::default()
        };
        let report = plan(&root.join(task), &overrides, |_, _| {})?;
        for (name, svg) in wristcross::report::figures_svg(&report)? {
            let stem = name.trim_end_matches(".svg");
            let out = if name == "sweep.svg" {
                match sweep {
                    Some(s) => s.to_string(),
                    None => continue,
                }
            } else if keep.iter().any(|k| name.starts_with(k)) {
                stem.to_string()
            } else {
                continue;
            };
            std::fs::write(dir.join(format!("{out}.svg")), &svg)?;
            std::fs::write(dir.join(format!("{out}.png")), render::png(&svg, 2.0))?;
            println!("docs/figures/{out}.svg, .png");
        }
    }
    Ok(())
}
