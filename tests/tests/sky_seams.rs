//! The one place the two renderers' skies may differ, measured: the reference filters each cube
//! face on its own and clamps to its edge (the original's OpenGL without
//! `GL_TEXTURE_CUBE_MAP_SEAMLESS`); the realtime renderer's Vulkan filters across faces. With
//! faces of flat, very different colours and linear filtering, every pixel the two disagree on
//! (by more than one 8-bit step) must lie within half a texel of a face edge, where the seamless
//! filter reaches into the neighbour face — and such pixels must exist, or the departure
//! `docs/frame-contract.md` states ("The sky") would not be measured here.

use glam::{DMat4, DVec3, DVec4};
use realtime::{CaptureOptions, Renderer};
use scene::texture::Filter;
use scene::{Image, Pass, Sky};

const FACE: u32 = 16;

#[test]
fn sky_renderers_differ_only_within_half_a_texel_of_a_face_edge() {
    let colours: [[u8; 4]; 6] = [[220, 40, 40, 255], [40, 220, 40, 255], [40, 40, 220, 255], [220, 220, 40, 255], [40, 220, 220, 255], [220, 40, 220, 255]];
    let (w, h) = (160u32, 120u32);
    let dir = std::env::temp_dir();
    // From the origin along (1, 0.3, 1): the +X/+Z edge down the frame, and the +Y face above.
    let text = format!(
        "size = [{w}, {h}]\n[camera]\nmode = \"fixed\"\nposition = [0.0, 0.0, 0.0]\ntarget = [1.0, 0.3, 1.0]\nfov_y = 100.0\n\
         [materials.m]\nlit = false\n[[objects]]\nname = \"hidden\"\nmesh = {{ kind = \"cube\" }}\nmaterial = \"m\"\nvisible = false\n"
    );
    let mut scene = scene::parse(&dir.join("sky-seams.toml"), &text).unwrap();
    scene.sky = Some(Sky::new(colours.map(|c| Image::solid(FACE, FACE, c)), Filter::Linear, Pass::LightMarkers));

    let gpu = Renderer::new_headless().unwrap().capture(&scene, &CaptureOptions { msaa: 1, ..Default::default() }).unwrap().color;
    let cpu = reference::render(&scene, &reference::Settings::default()).unwrap().color;

    // Each pixel centre's world-space direction, through the inverse of the camera's matrices.
    let inv: DMat4 = (scene.camera.clip_from_view(scene.aspect()) * scene.camera.view_from_world()).inverse();
    let eye = scene.camera.eye();
    let (mut differ, mut in_band, mut band_pixels) = (0u32, 0u32, 0u32);
    for y in 0..h {
        for x in 0..w {
            let ndc = DVec4::new(2.0 * (x as f64 + 0.5) / w as f64 - 1.0, 1.0 - 2.0 * (y as f64 + 0.5) / h as f64, 0.5, 1.0);
            let p = inv * ndc;
            let d: DVec3 = p.truncate() / p.w - eye;
            let (_, s, t) = reference::sky::select(d).unwrap();
            // Within half a texel of an edge of its face (a pixel's footprint is well under a
            // texel here: 16 texels span about 70 pixels).
            let half = 0.5 / FACE as f64;
            let band = s.min(1.0 - s) < half + 1e-3 || t.min(1.0 - t) < half + 1e-3;
            band_pixels += band as u32;
            let (a, b) = (gpu.texel(x, y), cpu.texel(x, y));
            if (0..3).any(|c| a[c].abs_diff(b[c]) > 1) {
                differ += 1;
                assert!(band, "pixel ({x}, {y}): realtime {a:?}, reference {b:?} at s = {s:.4}, t = {t:.4}: away from every face edge");
                in_band += 1;
            }
        }
    }
    println!("sky seams: {differ} of {} pixels differ by more than one step, all within half a texel of an edge ({band_pixels} pixels lie there)", w * h);
    assert!(differ > 0 && in_band == differ, "the seamless filter shows at the edges: {differ} pixels differ");
}
