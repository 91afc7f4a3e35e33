//! Texture sampling as the GPU does it, and alpha holes that let rays through.

use reference::textures::{bilinear, lod, sample};
use scene::{Image, Texture};

use crate::util::{idx, parse_scene, render, temp_dir};

/// An 8×4 texture whose texel (x, y) is (10x, 20y, 7(x + y), 255).
fn ramp() -> Texture {
    let (w, h) = (8u32, 4u32);
    let mut rgba = vec![];
    for y in 0..h {
        for x in 0..w {
            rgba.extend_from_slice(&[(10 * x) as u8, (20 * y) as u8, (7 * (x + y)) as u8, 255]);
        }
    }
    Texture::new("ramp", Image { width: w, height: h, rgba })
}

fn texel(t: &Texture, x: u32, y: u32) -> [f64; 4] {
    t.levels[0].texel(x, y).map(|v| v as f64 / 255.0)
}

#[test]
fn sampler_returns_texel_at_texel_centres_of_level_zero() {
    let t = ramp();
    // One texel per pixel: the footprint's LOD is 0.
    let l = lod(&t, [1.0 / 8.0, 0.0], [0.0, 1.0 / 4.0]);
    assert_eq!(l, 0.0);
    for y in 0..4 {
        for x in 0..8 {
            let uv = [(x as f64 + 0.5) / 8.0, (y as f64 + 0.5) / 4.0];
            assert_eq!(sample(&t, uv, l), texel(&t, x, y), "texel ({x}, {y}) at its centre {uv:?}");
        }
    }
}

#[test]
fn sampler_bilinear_midpoint_averages_neighbours() {
    let t = ramp();
    let got = bilinear(&t.levels[0], [2.0 / 8.0, 1.5 / 4.0]);
    let (a, b) = (texel(&t, 1, 1), texel(&t, 2, 1));
    for k in 0..4 {
        assert!((got[k] - (a[k] + b[k]) / 2.0).abs() < 1e-15, "channel {k}: {} vs {}", got[k], (a[k] + b[k]) / 2.0);
    }
    let got = bilinear(&t.levels[0], [2.0 / 8.0, 2.0 / 4.0]);
    let four = [texel(&t, 1, 1), texel(&t, 2, 1), texel(&t, 1, 2), texel(&t, 2, 2)];
    for k in 0..4 {
        let mean = four.iter().map(|p| p[k]).sum::<f64>() / 4.0;
        assert!((got[k] - mean).abs() < 1e-15, "channel {k}: {} vs {mean}", got[k]);
    }
}

#[test]
fn sampler_wraps_around() {
    let t = ramp();
    // uv (0, 0) lies between the four corner texels.
    let got = bilinear(&t.levels[0], [0.0, 0.0]);
    let corners = [texel(&t, 7, 3), texel(&t, 0, 3), texel(&t, 7, 0), texel(&t, 0, 0)];
    for k in 0..4 {
        let mean = corners.iter().map(|p| p[k]).sum::<f64>() / 4.0;
        assert!((got[k] - mean).abs() < 1e-15, "channel {k}: {} vs {mean}", got[k]);
    }
    // Whole periods, positive or negative, change nothing.
    let uv = [0.3, 0.7];
    for shift in [1.0, -1.0, 7.0, -30.0] {
        let a = sample(&t, uv, 0.0);
        let b = sample(&t, [uv[0] + shift, uv[1] - shift], 0.0);
        for k in 0..4 {
            assert!((a[k] - b[k]).abs() < 1e-12, "shift {shift}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn sampler_lod_rises_by_one_when_footprint_doubles() {
    let t = Texture::new("big", Image::solid(64, 64, [9, 9, 9, 255]));
    let base = lod(&t, [2.0 / 64.0, 0.0], [0.0, 1.5 / 64.0]);
    assert!((base - 1.0).abs() < 1e-12, "a two-texel footprint is level 1: {base}");
    for k in 1..4 {
        let s = (1 << k) as f64;
        let l = lod(&t, [2.0 * s / 64.0, 0.0], [0.0, 1.5 * s / 64.0]);
        assert!((l - base - k as f64).abs() < 1e-12, "footprint ×{s}: lod {l}, base {base}");
    }
    // Clamped to the chain: [0, levels − 1].
    assert_eq!(lod(&t, [1e-6, 0.0], [0.0, 1e-6]), 0.0);
    assert_eq!(lod(&t, [1e3, 0.0], [0.0, 0.0]), (t.levels.len() - 1) as f64);
    assert_eq!(lod(&t, [f64::NAN, 0.0], [0.0, 0.0]), (t.levels.len() - 1) as f64);
}

#[test]
fn sampler_trilinear_blends_two_levels() {
    let mut rgba = vec![];
    for y in 0..4u32 {
        for x in 0..4u32 {
            let v = if (x + y) % 2 == 0 { 200 } else { 40 };
            rgba.extend_from_slice(&[v, v, v, 255]);
        }
    }
    let t = Texture::new("checker", Image { width: 4, height: 4, rgba });
    let uv = [0.375, 0.375];
    let (a, b) = (bilinear(&t.levels[0], uv), bilinear(&t.levels[1], uv));
    let got = sample(&t, uv, 0.25);
    assert!((got[0] - (0.75 * a[0] + 0.25 * b[0])).abs() < 1e-15, "{got:?} from {a:?} and {b:?}");
}

#[test]
fn alpha_holes_let_rays_through_to_the_object_behind() {
    let dir = temp_dir("holes");
    let white = scene::assets_dir().join("textures/white.png");
    let text = format!(
        r#"
name = "holes"
size = [64, 64]
[camera]
mode = "fixed"
position = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[materials.front]
lit = false
texture = "{white}"
[materials.back]
lit = false
color = [0.0, 1.0, 0.0, 1.0]
[[objects]]
name = "front"
mesh = {{ kind = "plane", size = 2.0 }}
material = "front"
rotation = [90.0, 0.0, 0.0]
[[objects]]
name = "back"
mesh = {{ kind = "plane", size = 20.0 }}
material = "back"
rotation = [90.0, 0.0, 0.0]
translation = [0.0, 0.0, -2.0]
"#,
        white = white.display()
    );
    let mut scene = parse_scene(&dir, &text);
    // The front plane's texture: red, its left half (u < 0.5) fully transparent.
    let mut rgba = vec![];
    for _y in 0..16 {
        for x in 0..16 {
            rgba.extend_from_slice(&[255, 0, 0, if x < 8 { 0 } else { 255 }]);
        }
    }
    let tex = match scene.materials[scene.objects[0].material].kind {
        scene::MaterialKind::Unlit { texture: Some(t), .. } => t,
        _ => unreachable!(),
    };
    scene.textures[tex] = Texture::new("holes", Image { width: 16, height: 16, rgba });
    let frame = render(&scene);
    let plan = &frame.stats.plan.scenes[0];
    assert_eq!(plan.alpha_tested, vec!["front"]);
    // The plane spans x in [-1, 1] at z = 0 (about pixels 20..44); uv.x grows with x.
    let y = 32;
    let (hole, solid) = (idx(&scene, 24, y), idx(&scene, 40, y));
    assert_eq!(frame.object_id[hole], 2, "a ray through the hole sees the back plane");
    assert_eq!(frame.color.rgba[hole * 4..hole * 4 + 3], [0, 255, 0]);
    assert_eq!(frame.object_id[solid], 1, "a ray through the opaque half sees the front plane");
    assert_eq!(frame.color.rgba[solid * 4..solid * 4 + 3], [255, 0, 0]);
    assert!((frame.depth[hole] - 5.0).abs() < 1e-5 && (frame.depth[solid] - 3.0).abs() < 1e-5, "depths {} {}", frame.depth[hole], frame.depth[solid]);
    assert!(frame.stats.shading.alpha_tests > 0);
}

fn with(sampler: scene::texture::Sampler) -> Texture {
    ramp().with_sampler(sampler)
}

#[test]
fn sampler_clamp_to_edge_holds_the_edge_texels() {
    use scene::texture::{Sampler, Wrap};
    let clamp = with(Sampler { wrap: Wrap::ClampToEdge, ..Sampler::default() });
    // uv (0, 0): between the corner texels with repeat (above), texel (0, 0) itself clamped.
    assert_eq!(sample(&clamp, [0.0, 0.0], 0.0), texel(&clamp, 0, 0));
    // Past the far edge, and far outside: the last texel of each axis.
    assert_eq!(sample(&clamp, [1.0, 1.0], 0.0), texel(&clamp, 7, 3));
    assert_eq!(sample(&clamp, [-3.0, 0.5 / 4.0], 0.0), texel(&clamp, 0, 0));
    assert_eq!(sample(&clamp, [25.0, 2.5 / 4.0], 0.0), texel(&clamp, 7, 2));
    // Inside, a half-way blend of two texels as with repeat.
    let got = sample(&clamp, [1.0 / 8.0, 0.5 / 4.0], 0.0);
    let (a, b) = (texel(&clamp, 0, 0), texel(&clamp, 1, 0));
    assert!((0..4).all(|k| (got[k] - (a[k] + b[k]) / 2.0).abs() < 1e-15), "{got:?}");
}

#[test]
fn sampler_without_mipmaps_reads_level_zero_whatever_the_footprint() {
    use scene::texture::Sampler;
    let t = Texture::new("checker", Image { width: 4, height: 4, rgba: (0..16u32).flat_map(|i| { let v = if (i % 4 + i / 4) % 2 == 0 { 200 } else { 40 }; [v, v, v, 255] }).collect() });
    let original = t.clone().with_sampler(Sampler::ORIGINAL);
    // A footprint of four texels is level 2 with mipmaps, level 0 (its λ is 0) without.
    assert_eq!(lod(&t, [1.0, 0.0], [0.0, 1.0]), 2.0);
    assert_eq!(lod(&original, [1.0, 0.0], [0.0, 1.0]), 0.0);
    let uv = [0.375, 0.375];
    assert_eq!(sample(&original, uv, 2.0), t.levels[0].texel(1, 1).map(|v| v as f64 / 255.0), "level 0, not the 1×1 mean");
    assert_ne!(sample(&t, uv, 2.0), sample(&original, uv, 2.0));
}

#[test]
fn sampler_nearest_filter_and_nearest_mipmap() {
    use scene::texture::{Filter, Mipmaps, Sampler};
    let nearest = with(Sampler { filter: Filter::Nearest, ..Sampler::default() });
    // The texel the point falls in: ⌊u·w⌋, ⌊v·h⌋ (no blend between centres).
    assert_eq!(sample(&nearest, [2.0 / 8.0 + 1e-9, 1.0 / 4.0 + 1e-9], 0.0), texel(&nearest, 2, 1));
    assert_eq!(sample(&nearest, [2.0 / 8.0 - 1e-9, 1.0 / 4.0 - 1e-9], 0.0), texel(&nearest, 1, 0));
    // Nearest mipmap: level ⌈λ + ½⌉ − 1, so λ = 0.5 still reads level 0 and 0.51 level 1.
    let mip = with(Sampler { mipmaps: Mipmaps::Nearest, ..Sampler::default() });
    let uv = [0.3, 0.6];
    assert_eq!(sample(&mip, uv, 0.5), bilinear(&mip.levels[0], uv));
    assert_eq!(sample(&mip, uv, 0.51), bilinear(&mip.levels[1], uv));
    assert_eq!(sample(&mip, uv, 1.49), bilinear(&mip.levels[1], uv));
}
