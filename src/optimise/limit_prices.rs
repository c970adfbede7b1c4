//! The price of each limit: for the optimum, every limit that binds — steady (MODEL.md §4.3, per
//! profile bin) or transient (§4.5, per run of the optimum's check) — and what relaxing it by
//! [`RELAX`] (10 %) would gain.
//!
//! # Which limits bind
//! * **Steady**, from the optimum's profile evaluation: a limit binds at a bin whose ALS point
//!   breaks it (it keeps the bin's ALS off), or at an ALS-on bin where its relative margin is
//!   below [`RELAX`] (it limits the bleed the ALS runs at; the valve pressure's margin is
//!   (P_s − P_bp)/P_s).
//! * **Transient**, from the optimum's transient checks: the limit with the smallest relative
//!   margin over the runs, every limit whose relative margin is below [`RELAX`], and every limit
//!   that rejected an evaluated design with a better objective than the optimum (or an equal one,
//!   within the capital tie-break's tolerance, at a lower capital cost).
//!
//! # What relaxing is worth
//! Each binding limit is relaxed alone — AFR minima × 0.9, every maximum × 1.1 — and the
//! relaxed study is re-optimised cheaply: (1) the optimum re-evaluated under the relaxed limit
//! (steady and transient checks), (2) a local re-optimisation ([`local_study`]: the optimum's
//! assist law only, the optimum as start point, a small multi-start budget). The best of these
//! and the reference is the value if relaxed, so a relaxation never lowers the saving. The
//! reference is the optimum, or the same local re-optimisation of the unrelaxed study if it does
//! better, so search noise is not priced as a limit: a limit that changes nothing gains exactly 0.
//!
//! Two limits are not relaxable: `valve_pressure` (P_bp < P_s is physics: air flows from the
//! receiver into the pipe only downhill) and `valve_saturated` (a fixed 10 s of §4.5, not a study
//! limit). They are listed when they bind, with no price. When the valve pressure binds, a proxy
//! row `valve_pressure_proxy_injector_area` prices the nearest design lever instead: the
//! effective injector area (C_d A)_inj × 1.1, which lowers the back pressure P_bp.
//!
//! The relaxed studies are independent and priced in parallel (rayon), results read back in
//! order; the optimiser is itself deterministic, so the prices do not depend on the thread count.

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use super::problem::PlantObjective;
use super::problem::{with_checks, DesignKpis, DesignMap};
use super::transient_check::{check_bins, checks_at};
use super::transient_check::{TransientChecks, TransientFailure};
use super::{optimise_with, Outcome, Reach};
use crate::design::{Design, VARIABLES};
use crate::model::blower::AirSupply;
use crate::plant::steady::BLOWER_LIMITS;
use crate::profile::Profile;
use crate::study::{ranges, Study};
use crate::transient::TransientLimit;

/// Relaxation of every limit: 10 %.
pub const RELAX: f64 = 0.10;

/// The limits of MODEL.md §4.3 and §4.5 that can bind at an optimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Limit {
    /// Steady minimum air–fuel ratio.
    AfrMin,
    /// Steady maximum exhaust receiver temperature.
    TExhMax,
    /// Steady maximum scavenge-pressure deficit.
    ScavengeDeficit,
    /// Maximum pipe air velocity.
    PipeVelocity,
    /// Valve outlet below the scavenge pressure (physical).
    ValvePressure,
    /// Proxy of the valve pressure: the effective injector area (C_d A)_inj, whose increase
    /// lowers the back pressure P_bp (not a limit; priced when the valve pressure binds).
    ValvePressureProxy,
    /// Transient minimum air–fuel ratio.
    AfrMinTransient,
    /// Transient maximum scavenge-pressure dip.
    ScavengeDip,
    /// Transient maximum relative speed deviation.
    SpeedDeviation,
    /// Maximum settling time.
    SettlingTime,
    /// Longest valve saturation (fixed, §4.5).
    ValveSaturated,
}

/// Every limit, in table order.
pub const LIMITS: [Limit; 10] = [
    Limit::AfrMin,
    Limit::TExhMax,
    Limit::ScavengeDeficit,
    Limit::PipeVelocity,
    Limit::ValvePressure,
    Limit::AfrMinTransient,
    Limit::ScavengeDip,
    Limit::SpeedDeviation,
    Limit::SettlingTime,
    Limit::ValveSaturated,
];

impl From<TransientLimit> for Limit {
    /// The priced limit of a §4.5 transient check (every transient limit can bind).
    fn from(t: TransientLimit) -> Self {
        match t {
            TransientLimit::ScavengeDip => Limit::ScavengeDip,
            TransientLimit::AfrMinTransient => Limit::AfrMinTransient,
            TransientLimit::SpeedDeviation => Limit::SpeedDeviation,
            TransientLimit::SettlingTime => Limit::SettlingTime,
            TransientLimit::ValveSaturated => Limit::ValveSaturated,
        }
    }
}

impl Limit {
    /// The constraint name of the steady solver or the transient check.
    pub fn name(self) -> &'static str {
        match self {
            Limit::AfrMin => "afr_min",
            Limit::TExhMax => "t_exh_max",
            Limit::ScavengeDeficit => "scavenge_deficit",
            Limit::PipeVelocity => "pipe_velocity",
            Limit::ValvePressure => "valve_pressure",
            Limit::ValvePressureProxy => "valve_pressure_proxy_injector_area",
            Limit::AfrMinTransient => "afr_min_transient",
            Limit::ScavengeDip => "scavenge_dip",
            Limit::SpeedDeviation => "speed_deviation",
            Limit::SettlingTime => "settling_time",
            Limit::ValveSaturated => "valve_saturated",
        }
    }

    /// The limit of that name: one of [`LIMITS`] or the valve pressure's injector-area proxy
    /// (priced in its place).
    pub fn from_name(name: &str) -> Option<Limit> {
        LIMITS
            .into_iter()
            .chain([Limit::ValvePressureProxy])
            .find(|l| l.name() == name)
    }

    /// "steady" or "transient".
    pub fn kind(self) -> &'static str {
        match self {
            Limit::AfrMin
            | Limit::TExhMax
            | Limit::ScavengeDeficit
            | Limit::PipeVelocity
            | Limit::ValvePressure
            | Limit::ValvePressureProxy => "steady",
            Limit::AfrMinTransient
            | Limit::ScavengeDip
            | Limit::SpeedDeviation
            | Limit::SettlingTime
            | Limit::ValveSaturated => "transient",
        }
    }

    /// Unit of [`Limit::value`].
    pub fn unit(self) -> &'static str {
        match self {
            Limit::AfrMin | Limit::AfrMinTransient | Limit::SpeedDeviation => "-",
            Limit::TExhMax => "K",
            Limit::ScavengeDeficit | Limit::ScavengeDip | Limit::ValvePressure => "Pa",
            Limit::PipeVelocity => "m/s",
            Limit::ValvePressureProxy => "m²",
            Limit::SettlingTime | Limit::ValveSaturated => "s",
        }
    }

    /// A value of the limit (SI, [`Limit::unit`]) in the units a designer reads: pressures in
    /// bar, the exhaust temperature in °C, the speed deviation in % of n_MCR, the injector area in
    /// cm², velocities in m/s, times in s, the air–fuel ratio bare.
    pub fn shown(self, v: f64) -> String {
        match self {
            Limit::AfrMin | Limit::AfrMinTransient => format!("{v:.2}"),
            Limit::TExhMax => format!("{:.1} °C", v - 273.15),
            Limit::ScavengeDeficit | Limit::ScavengeDip | Limit::ValvePressure => {
                format!("{:.3} bar", v / 1e5)
            }
            Limit::PipeVelocity => format!("{v:.1} m/s"),
            Limit::ValvePressureProxy => format!("{:.1} cm²", v * 1e4),
            Limit::SpeedDeviation => format!("{:.2} % n_MCR", 100.0 * v),
            Limit::SettlingTime | Limit::ValveSaturated => format!("{v:.0} s"),
        }
    }

    /// The study's value of the limit; `None` for the valve pressure (P_bp < P_s, no number).
    pub fn value(self, study: &Study) -> Option<f64> {
        let l = &study.plant.limits;
        Some(match self {
            Limit::AfrMin => l.afr_min,
            Limit::TExhMax => l.t_exh_max,
            Limit::ScavengeDeficit => l.dps_max,
            Limit::PipeVelocity => l.u_pipe_max,
            Limit::ValvePressure => return None,
            Limit::ValvePressureProxy => study.plant.air.cda_inj,
            Limit::AfrMinTransient => l.afr_min_tr,
            Limit::ScavengeDip => l.dps_max_tr,
            Limit::SpeedDeviation => l.dn_max_tr,
            Limit::SettlingTime => l.t_settle_max,
            Limit::ValveSaturated => crate::transient::VALVE_SATURATION_S,
        })
    }

    /// The range a study may state for the limit ([`ranges`]); `None` for the two limits that
    /// are not study values.
    fn accepted(self) -> Option<ranges::Range> {
        Some(match self {
            Limit::AfrMin => ranges::min_afr(),
            Limit::TExhMax => ranges::max_exhaust_temperature(),
            Limit::ScavengeDeficit => ranges::max_scavenge_deficit(),
            Limit::PipeVelocity => ranges::max_pipe_velocity(),
            Limit::ValvePressureProxy => ranges::injector_effective_area(),
            Limit::AfrMinTransient => ranges::min_afr_transient(),
            Limit::ScavengeDip => ranges::max_scavenge_dip(),
            Limit::SpeedDeviation => ranges::max_speed_deviation(),
            Limit::SettlingTime => ranges::max_settling_time(),
            Limit::ValvePressure | Limit::ValveSaturated => return None,
        })
    }

    /// The value relaxed by [`RELAX`]: minima × 0.9, maxima × 1.1, held at the end of the range
    /// a study may state for it (so a relaxed study is one a study file could state); `None` if
    /// the limit cannot be relaxed.
    pub fn relaxed(self, study: &Study) -> Option<f64> {
        let v = self.value(study)?;
        let (lo, hi) = self.accepted()?;
        match self {
            Limit::AfrMin | Limit::AfrMinTransient => Some((v * (1.0 - RELAX)).clamp(lo, hi)),
            Limit::TExhMax
            | Limit::ScavengeDeficit
            | Limit::PipeVelocity
            | Limit::ValvePressure
            | Limit::ValvePressureProxy
            | Limit::ScavengeDip
            | Limit::SpeedDeviation
            | Limit::SettlingTime
            | Limit::ValveSaturated => Some((v * (1.0 + RELAX)).clamp(lo, hi)),
        }
    }

    /// `study` with this limit relaxed by [`RELAX`]; `None` if it cannot be relaxed.
    pub fn relax(self, study: &Study) -> Option<Study> {
        let v = self.relaxed(study)?;
        let mut s = study.clone();
        if self == Limit::ValvePressureProxy {
            s.plant.air.cda_inj = v;
            return Some(s);
        }
        let l = &mut s.plant.limits;
        match self {
            Limit::AfrMin => l.afr_min = v,
            Limit::TExhMax => l.t_exh_max = v,
            Limit::ScavengeDeficit => l.dps_max = v,
            Limit::PipeVelocity => l.u_pipe_max = v,
            Limit::AfrMinTransient => l.afr_min_tr = v,
            Limit::ScavengeDip => l.dps_max_tr = v,
            Limit::SpeedDeviation => l.dn_max_tr = v,
            Limit::SettlingTime => l.t_settle_max = v,
            Limit::ValvePressure | Limit::ValvePressureProxy | Limit::ValveSaturated => {
                return None
            }
        }
        Some(s)
    }

    /// Why the limit has no price, if it cannot be relaxed.
    pub fn fixed_reason(self) -> Option<&'static str> {
        match self {
            Limit::ValvePressure => Some(
                "physical (P_bp < P_s: the air must flow from the receiver into the pipe); cannot be relaxed",
            ),
            Limit::ValveSaturated => {
                Some("fixed at 10 s by MODEL.md §4.5, not a study limit; not relaxed")
            }
            Limit::AfrMin | Limit::TExhMax | Limit::ScavengeDeficit | Limit::PipeVelocity | Limit::ValvePressureProxy | Limit::AfrMinTransient | Limit::ScavengeDip | Limit::SpeedDeviation | Limit::SettlingTime => None,
        }
    }
}

/// A limit that binds at the optimum and the places where it does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Binding {
    /// The limit.
    pub limit: Limit,
    /// Where it binds: bins (`"laden 14.0 kn: keeps the ALS off"`) or transient runs.
    pub places: Vec<String>,
}

/// Relative margin of a steady limit at an ALS point ([`crate::plant::steady::margins::margin`],
/// positive when it holds; the valve pressure relative to P_s); `None` for the transient limits
/// and the proxy.
fn steady_margin(
    limit: Limit,
    study: &Study,
    p: &crate::plant::steady::SteadyPoint,
) -> Option<f64> {
    use crate::plant::steady::Limit as Steady;
    let steady = match limit {
        Limit::AfrMin => Steady::AfrMin,
        Limit::TExhMax => Steady::TExhMax,
        Limit::ScavengeDeficit => Steady::ScavengeDeficit,
        Limit::PipeVelocity => Steady::PipeVelocity,
        Limit::ValvePressure => Steady::ValvePressure,
        Limit::ValvePressureProxy
        | Limit::AfrMinTransient
        | Limit::ScavengeDip
        | Limit::SpeedDeviation
        | Limit::SettlingTime
        | Limit::ValveSaturated => return None,
    };
    crate::plant::steady::margins::margin(p, &study.plant, steady)
}

fn push(found: &mut Vec<Binding>, limit: Limit, place: String) {
    match found.iter_mut().find(|b| b.limit == limit) {
        Some(b) => {
            if !b.places.contains(&place) {
                b.places.push(place);
            }
        }
        None => found.push(Binding {
            limit,
            places: vec![place],
        }),
    }
}

/// The limits that bind at the optimum of `outcome` (see the module documentation), in
/// [`LIMITS`] order; `checks` are the optimum's transient checks (`None` if it never runs the
/// ALS).
pub fn binding_limits(
    study: &Study,
    outcome: &Outcome,
    checks: Option<&TransientChecks>,
) -> Vec<Binding> {
    let mut found = Vec::new();
    let goal = study.optimiser.objective;
    // Steady: per bin of the optimum's evaluation.
    for b in &outcome.best_eval.bins {
        if b.is_outside_envelope() {
            continue;
        }
        let Some(Ok(p)) = &b.als else { continue };
        let at = format!("{} {:.1} kn", b.condition, b.speed_kn);
        if !b.als_on {
            for v in &p.violated {
                if let Some(l) = Limit::from_name(v.name()).filter(|l| l.kind() == "steady") {
                    push(&mut found, l, format!("{at}: keeps the ALS off"));
                }
            }
        } else {
            // A bin the blower serves is held to the blower's limits only (no valve, no bleed).
            let held = |l: &Limit| {
                b.source != AirSupply::Blower || BLOWER_LIMITS.iter().any(|s| s.name() == l.name())
            };
            for l in LIMITS.into_iter().filter(held) {
                if let Some(m) = steady_margin(l, study, p).filter(|&m| m < RELAX) {
                    push(
                        &mut found,
                        l,
                        format!("{at}: ALS on, margin {:.1} %", 100.0 * m),
                    );
                }
            }
        }
    }
    // Transient: the optimum's margins.
    if let Some(c) = checks {
        let mut smallest: Option<(f64, Limit, String)> = None;
        for f in &c.runs {
            let (condition, speed_kn) = c.bin_of(&f.scenario);
            for lc in &f.limits {
                let l = Limit::from(lc.name);
                let m = lc.margin / lc.limit.abs().max(f64::MIN_POSITIVE);
                let place = format!(
                    "{condition} {speed_kn:.1} kn, {}: margin {:.1} %",
                    f.scenario,
                    100.0 * m
                );
                if m < RELAX {
                    push(&mut found, l, place.clone());
                }
                if smallest.as_ref().is_none_or(|(s, _, _)| m < *s) {
                    smallest = Some((m, l, place));
                }
            }
        }
        if let Some((_, l, place)) = smallest {
            push(&mut found, l, place);
        }
    }
    // Transient: limits that rejected designs better than the optimum.
    // Transient: limits that rejected designs better than the optimum, or as good (within the
    // tie tolerance) and cheaper.
    let best = outcome.best.objective(goal);
    let tie = best - super::TIE_TOLERANCE * best.abs();
    for k in &outcome.evaluated {
        let Some(t) = &k.transient else { continue };
        let better = k.objective(goal) > best;
        let cheaper = k.objective(goal) >= tie && k.capital_usd < outcome.best.capital_usd;
        if t.passed || !(better || cheaper) {
            continue;
        }
        let what = if better {
            "rejected better designs"
        } else {
            "rejected cheaper designs of equal saving"
        };
        for v in &t.violated {
            if let TransientFailure::Limit { run, limit } = v {
                let (condition, speed_kn) = t.bin_of(run);
                push(
                    &mut found,
                    Limit::from(*limit),
                    format!("{condition} {speed_kn:.1} kn, {run}: {what}"),
                );
            }
        }
    }
    found.sort_by_key(|b| b.limit);
    found
}

/// The price of one limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitPrice {
    /// Constraint name (`t_exh_max`, `settling_time`, …).
    pub limit: String,
    /// "steady" or "transient".
    pub kind: String,
    /// Where it binds (bins or runs), `; `-separated.
    #[serde(rename = "where")]
    pub location: String,
    /// The study's limit (SI; `None` for the valve pressure).
    pub value: Option<f64>,
    /// Unit of `value` and `relaxed_to`.
    pub unit: String,
    /// The limit relaxed by 10 %; `None` if it cannot be relaxed.
    pub relaxed_to: Option<f64>,
    /// Profile net saving with the limit relaxed [-].
    #[serde(rename = "net_saving_frac_if_relaxed")]
    pub net_saving_if_relaxed: Option<f64>,
    /// Annual fuel saved with the limit relaxed [t/yr].
    pub fuel_saved_t_per_yr_if_relaxed: Option<f64>,
    /// Fuel gained over the reference by relaxing [t/yr] (0 if not relaxable).
    pub fuel_gain_t_per_yr: f64,
    /// The best design with the limit relaxed.
    pub design_if_relaxed: Option<Design>,
    /// How the value was found, or why there is none.
    pub note: String,
}

/// All limit prices of an optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitPrices {
    /// The reference the gains are measured from: the optimum, or the local re-optimisation of
    /// the unrelaxed study if it does better.
    pub reference_fuel_saved_t_per_yr: f64,
    /// Reference net saving [-].
    pub reference_net_saving: f64,
    /// One row per binding limit, in [`LIMITS`] order.
    pub prices: Vec<LimitPrice>,
    /// Wall time of the pricing \[s\].
    pub wall_s: f64,
}

/// `study` set up for the local re-optimisation around `best` ([`Reach::Local`]): the optimum's
/// assist law only, the optimum as the start point, its controller gains fixed.
pub fn local_study(study: &Study, best: &Design) -> Study {
    let mut s = study.clone();
    let d = &mut s.design;
    for v in &VARIABLES {
        (v.space_mut)(d).start = (v.get)(best);
    }
    d.assist_law.start = best.assist_law;
    d.assist_law.choices = vec![best.assist_law];
    // The local search keeps the optimum's controller gains (no second co-design): a limit's
    // price is what relaxing it gains at the gains chosen for the optimum.
    d.gains = [None; 4];
    best.gains.apply(&mut s.plant.controllers);
    s
}

/// `design` evaluated under `study` (steady, then the transient checks at its most demanding
/// ALS-on bin); `None` if it fails them.
pub fn reevaluate(study: &Study, profile: &Profile, design: &Design) -> Option<DesignKpis> {
    let map = DesignMap::with_supply(study, design.assist_law, design.air_supply);
    let obj = PlantObjective::new(study, profile, map);
    let (k, eval) = obj.steady_kpis(design);
    let bins = check_bins(&eval, profile);
    let k = if bins.is_empty() {
        k
    } else {
        with_checks(k, checks_at(study, profile, design, &bins))
    };
    k.transient.as_ref().is_none_or(|t| t.passed).then_some(k)
}

/// The best of `reference` and what `study` offers around `best`: `best` re-evaluated, and the
/// local re-optimisation ([`local_study`]). Ties go to the reference, then the re-evaluation.
fn best_around(
    study: &Study,
    profile: &Profile,
    best: &Design,
    reference: &DesignKpis,
) -> (DesignKpis, &'static str) {
    let goal = study.optimiser.objective;
    let (again, local) = rayon::join(
        || reevaluate(study, profile, best),
        || optimise_with(&local_study(study, best), profile, &|_| {}, Reach::Local).ok(),
    );
    let mut pick = (reference.clone(), "no design does better");
    for (k, how) in [
        (again, "the optimum re-evaluated"),
        (local.map(|o| o.best), "local re-optimisation"),
    ] {
        if let Some(k) = k {
            if k.objective(goal) > pick.0.objective(goal) {
                pick = (k, how);
            }
        }
    }
    pick
}

/// `places` joined by `; `, those with the same text after the first `: ` gathered into one
/// (`"keeps the ALS off: laden 10.0 kn, laden 10.5 kn"`), in order of first appearance.
pub fn compact(places: &[String]) -> String {
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for p in places {
        let (at, what) = p.split_once(": ").unwrap_or((p.as_str(), ""));
        match groups.iter_mut().find(|(w, _)| w == what) {
            Some((_, ats)) => ats.push(at.to_string()),
            None => groups.push((what.to_string(), vec![at.to_string()])),
        }
    }
    groups
        .into_iter()
        .map(|(what, ats)| match ats.as_slice() {
            [one] if !what.is_empty() => format!("{one}: {what}"),
            _ if what.is_empty() => ats.join(", "),
            _ => format!("{what}: {}", ats.join(", ")),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The best design with `binding`'s limit relaxed ([`best_around`] against `floor`), or `None` if
/// the limit cannot be relaxed.
fn relaxed_best(
    study: &Study,
    profile: &Profile,
    best: &Design,
    floor: &DesignKpis,
    binding: &Binding,
) -> Option<(DesignKpis, &'static str)> {
    let relaxed = binding.limit.relax(study)?;
    Some(best_around(&relaxed, profile, best, floor))
}

/// The row of `binding`, priced by `picked` (the best design with the limit relaxed, and how it
/// was found) against `reference`.
fn row(
    study: &Study,
    binding: &Binding,
    picked: Option<(DesignKpis, &'static str)>,
    reference: &DesignKpis,
) -> LimitPrice {
    let limit = binding.limit;
    let mut row = LimitPrice {
        limit: limit.name().into(),
        kind: limit.kind().into(),
        location: compact(&binding.places),
        value: limit.value(study),
        unit: limit.unit().into(),
        relaxed_to: limit.relaxed(study),
        net_saving_if_relaxed: None,
        fuel_saved_t_per_yr_if_relaxed: None,
        fuel_gain_t_per_yr: 0.0,
        design_if_relaxed: None,
        note: limit.fixed_reason().unwrap_or_default().into(),
    };
    if let Some((k, how)) = picked {
        row.net_saving_if_relaxed = Some(k.net_saving);
        row.fuel_saved_t_per_yr_if_relaxed = Some(k.fuel_saved_t);
        row.fuel_gain_t_per_yr = k.fuel_saved_t - reference.fuel_saved_t;
        row.design_if_relaxed = Some(k.design);
        row.note = match limit {
            Limit::ValvePressureProxy => format!(
                "proxy for valve_pressure: effective injector area (C_d A)_inj × 1.1 lowers the back pressure P_bp; {how}"
            ),
            Limit::AfrMin | Limit::TExhMax | Limit::ScavengeDeficit | Limit::PipeVelocity | Limit::ValvePressure | Limit::AfrMinTransient | Limit::ScavengeDip | Limit::SpeedDeviation | Limit::SettlingTime | Limit::ValveSaturated => how.into(),
        };
    }
    row
}

/// The price of relaxing `binding`'s limit alone, against `reference`, for the optimum `best`.
pub fn price(
    study: &Study,
    profile: &Profile,
    best: &Design,
    reference: &DesignKpis,
    binding: &Binding,
) -> LimitPrice {
    let picked = relaxed_best(study, profile, best, reference, binding);
    row(study, binding, picked, reference)
}

/// The reference of the prices: the optimum, or the local re-optimisation of the unrelaxed study
/// if that does better.
pub fn reference(study: &Study, profile: &Profile, outcome: &Outcome) -> DesignKpis {
    let best = &outcome.best;
    let goal = study.optimiser.objective;
    match optimise_with(
        &local_study(study, &best.design),
        profile,
        &|_| {},
        Reach::Local,
    ) {
        Ok(o) if o.best.objective(goal) > best.objective(goal) => o.best,
        _ => best.clone(),
    }
}

/// The prices of every limit binding at the optimum of `outcome` ([`binding_limits`]);
/// `checks` are the optimum's transient checks.
pub fn limit_prices(
    study: &Study,
    profile: &Profile,
    outcome: &Outcome,
    checks: Option<&TransientChecks>,
) -> LimitPrices {
    let t0 = Instant::now();
    let mut bindings = binding_limits(study, outcome, checks);
    if let Some(i) = bindings
        .iter()
        .position(|b| b.limit == Limit::ValvePressure)
    {
        let proxy = Binding {
            limit: Limit::ValvePressureProxy,
            places: bindings[i].places.clone(),
        };
        bindings.insert(i + 1, proxy);
    }
    // The reference and the relaxed studies are independent: all run at once, the relaxed ones
    // against the optimum, then floored at the reference (the same as pricing against it).
    let goal = study.optimiser.objective;
    let best = outcome.best.design;
    let (reference, picked) = rayon::join(
        || reference(study, profile, outcome),
        || {
            bindings
                .par_iter()
                .map(|b| relaxed_best(study, profile, &best, &outcome.best, b))
                .collect::<Vec<_>>()
        },
    );
    let prices: Vec<LimitPrice> = bindings
        .iter()
        .zip(picked)
        .map(|(b, p)| {
            let p = p.map(|(k, how)| {
                if k.objective(goal) > reference.objective(goal) {
                    (k, how)
                } else {
                    (reference.clone(), "no design does better")
                }
            });
            row(study, b, p, &reference)
        })
        .collect();
    LimitPrices {
        reference_fuel_saved_t_per_yr: reference.fuel_saved_t,
        reference_net_saving: reference.net_saving,
        prices,
        wall_s: t0.elapsed().as_secs_f64(),
    }
}
