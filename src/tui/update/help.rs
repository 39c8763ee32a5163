//! The help overlay: moving its highlighted line (j/k, PgUp/PgDn, g/G) and searching it
//! (`/` TEXT Enter, then n / N), over [`help_entries`].

use crate::tui::action::{HelpNav, help_entries};
use crate::tui::app::{App, Mode};
use crate::tui::line_edit::LineEdit;

/// Lines a page key moves (the overlay shows about this many at 80x24).
const PAGE: usize = 12;

/// The first help line after `from` (before it, when `!forward`), wrapping around, whose
/// key or text contains `query` (case-insensitive); `None` for an empty query or no match.
pub fn find(query: &str, from: usize, forward: bool) -> Option<usize> {
    let q = query.trim().to_lowercase();
    if q.is_empty() {
        return None;
    }
    let entries = help_entries();
    let n = entries.len();
    let hit = |i: usize| {
        let e = &entries[i];
        e.key.to_lowercase().contains(&q) || e.text.to_lowercase().contains(&q)
    };
    (1..=n)
        .map(|k| {
            if forward {
                (from + k) % n
            } else {
                (from + n.saturating_sub(1) * k) % n
            }
        })
        .find(|&i| hit(i))
}

/// A key of the help overlay (no search being typed).
pub fn nav(app: &mut App, nav: HelpNav) {
    let last = help_entries().len().saturating_sub(1);
    let Mode::Help {
        cursor,
        search,
        query,
    } = &mut app.mode
    else {
        return;
    };
    match nav {
        HelpNav::Up => *cursor = cursor.saturating_sub(1),
        HelpNav::Down => *cursor = (*cursor + 1).min(last),
        HelpNav::PageUp => *cursor = cursor.saturating_sub(PAGE),
        HelpNav::PageDown => *cursor = (*cursor + PAGE).min(last),
        HelpNav::Top => *cursor = 0,
        HelpNav::Bottom => *cursor = last,
        HelpNav::Search => *search = Some(LineEdit::default()),
        HelpNav::Next | HelpNav::Prev => match find(query, *cursor, nav == HelpNav::Next) {
            Some(i) => *cursor = i,
            None if query.is_empty() => app.status = "help: / TEXT Enter searches first".into(),
            None => app.status = format!("help: '{query}' not found"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn find_wraps_both_ways_and_skips_the_start() {
        let entries = help_entries();
        let n = entries.len();
        let sweep = entries.iter().position(|e| e.key == ":sweep");
        assert!(sweep.is_some());
        // From the line itself, forward wraps round to it only after every other line.
        assert_eq!(find(":SWEEP", sweep.unwrap_or(0), true), sweep);
        assert_eq!(find(":sweep", 0, true), sweep);
        assert_eq!(find(":sweep", n - 1, false), sweep);
        assert_eq!(find("no such text anywhere", 0, true), None);
        assert_eq!(find("  ", 0, true), None);
    }
}
