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
