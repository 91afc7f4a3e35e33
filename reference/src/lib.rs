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
//! The crate is organised in one-way layers, lowest first (no module imports a module above
//! it, and no pass imports another: `tests/reference/layers.rs` reads the sources to check):
//! 1. [`embree`] (the crate's own binding to Embree 4.4), [`settings`] (what a render is asked
//!    for), [`Error`], [`counts`] (what the passes count), the samples the passes compose, and
//!    [`camera`] (primary rays and sub-pixel samples);
//! 2. [`textures`] (GPU-style sampling), [`mesh`] (each object's f64 mesh, exact hits, the
//!    quad's uv derivatives), [`filters`] (what Embree's filters run: the alpha test, the
//!    glass candidates, the markers' skip), the mistakes of the meshes and of pass logic
//!    ([`mistakes::mesh`], [`mistakes::passes`]) and what each entry changes
//!    ([`mistakes::changes`]);
//! 3. [`geometry`]: the Embree scenes each effect needs;
//! 4. `trace`: visibility — the packet in flight, one Embree query (cast, or read from a kept
//!    contract's log), exact hits, what passes 1 and 2 leave for the others; and [`stats`], the
//!    record of a frame;
//! 5. shading: [`mistakes::lighting`] (the lighting equation's mistakes), [`shading`] (the
//!    lighting equation at a hit, `scene::shading` in f64 or f32), `surface` (what a surface
//!    shows: materials, maps, unlit textures, glass colour, debug-view values);
//! 6. [`passes`]: each pass's visibility and what it composes — `opaque` (pass 1, and the colour
//!    of passes 1–2), [`passes::halo`] (passes 2 and 4), [`passes::glass`] (pass 3), `markers`
//!    (pass 5);
//! 7. [`film`]: how samples are stored, resolved and written, and the frame's buffers;
//! 8. [`mod@render`]: the orchestration — bands in parallel, each packet through the passes
//!    ([`render()`]), a contract kept for its hypotheses ([`Contract`]), with `progress` (the
//!    bar, the caller's control) — and `primary` (the benchmark's floor,
//!    [`trace_primary_only`]).
//!
//! ```no_run
//! let scene = scene::load(std::path::Path::new("assets/scenes/stencil.toml"))?;
//! let frame = reference::render(&scene, &reference::Settings::default())?;
//! frame.write_png(std::path::Path::new("/tmp/stencil.png"))?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod camera;
pub mod counts;
pub mod embree;
mod error;
pub mod film;
pub mod filters;
pub mod geometry;
pub mod mesh;
pub mod mistakes;
pub mod passes;
mod primary;
mod progress;
pub mod render;
mod sample;
pub mod settings;
pub mod shading;
pub mod sky;
pub mod stats;
mod surface;
pub mod textures;
mod trace;

pub use error::{Error, InternalError, WriteReason};
pub use film::Frame;
pub use primary::{trace_primary_only, PrimaryTiming};
pub use render::{render, render_contract, render_envelope, render_reusing, samples_mipmaps, Contract, Envelope};
pub use settings::{Control, Outputs, Settings, SettingsError};
pub use stats::Stats;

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
