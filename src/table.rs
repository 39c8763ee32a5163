//! One table type feeding the workbench, CLI text, CSV and JSON, so that every surface
//! shows the same numbers. Numbers are formatted once, here: 7 significant digits in fixed
//! notation between 1e-4 and 1e7, scientific outside, and −0.0 printed as 0.0.

use serde_json::{Map, Value};

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// An integer (indices, counts).
    Int(i64),
    /// A real number.
    Num(f64),
    /// Text.
    Text(String),
    /// No value (JSON null, empty in CSV).
    Empty,
}

impl Cell {
    /// The cell as displayed.
    pub fn display(&self) -> String {
        match self {
            Cell::Int(i) => i.to_string(),
            Cell::Num(x) => fmt_num(*x),
            Cell::Text(s) => s.clone(),
            Cell::Empty => "-".into(),
        }
    }
    fn json(&self) -> Value {
        match self {
            Cell::Int(i) => Value::from(*i),
            Cell::Num(x) if x.is_finite() => Value::from(*x + 0.0),
            Cell::Num(_) | Cell::Empty => Value::Null,
            Cell::Text(s) => Value::from(s.clone()),
        }
    }
    fn is_numeric(&self) -> bool {
        matches!(self, Cell::Int(_) | Cell::Num(_) | Cell::Empty)
    }
}

/// A column: a name (used as the JSON key) and a unit (shown in headers, may be empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Name, also the JSON key and the CSV header.
    pub name: String,
    /// Unit symbol, e.g. `rad/s`.
    pub unit: String,
}

/// A titled table of cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Title line: what, of which scenario, in which units.
    pub title: String,
    /// Columns.
    pub columns: Vec<Column>,
    /// Rows, each as long as `columns`.
    pub rows: Vec<Vec<Cell>>,
}

/// Format a number with 7 significant digits (see module doc).
pub fn fmt_num(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0.0".into();
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let digits = a.log10().floor() as i32;
        let decimals = (6 - digits).clamp(1, 10) as usize;
        let s = format!("{x:.decimals$}");
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            "0.0".into()
        } else {
            s
        }
    } else {
        format!("{x:.6e}")
    }
}

impl Table {
    /// A table with named columns `(name, unit)`.
    pub fn new(title: impl Into<String>, columns: &[(&str, &str)]) -> Table {
        Table {
            title: title.into(),
            columns: columns
                .iter()
                .map(|(n, u)| Column {
                    name: n.to_string(),
                    unit: u.to_string(),
                })
                .collect(),
            rows: Vec::new(),
        }
    }

    /// Header label `name [unit]`.
    pub fn header(&self, j: usize) -> String {
        let c = &self.columns[j];
        if c.unit.is_empty() {
            c.name.clone()
        } else {
            format!("{} [{}]", c.name, c.unit)
        }
    }

    /// Aligned plain text: title, header, rows (numbers right-aligned).
    pub fn to_text(&self) -> String {
        let cells: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| r.iter().map(Cell::display).collect())
            .collect();
        let mut widths: Vec<usize> = (0..self.columns.len())
            .map(|j| self.header(j).len())
            .collect();
        for r in &cells {
            for (j, c) in r.iter().enumerate() {
                widths[j] = widths[j].max(c.chars().count());
            }
        }
        let mut out = format!("{}\n", self.title);
        // Headers align like their column's cells: numbers right, text left.
        let numeric: Vec<bool> = (0..self.columns.len())
            .map(|j| {
                self.rows
                    .iter()
                    .all(|r| r.get(j).is_none_or(Cell::is_numeric))
            })
            .collect();
        let header: Vec<String> = (0..self.columns.len())
            .map(|j| {
                if numeric[j] {
                    format!("{:>w$}", self.header(j), w = widths[j])
                } else {
                    format!("{:<w$}", self.header(j), w = widths[j])
                }
            })
            .collect();
        out.push_str(header.join("  ").trim_end());
        out.push('\n');
        for (r, raw) in cells.iter().zip(&self.rows) {
            let line: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    if raw[j].is_numeric() {
                        format!("{:>w$}", c, w = widths[j])
                    } else {
                        format!("{:<w$}", c, w = widths[j])
                    }
                })
                .collect();
            out.push_str(line.join("  ").trim_end());
            out.push('\n');
        }
        out
    }

    /// CSV with a header row `name [unit]`; numbers as displayed (so CSV = screen).
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let header: Vec<String> = (0..self.columns.len()).map(|j| self.header(j)).collect();
        // ok: writing to a Vec cannot fail.
        w.write_record(&header).expect("csv to memory");
        for r in &self.rows {
            let rec: Vec<String> = r
                .iter()
                .map(|c| match c {
                    Cell::Empty => String::new(),
                    Cell::Num(x) => format!("{}", x + 0.0),
                    other => other.display(),
                })
                .collect();
            w.write_record(&rec).expect("csv to memory");
        }
        String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
    }

    /// JSON: an array of objects keyed by column name.
    pub fn to_json_rows(&self) -> Value {
        Value::Array(
            self.rows
                .iter()
                .map(|r| {
                    let mut m = Map::new();
                    for (c, cell) in self.columns.iter().zip(r) {
                        m.insert(c.name.clone(), cell.json());
                    }
                    Value::Object(m)
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_format_is_fixed_and_signed_zero_free() {
        assert_eq!(fmt_num(-0.0), "0.0");
        assert_eq!(fmt_num(-2.79252), "-2.792520");
        assert_eq!(fmt_num(-1362.2), "-1362.200");
        assert_eq!(fmt_num(1.5e-9), "1.500000e-9");
        assert_eq!(fmt_num(44.35526663918699), "44.35527");
    }

    #[test]
    fn csv_has_units_in_header() {
        let mut t = Table::new("t", &[("index", ""), ("re", "rad/s")]);
        t.rows.push(vec![Cell::Int(1), Cell::Num(-0.5)]);
        assert_eq!(t.to_csv(), "index,re [rad/s]\n1,-0.5\n");
    }
}
