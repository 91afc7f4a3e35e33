//! Writing frames to files: colour as RGB8 PNG, masks as RGBA8 PNG, the HDR copy as an f32
//! RGBA OpenEXR file.

use std::path::Path;

use scene::Image;

/// Writes the colour frame as an RGB8 PNG (alpha dropped).
pub fn write_color_png(path: &Path, image: &Image) -> Result<(), image::ImageError> {
    let rgb: Vec<u8> = image.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    image::save_buffer_with_format(path, &rgb, image.width, image.height, image::ExtendedColorType::Rgb8, image::ImageFormat::Png)
}

/// Writes an image (e.g. the mask target) as an RGBA8 PNG.
pub fn write_rgba_png(path: &Path, image: &Image) -> Result<(), image::ImageError> {
    image::save_buffer_with_format(path, &image.rgba, image.width, image.height, image::ExtendedColorType::Rgba8, image::ImageFormat::Png)
}

/// Writes f32 RGBA pixels (row-major, `width × height`) as an OpenEXR file.
pub fn write_exr(path: &Path, width: u32, height: u32, pixels: &[[f32; 4]]) -> Result<(), exr::error::Error> {
    let w = width as usize;
    exr::prelude::write_rgba_file(path, w, height as usize, |x, y| {
        let p = pixels[y * w + x];
        (p[0], p[1], p[2], p[3])
    })
}
