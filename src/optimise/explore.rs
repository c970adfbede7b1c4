//! Exploration around the optimum: 2-D design maps (per assist law, each cell marked infeasible
//! with its binding limit where the ALS can run in no bin), the Pareto front of fuel saving
//! against assist rating, and the sensitivity of the optimum's saving and NPV to one-at-a-time
//! changes of the air-layer closures (DR_max, t_0, A_cov; MODEL.md §1.2), the engine and
//! turbocharger efficiencies (η_i0, η_ic, η_iT), the assist motor efficiency and genset SFOC
//! (§1.9), the profile hours and the fuel price. Steady evaluations only (transients are checked
//! for candidate optima, not for map cells; the maps say so).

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
    /// Per cell, `Some(limit)` when the policy runs the ALS in no bin because its points break
    /// limits: the limit broken in the most bins (MODEL.md §4.3 names); `None` otherwise.
    pub infeasible: Vec<Vec<Option<String>>>,
    /// Assist law of the map.
    pub law: String,
    /// The variables held fixed (index into [`VARIABLES`], value in display units).
    pub fixed: Vec<(usize, f64)>,
}

/// The limit broken in the most bins of `eval` (ties: the first met), if the policy runs the
/// ALS in no bin and some ALS point breaks a limit.
fn binding_limit(eval: &crate::evaluate::Evaluation) -> Option<String> {
    if eval.bins.iter().any(|b| b.als_on) {
        return None;
    }
    let mut counts: Vec<(String, usize)> = Vec::new();
    for b in &eval.bins {
        for v in b.violated() {
            match counts.iter_mut().find(|(n, _)| *n == v) {
                Some(c) => c.1 += 1,
                None => counts.push((v, 1)),
            }
        }
    }
    counts
        .into_iter()
        .fold(None, |best: Option<(String, usize)>, c| match best {
            Some(b) if b.1 >= c.1 => Some(b),
            _ => Some(c),
        })
        .map(|c| c.0)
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

/// Grid sweeps of every pair of free variables of `map`'s law (`points` per axis), the others
/// at `best`.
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
            let vals: Vec<(f64, Option<String>)> = cells
                .par_iter()
                .map(|&(x, y)| {
                    let d = with_value(&with_value(best, xi, x), yi, y);
                    let (k, eval) = obj.steady_kpis(&d);
                    (k.objective(goal), binding_limit(&eval))
                })
                .collect();
            let at_best = [
                best.d_pipe_m,
                best.bleed_limit,
                best.assist_rating_w,
                best.droop_gain_w_per_pa,
            ];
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
                values: vals
                    .chunks(points)
                    .map(|r| r.iter().map(|c| c.0).collect())
                    .collect(),
                infeasible: vals
                    .chunks(points)
                    .map(|r| r.iter().map(|c| c.1.clone()).collect())
                    .collect(),
                law: map.law.name().to_string(),
                fixed: map
                    .free
                    .iter()
                    .filter(|&&v| v != xi && v != yi)
                    .map(|&v| (v, at_best[v] * DISPLAY_SCALE[v]))
                    .collect(),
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
    /// Parameter varied, with its symbol.
    pub parameter: String,
    /// The parameter's study value, in `unit`.
    pub base_value: f64,
    /// Unit of `base_value`.
    pub unit: String,
    /// Relative change applied down and up [-] (0.2 for ±20 %).
    pub step: f64,
    /// Whether the parameter can move the fuel saved (the fuel price moves only the NPV).
    pub moves_fuel: bool,
    /// Fuel saved at the low value [t/yr].
    pub fuel_saved_low_t: f64,
    /// Fuel saved at the high value [t/yr].
    pub fuel_saved_high_t: f64,
    /// NPV at the low value [USD].
    pub npv_low_usd: f64,
    /// NPV at the high value [USD].
    pub npv_high_usd: f64,
}

/// A parameter of the sensitivity study: name, unit, display scale of its study value, relative
/// step, and how to scale it in a study and profile.
struct Knob {
    /// Name with symbol.
    name: &'static str,
    /// Unit of the displayed value.
    unit: &'static str,
    /// Display value of the study's parameter.
    value: fn(&Study, &Profile) -> f64,
    /// Relative step: ±20 %, efficiencies ±5 % (they stay below 1).
    step: f64,
    /// Multiplies the parameter by `f`.
    apply: fn(&mut Study, &mut Profile, f64),
}

/// Total hours of the profile [h/yr].
fn profile_hours(p: &Profile) -> f64 {
    p.conditions
        .iter()
        .flat_map(|c| c.bins.iter())
        .map(|b| b.hours)
        .sum()
}

/// The sensitivity parameters (MODEL.md §1.2 air layer, §1.4–1.6 engine and turbocharger, §1.9
/// assist, §4.4 profile, §5 economics).
const KNOBS: [Knob; 10] = [
    Knob {
        name: "max. friction reduction DR_max",
        unit: "-",
        value: |s, _| s.plant.als_drag.dr_max,
        step: 0.2,
        apply: |s, _, f| s.plant.als_drag.dr_max *= f,
    },
    Knob {
        name: "air-layer saturation thickness t_0",
        unit: "mm",
        value: |s, _| 1e3 * s.plant.als_drag.t_0,
        step: 0.2,
        apply: |s, _, f| s.plant.als_drag.t_0 *= f,
    },
    Knob {
        name: "air-covered area A_cov",
        unit: "m²",
        value: |s, _| s.plant.als_drag.a_cov,
        step: 0.2,
        apply: |s, _, f| s.plant.als_drag.a_cov *= f,
    },
    Knob {
        name: "indicated efficiency η_i0",
        unit: "-",
        value: |s, _| s.plant.engine.eta_i0,
        step: 0.05,
        apply: |s, _, f| s.plant.engine.eta_i0 *= f,
    },
    Knob {
        name: "compressor efficiency η_ic",
        unit: "-",
        value: |s, _| s.plant.engine.eta_ic,
        step: 0.05,
        apply: |s, _, f| s.plant.engine.eta_ic *= f,
    },
    Knob {
        name: "turbine efficiency η_iT",
        unit: "-",
        value: |s, _| s.plant.engine.eta_it,
        step: 0.05,
        apply: |s, _, f| s.plant.engine.eta_it *= f,
    },
    Knob {
        name: "assist motor efficiency η_el",
        unit: "-",
        value: |s, _| s.plant.assist.eta_el,
        step: 0.05,
        apply: |s, _, f| s.plant.assist.eta_el *= f,
    },
    Knob {
        name: "genset SFOC_gen",
        unit: "g/kWh",
        value: |s, _| s.plant.assist.sfoc_gen * 3.6e9,
        step: 0.2,
        apply: |s, _, f| s.plant.assist.sfoc_gen *= f,
    },
    Knob {
        name: "profile hours",
        unit: "h/yr",
        value: |_, p| profile_hours(p),
        step: 0.2,
        apply: |_, p, f| {
            for c in &mut p.conditions {
                for b in &mut c.bins {
                    b.hours *= f;
                }
            }
        },
    },
    Knob {
        name: "fuel price",
        unit: "USD/t",
        value: |s, _| s.economics.fuel_price_per_t,
        step: 0.2,
        apply: |s, _, f| s.economics.fuel_price_per_t *= f,
    },
];

/// Saving and NPV of `best` with each parameter of the sensitivity study (air-layer closures,
/// engine and turbocharger efficiencies, assist motor and genset, profile hours, fuel price)
/// moved down and up by its step, one at a time, in the order of [`KNOBS`].
pub fn sensitivity(
    study: &Study,
    profile: &Profile,
    map: &DesignMap,
    best: &Design,
) -> Vec<Sensitivity> {
    let cases: Vec<(usize, f64)> = (0..KNOBS.len())
        .flat_map(|k| [(k, 1.0 - KNOBS[k].step), (k, 1.0 + KNOBS[k].step)])
        .collect();
    let results: Vec<(f64, f64)> = cases
        .par_iter()
        .map(|&(k, f)| {
            let mut s = study.clone();
            let mut prof = profile.clone();
            (KNOBS[k].apply)(&mut s, &mut prof, f);
            let k = PlantObjective::new(&s, &prof, map.clone())
                .steady_kpis(best)
                .0;
            (k.fuel_saved_t, k.npv_usd)
        })
        .collect();
    results
        .chunks(2)
        .zip(&KNOBS)
        .map(|(r, knob)| Sensitivity {
            parameter: knob.name.to_string(),
            base_value: (knob.value)(study, profile),
            unit: knob.unit.to_string(),
            step: knob.step,
            moves_fuel: knob.name != "fuel price",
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
