//! The envelope's figure: failure probability against the key, one colour per variant: each
//! level's rate with its exact 95 % interval, the fitted curve with its pointwise bootstrap
//! band (dashed), p* as a dashed line, and on it each critical value's 95 % interval as a bar.
//! Drawn as the sweep's plots are: one SVG scene, rendered to PNG and converted to PDF.

use std::path::Path;

use anyhow::Result;

use crate::figures::FigureWidth;
use crate::figures::axes::Axis;
use crate::figures::data::PALETTE;
use crate::figures::fit::{fit, shorten, thin_ticks, title_line};
use crate::figures::font::cap_height;
use crate::figures::render::write_svg_png_pdf;
use crate::figures::scene::{
    Anchor, Markup, Rgb, Scene, Stroke, TextStyle, UNITS_PER_PX, text_width,
};
use coxswain_studies::envelope::Envelope;
use coxswain_studies::envelope::analysis::Analysis;
use coxswain_studies::envelope::outputs::percent;
use coxswain_studies::output::format_significant as sig;
use coxswain_studies::scenario::registry;

const INK: Rgb = Rgb::hex(0x282828);
const GRID: Rgb = Rgb::hex(0xE1E1E1);
const TITLE_FONT: f64 = 22.0;
const AXIS_FONT: f64 = 17.0;
const TICK_FONT: f64 = 15.0;
const LEGEND_FONT: f64 = 15.0;
/// The plot's height without its legend (drawing units).
const H: f64 = 460.0;
const LEGEND_ROW: f64 = 24.0;

/// The unit of a key of the scenario registry (by its `[vary]` name or dotted key), `""` for
/// a key without one (a controller's or a path's, or a factor).
fn key_unit(name: &str) -> &'static str {
    let unit = registry::all()
        .find(|(section, k)| {
            registry::dotted(section, k) == name || k.vary.is_some_and(|(n, _)| n == name)
        })
        .map_or("", |(_, k)| k.param.unit);
    if unit == "1" { "" } else { unit }
}

/// The figure's title, caption and scene, `width` wide.
pub(crate) fn envelope_scene(
    env: &Envelope,
    a: &Analysis,
    width: FigureWidth,
) -> (String, String, Scene) {
    let key = env.key.name();
    let title = format!("Failure probability against {key}");
    let caption = format!(
        "{} draws of every other varied key at each of {} levels of {key}, the same draws at every level. Dots: each level's failure rate with its exact (Clopper–Pearson) 95 % interval; solid line: the logistic fit; dashed lines: its pointwise 95 % bootstrap band; dashed grey line: p* = {} %; bar on it: each critical value's 95 % interval.",
        env.draws,
        env.levels.len(),
        percent(env.p_star)
    );
    let (lo, hi) = (env.levels[0], env.levels[env.levels.len() - 1]);
    let top_rate = a
        .variants
        .iter()
        .flat_map(|v| v.levels.iter().map(|l| l.ci.1))
        .fold(2.0 * env.p_star, f64::max)
        .min(1.0);
    let y_axis = Axis::padded(0.0, 100.0 * top_rate, "failure probability [%]");
    let y_axis = Axis::linear(0.0, y_axis.hi, 5.0, "failure probability [%]");
    let unit = key_unit(key);
    let x_label = if unit.is_empty() {
        key.to_owned()
    } else {
        format!("{key} [{unit}]")
    };
    let x_axis = Axis::padded(lo, hi, &x_label);

    let w = (f64::from(width.px()) * UNITS_PER_PX).round();
    let rows = a.variants.len() as f64;
    let h_px = ((H + rows * LEGEND_ROW) / UNITS_PER_PX / 2.0).round() as u32 * 2;
    let h = (f64::from(h_px) * UNITS_PER_PX).round();
    let tick = TextStyle::new(TICK_FONT, INK).markup(Markup::Plain);
    let widest = y_axis
        .ticks
        .iter()
        .map(|&t| text_width(&y_axis.format(t), &tick))
        .fold(0.0, f64::max);
    let (left, right, top) = ((widest + 44.0).max(80.0), 24.0, 48.0);
    let ph = H - top - 84.0;
    let pw = w - left - right;
    let x_axis = thin_ticks(&x_axis, pw, |s| text_width(s, &tick), 12.0);
    let xf = |v: f64| left + pw * x_axis.fraction(v);
    let yf = |p: f64| top + ph * (1.0 - y_axis.fraction(100.0 * p));
    let crisp = |v: f64| v.floor() + 0.5;
    let mut scene = Scene::scaled(w as u32, h as u32, (width.px(), h_px), "envelope-");

    let heading = TextStyle::new(TITLE_FONT, INK)
        .anchor(Anchor::Middle)
        .markup(Markup::Plain);
    title_line(&mut scene, &title, &heading, w);

    let grid = Stroke::solid(GRID, 1.0);
    let ink = Stroke::solid(INK, 1.0);
    for &t in &y_axis.ticks {
        let y = crisp(yf(t / 100.0));
        scene.line(left, y, left + pw, y, &grid);
        scene.line(left - 5.0, y, left, y, &ink);
        scene.text(
            left - 8.0,
            y + cap_height(TICK_FONT) / 2.0,
            &y_axis.format(t),
            &tick.anchor(Anchor::End),
        );
    }
    for &t in &x_axis.ticks {
        let x = crisp(xf(t));
        scene.line(x, top, x, top + ph, &grid);
        scene.line(x, top + ph, x, top + ph + 5.0, &ink);
        scene.text(
            x,
            top + ph + 8.0 + cap_height(TICK_FONT),
            &x_axis.format(t),
            &tick.anchor(Anchor::Middle),
        );
    }
    let axis_style = TextStyle::new(AXIS_FONT, INK)
        .anchor(Anchor::Middle)
        .markup(Markup::Plain);
    let y_title = fit(&y_axis.title(), &axis_style, ph, 1, 0.6);
    scene.text(
        6.0 + 0.76 * y_title.style.size,
        top + ph / 2.0,
        &y_title.lines[0],
        &y_title.style.rotate(-90.0),
    );
    let x_title = fit(&x_axis.title(), &axis_style, pw, 1, 0.6);
    scene.text(
        left + pw / 2.0,
        top + ph + 34.0 + cap_height(AXIS_FONT),
        &x_title.lines[0],
        &x_title.style,
    );
    scene.line(crisp(left), top, crisp(left), top + ph, &ink);
    scene.line(left, crisp(top + ph), left + pw, crisp(top + ph), &ink);

    scene.begin_clip(left, top, pw, ph);
    let p_line = yf(env.p_star);
    scene.line(
        left,
        p_line,
        left + pw,
        p_line,
        &Stroke::dashed(Rgb::hex(0x888888), 1.5, &[6.0, 4.0]),
    );
    let n = a.variants.len() as f64;
    for (i, v) in a.variants.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        scene.begin_group("series");
        if !v.band.is_empty() {
            let curve: Vec<(f64, f64)> = v.band.iter().map(|b| (xf(b.0), yf(b.1))).collect();
            let band_lo: Vec<(f64, f64)> = v.band.iter().map(|b| (xf(b.0), yf(b.2))).collect();
            let band_hi: Vec<(f64, f64)> = v.band.iter().map(|b| (xf(b.0), yf(b.3))).collect();
            let dashed = Stroke::dashed(c, 1.0, &[4.0, 3.0]);
            scene.polyline(&band_lo, &dashed);
            scene.polyline(&band_hi, &dashed);
            scene.polyline(&curve, &Stroke::solid(c, 2.0));
        }
        scene.end_group();
        // The levels' dots side by side, so that the variants' error bars do not hide each
        // other.
        let dx = (i as f64 - (n - 1.0) / 2.0) * 4.0;
        for l in &v.levels {
            let x = xf(l.value) + dx;
            scene.line(x, yf(l.ci.0), x, yf(l.ci.1), &Stroke::solid(c, 1.0));
            scene.circle(x, yf(l.failures as f64 / l.runs as f64), 3.0, c);
        }
        if let Some(iv) = v.interval {
            let y = p_line + (i as f64 - (n - 1.0) / 2.0) * 5.0;
            scene.line(xf(iv.lo), y, xf(iv.hi), y, &Stroke::solid(c, 3.0));
        }
    }
    scene.end_group();
    let label = format!("p* = {} %", percent(env.p_star));
    let small = TextStyle::new(TICK_FONT, INK).markup(Markup::Plain);
    scene.text(
        left + pw - 4.0,
        (p_line - 6.0).max(top + cap_height(TICK_FONT) + 2.0),
        &label,
        &small.anchor(Anchor::End),
    );

    // The legend: one row per variant, its critical value and interval.
    let legend = TextStyle::new(LEGEND_FONT, INK).markup(Markup::Plain);
    for (i, v) in a.variants.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        let y = H - 4.0 + i as f64 * LEGEND_ROW;
        scene.begin_group("legend-entry");
        scene.line(12.0, y - 5.0, 36.0, y - 5.0, &Stroke::solid(c, 3.0));
        let text = match (v.critical, v.interval) {
            (Some(x), Some(iv)) => format!(
                "{}: {} ({}–{})",
                v.name,
                sig(Some(x)),
                sig(Some(iv.lo)),
                sig(Some(iv.hi))
            ),
            (Some(x), None) => format!("{}: {}", v.name, sig(Some(x))),
            (None, _) => format!("{}: no crossing in the range", v.name),
        };
        scene.text(44.0, y, &shorten(&text, &legend, w - 56.0), &legend);
        scene.end_group();
    }
    (title, caption, scene)
}

/// Draws the figure into `dir` as `envelope.svg`, `.png` and `.pdf` (`width` wide; `None`:
/// 7 in). Returns the SVG and its caption.
pub fn render(
    dir: &Path,
    env: &Envelope,
    a: &Analysis,
    width: Option<FigureWidth>,
) -> Result<(String, String)> {
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
    let width = width.unwrap_or(FigureWidth::DOUBLE_COLUMN);
    let (title, caption, scene) = envelope_scene(env, a, width);
    let svg = scene.finish(&title, &caption);
    write_svg_png_pdf(&svg, &dir.join("envelope"), &title)?;
    Ok((svg, caption))
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain_studies::envelope::analysis::analyse;

    /// An envelope of three variants with long names over a 2-variant-per-key sweep file in
    /// `dir`, and failures from a logistic latent model (draw `d` fails below its own
    /// critical value, spread over the range).
    fn study(dir: &Path) -> (Envelope, Analysis) {
        let case1 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
        std::fs::write(
            dir.join("sweep.toml"),
            format!(
                "base = {:?}\nruns = 1\n[base_overrides]\nactuator = {{ tau_r_max = 9.4e6 }}\n\
                 [vary]\nactuator.tau_r_max = {{ uniform = [3.0e6, 9.4e6] }}\n[variants]\n\
                 ft-ordcl-aw-ekf-with-a-long-name = {{ scheme = \"ft-ordcl\" }}\n\
                 pid-aw-ekf = {{ scheme = \"pid\" }}\nmpc-ekf = {{ scheme = \"pid\" }}\n",
                case1.canonicalize().unwrap().display().to_string()
            ),
        )
        .unwrap();
        let env = Envelope::from_str(
            "sweep = \"sweep.toml\"\nkey = \"actuator.tau_r_max\"\ndraws = 40\nlevels = 8\nbootstrap = 100\n",
            "e.toml",
            "e",
            dir,
        )
        .unwrap();
        // Draw d's critical value: spread over 3.2–5.0 MN·m, shifted per variant.
        let fails: Vec<Vec<Vec<bool>>> = (0..3)
            .map(|v| {
                env.levels
                    .iter()
                    .map(|&x| {
                        (0..40)
                            .map(|d| x < 3.2e6 + 0.045e6 * d as f64 + 0.3e6 * v as f64)
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let a = analyse(&env, &fails);
        (env, a)
    }

    #[test]
    fn the_envelope_figure_lays_out_at_every_paper_width() {
        let dir = tempfile::tempdir().unwrap();
        let (env, a) = study(dir.path());
        assert!(a.variants.iter().all(|v| v.critical.is_some()), "{a:?}");
        for width in crate::figures::layout_tests::widths() {
            let width = width.unwrap_or(FigureWidth::DOUBLE_COLUMN);
            let (_, _, scene) = envelope_scene(&env, &a, width);
            crate::figures::layout_tests::check_scene(&scene, &format!("envelope at {width}"));
        }
        // The key's unit scales its axis: MN·m.
        let (_, _, scene) = envelope_scene(&env, &a, FigureWidth::DOUBLE_COLUMN);
        assert!(
            scene
                .text_boxes()
                .iter()
                .any(|b| b.text == "actuator.tau_r_max [MN·m]"),
            "{:?}",
            scene
                .text_boxes()
                .iter()
                .map(|b| &b.text)
                .collect::<Vec<_>>()
        );
    }
}
