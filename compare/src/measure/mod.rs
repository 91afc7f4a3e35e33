//! Frames and what is measured of them: reading frames, per-pixel metrics, FLIP, error maps,
//! masks and regions, and the comparison of two frames region by region.

pub mod frame;
pub mod metrics;
pub mod flip;
pub mod maps;
pub mod masks;
pub mod images;
pub mod envelope;
