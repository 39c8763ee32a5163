//! The eigenvalue-only chain against faer and against known spectra.

use super::super::{balance, eigenvalues, to_faer};
use super::*;

/// A seeded linear congruential generator (Knuth's MMIX constants): uniform in [-1, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    fn matrix(&mut self, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |_, _| self.next())
    }
}

/// `eigenvalues_in` (the only eigenvalue-only path: an error if the QR iteration fails).
fn eig(a: &DMatrix<f64>) -> Vec<C64> {
    let mut ws = EigenWorkspace::new(a.nrows());
    let mut out = Vec::new();
    eigenvalues_in(&mut ws, a, &mut out).expect("eigenvalues");
    out
}

/// Largest distance from each wanted eigenvalue to the nearest unused computed one.
fn match_error(got: &[C64], want: &[C64]) -> f64 {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    let mut used = vec![false; got.len()];
    let mut worst = 0.0f64;
    for w in want {
        let (k, d) = got
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, g)| (k, (g - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("one left");
        used[k] = true;
        worst = worst.max(d);
    }
    worst
}

/// T Λ T⁻¹ for a block-diagonal Λ and T = I + 0.5 (strictly upper ones) + 0.1 (lower), whose
/// condition number is below 10 at these orders.
fn conjugated(lambda: &DMatrix<f64>) -> DMatrix<f64> {
    let n = lambda.nrows();
    let t = DMatrix::from_fn(n, n, |i, j| match i.cmp(&j) {
        std::cmp::Ordering::Equal => 1.0,
        std::cmp::Ordering::Less => 0.5,
        std::cmp::Ordering::Greater => 0.1,
    });
    let ti = t.clone().try_inverse().expect("T invertible");
    &t * lambda * ti
}

/// Compares `eig` with faer (Householder Hessenberg + multishift QR) on `a`: returns the
/// worst |λ - λ_faer| / ‖A‖_F and the numbers of eigenvalues compared and in all.
/// Tolerance 1e-10 ‖A‖_F: both solvers are backward stable, so each eigenvalue is off by
/// about κ(λ) n ε ‖A‖ (κ the eigenvalue's condition number, ≲ 1e3 for the separated
/// eigenvalues of random matrices, n ε ≤ 1e-14); eigenvalues closer than 1e-3 ‖A‖_F to
/// another (possibly ill-conditioned) are not compared.
fn against_faer(a: &DMatrix<f64>) -> (f64, usize, usize) {
    let n = a.nrows();
    let norm = a.norm();
    let got = eig(a);
    let want: Vec<C64> = to_faer(a).eigenvalues().expect("faer");
    let (mut worst, mut compared) = (0.0f64, 0usize);
    for (i, w) in want.iter().enumerate() {
        let gap = want
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, v)| (v - w).norm())
            .fold(f64::INFINITY, f64::min);
        if gap < 1e-3 * norm {
            continue;
        }
        compared += 1;
        let d = got
            .iter()
            .map(|g| (g - w).norm())
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d / norm);
        assert!(
            d <= 1e-10 * norm,
            "n = {n}: {w} off by {d:.2e}, ‖A‖ = {norm:.2}"
        );
    }
    // Exactly conjugate pairs, as the 2×2 blocks give them.
    for z in &got {
        assert!(
            got.contains(&z.conj()),
            "n = {n}: {z} has no exact conjugate"
        );
    }
    (worst, compared, want.len())
}

/// 200 random matrices of orders 1..40 against faer (see `against_faer`); at most 2 % of
/// the eigenvalues may be skipped as too close to another.
#[test]
fn random_matrices_match_faer() {
    let mut rng = Lcg(0x5eed);
    let (mut worst, mut compared, mut total) = (0.0f64, 0usize, 0usize);
    for k in 0..200 {
        let (w, c, t) = against_faer(&rng.matrix(1 + k % 40));
        worst = worst.max(w);
        compared += c;
        total += t;
    }
    assert!(
        compared * 50 >= total * 49,
        "{compared} of {total} compared"
    );
    println!("max |λ - λ_faer| / ‖A‖_F = {worst:.2e} over {compared} eigenvalues");
}

/// Orders above the arm's 36 states go through the same chain (no other solver behind it):
/// random matrices of orders 49..160 against faer, as above.
#[test]
fn large_orders_match_faer() {
    let mut rng = Lcg(0xb16);
    for n in [49, 64, 100, 160] {
        let (worst, compared, total) = against_faer(&rng.matrix(n));
        assert!(
            compared * 50 >= total * 49,
            "n = {n}: {compared} of {total}"
        );
        println!("n = {n}: max |λ - λ_faer| / ‖A‖_F = {worst:.2e}");
    }
}

/// The public entry points agree bit for bit, and a workspace serves any order.
#[test]
fn workspace_reuse_matches_eigenvalues() {
    let mut rng = Lcg(7);
    let mut ws = EigenWorkspace::new(4);
    let mut out = Vec::new();
    for n in [12, 3, 36, 1, 12, 60] {
        let a = rng.matrix(n);
        eigenvalues_in(&mut ws, &a, &mut out).unwrap();
        assert_eq!(out, eigenvalues(&a).unwrap(), "n = {n}");
    }
    assert!(ws.order() >= 36);
}

/// Companion matrix of the polynomial with roots -1, -2, -3, 0.5 ± 2j, -0.25 ± j.
#[test]
fn companion_matrix_roots() {
    let roots = [
        C64::new(-1.0, 0.0),
        C64::new(-2.0, 0.0),
        C64::new(-3.0, 0.0),
        C64::new(0.5, 2.0),
        C64::new(0.5, -2.0),
        C64::new(-0.25, 1.0),
        C64::new(-0.25, -1.0),
    ];
    // Coefficients of Π (x - r), highest power first.
    let mut c = vec![C64::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![C64::new(0.0, 0.0); c.len() + 1];
        for (i, ci) in c.iter().enumerate() {
            next[i] += ci;
            next[i + 1] -= ci * r;
        }
        c = next;
    }
    let n = roots.len();
    let a = DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -c[j + 1].re
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let err = match_error(&eig(&a), &roots);
    assert!(err < 1e-11, "companion roots off by {err:.2e}");
}

/// Rotation blocks [[a, -b], [b, a]] (eigenvalues a ± bj) and a real -4, conjugated.
#[test]
fn conjugated_rotations() {
    let blocks = [(-0.1, 1.0), (-0.5, 3.0), (0.2, 7.0)];
    let n = 2 * blocks.len() + 1;
    let mut lambda = DMatrix::zeros(n, n);
    let mut want = vec![C64::new(-4.0, 0.0)];
    for (k, &(a, b)) in blocks.iter().enumerate() {
        let i = 2 * k;
        lambda[(i, i)] = a;
        lambda[(i, i + 1)] = -b;
        lambda[(i + 1, i)] = b;
        lambda[(i + 1, i + 1)] = a;
        want.extend([C64::new(a, b), C64::new(a, -b)]);
    }
    lambda[(n - 1, n - 1)] = -4.0;
    let a = conjugated(&lambda);
    let got = eig(&a);
    let err = match_error(&got, &want);
    assert!(err < 1e-12 * a.norm(), "rotations off by {err:.2e}");
    // Sorted: magnitude ascending, +j first in a pair.
    assert!(got[0].im > 0.0 && got[1] == got[0].conj());
}

/// An arm-like open loop [[0, I], [-K, 0]] with K ≥ 0 singular: a defective double 0 and
/// ±2j, ±3j. Unmixed (the arm's exact zero pattern) the zeros come out exact; conjugated
/// to a dense matrix the double zero splits by about √(ε ‖A‖) (a Jordan block), the rest
/// stays at ε ‖A‖ κ. A semisimple triple eigenvalue -1 stays at the ε level.
#[test]
fn zero_and_repeated_eigenvalues() {
    let mut a = DMatrix::zeros(6, 6);
    for i in 0..3 {
        a[(i, i + 3)] = 1.0;
    }
    a[(4, 1)] = -4.0;
    a[(5, 2)] = -9.0;
    let want = [
        C64::new(0.0, 0.0),
        C64::new(0.0, 0.0),
        C64::new(0.0, 2.0),
        C64::new(0.0, -2.0),
        C64::new(0.0, 3.0),
        C64::new(0.0, -3.0),
    ];
    let got = eig(&a);
    assert_eq!(got, want, "exact structure");

    let dense = conjugated(&a);
    let got = eig(&dense);
    assert!(got[0].norm() < 1e-6 && got[1].norm() < 1e-6, "{got:?}");
    let err = match_error(&got[2..], &want[2..]);
    assert!(err < 1e-12 * dense.norm(), "±2j, ±3j off by {err:.2e}");

    let triple = conjugated(&DMatrix::from_diagonal(&nalgebra::dvector![
        -1.0, -1.0, -1.0, 2.0, 2.0
    ]));
    let want = [-1.0, -1.0, -1.0, 2.0, 2.0].map(|x| C64::new(x, 0.0));
    let err = match_error(&eig(&triple), &want);
    assert!(err < 1e-12, "repeated off by {err:.2e}");
}

/// A = D B D⁻¹, D = diag(1e-4 .. 1e4), B random: entries from about 1e-8 to 1e8 and
/// ‖A‖ > 1e6 ‖B‖. Balancing undoes D up to powers of 2, so the eigenvalues keep the
/// accuracy of B's: 1e-10 ‖B‖ as for random matrices, where a backward-stable solve of the
/// unbalanced A only promises errors of κ ε ‖A‖, a million times more.
#[test]
fn badly_scaled_matrix() {
    let mut rng = Lcg(3);
    let n = 9;
    let b = rng.matrix(n);
    let d: Vec<f64> = (0..n).map(|i| 10f64.powi(i as i32 - 4)).collect();
    let a = DMatrix::from_fn(n, n, |i, j| d[i] * b[(i, j)] / d[j]);
    assert!(a.norm() > 1e6 * b.norm());
    let want: Vec<C64> = to_faer(&b).eigenvalues().expect("faer");
    let err = match_error(&eig(&a), &want);
    println!("badly scaled: max error {err:.2e}, ‖B‖ = {:.2}", b.norm());
    assert!(err < 1e-10 * b.norm(), "badly scaled off by {err:.2e}");
}

#[test]
fn orders_one_and_two() {
    let one = |x: f64| eig(&DMatrix::from_element(1, 1, x));
    assert_eq!(one(3.5), vec![C64::new(3.5, 0.0)]);
    assert_eq!(one(-0.0), vec![C64::new(0.0, 0.0)]);
    let two = |v: [f64; 4]| eig(&DMatrix::from_row_slice(2, 2, &v));
    assert_eq!(
        two([0.0, 1.0, -1.0, 0.0]),
        vec![C64::new(0.0, 1.0), C64::new(0.0, -1.0)]
    );
    let r = 33f64.sqrt();
    let got = two([1.0, 2.0, 3.0, 4.0]);
    assert!((got[0].re - (5.0 - r) / 2.0).abs() < 1e-15 && got[0].im == 0.0);
    assert!((got[1].re - (5.0 + r) / 2.0).abs() < 1e-14 && got[1].im == 0.0);
    assert_eq!(two([0.0, 1.0, 0.0, 0.0]), vec![C64::new(0.0, 0.0); 2]);
    assert_eq!(
        two([2.0, 0.0, 0.0, -3.0]),
        vec![C64::new(2.0, 0.0), C64::new(-3.0, 0.0)]
    );
    assert!(eig(&DMatrix::zeros(0, 0)).is_empty());
}

/// Cyclic permutations (eigenvalues the n-th roots of unity) stall the standard shifts;
/// the exceptional shifts at iterations 10 and 20 get them going.
#[test]
fn cyclic_permutations_need_exceptional_shifts() {
    for n in 3..=9 {
        let a = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
        let want: Vec<C64> = (0..n)
            .map(|k| C64::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64))
            .collect();
        let err = match_error(&eig(&a), &want);
        assert!(err < 1e-13, "n = {n}: off by {err:.2e}");
    }
}

#[test]
fn non_finite_and_non_square_are_errors() {
    let mut a = DMatrix::from_element(3, 3, 1.0);
    a[(1, 2)] = f64::NAN;
    let mut ws = EigenWorkspace::new(3);
    let mut out = Vec::new();
    assert_eq!(
        eigenvalues_in(&mut ws, &a, &mut out),
        Err(LinalgError::NonFinite { row: 1, col: 2 })
    );
    a[(1, 2)] = f64::NEG_INFINITY;
    assert!(eigenvalues(&a).is_err());
    let rect = DMatrix::from_element(2, 3, 1.0);
    assert!(matches!(
        eigenvalues_in(&mut ws, &rect, &mut out),
        Err(LinalgError::Dimension(_))
    ));
    // Entries near overflow: an answer or an error, never a panic.
    let huge = DMatrix::from_fn(4, 4, |i, j| 1e307 * (1.0 + (i * 4 + j) as f64));
    let _ = eigenvalues_in(&mut ws, &huge, &mut out);
}

/// The in-place balancing reproduces the original `balance` + `scaled` bit for bit.
#[test]
fn balance_matches_reference() {
    let mut rng = Lcg(11);
    for n in [1, 5, 12, 36] {
        let a = DMatrix::from_fn(n, n, |i, j| {
            rng.next() * 10f64.powi(i as i32 % 7 - j as i32 % 5)
        });
        let d = reference_balance(&a);
        assert_eq!(balance(&a), d);
        let mut m = a.as_slice().to_vec();
        let mut e = vec![0.0; n];
        balance_in_place(n, &mut m, &mut e);
        assert_eq!(m, super::super::scaled(&a, &d).as_slice());
    }
}

/// The `balance` of linalg before the workspace (kept here as the reference).
fn reference_balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    let mut m = a.clone();
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| m[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| m[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let (mut cc, mut rr, mut f) = (c, r, 1.0);
            while cc < rr / 2.0 && f < 1e150 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 && f > 1e-150 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * (c + r) {
                converged = false;
                d[i] *= f;
                for k in 0..n {
                    m[(k, i)] *= f;
                    m[(i, k)] /= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}
