// Flat shading, stage 1: the four components once per face, at the face's centroid, with the
// face normal of the view-space positions. One invocation per triangle.
//
// Composed after shaders/common.wgsl, shaders/lighting.wgsl and shaders/lit.wgsl.

// Interleaved vertices: position (3), normal (3), uv (2).
@group(3) @binding(0) var<storage, read> vertices: array<f32>;
@group(3) @binding(1) var<storage, read> indices: array<u32>;
@group(3) @binding(2) var<storage, read_write> faces: array<FlatFace>;

const FLOATS_PER_VERTEX: u32 = 8u;

fn view_position(i: u32) -> vec3<f32> {
    let b = i * FLOATS_PER_VERTEX;
    let p = vec3<f32>(vertices[b], vertices[b + 1u], vertices[b + 2u]);
    return (object.view_from_object * vec4<f32>(p, 1.0)).xyz;
}

// normal_matrix · n of vertex `i` (not normalized), for the mistakes that light a face with its
// vertices' normals.
fn vertex_normal_view(i: u32) -> vec3<f32> {
    let b = i * FLOATS_PER_VERTEX;
    return object.normal_matrix * vec3<f32>(vertices[b + 3u], vertices[b + 4u], vertices[b + 5u]);
}

@compute @workgroup_size(64)
fn cs_faces(@builtin(global_invocation_id) id: vec3<u32>) {
    let f = id.x;
    if f >= arrayLength(&faces) {
        return;
    }
    let v0 = view_position(indices[3u * f]);
    let v1 = view_position(indices[3u * f + 1u]);
    let v2 = view_position(indices[3u * f + 2u]);
    var face = flat_face_inputs(v0, v1, v2);
    if mistake(M_FLAT_VERTEX0_NOT_CENTROID) {
        face.centroid = v0;
    } else if mistake(M_FLAT_LAST_VERTEX_POSITION) {
        face.centroid = v2;
    }
    if mistake(M_FLAT_FIRST_VERTEX_NORMAL) {
        face.normal = safe_normalize(vertex_normal_view(indices[3u * f]));
    } else if mistake(M_FLAT_LAST_VERTEX_NORMAL) {
        face.normal = safe_normalize(vertex_normal_view(indices[3u * f + 2u]));
    } else if mistake(M_FLAT_AVERAGED_NORMAL) {
        let sum = vertex_normal_view(indices[3u * f]) + vertex_normal_view(indices[3u * f + 1u]) + vertex_normal_view(indices[3u * f + 2u]);
        face.normal = safe_normalize(sum * (1.0 / 3.0));
    } else if mistake(M_FLAT_NORMAL_REVERSED) {
        face.normal = safe_normalize(cross(v2 - v0, v1 - v0));
    }
    faces[f] = FlatFace(block_components(face.centroid, face.normal), face.normal, view_spots(face.centroid));
}
