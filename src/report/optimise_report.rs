//! The optimisation report (`reports/<study>/`): `index.html` (self-contained, SVG figures
//! inline), `summary.md`, `summary.json`, tables (CSV + Parquet) and figures (PNG + SVG).
//!
//! The report is built in a staging folder and published by [`crate::outdir::OutDir::publish`], so a
//! failed or interrupted run leaves the previous report intact.

use std::fs;
use std::path::{Path, PathBuf};

use super::bins_section::{bins_md, group_thousands};
use super::emissions_section::emissions_md;
use super::evaluation::bin_table_with;
use super::exploration::Exploration;
use super::optimise_json::{optimise_json, OptimiseJson};
use super::optimise_tables::{designs_table, limit_prices_table, sensitivity_table};
use super::provenance::Provenance;
use super::regulation_section::{regulation_md, verdict_sentence, write_regulation};
use super::table::write_table_with_metadata;
use crate::design::{VariableColumns, VARIABLES};
use crate::optimise::explore::objective_label;
use crate::optimise::limit_prices::{Limit, LimitPrices};
use crate::optimise::transient_check::TransientChecks;
use crate::optimise::Outcome;
use crate::outdir::atomic::{json_text, write_atomic, OutputError};
use crate::params::gains::GAINS;
use crate::profile::Profile;
use crate::regulation::RegulatoryCredit;
use crate::study::Study;

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// What the optimum does with the study's gains: "passes every transient limit too" or
/// "fails run: limit, …".
pub fn codesign_sentence(c: &TransientChecks) -> String {
    if c.passed {
        "passes every transient limit too (the retuned gains have more margin)".into()
    } else {
        format!("fails {}", c.violations(", "))
    }
}

/// The `--json` summary and `summary.json` (with the limit prices when they were computed).
pub fn summary_json<'a>(
    study: &'a Study,
    profile: &'a Profile,
    outcome: &'a Outcome,
    ex: &'a Exploration,
) -> OptimiseJson<'a> {
    let verdict = verdict(study, outcome, ex.regulatory.as_ref());
    optimise_json(study, profile, outcome, ex, verdict)
}

/// The summary.md section on the limit prices.
fn limit_prices_md(lp: &LimitPrices) -> String {
    let mut m = format!(
        "\n## Price of each limit (relaxed by 10 %)\n\nEach limit that binds at the optimum, relaxed alone (AFR minima × 0.9, maxima × 1.1), the optimum re-evaluated and the study re-optimised locally (optimum's law, optimum as start); gains against {:.2} t/yr ({:.3} % net saving). Priced in {:.1} s. Every bin each limit binds in is listed in `limit_prices.csv`.\n\n| limit | kind | where | value | relaxed to | net saving if relaxed [%] | fuel saved if relaxed [t/yr] | gain [t/yr] | note |\n|---|---|---|---|---|---|---|---|---|\n",
        lp.reference_fuel_saved_t_per_yr,
        100.0 * lp.reference_net_saving,
        lp.wall_s
    );
    for p in &lp.prices {
        let limit = Limit::from_name(&p.limit);
        let unit = |v: Option<f64>| match (v, limit) {
            (None, _) => "–".to_string(),
            (Some(x), Some(l)) => l.shown(x),
            (Some(x), None) => format!("{x:.4} {}", p.unit),
        };
        m.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} | {} |\n",
            p.limit,
            p.kind,
            short_where(&p.location),
            unit(p.value),
            unit(p.relaxed_to),
            fmt_opt(p.net_saving_if_relaxed.map(|x| 100.0 * x), 3),
            fmt_opt(p.fuel_saved_t_per_yr_if_relaxed, 2),
            p.fuel_gain_t_per_yr,
            p.note
        ));
    }
    if lp.prices.is_empty() {
        m.push_str("No limit binds at the optimum.\n");
    }
    m
}

/// A limit price's "where" in a few words for the report's table (the full list stays in
/// `limit_prices.csv` and summary.json): the bins where it keeps the ALS off, counted, with their
/// conditions and speed range, and the smallest margin where the ALS runs; a transient location
/// (one run) as it is.
fn short_where(location: &str) -> String {
    let mut off: Vec<(&str, f64)> = Vec::new();
    let mut tightest: Option<(f64, &str)> = None;
    let mut other: Vec<&str> = Vec::new();
    for part in location.split("; ") {
        if let Some(list) = part.strip_prefix("keeps the ALS off: ") {
            for bin in list.split(", ") {
                let mut w = bin.split(' ');
                match (w.next(), w.next().and_then(|v| v.parse::<f64>().ok())) {
                    (Some(c), Some(v)) => off.push((c, v)),
                    _ => other.push(bin),
                }
            }
        } else if let Some((bin, margin)) = part.split_once(": ALS on, margin ") {
            match margin.trim_end_matches(" %").parse::<f64>() {
                Ok(m) if tightest.is_none_or(|t| m < t.0) => tightest = Some((m, bin)),
                Ok(_) => {}
                Err(_) => other.push(part),
            }
        } else {
            other.push(part);
        }
    }
    let mut out: Vec<String> = Vec::new();
    if !off.is_empty() {
        let mut conds: Vec<&str> = Vec::new();
        for (c, _) in &off {
            if !conds.contains(c) {
                conds.push(c);
            }
        }
        let lo = off.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
        let hi = off.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
        out.push(format!(
            "keeps the ALS off in {} bins ({} {lo:.1}–{hi:.1} kn)",
            off.len(),
            conds.join(", ")
        ));
    }
    if let Some((m, bin)) = tightest {
        out.push(format!("smallest margin with the ALS on {m:.1} % ({bin})"));
    }
    out.extend(other.into_iter().map(str::to_string));
    out.join("; ")
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// `x` rounded to a whole number with thousands separators (`-642182.4` → `-642,182`).
fn thousands(x: f64) -> String {
    super::bins_section::group_thousands(&format!("{x:.0}"))
}

/// The plain-sentence verdict on the optimum at the study's prices: what it saves (fuel per
/// year, MODEL.md §4.2 saving, its value at the fuel price, CO₂), its capital cost, economic or
/// not with NPV ([`crate::study::Economics::npv`]) and payback, the break-even fuel price, and
/// the break-even carbon price where the study gives the EU ETS data and the fuel alone does
/// not pay ([`crate::emissions::break_even_carbon_price`]); with the regulatory `credit`, its
/// EEXI reduction, CII rating of 2030 both ways and FuelEU penalty avoided; its tightest steady
/// margin. With `[uncertainty]` it leads with the odds over the samples
/// ([`super::uncertainty_section::odds`]), then gives these nominal figures.
pub fn verdict(study: &Study, outcome: &Outcome, credit: Option<&RegulatoryCredit>) -> String {
    let margin = outcome
        .best
        .design
        .apply(&study.plant)
        .ok()
        .and_then(|p| super::margins_section::tightest_sentence(&outcome.best_eval, &p))
        .map(|s| format!(" {s}"))
        .unwrap_or_default();
    match super::uncertainty_section::odds(outcome) {
        Some(odds) => format!(
            "{odds} At the nominal inputs {}{margin}",
            nominal_verdict(study, outcome, credit)
        ),
        None => format!("{}{margin}", nominal_verdict(study, outcome, credit)),
    }
}

/// [`verdict`] at the nominal inputs.
fn nominal_verdict(study: &Study, outcome: &Outcome, credit: Option<&RegulatoryCredit>) -> String {
    let b = &outcome.best;
    let e = &study.economics;
    let price = e.fuel_price_per_t;
    let life = format!("{:.0} yr at {:.1} %", e.life_yr, 100.0 * e.discount_rate);
    let co2 = b.fuel_saved_t * study.fuel.carbon_factor;
    let saves = format!(
        "the optimum saves {:.1} t/yr of fuel ({:.2} %, {} USD/yr) and {:.1} t CO₂/yr for a capital cost of {} USD; ",
        b.fuel_saved_t,
        100.0 * b.net_saving,
        thousands(b.fuel_saved_t * price),
        co2,
        thousands(b.capital_usd)
    );
    let carbon = study.regulation.as_ref().and_then(|reg| {
        crate::emissions::break_even_carbon_price(e, reg, b.capital_usd, b.fuel_saved_t, co2)
            .filter(|_| b.npv_usd < 0.0)
            .map(|p| format!(" With the EU ETS ({:.0} % of the CO₂ covered) it would pay from {p:.0} USD/t CO₂.", 100.0 * reg.ets_share))
    });
    let economics = match e.break_even_fuel_price(b.capital_usd, b.fuel_saved_t) {
        None => format!(
            "not economic: the optimum saves no fuel over this profile, so no fuel price makes it pay (fuel at {price:.0} USD/t)."
        ),
        Some(p) if b.npv_usd >= 0.0 => format!(
            "economic at {price:.0} USD/t: NPV {} USD over {life}, payback {}; it pays from {p:.0} USD/t.",
            thousands(b.npv_usd),
            b.payback_yr.map_or("never".into(), |y| format!("{y:.1} yr"))
        ),
        Some(p) => format!(
            "not economic at {price:.0} USD/t: NPV {} USD over {life}, payback {}; the break-even fuel price is {p:.0} USD/t.",
            thousands(b.npv_usd),
            b.payback_yr.map_or("never".into(), |y| format!("{y:.1} yr"))
        ),
    };
    let saves = if b.fuel_saved_t > 0.0 {
        saves
    } else {
        String::new()
    };
    let supplies =
        super::supply_section::verdict_sentence(outcome, &study.optimiser).map(|s| format!(" {s}"));
    format!(
        "{saves}{economics}{}{}{}",
        carbon.unwrap_or_default(),
        supplies.unwrap_or_default(),
        credit.map(verdict_sentence).unwrap_or_default()
    )
}

fn summary_md(study: &Study, profile: &Profile, outcome: &Outcome, ex: &Exploration) -> String {
    let b = &outcome.best;
    let mut m = format!(
        "# ALS design optimisation: {}\n\n{}\n\nProfile **{}** ({:.0} h/yr), policy **{}**, objective **{}**.\n\n",
        study.name,
        study.description,
        profile.name,
        profile.total_hours(),
        study.optimiser.policy.label(),
        objective_label(study.optimiser.objective)
    );
    m.push_str(&format!(
        "**Verdict:** {}\n\n",
        verdict(study, outcome, ex.regulatory.as_ref())
    ));
    if let Some(x) = outcome.best_eval.exclusions() {
        m.push_str(&format!("**Excluded:** {x}.\n\n"));
    }
    m.push_str(&optimum_md(outcome, ex));
    m.push_str(&super::uncertainty_section::uncertainty_md(study, outcome));
    m.push_str(&super::supply_section::supplies_md(
        outcome,
        &study.optimiser,
    ));
    m.push_str(&bins_md(&outcome.best_eval));
    m.push_str(&super::ship_section::ship_md(study, profile));
    m.push_str(&emissions_md(
        study,
        &outcome.best_eval,
        b.capital_usd,
        b.fuel_saved_t,
    ));
    if let Some(c) = &ex.regulatory {
        m.push_str(&regulation_md(c));
    }
    m.push_str(&transients_md(ex));
    m.push_str(&searches_md(outcome));
    m.push_str(&sensitivity_md(ex));
    if let Some(lp) = &ex.limit_prices {
        m.push_str(&limit_prices_md(lp));
    }
    if let Some(p) = &ex.provenance {
        m.push_str(&p.md());
    }
    m
}

/// The "Optimum" section: the optimum against the start design, its gains, active bounds.
fn optimum_md(outcome: &Outcome, ex: &Exploration) -> String {
    let b = &outcome.best;
    let s = &outcome.start;
    let d = &b.design;
    let mut m = String::new();
    m.push_str("## Optimum\n\n| | optimum | start design |\n|---|---|---|\n");
    let (dv, sv) = (VariableColumns::of(d).0, VariableColumns::of(&s.design).0);
    let variables = VARIABLES
        .iter()
        .zip(dv.iter().zip(sv))
        .map(|(v, (&x, y))| (v.label, v.shown(x), v.shown(y)));
    let law = (
        "assist law",
        d.assist_law.name().to_string(),
        s.design.assist_law.name().to_string(),
    );
    let kpis = [
        (
            "net fuel saving [%]",
            format!("{:.3}", 100.0 * b.net_saving),
            format!("{:.3}", 100.0 * s.net_saving),
        ),
        (
            "fuel saved [t/yr]",
            format!("{:.1}", b.fuel_saved_t),
            format!("{:.1}", s.fuel_saved_t),
        ),
        (
            "ALS on [h/yr]",
            format!("{:.0}", b.als_on_hours),
            format!("{:.0}", s.als_on_hours),
        ),
        (
            "capital cost [USD]",
            format!("{:.0}", b.capital_usd),
            format!("{:.0}", s.capital_usd),
        ),
        (
            "NPV [USD]",
            format!("{:.0}", b.npv_usd),
            format!("{:.0}", s.npv_usd),
        ),
        (
            "simple payback [yr]",
            fmt_opt(b.payback_yr, 2),
            fmt_opt(s.payback_yr, 2),
        ),
    ];
    for (k, a, c) in std::iter::once(law).chain(variables).chain(kpis) {
        m.push_str(&format!("| {k} | {a} | {c} |\n"));
    }
    for g in &GAINS {
        m.push_str(&format!(
            "| controller gain | {} | {} |\n",
            g.show(&d.gains),
            g.show(&s.design.gains),
        ));
    }
    m.push_str(&format!("\nStart design: {}.\n", s.status));
    if let Some(c) = &ex.study_gains_checks {
        m.push_str(&format!(
            "\nControl co-design: the optimiser retuned the controller gains. With the study's \
             `[controllers]` gains this design {}.\n",
            codesign_sentence(c)
        ));
    }
    m.push_str(&format!(
        "\nVariables on a bound: {}.\n",
        if outcome.bound_active.is_empty() {
            "none".to_string()
        } else {
            outcome.bound_active.join(", ")
        }
    ));
    if outcome
        .bound_active
        .iter()
        .any(|b| b.starts_with("d_pipe_m (upper)"))
    {
        m.push_str("In this model a larger pipe never costs fuel, so with the fuel objective the pipe diameter sits on its upper bound; the NPV objective prices the pipe.\n");
    }
    m
}

/// The transient checks of the optimum (MODEL.md §4.5).
fn transients_md(ex: &Exploration) -> String {
    let mut m = String::new();
    m.push_str("\n## Transient checks of the optimum (MODEL.md §4.5)\n\n");
    match &ex.checks {
        Some(c) => {
            let bins = c.bins_text();
            let at = if bins.contains(" and ") {
                "At the most demanding ALS-on bin of each air source"
            } else {
                "At the most demanding ALS-on bin"
            };
            m.push_str(&format!(
                "{at} ({bins}): {}.\n\n| run | bin | P_s dip [bar] | AFR min | max Δn/n_MCR [%] | settling [s] | passed |\n|---|---|---|---|---|---|---|\n",
                if c.passed { "all limits hold".to_string() } else { format!("violated: {}", c.violations(", ")) }
            ));
            for f in &c.runs {
                let (condition, speed_kn) = c.bin_of(&f.scenario);
                m.push_str(&format!(
                    "| {} | {condition} {speed_kn:.1} kn | {:.4} | {:.2} | {:.3} | {} | {} |\n",
                    f.scenario,
                    f.P_s_dip / 1e5,
                    f.AFR_min,
                    100.0 * f.max_dn_rel,
                    fmt_opt(f.t_settle, 1),
                    f.passed
                ));
            }
        }
        None => m.push_str("The optimum never runs the ALS, so there is no transient to check.\n"),
    }
    m
}

/// The searches run, one row per assist law.
fn searches_md(outcome: &Outcome) -> String {
    let mut m = String::new();
    m.push_str("\n## Searches\n\n| assist law | free variables | designs evaluated | best fuel saved [t/yr] | note |\n|---|---|---|---|---|\n");
    for s in &outcome.searches {
        let name = if super::supply_section::compares(outcome) {
            s.label()
        } else {
            s.law.name().to_string()
        };
        m.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            name,
            s.free.join(", "),
            s.evaluations,
            fmt_opt(s.best.as_ref().map(|b| b.fuel_saved_t), 1),
            s.failure.clone().unwrap_or_default()
        ));
    }
    m.push_str(&format!(
        "\n{} designs evaluated over the profile in {:.1} s.\n",
        outcome.evaluations, outcome.wall_s
    ));
    m
}

/// The one-at-a-time sensitivity of the optimum.
fn sensitivity_md(ex: &Exploration) -> String {
    let mut m = String::new();
    m.push_str("\n## Sensitivity of the optimum (one at a time: ±20 %, efficiencies ±5 %)\n\n| parameter | study value | step | fuel saved low [t/yr] | high [t/yr] | NPV low [USD] | NPV high [USD] |\n|---|---|---|---|---|---|---|\n");
    for s in &ex.sensitivity {
        m.push_str(&format!(
            "| {} | {} {} | {} | {:.1} | {:.1} | {:.0} | {:.0} |\n",
            s.parameter,
            super::digits::round4(s.base_value),
            if s.unit == "-" { "" } else { s.unit.as_str() },
            s.step_text(),
            s.fuel_saved_low_t,
            s.fuel_saved_high_t,
            s.npv_low_usd,
            s.npv_high_usd
        ));
    }
    m
}

/// The anchor of a section heading: lower-case letters and digits, other runs as `-`.
fn slug(title: &str) -> String {
    let mut out = String::new();
    for c in title.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

/// The report's table of contents (its sections and figures), links to its tables, and links
/// to the other parts of the report folder when they are there: the start design over the
/// profile (`profile/`, from `evaluate --out`) and the transient runs (`transients/`, from
/// `simulate --all --out`). `dir` is the staging folder inside the report folder, so the parts
/// are looked for beside it.
fn contents(md: &str, dir: &Path) -> String {
    let sections: Vec<String> = md
        .lines()
        .filter_map(|l| l.strip_prefix("## "))
        .chain(["Figures"])
        .map(|t| format!("<a href=\"#{}\">{t}</a>", slug(t)))
        .collect();
    let mut nav = format!("<nav><p>Contents: {}.</p>\n", sections.join(" · "));
    let tables: Vec<String> = [
        "designs",
        "optimum_bins",
        "limit_prices",
        "sensitivity",
        "cii_path",
        "fueleu",
        "uncertainty_samples",
    ]
    .iter()
    .filter(|t| dir.join(format!("{t}.csv")).exists())
    .map(|t| format!("<a href=\"{t}.csv\">{t}</a> (<a href=\"{t}.parquet\">Parquet</a>)"))
    .collect();
    nav.push_str(&format!(
        "<p>Tables: {}; <a href=\"summary.json\">summary.json</a>, <a href=\"summary.md\">summary.md</a>.</p>\n",
        tables.join(", ")
    ));
    let folder = dir.parent().unwrap_or(dir);
    let parts: Vec<String> = [
        ("profile/summary.json", "the start design over the profile"),
        ("transients/", "every transient scenario of the study"),
    ]
    .iter()
    .filter(|(p, _)| folder.join(p).exists())
    .map(|(p, what)| format!("<a href=\"{p}\">{what}</a> (<code>{p}</code>)"))
    .collect();
    if !parts.is_empty() {
        nav.push_str(&format!(
            "<p>Other parts of this report: {}.</p>\n",
            parts.join("; ")
        ));
    }
    nav.push_str("</nav>\n");
    nav
}

/// Whether a table cell is a number (with an optional sign, thousands separators, a decimal
/// part or a trailing `%`): such cells are right-aligned, text cells left-aligned.
fn is_number(cell: &str) -> bool {
    let c = cell.trim().trim_end_matches('%').trim();
    // "1,214,048": every group after the first has three digits (up to a decimal point).
    let mut groups = c.split(',');
    let grouped = groups.next().is_some_and(|g| !g.is_empty())
        && groups.all(|g| {
            let int = g.split('.').next().unwrap_or("");
            int.len() == 3 && int.bytes().all(|b| b.is_ascii_digit())
        });
    let c = if grouped {
        c.replace(',', "")
    } else {
        c.to_string()
    };
    !c.is_empty() && c.parse::<f64>().is_ok_and(f64::is_finite) || c == "–"
}

/// `text` with each pair of backticks turned into `<code>…</code>`; an unpaired backtick stays.
fn inline_code(text: &str) -> String {
    let parts: Vec<&str> = text.split('`').collect();
    if parts.len() < 3 {
        return text.to_string();
    }
    let mut out = String::new();
    let pairs = (parts.len() - 1) / 2;
    for (i, p) in parts.iter().enumerate() {
        out.push_str(p);
        if i + 1 < parts.len() {
            let k = i / 2;
            out.push_str(match (i % 2, k < pairs) {
                (0, true) => "<code>",
                (1, true) => "</code>",
                _ => "`",
            });
        }
    }
    out
}

fn html(md: &str, figures: &[(String, String)], dir: &Path) -> Result<String, OutputError> {
    let mut h = String::from("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>airlube report</title>\n<style>body{font-family:sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;color:#222}table{border-collapse:collapse;margin:1em 0;max-width:100%}td,th{border:1px solid #bbb;padding:4px 8px;text-align:left;vertical-align:top}td.num,th.num{text-align:right;white-space:nowrap}code{font-size:90%;overflow-wrap:anywhere}figure{margin:2em 0}figure svg{max-width:100%;height:auto}figcaption{font-style:italic}</style></head><body>\n");
    // Minimal Markdown: headings, tables (first row as header cells; number cells right-aligned
    // and grouped by thousands, text cells left-aligned), "- " lists, paragraphs, `code`.
    let mut in_table = false;
    let mut in_list = false;
    for line in md.lines() {
        let esc = line
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        let esc = inline_code(&esc.replace("**", ""));
        let item = esc.strip_prefix("- ");
        if in_list && item.is_none() {
            h.push_str("</ul>\n");
            in_list = false;
        }
        if let Some(t) = item {
            if !in_list {
                h.push_str("<ul>\n");
                in_list = true;
            }
            h.push_str(&format!("<li>{t}</li>\n"));
        } else if let Some(t) = esc.strip_prefix("# ") {
            h.push_str(&format!("<h1>{t}</h1>\n"));
        } else if let Some(t) = esc.strip_prefix("## ") {
            h.push_str(&format!("<h2 id=\"{}\">{t}</h2>\n", slug(t)));
        } else if esc.starts_with("Verdict:") {
            h.push_str(&format!("<p>{esc}</p>\n{}", contents(md, dir)));
        } else if esc.starts_with('|') {
            if esc.starts_with("|---") {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                h.push_str("<table>\n");
                in_table = true;
            }
            let cells: Vec<&str> = esc.trim_matches('|').split('|').map(str::trim).collect();
            h.push_str("<tr>");
            for c in cells {
                let class = if is_number(c) { " class=\"num\"" } else { "" };
                h.push_str(&format!("<{tag}{class}>{}</{tag}>", group_thousands(c)));
            }
            h.push_str("</tr>\n");
        } else {
            if in_table {
                h.push_str("</table>\n");
                in_table = false;
            }
            if !esc.trim().is_empty() {
                h.push_str(&format!("<p>{esc}</p>\n"));
            }
        }
    }
    if in_table {
        h.push_str("</table>\n");
    }
    if in_list {
        h.push_str("</ul>\n");
    }
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for (stem, caption) in figures {
        let path = dir.join(format!("{stem}.svg"));
        let svg = fs::read_to_string(&path).map_err(|source| OutputError::Io { path, source })?;
        let svg = svg.trim_start_matches(|c| c != '<');
        let svg = match svg.find("<svg") {
            Some(i) => &svg[i..],
            None => svg,
        };
        h.push_str(&format!(
            "<figure>{svg}<figcaption>{caption}</figcaption></figure>\n"
        ));
    }
    h.push_str("</body></html>\n");
    Ok(h)
}

/// Writes the whole report into `dir`, a staging folder of [`crate::outdir::OutDir::publish`].
pub fn write_report(
    study: &Study,
    profile: &Profile,
    outcome: &Outcome,
    ex: &Exploration,
    dir: &Path,
) -> Result<(), OutputError> {
    let meta = ex
        .provenance
        .as_ref()
        .map(Provenance::key_values)
        .unwrap_or_default();
    let write_table = |df: &mut polars::prelude::DataFrame, dir: &Path, stem: &str| {
        write_table_with_metadata(df, dir, stem, &meta)
    };
    let mut designs = designs_table(outcome)?;
    write_table(&mut designs, dir, "designs")?;
    let margins = match outcome.best.design.apply(&study.plant) {
        Ok(plant) => super::margins_section::margin_columns(&outcome.best_eval, &plant),
        Err(_) => Vec::new(),
    };
    let mut bins = bin_table_with(&outcome.best_eval, margins)?;
    write_table(&mut bins, dir, "optimum_bins")?;
    let mut sens = sensitivity_table(&ex.sensitivity)?;
    write_table(&mut sens, dir, "sensitivity")?;
    if let Some(lp) = &ex.limit_prices {
        write_table(&mut limit_prices_table(lp)?, dir, "limit_prices")?;
    }
    super::uncertainty_section::write_samples_table(outcome, dir, &meta)?;
    let mut figs = super::optimise_figures::figures(study, outcome, ex, dir)?;
    if let Some(c) = &ex.regulatory {
        let whose = format!(
            "the optimum ({})",
            super::evaluation_figures::design_tag(&outcome.best.design)
        );
        figs.extend(write_regulation(c, dir, &meta, &whose)?);
    }
    let md = summary_md(study, profile, outcome, ex);
    let write = |name: &str, bytes: &[u8]| {
        let p: PathBuf = dir.join(name);
        write_atomic(&p, bytes).map_err(io_err(&p))
    };
    write("summary.md", md.as_bytes())?;
    write("index.html", html(&md, &figs, dir)?.as_bytes())?;
    let json = summary_json(study, profile, outcome, ex);
    let text = json_text(&dir.join("summary.json"), &json)?;
    write("summary.json", text.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::is_number;

    #[test]
    fn numbers_with_thousands_separators_are_numbers_and_lists_are_not() {
        for n in [
            "1,214,048",
            "-611,388",
            "1,214,048.5",
            "0.1323",
            "2.97 %",
            "–",
            "-3",
        ] {
            assert!(is_number(n), "{n}");
        }
        for t in ["0.1, 0.2", "1,2", "laden 12.5 kn", ",100", "12,3456", ""] {
            assert!(!is_number(t), "{t}");
        }
    }
}
