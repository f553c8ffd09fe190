//! `coxswain reproduce` into a temporary directory: every file is written, the SVGs parse at
//! their size, each PNG holds exactly the pixels of its SVG rendered again, each PDF is one
//! page, and metrics.json agrees with the four summaries.

mod common;

use std::path::Path;
use std::process::Command;

use serde_json::Value;

use coxswain_cli::figures::{REPRODUCE_STEMS, figure_size, png_size, rasterize};
use coxswain_cli::output::format_significant;

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn reproduce_writes_every_file_consistently() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(["reproduce", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("| steady-state max \\|z_e\\| (`ss_max_abs_z_e`) |"),
        "the table is printed"
    );
    assert!(!stdout.contains("NOT confirmed"), "{stdout}");

    let metrics = json(&out.join("metrics.json"));
    for case in ["case1", "case2"] {
        let a = json(&out.join(format!("{case}-ft-ordcl/summary.json")));
        let b = json(&out.join(format!("{case}-ft-nn/summary.json")));
        assert_eq!(a["status"], "completed");
        assert_eq!(b["controller"], "ft-nn");
        for (key, m) in metrics[case].as_object().unwrap() {
            assert_eq!(m["ft-ordcl"], a["metrics"][key], "{case} {key}");
            assert_eq!(m["ft-nn"], b["metrics"][key], "{case} {key}");
            if let (Some(x), Some(y)) = (m["ft-ordcl"].as_f64(), m["ft-nn"].as_f64()) {
                assert_eq!(m["ratio"].as_f64(), Some(x / y), "{case} {key}");
            }
            assert!(m["unit"].is_string());
        }
        assert_eq!(metrics[case].as_object().unwrap().len(), 16);
        for scheme in ["ft-ordcl", "ft-nn"] {
            let csv = std::fs::read_to_string(out.join(format!("{case}-{scheme}/timeseries.csv")))
                .unwrap();
            assert_eq!(csv.lines().count(), 1 + 30_001);
        }
    }
    // The four runs go in parallel; each equals, byte for byte, the same scenario run alone.
    let alone = dir.path().join("alone");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case2.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("run")
        .arg(&scenario)
        .args(["--controller", "ft-nn", "--out"])
        .arg(&alone)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    for file in ["timeseries.csv", "summary.json"] {
        let a = std::fs::read(alone.join(file)).unwrap();
        let b = std::fs::read(out.join("case2-ft-nn").join(file)).unwrap();
        assert!(a == b, "{file} differs between reproduce and run");
    }

    let md = std::fs::read_to_string(out.join("metrics.md")).unwrap();
    assert!(md.contains("## Case 1") && md.contains("## Case 2") && md.contains("rms_D_u_error"));
    // A valid GFM table per case: five cells in every row (a `|` inside a label is escaped),
    // each value in its scheme's column.
    let tables = common::checked_md_tables(&md, 5);
    assert_eq!(tables.len(), 2);
    for (table, case) in tables.iter().zip(["case1", "case2"]) {
        assert_eq!(
            table.header,
            ["metric", "unit", "FT-ORDCL", "FT-NN", "ratio"]
        );
        assert_eq!(table.rows.len(), 16);
        for row in &table.rows {
            let key = row[0].rsplit(['(', ')']).nth(1).unwrap();
            let m = &metrics[case][key];
            assert_eq!(row[1], m["unit"].as_str().unwrap(), "{case} {key}");
            assert_eq!(
                row[2],
                format_significant(m["ft-ordcl"].as_f64()),
                "{case} {key}"
            );
            assert_eq!(
                row[3],
                format_significant(m["ft-nn"].as_f64()),
                "{case} {key}"
            );
            assert_eq!(
                row[4],
                format_significant(m["ratio"].as_f64()),
                "{case} {key}"
            );
        }
        let ss = table
            .rows
            .iter()
            .find(|r| r[0].contains("ss_max_abs_z_e"))
            .unwrap();
        assert_eq!(ss[0], "steady-state max |z_e| (ss_max_abs_z_e)");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains(env!("CARGO_PKG_VERSION")));

    let figures = out.join("figures");
    let mut names: Vec<String> = std::fs::read_dir(&figures)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let mut expected: Vec<String> = REPRODUCE_STEMS
        .iter()
        .flat_map(|stem| ["pdf", "png", "svg"].map(|ext| format!("{stem}.{ext}")))
        .collect();
    expected.sort();
    assert_eq!(
        names, expected,
        "exactly the figure files, no temporary ones left"
    );
    for stem in REPRODUCE_STEMS {
        let size = figure_size(stem).unwrap();
        let svg = std::fs::read_to_string(figures.join(format!("{stem}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{stem}: {e}"));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        assert_eq!(root.attribute("width"), Some(size.0.to_string().as_str()));
        assert_eq!(root.attribute("height"), Some(size.1.to_string().as_str()));

        // The PNG has two pixels per CSS pixel of the SVG (for slides and high-density
        // screens): a 7-in figure is 1344 px wide, a 3.5-in one 672.
        let (width, height, pixels) = common::decode_png(&figures.join(format!("{stem}.png")));
        assert_eq!((width, height), png_size(size), "{stem}");
        assert_eq!(width, 2 * size.0, "{stem}");
        assert!(width >= 650, "{stem}");
        assert!(pixels.iter().any(|&b| b != 255), "{stem} is not blank");
        let again = rasterize(&svg).unwrap();
        assert_eq!((again.width, again.height), png_size(size), "{stem}");
        assert!(
            again.data == pixels,
            "{stem}.png differs from {stem}.svg rendered again"
        );

        let pdf = lopdf::Document::load(figures.join(format!("{stem}.pdf")))
            .unwrap_or_else(|e| panic!("{stem}.pdf: {e}"));
        assert_eq!(pdf.get_pages().len(), 1, "{stem}.pdf");
        assert!(html.contains(stem), "the report shows {stem}");
    }
}
