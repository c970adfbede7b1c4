//! Exploration around the optimum: 2-D design maps, the Pareto front of fuel saving against assist
//! rating, and the sensitivity of the optimum's saving to ±20 % in DR_max, t_0, the profile hours
//! and the fuel price. Steady evaluations only (transients are checked for candidate optima, not
//! for map cells; the maps say so).

use rayon::prelude::*;
use serde::Serialize;

use super::problem::{DesignKpis, DesignMap, PlantObjective, VARIABLES};
use crate::design::Design;
use crate::profile::Profile;
use crate::study::{Objective as Goal, Study};

/// Display scale of each variable (the rating is shown in kW).
pub const DISPLAY_SCALE: [f64; 4] = [1.0, 1.0, 1e-3, 1.0];

/// Axis labels with units of the variables.
pub const LABELS: [&str; 4] = [
    "pipe diameter d_p [m]",
    "bleed limit β_lim [-]",
    "assist rating W_as,max [kW]",
    "droop gain K_d [W/Pa]",
];

/// A grid sweep of two variables, the others at the optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignGrid {
    /// Variable on the horizontal axis (index into [`VARIABLES`]).
    pub x_var: usize,
    /// Variable on the vertical axis.
    pub y_var: usize,
    /// Horizontal cell centres (display units).
    pub x: Vec<f64>,
    /// Vertical cell centres (display units).
    pub y: Vec<f64>,
    /// Objective per cell, `values[iy][ix]`.
    pub values: Vec<Vec<f64>>,
}

fn with_value(d: &Design, var: usize, v: f64) -> Design {
    let mut d = *d;
    match var {
        0 => d.d_pipe_m = v,
        1 => d.bleed_limit = v,
        2 => d.assist_rating_w = v,
        _ => d.droop_gain_w_per_pa = v,
    }
    d
}

/// `v` to 4 significant digits: the cell centres of a map are labels, not data.
fn round_sig(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n.max(2) - 1) as f64)
        .collect()
}

/// Grid sweeps of every pair of free variables (`points` per axis), the others at `best`.
pub fn design_maps(
    study: &Study,
    profile: &Profile,
    map: &DesignMap,
    best: &Design,
    points: usize,
) -> Vec<DesignGrid> {
    let goal = study.optimiser.objective;
    let obj = PlantObjective::new(study, profile, map.clone());
    let mut grids = Vec::new();
    for (a, &xi) in map.free.iter().enumerate() {
        for &yi in &map.free[a + 1..] {
            let xs = linspace(map.vars[xi].min, map.vars[xi].max, points);
            let ys = linspace(map.vars[yi].min, map.vars[yi].max, points);
            let cells: Vec<(f64, f64)> = ys
                .iter()
                .flat_map(|&y| xs.iter().map(move |&x| (x, y)))
                .collect();
            let vals: Vec<f64> = cells
                .par_iter()
                .map(|&(x, y)| {
                    let d = with_value(&with_value(best, xi, x), yi, y);
                    obj.steady_kpis(&d).0.objective(goal)
                })
                .collect();
            grids.push(DesignGrid {
                x_var: xi,
                y_var: yi,
                x: xs
                    .iter()
                    .map(|v| round_sig(v * DISPLAY_SCALE[xi]))
                    .collect(),
                y: ys
                    .iter()
                    .map(|v| round_sig(v * DISPLAY_SCALE[yi]))
                    .collect(),
                values: vals.chunks(points).map(|r| r.to_vec()).collect(),
            });
        }
    }
    grids
}

/// Assist-rating sweep (`points` values over its bounds), the other variables at `best`.
pub fn rating_sweep(
    study: &Study,
    profile: &Profile,
    map: &DesignMap,
    best: &Design,
    points: usize,
) -> Vec<DesignKpis> {
    let obj = PlantObjective::new(study, profile, map.clone());
    let b = &map.vars[2];
    linspace(b.min, b.max, points)
        .par_iter()
        .map(|&w| obj.steady_kpis(&with_value(best, 2, w)).0)
        .collect()
}

/// Non-dominated designs of (fuel saved ↑, assist rating ↓) among those not failed by a
/// transient check, sorted by rating.
pub fn pareto_front(designs: &[DesignKpis]) -> Vec<DesignKpis> {
    let ok: Vec<&DesignKpis> = designs
        .iter()
        .filter(|d| d.transient.as_ref().is_none_or(|t| t.passed))
        .collect();
    let mut front: Vec<DesignKpis> = ok
        .iter()
        .filter(|d| {
            !ok.iter().any(|o| {
                o.design.assist_rating_w <= d.design.assist_rating_w
                    && o.fuel_saved_t >= d.fuel_saved_t
                    && (o.design.assist_rating_w < d.design.assist_rating_w
                        || o.fuel_saved_t > d.fuel_saved_t)
            })
        })
        .map(|d| (*d).clone())
        .collect();
    front.sort_by(|a, b| {
        a.design
            .assist_rating_w
            .total_cmp(&b.design.assist_rating_w)
    });
    front.dedup_by(|a, b| a.design.assist_rating_w == b.design.assist_rating_w);
    front
}

/// One row of the sensitivity table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Parameter varied.
    pub parameter: String,
    /// Fuel saved at −20 % [t/yr].
    pub fuel_saved_low_t: f64,
    /// Fuel saved at +20 % [t/yr].
    pub fuel_saved_high_t: f64,
    /// NPV at −20 % [USD].
    pub npv_low_usd: f64,
    /// NPV at +20 % [USD].
    pub npv_high_usd: f64,
}

/// Saving and NPV of `best` with each of DR_max, t_0, the profile hours and the fuel price at
/// −20 % and +20 % (one at a time).
pub fn sensitivity(
    study: &Study,
    profile: &Profile,
    map: &DesignMap,
    best: &Design,
) -> Vec<Sensitivity> {
    let cases: Vec<(&str, f64)> = ["DR_max", "t_0", "profile hours", "fuel price"]
        .into_iter()
        .flat_map(|p| [(p, 0.8), (p, 1.2)])
        .collect();
    let results: Vec<(f64, f64)> = cases
        .par_iter()
        .map(|&(p, f)| {
            let mut s = study.clone();
            let mut prof = profile.clone();
            match p {
                "DR_max" => s.plant.als_drag.dr_max *= f,
                "t_0" => s.plant.als_drag.t_0 *= f,
                "profile hours" => {
                    for c in &mut prof.conditions {
                        for b in &mut c.bins {
                            b.hours *= f;
                        }
                    }
                }
                _ => s.economics.fuel_price_per_t *= f,
            }
            let k = PlantObjective::new(&s, &prof, map.clone())
                .steady_kpis(best)
                .0;
            (k.fuel_saved_t, k.npv_usd)
        })
        .collect();
    results
        .chunks(2)
        .zip(cases.chunks(2))
        .map(|(r, c)| Sensitivity {
            parameter: c[0].0.to_string(),
            fuel_saved_low_t: r[0].0,
            fuel_saved_high_t: r[1].0,
            npv_low_usd: r[0].1,
            npv_high_usd: r[1].1,
        })
        .collect()
}

/// The objective's name and unit, for labels.
pub fn objective_label(goal: Goal) -> &'static str {
    match goal {
        Goal::FuelSaving => "annual fuel saved [t/yr]",
        Goal::NetPresentValue => "net present value [USD]",
    }
}

/// Name of variable `i`.
pub fn variable_name(i: usize) -> &'static str {
    VARIABLES[i]
}
