// Unlit objects: texture × colour (opaque objects, halo objects, glass and light markers).
//
// Composed after shaders/common.wgsl, an unlit texture snippet (sample_color_texture,
// UNLIT_TEXTURED) and a mask snippet. GLASS is a pipeline constant: glass writes the texture's
// alpha (for the blend), opaque objects write 1.

override GLASS: bool = false;

struct UnlitVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // For the debug views only (zero in colour pipelines).
    @location(1) normal_view: vec3<f32>,
}

@vertex
fn vs_unlit(v: VertexInput) -> UnlitVaryings {
    var out: UnlitVaryings;
    out.clip = object.clip_from_object * vec4<f32>(v.position, 1.0);
    out.uv = v.uv;
    out.normal_view = vec3<f32>(0.0);
    if view_is_surface() {
        out.normal_view = safe_normalize(object.normal_matrix * v.normal);
    }
    return out;
}

@fragment
fn fs_unlit(in: UnlitVaryings) -> FragOut {
    let c = sample_color_texture(in.uv) * object.color;
    if UNLIT_TEXTURED && c.a < 0.3 {
        discard;
    }
    let id = object.object_id + 1u;
    if view_is_surface() {
        // Unlit surfaces have no lighting terms: view_geometry gives them black there.
        return frag_out(vec4<f32>(view_geometry(safe_normalize(in.normal_view), in.clip.z, object.object_id), 1.0), vec4<u32>(id, 0u, id, 255u));
    }
    // R for opaque passes, B for glass: each pipeline's write mask keeps only its channel.
    return frag_out(vec4<f32>(c.rgb, select(1.0, c.a, GLASS)), vec4<u32>(id, 0u, id, 255u));
}
