//! A small SVG writer: the scene of a figure or plot, element by element in drawing order.
//!
//! Coordinates are pixels of the picture (origin top left, y down). Text stays real `<text>` in
//! the embedded font's family; a label written with [`Markup::Math`] turns `_x` into a
//! subscript (`z_e` → z with a subscript e), drawn as a `<tspan>` with an explicit baseline shift
//! so that every renderer places it alike.

use crate::html::escape;
use std::fmt::Write as _;

use super::font::{FAMILY, HAT, SCRIPT_SCALE, advance, hat_shifts, ink_extent};

/// An opaque colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// From `0xRRGGBB`.
    pub(crate) const fn hex(v: u32) -> Self {
        Self((v >> 16) as u8, (v >> 8) as u8, v as u8)
    }

    /// Mixed with white: `amount` 0 keeps the colour, 1 is white.
    pub(crate) fn tint(self, amount: f64) -> Self {
        let t = |c: u8| (255.0 - (255.0 - f64::from(c)) * (1.0 - amount)).round() as u8;
        Self(t(self.0), t(self.1), t(self.2))
    }

    pub(crate) fn css(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// The white of the background.
pub(crate) const WHITE: Rgb = Rgb(255, 255, 255);

/// How a line is drawn.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stroke {
    pub color: Rgb,
    /// Width in px.
    pub width: f64,
    /// Dash and gap lengths (px); empty for a solid line.
    pub dash: Vec<f64>,
}

impl Stroke {
    /// A solid line.
    pub(crate) fn solid(color: Rgb, width: f64) -> Self {
        Self {
            color,
            width,
            dash: Vec::new(),
        }
    }

    /// A dashed line.
    pub(crate) fn dashed(color: Rgb, width: f64, dash: &[f64]) -> Self {
        Self {
            color,
            width,
            dash: dash.to_vec(),
        }
    }

    fn attributes(&self) -> String {
        let mut s = format!(
            "stroke=\"{}\" stroke-width=\"{}\"",
            self.color.css(),
            num(self.width)
        );
        if !self.dash.is_empty() {
            let dash: Vec<String> = self.dash.iter().map(|&d| num(d)).collect();
            let _ = write!(s, " stroke-dasharray=\"{}\"", dash.join(" "));
        }
        s
    }
}

/// Where a text's x lies on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

/// How a label's characters are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Markup {
    /// As they are.
    Plain,
    /// `_` followed by letters or digits makes those a subscript.
    Math,
}

/// The look of a piece of text.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TextStyle {
    /// Font size (px).
    pub size: f64,
    pub color: Rgb,
    pub anchor: Anchor,
    pub markup: Markup,
    /// Rotation in degrees about the anchor point (−90: reading upwards).
    pub rotate: f64,
}

impl TextStyle {
    /// Unrotated, left-anchored math text.
    pub(crate) fn new(size: f64, color: Rgb) -> Self {
        Self {
            size,
            color,
            anchor: Anchor::Start,
            markup: Markup::Math,
            rotate: 0.0,
        }
    }

    /// With another anchor.
    pub(crate) fn anchor(self, anchor: Anchor) -> Self {
        Self { anchor, ..self }
    }

    /// With another markup.
    pub(crate) fn markup(self, markup: Markup) -> Self {
        Self { markup, ..self }
    }

    /// Rotated by `degrees`.
    pub(crate) fn rotate(self, degrees: f64) -> Self {
        Self {
            rotate: degrees,
            ..self
        }
    }
}

/// A piece of a label.
#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Text(String),
    Subscript(String),
    /// A letter with a circumflex over it.
    Hat(char),
}

/// The pieces of a label: with [`Markup::Math`], `_` and the letters or digits after it make a
/// subscript, and a letter followed by the combining circumflex U+0302 a hatted letter.
fn pieces(text: &str, markup: Markup) -> Vec<Piece> {
    if markup == Markup::Plain {
        return vec![Piece::Text(text.to_owned())];
    }
    let mut out = Vec::new();
    let mut normal = String::new();
    let mut chars = text.chars().peekable();
    let flush = |normal: &mut String, out: &mut Vec<Piece>| {
        if !normal.is_empty() {
            out.push(Piece::Text(std::mem::take(normal)));
        }
    };
    while let Some(c) = chars.next() {
        if c == '_' && chars.peek().is_some_and(|n| n.is_alphanumeric()) {
            let mut sub = String::new();
            while let Some(&n) = chars.peek() {
                if !n.is_alphanumeric() {
                    break;
                }
                sub.push(n);
                chars.next();
            }
            flush(&mut normal, &mut out);
            out.push(Piece::Subscript(sub));
        } else if chars.peek() == Some(&COMBINING_CIRCUMFLEX) {
            chars.next();
            flush(&mut normal, &mut out);
            out.push(Piece::Hat(c));
        } else {
            normal.push(c);
        }
    }
    flush(&mut normal, &mut out);
    if out.is_empty() {
        out.push(Piece::Text(String::new()));
    }
    out
}

const COMBINING_CIRCUMFLEX: char = '\u{302}';

/// The width (px) `text` takes in `style` (an estimate good to about a pixel; see
/// [`advance`]).
pub(crate) fn text_width(text: &str, style: &TextStyle) -> f64 {
    pieces(text, style.markup)
        .iter()
        .map(|p| match p {
            Piece::Text(s) => advance(s, style.size),
            Piece::Subscript(s) => advance(s, style.size * SCRIPT_SCALE),
            Piece::Hat(c) => advance(&c.to_string(), style.size),
        })
        .sum()
}

/// How far the ink of `text` in `style` reaches above and below its baseline (drawing units),
/// subscripts lowered as [`Scene::text`] draws them and hats raised.
fn vertical_extent(text: &str, style: &TextStyle) -> (f64, f64) {
    let size = style.size;
    pieces(text, style.markup)
        .iter()
        .map(|p| match p {
            Piece::Text(s) => ink_extent(s, size),
            Piece::Subscript(s) => {
                let (a, b) = ink_extent(s, size * SCRIPT_SCALE);
                (a - SUBSCRIPT_DROP * size, b + SUBSCRIPT_DROP * size)
            }
            // The hatted capital's ink (Â) bounds a letter with its hat.
            Piece::Hat(c) => {
                let (a, b) = ink_extent(&c.to_string(), size);
                (a.max(ink_extent("\u{C2}", size).0), b)
            }
        })
        .fold((0.0, 0.0), |(a, b), (x, y)| {
            (f64::max(a, x), f64::max(b, y))
        })
}

/// How far a subscript's baseline lies below the text's, as a fraction of the text's size.
const SUBSCRIPT_DROP: f64 = 0.22;

/// The box a drawn text's ink lies in (drawing units, y down), for checking a layout.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TextBox {
    pub text: String,
    pub left: f64,
    pub top: f64,
    pub right: f64,
    pub bottom: f64,
    /// The region (see [`Scene::begin_region`]) the text was drawn in, by index.
    pub region: Option<usize>,
}

impl TextBox {
    /// Whether the two boxes share more than `slack` units in both directions.
    // Read by the layout tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn overlaps(&self, other: &TextBox, slack: f64) -> bool {
        self.left + slack < other.right
            && other.left + slack < self.right
            && self.top + slack < other.bottom
            && other.top + slack < self.bottom
    }
}

/// A rectangle of the picture (drawing units): left, top, right, bottom.
pub(crate) type Region = (f64, f64, f64, f64);

/// The box of `text` drawn with its anchor at (x, y) in `style`.
pub(crate) fn text_box(x: f64, y: f64, text: &str, style: &TextStyle) -> TextBox {
    let w = text_width(text, style);
    let start = match style.anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => -w / 2.0,
        Anchor::End => -w,
    };
    let (above, below) = vertical_extent(text, style);
    let (s, c) = style.rotate.to_radians().sin_cos();
    let corners = [
        (start, -above),
        (start + w, -above),
        (start, below),
        (start + w, below),
    ]
    .map(|(u, v)| (x + u * c - v * s, y + u * s + v * c));
    let xs = corners.map(|p| p.0);
    let ys = corners.map(|p| p.1);
    TextBox {
        text: text.to_owned(),
        left: xs.iter().copied().fold(f64::INFINITY, f64::min),
        right: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        top: ys.iter().copied().fold(f64::INFINITY, f64::min),
        bottom: ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        region: None,
    }
}

/// How many drawing units make one CSS pixel (1/96 in) of a figure drawn for print: the layout
/// is done in drawing units (fonts of 15 to 26 units), and the document's `viewBox` maps it onto
/// its physical size, so that a 7-in figure has 10-px (7.5-pt) tick labels.
pub(crate) const UNITS_PER_PX: f64 = 1.5;

/// An SVG document being drawn.
pub(crate) struct Scene {
    width: u32,
    height: u32,
    /// The document's size in CSS pixels (`width` × `height` drawing units are shown at it).
    px: (u32, u32),
    id_prefix: String,
    defs: String,
    body: String,
    clips: usize,
    open_groups: usize,
    /// The classes of the open groups, innermost last.
    classes: Vec<String>,
    /// The extent of every text drawn, in order.
    texts: Vec<TextBox>,
    /// The regions declared (panels), and the one texts are drawn in now.
    regions: Vec<Region>,
    region: Option<usize>,
    /// The polylines drawn inside a group of class `series` or `reference`: (class, points).
    curves: Vec<(String, Vec<(f64, f64)>)>,
}

impl Scene {
    /// An empty picture of `width` × `height` drawing units on white, shown at `px` CSS pixels
    /// (its `width` and `height` attributes; the `viewBox` is the drawing units). `id_prefix`
    /// starts every id the document defines, so that several documents can be inlined in one
    /// page.
    pub(crate) fn scaled(width: u32, height: u32, px: (u32, u32), id_prefix: &str) -> Self {
        let mut scene = Self {
            width,
            height,
            px,
            id_prefix: id_prefix
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
                .collect(),
            defs: String::new(),
            body: String::with_capacity(256 * 1024),
            clips: 0,
            open_groups: 0,
            classes: Vec::new(),
            texts: Vec::new(),
            regions: Vec::new(),
            region: None,
            curves: Vec::new(),
        };
        scene.rect(
            0.0,
            0.0,
            f64::from(width),
            f64::from(height),
            Some(WHITE),
            None,
        );
        scene
    }

    /// A rectangle, filled and/or outlined.
    pub(crate) fn rect(
        &mut self,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) {
        self.rect_with_opacity(x, y, w, h, fill, 1.0, stroke);
    }

    /// A rectangle whose fill has the opacity `fill_opacity`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rect_with_opacity(
        &mut self,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Option<Rgb>,
        fill_opacity: f64,
        stroke: Option<&Stroke>,
    ) {
        let _ = write!(
            self.body,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" {}",
            num(x),
            num(y),
            num(w.max(0.0)),
            num(h.max(0.0)),
            paint(fill, stroke)
        );
        if fill.is_some() && fill_opacity < 1.0 {
            let _ = write!(self.body, " fill-opacity=\"{}\"", num(fill_opacity));
        }
        self.body.push_str("/>\n");
    }

    /// A straight line.
    pub(crate) fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: &Stroke) {
        let _ = writeln!(
            self.body,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>",
            num(x1),
            num(y1),
            num(x2),
            num(y2),
            stroke.attributes()
        );
    }

    /// An open polyline through `points` (nothing for fewer than two), with round joins and caps.
    pub(crate) fn polyline(&mut self, points: &[(f64, f64)], stroke: &Stroke) {
        if points.len() < 2 {
            return;
        }
        if let Some(class) = self
            .classes
            .iter()
            .rev()
            .find(|c| *c == "series" || *c == "reference")
        {
            self.curves.push((class.clone(), points.to_vec()));
        }
        let _ = writeln!(
            self.body,
            "<polyline points=\"{}\" fill=\"none\" {} stroke-linejoin=\"round\" \
             stroke-linecap=\"round\"/>",
            points_attr(points),
            stroke.attributes()
        );
    }

    /// A closed polygon, filled and/or outlined.
    pub(crate) fn polygon(
        &mut self,
        points: &[(f64, f64)],
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) {
        if points.len() < 3 {
            return;
        }
        let _ = writeln!(
            self.body,
            "<polygon points=\"{}\" {} stroke-linejoin=\"round\"/>",
            points_attr(points),
            paint(fill, stroke)
        );
    }

    /// A filled disc.
    pub(crate) fn circle(&mut self, cx: f64, cy: f64, r: f64, fill: Rgb) {
        let _ = writeln!(
            self.body,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"/>",
            num(cx),
            num(cy),
            num(r),
            fill.css()
        );
    }

    /// `text` with its anchor at x and its baseline at y.
    pub(crate) fn text(&mut self, x: f64, y: f64, text: &str, style: &TextStyle) {
        self.texts.push(TextBox {
            region: self.region,
            ..text_box(x, y, text, style)
        });
        let pieces = pieces(text, style.markup);
        // Renderers disagree on whether the shifts around a hat count towards the anchor, so
        // such a text is anchored here, at its start (its width known to about a pixel).
        let has_hat = pieces.iter().any(|p| matches!(p, Piece::Hat(_)));
        let (start, anchor) = match (style.anchor, has_hat) {
            (Anchor::Start, _) => (x, ""),
            (Anchor::Middle, false) => (x, " text-anchor=\"middle\""),
            (Anchor::End, false) => (x, " text-anchor=\"end\""),
            (Anchor::Middle, true) => (x - text_width(text, style) / 2.0, ""),
            (Anchor::End, true) => (x - text_width(text, style), ""),
        };
        let rotate = if style.rotate != 0.0 {
            format!(
                " transform=\"rotate({} {} {})\"",
                num(style.rotate),
                num(x),
                num(y)
            )
        } else {
            String::new()
        };
        let _ = write!(
            self.body,
            "<text x=\"{}\" y=\"{}\" font-family=\"{FAMILY}\" font-size=\"{}\" fill=\"{}\"{anchor}{rotate}>",
            num(start),
            num(y),
            num(style.size),
            style.color.css()
        );
        // A shift the next piece starts with (after a hat: back to the pen after its letter).
        let mut pending: Option<(f64, f64)> = None;
        for piece in pieces {
            let shift = pending.take().map_or_else(String::new, |(dx, dy)| {
                format!(" dx=\"{}\" dy=\"{}\"", num(dx), num(dy))
            });
            match piece {
                Piece::Text(s) if shift.is_empty() => self.body.push_str(&escape(&s)),
                Piece::Text(s) => {
                    let _ = write!(self.body, "<tspan{shift}>{}</tspan>", escape(&s));
                }
                Piece::Subscript(s) => {
                    let _ = write!(
                        self.body,
                        "<tspan{shift} font-size=\"{}\" baseline-shift=\"{}\">{}</tspan>",
                        num(style.size * SCRIPT_SCALE),
                        num(-SUBSCRIPT_DROP * style.size),
                        escape(&s)
                    );
                }
                Piece::Hat(c) => {
                    let (to_hat, back) = hat_shifts(c, style.size);
                    if shift.is_empty() {
                        self.body.push_str(&escape(&c.to_string()));
                    } else {
                        let _ = write!(
                            self.body,
                            "<tspan{shift}>{}</tspan>",
                            escape(&c.to_string())
                        );
                    }
                    let _ = write!(
                        self.body,
                        "<tspan dx=\"{}\" dy=\"{}\">{HAT}</tspan>",
                        num(to_hat.0),
                        num(to_hat.1)
                    );
                    pending = Some(back);
                }
            }
        }
        self.body.push_str("</text>\n");
    }

    /// Starts a group that later elements join until [`Scene::end_group`]; `class` names it
    /// (for readers of the SVG, e.g. `legend-entry`, `series`).
    pub(crate) fn begin_group(&mut self, class: &str) {
        let _ = writeln!(self.body, "<g class=\"{}\">", escape(class));
        self.open_groups += 1;
        self.classes.push(class.to_owned());
    }

    /// Texts drawn from now on belong to the region `r` (a panel's cell), until
    /// [`Scene::end_region`].
    pub(crate) fn begin_region(&mut self, r: Region) {
        self.regions.push(r);
        self.region = Some(self.regions.len() - 1);
    }

    /// Texts drawn from now on belong to no region (the figure's own: title, legend).
    pub(crate) fn end_region(&mut self) {
        self.region = None;
    }

    /// The size of the picture in drawing units.
    // Read by the layout tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn size(&self) -> (f64, f64) {
        (f64::from(self.width), f64::from(self.height))
    }

    /// The extent of every text drawn so far.
    // Read by the layout tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn text_boxes(&self) -> &[TextBox] {
        &self.texts
    }

    /// The regions declared so far.
    // Read by the layout tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// The run and reference curves drawn so far (class, points in drawing units).
    // Read by the layout tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn curves(&self) -> &[(String, Vec<(f64, f64)>)] {
        &self.curves
    }

    /// Starts a group whose content is clipped to the rectangle.
    pub(crate) fn begin_clip(&mut self, x: f64, y: f64, w: f64, h: f64) {
        self.clips += 1;
        let id = format!("{}clip{}", self.id_prefix, self.clips);
        let _ = writeln!(
            self.defs,
            "<clipPath id=\"{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
            num(x),
            num(y),
            num(w.max(0.0)),
            num(h.max(0.0))
        );
        let _ = writeln!(self.body, "<g clip-path=\"url(#{id})\">");
        self.open_groups += 1;
        self.classes.push(String::new());
    }

    /// Ends the innermost open group.
    pub(crate) fn end_group(&mut self) {
        if self.open_groups > 0 {
            self.body.push_str("</g>\n");
            self.open_groups -= 1;
            self.classes.pop();
        }
    }

    /// The finished document, with `title` and `desc` for readers and assistive tools.
    pub(crate) fn finish(mut self, title: &str, desc: &str) -> String {
        while self.open_groups > 0 {
            self.end_group();
        }
        let (w, h) = (self.width, self.height);
        let (pw, ph) = self.px;
        let mut s = String::with_capacity(self.body.len() + self.defs.len() + 1024);
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{pw}\" \
             height=\"{ph}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FAMILY}\">"
        );
        let _ = writeln!(s, "<title>{}</title>", escape(title));
        let _ = writeln!(s, "<desc>{}</desc>", escape(desc));
        if !self.defs.is_empty() {
            s.push_str("<defs>\n");
            s.push_str(&self.defs);
            s.push_str("</defs>\n");
        }
        s.push_str(&self.body);
        s.push_str("</svg>\n");
        s
    }
}

fn paint(fill: Option<Rgb>, stroke: Option<&Stroke>) -> String {
    let fill = fill.map_or("fill=\"none\"".to_owned(), |c| {
        format!("fill=\"{}\"", c.css())
    });
    match stroke {
        Some(s) => format!("{fill} {}", s.attributes()),
        None => fill,
    }
}

fn points_attr(points: &[(f64, f64)]) -> String {
    let mut out = String::with_capacity(points.len() * 14);
    for (i, &(x, y)) in points.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let _ = write!(out, "{},{}", num(x), num(y));
    }
    out
}

/// A number for an attribute: at most two decimals, no trailing zeros, never `-0`.
pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        return "0".to_owned();
    }
    let r = (v * 100.0).round() / 100.0;
    if r == r.trunc() {
        let i = r as i64;
        format!("{i}")
    } else {
        let s = format!("{r:.2}");
        s.trim_end_matches('0').to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn math_markup_makes_subscripts_and_hats() {
        let text = |s: &str| Piece::Text(s.to_owned());
        let sub = |s: &str| Piece::Subscript(s.to_owned());
        assert_eq!(
            pieces("|z_e| [m]", Markup::Math),
            vec![text("|z"), sub("e"), text("| [m]")]
        );
        assert_eq!(
            pieces("‖Ŵ_u‖", Markup::Math),
            vec![text("‖Ŵ"), sub("u"), text("‖")]
        );
        assert_eq!(
            pieces("|D_u − D\u{302}_u|", Markup::Math),
            vec![
                text("|D"),
                sub("u"),
                text(" − "),
                Piece::Hat('D'),
                sub("u"),
                text("|")
            ]
        );
        assert_eq!(pieces("a_b", Markup::Plain), vec![text("a_b")]);
        assert_eq!(pieces("x_ y", Markup::Math), vec![text("x_ y")]);
    }

    #[test]
    fn a_hat_returns_the_pen_to_after_its_letter() {
        let ((dx, dy), (back_x, back_y)) = super::super::font::hat_shifts('D', 20.0);
        let hat = advance(&HAT.to_string(), 20.0);
        assert!((dx + hat + back_x).abs() < 1e-9 && (dy + back_y).abs() < 1e-9);
        // Left of the pen (over the letter) and raised.
        assert!(dx < 0.0 && dy < 0.0, "{dx} {dy}");
        let mut s = Scene::scaled(10, 10, (10, 10), "t");
        s.text(
            1.0,
            2.0,
            "D\u{302}_u b",
            &TextStyle::new(20.0, Rgb(0, 0, 0)),
        );
        let svg = s.finish("t", "d");
        assert!(
            svg.contains(&format!(
                "D<tspan dx=\"{}\" dy=\"{}\">ˆ</tspan><tspan dx=",
                num(dx),
                num(dy)
            )),
            "{svg}"
        );
        roxmltree::Document::parse(&svg).unwrap();
    }

    #[test]
    fn numbers_and_text_are_written_cleanly() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(1.234), "1.23");
        assert_eq!(num(f64::NAN), "0");
        let mut s = Scene::scaled(10, 10, (10, 10), "t");
        s.text(1.0, 2.0, "a<b & z_e", &TextStyle::new(10.0, Rgb(0, 0, 0)));
        let svg = s.finish("t", "d");
        assert!(
            svg.contains("a&lt;b &amp; z<tspan font-size=\"7\" baseline-shift=\"-2.2\">e</tspan>")
        );
        roxmltree::Document::parse(&svg).unwrap();
    }
}
