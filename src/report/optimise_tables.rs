//! The optimisation report's tables (CSV + Parquet), each declared once as a `Serialize` row
//! ([`super::table::serialize`]): `designs` (every evaluated design), `sensitivity` (the
//! one-at-a-time steps of the optimum) and `limit_prices` (the binding limits relaxed).

use polars::prelude::DataFrame;
use serde::Serialize;

use super::table::frame_of;
use super::table::serialize::nullable_f64;
use crate::design::VariableColumns;
use crate::optimise::explore::Sensitivity;
use crate::optimise::limit_prices::LimitPrices;
use crate::optimise::Outcome;
use crate::outdir::atomic::OutputError;
use crate::params::gains::GainColumns;

/// One row of `designs`: a design and its profile figures.
#[derive(Serialize, Default)]
struct DesignRow<'a> {
    /// Air supply (MODEL.md §7.2, §7.3).
    air_supply: &'a str,
    /// Assist law.
    assist_law: &'a str,
    /// The design variables in file units.
    #[serde(flatten)]
    variables: VariableColumns,
    /// The controller gains.
    #[serde(flatten)]
    gains: GainColumns,
    fuel_saved_t_per_yr: f64,
    net_saving_frac: f64,
    als_on_h_per_yr: f64,
    capital_usd: f64,
    npv_usd: f64,
    /// Simple payback; null where the design never pays back.
    #[serde(serialize_with = "nullable_f64")]
    payback_yr: Option<f64>,
    /// Whether the transient checks ran for the design.
    transient_checked: bool,
    /// Design status (`feasible`, `infeasible: …`).
    status: String,
}

/// The `designs` table: every design the search evaluated, in evaluation order.
pub fn designs_table(outcome: &Outcome) -> Result<DataFrame, OutputError> {
    let rows: Vec<DesignRow<'_>> = outcome
        .evaluated
        .iter()
        .map(|k| DesignRow {
            air_supply: k.design.air_supply.name(),
            assist_law: k.design.assist_law.name(),
            variables: VariableColumns::of(&k.design),
            gains: GainColumns(k.design.gains),
            fuel_saved_t_per_yr: k.fuel_saved_t,
            net_saving_frac: k.net_saving,
            als_on_h_per_yr: k.als_on_hours,
            capital_usd: k.capital_usd,
            npv_usd: k.npv_usd,
            payback_yr: k.payback_yr,
            transient_checked: k.transient.is_some(),
            status: k.status.to_string(),
        })
        .collect();
    frame_of(&rows)
}

/// One row of `sensitivity`: a parameter moved down and up, values in `unit`.
#[derive(Serialize, Default)]
struct SensitivityRow<'a> {
    parameter: &'a str,
    unit: &'a str,
    value: f64,
    low_value: f64,
    high_value: f64,
    fuel_saved_low_t_per_yr: f64,
    fuel_saved_high_t_per_yr: f64,
    npv_low_usd: f64,
    npv_high_usd: f64,
}

/// The `sensitivity` table, in the order of the exploration's parameters.
pub fn sensitivity_table(s: &[Sensitivity]) -> Result<DataFrame, OutputError> {
    let rows: Vec<SensitivityRow<'_>> = s
        .iter()
        .map(|r| SensitivityRow {
            parameter: &r.parameter,
            unit: &r.unit,
            value: r.base_value,
            low_value: r.low_value,
            high_value: r.high_value,
            fuel_saved_low_t_per_yr: r.fuel_saved_low_t,
            fuel_saved_high_t_per_yr: r.fuel_saved_high_t,
            npv_low_usd: r.npv_low_usd,
            npv_high_usd: r.npv_high_usd,
        })
        .collect();
    frame_of(&rows)
}

/// One row of `limit_prices`: a binding limit, relaxed by 10 %, and what that would gain.
#[derive(Serialize, Default)]
struct LimitPriceRow<'a> {
    limit: &'a str,
    kind: &'a str,
    #[serde(rename = "where")]
    location: &'a str,
    /// The study's limit (null for the valve pressure, which has no study value).
    #[serde(serialize_with = "nullable_f64")]
    value: Option<f64>,
    unit: &'a str,
    #[serde(serialize_with = "nullable_f64")]
    relaxed_to: Option<f64>,
    #[serde(serialize_with = "nullable_f64")]
    net_saving_if_relaxed_frac: Option<f64>,
    #[serde(serialize_with = "nullable_f64")]
    fuel_saved_if_relaxed_t_per_yr: Option<f64>,
    fuel_gain_t_per_yr: f64,
    note: &'a str,
}

/// The `limit_prices` table, one row per binding limit.
pub fn limit_prices_table(lp: &LimitPrices) -> Result<DataFrame, OutputError> {
    let rows: Vec<LimitPriceRow<'_>> = lp
        .prices
        .iter()
        .map(|r| LimitPriceRow {
            limit: &r.limit,
            kind: &r.kind,
            location: &r.location,
            value: r.value,
            unit: &r.unit,
            relaxed_to: r.relaxed_to,
            net_saving_if_relaxed_frac: r.net_saving_if_relaxed,
            fuel_saved_if_relaxed_t_per_yr: r.fuel_saved_t_per_yr_if_relaxed,
            fuel_gain_t_per_yr: r.fuel_gain_t_per_yr,
            note: &r.note,
        })
        .collect();
    frame_of(&rows)
}
