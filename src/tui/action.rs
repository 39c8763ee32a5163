//! Every user action as one enum, and the one keymap from keys to actions (gitui/lazygit
//! conventions). The help overlay and the status bar are generated from [`KEYS`].

use super::app::{App, Mode, Pane, Reply};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// What the user asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Quit (asks first when there are unsaved changes).
    Quit,
    /// Quit without asking.
    ForceQuit,
    /// Ctrl-C: cancel the running job; with no job (or pressed again), quit as `q` does.
    Interrupt,
    /// Answer the unsaved-changes question (save, discard, cancel).
    Reply(super::app::Reply),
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
    /// Previous item across (Sensitivity: previous pole).
    Left,
    /// Next item across (Sensitivity: next pole).
    Right,
    /// Page up.
    PageUp,
    /// Page down.
    PageDown,
    /// Start editing the selected parameter, or confirm an edit or a command.
    Enter,
    /// Cancel an edit or command, close help, or dismiss a question.
    Cancel,
    /// Type a character into the edit or command buffer.
    Char(char),
    /// Delete the character before the cursor.
    Backspace,
    /// Complete the command-bar word.
    Complete,
    /// Open the `:` command bar (optionally with text).
    CommandBar(String),
    /// Run one command-bar line.
    Run(String),
    /// Undo the last edit.
    Undo,
    /// Redo.
    Redo,
    /// Toggle the pole table between open and closed loop.
    ToggleLoop,
    /// Save the scenario to its file.
    Save,
    /// Zoom the time plots by this factor (< 1 zooms in).
    Zoom(f64),
    /// A job reported progress (fraction done).
    JobProgress(f64),
    /// A job finished.
    JobDone(Result<super::worker::JobOutput, super::error::TuiError>),
    // Tables: jump to the first / last row.
    /// Select the first row (g, Home).
    First,
    /// Select the last row (G, End).
    Last,
}

/// (keys, what they do) as shown in the help overlay, in order.
pub const KEYS: &[(&str, &str)] = &[
    (
        "q / Ctrl-C",
        "quit, asks if unsaved (s/d/c); Ctrl-C first stops a job",
    ),
    ("?", "this help"),
    ("Tab / Shift-Tab", "next / previous pane"),
    (
        "1 .. 9, 0",
        "Params Poles Gains Sensitiv. Controllab. Locus Plots Arm Beam Log",
    ),
    ("Up Down / k j", "move the selection (PgUp PgDn: by a page)"),
    ("g G / Home End", "first / last row"),
    (
        "Left Right / h l",
        "pole (Sensitivity), scroll (Time plots), scrub (Arm)",
    ),
    ("+ -", "Time plots: zoom in / out"),
    ("Enter", "edit the selected value / apply the edit"),
    ("Esc", "cancel the edit, command or running job; close help"),
    (":", "command bar (Tab completes, Up/Down history)"),
    ("o", "poles: toggle open / closed loop"),
    ("x", "export the focused table (prefills :export)"),
    ("u / Ctrl-r", "undo / redo an edit"),
    ("w", "save the scenario to its file"),
];

/// The action of a key press in the app's current mode, if any.
pub fn map_key(app: &App, key: KeyEvent) -> Option<Action> {
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    if ctrl && key.code == KeyCode::Char('c') {
        return Some(match app.mode {
            Mode::Confirm { .. } => Action::Reply(Reply::Cancel),
            _ => Action::Interrupt,
        });
    }
    match &app.mode {
        Mode::Editing { .. } | Mode::Command { .. } => match key.code {
            KeyCode::Enter => Some(Action::Enter),
            KeyCode::Esc => Some(Action::Cancel),
            KeyCode::Backspace => Some(Action::Backspace),
            KeyCode::Tab => Some(Action::Complete),
            KeyCode::Up => Some(Action::Up),
            KeyCode::Down => Some(Action::Down),
            KeyCode::Char(c) => Some(Action::Char(c)),
            _ => None,
        },
        Mode::Help => match key.code {
            KeyCode::Esc | KeyCode::Char('?') | KeyCode::Char('q') | KeyCode::Enter => {
                Some(Action::Help)
            }
            _ => None,
        },
        // A modal question: only its answers do anything (a second q does not discard).
        Mode::Confirm { .. } => match key.code {
            KeyCode::Char('s') | KeyCode::Char('S') => Some(Action::Reply(Reply::Save)),
            KeyCode::Char('d') | KeyCode::Char('D') => Some(Action::Reply(Reply::Discard)),
            KeyCode::Char('c') | KeyCode::Char('C') | KeyCode::Esc => {
                Some(Action::Reply(Reply::Cancel))
            }
            _ => None,
        },
        Mode::Normal => match key.code {
            KeyCode::Char('q') => Some(Action::Quit),
            KeyCode::Char('?') => Some(Action::Help),
            KeyCode::Char(':') => Some(Action::CommandBar(String::new())),
            KeyCode::Tab => Some(Action::NextPane),
            KeyCode::BackTab => Some(Action::PrevPane),
            KeyCode::Char(c @ '1'..='9') => Some(Action::FocusPane(c as usize - '1' as usize)),
            KeyCode::Char('0') => Some(Action::FocusPane(9)),
            KeyCode::Up | KeyCode::Char('k') => Some(Action::Up),
            KeyCode::Down | KeyCode::Char('j') => Some(Action::Down),
            KeyCode::Left | KeyCode::Char('h') => Some(Action::Left),
            KeyCode::Right | KeyCode::Char('l') => Some(Action::Right),
            KeyCode::PageUp => Some(Action::PageUp),
            KeyCode::PageDown => Some(Action::PageDown),
            // Tables: first / last row.
            KeyCode::Char('g') | KeyCode::Home => Some(Action::First),
            KeyCode::Char('G') | KeyCode::End => Some(Action::Last),
            KeyCode::Enter => Some(Action::Enter),
            KeyCode::Esc => Some(Action::Cancel),
            KeyCode::Char('o') => Some(Action::ToggleLoop),
            KeyCode::Char('+') | KeyCode::Char('=') => Some(Action::Zoom(0.5)),
            KeyCode::Char('-') => Some(Action::Zoom(2.0)),
            KeyCode::Char('x') => Some(Action::CommandBar(format!(
                "export {} {}.csv",
                app.focus.table_name(),
                app.focus.table_name()
            ))),
            KeyCode::Char('u') => Some(Action::Undo),
            KeyCode::Char('r') if ctrl => Some(Action::Redo),
            KeyCode::Char('w') => Some(Action::Save),
            _ => None,
        },
    }
}

/// Hints for the status bar, for the focused pane and mode.
pub fn hints(app: &App) -> String {
    match app.mode {
        Mode::Editing { .. } => "Enter apply  Esc cancel  Backspace delete".into(),
        Mode::Command { .. } => "Enter run  Esc cancel  Tab complete  Up/Down history".into(),
        Mode::Help => "Esc / ? close help".into(),
        Mode::Confirm { .. } => "s save  d discard changes  c / Esc cancel".into(),
        Mode::Normal => {
            let pane = match app.focus {
                Pane::Parameters => "Enter edit  ",
                Pane::Poles => "o open/closed  ",
                Pane::Sensitivity => "h/l pole  ",
                Pane::RootLocus => ":sweep KEY A B N  ",
                Pane::Beam => "j/k mode shape  ",
                Pane::TimePlots => "j/k signal  h/l scroll  +/- zoom  ",
                Pane::ArmView => "h/l scrub  ",
                _ => "",
            };
            format!("{pane}? help  : command  q quit  Tab pane  j/k move  x export  u undo  w save")
        }
    }
}
