//! What a resolved design used that the scenario did not say (LQR's Q = I and R = I,
//! Simon-Mitter's base "none", no shifts and the split of the repeated rigid-body poles),
//! and warnings about the closed loop it left: poles with almost no damping (ζ below
//! [`UNDAMPED_ZETA`]) and a dominant pole slower than [`SLOW_RATIO`] of the open-loop first
//! flexible frequency. Terminal-free: the workbench prints [`DesignNote::message`], the CLI
//! prints [`DesignNote::warnings`] as notes. Frequencies in rad/s (nondimensional
//! scenarios: units of w_d).

use super::{ControllerSpec, ShiftBase, simon_mitter};
use crate::linalg::C64;
use crate::scenario::ControlSpec;

/// Closed-loop poles with ζ = −re/|λ| below this are reported as (almost) undamped.
pub const UNDAMPED_ZETA: f64 = 0.01;

/// A dominant pole with |λ| below this fraction of the open-loop first flexible frequency
/// is reported as slow.
pub const SLOW_RATIO: f64 = 0.1;

/// States of the rigid body of a two-link arm (two joint angles and their rates): the
/// open-loop poles past the `RIGID_STATES` of lowest magnitude are the flexible ones.
pub const RIGID_STATES: usize = 4;

/// A warning about the closed loop a design left.
#[derive(Debug, Clone, PartialEq)]
pub enum PoleWarning {
    /// Poles (upper half plane, im ≥ 0) with ζ < [`UNDAMPED_ZETA`] (ζ = 0 at the origin;
    /// right-half-plane poles have ζ < 0 and are listed too).
    Undamped {
        /// The poles, as in the sorted closed-loop spectrum.
        poles: Vec<C64>,
    },
    /// The slowest dominant pole has |λ| < [`SLOW_RATIO`] × the open-loop first flexible
    /// frequency.
    Slow {
        /// The pole.
        pole: C64,
        /// The open-loop first flexible frequency |λ| [rad/s or w_d].
        first_flexible: f64,
    },
}

/// ζ = −re/|λ|, 0 at the origin.
pub fn damping(z: C64) -> f64 {
    let m = z.norm();
    if m > 0.0 { -z.re / m } else { 0.0 }
}

/// The open-loop first flexible frequency: |λ| of the open-loop pole that comes after the
/// [`RIGID_STATES`] poles of lowest magnitude (`None` when there are no more poles).
pub fn first_flexible(open: &[C64]) -> Option<f64> {
    let mut m: Vec<f64> = open.iter().map(|z| z.norm()).collect();
    m.sort_by(f64::total_cmp);
    m.get(RIGID_STATES).copied()
}

/// The slowest dominant pole ([`crate::spectrum::dominant`]: of lowest magnitude) of a
/// sorted closed-loop spectrum.
pub fn slowest_dominant(closed: &[C64]) -> Option<C64> {
    crate::spectrum::dominant(closed)
        .into_iter()
        .map(|i| closed[i])
        .min_by(|a, b| a.norm().total_cmp(&b.norm()))
}

/// The warnings about a closed loop (`closed`) against its open loop (`open`): the
/// undamped poles, then a slow dominant pole (only when it is not undamped itself).
pub fn pole_warnings(open: &[C64], closed: &[C64]) -> Vec<PoleWarning> {
    let mut out = Vec::new();
    let undamped: Vec<C64> = closed
        .iter()
        .copied()
        .filter(|z| z.im >= 0.0 && damping(*z) < UNDAMPED_ZETA)
        .collect();
    if !undamped.is_empty() {
        out.push(PoleWarning::Undamped {
            poles: undamped.clone(),
        });
    }
    if let (Some(pole), Some(first_flexible)) = (slowest_dominant(closed), first_flexible(open))
        && pole.norm() < SLOW_RATIO * first_flexible
        && !undamped.contains(&C64::new(pole.re, pole.im.abs()))
    {
        out.push(PoleWarning::Slow {
            pole,
            first_flexible,
        });
    }
    out
}

/// `x` with a rounding residue below half the last printed digit (`decimals`) shown as 0
/// (not `-0.0000`).
fn clean(x: f64, decimals: i32) -> f64 {
    if x.abs() < 0.5 * 10f64.powi(-decimals) {
        0.0
    } else {
        x
    }
}

/// A pole in ASCII, 4 decimals: `-1.0003`, `-31.7276+-10635.9431j` (a conjugate pair).
pub fn pole_text(z: C64) -> String {
    if z.im == 0.0 {
        format!("{:.4}", clean(z.re, 4))
    } else {
        format!("{:.4}+-{:.4}j", clean(z.re, 4), z.im.abs())
    }
}

impl PoleWarning {
    /// The warning in words (ASCII), frequencies in `unit` (`rad/s`, `w_d`).
    pub fn text(&self, unit: &str) -> String {
        match self {
            PoleWarning::Undamped { poles } => {
                let shown: Vec<String> = poles
                    .iter()
                    .take(4)
                    .map(|z| format!("{} (zeta {:.4})", pole_text(*z), clean(damping(*z), 4)))
                    .collect();
                let more = poles.len().saturating_sub(4);
                format!(
                    "{} pole(s) left undamped (zeta < {UNDAMPED_ZETA}): {}{} {unit}",
                    poles.len(),
                    shown.join(", "),
                    if more > 0 {
                        format!(" and {more} more")
                    } else {
                        String::new()
                    }
                )
            }
            PoleWarning::Slow {
                pole: z,
                first_flexible,
            } => format!(
                "the dominant pole {} (|lambda| {:.4} {unit}) is slower than a tenth of the \
                 open-loop first flexible frequency {:.4} {unit}",
                pole_text(*z),
                z.norm(),
                first_flexible
            ),
        }
    }
}

/// What a design used that the scenario left to defaults, and what it left in the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignNote {
    /// The method's name (`lqr`, `simon-mitter`).
    pub method: &'static str,
    /// The defaults it used, in words (`Q = I (12 x 12)`, `base = none`).
    pub defaults: Vec<String>,
    /// The keys that set them (`control.q`).
    pub keys: Vec<&'static str>,
    /// Anything the design added on its own (the split of repeated poles), in words.
    pub added: Option<String>,
    /// Warnings about the closed loop.
    pub warnings: Vec<PoleWarning>,
    /// The unit of the poles and frequencies (`rad/s`, `w_d`).
    pub unit: &'static str,
}

impl DesignNote {
    /// The note of a resolved design `spec` whose scenario said `given` (the `[control]`
    /// table as written, before any default), with its open and closed loops (poles in
    /// `unit`).
    pub fn of(
        spec: &ControllerSpec,
        given: Option<&ControlSpec>,
        open: &[C64],
        closed: Option<&[C64]>,
        unit: &'static str,
    ) -> DesignNote {
        let mut defaults = Vec::new();
        let mut keys = Vec::new();
        let mut added = None;
        match spec {
            ControllerSpec::Lqr { q, r } => {
                if given.is_none_or(|c| c.q.is_none()) {
                    defaults.push(identity_or("Q", q));
                    keys.push("control.q");
                }
                if given.is_none_or(|c| c.r.is_none()) {
                    defaults.push(identity_or("R", r));
                    keys.push("control.r");
                }
            }
            ControllerSpec::SimonMitter { base, shifts } => {
                if given.is_none_or(|c| c.base.is_none()) {
                    defaults.push(format!("base = {}", base_name(base)));
                    keys.push("control.base");
                }
                if shifts.is_empty() {
                    defaults.push("no shifts".into());
                    keys.push("control.shift");
                }
                if matches!(base, ShiftBase::None) && simon_mitter::has_repeated(open) {
                    let [w1, w2] = simon_mitter::DEFAULT_SPLIT;
                    added = Some(format!(
                        "the repeated rigid-body poles were first split to +-{w1}j, +-{w2}j \
                         {unit} (rigid stiffness feedback, simon_mitter::DEFAULT_SPLIT)"
                    ));
                }
            }
            ControllerSpec::Grg(r) | ControllerSpec::RigidDiagonal(r) => {
                if given.is_none_or(|c| c.design_theta2.is_none()) {
                    defaults.push(format!(
                        "design_theta2 = arm.theta2 = {:.4} deg",
                        r.design_theta2.to_degrees()
                    ));
                    keys.push("control.design_theta2");
                }
            }
            ControllerSpec::None | ControllerSpec::Gains(_) | ControllerSpec::Robust { .. } => {}
        }
        DesignNote {
            method: spec.method().name(),
            defaults,
            keys,
            added,
            warnings: closed.map(|c| pole_warnings(open, c)).unwrap_or_default(),
            unit,
        }
    }

    /// One line (ASCII): `lqr with default Q = I (12 x 12), R = I (2 x 2) (set control.q /
    /// control.r to choose); warning: ...`.
    pub fn message(&self) -> String {
        let mut s = self.method.to_string();
        if !self.defaults.is_empty() {
            s.push_str(&format!(
                " with default {} (set {} to choose)",
                self.defaults.join(", "),
                self.keys.join(" / ")
            ));
        }
        if let Some(a) = &self.added {
            s.push_str(&format!("; {a}"));
        }
        for w in &self.warnings {
            s.push_str(&format!("; warning: {}", w.text(self.unit)));
        }
        s
    }
}

fn identity_or(name: &str, m: &nalgebra::DMatrix<f64>) -> String {
    let n = m.nrows();
    if *m == nalgebra::DMatrix::identity(n, m.ncols()) {
        format!("{name} = I ({n} x {n})")
    } else {
        format!("{name} = {n} x {n} weights")
    }
}

fn base_name(b: &ShiftBase) -> &'static str {
    match b {
        ShiftBase::None => "none",
        ShiftBase::Grg(_) => "grg",
        ShiftBase::Gains(_) => "gains",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hand-computed case: open loop 0, 0, 0, 0, ±10j, ±30j (first flexible 10); closed
    /// loop −0.5 (slow: 0.5 < 0.1 × 10), −2 ± 2j, −0.05 ± 10j (ζ = 0.05/√100.0025 ≈
    /// 0.005 < 0.01), −3 ± 30j (ζ ≈ 0.0995).
    #[test]
    fn warns_about_the_undamped_and_the_slow_pole() {
        let c = |re, im| C64::new(re, im);
        let open = [
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 10.0),
            c(0.0, -10.0),
            c(0.0, 30.0),
            c(0.0, -30.0),
        ];
        assert_eq!(first_flexible(&open), Some(10.0));
        let closed = [
            c(-0.5, 0.0),
            c(-2.0, 2.0),
            c(-2.0, -2.0),
            c(-0.05, 10.0),
            c(-0.05, -10.0),
            c(-3.0, 30.0),
            c(-3.0, -30.0),
            c(-40.0, 0.0),
        ];
        let w = pole_warnings(&open, &closed);
        assert_eq!(
            w,
            vec![
                PoleWarning::Undamped {
                    poles: vec![c(-0.05, 10.0)]
                },
                PoleWarning::Slow {
                    pole: c(-0.5, 0.0),
                    first_flexible: 10.0
                }
            ]
        );
        assert_eq!(
            w[0].text("rad/s"),
            "1 pole(s) left undamped (zeta < 0.01): -0.0500+-10.0000j (zeta 0.0050) rad/s"
        );
        assert_eq!(
            w[1].text("w_d"),
            "the dominant pole -0.5000 (|lambda| 0.5000 w_d) is slower than a tenth of the \
             open-loop first flexible frequency 10.0000 w_d"
        );
        // At 1.5 the slowest pole is no longer slow (1.5 > 0.1 × 10).
        let mut faster = closed;
        faster[0] = c(-1.5, 0.0);
        let w = pole_warnings(&open, &faster);
        assert_eq!(w.len(), 1, "{w:?}");
    }
}
