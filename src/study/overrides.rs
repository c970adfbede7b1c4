//! `--set KEY=VALUE`: changing study keys on the command line without editing the file, so that a
//! trade point is one command. An override edits the study text itself — the value's bytes are
//! replaced in place, or a missing key is added to its table (a new table is appended, but not a
//! new name among named tables such as the loading conditions: that is refused with the names the
//! file has) — and the result is then validated exactly like the file (every range, every
//! unknown-key check), so an override can never reach the model unchecked. Everything else in the
//! text, comments included, is kept; the line numbers of later errors are those of the file.
//!
//! Keys are dotted paths of bare TOML keys (`engine.mcr_power_kw`, `design.d_pipe_m.max`); an
//! element of an array of tables is chosen by its `name` (`condition.laden.draft_m`) or by its
//! 0-based index (`scenario.2.t_end_s`). Values are TOML literals (`8500`, `"npv"`, `true`,
//! `[1.0, 2.0]`); a bare word that is not one (`npv`, `profiles/x.toml`) is taken as a string, and
//! so is a bare number for a key whose value in the study is a string
//! (`condition.laden.holtrop_mennen.variant=1984`: the choices are written as strings).

use std::path::Path;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::input::InputError;

/// Most overrides on one command line (a trade point changes a handful of keys).
pub const MAX_OVERRIDES: usize = 64;
/// Longest override key [characters].
const MAX_KEY_CHARS: usize = 128;
/// Most segments of an override key (the study nests at most four deep).
const MAX_SEGMENTS: usize = 6;
/// Longest override value [characters].
const MAX_VALUE_CHARS: usize = 1024;

/// One `--set KEY=VALUE`, checked for its form (not yet for the study's ranges).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// The dotted key path.
    pub key: String,
    /// The value as TOML text (a bare word already quoted as a string).
    pub value: String,
}

/// Why an override was refused: the override and what is allowed, on one line.
fn refuse(arg: &str, allowed: &str) -> InputError {
    InputError {
        file: "--set".into(),
        line: None,
        key: None,
        value: Some(super::input::truncate(arg)),
        allowed: allowed.to_string(),
    }
}

impl Override {
    /// Parses `KEY=VALUE` (module docs).
    pub fn parse(arg: &str) -> Result<Override, InputError> {
        let Some((key, value)) = arg.split_once('=') else {
            return Err(refuse(arg, "KEY=VALUE, e.g. engine.mcr_power_kw=8500"));
        };
        let key = key.trim();
        let segments: Vec<&str> = key.split('.').collect();
        let bare = |s: &&str| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        };
        if key.len() > MAX_KEY_CHARS || segments.len() > MAX_SEGMENTS || !segments.iter().all(bare)
        {
            return Err(refuse(
                arg,
                &format!("a dotted key of bare TOML keys ([A-Za-z0-9_-]), at most {MAX_SEGMENTS} segments and {MAX_KEY_CHARS} characters"),
            ));
        }
        let value = value.trim();
        if value.is_empty()
            || value.chars().count() > MAX_VALUE_CHARS
            || value.chars().any(char::is_control)
        {
            return Err(refuse(
                arg,
                &format!("a non-empty value on one line, at most {MAX_VALUE_CHARS} characters"),
            ));
        }
        let literal = DeTable::parse(&format!("v = {value}")).is_ok_and(|t| t.get_ref().len() == 1);
        let value = if literal {
            value.to_string()
        } else {
            let escaped = value.replace('\\', "\\\\").replace('"', "\\\"");
            format!("\"{escaped}\"")
        };
        Ok(Override {
            key: key.to_string(),
            value,
        })
    }
}

/// Where an override goes in the text.
enum Edit {
    /// Replace these bytes (an existing value); `true` if that value is a string.
    Replace(std::ops::Range<usize>, bool),
    /// Insert a `key = value` line after the line ending at this byte (a table header).
    InsertAfter(usize),
    /// Append a new table (`[a.b]`) holding the key.
    AppendTable,
}

/// The element of an array of tables chosen by `segment`: its `name` or its 0-based index.
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
fn element<'t, 'i>(
    items: &'t [Spanned<DeValue<'i>>],
    segment: &str,
) -> Option<&'t Spanned<DeValue<'i>>> {
    let by_name = items.iter().find(|item| match item.get_ref() {
        DeValue::Table(t) => t.iter().any(|(k, v)| {
            k.get_ref() == "name" && matches!(v.get_ref(), DeValue::String(s) if s == segment)
        }),
        _ => false,
    });
    by_name.or_else(|| segment.parse::<usize>().ok().and_then(|i| items.get(i)))
}

/// The elements of an array of tables as [`element`] chooses them: their names in the file's
/// order and their indices (only the indices when some element has no name).
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
fn elements(items: &[Spanned<DeValue<'_>>]) -> String {
    let names: Option<Vec<&str>> = items
        .iter()
        .map(|item| match item.get_ref() {
            DeValue::Table(t) => t.iter().find_map(|(k, v)| match v.get_ref() {
                DeValue::String(s) if k.get_ref() == "name" => Some(s.as_ref()),
                _ => None,
            }),
            _ => None,
        })
        .collect();
    let indices = match items.len() {
        1 => "0".to_string(),
        n => format!("0–{}", n - 1),
    };
    match names {
        Some(names) => format!("{}, or {indices}", listed(&names)),
        None => indices,
    }
}

/// Most names [`listed`] quotes.
const MAX_LISTED: usize = 12;

/// `names` joined by commas for a refusal: at most [`MAX_LISTED`] of them, each cut to
/// [`super::input::MAX_QUOTED_CHARS`], and how many more there are.
fn listed(names: &[&str]) -> String {
    let mut text: Vec<String> = names
        .iter()
        .take(MAX_LISTED)
        .map(|n| super::input::truncate(n))
        .collect();
    if names.len() > MAX_LISTED {
        text.push(format!("… {} more", names.len() - MAX_LISTED));
    }
    text.join(", ")
}

/// The byte just past the header line `[name]` of the top-level table `name` in `text`.
fn header_end(text: &str, name: &str) -> Option<usize> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or_default().trim();
        if code
            .strip_prefix('[')
            .and_then(|c| c.strip_suffix(']'))
            .map(str::trim)
            == Some(name)
        {
            return Some(offset + line.len());
        }
        offset += line.len();
    }
    None
}

/// Refuses a new table `segment` inside `parent` when every entry of `parent` is a table of
/// its own (`[condition.laden]`, `[condition.ballast]`; the design variables): such a table is
/// a named element (a loading condition) that one key cannot make whole, so a new name is most
/// likely a misspelt one, and the names it has are the answer. A table `parent` with values
/// of its own gets the new table (an optional sub-table), and so does the top level (an
/// optional table the study leaves out).
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
fn named_tables_only(table: &DeTable<'_>, parent: &str, segment: &str) -> Result<(), String> {
    let named = !table.is_empty()
        && table
            .iter()
            .all(|(_, v)| matches!(v.get_ref(), DeValue::Table(_)));
    if !named {
        return Ok(());
    }
    let mut keys: Vec<_> = table.iter().map(|(k, _)| k).collect();
    keys.sort_by_key(|k| k.span().start);
    let names: Vec<&str> = keys.iter().map(|k| k.get_ref().as_ref()).collect();
    Err(format!(
        "{parent} has no {segment} (it has {}); a new one is written in the file",
        listed(&names)
    ))
}

/// Finds where `key` goes in `text` (module docs), or says why it cannot.
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
fn locate(text: &str, key: &str) -> Result<Edit, String> {
    let doc = DeTable::parse(text).map_err(|e| format!("the study is not TOML: {e}"))?;
    let segments: Vec<&str> = key.split('.').collect();
    let mut table: &DeTable<'_> = doc.get_ref();
    for (i, segment) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        let Some((_, value)) = table.iter().find(|(k, _)| k.get_ref() == segment) else {
            let parent = segments[..i].join(".");
            return if last && i > 0 {
                header_end(text, &parent).map(Edit::InsertAfter).ok_or_else(|| {
                    format!("{parent} is not a [{parent}] table of the file (an inline table or an array element): --set changes its existing keys only")
                })
            } else if i + 2 == segments.len() {
                if i > 0 {
                    named_tables_only(table, &parent, segment)?;
                }
                Ok(Edit::AppendTable)
            } else {
                Err(format!(
                    "the study has no key {}: --set changes a key the study has, or adds one to a table",
                    segments[..=i].join(".")
                ))
            };
        };
        if let (DeValue::Array(items), Some(next)) = (value.get_ref(), segments.get(i + 1)) {
            if matches!(items.first().map(Spanned::get_ref), Some(DeValue::Table(_))) {
                let chosen = element(items, next).ok_or_else(|| {
                    format!(
                        "{segment} has no element named or numbered {next} (it has {})",
                        elements(items)
                    )
                })?;
                if i + 2 == segments.len() {
                    return Err(format!(
                        "{segment}.{next} is a whole table: give one of its keys, e.g. {segment}.{next}.KEY"
                    ));
                }
                // The element's selector segment is consumed with it.
                return locate_in(chosen, &segments[i + 2..], &segments[..i + 2]);
            }
        }
        if last {
            // A whole table (or array of tables) is not replaced by one value: the edit would
            // cut the file's section apart.
            let table = match value.get_ref() {
                DeValue::Table(_) => true,
                DeValue::Array(items) => {
                    matches!(items.first().map(Spanned::get_ref), Some(DeValue::Table(_)))
                }
                _ => false,
            };
            if table {
                return Err(format!(
                    "{key} is a table: give one of its keys, e.g. {key}.KEY"
                ));
            }
            return Ok(replace(value));
        }
        match value.get_ref() {
            DeValue::Table(inner) => table = inner,
            _ => {
                return Err(format!(
                    "{} is a value, not a table",
                    segments[..=i].join(".")
                ))
            }
        }
    }
    Err("an empty key".into())
}

/// [`locate`] continued inside an element of an array of tables (existing keys only).
fn locate_in(
    mut value: &Spanned<DeValue<'_>>,
    rest: &[&str],
    done: &[&str],
) -> Result<Edit, String> {
    for (i, segment) in rest.iter().enumerate() {
        let DeValue::Table(table) = value.get_ref() else {
            return Err(format!("{} is a value, not a table", done.join(".")));
        };
        value = table
            .iter()
            .find(|(k, _)| k.get_ref() == segment)
            .map(|(_, v)| v)
            .ok_or_else(|| {
                format!(
                    "{}.{} is not in the study: inside an array of tables --set changes existing keys only",
                    done.join("."),
                    rest[..=i].join(".")
                )
            })?;
    }
    Ok(replace(value))
}

/// The edit replacing the existing `value`.
fn replace(value: &Spanned<DeValue<'_>>) -> Edit {
    Edit::Replace(value.span(), matches!(value.get_ref(), DeValue::String(_)))
}

/// `value` (TOML text) for a key whose value in the study is a string: a bare number
/// (`variant=1984`) is the string of its digits, as the key's choices are written; any other
/// value as given (the study's checks refuse a wrong type with the key's choices).
fn as_string_key(value: &str) -> String {
    let number = DeTable::parse(&format!("v = {value}")).is_ok_and(|t| {
        matches!(
            t.get_ref().iter().next().map(|(_, v)| v.get_ref()),
            Some(DeValue::Integer(_) | DeValue::Float(_))
        )
    });
    if number {
        format!("\"{value}\"")
    } else {
        value.to_string()
    }
}

/// `text` with every override applied in order (module docs), and the 1-based lines that were
/// added (for [`shift_line`]).
pub fn apply(
    text: &str,
    file: &Path,
    overrides: &[Override],
) -> Result<(String, Vec<usize>), InputError> {
    if overrides.len() > MAX_OVERRIDES {
        return Err(refuse(
            &format!("{} overrides", overrides.len()),
            &format!("at most {MAX_OVERRIDES} --set options"),
        ));
    }
    let mut text = text.to_string();
    let mut added = Vec::new();
    for o in overrides {
        let edit = locate(&text, &o.key).map_err(|why| InputError {
            file: file.to_path_buf(),
            line: None,
            key: Some(o.key.clone()),
            value: Some(super::input::truncate(&o.value)),
            allowed: format!("--set: {why}"),
        })?;
        let leaf = o.key.rsplit('.').next().unwrap_or(&o.key);
        match edit {
            Edit::Replace(span, false) => text.replace_range(span, &o.value),
            Edit::Replace(span, true) => text.replace_range(span, &as_string_key(&o.value)),
            Edit::InsertAfter(at) => {
                added.push(super::input::line_of(&text, at));
                text.insert_str(at, &format!("{leaf} = {}\n", o.value));
            }
            Edit::AppendTable => {
                let table = o.key.rsplit_once('.').map_or("", |(t, _)| t);
                if !text.ends_with('\n') {
                    text.push('\n');
                }
                for line in ["", &format!("[{table}]"), &format!("{leaf} = {}", o.value)] {
                    added.push(super::input::line_of(&text, text.len()));
                    text.push_str(line);
                    text.push('\n');
                }
            }
        }
    }
    Ok((text, added))
}

/// The line of the original file for `line` of the text after [`apply`] added `added` lines:
/// `None` for an added line itself (the error is the override's).
pub fn shift_line(line: usize, added: &[usize]) -> Option<usize> {
    let mut line = line;
    for &a in added.iter().rev() {
        match line.cmp(&a) {
            std::cmp::Ordering::Equal => return None,
            std::cmp::Ordering::Greater => line -= 1,
            std::cmp::Ordering::Less => {}
        }
    }
    Some(line)
}
