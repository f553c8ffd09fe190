//! The generated reference of the output files, `docs/outputs.md`: each scheme's time-series
//! columns (from the log schema and the controllers' declared channels), `summary.json`'s keys,
//! the metrics, and a sweep's failure columns and kinds. Beside the writers it documents (`output.rs`), above the scenario reader
//! whose registry it reads.

use std::fmt::Write as _;

use coxswain::control::{ChannelGroup, Controller};
use coxswain::log::LogSchema;
use coxswain::log::{APPLIED_COLUMNS, MEASURED_COLUMNS};
use coxswain::metrics::{METRICS, MetricDef, ROUTE_METRICS, WORLD_METRICS};

use crate::output::SUMMARY_KEYS;
use crate::scenario::controllers::CONTROLLERS;
use crate::scenario::docs::cell;
use crate::sweep::failures::{FAILURE_COLUMNS, kind_docs};

/// One metric's row of a metrics table: key, unit, label, definition.
fn metric_row(out: &mut String, m: &MetricDef) {
    let _ = writeln!(
        out,
        "| `{}` | {} | {} | {} |",
        m.key,
        cell(m.unit),
        cell(m.label),
        cell(m.doc)
    );
}

/// The text of `docs/outputs.md`: the time-series columns of each scheme and the metrics.
pub fn outputs_markdown() -> String {
    let mut out = String::from(
        "# Outputs: time-series columns and metrics

<!-- Generated from the log schema and the metric definitions (`coxswain_studies::scenario::docs`);
do not edit by hand: run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test docs`. -->

## `timeseries.csv`

One row per step `k = 0..=N` (every `--log-every`-th), shortest round-trip floats, never `NaN`
or `inf`. The simulator's columns come first and are the same for every controller; the
controller's own diagnostics are declared by the controller: its tracking signals after the
tracking errors, its internal state after the plant's columns, and `D_u_hat`, `D_r_hat` only
for a controller that estimates the lumped unknowns. Metrics and the tracking errors are always
computed from the true state.
",
    );
    let mut seen: Vec<std::any::TypeId> = Vec::new();
    for kind in CONTROLLERS {
        let params = (kind.defaults)();
        let Ok(controller) = params.build(0.01) else {
            continue;
        };
        let family = params.as_any().type_id();
        if seen.contains(&family) {
            let _ = writeln!(
                out,
                "\n### `{}`\n\nThe same columns as the scheme above.",
                kind.scheme
            );
            continue;
        }
        seen.push(family);
        let schema = LogSchema::for_controller(&controller);
        let _ = writeln!(out, "\n### `{}` ({} columns)\n", kind.scheme, schema.len());
        let names: Vec<String> = schema.names().map(|n| format!("`{n}`")).collect();
        let _ = writeln!(out, "{}\n", names.join(", "));
        out.push_str("| column | unit | meaning |\n| --- | --- | --- |\n");
        for c in schema.columns() {
            let _ = writeln!(out, "| `{}` | {} | {} |", c.name, cell(c.unit), cell(c.doc));
        }
        let monitors: Vec<_> = controller
            .channels()
            .iter()
            .filter(|c| c.group == ChannelGroup::Monitor)
            .collect();
        for m in monitors {
            let _ = writeln!(
                out,
                "\nNot logged, watched: `{}` ({}): {} `summary.json` reports its largest value as `max_{}`.",
                m.name, m.unit, m.doc, m.name
            );
        }
    }
    out.push_str("\n## `summary.json`\n\n| key | meaning |\n| --- | --- |\n");
    for (key, doc) in SUMMARY_KEYS {
        let _ = writeln!(out, "| `{key}` | {} |", cell(doc));
    }
    out.push_str(
        "\n### The world models' columns\n\nA run with a `[sensor]` table has the measured state \
         right after `theta_e`; one with an `[actuator]` table has the applied input right after \
         `tau_r`; one with an `[observer]` table (the navigation filter, CONTROL §2, \
         docs/navigation.md) has the filter's estimate after the measured state, then the bias \
         forces when it has bias states, then `nis nis_dof`, for every controller. One that \
         follows a route (`[route]`, BOATS §4, docs/path-following.md) has the route's errors \
         and the guidance after those, with `beta_hat` (ALOS) or `y_int` (ILOS) last.\n\n| column | unit | meaning |\n| --- | --- | --- |\n",
    );
    for c in MEASURED_COLUMNS
        .iter()
        .chain(coxswain::log::NAVIGATION_COLUMNS)
        .chain(coxswain::log::NAVIGATION_BIAS_COLUMNS)
        .chain(coxswain::log::NAVIGATION_NIS_COLUMNS)
        .chain(coxswain::log::PATH_COLUMNS)
        .chain([&coxswain::log::ALOS_COLUMN, &coxswain::log::ILOS_COLUMN])
        .chain(APPLIED_COLUMNS)
    {
        let _ = writeln!(out, "| `{}` | {} | {} |", c.name, cell(c.unit), cell(c.doc));
    }
    out.push_str(
        "\n### A vessel's thrusters' columns\n\nA vessel with `[[thruster]]` tables (BOATS §2, \
         docs/thrusters.md) has the applied input right after `tau_r` (what the thrusters' held \
         shaft speeds produce), `tau_v_applied` when a thruster pushes sideways, then for each \
         thruster, in its file's order and named after it (`n_c_left`, `n_left`, `f_left`, …):\n\n\
         | column | unit | meaning |\n| --- | --- | --- |\n",
    );
    let sway = &coxswain::log::SWAY_APPLIED_COLUMN;
    let _ = writeln!(
        out,
        "| `{}` | {} | {} |",
        sway.name,
        cell(sway.unit),
        cell(sway.doc)
    );
    for (name, unit, doc) in coxswain::log::THRUSTER_COLUMNS {
        let _ = writeln!(out, "| `{name}` | {} | {} |", cell(unit), cell(doc));
    }
    out.push_str(
        "\n## Metrics (`summary.json` → `metrics`)\n\nDefined once (SPEC §12), the same for every \
         controller; integrals by the trapezoid rule over the samples `t_k = k h`. `null` when \
         undefined.\n\n| key | unit | label | definition |\n| --- | --- | --- | --- |\n",
    );
    for m in METRICS {
        metric_row(&mut out, m);
    }
    out.push_str(
        "\n### The world models' metrics\n\nReported (after the metrics above, in `summary.json`, \
         `metrics.md` and `metrics.json`) only for a run that has the model they measure; a run \
         without it has no such key (not `null`).\n\n| key | unit | label | definition |\n\
         | --- | --- | --- | --- |\n",
    );
    for m in WORLD_METRICS {
        metric_row(&mut out, m);
    }
    let (key, unit, label, doc) = coxswain::metrics::THRUSTER_METRIC;
    let _ = writeln!(
        out,
        "| `{key}` | {} | {} | {} |",
        cell(unit),
        cell(label),
        cell(doc)
    );
    out.push_str(
        "\n### Path following's metrics\n\nA run that follows a `[route]` (BOATS §4) is scored on \
         the route's errors: it reports these (after the metrics above, `null` where undefined) \
         and leaves out the metrics above that score the tracking task's `z_e` and `θ_e` (",
    );
    let task: Vec<String> = METRICS
        .iter()
        .filter(|m| m.scores_task)
        .map(|m| format!("`{}`", m.key))
        .collect();
    out.push_str(&task.join(", "));
    out.push_str(
        "), whose point at rest means nothing there. A run that follows no route has none of \
         them.\n\n| key | unit | label | definition |\n| --- | --- | --- | --- |\n",
    );
    for m in ROUTE_METRICS {
        metric_row(&mut out, m);
    }
    let (key, unit, doc) = coxswain::metrics::LEG_TIMES_METRIC;
    let _ = writeln!(
        out,
        "| `{key}` | {} | time per leg | {} (In `summary.json`.) |",
        cell(unit),
        cell(doc)
    );
    out.push_str(
        "\n## Sweeps: `runs.csv`'s failure columns\n\nAfter every other column, empty for a \
         completed run (docs/sweeps.md, \"Why runs fail\").\n\n| column | meaning |\n| --- | --- |\n",
    );
    for (name, doc) in FAILURE_COLUMNS {
        let _ = writeln!(out, "| `{name}` | {} |", cell(doc));
    }
    out.push_str(
        "\n### Failure kinds (`failure_kind`)\n\nThe first bound or check a run tripped; the \
         simulator checks the state's bounds (finite, then `u`, `v`, `r`, the distance) before \
         the controller's step, and its output (finite, then `tau_u`, `tau_r`) after.\n\n\
         | kind | meaning |\n| --- | --- |\n",
    );
    for (kind, doc) in kind_docs() {
        let _ = writeln!(out, "| `{kind}` | {} |", cell(doc));
    }
    out
}
