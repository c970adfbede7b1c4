//! The dedicated electric ALS blower (MODEL.md §7.2, study table `[blower]`), with the declared
//! range of each study key and the domains of its two design variables (`[design]`
//! `blower_flow_frac`, `blower_rating_kw`).
//!
//! The `[blower]` table is optional: a study without it gets the defaults of §7.2
//! ([`Blower::default`]), which a bleed-only study never uses.

use super::spec::{Field, KeySpec, ParamError, Ranged, Scale};
use crate::units::W_PER_KW;

/// The blower, its motor and its cost (MODEL.md §7.2), with the design values (flow set point
/// and rating) in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Blower {
    /// Isentropic efficiency η_bl [-] (shaft power over isentropic compression power).
    pub eta_is: f64,
    /// Motor and converter efficiency η_bl,m [-].
    pub eta_motor: f64,
    /// Largest blower pressure ratio π_bl,max = P_bl/P_a [-] (a limit of §7.2).
    pub pi_max: f64,
    /// Time constant τ_bl of the delivered flow's first-order lag (speed ramp) \[s\].
    pub tau: f64,
    /// Installed cost per kW of shaft rating [USD/kW].
    pub cost_usd_per_kw: f64,
    /// Flow set point β_bl, a fraction of G_nom [-] (design variable).
    pub flow_frac: f64,
    /// Shaft-power rating W_bl,max \[W\] (design variable).
    pub rating: f64,
}

/// §7.2 default of `isentropic_efficiency`.
pub const DEFAULT_ISENTROPIC_EFFICIENCY: f64 = 0.70;
/// §7.2 default of `motor_efficiency`.
pub const DEFAULT_MOTOR_EFFICIENCY: f64 = 0.93;
/// §7.2 default of `max_pressure_ratio`.
pub const DEFAULT_MAX_PRESSURE_RATIO: f64 = 3.0;
/// §7.2 default of `lag_time_constant_s`.
pub const DEFAULT_LAG_S: f64 = 10.0;
/// §7.2 default of `cost_usd_per_kw`.
pub const DEFAULT_COST_USD_PER_KW: f64 = 500.0;
/// Flow set point of a study whose `[design]` has no `blower_flow_frac`: 0.13 of G_nom, the
/// reference blower point of MODEL.md §7.5 (used only by `steady --air-supply blower` without
/// `--blower-flow-frac`; a bleed-only study's results never depend on it).
pub const DEFAULT_FLOW_FRAC: f64 = 0.13;
/// Rating of a study whose `[design]` has no `blower_rating_kw`: 1,000 kW, far above the shaft
/// power of the §7.5 points, so that the rating binds only when a study sets it.
pub const DEFAULT_RATING_KW: f64 = 1000.0;

impl Default for Blower {
    /// The defaults of MODEL.md §7.2 and the design defaults [`DEFAULT_FLOW_FRAC`],
    /// [`DEFAULT_RATING_KW`].
    fn default() -> Self {
        Blower {
            eta_is: DEFAULT_ISENTROPIC_EFFICIENCY,
            eta_motor: DEFAULT_MOTOR_EFFICIENCY,
            pi_max: DEFAULT_MAX_PRESSURE_RATIO,
            tau: DEFAULT_LAG_S,
            cost_usd_per_kw: DEFAULT_COST_USD_PER_KW,
            flow_frac: DEFAULT_FLOW_FRAC,
            rating: DEFAULT_RATING_KW * W_PER_KW,
        }
    }
}

/// `[blower] isentropic_efficiency`: 0.4 (a small, crude blower) to 0.9 (beyond the best
/// multistage turbo blowers).
pub const ISENTROPIC_EFFICIENCY: KeySpec = KeySpec::new(
    "isentropic_efficiency",
    0.4,
    0.9,
    "",
    "blower isentropic efficiency",
    Scale::Same,
);
/// `[blower] motor_efficiency`.
pub const BLOWER_MOTOR_EFFICIENCY: KeySpec = KeySpec::new(
    "motor_efficiency",
    0.5,
    1.0,
    "",
    "blower motor and converter efficiency",
    Scale::Same,
);
/// `[blower] max_pressure_ratio`: above 1.05 (an ALS needs the hydrostatic head of a few metres
/// of draft), at most 4 (beyond a single-stage blower; a compressor is another machine).
pub const MAX_PRESSURE_RATIO: KeySpec = KeySpec::new(
    "max_pressure_ratio",
    1.05,
    4.0,
    "",
    "largest blower pressure ratio P_bl/P_a",
    Scale::Same,
);
/// `[blower] lag_time_constant_s`.
pub const LAG_TIME_CONSTANT_S: KeySpec = KeySpec::new(
    "lag_time_constant_s",
    0.1,
    120.0,
    "s",
    "time constant of the blower's flow lag (speed ramp)",
    Scale::Same,
);
/// `[blower] cost_usd_per_kw`.
pub const BLOWER_COST_USD_PER_KW: KeySpec = KeySpec::new(
    "cost_usd_per_kw",
    0.0,
    10000.0,
    "USD/kW",
    "installed blower cost per kW of shaft rating",
    Scale::Same,
);
/// Domain of the design variable blower flow β_bl (`[design] blower_flow_frac`), a fraction of
/// G_nom: 0–1 (the engine's whole nominal air flow).
pub const BLOWER_FLOW_FRAC: KeySpec = KeySpec::new(
    "blower_flow_frac",
    0.0,
    1.0,
    "",
    "blower flow set point, fraction of G_nom",
    Scale::Same,
);
/// Domain of the design variable blower rating W_bl,max (`[design] blower_rating_kw`), shaft:
/// 0–20,000 kW.
pub const BLOWER_RATING_KW: KeySpec = KeySpec::new(
    "blower_rating_kw",
    0.0,
    20000.0,
    "kW",
    "blower shaft-power rating",
    Scale::Times(W_PER_KW),
);

impl Ranged for Blower {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &ISENTROPIC_EFFICIENCY,
            get: |x| x.eta_is,
            set: |x, v| x.eta_is = v,
        },
        Field {
            spec: &BLOWER_MOTOR_EFFICIENCY,
            get: |x| x.eta_motor,
            set: |x, v| x.eta_motor = v,
        },
        Field {
            spec: &MAX_PRESSURE_RATIO,
            get: |x| x.pi_max,
            set: |x, v| x.pi_max = v,
        },
        Field {
            spec: &LAG_TIME_CONSTANT_S,
            get: |x| x.tau,
            set: |x, v| x.tau = v,
        },
        Field {
            spec: &BLOWER_COST_USD_PER_KW,
            get: |x| x.cost_usd_per_kw,
            set: |x, v| x.cost_usd_per_kw = v,
        },
    ];

    fn table(&self) -> String {
        "blower".to_string()
    }

    /// The flow set point and the rating in their design domains ([`BLOWER_FLOW_FRAC`],
    /// [`BLOWER_RATING_KW`]).
    fn dependent(&self) -> Result<(), ParamError> {
        BLOWER_FLOW_FRAC.check_si("design.blower_flow_frac", self.flow_frac)?;
        BLOWER_RATING_KW.check_si("design.blower_rating_kw", self.rating)
    }
}
