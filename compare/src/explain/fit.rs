//! Numeric fits for `compare explain`: which number of the scene or of the annex's formulas,
//! set to another value, explains a frame (`scene::params`).
//!
//! The catalogue names mistakes written as exact alternatives; many real mistakes are a number
//! off (a spot opening off by a degree, a shininess slider's range, the Direct3D band's
//! exponent misread, a halo or glass alpha slightly off, the camera one wheel step away). For
//! each parameter the scene calls for ([`Param::of`]), on a hypothesis `base` (the contract, or
//! the contract with mistakes of the catalogue), [`Searcher::fit`]:
//!
//! 1. **Cheap first, on a reduced frame**: the frame box-filtered by [`REDUCE`] per side, the
//!    reference at that size with `REDUCE × REDUCE` samples per pixel, each at a full pixel's
//!    centre (where a GPU shades), from a reduced contract kept for its hypotheses
//!    ([`reference::Contract::render_changed`]: only the blocks the parameter reaches are
//!    traced again, byte-identical to a full render). A number that moves the whole frame (a
//!    light with its marker, the camera) is searched on the coarser frame ([`COARSE`]), each
//!    render a new frame. The objective is the sum of squared 8-bit differences, each pixel's
//!    capped at [`PIXEL_CAP`].
//! 2. **Screened, then searched**: each parameter probed half a step either side of the scene's
//!    value ([`probe`]); those whose objective drops, the [`SEARCHED`] largest drops, searched
//!    ([`minimize`]: a bracket grown towards the lower side, then a golden-section search).
//! 3. **Refined at full size**: the [`REFINED`] largest gains the contract serves searched
//!    again on the frame itself with explain's contract and the frame's sample pattern.
//! 4. **The noise floor** ([`noise_floor`]) and **the interval** ([`interval`]): a fit counts
//!    when it beats the scene's value by more than its floor and its interval — the values
//!    within the floor of the best, widened by what a GPU frame cannot tell
//!    ([`Param::resolution`]) — leaves the scene's value out; it says no more digits than its
//!    interval allows ([`digits_for`]).
//!
//! `compare explain` then renders the fits that count at full size, scores them like every
//! hypothesis (the gate's bounds, FLIP per region) and keeps those whose region's FLIP improves.

use serde::Serialize;

use scene::mutants::Mutants;
use scene::params::{Param, Reach};
use scene::Scene;

use crate::explain::minimize::{interval, minimize, probe, Start};
use crate::measure::frame::Frame;
use reference::mistakes::changes::Changes;

/// The reduced frame is the frame box-filtered by this factor per side (when the size divides).
pub const REDUCE: u32 = 2;

/// The coarse frame, where the numbers that move the whole frame (a light and its marker, the
/// camera: each render a new frame) are searched, is the frame box-filtered by this factor.
pub const COARSE: u32 = 4;

/// At most how many parameters are searched after the screening, per base hypothesis (those
/// whose objective drops the most one probe away from the scene's value).
pub const SEARCHED: usize = 8;

/// Of those, at most how many numbers that move the whole frame (each render a new frame: the
/// expensive searches), the largest drops.
pub const FRAME_SEARCHED: usize = 4;

/// The noise floor's share of the residual that remains, at the best value, on the pixels the
/// parameter changes ([`noise_floor`]).
pub const FLOOR_SHARE: f64 = 0.25;

/// The noise floor per pixel the parameter changes, in squared 8-bit steps summed over the
/// three channels ([`noise_floor`]).
pub const FLOOR_PER_PIXEL: f64 = 0.5;

/// The noise floor of a parameter whose best value changes `changed` pixels of the reduced
/// frame (from the scene's value), where the frame still differs from the reference by
/// `residual` (the objective over those pixels at the best): what an objective may gain and
/// still be noise. A share of the residual — a number that only makes up for something else
/// (another mistake, the renderers' own differences, the reduced frame's edges) leaves most of
/// it, where the right number leaves rounding alone — and a part per changed pixel (the 8-bit
/// rounding of both frames, the reduced frame's sampling).
pub fn noise_floor(residual: f64, changed: usize) -> f64 {
    FLOOR_SHARE * residual + FLOOR_PER_PIXEL * changed.max(1) as f64 + FLOOR_FLIPS * PIXEL_CAP
}

/// The noise floor counts this many pixels that flip at a hard edge ([`PIXEL_CAP`] each): the
/// few samples two renderers place on either side of an edge they compute in different
/// precisions (a rasterizer's fixed-point vertices, a ray's f64), whichever value the number
/// takes.
pub const FLOOR_FLIPS: f64 = 3.0;

/// The most one pixel adds to the objective: the squared difference of 16 steps on each
/// channel. A pixel that flips between two colours far apart (an alpha-test discard, a hard
/// cone's edge, a silhouette moving) counts as a difference, not as a hundred of them, so that
/// the few pixels two renderers round differently at a hard edge do not outweigh the smooth
/// change a number makes everywhere else.
pub const PIXEL_CAP: f64 = 3.0 * 16.0 * 16.0;

/// One pixel's share of the objective: its squared 8-bit differences summed over the channels,
/// at most [`PIXEL_CAP`].
fn pixel_cost(px: &[u8], fr: &[f32; 3]) -> f64 {
    (0..3).map(|c| (px[c] as f64 - fr[c] as f64).powi(2)).sum::<f64>().min(PIXEL_CAP)
}

/// A value of a parameter set on a hypothesis.
#[derive(Clone, Debug, Serialize)]
pub struct FitValue {
    /// The parameter's name (`spot.opening`).
    pub parameter: String,
    /// Its value.
    pub value: f64,
    /// The parameter.
    #[serde(skip)]
    pub param: Param,
}

/// One fitted number, as `compare explain` reports it.
#[derive(Clone, Debug, Serialize)]
pub struct Fit {
    /// The parameter's name (`spot.opening`, `--set NAME=VALUE`).
    pub parameter: String,
    /// What it is.
    pub what: &'static str,
    /// Its unit (`°`, or empty).
    pub unit: &'static str,
    /// The hypothesis it was fitted on (`contract`, or its mistakes' names).
    pub base: String,
    /// The scene's value.
    pub scene_value: f64,
    /// The fitted value (the best of the reduced search).
    pub fitted: f64,
    /// The values within the noise floor of the best: `[low, high]`.
    pub interval: [f64; 2],
    /// The decimals its interval allows.
    pub digits: usize,
    /// The region it shows in (`lit`, `halos`, `glass`, or `all` for the camera).
    pub region: &'static str,
    /// The region's FLIP mean at full size against the base.
    pub flip_before: f64,
    /// … and against the base with the fitted value.
    pub flip_after: f64,
    /// The region's share of pixels within one 8-bit step, against the base.
    pub within_before: f64,
    /// … and with the fitted value.
    pub within_after: f64,
    /// The reduced objective at the scene's value, at the best, and the noise floor.
    pub objective: [f64; 3],
    /// Renders it took.
    pub evaluations: usize,
    /// Whether it was refined at full size (else: the reduced frame's search).
    pub full_size: bool,
}

impl Fit {
    /// The fitted value with its interval: `19.0° (18.9–19.1)`.
    pub fn value_text(&self) -> String {
        format!("{}{} ({})", self.number(self.fitted), self.unit, self.interval_text())
    }

    /// `v` with the fit's decimals.
    fn number(&self, v: f64) -> String {
        format!("{v:.d$}", d = self.digits)
    }

    /// The interval, `18.9–19.1` (`-43.6 to -43.4` where a bound is negative).
    pub fn interval_text(&self) -> String {
        let [a, b] = self.interval;
        let sep = if a < 0.0 || b < 0.0 { " to " } else { "–" };
        format!("{}{sep}{}", self.number(a), self.number(b))
    }

    /// The scene's value as its file writes it, with the unit: `20.0°`.
    pub fn scene_text(&self) -> String {
        format!("{}{}", scene_value_text(self.scene_value), self.unit)
    }

    /// What the fit changes, in words: `lit FLIP 0.0474 → 0.0053, 100.0 % of the lit region
    /// within one step`.
    pub fn effect_text(&self) -> String {
        let (flip, of) = if self.region == "all" { (String::new(), "the frame".to_owned()) } else { (format!("{} ", self.region), format!("the {} region", self.region)) };
        format!("{flip}FLIP {:.4} → {:.4}, {:.1} % of {of} within one step", self.flip_before, self.flip_after, 100.0 * self.within_after)
    }

    /// The fit in a sentence: `spot.opening ≈ 19.0° (18.9–19.1; the scene says 20.0°): lit
    /// FLIP 0.0170 → 0.0004, 100.0 % of the lit region within one step`.
    pub fn sentence(&self) -> String {
        format!("{} ≈ {}{} ({}; the scene says {}): {}", self.parameter, self.number(self.fitted), self.unit, self.interval_text(), self.scene_text(), self.effect_text())
    }

    /// Whether the interval holds `v`.
    pub fn holds(&self, v: f64) -> bool {
        self.interval[0] - 1e-9 <= v && v <= self.interval[1] + 1e-9
    }
}

/// A scene's value as written in its file (no trailing zeros past what it says).
fn scene_value_text(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.contains('.') {
        s.to_owned()
    } else {
        format!("{s}.0")
    }
}

/// The decimals an interval of width `width` allows: down to the half-width's first
/// significant digit (±0.1: one decimal; ±0.09: two), as an uncertainty is written.
pub fn digits_for(width: f64) -> usize {
    if width <= 0.0 || !width.is_finite() {
        return 4;
    }
    (-(width / 2.0).log10() - 1e-9).ceil().clamp(0.0, 4.0) as usize
}

/// What a reduced search found for one parameter.
#[derive(Clone, Debug)]
pub struct Found {
    /// The parameter.
    pub param: Param,
    /// The scene's value.
    pub scene_value: f64,
    /// The best value.
    pub best: f64,
    /// The objective at the scene's value and at the best.
    pub objective: [f64; 2],
    /// The noise floor.
    pub floor: f64,
    /// The values within the floor of the best.
    pub interval: [f64; 2],
    /// Renders it took.
    pub evaluations: usize,
    /// Whether the value, floor and interval are the full-size search's (else the reduced
    /// frame's).
    pub full_size: bool,
}

impl Found {
    /// Its gain as a multiple of its floor (above 1: beyond it): how the searched parameters
    /// are ranked, since a floor grows with the pixels a parameter reaches.
    pub fn ratio(&self) -> f64 {
        (self.objective[0] - self.objective[1]) / self.floor
    }

    /// Whether it beats the scene's value by more than the noise floor (its interval then
    /// leaves the scene's value out).
    pub fn counts(&self) -> bool {
        self.objective[0] - self.objective[1] > self.floor && !(self.interval[0] <= self.scene_value && self.scene_value <= self.interval[1])
    }
}

/// A parameter searched, as `compare explain` reports it beside its fits (whether or not it
/// reached the noise floor): what the search found.
#[derive(Clone, Debug, Serialize)]
pub struct Searched {
    /// The parameter's name.
    pub parameter: String,
    /// The hypothesis it was searched on.
    pub base: String,
    /// The scene's value.
    pub scene_value: f64,
    /// The best value of the reduced search.
    pub best: f64,
    /// The values within the noise floor of the best.
    pub interval: [f64; 2],
    /// The reduced objective at the scene's value, at the best, and the noise floor.
    pub objective: [f64; 3],
    /// Whether it beats the scene's value by more than the noise floor.
    pub counts: bool,
    /// Whether it was refined at full size (else: the reduced frame's search).
    pub full_size: bool,
}

impl Searched {
    /// What `f`, searched on `base`, found.
    pub fn of(f: &Found, base: &str) -> Searched {
        Searched {
            parameter: f.param.name(),
            base: base.to_owned(),
            scene_value: f.scene_value,
            best: f.best,
            interval: f.interval,
            objective: [f.objective[0], f.objective[1], f.floor],
            counts: f.counts(),
            full_size: f.full_size,
        }
    }

    /// Its gain as a multiple of its floor ([`Found::ratio`]).
    pub fn ratio(&self) -> f64 {
        (self.objective[0] - self.objective[1]) / self.objective[2]
    }

    /// "camera.fov on contract (reduced frame): best 45.10 (44.20–46.00; the scene says 70.0),
    /// a gain of 12 where the floor is 80".
    pub fn summary(&self) -> String {
        let d = digits_for(self.interval[1] - self.interval[0]);
        format!(
            "{} on {} ({}): best {:.d$} ({:.d$}–{:.d$}; the scene says {}), a gain of {:.0} where the floor is {:.0}",
            self.parameter,
            self.base,
            if self.full_size { "full size" } else { "reduced frame" },
            self.best,
            self.interval[0],
            self.interval[1],
            scene_value_text(self.scene_value),
            self.objective[0] - self.objective[1],
            self.objective[2]
        )
    }
}

/// Why a fit cannot be computed.
pub type Error = reference::Error;

/// One resolution the objective is computed at: the scene at that size, the frame there (8-bit
/// units per pixel, box-filtered when reduced), the pixels compared, and the contract kept at
/// that size with its sample pattern.
struct Level<'a> {
    scene: Scene,
    frame: Vec<[f32; 3]>,
    kept: Vec<bool>,
    /// The contract kept at this level (none: every render is a new frame).
    contract: Option<Kept<'a>>,
    msaa: u32,
    spp: u32,
    /// Full-size pixels per pixel of this level (objectives compare across levels per area).
    area: f64,
    /// Added to the level of detail of every render at this level, `−log2` of its reduction: a
    /// reduced pixel's uv derivatives span `r` full pixels, and its samples then read the mip
    /// level the full frame's pixels read.
    lod_offset: f64,
    buffers: std::cell::RefCell<Option<reference::Frame>>,
}

/// A contract the level owns (the reduced one) or borrows (explain's own, at full size).
enum Kept<'a> {
    Own(Box<reference::Contract>),
    Borrowed(&'a reference::Contract),
}

impl Kept<'_> {
    fn get(&self) -> &reference::Contract {
        match self {
            Kept::Own(c) => c,
            Kept::Borrowed(c) => c,
        }
    }
}

impl Level<'_> {
    /// `frame` box-filtered by `r` per side (a reduced pixel not compared when an `ignored`
    /// pixel is under it), the scene at that size, and the reference's pattern there: `r × r`
    /// samples per pixel, each at the centre of a full pixel — where the frame shades (a GPU
    /// shades each pixel at its centre, with or without MSAA), so that the reduced reference
    /// is the full one box-filtered (but at the edges, where the frame's MSAA coverage is not
    /// a centre's); at the coarse level (`r` = [`COARSE`]) 2 × 2 samples, fewer than the full
    /// pixels. With `kept`, the contract kept at that size.
    fn reduced(frame: &Frame, ignored: &[bool], scene: &Scene, r: u32, kept: bool) -> Result<Level<'static>, Error> {
        let [w, h] = scene.size;
        let (rw, rh) = (w / r, h / r);
        let mut reduced = scene.clone();
        reduced.size = [rw, rh];
        let mut sums = vec![[0.0f32; 3]; (rw * rh) as usize];
        let mut compared = vec![true; (rw * rh) as usize];
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                let k = ((y / r) * rw + x / r) as usize;
                let p = crate::measure::frame::rgb8(frame.rgb[i]);
                for c in 0..3 {
                    sums[k][c] += p[c] as f32;
                }
                if ignored.get(i).copied().unwrap_or(false) {
                    compared[k] = false;
                }
            }
        }
        let n = (r * r) as f32;
        let spp = r.min(REDUCE);
        let lod_offset = -(r as f64).log2();
        let contract = if kept {
            let settings = reference::Settings { outputs: reference::Outputs::COLOR, msaa: 1, spp, ..Default::default() };
            let mut shifted = reduced.clone();
            shifted.formula.lod_bias += lod_offset;
            Some(Kept::Own(Box::new(reference::render_contract(&shifted, &settings)?.1)))
        } else {
            None
        };
        Ok(Level { scene: reduced, frame: sums.into_iter().map(|s| s.map(|v| v / n)).collect(), kept: compared, contract, msaa: 1, spp, area: (r * r) as f64, lod_offset, buffers: Default::default() })
    }

    /// The reference of `base` with `settings` set at this level: its objective (the sum of
    /// squared 8-bit differences over the compared pixels); the render stays in `buffers`.
    fn objective(&self, base: Mutants, settings: &[(Param, f64)]) -> Result<f64, Error> {
        let mut scene = self.scene.clone();
        scene::params::apply(settings, &mut scene).expect("a fitted value stays within its parameter's range");
        scene.formula.lod_bias += self.lod_offset;
        let previous = self.buffers.borrow_mut().take();
        let f = render_set(self.contract.as_ref().map(Kept::get), &scene, base, settings, [self.msaa, self.spp], previous)?;
        let sse = f
            .color
            .rgba
            .chunks_exact(4)
            .zip(&self.frame)
            .zip(&self.kept)
            .filter(|(_, &k)| k)
            .map(|((px, fr), _)| pixel_cost(px, fr))
            .sum();
        *self.buffers.borrow_mut() = Some(f);
        Ok(sse)
    }

    /// The colour of the last render.
    fn last(&self) -> Vec<u8> {
        self.buffers.borrow().as_ref().map(|f| f.color.rgba.clone()).expect("rendered")
    }

    /// The pixels where `a` and `b` (two renders of this level) differ, and the objective of
    /// `b` over them.
    fn changed_residual(&self, a: &[u8], b: &[u8]) -> (usize, f64) {
        let mut n = 0;
        let mut sse = 0.0;
        for (((pa, pb), fr), &k) in a.chunks_exact(4).zip(b.chunks_exact(4)).zip(&self.frame).zip(&self.kept) {
            if k && pa[..3] != pb[..3] {
                n += 1;
                sse += pixel_cost(pb, fr);
            }
        }
        (n, sse)
    }
}

/// The frame and the reference of one explanation at two levels: reduced (screening and
/// search) and full size (the best few refined, from explain's own contract).
pub struct Searcher<'a> {
    reduced: Level<'a>,
    coarse: Option<Level<'a>>,
    full: Level<'a>,
    evaluations: std::cell::Cell<usize>,
}

/// How many fits beyond their floor, per base hypothesis, are rendered and scored at full size
/// as hypotheses (those that gain the most for their floor).
pub const CONFIRMED: usize = 3;

/// How many of the parameters searched on the reduced frame are refined at full size (the
/// largest margins over their floors), besides those beyond their floor.
pub const REFINED: usize = 3;

impl<'a> Searcher<'a> {
    /// The levels of `frame` (of `scene`, its `ignored` pixels left out: empty for none):
    /// the reduced frame and a reduced contract, the coarse frame (for the numbers that move
    /// the whole frame), and the frame at full size with `contract` (explain's, at sample
    /// pattern `msaa`).
    pub fn new(frame: &Frame, ignored: &[bool], scene: &Scene, msaa: u32, contract: &'a reference::Contract) -> Result<Searcher<'a>, Error> {
        let [w, h] = scene.size;
        let divides = |r: u32| w % r == 0 && h % r == 0;
        let r = if divides(REDUCE) { REDUCE } else { 1 };
        let reduced = Level::reduced(frame, ignored, scene, r, true)?;
        let coarse = if divides(COARSE) { Some(Level::reduced(frame, ignored, scene, COARSE, false)?) } else { None };
        let full = Level {
            scene: scene.clone(),
            frame: frame.rgb.iter().map(|&p| crate::measure::frame::rgb8(p).map(|c| c as f32)).collect(),
            kept: (0..(w * h) as usize).map(|i| !ignored.get(i).copied().unwrap_or(false)).collect(),
            contract: Some(Kept::Borrowed(contract)),
            msaa,
            spp: 1,
            area: 1.0,
            lod_offset: 0.0,
            buffers: Default::default(),
        };
        Ok(Searcher { reduced, coarse, full, evaluations: Default::default() })
    }

    /// The level a parameter is screened and searched at: the reduced one, or the coarse one
    /// for a number that moves the whole frame (each of its renders is a new frame).
    fn level_of(&self, p: Param) -> &Level<'a> {
        match &self.coarse {
            // A level-of-detail bias changes the high frequencies a 4× box filter averages out.
            Some(c) if !from_contract(p) && p != Param::LodBias => c,
            _ => &self.reduced,
        }
    }

    /// Searches every parameter of `params` on `base` (the contract: none): each screened on
    /// its level (the reduced frame, or the coarse one for a number that moves the frame),
    /// those whose objective drops one probe away (at most [`SEARCHED`]) searched there, and
    /// the [`REFINED`] largest gains the contract serves refined at full size (the others it
    /// serves dropped: their reduced answer has no interval). Every parameter kept is
    /// returned, the largest gain for its floor first; [`Found::counts`] tells those beyond
    /// the noise floor.
    pub fn fit(&self, base: Mutants, params: &[Param], progress: &mut dyn FnMut(&str)) -> Result<Vec<Found>, Error> {
        // The objective at the scene's values, once per level.
        let mut at_scene: Vec<(usize, f64, Vec<u8>)> = vec![];
        let mut base_of = |level: &Level| -> Result<(f64, Vec<u8>), Error> {
            let key = level as *const Level as usize;
            if let Some((_, f0, rgba)) = at_scene.iter().find(|(l, _, _)| *l == key) {
                return Ok((*f0, rgba.clone()));
            }
            let f0 = self.objective(level, base, &[])?;
            at_scene.push((key, f0, level.last()));
            Ok((f0, level.last()))
        };
        let mut screened = vec![];
        for &p in params {
            let level = self.level_of(p);
            let Some(v0) = p.get(&level.scene) else { continue };
            progress(&format!("screening {p}"));
            let (f0, _) = base_of(level)?;
            let (lo, hi) = p.range(v0);
            let d = probe(p, v0);
            let side = |v: f64| -> Result<Option<f64>, Error> { if (lo..=hi).contains(&v) { self.objective(level, base, &[(p, v)]).map(Some) } else { Ok(None) } };
            let (fm, fp) = (side(v0 - d)?, side(v0 + d)?);
            // Per full-size pixel, so that the levels compare.
            let drop = (f0 - fm.unwrap_or(f64::INFINITY).min(fp.unwrap_or(f64::INFINITY))) * level.area;
            screened.push((p, v0, drop, f0, fm, fp));
        }
        screened.sort_by(|a, b| b.2.total_cmp(&a.2));
        let mut found = vec![];
        let mut frame_searched = 0;
        for &(p, v0, drop, f0, fm, fp) in screened.iter().take(SEARCHED) {
            if drop <= 0.0 || (!from_contract(p) && frame_searched == FRAME_SEARCHED) {
                continue;
            }
            frame_searched += !from_contract(p) as usize;
            progress(&format!("fitting {p}"));
            let level = self.level_of(p);
            let (_, at) = base_of(level)?;
            let (lo, hi) = p.range(v0);
            let d = probe(p, v0);
            found.push(self.search(level, base, p, v0, Start { v0, f0, fm, fp, step: d, lo, hi, whole: p.whole(), tol: d / 8.0 }, &at)?);
        }
        found.sort_by(|a, b| b.ratio().total_cmp(&a.ratio()));
        // The best few again at full size, with the frame's own sample pattern; the others the
        // contract serves are not reported (their reduced answer has no interval).
        let full_f0 = std::cell::OnceCell::new();
        let mut full_at_scene = vec![];
        let mut refined_n = 0;
        // Refined: the largest gains (a floor grows with the pixels a number reaches, so the
        // ratio would prefer numbers that change little).
        found.sort_by(|a, b| (b.objective[0] - b.objective[1]).total_cmp(&(a.objective[0] - a.objective[1])));
        found.retain(|f| !from_contract(f.param) || {
            refined_n += 1;
            refined_n <= REFINED
        });
        for f in found.iter_mut() {
            if !from_contract(f.param) {
                continue;
            }
            progress(&format!("refining {} at full size", f.param));
            let level = &self.full;
            if full_f0.get().is_none() {
                let _ = full_f0.set(self.objective(level, base, &[])?);
                full_at_scene = level.last();
            }
            let f0 = *full_f0.get().expect("set");
            let (p, v0) = (f.param, f.scene_value);
            let (lo, hi) = p.range(v0);
            // Around the reduced search's best: a probe either side of it.
            let d = probe(p, v0);
            let at = |v: f64| (lo..=hi).contains(&v).then_some(v);
            let (m, c, q) = (at(f.best - d), f.best, at(f.best + d));
            let fc = if c == v0 { f0 } else { self.objective(level, base, &[(p, c)])? };
            let fm = m.map(|v| self.objective(level, base, &[(p, v)])).transpose()?;
            let fq = q.map(|v| self.objective(level, base, &[(p, v)])).transpose()?;
            let evaluations = f.evaluations;
            let mut refined = self.search(level, base, p, v0, Start { v0: c, f0: fc, fm, fp: fq, step: d, lo, hi, whole: p.whole(), tol: d / 32.0 }, &full_at_scene)?;
            refined.objective[0] = f0;
            refined.evaluations += evaluations + 3;
            refined.full_size = true;
            *f = refined;
        }
        found.sort_by(|a, b| b.ratio().total_cmp(&a.ratio()));
        Ok(found)
    }

    /// The search of one parameter at `level` from `start`: its minimum, the noise floor there
    /// (from the pixels it changes from `at_scene`, the render at the scene's value), and its
    /// interval.
    fn search(&self, level: &Level, base: Mutants, p: Param, v0: f64, start: Start, at_scene: &[u8]) -> Result<Found, Error> {
        let before = self.evaluations.get();
        let (lo, hi) = p.range(v0);
        let mut f = |v: f64| self.objective(level, base, &[(p, v)]);
        let (best, fbest) = minimize(&mut f, start)?;
        // The full size pins the value down; the reduced frame only finds where it is.
        let d = probe(p, v0);
        let tol = if std::ptr::eq(level, &self.full) { d / 128.0 } else { d / 16.0 };
        // The best again, for the pixels it changes and what remains on them.
        self.objective(level, base, &[(p, best)])?;
        let (changed, residual) = level.changed_residual(at_scene, &level.last());
        let floor = noise_floor(residual, changed);
        // A parameter the full size refines needs no interval on the reduced frame.
        let reduced_only = !std::ptr::eq(level, &self.full) && from_contract(p);
        let interval = if reduced_only { [best; 2] } else { interval(&mut f, best, fbest + floor, tol, lo, hi, p.whole())? };
        // What the frame cannot tell: a step of the GPU's own resolution either side.
        let r = p.resolution();
        let interval = [(interval[0] - r).max(lo), (interval[1] + r).min(hi)];
        Ok(Found { param: p, scene_value: v0, best, objective: [start.f0, fbest], floor, interval, evaluations: 2 + self.evaluations.get() - before, full_size: false })
    }

    fn objective(&self, level: &Level, base: Mutants, settings: &[(Param, f64)]) -> Result<f64, Error> {
        self.evaluations.set(self.evaluations.get() + 1);
        level.objective(base, settings)
    }
}

/// `scene` — a contract's scene with `settings` applied — rendered with `mistakes`, the colour
/// alone: from `contract` where it serves them ([`changes_of`]), else afresh with the sample
/// pattern `[msaa, spp]`; into `previous`'s buffers.
pub fn render_set(contract: Option<&reference::Contract>, scene: &Scene, mistakes: Mutants, settings: &[(Param, f64)], [msaa, spp]: [u32; 2], previous: Option<reference::Frame>) -> Result<reference::Frame, Error> {
    match (changes_of(settings), contract) {
        (Some(also), Some(kept)) => kept.render_changed(scene, mistakes, also, previous),
        _ => {
            let settings = reference::Settings { outputs: reference::Outputs::COLOR, msaa, spp, mistakes, ..Default::default() };
            match previous {
                Some(p) => reference::render_reusing(scene, &settings, p),
                None => reference::render(scene, &settings),
            }
        }
    }
}

/// What a hypothesis with `settings` changes of its base's frame, when a kept contract serves
/// it (`None`: one of them moves the whole frame).
pub fn changes_of(settings: &[(Param, f64)]) -> Option<Changes> {
    settings.iter().map(|(p, _)| Changes::of_reach(p.reach())).try_fold(Changes::default(), |a, c| c.map(|c| a | c))
}

/// Whether a parameter renders from a kept contract (its reach is not the whole frame).
pub fn from_contract(p: Param) -> bool {
    p.reach() != Reach::Frame
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(f: impl Fn(f64) -> f64, v0: f64, step: f64, lo: f64, hi: f64, whole: bool) -> (f64, f64, usize) {
        let n = std::cell::Cell::new(0);
        let mut g = |v: f64| -> Result<f64, ()> {
            n.set(n.get() + 1);
            Ok(f(v))
        };
        let s = Start { v0, f0: f(v0), fm: Some(f(v0 - step)), fp: Some(f(v0 + step)), step, lo, hi, whole, tol: step / 32.0 };
        let (x, fx) = minimize(&mut g, s).unwrap();
        (x, fx, n.get())
    }

    #[test]
    fn minimize_finds_a_minimum_far_away_and_near() {
        // A kink (|v − 13.3|, as a cone's edge moving) and a parabola, either side of the start.
        for target in [13.3, 19.8, 20.4, 31.0] {
            let (x, _, n) = run(|v| (v - target).abs() + 0.1, 20.0, 1.0, 0.5, 89.5, false);
            assert!((x - target).abs() < 1.0 / 32.0, "{target}: {x}");
            assert!(n < 40, "{target}: {n} evaluations");
            let (x, _, _) = run(|v| (v - target).powi(2), 20.0, 1.0, 0.5, 89.5, false);
            assert!((x - target).abs() < 1.0 / 32.0, "{target}: {x}");
        }
        // At the range's end, and whole values.
        let (x, _, _) = run(|v| -v, 0.3, 0.02, 0.0, 0.5, false);
        assert!((x - 0.5).abs() < 1e-9, "{x}");
        let (x, _, _) = run(|v| (v - 10.0).abs(), 6.0, 1.0, 2.0, 12.0, true);
        assert_eq!(x, 10.0);
        // Nothing better than the start: the start.
        let (x, fx, _) = run(|v| (v - 20.0).powi(2), 20.0, 1.0, 0.5, 89.5, false);
        assert!((x - 20.0).abs() < 1.0 / 32.0 && fx < 1e-3, "{x}");
    }

    #[test]
    fn the_interval_is_where_the_objective_stays_within_the_threshold() {
        let mut f = |v: f64| -> Result<f64, ()> { Ok((v - 19.0).powi(2)) };
        let [a, b] = interval(&mut f, 19.0, 0.01, 1.0 / 32.0, 0.5, 89.5, false).unwrap();
        assert!((a - 18.9).abs() < 1.0 / 32.0 && (b - 19.1).abs() < 1.0 / 32.0, "{a} {b}");
        assert!(a <= 18.9 + 1e-9 && b >= 19.1 - 1.0 / 32.0);
        // Clipped by the range.
        let [a, b] = interval(&mut f, 19.0, 4.0, 1.0 / 32.0, 18.5, 89.5, false).unwrap();
        assert!(a == 18.5 && b >= 21.0 && b - 21.0 <= 2.0 / 16.0, "{a} {b}: a 16th of the half-interval, outside");
        let mut g = |v: f64| -> Result<f64, ()> { Ok((v - 7.0).abs()) };
        assert_eq!(interval(&mut g, 7.0, 1.5, 1.0, 2.0, 12.0, true).unwrap(), [6.0, 8.0]);
    }

    #[test]
    fn digits_follow_the_interval() {
        assert_eq!(digits_for(0.2), 1, "18.9–19.1: 19.0");
        assert_eq!(digits_for(0.02), 2);
        assert_eq!(digits_for(3.0), 0);
        assert_eq!(digits_for(0.0), 4);
        let mut fit = Fit {
            parameter: "spot.opening".into(),
            what: "",
            unit: "°",
            base: "contract".into(),
            scene_value: 20.0,
            fitted: 19.0123,
            interval: [18.9, 19.1],
            digits: digits_for(0.2),
            region: "lit",
            flip_before: 0.017,
            flip_after: 0.0004,
            within_before: 0.5,
            within_after: 1.0,
            objective: [0.0; 3],
            evaluations: 0,
            full_size: true,
        };
        assert_eq!(fit.value_text(), "19.0° (18.9–19.1)");
        assert_eq!(fit.sentence(), "spot.opening ≈ 19.0° (18.9–19.1; the scene says 20.0°): lit FLIP 0.0170 → 0.0004, 100.0 % of the lit region within one step");
        assert!(fit.holds(19.05) && !fit.holds(20.0));
        fit.scene_value = 0.25;
        assert!(fit.sentence().contains("the scene says 0.25°"));
    }
}
