//! `compare explain`'s scoring of hypotheses: a frame against one reference after another (the
//! contract's, then each hypothesis's), per region (FLIP mean, share within one 8-bit step,
//! mean error, the gate's verdict), computing again only what a hypothesis changed.
//!
//! The frame is cut into [`TILE`]-pixel tiles. The contract's comparison keeps its FLIP map and,
//! per tile and region, the sums the statistics are made of ([`TileSums`]). A hypothesis's
//! reference equals the contract's outside the pixels it changed: its FLIP map is the
//! contract's with the tiles those pixels reach computed again ([`recompute_tiles`]: bit for
//! bit the whole frame's), and its tile sums are the contract's with those tiles summed again.
//! A region's statistic is always the sum of its tiles' sums in tile order, so a hypothesis's
//! figures are bit for bit what the same computation gives over the whole frame (tested), and
//! equal to `metrics::compute` and `FlipMap::mean` up to the order of the additions (their
//! counts exactly).

use crate::measure::flip::{dirty_tiles, flip_map_rgb8, recompute_tiles, FlipMap, FlipStats, TILE};
use crate::measure::frame::Frame;
use crate::report::gate::{check, Bounds};
use crate::measure::images::{Comparison, RegionMetrics};
use crate::measure::metrics::{Metrics, DEFAULT_TOLERANCE, TOLERANCE_SLACK};

/// One region's scores against one reference.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RegionScore {
    /// `all`, `halos`, `glass`, `lit`, `edges`, `interior` or `highlights` (only the regions
    /// with pixels).
    pub region: &'static str,
    /// Pixels in it.
    pub pixels: u64,
    /// FLIP mean over it.
    pub flip_mean: f64,
    /// Share (0..1) of its pixels within one 8-bit step on every channel.
    pub within_tolerance: f64,
    /// Mean absolute error over its channels.
    pub mean_abs: f64,
}

/// The sums of one region over one tile.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct TileSums {
    pixels: u64,
    /// Pixels with a channel's error above one 8-bit step.
    over: u64,
    /// Pixels that differ at all.
    differing: u64,
    /// Σ over the pixels of the three channels' absolute errors.
    abs: f64,
    /// Σ of the FLIP values.
    flip: f64,
}

impl std::ops::AddAssign for TileSums {
    fn add_assign(&mut self, o: Self) {
        self.pixels += o.pixels;
        self.over += o.over;
        self.differing += o.differing;
        self.abs += o.abs;
        self.flip += o.flip;
    }
}

/// The contract's comparison, which every hypothesis's starts from.
struct Base {
    reference: Vec<[u8; 3]>,
    test: Vec<[u8; 3]>,
    flip: FlipMap,
    /// Per tile, per region.
    sums: Vec<Vec<TileSums>>,
}

/// The frame, its regions and the gate's bounds, and once [`Judge::score_as_base`] is called,
/// the contract's comparison.
pub struct Judge<'a> {
    frame: &'a Frame,
    /// The frame's 8-bit pixels (what FLIP sees).
    frame8: Vec<[u8; 3]>,
    /// Per pixel, whether it is ignored (empty: none is).
    ignored: &'a [bool],
    names: Vec<&'static str>,
    /// Per pixel, bit `r` set where region `r` holds.
    member: Vec<u8>,
    bounds: Bounds,
    base: Option<Base>,
    /// The driver's freedom in mipmapped lookups, measured on the contract's frame as offsets
    /// per RGBA byte (`crate::measure::envelope::offsets`), carried to every reference scored:
    /// empty where the scene samples no mipmapped texture.
    envelope: Vec<[i16; 2]>,
}

/// A reference's scores: per region, the gate's failures (words), the FLIP map.
pub type Scores = (Vec<RegionScore>, Vec<String>, FlipMap);

impl<'a> Judge<'a> {
    /// The judge of `frame` over `regions` (at most 8, ignored pixels already left out of them),
    /// its pixels `ignored` taken from each reference, by `bounds`.
    pub fn new(frame: &'a Frame, ignored: &'a [bool], regions: &[(&'static str, Vec<bool>)], bounds: Bounds) -> Self {
        assert!(regions.len() <= 8, "a region is a bit of a byte");
        let n = frame.rgb.len();
        let member = (0..n).map(|i| regions.iter().enumerate().fold(0u8, |m, (r, (_, sel))| m | ((sel[i] as u8) << r))).collect();
        Judge {
            frame,
            frame8: frame.rgb8_pixels(),
            ignored,
            names: regions.iter().map(|(n, _)| *n).collect(),
            member,
            bounds,
            base: None,
            envelope: vec![],
        }
    }

    /// Whether references are compared within an envelope ([`Judge::with_envelope`]).
    pub fn has_envelope(&self) -> bool {
        !self.envelope.is_empty()
    }

    /// The judge, every reference it scores compared through its colour nearest to the frame's
    /// within `offsets` (the contract's envelope, `crate::measure::envelope::offsets`; empty:
    /// none).
    pub fn with_envelope(mut self, offsets: Vec<[i16; 2]>) -> Self {
        assert!(offsets.is_empty() || offsets.len() == 4 * self.frame8.len(), "an envelope of the frame's size");
        self.envelope = offsets;
        self
    }

    /// The frame against the reference `rgba` (8-bit RGBA, the frame's size): per region, the
    /// gate's verdict, and the FLIP map — from the base's where one is kept.
    pub fn score(&self, rgba: &[u8]) -> Scores {
        let (reference, test) = self.pair(rgba);
        let (flip, sums) = self.compare(&reference, &test);
        let (scores, failures) = self.verdict(&sums);
        (scores, failures, flip)
    }

    /// [`Judge::score`], and its comparison kept as the base of the next ones (the contract's).
    pub fn score_as_base(&mut self, rgba: &[u8]) -> Scores {
        let (reference, test) = self.pair(rgba);
        let (flip, sums) = self.compare(&reference, &test);
        let (scores, failures) = self.verdict(&sums);
        let test = test.into_owned();
        self.base = Some(Base { reference, test, flip: flip.clone(), sums });
        (scores, failures, flip)
    }

    /// The FLIP map and the tile sums of `test` against `reference`, from the base's where one
    /// is kept.
    fn compare(&self, reference: &[[u8; 3]], test: &[[u8; 3]]) -> (FlipMap, Vec<Vec<TileSums>>) {
        let (w, h) = (self.frame.width, self.frame.height);
        match &self.base {
            Some(b) => {
                let dirty = dirty_tiles(w, h, |i| reference[i] != b.reference[i] || test[i] != b.test[i]);
                let mut flip = b.flip.clone();
                recompute_tiles(&mut flip, test, reference, &dirty);
                let mut sums = b.sums.clone();
                for (t, _) in dirty.iter().enumerate().filter(|(_, &d)| d) {
                    sums[t] = self.tile_sums(t, reference, &flip);
                }
                (flip, sums)
            }
            None => {
                let flip = flip_map_rgb8(test, reference, w, h);
                let sums = self.all_tiles(reference, &flip);
                (flip, sums)
            }
        }
    }

    /// The reference's 8-bit RGB, and the frame's with its ignored pixels taken from it (the
    /// frame's own pixels where none is ignored).
    fn pair(&self, rgba: &[u8]) -> (Vec<[u8; 3]>, std::borrow::Cow<'_, [[u8; 3]]>) {
        assert_eq!(rgba.len(), 4 * self.frame8.len(), "a reference of the frame's size");
        let mut reference: Vec<[u8; 3]> = rgba.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
        if !self.envelope.is_empty() {
            for (i, r) in reference.iter_mut().enumerate() {
                for c in 0..3 {
                    let [lo, hi] = self.envelope[4 * i + c];
                    let v = r[c] as i16;
                    r[c] = self.frame8[i][c].clamp((v + lo).clamp(0, 255) as u8, (v + hi).clamp(0, 255) as u8);
                }
            }
        }
        if self.ignored.is_empty() {
            return (reference, std::borrow::Cow::Borrowed(&self.frame8));
        }
        let mut test = self.frame8.clone();
        for (i, _) in self.ignored.iter().enumerate().filter(|(_, &k)| k) {
            test[i] = reference[i];
        }
        (reference, std::borrow::Cow::Owned(test))
    }

    fn all_tiles(&self, reference: &[[u8; 3]], flip: &FlipMap) -> Vec<Vec<TileSums>> {
        use rayon::prelude::*;
        let tiles = (self.frame.width.div_ceil(TILE) * self.frame.height.div_ceil(TILE)) as usize;
        (0..tiles).into_par_iter().map(|t| self.tile_sums(t, reference, flip)).collect()
    }

    /// Tile `t`'s sums of every region: the frame's own values (an EXR's too) against the
    /// reference's 8-bit ones, as `metrics::compute` takes them.
    fn tile_sums(&self, t: usize, reference: &[[u8; 3]], flip: &FlipMap) -> Vec<TileSums> {
        let (w, h) = (self.frame.width, self.frame.height);
        let tw = w.div_ceil(TILE);
        let (x0, y0) = ((t as u32 % tw) * TILE, (t as u32 / tw) * TILE);
        let mut sums = vec![TileSums::default(); self.names.len()];
        for y in y0..(y0 + TILE).min(h) {
            for x in x0..(x0 + TILE).min(w) {
                let i = (y * w + x) as usize;
                let member = self.member[i];
                if member == 0 {
                    continue;
                }
                let a = self.frame.rgb[i];
                let b = reference[i].map(|v| v as f32 / 255.0);
                let d = [0, 1, 2].map(|c| (a[c] as f64 - b[c] as f64).abs());
                let s = TileSums {
                    pixels: 1,
                    over: d.iter().any(|&d| d > DEFAULT_TOLERANCE + TOLERANCE_SLACK) as u64,
                    differing: (a != b) as u64,
                    abs: d[0] + d[1] + d[2],
                    flip: flip.values[i] as f64,
                };
                for (r, sum) in sums.iter_mut().enumerate() {
                    if member & (1 << r) != 0 {
                        *sum += s;
                    }
                }
            }
        }
        sums
    }

    /// Per region, the sums of its tiles in tile order, and the gate's verdict on them.
    fn verdict(&self, sums: &[Vec<TileSums>]) -> (Vec<RegionScore>, Vec<String>) {
        let mut scores = vec![];
        let mut comparison = Comparison { size: [self.frame.width, self.frame.height], regions: vec![], halos: vec![], object_mismatch_pixels: None, maps: vec![] };
        for (r, name) in self.names.iter().enumerate() {
            let mut total = TileSums::default();
            for tile in sums {
                total += tile[r];
            }
            let n = total.pixels as f64;
            let (over, mean_abs, flip_mean) = if total.pixels == 0 { (0.0, 0.0, 0.0) } else { (total.over as f64 / n, total.abs / (3.0 * n), total.flip / n) };
            scores.push(RegionScore { region: name, pixels: total.pixels, flip_mean, within_tolerance: 1.0 - over, mean_abs });
            let metrics = Metrics {
                pixels: total.pixels,
                mean_abs,
                tolerance: DEFAULT_TOLERANCE,
                over_tolerance: over,
                over_tolerance_pixels: total.over,
                differing_pixels: total.differing,
                ..Default::default()
            };
            comparison.regions.push(RegionMetrics { region: (*name).into(), metrics, flip: FlipStats { mean: flip_mean, ..Default::default() } });
        }
        let failures = check(&self.bounds, &comparison).into_iter().map(|f| format!("{} ({})", f.message, f.region)).collect();
        (scores, failures)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::flip::flip_map;
    use crate::measure::frame::Format;
    use crate::measure::metrics;

    fn rgba(w: u32, h: u32, f: impl Fn(usize) -> [u8; 3]) -> Vec<u8> {
        (0..(w * h) as usize).flat_map(|i| {
            let p = f(i);
            [p[0], p[1], p[2], 255]
        })
        .collect()
    }

    fn busy(i: usize, k: u32) -> u8 {
        ((i as u32).wrapping_mul(2654435761).wrapping_add(k * 40503) >> 7 & 255) as u8
    }

    /// A frame whose pixels differ from a reference only inside the envelope the judge carries
    /// scores as that reference exactly; outside it, as the nearest edge; and the envelope moves
    /// with each reference scored (offsets, not colours).
    #[test]
    fn the_envelope_counts_a_pixel_inside_it_as_agreeing() {
        let (w, h) = (64u32, 48u32);
        let n = (w * h) as usize;
        let contract = rgba(w, h, |i| [busy(i, 0) / 2 + 60, busy(i, 1) / 2 + 60, busy(i, 2) / 2 + 60]);
        // The frame: each channel 3 steps above the contract's; the envelope allows 4 up, 0 down.
        let frame_rgba: Vec<u8> = contract.iter().enumerate().map(|(i, &c)| if i % 4 == 3 { c } else { c + 3 }).collect();
        let frame = Frame::from_image(&scene::Image { width: w, height: h, rgba: frame_rgba.clone() });
        let regions = vec![("all", vec![true; n])];
        let bounds = Bounds { flip_mean: Some(0.001), interior_within_tolerance: None, ..Default::default() };
        let offsets: Vec<[i16; 2]> = (0..4 * n).map(|i| if i % 4 == 3 { [0, 0] } else { [0, 4] }).collect();
        let plain = Judge::new(&frame, &[], &regions, bounds.clone());
        let (scores, failures, _) = plain.score(&contract);
        assert!(!failures.is_empty(), "3 steps everywhere fail a FLIP bound of 0.001 without an envelope: {scores:?}");
        let judge = Judge::new(&frame, &[], &regions, bounds.clone()).with_envelope(offsets.clone());
        let (scores, failures, flip) = judge.score(&contract);
        assert!(failures.is_empty() && flip.values.iter().all(|&v| v == 0.0), "inside the envelope: {scores:?}");
        // A reference 5 steps below the frame: the envelope (up to 4 above it) reaches 1 short.
        let lower: Vec<u8> = frame_rgba.iter().enumerate().map(|(i, &c)| if i % 4 == 3 { c } else { c - 5 }).collect();
        let (_, _, flip) = judge.score(&lower);
        let one_short: Vec<u8> = frame_rgba.iter().enumerate().map(|(i, &c)| if i % 4 == 3 { c } else { c - 1 }).collect();
        let (_, _, want) = plain.score(&one_short);
        assert_eq!(flip.values, want.values, "measured from the envelope's nearest edge");
    }

    /// A frame judged against references that change the contract's in patches (and one that
    /// changes it everywhere): the incremental scores are bit for bit those of the same judge
    /// with no base, and agree with `metrics::compute` and `FlipMap::mean` (counts exactly,
    /// means to the last few bits), ignored pixels included.
    #[test]
    fn incremental_scores_are_the_whole_frames() {
        let (w, h) = (150u32, 110u32);
        let n = (w * h) as usize;
        let contract = rgba(w, h, |i| [busy(i, 0), busy(i, 1), busy(i, 2)]);
        let frame = Frame {
            width: w,
            height: h,
            rgb: (0..n).map(|i| if i % 5 == 0 { [busy(i, 3), busy(i, 1), busy(i, 5)].map(|v| v as f32 / 255.0) } else { [busy(i, 0), busy(i, 1), busy(i, 2)].map(|v| v as f32 / 255.0) }).collect(),
            format: Format::Png,
        };
        let ignored: Vec<bool> = (0..n).map(|i| i % w as usize >= 140 && i / (w as usize) < 10).collect();
        let keep = |sel: Vec<bool>| -> Vec<bool> { sel.iter().zip(&ignored).map(|(&s, &k)| s && !k).collect() };
        let regions = vec![("all", keep(vec![true; n])), ("left", keep((0..n).map(|i| i % (w as usize) < 60).collect())), ("band", keep((0..n).map(|i| (40..70).contains(&(i / w as usize))).collect()))];
        let bounds = Bounds { flip_mean: Some(0.5), ..Default::default() };
        let mut judge = Judge::new(&frame, &ignored, &regions, bounds.clone());
        let fresh = Judge::new(&frame, &ignored, &regions, bounds);
        let (contract_scores, _, _) = judge.score_as_base(&contract);
        assert_eq!(contract_scores, fresh.score(&contract).0, "the base's own scores are the fresh judge's");
        let patch = |rects: &[(u32, u32, u32, u32)]| {
            let mut r = contract.clone();
            for &(x0, y0, rw, rh) in rects {
                for y in y0..y0 + rh {
                    for x in x0..x0 + rw {
                        let i = 4 * (y * w + x) as usize;
                        r[i] = 255 - r[i];
                        r[i + 2] = 128;
                    }
                }
            }
            r
        };
        for rects in [vec![], vec![(0, 0, 5, 4)], vec![(145, 2, 5, 5)], vec![(w - 3, 40, 3, 9), (70, 45, 1, 1)], vec![(10, 10, 40, 30), (60, h - 1, 30, 1)], vec![(0, 0, w, h)]] {
            let reference = patch(&rects);
            let (inc, inc_fail, inc_flip) = judge.score(&reference);
            let (full, full_fail, full_flip) = fresh.score(&reference);
            assert!(inc_flip.values.iter().zip(&full_flip.values).all(|(a, b)| a.to_bits() == b.to_bits()), "{rects:?}: FLIP maps");
            assert_eq!(inc, full, "{rects:?}: region scores bit for bit");
            assert_eq!(inc_fail, full_fail);
            // Against the whole-frame metrics of the frame as compared (ignored pixels the
            // reference's).
            let reference_frame = Frame::from_image(&scene::Image { width: w, height: h, rgba: reference.clone() });
            let mut shown = frame.clone();
            for (i, _) in ignored.iter().enumerate().filter(|(_, &k)| k) {
                shown.rgb[i] = reference_frame.rgb[i];
            }
            let whole = flip_map(&shown, &reference_frame);
            assert!(whole.values.iter().zip(&full_flip.values).all(|(a, b)| a.to_bits() == b.to_bits()), "{rects:?}: the FLIP map is the whole frame's");
            for (score, (_, sel)) in inc.iter().zip(&regions) {
                let m = metrics::compute(&shown, &reference_frame, Some(sel), DEFAULT_TOLERANCE);
                assert_eq!(score.pixels, m.pixels);
                assert_eq!(score.within_tolerance, 1.0 - m.over_tolerance, "{rects:?} {}", score.region);
                assert!((score.mean_abs - m.mean_abs).abs() <= 1e-12 * m.mean_abs.max(1e-300), "{rects:?} {}: {} vs {}", score.region, score.mean_abs, m.mean_abs);
                let mean = whole.mean(Some(sel));
                assert!((score.flip_mean - mean).abs() <= 1e-12 * mean.max(1e-300), "{rects:?} {}: {} vs {mean}", score.region, score.flip_mean);
            }
        }
    }
}
