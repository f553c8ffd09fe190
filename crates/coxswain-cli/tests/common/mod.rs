//! Helpers shared by the integration tests.

#![allow(dead_code)]

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

/// A GitHub-flavoured Markdown table as a renderer sees it: the header cells and each body
/// row's cells, as text (code spans without their backticks, `\|` as `|`).
#[derive(Debug, Clone, PartialEq)]
pub struct MdTable {
    /// The header row.
    pub header: Vec<String>,
    /// The body rows.
    pub rows: Vec<Vec<String>>,
}

/// Every table of `md`, parsed by pulldown-cmark with GFM tables enabled.
pub fn md_tables(md: &str) -> Vec<MdTable> {
    let mut tables = Vec::new();
    let mut current: Option<MdTable> = None;
    let mut row: Vec<String> = Vec::new();
    let mut cell: Option<String> = None;
    for event in Parser::new_ext(md, Options::ENABLE_TABLES) {
        match event {
            Event::Start(Tag::Table(_)) => {
                current = Some(MdTable {
                    header: Vec::new(),
                    rows: Vec::new(),
                })
            }
            Event::End(TagEnd::Table) => tables.extend(current.take()),
            Event::Start(Tag::TableHead | Tag::TableRow) => row.clear(),
            Event::End(TagEnd::TableHead) => {
                current.as_mut().unwrap().header = std::mem::take(&mut row)
            }
            Event::End(TagEnd::TableRow) => current
                .as_mut()
                .unwrap()
                .rows
                .push(std::mem::take(&mut row)),
            Event::Start(Tag::TableCell) => cell = Some(String::new()),
            Event::End(TagEnd::TableCell) => row.extend(cell.take()),
            Event::Text(t) | Event::Code(t) => {
                if let Some(c) = &mut cell {
                    c.push_str(&t);
                }
            }
            _ => {}
        }
    }
    tables
}

/// The cells of a raw table line, split at the pipes that are not escaped (what a reader of
/// the file sees; GFM drops a row's excess cells, so the parsed table alone would hide them).
pub fn raw_cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut cells = vec![String::new()];
    let mut escaped = false;
    for c in inner.chars() {
        match c {
            '|' if !escaped => cells.push(String::new()),
            _ => cells.last_mut().unwrap().push(c),
        }
        escaped = c == '\\' && !escaped;
    }
    cells.into_iter().map(|c| c.trim().to_owned()).collect()
}

/// Checks that every table line of `md` has `columns` cells, and returns its tables.
pub fn checked_md_tables(md: &str, columns: usize) -> Vec<MdTable> {
    for line in md.lines().filter(|l| l.starts_with('|')) {
        assert_eq!(raw_cells(line).len(), columns, "{line}");
    }
    let tables = md_tables(md);
    for t in &tables {
        assert_eq!(t.header.len(), columns, "{:?}", t.header);
        for r in &t.rows {
            assert_eq!(r.len(), columns, "{r:?}");
        }
    }
    tables
}

/// The pixels of a PNG file as RGBA (an RGB file gets opaque alpha).
pub fn decode_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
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

/// Checks every figure written into `figures`: each stem has an SVG that parses at the size
/// `figure_size` gives, a PNG of twice that size each way (`png_size`) holding exactly the pixels of that SVG rendered again (the same
/// renderer and embedded font), and a one-page PDF. Returns the stems, sorted.
pub fn check_figures(figures: &std::path::Path) -> Vec<String> {
    use coxswain_cli::figures::{figure_size, png_size, rasterize};
    let mut stems: Vec<String> = std::fs::read_dir(figures)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            name.strip_suffix(".svg").map(str::to_owned)
        })
        .collect();
    stems.sort();
    for stem in &stems {
        let size = figure_size(stem).unwrap_or_else(|| panic!("{stem}: no size"));
        let svg = std::fs::read_to_string(figures.join(format!("{stem}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{stem}: {e}"));
        assert_eq!(
            doc.root_element().attribute("width"),
            Some(size.0.to_string().as_str())
        );
        let (width, height, pixels) = decode_png(&figures.join(format!("{stem}.png")));
        assert_eq!((width, height), png_size(size), "{stem}");
        let again = rasterize(&svg).unwrap();
        assert!(
            again.data == pixels,
            "{stem}.png differs from {stem}.svg rendered again"
        );
        let pdf = lopdf::Document::load(figures.join(format!("{stem}.pdf")))
            .unwrap_or_else(|e| panic!("{stem}.pdf: {e}"));
        assert_eq!(pdf.get_pages().len(), 1, "{stem}.pdf");
    }
    stems
}

/// The `coxswain` binary the tests run.
pub const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

/// The repository's `scenarios/NAME.toml` cut to `duration` seconds (its `duration = 300.0`
/// line replaced), with `extra` TOML appended.
pub fn shipped_scenario(name: &str, duration: f64, extra: &str) -> String {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../scenarios/{name}.toml"));
    let text = std::fs::read_to_string(file).unwrap();
    let text = text.replace("duration = 300.0", &format!("duration = {duration:?}"));
    format!("{text}\n{extra}\n")
}

/// `coxswain run DIR/FILE --out DIR/out` of the scenario `text` written to `DIR/FILE`: the
/// process's output and the `--out` directory.
pub fn run_text(
    dir: &std::path::Path,
    file: &str,
    text: &str,
) -> (std::process::Output, std::path::PathBuf) {
    command_text(BIN, "run", dir, file, text)
}

/// `coxswain sweep DIR/FILE --out DIR/out` of the sweep file `text` written to `DIR/FILE`:
/// the process's output and the `--out` directory.
pub fn sweep_text(
    dir: &std::path::Path,
    file: &str,
    text: &str,
) -> (std::process::Output, std::path::PathBuf) {
    command_text(BIN, "sweep", dir, file, text)
}

/// `BIN COMMAND DIR/FILE --out DIR/out` of `text` written to `DIR/FILE`.
fn command_text(
    bin: &str,
    command: &str,
    dir: &std::path::Path,
    file: &str,
    text: &str,
) -> (std::process::Output, std::path::PathBuf) {
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    let out = dir.join("out");
    let o = std::process::Command::new(bin)
        .arg(command)
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    (o, out)
}

/// A CSV text's header and rows, each value parsed back from its shortest round-trip text.
pub fn csv_columns(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let names = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (names, rows)
}

/// A process's standard error, as text.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `text` as a scenario `bad.toml` in a fresh directory, with `files` (name, body) beside
/// it, through the binary `bin`; asserts exit 2 and that nothing was written, and returns the
/// problem lines (those naming the scenario file).
pub fn rejected_run(bin: &str, text: &str, files: &[(&str, &str)]) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    for (name, body) in files {
        std::fs::write(dir.path().join(name), body).unwrap();
    }
    let (o, out) = command_text(bin, "run", dir.path(), "bad.toml", text);
    let file = dir.path().join("bad.toml");
    let stderr = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "stderr: {stderr}");
    assert!(!out.exists(), "output written for bad input");
    let prefix = format!("error: {}: ", file.display());
    stderr
        .lines()
        .filter(|l| l.starts_with(&prefix))
        .map(str::to_string)
        .collect()
}

/// Asserts that one of `lines` contains every one of `parts`.
pub fn has_line(lines: &[String], parts: &[&str]) {
    assert!(
        lines.iter().any(|l| parts.iter().all(|p| l.contains(p))),
        "no line with {parts:?} in {lines:#?}"
    );
}
