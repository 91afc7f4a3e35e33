//! Verity's ground truth: the frame contract evaluated per pixel by an Embree 4 ray caster.
//!
//! For each pixel (or each of its `N×N` stratified samples) the reference casts the camera ray
//! and evaluates the GPU's five passes exactly as `docs/frame-contract.md` specifies them
//! (section "Reference"): back-face culling, alpha discard as an Embree hit filter, the depth
//! test, the stencil bits of the halo objects, glass blended in draw order, halos, light
//! markers; the lighting equation of `scene::shading` in f64 at the exact hit point; textures
//! sampled as the GPU samples them, with the level of detail from the pixel quad's
//! derivatives. Every frame records what it built and cast ([`Stats`]).
//!
//! The crate is organised by concept:
//! - [`embree`]: the crate's own binding to Embree 4.4;
//! - [`camera`]: primary rays and sub-pixel samples;
//! - [`geometry`]: the f64 meshes and the Embree scenes each effect needs;
//! - the passes, as the realtime renderer has them: `opaque` (pass 1, and the colour of
//!   passes 1–2), [`halo`] (pass 2, the halo objects and their stencil bits; pass 4, their
//!   rings), [`glass`] (pass 3, glass surfaces in draw order), `markers` (pass 5), each with its
//!   pass function, over what they share (`trace`: the packet in flight, one Embree query,
//!   exact hits);
//! - `surface`: what a surface shows (materials, maps, unlit textures, glass colour, debug-view
//!   values);
//! - [`shading`]: the lighting equation at a hit (`scene::shading` in f64 or f32);
//! - [`mistakes`]: the catalogue's mistakes as alternative evaluations of the shading and the
//!   passes (`Settings::mistake`, what `compare explain` renders);
//! - [`textures`]: GPU-style sampling and texture derivatives;
//! - [`film`]: how samples are stored, resolved and written, and the frame's buffers;
//! - [`settings`]: what a render is asked for (settings, outputs, control);
//! - [`stats`]: the record of a frame;
//! - [`mod@render`]: the orchestration: bands in parallel, each packet through the passes
//!   ([`render()`]), with `progress` (the bar, the caller's control) and `primary` (the
//!   benchmark's floor, [`trace_primary_only`]).
//!
//! ```no_run
//! let scene = scene::load(std::path::Path::new("assets/scenes/stencil.toml"))?;
//! let frame = reference::render(&scene, &reference::Settings::default())?;
//! frame.write_png(std::path::Path::new("/tmp/stencil.png"))?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod camera;
pub mod embree;
pub mod film;
pub mod geometry;
pub mod glass;
pub mod halo;
mod markers;
pub mod mistakes;
mod opaque;
mod primary;
mod progress;
pub mod render;
pub mod settings;
pub mod shading;
pub mod stats;
mod surface;
pub mod textures;
mod trace;

pub use film::Frame;
pub use primary::{trace_primary_only, PrimaryTiming};
pub use render::{render, render_contract, render_reusing, Contract};
pub use settings::{Control, Outputs, Settings, SettingsError};
pub use stats::Stats;

use std::path::PathBuf;

/// Rays per packet: a 4×4 block of pixels, cast with `rtcIntersect16`.
pub const PACKET: usize = 16;

/// Precision of the lighting equation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// f64 (the reference's default).
    #[default]
    F64,
    /// f32, as a GPU computes.
    F32,
}

impl Precision {
    /// Parses `f32` or `f64`.
    pub fn parse(s: &str) -> Result<Self, ParsePrecisionError> {
        match s {
            "f64" => Ok(Precision::F64),
            "f32" => Ok(Precision::F32),
            _ => Err(ParsePrecisionError(s.to_owned())),
        }
    }
}

/// A precision name that is neither `f32` nor `f64` (the name as given).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expected f32 or f64, got {0:?}")]
pub struct ParsePrecisionError(pub String);

/// Why a frame could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Embree refused something (device, scene, geometry).
    #[error(transparent)]
    Embree(#[from] embree::Error),
    /// A setting is out of range.
    #[error("invalid render settings: {0}")]
    Settings(settings::SettingsError),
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
    /// The render was cancelled through its [`Control`].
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
        /// The [`Outputs`] field that was false.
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
