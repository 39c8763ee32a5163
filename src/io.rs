//! Writing files so that they are never half-written: a temporary file beside the target,
//! then a rename. Used by the CLI's `--out`, the workbench's `save` and `export`.
//!
//! The target is resolved first ([`resolve_target`]): a symbolic link is followed to the
//! file it names, which is replaced (the link stays a link); a directory, a device, a FIFO
//! or a socket is refused with a [`Refusal`], since renaming over one would destroy it or
//! writing into one would not be atomic.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// A file that could not be written.
#[derive(Debug, Error, Clone)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    /// The target path (as given).
    pub path: PathBuf,
    /// The operating system's reason, or a [`Refusal`] wrapped in an `io::Error`.
    #[source]
    pub source: Arc<std::io::Error>,
}

impl PartialEq for WriteError {
    fn eq(&self, other: &WriteError) -> bool {
        self.path == other.path && self.source.kind() == other.source.kind()
    }
}

impl WriteError {
    /// Why the path was refused before anything was written (not a regular file), if so.
    /// `None` for a failure the operating system reported.
    pub fn refusal(&self) -> Option<Refusal> {
        self.source
            .get_ref()
            .and_then(|e| e.downcast_ref::<Refusal>())
            .copied()
    }

    fn os(path: &Path, e: std::io::Error) -> WriteError {
        WriteError {
            path: path.to_path_buf(),
            source: Arc::new(e),
        }
    }

    fn refused(path: &Path, r: Refusal) -> WriteError {
        let kind = match r {
            Refusal::Directory => std::io::ErrorKind::IsADirectory,
            _ => std::io::ErrorKind::InvalidInput,
        };
        WriteError::os(path, std::io::Error::new(kind, r))
    }
}

/// Why a path is not written at all: only regular files (new or existing, possibly behind
/// symbolic links) are replaced atomically.
#[derive(Debug, Error, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// The path names a directory.
    #[error("is a directory; give a file name")]
    Directory,
    /// A character device such as `/dev/null` or a terminal.
    #[error("is a character device; only a regular file can be written (redirect stdout instead)")]
    CharDevice,
    /// A block device.
    #[error("is a block device; only a regular file can be written")]
    BlockDevice,
    /// A named pipe.
    #[error("is a FIFO (named pipe); only a regular file can be written (redirect stdout instead)")]
    Fifo,
    /// A Unix socket.
    #[error("is a socket; only a regular file can be written")]
    Socket,
    /// Some other kind of file.
    #[error("is not a regular file")]
    Special,
    /// More than 40 symbolic links in a row (or a cycle).
    #[error("too many levels of symbolic links")]
    SymlinkLoop,
}

/// The file a write to `path` replaces: `path` itself, or the file its chain of symbolic
/// links ends at (which need not exist yet). Refuses directories, devices, FIFOs and sockets.
pub fn resolve_target(path: &Path) -> Result<PathBuf, WriteError> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let meta = match std::fs::symlink_metadata(&p) {
            Ok(m) => m,
            // A new file (or a dangling link's target): the directory decides at create.
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(WriteError::os(path, e)),
        };
        let ft = meta.file_type();
        if ft.is_symlink() {
            let link = std::fs::read_link(&p).map_err(|e| WriteError::os(path, e))?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
            continue;
        }
        if ft.is_file() {
            return Ok(p);
        }
        return Err(WriteError::refused(path, kind_of(&ft)));
    }
    Err(WriteError::refused(path, Refusal::SymlinkLoop))
}

#[cfg(unix)]
fn kind_of(ft: &std::fs::FileType) -> Refusal {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_dir() {
        Refusal::Directory
    } else if ft.is_char_device() {
        Refusal::CharDevice
    } else if ft.is_block_device() {
        Refusal::BlockDevice
    } else if ft.is_fifo() {
        Refusal::Fifo
    } else if ft.is_socket() {
        Refusal::Socket
    } else {
        Refusal::Special
    }
}

#[cfg(not(unix))]
fn kind_of(ft: &std::fs::FileType) -> Refusal {
    if ft.is_dir() {
        Refusal::Directory
    } else {
        Refusal::Special
    }
}

/// Check, before any long work, that `path` can be written: it resolves to a regular file
/// or a new one, and a temporary file can be created beside it (it is removed at once).
pub fn check_writable(path: &Path) -> Result<(), WriteError> {
    AtomicWriter::create(path).map(drop)
}

/// Write `text` to `path` atomically: a temporary file beside it, synced, then renamed.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), WriteError> {
    use std::io::Write;
    let mut w = AtomicWriter::create(path)?;
    w.write_all(text.as_bytes()).map_err(|e| w.error(e))?;
    w.commit()
}

/// A file written as a stream and replaced atomically: bytes go to a temporary file beside
/// the target; [`AtomicWriter::commit`] syncs it and renames it over the target. Dropped
/// without a commit (an error, an interrupt), the temporary file is removed and the old
/// target stays as it was. The target is [`resolve_target`]'s: a symbolic link's file is
/// replaced and the link kept; an existing file's permissions are kept.
#[derive(Debug)]
pub struct AtomicWriter {
    given: PathBuf,
    target: PathBuf,
    tmp: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
}

/// Distinguishes the temporary files of writers open at once in one process.
static NEXT_TMP: AtomicU64 = AtomicU64::new(0);

impl AtomicWriter {
    /// Start writing `path` (resolved and checked; the temporary file is created now).
    pub fn create(path: &Path) -> Result<AtomicWriter, WriteError> {
        let target = resolve_target(path)?;
        let dir = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let n = NEXT_TMP.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.tmp{}-{n}", std::process::id()));
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(|e| WriteError::os(path, e))?;
        // Keep an existing file's mode (a private 0600 file stays private).
        if let Ok(meta) = std::fs::metadata(&target) {
            let _ = file.set_permissions(meta.permissions());
        }
        Ok(AtomicWriter {
            given: path.to_path_buf(),
            target,
            tmp,
            file: Some(std::io::BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The file that is replaced (a symbolic link resolved).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary file being written.
    pub fn temp_path(&self) -> &Path {
        &self.tmp
    }

    /// An io error while writing, as a [`WriteError`] naming the path as given.
    pub fn error(&self, e: std::io::Error) -> WriteError {
        WriteError::os(&self.given, e)
    }

    /// Flush, sync and rename over the target.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let Some(buf) = self.file.take() else {
            return Ok(());
        };
        let done = buf
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|f| f.sync_all())
            .and_then(|()| std::fs::rename(&self.tmp, &self.target));
        done.map_err(|e| {
            let _ = std::fs::remove_file(&self.tmp);
            self.error(e)
        })
    }
}

impl std::io::Write for AtomicWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(std::io::Error::other("already committed")),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicWriter {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Write `text` to standard output; a closed pipe (`| head`) is not an error, any other
/// failure (a full disk: `> /dev/full`) is.
pub fn write_stdout(text: &str) -> Result<(), WriteError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(WriteError::os(Path::new("<stdout>"), e)),
    }
}
