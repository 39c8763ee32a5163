//! Writing files so that they are never half-written: a temporary file beside the target,
//! then a rename. Used by the CLI's `--out`, the workbench's `save` and `export`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use thiserror::Error;

/// A file that could not be written.
#[derive(Debug, Error, Clone)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    /// The target path.
    pub path: PathBuf,
    /// The operating system's reason.
    #[source]
    pub source: Arc<std::io::Error>,
}

impl PartialEq for WriteError {
    fn eq(&self, other: &WriteError) -> bool {
        self.path == other.path && self.source.kind() == other.source.kind()
    }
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
/// target stays as it was.
#[derive(Debug)]
pub struct AtomicWriter {
    target: PathBuf,
    tmp: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicWriter {
    /// Start writing `path` (the temporary file is created now).
    pub fn create(path: &Path) -> Result<AtomicWriter, WriteError> {
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
        let file = std::fs::File::create(&tmp).map_err(|e| WriteError {
            path: path.to_path_buf(),
            source: Arc::new(e),
        })?;
        Ok(AtomicWriter {
            target: path.to_path_buf(),
            tmp,
            file: Some(std::io::BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The target path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// An io error while writing, as a [`WriteError`] naming the target.
    pub fn error(&self, e: std::io::Error) -> WriteError {
        WriteError {
            path: self.target.clone(),
            source: Arc::new(e),
        }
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
        Err(e) => Err(WriteError {
            path: PathBuf::from("<stdout>"),
            source: Arc::new(e),
        }),
    }
}
