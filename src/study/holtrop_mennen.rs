//! `[condition.<name>.holtrop_mennen]`: the principal particulars of a Holtrop–Mennen condition
//! (MODEL.md §1.4.4), each in a two-ended physical range (h_B ≤ 0.6 T_F, H84), and the hull
//! refused only where a term of the method is undefined; outside the method's statistical data
//! (C_P, L/B, B/T) it is accepted with a warning (MODEL.md §7.1).

use super::input::{Bound, Checker, InputError, Interval};
use super::raw::{Num, RawHoltropMennen};
use crate::model::resistance::holtrop_mennen::{
    entrance_angle_estimate, mean_draft, prismatic_coefficient, undefined_term,
    wetted_surface_estimate, HmHull, Variant,
};
use crate::params::ship::{MAX_DRAFT_PER_LPP, MIN_DRAFT_M};
use crate::params::Hull;

/// Highest bulb centre h_B as a fraction of T_F: H84 p. 273, "should not exceed the upper limit
/// of 0.6 T_F".
const HM_MAX_BULB_HEIGHT: f64 = 0.6;

/// Largest deviation of L_WL from L_pp, as a fraction of L_pp.
const LWL_PER_LPP: (f64, f64) = (0.9, 1.1);
/// Range of the centre of buoyancy forward of ½L [% of L] (full forms ≈ +3.5, fast forms ≈ −5).
const LCB_PCT: (f64, f64) = (-6.0, 6.0);
/// Range of the midship section coefficient (the 1984 example's fast hull: 0.78).
const MIDSHIP: (f64, f64) = (0.7, 1.0);
/// Range of the waterplane coefficient: below 1, where HM82 (12) keeps i_E < 90°.
const WATERPLANE: (f64, f64) = (0.5, 0.95);
/// Largest bulb area A_BT as a fraction of B T_F (a large bulb is ≈ 10 % of the midship area).
const MAX_BULB_AREA_PER_BT: f64 = 0.15;
/// Largest immersed transom area A_T as a fraction of B T C_M (the 1984 example: 0.33; c₅ of
/// HM82 (8) stays ≥ 0.6).
const MAX_TRANSOM_PER_BTCM: f64 = 0.5;
/// Largest appendage area as a fraction of the bare-hull wetted surface (the 1984 example: 8.5 %).
const MAX_APPENDAGE_PER_S: f64 = 0.2;
/// Range of the equivalent appendage form factor 1 + k₂ (HM82 table: 1.3 rudders … 4.0 shafts).
const APPENDAGE_FORM_FACTOR: (f64, f64) = (1.0, 4.0);
/// Range of the stern coefficient C_stern (HM82: −25 pram with gondola … +10 U sections).
const STERN: (f64, f64) = (-25.0, 10.0);
/// A given wetted surface within this fraction of the HM82 (11) estimate.
const WETTED_VS_ESTIMATE: f64 = 0.2;
/// Range of a given half angle of entrance [deg].
const ENTRANCE_ANGLE_DEG: (f64, f64) = (1.0, 60.0);

/// The particulars of `r`, checked by `c`; the breadth is the study's `hull.beam_m`.
pub(super) fn particulars(
    r: &RawHoltropMennen,
    c: &Checker<'_>,
    hull: &Hull,
) -> Result<HmHull, InputError> {
    let variants = [Variant::Hm1982, Variant::H1984].map(|v| (v.name(), v));
    let variant = c.choice("variant", &r.variant, &variants, "Holtrop–Mennen formulas")?;
    let l_wl = c.in_range(
        "length_wl_m",
        &r.length_wl_m,
        LWL_PER_LPP.0 * hull.l_pp,
        LWL_PER_LPP.1 * hull.l_pp,
        "m",
        "waterline length, within 10 % of hull.length_pp_m",
    )?;
    let draft = |key: &str, v: &Num| {
        c.in_range(
            key,
            v,
            MIN_DRAFT_M,
            MAX_DRAFT_PER_LPP * hull.l_pp,
            "m",
            "draft; at least 1 m and at most 0.1 length_pp_m",
        )
    };
    let t_f = draft("draft_fore_m", &r.draft_fore_m)?;
    let t_a = draft("draft_aft_m", &r.draft_aft_m)?;
    let t = 0.5 * (t_f + t_a);
    let box_volume = l_wl * hull.beam * t;
    let volume = c.within(
        "displacement_m3",
        &r.displacement_m3,
        Interval {
            lo: Bound::Open(0.3 * box_volume),
            hi: Bound::Closed(box_volume),
        },
        "m3",
        "displacement volume: block coefficient in (0.3, 1] on L_WL, beam_m and the mean draft",
    )?;
    let c_m = c.in_range(
        "midship_coefficient",
        &r.midship_coefficient,
        MIDSHIP.0,
        MIDSHIP.1,
        "",
        "midship section coefficient C_M",
    )?;
    let mut h = HmHull {
        variant,
        l_wl,
        beam: hull.beam,
        t_f,
        t_a,
        volume,
        lcb_pct: c.in_range(
            "lcb_percent_lwl",
            &r.lcb_percent_lwl,
            LCB_PCT.0,
            LCB_PCT.1,
            "%",
            "centre of buoyancy forward of 0.5 L_WL, % of L_WL",
        )?,
        c_m,
        c_wp: c.in_range(
            "waterplane_coefficient",
            &r.waterplane_coefficient,
            WATERPLANE.0,
            WATERPLANE.1,
            "",
            "waterplane area coefficient C_WP",
        )?,
        a_bt: 0.0,
        h_b: 0.0,
        a_transom: 0.0,
        s_app: 0.0,
        one_plus_k2: 1.0,
        c_stern: 0.0,
        wetted: 0.0,
        i_e_deg: 0.0,
    };
    ends(r, c, &mut h)?;
    defined_terms(r, c, &h)?;
    surfaces(r, c, &mut h)?;
    Ok(h)
}

/// Wetted surfaces of hull (given or HM82 (11)) and appendages, and the half angle of entrance
/// (given or HM82 (12)), of `r` into `h`.
fn surfaces(r: &RawHoltropMennen, c: &Checker<'_>, h: &mut HmHull) -> Result<(), InputError> {
    let estimate = wetted_surface_estimate(h);
    h.wetted = match &r.wetted_surface_m2 {
        Some(v) => c.in_range(
            "wetted_surface_m2",
            v,
            (1.0 - WETTED_VS_ESTIMATE) * estimate,
            (1.0 + WETTED_VS_ESTIMATE) * estimate,
            "m2",
            "bare-hull wetted surface, within 20 % of the Holtrop–Mennen estimate",
        )?,
        None => estimate,
    };
    h.s_app = c.in_range(
        "appendage_area_m2",
        &r.appendage_area_m2,
        0.0,
        MAX_APPENDAGE_PER_S * h.wetted,
        "m2",
        "wetted area of the appendages, at most 0.2 of the hull's",
    )?;
    h.i_e_deg = match &r.half_entrance_angle_deg {
        Some(v) => c.in_range(
            "half_entrance_angle_deg",
            v,
            ENTRANCE_ANGLE_DEG.0,
            ENTRANCE_ANGLE_DEG.1,
            "deg",
            "half angle of entrance of the waterline",
        )?,
        None => entrance_angle_estimate(h),
    };
    Ok(())
}

/// Bulb, transom, appendage form factor and stern shape of `r` into `h` (whose main dimensions
/// are set).
fn ends(r: &RawHoltropMennen, c: &Checker<'_>, h: &mut HmHull) -> Result<(), InputError> {
    let t = mean_draft(h);
    h.a_bt = c.in_range(
        "bulb_area_m2",
        &r.bulb_area_m2,
        0.0,
        MAX_BULB_AREA_PER_BT * h.beam * h.t_f,
        "m2",
        "transverse bulb area at the forward perpendicular, at most 0.15 beam_m draft_fore_m",
    )?;
    h.h_b = c.in_range(
        "bulb_centre_height_m",
        &r.bulb_centre_height_m,
        0.0,
        HM_MAX_BULB_HEIGHT * h.t_f,
        "m",
        "height of the bulb area's centre above the keel; at most 0.6 draft_fore_m (Holtrop 1984)",
    )?;
    h.a_transom = c.in_range(
        "transom_area_m2",
        &r.transom_area_m2,
        0.0,
        MAX_TRANSOM_PER_BTCM * h.beam * t * h.c_m,
        "m2",
        "immersed transom area at rest, at most 0.5 beam_m T C_M",
    )?;
    h.one_plus_k2 = c.in_range(
        "appendage_form_factor",
        &r.appendage_form_factor,
        APPENDAGE_FORM_FACTOR.0,
        APPENDAGE_FORM_FACTOR.1,
        "",
        "equivalent appendage form factor 1 + k2",
    )?;
    h.c_stern = c.in_range(
        "stern_coefficient",
        &r.stern_coefficient,
        STERN.0,
        STERN.1,
        "",
        "stern shape coefficient C_stern: -25 pram, -10 V, 0 normal, 10 U sections",
    )?;
    Ok(())
}

/// The terms of the method defined on `h` (MODEL.md §7.1): a hull on which one is not (a root
/// of a non-positive number) is refused at `displacement_m3`, which sets C_P. C_P, L/B and B/T
/// outside the method's statistical data are accepted with a warning
/// ([`crate::model::resistance::holtrop_mennen::outside_data`]).
fn defined_terms(r: &RawHoltropMennen, c: &Checker<'_>, h: &HmHull) -> Result<(), InputError> {
    match undefined_term(h, r.half_entrance_angle_deg.is_none()) {
        None => Ok(()),
        Some(why) => Err(c.error_at(
            "displacement_m3",
            r.displacement_m3.span(),
            format!(
                "a hull on which every Holtrop–Mennen term is defined (here {why}; C_P {:.4})",
                prismatic_coefficient(h)
            ),
        )),
    }
}
