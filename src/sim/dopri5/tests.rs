//! Tests of the Dormand-Prince 5(4) integrator against closed-form solutions, its order, its
//! step control and ode_solvers 0.6.2's `Dopri5` (the same algorithm).

use super::*;
use std::convert::Infallible;

type Points = Vec<(f64, Vec<f64>)>;

/// A finished run: dense outputs, accepted step points, the result.
struct Run<E> {
    outs: Points,
    steps: Points,
    result: Result<Dopri5Stats, Dopri5Error<E>>,
}

fn run<E>(f: &mut Rhs<'_, E>, x0: &[f64], t_end: f64, dt_out: f64, opts: &Dopri5Options) -> Run<E> {
    let mut work = Dopri5Work::new(x0.len());
    let (mut outs, mut steps) = (Vec::new(), Vec::new());
    let result = integrate(
        f,
        0.0,
        x0,
        t_end,
        dt_out,
        opts,
        &mut work,
        &mut |t, x| outs.push((t, x.to_vec())),
        &mut |t, x| {
            steps.push((t, x.to_vec()));
            true
        },
    );
    Run {
        outs,
        steps,
        result,
    }
}

fn opts(rtol: f64, atol: f64) -> Dopri5Options {
    Dopri5Options {
        rtol,
        atol,
        ..Dopri5Options::default()
    }
}

/// Largest |x_i(t) − exact_i(t)| over the points.
fn max_err(points: &Points, exact: &dyn Fn(f64) -> Vec<f64>) -> f64 {
    let mut e: f64 = 0.0;
    for (t, x) in points {
        for (a, b) in x.iter().zip(exact(*t)) {
            e = e.max((a - b).abs());
        }
    }
    e
}

const OMEGA: f64 = 2.0;

fn oscillator(_t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Infallible> {
    dx[0] = x[1];
    dx[1] = -OMEGA * OMEGA * x[0];
    Ok(())
}

fn oscillator_exact(t: f64) -> Vec<f64> {
    vec![(OMEGA * t).cos(), -OMEGA * (OMEGA * t).sin()]
}

/// (a) x'' = −ω²x (ω = 2) over 10 periods at rtol 1e-10, atol 1e-12, 1000 output intervals.
/// The local error per step is about tol·|x|, and the global error is at most about the sum of
/// the local errors, tol × steps (here ~2100 steps: ~2e-7 in the worst case); on this
/// oscillator they largely cancel (measured 1.1e-9 at steps and dense points), so 1e-8 holds
/// with a margin of 9 and fails for an integrator an order of magnitude less accurate.
#[test]
fn harmonic_oscillator_steps_and_dense_output() {
    let t_end = 10.0 * std::f64::consts::TAU / OMEGA;
    let dt_out = t_end / 1000.0;
    let r = run(
        &mut oscillator,
        &[1.0, 0.0],
        t_end,
        dt_out,
        &opts(1e-10, 1e-12),
    );
    let stats = r.result.unwrap();
    assert_eq!(stats.accepted as usize, r.steps.len());
    assert_eq!(r.outs.len(), 1001, "t0, 999 interior points, t_end");
    for (k, (t, _)) in r.outs.iter().enumerate().take(1000) {
        assert_eq!(*t, k as f64 * dt_out);
    }
    assert_eq!(r.outs[1000].0, t_end);
    assert_eq!(r.steps.last().unwrap().0, t_end);
    let (e_step, e_dense) = (
        max_err(&r.steps, &oscillator_exact),
        max_err(&r.outs, &oscillator_exact),
    );
    let bound = 1e-8;
    assert!(
        e_step < bound && e_dense < bound,
        "step {e_step:e}, dense {e_dense:e}"
    );
}

/// exp(A t) x0 for A = [[−0.1, 1], [−1, −0.1]] (eigenvalues −0.1 ± i).
fn damped_exact(t: f64) -> Vec<f64> {
    let (s, c) = t.sin_cos();
    let d = (-0.1 * t).exp();
    let x0 = [1.0, 0.5];
    vec![d * (c * x0[0] + s * x0[1]), d * (-s * x0[0] + c * x0[1])]
}

fn damped(_t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Infallible> {
    dx[0] = -0.1 * x[0] + x[1];
    dx[1] = -x[0] - 0.1 * x[1];
    Ok(())
}

/// (b) Dense output at a spacing much finer than the step is as accurate as the step points:
/// both below 1e-9 at rtol 1e-11, atol 1e-13 (global error at most ~tol × steps ≈ 1e-8, measured
/// 4.0e-12 with ~1000 steps), and the dense error at most twice the step-point error (the
/// 4th-order interpolant's own error, ~h⁵ ≈ tol, is below the error it inherits from the step
/// points: measured ratio 1.00001).
#[test]
fn dense_output_as_accurate_as_step_points() {
    let (t_end, dt_out) = (20.0, 5e-4);
    let r = run(&mut damped, &[1.0, 0.5], t_end, dt_out, &opts(1e-11, 1e-13));
    let stats = r.result.unwrap();
    let mean_h = t_end / stats.accepted as f64;
    assert!(mean_h > 20.0 * dt_out, "mean step {mean_h}");
    assert_eq!(r.outs.len(), 40_001);
    let (e_step, e_dense) = (
        max_err(&r.steps, &damped_exact),
        max_err(&r.outs, &damped_exact),
    );
    assert!(
        e_step < 1e-9 && e_dense < 1e-9,
        "step {e_step:e}, dense {e_dense:e}"
    );
    assert!(
        e_dense <= 2.0 * e_step,
        "step {e_step:e}, dense {e_dense:e}"
    );
}

/// Global error of `n` fixed steps of the 5th-order solution on the damped system to t = 2.
fn fixed_step_error(n: usize) -> f64 {
    let (t_end, o) = (2.0, opts(1.0, 1.0));
    let h = t_end / n as f64;
    let mut w = Dopri5Work::new(2);
    w.y.copy_from_slice(&[1.0, 0.5]);
    let mut f = damped;
    f(0.0, &w.y, &mut w.k[0]).unwrap();
    for i in 0..n {
        let t = i as f64 * h;
        stages(&mut f, t, h, t + h, &o, &mut w).unwrap();
        std::mem::swap(&mut w.y, &mut w.y1);
        w.k.swap(0, 6);
    }
    let exact = damped_exact(t_end);
    w.y.iter()
        .zip(exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// (c) Order 5: halving a fixed step divides the global error by 2⁵ = 32; accepted if the
/// observed exponent is within 5 ± 0.5 (ratio 22.6 … 45.3).
#[test]
fn fixed_step_convergence_order_five() {
    let e = [
        fixed_step_error(10),
        fixed_step_error(20),
        fixed_step_error(40),
    ];
    for w in e.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!(
            (4.5..5.5).contains(&p),
            "observed order {p} from errors {e:?}"
        );
    }
}

/// (c') Tolerance proportionality (HNW I §II.4): with the error per step controlled to tol, the
/// global error of a 5(4) pair in local extrapolation scales like tol; 100× smaller tol must
/// give 100^(1 ± 0.3) = 25 … 400 times smaller error.
#[test]
fn global_error_proportional_to_tolerance() {
    let err = |tol: f64| {
        let r = run(&mut damped, &[1.0, 0.5], 20.0, 1.0, &opts(tol, tol * 1e-2));
        r.result.unwrap();
        max_err(&r.steps, &damped_exact)
    };
    let (coarse, fine) = (err(1e-6), err(1e-8));
    let ratio = coarse / fine;
    assert!(
        (25.0..400.0).contains(&ratio),
        "{coarse:e} / {fine:e} = {ratio}"
    );
}

/// (d) y' = −50 (y − cos t), y(0) = 0, from h0 = 1 (hλ = 50, far outside the stability region):
/// the error estimate rejects steps and the answer is still right to 1e-7 at rtol 1e-8.
#[test]
fn error_estimate_rejects_too_large_steps() {
    let mut f = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), Infallible> {
        dy[0] = -50.0 * (y[0] - t.cos());
        Ok(())
    };
    let exact = |t: f64| {
        let (s, c) = t.sin_cos();
        vec![(2500.0 * c + 50.0 * s - 2500.0 * (-50.0 * t).exp()) / 2501.0]
    };
    let o = Dopri5Options {
        h0: 1.0,
        ..opts(1e-8, 1e-10)
    };
    let r = run(&mut f, &[0.0], 2.0, 0.1, &o);
    let stats = r.result.unwrap();
    assert!(stats.rejected > 0, "{stats:?}");
    assert_eq!(stats.rhs_evals, 1 + 6 * (stats.accepted + stats.rejected));
    let e = max_err(&r.outs, &exact).max(max_err(&r.steps, &exact));
    assert!(e < 1e-7, "error {e:e}");
}

/// (e) An error of the right-hand side stops the integration and is returned.
#[test]
fn rhs_error_is_returned() {
    let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
        if t > 1.0 {
            return Err("mass matrix not positive definite");
        }
        dx[0] = -x[0];
        Ok(())
    };
    let r = run(&mut f, &[1.0], 5.0, 0.1, &opts(1e-8, 1e-10));
    assert_eq!(
        r.result,
        Err(Dopri5Error::Rhs("mass matrix not positive definite"))
    );
    assert!(r.steps.iter().all(|(t, _)| *t <= 1.0));
    assert!(r.outs.iter().all(|(t, _)| *t <= 1.0));
}

/// (f) A step callback returning false stops the run with `Stopped` at that step.
#[test]
fn step_callback_stops() {
    let mut work = Dopri5Work::new(2);
    let mut last_t = 0.0;
    let result = integrate(
        &mut oscillator,
        0.0,
        &[1.0, 0.0],
        10.0,
        0.1,
        &opts(1e-8, 1e-10),
        &mut work,
        &mut |_, _| {},
        &mut |t, _| {
            last_t = t;
            t < 1.0
        },
    );
    assert_eq!(result, Err(Dopri5Error::Stopped { t: last_t }));
    assert!((1.0..2.0).contains(&last_t), "{last_t}");
    let exact = oscillator_exact(last_t);
    assert!((work.state()[0] - exact[0]).abs() < 1e-6);
}

#[test]
fn max_steps_and_bad_input() {
    let o = Dopri5Options {
        max_steps: 5,
        ..opts(1e-10, 1e-12)
    };
    let r = run(&mut oscillator, &[1.0, 0.0], 10.0, 0.1, &o);
    assert!(
        matches!(r.result, Err(Dopri5Error::Failed(Dopri5Failure::MaxSteps { t })) if t > 0.0 && t < 10.0)
    );
    let r = run(&mut oscillator, &[1.0, 0.0], -1.0, 0.1, &o);
    assert!(matches!(
        r.result,
        Err(Dopri5Error::Failed(Dopri5Failure::BadInput { .. }))
    ));
    let mut work = Dopri5Work::new(3);
    let o = Dopri5Options::default();
    let res = integrate(
        &mut oscillator,
        0.0,
        &[1.0, 0.0],
        1.0,
        0.1,
        &o,
        &mut work,
        &mut |_, _| {},
        &mut |_, _| true,
    );
    assert!(matches!(
        res,
        Err(Dopri5Error::Failed(Dopri5Failure::BadInput { .. }))
    ));
    // t_end = t0: only the initial output.
    let r = run(&mut oscillator, &[1.0, 0.0], 0.0, 0.1, &o);
    assert_eq!(r.result.unwrap().accepted, 0);
    assert_eq!(r.outs, vec![(0.0, vec![1.0, 0.0])]);
}

mod versus_ode_solvers {
    use super::*;
    use ode_solvers::{DVector, Dopri5, OutputType, System};

    /// Van der Pol, μ = 1: nonlinear, not stiff.
    fn vdp(x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (1.0 - x[0] * x[0]) * x[1] - x[0];
    }

    struct Vdp;
    impl System<f64, DVector<f64>> for Vdp {
        fn system(&self, _t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
            vdp(y.as_slice(), dy.as_mut_slice());
        }
    }

    /// ode_solvers' `Dopri5` on Van der Pol from (2, 0) to t_end with the parameters adaptive.rs
    /// passes (0.9, 0.04, 0.2, 10; hinit): accepted and rejected steps, step times and states.
    fn theirs(t_end: f64, rtol: f64, atol: f64) -> (u64, u64, Vec<f64>, Vec<Vec<f64>>) {
        let mut s = Dopri5::from_param(
            Vdp,
            0.0,
            t_end,
            t_end,
            DVector::from_column_slice(&[2.0, 0.0]),
            rtol,
            atol,
            0.9,
            0.04,
            0.2,
            10.0,
            t_end,
            0.0,
            1_000_000,
            1000,
            OutputType::Sparse,
        );
        let st = s.integrate().unwrap();
        let ys = s.y_out().iter().map(|y| y.as_slice().to_vec()).collect();
        (
            st.accepted_steps as u64,
            st.rejected_steps as u64,
            s.x_out().clone(),
            ys,
        )
    }

    fn ours(t_end: f64, rtol: f64, atol: f64) -> (Dopri5Stats, Vec<f64>) {
        let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), Infallible> {
            vdp(x, dx);
            Ok(())
        };
        let r = run(&mut f, &[2.0, 0.0], t_end, t_end, &opts(rtol, atol));
        (r.result.unwrap(), r.outs.last().unwrap().1.clone())
    }

    /// (g) The same algorithm as ode_solvers' `Dopri5`: the first step is identical, later
    /// ones differ in the last digits (the error estimate is a sum that cancels to ~err·tol, so
    /// a different rounding order moves it by ~1e-7 relative and the step sequences drift
    /// apart), so the states are compared at every 10th of ode_solvers' step times by our run
    /// ending there: they agree to 1e-9, and the accepted-step counts to ±5 %.
    #[test]
    fn agrees_with_ode_solvers() {
        let t_end = 20.0;
        for (rtol, atol) in [(1e-6, 1e-8), (1e-8, 1e-10), (1e-10, 1e-12)] {
            let (acc, rej, tt, ty) = theirs(t_end, rtol, atol);
            let (stats, x_end) = ours(t_end, rtol, atol);
            let (na, nb) = (stats.accepted as f64, acc as f64);
            assert!(
                (na - nb).abs() <= 0.05 * nb,
                "accepted {na} vs {nb} at rtol {rtol:e}"
            );
            let diff = |a: &[f64], b: &[f64]| {
                a.iter()
                    .zip(b)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            };
            let mut max_diff = diff(&x_end, ty.last().unwrap());
            for j in (1..tt.len()).step_by(10) {
                max_diff = max_diff.max(diff(&ours(tt[j], rtol, atol).1, &ty[j]));
            }
            assert!(
                max_diff < 1e-9,
                "max difference {max_diff:e} at rtol {rtol:e}"
            );
            eprintln!(
                "rtol {rtol:e}: ours {} accepted {} rejected, ode_solvers {acc} accepted {rej} \
                 rejected; max state difference {max_diff:e}",
                stats.accepted, stats.rejected
            );
        }
    }
}
