//! One table type feeding the workbench, CLI text, CSV and JSON, so that every surface
//! shows the same numbers. Numbers are formatted once, here: 7 significant digits in fixed
//! notation between 1e-4 and 1e7, scientific outside, and −0.0 printed as 0.0. A table
//! carries its JSON shape ([`JsonLayout`]) and top-level fields ([`Table::meta`]), so
//! [`Table::to_json`] gives the documented shapes of spec/cli.md from the same cells.

use serde_json::{Map, Value};

mod fit;
pub use fit::{fit_width, fmt_fit};

/// A table holding NaN or an infinite number, which no command prints.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{table}: column {column}, row {row} is {value}, not a finite number: the computation \
     overflowed or lost all precision; nothing was written"
)]
pub struct NonFinite {
    /// The table's title.
    pub table: String,
    /// The column's name.
    pub column: String,
    /// The row, 1-based.
    pub row: usize,
    /// The value (NaN, inf or -inf).
    pub value: f64,
}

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
    /// A mark: `*` when set, blank otherwise (JSON true / false).
    Flag(bool),
}

impl Cell {
    /// The cell as displayed.
    pub fn display(&self) -> String {
        match self {
            Cell::Int(i) => i.to_string(),
            Cell::Num(x) => fmt_num(*x),
            Cell::Text(s) => s.clone(),
            Cell::Empty => "-".into(),
            Cell::Flag(f) => if *f { "*" } else { "" }.into(),
        }
    }
    /// The cell as a JSON value (numbers as numbers, −0.0 as 0.0, NaN and empty as null).
    pub fn json(&self) -> Value {
        match self {
            Cell::Int(i) => Value::from(*i),
            Cell::Num(x) if x.is_finite() => Value::from(*x + 0.0),
            Cell::Num(_) | Cell::Empty => Value::Null,
            Cell::Text(s) => Value::from(s.clone()),
            Cell::Flag(f) => Value::from(*f),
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

/// How a table is written as JSON (spec/cli.md's shapes). Every layout starts from the
/// table's [`Table::meta`] fields; records are objects keyed by column name.
#[derive(Debug, Clone, PartialEq)]
pub enum JsonLayout {
    /// A bare array of records, one per row (tables without a documented shape).
    Rows,
    /// The meta fields and the records under `key`: `{…, "poles": [{…}, …]}`.
    Records {
        /// Key of the record list.
        key: &'static str,
    },
    /// A matrix: the first column's cells under `rows`, the other columns' names under
    /// `columns`, and the numbers row by row under `values`
    /// (`{"inputs": […], "states": […], "gains": [[…], […]]}`).
    Matrix {
        /// Key of the first column's cells.
        rows: &'static str,
        /// Key of the names of the other columns.
        columns: &'static str,
        /// Key of the matrix (one list per row).
        values: &'static str,
    },
    /// Rows grouped by the column `by` (consecutive rows with the same cell): one object
    /// per group under `key` with the `fields` columns, the other columns as records under
    /// `nested` (`{"points": [{"value": …, "max_re": …, "poles": [{…}, …]}, …]}`).
    Grouped {
        /// Key of the group list.
        key: &'static str,
        /// The column that numbers the groups.
        by: &'static str,
        /// Columns written once per group (`by` among them or not).
        fields: &'static [&'static str],
        /// Key of each group's records.
        nested: &'static str,
    },
    /// Columns as lists of their non-empty cells: `(JSON key, column name)` pairs
    /// (`{"poles": [15.89, …], "zeros": […]}`).
    Lists(&'static [(&'static str, &'static str)]),
    /// A JSON document given whole, for results whose JSON nests what the rows flatten
    /// (bandwidth, failures, formulation comparison, check); the meta fields are not used.
    Value(Value),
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
    /// Top-level JSON fields (scenario, units, loop, method, param, …).
    pub meta: Map<String, Value>,
    /// The JSON shape.
    pub layout: JsonLayout,
    /// Lines printed after the rows in text output only (e.g. a design's verification,
    /// whose data JSON carries in `meta`); CSV stays rows only.
    pub notes: Vec<String>,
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

/// Format a number exactly, for CSV and other machine-read text: the shortest decimal
/// that reads back to the same f64, in plain notation for 1e-5 <= |x| < 1e16 and with an
/// exponent outside (`1e-300`, `6.02e23`; never hundreds of zeros); −0.0 as `0`; NaN and
/// infinities as `NaN`, `inf`, `-inf`.
pub fn fmt_exact(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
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
            meta: Map::new(),
            layout: JsonLayout::Rows,
            notes: Vec::new(),
        }
    }

    /// The same table with a JSON layout.
    pub fn with_layout(mut self, layout: JsonLayout) -> Table {
        self.layout = layout;
        self
    }

    /// Set a top-level JSON field.
    pub fn set_meta(&mut self, key: &str, value: impl Into<Value>) {
        self.meta.insert(key.to_string(), value.into());
    }

    /// The first number cell that is NaN or infinite, as (row, column) 0-based with its
    /// value: no command prints one (the CLI's output guard, the workbench's panes).
    pub fn first_non_finite(&self) -> Option<(usize, usize, f64)> {
        self.rows.iter().enumerate().find_map(|(r, row)| {
            row.iter().enumerate().find_map(|(c, cell)| match cell {
                Cell::Num(x) if !x.is_finite() => Some((r, c, *x)),
                _ => None,
            })
        })
    }

    /// Every number cell finite, else [`NonFinite`] naming the table, column and row.
    pub fn check_finite(&self) -> Result<(), NonFinite> {
        match self.first_non_finite() {
            None => Ok(()),
            Some((r, c, value)) => Err(NonFinite {
                table: self.title.clone(),
                column: self
                    .columns
                    .get(c)
                    .map(|c| c.name.clone())
                    .unwrap_or_default(),
                row: r + 1,
                value,
            }),
        }
    }

    /// Position of the column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// A view of some columns (by name, in the order given; unknown names are skipped),
    /// e.g. the part of a table a pane has room for.
    pub fn project(&self, names: &[&str]) -> Table {
        let idx: Vec<usize> = names.iter().filter_map(|n| self.column(n)).collect();
        Table {
            title: self.title.clone(),
            columns: idx.iter().map(|&j| self.columns[j].clone()).collect(),
            rows: self
                .rows
                .iter()
                .map(|r| idx.iter().map(|&j| r[j].clone()).collect())
                .collect(),
            meta: self.meta.clone(),
            layout: JsonLayout::Rows,
            notes: self.notes.clone(),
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
        for n in &self.notes {
            out.push_str(n);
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
                    Cell::Num(x) => fmt_exact(*x),
                    other => other.display(),
                })
                .collect();
            w.write_record(&rec).expect("csv to memory");
        }
        String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
    }

    fn record(&self, row: &[Cell], keep: impl Fn(&str) -> bool) -> Value {
        let mut m = Map::new();
        for (c, cell) in self.columns.iter().zip(row) {
            if keep(&c.name) {
                m.insert(c.name.clone(), cell.json());
            }
        }
        Value::Object(m)
    }

    /// JSON in the table's layout (see [`JsonLayout`]).
    pub fn to_json(&self) -> Value {
        let records = |rows: &[Vec<Cell>], keep: &dyn Fn(&str) -> bool| -> Value {
            Value::Array(rows.iter().map(|r| self.record(r, keep)).collect())
        };
        let mut m = self.meta.clone();
        match &self.layout {
            JsonLayout::Rows => return records(&self.rows, &|_| true),
            JsonLayout::Records { key } => {
                m.insert(key.to_string(), records(&self.rows, &|_| true));
            }
            JsonLayout::Matrix {
                rows,
                columns,
                values,
            } => {
                let first: Vec<Value> = self
                    .rows
                    .iter()
                    .filter_map(|r| r.first())
                    .map(Cell::json)
                    .collect();
                let names: Vec<Value> = self
                    .columns
                    .iter()
                    .skip(1)
                    .map(|c| Value::from(c.name.clone()))
                    .collect();
                let matrix: Vec<Value> = self
                    .rows
                    .iter()
                    .map(|r| Value::Array(r.iter().skip(1).map(Cell::json).collect()))
                    .collect();
                m.insert(rows.to_string(), Value::Array(first));
                m.insert(columns.to_string(), Value::Array(names));
                m.insert(values.to_string(), Value::Array(matrix));
            }
            JsonLayout::Grouped {
                key,
                by,
                fields,
                nested,
            } => {
                let j = self.column(by);
                let mut groups: Vec<Value> = Vec::new();
                let mut start = 0;
                while start < self.rows.len() {
                    let id = j.map(|j| &self.rows[start][j]);
                    let end = (start..self.rows.len())
                        .find(|&r| j.map(|j| &self.rows[r][j]) != id)
                        .unwrap_or(self.rows.len());
                    let group = &self.rows[start..end];
                    let mut g = match self.record(&group[0], |n| fields.contains(&n)) {
                        Value::Object(g) => g,
                        _ => Map::new(),
                    };
                    let inner = records(group, &|n| !fields.contains(&n) && n != *by);
                    g.insert(nested.to_string(), inner);
                    groups.push(Value::Object(g));
                    start = end;
                }
                m.insert(key.to_string(), Value::Array(groups));
            }
            JsonLayout::Lists(pairs) => {
                for (key, name) in pairs.iter() {
                    let list = match self.column(name) {
                        Some(j) => self
                            .rows
                            .iter()
                            .filter(|r| r[j] != Cell::Empty)
                            .map(|r| r[j].json())
                            .collect(),
                        None => Vec::new(),
                    };
                    m.insert(key.to_string(), Value::Array(list));
                }
            }
            JsonLayout::Value(v) => return v.clone(),
        }
        Value::Object(m)
    }

    /// [`Table::to_json`] pretty-printed, with a final newline (the CLI's and the
    /// workbench export's JSON text).
    pub fn to_json_string(&self) -> String {
        format!(
            "{}\n",
            serde_json::to_string_pretty(&self.to_json()).unwrap_or_default()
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
    fn exact_format_round_trips_with_exponents() {
        assert_eq!(fmt_exact(1e-300), "1e-300");
        assert_eq!(fmt_exact(-0.0), "0");
        assert_eq!(fmt_exact(6e98), "6e98");
        assert_eq!(fmt_exact(44.35526663918699), "44.35526663918699");
        assert_eq!(fmt_exact(1e-5), "0.00001");
        assert_eq!(fmt_exact(123456789012345.0), "123456789012345");
        // Every f64 reads back bit for bit, and no field is longer than 24 characters
        // (17 digits, sign, point, exponent).
        let mut x = 1e-320_f64;
        while x.is_finite() {
            for v in [x, -x, x * 3.0, 1.0 / x] {
                let s = fmt_exact(v);
                assert!(s.len() <= 24, "{s}");
                if v.is_finite() {
                    assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
                }
            }
            x *= 7.77;
        }
    }

    #[test]
    fn csv_has_units_in_header() {
        let mut t = Table::new("t", &[("index", ""), ("re", "rad/s")]);
        t.rows.push(vec![Cell::Int(1), Cell::Num(-0.5)]);
        assert_eq!(t.to_csv(), "index,re [rad/s]\n1,-0.5\n");
    }

    #[test]
    fn json_layouts() {
        use serde_json::json;
        let mut t = Table::new("t", &[("input", ""), ("a", ""), ("b", "")]);
        t.rows.push(vec![
            Cell::Text("x".into()),
            Cell::Num(1.0),
            Cell::Num(-0.0),
        ]);
        t.rows
            .push(vec![Cell::Text("y".into()), Cell::Num(3.0), Cell::Empty]);
        assert_eq!(
            t.to_json(),
            json!([{"input": "x", "a": 1.0, "b": 0.0}, {"input": "y", "a": 3.0, "b": null}])
        );
        let mut m = t.clone().with_layout(JsonLayout::Matrix {
            rows: "inputs",
            columns: "states",
            values: "gains",
        });
        m.set_meta("method", "grg");
        assert_eq!(
            m.to_json(),
            json!({"method": "grg", "inputs": ["x", "y"], "states": ["a", "b"],
                   "gains": [[1.0, 0.0], [3.0, null]]})
        );
        let l = t
            .clone()
            .with_layout(JsonLayout::Lists(&[("bs", "b"), ("as", "a")]));
        assert_eq!(l.to_json(), json!({"bs": [0.0], "as": [1.0, 3.0]}));
        let mut g = Table::new("g", &[("point", ""), ("value", ""), ("re", "")]);
        for (p, v, re) in [(1, 2.0, -1.0), (1, 2.0, -2.0), (2, 2.0, -3.0)] {
            g.rows.push(vec![Cell::Int(p), Cell::Num(v), Cell::Num(re)]);
        }
        let g = g.with_layout(JsonLayout::Grouped {
            key: "points",
            by: "point",
            fields: &["value"],
            nested: "poles",
        });
        assert_eq!(
            g.to_json(),
            json!({"points": [{"value": 2.0, "poles": [{"re": -1.0}, {"re": -2.0}]},
                              {"value": 2.0, "poles": [{"re": -3.0}]}]})
        );
    }
}
