//! The "Emissions and regulation" section of the reports: annual CO₂, the IMO CII and its
//! rating with and without the ALS, and the EU ETS cost saved ([`crate::emissions`]).

use serde::Serialize;

use crate::emissions::{break_even_carbon_price, npv_with_carbon, Emissions};
use crate::evaluate::aggregate::totals;
use crate::evaluate::Evaluation;
use crate::study::{Regulation, Study};

/// The emissions of the design evaluated in `eval`, or `None` when the study has no
/// `[regulation]`.
pub fn emissions(study: &Study, eval: &Evaluation) -> Option<(Regulation, Emissions)> {
    let reg = study.regulation.clone()?;
    let t = totals(eval, study.fuel.carbon_factor);
    let e = Emissions::of(&reg, &study.fuel, &t, eval);
    Some((reg, e))
}

/// The `emissions` object of a `summary.json` ([`emissions_json`]): every [`Emissions`] field,
/// then the ship's data and the carbon price, then the NPV with the ETS saving when a capital
/// cost is given.
#[derive(Debug, Serialize)]
pub struct EmissionsJson {
    #[serde(flatten)]
    emissions: Emissions,
    ship_type: &'static str,
    deadweight_t: f64,
    carbon_price_usd_per_t_co2: f64,
    ets_share_frac: f64,
    #[serde(flatten)]
    with_capital: Option<CarbonNpv>,
}

/// The NPV with the ETS saving and the break-even carbon price (`null` if none) of a design of
/// known capital cost.
#[derive(Debug, Serialize)]
struct CarbonNpv {
    npv_with_ets_usd: f64,
    break_even_carbon_price_usd_per_t_co2: Option<f64>,
}

/// The `emissions` object of a `summary.json`: every [`Emissions`] field, the ship's data and,
/// when a capital cost is given, the NPV with the ETS saving and the break-even carbon price;
/// `None` (`null`) without `[regulation]`.
pub fn emissions_json(
    study: &Study,
    eval: &Evaluation,
    capital_and_fuel_saved: Option<(f64, f64)>,
) -> Option<EmissionsJson> {
    let (reg, e) = emissions(study, eval)?;
    let with_capital = capital_and_fuel_saved.map(|(capital, fuel_saved)| {
        let econ = &study.economics;
        let co2 = e.co2_saved_t_per_yr;
        CarbonNpv {
            npv_with_ets_usd: npv_with_carbon(econ, &reg, capital, fuel_saved, co2),
            break_even_carbon_price_usd_per_t_co2: break_even_carbon_price(
                econ, &reg, capital, fuel_saved, co2,
            ),
        }
    });
    Some(EmissionsJson {
        emissions: e,
        ship_type: reg.ship_type.name(),
        deadweight_t: reg.deadweight_t,
        carbon_price_usd_per_t_co2: reg.carbon_price_per_t_co2,
        ets_share_frac: reg.ets_share,
        with_capital,
    })
}

/// The summary.md section "Emissions and regulation" of the optimum (empty without
/// `[regulation]`), with the NPV including the ETS saving and the break-even carbon price.
pub fn emissions_md(study: &Study, eval: &Evaluation, capital: f64, fuel_saved: f64) -> String {
    let Some((reg, e)) = emissions(study, eval) else {
        return String::new();
    };
    let econ = &study.economics;
    let co2 = e.co2_saved_t_per_yr;
    let [b1, b2, b3, b4] = e.cii_boundaries;
    let mut m = format!(
        "\n## Emissions and regulation\n\nIMO carbon intensity indicator of a {} of {:.0} t DWT \
         over the profile ({:.0} nm/yr sailed): attained CII = CO₂ / (DWT · distance) \
         (MEPC.352(78)), reference line a · DWT^−c (MEPC.353(78), Table 1), reduction factor \
         Z = {:.0} % for {} (MEPC.338(76)), rating boundaries exp(d_i) · CII_req (MEPC.354(78), \
         Table 1). Propulsion fuel only (main engine + assist gensets, carbon factor {:.3} t \
         CO₂/t); fuel burnt in port or by auxiliary engines is not modelled.\n\n\
         | | without ALS | with ALS (optimum) |\n|---|---|---|\n",
        reg.ship_type.name().replace('_', " "),
        reg.deadweight_t,
        e.distance_nm_per_yr,
        e.cii_reduction_factor_percent,
        e.cii_year,
        study.fuel.carbon_factor,
    );
    m.push_str(&format!(
        "| CO₂ [t/yr] | {:.0} | {:.0} |\n| attained CII [g CO₂/(t·nm)] | {:.3} | {:.3} |\n\
         | CII rating {} | {} | {} |\n",
        e.co2_baseline_t_per_yr,
        e.co2_als_t_per_yr,
        e.cii_attained_baseline,
        e.cii_attained_als,
        e.cii_year,
        e.cii_rating_baseline.letter(),
        e.cii_rating_als.letter(),
    ));
    m.push_str(&format!(
        "\nRequired CII {}: {:.3} g CO₂/(t·nm) (reference {:.3}); rating boundaries A|B {b1:.3}, \
         B|C {b2:.3}, C|D {b3:.3}, D|E {b4:.3}.\n",
        e.cii_year, e.cii_required, e.cii_reference,
    ));
    m.push_str(&format!(
        "\nCO₂ saved: {co2:.1} t/yr. EU ETS at {:.0} USD/t CO₂ on {:.0} % of the CO₂: {:.0} \
         USD/yr of allowances saved; NPV with this saving {:.0} USD ({:.0} USD from fuel \
         alone).\n",
        reg.carbon_price_per_t_co2,
        100.0 * reg.ets_share,
        e.ets_cost_saved_usd_per_yr,
        npv_with_carbon(econ, &reg, capital, fuel_saved, co2),
        econ.npv(capital, fuel_saved),
    ));
    let be = match break_even_carbon_price(econ, &reg, capital, fuel_saved, co2) {
        None => "no carbon price makes it pay: it saves no CO₂ under the ETS".to_string(),
        Some(p) if p <= 0.0 => "the fuel saving alone pays, at any carbon price".to_string(),
        Some(p) => format!(
            "the break-even carbon price (NPV = 0 with fuel and ETS savings, fuel at {:.0} \
             USD/t) is {p:.0} USD/t CO₂",
            econ.fuel_price_per_t
        ),
    };
    m.push_str(&format!("\nCarbon price: {be}.\n"));
    m
}
