//! The interactive viewer, `realtime view [SCENE]`: a winit window with the original's controls
//! and its "Scene Parameters" panel (egui), drawn by the very renderer of the headless command.
//!
//! Each frame the scene is rendered by [`crate::Renderer::encode`] into an `Rgba8Unorm` target
//! (the same `Prepared`, plan and passes as a capture; the scene is prepared again only when a
//! mesh or texture changes), copied texel for texel to the window by a full-screen blit (no
//! sRGB conversion), and the panel is drawn on top. What the user sees is therefore the frame
//! `realtime render` writes for the same scene, and "Save frame" writes it with the scene file
//! that renders it again (`scene::file::to_toml`).
//!
//! Scripts (`--script`, see [`script`]) drive the same handlers as real input, so the viewer
//! can be tested and timed without a person. See `docs/viewer.md`.

pub mod blit;
pub mod controls;
pub mod extension;
pub mod gpu;
pub mod options;
pub mod panel_layer;
pub mod panels;
pub mod scenes;
pub mod script;
pub mod shots;
pub mod target;
pub mod timing;

mod app;

pub use extension::Extension;
pub use options::{Options, Outcome, ViewerError};

/// Opens the window and runs until ESC, the window's close button, or the end of the script.
pub fn run(options: Options) -> Result<Outcome, ViewerError> {
    app::run(options, None)
}

/// [`run`] with a panel of another crate's (see [`Extension`]).
pub fn run_with(options: Options, extension: Box<dyn Extension>) -> Result<Outcome, ViewerError> {
    app::run(options, Some(extension))
}

/// The environment variable that makes a missing display an error for the window tests
/// (`realtime/tests/viewer.rs`, `compare/tests/view.rs`) instead of a skip; CI (`.ci/run`) sets it.
pub const REQUIRE_DISPLAY: &str = "VERITY_REQUIRE_DISPLAY";

/// For window tests that cannot get a display: prints `SKIPPED: why` and returns, or panics
/// with `why` when [`REQUIRE_DISPLAY`] is set to anything but empty or `0`.
pub fn skip_without_display(why: &str) {
    let required = std::env::var(REQUIRE_DISPLAY).is_ok_and(|v| !v.is_empty() && v != "0");
    assert!(!required, "{REQUIRE_DISPLAY} is set, so a window test may not skip: {why}");
    eprintln!("SKIPPED: {why}");
}
