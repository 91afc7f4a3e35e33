enable primitive_index;

// Flat shading, stage 2: each fragment reads its face's components by primitive index and
// recombines them with the maps (sampled per fragment, as for Phong and Gouraud).
//
// Composed after shaders/common.wgsl, shaders/lighting.wgsl, a maps snippet and a mask
// snippet; the `enable` directive is moved to the top of the composed module.

@group(3) @binding(0) var<storage, read> faces: array<FlatFace>;

struct FlatVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_flat(v: VertexInput) -> FlatVaryings {
    var out: FlatVaryings;
    out.clip = object.clip_from_object * vec4<f32>(v.position, 1.0);
    out.uv = v.uv;
    return out;
}

@fragment
fn fs_flat(in: FlatVaryings, @builtin(primitive_index) face: u32) -> FragOut {
    let m = sample_maps(in.uv);
    let f = faces[face];
    var rgb = combine_components(object_components(f.components), m.diffuse.rgb, m.specular);
    if view_is_surface() {
        rgb = view_lit(f.components, m.diffuse.rgb, m.specular, f.spots, f.normal, in.clip.z, object.object_id);
    }
    return frag_out(vec4<f32>(rgb, 1.0), vec4<u32>(object.object_id + 1u, 0u, 0u, 255u));
}
