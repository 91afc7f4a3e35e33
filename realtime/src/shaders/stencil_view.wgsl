// The stencil view: after the frame, one full-screen triangle reads the stencil aspect of the
// depth-stencil target and writes the colour of its bits (scene::view::stencil_color): each set
// bit adds its STENCIL_PALETTE colour, clamped to 1.
//
// Composed after a stencil palette snippet (STENCIL_PALETTE, generated from scene::view).

@group(0) @binding(0) var stencil_bits: texture_2d<u32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // (−1, −1), (3, −1), (−1, 3): one triangle over the whole target.
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    return vec4<f32>(xy, 0.0, 1.0);
}

@fragment
fn fs_stencil(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let bits = textureLoad(stencil_bits, vec2<i32>(p.xy), 0).r;
    var palette = STENCIL_PALETTE;
    var c = vec3<f32>(0.0);
    for (var k = 0u; k < 8u; k++) {
        if ((bits >> k) & 1u) != 0u {
            c += palette[k];
        }
    }
    return vec4<f32>(min(c, vec3<f32>(1.0)), 1.0);
}
