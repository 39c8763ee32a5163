//! The verdict strip's view model: is the loop the user works on stable, how far from the
//! axis, its dominant poles, and whether the design checked itself — for an arm; the first
//! pole and the non-minimum-phase zero for a beam. Computed when the scenario changes
//! ([`Verdict::of_arm`], [`Verdict::of_beam`]) and drawn by `view` under the panes, so at
//! 80x24 the headline is on every screen.

use crate::analysis::ArmAnalysis;
use crate::spectrum::{self, Loop, Pole, Stability};
use crate::units::UnitSystem;

/// What a design's self-check found: residual against tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// Largest relative pole distance (placements) or relative Riccati residual (LQR).
    pub residual: f64,
    /// The tolerance it is held to.
    pub tolerance: f64,
    /// residual ≤ tolerance.
    pub ok: bool,
}

/// The headline of the current scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// A two-link arm: the loop shown (closed with a controller, else open).
    Arm {
        /// Which loop is judged.
        which: Loop,
        /// The design method's name ("none" for the open loop).
        method: &'static str,
        /// Stable, marginal or UNSTABLE.
        stability: Stability,
        /// The largest real part [unit].
        max_re: f64,
        /// Number of poles with Re > tolerance.
        rhp: usize,
        /// The dominant poles with Im ≥ 0 (one of each conjugate pair).
        dominant: Vec<Pole>,
        /// The design's self-check, when it made one.
        check: Option<Check>,
        /// Unit of the poles: "rad/s" or "w_d".
        unit: &'static str,
        /// Real parts above this count as right half-plane ([`spectrum::axis_tolerance`]).
        tolerance: f64,
    },
    /// A transfer-matrix beam (undamped: its poles lie on the imaginary axis).
    Beam {
        /// First natural frequency [rad/s], if any was found.
        first_pole: Option<f64>,
        /// Number of poles found.
        poles: usize,
        /// Smallest non-collocated (tip) zero |s| [rad/s]: the zeros come in ±s pairs, so
        /// +s is a right-half-plane zero and the tip response is non-minimum phase.
        first_zero: Option<f64>,
    },
}

/// "rad/s" or "w_d", the unit of poles in a unit system.
pub fn pole_unit(units: UnitSystem) -> &'static str {
    if units == UnitSystem::Nondimensional {
        "w_d"
    } else {
        "rad/s"
    }
}

impl Verdict {
    /// The verdict on an arm analysis: the closed loop when there is a controller.
    pub fn of_arm(a: &ArmAnalysis, method: &'static str, units: UnitSystem) -> Verdict {
        let (which, values) = match &a.closed {
            Some(c) => (Loop::Closed, c.as_slice()),
            None => (Loop::Open, a.open.as_slice()),
        };
        let tol = spectrum::axis_tolerance(values);
        Verdict::Arm {
            which,
            method: if which == Loop::Open { "none" } else { method },
            stability: spectrum::stability(values),
            max_re: spectrum::max_re(values),
            rhp: values.iter().filter(|z| spectrum::is_rhp(**z, tol)).count(),
            dominant: spectrum::dominant_rows(values)
                .into_iter()
                .filter(|p| p.im >= 0.0)
                .collect(),
            check: a.verification.as_ref().map(|v| Check {
                residual: v.residual,
                tolerance: v.tolerance,
                ok: v.ok,
            }),
            unit: pole_unit(units),
            tolerance: tol,
        }
    }

    /// The verdict on a beam's poles ω [rad/s] and non-collocated zeros s [rad/s].
    pub fn of_beam(poles: &[f64], zeros: &[f64]) -> Verdict {
        let first = |v: &[f64]| {
            v.iter()
                .copied()
                .map(f64::abs)
                .filter(|x| x.is_finite())
                .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.min(x))))
        };
        Verdict::Beam {
            first_pole: first(poles),
            poles: poles.len(),
            first_zero: first(zeros),
        }
    }

    /// The stability of the judged loop (a beam is undamped: marginal).
    pub fn stability(&self) -> Stability {
        match self {
            Verdict::Arm { stability, .. } => *stability,
            Verdict::Beam { .. } => Stability::Marginal,
        }
    }

    /// The strip's text as short phrases in order of importance: first the summary (the
    /// stability word, the loop and method, max Re, the design check), then each dominant
    /// pole with ζ and ω. The view joins as many as fit on its one or two lines.
    pub fn phrases(&self) -> (Vec<String>, Vec<String>) {
        let fmt_num = short;
        match self {
            Verdict::Arm {
                which,
                method,
                stability,
                max_re,
                rhp,
                dominant,
                check,
                unit,
                tolerance,
            } => {
                let mut out = Vec::new();
                let head = match stability {
                    Stability::Unstable => format!("! UNSTABLE ({rhp} RHP)"),
                    s => s.word().to_string(),
                };
                out.push(head);
                out.push(match which {
                    Loop::Closed => format!("closed loop ({method})"),
                    Loop::Open => "open loop".to_string(),
                });
                out.push(format!("max Re {} {unit}", fmt_num(*max_re)));
                if let Some(c) = check {
                    out.push(format!(
                        "check {:.1e} {} {:.0e} {}",
                        c.residual,
                        if c.ok { "<=" } else { ">" },
                        c.tolerance,
                        if c.ok { "ok" } else { "FAILED" }
                    ));
                }
                let mut poles = Vec::new();
                for p in dominant {
                    let z = p
                        .damping
                        .map_or_else(|| "-".to_string(), |z| format!("{z:.3}"));
                    let pole = if p.im > 0.0 {
                        format!("{}±{}j", fmt_num(p.re), fmt_num(p.im))
                    } else {
                        fmt_num(p.re)
                    };
                    let mark = if p.re > *tolerance { "!" } else { "" };
                    poles.push(format!("{mark}{pole} ζ {z} ω {}", fmt_num(p.magnitude)));
                }
                (out, poles)
            }
            Verdict::Beam {
                first_pole,
                poles,
                first_zero,
            } => {
                let mut out = vec!["marginal".to_string(), "beam (undamped)".to_string()];
                match first_pole {
                    Some(w) => out.push(format!("{poles} poles, first ω {} rad/s", fmt_num(*w))),
                    None => out.push("no poles in range".to_string()),
                }
                if let Some(z) = first_zero {
                    out.push(format!(
                        "RHP zero +{} rad/s: tip non-minimum phase",
                        fmt_num(*z)
                    ));
                }
                (out, Vec::new())
            }
        }
    }
}

/// A number with 4 significant digits for the strip (`-2.793`, `480.1`, `1.234e5`).
pub fn short(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    format!("{x:.digits$}")
}
