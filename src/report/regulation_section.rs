//! The "Regulatory credit" section of the reports ([`crate::regulation`]): the EEXI/EEDI credit
//! P_eff of the ALS at the reference point, the CII path 2026–2030 (table `cii_path` and figure
//! `cii_path`) and FuelEU Maritime to 2035 (table `fueleu`), each with and without the ALS;
//! the `regulatory_credit` object of summary.json and the verdict's sentence.

use std::path::Path;

use serde::Serialize;

use super::bins_section::bin_reason;
use super::figure::{render, Colour, Draw, Figure, Marker, Series, SeriesStyle, Stroke};
use super::table::{frame_of, write_table_with_metadata};
use crate::outdir::atomic::OutputError;
use crate::regulation::eexi_credit::{CreditError, EexiCredit};
use crate::regulation::{CiiYear, FuelEuYear, RegulatoryCredit};

/// The year of the CII rating the verdict and summary.json name.
pub const CII_VERDICT_YEAR: u16 = 2030;

/// One condition's credit as JSON: its fields and why the ALS runs or not there, or
/// `{"error": why}`.
#[derive(Debug, Serialize)]
#[serde(untagged)]
enum CreditJson<'a> {
    /// The credit's fields, then `als_reason`.
    Credit(CreditFields<'a>),
    /// Why there is no credit.
    Failure(CreditFailure),
}

/// The fields of a computed credit, then why the ALS runs or not at its reference point.
#[derive(Debug, Serialize)]
struct CreditFields<'a> {
    #[serde(flatten)]
    credit: &'a EexiCredit,
    als_reason: String,
}

/// Why a condition has no credit.
#[derive(Debug, Serialize)]
struct CreditFailure {
    error: String,
}

/// One condition's credit as JSON: its fields, or `{"error": why}`.
fn credit_json(c: &Result<EexiCredit, CreditError>) -> CreditJson<'_> {
    match c {
        Ok(c) => CreditJson::Credit(CreditFields {
            credit: c,
            als_reason: bin_reason(&c.bin),
        }),
        Err(e) => CreditJson::Failure(CreditFailure {
            error: e.to_string(),
        }),
    }
}

/// The `regulatory_credit` object of a summary.json ([`regulation_json`]).
#[derive(Debug, Serialize)]
pub struct RegulationJson<'a> {
    eexi: CreditJson<'a>,
    eexi_sea_trial: Option<CreditJson<'a>>,
    eexi_reduction_percent: Option<f64>,
    cii_path: &'a [CiiYear],
    cii_rating_2030_without_als: Option<&'static str>,
    cii_rating_2030_with_als: Option<&'static str>,
    fueleu_fuel: Option<&'static str>,
    fueleu_energy_share_frac: f64,
    usd_per_eur: f64,
    fueleu_penalty_in_npv: bool,
    fueleu: &'a [FuelEuYear],
}

/// The `regulatory_credit` object of a summary.json.
pub fn regulation_json(c: &RegulatoryCredit) -> RegulationJson<'_> {
    let reg = &c.regulation;
    let cii = c.cii_year(CII_VERDICT_YEAR);
    RegulationJson {
        eexi: credit_json(&c.eexi.capacity),
        eexi_sea_trial: c.eexi.sea_trial.as_ref().map(credit_json),
        eexi_reduction_percent: c.eexi.capacity.as_ref().ok().map(|e| e.reduction_percent),
        cii_path: &c.cii,
        cii_rating_2030_without_als: cii.map(|y| y.rating_without),
        cii_rating_2030_with_als: cii.map(|y| y.rating_with),
        fueleu_fuel: reg.fueleu_fuel.map(|f| f.name()),
        fueleu_energy_share_frac: reg.fueleu_energy_share,
        usd_per_eur: reg.usd_per_eur,
        fueleu_penalty_in_npv: reg.fueleu_penalty_in_npv,
        fueleu: &c.fueleu,
    }
}

/// Serialises an optional credit as its [`regulation_json`] (`null` when `None`): for a JSON
/// summary that owns the credit it computed (`#[serde(serialize_with)]`).
pub fn serialize_credit<S: serde::Serializer>(
    c: &Option<RegulatoryCredit>,
    s: S,
) -> Result<S::Ok, S::Error> {
    c.as_ref().map(regulation_json).serialize(s)
}

/// The verdict's sentence on the credit: EEXI reduction, CII rating of 2030 both ways, FuelEU
/// penalty avoided per year of each target period.
pub fn verdict_sentence(c: &RegulatoryCredit) -> String {
    let eexi = match &c.eexi.capacity {
        Ok(e) => format!(
            "the ALS lowers the attained EEXI by {:.2} % (P_eff {:.1} kW at {:.2} kn, {})",
            e.reduction_percent, e.p_eff_kw, e.v_ref_kn, e.condition
        ),
        Err(e) => format!("no EEXI credit ({e})"),
    };
    let cii = c.cii_year(CII_VERDICT_YEAR).map_or(String::new(), |y| {
        format!(
            "; CII rating {} {} without and {} with the ALS",
            y.year, y.rating_without, y.rating_with
        )
    });
    let fueleu = if c.fueleu.is_empty() {
        String::new()
    } else {
        let per: Vec<String> = c
            .fueleu
            .iter()
            .map(|y| format!("{:.0} EUR/yr from {}", y.penalty_avoided_eur_per_yr, y.year))
            .collect();
        format!("; FuelEU penalty avoided {}", per.join(", "))
    };
    let npv = if c.regulation.fueleu_penalty_in_npv {
        " The NPV includes the FuelEU penalty avoided."
    } else {
        ""
    };
    format!(" Regulatory credit: {eexi}{cii}{fueleu}.{npv}")
}

/// A cell of the EEXI table: `f` of the credit, or "–".
fn cell(c: &Result<EexiCredit, CreditError>, f: impl Fn(&EexiCredit) -> String) -> String {
    c.as_ref().map_or("–".into(), f)
}

/// The EEXI/EEDI part of the section.
fn eexi_md(c: &RegulatoryCredit) -> String {
    let cap = &c.eexi.capacity;
    let none: Result<EexiCredit, CreditError> = Err(CreditError::Condition("–".into()));
    let sea = c.eexi.sea_trial.as_ref().unwrap_or(&none);
    let name = |r: &Result<EexiCredit, CreditError>, what: &str| {
        r.as_ref()
            .map_or("–".into(), |e| format!("{} ({what})", e.condition))
    };
    let mut m = String::from(
        "\n**EEXI/EEDI innovative-technology credit** (air lubrication, category B-1 of \
         MEPC.1/Circ.815, extended to the EEXI by MEPC.1/Circ.896; attained index by \
         MEPC.350(78) / MEPC.364(79) with one main engine, no PTO/PTI, every correction factor 1 \
         and f_eff = 1). Reference speed V_ref: 75 % MCR without the ALS, calm water. The ALS \
         runs at V_ref as the operating policy runs it in a profile bin. P_eff = P_PeffAL − \
         P_bleed − P_AEeffAL · SFC_AE/SFC_ME: the guidance's blower term is, for air bled from \
         the scavenge receiver, the extra main-engine fuel of the bleed as main-engine power \
         (P_bleed) and the genset power of the turbocharger assist (P_AEeffAL, as modelled at \
         V_ref; 75 % of the assist's electric rating is shown for comparison).\n\n",
    );
    m.push_str(&format!(
        "| | {} | {} |\n|---|---|---|\n",
        name(cap, "capacity"),
        name(sea, "sea trial")
    ));
    for (label, f) in &eexi_rows() {
        m.push_str(&format!(
            "| {label} | {} | {} |\n",
            cell(cap, f),
            cell(sea, f)
        ));
    }
    if let Ok(e) = cap {
        m.push_str(&format!(
            "\nP_AE = {:.0} kW (§2.2.5.6), SFC_AE {:.1} g/kWh (the genset's), C_F {:.3} t CO₂/t, \
             capacity {:.0} t (§2.2.3). EEDI reference line {:.4} g CO₂/(t·nm) (MARPOL Annex VI \
             reg. 24, Table 2); {}\n",
            e.p_ae_kw,
            e.sfc_ae_g_per_kwh,
            e.carbon_factor,
            e.capacity_t,
            e.reference_line,
            match (e.required, e.required_reduction_percent) {
                (Some(r), Some(y)) => format!(
                    "required EEXI {r:.4} (reduction {y:.1} %, reg. 25, Table 3): the ship {} \
                     without and {} with the ALS.",
                    complies(e.attained_without, r),
                    complies(e.attained_with, r)
                ),
                _ => "no required EEXI applies at this size (reg. 25, Table 3).".into(),
            }
        ));
    }
    if let Err(e) = cap {
        m.push_str(&format!("\nNo EEXI credit: {e}.\n"));
    }
    m
}

/// A row of the EEXI table: its label and the cell of one condition's credit.
type Row = (&'static str, Box<dyn Fn(&EexiCredit) -> String>);

/// The rows of the EEXI table.
fn eexi_rows() -> Vec<Row> {
    vec![
        (
            "reference speed V_ref [kn]",
            Box::new(|e| format!("{:.3}", e.v_ref_kn)),
        ),
        (
            "P_ME = 75 % MCR [kW]",
            Box::new(|e| format!("{:.1}", e.p_me_kw)),
        ),
        (
            "SFC_ME at V_ref [g/kWh]",
            Box::new(|e| format!("{:.3}", e.sfc_me_g_per_kwh)),
        ),
        (
            "ALS at V_ref",
            Box::new(|e| {
                if e.als_on {
                    format!("on, β {:.4}", e.beta)
                } else {
                    format!("off: {}", bin_reason(&e.bin))
                }
            }),
        ),
        (
            "P_B with the ALS [kW]",
            Box::new(|e| format!("{:.1}", e.p_b_als_kw)),
        ),
        (
            "P_PeffAL propulsion power reduction [kW]",
            Box::new(|e| format!("{:.1}", e.propulsion_reduction_kw)),
        ),
        (
            "P_bleed, bleed fuel as ME power [kW]",
            Box::new(|e| format!("{:.1}", e.bleed_equivalent_kw)),
        ),
        (
            "P_AEeffAL, assist genset power [kW]",
            Box::new(|e| format!("{:.1}", e.auxiliary_kw)),
        ),
        (
            "75 % of the assist's electric rating [kW]",
            Box::new(|e| format!("{:.1}", e.auxiliary_75_percent_rating_kw)),
        ),
        ("P_eff [kW]", Box::new(|e| format!("{:.1}", e.p_eff_kw))),
        (
            "attained EEXI without ALS [g CO₂/(t·nm)]",
            Box::new(|e| format!("{:.4}", e.attained_without)),
        ),
        (
            "attained EEXI with ALS [g CO₂/(t·nm)]",
            Box::new(|e| format!("{:.4}", e.attained_with)),
        ),
        (
            "reduction [%]",
            Box::new(|e| format!("{:.3}", e.reduction_percent)),
        ),
    ]
}

/// "complies" or "does not comply" with the required value.
fn complies(attained: f64, required: f64) -> &'static str {
    if attained <= required {
        "complies"
    } else {
        "does not comply"
    }
}

/// The CII path part.
fn cii_md(c: &RegulatoryCredit) -> String {
    let mut m = String::from(
        "\n**CII path 2026–2030** (the profile sailed every year; required CII with the reduction \
         factors of MEPC.338(76) and MEPC.400(83); figure `cii_path`, table `cii_path`).\n\n\
         | year | Z [%] | required | A\\|B | B\\|C | C\\|D | D\\|E | attained without ALS | rating | \
         attained with ALS | rating |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for y in &c.cii {
        m.push_str(&format!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {:.3} | {} |\n",
            y.year,
            y.reduction_factor_pct,
            y.required_g_per_t_nm,
            y.boundary_ab_g_per_t_nm,
            y.boundary_bc_g_per_t_nm,
            y.boundary_cd_g_per_t_nm,
            y.boundary_de_g_per_t_nm,
            y.attained_without_g_per_t_nm,
            y.rating_without,
            y.attained_with_g_per_t_nm,
            y.rating_with
        ));
    }
    m.push_str("\nCII values in g CO₂/(t·nm).\n");
    m
}

/// The FuelEU Maritime part.
fn fueleu_md(c: &RegulatoryCredit) -> String {
    let reg = &c.regulation;
    let Some(fuel) = reg.fueleu_fuel else {
        return "\n**FuelEU Maritime**: not computed — the study's fuel is none of Annex II's \
                HFO, LFO, MDO/MGO (set `[regulation] fueleu_fuel`).\n"
            .into();
    };
    let f = fuel.factors();
    let mut m = format!(
        "\n**FuelEU Maritime** (Regulation (EU) 2023/1805): fuel {} of Annex II (LCV {} MJ/g, \
         WtT {} g CO₂e/MJ, C_f CO₂ {}, CH₄ {}, N₂O {} g/g; GWP 25, 298), well-to-wake intensity \
         {:.3} g CO₂e/MJ (Annex I); {:.0} % of the energy in scope; compliance balance CB = \
         (target − intensity) · energy (Annex IV A), penalty |CB| / (intensity · 41,000 MJ/t) · \
         2,400 EUR (Annex IV B), no multiplier for consecutive deficits, banking or pooling; {} \
         USD/EUR. The ALS cuts the energy, not its intensity.\n\n\
         | from year | target [g CO₂e/MJ] | energy in scope without / with ALS [TJ/yr] | balance \
         without / with [t CO₂e/yr] | penalty without / with [EUR/yr] | penalty avoided [EUR/yr] | \
         [USD/yr] |\n|---|---|---|---|---|---|---|\n",
        fuel.name(),
        f.lcv_mj_per_g,
        f.wtt_g_per_mj,
        f.cf_co2,
        f.cf_ch4,
        f.cf_n2o,
        fuel.intensity(),
        100.0 * reg.fueleu_energy_share,
        reg.usd_per_eur
    );
    for y in &c.fueleu {
        m.push_str(&format!(
            "| {} | {:.3} | {:.2} / {:.2} | {:.1} / {:.1} | {:.0} / {:.0} | {:.0} | {:.0} |\n",
            y.year,
            y.target_g_per_mj,
            y.energy_in_scope_without_mj_per_yr / 1e6,
            y.energy_in_scope_with_mj_per_yr / 1e6,
            y.balance_without_t_co2e_per_yr,
            y.balance_with_t_co2e_per_yr,
            y.penalty_without_eur_per_yr,
            y.penalty_with_eur_per_yr,
            y.penalty_avoided_eur_per_yr,
            y.penalty_avoided_usd_per_yr
        ));
    }
    m
}

/// The summary.md section "Regulatory credit" with its three parts, and its limits.
pub fn regulation_md(c: &RegulatoryCredit) -> String {
    let mut m = String::from(
        "\n## Regulatory credit\n\nWhat the ALS of this design is worth under the IMO \
         technical index (EEXI/EEDI), the IMO operational rating (CII) and FuelEU Maritime. The \
         EEXI credit is the model's at one point; a filed credit rests on model tests or \
         full-scale measurements verified by the Administration (Circ.815 App. 1 §3). CII and \
         FuelEU use the propulsion fuel over the profile only.\n",
    );
    m.push_str(&eexi_md(c));
    m.push_str(&cii_md(c));
    m.push_str(&fueleu_md(c));
    m
}

/// Writes the tables `cii_path` and `fueleu` and the figure `cii_path` into `dir`; returns the
/// figure's stem and caption. `whose` names the design the "with ALS" path is of (the figure's
/// subtitle: an optimisation's report and an evaluation's show different designs).
pub fn write_regulation(
    c: &RegulatoryCredit,
    dir: &Path,
    meta: &[(String, String)],
    whose: &str,
) -> Result<Vec<(String, String)>, OutputError> {
    write_table_with_metadata(&mut frame_of(&c.cii)?, dir, "cii_path", meta)?;
    write_table_with_metadata(&mut frame_of(&c.fueleu)?, dir, "fueleu", meta)?;
    Ok(vec![cii_figure(c, dir, whose)?])
}

/// The CII path figure: the four rating boundaries of each year (dashed) and the attained CII
/// without and with the ALS.
fn cii_figure(
    c: &RegulatoryCredit,
    dir: &Path,
    whose: &str,
) -> Result<(String, String), OutputError> {
    let years: Vec<f64> = c.cii.iter().map(|y| f64::from(y.year)).collect();
    let line = |label: &str, y: Vec<f64>, colour: Colour, stroke: Stroke, marker: Marker| Series {
        label: label.to_string(),
        x: years.clone(),
        y,
        style: SeriesStyle {
            draw: Draw::Styled(stroke, marker),
            colour,
        },
    };
    let of = |f: fn(&crate::regulation::CiiYear) -> f64| c.cii.iter().map(f).collect::<Vec<_>>();
    let series = vec![
        line(
            "D|E boundary (E above)",
            of(|y| y.boundary_de_g_per_t_nm),
            Colour::Palette(3),
            Stroke::Dashed,
            Marker::None,
        ),
        line(
            "C|D boundary",
            of(|y| y.boundary_cd_g_per_t_nm),
            Colour::Palette(1),
            Stroke::Dashed,
            Marker::None,
        ),
        line(
            "B|C boundary",
            of(|y| y.boundary_bc_g_per_t_nm),
            Colour::Palette(8),
            Stroke::Dashed,
            Marker::None,
        ),
        line(
            "A|B boundary (A below)",
            of(|y| y.boundary_ab_g_per_t_nm),
            Colour::Palette(2),
            Stroke::Dashed,
            Marker::None,
        ),
        line(
            "attained without ALS",
            of(|y| y.attained_without_g_per_t_nm),
            Colour::Palette(7),
            Stroke::Solid,
            Marker::Circle,
        ),
        line(
            "attained with ALS",
            of(|y| y.attained_with_g_per_t_nm),
            Colour::Palette(0),
            Stroke::Solid,
            Marker::Square,
        ),
    ];
    let fig = Figure::single(
        format!(
            "CII path {}–{}: attained CII against the rating boundaries\nwith ALS: {whose}\nattained from the profile's propulsion fuel only (port, auxiliary and boiler fuel not counted)",
            crate::regulation::cii_path::PATH_YEARS.0,
            crate::regulation::cii_path::PATH_YEARS.1
        ),
        "year",
        "CII [g CO₂/(t·nm)]",
        series,
        (1000, 650),
    );
    render(&fig, dir, "cii_path")?;
    Ok((
        "cii_path".into(),
        "CII path: attained CII with and without the ALS against the rating boundaries of each \
         year (dashed)"
            .into(),
    ))
}
