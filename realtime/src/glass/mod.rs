//! Step 3 of the frame contract: glass, after every opaque object and before the halos.
//! Blending `src·α + dst·(1 − α)` (colour and alpha alike), depth test less, depth write off
//! (so the halos of step 4 show through glass and through its opaque frame, the original's
//! known artefact), no culling, no stencil; the unlit shader with `GLASS = true` discards below
//! alpha 0.3 and writes the texture's alpha. In the mask target glass writes only B.

use crate::state::{Blend, Compare, Cull, MaskChannel, StatePlan};

/// The glass state.
pub fn state() -> StatePlan {
    StatePlan {
        depth_compare: Compare::Less,
        depth_write: false,
        cull: Cull::None,
        blend: Some(Blend::AlphaOver),
        stencil: None,
        mask: MaskChannel::Glass,
    }
}
