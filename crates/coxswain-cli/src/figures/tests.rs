//! Tests of the figures: what render_case and render_runs write, and the pieces they use.

use std::path::Path;

use super::axes::{Axis, equalize, format_tick, nice_step, quantity, robust_limits, times};
use super::data::{decimate_distance, decimate_min_max, finite_segments};
use super::draw::ship_outline;
use super::font::{cap_height, has_glyph};
use super::synthetic::{ftordcl_columns, synthetic_trace, without_estimates};
use super::*;

/// The pixels of a PNG file as RGBA (an RGB file gets opaque alpha).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let buf = &buf[..info.buffer_size()];
    let rgba = match info.color_type {
        png::ColorType::Rgb => buf
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        png::ColorType::Rgba => buf.to_vec(),
        other => panic!("{}: unexpected colour type {other:?}", path.display()),
    };
    (info.width, info.height, rgba)
}

/// Checks the PNG: its size (twice the figure's CSS size each way: the PNG is rendered at
/// `PNG_SCALE` pixels per CSS pixel, for slides and high-density screens), that it is not
/// blank, and that its pixels are exactly those of its SVG rendered again.
fn check_png(png: &Path, svg: &Path, css: (u32, u32)) {
    let expect = (2 * css.0, 2 * css.1);
    assert_eq!(png_size(css), expect);
    let (w, h, pixels) = decode_png(png);
    assert_eq!((w, h), expect, "{}", png.display());
    let dark = pixels
        .chunks(4)
        .filter(|p| p[..3].iter().all(|&c| c < 80))
        .count();
    assert!(
        dark > 1000,
        "{} looks blank ({dark} dark pixels)",
        png.display()
    );
    let again = rasterize(&std::fs::read_to_string(svg).unwrap()).unwrap();
    assert_eq!((again.width, again.height), expect);
    assert!(
        again.data == pixels,
        "{} differs from its SVG rendered again",
        png.display()
    );
}

/// Checks the PDF: it parses and has one page of the picture's size (96 px per inch).
fn check_pdf(path: &Path, expect: (u32, u32)) {
    let doc = lopdf::Document::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let pages = doc.get_pages();
    assert_eq!(pages.len(), 1, "{}", path.display());
    let page = doc.get_dictionary(*pages.values().next().unwrap()).unwrap();
    let media: Vec<f64> = page
        .get(b"MediaBox")
        .unwrap()
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            v.as_float()
                .map(f64::from)
                .or_else(|_| v.as_i64().map(|i| i as f64))
                .unwrap()
        })
        .collect();
    let points = |px: u32| f64::from(px) * 72.0 / 96.0;
    assert!(
        (media[2] - media[0] - points(expect.0)).abs() < 0.5
            && (media[3] - media[1] - points(expect.1)).abs() < 0.5,
        "{}: MediaBox {media:?}",
        path.display()
    );
}

/// The text of every `<text>` of an SVG document, a subscript written back as `_x`.
fn texts(doc: &roxmltree::Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|t| {
            t.children()
                .map(|c| {
                    if c.has_tag_name("tspan") {
                        format!("_{}", c.text().unwrap_or(""))
                    } else {
                        c.text().unwrap_or("").to_owned()
                    }
                })
                .collect()
        })
        .collect()
}

/// Checks the SVG (parses, size, finite numbers, text inside the picture in the embedded
/// font's family) and returns its texts, one a line.
fn check_svg(path: &Path, expect: (u32, u32)) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some(expect.0.to_string().as_str()));
    assert_eq!(
        root.attribute("height"),
        Some(expect.1.to_string().as_str())
    );
    assert!(
        !text.contains("NaN") && !text.contains("inf"),
        "non-finite number in SVG"
    );
    // The drawing units: 1.5 per pixel of the document's size.
    let v: Vec<f64> = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let view = (v[2], v[3]);
    assert_eq!(view, (f64::from(expect.0) * 1.5, f64::from(expect.1) * 1.5));
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        assert_eq!(t.attribute("font-family"), Some("DejaVu Sans"));
        let at = |a: &str| t.attribute(a).unwrap().parse::<f64>().unwrap();
        // A rotated text: the point it turns about, where its anchor lies.
        let (x, y) = match t.attribute("transform") {
            Some(tr) => {
                let v: Vec<f64> = tr
                    .trim_start_matches("rotate(")
                    .trim_end_matches(')')
                    .split(' ')
                    .map(|v| v.parse().unwrap())
                    .collect();
                (v[1], v[2])
            }
            None => (at("x"), at("y")),
        };
        assert!(
            (0.0..=view.0).contains(&x) && (0.0..=view.1).contains(&y),
            "{}: text outside the picture at ({x}, {y})",
            path.display()
        );
    }
    texts(&doc).join("\n")
}

#[test]
fn render_case_writes_all_fourteen_figures() {
    let dir = tempfile::tempdir().unwrap();
    let figures_dir = dir.path().join("figures");
    let ordcl = synthetic_trace("ft-ordcl", 1e-3, 30001);
    let nn = synthetic_trace("ft-nn", 1e-1, 30001);
    let started = std::time::Instant::now();
    let mut all = render_case(1, &ordcl, &nn, &figures_dir, 1, 13).unwrap();
    all.extend(render_case(2, &ordcl, &nn, &figures_dir, 7, 14).unwrap());
    eprintln!("14 figures (SVG + PNG + PDF) in {:?}", started.elapsed());
    let stems: Vec<&str> = all.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "fig01-case1-paths",
            "fig02-case1-errors",
            "fig03-case1-D_u",
            "fig04-case1-D_r",
            "fig05-case1-weights",
            "fig06-case1-inputs",
            "fig13-case1-velocities",
            "fig07-case2-paths",
            "fig08-case2-errors",
            "fig09-case2-D_u",
            "fig10-case2-D_r",
            "fig11-case2-weights",
            "fig12-case2-inputs",
            "fig14-case2-velocities",
        ]
    );
    let mut sorted = stems.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, REPRODUCE_STEMS);
    let numbers: Vec<u32> = all.iter().map(|f| f.number).collect();
    assert_eq!(numbers, [1, 2, 3, 4, 5, 6, 13, 7, 8, 9, 10, 11, 12, 14]);
    let mut files: Vec<String> = std::fs::read_dir(&figures_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert_eq!(files.len(), 42, "{files:?}");
    for fig in &all {
        assert_eq!(fig.svg_path, figures_dir.join(format!("{}.svg", fig.stem)));
        assert_eq!(fig.png_path, figures_dir.join(format!("{}.png", fig.stem)));
        assert_eq!(fig.pdf_path, figures_dir.join(format!("{}.pdf", fig.stem)));
        let expect = figure_size(&fig.stem).unwrap();
        check_png(&fig.png_path, &fig.svg_path, expect);
        check_pdf(&fig.pdf_path, expect);
        let labels = check_svg(&fig.svg_path, expect);
        let svg = std::fs::read_to_string(&fig.svg_path).unwrap();
        // Both runs' curves (and a reference curve where there is one).
        let curves = svg.matches("<polyline").count();
        assert!(curves >= 3, "{}: {curves} polylines", fig.stem);
        assert!(
            labels.contains("FT-ORDCL") && labels.contains("FT-NN"),
            "{labels}"
        );
        assert!(
            labels.contains(&format!("Fig. {}\u{2002}", fig.number)),
            "{labels}"
        );
        assert!(fig.title.starts_with("Case ") && fig.caption.len() > 80);
    }
    // Axis labels with units.
    let labels = |stem: &str| {
        check_svg(
            &figures_dir.join(format!("{stem}.svg")),
            figure_size(stem).unwrap(),
        )
    };
    let paths = labels("fig01-case1-paths");
    for want in [
        "x [m]",
        "y [m]",
        "desired path",
        "t = 100 s",
        "vessel outline",
    ] {
        assert!(paths.contains(want), "{want} missing in {paths}");
    }
    let errors = labels("fig08-case2-errors");
    for want in ["t [s]", "z_e [m]", "θ_e [rad]", "|z_e| [m]", "10⁻³"] {
        assert!(errors.contains(want), "{want} missing in {errors}");
    }
    // Linear axes in thousands carry an SI prefix (the synthetic D_u is 86 ± 30 kN, D_r about
    // −300 kN·m, the weights' norms about 30 kN and 300 kN·m); log axes keep the plain unit.
    let du = labels("fig03-case1-D_u");
    for want in ["D_u [kN]", "true D_u", "|D_u − D_ˆ_u| [N]"] {
        assert!(du.contains(want), "{want} missing in {du}");
    }
    assert!(labels("fig10-case2-D_r").contains("D_r [kN·m]"));
    let weights = labels("fig05-case1-weights");
    assert!(
        weights.contains("‖Ŵ_u‖ [kN]") && weights.contains("‖Ŵ_r‖ [kN·m]"),
        "{weights}"
    );
    let inputs = labels("fig12-case2-inputs");
    assert!(
        inputs.contains("τ_u [kN]") && inputs.contains("τ_r [kN·m]"),
        "{inputs}"
    );
    let vel = labels("fig14-case2-velocities");
    for want in ["u [m/s]", "v [m/s]", "r [rad/s]"] {
        assert!(vel.contains(want), "{want} missing");
    }
}

#[test]
fn short_empty_and_non_finite_runs_still_render() {
    let dir = tempfile::tempdir().unwrap();
    let mut ordcl = synthetic_trace("ft-ordcl", 1e-3, 2001);
    // Poison some samples: NaN and infinities must be skipped, not drawn.
    for (c, name) in ftordcl_columns().into_iter().enumerate() {
        let column = ordcl.get_mut(name).unwrap();
        column[500] = f64::NAN;
        if c > 0 {
            column[900] = f64::INFINITY;
        }
    }
    let empty = Trace::new("synthetic", "ft-nn", ftordcl_columns());
    let figs = render_case(1, &ordcl, &empty, dir.path(), 1, 13).unwrap();
    assert_eq!(figs.len(), 7);
    for fig in &figs {
        let expect = figure_size(&fig.stem).unwrap();
        check_svg(&fig.svg_path, expect);
        check_png(&fig.png_path, &fig.svg_path, expect);
    }
    // A run of one sample, and a run where everything is NaN.
    let mut one = Trace::new("synthetic", "ft-ordcl", ftordcl_columns());
    one.push_row([0.0; 25]);
    let mut nan = Trace::new("synthetic", "ft-nn", ftordcl_columns());
    nan.push_row([f64::NAN; 25]);
    nan.push_row([f64::NAN; 25]);
    let figs = render_case(2, &one, &nan, dir.path(), 7, 14).unwrap();
    assert_eq!(figs.len(), 7);
    for fig in &figs {
        check_svg(&fig.svg_path, figure_size(&fig.stem).unwrap());
    }
}

#[test]
fn three_runs_have_three_legend_entries_and_stroke_styles() {
    let dir = tempfile::tempdir().unwrap();
    let traces = [
        synthetic_trace("a", 1e-3, 3001),
        synthetic_trace("b", 1e-2, 3001),
        synthetic_trace("c", 1e-1, 3001),
    ];
    let runs: Vec<FigureRun<'_>> = ["first", "second", "third"]
        .iter()
        .zip(&traces)
        .map(|(label, trace)| FigureRun { label, trace })
        .collect();
    let naming = Naming::Plain {
        subject: Some("Test".into()),
    };
    let figs = render_runs(&runs, dir.path(), &naming).unwrap();
    let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "paths",
            "errors",
            "D_u",
            "D_r",
            "weights",
            "inputs",
            "velocities"
        ]
    );
    assert_eq!(
        figs.iter().map(|f| f.number).collect::<Vec<_>>(),
        [1, 2, 3, 4, 5, 6, 7]
    );
    for fig in &figs {
        assert!(fig.title.starts_with("Test: "), "{}", fig.title);
        assert!(!fig.caption.contains("FT-ORDCL"), "{}", fig.caption);
        let expect = figure_size(&fig.stem).unwrap();
        check_png(&fig.png_path, &fig.svg_path, expect);
        check_pdf(&fig.pdf_path, expect);
    }
    let svg = std::fs::read_to_string(dir.path().join("errors.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let class = |n: &roxmltree::Node<'_, '_>, c: &str| n.attribute("class") == Some(c);
    let legend: Vec<String> = doc
        .descendants()
        .filter(|n| class(n, "legend-entry"))
        .map(|g| {
            let label = g.descendants().find(|n| n.has_tag_name("text")).unwrap();
            label.text().unwrap_or("").to_owned()
        })
        .collect();
    assert_eq!(legend, ["first", "second", "third"]);
    let mut styles = std::collections::BTreeSet::new();
    let mut in_order = Vec::new();
    for g in doc.descendants().filter(|n| class(n, "series")) {
        let line = g.children().find(|n| n.has_tag_name("polyline")).unwrap();
        let style = (
            line.attribute("stroke").unwrap().to_owned(),
            line.attribute("stroke-dasharray").unwrap_or("").to_owned(),
        );
        if styles.insert(style.clone()) {
            in_order.push(style);
        }
    }
    assert_eq!(styles.len(), 3, "{styles:?}");
    // Drawn last to first, so that the first run lies on top; the first two in the colours
    // of FT-ORDCL and FT-NN.
    assert_eq!(in_order[2], ("#0072b2".to_owned(), String::new()));
    assert_eq!(in_order[1].0, "#d55e00");
    assert!(!in_order[1].1.is_empty() && !in_order[0].1.is_empty());
}

#[test]
fn a_figure_without_its_signals_is_not_written() {
    let dir = tempfile::tempdir().unwrap();
    let pid = without_estimates(synthetic_trace("pid", 1e-2, 2001));
    assert!(pid.get("D_u_hat").is_none());
    assert!(
        coxswain::control::ftordcl::FIGURES[0]
            .panels
            .iter()
            .all(|p| pid.get(p.channel.name).is_none())
    );
    assert_eq!(pid.get("D_u").map(<[f64]>::len), Some(2001));
    assert!(pid.get("no such column").is_none());
    let runs = [FigureRun {
        label: "PID",
        trace: &pid,
    }];
    let alone = dir.path().join("alone");
    let figs = render_runs(&runs, &alone, &Naming::Plain { subject: None }).unwrap();
    let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(stems, ["paths", "errors", "inputs", "velocities"]);
    assert_eq!(figs[1].title, "Tracking errors z_e and θ_e");
    for stem in ["D_u", "D_r", "weights"] {
        for ext in ["svg", "png", "pdf"] {
            assert!(
                !alone.join(format!("{stem}.{ext}")).exists(),
                "{stem}.{ext}"
            );
        }
    }
    // Beside a run that has them, the run without is named as left out.
    let full = synthetic_trace("ft-ordcl", 1e-3, 2001);
    let runs = [
        FigureRun {
            label: "FT-ORDCL",
            trace: &full,
        },
        FigureRun {
            label: "PID",
            trace: &pid,
        },
    ];
    let both = dir.path().join("both");
    let figs = render_runs(&runs, &both, &Naming::Plain { subject: None }).unwrap();
    assert_eq!(figs.len(), 7);
    let du = figs.iter().find(|f| f.stem == "D_u").unwrap();
    assert!(du.caption.contains("Not shown: PID"), "{}", du.caption);
    let labels = check_svg(&du.svg_path, figure_size("D_u").unwrap());
    assert!(labels.contains("PID (not recorded)"), "{labels}");
    let errors = figs.iter().find(|f| f.stem == "errors").unwrap();
    assert!(!errors.caption.contains("Not shown"));
}

/// A 10,000-character scenario name is shortened in the titles as messages shorten a long key:
/// its first 40 and last 16 characters around `…`, and its length.
#[test]
fn a_long_subject_is_shortened_in_the_titles() {
    let dir = tempfile::tempdir().unwrap();
    let trace = synthetic_trace("ft-ordcl", 1e-3, 2001);
    let runs = [FigureRun {
        label: "FT-ORDCL",
        trace: &trace,
    }];
    let name = format!("{}{}", "a".repeat(5000), "b".repeat(5000));
    let figs = render_runs(
        &runs,
        dir.path(),
        &Naming::Plain {
            subject: Some(name),
        },
    )
    .unwrap();
    let short = format!("{}…{} (10000 characters)", "a".repeat(40), "b".repeat(16));
    for fig in &figs {
        assert!(
            fig.title.starts_with(&format!("{short}: ")),
            "{}",
            fig.title
        );
        let svg = std::fs::read_to_string(&fig.svg_path).unwrap();
        assert!(
            !svg.contains(&"a".repeat(41)),
            "{}: the name is not drawn whole",
            fig.stem
        );
    }
    // A name of 64 characters or fewer stays whole.
    let figs = render_runs(
        &runs,
        &dir.path().join("short"),
        &Naming::Plain {
            subject: Some("c".repeat(64)),
        },
    )
    .unwrap();
    assert!(figs[0].title.starts_with(&format!("{}: ", "c".repeat(64))));
}

#[test]
fn no_runs_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let err = render_runs(&[], dir.path(), &Naming::Plain { subject: None }).unwrap_err();
    assert!(err.to_string().contains("no runs"), "{err}");
}

#[test]
fn finite_segments_cut_at_non_finite_values() {
    let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN, 7.0];
    let ys = [0.0, f64::NAN, 2.0, 3.0, f64::INFINITY, 5.0, 6.0, 7.0];
    let segs = finite_segments(&xs, &ys);
    assert_eq!(
        segs,
        vec![
            vec![(0.0, 0.0)],
            vec![(2.0, 2.0), (3.0, 3.0)],
            vec![(5.0, 5.0)],
            vec![(7.0, 7.0)]
        ]
    );
}

#[test]
fn min_max_decimation_keeps_extremes_and_order() {
    let pts: Vec<(f64, f64)> = (0..30001)
        .map(|k| {
            let t = k as f64 * 0.01;
            (t, (10.0 * t).sin() + if k == 12345 { 5.0 } else { 0.0 })
        })
        .collect();
    let out = decimate_min_max(&pts, 0.0, 300.0, 1000);
    assert!(out.len() <= 4000 && out.len() >= 2000, "{}", out.len());
    assert!(out.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
    assert!(out.contains(&pts[12345]), "spike kept");
    assert_eq!(out.first(), pts.first());
    assert_eq!(out.last(), pts.last());
    let max = out.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    assert_eq!(max, pts[12345].1);
    // Window: only points inside.
    let w = decimate_min_max(&pts, 200.0, 300.0, 500);
    assert!(w.iter().all(|p| p.0 >= 200.0));
    let d = decimate_distance(&pts, 0.5);
    assert!(d.len() < pts.len() && d.last() == pts.last());
}

#[test]
fn ticks_are_nice_and_labels_readable() {
    assert_eq!(nice_step(300.0, 6.0), 50.0);
    assert_eq!(nice_step(100.0, 6.0), 20.0);
    assert_eq!(nice_step(1.2, 6.0), 0.2);
    let a = Axis::linear(0.0, 300.0, 6.0, "t [s]");
    assert_eq!(a.ticks, vec![0.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0]);
    assert_eq!(a.format(150.0), "150");
    let b = Axis::linear(-0.35, 0.42, 6.0, "θ_e [rad]");
    assert_eq!(b.format(-0.2), "−0.2");
    assert_eq!(b.format(0.0), "0");
    // One format: plain decimals, the unit scaled by a power of 1000 (an SI prefix).
    let c = Axis::linear(0.0, 2.0e6, 5.0, "τ_r [N·m]");
    assert_eq!(c.format(1.5e6), "1.5");
    assert_eq!(c.title(), "τ_r [MN·m]");
    let c = Axis::linear(-1.2e5, 0.0, 5.0, "τ_u [N]");
    assert_eq!(c.format(-1.0e5), "−100");
    assert_eq!(c.title(), "τ_u [kN]");
    let small = Axis::linear(0.0, 0.004, 4.0, "|z_e| [m]");
    assert_eq!(
        (small.format(0.003), small.title()),
        ("3".into(), "|z_e| [mm]".into())
    );
    // Within [0.01, 1000) the unit stays; a unit that takes no prefix gets a factor.
    assert_eq!(b.title(), "θ_e [rad]");
    let ise = Axis::linear(0.0, 6000.0, 6.0, "ISE [m²·s]");
    assert_eq!(
        (ise.format(4000.0), ise.title()),
        ("4".into(), "ISE [×10³ m²·s]".into())
    );
    assert_eq!(Axis::linear(0.0, 2.0e5, 4.0, "‖Ŵ‖").title(), "‖Ŵ‖ [×10³]");
    // A nearly constant signal is not magnified.
    let flat = Axis::padded(-0.0200001, -0.0199999, "r [rad/s]");
    assert!(flat.hi - flat.lo >= 0.0004 && flat.format(flat.ticks[0]).chars().count() <= 8);
    let d = Axis::log(-4, -1, "|z_e| [m]");
    assert_eq!(d.ticks, vec![-4.0, -3.0, -2.0, -1.0]);
    assert_eq!(d.format(-3.0), "10⁻³");
    assert_eq!(format_tick(0.004, 0.002, 0), "0.004");
    assert_eq!(format_tick(3.0e-5, 1.0e-5, -6), "30");
    // Captions quote numbers the same way.
    assert_eq!(quantity(2.799e5, "N"), "280 kN");
    assert_eq!(quantity(0.002213, "m"), "2.21 mm");
    assert_eq!(quantity(-134415.0, "N"), "−134 kN");
    assert_eq!(quantity(25.47, "N"), "25.5 N");
    assert_eq!(times(109.17), "109×");
    assert_eq!(times(13.1), "13×");
    assert_eq!(times(0.6806), "0.68×");
}

/// A 300-s signal at h = 0.01 s: a sine of amplitude 50 kN about 30 kN.
fn sine_signal() -> Vec<f64> {
    (0..=30_000)
        .map(|k| 3.0e4 + 5.0e4 * (0.1 * k as f64 * 0.01).sin())
        .collect()
}

#[test]
fn a_brief_spike_does_not_stretch_the_axis() {
    // Fig 3a's case: six samples (0.06 s) of a drop to −134 kN at the start.
    let mut values = sine_signal();
    for (k, v) in [
        (3, -6.7e4),
        (4, -1.1e5),
        (5, -1.34e5),
        (6, -1.16e5),
        (7, -8.9e4),
        (8, -6.3e4),
    ] {
        values[k] = v;
    }
    let l = robust_limits(&mut values.clone()).unwrap();
    assert!(l.clipped_lo && !l.clipped_hi, "{l:?}");
    // The sine's own range is kept whole: [−20, 80] kN.
    assert!(
        l.lo <= -2.0e4 && l.lo > -7.0e4 && l.hi >= 8.0e4 - 1.0,
        "{l:?}"
    );
    // Without the spike, or with a slow decay from the initial state (the first 5 s, 1.7 % of
    // the samples, from 12 m down: fig 2a's z_e), nothing is clipped.
    assert_eq!(
        robust_limits(&mut sine_signal()).map(|l| (l.clipped_lo, l.clipped_hi)),
        Some((false, false))
    );
    let mut decay: Vec<f64> = (0..=30_000)
        .map(|k| 12.0 * (-(k as f64) * 0.01 / 15.0).exp() + 0.1 * (k as f64 * 0.001).sin())
        .collect();
    let l = robust_limits(&mut decay).unwrap();
    assert!(!l.clipped_hi && l.hi > 11.9, "{l:?}");
}

#[test]
fn a_clipped_panel_marks_what_it_leaves_out() {
    let mut trace = synthetic_trace("spike", 1e-3, 30_001);
    let d_hat = trace.get_mut("D_u_hat").unwrap();
    d_hat[3..9].fill(-1.34e5);
    d_hat[5] = -2.0e5;
    let runs = [FigureRun {
        label: "spiky",
        trace: &trace,
    }];
    let dir = tempfile::tempdir().unwrap();
    let figs = render_runs(&runs, dir.path(), &Naming::Plain { subject: None }).unwrap();
    let du = figs.iter().find(|f| f.stem == "D_u").unwrap();
    let svg = std::fs::read_to_string(&du.svg_path).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let marks: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("overflow"))
        .collect();
    assert_eq!(marks.len(), 1, "one clipped side of one panel");
    let note: String = marks[0]
        .descendants()
        .filter(|n| n.is_text())
        .map(|n| n.text().unwrap())
        .collect::<String>()
        .trim()
        .to_owned();
    // The furthest excursion, with its value and time (sample 5: t = 0.05 s).
    assert_eq!(note, "off scale: −200 kN at t = 0.05 s");
    // The same run without its spike needs no mark.
    let figs = render_runs(
        &[FigureRun {
            label: "calm",
            trace: &synthetic_trace("calm", 1e-3, 30_001),
        }],
        dir.path(),
        &Naming::Plain { subject: None },
    )
    .unwrap();
    let du = figs.iter().find(|f| f.stem == "D_u").unwrap();
    assert!(
        !std::fs::read_to_string(&du.svg_path)
            .unwrap()
            .contains("overflow")
    );
}

#[test]
fn equal_aspect_makes_units_equally_long() {
    let x = Axis::linear(-200.0, 200.0, 6.0, "x [m]");
    let y = Axis::linear(-150.0, 250.0, 6.0, "y [m]");
    let (ex, ey) = equalize(&x, &y, (1000.0, 500.0));
    let sx = (ex.hi - ex.lo) / 1000.0;
    let sy = (ey.hi - ey.lo) / 500.0;
    assert!((sx - sy).abs() < 1e-9);
    assert!(ex.lo <= -200.0 && ex.hi >= 200.0 && ey.lo <= -150.0 && ey.hi >= 250.0);
}

#[test]
fn the_embedded_font_has_every_character_used() {
    let used = "Fig. 0123456789 ·–— \u{2002} Case: desired and actual paths x–y plane tracking \
                errors z_e θ_e [m] [rad] |z_e| t [s] D_u D_r N·m τ_u τ_r ‖Ŵ_u‖ ‖Ŵ_r‖ D\u{302} \
                u v r m/s rad/s −×⁰¹²³⁴⁵⁶⁷⁸⁹⁻ () FT-ORDCL FT-NN vessel outline desired point \
                true log scale estimation error lumped surge yaw uncertainty whole run last \
                body-frame not recorded by no run these signals";
    for c in used.chars() {
        assert!(has_glyph(c), "no glyph for {c:?}");
    }
}

#[test]
fn capitals_are_centred_by_half_their_height() {
    // DejaVu Sans: capitals 1493 units of 2048 high.
    assert!((cap_height(2048.0) - 1493.0).abs() < 1e-9);
}

#[test]
fn ship_outline_points_along_phi() {
    let pts = ship_outline(10.0, 20.0, std::f64::consts::FRAC_PI_2, 14.0);
    // Bow at +y from the centre.
    assert!((pts[0].0 - 10.0).abs() < 1e-9 && (pts[0].1 - 27.0).abs() < 1e-9);
}
