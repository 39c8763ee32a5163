//! One file per pane, each with `render(app, frame, area, focused)`; [`render`] dispatches
//! on the [`Pane`] enum.

pub mod armview;
pub mod beam;
pub mod chrome;
pub mod controllability;
pub mod gains;
pub mod locus;
pub mod log;
pub mod params;
pub mod poles;
pub mod sensitivity;
pub mod table_layout;
pub mod table_view;
pub mod timeplot;

use super::app::{App, Pane};
use ratatui::Frame;
use ratatui::layout::Rect;

/// Draw a pane.
pub fn render(pane: Pane, app: &App, f: &mut Frame, area: Rect, focused: bool) {
    match pane {
        Pane::Parameters => params::render(app, f, area, focused),
        Pane::Poles => poles::render(app, f, area, focused),
        Pane::Gains => gains::render(app, f, area, focused),
        Pane::Sensitivity => sensitivity::render(app, f, area, focused),
        Pane::Controllability => controllability::render(app, f, area, focused),
        Pane::RootLocus => locus::render(app, f, area, focused),
        Pane::TimePlots => timeplot::render(app, f, area, focused),
        Pane::ArmView => armview::render(app, f, area, focused),
        Pane::Beam => beam::render(app, f, area, focused),
        Pane::Log => log::render(app, f, area, focused),
    }
}
