//! The project's own textures, generated deterministically (integer hashing, no clock, no
//! randomness) and written to `assets/textures/` by `cargo run -p scene --bin make-textures`.
//! Regenerating them gives byte-identical files; a test checks the committed ones.

use crate::texture::Image;
use std::path::Path;

/// Alpha of the glass panes (≈ 0.31).
pub const GLASS_PANE_ALPHA: u8 = 80;
/// Colour of the glass wall's opaque frame.
pub const GLASS_FRAME_RGBA: [u8; 4] = [128, 128, 128, 255];

fn hash(x: u32, y: u32, seed: u32) -> u32 {
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^ (h >> 15)
}

/// Smooth value noise in 0..=255 with a period of `size / cell` texels (tiles seamlessly).
fn value_noise(x: u32, y: u32, cell: u32, size: u32, seed: u32) -> u32 {
    let cells = size / cell;
    let (cx, cy) = (x / cell, y / cell);
    let (fx, fy) = (x % cell, y % cell);
    let corner = |i: u32, j: u32| hash((cx + i) % cells, (cy + j) % cells, seed) & 0xff;
    let lerp = |a: u32, b: u32, t: u32| (a * (cell - t) + b * t) / cell;
    lerp(lerp(corner(0, 0), corner(1, 0), fx), lerp(corner(0, 1), corner(1, 1), fx), fy)
}

fn image(width: u32, height: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Image {
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            rgba.extend_from_slice(&f(x, y));
        }
    }
    Image { width, height, rgba }
}

/// Ground: a grassy green, two octaves of noise, tiling.
pub fn ground() -> Image {
    image(256, 256, |x, y| {
        let n = (value_noise(x, y, 32, 256, 1) * 2 + value_noise(x, y, 8, 256, 2)) / 3;
        [(60 + n / 5) as u8, (110 + n / 3) as u8, (40 + n / 6) as u8, 255]
    })
}

/// Rock: grey noise with darker cracks.
pub fn rock() -> Image {
    image(256, 256, |x, y| {
        let n = (value_noise(x, y, 64, 256, 3) + value_noise(x, y, 16, 256, 4) + value_noise(x, y, 4, 256, 5)) / 3;
        let crack = if value_noise(x, y, 32, 256, 6).abs_diff(128) < 6 { 40 } else { 0 };
        let g = (70 + n / 2).saturating_sub(crack) as u8;
        [g, g.saturating_sub(4), g.saturating_sub(10), 255]
    })
}

/// Metal-like diffuse map: brushed streaks with rivet holes whose alpha falls from 255 to 0
/// (so the 0.3 discard cuts clean round holes through the model).
pub fn metal_diffuse() -> Image {
    image(256, 256, |x, y| {
        let streak = hash(0, y, 7) & 0x1f;
        let n = value_noise(x, y, 32, 256, 8) / 8;
        let base = 150 + streak + n;
        // A hole every 64 texels, radius 14, alpha ramping over 6 texels at its rim.
        let (dx, dy) = ((x % 64) as i32 - 32, (y % 64) as i32 - 32);
        let d = ((dx * dx + dy * dy) as f32).sqrt();
        let a = ((d - 14.0) / 6.0).clamp(0.0, 1.0);
        [(base - 10) as u8, base as u8, (base + 15).min(255) as u8, (a * 255.0).round() as u8]
    })
}

/// One-channel specular map (grey PNG, read as its red channel): bright bands with dark
/// scratches, so highlights show stripes.
pub fn metal_specular() -> Image {
    image(256, 256, |x, y| {
        let band = if (x / 32) % 2 == 0 { 255 } else { 60 };
        let scratch = if hash(x / 2, y / 16, 9).is_multiple_of(23) { 0 } else { 1 };
        let v = (band * scratch) as u8;
        [v, v, v, 255]
    })
}

/// 4×4 white.
pub fn white() -> Image {
    Image::solid(4, 4, [255; 4])
}

/// Glass: three panes (red, green, blue, alpha 80/255) in an opaque grey frame. 512 × 128 for a
/// wall 6 wide and 2 high: frame 8 texels at the border, mullions 8 texels between panes.
pub fn glass() -> Image {
    let (w, h, border) = (512u32, 128u32, 8u32);
    image(w, h, |x, y| {
        let inner = w - 2 * border;
        let frame_edge = x < border || x >= w - border || y < border || y >= h - border;
        let px = x.saturating_sub(border);
        let pane = (px * 3 / inner).min(2);
        let pane_start = border + pane * inner / 3;
        let pane_end = border + (pane + 1) * inner / 3;
        let mullion = (pane > 0 && x < pane_start + border / 2) || (pane < 2 && x + border / 2 >= pane_end);
        if frame_edge || mullion {
            GLASS_FRAME_RGBA
        } else {
            let mut c = [0, 0, 0, GLASS_PANE_ALPHA];
            c[pane as usize] = 255;
            c
        }
    })
}

/// Sky: a vertical gradient from pale at the horizon to blue at the top, for the skybox cube.
pub fn sky() -> Image {
    image(64, 64, |_, y| {
        let t = y as f32 / 63.0; // 0 at the top of each face
        let lerp = |a: f32, b: f32| (a + (b - a) * t).round() as u8;
        [lerp(90.0, 200.0), lerp(150.0, 225.0), lerp(230.0, 245.0), 255]
    })
}

/// The files of the cube-map sky's faces, in OpenGL's order (+X, −X, +Y, −Y, +Z, −Z: the
/// original's Right, Left, Top, Bottom, Front, Back).
pub const SKY_FACES: [&str; 6] = ["sky_right.png", "sky_left.png", "sky_top.png", "sky_bottom.png", "sky_front.png", "sky_back.png"];

/// Edge length of each sky face.
pub const SKY_FACE_SIZE: u32 = 256;

/// The sky's colour in direction `d` (any length): a smooth function of the direction alone, so
/// that the faces join without a seam — a zenith blue fading to a pale horizon, a warm glow
/// around a low sun towards −X−Z, a dusky ground haze below the horizon, and a tint that
/// changes with the azimuth (reddish towards +X, bluish towards +Z), so that every face looks
/// different from the others.
pub fn sky_color(d: glam::DVec3) -> [u8; 4] {
    let d = d.normalize();
    let smooth = |e0: f64, e1: f64, x: f64| {
        let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let mix = |a: [f64; 3], b: [f64; 3], t: f64| [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
    let up = mix([205.0, 222.0, 238.0], [48.0, 98.0, 200.0], smooth(0.0, 1.0, d.y).sqrt());
    let down = mix([178.0, 170.0, 152.0], [82.0, 74.0, 66.0], smooth(0.0, 1.0, -d.y));
    let mut c = mix(down, up, smooth(-0.08, 0.08, d.y));
    let sun = glam::DVec3::new(-0.62, 0.28, -0.73).normalize();
    let glow = d.dot(sun).max(0.0).powi(8);
    c = mix(c, [255.0, 214.0, 150.0], 0.7 * glow);
    let tint = [26.0 * d.x, 6.0 * d.y, 26.0 * d.z];
    let px = |v: f64| v.round().clamp(0.0, 255.0) as u8;
    [px(c[0] + tint[0]), px(c[1] + tint[1]), px(c[2] + tint[2]), 255]
}

/// Face `face` of the cube-map sky (OpenGL's order): each texel the sky's colour in the
/// direction of its centre (`crate::sky::direction`, OpenGL's table inverted; row 0 is
/// `t = 0`).
pub fn sky_face(face: usize) -> Image {
    let n = SKY_FACE_SIZE;
    image(n, n, |x, y| {
        let (s, t) = ((x as f64 + 0.5) / n as f64, (y as f64 + 0.5) / n as f64);
        sky_color(crate::sky::direction(face, s, t))
    })
}

/// Alpha around the 0.3 discard threshold: columns cycle through alpha 75, 76, 77, 78
/// (76/255 ≈ 0.298 is discarded, 77/255 ≈ 0.302 kept), so bilinear filtering crosses 0.3.
pub fn alpha_ramp() -> Image {
    image(64, 64, |x, _| [180, 185, 190, 75 + (x % 4) as u8])
}

/// Every generated texture with its file name.
pub fn all() -> Vec<(&'static str, Image)> {
    vec![
        ("ground.png", ground()),
        ("rock.png", rock()),
        ("metal_diffuse.png", metal_diffuse()),
        ("metal_specular.png", metal_specular()),
        ("white.png", white()),
        ("glass.png", glass()),
        ("sky.png", sky()),
        ("alpha_ramp.png", alpha_ramp()),
        (SKY_FACES[0], sky_face(0)),
        (SKY_FACES[1], sky_face(1)),
        (SKY_FACES[2], sky_face(2)),
        (SKY_FACES[3], sky_face(3)),
        (SKY_FACES[4], sky_face(4)),
        (SKY_FACES[5], sky_face(5)),
    ]
}

/// PNG bytes of an image; one-channel images (r = g = b, opaque) are written as grey.
pub fn encode_png(name: &str, img: &Image) -> Vec<u8> {
    use image::ImageEncoder;
    let grey = name == "metal_specular.png";
    let mut out = Vec::new();
    let enc = image::codecs::png::PngEncoder::new_with_quality(
        &mut out,
        image::codecs::png::CompressionType::Best,
        image::codecs::png::FilterType::Adaptive,
    );
    let result = if grey {
        let l: Vec<u8> = img.rgba.chunks_exact(4).map(|p| p[0]).collect();
        enc.write_image(&l, img.width, img.height, image::ExtendedColorType::L8)
    } else {
        enc.write_image(&img.rgba, img.width, img.height, image::ExtendedColorType::Rgba8)
    };
    result.expect("encoding to memory cannot fail");
    out
}

/// Writes every texture into `dir`; returns the paths written.
pub fn write_all(dir: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = vec![];
    for (name, img) in all() {
        let path = dir.join(name);
        std::fs::write(&path, encode_png(name, &img))?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Determinism across runs: the generator's output against the committed files (a second
    /// run in the same process would prove nothing).
    #[test]
    fn committed_textures_match_the_generator() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/textures");
        for (name, img) in all() {
            let committed = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}; run make-textures"));
            assert!(committed == encode_png(name, &img), "{name} differs from the generator: run `cargo run -p scene --bin make-textures`");
        }
    }

    #[test]
    fn sky_faces_join_without_a_seam() {
        // Table 8.19 by hand: +X's s = 1 column is rz = −1, which is −Z's s = 0 column
        // (−Z: sc = −rx, so rx = +1), row for row (both tc = −ry). +Y's t = 1 row (rz = +1)
        // is +Z's t = 0 row (tc = −ry = −1), column for column (both sc = +rx).
        let n = SKY_FACE_SIZE - 1;
        let (px, nz, py, pz) = (sky_face(0), sky_face(5), sky_face(2), sky_face(4));
        let close = |a: [u8; 4], b: [u8; 4]| a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 3);
        for i in 0..=n {
            assert!(close(px.texel(n, i), nz.texel(0, i)), "+X/−Z row {i}: {:?} {:?}", px.texel(n, i), nz.texel(0, i));
            assert!(close(py.texel(i, n), pz.texel(i, 0)), "+Y/+Z column {i}: {:?} {:?}", py.texel(i, n), pz.texel(i, 0));
        }
    }

    #[test]
    fn sky_faces_are_told_apart() {
        let mean = |f: usize| {
            let img = sky_face(f);
            let mut m = [0u64; 3];
            for p in img.rgba.chunks_exact(4) {
                for c in 0..3 {
                    m[c] += p[c] as u64;
                }
            }
            m.map(|v| v / (img.width * img.height) as u64)
        };
        let means: Vec<_> = (0..6).map(mean).collect();
        for a in 0..6 {
            for b in a + 1..6 {
                let d: u64 = (0..3).map(|c| means[a][c].abs_diff(means[b][c])).sum();
                assert!(d >= 12, "faces {a} and {b} look alike: {:?} {:?}", means[a], means[b]);
            }
        }
        // The top is bluer than the bottom.
        assert!(means[2][2] > means[3][2] + 60, "{:?} {:?}", means[2], means[3]);
    }

    #[test]
    fn metal_diffuse_has_holes_below_discard() {
        let img = metal_diffuse();
        let alphas: Vec<u8> = img.rgba.chunks_exact(4).map(|p| p[3]).collect();
        let below = alphas.iter().filter(|&&a| (a as f32) < 0.3 * 255.0).count();
        let opaque = alphas.iter().filter(|&&a| a == 255).count();
        assert!(below > 1000 && opaque > alphas.len() / 2, "below {below}, opaque {opaque}");
        assert_eq!(img.texel(32, 32)[3], 0, "hole centre");
    }

    #[test]
    fn glass_has_three_panes_and_opaque_frame() {
        let g = glass();
        assert_eq!(g.texel(0, 0), GLASS_FRAME_RGBA);
        assert_eq!(g.texel(256, 4), GLASS_FRAME_RGBA);
        assert_eq!(g.texel(90, 64), [255, 0, 0, GLASS_PANE_ALPHA]);
        assert_eq!(g.texel(256, 64), [0, 255, 0, GLASS_PANE_ALPHA]);
        assert_eq!(g.texel(420, 64), [0, 0, 255, GLASS_PANE_ALPHA]);
    }

    #[test]
    fn specular_map_is_one_channel() {
        let s = metal_specular();
        assert!(s.rgba.chunks_exact(4).all(|p| p[0] == p[1] && p[1] == p[2] && p[3] == 255));
        let png = encode_png("metal_specular.png", &s);
        let decoded = image::load_from_memory(&png).unwrap();
        assert_eq!(decoded.color(), image::ColorType::L8);
    }
}
