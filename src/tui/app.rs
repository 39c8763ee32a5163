//! Workbench state. Everything the view shows is computed here, when the scenario changes
//! (never in render): the parameter list, the pole and gain tables, the log.

pub use super::error::TuiError;
use super::line_edit::{Candidates, HistorySearch, LineEdit};
pub use super::pane::Pane;
pub use super::views::*;
use crate::analysis::{self, ArmAnalysis};
use crate::design::sensitivity::ClosedLoop;
use crate::error::ScenarioError;
use crate::report;
use crate::scenario::{DEFAULT_SCENARIO, Document, Scenario};
use crate::spectrum::{self, Loop};
use crate::table::{Cell, Table};
use std::path::{Path, PathBuf};

/// Input mode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Mode {
    /// Navigation.
    Normal,
    /// Editing the selected parameter in place.
    Editing {
        /// The value being typed, with its cursor.
        line: LineEdit,
    },
    /// The `:` command bar.
    Command {
        /// The command being typed, with its cursor.
        line: LineEdit,
        /// Ctrl-R: the history search under way.
        search: Option<HistorySearch>,
        /// Tab: the candidate list shown above the bar.
        candidates: Option<Candidates>,
    },
    /// The help overlay is open.
    Help {
        /// The highlighted help line (index into [`crate::tui::action::help_entries`]).
        cursor: usize,
        /// `/`: the search text being typed.
        search: Option<LineEdit>,
        /// The last search (n / N look for it again).
        query: String,
    },
    /// "Unsaved changes: save, discard or cancel?" is asked before `then` is done.
    Confirm {
        /// What waits for the answer.
        then: Pending,
    },
}

impl Mode {
    /// The command bar holding `text`, the cursor at its end.
    pub fn command(text: &str) -> Mode {
        Mode::Command {
            line: LineEdit::new(text),
            search: None,
            candidates: None,
        }
    }

    /// The help overlay with line `cursor` highlighted.
    pub fn help(cursor: usize) -> Mode {
        Mode::Help {
            cursor,
            search: None,
            query: String::new(),
        }
    }
}

/// What waits for the answer to the unsaved-changes question.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Pending {
    /// Quit the workbench.
    Quit,
    /// Start over on the embedded default scenario (`:new`).
    New,
    /// Open another scenario file (`:load PATH`).
    Load(String),
}

impl Pending {
    /// What is done after the answer, in words ("quit", "load B.toml").
    pub fn describe(&self) -> String {
        match self {
            Pending::Quit => "quit".into(),
            Pending::New => "start a new scenario".into(),
            Pending::Load(p) => format!("load {p}"),
        }
    }
}

/// The answer to the unsaved-changes question.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reply {
    /// Save the scenario to its file, then go on.
    Save,
    /// Drop the changes and go on.
    Discard,
    /// Do nothing; the changes stay.
    Cancel,
}

/// One line of the log: what was done and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    /// The action, e.g. `set arm.links[1].ei 0.5`.
    pub action: String,
    /// Its result message, or the error.
    pub result: Result<String, TuiError>,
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
    /// The file's document as last saved or loaded (holds `saved`): a save rewrites only
    /// the values that changed and keeps its comments, order and number formatting.
    pub doc: Document,
    /// The model results, or why they could not be computed.
    pub results: Result<ArmAnalysis, TuiError>,
    /// Flattened scenario values.
    pub fields: Vec<Field>,
    /// Open-loop pole table.
    pub open_table: Option<Table>,
    /// Closed-loop pole table (with a controller).
    pub closed_table: Option<Table>,
    /// Gain matrix as a table ([`report::gains_table`]: inputs as rows, states as
    /// columns; the Gains pane draws it transposed).
    pub gains_table: Option<Table>,
    /// Analytic sensitivities of the closed loop (or why there are none).
    pub sens: Result<SensData, TuiError>,
    /// The sensitivity table of the selected pole (with the finite-difference check once
    /// the pane has been focused on it).
    pub sens_view: Option<SensView>,
    /// Mode-controllability table.
    pub modal_table: Option<Table>,
    /// The last root locus.
    pub locus: Option<LocusView>,
    /// The beam views, for a `[beam]` scenario (or why they could not be computed).
    pub beam: Option<Result<BeamView, TuiError>>,
    /// Set when the beam must be searched on the worker (see [`BIG_BEAM`]).
    pub beam_pending: bool,
    /// Beams with more elements than this are searched on the worker: [`BIG_BEAM`] for
    /// [`App::new`] (scripts, tests), 0 in the interactive workbench ([`App::interactive`]).
    pub worker_beam_above: usize,
    /// The last simulation and how it is viewed.
    pub sim: Option<SimView>,
    /// The job running on the worker thread: label, fraction done, start, load counter.
    pub busy: Option<super::worker::Busy>,
    /// The running job was asked to stop (Esc or Ctrl-C); a further Ctrl-C quits.
    pub cancel_requested: bool,
    /// Which loop the Poles pane shows.
    pub show_loop: Loop,
    /// Focused pane.
    pub focus: Pane,
    /// The other result pane shown beside the focused one on a large terminal.
    pub secondary: Pane,
    /// Selected row per pane (indexed by [`Pane::index`]).
    pub selection: [usize; Pane::ALL.len()],
    /// Input mode.
    pub mode: Mode,
    /// Status-line message (last result or error).
    pub status: String,
    /// Every action and its result.
    pub log: Vec<LogEntry>,
    /// Command-bar history, oldest first.
    pub history: Vec<String>,
    /// Position while browsing the history with Up/Down.
    pub history_pos: Option<usize>,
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
    /// The headline of the current scenario (stable/UNSTABLE, dominant poles), or `None`
    /// when its model could not be computed.
    pub verdict: Option<super::verdict::Verdict>,
    /// The scenario state each worker-made result came from (indexed by [`Pane::index`]:
    /// Root locus, Time plots, Arm view, Beam).
    pub made_from: [Option<super::provenance::Provenance>; Pane::ALL.len()],
    /// Why a pane's result is stale (indexed by [`Pane::index`]), refreshed after every
    /// action.
    pub stale: [Option<String>; Pane::ALL.len()],
    /// The state the running job started from (stamped on its panes when it finishes).
    pub running_from: Option<super::provenance::Provenance>,
    /// The embedded example the scenario was opened from by name (it has no file).
    pub example: Option<String>,
    /// How many times another scenario replaced this one (`:load`, `:new`): a job's result
    /// for an earlier count is dropped ([`super::worker::Busy::generation`]).
    pub loads: u64,
    /// The Log pane shows its selected entry whole (Enter opens, Esc closes).
    pub log_open: bool,
}

impl App {
    /// A workbench on a scenario (the embedded default keeps its file's comments when
    /// saved; any other scenario is saved as `toml` writes it).
    pub fn new(scenario: Scenario, path: Option<PathBuf>) -> App {
        let doc = default_document()
            .filter(|_| scenario == Scenario::default_scenario())
            .unwrap_or_else(|| Document::of(&scenario));
        App::with_document(scenario, doc, path)
    }

    /// A workbench on a scenario read from `doc` (which holds its values).
    pub fn with_document(scenario: Scenario, doc: Document, path: Option<PathBuf>) -> App {
        App::with_worker_beams(scenario, doc, path, BIG_BEAM)
    }

    /// The interactive workbench on a file (or the embedded default): every beam is
    /// searched on the worker, so the UI thread never waits for a root search (its results
    /// arrive as a job).
    pub fn interactive(path: Option<&Path>) -> Result<App, ScenarioError> {
        use crate::scenario::examples::{Source, resolve};
        // A file that exists wins; else an embedded example by name (`flexarm fig5_1`).
        let (scenario, doc, file, example) = match path.map(resolve) {
            Some(Source::File(p)) => {
                let doc = Document::read(p)?;
                (doc.load()?.scenario, doc, Some(p.to_path_buf()), None)
            }
            Some(Source::Example(name, text)) => {
                let doc = Document::parse(text, &format!("<embedded {name}.toml>"))?;
                (doc.load()?.scenario, doc, None, Some(name.to_string()))
            }
            None => {
                let s = Scenario::default_scenario();
                let doc = default_document().unwrap_or_else(|| Document::of(&s));
                (s, doc, None, None)
            }
        };
        let mut app = App::with_worker_beams(scenario, doc, file, 0);
        if let Some(name) = &example {
            app.status = format!("embedded example {name} (no file: :w PATH saves it)");
        }
        app.example = example;
        Ok(app)
    }

    fn with_worker_beams(
        scenario: Scenario,
        doc: Document,
        path: Option<PathBuf>,
        above: usize,
    ) -> App {
        let mut app = App {
            saved: scenario.clone(),
            doc,
            scenario,
            path,
            results: Err(TuiError::NotComputed),
            fields: Vec::new(),
            open_table: None,
            closed_table: None,
            gains_table: None,
            sens: Err(TuiError::NotComputed),
            sens_view: None,
            modal_table: None,
            locus: None,
            busy: None,
            cancel_requested: false,
            beam: None,
            beam_pending: false,
            worker_beam_above: above,
            sim: None,
            show_loop: Loop::Closed,
            focus: Pane::Parameters,
            secondary: Pane::Gains,
            selection: [0; Pane::ALL.len()],
            mode: Mode::Normal,
            status: String::new(),
            log: Vec::new(),
            history: Vec::new(),
            history_pos: None,
            undo: Vec::new(),
            redo: Vec::new(),
            quit: false,
            ascii: false,
            color: true,
            verdict: None,
            made_from: Default::default(),
            stale: Default::default(),
            running_from: None,
            example: None,
            loads: 0,
            log_open: false,
        };
        let opened = match &app.path {
            Some(p) => format!("open {}", p.display()),
            None => "open embedded default".into(),
        };
        let r = app
            .recompute()
            .map(|()| format!("{} loaded", app.scenario.name));
        app.status = match &r {
            Ok(_) => "ready - ? for help, : for commands".into(),
            Err(e) => e.to_string(),
        };
        app.log.push(LogEntry {
            action: opened,
            result: r,
        });
        app
    }

    /// A workbench on a scenario file, or on the embedded example a missing path names
    /// (then without a file: a save needs `:w PATH`).
    pub fn open(path: &Path) -> Result<App, ScenarioError> {
        use crate::scenario::examples::{Source, resolve};
        if let Source::Example(name, text) = resolve(path) {
            let doc = Document::parse(text, &format!("<embedded {name}.toml>"))?;
            let loaded = doc.load()?;
            let mut app = App::with_document(loaded.scenario, doc, None);
            app.example = Some(name.to_string());
            return Ok(app);
        }
        let doc = Document::read(path)?;
        let loaded = doc.load()?;
        Ok(App::with_document(
            loaded.scenario,
            doc,
            Some(path.to_path_buf()),
        ))
    }

    /// The file's name for messages (`example3.toml`; `fig5_1 (embedded)` for an example
    /// opened by name; `untitled` without a file).
    pub fn file_name(&self) -> String {
        match (&self.path, &self.example) {
            (None, Some(name)) => format!("{name} (embedded)"),
            _ => self
                .path
                .as_ref()
                .and_then(|p| p.file_name())
                .map_or_else(|| "untitled".into(), |n| n.to_string_lossy().into_owned()),
        }
    }

    /// Whether the scenario differs from the saved one.
    pub fn dirty(&self) -> bool {
        self.scenario != self.saved
    }

    /// Ask the unsaved-changes question before `then`: the mode waits for the answer
    /// and the status line shows the question (returned too).
    pub fn ask(&mut self, then: Pending) -> String {
        let q = format!(
            "unsaved changes to {}: s save and {what}, d discard them and {what}, c / Esc cancel",
            self.file_name(),
            what = then.describe()
        );
        self.status = q.clone();
        self.mode = Mode::Confirm { then };
        q
    }

    /// Selected row of a pane.
    pub fn selected(&self, pane: Pane) -> usize {
        self.selection[pane.index()]
    }

    /// Record an action and its result in the log and the status line.
    pub fn record(&mut self, action: impl Into<String>, result: Result<String, TuiError>) {
        self.status = match &result {
            Ok(m) => m.clone(),
            Err(e) => format!("error: {e}"),
        };
        self.log.push(LogEntry {
            action: action.into(),
            result,
        });
        let n = self.log.len();
        self.selection[Pane::Log.index()] = n.saturating_sub(1);
    }

    /// Recompute every derived view from `scenario`.
    pub fn recompute(&mut self) -> Result<(), TuiError> {
        self.fields = fields(&self.scenario);
        let p = Pane::Parameters.index();
        self.selection[p] = self.selection[p].min(self.fields.len().saturating_sub(1));
        // Big beams (a search of thousands of elements takes a noticeable time) are searched
        // on the worker: `beam_pending` asks the next update to start that job, and the
        // previous beam views stay until it finishes.
        self.beam_pending = false;
        match &self.scenario.beam {
            None => self.beam = None,
            Some(b)
                if beam_elements(b) > self.worker_beam_above || beam_on_worker(&self.scenario) =>
            {
                self.beam_pending = true;
                if self.beam.is_none() {
                    self.beam = Some(Err(TuiError::BeamSearching));
                }
            }
            Some(_) => {
                // Searched here, now: of the current state by construction.
                self.beam = Some(BeamView::of(&self.scenario));
                self.made_from[Pane::Beam.index()] = None;
            }
        }
        if self.beam.is_some() && self.focus != Pane::Parameters && self.focus != Pane::Log {
            self.focus = Pane::Beam;
        }
        if let Some(Err(e)) = &self.beam {
            let e = e.clone();
            self.clear_arm(e.clone());
            return Err(e);
        }
        if self.scenario.arm.is_none() {
            // A beam scenario whose beam could be searched (or is being searched) is fine.
            self.clear_arm(TuiError::BeamScenario);
            return Ok(());
        }
        match self.analyse() {
            Ok(()) => Ok(()),
            Err(e) => {
                self.verdict = None;
                self.results = Err(e.clone());
                Err(e)
            }
        }
    }

    /// No arm results: every arm view says why.
    fn clear_arm(&mut self, why: TuiError) {
        self.verdict = match &self.beam {
            Some(Ok(b)) => Some(super::verdict::Verdict::of_beam(&b.poles, &b.zeros)),
            _ => None,
        };
        self.results = Err(why.clone());
        self.open_table = None;
        self.closed_table = None;
        self.gains_table = None;
        self.modal_table = None;
        self.sens_view = None;
        self.sens = Err(why);
    }

    /// Resolve the arm scenario and fill the arm views.
    fn analyse(&mut self) -> Result<(), TuiError> {
        let r = self.scenario.resolved()?;
        let params = r.arm().ok_or(TuiError::NoArm)?;
        let a = ArmAnalysis::new(params, &r.control)?;
        let label = analysis::formulation_label(&a.params);
        let of = report::Of {
            name: &self.scenario.name,
            units: self.scenario.units,
        };
        self.open_table = Some(spectrum::pole_table(
            of.name,
            of.units,
            &a.open,
            Loop::Open,
            &label,
        ));
        self.closed_table = a.closed.as_ref().map(|c| {
            let mut t = spectrum::pole_table(of.name, of.units, c, Loop::Closed, &label);
            if let Some(v) = &a.verification {
                report::attach_verification(&mut t, v);
            }
            t
        });
        self.show_loop = if self.closed_table.is_some() {
            Loop::Closed
        } else {
            Loop::Open
        };
        self.gains_table = Some(report::gains_table(of, r.control.method(), &a));
        let k = a
            .gains
            .clone()
            .unwrap_or_else(|| nalgebra::DMatrix::zeros(2, a.linear.a.nrows()));
        match ClosedLoop::new(&a.linear.a, &a.linear.b, &k) {
            Ok(cl) => {
                self.modal_table = Some(modal_table(&self.scenario, &cl));
                let d = SensData::of(&cl, &a.linear.a, &a.linear.b, &k, of);
                let sel = Pane::Sensitivity.index();
                self.selection[sel] = self.selection[sel].min(d.poles.len().saturating_sub(1));
                let pole = self.selection[sel];
                self.sens_view = d.table(pole, false).ok().map(|table| SensView {
                    pole,
                    checked: false,
                    table,
                });
                self.sens = Ok(d);
            }
            Err(source) => {
                self.modal_table = None;
                self.sens_view = None;
                self.sens = Err(TuiError::NoSensitivities {
                    which: if a.gains.is_some() {
                        "closed loop"
                    } else {
                        "open loop"
                    },
                    source,
                });
            }
        }
        self.verdict = Some(super::verdict::Verdict::of_arm(
            &a,
            r.control.method().name(),
            self.scenario.units,
        ));
        self.results = Ok(a);
        Ok(())
    }

    /// Where results now come from: this state and file (stamped on a job's panes).
    pub fn provenance(&self) -> super::provenance::Provenance {
        super::provenance::Provenance {
            scenario: self.scenario.clone(),
            file: self.file_name(),
        }
    }

    /// Recompute [`App::stale`] from [`App::made_from`] and the current scenario.
    pub fn refresh_stale(&mut self) {
        // A cleared result (a load clears the runs) has no provenance left.
        let has = |p: Pane| match p {
            Pane::RootLocus => self.locus.is_some(),
            Pane::TimePlots | Pane::ArmView => self.sim.is_some(),
            Pane::Beam => self.beam.is_some(),
            _ => true,
        };
        let gone: Vec<usize> = Pane::ALL
            .iter()
            .filter(|p| !has(**p))
            .map(|p| p.index())
            .collect();
        for i in gone {
            self.made_from[i] = None;
        }
        let file = self.file_name();
        for (i, from) in self.made_from.iter().enumerate() {
            self.stale[i] = from
                .as_ref()
                .and_then(|p| super::provenance::stale_note(p, &self.scenario, &file));
        }
    }

    /// The sensitivity table of the selected pole with the finite-difference check (the
    /// cached one when it is there).
    pub fn sensitivity_table(&self) -> Option<Table> {
        let pole = self.selected(Pane::Sensitivity);
        match &self.sens_view {
            Some(v) if v.pole == pole && v.checked => Some(v.table.clone()),
            _ => self.sens.as_ref().ok()?.table(pole, true).ok(),
        }
    }

    /// Why the model results could not be computed (empty when they were).
    pub fn results_error(&self) -> String {
        self.results
            .as_ref()
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    }

    /// The pole table the Poles pane shows.
    pub fn pole_table(&self) -> Option<&Table> {
        match self.show_loop {
            Loop::Closed => self.closed_table.as_ref().or(self.open_table.as_ref()),
            Loop::Open => self.open_table.as_ref(),
        }
    }

    /// The table a pane shows (for export and row counts).
    pub fn table(&self, pane: Pane) -> Option<Table> {
        match pane {
            Pane::Parameters => {
                let mut t = Table::new(
                    format!(
                        "parameters: {} ({})",
                        self.scenario.name,
                        self.scenario.units.name()
                    ),
                    &[("key", ""), ("value", ""), ("unit", "")],
                );
                for f in &self.fields {
                    t.rows.push(vec![
                        Cell::Text(f.key.clone()),
                        Cell::Text(f.value.clone()),
                        Cell::Text(f.unit.clone()),
                    ]);
                }
                Some(t)
            }
            Pane::Poles => self.pole_table().cloned(),
            Pane::Gains => self.gains_table.clone(),
            Pane::Sensitivity => self.sensitivity_table(),
            Pane::Controllability => self.modal_table.clone(),
            Pane::RootLocus => self.locus.as_ref().map(|l| l.table.clone()),
            Pane::TimePlots | Pane::ArmView => self.sim.as_ref().map(|v| v.table()),
            Pane::Beam => match &self.beam {
                Some(Ok(b)) => Some(b.roots.clone()),
                _ => None,
            },
            Pane::Log => {
                let mut t = Table::new("log", &[("index", ""), ("action", ""), ("result", "")]);
                for (i, e) in self.log.iter().enumerate() {
                    let r = match &e.result {
                        Ok(m) => m.clone(),
                        Err(e) => format!("error: {e}"),
                    };
                    t.rows.push(vec![
                        Cell::Int(i as i64 + 1),
                        Cell::Text(e.action.clone()),
                        Cell::Text(r),
                    ]);
                }
                Some(t)
            }
        }
    }

    /// Number of rows of a pane (for moving the selection).
    pub fn rows(&self, pane: Pane) -> usize {
        match pane {
            Pane::Parameters => self.fields.len(),
            Pane::Poles => self.pole_table().map(|t| t.rows.len()).unwrap_or(0),
            // The pane shows one row per state (the table's columns after `input`).
            Pane::Gains => self
                .gains_table
                .as_ref()
                .map(|t| t.columns.len().saturating_sub(1))
                .unwrap_or(0),
            Pane::Sensitivity => self.sens.as_ref().map(|d| d.poles.len()).unwrap_or(0),
            Pane::Controllability => self.modal_table.as_ref().map(|t| t.rows.len()).unwrap_or(0),
            Pane::RootLocus => self.locus.as_ref().map(|l| l.points.len()).unwrap_or(0),
            Pane::TimePlots => self.sim.as_ref().map(|v| v.signals.len()).unwrap_or(0),
            Pane::ArmView => self
                .sim
                .as_ref()
                .map(|v| v.out.main.rows.len())
                .unwrap_or(0),
            Pane::Beam => match &self.beam {
                Some(Ok(b)) => b.shapes.len(),
                _ => 0,
            },
            Pane::Log => self.log.len(),
        }
    }
}

/// The embedded default scenario's document (with its comments).
pub fn default_document() -> Option<Document> {
    Document::parse(DEFAULT_SCENARIO, "<embedded example3.toml>").ok()
}
