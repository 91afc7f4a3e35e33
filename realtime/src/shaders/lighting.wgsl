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

// The mistakes of the catalogue (realtime::mutants) injected by name (`--inject`, `compare
// mutants`, foreign frames): bit M_* of the 128-bit set MUTANT_0..MUTANT_3. 0, the default, is
// the contract, and no pipeline sets them unless a mistake is injected. Each branch on
// mistake(M_*) below is one mistake; several may be injected at once.
override MUTANT_0: u32 = 0u;
override MUTANT_1: u32 = 0u;
override MUTANT_2: u32 = 0u;
override MUTANT_3: u32 = 0u;

// Whether mistake `m` (an M_* constant) is injected.
fn mistake(m: u32) -> bool {
    var w = MUTANT_0;
    if m >= 96u {
        w = MUTANT_3;
    } else if m >= 64u {
        w = MUTANT_2;
    } else if m >= 32u {
        w = MUTANT_1;
    }
    return (w & (1u << (m & 31u))) != 0u;
}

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
// Derived from the statement's structure (scene::mutants, docs/mutants.md "Families").
const M_N_NEGATED: u32 = 25u;
const M_N_OBJECT_SPACE: u32 = 26u;
const M_L_NEGATED: u32 = 27u;
const M_L_NOT_NORMALIZED: u32 = 28u;
const M_O_NEGATED: u32 = 29u;
const M_O_NOT_NORMALIZED: u32 = 30u;
const M_O_ALONG_Z: u32 = 31u;
const M_SPOT_AXIS_WORLD_SPACE: u32 = 32u;
const M_LIGHT_POSITION_WORLD_SPACE: u32 = 33u;
const M_BLINN_HALF_L_MINUS_O: u32 = 34u;
const M_REFLECT_L_NOT_NEGATED: u32 = 35u;
const M_HALO_SCALED_NOT_INFLATED: u32 = 37u;
const M_NO_LIGHT_AMBIENT: u32 = 38u;
const M_NO_DIFFUSE: u32 = 39u;
const M_NO_SPECULAR: u32 = 40u;
const M_EMISSION_PER_LIGHT: u32 = 41u;
const M_GLOBAL_AMBIENT_PER_LIGHT: u32 = 42u;
const M_DIFFUSE_TWICE: u32 = 43u;
const M_SPECULAR_TWICE: u32 = 44u;
const M_SPECULAR_TIMES_NDOTL: u32 = 45u;
const M_AMBIENT_TIMES_NDOTL: u32 = 46u;
const M_ATTENUATION_INVERSE_SQUARE: u32 = 47u;
const M_ATTENUATION_LINEAR: u32 = 48u;
const M_SPOT_APPLIED_TWICE: u32 = 49u;
const M_SPECULAR_MATERIAL_DIFFUSE: u32 = 50u;
const M_LIGHT_SPECULAR_IS_DIFFUSE: u32 = 51u;
const M_LIGHT_AMBIENT_IS_DIFFUSE: u32 = 52u;
const M_DIFFUSE_MAP_NOT_ON_AMBIENT: u32 = 53u;
const M_DIFFUSE_MAP_ON_ALL_TERMS: u32 = 54u;
const M_SPECULAR_MAP_ON_DIFFUSE: u32 = 55u;
const M_SPECULAR_MAP_INVERTED: u32 = 56u;
const M_DIFFUSE_MAP_BGR: u32 = 57u;
const M_D3D_LINEAR_RAMP: u32 = 58u;
const M_D3D_STEP_AT_OUTER_CONE: u32 = 59u;
const M_D3D_SMOOTHSTEP_EDGES_SWAPPED: u32 = 60u;
const M_D3D_EXPONENT_GROUPED: u32 = 61u;
const M_D3D_EXPONENT_NO_HALF: u32 = 62u;
const M_SPOT_CUTOFF_IN_RADIANS: u32 = 63u;
const M_SPOT_OPENING_HALVED: u32 = 64u;
const M_OPENGL_CONE_INVERTED: u32 = 65u;
const M_FLAT_LAST_VERTEX_NORMAL: u32 = 66u;
const M_FLAT_AVERAGED_NORMAL: u32 = 67u;
const M_FLAT_NORMAL_REVERSED: u32 = 68u;
const M_FLAT_LAST_VERTEX_POSITION: u32 = 69u;
const M_SPECULAR_MAP_ON_AMBIENT: u32 = 70u;
const M_DIFFUSE_MAP_IGNORED: u32 = 71u;
const M_LIGHT_AMBIENT_TWICE: u32 = 72u;
const M_SPOT_ON_RUNNING_SUM: u32 = 73u;
const M_O_WORLD_SPACE: u32 = 74u;
const M_P_WORLD_SPACE: u32 = 75u;
const M_L_NORMALIZED_PER_VERTEX: u32 = 76u;
const M_O_NORMALIZED_PER_VERTEX: u32 = 77u;
const M_DIFFUSE_MAP_SRGB: u32 = 78u;

// Each light's L and O normalized per vertex and interpolated: what Phong's fragment stage of
// the per-vertex-vector mistakes (E19) sets before it evaluates the equation.
var<private> vertex_l: array<vec3<f32>, 3>;
var<private> vertex_o: vec3<f32>;
// Whether they are set (other stages, and Gouraud where Phong's pipeline is not bound, compute
// L and O as the contract does).
var<private> vertex_vectors: bool = false;

// ---- defined values -----------------------------------------------------------------------

// `dot(v, v)` below this is a zero vector (scene::shading::NORMALIZE_MIN_LENGTH_SQUARED).
const NORMALIZE_MIN_LENGTH_SQUARED: f32 = 1e-30;
const DEGREES_TO_RADIANS: f32 = 0.017453292519943295;

// Whether a texel of alpha `a` is discarded (below ALPHA_DISCARD_THRESHOLD).
fn alpha_discarded(a: f32) -> bool {
    if mistake(M_NO_ALPHA_DISCARD) {
        return false;
    }
    if mistake(M_ALPHA_THRESHOLD_0_5) {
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

// `max(dot(reflect(−L, N), O), 0)^shininess`, 0 where `dot(N, L) ≤ 0`; the cosine held at 1
// from above (a rounding past 1 raised to a large shininess), as scene::shading does.
fn phong_specular(n: vec3<f32>, l: vec3<f32>, o: vec3<f32>, shininess: f32) -> f32 {
    if dot(n, l) <= 0.0 {
        return 0.0;
    }
    return safe_pow(clamp(dot(reflect(-l, n), o), 0.0, 1.0), shininess);
}

// `max(dot(normalize(L + O), N), 0)^shininess`, 0 where `dot(N, L) ≤ 0`.
fn blinn_specular(n: vec3<f32>, l: vec3<f32>, o: vec3<f32>, shininess: f32) -> f32 {
    if dot(n, l) <= 0.0 {
        return 0.0;
    }
    return safe_pow(clamp(dot(safe_normalize(l + o), n), 0.0, 1.0), shininess);
}

// `cos(opening)` of an opening in degrees.
fn spot_cos_cutoff(opening_degrees: f32) -> f32 {
    return cos(opening_degrees * DEGREES_TO_RADIANS);
}

// 0 outside the cone (cosγ ≤ cosδ); inside `safe_pow(max(cosγ, 0), c)`.
fn spot_factor_opengl(cos_gamma: f32, cos_delta: f32, exponent: f32) -> f32 {
    var inside = cos_gamma > cos_delta;
    if mistake(M_OPENGL_CONE_INVERTED) {
        inside = !inside;
    }
    if !inside {
        return 0.0;
    }
    if mistake(M_OPENGL_NO_EXPONENT) {
        return 1.0;
    }
    return safe_pow(max(cos_gamma, 0.0), exponent);
}

// Annex B.2: `spot_smoothstep(cosδ^(1.01 + c/2), cosδ, cosγ)` for every cosγ (not gated by the
// inner cone): 1 inside δ, 0 past the outer cone, smooth between; where the edges meet or
// reverse (openings of 0°, 90° and more) the step of spot_smoothstep, OpenGL's hard cone cosγ > cosδ.
fn spot_factor_direct3d(cos_gamma: f32, cos_delta: f32, exponent: f32) -> f32 {
    let outer = spot_direct3d_outer(cos_delta, exponent);
    if mistake(M_D3D_GATED) {
        if cos_gamma <= cos_delta {
            return 0.0;
        }
        return spot_smoothstep(outer, cos_delta, cos_gamma);
    }
    // The falloff's usual confusions: a linear ramp, a step at the outer cone, smoothstep's
    // edges swapped (as GLSL evaluates smoothstep(e0 > e1)).
    if mistake(M_D3D_LINEAR_RAMP) {
        if outer >= cos_delta {
            return select(0.0, 1.0, cos_gamma > cos_delta);
        }
        return clamp((cos_gamma - outer) / (cos_delta - outer), 0.0, 1.0);
    }
    if mistake(M_D3D_STEP_AT_OUTER_CONE) {
        return select(0.0, 1.0, cos_gamma > outer);
    }
    if mistake(M_D3D_SMOOTHSTEP_EDGES_SWAPPED) {
        if outer == cos_delta {
            return select(1.0, 0.0, cos_gamma > cos_delta);
        }
        let t = clamp((cos_gamma - cos_delta) / (outer - cos_delta), 0.0, 1.0);
        return t * t * (3.0 - 2.0 * t);
    }
    return spot_smoothstep(outer, cos_delta, cos_gamma);
}

// cos θouter = cosδ^(1.01 + c/2), the Direct3D spot's outer cone (the exponent grouped as
// (1.01 + c)/2, or 1.01 + c, with those mistakes).
fn spot_direct3d_outer(cos_delta: f32, exponent: f32) -> f32 {
    var e = D3D_EXPONENT_BASE + exponent * D3D_EXPONENT_SLOPE;
    if mistake(M_D3D_EXPONENT_GROUPED) {
        e = (D3D_EXPONENT_BASE + exponent) * D3D_EXPONENT_SLOPE;
    } else if mistake(M_D3D_EXPONENT_NO_HALF) {
        e = D3D_EXPONENT_BASE + exponent;
    }
    return safe_pow(cos_delta, e);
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

// The highlight of one light with the injected mistakes: phong_specular / blinn_specular where
// none is injected.
fn specular_term(n: vec3<f32>, l: vec3<f32>, o: vec3<f32>, shininess: f32) -> f32 {
    if !mistake(M_SPECULAR_WITHOUT_NDOTL) && dot(n, l) <= 0.0 {
        return 0.0;
    }
    var c: f32;
    if USE_BLINN {
        var h = l + o;
        if mistake(M_BLINN_HALF_L_MINUS_O) {
            h = l - o;
        }
        if !mistake(M_BLINN_HALF_UNNORMALIZED) {
            h = safe_normalize(h);
        }
        c = dot(h, n);
    } else {
        var i = -l;
        if mistake(M_REFLECT_L_NOT_NEGATED) {
            i = l;
        }
        c = dot(reflect(i, n), o);
    }
    return safe_pow(max(c, 0.0), shininess);
}

fn twice(on: bool) -> f32 {
    return select(1.0, 2.0, on);
}

// Light `light`'s terms added to `c` (one step of the sum over lights in light_components).
// The order of the mistakes' changes is the reference's (reference::mistakes::lighting).
// `lv` is the light's L as interpolated from the vertices (read only by l-normalized-per-vertex).
fn accumulate_light(c: Components, p: vec3<f32>, n: vec3<f32>, o: vec3<f32>, mat: Material, light: ShadingLight, s: ShadingSettings, lv: vec3<f32>) -> Components {
    let d = light.position - p;
    var l = safe_normalize(d);
    if mistake(M_L_NORMALIZED_PER_VERTEX) && vertex_vectors {
        l = lv;
    } else if mistake(M_L_NOT_NORMALIZED) {
        l = d;
    }
    if mistake(M_L_NEGATED) {
        l = -l;
    }
    var spot = spot_factor(l, light, s);
    if mistake(M_SPOT_FACING_GATE) && SPOT_MODEL != SPOT_OFF && dot(light.spot_axis, n) < 0.0 {
        spot = 0.0;
    }
    if mistake(M_SPOT_APPLIED_TWICE) {
        spot = spot * spot;
    }
    var shininess = mat.shininess;
    if mistake(M_SHININESS_90PCT) {
        shininess = 0.9 * mat.shininess;
    }
    let spec = specular_term(n, l, o, shininess);
    let ndotl = diffuse_factor(n, l);
    var attenuation = 1.0;
    if mistake(M_ATTENUATION_INVERSE_SQUARE) {
        attenuation = 1.0 / dot(d, d);
    } else if mistake(M_ATTENUATION_LINEAR) {
        attenuation = 1.0 / sqrt(dot(d, d));
    }
    var ambient_spot = spot;
    if mistake(M_AMBIENT_NOT_SPOTTED) {
        ambient_spot = 1.0;
    }
    var ambient_factor = ambient_spot;
    if mistake(M_AMBIENT_TIMES_NDOTL) {
        ambient_factor = ambient_spot * ndotl;
    }
    var light_ambient = light.ambient;
    if mistake(M_LIGHT_AMBIENT_IS_DIFFUSE) {
        light_ambient = light.diffuse;
    }
    var specular_colour = mat.specular;
    if mistake(M_SPECULAR_MATERIAL_DIFFUSE) {
        specular_colour = mat.diffuse;
    }
    var light_specular = light.specular;
    if mistake(M_LIGHT_SPECULAR_IS_DIFFUSE) {
        light_specular = light.diffuse;
    }
    var specular_factor = spot * spec;
    if mistake(M_SPECULAR_TIMES_NDOTL) {
        specular_factor = spot * spec * ndotl;
    }
    var out = c;
    if mistake(M_SPOT_ON_RUNNING_SUM) {
        out = Components(c.emission * spot, c.ambient * spot, c.diffuse * spot, c.specular * spot);
    }
    if !mistake(M_NO_LIGHT_AMBIENT) {
        out.ambient = out.ambient + (mat.ambient * light_ambient) * (ambient_factor * twice(mistake(M_LIGHT_AMBIENT_TWICE)) * attenuation);
    }
    if !mistake(M_NO_DIFFUSE) {
        out.diffuse = out.diffuse + (mat.diffuse * light.diffuse) * (spot * ndotl * twice(mistake(M_DIFFUSE_TWICE)) * attenuation);
    }
    if !mistake(M_NO_SPECULAR) {
        out.specular = out.specular + (specular_colour * light_specular) * (specular_factor * twice(mistake(M_SPECULAR_TWICE)) * attenuation);
    }
    if mistake(M_EMISSION_PER_LIGHT) {
        out.emission = out.emission + mat.emission;
    }
    if mistake(M_GLOBAL_AMBIENT_PER_LIGHT) {
        out.ambient = out.ambient + mat.ambient * s.global_ambient;
    }
    return out;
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
    return light_components_at(p, p, n_in, mat, lights, s);
}

// light_components at view-space point `p_view` whose world-space position is `pw` (which only
// the mistakes of the point's space read).
fn light_components_at(
    p_view: vec3<f32>,
    pw: vec3<f32>,
    n_in: vec3<f32>,
    mat: Material,
    lights: array<ShadingLight, 3>,
    s: ShadingSettings,
) -> Components {
    var p = p_view;
    if mistake(M_P_WORLD_SPACE) {
        p = pw;
    }
    var n = safe_normalize(n_in);
    if mistake(M_NORMALIZE_BEFORE_RASTER) {
        n = n_in;
    }
    if mistake(M_N_NEGATED) {
        n = -n;
    }
    var o = safe_normalize(-p);
    if mistake(M_O_ALONG_Z) {
        o = vec3<f32>(0.0, 0.0, 1.0);
    } else if mistake(M_O_NOT_NORMALIZED) {
        o = -p;
    } else if mistake(M_O_WORLD_SPACE) {
        o = safe_normalize(-pw);
    } else if mistake(M_O_NORMALIZED_PER_VERTEX) && vertex_vectors {
        o = vertex_o;
    }
    if mistake(M_O_NEGATED) {
        o = -o;
    }
    let global = mat.ambient * s.global_ambient;
    var c = Components(mat.emission, global, vec3<f32>(0.0), vec3<f32>(0.0));
    if mistake(M_NO_EMISSION) || mistake(M_EMISSION_PER_LIGHT) {
        c.emission = vec3<f32>(0.0);
    }
    if mistake(M_NO_GLOBAL_AMBIENT) || mistake(M_GLOBAL_AMBIENT_PER_LIGHT) {
        c.ambient = vec3<f32>(0.0);
    }
    c = accumulate_light(c, p, n, o, mat, lights[0], s, vertex_l[0]);
    c = accumulate_light(c, p, n, o, mat, lights[1], s, vertex_l[1]);
    c = accumulate_light(c, p, n, o, mat, lights[2], s, vertex_l[2]);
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

// `emission + (ambient + diffuse) · diffuse_map.rgb + specular · specular_map`, or what an
// injected mistake of the maps' terms makes of it (reference::mistakes::lighting::combine).
fn combine_components(c: Components, diffuse_map: vec3<f32>, specular_map: f32) -> vec3<f32> {
    var sm = specular_map;
    if mistake(M_SPECULAR_MAP_IGNORED) {
        sm = 1.0;
    }
    if mistake(M_DIFFUSE_MAP_ON_ALL_TERMS) {
        return (c.emission + c.ambient + c.diffuse + c.specular * sm) * diffuse_map;
    }
    var specular = c.specular * sm;
    if mistake(M_DIFFUSE_MAP_ON_SPECULAR) {
        specular = c.specular * sm * diffuse_map;
    }
    var emission = c.emission;
    if mistake(M_DIFFUSE_MAP_ON_EMISSION) {
        emission = c.emission * diffuse_map;
    }
    var lit = (c.ambient + c.diffuse) * diffuse_map;
    if mistake(M_DIFFUSE_MAP_NOT_ON_AMBIENT) {
        lit = c.ambient + c.diffuse * diffuse_map;
    }
    if mistake(M_DIFFUSE_MAP_IGNORED) {
        lit = c.ambient + c.diffuse;
    }
    if mistake(M_SPECULAR_MAP_ON_AMBIENT) {
        lit = c.ambient * diffuse_map * sm + c.diffuse * diffuse_map;
    }
    if mistake(M_SPECULAR_MAP_ON_DIFFUSE) {
        lit = lit * sm;
    }
    return emission + lit + specular;
}
