//! The assembled plant in one loading condition: the single set of balance equations that both the
//! steady-state solver (rates set to zero, MODEL.md §1.12) and the transient integrator (rates
//! integrated, §1.11) evaluate.
//!
//! [`Ship::hull_propeller`] holds the propeller–hull balance (P8, P9, P19, P20, P6) and
//! [`Ship::core`] the engine, turbocharger and receivers (P7, P10–P18); the pipe's method of lines
//! lives in [`crate::model::pipe`]. Nothing here is repeated elsewhere.

pub mod dynamics;
pub mod steady;

use crate::model::engine::{self, Cylinders, GasPowers};
use crate::model::hull;
use crate::model::injector::outlet_pressure;
use crate::model::propeller::{self, BSeries};
use crate::params::{LoadingCondition, Plant};

/// The plant in one loading condition, with the condition-dependent constants precomputed.
#[derive(Debug, Clone)]
pub struct Ship<'a> {
    /// All plant parameters.
    pub plant: &'a Plant,
    /// The loading condition sailed.
    pub cond: &'a LoadingCondition,
    /// The propeller's open-water polynomials.
    pub screw: BSeries,
    /// Hydrostatic back pressure at the injectors P_out \[Pa\] (P22).
    pub p_out: f64,
    /// Surge inertia M_t \[kg\] (P8).
    pub surge_mass: f64,
    /// Torque at MCR Q_MCR [N m].
    pub q_mcr: f64,
}

/// Why the plant cannot be set up for a condition.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShipError {
    /// The study defines no such loading condition.
    #[error("unknown condition `{name}` (the study defines: {known})")]
    UnknownCondition {
        /// Requested name.
        name: String,
        /// Comma-separated names the study defines.
        known: String,
    },
    /// The propeller data lie outside the B-series.
    #[error("propeller: {0}")]
    Propeller(#[from] propeller::PropellerRangeError),
}

/// The propeller–hull balance at one instant (P6, P8, P9, P19, P20).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HullPropeller {
    /// Advance ratio J [-].
    pub j: f64,
    /// Thrust coefficient K_T [-].
    pub k_t: f64,
    /// Torque coefficient K_Q [-].
    pub k_q: f64,
    /// Thrust T_p \[N\].
    pub thrust: f64,
    /// Propeller torque Q_p (with η_R) [N m].
    pub q_p: f64,
    /// Hull resistance R_t(V) with the sea margin \[N\] (MODEL.md §7.1).
    pub r_t: f64,
    /// Resistance ratio C_r [-].
    pub c_r: f64,
    /// Air-layer thickness t_a \[m\].
    pub t_a: f64,
    /// Net surge force (1 − t_p) T_p − C_r R_t \[N\]; zero at steady state.
    pub surge_force: f64,
}

/// The hull side of the propeller–hull balance at one ship speed and air flow (P6, P9, P19).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullResistance {
    /// Hull resistance R_t(V) with the sea margin \[N\] (MODEL.md §7.1).
    pub r_t: f64,
    /// Resistance ratio C_r [-].
    pub c_r: f64,
    /// Air-layer thickness t_a \[m\].
    pub t_a: f64,
}

/// The physical (non-controller, non-pipe) states of the plant (§1.11).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoreState {
    /// Engine (= propeller) speed n [rev/s].
    pub n: f64,
    /// Ship speed V_s [m/s].
    pub v_s: f64,
    /// Scavenge receiver pressure P_s \[Pa\].
    pub p_s: f64,
    /// Exhaust receiver gas mass m_er \[kg\].
    pub m_er: f64,
    /// Exhaust receiver temperature T_exh \[K\].
    pub t_exh: f64,
    /// Compressor power W_c \[W\].
    pub w_c: f64,
}

/// Inputs to the core from the controllers and the air distribution system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoreInputs {
    /// Fuel-rack index F_p [-].
    pub f_p: f64,
    /// Assist power on the turbocharger shaft W_as \[W\].
    pub w_as: f64,
    /// Air leaving the scavenge receiver through the bypass valve G_bp = G_als [kg/s].
    pub g_bp: f64,
    /// Air leaving the pipe into the sea G_inj [kg/s] (sets the air layer).
    pub g_inj: f64,
}

/// Algebraic quantities of the core at one instant (§1.11 steps 2–5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoreSignals {
    /// Exhaust receiver pressure P_exh \[Pa\].
    pub p_exh: f64,
    /// Cylinder air flow G_a [kg/s].
    pub g_a: f64,
    /// Compressor flow G_c [kg/s].
    pub g_c: f64,
    /// Compressor outlet pressure P_c \[Pa\].
    pub p_c: f64,
    /// Turbine flow G_exh [kg/s].
    pub g_exh: f64,
    /// Turbine power W_T \[W\].
    pub w_t: f64,
    /// Cylinder process.
    pub cyl: Cylinders,
    /// Propeller–hull balance.
    pub hp: HullPropeller,
}

/// The gas path at one state (§1.11 step 2, [`Ship::gas_path`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasPath {
    /// Cylinder air flow G_a [kg/s] (P12).
    pub g_a: f64,
    /// Cylinder process (P13, P17, P18).
    pub cyl: Cylinders,
    /// Turbine flow G_exh [kg/s] (§1.7.7).
    pub g_exh: f64,
    /// Turbine power W_T \[W\] (P16).
    pub w_t: f64,
    /// The powers computed on the way, for the derivatives of the same path.
    pub powers: GasPowers,
}

/// Time derivatives of the core states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoreRates {
    /// dn/dt [rev/s²] (P7).
    pub n: f64,
    /// dV_s/dt [m/s²] (P8).
    pub v_s: f64,
    /// dP_s/dt [Pa/s] (P10).
    pub p_s: f64,
    /// dm_er/dt [kg/s] (P11).
    pub m_er: f64,
    /// dT_exh/dt [K/s] (P11).
    pub t_exh: f64,
    /// dW_c/dt [W/s] (P15).
    pub w_c: f64,
}

impl<'a> Ship<'a> {
    /// Sets up the plant in the loading condition called `condition`.
    pub fn new(plant: &'a Plant, condition: &str) -> Result<Self, ShipError> {
        let cond = plant
            .condition(condition)
            .ok_or_else(|| ShipError::UnknownCondition {
                name: condition.to_string(),
                known: plant
                    .conditions
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        Self::with_condition(plant, cond)
    }

    /// Sets up the plant in a loading condition given directly (e.g. a voyage profile's condition,
    /// or one with a resistance margin applied).
    pub fn with_condition(plant: &'a Plant, cond: &'a LoadingCondition) -> Result<Self, ShipError> {
        let p = &plant.propeller;
        let screw = BSeries::cached(p.blades, p.ear, p.pitch_ratio)?;
        Ok(Ship {
            plant,
            cond,
            screw,
            p_out: outlet_pressure(&plant.env, cond),
            surge_mass: hull::surge_mass(&plant.env, &plant.hull, cond),
            q_mcr: engine::mcr_torque(&plant.engine),
        })
    }

    /// Propeller thrust and torque, hull resistance with the air layer, and the net surge force
    /// at engine speed `n`, ship speed `v_s` and injected air `g_inj` (P6, P9, P19, P20).
    pub fn hull_propeller(&self, n: f64, v_s: f64, g_inj: f64) -> HullPropeller {
        self.hull_propeller_with(n, v_s, &self.hull_resistance(v_s, g_inj))
    }

    /// The hull side of [`Ship::hull_propeller`] at ship speed `v_s` and injected air `g_inj`,
    /// which does not depend on the engine speed: the condition's resistance R_t(V) with its sea
    /// margin (P19 for the regression method, the method itself otherwise, MODEL.md §7.1),
    /// air-layer thickness (P6) and resistance ratio (P9).
    pub fn hull_resistance(&self, v_s: f64, g_inj: f64) -> HullResistance {
        let pl = self.plant;
        let r_t = hull::total_resistance(&pl.env, &pl.hull, self.cond, v_s);
        let t_a = hull::air_layer_thickness(&pl.env, &pl.hull, self.cond, g_inj, v_s);
        let c_r = hull::resistance_ratio(&pl.env, &pl.hull, self.cond, &pl.als_drag, t_a, v_s);
        HullResistance { r_t, c_r, t_a }
    }

    /// [`Ship::hull_propeller`] at engine speed `n` and ship speed `v_s` with the hull side
    /// `hull` = [`Ship::hull_resistance`] at that ship speed already evaluated (P20 and the
    /// propeller, P8's surge force): a caller that varies only the engine speed (the propeller
    /// balance of mode V, §1.12 step 1) evaluates the hull once.
    pub fn hull_propeller_with(&self, n: f64, v_s: f64, hull: &HullResistance) -> HullPropeller {
        let pl = self.plant;
        let prop = &pl.propeller;
        let j = propeller::advance_ratio(self.cond.wake, v_s, n, prop.diameter);
        let k_t = self.screw.kt(j);
        let k_q = self.screw.kq(j);
        let thrust = propeller::thrust(k_t, pl.env.rho_w, n, prop.diameter);
        let q_p = propeller::torque(k_q, pl.env.rho_w, n, prop.diameter, self.cond.eta_r);
        let HullResistance { r_t, c_r, t_a } = *hull;
        HullPropeller {
            j,
            k_t,
            k_q,
            thrust,
            q_p,
            r_t,
            c_r,
            t_a,
            surge_force: (1.0 - self.cond.thrust_deduction) * thrust - c_r * r_t,
        }
    }

    /// Engine air flow, cylinder process and turbine at receiver pressures and exhaust temperature
    /// (§1.11 step 2).
    pub fn gas_path(&self, n: f64, f_p: f64, p_s: f64, p_exh: f64, t_exh: f64) -> GasPath {
        self.gas_path_with(n, f_p, (p_s, p_exh), |_| t_exh)
    }

    /// [`Ship::gas_path`] with the exhaust temperature the turbine sees given by `t_exh` from the
    /// cylinder process (the steady point's T_exh = T_eo, which the cylinders determine without
    /// it), at receiver pressures `(p_s, p_exh)`.
    #[inline]
    pub fn gas_path_with(
        &self,
        n: f64,
        f_p: f64,
        (p_s, p_exh): (f64, f64),
        t_exh: impl FnOnce(&Cylinders) -> f64,
    ) -> GasPath {
        let e = &self.plant.engine;
        let env = &self.plant.env;
        let (g_a, cylinders) = engine::cylinder_air_flow_with_root(e, p_s, p_exh);
        let cyl = engine::cylinders(e, n, f_p, g_a);
        let (g_exh, w_t, (turbine, expansion)) = engine::turbine(e, env, p_exh, t_exh(&cyl));
        GasPath {
            g_a,
            cyl,
            g_exh,
            w_t,
            powers: GasPowers {
                cylinders,
                turbine,
                expansion,
            },
        }
    }

    /// The core balance equations (§1.11 steps 2–6): rates of the six physical states and the
    /// algebraic signals, for given controller outputs and valve/pipe flows.
    pub fn core(&self, x: &CoreState, u: &CoreInputs) -> (CoreRates, CoreSignals) {
        let e = &self.plant.engine;
        let p_exh = engine::exhaust_pressure(e, x.m_er, x.t_exh);
        let gas = self.gas_path(x.n, u.f_p, x.p_s, p_exh, x.t_exh);
        let hp = self.hull_propeller(x.n, x.v_s, u.g_inj);
        self.core_from(x, u, p_exh, &gas, hp)
    }

    /// [`Ship::core`] with its first steps already done: `p_exh` = P_exh(m_er, T_exh) (P11),
    /// `gas` = [`Ship::gas_path`] at the state and `hp` = [`Ship::hull_propeller`] at the state
    /// (§1.11 steps 2–3). Computes the compressor (P14), the cooler and the rates (§1.11 steps 4–6).
    /// Callers that hold these values (the steady solver, which keeps n and V_s fixed) save their
    /// re-evaluation; given the same values the result is that of [`Ship::core`].
    #[inline]
    pub fn core_from(
        &self,
        x: &CoreState,
        u: &CoreInputs,
        p_exh: f64,
        gas: &GasPath,
        hp: HullPropeller,
    ) -> (CoreRates, CoreSignals) {
        let e = &self.plant.engine;
        let GasPath {
            g_a,
            cyl,
            g_exh,
            w_t,
            ..
        } = *gas;
        let g_c = engine::compressor_flow(e, &self.plant.env, x.w_c, x.p_s);
        let p_c = engine::compressor_outlet_pressure(e, x.p_s, g_c);
        let (dm, dt) =
            engine::exhaust_receiver_rates(x.m_er, x.t_exh, g_a + cyl.g_f, cyl.t_eo, g_exh);
        let rates = CoreRates {
            n: engine::shaft_acceleration(&self.plant.propeller, cyl.q_e, hp.q_p),
            v_s: hp.surge_force / self.surge_mass,
            p_s: engine::scavenge_pressure_rate(e, g_c, g_a, u.g_bp),
            m_er: dm,
            t_exh: dt,
            w_c: engine::compressor_power_rate(e, w_t, u.w_as, x.w_c),
        };
        let signals = CoreSignals {
            p_exh,
            g_a,
            g_c,
            p_c,
            g_exh,
            w_t,
            cyl,
            hp,
        };
        (rates, signals)
    }
}
