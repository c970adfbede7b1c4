//! Phase one: TOML text → raw serde structs with spans; TOML syntax and serde errors (unknown,
//! missing or mistyped keys) translated into [`InputError`]s that name file, line and key.

use std::ops::Range;
use std::path::Path;

use super::{key_segment, line_of, truncate, InputError};
use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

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
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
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
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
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

pub(super) fn join_key(prefix: &str, leaf: &str) -> String {
    if prefix.is_empty() {
        leaf.to_string()
    } else {
        format!("{prefix}.{leaf}")
    }
}

/// The text of `span` in `text`, trimmed and shortened for a message; `None` if the span is empty
/// or does not fall on character boundaries.
pub(super) fn source_text(text: &str, span: &Range<usize>) -> Option<String> {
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
                // serde renders a found number in full (1e-310 as 310 digits); the value is
                // already quoted from the file, so only its kind is named.
                let kind = found.split_once(" `").map_or(found, |(kind, _)| kind);
                format!("{} (found {})", describe_expected(expected), truncate(kind))
            }
            None => rest.to_string(),
        };
    } else {
        out.value = span.as_ref().and_then(|s| source_text(text, s));
    }
    out
}
