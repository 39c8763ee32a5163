//! Workbench state. Everything the view shows is computed here, when the scenario
//! changes (never in render): the parameter list and the pole tables.

use crate::analysis::{self, ArmAnalysis, Loop};
use crate::error::ScenarioError;
use crate::scenario::Scenario;
use crate::table::Table;
use crate::units::{Dim, UnitSystem};
use std::path::{Path, PathBuf};

/// The panes, in Tab order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pane {
    /// Every scenario value, editable.
    Parameters,
    /// Open- or closed-loop poles.
    Poles,
}

impl Pane {
    /// All panes in Tab order.
    pub const ALL: [Pane; 2] = [Pane::Parameters, Pane::Poles];
    /// Title shown on the pane.
    pub fn title(&self) -> &'static str {
        match self {
            Pane::Parameters => "Parameters",
            Pane::Poles => "Poles",
        }
    }
}

/// Input mode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Mode {
    /// Navigation.
    Normal,
    /// Editing the selected parameter; the buffer holds the typed text.
    Editing {
        /// Text typed so far.
        buffer: String,
    },
    /// The help overlay is open.
    Help,
    /// "Unsaved changes: quit?" is asked.
    ConfirmQuit,
}

/// One editable scenario value.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Key path, as for `--set`.
    pub key: String,
    /// Value as TOML text.
    pub value: String,
    /// Unit shown beside it.
    pub unit: String,
}

/// The workbench state.
#[derive(Debug, Clone)]
pub struct App {
    /// The scenario being worked on.
    pub scenario: Scenario,
    /// Where it was loaded from (and is saved to).
    pub path: Option<PathBuf>,
    /// The scenario as last saved or loaded (unsaved changes = differs).
    pub saved: Scenario,
    /// The model results, or why they could not be computed.
    pub results: Result<ArmAnalysis, String>,
    /// Flattened scenario values.
    pub fields: Vec<Field>,
    /// Open-loop pole table.
    pub open_table: Option<Table>,
    /// Closed-loop pole table (with a controller).
    pub closed_table: Option<Table>,
    /// Which loop the Poles pane shows.
    pub show_loop: Loop,
    /// Focused pane.
    pub focus: Pane,
    /// Selected row in Parameters.
    pub param_sel: usize,
    /// Selected row in Poles.
    pub pole_sel: usize,
    /// Input mode.
    pub mode: Mode,
    /// Status-line message (last result or error).
    pub status: String,
    /// Earlier scenarios, for undo.
    pub undo: Vec<Scenario>,
    /// Undone scenarios, for redo.
    pub redo: Vec<Scenario>,
    /// Set when the user quits.
    pub quit: bool,
    /// ASCII-only drawing.
    pub ascii: bool,
    /// Colours allowed (NO_COLOR unset).
    pub color: bool,
}

impl App {
    /// A workbench on a scenario.
    pub fn new(scenario: Scenario, path: Option<PathBuf>) -> App {
        let mut app = App {
            saved: scenario.clone(),
            scenario,
            path,
            results: Err(String::new()),
            fields: Vec::new(),
            open_table: None,
            closed_table: None,
            show_loop: Loop::Closed,
            focus: Pane::Parameters,
            param_sel: 0,
            pole_sel: 0,
            mode: Mode::Normal,
            status: String::new(),
            undo: Vec::new(),
            redo: Vec::new(),
            quit: false,
            ascii: false,
            color: true,
        };
        app.status = match app.recompute() {
            Ok(()) => "ready - ? for help".into(),
            Err(e) => e,
        };
        app
    }

    /// A workbench on a scenario file.
    pub fn open(path: &Path) -> Result<App, ScenarioError> {
        Ok(App::new(Scenario::load(path)?, Some(path.to_path_buf())))
    }

    /// Whether the scenario differs from the saved one.
    pub fn dirty(&self) -> bool {
        self.scenario != self.saved
    }

    /// Recompute every derived view from `scenario`.
    pub fn recompute(&mut self) -> Result<(), String> {
        self.fields = fields(&self.scenario);
        self.param_sel = self.param_sel.min(self.fields.len().saturating_sub(1));
        if self.scenario.arm.is_none() {
            self.results = Err("this scenario describes a beam: the arm panes do not apply".into());
            self.open_table = None;
            self.closed_table = None;
            return Err(self.results.clone().err().unwrap_or_default());
        }
        match ArmAnalysis::new(&self.scenario) {
            Ok(a) => {
                let label = analysis::formulation_label(&a.params);
                self.open_table = Some(analysis::pole_table(
                    &self.scenario,
                    &a.open,
                    Loop::Open,
                    &label,
                ));
                self.closed_table = a
                    .closed
                    .as_ref()
                    .map(|c| analysis::pole_table(&self.scenario, c, Loop::Closed, &label));
                if self.closed_table.is_none() {
                    self.show_loop = Loop::Open;
                }
                self.results = Ok(a);
                Ok(())
            }
            Err(e) => {
                self.results = Err(e.to_string());
                Err(e.to_string())
            }
        }
    }

    /// The pole table the Poles pane shows.
    pub fn pole_table(&self) -> Option<&Table> {
        match self.show_loop {
            Loop::Closed => self.closed_table.as_ref().or(self.open_table.as_ref()),
            Loop::Open => self.open_table.as_ref(),
        }
    }
}

/// The unit of a scenario key in a unit system.
pub fn unit_of(key: &str, units: UnitSystem) -> String {
    let last = key.rsplit('.').next().unwrap_or(key);
    let last = last.split('[').next().unwrap_or(last);
    let dim = match last {
        "theta1" | "theta2" | "design_theta2" => return "deg".into(),
        "length" | "outer_diameter" | "inner_diameter" => Dim::Length,
        "ei" => Dim::Stiffness,
        "mass_per_length" => Dim::MassPerLength,
        "youngs_modulus" => Dim::Stress,
        "density" => Dim::Density,
        "joint_mass" | "mass" => Dim::Mass,
        "motor_inertia" | "inertia" => Dim::Inertia,
        "gravity" => Dim::Acceleration,
        "omega" => {
            return if units == UnitSystem::Nondimensional {
                "w_d".into()
            } else {
                "rad/s".into()
            };
        }
        _ => Dim::None,
    };
    dim.symbol(units).to_string()
}

/// Flatten a scenario into its leaf values, in file order.
pub fn fields(s: &Scenario) -> Vec<Field> {
    let mut out = Vec::new();
    let Ok(tree) = toml::from_str::<toml::Value>(&s.to_toml_string()) else {
        return out;
    };
    walk(&tree, "", s.units, &mut out);
    // Top-level values (name, description, units) first, then the sections.
    out.sort_by_key(|f| f.key.contains('.'));
    out
}

fn walk(v: &toml::Value, key: &str, units: UnitSystem, out: &mut Vec<Field>) {
    match v {
        toml::Value::Table(t) => {
            for (k, child) in t {
                let path = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                walk(child, &path, units, out);
            }
        }
        toml::Value::Array(a) if a.iter().all(|x| x.is_table()) && !a.is_empty() => {
            for (i, child) in a.iter().enumerate() {
                walk(child, &format!("{key}[{i}]"), units, out);
            }
        }
        leaf => {
            let mut value = leaf.to_string();
            if let toml::Value::String(s) = leaf {
                value = format!("\"{}\"", s.replace('\n', " "));
            }
            out.push(Field {
                key: key.to_string(),
                value,
                unit: unit_of(key, units),
            });
        }
    }
}
