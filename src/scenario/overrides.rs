//! `--set KEY=VALUE` overrides (and workbench edits): change values of a scenario document
//! by their key paths; the document is resolved once after all of them (`Document::apply`). VALUE is read as a TOML value (`0.3`,
//! `[5, 5]`, `true`, `"text"`); a bare word that is not TOML is taken as a string. A scalar
//! set on a list-valued key sets every element (`control.omega=5` → `[5, 5]`).

use crate::error::OverrideError;
use toml_edit::{Array, InlineTable, Item, TableLike, Value};

/// One `KEY=VALUE` override, with the label its errors are reported under.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Key path, e.g. `arm.links[1].ei`.
    pub key: String,
    /// The value as TOML text (a bare word that is not TOML is a string).
    pub value: String,
    /// Where it came from, e.g. `--set arm.links[1].ei=0.3` or `--integrator exact`.
    pub label: String,
}

impl Override {
    /// Parse a `KEY=VALUE` argument of `--set` (label `--set KEY=VALUE`).
    pub fn parse(set: &str) -> Result<Override, OverrideError> {
        let (k, v) = set
            .split_once('=')
            .ok_or_else(|| OverrideError::NotKeyValue(set.to_string()))?;
        let key = k.trim().to_string();
        parse_path(&key)?;
        Ok(Override {
            key,
            value: v.trim().to_string(),
            label: format!("--set {set}"),
        })
    }

    /// An override from another source (a command-line flag, a workbench command).
    pub fn new(key: &str, value: impl Into<String>, label: impl Into<String>) -> Override {
        Override {
            key: key.to_string(),
            value: value.into(),
            label: label.into(),
        }
    }
}

enum Seg {
    Key(String),
    Index(usize),
}

fn parse_path(path: &str) -> Result<Vec<Seg>, OverrideError> {
    let bad = |m: String| OverrideError::BadPath(m);
    let mut segs = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            return Err(bad(format!("empty key in '{path}'")));
        }
        segs.push(Seg::Key(name.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let close = r
                .find(']')
                .ok_or_else(|| bad(format!("unclosed '[' in '{path}'")))?;
            let idx = r[..close].parse::<usize>().map_err(|_| {
                bad(format!(
                    "index '{}' in '{path}' is not a number",
                    &r[..close]
                ))
            })?;
            segs.push(Seg::Index(idx));
            rest = &r[close + 1..];
        }
        if !rest.is_empty() {
            return Err(bad(format!("unexpected '{rest}' in '{path}'")));
        }
    }
    Ok(segs)
}

/// VALUE as a TOML value; text that is not one TOML value is a string.
fn parse_value(value: &str) -> Value {
    let parsed = format!("v = {value}").parse::<toml_edit::DocumentMut>();
    let mut v = match parsed.ok().and_then(|mut d| d.remove("v")) {
        Some(Item::Value(v)) => v,
        _ => Value::from(value),
    };
    v.decor_mut().clear();
    v
}

/// Set `o.key` to `o.value` inside a scenario document, creating missing tables (so a
/// controller or a simulation can be added to a scenario that has none). Everything else
/// in the document (comments, order, the text of other numbers) is kept, and the value
/// replaced keeps its place and its trailing comment.
pub fn apply_override(root: &mut toml_edit::Table, o: &Override) -> Result<(), OverrideError> {
    let segs = parse_path(&o.key)?;
    let new = parse_value(&o.value);
    set_in(root, false, &segs, &o.key, new)
}

/// Set the path `segs` (starting with a key) below a table (`inline`: an inline table,
/// whose new children must be inline too).
fn set_in(
    t: &mut dyn TableLike,
    inline: bool,
    segs: &[Seg],
    path: &str,
    new: Value,
) -> Result<(), OverrideError> {
    let Some(Seg::Key(k)) = segs.first() else {
        return Err(OverrideError::BadPath(format!(
            "'{path}' starts with an index"
        )));
    };
    let rest = &segs[1..];
    if t.get(k).is_none_or(Item::is_none) {
        let fresh = match rest.first() {
            None => {
                t.insert(k, Item::Value(new));
                return Ok(());
            }
            Some(Seg::Index(_)) => Item::Value(Value::Array(Array::new())),
            Some(Seg::Key(_)) if inline => Item::Value(Value::InlineTable(InlineTable::new())),
            Some(Seg::Key(_)) => Item::Table(toml_edit::Table::new()),
        };
        t.insert(k, fresh);
    }
    let Some(item) = t.get_mut(k) else {
        // Not reached: the key was inserted above.
        return Err(OverrideError::BadPath(format!("'{path}' cannot be set")));
    };
    if rest.is_empty() {
        set_item(item, new);
        return Ok(());
    }
    descend_item(item, k, rest, path, new)
}

/// Follow `rest` (not empty) below the item of the key `step`.
fn descend_item(
    item: &mut Item,
    step: &str,
    rest: &[Seg],
    path: &str,
    new: Value,
) -> Result<(), OverrideError> {
    let n = match &rest[0] {
        Seg::Key(_) => {
            return match item {
                Item::Value(Value::InlineTable(t)) => set_in(t, true, rest, path, new),
                Item::Table(t) => set_in(t, false, rest, path, new),
                _ => Err(OverrideError::NotATable {
                    step: step.to_string(),
                }),
            };
        }
        Seg::Index(n) => *n,
    };
    if let Item::Value(v) = item {
        return descend_value(v, step, rest, path, new);
    }
    let Item::ArrayOfTables(aot) = item else {
        return Err(OverrideError::NotAList { index: n });
    };
    let len = aot.len();
    if n >= len {
        return Err(OverrideError::IndexOutOfRange { index: n, len });
    }
    if rest.len() > 1 {
        return match aot.get_mut(n) {
            Some(table) => after_index(table, step, &rest[1..], path, new),
            None => Err(OverrideError::IndexOutOfRange { index: n, len }),
        };
    }
    // A whole `[[table]]` replaced: it stays a table when the value is one, else the
    // array becomes an inline array.
    if let Value::InlineTable(it) = new {
        aot.replace(n, it.into_table());
        return Ok(());
    }
    let mut arr = std::mem::take(aot).into_array();
    if let Some(v) = arr.get_mut(n) {
        set_value(v, new);
    }
    *item = Item::Value(Value::Array(arr));
    Ok(())
}

/// Continue below the table at an index of an array of tables.
fn after_index(
    table: &mut toml_edit::Table,
    step: &str,
    rest: &[Seg],
    path: &str,
    new: Value,
) -> Result<(), OverrideError> {
    match rest.first() {
        Some(Seg::Key(_)) => set_in(table, false, rest, path, new),
        Some(Seg::Index(n)) => Err(OverrideError::NotAList { index: *n }),
        None => Err(OverrideError::NotATable {
            step: step.to_string(),
        }),
    }
}

/// Follow `rest` (not empty) below a value (inside an inline array or table).
fn descend_value(
    v: &mut Value,
    step: &str,
    rest: &[Seg],
    path: &str,
    new: Value,
) -> Result<(), OverrideError> {
    match &rest[0] {
        Seg::Index(n) => {
            let arr = v
                .as_array_mut()
                .ok_or(OverrideError::NotAList { index: *n })?;
            let len = arr.len();
            let item = arr
                .get_mut(*n)
                .ok_or(OverrideError::IndexOutOfRange { index: *n, len })?;
            if rest.len() == 1 {
                set_value(item, new);
                Ok(())
            } else {
                descend_value(item, step, &rest[1..], path, new)
            }
        }
        Seg::Key(_) => match v.as_inline_table_mut() {
            Some(t) => set_in(t, true, rest, path, new),
            None => Err(OverrideError::NotATable {
                step: step.to_string(),
            }),
        },
    }
}

/// Replace an item: a value in place (see [`set_value`]); a `[table]` given an inline
/// table stays a `[table]` where it was.
fn set_item(item: &mut Item, new: Value) {
    match (item, new) {
        (Item::Value(v), new) => set_value(v, new),
        (Item::Table(t), Value::InlineTable(it)) => {
            let mut table = it.into_table();
            *table.decor_mut() = t.decor().clone();
            table.set_position(t.position());
            *t = table;
        }
        (item, new) => *item = Item::Value(new),
    }
}

/// Replace `slot`, keeping its surrounding whitespace and comment; a scalar number
/// assigned to a list of numbers fills the list.
fn set_value(slot: &mut Value, mut new: Value) {
    let is_number = |v: &Value| matches!(v, Value::Float(_) | Value::Integer(_));
    if let Value::Array(arr) = slot
        && is_number(&new)
        && !arr.is_empty()
        && arr.iter().all(is_number)
    {
        for v in arr.iter_mut() {
            let decor = v.decor().clone();
            *v = new.clone();
            *v.decor_mut() = decor;
        }
        return;
    }
    *new.decor_mut() = slot.decor().clone();
    *slot = new;
}
