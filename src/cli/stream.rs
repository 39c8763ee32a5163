//! Output that is written while it is computed (`simulate`'s CSV, `sweep`): to standard
//! output through a buffer, where a reader that goes away (`| head`) ends the output
//! quietly, or to an `--out` file through [`crate::io::AtomicWriter`], which replaces the
//! file only when everything was written (an error or an interrupt leaves the old file as
//! it was). Any other write failure (a full disk, `/dev/full`) is an error with the
//! operating system's message.

use super::CliError;
use crate::io::{AtomicWriter, WriteError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An open streamed output.
pub struct Output<'a> {
    w: &'a mut dyn Write,
    path: PathBuf,
    pipe: bool,
    closed: bool,
}

impl<'a> Output<'a> {
    /// An output over any writer (tests, in-process callers); `path` names it in errors;
    /// `pipe`: a broken pipe ends the output quietly instead of failing.
    pub fn new(w: &'a mut dyn Write, path: impl Into<PathBuf>, pipe: bool) -> Output<'a> {
        Output {
            w,
            path: path.into(),
            pipe,
            closed: false,
        }
    }

    /// Write `bytes`: `Ok(true)` when written, `Ok(false)` when the reader closed the pipe
    /// (nothing more should be written), or the write error.
    pub fn put(&mut self, bytes: &[u8]) -> Result<bool, WriteError> {
        if self.closed {
            return Ok(false);
        }
        match self.w.write_all(bytes) {
            Ok(()) => Ok(true),
            Err(e) => self.failed(e),
        }
    }

    /// Flush what is buffered (same results as [`Output::put`]).
    pub fn flush(&mut self) -> Result<bool, WriteError> {
        if self.closed {
            return Ok(false);
        }
        match self.w.flush() {
            Ok(()) => Ok(true),
            Err(e) => self.failed(e),
        }
    }

    /// Whether the reader went away.
    pub fn closed(&self) -> bool {
        self.closed
    }

    fn failed(&mut self, e: std::io::Error) -> Result<bool, WriteError> {
        if self.pipe && e.kind() == std::io::ErrorKind::BrokenPipe {
            self.closed = true;
            return Ok(false);
        }
        Err(WriteError {
            path: self.path.clone(),
            source: Arc::new(e),
        })
    }
}

/// Run `body` over the command's output: `--out PATH` (atomic: committed only when `body`
/// and the final flush succeed) or standard output (64 KiB buffer).
pub fn with_output(
    out: Option<&Path>,
    body: impl FnOnce(&mut Output<'_>) -> Result<(), CliError>,
) -> Result<(), CliError> {
    match out {
        Some(path) => {
            let mut file = AtomicWriter::create(path)?;
            {
                let mut o = Output::new(&mut file, path, false);
                body(&mut o)?;
                o.flush()?;
            }
            file.commit()?;
        }
        None => {
            let stdout = std::io::stdout();
            let mut buf = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
            let mut o = Output::new(&mut buf, "<stdout>", true);
            body(&mut o)?;
            o.flush()?;
        }
    }
    Ok(())
}
