//! Helpers shared by the integration tests: the project root, the binary, scratch folders, the
//! JSON finiteness check and a small deterministic RNG. Each test crate uses a subset of them.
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
/// ±inf as `null`).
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
            for (k, item) in map {
                assert_finite_json(item, &format!("{path}.{k}"), nullable, what);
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
