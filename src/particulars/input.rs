//! The particulars file of `airlube new`: serde structs that mirror it key for key (unknown keys
//! refused, every number with its span), then range checks into [`Particulars`] (SI). Each range
//! is one a naval architect would accept for a seagoing merchant ship inside the data of the
//! Holtrop–Mennen method (MODEL.md §1.4.4) and of a low-speed two-stroke main engine (§1.7).

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::derive::{hm_block_coefficient, midship_coefficient, LWL_PER_LPP_LADEN};
use super::{Draft, EngineParticulars, Particulars, PropellerParticulars};
use crate::cii::ShipType;
use crate::params::engine::{MCR_POWER_KW, MCR_SPEED_RPM};
use crate::study::input::{self, format_number, Checker, InputError, Interval};
use crate::units::kn_to_mps;

type Num = Spanned<f64>;
type Text = Spanned<String>;

/// Largest particulars file \[bytes\]: a dozen keys and comments fit in a few kB.
pub const MAX_PARTICULARS_BYTES: u64 = 64 * 1024;
/// Longest study name \[characters\]: it names `reports/<name>` and the study file.
pub const MAX_NAME_CHARS: usize = 40;
/// Longest description or profile path [characters].
const MAX_TEXT_CHARS: usize = 200;
/// Gravity of the reference study's environment [m/s²], for the Froude number check.
pub(super) const GRAVITY: f64 = 9.80665;
/// Range of L_pp [m]: seagoing merchant ships of the Holtrop–Mennen data.
const LPP_M: (f64, f64) = (80.0, 400.0);
/// Range of the moulded breadth [m].
const BEAM_M: (f64, f64) = (10.0, 65.0);
/// Range of L_pp/B.
const LENGTH_BEAM: (f64, f64) = (4.0, 9.0);
/// Range of B/T of every condition: deep-draft to the shallow ballast of wide ships (an Aframax
/// in ballast ≈ 5.7, a VLCC ≈ 5.9). Outside the Holtrop–Mennen data (2.1–4) the study is
/// written and every command warns (MODEL.md §7.1).
const BEAM_DRAFT: (f64, f64) = (1.8, 6.5);
/// Range of the design speed [kn].
const SPEED_KN: (f64, f64) = (5.0, 30.0);
/// Range of the design Froude number on L_pp: displacement ships, and the range of the lcb
/// relation of Schneekluth & Bertram used for the centre of buoyancy.
const FROUDE: (f64, f64) = (0.08, 0.30);
/// Smallest draft [m].
const MIN_DRAFT_M: f64 = 2.0;
/// Largest draft as a fraction of L_pp (the study has no depth key, MODEL.md §3).
const MAX_DRAFT_PER_LPP: f64 = 0.1;
/// Range of the trim T_A − T_F as a fraction of L_pp (by the head 0.5 %, by the stern 1.5 %).
const TRIM_PER_LPP: (f64, f64) = (-0.005, 0.015);
/// Range of the block coefficient on L_pp.
const BLOCK: (f64, f64) = (0.55, 0.88);
/// Range of the prismatic coefficient: the Holtrop–Mennen data (MODEL.md §1.4.4) widened to the
/// fullest (0.9) and finest (0.5) merchant hulls; outside the data the study carries the
/// method's warning (§7.1).
const PRISMATIC: (f64, f64) = (0.5, 0.9);
/// Range of the deadweight [t] (the CII data of `[regulation]`).
const DEADWEIGHT_T: (f64, f64) = (1000.0, 500_000.0);
/// Range of P_MCR [kW]: that of the study key `[engine] mcr_power_kw`.
const MCR_KW: (f64, f64) = (MCR_POWER_KW.lo, MCR_POWER_KW.hi);
/// Range of n_MCR [1/min]: that of the study key `[engine] mcr_speed_rpm` (low-speed
/// two-stroke engines), so that every written study loads.
const MCR_RPM: (f64, f64) = (MCR_SPEED_RPM.lo, MCR_SPEED_RPM.hi);
/// Range of the number of cylinders.
const CYLINDERS: (f64, f64) = (4.0, 12.0);
/// Range of the bore [m].
const BORE_M: (f64, f64) = (0.25, 1.0);
/// Range of the stroke/bore ratio (short stroke ≈ 2.5 … ultra-long stroke G types ≈ 4.7).
const STROKE_BORE: (f64, f64) = (2.5, 5.0);
/// Range of the mean piston speed 2 S n at MCR [m/s].
const PISTON_SPEED: (f64, f64) = (5.0, 9.5);
/// Range of BMEP at MCR [bar]: deeply derated to fully rated modern engines.
const BMEP_BAR: (f64, f64) = (10.0, 22.0);
/// Range of the propeller diameter [m].
const DIAMETER_M: (f64, f64) = (2.0, 11.0);
/// Range of D/T_A in the laden condition (hull clearance).
const DIAMETER_PER_DRAFT: (f64, f64) = (0.35, 0.8);
/// Range of the number of blades (Wageningen B-series with the reference A_E/A_0 = 0.55).
const BLADES: (f64, f64) = (3.0, 6.0);

/// The particulars file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParticulars {
    ship: RawShip,
    hull: RawHull,
    laden: RawDraft,
    ballast: RawDraft,
    engine: RawEngine,
    propeller: RawPropeller,
}

/// `[ship]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShip {
    name: Text,
    #[serde(default)]
    description: Option<Text>,
    #[serde(default)]
    profile: Option<Text>,
    ship_type: Text,
    deadweight_t: Num,
}

/// `[hull]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHull {
    length_pp_m: Num,
    beam_m: Num,
    design_speed_kn: Num,
}

/// `[laden]`, `[ballast]`: a mean draft or both end drafts, and the block coefficient.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDraft {
    #[serde(default)]
    draft_m: Option<Num>,
    #[serde(default)]
    draft_fore_m: Option<Num>,
    #[serde(default)]
    draft_aft_m: Option<Num>,
    block_coefficient: Num,
}

/// `[engine]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEngine {
    mcr_power_kw: Num,
    mcr_speed_rpm: Num,
    cylinders: Num,
    bore_m: Num,
    stroke_m: Num,
}

/// `[propeller]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPropeller {
    diameter_m: Num,
    blades: Num,
}

/// Reads and checks the particulars file `path` (at most [`MAX_PARTICULARS_BYTES`]).
pub fn load(path: &Path) -> Result<Particulars, InputError> {
    let text = input::read_text(path, "particulars file", MAX_PARTICULARS_BYTES)?;
    parse(&text, path)
}

/// Checks the particulars `text`; `path` names it in errors.
pub fn parse(text: &str, path: &Path) -> Result<Particulars, InputError> {
    let raw: RawParticulars = input::deserialize(
        text,
        path,
        "particulars file with the tables ship, hull, laden, ballast, engine, propeller",
        &[],
    )?;
    let c = Checker::new(path, text);
    let head = ship(&raw.ship, &c.table("ship"))?;
    let h = c.table("hull");
    let l_pp = h.in_range(
        "length_pp_m",
        &raw.hull.length_pp_m,
        LPP_M.0,
        LPP_M.1,
        "m",
        "length between perpendiculars",
    )?;
    let beam = h.in_range(
        "beam_m",
        &raw.hull.beam_m,
        BEAM_M.0,
        BEAM_M.1,
        "m",
        "moulded breadth",
    )?;
    ratio(
        &h,
        "beam_m",
        &raw.hull.beam_m,
        l_pp / beam,
        LENGTH_BEAM,
        "L_pp/B",
    )?;
    let kn = h.in_range(
        "design_speed_kn",
        &raw.hull.design_speed_kn,
        SPEED_KN.0,
        SPEED_KN.1,
        "kn",
        "design (service) speed, laden",
    )?;
    let v = kn_to_mps(kn);
    let froude = v / (GRAVITY * l_pp).sqrt();
    ratio(
        &h,
        "design_speed_kn",
        &raw.hull.design_speed_kn,
        froude,
        FROUDE,
        "Froude number V/sqrt(g L_pp) of a displacement ship",
    )?;
    let laden = draft(&raw.laden, &c.table("laden"), l_pp, beam, LWL_PER_LPP_LADEN)?;
    let ballast = draft(&raw.ballast, &c.table("ballast"), l_pp, beam, 1.0)?;
    let ballast_key = if raw.ballast.draft_m.is_some() {
        "draft_m"
    } else {
        "draft_aft_m"
    };
    let ballast_span = raw
        .ballast
        .draft_m
        .as_ref()
        .or(raw.ballast.draft_aft_m.as_ref())
        .map_or(0..0, Spanned::span);
    if ballast.mean() >= laden.mean() {
        return Err(c.table("ballast").error_at(
            ballast_key,
            ballast_span,
            format!(
                "a mean ballast draft below the laden one ({} m)",
                format_number(laden.mean())
            ),
        ));
    }
    let engine = engine(&raw.engine, &c.table("engine"))?;
    let propeller = propeller(&raw.propeller, &c.table("propeller"), &laden, &ballast)?;
    Ok(Particulars {
        name: head.name,
        description: head.description,
        profile: head.profile,
        ship_type: head.ship_type,
        deadweight_t: head.deadweight_t,
        l_pp,
        beam,
        design_speed: v,
        laden,
        ballast,
        engine,
        propeller,
    })
}

/// `x` (computed from `key`'s value) in `range`, else an error at `key` naming `what`.
fn ratio(
    c: &Checker<'_>,
    key: &str,
    raw: &Num,
    x: f64,
    range: (f64, f64),
    what: &str,
) -> Result<(), InputError> {
    if (range.0..=range.1).contains(&x) {
        return Ok(());
    }
    Err(c.error_at(
        key,
        raw.span(),
        format!(
            "a value giving {what} in [{}, {}] (here {})",
            format_number(range.0),
            format_number(range.1),
            format_number((x * 1e4).round() / 1e4)
        ),
    ))
}

/// A text of at most [`MAX_TEXT_CHARS`] characters without control characters.
fn plain_text(c: &Checker<'_>, key: &str, v: &Text, what: &str) -> Result<String, InputError> {
    let s = c.non_empty(key, v, what)?;
    if s.chars().count() > MAX_TEXT_CHARS || s.chars().any(char::is_control) {
        return Err(c.error_at(
            key,
            v.span(),
            format!("at most {MAX_TEXT_CHARS} characters on one line ({what})"),
        ));
    }
    Ok(s)
}

/// The checked `[ship]` table.
struct Ship {
    name: String,
    description: String,
    profile: Option<String>,
    ship_type: ShipType,
    deadweight_t: f64,
}

/// `[ship]`: name, description, profile, ship type, deadweight.
fn ship(r: &RawShip, c: &Checker<'_>) -> Result<Ship, InputError> {
    let name = r.name.get_ref();
    let ok = (1..=MAX_NAME_CHARS).contains(&name.len())
        && name
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_' || b == b'-');
    if !ok {
        return Err(c.error_at(
            "name",
            r.name.span(),
            format!(
                "an identifier of 1 to {MAX_NAME_CHARS} characters a-z 0-9 _ - (the study name; \
                 it names reports/<name>)"
            ),
        ));
    }
    let description = match &r.description {
        Some(d) => plain_text(c, "description", d, "one-line description of the ship")?,
        None => String::new(),
    };
    let profile = match &r.profile {
        Some(p) => Some(plain_text(
            c,
            "profile",
            p,
            "operating profile file, relative to the written study",
        )?),
        None => None,
    };
    let types = ShipType::ALL.map(|t| (t.name(), t));
    let ship_type = c.choice("ship_type", &r.ship_type, &types, "CII ship type")?;
    let dwt = c.in_range(
        "deadweight_t",
        &r.deadweight_t,
        DEADWEIGHT_T.0,
        DEADWEIGHT_T.1,
        "t",
        "summer deadweight, the CII capacity",
    )?;
    Ok(Ship {
        name: name.clone(),
        description,
        profile,
        ship_type,
        deadweight_t: dwt,
    })
}

/// One loading condition's drafts and block coefficient; `lwl_per_lpp` is the condition's
/// waterline length ratio (for the prismatic coefficient check).
fn draft(
    r: &RawDraft,
    c: &Checker<'_>,
    l_pp: f64,
    beam: f64,
    lwl_per_lpp: f64,
) -> Result<Draft, InputError> {
    let one = |key: &str, v: &Num| {
        c.in_range(
            key,
            v,
            MIN_DRAFT_M,
            MAX_DRAFT_PER_LPP * l_pp,
            "m",
            "draft; at least 2 m and at most 0.1 length_pp_m",
        )
    };
    let (t_f, t_a, key, span) = match (&r.draft_m, &r.draft_fore_m, &r.draft_aft_m) {
        (Some(t), None, None) => {
            let t = one("draft_m", t)?;
            (
                t,
                t,
                "draft_m",
                r.draft_m.as_ref().map_or(0..0, Spanned::span),
            )
        }
        (None, Some(f), Some(a)) => {
            let t_f = one("draft_fore_m", f)?;
            let t_a = one("draft_aft_m", a)?;
            let trim = (t_a - t_f) / l_pp;
            ratio(
                c,
                "draft_aft_m",
                a,
                trim,
                TRIM_PER_LPP,
                "trim (draft_aft_m - draft_fore_m)/length_pp_m",
            )?;
            (t_f, t_a, "draft_aft_m", a.span())
        }
        _ => {
            return Err(c.key_error(
                "draft_m",
                r.block_coefficient.span(),
                "either draft_m (even keel) or both draft_fore_m and draft_aft_m",
            ))
        }
    };
    let d = Draft {
        t_f,
        t_a,
        c_b: c.in_range(
            "block_coefficient",
            &r.block_coefficient,
            BLOCK.0,
            BLOCK.1,
            "",
            "block coefficient C_B on L_pp at this draft",
        )?,
    };
    let raw_t = Spanned::new(span, d.mean());
    ratio(
        c,
        key,
        &raw_t,
        beam / d.mean(),
        BEAM_DRAFT,
        "B/T (mean draft); outside the Holtrop–Mennen data 2.1–4 with a warning",
    )?;
    let c_b = hm_block_coefficient(d.c_b, lwl_per_lpp);
    ratio(
        c,
        "block_coefficient",
        &r.block_coefficient,
        c_b / midship_coefficient(c_b),
        PRISMATIC,
        "a prismatic coefficient C_B/C_M on L_WL (C_M by Kerlen); outside the Holtrop–Mennen \
         data 0.55–0.85 with a warning",
    )?;
    Ok(d)
}

/// `[engine]`, with the stroke/bore ratio, mean piston speed and BMEP at MCR checked.
fn engine(r: &RawEngine, c: &Checker<'_>) -> Result<EngineParticulars, InputError> {
    let p_kw = c.in_range(
        "mcr_power_kw",
        &r.mcr_power_kw,
        MCR_KW.0,
        MCR_KW.1,
        "kW",
        "brake power at MCR",
    )?;
    let rpm = c.in_range(
        "mcr_speed_rpm",
        &r.mcr_speed_rpm,
        MCR_RPM.0,
        MCR_RPM.1,
        "rpm",
        "engine speed at MCR, low-speed two-stroke",
    )?;
    let cylinders = c.integer(
        "cylinders",
        &r.cylinders,
        Interval::closed(CYLINDERS.0, CYLINDERS.1),
        "number of cylinders",
    )?;
    let bore = c.in_range(
        "bore_m",
        &r.bore_m,
        BORE_M.0,
        BORE_M.1,
        "m",
        "cylinder bore",
    )?;
    let stroke = c.in_range(
        "stroke_m",
        &r.stroke_m,
        STROKE_BORE.0 * bore,
        STROKE_BORE.1 * bore,
        "m",
        "piston stroke, 2.5 to 5 bores",
    )?;
    let e = EngineParticulars {
        p_mcr: p_kw * 1e3,
        n_mcr: rpm / 60.0,
        cylinders,
        bore,
        stroke,
    };
    ratio(
        c,
        "mcr_speed_rpm",
        &r.mcr_speed_rpm,
        2.0 * stroke * e.n_mcr,
        PISTON_SPEED,
        "a mean piston speed 2 S n [m/s]",
    )?;
    ratio(
        c,
        "mcr_power_kw",
        &r.mcr_power_kw,
        e.bmep() / 1e5,
        BMEP_BAR,
        "a BMEP at MCR, P/(V_c z n) [bar],",
    )?;
    Ok(e)
}

/// `[propeller]`: diameter (within the laden hull clearance, immersed in ballast) and blades.
fn propeller(
    r: &RawPropeller,
    c: &Checker<'_>,
    laden: &Draft,
    ballast: &Draft,
) -> Result<PropellerParticulars, InputError> {
    let d = c.in_range(
        "diameter_m",
        &r.diameter_m,
        DIAMETER_M.0,
        DIAMETER_M.1,
        "m",
        "propeller diameter",
    )?;
    ratio(
        c,
        "diameter_m",
        &r.diameter_m,
        d / laden.t_a,
        DIAMETER_PER_DRAFT,
        "D/T_A laden",
    )?;
    if d > ballast.t_a {
        return Err(c.error_at(
            "diameter_m",
            r.diameter_m.span(),
            format!(
                "at most the ballast draft aft, {} m (the propeller immersed in ballast)",
                format_number(ballast.t_a)
            ),
        ));
    }
    let blades = c.integer(
        "blades",
        &r.blades,
        Interval::closed(BLADES.0, BLADES.1),
        "number of blades, Wageningen B-series",
    )?;
    Ok(PropellerParticulars {
        diameter: d,
        blades,
    })
}
