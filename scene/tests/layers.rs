//! The scene crate's modules form one-way layers: each module imports only modules of lower
//! layers (read from the sources by the workspace's `layers` check), and every module has its
//! place in [`LAYERS`] (a new one must be placed).
//!
//! From the bottom: numbers, cameras, textures and the steps of the frame; the shading
//! equation, meshes and the annex's constants (`formula`); the lighting block; the resolved
//! scene (`model`) and what a frame of it must simulate (`effects`); the debug views and the
//! catalogue of mistakes; the parameters a mistake can shift and the command line's overrides;
//! the scene file (writing, then reading) and the command line on top.

use layers::Layers;

/// Lowest first. Modules on one line share a layer and must not import each other.
const LAYERS: Layers = Layers {
    layers: &[
        &["root"], // lib.rs's own items: assets_dir, bundled_scenes
        &["real", "camera", "texture", "pass"],
        &["shading", "output", "sky"],
        &["mesh", "formula", "procedural"],
        &["primitives", "lighting"],
        &["model"], // the scene holds its lighting block, meshes, textures and formula
        &["effects"],
        &["view", "mutants"],
        &["params", "derivation"],
        &["overrides"],
        &["file::write"],
        &["file", "cli"],
    ],
    namespaces: &[],
    families: &["mutants"], // the catalogue and its sets (`mutants::set`) are one module
};

#[test]
fn the_scene_modules_import_only_lower_layers() {
    layers::assert_one_way(env!("CARGO_MANIFEST_DIR"), &LAYERS);
}
