//! Headless scripts: `flexarm script SCENARIO FILE --size WxH --snapshots DIR` runs the
//! workbench's commands one per line, writes each `snapshot NAME` as a plain-text screen
//! (DIR/NAME.txt) and stops at the first failing command, naming its line. Besides the
//! `:` commands, `key K…` sends keys (Tab, Enter, Esc, Up, Down, Backspace, or single
//! characters; `key "text"` types text). `#` starts a comment.

use super::action::map_key;
use super::app::App;
use super::error::TuiError;
use super::update::update;
use super::view::render;
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::path::{Path, PathBuf};

/// The screen of an app at a size, as plain text (one line per row, trailing blanks cut).
pub fn screen_text(app: &App, width: u16, height: u16) -> String {
    // TestBackend's error type is Infallible: neither call can fail.
    let Ok(mut t) = Terminal::new(TestBackend::new(width.max(1), height.max(1)));
    let Ok(_) = t.draw(|f| render(app, f));
    let buf = t.backend().buffer();
    let mut out: String = buf
        .content()
        .chunks(buf.area.width as usize)
        .map(|row| {
            row.iter()
                .map(|c| c.symbol())
                .collect::<String>()
                .trim_end()
                .to_string()
        })
        .collect::<Vec<_>>()
        .join("\n");
    out.push('\n');
    out
}

/// A failed script line.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}: {command}: {problem}")]
pub struct ScriptError {
    /// Script path.
    pub file: String,
    /// 1-based line number.
    pub line: usize,
    /// The command text.
    pub command: String,
    /// Why it failed (boxed: a script error is rare, its `Result` common).
    pub problem: Box<ScriptProblem>,
}

/// Why a script line failed.
#[derive(Debug, thiserror::Error)]
pub enum ScriptProblem {
    /// The command failed.
    #[error(transparent)]
    Command(#[from] TuiError),
    /// `key "text` without the closing quote.
    #[error("unclosed quote")]
    UnclosedQuote,
    /// A key name `key` does not know.
    #[error("unknown key '{word}'")]
    UnknownKey {
        /// The word.
        word: String,
    },
    /// The snapshot directory cannot be made.
    #[error("cannot create {}: {source}", dir.display())]
    CreateDir {
        /// The directory.
        dir: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A snapshot cannot be written.
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
}

/// Parse `WxH`.
pub fn parse_size(s: &str) -> Result<(u16, u16), TuiError> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| TuiError::NotASize {
        text: s.to_string(),
    })?;
    let dim = |what: &'static str, word: &str| {
        word.trim()
            .parse::<u16>()
            .map_err(|_| TuiError::NotADimension {
                what,
                word: word.to_string(),
            })
    };
    let (w, h) = (dim("width", w)?, dim("height", h)?);
    if w == 0 || h == 0 {
        return Err(TuiError::ZeroSize);
    }
    Ok((w, h))
}

fn key_of(word: &str) -> Option<KeyEvent> {
    let code = match word {
        "Tab" => KeyCode::Tab,
        "BackTab" | "Shift-Tab" => KeyCode::BackTab,
        "Enter" => KeyCode::Enter,
        "Esc" => KeyCode::Esc,
        "Up" => KeyCode::Up,
        "Down" => KeyCode::Down,
        "PgUp" => KeyCode::PageUp,
        "PgDn" => KeyCode::PageDown,
        "Backspace" => KeyCode::Backspace,
        "Space" => KeyCode::Char(' '),
        w if w.starts_with("Ctrl-") && w.chars().count() == 6 => {
            let c = w.chars().last()?;
            return Some(KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL));
        }
        w if w.chars().count() == 1 => KeyCode::Char(w.chars().next()?),
        _ => return None,
    };
    Some(KeyEvent::new(code, KeyModifiers::NONE))
}

/// Run a script against `app`; snapshots go to `snapshots` (or are discarded without one).
/// Returns the number of commands run.
pub fn run_script(
    app: &mut App,
    script: &str,
    origin: &str,
    size: (u16, u16),
    snapshots: Option<&Path>,
) -> Result<usize, ScriptError> {
    let mut count = 0;
    for (i, raw) in script.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fail = |problem: ScriptProblem| ScriptError {
            file: origin.to_string(),
            line: i + 1,
            command: line.to_string(),
            problem: Box::new(problem),
        };
        count += 1;
        let snapshot = if let Some(keys) = line.strip_prefix("key ") {
            let keys = keys.trim();
            let events: Vec<KeyEvent> = if let Some(text) = keys.strip_prefix('"') {
                let text = text
                    .strip_suffix('"')
                    .ok_or_else(|| fail(ScriptProblem::UnclosedQuote))?;
                text.chars()
                    .map(|c| KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE))
                    .collect()
            } else {
                keys.split_whitespace()
                    .map(|w| {
                        key_of(w).ok_or_else(|| {
                            fail(ScriptProblem::UnknownKey {
                                word: w.to_string(),
                            })
                        })
                    })
                    .collect::<Result<_, _>>()?
            };
            let mut snap = None;
            for ev in events {
                if let Some(a) = map_key(app, ev) {
                    let e = update(app, a);
                    snap = effect(app, e).or(snap);
                }
            }
            snap
        } else {
            let before = app.log.len();
            let e = update(app, super::action::Action::Run(line.to_string()));
            let snap = effect(app, e);
            if let Some(entry) = app.log.iter().skip(before).find(|e| e.result.is_err())
                && let Err(e) = &entry.result
            {
                return Err(fail(e.clone().into()));
            }
            snap
        };
        if let Some(name) = snapshot
            && let Some(dir) = snapshots
        {
            let path: PathBuf = dir.join(format!("{name}.txt"));
            std::fs::create_dir_all(dir).map_err(|source| {
                fail(ScriptProblem::CreateDir {
                    dir: dir.to_path_buf(),
                    source,
                })
            })?;
            crate::io::write_atomic(&path, &screen_text(app, size.0, size.1))
                .map_err(|e| fail(e.into()))?;
        }
        if app.quit {
            break;
        }
    }
    Ok(count)
}

/// Carry out an effect headless: jobs run to completion here (deterministic snapshots).
fn effect(app: &mut App, e: super::update::Effect) -> Option<String> {
    use super::update::Effect;
    match e {
        Effect::None | Effect::Cancel => None,
        Effect::Snapshot(name) => Some(name),
        Effect::Start(job) => {
            let cancel = std::sync::atomic::AtomicBool::new(false);
            let result = super::worker::run_job(&job, &mut |_| {}, &cancel);
            let e = update(app, super::action::Action::JobDone(result));
            effect(app, e)
        }
    }
}
