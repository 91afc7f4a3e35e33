//! FLIP (NVIDIA's perceptual error, through `nv-flip`, the metric wgpu's own test suite uses):
//! the error map and its pooled statistics.

use crate::frame::Frame;
use serde::Serialize;

/// Pooled FLIP statistics (weighted percentiles as FLIP's own tool reports them).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct FlipStats {
    /// Mean.
    pub mean: f64,
    /// Weighted first quartile.
    pub q1: f64,
    /// Weighted median.
    pub median: f64,
    /// Weighted third quartile.
    pub q3: f64,
    /// Weighted 95th percentile.
    pub p95: f64,
    /// Weighted 99th percentile.
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

/// A FLIP error map: one value in [0, 1] per pixel.
pub struct FlipMap {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Values, rows top to bottom.
    pub values: Vec<f32>,
}

/// FLIP's default observer: 0.7 m from a 0.7 m wide monitor of 3840 pixels (67 pixels per degree).
pub const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

/// The FLIP map of `test` against `reference` (both taken as 8-bit display values).
pub fn flip_map(test: &Frame, reference: &Frame) -> FlipMap {
    let (w, h) = (test.width, test.height);
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &reference.to_rgb8());
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &test.to_rgb8());
    let map = nv_flip::flip(r, t, PIXELS_PER_DEGREE);
    FlipMap { width: w, height: h, values: map.to_vec() }
}

impl FlipMap {
    /// Statistics over the pixels where `region` is true (all without a region).
    pub fn stats(&self, region: Option<&[bool]>) -> FlipStats {
        let values: Vec<f32> = match region {
            None => self.values.clone(),
            Some(r) => self.values.iter().zip(r).filter(|(_, &k)| k).map(|(&v, _)| v).collect(),
        };
        if values.is_empty() {
            return FlipStats::default();
        }
        let img = nv_flip::FlipImageFloat::with_data(values.len() as u32, 1, &values);
        let pool = nv_flip::FlipPool::from_image(&img);
        // Mean and max exactly from the values (the pool's histogram floors its max at the
        // smallest positive f32); percentiles from the pool, as FLIP's tool reports them.
        let mean = values.iter().map(|&v| v as f64).sum::<f64>() / values.len() as f64;
        let max = values.iter().copied().fold(0f32, f32::max) as f64;
        FlipStats {
            mean,
            q1: pool.get_weighted_percentile(0.25),
            median: pool.get_weighted_percentile(0.5),
            q3: pool.get_weighted_percentile(0.75),
            p95: pool.get_weighted_percentile(0.95),
            p99: pool.get_weighted_percentile(0.99),
            max,
        }
    }

    /// The map in FLIP's magma colour map, RGB8.
    pub fn magma_rgb8(&self) -> Vec<u8> {
        let img = nv_flip::FlipImageFloat::with_data(self.width, self.height, &self.values);
        img.apply_color_lut(&nv_flip::magma_lut()).to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Format;

    fn frame(w: u32, h: u32, f: impl Fn(usize) -> [f32; 3]) -> Frame {
        Frame { width: w, height: h, rgb: (0..(w * h) as usize).map(f).collect(), format: Format::Png }
    }

    #[test]
    fn flip_identical_is_zero() {
        let a = frame(32, 32, |i| [(i % 7) as f32 / 7.0, 0.3, 0.9]);
        let m = flip_map(&a, &a);
        let s = m.stats(None);
        assert_eq!((s.mean, s.max), (0.0, 0.0));
    }

    #[test]
    fn flip_grows_with_difference() {
        let a = frame(32, 32, |_| [0.5; 3]);
        let small = frame(32, 32, |i| if i == 500 { [0.6, 0.5, 0.5] } else { [0.5; 3] });
        let big = frame(32, 32, |i| if i == 500 { [1.0, 0.0, 0.0] } else { [0.5; 3] });
        let (s, b) = (flip_map(&small, &a).stats(None), flip_map(&big, &a).stats(None));
        assert!(s.mean > 0.0 && b.mean > s.mean, "small {} big {}", s.mean, b.mean);
        assert!(b.max > s.max && b.max <= 1.0);
        let magma = flip_map(&big, &a).magma_rgb8();
        assert_eq!(magma.len(), 32 * 32 * 3);
    }
}
