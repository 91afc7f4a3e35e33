//! `compare`: how far a realtime frame is from its reference, pixel by pixel and effect by
//! effect, what each gain in accuracy costs in time, and which mistakes explain a wrong frame.
//!
//! Three subsystems in one-way layers (`compare/tests/layers.rs`), each in its own folder:
//! - [`measure`]: frames and what is measured of them — [`measure::frame`] reads frames,
//!   [`measure::metrics`] and [`measure::flip`] measure them, [`measure::maps`] draws the error
//!   maps, [`measure::masks`] turns mask frames into per-halo agreement and regions, and
//!   [`measure::images`] compares two frames region by region;
//! - [`report`]: both renderers over the bundled scenes, gated — [`report::gate`] the bounds,
//!   [`report::cases`] the cases, [`report::compared`] one case's comparison,
//!   [`report::run`](mod@report::run) the run (and its shards), [`report::merge`](mod@report::merge)
//!   the shards' merge, [`report::page`] the HTML,
//!   [`report::backends`] the renderers it drives; [`report::study`], [`report::cost`] and
//!   [`report::chart`] the study of what accuracy costs;
//! - [`explain`]: the mistakes behind a wrong frame — [`explain::verdict`] the answer and its
//!   types, [`explain::run`] the search over the catalogue ([`explain::render`] its renders,
//!   [`explain::search`] the combinations), scored by [`explain::score`], with the numbers
//!   fitted by [`explain::fit`] (on [`explain::minimize`]) and pairs predicted by
//!   [`explain::predict`]; [`explain::page`] writes its page, [`explain::bench`] what the
//!   benches share.
//!
//! Above explain, [`grade`]: one build judged requirement by requirement across its frames —
//! [`grade::build`] its folder, [`grade::evidence`] the frames' evidence added up, [`grade::page`]
//! its page, [`grade::run`](mod@grade::run) the run.
//!
//! Above them: [`mutants`] (does the gate catch the catalogue's mistakes?) and [`view`] (the
//! viewer with a reference panel).
#![deny(missing_docs)]

pub mod explain;
pub mod grade;
pub mod measure;
pub mod mutants;
pub mod report;
pub mod view;
