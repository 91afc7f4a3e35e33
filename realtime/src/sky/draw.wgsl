// The sky: a unit cube (36 vertices, no vertex buffer) drawn with `clip_from_cube` (the
// projection times the view without its translation: centred on the eye), `position = .xyww`
// (depth 1, the far plane), the cube position itself the direction looked up, `texel.rgb` with
// alpha 1 — the original's skybox shader. Each face's two triangles are counter-clockwise as
// seen from inside the cube, so back-face culling keeps the faces the eye looks at from inside
// (and, from outside a cube that kept the view's translation, only its far side).

struct Sky {
    clip_from_cube: mat4x4<f32>,
}

@group(0) @binding(0) var<uniform> sky: Sky;
@group(0) @binding(1) var sky_sampler: sampler;
@group(0) @binding(2) var sky_cube: texture_cube<f32>;

// Mistakes of the catalogue (`sky-faces-swapped`, `sky-flipped`), as what they do to the
// lookup: +Z and −Z images exchanged is the direction turned half a turn about +Y where z is
// the major axis (same (s, t), the other face); every image flipped is t mirrored within the
// face (y negated, or z on the ±Y faces). Both false: the contract.
override FACES_SWAPPED: bool = false;
override FLIPPED: bool = false;

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) dir: vec3<f32>,
}

// Per face (OpenGL's order): the outward axis n and two tangents r, u with r × u = −n, so that
// n + a·r + b·u for (a, b) going (−1, −1), (1, −1), (1, 1) is counter-clockwise seen from inside.
const N = array<vec3<f32>, 6>(vec3(1.0, 0.0, 0.0), vec3(-1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), vec3(0.0, -1.0, 0.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, -1.0));
const R = array<vec3<f32>, 6>(vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, -1.0), vec3(1.0, 0.0, 0.0), vec3(1.0, 0.0, 0.0), vec3(-1.0, 0.0, 0.0), vec3(1.0, 0.0, 0.0));
const U = array<vec3<f32>, 6>(vec3(0.0, 1.0, 0.0), vec3(0.0, 1.0, 0.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, -1.0), vec3(0.0, 1.0, 0.0), vec3(0.0, 1.0, 0.0));
const CORNERS = array<vec2<f32>, 6>(vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));

@vertex
fn vs_sky(@builtin(vertex_index) vi: u32) -> VsOut {
    let face = vi / 6u;
    let c = CORNERS[vi % 6u];
    let p = N[face] + c.x * R[face] + c.y * U[face];
    let clip = sky.clip_from_cube * vec4(p, 1.0);
    var out: VsOut;
    out.position = clip.xyww;
    out.dir = p;
    return out;
}

// The direction the contract's cube map is sampled in for a build with the mistakes above.
fn looked_up(d: vec3<f32>) -> vec3<f32> {
    var r = d;
    let a = abs(d);
    // Ties (exactly on a cube edge) go to x, then y, as the reference breaks them.
    let x_major = a.x >= a.y && a.x >= a.z;
    let y_major = !x_major && a.y >= a.z;
    let z_major = !x_major && !y_major;
    if FLIPPED {
        if y_major {
            r.z = -r.z;
        } else {
            r.y = -r.y;
        }
    }
    if FACES_SWAPPED && z_major {
        r = vec3(-r.x, r.y, -r.z);
    }
    return r;
}

struct FsOut {
    @location(0) color: vec4<f32>,
    // Exactly the far plane. `.xyww` puts every vertex at z/w = 1, but a rasterizer interpolates
    // that constant with rounding (llvmpipe gives 1 − 2⁻²⁴ on some triangles), which would let
    // `sky-depth-less` pass there and could clip the contract's sky: written as 1, depth less
    // never passes against the clear value and less-or-equal always does, as the reference has it.
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_sky(in: VsOut) -> FsOut {
    return FsOut(vec4(textureSample(sky_cube, sky_sampler, looked_up(in.dir)).rgb, 1.0), 1.0);
}
