//! Every key of a tune file, once ([`TUNE_KEYS`]): the reader checks against it and
//! docs/tune.md's key table is generated from it.

/// One key of a tune file: its name, type, default and meaning (docs/tune.md's table).
#[derive(Debug, Clone, Copy)]
pub struct TuneKey {
    /// The key (`tune.<parameter>` stands for each parameter's table).
    pub key: &'static str,
    /// The TOML type.
    pub type_name: &'static str,
    /// The default, or `required`.
    pub default: &'static str,
    /// What it means, and its rule.
    pub doc: &'static str,
}

/// Every key of a tune file.
pub const TUNE_KEYS: &[TuneKey] = &[
    TuneKey {
        key: "name",
        type_name: "string",
        default: "the file stem",
        doc: "The study's name (in the outputs).",
    },
    TuneKey {
        key: "base",
        type_name: "string",
        default: "required",
        doc: "The base scenario file, relative to the tune file's directory; as a sweep's `base`.",
    },
    TuneKey {
        key: "base_overrides",
        type_name: "table",
        default: "none",
        doc: "Scenario keys applied on top of the base file; as a sweep's `[base_overrides]`.",
    },
    TuneKey {
        key: "vary",
        type_name: "table",
        default: "none",
        doc: "What each draw varies, `KEY = { uniform = [a, b] }` and the other distributions; as a sweep's `[vary]` (docs/sweeps.md).",
    },
    TuneKey {
        key: "train_runs",
        type_name: "integer",
        default: "required",
        doc: "Training draws: every evaluation runs the candidate on draws 0..train_runs. 1 to 100000.",
    },
    TuneKey {
        key: "train_seed",
        type_name: "integer",
        default: "required",
        doc: "The training draws' seed (ChaCha8 seeded with it, stream k for draw k, as a sweep's `seed`). >= 0.",
    },
    TuneKey {
        key: "validate_runs",
        type_name: "integer",
        default: "required",
        doc: "Validation draws: default and tuned are compared on draws 0..validate_runs of the validation seed. 1 to 1000000.",
    },
    TuneKey {
        key: "validate_seed",
        type_name: "integer",
        default: "required",
        doc: "The validation draws' seed. >= 0 and not `train_seed`: the two sets of draws come from differently keyed ChaCha generators, so no validation draw repeats a training draw's values.",
    },
    TuneKey {
        key: "tune",
        type_name: "table",
        default: "required",
        doc: "The parameters, at least one: `KEY = { min = a, max = b, scale = \"linear\" }`; KEY is a key of the controller (`controller.k_pu`, …) or of the navigation filter (`observer.q_u`, …), as its `[vary]` name, not drawn in `[vary]`; the task, the plant, the conditions and the scoring are refused (see `co_design`).",
    },
    TuneKey {
        key: "co_design",
        type_name: "boolean",
        default: "false",
        doc: "Whether the actuator's keys (`actuator.tau_u_max`, …) may be tuned with the gains: a study that sizes the actuator. Without it only the controller's keys (`controller.<key>`) and the navigation filter's (`observer.<key>`) are tunable.",
    },
    TuneKey {
        key: "tune.KEY.min",
        type_name: "number",
        default: "required",
        doc: "The lower bound (finite; the base scenario with it must pass the scenario's rules).",
    },
    TuneKey {
        key: "tune.KEY.max",
        type_name: "number",
        default: "required",
        doc: "The upper bound (finite, > min; the base scenario with it must pass the scenario's rules).",
    },
    TuneKey {
        key: "tune.KEY.scale",
        type_name: "string",
        default: "\"linear\"",
        doc: "`\"linear\"` or `\"log\"` (searched in ln KEY; then min > 0).",
    },
    TuneKey {
        key: "objective",
        type_name: "string",
        default: "required",
        doc: "What is minimised over the training draws: a sum of weighted aggregates of metrics, e.g. `mean(iae_z_e)`, `quantile(ss_max_abs_z_e, 0.9) + 0.5 * mean(iae_theta_e)` (grammar below).",
    },
    TuneKey {
        key: "failure_penalty",
        type_name: "number",
        default: "required",
        doc: "Added to the objective per failed training run (a fault, or a candidate that breaks a scenario rule; with `epsilon`, per failure beyond the floor(epsilon train_runs) allowed). Finite, >= 0, in the objective's unit.",
    },
    TuneKey {
        key: "epsilon",
        type_name: "number",
        default: "none",
        doc: "The chance constraint P(fail) <= epsilon, 0 < epsilon < 1: a candidate's first floor(epsilon train_runs) training failures pay no `failure_penalty`, and the winner must be certified on fresh draws (its Clopper–Pearson one-sided 95 % upper bound <= epsilon). Without it the objective pays for every failure and nothing is certified.",
    },
    TuneKey {
        key: "certify_runs",
        type_name: "integer",
        default: "the fewest that can certify",
        doc: "With `epsilon`: the certification draws, at least the fewest whose bound with no failure is <= epsilon (ceil(ln 0.05 / ln(1 - epsilon)): 59 for 5 %), at most 1000000.",
    },
    TuneKey {
        key: "certify_seed",
        type_name: "integer",
        default: "required with `epsilon`",
        doc: "With `epsilon`: the certification draws' seed, >= 0, neither `train_seed` nor `validate_seed` (draws the search and the validation never see).",
    },
    TuneKey {
        key: "certify_candidates",
        type_name: "integer",
        default: "5",
        doc: "With `epsilon`: the most candidates the certification race runs, best training objective first. 1 to 1000.",
    },
    TuneKey {
        key: "margins",
        type_name: "table",
        default: "none",
        doc: "Margins, `KEY = { limit = x }` (a constraint: a training run past the limit counts as failed) or `KEY = { limit = x, weight = w }` (a penalty: w times the mean excess over the limit added to the objective); KEY is `max_abs_theta_e` (default limit π/2), `time_saturated_u`, `time_saturated_r` (with an [actuator]) or `peak_abs_alpha_u` (a controller with the alpha_u column). Limits and weights finite and > 0.",
    },
    TuneKey {
        key: "strata",
        type_name: "table",
        default: "none",
        doc: "Hard-corner sampling: the training draws stratified over one drawn factor, `{ factor = KEY, edges = [a, …, b], runs = [n0, …], weights = [w0, …] }`. Training only: the certification and the validation draw the true distribution.",
    },
    TuneKey {
        key: "strata.factor",
        type_name: "string",
        default: "required",
        doc: "The stratified factor: a key drawn in `[vary]` with `uniform = [a, b]`.",
    },
    TuneKey {
        key: "strata.edges",
        type_name: "array of numbers",
        default: "required",
        doc: "The strata's edges, increasing from the drawn range's a to its b, at least one between: stratum h is edges[h] to edges[h + 1], where the factor is drawn uniformly.",
    },
    TuneKey {
        key: "strata.runs",
        type_name: "array of integers",
        default: "required",
        doc: "The training draws of each stratum, in order (draws 0..runs[0] are the first's): each >= 1, summing to `train_runs`.",
    },
    TuneKey {
        key: "strata.weights",
        type_name: "array of numbers",
        default: "each stratum's mass, (edges[h + 1] - edges[h]) / (b - a)",
        doc: "Each stratum's probability in the estimates (a training run of stratum h weighs weights[h] / runs[h]): each >= 0, summing to 1.",
    },
    TuneKey {
        key: "optimizer",
        type_name: "string",
        default: "\"cmaes\"",
        doc: "The optimizer: `\"cmaes\"` (the only one).",
    },
    TuneKey {
        key: "budget",
        type_name: "integer",
        default: "required",
        doc: "Evaluations (candidates), each over every training draw. >= population, <= 1000000.",
    },
    TuneKey {
        key: "seed",
        type_name: "integer",
        default: "0",
        doc: "The optimizer's seed (its ChaCha8 generator). >= 0. The same file gives the same result, byte for byte.",
    },
    TuneKey {
        key: "restarts",
        type_name: "integer",
        default: "1",
        doc: "Independent optimizer runs sharing the budget (plain restarts: each from the base scenario's values with `sigma0`, seeds `seed`, `seed + 1`, …; floor(budget / restarts / population) whole generations each, the last taking the rest). The best is the best of all; the summary gives each run's best. 1 to 100, each run at least one generation.",
    },
    TuneKey {
        key: "population",
        type_name: "integer",
        default: "4 + floor(3 ln n)",
        doc: "Candidates per generation λ (n = the number of parameters). 2 to budget.",
    },
    TuneKey {
        key: "sigma0",
        type_name: "number",
        default: "0.3",
        doc: "The initial step size, as a fraction of each parameter's range (in its scale). > 0, <= 1.",
    },
];

/// The top-level keys a tune file may have.
pub fn top_keys() -> Vec<&'static str> {
    TUNE_KEYS
        .iter()
        .map(|k| k.key)
        .filter(|k| !k.contains('.'))
        .collect()
}
