//! Step 1 (and 5) of the frame contract: opaque objects without halos, and light markers.
//! Depth test less, depth write on, back faces culled (counter-clockwise front), no stencil,
//! no blending. Its shaders — lit Phong/Gouraud (`lit.wgsl`) and unlit (`unlit.wgsl`) — also
//! draw the halo objects of step 2 and, with `GLASS = true`, the glass of step 3.

use crate::state::{Compare, Cull, MaskChannel, StatePlan};
use crate::shaders::{self, Maps};

/// Lit objects, Phong and Gouraud entry points.
pub const LIT_WGSL: &str = include_str!("lit.wgsl");
/// Unlit objects (texture × colour).
pub const UNLIT_WGSL: &str = include_str!("unlit.wgsl");

/// The opaque state.
pub fn state() -> StatePlan {
    StatePlan { depth_compare: Compare::Less, depth_write: true, cull: Cull::Back, blend: None, stencil: None, mask: MaskChannel::Object }
}

/// The module of lit Phong/Gouraud pipelines.
pub fn lit_source(maps: Maps, masks: bool) -> String {
    shaders::compose(&[
        shaders::COMMON,
        shaders::LIGHTING,
        shaders::MARKERS,
        shaders::VIEW,
        shaders::LIT,
        &shaders::maps_snippet(maps),
        shaders::mask_snippet(masks),
        LIT_WGSL,
    ])
}

/// The module of unlit pipelines.
pub fn unlit_source(textured: bool, masks: bool) -> String {
    shaders::compose(&[shaders::COMMON, shaders::LIGHTING, shaders::VIEW, &shaders::unlit_texture_snippet(textured), shaders::mask_snippet(masks), UNLIT_WGSL])
}
