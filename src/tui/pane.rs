//! The workbench's panes: their Tab order, titles and table names.

/// The panes, in Tab order (number keys 1..9, 0 for the tenth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pane {
    /// Every scenario value, editable.
    Parameters,
    /// Open- or closed-loop poles.
    Poles,
    /// The controller's gain matrix.
    Gains,
    /// Pole sensitivities to gains, with a finite-difference check.
    Sensitivity,
    /// Mode controllability |Pᵀ| = |Wᴴ B| and eigenvalue condition numbers.
    Controllability,
    /// Root locus of the dominant poles from the last sweep.
    RootLocus,
    /// Time plots of the last simulation, linear overlaid.
    TimePlots,
    /// The deflected arm at a chosen time of the last simulation.
    ArmView,
    /// Transfer-matrix beam: elements, poles and zeros, pole-zero map, mode shape.
    Beam,
    /// Every action with its result or error.
    Log,
}

impl Pane {
    /// All panes in Tab order.
    pub const ALL: [Pane; 10] = [
        Pane::Parameters,
        Pane::Poles,
        Pane::Gains,
        Pane::Sensitivity,
        Pane::Controllability,
        Pane::RootLocus,
        Pane::TimePlots,
        Pane::ArmView,
        Pane::Beam,
        Pane::Log,
    ];
    /// Title shown on the pane.
    pub fn title(&self) -> &'static str {
        match self {
            Pane::Parameters => "Parameters",
            Pane::Poles => "Poles",
            Pane::Gains => "Gains",
            Pane::Sensitivity => "Sensitivity",
            Pane::Controllability => "Controllability",
            Pane::RootLocus => "Root locus",
            Pane::TimePlots => "Time plots",
            Pane::ArmView => "Arm view",
            Pane::Beam => "Beam",
            Pane::Log => "Log",
        }
    }
    /// Position in [`Pane::ALL`].
    pub fn index(&self) -> usize {
        Pane::ALL.iter().position(|p| p == self).unwrap_or(0)
    }
    /// The pane named `name` (title or table name, case-insensitive).
    pub fn named(name: &str) -> Option<Pane> {
        let n = name.to_ascii_lowercase();
        Pane::ALL
            .iter()
            .copied()
            .find(|p| p.title().to_ascii_lowercase() == n || p.table_name() == n)
    }
    /// The name of the pane's table for `export`.
    pub fn table_name(&self) -> &'static str {
        match self {
            Pane::Parameters => "params",
            Pane::Poles => "poles",
            Pane::Gains => "gains",
            Pane::Sensitivity => "sensitivity",
            Pane::Controllability => "controllability",
            Pane::RootLocus => "locus",
            Pane::TimePlots => "plots",
            Pane::ArmView => "arm",
            Pane::Beam => "beam",
            Pane::Log => "log",
        }
    }
}
