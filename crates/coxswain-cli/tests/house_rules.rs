//! House rules of the workspace, checked on the text of every `crates/*/src/**/*.rs`:
//!
//! - no source file over [`MAX_LINES`] lines, but those listed in [`LONG_FILES`] (each of which
//!   must still be over the limit, so the list only shrinks);
//! - no cycle of references between two or more files;
//! - no `Result<_, String>`: an error is a type of its own (`thiserror`), whose `Display` may
//!   well be the same text.
//!
//! References are found textually, with comments and string literals blanked out. A reference
//! is a path that starts with `crate::`, `$crate::` or `super::`, in a `use` declaration or in
//! code. A module may always use its own submodules, so `self::` and bare paths are not
//! references (they still serve to follow re-exports). The module tree comes from the file
//! layout (`a.rs` or `a/mod.rs` is module `a`; inline `mod x { … }` blocks are followed); a
//! path names the file of its longest module prefix, and a name that file imports or
//! re-exports is followed to the file the item comes from. A `pub use` is a re-export, not a
//! use: it adds no reference of its own (a crate root re-exporting its modules, whose files
//! name the root's items, is no cycle). A name imported once (`use crate::a; a::f()`) counts
//! once, at the `use`.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// The longest a source file may be.
const MAX_LINES: usize = 800;

/// Source files allowed over [`MAX_LINES`] for now, with the reason; remove an entry as soon as
/// its file is split.
const LONG_FILES: &[(&str, &str)] = &[];

#[test]
fn the_workspace_follows_the_house_rules() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let long: Vec<&str> = LONG_FILES.iter().map(|(f, _)| *f).collect();
    let problems = check(&root, &long);
    assert!(
        problems.is_empty(),
        "house rules broken:\n{}",
        problems.join("\n")
    );
}

#[test]
fn a_planted_cycle_and_a_long_file_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("crates/demo/src");
    std::fs::create_dir_all(src.join("b")).unwrap();
    let write = |name: &str, text: &str| std::fs::write(src.join(name), text).unwrap();
    // a → b (a `use`), b → a (through the root's re-export of `A`, in code): a cycle.
    write(
        "lib.rs",
        "pub mod a;\npub mod b;\npub mod c;\npub mod long;\npub use crate::a::A;\npub struct Thing;\n",
    );
    write("a.rs", "use crate::b::B;\npub struct A(pub B);\n");
    write(
        "b/mod.rs",
        "pub mod inner;\npub struct B;\npub fn f(a: &crate::A) -> &crate::A { a }\n",
    );
    write("b/inner.rs", "use super::B;\n");
    // c names the root's items and the root re-exports nothing of c: no cycle. Comments and
    // strings do not count.
    write(
        "c.rs",
        "use crate::Thing;\n// crate::a::A\n/* crate::b::B */\nconst S: &str = \"crate::a::A\";\n\
         #[cfg(test)]\nmod tests {\n    use super::*;\n}\n",
    );
    let long = "pub fn g() -> Result<Vec<Option<u8>>, String> {\n    Ok(Vec::new())\n}\n\
                pub fn h() -> Result<String, std::io::Error> {\n    Ok(String::new())\n}\n";
    write("long.rs", &format!("{long}{}", "//\n".repeat(MAX_LINES)));
    let problems = check(dir.path(), &[]);
    let text = problems.join("\n");
    assert_eq!(problems.len(), 3, "{text}");
    for want in [
        "crates/demo/src/long.rs:1: Result<Vec<Option<u8>>, String>: make the error a type",
        "cycle between crates/demo/src/a.rs, crates/demo/src/b/mod.rs:",
        "crates/demo/src/a.rs:1 uses crate::b::B (crates/demo/src/b/mod.rs)",
        "crates/demo/src/b/mod.rs:3 uses crate::A (crates/demo/src/a.rs)",
        &format!(
            "crates/demo/src/long.rs: {} lines (at most {MAX_LINES})",
            MAX_LINES + 6
        ),
    ] {
        assert!(text.contains(want), "{want:?} not in\n{text}");
    }
    // An exception that is no longer needed is reported too.
    let problems = check(
        dir.path(),
        &["crates/demo/src/a.rs", "crates/demo/src/long.rs"],
    );
    assert!(
        problems
            .iter()
            .any(|p| p.starts_with("crates/demo/src/a.rs: 2 lines, listed as over")),
        "{problems:?}"
    );
    assert_eq!(problems.len(), 3, "{problems:?}");
}

/// Every broken rule under `root`, one line each (a cycle takes one line per reference in it);
/// `long_files` are allowed over [`MAX_LINES`].
fn check(root: &Path, long_files: &[&str]) -> Vec<String> {
    let files = read_sources(root);
    let mut problems = Vec::new();
    for f in &files {
        let listed = long_files.contains(&f.name.as_str());
        if f.lines > MAX_LINES && !listed {
            problems.push(format!(
                "{}: {} lines (at most {MAX_LINES})",
                f.name, f.lines
            ));
        } else if f.lines <= MAX_LINES && listed {
            problems.push(format!(
                "{}: {} lines, listed as over {MAX_LINES}: remove it from the list",
                f.name, f.lines
            ));
        }
    }
    for f in &files {
        for (line, written) in string_errors(&f.code) {
            problems.push(format!(
                "{}:{line}: {written}: make the error a type",
                f.name
            ));
        }
    }
    for name in long_files {
        if !files.iter().any(|f| f.name == *name) {
            problems.push(format!("{name}: listed as over {MAX_LINES} but not found"));
        }
    }
    let graph = Graph::new(&files);
    for scc in graph.cycles() {
        let names: Vec<&str> = scc.iter().map(|&i| files[i].name.as_str()).collect();
        let mut lines = vec![format!("cycle between {}:", names.join(", "))];
        for &a in &scc {
            for (&b, (line, path)) in &graph.edges[a] {
                if scc.contains(&b) {
                    lines.push(format!(
                        "  {}:{line} uses {path} ({})",
                        files[a].name, files[b].name
                    ));
                }
            }
        }
        problems.push(lines.join("\n"));
    }
    problems
}

/// Every `Result<T, String>` in `code`: its line and the type as written (spaces squeezed).
fn string_errors(code: &str) -> Vec<(usize, String)> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(k) =
        (i..c.len()).find(|&k| c[k..].starts_with(&['R', 'e', 's', 'u', 'l', 't', '<']))
    {
        i = k + 7;
        if k > 0 && (c[k - 1].is_alphanumeric() || c[k - 1] == '_') {
            continue;
        }
        // The arguments, split at the commas outside nested `<…>`, `(…)`, `[…]`.
        let (mut depth, mut j, mut args, mut arg) = (0usize, i, Vec::new(), String::new());
        while j < c.len() {
            match c[j] {
                '<' | '(' | '[' => depth += 1,
                '>' | ')' | ']' if depth == 0 => break,
                '>' | ')' | ']' => depth -= 1,
                ',' if depth == 0 => {
                    args.push(std::mem::take(&mut arg));
                    j += 1;
                    continue;
                }
                _ => {}
            }
            arg.push(c[j]);
            j += 1;
        }
        args.push(arg);
        let error = args
            .get(1)
            .map(|a| a.split_whitespace().collect::<String>());
        if matches!(error.as_deref(), Some("String" | "std::string::String")) {
            let line = c[..k].iter().filter(|&&ch| ch == '\n').count() + 1;
            let written: String = c[k..=j.min(c.len() - 1)].iter().collect();
            out.push((
                line,
                written.split_whitespace().collect::<Vec<_>>().join(" "),
            ));
        }
    }
    out
}

/// One source file.
struct Source {
    /// The path relative to the workspace root, with `/`.
    name: String,
    /// Which crate (index of its `crates/*` directory).
    krate: usize,
    /// Its module path (empty for the crate root).
    module: Vec<String>,
    /// Its line count.
    lines: usize,
    /// Its text with comments and the contents of string and character literals blanked out.
    code: String,
}

fn read_sources(root: &Path) -> Vec<Source> {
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
            let name = path
                .strip_prefix(root)
                .unwrap()
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join("/");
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

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            walk(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `lib.rs` → `[]`, `a.rs` and `a/mod.rs` → `[a]`, `a/b.rs` → `[a, b]`.
fn module_path(rel: &Path) -> Vec<String> {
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
fn blank_comments_and_strings(text: &str) -> String {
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

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    PathSep,
    Punct(char),
}

/// Identifiers (`$crate` is one), `::` and single punctuation, each with its line.
fn tokens(code: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch.is_alphabetic()
            || ch == '_'
            || (ch == '$' && c.get(i + 1).is_some_and(|n| n.is_alphabetic()))
        {
            let start = i;
            i += 1;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push((Tok::Ident(c[start..i].iter().collect()), line));
        } else if ch.is_ascii_digit() {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            out.push((Tok::PathSep, line));
            i += 2;
        } else {
            out.push((Tok::Punct(ch), line));
            i += 1;
        }
    }
    out
}

fn is_ident(t: Option<&(Tok, usize)>, s: &str) -> bool {
    matches!(t, Some((Tok::Ident(x), _)) if x == s)
}

fn is_punct(t: Option<&(Tok, usize)>, p: char) -> bool {
    matches!(t, Some((Tok::Punct(x), _)) if *x == p)
}

/// One leaf of a `use` tree: `a::b::C as D`, `a::b::{self}`, `a::*`.
#[derive(Debug, Clone)]
struct UseLeaf {
    path: Vec<String>,
    rename: Option<String>,
    glob: bool,
}

impl UseLeaf {
    /// The path it names (without a trailing `self`).
    fn target(&self) -> &[String] {
        match self.path.last() {
            Some(s) if s == "self" => &self.path[..self.path.len() - 1],
            _ => &self.path,
        }
    }

    /// The name it brings into scope (none for a glob).
    fn name(&self) -> Option<&str> {
        if self.glob {
            return None;
        }
        self.rename
            .as_deref()
            .or_else(|| self.target().last().map(String::as_str))
    }
}

fn parse_use_tree(
    toks: &[(Tok, usize)],
    pos: &mut usize,
    prefix: &[String],
    out: &mut Vec<UseLeaf>,
) {
    let mut path = prefix.to_vec();
    loop {
        match toks.get(*pos) {
            Some((Tok::Ident(s), _)) => {
                path.push(s.clone());
                *pos += 1;
                if matches!(toks.get(*pos), Some((Tok::PathSep, _))) {
                    *pos += 1;
                    continue;
                }
                let mut rename = None;
                if is_ident(toks.get(*pos), "as") {
                    if let Some((Tok::Ident(r), _)) = toks.get(*pos + 1) {
                        rename = Some(r.clone());
                    }
                    *pos += 2;
                }
                out.push(UseLeaf {
                    path,
                    rename,
                    glob: false,
                });
                return;
            }
            Some((Tok::PathSep, _)) => *pos += 1,
            Some((Tok::Punct('*'), _)) => {
                *pos += 1;
                out.push(UseLeaf {
                    path,
                    rename: None,
                    glob: true,
                });
                return;
            }
            Some((Tok::Punct('{'), _)) => {
                *pos += 1;
                while *pos < toks.len() && !is_punct(toks.get(*pos), '}') {
                    let before = *pos;
                    parse_use_tree(toks, pos, &path, out);
                    // Past the comma, or past a token that is no use tree.
                    if is_punct(toks.get(*pos), ',') || *pos == before {
                        *pos += 1;
                    }
                }
                *pos += 1;
                return;
            }
            _ => return,
        }
    }
}

/// A module: the crate's index and the module path.
type ModuleId = (usize, Vec<String>);

/// A path found in a file, relative to the module it appears in.
struct RawPath {
    file: usize,
    module: Vec<String>,
    line: usize,
    path: Vec<String>,
}

/// What the files hold: their modules, their `use` declarations and their paths in code.
#[derive(Default)]
struct Scan {
    /// A module → the file it is in.
    modules: HashMap<ModuleId, usize>,
    /// `use` leaves with whether they are `pub`.
    uses: Vec<(RawPath, UseLeaf, bool)>,
    /// Paths in code starting with `crate`, `$crate`, `super` or `self`.
    code: Vec<RawPath>,
}

fn scan(files: &[Source]) -> Scan {
    let mut s = Scan::default();
    for (fi, f) in files.iter().enumerate() {
        s.modules.insert((f.krate, f.module.clone()), fi);
    }
    for (fi, f) in files.iter().enumerate() {
        let toks = tokens(&f.code);
        // One entry per open brace: the inline module it opens, if any.
        let mut stack: Vec<Option<String>> = Vec::new();
        let module = |stack: &[Option<String>]| {
            let mut m = f.module.clone();
            m.extend(stack.iter().flatten().cloned());
            m
        };
        let mut i = 0;
        while i < toks.len() {
            match &toks[i].0 {
                Tok::Ident(k) if k == "mod" && is_punct(toks.get(i + 2), '{') => {
                    if let Some((Tok::Ident(name), _)) = toks.get(i + 1) {
                        stack.push(Some(name.clone()));
                        s.modules.insert((f.krate, module(&stack)), fi);
                    }
                    i += 3;
                }
                Tok::Punct('{') => {
                    stack.push(None);
                    i += 1;
                }
                Tok::Punct('}') => {
                    stack.pop();
                    i += 1;
                }
                Tok::Ident(k) if k == "use" => {
                    let public = is_ident(toks.get(i.wrapping_sub(1)), "pub")
                        || (is_punct(toks.get(i.wrapping_sub(1)), ')') && {
                            let mut j = i - 1;
                            while j > 0 && !is_punct(toks.get(j), '(') {
                                j -= 1;
                            }
                            is_ident(toks.get(j.wrapping_sub(1)), "pub")
                        });
                    let line = toks[i].1;
                    let mut pos = i + 1;
                    let mut leaves = Vec::new();
                    parse_use_tree(&toks, &mut pos, &[], &mut leaves);
                    while pos < toks.len() && !is_punct(toks.get(pos), ';') {
                        pos += 1;
                    }
                    for leaf in leaves {
                        let raw = RawPath {
                            file: fi,
                            module: module(&stack),
                            line,
                            path: Vec::new(),
                        };
                        s.uses.push((raw, leaf, public));
                    }
                    i = pos + 1;
                }
                Tok::Ident(k)
                    if ["crate", "$crate", "super", "self"].contains(&k.as_str())
                        && matches!(toks.get(i + 1), Some((Tok::PathSep, _)))
                        && !matches!(toks.get(i.wrapping_sub(1)), Some((Tok::PathSep, _))) =>
                {
                    let line = toks[i].1;
                    let mut path = vec![k.clone()];
                    let mut j = i + 1;
                    while matches!(toks.get(j), Some((Tok::PathSep, _))) {
                        match toks.get(j + 1) {
                            Some((Tok::Ident(seg), _)) => path.push(seg.clone()),
                            _ => break,
                        }
                        j += 2;
                    }
                    s.code.push(RawPath {
                        file: fi,
                        module: module(&stack),
                        line,
                        path,
                    });
                    i = j;
                }
                _ => i += 1,
            }
        }
    }
    s
}

/// The files and their references: `edges[a][b]` = the first reference of file `a` to file
/// `b` (line, path as written).
struct Graph {
    edges: Vec<BTreeMap<usize, (usize, String)>>,
}

impl Graph {
    fn new(files: &[Source]) -> Self {
        let s = scan(files);
        // Absolute paths: where a path relative to `module` points (`None`: another crate).
        let absolute = |krate: usize, module: &[String], path: &[String]| -> Option<Vec<String>> {
            let first = path.first()?;
            let mut out = match first.as_str() {
                "crate" | "$crate" => Vec::new(),
                "self" => module.to_vec(),
                "super" => {
                    let mut m = module.to_vec();
                    let supers = path.iter().take_while(|p| *p == "super").count();
                    for _ in 0..supers {
                        m.pop()?;
                    }
                    m.extend(path[supers..].iter().cloned());
                    return Some(m);
                }
                _ => {
                    let mut child = module.to_vec();
                    child.push(first.clone());
                    if !s.modules.contains_key(&(krate, child)) {
                        return None;
                    }
                    let mut m = module.to_vec();
                    m.push(first.clone());
                    m
                }
            };
            out.extend(path[1..].iter().cloned());
            Some(out)
        };
        // `(crate, module)` → name → absolute target, for every `use` (the names in scope).
        let mut names: HashMap<ModuleId, HashMap<String, Option<Vec<String>>>> = HashMap::new();
        for (raw, leaf, _) in &s.uses {
            let krate = files[raw.file].krate;
            if let Some(name) = leaf.name() {
                let target = absolute(krate, &raw.module, leaf.target());
                names
                    .entry((krate, raw.module.clone()))
                    .or_default()
                    .insert(name.to_string(), target);
            }
        }
        // The file an absolute path names: its longest module prefix's, names followed.
        let resolve = |krate: usize, path: Vec<String>| -> Option<usize> {
            let mut path = path;
            for _ in 0..32 {
                let k = (0..=path.len())
                    .rev()
                    .find(|&k| s.modules.contains_key(&(krate, path[..k].to_vec())))?;
                let file = s.modules[&(krate, path[..k].to_vec())];
                if k == path.len() {
                    return Some(file);
                }
                match names
                    .get(&(krate, path[..k].to_vec()))
                    .and_then(|n| n.get(&path[k]))
                {
                    Some(Some(target)) if *target != path[..=k] => {
                        let mut next = target.clone();
                        next.extend(path[k + 1..].iter().cloned());
                        path = next;
                    }
                    Some(None) => return None,
                    _ => return Some(file),
                }
            }
            None
        };
        let counted = |p: &[String]| {
            p.first()
                .is_some_and(|f| ["crate", "$crate", "super"].contains(&f.as_str()))
        };
        let mut edges = vec![BTreeMap::new(); files.len()];
        let mut add = |raw: &RawPath, path: &[String]| {
            let krate = files[raw.file].krate;
            if let Some(b) = absolute(krate, &raw.module, path).and_then(|abs| resolve(krate, abs))
                && b != raw.file
            {
                edges[raw.file]
                    .entry(b)
                    .or_insert_with(|| (raw.line, path.join("::")));
            }
        };
        for (raw, leaf, public) in &s.uses {
            // Every private `use` counts, bare child paths (`use table::Row` in a parent) too,
            // so a parent that imports from a child which imports from it is a cycle.
            if !public {
                add(raw, leaf.target());
            }
        }
        for raw in &s.code {
            if counted(&raw.path) {
                add(raw, &raw.path);
            }
        }
        Self { edges }
    }

    /// The strongly connected components of two or more files (Tarjan), each sorted.
    fn cycles(&self) -> Vec<Vec<usize>> {
        struct State<'a> {
            edges: &'a [BTreeMap<usize, (usize, String)>],
            index: Vec<Option<usize>>,
            low: Vec<usize>,
            on_stack: Vec<bool>,
            stack: Vec<usize>,
            next: usize,
            out: Vec<Vec<usize>>,
        }
        fn visit(s: &mut State, v: usize) {
            s.index[v] = Some(s.next);
            s.low[v] = s.next;
            s.next += 1;
            s.stack.push(v);
            s.on_stack[v] = true;
            let edges = s.edges;
            for &w in edges[v].keys() {
                match s.index[w] {
                    None => {
                        visit(s, w);
                        s.low[v] = s.low[v].min(s.low[w]);
                    }
                    Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                    Some(_) => {}
                }
            }
            if Some(s.low[v]) == s.index[v] {
                let mut scc = BTreeSet::new();
                while let Some(w) = s.stack.pop() {
                    s.on_stack[w] = false;
                    scc.insert(w);
                    if w == v {
                        break;
                    }
                }
                if scc.len() > 1 {
                    s.out.push(scc.into_iter().collect());
                }
            }
        }
        let n = self.edges.len();
        let mut s = State {
            edges: &self.edges,
            index: vec![None; n],
            low: vec![0; n],
            on_stack: vec![false; n],
            stack: Vec::new(),
            next: 0,
            out: Vec::new(),
        };
        for v in 0..n {
            if s.index[v].is_none() {
                visit(&mut s, v);
            }
        }
        s.out.sort();
        s.out
    }
}
