//! Controller and operating-limit parameters (MODEL.md §1.9, §4.3, §4.5, §3 `[controllers]`,
//! `[limits]`), with the declared range of each study key they are read from, and the domain of
//! the design variable bleed limit (`[design]`).

use super::spec::{Bound, Field, Interval, KeySpec, ParamError, Ranged, Rule, Scale};
use crate::units::S_PER_MIN;

/// Lowest engine speed reference, as a fraction of n_MCR (dead slow is about 0.25).
pub const MIN_SPEED_REFERENCE: f64 = 0.1;
/// Highest engine speed reference, as a fraction of n_MCR (overspeed trips near 1.1–1.2).
pub const MAX_SPEED_REFERENCE: f64 = 1.2;

/// Controller gains and limits (MODEL.md §1.9, §3 `[controllers]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Controllers {
    /// Speed governor proportional gain K_pn [-].
    pub k_pn: f64,
    /// Speed governor integral gain K_in [1/s].
    pub k_in: f64,
    /// Speed governor derivative gain K_dn \[s\].
    pub k_dn: f64,
    /// Derivative filter time constant τ_d \[s\].
    pub tau_d: f64,
    /// Anti-windup back-calculation time constant T_aw \[s\] (all loops).
    pub t_aw: f64,
    /// Bypass-valve PI proportional gain K_pv [-].
    pub k_pv: f64,
    /// Bypass-valve PI integral gain K_iv [1/s].
    pub k_iv: f64,
    /// Ship-speed PI proportional gain K_pV [-].
    pub k_pvs: f64,
    /// Ship-speed PI integral gain K_iV [1/s].
    pub k_ivs: f64,
    /// Lowest engine speed reference n_min [rev/s].
    pub n_min: f64,
    /// Highest engine speed reference n_max [rev/s].
    pub n_max: f64,
    /// Whether the scavenge-air fuel limiter of §1.9.1 is active.
    pub scavenge_limiter: bool,
}

/// Steady and transient operating limits (MODEL.md §4.3, §4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Minimum steady air–fuel ratio AFR_min [-].
    pub afr_min: f64,
    /// Maximum exhaust receiver temperature T_exh,max \[K\].
    pub t_exh_max: f64,
    /// Maximum steady scavenge-pressure deficit versus P_ref \[Pa\].
    pub dps_max: f64,
    /// Maximum air velocity in the pipe [m/s].
    pub u_pipe_max: f64,
    /// Bleed limit β_lim [-].
    pub beta_lim: f64,
    /// Minimum transient air–fuel ratio [-].
    pub afr_min_tr: f64,
    /// Maximum transient scavenge-pressure dip below P_ref \[Pa\].
    pub dps_max_tr: f64,
    /// Maximum transient relative engine-speed deviation |n − n_ref|/n_MCR [-].
    pub dn_max_tr: f64,
    /// Maximum settling time \[s\].
    pub t_settle_max: f64,
    /// Highest propeller advance ratio J in scope of the open-water data J_max [-] (MODEL.md §1.5,
    /// §4.3 item 10): a steady point beyond it is outside the model's validity.
    pub j_max: f64,
    /// The design margin demanded of each steady limit of an ALS point, as a fraction of the
    /// limit (`[limits] design_margin`, MODEL.md §7.4), in [`DESIGN_MARGIN_LIMITS`] order; 0 is
    /// none (the limit itself).
    pub design_margins: [f64; 12],
}

/// The steady limits a design margin may be demanded of (`[limits] design_margin = { name =
/// fraction }`), by their MODEL.md §4.3 names, in the order of
/// `crate::plant::steady::margins::WITH_MARGIN`.
pub const DESIGN_MARGIN_LIMITS: [&str; 12] = [
    "afr_min",
    "t_exh_max",
    "scavenge_deficit",
    "torque_limit",
    "power_limit",
    "overspeed",
    "valve_pressure",
    "valve_opening",
    "pipe_velocity",
    "assist_rating",
    "fuel_rack",
    "underspeed",
];

/// Range of a design margin [fraction of the limit]: none up to half the limit.
pub const DESIGN_MARGIN_RANGE: (f64, f64) = (0.0, 0.5);

/// `[controllers] governor_kp`.
pub const GOVERNOR_KP: KeySpec = KeySpec::new(
    "governor_kp",
    0.0,
    100.0,
    "",
    "governor proportional gain, per unit speed error",
    Scale::Same,
);
/// `[controllers] governor_ki_per_s`.
pub const GOVERNOR_KI_PER_S: KeySpec = KeySpec::new(
    "governor_ki_per_s",
    0.0,
    100.0,
    "1/s",
    "governor integral gain",
    Scale::Same,
);
/// `[controllers] governor_kd_s`.
pub const GOVERNOR_KD_S: KeySpec = KeySpec::new(
    "governor_kd_s",
    0.0,
    10.0,
    "s",
    "governor derivative gain",
    Scale::Same,
);
/// `[controllers] derivative_filter_s`.
pub const DERIVATIVE_FILTER_S: KeySpec = KeySpec::new(
    "derivative_filter_s",
    0.01,
    10.0,
    "s",
    "derivative filter time constant",
    Scale::Same,
);
/// `[controllers] anti_windup_s`.
pub const ANTI_WINDUP_S: KeySpec = KeySpec::new(
    "anti_windup_s",
    0.01,
    100.0,
    "s",
    "anti-windup time constant",
    Scale::Same,
);
/// `[controllers] valve_kp`.
pub const VALVE_KP: KeySpec = KeySpec::new(
    "valve_kp",
    0.0,
    100.0,
    "",
    "bypass-valve proportional gain, per unit of G_nom",
    Scale::Same,
);
/// `[controllers] valve_ki_per_s`.
pub const VALVE_KI_PER_S: KeySpec = KeySpec::new(
    "valve_ki_per_s",
    0.0,
    100.0,
    "1/s",
    "bypass-valve integral gain",
    Scale::Same,
);
/// `[controllers] speed_kp`.
pub const SPEED_KP: KeySpec = KeySpec::new(
    "speed_kp",
    0.0,
    100.0,
    "",
    "ship-speed proportional gain",
    Scale::Same,
);
/// `[controllers] speed_ki_per_s`.
pub const SPEED_KI_PER_S: KeySpec = KeySpec::new(
    "speed_ki_per_s",
    0.0,
    10.0,
    "1/s",
    "ship-speed integral gain",
    Scale::Same,
);

impl Ranged for Controllers {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &GOVERNOR_KP,
            get: |x| x.k_pn,
            set: |x, v| x.k_pn = v,
        },
        Field {
            spec: &GOVERNOR_KI_PER_S,
            get: |x| x.k_in,
            set: |x, v| x.k_in = v,
        },
        Field {
            spec: &GOVERNOR_KD_S,
            get: |x| x.k_dn,
            set: |x, v| x.k_dn = v,
        },
        Field {
            spec: &DERIVATIVE_FILTER_S,
            get: |x| x.tau_d,
            set: |x, v| x.tau_d = v,
        },
        Field {
            spec: &ANTI_WINDUP_S,
            get: |x| x.t_aw,
            set: |x, v| x.t_aw = v,
        },
        Field {
            spec: &VALVE_KP,
            get: |x| x.k_pv,
            set: |x, v| x.k_pv = v,
        },
        Field {
            spec: &VALVE_KI_PER_S,
            get: |x| x.k_iv,
            set: |x, v| x.k_iv = v,
        },
        Field {
            spec: &SPEED_KP,
            get: |x| x.k_pvs,
            set: |x, v| x.k_pvs = v,
        },
        Field {
            spec: &SPEED_KI_PER_S,
            get: |x| x.k_ivs,
            set: |x, v| x.k_ivs = v,
        },
    ];

    fn table(&self) -> String {
        "controllers".to_string()
    }
}

/// The lowest engine speed reference `controllers.min_speed_rpm` for an MCR speed `n_mcr`
/// [rev/s]: in [[`MIN_SPEED_REFERENCE`] n_MCR, n_MCR) rpm.
pub fn min_speed_rule(n_mcr: f64) -> Rule {
    let n_mcr_rpm = n_mcr * S_PER_MIN;
    Rule {
        key: "min_speed_rpm",
        range: Interval {
            lo: Bound::Closed(MIN_SPEED_REFERENCE * n_mcr_rpm),
            hi: Bound::Open(n_mcr_rpm),
        },
        unit: "rpm",
        what: "lowest engine speed reference; at least 0.1 and below engine.mcr_speed_rpm",
        whole: false,
    }
}

/// The highest engine speed reference `controllers.max_speed_rpm` for an MCR speed `n_mcr`
/// [rev/s]: in (n_MCR, [`MAX_SPEED_REFERENCE`] n_MCR] rpm.
pub fn max_speed_rule(n_mcr: f64) -> Rule {
    let n_mcr_rpm = n_mcr * S_PER_MIN;
    Rule {
        key: "max_speed_rpm",
        range: Interval {
            lo: Bound::Open(n_mcr_rpm),
            hi: Bound::Closed(MAX_SPEED_REFERENCE * n_mcr_rpm),
        },
        unit: "rpm",
        what: "highest engine speed reference; above engine.mcr_speed_rpm and at most 1.2 times it",
        whole: false,
    }
}

impl Controllers {
    /// The speed references against the engine's MCR speed `n_mcr` [rev/s]
    /// ([`min_speed_rule`], [`max_speed_rule`]).
    pub fn validate_speeds(&self, n_mcr: f64) -> Result<(), ParamError> {
        min_speed_rule(n_mcr).check("controllers", self.n_min * S_PER_MIN)?;
        max_speed_rule(n_mcr).check("controllers", self.n_max * S_PER_MIN)
    }
}

/// Domain of the design variable bleed limit β_lim (`[design] bleed_limit`): 0–0.5 of G_nom;
/// bleeding more than half the engine's air leaves no scavenge margin.
pub const BLEED_LIMIT: KeySpec = KeySpec::new(
    "bleed_limit",
    0.0,
    0.5,
    "",
    "bleed limit, fraction of G_nom",
    Scale::Same,
);
/// `[limits] min_afr`.
pub const MIN_AFR: KeySpec = KeySpec::new(
    "min_afr",
    10.0,
    80.0,
    "",
    "minimum steady air-fuel ratio",
    Scale::Same,
);
/// `[limits] max_exhaust_temperature_k`.
pub const MAX_EXHAUST_TEMPERATURE_K: KeySpec = KeySpec::new(
    "max_exhaust_temperature_k",
    500.0,
    1000.0,
    "K",
    "maximum exhaust receiver temperature",
    Scale::Same,
);
/// `[limits] max_scavenge_deficit_pa`.
pub const MAX_SCAVENGE_DEFICIT_PA: KeySpec = KeySpec::new(
    "max_scavenge_deficit_pa",
    100.0,
    300000.0,
    "Pa",
    "maximum steady scavenge-pressure deficit",
    Scale::Same,
);
/// `[limits] max_pipe_velocity_m_per_s`.
pub const MAX_PIPE_VELOCITY_M_PER_S: KeySpec = KeySpec::new(
    "max_pipe_velocity_m_per_s",
    1.0,
    150.0,
    "m/s",
    "maximum air velocity in the pipe",
    Scale::Same,
);
/// `[limits] min_afr_transient`.
pub const MIN_AFR_TRANSIENT: KeySpec = KeySpec::new(
    "min_afr_transient",
    10.0,
    80.0,
    "",
    "minimum transient air-fuel ratio",
    Scale::Same,
);
/// `[limits] max_scavenge_dip_transient_pa`.
pub const MAX_SCAVENGE_DIP_TRANSIENT_PA: KeySpec = KeySpec::new(
    "max_scavenge_dip_transient_pa",
    100.0,
    300000.0,
    "Pa",
    "maximum transient scavenge-pressure dip",
    Scale::Same,
);
/// `[limits] max_speed_deviation_transient`.
pub const MAX_SPEED_DEVIATION_TRANSIENT: KeySpec = KeySpec::new(
    "max_speed_deviation_transient",
    1e-4,
    0.5,
    "",
    "maximum transient |n - n_ref|/n_MCR",
    Scale::Same,
);
/// `[limits] max_settling_time_s`.
pub const MAX_SETTLING_TIME_S: KeySpec = KeySpec::new(
    "max_settling_time_s",
    1.0,
    86400.0,
    "s",
    "maximum settling time",
    Scale::Same,
);
/// `[limits] max_advance_ratio`.
pub const MAX_ADVANCE_RATIO: KeySpec = KeySpec::new(
    "max_advance_ratio",
    0.1,
    1.6,
    "",
    "highest propeller advance ratio J in scope",
    Scale::Same,
);

impl Ranged for Limits {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &MIN_AFR,
            get: |x| x.afr_min,
            set: |x, v| x.afr_min = v,
        },
        Field {
            spec: &MAX_EXHAUST_TEMPERATURE_K,
            get: |x| x.t_exh_max,
            set: |x, v| x.t_exh_max = v,
        },
        Field {
            spec: &MAX_SCAVENGE_DEFICIT_PA,
            get: |x| x.dps_max,
            set: |x, v| x.dps_max = v,
        },
        Field {
            spec: &MAX_PIPE_VELOCITY_M_PER_S,
            get: |x| x.u_pipe_max,
            set: |x, v| x.u_pipe_max = v,
        },
        Field {
            spec: &MIN_AFR_TRANSIENT,
            get: |x| x.afr_min_tr,
            set: |x, v| x.afr_min_tr = v,
        },
        Field {
            spec: &MAX_SCAVENGE_DIP_TRANSIENT_PA,
            get: |x| x.dps_max_tr,
            set: |x, v| x.dps_max_tr = v,
        },
        Field {
            spec: &MAX_SPEED_DEVIATION_TRANSIENT,
            get: |x| x.dn_max_tr,
            set: |x, v| x.dn_max_tr = v,
        },
        Field {
            spec: &MAX_SETTLING_TIME_S,
            get: |x| x.t_settle_max,
            set: |x, v| x.t_settle_max = v,
        },
        Field {
            spec: &MAX_ADVANCE_RATIO,
            get: |x| x.j_max,
            set: |x, v| x.j_max = v,
        },
    ];

    fn table(&self) -> String {
        "limits".to_string()
    }

    /// The bleed limit in its design domain [`BLEED_LIMIT`]; every design margin in
    /// [`DESIGN_MARGIN_RANGE`].
    fn dependent(&self) -> Result<(), ParamError> {
        BLEED_LIMIT.check_si("design.bleed_limit", self.beta_lim)?;
        let (lo, hi) = DESIGN_MARGIN_RANGE;
        for (name, &m) in DESIGN_MARGIN_LIMITS.iter().zip(&self.design_margins) {
            crate::params::spec::Rule::closed(
                name,
                lo,
                hi,
                "",
                "design margin, fraction of the limit",
            )
            .check("limits.design_margin", m)?;
        }
        Ok(())
    }
}
