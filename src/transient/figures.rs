//! The key figures of a transient run and its limit checks (MODEL.md §4.5).

use serde::Serialize;

use super::{ScenarioSpec, Series};
use crate::plant::Ship;
use crate::solve::ode::Stats;
use crate::units::mps_to_kn;

/// A MODEL.md §4.5 transient limit, serialised (and shown) under its output name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TransientLimit {
    /// Scavenge-pressure dip P_ref − P_s,min ≤ ΔP_s,max,tr.
    ScavengeDip,
    /// AFR_min ≥ AFR_min,tr.
    AfrMinTransient,
    /// max |n − n_ref| / n_MCR ≤ Δn_max,tr.
    SpeedDeviation,
    /// Settling time ≤ t_settle,max (left out when the valve saturates).
    SettlingTime,
    /// The valve fully open while short of its set point for at most 10 s.
    ValveSaturated,
}

impl TransientLimit {
    /// Every limit, in the order a run's checks list them when all apply.
    pub const ALL: [TransientLimit; 5] = [
        TransientLimit::ScavengeDip,
        TransientLimit::AfrMinTransient,
        TransientLimit::SpeedDeviation,
        TransientLimit::SettlingTime,
        TransientLimit::ValveSaturated,
    ];

    /// The output name, as in every table, JSON file and terminal line.
    pub fn name(self) -> &'static str {
        match self {
            TransientLimit::ScavengeDip => "scavenge_dip",
            TransientLimit::AfrMinTransient => "afr_min_transient",
            TransientLimit::SpeedDeviation => "speed_deviation",
            TransientLimit::SettlingTime => "settling_time",
            TransientLimit::ValveSaturated => "valve_saturated",
        }
    }

    /// The SI unit of the limit's value (`-` for a ratio).
    pub fn unit(self) -> &'static str {
        match self {
            TransientLimit::ScavengeDip => "Pa",
            TransientLimit::AfrMinTransient | TransientLimit::SpeedDeviation => "-",
            TransientLimit::SettlingTime | TransientLimit::ValveSaturated => "s",
        }
    }

    /// The names of `limits`, in their order.
    pub fn names(limits: &[TransientLimit]) -> Vec<&'static str> {
        limits.iter().map(|l| l.name()).collect()
    }
}

impl std::fmt::Display for TransientLimit {
    /// The output name, honouring width and alignment (`{:<20}`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

impl PartialEq<str> for TransientLimit {
    fn eq(&self, other: &str) -> bool {
        self.name() == other
    }
}

impl Serialize for TransientLimit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A transient limit, its value, margin and verdict. In JSON a value that was not measured
/// (`measured` false: a run that never settled) is `null` with its margin, and the window's
/// length, which the settling time exceeds, is `value_at_least`.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitCheck {
    /// The limit.
    pub name: TransientLimit,
    /// Value reached.
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// Distance to the limit, positive when it holds.
    pub margin: f64,
    /// Unit of `value`, `limit` and `margin` (SI: `Pa`, `s`; `-` for a ratio).
    pub unit: &'static str,
    /// Whether it holds.
    pub passed: bool,
    /// Whether `value` was measured; false for the settling time of a run that never settled,
    /// where `value` is only a lower bound (the window after the change) and `margin` an upper
    /// bound.
    pub measured: bool,
}

impl Serialize for LimitCheck {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("name", &self.name)?;
        let measured = self.measured.then_some(self.value);
        m.serialize_entry("value", &measured)?;
        if !self.measured {
            m.serialize_entry("value_at_least", &self.value)?;
        }
        m.serialize_entry("limit", &self.limit)?;
        m.serialize_entry("margin", &self.measured.then_some(self.margin))?;
        m.serialize_entry("unit", self.unit)?;
        m.serialize_entry("passed", &self.passed)?;
        m.end()
    }
}

/// The key figures of §4.5 for one run. JSON keys carry their units (`P_s_min_pa`,
/// `t_settle_s`, `max_dn_rel_frac`, …; SI).
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyFigures {
    /// Scenario name.
    pub scenario: String,
    /// Lowest scavenge pressure on the evaluation window \[Pa\].
    #[serde(rename = "P_s_min_pa")]
    pub P_s_min: f64,
    /// Highest scavenge pressure on the evaluation window \[Pa\] (meaningful for switch-off).
    #[serde(rename = "P_s_max_pa")]
    pub P_s_max: f64,
    /// P_ref − P_s,min \[Pa\].
    #[serde(rename = "P_s_dip_pa")]
    pub P_s_dip: f64,
    /// Lowest air–fuel ratio [-].
    #[serde(rename = "AFR_min_nd")]
    pub AFR_min: f64,
    /// Peak assist power \[W\].
    #[serde(rename = "W_as_peak_w")]
    pub W_as_peak: f64,
    /// V_s(t_end) − V_s(0) \[kn\].
    pub dV_final_kn: f64,
    /// n(t_end) − n(0) [rev/s].
    #[serde(rename = "dn_final_rev_per_s")]
    pub dn_final: f64,
    /// (n(t_end) − n(0))/n_MCR [-].
    #[serde(rename = "dn_final_rel_frac")]
    pub dn_final_rel: f64,
    /// max |n − n_ref|/n_MCR [-].
    #[serde(rename = "max_dn_rel_frac")]
    pub max_dn_rel: f64,
    /// Settling time after the set-point change \[s\], against the steady state at the final set
    /// points; `None` if the last sample of the window is still outside the band (or the valve
    /// saturated, or that steady state could not be solved).
    #[serde(rename = "t_settle_s")]
    pub t_settle: Option<f64>,
    /// Scavenge pressure of the steady state at the window's final set points P_s,ss \[Pa\] (the
    /// settling target, MODEL.md §4.5); left out when the steady solver found none.
    #[serde(rename = "P_s_target_pa", skip_serializing_if = "Option::is_none")]
    pub P_s_target: Option<f64>,
    /// Longest time the valve stayed fully open while short of its set point (G_bp < 0.98 G_set),
    /// counted from t_on + 10 s \[s\].
    pub valve_saturated_s: f64,
    /// Right-hand-side evaluations (integrator + finite-difference Jacobians).
    #[serde(rename = "n_rhs_evaluations")]
    pub n_rhs: usize,
    /// Jacobian evaluations.
    #[serde(rename = "n_jacobians")]
    pub n_jac: usize,
    /// Every limit held.
    pub passed: bool,
    /// The limits broken.
    pub violated: Vec<TransientLimit>,
    /// Each limit with value and margin.
    pub limits: Vec<LimitCheck>,
}

/// The part of a run the key figures are taken on.
pub(super) struct Window {
    /// Time of the set-point change the window judges (t_on or t_off) [s].
    pub(super) t_change: f64,
    /// Index of the window's last sample.
    pub(super) last: usize,
    /// Switch-on time [s] (the valve-saturation clock starts at t_on + 10 s).
    pub(super) t_on: f64,
    /// Settling target P_s,ss [Pa].
    pub(super) p_target: Option<f64>,
}

/// The valve counts as fully open within this distance of its stop: the actuator is a first-order
/// lag, so u_v reaches 1 only asymptotically (0.999 is reached 6.9 τ_v after the command saturates).
pub const VALVE_OPEN: f64 = 0.999;

/// Grace time after t_on, and the longest time the valve may stay saturated \[s\] (§4.5).
pub const VALVE_SATURATION_S: f64 = 10.0;

/// Key figures of §4.5 on the 0.1 s grid, on the window from `window.t_change` [s] to the sample
/// index `window.last`. "Final" values are taken at the window's last sample.
///
/// Settling (revised 2026-12-16): the first sample after the last one violating
/// |P_s − P_s,ss| ≤ 0.01 P_s,ss and |G_bp − G_set| ≤ 0.02 β G_nom, minus the set-point change,
/// where P_s,ss is the steady state at the final set points (`window.p_target`) and the flow band
/// is 2 % of the switched-on set point β G_nom (also around 0 after a switch-off). If the window's
/// last sample still violates the band the run is "not settled" (`None`, limit broken).
///
/// Valve saturation: the valve fully open (u_v ≥ [`VALVE_OPEN`]) while G_bp < 0.98 G_set for longer
/// than 10 s after t_on + 10 s breaks `valve_saturated`; the plant cannot deliver the air, which is
/// not a settling failure, so the settling check is then left out.
pub(super) fn key_figures(
    ship: &Ship,
    spec: &ScenarioSpec,
    s: &Series,
    window: &Window,
    p_ref: f64,
    g_on: f64,
    stats: &Stats,
) -> KeyFigures {
    let pl = ship.plant;
    let lim = &pl.limits;
    let n_mcr = pl.engine.n_mcr;
    let (t_change, last) = (window.t_change, window.last);
    let samples: Vec<usize> = (0..=last).filter(|&k| s.t[k] >= t_change - 1e-9).collect();
    let fold = |v: &[f64], init: f64, f: fn(f64, f64) -> f64| {
        samples.iter().fold(init, |a, &k| f(a, v[k]))
    };
    let p_min = fold(&s.p_s, f64::INFINITY, f64::min);
    let p_max = fold(&s.p_s, f64::NEG_INFINITY, f64::max);
    let afr_min = fold(&s.afr, f64::INFINITY, f64::min);
    let w_peak = fold(&s.w_as, 0.0, f64::max);
    let max_dn = samples
        .iter()
        .map(|&k| (s.n[k] - s.n_ref[k]).abs() / n_mcr)
        .fold(0.0, f64::max);
    let saturated = valve_saturated_s(s, &samples, window.t_on);
    let valve = check(
        TransientLimit::ValveSaturated,
        saturated,
        VALVE_SATURATION_S,
        false,
    );
    let flow_band = 0.02 * g_on;
    let t_settle = window.p_target.and_then(|p_ss| {
        let violates = |k: usize| {
            (s.p_s[k] - p_ss).abs() > 0.01 * p_ss || (s.g_bp[k] - s.g_set[k]).abs() > flow_band
        };
        match samples.iter().rev().find(|&&k| violates(k)).copied() {
            None => Some(0.0),
            Some(k) if k < last => Some(s.t[k + 1] - t_change),
            Some(_) => None,
        }
    });
    let dip = p_ref - p_min;
    let mut limits = vec![
        check(TransientLimit::ScavengeDip, dip, lim.dps_max_tr, false),
        check(
            TransientLimit::AfrMinTransient,
            afr_min,
            lim.afr_min_tr,
            true,
        ),
        check(TransientLimit::SpeedDeviation, max_dn, lim.dn_max_tr, false),
    ];
    let t_settle = if valve.passed {
        // Never settled: the value is the whole window (a lower bound), and the check fails.
        let mut settle = check(
            TransientLimit::SettlingTime,
            t_settle.unwrap_or(s.t[last] - t_change),
            lim.t_settle_max,
            false,
        );
        settle.passed &= t_settle.is_some();
        settle.measured = t_settle.is_some();
        limits.push(settle);
        t_settle
    } else {
        None
    };
    limits.push(valve);
    let violated: Vec<TransientLimit> = limits
        .iter()
        .filter(|l| !l.passed)
        .map(|l| l.name)
        .collect();
    KeyFigures {
        scenario: spec.name.clone(),
        P_s_min: p_min,
        P_s_max: p_max,
        P_s_dip: dip,
        AFR_min: afr_min,
        W_as_peak: w_peak,
        dV_final_kn: mps_to_kn(s.v_s[last] - s.v_s[0]),
        dn_final: s.n[last] - s.n[0],
        dn_final_rel: (s.n[last] - s.n[0]) / n_mcr,
        max_dn_rel: max_dn,
        t_settle,
        P_s_target: window.p_target,
        valve_saturated_s: saturated,
        n_rhs: stats.n_rhs + stats.n_rhs_jac,
        n_jac: stats.n_jac,
        passed: violated.is_empty(),
        violated,
        limits,
    }
}

/// A limit check: `at_least` limits hold when value ≥ limit, the others when value ≤ limit.
/// Longest stretch of `samples` with the valve fully open (u_v ≥ [`VALVE_OPEN`]) while
/// G_bp < 0.98 G_set, counted from t_on + [`VALVE_SATURATION_S`] [s] (MODEL.md §4.5).
fn valve_saturated_s(s: &Series, samples: &[usize], t_on: f64) -> f64 {
    let mut saturated = 0.0_f64;
    let mut since: Option<f64> = None;
    for &k in samples {
        let short = s.t[k] >= t_on + VALVE_SATURATION_S - 1e-9
            && s.g_set[k] > 0.0
            && s.u_v[k] >= VALVE_OPEN
            && s.g_bp[k] < 0.98 * s.g_set[k];
        if short {
            let t0 = *since.get_or_insert(s.t[k]);
            saturated = saturated.max(s.t[k] - t0);
        } else {
            since = None;
        }
    }
    saturated
}

fn check(name: TransientLimit, value: f64, limit: f64, at_least: bool) -> LimitCheck {
    let margin = if at_least {
        value - limit
    } else {
        limit - value
    };
    LimitCheck {
        name,
        value,
        limit,
        margin,
        unit: name.unit(),
        passed: margin >= 0.0,
        measured: true,
    }
}

/// A value of limit `l` in the units a designer reads: pressures in bar, the speed deviation in
/// % of n_MCR, times in s, the air–fuel ratio bare.
fn shown(l: TransientLimit, v: f64) -> String {
    match l {
        TransientLimit::ScavengeDip => format!("{:.4} bar", v / 1e5),
        TransientLimit::AfrMinTransient => format!("{v:.2}"),
        TransientLimit::SpeedDeviation => format!("{:.3} % n_MCR", 100.0 * v),
        TransientLimit::SettlingTime | TransientLimit::ValveSaturated => format!("{v:.1} s"),
    }
}

/// The key figures as a readable block for the terminal, in bar, kW, kn and % of n_MCR (the
/// JSON output keeps SI).
pub fn figures_text(f: &KeyFigures) -> String {
    let mut s = format!(
        "scenario {}: {}\n",
        f.scenario,
        if f.passed {
            "passed".to_string()
        } else {
            format!("FAILED ({})", TransientLimit::names(&f.violated).join(", "))
        }
    );
    s.push_str(&format!(
        "  P_s min {:.4} bar (dip {:.4} bar), P_s max {:.4} bar, AFR min {:.2}, W_as peak {:.1} kW\n",
        f.P_s_min / 1e5,
        f.P_s_dip / 1e5,
        f.P_s_max / 1e5,
        f.AFR_min,
        f.W_as_peak / 1e3
    ));
    s.push_str(&format!(
        "  dV final {:+.4} kn, dn final {:+.4} 1/min ({:+.3} % n_MCR), max |n - n_ref| {:.3} % n_MCR, settling {}\n",
        f.dV_final_kn,
        60.0 * f.dn_final,
        100.0 * f.dn_final_rel,
        100.0 * f.max_dn_rel,
        f.t_settle.map_or("not settled".to_string(), |t| format!("{t:.1} s"))
    ));
    s.push_str(&format!(
        "  {:<20} {:>14} {:>14} {:>14}\n",
        "limit", "value", "limit", "margin"
    ));
    for l in &f.limits {
        let (value, limit, margin) = if !l.measured {
            // The window ended outside the band: there is no settling time to print.
            (
                "not settled".to_string(),
                shown(l.name, l.limit),
                "-".to_string(),
            )
        } else {
            (
                shown(l.name, l.value),
                shown(l.name, l.limit),
                shown(l.name, l.margin),
            )
        };
        s.push_str(&format!(
            "  {:<20} {value:>14} {limit:>14} {margin:>14} {}\n",
            l.name,
            if l.passed { "ok" } else { "VIOLATED" }
        ));
    }
    s.push_str(&format!(
        "  work: {} RHS evaluations, {} Jacobians\n",
        f.n_rhs, f.n_jac
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A settling time that was never reached is no number in JSON: `value` and `margin` are
    /// null and the window it exceeds is `value_at_least`; a measured one is given as it is.
    #[test]
    fn an_unmeasured_settling_time_is_null_in_json_with_its_lower_bound() {
        let mut c = check(TransientLimit::SettlingTime, 280.0, 180.0, false);
        let measured = serde_json::to_value(&c).unwrap();
        assert_eq!(measured["value"], 280.0);
        assert_eq!(measured["margin"], -100.0);
        assert!(measured.get("value_at_least").is_none());
        c.measured = false;
        c.passed = false;
        let v = serde_json::to_value(&c).unwrap();
        assert!(v["value"].is_null() && v["margin"].is_null(), "{v}");
        assert_eq!(v["value_at_least"], 280.0);
        assert_eq!(
            (v["limit"].as_f64(), v["unit"].as_str()),
            (Some(180.0), Some("s"))
        );
        assert_eq!(
            (v["name"].as_str(), v["passed"].as_bool()),
            (Some("settling_time"), Some(false))
        );
    }
}
