//! One file per pane; each has `render(app, frame, area, focused)`.

pub mod params;
pub mod poles;
