//! Emissions and regulation of the ship over its operating profile: annual CO₂, the IMO
//! operational carbon intensity indicator (CII) and its A–E rating, and the EU ETS cost.
//!
//! * Attained CII (MEPC.352(78), CII guidelines G1, §4 and §5): CII = M_CO₂ / (Capacity · D)
//!   in g CO₂ per t·nm, with the annual CO₂ mass M_CO₂ = Σ FC_j C_F,j and the distance sailed D;
//!   the capacity of bulk carriers, tankers, container ships and general cargo ships is the
//!   deadweight DWT.
//! * Reference line (MEPC.353(78), G2, Table 1): CII_ref = a · Capacity^−c.
//! * Required CII (MEPC.338(76), G3, Table 1 as amended by MEPC.400(83)): CII_req = (1 − Z/100) · CII_ref with
//!   the reduction factor Z of the year relative to 2019.
//! * Rating (MEPC.354(78), G4, Table 1): boundaries exp(d_i) · CII_req, i = 1…4; A below the
//!   first, E at or above the fourth.
//!
//! Over a profile, the fuel is that of the profile evaluation (main engine + the gensets that
//! drive the assist) and the distance Σ h_k V_k over the same bins (bins outside the engine
//! envelope are in neither). Fuel burnt in port or by auxiliary engines and boilers at sea is not
//! modelled, so the attained CII is that of the propulsion plant alone.

use serde::Serialize;

use crate::cii::{attained_cii, boundaries, rating, reduction_factor_percent, Rating};
use crate::evaluate::aggregate::Totals;
use crate::evaluate::Evaluation;
use crate::study::{Economics, Fuel, Regulation};

/// The required CII of `reg`'s ship and year: (1 − Z/100) · CII_ref [g CO₂/(t·nm)]
/// (MEPC.338(76) Table 1, MEPC.353(78) Table 1).
pub fn required_cii(reg: &Regulation) -> f64 {
    let z = reduction_factor_percent(reg.cii_year).unwrap_or(0.0);
    (1.0 - z / 100.0) * reg.ship_type.reference_cii(reg.deadweight_t)
}

/// The distance sailed per year Σ h_k V_k \[nm\] over the bins that are in the fuel totals (the
/// bins inside the engine envelope).
pub fn distance_nm(eval: &Evaluation) -> f64 {
    eval.bins
        .iter()
        .filter(|b| b.engine_fuel().is_some())
        .map(|b| b.hours * b.speed_kn)
        .sum()
}

/// Emissions and regulation of one design over a profile, per year.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Emissions {
    /// CO₂ without the ALS (main engine) [t/yr].
    pub co2_baseline_t_per_yr: f64,
    /// CO₂ with the ALS as operated (main engine + assist gensets) [t/yr].
    pub co2_als_t_per_yr: f64,
    /// CO₂ saved [t/yr].
    pub co2_saved_t_per_yr: f64,
    /// Distance sailed Σ h V [nm/yr].
    pub distance_nm_per_yr: f64,
    /// Reference CII [g CO₂/(t·nm)].
    #[serde(rename = "cii_reference_g_per_t_nm")]
    pub cii_reference: f64,
    /// Reduction factor Z of the year [%].
    pub cii_reduction_factor_percent: f64,
    /// Required CII [g CO₂/(t·nm)].
    #[serde(rename = "cii_required_g_per_t_nm")]
    pub cii_required: f64,
    /// Rating boundaries exp(d1)…exp(d4) · CII_req [g CO₂/(t·nm)].
    #[serde(rename = "cii_boundaries_g_per_t_nm")]
    pub cii_boundaries: [f64; 4],
    /// Attained CII without the ALS [g CO₂/(t·nm)].
    #[serde(rename = "cii_attained_baseline_g_per_t_nm")]
    pub cii_attained_baseline: f64,
    /// Attained CII with the ALS [g CO₂/(t·nm)].
    #[serde(rename = "cii_attained_als_g_per_t_nm")]
    pub cii_attained_als: f64,
    /// Rating without the ALS.
    pub cii_rating_baseline: Rating,
    /// Rating with the ALS.
    pub cii_rating_als: Rating,
    /// Year of the rating.
    pub cii_year: u16,
    /// EU ETS allowances saved: CO₂ saved × ETS share × carbon price [USD/yr].
    pub ets_cost_saved_usd_per_yr: f64,
}

impl Emissions {
    /// The emissions of a design whose profile totals are `t` over `eval`, for `reg`'s ship,
    /// year and carbon price and `fuel`'s carbon factor (module doc for the equations).
    pub fn of(reg: &Regulation, fuel: &Fuel, t: &Totals, eval: &Evaluation) -> Emissions {
        let co2_base = t.fuel_base_t * fuel.carbon_factor;
        let co2_als = t.fuel_als_t * fuel.carbon_factor;
        let distance = distance_nm(eval);
        let required = required_cii(reg);
        let base = attained_cii(co2_base, reg.deadweight_t, distance);
        let als = attained_cii(co2_als, reg.deadweight_t, distance);
        let saved = co2_base - co2_als;
        Emissions {
            co2_baseline_t_per_yr: co2_base,
            co2_als_t_per_yr: co2_als,
            co2_saved_t_per_yr: saved,
            distance_nm_per_yr: distance,
            cii_reference: reg.ship_type.reference_cii(reg.deadweight_t),
            cii_reduction_factor_percent: reduction_factor_percent(reg.cii_year).unwrap_or(0.0),
            cii_required: required,
            cii_boundaries: boundaries(reg.ship_type, required),
            cii_attained_baseline: base,
            cii_attained_als: als,
            cii_rating_baseline: rating(reg.ship_type, base, required),
            cii_rating_als: rating(reg.ship_type, als, required),
            cii_year: reg.cii_year,
            ets_cost_saved_usd_per_yr: saved * reg.ets_share * reg.carbon_price_per_t_co2,
        }
    }
}

/// The net present value \[USD\] with fuel and EU ETS savings:
/// NPV = −C + (p_F ΔF + p_C s ΔCO₂) a, with the annuity factor a of `econ`
/// ([`Economics::npv`] plus the allowances saved).
pub fn npv_with_carbon(
    econ: &Economics,
    reg: &Regulation,
    capital: f64,
    fuel_saved_t: f64,
    co2_saved_t: f64,
) -> f64 {
    econ.npv(capital, fuel_saved_t)
        + reg.carbon_price_per_t_co2 * reg.ets_share * co2_saved_t * econ.annuity_factor()
}

/// The break-even carbon price [USD/t CO₂]: the p_C at which NPV = 0 in [`npv_with_carbon`],
/// p_C* = (C/a − p_F ΔF) / (s ΔCO₂); 0 when the fuel saving alone pays, `None` when no CO₂ under
/// the ETS is saved (s ΔCO₂ ≤ 0).
pub fn break_even_carbon_price(
    econ: &Economics,
    reg: &Regulation,
    capital: f64,
    fuel_saved_t: f64,
    co2_saved_t: f64,
) -> Option<f64> {
    let covered = reg.ets_share * co2_saved_t;
    if covered <= 0.0 {
        return None;
    }
    let per_year = capital / econ.annuity_factor() - econ.fuel_price_per_t * fuel_saved_t;
    Some((per_year / covered).max(0.0))
}
