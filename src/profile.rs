//! Voyage operating profiles (MODEL.md §4.4): how many hours per year the ship sails at each speed
//! in each loading condition, the input of the time-weighted profile aggregation.
//!
//! A profile file is TOML, units in the key names:
//!
//! ```toml
//! [profile]
//! name = "bulker60k_sample"
//! description = "MODEL.md §4.4 sample profile"   # optional
//!
//! [[condition]]
//! name = "partial"            # unique within the profile
//! base = "laden"              # optional: the study condition it derives from (default: name)
//! draft_m = 10.5              # optional: overrides the base draft; k is then refitted
//! speed_kn = [10.0, 10.5]
//! hours = [200.0, 300.0]      # hours per year, one per speed bin
//! resistance_margin = [0.0, 0.1]   # optional sea margin per bin, fraction added to the
//!                                  # calm-water resistance (default: the condition's sea_margin)
//! ```
//!
//! The same two phases and the same error type as study files ([`crate::study::input`]): the text
//! is deserialized into raw serde structs (unknown keys refused, every number with its span), then
//! validated against the study's [`Plant`] into SI values. Every refusal is an [`InputError`]
//! naming file, line, key, value and what is allowed; array elements are reported with their own
//! line and index (`condition[1].hours[3]`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::model::hull::{fit_condition, speed_range, wetted_surface};
use crate::model::resistance::Method;
use crate::params::ship::{MAX_DRAFT_PER_LPP, SEA_MARGIN};
use crate::params::{LoadingCondition, Plant};
use crate::study::input::{self, format_number, Bound, Checker, InputError, Interval};
use crate::units::{kn_to_mps, mps_to_kn};

/// Most speed bins a profile may hold over all its conditions: an input size guard (every bin is
/// one or two steady-state solves).
const MAX_BINS: usize = 10_000;
/// Most `[[condition]]` tables of a profile, counted before they are deserialized.
const MAX_CONDITIONS: usize = 64;
/// Most hours at sea in one year: 366 days × 24 h.
pub const MAX_HOURS_PER_YEAR: f64 = 8784.0;
/// Fewest hours of a bin that is sailed at all (36 s a year; a bin is 0 h or at least this):
/// a profile's resolution is hours, and a weight of 1e-310 h would turn its saving into
/// nothing and its payback into infinity.
pub const MIN_BIN_HOURS: f64 = 0.01;
/// Fewest hours at sea of a whole profile.
pub const MIN_HOURS_PER_YEAR: f64 = 1.0;
/// Key of the summed hours in errors about the whole profile.
const ALL_HOURS_KEY: &str = "condition[*].hours";

/// One speed bin of a profile condition (MODEL.md §4.4: condition, speed, hours h_k).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedBin {
    /// Ship speed V_s [m/s] (`speed_kn` × 1852/3600), within the resistance regression's range.
    pub speed: f64,
    /// Ship speed as written in the file \[kn\].
    pub speed_kn: f64,
    /// Hours per year sailed in this bin, h_k \[h\] (≥ 0).
    pub hours: f64,
    /// Sea margin m_sea of the bin [-], in [0, 1]: the fraction added to the calm-water
    /// resistance for weather and fouling, R_t = (1 + m_sea) R_calm (MODEL.md §7.1); the
    /// condition's `sea_margin` (default 0) if the file gives none.
    pub resistance_margin: f64,
}

/// One `[[condition]]` of a profile: a loading condition and its speed bins (MODEL.md §4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileCondition {
    /// Name of the profile condition, unique within the profile.
    pub name: String,
    /// The loading condition, fully resolved: the study's base condition with the draft override
    /// applied and, if the draft was overridden, the resistance regression k refitted (MODEL.md
    /// §1.4.2); only the draft differs from the base, and `condition.name` is [`Self::name`].
    pub condition: LoadingCondition,
    /// Speed bins in file order (non-empty, no speed twice).
    pub bins: Vec<SpeedBin>,
}

/// A validated voyage operating profile (MODEL.md §4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Profile name (`[profile] name`).
    pub name: String,
    /// The profile file, as given to [`load`] or [`parse`].
    pub path: PathBuf,
    /// Free-text description (`[profile] description`, empty if absent).
    pub description: String,
    /// Conditions in file order (at least one).
    pub conditions: Vec<ProfileCondition>,
}

impl Profile {
    /// Hours at sea per year over all bins, Σ_k h_k \[h\] (MODEL.md §4.4); > 0 for a validated profile.
    pub fn total_hours(&self) -> f64 {
        self.conditions
            .iter()
            .flat_map(|c| &c.bins)
            .map(|b| b.hours)
            .sum()
    }

    /// Number of speed bins over all conditions.
    pub fn bin_count(&self) -> usize {
        self.conditions.iter().map(|c| c.bins.len()).sum()
    }
}

/// Reads and validates the profile file `path` against the study plant `plant` (MODEL.md §4.4).
///
/// Errors: the file is missing, unreadable, not a regular file (a directory, FIFO, socket or
/// device is refused without being opened) or larger than [`input::MAX_PROFILE_BYTES`] (4 MiB,
/// ample for the 10,000-bin limit), not UTF-8, not TOML, or refused by [`parse`].
pub fn load(path: &Path, plant: &Plant) -> Result<Profile, InputError> {
    let text = input::read_text(path, "voyage profile file", input::MAX_PROFILE_BYTES)?;
    parse(&text, path, plant)
}

/// Validates the profile `text` against `plant`; `path` names it in errors (MODEL.md §4.4).
///
/// Refused: unknown, missing or wrongly typed keys; no conditions; a condition name used twice; a
/// base condition the study does not define (the message lists the study's); a profile condition
/// named after a study condition but derived from another; a draft override outside
/// (0, 0.1 L_pp], or so light that the wetted surface falls below the air-covered area; empty
/// bins; `speed_kn`, `hours` and `resistance_margin` of different lengths; a speed outside the
/// resistance regression's 5–16 kn (MODEL.md §1.4.2) or given twice in a condition; negative or
/// non-finite hours, or hours of a sailed bin below [`MIN_BIN_HOURS`]; a resistance margin
/// outside [0, 1]; more than 10,000 bins in all; and total hours below [`MIN_HOURS_PER_YEAR`] or
/// above the 8,784 h of a year (so does any single bin). Errors quote
/// only this file's text: the study's values and condition names are referred to by their keys.
pub fn parse(text: &str, path: &Path, plant: &Plant) -> Result<Profile, InputError> {
    let raw: RawProfile = input::deserialize(
        text,
        path,
        "voyage profile file with the tables profile, condition",
        &[input::CountLimit {
            key: "condition",
            max: MAX_CONDITIONS,
            what: "[[condition]] tables",
            why: "a profile has one per loading condition and draft",
        }],
    )?;
    let root = Checker::new(path, text);
    let head = root.table("profile");
    let name = head.non_empty("name", &raw.profile.name, "profile name")?;
    let description = raw
        .profile
        .description
        .map(Spanned::into_inner)
        .unwrap_or_default();

    let raw_conditions = raw.condition.get_ref();
    if raw_conditions.is_empty() {
        return Err(root.key_error(
            "condition",
            raw.condition.span(),
            "at least one [[condition]] table (a loading condition and its speed bins)",
        ));
    }
    check_size(raw_conditions, &root)?;
    let mut conditions: Vec<ProfileCondition> = Vec::with_capacity(raw_conditions.len());
    for (i, r) in raw_conditions.iter().enumerate() {
        let parsed = condition(r, &root.element("condition", i), plant, &conditions)?;
        conditions.push(parsed);
    }

    let profile = Profile {
        name,
        path: path.to_path_buf(),
        description,
        conditions,
    };
    check_total_hours(&profile, path)?;
    Ok(profile)
}

/// The whole profile file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProfile {
    profile: RawHeader,
    condition: Spanned<Vec<RawCondition>>,
}

/// `[profile]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeader {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<Spanned<String>>,
}

/// An array of numbers, with the span of the array and of every element.
type NumArray = Spanned<Vec<Spanned<f64>>>;

/// One `[[condition]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCondition {
    name: Spanned<String>,
    #[serde(default)]
    base: Option<Spanned<String>>,
    #[serde(default)]
    draft_m: Option<Spanned<f64>>,
    speed_kn: NumArray,
    hours: NumArray,
    #[serde(default)]
    resistance_margin: Option<NumArray>,
}

/// Refuses a profile of more than [`MAX_BINS`] bins before any bin is validated; a condition
/// counts its longest array.
fn check_size(raw: &[RawCondition], root: &Checker<'_>) -> Result<(), InputError> {
    let mut total = 0usize;
    for (i, r) in raw.iter().enumerate() {
        let longest = [
            Some(&r.speed_kn),
            Some(&r.hours),
            r.resistance_margin.as_ref(),
        ]
        .into_iter()
        .flatten()
        .map(|a| a.get_ref().len())
        .max()
        .unwrap_or(0);
        total = total.saturating_add(longest);
        if total > MAX_BINS {
            let c = root.element("condition", i);
            let value = if total == longest {
                format!("{longest} bins")
            } else {
                format!("{longest} bins ({total} in the profile so far)")
            };
            return Err(InputError {
                value: Some(value),
                ..c.key_error(
                    "speed_kn",
                    r.speed_kn.span(),
                    format!(
                        "at most {MAX_BINS} speed bins in the whole profile (input size guard)"
                    ),
                )
            });
        }
    }
    Ok(())
}

/// One `[[condition]]`, checked by `c`; `earlier` are the conditions before it in the file.
fn condition(
    r: &RawCondition,
    c: &Checker<'_>,
    plant: &Plant,
    earlier: &[ProfileCondition],
) -> Result<ProfileCondition, InputError> {
    let name = c.non_empty("name", &r.name, "profile condition name")?;
    if let Some(j) = earlier.iter().position(|p| p.name == name) {
        return Err(c.error_at(
            "name",
            r.name.span(),
            format!("a unique condition name (condition[{j}] is also called {name:?})"),
        ));
    }
    let base = base_condition(r, c, plant)?;
    let mut resolved = LoadingCondition {
        name: name.clone(),
        ..base.clone()
    };
    if let Some(draft) = &r.draft_m {
        if resolved.method != Method::Regression {
            return Err(c.error_at(
                "draft_m",
                draft.span(),
                "no draft override: the base condition's resistance method is not the regression \
                 method (MODEL.md §1.4); give the study a condition at this draft",
            ));
        }
        resolved.draft = c.within(
            "draft_m",
            draft,
            Interval {
                lo: Bound::Open(0.0),
                hi: Bound::Closed(MAX_DRAFT_PER_LPP * plant.hull.l_pp),
            },
            "m",
            "even-keel draft overriding the base condition's; at most 0.1 L_pp, as in the study",
        )
        .map_err(|e| InputError {
            // The range is derived from the study's hull.length_pp_m: say so, without its value.
            allowed: "> 0 m and at most 0.1 × the study's hull.length_pp_m (even-keel draft \
                      overriding the base condition's, as in the study)"
                .to_string(),
            ..e
        })?;
        let wetted = wetted_surface(&plant.hull, &resolved);
        if wetted < plant.als_drag.a_cov {
            return Err(c.error_at(
                "draft_m",
                draft.span(),
                "a draft whose wetted surface is at least the study's air-covered area \
                 als_drag.covered_area_m2",
            ));
        }
        resolved.k = fit_condition(&plant.env, &plant.hull, &resolved).map_err(|e| {
            c.error_at(
                "draft_m",
                draft.span(),
                format!("a draft at which the resistance regression (P19) can be fitted ({e})"),
            )
        })?;
    }
    let bins = bins(r, c, &resolved)?;
    Ok(ProfileCondition {
        name,
        condition: resolved,
        bins,
    })
}

/// The study condition a profile condition derives from: `base`, or its own name.
fn base_condition<'p>(
    r: &RawCondition,
    c: &Checker<'_>,
    plant: &'p Plant,
) -> Result<&'p LoadingCondition, InputError> {
    let choices: Vec<(&str, &LoadingCondition)> = plant
        .conditions
        .iter()
        .map(|k| (k.name.as_str(), k))
        .collect();
    match &r.base {
        Some(base) => {
            let found = c
                .choice("base", base, &choices, "a loading condition of the study")
                .map_err(|e| {
                    not_a_study_condition(e, "the name of a [condition.<name>] table of the study")
                })?;
            let shadowed = plant
                .condition(r.name.get_ref())
                .filter(|study| study.name != found.name);
            match shadowed {
                Some(_) => Err(c.error_at(
                    "base",
                    base.span(),
                    "absent or equal to name: this condition is named after a study condition, so \
                     it cannot derive from another; give it a name of its own",
                )),
                None => Ok(found),
            }
        }
        None => c
            .choice(
                "name",
                &r.name,
                &choices,
                "a loading condition of the study",
            )
            .map_err(|e| {
                not_a_study_condition(
                    e,
                    "the name of a [condition.<name>] table of the study, or give this condition \
                     base = one of them",
                )
            }),
    }
}

/// `e` (a refused choice among the study's conditions) with `allowed` in place of the list of
/// the study's condition names: an error about the profile quotes no text of the study file.
fn not_a_study_condition(e: InputError, allowed: &str) -> InputError {
    InputError {
        allowed: allowed.to_string(),
        ..e
    }
}

/// The speed bins of one condition `cond`, in file order, within its regression's speeds.
fn bins(
    r: &RawCondition,
    c: &Checker<'_>,
    cond: &LoadingCondition,
) -> Result<Vec<SpeedBin>, InputError> {
    let speeds = r.speed_kn.get_ref();
    if speeds.is_empty() {
        return Err(c.error_at(
            "speed_kn",
            r.speed_kn.span(),
            "at least one speed bin (a non-empty array of speeds in kn)",
        ));
    }
    same_length(c, "hours", &r.hours, speeds.len())?;
    if let Some(margins) = &r.resistance_margin {
        same_length(c, "resistance_margin", margins, speeds.len())?;
    }
    let (lowest, highest) = speed_range(cond);
    let (lowest_kn, highest_kn) = (
        format_number(mps_to_kn(lowest)),
        format_number(mps_to_kn(highest)),
    );

    let mut seen: HashMap<u64, usize> = HashMap::with_capacity(speeds.len());
    let mut out = Vec::with_capacity(speeds.len());
    for (j, (value, hours)) in speeds.iter().zip(r.hours.get_ref()).enumerate() {
        let speed_kn = *value.get_ref();
        let speed = kn_to_mps(speed_kn);
        if !(speed_kn.is_finite() && lowest <= speed && speed <= highest) {
            return Err(at_element(
                c.error_at(
                    "speed_kn",
                    value.span(),
                    format!(
                        "in [{lowest_kn}, {highest_kn}] kn (the speeds condition {:?}'s \
                         resistance method covers, MODEL.md §1.4, §7.1)",
                        cond.name
                    ),
                ),
                j,
            ));
        }
        // Speeds are finite and positive here, so equal speeds have equal bits.
        if let Some(first) = seen.insert(speed_kn.to_bits(), j) {
            return Err(at_element(
                c.error_at(
                    "speed_kn",
                    value.span(),
                    format!(
                        "each speed at most once per condition (speed_kn[{first}] is the same)"
                    ),
                ),
                j,
            ));
        }
        let sailed = format!(
            "hours per year at this speed: 0 (not sailed) or in [{}, {}] h",
            format_number(MIN_BIN_HOURS),
            format_number(MAX_HOURS_PER_YEAR)
        );
        let hours = c
            .in_range("hours", hours, 0.0, MAX_HOURS_PER_YEAR, "h", &sailed)
            .map_err(|e| at_element(e, j))?;
        if hours > 0.0 && hours < MIN_BIN_HOURS {
            let e = c.error_at("hours", r.hours.get_ref()[j].span(), sailed);
            return Err(at_element(e, j));
        }
        let margin = r
            .resistance_margin
            .as_ref()
            .and_then(|m| m.get_ref().get(j));
        let resistance_margin = match margin {
            Some(margin) => c
                .in_range(
                    "resistance_margin",
                    margin,
                    SEA_MARGIN.lo,
                    SEA_MARGIN.hi,
                    "",
                    "sea margin of this bin: fraction added to the calm-water resistance for \
                     weather and fouling (replaces the condition's sea_margin)",
                )
                .map_err(|e| at_element(e, j))?,
            None => cond.sea_margin,
        };
        out.push(SpeedBin {
            speed,
            speed_kn,
            hours,
            resistance_margin,
        });
    }
    Ok(out)
}

/// Refuses the array `key` unless it has `n` elements, one per speed bin.
fn same_length(c: &Checker<'_>, key: &str, array: &NumArray, n: usize) -> Result<(), InputError> {
    let found = array.get_ref().len();
    if found == n {
        Ok(())
    } else {
        Err(c.error_at(
            key,
            array.span(),
            format!("one element per speed_kn bin: {n} (found {found})"),
        ))
    }
}

/// Moves an error about an array key to its element `index` (`hours` → `hours[3]`).
fn at_element(error: InputError, index: usize) -> InputError {
    InputError {
        key: error.key.map(|k| format!("{k}[{index}]")),
        ..error
    }
}

/// Refuses a profile whose hours sum to less than [`MIN_HOURS_PER_YEAR`] (it would weigh
/// nothing) or to more than a year.
fn check_total_hours(profile: &Profile, path: &Path) -> Result<(), InputError> {
    let total = profile.total_hours();
    if (MIN_HOURS_PER_YEAR..=MAX_HOURS_PER_YEAR).contains(&total) {
        return Ok(());
    }
    Err(InputError {
        file: path.to_path_buf(),
        line: None,
        key: Some(ALL_HOURS_KEY.to_string()),
        value: Some(format!("{} h in total", format_number(total))),
        allowed: format!(
            "a total in [{}, {}] h per year over all bins (hours at sea in one year)",
            format_number(MIN_HOURS_PER_YEAR),
            format_number(MAX_HOURS_PER_YEAR)
        ),
    })
}
