//! The derived values of a new study: the Holtrop–Mennen particulars of each loading condition
//! from early-design relations, the main engine scaled from the reference engine, and the pitch
//! ratio solved on the plant's own propeller curve (MODEL.md §1.4.4, §1.7, §4.6).
//!
//! Sources of the relations: H. Schneekluth, V. Bertram, "Ship Design for Efficiency and
//! Economy", 2nd ed., Butterworth-Heinemann 1998 (ch. 2: C_M by Kerlen 1970, C_WP, lcb);
//! Holtrop & Mennen (1982) for the wetted surface HM82 (11), the half angle of entrance HM82 (12),
//! the appendage form factors and the wake, thrust deduction and η_R HM82 (23)–(25); DNV Rules for
//! Ships Pt. 3 Ch. 3 Sec. 2 for the minimum rudder area; H. Kracht (1978), "Design of bulbous
//! bows", SNAME Trans. 86, for the bulb area ratio.

use std::fmt;

use crate::cii::ShipType;
use crate::model::engine::friction_mep;
use crate::model::propeller::{BSeries, PD_RANGE};
use crate::model::resistance::holtrop_mennen::{
    self as hm, entrance_angle_estimate, wetted_surface_estimate, HmHull, Variant,
};
use crate::model::resistance::Method;
use crate::params::{Engine, LoadingCondition, Plant};
use crate::plant::Ship;
use crate::solve::scalar::brent;
use crate::study::input::format_number;
use crate::study::plausibility::{at_speed, mcr_propeller_speed};
use crate::study::Study;
use crate::units::kn_to_mps;

use super::{Draft, Particulars};

/// L_WL/L_pp laden: 1.02, the waterline reaching past the forward perpendicular onto the bulb
/// of a full form at its design draft (Schneekluth & Bertram, L_WL ≈ 1.01–1.03 L_pp).
pub const LWL_PER_LPP_LADEN: f64 = 1.02;
/// L_WL/L_pp in ballast: 1.0, the trimmed ballast waterline ending near the perpendiculars.
pub const LWL_PER_LPP_BALLAST: f64 = 1.0;
/// Kracht's bulb area ratio C_ABT = A_BT/A_M: 0.08, mid-range of his systematic bulbs
/// (0.064–0.122).
pub const BULB_AREA_RATIO: f64 = 0.08;
/// Height of the bulb area's centre above the keel, per T_F: 0.4, as the HM82 worked example
/// (h_B 4 m at T_F 10 m), below the method's limit 0.6 T_F.
pub const BULB_HEIGHT_PER_TF: f64 = 0.4;
/// Equivalent appendage form factor 1 + k₂: 1.4, HM82's 1.3–1.5 for a rudder behind the stern.
pub const APPENDAGE_FORM_FACTOR: f64 = 1.4;
/// Lowest and highest speed of the P19 fit of each condition, per design speed: the range of
/// every profile bin and scenario.
pub const FIT_RANGE_PER_DESIGN: (f64, f64) = (0.5, 1.15);
/// Blade area ratio A_E/A_0: the reference study's B4-55 (no cavitation check by Keller's
/// formula: an early-design choice, stated as such).
pub const EXPANDED_AREA_RATIO: f64 = 0.55;
/// Height of the superstructure's transverse area above the deck, as a height over the full
/// beam \[m\]: the reference study's A_T (450 m² laden at B 32.26 m, T 13 m, D ≈ 18 m).
pub const SUPERSTRUCTURE_HEIGHT_M: f64 = 9.0;
/// Relative tolerance of the pitch solve.
const PITCH_RTOL: f64 = 1e-10;

/// Holtrop–Mennen block coefficient on L_WL from C_B on L_pp: C_B L_pp/L_WL [-].
pub fn hm_block_coefficient(c_b_lpp: f64, lwl_per_lpp: f64) -> f64 {
    c_b_lpp / lwl_per_lpp
}

/// Midship section coefficient by Kerlen (1970): C_M = 1.006 − 0.0056 C_B^−3.56 [-].
pub fn midship_coefficient(c_b: f64) -> f64 {
    1.006 - 0.0056 * c_b.powf(-3.56)
}

/// Flat-of-bottom area \[m²\], the area the air layer can cover (MODEL.md §1.4.3), of a hull of
/// length `l_pp` \[m\], breadth `beam` \[m\] and draft `draft` \[m\] with block coefficient `c_b` on
/// L_pp and midship coefficient `c_m`: A_flat = L_flat B_flat with
///
/// * L_flat = (2 C_P − 1) L_pp, C_P = C_B/C_M (≥ 0): the parallel middle body of a trapezoidal
///   sectional-area curve (straight entrance and run, so that C_P = L_flat/L + (1 − L_flat/L)/2);
/// * B_flat = B − 2 R, R = √(2 B T (1 − C_M)/(4 − π)): the bilge radius of a wall-sided midship
///   section with a circular bilge and no rise of floor, whose lost area 2 (1 − π/4) R² is
///   (1 − C_M) B T.
///
/// Geometric estimates of early design (no statistical source): for the reference bulk carrier
/// (192 × 32.26 × 13.0 m, C_B 0.855) they give 3,870 m² = 0.62 L B against the study's
/// 3,700 m² (0.70 L × 0.85 B); a container ship of C_B 0.64 gets 0.23 L B, not the bulker's
/// share. The fineness enters through C_P (the flat shortens) and C_M (the bilge widens).
pub fn flat_bottom_area(l_pp: f64, beam: f64, draft: f64, c_b: f64, c_m: f64) -> f64 {
    let c_p = c_b / c_m;
    let length = (2.0 * c_p - 1.0).max(0.0) * l_pp;
    let bilge = (2.0 * beam * draft * (1.0 - c_m) / (4.0 - std::f64::consts::PI)).sqrt();
    length * (beam - 2.0 * bilge).max(0.0)
}

/// Exponent of the capital-cost scaling of the ALS's fixed cost with its covered area: the
/// "six-tenths rule" of plant cost estimating (R. Williams, "Six-tenths factor aids in
/// approximating costs", Chemical Engineering 54(12), 1947), cost ∝ capacity^0.6. The injector
/// rows, valve, controls and installation of the reference's 600,000 USD grow with the bottom
/// they serve, less than in proportion.
pub const COST_SCALE_EXPONENT: f64 = 0.6;

/// The ALS fixed cost \[USD\] of a ship with covered area `a_cov` \[m²\], from the reference's fixed
/// cost `reference_cost` \[USD\] at its covered area `reference_area` \[m²\]:
/// C_fixed = C_ref (A_cov/A_ref)^0.6 ([`COST_SCALE_EXPONENT`]). The pipe (per metre, length ∝
/// L_pp) and the assist (per kW, rating ∝ P_MCR) keep the reference's unit costs and scale with
/// the ship through their sizes.
pub fn fixed_cost(a_cov: f64, reference_area: f64, reference_cost: f64) -> f64 {
    reference_cost * (a_cov / reference_area).powf(COST_SCALE_EXPONENT)
}

/// Waterplane coefficient for average section shapes (Schneekluth & Bertram): C_WP = (1 + 2 C_B)/3.
pub fn waterplane_coefficient(c_b: f64) -> f64 {
    (1.0 + 2.0 * c_b) / 3.0
}

/// Centre of buoyancy forward of ½L [% L] (Schneekluth & Bertram): lcb = 8.80 − 38.9 Fn.
pub fn lcb_percent(froude: f64) -> f64 {
    8.80 - 38.9 * froude
}

/// DNV minimum rudder area A_R = (T L_pp/100)(1 + 25 (B/L_pp)²) \[m²\], single-screw ship.
pub fn rudder_area(t: f64, l_pp: f64, beam: f64) -> f64 {
    t * l_pp / 100.0 * (1.0 + 25.0 * (beam / l_pp).powi(2))
}

/// Depth/draft ratio D/T_laden by ship type (typical: bulk carriers and tankers T/D ≈ 0.72,
/// general cargo ≈ 0.66, container ships ≈ 0.60), for the windage area.
pub fn depth_per_draft(t: ShipType) -> f64 {
    1.0 / match t {
        ShipType::BulkCarrier | ShipType::Tanker => 0.72,
        ShipType::GeneralCargo => 0.66,
        ShipType::ContainerShip => 0.60,
    }
}

/// Stern coefficient C_stern: 10 (U sections with Hogner stern) for full forms, 0 (normal
/// sections) for container and general cargo ships (HM82).
pub fn stern_coefficient(t: ShipType) -> f64 {
    match t {
        ShipType::BulkCarrier | ShipType::Tanker => 10.0,
        ShipType::GeneralCargo | ShipType::ContainerShip => 0.0,
    }
}

/// Transverse area above water A_T = B (D − T + h_sup) \[m²\], D = T_laden × [`depth_per_draft`],
/// h_sup = [`SUPERSTRUCTURE_HEIGHT_M`].
pub fn transverse_area(p: &Particulars, d: &Draft) -> f64 {
    let depth = p.laden.mean() * depth_per_draft(p.ship_type);
    p.beam * (depth - d.mean() + SUPERSTRUCTURE_HEIGHT_M)
}

/// The Holtrop–Mennen particulars of condition `d` (L_WL = `lwl_per_lpp` L_pp): ∇ = C_B L_pp B T,
/// C_M, C_WP, lcb at the design Froude number on L_WL, bulb, no immersed transom, the rudder
/// (2 A_R, both sides, the immersed share T_A/T_A,laden in ballast), and the wetted surface and
/// entrance angle by HM82 (11), (12).
pub fn hm_hull(p: &Particulars, d: &Draft, lwl_per_lpp: f64, g: f64) -> HmHull {
    let l_wl = lwl_per_lpp * p.l_pp;
    let c_b = hm_block_coefficient(d.c_b, lwl_per_lpp);
    let c_m = midship_coefficient(c_b);
    let froude = p.design_speed / (g * l_wl).sqrt();
    let immersed = (d.t_a / p.laden.t_a).min(1.0);
    let mut h = HmHull {
        variant: Variant::Hm1982,
        l_wl,
        beam: p.beam,
        t_f: d.t_f,
        t_a: d.t_a,
        volume: d.c_b * p.l_pp * p.beam * d.mean(),
        lcb_pct: lcb_percent(froude),
        c_m,
        c_wp: waterplane_coefficient(c_b),
        a_bt: BULB_AREA_RATIO * c_m * p.beam * d.t_f,
        h_b: BULB_HEIGHT_PER_TF * d.t_f,
        a_transom: 0.0,
        s_app: 2.0 * rudder_area(p.laden.mean(), p.l_pp, p.beam) * immersed,
        one_plus_k2: APPENDAGE_FORM_FACTOR,
        c_stern: stern_coefficient(p.ship_type),
        wetted: 0.0,
        i_e_deg: 0.0,
    };
    h.wetted = wetted_surface_estimate(&h);
    h.i_e_deg = entrance_angle_estimate(&h);
    h
}

/// The scale factors from the reference study to the new ship (new/reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// P_MCR ratio: air flows, turbine area, assist ratings and gains.
    pub power: f64,
    /// Total swept volume V_c z_c ratio: receiver volumes.
    pub swept: f64,
    /// Bore² × cylinders ratio: the cylinders' effective flow area.
    pub port_area: f64,
    /// L_pp ratio: the pipe length.
    pub length: f64,
    /// Beam ratio: the injector area.
    pub beam: f64,
    /// D⁵ ratio: the rotating inertia (propeller and entrained water, ∝ ρ D⁵).
    pub inertia: f64,
}

/// Everything `airlube new` derives before writing.
#[derive(Debug, Clone)]
pub struct Derived {
    /// Laden Holtrop–Mennen hull.
    pub laden: HmHull,
    /// Ballast Holtrop–Mennen hull.
    pub ballast: HmHull,
    /// The engine (MODEL.md §1.7), SI.
    pub engine: Engine,
    /// FMEP at MCR (n_MCR, F = 1) \[Pa\].
    pub fmep_mcr: f64,
    /// Scale factors from the reference.
    pub scale: Scale,
    /// Pitch ratio P/D [-].
    pub pitch_ratio: f64,
    /// Brake power at the design speed laden on the calm-water propeller curve with this pitch,
    /// over P_MCR [-].
    pub design_mcr_fraction: f64,
    /// Fit range of both conditions \[kn\].
    pub fit_kn: (f64, f64),
    /// Air-covered area, the laden flat bottom \[m²\] ([`flat_bottom_area`], 4 significant digits).
    pub covered_area: f64,
    /// ALS fixed cost \[USD\] ([`fixed_cost`], to 1,000 USD).
    pub fixed_cost: f64,
    /// Highest advance ratio in scope: the reference's `max_advance_ratio` at the same fraction
    /// of this propeller's zero-thrust advance ratio J(K_T = 0) as of the reference propeller's
    /// (B-series, MODEL.md §1.5), to 3 decimals [-].
    pub j_max: f64,
}

/// `x` rounded to `digits` significant digits (for the written study).
pub fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = digits - 1 - x.abs().log10().floor() as i32;
    let f = 10f64.powi(e.abs());
    if e >= 0 {
        (x * f).round() / f
    } else {
        (x / f).round() * f
    }
}

/// The engine scale factors new/reference: P_MCR, total swept volume V_c z_c and bore² z_c.
pub fn engine_ratios(p: &Particulars, r: &Engine) -> (f64, f64, f64) {
    let e = &p.engine;
    (
        e.p_mcr / r.p_mcr,
        e.swept_volume() * e.cylinders / (crate::model::engine::swept_volume(r) * r.cylinders),
        e.bore * e.bore * e.cylinders / (r.bore * r.bore * r.cylinders),
    )
}

/// The engine scaled from the reference engine `r` (MODEL.md §1.7): bore, stroke, cylinders,
/// n_MCR and P_MCR from the particulars; IMEP_MCR = BMEP_MCR + FMEP(MCR) rounded up to 0.1 bar
/// (the reference's rule: 16.588 + 1.30 → 17.9 bar) with the reference's FMEP coefficients;
/// receivers ∝ V_c z_c; cylinder flow area μA_e ∝ bore² z_c (port area); turbine area μA_T and
/// G_nom ∝ P_MCR (turbocharger matched to the same specific air flow and pressure ratio); every
/// efficiency, temperature, AFR and time constant the reference's ([`engine_ratios`]). Returns
/// the engine and FMEP at MCR \[Pa\].
pub fn engine(p: &Particulars, r: &Engine) -> (Engine, f64) {
    let e = &p.engine;
    let (power, swept, port_area) = engine_ratios(p, r);
    let mut n = Engine {
        cylinders: e.cylinders,
        bore: e.bore,
        stroke: e.stroke,
        n_mcr: e.n_mcr,
        p_mcr: e.p_mcr,
        v_ar: r.v_ar * swept,
        v_er: r.v_er * swept,
        mu_a_e: r.mu_a_e * port_area,
        mu_a_t: r.mu_a_t * power,
        g_nom: r.g_nom * power,
        ..r.clone()
    };
    let fmep = friction_mep(&n, n.n_mcr, 1.0);
    // Up to the next 0.1 bar (1e4 Pa), in bar steps so that the written value is exact.
    n.imep_mcr = ((e.bmep() + fmep) / 1e4 - 1e-9).ceil() * 1e4;
    (n, fmep)
}

/// One loading condition of the plant for the pitch solve, as the study loader builds it from
/// the written keys: draft, C_B, k₁ and the HM82 (23)–(25) propulsion factors at the design
/// speed, the speed range `fit` [m/s] (the plant uses the method itself, MODEL.md §7.1).
fn condition(
    plant: &Plant,
    name: &str,
    h: &HmHull,
    a_t: f64,
    fit: [f64; 2],
    v_d: f64,
) -> LoadingCondition {
    let prop = &plant.propeller;
    let est = hm::propulsion_factors(&plant.env, h, prop.diameter, prop.ear, v_d);
    LoadingCondition {
        name: name.to_string(),
        method: Method::HoltropMennen {
            hull: Box::new(h.clone()),
            speed_range: fit,
        },
        draft: hm::mean_draft(h),
        c_b: hm::block_coefficient(h),
        form_k: hm::form_factor(h) - 1.0,
        c_w_ref: 0.0,
        a_t,
        wake: est.wake,
        thrust_deduction: est.thrust_deduction,
        eta_r: est.eta_r,
        k: [0.0; 3],
        sea_margin: 0.0,
    }
}

/// All derived values of the particulars `p` against the `reference` study.
pub fn derive(p: &Particulars, reference: &Study) -> Result<Derived, String> {
    let mut plant = reference.plant.clone();
    let g = plant.env.g;
    let laden = hm_hull(p, &p.laden, LWL_PER_LPP_LADEN, g);
    let ballast = hm_hull(p, &p.ballast, LWL_PER_LPP_BALLAST, g);
    let (engine, fmep_mcr) = engine(p, &plant.engine);
    let (power, swept, port_area) = engine_ratios(p, &plant.engine);
    let r = &reference.plant;
    let scale = Scale {
        power,
        swept,
        port_area,
        length: p.l_pp / r.hull.l_pp,
        beam: p.beam / r.hull.beam,
        inertia: (p.propeller.diameter / r.propeller.diameter).powi(5),
    };
    let v_kn = crate::units::mps_to_kn(p.design_speed);
    let fit_kn = (
        round_sig(FIT_RANGE_PER_DESIGN.0 * v_kn, 3),
        round_sig(FIT_RANGE_PER_DESIGN.1 * v_kn, 3),
    );
    plant.hull.l_pp = p.l_pp;
    plant.hull.beam = p.beam;
    plant.engine = engine.clone();
    plant.propeller.diameter = p.propeller.diameter;
    plant.propeller.blades = p.propeller.blades;
    plant.propeller.ear = EXPANDED_AREA_RATIO;
    let fit = [kn_to_mps(fit_kn.0), kn_to_mps(fit_kn.1)];
    plant.conditions = vec![
        condition(
            &plant,
            "laden",
            &laden,
            transverse_area(p, &p.laden),
            fit,
            p.design_speed,
        ),
        condition(
            &plant,
            "ballast",
            &ballast,
            transverse_area(p, &p.ballast),
            fit,
            p.design_speed,
        ),
    ];
    let pitch_ratio = solve_pitch(&plant)?;
    plant.propeller.pitch_ratio = pitch_ratio;
    let ship = Ship::with_condition(&plant, &plant.conditions[0]).map_err(|e| e.to_string())?;
    let point = at_speed(&ship, p.design_speed)
        .ok_or("no self-propulsion point at the design speed laden")?;
    let design_mcr_fraction = point.p_d / plant.propeller.eta_s / plant.engine.p_mcr;
    within_mcr(v_kn, point.p_d / plant.propeller.eta_s, plant.engine.p_mcr)?;
    let covered_area = round_sig(
        flat_bottom_area(p.l_pp, p.beam, p.laden.mean(), p.laden.c_b, laden.c_m),
        4,
    );
    let j0 = |pl: &Plant| {
        BSeries::new(
            pl.propeller.blades,
            pl.propeller.ear,
            pl.propeller.pitch_ratio,
        )
        .map(|b| b.j_zero_thrust())
        .map_err(|e| e.to_string())
    };
    let j_max = (r.limits.j_max * j0(&plant)? / j0(r)? * 1e3).round() / 1e3;
    Ok(Derived {
        covered_area,
        fixed_cost: (fixed_cost(
            covered_area,
            r.als_drag.a_cov,
            reference.economics.fixed_cost,
        ) / 1e3)
            .round()
            * 1e3,
        j_max,
        laden,
        ballast,
        engine,
        fmep_mcr,
        scale,
        pitch_ratio,
        design_mcr_fraction,
        fit_kn,
    })
}

/// Refuses a design point beyond MCR: at the design speed `v_kn` [kn] the calm-water propeller
/// curve needs the brake power `needed` [W], more than `p_mcr` [W]; the message gives the power
/// the engine would need.
fn within_mcr(v_kn: f64, needed: f64, p_mcr: f64) -> Result<(), String> {
    if needed <= p_mcr {
        return Ok(());
    }
    Err(format!(
        "the design speed {} kn laden needs P_B = {:.0} kW on the calm-water propeller curve, \
         {:.0} % of the given MCR (mcr_power_kw = {:.0}): beyond MCR. Give an engine of at \
         least {:.0} kW (a service point of 85 % MCR: {:.0} kW) or a lower design_speed_kn",
        format_number(v_kn),
        needed / 1e3,
        100.0 * needed / p_mcr,
        p_mcr / 1e3,
        needed / 1e3,
        needed / 0.85 / 1e3
    ))
}

/// n*/n_MCR − 1 of the laden condition (the first) of `plant` with pitch ratio `pd`, n* the
/// propeller speed at which the calm-water propeller curve absorbs P_MCR (MODEL.md §4.6).
fn mcr_speed_excess(plant: &Plant, pd: f64) -> Option<f64> {
    let mut pl = plant.clone();
    pl.propeller.pitch_ratio = pd;
    let ship = Ship::with_condition(&pl, &pl.conditions[0]).ok()?;
    mcr_propeller_speed(&ship).map(|n| n / pl.engine.n_mcr - 1.0)
}

/// The pitch ratio at which the laden calm-water propeller curve absorbs P_MCR at exactly n_MCR
/// (no light-running margin, as the reference study), by Brent's method on the B-series range;
/// rounded to 4 decimals.
fn solve_pitch(plant: &Plant) -> Result<f64, String> {
    let (lo, hi) = PD_RANGE;
    let ends = (mcr_speed_excess(plant, lo), mcr_speed_excess(plant, hi));
    let show = |x: Option<f64>| {
        x.map_or("nowhere".to_string(), |x| {
            format!("{:.1} %", 100.0 * (1.0 + x))
        })
    };
    let bracketed = matches!(ends, (Some(a), Some(b)) if a > 0.0 && b < 0.0);
    if !bracketed {
        return Err(format!(
            "no pitch ratio in [{lo}, {hi}] lets the laden calm-water propeller curve absorb \
             P_MCR at n_MCR (at P/D {lo}: at {} of n_MCR, at P/D {hi}: at {}): the engine or the \
             propeller diameter does not suit this hull",
            show(ends.0),
            show(ends.1)
        ));
    }
    let pd = brent(
        |pd| mcr_speed_excess(plant, pd).unwrap_or(f64::NAN),
        lo,
        hi,
        PITCH_RTOL,
    )
    .map_err(|e| format!("pitch ratio solve: {e}"))?;
    Ok((pd * 1e4).round() / 1e4)
}

/// The design point of a written study, from the study as loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Study name.
    pub name: String,
    /// Design speed \[kn\].
    pub design_speed_kn: f64,
    /// Pitch ratio P/D.
    pub pitch_ratio: f64,
    /// Brake power at the design speed laden, calm water, over P_MCR [-].
    pub design_mcr_fraction: f64,
    /// Engine speed at the design speed laden over n_MCR [-].
    pub design_speed_fraction: f64,
    /// n*/n_MCR laden and ballast: where the calm-water propeller curve absorbs P_MCR.
    pub mcr_speed_fraction: (f64, f64),
    /// BMEP at MCR and the available IMEP − FMEP at MCR \[bar\].
    pub bmep_bar: (f64, f64),
}

/// The [`Summary`] of the loaded study `s` of particulars `p`.
pub fn summary(s: &Study, p: &Particulars) -> Result<Summary, String> {
    let ship = |name: &str| Ship::new(&s.plant, name).map_err(|e| e.to_string());
    let laden = ship("laden")?;
    let ballast = ship("ballast")?;
    let e = &s.plant.engine;
    let n_star = |sh: &Ship<'_>| {
        mcr_propeller_speed(sh).map(|n| n / e.n_mcr).ok_or_else(|| {
            format!(
                "condition {}: no propeller speed absorbs P_MCR",
                sh.cond.name
            )
        })
    };
    let point = at_speed(&laden, p.design_speed)
        .ok_or("no self-propulsion point at the design speed laden")?;
    Ok(Summary {
        name: s.name.clone(),
        design_speed_kn: crate::units::mps_to_kn(p.design_speed),
        pitch_ratio: s.plant.propeller.pitch_ratio,
        design_mcr_fraction: point.p_d / s.plant.propeller.eta_s / e.p_mcr,
        design_speed_fraction: point.n / e.n_mcr,
        mcr_speed_fraction: (n_star(&laden)?, n_star(&ballast)?),
        bmep_bar: (
            p.engine.bmep() / 1e5,
            (e.imep_mcr - friction_mep(e, e.n_mcr, 1.0)) / 1e5,
        ),
    })
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "study {}:", self.name)?;
        writeln!(
            f,
            "  design point: {:.1} kn laden, calm water: {:.1} % MCR at {:.1} % n_MCR (P/D {:.4})",
            self.design_speed_kn,
            100.0 * self.design_mcr_fraction,
            100.0 * self.design_speed_fraction,
            self.pitch_ratio
        )?;
        writeln!(
            f,
            "  P_MCR absorbed on the calm-water propeller curve at {:.2} % n_MCR laden, {:.2} % ballast",
            100.0 * self.mcr_speed_fraction.0,
            100.0 * self.mcr_speed_fraction.1
        )?;
        writeln!(
            f,
            "  BMEP at MCR {:.2} bar <= IMEP - FMEP {:.2} bar",
            self.bmep_bar.0, self.bmep_bar.1
        )
    }
}
