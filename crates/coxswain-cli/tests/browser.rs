//! The reports of `coxswain reproduce`, `coxswain compare` and `coxswain sweep` (every HTML page
//! coxswain writes), opened in headless Chromium as a person would open them.
//!
//! The reproduce test takes the report from `$COXSWAIN_REPORT_HTML` if set, otherwise it runs
//! `coxswain reproduce --out <temp>` and uses `<temp>/report.html`; the compare test runs
//! `coxswain compare scenarios/case1.toml --controllers ft-ordcl,ft-nn,pid`; the sweep test runs a
//! small sweep of Case 1 (four 20-s runs, two variants, some draws invalid). Each writes a small wrapper page
//! into a temporary folder that loads the report in an iframe (same origin for Chromium under
//! `--allow-file-access-from-files`) and, once it has loaded, writes what it found into its own
//! DOM, which `--dump-dom` prints: for every figure, whether its image is complete, its natural
//! and displayed size and how much of it is ink (drawn into a canvas); every reference the page
//! would load from elsewhere; and, for each figure, a comparison of the PNG shown with the SVG
//! file the figure links to (both drawn into canvases, compared block by block). Chromium's
//! console messages (`--enable-logging=stderr`) must not include any from the page.
//!
//! Chromium (Debian package `chromium`) is optional: without it each test prints "SKIPPED:
//! browser test: chromium not found (install it with …)" (past the harness's capture, so that
//! `cargo test` shows it) and passes, unless
//! `COXSWAIN_REQUIRE_BROWSER=1` (set by `.ci/run`), which makes a missing Chromium a failure.
//! `COXSWAIN_SKIP_BROWSER=1` skips the tests even when Chromium is there.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// The figures of `coxswain reproduce`, by the `id` of their `<figure>` in the report.
use coxswain_cli::figures::REPRODUCE_STEMS as STEMS;

/// How long Chromium may take before the test gives up on it.
const CHROMIUM_TIMEOUT: Duration = Duration::from_secs(120);

/// The page that loads the report in an iframe and reports on it. `REPORT_URL` is replaced.
const WRAPPER: &str = r##"<!DOCTYPE html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>coxswain browser test</title></head>
<body>
<pre id="result">pending</pre>
<iframe id="report" src="REPORT_URL" style="width:1280px;height:1000px;border:0"></iframe>
<script>
"use strict";
const out = { status: "started", problems: [], figures: [], media: 0, counts: {} };
let pending = 0;
function publish() { document.getElementById("result").textContent = JSON.stringify(out); }
function finishIfDone() { if (pending === 0) { out.status = "done"; publish(); } }
function problem(p) { out.problems.push(p); }

// Ink per block of 8×8 pixels (0 = white, 1 = black), and the overall ink fraction.
// Drawn at w × h (default: its natural size).
function inkMap(img, w = img.naturalWidth, h = img.naturalHeight) {
  const c = document.createElement("canvas");
  c.width = w; c.height = h;
  const g = c.getContext("2d");
  g.fillStyle = "#fff"; g.fillRect(0, 0, w, h);
  g.drawImage(img, 0, 0, w, h);
  const d = g.getImageData(0, 0, w, h).data;
  const B = 8, bw = Math.ceil(w / B), bh = Math.ceil(h / B);
  const map = new Float64Array(bw * bh), n = new Float64Array(bw * bh);
  let inked = 0;
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    const i = 4 * (y * w + x);
    const ink = 1 - (0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2]) / 255;
    if (ink > 0.1) inked++;
    const k = Math.floor(y / B) * bw + Math.floor(x / B);
    map[k] += ink; n[k] += 1;
  }
  for (let k = 0; k < map.length; k++) map[k] /= n[k];
  return { map, w, h, inkFraction: inked / (w * h) };
}

function compare(a, b) {
  let sa = 0, sb = 0, diff = 0;
  const n = a.length;
  for (let k = 0; k < n; k++) { sa += a[k]; sb += b[k]; diff += Math.abs(a[k] - b[k]); }
  const ma = sa / n, mb = sb / n;
  let cov = 0, va = 0, vb = 0;
  for (let k = 0; k < n; k++) { const x = a[k] - ma, y = b[k] - mb; cov += x * y; va += x * x; vb += y * y; }
  return { meanAbsDiff: diff / n, correlation: cov / Math.sqrt(va * vb) };
}

function check(frame) {
  const doc = frame.contentDocument, win = frame.contentWindow;
  if (!doc) { problem("cannot read the report's document (not same-origin: is --allow-file-access-from-files set?)"); return; }
  out.title = doc.title;
  out.url = doc.URL;
  out.counts = {
    metricsTables: doc.querySelectorAll("table.metrics").length,
    scenarios: doc.querySelectorAll("pre.scenario").length,
    claims: doc.querySelectorAll("tr.claim").length,
    cases: doc.querySelectorAll("section.case").length,
    scripts: doc.querySelectorAll("script").length,
    controllers: doc.querySelectorAll("pre.controller").length,
    runs: doc.querySelectorAll("tr.run").length,
    // Per metrics table: its header cells, and each body row's cells.
    metricColumns: Array.from(doc.querySelectorAll("table.metrics")).map(t => t.querySelectorAll("thead th").length),
    metricRowCells: Array.from(doc.querySelectorAll("table.metrics tbody tr")).map(r => r.querySelectorAll("td").length),
    version: (doc.getElementById("version") || {}).textContent || null,
  };
  // Nothing may be loaded from elsewhere.
  for (const el of doc.querySelectorAll("[src]")) {
    const s = el.getAttribute("src");
    if (!s.startsWith("data:")) problem("<" + el.tagName.toLowerCase() + "> loads " + s.slice(0, 100));
  }
  for (const el of doc.querySelectorAll("link[href]")) {
    const s = el.getAttribute("href");
    if (!s.startsWith("data:")) problem("<link rel=" + el.rel + "> loads " + s.slice(0, 100));
  }
  for (const sheet of doc.styleSheets) {
    if (sheet.href) problem("external style sheet " + sheet.href);
    for (const rule of sheet.cssRules) {
      for (const m of rule.cssText.matchAll(/url\(\s*["']?([^"')]*)/g)) {
        if (!m[1].startsWith("data:")) problem("CSS loads " + m[1].slice(0, 100));
      }
      if (/@import/.test(rule.cssText)) problem("CSS @import: " + rule.cssText.slice(0, 100));
    }
  }
  out.media = doc.querySelectorAll("img, svg").length;
  for (const fig of doc.querySelectorAll("figure")) {
    const rec = { id: fig.id, items: [], caption: (fig.querySelector("figcaption") || {}).textContent || "" };
    out.figures.push(rec);
    for (const m of fig.querySelectorAll("img, svg")) {
      const r = m.getBoundingClientRect(), cs = win.getComputedStyle(m);
      // The size shown: the content box (the border box less its borders).
      const bw = parseFloat(cs.borderLeftWidth) + parseFloat(cs.borderRightWidth);
      const bh = parseFloat(cs.borderTopWidth) + parseFloat(cs.borderBottomWidth);
      const item = { tag: m.tagName.toLowerCase(), shownWidth: r.width - bw, shownHeight: r.height - bh,
                     borders: bw, column: fig.getBoundingClientRect().width,
                     display: cs.display, visibility: cs.visibility, opacity: cs.opacity };
      rec.items.push(item);
      if (item.tag === "img") {
        item.complete = m.complete;
        item.naturalWidth = m.naturalWidth;
        item.naturalHeight = m.naturalHeight;
        if (m.complete && m.naturalWidth > 0) {
          const shown = inkMap(m);
          item.inkFraction = shown.inkFraction;
          const link = Array.from(fig.querySelectorAll("a[href]")).find(a => /\.svg$/i.test(a.getAttribute("href")));
          if (link) {
            item.svg = link.href;
            pending++;
            const vector = new Image();
            vector.onload = () => {
              try {
                // The SVG at its own (print) size, and drawn at the PNG's pixel size to compare.
                item.svgWidth = vector.naturalWidth; item.svgHeight = vector.naturalHeight;
                const v = inkMap(vector, shown.w, shown.h);
                item.svgInkFraction = v.inkFraction;
                Object.assign(item, compare(shown.map, v.map));
              } catch (e) { problem(fig.id + ": comparing with its SVG: " + e); }
              pending--; finishIfDone();
            };
            vector.onerror = () => { problem(fig.id + ": its SVG " + link.href + " does not load"); pending--; finishIfDone(); };
            vector.src = link.href;
          }
        }
      } else {
        const b = m.getBBox();
        item.bboxWidth = b.width; item.bboxHeight = b.height;
        // An inline SVG's own size: its width and height attributes.
        item.naturalWidth = m.width.baseVal.value;
        item.naturalHeight = m.height.baseVal.value;
      }
    }
  }
}

document.getElementById("report").addEventListener("load", (ev) => {
  try { check(ev.target); } catch (e) { problem("wrapper exception: " + e); }
  finishIfDone();
});
publish();
</script>
</body></html>
"##;

fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("COXSWAIN_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let names = [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ];
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in names {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Some(candidate);
            }
        }
    }
    None
}

/// `file://` URL of an absolute path (percent-encoding what a URL path may not hold).
fn file_url(path: &Path) -> String {
    let mut url = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-_.~".contains(&b) {
            url.push(b as char);
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url
}

/// The report to check: `$COXSWAIN_REPORT_HTML`, or a fresh `coxswain reproduce` into `temp`.
fn report_path(temp: &Path) -> PathBuf {
    if let Some(p) = std::env::var_os("COXSWAIN_REPORT_HTML") {
        let p = PathBuf::from(p);
        assert!(
            p.is_file(),
            "COXSWAIN_REPORT_HTML={} is not a file",
            p.display()
        );
        return p;
    }
    let out = temp.join("reproduce");
    let started = Instant::now();
    let result = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("reproduce")
        .arg("--out")
        .arg(&out)
        .stdin(Stdio::null())
        .output()
        .expect("running coxswain reproduce");
    assert!(
        result.status.success(),
        "coxswain reproduce --out {} failed ({}):\n{}\n{}",
        out.display(),
        result.status,
        String::from_utf8_lossy(&result.stdout),
        String::from_utf8_lossy(&result.stderr)
    );
    eprintln!("coxswain reproduce took {:?}", started.elapsed());
    out.join("report.html")
}

/// Runs Chromium to completion (killing it, and the processes it started, after
/// [`CHROMIUM_TIMEOUT`]); returns (stdout, stderr).
fn run_chromium(chromium: &Path, profile: &Path, url: &str, logs: &Path) -> (String, String) {
    let stdout_path = logs.join("chromium-stdout.html");
    let stderr_path = logs.join("chromium-stderr.txt");
    let mut command = Command::new(chromium);
    command
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-dev-shm-usage",
            "--disable-quic",
            "--disable-extensions",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-default-apps",
            "--no-first-run",
            "--no-default-browser-check",
            "--mute-audio",
            "--hide-scrollbars",
            "--window-size=1400,1100",
            "--allow-file-access-from-files",
            "--enable-logging=stderr",
            "--log-level=0",
            "--virtual-time-budget=30000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&stdout_path).unwrap())
        .stderr(std::fs::File::create(&stderr_path).unwrap());
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        // Its own process group, so that a timeout can end the renderer and helpers too.
        command.process_group(0);
    }
    let mut child = command
        .spawn()
        .unwrap_or_else(|e| panic!("starting {}: {e}", chromium.display()));
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > CHROMIUM_TIMEOUT {
            #[cfg(unix)]
            {
                let _ = Command::new("kill")
                    .arg("-KILL")
                    .arg(format!("-{}", child.id()))
                    .status();
            }
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium did not finish within {CHROMIUM_TIMEOUT:?}; its stderr:\n{}",
                std::fs::read_to_string(&stderr_path).unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stdout = std::fs::read_to_string(&stdout_path).unwrap_or_default();
    let stderr = std::fs::read_to_string(&stderr_path).unwrap_or_default();
    assert!(
        status.success(),
        "chromium exited with {status}; stderr:\n{stderr}"
    );
    eprintln!("chromium took {:?}", started.elapsed());
    (stdout, stderr)
}

/// The JSON the wrapper wrote into `<pre id="result">`.
fn result_json(dom: &str) -> Value {
    let start = dom
        .find("<pre id=\"result\">")
        .unwrap_or_else(|| panic!("no result element in the dumped DOM:\n{dom}"));
    let rest = &dom[start + "<pre id=\"result\">".len()..];
    let end = rest.find("</pre>").expect("unterminated result element");
    let text = rest[..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&nbsp;", "\u{a0}")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("result is not JSON ({e}): {text}"))
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// The output of `coxswain compare scenarios/case1.toml --controllers CONTROLLERS` in `temp`:
/// the report and the figure stems written.
fn compare_report(temp: &Path, controllers: &str) -> (PathBuf, Vec<String>) {
    let out = temp.join("compare");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let result = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("compare")
        .arg(&scenario)
        .args(["--controllers", controllers, "--out"])
        .arg(&out)
        .stdin(Stdio::null())
        .output()
        .expect("running coxswain compare");
    assert!(
        result.status.success(),
        "coxswain compare failed ({}):\n{}",
        result.status,
        String::from_utf8_lossy(&result.stderr)
    );
    let mut stems: Vec<String> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "png").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    stems.sort_unstable();
    (out.join("report.html"), stems)
}

/// Chromium, or `None` when the browser tests are skipped: with `COXSWAIN_SKIP_BROWSER=1`, or
/// when no Chromium is found and `COXSWAIN_REQUIRE_BROWSER=1` is not set (`.ci/run` sets it, so
/// that CI never skips). The notice goes to the process's stderr directly, past the test
/// harness's capture, so that `cargo test` shows it.
fn chromium_or_skip() -> Option<PathBuf> {
    use std::io::Write as _;
    let notice = |text: &str| {
        let _ = writeln!(std::io::stderr(), "{text}");
    };
    if std::env::var("COXSWAIN_SKIP_BROWSER").as_deref() == Ok("1") {
        notice("SKIPPED: browser test (COXSWAIN_SKIP_BROWSER=1)");
        return None;
    }
    let found = find_chromium();
    let required = std::env::var("COXSWAIN_REQUIRE_BROWSER").as_deref() == Ok("1");
    match found {
        Some(path) => Some(path),
        None if required => panic!(
            "headless Chromium is required (COXSWAIN_REQUIRE_BROWSER=1) and was not found on \
             PATH (chromium, chromium-browser, google-chrome) nor in $COXSWAIN_CHROMIUM ({INSTALL})"
        ),
        None => {
            notice(&format!(
                "SKIPPED: browser test: chromium not found ({INSTALL} Set \
                 COXSWAIN_REQUIRE_BROWSER=1 to make this a failure; `bash .ci/run` installs it.)"
            ));
            None
        }
    }
}

/// How to get Chromium.
const INSTALL: &str = "install it with `apt-get install chromium` on Debian or Ubuntu, \
                       `dnf install chromium` on Fedora, `brew install --cask chromium` on macOS, \
                       or point $COXSWAIN_CHROMIUM at a Chrome or Chromium binary.";

#[test]
fn report_displays_in_chromium() {
    let Some(chromium) = chromium_or_skip() else {
        return;
    };
    let temp = tempfile::tempdir().unwrap();
    let report = report_path(temp.path());
    let result = open_in_chromium(&chromium, &report, temp.path());
    let counts = &result["counts"];
    assert!(
        counts["claims"].as_u64().unwrap_or(0) > 0,
        "no claims: {counts}"
    );
    let cases = counts["cases"].as_u64().unwrap_or(0);
    assert!(cases > 0, "no case sections: {counts}");
    assert_eq!(counts["metricsTables"].as_u64(), Some(cases), "{counts}");
    assert_eq!(counts["scenarios"].as_u64(), Some(cases), "{counts}");
    // Metric, unit, FT-ORDCL, FT-NN, ratio.
    assert!(
        counts["metricColumns"]
            .as_array()
            .unwrap()
            .iter()
            .all(|n| n == 5),
        "{counts}"
    );
    assert!(
        counts["metricRowCells"]
            .as_array()
            .unwrap()
            .iter()
            .all(|n| n == 5),
        "{counts}"
    );
    // The fourteen figures, then the Lyapunov figure of each case.
    let lyapunov = [1, 2].map(coxswain_cli::theory::figure::stem);
    let stems: Vec<&str> = STEMS
        .iter()
        .copied()
        .chain(lyapunov.iter().map(String::as_str))
        .collect();
    check_figures(&result, &stems, &report);
}

#[test]
fn compare_report_displays_in_chromium() {
    let Some(chromium) = chromium_or_skip() else {
        return;
    };
    // Three controllers, and the paper's two (whose figures this branch draws already).
    for (controllers, n) in [("ft-ordcl,ft-nn,pid", 3), ("ft-ordcl,ft-nn", 2)] {
        let temp = tempfile::tempdir().unwrap();
        let (report, stems) = compare_report(temp.path(), controllers);
        if n == 2 {
            assert!(!stems.is_empty(), "{controllers}: no figures written");
        }
        let result = open_in_chromium(&chromium, &report, temp.path());
        let counts = &result["counts"];
        assert_eq!(counts["claims"], 0, "{counts}");
        assert_eq!(counts["metricsTables"], 1, "{counts}");
        assert_eq!(counts["scenarios"], 1, "{counts}");
        assert_eq!(counts["controllers"], n, "{counts}");
        assert_eq!(counts["runs"], n, "{counts}");
        // Metric, unit, a column per controller, a ratio per controller after the first.
        let columns = 1 + 1 + n + (n - 1);
        assert_eq!(
            counts["metricColumns"],
            serde_json::json!([columns]),
            "{counts}"
        );
        let cells = counts["metricRowCells"].as_array().unwrap();
        assert_eq!(cells.len(), coxswain::metrics::METRICS.len(), "{counts}");
        assert!(cells.iter().all(|c| c == columns), "{counts}");
        let stems: Vec<&str> = stems.iter().map(String::as_str).collect();
        check_figures(&result, &stems, &report);
    }
}

#[test]
fn sweep_report_displays_in_chromium() {
    let Some(chromium) = chromium_or_skip() else {
        return;
    };
    let temp = tempfile::tempdir().unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let sweep = temp.path().join("small.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {:?}\nruns = 4\nseed = 5\n[base_overrides]\nduration = 20.0\n\
             metrics = {{ steady_window = 5.0, transient = 5.0 }}\n[vary]\n\
             disturbance_scale = {{ uniform = [0.5, 1.5] }}\n\
             m11 = {{ uniform = [-2.4e5, 2.4e5] }}\n[variants]\n\
             ft-ordcl = {{ scheme = \"ft-ordcl\" }}\nft-nn = {{ scheme = \"ft-nn\" }}\n",
            base.canonicalize().unwrap().display().to_string()
        ),
    )
    .unwrap();
    let out = temp.path().join("sweep");
    let result = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&out)
        .stdin(Stdio::null())
        .output()
        .expect("running coxswain sweep");
    assert!(
        result.status.success(),
        "coxswain sweep failed ({}):\n{}",
        result.status,
        String::from_utf8_lossy(&result.stderr)
    );
    let mut stems: Vec<String> = std::fs::read_dir(out.join("plots"))
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "svg").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    stems.sort_unstable();
    assert!(!stems.is_empty(), "no plots written");
    // m11 uniform on [-2.4e5, 2.4e5]: seed 5's run 3 draws a negative mass (its uniform is
    // 0.42), an invalid draw, so the report has its sections on why and where runs fail, and
    // each variant its two failure figures.
    assert!(
        stems.contains(&"fail-ft-ordcl-rate".to_string()),
        "{stems:?}"
    );
    let report = out.join("report.html");
    let result = open_in_chromium(&chromium, &report, temp.path());
    let counts = &result["counts"];
    assert_eq!(counts["claims"], 0, "{counts}");
    assert_eq!(counts["metricsTables"], 1, "{counts}");
    // Variant, failed, two columns per main metric (the completed runs' median [p5, p95], the
    // median over every run with the failed ones ranked worst); a row per variant.
    let columns = 2 + 2 * coxswain_studies::sweep::stats::MAIN_METRICS.len();
    assert_eq!(
        counts["metricColumns"],
        serde_json::json!([columns]),
        "{counts}"
    );
    assert_eq!(
        counts["metricRowCells"],
        serde_json::json!([columns, columns]),
        "{counts}"
    );
    let stems: Vec<&str> = stems.iter().map(String::as_str).collect();
    check_figures(&result, &stems, &report);
}

/// Opens `report` in Chromium through the wrapper page; checks that the page logged nothing
/// to the console, loads nothing from elsewhere, has no script and shows its version; returns
/// what the wrapper found.
fn open_in_chromium(chromium: &Path, report: &Path, temp: &Path) -> Value {
    let report = report.canonicalize().expect("the report's absolute path");
    let wrapper = temp.join("wrapper.html");
    std::fs::write(&wrapper, WRAPPER.replace("REPORT_URL", &file_url(&report))).unwrap();
    let profile = temp.join("profile");
    std::fs::create_dir_all(&profile).unwrap();

    let (dom, stderr) = run_chromium(chromium, &profile, &file_url(&wrapper), temp);
    let result = result_json(&dom);

    // Console: Chromium logs every console message of the pages as "...:CONSOLE...] "message",
    // source: URL (line)". The report has no script, so any message from a file page is a fault
    // (an uncaught error, a refused load, ...).
    let console: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("CONSOLE") || l.contains("Uncaught"))
        .collect();
    for line in &console {
        eprintln!("console: {line}");
    }
    let from_pages: Vec<&&str> = console
        .iter()
        .filter(|l| l.contains("source: file://") || l.contains("Uncaught"))
        .collect();
    assert!(
        from_pages.is_empty(),
        "the page logged to the console:\n{}",
        from_pages
            .iter()
            .map(|l| l.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );

    let status = result["status"].as_str().unwrap_or("");
    let problems: Vec<&str> = result["problems"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    assert!(
        problems.is_empty(),
        "problems found in the page: {problems:#?}"
    );
    assert_eq!(
        status, "done",
        "the wrapper page did not finish (did the report load?): {result:#}"
    );
    let counts = &result["counts"];
    assert_eq!(counts["scripts"], 0, "the report has scripts: {counts}");
    assert!(
        counts["version"].as_str().is_some_and(|v| !v.is_empty()),
        "no version shown: {counts}"
    );
    eprintln!("{} console lines", console.len());
    result
}

/// Checks that the report's figures are exactly `stems`, each displayed at a visible size, its
/// image loaded at its natural size, inked, and like its SVG.
fn check_figures(result: &Value, stems: &[&str], report: &Path) {
    // Every figure is there and displayed.
    let figures = result["figures"].as_array().expect("figures");
    let ids: Vec<&str> = figures.iter().filter_map(|f| f["id"].as_str()).collect();
    let mut sorted = ids.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, stems, "the report's figures");
    let mut media = 0;
    for fig in figures {
        let id = fig["id"].as_str().unwrap();
        let items = fig["items"].as_array().unwrap();
        assert!(!items.is_empty(), "{id}: no <img> or <svg>");
        assert!(
            fig["caption"].as_str().is_some_and(|c| c.len() > 60),
            "{id}: no caption"
        );
        for item in items {
            media += 1;
            assert!(
                num(item, "shownWidth") > 100.0 && num(item, "shownHeight") > 50.0,
                "{id}: not displayed at a visible size: {item}"
            );
            assert_ne!(item["display"], "none", "{id}: {item}");
            assert_eq!(item["visibility"], "visible", "{id}: {item}");
            assert_ne!(item["opacity"], "0", "{id}: {item}");
            // A figure fills its column, up to one pixel of its PNG per CSS pixel (twice its
            // print size: 3.5 in is 336 CSS pixels, its PNG 672 pixels wide), never blown up
            // beyond that, and keeps its shape. An inline SVG's natural size is its print size.
            assert!(
                num(item, "naturalWidth") >= 300.0 && num(item, "naturalHeight") >= 200.0,
                "{id}: no (or a tiny) natural size: {item}"
            );
            let pixels = if item["tag"] == "img" { 1.0 } else { 2.0 } * num(item, "naturalWidth");
            let room = num(item, "column") - num(item, "borders");
            let expect = room.min(pixels);
            assert!(
                (num(item, "shownWidth") - expect).abs() < 1.0,
                "{id}: shown {} wide, not the column's {room} (at most {pixels}): {item}",
                num(item, "shownWidth")
            );
            let shape = |w: &str, h: &str| num(item, h) / num(item, w);
            assert!(
                (shape("shownWidth", "shownHeight") - shape("naturalWidth", "naturalHeight")).abs()
                    < 0.01,
                "{id}: not displayed in its shape: {item}"
            );
            if item["tag"] == "img" {
                assert_eq!(item["complete"], true, "{id}: image not loaded: {item}");
                // A figure, not a blank: some ink, but not a black page.
                let ink = num(item, "inkFraction");
                assert!(
                    (0.01..0.6).contains(&ink),
                    "{id}: ink fraction {ink}: {item}"
                );
                // The SVG beside it looks the same.
                if item.get("svg").is_some() {
                    // The PNG has two pixels per CSS pixel of its SVG.
                    assert_eq!(
                        2.0 * num(item, "svgWidth"),
                        num(item, "naturalWidth"),
                        "{id}: {item}"
                    );
                    assert_eq!(
                        2.0 * num(item, "svgHeight"),
                        num(item, "naturalHeight"),
                        "{id}: {item}"
                    );
                    let corr = num(item, "correlation");
                    let diff = num(item, "meanAbsDiff");
                    eprintln!("{id}: PNG vs SVG correlation {corr:.4}, mean |Δink| {diff:.4}");
                    assert!(
                        corr > 0.98 && diff < 0.01,
                        "{id}: the PNG and the SVG differ: {item}"
                    );
                }
            } else {
                assert!(
                    num(item, "bboxWidth") > 0.0 && num(item, "bboxHeight") > 0.0,
                    "{id}: empty SVG: {item}"
                );
            }
        }
    }
    assert_eq!(
        result["media"].as_u64(),
        Some(media),
        "images outside figures"
    );
    eprintln!(
        "{} figures displayed from {}",
        figures.len(),
        report.display()
    );
}
