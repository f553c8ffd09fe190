//! The workspace's Rust files as the house rules read them: their names, crates, module paths
//! and text with comments and literals blanked out.

use std::path::{Path, PathBuf};

/// One source file.
pub(crate) struct Source {
    /// The path relative to the workspace root, with `/`.
    pub(crate) name: String,
    /// Which crate (index of its `crates/*` directory).
    pub(crate) krate: usize,
    /// Its module path (empty for the crate root).
    pub(crate) module: Vec<String>,
    /// Its line count.
    pub(crate) lines: usize,
    /// Its text with comments and the contents of string and character literals blanked out.
    pub(crate) code: String,
}

/// Every `crates/*/src/**/*.rs` under `root`, in order of crate and path.
pub(crate) fn read_sources(root: &Path) -> Vec<Source> {
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("a crates/ directory")
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    crates.sort();
    let mut out = Vec::new();
    for (krate, dir) in crates.iter().enumerate() {
        let src = dir.join("src");
        let mut paths = Vec::new();
        walk(&src, &mut paths);
        paths.sort();
        for path in paths {
            let rel = path.strip_prefix(&src).unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            let name = workspace_name(root, &path);
            // A binary's root (`main.rs`, `bin/*.rs`) is a crate of its own: give it a module
            // path no library file has, so its `crate::` paths stay inside it.
            let binary = rel == Path::new("main.rs") || rel.starts_with("bin");
            let module = if binary {
                vec![format!("<binary {name}>")]
            } else {
                module_path(rel)
            };
            out.push(Source {
                name,
                krate,
                module,
                lines: text.lines().count(),
                code: blank_comments_and_strings(&text),
            });
        }
    }
    out
}

pub(crate) fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            walk(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `path`'s name relative to the workspace `root`, with `/` between its components.
fn workspace_name(root: &Path, path: &Path) -> String {
    path.strip_prefix(root)
        .unwrap()
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

/// `lib.rs` → `[]`, `a.rs` and `a/mod.rs` → `[a]`, `a/b.rs` → `[a, b]`.
pub(crate) fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    let stem = last.strip_suffix(".rs").unwrap();
    if !(stem == "mod" || (parts.is_empty() && stem == "lib")) {
        parts.push(stem.to_string());
    }
    parts
}

/// `text` with comments (nested block comments too) and the contents of string, raw string and
/// character literals replaced by spaces; line breaks are kept, so line numbers stay.
pub(crate) fn blank_comments_and_strings(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
                out.push(' ');
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if (c[i] == 'r' || (c[i] == 'b' && next == Some('r')))
            && (i == 0 || !ident(c[i - 1]))
            && {
                let mut j = i + if c[i] == 'b' { 2 } else { 1 };
                while c.get(j) == Some(&'#') {
                    j += 1;
                }
                c.get(j) == Some(&'"')
            }
        {
            // A raw string: r"…", r#"…"#, br"…".
            let mut j = i + if c[i] == 'b' { 2 } else { 1 };
            let mut hashes = 0;
            while c[j] == '#' {
                hashes += 1;
                j += 1;
            }
            for _ in i..=j {
                out.push(' ');
            }
            i = j + 1;
            while i < c.len() {
                if c[i] == '"' && (1..=hashes).all(|k| c.get(i + k) == Some(&'#')) {
                    for _ in 0..=hashes {
                        out.push(' ');
                    }
                    i += hashes + 1;
                    break;
                }
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '"' {
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c[i] == '\'' && next == Some('\\') {
            // An escaped character literal: '\n', '\'', '\u{..}'.
            out.push_str("  ");
            i += 2;
            while i < c.len() && c[i] != '\'' {
                out.push(' ');
                i += 1;
            }
            out.push(' ');
            i += 1;
        } else if c[i] == '\'' && c.get(i + 2) == Some(&'\'') {
            // A character literal 'x' (a lifetime 'a is left as it is).
            out.push_str("   ");
            i += 3;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// The Rust files outside the crates' `src/`: every `crates/*/{tests,benches,examples}/**/*.rs`
/// and `fuzz/fuzz_targets/*.rs` under `root`, as (name, text blanked by
/// [`blank_comments_and_strings`]), in order of name.
pub(crate) fn read_other_rust(root: &Path) -> Vec<(String, String)> {
    let mut dirs = vec![root.join("fuzz/fuzz_targets")];
    if let Ok(crates) = std::fs::read_dir(root.join("crates")) {
        for krate in crates {
            let krate = krate.unwrap().path();
            dirs.extend(["tests", "benches", "examples"].map(|d| krate.join(d)));
        }
    }
    let mut paths = Vec::new();
    for dir in dirs.iter().filter(|d| d.is_dir()) {
        walk(dir, &mut paths);
    }
    let mut out: Vec<(String, String)> = paths
        .iter()
        .map(|path| {
            let text = std::fs::read_to_string(path).unwrap();
            (
                workspace_name(root, path),
                blank_comments_and_strings(&text),
            )
        })
        .collect();
    out.sort();
    out
}
