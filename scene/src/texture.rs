//! Textures: RGBA8 images (PNG), their mip chains, and the sampler state both renderers follow
//! ([`Sampler`]: by default `Rgba8Unorm` with repeat addressing, linear filtering, linear
//! between mip levels; a material may name the original's `GL_LINEAR`, no mipmaps,
//! clamp-to-edge).
//!
//! The mip chain is built here, once, with a 2×2 box filter rounded to nearest, and uploaded
//! as is by the realtime renderer: both renderers then filter the very same texels. (The
//! original program lets the driver build its ground's chain with `glGenerateMipmap`, whose
//! filter is the driver's choice: the contract takes this box chain in its place, see
//! `docs/frame-contract.md`.)

use std::path::Path;

/// An RGBA8 image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width · height · 4` bytes.
    pub rgba: Vec<u8>,
}

/// Why an image could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// Decoding failed (or the file is missing).
    #[error("cannot load image: {0}")]
    Decode(String),
    /// Zero-sized image.
    #[error("image has zero size")]
    Empty,
}

impl Image {
    /// A `w × h` image filled with one colour.
    pub fn solid(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        Self { width, height, rgba: rgba.repeat((width * height) as usize) }
    }

    /// Loads a PNG (any colour type; grey becomes r = g = b, missing alpha becomes 255).
    pub fn load_png(path: &Path) -> Result<Self, TextureError> {
        let img = image::open(path).map_err(|e| TextureError::Decode(e.to_string()))?;
        let img = img.to_rgba8();
        if img.width() == 0 || img.height() == 0 {
            return Err(TextureError::Empty);
        }
        Ok(Self { width: img.width(), height: img.height(), rgba: img.into_raw() })
    }

    /// Texel at `(x, y)`.
    pub fn texel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2], self.rgba[i + 3]]
    }

    /// The next mip level: `max(1, size / 2)` per axis, each texel the rounded mean of the 2×2
    /// block above it (clamped at the edge for odd sizes).
    pub fn downsample(&self) -> Image {
        self.downsample_adding(2)
    }

    /// [`Image::downsample`] with the mean of each 2×2 block taken as `(sum + add) / 4`: 2 rounds
    /// to the nearest, 0 rounds down, 3 rounds up (the bounds of a driver's rounding).
    pub fn downsample_adding(&self, add: u32) -> Image {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut rgba = Vec::with_capacity((w * h * 4) as usize);
        for y in 0..h {
            for x in 0..w {
                let xs = [(2 * x).min(self.width - 1), (2 * x + 1).min(self.width - 1)];
                let ys = [(2 * y).min(self.height - 1), (2 * y + 1).min(self.height - 1)];
                for c in 0..4 {
                    let sum: u32 = ys
                        .iter()
                        .flat_map(|&yy| xs.iter().map(move |&xx| (xx, yy)))
                        .map(|(xx, yy)| self.texel(xx, yy)[c] as u32)
                        .sum();
                    rgba.push(((sum + add) / 4) as u8);
                }
            }
        }
        Image { width: w, height: h, rgba }
    }
}

/// How texels are filtered within a level (OpenGL's `GL_LINEAR` / `GL_NEAREST`, for both
/// minification and magnification).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Filter {
    /// Bilinear: the four nearest texels weighted by the sample's position between their centres.
    #[default]
    Linear,
    /// The texel the sample falls in.
    Nearest,
}

/// How mip levels are used: not at all (`GL_LINEAR` as the minification filter: level 0 only),
/// the nearest level (`GL_*_MIPMAP_NEAREST`), or the two nearest blended
/// (`GL_*_MIPMAP_LINEAR`, trilinear).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mipmaps {
    /// Level 0 only, whatever the footprint (no derivatives needed).
    None,
    /// The level nearest to the level of detail.
    Nearest,
    /// The two levels around the level of detail, blended by its fraction.
    #[default]
    Linear,
}

/// Addressing outside `[0, 1]` (both axes alike).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Wrap {
    /// `GL_REPEAT`: the texture tiles.
    #[default]
    Repeat,
    /// `GL_CLAMP_TO_EDGE`: texel indices clamped to the edge texels.
    ClampToEdge,
}

/// A texture's sampler state, as an OpenGL texture object carries it (`glTexParameter`):
/// filter, mipmaps and addressing. The default is the contract's (repeat, linear, linear
/// mipmaps); [`Sampler::ORIGINAL`] is what the original program sets on every texture it does
/// not mipmap (`GL_LINEAR`, no mipmaps, `GL_CLAMP_TO_EDGE`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sampler {
    /// Filter within a level.
    pub filter: Filter,
    /// Use of the mip chain.
    pub mipmaps: Mipmaps,
    /// Addressing.
    pub wrap: Wrap,
}

impl Sampler {
    /// The original program's state for its lightmaps, rock, monkeys, glass and sky:
    /// `GL_LINEAR` both ways, no mipmaps, `GL_CLAMP_TO_EDGE`.
    pub const ORIGINAL: Sampler = Sampler { filter: Filter::Linear, mipmaps: Mipmaps::None, wrap: Wrap::ClampToEdge };

    /// Whether a lookup needs a level of detail (and so the quad's derivatives).
    pub fn uses_lod(self) -> bool {
        self.mipmaps != Mipmaps::None
    }

    /// A short label: `linear, linear mipmaps, repeat`.
    pub fn label(self) -> String {
        let f = match self.filter {
            Filter::Linear => "linear",
            Filter::Nearest => "nearest",
        };
        let m = match self.mipmaps {
            Mipmaps::None => "no mipmaps",
            Mipmaps::Nearest => "nearest mipmap",
            Mipmaps::Linear => "linear mipmaps",
        };
        let w = match self.wrap {
            Wrap::Repeat => "repeat",
            Wrap::ClampToEdge => "clamp to edge",
        };
        format!("{f}, {m}, {w}")
    }
}

/// A texture: its full mip chain, level 0 first, down to 1×1, and its sampler state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    /// Where it came from (file name or generator name), for reports.
    pub name: String,
    /// Mip levels.
    pub levels: Vec<Image>,
    /// The file it was loaded from (`None` for one built in code), so that a scene can be
    /// written back ([`crate::file::to_toml`]).
    pub source: Option<std::path::PathBuf>,
    /// How it is sampled (the material's `sampler`; default the contract's).
    pub sampler: Sampler,
}

impl Texture {
    /// Builds the mip chain of `base`.
    pub fn new(name: impl Into<String>, base: Image) -> Self {
        let mut levels = vec![base];
        while levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
            let next = levels.last().expect("non-empty").downsample();
            levels.push(next);
        }
        Self { name: name.into(), levels, source: None, sampler: Sampler::default() }
    }

    /// Loads a PNG and builds its mip chain.
    pub fn load(path: &Path) -> Result<Self, TextureError> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        Ok(Self { source: Some(path.to_path_buf()), ..Self::new(name, Image::load_png(path)?) })
    }

    /// The same texture with sampler state `sampler`.
    pub fn with_sampler(self, sampler: Sampler) -> Self {
        Self { sampler, ..self }
    }

    /// Level 0 size.
    pub fn size(&self) -> (u32, u32) {
        (self.levels[0].width, self.levels[0].height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mip_chain_halves_to_one_texel() {
        let t = Texture::new("t", Image::solid(8, 2, [10, 20, 30, 40]));
        let sizes: Vec<_> = t.levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(8, 2), (4, 1), (2, 1), (1, 1)]);
        assert!(t.levels.iter().all(|l| l.texel(0, 0) == [10, 20, 30, 40]));
    }

    #[test]
    fn downsample_rounds_the_box_mean() {
        let img = Image { width: 2, height: 2, rgba: vec![0, 0, 0, 255, 1, 0, 0, 255, 0, 0, 0, 255, 2, 255, 0, 255] };
        // (0 + 1 + 0 + 2) / 4 = 0.75 → 1; (0 + 0 + 0 + 255) / 4 = 63.75 → 64.
        assert_eq!(img.downsample().texel(0, 0), [1, 64, 0, 255]);
    }

    #[test]
    fn png_missing_file_is_an_error() {
        assert!(Texture::load(Path::new("/nonexistent/x.png")).is_err());
    }
}
