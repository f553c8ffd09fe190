//! Outputs for papers: every Markdown table coxswain writes parses as a GFM table with each
//! value in its column (the sweep's `summary.md` here; `metrics.md` of `reproduce` and
//! `compare` in their own tests), `metrics.tex` is a booktabs table with siunitx numbers that
//! agree with `metrics.json`, and `--figure-width` sets every figure's printed width.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use coxswain_cli::figures::{FigureWidth, figure_size_at};
use coxswain_studies::output::format_significant;
use coxswain_studies::sweep::stats::{MAIN_METRICS, fmt_num};
use serde_json::Value;

fn coxswain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(args)
        .output()
        .expect("the coxswain binary runs")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn case1() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/case1.toml")
        .canonicalize()
        .unwrap()
        .display()
        .to_string()
}

/// A short sweep of Case 1 (20-s runs) with three variants, one named with underscores.
fn small_sweep(dir: &Path) -> std::path::PathBuf {
    let text = format!(
        "base = {:?}\nruns = 4\nseed = 11\n[base_overrides]\nduration = 20.0\n\
         metrics = {{ steady_window = 5.0, transient = 5.0 }}\n[vary]\n\
         disturbance_scale = {{ uniform = [0.5, 1.5] }}\n[variants]\n\
         ft-ordcl = {{ scheme = \"ft-ordcl\" }}\nft-nn = {{ scheme = \"ft-nn\" }}\n\
         no_observer = {{ scheme = \"ft-ordcl\", observer = false }}\n",
        case1()
    );
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn sweep_summary_tables_are_valid_with_values_in_their_columns() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = small_sweep(dir.path());
    let out = dir.path().join("out");
    ok(&coxswain(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let variants = json["variants"].as_array().unwrap();
    let tables = common::md_tables(&md);
    // Main metrics, the paired tests against the baseline, win rates and ratios, every metric.
    assert_eq!(tables.len(), 4, "{md}");
    let cell = |v: &Value, key: &str, stat: &str| fmt_num(v["metrics"][key][stat].as_f64());

    // Variant, failed (with its interval), per main metric the completed runs' median [p5,
    // p95] and the median over every run with the failed ranked worst; a row per variant.
    let main = &tables[0];
    assert_eq!(main.header.len(), 2 + 2 * MAIN_METRICS.len());
    assert_eq!(main.rows.len(), variants.len());
    for (row, v) in main.rows.iter().zip(variants) {
        assert_eq!(row.len(), main.header.len(), "{row:?}");
        assert_eq!(row[0], v["name"].as_str().unwrap());
        let count = format!("{} / {} (", v["failed"], v["runs"]);
        assert!(row[1].starts_with(&count), "{row:?}");
        for (i, key) in MAIN_METRICS.iter().enumerate() {
            let want = format!(
                "{} [{}, {}]",
                cell(v, key, "median"),
                cell(v, key, "p5"),
                cell(v, key, "p95")
            );
            assert_eq!(row[2 + 2 * i], want, "{} {key}", row[0]);
            // No run failed here, so the median over all runs is the completed runs' median.
            assert_eq!(row[3 + 2 * i], cell(v, key, "median"), "{} {key}", row[0]);
        }
    }
    for (i, key) in MAIN_METRICS.iter().enumerate() {
        assert!(main.header[2 + 2 * i].starts_with(key), "{:?}", main.header);
        assert_eq!(main.header[3 + 2 * i], "all runs");
    }

    // The tests: each variant against the baseline (the first), once; then win rates.
    for pairs in &tables[1..3] {
        assert_eq!(pairs.rows.len(), variants.len() - 1);
        assert!(pairs.rows.iter().all(|r| r.len() == pairs.header.len()));
    }
    assert_eq!(tables[1].header.len(), 2 + MAIN_METRICS.len());
    assert_eq!(tables[2].header.len(), 1 + MAIN_METRICS.len());

    // Every metric: variant, metric, n, mean, std, median, p5, p95.
    let all = &tables[3];
    assert_eq!(
        all.header,
        [
            "variant", "metric", "n", "mean", "std", "median", "p5", "p95"
        ]
    );
    let metrics = coxswain::metrics::METRICS.len();
    assert_eq!(all.rows.len(), variants.len() * metrics);
    for (i, row) in all.rows.iter().enumerate() {
        let v = &variants[i / metrics];
        let key = coxswain::metrics::METRICS[i % metrics].key;
        assert_eq!(row[0], v["name"].as_str().unwrap());
        assert!(row[1].starts_with(key), "{row:?}");
        assert_eq!(row[5], cell(v, key, "median"), "{row:?}");
        assert_eq!(row[7], cell(v, key, "p95"), "{row:?}");
    }
}

/// The cells of the body rows of a booktabs tabular (between `\midrule` and `\bottomrule`).
fn tex_rows(tex: &str) -> Vec<Vec<String>> {
    let body = tex.split("\\midrule\n").nth(1).unwrap();
    let body = body.split("\\bottomrule").next().unwrap();
    body.lines()
        .map(|l| {
            l.trim_end_matches(" \\\\")
                .split(" & ")
                .map(str::to_owned)
                .collect()
        })
        .collect()
}

/// What a `\num{…}` cell holds for `v` (`--` where undefined).
fn tex_number(v: Option<f64>) -> String {
    match v {
        Some(x) => format!("\\num{{{}}}", format_significant(Some(x))),
        None => "--".to_owned(),
    }
}

#[test]
fn compare_writes_a_latex_table_matching_its_json_and_figures_at_the_width_asked() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    ok(&coxswain(&[
        "compare",
        &case1(),
        "--controllers",
        "ft-ordcl,pid",
        "--out",
        out.to_str().unwrap(),
        "--log-every",
        "100",
        "--figure-width",
        "120mm",
    ]));
    let tex = std::fs::read_to_string(out.join("metrics.tex")).unwrap();
    assert!(
        tex.contains("\\begin{tabular}{llrrr}\n\\toprule\n"),
        "{tex}"
    );
    assert!(tex.contains("metric & unit & ft-ordcl & pid & pid / ft-ordcl \\\\\n\\midrule\n"));
    assert!(tex.trim_end().ends_with("\\bottomrule\n\\end{tabular}"));
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let rows = tex_rows(&tex);
    assert_eq!(rows.len(), coxswain::metrics::METRICS.len());
    for (row, d) in rows.iter().zip(coxswain::metrics::METRICS) {
        let m = &json["metrics"][d.key];
        assert_eq!(row.len(), 5, "{row:?}");
        assert!(row[1].starts_with("\\si{"), "{row:?}");
        assert_eq!(row[2], tex_number(m["values"][0].as_f64()), "{}", d.key);
        assert_eq!(row[3], tex_number(m["values"][1].as_f64()), "{}", d.key);
        assert_eq!(row[4], tex_number(m["ratios"][1].as_f64()), "{}", d.key);
    }
    // The PID estimates nothing: its RMS estimation errors are undefined.
    let rms = rows
        .iter()
        .find(|r| r[0].starts_with("RMS of $D_u"))
        .unwrap();
    assert_eq!(rms[3], "--");

    // 120 mm = 4.724 in = 453.5 CSS px, rounded to the even 454; every figure that wide.
    let width: FigureWidth = "120mm".parse().unwrap();
    assert_eq!(width.px(), 454);
    for entry in std::fs::read_dir(out.join("figures")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "svg") {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let (w, h) = figure_size_at(&stem, Some(width)).unwrap();
            assert_eq!(w, 454);
            let svg = std::fs::read_to_string(&path).unwrap();
            assert!(
                svg.contains(&format!("width=\"{w}\" height=\"{h}\"")),
                "{stem}"
            );
            // The PNG: two pixels per CSS pixel (for slides and high-density screens).
            let (pw, ph, _) = common::decode_png(&path.with_extension("png"));
            assert_eq!((pw, ph), (2 * w, 2 * h), "{stem}");
            // The PDF page: the same size at 72 points to 96 pixels.
            let pdf = lopdf::Document::load(path.with_extension("pdf")).unwrap();
            let pages = pdf.get_pages();
            assert_eq!(pages.len(), 1, "{stem}");
            let page = pdf.get_object(*pages.values().next().unwrap()).unwrap();
            let media = page.as_dict().unwrap().get(b"MediaBox").unwrap();
            let media: Vec<f64> = media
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
            assert!(
                (media[2] - media[0] - f64::from(w) * 0.75).abs() < 0.5,
                "{stem}: {media:?}"
            );
            assert!(
                (media[3] - media[1] - f64::from(h) * 0.75).abs() < 0.5,
                "{stem}: {media:?}"
            );
        }
    }

    // A width that is not a length is bad input: one line naming the flag, exit 2.
    let bad = coxswain(&[
        "compare",
        &case1(),
        "--controllers",
        "ft-ordcl",
        "--out",
        dir.path().join("bad").to_str().unwrap(),
        "--figure-width",
        "7",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--figure-width") && err.contains("`7` is not a length"),
        "{err}"
    );
    assert!(!dir.path().join("bad").exists());
}
