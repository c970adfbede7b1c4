//! The manifest of an airlube output folder (`.airlube-manifest.json`): the name, size and
//! SHA-256 of every file airlube wrote there, and — while a publish is under way or after one was
//! interrupted — the staged files moving in ([`super::outdir`] module docs). It is the only
//! authority on what airlube may replace or remove in the folder.

use std::collections::BTreeMap;
use std::io;
use std::path::{Component, Path};

use serde::{Deserialize, Serialize};

use super::atomic::{io_at, refused, OutputError};
use super::held_dir::HeldDir;

/// The manifest of an airlube output folder.
pub(crate) const MANIFEST: &str = ".airlube-manifest.json";
/// The lock file of an airlube output folder.
pub(crate) const LOCK: &str = ".airlube.lock";
/// Prefix of staging folders.
pub(crate) const STAGE_PREFIX: &str = ".airlube-stage-";
/// Marker file inside every staging folder.
pub(crate) const STAGE_MARKER: &str = ".airlube-stage";
/// Format tag written into manifests.
pub(crate) const FORMAT: &str = "airlube-manifest-1";
/// Largest manifest read [bytes]: a report holds tens of files, ~100 bytes each.
const MAX_RECORD_BYTES: u64 = 1 << 20;

/// What a file of the folder was when airlube wrote it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileRecord {
    /// Size [bytes].
    pub(crate) bytes: u64,
    /// SHA-256 of the content, lower-case hex.
    pub(crate) sha256: String,
}

/// A publish under way (or interrupted), recorded in the manifest before any file moves.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Pending {
    /// The staging folder's plain name.
    pub(crate) stage: String,
    /// The command publishing.
    pub(crate) command: String,
    /// The staged files moving in, with what they hold.
    pub(crate) incoming: BTreeMap<String, FileRecord>,
    /// Whether the incoming files replace the recorded ones ([`super::Publish::Replace`]: the recorded
    /// files not incoming are removed) or are added to them ([`super::Publish::Merge`]).
    pub(crate) replace: bool,
}

/// The record of everything airlube wrote into one output folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Manifest {
    /// [`FORMAT`].
    pub(crate) format: String,
    /// The command that wrote the folder last (`optimise`, `evaluate`, `simulate`, …).
    pub(crate) command: String,
    /// Every file, by plain name.
    pub(crate) files: BTreeMap<String, FileRecord>,
    /// The publish under way, if any (absent from a complete folder's manifest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) publish: Option<Pending>,
}

/// Whether `name` is a plain file name: one normal path component, no separators or NUL.
pub(crate) fn is_plain_name(name: &str) -> bool {
    let mut components = Path::new(name).components();
    matches!(
        (components.next(), components.next()),
        (Some(Component::Normal(_)), None)
    ) && !name.contains(['/', '\\', '\0'])
}

/// The record of the regular file `name` of `held`.
pub(crate) fn record_of(held: &HeldDir, name: &str) -> io::Result<FileRecord> {
    let (bytes, sha256) = held.digest(name)?;
    Ok(FileRecord { bytes, sha256 })
}

/// Names airlube reserves for its own bookkeeping in an output folder.
pub(crate) fn is_reserved(name: &str) -> bool {
    name == MANIFEST || name == LOCK || name.starts_with(STAGE_PREFIX) || is_bookkeeping_temp(name)
}

/// A temporary file of an atomic write of the manifest (`..airlube-manifest.json.tmp-…`).
pub(crate) fn is_bookkeeping_temp(name: &str) -> bool {
    name.starts_with(&format!(".{MANIFEST}.tmp-"))
}

impl Manifest {
    /// The manifest of a folder airlube has not written into yet.
    pub(crate) fn empty(command: &str) -> Self {
        Manifest {
            format: FORMAT.into(),
            command: command.into(),
            files: BTreeMap::new(),
            publish: None,
        }
    }

    /// Whether every name it records is a plain, unreserved file name and its staging folder's
    /// name is a staging folder's.
    pub(crate) fn is_plain(&self) -> bool {
        let plain = |n: &String| is_plain_name(n) && !is_reserved(n);
        self.format == FORMAT
            && self.files.keys().all(plain)
            && self.publish.as_ref().is_none_or(|p| {
                p.stage.starts_with(STAGE_PREFIX)
                    && is_plain_name(&p.stage)
                    && p.incoming.keys().all(plain)
            })
    }

    /// Whether `name` is one of its files, before or after the publish under way.
    pub(crate) fn records(&self, name: &str) -> bool {
        self.files.contains_key(name)
            || self
                .publish
                .as_ref()
                .is_some_and(|p| p.incoming.contains_key(name))
    }

    /// Whether `record` is what it records for `name`, before or after the publish under way.
    pub(crate) fn allows(&self, name: &str, record: &FileRecord) -> bool {
        self.files.get(name) == Some(record)
            || self
                .publish
                .as_ref()
                .is_some_and(|p| p.incoming.get(name) == Some(record))
    }

    /// The manifest in force once the publish under way is complete, and the recorded files it
    /// makes obsolete.
    pub(crate) fn completed(&self) -> (Manifest, Vec<String>) {
        let Some(p) = &self.publish else {
            return (self.clone(), Vec::new());
        };
        let mut files = if p.replace {
            BTreeMap::new()
        } else {
            self.files.clone()
        };
        files.extend(p.incoming.clone());
        let obsolete = self
            .files
            .keys()
            .filter(|n| !files.contains_key(*n))
            .cloned()
            .collect();
        let done = Manifest {
            format: FORMAT.into(),
            command: p.command.clone(),
            files,
            publish: None,
        };
        (done, obsolete)
    }

    /// Reads the manifest of the held folder `dir` (empty if there is none), refusing one that
    /// is not a regular file, is not airlube's or names something other than plain files.
    pub(crate) fn read(held: &HeldDir, dir: &Path, command: &str) -> Result<Self, OutputError> {
        let path = dir.join(MANIFEST);
        if held.kind(MANIFEST).map_err(io_at(&path))?.is_none() {
            return Ok(Manifest::empty(command));
        }
        let bytes = held
            .read(MANIFEST, MAX_RECORD_BYTES)
            .map_err(|e| refused(&path, format!("is not airlube's manifest ({e})")))?;
        let m: Manifest = serde_json::from_slice(&bytes)
            .map_err(|e| refused(&path, format!("is not airlube's manifest ({e})")))?;
        if !m.is_plain() {
            return Err(refused(&path, "is not an airlube manifest"));
        }
        Ok(m)
    }

    /// Writes the manifest into the held folder `dir`, atomically.
    pub(crate) fn write(&self, held: &HeldDir, dir: &Path) -> Result<(), OutputError> {
        let path = dir.join(MANIFEST);
        let text = super::atomic::json_text(&path, self)?;
        held.write_atomic(MANIFEST, text.as_bytes())
            .map_err(io_at(&path))
    }
}

/// Another airlube output folder read as an input (`merge` reads sweep shards): held by its
/// handle, with the manifest it holds, whose records every file read must match.
#[derive(Debug)]
pub(crate) struct RecordedFolder {
    /// The folder as given, for messages.
    dir: std::path::PathBuf,
    /// Its handle.
    held: HeldDir,
    /// Its manifest.
    manifest: Manifest,
}

impl RecordedFolder {
    /// Opens `dir` (a link to a folder is followed), which must be a complete output folder of
    /// `command`: a manifest of that command with no publish under way.
    pub(crate) fn open(dir: &Path, command: &str) -> Result<Self, String> {
        let at = |e: &dyn std::fmt::Display| format!("{}: {e}", dir.display());
        let held = dir
            .canonicalize()
            .and_then(|c| HeldDir::open(&c))
            .map_err(|e| at(&format!("cannot be opened as a folder ({e})")))?;
        if held.kind(MANIFEST).map_err(|e| at(&e))?.is_none() {
            return Err(at(&format!(
                "not an output folder of `airlube {command}` (no {MANIFEST})"
            )));
        }
        let manifest = Manifest::read(&held, dir, command).map_err(|e| e.to_string())?;
        if manifest.command != command {
            return Err(at(&format!(
                "the output of `airlube {}`, not of `airlube {command}`",
                super::atomic::clip(&manifest.command)
            )));
        }
        if manifest.publish.is_some() {
            return Err(at(&"its last run did not complete: run it again"));
        }
        Ok(RecordedFolder {
            dir: dir.to_path_buf(),
            held,
            manifest,
        })
    }

    /// Whether the manifest records the file `name`.
    pub(crate) fn records(&self, name: &str) -> bool {
        self.manifest.files.contains_key(name)
    }

    /// Checks that every file the manifest records is present and holds what it records.
    pub(crate) fn verify(&self) -> Result<(), String> {
        for name in self.manifest.files.keys() {
            self.check(name, &record_of(&self.held, name))?;
        }
        Ok(())
    }

    /// The bytes of the recorded file `name` (at most `max`), checked against its record: the
    /// bytes returned are the bytes whose SHA-256 was checked.
    pub(crate) fn read(&self, name: &str, max: u64) -> Result<Vec<u8>, String> {
        let bytes = self
            .held
            .read(name, max)
            .map_err(|e| format!("{}: {e}", self.dir.join(name).display()))?;
        let digest = super::held_dir::digest_of(bytes.as_slice())
            .map(|(b, sha256)| FileRecord { bytes: b, sha256 });
        self.check(name, &digest)?;
        Ok(bytes)
    }

    /// Refuses `name` unless the manifest records it and `now` is its record.
    fn check(&self, name: &str, now: &io::Result<FileRecord>) -> Result<(), String> {
        let path = self.dir.join(name);
        let Some(recorded) = self.manifest.files.get(name) else {
            return Err(format!(
                "{}: not recorded in the folder's {MANIFEST}",
                path.display()
            ));
        };
        match now {
            Ok(r) if r == recorded => Ok(()),
            Ok(r) => Err(format!(
                "{}: changed since airlube wrote it ({} bytes, SHA-256 {}; its manifest records {} bytes, SHA-256 {})",
                path.display(),
                r.bytes,
                short(&r.sha256),
                recorded.bytes,
                short(&recorded.sha256)
            )),
            Err(e) => Err(format!("{}: {e}", path.display())),
        }
    }
}

/// The first 12 characters of a hash, for messages (control characters replaced).
fn short(hash: &str) -> String {
    super::atomic::clip(&hash.chars().take(12).collect::<String>())
}
