//! Numbers fitted to a column's width for the workbench's tables: fewer significant digits
//! in fixed notation or with an exponent rather than a cut number (`8.1308e10`). The
//! CLI's and CSV's formats ([`super::fmt_num`], [`super::fmt_exact`]) are not changed.

use super::fmt_num;

/// The most precise text of `x` in at most `width` characters, for a column too narrow
/// for [`fmt_num`]: [`fmt_num`] when it fits, else fewer significant digits in fixed
/// notation or with an exponent (`8.1308e10`, `-3.46e-4`), never a cut number. `None` when
/// not even one significant digit fits. Zero is `0.0` (or `0`), NaN and infinities as in
/// [`fmt_num`].
pub fn fmt_fit(x: f64, width: usize) -> Option<String> {
    let full = fmt_num(x);
    if full.chars().count() <= width {
        return Some(full);
    }
    if x == 0.0 {
        return (width >= 1).then(|| "0".into());
    }
    if !x.is_finite() {
        return None;
    }
    let mut best: Option<(i32, String)> = None;
    for (sig, s) in fit_candidates(x) {
        if s.len() <= width && best.as_ref().is_none_or(|(b, _)| sig > *b) {
            best = Some((sig, s));
        }
    }
    best.map(|(_, s)| s)
}

/// The width [`fmt_fit`] needs to show `x` with `sig` significant digits, counted without
/// formatting (a column measures many cells); a caller holding [`fmt_num`]'s text takes
/// the smaller of the two (zero and non-finite numbers: [`fmt_num`]'s width).
pub fn fit_width(x: f64, sig: i32) -> usize {
    if x == 0.0 || !x.is_finite() {
        return fmt_num(x).len();
    }
    let sig = sig.clamp(1, 7);
    let a = x.abs();
    let e = a.log10().floor() as i32;
    let sign = usize::from(x < 0.0);
    let digits = |n: i32| {
        let k = n.unsigned_abs();
        usize::from(n < 0)
            + if k < 10 {
                1
            } else if k < 100 {
                2
            } else {
                3
            }
    };
    // Scientific: d.ddd e E.
    let m = (sig - 1) as usize;
    let sci = sign + 1 + if m > 0 { 1 + m } else { 0 } + 1 + digits(e);
    // Fixed (below 1e7): the integer digits and enough decimals for `sig` digits.
    let fixed = (a < 1e7).then(|| {
        let d = (sig - e - 1).max(0) as usize;
        sign + (e + 1).max(1) as usize + if d > 0 { 1 + d } else { 0 }
    });
    fixed.map_or(sci, |f| f.min(sci))
}

/// Texts of a finite nonzero `x` with their significant digits: fixed notation (below
/// 1e7, so that no trailing zero pretends to be a digit) and with an exponent, 1 to 7 digits.
fn fit_candidates(x: f64) -> Vec<(i32, String)> {
    let a = x.abs();
    let e = a.log10().floor() as i32;
    let mut out = Vec::with_capacity(16);
    if a < 1e7 {
        for d in 0..=10i32 {
            let sig = (e + 1 + d).min(7);
            if sig >= 1 {
                out.push((sig, format!("{x:.prec$}", prec = d as usize)));
            }
            if sig >= 7 {
                break;
            }
        }
    }
    for m in 0..=6usize {
        out.push((m as i32 + 1, format!("{x:.m$e}")));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_numbers_keep_their_exponent() {
        assert_eq!(fmt_fit(8.130788e10, 20).as_deref(), Some("8.130788e10"));
        assert_eq!(fmt_fit(8.130788e10, 9).as_deref(), Some("8.1308e10"));
        assert_eq!(fmt_fit(-0.0003458933, 9).as_deref(), Some("-3.459e-4"));
        assert_eq!(fmt_fit(-112561.3, 7).as_deref(), Some("-112561"));
        assert_eq!(fmt_fit(2415.455, 6).as_deref(), Some("2415.5"));
        assert_eq!(fmt_fit(0.0, 2).as_deref(), Some("0"));
        assert_eq!(fmt_fit(8.1e10, 3), None);
        assert_eq!(fit_width(8.130788e10, 4), "8.131e10".len());
        // Every fitted text reads back to x within its own last digit, and fits.
        let mut x = 1.234567e-9_f64;
        while x < 1e12 {
            for v in [x, -x] {
                for w in 1..16 {
                    if let Some(s) = fmt_fit(v, w) {
                        assert!(s.len() <= w, "{s} wider than {w}");
                        let back: f64 = s.parse().unwrap_or(f64::NAN);
                        assert!(back.is_finite(), "{s} does not read back");
                        assert!((back - v).abs() <= 0.51 * v.abs(), "{v} as {s}");
                        assert_eq!(back < 0.0, v < 0.0, "{v} as {s}");
                        if w >= 9 {
                            assert!((back - v).abs() <= 5e-4 * v.abs(), "{v} as {s}");
                        }
                    }
                }
            }
            x *= 13.7;
        }
    }
}
