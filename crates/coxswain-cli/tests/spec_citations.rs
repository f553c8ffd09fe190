//! Every section of a specification that the code or the guide cites is a section of a page of
//! the repository.
//!
//! The sources (`crates/*/{src,tests,benches}/**/*.rs`, `fuzz/fuzz_targets/*.rs`), the guide
//! (`docs/*.md`, the spec pages included: they cite one another) and the top-level pages
//! (`README.md`, `ARCHITECTURE.md`, `CONTRIBUTING.md`, `CHANGELOG.md`) cite the specifications
//! as `SPEC §N`, `WORLD §N[.M]`, `CONTROL §N` and `BOATS §N.M`, also as ranges (`SPEC §5–9`,
//! `SPEC §10–§11`) and lists (`WORLD §7, §8`, `WORLD §7/§8`, `SPEC §1 and §9`). Each prefix
//! has its page:
//!
//! | prefix | page |
//! |---|---|
//! | `SPEC` | `docs/spec.md` |
//! | `WORLD` | `docs/spec-world.md` |
//! | `CONTROL` | `docs/spec-control.md` |
//! | `BOATS` | `docs/spec-boats.md` |
//!
//! and a cited section is a heading of that page numbered so (`## 7. Wind`, `### 1.2 CyberShip
//! II`, `## 1.2 Cross-flow drag`: the number first, with or without a trailing dot). A citation
//! with no such heading fails the test, named by file, line and section. Text only: nothing is
//! built or run.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The specifications' prefixes and their pages, relative to the repository's root.
const PAGES: [(&str, &str); 4] = [
    ("SPEC", "docs/spec.md"),
    ("WORLD", "docs/spec-world.md"),
    ("CONTROL", "docs/spec-control.md"),
    ("BOATS", "docs/spec-boats.md"),
];

/// This file: its planted citations are the unit tests' input, not citations.
const THIS_FILE: &str = "crates/coxswain-cli/tests/spec_citations.rs";

/// One cited section: where, which specification, which section (`"7"`, `"1.2"`).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Citation {
    line: usize,
    prefix: &'static str,
    section: String,
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A section number at the start of `s`: digits, optionally `.` and digits (a dot not followed
/// by a digit ends the sentence, not the number). Returns the number and the bytes it took.
fn number(s: &str) -> Option<(String, usize)> {
    let b = s.as_bytes();
    let digits = |from: usize| b[from..].iter().take_while(|c| c.is_ascii_digit()).count();
    let n = digits(0);
    if n == 0 {
        return None;
    }
    let mut end = n;
    if b.get(end) == Some(&b'.') {
        let m = digits(end + 1);
        if m > 0 {
            end += 1 + m;
        }
    }
    Some((s[..end].to_string(), end))
}

/// The sections from `a` to `b`: every whole section between two whole sections, every
/// subsection between two subsections of one section, else the two ends.
fn range(a: &str, b: &str) -> Vec<String> {
    let split = |s: &str| -> Option<(u32, Option<u32>)> {
        match s.split_once('.') {
            None => Some((s.parse().ok()?, None)),
            Some((major, minor)) => Some((major.parse().ok()?, Some(minor.parse().ok()?))),
        }
    };
    match (split(a), split(b)) {
        (Some((x, None)), Some((y, None))) if x <= y => (x..=y).map(|n| n.to_string()).collect(),
        (Some((x, Some(i))), Some((y, Some(j)))) if x == y && i <= j => {
            (i..=j).map(|m| format!("{x}.{m}")).collect()
        }
        _ => vec![a.to_string(), b.to_string()],
    }
}

/// After a cited section, the next one of the same list: `, §N`, `/§N`, ` and §N`, ` or §N`.
/// Returns the bytes up to (not including) its `§`.
fn list_separator(s: &str) -> Option<usize> {
    let rest = s.trim_start();
    let rest = [",", "/", "&", "and ", "or "]
        .iter()
        .find_map(|sep| rest.strip_prefix(sep))?
        .trim_start();
    // ", and §N"
    let rest = rest.strip_prefix("and ").map_or(rest, str::trim_start);
    let digit = rest
        .strip_prefix('§')?
        .starts_with(|c: char| c.is_ascii_digit());
    digit.then_some(s.len() - rest.len())
}

/// Every citation of `text`, by line (1-based).
fn citations(text: &str) -> Vec<Citation> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        for (prefix, _) in PAGES {
            let marker = format!("{prefix} §");
            let mut from = 0;
            while let Some(at) = line[from..].find(&marker) {
                let start = from + at;
                from = start + marker.len();
                let word_before = line[..start]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || c == '_');
                if word_before {
                    continue;
                }
                let mut pos = from;
                while let Some((first, len)) = number(&line[pos..]) {
                    pos += len;
                    let rest = &line[pos..];
                    let dash = ["–", "-", "—"].iter().find_map(|d| rest.strip_prefix(d));
                    let end = dash.and_then(|r| {
                        let r2 = r.strip_prefix('§').unwrap_or(r);
                        number(r2).map(|(n, l)| (n, rest.len() - r2.len() + l))
                    });
                    let sections = match end {
                        Some((last, l)) => {
                            pos += l;
                            range(&first, &last)
                        }
                        None => vec![first],
                    };
                    out.extend(sections.into_iter().map(|section| Citation {
                        line: i + 1,
                        prefix,
                        section,
                    }));
                    match list_separator(&line[pos..]) {
                        Some(l) => pos += l + '§'.len_utf8(),
                        None => break,
                    }
                }
                from = pos.max(from);
            }
        }
    }
    out
}

/// The section numbers of a page's headings (`## 7. Wind` → `7`, `### 1.2 X` → `1.2`), outside
/// fenced code blocks.
fn headings(md: &str) -> BTreeSet<String> {
    let mut fenced = false;
    let mut out = BTreeSet::new();
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let hashes = line.bytes().take_while(|&c| c == b'#').count();
        if hashes == 0 || hashes > 6 {
            continue;
        }
        let Some(title) = line[hashes..].strip_prefix(' ') else {
            continue;
        };
        let title = title.trim_start();
        let token = title.split_whitespace().next().unwrap_or("");
        let token = token.strip_suffix('.').unwrap_or(token);
        let mut parts = token.split('.');
        if !token.is_empty()
            && parts.all(|p| !p.is_empty() && p.bytes().all(|c| c.is_ascii_digit()))
        {
            out.insert(token.to_string());
        }
    }
    out
}

/// Each citation of `files` (name, text) that its page (prefix → its headings) does not have:
/// one line each, `file:line: PREFIX §N: page has no heading numbered N`.
fn missing(
    files: &[(String, String)],
    pages: &[(&'static str, &str, BTreeSet<String>)],
) -> Vec<String> {
    let mut out = Vec::new();
    for (name, text) in files {
        for c in citations(text) {
            let (_, page, sections) = pages
                .iter()
                .find(|(p, _, _)| *p == c.prefix)
                .expect("every prefix has a page");
            if !sections.contains(&c.section) {
                out.push(format!(
                    "{name}:{}: {} §{}: {page} has no heading numbered {}",
                    c.line, c.prefix, c.section, c.section
                ));
            }
        }
    }
    out
}

/// The `.rs` files under `dir`, recursively, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every file scanned, as (path relative to the root, text).
fn scanned() -> Vec<(String, String)> {
    let root = root();
    let mut paths = Vec::new();
    let mut crates: Vec<PathBuf> = fs::read_dir(root.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    crates.sort();
    for krate in crates {
        for dir in ["src", "tests", "benches"] {
            rust_files(&krate.join(dir), &mut paths);
        }
    }
    rust_files(&root.join("fuzz/fuzz_targets"), &mut paths);
    let mut docs: Vec<PathBuf> = fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    paths.extend(docs);
    for top in [
        "README.md",
        "ARCHITECTURE.md",
        "CONTRIBUTING.md",
        "CHANGELOG.md",
    ] {
        paths.push(root.join(top));
    }
    paths
        .into_iter()
        .filter_map(|p| {
            let name = p
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            (name != THIS_FILE).then(|| (name, fs::read_to_string(&p).unwrap()))
        })
        .collect()
}

#[test]
fn every_cited_section_is_a_heading_of_its_page() {
    let root = root();
    let pages: Vec<(&'static str, &str, BTreeSet<String>)> = PAGES
        .iter()
        .map(|&(prefix, page)| {
            let text = fs::read_to_string(root.join(page))
                .unwrap_or_else(|e| panic!("{page} (the page of {prefix}): {e}"));
            (prefix, page, headings(&text))
        })
        .collect();
    let files = scanned();
    let problems = missing(&files, &pages);
    assert!(
        problems.is_empty(),
        "{} cited section(s) no spec page has:\n{}",
        problems.len(),
        problems.join("\n")
    );
    // Not vacuous: the library's sources cite every one of the four specifications.
    let cited: BTreeSet<&str> = files
        .iter()
        .filter(|(name, _)| name.starts_with("crates/coxswain/src/"))
        .flat_map(|(_, text)| citations(text))
        .map(|c| c.prefix)
        .collect();
    assert_eq!(cited, PAGES.iter().map(|(p, _)| *p).collect());
}

#[test]
fn a_planted_citation_without_a_section_is_reported() {
    let page = headings("# WORLD\n\n## 1. Vessels\n\n### 1.2 CyberShip II\n\n## 7. Wind\n");
    let control = headings("## 1. Anti-windup\n## 2. Filter\n");
    let spec = headings("## 10. Figures\n## 11. Behaviour\n");
    let boats = headings("## 1.2 Cross-flow drag\n");
    let pages = [
        ("SPEC", "docs/spec.md", spec),
        ("WORLD", "docs/spec-world.md", page),
        ("CONTROL", "docs/spec-control.md", control),
        ("BOATS", "docs/spec-boats.md", boats),
    ];
    let planted = "//! Wind (WORLD §7).\n//! Waves (WORLD §7, §8); as SPEC §10–§11 and BOATS §1.2 say\n\
                   //! the filter (CONTROL §1–3).\n";
    let files = [("planted.rs".to_string(), planted.to_string())];
    assert_eq!(
        missing(&files, &pages),
        [
            "planted.rs:2: WORLD §8: docs/spec-world.md has no heading numbered 8",
            "planted.rs:3: CONTROL §3: docs/spec-control.md has no heading numbered 3",
        ]
    );
}

#[test]
fn the_forms_the_code_writes_are_read() {
    let sections = |text: &str| -> Vec<String> {
        citations(text)
            .into_iter()
            .map(|c| format!("{} {}", c.prefix, c.section))
            .collect()
    };
    assert_eq!(sections("WORLD §7, §8)"), ["WORLD 7", "WORLD 8"]);
    assert_eq!(sections("WORLD §7/§8"), ["WORLD 7", "WORLD 8"]);
    assert_eq!(sections("SPEC §1 and §9."), ["SPEC 1", "SPEC 9"]);
    assert_eq!(
        sections("SPEC §10–11, §13"),
        ["SPEC 10", "SPEC 11", "SPEC 13"]
    );
    assert_eq!(sections("SPEC §8–9"), ["SPEC 8", "SPEC 9"]);
    assert_eq!(
        sections("CONTROL §1–4"),
        ["CONTROL 1", "CONTROL 2", "CONTROL 3", "CONTROL 4"]
    );
    assert_eq!(
        sections("WORLD §1.2, §2, §6): x"),
        ["WORLD 1.2", "WORLD 2", "WORLD 6"]
    );
    // A list ends where the next item is not a section of the same specification.
    assert_eq!(sections("(SPEC §1, WORLD §1.1)"), ["SPEC 1", "WORLD 1.1"]);
    assert_eq!(sections("SPEC §1, equations (1a)"), ["SPEC 1"]);
    // A sentence's full stop is not a subsection; another book's section is not a citation.
    assert_eq!(sections("as in BOATS §1.2. Fossen 2021 §13"), ["BOATS 1.2"]);
    assert_eq!(sections("MYSPEC §3"), Vec::<String>::new());
    assert_eq!(
        headings("## 7. Wind\n### 1.2 CyberShip II\n```\n## 9. fenced\n```\n## Typos\n"),
        ["1.2", "7"].iter().map(|s| s.to_string()).collect()
    );
}
