//! The WGSL shared by every pass, and the composition of a pass's module from its parts.
//!
//! WGSL has no `#include`: a pass's module is the concatenation of the shared files
//! ([`COMMON`], [`LIGHTING`], [`LIT`]), the small generated snippets that specialise it (which
//! textures it binds, whether it writes the mask target) and the pass's own file. Snippets, not
//! runtime branches, decide what a pipeline binds and samples: a pipeline without maps has no
//! texture bindings at all. Blinn, the spot model and glass alpha are pipeline-overridable
//! constants instead (they change no bindings).

/// Frame and object uniforms, vertex input (`shaders/common.wgsl`).
pub const COMMON: &str = include_str!("common.wgsl");
/// The lighting block and the lighting equation (`shaders/lighting.wgsl`): WGSL twins of
/// `scene::shading`, with the same names.
pub const LIGHTING: &str = include_str!("lighting.wgsl");
/// The block's binding and view-space lights for lit pipelines (`shaders/lit.wgsl`).
pub const LIT: &str = include_str!("lit.wgsl");
/// `object_components`: a light marker lit by the `markers-lit` variant takes its colour as the
/// emission (`shaders/markers.wgsl`; the lit draw modules).
pub const MARKERS: &str = include_str!("markers.wgsl");
/// The debug views' pipeline constant `VIEW` and colourings (`shaders/view.wgsl`): WGSL twins
/// of `scene::view`. Every draw module includes it.
pub const VIEW: &str = include_str!("view.wgsl");
/// The stencil view's full-screen pass (`shaders/stencil_view.wgsl`), after the frame.
pub const STENCIL_VIEW: &str = include_str!("stencil_view.wgsl");

/// `STENCIL_PALETTE`, the colour of each stencil bit (`scene::view::STENCIL_PALETTE`).
pub fn stencil_palette_snippet() -> String {
    let entries: Vec<String> =
        scene::view::STENCIL_PALETTE.iter().map(|c| format!("vec3<f32>({:?}, {:?}, {:?})", c[0] as f32, c[1] as f32, c[2] as f32)).collect();
    format!("// ---- stencil palette (generated from scene::view) ----
const STENCIL_PALETTE = array<vec3<f32>, 8>({});
", entries.join(", "))
}

/// Which maps a lit pipeline binds and samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Maps {
    /// Diffuse map (rgb on ambient + diffuse, alpha discard).
    pub diffuse: bool,
    /// Specular map (red channel on specular).
    pub specular: bool,
}

/// Binding of the sampler in a material group (group 3).
pub const SAMPLER_BINDING: u32 = 1;
/// Binding of the diffuse map (or an unlit texture) in a material group.
pub const DIFFUSE_MAP_BINDING: u32 = 2;
/// Binding of the specular map in a material group.
pub const SPECULAR_MAP_BINDING: u32 = 3;
/// Binding of the per-face components of Flat shading in a material group.
pub const FACES_BINDING: u32 = 0;

/// The maps snippet of a lit pipeline: `DIFFUSE_MAP`, `sample_diffuse_map`,
/// `sample_specular_map`, `sample_maps` (both, with the alpha discard), and only the bindings
/// it samples.
pub fn maps_snippet(maps: Maps) -> String {
    let mut s = String::from("// ---- maps (generated) ----\n");
    s += &format!("const DIFFUSE_MAP: bool = {};\n", maps.diffuse);
    s += &format!("const SPECULAR_MAP: bool = {};\n", maps.specular);
    if maps.diffuse || maps.specular {
        s += &format!("@group(3) @binding({SAMPLER_BINDING}) var map_sampler: sampler;\n");
    }
    if maps.diffuse {
        s += &format!("@group(3) @binding({DIFFUSE_MAP_BINDING}) var diffuse_map: texture_2d<f32>;\n");
        s += "fn sample_diffuse_map(uv: vec2<f32>) -> vec4<f32> { if LOD_BIAS == 0.0 { return textureSample(diffuse_map, map_sampler, uv); } return textureSampleBias(diffuse_map, map_sampler, uv, LOD_BIAS); }\n";
    } else {
        s += "fn sample_diffuse_map(uv: vec2<f32>) -> vec4<f32> { return vec4<f32>(1.0); }\n";
    }
    if maps.specular {
        s += &format!("@group(3) @binding({SPECULAR_MAP_BINDING}) var specular_map: texture_2d<f32>;\n");
        s += "fn sample_specular_map(uv: vec2<f32>) -> f32 { if LOD_BIAS == 0.0 { return textureSample(specular_map, map_sampler, uv).r; } return textureSampleBias(specular_map, map_sampler, uv, LOD_BIAS).r; }\n";
    } else {
        s += "fn sample_specular_map(uv: vec2<f32>) -> f32 { return 1.0; }\n";
    }
    s += MAPS_SAMPLING;
    s
}

/// Every lit fragment stage's first step (Phong, Gouraud, Flat): both maps at `uv`, and the
/// fragment discarded where the diffuse map's alpha is below the threshold.
const MAPS_SAMPLING: &str = "struct MapSamples { diffuse: vec4<f32>, specular: f32 }
fn sample_maps(uv: vec2<f32>) -> MapSamples {
    var d = sample_diffuse_map(uv);
    var s = sample_specular_map(uv);
    // The maps read wrongly (mistakes): red and blue swapped, decoded from sRGB (an sRGB
    // upload; after filtering, as the reference decodes it), the specular map inverted.
    if DIFFUSE_MAP && mistake(M_DIFFUSE_MAP_BGR) {
        d = d.bgra;
    }
    if DIFFUSE_MAP && mistake(M_DIFFUSE_MAP_SRGB) {
        let c = clamp(d.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
        d = vec4<f32>(select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c <= vec3<f32>(0.04045)), d.a);
    }
    if SPECULAR_MAP && mistake(M_SPECULAR_MAP_INVERTED) {
        s = 1.0 - s;
    }
    if DIFFUSE_MAP && alpha_discarded(d.a) {
        discard;
    }
    return MapSamples(d, s);
}
";

/// The texture snippet of an unlit pipeline: `UNLIT_TEXTURED`, `sample_color_texture`.
pub fn unlit_texture_snippet(textured: bool) -> String {
    let mut s = String::from("// ---- unlit texture (generated) ----\n");
    s += &format!("const UNLIT_TEXTURED: bool = {textured};\n");
    if textured {
        s += &format!("@group(3) @binding({SAMPLER_BINDING}) var map_sampler: sampler;\n");
        s += &format!("@group(3) @binding({DIFFUSE_MAP_BINDING}) var color_texture: texture_2d<f32>;\n");
        s += "fn sample_color_texture(uv: vec2<f32>) -> vec4<f32> { if LOD_BIAS == 0.0 { return textureSample(color_texture, map_sampler, uv); } return textureSampleBias(color_texture, map_sampler, uv, LOD_BIAS); }\n";
    } else {
        s += "fn sample_color_texture(uv: vec2<f32>) -> vec4<f32> { return vec4<f32>(1.0); }\n";
    }
    s
}

/// The output snippet: `FragOut` with or without the mask target at location 1, and
/// `frag_out(color, mask)`.
pub fn mask_snippet(masks: bool) -> &'static str {
    if masks {
        "// ---- outputs: colour + mask (generated) ----\n\
         struct FragOut { @location(0) color: vec4<f32>, @location(1) mask: vec4<u32> }\n\
         fn frag_out(color: vec4<f32>, mask: vec4<u32>) -> FragOut { return FragOut(color, mask); }\n"
    } else {
        "// ---- outputs: colour (generated) ----\n\
         struct FragOut { @location(0) color: vec4<f32> }\n\
         fn frag_out(color: vec4<f32>, mask: vec4<u32>) -> FragOut { return FragOut(color); }\n"
    }
}

/// Concatenates WGSL parts into one module, moving `enable` directives (which WGSL wants
/// before any declaration) to the top.
pub fn compose(parts: &[&str]) -> String {
    let mut enables = String::new();
    let mut body = String::new();
    for part in parts {
        for line in part.lines() {
            if line.trim_start().starts_with("enable ") {
                if !enables.contains(line.trim()) {
                    enables += line.trim();
                    enables.push('\n');
                }
            } else {
                body += line;
                body.push('\n');
            }
        }
        body.push('\n');
    }
    enables + &body
}
