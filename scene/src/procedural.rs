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
        let scratch = if hash(x / 2, y / 16, 9) % 23 == 0 { 0 } else { 1 };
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
