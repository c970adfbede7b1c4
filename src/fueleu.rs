//! FuelEU Maritime (Regulation (EU) 2023/1805): the GHG-intensity limits of Article 4(2), the
//! well-to-wake intensity of a fossil fuel from the default factors of Annex II by the formula
//! of Annex I, and the compliance balance and remedial penalty of Annex IV. Pure data and
//! formulas: the ship's energy per year with and without the ALS is in `crate::regulation`.
//!
//! * Intensity of one fossil fuel without slip, wind reward or electricity (Annex I, (1) and
//!   (2), f_wind = 1, RWD = 1): GHGIE = CO₂eq,WtT + (C_f,CO₂ + C_f,CH₄ GWP_CH₄ + C_f,N₂O GWP_N₂O)
//!   / LCV [g CO₂e/MJ], with GWP100 of CH₄ 25 and of N₂O 298 (Annex I).
//! * Compliance balance (Annex IV, Part A): CB = (GHGIE_target − GHGIE_actual) · E [g CO₂e],
//!   E = Σ M_i LCV_i the energy in scope \[MJ\].
//! * Penalty (Annex IV, Part B): |CB| / (GHGIE_actual · 41,000 MJ/t) · 2,400 EUR for a deficit
//!   (CB < 0), 0 for a surplus. The 10 % increase per consecutive year of deficit
//!   (Article 23(2)), banking, borrowing and pooling are not modelled.

/// The reference GHG intensity of 2020 [g CO₂e/MJ] (Article 4(2)).
pub const REFERENCE_INTENSITY: f64 = 91.16;
/// Energy of one tonne of VLSFO-equivalent energy in the penalty [MJ/t] (Annex IV, Part B).
pub const VLSFO_MJ_PER_T: f64 = 41_000.0;
/// Penalty per tonne of VLSFO-equivalent energy in deficit [EUR/t] (Annex IV, Part B).
pub const PENALTY_EUR_PER_T_VLSFO: f64 = 2_400.0;
/// GWP100 of methane (Annex I).
const GWP_CH4: f64 = 25.0;
/// GWP100 of nitrous oxide (Annex I).
const GWP_N2O: f64 = 298.0;

/// The reduction of the GHG intensity against [`REFERENCE_INTENSITY`] [%] from each first
/// year (Article 4(2)): 2 % from 2025, 6 % from 2030, 14.5 % from 2035, 31 % from 2040, 62 %
/// from 2045, 80 % from 2050.
pub const TARGETS: [(u16, f64); 6] = [
    (2025, 2.0),
    (2030, 6.0),
    (2035, 14.5),
    (2040, 31.0),
    (2045, 62.0),
    (2050, 80.0),
];

/// The target intensity of `year` [g CO₂e/MJ] (Article 4(2)); `None` before 2025.
pub fn target_intensity(year: u16) -> Option<f64> {
    TARGETS
        .iter()
        .rev()
        .find(|(from, _)| year >= *from)
        .map(|(_, cut)| REFERENCE_INTENSITY * (1.0 - cut / 100.0))
}

/// The fossil fuels of Annex II with their default factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fuel {
    /// Heavy fuel oil, ISO 8217 grades RME to RMK.
    Hfo,
    /// Light fuel oil, ISO 8217 grades RMA to RMD.
    Lfo,
    /// Marine diesel or gas oil, ISO 8217 grades DMX to DMB.
    MdoMgo,
}

/// The default factors of one fuel (Annex II).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    /// Lower calorific value [MJ/g].
    pub lcv_mj_per_g: f64,
    /// Well-to-tank factor CO₂eq,WtT [g CO₂e/MJ].
    pub wtt_g_per_mj: f64,
    /// Tank-to-wake CO₂ factor C_f,CO₂ [g/g fuel].
    pub cf_co2: f64,
    /// Tank-to-wake CH₄ factor C_f,CH₄ [g/g fuel].
    pub cf_ch4: f64,
    /// Tank-to-wake N₂O factor C_f,N₂O [g/g fuel].
    pub cf_n2o: f64,
}

impl Fuel {
    /// Every fuel, in study-file order.
    pub const ALL: [Fuel; 3] = [Fuel::Hfo, Fuel::Lfo, Fuel::MdoMgo];

    /// The name in study files (`[regulation] fueleu_fuel`).
    pub fn name(self) -> &'static str {
        match self {
            Fuel::Hfo => "hfo",
            Fuel::Lfo => "lfo",
            Fuel::MdoMgo => "mdo_mgo",
        }
    }

    /// The Annex II fuel of a study's `[fuel] name` when it names one (case-insensitive: HFO;
    /// LFO; MDO, MGO, MDO/MGO, DMA, DMB), else `None`.
    pub fn from_fuel_name(name: &str) -> Option<Fuel> {
        match name.trim().to_ascii_uppercase().as_str() {
            "HFO" => Some(Fuel::Hfo),
            "LFO" => Some(Fuel::Lfo),
            "MDO" | "MGO" | "MDO/MGO" | "DMA" | "DMB" => Some(Fuel::MdoMgo),
            _ => None,
        }
    }

    /// The default factors of Annex II: HFO LCV 0.0405 MJ/g, WtT 13.5 g CO₂e/MJ, C_f,CO₂ 3.114;
    /// LFO 0.0410, 13.2, 3.151; MDO/MGO 0.0427, 14.4, 3.206; C_f,CH₄ 0.00005 and C_f,N₂O 0.00018
    /// g/g for all three.
    pub fn factors(self) -> Factors {
        let (lcv, wtt, co2) = match self {
            Fuel::Hfo => (0.0405, 13.5, 3.114),
            Fuel::Lfo => (0.0410, 13.2, 3.151),
            Fuel::MdoMgo => (0.0427, 14.4, 3.206),
        };
        Factors {
            lcv_mj_per_g: lcv,
            wtt_g_per_mj: wtt,
            cf_co2: co2,
            cf_ch4: 0.00005,
            cf_n2o: 0.00018,
        }
    }

    /// The well-to-wake GHG intensity [g CO₂e/MJ] (module doc, Annex I).
    pub fn intensity(self) -> f64 {
        let f = self.factors();
        f.wtt_g_per_mj + (f.cf_co2 + f.cf_ch4 * GWP_CH4 + f.cf_n2o * GWP_N2O) / f.lcv_mj_per_g
    }
}

/// The compliance balance CB = (target − actual) · E [g CO₂e] of `energy_mj` in scope
/// (Annex IV, Part A).
pub fn compliance_balance(target: f64, actual: f64, energy_mj: f64) -> f64 {
    (target - actual) * energy_mj
}

/// The remedial penalty \[EUR\] of a compliance balance `cb` [g CO₂e] at the intensity `actual`
/// [g CO₂e/MJ] (Annex IV, Part B): |CB| / (actual · 41,000) · 2,400 for a deficit, else 0.
pub fn penalty_eur(cb: f64, actual: f64) -> f64 {
    if cb < 0.0 {
        -cb / (actual * VLSFO_MJ_PER_T) * PENALTY_EUR_PER_T_VLSFO
    } else {
        0.0
    }
}
