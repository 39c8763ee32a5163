//! Every user action as one enum, and the one keymap from keys to actions (gitui/lazygit
//! conventions). The help overlay and the status bar are generated from [`KEYS`].

use super::app::{App, Mode, Pane, Reply};
use super::line_edit::Edit;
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
    // Keys and discovery (issue 13).
    /// Edit the command, value or help-search line (cursor moves and deletions).
    Edit(Edit),
    /// Ctrl-R in the command bar: search the history backwards (again: an older match).
    HistorySearch,
    /// Shift-Tab in the command bar: the previous candidate of the list.
    CompletePrev,
    /// Scroll or search the help overlay.
    HelpNav(HelpNav),
    // Plots (issue 13).
    /// Move the time cursor of Time plots and Arm view: `[` `]` fine steps, `{` `}`
    /// coarse (1/20 of the window).
    Cursor {
        /// Later in time.
        forward: bool,
        /// A coarse step.
        coarse: bool,
    },
}

/// Moving and searching in the help overlay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HelpNav {
    /// One line up (k, Up).
    Up,
    /// One line down (j, Down).
    Down,
    /// A page up (PgUp).
    PageUp,
    /// A page down (PgDn, Space).
    PageDown,
    /// The first line (g, Home).
    Top,
    /// The last line (G, End).
    Bottom,
    /// `/`: start typing a search.
    Search,
    /// `n`: the next line matching the last search.
    Next,
    /// `N`: the previous line matching the last search.
    Prev,
}

/// (keys, what they do) as shown in the help overlay, in order.
pub const KEYS: &[(&str, &str)] = &[
    (
        "q / Ctrl-C",
        "quit, asks if unsaved (s/d/c); Ctrl-C first stops a job",
    ),
    ("?", "this help (j/k scroll, / search)"),
    ("Tab / Shift-Tab", "next / previous pane"),
    (
        "1 .. 9, 0",
        "Params Poles Gains Sensitiv. Controllab. Locus Plots Arm Beam Log",
    ),
    ("Up Down / k j", "move the selection (PgUp PgDn: by a page)"),
    ("g G / Home End", "first / last row"),
    (
        "Left Right / h l",
        "pole (Sensitivity), scroll (Time plots), time cursor (Arm)",
    ),
    (
        "+ -",
        "zoom in / out (Time plots), deflection x2 / /2 (Arm view)",
    ),
    (
        "[ ] / { }",
        "time cursor: fine / coarse step (Time plots, Arm view)",
    ),
    ("Enter", "edit the selected value / apply the edit"),
    ("Esc", "cancel the edit, command or running job; close help"),
    (
        ":",
        "command bar (Tab lists and completes, Up/Down history, Ctrl-R search)",
    ),
    ("o", "poles: toggle open / closed loop"),
    ("x", "export the focused table (prefills :export)"),
    ("u / Ctrl-r", "undo / redo an edit"),
    ("w", "save the scenario to its file"),
];

/// The command bar and value editor keys (readline's), as shown in the help overlay.
pub const LINE_KEYS: &[(&str, &str)] = &[
    ("Left Right", "move the cursor (Ctrl-B / Ctrl-F)"),
    ("Home End", "to the start / end (Ctrl-A / Ctrl-E)"),
    (
        "Alt-b Alt-f",
        "a word left / right (Ctrl-Left / Ctrl-Right)",
    ),
    (
        "Backspace Delete",
        "delete before / under the cursor (Ctrl-H / Ctrl-D)",
    ),
    (
        "Ctrl-W / Alt-d",
        "delete the word before / after the cursor",
    ),
    (
        "Ctrl-U / Ctrl-K",
        "delete to the start / to the end of the line",
    ),
    ("Up Down", "older / newer command (Ctrl-P / Ctrl-N)"),
    (
        "Ctrl-R",
        "search the history backwards (again: older; Enter runs)",
    ),
    (
        "Tab / Shift-Tab",
        "list candidates and complete; again: next / prev",
    ),
];

/// The keys of the help overlay itself.
pub const HELP_KEYS: &[(&str, &str)] = &[
    ("j k / Up Down", "scroll a line (PgUp PgDn: a page)"),
    ("g G / Home End", "the first / last line"),
    ("/ TEXT Enter", "find TEXT; n / N: next / previous match"),
    ("Esc q ?", "close the help"),
];

/// (keys, what they do) rows of one help section.
type KeyList = &'static [(&'static str, &'static str)];

/// One line of the help overlay: a key (or command) and what it does; a heading has no
/// key.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HelpEntry {
    /// The key or `:command` (empty for a heading or a blank line).
    pub key: String,
    /// What it does, or the heading's text.
    pub text: String,
}

/// Every line of the help overlay, in order: the keys, the command-bar keys, the help's
/// own keys, the commands and their vim aliases.
pub fn help_entries() -> Vec<HelpEntry> {
    let entry = |k: &str, t: &str| HelpEntry {
        key: k.to_string(),
        text: t.to_string(),
    };
    let mut v: Vec<HelpEntry> = KEYS.iter().map(|(k, t)| entry(k, t)).collect();
    let sections: [(&str, KeyList, &str); 4] = [
        ("command bar and value editor (as readline)", LINE_KEYS, ""),
        ("in this help", HELP_KEYS, ""),
        (
            "commands after : (Tab lists them)",
            super::command::COMMANDS,
            ":",
        ),
        ("vim aliases", super::command::ALIASES, ":"),
    ];
    for (title, rows, prefix) in sections {
        v.push(entry("", ""));
        v.push(entry("", title));
        v.extend(rows.iter().map(|(k, t)| entry(&format!("{prefix}{k}"), t)));
    }
    v
}

/// The help line of a command or alias (`set`, `q`), if there is one.
pub fn help_line_of(command: &str) -> Option<usize> {
    let key = format!(":{command}");
    help_entries().iter().position(|e| e.key == key)
}

/// The action of a key press in the app's current mode, if any. Modifiers are never
/// ignored: a key with Ctrl or Alt does only what its combination is mapped to.
pub fn map_key(app: &App, key: KeyEvent) -> Option<Action> {
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    if ctrl && key.code == KeyCode::Char('c') {
        return Some(match app.mode {
            Mode::Confirm { .. } => Action::Reply(Reply::Cancel),
            _ => Action::Interrupt,
        });
    }
    // Shift is part of the character (`?`, `G`, Shift-Tab); anything else is a combination.
    let plain = !key.modifiers.intersects(
        KeyModifiers::CONTROL
            | KeyModifiers::ALT
            | KeyModifiers::SUPER
            | KeyModifiers::HYPER
            | KeyModifiers::META,
    );
    match &app.mode {
        Mode::Editing { .. } => line_key(key, false),
        Mode::Command { .. } => line_key(key, true),
        Mode::Help {
            search: Some(_), ..
        } => line_key(key, false),
        Mode::Help { .. } if plain => help_key(key.code),
        Mode::Help { .. } => None,
        // A modal question: only its answers do anything (a second q does not discard).
        Mode::Confirm { .. } if !plain => None,
        Mode::Confirm { .. } => match key.code {
            KeyCode::Char('s') | KeyCode::Char('S') => Some(Action::Reply(Reply::Save)),
            KeyCode::Char('d') | KeyCode::Char('D') => Some(Action::Reply(Reply::Discard)),
            KeyCode::Char('c') | KeyCode::Char('C') | KeyCode::Esc => {
                Some(Action::Reply(Reply::Cancel))
            }
            _ => None,
        },
        Mode::Normal if !plain => match (key.code, ctrl) {
            (KeyCode::Char('r'), true) => Some(Action::Redo),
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
            // Plots: the time cursor.
            KeyCode::Char('[') => Some(Action::Cursor {
                forward: false,
                coarse: false,
            }),
            KeyCode::Char(']') => Some(Action::Cursor {
                forward: true,
                coarse: false,
            }),
            KeyCode::Char('{') => Some(Action::Cursor {
                forward: false,
                coarse: true,
            }),
            KeyCode::Char('}') => Some(Action::Cursor {
                forward: true,
                coarse: true,
            }),
            _ => None,
        },
    }
}

/// A key in the command bar (`command`: history and completion too) or in a one-line
/// editor: readline's keys; a Ctrl or Alt combination not listed does nothing.
fn line_key(key: KeyEvent, command: bool) -> Option<Action> {
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    let alt = key
        .modifiers
        .intersects(KeyModifiers::ALT | KeyModifiers::META);
    let edit = |e| Some(Action::Edit(e));
    match key.code {
        KeyCode::Enter => Some(Action::Enter),
        KeyCode::Esc => Some(Action::Cancel),
        KeyCode::Tab if command => Some(Action::Complete),
        KeyCode::BackTab if command => Some(Action::CompletePrev),
        KeyCode::Up if command => Some(Action::Up),
        KeyCode::Down if command => Some(Action::Down),
        KeyCode::Left if ctrl || alt => edit(Edit::WordLeft),
        KeyCode::Right if ctrl || alt => edit(Edit::WordRight),
        KeyCode::Left => edit(Edit::Left),
        KeyCode::Right => edit(Edit::Right),
        KeyCode::Home => edit(Edit::Home),
        KeyCode::End => edit(Edit::End),
        KeyCode::Backspace if ctrl || alt => edit(Edit::KillWordBack),
        KeyCode::Backspace => edit(Edit::Backspace),
        KeyCode::Delete => edit(Edit::Delete),
        KeyCode::Char(c) if ctrl => match c {
            'a' => edit(Edit::Home),
            'e' => edit(Edit::End),
            'b' => edit(Edit::Left),
            'f' => edit(Edit::Right),
            'h' => edit(Edit::Backspace),
            'd' => edit(Edit::Delete),
            'u' => edit(Edit::KillToStart),
            'w' => edit(Edit::KillWordBack),
            'k' => edit(Edit::KillToEnd),
            'g' => Some(Action::Cancel),
            'p' if command => Some(Action::Up),
            'n' if command => Some(Action::Down),
            'r' if command => Some(Action::HistorySearch),
            _ => None,
        },
        KeyCode::Char(c) if alt => match c {
            'b' => edit(Edit::WordLeft),
            'f' => edit(Edit::WordRight),
            'd' => edit(Edit::KillWordForward),
            _ => None,
        },
        KeyCode::Char(c)
            if !key
                .modifiers
                .intersects(KeyModifiers::SUPER | KeyModifiers::HYPER) =>
        {
            Some(Action::Char(c))
        }
        _ => None,
    }
}

/// A key in the help overlay (no search being typed).
fn help_key(code: KeyCode) -> Option<Action> {
    let nav = |n| Some(Action::HelpNav(n));
    match code {
        KeyCode::Esc | KeyCode::Char('?') | KeyCode::Char('q') | KeyCode::Enter => {
            Some(Action::Help)
        }
        KeyCode::Up | KeyCode::Char('k') => nav(HelpNav::Up),
        KeyCode::Down | KeyCode::Char('j') => nav(HelpNav::Down),
        KeyCode::PageUp => nav(HelpNav::PageUp),
        KeyCode::PageDown | KeyCode::Char(' ') => nav(HelpNav::PageDown),
        KeyCode::Home | KeyCode::Char('g') => nav(HelpNav::Top),
        KeyCode::End | KeyCode::Char('G') => nav(HelpNav::Bottom),
        KeyCode::Char('/') => nav(HelpNav::Search),
        KeyCode::Char('n') => nav(HelpNav::Next),
        KeyCode::Char('N') => nav(HelpNav::Prev),
        _ => None,
    }
}

/// Hints for the status bar, for the focused pane and mode.
pub fn hints(app: &App) -> String {
    match &app.mode {
        Mode::Editing { .. } => {
            "Enter apply  Esc cancel  Left/Right Home/End move  Ctrl-U/K/W delete".into()
        }
        Mode::Command {
            search: Some(_), ..
        } => "type to search  Ctrl-R older  Enter run  Esc cancel  Right edit".into(),
        Mode::Command { .. } => {
            "Enter run  Esc cancel  Tab complete  Up/Down history  Ctrl-R search".into()
        }
        Mode::Help {
            search: Some(_), ..
        } => "type the text  Enter find  Esc cancel".into(),
        Mode::Help { .. } => "j/k scroll  g/G top/end  / search  n/N next/prev  Esc close".into(),
        Mode::Confirm { .. } => "s save  d discard changes  c / Esc cancel".into(),
        Mode::Normal => {
            let pane = match app.focus {
                Pane::Parameters => "Enter edit  ",
                Pane::Poles => "o open/closed  ",
                Pane::Sensitivity => "h/l pole  ",
                Pane::RootLocus => ":sweep KEY A B N  ",
                Pane::Beam => "j/k mode shape  ",
                Pane::TimePlots => "j/k signal  [ ] { } cursor  h/l scroll  +/- zoom  ",
                Pane::ArmView => "h/l [ ] { } time  +/- exaggerate  ",
                _ => "",
            };
            format!("{pane}? help  : command  q quit  Tab pane  j/k move  x export  u undo  w save")
        }
    }
}
