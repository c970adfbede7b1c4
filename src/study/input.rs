//! Input-file machinery shared by every TOML input of airlube (the study file, MODEL.md §3, and the
//! voyage profile, MODEL.md §4.4): one-line errors that name the file, line, key, value and the
//! allowed range; TOML parsing with byte spans; and the range checks.
//!
//! Two phases, as in ripgrep: [`deserialize`] turns the text into raw serde structs (numeric leaves
//! as [`toml::Spanned`]), translating TOML syntax and serde errors (unknown key, missing key, wrong
//! type) into [`InputError`]s; a [`Checker`] then validates each raw value against its physical
//! range, producing the same error type.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Longest value text quoted in an error message [characters].
const MAX_VALUE_CHARS: usize = 60;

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

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_one_line(f, &self.file.display().to_string())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        f.write_str(": ")?;
        match (&self.key, &self.value) {
            (Some(key), Some(value)) => {
                write_one_line(f, key)?;
                f.write_str(" = ")?;
                write_one_line(f, value)?;
                f.write_str(": ")?;
            }
            (Some(key), None) => {
                write_one_line(f, key)?;
                f.write_str(": ")?;
            }
            (None, Some(value)) => {
                f.write_str("near ")?;
                write_one_line(f, value)?;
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

/// 1-based line number of `byte_offset` in `text` (offsets past the end give the last line).
pub fn line_of(text: &str, byte_offset: usize) -> usize {
    let end = byte_offset.min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
}

/// `x` for messages: rounded to 12 significant digits, then printed in its shortest form, so that
/// `0.1 * 192.0` reads `19.2`.
pub fn format_number(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    format!("{rounded}")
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

/// Reads `file` as UTF-8 text; a missing, unreadable or non-UTF-8 file is an [`InputError`].
pub fn read_text(file: &Path, what: &str) -> Result<String, InputError> {
    let bytes = std::fs::read(file).map_err(|e| {
        InputError::file_level(
            file,
            None,
            format!("a readable {what} (cannot read it: {e})"),
        )
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let valid = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let byte = bytes.get(at).copied().unwrap_or_default();
        InputError::file_level(
            file,
            Some(line_of(valid, at)),
            format!("UTF-8 text (invalid byte 0x{byte:02X} at byte offset {at})"),
        )
    })
}

/// Parses `text` as TOML and deserializes it into the raw structs `T`.
///
/// TOML syntax errors, an empty document, unknown keys (with the keys the table does accept),
/// missing keys and values of the wrong type become [`InputError`]s that carry the line, the dotted
/// key path and the value. `what` names the document in messages (e.g. `study file with tables
/// study, environment, …`).
pub fn deserialize<T>(text: &str, file: &Path, what: &str) -> Result<T, InputError>
where
    T: for<'de> Deserialize<'de>,
{
    let (doc, errors) = DeTable::parse_recoverable(text);
    if let Some(error) = errors.first() {
        let located = error
            .span()
            .and_then(|s| locate(doc.get_ref(), s.start, ""));
        return Err(InputError {
            file: file.to_path_buf(),
            line: error.span().map(|s| line_of(text, s.start)),
            key: located.map(|l| l.path),
            value: error.span().and_then(|s| source_text(text, &s)),
            allowed: format!("TOML syntax ({})", error.message()),
        });
    }
    if doc.get_ref().is_empty() {
        return Err(InputError::file_level(
            file,
            None,
            format!("a {what} (this file is empty: it defines no keys)"),
        ));
    }
    T::deserialize(toml::de::Deserializer::from(doc.clone()))
        .map_err(|e| translate_serde_error(&e, &doc, text, file))
}

/// A key found in the parsed document: its dotted path, the span of its value and whether that
/// value is a table.
struct Located {
    path: String,
    value_span: Range<usize>,
    is_table: bool,
}

/// The deepest key of `table` whose key or value span contains `offset`, with its dotted path.
/// Array elements get `[i]` (0-based) in the path.
fn locate(table: &DeTable<'_>, offset: usize, prefix: &str) -> Option<Located> {
    for (key, value) in table.iter() {
        let path = join_key(prefix, &key_segment(key.get_ref()));
        if let Some(found) = locate_value(value, offset, &path) {
            return Some(found);
        }
        if contains(&key.span(), offset) || contains(&value.span(), offset) {
            return Some(Located {
                path,
                value_span: value.span(),
                is_table: matches!(value.get_ref(), DeValue::Table(_)),
            });
        }
    }
    None
}

/// [`locate`] inside a value (a table or an array); `None` for scalars.
fn locate_value(value: &Spanned<DeValue<'_>>, offset: usize, path: &str) -> Option<Located> {
    match value.get_ref() {
        DeValue::Table(inner) => locate(inner, offset, path),
        DeValue::Array(items) => items.iter().enumerate().find_map(|(i, item)| {
            let item_path = format!("{path}[{i}]");
            locate_value(item, offset, &item_path).or_else(|| {
                contains(&item.span(), offset).then(|| Located {
                    path: item_path,
                    value_span: item.span(),
                    is_table: matches!(item.get_ref(), DeValue::Table(_)),
                })
            })
        }),
        _ => None,
    }
}

fn contains(span: &Range<usize>, offset: usize) -> bool {
    span.start <= offset && (offset < span.end || span.start == span.end)
}

fn join_key(prefix: &str, leaf: &str) -> String {
    if prefix.is_empty() {
        leaf.to_string()
    } else {
        format!("{prefix}.{leaf}")
    }
}

/// The text of `span` in `text`, trimmed and shortened for a message; `None` if the span is empty
/// or does not fall on character boundaries.
fn source_text(text: &str, span: &Range<usize>) -> Option<String> {
    let raw = text.get(span.clone())?.trim();
    if raw.is_empty() {
        return None;
    }
    if raw.chars().count() > MAX_VALUE_CHARS {
        let short: String = raw.chars().take(MAX_VALUE_CHARS).collect();
        Some(format!("{short}…"))
    } else {
        Some(raw.to_string())
    }
}

/// The text between the first pair of backticks of `msg`.
fn backticked(msg: &str) -> Option<&str> {
    let start = msg.find('`')? + 1;
    let len = msg[start..].find('`')?;
    Some(&msg[start..start + len])
}

/// Serde's list of expected names (`` `a` ``, `` `a` or `b` ``, `` one of `a`, `b` ``) as `a, b`.
fn expected_list(expected: &str) -> String {
    expected
        .trim_start_matches("one of ")
        .replace("` or `", "`, `")
        .replace('`', "")
}

/// Serde's description of an expected type, in the words of a TOML user.
fn describe_expected(expected: &str) -> String {
    match expected {
        "f64" | "f32" | "i64" | "u64" | "usize" | "i32" | "u32" => "a number".to_string(),
        "a boolean" => "true or false".to_string(),
        "a sequence" => "an array".to_string(),
        "a map" => "a table".to_string(),
        e if e.starts_with("struct ") => "a table".to_string(),
        e => e.to_string(),
    }
}

/// Describes a table for messages: `[engine]`, `scenario[2]` (an element of an array of tables),
/// or the top level.
fn table_name(path: &str) -> String {
    if path.is_empty() {
        "the top level".to_string()
    } else if path.ends_with(']') {
        path.to_string()
    } else {
        format!("[{path}]")
    }
}

/// Translates a serde error of the raw structs into an [`InputError`] located in `doc`.
fn translate_serde_error(
    error: &toml::de::Error,
    doc: &Spanned<DeTable<'_>>,
    text: &str,
    file: &Path,
) -> InputError {
    let msg = error.message();
    let span = error.span().filter(|s| *s != doc.span());
    let located = span
        .as_ref()
        .and_then(|s| locate(doc.get_ref(), s.start, ""));
    let line = span.as_ref().map(|s| line_of(text, s.start));
    let here = located.as_ref().map(|l| l.path.clone()).unwrap_or_default();
    let mut out = InputError {
        file: file.to_path_buf(),
        line,
        key: (!here.is_empty()).then(|| here.clone()),
        value: None,
        allowed: msg.to_string(),
    };
    if let Some(rest) = msg.strip_prefix("missing field ") {
        let field = backticked(rest).unwrap_or(rest);
        out.key = Some(join_key(&here, &key_segment(field)));
        out.allowed = format!("required key, missing from {}", table_name(&here));
    } else if let Some(rest) = msg.strip_prefix("unknown field ") {
        let field = backticked(rest).unwrap_or(rest);
        let seg = key_segment(field);
        let parent = match &located {
            Some(l) if l.path == seg || l.path.ends_with(&format!(".{seg}")) => {
                out.value = (!l.is_table)
                    .then(|| source_text(text, &l.value_span))
                    .flatten();
                l.path[..l.path.len() - seg.len()]
                    .trim_end_matches('.')
                    .to_string()
            }
            _ => here.clone(),
        };
        out.key = Some(join_key(&parent, &seg));
        let accepted = match rest.split_once(", expected ") {
            Some((_, list)) => expected_list(list),
            None => "none (this table takes no keys)".to_string(),
        };
        out.allowed = format!("a key of {}: {accepted}", table_name(&parent));
    } else if let Some(rest) = msg
        .strip_prefix("invalid type: ")
        .or_else(|| msg.strip_prefix("invalid value: "))
    {
        out.value = span.as_ref().and_then(|s| source_text(text, s));
        out.allowed = match rest.rsplit_once(", expected ") {
            Some((found, expected)) => {
                format!("{} (found {found})", describe_expected(expected))
            }
            None => rest.to_string(),
        };
    } else {
        out.value = span.as_ref().and_then(|s| source_text(text, s));
    }
    out
}

/// One end of an [`Interval`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// No limit on this side.
    Unbounded,
    /// The limit itself is excluded.
    Open(f64),
    /// The limit itself is allowed.
    Closed(f64),
}

/// A range of allowed values, e.g. `(0, 1]`; printed as `> 0`, `>= 1`, `in (0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: Bound,
    /// Upper end.
    pub hi: Bound,
}

impl Interval {
    /// `(0, ∞)`.
    pub const POSITIVE: Interval = Interval {
        lo: Bound::Open(0.0),
        hi: Bound::Unbounded,
    };
    /// `(0, 1]`: efficiencies.
    pub const UNIT_OPEN_CLOSED: Interval = Interval {
        lo: Bound::Open(0.0),
        hi: Bound::Closed(1.0),
    };
    /// `[0, 1)`: fractions such as wake and thrust deduction.
    pub const UNIT_CLOSED_OPEN: Interval = Interval {
        lo: Bound::Closed(0.0),
        hi: Bound::Open(1.0),
    };

    /// `[lo, ∞)`.
    pub fn at_least(lo: f64) -> Interval {
        Interval {
            lo: Bound::Closed(lo),
            hi: Bound::Unbounded,
        }
    }

    /// `[lo, hi]`.
    pub fn closed(lo: f64, hi: f64) -> Interval {
        Interval {
            lo: Bound::Closed(lo),
            hi: Bound::Closed(hi),
        }
    }

    /// Whether the finite number `x` lies in the interval.
    pub fn contains(&self, x: f64) -> bool {
        let lo_ok = match self.lo {
            Bound::Unbounded => true,
            Bound::Open(a) => x > a,
            Bound::Closed(a) => x >= a,
        };
        let hi_ok = match self.hi {
            Bound::Unbounded => true,
            Bound::Open(b) => x < b,
            Bound::Closed(b) => x <= b,
        };
        x.is_finite() && lo_ok && hi_ok
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Bound::{Closed, Open, Unbounded};
        match (self.lo, self.hi) {
            (Unbounded, Unbounded) => f.write_str("finite"),
            (Open(a), Unbounded) => write!(f, "> {}", format_number(a)),
            (Closed(a), Unbounded) => write!(f, ">= {}", format_number(a)),
            (Unbounded, Open(b)) => write!(f, "< {}", format_number(b)),
            (Unbounded, Closed(b)) => write!(f, "<= {}", format_number(b)),
            (lo, hi) => write!(f, "in {}, {}", lower_end(lo), upper_end(hi)),
        }
    }
}

/// `(a` or `[a` for the lower end of a printed interval.
fn lower_end(bound: Bound) -> String {
    match bound {
        Bound::Open(a) => format!("({}", format_number(a)),
        Bound::Closed(a) => format!("[{}", format_number(a)),
        Bound::Unbounded => "(-inf".to_string(),
    }
}

/// `b)` or `b]` for the upper end of a printed interval.
fn upper_end(bound: Bound) -> String {
    match bound {
        Bound::Open(b) => format!("{})", format_number(b)),
        Bound::Closed(b) => format!("{}]", format_number(b)),
        Bound::Unbounded => "inf)".to_string(),
    }
}

/// Validates the raw values of one table of an input file and turns failures into
/// [`InputError`]s with file, line (from the value's span), dotted key, value and allowed range.
///
/// Every check returns the value on success. `unit` is printed after the range (empty for
/// dimensionless values) and `what` in parentheses, e.g. `> 0 m (cylinder bore)`.
#[derive(Debug, Clone)]
pub struct Checker<'a> {
    file: &'a Path,
    text: &'a str,
    prefix: String,
}

impl<'a> Checker<'a> {
    /// A checker for the top level of `text`, read from `file`.
    pub fn new(file: &'a Path, text: &'a str) -> Self {
        Checker {
            file,
            text,
            prefix: String::new(),
        }
    }

    /// A checker for the sub-table `name` of this one (keys become `prefix.name.key`).
    pub fn table(&self, name: &str) -> Checker<'a> {
        Checker {
            file: self.file,
            text: self.text,
            prefix: join_key(&self.prefix, &key_segment(name)),
        }
    }

    /// A checker for element `index` (0-based) of the array of tables `name`
    /// (keys become `prefix.name[index].key`).
    pub fn element(&self, name: &str, index: usize) -> Checker<'a> {
        Checker {
            file: self.file,
            text: self.text,
            prefix: format!("{}[{index}]", join_key(&self.prefix, &key_segment(name))),
        }
    }

    /// The full dotted path of `key` in this table.
    pub fn key(&self, key: &str) -> String {
        join_key(&self.prefix, &key_segment(key))
    }

    /// An error about `key` located at `span` (its line, and its text as the value).
    pub fn error_at(
        &self,
        key: &str,
        span: Range<usize>,
        allowed: impl Into<String>,
    ) -> InputError {
        InputError {
            file: self.file.to_path_buf(),
            line: Some(line_of(self.text, span.start)),
            key: Some(self.key(key)),
            value: source_text(self.text, &span),
            allowed: allowed.into(),
        }
    }

    /// An error about `key` as a whole (a table, or a key that is missing), reported at the line of
    /// `span` without quoting a value.
    pub fn key_error(
        &self,
        key: &str,
        span: Range<usize>,
        allowed: impl Into<String>,
    ) -> InputError {
        InputError {
            value: None,
            ..self.error_at(key, span, allowed)
        }
    }

    /// `value` if it is finite and in `range`.
    pub fn within(
        &self,
        key: &str,
        value: &Spanned<f64>,
        range: Interval,
        unit: &str,
        what: &str,
    ) -> Result<f64, InputError> {
        let x = *value.get_ref();
        if range.contains(x) {
            Ok(x)
        } else {
            let finite = if x.is_finite() {
                ""
            } else {
                "a finite number "
            };
            Err(self.error_at(
                key,
                value.span(),
                format!("{finite}{range}{} ({what})", with_space(unit)),
            ))
        }
    }

    /// `value` if it is finite and > 0.
    pub fn positive(
        &self,
        key: &str,
        value: &Spanned<f64>,
        unit: &str,
        what: &str,
    ) -> Result<f64, InputError> {
        self.within(key, value, Interval::POSITIVE, unit, what)
    }

    /// `value` if it is finite and ≥ `lo`.
    pub fn at_least(
        &self,
        key: &str,
        value: &Spanned<f64>,
        lo: f64,
        unit: &str,
        what: &str,
    ) -> Result<f64, InputError> {
        self.within(key, value, Interval::at_least(lo), unit, what)
    }

    /// `value` if it is finite and in the closed range [`lo`, `hi`].
    pub fn in_range(
        &self,
        key: &str,
        value: &Spanned<f64>,
        lo: f64,
        hi: f64,
        unit: &str,
        what: &str,
    ) -> Result<f64, InputError> {
        self.within(key, value, Interval::closed(lo, hi), unit, what)
    }

    /// `value` if it is in (0, 1]: efficiencies.
    pub fn fraction_open_closed(
        &self,
        key: &str,
        value: &Spanned<f64>,
        what: &str,
    ) -> Result<f64, InputError> {
        self.within(key, value, Interval::UNIT_OPEN_CLOSED, "", what)
    }

    /// `value` if it is in [0, 1): wake, thrust deduction, bleed and loss fractions.
    pub fn fraction_closed_open(
        &self,
        key: &str,
        value: &Spanned<f64>,
        what: &str,
    ) -> Result<f64, InputError> {
        self.within(key, value, Interval::UNIT_CLOSED_OPEN, "", what)
    }

    /// `value` if it is a whole number in `range` (TOML `4` and `4.0` both count).
    pub fn integer(
        &self,
        key: &str,
        value: &Spanned<f64>,
        range: Interval,
        what: &str,
    ) -> Result<f64, InputError> {
        let x = *value.get_ref();
        if range.contains(x) && x.fract() == 0.0 {
            Ok(x)
        } else {
            Err(self.error_at(key, value.span(), format!("an integer {range} ({what})")))
        }
    }

    /// `value` if it is not empty (after trimming white space).
    pub fn non_empty(
        &self,
        key: &str,
        value: &Spanned<String>,
        what: &str,
    ) -> Result<String, InputError> {
        if value.get_ref().trim().is_empty() {
            Err(self.error_at(key, value.span(), format!("a non-empty string ({what})")))
        } else {
            Ok(value.get_ref().clone())
        }
    }

    /// The item of `choices` named `value`.
    pub fn choice<T: Copy>(
        &self,
        key: &str,
        value: &Spanned<String>,
        choices: &[(&str, T)],
        what: &str,
    ) -> Result<T, InputError> {
        choices
            .iter()
            .find(|(name, _)| name == value.get_ref())
            .map(|(_, item)| *item)
            .ok_or_else(|| {
                let names: Vec<String> = choices.iter().map(|(n, _)| format!("{n:?}")).collect();
                self.error_at(
                    key,
                    value.span(),
                    format!("one of {} ({what})", names.join(", ")),
                )
            })
    }
}

/// `" unit"`, or nothing for a dimensionless value.
fn with_space(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}
