// Test harness: runs one WGSL shading function per case (composed after shaders/lighting.wgsl).
// Case c reads 96 floats from inputs[96c..] and writes up to 16 floats to outputs[16c..].

@group(0) @binding(0) var<storage, read> kinds: array<u32>;
@group(0) @binding(1) var<storage, read> inputs: array<f32>;
@group(0) @binding(2) var<storage, read_write> outputs: array<f32>;

const IN: u32 = 96u;
const OUT: u32 = 16u;

fn a(c: u32, i: u32) -> f32 { return inputs[c * IN + i]; }
fn v(c: u32, i: u32) -> vec3<f32> { return vec3<f32>(a(c, i), a(c, i + 1u), a(c, i + 2u)); }
fn put(c: u32, i: u32, x: f32) { outputs[c * OUT + i] = x; }
fn put3(c: u32, i: u32, x: vec3<f32>) { put(c, i, x.x); put(c, i + 1u, x.y); put(c, i + 2u, x.z); }

fn light_at(c: u32, i: u32) -> ShadingLight {
    return ShadingLight(v(c, i), v(c, i + 3u), v(c, i + 6u), v(c, i + 9u), v(c, i + 12u));
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = id.x;
    if c >= arrayLength(&kinds) {
        return;
    }
    switch kinds[c] {
        case 0u: { put3(c, 0u, safe_normalize(v(c, 0u))); }
        case 1u: { put(c, 0u, safe_pow(a(c, 0u), a(c, 1u))); }
        case 2u: { put(c, 0u, spot_smoothstep(a(c, 0u), a(c, 1u), a(c, 2u))); }
        case 3u: { put(c, 0u, phong_specular(v(c, 0u), v(c, 3u), v(c, 6u), a(c, 9u))); }
        case 4u: { put(c, 0u, blinn_specular(v(c, 0u), v(c, 3u), v(c, 6u), a(c, 9u))); }
        case 5u: { put(c, 0u, spot_cos_cutoff(a(c, 0u))); }
        case 6u: { put(c, 0u, spot_factor_opengl(a(c, 0u), a(c, 1u), a(c, 2u))); }
        case 7u: { put(c, 0u, spot_factor_direct3d(a(c, 0u), a(c, 1u), a(c, 2u))); }
        case 8u: { put(c, 0u, diffuse_factor(v(c, 0u), v(c, 3u))); }
        case 9u: {
            let mat = Material(v(c, 6u), v(c, 9u), v(c, 12u), v(c, 15u), a(c, 18u));
            let lights = array<ShadingLight, 3>(light_at(c, 19u), light_at(c, 34u), light_at(c, 49u));
            let s = ShadingSettings(v(c, 64u), a(c, 67u), a(c, 68u));
            let r = light_components(v(c, 0u), v(c, 3u), mat, lights, s);
            put3(c, 0u, r.emission);
            put3(c, 3u, r.ambient);
            put3(c, 6u, r.diffuse);
            put3(c, 9u, r.specular);
        }
        case 10u: {
            let f = flat_face_inputs(v(c, 0u), v(c, 3u), v(c, 6u));
            put3(c, 0u, f.centroid);
            put3(c, 3u, f.normal);
        }
        case 11u: {
            let comps = Components(v(c, 0u), v(c, 3u), v(c, 6u), v(c, 9u));
            put3(c, 0u, combine_components(comps, v(c, 12u), a(c, 15u)));
        }
        default: {}
    }
}
