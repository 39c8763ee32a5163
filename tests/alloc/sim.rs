//! The simulator's right-hand side (torque law and `Eom::accelerations_into`) and a whole
//! RK4 step make no allocation, with and without gravity feed-forward; a point of a GRG
//! root locus (`sweep_control`) allocates only its result row.

use super::allocations;
use flexarm::scenario::Scenario;
use flexarm::sim::Eom;
use flexarm::sim::control::Control;
use flexarm::sim::rk4::{Rk4Work, rk4_step};
use flexarm::study::sweep::{linspace, sweep_control};
use std::sync::atomic::AtomicBool;

fn example3(sets: &[&str]) -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/example3.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(std::path::Path::new(path))
        .unwrap()
        .with_sets(&sets)
        .unwrap()
}

#[test]
fn rhs_and_rk4_step_do_not_allocate() {
    for (sets, feedforward) in [
        (&["arm.modes_per_link=2"][..], false),
        (
            &[
                "arm.modes_per_link=8",
                "arm.formulation.preset=\"consistent\"",
                "arm.gravity=1.0",
            ][..],
            true,
        ),
    ] {
        let a = flexarm::study::analyse(&example3(sets)).unwrap();
        let eom = Eom::new(a.arm.clone());
        let dof = eom.dof();
        let control = Control {
            gains: a.gains.clone(),
            op: vec![0.0; dof],
            parabola: None,
            step: [0.1, -0.1],
            limit: Some([5.0, 5.0]),
            gravity_feedforward: feedforward,
        };
        let mut work = eom.work();
        let mut rhs = |t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), ()> {
            let tau = control.torque(&eom.arm, t, x);
            let (pos, vel) = x.split_at(dof);
            let (dpos, dvel) = dx.split_at_mut(dof);
            dpos.copy_from_slice(vel);
            eom.accelerations_into(&mut work, pos, vel, tau, dvel)
                .then_some(())
                .ok_or(())
        };
        let mut x: Vec<f64> = (0..2 * dof)
            .map(|i| 0.01 * (i as f64 + 1.0).sin())
            .collect();
        let mut dx = vec![0.0; 2 * dof];
        let mut rk = Rk4Work::new(2 * dof);
        let (count, r) = allocations(|| rhs(0.0, &x, &mut dx));
        r.unwrap();
        assert_eq!(
            count, 0,
            "{sets:?}: {count} allocations per right-hand side"
        );
        let (count, r) = allocations(|| rk4_step(&mut rhs, 0.0, 1e-3, &mut x, &mut rk));
        r.unwrap();
        assert_eq!(count, 0, "{sets:?}: {count} allocations per RK4 step");
        assert!(x.iter().all(|v| v.is_finite()));
    }
}

/// 110 points cost as many allocations more than 10 as they have more non-empty rows of
/// dominant poles (one allocation each); model, work spaces and the result vector are made
/// once per sweep.
#[test]
fn a_locus_point_allocates_only_its_result_row() {
    let s = example3(&[]).resolved().unwrap();
    let never = AtomicBool::new(false);
    let run = |points: usize| {
        let values = linspace(1.0, 8.0, points);
        let (count, r) =
            allocations(|| sweep_control(&s, "control.omega", &values, &mut |_, _| {}, &never));
        let rows = r.unwrap();
        assert_eq!(rows.len(), points);
        (count, rows.iter().filter(|p| !p.poles.is_empty()).count())
    };
    run(1); // warm-up: the thread's eigenvalue work space is made on first use
    let ((few, rows_few), (many, rows_many)) = (run(10), run(110));
    assert!(
        rows_many - rows_few >= 90,
        "{rows_few} and {rows_many} rows"
    );
    assert_eq!(
        many - few,
        rows_many - rows_few,
        "{few} allocations for 10 points, {many} for 110"
    );
}
