//! FT-ORDCL: the finite-time composite neural controller driven by online recorded data
//! (SPEC §5–9), and its baseline FT-NN (the same controller with `k_wu = k_wr = 0`).
//!
//! - [`params`]: [`FtOrdclParams`], their key definitions and rules, [`Scheme`];
//! - [`window`]: the recorded-data window of (21), (22), (36), (37);
//! - [`observer`]: the disturbance observers (25), (40).
//!
//! Theorem 1's certificate of a run is [`crate::control::certificate`].

pub mod observer;
pub mod params;
pub mod window;

use self::observer::DisturbanceObserver;
use self::window::{PendingScalars, RecordedWindow, WindowSample};
use crate::control::anti_windup::AntiWindup;
use crate::control::controller::{
    ANTI_WINDUP_CHANNELS, Channel, ChannelFigure, ChannelGroup, ChannelPanel, ControlError,
    ControlInput, ControlOutput, Controller, ControllerParams, InvalidParams,
    VIRTUAL_CONTROL_CHANNELS, Watch,
};
use crate::control::front_end::FrontEnd;
use crate::guidance::tracking::smooth_sign;
use crate::params::Violation;
use crate::rbf::RbfBasis;

pub use params::{FtOrdclParams, MAX_RBF_NODES, MAX_WINDOW_VALUES, Scheme, ValidFtOrdclParams};

/// FT-ORDCL's diagnostic channels, in the order [`Controller::step`] writes them.
pub const CHANNELS: &[Channel] = &[
    VIRTUAL_CONTROL_CHANNELS[0],
    VIRTUAL_CONTROL_CHANNELS[1],
    VIRTUAL_CONTROL_CHANNELS[2],
    VIRTUAL_CONTROL_CHANNELS[3],
    Channel {
        name: "W_u_norm",
        unit: "N",
        doc: "‖Ŵ_u‖, the surge weights' norm before the step's update (24).",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "W_r_norm",
        unit: "N·m",
        doc: "‖Ŵ_r‖, the yaw weights' norm before the step's update (39).",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "E_u",
        unit: "N·s",
        doc: "Prediction error E_u (20) of the recorded data.",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "E_r",
        unit: "N·m·s",
        doc: "Prediction error E_r (35) of the recorded data.",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "weight_update_stability",
        unit: "1",
        doc: "The larger of h·γ_u·k_wu·‖p_u‖² and h·γ_r·k_wr·‖p_r‖²: forward Euler of (24), (39) is stable below 2.",
        group: ChannelGroup::Monitor,
        watch: Some(Watch {
            warn_above: 1.0,
            label: "weight-update stability number h*gamma*k_w*|p|^2",
            note: "the run fails at 2",
            advice: "consider a smaller step or tau_d, or a smaller gamma or k_w",
        }),
    },
];

/// The figure FT-ORDCL and FT-NN ask for beyond every run's: the norms of the two networks'
/// weights, `W_u_norm` and `W_r_norm`, over the whole run.
pub const FIGURES: &[ChannelFigure] = &[ChannelFigure {
    slug: "weights",
    title: "norms of the neural-network weights ‖Ŵ_u‖ and ‖Ŵ_r‖",
    caption: "The Euclidean norms of the weight vectors of the surge and yaw networks over the \
              whole run.",
    comparison_note: "Both start at zero. Look for: the weights stay bounded for both schemes; \
                      with the recorded-data term FT-ORDCL's weights settle to values that \
                      explain the recorded data, whereas FT-NN's are driven by the tracking \
                      errors alone.",
    panels: &[
        ChannelPanel {
            channel: &CHANNELS[4],
            symbol: "‖Ŵ_u‖",
            what: "surge network",
        },
        ChannelPanel {
            channel: &CHANNELS[5],
            symbol: "‖Ŵ_r‖",
            what: "yaw network",
        },
    ],
}];

/// FT-ORDCL's channels with anti-windup on: [`CHANNELS`], then `xi_u`, `xi_r` (CONTROL §1).
pub const CHANNELS_ANTI_WINDUP: &[Channel] = &[
    CHANNELS[0],
    CHANNELS[1],
    CHANNELS[2],
    CHANNELS[3],
    CHANNELS[4],
    CHANNELS[5],
    CHANNELS[6],
    CHANNELS[7],
    CHANNELS[8],
    ANTI_WINDUP_CHANNELS[0],
    ANTI_WINDUP_CHANNELS[1],
];

/// The observers (25), (40), set from the first measurement.
#[derive(Debug, Clone, Copy)]
struct Observers {
    u: DisturbanceObserver,
    r: DisturbanceObserver,
}

/// The FT-ORDCL controller (FT-NN when `k_wu = k_wr = 0`).
///
/// Call [`Controller::step`] once per period `h` at `t_k = k h`; the first call initialises the
/// filters (`a(0) = α(0)`) and observers (`d̂(0) = 0`) from the measurement. One step allocates
/// nothing: the basis, the window and both weight vectors are sized at construction.
///
/// With anti-windup on (CONTROL §1, [`crate::control::anti_windup`]), `ũ_e = u_e − ξ_u` and
/// `r̃_e = r_e − ξ_r` replace the velocity errors in the laws (18), (33), in the tracking-error
/// terms of the weight updates (24), (39) and of the observers (25b), (40b); the observers
/// are driven by the input the controller believes delivered, `τ̄ = τ + Δτ`, and the
/// recorded-data integrands of (22), (37) subtract `Δτ` (so that `E_u`, `E_r` stay prediction
/// errors of the unknowns (42) under saturation: `D_u = m11 u̇_e + m11 α̇_u − τ̄_u`). The
/// window keeps the measured `u_e`, `r_e`. While saturated the adaptation therefore learns
/// from the modified error, not from the error the actuator could not remove.
///
/// On the reference 5 × 3 × 3 grid every pass over the nodes has a compile-time length (the
/// basis by [`RbfBasis::evaluate_fixed`], the window by
/// [`RecordedWindow::push_basis_fixed`], the sums, the weight update), so the compiler unrolls
/// and vectorises them. The two networks' weights are stored side by side, so that each
/// operation on a node serves both (a pair of lanes); the update also sums the new weights'
/// squares, which the next step needs. Every sum over the nodes runs in four (`LANES`) interleaved
/// partial sums (node `h` in lane `h mod 4`, the lanes combined as `(l₀ + l₁) + (l₂ + l₃)`), an
/// order this code fixes, so that the generic and the fixed-length paths, and every
/// instruction set, give the same bits.
#[derive(Debug, Clone)]
pub struct FtOrdcl {
    params: FtOrdclParams,
    step: f64,
    basis: RbfBasis,
    /// Whether the basis has the reference 5 × 3 × 3 grid (the fixed-size node sweep).
    reference_grid: bool,
    window: RecordedWindow,
    phi: Vec<f64>,
    p: Vec<f64>,
    /// `[Ŵ_u,h, Ŵ_r,h]` for every node `h`.
    w: Vec<[f64; 2]>,
    /// `[‖Ŵ_u‖², ‖Ŵ_r‖²]` of the current weights, each summed in [`LANES`] partial sums.
    w_sq: [f64; 2],
    /// Guidance, α̇ filters, `u_e`, `r_e` (CONTROL §4).
    front: FrontEnd,
    observers: Option<Observers>,
    /// The auxiliary system of CONTROL §1, when on.
    anti_windup: Option<AntiWindup>,
}

/// The number of nodes of the reference grid (SPEC §9): 5 × 3 × 3.
const REFERENCE_NODES: usize = 45;

impl FtOrdcl {
    /// A controller from checked parameters.
    pub fn new(valid: ValidFtOrdclParams) -> Self {
        let step = valid.step();
        let params = valid.params().clone();
        let basis = RbfBasis::new(params.rbf.clone());
        let n = basis.len();
        let window = RecordedWindow::new(params.window_intervals(step), n);
        let reference_grid = basis.shape() == [5, 3, 3];
        let front = FrontEnd::new(params.guidance, params.t_f);
        let anti_windup = AntiWindup::new(&params.anti_windup, params.m11, params.m33, step);
        let mut controller = Self {
            params,
            step,
            basis,
            reference_grid,
            window,
            phi: vec![0.0; n],
            p: vec![0.0; n],
            w: vec![[0.0; 2]; n],
            w_sq: [0.0; 2],
            front,
            observers: None,
            anti_windup,
        };
        controller.load_initial_weights();
        controller
    }

    /// Checks `params` for period `step` and builds the controller.
    pub fn from_params(params: FtOrdclParams, step: f64) -> Result<Self, InvalidParams> {
        Ok(Self::new(params.check(step)?))
    }

    /// The parameters.
    pub fn params(&self) -> &FtOrdclParams {
        &self.params
    }

    /// The controller period `h` (s).
    pub fn period(&self) -> f64 {
        self.step
    }

    /// The surge weights `Ŵ_u`, in node order.
    pub fn weights_u(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.w.iter().map(|w| w[0])
    }

    /// The yaw weights `Ŵ_r`, in node order.
    pub fn weights_r(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.w.iter().map(|w| w[1])
    }

    /// The basis `Φ` of the last step.
    pub fn basis_values(&self) -> &[f64] {
        &self.phi
    }

    /// The window integral `p = ∫ Φ dτ` (21) of the last step.
    pub fn window_basis_integral(&self) -> &[f64] {
        &self.p
    }

    /// The recorded-data window.
    pub fn window(&self) -> &RecordedWindow {
        &self.window
    }

    /// The anti-windup states `(ξ_u, ξ_r)` the next step will use (`None` when off).
    pub fn anti_windup_states(&self) -> Option<[f64; 2]> {
        self.anti_windup.as_ref().map(AntiWindup::xi)
    }

    /// Sets `Ŵ_u`, `Ŵ_r` to their configured initial values (zeros when none are given), and
    /// `Φ`, `p` to zeros.
    fn load_initial_weights(&mut self) {
        let initial = [
            &self.params.initial_weights_u,
            &self.params.initial_weights_r,
        ];
        for (h, w) in self.w.iter_mut().enumerate() {
            *w = initial.map(|weights| weights.get(h).copied().unwrap_or(0.0));
        }
        // The squares as the update sums them: `c = 1`, `a = b = 0` leaves every weight as it
        // is (`1·w + 0 + 0 = w`), so this is the update's own sum of squares.
        let identity = WeightUpdate {
            a: [0.0; 2],
            b: [0.0; 2],
            c: [1.0; 2],
        };
        self.phi.fill(0.0);
        self.p.fill(0.0);
        self.w_sq = identity.apply(&mut self.w, &self.phi, &self.p);
    }
}

/// The sums over the basis nodes that one step needs besides `‖Ŵ_u‖²`, `‖Ŵ_r‖²` (which the
/// previous step's update summed): `[Ŵ_uᵀΦ, Ŵ_rᵀΦ]`, `[Ŵ_uᵀp, Ŵ_rᵀp]` and `‖p‖²`.
#[derive(Debug, Clone, Copy, Default)]
struct NodeSums {
    w_phi: [f64; 2],
    w_p: [f64; 2],
    p_sq: f64,
}

impl NodeSums {
    /// Adds node `h`'s terms: its weights `w = [Ŵ_u,h, Ŵ_r,h]`, `Φ_h` and `p_h`.
    #[inline(always)]
    fn add(&mut self, w: [f64; 2], phi: f64, p: f64) {
        let [w_u, w_r] = w;
        self.w_phi = [self.w_phi[0] + w_u * phi, self.w_phi[1] + w_r * phi];
        self.w_p = [self.w_p[0] + w_u * p, self.w_p[1] + w_r * p];
        self.p_sq += p * p;
    }

    /// All sums in one pass over the nodes, in [`LANES`] interleaved partial sums: node `h` is
    /// added to lane `h mod LANES` (in node order within the lane), and the lanes are combined
    /// as `(l₀ + l₁) + (l₂ + l₃)`. Independent lanes let the additions overlap instead of each
    /// waiting on the previous one, and the order is fixed by this code, not by the machine.
    #[inline(always)]
    fn of(phi: &[f64], p: &[f64], w: &[[f64; 2]]) -> Self {
        let mut lanes = [Self::default(); LANES];
        let (phi4, p4, w4) = (
            phi.chunks_exact(LANES),
            p.chunks_exact(LANES),
            w.chunks_exact(LANES),
        );
        let tail = (phi4.remainder(), p4.remainder(), w4.remainder());
        for ((phi, p), w) in phi4.zip(p4).zip(w4) {
            for (lane, ((&phi, &p), &w)) in lanes.iter_mut().zip(phi.iter().zip(p).zip(w)) {
                lane.add(w, phi, p);
            }
        }
        for (lane, ((&phi, &p), &w)) in lanes.iter_mut().zip(tail.0.iter().zip(tail.1).zip(tail.2))
        {
            lane.add(w, phi, p);
        }
        let pair = |a: Self, b: Self| Self {
            w_phi: [a.w_phi[0] + b.w_phi[0], a.w_phi[1] + b.w_phi[1]],
            w_p: [a.w_p[0] + b.w_p[0], a.w_p[1] + b.w_p[1]],
            p_sq: a.p_sq + b.p_sq,
        };
        pair(pair(lanes[0], lanes[1]), pair(lanes[2], lanes[3]))
    }
}

/// The number of interleaved partial sums of every sum over the nodes (see [`NodeSums::of`]).
const LANES: usize = 4;

/// The coefficients of the forward-Euler weight updates (24), (39), one lane per network:
/// `Ŵ ← Ŵ + h γ (e Φ + k_w p E − ϑ Ŵ)` with the velocity error `e` and prediction error `E`,
/// evaluated as `Ŵ ← c Ŵ + a Φ + b p` with `a = h γ e`, `b = h γ k_w E`, `c = 1 − h γ ϑ`
/// formed once per step.
#[derive(Debug, Clone, Copy)]
struct WeightUpdate {
    /// `h γ e` per network.
    a: [f64; 2],
    /// `h γ k_w E` per network.
    b: [f64; 2],
    /// `1 − h γ ϑ` per network.
    c: [f64; 2],
}

impl WeightUpdate {
    /// The coefficients for step `h`, gains `γ`, `k_w`, `ϑ`, velocity errors `e` and
    /// prediction errors `E`, one entry per network.
    fn new(
        h: f64,
        gamma: [f64; 2],
        k_w: [f64; 2],
        vartheta: [f64; 2],
        e: [f64; 2],
        pe: [f64; 2],
    ) -> Self {
        let hg = [h * gamma[0], h * gamma[1]];
        Self {
            a: [hg[0] * e[0], hg[1] * e[1]],
            b: [hg[0] * k_w[0] * pe[0], hg[1] * k_w[1] * pe[1]],
            c: [1.0 - hg[0] * vartheta[0], 1.0 - hg[1] * vartheta[1]],
        }
    }

    /// Updates every node's weights and returns `[‖Ŵ_u‖², ‖Ŵ_r‖²]` of the new weights, each
    /// summed in [`LANES`] interleaved partial sums combined as in [`NodeSums::of`].
    #[inline(always)]
    fn apply(&self, w: &mut [[f64; 2]], phi: &[f64], p: &[f64]) -> [f64; 2] {
        let mut sq = [[0.0; 2]; LANES];
        let mut w4 = w.chunks_exact_mut(LANES);
        let (mut phi4, mut p4) = (phi.chunks_exact(LANES), p.chunks_exact(LANES));
        for ((w, phi), p) in (&mut w4).zip(&mut phi4).zip(&mut p4) {
            for (sq, ((w, &phi), &p)) in sq.iter_mut().zip(w.iter_mut().zip(phi).zip(p)) {
                self.node(w, phi, p, sq);
            }
        }
        for (sq, ((w, &phi), &p)) in sq.iter_mut().zip(
            w4.into_remainder()
                .iter_mut()
                .zip(phi4.remainder())
                .zip(p4.remainder()),
        ) {
            self.node(w, phi, p, sq);
        }
        let pair = |a: [f64; 2], b: [f64; 2]| [a[0] + b[0], a[1] + b[1]];
        pair(pair(sq[0], sq[1]), pair(sq[2], sq[3]))
    }

    /// One node's update, and its new weights' squares added to `sq`.
    #[inline(always)]
    fn node(&self, w: &mut [f64; 2], phi: f64, p: f64, sq: &mut [f64; 2]) {
        let lane = |lane: usize, w: f64| self.c[lane] * w + self.a[lane] * phi + self.b[lane] * p;
        *w = [lane(0, w[0]), lane(1, w[1])];
        *sq = [sq[0] + w[0] * w[0], sq[1] + w[1] * w[1]];
    }
}

/// Step 3's node work on the reference grid, every loop of fixed length: `Φ` by the
/// fixed-size kernel, its push into the window (which gives `p`), and the [`NodeSums`].
/// `None`, having done nothing, when the grid or the vectors are not of the reference size.
#[inline(always)]
fn reference_grid_nodes<'a>(
    basis: &RbfBasis,
    window: &'a mut RecordedWindow,
    nu: [f64; 3],
    step: f64,
    phi: &mut [f64],
    p: &mut [f64],
    w: &[[f64; 2]],
) -> Option<(NodeSums, PendingScalars<'a>)> {
    let phi: &mut [f64; REFERENCE_NODES] = phi.try_into().ok()?;
    let p: &mut [f64; REFERENCE_NODES] = p.try_into().ok()?;
    let w: &[[f64; 2]; REFERENCE_NODES] = w.try_into().ok()?;
    if !basis.evaluate_fixed::<5, 3, 3, REFERENCE_NODES>(nu, phi) {
        return None;
    }
    let pending = window.push_basis_fixed(phi, step, p);
    Some((NodeSums::of(phi, p, w), pending))
}

impl ControllerParams for FtOrdclParams {
    type Controller = FtOrdcl;
    const ESTIMATES_UNKNOWNS: bool = true;
    const FIGURES: &'static [ChannelFigure] = FIGURES;

    fn channels(&self) -> &'static [Channel] {
        if self.anti_windup.enabled {
            CHANNELS_ANTI_WINDUP
        } else {
            CHANNELS
        }
    }

    fn violations(&self, step: f64) -> Vec<Violation> {
        FtOrdclParams::violations(self, step)
    }

    fn build(&self, step: f64) -> Result<FtOrdcl, InvalidParams> {
        FtOrdcl::from_params(self.clone(), step)
    }
}

impl Controller for FtOrdcl {
    fn channels(&self) -> &[Channel] {
        self.params.channels()
    }

    fn estimates_unknowns(&self) -> bool {
        true
    }

    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        if let Some(aw) = &mut self.anti_windup {
            aw.feed_applied(tau_c, tau_applied);
        }
    }

    fn reset(&mut self) {
        self.window = RecordedWindow::new(self.window.intervals(), self.basis.len());
        self.front.reset();
        self.observers = None;
        if let Some(aw) = &mut self.anti_windup {
            aw.reset();
        }
        self.load_initial_weights();
    }

    // Inlined always: compiled into `Simulation::run`'s AVX2 copy (`isa.rs`), not called.
    #[inline(always)]
    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        let prm = &self.params;
        let h = self.step;
        let (t, s) = (input.t, input.state());
        // Step 2: the front end (CONTROL §4): the measured state checked, the virtual controls
        // (13), (28) of the task's errors (2)–(5), (12), α̇ from the filters, u_e, r_e.
        let fe = self.front.evaluate(input)?;
        let (alpha_u, alpha_r) = (fe.alpha_u, fe.alpha_r);
        let (alpha_u_dot, alpha_r_dot) = (fe.alpha_u_dot, fe.alpha_r_dot);
        let (u_e, r_e) = (fe.u_e, fe.r_e);
        let ch = self.observers.get_or_insert_with(|| Observers {
            u: DisturbanceObserver::with_estimate(prm.m11, s.u, prm.initial_d_u_hat),
            r: DisturbanceObserver::with_estimate(prm.m33, s.r, prm.initial_d_r_hat),
        });
        // CONTROL §1: the modified errors ẽ = e − ξ (the errors themselves without it).
        let xi = self.anti_windup.as_ref().map(AntiWindup::xi);
        let (eu, er) = match xi {
            Some([xi_u, xi_r]) => (u_e - xi_u, r_e - xi_r),
            None => (u_e, r_e),
        };

        // Step 3: basis, observers (25a), (40a), control laws (18), (33). The basis is recorded
        // in the window at once (step 4), so that one pass over the nodes gives every sum of
        // the step, each accumulated in lanes: `Ŵ_uᵀΦ`, `Ŵ_rᵀΦ`, `‖Ŵ_u‖²`, `‖Ŵ_r‖²` (the
        // weights before this step's update), and `Ŵ_uᵀp`, `Ŵ_rᵀp`, `‖p‖²` of (20), (35).
        let fused = if self.reference_grid {
            reference_grid_nodes(
                &self.basis,
                &mut self.window,
                s.nu(),
                h,
                &mut self.phi,
                &mut self.p,
                &self.w,
            )
        } else {
            None
        };
        let (sums, pending) = match fused {
            Some(fused) => fused,
            None => {
                self.basis.evaluate(s.nu(), &mut self.phi);
                let pending = self.window.push_basis(&self.phi, h, &mut self.p);
                (NodeSums::of(&self.phi, &self.p, &self.w), pending)
            }
        };
        let [network_u, network_r] = sums.w_phi;
        let (d_u_hat, d_r_hat) = if prm.observer {
            (ch.u.estimate(s.u), ch.r.estimate(s.r))
        } else {
            (0.0, 0.0)
        };
        let s_u = smooth_sign(eu, prm.iota_u);
        let s_r = smooth_sign(er, prm.iota_r);
        // (18): surge control law.
        let tau_u = -prm.k_u1 * s_u - prm.k_u2 * eu - network_u - d_u_hat + prm.m11 * alpha_u_dot;
        // (33): yaw control law.
        let tau_r = -prm.k_r1 * s_r - prm.k_r2 * er - network_r - d_r_hat + prm.m33 * alpha_r_dot;

        // Step 4: record the sample's scalars; (21), (22), (20) and (36), (37), (35) over the
        // window.
        let mut integrand_u = network_u + d_u_hat + prm.k_u1 * s_u + prm.k_u2 * eu;
        let mut integrand_r = network_r + d_r_hat + prm.k_r1 * s_r + prm.k_r2 * er;
        // CONTROL §1: τ̄ (the known limits applied to τ), Δτ = τ̄ − τ; the integrands are
        // m α̇ − τ̄ (the unknowns (42) less the measured acceleration) under saturation.
        let (tau_bar, delta_tau) = match &mut self.anti_windup {
            Some(aw) => {
                let bar = aw.delivered([tau_u, tau_r], h);
                let delta = [bar[0] - tau_u, bar[1] - tau_r];
                integrand_u -= delta[0];
                integrand_r -= delta[1];
                (bar, delta)
            }
            None => ([tau_u, tau_r], [0.0; 2]),
        };
        let wi = pending.push_scalars(WindowSample {
            integrand_u,
            integrand_r,
            u_e,
            r_e,
        });
        let p_sq = sums.p_sq;
        let a_u = prm.m11 * (u_e - wi.oldest_u_e) + wi.integrand_u; // (22)
        let a_r = prm.m33 * (r_e - wi.oldest_r_e) + wi.integrand_r; // (37)
        let e_u = a_u - sums.w_p[0]; // (20)
        let e_r = a_r - sums.w_p[1]; // (35)
        let stability_u = h * prm.gamma_u * prm.k_wu * p_sq;
        let stability_r = h * prm.gamma_r * prm.k_wr * p_sq;

        let (w_u_norm, w_r_norm) = (self.w_sq[0].sqrt(), self.w_sq[1].sqrt());
        for (quantity, value) in [
            ("alpha_u", alpha_u),
            ("alpha_r", alpha_r),
            ("tau_u", tau_u),
            ("tau_r", tau_r),
            ("E_u", e_u),
            ("E_r", e_r),
            ("W_u_norm", w_u_norm),
            ("W_r_norm", w_r_norm),
        ] {
            if !value.is_finite() {
                return Err(ControlError::non_finite(t, quantity, value, s));
            }
        }
        for (network, value, gamma, k_w) in [
            ("W_u", stability_u, prm.gamma_u, prm.k_wu),
            ("W_r", stability_r, prm.gamma_r, prm.k_wr),
        ] {
            if value >= prm.stability_limit {
                return Err(ControlError::UnstableUpdate {
                    t,
                    network,
                    value,
                    limit: prm.stability_limit,
                    step: h,
                    gamma,
                    k_w,
                    tau_d: prm.tau_d,
                    state: *s,
                });
            }
        }

        let base = [
            u_e,
            r_e,
            alpha_u,
            alpha_r,
            w_u_norm,
            w_r_norm,
            e_u,
            e_r,
            stability_u.max(stability_r),
        ];
        match (xi, &mut self.anti_windup) {
            (Some(xi), Some(aw)) => {
                diagnostics[..base.len()].copy_from_slice(&base);
                diagnostics[base.len()..].copy_from_slice(&xi);
                aw.advance(delta_tau);
            }
            _ => diagnostics.copy_from_slice(&base),
        }

        // Step 6: forward Euler of (24), (39), (25b), (40b) and the filters.
        let update = WeightUpdate::new(
            h,
            [prm.gamma_u, prm.gamma_r],
            [prm.k_wu, prm.k_wr],
            [prm.vartheta_u, prm.vartheta_r],
            [eu, er],
            [e_u, e_r],
        );
        self.w_sq = match (
            <&mut [[f64; 2]; REFERENCE_NODES]>::try_from(&mut self.w[..]),
            <&[f64; REFERENCE_NODES]>::try_from(&self.phi[..]),
            <&[f64; REFERENCE_NODES]>::try_from(&self.p[..]),
        ) {
            (Ok(w), Ok(phi), Ok(p)) => update.apply(w, phi, p),
            _ => update.apply(&mut self.w, &self.phi, &self.p),
        };
        // The updated weights' squared norms (the next step's ‖Ŵ‖): an update that overflowed
        // is this step's error, so that a step that succeeds leaves its weights finite (the
        // next step would report them, one step late). No run the divergence bounds let go on
        // comes near: the squares overflow only beyond |Ŵ_h| ≈ 10¹⁵³.
        for (quantity, value) in [("W_u_norm", self.w_sq[0]), ("W_r_norm", self.w_sq[1])] {
            if !value.is_finite() {
                return Err(ControlError::non_finite(t, quantity, value.sqrt(), s));
            }
        }
        ch.u.advance(h, network_u, d_u_hat, tau_bar[0], eu); // (25b)
        ch.r.advance(h, network_r, d_r_hat, tau_bar[1], er); // (40b)
        self.front.advance(h);

        Ok(ControlOutput {
            tau_u,
            tau_r,
            // (42): D̂_u = Ŵ_uᵀΦ + d̂_u, D̂_r = Ŵ_rᵀΦ + d̂_r.
            estimate: Some([network_u + d_u_hat, network_r + d_r_hat]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::tracking::TrackingTask;
    use crate::reference::{Circle, Reference};
    use crate::vessel::{Measurement, PAPER_INITIAL_STATE, VesselState};

    /// On the reference grid the controller's fixed-length path (the window push of fixed
    /// length, the sums over arrays) gives, to the last bit, what its generic path gives
    /// (`RbfBasis::evaluate`, `RecordedWindow::push_basis`, the sums over slices): outputs,
    /// diagnostics and weights over 2,500 steps (the window filling, running full and
    /// re-summed at pushes 1024 and 2048), for both schemes. (The basis kernel's equality with
    /// the generic evaluation is tested in `rbf.rs`.)
    #[test]
    fn fixed_node_passes_match_the_generic_ones_bit_for_bit() {
        for scheme in [Scheme::FtOrdcl, Scheme::FtNn] {
            let params = FtOrdclParams::reference(scheme);
            let mut fixed = FtOrdcl::from_params(params.clone(), 0.01).expect("valid");
            let mut generic = FtOrdcl::from_params(params, 0.01).expect("valid");
            assert!(fixed.reference_grid);
            generic.reference_grid = false;
            let mut d_fixed = vec![0.0; CHANNELS.len()];
            let mut d_generic = vec![0.0; CHANNELS.len()];
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for k in 0..2_500 {
                let t = k as f64 * 0.01;
                let x = k as f64;
                // A measured state that wanders smoothly around the paper's initial state.
                let s0 = PAPER_INITIAL_STATE;
                let state = VesselState {
                    x: s0.x + 2.0 * (0.003 * x).sin(),
                    y: s0.y - 0.01 * x,
                    phi: s0.phi + 0.2 * (0.002 * x).sin(),
                    u: 1.5 * (0.004 * x).sin(),
                    v: 0.3 * (0.005 * x).cos(),
                    r: 0.05 * (0.006 * x).sin(),
                };
                let measurement = Measurement::new(state);
                let reference = Circle::PAPER.sample(t);
                let input = ControlInput {
                    t,
                    measurement,
                    reference,
                    tracking: TrackingTask::PAPER.errors(&measurement, &reference),
                    path: None,
                };
                let a = fixed.step(&input, &mut d_fixed).expect("a regular step");
                let b = generic
                    .step(&input, &mut d_generic)
                    .expect("a regular step");
                assert_eq!(a.tau_u.to_bits(), b.tau_u.to_bits(), "{scheme:?}, k = {k}");
                assert_eq!(a.tau_r.to_bits(), b.tau_r.to_bits(), "{scheme:?}, k = {k}");
                assert_eq!(a.estimate, b.estimate, "{scheme:?}, k = {k}");
                assert_eq!(bits(&d_fixed), bits(&d_generic), "{scheme:?}, k = {k}");
            }
            let w = |c: &FtOrdcl| c.weights_u().chain(c.weights_r()).collect::<Vec<_>>();
            assert_eq!(bits(&w(&fixed)), bits(&w(&generic)), "{scheme:?}");
            assert_eq!(
                bits(fixed.window_basis_integral()),
                bits(generic.window_basis_integral())
            );
        }
    }
}
