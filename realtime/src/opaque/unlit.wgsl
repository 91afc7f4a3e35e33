// Unlit objects: texture × colour (opaque objects, halo objects, glass and light markers).
//
// Composed after shaders/common.wgsl, an unlit texture snippet (sample_color_texture,
// UNLIT_TEXTURED) and a mask snippet. GLASS is a pipeline constant: glass writes the texture's
// alpha (for the blend), opaque objects write 1.

override GLASS: bool = false;

struct UnlitVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

// The texture × colour of a fragment at `uv`, discarded below the alpha threshold.
fn unlit_color(uv: vec2<f32>) -> vec4<f32> {
    let c = sample_color_texture(uv) * object.color;
    if UNLIT_TEXTURED && alpha_discarded(c.a) {
        discard;
    }
    return c;
}

@vertex
fn vs_unlit(v: VertexInput) -> UnlitVaryings {
    var out: UnlitVaryings;
    out.clip = object.clip_from_object * vec4<f32>(v.position, 1.0);
    out.uv = v.uv;
    return out;
}

@fragment
fn fs_unlit(in: UnlitVaryings) -> FragOut {
    let c = unlit_color(in.uv);
    let id = object.object_id + 1u;
    // R for opaque passes, B for glass: each pipeline's write mask keeps only its channel.
    // The blend takes alpha clamped to 1, in an HDR target too (only a glass alpha factor above
    // 1, a parameter's, reaches past it).
    return frag_out(vec4<f32>(c.rgb, select(1.0, min(c.a, 1.0), GLASS)), vec4<u32>(id, 0u, id, 255u));
}

// ---- debug views (scene::view): the same draw, with the view-space normal ------------------

struct UnlitViewVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) normal_view: vec3<f32>,
}

@vertex
fn vs_unlit_view(v: VertexInput) -> UnlitViewVaryings {
    var out: UnlitViewVaryings;
    out.clip = object.clip_from_object * vec4<f32>(v.position, 1.0);
    out.uv = v.uv;
    out.normal_view = object.normal_matrix * v.normal;
    return out;
}

@fragment
fn fs_unlit_view(in: UnlitViewVaryings) -> FragOut {
    // The alpha test as in the colour draw; unlit surfaces have no lighting terms
    // (view_geometry gives them black there).
    let c = unlit_color(in.uv);
    let id = object.object_id + 1u;
    return frag_out(vec4<f32>(view_geometry(safe_normalize(in.normal_view), in.clip.z, object.object_id), 1.0), vec4<u32>(id, 0u, id, 255u));
}
