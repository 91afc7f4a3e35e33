//! What one run of the viewer takes ([`Options`]) and gives back ([`Outcome`], or a
//! [`ViewerError`]): the words the window loop, the GPU set-up and the callers share, below
//! all of them (`viewer` re-exports them).

use std::path::PathBuf;

use super::script;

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
