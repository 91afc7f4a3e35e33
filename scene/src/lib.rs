//! `scene`: the one definition both Verity renderers read.
//!
//! A scene file (TOML) becomes a [`Scene`]: camera, size, lighting block, materials, objects,
//! meshes and textures, validated once here so that neither renderer has to guess. From a scene
//! come its [`Effects`] (what a frame must simulate, and nothing more), its [`LightingBlockRaw`]
//! (the std140 uniform block) and, in [`shading`], the lighting equation both renderers follow.
//!
//! The modules, lowest layer first (each imports only lower ones; `tests/layers.rs` checks it):
//!
//! - [`real`], [`camera`], [`texture`], [`pass`]: numbers (f32/f64), cameras, textures and
//!   samplers, the steps of the frame contract;
//! - [`shading`] (the lighting equation), [`output`] (PNG and EXR), [`sky`] (the cube-map sky);
//! - [`mesh`] (OBJ loading, validation), [`formula`] (the annex's constants) and
//!   [`procedural`] textures (the sky's faces among them);
//! - [`primitives`] (generated meshes) and [`lighting`] (the lighting block);
//! - [`model`]: the resolved [`Scene`], with its meshes' definitions ([`model::MeshSpec`]);
//! - [`effects`]: what a frame of a scene must simulate;
//! - [`view`] (the debug views) and [`mutants`] (the catalogue of mistakes);
//! - [`params`]: the numbers a mistake can shift; [`overrides`]: the command line's edits;
//! - [`file`](mod@file): the scene file, read ([`load`], [`parse`]) and written ([`file::to_toml`]);
//!   [`cli`]: the renderers' shared options.
#![deny(missing_docs)]

pub mod camera;
pub mod cli;
pub mod derivation;
pub mod effects;
pub mod file;
pub mod formula;
pub mod lighting;
pub mod mutants;
pub mod mesh;
pub mod model;
pub mod output;
pub mod overrides;
pub mod params;
pub mod pass;
pub mod primitives;
pub mod procedural;
pub mod real;
pub mod shading;
pub mod sky;
pub mod texture;
pub mod view;

pub use camera::{Camera, CameraRig};
pub use effects::{Effects, HaloEffect, LightingEffect};
pub use file::{load, parse, ErrorKind, SceneError};
pub use lighting::{Light, LightingBlockRaw, Lighting, LitMaterial, Shading, LIGHTING_BLOCK_SIZE};
pub use mesh::{Mesh, MeshError, MeshReport, NormalPolicy};
pub use model::{Halo, Material, MaterialKind, MeshAsset, Object, ObjectMaterial, Role, Scene, Transform};
pub use overrides::Overrides;
pub use formula::Formula;
pub use params::Param;
pub use pass::Pass;
pub use real::{Real, V3};
pub use shading::SpotModel;
pub use sky::Sky;
pub use texture::{Image, Texture};
pub use view::View;

/// The workspace's `assets/` folder (for tools and tests; scene files name their own paths).
pub fn assets_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

/// The bundled scene files, in the order the viewer cycles through them.
pub fn bundled_scenes() -> Vec<std::path::PathBuf> {
    ["lighting.toml", "stencil.toml"].iter().map(|n| assets_dir().join("scenes").join(n)).collect()
}
