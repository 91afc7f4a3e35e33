// Halos: the object's mesh inflated along its normalized object normal (object space, before
// the transform), drawn in one flat colour where the object's stencil bit is clear.
//
// Composed after shaders/common.wgsl, shaders/lighting.wgsl (safe_normalize) and a mask snippet.

@vertex
fn vs_halo(v: VertexInput) -> @builtin(position) vec4<f32> {
    var n = safe_normalize(v.normal);
    if mistake(M_HALO_NORMAL_UNNORMALIZED) {
        n = v.normal;
    }
    var thickness = object.halo_thickness;
    if mistake(M_HALO_THICKNESS_0_12) {
        thickness = 1.2 * object.halo_thickness;
    }
    // Scaled about the object's origin instead of moved along the normal (a mistake).
    if mistake(M_HALO_SCALED_NOT_INFLATED) {
        return object.clip_from_object * vec4<f32>(v.position * (1.0 + thickness), 1.0);
    }
    let p = v.position + n * thickness;
    return object.clip_from_object * vec4<f32>(p, 1.0);
}

@fragment
fn fs_halo() -> FragOut {
    return frag_out(vec4<f32>(object.halo_color.rgb, 1.0), vec4<u32>(0u, object.halo_bit + 1u, 0u, 255u));
}
