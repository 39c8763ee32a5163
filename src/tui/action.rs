//! Every user action as one enum, and the one keymap from keys to actions (gitui/lazygit
//! conventions). The help overlay and the status bar are generated from [`KEYS`].

use super::app::{App, Mode};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// What the user asked for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    /// Quit (asks first when there are unsaved changes).
    Quit,
    /// Quit without asking.
    ForceQuit,
    /// Toggle the help overlay.
    Help,
    /// Focus the next pane.
    NextPane,
    /// Focus the previous pane.
    PrevPane,
    /// Focus pane n (0-based).
    FocusPane(usize),
    /// Move the selection up.
    Up,
    /// Move the selection down.
    Down,
    /// Page up.
    PageUp,
    /// Page down.
    PageDown,
    /// Start editing the selected parameter, or confirm an edit.
    Enter,
    /// Cancel an edit, close help, or dismiss a question.
    Cancel,
    /// Type a character into the edit buffer.
    Char(char),
    /// Delete the character before the cursor.
    Backspace,
    /// Undo the last edit.
    Undo,
    /// Redo.
    Redo,
    /// Toggle the pole table between open and closed loop.
    ToggleLoop,
    /// Save the scenario to its file.
    Save,
}

/// (keys, what they do) as shown in the help overlay, in order.
pub const KEYS: &[(&str, &str)] = &[
    ("q / Ctrl-C", "quit (asks when there are unsaved changes)"),
    ("?", "this help"),
    ("Tab / Shift-Tab", "next / previous pane"),
    ("1 2", "go to pane: 1 Parameters, 2 Poles"),
    ("Up Down / k j", "move the selection"),
    ("PgUp PgDn", "move by a page"),
    ("Enter", "edit the selected value / apply the edit"),
    ("Esc", "cancel the edit, close help"),
    ("o", "poles: toggle open / closed loop"),
    ("u / Ctrl-r", "undo / redo an edit"),
    ("w", "save the scenario to its file"),
];

/// The action of a key press in the app's current mode, if any.
pub fn map_key(app: &App, key: KeyEvent) -> Option<Action> {
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    if ctrl && key.code == KeyCode::Char('c') {
        return Some(Action::ForceQuit);
    }
    match &app.mode {
        Mode::Editing { .. } => match key.code {
            KeyCode::Enter => Some(Action::Enter),
            KeyCode::Esc => Some(Action::Cancel),
            KeyCode::Backspace => Some(Action::Backspace),
            KeyCode::Char(c) => Some(Action::Char(c)),
            _ => None,
        },
        Mode::Help => match key.code {
            KeyCode::Esc | KeyCode::Char('?') | KeyCode::Char('q') | KeyCode::Enter => {
                Some(Action::Help)
            }
            _ => None,
        },
        Mode::ConfirmQuit => match key.code {
            KeyCode::Char('y') | KeyCode::Char('q') => Some(Action::ForceQuit),
            _ => Some(Action::Cancel),
        },
        Mode::Normal => match key.code {
            KeyCode::Char('q') => Some(Action::Quit),
            KeyCode::Char('?') => Some(Action::Help),
            KeyCode::Tab => Some(Action::NextPane),
            KeyCode::BackTab => Some(Action::PrevPane),
            KeyCode::Char(c @ '1'..='2') => Some(Action::FocusPane(c as usize - '1' as usize)),
            KeyCode::Up | KeyCode::Char('k') => Some(Action::Up),
            KeyCode::Down | KeyCode::Char('j') => Some(Action::Down),
            KeyCode::PageUp => Some(Action::PageUp),
            KeyCode::PageDown => Some(Action::PageDown),
            KeyCode::Enter => Some(Action::Enter),
            KeyCode::Esc => Some(Action::Cancel),
            KeyCode::Char('o') => Some(Action::ToggleLoop),
            KeyCode::Char('u') => Some(Action::Undo),
            KeyCode::Char('r') if ctrl => Some(Action::Redo),
            KeyCode::Char('w') => Some(Action::Save),
            _ => None,
        },
    }
}
