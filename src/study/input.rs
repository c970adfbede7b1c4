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

/// Longest key or value text quoted in an error message [characters]; longer ones are cut and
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

/// Longest identifier ([`Checker::identifier`]) [characters].
pub const MAX_IDENTIFIER_CHARS: usize = 64;

/// 1-based line number of `byte_offset` in `text` (offsets past the end give the last line).
pub fn line_of(text: &str, byte_offset: usize) -> usize {
    let end = byte_offset.min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
}

/// `x` for messages, `%g`-style: rounded to 12 significant digits, then printed in its shortest
/// form, so that `0.1 * 192.0` reads `19.2`; in exponent form (`1e308`, `5e-324`, `1.1883e-6`)
/// when |x| ≥ 1e9 or 0 < |x| < 1e-4, so that no number takes more than about 20 characters.
pub fn format_number(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    let a = rounded.abs();
    if a.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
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

/// Largest study file read [bytes] (16 MiB): the shipped study is 14 kB; the cap only stops a
/// device, a growing file or a mistaken argument from exhausting memory.
pub const MAX_STUDY_BYTES: u64 = 16 * 1024 * 1024;

/// Largest voyage-profile file read [bytes] (4 MiB): 10,000 bins (the profile limit) of three
/// numbers each, written as `12.3456789, ` (at most ~20 bytes per number) take about 0.6 MB;
/// the rest leaves room for comments.
pub const MAX_PROFILE_BYTES: u64 = 4 * 1024 * 1024;

/// `n` bytes for messages: `16 MiB`, `512 kiB` or `100 bytes`.
fn format_bytes(n: u64) -> String {
    const KIB: u64 = 1024;
    const MIB: u64 = 1024 * 1024;
    if n >= MIB && n.is_multiple_of(MIB) {
        format!("{} MiB", n / MIB)
    } else if n >= KIB && n.is_multiple_of(KIB) {
        format!("{} kiB", n / KIB)
    } else {
        format!("{n} bytes")
    }
}

/// What a file that is not a regular file is, for messages.
fn file_kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
    }
    if t.is_dir() {
        "a directory"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Opens `file` for reading without blocking on a FIFO that replaced it after the first check.
fn open_for_reading(file: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(any(target_os = "linux", target_os = "android"))]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting; it
        // has no effect on the reads of a regular file.
        options.custom_flags(0o4000);
    }
    options.open(file)
}

/// Reads `file` as UTF-8 text of at most `max_bytes` bytes ([`MAX_STUDY_BYTES`],
/// [`MAX_PROFILE_BYTES`]); `what` names it in messages (`study file`).
///
/// The path is checked with `stat` (following symbolic links) before it is opened: a directory,
/// FIFO, socket or device is refused without being opened (opening a FIFO for reading would wait
/// for a writer forever, and a device such as `/dev/zero` never ends). The opened file is checked
/// again (`fstat`: still a regular file, not over the cap), and at most `max_bytes + 1` bytes are
/// read, so that a file that grows while it is read cannot exhaust memory either. A missing,
/// unreadable, non-regular, oversized or non-UTF-8 file is an [`InputError`] naming the file and
/// what is allowed.
pub fn read_text(file: &Path, what: &str, max_bytes: u64) -> Result<String, InputError> {
    use std::io::Read;
    let limit = format_bytes(max_bytes);
    let unreadable = |e: std::io::Error| {
        InputError::file_level(
            file,
            None,
            format!("a readable {what} (cannot read it: {e})"),
        )
    };
    let not_regular = |t: &std::fs::FileType| {
        InputError::file_level(
            file,
            None,
            format!(
                "a regular {what} of at most {limit} (this is {})",
                file_kind(t)
            ),
        )
    };
    let too_large = |len: String| {
        InputError::file_level(
            file,
            None,
            format!("a regular {what} of at most {limit} (this one has {len})"),
        )
    };
    let meta = std::fs::metadata(file).map_err(unreadable)?;
    if !meta.is_file() {
        return Err(not_regular(&meta.file_type()));
    }
    if meta.len() > max_bytes {
        return Err(too_large(format!("{} bytes", meta.len())));
    }
    let handle = open_for_reading(file).map_err(unreadable)?;
    let meta = handle.metadata().map_err(unreadable)?;
    if !meta.is_file() {
        return Err(not_regular(&meta.file_type()));
    }
    if meta.len() > max_bytes {
        return Err(too_large(format!("{} bytes", meta.len())));
    }
    // The capacity is bounded by the cap, whatever the metadata says.
    let capacity = usize::try_from(meta.len().min(max_bytes)).unwrap_or(0);
    let mut bytes = Vec::with_capacity(capacity.saturating_add(1));
    handle
        .take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(format!("more than {limit}: it grew while read")));
    }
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

/// A cap on the number of entries of one array or table of a document, checked on the parsed TOML
/// before it is deserialized into the raw structs (an input size guard).
#[derive(Debug, Clone, Copy)]
pub struct CountLimit<'a> {
    /// Dotted path of the array or table from the top level, bare keys only (`scenario`,
    /// `design.assist_law.choices`).
    pub key: &'a str,
    /// Most entries allowed.
    pub max: usize,
    /// What the entries are, plural (`transient scenarios`).
    pub what: &'a str,
    /// Why the cap is what it is, for the message.
    pub why: &'a str,
}

/// The value at the dotted `key` of `table` (bare segments), if present.
fn lookup<'t, 'i>(table: &'t DeTable<'i>, key: &str) -> Option<&'t Spanned<DeValue<'i>>> {
    let (head, rest) = match key.split_once('.') {
        Some((h, r)) => (h, Some(r)),
        None => (key, None),
    };
    let (_, value) = table.iter().find(|(k, _)| k.get_ref() == head)?;
    match (rest, value.get_ref()) {
        (None, _) => Some(value),
        (Some(rest), DeValue::Table(inner)) => lookup(inner, rest),
        _ => None,
    }
}

/// Refuses `doc` if an array or table named by `limits` has more entries than allowed.
fn check_counts(
    doc: &DeTable<'_>,
    text: &str,
    file: &Path,
    limits: &[CountLimit<'_>],
) -> Result<(), InputError> {
    for limit in limits {
        let Some(value) = lookup(doc, limit.key) else {
            continue;
        };
        let n = match value.get_ref() {
            DeValue::Array(items) => items.len(),
            DeValue::Table(entries) => entries.len(),
            _ => continue,
        };
        if n > limit.max {
            return Err(InputError {
                file: file.to_path_buf(),
                line: Some(line_of(text, value.span().start)),
                key: Some(limit.key.to_string()),
                value: Some(format!("{n} entries")),
                allowed: format!(
                    "at most {} {} (input size guard: {})",
                    limit.max, limit.what, limit.why
                ),
            });
        }
    }
    Ok(())
}

/// Parses `text` as TOML and deserializes it into the raw structs `T`.
///
/// TOML syntax errors, an empty document, an array or table with more entries than `limits`
/// allow (checked before deserializing), unknown keys (named with the keys the table does accept,
/// never with their value), missing keys and values of the wrong type become [`InputError`]s that
/// carry the line, the dotted key path and, where it helps, the value. `what` names the document
/// in messages (e.g. `study file with tables study, environment, …`).
pub fn deserialize<T>(
    text: &str,
    file: &Path,
    what: &str,
    limits: &[CountLimit<'_>],
) -> Result<T, InputError>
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
            // No text of a file that is not TOML is quoted: it may be anything (a credentials
            // file given by mistake); the line and the parser's reason locate the problem.
            value: None,
            allowed: format!("TOML syntax ({})", truncate(error.message())),
        });
    }
    if doc.get_ref().is_empty() {
        return Err(InputError::file_level(
            file,
            None,
            format!("a {what} (this file is empty: it defines no keys)"),
        ));
    }
    check_counts(doc.get_ref(), text, file, limits)?;
    T::deserialize(toml::de::Deserializer::from(doc.clone()))
        .map_err(|e| translate_serde_error(&e, &doc, text, file))
}

/// A key found in the parsed document: its dotted path.
struct Located {
    path: String,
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
            return Some(Located { path });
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
            locate_value(item, offset, &item_path)
                .or_else(|| contains(&item.span(), offset).then_some(Located { path: item_path }))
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
    Some(truncate(raw))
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
        truncate(path)
    } else {
        format!("[{}]", truncate(path))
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
        // The value of an unknown key is never quoted: the file may not be what the user thinks
        // (a credentials file given as a profile), and only the key name is needed to fix it.
        let parent = match &located {
            Some(l) if l.path == seg || l.path.ends_with(&format!(".{seg}")) => l.path
                [..l.path.len() - seg.len()]
                .trim_end_matches('.')
                .to_string(),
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
                format!(
                    "{} (found {})",
                    describe_expected(expected),
                    truncate(found)
                )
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

    /// `value` if it is an identifier: 1 to [`MAX_IDENTIFIER_CHARS`] ASCII letters, digits, `_`
    /// or `-` (no path separators, no `..`, nothing absolute), so that it may name a folder.
    pub fn identifier(
        &self,
        key: &str,
        value: &Spanned<String>,
        what: &str,
    ) -> Result<String, InputError> {
        let v = value.get_ref();
        let ok = (1..=MAX_IDENTIFIER_CHARS).contains(&v.len())
            && v.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
        if ok {
            Ok(v.clone())
        } else {
            Err(self.error_at(
                key,
                value.span(),
                format!(
                    "an identifier of 1 to {MAX_IDENTIFIER_CHARS} characters A-Z a-z 0-9 _ - \
                     ({what})"
                ),
            ))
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
