//! A directory held by an open handle: every lookup, read, write, rename and removal is made
//! relative to the handle (`openat`, `renameat`, `unlinkat`, `fstatat` through `rustix`), never
//! by path, so a folder moved or replaced by a symbolic link after it was opened is not followed:
//! the run keeps working in the folder it checked. Every file is opened with `O_NOFOLLOW` (a
//! symbolic link is an error, never followed) and `O_NONBLOCK` (a FIFO never blocks the open),
//! and is used only if `fstat` on the open file says it is a regular file.

use std::ffi::OsStr;
use std::fs::File;
use std::io::{self, Read, Write};
use std::os::fd::{AsFd, AsRawFd, OwnedFd};
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};

use rustix::fs::{AtFlags, FileType, Mode, OFlags};
use sha2::{Digest, Sha256};

/// Size and SHA-256 (lower-case hex) of a file's content.
pub(crate) type Digested = (u64, String);

/// An open directory; see the module docs.
#[derive(Debug)]
pub(crate) struct HeldDir {
    /// The handle.
    fd: OwnedFd,
}

/// What a name of a held directory is, looked up without following a symbolic link.
pub(crate) fn kind_name(t: FileType) -> &'static str {
    match t {
        FileType::RegularFile => "a regular file",
        FileType::Directory => "a directory",
        FileType::Fifo => "a FIFO (named pipe)",
        FileType::Socket => "a socket",
        FileType::BlockDevice | FileType::CharacterDevice => "a device",
        FileType::Symlink => "a symbolic link",
        _ => "not a regular file",
    }
}

/// The error of a name that is not a regular file.
fn not_regular(t: FileType) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("is {}, not a regular file", kind_name(t)),
    )
}

/// Flags of every open: no symbolic link followed, never blocking on a FIFO, closed on `exec`.
fn base_flags() -> OFlags {
    OFlags::NOFOLLOW | OFlags::NONBLOCK | OFlags::CLOEXEC
}

/// SHA-256 and size of everything `reader` yields, read in 64 KiB blocks.
pub(crate) fn digest_of(mut reader: impl Read) -> io::Result<Digested> {
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = reader.read(&mut buf)?;
        if n == 0 {
            break;
        }
        bytes += n as u64;
        hasher.update(&buf[..n]);
    }
    Ok((bytes, hex(&hasher.finalize())))
}

/// Lower-case hex of `bytes`.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl HeldDir {
    /// Opens the directory `path` (its last component must not be a symbolic link).
    pub(crate) fn open(path: &Path) -> io::Result<HeldDir> {
        let fd = rustix::fs::open(
            path,
            OFlags::RDONLY | OFlags::DIRECTORY | base_flags(),
            Mode::empty(),
        )?;
        Ok(HeldDir { fd })
    }

    /// Opens the sub-directory `name` (not a symbolic link).
    pub(crate) fn open_dir(&self, name: &str) -> io::Result<HeldDir> {
        let fd = rustix::fs::openat(
            &self.fd,
            name,
            OFlags::RDONLY | OFlags::DIRECTORY | base_flags(),
            Mode::empty(),
        )?;
        Ok(HeldDir { fd })
    }

    /// Device and inode of the held directory.
    pub(crate) fn identity(&self) -> io::Result<(u64, u64)> {
        let st = rustix::fs::fstat(&self.fd)?;
        Ok((st.st_dev, st.st_ino))
    }

    /// Device and inode of `name`, not following a symbolic link.
    pub(crate) fn identity_of(&self, name: &str) -> io::Result<(u64, u64)> {
        let st = rustix::fs::statat(&self.fd, name, AtFlags::SYMLINK_NOFOLLOW)?;
        Ok((st.st_dev, st.st_ino))
    }

    /// A path through which other code (the figure and table writers take paths) reaches the
    /// held directory itself wherever it has moved: `/proc/self/fd/N` when the system provides
    /// it and it leads to this very directory, else `fallback` (the path the folder was opened
    /// by).
    pub(crate) fn path_for_writers(&self, fallback: &Path) -> PathBuf {
        let proc = PathBuf::from(format!("/proc/self/fd/{}", self.fd.as_raw_fd()));
        let same = match (std::fs::metadata(&proc), self.identity()) {
            (Ok(m), Ok(id)) => {
                use std::os::unix::fs::MetadataExt;
                (m.dev(), m.ino()) == id
            }
            _ => false,
        };
        if same {
            proc
        } else {
            fallback.to_path_buf()
        }
    }

    /// What `name` is (not following a symbolic link), `None` if it does not exist.
    pub(crate) fn kind(&self, name: &str) -> io::Result<Option<FileType>> {
        match rustix::fs::statat(&self.fd, name, AtFlags::SYMLINK_NOFOLLOW) {
            Ok(st) => Ok(Some(FileType::from_raw_mode(st.st_mode))),
            Err(rustix::io::Errno::NOENT) => Ok(None),
            Err(e) => Err(e.into()),
        }
    }

    /// The names in the directory (not `.` and `..`), at most `max` (an error beyond).
    pub(crate) fn names(&self, max: usize) -> io::Result<Vec<String>> {
        let mut names = Vec::new();
        for entry in rustix::fs::Dir::read_from(&self.fd)? {
            let entry = entry?;
            let bytes = entry.file_name().to_bytes();
            if bytes == b"." || bytes == b".." {
                continue;
            }
            if names.len() == max {
                return Err(io::Error::other(format!("more than {max} entries")));
            }
            names.push(OsStr::from_bytes(bytes).to_string_lossy().into_owned());
        }
        names.sort();
        Ok(names)
    }

    /// Opens the existing regular file `name` for reading.
    pub(crate) fn open_regular(&self, name: &str) -> io::Result<File> {
        let fd = rustix::fs::openat(&self.fd, name, OFlags::RDONLY | base_flags(), Mode::empty())?;
        let t = FileType::from_raw_mode(rustix::fs::fstat(&fd)?.st_mode);
        if !t.is_file() {
            return Err(not_regular(t));
        }
        Ok(File::from(fd))
    }

    /// Size and SHA-256 of the regular file `name`.
    pub(crate) fn digest(&self, name: &str) -> io::Result<Digested> {
        digest_of(self.open_regular(name)?)
    }

    /// The bytes of the regular file `name`, refused above `max` bytes.
    pub(crate) fn read(&self, name: &str, max: u64) -> io::Result<Vec<u8>> {
        let mut bytes = Vec::new();
        self.open_regular(name)?
            .take(max + 1)
            .read_to_end(&mut bytes)?;
        if bytes.len() as u64 > max {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("larger than {max} bytes"),
            ));
        }
        Ok(bytes)
    }

    /// Opens (creating it if absent) the regular file `name` for writing, never following a
    /// symbolic link nor blocking on a FIFO; anything but a regular file is refused before it is
    /// opened, and again on the open file.
    pub(crate) fn open_or_create_regular(&self, name: &str) -> io::Result<File> {
        if let Some(t) = self.kind(name)? {
            if !t.is_file() {
                return Err(not_regular(t));
            }
        }
        let fd = rustix::fs::openat(
            &self.fd,
            name,
            OFlags::RDWR | OFlags::CREATE | base_flags(),
            Mode::from_raw_mode(0o644),
        )?;
        let t = FileType::from_raw_mode(rustix::fs::fstat(&fd)?.st_mode);
        if !t.is_file() {
            return Err(not_regular(t));
        }
        Ok(File::from(fd))
    }

    /// Creates the new regular file `name` (failing if anything of that name exists) with `bytes`,
    /// flushed to disk.
    pub(crate) fn create_new(&self, name: &str, bytes: &[u8]) -> io::Result<()> {
        let fd = rustix::fs::openat(
            &self.fd,
            name,
            OFlags::WRONLY | OFlags::CREATE | OFlags::EXCL | base_flags(),
            Mode::from_raw_mode(0o644),
        )?;
        let mut f = File::from(fd);
        f.write_all(bytes)?;
        f.sync_all()
    }

    /// Writes `bytes` to `name` atomically: a new temporary file `.name.tmp-<pid>-<n>` is
    /// written and flushed, then renamed over `name`; on failure `name` is unchanged and the
    /// temporary file removed.
    pub(crate) fn write_atomic(&self, name: &str, bytes: &[u8]) -> io::Result<()> {
        let tmp = super::atomic::temp_path(Path::new(name), "")?;
        let tmp = tmp.to_string_lossy().into_owned();
        let result = self
            .create_new(&tmp, bytes)
            .and_then(|()| self.rename(&tmp, self, name));
        if result.is_err() {
            let _ = self.unlink(&tmp);
        }
        result?;
        self.sync();
        Ok(())
    }

    /// Creates the sub-directory `name`.
    pub(crate) fn mkdir(&self, name: &str) -> io::Result<()> {
        Ok(rustix::fs::mkdirat(
            &self.fd,
            name,
            Mode::from_raw_mode(0o755),
        )?)
    }

    /// Renames `name` of this directory to `to_name` of `to` (atomic; replaces a file there).
    pub(crate) fn rename(&self, name: &str, to: &HeldDir, to_name: &str) -> io::Result<()> {
        Ok(rustix::fs::renameat(&self.fd, name, &to.fd, to_name)?)
    }

    /// Removes the file (or symbolic link, never its target) `name`.
    pub(crate) fn unlink(&self, name: &str) -> io::Result<()> {
        Ok(rustix::fs::unlinkat(&self.fd, name, AtFlags::empty())?)
    }

    /// Removes the empty sub-directory `name`.
    pub(crate) fn rmdir(&self, name: &str) -> io::Result<()> {
        Ok(rustix::fs::unlinkat(&self.fd, name, AtFlags::REMOVEDIR)?)
    }

    /// Flushes the directory's entries (renames, removals) to disk where the file system
    /// supports it; the operations themselves have happened, so a failure is not an error.
    pub(crate) fn sync(&self) {
        let _ = rustix::fs::fsync(self.fd.as_fd());
    }
}
