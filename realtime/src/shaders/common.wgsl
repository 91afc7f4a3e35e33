// What every pass reads: the per-frame and per-object uniforms and the vertex layout.
//
// Matrices are computed in f64 on the CPU (scene::Scene::view_from_object) and rounded to f32
// once per object per frame; the same clip_from_object serves an object and its halo.

struct Frame {
    clip_from_view: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
    // (near, far, far grey, 0) of the depth view (scene::view::depth_range, DEPTH_FAR_GRAY).
    view_depth_range: vec4<f32>,
}

struct Object {
    // clip_from_view · view_from_object
    clip_from_object: mat4x4<f32>,
    view_from_object: mat4x4<f32>,
    // Cofactor of view_from_object's 3×3 times sign(det) (scene::camera::normal_matrix).
    normal_matrix: mat3x3<f32>,
    // Unlit colour (texture × colour), or a light marker's light's diffuse colour.
    color: vec4<f32>,
    // Halo colour (rgb; a unused).
    halo_color: vec4<f32>,
    // Inflation along the normalized object normal, object space.
    halo_thickness: f32,
    // Index of the object in the scene (mask R / B = object_id + 1).
    object_id: u32,
    // Stencil bit of its halo (mask G = halo_bit + 1).
    halo_bit: u32,
    // 1 for a light marker (the markers-lit variant lights it, its colour as the emission).
    marker: u32,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexInput {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}
