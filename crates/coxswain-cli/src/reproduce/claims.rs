//! The paper's claims (SPEC §10–11, §13), each checked against one case's runs, with the
//! numbers that decide it: every verdict follows from the claim's `inputs` alone, which
//! `metrics.json` holds (`claims[]`).
//!
//! A claim whose measure has several thresholds (settling at several bands, the time to
//! several fractions of the initial error) is confirmed when every measure agrees with it,
//! confirmed in part when some do, and not confirmed when none does.

use coxswain::metrics::Metrics;
use coxswain::reference::Reference;
use serde_json::{Value, json};

use super::report::{Claim, Verdict};
use crate::theory::section::{CaseTheory, ErrorMeasures};
use coxswain_studies::compare::ComparedRun;
use coxswain_studies::output::{format_significant as fmt, json_number};
use coxswain_studies::theory::bands::earlier;
use coxswain_studies::theory::convergence::Verdict as Convergence;

fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 && (a / b).is_finite() => Some(a / b),
        _ => None,
    }
}

fn window_max(run: &ComparedRun, column: &str, from: f64, to: f64) -> f64 {
    let trace = &run.trace;
    trace
        .col("t")
        .iter()
        .zip(trace.col(column))
        .filter(|(t, _)| **t >= from && **t <= to)
        .map(|(_, v)| v.abs())
        .fold(0.0, f64::max)
}

fn window_mean(run: &ComparedRun, column: &str, from: f64) -> f64 {
    let trace = &run.trace;
    let (sum, n) = trace
        .col("t")
        .iter()
        .zip(trace.col(column))
        .filter(|(t, _)| **t >= from)
        .fold((0.0, 0usize), |(s, n), (_, v)| (s + v, n + 1));
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

fn times(v: &[(f64, Option<f64>)]) -> Value {
    v.iter().map(|(x, t)| json!([x, json_number(*t)])).collect()
}

/// "`a` converges faster than `b`": earlier at every band and fraction, and a smaller IAE.
/// A band (or fraction) that only one of the two settles into measures accuracy, not speed:
/// it counts as a measure that the claim does not win. Returns (verdict, evidence, inputs).
fn faster(a: &ErrorMeasures, b: &ErrorMeasures) -> (Verdict, String, Value) {
    let pairs = a
        .settling
        .bands
        .iter()
        .zip(&b.settling.bands)
        .chain(a.settling.fractions.iter().zip(&b.settling.fractions));
    let (mut won, mut of, mut one_only) = (0, 0, 0);
    for ((_, ta), (_, tb)) in pairs {
        of += 1;
        if ta.is_some() && tb.is_some() {
            won += usize::from(earlier(*ta, *tb));
        } else if ta.is_some() || tb.is_some() {
            one_only += 1;
        }
    }
    of += 1;
    if a.iae_z_e < b.iae_z_e {
        won += 1;
    }
    let show = |v: &[(f64, Option<f64>)]| {
        v.iter()
            .map(|(_, t)| t.map_or("never".to_owned(), |t| fmt(Some(t))))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let evidence = format!(
        "settling at ±{} m: {} s vs {} s; to {} of |z_e(0)|: {} s vs {} s; IAE {} vs {} m·s; \
         earlier or smaller in {won} of {of} ({one_only} settled by one run only: accuracy, \
         not speed)",
        a.settling
            .bands
            .iter()
            .map(|(b, _)| b.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        show(&a.settling.bands),
        show(&b.settling.bands),
        a.settling
            .fractions
            .iter()
            .map(|(f, _)| format!("{} %", f * 100.0))
            .collect::<Vec<_>>()
            .join(", "),
        show(&a.settling.fractions),
        show(&b.settling.fractions),
        fmt(Some(a.iae_z_e)),
        fmt(Some(b.iae_z_e)),
    );
    let inputs = json!({
        "first": a.key, "second": b.key,
        "settling_z_e": [times(&a.settling.bands), times(&b.settling.bands)],
        "fraction_times_z_e": [times(&a.settling.fractions), times(&b.settling.fractions)],
        "iae_z_e": [json_number(Some(a.iae_z_e)), json_number(Some(b.iae_z_e))],
    });
    (Verdict::of_count(won, of), evidence, inputs)
}

/// The paper's claims for case `case`: its FT-ORDCL and FT-NN runs and what the theory
/// measures of them (`theory.runs`: FT-ORDCL, FT-NN, FT-ORDCL without the finite-time terms).
pub fn claims(case: u32, ordcl: &ComparedRun, nn: &ComparedRun, theory: &CaseTheory) -> Vec<Claim> {
    let (a, b) = (&ordcl.outcome.metrics, &nn.outcome.metrics);
    let completed = [ordcl.outcome.error.is_none(), nn.outcome.error.is_none()];
    let both_completed = completed[0] && completed[1];
    let mut out = Vec::new();
    let mut push = |id: &str, text: String, verdict: Verdict, evidence: String, inputs: Value| {
        out.push(Claim {
            id: format!("case{case}-{id}"),
            text,
            verdict,
            evidence,
            inputs,
        });
    };
    let lt = |x: Option<f64>, y: Option<f64>| matches!((x, y), (Some(x), Some(y)) if x < y);
    let track = |m: &Metrics| {
        m.ss_max_abs_z_e.is_some_and(|z| z < 1.0) && m.ss_max_abs_theta_e.is_some_and(|t| t < 0.05)
    };
    push(
        "track",
        format!(
            "Case {case}: both schemes track the circle (steady max |z_e| < 1 m and |θ_e| < 0.05 rad over the last 100 s)."
        ),
        Verdict::of(both_completed && track(a) && track(b)),
        format!(
            "FT-ORDCL {} m / {} rad, FT-NN {} m / {} rad",
            fmt(a.ss_max_abs_z_e),
            fmt(a.ss_max_abs_theta_e),
            fmt(b.ss_max_abs_z_e),
            fmt(b.ss_max_abs_theta_e)
        ),
        json!({
            "completed": completed,
            "ss_max_abs_z_e": [json_number(a.ss_max_abs_z_e), json_number(b.ss_max_abs_z_e)],
            "ss_max_abs_theta_e": [json_number(a.ss_max_abs_theta_e), json_number(b.ss_max_abs_theta_e)],
        }),
    );
    let [t_ordcl, t_nn, t_ablated] = &theory.runs[..] else {
        unreachable!("the theory measures FT-ORDCL, FT-NN and the ablation")
    };
    let (verdict, evidence, inputs) = faster(t_ordcl, t_nn);
    push(
        "faster",
        format!(
            "Case {case}: FT-ORDCL converges faster than FT-NN (z_e settles earlier at every band and reaches each fraction of its initial value earlier, both runs settling there, and a smaller IAE of z_e)."
        ),
        verdict,
        evidence,
        inputs,
    );
    push(
        "accurate",
        format!(
            "Case {case}: FT-ORDCL tracks more accurately (smaller steady-state |z_e| and |θ_e|)."
        ),
        Verdict::of(
            lt(a.ss_max_abs_z_e, b.ss_max_abs_z_e)
                && lt(a.ss_max_abs_theta_e, b.ss_max_abs_theta_e),
        ),
        format!(
            "steady max |z_e| ratio {}, |θ_e| ratio {} (FT-ORDCL / FT-NN)",
            fmt(ratio(a.ss_max_abs_z_e, b.ss_max_abs_z_e)),
            fmt(ratio(a.ss_max_abs_theta_e, b.ss_max_abs_theta_e))
        ),
        json!({
            "ss_max_abs_z_e": [json_number(a.ss_max_abs_z_e), json_number(b.ss_max_abs_z_e)],
            "ss_max_abs_theta_e": [json_number(a.ss_max_abs_theta_e), json_number(b.ss_max_abs_theta_e)],
        }),
    );
    push(
        "estimate",
        format!(
            "Case {case}: FT-ORDCL estimates D_u and D_r more precisely (smaller RMS estimation errors after 50 s)."
        ),
        Verdict::of(lt(a.rms_D_u_error, b.rms_D_u_error) && lt(a.rms_D_r_error, b.rms_D_r_error)),
        format!(
            "RMS D_u error {} vs {} N; RMS D_r error {} vs {} N·m",
            fmt(a.rms_D_u_error),
            fmt(b.rms_D_u_error),
            fmt(a.rms_D_r_error),
            fmt(b.rms_D_r_error)
        ),
        json!({
            "rms_D_u_error": [json_number(a.rms_D_u_error), json_number(b.rms_D_u_error)],
            "rms_D_r_error": [json_number(a.rms_D_r_error), json_number(b.rms_D_r_error)],
        }),
    );
    let horizon = ordcl.scenario.duration;
    let channels = ["W_u_norm", "W_r_norm", "tau_u", "tau_r"];
    let thirds = |r: &ComparedRun| -> Vec<[f64; 2]> {
        channels
            .iter()
            .map(|c| {
                [
                    window_max(r, c, horizon / 3.0, horizon - horizon / 3.0),
                    window_max(r, c, horizon - horizon / 3.0, horizon),
                ]
            })
            .collect()
    };
    let bounded = |m: &[[f64; 2]]| {
        m.iter()
            .all(|[middle, late]| late.is_finite() && *late <= 1.05 * middle.max(f64::MIN_POSITIVE))
    };
    let (ta, tb) = (thirds(ordcl), thirds(nn));
    push(
        "bounded",
        format!(
            "Case {case}: weights and inputs stay bounded (no max of ‖Ŵ‖ or |τ| over the last third of the run exceeds the middle third's by more than 5 %)."
        ),
        Verdict::of(both_completed && bounded(&ta) && bounded(&tb)),
        format!(
            "FT-ORDCL max ‖Ŵ_u‖ {} N, max |τ_u| {} N; FT-NN max ‖Ŵ_u‖ {} N, max |τ_u| {} N",
            fmt(Some(window_max(ordcl, "W_u_norm", 0.0, horizon))),
            fmt(Some(a.max_abs_tau_u)),
            fmt(Some(window_max(nn, "W_u_norm", 0.0, horizon))),
            fmt(Some(b.max_abs_tau_u))
        ),
        json!({
            "completed": completed,
            "channels": channels,
            "middle_late_max": [ta, tb],
        }),
    );
    let z_ratio = ratio(b.ss_max_abs_z_e, a.ss_max_abs_z_e);
    let d_ratio = ratio(b.rms_D_u_error, a.rms_D_u_error);
    push(
        "two-orders",
        format!(
            "Case {case} (SPEC §11): FT-ORDCL's steady z_e and D̂_u error are roughly two orders of magnitude smaller than FT-NN's (ratio ≥ 30)."
        ),
        Verdict::of(z_ratio.is_some_and(|r| r >= 30.0) && d_ratio.is_some_and(|r| r >= 30.0)),
        format!(
            "FT-NN / FT-ORDCL: steady max |z_e| {}×, RMS D_u error {}×",
            fmt(z_ratio),
            fmt(d_ratio)
        ),
        json!({
            "ss_max_abs_z_e": [json_number(a.ss_max_abs_z_e), json_number(b.ss_max_abs_z_e)],
            "rms_D_u_error": [json_number(a.rms_D_u_error), json_number(b.rms_D_u_error)],
        }),
    );
    let end = ordcl.scenario.reference.sample(horizon);
    let speed = end.x_d_dot.hypot(end.y_d_dot);
    let mean_u = window_mean(ordcl, "u", horizon - 100.0);
    push(
        "astern",
        format!(
            "Case {case} (SPEC §11): the vessel settles sailing astern at the reference speed (mean u over the last 100 s within 0.1 m/s of −{speed} m/s)."
        ),
        Verdict::of((mean_u + speed).abs() < 0.1),
        format!("FT-ORDCL mean u = {mean_u:.4} m/s"),
        json!({"mean_u": json_number(Some(mean_u)), "speed": json_number(Some(speed))}),
    );
    // Theorem 1: finite-time convergence, for each scheme by its certificate and by the decay
    // of its errors.
    let finite = [t_ordcl, t_nn]
        .iter()
        .flat_map(|r| {
            let holds = r
                .certificate
                .as_ref()
                .is_some_and(|c| c.certificate.holds());
            [
                holds,
                r.z_e.verdict == Convergence::FiniteTime,
                r.theta_e.verdict == Convergence::FiniteTime,
            ]
        })
        .collect::<Vec<_>>();
    let describe = |r: &ErrorMeasures| {
        let cert = r.certificate.as_ref().map(|c| &c.certificate);
        format!(
            "{}: a = {}, h = {} ({}); z_e {} (rate {} /s, slope {}), θ_e {}",
            r.label,
            fmt(cert.map(|c| c.a)),
            fmt(cert.map(|c| c.h)),
            if cert.is_some_and(|c| c.holds()) {
                "premises hold"
            } else {
                "a premise fails"
            },
            r.z_e.verdict.name(),
            fmt(r.z_e.rate),
            fmt(r.z_e.slope),
            r.theta_e.verdict.name(),
        )
    };
    push(
        "finite-time",
        format!(
            "Case {case} (Theorem 1): the tracking errors of both schemes converge in finite time (the certificate's premises hold, and z_e and θ_e decay faster than exponentially)."
        ),
        Verdict::of_count(finite.iter().filter(|f| **f).count(), finite.len()),
        format!("{}; {}", describe(t_ordcl), describe(t_nn)),
        json!({
            "runs": [t_ordcl.key, t_nn.key],
            "premises_hold": [finite[0], finite[3]],
            "convergence_z_e": [t_ordcl.z_e.verdict.name(), t_nn.z_e.verdict.name()],
            "convergence_theta_e": [t_ordcl.theta_e.verdict.name(), t_nn.theta_e.verdict.name()],
        }),
    );
    let (verdict, evidence, inputs) = faster(t_ordcl, t_ablated);
    push(
        "finite-time-terms",
        format!(
            "Case {case}: the finite-time terms make FT-ORDCL converge faster than without them (k_z1 = k_θ1 = k_u1 = k_r1 = 0), by the same measures."
        ),
        verdict,
        format!(
            "{evidence}; without them z_e is {} (rate {} /s)",
            t_ablated.z_e.verdict.name(),
            fmt(t_ablated.z_e.rate)
        ),
        inputs,
    );
    out
}
