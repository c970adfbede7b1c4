//! The EEXI/EEDI credit of an ALS design (MEPC.1/Circ.815, Annex, Appendix 1 "Air lubrication
//! system (category B-1)", extended to the EEXI by MEPC.1/Circ.896; attained index by
//! MEPC.350(78) / MEPC.364(79), [`crate::eexi`]).
//!
//! 1. Reference speed V_ref: the speed at which the ship without the ALS needs
//!    P_ME = 75 % MCR (MEPC.364(79) §2.2.2) in the capacity condition (the study's
//!    `eexi_condition`, by default its deepest draft), calm water, no resistance margin: the
//!    β = 0 steady point (MODEL.md §1.12, mode V) solved for P_B(V) = 0.75 P_MCR by Brent's
//!    method over the speeds the condition's resistance covers.
//! 2. The ALS point at V_ref: the design run by the study's operating policy in a one-bin
//!    profile at V_ref ([`crate::evaluate`], the same equations as every profile bin); if the
//!    policy keeps the ALS off there (a limit breaks, or it saves no fuel), the credit is 0.
//! 3. The power terms of Circ.815 App. 1 (1), P_eff = P_PeffAL − P_AEeffAL (SFC_AE C_F,AE) /
//!    (SFC_ME C_F,ME):
//!    * P_PeffAL: the reduction of main-engine (propulsion) power, P_B,base − P_B,ALS;
//!    * the guidance's blower term for the bleed concept. The guidance assumes blowers driven
//!      by auxiliary power; here the air is compressed by the engine's turbocharger, which the
//!      engine pays with fuel (a lower scavenge pressure and efficiency at the same P_B), and by
//!      the assist motor, which the gensets feed. Both are the blower's equivalent: the bleed
//!      term P_bleed = G_f,ALS / SFC_ME − P_B,ALS, the main-engine power whose fuel at the
//!      reference SFC equals the extra fuel the bleed costs, is subtracted from P_PeffAL, and
//!      P_AEeffAL = G_gen / SFC_AE is the electric power the gensets deliver to the assist (the
//!      modelled power at V_ref: the guidance's 75 % of the blower rating is for a blower whose
//!      rating is its operating point, and is shown for comparison as 75 % of the assist's
//!      electric rating).
//!
//!    So P_eff = P_PeffAL − P_bleed − P_AEeffAL (SFC_AE C_F) / (SFC_ME C_F), and
//!    P_eff SFC_ME = G_f,base − G_f,ALS − G_gen: the credit is the modelled fuel saving at V_ref
//!    (MODEL.md §4.2, s G_f,base), expressed as main-engine power.
//! 4. SFC_ME is the model's SFOC of the baseline at V_ref (the guidelines take it from the NOx
//!    technical file at 75 % MCR), SFC_AE the study's genset SFOC (the guidelines: at 50 % of
//!    the auxiliary engines' MCR), C_F the study's carbon factor for both, P_AE by §2.2.5.6,
//!    capacity by §2.2.3, every correction factor 1, f_eff = 1 (Circ.815 App. 1 §2.1).
//!
//! Circ.815 App. 1 §2.1.1 asks for P_eff in the fully loaded and in the sea-trial condition;
//! the sea trial is taken in the study's condition of shallowest draft (other than the capacity
//! condition) and reported beside the capacity one, whose P_eff enters the index.

use std::path::PathBuf;

use serde::Serialize;

use crate::design::Design;
use crate::eexi::{self, IndexTerms};
use crate::evaluate::{evaluate, BinResult};
use crate::model::assist::AssistLaw;
use crate::model::hull::speed_range;
use crate::params::{LoadingCondition, Plant};
use crate::plant::steady::{solve_point, Mode, PointRequest};
use crate::plant::Ship;
use crate::profile::{Profile, ProfileCondition, SpeedBin};
use crate::solve::scalar::brent;
use crate::study::{Policy, Regulation, Study};
use crate::units::{mps_to_kn, G_PER_KWH_PER_KG_PER_J, W_PER_KW};

/// Share of the MCR at the reference point (MEPC.364(79) §2.2.5.1).
pub const REFERENCE_LOAD: f64 = 0.75;
/// Relative tolerance of the reference speed: P_B(V_ref) = 0.75 P_MCR to about 1e-10.
const V_REF_RTOL: f64 = 1e-11;

/// Why no credit could be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CreditError {
    /// No speed in the condition's resistance range needs 75 % MCR, or a point failed.
    #[error("no reference speed in condition {condition}: {reason}")]
    ReferenceSpeed {
        /// The condition.
        condition: String,
        /// Why.
        reason: String,
    },
    /// The study has no such condition.
    #[error("the study has no condition {0}")]
    Condition(String),
}

/// The EEXI/EEDI credit of one design in one condition (module doc for the equations). Powers
/// in kW, SFC in g/kWh, indices in g CO₂/(t·nm).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EexiCredit {
    /// Condition of the reference point.
    pub condition: String,
    /// Reference speed V_ref \[kn\].
    pub v_ref_kn: f64,
    /// P_ME = 75 % MCR \[kW\].
    pub p_me_kw: f64,
    /// SFC_ME: the baseline's SFOC at V_ref [g/kWh].
    pub sfc_me_g_per_kwh: f64,
    /// P_AE \[kW\] (§2.2.5.6).
    pub p_ae_kw: f64,
    /// SFC_AE: the genset SFOC [g/kWh].
    pub sfc_ae_g_per_kwh: f64,
    /// C_F of main and auxiliary fuel [t CO₂/t].
    #[serde(rename = "carbon_factor_t_co2_per_t")]
    pub carbon_factor: f64,
    /// Capacity \[t\] (§2.2.3).
    pub capacity_t: f64,
    /// Whether the policy runs the ALS at V_ref.
    pub als_on: bool,
    /// Bleed fraction of the ALS point [-].
    #[serde(rename = "beta_frac")]
    pub beta: f64,
    /// Main-engine power with the ALS at V_ref \[kW\] (P_ME when the ALS is off).
    pub p_b_als_kw: f64,
    /// P_PeffAL: propulsion (main-engine) power reduction \[kW\].
    pub propulsion_reduction_kw: f64,
    /// P_bleed: the extra main-engine fuel of the bleed as main-engine power at SFC_ME \[kW\].
    pub bleed_equivalent_kw: f64,
    /// P_AEeffAL: the electric power the gensets deliver to the assist \[kW\].
    pub auxiliary_kw: f64,
    /// 75 % of the assist's electric rating W_as,max/η_el, the guidance's default blower term,
    /// for comparison \[kW\].
    pub auxiliary_75_percent_rating_kw: f64,
    /// P_eff \[kW\].
    pub p_eff_kw: f64,
    /// Attained index without the ALS [g CO₂/(t·nm)].
    #[serde(rename = "attained_without_g_per_t_nm")]
    pub attained_without: f64,
    /// Attained index with the ALS [g CO₂/(t·nm)].
    #[serde(rename = "attained_with_g_per_t_nm")]
    pub attained_with: f64,
    /// Reduction of the attained index by the ALS [%].
    pub reduction_percent: f64,
    /// EEDI reference line value [g CO₂/(t·nm)].
    #[serde(rename = "reference_line_g_per_t_nm")]
    pub reference_line: f64,
    /// EEXI reduction factor Y [%]; `None` below the regulation's smallest size.
    pub required_reduction_percent: Option<f64>,
    /// Required EEXI [g CO₂/(t·nm)]; `None` where no reduction factor applies.
    #[serde(rename = "required_g_per_t_nm")]
    pub required: Option<f64>,
    /// The bin of the ALS point (for its reason when off).
    #[serde(skip)]
    pub bin: BinResult,
}

/// The credit of a design in the capacity condition and in the sea-trial condition.
#[derive(Debug, Clone, PartialEq)]
pub struct EexiReport {
    /// In the capacity (fully loaded) condition: the credit that enters the index.
    pub capacity: Result<EexiCredit, CreditError>,
    /// In the sea-trial condition; `None` when the study has only one condition.
    pub sea_trial: Option<Result<EexiCredit, CreditError>>,
}

/// The study condition named `name`.
fn condition<'a>(plant: &'a Plant, name: &str) -> Result<&'a LoadingCondition, CreditError> {
    plant
        .conditions
        .iter()
        .find(|c| c.name == name)
        .ok_or_else(|| CreditError::Condition(name.to_string()))
}

/// The baseline brake power P_B [W] at ship speed `v` [m/s] in `cond` (β = 0, no assist).
fn baseline_power(plant: &Plant, cond: &LoadingCondition, v: f64) -> Result<f64, String> {
    let ship = Ship::with_condition(plant, cond).map_err(|e| e.to_string())?;
    let req = PointRequest {
        mode: Mode::ShipSpeed(v),
        beta: 0.0,
        law: AssistLaw::None,
    };
    solve_point(&ship, &req, None, None)
        .map(|p| p.P_B)
        .map_err(|e| e.to_string())
}

/// Steps of the scan for the bracket of the reference speed over the resistance's speeds.
const SCAN_STEPS: usize = 22;

/// The reference speed V_ref [m/s] of `cond`: P_B(V_ref) = 0.75 P_MCR without the ALS. The
/// speeds the condition's resistance covers are scanned upwards in `SCAN_STEPS` steps for the
/// first step across 75 % MCR (points beyond it, which may leave the engine envelope, are not
/// needed), and Brent's method solves within that step.
pub fn reference_speed(plant: &Plant, cond: &LoadingCondition) -> Result<f64, CreditError> {
    let target = REFERENCE_LOAD * plant.engine.p_mcr;
    let (lo, hi) = speed_range(cond);
    let err = |reason: String| CreditError::ReferenceSpeed {
        condition: cond.name.clone(),
        reason,
    };
    let excess = |v: f64| baseline_power(plant, cond, v).map(|p| p - target);
    let mut below = (lo, excess(lo).map_err(&err)?);
    if below.1 >= 0.0 {
        return Err(err(format!(
            "75 % MCR is exceeded already at the lowest speed, {:.2} kn",
            mps_to_kn(lo)
        )));
    }
    for k in 1..=SCAN_STEPS {
        let v = lo + (hi - lo) * k as f64 / SCAN_STEPS as f64;
        let f = excess(v).map_err(|e| err(format!("at {:.2} kn: {e}", mps_to_kn(v))))?;
        if f >= 0.0 {
            let root = brent(|x| excess(x).unwrap_or(f64::NAN), below.0, v, V_REF_RTOL);
            return root.map_err(|e| err(e.to_string()));
        }
        below = (v, f);
    }
    Err(err(format!(
        "75 % MCR is not reached up to {:.2} kn, the highest speed of the resistance",
        mps_to_kn(hi)
    )))
}

/// A profile of one bin: `cond` at `speed` [m/s], one hour, no resistance margin.
fn one_bin(cond: &LoadingCondition, speed: f64) -> Profile {
    Profile {
        name: format!("eexi reference point, {}", cond.name),
        path: PathBuf::new(),
        description: String::new(),
        conditions: vec![ProfileCondition {
            name: cond.name.clone(),
            condition: cond.clone(),
            bins: vec![SpeedBin {
                speed,
                speed_kn: mps_to_kn(speed),
                hours: 1.0,
                resistance_margin: 0.0,
            }],
        }],
    }
}

/// The credit of `design` run by `policy` at ship speed `speed` [m/s] in the condition `name`
/// of `study` (module doc, steps 2–4), for the ship of `reg`.
pub fn credit_at(
    study: &Study,
    reg: &Regulation,
    design: &Design,
    policy: Policy,
    name: &str,
    speed: f64,
) -> Result<EexiCredit, CreditError> {
    let plant = &study.plant;
    let cond = condition(plant, name)?;
    let eval = evaluate(plant, &one_bin(cond, speed), design, policy);
    let bin = eval
        .bins
        .into_iter()
        .next()
        .ok_or_else(|| CreditError::Condition(name.into()))?;
    let base = bin
        .baseline
        .clone()
        .map_err(|e| CreditError::ReferenceSpeed {
            condition: name.to_string(),
            reason: e.to_string(),
        })?;
    let sfc_me = base.G_f / base.P_B;
    let sfc_ae = plant.assist.sfoc_gen;
    let (p_b_als, g_f_als, g_gen) = match (&bin.als, bin.als_on) {
        (Some(Ok(p)), true) => (p.P_B, p.G_f, p.G_gen),
        _ => (base.P_B, base.G_f, 0.0),
    };
    let propulsion = base.P_B - p_b_als;
    let bleed = g_f_als / sfc_me - p_b_als;
    let auxiliary = g_gen / sfc_ae;
    // One fuel for main engine and gensets, so C_F,AE / C_F,ME = 1.
    let p_eff = propulsion - bleed - auxiliary * sfc_ae / sfc_me;
    let p_me = REFERENCE_LOAD * plant.engine.p_mcr;
    let terms = IndexTerms {
        p_me,
        sfc_me,
        p_ae: eexi::auxiliary_power(plant.engine.p_mcr),
        sfc_ae,
        c_f: study.fuel.carbon_factor,
        p_eff: 0.0,
        capacity_t: eexi::capacity_t(reg.ship_type, reg.deadweight_t),
        v_ref: speed,
    };
    let without = eexi::attained(&terms);
    let with = eexi::attained(&IndexTerms { p_eff, ..terms });
    let kw = |w: f64| w / W_PER_KW;
    let g_kwh = |s: f64| s * G_PER_KWH_PER_KG_PER_J;
    Ok(EexiCredit {
        condition: name.to_string(),
        v_ref_kn: mps_to_kn(speed),
        p_me_kw: kw(p_me),
        sfc_me_g_per_kwh: g_kwh(sfc_me),
        p_ae_kw: kw(terms.p_ae),
        sfc_ae_g_per_kwh: g_kwh(sfc_ae),
        carbon_factor: terms.c_f,
        capacity_t: terms.capacity_t,
        als_on: bin.als_on,
        beta: bin.beta,
        p_b_als_kw: kw(p_b_als),
        propulsion_reduction_kw: kw(propulsion),
        bleed_equivalent_kw: kw(bleed),
        auxiliary_kw: kw(auxiliary),
        auxiliary_75_percent_rating_kw: kw(
            REFERENCE_LOAD * design.assist_rating_w / plant.assist.eta_el
        ),
        p_eff_kw: kw(p_eff),
        attained_without: without,
        attained_with: with,
        reduction_percent: 100.0 * (1.0 - with / without),
        reference_line: eexi::reference_line(reg.ship_type, reg.deadweight_t),
        required_reduction_percent: eexi::reduction_factor_percent(reg.ship_type, reg.deadweight_t),
        required: eexi::required(reg.ship_type, reg.deadweight_t),
        bin,
    })
}

/// The credit of `design` at the reference speed of the condition `name`.
fn credit_in(
    study: &Study,
    reg: &Regulation,
    design: &Design,
    policy: Policy,
    name: &str,
) -> Result<EexiCredit, CreditError> {
    let v_ref = reference_speed(&study.plant, condition(&study.plant, name)?)?;
    credit_at(study, reg, design, policy, name, v_ref)
}

/// The EEXI/EEDI credit of `design` run by `policy`: at the reference speed of the capacity
/// condition (`reg.eexi_condition`) and of the sea-trial condition (the shallowest draft of the
/// others; module doc).
pub fn credit(study: &Study, reg: &Regulation, design: &Design, policy: Policy) -> EexiReport {
    let sea_trial = study
        .plant
        .conditions
        .iter()
        .filter(|c| c.name != reg.eexi_condition)
        .min_by(|a, b| a.draft.total_cmp(&b.draft))
        .map(|c| credit_in(study, reg, design, policy, &c.name));
    EexiReport {
        capacity: credit_in(study, reg, design, policy, &reg.eexi_condition),
        sea_trial,
    }
}
