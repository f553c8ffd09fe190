//! A vessel's thrusters with their allocator (BOATS §2, §3; docs/spec-boats.md), stepped by
//! the simulator once per controller period in place of the generalised-force actuator chain.
//!
//! A period at `t_k`: allocation turns the controller's `τ_c = (τ_u, 0, τ_r)` into each
//! thruster's command `n_c` (and an azimuth's angle); the plant receives, over the period,
//! `τ_applied = Σ column(α_i) f(n_i)` of the shaft speeds `n_i` and angles `α_i` held since the
//! last period; then the shafts and angles move towards their commands (the shaft by
//! `n ← sat(n + (h/T_n)(n_c − n))`, an angle at its rate within its sector). The step logs
//! the speeds it held. Every buffer is sized at [`ThrusterSet::check`]: a period allocates
//! nothing of its own.

use crate::actuator::allocation::pseudo_inverse::Command;
use crate::actuator::allocation::{AllocationKind, AllocationSpec, PseudoInverse, ThrustQp};
use crate::actuator::intern::intern;
use crate::actuator::thruster::{ThrusterKind, ThrusterSpec};
use crate::params::Violation;

/// The most thrusters a vessel may have (so that the run's metrics stay a plain value).
pub const MAX_THRUSTERS: usize = 8;

/// A vessel's thrusters and their allocation, unchecked.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThrusterSet {
    /// The thrusters, in the file's order.
    pub thrusters: Vec<ThrusterSpec>,
    /// The allocation (MSS's pseudo-inverse unless given).
    pub allocation: AllocationSpec,
}

/// What one thruster did at one step, for the logs and metrics.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThrusterSample {
    /// The commanded shaft speed, clipped to `[n_min, n_max]` (rad/s).
    pub n_c: f64,
    /// The shaft speed held over the period (rad/s).
    pub n: f64,
    /// Its thrust over the period (N).
    pub f: f64,
    /// An azimuth's angle over the period (rad; 0 for a fixed thruster).
    pub alpha: f64,
    /// Whether a limit cut what allocation asked of the thruster: the pseudo-inverse's
    /// speed lay at or beyond `n_min` or `n_max`; the QP's thrust lay on a bound (of what the
    /// shaft reaches in one period, which is its full thrust once it is at its limit).
    pub saturated: bool,
}

/// What the thrusters did at one step: the applied generalised force and each thruster's
/// sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterRecord {
    /// `τ_applied = (τ_X, τ_Y, τ_N)` of the held speeds (N, N, N·m).
    pub applied: [f64; 3],
    /// One sample per thruster, in the set's order.
    pub samples: Vec<ThrusterSample>,
    /// Each thruster's metric key, `time_saturated_NAME` (BOATS §2), in the set's order.
    pub metric_keys: Vec<&'static str>,
}

/// The error of checking thruster data that break rules: each broken rule with the index of
/// its thruster (`None`: the set's or the allocation's).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid thrusters: {}", crate::params::join_violations(&.0.iter().map(|(_, v)| v.clone()).collect::<Vec<_>>()))]
pub struct InvalidThrusters(pub Vec<(Option<usize>, Violation)>);

/// The running allocator.
#[derive(Debug, Clone)]
enum Allocator {
    PseudoInverse,
    Qp(Box<ThrustQp>),
}

impl ThrusterSet {
    /// Every rule the set breaks for controller period `step`: each thruster's own
    /// ([`ThrusterSpec::violations`]), with its index; and the set's: at least one thruster,
    /// names distinct, a configuration matrix of full rank (it must reach surge and yaw), the
    /// allocation's data, and no azimuth with `qp` (not available: an azimuth's thrust
    /// direction makes the problem non-convex without the extended-thrust form).
    pub fn violations(&self, step: f64) -> Vec<(Option<usize>, Violation)> {
        let mut out = Vec::new();
        if self.thrusters.is_empty() {
            out.push((
                None,
                Violation::new("thruster", 0.0, "needs at least one thruster"),
            ));
            return out;
        }
        if self.thrusters.len() > MAX_THRUSTERS {
            out.push((
                None,
                Violation::new(
                    "thruster",
                    self.thrusters.len() as f64,
                    format!("at most {MAX_THRUSTERS} thrusters"),
                ),
            ));
        }
        for (i, t) in self.thrusters.iter().enumerate() {
            out.extend(t.violations(step).into_iter().map(|v| (Some(i), v)));
            if self.thrusters[..i].iter().any(|o| o.name == t.name) {
                out.push((
                    Some(i),
                    Violation::new(
                        "name",
                        f64::NAN,
                        format!("{:?} names two thrusters", t.name),
                    ),
                ));
            }
        }
        let columns =
            crate::actuator::allocation::pseudo_inverse::extended_columns(&self.thrusters);
        let reaches = |d: usize| columns.iter().any(|c| c[d] != 0.0);
        if !reaches(0) || !reaches(2) || PseudoInverse::new(&self.thrusters).is_none() {
            out.push((
                None,
                Violation::new(
                    "thruster",
                    self.thrusters.len() as f64,
                    "the thrusters' configuration matrix B must have full rank and reach surge and yaw (BOATS §3)",
                ),
            ));
        }
        out.extend(self.allocation.violations().into_iter().map(|v| (None, v)));
        let azimuth = self
            .thrusters
            .iter()
            .position(|t| matches!(t.kind, ThrusterKind::Azimuth { .. }));
        if self.allocation.kind == AllocationKind::Qp
            && let Some(i) = azimuth
        {
            out.push((
                Some(i),
                Violation::new(
                    "kind",
                    f64::NAN,
                    "\"azimuth\" is not available with allocation kind = \"qp\" (use \"pseudo-inverse\")",
                ),
            ));
        }
        out
    }

    /// Checks the set for controller period `step`; the only way to make [`Thrusters`].
    pub fn check(self, step: f64) -> Result<Thrusters, InvalidThrusters> {
        let v = self.violations(step);
        if !v.is_empty() {
            return Err(InvalidThrusters(v));
        }
        let pinv =
            PseudoInverse::new(&self.thrusters).ok_or_else(|| InvalidThrusters(Vec::new()))?;
        let m = self.thrusters.len();
        let allocator = match self.allocation.kind {
            AllocationKind::PseudoInverse => Allocator::PseudoInverse,
            AllocationKind::Qp => {
                let columns: Vec<[f64; 3]> = self.thrusters.iter().map(|t| t.column(0.0)).collect();
                let a = &self.allocation;
                Allocator::Qp(Box::new(ThrustQp::new(
                    &columns, a.weights, a.epsilon, a.rho,
                )))
            }
        };
        let z = self
            .thrusters
            .iter()
            .map(|t| {
                if t.time_constant > 0.0 {
                    step / t.time_constant
                } else {
                    1.0
                }
            })
            .collect();
        let mut thrusters = Thrusters {
            scratch: vec![0.0; pinv.columns().max(m)],
            pinv,
            allocator,
            z,
            n: vec![0.0; m],
            alpha: vec![0.0; m],
            f_prev: vec![0.0; m],
            lo: vec![0.0; m],
            hi: vec![0.0; m],
            commands: vec![Command::default(); m],
            cut: vec![false; m],
            record: ThrusterRecord {
                applied: [0.0; 3],
                samples: vec![ThrusterSample::default(); m],
                metric_keys: self
                    .thrusters
                    .iter()
                    .map(|t| intern(&format!("time_saturated_{}", t.name)))
                    .collect(),
            },
            step,
            qp_failures: 0,
            set: self,
        };
        thrusters.reset();
        Ok(thrusters)
    }
}

/// Checked thrusters and their state: shaft speeds, azimuth angles, the last allocation.
#[derive(Debug, Clone)]
pub struct Thrusters {
    set: ThrusterSet,
    pinv: PseudoInverse,
    allocator: Allocator,
    /// `h / T_n` per thruster (1 without a time constant).
    z: Vec<f64>,
    n: Vec<f64>,
    alpha: Vec<f64>,
    f_prev: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    scratch: Vec<f64>,
    commands: Vec<Command>,
    /// Whether a limit cut each thruster's request this period.
    cut: Vec<bool>,
    record: ThrusterRecord,
    step: f64,
    qp_failures: usize,
}

impl Thrusters {
    /// The checked data.
    pub fn set(&self) -> &ThrusterSet {
        &self.set
    }

    /// The thrusters.
    pub fn specs(&self) -> &[ThrusterSpec] {
        &self.set.thrusters
    }

    /// The controller period the set was checked for (s).
    pub fn step_length(&self) -> f64 {
        self.step
    }

    /// How many periods the QP found no solution in (each fell back to the pseudo-inverse's
    /// thrusts, clipped to the bounds).
    pub fn qp_failures(&self) -> usize {
        self.qp_failures
    }

    /// Back to rest: every shaft at 0, every azimuth at its initial angle.
    pub fn reset(&mut self) {
        self.n.fill(0.0);
        self.f_prev.fill(0.0);
        self.qp_failures = 0;
        for (a, t) in self.alpha.iter_mut().zip(&self.set.thrusters) {
            *a = match t.kind {
                ThrusterKind::Azimuth { initial, .. } => initial,
                _ => 0.0,
            };
        }
    }

    /// The last step's record (before the first step: at rest).
    pub fn record(&self) -> &ThrusterRecord {
        &self.record
    }

    /// The shaft speeds now (rad/s).
    pub fn speeds(&self) -> &[f64] {
        &self.n
    }

    /// The generalised force of the speeds and angles held now, `Σ column(α_i) f(n_i)`.
    pub fn produced(&self) -> [f64; 3] {
        let mut tau = [0.0; 3];
        for ((t, &n), &a) in self.set.thrusters.iter().zip(&self.n).zip(&self.alpha) {
            let (c, f) = (t.column(a), t.thrust(n));
            for d in 0..3 {
                tau[d] += c[d] * f;
            }
        }
        tau
    }

    /// One period of the controller's `τ_c = (τ_u, τ_r)`: allocates, records what the held
    /// speeds produce, and moves the shafts and angles towards their commands. Returns
    /// `τ_applied = (τ_X, τ_Y, τ_N)` over the period.
    pub fn step(&mut self, tau_c: [f64; 2]) -> [f64; 3] {
        let tau = [tau_c[0], 0.0, tau_c[1]];
        self.allocate(tau);
        self.hold_and_move()
    }

    /// One period of commanded shaft speeds `n_c`, one per thruster in the set's order (the
    /// caller checks the count and that each is finite), in place of allocation: each is
    /// clipped to `[n_min, n_max]` as an allocation's is, and marked saturated when it lies at
    /// or beyond a limit; an azimuth's angle is held. Records what the held speeds produce
    /// and moves the shafts towards the commands, as [`Thrusters::step`] does. Returns
    /// `τ_applied = (τ_X, τ_Y, τ_N)` over the period.
    pub(crate) fn step_speeds(&mut self, n_c: &[f64]) -> [f64; 3] {
        let specs = &self.set.thrusters;
        for (i, (t, &n)) in specs.iter().zip(n_c).enumerate() {
            let margin = 1e-9 * t.n_max.abs().max(t.n_min.abs());
            self.cut[i] = n >= t.n_max - margin || n <= t.n_min + margin;
            // The QP's smoothing term starts from what was commanded, should τ steps follow.
            self.f_prev[i] = t.thrust(n);
            self.commands[i] = Command {
                n_c: n,
                alpha_c: self.alpha[i],
            };
        }
        self.hold_and_move()
    }

    /// The period after the commands are set: records what the held speeds produce, then
    /// moves the shafts and angles towards their commands. Returns `τ_applied`.
    fn hold_and_move(&mut self) -> [f64; 3] {
        let applied = self.produced();
        self.record.applied = applied;
        let h = self.step;
        for i in 0..self.set.thrusters.len() {
            let t = &self.set.thrusters[i];
            let n_c = t.saturate(self.commands[i].n_c);
            self.record.samples[i] = ThrusterSample {
                n_c,
                n: self.n[i],
                f: t.thrust(self.n[i]),
                alpha: self.alpha[i],
                saturated: self.cut[i],
            };
            self.n[i] = t.shaft_step(self.n[i], n_c, self.z[i]);
            if let ThrusterKind::Azimuth { sector, rate, .. } = t.kind {
                let a = self.alpha[i];
                let change = self.commands[i].alpha_c - a;
                let most = rate * h;
                let moved = if change.abs() <= most {
                    change
                } else {
                    most.copysign(change)
                };
                self.alpha[i] = (a + moved).clamp(sector[0], sector[1]);
            }
        }
        applied
    }

    /// The commands of `τ_c` into `self.commands`.
    fn allocate(&mut self, tau: [f64; 3]) {
        let specs = &self.set.thrusters;
        match &mut self.allocator {
            Allocator::PseudoInverse => {
                self.pinv
                    .allocate(specs, tau, &mut self.scratch, &mut self.commands);
                for ((cut, t), c) in self.cut.iter_mut().zip(specs).zip(&self.commands) {
                    let margin = 1e-9 * t.n_max.abs().max(t.n_min.abs());
                    *cut = c.n_c >= t.n_max - margin || c.n_c <= t.n_min + margin;
                }
            }
            Allocator::Qp(qp) => {
                // The bounds of what each shaft reaches in one period from its speed now.
                for (i, t) in specs.iter().enumerate() {
                    let (n, z) = (self.n[i], self.z[i]);
                    self.lo[i] = t.thrust(t.shaft_step(n, t.n_min, z));
                    self.hi[i] = t.thrust(t.shaft_step(n, t.n_max, z));
                }
                let m = specs.len();
                let f = &mut self.scratch[..m];
                if !qp.solve(tau, &self.f_prev, &self.lo, &self.hi, f) {
                    self.qp_failures += 1;
                    self.pinv.thrusts(tau, f);
                    for (i, v) in f.iter_mut().enumerate() {
                        *v = v.clamp(self.lo[i], self.hi[i]);
                    }
                }
                for (i, t) in specs.iter().enumerate() {
                    let margin = 1e-9 * (self.hi[i] - self.lo[i]);
                    self.cut[i] = f[i] >= self.hi[i] - margin || f[i] <= self.lo[i] + margin;
                    self.f_prev[i] = f[i];
                    self.commands[i] = Command {
                        n_c: t.speed_for(f[i]),
                        alpha_c: 0.0,
                    };
                }
            }
        }
    }
}
