//! The engine balance of the steady solve (MODEL.md §1.12 step 2): the scaled residuals r1..r4 —
//! the plant's own rates from [`Ship::core`] at the steady core state, plus the steady form of the
//! assist law — and their analytic Jacobian, on the scaled unknowns x = [F_p, P_s/1e5, P_exh/1e5,
//! W_as/1e5].

use nalgebra::{Matrix4, Vector4};

use super::EngineState;
use crate::model::assist::{droop_command, droop_command_slope, AssistLaw};
use crate::model::engine::{self, GasPowers};
use crate::model::gas::AIR;
use crate::plant::{CoreInputs, CoreSignals, CoreState, GasPath, HullPropeller, Ship};

/// Steady core state and inputs for engine unknowns at (n, V_s) with bleed `g_bp` leaving the
/// receiver and `g_inj` entering the sea (both G_als for the bleed; 0 and the blower's flow for
/// the blower, MODEL.md §7.2): T_exh = T_eo, W_c = W_T + W_as, m_er from the ideal gas law (the
/// mass that gives P_exh back exactly); with the gas path at P_exh and that T_exh.
#[inline]
fn steady_gas(
    ship: &Ship,
    n: f64,
    v_s: f64,
    (g_bp, g_inj): (f64, f64),
    x: &EngineState,
) -> (CoreState, CoreInputs, GasPath) {
    let e = &ship.plant.engine;
    // T_exh follows from the cylinder balance, which itself needs no exhaust temperature.
    let gas = ship.gas_path_with(n, x.f_p, (x.p_s, x.p_exh), |cyl| cyl.t_eo);
    let t_exh = gas.cyl.t_eo;
    let state = CoreState {
        n,
        v_s,
        p_s: x.p_s,
        m_er: engine::exhaust_mass_exact(e, x.p_exh, t_exh),
        t_exh,
        w_c: gas.w_t + x.w_as,
    };
    let inputs = CoreInputs {
        f_p: x.f_p,
        w_as: x.w_as,
        g_bp,
        g_inj,
    };
    (state, inputs, gas)
}

/// Steady core state and inputs for engine unknowns at (n, V_s) with bleed and injected flows
/// `flows` (as [`steady_gas`]): T_exh = T_eo, W_c = W_T + W_as, m_er from the ideal gas law.
pub(super) fn steady_core(
    ship: &Ship,
    n: f64,
    v_s: f64,
    flows: (f64, f64),
    x: &EngineState,
) -> (CoreState, CoreInputs) {
    let (state, inputs, _) = steady_gas(ship, n, v_s, flows, x);
    (state, inputs)
}

/// The operating point of one engine balance: speeds, bleed flow and assist law, fixed while
/// Newton solves for the engine unknowns.
#[derive(Clone, Copy)]
pub(super) struct Balance<'s, 'a> {
    pub(super) ship: &'s Ship<'a>,
    pub(super) n: f64,
    pub(super) v_s: f64,
    /// Air bled from the scavenge receiver G_bp [kg/s].
    pub(super) g_als: f64,
    /// Air injected into the sea [kg/s]: G_als for the bleed, the blower's flow for the blower.
    pub(super) g_inj: f64,
    pub(super) law: AssistLaw,
    pub(super) p_ref: f64,
    /// The propeller–hull balance at (n, V_s, G_inj).
    pub(super) hp: HullPropeller,
}

/// One evaluation of the engine balance's residuals: the unknowns, the steady core state and
/// signals there and the gas path's powers (what the Jacobian needs, and at the root what the
/// point's record needs).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Evaluation {
    pub(super) x: EngineState,
    pub(super) state: CoreState,
    pub(super) sig: CoreSignals,
    pub(super) powers: GasPowers,
}

/// The gradient [∂q/∂x_j] of a quantity q from its components.
fn grad(dq: impl FnMut(usize) -> f64) -> [f64; 4] {
    std::array::from_fn(dq)
}

/// Scale of the unknowns: x = [F_p, P_s/1e5, P_exh/1e5, W_as/1e5] (§1.12 step 2).
const X_SCALE: [f64; 4] = [1.0, 1e5, 1e5, 1e5];

impl Balance<'_, '_> {
    /// The assist law that sets r4 (§1.12 step 2): the point's law when air is bled, none
    /// otherwise (W_as = 0 without bleed).
    pub(super) fn acting_law(&self) -> AssistLaw {
        if self.g_als > 0.0 {
            self.law
        } else {
            AssistLaw::None
        }
    }

    /// Whether r4 is W_as/1e5 (no assist law acting), which pins the assist power at zero.
    pub(super) fn assist_pinned(&self) -> bool {
        self.acting_law() == AssistLaw::None
    }

    /// Scaled steady residuals r1..r4 of §1.12 step 2, from the plant rates; `out` receives the
    /// steady core state and signals they were computed from and the gas path's powers.
    #[inline]
    pub(super) fn residuals(&self, x: &EngineState, out: &mut Evaluation) -> [f64; 4] {
        let pl = self.ship.plant;
        let e = &pl.engine;
        let flows = (self.g_als, self.g_inj);
        let (state, inputs, gas) = steady_gas(self.ship, self.n, self.v_s, flows, x);
        // Ship::core at that state: it sees P_exh through m_er, which reproduces it exactly
        // (`exhaust_mass_exact`), so its gas path is the one above unless no float mass does;
        // the propeller–hull balance is fixed at (n, V_s).
        let p_exh = engine::exhaust_pressure(e, state.m_er, state.t_exh);
        let again;
        let gas = if p_exh == x.p_exh {
            &gas
        } else {
            again = (self.ship).gas_path(self.n, x.f_p, x.p_s, p_exh, state.t_exh);
            &again
        };
        let (rates, sig) = self.ship.core_from(&state, &inputs, p_exh, gas, self.hp);
        // Each rate times its scale, a constant the processor forms while the rates are computed
        // (the scale as one factor keeps the divisions off the path from the unknowns to r).
        let r1 = rates.n * (2.0 * std::f64::consts::PI * pl.propeller.inertia / self.ship.q_mcr);
        let r2 = rates.p_s * (e.v_ar / (AIR.r * e.t_s) / e.g_nom);
        let r3 = rates.m_er * (1.0 / e.g_nom);
        let r4 = match self.acting_law() {
            AssistLaw::Droop => (x.w_as - droop_command(&pl.assist, self.p_ref, x.p_s)) / 1e5,
            AssistLaw::Astatic => (x.p_s - self.p_ref) / 1e5,
            AssistLaw::None => x.w_as / 1e5,
        };
        out.x = *x;
        out.state = state;
        out.sig = sig;
        out.powers = gas.powers;
        [r1, r2, r3, r4]
    }

    /// ∂r/∂x of [`Balance::residuals`] in the scaled unknowns, by the chain rule through the
    /// component derivatives (P12, P13–P18): G_a(P_s, P_exh); G_f, Q_e, T_eo(F_p, G_a); T_exh = T_eo;
    /// G_exh, W_T(P_exh, T_exh); G_c(W_T + W_as, P_s), at the residual evaluation `ev`: its gas
    /// path's powers give the same derivatives as computing them again.
    // Inlined into each solve of [`newton_balance`], so that the three-unknown one does not
    // compute the fourth column it drops.
    #[inline(always)]
    pub(super) fn jacobian(&self, ev: &Evaluation) -> Matrix4<f64> {
        let Evaluation {
            x,
            state,
            sig,
            powers,
        } = ev;
        let pl = self.ship.plant;
        let (e, env) = (&pl.engine, &pl.env);
        // Component k of the j-th unit vector.
        let unit = |k: usize, j: usize| f64::from(u8::from(k == j));
        let [ga_ps, ga_pexh] =
            engine::cylinder_air_flow_gradient(e, x.p_s, sig.p_exh, powers.cylinders);
        let d_ga = [0.0, ga_ps, ga_pexh, 0.0];
        let cyl = engine::cylinders_gradient(e, self.n, x.f_p, sig.g_a, &sig.cyl);
        // d/dx of a cylinder output h(F_p, G_a(x)).
        let via_cyl = |h: [f64; 2]| grad(|j| h[0] * unit(0, j) + h[1] * d_ga[j]);
        let d_t = via_cyl(cyl.t_eo);
        let [ge_p, ge_t] =
            engine::turbine_flow_gradient(e, env, sig.p_exh, state.t_exh, powers.turbine);
        let d_ge = grad(|j| ge_p * unit(2, j) + ge_t * d_t[j]);
        let wt = (sig.p_exh, state.t_exh, sig.g_exh);
        let [wt_p, wt_t, wt_g] = engine::turbine_power_gradient(e, env, wt, powers.expansion);
        let d_wc = grad(|j| wt_p * unit(2, j) + wt_t * d_t[j] + wt_g * d_ge[j] + unit(3, j));
        let (gc_w, gc_p) = engine::compressor_flow_gradient(e, env, state.w_c, x.p_s, sig.g_c);
        let d_gc = grad(|j| gc_w * d_wc[j] + gc_p * unit(1, j));
        let (d_qe, d_gf) = (via_cyl(cyl.q_e), via_cyl(cyl.g_f));
        let d_r4 = match self.acting_law() {
            AssistLaw::Droop => {
                let slope = droop_command_slope(&pl.assist);
                [0.0, -slope / 1e5, 0.0, 1e-5]
            }
            AssistLaw::Astatic => [0.0, 1e-5, 0.0, 0.0],
            AssistLaw::None => [0.0, 0.0, 0.0, 1e-5],
        };
        Matrix4::from_fn(|i, j| {
            let d = match i {
                0 => d_qe[j] / self.ship.q_mcr,
                1 => (d_gc[j] - d_ga[j]) / e.g_nom,
                2 => (d_ga[j] + d_gf[j] - d_ge[j]) / e.g_nom,
                _ => d_r4[j],
            };
            d * X_SCALE[j]
        })
    }
}

/// The scaled unknowns of an engine state, each divided by its [`X_SCALE`].
pub(super) fn to_vec(x: &EngineState) -> Vector4<f64> {
    let [f_p, p_s, p_exh, w_as] = X_SCALE;
    Vector4::new(x.f_p / f_p, x.p_s / p_s, x.p_exh / p_exh, x.w_as / w_as)
}

/// The engine state of scaled unknowns, each multiplied by its [`X_SCALE`].
pub(super) fn from_vec(v: &Vector4<f64>) -> EngineState {
    let [f_p, p_s, p_exh, w_as] = X_SCALE;
    EngineState {
        f_p: v[0] * f_p,
        p_s: v[1] * p_s,
        p_exh: v[2] * p_exh,
        w_as: v[3] * w_as,
    }
}
