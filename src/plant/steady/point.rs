//! The record of one steady operating point: every field of MODEL.md §4.1, assembled from a
//! solved engine state.

use serde::Serialize;

use super::limit::Limit;
use super::{EngineState, PointRequest};
use crate::model::assist::{electrical_power, genset_fuel, AssistLaw};
use crate::model::control::ControlMode;
use crate::model::injector::last_node_pressure;
use crate::model::pipe::{outlet_velocity, steady_inlet_pressure};
use crate::model::valve::{required_opening, ValveLimit};
use crate::plant::{CoreSignals, CoreState, Ship};
use crate::units::{kg_per_j_to_g_per_kwh, mps_to_kn};

/// One steady operating point with every field of MODEL.md §4.1 (SI; `V_kn`, `rpm`, `SFOC` in kn,
/// 1/min, g/kWh as named there). Serialised with exactly the §4.1 names.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyPoint {
    /// Loading condition.
    pub cond: String,
    /// Which speed is given: serialised "V" (ship speed) or "N" (engine speed).
    #[serde(serialize_with = "serialize_mode")]
    pub mode: ControlMode,
    /// Assist law, serialised by name.
    #[serde(serialize_with = "serialize_law")]
    pub assist: AssistLaw,
    /// Bleed fraction β of G_nom [-].
    pub beta: f64,
    /// ALS air flow G_als = β G_nom [kg/s].
    pub G_als: f64,
    /// Ship speed [m/s].
    pub V_s: f64,
    /// Ship speed \[kn\].
    pub V_kn: f64,
    /// Engine speed [rev/s].
    pub n_e: f64,
    /// Engine speed [1/min].
    pub rpm: f64,
    /// Advance ratio [-].
    pub J: f64,
    /// Thrust coefficient [-].
    pub K_T: f64,
    /// Torque coefficient [-].
    pub K_Q: f64,
    /// Thrust \[N\].
    pub T_p: f64,
    /// Propeller torque [N m].
    pub Q_p: f64,
    /// Resistance (P19) \[N\].
    pub R_t: f64,
    /// Resistance ratio (P9) [-].
    pub C_r: f64,
    /// Air-layer thickness (P6) \[m\].
    pub t_a: f64,
    /// Engine torque [N m].
    pub Q_e: f64,
    /// Brake power \[W\].
    pub P_B: f64,
    /// P_B/P_MCR [-].
    pub load: f64,
    /// Fuel rack [-].
    pub F_p: f64,
    /// Scavenge receiver pressure \[Pa\].
    pub P_s: f64,
    /// Compressor outlet pressure \[Pa\].
    pub P_c: f64,
    /// Exhaust receiver pressure \[Pa\].
    pub P_exh: f64,
    /// Exhaust receiver temperature \[K\].
    pub T_exh: f64,
    /// Cylinder air flow [kg/s].
    pub G_a: f64,
    /// Compressor flow [kg/s].
    pub G_c: f64,
    /// Fuel flow [kg/s].
    pub G_f: f64,
    /// Turbine flow [kg/s].
    pub G_exh: f64,
    /// Air–fuel ratio [-].
    pub AFR: f64,
    /// Relative thermal efficiency [-].
    pub eta_c: f64,
    /// Indicated mean effective pressure \[Pa\].
    pub IMEP: f64,
    /// Friction mean effective pressure \[Pa\].
    pub FMEP: f64,
    /// Turbine power \[W\].
    pub W_T: f64,
    /// Compressor power \[W\].
    pub W_c: f64,
    /// Assist power, mechanical \[W\].
    pub W_as: f64,
    /// Assist power, electrical \[W\].
    pub W_el: f64,
    /// Main-engine SFOC [g/kWh].
    pub SFOC: f64,
    /// Genset fuel [kg/s].
    pub G_gen: f64,
    /// G_f + G_gen [kg/s].
    pub FOC_total: f64,
    /// Hydrostatic back pressure \[Pa\].
    pub P_out: f64,
    /// Pipe outlet node pressure \[Pa\].
    pub P_N: f64,
    /// Valve outlet (first pipe node) pressure \[Pa\].
    pub P_bp: f64,
    /// Required valve opening [-]; `None` (JSON null, "∞" in §4.1) when no opening can pass the
    /// flow; above 1 when the valve is too small.
    pub u_v: Option<f64>,
    /// Air velocity at the pipe outlet [m/s].
    pub u_pipe_max: f64,
    /// Net fuel saving against the β = 0 baseline (§4.2; per distance in mode N) [-].
    pub net_saving: f64,
    /// Reference scavenge pressure of the assist law (baseline P_s) \[Pa\].
    pub P_ref: f64,
    /// All §4.3 constraints hold.
    pub feasible: bool,
    /// The violated §4.3 limits, in the order they are checked.
    pub violated: Vec<Limit>,
    /// Converged, or why the point is outside the model's validity.
    pub status: PointStatus,
    /// Newton iterations of the engine balance.
    #[serde(skip)]
    pub iterations: usize,
    /// The engine unknowns, for warm starts.
    #[serde(skip)]
    pub engine_state: EngineState,
}
/// The status of a solved point: converged inside the model's validity, or converged outside it
/// (serialised as the text shown to users).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointStatus {
    /// Converged inside the model's validity.
    Converged,
    /// Converged at an advance ratio outside the open-water data (§4.3 item 10).
    OutsideValidity {
        /// The point's advance ratio J [-].
        j: f64,
        /// The largest advance ratio the data cover [-].
        j_max: f64,
    },
}

impl PointStatus {
    /// Whether the point converged inside the model's validity.
    pub fn is_converged(self) -> bool {
        self == PointStatus::Converged
    }
}

impl std::fmt::Display for PointStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PointStatus::Converged => f.write_str("converged"),
            PointStatus::OutsideValidity { j, j_max } => write!(
                f,
                "outside validity: J = {j:.4} not in [0, {j_max}] (B-series range)"
            ),
        }
    }
}

impl PartialEq<&str> for PointStatus {
    /// Compares the shown text with `other`, piece by piece as it is formatted.
    fn eq(&self, other: &&str) -> bool {
        struct Rest<'a>(Option<&'a str>);
        impl std::fmt::Write for Rest<'_> {
            fn write_str(&mut self, s: &str) -> std::fmt::Result {
                self.0 = self.0.and_then(|r| r.strip_prefix(s));
                Ok(())
            }
        }
        let mut rest = Rest(Some(other));
        std::fmt::write(&mut rest, format_args!("{self}")).is_ok() && rest.0 == Some("")
    }
}

impl Serialize for PointStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

fn serialize_mode<S: serde::Serializer>(m: &ControlMode, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(m.label())
}

fn serialize_law<S: serde::Serializer>(law: &AssistLaw, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(law.name())
}

/// The numeric §4.1 fields of a point with their names (all but `u_v`, which may be "∞").
pub(super) fn numeric_fields(p: &SteadyPoint) -> [(&'static str, f64); 44] {
    [
        ("beta", p.beta),
        ("G_als", p.G_als),
        ("V_s", p.V_s),
        ("V_kn", p.V_kn),
        ("n_e", p.n_e),
        ("rpm", p.rpm),
        ("J", p.J),
        ("K_T", p.K_T),
        ("K_Q", p.K_Q),
        ("T_p", p.T_p),
        ("Q_p", p.Q_p),
        ("R_t", p.R_t),
        ("C_r", p.C_r),
        ("t_a", p.t_a),
        ("Q_e", p.Q_e),
        ("P_B", p.P_B),
        ("load", p.load),
        ("F_p", p.F_p),
        ("P_s", p.P_s),
        ("P_c", p.P_c),
        ("P_exh", p.P_exh),
        ("T_exh", p.T_exh),
        ("G_a", p.G_a),
        ("G_c", p.G_c),
        ("G_f", p.G_f),
        ("G_exh", p.G_exh),
        ("AFR", p.AFR),
        ("eta_c", p.eta_c),
        ("IMEP", p.IMEP),
        ("FMEP", p.FMEP),
        ("W_T", p.W_T),
        ("W_c", p.W_c),
        ("W_as", p.W_as),
        ("W_el", p.W_el),
        ("SFOC", p.SFOC),
        ("G_gen", p.G_gen),
        ("FOC_total", p.FOC_total),
        ("P_out", p.P_out),
        ("P_N", p.P_N),
        ("P_bp", p.P_bp),
        ("u_pipe_max", p.u_pipe_max),
        ("net_saving", p.net_saving),
        ("P_ref", p.P_ref),
        ("u_v", p.u_v.unwrap_or(0.0)),
    ]
}

/// Names of the numeric §4.1 fields of `p` that are NaN or infinite (`u_v` may be "∞": `None`).
pub(super) fn non_finite_fields(p: &SteadyPoint) -> Vec<String> {
    numeric_fields(p)
        .iter()
        .filter(|(_, v)| !v.is_finite())
        .map(|(k, _)| k.to_string())
        .collect()
}
/// Assembles the §4.1 record from a solved state.
#[allow(clippy::too_many_arguments)]
pub(super) fn record(
    ship: &Ship,
    req: &PointRequest,
    law: AssistLaw,
    g_als: f64,
    state: &CoreState,
    x: &EngineState,
    sig: &CoreSignals,
    p_ref: f64,
) -> SteadyPoint {
    let pl = ship.plant;
    let e = &pl.engine;
    let air = &pl.air;
    let p_n = last_node_pressure(air, ship.p_out, e.t_s, g_als);
    let p_bp = steady_inlet_pressure(air, e.t_s, p_n, g_als);
    let u_v = match required_opening(air, e.t_s, g_als, x.p_s, p_bp) {
        Ok(u) => Some(u),
        Err(ValveLimit::TooSmall(ratio)) if ratio <= 2.0 => {
            Some(2.0 / std::f64::consts::PI * (1.0 - ratio).acos())
        }
        Err(_) => None,
    };
    let w_el = electrical_power(&pl.assist, x.w_as);
    let g_gen = genset_fuel(&pl.assist, x.w_as);
    let cyl = &sig.cyl;
    SteadyPoint {
        cond: ship.cond.name.clone(),
        mode: req.mode.control(),
        assist: law,
        beta: req.beta,
        G_als: g_als,
        V_s: state.v_s,
        V_kn: mps_to_kn(state.v_s),
        n_e: state.n,
        rpm: state.n * 60.0,
        J: sig.hp.j,
        K_T: sig.hp.k_t,
        K_Q: sig.hp.k_q,
        T_p: sig.hp.thrust,
        Q_p: sig.hp.q_p,
        R_t: sig.hp.r_t,
        C_r: sig.hp.c_r,
        t_a: sig.hp.t_a,
        Q_e: cyl.q_e,
        P_B: cyl.p_b,
        load: cyl.p_b / e.p_mcr,
        F_p: x.f_p,
        P_s: x.p_s,
        P_c: sig.p_c,
        P_exh: sig.p_exh,
        T_exh: state.t_exh,
        G_a: sig.g_a,
        G_c: sig.g_c,
        G_f: cyl.g_f,
        G_exh: sig.g_exh,
        AFR: cyl.afr,
        eta_c: cyl.eta_c,
        IMEP: cyl.imep,
        FMEP: cyl.fmep,
        W_T: sig.w_t,
        W_c: state.w_c,
        W_as: x.w_as,
        W_el: w_el,
        SFOC: kg_per_j_to_g_per_kwh(cyl.g_f / cyl.p_b),
        G_gen: g_gen,
        FOC_total: cyl.g_f + g_gen,
        P_out: ship.p_out,
        P_N: p_n,
        P_bp: p_bp,
        u_v,
        u_pipe_max: outlet_velocity(air, e.t_s, p_n, g_als),
        net_saving: 0.0,
        P_ref: if p_ref.is_nan() { x.p_s } else { p_ref },
        feasible: true,
        violated: Vec::new(),
        status: PointStatus::Converged,
        iterations: 0,
        engine_state: *x,
    }
}
