//! `wristcross plan TASK --plot` on the real binary: the three kinds of SVG figure are written
//! beside the CSVs, each is well-formed XML, renders to a PNG with ink on it (resvg), and its
//! plotted data are the CSVs': the maneuver polyline of `<case>_theta4.svg` maps back, through
//! the axis transform the figure carries in its metadata, to the trajectory CSV's (θ9, θ4)
//! samples of the `avoid` segment, and the points of `sweep.svg` to `summary.csv`'s deviation
//! and Limit. Pixel coordinates are integers, so a point lies within one pixel of its value:
//! the tolerance is one pixel in data units (the larger of the two axes' for a 2-D distance).

mod common;
#[path = "common/render.rs"]
mod render;

use common::{wristcross, write_task};
use std::collections::HashMap;
use std::path::Path;
use tempfile::TempDir;
use wristcross::report::METADATA_NS;

/// One axis transform: data values `d` at pixels `p`.
#[derive(Clone, Copy, Debug)]
struct Axis {
    d: (f64, f64),
    p: (f64, f64),
}

impl Axis {
    fn value(&self, px: f64) -> f64 {
        self.d.0 + (px - self.p.0) / (self.p.1 - self.p.0) * (self.d.1 - self.d.0)
    }
    /// One pixel in data units.
    fn pixel(&self) -> f64 {
        ((self.d.1 - self.d.0) / (self.p.1 - self.p.0)).abs()
    }
}

/// A parsed figure: its panels' transforms and its series' colours, by name.
struct Figure {
    text: String,
    panels: HashMap<String, (Axis, Axis)>,
    colours: HashMap<String, String>,
}

fn pair(s: &str) -> (f64, f64) {
    let v: Vec<f64> = s.split(' ').map(|x| x.parse().unwrap()).collect();
    (v[0], v[1])
}

impl Figure {
    fn read(path: &Path) -> Figure {
        let text = std::fs::read_to_string(path).unwrap();
        let mut panels = HashMap::new();
        let mut colours = HashMap::new();
        {
            let doc = roxmltree::Document::parse(&text)
                .unwrap_or_else(|e| panic!("{} is not well-formed XML: {e}", path.display()));
            assert_eq!(doc.root_element().tag_name().name(), "svg");
            for n in doc
                .descendants()
                .filter(|n| n.tag_name().namespace() == Some(METADATA_NS))
            {
                let a = |k: &str| n.attribute(k).unwrap();
                match n.tag_name().name() {
                    "panel" => {
                        let x = Axis {
                            d: pair(a("x-data")),
                            p: pair(a("x-px")),
                        };
                        let y = Axis {
                            d: pair(a("y-data")),
                            p: pair(a("y-px")),
                        };
                        panels.insert(a("name").to_string(), (x, y));
                    }
                    "series" => {
                        colours.insert(a("name").to_string(), a("colour").to_string());
                    }
                    _ => {}
                }
            }
        }
        Figure {
            text,
            panels,
            colours,
        }
    }

    /// The vertices (pixels) of every polyline stroked in the colour of `series`.
    fn polylines(&self, series: &str) -> Vec<Vec<(f64, f64)>> {
        let doc = roxmltree::Document::parse(&self.text).unwrap();
        let colour = &self.colours[series];
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
            .map(|n| {
                n.attribute("points")
                    .unwrap()
                    .split_whitespace()
                    .map(|p| pair(&p.replace(',', " ")))
                    .collect()
            })
            .collect()
    }

    /// The centres (pixels) of every circle filled in the colour of `series` inside `panel`
    /// (the legend's sample is outside every panel).
    fn circles(&self, series: &str, panel: &str) -> Vec<(f64, f64)> {
        let (x, y) = self.panels[panel];
        let within = |v: f64, a: Axis| v >= a.p.0.min(a.p.1) && v <= a.p.0.max(a.p.1);
        let doc = roxmltree::Document::parse(&self.text).unwrap();
        let colour = &self.colours[series];
        doc.descendants()
            .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some(colour))
            .map(|n| {
                let c = |k| n.attribute(k).unwrap().parse::<f64>().unwrap();
                (c("cx"), c("cy"))
            })
            .filter(|&(cx, cy)| within(cx, x) && within(cy, y))
            .collect()
    }
}

/// A CSV file as rows of named cells.
fn csv_rows(path: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|x| {
            let x = x.unwrap();
            h.iter().cloned().zip(x.iter().map(String::from)).collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, col: &str) -> f64 {
    row[col]
        .parse()
        .unwrap_or_else(|_| panic!("{col} = {:?}", row[col]))
}

/// Plans the task `robot: <urdf>` + `body` into a fresh directory, with `--plot` if `plot`;
/// the output directory. Exit code 5 (a URDF limit exceeded, the shipped robots' velocity
/// limits at C9 = 1 rad/s) still plans and writes everything.
fn plan_task(urdf: &str, body: &str, plot: bool) -> (TempDir, std::path::PathBuf) {
    let dir = TempDir::new().unwrap();
    let task = write_task(&dir, urdf, body);
    let out = dir.path().join("out");
    let mut args = vec![
        "plan",
        task.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    if plot {
        args.push("--plot");
    }
    let a = wristcross().args(&args).assert();
    let code = a.get_output().status.code();
    assert!(matches!(code, Some(0) | Some(5)), "{:?}", a.get_output());
    (dir, out)
}

/// A small 50E task (two reversal cases and a through case, coarse sampling) planned with
/// `--plot`.
fn planned() -> (TempDir, std::path::PathBuf) {
    plan_task(
        "urdf/m710ic50e.urdf",
        "sample_period: 0.005\ncases:\n  - {name: a, deflection: 4}\n  \
         - {name: b, deflection: 8}\n  - {name: c, deflection: -8}\n",
        true,
    )
}

#[test]
fn plot_writes_three_kinds_of_figure_whose_data_are_the_csvs() {
    let (_dir, out) = planned();
    for case in ["a", "b", "c"] {
        for kind in ["theta4", "wrist"] {
            assert!(
                out.join(format!("{case}_{kind}.svg")).is_file(),
                "{case}_{kind}.svg"
            );
        }
    }
    assert!(out.join("sweep.svg").is_file());

    // the maneuver of θ4 against θ9: every vertex is an `avoid` sample of the CSV, in order
    for case in ["a", "b", "c"] {
        let fig = Figure::read(&out.join(format!("{case}_theta4.svg")));
        let (x, y) = fig.panels["theta4"];
        let rows = csv_rows(&out.join(format!("{case}.csv")));
        let avoid: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r["segment"] == "avoid")
            .map(|r| (num(r, "theta9_deg"), num(r, "joint_4_deg")))
            .collect();
        assert!(avoid.len() > 10, "{case}: {} avoid samples", avoid.len());
        let lines = fig.polylines("maneuver");
        assert_eq!(lines.len(), 1, "{case}: one maneuver polyline");
        let vertices = &lines[0];
        assert_eq!(
            vertices.len(),
            avoid.len(),
            "{case}: one vertex per avoid sample"
        );
        let (tx, ty) = ((1.0 + 1e-9) * x.pixel(), (1.0 + 1e-9) * y.pixel());
        for (v, s) in vertices.iter().zip(&avoid) {
            let (th9, th4) = (x.value(v.0), y.value(v.1));
            assert!(
                (th9 - s.0).abs() <= tx,
                "{case}: θ9 {th9} against {} (±{tx})",
                s.0
            );
            assert!(
                (th4 - s.1).abs() <= ty,
                "{case}: θ4 {th4} against {} (±{ty})",
                s.1
            );
        }
        // the actual path on either side is drawn too, and the step ends are marked
        assert_eq!(fig.polylines("actual_crossing").len(), 2, "{case}");
        assert!(fig.text.matches("<circle").count() > 3, "{case}: step ends");

        // the wrist map: the maneuver's pole of joint 6 has one vertex per avoid sample
        let wrist = Figure::read(&out.join(format!("{case}_wrist.svg")));
        let j6 = wrist.polylines("maneuver_j6");
        assert_eq!(j6.len(), 1);
        assert_eq!(j6[0].len(), avoid.len(), "{case}: wrist map maneuver");
        assert_eq!(wrist.polylines("maneuver_j8")[0].len(), avoid.len());
    }

    // the sweep: one point per case, at summary.csv's deflection and deviation / Limit
    let fig = Figure::read(&out.join("sweep.svg"));
    let summary = csv_rows(&out.join("summary.csv"));
    for (series, col) in [("deviation", "deviation_deg"), ("limit", "limit_c4_per_c9")] {
        let (x, y) = fig.panels[series];
        let mut drawn: Vec<(f64, f64)> = fig
            .circles(series, series)
            .iter()
            .map(|p| (x.value(p.0), y.value(p.1)))
            .collect();
        drawn.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut rows: Vec<(f64, f64)> = summary
            .iter()
            .map(|r| (num(r, "deflection_deg"), num(r, col)))
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(drawn.len(), rows.len(), "{series}: one point per case");
        for (d, r) in drawn.iter().zip(&rows) {
            assert!(
                (d.0 - r.0).abs() <= x.pixel() * (1.0 + 1e-9),
                "{series}: {d:?} {r:?}"
            );
            assert!(
                (d.1 - r.1).abs() <= y.pixel() * (1.0 + 1e-9),
                "{series}: {d:?} {r:?}"
            );
        }
    }
    assert!(fig.text.contains("class: Reversal") && fig.text.contains("class: Through"));
}

#[test]
fn every_figure_renders_to_a_png_with_ink() {
    let (_dir, out) = planned();
    for name in ["a_theta4.svg", "a_wrist.svg", "sweep.svg"] {
        let svg = std::fs::read_to_string(out.join(name)).unwrap();
        let pixmap = render::render(&svg, 1.0);
        let inked = render::inked_pixels(&pixmap);
        let all = (pixmap.width() * pixmap.height()) as usize;
        assert!(inked > all / 100, "{name}: {inked} of {all} pixels drawn");
        assert!(!render::png(&svg, 0.5).is_empty());
    }
}

#[test]
fn without_plot_no_figure_is_written() {
    let (_dir, out) = plan_task(
        "urdf/ma1400.urdf",
        "sample_period: 0.01\ncases:\n  - {name: a, deflection: -8}\n",
        false,
    );
    assert!(out.join("a.csv").is_file());
    let svgs = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert_eq!(svgs, 0);
}
