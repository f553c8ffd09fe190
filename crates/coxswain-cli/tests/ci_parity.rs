//! What a contributor runs is what CI enforces: the README and CONTRIBUTING.md say in one line
//! how to run exactly what CI runs (`bash .ci/run`), and a test that skips itself where an
//! optional system tool is missing (Chromium, Slurm) says so where `cargo test` shows it
//! without `--nocapture`: on the process's stderr directly (the harness captures `print!` and
//! `eprint!` only, and shows captured output only for a failed test), on a line that begins
//! `SKIPPED:`.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_readme_and_contributing_say_how_to_run_what_ci_runs() {
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    // The line names the flags that make the optional tests required, as .ci/run sets them.
    for flag in ["COXSWAIN_REQUIRE_BROWSER=1", "COXSWAIN_REQUIRE_SLURM=1"] {
        assert!(
            ci.contains(&format!("export {flag}")),
            ".ci/run sets {flag}"
        );
    }
    for page in ["README.md", "CONTRIBUTING.md"] {
        let text = std::fs::read_to_string(root().join(page)).unwrap();
        let line = text
            .lines()
            .find(|l| l.contains("`bash .ci/run`") && l.contains("exactly what CI runs"))
            .unwrap_or_else(|| {
                panic!("{page}: no line says `bash .ci/run` runs exactly what CI runs")
            });
        assert!(
            line.contains("SKIPPED"),
            "{page}: {line:?} says how a skip shows"
        );
    }
}

/// Every `print!`-family call of the test sources whose text mentions a skip: captured by the
/// harness, it shows only when the test fails, that is never for a skip.
fn captured_skip_notices(name: &str, text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    for (i, line) in lines.iter().enumerate() {
        let code = line.trim_start();
        if code.starts_with("//") {
            continue;
        }
        if ["println!(", "eprintln!(", "print!(", "eprint!("]
            .iter()
            .any(|m| code.contains(m))
        {
            // The call's arguments: this line and the next two.
            let call: String = lines[i..(i + 3).min(lines.len())].join(" ");
            if call.to_lowercase().contains("skip") {
                found.push(format!("{name}:{}: {}", i + 1, code));
            }
        }
    }
    found
}

#[test]
fn a_skipped_test_says_so_where_cargo_test_shows_it() {
    let mut problems = Vec::new();
    let mut visible = 0;
    for krate in std::fs::read_dir(root().join("crates")).unwrap() {
        let tests = krate.unwrap().path().join("tests");
        let Ok(entries) = std::fs::read_dir(&tests) else {
            continue;
        };
        for e in entries {
            let path = e.unwrap().path();
            if path.extension().is_none_or(|x| x != "rs") || path.ends_with("ci_parity.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path
                .strip_prefix(root())
                .unwrap_or(&path)
                .display()
                .to_string();
            problems.extend(captured_skip_notices(&name, &text));
            if text.contains("\"SKIPPED: ") {
                assert!(
                    text.contains("std::io::stderr()"),
                    "{name}: a SKIPPED line goes to std::io::stderr() directly"
                );
                visible += 1;
            }
        }
    }
    assert!(
        problems.is_empty(),
        "skip notices the harness captures (cargo test hides them on a pass): write them to \
         std::io::stderr() beginning with SKIPPED:\n{}",
        problems.join("\n")
    );
    // The browser and Slurm tests both skip where their tool is missing.
    assert!(
        visible >= 2,
        "{visible} test files print a visible SKIPPED line"
    );
}

#[test]
fn a_planted_captured_skip_notice_is_found() {
    let text = "fn t() {\n    // eprintln!(\"skipped\") in a comment\n    eprintln!(\n        \
                \"notice: skipping the test\"\n    );\n    println!(\"ran\");\n}\n";
    let found = captured_skip_notices("t.rs", text);
    assert_eq!(found, vec!["t.rs:3: eprintln!(".to_string()]);
}
