//! Flat shading without a geometry shader.
//!
//! The original assignment shades Flat in a geometry shader: for each triangle it receives the
//! three view-space vertices, computes the face normal `cross(v1 − v0, v2 − v0)` and the
//! centroid, evaluates the lighting equation once, and emits the three vertices carrying the
//! same four components, so every fragment of the face gets them unchanged.
//!
//! wgpu has no geometry stage, so the same work is split in two, with the same inputs and the
//! same single evaluation per face:
//!
//! 1. **compute** (`compute.wgsl`, `cs_faces`), before the render pass, once per lit Flat object
//!    per frame: one invocation per triangle reads its three vertices from the object's vertex
//!    and index buffers (bound as storage), moves them to view space with the object's
//!    `view_from_object` (the same f32 matrix the draw uses), calls `flat_face_inputs`
//!    (centroid and `safe_normalize` of the face normal; zero for a degenerate face) and
//!    `light_components`, and stores the four components at the face's index in a storage
//!    buffer (96 bytes per face, with the face normal and the spot factors at the centroid
//!    that the debug views show). Blinn and the spot model are pipeline constants of this
//!    pipeline, as they are of the Phong and Gouraud draw pipelines.
//! 2. **draw** (`draw.wgsl`, `vs_flat` / `fs_flat`), in the render pass: the fragment stage
//!    reads `faces[primitive_index]` (`enable primitive_index;`, `Features::PRIMITIVE_INDEX`)
//!    and combines the components with the maps sampled per fragment. Each object is one
//!    `draw_indexed` of its whole triangle list from index 0, so the primitive index is the
//!    triangle's index in the index buffer — the index the compute pass wrote — and clipping
//!    does not change it.
//!
//! The faces buffers exist only once a frame shades the object Flat (a Phong or Gouraud frame
//! builds none; the viewer's first Flat frame builds them), and they are split into ranges that
//! each fit one storage binding (`max_storage_buffer_binding_size`, 128 MiB: 1,398,080 faces),
//! within the mesh's parts (`crate::prepared`): one dispatch and one `draw_indexed` per range.
//! The primitive index restarts at 0 in each draw, as the face index does in each range's
//! buffer, so a range's draw reads its own faces; a mesh in one range draws exactly as before.
//!
//! What differs from the geometry shader: the compute pass shades every triangle, visible or
//! not (the geometry shader ran for every triangle too, before culling), and its results live
//! in a buffer for the frame instead of in the vertices it emitted.

use crate::shaders::{self, Maps};

/// Invocations per workgroup of `cs_faces`.
pub const WORKGROUP_SIZE: u32 = 64;
/// Bytes per face in the faces buffer (`FlatFace`: the four components, the face normal and
/// the spot factors for the debug views; six vec3, each padded to 16).
pub const FACE_BYTES: u64 = 96;

/// The compute stage.
pub const COMPUTE_WGSL: &str = include_str!("compute.wgsl");
/// The draw stage.
pub const DRAW_WGSL: &str = include_str!("draw.wgsl");

/// The module of the compute pipeline.
pub fn compute_source() -> String {
    shaders::compose(&[shaders::COMMON, shaders::LIGHTING, shaders::LIT, COMPUTE_WGSL])
}

/// The module of Flat draw pipelines.
pub fn draw_source(maps: Maps, masks: bool) -> String {
    shaders::compose(&[shaders::COMMON, shaders::LIGHTING, shaders::MARKERS, shaders::VIEW, &shaders::maps_snippet(maps), shaders::mask_snippet(masks), DRAW_WGSL])
}
