//! The dynamic plant (MODEL.md §1.11): state vector, right-hand side and initial state.
//!
//! The right-hand side evaluates, in the order of §1.11, the controllers ([`crate::model::control`]),
//! the valve ([`crate::model::valve`]), the pipe's method of lines ([`crate::model::pipe`]) and the
//! plant core ([`Ship::core`]) — the very functions whose rates the steady solver sets to zero.
//!
//! State layout (SI): `[n, V_s, P_s, m_er, T_exh, W_c, I_n, I_V, I_v, u_v, I_a, P_1..P_{N−1},
//! Q_1..Q_{N−1}]`, 11 + 2(N − 1) states (49 for N = 20). A governor with derivative action
//! (K_dn ≠ 0, §1.9.1) adds its filter state x_f [-] (per unit of n_MCR) at the end, index
//! [`filter_index`]; the reference PI governor (K_dn = 0) has none. A plant whose ALS air comes
//! from the dedicated blower (MODEL.md §7.2, [`DynamicPlant::with_blower`]) adds the blower's
//! delivered flow G_bl [kg/s] after it, index [`blower_index`]: it follows its set point through
//! the first-order lag τ_bl and enters the pipe's first node; no air leaves the receiver (the
//! valve stays shut at u_v = 0) and the pipe carries ambient air at T_a.
//!
//! Each lumped state is declared once, in [`LUMPED`] (name, unit, nominal magnitude, absolute
//! tolerance, initial value); the indices in [`idx`], [`PIPE_START`], [`absolute_tolerances`] and
//! [`initial_state`] follow from it, and the pipe and filter states have their declarations
//! ([`PIPE_PRESSURE`], [`PIPE_FLOW`], [`FILTER`]) alike.

use crate::model::assist::AssistLaw;
use crate::model::blower::shaft_power;
use crate::model::control::{
    assist_controller, governor, speed_loop, valve_loop, AssistOutput, ControlMode, PidOutput,
    PidState, SpeedOutput, ValveOutput,
};
use crate::model::engine;
use crate::model::pipe::mol_rates;
use crate::model::valve::valve_flow;
use crate::plant::steady::SteadyPoint;
use crate::plant::{CoreInputs, CoreState, Ship};
use crate::solve::ode::{JacobianPattern, ModelFault, OdeSystem};

/// One state of §1.11: its name and unit, its nominal magnitude (the size at which the absolute
/// and the relative tolerance balance, atol ≈ `RTOL`·nominal, and the finite-difference
/// increment's floor) and its absolute tolerance at rtol 1e-6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateDecl {
    /// Symbol as MODEL.md writes it.
    pub name: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Nominal magnitude [unit].
    pub nominal: f64,
    /// Absolute tolerance at rtol 1e-6 [unit] (§1.11).
    pub atol: f64,
}

/// A lumped state: its declaration and its value at a β = 0 steady point (§1.11).
#[derive(Debug, Clone, Copy)]
pub struct LumpedState {
    /// Name, unit, nominal magnitude and tolerance.
    pub decl: StateDecl,
    /// The initial value at the steady point.
    pub initial: fn(&Ship, &SteadyPoint) -> f64,
}

/// Declares the lumped states once, in state-vector order: the table [`LUMPED`] and the
/// indices in [`idx`] both come from this list.
macro_rules! lumped_states {
    ($($(#[doc = $doc:literal])* $id:ident: $name:literal [$unit:literal], nominal $nominal:expr,
        atol $atol:expr, initial $initial:expr;)*) => {
        /// Indices of the lumped states (the order of [`LUMPED`]).
        pub mod idx {
            #[allow(clippy::upper_case_acronyms, non_camel_case_types)]
            enum Order { $($id),* }
            $($(#[doc = $doc])* pub const $id: usize = Order::$id as usize;)*
        }
        /// The lumped states of §1.11 in state-vector order.
        pub const LUMPED: &[LumpedState] = &[$(LumpedState {
            decl: StateDecl { name: $name, unit: $unit, nominal: $nominal, atol: $atol },
            initial: $initial,
        }),*];
    };
}

lumped_states! {
    /// Engine speed n [rev/s].
    N: "n" ["rev/s"], nominal 1.0, atol 1e-6, initial |_, b| b.n_e;
    /// Ship speed V_s [m/s].
    V_S: "V_s" ["m/s"], nominal 1.0, atol 1e-6, initial |_, b| b.V_s;
    /// Scavenge pressure P_s \[Pa\].
    P_S: "P_s" ["Pa"], nominal 1e6, atol 1.0, initial |_, b| b.P_s;
    /// Exhaust receiver mass m_er \[kg\] (from P_exh and T_exh at rest).
    M_ER: "m_er" ["kg"], nominal 100.0, atol 1e-4,
        initial |ship, b| engine::exhaust_mass(&ship.plant.engine, b.P_exh, b.T_exh);
    /// Exhaust temperature T_exh \[K\].
    T_EXH: "T_exh" ["K"], nominal 1000.0, atol 1e-3, initial |_, b| b.T_exh;
    /// Compressor power W_c \[W\] (= W_T at rest).
    W_C: "W_c" ["W"], nominal 1e7, atol 10.0, initial |_, b| b.W_T;
    /// Governor integral I_n [-] (= F_p at rest).
    I_N: "I_n" ["-"], nominal 0.1, atol 1e-7, initial |_, b| b.F_p;
    /// Ship-speed loop integral I_V [-].
    I_V: "I_V" ["-"], nominal 0.1, atol 1e-7, initial |_, _| 0.0;
    /// Valve PI integral I_v [-].
    I_VALVE: "I_v" ["-"], nominal 0.1, atol 1e-7, initial |_, _| 0.0;
    /// Valve opening u_v [-].
    U_V: "u_v" ["-"], nominal 0.1, atol 1e-7, initial |_, _| 0.0;
    /// Astatic assist integral I_a \[W\].
    I_A: "I_a" ["W"], nominal 1e5, atol 0.1, initial |_, _| 0.0;
}

/// Index of the first pipe state (P_1) in the state vector: the lumped states come first.
pub const PIPE_START: usize = LUMPED.len();

/// The pipe's node pressures P_1..P_{N−1} (at rest at P_out).
pub const PIPE_PRESSURE: StateDecl = StateDecl {
    name: "P_i",
    unit: "Pa",
    nominal: 1e6,
    atol: 1.0,
};

/// The pipe's segment flows Q_1..Q_{N−1} (at rest zero).
pub const PIPE_FLOW: StateDecl = StateDecl {
    name: "Q_j",
    unit: "kg/s",
    nominal: 10.0,
    atol: 1e-5,
};

/// The blower's delivered flow G_bl (at rest zero), when the blower supplies the air (§7.2).
pub const BLOWER_FLOW: StateDecl = StateDecl {
    name: "G_bl",
    unit: "kg/s",
    nominal: 10.0,
    atol: 1e-5,
};

/// The governor's derivative filter x_f, per unit of n_MCR (at rest n/n_MCR), when K_dn ≠ 0.
pub const FILTER: StateDecl = StateDecl {
    name: "x_f",
    unit: "-",
    nominal: 0.1,
    atol: 1e-7,
};

/// Set points and references of a run, fixed within one integration segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetPoints {
    /// Control mode (constant engine speed or constant ship speed).
    pub mode: ControlMode,
    /// Assist law.
    pub law: AssistLaw,
    /// Engine speed reference of the governor at t = 0, n_ref0 [rev/s].
    pub n_ref0: f64,
    /// Ship speed set point V_set [m/s].
    pub v_set: f64,
    /// Scavenge pressure reference of the assist P_ref = P_s(0) \[Pa\].
    pub p_ref: f64,
    /// ALS flow set point G_set [kg/s] (β G_nom on, 0 off; with the blower, the flow it
    /// delivers at its rating, §7.2).
    pub g_set: f64,
}

/// All algebraic signals of the plant at one instant, for outputs and key figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Signals {
    /// Engine speed reference n_ref [rev/s].
    pub n_ref: f64,
    /// Fuel rack F_p [-].
    pub f_p: f64,
    /// Assist power W_as \[W\].
    pub w_as: f64,
    /// Valve flow G_bp [kg/s].
    pub g_bp: f64,
    /// Air entering the pipe [kg/s]: the valve flow G_bp, or the blower's delivered flow G_bl.
    pub g_supply: f64,
    /// Air into the sea G_inj [kg/s].
    pub g_inj: f64,
    /// Blower shaft power W_bl \[W\] when the blower supplies the air (0 for the bleed): the
    /// §7.2 compression power of its delivered flow G_bl from ambient to the pipe's first node
    /// pressure, W_bl = G_bl c_pa T_a [(P_1/P_a)^((k_a−1)/k_a) − 1]/η_bl (an output only; the
    /// blower's flow is the lagged state).
    pub w_bl: f64,
    /// Switching functions of the controllers' output clamps (unclamped output minus each limit:
    /// assist W_u − 0, W_u − W_as,max; valve u_u − 0, u_u − 1; governor F_u − 0, F_u − F_hi). Each
    /// changes sign where a clamp engages or releases, i.e. where the right-hand side has a kink;
    /// the transient driver restarts the integrator there (MODEL.md §0.4).
    pub switching: [f64; 6],
    /// Core signals.
    pub core: crate::plant::CoreSignals,
}

/// The plant as an ODE system for one segment of constant set points.
#[derive(Debug, Clone)]
pub struct DynamicPlant<'a> {
    /// The plant in its loading condition.
    pub ship: &'a Ship<'a>,
    /// Set points of this segment.
    pub set: SetPoints,
    /// Sparsity of ∂f/∂y ([`sparsity`]); `None` only if it could not be built, and then the
    /// integrator uses a dense Jacobian.
    pattern: Option<JacobianPattern>,
    /// The dedicated blower supplies the air (§7.2) instead of the bleed valve.
    blower: bool,
}

impl<'a> DynamicPlant<'a> {
    /// The dynamic plant with the Jacobian sparsity of the staggered pipe.
    pub fn new(ship: &'a Ship<'a>, set: SetPoints) -> Self {
        let dim = state_dim(ship);
        DynamicPlant {
            ship,
            set,
            pattern: sparsity(ship, dim, false),
            blower: false,
        }
    }

    /// The dynamic plant with the dedicated blower as the air supply (MODEL.md §7.2): the state
    /// G_bl at [`blower_index`] follows `set.g_set` with the lag τ_bl and feeds the pipe; the
    /// valve stays shut.
    pub fn with_blower(ship: &'a Ship<'a>, set: SetPoints) -> Self {
        let dim = state_dim(ship) + 1;
        DynamicPlant {
            ship,
            set,
            pattern: sparsity(ship, dim, true),
            blower: true,
        }
    }

    /// Whether the blower supplies the air ([`DynamicPlant::with_blower`]).
    pub fn has_blower(&self) -> bool {
        self.blower
    }

    /// Evaluates the right-hand side and the signals (§1.11 steps 1–6).
    pub fn evaluate(&self, y: &[f64], dydt: &mut [f64]) -> Signals {
        self.compute(y, Some(dydt))
    }

    /// Typical magnitudes of the [`Signals::switching`] functions: the assist's W_as,max \[W\] for
    /// the assist clamp, 1 for the valve and governor outputs (per unit).
    pub fn switching_scales(&self) -> [f64; 6] {
        let w = self.ship.plant.assist.w_as_max;
        [w, w, 1.0, 1.0, 1.0, 1.0]
    }

    /// The signals alone, as [`DynamicPlant::evaluate`] returns them, without the rates: the
    /// pipe's method of lines (a friction factor per segment, most of a right-hand side's cost)
    /// is left out, since no signal depends on it.
    pub fn signals(&self, y: &[f64]) -> Signals {
        self.compute(y, None)
    }

    /// The signals, and the rates into `dydt` when it is given.
    fn compute(&self, y: &[f64], dydt: Option<&mut [f64]>) -> Signals {
        let pl = self.ship.plant;
        let m = pl.air.nodes - 1;
        let x = CoreState {
            n: y[idx::N],
            v_s: y[idx::V_S],
            p_s: y[idx::P_S],
            m_er: y[idx::M_ER],
            t_exh: y[idx::T_EXH],
            w_c: y[idx::W_C],
        };
        let pipe = &y[PIPE_START..PIPE_START + 2 * m];
        let c = self.controls(y, &x, pipe[0]);
        let g_inj = pipe[2 * m - 1].max(0.0);
        // The pipe's inlet: the valve, or the blower's lagged flow of ambient air (§7.2).
        let (g_supply, t_pipe) = if self.blower {
            (y[blower_index(self.ship)], pl.env.t_a)
        } else {
            (c.g_bp, pl.engine.t_s)
        };
        // 2, 5. Core: engine, turbocharger, receivers, propeller and hull.
        let (rates, core) = self.ship.core(
            &x,
            &CoreInputs {
                f_p: c.gov.u,
                w_as: c.assist.w_as,
                g_bp: c.g_bp,
                g_inj,
            },
        );
        // 6. Derivatives.
        if let Some(dydt) = dydt {
            let (lumped, pipe_rates) = dydt.split_at_mut(PIPE_START);
            mol_rates(
                &pl.air,
                t_pipe,
                self.ship.p_out,
                g_supply,
                pipe,
                &mut pipe_rates[..2 * m],
            );
            lumped[idx::N] = rates.n;
            lumped[idx::V_S] = rates.v_s;
            lumped[idx::P_S] = rates.p_s;
            lumped[idx::M_ER] = rates.m_er;
            lumped[idx::T_EXH] = rates.t_exh;
            lumped[idx::W_C] = rates.w_c;
            lumped[idx::I_N] = c.gov.d_integral;
            lumped[idx::I_V] = c.speed.d_integral;
            lumped[idx::I_VALVE] = c.valve.d_integral;
            lumped[idx::U_V] = c.valve.d_u_v;
            lumped[idx::I_A] = c.assist.d_integral;
            if let Some(i) = filter_index(self.ship) {
                dydt[i] = c.gov.d_filter;
            }
            if self.blower {
                let i = blower_index(self.ship);
                dydt[i] = (self.set.g_set - y[i]) / pl.blower.tau;
            }
        }
        Signals {
            n_ref: c.speed.n_ref,
            f_p: c.gov.u,
            w_as: c.assist.w_as,
            g_bp: c.g_bp,
            g_supply,
            g_inj,
            w_bl: if self.blower {
                shaft_power(&pl.blower, &pl.env, g_supply.max(0.0), pipe[0])
            } else {
                0.0
            },
            switching: c.switching,
            core,
        }
    }

    /// The controllers and the valve at state `y` with core states `x` and first pipe node
    /// pressure `p_1` (§1.11 steps 1, 3, 4), with the switching functions of their clamps.
    fn controls(&self, y: &[f64], x: &CoreState, p_1: f64) -> Controls {
        let pl = self.ship.plant;
        let e = &pl.engine;
        let ctrl = &pl.controllers;
        let set = &self.set;
        // 1. Speed reference and governor (with its derivative filter state when K_dn ≠ 0).
        let speed = speed_loop(ctrl, e, set.mode, set.v_set, x.v_s, set.n_ref0, y[idx::I_V]);
        let filter = filter_index(self.ship);
        let gov = governor(
            ctrl,
            e,
            &pl.env,
            speed.n_ref,
            x.n,
            x.p_s,
            PidState {
                integral: y[idx::I_N],
                filter: filter.map_or(0.0, |i| y[i]),
            },
        );
        // 3. Assist.
        let assist = assist_controller(
            set.law,
            &pl.assist,
            ctrl.t_aw,
            set.p_ref,
            x.p_s,
            y[idx::I_A],
        );
        // 4. Valve, its PI and the pipe.
        let g_bp = valve_flow(&pl.air, e.t_s, y[idx::U_V], x.p_s, p_1);
        // With the blower the valve's set point is zero: it stays shut.
        let g_valve_set = if self.blower { 0.0 } else { set.g_set };
        let valve = valve_loop(
            ctrl,
            e,
            &pl.air,
            g_valve_set,
            g_bp,
            y[idx::I_VALVE],
            y[idx::U_V],
        );
        let valve_unclamped = ctrl.k_pv * (g_valve_set - g_bp) / e.g_nom + y[idx::I_VALVE];
        let f_hi = if ctrl.scavenge_limiter {
            crate::model::control::scavenge_fuel_limit(e, x.p_s, pl.env.p_a)
        } else {
            e.f_max
        };
        let assist_switching = if set.law == AssistLaw::None {
            [1.0, -1.0]
        } else {
            [assist.w_unclamped, assist.w_unclamped - pl.assist.w_as_max]
        };
        let switching = [
            assist_switching[0],
            assist_switching[1],
            valve_unclamped,
            valve_unclamped - 1.0,
            gov.u_unclamped,
            gov.u_unclamped - f_hi,
        ];
        Controls {
            speed,
            gov,
            assist,
            g_bp,
            valve,
            switching,
        }
    }
}

/// The controller outputs of one evaluation ([`DynamicPlant::controls`]).
struct Controls {
    speed: SpeedOutput,
    gov: PidOutput,
    assist: AssistOutput,
    /// Valve flow G_bp [kg/s].
    g_bp: f64,
    valve: ValveOutput,
    /// [`Signals::switching`].
    switching: [f64; 6],
}

/// Number of states 11 + 2(N − 1), plus the governor's derivative filter when K_dn ≠ 0.
pub fn state_dim(ship: &Ship) -> usize {
    PIPE_START + 2 * (ship.plant.air.nodes - 1) + usize::from(filter_index(ship).is_some())
}

/// Index of the governor's derivative filter state x_f (§1.9.1), present only when K_dn ≠ 0:
/// dx_f/dt = (n/n_MCR − x_f)/τ_d, x_d = (n/n_MCR − x_f)/τ_d.
pub fn filter_index(ship: &Ship) -> Option<usize> {
    (ship.plant.controllers.k_dn != 0.0).then(|| PIPE_START + 2 * (ship.plant.air.nodes - 1))
}

/// Index of the blower's delivered flow G_bl in the state vector of a
/// [`DynamicPlant::with_blower`] plant: after every other state.
pub fn blower_index(ship: &Ship) -> usize {
    state_dim(ship)
}

/// Structural non-zeros of ∂f/∂y: the lumped block is dense; it sees the pipe through P_1 (valve)
/// and Q_{N−1} (air layer); pipe node i couples to its neighbouring segments, segment j to its two
/// nodes (the last one through the injector), node 1 to the valve's P_s and u_v (and to the
/// blower's flow G_bl, which sees only itself, when `blower`). The pipe is the pattern's band
/// (tridiagonal), the lumped states its dense core. `None` if an index fell outside the state
/// (it cannot: every index is built from the state layout).
fn sparsity(ship: &Ship, dim: usize, blower: bool) -> Option<JacobianPattern> {
    let m = ship.plant.air.nodes - 1;
    let p = |i: usize| PIPE_START + i;
    let q = |j: usize| PIPE_START + m + j;
    let mut nz = Vec::new();
    for r in 0..PIPE_START {
        for c in 0..PIPE_START {
            nz.push((r, c));
        }
        nz.push((r, p(0)));
        nz.push((r, q(m - 1)));
    }
    nz.extend([
        (p(0), idx::P_S),
        (p(0), idx::U_V),
        (p(0), p(0)),
        (p(0), q(0)),
    ]);
    for i in 1..m {
        nz.extend([(p(i), q(i - 1)), (p(i), q(i))]);
    }
    for j in 0..m {
        nz.extend([(q(j), p(j)), (q(j), q(j))]);
        if j + 1 < m {
            nz.push((q(j), p(j + 1)));
        }
    }
    if let Some(f) = filter_index(ship) {
        // The filter sees n; the governor output (all lumped rates through F_p) sees the filter.
        nz.extend([(f, idx::N), (f, f)]);
        for r in 0..PIPE_START {
            nz.push((r, f));
        }
    }
    if blower {
        let b = blower_index(ship);
        nz.extend([(p(0), b), (b, b)]);
    }
    // Interleaved P_1, Q_1, P_2, Q_2, …: node i couples to its segments i − 1 and i, segment j
    // to its nodes j and j + 1, so the pipe block is tridiagonal in this order.
    let band = (0..m).flat_map(|i| [p(i), q(i)]).collect();
    JacobianPattern::new(dim, nz)
        .and_then(|pattern| pattern.with_band(band))
        .ok()
}

impl OdeSystem for DynamicPlant<'_> {
    fn dim(&self) -> usize {
        state_dim(self.ship) + usize::from(self.blower)
    }

    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        let m = self.ship.plant.air.nodes - 1;
        if y[idx::N] <= 0.0 {
            return Err(ModelFault::new(format!(
                "engine stopped (n = {:.4} rev/s)",
                y[idx::N]
            )));
        }
        if y[idx::M_ER] <= 0.0 || y[idx::T_EXH] <= 0.0 || y[idx::P_S] <= 0.0 {
            return Err(ModelFault::new(
                "receiver state left the physical range (≤ 0)",
            ));
        }
        if y[PIPE_START..PIPE_START + m].iter().any(|&p| p <= 0.0) {
            return Err(ModelFault::new("pipe pressure ≤ 0"));
        }
        self.evaluate(y, dydt);
        Ok(())
    }

    fn jacobian_pattern(&self) -> Option<&JacobianPattern> {
        self.pattern.as_ref()
    }
}

/// Initial state at a β = 0 steady point (§1.11): each lumped state's [`LumpedState::initial`]
/// (m_er from P_exh, W_c = W_T, I_n = F_p, the other integrals and u_v zero), the pipe at rest at
/// P_out with no flow, the filter caught up with n.
pub fn initial_state(ship: &Ship, base: &SteadyPoint) -> Vec<f64> {
    let m = ship.plant.air.nodes - 1;
    let mut y: Vec<f64> = LUMPED.iter().map(|s| (s.initial)(ship, base)).collect();
    y.resize(state_dim(ship), 0.0);
    for p in &mut y[PIPE_START..PIPE_START + m] {
        *p = ship.p_out;
    }
    if let Some(f) = filter_index(ship) {
        // At rest the filter has caught up with the measurement: x_d = 0.
        y[f] = base.n_e / ship.plant.engine.n_mcr;
    }
    y
}

/// Absolute tolerances of §1.11 for this state layout, from the declarations.
pub fn absolute_tolerances(ship: &Ship) -> Vec<f64> {
    let m = ship.plant.air.nodes - 1;
    let mut atol: Vec<f64> = LUMPED.iter().map(|s| s.decl.atol).collect();
    atol.extend(std::iter::repeat_n(PIPE_PRESSURE.atol, m));
    atol.extend(std::iter::repeat_n(PIPE_FLOW.atol, m));
    if filter_index(ship).is_some() {
        atol.push(FILTER.atol);
    }
    atol
}
