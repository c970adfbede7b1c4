//! The module layers of ARCHITECTURE.md hold in the code: every `crate::…` path in `src/` (test
//! modules excepted) names a module of a lower layer, so no module cycle exists; `lib.rs` lists
//! exactly the modules of the table; and no source file or function exceeds the size limits.

mod common;

use common::root;

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Largest number of lines of a source file outside its test module (ARCHITECTURE.md).
const MAX_FILE_LINES: usize = 800;
/// Largest number of lines of a function outside test modules, signature to closing brace.
const MAX_FN_LINES: usize = 100;

/// Layer of each top-level module, from the table rows `| N | a, b, c |` of ARCHITECTURE.md.
fn layers() -> BTreeMap<String, usize> {
    let text = fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let mut map = BTreeMap::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 4 {
            continue;
        }
        let Ok(layer) = cells[1].parse::<usize>() else {
            continue;
        };
        for m in cells[2].split(',').map(str::trim).filter(|m| !m.is_empty()) {
            assert!(
                map.insert(m.to_string(), layer).is_none(),
                "module {m} listed twice in ARCHITECTURE.md"
            );
        }
    }
    assert!(map.len() > 5, "no layer table found in ARCHITECTURE.md");
    map
}

/// Every `.rs` file under `dir`, sorted.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).expect("read src") {
            let p = e.expect("dir entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The lines of a file before its `#[cfg(test)]` module, comments removed.
fn code_lines(text: &str) -> Vec<String> {
    text.lines()
        .take_while(|l| !l.starts_with("#[cfg(test)]"))
        .map(|l| {
            if l.trim_start().starts_with("//") {
                String::new()
            } else {
                l.split("//").next().unwrap_or("").to_string()
            }
        })
        .collect()
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The top-level modules named by `crate::x` and `crate::{x, y::z}` paths in `line`.
fn crate_paths(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().next_back();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(is_ident) {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            // First identifier of every item at depth 1 of the group.
            let (mut depth, mut item_start) = (1, true);
            let mut chars = group.char_indices().peekable();
            while let Some((k, c)) = chars.next() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => item_start = true,
                    c if item_start && is_ident(c) && depth == 1 => {
                        let name: String =
                            group[k..].chars().take_while(|&c| is_ident(c)).collect();
                        for _ in 1..name.chars().count() {
                            chars.next();
                        }
                        out.push(name);
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(rest.chars().take_while(|&c| is_ident(c)).collect());
        }
    }
    out
}

/// The top-level module a source file belongs to (`src/a.rs` and `src/a/…` → `a`).
fn top_module(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).expect("under src");
    let first = rel.components().next().expect("component");
    first
        .as_os_str()
        .to_string_lossy()
        .trim_end_matches(".rs")
        .to_string()
}

#[test]
fn lib_lists_exactly_the_modules_of_the_layer_table() {
    let layers = layers();
    let lib = fs::read_to_string(root().join("src/lib.rs")).expect("lib.rs");
    let declared: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|m| m.trim_end_matches(';').to_string())
        .collect();
    let mut tabled: Vec<&String> = layers.keys().collect();
    let mut listed: Vec<&String> = declared.iter().collect();
    tabled.sort();
    listed.sort();
    assert_eq!(
        tabled, listed,
        "ARCHITECTURE.md's table and lib.rs's modules differ"
    );
}

#[test]
fn every_crate_path_goes_to_a_lower_layer() {
    let layers = layers();
    let src = root().join("src");
    let mut wrong = Vec::new();
    for file in sources(&src) {
        let own = top_module(&src, &file);
        if own == "lib" || own == "main" {
            continue;
        }
        let own_layer = *layers
            .get(&own)
            .unwrap_or_else(|| panic!("{own} is not in ARCHITECTURE.md's table"));
        let text = fs::read_to_string(&file).expect("source");
        for (n, line) in code_lines(&text).iter().enumerate() {
            for used in crate_paths(line) {
                if used == own {
                    continue;
                }
                match layers.get(&used) {
                    Some(&l) if l < own_layer => {}
                    Some(&l) => wrong.push(format!(
                        "{}:{}: {own} (layer {own_layer}) uses {used} (layer {l})",
                        file.display(),
                        n + 1
                    )),
                    None => wrong.push(format!(
                        "{}:{}: crate::{used} is not a module of the table",
                        file.display(),
                        n + 1
                    )),
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "paths against the layers:\n{}",
        wrong.join("\n")
    );
}

/// The parser finds paths in plain and grouped imports and ignores comments.
#[test]
fn the_path_parser_reads_plain_and_grouped_imports() {
    assert_eq!(crate_paths("use crate::plant::steady::Mode;"), ["plant"]);
    assert_eq!(
        crate_paths("use crate::{model::gas::AIR, params::{Engine, Hull}, units};"),
        ["model", "params", "units"]
    );
    assert_eq!(crate_paths("let x = mycrate::a + crate::b::c(1);"), ["b"]);
    assert_eq!(
        code_lines("a // crate::x\n// crate::y\n#[cfg(test)]\ncrate::z"),
        ["a ", ""]
    );
}

#[test]
fn no_source_file_or_function_is_over_the_limits() {
    let src = root().join("src");
    let mut over = Vec::new();
    for file in sources(&src) {
        let text = fs::read_to_string(&file).expect("source");
        let lines: Vec<&str> = text
            .lines()
            .take_while(|l| !l.starts_with("#[cfg(test)]"))
            .collect();
        if lines.len() > MAX_FILE_LINES {
            over.push(format!(
                "{}: {} lines (at most {MAX_FILE_LINES})",
                file.display(),
                lines.len()
            ));
        }
        let mut i = 0;
        while i < lines.len() {
            let Some(indent) = fn_start(lines[i]) else {
                i += 1;
                continue;
            };
            if lines[i].trim_end().ends_with(';') {
                i += 1;
                continue;
            }
            let close = format!("{}}}", " ".repeat(indent));
            let end = (i..lines.len())
                .find(|&j| lines[j] == close)
                .unwrap_or(lines.len() - 1);
            let len = end - i + 1;
            if len > MAX_FN_LINES {
                over.push(format!(
                    "{}:{}: function of {len} lines (at most {MAX_FN_LINES}): {}",
                    file.display(),
                    i + 1,
                    lines[i].trim()
                ));
            }
            i = end + 1;
        }
    }
    assert!(
        over.is_empty(),
        "over the size limits:\n{}",
        over.join("\n")
    );
}

/// The indentation of a line that starts a function item (`fn`, `pub fn`, `pub(crate) fn`, …).
fn fn_start(line: &str) -> Option<usize> {
    let indent = line.len() - line.trim_start().len();
    let mut rest = line.trim_start();
    if let Some(r) = rest.strip_prefix("pub") {
        rest = r.trim_start();
        if rest.starts_with('(') {
            rest = rest.split_once(')')?.1.trim_start();
        }
    }
    for kw in ["const ", "async ", "unsafe "] {
        rest = rest.strip_prefix(kw).unwrap_or(rest);
    }
    rest.strip_prefix("fn ")
        .filter(|r| r.starts_with(|c: char| c.is_alphabetic() || c == '_'))
        .map(|_| indent)
}
