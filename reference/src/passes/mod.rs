//! The frame contract's passes, each the visibility it asks of the crate's `trace` layer and
//! what it composes into the samples, shading through its `surface` layer: pass 1
//! (`opaque`), passes 2 and 4 ([`halo`]), pass 3 ([`glass`]), pass 5 (`markers`), and the sky (`sky`), wherever the order puts it. No pass
//! imports another; `crate::render` sequences them.

pub mod glass;
pub mod halo;
pub(crate) mod markers;
pub(crate) mod opaque;
pub(crate) mod sky;
