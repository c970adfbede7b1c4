//! The per-bin table of the optimum in the optimisation report (summary.md, index.html): each
//! profile bin's condition, speed and hours, whether the policy runs the ALS there and why — or
//! why not: the binding limit, "saves no fuel", "outside the engine envelope" — its bleed fraction
//! and saving (MODEL.md §4.4). The same data as `optimum_bins.csv`.

use crate::evaluate::{BinResult, Evaluation};
use crate::plant::steady::Limit;
use crate::units::S_PER_H;

/// Why the policy runs the ALS in bin `b`, or why it does not.
pub fn bin_reason(b: &BinResult) -> String {
    if b.is_outside_envelope() || b.baseline.is_err() {
        return b.status();
    }
    match &b.als {
        None => "no ALS point (no bleed)".into(),
        Some(Err(e)) => format!("ALS point not solved: {e}"),
        Some(Ok(_)) if b.als_on => "feasible and saves fuel".into(),
        Some(Ok(p)) if !p.violated.is_empty() => {
            format!("binding limit: {}", Limit::names(&p.violated).join(", "))
        }
        Some(Ok(p)) if p.net_saving <= 0.0 => "saves no fuel".into(),
        Some(Ok(p)) => p.status.to_string(),
    }
}

/// Fuel saved in bin `b` as operated, main engine + gensets against the baseline [t/yr]; 0 for
/// a bin that is not in the fuel totals.
pub fn bin_fuel_saved_t(b: &BinResult) -> f64 {
    match (&b.baseline, b.engine_fuel()) {
        (Ok(base), Some(engine)) => b.hours * S_PER_H * (base.G_f - engine - b.genset_fuel()) / 1e3,
        _ => 0.0,
    }
}

/// The summary.md section "The optimum bin by bin".
pub fn bins_md(eval: &Evaluation) -> String {
    let mut m = String::from(
        "\n## The optimum bin by bin\n\nEach profile bin as operated by the policy \
         (`optimum_bins.csv` has every field): the ALS runs where its steady point is feasible \
         and saves fuel.\n\n| condition | speed [kn] | hours [h/yr] | ALS | why | β [-] | net \
         saving [%] | fuel saved [t/yr] |\n|---|---|---|---|---|---|---|---|\n",
    );
    for b in &eval.bins {
        m.push_str(&format!(
            "| {} | {:.1} | {:.0} | {} | {} | {:.4} | {:.3} | {:.2} |\n",
            b.condition,
            b.speed_kn,
            b.hours,
            if b.als_on { "on" } else { "off" },
            bin_reason(b),
            if b.als_on { b.beta } else { 0.0 },
            100.0 * b.net_saving(),
            bin_fuel_saved_t(b),
        ));
    }
    m
}

/// `cell` with its integer digits grouped by thousands (`1214048.5` → `1,214,048.5`) when it is
/// a plain decimal number of four or more integer digits; any other text unchanged.
pub fn group_thousands(cell: &str) -> String {
    let (sign, body) = match cell.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", cell),
    };
    let (int, frac) = match body.split_once('.') {
        Some((i, f)) => (i, Some(f)),
        None => (body, None),
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|c| c.is_ascii_digit());
    if !digits(int) || int.len() < 4 || frac.is_some_and(|f| !digits(f)) {
        return cell.to_string();
    }
    let mut grouped = String::new();
    for (i, c) in int.chars().enumerate() {
        if i > 0 && (int.len() - i) % 3 == 0 {
            grouped.push(',');
        }
        grouped.push(c);
    }
    match frac {
        Some(f) => format!("{sign}{grouped}.{f}"),
        None => format!("{sign}{grouped}"),
    }
}
