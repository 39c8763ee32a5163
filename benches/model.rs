//! Model build, linearization and eigenvalues of Example 3 (scenarios/example3.toml, GRG at
//! ω = 4, ζ = 0.7) at 2 and 8 modes per link (12x12 and 36x36 state matrices).
//! Issue 7 target: `analysis` ≤ 10 µs at 2 modes; Python/numpy: 12x12 eigenvalues 25-50 µs.
//! Run: `cargo bench --bench model`.

use divan::{Bencher, black_box};
use flexarm::design::grg::rigid_gains;
use flexarm::linalg::{EigenWorkspace, eigenvalues, eigenvalues_in};
use flexarm::model::arm::twolink::TwoLink;
use flexarm::scenario::{AngleFeedback, Scenario};
use std::path::Path;

fn main() {
    divan::main()
}

/// Example 3 with `n` modes per link.
fn example3(n: usize) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/example3.toml");
    let s = Scenario::load(&path).expect("example3.toml loads");
    s.with_sets(&[format!("arm.modes_per_link={n}")])
        .expect("modes override is valid")
}

/// Example 3's model at `n` modes per link.
fn arm(n: usize) -> TwoLink {
    TwoLink::new(example3(n).arm_params().expect("valid arm"))
}

/// Example 3's GRG gains at ω = 4, ζ = 0.7 (its `[control]`).
fn grg(a: &TwoLink) -> nalgebra::DMatrix<f64> {
    rigid_gains(
        a,
        [4.0, 4.0],
        [0.7, 0.7],
        0.0,
        false,
        AngleFeedback::Flexible,
    )
}

/// Whole pipeline: scenario resolution, model, linearization, GRG gains, open and closed eigenvalues.
#[divan::bench(args = [2, 8])]
fn analysis(bencher: Bencher, n: usize) {
    let s = example3(n);
    bencher.bench_local(|| flexarm::study::analyse(black_box(&s)).expect("analysis"));
}

/// Scenario resolution alone: `Scenario::arm_params` (units, formulation, validation).
#[divan::bench(args = [2, 8])]
fn arm_params(bencher: Bencher, n: usize) {
    let s = example3(n);
    bencher.bench_local(|| black_box(&s).arm_params().expect("params"));
}

/// Model build: `TwoLink::new` (mode roots and modal constants of both links).
#[divan::bench(args = [2, 8])]
fn twolink_new(bencher: Bencher, n: usize) {
    let p = example3(n).arm_params().expect("params");
    bencher
        .with_inputs(|| p.clone())
        .bench_local_values(TwoLink::new);
}

/// Linearization at θ = 0: mass matrix, stiffness, Cholesky solves, A and B.
#[divan::bench(args = [2, 8])]
fn linearize(bencher: Bencher, n: usize) {
    let a = arm(n);
    bencher.bench_local(|| black_box(&a).linearize(0.0, 0.0).expect("linearize"));
}

/// GRG gains alone: `rigid_gains` at ω = 4, ζ = 0.7 (2 × (4N+4) matrix).
#[divan::bench(args = [2, 8])]
fn grg_gains(bencher: Bencher, n: usize) {
    let a = arm(n);
    bencher.bench_local(|| grg(black_box(&a)));
}

/// Open-loop eigenvalues of A ((4N+4) square, sorted), `linalg::eigenvalues`.
#[divan::bench(args = [2, 8])]
fn open_eigen(bencher: Bencher, n: usize) {
    let lin = arm(n).linearize(0.0, 0.0).expect("linearize");
    bencher.bench_local(|| eigenvalues(black_box(&lin.a)).expect("eigen"));
}

/// Closed-loop A + B K and its eigenvalues (the 12x12 figure to set against numpy at N = 2).
#[divan::bench(args = [2, 8])]
fn closed_eigen(bencher: Bencher, n: usize) {
    let a = arm(n);
    let lin = a.linearize(0.0, 0.0).expect("linearize");
    let k = grg(&a);
    bencher
        .bench_local(|| eigenvalues(&(black_box(&lin.a) + &lin.b * black_box(&k))).expect("eigen"));
}

/// Closed-loop A + B K formed in a reused matrix and its eigenvalues through the
/// allocation-free `linalg::eigenvalues_in` (the same numbers as `closed_eigen`), at 12, 20
/// and 36 states.
#[divan::bench(args = [2, 4, 8])]
fn closed_eigen_workspace(bencher: Bencher, n: usize) {
    let a = arm(n);
    let lin = a.linearize(0.0, 0.0).expect("linearize");
    let k = grg(&a);
    let mut acl = lin.a.clone();
    let mut ws = EigenWorkspace::new(acl.nrows());
    let mut out = Vec::with_capacity(acl.nrows());
    bencher.bench_local(|| {
        acl.copy_from(black_box(&lin.a));
        acl.gemm(1.0, &lin.b, black_box(&k), 1.0);
        eigenvalues_in(&mut ws, &acl, &mut out).expect("eigen");
        out[0]
    });
}

/// Comparison only (issue 10's choice of one eigenvalue path): the same A + B K, balanced once
/// outside the loop (`linalg::balance`), copied into a reused faer matrix and solved by faer's
/// `evd_real` without eigenvectors in a reused `MemBuffer` (unsorted).
#[divan::bench(args = [2, 4, 8])]
fn closed_eigen_faer(bencher: Bencher, n: usize) {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{ComputeEigenvectors, evd_real, evd_scratch};
    let a = arm(n);
    let lin = a.linearize(0.0, 0.0).expect("linearize");
    let k = grg(&a);
    let m = lin.a.nrows();
    let acl = &lin.a + &lin.b * &k;
    let bal = flexarm::linalg::scaled(&acl, &flexarm::linalg::balance(&acl));
    let no = ComputeEigenvectors::No;
    let scratch = evd_scratch::<f64>(m, no, no, faer::Par::Seq, Default::default());
    let mut mem = MemBuffer::new(scratch);
    let mut h = faer::Mat::<f64>::zeros(m, m);
    let (mut re, mut im) = (faer::diag::Diag::zeros(m), faer::diag::Diag::zeros(m));
    bencher.bench_local(|| {
        let src = black_box(&bal);
        let mut hm = h.as_mut();
        for j in 0..m {
            for i in 0..m {
                hm[(i, j)] = src[(i, j)];
            }
        }
        let stack = MemStack::new(&mut mem);
        let par = faer::Par::Seq;
        evd_real(
            h.as_ref(),
            re.as_mut(),
            im.as_mut(),
            None,
            None,
            par,
            stack,
            Default::default(),
        )
        .expect("faer evd");
        re[0]
    });
}

/// Issue 7 item (1): model build, linearization at θ = 0, GRG gains and closed-loop eigenvalues.
#[divan::bench(args = [2, 8])]
fn build_linearize_closed_eigen(bencher: Bencher, n: usize) {
    let params = example3(n).arm_params().expect("params");
    bencher.bench_local(|| {
        let a = TwoLink::new(black_box(&params).clone());
        let lin = a.linearize(0.0, 0.0).expect("linearize");
        let k = grg(&a);
        eigenvalues(&(&lin.a + &lin.b * &k)).expect("eigen")
    });
}

/// Comparison only: the same closed-loop eigenvalues with nalgebra's Schur (unsorted).
#[divan::bench(args = [2, 8])]
fn closed_eigen_nalgebra(bencher: Bencher, n: usize) {
    let a = arm(n);
    let lin = a.linearize(0.0, 0.0).expect("linearize");
    let k = grg(&a);
    let acl = &lin.a + &lin.b * &k;
    bencher.bench_local(|| black_box(&acl).complex_eigenvalues());
}
