//! The formats of the frame's targets and the layout of a vertex: constants the plan names in
//! its pipelines' labels and keys, the renderer's pipelines and targets are made with, and the
//! prepared scene's vertex buffers follow. A module of their own, below all three.

/// The colour format of captured frames (not sRGB: values are written as computed).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The colour format of the HDR copy (blending works on it, nothing is clamped).
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The mask target's format: R object, G halo, B glass, A coverage.
pub const MASK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Uint;
/// The depth format of frames without halos (no stencil aspect at all).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Bytes per interleaved vertex: position (3 × f32), normal (3), uv (2).
pub const VERTEX_BYTES: u64 = 32;
