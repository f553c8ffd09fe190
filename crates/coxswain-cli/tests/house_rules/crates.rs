//! The crate boundaries of ARCHITECTURE.md, checked on the manifests and `Cargo.lock`: which
//! workspace crate may depend on which, and which front-end packages each may reach.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The front ends' own packages: an argument parser, the figure rasteriser and PDF writer,
/// the progress bar, signal handling, Python's bindings.
pub(crate) const FRONT_END_PACKAGES: &[&str] = &[
    "clap",
    "resvg",
    "svg2pdf",
    "indicatif",
    "signal-hook",
    "pyo3",
    "numpy",
];

/// Each workspace crate, the workspace crates it may depend on, and the front-end packages
/// (of [`FRONT_END_PACKAGES`]) it may reach through its dependencies.
pub(crate) const BOUNDARIES: &[(&str, &[&str], &[&str])] = &[
    ("coxswain", &[], &[]),
    ("coxswain-studies", &["coxswain"], &[]),
    (
        "coxswain-cli",
        &["coxswain", "coxswain-studies"],
        &["clap", "resvg", "svg2pdf", "indicatif", "signal-hook"],
    ),
    (
        "coxswain-py",
        &["coxswain", "coxswain-studies"],
        &["pyo3", "numpy"],
    ),
];

/// The packages of `Cargo.lock` and the names each depends on (normal, build and dev alike: a
/// superset of what a build of the package itself links).
pub(crate) fn lock_graph(lock: &str) -> BTreeMap<String, BTreeSet<String>> {
    let doc: toml::Table = toml::from_str(lock).expect("Cargo.lock is TOML");
    let mut graph = BTreeMap::new();
    for p in doc["package"].as_array().expect("[[package]] entries") {
        let name = p["name"].as_str().expect("a package name").to_owned();
        let deps = p
            .get("dependencies")
            .and_then(|d| d.as_array())
            .map(|d| {
                d.iter()
                    // "name" or "name version" when two versions are locked.
                    .filter_map(|x| x.as_str()?.split(' ').next().map(str::to_owned))
                    .collect()
            })
            .unwrap_or_default();
        graph
            .entry(name)
            .or_insert_with(BTreeSet::new)
            .extend::<BTreeSet<String>>(deps);
    }
    graph
}

/// The normal and build dependencies a manifest names (its dev-dependencies build its tests
/// only, and `Cargo.lock` does not tell them apart for a workspace crate).
fn manifest_deps(doc: &toml::Table) -> BTreeSet<String> {
    ["dependencies", "build-dependencies"]
        .iter()
        .filter_map(|t| doc.get(*t).and_then(|d| d.as_table()))
        .flat_map(|t| t.keys().cloned())
        .collect()
}

/// Every package `from` reaches, `from` excluded: a workspace crate through its manifest's
/// normal and build dependencies (`manifests`), any other package through `graph`.
fn reach(
    graph: &BTreeMap<String, BTreeSet<String>>,
    manifests: &BTreeMap<String, BTreeSet<String>>,
    from: &str,
) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![from.to_owned()];
    while let Some(p) = todo.pop() {
        let deps = manifests.get(&p).or_else(|| graph.get(&p));
        for d in deps.into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

/// Every broken boundary: a workspace dependency not allowed, a front-end package reached.
/// `manifests` gives each crate's `Cargo.toml` text, `lock` the `Cargo.lock` text.
pub(crate) fn boundary_problems(manifests: &[(&str, String)], lock: &str) -> Vec<String> {
    let graph = lock_graph(lock);
    let workspace: Vec<&str> = BOUNDARIES.iter().map(|b| b.0).collect();
    let parsed: BTreeMap<String, BTreeSet<String>> = manifests
        .iter()
        .map(|(k, text)| {
            let doc: toml::Table = toml::from_str(text).expect("a manifest is TOML");
            ((*k).to_owned(), manifest_deps(&doc))
        })
        .collect();
    let mut problems = Vec::new();
    for (krate, allowed, front) in BOUNDARIES {
        let Some((_, text)) = manifests.iter().find(|(k, _)| k == krate) else {
            problems.push(format!("{krate}: no manifest"));
            continue;
        };
        let doc: toml::Table = toml::from_str(text).expect("a manifest is TOML");
        for name in &manifest_deps(&doc) {
            let name = name.as_str();
            if workspace.contains(&name) && !allowed.contains(&name) {
                problems.push(format!(
                    "{krate} depends on {name}: it may depend on {} only",
                    if allowed.is_empty() {
                        "no workspace crate".to_owned()
                    } else {
                        allowed.join(", ")
                    }
                ));
            }
        }
        let reached = reach(&graph, &parsed, krate);
        for p in FRONT_END_PACKAGES {
            if reached.contains(*p) && !front.contains(p) {
                problems.push(format!(
                    "{krate} reaches {p} (through its dependencies in Cargo.lock): a front end's package"
                ));
            }
        }
    }
    problems
}

/// The manifests of the workspace crates under `root`.
pub(crate) fn read_manifests(root: &Path) -> Vec<(&'static str, String)> {
    BOUNDARIES
        .iter()
        .filter_map(|(k, _, _)| {
            std::fs::read_to_string(root.join("crates").join(k).join("Cargo.toml"))
                .ok()
                .map(|t| (*k, t))
        })
        .collect()
}
