//! `--set KEY=VALUE` overrides (and workbench edits): change values of a scenario document
//! by their key paths; the document is resolved once after all of them (`Document::apply`). VALUE is read as a TOML value (`0.3`,
//! `[5, 5]`, `true`, `"text"`); a bare word that is not TOML is taken as a string. A scalar
//! set on a list-valued key sets every element (`control.omega=5` → `[5, 5]`).

use crate::error::OverrideError;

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

fn parse_value(value: &str) -> toml::Value {
    match toml::from_str::<toml::Table>(&format!("v = {value}")) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(value.to_string())),
        Err(_) => toml::Value::String(value.to_string()),
    }
}

/// Set `o.key` to `o.value` inside a TOML document, creating missing tables (so a
/// controller or a simulation can be added to a scenario that has none).
pub fn apply_override(root: &mut toml::Table, o: &Override) -> Result<(), OverrideError> {
    let segs = parse_path(&o.key)?;
    let new = parse_value(&o.value);
    let mut cur: &mut toml::Table = root;
    let mut i = 0;
    loop {
        let Seg::Key(k) = &segs[i] else {
            return Err(OverrideError::BadPath(format!(
                "'{}' starts with an index",
                o.key
            )));
        };
        let last = i + 1 == segs.len();
        if last {
            let slot = cur.entry(k.clone()).or_insert(toml::Value::Boolean(false));
            set_value(slot, new);
            return Ok(());
        }
        let next_is_index = matches!(segs.get(i + 1), Some(Seg::Index(_)));
        let mut slot = cur.entry(k.clone()).or_insert_with(|| {
            if next_is_index {
                toml::Value::Array(Vec::new())
            } else {
                toml::Value::Table(Default::default())
            }
        });
        i += 1;
        // Indices below this key.
        while let Some(Seg::Index(n)) = segs.get(i) {
            let arr = slot
                .as_array_mut()
                .ok_or(OverrideError::NotAList { index: *n })?;
            let len = arr.len();
            let item = arr
                .get_mut(*n)
                .ok_or(OverrideError::IndexOutOfRange { index: *n, len })?;
            i += 1;
            if i == segs.len() {
                set_value(item, new);
                return Ok(());
            }
            slot = item;
        }
        cur = slot
            .as_table_mut()
            .ok_or_else(|| OverrideError::NotATable { step: k.clone() })?;
    }
}

/// Replace `slot`; a scalar number assigned to a list of numbers fills the list.
fn set_value(slot: &mut toml::Value, new: toml::Value) {
    let is_number = matches!(new, toml::Value::Float(_) | toml::Value::Integer(_));
    if let (toml::Value::Array(arr), true) = (&mut *slot, is_number)
        && !arr.is_empty()
        && arr
            .iter()
            .all(|v| matches!(v, toml::Value::Float(_) | toml::Value::Integer(_)))
    {
        for v in arr.iter_mut() {
            *v = new.clone();
        }
        return;
    }
    *slot = new;
}
