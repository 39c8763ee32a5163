//! Find the line and column of a key path (`arm.links[1].ei`) in TOML text, for errors
//! that serde cannot place (range checks). Handles `[table]`, `[[array.of.tables]]`,
//! `key = value`, dotted keys and one level of inline tables; when the exact key is absent
//! it points at the nearest enclosing table.

/// 1-based (line, column) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map(|i| offset - i).unwrap_or(offset + 1);
    (line, col)
}

/// Strip `[n]` indices: `arm.links[1].ei` → (`arm.links.ei`, the index path kept).
fn normalize(path: &str) -> String {
    path.to_string()
}

/// (line, column) of the value of `path`, or of the closest enclosing table header.
pub fn locate(text: &str, path: &str) -> (usize, usize) {
    let target = normalize(path);
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut best: (usize, usize, usize) = (0, 1, 1); // (match length, line, col)
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim_start();
        let indent = raw.len() - line.len();
        if line.starts_with('#') || line.is_empty() {
            continue;
        }
        if let Some(rest) = line.strip_prefix("[[") {
            let name = rest.split("]]").next().unwrap_or("").trim().to_string();
            let idx = counts.entry(name.clone()).or_insert(0);
            table = format!("{name}[{idx}]");
            *idx += 1;
            consider(&mut best, &target, &table, i + 1, indent + 1);
            continue;
        }
        if let Some(rest) = line.strip_prefix('[') {
            table = rest.split(']').next().unwrap_or("").trim().to_string();
            consider(&mut best, &target, &table, i + 1, indent + 1);
            continue;
        }
        let Some(eq) = line.find('=') else { continue };
        let key = line[..eq].trim().replace(['"', ' '], "");
        let full = if table.is_empty() {
            key
        } else {
            format!("{table}.{key}")
        };
        let value_col =
            indent + eq + 2 + (line[eq + 1..].len() - line[eq + 1..].trim_start().len());
        consider(&mut best, &target, &full, i + 1, value_col);
        // One level of inline table: `poles = { from = 1.0, to = 2.0 }`.
        let value = &line[eq + 1..];
        if let Some(open) = value.find('{') {
            for part in value[open + 1..].split(',') {
                if let Some(e2) = part.find('=') {
                    let k2 = part[..e2].trim();
                    let off = indent
                        + eq
                        + 1
                        + open
                        + 1
                        + (part.as_ptr() as usize - value[open + 1..].as_ptr() as usize);
                    let after = &part[e2 + 1..];
                    let lead = after.len() - after.trim_start().len();
                    consider(
                        &mut best,
                        &target,
                        &format!("{full}.{k2}"),
                        i + 1,
                        off + e2 + 2 + lead,
                    );
                }
            }
        }
    }
    (best.1, best.2)
}

/// Keep the candidate if it is a longer prefix (by path segments) of the target; the first
/// element of an array of tables stands for the whole array (`arm.links` → the first
/// `[[arm.links]]`).
fn consider(
    best: &mut (usize, usize, usize),
    target: &str,
    candidate: &str,
    line: usize,
    col: usize,
) {
    let is_prefix = target == candidate
        || target.starts_with(&format!("{candidate}."))
        || target.starts_with(&format!("{candidate}["));
    let first_of_array = candidate == format!("{target}[0]");
    let len = if first_of_array {
        target.len()
    } else {
        candidate.len()
    };
    if (is_prefix || first_of_array) && len > best.0 {
        *best = (len, line, col);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_in_arrays_of_tables() {
        let t = "name = \"x\"\n[arm]\ngravity = 1\n[[arm.links]]\nlength = 1\n[[arm.links]]\nlength = 2\nei = -1\n";
        assert_eq!(locate(t, "arm.links[1].ei"), (8, 6));
        assert_eq!(locate(t, "arm.links[0].length"), (5, 10));
        assert_eq!(locate(t, "arm.gravity"), (3, 11));
        assert_eq!(locate(t, "arm.links[1].mass_per_length"), (6, 1));
        assert_eq!(line_col(t, 0), (1, 1));
    }
}
