//! The output-directory policy shared by every command that writes files (`evaluate`,
//! `simulate`, `optimise`, `sweep`, `merge`, `calibrate --report`): airlube writes, replaces and
//! deletes only files it created and recorded.
//!
//! * **Claim, before any work** ([`OutDir::claim`]). The requested path must be a directory, a
//!   missing directory whose parent exists (only the last component is created), or a symbolic
//!   link to a directory (followed: the link itself is never replaced). FIFOs, sockets, devices,
//!   regular files and dangling links are refused. The current directory and its ancestors, and
//!   any ancestor of an input file (the study, the profile), are refused. The folder is then
//!   opened and **held by its handle until the run ends** (`held_dir`): every later
//!   look-up, write, rename and removal is relative to the handle, so a folder moved away or
//!   replaced by a link during the run is not followed. Its contents are checked before anything
//!   is written into it: it must be empty or hold only what its manifest
//!   (`.airlube-manifest.json`: name, size and SHA-256 of every file written) records, other
//!   airlube output folders (sub-folders with their own manifest), and airlube's own lock,
//!   staging folders and temporary manifest files. Anything else — a user's notes, a recorded
//!   file changed since — is a refusal that names the entries and says how to proceed, and
//!   nothing has been created. Only then is the lock file (`.airlube.lock`, an advisory `flock`
//!   held for the whole run and released by the kernel even if the process is killed) opened:
//!   without following a link, refused unless it is a regular file (a FIFO lock is never waited
//!   on). A second concurrent run on the same folder is refused with exit 2.
//! * **Publish** ([`OutDir::publish`]). The run builds its files in a staging folder
//!   `.airlube-stage-<pid>-<time>-<n>` inside the output folder (unique per run, marked as
//!   airlube's by a marker file), then records the publish in the manifest itself — the files
//!   of the previous run still recorded, the staged files recorded as incoming — and only then
//!   renames each staged file over its target (each rename atomic: a reader sees a whole old or
//!   a whole new file), removes the previous run's files the new one does not write, writes the
//!   final manifest and removes the staging folder. At every moment the manifest on disk
//!   records every file airlube put in the folder. A failed build touches nothing outside its
//!   staging folder, which it removes.
//! * **Recovery.** A run killed while publishing leaves a manifest with its publish recorded;
//!   the next run — holding the lock, so the run that made those entries is provably gone, and
//!   only after the folder's contents held against that manifest — completes it (roll forward):
//!   it moves in, replaces and removes only what that existing manifest records. It removes
//!   abandoned staging folders: only their regular files, then the marker, then the folder; a
//!   staging folder is recognised by its marker, never by its name alone, and one holding
//!   anything but regular files (a sub-folder, a link) is left as it is and the folder refused,
//!   naming the entry.
//!
//! No path is taken from file content: manifest entries are plain file names, checked as such,
//! looked up relative to the held folder.

use std::collections::BTreeMap;
use std::fs::{self, File, TryLockError};
use std::io;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

pub mod atomic;
pub mod finite;
pub(crate) mod held_dir;
pub(crate) mod manifest;

pub use atomic::{write_atomic, write_new, OutputError};

use atomic::{clip, io_at, refused};
use held_dir::{digest_of, HeldDir};
use manifest::{
    is_bookkeeping_temp, is_plain_name, is_reserved, record_of, FileRecord, Manifest, Pending,
    LOCK, MANIFEST, STAGE_MARKER, STAGE_PREFIX,
};

/// Most entries inspected in an output folder; a folder with more is refused (reports hold tens).
const MAX_ENTRIES: usize = 10_000;
/// Most foreign entries named in a refusal.
const MAX_NAMED: usize = 5;

/// Distinguishes staging folders of one process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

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

/// What an output folder may already hold for a claim to accept it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Reuse {
    /// Any airlube output (recorded files of any command, nested output folders).
    Any,
    /// Nothing but the same command's earlier output (`merge`: a folder holding a sweep's shard
    /// or another command's report is refused).
    SameCommand,
}

/// An output folder claimed by this run: checked, held, locked, recovered; see the module docs.
#[derive(Debug)]
pub struct OutDir {
    /// The folder (canonical path when claimed), for messages.
    dir: PathBuf,
    /// The folder's handle.
    held: HeldDir,
    /// The path the build's writers use to reach the held folder
    /// ([`HeldDir::path_for_writers`]).
    writers: PathBuf,
    /// The held lock (released when dropped or when the process ends).
    _lock: File,
    /// The manifest found (empty if the folder was empty or new).
    previous: Manifest,
    /// The command writing.
    command: String,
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

/// Size and SHA-256 (lower-case hex) of the regular file `path` (an input: symbolic links are
/// followed), read in 64 KiB blocks; anything but a regular file is an error, so a FIFO never
/// blocks the read.
pub fn sha256_of_file(path: &Path) -> io::Result<(u64, String)> {
    use std::os::unix::fs::OpenOptionsExt;
    if !fs::metadata(path)?.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    let file = fs::OpenOptions::new()
        .read(true)
        .custom_flags(rustix::fs::OFlags::NONBLOCK.bits() as i32)
        .open(path)?;
    if !file.metadata()?.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    digest_of(file)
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

/// Checks that every entry of the held folder is airlube's (see the module docs) against
/// `manifest`; `reuse` says whether nested output folders are accepted.
fn check_contents(
    held: &HeldDir,
    requested: &Path,
    manifest: &Manifest,
    reuse: Reuse,
) -> Result<(), OutputError> {
    let names = held.names(MAX_ENTRIES).map_err(|e| {
        refused(
            requested,
            format!("cannot be read as an airlube output folder ({e})"),
        )
    })?;
    let mut foreign = Vec::new();
    let mut changed = Vec::new();
    let mut nested = Vec::new();
    for name in names {
        let Some(kind) = held.kind(&name).map_err(io_at(requested))? else {
            continue;
        };
        let ours = if name == MANIFEST || name == LOCK || is_bookkeeping_temp(&name) {
            kind.is_file()
        } else if name.starts_with(STAGE_PREFIX) {
            match stage_state(held, &name, kind) {
                Ok(ours) => ours,
                Err(inner) => {
                    foreign.push(inner);
                    true
                }
            }
        } else if manifest.records(&name) {
            if kind.is_file() {
                let now = record_of(held, &name).map_err(io_at(requested))?;
                if !manifest.allows(&name, &now) {
                    changed.push(name.clone());
                }
            }
            kind.is_file()
        } else if is_nested_output(held, &name, kind) {
            nested.push(name.clone());
            true
        } else {
            false
        };
        if !ours {
            foreign.push(name);
        }
    }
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
    if reuse == Reuse::SameCommand && !nested.is_empty() {
        return Err(refused(
            requested,
            format!(
                "holds other airlube output folders ({}): give an empty or new folder",
                list(&mut nested)
            ),
        ));
    }
    Ok(())
}

/// `names`, sorted, the first [`MAX_NAMED`] of them clipped and joined.
fn list(names: &mut [String]) -> String {
    names.sort();
    let more = names.len().saturating_sub(MAX_NAMED);
    let shown: Vec<String> = names.iter().take(MAX_NAMED).map(|n| clip(n)).collect();
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

/// Whether the entry `name` (of kind `kind`, named like a staging folder) is airlube's staging
/// folder: a real directory holding the marker and otherwise only regular files, or an empty one
/// (a run killed between creating the folder and writing the marker; removing it loses
/// nothing). `Err` names an entry inside a marked staging folder that airlube did not make (a
/// sub-folder, a link), which keeps the folder from being removed.
fn stage_state(held: &HeldDir, name: &str, kind: rustix::fs::FileType) -> Result<bool, String> {
    if !kind.is_dir() {
        return Ok(false);
    }
    let Ok(stage) = held.open_dir(name) else {
        return Ok(false);
    };
    let Ok(entries) = stage.names(MAX_ENTRIES) else {
        return Ok(false);
    };
    let marked = matches!(stage.kind(STAGE_MARKER), Ok(Some(t)) if t.is_file());
    if !marked {
        return Ok(entries.is_empty());
    }
    for entry in entries {
        if !matches!(stage.kind(&entry), Ok(Some(t)) if t.is_file()) {
            return Err(format!("{name}/{entry}"));
        }
    }
    Ok(true)
}

/// Whether `name` is another airlube output folder (a real directory with a manifest).
fn is_nested_output(held: &HeldDir, name: &str, kind: rustix::fs::FileType) -> bool {
    kind.is_dir()
        && held
            .open_dir(name)
            .is_ok_and(|d| matches!(d.kind(MANIFEST), Ok(Some(t)) if t.is_file()))
}

/// Removes the staging folder `name` of `held`: its regular files, then its marker (last, so
/// that a folder an interrupted removal leaves is still recognised as airlube's), then the
/// folder. Anything but a regular file inside is left, with the marker, and is an error.
fn remove_stage(held: &HeldDir, dir: &Path, name: &str) -> Result<(), OutputError> {
    let path = dir.join(name);
    let stage = held.open_dir(name).map_err(io_at(&path))?;
    let mut kept = None;
    for entry in stage.names(MAX_ENTRIES).map_err(io_at(&path))? {
        if entry == STAGE_MARKER {
            continue;
        }
        match stage.kind(&entry).map_err(io_at(&path))? {
            Some(t) if t.is_file() => stage.unlink(&entry).map_err(io_at(&path.join(&entry)))?,
            Some(_) => kept = Some(entry),
            None => {}
        }
    }
    if let Some(entry) = kept {
        return Err(refused(
            dir,
            format!(
                "its staging folder holds {}, which airlube did not make: move it away",
                clip(&format!("{name}/{entry}"))
            ),
        ));
    }
    match stage.unlink(STAGE_MARKER) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(source) => {
            return Err(OutputError::Io {
                path: path.join(STAGE_MARKER),
                source,
            })
        }
    }
    held.rmdir(name).map_err(io_at(&path))
}

/// Completes the publish recorded in `manifest` (idempotent: run again after an interruption)
/// and returns the manifest then in force. Called only once the folder's contents held against
/// `manifest` ([`check_contents`]): every target is absent or holds what `manifest` records.
fn roll_forward(held: &HeldDir, dir: &Path, manifest: &Manifest) -> Result<Manifest, OutputError> {
    let Some(pending) = &manifest.publish else {
        return Ok(manifest.clone());
    };
    let stage_path = dir.join(&pending.stage);
    let stage = match held.kind(&pending.stage).map_err(io_at(&stage_path))? {
        Some(t) if t.is_dir() => Some(held.open_dir(&pending.stage).map_err(io_at(&stage_path))?),
        Some(_) => {
            return Err(refused(
                dir,
                "its manifest's staging folder is not a folder",
            ))
        }
        None => None,
    };
    for (name, record) in &pending.incoming {
        let staged = match &stage {
            Some(s) => s.kind(name).map_err(io_at(&stage_path))?.is_some(),
            None => false,
        };
        if let (true, Some(s)) = (staged, &stage) {
            if record_of(s, name).map_err(io_at(&stage_path.join(name)))? != *record {
                return Err(refused(
                    dir,
                    format!(
                        "the staged {} is not what its manifest records: move {} away",
                        clip(name),
                        clip(&pending.stage)
                    ),
                ));
            }
            s.rename(name, held, name).map_err(io_at(&dir.join(name)))?;
        } else if record_of(held, name).ok().as_ref() != Some(record) {
            return Err(refused(
                dir,
                format!(
                    "{} is neither staged nor moved in: its manifest's publish cannot be completed; give another folder",
                    clip(name)
                ),
            ));
        }
    }
    let (done, obsolete) = manifest.completed();
    for name in &obsolete {
        match held.kind(name).map_err(io_at(&dir.join(name)))? {
            Some(t) if t.is_file() => held.unlink(name).map_err(io_at(&dir.join(name)))?,
            _ => {}
        }
    }
    done.write(held, dir)?;
    if stage.is_some() {
        remove_stage(held, dir, &pending.stage)?;
    }
    held.sync();
    Ok(done)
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

/// The refusal of a folder another run is writing into.
fn busy(requested: &Path) -> OutputError {
    refused(
        requested,
        "another airlube run is writing into this folder: wait for it to finish, or give another folder",
    )
}

/// The refusal of a lock file that cannot be opened: a link or a FIFO (refused, never followed
/// or waited on), or a folder that cannot be written.
fn lock_error(requested: &Path, e: io::Error) -> OutputError {
    let link = e.raw_os_error() == Some(rustix::io::Errno::LOOP.raw_os_error());
    if e.kind() == io::ErrorKind::InvalidInput || link {
        refused(
            requested,
            format!("its lock {LOCK} {e}: move it away or give another folder"),
        )
    } else {
        OutputError::NotWritable {
            path: requested.to_path_buf(),
            source: e,
        }
    }
}

/// Finishes what runs killed earlier left in the held folder (called with the lock held, after
/// its contents held against `manifest`): the recorded publish, abandoned staging folders and
/// temporary manifest files. Returns the manifest in force.
fn recover(held: &HeldDir, dir: &Path, manifest: &Manifest) -> Result<Manifest, OutputError> {
    let done = roll_forward(held, dir, manifest)?;
    for name in held.names(MAX_ENTRIES).map_err(io_at(dir))? {
        let Some(kind) = held.kind(&name).map_err(io_at(dir))? else {
            continue;
        };
        if name.starts_with(STAGE_PREFIX) && stage_state(held, &name, kind) == Ok(true) {
            remove_stage(held, dir, &name)?;
        } else if is_bookkeeping_temp(&name) && kind.is_file() {
            held.unlink(&name).map_err(io_at(&dir.join(&name)))?;
        }
    }
    Ok(done)
}

impl OutDir {
    /// Claims the output folder `requested` for `command` before any work (module docs):
    /// resolves and checks it, refuses the current directory, its ancestors and ancestors of
    /// `inputs`, holds it by its handle, checks that everything in it is airlube's, takes the
    /// lock and completes interrupted publishes. `create_parent` allows creating a missing parent
    /// (used only for the default `reports/NAME`).
    pub fn claim(
        requested: &Path,
        inputs: &[&Path],
        command: &str,
        create_parent: bool,
    ) -> Result<OutDir, OutputError> {
        Self::claim_for(requested, inputs, command, create_parent, Reuse::Any)
    }

    /// [`OutDir::claim`] of a folder that must be new, empty or hold only `command`'s own earlier
    /// output: a folder another command wrote (a sweep's shard, a report) or holding other
    /// airlube output folders is refused (`merge`).
    pub fn claim_own(
        requested: &Path,
        inputs: &[&Path],
        command: &str,
    ) -> Result<OutDir, OutputError> {
        Self::claim_for(requested, inputs, command, false, Reuse::SameCommand)
    }

    fn claim_for(
        requested: &Path,
        inputs: &[&Path],
        command: &str,
        create_parent: bool,
        reuse: Reuse,
    ) -> Result<OutDir, OutputError> {
        // Refuse ancestors before creating anything.
        if fs::symlink_metadata(requested).is_ok() {
            if let Ok(c) = requested.canonicalize() {
                refuse_ancestors(&c, requested, inputs)?;
            }
        }
        let (dir, _) = resolve(requested, create_parent)?;
        refuse_ancestors(&dir, requested, inputs)?;
        let held = HeldDir::open(&dir).map_err(|e| {
            refused(
                requested,
                format!("cannot be opened as a folder ({e}): was it replaced meanwhile?"),
            )
        })?;
        // Everything is checked before the lock file is created: nothing is written into a
        // folder that is then refused.
        let check = |held: &HeldDir| -> Result<Manifest, OutputError> {
            let manifest = Manifest::read(held, requested, command)?;
            check_contents(held, requested, &manifest, reuse)?;
            refuse_other_command(requested, &manifest, command, reuse)?;
            Ok(manifest)
        };
        let lock = match check(&held) {
            Ok(_) => held
                .open_or_create_regular(LOCK)
                .map_err(|e| lock_error(requested, e))?,
            // A folder another run is publishing into may look foreign for a moment: if it has
            // a lock already, wait for it and look again before refusing.
            Err(refusal) => match held.kind(LOCK) {
                Ok(Some(t)) if t.is_file() => held.open_regular(LOCK).map_err(|_| refusal)?,
                _ => return Err(refusal),
            },
        };
        match lock_with_grace(&lock) {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => return Err(busy(requested)),
            Err(TryLockError::Error(source)) => {
                return Err(OutputError::Io {
                    path: dir.join(LOCK),
                    source,
                })
            }
        }
        // Again under the lock: a run that held it may have changed the folder meanwhile.
        let manifest = check(&held)?;
        let previous = recover(&held, requested, &manifest)?;
        let writers = held.path_for_writers(&dir);
        Ok(OutDir {
            dir,
            held,
            writers,
            _lock: lock,
            previous,
            command: command.into(),
        })
    }

    /// The claimed folder (canonical path when claimed).
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Builds the run's files with `build` in a fresh staging folder and publishes them into the
    /// claimed folder (module docs). `build` must write only regular files into the folder it is
    /// given (a path reaching the held folder's staging folder). On a failed build nothing
    /// outside the staging folder changes; a folder whose contents no longer hold (a file put
    /// in during the run) is refused before anything moves.
    pub fn publish(
        &mut self,
        mode: Publish,
        build: impl FnOnce(&Path) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        check_contents(&self.held, &self.dir, &self.previous, Reuse::Any)?;
        let stage_name = format!(
            "{STAGE_PREFIX}{}-{}-{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos()),
            SEQUENCE.fetch_add(1, Ordering::Relaxed)
        );
        let stage_path = self.dir.join(&stage_name);
        self.held.mkdir(&stage_name).map_err(io_at(&stage_path))?;
        let staged = self.build_in_stage(&stage_name, build);
        let staged = staged.and_then(|s| {
            check_contents(&self.held, &self.dir, &self.previous, Reuse::Any)?;
            Ok(s)
        });
        let staged = match staged {
            Ok(s) => s,
            Err(e) => {
                let _ = remove_stage(&self.held, &self.dir, &stage_name);
                return Err(e);
            }
        };
        let pending = Manifest {
            publish: Some(Pending {
                stage: stage_name.clone(),
                command: self.command.clone(),
                incoming: staged,
                replace: mode == Publish::Replace,
            }),
            ..self.previous.clone()
        };
        if let Err(e) = pending.write(&self.held, &self.dir) {
            let _ = remove_stage(&self.held, &self.dir, &stage_name);
            return Err(e);
        }
        self.previous = roll_forward(&self.held, &self.dir, &pending)?;
        Ok(())
    }

    /// Marks the new staging folder `name`, runs `build` in it and returns the regular files it
    /// left there (other than the marker) with their records, checking that the staging folder
    /// is still the one created.
    fn build_in_stage(
        &self,
        name: &str,
        build: impl FnOnce(&Path) -> Result<(), OutputError>,
    ) -> Result<BTreeMap<String, FileRecord>, OutputError> {
        let path = self.dir.join(name);
        let stage = self.held.open_dir(name).map_err(io_at(&path))?;
        stage
            .create_new(STAGE_MARKER, b"airlube staging folder\n")
            .map_err(io_at(&path.join(STAGE_MARKER)))?;
        build(&self.writers.join(name)).map_err(|e| e.rebased(&self.writers, &self.dir))?;
        let same = match (stage.identity(), self.held.identity_of(name)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        if !same {
            return Err(refused(
                &self.dir,
                "its staging folder was replaced during the run",
            ));
        }
        let mut files = BTreeMap::new();
        for entry in stage.names(MAX_ENTRIES).map_err(io_at(&path))? {
            if entry == STAGE_MARKER {
                continue;
            }
            let regular = matches!(stage.kind(&entry), Ok(Some(t)) if t.is_file());
            if !regular || !is_plain_name(&entry) || is_reserved(&entry) {
                return Err(OutputError::InvalidData {
                    path: path.join(&entry),
                    message: "a report may hold only regular files with plain names".into(),
                });
            }
            let record = record_of(&stage, &entry).map_err(io_at(&path.join(&entry)))?;
            files.insert(entry, record);
        }
        Ok(files)
    }
}

/// Refuses, for [`Reuse::SameCommand`], a folder whose manifest another command wrote.
fn refuse_other_command(
    requested: &Path,
    manifest: &Manifest,
    command: &str,
    reuse: Reuse,
) -> Result<(), OutputError> {
    let other = std::iter::once(&manifest.command)
        .chain(manifest.publish.as_ref().map(|p| &p.command))
        .find(|c| *c != command);
    match (reuse, other) {
        (Reuse::SameCommand, Some(c)) => Err(refused(
            requested,
            format!(
                "holds the output of `airlube {}`, not of an earlier `airlube {command}`: give an empty or new folder",
                clip(c)
            ),
        )),
        _ => Ok(()),
    }
}

/// What an output path will be once resolved: the canonical path of its longest existing
/// ancestor joined with the rest (for comparing outputs that may not exist yet).
pub fn resolved_path(path: &Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .unwrap_or_else(|_| PathBuf::from("."))
            .join(path)
    };
    let mut rest = Vec::new();
    let mut base = absolute.as_path();
    loop {
        if let Ok(c) = base.canonicalize() {
            return rest.iter().rev().fold(c, |p: PathBuf, n| p.join(n));
        }
        match (base.parent(), base.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                base = parent;
            }
            _ => return absolute,
        }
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
        let held = HeldDir::open(&dir).unwrap();
        let r = record_of(&held, "abc").unwrap();
        let by_path = sha256_of_file(&f).unwrap();
        fs::remove_dir_all(&dir).unwrap();
        assert_eq!(r.bytes, 3);
        assert_eq!(
            r.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(by_path, (r.bytes, r.sha256));
    }
}
