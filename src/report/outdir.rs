//! The output-directory policy shared by every command that writes files (`evaluate`,
//! `simulate`, `optimise`): airlube writes, replaces and deletes only files it created and
//! recorded.
//!
//! * **Claim, before any work** ([`OutDir::claim`]). The requested path must be a directory, a
//!   missing directory whose parent exists (only the last component is created), or a symbolic
//!   link to a directory (followed: the link itself is never replaced). FIFOs, sockets, devices,
//!   regular files and dangling links are refused. The current directory and its ancestors, and
//!   any ancestor of an input file (the study, the profile), are refused. A lock file
//!   (`.airlube.lock`, an advisory `flock` held for the whole run and released by the kernel even
//!   if the process is killed) makes a second concurrent run on the same folder refuse with exit 2
//!   instead of interleaving. The folder must then be empty or hold only what airlube recorded in
//!   its manifest (`.airlube-manifest.json`: name, size and SHA-256 of every file written), other
//!   airlube output folders (sub-folders with their own manifest), and airlube's own lock,
//!   journal and staging entries. Anything else — a user's notes, a recorded file changed since —
//!   is a refusal that names the entries and says how to proceed.
//! * **Publish** ([`OutDir::publish`]). The run builds its files in a staging folder
//!   `.airlube-stage-<pid>-<time>-<n>` inside the output folder (unique per run, marked as
//!   airlube's), then writes a journal naming what moves in and what becomes obsolete, renames
//!   each staged file over its target (each rename atomic: a reader sees a whole old or a whole
//!   new file), writes the new manifest, removes the obsolete files it recorded before, and
//!   removes the journal and the staging folder. A failed build touches nothing outside its
//!   staging folder, which it removes.
//! * **Recovery.** A run killed while publishing leaves its journal; the next run — holding the
//!   lock, so the run that made those entries is provably gone — completes the journal (roll
//!   forward), and removes abandoned staging folders (only their regular files, then the folder;
//!   a staging folder is recognised by its marker file, never by its name alone).
//!
//! No path is taken from file content: manifest and journal entries are plain file names,
//! checked as such, joined to the claimed folder.

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions, TryLockError};
use std::io::{self, Read};
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::atomic::{clip, write_atomic, OutputError};

/// The manifest of an airlube output folder.
pub const MANIFEST: &str = ".airlube-manifest.json";
/// The lock file of an airlube output folder.
pub const LOCK: &str = ".airlube.lock";
/// The publish journal (present only while a publish is under way or was interrupted).
const JOURNAL: &str = ".airlube-publish.json";
/// Prefix of staging folders.
const STAGE_PREFIX: &str = ".airlube-stage-";
/// Marker file inside every staging folder.
const STAGE_MARKER: &str = ".airlube-stage";
/// Format tag written into manifests and journals.
const FORMAT: &str = "airlube-manifest-1";
/// Largest manifest or journal read [bytes]: a report holds tens of files, ~100 bytes each.
const MAX_RECORD_BYTES: u64 = 1 << 20;
/// Most entries inspected in an output folder; a folder with more is refused (reports hold tens).
const MAX_ENTRIES: usize = 10_000;
/// Most foreign entries named in a refusal.
const MAX_NAMED: usize = 5;

/// Distinguishes staging folders of one process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// What a file of the folder was when airlube wrote it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRecord {
    /// Size [bytes].
    bytes: u64,
    /// SHA-256 of the content, lower-case hex.
    sha256: String,
}

/// The record of everything airlube wrote into one output folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    /// [`FORMAT`].
    format: String,
    /// The command that wrote the folder last (`optimise`, `evaluate`, `simulate`).
    command: String,
    /// Every file, by plain name.
    files: BTreeMap<String, FileRecord>,
}

/// A publish in progress: what moves from the staging folder into the output folder and which
/// previously recorded files become obsolete.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Journal {
    /// [`FORMAT`].
    format: String,
    /// The staging folder's plain name.
    stage: String,
    /// Names of the staged files to move in.
    moved: Vec<String>,
    /// Recorded files of the previous manifest to remove.
    obsolete: Vec<String>,
    /// The manifest in force once the publish is complete.
    manifest: Manifest,
}

/// How a publish treats the files of the previous run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Publish {
    /// The new files replace the previous report: previously recorded files the new run does not
    /// write are removed (`optimise`, `evaluate`).
    Replace,
    /// The new files are added to the previous ones, rewriting those of the same name
    /// (`simulate`: one scenario's run does not delete another's).
    Merge,
}

/// An output folder claimed by this run: checked, locked, recovered; see the module docs.
#[derive(Debug)]
pub struct OutDir {
    /// The folder (canonical path).
    dir: PathBuf,
    /// The held lock (released when dropped or when the process ends).
    _lock: File,
    /// The manifest found (empty if the folder was empty or new).
    previous: Manifest,
    /// The command writing.
    command: String,
}

fn io_at(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn refused(path: &Path, reason: impl Into<String>) -> OutputError {
    OutputError::Refused {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Whether `name` is a plain file name: one normal path component, no separators or NUL.
fn is_plain_name(name: &str) -> bool {
    let mut components = Path::new(name).components();
    matches!(
        (components.next(), components.next()),
        (Some(Component::Normal(_)), None)
    ) && !name.contains(['/', '\\', '\0'])
}

/// What kind of node `meta` describes, for messages.
fn kind_of(meta: &fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_file() {
        "a regular file"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_block_device() || t.is_char_device() {
        "a device"
    } else if t.is_symlink() {
        "a symbolic link"
    } else {
        "not a directory"
    }
}

/// SHA-256 and size of the regular file `path`.
fn record_of(path: &Path) -> io::Result<FileRecord> {
    let (bytes, sha256) = sha256_of_file(path)?;
    Ok(FileRecord { bytes, sha256 })
}

/// Size and SHA-256 (lower-case hex) of the regular file `path`, read in 64 KiB blocks; anything
/// but a regular file (after symlinks) is an error, so a FIFO never blocks the read.
pub fn sha256_of_file(path: &Path) -> io::Result<(u64, String)> {
    if !fs::metadata(path)?.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    let mut file = File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        bytes += n as u64;
        hasher.update(&buf[..n]);
    }
    let sha256 = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    Ok((bytes, sha256))
}

/// Reads a small JSON record (manifest or journal) of at most [`MAX_RECORD_BYTES`].
fn read_record<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, OutputError> {
    let meta = fs::symlink_metadata(path).map_err(io_at(path))?;
    if !meta.file_type().is_file() {
        return Err(refused(
            path,
            format!("is {}, not airlube's record", kind_of(&meta)),
        ));
    }
    let mut text = String::new();
    File::open(path)
        .map_err(io_at(path))?
        .take(MAX_RECORD_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| refused(path, format!("is not airlube's record ({e})")))?;
    if text.len() as u64 > MAX_RECORD_BYTES {
        return Err(refused(path, "is too large to be airlube's record"));
    }
    serde_json::from_str(&text).map_err(|e| refused(path, format!("is not airlube's record ({e})")))
}

/// Writes a JSON record atomically.
fn write_record<T: Serialize>(path: &Path, record: &T) -> Result<(), OutputError> {
    let text = super::atomic::json_text(path, record)?;
    write_atomic(path, text.as_bytes()).map_err(io_at(path))
}

impl Manifest {
    fn empty(command: &str) -> Self {
        Manifest {
            format: FORMAT.into(),
            command: command.into(),
            files: BTreeMap::new(),
        }
    }

    /// Reads the manifest of `dir` (empty if there is none), refusing one that is not airlube's or
    /// names something other than plain files.
    fn read(dir: &Path, command: &str) -> Result<Self, OutputError> {
        let path = dir.join(MANIFEST);
        if fs::symlink_metadata(&path).is_err() {
            return Ok(Manifest::empty(command));
        }
        let m: Manifest = read_record(&path)?;
        if m.format != FORMAT || m.files.keys().any(|n| !is_plain_name(n) || is_reserved(n)) {
            return Err(refused(&path, "is not an airlube manifest"));
        }
        Ok(m)
    }
}

/// Names airlube reserves for its own bookkeeping in an output folder.
fn is_reserved(name: &str) -> bool {
    name == MANIFEST
        || name == LOCK
        || name == JOURNAL
        || name.starts_with(STAGE_PREFIX)
        || is_bookkeeping_temp(name)
}

/// A temporary file of an atomic write of the manifest or the journal (`.NAME.tmp-…`).
fn is_bookkeeping_temp(name: &str) -> bool {
    [MANIFEST, JOURNAL]
        .iter()
        .any(|r| name.starts_with(&format!(".{r}.tmp-")))
}

/// Whether `path` is a staging folder made by airlube: a real directory with the staging prefix
/// holding the marker, or empty (a run killed between creating the folder and writing the marker;
/// removing an empty folder loses nothing).
fn is_stage(path: &Path, name: &str) -> bool {
    name.starts_with(STAGE_PREFIX)
        && fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_dir())
        && (fs::symlink_metadata(path.join(STAGE_MARKER)).is_ok_and(|m| m.file_type().is_file())
            || fs::read_dir(path).is_ok_and(|mut entries| entries.next().is_none()))
}

/// Whether `path` is another airlube output folder (a real directory with a manifest).
fn is_nested_output(path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_dir())
        && fs::symlink_metadata(path.join(MANIFEST)).is_ok_and(|m| m.file_type().is_file())
}

/// Resolves the requested output path to the canonical folder it designates, creating its last
/// component if missing (`create_parent`: also a missing parent, for the default `reports/NAME`).
/// Returns the folder and whether it was created.
fn resolve(requested: &Path, create_parent: bool) -> Result<(PathBuf, bool), OutputError> {
    if requested.as_os_str().is_empty() {
        return Err(refused(requested, "is empty: give a folder"));
    }
    match fs::symlink_metadata(requested) {
        Ok(meta) if meta.file_type().is_dir() => {
            Ok((requested.canonicalize().map_err(io_at(requested))?, false))
        }
        Ok(meta) if meta.file_type().is_symlink() => match fs::metadata(requested) {
            Ok(target) if target.is_dir() => {
                Ok((requested.canonicalize().map_err(io_at(requested))?, false))
            }
            Ok(target) => Err(refused(
                requested,
                format!(
                    "is a symbolic link to {}: airlube writes only into directories",
                    kind_of(&target)
                ),
            )),
            Err(_) => Err(refused(
                requested,
                "is a dangling symbolic link: give an existing folder or a new path",
            )),
        },
        Ok(meta) => Err(OutputError::NotADirectory {
            path: requested.to_path_buf(),
            kind: kind_of(&meta),
        }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let name = match requested.components().next_back() {
                Some(Component::Normal(n)) => n.to_os_string(),
                _ => {
                    return Err(refused(
                        requested,
                        "does not end in a folder name (`.` and `..` are refused)",
                    ))
                }
            };
            let parent = match requested.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            if create_parent && fs::symlink_metadata(parent).is_err() {
                fs::create_dir_all(parent).map_err(io_at(parent))?;
            }
            match fs::metadata(parent) {
                Ok(m) if m.is_dir() => {}
                Ok(m) => {
                    return Err(OutputError::NotADirectory {
                        path: parent.to_path_buf(),
                        kind: kind_of(&m),
                    })
                }
                Err(e) if e.kind() == io::ErrorKind::NotFound => {
                    return Err(OutputError::MissingParent {
                        path: requested.to_path_buf(),
                        parent: parent.to_path_buf(),
                    })
                }
                Err(source) => {
                    return Err(OutputError::Io {
                        path: parent.to_path_buf(),
                        source,
                    })
                }
            }
            let dir = parent.canonicalize().map_err(io_at(parent))?.join(name);
            match fs::create_dir(&dir) {
                Ok(()) => Ok((dir, true)),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => resolve(&dir, false),
                Err(source) => Err(OutputError::NotWritable { path: dir, source }),
            }
        }
        Err(source) => Err(OutputError::Io {
            path: requested.to_path_buf(),
            source,
        }),
    }
}

/// Refuses a folder that is the current directory or one of its ancestors, or an ancestor of an
/// input file.
fn refuse_ancestors(dir: &Path, requested: &Path, inputs: &[&Path]) -> Result<(), OutputError> {
    if let Ok(cwd) = std::env::current_dir().and_then(|c| c.canonicalize()) {
        if cwd.starts_with(dir) {
            return Err(refused(
                requested,
                "is the current directory or one of its ancestors: give a folder of its own (e.g. reports/NAME)",
            ));
        }
    }
    for input in inputs {
        if let Ok(file) = input.canonicalize() {
            if file.starts_with(dir) {
                return Err(refused(
                    requested,
                    format!(
                        "holds the input file {}: give a folder of its own (e.g. reports/NAME)",
                        input.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Checks that every entry of `dir` is airlube's (see the module docs) against `manifest`.
fn check_contents(dir: &Path, requested: &Path, manifest: &Manifest) -> Result<(), OutputError> {
    let mut foreign = Vec::new();
    let mut changed = Vec::new();
    let mut count = 0usize;
    for entry in fs::read_dir(dir).map_err(io_at(dir))? {
        let entry = entry.map_err(io_at(dir))?;
        count += 1;
        if count > MAX_ENTRIES {
            return Err(refused(
                requested,
                format!("holds more than {MAX_ENTRIES} entries: not an airlube output folder"),
            ));
        }
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        let ours = if name == MANIFEST || name == LOCK || name == JOURNAL {
            fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file())
        } else if is_bookkeeping_temp(&name) {
            true
        } else if name.starts_with(STAGE_PREFIX) {
            is_stage(&path, &name)
        } else if let Some(record) = manifest.files.get(&name) {
            match fs::symlink_metadata(&path) {
                Ok(m) if m.file_type().is_file() => {
                    if record_of(&path).map_err(io_at(&path))? != *record {
                        changed.push(name.clone());
                    }
                    true
                }
                _ => false,
            }
        } else {
            is_nested_output(&path)
        };
        if !ours {
            foreign.push(name);
        }
    }
    let list = |names: &mut Vec<String>| {
        names.sort();
        let more = names.len().saturating_sub(MAX_NAMED);
        let shown: Vec<String> = names.iter().take(MAX_NAMED).map(|n| clip(n)).collect();
        if more > 0 {
            format!("{} and {more} more", shown.join(", "))
        } else {
            shown.join(", ")
        }
    };
    if !foreign.is_empty() {
        return Err(refused(
            requested,
            format!(
                "holds files airlube did not write ({}): give an empty or new folder, or move them away",
                list(&mut foreign)
            ),
        ));
    }
    if !changed.is_empty() {
        return Err(refused(
            requested,
            format!(
                "holds report files changed since airlube wrote them ({}): give another folder, or move them away",
                list(&mut changed)
            ),
        ));
    }
    Ok(())
}

/// Removes a staging folder: its regular files, then its marker (last, so that a folder an
/// interrupted removal leaves is still recognised as airlube's), then the folder.
fn remove_stage(stage: &Path) -> Result<(), OutputError> {
    for entry in fs::read_dir(stage).map_err(io_at(stage))? {
        let entry = entry.map_err(io_at(stage))?;
        let path = entry.path();
        if entry.file_name() != STAGE_MARKER
            && fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file())
        {
            fs::remove_file(&path).map_err(io_at(&path))?;
        }
    }
    let marker = stage.join(STAGE_MARKER);
    match fs::remove_file(&marker) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(source) => {
            return Err(OutputError::Io {
                path: marker,
                source,
            })
        }
    }
    fs::remove_dir(stage).map_err(io_at(stage))
}

/// Completes the publish `journal` in `dir` (idempotent: run again after an interruption).
fn apply_journal(dir: &Path, journal: &Journal) -> Result<(), OutputError> {
    let stage = dir.join(&journal.stage);
    for name in &journal.moved {
        let from = stage.join(name);
        if fs::symlink_metadata(&from).is_ok() {
            let to = dir.join(name);
            fs::rename(&from, &to).map_err(io_at(&to))?;
        }
    }
    write_record(&dir.join(MANIFEST), &journal.manifest)?;
    for name in &journal.obsolete {
        let path = dir.join(name);
        match fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(source) => return Err(OutputError::Io { path, source }),
        }
    }
    if fs::symlink_metadata(&stage).is_ok() {
        remove_stage(&stage)?;
    }
    let journal_path = dir.join(JOURNAL);
    fs::remove_file(&journal_path).map_err(io_at(&journal_path))?;
    if let Ok(d) = File::open(dir) {
        // Durability of the renames; not supported everywhere, and the renames have happened.
        let _ = d.sync_all();
    }
    Ok(())
}

/// Refuses to complete a journal that would overwrite or remove a file airlube did not write: a
/// file a journal moves over or removes must be absent, or hold exactly what the folder's manifest
/// (the previous run) or the journal's new manifest (already moved in) records; its staging folder
/// must be airlube's (marked) or gone. A journal is file content, so it is checked like any input.
fn check_journal_targets(dir: &Path, journal: &Journal) -> Result<(), OutputError> {
    let old = Manifest::read(dir, &journal.manifest.command)?;
    let stage = dir.join(&journal.stage);
    if fs::symlink_metadata(&stage).is_ok() && !is_stage(&stage, &journal.stage) {
        return Err(refused(
            dir,
            format!("{}: not an airlube staging folder", clip(&journal.stage)),
        ));
    }
    let recorded = |name: &str| -> Result<bool, OutputError> {
        let path = dir.join(name);
        match fs::symlink_metadata(&path) {
            Err(_) => Ok(true),
            Ok(m) if m.file_type().is_file() => {
                let now = record_of(&path).map_err(io_at(&path))?;
                Ok(old.files.get(name) == Some(&now)
                    || journal.manifest.files.get(name) == Some(&now))
            }
            Ok(_) => Ok(false),
        }
    };
    for name in journal.moved.iter().chain(&journal.obsolete) {
        if !recorded(name)? {
            return Err(refused(
                dir,
                format!(
                    "its publish journal would replace or remove {}, which airlube did not record: move the journal .airlube-publish.json away or give another folder",
                    clip(name)
                ),
            ));
        }
    }
    Ok(())
}

/// How long a claim waits for a held lock before it refuses the folder [s].
///
/// A lock is also held, for a moment, by a process this one is starting: between `fork` and
/// `exec` the child shares every open file, the lock's too (close-on-exec closes it only at
/// `exec`). A run that claims a folder just after an earlier claim in the same process would
/// otherwise be refused while an unrelated child starts. A real concurrent run holds its lock
/// for its whole duration, far longer than this.
const LOCK_GRACE_S: f64 = 2.0;

/// `try_lock` on `lock`, retried every 20 ms for up to [`LOCK_GRACE_S`] while it would block.
fn lock_with_grace(lock: &File) -> Result<(), TryLockError> {
    let start = std::time::Instant::now();
    loop {
        match lock.try_lock() {
            Err(TryLockError::WouldBlock) if start.elapsed().as_secs_f64() < LOCK_GRACE_S => {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            other => return other,
        }
    }
}

/// Finishes what runs killed earlier left in `dir` (called with the lock held).
fn recover(dir: &Path) -> Result<(), OutputError> {
    let journal_path = dir.join(JOURNAL);
    if fs::symlink_metadata(&journal_path).is_ok() {
        let journal: Journal = read_record(&journal_path)?;
        let plain = journal.format == FORMAT
            && journal.stage.starts_with(STAGE_PREFIX)
            && is_plain_name(&journal.stage)
            && journal
                .moved
                .iter()
                .chain(&journal.obsolete)
                .chain(journal.manifest.files.keys())
                .all(|n| is_plain_name(n) && !is_reserved(n));
        if !plain {
            return Err(refused(&journal_path, "is not an airlube publish journal"));
        }
        check_journal_targets(dir, &journal)?;
        apply_journal(dir, &journal)?;
    }
    for entry in fs::read_dir(dir).map_err(io_at(dir))? {
        let entry = entry.map_err(io_at(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        if is_stage(&path, &name) {
            remove_stage(&path)?;
        } else if is_bookkeeping_temp(&name)
            && fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file())
        {
            fs::remove_file(&path).map_err(io_at(&path))?;
        }
    }
    Ok(())
}

impl OutDir {
    /// Claims the output folder `requested` for `command` before any work (module docs):
    /// resolves and checks it, refuses the current directory, its ancestors and ancestors of
    /// `inputs`, takes the lock, completes interrupted publishes and checks that everything in
    /// the folder is airlube's. `create_parent` allows creating a missing parent (used only for
    /// the default `reports/NAME`).
    pub fn claim(
        requested: &Path,
        inputs: &[&Path],
        command: &str,
        create_parent: bool,
    ) -> Result<OutDir, OutputError> {
        // Refuse ancestors before creating anything.
        if fs::symlink_metadata(requested).is_ok() {
            if let Ok(c) = requested.canonicalize() {
                refuse_ancestors(&c, requested, inputs)?;
            }
        }
        let (dir, created) = resolve(requested, create_parent)?;
        refuse_ancestors(&dir, requested, inputs)?;
        let manifest = Manifest::read(&dir, command)?;
        // A first look before creating the lock file in someone else's folder (a folder with a
        // publish journal is airlube's; its contents are checked once the journal is complete).
        let journal =
            fs::symlink_metadata(dir.join(JOURNAL)).is_ok_and(|m| m.file_type().is_file());
        if !created && !journal {
            check_contents(&dir, requested, &manifest)?;
        }
        let lock_path = dir.join(LOCK);
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(|source| OutputError::NotWritable {
                path: requested.to_path_buf(),
                source,
            })?;
        match lock_with_grace(&lock) {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(refused(
                    requested,
                    "another airlube run is writing into this folder: wait for it to finish, or give another folder",
                ))
            }
            Err(TryLockError::Error(source)) => {
                return Err(OutputError::Io {
                    path: lock_path,
                    source,
                })
            }
        }
        recover(&dir)?;
        let previous = Manifest::read(&dir, command)?;
        check_contents(&dir, requested, &previous)?;
        Ok(OutDir {
            dir,
            _lock: lock,
            previous,
            command: command.into(),
        })
    }

    /// The claimed folder (canonical path).
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Builds the run's files with `build` in a fresh staging folder and publishes them into the
    /// claimed folder (module docs). `build` must write only regular files into the folder it is
    /// given. On a failed build nothing outside the staging folder changes.
    pub fn publish(
        &mut self,
        mode: Publish,
        build: impl FnOnce(&Path) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        let stage_name = format!(
            "{STAGE_PREFIX}{}-{}-{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos()),
            SEQUENCE.fetch_add(1, Ordering::Relaxed)
        );
        let stage = self.dir.join(&stage_name);
        fs::create_dir(&stage).map_err(io_at(&stage))?;
        let marker = stage.join(STAGE_MARKER);
        let staged = fs::write(&marker, b"airlube staging folder\n")
            .map_err(io_at(&marker))
            .and_then(|()| build(&stage))
            .and_then(|()| self.staged_files(&stage));
        let staged = match staged {
            Ok(s) => s,
            Err(e) => {
                let _ = remove_stage(&stage);
                return Err(e);
            }
        };
        let mut manifest = match mode {
            Publish::Replace => Manifest::empty(&self.command),
            Publish::Merge => Manifest {
                command: self.command.clone(),
                ..self.previous.clone()
            },
        };
        manifest.files.extend(staged.clone());
        let obsolete: Vec<String> = self
            .previous
            .files
            .keys()
            .filter(|n| !manifest.files.contains_key(*n))
            .cloned()
            .collect();
        let journal = Journal {
            format: FORMAT.into(),
            stage: stage_name,
            moved: staged.keys().cloned().collect(),
            obsolete,
            manifest: manifest.clone(),
        };
        if let Err(e) = write_record(&self.dir.join(JOURNAL), &journal) {
            let _ = remove_stage(&stage);
            return Err(e);
        }
        apply_journal(&self.dir, &journal)?;
        self.previous = manifest;
        Ok(())
    }

    /// The regular files the build left in `stage` (other than the marker), with their records.
    fn staged_files(&self, stage: &Path) -> Result<BTreeMap<String, FileRecord>, OutputError> {
        let mut files = BTreeMap::new();
        for entry in fs::read_dir(stage).map_err(io_at(stage))? {
            let entry = entry.map_err(io_at(stage))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name == STAGE_MARKER {
                continue;
            }
            let path = entry.path();
            let meta = fs::symlink_metadata(&path).map_err(io_at(&path))?;
            if !meta.file_type().is_file() || !is_plain_name(&name) || is_reserved(&name) {
                return Err(OutputError::InvalidData {
                    path,
                    message: "a report may hold only regular files with plain names".into(),
                });
            }
            files.insert(name, record_of(&path).map_err(io_at(&path))?);
        }
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_names() {
        for ok in ["summary.json", "a b.png", ".hidden"] {
            assert!(is_plain_name(ok), "{ok}");
        }
        for bad in ["", ".", "..", "a/b", "/abs", "../x", "a\\b", "x\0"] {
            assert!(!is_plain_name(bad), "{bad:?}");
        }
    }

    #[test]
    fn sha256_of_abc() {
        // FIPS 180-2, appendix B.1.
        let dir = std::env::temp_dir().join(format!("airlube-outdir-sha-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let f = dir.join("abc");
        fs::write(&f, b"abc").unwrap();
        let r = record_of(&f).unwrap();
        fs::remove_dir_all(&dir).unwrap();
        assert_eq!(r.bytes, 3);
        assert_eq!(
            r.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
