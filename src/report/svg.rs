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

use super::figures::{case_figures, CaseFigure, Point, SweepFigure, SweepPoint, WristMap};
use crate::case::batch::PlanReport;
use crate::method::classes::PathClass;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{CoordMapper, Drawable, PointCollection};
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

/// A line of `w` px in `c`.
fn line(c: RGBColor, w: u32) -> ShapeStyle {
    c.stroke_width(w)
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

/// A drawing area of a figure.
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// What the legend column of a figure shows: the entries, then lines of notes under them.
struct Key {
    entries: Vec<(Swatch, String)>,
    notes: &'static [&'static str],
}

/// One figure as an SVG document of `size` px: a white ground with `title` and `subtitle` over
/// it; below them, on the left the plot, `plot_px` px wide, drawn by `plot` (which records its
/// panels and series in the metadata and returns its key), on the right the key's legend and
/// notes; the metadata goes in after the `<svg>` tag. Every figure of this module is drawn so.
fn figure(
    fig: &'static str,
    size: (u32, u32),
    (title, subtitle): (&str, &str),
    plot_px: i32,
    plot: impl FnOnce(&Area, &mut Meta) -> Result<Key, FigureError>,
) -> Result<String, FigureError> {
    let mut svg = String::new();
    let mut meta = Meta::default();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let area = titled(&root, title, subtitle, fig)?;
        let (left, side) = area.split_horizontally(plot_px);
        let key = plot(&left, &mut meta)?;
        legend(&side, "Legend", &key.entries, fig)?;
        notes_below(&side, key.notes, key.entries.len(), fig)?;
        root.present().map_err(draw_error(fig))?;
    }
    meta.insert(svg, fig)
}

/// The data ranges of a panel, in the figure's units (degrees; C4/C9 dimensionless).
#[derive(Clone, Copy)]
struct View {
    x: (f64, f64),
    y: (f64, f64),
}

/// The grid, tick labels and axis descriptions of a panel with axes (x ticks to 2 decimals).
struct Mesh<'s> {
    x_desc: &'s str,
    y_desc: &'s str,
    y_decimals: usize,
    /// The lines at the labelled ticks.
    grid: ShapeStyle,
    /// The lines between them.
    fine: ShapeStyle,
}

/// A panel being drawn: its chart over `view`, the panel's name in the metadata and the
/// figure's name (for errors).
struct Panel<'a, 'b> {
    chart: Chart<'a, 'b>,
    view: View,
    name: &'static str,
    fig: &'static str,
}

impl<'a, 'b> Panel<'a, 'b> {
    /// A panel over `view` on `area`, `margin` px inside it, without axes.
    fn bare(
        area: &'a Area<'b>,
        (fig, name): (&'static str, &'static str),
        view: View,
        margin: u32,
    ) -> Result<Self, FigureError> {
        let chart = ChartBuilder::on(area)
            .margin(margin)
            .build_cartesian_2d(view.x.0..view.x.1, view.y.0..view.y.1)
            .map_err(draw_error(fig))?;
        Ok(Panel {
            chart,
            view,
            name,
            fig,
        })
    }

    /// A panel over `view` on `area`, `margin` px inside it, with room for axes: x labels
    /// `x_labels_px` px high below, y labels 64 px wide on the left (drawn by [`Self::mesh`]).
    fn with_axes(
        area: &'a Area<'b>,
        (fig, name): (&'static str, &'static str),
        view: View,
        margin: u32,
        x_labels_px: u32,
    ) -> Result<Self, FigureError> {
        let chart = ChartBuilder::on(area)
            .margin(margin)
            .x_label_area_size(x_labels_px)
            .y_label_area_size(64)
            .build_cartesian_2d(view.x.0..view.x.1, view.y.0..view.y.1)
            .map_err(draw_error(fig))?;
        Ok(Panel {
            chart,
            view,
            name,
            fig,
        })
    }

    /// Draws the axes of `m`: grid, tick labels, descriptions.
    fn mesh(&mut self, m: &Mesh) -> Result<(), FigureError> {
        self.chart
            .configure_mesh()
            .x_desc(m.x_desc)
            .y_desc(m.y_desc)
            .axis_desc_style((FONT, 15))
            .label_style((FONT, 13))
            .bold_line_style(m.grid)
            .light_line_style(m.fine)
            .x_label_formatter(&|v| label(*v, 2))
            .y_label_formatter(&|v| label(*v, m.y_decimals))
            .draw()
            .map_err(draw_error(self.fig))
    }

    /// Records the panel's axis transform in `meta`.
    fn record(&self, meta: &mut Meta) {
        meta.panel(self.name, &self.chart, self.view.x, self.view.y);
    }

    /// Records a series of this panel, drawn in `colour` as `element`s, in `meta`.
    fn series(&self, meta: &mut Meta, name: &str, element: &str, colour: RGBColor) {
        meta.series(name, self.name, element, colour);
    }

    /// Draws shapes (markers, text, bands) at data coordinates.
    fn shapes<B, E, R, S>(&mut self, shapes: S) -> Result<(), FigureError>
    where
        B: CoordMapper,
        for<'x> &'x E: PointCollection<'x, Point, B>,
        E: Drawable<SVGBackend<'b>, B>,
        R: std::borrow::Borrow<E>,
        S: IntoIterator<Item = R>,
    {
        let fig = self.fig;
        self.chart
            .draw_series(shapes)
            .map(|_| ())
            .map_err(draw_error(fig))
    }

    /// Draws `pts` as one polyline.
    fn polyline(
        &mut self,
        pts: impl IntoIterator<Item = Point>,
        style: ShapeStyle,
    ) -> Result<(), FigureError> {
        self.shapes(LineSeries::new(pts, style))
    }

    /// Draws the runs of `pts` inside the view, each as a polyline: a curve cut at the frame.
    fn clipped(&mut self, pts: &[Point], style: ShapeStyle) -> Result<(), FigureError> {
        for run in inside(pts, self.view.x, self.view.y) {
            self.polyline(run, style)?;
        }
        Ok(())
    }

    /// Draws a dashed line from `a` to `b` in `c`, 1 px (dashes of 6 px, gaps of 4).
    fn dashed(&mut self, a: Point, b: Point, c: RGBColor) -> Result<(), FigureError> {
        self.shapes(DashedLineSeries::new(vec![a, b], 6, 4, line(c, 1)))
    }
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
    let view = theta4_view(f);
    let (title, subtitle) = theta4_titles(f);
    figure(FIG, (1100, 680), (&title, &subtitle), 800, |plot, meta| {
        let mut p = Panel::with_axes(plot, (FIG, FIG), view, 12, 48)?;
        p.mesh(&Mesh {
            x_desc: "θ9, tool traversal angle (°, paper sign)",
            y_desc: "θ4, wrist joint 4 (°)",
            y_decimals: 1,
            grid: GRID.into(),
            fine: WHITE.into(),
        })?;
        p.record(meta);
        theta4_references(&mut p, f)?;
        theta4_curves(&mut p, f, meta)?;
        Ok(theta4_key(f))
    })
}

/// The ranges of θ4 against θ9 (deg): of every branch and the crossing, θ9 padded by 2 % of
/// its span, θ4 (and θ4ref) by 5 %.
fn theta4_view(f: &CaseFigure) -> View {
    let drawn = || {
        f.branches
            .iter()
            .flatten()
            .chain(f.crossing.iter().flatten())
    };
    View {
        x: padded(drawn().map(|p| p.0), 0.02),
        y: padded(drawn().map(|p| p.1).chain([f.theta4_ref_deg]), 0.05),
    }
}

/// The title (robot, deflection in degrees, class) and subtitle (case, θ7*, the Limit, θ9ref
/// and θ4ref) of θ4 against θ9.
fn theta4_titles(f: &CaseFigure) -> (String, String) {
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
    (title, subtitle)
}

/// The references of θ4 against θ9, under the curves: dashed lines at θ9ref and θ4ref (green)
/// and at θ9sing of either side where it differs from θ9ref (orange), and the Limit's slope
/// C4/C9 through (θ9ref, θ4ref), wide and light (the maneuver's constant-ratio part has that
/// slope), about 8 % of the θ4 range high or 12 % of the θ9 range wide. Degrees.
fn theta4_references(p: &mut Panel, f: &CaseFigure) -> Result<(), FigureError> {
    let View { x, y } = p.view;
    let (r9, r4) = (f.theta9_ref_deg, f.theta4_ref_deg);
    p.dashed((r9, y.0), (r9, y.1), GREEN_)?;
    p.dashed((x.0, r4), (x.1, r4), GREEN_)?;
    for s in f.theta9_sing_deg {
        if s.is_finite() && (s - r9).abs() > 1e-9 {
            p.dashed((s, y.0), (s, y.1), ORANGE)?;
        }
    }
    let l = f.limit_c4_per_c9;
    let h = if l.abs() > 1e-12 {
        (0.08 * (y.1 - y.0) / l.abs()).min(0.06 * (x.1 - x.0))
    } else {
        0.06 * (x.1 - x.0)
    };
    p.polyline(
        [(r9 - h, r4 - l * h), (r9 + h, r4 + l * h)],
        line(PURPLE_HALO, 9),
    )
}

/// The curves of θ4 against θ9 (deg): every actual-path branch (grey), the crossing's
/// actual-path parts (blue) and its maneuver (red), the maneuver's step ends (rings) and the
/// least-maximum point (dot); the series recorded in `meta`.
fn theta4_curves(p: &mut Panel, f: &CaseFigure, meta: &mut Meta) -> Result<(), FigureError> {
    for b in &f.branches {
        p.polyline(b.iter().copied(), line(GREY, 1))?;
    }
    for part in [&f.crossing[0], &f.crossing[2]] {
        p.polyline(part.iter().copied(), line(BLUE, 2))?;
    }
    p.polyline(f.crossing[1].iter().copied(), line(RED_, 3))?;
    p.series(meta, "maneuver", "polyline", RED_);
    p.series(meta, "actual_crossing", "polyline", BLUE);
    p.shapes(
        f.step_ends
            .iter()
            .map(|&q| Circle::new(q, 3, DARK.stroke_width(1))),
    )?;
    p.series(meta, "step_ends", "circle", DARK);
    p.shapes([Circle::new(
        (f.theta9_ref_deg, f.theta4_ref_deg),
        4,
        DARK.filled(),
    )])
}

/// The legend and notes of θ4 against θ9.
fn theta4_key(f: &CaseFigure) -> Key {
    let entries = vec![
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
            format!("slope of the Limit C4/C9 = {}", label(f.limit_c4_per_c9, 3)),
        ),
    ];
    Key {
        entries,
        notes: &[
            "θ4 of each branch is unwrapped and",
            "shifted by whole turns (360°) to lie",
            "near the crossing, as in Fig. 6.",
            "Traversal: increasing θ9.",
        ],
    }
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
    /// The wrist map's margin inside its area (px).
    const MARGIN: u32 = 16;
    let title = format!(
        "{}: wrist map at tool deflection {}° ({})",
        f.robot,
        label(f.deflection_deg, 4),
        f.class
    );
    let subtitle = format!(
        "case {}: poles of joints 6 and 8 in stereographic projection centred on the pole of \
         joint 4 (cf. the paper's Figs. 8-9)",
        f.name
    );
    figure(FIG, (1060, 760), (&title, &subtitle), 720, |plot, meta| {
        let frame = MapFrame::fit(&f.wrist, plot.dim_in_pixel(), MARGIN);
        let mut p = Panel::bare(plot, (FIG, FIG), frame.view, MARGIN)?;
        p.record(meta);
        polar_circles(&mut p, &frame)?;
        polar_spokes(&mut p, &frame)?;
        wrist_curves(&mut p, &f.wrist, meta)?;
        Ok(wrist_key(f))
    })
}

/// Where the wrist map looks (map degrees, equal scales on both axes).
struct MapFrame {
    view: View,
    /// Half the view's height.
    half_y: f64,
    /// A map radius beyond every corner of the view (the polar grid is drawn out to it).
    reach: f64,
}

impl MapFrame {
    /// The view of `w` on a plot of `plot_px` (px) drawn `margin` px inside: the maneuver's
    /// poles and the pole of joint 4, padded by a quarter of their span (at least 2°) on either
    /// side, the narrower side widened to the plot's aspect; the actual path is cut at its
    /// edge.
    fn fit(w: &WristMap, (pw, ph): (u32, u32), margin: u32) -> Self {
        let range = |f: fn(&Point) -> f64| {
            let v = w.crossing_j6[1].iter().chain(&w.maneuver_j8).map(f);
            let (lo, hi) = v.fold((0.0_f64, 0.0_f64), |a, v| (a.0.min(v), a.1.max(v)));
            let pad = 0.25 * (hi - lo).max(2.0);
            (lo - pad, hi + pad)
        };
        let (vx, vy) = (range(|p| p.0), range(|p| p.1));
        let aspect = (pw as f64 - 2.0 * margin as f64) / (ph as f64 - 2.0 * margin as f64);
        let (cx, cy) = (0.5 * (vx.0 + vx.1), 0.5 * (vy.0 + vy.1));
        let half_y = (0.5 * (vy.1 - vy.0)).max(0.5 * (vx.1 - vx.0) / aspect);
        MapFrame {
            view: View {
                x: (cx - half_y * aspect, cx + half_y * aspect),
                y: (cy - half_y, cy + half_y),
            },
            half_y,
            reach: half_y * aspect.max(1.0) + cx.hypot(cy),
        }
    }
}

/// The wrist map's circles of constant angle α from the pole of joint 4 (light grey, labelled
/// in degrees at 100° of polar angle where inside the view): every `step` degrees out to the
/// frame's reach, `step` the least of 1, 2, 5, ..., 45° that puts six circles beyond the
/// view's half height.
fn polar_circles(p: &mut Panel, frame: &MapFrame) -> Result<(), FigureError> {
    let View { x, y } = p.view;
    let step = [1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0]
        .into_iter()
        .find(|s| map_radius(6.0 * s) >= frame.half_y || *s >= 45.0)
        .unwrap_or(45.0);
    let grid_text = (FONT, 12)
        .into_font()
        .color(&GREY)
        .pos(Pos::new(HPos::Left, VPos::Bottom));
    let mut k = 1.0;
    while map_radius(k * step) <= frame.reach && k < 40.0 {
        let rr = map_radius(k * step);
        let circle: Vec<Point> = (0..=180)
            .map(|i| {
                let t = (i as f64 * 2.0).to_radians();
                (rr * t.cos(), rr * t.sin())
            })
            .collect();
        p.clipped(&circle, line(GRID, 1))?;
        let t = 100f64.to_radians();
        let at = (rr * t.cos(), rr * t.sin());
        if at.0 > x.0 && at.0 < x.1 && at.1 > y.0 && at.1 < 0.97 * y.1 {
            p.shapes([Text::new(
                format!("{}°", label(k * step, 0)),
                (rr * t.cos(), rr * t.sin()),
                grid_text.clone(),
            )])?;
        }
        k += 1.0;
    }
    Ok(())
}

/// The wrist map's radial lines of θ4 every 30°, from the pole of joint 4 (inside the view) to
/// the view's edge, each labelled "θ4 = …°" (-150° to 180°) at 90 % of its length unless
/// shorter than 45 % of the view's half height there.
fn polar_spokes(p: &mut Panel, frame: &MapFrame) -> Result<(), FigureError> {
    let View { x, y } = p.view;
    let spoke_text = (FONT, 12)
        .into_font()
        .color(&GREY)
        .pos(Pos::new(HPos::Center, VPos::Center));
    // the distance to the edge at `lo` or `hi` along a direction of component `d`
    let edge = |d: f64, lo: f64, hi: f64| {
        if d > 1e-12 {
            hi / d
        } else if d < -1e-12 {
            lo / d
        } else {
            f64::INFINITY
        }
    };
    for i in 0..12 {
        let t = (30.0 * i as f64).to_radians();
        let (c, s) = (t.cos(), t.sin());
        let reach = edge(c, x.0, x.1).min(edge(s, y.0, y.1));
        p.polyline([(0.0, 0.0), (reach * c, reach * s)], line(GRID, 1))?;
        let at = 0.9 * reach;
        // a spoke too short for its label (the pole near the frame's edge) goes unlabelled
        if at < 0.45 * frame.half_y {
            continue;
        }
        p.shapes([Text::new(
            format!(
                "θ4 = {}°",
                label(30.0 * i as f64 - if i > 6 { 360.0 } else { 0.0 }, 0)
            ),
            (at * c, at * s),
            spoke_text.clone(),
        )])?;
    }
    Ok(())
}

/// The wrist map's curves (map degrees): the pole of joint 6 along every actual-path branch
/// (grey) and the crossing's actual-path parts (blue), cut at the view's edge; the joint-7 arcs
/// at up to about 16 of the maneuver's step ends (thin purple) and the least-maximum one
/// (thick); the pole of joint 8 (green) and of joint 6 (red) along the maneuver; the pole of
/// joint 4 (dot, the centre); the series recorded in `meta`.
fn wrist_curves(p: &mut Panel, w: &WristMap, meta: &mut Meta) -> Result<(), FigureError> {
    for b in &w.branches {
        p.clipped(b, line(GREY, 1))?;
    }
    let every = w.arcs.len().div_ceil(16).max(1);
    for a in w.arcs.iter().step_by(every) {
        p.polyline(a.iter().copied(), line(PURPLE, 1))?;
    }
    p.polyline(w.least_max_arc.iter().copied(), line(PURPLE, 3))?;
    for part in [&w.crossing_j6[0], &w.crossing_j6[2]] {
        p.clipped(part, line(BLUE, 2))?;
    }
    p.polyline(w.maneuver_j8.iter().copied(), line(GREEN_, 2))?;
    p.polyline(w.crossing_j6[1].iter().copied(), line(RED_, 3))?;
    p.series(meta, "maneuver_j6", "polyline", RED_);
    p.series(meta, "maneuver_j8", "polyline", GREEN_);
    p.series(meta, "actual_crossing_j6", "polyline", BLUE);
    p.shapes([Circle::new((0.0, 0.0), 5, DARK.filled())])
}

/// The legend and notes of the wrist map; θ7* in degrees.
fn wrist_key(f: &CaseFigure) -> Key {
    let entries = vec![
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
    Key {
        entries,
        notes: &[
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
        ],
    }
}

/// Deviation, class and Limit against deflection over a task (Tables 2-3 at a glance), as an
/// SVG document: two stacked panels sharing the deflection axis, the class of each case shaded
/// as bands along it (each reaching halfway to the neighbouring cases).
pub(crate) fn sweep_svg(s: &SweepFigure) -> Result<String, FigureError> {
    const FIG: &str = "sweep";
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
    let (title, subtitle) = sweep_titles(s);
    figure(FIG, (1100, 760), (&title, &subtitle), 840, |plot, meta| {
        let (top, bottom) = plot.split_vertically(plot.dim_in_pixel().1 / 2);
        let deviation = SweepSeries {
            name: "deviation",
            y_desc: "least-maximum deviation θ7* (°)",
            colour: BLUE,
            value: |p| p.deviation_deg,
        };
        let limit = SweepSeries {
            name: "limit",
            y_desc: "Limit C4/C9 (paper sign)",
            colour: RED_,
            value: |p| p.limit_c4_per_c9,
        };
        sweep_panel(&top, s, &bands, x, &deviation, meta)?;
        sweep_panel(&bottom, s, &bands, x, &limit, meta)?;
        Ok(sweep_key(&bands))
    })
}

/// The title (robot) and subtitle (how many cases, the deflections in degrees they span, how
/// many failed) of the sweep.
fn sweep_titles(s: &SweepFigure) -> (String, String) {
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
    (title, subtitle)
}

/// A value of the sweep drawn in its own panel against deflection.
struct SweepSeries {
    /// The panel's and the series' name.
    name: &'static str,
    y_desc: &'static str,
    colour: RGBColor,
    value: fn(&SweepPoint) -> f64,
}

/// One panel of the sweep over the deflections `x` (deg): the class bands shaded under the
/// grid, then `series`' value of each case (its range padded by 8 %) as a line through dots;
/// the panel and series recorded in `meta`.
fn sweep_panel(
    area: &Area,
    s: &SweepFigure,
    bands: &[(f64, f64, PathClass)],
    x: (f64, f64),
    series: &SweepSeries,
    meta: &mut Meta,
) -> Result<(), FigureError> {
    let y = padded(s.points.iter().map(series.value), 0.08);
    let mut p = Panel::with_axes(area, ("sweep", series.name), View { x, y }, 10, 44)?;
    for &(a, b, c) in bands {
        p.shapes([Rectangle::new(
            [(a, y.0), (b, y.1)],
            class_colour(c).mix(0.35).filled(),
        )])?;
    }
    p.mesh(&Mesh {
        x_desc: "tool deflection (°)",
        y_desc: series.y_desc,
        y_decimals: 2,
        grid: GRID.mix(0.6).into(),
        fine: TRANSPARENT.into(),
    })?;
    p.record(meta);
    let pts: Vec<Point> = s
        .points
        .iter()
        .map(|q| (q.deflection_deg, (series.value)(q)))
        .collect();
    p.polyline(pts.iter().copied(), line(series.colour, 1))?;
    p.shapes(
        pts.iter()
            .map(|&q| Circle::new(q, 3, series.colour.filled())),
    )?;
    p.series(meta, series.name, "circle", series.colour);
    Ok(())
}

/// The legend and notes of the sweep: the two series, then each class met, in order along the
/// deflection axis.
fn sweep_key(bands: &[(f64, f64, PathClass)]) -> Key {
    let mut classes: Vec<PathClass> = Vec::new();
    for b in bands {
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
    Key {
        entries,
        notes: &[
            "Shading: the class of the actual path",
            "of each case, reaching halfway to the",
            "neighbouring cases.",
        ],
    }
}

/// Every figure of `plan --plot` as (file name, SVG document): per planned case
/// `<case>_theta4.svg` and `<case>_wrist.svg`, and `sweep.svg` when a case was planned.
pub fn figures_svg(report: &PlanReport) -> Result<Vec<(String, String)>, FigureError> {
    let mut out = Vec::new();
    for (name, f) in case_figures(report) {
        out.extend(case_svgs(name, &f)?);
    }
    out.extend(sweep_file(report)?);
    Ok(out)
}

/// The file names of case `name`'s figures: `<case>_theta4.svg`, `<case>_wrist.svg`.
pub(crate) fn case_svg_names(name: &str) -> [String; 2] {
    [
        crate::task::files::theta4_svg(name),
        crate::task::files::wrist_svg(name),
    ]
}

/// Case `name`'s figures as (file name, SVG document): `<case>_theta4.svg`, `<case>_wrist.svg`.
pub(crate) fn case_svgs(name: &str, f: &CaseFigure) -> Result<[(String, String); 2], FigureError> {
    let [theta4, wrist] = case_svg_names(name);
    Ok([(theta4, theta4_svg(f)?), (wrist, wrist_svg(f)?)])
}

/// The name of the task's figure, `sweep.svg`.
pub(crate) const SWEEP_FILE: &str = crate::task::files::SWEEP_SVG;

/// `sweep.svg` of the task's rows, when a case was planned.
pub(crate) fn sweep_file(report: &PlanReport) -> Result<Option<(String, String)>, FigureError> {
    let sweep = SweepFigure::new(&report.model.robot.name, &super::summary_rows(report));
    if sweep.points.is_empty() {
        return Ok(None);
    }
    Ok(Some((SWEEP_FILE.into(), sweep_svg(&sweep)?)))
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
