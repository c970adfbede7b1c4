//! The propeller pitch ratio P/D that puts a stated design point on the MCR propeller curve
//! (MODEL.md §1.13): at the design ship speed the propeller–hull balance (§1.12 step 1) turns the
//! engine at n = n_MCR (L/100)^(1/3), the propeller-curve speed of load L %. One equation in one
//! unknown, solved by Brent on the Wageningen B-series range of P/D, then checked: the advance
//! ratio at every speed of the operating profile must stay inside the study's validity limit.

use serde::Serialize;

use crate::model::propeller::PD_RANGE;
use crate::params::{LoadingCondition, Plant};
use crate::plant::steady::{propeller_balance, Mode};
use crate::plant::Ship;
use crate::profile::Profile;
use crate::solve::scalar::brent;
use crate::study::plausibility::{
    mcr_propeller_speed, HEAVY_RUNNING_TOLERANCE, MAX_LIGHT_RUNNING_MARGIN,
};
use crate::units::kn_to_mps;

/// Accepted design-point loads [% MCR]: where a propeller curve is specified.
pub const DESIGN_LOAD_PCT: (f64, f64) = (30.0, 110.0);
/// Accepted design-point speeds \[kn\]: the resistance methods' own ranges are checked later.
pub const DESIGN_SPEED_KN: (f64, f64) = (3.0, 30.0);

/// `--design-point CONDITION:SPEED_KN:PCT_MCR`.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignPoint {
    /// Loading condition of the study.
    pub condition: String,
    /// Ship speed \[kn\].
    pub speed_kn: f64,
    /// Engine load on the MCR propeller curve [% MCR].
    pub load_pct: f64,
}

/// Parses `CONDITION:SPEED_KN:PCT_MCR` (e.g. `laden:13:75`), with the allowed ranges in the error.
pub fn parse_design_point(spec: &str) -> Result<DesignPoint, String> {
    let allowed = format!(
        "--design-point {}: allowed: CONDITION:SPEED_KN:PCT_MCR with {}–{} kn and {}–{} % MCR (e.g. laden:13:75)",
        crate::outdir::atomic::clip(spec),
        DESIGN_SPEED_KN.0,
        DESIGN_SPEED_KN.1,
        DESIGN_LOAD_PCT.0,
        DESIGN_LOAD_PCT.1
    );
    let parts: Vec<&str> = spec.split(':').collect();
    let [cond, v, l] = parts[..] else {
        return Err(allowed);
    };
    let (Ok(speed_kn), Ok(load_pct)) = (v.trim().parse::<f64>(), l.trim().parse::<f64>()) else {
        return Err(allowed);
    };
    let inside = |x: f64, r: (f64, f64)| x.is_finite() && (r.0..=r.1).contains(&x);
    if cond.trim().is_empty()
        || !inside(speed_kn, DESIGN_SPEED_KN)
        || !inside(load_pct, DESIGN_LOAD_PCT)
    {
        return Err(allowed);
    }
    Ok(DesignPoint {
        condition: cond.trim().to_string(),
        speed_kn,
        load_pct,
    })
}

/// Advance ratio of one profile speed with the fitted pitch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileAdvance {
    /// Profile condition.
    pub condition: String,
    /// Ship speed \[kn\].
    pub speed_kn: f64,
    /// Advance ratio J [-].
    pub j: f64,
}

/// The fitted pitch ratio and the design point it reproduces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchFit {
    /// The design point, as given (`CONDITION:SPEED_KN:PCT_MCR`).
    pub design_point: String,
    /// Pitch ratio of the input study [-].
    pub start: f64,
    /// Fitted pitch ratio [-].
    pub value: f64,
    /// Propeller-curve engine speed of the design load \[rpm\].
    pub target_rpm: f64,
    /// Engine speed at the design ship speed with the fitted pitch \[rpm\].
    pub rpm: f64,
    /// Brake power there, 2π n Q_p/η_s \[kW\].
    pub power_kw: f64,
    /// That power in per cent of MCR (equal to the design load when the hull's power demand at
    /// that speed matches the propeller curve) [%].
    pub power_pct_mcr: f64,
    /// Advance ratio at the design point [-].
    pub j: f64,
    /// Advance ratio at every profile speed.
    pub profile: Vec<ProfileAdvance>,
    /// Validity limit of the advance ratio checked (`[limits] max_advance_ratio`) [-].
    pub j_max: f64,
}

/// Engine speed [rev/s] of the propeller–hull balance at `v` [m/s] in `cond` with pitch `pd`.
fn balance_speed(plant: &Plant, cond: &LoadingCondition, pd: f64, v: f64) -> Result<f64, String> {
    let mut p = plant.clone();
    p.propeller.pitch_ratio = pd;
    let ship = Ship::with_condition(&p, cond).map_err(|e| e.to_string())?;
    propeller_balance(&ship, Mode::ShipSpeed(v), 0.0)
        .map(|(n, _)| n)
        .map_err(|e| e.to_string())
}

/// Fits P/D for the design point `dp` on `plant` (its rating already calibrated) and checks the
/// advance ratio at the speeds of `profile` against `j_max` (module docs).
pub fn fit_pitch(
    plant: &Plant,
    dp: &DesignPoint,
    profile: Option<&Profile>,
    j_max: f64,
) -> Result<PitchFit, String> {
    let cond = plant.condition(&dp.condition).ok_or_else(|| {
        let known: Vec<&str> = plant.conditions.iter().map(|c| c.name.as_str()).collect();
        format!(
            "--design-point: unknown condition `{}` (the study defines: {})",
            dp.condition,
            known.join(", ")
        )
    })?;
    let e = &plant.engine;
    let target = e.n_mcr * (dp.load_pct / 100.0).cbrt();
    let v = kn_to_mps(dp.speed_kn);
    // Engine speed falls as the pitch rises; a failed balance at a trial pitch counts as too
    // slow (high pitch) or too fast (low pitch) by the end it is nearest.
    let f = |pd: f64| match balance_speed(plant, cond, pd, v) {
        Ok(n) => n - target,
        Err(_) if pd > 0.5 * (PD_RANGE.0 + PD_RANGE.1) => -target,
        Err(_) => target,
    };
    let (lo, hi) = PD_RANGE;
    if f(lo) < 0.0 || f(hi) > 0.0 {
        return Err(format!(
            "--design-point {}:{}:{}: no Wageningen B-series pitch ratio in [{lo}, {hi}] turns the propeller at {:.2} rpm at {} kn",
            dp.condition,
            dp.speed_kn,
            dp.load_pct,
            target * 60.0,
            dp.speed_kn
        ));
    }
    let pd = brent(f, lo, hi, 1e-13).map_err(|e| format!("pitch ratio: {e}"))?;
    let mut fitted = plant.clone();
    fitted.propeller.pitch_ratio = pd;
    let ship = Ship::with_condition(&fitted, cond).map_err(|e| e.to_string())?;
    let (n, _) = propeller_balance(&ship, Mode::ShipSpeed(v), 0.0).map_err(|e| e.to_string())?;
    let hp = ship.hull_propeller(n, v, 0.0);
    let p_b = 2.0 * std::f64::consts::PI * n * hp.q_p / fitted.propeller.eta_s;
    let mut advance = Vec::new();
    for pc in profile.map_or(&[][..], |p| &p.conditions[..]) {
        let ship = Ship::with_condition(&fitted, &pc.condition).map_err(|e| e.to_string())?;
        for bin in &pc.bins {
            let (n, _) =
                propeller_balance(&ship, Mode::ShipSpeed(bin.speed), 0.0).map_err(|e| {
                    format!(
                        "pitch ratio {pd:.4}: profile {} {} kn: {e}",
                        pc.name, bin.speed_kn
                    )
                })?;
            let j = ship.hull_propeller(n, bin.speed, 0.0).j;
            if !(0.0..=j_max).contains(&j) {
                return Err(format!(
                    "pitch ratio {pd:.4}: profile {} {} kn sails at J = {j:.4}, outside the B-series validity 0 ≤ J ≤ {j_max} ([limits] max_advance_ratio)",
                    pc.name, bin.speed_kn
                ));
            }
            advance.push(ProfileAdvance {
                condition: pc.name.clone(),
                speed_kn: bin.speed_kn,
                j,
            });
        }
    }
    Ok(PitchFit {
        design_point: format!("{}:{}:{}", dp.condition, dp.speed_kn, dp.load_pct),
        start: plant.propeller.pitch_ratio,
        value: pd,
        target_rpm: target * 60.0,
        rpm: n * 60.0,
        power_kw: p_b / 1e3,
        power_pct_mcr: 100.0 * p_b / e.p_mcr,
        j: hp.j,
        profile: advance,
        j_max,
    })
}

/// n*/n_MCR of every condition of `plant` with pitch `pd`: where its calm-water propeller curve
/// absorbs P_MCR (MODEL.md §4.6 check 2), by condition name; `None` where no speed does.
fn mcr_speed_fractions(plant: &Plant, pd: f64) -> Vec<(String, Option<f64>)> {
    let mut p = plant.clone();
    p.propeller.pitch_ratio = pd;
    p.conditions
        .iter()
        .map(|c| {
            let n = Ship::with_condition(&p, c)
                .ok()
                .and_then(|s| mcr_propeller_speed(&s));
            (c.name.clone(), n.map(|n| n / p.engine.n_mcr))
        })
        .collect()
}

/// Whether n*/n_MCR `x` is inside the study's MCR margin (MODEL.md §4.6 check 2).
fn inside_margin(x: Option<f64>) -> bool {
    x.is_some_and(|x| (1.0 - HEAVY_RUNNING_TOLERANCE..=1.0 + MAX_LIGHT_RUNNING_MARGIN).contains(&x))
}

/// Refuses the fitted pitch `pd` of design point `dp` if with it a condition's calm-water
/// propeller curve absorbs P_MCR outside 0.99–1.15 n_MCR (the study would not load, MODEL.md
/// §4.6 check 2), naming the condition, where it absorbs P_MCR and the design-point loads at
/// the same speed that keep every condition inside (the loads 30–110 % MCR scanned in 1 %
/// steps: a higher load at the same speed asks for a faster propeller, so a lower pitch and a
/// lighter propeller curve).
pub fn check_mcr_margin(plant: &Plant, dp: &DesignPoint, pd: f64) -> Result<(), String> {
    let fractions = mcr_speed_fractions(plant, pd);
    let Some((cond, x)) = fractions.iter().find(|(_, x)| !inside_margin(*x)) else {
        return Ok(());
    };
    let heavy = x.is_none_or(|x| x < 1.0);
    let state = match x {
        Some(x) if heavy => format!("absorbs P_MCR at {:.1} % n_MCR (heavy running)", 100.0 * x),
        Some(x) => format!("absorbs P_MCR at {:.1} % n_MCR (too light)", 100.0 * x),
        None => "absorbs P_MCR at no propeller speed".to_string(),
    };
    // The loads at this speed whose pitch keeps every condition inside the margin.
    let ok = |load: f64| {
        let trial = DesignPoint {
            load_pct: load,
            ..dp.clone()
        };
        fit_pitch(plant, &trial, None, f64::INFINITY).is_ok_and(|p| {
            mcr_speed_fractions(plant, p.value)
                .iter()
                .all(|(_, x)| inside_margin(*x))
        })
    };
    let (lo, hi) = DESIGN_LOAD_PCT;
    let grid: Vec<f64> = (0..=80)
        .map(|i| lo + (hi - lo) * f64::from(i) / 80.0)
        .collect();
    let good: Vec<f64> = grid.iter().copied().filter(|&l| ok(l)).collect();
    let hint = match (good.first(), good.last()) {
        (Some(a), Some(b)) => format!(
            "at {} kn a design load of {a:.0}–{b:.0} % MCR keeps every condition inside; or change the speed",
            dp.speed_kn
        ),
        _ => format!(
            "no design load of {lo:.0}–{hi:.0} % MCR at {} kn does: give another speed or condition",
            dp.speed_kn
        ),
    };
    Err(format!(
        "--design-point {}:{}:{}: its pitch ratio {pd:.4} would make the calibrated study \
         unloadable: condition {cond:?}'s calm-water propeller curve {state}, and the study \
         needs P_MCR absorbed at 99–115 % n_MCR (MODEL.md §4.6); {hint}",
        dp.condition, dp.speed_kn, dp.load_pct
    ))
}
