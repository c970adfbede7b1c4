//! Helpers shared by the integration tests: the project root, the binary, scratch folders and
//! the JSON finiteness check. Each test crate uses a subset of them.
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
