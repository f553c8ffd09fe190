//! The kinds of file the tool reads, told apart by their top-level keys, first match wins
//! (`coxswain check`; `compare` uses it to say what a file given as a controller file is):
//!
//! | key | kind | validated as |
//! |---|---|---|
//! | `train_runs` | tune file | `coxswain tune` reads it (its sweep and base scenario too) |
//! | `sweep` | envelope file | `coxswain envelope` reads it (its sweep and base scenario too) |
//! | `base` | sweep file | `coxswain sweep` reads it (its base scenario too) |
//! | `scheme` | controller file | `compare --controllers NAME=FILE` layers it, on the default scenario |
//! | `model`, `mass` or `linear_damping` | vessel file | a scenario's `vessel = "FILE"` reads it, in the default scenario |
//! | none of these | scenario | `coxswain run` reads it |

use toml::Table;

/// The kinds of file `check` tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A scenario (`run`, `compare`, `reproduce`).
    Scenario,
    /// A sweep file (`sweep`).
    Sweep,
    /// A tune file (`tune`).
    Tune,
    /// An envelope file (`envelope`).
    Envelope,
    /// A controller file (`compare --controllers NAME=FILE`).
    Controller,
    /// A vessel file (a scenario's `vessel = "FILE"`).
    Vessel,
}

/// The file's kind by its top-level keys (the rule of the module's table); a file that is not
/// TOML is read as a scenario, whose reader names the syntax error.
pub fn kind_of(text: &str) -> FileKind {
    match text.parse::<Table>() {
        Ok(t) => kind_of_table(&t),
        Err(_) => FileKind::Scenario,
    }
}

/// The marker keys, in the order they are tried, and the kind each tells.
const MARKERS: [(&str, FileKind); 7] = [
    ("train_runs", FileKind::Tune),
    ("sweep", FileKind::Envelope),
    ("base", FileKind::Sweep),
    ("scheme", FileKind::Controller),
    ("model", FileKind::Vessel),
    ("mass", FileKind::Vessel),
    ("linear_damping", FileKind::Vessel),
];

/// The kind of the file whose top-level table is `t`.
pub fn kind_of_table(t: &Table) -> FileKind {
    marker(t).map_or(FileKind::Scenario, |(_, kind)| kind)
}

/// The first marker key of `t` and the kind it tells (`None` for a scenario).
pub fn marker(t: &Table) -> Option<(&'static str, FileKind)> {
    MARKERS.into_iter().find(|(k, _)| t.contains_key(*k))
}

impl FileKind {
    /// The kind as a message names it: "a vessel file".
    pub fn described(self) -> &'static str {
        match self {
            Self::Scenario => "a scenario file",
            Self::Sweep => "a sweep file",
            Self::Tune => "a tune file",
            Self::Envelope => "an envelope file",
            Self::Controller => "a controller file",
            Self::Vessel => "a vessel file",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kind_follows_the_first_marker_key() {
        assert_eq!(kind_of("train_runs = 3\nbase = \"x\"\n"), FileKind::Tune);
        assert_eq!(kind_of("base = \"x\"\nruns = 3\n"), FileKind::Sweep);
        assert_eq!(
            kind_of("sweep = \"s.toml\"\nkey = \"m11\"\n"),
            FileKind::Envelope
        );
        assert_eq!(
            kind_of("scheme = \"pid\"\nk_pu = 1\n"),
            FileKind::Controller
        );
        assert_eq!(kind_of("model = \"custom\"\n"), FileKind::Vessel);
        assert_eq!(kind_of("mass = [[1, 0, 0]]\n"), FileKind::Vessel);
        assert_eq!(
            kind_of("duration = 3\n[vessel]\nmodel = \"custom\"\n"),
            FileKind::Scenario
        );
        assert_eq!(kind_of("not toml ["), FileKind::Scenario);
    }
}
