//! `[condition.<name>]` tables: the draft-dependent data of each loading condition and its
//! resistance method (MODEL.md §1.4, §3) and sea margin (§7.1), validated into
//! [`LoadingCondition`]s with the P19 regression fitted for the regression method (§1.4.2).
//!
//! `method = "regression"` (the default) takes the keys of MODEL.md §3; `"holtrop_mennen"` a
//! `[condition.<name>.holtrop_mennen]` table of principal particulars (§1.4.4), refused only where
//! a term of the method is undefined (outside its statistical data with a warning, §7.1); `"table"` a `[condition.<name>.table]` of speeds and resistances
//! or effective powers (§1.4.5).

use std::collections::BTreeMap;

use toml::Spanned;

use super::input::{format_number, Bound, Checker, InputError, Interval};
use super::raw::{Num, RawCondition, RawHoltropMennen, RawResistanceTable, Text};
use crate::model::hull::fit_condition;
use crate::model::resistance::holtrop_mennen::{self as hm, block_coefficient};
use crate::model::resistance::Method;
use crate::params::ship::{
    draft_rule, BLOCK_COEFFICIENT, CONDITION_RELATIVE_ROTATIVE_EFFICIENCY, FORM_FACTOR,
    RELATIVE_ROTATIVE_EFFICIENCY, SEA_MARGIN, THRUST_DEDUCTION, TRANSVERSE_AREA_M2, WAKE_FRACTION,
    WAVE_COEFFICIENT_REF,
};
use crate::params::{Environment, Hull, LoadingCondition, Propeller};
use crate::units::{kn_to_mps, mps_to_kn};

/// Highest ship speed of a Holtrop–Mennen speed range or a table [kn] (the CLI's `--speed-kn`
/// limit).
const MAX_SPEED_KN: f64 = 40.0;
/// Most table rows (a model test or trial has tens of speeds).
const MAX_TABLE_ROWS: usize = 200;

/// Every `[condition.<name>]`; `root` is the checker of the top level.
pub(super) fn conditions(
    table: &Spanned<BTreeMap<Text, RawCondition>>,
    root: &Checker<'_>,
    env: &Environment,
    hull: &Hull,
    prop: &Propeller,
) -> Result<Vec<LoadingCondition>, InputError> {
    if table.get_ref().is_empty() {
        return Err(root.key_error(
            "condition",
            table.span(),
            "at least one loading condition [condition.<name>] (e.g. laden, ballast)",
        ));
    }
    let parent = root.table("condition");
    table
        .get_ref()
        .iter()
        .map(|(name, r)| {
            parent.non_empty(name.get_ref(), name, "loading condition name")?;
            let c = parent.table(name.get_ref());
            let mut cond = condition(name, r, &c, env, hull, prop)?;
            cond.k = fit_condition(env, hull, &cond).map_err(|e| {
                parent.key_error(
                    name.get_ref(),
                    name.span(),
                    format!("data from which the resistance regression (P19) can be fitted ({e})"),
                )
            })?;
            Ok(cond)
        })
        .collect()
}

/// One condition by its method, `k` not yet fitted.
fn condition(
    name: &Text,
    r: &RawCondition,
    c: &Checker<'_>,
    env: &Environment,
    hull: &Hull,
    prop: &Propeller,
) -> Result<LoadingCondition, InputError> {
    let methods = [("regression", 0), ("holtrop_mennen", 1), ("table", 2)];
    let method = match &r.method {
        Some(m) => c.choice("method", m, &methods, "resistance method")?,
        None => 0,
    };
    let only = |key: &str, present: bool, wanted: &str| -> Result<(), InputError> {
        if present {
            Err(c.key_error(
                key,
                name.span(),
                format!("only with method = {wanted:?} (this condition's method is another)"),
            ))
        } else {
            Ok(())
        }
    };
    only(
        "holtrop_mennen",
        r.holtrop_mennen.is_some() && method != 1,
        "holtrop_mennen",
    )?;
    only("table", r.table.is_some() && method != 2, "table")?;
    let a_t = c.spec(&TRANSVERSE_AREA_M2, &r.transverse_area_m2)?;
    let mut cond = match method {
        1 => {
            for (key, v) in [
                ("draft_m", &r.draft_m),
                ("block_coefficient", &r.block_coefficient),
                ("form_factor", &r.form_factor),
                ("wave_coefficient_ref", &r.wave_coefficient_ref),
            ] {
                only(key, v.is_some(), "regression")?;
            }
            let raw = required_table(c, name, "holtrop_mennen", &r.holtrop_mennen)?;
            holtrop_mennen(r, raw, &c.table("holtrop_mennen"), c, env, hull, prop)?
        }
        _ => {
            if method == 2 {
                for (key, v) in [
                    ("form_factor", &r.form_factor),
                    ("wave_coefficient_ref", &r.wave_coefficient_ref),
                ] {
                    only(key, v.is_some(), "regression")?;
                }
            }
            regression(name, r, c, hull, prop, method == 2)?
        }
    };
    if method == 2 {
        let raw = required_table(c, name, "table", &r.table)?;
        cond.method = table(raw, &c.table("table"))?;
    }
    cond.name = name.get_ref().clone();
    cond.a_t = a_t;
    cond.sea_margin = match &r.sea_margin {
        Some(v) => c.spec(&SEA_MARGIN, v)?,
        None => 0.0,
    };
    Ok(cond)
}

/// `key` of `c`, which the method requires.
fn required<'r>(
    c: &Checker<'_>,
    name: &Text,
    key: &str,
    v: &'r Option<Num>,
) -> Result<&'r Num, InputError> {
    v.as_ref().ok_or_else(|| {
        c.key_error(
            key,
            name.span(),
            "required key for this condition's method, missing",
        )
    })
}

/// The sub-table `key` of `c`, which the method requires.
fn required_table<'r, T>(
    c: &Checker<'_>,
    name: &Text,
    key: &str,
    v: &'r Option<Spanned<T>>,
) -> Result<&'r T, InputError> {
    v.as_ref().map(Spanned::get_ref).ok_or_else(|| {
        c.key_error(
            key,
            name.span(),
            format!(
                "a [{}] table: required by this condition's method",
                c.key(key)
            ),
        )
    })
}

/// The regression method's keys (MODEL.md §1.4.1, §3); for a table only draft, block
/// coefficient and the propulsion factors.
fn regression(
    name: &Text,
    r: &RawCondition,
    c: &Checker<'_>,
    hull: &Hull,
    prop: &Propeller,
    for_table: bool,
) -> Result<LoadingCondition, InputError> {
    let req = |key: &str, v: &Option<Num>| required(c, name, key, v).cloned();
    let draft = c.rule(&draft_rule(hull.l_pp), &req("draft_m", &r.draft_m)?)?;
    let c_b = c.rule(
        &BLOCK_COEFFICIENT,
        &req("block_coefficient", &r.block_coefficient)?,
    )?;
    let (form_k, c_w_ref) = if for_table {
        (0.0, 0.0)
    } else {
        (
            c.spec(&FORM_FACTOR, &req("form_factor", &r.form_factor)?)?,
            c.spec(
                &WAVE_COEFFICIENT_REF,
                &req("wave_coefficient_ref", &r.wave_coefficient_ref)?,
            )?,
        )
    };
    let wake = wake_fraction(c, &req("wake_fraction", &r.wake_fraction)?)?;
    let thrust_deduction = thrust_deduction(c, &req("thrust_deduction", &r.thrust_deduction)?)?;
    let eta_r = match &r.relative_rotative_efficiency {
        Some(v) => relative_rotative_efficiency(c, v)?,
        None => prop.eta_r,
    };
    Ok(LoadingCondition {
        name: String::new(),
        method: Method::Regression,
        draft,
        c_b,
        form_k,
        c_w_ref,
        a_t: 0.0,
        wake,
        thrust_deduction,
        eta_r,
        k: [0.0; 3],
        sea_margin: 0.0,
    })
}

/// `wake_fraction` in [`WAKE_FRACTION`].
fn wake_fraction(c: &Checker<'_>, v: &Num) -> Result<f64, InputError> {
    c.spec(&WAKE_FRACTION, v)
}

/// `thrust_deduction` in [`THRUST_DEDUCTION`].
fn thrust_deduction(c: &Checker<'_>, v: &Num) -> Result<f64, InputError> {
    c.spec(&THRUST_DEDUCTION, v)
}

/// `relative_rotative_efficiency` in [`CONDITION_RELATIVE_ROTATIVE_EFFICIENCY`].
fn relative_rotative_efficiency(c: &Checker<'_>, v: &Num) -> Result<f64, InputError> {
    c.spec(&CONDITION_RELATIVE_ROTATIVE_EFFICIENCY, v)
}

/// A Holtrop–Mennen condition (MODEL.md §1.4.4): `h` checks the sub-table, `c` the condition.
fn holtrop_mennen(
    r: &RawCondition,
    raw: &RawHoltropMennen,
    h: &Checker<'_>,
    c: &Checker<'_>,
    env: &Environment,
    hull: &Hull,
    prop: &Propeller,
) -> Result<LoadingCondition, InputError> {
    let hm_hull = super::holtrop_mennen::particulars(raw, h, hull)?;
    let lo = kn_to_mps(h.in_range(
        "min_speed_kn",
        &raw.min_speed_kn,
        1.0,
        MAX_SPEED_KN,
        "kn",
        "lowest speed the study covers (profile bins, scenarios, plausibility checks)",
    )?);
    let lo_kn = mps_to_kn(lo);
    let hi = kn_to_mps(h.within(
        "max_speed_kn",
        &raw.max_speed_kn,
        Interval {
            lo: Bound::Open(lo_kn),
            hi: Bound::Closed(MAX_SPEED_KN),
        },
        "kn",
        "highest speed the study covers, above min_speed_kn",
    )?);
    let fn_max = hm::froude_number(env, &hm_hull, hi);
    let variant = hm_hull.variant;
    if fn_max > variant.max_froude() {
        return Err(h.error_at(
            "max_speed_kn",
            raw.max_speed_kn.span(),
            format!(
                "a Froude number at most {} for variant {:?} (Fn here {:.3})",
                format_number(variant.max_froude()),
                variant.name(),
                fn_max
            ),
        ));
    }
    let service = kn_to_mps(h.in_range(
        "service_speed_kn",
        &raw.service_speed_kn,
        lo_kn,
        mps_to_kn(hi),
        "kn",
        "speed of the wake estimate, within the fit range",
    )?);
    let est = hm::propulsion_factors(env, &hm_hull, prop.diameter, prop.ear, service);
    let wake = match &r.wake_fraction {
        Some(v) => wake_fraction(c, v)?,
        None => estimate(
            h,
            &raw.service_speed_kn,
            "wake_fraction",
            est.wake,
            WAKE_FRACTION.si_range(),
        )?,
    };
    let thrust_deduction = match &r.thrust_deduction {
        Some(v) => thrust_deduction(c, v)?,
        None => estimate(
            h,
            &raw.service_speed_kn,
            "thrust_deduction",
            est.thrust_deduction,
            THRUST_DEDUCTION.si_range(),
        )?,
    };
    let eta_r = match &r.relative_rotative_efficiency {
        Some(v) => relative_rotative_efficiency(c, v)?,
        None => estimate(
            h,
            &raw.service_speed_kn,
            "relative_rotative_efficiency",
            est.eta_r,
            RELATIVE_ROTATIVE_EFFICIENCY,
        )?,
    };
    Ok(LoadingCondition {
        name: String::new(),
        draft: hm::mean_draft(&hm_hull),
        c_b: block_coefficient(&hm_hull),
        form_k: hm::form_factor(&hm_hull) - 1.0,
        c_w_ref: 0.0,
        a_t: 0.0,
        wake,
        thrust_deduction,
        eta_r,
        k: [0.0; 3],
        sea_margin: 0.0,
        method: Method::HoltropMennen {
            hull: Box::new(hm_hull),
            speed_range: [lo, hi],
        },
    })
}

/// A propulsion factor estimated by HM82 (23)–(25), refused (at `at`) outside `range`.
fn estimate(
    h: &Checker<'_>,
    at: &Num,
    what: &str,
    x: f64,
    range: (f64, f64),
) -> Result<f64, InputError> {
    if (range.0..=range.1).contains(&x) {
        Ok(x)
    } else {
        Err(h.error_at(
            "service_speed_kn",
            at.span(),
            format!(
                "a hull whose Holtrop–Mennen estimate of {what} lies in [{}, {}] (here {x:.4}); \
                 or give {what} in the condition",
                format_number(range.0),
                format_number(range.1)
            ),
        ))
    }
}

/// A speed–resistance table (MODEL.md §1.4.5): speeds increasing in (0, 40] kn, at least 3 rows,
/// exactly one of resistances in [0, 50,000] kN and effective powers in [0, 500,000] kW.
fn table(raw: &RawResistanceTable, c: &Checker<'_>) -> Result<Method, InputError> {
    let rows = raw.speed_kn.get_ref();
    if !(3..=MAX_TABLE_ROWS).contains(&rows.len()) {
        return Err(c.error_at(
            "speed_kn",
            raw.speed_kn.span(),
            format!("3 to {MAX_TABLE_ROWS} speeds (the interpolant's end slopes use three rows)"),
        ));
    }
    let mut speeds = Vec::with_capacity(rows.len());
    for (i, v) in rows.iter().enumerate() {
        let last = speeds.last().copied().map_or(0.0, mps_to_kn);
        let kn = c
            .within(
                "speed_kn",
                v,
                Interval {
                    lo: Bound::Open(last),
                    hi: Bound::Closed(MAX_SPEED_KN),
                },
                "kn",
                "ship speed, increasing down the table",
            )
            .map_err(|e| at_element(e, i))?;
        speeds.push(kn_to_mps(kn));
    }
    // Effective power P_E [kW] at V [m/s] is the resistance P_E/V.
    let (key, values, is_power) = match (&raw.resistance_kn, &raw.effective_power_kw) {
        (Some(r), None) => ("resistance_kn", r, false),
        (None, Some(p)) => ("effective_power_kw", p, true),
        _ => {
            return Err(c.key_error(
                "resistance_kn",
                raw.speed_kn.span(),
                "exactly one of resistance_kn and effective_power_kw",
            ))
        }
    };
    if values.get_ref().len() != rows.len() {
        return Err(c.error_at(
            key,
            values.span(),
            format!("one value per speed ({} speeds)", rows.len()),
        ));
    }
    let (hi, unit) = if is_power { (5e5, "kW") } else { (5e4, "kN") };
    let resistances = values
        .get_ref()
        .iter()
        .zip(&speeds)
        .enumerate()
        .map(|(i, (x, &v))| {
            let y = c
                .in_range(key, x, 0.0, hi, unit, "calm-water value")
                .map_err(|e| at_element(e, i))?;
            Ok(if is_power { y * 1e3 / v } else { y * 1e3 })
        })
        .collect::<Result<Vec<f64>, InputError>>()?;
    Ok(Method::Table {
        speeds,
        resistances,
    })
}

/// `error` about the array `key` moved to its element `index` (`key[index]`).
fn at_element(error: InputError, index: usize) -> InputError {
    InputError {
        key: error.key.map(|k| format!("{k}[{index}]")),
        ..error
    }
}
