//! `compare`: how far a realtime frame is from its reference, pixel by pixel and effect by
//! effect, and what each gain in accuracy costs in time.
//!
//! [`frame`] reads frames, [`metrics`] and [`flip`] measure them, [`maps`] draws the error maps,
//! [`masks`] turns mask frames into per-halo agreement and regions, and [`report`] runs both
//! renderers over the bundled scenes and gates the result; [`explain`] names the mistakes behind
//! a wrong frame, scoring its hypotheses with [`score`].
#![deny(missing_docs)]

pub mod backends;
pub mod chart;
pub mod cost;
pub mod explain;
pub mod fit;
pub mod flip;
pub mod images;
pub mod frame;
pub mod gate;
pub mod html;
pub mod maps;
pub mod masks;
pub mod metrics;
pub mod mutants;
pub mod predict;
pub mod report;
pub mod score;
pub mod view;
