//! The Log pane's open entry: Enter shows the selected entry whole (action and its full
//! result or error, wrapped), Enter or Esc closes it; moving the selection shows the next.

use crate::tui::app::App;

/// Enter on the Log pane: open the selected entry, or close it.
pub fn toggle(app: &mut App) {
    app.log_open = !app.log_open && !app.log.is_empty();
}

/// Esc while an entry is open: close it.
pub fn close(app: &mut App) {
    app.log_open = false;
}
