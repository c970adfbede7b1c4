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

/// Declares [`SteadyPoint`] and its list of numeric fields ([`numeric_fields`]) from one list of
/// its numeric §4.1 fields, so that a field is named once: the f64 fields before the valve
/// opening `u_v`, and those after it (the serialised order, MODEL.md §4.1). `numeric_fields`
/// stays a plain array (no serialisation walk): it runs on every steady point.
macro_rules! steady_point {
    (
        before_u_v: [$($(#[$a:meta])* $f:ident,)*]
        after_u_v: [$($(#[$b:meta])* $g:ident,)*]
    ) => {
        /// One steady operating point with every field of MODEL.md §4.1 (SI; `V_kn`, `rpm`, `SFOC`
        /// in kn, 1/min, g/kWh as named there). Serialised with exactly the §4.1 names.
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
            $($(#[$a])* pub $f: f64,)*
            /// Required valve opening [-]; `None` (JSON null, "∞" in §4.1) when no opening can
            /// pass the flow; above 1 when the valve is too small.
            pub u_v: Option<f64>,
            $($(#[$b])* pub $g: f64,)*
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

        /// Number of numeric §4.1 fields ([`numeric_fields`]): the f64 fields and `u_v`.
        const NUMERIC_FIELDS: usize = 1 + [$(stringify!($f),)* $(stringify!($g),)*].len();

        /// The numeric §4.1 fields of a point with their names, in the serialised order with
        /// `u_v` last (`None`, "∞", shown as 0: a point that no opening serves is not an error).
        pub(super) fn numeric_fields(p: &SteadyPoint) -> [(&'static str, f64); NUMERIC_FIELDS] {
            [
                $((stringify!($f), p.$f),)*
                $((stringify!($g), p.$g),)*
                ("u_v", p.u_v.unwrap_or(0.0)),
            ]
        }

        /// Whether every numeric §4.1 field of a point is finite: the check of every solved
        /// point, without building the named list of [`numeric_fields`].
        pub(super) fn all_finite(p: &SteadyPoint) -> bool {
            $(p.$f.is_finite() &&)* $(p.$g.is_finite() &&)* p.u_v.unwrap_or(0.0).is_finite()
        }
    };
}

steady_point! {
    before_u_v: [
        /// Bleed fraction β of G_nom [-].
        beta,
        /// ALS air flow G_als = β G_nom [kg/s].
        G_als,
        /// Ship speed [m/s].
        V_s,
        /// Ship speed \[kn\].
        V_kn,
        /// Engine speed [rev/s].
        n_e,
        /// Engine speed [1/min].
        rpm,
        /// Advance ratio [-].
        J,
        /// Thrust coefficient [-].
        K_T,
        /// Torque coefficient [-].
        K_Q,
        /// Thrust \[N\].
        T_p,
        /// Propeller torque [N m].
        Q_p,
        /// Resistance (P19) \[N\].
        R_t,
        /// Resistance ratio (P9) [-].
        C_r,
        /// Air-layer thickness (P6) \[m\].
        t_a,
        /// Engine torque [N m].
        Q_e,
        /// Brake power \[W\].
        P_B,
        /// P_B/P_MCR [-].
        load,
        /// Fuel rack [-].
        F_p,
        /// Scavenge receiver pressure \[Pa\].
        P_s,
        /// Compressor outlet pressure \[Pa\].
        P_c,
        /// Exhaust receiver pressure \[Pa\].
        P_exh,
        /// Exhaust receiver temperature \[K\].
        T_exh,
        /// Cylinder air flow [kg/s].
        G_a,
        /// Compressor flow [kg/s].
        G_c,
        /// Fuel flow [kg/s].
        G_f,
        /// Turbine flow [kg/s].
        G_exh,
        /// Air–fuel ratio [-].
        AFR,
        /// Relative thermal efficiency [-].
        eta_c,
        /// Indicated mean effective pressure \[Pa\].
        IMEP,
        /// Friction mean effective pressure \[Pa\].
        FMEP,
        /// Turbine power \[W\].
        W_T,
        /// Compressor power \[W\].
        W_c,
        /// Assist power, mechanical \[W\].
        W_as,
        /// Assist power, electrical \[W\].
        W_el,
        /// Main-engine SFOC [g/kWh].
        SFOC,
        /// Genset fuel [kg/s].
        G_gen,
        /// G_f + G_gen [kg/s].
        FOC_total,
        /// Hydrostatic back pressure \[Pa\].
        P_out,
        /// Pipe outlet node pressure \[Pa\].
        P_N,
        /// Valve outlet (first pipe node) pressure \[Pa\].
        P_bp,
    ]
    after_u_v: [
        /// Air velocity at the pipe outlet [m/s].
        u_pipe_max,
        /// Net fuel saving against the β = 0 baseline (§4.2; per distance in mode N) [-].
        net_saving,
        /// Reference scavenge pressure of the assist law (baseline P_s) \[Pa\].
        P_ref,
    ]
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

/// Names of the numeric §4.1 fields of `p` that are NaN or infinite (`u_v` may be "∞": `None`).
pub(super) fn non_finite_fields(p: &SteadyPoint) -> Vec<String> {
    if all_finite(p) {
        return Vec::new();
    }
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
