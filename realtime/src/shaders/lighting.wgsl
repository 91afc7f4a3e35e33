// The lighting block of the frame contract and the lighting equation, in WGSL.
//
// Every function here is the twin of the function of the same name in `scene::shading` (Rust),
// with the same defined values where the textbook formula is undefined; the GPU tests run each
// of them in a compute pass and compare with the Rust one. All vectors are in view space.
//
// Blinn highlights and the spot model are pipeline-overridable constants: a pipeline compiled
// with SPOT_MODEL = SPOT_OFF has no spotlight arithmetic at all (the branch is on a constant),
// and the block's own use_blinn / use_spotlight / use_direct3d words are not read by the shader.

// ---- the block (std140, 336 bytes; `scene::LightingBlockRaw` field for field) --------------

struct Material {
    emission: vec3<f32>,
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
}

struct Light {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    // World space.
    position: vec3<f32>,
    // World space, unit: where the spot points.
    spot_direction: vec3<f32>,
}

struct LightingBlock {
    material: Material,
    lights: array<Light, 3>,
    light_model_ambient: vec3<f32>,
    use_blinn: u32,
    use_spotlight: u32,
    use_direct3d: u32,
    spot_exponent: f32,
    // Degrees.
    spot_opening_angle: f32,
}

// ---- specialisation -----------------------------------------------------------------------

const SPOT_OFF: u32 = 0u;
const SPOT_OPENGL: u32 = 1u;
const SPOT_DIRECT3D: u32 = 2u;

// Blinn (true) or Phong (false) highlights.
override USE_BLINN: bool = false;
// SPOT_OFF, SPOT_OPENGL or SPOT_DIRECT3D.
override SPOT_MODEL: u32 = 0u;

// A mistake of the catalogue (realtime::mutants), injected by name for `compare mutants`; 0,
// the default, is the contract, and no pipeline sets it unless a mistake is injected. Each
// branch on it below is one mistake.
override MUTANT: u32 = 0u;

// The annex's constants (scene::params::Formula): the statement's unless a parameter sets one
// (`--set d3d.exponent-base=…`, `compare explain`'s fits); no pipeline sets them otherwise.
override D3D_EXPONENT_BASE: f32 = 1.01;
override D3D_EXPONENT_SLOPE: f32 = 0.5;
override ALPHA_DISCARD_THRESHOLD: f32 = 0.3;
// Added to a mipmapped texture's level of detail (the texture snippets' textureSampleBias).
override LOD_BIAS: f32 = 0.0;
const M_NORMALIZE_BEFORE_RASTER: u32 = 1u;
const M_NO_NORMAL_MATRIX: u32 = 2u;
const M_SPOT_DIR_NOT_NEGATED: u32 = 3u;
const M_D3D_GATED: u32 = 4u;
const M_OPENGL_NO_EXPONENT: u32 = 5u;
const M_BLINN_HALF_UNNORMALIZED: u32 = 6u;
const M_SPECULAR_WITHOUT_NDOTL: u32 = 7u;
const M_NO_GLOBAL_AMBIENT: u32 = 8u;
const M_AMBIENT_NOT_SPOTTED: u32 = 9u;
// A variant, not a mistake: the course code's dot(D, N) >= 0 gate on the spot.
const M_SPOT_FACING_GATE: u32 = 23u;
// A variant, not a mistake: the light markers drawn through the lit shader, emission = their
// light's diffuse colour (the original's skeleton).
const M_MARKERS_LIT: u32 = 24u;
const M_SHININESS_90PCT: u32 = 10u;
const M_NO_EMISSION: u32 = 11u;
const M_WORLD_SPACE_LIGHTS: u32 = 12u;
const M_SPECULAR_MAP_IGNORED: u32 = 13u;
const M_DIFFUSE_MAP_ON_SPECULAR: u32 = 14u;
const M_DIFFUSE_MAP_ON_EMISSION: u32 = 15u;
const M_ALPHA_THRESHOLD_0_5: u32 = 16u;
const M_NO_ALPHA_DISCARD: u32 = 17u;
const M_FLAT_FIRST_VERTEX_NORMAL: u32 = 18u;
const M_FLAT_VERTEX0_NOT_CENTROID: u32 = 19u;
const M_GOURAUD_ONE_COLOUR: u32 = 20u;
const M_HALO_THICKNESS_0_12: u32 = 21u;
const M_HALO_NORMAL_UNNORMALIZED: u32 = 22u;

// ---- defined values -----------------------------------------------------------------------

// `dot(v, v)` below this is a zero vector (scene::shading::NORMALIZE_MIN_LENGTH_SQUARED).
const NORMALIZE_MIN_LENGTH_SQUARED: f32 = 1e-30;
const DEGREES_TO_RADIANS: f32 = 0.017453292519943295;

// Whether a texel of alpha `a` is discarded (below ALPHA_DISCARD_THRESHOLD).
fn alpha_discarded(a: f32) -> bool {
    if MUTANT == M_NO_ALPHA_DISCARD {
        return false;
    }
    if MUTANT == M_ALPHA_THRESHOLD_0_5 {
        return a < 0.5;
    }
    return a < ALPHA_DISCARD_THRESHOLD;
}

// WGSL has no isinf / isnan, and a compiler may fold `x != x` away: look at the exponent bits.
fn is_finite_f32(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// `normalize(v)`, the zero vector where `dot(v, v) < 1e-30` or is not finite.
fn safe_normalize(v: vec3<f32>) -> vec3<f32> {
    let d = dot(v, v);
    if !is_finite_f32(d) || d < NORMALIZE_MIN_LENGTH_SQUARED {
        return vec3<f32>(0.0);
    }
    return v * (1.0 / sqrt(d));
}

// `pow(x, e)` made total: e == 0 → 1 (also for x == 0); x == 0 → 0; x < 0 → −pow(−x, e).
fn safe_pow(x: f32, e: f32) -> f32 {
    if e == 0.0 {
        return 1.0;
    }
    if x == 0.0 {
        return 0.0;
    }
    if x < 0.0 {
        return -pow(-x, e);
    }
    return pow(x, e);
}

// `smoothstep(e0, e1, x)` made total: where e0 ≥ e1 it is the strict step `x > e1 ? 1 : 0`.
fn spot_smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    if e0 >= e1 {
        return select(0.0, 1.0, x > e1);
    }
    let t = clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// `max(dot(N, L), 0)`.
fn diffuse_factor(n: vec3<f32>, l: vec3<f32>) -> f32 {
    return max(dot(n, l), 0.0);
}

// `max(dot(reflect(−L, N), O), 0)^shininess`, 0 where `dot(N, L) ≤ 0`.
fn phong_specular(n: vec3<f32>, l: vec3<f32>, o: vec3<f32>, shininess: f32) -> f32 {
    if dot(n, l) <= 0.0 && MUTANT != M_SPECULAR_WITHOUT_NDOTL {
        return 0.0;
    }
    return safe_pow(max(dot(reflect(-l, n), o), 0.0), shininess);
}

// `max(dot(normalize(L + O), N), 0)^shininess`, 0 where `dot(N, L) ≤ 0`.
fn blinn_specular(n: vec3<f32>, l: vec3<f32>, o: vec3<f32>, shininess: f32) -> f32 {
    if dot(n, l) <= 0.0 && MUTANT != M_SPECULAR_WITHOUT_NDOTL {
        return 0.0;
    }
    if MUTANT == M_BLINN_HALF_UNNORMALIZED {
        return safe_pow(max(dot(l + o, n), 0.0), shininess);
    }
    return safe_pow(max(dot(safe_normalize(l + o), n), 0.0), shininess);
}

// `cos(opening)` of an opening in degrees.
fn spot_cos_cutoff(opening_degrees: f32) -> f32 {
    return cos(opening_degrees * DEGREES_TO_RADIANS);
}

// 0 outside the cone (cosγ ≤ cosδ); inside `safe_pow(max(cosγ, 0), c)`.
fn spot_factor_opengl(cos_gamma: f32, cos_delta: f32, exponent: f32) -> f32 {
    if cos_gamma <= cos_delta {
        return 0.0;
    }
    if MUTANT == M_OPENGL_NO_EXPONENT {
        return 1.0;
    }
    return safe_pow(max(cos_gamma, 0.0), exponent);
}

// Annex B.2: `spot_smoothstep(cosδ^(1.01 + c/2), cosδ, cosγ)` for every cosγ (not gated by the
// inner cone): 1 inside δ, 0 past the outer cone, smooth between; where the edges meet or
// reverse (openings of 0°, 90° and more) the step of spot_smoothstep, OpenGL's hard cone cosγ > cosδ.
fn spot_factor_direct3d(cos_gamma: f32, cos_delta: f32, exponent: f32) -> f32 {
    if MUTANT == M_D3D_GATED && cos_gamma <= cos_delta {
        return 0.0;
    }
    return spot_smoothstep(spot_direct3d_outer(cos_delta, exponent), cos_delta, cos_gamma);
}

// cos θouter = cosδ^(1.01 + c/2), the Direct3D spot's outer cone.
fn spot_direct3d_outer(cos_delta: f32, exponent: f32) -> f32 {
    return safe_pow(cos_delta, D3D_EXPONENT_BASE + exponent * D3D_EXPONENT_SLOPE);
}

// ---- the equation -------------------------------------------------------------------------

// One light in view space (scene::shading::ShadingLight).
struct ShadingLight {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    // (view_from_world · (position, 1)).xyz
    position: vec3<f32>,
    // D = safe_normalize(mat3(view_from_world) · −spot_direction)
    spot_axis: vec3<f32>,
}

// The values of scene::shading::ShadingSettings; `blinn` and `spot` are USE_BLINN / SPOT_MODEL.
struct ShadingSettings {
    global_ambient: vec3<f32>,
    spot_exponent: f32,
    // cosδ, from spot_cos_cutoff.
    cos_cutoff: f32,
}

// The four components before the maps (scene::shading::Components).
struct Components {
    emission: vec3<f32>,
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

// The spot factor of one light, L pointing from the point to the light.
fn spot_factor(l: vec3<f32>, light: ShadingLight, s: ShadingSettings) -> f32 {
    if SPOT_MODEL == SPOT_OPENGL {
        return spot_factor_opengl(dot(l, light.spot_axis), s.cos_cutoff, s.spot_exponent);
    }
    if SPOT_MODEL == SPOT_DIRECT3D {
        return spot_factor_direct3d(dot(l, light.spot_axis), s.cos_cutoff, s.spot_exponent);
    }
    return 1.0;
}

// Light `light`'s terms added to `c` (one step of the sum over lights in light_components).
fn accumulate_light(c: Components, p: vec3<f32>, n: vec3<f32>, o: vec3<f32>, mat: Material, light: ShadingLight, s: ShadingSettings) -> Components {
    let l = safe_normalize(light.position - p);
    var spot = spot_factor(l, light, s);
    if MUTANT == M_SPOT_FACING_GATE && SPOT_MODEL != SPOT_OFF && dot(light.spot_axis, n) < 0.0 {
        spot = 0.0;
    }
    var shininess = mat.shininess;
    if MUTANT == M_SHININESS_90PCT {
        shininess = 0.9 * mat.shininess;
    }
    var spec: f32;
    if USE_BLINN {
        spec = blinn_specular(n, l, o, shininess);
    } else {
        spec = phong_specular(n, l, o, shininess);
    }
    var ambient_spot = spot;
    if MUTANT == M_AMBIENT_NOT_SPOTTED {
        ambient_spot = 1.0;
    }
    return Components(
        c.emission,
        c.ambient + (mat.ambient * light.ambient) * ambient_spot,
        c.diffuse + (mat.diffuse * light.diffuse) * (spot * diffuse_factor(n, l)),
        c.specular + (mat.specular * light.specular) * (spot * spec),
    );
}

// The four components at view-space point `p` with normal `n` (normalized here). The sum over
// the three lights is written out (no loop, constant indices): a software rasterizer then keeps
// everything in registers instead of indexing arrays per lane.
fn light_components(
    p: vec3<f32>,
    n_in: vec3<f32>,
    mat: Material,
    lights: array<ShadingLight, 3>,
    s: ShadingSettings,
) -> Components {
    var n = safe_normalize(n_in);
    if MUTANT == M_NORMALIZE_BEFORE_RASTER {
        n = n_in;
    }
    let o = safe_normalize(-p);
    var c = Components(mat.emission, mat.ambient * s.global_ambient, vec3<f32>(0.0), vec3<f32>(0.0));
    if MUTANT == M_NO_EMISSION {
        c.emission = vec3<f32>(0.0);
    }
    if MUTANT == M_NO_GLOBAL_AMBIENT {
        c.ambient = vec3<f32>(0.0);
    }
    c = accumulate_light(c, p, n, o, mat, lights[0], s);
    c = accumulate_light(c, p, n, o, mat, lights[1], s);
    c = accumulate_light(c, p, n, o, mat, lights[2], s);
    return c;
}

// What the Flat compute pass stores per face (96 bytes): the four components, and for the
// debug views the face normal and each light's spot factor at the centroid.
struct FlatFace {
    components: Components,
    normal: vec3<f32>,
    spots: vec3<f32>,
}

// Where Flat shading evaluates a face: its centroid, and the normal
// safe_normalize(cross(v1 − v0, v2 − v0)) (zero for a degenerate face).
struct FaceInputs {
    centroid: vec3<f32>,
    normal: vec3<f32>,
}

fn flat_face_inputs(v0: vec3<f32>, v1: vec3<f32>, v2: vec3<f32>) -> FaceInputs {
    let third = 1.0 / 3.0;
    let centroid = (v0 + v1 + v2) * third;
    return FaceInputs(centroid, safe_normalize(cross(v1 - v0, v2 - v0)));
}

// `emission + (ambient + diffuse) · diffuse_map.rgb + specular · specular_map`.
fn combine_components(c: Components, diffuse_map: vec3<f32>, specular_map: f32) -> vec3<f32> {
    if MUTANT == M_SPECULAR_MAP_IGNORED {
        return c.emission + (c.ambient + c.diffuse) * diffuse_map + c.specular;
    }
    if MUTANT == M_DIFFUSE_MAP_ON_SPECULAR {
        return c.emission + (c.ambient + c.diffuse) * diffuse_map + c.specular * specular_map * diffuse_map;
    }
    if MUTANT == M_DIFFUSE_MAP_ON_EMISSION {
        return (c.emission + c.ambient + c.diffuse) * diffuse_map + c.specular * specular_map;
    }
    return c.emission + (c.ambient + c.diffuse) * diffuse_map + c.specular * specular_map;
}
