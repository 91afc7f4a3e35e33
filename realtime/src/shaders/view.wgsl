// Debug views (scene::view): what a draw writes instead of its colour. VIEW is a pipeline
// constant, so a colour pipeline (VIEW = VIEW_COLOR) runs none of this; the unlit and Gouraud
// draws of a view use entry points of their own (`*_view`) that also pass the normal (and for
// Gouraud the spot factors) the views need.
//
// Composed after shaders/common.wgsl and shaders/lighting.wgsl. Each function is the twin of
// the function of the same idea in scene::view.

override VIEW: u32 = 0u;

const VIEW_COLOR: u32 = 0u;
const VIEW_STENCIL: u32 = 1u;
const VIEW_DEPTH: u32 = 2u;
const VIEW_NORMALS: u32 = 3u;
const VIEW_IDS: u32 = 4u;
const VIEW_EMISSION: u32 = 5u;
const VIEW_AMBIENT: u32 = 6u;
const VIEW_DIFFUSE: u32 = 7u;
const VIEW_SPECULAR: u32 = 8u;
const VIEW_SPOT1: u32 = 9u;

// Whether this pipeline writes a property of its surface instead of the colour.
fn view_is_surface() -> bool {
    return VIEW >= VIEW_DEPTH;
}

// scene::view::id_color: black for 0, else three hashed bytes in 48..=255.
fn view_id_color(id: u32) -> vec3<f32> {
    if id == 0u {
        return vec3<f32>(0.0);
    }
    var h = id * 0x9E3779B1u;
    h = h ^ (h >> 15u);
    h = h * 0x85EBCA77u;
    h = h ^ (h >> 13u);
    let b = vec3<u32>(h & 0xffu, (h >> 8u) & 0xffu, (h >> 16u) & 0xffu);
    return vec3<f32>(vec3<u32>(48u) + b * 207u / 255u) / 255.0;
}

// View depth (−z_view) of a fragment from its depth value: clip z = A·z + B, clip w = −z.
fn view_linear_depth(frag_z: f32) -> f32 {
    let a = frame.clip_from_view[2][2];
    let b = frame.clip_from_view[3][2];
    return b / (frag_z + a);
}

// scene::view::depth_gray over the frame's view_depth_range (near, far, far grey).
fn view_depth_gray(d: f32) -> f32 {
    let r = frame.view_depth_range;
    return 1.0 - (1.0 - r.z) * clamp((d - r.x) / (r.y - r.x), 0.0, 1.0);
}

// The geometric views (depth, normals, ids) of a surface with unit normal `n`, depth value
// `frag_z`, object index `object_index`; black for the lighting views.
fn view_geometry(n: vec3<f32>, frag_z: f32, object_index: u32) -> vec3<f32> {
    if VIEW == VIEW_DEPTH {
        return vec3<f32>(view_depth_gray(view_linear_depth(frag_z)));
    }
    if VIEW == VIEW_NORMALS {
        return n * 0.5 + 0.5;
    }
    if VIEW == VIEW_IDS {
        return view_id_color(object_index + 1u);
    }
    return vec3<f32>(0.0);
}

// The view of a lit surface: a lighting term as it enters combine_components, a light's spot
// factor (`spots`, where the shading model evaluates it), or the geometric views.
fn view_lit(c: Components, diffuse_map: vec3<f32>, specular_map: f32, spots: vec3<f32>, n: vec3<f32>, frag_z: f32, object_index: u32) -> vec3<f32> {
    if VIEW == VIEW_EMISSION {
        return c.emission;
    }
    if VIEW == VIEW_AMBIENT {
        return c.ambient * diffuse_map;
    }
    if VIEW == VIEW_DIFFUSE {
        return c.diffuse * diffuse_map;
    }
    if VIEW == VIEW_SPECULAR {
        return c.specular * specular_map;
    }
    if VIEW == VIEW_SPOT1 {
        return vec3<f32>(spots.x);
    }
    if VIEW == VIEW_SPOT1 + 1u {
        return vec3<f32>(spots.y);
    }
    if VIEW == VIEW_SPOT1 + 2u {
        return vec3<f32>(spots.z);
    }
    return view_geometry(n, frag_z, object_index);
}
