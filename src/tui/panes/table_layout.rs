//! Column widths of a table in a pane, and the text of each cell in its width: columns
//! sized to their content and shared out over the pane's width; when the pane is too
//! narrow, text columns shrink first, then numbers drop to fewer significant digits
//! ([`fmt_fit`]: `8.1308e10`, never a cut number), then the rightmost columns are left
//! out. Pure functions of the table and the width (no drawing), measured on the visible
//! rows and an even sample of the others so that a 50,000-row table costs no more than a
//! short one.

use super::chrome::fit;
use crate::table::{Cell, Table, fit_width, fmt_fit, fmt_num};
use std::ops::Range;

/// Significant digits a number keeps at least before its column gives up width.
pub const MIN_SIG: i32 = 4;

/// Rows measured besides the visible ones when a table is long.
pub const SAMPLE: usize = 64;

/// How a column's cells are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A number in the table format ([`fmt_num`], 7 significant digits), with fewer
    /// digits when the column is narrow; integers as they are.
    Number,
    /// A number with this many decimals in every row (ζ: 3).
    Decimals(usize),
    /// Numbers with one count of decimals for the whole column: the one that shows the
    /// smallest nonzero value with [`MIN_SIG`] digits (ω).
    Aligned,
    /// A complex number held as text `re+imj` (the parts refitted, never cut).
    Complex,
    /// Text, cut at its right end with `..`.
    Text,
    /// A key path, shortened from the left (`…[0].mass_per_length`) so its end shows.
    Key,
    /// A value as text that may be a number (refitted like [`Kind::Number`] when too
    /// long), else cut like [`Kind::Text`].
    Value,
}

impl Kind {
    /// Numbers are right-aligned, text left.
    pub fn right(self) -> bool {
        matches!(
            self,
            Kind::Number | Kind::Decimals(_) | Kind::Aligned | Kind::Complex
        )
    }
}

/// A column of a table as a pane shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Col {
    /// The table column it shows.
    pub src: usize,
    /// Header with its unit (`Re [rad/s]`).
    pub label: String,
    /// Header when the column is narrower than `label` (`Re`).
    pub short: String,
    /// How the cells are shown.
    pub kind: Kind,
    /// Columns with a higher value give up width first when the pane is narrow.
    pub shrink: u8,
    /// Whether the column takes a share of spare width.
    pub grow: bool,
}

impl Col {
    /// A column showing table column `src` under `label`; text shrinks before numbers.
    pub fn new(src: usize, label: impl Into<String>, kind: Kind) -> Col {
        let label = label.into();
        Col {
            src,
            short: label.clone(),
            label,
            kind,
            shrink: if kind.right() { 0 } else { 1 },
            grow: true,
        }
    }

    /// The header used when the full label does not fit.
    pub fn short(mut self, short: impl Into<String>) -> Col {
        self.short = short.into();
        self
    }

    /// Set the shrink priority (higher gives up width first).
    pub fn shrink(mut self, priority: u8) -> Col {
        self.shrink = priority;
        self
    }

    /// A column that keeps its content width (indices, marks).
    pub fn fixed(mut self) -> Col {
        self.grow = false;
        self
    }
}

/// One column per table column: numbers as [`Kind::Number`] (`damping` with 3 decimals,
/// `magnitude` aligned), text as [`Kind::Text`] (`key` as [`Kind::Key`]), headers
/// `name [unit]` ([`Table::header`]).
pub fn default_cols(t: &Table) -> Vec<Col> {
    (0..t.columns.len())
        .map(|j| {
            let text = t
                .rows
                .iter()
                .take(SAMPLE)
                .any(|r| matches!(r.get(j), Some(Cell::Text(_))));
            let name = t.columns[j].name.as_str();
            let kind = match name {
                "damping" => Kind::Decimals(3),
                "magnitude" => Kind::Aligned,
                "key" => Kind::Key,
                _ if text => Kind::Text,
                _ => Kind::Number,
            };
            Col::new(j, t.header(j), kind).short(name)
        })
        .collect()
}

/// The rows to measure: all of a short table; of a long one the visible rows and
/// [`SAMPLE`] rows evenly spread (sorted, no repeats).
pub fn sample(n: usize, visible: Range<usize>) -> Vec<usize> {
    if n <= 2 * SAMPLE {
        return (0..n).collect();
    }
    let mut rows: Vec<usize> = (0..SAMPLE).map(|i| i * (n - 1) / (SAMPLE - 1)).collect();
    rows.extend(visible.start.min(n)..visible.end.min(n));
    rows.sort_unstable();
    rows.dedup();
    rows
}

/// Widths of the shown columns, and how many columns are shown (the first `widths.len()`).
#[derive(Debug, Clone, PartialEq)]
pub struct Widths {
    /// Width of each shown column, in characters.
    pub widths: Vec<usize>,
    /// Decimals of each shown [`Kind::Aligned`] column (`None` for the others).
    pub decimals: Vec<Option<usize>>,
    /// Columns left out at the right for want of width.
    pub dropped: usize,
}

/// Fixed notation with `d` decimals, −0 as 0 (None at 1e7 and above, where fixed
/// notation would show invented digits).
pub fn fixed(x: f64, d: usize) -> Option<String> {
    (x.abs() < 1e7).then(|| format!("{:.d$}", x + 0.0))
}

/// The decimals of a [`Kind::Aligned`] column: those showing its smallest nonzero value
/// with [`MIN_SIG`] digits, between 1 and 6.
pub fn aligned_decimals(t: &Table, src: usize, rows: &[usize]) -> usize {
    let smallest = rows
        .iter()
        .filter_map(|&r| match t.rows.get(r).and_then(|row| row.get(src)) {
            Some(Cell::Num(x)) if *x != 0.0 && x.is_finite() => Some(x.abs()),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    if !smallest.is_finite() {
        return 1;
    }
    let e = smallest.log10().floor() as i32;
    (MIN_SIG - 1 - e).clamp(1, 6) as usize
}

/// (natural, least) width of a cell in a column of `kind`.
fn measure(cell: &Cell, kind: Kind, decimals: Option<usize>) -> (usize, usize) {
    match (cell, kind) {
        (Cell::Num(x), Kind::Decimals(d)) => {
            let n = fixed(*x, d).map_or_else(|| fmt_num(*x).len(), |s| s.len());
            (n, n)
        }
        (Cell::Num(x), Kind::Aligned) => {
            let d = decimals.unwrap_or(1);
            let n = fixed(*x, d).map_or_else(|| fmt_num(*x).len(), |s| s.len());
            (n, fit_width(*x, MIN_SIG).min(n))
        }
        (Cell::Num(x), _) => {
            let n = fmt_num(*x).len();
            (n, fit_width(*x, MIN_SIG).min(n))
        }
        (Cell::Text(s), Kind::Complex) => {
            let n = s.chars().count();
            let least = complex_text(s, MIN_SIG).map_or(n, |c| c.len()).min(n);
            (n, least)
        }
        (Cell::Text(s), Kind::Key) => {
            let n = s.chars().count();
            (n, n.min(12))
        }
        (Cell::Text(s), Kind::Value) => {
            let n = s.chars().count();
            let least = match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => fit_width(x, MIN_SIG),
                _ => 10,
            };
            (n, least.min(n))
        }
        (Cell::Text(s), _) => {
            let n = s.chars().count();
            (n, n.min(8))
        }
        (c, _) => {
            let n = c.display().chars().count();
            (n, n)
        }
    }
}

/// Column widths for `cols` of `t` in `avail` characters, with `spacing` between
/// columns, measured on `rows` (see the module doc for the rules).
pub fn layout(t: &Table, cols: &[Col], rows: &[usize], avail: usize, spacing: usize) -> Widths {
    let decimals: Vec<Option<usize>> = cols
        .iter()
        .map(|c| (c.kind == Kind::Aligned).then(|| aligned_decimals(t, c.src, rows)))
        .collect();
    // natural: the full header and every cell; content: every cell in full under the
    // short header (cut to 8 characters); least: the cells at MIN_SIG.
    let mut natural: Vec<usize> = Vec::with_capacity(cols.len());
    let mut content: Vec<usize> = Vec::with_capacity(cols.len());
    let mut least: Vec<usize> = Vec::with_capacity(cols.len());
    for (c, d) in cols.iter().zip(&decimals) {
        let short = c.short.chars().count();
        let (mut n, mut l) = (short.min(8), short.min(8));
        for &r in rows {
            if let Some(cell) = t.rows.get(r).and_then(|row| row.get(c.src)) {
                let (cn, cl) = measure(cell, c.kind, *d);
                n = n.max(cn);
                l = l.max(cl);
            }
        }
        let n = n.max(1);
        natural.push(n.max(c.label.chars().count()).max(short));
        content.push(n);
        least.push(l.clamp(1, n));
    }
    let need = |w: &[usize]| w.iter().sum::<usize>() + spacing * w.len().saturating_sub(1);
    let mut shown = cols.len();
    while shown > 1 && need(&least[..shown]) > avail {
        shown -= 1;
    }
    let mut widths: Vec<usize> = natural[..shown].to_vec();
    let total = need(&widths);
    if total > avail {
        let mut over = total - avail;
        let top = cols.iter().map(|c| c.shrink).max().unwrap_or(0);
        // First the long headers go (down to the content), then the content shrinks.
        for floor in [&content, &least] {
            for p in (0..=top).rev() {
                while over > 0 {
                    // The column of this priority with the most width to give.
                    let pick = (0..shown)
                        .filter(|&i| cols[i].shrink == p && widths[i] > floor[i])
                        .max_by_key(|&i| widths[i] - floor[i]);
                    let Some(i) = pick else { break };
                    widths[i] -= 1;
                    over -= 1;
                }
            }
        }
        if over > 0 {
            // One column wider than the pane: it gets what there is.
            if let Some(w) = widths.first_mut() {
                *w = w.saturating_sub(over).max(1);
            }
        }
    } else {
        let spare = avail - total;
        let growing: Vec<usize> = (0..shown).filter(|&i| cols[i].grow).collect();
        if let Some(n) = std::num::NonZeroUsize::new(growing.len()) {
            let (each, rest) = (spare / n.get(), spare % n.get());
            for (k, &i) in growing.iter().enumerate() {
                widths[i] += each + usize::from(k < rest);
            }
        }
    }
    Widths {
        widths,
        decimals: decimals[..shown].to_vec(),
        dropped: cols.len() - shown,
    }
}

/// The text of a cell in a column of `kind` that is `w` characters wide (never longer,
/// except a text that cannot be shortened at all): numbers refitted, keys shortened from
/// the left (with `..` when `ascii`, else `…`), text cut at the right. A number that cannot
/// show even one digit is `#`.
pub fn cell_text(
    cell: &Cell,
    kind: Kind,
    decimals: Option<usize>,
    w: usize,
    ascii: bool,
) -> String {
    let number = |x: f64| fmt_fit(x, w).unwrap_or_else(|| "#".into());
    match (cell, kind) {
        (Cell::Num(x), Kind::Decimals(d)) => fixed(*x, d)
            .filter(|s| s.len() <= w)
            .unwrap_or_else(|| number(*x)),
        (Cell::Num(x), Kind::Aligned) => fixed(*x, decimals.unwrap_or(1))
            .filter(|s| s.len() <= w)
            .unwrap_or_else(|| number(*x)),
        (Cell::Num(x), _) => number(*x),
        (Cell::Int(i), _) => {
            let s = i.to_string();
            if s.len() <= w { s } else { "#".into() }
        }
        (Cell::Text(s), _) if s.chars().count() <= w => s.clone(),
        (Cell::Text(s), Kind::Complex) => (1..=7)
            .rev()
            .filter_map(|sig| complex_text(s, sig))
            .find(|c| c.len() <= w)
            .unwrap_or_else(|| "#".into()),
        (Cell::Text(s), Kind::Key) => shorten_left(s, w, ascii),
        (Cell::Text(s), Kind::Value) => match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => number(x),
            _ => fit(s, w),
        },
        (Cell::Text(s), _) => fit(s, w),
        (c, _) => c.display(),
    }
}

/// `text` shortened to `w` characters from the left, the cut marked `…` (`..` in ASCII).
pub fn shorten_left(text: &str, w: usize, ascii: bool) -> String {
    let n = text.chars().count();
    if n <= w {
        return text.to_string();
    }
    let mark = if ascii { ".." } else { "…" };
    let keep = w.saturating_sub(mark.chars().count());
    let tail: String = text.chars().skip(n - keep).collect();
    if keep == 0 {
        return text.chars().skip(n.saturating_sub(w)).collect();
    }
    format!("{mark}{tail}")
}

/// Split the text of a complex number `re+imj` / `re-imj` / `re` into its parts.
pub fn parse_complex(s: &str) -> Option<(f64, f64)> {
    let s = s.trim();
    let Some(body) = s.strip_suffix('j') else {
        return s.parse().ok().map(|re| (re, 0.0));
    };
    // The sign of the imaginary part: the last + or - not at the start and not after 'e'.
    let bytes = body.as_bytes();
    let at = (1..bytes.len())
        .rev()
        .find(|&i| matches!(bytes[i], b'+' | b'-') && !matches!(bytes[i - 1], b'e' | b'E'))?;
    let re = body[..at].parse().ok()?;
    let im = body[at..].trim_start_matches('+').parse().ok()?;
    Some((re, im))
}

/// A complex number's text with each part at `sig` significant digits (as short as
/// [`fmt_fit`] makes them).
fn complex_text(s: &str, sig: i32) -> Option<String> {
    let (re, im) = parse_complex(s)?;
    let part = |x: f64| fmt_fit(x, fit_width(x, sig));
    let r = part(re)?;
    if im == 0.0 && !s.trim().ends_with('j') {
        return Some(r);
    }
    let i = part(im.abs())?;
    Some(format!("{r}{}{i}j", if im < 0.0 { '-' } else { '+' }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[(f64, &str)]) -> Table {
        let mut t = Table::new("t", &[("x", "rad/s"), ("key", "")]);
        for (x, k) in rows {
            t.rows.push(vec![Cell::Num(*x), Cell::Text(k.to_string())]);
        }
        t
    }

    #[test]
    fn spare_width_is_shared_and_narrow_panes_shrink_text_first() {
        let t = table(&[(8.130788e10, "beam.elements[0].mass_per_length")]);
        let mut cols = default_cols(&t);
        cols[1].kind = Kind::Key;
        let rows = sample(t.rows.len(), 0..1);
        // Wide: natural widths 11 and 32, the 40 spare characters shared between them.
        let w = layout(&t, &cols, &rows, 84, 1);
        assert_eq!(w.widths, vec![11 + 20, 32 + 20]);
        // Narrow: the key gives up width first; the number keeps all its digits.
        let w = layout(&t, &cols, &rows, 30, 1);
        assert_eq!(w.widths, vec![11, 18]);
        // Narrower: the key is at its least (12), the number drops to 4 digits.
        let w = layout(&t, &cols, &rows, 21, 1);
        assert_eq!(w.widths, vec![8, 12]);
        let text = cell_text(&t.rows[0][0], Kind::Number, None, 8, false);
        assert_eq!(text, "8.131e10");
        assert_eq!(
            cell_text(&t.rows[0][1], Kind::Key, None, 20, false),
            "…[0].mass_per_length"
        );
        assert_eq!(
            cell_text(&t.rows[0][1], Kind::Key, None, 20, true),
            "..0].mass_per_length"
        );
        // Too narrow for both: the key column is left out.
        let w = layout(&t, &cols, &rows, 12, 1);
        assert_eq!((w.widths.len(), w.dropped), (1, 1));
    }

    #[test]
    fn complex_text_round_trips_and_refits() {
        for (s, re, im) in [
            ("-335.3503+353.2063j", -335.3503, 353.2063),
            ("-1.5e-9-2.0e3j", -1.5e-9, -2.0e3),
            ("-2415.455", -2415.455, 0.0),
        ] {
            assert_eq!(parse_complex(s), Some((re, im)), "{s}");
        }
        let c = Cell::Text("-335.3503+353.2063j".into());
        assert_eq!(
            cell_text(&c, Kind::Complex, None, 13, false),
            "-335.4+353.2j"
        );
    }

    #[test]
    fn aligned_decimals_follow_the_smallest_value() {
        let t = table(&[(487.0467, ""), (112561.3, ""), (0.0, "")]);
        let rows = sample(3, 0..3);
        assert_eq!(aligned_decimals(&t, 0, &rows), 1);
        assert_eq!(fixed(-0.0, 3).as_deref(), Some("0.000"));
        assert_eq!(fixed(-1.0, 3).as_deref(), Some("-1.000"));
    }

    #[test]
    fn long_tables_are_sampled() {
        let rows = sample(50_000, 49_990..50_010);
        assert!(rows.len() <= SAMPLE + 20);
        assert!(rows.contains(&0) && rows.contains(&49_999) && rows.contains(&49_995));
        assert!(rows.windows(2).all(|w| w[0] < w[1]));
    }
}
