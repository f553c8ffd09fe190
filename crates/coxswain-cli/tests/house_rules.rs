//! House rules of the workspace, checked on the text of every `crates/*/src/**/*.rs`:
//!
//! - no source file over [`MAX_LINES`] lines, but those listed in [`LONG_FILES`] (each of which
//!   must still be over the limit, so the list only shrinks);
//! - no cycle of references between two or more files;
//! - the crate boundaries of ARCHITECTURE.md ([`crates::BOUNDARIES`]): the library depends on
//!   no workspace crate, the application crate (`coxswain-studies`) on the library only, the
//!   front ends on both; and no crate reaches a front end's package (clap, resvg, svg2pdf,
//!   indicatif, signal-hook, pyo3, numpy) but the front end it belongs to;
//! - no `Result<_, String>`: an error is a type of its own (`thiserror`), whose `Display` may
//!   well be the same text, or in a test an `anyhow::Error`; this rule also covers every
//!   `crates/*/{tests,benches,examples}/**/*.rs` and `fuzz/fuzz_targets/*.rs`.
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

use std::path::Path;

#[path = "house_rules/crates.rs"]
mod crates;
#[path = "house_rules/files.rs"]
mod files;
#[path = "house_rules/references.rs"]
mod references;

use files::{read_other_rust, read_sources};
use references::Graph;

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
fn each_crate_depends_only_on_the_crates_below_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let lock = std::fs::read_to_string(root.join("Cargo.lock")).expect("Cargo.lock");
    let manifests = crates::read_manifests(&root);
    assert_eq!(
        manifests.len(),
        crates::BOUNDARIES.len(),
        "every crate's manifest"
    );
    let problems = crates::boundary_problems(&manifests, &lock);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The source agrees with the manifests: no crate names a crate above it.
    for (krate, above) in [
        ("coxswain", &["coxswain_studies", "coxswain_cli"][..]),
        ("coxswain-studies", &["coxswain_cli", "_coxswain"][..]),
        ("coxswain-py", &["coxswain_cli"][..]),
    ] {
        let mut files = Vec::new();
        files::walk(&root.join("crates").join(krate).join("src"), &mut files);
        for f in files {
            let code = files::blank_comments_and_strings(&std::fs::read_to_string(&f).unwrap());
            for a in above {
                assert!(
                    !code.contains(&format!("{a}::")),
                    "{} names {a}, a crate above {krate}",
                    f.display()
                );
            }
        }
    }
}

#[test]
fn a_planted_dependency_upward_and_a_front_end_package_are_reported() {
    // The studies crate depending on the command line, and the Python package reaching clap
    // through it.
    let manifests = vec![
        ("coxswain", "[dependencies]\nthiserror = \"2\"\n".to_owned()),
        (
            "coxswain-studies",
            "[dependencies]\ncoxswain = { path = \"../coxswain\" }\ncoxswain-cli = { path = \"../coxswain-cli\" }\n".to_owned(),
        ),
        ("coxswain-cli", "[dependencies]\nclap = \"4\"\n".to_owned()),
        (
            "coxswain-py",
            "[dependencies]\ncoxswain-studies = { path = \"../coxswain-studies\" }\n".to_owned(),
        ),
    ];
    let lock = r#"
[[package]]
name = "coxswain"
dependencies = ["thiserror"]
[[package]]
name = "coxswain-studies"
dependencies = ["coxswain", "coxswain-cli"]
[[package]]
name = "coxswain-cli"
dependencies = ["clap 4.5.0"]
[[package]]
name = "coxswain-py"
dependencies = ["coxswain-studies"]
[[package]]
name = "clap"
[[package]]
name = "thiserror"
"#;
    let problems = crates::boundary_problems(&manifests, lock);
    let text = problems.join("\n");
    assert_eq!(problems.len(), 3, "{text}");
    for want in [
        "coxswain-studies depends on coxswain-cli: it may depend on coxswain only",
        "coxswain-studies reaches clap",
        "coxswain-py reaches clap",
    ] {
        assert!(text.contains(want), "{want:?} not in\n{text}");
    }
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
    // A string error in a test counts too; one in a comment does not.
    std::fs::create_dir_all(dir.path().join("crates/demo/tests")).unwrap();
    std::fs::write(
        dir.path().join("crates/demo/tests/t.rs"),
        "// Result<(), String>\nfn start() -> Result<(), String> {\n    Ok(())\n}\n",
    )
    .unwrap();
    let problems = check(dir.path(), &[]);
    let text = problems.join("\n");
    assert_eq!(problems.len(), 4, "{text}");
    for want in [
        "crates/demo/src/long.rs:1: Result<Vec<Option<u8>>, String>: make the error a type",
        "crates/demo/tests/t.rs:2: Result<(), String>: make the error a type",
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
    assert_eq!(problems.len(), 4, "{problems:?}");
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
    let sources = files.iter().map(|f| (f.name.clone(), f.code.clone()));
    for (name, code) in sources.chain(read_other_rust(root)) {
        for (line, written) in string_errors(&code) {
            problems.push(format!("{name}:{line}: {written}: make the error a type"));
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
