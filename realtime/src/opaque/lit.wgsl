// Lit objects, Phong and Gouraud shading (Flat lives in ../flat/).
//
// Composed after shaders/common.wgsl, shaders/lighting.wgsl, shaders/lit.wgsl, a maps snippet
// (sample_maps) and a mask snippet (FragOut, frag_out).

// ---- Phong: the equation per fragment ------------------------------------------------------

struct PhongVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // View-space position P.
    @location(1) position_view: vec3<f32>,
    // normal_matrix · n, interpolated as it is and normalized only after rasterization (E19).
    @location(2) normal_view: vec3<f32>,
}

@vertex
fn vs_phong(v: VertexInput) -> PhongVaryings {
    return phong_vertex(v);
}

fn phong_vertex(v: VertexInput) -> PhongVaryings {
    var out: PhongVaryings;
    out.clip = object.clip_from_object * vec4<f32>(v.position, 1.0);
    out.uv = v.uv;
    out.position_view = (object.view_from_object * vec4<f32>(v.position, 1.0)).xyz;
    out.normal_view = object_normal_view(v.normal);
    return out;
}

@fragment
fn fs_phong(in: PhongVaryings) -> FragOut {
    return phong_fragment(in);
}

fn phong_fragment(in: PhongVaryings) -> FragOut {
    let m = sample_maps(in.uv);
    let c = object_components(block_components(in.position_view, in.normal_view));
    var rgb = combine_components(c, m.diffuse.rgb, m.specular);
    if view_is_surface() {
        var spots = vec3<f32>(0.0);
        if VIEW >= VIEW_SPOT1 {
            spots = view_spots(in.position_view);
        }
        rgb = view_lit(c, m.diffuse.rgb, m.specular, spots, safe_normalize(in.normal_view), in.clip.z, object.object_id);
    }
    return frag_out(vec4<f32>(rgb, 1.0), vec4<u32>(object.object_id + 1u, 0u, 0u, 255u));
}

// ---- Phong with vectors normalized per vertex (l- and o-normalized-per-vertex, E19) --------
// Bound only where one of those mistakes is injected: the contract's Phong carries no such
// varyings.

struct PhongVertexVectors {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) position_view: vec3<f32>,
    @location(2) normal_view: vec3<f32>,
    @location(3) l0: vec3<f32>,
    @location(4) l1: vec3<f32>,
    @location(5) l2: vec3<f32>,
    @location(6) o: vec3<f32>,
}

@vertex
fn vs_phong_vertex_vectors(v: VertexInput) -> PhongVertexVectors {
    let base = phong_vertex(v);
    let p = base.position_view;
    let lights = view_lights();
    return PhongVertexVectors(
        base.clip, base.uv, p, base.normal_view,
        safe_normalize(lights[0].position - p), safe_normalize(lights[1].position - p), safe_normalize(lights[2].position - p),
        safe_normalize(-p),
    );
}

@fragment
fn fs_phong_vertex_vectors(in: PhongVertexVectors) -> FragOut {
    vertex_l = array<vec3<f32>, 3>(in.l0, in.l1, in.l2);
    vertex_o = in.o;
    vertex_vectors = true;
    return phong_fragment(PhongVaryings(in.clip, in.uv, in.position_view, in.normal_view));
}

// ---- Gouraud: the four components per vertex, interpolated ---------------------------------

struct GouraudVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) emission: vec3<f32>,
    @location(2) ambient: vec3<f32>,
    @location(3) diffuse: vec3<f32>,
    @location(4) specular: vec3<f32>,
}

// What both Gouraud vertex stages compute: the varyings, and P and N_v for the views'.
struct GouraudVertex {
    varyings: GouraudVaryings,
    position_view: vec3<f32>,
    normal_view: vec3<f32>,
}

fn gouraud_vertex(v: VertexInput) -> GouraudVertex {
    let p = (object.view_from_object * vec4<f32>(v.position, 1.0)).xyz;
    // block_components normalizes N itself; the views normalize the interpolated N per fragment.
    let n = object_normal_view(v.normal);
    let c = block_components(p, n);
    let clip = object.clip_from_object * vec4<f32>(v.position, 1.0);
    return GouraudVertex(GouraudVaryings(clip, v.uv, c.emission, c.ambient, c.diffuse, c.specular), p, n);
}

@vertex
fn vs_gouraud(v: VertexInput) -> GouraudVaryings {
    return gouraud_vertex(v).varyings;
}

@fragment
fn fs_gouraud(in: GouraudVaryings) -> FragOut {
    let m = sample_maps(in.uv);
    let c = object_components(Components(in.emission, in.ambient, in.diffuse, in.specular));
    var rgb = combine_components(c, m.diffuse.rgb, m.specular);
    if mistake(M_GOURAUD_ONE_COLOUR) {
        rgb = (c.emission + c.ambient + c.diffuse + c.specular) * m.diffuse.rgb;
    }
    return frag_out(vec4<f32>(rgb, 1.0), vec4<u32>(object.object_id + 1u, 0u, 0u, 255u));
}

// ---- Gouraud for the debug views: also N_v and the spot factors per vertex -----------------

struct GouraudViewVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) emission: vec3<f32>,
    @location(2) ambient: vec3<f32>,
    @location(3) diffuse: vec3<f32>,
    @location(4) specular: vec3<f32>,
    @location(5) normal_view: vec3<f32>,
    @location(6) spots: vec3<f32>,
}

@vertex
fn vs_gouraud_view(v: VertexInput) -> GouraudViewVaryings {
    let g = gouraud_vertex(v);
    let o = g.varyings;
    var spots = vec3<f32>(0.0);
    if VIEW >= VIEW_SPOT1 {
        spots = view_spots(g.position_view);
    }
    return GouraudViewVaryings(o.clip, o.uv, o.emission, o.ambient, o.diffuse, o.specular, g.normal_view, spots);
}

@fragment
fn fs_gouraud_view(in: GouraudViewVaryings) -> FragOut {
    let m = sample_maps(in.uv);
    let c = Components(in.emission, in.ambient, in.diffuse, in.specular);
    let rgb = view_lit(c, m.diffuse.rgb, m.specular, in.spots, safe_normalize(in.normal_view), in.clip.z, object.object_id);
    return frag_out(vec4<f32>(rgb, 1.0), vec4<u32>(object.object_id + 1u, 0u, 0u, 255u));
}
