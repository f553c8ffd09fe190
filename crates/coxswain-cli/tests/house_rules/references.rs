//! The references between files: `use` trees and paths in code, resolved to the files they
//! name, and the cycles among them (Tarjan's strongly connected components).

use std::collections::{BTreeMap, BTreeSet, HashMap};

use super::files::Source;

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
pub(crate) struct Graph {
    pub(crate) edges: Vec<BTreeMap<usize, (usize, String)>>,
}

impl Graph {
    pub(crate) fn new(files: &[Source]) -> Self {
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
    pub(crate) fn cycles(&self) -> Vec<Vec<usize>> {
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
