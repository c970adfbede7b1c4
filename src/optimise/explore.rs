//! Exploration around the optimum: 2-D design maps (per assist law, each cell marked infeasible
//! with its binding limit where the ALS can run in no bin), the Pareto front of fuel saving
//! against assist rating, and the sensitivity of the optimum's saving and NPV to one-at-a-time
//! changes of the air-layer closures (DR_max, t_0, A_cov; MODEL.md §1.2), the engine and
//! turbocharger efficiencies (η_i0, η_ic, η_iT), the assist motor efficiency and genset SFOC
//! (§1.9), the profile hours and the fuel price. Steady evaluations only (transients are checked
//! for candidate optima, not for map cells; the maps say so).

use rayon::prelude::*;
use serde::Serialize;

use super::problem::{DesignKpis, DesignMap, PlantObjective};
use crate::design::{Design, VARIABLES};
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::params::spec::ParamError;
use crate::plant::steady::Limit;
use crate::profile::{Profile, MAX_HOURS_PER_YEAR};
use crate::study::{ranges, Objective as Goal, Study};
use crate::units::kg_per_j_to_g_per_kwh;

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
    #[serde(serialize_with = "super::by_name")]
    pub law: AssistLaw,
    /// Air supply of the map (MODEL.md §7.2, §7.3).
    #[serde(serialize_with = "super::by_name")]
    pub supply: AirSupply,
    /// The variables held fixed (index into [`VARIABLES`], value in display units).
    pub fixed: Vec<(usize, f64)>,
    /// Whether each axis `(x, y)` is logarithmic (a variable spanning a decade or more, e.g.
    /// K_d 1–100 W/Pa): its points are spaced geometrically and drawn on a log axis.
    pub log_axes: (bool, bool),
}

/// The limit broken in the most bins of `eval` (ties: the first met), if the policy runs the
/// ALS in no bin and some ALS point breaks a limit.
fn binding_limit(eval: &crate::evaluate::Evaluation) -> Option<String> {
    if eval.bins.iter().any(|b| b.als_on) {
        return None;
    }
    let mut counts: Vec<(Limit, usize)> = Vec::new();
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
        .fold(None, |best: Option<(Limit, usize)>, c| match best {
            Some(b) if b.1 >= c.1 => Some(b),
            _ => Some(c),
        })
        .map(|c| c.0.name().to_string())
}

fn with_value(d: &Design, var: usize, v: f64) -> Design {
    let mut d = *d;
    (VARIABLES[var].set)(&mut d, v);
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

/// A map from a variable's values to its axis' scale (or back).
type Scale = fn(f64) -> f64;

/// Whether a variable bounded by `lo..hi` spans a decade or more above zero: its map axis is
/// logarithmic.
pub fn spans_decades(lo: f64, hi: f64) -> bool {
    lo > 0.0 && hi >= 10.0 * lo
}

/// The points of one map axis over `lo..hi`, resolved around `at` (the design the map is drawn
/// around, inside the bounds): `n` evenly spaced points (geometrically when `log`), the points
/// closer than 0.35 of a spacing to `at` replaced by `at` itself, and `at` ± a third of a spacing
/// added where they fall inside the bounds. So the design's own cell is its own evaluation —
/// its saving and colour, never a neighbour's — with finer cells beside it (MODEL.md §4.4
/// leaves the maps' grid open: a designer reads the neighbourhood of the optimum).
pub fn refined_axis(lo: f64, hi: f64, n: usize, at: f64, log: bool) -> Vec<f64> {
    let (fwd, back): (Scale, Scale) = if log {
        (f64::log10, |u| 10f64.powf(u))
    } else {
        (|v| v, |u| u)
    };
    let (ulo, uhi) = (fwd(lo), fwd(hi));
    let step = (uhi - ulo) / (n.max(2) - 1) as f64;
    let ua = fwd(at.clamp(lo, hi));
    let mut u: Vec<f64> = linspace(ulo, uhi, n)
        .into_iter()
        .filter(|p| (p - ua).abs() >= 0.35 * step)
        .collect();
    u.push(ua);
    for side in [-1.0, 1.0] {
        let q = ua + side * step / 3.0;
        if q >= ulo - 1e-12 * step && q <= uhi + 1e-12 * step {
            u.push(q.clamp(ulo, uhi));
        }
    }
    u.sort_by(f64::total_cmp);
    u.dedup_by(|a, b| (*a - *b).abs() < 0.2 * step);
    let mut out: Vec<f64> = u.into_iter().map(back).collect();
    // The design's own value, exactly (the round trip through log10 may move it by an ulp).
    if let Some(k) = out
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - at).abs().total_cmp(&(b.1 - at).abs()))
        .map(|(k, _)| k)
    {
        out[k] = at.clamp(lo, hi);
    }
    out
}

/// Grid sweeps of every pair of free variables of `map`'s law, the others at `best`: `points`
/// per axis over the bounds, resolved around `best` ([`refined_axis`]; logarithmic for a
/// variable spanning decades, [`spans_decades`]).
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
            let at_best = best.values();
            let axis = |v: usize| {
                let b = &map.vars[v];
                let log = spans_decades(b.min, b.max);
                (refined_axis(b.min, b.max, points, at_best[v], log), log)
            };
            let ((xs, log_x), (ys, log_y)) = (axis(xi), axis(yi));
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
            let nx = xs.len();
            grids.push(DesignGrid {
                x_var: xi,
                y_var: yi,
                x: xs
                    .iter()
                    .map(|&v| round_sig(VARIABLES[xi].display(v)))
                    .collect(),
                y: ys
                    .iter()
                    .map(|&v| round_sig(VARIABLES[yi].display(v)))
                    .collect(),
                values: vals
                    .chunks(nx)
                    .map(|r| r.iter().map(|c| c.0).collect())
                    .collect(),
                infeasible: vals
                    .chunks(nx)
                    .map(|r| r.iter().map(|c| c.1.clone()).collect())
                    .collect(),
                law: map.law,
                supply: map.supply,
                fixed: map
                    .free
                    .iter()
                    .filter(|&&v| v != xi && v != yi)
                    .map(|&v| (v, VARIABLES[v].display(at_best[v])))
                    .collect(),
                log_axes: (log_x, log_y),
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
    /// The value at the low step, in `unit`: base · (1 − step), or the accepted range's lower
    /// end if that lies outside it.
    pub low_value: f64,
    /// The value at the high step, in `unit`: base · (1 + step), or the accepted range's upper
    /// end if that lies outside it.
    pub high_value: f64,
    /// Whether a step was held at an end of the accepted range (then `low_value`/`high_value`
    /// say where).
    pub clamped: bool,
    /// Whether the parameter can move the fuel saved (the fuel price moves only the NPV).
    pub moves_fuel: bool,
    /// Fuel saved at the low value [t/yr].
    pub fuel_saved_low_t: f64,
    /// Fuel saved at the high value [t/yr].
    pub fuel_saved_high_t: f64,
    /// NPV at the low value \[USD\].
    pub npv_low_usd: f64,
    /// NPV at the high value \[USD\].
    pub npv_high_usd: f64,
    /// Profile bins with the ALS on at the study value, the low and the high value: a saving
    /// that falls both ways is explained by a bin that leaves (MODEL.md §4.4 policy).
    pub als_on_bins: [usize; 3],
}

impl Sensitivity {
    /// Why the saving falls on both sides of the study value, when it does: `ALS-on bins 9 →
    /// 8 / 7` when a bin leaves, else that the saving peaks at the study value; `None` when it
    /// does not fall both ways.
    pub fn both_ways(&self, base_fuel_saved_t: f64) -> Option<String> {
        if !(self.fuel_saved_low_t < base_fuel_saved_t
            && self.fuel_saved_high_t < base_fuel_saved_t)
        {
            return None;
        }
        let [b, l, h] = self.als_on_bins;
        Some(if l < b || h < b {
            format!("falls both ways: ALS-on bins {b} → {l} / {h}")
        } else {
            "falls both ways: the saving peaks at the study value".to_string()
        })
    }
}

impl Sensitivity {
    /// The step as shown: `±20 %`, or the relative changes applied down and up when a step was
    /// held at the accepted range (`-5.0 % / +2.0 %, held at the range end`).
    pub fn step_text(&self) -> String {
        if !self.clamped || self.base_value == 0.0 {
            return format!("±{:.0} %", 100.0 * self.step);
        }
        let rel = |v: f64| 100.0 * (v / self.base_value - 1.0);
        format!(
            "{:+.1} % / {:+.1} %, held at the range end",
            rel(self.low_value),
            rel(self.high_value)
        )
    }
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
    /// Relative step: ±20 %, efficiencies ±5 %.
    step: f64,
    /// The range a study (or profile) may state for the parameter, in the displayed unit
    /// ([`crate::study::ranges`]): a step never leaves it.
    range: fn(&Study, &Profile) -> (f64, f64),
    /// Multiplies the parameter by `f`.
    apply: fn(&mut Study, &mut Profile, f64),
}

impl Knob {
    /// The factor that steps the parameter by `f`: `f` itself when base · f lies in the
    /// accepted range, else the factor that puts it on the range's nearer end (never past it).
    fn factor(&self, study: &Study, profile: &Profile, f: f64) -> f64 {
        let base = (self.value)(study, profile);
        let (lo, hi) = (self.range)(study, profile);
        let x = base * f;
        if (lo..=hi).contains(&x) || base <= 0.0 {
            return f;
        }
        let mut g = x.clamp(lo, hi) / base;
        while base * g > hi {
            g = g.next_down();
        }
        while base * g < lo {
            g = g.next_up();
        }
        g
    }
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
        range: |_, _| ranges::max_drag_reduction(),
        apply: |s, _, f| s.plant.als_drag.dr_max *= f,
    },
    Knob {
        name: "air-layer saturation thickness t_0",
        unit: "mm",
        value: |s, _| 1e3 * s.plant.als_drag.t_0,
        step: 0.2,
        range: |_, _| {
            let (lo, hi) = ranges::saturation_thickness();
            (1e3 * lo, 1e3 * hi)
        },
        apply: |s, _, f| s.plant.als_drag.t_0 *= f,
    },
    Knob {
        name: "air-covered area A_cov",
        unit: "m²",
        value: |s, _| s.plant.als_drag.a_cov,
        step: 0.2,
        range: |s, _| ranges::covered_area(&s.plant),
        apply: |s, _, f| s.plant.als_drag.a_cov *= f,
    },
    Knob {
        name: "indicated efficiency η_i0",
        unit: "-",
        value: |s, _| s.plant.engine.eta_i0,
        step: 0.05,
        range: |_, _| ranges::indicated_efficiency(),
        apply: |s, _, f| s.plant.engine.eta_i0 *= f,
    },
    Knob {
        name: "compressor efficiency η_ic",
        unit: "-",
        value: |s, _| s.plant.engine.eta_ic,
        step: 0.05,
        range: |_, _| ranges::compressor_efficiency(),
        apply: |s, _, f| s.plant.engine.eta_ic *= f,
    },
    Knob {
        name: "turbine efficiency η_iT",
        unit: "-",
        value: |s, _| s.plant.engine.eta_it,
        step: 0.05,
        range: |_, _| ranges::turbine_efficiency(),
        apply: |s, _, f| s.plant.engine.eta_it *= f,
    },
    Knob {
        name: "assist motor efficiency η_el",
        unit: "-",
        value: |s, _| s.plant.assist.eta_el,
        step: 0.05,
        range: |_, _| ranges::motor_efficiency(),
        apply: |s, _, f| s.plant.assist.eta_el *= f,
    },
    Knob {
        name: "genset SFOC_gen",
        unit: "g/kWh",
        value: |s, _| kg_per_j_to_g_per_kwh(s.plant.assist.sfoc_gen),
        step: 0.2,
        range: |s, _| {
            let (lo, hi) = ranges::genset_sfoc(s.plant.engine.lhv);
            (kg_per_j_to_g_per_kwh(lo), kg_per_j_to_g_per_kwh(hi))
        },
        apply: |s, _, f| s.plant.assist.sfoc_gen *= f,
    },
    Knob {
        name: "profile hours",
        unit: "h/yr",
        value: |_, p| profile_hours(p),
        step: 0.2,
        range: |_, _| (0.0, MAX_HOURS_PER_YEAR),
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
        range: |_, _| ranges::fuel_price(),
        apply: |s, _, f| s.economics.fuel_price_per_t *= f,
    },
];

/// The blower's parameters of the sensitivity study (MODEL.md §7.2), for a design that runs a
/// blower (the blower alone or the hybrid): its isentropic and its motor efficiency.
const BLOWER_KNOBS: [Knob; 2] = [
    Knob {
        name: "blower isentropic efficiency η_bl",
        unit: "-",
        value: |s, _| s.plant.blower.eta_is,
        step: 0.05,
        range: |_, _| crate::params::blower::ISENTROPIC_EFFICIENCY.si_range(),
        apply: |s, _, f| s.plant.blower.eta_is *= f,
    },
    Knob {
        name: "blower motor efficiency η_m",
        unit: "-",
        value: |s, _| s.plant.blower.eta_motor,
        step: 0.05,
        range: |_, _| crate::params::blower::BLOWER_MOTOR_EFFICIENCY.si_range(),
        apply: |s, _, f| s.plant.blower.eta_motor *= f,
    },
];

/// Saving and NPV of `best` with each parameter of the sensitivity study (air-layer closures,
/// engine and turbocharger efficiencies, assist motor and genset, profile hours, fuel price)
/// moved down and up by its step, one at a time, in the order of `KNOBS` (then
/// `BLOWER_KNOBS` where the design runs a blower). A step that would
/// leave the range a study may state (an efficiency above 1, an air-covered area beyond the
/// wetted surface, more hours than a year has) is held at the range's end and marked `clamped`;
/// each stepped plant is validated again ([`crate::params::Plant::validate`]) before it is
/// evaluated, and one outside its declared ranges is the error.
pub fn sensitivity(
    study: &Study,
    profile: &Profile,
    map: &DesignMap,
    best: &Design,
) -> Result<Vec<Sensitivity>, ParamError> {
    let knobs: Vec<&Knob> = KNOBS
        .iter()
        .chain(BLOWER_KNOBS.iter().filter(|_| best.air_supply.has_blower()))
        .collect();
    let cases: Vec<(usize, f64)> = (0..knobs.len())
        .flat_map(|k| [(k, 1.0 - knobs[k].step), (k, 1.0 + knobs[k].step)])
        .map(|(k, f)| (k, knobs[k].factor(study, profile, f)))
        .collect();
    let on_bins = |e: &crate::evaluate::Evaluation| e.bins.iter().filter(|b| b.als_on).count();
    let base_on = on_bins(
        &PlantObjective::new(study, profile, map.clone())
            .steady_kpis(best)
            .1,
    );
    let results: Vec<(f64, f64, usize)> = cases
        .par_iter()
        .map(|&(k, f)| {
            let mut s = study.clone();
            let mut prof = profile.clone();
            (knobs[k].apply)(&mut s, &mut prof, f);
            s.plant.validate()?;
            let (k, eval) = PlantObjective::new(&s, &prof, map.clone()).steady_kpis(best);
            Ok((k.fuel_saved_t, k.npv_usd, on_bins(&eval)))
        })
        .collect::<Result<_, ParamError>>()?;
    Ok(results
        .chunks(2)
        .zip(cases.chunks(2))
        .zip(&knobs)
        .map(|((r, c), &knob)| {
            let base = (knob.value)(study, profile);
            let (low, high) = (c[0].1, c[1].1);
            sensitivity_row(knob, base, (low, high), r, base_on)
        })
        .collect())
}

/// The row of `knob` at study value `base`, stepped by the factors `(low, high)` to the results
/// `r` (fuel saved, NPV at each).
fn sensitivity_row(
    knob: &Knob,
    base: f64,
    (low, high): (f64, f64),
    r: &[(f64, f64, usize)],
    base_on: usize,
) -> Sensitivity {
    Sensitivity {
        parameter: knob.name.to_string(),
        base_value: base,
        unit: knob.unit.to_string(),
        step: knob.step,
        low_value: base * low,
        high_value: base * high,
        clamped: low != 1.0 - knob.step || high != 1.0 + knob.step,
        moves_fuel: knob.name != "fuel price",
        fuel_saved_low_t: r[0].0,
        fuel_saved_high_t: r[1].0,
        npv_low_usd: r[0].1,
        npv_high_usd: r[1].1,
        als_on_bins: [base_on, r[0].2, r[1].2],
    }
}

/// The objective's name and unit, for labels.
pub fn objective_label(goal: Goal) -> &'static str {
    match goal {
        Goal::FuelSaving => "annual fuel saved [t/yr]",
        Goal::NetPresentValue => "net present value [USD]",
        Goal::Robust => "quantile of the robust quantity over the uncertain samples",
    }
}

/// Everything computed around an optimum for its report: the design maps, the assist-rating
/// sweep, the Pareto front, the sensitivity table, the transient runs and checks at the most
/// demanding ALS-on bin (and with the study's gains, when co-design retuned them), and the prices
/// of the binding limits.
#[derive(Debug, Clone)]
pub struct AroundOptimum {
    /// Design maps: every pair of free variables of each law, around the law's best design (the
    /// optimum itself for the optimum's law).
    pub maps: Vec<DesignGrid>,
    /// Assist-rating sweep at the optimum.
    pub rating_sweep: Vec<DesignKpis>,
    /// Pareto front of fuel saved against assist rating over the evaluated designs and the sweep.
    pub pareto: Vec<DesignKpis>,
    /// Sensitivity table.
    pub sensitivity: Vec<Sensitivity>,
    /// Transient runs of the optimum (the runs that completed), one set per bin checked: its
    /// most demanding ALS-on bin, for the hybrid each source's (bleed first).
    pub transient_sets: Vec<TransientSet>,
    /// The optimum's transient checks; `None` when no bin runs the ALS.
    pub checks: Option<super::transient_check::TransientChecks>,
    /// The optimum's transient checks with the study's `[controllers]` gains, when its gains
    /// were retuned.
    pub study_gains_checks: Option<super::transient_check::TransientChecks>,
    /// The price of each binding limit (relaxed by 10 %).
    pub limit_prices: super::limit_prices::LimitPrices,
}

/// The optimum's transient runs at one bin: drawn together, against that bin's limits and set
/// points.
#[derive(Debug, Clone)]
pub struct TransientSet {
    /// Condition of the bin.
    pub condition: String,
    /// Speed of the bin \[kn\].
    pub speed_kn: f64,
    /// The runs that completed.
    pub runs: Vec<crate::transient::Run>,
}

/// Explores around the optimum of `outcome` (see [`AroundOptimum`]), telling `progress` each
/// phase; a sensitivity step whose plant fails its validation is the error.
pub fn around_optimum(
    study: &Study,
    profile: &Profile,
    outcome: &super::Outcome,
    progress: &dyn Fn(&str),
) -> Result<AroundOptimum, super::OptimiseError> {
    let best = outcome.best.design;
    let map = DesignMap::with_supply(study, best.assist_law, best.air_supply);
    let points = study.optimiser.map_points;
    let k = map.free.len();
    progress(&format!(
        "exploring around the optimum: {} design maps of {points}×{points} cells, rating sweep, sensitivity",
        k * k.saturating_sub(1) / 2,
    ));
    let maps: Vec<DesignGrid> = outcome
        .searches
        .iter()
        // The maps are those of the optimum's air supply (MODEL.md §7.2, §7.3).
        .filter(|s| s.air_supply == best.air_supply)
        .filter_map(|s| s.best.as_ref().map(|b| (s.law, b.design)))
        // The optimum's law is mapped around the optimum itself (after the tie-break to the
        // cheapest design of equal saving and the gain choice), the other laws around their best.
        .map(|(law, d)| (law, if law == best.assist_law { best } else { d }))
        .flat_map(|(law, d)| {
            let map = DesignMap::with_supply(study, law, best.air_supply);
            design_maps(study, profile, &map, &d, points)
        })
        .collect();
    let rating_sweep = rating_sweep(study, profile, &map, &best, 2 * points);
    let mut candidates = outcome.evaluated.clone();
    candidates.extend(rating_sweep.iter().cloned());
    let pareto = pareto_front(&candidates);
    let sensitivity = sensitivity(study, profile, &map, &best)?;
    progress("transient checks of the optimum");
    let (transient_sets, checks, study_gains_checks) = optimum_transients(study, profile, outcome);
    progress("pricing the binding limits (each relaxed by 10 %)");
    let limit_prices = super::limit_prices::limit_prices(study, profile, outcome, checks.as_ref());
    Ok(AroundOptimum {
        maps,
        rating_sweep,
        pareto,
        sensitivity,
        transient_sets,
        checks,
        study_gains_checks,
        limit_prices,
    })
}

/// The optimum's transient runs and checks at the bins it is checked at, and its checks with
/// the study's gains when they differ (none of them when no bin runs the ALS).
fn optimum_transients(
    study: &Study,
    profile: &Profile,
    outcome: &super::Outcome,
) -> (
    Vec<TransientSet>,
    Option<super::transient_check::TransientChecks>,
    Option<super::transient_check::TransientChecks>,
) {
    use super::transient_check::{check_bins, checks_at, transient_runs};
    let best = outcome.best.design;
    let bins = check_bins(&outcome.best_eval, profile);
    if bins.is_empty() {
        return (Vec::new(), None, None);
    }
    let sets = bins
        .iter()
        .map(|bin| TransientSet {
            condition: bin.condition.clone(),
            speed_kn: bin.speed_kn,
            runs: transient_runs(study, profile, &best, bin)
                .into_iter()
                .filter_map(Result::ok)
                .collect(),
        })
        .collect();
    let checks = checks_at(study, profile, &best, &bins);
    let study_gains = outcome.start.design.gains;
    let study_gains_checks = (best.gains != study_gains).then(|| {
        let with_study_gains = Design {
            gains: study_gains,
            ..best
        };
        checks_at(study, profile, &with_study_gains, &bins)
    });
    (sets, Some(checks), study_gains_checks)
}
