//! Headless scripts: `flexarm script SCENARIO FILE --size WxH --snapshots DIR` runs the
//! workbench's commands one per line, writes each `snapshot NAME` as a plain-text screen
//! (DIR/NAME.txt) and stops at the first failing command, naming its line. Besides the
//! `:` commands, `key K…` sends keys (Tab, Enter, Esc, Up, Down, Backspace, or single
//! characters; `key "text"` types text). `#` starts a comment.

use super::action::map_key;
use super::app::App;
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
#[error("{file}:{line}: {command}: {message}")]
pub struct ScriptError {
    /// Script path.
    pub file: String,
    /// 1-based line number.
    pub line: usize,
    /// The command text.
    pub command: String,
    /// Why it failed.
    pub message: String,
}

/// Parse `WxH`.
pub fn parse_size(s: &str) -> Result<(u16, u16), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size '{s}' is not WxH"))?;
    let w: u16 = w
        .trim()
        .parse()
        .map_err(|_| format!("width '{w}' is not a number"))?;
    let h: u16 = h
        .trim()
        .parse()
        .map_err(|_| format!("height '{h}' is not a number"))?;
    if w == 0 || h == 0 {
        return Err("size must be at least 1x1".into());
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
        let fail = |message: String| ScriptError {
            file: origin.to_string(),
            line: i + 1,
            command: line.to_string(),
            message,
        };
        count += 1;
        let snapshot = if let Some(keys) = line.strip_prefix("key ") {
            let keys = keys.trim();
            let events: Vec<KeyEvent> = if let Some(text) = keys.strip_prefix('"') {
                let text = text
                    .strip_suffix('"')
                    .ok_or_else(|| fail("unclosed quote".into()))?;
                text.chars()
                    .map(|c| KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE))
                    .collect()
            } else {
                keys.split_whitespace()
                    .map(|w| key_of(w).ok_or_else(|| fail(format!("unknown key '{w}'"))))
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
                return Err(fail(e.clone()));
            }
            snap
        };
        if let Some(name) = snapshot
            && let Some(dir) = snapshots
        {
            let path: PathBuf = dir.join(format!("{name}.txt"));
            std::fs::create_dir_all(dir)
                .map_err(|e| fail(format!("cannot create {}: {e}", dir.display())))?;
            crate::io::write_atomic(&path, &screen_text(app, size.0, size.1))
                .map_err(|e| fail(e.to_string()))?;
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
