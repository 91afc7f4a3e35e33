//! The reference renderer's integration tests, one binary with a module per topic: analytic
//! scenes with closed-form answers, the stencil scene's masks, the effects record, finite
//! outputs, outputs on request, textures, and the command line.

mod analytic;
mod msaa;
mod cli;
mod contract;
mod layers;
mod effects;
mod envelope;
mod finite;
mod outputs;
mod sky;
mod stencil;
mod textures;
mod util;
