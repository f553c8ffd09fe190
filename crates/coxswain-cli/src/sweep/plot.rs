//! The sweep's box plots (one per main metric, one box per variant; SVG and PNG drawn from the
//! same list of shapes) and the self-contained `report.html`.
//!
//! A box spans the 25th–75th percentiles with a line at the median; the whiskers reach the 5th
//! and 95th percentiles; the runs outside them are dots. The value axis is logarithmic when
//! every value is positive and they span more than a factor of 30.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::table::{
    MAIN_METRICS, Manifest, Summary, fmt_num, median_p5_p95, metric_index, metric_info,
    metric_info_at, stats_cells,
};
use crate::output::write_atomic;

use crate::figures::{FAMILY, register_fonts as register_font};
const W: u32 = 760;
const H: u32 = 440;
const PALETTE: [(u8, u8, u8); 6] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (148, 103, 189),
    (255, 127, 14),
    (140, 86, 75),
];

#[derive(Debug, Clone, Copy)]
enum Anchor {
    Middle,
    End,
}

#[derive(Debug, Clone)]
enum Shape {
    Line(f64, f64, f64, f64, (u8, u8, u8), u32),
    Rect(f64, f64, f64, f64, (u8, u8, u8)),
    Dot(f64, f64, (u8, u8, u8)),
    Text(f64, f64, String, u32, Anchor),
}

/// One written plot.
#[derive(Debug, Clone)]
pub struct PlotInfo {
    /// The metric key.
    pub metric: String,
    /// The title shown above the plot.
    pub title: String,
    /// The SVG text (also inlined in the report).
    pub svg: String,
    /// The SVG file.
    pub svg_path: PathBuf,
    /// The PNG file.
    pub png_path: PathBuf,
}

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * span {
        out.push(if t.abs() < 1e-12 * span { 0.0 } else { t });
        t += step;
    }
    out
}

fn box_plot(metric: &str, s: &Summary) -> Option<(String, Vec<Shape>)> {
    let k = metric_index(metric);
    let (_, unit, label) = metric_info_at(k);
    let all: Vec<f64> = s
        .variants
        .iter()
        .flat_map(|v| v.values[k].iter().copied())
        .collect();
    if all.is_empty() {
        return None;
    }
    let (mut lo, mut hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let log = lo > 0.0 && hi / lo > 30.0;
    let title = format!("{label} ({unit}){}", if log { ", log scale" } else { "" });
    let (fy, ticks): (Box<dyn Fn(f64) -> f64>, Vec<f64>) = if log {
        let (a, b) = (lo.log10().floor(), hi.log10().ceil());
        lo = 10f64.powf(a);
        hi = 10f64.powf(b);
        let decades = (b - a) as i32;
        let mut t = Vec::new();
        for e in a as i32..=b as i32 {
            for m in if decades <= 2 {
                &[1.0, 2.0, 5.0][..]
            } else {
                &[1.0][..]
            } {
                let v = m * 10f64.powi(e);
                if v <= hi * 1.0001 {
                    t.push(v);
                }
            }
        }
        (Box::new(|x: f64| x.log10()), t)
    } else {
        if hi - lo < 1e-12 * hi.abs().max(1.0) {
            lo -= 0.5 * lo.abs().max(1e-9);
            hi += 0.5 * hi.abs().max(1e-9);
        }
        let pad = 0.05 * (hi - lo);
        lo -= pad;
        hi += pad;
        (Box::new(|x: f64| x), nice_ticks(lo, hi))
    };
    let (left, right, top, bottom) = (100.0, 20.0, 44.0, 56.0);
    let (pw, ph) = (W as f64 - left - right, H as f64 - top - bottom);
    let (flo, fhi) = (fy(lo), fy(hi));
    let y = |v: f64| top + ph * (1.0 - (fy(v) - flo) / (fhi - flo));
    let grid = (225, 225, 225);
    let ink = (40, 40, 40);
    let mut shapes = vec![Shape::Text(
        W as f64 / 2.0,
        22.0,
        title.clone(),
        17,
        Anchor::Middle,
    )];
    for &t in &ticks {
        let yy = y(t);
        shapes.push(Shape::Line(left, yy, left + pw, yy, grid, 1));
        let label = if t != 0.0 && !(1e-3..1e5).contains(&t.abs()) {
            format!("{t:e}")
        } else if log {
            format!("{t}")
        } else {
            let step = ticks.get(1).map_or(1.0, |t1| t1 - ticks[0]);
            let digits = (-step.log10().floor()).max(0.0) as usize;
            format!("{t:.digits$}")
        };
        shapes.push(Shape::Text(left - 8.0, yy, label, 13, Anchor::End));
    }
    shapes.push(Shape::Line(left, top, left, top + ph, ink, 1));
    shapes.push(Shape::Line(left, top + ph, left + pw, top + ph, ink, 1));
    let n = s.variants.len() as f64;
    let slot = pw / n;
    for (i, v) in s.variants.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        let cx = left + slot * (i as f64 + 0.5);
        let hw = (slot * 0.3).min(60.0);
        let caption = format!(
            "{} (n = {}, failed {})",
            v.name,
            v.values[k].len(),
            v.failed
        );
        shapes.push(Shape::Text(
            cx,
            top + ph + 18.0,
            v.name.clone(),
            14,
            Anchor::Middle,
        ));
        shapes.push(Shape::Text(
            cx,
            top + ph + 36.0,
            caption[v.name.len() + 1..].to_string(),
            12,
            Anchor::Middle,
        ));
        let Some(st) = v.stats[k] else { continue };
        shapes.push(Shape::Line(cx, y(st.p5), cx, y(st.q1), ink, 1));
        shapes.push(Shape::Line(cx, y(st.q3), cx, y(st.p95), ink, 1));
        for p in [st.p5, st.p95] {
            shapes.push(Shape::Line(
                cx - hw / 2.0,
                y(p),
                cx + hw / 2.0,
                y(p),
                ink,
                1,
            ));
        }
        shapes.push(Shape::Rect(cx - hw, y(st.q3), cx + hw, y(st.q1), c));
        shapes.push(Shape::Line(
            cx - hw,
            y(st.median),
            cx + hw,
            y(st.median),
            ink,
            3,
        ));
        for &x in &v.values[k] {
            if x < st.p5 || x > st.p95 {
                shapes.push(Shape::Dot(cx, y(x), c));
            }
        }
    }
    Some((title, shapes))
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn svg(shapes: &[Shape]) -> String {
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" viewBox=\"0 0 {W} {H}\" font-family=\"DejaVu Sans, sans-serif\">\n<rect width=\"{W}\" height=\"{H}\" fill=\"white\"/>\n"
    );
    let rgb = |(r, g, b): (u8, u8, u8)| format!("rgb({r},{g},{b})");
    for s in shapes {
        let _ = match s {
            Shape::Line(x1, y1, x2, y2, c, w) => writeln!(
                o,
                "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"{}\" stroke-width=\"{w}\"/>",
                rgb(*c)
            ),
            Shape::Rect(x1, y1, x2, y2, c) => writeln!(
                o,
                "<rect x=\"{x1:.2}\" y=\"{y1:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\" fill-opacity=\"0.45\" stroke=\"{}\"/>",
                x2 - x1,
                (y2 - y1).max(0.5),
                rgb(*c),
                rgb(*c)
            ),
            Shape::Dot(x, y, c) => writeln!(
                o,
                "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"2.5\" fill=\"{}\"/>",
                rgb(*c)
            ),
            Shape::Text(x, y, t, size, a) => writeln!(
                o,
                "<text x=\"{x:.2}\" y=\"{y:.2}\" font-size=\"{size}\" text-anchor=\"{}\" dominant-baseline=\"central\" fill=\"rgb(40,40,40)\">{}</text>",
                match a {
                    Anchor::Middle => "middle",
                    Anchor::End => "end",
                },
                esc(t)
            ),
        };
    }
    o.push_str("</svg>\n");
    o
}

fn png(shapes: &[Shape], title: &str, path: &Path) -> Result<()> {
    register_font()?;
    let mut buf = vec![255u8; (W * H * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (W, H)).into_drawing_area();
        let c = |(r, g, b): (u8, u8, u8)| RGBColor(r, g, b);
        let p = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
        let e = |e: DrawingAreaErrorKind<_>| anyhow!("drawing {}: {e:?}", path.display());
        for s in shapes {
            match s {
                Shape::Line(x1, y1, x2, y2, col, w) => root
                    .draw(&PathElement::new(
                        vec![p(*x1, *y1), p(*x2, *y2)],
                        c(*col).stroke_width(*w),
                    ))
                    .map_err(e)?,
                Shape::Rect(x1, y1, x2, y2, col) => {
                    root.draw(&Rectangle::new(
                        [p(*x1, *y1), p(*x2, *y2)],
                        c(*col).mix(0.45).filled(),
                    ))
                    .map_err(e)?;
                    root.draw(&Rectangle::new(
                        [p(*x1, *y1), p(*x2, *y2)],
                        c(*col).stroke_width(1),
                    ))
                    .map_err(e)?
                }
                Shape::Dot(x, y, col) => root
                    .draw(&Circle::new(p(*x, *y), 2, c(*col).filled()))
                    .map_err(e)?,
                Shape::Text(x, y, t, size, a) => {
                    let h = match a {
                        Anchor::Middle => HPos::Center,
                        Anchor::End => HPos::Right,
                    };
                    let style = (FAMILY, *size as f64)
                        .into_font()
                        .color(&RGBColor(40, 40, 40))
                        .pos(Pos::new(h, VPos::Center));
                    root.draw(&Text::new(t.clone(), p(*x, *y), style))
                        .map_err(e)?
                }
            }
        }
        root.present().map_err(e)?;
    }
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, W, H);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        enc.add_text_chunk(
            "Title".to_owned(),
            title.chars().filter(char::is_ascii).collect(),
        )?;
        let mut w = enc.write_header()?;
        w.write_image_data(&buf)?;
        w.finish()?;
    }
    write_atomic(path, &bytes)
}

/// Draws the box plot of every main metric that has values into `dir` (created if missing) as
/// `<metric>.svg` and `<metric>.png`.
pub fn render_all(dir: &Path, s: &Summary) -> Result<Vec<PlotInfo>> {
    std::fs::create_dir_all(dir).map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
    let mut out = Vec::new();
    for metric in MAIN_METRICS {
        let Some((title, shapes)) = box_plot(metric, s) else {
            continue;
        };
        let text = svg(&shapes);
        let svg_path = dir.join(format!("{metric}.svg"));
        let png_path = dir.join(format!("{metric}.png"));
        write_atomic(&svg_path, text.as_bytes())?;
        png(&shapes, &title, &png_path)?;
        out.push(PlotInfo {
            metric: metric.into(),
            title,
            svg: text,
            svg_path,
            png_path,
        });
    }
    Ok(out)
}

/// The self-contained report: the summary tables and the plots inlined as SVG.
pub fn report_html(m: &Manifest, s: &Summary, plots: &[PlotInfo]) -> String {
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Sweep {name}</title>\n<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}}table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #ccc;padding:3px 7px;text-align:right}}th{{background:#f3f3f3}}td:first-child{{text-align:left}}</style></head><body>\n<h1>Sweep <code>{name}</code></h1>\n<p>{runs} runs × {nv} variants, seed {seed}, varied: {vary}. Sweep hash <code>{hash}</code>; coxswain {ver}.</p>\n",
        name = esc(&m.sweep),
        runs = m.runs,
        nv = m.variants.len(),
        seed = m.seed,
        vary = esc(&if m.vary.is_empty() {
            "nothing".into()
        } else {
            m.vary.join(", ")
        }),
        hash = m.hash,
        ver = env!("CARGO_PKG_VERSION"),
    );
    o.push_str(
        "<h2>Main metrics: median [p5, p95]</h2>\n<table><tr><th>variant</th><th>failed</th>",
    );
    for key in MAIN_METRICS {
        let (_, unit, label) = metric_info_at(metric_index(key));
        let _ = write!(
            o,
            "<th>{} ({})<br><code>{key}</code></th>",
            esc(label),
            esc(unit)
        );
    }
    o.push_str("</tr>\n");
    for v in &s.variants {
        let _ = write!(
            o,
            "<tr><td>{}</td><td>{} / {}</td>",
            esc(&v.name),
            v.failed,
            v.runs
        );
        for key in MAIN_METRICS {
            let cell = median_p5_p95(v.stats[metric_index(key)].as_ref());
            let _ = write!(o, "<td>{cell}</td>");
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</table>\n");
    if !s.pairs.is_empty() {
        o.push_str("<h2>Paired comparisons</h2>\n<p>On the same draws: the fraction of runs (both completed) where A's metric is lower than B's, and the median ratio A/B.</p>\n<table><tr><th>A vs B</th>");
        for key in MAIN_METRICS {
            let _ = write!(o, "<th><code>{key}</code><br>A wins / ratio</th>");
        }
        o.push_str("</tr>\n");
        for (a, b, stats) in &s.pairs {
            let _ = write!(
                o,
                "<tr><td>{} vs {}</td>",
                esc(&m.variants[*a]),
                esc(&m.variants[*b])
            );
            for key in MAIN_METRICS {
                let p = stats[metric_index(key)];
                let _ = write!(
                    o,
                    "<td>{} / {}</td>",
                    p.win_rate_a
                        .map_or("–".into(), |x| format!("{:.1} %", 100.0 * x)),
                    fmt_num(p.median_ratio)
                );
            }
            o.push_str("</tr>\n");
        }
        o.push_str("</table>\n");
    }
    o.push_str("<h2>Distributions</h2>\n<p>Boxes: 25th–75th percentiles, thick line: median, whiskers: 5th and 95th percentiles, dots: runs outside them. Completed runs only.</p>\n");
    for p in plots {
        let _ = writeln!(
            o,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            p.svg,
            esc(&p.title)
        );
    }
    o.push_str("<h2>Every metric</h2>\n<table><tr><th>variant</th><th>metric</th><th>n</th><th>mean</th><th>std</th><th>median</th><th>p5</th><th>p95</th></tr>\n");
    for v in &s.variants {
        for ((key, unit, _), st) in metric_info().zip(&v.stats) {
            let cells: String = stats_cells(st.as_ref())
                .iter()
                .map(|c| format!("<td>{c}</td>"))
                .collect();
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td><code>{key}</code> ({})</td>{cells}</tr>",
                esc(&v.name),
                esc(unit)
            );
        }
    }
    o.push_str("</table>\n</body></html>\n");
    o
}
