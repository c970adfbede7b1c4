//! What a source file refers to, read from its syntax tree (syn) rather than its lines: every
//! `use` tree, whole (`use crate::{a, b::{c, d}}` over many lines as rustfmt writes it), and every
//! path in the code's tokens — in expressions, types, attributes and macro arguments — that starts
//! at `crate`, `super` (any number of them), `self`, or an alias of one of those
//! (`use crate as c;`, `use super::super as up;`, `extern crate self as x;`). Inline modules,
//! `#[cfg(test)]` ones included, are followed, so `super` resolves from the module it is written
//! in.

use std::collections::BTreeMap;

use proc_macro2::{TokenStream, TokenTree};
use quote::ToTokens;
use syn::{Item, UseTree};

/// A module path inside the crate, `["plant", "steady"]` for `crate::plant::steady`.
pub type ModPath = Vec<String>;

/// The crate-internal paths a file names, resolved to absolute module paths (from the crate
/// root, after the resolution of `super`/`self`/aliases; the trailing segments may run into
/// items, which the caller maps to files by their longest module prefix).
#[derive(Debug, Default)]
pub struct References {
    /// Paths named by the code the library is built from.
    pub code: Vec<ModPath>,
    /// Paths named inside `#[cfg(test)]` modules, wherever in the file they stand (compiled into
    /// the test harness only).
    pub tests: Vec<ModPath>,
}

/// The [`References`] of one source file of module `file_module`.
pub fn referenced_paths(text: &str, file_module: &ModPath) -> Result<References, String> {
    let file = syn::parse_file(text).map_err(|e| e.to_string())?;
    let mut refs = References::default();
    walk_items(&file.items, file_module, false, &mut refs);
    Ok(refs)
}

/// Whether an inline module is a test module: exactly `#[cfg(test)]` (not `cfg(not(test))` nor
/// any other condition that mentions `test`).
fn is_test_module(m: &syn::ItemMod) -> bool {
    m.attrs.iter().any(|a| {
        matches!(&a.meta, syn::Meta::List(l) if l.path.is_ident("cfg") && l.tokens.to_string() == "test")
    })
}

/// Aliases in scope: a name standing for a module path (`c` → [] for `use crate as c`).
type Aliases = BTreeMap<String, ModPath>;

fn walk_items(items: &[Item], module: &ModPath, in_test: bool, refs: &mut References) {
    fn out(refs: &mut References, in_test: bool) -> &mut Vec<ModPath> {
        if in_test {
            &mut refs.tests
        } else {
            &mut refs.code
        }
    }
    // A child module's name starts a relative path (`use point::record;`, `point::record(…)`).
    let mut aliases: Aliases = items
        .iter()
        .filter_map(|item| match item {
            Item::Mod(m) => {
                let mut p = module.clone();
                p.push(m.ident.to_string());
                Some((m.ident.to_string(), p))
            }
            _ => None,
        })
        .collect();
    for item in items {
        match item {
            Item::Use(u) => {
                let o = out(refs, in_test);
                use_tree(&u.tree, module, &mut Vec::new(), &mut aliases, o);
            }
            Item::ExternCrate(e) if e.ident == "self" => {
                if let Some((_, alias)) = &e.rename {
                    aliases.insert(alias.to_string(), Vec::new());
                }
            }
            _ => {}
        }
    }
    for item in items {
        match item {
            Item::Use(_) | Item::ExternCrate(_) => {}
            Item::Mod(m) => {
                for attr in &m.attrs {
                    token_paths(attr.to_token_stream(), module, &aliases, out(refs, in_test));
                }
                if let Some((_, inner)) = &m.content {
                    let mut child = module.clone();
                    child.push(m.ident.to_string());
                    walk_items(inner, &child, in_test || is_test_module(m), refs);
                }
            }
            other => token_paths(
                other.to_token_stream(),
                module,
                &aliases,
                out(refs, in_test),
            ),
        }
    }
}

/// Resolves the first segment of a path written in `module`: `crate` → the root, `self` →
/// `module`, `super` → its parent, an alias → its target; `None` for anything else (an external
/// crate, a local name, `std`).
fn start(first: &str, module: &ModPath, aliases: &Aliases) -> Option<ModPath> {
    match first {
        "crate" => Some(Vec::new()),
        "self" => Some(module.clone()),
        "super" => {
            let mut m = module.clone();
            m.pop()?;
            Some(m)
        }
        a => aliases.get(a).cloned(),
    }
}

/// Appends a segment to a resolved path: `super` climbs, `self` stays.
fn step(path: &mut ModPath, segment: &str) {
    match segment {
        "super" => {
            path.pop();
        }
        "self" => {}
        s => path.push(s.to_string()),
    }
}

/// Walks a `use` tree; `prefix` is the segments so far as written.
fn use_tree(
    tree: &UseTree,
    module: &ModPath,
    prefix: &mut Vec<String>,
    aliases: &mut Aliases,
    out: &mut Vec<ModPath>,
) {
    let resolve = |segments: &[String]| -> Option<ModPath> {
        let (first, rest) = segments.split_first()?;
        let mut p = start(first, module, aliases)?;
        for s in rest {
            step(&mut p, s);
        }
        Some(p)
    };
    match tree {
        UseTree::Path(p) => {
            prefix.push(p.ident.to_string());
            use_tree(&p.tree, module, prefix, aliases, out);
            prefix.pop();
        }
        UseTree::Name(n) => {
            prefix.push(n.ident.to_string());
            if let Some(p) = resolve(prefix) {
                out.push(p);
            }
            prefix.pop();
        }
        UseTree::Rename(r) => {
            prefix.push(r.ident.to_string());
            if let Some(p) = resolve(prefix) {
                aliases.insert(r.rename.to_string(), p.clone());
                out.push(p);
            }
            prefix.pop();
        }
        UseTree::Glob(_) => {
            if let Some(p) = resolve(prefix) {
                out.push(p);
            }
        }
        UseTree::Group(g) => {
            for t in &g.items {
                use_tree(t, module, prefix, aliases, out);
            }
        }
    }
}

/// Every `a::b::c` path in `tokens` (recursively into groups) whose first segment resolves
/// ([`start`]) and that is not itself the tail of a longer path (`x::crate` is not a path of the
/// crate).
fn token_paths(tokens: TokenStream, module: &ModPath, outer: &Aliases, out: &mut Vec<ModPath>) {
    // A `use` in this block adds its aliases for the rest of the block.
    let mut aliases = outer.clone();
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    let is_colons = |i: usize| {
        matches!((trees.get(i), trees.get(i + 1)),
            (Some(TokenTree::Punct(a)), Some(TokenTree::Punct(b)))
                if a.as_char() == ':' && b.as_char() == ':')
    };
    let mut i = 0;
    while i < trees.len() {
        match &trees[i] {
            TokenTree::Group(g) => token_paths(g.stream(), module, &aliases, out),
            // A `use` inside a function or block: parsed as the use item it is.
            TokenTree::Ident(id) if id == "use" => {
                let end = (i..trees.len())
                    .find(|&j| matches!(&trees[j], TokenTree::Punct(p) if p.as_char() == ';'))
                    .unwrap_or(trees.len() - 1);
                let item: TokenStream = trees[i..=end].iter().cloned().collect();
                if let Ok(u) = syn::parse2::<syn::ItemUse>(item) {
                    use_tree(&u.tree, module, &mut Vec::new(), &mut aliases, out);
                }
                i = end;
            }
            TokenTree::Ident(id) if !(i >= 2 && is_colons(i - 2)) => {
                if let Some(mut p) = start(&id.to_string(), module, &aliases) {
                    let mut j = i;
                    let mut segments = 0;
                    while is_colons(j + 1) {
                        let Some(TokenTree::Ident(next)) = trees.get(j + 3) else {
                            break;
                        };
                        step(&mut p, &next.to_string());
                        segments += 1;
                        j += 3;
                    }
                    if segments > 0 {
                        out.push(p);
                    }
                    i = j;
                }
            }
            _ => {}
        }
        i += 1;
    }
}
