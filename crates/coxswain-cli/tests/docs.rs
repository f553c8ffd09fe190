//! The reference documentation is generated from the definitions (the key registry, every
//! registered controller's and path's key list, the log schema, the metric list): these tests
//! fail when `docs/scenario.md` or `docs/outputs.md` differ from what the definitions generate.
//! After changing a definition, run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test docs`
//! to rewrite the files, and review the diff.

use std::path::Path;

use coxswain_studies::output_docs::outputs_markdown;
use coxswain_studies::scenario::docs::scenario_markdown;

fn check(file: &str, generated: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs")
        .join(file);
    if std::env::var_os("COXSWAIN_BLESS").is_some() {
        std::fs::write(&path, generated).unwrap();
        return;
    }
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    if on_disk != generated {
        let line = on_disk
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| on_disk.lines().count().min(generated.lines().count()));
        panic!(
            "docs/{file} differs from what the definitions generate (first difference at line {}): \
             run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test docs` and review the diff",
            line + 1
        );
    }
}

#[test]
fn scenario_reference_is_generated_from_the_key_definitions() {
    let text = scenario_markdown();
    // Every registered scheme and path, and keys of each part, appear.
    for needle in [
        "`scheme = \"ft-ordcl\"`",
        "`scheme = \"ft-nn\"`",
        "`scheme = \"pid\"`",
        "`kind = \"circle\"`",
        "`kind = \"line\"`",
        "| `k_wu` |",
        "| `k_pu` |",
        "| `z0` |",
        "| `m11` |",
        "| `max_tau_r` |",
        "Fixed by the scheme: `k_wu = 0`, `k_wr = 0`.",
    ] {
        assert!(text.contains(needle), "{needle} missing");
    }
    check("scenario.md", &text);
}

#[test]
fn outputs_reference_is_generated_from_the_schema_and_metrics() {
    let text = outputs_markdown();
    assert!(text.contains("### `ft-ordcl` (25 columns)"));
    assert!(text.contains("### `pid` (21 columns)"));
    for m in coxswain::metrics::METRICS {
        assert!(text.contains(&format!("| `{}` |", m.key)), "{}", m.key);
    }
    check("outputs.md", &text);
}

/// Every table the generator writes is a well-formed GFM table: each row has as many cells as
/// its header (a `|` inside a cell must be escaped).
#[test]
fn generated_tables_have_consistent_rows() {
    for text in [scenario_markdown(), outputs_markdown()] {
        let mut width = None;
        for line in text.lines() {
            if !line.starts_with('|') {
                width = None;
                continue;
            }
            let cells = line.replace("\\|", "").trim_matches('|').split('|').count();
            match width {
                None => width = Some(cells),
                Some(w) => assert_eq!(
                    w, cells,
                    "row with {cells} cells under a {w}-cell header: {line}"
                ),
            }
        }
    }
}

/// The hand-written lists of controllers follow the registry: docs/controllers.md's table of
/// schemes has a row per registered scheme (and none for a scheme that is not registered), and
/// `compare --help` names every scheme.
#[test]
fn controller_lists_follow_the_registry() {
    use coxswain_studies::scenario::controllers::CONTROLLERS;
    let page = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/controllers.md"),
    )
    .unwrap();
    // The table of schemes: the page's first table (the measured one follows it).
    let section = page
        .split("\n| scheme |")
        .nth(1)
        .and_then(|s| s.split("\n\n").next())
        .expect("docs/controllers.md has a table of schemes");
    let rows: Vec<&str> = section
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .collect();
    let registered: Vec<&str> = CONTROLLERS.iter().map(|k| k.scheme).collect();
    assert_eq!(
        rows, registered,
        "docs/controllers.md's table of schemes against the registry (same schemes, same order)"
    );
    let mut cli = <coxswain_cli::cli::Cli as clap::CommandFactory>::command();
    let help = cli
        .find_subcommand_mut("compare")
        .expect("compare is a subcommand")
        .render_long_help()
        .to_string();
    for scheme in &registered {
        assert!(
            help.contains(scheme),
            "`compare --help` does not name {scheme}: {help}"
        );
    }
}
