//! Reading an input file: bounded in size, regular files only, UTF-8.

use std::path::Path;

use super::{line_of, InputError};

/// Largest study file read \[bytes\] (16 MiB): the shipped study is 14 kB; the cap only stops a
/// device, a growing file or a mistaken argument from exhausting memory.
pub const MAX_STUDY_BYTES: u64 = 16 * 1024 * 1024;

/// Largest voyage-profile file read \[bytes\] (4 MiB): 10,000 bins (the profile limit) of three
/// numbers each, written as `12.3456789, ` (at most ~20 bytes per number) take about 0.6 MB;
/// the rest leaves room for comments.
pub const MAX_PROFILE_BYTES: u64 = 4 * 1024 * 1024;

/// `n` bytes for messages: `16 MiB`, `512 kiB` or `100 bytes`.
fn format_bytes(n: u64) -> String {
    const KIB: u64 = 1024;
    const MIB: u64 = 1024 * 1024;
    if n >= MIB && n.is_multiple_of(MIB) {
        format!("{} MiB", n / MIB)
    } else if n >= KIB && n.is_multiple_of(KIB) {
        format!("{} kiB", n / KIB)
    } else {
        format!("{n} bytes")
    }
}

/// What a file that is not a regular file is, for messages.
fn file_kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
    }
    if t.is_dir() {
        "a directory"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Opens `file` for reading without blocking on a FIFO that replaced it after the first check.
fn open_for_reading(file: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(any(target_os = "linux", target_os = "android"))]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting; it
        // has no effect on the reads of a regular file.
        options.custom_flags(0o4000);
    }
    options.open(file)
}

/// Reads `file` as UTF-8 text of at most `max_bytes` bytes ([`MAX_STUDY_BYTES`],
/// [`MAX_PROFILE_BYTES`]); `what` names it in messages (`study file`).
///
/// The path is checked with `stat` (following symbolic links) before it is opened: a directory,
/// FIFO, socket or device is refused without being opened (opening a FIFO for reading would wait
/// for a writer forever, and a device such as `/dev/zero` never ends). The opened file is checked
/// again (`fstat`: still a regular file, not over the cap), and at most `max_bytes + 1` bytes are
/// read, so that a file that grows while it is read cannot exhaust memory either. A missing,
/// unreadable, non-regular, oversized or non-UTF-8 file is an [`InputError`] naming the file and
/// what is allowed.
pub fn read_text(file: &Path, what: &str, max_bytes: u64) -> Result<String, InputError> {
    use std::io::Read;
    let limit = format_bytes(max_bytes);
    let unreadable = |e: std::io::Error| {
        InputError::file_level(
            file,
            None,
            format!("a readable {what} (cannot read it: {e})"),
        )
    };
    let not_regular = |t: &std::fs::FileType| {
        InputError::file_level(
            file,
            None,
            format!(
                "a regular {what} of at most {limit} (this is {})",
                file_kind(t)
            ),
        )
    };
    let too_large = |len: String| {
        InputError::file_level(
            file,
            None,
            format!("a regular {what} of at most {limit} (this one has {len})"),
        )
    };
    let meta = std::fs::metadata(file).map_err(unreadable)?;
    if !meta.is_file() {
        return Err(not_regular(&meta.file_type()));
    }
    if meta.len() > max_bytes {
        return Err(too_large(format!("{} bytes", meta.len())));
    }
    let handle = open_for_reading(file).map_err(unreadable)?;
    let meta = handle.metadata().map_err(unreadable)?;
    if !meta.is_file() {
        return Err(not_regular(&meta.file_type()));
    }
    if meta.len() > max_bytes {
        return Err(too_large(format!("{} bytes", meta.len())));
    }
    // The capacity is bounded by the cap, whatever the metadata says.
    let capacity = usize::try_from(meta.len().min(max_bytes)).unwrap_or(0);
    let mut bytes = Vec::with_capacity(capacity.saturating_add(1));
    handle
        .take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(format!("more than {limit}: it grew while read")));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let valid = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let byte = bytes.get(at).copied().unwrap_or_default();
        InputError::file_level(
            file,
            Some(line_of(valid, at)),
            format!("UTF-8 text (invalid byte 0x{byte:02X} at byte offset {at})"),
        )
    })
}
