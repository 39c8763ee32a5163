//! CLI commands over the transfer-matrix beam: `beam` (poles, zeros, mode shapes) and
//! `taper` (the constant-I_y family and the normalized-zero design of Girvin 4.4).

use super::{CliError, FlagProblem, Format, INTERRUPTED, Input, finite_flag, render};
use crate::beam;
use crate::limits::{Limit, Limits};
use crate::model::beam::taper::{self, DesignSpec, Discretization};
use crate::table::{Cell, JsonLayout, Table};
use clap::Args;
use serde_json::json;

/// `flexarm beam`: the searches (bounded at load by `limits.root_intervals`, stopped by
/// [`INTERRUPTED`]), the mode shapes (bounded by `limits.rows`).
pub fn beam_command(input: &Input, mode_shapes: bool, format: Format) -> Result<String, CliError> {
    let s = &input.resolved;
    let a = beam::analyze_with_cancel(input.beam()?, &INTERRUPTED)?;
    let mut t = beam::roots_table(&s.name, s.units, &a);
    let (pattern, swaps) = beam::pattern(&a);
    let shapes = if mode_shapes {
        beam::mode_shapes(&a, 4, &s.limits, &INTERRUPTED)?
    } else {
        Vec::new()
    };
    if mode_shapes {
        beam::add_mode_shapes(&mut t, &shapes);
    }
    super::finite_table(&t)?;
    for (i, sh) in shapes.iter().enumerate() {
        super::finite_table(&beam::shape_table(sh, i))?;
    }
    match format {
        Format::Json => render(&t, format),
        Format::Csv => {
            let mut out = t.to_csv();
            for (i, sh) in shapes.iter().enumerate() {
                out.push('\n');
                out.push_str(&beam::shape_table(sh, i).to_csv());
            }
            Ok(out)
        }
        Format::Text => {
            let mut out = t.to_text();
            let flag = if swaps.is_empty() {
                String::new()
            } else {
                format!(" (order breaks at positions {swaps:?})")
            };
            out.push_str(&format!("order: {pattern}{flag}\n"));
            for (i, sh) in shapes.iter().enumerate() {
                out.push('\n');
                out.push_str(&beam::shape_table(sh, i).to_text());
            }
            Ok(out)
        }
    }
}

/// Options of `flexarm taper`: a linear taper in the bending plane (Girvin ch. 4).
#[derive(Debug, Clone, Args)]
pub struct TaperArgs {
    /// Link length L.
    #[arg(long)]
    pub length: f64,
    /// Young's modulus E.
    #[arg(long)]
    pub youngs_modulus: f64,
    /// Mass per unit volume ρ (the thesis's 0.0955 is a weight density: notes/errata.md).
    #[arg(long)]
    pub density: f64,
    /// Height H (out of the bending plane).
    #[arg(long, default_value_t = 1.0)]
    pub height: f64,
    /// Base width A: with --iy, list the constant-I_y design (solve the cubic for B).
    #[arg(long)]
    pub base_width: Option<f64>,
    /// Wanted base mass moment of inertia I_y (corrected eq. 4.3 / C.9).
    #[arg(long)]
    pub iy: f64,
    /// Normalized-zero design: wanted first zero / first pole ratio.
    #[arg(long)]
    pub zero_pole_ratio: Option<f64>,
    /// Normalized-zero design: wanted first pole p1 (rad/s).
    #[arg(long)]
    pub first_pole: Option<f64>,
    /// Elements of the model (the thesis's Tables 4.5-4.10: 20, half-end).
    #[arg(long, default_value_t = 20)]
    pub elements: usize,
    /// Smallest and largest taper ratio R = A/B searched.
    #[arg(long, default_value_t = 1.0)]
    pub r_min: f64,
    /// Largest taper ratio searched.
    #[arg(long, default_value_t = 10.0)]
    pub r_max: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// `flexarm taper`: either B for (A, I_y) with its poles and zeros, or the normalized-zero
/// design (R, then size for p1, then H for I_y).
pub fn taper_command(a: &TaperArgs) -> Result<String, CliError> {
    for (flag, v) in [
        ("--length", a.length),
        ("--youngs-modulus", a.youngs_modulus),
        ("--density", a.density),
        ("--height", a.height),
        ("--iy", a.iy),
        ("--r-min", a.r_min),
        ("--r-max", a.r_max),
    ] {
        finite_flag(flag, v)?;
    }
    for (flag, v) in [
        ("--base-width", a.base_width),
        ("--zero-pole-ratio", a.zero_pole_ratio),
        ("--first-pole", a.first_pole),
    ] {
        if let Some(v) = v {
            finite_flag(flag, v)?;
        }
    }
    // Counted before the chain is allocated (the default limits: the command has no file).
    let max = Limits::default().get(Limit::Elements);
    if a.elements as u64 > max {
        return Err(CliError::Flag {
            flag: "--elements",
            problem: FlagProblem::TooLarge {
                max: usize::try_from(max).unwrap_or(usize::MAX),
                got: a.elements,
            },
        });
    }
    let mut t = Table::new(
        "taper design (Girvin 4.4)",
        &[("quantity", ""), ("value", "")],
    );
    let row =
        |t: &mut Table, q: &str, v: f64| t.rows.push(vec![Cell::Text(q.into()), Cell::Num(v)]);
    let value = match (a.base_width, a.zero_pole_ratio, a.first_pole) {
        (Some(base), None, None) => {
            let b = taper::tip_width_for_inertia(a.iy, a.length, base, a.height, a.density)?;
            let link = taper::LinearTaper {
                length: a.length,
                base_width: base,
                tip_width: b,
                height: a.height,
                youngs_modulus: a.youngs_modulus,
                density: a.density,
            };
            let (z1, p1, q) = taper::first_zero_pole_with_cancel(
                &link,
                a.elements,
                Discretization::HalfEnd,
                &INTERRUPTED,
            )?;
            for (k, v) in [
                ("base width A", base),
                ("tip width B", b),
                ("ratio R = A/B", base / b),
                ("I_y", link.base_inertia()),
                ("p1 [rad/s]", p1),
                ("z1 [rad/s]", z1),
                ("z1/p1", q),
            ] {
                row(&mut t, k, v);
            }
            json!({"base_width": base, "tip_width": b, "ratio": base / b, "iy": link.base_inertia(), "p1": p1, "z1": z1, "z1_over_p1": q})
        }
        (None, Some(ratio), Some(p1)) => {
            let d = taper::design_for_zero_ratio_with_cancel(
                &DesignSpec {
                    zero_pole_ratio: ratio,
                    first_pole: p1,
                    base_inertia: a.iy,
                    length: a.length,
                    youngs_modulus: a.youngs_modulus,
                    density: a.density,
                    elements: a.elements,
                    discretization: Discretization::HalfEnd,
                    r_min: a.r_min,
                    r_max: a.r_max,
                },
                &INTERRUPTED,
            )?;
            for (k, v) in [
                ("ratio R = A/B", d.ratio),
                ("base width A", d.taper.base_width),
                ("tip width B", d.taper.tip_width),
                ("height H", d.taper.height),
                ("I_y", d.base_inertia),
                ("p1 [rad/s]", d.first_pole),
                ("z1 [rad/s]", d.first_zero),
                ("z1/p1", d.first_zero / d.first_pole),
            ] {
                row(&mut t, k, v);
            }
            if d.width_exceeds_height {
                t.rows.push(vec![
                    Cell::Text("warning".into()),
                    Cell::Text("A > H: the link is no longer stiff out of the plane".into()),
                ]);
            }
            serde_json::to_value(d).unwrap_or_default()
        }
        _ => {
            return Err(CliError::Flag {
                flag: "--base-width",
                problem: FlagProblem::Combination {
                    advice: "give --base-width (constant-I_y family) or --zero-pole-ratio and \
                             --first-pole (normalized-zero design), with --iy",
                },
            });
        }
    };
    t.layout = JsonLayout::Value(value);
    render(&t, a.format)
}
