//! Ambient, hull, loading-condition, air-layer and propeller parameters (MODEL.md §1.1–§1.6, §3
//! `[environment]`, `[hull]`, `[condition.<name>]`, `[als_drag]`, `[propeller]`), with the
//! declared range of each study key they are read from.

use super::resistance::Method;
use super::spec::{Bound, Field, Interval, KeySpec, ParamError, Ranged, Rule, Scale};

/// Largest magnitude of the correlation allowance C_A (ITTC values are of order ±5e-4).
pub const MAX_CORRELATION_ALLOWANCE: f64 = 1e-3;
/// Smallest air-covered area \[m²\]: a smaller one cannot host an injector row.
pub const MIN_COVERED_AREA_M2: f64 = 1.0;
/// Largest draft accepted, as a fraction of L_pp: the study has no depth key (for bulk carriers
/// D ≈ 0.09 L_pp and T < D).
pub const MAX_DRAFT_PER_LPP: f64 = 0.1;
/// Shallowest draft of a loading condition \[m\]: below it the wetted surface and the resistance
/// regression of a seagoing ship of at least 50 m lose their meaning.
pub const MIN_DRAFT_M: f64 = 1.0;
/// Range of the relative rotative efficiency η_R (twin-screw ships ≈ 0.95–0.98, single-screw
/// ships reach ≈ 1.05).
pub const RELATIVE_ROTATIVE_EFFICIENCY: (f64, f64) = (0.9, 1.1);
/// B-series validity range of the number of blades Z [-], inclusive (P20, MODEL.md §1.5).
pub const Z_RANGE: (f64, f64) = (2.0, 7.0);
/// B-series validity range of the expanded area ratio A_E/A_0 [-], inclusive (P20, MODEL.md §1.5).
pub const EAR_RANGE: (f64, f64) = (0.30, 1.05);
/// B-series validity range of the pitch ratio P/D [-], inclusive (P20, MODEL.md §1.5).
pub const PD_RANGE: (f64, f64) = (0.5, 1.4);

/// `[propeller] blades`: a whole number in the B-series range [`Z_RANGE`].
pub const BLADE_COUNT: Rule = Rule::count(
    "blades",
    Z_RANGE.0,
    Z_RANGE.1,
    "number of blades Z, Wageningen B-series range",
);
/// `[condition.<name>] block_coefficient` (regression and table methods): in (0.3, 1].
pub const BLOCK_COEFFICIENT: Rule = Rule {
    key: "block_coefficient",
    range: Interval {
        lo: Bound::Open(0.3),
        hi: Bound::Closed(1.0),
    },
    unit: "",
    what: "block coefficient C_b",
    whole: false,
};

/// `[condition.<name>] draft_m` of a hull of length `l_pp` \[m\]: in [[`MIN_DRAFT_M`],
/// [`MAX_DRAFT_PER_LPP`] L_pp], as the study has no depth key.
pub fn draft_rule(l_pp: f64) -> Rule {
    Rule::closed(
        "draft_m",
        MIN_DRAFT_M,
        MAX_DRAFT_PER_LPP * l_pp,
        "m",
        "even-keel draft; at least 1 m and at most 0.1 length_pp_m, as the study has no depth key",
    )
}

/// Ambient and sea-water properties (MODEL.md §1.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Ambient (and compressor inlet) pressure P_a \[Pa\].
    pub p_a: f64,
    /// Ambient (and compressor inlet) temperature T_a \[K\].
    pub t_a: f64,
    /// Sea-water temperature T_w \[K\] (air in the injected layer).
    pub t_w: f64,
    /// Gravitational acceleration g [m/s²].
    pub g: f64,
    /// Sea-water density ρ_w [kg/m³].
    pub rho_w: f64,
    /// Sea-water kinematic viscosity ν_w [m²/s].
    pub nu_w: f64,
    /// Ambient air density for wind resistance ρ_air,amb [kg/m³].
    pub rho_air_amb: f64,
}

/// Hull data common to every loading condition (MODEL.md §1.4.1, §3 `[hull]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    /// Length between perpendiculars L_pp \[m\].
    pub l_pp: f64,
    /// Moulded breadth B \[m\].
    pub beam: f64,
    /// Correlation allowance C_A [-].
    pub c_a: f64,
    /// Froude number at which the residual coefficient is given, Fn_ref [-].
    pub fn_ref: f64,
    /// Wind drag coefficient C_DA [-].
    pub c_da: f64,
    /// Surge added-mass fraction m_add [-] (P8).
    pub m_add: f64,
}

/// Draft-dependent data of one loading condition (MODEL.md §3, `_laden` / `_ballast` keys), with
/// its resistance method (MODEL.md §1.4).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadingCondition {
    /// Name used by the CLI and the profiles (e.g. `laden`).
    pub name: String,
    /// Resistance method and its data (§1.4.1 regression, §1.4.4 Holtrop–Mennen, §1.4.5 table).
    pub method: Method,
    /// Even-keel draft T \[m\] (Holtrop–Mennen: the mean of T_F and T_A).
    pub draft: f64,
    /// Block coefficient C_b [-] (on L_pp; Holtrop–Mennen: ∇/(L_WL B T)).
    pub c_b: f64,
    /// Form factor k [-] (the viscous resistance is (1 + k) C_F; Holtrop–Mennen: k₁; 0 for a
    /// table).
    pub form_k: f64,
    /// Residual (wave) resistance coefficient at Fn_ref, C_W,ref [-] (regression method only; 0
    /// for the others).
    pub c_w_ref: f64,
    /// Transverse projected area above water A_T \[m²\].
    pub a_t: f64,
    /// Taylor wake fraction w [-].
    pub wake: f64,
    /// Thrust deduction fraction t_p [-].
    pub thrust_deduction: f64,
    /// Relative rotative efficiency η_R of the propeller behind this condition's hull [-]: the
    /// study's `relative_rotative_efficiency`, HM82 (25) for Holtrop–Mennen if none is given, else
    /// the propeller's.
    pub eta_r: f64,
    /// Resistance regression coefficients [k1, k2, k3] of (P19), fitted at validation for the
    /// regression method; zeros for Holtrop–Mennen and tables, whose resistance the plant
    /// evaluates directly (MODEL.md §7.1).
    pub k: [f64; 3],
    /// Sea margin m_sea [-] (`sea_margin`, default 0): R_t = (1 + m_sea) R_calm (MODEL.md §7.1);
    /// a profile bin's `resistance_margin` replaces it for that bin.
    pub sea_margin: f64,
}

/// Air-layer drag reduction data (MODEL.md §1.4.3).
#[derive(Debug, Clone, PartialEq)]
pub struct AlsDrag {
    /// Bottom area covered by the air layer A_cov \[m²\].
    pub a_cov: f64,
    /// Maximum local friction reduction DR_max [-].
    pub dr_max: f64,
    /// Air-layer saturation thickness t_0 \[m\].
    pub t_0: f64,
}

/// Fixed-pitch Wageningen B-series propeller and shaft line (MODEL.md §1.2, §1.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Propeller {
    /// Diameter D_p \[m\].
    pub diameter: f64,
    /// Number of blades Z [-].
    pub blades: f64,
    /// Expanded area ratio A_E/A_0 [-].
    pub ear: f64,
    /// Pitch ratio P/D [-].
    pub pitch_ratio: f64,
    /// Relative rotative efficiency η_R [-].
    pub eta_r: f64,
    /// Shaft-line efficiency η_s [-].
    pub eta_s: f64,
    /// Total rotating inertia I_e [kg m²].
    pub inertia: f64,
}

/// `[environment] ambient_pressure_pa`.
pub const AMBIENT_PRESSURE_PA: KeySpec = KeySpec::new(
    "ambient_pressure_pa",
    80000.0,
    110000.0,
    "Pa",
    "absolute ambient pressure",
    Scale::Same,
);
/// `[environment] ambient_temperature_k`.
pub const AMBIENT_TEMPERATURE_K: KeySpec = KeySpec::new(
    "ambient_temperature_k",
    250.0,
    330.0,
    "K",
    "ambient air temperature",
    Scale::Same,
);
/// `[environment] sea_water_temperature_k`.
pub const SEA_WATER_TEMPERATURE_K: KeySpec = KeySpec::new(
    "sea_water_temperature_k",
    270.0,
    310.0,
    "K",
    "sea-water temperature",
    Scale::Same,
);
/// `[environment] gravity_m_per_s2`.
pub const GRAVITY_M_PER_S2: KeySpec = KeySpec::new(
    "gravity_m_per_s2",
    9.7,
    9.9,
    "m/s2",
    "gravitational acceleration",
    Scale::Same,
);
/// `[environment] sea_water_density_kg_per_m3`.
pub const SEA_WATER_DENSITY_KG_PER_M3: KeySpec = KeySpec::new(
    "sea_water_density_kg_per_m3",
    990.0,
    1050.0,
    "kg/m3",
    "sea-water density",
    Scale::Same,
);
/// `[environment] sea_water_viscosity_m2_per_s`.
pub const SEA_WATER_VISCOSITY_M2_PER_S: KeySpec = KeySpec::new(
    "sea_water_viscosity_m2_per_s",
    5.0e-7,
    2.0e-6,
    "m2/s",
    "sea-water kinematic viscosity",
    Scale::Same,
);
/// `[environment] air_density_kg_per_m3`.
pub const AIR_DENSITY_KG_PER_M3: KeySpec = KeySpec::new(
    "air_density_kg_per_m3",
    1.0,
    1.5,
    "kg/m3",
    "ambient air density",
    Scale::Same,
);

impl Ranged for Environment {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &AMBIENT_PRESSURE_PA,
            get: |x| x.p_a,
            set: |x, v| x.p_a = v,
        },
        Field {
            spec: &AMBIENT_TEMPERATURE_K,
            get: |x| x.t_a,
            set: |x, v| x.t_a = v,
        },
        Field {
            spec: &SEA_WATER_TEMPERATURE_K,
            get: |x| x.t_w,
            set: |x, v| x.t_w = v,
        },
        Field {
            spec: &GRAVITY_M_PER_S2,
            get: |x| x.g,
            set: |x, v| x.g = v,
        },
        Field {
            spec: &SEA_WATER_DENSITY_KG_PER_M3,
            get: |x| x.rho_w,
            set: |x, v| x.rho_w = v,
        },
        Field {
            spec: &SEA_WATER_VISCOSITY_M2_PER_S,
            get: |x| x.nu_w,
            set: |x, v| x.nu_w = v,
        },
        Field {
            spec: &AIR_DENSITY_KG_PER_M3,
            get: |x| x.rho_air_amb,
            set: |x, v| x.rho_air_amb = v,
        },
    ];

    fn table(&self) -> String {
        "environment".to_string()
    }
}

/// `[hull] length_pp_m`.
pub const LENGTH_PP_M: KeySpec = KeySpec::new(
    "length_pp_m",
    50.0,
    450.0,
    "m",
    "length between perpendiculars",
    Scale::Same,
);
/// `[hull] beam_m`.
pub const BEAM_M: KeySpec = KeySpec::new("beam_m", 5.0, 80.0, "m", "moulded breadth", Scale::Same);
/// `[hull] correlation_allowance`.
pub const CORRELATION_ALLOWANCE: KeySpec = KeySpec::new(
    "correlation_allowance",
    -MAX_CORRELATION_ALLOWANCE,
    MAX_CORRELATION_ALLOWANCE,
    "",
    "correlation allowance C_A",
    Scale::Same,
);
/// `[hull] froude_ref`.
pub const FROUDE_REF: KeySpec = KeySpec::new(
    "froude_ref",
    0.05,
    0.5,
    "",
    "Froude number of the wave coefficient",
    Scale::Same,
);
/// `[hull] wind_drag_coefficient`.
pub const WIND_DRAG_COEFFICIENT: KeySpec = KeySpec::new(
    "wind_drag_coefficient",
    0.0,
    2.0,
    "",
    "wind drag coefficient C_DA",
    Scale::Same,
);
/// `[hull] added_mass_fraction`.
pub const ADDED_MASS_FRACTION: KeySpec = KeySpec::new(
    "added_mass_fraction",
    0.0,
    0.5,
    "",
    "surge added-mass fraction",
    Scale::Same,
);

impl Ranged for Hull {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &LENGTH_PP_M,
            get: |x| x.l_pp,
            set: |x, v| x.l_pp = v,
        },
        Field {
            spec: &BEAM_M,
            get: |x| x.beam,
            set: |x, v| x.beam = v,
        },
        Field {
            spec: &CORRELATION_ALLOWANCE,
            get: |x| x.c_a,
            set: |x, v| x.c_a = v,
        },
        Field {
            spec: &FROUDE_REF,
            get: |x| x.fn_ref,
            set: |x, v| x.fn_ref = v,
        },
        Field {
            spec: &WIND_DRAG_COEFFICIENT,
            get: |x| x.c_da,
            set: |x, v| x.c_da = v,
        },
        Field {
            spec: &ADDED_MASS_FRACTION,
            get: |x| x.m_add,
            set: |x, v| x.m_add = v,
        },
    ];

    fn table(&self) -> String {
        "hull".to_string()
    }
}

/// `[condition.<name>] transverse_area_m2`.
pub const TRANSVERSE_AREA_M2: KeySpec = KeySpec::new(
    "transverse_area_m2",
    1.0,
    10000.0,
    "m2",
    "transverse area above water",
    Scale::Same,
);
/// `[condition.<name>] sea_margin` (optional, default 0) and a profile bin's
/// `resistance_margin`: the fraction added to the calm-water resistance for weather and fouling
/// (MODEL.md §7.1). The 15–30 % of service margins, up to doubling in the heaviest weather a
/// steady estimate stands for.
pub const SEA_MARGIN: KeySpec = KeySpec::new(
    "sea_margin",
    0.0,
    1.0,
    "",
    "sea margin: fraction added to the calm-water resistance",
    Scale::Same,
);
/// `[condition.<name>] form_factor`.
pub const FORM_FACTOR: KeySpec = KeySpec::new(
    "form_factor",
    0.0,
    0.6,
    "",
    "form factor k of 1 + k",
    Scale::Same,
);
/// `[condition.<name>] wave_coefficient_ref`.
pub const WAVE_COEFFICIENT_REF: KeySpec = KeySpec::new(
    "wave_coefficient_ref",
    0.0,
    0.005,
    "",
    "residual resistance coefficient at froude_ref",
    Scale::Same,
);
/// `[condition.<name>] wake_fraction`.
pub const WAKE_FRACTION: KeySpec = KeySpec::new(
    "wake_fraction",
    0.0,
    0.6,
    "",
    "Taylor wake fraction w",
    Scale::Same,
);
/// `[condition.<name>] thrust_deduction`.
pub const THRUST_DEDUCTION: KeySpec = KeySpec::new(
    "thrust_deduction",
    0.0,
    0.5,
    "",
    "thrust deduction fraction t_p",
    Scale::Same,
);
/// `[condition.<name>] relative_rotative_efficiency`.
pub const CONDITION_RELATIVE_ROTATIVE_EFFICIENCY: KeySpec = KeySpec::new(
    "relative_rotative_efficiency",
    RELATIVE_ROTATIVE_EFFICIENCY.0,
    RELATIVE_ROTATIVE_EFFICIENCY.1,
    "",
    "relative rotative efficiency eta_R behind this hull",
    Scale::Same,
);

impl Ranged for LoadingCondition {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &TRANSVERSE_AREA_M2,
            get: |x| x.a_t,
            set: |x, v| x.a_t = v,
        },
        Field {
            spec: &WAKE_FRACTION,
            get: |x| x.wake,
            set: |x, v| x.wake = v,
        },
        Field {
            spec: &THRUST_DEDUCTION,
            get: |x| x.thrust_deduction,
            set: |x, v| x.thrust_deduction = v,
        },
        Field {
            spec: &CONDITION_RELATIVE_ROTATIVE_EFFICIENCY,
            get: |x| x.eta_r,
            set: |x, v| x.eta_r = v,
        },
        Field {
            spec: &SEA_MARGIN,
            get: |x| x.sea_margin,
            set: |x, v| x.sea_margin = v,
        },
    ];

    fn table(&self) -> String {
        format!("condition.{}", self.name)
    }

    /// The regression keys of the regression method (§1.4.1) and the block coefficient of
    /// the regression and table methods; Holtrop–Mennen derives them from particulars checked
    /// against that method's own ranges (§1.4.4). The draft depends on L_pp:
    /// [`LoadingCondition::validate_draft`].
    fn dependent(&self) -> Result<(), ParamError> {
        let table = self.table();
        if matches!(self.method, Method::HoltropMennen { .. }) {
            return Ok(());
        }
        BLOCK_COEFFICIENT.check(&table, self.c_b)?;
        if matches!(self.method, Method::Regression) {
            FORM_FACTOR.check_si(format!("{table}.form_factor"), self.form_k)?;
            WAVE_COEFFICIENT_REF.check_si(format!("{table}.wave_coefficient_ref"), self.c_w_ref)?;
        }
        Ok(())
    }
}

impl LoadingCondition {
    /// The even-keel draft against the hull's length ([`draft_rule`]).
    pub fn validate_draft(&self, hull: &Hull) -> Result<(), ParamError> {
        draft_rule(hull.l_pp).check(&self.table(), self.draft)
    }
}

/// `[als_drag] max_drag_reduction`.
pub const MAX_DRAG_REDUCTION: KeySpec = KeySpec::new(
    "max_drag_reduction",
    0.0,
    1.0,
    "",
    "maximum local friction reduction",
    Scale::Same,
);
/// `[als_drag] saturation_thickness_m`.
pub const SATURATION_THICKNESS_M: KeySpec = KeySpec::new(
    "saturation_thickness_m",
    0.0001,
    0.05,
    "m",
    "air-layer saturation thickness",
    Scale::Same,
);

impl Ranged for AlsDrag {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &MAX_DRAG_REDUCTION,
            get: |x| x.dr_max,
            set: |x, v| x.dr_max = v,
        },
        Field {
            spec: &SATURATION_THICKNESS_M,
            get: |x| x.t_0,
            set: |x, v| x.t_0 = v,
        },
    ];

    fn table(&self) -> String {
        "als_drag".to_string()
    }
}

impl AlsDrag {
    /// The air-covered area against the hull: at least [`MIN_COVERED_AREA_M2`], at most L_pp B.
    /// The study also holds it below every condition's wetted surface, a bound that needs the
    /// hull model (`crate::study::ranges::covered_area`).
    pub fn validate_area(&self, hull: &Hull) -> Result<(), ParamError> {
        Rule::closed(
            "covered_area_m2",
            MIN_COVERED_AREA_M2,
            hull.l_pp * hull.beam,
            "m2",
            "air-covered bottom; at least 1 m2, at most L_pp B",
        )
        .check("als_drag", self.a_cov)
    }
}

/// `[propeller] diameter_m`.
pub const DIAMETER_M: KeySpec = KeySpec::new(
    "diameter_m",
    1.0,
    12.0,
    "m",
    "propeller diameter",
    Scale::Same,
);
/// `[propeller] expanded_area_ratio`.
pub const EXPANDED_AREA_RATIO: KeySpec = KeySpec::new(
    "expanded_area_ratio",
    EAR_RANGE.0,
    EAR_RANGE.1,
    "",
    "expanded area ratio A_E/A_0, Wageningen B-series range",
    Scale::Same,
);
/// `[propeller] pitch_ratio`.
pub const PITCH_RATIO: KeySpec = KeySpec::new(
    "pitch_ratio",
    PD_RANGE.0,
    PD_RANGE.1,
    "",
    "pitch ratio P/D, Wageningen B-series range",
    Scale::Same,
);
/// `[propeller] shaft_efficiency`.
pub const SHAFT_EFFICIENCY: KeySpec = KeySpec::new(
    "shaft_efficiency",
    0.9,
    1.0,
    "",
    "shaft-line efficiency",
    Scale::Same,
);
/// `[propeller] rotating_inertia_kg_m2`.
pub const ROTATING_INERTIA_KG_M2: KeySpec = KeySpec::new(
    "rotating_inertia_kg_m2",
    1000.0,
    10000000.0,
    "kg m2",
    "rotating inertia of engine, shaft and propeller",
    Scale::Same,
);
/// `[propeller] relative_rotative_efficiency`.
pub const PROPELLER_RELATIVE_ROTATIVE_EFFICIENCY: KeySpec = KeySpec::new(
    "relative_rotative_efficiency",
    RELATIVE_ROTATIVE_EFFICIENCY.0,
    RELATIVE_ROTATIVE_EFFICIENCY.1,
    "",
    "relative rotative efficiency eta_R; may exceed 1 behind a single-screw hull",
    Scale::Same,
);

impl Ranged for Propeller {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &DIAMETER_M,
            get: |x| x.diameter,
            set: |x, v| x.diameter = v,
        },
        Field {
            spec: &EXPANDED_AREA_RATIO,
            get: |x| x.ear,
            set: |x, v| x.ear = v,
        },
        Field {
            spec: &PITCH_RATIO,
            get: |x| x.pitch_ratio,
            set: |x, v| x.pitch_ratio = v,
        },
        Field {
            spec: &PROPELLER_RELATIVE_ROTATIVE_EFFICIENCY,
            get: |x| x.eta_r,
            set: |x, v| x.eta_r = v,
        },
        Field {
            spec: &SHAFT_EFFICIENCY,
            get: |x| x.eta_s,
            set: |x, v| x.eta_s = v,
        },
        Field {
            spec: &ROTATING_INERTIA_KG_M2,
            get: |x| x.inertia,
            set: |x, v| x.inertia = v,
        },
    ];

    fn table(&self) -> String {
        "propeller".to_string()
    }

    /// The number of blades: a whole number in the B-series range [`Z_RANGE`].
    fn dependent(&self) -> Result<(), ParamError> {
        BLADE_COUNT.check("propeller", self.blades)
    }
}
