//! `realtime`: Verity's wgpu renderer, drawing the frame contract of `docs/realtime.md` and the
//! project's design (`The frame contract`) exactly, headless or into a window.
//!
//! One code path serves every use. A [`Renderer`] owns the device, the layouts and the caches
//! of shader modules and pipelines; [`Renderer::prepare`] uploads a scene once into a
//! [`Prepared`]; [`Renderer::render`] (or [`Renderer::encode`], for callers that add their
//! own passes) draws a frame into a [`TargetViews`] and returns the [`FramePlan`] it ran;
//! [`Renderer::capture`] does all three into an [`Offscreen`] target and reads the frame back.
//!
//! The passes live in modules named after the step of the contract they implement, each with
//! its WGSL beside it: [`opaque`] (steps 1 and 5), [`halo`] (steps 2 and 4), [`glass`] (step 3)
//! and [`flat`] (the compute pass that replaces the original's geometry shader), and [`sky`]
//! (the original's cube-map skybox, drawn where the scene's pass order puts it). The shading
//! math shared by every lit shader is `shaders/lighting.wgsl`, the WGSL twin of
//! `scene::shading` ([`shaders`]).
//!
//! The modules, lowest layer first (each imports only lower ones; `tests/layers.rs` checks it):
//! the vocabulary ([`error`], the targets' formats (`formats.rs`), [`shaders`], [`uniforms`],
//! [`output`], and [`state`]: what a draw is for and the fixed-function state the contract
//! gives it); the passes, which build their step's state from it, and [`mutants`], which
//! changes it as a mistake does, and the sky's draw ([`sky::plan`](mod@sky::plan)); [`plan`], which composes
//! the passes' states into each draw's pipeline; the GPU the renderer and a [`Prepared`] scene
//! share (`device.rs`: device, layouts, samplers); what the GPU holds of the sky
//! ([`sky::gpu`]); [`prepared`] and the pipeline caches (`pipelines.rs`); the [`Renderer`]
//! (`renderer.rs`); [`target`] and [`capture`]; the [`viewer`] on top.
//!
//! ```no_run
//! let scene = scene::load(std::path::Path::new("assets/scenes/stencil.toml"))?;
//! let renderer = realtime::Renderer::new_headless()?;
//! let frame = renderer.capture(&scene, &realtime::CaptureOptions { hdr: false, masks: true, msaa: 1, ..Default::default() })?;
//! realtime::output::write_color_png(std::path::Path::new("frame.png"), &frame.color)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod capture;
mod device;
pub mod error;
pub mod flat;
mod formats;
pub mod glass;
pub mod halo;
pub mod mutants;
pub mod opaque;
pub mod output;
mod pipelines;
pub mod plan;
pub mod prepared;
mod renderer;
pub mod shaders;
pub mod sky;
pub mod state;
pub mod target;
pub mod uniforms;
pub mod viewer;

pub use capture::{CaptureOptions, Frame, Timings};
pub use error::Error;
pub use mutants::{Inject, Mutant, Mutants};
pub use plan::{DrawRole, FramePlan, PipelineKey, ShaderKind};
pub use prepared::Prepared;
pub use device::quiet_device_select;
pub use formats::{COLOR_FORMAT, DEPTH_FORMAT, HDR_FORMAT, MASK_FORMAT, VERTEX_BYTES};
pub use renderer::{Renderer, TargetViews};
pub use target::{Offscreen, Readback};
