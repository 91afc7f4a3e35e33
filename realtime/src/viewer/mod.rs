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
pub mod panel_layer;
pub mod panels;
pub mod scenes;
pub mod script;
pub mod target;
pub mod timing;

mod app;

use std::path::PathBuf;

/// How to run the viewer.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// A scene file to start on (else the bundled lighting scene); T cycles through the bundled
    /// scenes and this one.
    pub scene: Option<PathBuf>,
    /// A script of timed inputs; the viewer exits when it ends.
    pub script: Option<PathBuf>,
    /// Write the last presented window contents (panel included) here on exit.
    pub screenshot: Option<PathBuf>,
    /// Print frame-time statistics on exit.
    pub report_frame_times: bool,
    /// Where "Save frame" writes `frame-N.png` and `frame-N.toml` (default: the current folder).
    pub save_dir: Option<PathBuf>,
    /// An entry of the catalogue of mistakes and variants drawn into every frame (as
    /// `realtime render --inject`): a stand-in for someone else's build, for trying
    /// `compare explain` on a real window's screenshot. `None`: the contract.
    pub inject: crate::Mutants,
}

/// Why the viewer stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// There is no display to open a window on.
    #[error("cannot open a window: {0}. Run the viewer on a desktop, set DISPLAY (X11) or WAYLAND_DISPLAY, or run it under a virtual display: xvfb-run -a -s \"-screen 0 1024x768x24\" realtime view")]
    NoDisplay(String),
    /// The renderer failed (no adapter, a device error, a scene it cannot draw).
    #[error(transparent)]
    Render(#[from] crate::Error),
    /// The window's surface cannot be used.
    #[error("the window's surface: {0}")]
    Surface(String),
    /// wgpu reported an error outside the renderer's own checks.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// A scene file does not load.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// The script does not parse.
    #[error(transparent)]
    Script(#[from] script::ScriptError),
    /// A scripted command failed (a panel value that does not exist, an unwritable file).
    #[error("{0}")]
    Command(String),
}

/// What a run leaves behind.
#[derive(Debug, Default)]
pub struct Outcome {
    /// The frame-time report (when asked for).
    pub frame_times: Option<String>,
    /// Files written (saved frames, scene files, screenshots).
    pub written: Vec<PathBuf>,
}

pub use extension::Extension;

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
