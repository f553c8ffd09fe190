//! The Lyapunov figure of one case: `V(t)` (43) of each scheme's run on a logarithmic axis,
//! with its tracking part, and Theorem 1's residual level `b / (a s)` and settling time `T`
//! (70) where the certificate's premises hold. Drawn as the tuner's figure is (one SVG scene,
//! rendered to PNG and converted to PDF with the embedded font).

use std::path::Path;

use anyhow::Result;

use crate::figures::axes::{Axis, superscript};
use crate::figures::data::PALETTE;
use crate::figures::fit::fit;
use crate::figures::font::cap_height;
use crate::figures::render::write_svg_png_pdf;
use crate::figures::scene::{
    Anchor, Markup, Rgb, Scene, Stroke, TextStyle, UNITS_PER_PX, text_width,
};
use crate::figures::{FigureInfo, FigureWidth};
use coxswain_studies::theory::certificate::CertificateRun;

const INK: Rgb = Rgb::hex(0x282828);
const GRID: Rgb = Rgb::hex(0xE1E1E1);
const H: f64 = 520.0;

/// The file stem of case `case`'s Lyapunov figure, numbered after reproduce's fourteen.
pub fn stem(case: u32) -> String {
    format!("fig{}-case{case}-lyapunov", 14 + case)
}

/// Draws case `case`'s figure of `runs` (label, certificate run) into `dir`, `width` wide.
pub fn lyapunov_figure(
    case: u32,
    runs: &[(&str, &CertificateRun)],
    dir: &Path,
    width: Option<FigureWidth>,
) -> Result<FigureInfo> {
    let (title, caption, scene) = lyapunov_scene(case, runs, width);
    let svg = scene.finish(&title, &caption);
    let stem = stem(case);
    let written = write_svg_png_pdf(&svg, &dir.join(&stem), &title)?;
    Ok(FigureInfo {
        number: 14 + case,
        stem,
        title,
        caption,
        svg_path: written.svg,
        png_path: written.png,
        pdf_path: written.pdf,
    })
}

fn lyapunov_scene(
    case: u32,
    runs: &[(&str, &CertificateRun)],
    width: Option<FigureWidth>,
) -> (String, String, Scene) {
    let width = width.unwrap_or(FigureWidth::DOUBLE_COLUMN);
    let positive = |v: &&f64| **v > 0.0 && v.is_finite();
    let values = runs
        .iter()
        .flat_map(|(_, r)| r.v.iter().chain(&r.v_tracking))
        .chain(
            runs.iter()
                .filter_map(|(_, r)| r.certificate.bound.as_ref().map(|b| &b.residual)),
        )
        .filter(positive);
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo.log10().floor() as i32, hi.log10().ceil() as i32)
    } else {
        (0, 1)
    };
    let yaxis = Axis::log(lo, hi.max(lo + 1), "V");
    let horizon = runs
        .iter()
        .filter_map(|(_, r)| r.t.last().copied())
        .fold(1.0, f64::max);
    let xaxis = Axis::padded(0.0, horizon, "t (s)");
    let title = format!(
        "Fig. {}: Case {case}, the Lyapunov function V(t) of Theorem 1",
        14 + case
    );
    let premise = runs
        .iter()
        .map(|(label, r)| match &r.certificate.bound {
            Some(b) => format!(
                "{label}: the premises hold, V ≤ b/(as) = {:.3e}{}",
                b.residual,
                b.settling_time
                    .map_or(String::new(), |t| format!(" within T = {t:.4} s"))
            ),
            None => format!(
                "{label}: a premise fails (a = {:.3e} ≤ 0), so (70) bounds nothing",
                r.certificate.a
            ),
        })
        .collect::<Vec<_>>()
        .join("; ");
    let caption = format!(
        "V (43) along each run, with the weights at the run's end standing for the ideal \
         weights W* (solid), and its tracking part ½(z_e² + θ_e² + m11 u_e² + m33 r_e²) \
         (dashed); logarithmic axis. Where Theorem 1's premises hold, a dotted line marks the \
         residual level b/(as) and a vertical line the settling-time bound T (70). {premise}."
    );
    let px = (width.px(), 2 * (H / UNITS_PER_PX / 2.0).round() as u32);
    let (w, h) = (
        (f64::from(px.0) * UNITS_PER_PX).round(),
        (f64::from(px.1) * UNITS_PER_PX).round(),
    );
    let (left, right, top, bottom) = (96.0, 24.0, 48.0, 96.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let x = |t: f64| left + pw * xaxis.fraction(t);
    let y = |v: f64| top + ph * (1.0 - yaxis.fraction(v.max(f64::MIN_POSITIVE).log10()));
    let crisp = |v: f64| v.floor() + 0.5;
    let mut scene = Scene::scaled(w as u32, h as u32, px, &format!("lyapunov{case}-"));
    let heading = fit(
        &title,
        &TextStyle::new(22.0, INK).anchor(Anchor::Middle),
        w - 24.0,
        1,
        0.6,
    );
    scene.text(
        w / 2.0,
        14.0 + cap_height(22.0),
        &heading.lines[0],
        &heading.style,
    );
    let tick = TextStyle::new(15.0, INK).markup(Markup::Plain);
    let (grid, ink) = (Stroke::solid(GRID, 1.0), Stroke::solid(INK, 1.0));
    for &t in &yaxis.ticks {
        let yy = crisp(top + ph * (1.0 - yaxis.fraction(t)));
        scene.line(left, yy, left + pw, yy, &grid);
        let label = format!("10{}", superscript(&(t as i32).to_string()));
        scene.text(
            left - 8.0,
            yy + cap_height(15.0) / 2.0,
            &label,
            &tick.anchor(Anchor::End),
        );
    }
    // Every tick is marked; on a narrow figure only every `every`-th is labelled, so that no
    // two labels touch.
    let widest = xaxis
        .ticks
        .iter()
        .map(|&t| text_width(&xaxis.format(t), &tick))
        .fold(0.0, f64::max);
    let spacing = pw / xaxis.ticks.len().max(1) as f64;
    let every = ((widest + 10.0) / spacing).ceil().max(1.0) as usize;
    for (i, &t) in xaxis.ticks.iter().enumerate() {
        let xx = crisp(x(t));
        scene.line(xx, top + ph, xx, top + ph + 5.0, &ink);
        if i % every == 0 {
            scene.text(
                xx,
                top + ph + 22.0,
                &xaxis.format(t),
                &tick.anchor(Anchor::Middle),
            );
        }
    }
    let ytitle = TextStyle::new(17.0, INK)
        .anchor(Anchor::Middle)
        .rotate(-90.0)
        .markup(Markup::Plain);
    scene.text(6.0 + 0.76 * 17.0, top + ph / 2.0, "V, log scale", &ytitle);
    scene.text(
        left + pw / 2.0,
        top + ph + 46.0,
        &xaxis.title(),
        &TextStyle::new(17.0, INK).anchor(Anchor::Middle),
    );
    // The legend, one entry per run, under the axis title.
    let legend = TextStyle::new(15.0, INK).markup(Markup::Plain);
    let slot = pw / runs.len().max(1) as f64;
    for (i, (label, _)) in runs.iter().enumerate() {
        let lx = left + slot * i as f64;
        let ly = h - 14.0;
        scene.line(
            lx,
            ly - 5.0,
            lx + 28.0,
            ly - 5.0,
            &Stroke::solid(PALETTE[i % PALETTE.len()], 2.5),
        );
        let text = fit(label, &legend, slot - 40.0, 1, 0.7);
        scene.text(lx + 34.0, ly, &text.lines[0], &text.style);
    }
    scene.line(crisp(left), top, crisp(left), top + ph, &ink);
    scene.line(left, crisp(top + ph), left + pw, crisp(top + ph), &ink);
    scene.begin_clip(left, top, pw, ph);
    for (i, (_, r)) in runs.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let line = |values: &[f64]| -> Vec<(f64, f64)> {
            r.t.iter()
                .zip(values)
                .filter(|(_, v)| v.is_finite() && **v > 0.0)
                .map(|(&t, &v)| (x(t), y(v)))
                .collect()
        };
        scene.polyline(&line(&r.v), &Stroke::solid(color, 2.0));
        scene.polyline(
            &line(&r.v_tracking),
            &Stroke::dashed(color, 1.5, &[6.0, 4.0]),
        );
        if let Some(b) = &r.certificate.bound {
            let yy = y(b.residual);
            scene.line(
                left,
                yy,
                left + pw,
                yy,
                &Stroke::dashed(color, 1.5, &[2.0, 3.0]),
            );
            if let Some(t) = b.settling_time.filter(|t| *t <= horizon) {
                scene.line(
                    x(t),
                    top,
                    x(t),
                    top + ph,
                    &Stroke::dashed(color, 1.5, &[2.0, 3.0]),
                );
            }
        }
    }
    scene.end_group();
    (title, caption, scene)
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain::control::certificate::{RunBounds, certificate};
    use coxswain::control::{FtOrdclParams, Scheme};

    /// A run whose V decays from `v0` at `rate` to a floor, with the certificate of `phi`.
    fn run(v0: f64, rate: f64, phi: f64) -> CertificateRun {
        let bounds = RunBounds {
            phi_max: [phi; 2],
            w_star_sq: [1e6, 1e8],
            upsilon: [1e3, 1e4],
            delta_max: [10.0, 100.0],
            v0,
        };
        let t: Vec<f64> = (0..=3000).map(|k| f64::from(k) * 0.1).collect();
        let v: Vec<f64> = t.iter().map(|t| v0 * (-rate * t).exp() + 1.0).collect();
        CertificateRun {
            certificate: certificate(&FtOrdclParams::reference(Scheme::FtOrdcl), &bounds),
            v_tracking: v.iter().map(|v| v / 10.0).collect(),
            v,
            t,
            error: None,
        }
    }

    #[test]
    fn the_lyapunov_figure_lays_out_at_every_paper_width() {
        // The reference basis (ϖ = 2.5: no bound) and a basis below the limit (a bound drawn).
        let (failing, holding) = (run(1e8, 0.05, 2.5), run(1e8, 0.05, 0.001));
        assert!(failing.certificate.bound.is_none() && holding.certificate.bound.is_some());
        for width in crate::figures::layout_tests::widths() {
            let (title, caption, scene) =
                lyapunov_scene(1, &[("FT-ORDCL", &failing), ("FT-NN", &holding)], width);
            assert!(title.contains("Fig. 15") && caption.contains("a premise fails"));
            assert!(caption.contains("the premises hold"));
            crate::figures::layout_tests::check_scene(&scene, &format!("Lyapunov at {width:?}"));
        }
    }
}
