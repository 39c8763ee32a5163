//! `--set KEY=VALUE` overrides (and workbench edits): change one value of a scenario by its
//! key path, then re-validate the whole scenario. VALUE is read as a TOML value (`0.3`,
//! `[5, 5]`, `true`, `"text"`); a bare word that is not TOML is taken as a string. A scalar
//! set on a list-valued key sets every element (`control.omega=5` → `[5, 5]`).

use super::types::Scenario;
use crate::error::ScenarioError;

enum Seg {
    Key(String),
    Index(usize),
}

fn parse_path(path: &str) -> Result<Vec<Seg>, String> {
    let mut segs = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            return Err(format!("empty key in path '{path}'"));
        }
        segs.push(Seg::Key(name.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let close = r
                .find(']')
                .ok_or_else(|| format!("unclosed '[' in '{path}'"))?;
            let idx = r[..close]
                .parse::<usize>()
                .map_err(|_| format!("index '{}' in '{path}' is not a number", &r[..close]))?;
            segs.push(Seg::Index(idx));
            rest = &r[close + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("unexpected '{rest}' in '{path}'"));
        }
    }
    Ok(segs)
}

/// Split `KEY=VALUE`.
pub fn parse_set(set: &str) -> Result<(String, String), String> {
    let (k, v) = set
        .split_once('=')
        .ok_or_else(|| format!("'{set}' is not KEY=VALUE"))?;
    Ok((k.trim().to_string(), v.trim().to_string()))
}

fn parse_value(value: &str) -> toml::Value {
    match toml::from_str::<toml::Table>(&format!("v = {value}")) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(value.to_string())),
        Err(_) => toml::Value::String(value.to_string()),
    }
}

/// Set `path` to `value` inside a TOML value tree, creating missing tables.
pub fn apply_set(root: &mut toml::Value, path: &str, value: &str) -> Result<(), String> {
    let segs = parse_path(path)?;
    let mut cur = root;
    for (i, seg) in segs.iter().enumerate() {
        let last = i + 1 == segs.len();
        cur = match seg {
            Seg::Key(k) => {
                let table = cur.as_table_mut().ok_or_else(|| {
                    format!("'{path}': '{k}' is inside a value that is not a table")
                })?;
                if last {
                    let new = parse_value(value);
                    let slot = table
                        .entry(k.clone())
                        .or_insert(toml::Value::Boolean(false));
                    set_value(slot, new);
                    return Ok(());
                }
                let next_is_index = matches!(segs.get(i + 1), Some(Seg::Index(_)));
                table.entry(k.clone()).or_insert_with(|| {
                    if next_is_index {
                        toml::Value::Array(Vec::new())
                    } else {
                        toml::Value::Table(Default::default())
                    }
                })
            }
            Seg::Index(n) => {
                let arr = cur.as_array_mut().ok_or_else(|| {
                    format!("'{path}': index [{n}] on a value that is not a list")
                })?;
                let len = arr.len();
                let slot = arr.get_mut(*n).ok_or_else(|| {
                    format!("'{path}': index [{n}] out of range (the list has {len})")
                })?;
                if last {
                    set_value(slot, parse_value(value));
                    return Ok(());
                }
                slot
            }
        };
    }
    Ok(())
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

/// Apply one `KEY=VALUE` to a scenario and validate the result; errors name `--set …`.
pub(super) fn apply_set_str(s: &Scenario, set: &str) -> Result<Scenario, ScenarioError> {
    let origin = format!("--set {set}");
    let fail = |key: &str, message: String| ScenarioError {
        origin: origin.clone(),
        line: 0,
        column: 0,
        key: key.to_string(),
        message,
    };
    let (key, value) = parse_set(set).map_err(|m| fail("(set)", m))?;
    // Serialize through text so that integers and floats keep their TOML types.
    let mut tree: toml::Value =
        toml::from_str(&s.to_toml_string()).map_err(|e| fail(&key, format!("internal: {e}")))?;
    apply_set(&mut tree, &key, &value).map_err(|m| fail(&key, m))?;
    let text = toml::to_string(&tree).map_err(|e| fail(&key, e.to_string()))?;
    Scenario::from_toml_str(&text, &origin).map_err(|mut e| {
        e.line = 0;
        e.column = 0;
        if e.key == "(file)" {
            e.key = key.clone();
        }
        e
    })
}

/// Set a numeric controller setting in place, without the TOML round trip of
/// [`apply_set_str`] (the fast path of parameter sweeps): `control.omega` and `control.zeta`
/// (a scalar sets both elements, `[i]` one; each must be positive) and
/// `control.design_theta2` [deg] (finite). Ok(false) for any other key, which the caller
/// sets through the general path; the scenario is unchanged on error.
pub(super) fn set_control_number(
    s: &mut Scenario,
    key: &str,
    v: f64,
) -> Result<bool, ScenarioError> {
    let Some(rest) = key.strip_prefix("control.") else {
        return Ok(false);
    };
    let (name, index) = match rest.split_once('[') {
        Some((n, i)) => match i.strip_suffix(']').and_then(|i| i.parse::<usize>().ok()) {
            Some(i) => (n, Some(i)),
            None => return Ok(false),
        },
        None => (rest, None),
    };
    if !matches!(name, "omega" | "zeta" | "design_theta2") {
        return Ok(false);
    }
    let Some(c) = s.control.as_mut() else {
        return Ok(false);
    };
    let fail = |message: String| ScenarioError {
        origin: format!("--set {key}={v:?}"),
        line: 0,
        column: 0,
        key: key.to_string(),
        message,
    };
    if name == "design_theta2" {
        if index.is_some() {
            return Ok(false);
        }
        if !v.is_finite() {
            return Err(fail(format!("must be finite (got {v})")));
        }
        c.design_theta2 = Some(v);
        return Ok(true);
    }
    let list = if name == "omega" {
        &mut c.omega
    } else {
        &mut c.zeta
    };
    let Some(list) = list.as_mut() else {
        return Ok(false);
    };
    if !(v.is_finite() && v > 0.0) {
        return Err(fail(format!("must be positive (got {v})")));
    }
    match index {
        None => list.iter_mut().for_each(|x| *x = v),
        Some(i) if i < list.len() => list[i] = v,
        Some(_) => return Ok(false),
    }
    Ok(true)
}
