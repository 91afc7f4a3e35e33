//! Frames as the compare crate reads them: PNG (8-bit, values /255, no sRGB decoding — the
//! targets store values as computed) or EXR (f32), RGB in [0, 1] for LDR, unbounded for HDR.

use std::path::Path;

/// Where a frame came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Format {
    /// 8-bit PNG.
    Png,
    /// Floating-point EXR.
    Exr,
}

/// An RGB frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Pixels, rows top to bottom.
    pub rgb: Vec<[f32; 3]>,
    /// Source format.
    pub format: Format,
}

/// Why frames cannot be compared.
#[derive(Debug, thiserror::Error)]
pub enum FrameError {
    /// Unreadable or undecodable.
    #[error("{path}: {message}")]
    Read {
        /// File.
        path: String,
        /// Cause.
        message: String,
    },
    /// Different sizes.
    #[error("size mismatch: {a} is {aw}x{ah}, {b} is {bw}x{bh}")]
    Size {
        /// First name.
        a: String,
        /// First width.
        aw: u32,
        /// First height.
        ah: u32,
        /// Second name.
        b: String,
        /// Second width.
        bw: u32,
        /// Second height.
        bh: u32,
    },
    /// One is PNG, the other EXR.
    #[error("format mismatch: {a} is {af:?}, {b} is {bf:?} (compare PNG with PNG, EXR with EXR)")]
    Format {
        /// First name.
        a: String,
        /// Its format.
        af: Format,
        /// Second name.
        b: String,
        /// Its format.
        bf: Format,
    },
}

impl Frame {
    /// From an RGBA8 image (alpha ignored).
    pub fn from_image(img: &scene::Image) -> Self {
        let rgb = img.rgba.chunks_exact(4).map(|p| [p[0] as f32 / 255.0, p[1] as f32 / 255.0, p[2] as f32 / 255.0]).collect();
        Self { width: img.width, height: img.height, rgb, format: Format::Png }
    }

    /// From f32 RGBA pixels (an HDR readback).
    pub fn from_hdr(width: u32, height: u32, rgba: &[[f32; 4]]) -> Self {
        Self { width, height, rgb: rgba.iter().map(|p| [p[0], p[1], p[2]]).collect(), format: Format::Exr }
    }

    /// Loads a PNG or EXR by extension (`.exr` is EXR, anything else is decoded as an image).
    pub fn load(path: &Path) -> Result<Self, FrameError> {
        let err = |m: String| FrameError::Read { path: path.display().to_string(), message: m };
        let is_exr = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        if is_exr {
            use exr::prelude::*;
            let img = read_first_rgba_layer_from_file(
                path,
                |res, _| (res.width(), res.height(), vec![[0f32; 3]; res.width() * res.height()]),
                |(w, _, px), pos, (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y() * *w + pos.x()] = [r, g, b],
            )
            .map_err(|e| err(e.to_string()))?;
            let (w, h, rgb) = img.layer_data.channel_data.pixels;
            return Ok(Self { width: w as u32, height: h as u32, rgb, format: Format::Exr });
        }
        let img = scene::Image::load_png(path).map_err(|e| err(e.to_string()))?;
        Ok(Self::from_image(&img))
    }

    /// Checks that `self` and `other` can be compared.
    pub fn check_comparable(&self, a: &str, other: &Frame, b: &str) -> Result<(), FrameError> {
        if self.format != other.format {
            return Err(FrameError::Format { a: a.into(), af: self.format, b: b.into(), bf: other.format });
        }
        if (self.width, self.height) != (other.width, other.height) {
            return Err(FrameError::Size { a: a.into(), aw: self.width, ah: self.height, b: b.into(), bw: other.width, bh: other.height });
        }
        Ok(())
    }

    /// 8-bit RGB bytes (clamped, rounded), as FLIP and the PNG maps take them.
    pub fn to_rgb8(&self) -> Vec<u8> {
        self.rgb.iter().flat_map(|&p| rgb8(p)).collect()
    }

    /// [`Frame::to_rgb8`] a pixel at a time.
    pub fn rgb8_pixels(&self) -> Vec<[u8; 3]> {
        self.rgb.iter().map(|&p| rgb8(p)).collect()
    }
}

/// A pixel as 8-bit RGB (clamped, rounded): what [`Frame::to_rgb8`] gives for it.
#[inline]
pub fn rgb8(p: [f32; 3]) -> [u8; 3] {
    p.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
}
