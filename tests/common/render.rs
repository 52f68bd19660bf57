//! SVG to PNG with resvg (pure Rust): the one renderer of the figure tests and of
//! `examples/figures.rs`. Text is drawn with the system's fonts where it has them ("DejaVu
//! Sans" as the generic sans-serif); without fonts the text is left out and the rest is drawn.

use resvg::tiny_skia::Pixmap;
use resvg::usvg;

/// The SVG document `svg` rendered at `scale` (1 = its own pixel size), on white.
pub fn render(svg: &str, scale: f32) -> Pixmap {
    let mut opt = usvg::Options::default();
    {
        let db = opt.fontdb_mut();
        db.load_system_fonts();
        db.set_sans_serif_family("DejaVu Sans");
    }
    let tree = usvg::Tree::from_str(svg, &opt).expect("resvg parses the SVG");
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .expect("a non-empty figure");
    let mut pixmap = Pixmap::new(size.width(), size.height()).expect("a pixmap of that size");
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
}

/// The PNG file of `svg` rendered at `scale`.
pub fn png(svg: &str, scale: f32) -> Vec<u8> {
    render(svg, scale).encode_png().expect("PNG encoding")
}

/// How many pixels of `p` differ from white.
pub fn inked_pixels(p: &Pixmap) -> usize {
    p.pixels()
        .iter()
        .filter(|c| (c.red(), c.green(), c.blue()) != (255, 255, 255))
        .count()
}
