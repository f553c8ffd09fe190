//! From an SVG document to its files: the SVG itself, a PNG rendered from that very text by
//! resvg, and a one-page PDF converted from the same parsed tree by svg2pdf.
//!
//! The font database holds the embedded DejaVu Sans and nothing else (no system fonts are
//! looked up), so the PNG and the PDF come out the same on every machine.
//!
//! The PNG has [`PNG_SCALE`] pixels for each CSS pixel of the picture (a 7-in figure, 672 CSS
//! pixels, is 1344 pixels wide), sharp on slides and high-density screens; the SVG and the PDF
//! keep the printed size.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use anyhow::{Context, Result, anyhow};
use resvg::tiny_skia;
use resvg::usvg::{self, fontdb};

use super::font::{DEJAVU_SANS, FAMILY};
use coxswain_studies::output::write_atomic;

/// The resolution the PDF page assumes for the picture's pixels: CSS pixels, 96 per inch, so a
/// 1200 px wide figure is a page 12.5 in (317.5 mm) wide.
const PDF_DPI: f32 = 96.0;

/// PNG pixels per CSS pixel of a picture (per 1/96 in): 2.
pub const PNG_SCALE: u32 = 2;

/// The font database: the embedded font only.
fn font_database() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_data(DEJAVU_SANS.to_vec());
        db.set_sans_serif_family(FAMILY);
        db.set_serif_family(FAMILY);
        db.set_monospace_family(FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Parses `svg` with the embedded font (text becomes outlines of it).
fn parse(svg: &str) -> Result<usvg::Tree> {
    let options = usvg::Options {
        fontdb: font_database(),
        font_family: FAMILY.to_owned(),
        ..usvg::Options::default()
    };
    usvg::Tree::from_str(svg, &options).context("parsing the SVG")
}

fn rasterize_tree(tree: &usvg::Tree) -> Result<tiny_skia::Pixmap> {
    let size = tree.size().to_int_size();
    let (w, h) = (size.width() * PNG_SCALE, size.height() * PNG_SCALE);
    let mut pixmap =
        tiny_skia::Pixmap::new(w, h).ok_or_else(|| anyhow!("cannot allocate a {w}×{h} picture"))?;
    let scale = PNG_SCALE as f32;
    resvg::render(
        tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// A rendered picture: `width × height` pixels, row by row, 4 bytes (R, G, B, A) each,
/// alpha premultiplied.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rgba {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The pixels.
    pub data: Vec<u8>,
}

/// Renders an SVG document as the PNG files of the figures and plots are rendered: resvg with
/// the embedded font only, [`PNG_SCALE`] pixels per CSS pixel of the document's size. (The
/// figures' PNG files hold exactly these pixels.)
pub fn rasterize(svg: &str) -> Result<Rgba> {
    let pixmap = rasterize_tree(&parse(svg)?)?;
    Ok(Rgba {
        width: pixmap.width(),
        height: pixmap.height(),
        data: pixmap.take(),
    })
}

/// Encodes an opaque picture as an 8-bit RGB PNG with a `Title` text chunk.
fn encode_png(pixmap: &tiny_skia::Pixmap, title: &str) -> Result<Vec<u8>> {
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let mut bytes = Vec::with_capacity(rgb.len() / 8);
    let mut encoder = png::Encoder::new(&mut bytes, pixmap.width(), pixmap.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Fast in debug builds (the tests), where the default compression is slow.
    encoder.set_compression(if cfg!(debug_assertions) {
        png::Compression::Fast
    } else {
        png::Compression::Default
    });
    encoder.set_filter(png::FilterType::Paeth);
    encoder.add_itxt_chunk("Title".to_owned(), title.to_owned())?;
    encoder.add_text_chunk("Software".to_owned(), "coxswain".to_owned())?;
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&rgb)?;
    writer.finish()?;
    Ok(bytes)
}

/// The one-page PDF of `tree`, the same bytes in every process
/// ([`super::pdf_order::canonical_resource_order`]).
fn to_pdf(tree: &usvg::Tree) -> Result<Vec<u8>> {
    let mut pdf = svg2pdf::to_pdf(
        tree,
        svg2pdf::ConversionOptions::default(),
        svg2pdf::PageOptions { dpi: PDF_DPI },
    )
    .map_err(|e| anyhow!("converting to PDF: {e}"))?;
    super::pdf_order::canonical_resource_order(&mut pdf);
    Ok(pdf)
}

/// The three files of one picture.
pub(crate) struct Written {
    pub svg: PathBuf,
    pub png: PathBuf,
    pub pdf: PathBuf,
}

/// Writes `svg` as `<base>.svg`, renders it to `<base>.png` and converts it to `<base>.pdf`,
/// each file atomically. `title` goes into the PNG's metadata.
pub(crate) fn write_svg_png_pdf(svg: &str, base: &Path, title: &str) -> Result<Written> {
    let with = |ext: &str| {
        let mut name = base.as_os_str().to_owned();
        name.push(".");
        name.push(ext);
        PathBuf::from(name)
    };
    let written = Written {
        svg: with("svg"),
        png: with("png"),
        pdf: with("pdf"),
    };
    let tree = parse(svg).with_context(|| format!("drawing {}", written.svg.display()))?;
    write_atomic(&written.svg, svg.as_bytes())?;
    let pixmap = rasterize_tree(&tree)?;
    let png = encode_png(&pixmap, title)
        .with_context(|| format!("encoding {}", written.png.display()))?;
    write_atomic(&written.png, &png)?;
    let pdf = to_pdf(&tree).with_context(|| format!("writing {}", written.pdf.display()))?;
    write_atomic(&written.pdf, &pdf)?;
    Ok(written)
}
