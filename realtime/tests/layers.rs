//! The realtime renderer's modules form one-way layers: each module imports only modules of
//! lower layers (read from the sources by the workspace's `layers` check), and every module has
//! its place in [`LAYERS`] (a new one must be placed).
//!
//! From the bottom: the renderer's vocabulary (formats, errors, WGSL, uniforms, pipeline
//! state), the passes that build their step's state from it and the catalogue of mistakes that
//! changes it, the plan that composes them, the GPU the renderer and the prepared scene share,
//! the renderer, its targets and captures, and the viewer on top, in layers of its own.

use layers::Layers;

/// Lowest first. Modules on one line share a layer and must not import each other.
const LAYERS: Layers = Layers {
    layers: &[
        &["root"], // lib.rs's own items: none, only its re-exports
        &["error", "formats", "output", "shaders", "uniforms"],
        &["state"],
        &["opaque", "flat", "mutants"],
        &["halo", "glass", "sky::plan"], // a halo object is drawn as an opaque one, with the stencil on
        &["plan"],
        &["device"],
        &["sky::gpu"],
        &["prepared", "pipelines"],
        &["renderer"],
        &["target"],
        &["capture"],
        // The viewer, bottom up: its pieces, the panel, the window's GPU, the event loop.
        &["viewer::controls", "viewer::timing", "viewer::blit", "viewer::panels::fields"],
        &["viewer::script", "viewer::target", "viewer::panels::frame", "viewer::panels::light", "viewer::panels::lighting", "viewer::panels::stencil"],
        &["viewer::options", "viewer::panel_layer", "viewer::shots", "viewer::panels"],
        &["viewer::scenes", "viewer::extension", "viewer::gpu"],
        &["viewer::app"],
        &["viewer"],
    ],
    namespaces: &["sky"],
    families: &[],
};

#[test]
fn the_realtime_modules_import_only_lower_layers() {
    layers::assert_one_way(env!("CARGO_MANIFEST_DIR"), &LAYERS);
}
