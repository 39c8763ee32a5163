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
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let write = || -> std::io::Result<()> {
        use std::io::Write;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        WriteError {
            path: path.to_path_buf(),
            source: Arc::new(e),
        }
    })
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
