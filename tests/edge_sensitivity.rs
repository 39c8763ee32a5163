//! Issue 11: the finite-difference check of `flexarm sensitivity` against an independent
//! central-difference computation written here: the closed loop A + B K is built with
//! nalgebra from the library's linear model, one gain is perturbed by ±h, the eigenvalues
//! come from nalgebra's own Schur form (after a balancing written here, not the library's
//! Hessenberg-QR), and the differences at h, h/2, h/4 are Richardson-extrapolated twice
//! (error O(h⁶)). The step is chosen here from the eigenvalues alone: the largest h = 2⁻ᵐ·h₀
//! at which the target pole moves by less than 1/50 of its gap and every other pole by less
//! than 1/20 of its distance to the target; of the extrapolations from h, h/2, …, h/64 the one
//! that changes least when the step halves is kept, and that change (the reference's own
//! error bound) must be below 1e-7. On Example 3 (GRG), Fig. 5.1 (SI) and an LQR design, every default entry:
//! the CLI's `fd_re`/`fd_im` and the analytic `re`/`im` agree with this reference to 1e-6
//! relative wherever the entry is well conditioned (`fd_ok`), and every entry of these three
//! designs is.

mod common;
use common::flexarm;

use nalgebra::{Complex, DMatrix};
use serde_json::Value;

type C = Complex<f64>;

/// The loop matrices A, B, K of a scenario (with `--set` overrides) from the library.
fn loop_of(path: &str, sets: &[&str]) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let o = flexarm::cli::overrides(&sets).unwrap();
    let input = flexarm::cli::load(std::path::Path::new(path), &o).unwrap();
    let a = input.arm().unwrap();
    (
        a.linear.a.clone(),
        a.linear.b.clone(),
        a.gains.clone().unwrap(),
    )
}

/// Diagonal similarity D⁻¹ M D by powers of 2 that evens row and column norms (written here
/// so the reference does not share the library's balancing).
fn balanced(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let mut m = m.clone();
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc > rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if f != 1.0 && (cc + rr) < 0.95 * (c + r) {
                changed = true;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    m
}

/// Eigenvalues by nalgebra's Schur decomposition of the balanced matrix.
fn eig(m: &DMatrix<f64>) -> Vec<C> {
    balanced(m).complex_eigenvalues().iter().copied().collect()
}

/// The eigenvalue of `vals` nearest `z` (among the real ones when `real`).
fn nearest(vals: &[C], z: C, real: bool) -> C {
    let tol = 1e-9 * z.norm().max(1.0);
    vals.iter()
        .copied()
        .filter(|v| !real || v.im.abs() <= tol)
        .min_by(|x, y| (x - z).norm().total_cmp(&(y - z).norm()))
        .unwrap()
}

/// Whether, in the perturbed spectrum `moved`, the target pole `lambda` moved by less than
/// gap/50 and every other pole by less than 1/20 of its distance to the target.
fn small_move(base: &[C], moved: &[C], lambda: C, gap: f64) -> bool {
    base.iter().all(|z| {
        let shift = (nearest(moved, *z, false) - *z).norm();
        let d = (*z - lambda).norm();
        if d <= 1e-9 * lambda.norm().max(1.0) {
            shift <= gap / 50.0
        } else {
            shift <= d / 20.0
        }
    })
}

/// The reference derivative ∂λ/∂k[i, j] of the pole nearest `lambda`, with its own error
/// bound (the change of the twice-extrapolated value when the step halves).
fn reference(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    lambda: C,
    i: usize,
    j: usize,
) -> (C, f64) {
    let m0 = a + b * k;
    let base = eig(&m0);
    let lambda = nearest(&base, lambda, false);
    let real = lambda.im == 0.0 || lambda.im.abs() <= 1e-9 * lambda.norm();
    let gap = base
        .iter()
        .filter(|z| (*z - lambda).norm() > 1e-9 * lambda.norm().max(1.0))
        .map(|z| (z - lambda).norm())
        .fold(f64::INFINITY, f64::min);
    let perturbed = |h: f64| {
        let mut kk = k.clone();
        kk[(i, j)] += h;
        eig(&(a + b * &kk))
    };
    // Largest step at which the target moves by < gap/50 and no pole comes near it.
    let mut h = 0.1 * k[(i, j)].abs().max(1e-3);
    for _ in 0..80 {
        let (p, m) = (perturbed(h), perturbed(-h));
        if small_move(&base, &p, lambda, gap) && small_move(&base, &m, lambda, gap) {
            break;
        }
        h /= 2.0;
    }
    let d = |h: f64| {
        let p = nearest(&perturbed(h), lambda, real);
        let m = nearest(&perturbed(-h), lambda, real);
        (p - m) / (2.0 * h)
    };
    // Two Richardson levels: D(h), D(h/2), D(h/4) → O(h⁶).
    let rich = |h: f64| {
        let (d1, d2, d4) = (d(h), d(h / 2.0), d(h / 4.0));
        let r1 = (d2 * 4.0 - d1) / 3.0;
        let r2 = (d4 * 4.0 - d2) / 3.0;
        (r2 * 16.0 - r1) / 15.0
    };
    // Steps h, h/2, …, h/64: keep the extrapolation that changes least when the step halves
    // (larger steps: truncation; smaller: round-off).
    let e: Vec<C> = (0..7).map(|m| rich(h / f64::powi(2.0, m))).collect();
    let (mut v, err) = e
        .windows(2)
        .map(|w| (w[1], (w[0] - w[1]).norm() / w[1].norm().max(1e-300)))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap();
    if real {
        v.im = 0.0;
    }
    (v, err)
}

fn rel(x: C, y: C) -> f64 {
    (x - y).norm() / x.norm().max(y.norm())
}

/// Every default entry of `flexarm sensitivity PATH --format json` (plus `extra` flags)
/// against the reference: returns the number of entries checked.
fn check_all(path: &str, sets: &[&str], extra: &[&str]) -> usize {
    let (a, b, k) = loop_of(path, sets);
    let mut args = vec!["sensitivity", path, "--format", "json"];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    args.extend_from_slice(extra);
    let (code, out, err) = flexarm(&args);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let entries = v["entries"].as_array().unwrap();
    assert!(!entries.is_empty());
    let mut report = String::new();
    for e in entries {
        let f = |key: &str| {
            e[key]
                .as_f64()
                .unwrap_or_else(|| panic!("{key} missing in {e}"))
        };
        let gain = e["gain"].as_str().unwrap();
        let (i, j) = flexarm::design::parse_gain_name(gain).unwrap();
        let lambda = C::new(f("pole_re"), f("pole_im"));
        let analytic = C::new(f("re"), f("im"));
        let fd = C::new(f("fd_re"), f("fd_im"));
        let ok = e["fd_ok"].as_bool().unwrap();
        let (r, r_err) = reference(&a, &b, &k, lambda, i, j);
        let line = format!(
            "pole {} {gain}: analytic {analytic}, fd {fd}, reference {r} (its error {r_err:.1e}), \
             fd_ok {ok}\n",
            e["pole"]
        );
        report.push_str(&line);
        // The reference itself converged: its step-halving change is well below 1e-6.
        assert!(r_err < 1e-7, "reference did not converge: {line}");
        // Every entry of these designs is well conditioned...
        assert!(ok, "not well conditioned: {line}");
        // ...so both the CLI's fd and the analytic value agree with the reference.
        assert!(
            rel(fd, r) <= 1e-6,
            "fd vs reference {:.2e}: {line}",
            rel(fd, r)
        );
        assert!(
            rel(analytic, r) <= 1e-6,
            "analytic vs reference {:.2e}: {line}",
            rel(analytic, r)
        );
        assert!(f("fd_rel_err") <= 1e-6, "{line}");
        // A real pole has a real derivative.
        if lambda.im == 0.0 {
            assert_eq!(fd.im, 0.0, "{line}");
        }
    }
    eprintln!("{report}");
    entries.len()
}

/// Example 3, GRG ω = 4, ζ = 0.7 (Table 4.6): all 16 default entries (two poles × eight
/// nonzero gains), including pole 3 / k28 that the old fixed step got 24 % wrong.
#[test]
fn example3_every_entry_matches_independent_differences() {
    let n = check_all("scenarios/example3.toml", &[], &[]);
    assert_eq!(n, 16);
}

/// Example 3's pole 3 / k28 (issue 11): analytic 0.292877 − 0.281461j; the reference agrees.
#[test]
fn example3_pole3_k28_is_the_analytic_value() {
    let (a, b, k) = loop_of("scenarios/example3.toml", &[]);
    let (code, out, err) = flexarm(&[
        "sensitivity",
        "scenarios/example3.toml",
        "--poles",
        "3",
        "--gains",
        "k28",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let e = &v["entries"][0];
    let lambda = C::new(
        e["pole_re"].as_f64().unwrap(),
        e["pole_im"].as_f64().unwrap(),
    );
    let (r, _) = reference(&a, &b, &k, lambda, 1, 7);
    // The independent value, to its 6 printed digits.
    assert!(
        (r.re - 0.292877).abs() < 1e-6 && (r.im + 0.281461).abs() < 1e-6,
        "{r}"
    );
    let fd = C::new(e["fd_re"].as_f64().unwrap(), e["fd_im"].as_f64().unwrap());
    assert!(rel(fd, r) <= 1e-6, "fd {fd} vs {r}");
}

/// Fig. 5.1 in SI units (‖A‖ up to ~1e10 unbalanced): every default entry.
#[test]
fn fig5_1_si_every_entry_matches_independent_differences() {
    let n = check_all("scenarios/fig5_1.toml", &[], &[]);
    assert!(n >= 8, "{n}");
}

/// An LQR design of Example 3 (q = identity, r = [1, 1]: every gain nonzero), every default
/// entry (the old step was up to 35 % off on these).
#[test]
fn lqr_every_entry_matches_independent_differences() {
    let n = check_all(
        "scenarios/example3.toml",
        &[
            "control.method=\"lqr\"",
            "control.q=\"identity\"",
            "control.r=[1.0, 1.0]",
        ],
        &[],
    );
    assert!(n >= 24, "{n}");
}

/// Every pole of the LQR loop against two gains, real poles included: a real pole's fd is
/// real, and entries marked well conditioned agree with the reference.
#[test]
fn every_pole_real_ones_real() {
    let sets = ["control.method=\"lqr\""];
    let (a, b, k) = loop_of("scenarios/example3.toml", &sets);
    let n = a.nrows();
    let poles: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
    let poles = poles.join(",");
    let (code, out, err) = flexarm(&[
        "sensitivity",
        "scenarios/example3.toml",
        "--set",
        sets[0],
        "--poles",
        &poles,
        "--gains",
        "k11,k28",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let mut conditioned = 0;
    for e in v["entries"].as_array().unwrap() {
        let lambda = C::new(
            e["pole_re"].as_f64().unwrap(),
            e["pole_im"].as_f64().unwrap(),
        );
        let fd = C::new(e["fd_re"].as_f64().unwrap(), e["fd_im"].as_f64().unwrap());
        if lambda.im == 0.0 {
            assert_eq!(fd.im, 0.0, "{e}");
        }
        let (i, j) = flexarm::design::parse_gain_name(e["gain"].as_str().unwrap()).unwrap();
        if e["fd_ok"].as_bool().unwrap() {
            conditioned += 1;
            let (r, r_err) = reference(&a, &b, &k, lambda, i, j);
            if r_err < 1e-7 {
                assert!(rel(fd, r) <= 1e-6, "{e}: reference {r}");
                let an = C::new(e["re"].as_f64().unwrap(), e["im"].as_f64().unwrap());
                assert!(rel(an, r) <= 1e-6, "{e}: reference {r}");
            }
        }
    }
    assert!(conditioned > 0);
}
