//! The catalogue's mistakes (`scene::mutants`) as alternative evaluations of the reference's
//! shading and pass logic: `Settings::mistakes` renders "the contract with mistake M", which
//! `compare explain` compares with a wrong frame to name the mistake behind it.
//!
//! Each mistake is written here as the realtime renderer's injection makes it (the `MUTANT`
//! branches of its WGSL, or its plan's changed state and draw order), in the reference's terms:
//!
//! - **the lighting equation** (`lighting::light_components`, `shading_lights`, `combine`): the
//!   same sum as `scene::shading::light_components`, with the one term, factor or input the
//!   mistake changes; without a mistake of the equation, `scene::shading`'s own functions run;
//! - **the normals and faces** (`lighting::vertex_normals`, `flat_inputs`): what Phong, Gouraud and
//!   Flat are fed;
//! - **the alpha test** (`mesh::alpha_threshold`) and **the halo meshes** (`mesh::inflated`);
//! - **pass logic** (the passes read `passes::PassMistakes`): depth tests, stencil bits, culling,
//!   blending and draw order.
//!
//! Each family sits in the layer it changes: [`mesh`] (the halo meshes, the alpha threshold:
//! below the geometry), [`passes`] (pass logic: below the passes), [`lighting`] (the lighting
//! equation: below the shader), and [`changes`] declares per entry which of them it changes,
//! so that a hypothesis is rendered again only there (`crate::Contract`).
//!
//! Mistakes combine (a `Mutants` set: `compare explain` tries pairs). Every mistake of the
//! catalogue is evaluated (none is left out): the catalogue holds no
//! mistake that only a rasterizer can make, such as a depth-buffer format.

pub mod changes;
pub mod lighting;
pub mod mesh;
pub mod passes;
