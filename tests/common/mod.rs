//! Helpers shared by the integration tests: the project root, the binary, scratch folders, the
//! JSON finiteness and unit checks and a small deterministic RNG. Each test crate uses a subset of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The project root (the manifest directory); integration tests also run with it as their
/// working directory.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The airlube binary of this build, to run in the project root.
pub fn airlube() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_airlube"));
    c.current_dir(root());
    c
}

/// A path `<tag>-<name>-<pid>-<n>` in the build's test scratch folder, unique per process and
/// call, with nothing at it: removed if a previous run left it, not created (for commands that
/// must create their output folder themselves).
pub fn scratch_path(tag: &str, name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let base = Path::new(env!("CARGO_TARGET_TMPDIR"));
    std::fs::create_dir_all(base).unwrap();
    let dir = base.join(format!(
        "{tag}-{name}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A fresh, empty folder at [`scratch_path`].
pub fn scratch_dir(tag: &str, name: &str) -> PathBuf {
    let dir = scratch_path(tag, name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every number in `v` finite; `null` only at the keys in `nullable` (serde_json writes NaN and
/// ±inf as `null`) and at `value` and `margin` of a limit check that was not measured (one that
/// states its `value_at_least`: a run that never settled).
pub fn assert_finite_json(v: &serde_json::Value, path: &str, nullable: &[&str], what: &str) {
    use serde_json::Value;
    match v {
        Value::Null => {
            let leaf = path.rsplit('.').next().unwrap_or(path);
            assert!(
                nullable.contains(&leaf),
                "{what}: {path} is null (NaN or infinite?)"
            );
        }
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite(), "{what}: {path} = {n} is not finite");
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                assert_finite_json(item, &format!("{path}[{i}]"), nullable, what);
            }
        }
        Value::Object(map) => {
            let unmeasured = map.get("value_at_least").is_some_and(Value::is_number);
            for (k, item) in map {
                let open = unmeasured && (k == "value" || k == "margin") && item.is_null();
                if !open {
                    assert_finite_json(item, &format!("{path}.{k}"), nullable, what);
                }
            }
        }
        Value::Bool(_) | Value::String(_) => {}
    }
}

/// A count from the environment variable `name` (a test's size knob, e.g.
/// `AIRLUBE_MUTATIONS`), or `default` when it is unset; a value that is not a whole number
/// fails the test.
pub fn env_count(name: &str, default: usize) -> usize {
    match std::env::var(name) {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v:?}: expected a whole number")),
        Err(_) => default,
    }
}

/// A tiny deterministic RNG (xorshift64*, Vigna 2016) for the randomised tests: the same seed
/// gives the same sequence on every machine.
pub struct Rng(u64);

impl Rng {
    /// The generator of `seed` (mixed, and never zero: xorshift has a fixed point there).
    pub fn new(seed: u64) -> Self {
        Rng((seed ^ 0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// A uniformly chosen item of `items`, `None` if it is empty.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> Option<&'a T> {
        if items.is_empty() {
            None
        } else {
            Some(&items[self.below(items.len())])
        }
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// The shipped study's `[design]` line that compares the three air supplies.
pub const AIR_SUPPLY_LINE: &str =
    "air_supply = { start = \"bleed\", choices = [\"bleed\", \"blower\", \"hybrid\"] }";

/// The text of a study without its `air_supply` line: the bleed-only optimisation, for tests of
/// the bleed concept's own behaviour (limit prices, co-design, fixed variables).
pub fn bleed_only(text: &str) -> String {
    let start = text
        .find(AIR_SUPPLY_LINE)
        .expect("the study compares the air supplies");
    let end = start + text[start..].find('\n').unwrap_or(text.len() - start);
    format!("{}{}", &text[..start], &text[end..])
}

/// The shipped study's text (`studies/bulker60k.toml`) with each `(from, to)` of `edit` applied
/// once (each `from` must occur).
pub fn shipped_text_with(edit: &[(&str, &str)]) -> String {
    let path = root().join("studies/bulker60k.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edit {
        assert!(text.contains(from), "study text lacks {from:?}");
        text = text.replacen(from, to, 1);
    }
    text
}

/// The shipped study with `edit` applied ([`shipped_text_with`]), parsed as if it were the file.
pub fn shipped_study_with(edit: &[(&str, &str)]) -> airlube::study::Study {
    let path = root().join("studies/bulker60k.toml");
    airlube::study::parse(&shipped_text_with(edit), &path).unwrap()
}

/// The shipped sample profile resolved against `s`'s plant.
pub fn sample_profile(s: &airlube::study::Study) -> airlube::profile::Profile {
    airlube::profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap()
}

/// Last `_`-separated words of a key that name a unit (`fuel_saved_t_per_yr`, `beta_frac`,
/// `AFR_min_nd`, `usd_per_eur`, `cii_required_g_per_t_nm`, …).
const UNIT_WORDS: [&str; 21] = [
    "m", "kw", "w", "frac", "kn", "s", "pa", "t", "usd", "yr", "h", "percent", "pct", "nd", "pu",
    "nm", "kwh", "mj", "eur", "co2", "co2e",
];
/// Qualifiers that may follow the unit: a statistic, the value with a limit relaxed.
const QUALIFIERS: [&str; 6] = ["_mean", "_p10", "_p50", "_p90", "_quantile", "_if_relaxed"];
/// Numbers that have no unit: counts and indices, calendar years, probabilities and quantile
/// levels.
const DIMENSIONLESS: [&str; 15] = [
    "evaluations",
    "samples",
    "seed",
    "year",
    "cii_year",
    "n_jacobians",
    "n_rhs_evaluations",
    "quantile",
    "quantile_sample",
    "probability_npv_positive",
    "design",
    "designs",
    "rows",
    "feasible_designs",
    "uncertain_samples",
];

/// The paths of every number in `v` whose key names no unit: not [`DIMENSIONLESS`], no unit
/// word at its end (after a [`QUALIFIERS`] suffix), not a value of an object that states its
/// `unit` beside it (a limit check or limit price: `value`, `limit`, `margin`, `relaxed_to`), and
/// not inside an object under a key that names the unit (`npv_usd: {mean, p10, p90}`:
/// `inherited`). The rule of the JSON outputs (README, "Tables").
pub fn numbers_without_unit(
    v: &serde_json::Value,
    path: &str,
    inherited: bool,
    out: &mut Vec<String>,
) {
    match v {
        serde_json::Value::Object(m) => {
            let has_unit = m.get("unit").is_some_and(serde_json::Value::is_string);
            for (k, x) in m {
                let p = format!("{path}.{k}");
                let numeric = x.is_number()
                    || x.as_array()
                        .is_some_and(|a| a.iter().any(serde_json::Value::is_number));
                let bare = QUALIFIERS
                    .iter()
                    .fold(k.as_str(), |k, q| k.strip_suffix(q).unwrap_or(k));
                let last = bare.rsplit('_').next().unwrap_or(bare);
                let unit_key = UNIT_WORDS.contains(&last.to_ascii_lowercase().as_str());
                let named = unit_key
                    || inherited
                    || DIMENSIONLESS.contains(&k.as_str())
                    || has_unit
                        && ["value", "limit", "margin", "relaxed_to", "value_at_least"]
                            .contains(&k.as_str());
                if numeric && !named {
                    out.push(p.clone());
                }
                numbers_without_unit(x, &p, unit_key, out);
            }
        }
        serde_json::Value::Array(a) => {
            for x in a {
                numbers_without_unit(x, &format!("{path}[]"), inherited, out);
            }
        }
        _ => {}
    }
}
