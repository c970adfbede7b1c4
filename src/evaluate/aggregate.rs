//! Time-weighted profile totals (MODEL.md §4.4):
//! F_base = Σ h_k 3600 G_f,base,k, F_ALS = Σ h_k 3600 (ON ? FOC_total,k : G_f,base,k),
//! profile net saving = 1 − F_ALS/F_base.

use serde::Serialize;

use super::{BinResult, Evaluation};
use crate::units::S_PER_H;

/// Annual totals of one design over a profile (or over one condition of it). Masses in tonnes.
/// Serialised (JSON) with the unit in every key (`fuel_base_t_per_yr`, `net_saving_frac`, …).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Totals {
    /// Baseline (no ALS) main-engine fuel per year \[t\].
    #[serde(rename = "fuel_base_t_per_yr")]
    pub fuel_base_t: f64,
    /// Fuel per year with the ALS as operated, main engine + gensets \[t\].
    #[serde(rename = "fuel_als_t_per_yr")]
    pub fuel_als_t: f64,
    /// Main-engine part of `fuel_als_t` \[t\].
    #[serde(rename = "engine_fuel_als_t_per_yr")]
    pub engine_fuel_als_t: f64,
    /// Genset part of `fuel_als_t` (assist power) \[t\].
    #[serde(rename = "genset_fuel_t_per_yr")]
    pub genset_fuel_t: f64,
    /// Fuel saved per year F_base − F_ALS \[t\].
    #[serde(rename = "fuel_saved_t_per_yr")]
    pub fuel_saved_t: f64,
    /// Profile net saving 1 − F_ALS/F_base [-] (0 if nothing was evaluated).
    #[serde(rename = "net_saving_frac")]
    pub net_saving: f64,
    /// CO₂ avoided per year \[t\] (fuel saved × the fuel's carbon factor).
    #[serde(rename = "co2_saved_t_per_yr")]
    pub co2_saved_t: f64,
    /// Hours per year with the ALS on \[h\].
    #[serde(rename = "als_on_h_per_yr")]
    pub als_on_hours: f64,
    /// Hours per year in the profile \[h\].
    #[serde(rename = "total_h_per_yr")]
    pub total_hours: f64,
    /// Hours of bins outside the engine envelope: the β = 0 baseline breaks MODEL.md §4.3 items
    /// 4, 5, 10 or 11 (including bins whose baseline could not be solved). Not in the fuel
    /// totals \[h\].
    #[serde(rename = "outside_envelope_h_per_yr")]
    pub outside_envelope_hours: f64,
    /// Hours of bins whose baseline could not be solved (part of `outside_envelope_hours`) \[h\].
    #[serde(rename = "unsolved_h_per_yr")]
    pub unsolved_hours: f64,
}

/// Sums the bins selected by `keep` (kg → t: ÷ 1000; h → s: × 3600).
pub fn totals_where<F: Fn(&BinResult) -> bool>(
    eval: &Evaluation,
    carbon_factor: f64,
    keep: F,
) -> Totals {
    let mut t = Totals::default();
    for b in eval.bins.iter().filter(|b| keep(b)) {
        t.total_hours += b.hours;
        if b.baseline.is_err() {
            t.unsolved_hours += b.hours;
        }
        let (Ok(base), Some(engine)) = (&b.baseline, b.engine_fuel()) else {
            t.outside_envelope_hours += b.hours;
            continue;
        };
        let seconds = b.hours * S_PER_H;
        t.fuel_base_t += seconds * base.G_f / 1e3;
        t.engine_fuel_als_t += seconds * engine / 1e3;
        t.genset_fuel_t += seconds * b.genset_fuel() / 1e3;
        if b.als_on {
            t.als_on_hours += b.hours;
        }
    }
    t.fuel_als_t = t.engine_fuel_als_t + t.genset_fuel_t;
    t.fuel_saved_t = t.fuel_base_t - t.fuel_als_t;
    t.net_saving = if t.fuel_base_t > 0.0 {
        1.0 - t.fuel_als_t / t.fuel_base_t
    } else {
        0.0
    };
    t.co2_saved_t = t.fuel_saved_t * carbon_factor;
    t
}

/// Totals over the whole profile.
pub fn totals(eval: &Evaluation, carbon_factor: f64) -> Totals {
    totals_where(eval, carbon_factor, |_| true)
}

/// Totals per profile condition, in profile order.
pub fn per_condition(eval: &Evaluation, carbon_factor: f64) -> Vec<(String, Totals)> {
    let mut names: Vec<String> = Vec::new();
    for b in &eval.bins {
        if !names.contains(&b.condition) {
            names.push(b.condition.clone());
        }
    }
    names
        .into_iter()
        .map(|n| {
            let t = totals_where(eval, carbon_factor, |b| b.condition == n);
            (n, t)
        })
        .collect()
}
