//! Why a frame could not be rendered or written ([`Error`]).

use std::path::PathBuf;

use crate::embree;

/// Why a frame could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Embree refused something (device, scene, geometry).
    #[error(transparent)]
    Embree(#[from] embree::Error),
    /// A setting is out of range.
    #[error("invalid render settings: {0}")]
    Settings(#[from] crate::settings::SettingsError),
    /// The worker pool could not start.
    #[error("cannot start {threads} render threads: {reason}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why not (rayon's error, told in this message).
        reason: rayon::ThreadPoolBuildError,
    },
    /// An output could not be written.
    #[error("cannot write {}: {reason}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why not.
        reason: WriteReason,
    },
    /// The render was cancelled through its [`crate::Control`].
    #[error("the render was cancelled")]
    Cancelled,
    /// A broken invariant (a bug in the reference).
    #[error("internal error: {0}")]
    Internal(InternalError),
}

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteReason {
    /// Encoding or the file itself (the project's one PNG/EXR writer, `scene::output`).
    #[error(transparent)]
    Output(#[from] scene::output::WriteError),
    /// The frame was rendered without what this output needs.
    #[error("the frame was rendered without {what} (Settings::outputs.{field} was false)")]
    NotComputed {
        /// What is missing ("its HDR track").
        what: &'static str,
        /// The [`crate::Outputs`] field that was false.
        field: &'static str,
    },
}

/// A broken invariant: what the reference found that it never should.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InternalError {
    /// Embree numbered a scene's geometries otherwise than in the order they were added.
    #[error("Embree gave geometry id {got}, expected {expected}")]
    GeometryId {
        /// The id Embree returned.
        got: u32,
        /// The number of geometries added before it.
        expected: usize,
    },
}
