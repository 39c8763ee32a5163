//! A readline-like line of text with a cursor: the command bar and the in-place value
//! editor. Positions are in characters (never bytes, so no edit can split a UTF-8
//! character); a word is a run of characters that are not spaces (as bash's Ctrl-W).
//! [`LineEdit::visible`] is the part of the line a cell `width` columns wide shows, scrolled
//! so the cursor is always in it.

/// One editing operation on a [`LineEdit`] (the keys are in [`crate::tui::action`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edit {
    /// One character left (Left, Ctrl-B).
    Left,
    /// One character right (Right, Ctrl-F).
    Right,
    /// To the start (Home, Ctrl-A).
    Home,
    /// To the end (End, Ctrl-E).
    End,
    /// To the start of the previous word (Alt-b, Ctrl-Left).
    WordLeft,
    /// To the end of the next word (Alt-f, Ctrl-Right).
    WordRight,
    /// Delete the character before the cursor (Backspace, Ctrl-H).
    Backspace,
    /// Delete the character under the cursor (Delete, Ctrl-D).
    Delete,
    /// Delete from the start to the cursor (Ctrl-U).
    KillToStart,
    /// Delete the word before the cursor (Ctrl-W, Alt-Backspace).
    KillWordBack,
    /// Delete the word after the cursor (Alt-d).
    KillWordForward,
    /// Delete from the cursor to the end (Ctrl-K).
    KillToEnd,
}

/// A line of text and a cursor in it (0 ..= number of characters).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LineEdit {
    chars: Vec<char>,
    cursor: usize,
}

impl LineEdit {
    /// A line holding `text`, the cursor at its end.
    pub fn new(text: &str) -> LineEdit {
        let chars: Vec<char> = text.chars().collect();
        let cursor = chars.len();
        LineEdit { chars, cursor }
    }

    /// The text.
    pub fn text(&self) -> String {
        self.chars.iter().collect()
    }

    /// The cursor position in characters from the start.
    pub fn cursor(&self) -> usize {
        self.cursor
    }

    /// The number of characters.
    pub fn len(&self) -> usize {
        self.chars.len()
    }

    /// Whether the line is empty.
    pub fn is_empty(&self) -> bool {
        self.chars.is_empty()
    }

    /// The text before the cursor.
    pub fn before_cursor(&self) -> String {
        self.chars[..self.cursor].iter().collect()
    }

    /// Replace the text, the cursor at its end.
    pub fn set(&mut self, text: &str) {
        *self = LineEdit::new(text);
    }

    /// Replace the characters `from .. cursor` by `text`; the cursor ends after it.
    pub fn replace_before_cursor(&mut self, from: usize, text: &str) {
        let from = from.min(self.cursor);
        let inserted: Vec<char> = text.chars().collect();
        let n = inserted.len();
        self.chars.splice(from..self.cursor, inserted);
        self.cursor = from + n;
    }

    /// Insert a character at the cursor.
    pub fn insert(&mut self, c: char) {
        self.chars.insert(self.cursor, c);
        self.cursor += 1;
    }

    /// Insert text at the cursor.
    pub fn insert_str(&mut self, s: &str) {
        for c in s.chars() {
            self.insert(c);
        }
    }

    /// Apply one editing operation.
    pub fn apply(&mut self, e: Edit) {
        let n = self.chars.len();
        match e {
            Edit::Left => self.cursor = self.cursor.saturating_sub(1),
            Edit::Right => self.cursor = (self.cursor + 1).min(n),
            Edit::Home => self.cursor = 0,
            Edit::End => self.cursor = n,
            Edit::WordLeft => self.cursor = self.word_start(),
            Edit::WordRight => self.cursor = self.word_end(),
            Edit::Backspace => {
                if self.cursor > 0 {
                    self.cursor -= 1;
                    self.chars.remove(self.cursor);
                }
            }
            Edit::Delete => {
                if self.cursor < n {
                    self.chars.remove(self.cursor);
                }
            }
            Edit::KillToStart => {
                self.chars.drain(..self.cursor);
                self.cursor = 0;
            }
            Edit::KillWordBack => {
                let start = self.word_start();
                self.chars.drain(start..self.cursor);
                self.cursor = start;
            }
            Edit::KillWordForward => {
                let end = self.word_end();
                self.chars.drain(self.cursor..end);
            }
            Edit::KillToEnd => self.chars.truncate(self.cursor),
        }
    }

    /// The start of the word before the cursor (spaces before the cursor skipped first).
    fn word_start(&self) -> usize {
        let mut i = self.cursor;
        while i > 0 && self.chars[i - 1] == ' ' {
            i -= 1;
        }
        while i > 0 && self.chars[i - 1] != ' ' {
            i -= 1;
        }
        i
    }

    /// The end of the word after the cursor (spaces after the cursor skipped first).
    fn word_end(&self) -> usize {
        let n = self.chars.len();
        let mut i = self.cursor;
        while i < n && self.chars[i] == ' ' {
            i += 1;
        }
        while i < n && self.chars[i] != ' ' {
            i += 1;
        }
        i
    }

    /// What a cell `width` columns wide shows of the line, and the cursor's column in it
    /// (one cell per character; the cursor may sit one past the text, so the text shown is
    /// at most `width - 1` characters when the cursor is at the end). A line too long for
    /// the cell scrolls by half a width at a time, so the cursor is always visible.
    pub fn visible(&self, width: usize) -> (String, usize) {
        if width == 0 {
            return (String::new(), 0);
        }
        let n = self.chars.len();
        let start = if n < width || self.cursor < width.saturating_sub(1) {
            0
        } else {
            let half = (width / 2).max(1);
            let over = (self.cursor + 1).saturating_sub(width);
            (over / half + 1) * half
        };
        // Never past the cursor (a cell of width 1 shows just the cursor's character).
        let start = start.min(self.cursor);
        let end = (start + width).min(n);
        let text: String = self.chars[start..end].iter().collect();
        (text, self.cursor.saturating_sub(start))
    }
}

/// Ctrl-R in the command bar: an incremental reverse search of the history, as bash's.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HistorySearch {
    /// The text searched for.
    pub query: String,
    /// The history index of the line found (none yet, or no match).
    pub found: Option<usize>,
}

impl HistorySearch {
    /// The newest history line at an index below `before` (all lines: `history.len()`)
    /// that contains the query.
    pub fn find(&self, history: &[String], before: usize) -> Option<usize> {
        let end = before.min(history.len());
        history[..end]
            .iter()
            .rposition(|h| h.contains(self.query.as_str()))
    }
}

/// The candidate list that Tab opened in the command bar.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Candidates {
    /// Where the completed word starts (characters from the start of the line).
    pub start: usize,
    /// The candidates, in the order shown.
    pub items: Vec<String>,
    /// The candidate a repeated Tab put into the line (none: the common prefix is there).
    pub selected: Option<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_keeps_the_cursor_inside_and_shows_the_text_around_it() {
        let l = LineEdit::new("abcdefghijklmnopqrstuvwxyz");
        for width in 1..30 {
            for cursor in 0..=26 {
                let mut m = l.clone();
                m.cursor = cursor;
                let (text, col) = m.visible(width);
                assert!(col < width, "width {width} cursor {cursor}: column {col}");
                assert!(text.chars().count() <= width);
                // The character under the cursor is the line's.
                let shown: Vec<char> = text.chars().collect();
                assert_eq!(shown.get(col), l.chars.get(cursor), "w {width} c {cursor}");
            }
        }
    }
}
