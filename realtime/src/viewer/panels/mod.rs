//! The "Scene Parameters" panel, one file per part: each part is a plain `Default + PartialEq`
//! struct with `fn ui(&mut self, ui)` (a straight line of widgets with hover hints) and
//! `fn set(&mut self, field, value)` for scripts, which name the same fields. A part only holds
//! the values it shows; the viewer writes a part into the scene when it changed (see
//! `viewer::scenes`), so the next frame shows every change. What the parts share (the colour and
//! vector widgets, the values as scripts write them) is [`fields`], below them.

pub mod fields;
pub mod frame;
pub mod light;
pub mod lighting;
pub mod stencil;

pub use fields::{color_ui, parse_bool, parse_color, parse_number, parse_numbers, vec3_ui, SetError, ValueError, ANY};
pub use frame::FramePanel;
pub use light::LightPanel;
pub use lighting::{LightingPanel, Model};
pub use stencil::StencilPanel;
