//! FLIP (NVIDIA's perceptual error, through `nv-flip`, the metric wgpu's own test suite uses):
//! the error map and its pooled statistics.

use crate::measure::frame::Frame;
use serde::Serialize;

/// Pooled FLIP statistics of a region, computed exactly from its per-pixel FLIP values.
///
/// `q1`, `median`, `q3`, `p95` and `p99` are the plain percentiles of the region's pixels, by
/// the nearest-rank rule: with the n values sorted ascending, the p-percentile is the
/// ⌈p·n⌉-th smallest (no interpolation: always one of the map's values). So the median is the
/// FLIP value of the middle pixel, and a frame that is exact on most of its pixels has median 0
/// whatever its few large errors (those show in p99, the max and the mean). FLIP's own tool also
/// prints "weighted" quartiles, where each pixel weighs its own value; those describe where the
/// error lies, not the typical pixel, and are not reported here.
///
/// Found by selection (`select_nth_unstable`, expected O(n)), not from nv-flip's histogram
/// (whose 100 buckets gave identical frames a median of 0.005). Every statistic of an empty
/// region is 0, and of identical frames exactly 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct FlipStats {
    /// Mean of the values.
    pub mean: f64,
    /// 25th percentile (nearest rank).
    pub q1: f64,
    /// 50th percentile (nearest rank).
    pub median: f64,
    /// 75th percentile (nearest rank).
    pub q3: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Maximum of the values.
    pub max: f64,
}

/// A FLIP error map: one value in [0, 1] per pixel.
#[derive(Clone, Debug, PartialEq)]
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

/// The FLIP map of `test` against `reference` (both taken as 8-bit display values): nv-flip's
/// map of the whole frame, computed only around the pixels where they differ and there in
/// parallel ([`flip_map_rgb8`]), bit for bit nv-flip's single call over the whole frame
/// (tested).
pub fn flip_map(test: &Frame, reference: &Frame) -> FlipMap {
    flip_map_rgb8(&test.rgb8_pixels(), &reference.rgb8_pixels(), test.width, test.height)
}

/// nv-flip's map of the whole frame in one call: what [`flip_map`] equals, at the cost of
/// every pixel (the cost the benches compare against).
pub fn flip_map_whole(test: &Frame, reference: &Frame) -> FlipMap {
    let (w, h) = (test.width, test.height);
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &reference.to_rgb8());
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &test.to_rgb8());
    let map = nv_flip::flip(r, t, PIXELS_PER_DEGREE);
    FlipMap { width: w, height: h, values: map.to_vec() }
}

impl FlipMap {
    /// Statistics over the pixels where `region` is true (all without a region); see
    /// [`FlipStats`] for their definitions. An empty region gives 0 for every statistic.
    pub fn stats(&self, region: Option<&[bool]>) -> FlipStats {
        let mut values: Vec<f32> = match region {
            None => self.values.clone(),
            Some(r) => self.values.iter().zip(r).filter(|(_, &k)| k).map(|(&v, _)| v).collect(),
        };
        stats_of(&mut values)
    }

    /// The mean over the pixels where `region` is true (all without a region; 0 for an empty
    /// region): [`FlipStats::mean`] without the percentiles' selections.
    pub fn mean(&self, region: Option<&[bool]>) -> f64 {
        let (sum, n) = match region {
            None => (self.values.iter().map(|&v| v as f64).sum::<f64>(), self.values.len()),
            Some(r) => self.values.iter().zip(r).filter(|(_, &k)| k).fold((0.0, 0), |(s, n), (&v, _)| (s + v as f64, n + 1)),
        };
        if n == 0 {
            0.0
        } else {
            sum / n as f64
        }
    }

    /// The map in FLIP's magma colour map, RGB8.
    pub fn magma_rgb8(&self) -> Vec<u8> {
        let img = nv_flip::FlipImageFloat::with_data(self.width, self.height, &self.values);
        img.apply_color_lut(&nv_flip::magma_lut()).to_vec()
    }
}

/// How far a pixel's FLIP value reaches: nv-flip's spatial (contrast sensitivity) filter and its
/// feature (edge and point) filter, both separable with clamp-to-edge sampling, have radii of
/// `⌈3·√(max b / 2π²)·ppd⌉` and `⌈3·½·0.082·ppd⌉` pixels (10 and 9 at 67 pixels per degree);
/// everything after them is per pixel. So a pixel's value depends only on the pixels within
/// this many of it (Chebyshev distance), with a margin of 2 (the tests fail at 8).
pub const FLIP_REACH: u32 = 12;

/// Side of the tiles [`flip_map_changed`] recomputes (and `compare explain` keeps statistics of).
pub const TILE: u32 = 16;

/// The FLIP map of `test` against `reference` (8-bit RGB pixels, rows top to bottom, `w × h`):
/// 0 wherever the two agree on every pixel within [`FLIP_REACH`] (FLIP of identical
/// neighbourhoods is exactly 0), the tiles around their differences computed on crops
/// ([`recompute_tiles`], in parallel, large ones cut into strips). Bit for bit [`flip_map`] of
/// the same pixels (tested).
pub fn flip_map_rgb8(test: &[[u8; 3]], reference: &[[u8; 3]], w: u32, h: u32) -> FlipMap {
    let mut map = FlipMap { width: w, height: h, values: vec![0.0; (w * h) as usize] };
    let dirty = dirty_tiles(w, h, |i| test[i] != reference[i]);
    recompute_tiles(&mut map, test, reference, &dirty);
    map
}

/// Per tile of `w × h` (row-major, [`TILE`] pixels a side), whether it lies within
/// [`FLIP_REACH`] of a pixel `i` (row-major index) where `changed(i)` holds: the tiles whose
/// FLIP values a change there can reach.
pub fn dirty_tiles(w: u32, h: u32, changed: impl Fn(usize) -> bool) -> Vec<bool> {
    let (tw, th) = (w.div_ceil(TILE), h.div_ceil(TILE));
    let mut dirty = vec![false; (tw * th) as usize];
    for y in 0..h {
        let row = (y * w) as usize;
        let mut x = 0;
        while x < w {
            if !changed(row + x as usize) {
                x += 1;
                continue;
            }
            // A run of changed pixels marks the same tiles as its two ends.
            let x_start = x;
            while x < w && changed(row + x as usize) {
                x += 1;
            }
            let (x0, x1) = (x_start.saturating_sub(FLIP_REACH) / TILE, (x - 1 + FLIP_REACH).min(w - 1) / TILE);
            let (y0, y1) = (y.saturating_sub(FLIP_REACH) / TILE, (y + FLIP_REACH).min(h - 1) / TILE);
            for ty in y0..=y1 {
                for tx in x0..=x1 {
                    dirty[(ty * tw + tx) as usize] = true;
                }
            }
        }
    }
    dirty
}

/// Rectangles of tiles `[tx0, tx1) × [ty0, ty1)` covering the `dirty` tiles (of a `tw`-wide
/// grid): the bounding box of each 8-connected group, large boxes cut into strips of at most
/// `max_rows` tile rows (so that two cores share one large change).
fn tile_boxes(dirty: &[bool], tw: u32, max_rows: u32) -> Vec<[u32; 4]> {
    let th = dirty.len() as u32 / tw.max(1);
    let mut seen = vec![false; dirty.len()];
    let mut boxes = vec![];
    for start in 0..dirty.len() {
        if !dirty[start] || seen[start] {
            continue;
        }
        let (mut bx, mut stack) = ([u32::MAX, u32::MAX, 0, 0], vec![start]);
        seen[start] = true;
        while let Some(i) = stack.pop() {
            let (x, y) = (i as u32 % tw, i as u32 / tw);
            bx = [bx[0].min(x), bx[1].min(y), bx[2].max(x + 1), bx[3].max(y + 1)];
            for ny in y.saturating_sub(1)..(y + 2).min(th) {
                for nx in x.saturating_sub(1)..(x + 2).min(tw) {
                    let j = (ny * tw + nx) as usize;
                    if dirty[j] && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        let [x0, y0, x1, y1] = bx;
        let mut y = y0;
        while y < y1 {
            let rows = (y1 - y).div_ceil((y1 - y).div_ceil(max_rows.max(1)));
            boxes.push([x0, y, x1, y + rows]);
            y += rows;
        }
    }
    boxes
}

/// Recomputes `map` (FLIP of `test` against `reference`, 8-bit RGB, the map's size) over the
/// `dirty` tiles: each box of [`tile_boxes`] on a crop reaching [`FLIP_REACH`] beyond it (so the
/// crop's own edges, where nv-flip clamps, are too far to matter, and where a crop meets the
/// frame's edge it clamps there as the whole frame does), the boxes in parallel. Every value
/// written is the whole frame's, bit for bit.
pub fn recompute_tiles(map: &mut FlipMap, test: &[[u8; 3]], reference: &[[u8; 3]], dirty: &[bool]) {
    use rayon::prelude::*;
    let (w, h) = (map.width, map.height);
    let tw = w.div_ceil(TILE);
    let max_rows = (h.div_ceil(TILE) / rayon::current_num_threads() as u32).max(4);
    let crops: Vec<([u32; 4], [u32; 3], Vec<f32>)> = tile_boxes(dirty, tw, max_rows)
        .into_par_iter()
        .map(|[tx0, ty0, tx1, ty1]| {
            let (rx0, rx1, ry0, ry1) = (tx0 * TILE, (tx1 * TILE).min(w), ty0 * TILE, (ty1 * TILE).min(h));
            let (cx0, cx1) = (rx0.saturating_sub(FLIP_REACH), (rx1 + FLIP_REACH).min(w));
            let (cy0, cy1) = (ry0.saturating_sub(FLIP_REACH), (ry1 + FLIP_REACH).min(h));
            let crop = |f: &[[u8; 3]]| -> Vec<u8> { (cy0..cy1).flat_map(|y| f[(y * w + cx0) as usize..(y * w + cx1) as usize].iter().flatten().copied()).collect() };
            let cw = cx1 - cx0;
            let r = nv_flip::FlipImageRgb8::with_data(cw, cy1 - cy0, &crop(reference));
            let t = nv_flip::FlipImageRgb8::with_data(cw, cy1 - cy0, &crop(test));
            let values = nv_flip::flip(r, t, PIXELS_PER_DEGREE).to_vec();
            ([rx0, ry0, rx1, ry1], [cx0, cy0, cw], values)
        })
        .collect();
    for ([rx0, ry0, rx1, ry1], [cx0, cy0, cw], values) in crops {
        for y in ry0..ry1 {
            let from = ((y - cy0) * cw + (rx0 - cx0)) as usize;
            let to = (y * w + rx0) as usize;
            map.values[to..to + (rx1 - rx0) as usize].copy_from_slice(&values[from..from + (rx1 - rx0) as usize]);
        }
    }
}

/// The FLIP map of `test` against `reference`, from `base`, the map of `base_test` against
/// `base_reference`, recomputing only where it can differ: around the pixels whose 8-bit values
/// differ between `(test, reference)` and `(base_test, base_reference)` ([`dirty_tiles`],
/// [`recompute_tiles`]); the rest is `base`'s. Bit for bit the whole frame's [`flip_map`]
/// (tested).
pub fn flip_map_changed(test: &Frame, reference: &Frame, base: &FlipMap, base_test: &Frame, base_reference: &Frame) -> FlipMap {
    let (w, h) = (test.width, test.height);
    debug_assert!([reference.width, base_test.width, base_reference.width, base.width] == [w; 4]);
    let (t8, r8, bt8, br8) = (test.rgb8_pixels(), reference.rgb8_pixels(), base_test.rgb8_pixels(), base_reference.rgb8_pixels());
    let dirty = dirty_tiles(w, h, |i| t8[i] != bt8[i] || r8[i] != br8[i]);
    let mut out = FlipMap { width: w, height: h, values: base.values.clone() };
    recompute_tiles(&mut out, &t8, &r8, &dirty);
    out
}

/// [`FlipStats`] of `values` (FLIP values, ≥ 0), which it reorders.
fn stats_of(values: &mut [f32]) -> FlipStats {
    if values.is_empty() {
        return FlipStats::default();
    }
    let total: f64 = values.iter().map(|&v| v as f64).sum();
    let mean = total / values.len() as f64;
    let max = values.iter().copied().fold(0f32, f32::max);
    let [q1, median, q3, p95, p99] = percentiles(values, [0.25, 0.5, 0.75, 0.95, 0.99]).map(f64::from);
    FlipStats { mean, q1, median, q3, p95, p99, max: max as f64 }
}

/// The nearest-rank `qs`-percentiles (ascending) of `values` (not empty): for each q the
/// ⌈q·n⌉-th smallest value. Each selection leaves every smaller-ranked value before its rank,
/// so the next (larger) q selects only from there. Reorders `values`.
fn percentiles<const N: usize>(values: &mut [f32], qs: [f64; N]) -> [f32; N] {
    debug_assert!(qs.windows(2).all(|w| w[0] <= w[1]), "ascending percentiles");
    let n = values.len();
    let mut start = 0;
    qs.map(|q| {
        // ⌈q·n⌉ as a 0-based index; the tolerance keeps 0.95 · 100 at rank 95, not 96.
        let rank = ((q * n as f64 - 1e-9).ceil() as usize).clamp(1, n) - 1;
        let (_, v, _) = values[start..].select_nth_unstable_by(rank - start, f32::total_cmp);
        start = rank;
        *v
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::frame::Format;

    /// A busy frame (every pixel its own colour), and `base` changed in small patches: at a
    /// corner, on an edge, in the middle, and one pixel; the incremental map equals the whole
    /// frame's bit for bit, and so does it with nothing changed and with everything changed.
    #[test]
    fn flip_of_the_changed_pixels_is_the_whole_frames() {
        let (w, h) = (150u32, 97u32);
        let px = |i: usize, k: u32| ((i as u32).wrapping_mul(2654435761).wrapping_add(k * 40503) >> 7 & 255) as f32 / 255.0;
        let base_ref = frame(w, h, |i| [px(i, 0), px(i, 1), px(i, 2)]);
        let test = frame(w, h, |i| [px(i, 3), px(i, 1), px(i, 5)]);
        let base = flip_map(&test, &base_ref);
        let patch = |f: &Frame, rects: &[(u32, u32, u32, u32)]| {
            let mut g = f.clone();
            for &(x0, y0, rw, rh) in rects {
                for y in y0..y0 + rh {
                    for x in x0..x0 + rw {
                        let i = (y * w + x) as usize;
                        g.rgb[i] = [1.0 - g.rgb[i][0], g.rgb[i][2], 0.5];
                    }
                }
            }
            g
        };
        for rects in [vec![], vec![(0, 0, 5, 4)], vec![(w - 3, 40, 3, 9), (70, 45, 1, 1)], vec![(60, h - 1, 30, 1), (10, 10, 40, 30)], vec![(0, 0, w, h)]] {
            let reference = patch(&base_ref, &rects);
            let full = flip_map_whole(&test, &reference);
            assert!(full.values.iter().zip(&flip_map(&test, &reference).values).all(|(a, b)| a.to_bits() == b.to_bits()));
            let inc = flip_map_changed(&test, &reference, &base, &test, &base_ref);
            let differ = full.values.iter().zip(&inc.values).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
            assert_eq!(differ, 0, "{rects:?}: {differ} pixels differ from the whole frame's FLIP");
        }
        // The test frame may change too (an ignored panel taken from each reference).
        let test2 = patch(&test, &[(20, 20, 8, 8)]);
        let full = flip_map_whole(&test2, &base_ref);
        let inc = flip_map_changed(&test2, &base_ref, &base, &test, &base_ref);
        assert!(full.values.iter().zip(&inc.values).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    /// The whole frame in parallel strips (each its own crop) equals the one call, bit for bit;
    /// the frame is tall enough to be cut into several strips. And where the frames agree in
    /// large parts (a busy frame, and one that differs only in two patches), the map computed
    /// only around the differences is the whole frame's too.
    #[test]
    fn flip_in_strips_and_around_differences_is_the_whole_frames() {
        let (w, h) = (90u32, 9 * TILE + 7);
        let px = |i: usize, k: u32| ((i as u32).wrapping_mul(2246822519).wrapping_add(k * 7919) >> 9 & 255) as f32 / 255.0;
        let reference = frame(w, h, |i| [px(i, 0), px(i, 1), px(i, 2)]);
        let patched = |i: usize| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            (x < 7 && y < 5) || ((40..52).contains(&x) && (130..133).contains(&y))
        };
        for test in [
            frame(w, h, |i| if i % 7 == 0 { [px(i, 4), px(i, 1), px(i, 2)] } else { reference.rgb[i] }),
            frame(w, h, |i| if patched(i) { [px(i, 4), 0.5, px(i, 2)] } else { reference.rgb[i] }),
            frame(w, h, |i| if patched(i) { [px(i, 4), 0.5, px(i, 2)] } else { [0.25, 0.5, 0.75] }),
        ] {
            let strips = flip_map_rgb8(&test.rgb8_pixels(), &reference.rgb8_pixels(), w, h);
            let whole = flip_map_whole(&test, &reference);
            assert!(whole.values.iter().any(|&v| v > 0.0));
            assert!(whole.values.iter().zip(&strips.values).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
        let boxes = tile_boxes(&vec![true; (w.div_ceil(TILE) * h.div_ceil(TILE)) as usize], w.div_ceil(TILE), 4);
        assert!(boxes.len() >= 2, "cut into strips: {boxes:?}");
    }

    fn frame(w: u32, h: u32, f: impl Fn(usize) -> [f32; 3]) -> Frame {
        Frame { width: w, height: h, rgb: (0..(w * h) as usize).map(f).collect(), format: Format::Png }
    }

    fn map(values: Vec<f32>) -> FlipMap {
        FlipMap { width: values.len() as u32, height: 1, values }
    }

    fn all(s: &FlipStats) -> [f64; 7] {
        [s.mean, s.q1, s.median, s.q3, s.p95, s.p99, s.max]
    }

    /// Identical frames: every statistic exactly 0 (nv-flip's histogram said median 0.005,
    /// p95 0.0095, p99 0.0099 here), over the whole frame and over a region.
    #[test]
    fn flip_identical_is_zero() {
        let a = frame(32, 32, |i| [(i % 7) as f32 / 7.0, 0.3, 0.9]);
        let m = flip_map(&a, &a);
        assert!(m.values.iter().all(|&v| v == 0.0));
        assert_eq!(all(&m.stats(None)), [0.0; 7]);
        let half: Vec<bool> = (0..32 * 32).map(|i| i % 2 == 0).collect();
        assert_eq!(all(&m.stats(Some(&half))), [0.0; 7]);
        // An empty region: 0 for every statistic, no NaN.
        assert_eq!(all(&m.stats(Some(&[false; 32 * 32]))), [0.0; 7]);
    }

    /// The region mean alone, worked by hand: 0.1, 0.2, 0.3, 0.4 over the even pixels is 0.2;
    /// the whole map 0.25; an empty region 0.
    #[test]
    fn mean_over_a_region() {
        let m = map(vec![0.1, 0.2, 0.3, 0.4]);
        assert!((m.mean(Some(&[true, false, true, false])) - 0.2).abs() < 1e-7);
        assert!((m.mean(None) - 0.25).abs() < 1e-7);
        assert_eq!(m.mean(Some(&[false; 4])), 0.0);
    }

    /// 100 values 0.01, 0.02, …, 1.00 (in any order), worked by hand: the ⌈p·100⌉-th smallest
    /// is p itself, so q1 0.25, median 0.50, q3 0.75, p95 0.95, p99 0.99, max 1.00, mean 0.505.
    /// (nv-flip's histogram interpolated inside 0.01-wide buckets.)
    #[test]
    fn percentiles_of_a_known_map() {
        // Shuffled (a fixed stride permutation of 0..100), so order cannot help.
        let values: Vec<f32> = (0..100).map(|i| ((i * 37) % 100 + 1) as f32 / 100.0).collect();
        let s = map(values).stats(None);
        // Each percentile (and the max) is one of the f32 values itself: exactly that value.
        let want: [f32; 6] = [0.25, 0.50, 0.75, 0.95, 0.99, 1.00];
        assert_eq!(all(&s)[1..], want.map(f64::from), "q1, median, q3, p95, p99, max");
        // The mean of the f32 values (0.01 etc. are not exact in f32).
        assert!((s.mean - 0.505).abs() < 1e-7, "mean {}", s.mean);
    }

    /// A frame exact on most pixels: 96 zeros and 4 pixels of 0.5. Ranks 25, 50, 75 and 95 are
    /// zeros, rank 99 is a 0.5: q1 = median = q3 = p95 = 0, p99 = max = 0.5, mean 2 / 100 = 0.02
    /// (nv-flip's histogram said median 0.005 for the zeros). A region keeping 10 of the zeros
    /// and 2 of the 0.5s (12 pixels: ranks 3, 6, 9, 12, 12): 0, 0, 0, 0.5, 0.5, mean 1 / 12.
    #[test]
    fn mostly_exact_frames_have_median_zero_and_regions_select_pixels() {
        let values: Vec<f32> = (0..100).map(|i| if i % 25 == 7 { 0.5 } else { 0.0 }).collect();
        let m = map(values);
        assert_eq!(all(&m.stats(None)), [0.02, 0.0, 0.0, 0.0, 0.0, 0.5, 0.5]);
        // Pixels 0..=10 hold one 0.5 (at 7) and ten zeros; pixel 32 is another 0.5.
        let region: Vec<bool> = (0..100).map(|i| i < 11 || i == 32).collect();
        let s = m.stats(Some(&region));
        assert_eq!(all(&s)[1..], [0.0, 0.0, 0.0, 0.5, 0.5, 0.5]);
        assert!((s.mean - 1.0 / 12.0).abs() < 1e-12, "mean {}", s.mean);
    }

    /// q1 ≤ median ≤ q3 ≤ p95 ≤ p99 ≤ max, and each percentile is one of the values, on maps
    /// of several shapes: a constant map (every percentile equals the value; nv-flip's
    /// histogram put p99 above the max), ties, a long tail, a single pixel, and real FLIP maps.
    #[test]
    fn percentiles_are_monotone_values_of_the_map() {
        let mut maps = vec![
            map(vec![0.503; 64]),
            map(vec![0.2]),
            map((0..1000).map(|i| [0.0, 0.1, 0.1, 0.3][i % 4]).collect()),
            map((0..5000).map(|i| ((i as f32 * 0.618_034).fract()).powi(8)).collect()),
        ];
        let a = frame(32, 32, |i| [(i % 7) as f32 / 7.0, 0.3, 0.9]);
        let b = frame(32, 32, |i| [(i % 5) as f32 / 5.0, 0.35, 0.8]);
        maps.push(flip_map(&b, &a));
        for (n, m) in maps.iter().enumerate() {
            let s = m.stats(None);
            let p = [s.q1, s.median, s.q3, s.p95, s.p99, s.max];
            assert!(p.windows(2).all(|w| w[0] <= w[1]), "map {n}: not monotone {s:?}");
            for v in &p[..5] {
                assert!(m.values.iter().any(|&x| x as f64 == *v), "map {n}: {v} is not a value of the map");
            }
            assert!(s.mean <= s.max && s.mean >= 0.0);
        }
        assert_eq!(all(&maps[0].stats(None))[1..], [0.503f32 as f64; 6]);
        assert_eq!(all(&maps[1].stats(None))[1..], [0.2f32 as f64; 6]);
    }

    /// Selection agrees with the definition done the slow way (sort, then take the
    /// ⌈q·n⌉-th value), on maps with ties and without, odd and even lengths.
    #[test]
    fn selection_matches_sorting() {
        fn by_sorting(v: &[f32], q: f64) -> f64 {
            let mut s = v.to_vec();
            s.sort_by(f32::total_cmp);
            // ⌈q·n⌉ by search: the smallest rank k ≥ 1 with k ≥ q·n.
            let k = (1..=s.len()).find(|&k| k as f64 >= q * s.len() as f64 - 1e-9).unwrap();
            s[k - 1] as f64
        }
        let mut seed = 0x2545_f491_u32;
        let mut rand = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed
        };
        for len in [1, 2, 3, 10, 101, 1000, 4097] {
            for quantised in [false, true] {
                let v: Vec<f32> = (0..len)
                    .map(|_| {
                        let x = (rand() >> 8) as f32 / (1u32 << 24) as f32;
                        if quantised { (x * 8.0).floor() / 8.0 } else { x * x * x }
                    })
                    .collect();
                let s = map(v.clone()).stats(None);
                let want = [0.25, 0.5, 0.75, 0.95, 0.99].map(|q| by_sorting(&v, q));
                assert_eq!([s.q1, s.median, s.q3, s.p95, s.p99], want, "len {len} quantised {quantised}");
            }
        }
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
