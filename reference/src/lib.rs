//! Verity's ground truth: the frame contract evaluated per pixel by an Embree 4 ray caster.
//!
//! [`embree`] is the crate's own binding to Embree 4.4 (devices, triangle-mesh scenes, single
//! and packet ray queries, filter callbacks); the reference renderer is built on it.

pub mod embree;
