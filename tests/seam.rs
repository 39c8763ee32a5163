//! The typed seam (issue 10): overrides are applied together, so their order does not
//! matter; a saved scenario loads and resolves to the same values (a property over random
//! valid scenarios, arms and beams); a controller or a simulation can be added in one step.

use flexarm::design::{ControllerSpec, Method};
use flexarm::scenario::{self, Document, Override, Scenario};
use flexarm::sim::{Input, Integrator, Model};
use proptest::prelude::*;
use std::path::Path;

fn scenario_path(name: &str) -> String {
    format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Load a file with `--set` strings in the given order; the error text on failure.
fn load_with(name: &str, sets: &[&str]) -> Result<scenario::Loaded, String> {
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(Path::new(&scenario_path(name)), &overrides).map_err(|e| e.to_string())
}

/// Every permutation of `items` (Heap's algorithm; n! of them).
fn permutations<T: Clone>(items: &[T]) -> Vec<Vec<T>> {
    fn heap<T: Clone>(k: usize, a: &mut Vec<T>, out: &mut Vec<Vec<T>>) {
        if k <= 1 {
            out.push(a.clone());
            return;
        }
        for i in 0..k {
            heap(k - 1, a, out);
            let j = if k.is_multiple_of(2) { i } else { 0 };
            a.swap(j, k - 1);
        }
    }
    let mut a = items.to_vec();
    let mut out = Vec::new();
    heap(a.len(), &mut a, &mut out);
    out
}

/// The case: a search range moved past its old upper end works in either order.
#[test]
fn search_range_overrides_in_either_order() {
    let a = load_with(
        "girvin_tapb3.toml",
        &["beam.search.poles.from=400", "beam.search.poles.to=500"],
    )
    .unwrap();
    let b = load_with(
        "girvin_tapb3.toml",
        &["beam.search.poles.to=500", "beam.search.poles.from=400"],
    )
    .unwrap();
    assert_eq!(a, b);
}

/// Any permutation of a set of overrides (distinct keys, some creating tables, some that
/// are only valid together) gives the same scenario and the same resolved values.
#[test]
fn any_permutation_of_overrides_gives_the_same_result() {
    let sets = [
        "control.method=\"lqr\"",
        "control.r=[2.0, 3.0]",
        "arm.links[1].ei=0.5",
        "simulation.input.kind=\"impulse\"",
        "simulation.input.joint=\"elbow\"",
    ];
    let all = permutations(&sets);
    assert_eq!(all.len(), 120);
    let first = load_with("example3.toml", &all[0]).unwrap();
    for p in &all[1..] {
        assert_eq!(load_with("example3.toml", p).unwrap(), first, "{p:?}");
    }
    let r = &first.resolved;
    assert_eq!(r.control.method(), Method::Lqr);
    let ControllerSpec::Lqr { r: weight, .. } = &r.control else {
        panic!("expected LQR, got {:?}", r.control);
    };
    assert_eq!((weight[(0, 0)], weight[(1, 1)]), (2.0, 3.0));
    let plan = r.simulation.as_ref().expect("a simulation was added");
    assert!(matches!(plan.input, Input::Impulse { .. }));
    // The defaults of a simulation added in one step (README, "Scenario defaults").
    assert_eq!((plan.t_end, plan.dt), (10.0, 0.001));
    assert_eq!(
        (plan.model, plan.integrator),
        (Model::Nonlinear, Integrator::Rk4)
    );
}

/// A rule broken only by one order of two overrides of the SAME key: the last one wins,
/// as on a shell command line.
#[test]
fn the_last_override_of_a_key_wins() {
    let a = load_with("example3.toml", &["control.omega=5", "control.omega=6"]).unwrap();
    let b = load_with("example3.toml", &["control.omega=6"]).unwrap();
    assert_eq!(a, b);
}

/// A controller added to a scenario that has none, in one `--set` (an inline table).
#[test]
fn a_controller_is_added_in_one_step() {
    let l = load_with(
        "fig5_4a.toml",
        &["control={method=\"grg\", omega=[4, 4], zeta=[0.7, 0.7]}"],
    )
    .unwrap();
    let (rigid, diagonal) = l.resolved.control.rigid().expect("a rigid design");
    assert!(!diagonal);
    assert_eq!((rigid.omega, rigid.zeta), ([4.0, 4.0], [0.7, 0.7]));
}

/// An error after overrides names the `--set` that set the key, not the file.
#[test]
fn an_error_names_the_override_that_caused_it() {
    let e = load_with("example3.toml", &["control.zeta=[0.7, -1]"]).unwrap_err();
    assert!(
        e.starts_with("--set control.zeta=[0.7, -1]: control.zeta[1]: must be > 0"),
        "{e}"
    );
    // A key the overrides did not touch is located in the file.
    let path = scenario_path("example3.toml");
    let mut doc = Document::read(Path::new(&path)).unwrap();
    doc.apply(&[Override::parse("control.method=\"robust\"").unwrap()])
        .unwrap();
    let e = doc.load().unwrap_err();
    assert_eq!(e.key, "control.targets");
    assert_eq!(e.origin, path);
    assert!(e.line > 0, "{e}");
}

// ---------------------------------------------------------------------------------------
// Property: save → load → resolve is the identity
// ---------------------------------------------------------------------------------------

/// A positive number spread over six decades (any f64 bit pattern in that range).
fn pos() -> impl Strategy<Value = f64> {
    (1e-3f64..1e3).prop_map(|x| x * 1.000_000_1)
}

fn link() -> impl Strategy<Value = String> {
    prop_oneof![
        (pos(), pos(), pos()).prop_map(|(l, ei, mu)| format!(
            "[[arm.links]]\nlength = {l:?}\nei = {ei:?}\nmass_per_length = {mu:?}\n"
        )),
        (pos(), pos(), pos(), 0.0f64..0.99).prop_map(|(l, e, rho, ratio)| format!(
            "[[arm.links]]\nlength = {l:?}\nyoungs_modulus = {e:?}\ndensity = {rho:?}\n\
             outer_diameter = 0.05\ninner_diameter = {:?}\n",
            0.05 * ratio
        )),
    ]
}

fn control() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        (
            pos(),
            pos(),
            0.1f64..2.0,
            0.1f64..2.0,
            -90.0f64..90.0,
            any::<bool>()
        )
            .prop_map(|(w1, w2, z1, z2, t, diag)| format!(
                "[control]\nmethod = \"{}\"\nomega = [{w1:?}, {w2:?}]\nzeta = [{z1:?}, {z2:?}]\n\
                 design_theta2 = {t:?}\nangle_feedback = \"rigid\"\n",
                if diag { "rigid-diagonal" } else { "grg" }
            )),
        (pos(), pos())
            .prop_map(|(r1, r2)| format!("[control]\nmethod = \"lqr\"\nr = [{r1:?}, {r2:?}]\n")),
        Just("[control]\nmethod = \"simon-mitter\"\nbase = \"none\"\n".to_string()),
    ]
}

fn simulation() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        (pos(), pos(), -5.0f64..5.0, any::<bool>()).prop_map(|(t, dt, m, elbow)| format!(
            "[simulation]\nmodel = \"linear\"\nintegrator = \"dopri5\"\nt_end = {t:?}\n\
             dt = {dt:?}\nrtol = 1e-9\n[simulation.input]\nkind = \"impulse\"\n\
             joint = \"{}\"\nmagnitude = {m:?}\n",
            if elbow { "elbow" } else { "shoulder" }
        )),
        (pos(), -30.0f64..30.0, 10.0f64..20.0).prop_map(|(d, a, b)| format!(
            "[simulation]\nt_end = 1.0\ndt = 0.001\ntorque_limit = [5.0, 2.5]\n\
             [simulation.input]\nkind = \"double-parabola\"\nmagnitude = {b:?}\n\
             duration = {d:?}\nstart = {a:?}\n"
        )),
    ]
}

fn arm_scenario() -> impl Strategy<Value = String> {
    (
        1usize..=8,
        (0.0f64..2.0, 0.0f64..1.0, 0.0f64..20.0),
        (-180.0f64..180.0, -180.0f64..180.0),
        prop_oneof![Just("consistent"), Just("maizza-neto-1974")],
        prop_oneof![Just("si"), Just("english"), Just("nondimensional")],
        (link(), link()),
        control(),
        simulation(),
    )
        .prop_map(
            |(n, (mj, jm, g), (t1, t2), preset, units, (l1, l2), c, s)| {
                format!(
                    "name = \"random arm\"\nunits = \"{units}\"\n[arm]\nmodes_per_link = {n}\n\
                 joint_mass = {mj:?}\nmotor_inertia = {jm:?}\ngravity = {g:?}\n\
                 theta1 = {t1:?}\ntheta2 = {t2:?}\n[arm.formulation]\npreset = \"{preset}\"\n\
                 [arm.payload]\nmass = 0.1\ninertia = 0.001\nlength = 0.05\n{l1}{l2}{c}{s}"
                )
            },
        )
}

fn beam_scenario() -> impl Strategy<Value = String> {
    let boundary = prop_oneof![
        Just("pinned-free"),
        Just("clamped-free"),
        Just("pinned-pinned"),
        Just("free-free")
    ];
    let chain = prop_oneof![
        prop::collection::vec((pos(), pos(), pos()), 1..6).prop_map(|els| els
            .iter()
            .map(|(l, mu, ei)| format!(
                "[[beam.elements]]\nlength = {l:?}\nmass_per_length = {mu:?}\nei = {ei:?}\n"
            ))
            .collect::<String>()),
        (pos(), 0.2f64..1.0, 2usize..40, any::<bool>()).prop_map(|(l, ratio, n, equal)| format!(
            "[beam.taper]\nlength = {l:?}\nbase_width = 0.75\ntip_width = {:?}\n\
             height = 1.0\nyoungs_modulus = 1e7\ndensity = 0.0955\nelements = {n}\n\
             discretization = \"{}\"\n",
            0.75 * ratio,
            if equal { "equal" } else { "half-end" }
        )),
    ];
    (boundary, (0.0f64..1.0, 0.0f64..1.0), chain, 1.0f64..100.0).prop_map(
        |(b, (hub, tip), chain, top)| {
            format!(
                "name = \"random beam\"\nunits = \"consistent\"\n[beam]\nboundary = \"{b}\"\n\
                 hub_inertia = {hub:?}\ntip_mass = {tip:?}\n{chain}\
                 [beam.search]\npoles = {{ from = 0.5, to = {top:?} }}\n\
                 [limits]\nroot_intervals = 9007199254740992\n"
            )
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// A random valid arm scenario: its saved text loads back to the same document, and the
    /// saved copy resolves to the same typed values as the original.
    #[test]
    fn arm_save_load_resolve_is_the_identity(text in arm_scenario()) {
        let s = Scenario::from_toml_str(&text, "<generated>").map_err(|e| {
            TestCaseError::fail(format!("{e}\n{text}"))
        })?;
        let saved = s.to_toml_string();
        let back = Scenario::from_toml_str(&saved, "<saved>").unwrap();
        prop_assert_eq!(&back, &s);
        prop_assert_eq!(back.resolved().unwrap(), s.resolved().unwrap());
    }

    /// The same for a random valid beam scenario (element chains and tapers).
    #[test]
    fn beam_save_load_resolve_is_the_identity(text in beam_scenario()) {
        let s = Scenario::from_toml_str(&text, "<generated>").map_err(|e| {
            TestCaseError::fail(format!("{e}\n{text}"))
        })?;
        let back = Scenario::from_toml_str(&s.to_toml_string(), "<saved>").unwrap();
        prop_assert_eq!(&back, &s);
        prop_assert_eq!(back.resolved().unwrap(), s.resolved().unwrap());
    }
}
