//! The figures of a controller's own channels come from its declaration
//! (`ControllerParams::FIGURES`, listed by the scheme registry), never from a CLI file that
//! knows the controller: no file of the CLI but `reproduce`'s (which checks the paper's claims
//! about FT-ORDCL's weights by name) names a registered controller's channel, and every
//! declared figure plots channels its controller declares and is one the figures draw.

use std::path::{Path, PathBuf};

use coxswain::control::{ANTI_WINDUP_CHANNELS, VIRTUAL_CONTROL_CHANNELS};
use coxswain_studies::scenario::controllers::{CONTROLLERS, declared_figures};

/// The names of every registered controller's own channels (with anti-windup's, which a
/// controller adds when it is on) and of the channels its figures plot. The virtual controls
/// and velocity errors (`u_e`, `r_e`, `alpha_u`, `alpha_r`) are left out: they are the tracking
/// task's quantities of (13), (28), which every controller on the shared guidance logs and
/// messages about the initial state name.
fn channel_names() -> Vec<&'static str> {
    let shared: Vec<&str> = VIRTUAL_CONTROL_CHANNELS.iter().map(|c| c.name).collect();
    let mut names: Vec<&'static str> = Vec::new();
    for kind in CONTROLLERS {
        let own = (kind.defaults)()
            .channels()
            .iter()
            .chain(&ANTI_WINDUP_CHANNELS);
        let plotted = kind
            .figures
            .iter()
            .flat_map(|f| f.panels.iter().map(|p| p.channel));
        for c in own.chain(plotted) {
            if !shared.contains(&c.name) && !names.contains(&c.name) {
                names.push(c.name);
            }
        }
    }
    names
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every place under `src` (a crate's source folder) outside `reproduce/`
/// where one of `names` stands as a word of its own (in code, a string or a comment), as
/// `file:line: name`.
fn mentions(src: &Path, names: &[&str]) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files.sort();
    let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
    let mut out = Vec::new();
    for path in files {
        let rel = path.strip_prefix(src).unwrap();
        // reproduce and its claims (reproduce/claims.rs) check the paper's claims about
        // FT-ORDCL's weights.
        if rel.starts_with("reproduce") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            for name in names {
                let hit = line.match_indices(name).any(|(i, _)| {
                    !word(line[..i].chars().next_back())
                        && !word(line[i + name.len()..].chars().next())
                });
                if hit {
                    out.push(format!("{}:{}: {name}", rel.display(), n + 1));
                }
            }
        }
    }
    out
}

#[test]
fn no_cli_file_outside_reproduce_names_a_controllers_channel() {
    let names = channel_names();
    // The registry has the channels this test is about: FT-ORDCL's weight norms among them.
    assert!(
        names.contains(&"W_u_norm") && names.contains(&"xi_u"),
        "{names:?}"
    );
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let found = mentions(&src, &names);
    assert!(
        found.is_empty(),
        "CLI files name a controller's channel (declare a figure with the controller, \
         ControllerParams::FIGURES, instead):\n{}",
        found.join("\n")
    );
}

#[test]
fn a_channel_named_in_figure_code_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    std::fs::create_dir_all(src.join("figures")).unwrap();
    std::fs::create_dir_all(src.join("reproduce")).unwrap();
    let write = |name: &str, text: &str| std::fs::write(src.join(name), text).unwrap();
    // Named in figure code, in a string and in a comment: both found.
    write(
        "figures/kinds.rs",
        "// the norm W_u_norm\nfn f(r: &Run) { r.get(\"W_r_norm\"); }\n",
    );
    // Part of a longer name, or in reproduce's files: not a mention.
    write(
        "figures/other.rs",
        "const A: &str = \"W_u_norm_2\"; // xW_u_norm\n",
    );
    write("reproduce/command.rs", "const A: &str = \"W_u_norm\";\n");
    write("reproduce/claims.rs", "const A: &str = \"W_r_norm\";\n");
    let found = mentions(src, &["W_u_norm", "W_r_norm"]);
    assert_eq!(
        found,
        [
            "figures/kinds.rs:1: W_u_norm",
            "figures/kinds.rs:2: W_r_norm"
        ]
    );
}

#[test]
fn every_declared_figure_plots_its_controllers_own_channels() {
    for kind in CONTROLLERS {
        let own = (kind.defaults)().channels();
        for figure in kind.figures {
            assert!(
                !figure.panels.is_empty(),
                "{}: {}",
                kind.scheme,
                figure.slug
            );
            for p in figure.panels {
                assert!(
                    own.iter().any(|c| c == p.channel),
                    "{}: figure {} plots {}, not one of its channels",
                    kind.scheme,
                    figure.slug,
                    p.channel.name
                );
            }
        }
    }
    // Each once, with a slug of its own that the figures know (and size).
    let declared = declared_figures();
    assert!(declared.iter().any(|f| f.slug == "weights"));
    for (i, f) in declared.iter().enumerate() {
        assert!(declared[..i].iter().all(|g| g.slug != f.slug), "{}", f.slug);
        assert!(
            coxswain_cli::figures::figure_size(f.slug).is_some(),
            "{}",
            f.slug
        );
    }
}
