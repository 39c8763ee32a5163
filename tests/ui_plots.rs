//! The workbench's plots: the envelope against a naive per-column loop, the Time-plots
//! export against `flexarm simulate --format csv` (built through the CLI's library path),
//! the time cursor shared by Time plots and Arm view, the Arm view's exaggeration, the
//! locus deduplication, ASCII / NO_COLOR screens, and every size without a panic.
#![cfg(feature = "tui")]

use flexarm::cli::sim::{SimArgs, simulate_command};
use flexarm::plot_axes::{MinMax, Span, envelope, nice_ticks};
use flexarm::scenario::Scenario;
use flexarm::sim::{Column, SimResult};
use flexarm::tui::action::Action;
use flexarm::tui::app::{App, LOCUS_GRID, LocusView, Pane, SimOutput, SimView};
use flexarm::tui::script::{run_script, screen_text};
use flexarm::tui::update::update;
use std::path::{Path, PathBuf};

/// The envelope the naive way: every sample put in column ⌊(t − x0)/(x1 − x0) · cols⌋
/// (the last column closed), min/max/first/last by a plain loop.
fn naive(t: &[f64], y: &[f64], x0: f64, x1: f64, cols: usize) -> Vec<Option<Span>> {
    let mut out: Vec<Option<Span>> = vec![None; cols];
    for (ti, yi) in t.iter().zip(y) {
        if *ti < x0 || *ti > x1 {
            continue;
        }
        let mut c = ((ti - x0) / (x1 - x0) * cols as f64).floor() as usize;
        if c >= cols {
            c = cols - 1;
        }
        out[c] = Some(match out[c] {
            None => Span {
                min: *yi,
                max: *yi,
                first: *yi,
                last: *yi,
            },
            Some(s) => Span {
                min: s.min.min(*yi),
                max: s.max.max(*yi),
                first: s.first,
                last: *yi,
            },
        });
    }
    out
}

#[test]
fn envelope_equals_min_max_per_column_of_a_naive_loop() {
    // Uneven times (some repeated), a signal with fast and slow parts.
    let mut t = Vec::new();
    let mut s = 0.0f64;
    for i in 0..20_011u64 {
        s += [0.0, 1e-4, 3e-4, 7e-4][(i * 2_654_435_761 % 4) as usize];
        t.push(s);
    }
    let y: Vec<f64> = t
        .iter()
        .enumerate()
        .map(|(i, x)| (37.0 * x).sin() + 0.3 * ((i * 7919 % 13) as f64 - 6.0))
        .collect();
    let m = MinMax::new(y.clone());
    let end = *t.last().unwrap();
    for (x0, x1) in [
        (0.0, end),
        (0.1 * end, 0.4 * end),
        (-1.0, 2.0 * end),
        (0.5 * end, 0.5 * end + 1e-3),
        (end - 0.01, end),
    ] {
        for cols in [1, 2, 7, 120, 240, 1000] {
            let fast = envelope(&t, &m, x0, x1, cols);
            assert_eq!(fast, naive(&t, &y, x0, x1, cols), "[{x0}, {x1}] in {cols}");
        }
    }
    // More columns than samples: empty columns stay empty.
    let e = envelope(&t[..5], &MinMax::new(y[..5].to_vec()), 0.0, t[4], 50);
    assert_eq!(e.iter().filter(|s| s.is_some()).count(), {
        let n = naive(&t[..5], &y[..5], 0.0, t[4], 50);
        n.iter().filter(|s| s.is_some()).count()
    });
}

#[test]
fn ticks_are_inside_the_range_and_one_two_five_apart() {
    for (lo, hi) in [(-3.7, 12.2), (0.0, 8.13e10), (1e-7, 3e-7), (-0.02, 0.0439)] {
        let t = nice_ticks(lo, hi, 6);
        assert!(
            t.values.len() >= 2 && t.values.len() <= 6,
            "{lo} {hi}: {t:?}"
        );
        for w in t.values.windows(2) {
            assert!(((w[1] - w[0]) / t.step - 1.0).abs() < 1e-9);
        }
        assert!(t.values[0] >= lo && *t.values.last().unwrap() <= hi);
        let decimals: Vec<usize> = t
            .labels
            .iter()
            .filter(|l| l.as_str() != "0")
            .map(|l| l.split(['.', 'e']).nth(1).map_or(0, |d| d.len()))
            .collect();
        assert!(decimals.windows(2).all(|w| w[0] == w[1]), "{:?}", t.labels);
    }
}

fn fig5_1_simulated() -> App {
    let mut app = App::open(Path::new("scenarios/fig5_1.toml")).unwrap();
    run_script(&mut app, "simulate\n", "test", (80, 24), None).unwrap();
    assert!(app.sim.is_some(), "{}", app.status);
    app
}

fn cli_csv(
    model: Option<flexarm::sim::Model>,
    integrator: Option<flexarm::sim::Integrator>,
) -> String {
    simulate_command(&SimArgs {
        scenario: PathBuf::from("scenarios/fig5_1.toml"),
        format: flexarm::cli::Format::Csv,
        out: None,
        sets: Vec::new(),
        plot: None,
        model,
        integrator,
        every: 1,
    })
    .unwrap()
}

/// `x` on Time plots writes the run as `flexarm simulate --format csv` does, row for row
/// (the same header and numbers), the linear overlay's columns after it as the CLI's
/// linear run (`--model linear --integrator exact`) writes them.
#[test]
fn time_plots_export_equals_the_cli_csv_row_for_row() {
    let app = fig5_1_simulated();
    let t = app.table(Pane::TimePlots).unwrap();
    assert_eq!(app.table(Pane::ArmView).unwrap(), t);
    let ours = t.to_csv();
    let main = cli_csv(None, None);
    let lin = cli_csv(
        Some(flexarm::sim::Model::Linear),
        Some(flexarm::sim::Integrator::Exact),
    );
    let (ours, main, lin): (Vec<&str>, Vec<&str>, Vec<&str>) = (
        ours.lines().collect(),
        main.lines().collect(),
        lin.lines().collect(),
    );
    assert_eq!(ours.len(), main.len());
    assert_eq!(main.len(), lin.len());
    let ncol = main[0].split(',').count();
    for (i, ((o, m), l)) in ours.iter().zip(&main).zip(&lin).enumerate() {
        let o: Vec<&str> = o.split(',').collect();
        let m: Vec<&str> = m.split(',').collect();
        let l: Vec<&str> = l.split(',').collect();
        assert_eq!(&o[..ncol], &m[..], "row {i}");
        if i == 0 {
            let names: Vec<String> = l[1..].iter().map(|n| format!("{n}_linear")).collect();
            assert_eq!(
                o[ncol..],
                names.iter().map(String::as_str).collect::<Vec<_>>()[..]
            );
        } else {
            assert_eq!(&o[ncol..], &l[1..], "row {i}");
        }
    }
}

#[test]
fn the_time_cursor_is_shared_and_steps_as_documented() {
    let mut app = fig5_1_simulated();
    let n = app.sim.as_ref().unwrap().times.len();
    let _ = update(&mut app, Action::FocusPane(Pane::TimePlots.index()));
    let step = |app: &mut App, forward, coarse| {
        let before = app.sim.as_ref().unwrap().sample;
        let _ = update(app, Action::Cursor { forward, coarse });
        app.sim.as_ref().unwrap().sample as i64 - before as i64
    };
    // Whole run shown: fine = n/240 samples (at least 1), coarse = n/20.
    let fine = ((n as f64) / 240.0).round().max(1.0) as i64;
    assert_eq!(step(&mut app, true, false), fine);
    assert_eq!(
        step(&mut app, true, true),
        ((n as f64) / 20.0).round() as i64
    );
    assert_eq!(step(&mut app, false, false), -fine);
    // The Arm view shows the same time; its l is the fine step.
    let t = app.sim.as_ref().unwrap().time();
    let _ = update(&mut app, Action::FocusPane(Pane::ArmView.index()));
    let screen = screen_text(&app, 120, 40);
    assert!(
        screen.contains(&format!("t = {}", short(t))),
        "{t}\n{screen}"
    );
    let s0 = app.sim.as_ref().unwrap().sample as i64;
    let _ = update(&mut app, Action::Right);
    assert_eq!(app.sim.as_ref().unwrap().sample as i64, s0 + fine);
    let _ = update(&mut app, Action::Left);
    assert_eq!(app.sim.as_ref().unwrap().sample as i64, s0);
    // Zoomed in 8 times, a fine step is a sample when the window holds < 240 of them,
    // and the cursor never leaves the run.
    let _ = update(&mut app, Action::FocusPane(Pane::TimePlots.index()));
    for _ in 0..8 {
        let _ = update(&mut app, Action::Zoom(0.5));
    }
    let (lo, hi) = app.sim.as_ref().unwrap().window_samples();
    let s = app.sim.as_ref().unwrap().sample;
    assert!(
        s >= lo && s < hi,
        "cursor {s} outside the window {lo}..{hi}"
    );
    assert_eq!(step(&mut app, true, false), 1);
    for _ in 0..3 {
        let _ = update(&mut app, Action::Zoom(2.0));
    }
    // 1/32 of the run shown: 20 coarse steps cross a window, 640 the whole run.
    for _ in 0..700 {
        let _ = update(
            &mut app,
            Action::Cursor {
                forward: true,
                coarse: true,
            },
        );
    }
    let v = app.sim.as_ref().unwrap();
    assert_eq!(v.sample, n - 1);
    let (lo, hi) = v.window_samples();
    assert!(
        v.sample >= lo && v.sample < hi,
        "the window follows the cursor"
    );
}

fn short(x: f64) -> String {
    // The readout format of the panes (4 significant digits).
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let d = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    format!("{x:.d$}")
}

#[test]
fn the_arm_view_exaggerates_deflections_visibly_and_plus_doubles() {
    let mut app = fig5_1_simulated();
    let v = app.sim.as_ref().unwrap();
    let reach: f64 = v.out.arm.params.links.iter().map(|l| l.length).sum();
    let peak = v
        .out
        .main
        .column("end_point_deflection")
        .unwrap()
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()));
    let k = v.auto_exaggeration;
    // A 1-2-5 factor not above 10 % of the reach / peak, and within 2.5 times of it.
    assert!(
        k * peak <= 0.1 * reach * (1.0 + 1e-12),
        "{k} {peak} {reach}"
    );
    assert!(k * peak >= 0.04 * reach || k == 1.0, "{k} {peak} {reach}");
    let _ = update(&mut app, Action::FocusPane(Pane::ArmView.index()));
    let _ = update(&mut app, Action::Zoom(0.5));
    assert_eq!(app.sim.as_ref().unwrap().exaggeration, 2.0 * k);
    let _ = update(&mut app, Action::Zoom(2.0));
    let _ = update(&mut app, Action::Zoom(2.0));
    assert_eq!(app.sim.as_ref().unwrap().exaggeration, 0.5 * k);
    // The tip of the drawn shape is off the rigid tip by the exaggerated deflection.
    let _ = update(&mut app, Action::Zoom(0.5));
    for _ in 0..7 {
        let _ = update(
            &mut app,
            Action::Cursor {
                forward: true,
                coarse: true,
            },
        );
    }
    let v = app.sim.as_ref().unwrap();
    let (tip, rigid) = (v.shape.last().unwrap(), v.rigid.last().unwrap());
    let off = (tip.0 - rigid.0).hypot(tip.1 - rigid.1);
    let d = v.value("end_point_deflection").unwrap().abs();
    assert!(
        (off - k * d).abs() <= 1e-6 * reach + 1e-3 * k * d,
        "drawn {off}, expected {} x {d}",
        k
    );
    let screen = screen_text(&app, 80, 24);
    assert!(screen.contains(&format!("x {k:.0}")), "{screen}");
    assert!(
        screen.contains("tip (") && screen.contains("θ1"),
        "{screen}"
    );
}

#[test]
fn ascii_and_no_colour_screens_keep_the_two_curves_apart() {
    let mut app = fig5_1_simulated();
    app.ascii = true;
    app.color = false;
    let _ = update(&mut app, Action::FocusPane(Pane::TimePlots.index()));
    let s = screen_text(&app, 80, 24);
    let plot: String = s.lines().skip(1).take(18).collect::<Vec<_>>().join("\n");
    assert!(plot.is_ascii(), "{plot}");
    assert!(plot.contains('*') && plot.contains('+'), "{plot}");
    assert!(s.contains("t [s]") && s.contains("nonlinear") && s.contains("linear"));
    for pane in [Pane::ArmView, Pane::RootLocus] {
        let _ = update(&mut app, Action::FocusPane(pane.index()));
        let s = screen_text(&app, 80, 24);
        let body: String = s.lines().skip(1).take(18).collect::<Vec<_>>().join("\n");
        assert!(body.is_ascii(), "{pane:?}\n{body}");
    }
}

/// A 10⁵-point synthetic sweep: the plot's points are the sweep's dominant poles, one per
/// grid cell, as many as the distinct cells counted naively.
#[test]
fn the_locus_keeps_one_point_per_cell() {
    let points = synthetic_sweep(100_000);
    let of = flexarm::report::Of {
        name: "synthetic",
        units: flexarm::units::UnitSystem::Si,
    };
    let l = LocusView::new(of, "control.omega".into(), points.clone());
    let (bx, by) = l.bounds;
    let cell = |(x, y): (f64, f64)| {
        let c = |v: f64, lo: f64, hi: f64| {
            (((v - lo) / (hi - lo) * LOCUS_GRID as f64).floor() as usize).min(LOCUS_GRID - 1)
        };
        (c(x, bx[0], bx[1]), c(y, by[0], by[1]))
    };
    let mut cells = std::collections::HashSet::new();
    for p in &points {
        for q in p.poles.iter().take(1) {
            if q.re <= 0.0 {
                cells.insert(cell((q.re, q.im)));
            }
        }
    }
    assert_eq!(l.dots[0].len(), cells.len());
    let mut seen = std::collections::HashSet::new();
    for d in &l.dots[0] {
        assert!(seen.insert(cell(*d)), "two points in one cell");
    }
    assert!(l.dots[0].len() < 100_000);
    assert!(
        !l.rhp.is_empty(),
        "the synthetic sweep crosses into the RHP"
    );
}

/// A synthetic sweep of `n` points: a pair moving from −5 ± 2j across to +1 ± 8j.
pub fn synthetic_sweep(n: usize) -> Vec<flexarm::study::sweep::SweepPoint> {
    (0..n)
        .map(|i| {
            let s = i as f64 / n.max(2) as f64;
            let pole = |k: usize, re: f64, im: f64| flexarm::spectrum::Pole {
                index: k,
                re,
                im,
                magnitude: re.hypot(im),
                damping: Some(-re / re.hypot(im)),
            };
            let (re, im) = (-5.0 + 6.0 * s, 2.0 + 6.0 * s);
            flexarm::study::sweep::SweepPoint {
                value: 1.0 + s,
                poles: vec![pole(1, re, im), pole(2, re - 3.0, 0.5 * im)],
                max_re: re,
            }
        })
        .collect()
}

#[test]
fn every_size_renders_without_a_panic() {
    let mut app = fig5_1_simulated();
    let _ = run_script(
        &mut app,
        "sweep control.omega 200 1200 5\n",
        "t",
        (80, 24),
        None,
    );
    for pane in [Pane::TimePlots, Pane::ArmView, Pane::RootLocus] {
        let _ = update(&mut app, Action::FocusPane(pane.index()));
        for (w, h) in [
            (0, 0),
            (1, 1),
            (20, 5),
            (60, 16),
            (61, 17),
            (80, 24),
            (133, 41),
            (500, 200),
        ] {
            for ascii in [false, true] {
                app.ascii = ascii;
                let _ = screen_text(&app, w, h);
            }
        }
    }
    // A run of one sample and one of none.
    let arm = Scenario::default_scenario().resolved().unwrap();
    let arm = flexarm::model::arm::twolink::TwoLink::new(arm.arm().unwrap().clone());
    for rows in [vec![], vec![vec![0.0, 1.0]]] {
        let main = SimResult {
            columns: vec![
                Column {
                    name: "t".into(),
                    unit: "s".into(),
                },
                Column {
                    name: "theta1".into(),
                    unit: "deg".into(),
                },
            ],
            rows,
            stats: Default::default(),
            label: "one".into(),
        };
        app.sim = Some(SimView::new(SimOutput {
            main,
            linear: None,
            arm: arm.clone(),
        }));
        for pane in [Pane::TimePlots, Pane::ArmView] {
            let _ = update(&mut app, Action::FocusPane(pane.index()));
            for key in [
                Action::Cursor {
                    forward: true,
                    coarse: true,
                },
                Action::Zoom(0.5),
                Action::Left,
                Action::Down,
            ] {
                let _ = update(&mut app, key);
                let _ = screen_text(&app, 80, 24);
            }
        }
    }
}
