//! Atomic file output and the errors of report output.
//!
//! Every report file is written to a temporary file in the target's own directory (so the final
//! `rename` never crosses a file system), flushed to disk, then renamed over the target: a reader
//! sees either the old file or the complete new one, never a partial write, and a crash leaves at
//! worst a hidden `.name.tmp-…` file behind.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A report output that could not be produced: the path concerned and what is wrong, in one line.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The output directory does not exist and neither does its parent (only the last component
    /// is ever created).
    #[error("output directory {}: parent directory {} does not exist (only the last component is created)", .path.display(), .parent.display())]
    MissingParent {
        /// The requested output directory.
        path: PathBuf,
        /// Its missing parent.
        parent: PathBuf,
    },
    /// The path exists but is not a directory.
    #[error("output directory {}: exists and is {kind}: airlube writes only into directories", .path.display())]
    NotADirectory {
        /// The offending path.
        path: PathBuf,
        /// What it is (`a regular file`, `a FIFO (named pipe)`, …).
        kind: &'static str,
    },
    /// The output folder is refused by the output-directory policy (`super::outdir`): it holds
    /// files airlube did not write, is an ancestor of an input, is busy with another run, ….
    #[error("output directory {}: {reason}", .path.display())]
    Refused {
        /// The requested output directory.
        path: PathBuf,
        /// Why, and how to proceed.
        reason: String,
    },
    /// A probe file could not be created in the output directory.
    #[error("output directory {}: not writable: {source}", .path.display())]
    NotWritable {
        /// The output directory.
        path: PathBuf,
        /// Why the probe file could not be created.
        source: io::Error,
    },
    /// Reading, creating or writing a file or directory failed.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The underlying failure.
        source: io::Error,
    },
    /// The data handed over cannot be written as asked (mismatched lengths, a bad file stem, …).
    #[error("{}: {message}", .path.display())]
    InvalidData {
        /// The output (directory joined with the stem) the data was meant for.
        path: PathBuf,
        /// What is wrong with the data.
        message: String,
    },
    /// A table could not be assembled (columns of different lengths, duplicate names, …).
    #[error("table: {message}")]
    Frame {
        /// What is wrong, as one line.
        message: String,
    },
    /// polars failed to serialise a table.
    #[error("{}: cannot serialise table: {message}", .path.display())]
    Serialise {
        /// The file being produced.
        path: PathBuf,
        /// polars' message, as one line.
        message: String,
    },
    /// A record could not be serialised as JSON.
    #[error("{}: cannot serialise as JSON: {source}", .path.display())]
    Json {
        /// The file being produced.
        path: PathBuf,
        /// serde_json's error.
        source: serde_json::Error,
    },
    /// A JSON output would hold a number that is NaN or infinite (serde_json would write it as
    /// `null`): outputs hold finite numbers only ([`super::finite`]).
    #[error("{}: key {} is {value}; outputs hold finite numbers only", .path.display(), super::finite::shown(key))]
    NonFinite {
        /// The file being produced.
        path: PathBuf,
        /// The JSON path of the number (`emissions.cii_attained_g_per_t_nm`,
        /// `supplies[1].npv_usd`; empty for the value itself).
        key: String,
        /// The number (NaN, `inf` or `-inf`).
        value: f64,
    },
    /// plotters failed while drawing a figure.
    #[error("{}: cannot draw figure: {message}", .path.display())]
    Draw {
        /// The file being produced.
        path: PathBuf,
        /// plotters' message, as one line.
        message: String,
    },
    /// The embedded fonts could not be registered with plotters.
    #[error("fonts: {message}")]
    Font {
        /// What failed.
        message: String,
    },
}

impl OutputError {
    /// The same error with every path under `from` moved under `to`: a build writes through the
    /// held folder's `/proc/self/fd/N` path ([`super::OutDir::publish`]), and messages
    /// name the folder the user gave.
    pub(crate) fn rebased(self, from: &Path, to: &Path) -> Self {
        let moved = |p: PathBuf| match p.strip_prefix(from) {
            Ok(rest) => to.join(rest),
            Err(_) => p,
        };
        match self {
            OutputError::MissingParent { path, parent } => OutputError::MissingParent {
                path: moved(path),
                parent: moved(parent),
            },
            OutputError::NotADirectory { path, kind } => OutputError::NotADirectory {
                path: moved(path),
                kind,
            },
            OutputError::Refused { path, reason } => OutputError::Refused {
                path: moved(path),
                reason,
            },
            OutputError::NotWritable { path, source } => OutputError::NotWritable {
                path: moved(path),
                source,
            },
            OutputError::Io { path, source } => OutputError::Io {
                path: moved(path),
                source,
            },
            OutputError::InvalidData { path, message } => OutputError::InvalidData {
                path: moved(path),
                message,
            },
            OutputError::Serialise { path, message } => OutputError::Serialise {
                path: moved(path),
                message,
            },
            OutputError::Json { path, source } => OutputError::Json {
                path: moved(path),
                source,
            },
            OutputError::NonFinite { path, key, value } => OutputError::NonFinite {
                path: moved(path),
                key,
                value,
            },
            OutputError::Draw { path, message } => OutputError::Draw {
                path: moved(path),
                message,
            },
            other @ (OutputError::Frame { .. } | OutputError::Font { .. }) => other,
        }
    }
}

/// Checks that `value`, to be written as JSON to `path`, holds finite numbers only
/// ([`super::finite::check`]): [`OutputError::NonFinite`] names the first that is not. A value
/// the check cannot walk (a failing `Serialize`, a map key JSON cannot hold) is the error
/// serde_json gives it, [`OutputError::Json`].
fn check_finite<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), OutputError> {
    match super::finite::check(value) {
        Ok(()) => Ok(()),
        Err(super::finite::FiniteError::NonFinite { path: key, value }) => {
            Err(OutputError::NonFinite {
                path: path.to_path_buf(),
                key,
                value,
            })
        }
        Err(super::finite::FiniteError::Unserialisable { path: key, message }) => {
            match serde_json::to_string(value) {
                Err(source) => Err(OutputError::Json {
                    path: path.to_path_buf(),
                    source,
                }),
                // serde_json wrote what the check could not walk: refused all the same, as it
                // was not checked.
                Ok(_) => Err(OutputError::InvalidData {
                    path: path.to_path_buf(),
                    message: format!(
                        "cannot be checked for finite numbers at {}: {message}",
                        super::finite::shown(&key)
                    ),
                }),
            }
        }
    }
}

/// `value` as pretty-printed JSON for the file `path`, after checking that it holds finite
/// numbers only: [`OutputError::NonFinite`] names the first NaN or infinite number (never
/// written as `null`); [`OutputError::Json`] if it cannot be serialised (a map with non-string
/// keys, a failing `Serialize`).
pub fn json_text<T: serde::Serialize + ?Sized>(
    path: &Path,
    value: &T,
) -> Result<String, OutputError> {
    checked_json(path, value, serde_json::to_string_pretty)
}

/// `value` as compact JSON on one line (no newline) for the output `path` (a file, or a name
/// such as `standard output` for the `--json` outputs), checked like [`json_text`].
pub fn json_line<T: serde::Serialize + ?Sized>(
    path: &Path,
    value: &T,
) -> Result<String, OutputError> {
    checked_json(path, value, serde_json::to_string)
}

/// `value` written by `write` (pretty or compact) after the finiteness check of [`json_text`].
fn checked_json<T: serde::Serialize + ?Sized>(
    path: &Path,
    value: &T,
    write: fn(&T) -> serde_json::Result<String>,
) -> Result<String, OutputError> {
    check_finite(path, value)?;
    write(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })
}

/// Collapses a possibly multi-line message (polars and plotters produce some) into one line.
pub(crate) fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Distinguishes temporary and probe files made by concurrent writers in one process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// `.name.tmp-<pid>-<n><suffix>` beside `path`. `suffix` lets a caller keep an extension that an
/// encoder looks at (the PNG encoder picks its format from the extension).
pub(crate) fn temp_path(path: &Path, suffix: &str) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "path has no file name to write to",
        )
    })?;
    let n = SEQUENCE.fetch_add(1, Ordering::Relaxed);
    let tmp = format!(
        ".{}.tmp-{}-{n}{suffix}",
        name.to_string_lossy(),
        std::process::id()
    );
    Ok(path.with_file_name(tmp))
}

/// Flushes the finished temporary file `tmp` to disk and renames it over `path`.
pub(crate) fn commit(tmp: &Path, path: &Path) -> io::Result<()> {
    File::open(tmp)?.sync_all()?;
    fs::rename(tmp, path)?;
    // Make the rename itself durable. Opening a directory for syncing is not supported on every
    // platform and file system; the rename has already happened, so a failure here is not an
    // error of the write.
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Runs `produce` on a fresh temporary path beside `path`, then commits it over `path`; on any
/// failure the temporary file is removed and `path` is left untouched. `io_error` turns a failure
/// of the temporary-file handling itself into the caller's error type.
pub(crate) fn replace_with<E>(
    path: &Path,
    suffix: &str,
    io_error: impl Fn(io::Error) -> E,
    produce: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = temp_path(path, suffix).map_err(&io_error)?;
    let result = produce(&tmp).and_then(|()| commit(&tmp, path).map_err(&io_error));
    if result.is_err() {
        // The temporary file may not exist (the failure came first); nothing to report then.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` atomically: a temporary file `.name.tmp-<pid>-<n>` in the same
/// directory is written, fsynced and renamed over `path`. On failure `path` keeps its old
/// contents (or stays absent) and the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    replace_with(
        path,
        "",
        |e| e,
        |tmp| {
            let mut f = OpenOptions::new().write(true).create_new(true).open(tmp)?;
            f.write_all(bytes)
        },
    )
}

/// Writes `bytes` to the new file `path` atomically and without replacing anything: the bytes go
/// to a temporary file beside `path`, fsynced, which is then hard-linked to `path` — the link
/// fails if `path` exists (of any kind), so a file airlube did not make is never overwritten,
/// even when one appears between a check and the write. The temporary name is removed in every
/// case. Used by the commands that write one file (`calibrate`, `new`), which keep no manifest.
pub fn write_new(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = temp_path(path, "")?;
    let result = (|| {
        let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::hard_link(&tmp, path)
    })();
    let _ = fs::remove_file(&tmp);
    result
}

/// `dir/stem.ext`, refusing a stem that is empty or is not a plain file name.
pub(crate) fn output_path(dir: &Path, stem: &str, ext: &str) -> Result<PathBuf, OutputError> {
    let plain = !stem.is_empty()
        && stem != "."
        && stem != ".."
        && !stem.contains(['/', '\\'])
        && !stem.contains('\0');
    if !plain {
        return Err(OutputError::InvalidData {
            path: dir.join(stem),
            message: format!("file stem {stem:?} is not a plain file name"),
        });
    }
    Ok(dir.join(format!("{stem}.{ext}")))
}

/// Longest name or value echoed in a message [characters].
const MAX_ECHO: usize = 80;

/// `text` cut to [`MAX_ECHO`] characters (with an ellipsis), control characters replaced, for
/// messages that echo a name found on disk.
pub(crate) fn clip(text: &str) -> String {
    let mut out: String = text
        .chars()
        .take(MAX_ECHO)
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if text.chars().count() > MAX_ECHO {
        out.push('…');
    }
    out
}

/// Turns an I/O failure on `path` into an [`OutputError::Io`] naming it.
pub(crate) fn io_at(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The refusal of the output folder `path` for `reason`.
pub(crate) fn refused(path: &Path, reason: impl Into<String>) -> OutputError {
    OutputError::Refused {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value serde_json refuses (a map keyed by pairs) is an error naming the file, with
    /// serde_json's error as its source, never an empty file.
    #[test]
    fn unserialisable_json_is_an_error() {
        let map = std::collections::BTreeMap::from([((1, 2), 3)]);
        let e = json_text(Path::new("out/summary.json"), &map).unwrap_err();
        assert!(matches!(e, OutputError::Json { .. }), "{e:?}");
        assert!(
            e.to_string()
                .starts_with("out/summary.json: cannot serialise as JSON"),
            "{e}"
        );
        assert!(std::error::Error::source(&e).is_some());
        assert_eq!(
            json_text(Path::new("a.json"), &[1, 2]).unwrap(),
            "[\n  1,\n  2\n]"
        );
    }
}
