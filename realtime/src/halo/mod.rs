//! Steps 2 and 4 of the frame contract: the stencil halos.
//!
//! Step 2 draws each halo object like an opaque one, with the stencil test on: compare always,
//! reference 0xFF, write mask `1 << bit`, pass op replace; an ally also replaces on depth
//! failure (its whole silhouette is marked, even behind obstacles), an enemy keeps.
//!
//! Step 4 draws each halo: the object's mesh inflated in the vertex shader by the halo's
//! thickness along the normalized object normal (object space, before the transform, with the
//! object's own `clip_from_object`), one flat colour, where the object's bit is clear (read
//! mask = its bit, compare equal to reference 0, write mask 0), depth write off, depth test
//! less for an enemy and always for an ally, back faces culled.

use crate::state::{Compare, Cull, MaskChannel, StatePlan, StencilOp, StencilPlan};
use crate::shaders;

/// The halo shader.
pub const HALO_WGSL: &str = include_str!("draw.wgsl");

/// Reference value of step 2.
pub const OBJECT_STENCIL_REFERENCE: u32 = 0xFF;
/// Reference value of step 4.
pub const HALO_STENCIL_REFERENCE: u32 = 0;

/// State of a halo object (step 2).
pub fn object_state(bit: u32, ally: bool) -> StatePlan {
    StatePlan {
        stencil: Some(StencilPlan {
            compare: Compare::Always,
            reference: OBJECT_STENCIL_REFERENCE,
            read_mask: 0xFF,
            write_mask: 1 << bit,
            fail_op: StencilOp::Keep,
            depth_fail_op: if ally { StencilOp::Replace } else { StencilOp::Keep },
            pass_op: StencilOp::Replace,
        }),
        ..crate::opaque::state()
    }
}

/// State of a halo (step 4).
pub fn halo_state(bit: u32, ally: bool) -> StatePlan {
    StatePlan {
        depth_compare: if ally { Compare::Always } else { Compare::Less },
        depth_write: false,
        cull: Cull::Back,
        blend: None,
        stencil: Some(StencilPlan {
            compare: Compare::Equal,
            reference: HALO_STENCIL_REFERENCE,
            read_mask: 1 << bit,
            write_mask: 0,
            fail_op: StencilOp::Keep,
            depth_fail_op: StencilOp::Keep,
            pass_op: StencilOp::Keep,
        }),
        mask: MaskChannel::Halo,
    }
}

/// The module of halo pipelines.
pub fn source(masks: bool) -> String {
    shaders::compose(&[shaders::COMMON, shaders::LIGHTING, shaders::mask_snippet(masks), HALO_WGSL])
}
