//! Probe (temporary).

use flexarm::analysis::ArmAnalysis;
use flexarm::design::simon_mitter::{self, Shift, Source, Target};
use flexarm::linalg::{self, C64};
use flexarm::scenario::Scenario;
use nalgebra::DMatrix;

fn example3() -> Scenario {
    let path = format!("{}/scenarios/example3.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(std::path::Path::new(&path)).unwrap()
}

fn grg_loop() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let a = ArmAnalysis::new(&example3()).unwrap();
    (
        a.linear.a.clone(),
        a.linear.b.clone(),
        a.gains.clone().unwrap(),
    )
}

fn errs(a: &DMatrix<f64>, b: &DMatrix<f64>, k0: &DMatrix<f64>, shift: Shift) -> DMatrix<f64> {
    let before = linalg::eigenvalues(&(a + b * k0)).unwrap();
    let step = simon_mitter::shift_pair(a, b, k0, &shift).unwrap();
    let k = k0 + &step.delta;
    let after = linalg::eigenvalues(&(a + b * &k)).unwrap();
    let mut unmatched = after.clone();
    let mut take = |z: C64| {
        let i = (0..unmatched.len())
            .min_by(|&i, &j| {
                (unmatched[i] - z)
                    .norm()
                    .total_cmp(&(unmatched[j] - z).norm())
            })
            .unwrap();
        unmatched.remove(i)
    };
    for g in step.targets {
        let got = take(g);
        println!(
            "target {g}: rel err {:.3e}",
            (got - g).norm() / g.norm().max(1.0)
        );
    }
    for z in before
        .iter()
        .filter(|z| !step.moved.iter().any(|m| (*m - **z).norm() == 0.0))
    {
        let got = take(*z);
        println!(
            "other {z}: rel err {:.3e}",
            (got - z).norm() / z.norm().max(1.0)
        );
    }
    println!(
        "dK norm {:.3e}, n = {:?}",
        step.delta.norm(),
        step.modal_gains
    );
    k
}

#[test]
fn probe() {
    let (a, b, k0) = grg_loop();
    println!("{:?}", linalg::eigenvalues(&(&a + &b * &k0)).unwrap());
    let k1 = errs(
        &a,
        &b,
        &k0,
        Shift {
            from: Source::Complex(C64::new(-2.79, 2.96)),
            to: Target::Complex(C64::new(-3.0, 3.0)),
        },
    );
    let k2 = errs(
        &a,
        &b,
        &k1,
        Shift {
            from: Source::Real([-6.14, -1361.5]),
            to: Target::Real([-10.0, -1000.0]),
        },
    );
    let k3 = errs(
        &a,
        &b,
        &k2,
        Shift {
            from: Source::Real([-10.0, -1000.0]),
            to: Target::Complex(C64::new(-20.0, 15.0)),
        },
    );
    let _ = errs(
        &a,
        &b,
        &k3,
        Shift {
            from: Source::Complex(C64::new(-20.0, 15.0)),
            to: Target::Real([-12.0, -900.0]),
        },
    );
}

#[test]
fn probe2() {
    let (a, b, k0) = grg_loop();
    let k1 = k0.clone()
        + simon_mitter::shift_pair(
            &a,
            &b,
            &k0,
            &Shift {
                from: Source::Complex(C64::new(-2.79, 2.96)),
                to: Target::Complex(C64::new(-3.0, 3.0)),
            },
        )
        .unwrap()
        .delta;
    let sh = Shift {
        from: Source::Real([-6.14, -1361.5]),
        to: Target::Real([-10.0, -1000.0]),
    };
    let st = simon_mitter::shift_pair(&a, &b, &k1, &sh).unwrap();
    let k2 = &k1 + &st.delta;
    let acl = &a + &b * &k2;
    println!("norm A {:.3e} norm Acl {:.3e}", a.norm(), acl.norm());
    let cl = flexarm::design::sensitivity::ClosedLoop::new(&a, &b, &k2).unwrap();
    for (z, c) in cl.values().iter().zip(&cl.condition) {
        println!("{z:.12} kappa {c:.3e}");
    }
    // eigenvalues after diagonal similarity (balancing-like)
    let n = a.nrows();
    for s in [1.0, 10.0, 100.0, 1000.0] {
        let d = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                if i >= n / 2 { s } else { 1.0 }
            } else {
                0.0
            }
        });
        let di = d.clone().try_inverse().unwrap();
        let v = linalg::eigenvalues(&(&di * &acl * &d)).unwrap();
        println!("scale {s}: {:.14} {:.14} {:.14}", v[0], v[2], v[4]);
    }
    // Newton: re-shift
    let got = linalg::eigenvalues(&acl).unwrap();
    let r1 = got
        .iter()
        .copied()
        .min_by(|x, y| {
            (x - C64::new(-10.0, 0.0))
                .norm()
                .total_cmp(&(y - C64::new(-10.0, 0.0)).norm())
        })
        .unwrap();
    let r2 = got
        .iter()
        .copied()
        .min_by(|x, y| {
            (x - C64::new(-1000.0, 0.0))
                .norm()
                .total_cmp(&(y - C64::new(-1000.0, 0.0)).norm())
        })
        .unwrap();
    println!("got {r1} {r2}");
    let st2 = simon_mitter::shift_pair(
        &a,
        &b,
        &k2,
        &Shift {
            from: Source::Real([r1.re, r2.re]),
            to: Target::Real([-10.0, -1000.0]),
        },
    )
    .unwrap();
    let k3 = &k2 + &st2.delta;
    println!("refine dK {:.3e}", st2.delta.norm());
    let v = linalg::eigenvalues(&(&a + &b * &k3)).unwrap();
    println!("{:.14} {:.14} {:.14}", v[0], v[2], v[4]);
}

fn balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    let mut m = a.clone();
    loop {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| m[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| m[(i, k)].abs()).sum();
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
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if (cc + rr) < 0.95 * (c + r) {
                done = false;
                d[i] *= f;
                for k in 0..n {
                    m[(k, i)] *= f;
                    m[(i, k)] /= f;
                }
            }
        }
        if done {
            break;
        }
    }
    d
}

#[test]
fn probe3() {
    let (a, b, k0) = grg_loop();
    let k1 = k0.clone()
        + simon_mitter::shift_pair(
            &a,
            &b,
            &k0,
            &Shift {
                from: Source::Complex(C64::new(-2.79, 2.96)),
                to: Target::Complex(C64::new(-3.0, 3.0)),
            },
        )
        .unwrap()
        .delta;
    let sh = Shift {
        from: Source::Real([-6.14, -1361.5]),
        to: Target::Real([-10.0, -1000.0]),
    };
    let n = a.nrows();
    let acl = &a + &b * &k1;
    let d = balance(&acl);
    println!("d = {d:?}");
    let dm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(d.clone()));
    let di = dm.clone().try_inverse().unwrap();
    let ab = &di * &a * &dm;
    let bb = &di * &b;
    let kb = &k1 * &dm;
    println!("norm balanced {:.3e}", (&ab + &bb * &kb).norm());
    let st = simon_mitter::shift_pair(&ab, &bb, &kb, &sh).unwrap();
    let dk = &st.delta * &di;
    let k2 = &k1 + &dk;
    let v = linalg::eigenvalues(&(&a + &b * &k2)).unwrap();
    println!("unbal check {:.14} {:.14} {:.14}", v[0], v[2], v[4]);
    let v = linalg::eigenvalues(&(&ab + &bb * (&k2 * &dm))).unwrap();
    println!("bal check {:.14} {:.14} {:.14}", v[0], v[2], v[4]);
    let _ = n;
}

#[test]
fn probe4() {
    let (a, b, k0) = grg_loop();
    let acl = &a + &b * &k0;
    let d = balance(&acl);
    let s = DMatrix::from_fn(12, 12, |i, j| acl[(i, j)] * d[j] / d[i]);
    let e = linalg::eigen_lr(&s).unwrap();
    let ac = acl.map(|x| C64::new(x, 0.0));
    let v = DMatrix::from_fn(12, 12, |i, j| e.right[(i, j)] * d[i]);
    let w = DMatrix::from_fn(12, 12, |i, j| e.left[(i, j)] / d[i]);
    let lam = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(e.values.clone()));
    println!(
        "{:.3e} {:.3e}",
        (w.adjoint() * &v - DMatrix::<C64>::identity(12, 12)).norm(),
        (w.adjoint() * &ac * &v - lam).norm()
    );
    println!("{:?}", e.values);
}

fn detx(a: &DMatrix<f64>) -> f64 {
    let e = linalg::eigen(a).unwrap();
    e.right.determinant().norm()
}

#[test]
fn probe5() {
    use flexarm::design::robust::place;
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.380, -0.2077, 6.715, -5.676, -0.5814, -4.290, 0.0, 0.6750, 1.067, 4.273, -6.654,
            5.893, 0.0480, 4.273, 1.343, -2.104,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 5.679, 1.136, 1.136, 0.0, 0.0, -3.146, 0.0]);
    let ks = DMatrix::from_row_slice(
        2,
        4,
        &[
            0.20071427,
            -0.96665799,
            0.24066128,
            -0.10279785,
            0.50587268,
            0.57779091,
            0.51795763,
            -0.41991442,
        ],
    );
    let acl = &a - &b * &ks;
    println!(
        "scipy poles {:?}, detX {:.10}",
        linalg::eigenvalues(&acl).unwrap(),
        detx(&acl)
    );
    let t: Vec<C64> = [-0.2, -0.5, -5.0566, -8.6659]
        .iter()
        .map(|&x| C64::new(x, 0.0))
        .collect();
    for sw in [1, 5, 60, 200] {
        let r = place(&a, &b, &t, sw).unwrap();
        println!(
            "ours sweeps {} det {:.10} start {:.10} ach {:?} K {}",
            r.sweeps, r.det_x, r.det_x_start, r.achieved, r.gains
        );
        println!("check detx {:.10}", detx(&(&a + &b * &r.gains)));
    }
    let t: Vec<C64> = vec![
        C64::new(-1.0, 2.0),
        C64::new(-1.0, -2.0),
        C64::new(-5.0, 0.0),
        C64::new(-8.0, 0.0),
    ];
    let r = place(&a, &b, &t, 60).unwrap();
    println!(
        "complex det {:.10} start {:.10} ach {:?} K {} cond {:?}",
        r.det_x, r.det_x_start, r.achieved, r.gains, r.condition
    );
    let a2 = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 100.0, 0.0]);
    let b2 = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let r = place(
        &a2,
        &b2,
        &[C64::new(-20.0, 10.0), C64::new(-20.0, -10.0)],
        60,
    )
    .unwrap();
    println!("single {} {:?}", r.gains, r.achieved);
}

#[test]
fn probe6() {
    use flexarm::design::robust::place;
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.380, -0.2077, 6.715, -5.676, -0.5814, -4.290, 0.0, 0.6750, 1.067, 4.273, -6.654,
            5.893, 0.0480, 4.273, 1.343, -2.104,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 5.679, 1.136, 1.136, 0.0, 0.0, -3.146, 0.0]);
    let t: Vec<C64> = [-0.2, -0.5, -5.0566, -8.6659]
        .iter()
        .map(|&x| C64::new(x, 0.0))
        .collect();
    for sw in [60, 100, 150, 200, 300, 500, 1000, 3000, 10000] {
        let r = place(&a, &b, &t, sw).unwrap();
        println!("sweeps {} det {:.10}", r.sweeps, r.det_x);
    }
}
