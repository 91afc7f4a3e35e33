//! Writing images to files, the one writer of the workspace: colour as RGB8 PNG (alpha
//! dropped), masks and other RGBA8 images as RGBA8 PNG, HDR pixels as f32 OpenEXR (RGBA or
//! RGB). The realtime renderer, the reference's binary and `compare` all write through here, so
//! one scene's frames are encoded the same way whoever drew them.

use std::path::Path;

use crate::Image;

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// PNG encoding or the file itself.
    #[error(transparent)]
    Png(#[from] image::ImageError),
    /// EXR encoding or the file itself.
    #[error(transparent)]
    Exr(#[from] exr::error::Error),
}

/// Writes RGB8 bytes (`width × height × 3`, rows top to bottom) as a PNG.
pub fn write_rgb8_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), WriteError> {
    Ok(image::save_buffer_with_format(path, rgb, width, height, image::ExtendedColorType::Rgb8, image::ImageFormat::Png)?)
}

/// Writes the colour of `image` as an RGB8 PNG (alpha dropped).
pub fn write_color_png(path: &Path, image: &Image) -> Result<(), WriteError> {
    let rgb: Vec<u8> = image.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    write_rgb8_png(path, image.width, image.height, &rgb)
}

/// Writes `image` (e.g. a mask target) as an RGBA8 PNG.
pub fn write_rgba_png(path: &Path, image: &Image) -> Result<(), WriteError> {
    Ok(image::save_buffer_with_format(path, &image.rgba, image.width, image.height, image::ExtendedColorType::Rgba8, image::ImageFormat::Png)?)
}

/// Writes f32 RGBA pixels (row-major, `width × height`) as an OpenEXR file.
pub fn write_exr(path: &Path, width: u32, height: u32, pixels: &[[f32; 4]]) -> Result<(), WriteError> {
    let w = width as usize;
    exr::prelude::write_rgba_file(path, w, height as usize, |x, y| {
        let p = pixels[y * w + x];
        (p[0], p[1], p[2], p[3])
    })?;
    Ok(())
}

/// Writes f32 RGB pixels (row-major, `width × height`) as an OpenEXR file.
pub fn write_rgb_exr(path: &Path, width: u32, height: u32, pixels: &[[f32; 3]]) -> Result<(), WriteError> {
    let w = width as usize;
    exr::prelude::write_rgb_file(path, w, height as usize, |x, y| {
        let p = pixels[y * w + x];
        (p[0], p[1], p[2])
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_and_exr_round_trip() {
        let dir = std::env::temp_dir().join(format!("scene-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let img = Image { width: 2, height: 1, rgba: vec![10, 20, 30, 40, 50, 60, 70, 80] };
        write_color_png(&dir.join("c.png"), &img).unwrap();
        write_rgba_png(&dir.join("m.png"), &img).unwrap();
        let c = image::open(dir.join("c.png")).unwrap();
        assert_eq!(c.color(), image::ColorType::Rgb8);
        assert_eq!(c.into_rgb8().into_raw(), [10, 20, 30, 50, 60, 70]);
        assert_eq!(image::open(dir.join("m.png")).unwrap().into_rgba8().into_raw(), img.rgba);
        write_exr(&dir.join("f.exr"), 2, 1, &[[0.5, 2.0, -1.0, 1.0], [0.0, 0.25, 8.0, 1.0]]).unwrap();
        write_rgb_exr(&dir.join("g.exr"), 2, 1, &[[0.5, 2.0, -1.0], [0.0, 0.25, 8.0]]).unwrap();
        assert!(write_color_png(&dir.join("no/such/dir.png"), &img).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
