//! ALS air distribution (bypass valve, pipe, injectors) and turbocharger assist parameters
//! (MODEL.md §1.8, §1.9.4, §1.10, §3 `[air_distribution]`, `[assist]`), with the declared range of
//! each study key they are read from, and the domains of the design variables they hold (pipe
//! diameter, assist rating, droop gain; `[design]`).

use super::spec::{Bound, Field, Interval, KeySpec, ParamError, Ranged, Rule, Scale};
use crate::units::{G_PER_KWH_PER_KG_PER_J, W_PER_KW};

/// Range of the number of pipe nodes N of the method of lines (MODEL.md §1.8.4). The upper limit
/// bounds the run time of a transient, whose work grows with N: the Radau IIA integrator factors
/// the banded pipe block and the Schur complement of the 11 lumped states (crates/numerics/src/ode/linear.rs),
/// O(N) per factorisation, and each finite-difference Jacobian costs a fixed number of right-hand
/// sides of O(N) each. Measured on a 2-core CI-class machine (`cargo bench --bench transient --
/// pipe_nodes`), the reference study's 600 s switch-on and switch-off in mode N takes 23 ms at
/// N = 20 and 147 ms at N = 200 (about 10,000 right-hand sides and 13 Jacobians at every N);
/// 200 nodes are far finer than the pipe's acoustics need.
pub const PIPE_NODES: (f64, f64) = (3.0, 200.0);
/// Largest pipe roughness as a fraction of the smallest design pipe diameter
/// (`design.d_pipe_m.min`): ε/d = 0.01 is far rougher than any commercial pipe (steel
/// ≈ 4.5e-5 m) and well inside the Moody chart (ε/d ≤ 0.05) on which the Colebrook–White
/// friction factor (MODEL.md §1.8.6, §5.2) rests; at 1e300 m the friction factor degenerates and
/// the pipe pressure drop read 0.
pub const MAX_RELATIVE_ROUGHNESS: f64 = 0.01;
/// Range of the fuel-to-electricity efficiency of the gensets that power the assist, which sets
/// the range of `genset_sfoc_g_per_kwh` = 3.6e9/(η LHV): 0.2 (a small, part-loaded set) to 0.6
/// (beyond any diesel genset), i.e. about 140–420 g/kWh for marine diesel oil.
pub const GENSET_EFFICIENCY: (f64, f64) = (0.2, 0.6);

/// `[air_distribution] pipe_nodes`: a whole number in [`PIPE_NODES`].
pub const PIPE_NODE_COUNT: Rule = Rule::count(
    "pipe_nodes",
    PIPE_NODES.0,
    PIPE_NODES.1,
    "pipe nodes N of the method of lines; at most 200, far finer than the pipe's acoustics need \
     (the transient's work grows with N)",
);

/// `[air_distribution] valve_discharge_slope` for a discharge coefficient `mu_v0` at r = 1:
/// μ_v1 in (−μ_v0, 1 − μ_v0], which keeps μ_v0 + μ_v1 (1 − r) in (0, 1] for r in [0, 1]
/// (MODEL.md §1.8.2).
pub fn valve_slope_rule(mu_v0: f64) -> Rule {
    Rule {
        key: "valve_discharge_slope",
        range: Interval {
            lo: Bound::Open(-mu_v0),
            hi: Bound::Closed(1.0 - mu_v0),
        },
        unit: "",
        what: "slope mu_v1 of mu_v0 + mu_v1 (1 - r); keeps the discharge coefficient in (0, 1]",
        whole: false,
    }
}

/// `[assist] genset_sfoc_g_per_kwh` for fuel of lower heating value `lhv` [J/kg]:
/// [`genset_sfoc_bounds_g_per_kwh`] in g/kWh.
pub fn genset_sfoc_rule(lhv: f64) -> Rule {
    let (lo, hi) = genset_sfoc_bounds_g_per_kwh(lhv);
    Rule::closed(
        "genset_sfoc_g_per_kwh",
        lo,
        hi,
        "g/kWh",
        "genset SFOC; 3.6e9/(eta LHV) for a genset efficiency eta in [0.2, 0.6]",
    )
}

/// ALS air distribution: bypass valve, pipe and injectors (MODEL.md §1.8).
#[derive(Debug, Clone, PartialEq)]
pub struct AirDistribution {
    /// Pipe length L_p \[m\].
    pub length: f64,
    /// Pipe (and valve nominal bore) diameter d_p \[m\].
    pub diameter: f64,
    /// Absolute wall roughness ε \[m\].
    pub roughness: f64,
    /// Number of pipe nodes N of the method of lines [-].
    pub nodes: usize,
    /// Valve discharge coefficient at r = 1, μ_v0 [-].
    pub mu_v0: f64,
    /// Slope of the valve discharge coefficient with (1 − r), μ_v1 [-].
    pub mu_v1: f64,
    /// Valve actuator time constant τ_v \[s\].
    pub tau_v: f64,
    /// Effective injector area (C_d A)_inj \[m²\].
    pub cda_inj: f64,
}

/// Turbocharger assist motor, its controller gains and the gensets feeding it (MODEL.md §1.9.4, §1.10).
#[derive(Debug, Clone, PartialEq)]
pub struct Assist {
    /// Assist rating W_as,max \[W\] (mechanical, on the turbocharger shaft).
    pub w_as_max: f64,
    /// Motor and converter efficiency η_el [-].
    pub eta_el: f64,
    /// Genset specific fuel consumption SFOC_gen [kg/J].
    pub sfoc_gen: f64,
    /// Droop gain K_d [W/Pa].
    pub k_d: f64,
    /// Astatic PI proportional gain K_pa [W/Pa].
    pub k_pa: f64,
    /// Astatic PI integral gain K_ia [W/(Pa s)].
    pub k_ia: f64,
}

/// Domain of the design variable pipe (and valve bore) diameter d_p (`[design] d_pipe_m`):
/// 0.02–2 m.
pub const PIPE_DIAMETER_M: KeySpec =
    KeySpec::new("d_pipe_m", 0.02, 2.0, "m", "pipe diameter", Scale::Same);
/// `[air_distribution] pipe_length_m`.
pub const PIPE_LENGTH_M: KeySpec = KeySpec::new(
    "pipe_length_m",
    1.0,
    1000.0,
    "m",
    "pipe length",
    Scale::Same,
);
/// `[air_distribution] valve_discharge_coefficient`.
pub const VALVE_DISCHARGE_COEFFICIENT: KeySpec = KeySpec::new(
    "valve_discharge_coefficient",
    0.1,
    1.0,
    "",
    "valve discharge coefficient mu_v0 at r = 1",
    Scale::Same,
);
/// `[air_distribution] valve_time_constant_s`.
pub const VALVE_TIME_CONSTANT_S: KeySpec = KeySpec::new(
    "valve_time_constant_s",
    0.01,
    60.0,
    "s",
    "valve actuator time constant",
    Scale::Same,
);
/// `[air_distribution] injector_effective_area_m2`.
pub const INJECTOR_EFFECTIVE_AREA_M2: KeySpec = KeySpec::new(
    "injector_effective_area_m2",
    0.0001,
    1.0,
    "m2",
    "effective injector area",
    Scale::Same,
);

impl Ranged for AirDistribution {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &PIPE_LENGTH_M,
            get: |x| x.length,
            set: |x, v| x.length = v,
        },
        Field {
            spec: &VALVE_DISCHARGE_COEFFICIENT,
            get: |x| x.mu_v0,
            set: |x, v| x.mu_v0 = v,
        },
        Field {
            spec: &VALVE_TIME_CONSTANT_S,
            get: |x| x.tau_v,
            set: |x, v| x.tau_v = v,
        },
        Field {
            spec: &INJECTOR_EFFECTIVE_AREA_M2,
            get: |x| x.cda_inj,
            set: |x, v| x.cda_inj = v,
        },
    ];

    fn table(&self) -> String {
        "air_distribution".to_string()
    }

    /// The pipe diameter in its design domain [`PIPE_DIAMETER_M`], the roughness up to
    /// [`MAX_RELATIVE_ROUGHNESS`] of it, the node count a whole number in [`PIPE_NODES`], and
    /// the valve's discharge slope, which keeps μ_v0 + μ_v1 (1 − r) in (0, 1] (§1.8.2).
    fn dependent(&self) -> Result<(), ParamError> {
        PIPE_DIAMETER_M.check_si("design.d_pipe_m", self.diameter)?;
        Rule::closed(
            "pipe_roughness_m",
            0.0,
            MAX_RELATIVE_ROUGHNESS * self.diameter,
            "m",
            "absolute wall roughness; 0 is hydraulically smooth, at most 1 % of the pipe diameter",
        )
        .check("air_distribution", self.roughness)?;
        PIPE_NODE_COUNT.check("air_distribution", self.nodes as f64)?;
        valve_slope_rule(self.mu_v0).check("air_distribution", self.mu_v1)
    }
}

/// Domain of the design variable assist rating W_as,max (`[design] assist_rating_kw`):
/// 0–20,000 kW, a turbocharger motor being a fraction of the largest main engines' 100 MW.
pub const ASSIST_RATING_KW: KeySpec = KeySpec::new(
    "assist_rating_kw",
    0.0,
    20000.0,
    "kW",
    "assist rating",
    Scale::Times(W_PER_KW),
);
/// Domain of the design variable droop gain K_d (`[design] droop_gain_w_per_pa`):
/// 0.01–1000 W/Pa (1 kW/bar to 100 MW/bar).
pub const DROOP_GAIN_W_PER_PA: KeySpec = KeySpec::new(
    "droop_gain_w_per_pa",
    0.01,
    1000.0,
    "W/Pa",
    "droop gain",
    Scale::Same,
);
/// `[assist] motor_efficiency`.
pub const MOTOR_EFFICIENCY: KeySpec = KeySpec::new(
    "motor_efficiency",
    0.3,
    1.0,
    "",
    "motor and converter efficiency",
    Scale::Same,
);
/// `[assist] astatic_kp_w_per_pa`.
pub const ASTATIC_KP_W_PER_PA: KeySpec = KeySpec::new(
    "astatic_kp_w_per_pa",
    0.0,
    1000.0,
    "W/Pa",
    "astatic PI proportional gain",
    Scale::Same,
);
/// `[assist] astatic_ki_w_per_pa_s`.
pub const ASTATIC_KI_W_PER_PA_S: KeySpec = KeySpec::new(
    "astatic_ki_w_per_pa_s",
    0.0,
    1000.0,
    "W/(Pa s)",
    "astatic PI integral gain",
    Scale::Same,
);

/// Accepted genset SFOC [g/kWh] for fuel of lower heating value `lhv` [J/kg]: 3.6e9/(η LHV)
/// for a fuel-to-electricity efficiency η in [`GENSET_EFFICIENCY`] (MODEL.md §1.10).
pub fn genset_sfoc_bounds_g_per_kwh(lhv: f64) -> (f64, f64) {
    let sfoc_at = |eta: f64| G_PER_KWH_PER_KG_PER_J / (eta * lhv);
    (sfoc_at(GENSET_EFFICIENCY.1), sfoc_at(GENSET_EFFICIENCY.0))
}

impl Ranged for Assist {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &MOTOR_EFFICIENCY,
            get: |x| x.eta_el,
            set: |x, v| x.eta_el = v,
        },
        Field {
            spec: &ASTATIC_KP_W_PER_PA,
            get: |x| x.k_pa,
            set: |x, v| x.k_pa = v,
        },
        Field {
            spec: &ASTATIC_KI_W_PER_PA_S,
            get: |x| x.k_ia,
            set: |x, v| x.k_ia = v,
        },
    ];

    fn table(&self) -> String {
        "assist".to_string()
    }

    /// The rating and the droop gain in their design domains ([`ASSIST_RATING_KW`],
    /// [`DROOP_GAIN_W_PER_PA`]); the genset SFOC depends on the fuel:
    /// [`Assist::validate_sfoc`].
    fn dependent(&self) -> Result<(), ParamError> {
        ASSIST_RATING_KW.check_si("design.assist_rating_kw", self.w_as_max)?;
        DROOP_GAIN_W_PER_PA.check_si("design.droop_gain_w_per_pa", self.k_d)
    }
}

impl Assist {
    /// The genset SFOC against the fuel's lower heating value `lhv` [J/kg]
    /// ([`genset_sfoc_rule`]).
    pub fn validate_sfoc(&self, lhv: f64) -> Result<(), ParamError> {
        genset_sfoc_rule(lhv).check("assist", self.sfoc_gen * G_PER_KWH_PER_KG_PER_J)
    }
}
