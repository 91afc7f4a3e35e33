//! The reference's modules form one-way layers: each module imports only modules of lower
//! layers (read from the sources by the workspace's `layers` check), no two passes import each
//! other, and every module has its place in [`LAYERS`] (a new one must be placed).

use layers::Layers;

/// Lowest first. Modules on one line share a layer and must not import each other.
const LAYERS: Layers = Layers {
    layers: &[
        &["root"], // lib.rs's own items: PACKET, Precision
        &["embree"],
        &["settings"],
        &["error"],
        &["progress"],
        &["counts"],
        &["sample"],
        &["camera"],
        &["textures"],
        &["sky"],
        &["mesh"],
        &["filters"],
        &["mistakes::mesh", "mistakes::passes", "mistakes::changes"],
        &["geometry"],
        &["trace"],
        &["stats"],
        &["mistakes::lighting"],
        &["shading"],
        &["surface"],
        &["passes::opaque", "passes::halo", "passes::glass", "passes::markers", "passes::sky"],
        &["film"],
        &["render"],
        &["primary"],
    ],
    // Folders whose `mod.rs` only declares their modules.
    namespaces: &["mistakes", "passes"],
    families: &["embree"],
};

#[test]
fn the_reference_modules_import_only_lower_layers() {
    layers::assert_one_way(env!("CARGO_MANIFEST_DIR"), &LAYERS);
}
