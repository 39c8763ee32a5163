//! The scenario document: the file's text parsed with `toml_edit`, so that overrides and
//! workbench edits change only the values they name and a save keeps every comment, the
//! key order and the text of every other number (`7.0e10` stays `7.0e10`). Reading is
//! bounded: only regular files of at most [`MAX_INPUT_BYTES`] are read.

use super::overrides::{self, Override};
use super::{Loaded, Scenario, locate, path_string, resolve, toml_error};
use crate::error::{Problem, ScenarioError};
use crate::limits::MAX_INPUT_BYTES;
use std::io::Read;
use std::path::Path;
use std::sync::Arc;
use toml_edit::{DocumentMut, Item, TableLike, Value};

/// A scenario's text with its origin, parsed, and the overrides applied to it so far.
#[derive(Debug, Clone)]
pub struct Document {
    origin: String,
    text: String,
    doc: DocumentMut,
    overrides: Vec<Override>,
}

/// A file error at `(file)`, without line and column.
fn file_error(origin: &str, problem: Problem) -> ScenarioError {
    ScenarioError {
        origin: origin.to_string(),
        line: 0,
        column: 0,
        key: "(file)".into(),
        problem,
    }
}

/// What kind of non-regular file `t` is, in words.
fn kind_of(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Read an input file (scenario or script) as UTF-8 text: only a regular file (a symlink
/// to one is followed) of at most [`MAX_INPUT_BYTES`]; devices, FIFOs and directories are
/// refused before they are opened, and at most `MAX_INPUT_BYTES + 1` bytes are read, so a
/// file growing while it is read cannot exceed the limit. Invalid UTF-8 is located at the
/// first bad byte (line and column). Errors name the file (origin = the path).
pub fn read_text(path: &Path) -> Result<String, ScenarioError> {
    let origin = path.display().to_string();
    let unreadable = |e| file_error(&origin, Problem::Unreadable(Arc::new(e)));
    let not_file = |t| file_error(&origin, Problem::NotAFile { kind: kind_of(t) });
    let too_large = || {
        file_error(
            &origin,
            Problem::TooLarge {
                limit: MAX_INPUT_BYTES,
            },
        )
    };
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    if !meta.is_file() {
        return Err(not_file(meta.file_type()));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    let file = std::fs::File::open(path).map_err(unreadable)?;
    // The path may have been replaced between the check and the open: check what was opened.
    let meta = file.metadata().map_err(unreadable)?;
    if !meta.is_file() {
        return Err(not_file(meta.file_type()));
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    String::from_utf8(bytes).map_err(|e| {
        let good = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let prefix = std::str::from_utf8(bytes.get(..good).unwrap_or_default()).unwrap_or("");
        let line = prefix.matches('\n').count() + 1;
        let column = prefix.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        ScenarioError {
            origin: origin.clone(),
            line,
            column,
            key: "(file)".into(),
            problem: Problem::NotUtf8 {
                byte: bytes.get(good).copied().unwrap_or(0),
            },
        }
    })
}

impl Document {
    /// Parse TOML text; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Document, ScenarioError> {
        let doc = text
            .parse::<DocumentMut>()
            .map_err(|e| toml_error(text, origin, "", e.message().to_string(), e.span()))?;
        Ok(Document {
            origin: origin.to_string(),
            text: text.to_string(),
            doc,
            overrides: Vec::new(),
        })
    }

    /// Read and parse a scenario file ([`read_text`]: a regular file of at most 16 MiB;
    /// not UTF-8: located at the first bad byte).
    pub fn read(path: &Path) -> Result<Document, ScenarioError> {
        let text = read_text(path)?;
        Document::parse(&text, &path.display().to_string())
    }

    /// The document a scenario argument names: the file when it exists, else the embedded
    /// example it names (`example3`, `fig5_1.toml`, `scenarios/fig5_1.toml`; origin
    /// `<example NAME>`), else the file's read error ([`super::examples::resolve`]).
    pub fn open(path: &Path) -> Result<Document, ScenarioError> {
        match super::examples::resolve(path) {
            super::examples::Source::Example(name, text) => {
                Document::parse(text, &format!("<example {name}>"))
            }
            super::examples::Source::File(p) => Document::read(p),
        }
    }

    /// The document of a scenario as `toml` writes it (origin `<edit>`, no text to locate
    /// errors in).
    pub fn of(s: &Scenario) -> Document {
        let doc = s
            .to_toml_string()
            .parse::<DocumentMut>()
            .unwrap_or_default();
        Document {
            origin: "<edit>".into(),
            text: String::new(),
            doc,
            overrides: Vec::new(),
        }
    }

    /// Where the document came from (a path, `<edit>`, `<embedded example3.toml>`).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The document as TOML text, as it would be saved: the file's own text where nothing
    /// changed.
    pub fn to_text(&self) -> String {
        self.doc.to_string()
    }

    /// Apply `KEY=VALUE` overrides to the document (all of them, before anything is
    /// checked, so their order does not matter unless two set the same key).
    pub fn apply(&mut self, sets: &[Override]) -> Result<(), ScenarioError> {
        for o in sets {
            overrides::apply_override(self.doc.as_table_mut(), o).map_err(|e| ScenarioError {
                origin: o.label.clone(),
                line: 0,
                column: 0,
                key: o.key.clone(),
                problem: Problem::Override(e),
            })?;
            self.overrides.push(o.clone());
        }
        Ok(())
    }

    /// The document's values, deserialized (not yet resolved).
    fn scenario(&self) -> Result<Scenario, ScenarioError> {
        if self.overrides.is_empty() && !self.text.is_empty() {
            let de = toml::Deserializer::parse(&self.text).map_err(|e| {
                toml_error(
                    &self.text,
                    &self.origin,
                    "",
                    e.message().to_string(),
                    e.span(),
                )
            })?;
            return serde_path_to_error::deserialize(de).map_err(|e| {
                let path = path_string(e.path());
                let e = e.into_inner();
                toml_error(
                    &self.text,
                    &self.origin,
                    &path,
                    e.message().to_string(),
                    e.span(),
                )
            });
        }
        let tree = toml::Table::from_iter(
            self.doc
                .as_table()
                .iter()
                .filter_map(|(k, item)| Some((k.to_string(), item_to_toml(item)?))),
        );
        serde_path_to_error::deserialize(tree).map_err(|e| {
            let path = path_string(e.path());
            let e = e.into_inner();
            let e = toml_error("", &self.origin, &path, e.message().to_string(), None);
            self.place(e.key, e.problem)
        })
    }

    /// Deserialize and resolve: the scenario and its typed values, or the first broken
    /// rule located in the file (or at the override that set the key).
    pub fn load(&self) -> Result<Loaded, ScenarioError> {
        let scenario = self.scenario()?;
        let resolved = resolve(&scenario).map_err(|e| self.place(e.key, e.problem))?;
        Ok(Loaded { scenario, resolved })
    }

    /// Locate a problem at `key`: at the override that set it, or in the text.
    pub fn place(&self, key: String, problem: Problem) -> ScenarioError {
        let overlaps = |o: &&Override| {
            key == o.key
                || key.starts_with(&format!("{}.", o.key))
                || key.starts_with(&format!("{}[", o.key))
                || o.key.starts_with(&format!("{key}."))
                || o.key.starts_with(&format!("{key}["))
        };
        if let Some(o) = self.overrides.iter().rev().find(overlaps) {
            return ScenarioError {
                origin: o.label.clone(),
                line: 0,
                column: 0,
                key,
                problem,
            };
        }
        let (line, column) = if self.text.is_empty() {
            (0, 0)
        } else {
            locate::locate(&self.text, &key)
        };
        ScenarioError {
            origin: self.origin.clone(),
            line,
            column,
            key,
            problem,
        }
    }

    /// This document (which holds the values of `from`) changed to hold the values of
    /// `to`: only the values that differ between the two are rewritten (a changed number
    /// keeps the place, trailing comment and exponent style of the old one), keys that
    /// `to` no longer has are removed, new ones appended; comments, key order and every
    /// other value's text stay as they are. The result is checked by reading it back;
    /// should it not read back as `to` (a file spelled in a way the merge cannot follow),
    /// the whole document is written out anew instead and the flag is `false`.
    pub fn updated(&self, from: &Scenario, to: &Scenario) -> (Document, bool) {
        let fresh = || {
            let mut d = Document::of(to);
            d.origin = self.origin.clone();
            d.text = d.to_text();
            d
        };
        let (Ok(a), Ok(b)) = (toml::Table::try_from(from), toml::Table::try_from(to)) else {
            return (fresh(), false);
        };
        let mut doc = self.doc.clone();
        merge_table(doc.as_table_mut(), &a, &b, false);
        let text = doc.to_string();
        let merged = Document {
            origin: self.origin.clone(),
            text,
            doc,
            overrides: Vec::new(),
        };
        match merged.scenario() {
            Ok(s) if s == *to => (merged, true),
            _ => (fresh(), false),
        }
    }
}

/// A `toml_edit` item as a `toml` value (`None` for an empty item).
fn item_to_toml(item: &Item) -> Option<toml::Value> {
    match item {
        Item::None => None,
        Item::Value(v) => Some(value_to_toml(v)),
        Item::Table(t) => Some(toml::Value::Table(
            t.iter()
                .filter_map(|(k, i)| Some((k.to_string(), item_to_toml(i)?)))
                .collect(),
        )),
        Item::ArrayOfTables(a) => Some(toml::Value::Array(
            a.iter()
                .map(|t| {
                    item_to_toml(&Item::Table(t.clone())).unwrap_or(toml::Value::Boolean(false))
                })
                .collect(),
        )),
    }
}

/// A `toml_edit` value as a `toml` value.
fn value_to_toml(v: &Value) -> toml::Value {
    match v {
        Value::String(s) => toml::Value::String(s.value().clone()),
        Value::Integer(i) => toml::Value::Integer(*i.value()),
        Value::Float(f) => toml::Value::Float(*f.value()),
        Value::Boolean(b) => toml::Value::Boolean(*b.value()),
        Value::Datetime(d) => match d.value().to_string().parse() {
            Ok(d) => toml::Value::Datetime(d),
            Err(_) => toml::Value::String(d.value().to_string()),
        },
        Value::Array(a) => toml::Value::Array(a.iter().map(value_to_toml).collect()),
        Value::InlineTable(t) => toml::Value::Table(
            t.iter()
                .map(|(k, v)| (k.to_string(), value_to_toml(v)))
                .collect(),
        ),
    }
}

/// Make `t` (holding `a`) hold `b`, touching only what differs.
fn merge_table(t: &mut dyn TableLike, a: &toml::Table, b: &toml::Table, inline: bool) {
    for k in a.keys() {
        if !b.contains_key(k) {
            t.remove(k);
        }
    }
    for (k, bv) in b {
        if a.get(k) == Some(bv) {
            continue;
        }
        match (t.get_mut(k), a.get(k)) {
            (Some(item), Some(av)) if !item.is_none() => merge_item(item, av, bv),
            (Some(item), _) if !item.is_none() => replace_item(item, bv, inline),
            _ => {
                t.insert(k, fresh_item(bv, inline, None));
            }
        }
    }
}

/// Make `item` (holding `a`) hold `b`.
fn merge_item(item: &mut Item, a: &toml::Value, b: &toml::Value) {
    match (item, a, b) {
        (Item::Table(t), toml::Value::Table(a), toml::Value::Table(b)) => {
            merge_table(t, a, b, false)
        }
        (Item::ArrayOfTables(aot), toml::Value::Array(a), toml::Value::Array(b))
            if aot.len() == a.len() && b.iter().all(toml::Value::is_table) =>
        {
            for (i, bv) in b.iter().enumerate() {
                let (Some(toml::Value::Table(at)), toml::Value::Table(bt)) = (a.get(i), bv) else {
                    continue;
                };
                if let Some(t) = aot.get_mut(i) {
                    merge_table(t, at, bt, false);
                }
            }
            // New `[[tables]]` at the end; removed ones from the end.
            for bv in b.iter().skip(a.len()) {
                if let Some(Item::Table(t)) = fresh_table(bv) {
                    aot.push(t);
                }
            }
            while aot.len() > b.len() {
                aot.remove(aot.len() - 1);
            }
        }
        (Item::Value(v), a, b) => merge_value(v, a, b),
        (item, _, b) => *item = fresh_item(b, false, None),
    }
}

/// Make `v` (holding `a`) hold `b`: inline tables and lists of the same length element
/// by element, anything else replaced in place.
fn merge_value(v: &mut Value, a: &toml::Value, b: &toml::Value) {
    match (&mut *v, a, b) {
        (Value::InlineTable(t), toml::Value::Table(a), toml::Value::Table(b)) => {
            merge_table(t, a, b, true)
        }
        (Value::Array(arr), toml::Value::Array(a), toml::Value::Array(b))
            if arr.len() == a.len() && a.len() == b.len() =>
        {
            for (i, (av, bv)) in a.iter().zip(b).enumerate() {
                if av != bv
                    && let Some(e) = arr.get_mut(i)
                {
                    merge_value(e, av, bv);
                }
            }
        }
        _ => {
            let mut new = fresh_value(b, Some(v));
            *new.decor_mut() = v.decor().clone();
            *v = new;
        }
    }
}

/// Replace an item whose old value is unknown (not in the old scenario's values).
fn replace_item(item: &mut Item, b: &toml::Value, inline: bool) {
    let hint = item.as_value().cloned();
    let mut new = fresh_item(b, inline, hint.as_ref());
    if let (Some(old), Item::Value(nv)) = (&hint, &mut new) {
        *nv.decor_mut() = old.decor().clone();
    }
    *item = new;
}

/// A new item for `b`: a `[table]` or `[[array]]` where the parent is a table, an
/// inline value otherwise.
fn fresh_item(b: &toml::Value, inline: bool, hint: Option<&Value>) -> Item {
    if !inline && let Some(item) = fresh_table(b) {
        return item;
    }
    Item::Value(fresh_value(b, hint))
}

/// `b` as a `[table]` or an array of tables, as `toml` writes them (`None`: neither).
fn fresh_table(b: &toml::Value) -> Option<Item> {
    let is_aot =
        matches!(b, toml::Value::Array(a) if !a.is_empty() && a.iter().all(toml::Value::is_table));
    if !b.is_table() && !is_aot {
        return None;
    }
    let mut wrapper = toml::Table::new();
    wrapper.insert("x".into(), b.clone());
    let text = toml::to_string(&wrapper).ok()?;
    let mut doc = text.parse::<DocumentMut>().ok()?;
    let mut item = doc.remove("x")?;
    if let Item::Table(t) = &mut item {
        t.set_position(None);
    }
    Some(item)
}

/// `b` as an inline value; a float is written shortest-round-trip, with an exponent
/// when the value it replaces had one (`7.0e10` → `7.5e10`).
fn fresh_value(b: &toml::Value, hint: Option<&Value>) -> Value {
    match b {
        toml::Value::String(s) => Value::from(s.as_str()),
        toml::Value::Integer(i) => Value::from(*i),
        toml::Value::Float(x) => {
            let exp = hint.is_some_and(|h| {
                let mut h = h.clone();
                h.decor_mut().clear();
                let t = h.to_string();
                t.contains(['e', 'E']) && !t.contains("inf") && !t.contains("nan")
            });
            float_text(*x, exp)
                .parse::<Value>()
                .unwrap_or_else(|_| Value::from(*x))
        }
        toml::Value::Boolean(v) => Value::from(*v),
        toml::Value::Datetime(d) => d
            .to_string()
            .parse::<Value>()
            .unwrap_or_else(|_| Value::from(d.to_string())),
        toml::Value::Array(a) => {
            let mut arr = toml_edit::Array::new();
            let inner = hint.and_then(Value::as_array).and_then(|h| h.get(0));
            for v in a {
                arr.push(fresh_value(v, inner));
            }
            Value::Array(arr)
        }
        toml::Value::Table(t) => {
            let mut it = toml_edit::InlineTable::new();
            for (k, v) in t {
                it.insert(k, fresh_value(v, None));
            }
            Value::InlineTable(it)
        }
    }
}

/// A float as TOML text: shortest round trip, always with a `.` or an exponent (`1.0`,
/// `2.5e-7`); with `exp`, in exponent form with a fraction (`7.0e10`).
fn float_text(x: f64, exp: bool) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let s = if exp {
        format!("{x:e}")
    } else {
        crate::table::fmt_exact(x)
    };
    let (mantissa, exponent) = match s.split_once('e') {
        Some((m, e)) => (m.to_string(), Some(e.to_string())),
        None => (s.clone(), None),
    };
    let mantissa = if mantissa.contains('.') {
        mantissa
    } else {
        format!("{mantissa}.0")
    };
    match exponent {
        Some(e) => format!("{mantissa}e{e}"),
        None => mantissa,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_written_to_round_trip() {
        for x in [7.0e10, 1.0, 0.1, 2.5e-7, 1e300, -3.0, 123456.789] {
            for exp in [false, true] {
                let t = float_text(x, exp);
                assert!(t.contains('.'), "{t}");
                assert_eq!(t.parse::<f64>().unwrap(), x, "{t}");
            }
        }
        assert_eq!(float_text(7.5e10, true), "7.5e10");
        assert_eq!(float_text(7.0e10, true), "7.0e10");
        assert_eq!(float_text(0.5, false), "0.5");
    }
}
