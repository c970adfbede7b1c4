//! The calibrated study file: the input study's text with the fitted and derived values replaced
//! in place (every other line, comment and alignment kept; `toml_edit`), each replaced value's
//! comment naming its source, and a comment block at the top of `[engine]` naming the table (file
//! name and SHA-256) and what was fitted, derived or held (MODEL.md §1.13).

use toml_edit::{DocumentMut, Item, Table, Value};

use super::{Calibration, Outcome};

/// Significant digits written for a fitted or derived value (far below any standard error).
const DIGITS: usize = 7;

/// `v` rounded to [`DIGITS`] significant digits.
fn rounded(v: f64) -> f64 {
    format!("{:.*e}", DIGITS - 1, v).parse().unwrap_or(v)
}

/// `v` rounded up at the [`DIGITS`]-th significant digit: IMEP_MCR, whose definition is the least
/// value that lets the engine make P_MCR at the MCR rack (MODEL.md §3, §4.6).
fn rounded_up(v: f64) -> f64 {
    let r = rounded(v);
    if r >= v {
        r
    } else {
        let step = 10f64.powi(v.abs().log10().floor() as i32 - (DIGITS as i32 - 1));
        rounded(r + step)
    }
}

/// Sets `key` of `table` to `v` (rounded), keeping the line's layout, with `note` as its comment;
/// a key the input lacks is appended to the table.
fn set(table: &mut Table, key: &str, v: f64, note: &str) {
    let new = Value::from(if key == "imep_mcr_bar" {
        rounded_up(v)
    } else {
        rounded(v)
    });
    let new_len = new.to_string().trim().len();
    match table.get_mut(key).and_then(Item::as_value_mut) {
        Some(val) => {
            let prefix = val
                .decor()
                .prefix()
                .and_then(|p| p.as_str())
                .map(String::from);
            let suffix = val.decor().suffix().and_then(|p| p.as_str()).unwrap_or("");
            let whole = val.to_string().len();
            let old_len = whole - suffix.len() - prefix.as_deref().map_or(0, str::len);
            let gap = suffix.len() - suffix.trim_start().len();
            let pad = (old_len + gap).saturating_sub(new_len).max(2);
            let mut replaced = new;
            if let Some(p) = prefix {
                replaced.decor_mut().set_prefix(p);
            }
            replaced
                .decor_mut()
                .set_suffix(format!("{}# {note}", " ".repeat(pad)));
            *val = replaced;
        }
        None => {
            let mut added = new;
            added.decor_mut().set_suffix(format!("  # {note}"));
            table.insert(key, Item::Value(added));
        }
    }
}

/// The mutable table `name` of the document, or why it is missing.
fn table<'d>(doc: &'d mut DocumentMut, name: &str) -> Result<&'d mut Table, String> {
    doc.get_mut(name)
        .and_then(Item::as_table_mut)
        .ok_or_else(|| format!("the study has no [{name}] table"))
}

/// The calibrated study text: `study_text` with the values of `cal` written in, the table named
/// `table_name` with SHA-256 `sha256`, and `[study] profile` set to `profile` (the same file, as
/// seen from the new study's folder) if given; `[study] name` gets the suffix `_calibrated`.
pub fn calibrated_text(
    study_text: &str,
    cal: &Calibration,
    table_name: &str,
    sha256: &str,
    profile: Option<&str>,
) -> Result<String, String> {
    let mut doc: DocumentMut = study_text
        .parse()
        .map_err(|e| format!("the study is not TOML: {e}"))?;
    {
        // A new name, so that the calibrated study's default report folder is not the input's.
        let study = table(&mut doc, "study")?;
        if let Some(val) = study.get_mut("name").and_then(Item::as_value_mut) {
            if let Some(old) = val.as_str() {
                let decor = val.decor().clone();
                *val = Value::from(format!("{old}_calibrated"));
                *val.decor_mut() = decor;
            }
        }
    }
    if let Some(path) = profile {
        let study = table(&mut doc, "study")?;
        if let Some(val) = study.get_mut("profile").and_then(Item::as_value_mut) {
            let decor = val.decor().clone();
            *val = Value::from(path);
            *val.decor_mut() = decor;
        }
    }
    let source = format!("fitted to {table_name}");
    let (mut fitted, mut held) = (Vec::new(), Vec::new());
    {
        let engine = table(&mut doc, "engine")?;
        for est in &cal.estimates {
            match &est.outcome {
                Outcome::Held { .. } => held.push(est.key),
                outcome @ Outcome::Fitted | outcome @ Outcome::AtBound => {
                    let se = match (outcome, est.standard_error) {
                        (_, Some(se)) => format!("± {:.3e}", se),
                        (Outcome::AtBound, _) => "at the bound of its range".into(),
                        _ => "no standard error".into(),
                    };
                    let note = format!("{source} ({se}; study value {})", est.start);
                    set(engine, est.key, est.value, &note);
                    fitted.push(est.key);
                }
            }
        }
        for d in cal.derived.iter().filter(|d| !d.key.contains('.')) {
            let note = format!("{} ({table_name}; study value {})", d.rule, d.start);
            set(engine, d.key, d.value, &note);
        }
        let header = format!(
            "# Calibrated by `airlube calibrate` to the load table {table_name}\n\
             # (SHA-256 {sha256}), MODEL.md §1.13:\n\
             # fitted: {}\n\
             # held at the study value (not determined by the table): {}\n\
             # derived: mcr_speed_rpm, mcr_power_kw (100 % row), imep_mcr_bar, nominal_air_flow_kg_per_s\n",
            if fitted.is_empty() { "none".to_string() } else { fitted.join(", ") },
            if held.is_empty() { "none".to_string() } else { held.join(", ") },
        );
        let first = engine.iter().next().map(|(k, _)| k.to_string());
        if let Some(mut key) = first.and_then(|k| engine.key_mut(&k)) {
            let old = key
                .leaf_decor()
                .prefix()
                .and_then(|p| p.as_str())
                .unwrap_or("")
                .to_string();
            key.leaf_decor_mut().set_prefix(format!("{header}{old}"));
        }
    }
    {
        let controllers = table(&mut doc, "controllers")?;
        for d in cal
            .derived
            .iter()
            .filter(|d| d.key.starts_with("controllers."))
        {
            let key = d.key.trim_start_matches("controllers.");
            let note = format!("{} (study value {})", d.rule, d.start);
            set(controllers, key, d.value, &note);
        }
    }
    if let Some(p) = &cal.pitch {
        let prop = table(&mut doc, "propeller")?;
        let note = format!(
            "fitted: design point {} on the MCR propeller curve ({:.2} rpm); study value {}",
            p.design_point, p.rpm, p.start
        );
        set(prop, "pitch_ratio", p.value, &note);
    }
    Ok(doc.to_string())
}
