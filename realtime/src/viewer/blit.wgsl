// The viewer's blit: the renderer's Rgba8Unorm frame copied texel for texel onto the window's
// surface (any 8-bit unorm format, e.g. Bgra8Unorm; never an sRGB view, so no conversion).
// One full-screen triangle; textureLoad at the fragment's pixel, so nothing is filtered.

@group(0) @binding(0) var frame: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // (-1, -1), (3, -1), (-1, 3): covers the viewport.
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(frame));
    let xy = min(vec2<i32>(p.xy), size - vec2<i32>(1));
    return textureLoad(frame, xy, 0);
}
