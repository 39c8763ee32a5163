//! Terminal-free plot geometry: "nice" axis ticks in 1-2-5 steps with compact labels, the
//! min/max envelope of a sampled signal per pixel column (through a min/max pyramid, so a
//! frame costs O(columns · log N) whatever the number of samples), and the per-cell
//! deduplication of a point cloud (a 10⁵-point root locus keeps one point per grid cell).
//!
//! Everything here is a pure function of its input: no input (non-finite, empty, reversed,
//! zero-width) panics.

/// Axis ticks: the tick values in 1-2-5 steps inside `[lo, hi]` and their labels.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// Lower end of the axis (data units).
    pub lo: f64,
    /// Upper end of the axis (data units), > `lo`.
    pub hi: f64,
    /// Distance between ticks: 1, 2 or 5 × 10^k.
    pub step: f64,
    /// Tick values, ascending, inside `[lo, hi]`.
    pub values: Vec<f64>,
    /// One label per value: the same number of decimals on the whole axis, a common
    /// exponent (`2.5e6`) when the numbers are large or small, and `offset` subtracted.
    pub labels: Vec<String>,
    /// Subtracted from every value before labelling when the span is tiny against the
    /// values (e.g. 1e-12 around 1e6): the axis reads "+offset"; 0 otherwise.
    pub offset: f64,
}

impl Ticks {
    /// The axis suffix for a nonzero offset (`"+1e6"`), else empty.
    pub fn offset_label(&self) -> String {
        if self.offset == 0.0 {
            String::new()
        } else {
            // Seven significant digits, trailing zeros dropped: "+1e6", "-2.5e-3".
            let s = format!("{:+.6e}", self.offset);
            match s.split_once('e') {
                Some((m, e)) => {
                    let m = m.trim_end_matches('0').trim_end_matches('.');
                    format!("{m}e{e}")
                }
                None => s,
            }
        }
    }

    /// The widest label, in characters.
    pub fn label_width(&self) -> usize {
        self.labels
            .iter()
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(0)
    }
}

/// A finite, ordered, nonempty range from any `[lo, hi]`: non-finite ends are replaced
/// (by the other end ± 1, or by [0, 1]), reversed ends swapped, and a zero or unresolvable
/// span widened around its middle (±5 % of |middle|, or ±1 at zero; at least 10⁻¹² of
/// |middle| so that ticks stay distinct in f64).
pub fn sane_range(lo: f64, hi: f64) -> (f64, f64) {
    let (mut lo, mut hi) = match (lo.is_finite(), hi.is_finite()) {
        (true, true) => (lo.min(hi), lo.max(hi)),
        (true, false) => (lo - 1.0, lo + 1.0),
        (false, true) => (hi - 1.0, hi + 1.0),
        (false, false) => (0.0, 1.0),
    };
    let mid = 0.5 * lo + 0.5 * hi;
    let min_span = (mid.abs() * 1e-12).max(1e-300);
    if hi - lo < min_span || !(hi - lo).is_finite() {
        let half = if hi - lo == 0.0 || !(hi - lo).is_finite() {
            if mid == 0.0 { 1.0 } else { 0.05 * mid.abs() }
        } else {
            0.5 * min_span
        };
        lo = mid - half;
        hi = mid + half;
    }
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return (-1.0, 1.0);
    }
    (lo, hi)
}

/// 1, 2 or 5 × 10^k: the candidate steps from `10^e` upwards.
fn step_of(e: i32, k: usize) -> f64 {
    let m = [1.0, 2.0, 5.0][k % 3];
    m * 10f64.powi(e + (k / 3) as i32)
}

/// Ticks for `[lo, hi]` with at most `max_ticks` values (at least 2 are asked for): the
/// smallest 1-2-5 step that gives no more than that many ticks inside the range.
pub fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> Ticks {
    let (lo, hi) = sane_range(lo, hi);
    let max_ticks = max_ticks.max(2);
    let span = hi - lo;
    let e0 = (span / max_ticks as f64).log10().floor() as i32 - 1;
    let count = |step: f64| (hi / step).floor() - (lo / step).ceil() + 1.0;
    let mut step = step_of(e0, 0);
    for k in 0..60 {
        step = step_of(e0, k);
        if step.is_finite() && count(step) <= max_ticks as f64 {
            break;
        }
    }
    let (k0, k1) = ((lo / step).ceil(), (hi / step).floor());
    let values: Vec<f64> = if k1 >= k0 && (k1 - k0) < 1e4 {
        (0..=(k1 - k0) as i64)
            .map(|i| {
                let v = (k0 + i as f64) * step;
                if v.abs() < step * 1e-9 { 0.0 } else { v }
            })
            .collect()
    } else {
        Vec::new()
    };
    let big = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let offset = if big / step >= 1e5 {
        let unit = step * 1e3;
        (lo / unit).floor() * unit
    } else {
        0.0
    };
    let labels = labels(&values, step, offset);
    Ticks {
        lo,
        hi,
        step,
        values,
        labels,
        offset,
    }
}

/// Labels of `values` (a step `step` apart) with `offset` subtracted: fixed decimals
/// from the step, or a common exponent when the largest |value| is ≥ 10⁶ or < 10⁻³.
pub fn labels(values: &[f64], step: f64, offset: f64) -> Vec<String> {
    let shown: Vec<f64> = values.iter().map(|v| v - offset).collect();
    let big = shown.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let e_step = step.abs().log10().floor() as i32;
    let e_step = if step.is_finite() && step > 0.0 {
        e_step
    } else {
        0
    };
    if big > 0.0 && !(1e-3..1e6).contains(&big) {
        let e = big.log10().floor() as i32;
        let d = (e - e_step).max(0) as usize;
        let scale = 10f64.powi(e);
        shown
            .iter()
            .map(|v| {
                if *v == 0.0 {
                    "0".to_string()
                } else {
                    format!("{:.d$}e{e}", v / scale)
                }
            })
            .collect()
    } else {
        let d = (-e_step).max(0) as usize;
        shown
            .iter()
            .map(|v| {
                let s = format!("{v:.d$}");
                // "-0.0" reads as a sign error.
                if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
                    s[1..].to_string()
                } else {
                    s
                }
            })
            .collect()
    }
}

/// The pixel column of `t` on an axis `[x0, x1]` of `cols` columns: ⌊(t − x0)/(x1 − x0) ·
/// cols⌋, with `t == x1` in the last column; `None` outside the axis. The envelope assigns
/// samples to columns by this rule.
pub fn column_of(t: f64, x0: f64, x1: f64, cols: usize) -> Option<usize> {
    if cols == 0 || !(x0..=x1).contains(&t) || x1 <= x0 {
        return None;
    }
    let c = ((t - x0) / (x1 - x0) * cols as f64).floor();
    Some((c.max(0.0) as usize).min(cols - 1))
}

/// The samples of one pixel column: the extreme values, and the first and last sample (to
/// join neighbouring columns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Smallest value (NaN samples ignored).
    pub min: f64,
    /// Largest value (NaN samples ignored).
    pub max: f64,
    /// Value of the first sample in the column.
    pub first: f64,
    /// Value of the last sample in the column.
    pub last: f64,
}

/// Samples per block of the pyramid's first level.
const BLOCK: usize = 8;

/// A signal with its min/max pyramid: any index range's extremes in O(log N).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MinMax {
    /// The samples.
    pub values: Vec<f64>,
    /// levels[0]: (min, max) of blocks of [`BLOCK`] samples; levels[k + 1]: of pairs of
    /// levels[k].
    levels: Vec<Vec<(f64, f64)>>,
}

fn join(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0.min(b.0), a.1.max(b.1))
}

impl MinMax {
    /// The pyramid of `values` (O(N) time, N/4 extra values of memory).
    pub fn new(values: Vec<f64>) -> MinMax {
        let first: Vec<(f64, f64)> = values
            .chunks_exact(BLOCK)
            .map(|c| {
                c.iter()
                    .fold((f64::NAN, f64::NAN), |a, v| join(a, (*v, *v)))
            })
            .collect();
        let mut levels = vec![first];
        while let Some(last) = levels.last() {
            if last.len() < 2 {
                break;
            }
            let next: Vec<(f64, f64)> = last.chunks_exact(2).map(|p| join(p[0], p[1])).collect();
            levels.push(next);
        }
        MinMax { values, levels }
    }

    /// (min, max) of the samples `lo..hi` (NaN ignored; `None` for an empty range or
    /// all-NaN samples).
    pub fn range(&self, lo: usize, hi: usize) -> Option<(f64, f64)> {
        let hi = hi.min(self.values.len());
        if lo >= hi {
            return None;
        }
        let mut acc = (f64::NAN, f64::NAN);
        let raw = |acc: &mut (f64, f64), a: usize, b: usize| {
            for v in self.values.get(a..b).unwrap_or(&[]) {
                *acc = join(*acc, (*v, *v));
            }
        };
        let (b0, b1) = (lo.div_ceil(BLOCK), hi / BLOCK);
        if b0 >= b1 {
            raw(&mut acc, lo, hi);
        } else {
            raw(&mut acc, lo, b0 * BLOCK);
            raw(&mut acc, b1 * BLOCK, hi);
            let (mut l, mut r) = (b0, b1);
            for level in &self.levels {
                if l >= r {
                    break;
                }
                if l % 2 == 1 {
                    if let Some(x) = level.get(l) {
                        acc = join(acc, *x);
                    }
                    l += 1;
                }
                if r % 2 == 1 {
                    r -= 1;
                    if let Some(x) = level.get(r) {
                        acc = join(acc, *x);
                    }
                }
                l /= 2;
                r /= 2;
            }
        }
        (!acc.0.is_nan()).then_some(acc)
    }
}

/// The envelope of a signal sampled at nondecreasing times `t` over the axis `[x0, x1]`
/// of `cols` pixel columns: per column, the [`Span`] of the samples [`column_of`] assigns
/// to it (`None` for a column without samples). O(cols · log N).
pub fn envelope(t: &[f64], y: &MinMax, x0: f64, x1: f64, cols: usize) -> Vec<Option<Span>> {
    let n = t.len().min(y.values.len());
    let t = &t[..n];
    // Index of the first sample in column >= c (samples before x0 count as column "-1").
    let start = |c: usize| {
        t.partition_point(|&s| {
            if s.is_nan() || s < x0 {
                return true;
            }
            match column_of(s, x0, x1, cols) {
                Some(k) => k < c,
                None => s < x0,
            }
        })
    };
    let end = t.partition_point(|&s| s <= x1 || s.is_nan());
    let mut bounds: Vec<usize> = (0..cols).map(start).collect();
    bounds.push(end);
    (0..cols)
        .map(|c| {
            let (lo, hi) = (bounds[c], bounds[c + 1].max(bounds[c]));
            let (min, max) = y.range(lo, hi)?;
            Some(Span {
                min,
                max,
                first: y.values[lo],
                last: y.values[hi - 1],
            })
        })
        .collect()
}

/// The points of `pts` kept one per cell of an `nx` × `ny` grid over `[x0, x1] × [y0,
/// y1]` (the first point of each cell, in order); points outside the grid or not finite
/// are dropped.
pub fn dedup_cells(
    pts: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (nx, ny): (usize, usize),
) -> Vec<(f64, f64)> {
    let mut seen = std::collections::HashSet::new();
    pts.iter()
        .filter(
            |(x, y)| match (column_of(*x, x0, x1, nx), column_of(*y, y0, y1, ny)) {
                (Some(i), Some(j)) => seen.insert((i, j)),
                _ => false,
            },
        )
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps_ok(t: &Ticks) {
        let m = t.step / 10f64.powf(t.step.log10().floor());
        assert!(
            [1.0, 2.0, 5.0].iter().any(|c| (m - c).abs() < 1e-9),
            "step {} is not 1-2-5",
            t.step
        );
        for v in &t.values {
            assert!(*v >= t.lo - 1e-9 * t.step && *v <= t.hi + 1e-9 * t.step);
        }
        assert_eq!(t.values.len(), t.labels.len());
    }

    #[test]
    fn crossing_zero_has_zero_as_a_tick() {
        let t = nice_ticks(-1.244473, 0.05906165, 7);
        steps_ok(&t);
        assert_eq!(t.step, 0.2);
        assert!(t.values.contains(&0.0));
        assert_eq!(t.labels.first().map(String::as_str), Some("-1.2"));
        assert!(
            t.labels
                .iter()
                .all(|l| l.split('.').nth(1).map(str::len) == Some(1))
        );
    }

    #[test]
    fn unit_range_in_tenths() {
        let t = nice_ticks(0.0, 1.0, 11);
        assert_eq!(t.step, 0.1);
        assert_eq!(t.values.len(), 11);
        assert_eq!(t.labels[3], "0.3");
        assert!(t.values.len() <= 11);
    }

    #[test]
    fn huge_and_tiny_spans_use_an_exponent() {
        let t = nice_ticks(0.0, 8.13e10, 5);
        steps_ok(&t);
        assert_eq!(t.step, 2e10);
        assert_eq!(t.labels, ["0", "2e10", "4e10", "6e10", "8e10"]);
        let t = nice_ticks(1e-9, 5e-9, 5);
        steps_ok(&t);
        assert_eq!(t.labels, ["1e-9", "2e-9", "3e-9", "4e-9", "5e-9"]);
    }

    #[test]
    fn tiny_span_around_a_large_value_has_an_offset() {
        // 1e-12 around 1e6 is below f64's resolution there: one point, widened.
        let t = nice_ticks(1e6 - 1e-12, 1e6 + 1e-12, 5);
        steps_ok(&t);
        assert!(t.values.len() >= 2 && t.lo < 1e6 && t.hi > 1e6, "{t:?}");
        let t = nice_ticks(1e6, 1e6 + 1e-5, 5);
        steps_ok(&t);
        assert!(t.values.len() >= 2, "{t:?}");
        assert!(t.offset != 0.0);
        assert_eq!(t.offset_label(), "+1e6");
        assert!(t.label_width() <= 12, "{t:?}");
        // Distinct labels for distinct values.
        let mut l = t.labels.clone();
        l.dedup();
        assert_eq!(l.len(), t.labels.len(), "{t:?}");
    }

    #[test]
    fn one_point_and_non_finite_input_do_not_panic() {
        for (lo, hi) in [
            (5.0, 5.0),
            (0.0, 0.0),
            (f64::NAN, 1.0),
            (f64::NAN, f64::NAN),
            (f64::NEG_INFINITY, f64::INFINITY),
            (3.0, -3.0),
            (-f64::MAX, f64::MAX),
            (1e-300, 1e-300),
        ] {
            let t = nice_ticks(lo, hi, 5);
            assert!(
                t.lo.is_finite() && t.hi.is_finite() && t.hi > t.lo,
                "{lo} {hi}"
            );
            assert!(t.values.len() <= 5, "{lo} {hi}: {t:?}");
            steps_ok(&t);
        }
        let t = nice_ticks(5.0, 5.0, 5);
        assert!(t.values.contains(&5.0));
        let t = nice_ticks(3.0, -3.0, 7);
        assert_eq!(t.values, [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn pyramid_range_equals_a_scan() {
        let v: Vec<f64> = (0..1000).map(|i| ((i * 37 % 101) as f64).sin()).collect();
        let m = MinMax::new(v.clone());
        for (lo, hi) in [
            (0, 1000),
            (3, 4),
            (7, 9),
            (8, 16),
            (5, 999),
            (123, 777),
            (0, 0),
        ] {
            let naive = v[lo..hi].iter().fold(None, |a: Option<(f64, f64)>, x| {
                Some(a.map_or((*x, *x), |(p, q)| (p.min(*x), q.max(*x))))
            });
            assert_eq!(m.range(lo, hi), naive, "{lo}..{hi}");
        }
    }
}
