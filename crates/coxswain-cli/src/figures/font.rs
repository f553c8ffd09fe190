//! The one font of every figure and plot: DejaVu Sans 2.37, embedded in the binary (license:
//! `assets/DejaVuSans-LICENSE.txt`), and the few metrics the layout needs from it.
//!
//! The SVG names the family [`FAMILY`]; the renderer (`render.rs`) resolves that name to these
//! bytes and to nothing else, so a picture looks the same on every machine.

use std::sync::OnceLock;

/// The embedded font file.
pub(crate) static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family the SVG documents name (the family of [`DEJAVU_SANS`]).
pub const FAMILY: &str = "DejaVu Sans";

/// Font size of a subscript or superscript relative to its text.
pub(crate) const SCRIPT_SCALE: f64 = 0.7;

struct Metrics {
    face: ttf_parser::Face<'static>,
    units_per_em: f64,
    cap_height: f64,
}

fn metrics() -> &'static Metrics {
    static METRICS: OnceLock<Metrics> = OnceLock::new();
    METRICS.get_or_init(|| {
        let face = ttf_parser::Face::parse(DEJAVU_SANS, 0)
            .expect("the embedded DejaVu Sans is a valid font");
        let units_per_em = f64::from(face.units_per_em());
        // DejaVu Sans: 1493 units of 2048.
        let cap_height = face.capital_height().map_or(1493.0, f64::from);
        Metrics {
            face,
            units_per_em,
            cap_height,
        }
    })
}

/// Whether the embedded font has a glyph for `c`.
#[cfg(test)]
pub(crate) fn has_glyph(c: char) -> bool {
    metrics().face.glyph_index(c).is_some_and(|g| g.0 != 0)
}

/// The advance width (px) of `text` set at `size` px: the sum of the glyph advances, without
/// kerning (the renderer kerns; the difference is a fraction of a pixel per pair, so this is
/// good for layout, not for placing glyphs).
pub(crate) fn advance(text: &str, size: f64) -> f64 {
    let m = metrics();
    let units: f64 = text
        .chars()
        .map(|c| {
            m.face
                .glyph_index(c)
                .and_then(|g| m.face.glyph_hor_advance(g))
                .map_or(0.0, f64::from)
        })
        .sum();
    units / m.units_per_em * size
}

/// How far the ink of `text` set at `size` px reaches above and below its baseline (px, both
/// positive for ink above and below): from the glyphs' bounding boxes, so a box from it holds
/// every glyph drawn. Characters without ink (spaces) add nothing; a text without ink has none.
pub(crate) fn ink_extent(text: &str, size: f64) -> (f64, f64) {
    let m = metrics();
    let (mut above, mut below) = (0f64, 0f64);
    for c in text.chars() {
        if let Some(b) = m
            .face
            .glyph_index(c)
            .and_then(|g| m.face.glyph_bounding_box(g))
        {
            above = above.max(f64::from(b.y_max));
            below = below.max(-f64::from(b.y_min));
        }
    }
    (above / m.units_per_em * size, below / m.units_per_em * size)
}

/// The height (px) of the capital letters at `size` px: a baseline this far below a point
/// centres capitals on it.
pub(crate) fn cap_height(size: f64) -> f64 {
    let m = metrics();
    m.cap_height / m.units_per_em * size
}

/// The circumflex drawn over a letter (U+02C6, a spacing glyph of its own): the SVG writer uses
/// it instead of the combining U+0302, which resvg 0.45 loses after a `<tspan>`.
pub(crate) const HAT: char = '\u{2C6}';

/// Where to draw [`HAT`] over `base` at `size` px, as SVG `dx`/`dy` shifts: `(dx, dy)` from the
/// pen after `base` to the hat, and `(dx, dy)` from the pen after the hat back to where it was
/// after `base`. The hat is centred on the ink of `base` and sits as high above it as the
/// circumflex of `Â` above `A`.
pub(crate) fn hat_shifts(base: char, size: f64) -> ((f64, f64), (f64, f64)) {
    let m = metrics();
    let face = &m.face;
    let glyph = |c: char| face.glyph_index(c);
    let bbox = |c: char| glyph(c).and_then(|g| face.glyph_bounding_box(g));
    let adv = |c: char| {
        glyph(c)
            .and_then(|g| face.glyph_hor_advance(g))
            .map_or(0.0, f64::from)
    };
    let (Some(b), Some(h)) = (bbox(base), bbox(HAT)) else {
        return ((0.0, 0.0), (0.0, 0.0));
    };
    let lift = match (bbox('\u{C2}'), bbox('A')) {
        (Some(hatted), Some(plain)) => f64::from(hatted.y_max) - f64::from(plain.y_max),
        _ => 0.0,
    };
    let centre = |r: ttf_parser::Rect| (f64::from(r.x_min) + f64::from(r.x_max)) / 2.0;
    let scale = size / m.units_per_em;
    let dx = (centre(b) - centre(h) - adv(base)) * scale;
    let dy = -(f64::from(b.y_max) + lift - f64::from(h.y_max)) * scale;
    ((dx, dy), (-(dx + adv(HAT) * scale), -dy))
}
