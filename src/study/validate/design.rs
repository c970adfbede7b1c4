//! `[design]`: the design space, the assist-law choice and the retunable controller gains.

use super::*;
use crate::study::variables::for_each_design_variable;

/// Generates [`design`] and [`DOMAINS`] from the declarations of [`for_each_design_variable!`]:
/// each variable validated in its domain, in the file's key order (the required variables, the
/// assist law, the optional variables, the air supply).
macro_rules! design_space {
    (
        required: [$({
            raw: $raw:ident,
            space: $space:ident,
            space_doc: $space_doc:literal,
            domain: $domain:path,
            resolution: $resolution:expr,
            $($rest:tt)*
        })*]
        optional: [$({
            raw: $optional_raw:ident,
            default: $default:expr,
            space: $optional:ident,
            space_doc: $optional_doc:literal,
            domain: $optional_domain:path,
            resolution: $optional_resolution:expr,
            $($more:tt)*
        })*]
    ) => {
        /// `[design]`: bounds inside each variable's physical domain, min ≤ start ≤ max, and a
        /// width max − min that is either 0 or at least the variable's resolution (see
        /// [`DesignDomain`]).
        pub(super) fn design(r: &RawDesign, c: &Checker<'_>) -> Result<DesignSpace, InputError> {
            $(
                let $space = design_var(
                    &r.$raw,
                    &c.table(stringify!($raw)),
                    &DesignDomain {
                        spec: &$domain,
                        resolution: $resolution,
                    },
                )?;
            )*
            let assist_law = law_choice(&r.assist_law, &c.table("assist_law"))?;
            $(
                let $optional = optional_var(
                    r.$optional_raw.as_ref(),
                    &c.table(stringify!($optional_raw)),
                    &DesignDomain {
                        spec: &$optional_domain,
                        resolution: $optional_resolution,
                    },
                    $default,
                )?;
            )*
            Ok(DesignSpace {
                $($space,)*
                assist_law,
                $($optional,)*
                air_supply: supply_choice(r.air_supply.as_ref(), &c.table("air_supply"))?,
                gains: [None; 4],
            })
        }

        /// The domains of the continuous design variables, in declaration order: the `[design]`
        /// table of the study-key reference.
        pub(super) const DOMAINS: &[&KeySpec] = &[$(&$domain,)* $(&$optional_domain,)*];
    };
}

for_each_design_variable!(design_space);

/// An optional continuous design variable: [`design_var`] when the study declares it, else fixed
/// at `default` (in the file's unit).
fn optional_var(
    r: Option<&RawVar>,
    c: &Checker<'_>,
    d: &DesignDomain,
    default: f64,
) -> Result<DesignVar, InputError> {
    match r {
        Some(r) => design_var(r, c, d),
        None => {
            let v = d.spec.to_si(default);
            Ok(DesignVar {
                start: v,
                min: v,
                max: v,
                fixed: true,
            })
        }
    }
}

/// The air-supply choice (MODEL.md §7.2, §7.3): non-empty, no repeats, start among the choices;
/// bleed only when the study does not declare it (the study then behaves as before the blower
/// existed).
fn supply_choice(r: Option<&RawLaw>, c: &Checker<'_>) -> Result<SupplyChoice, InputError> {
    let Some(r) = r else {
        return Ok(SupplyChoice {
            start: AirSupply::Bleed,
            choices: vec![AirSupply::Bleed],
        });
    };
    let all = AirSupply::ALL.map(|s| (s.name(), s));
    if r.choices.get_ref().is_empty() {
        return Err(c.error_at(
            "choices",
            r.choices.span(),
            "a non-empty array of air supplies (\"bleed\", \"blower\", \"hybrid\")",
        ));
    }
    let mut choices = Vec::new();
    for item in r.choices.get_ref() {
        let supply = c.choice("choices", item, &all, "air supply")?;
        if choices.contains(&supply) {
            return Err(c.error_at("choices", item.span(), "each air supply at most once"));
        }
        choices.push(supply);
    }
    let listed: Vec<(&str, AirSupply)> = choices.iter().map(|s| (s.name(), *s)).collect();
    let start = c.choice(
        "start",
        &r.start,
        &listed,
        "start supply; one of the choices",
    )?;
    Ok(SupplyChoice { start, choices })
}

/// Allowed bounds of each retunable gain, in [`GAINS`] order, in the file's unit: above zero
/// (the tuning search is on a logarithmic scale, and a loop with no gain is no loop) and no
/// wider than the `[controllers]` ranges.
const GAIN_DOMAINS: [(f64, f64, &str); 4] = [
    (0.01, 100.0, "ship-speed proportional gain"),
    (1e-4, 10.0, "ship-speed integral gain"),
    (0.01, 100.0, "bypass-valve proportional gain"),
    (0.01, 100.0, "bypass-valve integral gain"),
];

/// Allowed `[optimiser] gain_candidates`: each candidate costs one transient check of every
/// design that fails with the study's gains, so more than 64 would make a search take hours.
pub(super) const GAIN_CANDIDATES: (f64, f64) = (0.0, 64.0);

/// `gain_candidates` when the key is absent.
pub(super) const DEFAULT_GAIN_CANDIDATES: usize = 16;

/// Largest ratio max/min of a retunable gain's bounds (four decades).
const GAIN_MAX_RATIO: f64 = 1e4;

/// The `[design]` bounds of the retunable controller gains (control co-design): each optional
/// `{ min, max }` with 0 < min ≤ max, max/min ≤ 10⁴, containing the `[controllers]` value
/// (checked against the `[controllers]` key, already validated), which is the start.
pub(super) fn gain_space(
    r: &RawDesign,
    c: &Checker<'_>,
    rc: &RawControllers,
    ctrl_checker: &Checker<'_>,
) -> Result<[Option<DesignVar>; 4], InputError> {
    let ctrl_raw = [
        &rc.speed_kp,
        &rc.speed_ki_per_s,
        &rc.valve_kp,
        &rc.valve_ki_per_s,
    ];
    let raws = [
        &r.speed_kp,
        &r.speed_ki_per_s,
        &r.valve_kp,
        &r.valve_ki_per_s,
    ];
    let mut out = [None; 4];
    for (i, (raw, var)) in raws.iter().zip(GAINS).enumerate() {
        let Some(raw) = raw else { continue };
        let (lo, hi, what) = GAIN_DOMAINS[i];
        let t = c.table(var.key);
        let min = t.in_range(
            "min",
            &raw.min,
            lo,
            hi,
            var.unit,
            &format!("lower bound of the {what}"),
        )?;
        let max = t.in_range(
            "max",
            &raw.max,
            min,
            hi,
            var.unit,
            &format!("upper bound of the {what}; not below min"),
        )?;
        if max > GAIN_MAX_RATIO * min {
            return Err(t.error_at(
                "max",
                raw.max.span(),
                format!(
                    "upper bound of the {what}: at most {} × min = {} (four decades)",
                    format_number(GAIN_MAX_RATIO),
                    format_number(GAIN_MAX_RATIO * min)
                ),
            ));
        }
        // The [controllers] value is the search's start: it must lie within the bounds.
        let start = ctrl_checker.in_range(
            var.key,
            ctrl_raw[i],
            min,
            max,
            var.unit,
            &format!("{what}, within its [design] bounds: the start of the co-design search"),
        )?;
        out[i] = Some(DesignVar {
            start,
            min,
            max,
            fixed: max == min,
        });
    }
    Ok(out)
}

/// The physical domain of one continuous design variable: its range declaration (in
/// `crate::params`, where the plant's re-validation checks the same range) and resolution.
struct DesignDomain {
    /// Allowed range of `min`, `max` and `start`, unit, meaning and conversion to SI.
    spec: &'static KeySpec,
    /// Smallest non-zero width max − min: the optimiser scales every free variable to [0, 1],
    /// so bounds closer than this (down to one ulp apart) would be searched and mapped on a
    /// grid finer than the model can tell apart. Bounds equal to each other fix the variable
    /// (the optimiser does not move it, as with `fixed = true`); bounds closer than this but
    /// not equal are refused.
    resolution: f64,
}

/// One continuous design variable in its domain `d`.
fn design_var(r: &RawVar, c: &Checker<'_>, d: &DesignDomain) -> Result<DesignVar, InputError> {
    let (unit, what) = (d.spec.unit, d.spec.what);
    let range = Interval::closed(d.spec.lo, d.spec.hi);
    let min = c.within(
        "min",
        &r.min,
        range,
        unit,
        &format!("lower bound of the {what}"),
    )?;
    c.within(
        "max",
        &r.max,
        range,
        unit,
        &format!("upper bound of the {what}"),
    )?;
    let max = c.within(
        "max",
        &r.max,
        Interval::closed(min, d.spec.hi),
        unit,
        &format!("upper bound of the {what}; not below min"),
    )?;
    if max > min && max - min < d.resolution {
        let mut unit_sp = String::from(unit);
        if !unit_sp.is_empty() {
            unit_sp.insert(0, ' ');
        }
        return Err(c.error_at(
            "max",
            r.max.span(),
            format!(
                "upper bound of the {what}: equal to min = {} (the variable is then fixed) or at \
                 least {}{unit_sp} above it (narrower bounds cannot be searched)",
                format_number(min),
                format_number(d.resolution)
            ),
        ));
    }
    let start = c.in_range(
        "start",
        &r.start,
        min,
        max,
        unit,
        &format!("start value of the {what}; between min and max"),
    )?;
    Ok(DesignVar {
        start: d.spec.to_si(start),
        min: d.spec.to_si(min),
        max: d.spec.to_si(max),
        fixed: r.fixed,
    })
}

/// The assist-law choice: non-empty, no repeats, start among the choices.
fn law_choice(r: &RawLaw, c: &Checker<'_>) -> Result<LawChoice, InputError> {
    let laws = [AssistLaw::None, AssistLaw::Droop, AssistLaw::Astatic].map(|l| (l.name(), l));
    if r.choices.get_ref().is_empty() {
        return Err(c.error_at(
            "choices",
            r.choices.span(),
            "a non-empty array of assist laws (\"none\", \"droop\", \"astatic\")",
        ));
    }
    let mut choices = Vec::new();
    for item in r.choices.get_ref() {
        let law = c.choice("choices", item, &laws, "assist law")?;
        if choices.contains(&law) {
            return Err(c.error_at("choices", item.span(), "each assist law at most once"));
        }
        choices.push(law);
    }
    let listed: Vec<(&str, AssistLaw)> = choices.iter().map(|l| (l.name(), *l)).collect();
    let start = c.choice("start", &r.start, &listed, "start law; one of the choices")?;
    Ok(LawChoice { start, choices })
}
