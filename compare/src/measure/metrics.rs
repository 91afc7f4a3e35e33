//! Pixel metrics between a test frame and a reference frame: per channel max absolute error
//! with its pixel, mean absolute error, RMSE, PSNR and the share of pixels over a tolerance,
//! over the whole frame or a region.

use crate::measure::frame::Frame;
use serde::Serialize;

/// Whether pixel `i` of two RGBA8 images moves by more than one 8-bit step on a colour channel
/// (more than a driver's rounding: what "a mistake shows" counts, `compare::explain::SHOWS`).
pub fn moves(a: &[u8], b: &[u8], i: usize) -> bool {
    (0..3).any(|c| a[4 * i + c].abs_diff(b[4 * i + c]) > 1)
}

/// The share of the pixels of two RGBA8 images of one size that [`moves`] counts.
pub fn moved_share(a: &[u8], b: &[u8]) -> f64 {
    let n = a.len() / 4;
    (0..n).filter(|&i| moves(a, b, i)).count() as f64 / n.max(1) as f64
}

/// One channel's statistics.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct ChannelStats {
    /// Largest absolute error.
    pub max_abs: f64,
    /// Where it is (x, y); the first such pixel in row order.
    pub max_at: [u32; 2],
    /// Mean absolute error.
    pub mean_abs: f64,
    /// Root mean squared error.
    pub rmse: f64,
}

/// Metrics over a set of pixels.
#[derive(Clone, Debug, PartialEq, Serialize, Default)]
pub struct Metrics {
    /// Pixels counted.
    pub pixels: u64,
    /// R, G, B.
    pub channels: [ChannelStats; 3],
    /// Mean absolute error over all channels.
    pub mean_abs: f64,
    /// RMSE over all channels.
    pub rmse: f64,
    /// PSNR in dB for a peak of 1; `None` (infinite) when the frames are identical.
    pub psnr: Option<f64>,
    /// Tolerance used for `over_tolerance`.
    pub tolerance: f64,
    /// Share of pixels (0..1) with some channel's error above the tolerance.
    pub over_tolerance: f64,
    /// Their count.
    pub over_tolerance_pixels: u64,
    /// Pixels with any difference at all (what the exact debug views are gated on).
    pub differing_pixels: u64,
}

/// Errors at or below `tolerance + TOLERANCE_SLACK` are within tolerance (8-bit steps are not
/// exact in f32).
pub const TOLERANCE_SLACK: f64 = 1e-6;

/// Default tolerance: one 8-bit step.
pub const DEFAULT_TOLERANCE: f64 = 1.0 / 255.0;

/// Metrics of `test` against `reference` over the pixels where `region` is true (all pixels
/// without a region). Frames must be the same size.
pub fn compute(test: &Frame, reference: &Frame, region: Option<&[bool]>, tolerance: f64) -> Metrics {
    assert_eq!(test.rgb.len(), reference.rgb.len(), "frames of different sizes");
    let w = test.width as usize;
    let mut m = Metrics { tolerance, ..Default::default() };
    let mut sum = [0f64; 3];
    let mut sum2 = [0f64; 3];
    for (i, (a, b)) in test.rgb.iter().zip(&reference.rgb).enumerate() {
        if let Some(r) = region {
            if !r[i] {
                continue;
            }
        }
        m.pixels += 1;
        let mut over = false;
        m.differing_pixels += (a != b) as u64;
        for c in 0..3 {
            let d = (a[c] as f64 - b[c] as f64).abs();
            sum[c] += d;
            sum2[c] += d * d;
            let ch = &mut m.channels[c];
            if d > ch.max_abs {
                ch.max_abs = d;
                ch.max_at = [(i % w) as u32, (i / w) as u32];
            }
            over |= d > tolerance + TOLERANCE_SLACK;
        }
        m.over_tolerance_pixels += over as u64;
    }
    if m.pixels == 0 {
        m.psnr = None;
        return m;
    }
    let n = m.pixels as f64;
    for c in 0..3 {
        m.channels[c].mean_abs = sum[c] / n;
        m.channels[c].rmse = (sum2[c] / n).sqrt();
    }
    m.mean_abs = sum.iter().sum::<f64>() / (3.0 * n);
    let mse = sum2.iter().sum::<f64>() / (3.0 * n);
    m.rmse = mse.sqrt();
    m.psnr = (mse > 0.0).then(|| -10.0 * mse.log10());
    m.over_tolerance = m.over_tolerance_pixels as f64 / n;
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::frame::Format;

    fn frame(w: u32, h: u32, f: impl Fn(usize) -> [f32; 3]) -> Frame {
        Frame { width: w, height: h, rgb: (0..(w * h) as usize).map(f).collect(), format: Format::Png }
    }

    #[test]
    fn metrics_identical_are_zero_and_psnr_infinite() {
        let a = frame(8, 4, |i| [i as f32 / 32.0, 0.5, 0.25]);
        let m = compute(&a, &a, None, DEFAULT_TOLERANCE);
        assert_eq!((m.mean_abs, m.rmse, m.over_tolerance, m.psnr), (0.0, 0.0, 0.0, None));
        assert_eq!((m.pixels, m.differing_pixels), (32, 0));
        let mut b = a.clone();
        b.rgb[5][1] += 1.0 / 255.0;
        assert_eq!(compute(&a, &b, None, DEFAULT_TOLERANCE).differing_pixels, 1);
    }

    #[test]
    fn metrics_one_pixel_off_exact_values() {
        let a = frame(10, 10, |_| [0.5; 3]);
        let mut b = a.clone();
        b.rgb[23] = [0.5, 0.5 + 0.1, 0.5];
        let m = compute(&b, &a, None, DEFAULT_TOLERANCE);
        let d = (0.6f32 as f64) - 0.5;
        assert!((m.channels[1].max_abs - d).abs() < 1e-12, "{} vs {d}", m.channels[1].max_abs);
        assert_eq!(m.channels[1].max_at, [3, 2]);
        assert_eq!(m.channels[0].max_abs, 0.0);
        assert!((m.channels[1].mean_abs - d / 100.0).abs() < 1e-12);
        assert!((m.mean_abs - d / 300.0).abs() < 1e-12);
        assert!((m.rmse - (d * d / 300.0).sqrt()).abs() < 1e-12);
        let psnr = -10.0 * (d * d / 300.0).log10();
        assert!((m.psnr.unwrap() - psnr).abs() < 1e-9);
        assert_eq!((m.over_tolerance_pixels, m.over_tolerance), (1, 0.01));
    }

    #[test]
    fn metrics_tolerance_counts_one_step_as_within() {
        let a = frame(2, 1, |_| [100.0 / 255.0; 3]);
        let b = frame(2, 1, |i| [(100.0 + 1.0 + i as f32) / 255.0; 3]);
        let m = compute(&b, &a, None, DEFAULT_TOLERANCE);
        assert_eq!(m.over_tolerance_pixels, 1, "one step is within, two steps are over");
    }

    #[test]
    fn metrics_region_restricts_pixels() {
        let a = frame(4, 1, |_| [0.0; 3]);
        let b = frame(4, 1, |i| if i == 0 { [1.0; 3] } else { [0.0; 3] });
        let region = [false, true, true, true];
        let m = compute(&b, &a, Some(&region), DEFAULT_TOLERANCE);
        assert_eq!((m.pixels, m.mean_abs), (3, 0.0));
        let empty = compute(&b, &a, Some(&[false; 4]), DEFAULT_TOLERANCE);
        assert_eq!((empty.pixels, empty.psnr), (0, None));
    }
}
