//! `coxswain reproduce` into a temporary directory: every file is written, the SVGs parse at
//! their size, each PNG holds exactly the pixels of its SVG rendered again, each PDF is one
//! page, and metrics.json agrees with the four summaries.

mod common;

use std::path::Path;
use std::process::Command;

use serde_json::Value;

use coxswain_cli::figures::{REPRODUCE_STEMS, figure_size, png_size, rasterize};
use coxswain_studies::output::format_significant;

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
    let metrics = json(&out.join("metrics.json"));
    // Every claim is printed with its verdict, and each verdict follows from metrics.json.
    let claims = metrics["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 18, "nine claims per case");
    for claim in claims {
        let verdict = claim["verdict"].as_str().unwrap();
        assert!(
            stdout.contains(&format!(
                "- [{verdict}] {}",
                claim["text"].as_str().unwrap()
            )),
            "{claim}"
        );
        assert_eq!(
            recomputed_verdict(claim, &metrics),
            verdict,
            "{}",
            claim["id"]
        );
    }
    for case in ["case1", "case2"] {
        for run in ["ft-ordcl", "ft-nn"] {
            check_certificate(&metrics["theory"][case][run]["certificate"], case, run);
        }
    }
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
    let lyapunov = [1, 2].map(coxswain_cli::theory::figure::stem);
    let mut expected: Vec<String> = REPRODUCE_STEMS
        .iter()
        .copied()
        .chain(lyapunov.iter().map(String::as_str))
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
    for stem in &lyapunov {
        let svg = std::fs::read_to_string(figures.join(format!("{stem}.svg"))).unwrap();
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{stem}: {e}"));
        let (width, height, pixels) = common::decode_png(&figures.join(format!("{stem}.png")));
        let again = rasterize(&svg).unwrap();
        assert_eq!((again.width, again.height), (width, height), "{stem}");
        assert!(again.data == pixels, "{stem}.png differs from its SVG");
        assert!(html.contains(stem.as_str()), "the report shows {stem}");
    }
    assert!(
        html.contains("id=\"theory\""),
        "the report has the theory section"
    );
}

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

/// `a` before `b`, a time that exists before one that does not (JSON `null`: never).
fn earlier(a: &Value, b: &Value) -> bool {
    match (num(a), num(b)) {
        (Some(a), Some(b)) => a < b,
        (Some(_), None) => true,
        _ => false,
    }
}

fn of_count(won: usize, of: usize) -> &'static str {
    if of > 0 && won == of {
        "confirmed"
    } else if won > 0 {
        "confirmed in part"
    } else {
        "NOT confirmed"
    }
}

fn of(holds: bool) -> &'static str {
    of_count(usize::from(holds), 1)
}

/// A claim's verdict from its inputs in metrics.json, by the rule its text states.
fn recomputed_verdict(claim: &Value, metrics: &Value) -> &'static str {
    let id = claim["id"].as_str().unwrap();
    let case = id.split('-').next().unwrap();
    let kind = &id[case.len() + 1..];
    let i = &claim["inputs"];
    let pair = |key: &str| [num(&i[key][0]), num(&i[key][1])];
    let lt = |[a, b]: [Option<f64>; 2]| matches!((a, b), (Some(a), Some(b)) if a < b);
    let completed = || i["completed"].as_array().unwrap().iter().all(|c| c == true);
    match kind {
        "track" => {
            let z = pair("ss_max_abs_z_e");
            let t = pair("ss_max_abs_theta_e");
            of(completed()
                && z.iter().all(|z| z.is_some_and(|z| z < 1.0))
                && t.iter().all(|t| t.is_some_and(|t| t < 0.05)))
        }
        "faster" | "finite-time-terms" => {
            let (first, second) = (i["first"].as_str().unwrap(), i["second"].as_str().unwrap());
            // The settling times are the theory section's, run by run.
            for (k, run) in [first, second].into_iter().enumerate() {
                let theory = &metrics["theory"][case][run];
                assert_eq!(i["settling_z_e"][k], theory["settling_z_e"], "{id}");
                assert_eq!(
                    i["fraction_times_z_e"][k], theory["fraction_times_z_e"],
                    "{id}"
                );
            }
            let mut won = 0;
            let mut all = 0;
            for key in ["settling_z_e", "fraction_times_z_e"] {
                let (a, b) = (i[key][0].as_array().unwrap(), i[key][1].as_array().unwrap());
                assert_eq!(a.len(), b.len());
                for (x, y) in a.iter().zip(b) {
                    // A band one run never settles into measures accuracy: not won.
                    all += 1;
                    let both = !x[1].is_null() && !y[1].is_null();
                    won += usize::from(both && earlier(&x[1], &y[1]));
                }
            }
            assert_eq!(
                i["settling_z_e"][0].as_array().unwrap().len(),
                metrics["bands"].as_array().unwrap().len()
            );
            all += 1;
            won += usize::from(lt(pair("iae_z_e")));
            of_count(won, all)
        }
        "accurate" => of(lt(pair("ss_max_abs_z_e")) && lt(pair("ss_max_abs_theta_e"))),
        "estimate" => of(lt(pair("rms_D_u_error")) && lt(pair("rms_D_r_error"))),
        "bounded" => of(completed()
            && i["middle_late_max"].as_array().unwrap().iter().all(|run| {
                run.as_array().unwrap().iter().all(|c| {
                    let (middle, late) = (num(&c[0]).unwrap(), num(&c[1]).unwrap());
                    late <= 1.05 * middle.max(f64::MIN_POSITIVE)
                })
            })),
        "two-orders" => {
            let ratio = |[a, b]: [Option<f64>; 2]| b.zip(a).map(|(b, a)| b / a);
            of(ratio(pair("ss_max_abs_z_e")).is_some_and(|r| r >= 30.0)
                && ratio(pair("rms_D_u_error")).is_some_and(|r| r >= 30.0))
        }
        "astern" => of((num(&i["mean_u"]).unwrap() + num(&i["speed"]).unwrap()).abs() < 0.1),
        "finite-time" => {
            let mut won = 0;
            for (k, run) in i["runs"].as_array().unwrap().iter().enumerate() {
                let theory = &metrics["theory"][case][run.as_str().unwrap()];
                assert_eq!(i["premises_hold"][k], theory["certificate"]["holds"]);
                won += usize::from(i["premises_hold"][k] == true);
                for key in ["convergence_z_e", "convergence_theta_e"] {
                    assert_eq!(i[key][k], theory[key]["verdict"]);
                    won += usize::from(i[key][k] == "finite-time");
                }
            }
            of_count(won, 6)
        }
        other => panic!("a claim this test does not know: {other}"),
    }
}

/// A certificate's constants follow from its terms and bounds: `a` and `h` the smallest terms,
/// `holds` every term positive, the residual `b/(as)` and (70)'s `T`.
fn check_certificate(c: &Value, case: &str, run: &str) {
    let terms = |key: &str| -> Vec<f64> {
        c[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| {
                assert_eq!(t["holds"], t["value"].as_f64().unwrap() > 0.0);
                t["value"].as_f64().unwrap()
            })
            .collect()
    };
    let (a_terms, h_terms) = (terms("a_terms"), terms("h_terms"));
    assert_eq!((a_terms.len(), h_terms.len()), (8, 7), "{case} {run}");
    let a = a_terms.iter().copied().fold(f64::INFINITY, f64::min);
    let h = h_terms.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(num(&c["a"]), Some(a), "{case} {run}");
    assert_eq!(num(&c["h"]), Some(h), "{case} {run}");
    let holds = a > 0.0 && h > 0.0;
    assert_eq!(c["holds"], holds, "{case} {run}");
    let (b, s, v0) = (
        num(&c["b"]).unwrap(),
        num(&c["s"]).unwrap(),
        num(&c["bounds"]["v0"]).unwrap(),
    );
    if a > 0.0 {
        let residual = num(&c["residual"]).unwrap();
        assert!((residual - b / (a * s)).abs() <= 1e-12 * residual);
        if h > 0.0 {
            let rate = a * (1.0 - s);
            let t = 2.0 / rate * ((rate * v0.sqrt() + h) / h).ln();
            assert!((num(&c["settling_time"]).unwrap() - t).abs() <= 1e-9 * t);
        }
    } else {
        assert!(
            c["residual"].is_null() && c["settling_time"].is_null(),
            "{case} {run}"
        );
    }
    // ϖ against the limit √(ϑ/4): the premise on the weight and observer rates.
    let phi = num(&c["bounds"]["phi_max"][0]).unwrap();
    let limit = num(&c["phi_limit"][0]).unwrap();
    if phi >= limit {
        assert!(
            !holds,
            "{case} {run}: ϖ = {phi} ≥ {limit} cannot give a > 0"
        );
    }
}
