//! The guide (`docs/`, built as an mdBook from `docs/book.toml` and `docs/SUMMARY.md`) and the
//! README hold together:
//!
//! - every relative link of `docs/*.md`, `README.md`, `CONTRIBUTING.md` and `ARCHITECTURE.md`
//!   names a file of the repository, and every `#fragment` a heading of its target (slugs as
//!   GitHub and mdBook make them: lower case, letters, digits, `-` and `_` kept, spaces to `-`,
//!   everything else dropped; a repeated heading gets `-1`, `-2`, …);
//! - no page of `docs/` includes another (`{{#include …}}`): each topic has one page, and the
//!   book shows no text twice;
//! - `docs/SUMMARY.md` lists every page of `docs/` exactly once, and nothing else;
//! - every code block of a page that rustdoc runs (`docs/library.md`,
//!   `docs/tutorial-controller.md`: the `*Doctests` items of `crates/coxswain/src/lib.rs`) is
//!   fenced with its language (```` ```text ````, ```` ```sh ````, …), none indented, so that
//!   rustdoc compiles only their ```` ```rust ```` blocks;
//! - in every ```` ```sh ```` or ```` ```console ```` block, each line that starts with
//!   `coxswain ` or `cargo run --release -- ` is a command line the CLI accepts (its clap
//!   definition, `coxswain_cli::cli::Cli`) whose input files pass the command's own checks
//!   (nothing runs), and every path such a block names under
//!   `scenarios/`, `sweeps/`, `tune/`, `vessels/`, `examples/` or `crates/` exists. A synopsis
//!   with placeholders (`SCENARIO.toml`, `DIR`, `[--flag]`) is fenced ```` ```text ```` and is
//!   not parsed;
//! - every ```` ```toml ```` block is a file the CLI reads without a problem, by the reader of
//!   its kind: a tune file (it has `train_runs`; `base` relative to `tune/`), a sweep file (it
//!   has `runs`; relative to `sweeps/`), an envelope file (it has `sweep`; relative to
//!   `sweeps/`), a controller file (`scheme` at its top level, applied
//!   to `scenarios/case1.toml` as `compare --controllers NAME=FILE` does) or a scenario. A
//!   fragment that is none of these is fenced ```` ```toml fragment ````.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Component, Path, PathBuf};

use clap::Parser;
use coxswain_cli::cli::{Cli, Command};
use coxswain_studies::compare::Entry;
use coxswain_studies::envelope::Envelope;
use coxswain_studies::scenario;
use coxswain_studies::sweep::Sweep;
use coxswain_studies::tune::Tune;
use pulldown_cmark::{CodeBlockKind, Event, Options, Parser as Md, Tag, TagEnd};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The repository-relative path of `path` with `.` and `..` resolved; None if it leaves the
/// repository.
fn normalise(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::Normal(p) => out.push(p),
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(out)
}

/// The pages of `docs/` (repository-relative), SUMMARY.md excepted.
fn docs_pages() -> Vec<PathBuf> {
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".md") && n != "SUMMARY.md")
        .map(|n| PathBuf::from("docs").join(n))
        .collect();
    pages.sort();
    pages
}

/// Every page whose links are checked.
fn linked_pages() -> Vec<PathBuf> {
    let mut pages = docs_pages();
    pages.push("docs/SUMMARY.md".into());
    for top in ["README.md", "CONTRIBUTING.md", "ARCHITECTURE.md"] {
        pages.push(top.into());
    }
    pages
}

fn read(page: &Path) -> String {
    std::fs::read_to_string(root().join(page)).unwrap_or_else(|e| panic!("{}: {e}", page.display()))
}

fn options() -> Options {
    Options::ENABLE_TABLES
        | Options::ENABLE_FOOTNOTES
        | Options::ENABLE_STRIKETHROUGH
        | Options::ENABLE_TASKLISTS
}

#[test]
fn no_page_includes_another() {
    let mut problems = Vec::new();
    for page in docs_pages() {
        for (n, line) in read(&page).lines().enumerate() {
            if line.contains("{{#include") || line.contains("{{#rustdoc_include") {
                problems.push(format!(
                    "{}:{}: `{}`: a page links to the page that owns a topic, never includes it",
                    page.display(),
                    n + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// A heading's anchor, as GitHub and mdBook derive it from the heading's text.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of every heading of `md`, a repeated one numbered as GitHub and mdBook do.
fn anchors(md: &str) -> BTreeSet<String> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = BTreeSet::new();
    let mut heading: Option<String> = None;
    for event in Md::new_ext(md, options()) {
        match event {
            Event::Start(Tag::Heading { .. }) => heading = Some(String::new()),
            Event::Text(t) | Event::Code(t) => {
                if let Some(h) = heading.as_mut() {
                    h.push_str(&t);
                }
            }
            Event::End(TagEnd::Heading(_)) => {
                let base = slug(&heading.take().unwrap());
                let n = seen.entry(base.clone()).or_insert(0);
                out.insert(if *n == 0 {
                    base.clone()
                } else {
                    format!("{base}-{n}")
                });
                *n += 1;
            }
            _ => {}
        }
    }
    out
}

/// Every link and image destination of `md`.
fn links(md: &str) -> Vec<String> {
    Md::new_ext(md, options())
        .filter_map(|e| match e {
            Event::Start(Tag::Link { dest_url, .. })
            | Event::Start(Tag::Image { dest_url, .. }) => Some(dest_url.to_string()),
            _ => None,
        })
        .collect()
}

#[test]
fn every_relative_link_and_fragment_resolves() {
    let mut problems = Vec::new();
    let mut anchor_cache: BTreeMap<PathBuf, BTreeSet<String>> = BTreeMap::new();
    let mut checked = 0;
    for page in linked_pages() {
        let text = read(&page);
        for dest in links(&text) {
            if dest.contains("://") || dest.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let (path, fragment) = match dest.split_once('#') {
                Some((p, f)) => (p, Some(f)),
                None => (dest.as_str(), None),
            };
            let target = if path.is_empty() {
                Some(page.clone())
            } else {
                normalise(&page.parent().unwrap().join(path))
            };
            let Some(target) = target.filter(|t| root().join(t).exists()) else {
                problems.push(format!("{}: link `{dest}`: no such file", page.display()));
                continue;
            };
            let Some(fragment) = fragment else { continue };
            if target.extension().is_none_or(|e| e != "md") {
                continue; // a line anchor of a source file, which no page defines
            }
            let known = anchor_cache
                .entry(target.clone())
                .or_insert_with(|| anchors(&read(&target)));
            if !known.contains(fragment) {
                problems.push(format!(
                    "{}: link `{dest}`: {} has no heading with the anchor #{fragment}",
                    page.display(),
                    target.display()
                ));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{} broken links:\n{}",
        problems.len(),
        problems.join("\n")
    );
    // SUMMARY.md's 31 chapters and the README's 40 relative links (its two images among them)
    // alone make 71: the walk saw every page.
    assert!(checked >= 71, "only {checked} relative links found");
}

#[test]
fn the_summary_lists_every_page_once() {
    let summary = read(Path::new("docs/SUMMARY.md"));
    let mut listed: BTreeMap<PathBuf, usize> = BTreeMap::new();
    for dest in links(&summary) {
        let page = normalise(&Path::new("docs").join(&dest)).unwrap();
        *listed.entry(page).or_insert(0) += 1;
    }
    let pages: BTreeSet<PathBuf> = docs_pages().into_iter().collect();
    let mut problems = Vec::new();
    for page in &pages {
        match listed.get(page) {
            None => problems.push(format!("{} is not in docs/SUMMARY.md", page.display())),
            Some(&n) if n > 1 => problems.push(format!(
                "{} is listed {n} times in docs/SUMMARY.md",
                page.display()
            )),
            _ => {}
        }
    }
    for page in listed.keys().filter(|p| !pages.contains(*p)) {
        problems.push(format!(
            "docs/SUMMARY.md lists {}, not a page of docs/",
            page.display()
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Every code block of `page`: its info string and its text.
fn code_blocks(page: &Path, problems: &mut Vec<String>) -> Vec<(String, String)> {
    let text = read(page);
    let mut out = Vec::new();
    let mut current: Option<(String, String)> = None;
    for event in Md::new_ext(&text, options()) {
        match event {
            Event::Start(Tag::CodeBlock(kind)) => {
                let info = match kind {
                    CodeBlockKind::Fenced(info) => info.to_string(),
                    CodeBlockKind::Indented => {
                        problems.push(format!("{}: an indented code block", page.display()));
                        String::new()
                    }
                };
                current = Some((info, String::new()));
            }
            Event::Text(t) => {
                if let Some((_, body)) = current.as_mut() {
                    body.push_str(&t);
                }
            }
            Event::End(TagEnd::CodeBlock) => out.push(current.take().unwrap()),
            _ => {}
        }
    }
    out
}

/// The pages whose code blocks rustdoc runs (the `include_str!` of `crates/coxswain/src/lib.rs`):
/// there a block without a language, or an indented one, would be compiled as Rust.
fn doctested_pages() -> BTreeSet<PathBuf> {
    let lib = read(Path::new("crates/coxswain/src/lib.rs"));
    lib.split("include_str!(\"")
        .skip(1)
        .filter_map(|rest| rest.split_once('"'))
        .filter_map(|(path, _)| normalise(&Path::new("crates/coxswain/src").join(path)))
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .filter(|p| !p.starts_with("crates"))
        .collect()
}

/// A shell line's words (quotes removed), up to a comment, pipe, redirection or `&&`.
fn shell_words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut quote: Option<char> = None;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.get_or_insert_default().push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                word.get_or_insert_default();
            }
            (None, c) if c.is_whitespace() => words.extend(word.take()),
            (None, '#') if word.is_none() => break,
            (None, c) => word.get_or_insert_default().push(c),
        }
    }
    words.extend(word);
    let end = words
        .iter()
        .position(|w| ["|", "||", "&&", ";", ">", "2>", ">>", "&"].contains(&w.as_str()))
        .unwrap_or(words.len());
    words.truncate(end);
    words
}

/// The repository paths a shell word names (`scenarios/…`, `A=scenarios/…`, lists).
fn named_paths(word: &str) -> Vec<String> {
    const DIRS: [&str; 6] = [
        "scenarios/",
        "sweeps/",
        "tune/",
        "vessels/",
        "examples/",
        "crates/",
    ];
    word.split([',', '='])
        .map(|p| p.trim_start_matches("./"))
        .map(|p| p.split('[').next().unwrap())
        .filter(|p| DIRS.iter().any(|d| p.starts_with(d)))
        .map(str::to_string)
        .collect()
}

/// What the command's own input checks say of the files it names (paths from the repository's
/// root, as the guide's commands are run): the scenario, tune and sweep files read and check,
/// `--controller` and every `--controllers` item is a scheme or a controller file that applies.
/// Nothing runs and nothing is written.
fn input_problems(command: &Command) -> Vec<String> {
    let root = root();
    let load = |path: &Path| scenario::load(&root.join(path));
    let file = |path: &Path| path.display().to_string();
    let mut problems = Vec::new();
    match command {
        Command::Run {
            scenario,
            controller,
            ..
        } => match (load(scenario), controller) {
            (Err(e), _) => problems.push(e.to_string()),
            (Ok(s), Some(scheme)) => {
                if let Err(e) = Entry::scheme(&s, scheme, &file(scenario)) {
                    problems.push(e.message);
                }
            }
            (Ok(_), None) => {}
        },
        Command::Check { scenarios } => {
            for path in scenarios {
                let tune = std::fs::read_to_string(root.join(path)).is_ok_and(|t| {
                    t.parse::<toml::Table>()
                        .is_ok_and(|t| t.contains_key("train_runs"))
                });
                let result = if tune {
                    Tune::load(&root.join(path))
                        .map(drop)
                        .map_err(|e| e.to_string())
                } else {
                    load(path).map(drop).map_err(|e| e.to_string())
                };
                problems.extend(result.err());
            }
        }
        Command::Compare(args) => match load(&args.scenario) {
            Err(e) => problems.push(e.to_string()),
            Ok(s) => {
                for spec in &args.controllers {
                    let spec = match spec.split_once('=') {
                        Some((label, path)) => format!("{label}={}", root.join(path).display()),
                        None => spec.clone(),
                    };
                    if let Err(e) = Entry::parse(&spec, &s, &file(&args.scenario)) {
                        problems.push(e.message);
                    }
                }
            }
        },
        Command::Sweep(args) => problems.extend(
            Sweep::load(&root.join(&args.sweep))
                .err()
                .map(|e| e.to_string()),
        ),
        Command::Tune(args) => problems.extend(
            Tune::load(&root.join(&args.tune))
                .err()
                .map(|e| e.to_string()),
        ),
        Command::Envelope(args) => problems.extend(
            Envelope::load(&root.join(&args.envelope))
                .err()
                .map(|e| e.to_string()),
        ),
        // Their inputs are what other commands write, or nothing.
        Command::Reproduce { .. } | Command::Merge(_) => {}
    }
    problems
}

#[test]
fn code_blocks_name_their_language_and_commands_parse() {
    let mut problems = Vec::new();
    let mut commands = 0;
    let doctested = doctested_pages();
    // The pages rustdoc runs: the library's page and the tutorial at least.
    assert!(doctested.len() >= 2, "{doctested:?}");
    let mut pages = docs_pages();
    pages.push("README.md".into());
    for page in pages {
        let mut indented = Vec::new();
        let blocks = code_blocks(&page, &mut indented);
        if doctested.contains(&page) {
            problems.extend(indented);
        }
        for (info, body) in blocks {
            let lang = info.split([' ', ',']).next().unwrap_or("");
            if lang.is_empty() && doctested.contains(&page) {
                let first = body.lines().next().unwrap_or("");
                problems.push(format!(
                    "{}: a code block without a language (```text, ```sh, ```toml, …): `{first}`",
                    page.display()
                ));
                continue;
            }
            if lang != "sh" && lang != "console" {
                continue;
            }
            let joined = body.replace("\\\n", " ");
            for line in joined.lines() {
                let line = line.trim();
                let line = if lang == "console" {
                    match line.strip_prefix("$ ") {
                        Some(l) => l,
                        None => continue, // output
                    }
                } else {
                    line
                };
                let words = shell_words(line);
                for word in &words {
                    for path in named_paths(word) {
                        if !root().join(&path).exists() {
                            problems.push(format!(
                                "{}: `{line}` names {path}, which does not exist",
                                page.display()
                            ));
                        }
                    }
                }
                let args: Vec<String> = if line.starts_with("coxswain ") {
                    words
                } else if line.starts_with("cargo run --release -- ") {
                    std::iter::once("coxswain".to_string())
                        .chain(words.into_iter().skip(4))
                        .collect()
                } else {
                    continue;
                };
                commands += 1;
                match Cli::try_parse_from(&args) {
                    Ok(cli) => problems.extend(
                        input_problems(&cli.command)
                            .into_iter()
                            .map(|p| format!("{}: `{line}`: {p}", page.display())),
                    ),
                    Err(e) => {
                        let first = e.to_string().lines().next().unwrap_or("").to_string();
                        problems.push(format!("{}: `{line}`: {first}", page.display()));
                    }
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The README's and the guide's examples were found (getting started alone has four).
    assert!(commands >= 10, "only {commands} command lines found");
}

#[test]
fn the_checks_themselves() {
    // Slugs as GitHub makes them for headings of these pages.
    assert_eq!(slug("Metrics (SPEC §12)"), "metrics-spec-12");
    assert_eq!(
        slug("Sea: wind and waves (WORLD §7, §8)"),
        "sea-wind-and-waves-world-7-8"
    );
    assert_eq!(
        anchors("# A\n## `sweeps/sea.toml` (60 runs)\n## A\n"),
        ["a", "a-1", "sweepsseatoml-60-runs"]
            .map(String::from)
            .into()
    );
    assert_eq!(
        shell_words(r#"coxswain run "a b.toml" --out x   # comment | not a pipe"#),
        ["coxswain", "run", "a b.toml", "--out", "x"]
    );
    assert_eq!(
        named_paths("ft-ordcl,pid=scenarios/controllers/cs2-pid.toml"),
        ["scenarios/controllers/cs2-pid.toml"]
    );
    assert_eq!(
        named_paths("./crates/coxswain-py[gym]"),
        ["crates/coxswain-py"]
    );
    // The parser rejects what the CLI rejects: an unknown flag, a missing --out.
    assert!(Cli::try_parse_from(["coxswain", "run", "s.toml", "--out", "o"]).is_ok());
    assert!(Cli::try_parse_from(["coxswain", "run", "s.toml"]).is_err());
    assert!(Cli::try_parse_from(["coxswain", "run", "s.toml", "--out", "o", "--nope"]).is_err());
}

/// What the CLI's reader of its kind says of a ```` ```toml ```` block (see the module's doc):
/// the kind and every problem, or nothing.
fn toml_problems(block: &str, name: &str) -> (&'static str, Option<String>) {
    let table: toml::Table = match block.parse() {
        Ok(t) => t,
        Err(e) => return ("TOML", Some(e.to_string())),
    };
    let root = root();
    if table.contains_key("train_runs") {
        let e = Tune::from_str(block, name, "guide", &root.join("tune")).err();
        ("tune file", e.map(|e| e.to_string()))
    } else if table.contains_key("sweep") {
        let e = Envelope::from_str(block, name, "guide", &root.join("sweeps")).err();
        ("envelope file", e.map(|e| e.to_string()))
    } else if table.contains_key("runs") {
        let e = Sweep::from_str(block, name, "guide", &root.join("sweeps")).err();
        ("sweep file", e.map(|e| e.to_string()))
    } else if table.contains_key("scheme") {
        let case1 = root.join("scenarios/case1.toml");
        let scenario = scenario::load(&case1).unwrap();
        let file = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "book-{}-{}.toml",
            std::process::id(),
            name.replace(['/', ' '], "-")
        ));
        std::fs::write(&file, block).unwrap();
        let e = Entry::controller_file(&scenario, "guide", &file, "scenarios/case1.toml").err();
        std::fs::remove_file(&file).unwrap();
        ("controller file", e.map(|e| e.to_string()))
    } else {
        let e = scenario::from_str(block, name, "guide").err();
        ("scenario", e.map(|e| e.to_string()))
    }
}

#[test]
fn toml_blocks_are_files_the_cli_reads() {
    let mut problems = Vec::new();
    let mut kinds = BTreeSet::new();
    let mut pages = docs_pages();
    pages.push("README.md".into());
    for page in pages {
        let mut ignored = Vec::new();
        let blocks = code_blocks(&page, &mut ignored);
        for (n, (_, body)) in blocks.iter().filter(|(info, _)| info == "toml").enumerate() {
            let name = format!("{} toml block {}", page.display(), n + 1);
            let (kind, problem) = toml_problems(body, &name);
            kinds.insert(kind);
            if let Some(p) = problem {
                problems.push(format!("{name}, read as a {kind}:\n{p}"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // scenarios.md's scenario, comparing.md's controller file, sweeps.md's sweep file,
    // tune.md's tune file, envelope.md's envelope file.
    assert_eq!(
        kinds,
        [
            "controller file",
            "envelope file",
            "scenario",
            "sweep file",
            "tune file",
        ]
        .into(),
        "the guide's TOML examples"
    );
}
