//! The module layers of ARCHITECTURE.md hold in the code: every path a source file names inside
//! the crate — read from its syntax tree, whole `use` trees, `super::`, aliases and test modules
//! included (`architecture/uses.rs`) — goes to a module of a lower layer, so no module cycle
//! exists; no two files of the crate import each other, directly or around a circle; `lib.rs`
//! lists exactly the modules of the table, in the layers its documentation gives; the leaf crates
//! of the workspace (`crates/`) depend on no crate of the workspace, and their files import no
//! circle either; and no source file or function of any crate exceeds the size limits.

mod common;
#[path = "architecture/uses.rs"]
mod uses;

use common::root;
use uses::{referenced_paths, ModPath, References};

use std::collections::{BTreeMap, BTreeSet};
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

/// The module path of a source file: `src/a/b.rs` → `a::b`, `src/a/mod.rs` → `a`, `src/lib.rs`
/// → the root.
fn module_of(src: &Path, file: &Path) -> ModPath {
    let rel = file.strip_prefix(src).expect("under src");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| {
            c.as_os_str()
                .to_string_lossy()
                .trim_end_matches(".rs")
                .to_string()
        })
        .collect();
    if parts.last().is_some_and(|l| l == "mod" || l == "lib") {
        parts.pop();
    }
    parts
}

/// The source folders of the workspace's leaf crates (`crates/*/src`), sorted.
fn leaf_sources() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(root().join("crates"))
        .expect("crates/")
        .map(|e| e.expect("dir entry").path().join("src"))
        .collect();
    dirs.sort();
    assert!(
        dirs.len() >= 2,
        "the numerics and figure crates are missing"
    );
    dirs
}

/// Every library source file of the domain crate (the binary's `main.rs` is its own crate) with
/// its module path and the crate paths it names.
fn library_files() -> Vec<(PathBuf, ModPath, References)> {
    files_of(&root().join("src"))
}

/// Every library source file under `src` with its module path and the crate paths it names.
fn files_of(src: &Path) -> Vec<(PathBuf, ModPath, References)> {
    sources(src)
        .into_iter()
        .filter(|f| f.file_name().is_some_and(|n| n != "main.rs"))
        .map(|file| {
            let module = module_of(src, &file);
            let text = fs::read_to_string(&file).expect("source");
            let paths = referenced_paths(&text, &module)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            (file, module, paths)
        })
        .collect()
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

/// The layers `lib.rs`'s documentation gives (`//! * N — [`a`] …, [`b`] …` and its continuation
/// lines) are those of ARCHITECTURE.md's table.
#[test]
fn lib_documents_the_layers_of_the_table() {
    let layers = layers();
    let lib = fs::read_to_string(root().join("src/lib.rs")).expect("lib.rs");
    let mut documented = BTreeMap::new();
    let mut layer = None;
    for line in lib.lines().filter_map(|l| l.strip_prefix("//!")) {
        if let Some(rest) = line.strip_prefix(" * ") {
            layer = rest
                .split_whitespace()
                .next()
                .and_then(|n| n.parse::<usize>().ok());
        } else if !line.starts_with("   ") {
            layer = None;
        }
        let Some(n) = layer else {
            continue;
        };
        for link in line.split("[`").skip(1) {
            let name = link.split('`').next().unwrap_or("");
            if layers.contains_key(name) {
                documented.insert(name.to_string(), n);
            }
        }
    }
    assert_eq!(
        documented, layers,
        "lib.rs's layer list and ARCHITECTURE.md's table differ"
    );
}

#[test]
fn every_crate_path_goes_to_a_lower_layer() {
    let layers = layers();
    let mut wrong = BTreeSet::new();
    for (file, module, refs) in library_files() {
        let Some(own) = module.first() else {
            continue;
        };
        let own_layer = *layers
            .get(own)
            .unwrap_or_else(|| panic!("{own} is not in ARCHITECTURE.md's table"));
        for p in refs.code {
            let Some(used) = p.first() else {
                wrong.insert(format!("{}: names the crate root itself", file.display()));
                continue;
            };
            if used == own {
                continue;
            }
            match layers.get(used) {
                Some(&l) if l < own_layer => {}
                Some(&l) => {
                    wrong.insert(format!(
                        "{}: {own} (layer {own_layer}) uses {} (layer {l})",
                        file.display(),
                        p.join("::")
                    ));
                }
                None => {
                    wrong.insert(format!(
                        "{}: crate::{} is not a module of the table",
                        file.display(),
                        p.join("::")
                    ));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "paths against the layers:\n{}",
        wrong.into_iter().collect::<Vec<_>>().join("\n")
    );
}

/// No circle of imports between files: file A naming an item of file B (the longest file module
/// that prefixes the path) is an edge A → B, and the graph has no cycle. A module file and its own
/// submodules are one module in several files (the children use the parent's shared types
/// through `super::`, the parent re-exports or calls its children), so edges between a file and
/// its ancestors are not counted; siblings, cousins and modules of other folders are.
#[test]
fn no_two_files_import_each_other() {
    no_circle_in(&library_files());
    for src in leaf_sources() {
        no_circle_in(&files_of(&src));
    }
}

/// The leaf crates (`crates/*`) name no crate of the workspace among their dependencies: the
/// compiler then keeps them free of the domain (a path into `airlube` cannot compile there).
#[test]
fn leaf_crates_depend_on_no_crate_of_the_workspace() {
    for src in leaf_sources() {
        let manifest = src.with_file_name("Cargo.toml");
        let text = fs::read_to_string(&manifest).expect("leaf manifest");
        let table: toml::Table = toml::from_str(&text).expect("leaf manifest is TOML");
        for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
            let Some(deps) = table.get(section).and_then(|d| d.as_table()) else {
                continue;
            };
            for (name, spec) in deps {
                let local = spec.as_table().is_some_and(|t| t.contains_key("path"));
                assert!(
                    !name.starts_with("airlube") && !local,
                    "{}: [{section}] {name} is a crate of the workspace",
                    manifest.display()
                );
            }
        }
    }
}

/// Asserts that the import graph of `files` has no circle (see `no_two_files_import_each_other`).
fn no_circle_in(files: &[(PathBuf, ModPath, References)]) {
    let modules: BTreeMap<ModPath, usize> = files
        .iter()
        .enumerate()
        .map(|(i, (_, m, _))| (m.clone(), i))
        .collect();
    let edges: Vec<BTreeSet<usize>> = files
        .iter()
        .enumerate()
        .map(|(i, (_, _, refs))| {
            refs.code
                .iter()
                .filter_map(|p| (0..=p.len()).rev().find_map(|n| modules.get(&p[..n])))
                .copied()
                .filter(|&j| j != i)
                .filter(|&j| {
                    let (a, b) = (&files[i].1, &files[j].1);
                    !(a.starts_with(b) || b.starts_with(a))
                })
                .collect()
        })
        .collect();
    let circles = circles(&edges);
    let named: Vec<String> = circles
        .iter()
        .map(|c| {
            c.iter()
                .map(|&i| {
                    files[i]
                        .0
                        .strip_prefix(root())
                        .unwrap_or(&files[i].0)
                        .display()
                        .to_string()
                })
                .collect::<Vec<_>>()
                .join(" → ")
        })
        .collect();
    assert!(
        named.is_empty(),
        "files importing each other:\n{}",
        named.join("\n")
    );
}

/// The strongly connected components of more than one node (Tarjan), each in index order.
fn circles(edges: &[BTreeSet<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        edges: &'a [BTreeSet<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State<'_>, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in s.edges[v].iter() {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.out.push(component);
            }
        }
    }
    let n = edges.len();
    let mut s = State {
        edges,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The reader cannot be fooled by the ways a path can be written: a `use` group over several
/// lines, `super::super::`, `use crate as c;` and `extern crate self as x;` aliases, a child
/// module's name, paths in code and macro arguments, a `use` inside a function, and code after a
/// test module (which a line scan stopping at the first `#[cfg(test)]` missed); a `#[cfg(test)]`
/// module's own paths are its own list.
#[test]
fn the_path_reader_sees_every_form_of_a_path() {
    let m = |s: &str| -> ModPath {
        s.split("::")
            .filter(|x| !x.is_empty())
            .map(String::from)
            .collect()
    };
    let parse = |text: &str, module: &str| referenced_paths(text, &m(module)).unwrap();
    let sorted = |mut p: Vec<ModPath>| {
        p.sort();
        p.dedup();
        p
    };
    let read = |text: &str, module: &str| sorted(parse(text, module).code);
    let grouped = "use crate::{\n    model::gas::AIR,\n    params::{Engine, Hull},\n    units,\n};";
    assert_eq!(
        read(grouped, "plant"),
        [
            m("model::gas::AIR"),
            m("params::Engine"),
            m("params::Hull"),
            m("units")
        ]
    );
    assert_eq!(
        read(
            "use super::super::backend::ensure;",
            "report::figure::fonts"
        ),
        [m("report::backend::ensure")]
    );
    assert_eq!(
        read("use crate as c;\nfn f() { c::cli::run(); }", "model"),
        [m(""), m("cli::run")]
    );
    assert_eq!(
        read(
            "extern crate self as me;\nconst X: me::report::T = 0;",
            "solve"
        ),
        [m("report::T")]
    );
    assert_eq!(
        read("mod point;\nuse point::record;", "plant::steady"),
        [m("plant::steady::point::record")]
    );
    assert_eq!(
        read(
            "fn f() { let x = mycrate::a + crate::b::c(1); println!(\"{}\", crate::d::e()); }",
            "z"
        ),
        [m("b::c"), m("d::e")]
    );
    assert_eq!(
        read("fn f() { use crate::{a::b, c}; }", "z"),
        [m("a::b"), m("c")]
    );
    // A test module's paths are told apart by its attribute, not by where it stands: code after
    // it is code.
    let text = "// crate::x\n#[cfg(test)]\nmod tests { use super::*; use crate::report::Y; }\n\
                fn after() { crate::cli::run(); }";
    let refs = parse(text, "model::gas");
    assert_eq!(sorted(refs.code), [m("cli::run")]);
    assert_eq!(sorted(refs.tests), [m("model::gas"), m("report::Y")]);
    // Only `cfg(test)` itself marks a test module: `cfg(not(test))` code is library code.
    let refs = parse(
        "#[cfg(not(test))]\nmod real { use crate::report::Y; }",
        "model",
    );
    assert_eq!(
        (sorted(refs.code), refs.tests.len()),
        (vec![m("report::Y")], 0)
    );
}

#[test]
fn no_source_file_or_function_is_over_the_limits() {
    let mut over = Vec::new();
    let every = std::iter::once(root().join("src")).chain(leaf_sources());
    for file in every.flat_map(|src| sources(&src)) {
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
