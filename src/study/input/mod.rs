//! Input-file machinery shared by every TOML input of airlube (the study file, MODEL.md §3, and the
//! voyage profile, MODEL.md §4.4): one-line errors that name the file, line, key, value and the
//! allowed range; TOML parsing with byte spans; and the range checks.
//!
//! Two phases, as in ripgrep: [`deserialize`] turns the text into raw serde structs (numeric leaves
//! as [`toml::Spanned`]), translating TOML syntax and serde errors (unknown key, missing key, wrong
//! type) into [`InputError`]s; a [`Checker`] then validates each raw value against its physical
//! range, producing the same error type.

use std::fmt;
use std::path::{Path, PathBuf};

mod check;
mod parse;
mod read;

use crate::params::spec::ParamError;
pub use crate::params::spec::{format_number, Bound, Interval, KeySpec, Scale};
pub use check::Checker;
pub use parse::{deserialize, CountLimit};
pub use read::{read_text, MAX_PROFILE_BYTES, MAX_STUDY_BYTES};

/// Longest key or value text quoted in an error message \[characters\]; longer ones are cut and
/// end in `…`.
pub const MAX_QUOTED_CHARS: usize = 80;

/// Why an input file was refused (MODEL.md §3 data, §4.4 profiles), rendered on one line as
/// `studies/x.toml:42: engine.bore_m = -0.5: allowed: > 0 m (cylinder bore)`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct InputError {
    /// The file as named by the caller.
    pub file: PathBuf,
    /// 1-based line of the offending key or value, if the problem has one.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `engine.bore_m` or `scenario[2].t_on_s`.
    pub key: Option<String>,
    /// The offending value as written in the file.
    pub value: Option<String>,
    /// What would have been accepted (range, unit, meaning), or what was expected instead.
    pub allowed: String,
}

impl InputError {
    /// An error about the file as a whole (unreadable, not UTF-8, empty, …).
    pub fn file_level(file: &Path, line: Option<usize>, allowed: impl Into<String>) -> Self {
        InputError {
            file: file.to_path_buf(),
            line,
            key: None,
            value: None,
            allowed: allowed.into(),
        }
    }
}

impl InputError {
    /// The refusal of `file` for a parameter value its plant's validation found out of range
    /// (`crate::params::Plant::validate`): the key, the value in the key's unit and what is
    /// allowed, without a line (the value may be derived from several keys).
    pub fn from_param(file: &Path, e: ParamError) -> Self {
        InputError {
            file: file.to_path_buf(),
            line: None,
            key: Some(e.key),
            value: Some(e.value),
            allowed: e.allowed,
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_one_line(f, &self.file.display().to_string())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        f.write_str(": ")?;
        match (&self.key, &self.value) {
            (Some(key), Some(value)) => {
                write_one_line(f, &truncate(key))?;
                f.write_str(" = ")?;
                write_one_line(f, &truncate(value))?;
                f.write_str(": ")?;
            }
            (Some(key), None) => {
                write_one_line(f, &truncate(key))?;
                f.write_str(": ")?;
            }
            (None, Some(value)) => {
                f.write_str("near ")?;
                write_one_line(f, &truncate(value))?;
                f.write_str(": ")?;
            }
            (None, None) => {}
        }
        f.write_str("allowed: ")?;
        write_one_line(f, &self.allowed)
    }
}

/// Writes `s` with every control character (newline, tab, …) replaced by a space, so that an error
/// message is always one line whatever the file contained.
fn write_one_line(f: &mut fmt::Formatter<'_>, s: &str) -> fmt::Result {
    for ch in s.chars() {
        if ch.is_control() {
            f.write_str(" ")?;
        } else {
            write!(f, "{ch}")?;
        }
    }
    Ok(())
}

/// `s` cut to [`MAX_QUOTED_CHARS`] characters, with `…` appended if it was longer.
pub fn truncate(s: &str) -> String {
    if s.chars().count() > MAX_QUOTED_CHARS {
        let short: String = s.chars().take(MAX_QUOTED_CHARS).collect();
        format!("{short}…")
    } else {
        s.to_string()
    }
}

/// Longest identifier ([`Checker::identifier`]) \[characters\].
pub const MAX_IDENTIFIER_CHARS: usize = 64;

/// 1-based line number of `byte_offset` in `text` (offsets past the end give the last line).
pub fn line_of(text: &str, byte_offset: usize) -> usize {
    let end = byte_offset.min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
}

/// A TOML key as it appears in a dotted path: bare if it may be written bare, quoted otherwise.
pub fn key_segment(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        key.to_string()
    } else {
        format!("{key:?}")
    }
}
