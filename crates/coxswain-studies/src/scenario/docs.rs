//! `docs/scenario.md` and `docs/outputs.md`, generated from the definitions: the core key
//! registry, every registered controller's and path's key list, the log schema and the
//! metric list. A test fails when the files in the repository differ from what this writes.

use std::fmt::Write as _;

use super::controllers::{CONTROLLERS, ControllerConfig};
use super::erased::KeyDoc;
use super::model::Scenario;
use super::paths::{PATHS, PathConfig};
use super::registry::{self, Key};
use coxswain::control::ftordcl::MAX_RBF_NODES;

const INTRO: &str = "# Scenario files: every key, its default and its rule

<!-- Generated from the key definitions (`coxswain_studies::scenario::docs`); do not edit by hand:
run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test docs` after changing a definition. -->

A scenario is a TOML file. Every key is optional: a missing key takes the default below, which
is SPEC §9's reference configuration (Case 1, FT-ORDCL). `scenarios/case1.toml` and
`scenarios/case2.toml` write every common key out.

`coxswain check FILE…` and `coxswain run FILE --out DIR` read a file in two passes:

1. **parse**: TOML syntax, known keys, value types; defaults filled in;
2. **check**: every range rule and cross-field rule below. Only a checked scenario runs.

Each pass reports **every** problem of the file at once, one line each, on stderr:

```
error: FILE: key `controller.tau_d` = 0.005: must be at least one step (step = 0.01 s): the window needs one interval
error: FILE: key `vessel.d11` = -1: must be finite and >= 0
```

(file, dotted key, the value as written or computed, the rule). Syntax errors give the line
and column: `error: FILE: invalid TOML at line 3, column 8: …`. A file with any problem exits
with code 2 and writes nothing: the `--out` directory is not even created. Type and
unknown-key problems come first, then the range problems of every key that was read (a key
with a type problem keeps its default for the range pass, so it adds no second line). Unknown
keys, in every table, are errors that list the known ones.

Conventions: *number* accepts a TOML float or integer; `inf`, `-inf`, `nan` are TOML floats
and are rejected wherever the rule says *finite*.
";

const STARTUP: &str = "
**Start-up rules** (for a controller that uses the virtual controls (13), (28); checked once
everything else is valid, reported under the key `initial`): the initial distance to the
desired point `z_s(0)` must exceed `controller.min_z_s` (α_r of (28) divides by `z_s`); the
initial bearing error must satisfy `|θ_e(0)| < π/2` (α_u of (13) divides by `cos θ_e`: the
desired point must start behind the vessel's beam line; with the paper's position `(20, 190)`
and the circle, `phi = π − 0.0628` gives `θ_e(0) ≈ 2.74` rad and is rejected); and
`|cos θ_e(0)| ≥ controller.min_cos_theta_e`.
";

const STABILITY: &str = "
### The weight-update stability number (FT-ORDCL, FT-NN)

The weights (24), (39) are advanced by forward Euler, which is stable only while
`h · γ · k_w · ‖p‖² < 2` (`p` is the window integral (21) of the basis, so `‖p‖` grows with
`tau_d`). It is checked every step for both networks: a warning is printed once on stderr (and
kept in `summary.json`'s `warnings`) when it passes 1, and the run **fails** (exit code 1) when
it reaches `stability_limit`, naming `h`, `gamma`, `k_w` and `tau_d`. With the paper's gains,
`step = 0.02, tau_d = 0.1` fails at `t = 0.06` s; the reference `step = 0.01, tau_d = 0.05`
peaks near 0.78. It depends on the run, so it is not a file rule.
";

const FAULTS: &str = "
## Faults during a run

Whatever the limits, a run also fails (exit code 1) on a singularity (`z_s` or `|cos θ_e|`
below its minimum), on any non-finite state, control, estimate or logged value, and on an
unstable weight update. A failed run keeps `timeseries.csv` with every row up to the last good
step (all finite: the CSV never contains `NaN` or `inf`) and `summary.json` with
`\"status\": \"failed\"`, the `\"error\"` text (time, quantity, state) and the `\"last_state\"`.

Exit codes: 0 success, 1 a run failed, 2 bad input (arguments, files, keys, values, an
output directory in use), 130/143/129 stopped by SIGINT/SIGTERM/SIGHUP at the next step (no
temporary file is left; the message names the files that were finished), 141 standard output
closed (`… | head -0`: nothing more is written).
";

pub(crate) fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn header(out: &mut String) {
    out.push_str("\n| key | type | default | unit | rule | meaning |\n| --- | --- | --- | --- | --- | --- |\n");
}

fn row(out: &mut String, key: &str, d: &KeyDoc) {
    let unit = if d.unit.is_empty() { "" } else { d.unit };
    let _ = writeln!(
        out,
        "| `{key}` | {} | `{}` | {} | {} | {} |",
        d.type_name,
        cell(&d.default),
        cell(unit),
        cell(&d.rule),
        cell(d.doc)
    );
}

fn core_docs(list: &'static [Key]) -> Vec<KeyDoc> {
    let defaults = Scenario::default();
    list.iter()
        .map(|k| KeyDoc {
            key: k.param.key,
            type_name: k.param.field.type_name(),
            unit: k.param.unit,
            default: if k.param.key == "name" {
                "the file stem".into()
            } else {
                k.param.field.show(&defaults)
            },
            rule: k.param.rule.text(),
            doc: k.param.doc,
        })
        .collect()
}

/// The `[crossflow]` table's prose and key rows (`C_d`, a number or a string, by hand).
fn crossflow_rows(out: &mut String) {
    use super::crossflow::{
        DRAG_KEY, DRAG_RULE, TABLE, VESSEL_CROSSFLOW_DOC, VESSEL_CROSSFLOW_KEYS,
    };
    out.push_str(VESSEL_CROSSFLOW_DOC);
    header(out);
    for mut d in core_docs(VESSEL_CROSSFLOW_KEYS) {
        if d.default == "nan" {
            d.default = "required".into();
        }
        row(out, &format!("{TABLE}.{}", d.key), &d);
        if d.key == "T" {
            let _ = writeln!(
                out,
                "| `{TABLE}.{DRAG_KEY}` | number or string | `required` |  | {} | The strips' drag coefficient, or `\"hoerner\"`: Hoerner's, interpolated linearly in B/(2T) (its first value held below the table, 0.559315 beyond it). |",
                cell(DRAG_RULE)
            );
        }
    }
}

/// The `[[thruster]]` tables' and `[allocation]`'s prose and key rows (their keys are read
/// apart from the registry: a thruster table repeats, and a kind decides its keys).
fn thruster_rows(out: &mut String) {
    use super::thrusters::{
        ALLOCATION_KEYS, ALLOCATION_TABLE, THRUSTER_KEYS, THRUSTER_TABLE, THRUSTERS_DOC,
    };
    out.push_str(THRUSTERS_DOC);
    out.push_str(
        "
| key | unit | meaning |
| --- | --- | --- |
",
    );
    for (key, unit, doc) in THRUSTER_KEYS {
        let _ = writeln!(
            out,
            "| `{THRUSTER_TABLE}.{key}` | {} | {} |",
            cell(unit),
            cell(doc)
        );
    }
    out.push_str(
        "
The scenario's `[allocation]` table (top level, beside `[controller]`):
",
    );
    out.push_str(
        "
| key | unit | meaning |
| --- | --- | --- |
",
    );
    for (key, unit, doc) in ALLOCATION_KEYS {
        let _ = writeln!(
            out,
            "| `{ALLOCATION_TABLE}.{key}` | {} | {} |",
            cell(unit),
            cell(doc)
        );
    }
}

/// The text of `docs/scenario.md`.
pub fn scenario_markdown() -> String {
    let mut out = String::from(INTRO);
    let _ = write!(
        out,
        "
A file sets at least one key: one with none (empty, or comments only) is refused, since an
empty or truncated file is rarely meant as the default run. A scenario file is read whole and
may have at most {}, a vessel file (which may hold a force-RAO table) {}; a larger one is
refused with its size and the limit, before anything is read past it (docs/scenarios.md, *Input
limits*).
",
        crate::bounded::show_limit(crate::bounded::TOML_LIMIT),
        crate::bounded::show_limit(crate::bounded::VESSEL_LIMIT)
    );
    for (section, heading, list) in registry::SECTIONS {
        if section.is_empty() {
            let _ = writeln!(out, "\n## {heading}");
        } else {
            let _ = writeln!(out, "\n## `[{section}]`: {heading}");
        }
        header(&mut out);
        if *section == "disturbance" {
            out.push_str("| `case` | integer | `1` |  | must be 0 (none), 1 or 2 (SPEC §2) | The paper's case: 0 none, 1 Case 1, 2 Case 2 (f × 1.1, τ_e × 1.2). |\n");
        }
        match *section {
            "wind" => out.push_str("| `gust` | string | `\"none\"` |  | must be \"norsok\" or \"none\" | Gusts: the NORSOK N-003 spectrum realised with 32 seeded harmonics, added to the mean speed (WORLD §7). |\n"),
            "waves" => out.push_str("| `spectrum` | string | `\"jonswap\"` |  | must be \"jonswap\" or \"pm\" (WORLD §8) | JONSWAP or the ITTC-modified Pierson–Moskowitz spectrum. |\n"),
            _ => {}
        }
        for d in core_docs(list) {
            row(&mut out, d.key, &d);
        }
        if *section == "vessel" {
            out.push_str(super::sea::VESSEL_SEA_DOC);
            out.push_str(super::sea_rao::VESSEL_RAO_DOC);
            header(&mut out);
            for d in core_docs(super::sea_rao::VESSEL_RAO_KEYS) {
                row(
                    &mut out,
                    &format!("{}.{}", super::sea_rao::TABLE, d.key),
                    &d,
                );
            }
            crossflow_rows(&mut out);
            thruster_rows(&mut out);
        }
        match *section {
            "initial" => out.push_str(STARTUP),
            "vessel" => out.push_str(
                "\n`model` comes first: the other keys change the model's data (`m11` … `d33` its \
                 diagonals, `mass` and `linear_damping` whole matrices, not both for one matrix; \
                 `model = \"custom\"` needs both matrices). Every value must be finite, `M` \
                 symmetric and positive definite (WORLD §1.3); each broken rule names its key and \
                 value. Instead of the table, `vessel = \"vessels/my_boat.toml\"` reads the same \
                 keys from a vessel file, its path relative to the scenario file's directory \
                 (`vessels/supply.toml` and `vessels/cybership2.toml` are shipped); its problems \
                 name the file. The controller's nominal `controller.m11`, `controller.m33` \
                 follow `M11`, `M33` unless `[controller]` sets them; a broken vessel value is \
                 reported once, under `vessel.*`. The logged `D_u`, `D_r` are WORLD §1's \
                 `m̂11 u̇ − τ_u`, `m̂33 ṙ − τ_r` with the controller's nominal inertia (the \
                 plant's for a controller without one): (42) itself for a diagonal vessel with \
                 `m̂ = m` and no current.\n",
            ),
            "current" => out.push_str(
                "\nWith a current the plant follows WORLD §2's relative-velocity model; the \
                 controller still measures the velocity over ground. Speed 0 is the plain model, \
                 bit for bit.\n",
            ),
            "limits" => out.push_str(
                "\nA run whose state or input passes one of these fails with a divergence error \
                 (exit code 1) before it can overflow.\n",
            ),
            "actuator" => out.push_str(
                "\nThe stages act in the order saturation, rate limit, lag (`docs/world.md`); \
                 an absent `[actuator]` table applies the command as it is (today's runs, bit \
                 for bit), an empty one configures an actuator with every stage off (the same \
                 run, with the applied-input columns and the `time_saturated_*` metrics). The \
                 divergence bounds `limits.max_tau_*` apply to the command.\n",
            ),
            "sensor" => out.push_str(
                "\nAn absent `[sensor]` table lets the controller measure the true state (today's \
                 runs, bit for bit); an empty one configures an exact sensor (the same run, with \
                 the measured columns). The controller gets the measurement and the tracking \
                 errors of the measurement; the logged errors and the metrics are the true \
                 state's (`docs/world.md`).\n",
            ),
            "observer" => out.push_str(
                "\nAn absent `[observer]` table lets the controller see the sensor's measurement \
                 (today's runs, bit for bit). With it (`kind = \"ekf\"`, the default and only \
                 kind; a `[sensor]` table is required) an extended Kalman filter on the nominal \
                 model of the `[vessel]` sits between the sensor and the controller: predicted \
                 every step with the applied input, corrected at each new sample with the \
                 measured channels; the controller sees its estimate and the tracking errors of \
                 it, the metrics the true state. The defaults of `q_*` and `p0_*` are for the \
                 supply vessel; equations, defaults and results in `docs/navigation.md`.\n",
            ),
            _ => {}
        }
    }

    out.push_str("\n## `[reference]`: the desired trajectory\n");
    header(&mut out);
    let kinds: Vec<String> = PATHS.iter().map(|k| format!("`\"{}\"`", k.name)).collect();
    let _ = writeln!(
        out,
        "| `kind` | string | `\"{}\"` |  | one of {} | The path; each kind has the keys below, unknown for the others. |",
        PATHS[0].name,
        kinds.join(", ")
    );
    for kind in PATHS {
        let _ = writeln!(out, "\n### `kind = \"{}\"`\n\n{}", kind.name, kind.doc);
        header(&mut out);
        for d in PathConfig::docs(kind) {
            row(&mut out, d.key, &d);
        }
    }

    out.push_str("\n## `[controller]`: the controller\n");
    header(&mut out);
    let schemes: Vec<String> = CONTROLLERS
        .iter()
        .map(|k| format!("`\"{}\"`", k.scheme))
        .collect();
    let _ = writeln!(
        out,
        "| `scheme` | string | `\"{}\"` |  | one of {} | The controller; `run --controller` and `compare --controllers` choose it too. |",
        CONTROLLERS[0].scheme,
        schemes.join(", ")
    );
    for d in core_docs(registry::CONTROLLER) {
        row(&mut out, d.key, &d);
    }
    out.push_str(
        "\nThe other keys belong to the scheme's family. Switching the scheme from outside the \
         file (`--controller`, a sweep variant, `compare`) keeps the file's keys within a family \
         (FT-ORDCL ⇄ FT-NN) and gives the scheme's fixed keys its values; another family starts \
         from its defaults. A file that names a scheme and sets one of its fixed keys to another \
         value is an error naming both keys.\n",
    );
    let mut seen: Vec<std::any::TypeId> = Vec::new();
    for kind in CONTROLLERS {
        let defaults = (kind.defaults)();
        let _ = writeln!(
            out,
            "\n### `scheme = \"{}\"`: {}\n\n{}",
            kind.scheme, kind.label, kind.doc
        );
        if !kind.fixed.is_empty() {
            let fixed: Vec<String> = kind
                .fixed
                .iter()
                .map(|k| format!("`{k} = {}`", defaults.number(k).unwrap_or(f64::NAN)))
                .collect();
            let _ = writeln!(out, "\nFixed by the scheme: {}.", fixed.join(", "));
        }
        let family = defaults.as_any().type_id();
        if seen.contains(&family) {
            out.push_str("\nThe same keys as the scheme above.\n");
            continue;
        }
        seen.push(family);
        header(&mut out);
        for d in ControllerConfig::docs(kind) {
            let key = match d.key.split_once('.') {
                Some((table, key)) => format!("{table}.{key}` (in `[controller.{table}]`)`"),
                None => d.key.to_string(),
            };
            let key = key.replace("`)`", ")");
            row(&mut out, &key, &d);
        }
        if kind.scheme == "ft-ordcl" {
            let _ = writeln!(
                out,
                "\nThe RBF grid has `len(centers_u) · len(centers_v) · len(centers_r)` nodes, at most {MAX_RBF_NODES}."
            );
            out.push_str(STABILITY);
        }
    }
    out.push_str(FAULTS);
    out
}
