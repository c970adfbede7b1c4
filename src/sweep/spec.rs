//! What a sweep evaluates: the designs (a grid over the study's `[design]` variables, or Sobol'
//! or Latin-hypercube samples of its free variables) and the uncertain inputs (`--vary`), parsed
//! and bounded before any work, and recorded canonically for the spec hash of every shard.

use serde::{Deserialize, Serialize};

use super::{lhs, MAX_DESIGNS, MAX_GRID_COUNT, MAX_ROWS, MAX_UNCERTAIN_SAMPLES};
use crate::design::{Design, VARIABLES};
use crate::optimise::problem::DesignMap;
use crate::profile::{Profile, MAX_HOURS_PER_YEAR};
use crate::solve::sobol;
use crate::study::Study;
use crate::study::{ranges, Policy};

/// Seed offset of the uncertain-input samples, so that they do not repeat the design samples'
/// stream when both are Latin hypercubes of the same seed.
const UNCERTAIN_STREAM: u64 = 0x5EED_0F0B_5E4E_D1CE;

/// One axis of a design grid: a design variable from `lo` to `hi` (file units) in `count` points.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    /// Index of the variable in [`VARIABLES`].
    pub var: usize,
    /// First value (file units).
    pub lo: f64,
    /// Last value (file units).
    pub hi: f64,
    /// Number of points, ≥ 1 (1 only when `lo == hi`).
    pub count: usize,
}

/// How the designs are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum DesignSet {
    /// Full-factorial grid; the last axis varies fastest.
    Grid(Vec<GridAxis>),
    /// The first n unscrambled Sobol' points over the free variables.
    Sobol(usize),
    /// n Latin-hypercube points over the free variables (seeded).
    Lhs(usize),
}

/// An input the sweep treats as uncertain (`--vary KEY=lo:hi`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Uncertain {
    /// `[als_drag] max_drag_reduction` DR_max [-] (MODEL.md §1.4.3).
    DrMax,
    /// `[als_drag] saturation_thickness_m` t_0 \[m\] (MODEL.md §1.4.3).
    T0,
    /// Factor on every bin's hours of the profile [-] (MODEL.md §4.4).
    HoursScale,
    /// `[economics] fuel_price_usd_per_t` [USD/t].
    FuelPrice,
}

/// The uncertain inputs, their keys and their allowed ranges (the study's own bounds; the hours
/// factor from 0.1 up to a year of sailing).
pub const UNCERTAIN_KEYS: [(&str, Uncertain); 4] = [
    ("max_drag_reduction", Uncertain::DrMax),
    ("saturation_thickness_m", Uncertain::T0),
    ("hours_scale", Uncertain::HoursScale),
    ("fuel_price_usd_per_t", Uncertain::FuelPrice),
];

/// One `--vary`: a uniform range of an uncertain input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vary {
    /// The input.
    pub input: Uncertain,
    /// Lower end.
    pub lo: f64,
    /// Upper end (≥ `lo`).
    pub hi: f64,
}

/// The values of the uncertain inputs in one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputSample {
    /// DR_max [-].
    pub dr_max: f64,
    /// t_0 \[m\].
    pub t_0: f64,
    /// Factor on the profile hours [-].
    pub hours_scale: f64,
    /// Fuel price [USD/t].
    pub fuel_price_per_t: f64,
}

/// A parsed, bounded sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The designs.
    pub designs: DesignSet,
    /// The uncertain inputs (none: one nominal sample).
    pub vary: Vec<Vary>,
    /// Uncertain samples per design M.
    pub uncertain_samples: usize,
    /// Seed of the Latin hypercubes.
    pub seed: u64,
    /// Whether each design gets the transient checks of MODEL.md §4.5.
    pub transients: bool,
    /// Operating policy of the profile evaluation.
    pub policy: Policy,
}

/// The canonical record of a sweep (strings and integers only, so that it reads back exactly):
/// what the spec hash covers, copied into every shard record and the summary.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SpecRecord {
    /// Study name.
    pub study: String,
    /// SHA-256 of the study file.
    pub study_sha256: String,
    /// Profile name.
    pub profile: String,
    /// SHA-256 of the profile file.
    pub profile_sha256: String,
    /// "grid KEY=lo:hi:n,…", "sobol N" or "lhs N".
    pub designs: String,
    /// Assist law of every design (the study's start law).
    pub assist_law: String,
    /// "KEY=lo:hi" per uncertain input.
    pub vary: Vec<String>,
    /// Uncertain samples per design.
    pub uncertain_samples: usize,
    /// Seed, when the sweep draws anything at random (Latin-hypercube designs or uncertain
    /// inputs); `None` for a grid or Sobol' sweep without `--vary`, whose shards then merge
    /// whatever seed each was given.
    pub seed: Option<u64>,
    /// Transient checks on.
    pub transients: bool,
    /// Policy label.
    pub policy: String,
    /// The `--set KEY=VALUE` overrides of the study, in order (shards of one sweep must share
    /// them: the file hash alone does not say what was studied).
    pub overrides: Vec<String>,
}

impl SpecRecord {
    /// The sweep's provenance as Parquet key-value metadata (file and Arrow schema): the airlube
    /// version and commit, the study and profile with their SHA-256, the spec hash and the
    /// overrides. Only what the spec fixes — no date or command line — so that merged shards
    /// write the same files as one unsharded run.
    pub fn key_values(&self, spec_hash: &str) -> Vec<(String, String)> {
        let mut kv = vec![
            (
                "airlube.version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            (
                "airlube.commit".to_string(),
                env!("AIRLUBE_BUILD_COMMIT").to_string(),
            ),
            ("airlube.study".to_string(), self.study.clone()),
            (
                "airlube.study.sha256".to_string(),
                self.study_sha256.clone(),
            ),
            ("airlube.profile".to_string(), self.profile.clone()),
            (
                "airlube.profile.sha256".to_string(),
                self.profile_sha256.clone(),
            ),
            ("airlube.sweep.spec_hash".to_string(), spec_hash.to_string()),
        ];
        if !self.overrides.is_empty() {
            kv.push(("airlube.overrides".to_string(), self.overrides.join(" ")));
        }
        kv
    }
}

/// Parses a finite number of `what`.
fn number(text: &str, what: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("{what}: {text:?} is not a finite number")),
    }
}

/// Parses `--design-grid` (`KEY=lo:hi:count,…`) against the study's `[design]` ranges.
pub fn parse_grid(text: &str, study: &Study) -> Result<Vec<GridAxis>, String> {
    let map = DesignMap::with_supply(
        study,
        study.design.assist_law.start,
        study.design.air_supply.start,
    );
    let mut axes: Vec<GridAxis> = Vec::new();
    for item in text.split(',') {
        let flag = format!("--design-grid {item}");
        let (key, range) = item
            .split_once('=')
            .ok_or_else(|| format!("{flag}: expected KEY=lo:hi:count"))?;
        let key = key.trim();
        let var = VARIABLES.iter().position(|v| v.key == key).ok_or_else(|| {
            format!(
                "{flag}: unknown design variable {key:?} (allowed: {})",
                VARIABLES.map(|v| v.key).join(", ")
            )
        })?;
        if axes.iter().any(|a| a.var == var) {
            return Err(format!("{flag}: {key} appears twice"));
        }
        let parts: Vec<&str> = range.split(':').collect();
        let [lo, hi, count] = parts[..] else {
            return Err(format!("{flag}: expected KEY=lo:hi:count"));
        };
        let (lo, hi) = (number(lo, &flag)?, number(hi, &flag)?);
        let count = match count.trim().parse::<usize>() {
            Ok(n) if (1..=MAX_GRID_COUNT).contains(&n) => n,
            _ => {
                return Err(format!(
                    "{flag}: count {count:?}: allowed: a whole number 1–{MAX_GRID_COUNT}"
                ))
            }
        };
        let (d, scale) = (&map.vars[var], VARIABLES[var].si_per_file());
        let (min, max) = (d.min * scale.recip(), d.max * scale.recip());
        if d.fixed {
            return Err(format!(
                "{flag}: {key} is fixed in the study's [design] (at {})",
                d.start / scale
            ));
        }
        if lo > hi || lo * scale < d.min || hi * scale > d.max {
            return Err(format!(
                "{flag}: allowed: {min} ≤ lo ≤ hi ≤ {max} (the study's [design] {key} range)"
            ));
        }
        if (count == 1) != (lo == hi) {
            return Err(format!(
                "{flag}: count 1 needs lo = hi, and lo = hi needs count 1"
            ));
        }
        axes.push(GridAxis { var, lo, hi, count });
    }
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.count))
        .filter(|&n| n <= MAX_DESIGNS);
    if total.is_none() {
        return Err(format!(
            "--design-grid {text}: more than {MAX_DESIGNS} designs; split the range into several sweeps"
        ));
    }
    Ok(axes)
}

/// Parses one `--vary KEY=lo:hi` against the study's bounds and the profile's hours.
pub fn parse_vary(text: &str, profile: &Profile) -> Result<Vary, String> {
    let flag = format!("--vary {text}");
    let (key, range) = text
        .split_once('=')
        .ok_or_else(|| format!("{flag}: expected KEY=lo:hi"))?;
    let key = key.trim();
    let input = UNCERTAIN_KEYS
        .iter()
        .find(|(k, _)| *k == key)
        .map(|(_, u)| *u)
        .ok_or_else(|| {
            let keys: Vec<&str> = UNCERTAIN_KEYS.iter().map(|(k, _)| *k).collect();
            format!(
                "{flag}: unknown input {key:?} (allowed: {})",
                keys.join(", ")
            )
        })?;
    let (lo, hi) = range
        .split_once(':')
        .ok_or_else(|| format!("{flag}: expected KEY=lo:hi"))?;
    let (lo, hi) = (number(lo, &flag)?, number(hi, &flag)?);
    let ((min, max), what) = match input {
        Uncertain::DrMax => (
            ranges::max_drag_reduction(),
            "the study's range of max_drag_reduction",
        ),
        Uncertain::T0 => (
            ranges::saturation_thickness(),
            "the study's range of saturation_thickness_m [m]",
        ),
        Uncertain::HoursScale => (
            (0.1, MAX_HOURS_PER_YEAR / profile.total_hours()),
            "0.1 up to a year at sea with the profile's hours",
        ),
        Uncertain::FuelPrice => (
            ranges::fuel_price(),
            "the study's range of fuel_price_usd_per_t",
        ),
    };
    if !(min <= lo && lo <= hi && hi <= max) {
        return Err(format!("{flag}: allowed: {min} ≤ lo ≤ hi ≤ {max} ({what})"));
    }
    Ok(Vary { input, lo, hi })
}

impl SweepSpec {
    /// The number of designs.
    pub fn design_count(&self) -> usize {
        match &self.designs {
            DesignSet::Grid(axes) => axes.iter().map(|a| a.count).product(),
            DesignSet::Sobol(n) | DesignSet::Lhs(n) => *n,
        }
    }

    /// Whether an uncertain input changes the plant (DR_max or t_0): then every uncertain sample
    /// needs its own profile evaluation; otherwise one evaluation per design serves them all.
    pub fn varies_plant(&self) -> bool {
        self.vary
            .iter()
            .any(|v| matches!(v.input, Uncertain::DrMax | Uncertain::T0))
    }

    /// Checks the counts: uncertain samples in range, only with `--vary`, and at most
    /// [`MAX_ROWS`] rows in all.
    pub fn check_counts(&self) -> Result<(), String> {
        let m = self.uncertain_samples;
        if !(1..=MAX_UNCERTAIN_SAMPLES).contains(&m) {
            return Err(format!(
                "--uncertain-samples {m}: allowed: 1–{MAX_UNCERTAIN_SAMPLES}"
            ));
        }
        if m > 1 && self.vary.is_empty() {
            return Err(format!(
                "--uncertain-samples {m}: needs at least one --vary (without it every sample is the same)"
            ));
        }
        let n = self.design_count();
        if !(1..=MAX_DESIGNS).contains(&n) {
            return Err(format!("--samples {n}: allowed: 1–{MAX_DESIGNS}"));
        }
        if n.saturating_mul(m) > MAX_ROWS {
            return Err(format!(
                "{n} designs × {m} uncertain samples = {} rows: allowed at most {MAX_ROWS} in one sweep",
                n.saturating_mul(m)
            ));
        }
        Ok(())
    }

    /// Every design of the sweep, in sample order: the study's start design with the grid's or
    /// the sample's values (SI) in place, the study's start assist law and controller gains.
    pub fn designs(&self, study: &Study) -> Vec<Design> {
        let map = DesignMap::with_supply(
            study,
            study.design.assist_law.start,
            study.design.air_supply.start,
        );
        let unit_points = match &self.designs {
            DesignSet::Grid(axes) => return grid_designs(&map, axes),
            DesignSet::Sobol(n) => sobol::points(map.free.len(), *n),
            DesignSet::Lhs(n) => lhs::points(map.free.len(), *n, self.seed),
        };
        unit_points.iter().map(|x| map.design(x)).collect()
    }

    /// Whether the sweep draws anything at random: Latin-hypercube designs or uncertain inputs.
    pub fn uses_seed(&self) -> bool {
        matches!(self.designs, DesignSet::Lhs(_)) || !self.vary.is_empty()
    }

    /// The M uncertain samples, shared by every design (common random numbers): a Latin
    /// hypercube over the varied inputs, the others at the study's values (hours factor 1).
    pub fn input_samples(&self, study: &Study) -> Vec<InputSample> {
        let nominal = InputSample {
            dr_max: study.plant.als_drag.dr_max,
            t_0: study.plant.als_drag.t_0,
            hours_scale: 1.0,
            fuel_price_per_t: study.economics.fuel_price_per_t,
        };
        if self.vary.is_empty() {
            return vec![nominal; self.uncertain_samples];
        }
        let u = lhs::points(
            self.vary.len(),
            self.uncertain_samples,
            self.seed ^ UNCERTAIN_STREAM,
        );
        u.iter()
            .map(|x| {
                let mut s = nominal;
                for (v, &ui) in self.vary.iter().zip(x) {
                    let value = v.lo + ui * (v.hi - v.lo);
                    match v.input {
                        Uncertain::DrMax => s.dr_max = value,
                        Uncertain::T0 => s.t_0 = value,
                        Uncertain::HoursScale => s.hours_scale = value,
                        Uncertain::FuelPrice => s.fuel_price_per_t = value,
                    }
                }
                s
            })
            .collect()
    }

    /// The canonical record of this sweep of `study` over `profile` (file hashes given, and the
    /// `--set` overrides applied to the study).
    pub fn record(
        &self,
        study: &Study,
        profile: &Profile,
        hashes: (String, String),
        overrides: Vec<String>,
    ) -> SpecRecord {
        let designs = match &self.designs {
            DesignSet::Grid(axes) => format!(
                "grid {}",
                axes.iter()
                    .map(|a| format!("{}={}:{}:{}", VARIABLES[a.var].key, a.lo, a.hi, a.count))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
            DesignSet::Sobol(n) => format!("sobol {n}"),
            DesignSet::Lhs(n) => format!("lhs {n}"),
        };
        let key = |u: Uncertain| {
            UNCERTAIN_KEYS
                .iter()
                .find(|(_, v)| *v == u)
                .map_or("", |(k, _)| *k)
        };
        SpecRecord {
            study: study.name.clone(),
            study_sha256: hashes.0,
            profile: profile.name.clone(),
            profile_sha256: hashes.1,
            designs,
            assist_law: study.design.assist_law.start.name().to_string(),
            vary: self
                .vary
                .iter()
                .map(|v| format!("{}={}:{}", key(v.input), v.lo, v.hi))
                .collect(),
            uncertain_samples: self.uncertain_samples,
            seed: self.uses_seed().then_some(self.seed),
            transients: self.transients,
            policy: self.policy.label().to_string(),
            overrides,
        }
    }
}

/// The designs of a full-factorial grid (last axis fastest; the last point of an axis is exactly
/// its `hi`); variables not on the grid keep their start values.
fn grid_designs(map: &DesignMap, axes: &[GridAxis]) -> Vec<Design> {
    let total: usize = axes.iter().map(|a| a.count).product();
    let start = map.design(&vec![0.0; map.free.len()]);
    let base = map.vars.map(|d| d.start);
    (0..total)
        .map(|mut i| {
            let mut v = base;
            for a in axes.iter().rev() {
                let k = i % a.count;
                i /= a.count;
                let x = if k + 1 == a.count {
                    a.hi
                } else {
                    a.lo + (a.hi - a.lo) * (k as f64 / (a.count - 1) as f64)
                };
                v[a.var] = x * VARIABLES[a.var].si_per_file();
            }
            Design::from_values(v, start.assist_law, start.air_supply, start.gains)
        })
        .collect()
}

/// The value of design variable `var` of `d` in file units (the rating in kW).
pub fn file_value(d: &Design, var: usize) -> f64 {
    VARIABLES[var].to_file((VARIABLES[var].get)(d))
}
