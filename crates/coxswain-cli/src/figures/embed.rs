//! A figure embedded in a report page: its PNG inlined as a data URI, its caption, and links to
//! its SVG, PNG and PDF files relative to the page.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result, bail};
use base64::Engine as _;

use super::{FigureInfo, PNG_SCALE};
use crate::html::escape;

/// Appends `fig` as a `<figure>` with its PNG inlined and links to its files relative to
/// `base`, the page's folder.
pub(crate) fn render_figure(h: &mut String, fig: &FigureInfo, base: &Path) -> Result<()> {
    let png = std::fs::read(&fig.png_path)
        .with_context(|| format!("reading the figure {}", fig.png_path.display()))?;
    let Some((w, hgt)) = png_dimensions(&png) else {
        bail!("{} is not a PNG file", fig.png_path.display());
    };
    let data = base64::engine::general_purpose::STANDARD.encode(&png);
    let title = escape(&fig.title);
    // The figure fills the column, up to one image pixel per CSS pixel (its print size is
    // half that: the PNG has two pixels per CSS pixel); the width and height attributes, its
    // print size, give the page its shape before it loads.
    let (print_w, print_h) = (w / PNG_SCALE, hgt / PNG_SCALE);
    let _ = write!(
        h,
        "<figure id=\"{}\" class=\"figure\">\n<img src=\"data:image/png;base64,{data}\" \
         width=\"{print_w}\" height=\"{print_h}\" style=\"max-width:calc({w}px + 2px)\" \
         alt=\"Figure {}: {title}\">\n<figcaption>\
         <span class=\"fignum\">Figure {}.</span> <strong>{title}.</strong> {}",
        escape(&fig.stem),
        fig.number,
        fig.number,
        escape(&fig.caption)
    );
    let links: Vec<String> = [
        (&fig.svg_path, "SVG"),
        (&fig.png_path, "PNG"),
        (&fig.pdf_path, "PDF"),
    ]
    .into_iter()
    .filter_map(|(p, name)| {
        relative_link(p, base).map(|href| format!("<a href=\"{}\">{name}</a>", escape(&href)))
    })
    .collect();
    if !links.is_empty() {
        let _ = write!(h, " <span class=\"files\">[{}]</span>", links.join(" · "));
    }
    h.push_str("</figcaption>\n</figure>\n");
    Ok(())
}

/// A relative URL from the report's folder to `file`, if the file lies under it.
fn relative_link(file: &Path, base: &Path) -> Option<String> {
    let rel = if base.as_os_str().is_empty() {
        file
    } else {
        file.strip_prefix(base).ok()?
    };
    if rel.is_absolute() {
        return None;
    }
    let parts: Option<Vec<String>> = rel
        .components()
        .map(|c| match c {
            std::path::Component::Normal(s) => s.to_str().map(percent_encode),
            _ => None,
        })
        .collect();
    let parts = parts?;
    (!parts.is_empty()).then(|| parts.join("/"))
}

fn percent_encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

/// Width and height from a PNG's IHDR chunk.
fn png_dimensions(bytes: &[u8]) -> Option<(u32, u32)> {
    const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
    if bytes.len() < 24 || bytes[..8] != SIGNATURE || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let w = u32::from_be_bytes(bytes[16..20].try_into().ok()?);
    let h = u32::from_be_bytes(bytes[20..24].try_into().ok()?);
    Some((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One palette: the report's column colours for FT-ORDCL and FT-NN are the figures' first
    /// two run colours (`figures::data::PALETTE`), in which their curves are drawn.
    #[test]
    fn the_report_colours_are_the_figures_palette() {
        use crate::figures::data::PALETTE;
        for (var, colour) in [("--ordcl", PALETTE[0]), ("--nn", PALETTE[1])] {
            let defined = format!("{var}: {};", colour.css());
            assert!(
                crate::html::RUNS_CSS.contains(&defined),
                "the report's CSS lacks {defined}"
            );
        }
    }

    #[test]
    fn links_are_relative_to_the_report() {
        let base = Path::new("/out");
        assert_eq!(
            relative_link(Path::new("/out/figures/fig01-case1-paths.svg"), base).as_deref(),
            Some("figures/fig01-case1-paths.svg")
        );
        assert_eq!(relative_link(Path::new("/elsewhere/a.svg"), base), None);
        assert_eq!(
            relative_link(Path::new("figures/a b.svg"), Path::new("")).as_deref(),
            Some("figures/a%20b.svg")
        );
    }
}
