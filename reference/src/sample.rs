//! One sample as the passes compose it: its colour ([`Color`]: the HDR value and its 8-bit
//! quantization) and what the layers and masks take from it ([`Sample`]).

use glam::DVec3;

/// `v` stored in an 8-bit unorm channel: clamped to [0, 1], `floor(v·255 + 0.5)` (NaN → 0).
#[inline]
pub fn quantize(v: f64) -> u8 {
    // `max` returns the other operand for NaN, so NaN → 0 (`clamp` would keep the NaN).
    #[allow(clippy::manual_clamp)]
    let v = v.max(0.0).min(1.0);
    let s = v * 255.0 + 0.5;
    // SAFETY: v is in [0, 1], so s is finite and in [0.5, 255.5], and its truncation (the
    // floor) is in 0..=255: representable in u8, as `to_int_unchecked` requires. (The checked
    // `as u8` re-tests the range on every channel of every sample.)
    unsafe { s.to_int_unchecked::<u8>() }
}

/// A sample's colour on both tracks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Color {
    /// Float-target colour.
    pub hdr: [f64; 3],
    /// 8-bit target colour.
    pub ldr: [u8; 3],
}

impl Color {
    /// An opaque draw (or the clear) of `rgb`.
    #[inline]
    pub fn opaque(rgb: [f64; 3]) -> Self {
        Self { hdr: rgb, ldr: rgb.map(quantize) }
    }

    /// `src.rgb·α + dst·(1 − α)` on both tracks (the 8-bit track with `src` and `α` clamped
    /// to [0, 1] and the stored destination).
    #[inline]
    pub fn blend(self, src: [f64; 3], alpha: f64) -> Self {
        let a = alpha.clamp(0.0, 1.0);
        let hdr = [0, 1, 2].map(|k| src[k] * alpha + self.hdr[k] * (1.0 - alpha));
        let ldr = [0, 1, 2].map(|k| quantize(src[k].clamp(0.0, 1.0) * a + self.ldr[k] as f64 / 255.0 * (1.0 - a)));
        Self { hdr, ldr }
    }

    /// `src` blended over this colour as `blend` says (the contract's [`Color::blend`], or a
    /// mistake's factors; the 8-bit target clamps the sum).
    pub fn blend_with(self, src: [f64; 3], alpha: f64, blend: scene::mutants::GlassBlend) -> Self {
        use scene::mutants::GlassBlend::*;
        let a = alpha.clamp(0.0, 1.0);
        let (s, d) = match blend {
            Over => return self.blend(src, alpha),
            Additive => return self.blend_additive(src, alpha),
            Premultiplied => ((1.0, 1.0), (1.0 - alpha, 1.0 - a)),
            FactorsSwapped => ((1.0 - alpha, 1.0 - a), (alpha, a)),
            Replace => ((1.0, 1.0), (0.0, 0.0)),
        };
        let hdr = [0, 1, 2].map(|k| src[k] * s.0 + self.hdr[k] * d.0);
        let ldr = [0, 1, 2].map(|k| quantize((src[k].clamp(0.0, 1.0) * s.1 + self.ldr[k] as f64 / 255.0 * d.1).min(1.0)));
        Self { hdr, ldr }
    }

    /// `src·α + dst`: additive blending, a mistake of the catalogue (`glass-blend-additive`;
    /// the 8-bit target clamps the sum).
    pub fn blend_additive(self, src: [f64; 3], alpha: f64) -> Self {
        let a = alpha.clamp(0.0, 1.0);
        let hdr = [0, 1, 2].map(|k| src[k] * alpha + self.hdr[k]);
        let ldr = [0, 1, 2].map(|k| quantize((src[k].clamp(0.0, 1.0) * a + self.ldr[k] as f64 / 255.0).min(1.0)));
        Self { hdr, ldr }
    }
}

/// One sample's result.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sample {
    pub(crate) color: Color,
    /// View depth of the final depth owner (0: none).
    pub(crate) depth: f64,
    pub(crate) normal: DVec3,
    /// Object index + 1 of the final depth owner.
    pub(crate) object: u32,
    /// Stencil bit + 1 of the last halo drawn.
    pub(crate) halo_last: u8,
    /// Object index + 1 of the last glass object composited.
    pub(crate) glass_last: u8,
    /// Bit k: halo k was drawn.
    pub(crate) halos_drawn: u8,
    /// The depth owner's specular term × specular map, brightest channel, 8-bit (0 where
    /// the owner is not lit or it is not asked for).
    pub(crate) specular: u8,
}
