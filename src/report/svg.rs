//! The SVG exporter of `plan --plot` (DESIGN 12): the figures of [`super::figures`] drawn with
//! `plotters`' SVG backend.
//!
//! - [`theta4_svg`]: θ4 against θ9 as in the paper's Figs. 4-7 (Section 4);
//! - [`wrist_svg`]: the wrist map of Figs. 8-9 (Section 4.1.1), stereographic projection
//!   centred on the pole of joint 4;
//! - [`sweep_svg`]: deviation, class and Limit against deflection (Tables 2-3).
//!
//! Text is written as SVG `<text>` elements and laid out by `plotters`' built-in size estimate,
//! so no font is read when a figure is made (no font feature of `plotters` is enabled); the
//! viewer renders the text with its own sans-serif font. Each figure carries, in its
//! `<metadata>`, the axis transform of every panel (the data range of each axis and the pixel
//! coordinates it maps to) and the stroke or fill colour of each data series, so that a program
//! can map the drawn points back to data (`tests/cli_plot.rs` does). Pixel coordinates are
//! integers: a drawn point lies within one pixel of its value.

use super::figures::{case_figures, CaseFigure, Point, SweepFigure};
use crate::case::batch::PlanReport;
use crate::method::classes::PathClass;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The XML namespace of the figures' metadata.
pub const METADATA_NS: &str = "urn:wristcross:figure";

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The plotting library refused a drawing operation.
    #[error("cannot draw the figure {figure}: {reason}")]
    Draw {
        /// Which figure (e.g. `theta4`).
        figure: &'static str,
        /// The library's message.
        reason: String,
    },
    /// There is nothing to draw (no planned case, or a case without samples).
    #[error("cannot draw the figure {figure}: {reason}")]
    Empty {
        /// Which figure.
        figure: &'static str,
        /// What is missing.
        reason: &'static str,
    },
}

impl FigureError {
    /// The process exit code for this error: an internal failure (the figures are ours).
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::INTERNAL
    }
}

/// Maps a plotting error of `figure` to [`FigureError::Draw`].
fn draw_error<E: std::error::Error + Send + Sync>(
    figure: &'static str,
) -> impl Fn(DrawingAreaErrorKind<E>) -> FigureError {
    move |e| FigureError::Draw {
        figure,
        reason: e.to_string(),
    }
}

const FONT: &str = "sans-serif";
const GREY: RGBColor = RGBColor(150, 150, 150);
const GRID: RGBColor = RGBColor(225, 225, 225);
const BLUE: RGBColor = RGBColor(31, 119, 180);
const RED_: RGBColor = RGBColor(214, 39, 40);
const GREEN_: RGBColor = RGBColor(44, 160, 44);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const PURPLE: RGBColor = RGBColor(148, 103, 189);
const DARK: RGBColor = RGBColor(30, 30, 30);
/// The Limit's slope, drawn wide and light under the maneuver.
const PURPLE_HALO: RGBColor = RGBColor(205, 185, 225);

/// The colour of a class band (Tables 2-3's "actual path" column).
fn class_colour(c: PathClass) -> RGBColor {
    match c {
        PathClass::Through => RGBColor(120, 170, 230),
        PathClass::SCurves(1) => RGBColor(150, 210, 150),
        PathClass::SCurves(_) => RGBColor(90, 180, 110),
        PathClass::Reversal => RGBColor(240, 170, 110),
        PathClass::Inflected => RGBColor(220, 120, 180),
        PathClass::Bifurcated => RGBColor(120, 120, 120),
    }
}

/// A colour as the SVG backend writes it.
fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// A number for a label: up to `decimals` decimals, trailing zeros trimmed, no `-0`.
fn label(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// The metadata of a figure: panels (axis transforms) and series (colours).
#[derive(Default)]
struct Meta {
    items: Vec<String>,
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

impl Meta {
    /// A panel: its data ranges and the pixels their ends map to.
    fn panel(&mut self, name: &str, chart: &Chart, x: (f64, f64), y: (f64, f64)) {
        let (p0, p1) = (
            chart.backend_coord(&(x.0, y.0)),
            chart.backend_coord(&(x.1, y.1)),
        );
        self.items.push(format!(
            "<wc:panel name=\"{name}\" x-data=\"{} {}\" x-px=\"{} {}\" y-data=\"{} {}\" \
             y-px=\"{} {}\"/>",
            x.0, x.1, p0.0, p1.0, y.0, y.1, p0.1, p1.1
        ));
    }
    /// A series drawn in `colour` as `element`s (`polyline` or `circle`) in `panel`.
    fn series(&mut self, name: &str, panel: &str, element: &str, colour: RGBColor) {
        self.items.push(format!(
            "<wc:series name=\"{name}\" panel=\"{panel}\" element=\"{element}\" colour=\"{}\"/>",
            hex(colour)
        ));
    }
    /// `svg` with the metadata inserted after its opening tag.
    fn insert(&self, svg: String, figure: &'static str) -> Result<String, FigureError> {
        let at = svg
            .find("<svg")
            .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
            .ok_or(FigureError::Empty {
                figure,
                reason: "the SVG backend wrote no <svg> element",
            })?;
        let mut out = String::with_capacity(svg.len() + 1024);
        out.push_str(&svg[..at]);
        out.push_str(&format!(
            "\n<metadata><wc:figure xmlns:wc=\"{METADATA_NS}\" name=\"{figure}\">"
        ));
        for i in &self.items {
            out.push_str(i);
        }
        out.push_str("</wc:figure></metadata>");
        out.push_str(&svg[at..]);
        Ok(out)
    }
}

/// A legend entry's sample.
enum Swatch {
    Line(RGBColor, u32),
    Dashed(RGBColor),
    Marker(RGBColor, bool),
    Band(RGBColor),
}

/// Draws a legend (title, entries) in its own area, so that it never covers data.
fn legend(
    area: &DrawingArea<SVGBackend, Shift>,
    title: &str,
    entries: &[(Swatch, String)],
    figure: &'static str,
) -> Result<(), FigureError> {
    let e = draw_error(figure);
    let text = TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let head = TextStyle::from((FONT, 14).into_font().style(FontStyle::Bold))
        .pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(title.to_string(), (8, 30), head))
        .map_err(&e)?;
    for (i, (s, l)) in entries.iter().enumerate() {
        let y = 56 + 24 * i as i32;
        match s {
            Swatch::Line(c, w) => {
                let h = (*w as i32).max(1);
                area.draw(&Rectangle::new(
                    [(8, y - h / 2), (38, y - h / 2 + h)],
                    c.filled(),
                ))
            }
            Swatch::Dashed(c) => area
                .draw(&Rectangle::new([(8, y), (16, y + 1)], c.filled()))
                .and(
                    area.draw(&Rectangle::new([(20, y), (28, y + 1)], c.filled()))
                        .and(area.draw(&Rectangle::new([(32, y), (38, y + 1)], c.filled()))),
                ),
            Swatch::Marker(c, filled) => {
                let style = if *filled {
                    c.filled()
                } else {
                    c.stroke_width(1)
                };
                area.draw(&Circle::new((23, y), 4, style))
            }
            Swatch::Band(c) => area.draw(&Rectangle::new(
                [(8, y - 7), (38, y + 7)],
                c.mix(0.35).filled(),
            )),
        }
        .map_err(&e)?;
        area.draw(&Text::new(l.clone(), (46, y), text.clone()))
            .map_err(&e)?;
    }
    Ok(())
}

/// The range of `values` padded by `pad` of its span on either side (a unit span if empty or
/// flat).
fn padded(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-9);
    let p = if hi - lo < 1e-9 { 0.5 } else { pad * span };
    (lo - p, hi + p)
}

/// A title and a subtitle over the whole figure; returns the area below them.
fn titled<'a>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    title: &str,
    subtitle: &str,
    figure: &'static str,
) -> Result<DrawingArea<SVGBackend<'a>, Shift>, FigureError> {
    let e = draw_error(figure);
    root.fill(&WHITE).map_err(&e)?;
    let area = root
        .titled(title, (FONT, 19).into_font().style(FontStyle::Bold))
        .map_err(&e)?;
    area.titled(subtitle, (FONT, 14).into_font().color(&DARK))
        .map_err(&e)
}

fn line(c: RGBColor, w: u32) -> ShapeStyle {
    c.stroke_width(w)
}

/// θ4 against θ9 (Figs. 4-7) of one case, as an SVG document.
///
/// Drawn: every actual-path branch (θ7 = 0) over the task's window, each unwrapped and shifted
/// by whole turns towards the crossing (Fig. 6 does so with a right-hand segment); the crossing
/// as sampled in the trajectory CSV, its actual-path parts and the maneuver (`avoid`) apart, the
/// maneuver's step ends marked (Fig. 4(a)); dashed lines at θ9ref and θ4ref, at θ9sing of each
/// side; the Limit's slope C4/C9 through (θ9ref, θ4ref). Degrees, θ9 in the paper's sign.
pub(crate) fn theta4_svg(f: &CaseFigure) -> Result<String, FigureError> {
    const FIG: &str = "theta4";
    let e = draw_error(FIG);
    let xs = f
        .branches
        .iter()
        .flatten()
        .chain(f.crossing.iter().flatten())
        .map(|p| p.0);
    let x = padded(xs, 0.02);
    let ys = f
        .branches
        .iter()
        .flatten()
        .chain(f.crossing.iter().flatten())
        .map(|p| p.1)
        .chain([f.theta4_ref_deg]);
    let y = padded(ys, 0.05);
    let mut svg = String::new();
    let mut meta = Meta::default();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 680)).into_drawing_area();
        let title = format!(
            "{}: θ4 against θ9 at tool deflection {}° ({})",
            f.robot,
            label(f.deflection_deg, 4),
            f.class
        );
        let subtitle = format!(
            "case {}: least-maximum deviation θ7* = {}°, Limit C4/C9 = {}, θ9ref = {}°, \
             θ4ref = {}° (cf. the paper's Figs. 4-7)",
            f.name,
            label(f.deviation_deg, 4),
            label(f.limit_c4_per_c9, 3),
            label(f.theta9_ref_deg, 3),
            label(f.theta4_ref_deg, 2)
        );
        let area = titled(&root, &title, &subtitle, FIG)?;
        let (plot, side) = area.split_horizontally(800);
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(&e)?;
        chart
            .configure_mesh()
            .x_desc("θ9, tool traversal angle (°, paper sign)")
            .y_desc("θ4, wrist joint 4 (°)")
            .axis_desc_style((FONT, 15))
            .label_style((FONT, 13))
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .x_label_formatter(&|v| label(*v, 2))
            .y_label_formatter(&|v| label(*v, 1))
            .draw()
            .map_err(&e)?;
        meta.panel(FIG, &chart, x, y);
        let dashed = |pts: Vec<Point>, c: RGBColor| DashedLineSeries::new(pts, 6, 4, line(c, 1));
        let (r9, r4) = (f.theta9_ref_deg, f.theta4_ref_deg);
        chart
            .draw_series(dashed(vec![(r9, y.0), (r9, y.1)], GREEN_))
            .map_err(&e)?;
        chart
            .draw_series(dashed(vec![(x.0, r4), (x.1, r4)], GREEN_))
            .map_err(&e)?;
        for s in f.theta9_sing_deg {
            if s.is_finite() && (s - r9).abs() > 1e-9 {
                chart
                    .draw_series(dashed(vec![(s, y.0), (s, y.1)], ORANGE))
                    .map_err(&e)?;
            }
        }
        // the Limit's slope, under the maneuver (its constant-ratio part has that slope)
        let l = f.limit_c4_per_c9;
        let h = if l.abs() > 1e-12 {
            (0.08 * (y.1 - y.0) / l.abs()).min(0.06 * (x.1 - x.0))
        } else {
            0.06 * (x.1 - x.0)
        };
        chart
            .draw_series(LineSeries::new(
                [(r9 - h, r4 - l * h), (r9 + h, r4 + l * h)],
                line(PURPLE_HALO, 9),
            ))
            .map_err(&e)?;
        for b in &f.branches {
            chart
                .draw_series(LineSeries::new(b.iter().copied(), line(GREY, 1)))
                .map_err(&e)?;
        }
        for part in [&f.crossing[0], &f.crossing[2]] {
            chart
                .draw_series(LineSeries::new(part.iter().copied(), line(BLUE, 2)))
                .map_err(&e)?;
        }
        chart
            .draw_series(LineSeries::new(
                f.crossing[1].iter().copied(),
                line(RED_, 3),
            ))
            .map_err(&e)?;
        meta.series("maneuver", FIG, "polyline", RED_);
        meta.series("actual_crossing", FIG, "polyline", BLUE);
        chart
            .draw_series(
                f.step_ends
                    .iter()
                    .map(|&p| Circle::new(p, 3, DARK.stroke_width(1))),
            )
            .map_err(&e)?;
        meta.series("step_ends", FIG, "circle", DARK);
        chart
            .draw_series([Circle::new((r9, r4), 4, DARK.filled())])
            .map_err(&e)?;
        let entries = [
            (
                Swatch::Line(GREY, 1),
                "actual path θ7 = 0, every branch".into(),
            ),
            (
                Swatch::Line(BLUE, 2),
                "actual path before / after the maneuver".into(),
            ),
            (Swatch::Line(RED_, 3), "avoidance maneuver (θ7 ≠ 0)".into()),
            (
                Swatch::Marker(DARK, false),
                "ends of its execution steps".into(),
            ),
            (
                Swatch::Marker(DARK, true),
                "least-maximum point (θ9ref, θ4ref)".into(),
            ),
            (Swatch::Dashed(GREEN_), "θ9ref and θ4ref".into()),
            (Swatch::Dashed(ORANGE), "θ9sing before / after".into()),
            (
                Swatch::Line(PURPLE_HALO, 9),
                format!("slope of the Limit C4/C9 = {}", label(l, 3)),
            ),
        ];
        let notes = [
            "θ4 of each branch is unwrapped and",
            "shifted by whole turns (360°) to lie",
            "near the crossing, as in Fig. 6.",
            "Traversal: increasing θ9.",
        ];
        legend(&side, "Legend", &entries, FIG)?;
        notes_below(&side, &notes, entries.len(), FIG)?;
        root.present().map_err(&e)?;
    }
    meta.insert(svg, FIG)
}

/// Lines of notes under a legend of `entries` entries.
fn notes_below(
    area: &DrawingArea<SVGBackend, Shift>,
    notes: &[&str],
    entries: usize,
    figure: &'static str,
) -> Result<(), FigureError> {
    let e = draw_error(figure);
    let style = (FONT, 12)
        .into_font()
        .color(&DARK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let y0 = 56 + 24 * entries as i32 + 12;
    for (i, n) in notes.iter().enumerate() {
        area.draw(&Text::new(
            n.to_string(),
            (8, y0 + 17 * i as i32),
            style.clone(),
        ))
        .map_err(&e)?;
    }
    Ok(())
}

/// The runs of `pts` inside the box `x` × `y` (each run of two points or more).
fn inside(pts: &[Point], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<Point>> {
    let mut out: Vec<Vec<Point>> = vec![Vec::new()];
    for &p in pts {
        if (x.0..=x.1).contains(&p.0) && (y.0..=y.1).contains(&p.1) {
            if let Some(run) = out.last_mut() {
                run.push(p);
            }
        } else if out.last().is_some_and(|run| !run.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|run| run.len() > 1);
    out
}

/// The map radius of a pole at `alpha_deg` from the pole of joint 4 (deg, stereographic).
fn map_radius(alpha_deg: f64) -> f64 {
    (2.0 * (0.5 * alpha_deg.to_radians()).tan()).to_degrees()
}

/// The wrist map of one case (Figs. 8-9), as an SVG document.
///
/// Stereographic projection centred on the pole of joint 4: the polar angle is θ4, the radius
/// the angle between the joint-4 and joint-6 axes (set by joint 5). Drawn: the pole of joint 6
/// along every actual-path branch and along the crossing (before, the maneuver, after), the
/// pole of joint 8 (the desired tool direction) along the maneuver, the arcs of joint 7 between
/// them at the maneuver's step ends (the tool deviation) and the least-maximum deviation's arc.
pub(crate) fn wrist_svg(f: &CaseFigure) -> Result<String, FigureError> {
    const FIG: &str = "wrist";
    let e = draw_error(FIG);
    let w = &f.wrist;
    // the view: the maneuver's poles and the pole of joint 4, padded, at equal scales; the
    // actual path is cut at its edge
    let view = |f: fn(&Point) -> f64| {
        let v = w.crossing_j6[1].iter().chain(&w.maneuver_j8).map(f);
        let (lo, hi) = v.fold((0.0_f64, 0.0_f64), |a, v| (a.0.min(v), a.1.max(v)));
        let pad = 0.25 * (hi - lo).max(2.0);
        (lo - pad, hi + pad)
    };
    let (vx, vy) = (view(|p| p.0), view(|p| p.1));
    let mut svg = String::new();
    let mut meta = Meta::default();
    {
        let root = SVGBackend::with_string(&mut svg, (1060, 760)).into_drawing_area();
        let title = format!(
            "{}: wrist map at tool deflection {}° ({})",
            f.robot,
            label(f.deflection_deg, 4),
            f.class
        );
        let subtitle = format!(
            "case {}: poles of joints 6 and 8 in stereographic projection centred on the pole \
             of joint 4 (cf. the paper's Figs. 8-9)",
            f.name
        );
        let area = titled(&root, &title, &subtitle, FIG)?;
        let (plot, side) = area.split_horizontally(720);
        let (pw, ph) = plot.dim_in_pixel();
        let margin = 16;
        let aspect = (pw as f64 - 2.0 * margin as f64) / (ph as f64 - 2.0 * margin as f64);
        // widen the narrower side of the view to the plot's aspect
        let (cx, cy) = (0.5 * (vx.0 + vx.1), 0.5 * (vy.0 + vy.1));
        let half_y = (0.5 * (vy.1 - vy.0)).max(0.5 * (vx.1 - vx.0) / aspect);
        let (x, y) = (
            (cx - half_y * aspect, cx + half_y * aspect),
            (cy - half_y, cy + half_y),
        );
        let r = half_y * aspect.max(1.0) + cx.hypot(cy);
        let mut chart = ChartBuilder::on(&plot)
            .margin(margin)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(&e)?;
        meta.panel(FIG, &chart, x, y);
        // polar grid: circles of constant angle from the pole of joint 4, radial lines of θ4
        let step = [1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0]
            .into_iter()
            .find(|s| map_radius(6.0 * s) >= half_y || *s >= 45.0)
            .unwrap_or(45.0);
        let grid_text = (FONT, 12)
            .into_font()
            .color(&GREY)
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        let mut k = 1.0;
        while map_radius(k * step) <= r && k < 40.0 {
            let rr = map_radius(k * step);
            let circle: Vec<Point> = (0..=180)
                .map(|i| {
                    let t = (i as f64 * 2.0).to_radians();
                    (rr * t.cos(), rr * t.sin())
                })
                .collect();
            for run in inside(&circle, x, y) {
                chart
                    .draw_series(LineSeries::new(run, line(GRID, 1)))
                    .map_err(&e)?;
            }
            let t = 100f64.to_radians();
            let at = (rr * t.cos(), rr * t.sin());
            if at.0 > x.0 && at.0 < x.1 && at.1 > y.0 && at.1 < 0.97 * y.1 {
                chart
                    .draw_series([Text::new(
                        format!("{}°", label(k * step, 0)),
                        (rr * t.cos(), rr * t.sin()),
                        grid_text.clone(),
                    )])
                    .map_err(&e)?;
            }
            k += 1.0;
        }
        let spoke_text = (FONT, 12)
            .into_font()
            .color(&GREY)
            .pos(Pos::new(HPos::Center, VPos::Center));
        for i in 0..12 {
            let t = (30.0 * i as f64).to_radians();
            let (c, s) = (t.cos(), t.sin());
            // to the frame's edge along the spoke (the pole of joint 4 is inside the frame)
            let edge = |d: f64, lo: f64, hi: f64| {
                if d > 1e-12 {
                    hi / d
                } else if d < -1e-12 {
                    lo / d
                } else {
                    f64::INFINITY
                }
            };
            let reach = edge(c, x.0, x.1).min(edge(s, y.0, y.1));
            chart
                .draw_series(LineSeries::new(
                    [(0.0, 0.0), (reach * c, reach * s)],
                    line(GRID, 1),
                ))
                .map_err(&e)?;
            let at = 0.9 * reach;
            // a spoke too short for its label (the pole near the frame's edge) goes unlabelled
            if at < 0.45 * half_y {
                continue;
            }
            chart
                .draw_series([Text::new(
                    format!(
                        "θ4 = {}°",
                        label(30.0 * i as f64 - if i > 6 { 360.0 } else { 0.0 }, 0)
                    ),
                    (at * c, at * s),
                    spoke_text.clone(),
                )])
                .map_err(&e)?;
        }
        for b in &w.branches {
            for run in inside(b, x, y) {
                chart
                    .draw_series(LineSeries::new(run, line(GREY, 1)))
                    .map_err(&e)?;
            }
        }
        // at most about 16 arcs, evenly among the step ends
        let every = w.arcs.len().div_ceil(16).max(1);
        for a in w.arcs.iter().step_by(every) {
            chart
                .draw_series(LineSeries::new(a.iter().copied(), line(PURPLE, 1)))
                .map_err(&e)?;
        }
        chart
            .draw_series(LineSeries::new(
                w.least_max_arc.iter().copied(),
                line(PURPLE, 3),
            ))
            .map_err(&e)?;
        for part in [&w.crossing_j6[0], &w.crossing_j6[2]] {
            for run in inside(part, x, y) {
                chart
                    .draw_series(LineSeries::new(run, line(BLUE, 2)))
                    .map_err(&e)?;
            }
        }
        chart
            .draw_series(LineSeries::new(
                w.maneuver_j8.iter().copied(),
                line(GREEN_, 2),
            ))
            .map_err(&e)?;
        chart
            .draw_series(LineSeries::new(
                w.crossing_j6[1].iter().copied(),
                line(RED_, 3),
            ))
            .map_err(&e)?;
        meta.series("maneuver_j6", FIG, "polyline", RED_);
        meta.series("maneuver_j8", FIG, "polyline", GREEN_);
        meta.series("actual_crossing_j6", FIG, "polyline", BLUE);
        chart
            .draw_series([Circle::new((0.0, 0.0), 5, DARK.filled())])
            .map_err(&e)?;
        let entries = [
            (
                Swatch::Marker(DARK, true),
                "pole of joint 4 (centre)".into(),
            ),
            (
                Swatch::Line(GREY, 1),
                "pole of joint 6, actual path, every branch".into(),
            ),
            (
                Swatch::Line(BLUE, 2),
                "pole of joint 6, actual path before / after".into(),
            ),
            (
                Swatch::Line(RED_, 3),
                "pole of joint 6 on the maneuver".into(),
            ),
            (
                Swatch::Line(GREEN_, 2),
                "pole of joint 8 (desired tool axis)".into(),
            ),
            (
                Swatch::Line(PURPLE, 1),
                "joint-7 arcs (θ7) at step ends".into(),
            ),
            (
                Swatch::Line(PURPLE, 3),
                format!("least-maximum deviation {}°", label(f.deviation_deg, 3)),
            ),
        ];
        let notes = [
            "Polar angle: θ4 (θ4 + 180° across the",
            "centre, where θ5 passes ω4 ∥ ω6).",
            "Radius: the angle α between the axes",
            "of joints 4 and 6 (grey circles, in",
            "degrees), set by joint 5; stereographic",
            "projection: r = 2 tan(α/2).",
            "The actual path of joint 6 splits into",
            "the reference path (pole of joint 8)",
            "and the adjusted path (pole of joint 6)",
            "while the tool deviates (Fig. 8).",
        ];
        legend(&side, "Legend", &entries, FIG)?;
        notes_below(&side, &notes, entries.len(), FIG)?;
        root.present().map_err(&e)?;
    }
    meta.insert(svg, FIG)
}

/// Deviation, class and Limit against deflection over a task (Tables 2-3 at a glance), as an
/// SVG document: two stacked panels sharing the deflection axis, the class of each case shaded
/// as bands along it (each reaching halfway to the neighbouring cases).
pub(crate) fn sweep_svg(s: &SweepFigure) -> Result<String, FigureError> {
    const FIG: &str = "sweep";
    let e = draw_error(FIG);
    if s.points.is_empty() {
        return Err(FigureError::Empty {
            figure: FIG,
            reason: "no case was planned",
        });
    }
    let bands = s.bands();
    let x = (
        bands.first().map_or(-1.0, |b| b.0),
        bands.last().map_or(1.0, |b| b.1),
    );
    let dev = padded(s.points.iter().map(|p| p.deviation_deg), 0.08);
    let lim = padded(s.points.iter().map(|p| p.limit_c4_per_c9), 0.08);
    let mut svg = String::new();
    let mut meta = Meta::default();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 760)).into_drawing_area();
        let title = format!(
            "{}: deviation, class and Limit against tool deflection",
            s.robot
        );
        let mut subtitle = format!(
            "{} planned cases from {}° to {}° (the structure of the paper's Tables 2-3)",
            s.points.len(),
            label(s.points[0].deflection_deg, 3),
            label(s.points[s.points.len() - 1].deflection_deg, 3)
        );
        if !s.failed.is_empty() {
            subtitle.push_str(&format!("; {} failed, not drawn", s.failed.len()));
        }
        let area = titled(&root, &title, &subtitle, FIG)?;
        let (plot, side) = area.split_horizontally(840);
        let (top, bottom) = plot.split_vertically(plot.dim_in_pixel().1 / 2);
        let panels = [
            (
                &top,
                "deviation",
                dev,
                "least-maximum deviation θ7* (°)",
                BLUE,
            ),
            (&bottom, "limit", lim, "Limit C4/C9 (paper sign)", RED_),
        ];
        for (area, name, yr, ydesc, colour) in panels {
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d(x.0..x.1, yr.0..yr.1)
                .map_err(&e)?;
            for &(a, b, c) in &bands {
                chart
                    .draw_series([Rectangle::new(
                        [(a, yr.0), (b, yr.1)],
                        class_colour(c).mix(0.35).filled(),
                    )])
                    .map_err(&e)?;
            }
            chart
                .configure_mesh()
                .x_desc("tool deflection (°)")
                .y_desc(ydesc)
                .axis_desc_style((FONT, 15))
                .label_style((FONT, 13))
                .bold_line_style(GRID.mix(0.6))
                .light_line_style(TRANSPARENT)
                .x_label_formatter(&|v| label(*v, 2))
                .y_label_formatter(&|v| label(*v, 2))
                .draw()
                .map_err(&e)?;
            meta.panel(name, &chart, x, yr);
            let pts: Vec<Point> = s
                .points
                .iter()
                .map(|p| {
                    (
                        p.deflection_deg,
                        if name == "deviation" {
                            p.deviation_deg
                        } else {
                            p.limit_c4_per_c9
                        },
                    )
                })
                .collect();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), line(colour, 1)))
                .map_err(&e)?;
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(&e)?;
            meta.series(name, name, "circle", colour);
        }
        let mut classes: Vec<PathClass> = Vec::new();
        for b in &bands {
            if !classes.contains(&b.2) {
                classes.push(b.2);
            }
        }
        let mut entries = vec![
            (
                Swatch::Marker(BLUE, true),
                "least-maximum deviation (°)".into(),
            ),
            (
                Swatch::Marker(RED_, true),
                "Limit: the maneuver's C4/C9".into(),
            ),
        ];
        entries.extend(
            classes
                .iter()
                .map(|&c| (Swatch::Band(class_colour(c)), format!("class: {c}"))),
        );
        let notes = [
            "Shading: the class of the actual path",
            "of each case, reaching halfway to the",
            "neighbouring cases.",
        ];
        legend(&side, "Legend", &entries, FIG)?;
        notes_below(&side, &notes, entries.len(), FIG)?;
        root.present().map_err(&e)?;
    }
    meta.insert(svg, FIG)
}

/// Every figure of `plan --plot` as (file name, SVG document): per planned case
/// `<case>_theta4.svg` and `<case>_wrist.svg`, and `sweep.svg` when a case was planned.
pub fn figures_svg(report: &PlanReport) -> Result<Vec<(String, String)>, FigureError> {
    let mut out = Vec::new();
    for (name, f) in case_figures(report) {
        out.push((format!("{name}_theta4.svg"), theta4_svg(&f)?));
        out.push((format!("{name}_wrist.svg"), wrist_svg(&f)?));
    }
    let sweep = SweepFigure::new(&report.model.robot.name, &super::summary_rows(report));
    if !sweep.points.is_empty() {
        out.push(("sweep.svg".into(), sweep_svg(&sweep)?));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_trim_zeros_and_never_say_minus_zero() {
        assert_eq!(label(12.2, 4), "12.2");
        assert_eq!(label(-8.0, 4), "-8");
        assert_eq!(label(-0.00001, 3), "0");
        assert_eq!(label(48.0, 0), "48");
    }

    #[test]
    fn runs_inside_a_box_split_where_the_curve_leaves() {
        let pts = [(0.0, 0.0), (1.0, 0.0), (9.0, 0.0), (1.0, 1.0), (0.5, 0.5)];
        let runs = inside(&pts, (-2.0, 2.0), (-2.0, 2.0));
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[1], vec![(1.0, 1.0), (0.5, 0.5)]);
    }

    #[test]
    fn an_empty_sweep_is_an_error_not_a_panic() {
        let s = SweepFigure {
            robot: "r".into(),
            points: Vec::new(),
            failed: vec!["a".into()],
        };
        assert!(matches!(sweep_svg(&s), Err(FigureError::Empty { .. })));
    }
}
