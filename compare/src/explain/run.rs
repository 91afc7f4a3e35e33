//! `compare explain`: which known mistakes (and which variants) explain a frame that differs
//! from the contract.
//!
//! Given a frame of a scene (Verity's realtime renderer's, or another program's screenshot at
//! the scene's size and camera), the reference renders the scene under the contract and under
//! every entry of the catalogue (`scene::mutants`) that can change it ([`Mutant::applies_to`]:
//! only the effects the scene calls for are simulated), each as its own alternative evaluation
//! (`reference::mistakes`). The catalogue holds mistakes and **variants** (the choices the
//! statement leaves open): a variant is searched like a mistake but reported apart.
//!
//! **Explained means: the gate passes.** A hypothesis explains the frame exactly when the gate,
//! with the scene's bounds in the thresholds file (`compare/thresholds.toml` by default), would
//! pass the frame against that hypothesis's reference: the whole frame's FLIP mean, the
//! interior within one step, and every region's bound (`lit`, `glass`, `halos`, and
//! `highlights`, where the specular term is a visible share of the colour). Halo IoU and object
//! ids need the frame's own masks, which a screenshot has not, so they are not checked here.
//! The verdict:
//! - **conforms**: the contract passes, or the contract with variants only (a correct frame;
//!   its variants are named), exit 0;
//! - **explained**: a hypothesis with mistakes passes (the fewest mistakes that do), exit 0;
//! - **not explained**: nothing passes (the closest by FLIP is shown), exit 1.
//!
//! The search: the contract and every single entry; when none passes, a beam search over
//! combinations of up to [`MAX_ENTRIES`] entries ([`grow`]: the [`BEAM`] closest sets of each
//! size grow by one entry, pruned by the regions each entry changes and by the choices a build
//! makes once; the closest set also by two entries at once where they work together,
//! [`crate::predict`]), until a set passes; then the best passing set is checked for a mistake
//! the frame shows that it leaves out ([`complete`]). Hypotheses whose frames agree (FLIP within
//! [`TIE`] and the same verdict) are folded into one row: the frame cannot tell them apart.
//!
//! The regions are the contract's (its mask frame for both sides), so a frame from any program
//! can be explained. Pixels under `--ignore` rectangles (a UI panel over the frame) are taken
//! from each hypothesis's reference before it is compared, so they count in no region and
//! spread no FLIP error into their neighbours. With `msaa = 4` the reference renders the GPU's
//! 4× MSAA pattern (the original's framebuffer), so that edges compare edge for edge.

use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

use scene::mutants::{Kind, Mutant, Mutants};
use scene::{Effects, Scene};

use scene::params::Param;

pub use crate::fit::{Fit, FitValue, Searched};
use crate::flip::FlipMap;
pub use crate::score::RegionScore;
use crate::score::Judge;
use crate::frame::{Frame, FrameError};
use crate::gate::{Bounds, Thresholds};
use crate::html::esc;
use crate::masks::{regions, Masks};
use crate::metrics::{self, DEFAULT_TOLERANCE};
use crate::predict::{Predictor, PREDICTED};

/// Hypotheses whose FLIP means differ by at most this much (and that the gate judges alike)
/// are tied: the frame cannot tell them apart (e.g. a spot axis reversed, or lights left in
/// world space, when either way the cones point away from everything seen; or the many
/// mistakes that change nothing in this frame, tied with the contract).
pub const TIE: f64 = 1e-5;

/// The gate's thresholds as bundled (the default bounds).
const THRESHOLDS: &str = include_str!("../thresholds.toml");

/// A rectangle of the frame to leave out (`--ignore X,Y,W,H`: a UI panel over the frame).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Rect {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width.
    pub w: u32,
    /// Height.
    pub h: u32,
}

impl Rect {
    /// Parses `X,Y,W,H` (pixels, from the top-left corner; W and H at least 1).
    pub fn parse(s: &str) -> Result<Rect, String> {
        let v: Vec<u32> = s.split(',').map(|p| p.trim().parse::<u32>()).collect::<Result<_, _>>().map_err(|_| format!("{s:?}: expected X,Y,W,H in whole pixels, e.g. 0,0,320,400"))?;
        match v[..] {
            [x, y, w, h] if w > 0 && h > 0 => Ok(Rect { x, y, w, h }),
            [_, _, _, _] => Err(format!("{s:?}: the width and height must be at least 1")),
            _ => Err(format!("{s:?}: expected four numbers X,Y,W,H")),
        }
    }

    /// Whether pixel `(x, y)` is inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x && y >= self.y && x - self.x < self.w && y - self.y < self.h
    }
}

impl std::fmt::Display for Rect {
    /// `X,Y,W,H`, as `--ignore` takes it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{},{},{}", self.x, self.y, self.w, self.h)
    }
}

/// One entry of the catalogue a hypothesis holds, as a student reads it.
#[derive(Clone, Debug, Serialize)]
pub struct Entry {
    /// Its name (`--inject NAME`).
    pub name: &'static str,
    /// Mistake or variant.
    pub kind: Kind,
    /// The requirement it breaks (E1–E22, annex B); for a variant, what the statement leaves
    /// open.
    pub breaks: &'static str,
    /// What it is, in words.
    pub what: &'static str,
}

impl Entry {
    fn of(m: Mutant) -> Entry {
        Entry { name: m.name(), kind: m.kind(), breaks: m.breaks(), what: m.models() }
    }
}

/// One hypothesis: the contract, or the contract with one or two entries of the catalogue.
#[derive(Clone, Debug, Serialize)]
pub struct Hypothesis {
    /// `contract`, an entry's name, or two joined by `+`.
    pub name: String,
    /// The mistakes it holds (empty for the contract and for variants alone).
    pub mistakes: Vec<Mutant>,
    /// The variants it holds.
    pub variants: Vec<Mutant>,
    /// Whether the gate passes the frame against this hypothesis's reference.
    pub passes: bool,
    /// The gate's failures when it does not (`lit.flip_mean = 0.021 is 0.006 above …`).
    pub failures: Vec<String>,
    /// FLIP mean over the whole frame.
    pub flip_mean: f64,
    /// Share of interior pixels within one 8-bit step.
    pub interior_within_tolerance: f64,
    /// How much better than the contract it explains the frame: the contract's FLIP mean minus
    /// its own (positive: better).
    pub gain: f64,
    /// Per region.
    pub regions: Vec<RegionScore>,
    /// Numbers set to other values than the scene's (fitted: [`crate::fit`]); empty for a
    /// hypothesis of the catalogue alone.
    pub fits: Vec<FitValue>,
    /// Seconds to render and compare it.
    pub seconds: f64,
    /// It passes, but it leaves out an entry the frame shows: the same set with one more entry
    /// also passes and brings more pixels within one step, losing none ([`grow`]). It ranks
    /// after the passing sets that are complete.
    pub incomplete: bool,
}

impl Hypothesis {
    /// Whether it holds variants and no mistake (a correct frame's other conventions).
    pub fn variants_only(&self) -> bool {
        self.mistakes.is_empty() && self.fits.is_empty() && !self.variants.is_empty()
    }

    /// How many things it says are off: its mistakes and its fitted numbers (a number off is
    /// a mistake too).
    pub fn faults(&self) -> usize {
        self.mistakes.len() + self.fits.len()
    }

    /// Its mistakes, variants and fitted numbers, counted.
    pub fn size(&self) -> usize {
        self.mistakes.len() + self.variants.len() + self.fits.len()
    }

    /// The name of its entries of the catalogue alone (`contract` without any): the
    /// hypothesis its fits were fitted on.
    pub fn base_name(&self) -> String {
        Mutants::of(&self.members()).to_string()
    }

    /// Its mistakes and variants, in catalogue order.
    pub fn members(&self) -> Vec<Mutant> {
        let mut v: Vec<Mutant> = self.mistakes.iter().chain(&self.variants).copied().collect();
        v.sort_by_key(|&m| m as usize);
        v
    }
}

/// A row of the folded ranking: hypotheses the frame cannot tell apart, the first standing
/// for them.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The hypotheses' names, the representative first.
    pub hypotheses: Vec<String>,
    /// The representative's FLIP mean.
    pub flip_mean: f64,
    /// Whether the gate passes them.
    pub passes: bool,
    /// Whether they pass but leave out an entry the frame shows ([`Hypothesis::incomplete`]).
    pub incomplete: bool,
}

/// What the frame is, in the gate's words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The contract, or the contract with variants only, passes: a correct frame.
    Conforms,
    /// A hypothesis with mistakes passes: the frame holds them.
    Explained,
    /// No hypothesis passes.
    NotExplained,
}

/// What `explain` found.
#[derive(Clone, Debug, Serialize)]
pub struct Explanation {
    /// The frame explained.
    pub frame: PathBuf,
    /// The scene's name.
    pub scene: String,
    /// The gate's case whose bounds apply (`scene/mode`).
    pub case: String,
    /// Width and height.
    pub size: [u32; 2],
    /// The reference's sample pattern: 1 (pixel centres) or 4 (4× MSAA).
    pub msaa: u32,
    /// Rectangles left out of the comparison.
    pub ignored: Vec<Rect>,
    /// The gate's bounds the hypotheses are judged by.
    pub bounds: Bounds,
    /// Conforms, explained, or not explained.
    pub verdict: Verdict,
    /// Whether the verdict is not [`Verdict::NotExplained`].
    pub explained: bool,
    /// The closest hypothesis's name.
    pub closest: String,
    /// Its mistakes and variants, as a student reads them.
    pub entries: Vec<Entry>,
    /// The others that explain the frame as well as the closest one (FLIP mean within
    /// [`TIE`], the same verdict): entries this frame cannot tell apart.
    pub tied: Vec<String>,
    /// Whether combinations were tried (no single hypothesis passed): the beam search.
    pub pairs_tried: bool,
    /// Every hypothesis tried, best first (the contract among them, as `contract`).
    pub hypotheses: Vec<Hypothesis>,
    /// The ranking folded: hypotheses that tie in one row.
    pub rows: Vec<Row>,
    /// The numbers fitted beyond the noise floor (each on its base hypothesis: the contract, or
    /// the closest entries of the catalogue), best first; the closest hypothesis's are
    /// [`Explanation::closest_fits`].
    pub fits: Vec<Fit>,
    /// Every number the fits searched (after the screening), with what the search found,
    /// those that reached the noise floor or not, the largest gain for its floor first.
    pub fits_searched: Vec<Searched>,
    /// Seconds in all.
    pub seconds: f64,
}

impl Explanation {
    /// The contract's hypothesis.
    pub fn contract(&self) -> &Hypothesis {
        self.hypotheses.iter().find(|h| h.size() == 0).expect("the contract is always tried")
    }

    /// The fits of hypothesis `h`, as reported.
    pub fn fits_of(&self, h: &Hypothesis) -> Vec<&Fit> {
        let base = h.base_name();
        h.fits.iter().filter_map(|v| self.fits.iter().find(|f| f.base == base && f.parameter == v.parameter)).collect()
    }

    /// The closest hypothesis's fits.
    pub fn closest_fits(&self) -> Vec<&Fit> {
        self.fits_of(&self.hypotheses[0])
    }

    /// The hypothesis standing for `row` (its first).
    pub fn hypothesis_of(&self, row: &Row) -> &Hypothesis {
        self.hypotheses.iter().find(|h| h.name == row.hypotheses[0]).expect("a row's hypotheses are tried")
    }

    /// `row` as the table and the viewer's panel name it: its first hypothesis, `[variant]`
    /// when it holds variants alone, and how many more it stands for.
    pub fn row_label(&self, row: &Row) -> String {
        let h = self.hypothesis_of(row);
        let tag = if h.variants_only() { " [variant]" } else { "" };
        match row.hypotheses.len() {
            1 => format!("{}{tag}", h.name),
            n => format!("{}{tag} (= {} more)", h.name, n - 1),
        }
    }

    /// The verdict in a sentence: "conforms, with the variant ambient-not-spotted".
    pub fn sentence(&self) -> String {
        let best = &self.hypotheses[0];
        let names = |v: &[Mutant]| v.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ");
        let with_variants = if best.variants.is_empty() {
            String::new()
        } else {
            format!(", with the variant{} {}", if best.variants.len() > 1 { "s" } else { "" }, names(&best.variants))
        };
        let fits: Vec<String> = self.closest_fits().iter().map(|f| f.sentence()).collect();
        let by = match (best.mistakes.is_empty(), fits.is_empty()) {
            (false, true) => names(&best.mistakes),
            (true, false) => fits.join("; "),
            _ => format!("{} and {}", names(&best.mistakes), fits.join("; ")),
        };
        match self.verdict {
            Verdict::Conforms => format!("conforms{with_variants}"),
            Verdict::Explained => format!("explained by {by}{with_variants}"),
            Verdict::NotExplained => format!("not explained: no hypothesis passes the gate; closest {}", best.name),
        }
    }

    /// The short table `compare explain` prints: the verdict, what each named entry is, and the
    /// folded ranking.
    pub fn table(&self) -> String {
        let best = &self.hypotheses[0];
        let c = self.contract();
        let mut s = format!(
            "{}: FLIP {:.4}, {:.2} % within 1/255; the contract: FLIP {:.4}{}\n",
            self.sentence(),
            best.flip_mean,
            best.interior_within_tolerance * 100.0,
            c.flip_mean,
            if c.passes { String::new() } else { format!(" (fails: {})", c.failures.join("; ")) }
        );
        for e in &self.entries {
            s += &format!("  {}: {} — {}\n", e.name, if e.kind == Kind::Variant { format!("variant ({})", e.breaks) } else { e.breaks.to_owned() }, e.what);
        }
        for f in self.closest_fits() {
            s += &format!("  {}: {} (fitted on {}, {} renders{})\n", f.parameter, f.what, f.base, f.evaluations, if f.full_size { ", refined at full size" } else { " on a reduced frame" });
        }
        if !self.tied.is_empty() {
            s += &format!("  the frame cannot tell it from: {}\n", self.tied.join(", "));
        }
        if self.closest_fits().is_empty() {
            s += &match (self.fits.first(), self.fits_searched.is_empty()) {
                (Some(f), _) => format!("  a fit beyond the noise floor, not the closest: {} (on {})\n", f.sentence(), f.base),
                (None, false) => format!("  no number fits beyond the noise floor; the closest: {}\n", self.fits_searched[0].summary()),
                (None, true) => String::new(),
            };
        }
        s += &format!("{:<4} {:<44} {:>8} {:>9} {:>9} {:>5}  regions (FLIP)\n", "rank", "hypothesis", "FLIP", "interior", "gain", "gate");
        for (i, row) in self.rows.iter().enumerate() {
            let h = self.hypothesis_of(row);
            let regions: Vec<String> = h.regions.iter().filter(|r| r.region != "all").map(|r| format!("{} {:.4}", r.region, r.flip_mean)).collect();
            s += &format!(
                "{:<4} {:<44} {:>8.5} {:>8.3}% {:>+9.5} {:>5}  {}\n",
                i + 1,
                self.row_label(row),
                h.flip_mean,
                h.interior_within_tolerance * 100.0,
                h.gain,
                if h.passes { "pass" } else { "fail" },
                regions.join(", ")
            );
        }
        s
    }
}

/// Why a frame cannot be explained.
#[derive(Debug, thiserror::Error)]
pub enum ExplainError {
    /// The frame cannot be read.
    #[error("cannot read the frame: {0}")]
    Frame(#[from] FrameError),
    /// The frame is not the scene's size.
    #[error("{} is {}x{}, the scene renders {}x{}: save the frame at the scene's size (or pass --size WxH); a window's screenshot must be its drawing area alone, without its title bar or borders", .path.display(), .frame[0], .frame[1], .scene[0], .scene[1])]
    Size {
        /// The frame.
        path: PathBuf,
        /// Its size.
        frame: [u32; 2],
        /// The scene's.
        scene: [u32; 2],
    },
    /// Every pixel the comparison looks at has one colour.
    #[error("{} is blank: every pixel outside the ignored rectangles is ({}, {}, {}); a window captured before it drew, or a screenshot of another window?", .path.display(), .rgb[0], .rgb[1], .rgb[2])]
    Blank {
        /// The frame.
        path: PathBuf,
        /// Its one colour, 8-bit.
        rgb: [u8; 3],
    },
    /// The ignored rectangles leave nothing to compare, or one lies outside the frame.
    #[error("--ignore {rect}: {why}")]
    Ignore {
        /// The rectangle as given.
        rect: String,
        /// Why.
        why: String,
    },
    /// The reference failed.
    #[error("the reference ({hypothesis}): {source}")]
    Reference {
        /// The hypothesis it rendered.
        hypothesis: String,
        /// Why.
        source: reference::Error,
    },
    /// The page or its pictures cannot be written.
    #[error("{}: {source}", .path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A picture of the page cannot be encoded.
    #[error(transparent)]
    Png(#[from] crate::report::PngWriteError),
    /// An error map of the page cannot be written.
    #[error(transparent)]
    Map(#[from] crate::maps::MapWriteError),
}

/// The bundled thresholds (`compare/thresholds.toml` as built).
pub fn bundled_thresholds() -> Thresholds {
    toml::from_str(THRESHOLDS).expect("the bundled thresholds parse (tested)")
}

/// The gate's case of a frame of `scene` (its overrides applied): `scene/mode`, or
/// `scene/default` without lighting.
pub fn case_of(scene: &Scene) -> String {
    match &scene.lighting {
        Some(l) if Effects::of(scene).lighting.is_some() => format!("{}/{}", scene.name, crate::report::mode_name(l.shading, l.blinn, l.spot)),
        _ => format!("{}/default", scene.name),
    }
}

/// The gate's bounds for a frame of `scene` in `thresholds`.
pub fn bounds_of(scene: &Scene, thresholds: &Thresholds) -> Bounds {
    thresholds.bounds(&scene.name, &case_of(scene))
}

/// The entries of the catalogue that can change a frame of `scene` (in catalogue order):
/// mistakes and variants.
pub fn candidates(scene: &Scene) -> Vec<Mutant> {
    Mutant::ALL.iter().copied().filter(|m| m.applies_to(scene)).collect()
}

/// The regions a frame of `scene` is judged over, from its contract's reference render (its
/// masks and its specular term), without the `ignored` pixels (empty: none); only the regions
/// with pixels.
pub fn contract_regions(scene: &Scene, contract: &reference::Frame, ignored: &[bool]) -> Vec<(&'static str, Vec<bool>)> {
    let masks = Masks::from_image(&contract.masks);
    let lit = crate::report::lit_objects(scene);
    let mut named = regions(&masks, &masks, &lit).named;
    if let Some(h) = crate::backends::highlights_of(scene, contract) {
        crate::masks::push_highlights(&mut named, &h);
    }
    for (_, sel) in named.iter_mut() {
        for (k, &ig) in sel.iter_mut().zip(ignored) {
            *k &= !ig;
        }
    }
    named.into_iter().filter(|(_, s)| s.iter().any(|&b| b)).collect()
}

/// The cases explain's benches draw (`benches/explain.rs`, `benches/foreign.rs`): the lighting
/// scene in all 18 modes (Flat, Gouraud, Phong × Phong or Blinn highlights × no spot, OpenGL,
/// Direct3D, in that order), then the stencil scene; `quick`: the lighting scene's
/// Phong/Blinn/Direct3D and Gouraud/Phong/OpenGL modes only. Each at `size`: its name
/// (`lighting/MODE`, `stencil/default`), its file and its overrides.
pub fn bench_cases(quick: bool, size: [u32; 2]) -> Vec<(String, PathBuf, scene::Overrides)> {
    use scene::{Overrides, Shading, SpotModel};
    let scenes = scene::bundled_scenes();
    let mode = |shading: Shading, blinn: bool, spot: SpotModel| Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), size: Some(size), camera: None, set: vec![] };
    let mut cases = vec![];
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                if quick && !matches!((shading, blinn, spot), (Shading::Phong, true, SpotModel::Direct3D) | (Shading::Gouraud, false, SpotModel::OpenGl)) {
                    continue;
                }
                cases.push((format!("lighting/{}", crate::report::mode_name(shading, blinn, spot)), scenes[0].clone(), mode(shading, blinn, spot)));
            }
        }
    }
    cases.push(("stencil/default".into(), scenes[1].clone(), Overrides { size: Some(size), ..Default::default() }));
    cases
}

/// Options of [`explain`].
pub struct ExplainOptions<'a> {
    /// The frame (PNG or EXR) at the scene's size.
    pub frame: &'a Path,
    /// The scene, its overrides applied (the mode the frame was drawn in).
    pub scene: &'a Scene,
    /// The gate (default: the bundled `compare/thresholds.toml`).
    pub thresholds: Option<&'a Thresholds>,
    /// The reference's sample pattern: 1, or 4 for a frame drawn with 4× MSAA.
    pub msaa: u32,
    /// Rectangles of the frame to leave out (a UI panel).
    pub ignore: &'a [Rect],
    /// Folder for the page (`index.html`, `explain.json`, the pictures); none: no page.
    pub out: Option<&'a Path>,
    /// Progress: (hypotheses done, hypotheses planned, what now).
    pub progress: &'a mut dyn FnMut(usize, usize, &str),
    /// Whether to fit the scene's numbers too ([`crate::fit`]; `--no-fits` leaves them out).
    pub fits: bool,
}

/// Renders the contract's reference of `scene` (its colour, masks and specular term: the
/// regions), kept for the hypotheses ([`reference::Contract`]).
fn render_contract(scene: &Scene, msaa: u32) -> Result<(reference::Frame, reference::Contract), ExplainError> {
    let settings = reference::Settings { outputs: reference::Outputs::COMPARE, msaa, ..Default::default() };
    reference::render_contract(scene, &settings).map_err(|source| ExplainError::Reference { hypothesis: "contract".into(), source })
}

/// Renders the reference of `scene` with `mistakes` from `contract` (the blocks they change
/// traced again), into `previous`'s buffers.
fn render(contract: &reference::Contract, scene: &Scene, mistakes: Mutants, previous: Option<reference::Frame>) -> Result<reference::Frame, ExplainError> {
    contract.render(scene, mistakes, previous).map_err(|source| ExplainError::Reference { hypothesis: mistakes.to_string(), source })
}

/// Renders each of `sets` from the contract, one after the other, each into the previous one's
/// buffers (the reference parallelises within a frame): the colour and the seconds of each.
#[allow(clippy::type_complexity)]
fn render_all(scene: &Scene, contract: &reference::Contract, sets: Vec<Vec<Mutant>>, progress: &mut dyn FnMut(usize, usize, &str), done: usize, total: usize) -> Result<Vec<(Vec<Mutant>, Vec<u8>, f64)>, ExplainError> {
    let mut buffers: Option<reference::Frame> = None;
    let mut rendered = Vec::with_capacity(sets.len());
    for (i, set) in sets.into_iter().enumerate() {
        let name = Mutants::of(&set).to_string();
        progress(done + i, total, &name);
        let t = Instant::now();
        let r = render(contract, scene, Mutants::of(&set), buffers.take())?;
        rendered.push((set, r.color.rgba.clone(), t.elapsed().as_secs_f64()));
        buffers = Some(r);
    }
    progress(done + rendered.len(), total, "comparing");
    Ok(rendered)
}

/// Scores the frame against each of `rendered` in parallel, each from the contract's
/// comparison ([`Judge`]).
fn score_all(judge: &Judge, rendered: &[(Vec<Mutant>, Vec<u8>, f64)]) -> Vec<Hypothesis> {
    use rayon::prelude::*;
    rendered
        .par_iter()
        .map(|(set, rgba, render_seconds)| {
            let t = Instant::now();
            let (scores, failures, _) = judge.score(rgba);
            hypothesis(set.clone(), scores, failures, render_seconds + t.elapsed().as_secs_f64())
        })
        .collect()
}

/// Explains the frame in file `opts.frame`: every hypothesis, best first.
pub fn explain(opts: &mut ExplainOptions) -> Result<Explanation, ExplainError> {
    let frame = Frame::load(opts.frame)?;
    explain_frame(&frame, opts)
}

/// Per pixel, whether one of `rects` covers it (empty when there are none); an error for a
/// rectangle outside the frame or rectangles that cover all of it.
fn ignored_pixels(rects: &[Rect], size: [u32; 2]) -> Result<Vec<bool>, ExplainError> {
    if rects.is_empty() {
        return Ok(vec![]);
    }
    let [w, h] = size;
    for r in rects {
        if r.x >= w || r.y >= h {
            return Err(ExplainError::Ignore { rect: r.to_string(), why: format!("it starts outside the {w}x{h} frame") });
        }
    }
    let mask: Vec<bool> = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| rects.iter().any(|r| r.contains(x, y))).collect();
    if mask.iter().all(|&k| k) {
        return Err(ExplainError::Ignore { rect: rects[0].to_string(), why: "the rectangles cover the whole frame: nothing is left to compare".into() });
    }
    Ok(mask)
}

/// Explains `frame` (already read; `opts.frame` only names it): every hypothesis, best first.
pub fn explain_frame(frame: &Frame, opts: &mut ExplainOptions) -> Result<Explanation, ExplainError> {
    let start = Instant::now();
    let scene = opts.scene;
    if [frame.width, frame.height] != scene.size {
        return Err(ExplainError::Size { path: opts.frame.to_path_buf(), frame: [frame.width, frame.height], scene: scene.size });
    }
    let ignored = ignored_pixels(opts.ignore, scene.size)?;
    let mut seen = frame.rgb.iter().enumerate().filter(|(i, _)| !ignored.get(*i).copied().unwrap_or(false)).map(|(_, &p)| crate::frame::rgb8(p));
    let first = seen.next().expect("some pixel is not ignored");
    if seen.all(|p| p == first) {
        return Err(ExplainError::Blank { path: opts.frame.to_path_buf(), rgb: first });
    }
    let bundled;
    let thresholds = match opts.thresholds {
        Some(t) => t,
        None => {
            bundled = bundled_thresholds();
            &bundled
        }
    };
    let bounds = bounds_of(scene, thresholds);
    let msaa = opts.msaa;
    let singles = candidates(scene);
    let total = 1 + singles.len();
    (opts.progress)(0, total, "contract");

    let t = Instant::now();
    let (contract, kept) = render_contract(scene, msaa)?;
    // The contract's comparison (regions, FLIP, tile sums) on a thread of its own while the
    // singles are rendered: the two overlap where either leaves a core idle.
    let (judged, rendered) = std::thread::scope(|threads| {
        let judging = threads.spawn(|| {
            let regions = contract_regions(scene, &contract, &ignored);
            let mut judge = Judge::new(frame, &ignored, &regions, bounds.clone());
            let (scores, failures, contract_flip) = judge.score_as_base(&contract.color.rgba);
            (judge, hypothesis(vec![], scores, failures, t.elapsed().as_secs_f64()), contract_flip, regions)
        });
        let rendered = render_all(scene, &kept, singles.iter().map(|&m| vec![m]).collect(), opts.progress, 1, total);
        (judging.join().expect("the contract's comparison does not panic"), rendered)
    });
    let (judge, contract_row, contract_flip, regions) = judged;
    let rendered = rendered?;
    // What each entry changes of the contract's frame, by region (the search's pruning).
    let reach = reach_of(&rendered, &contract.color.rgba, &regions);
    let mut hypotheses = vec![contract_row];
    hypotheses.extend(score_all(&judge, &rendered));
    rank(&mut hypotheses);
    // No single hypothesis passes: a beam search over sets of entries ([`grow`]), with pairs
    // predicted from the singles' changes at a sample of the pixels ([`Predictor`]).
    let pairs_tried = !hypotheses[0].passes && !singles.is_empty();
    if pairs_tried {
        let frame8 = frame.rgb8_pixels();
        let singles: Vec<(Mutant, &[u8])> = rendered.iter().filter(|(set, _, _)| reach.iter().any(|(m, _)| set[..] == [*m])).map(|(set, rgba, _)| (set[0], &rgba[..])).collect();
        let predictor = Predictor::new(&frame8, &contract.color.rgba, &ignored, &singles);
        drop(rendered);
        grow(scene, &kept, &judge, &reach, (&predictor, &contract.color.rgba, &frame8, &ignored), &mut hypotheses, opts.progress, total)?;
    }
    complete(scene, &kept, &judge, &reach, &mut hypotheses, opts.progress, total)?;
    let (fits, fits_searched) = if opts.fits { fit_numbers(frame, &ignored, scene, msaa, &kept, &judge, &mut hypotheses, opts.progress, total)? } else { (vec![], vec![]) };
    let contract_fm = hypotheses.iter().find(|h| h.size() == 0).map_or(0.0, |h| h.flip_mean);
    for h in &mut hypotheses {
        h.gain = contract_fm - h.flip_mean;
    }
    let best = &hypotheses[0];
    let verdict = match (best.passes, best.faults() == 0) {
        (true, true) => Verdict::Conforms,
        (true, false) => Verdict::Explained,
        (false, _) => Verdict::NotExplained,
    };
    let rows = fold(&hypotheses);
    let e = Explanation {
        frame: opts.frame.to_path_buf(),
        scene: scene.name.clone(),
        case: case_of(scene),
        size: scene.size,
        msaa,
        ignored: opts.ignore.to_vec(),
        bounds,
        verdict,
        explained: verdict != Verdict::NotExplained,
        closest: best.name.clone(),
        entries: best.members().into_iter().map(Entry::of).collect(),
        tied: rows[0].hypotheses[1..].to_vec(),
        pairs_tried,
        rows,
        hypotheses,
        fits,
        fits_searched,
        seconds: start.elapsed().as_secs_f64(),
    };
    if let Some(out) = opts.out {
        // The closest hypothesis rendered again (cheaper than keeping every frame).
        let closest = render_hypothesis(&kept, scene, &e.hypotheses[0], msaa)?;
        let (_, _, closest_flip) = judge.score(&closest.color.rgba);
        write_page(out, &e, frame, &contract.color, &contract_flip, &closest.color, &closest_flip)?;
    }
    Ok(e)
}

/// The most entries (mistakes and variants) a hypothesis of the search holds: builds carry two
/// to four mistakes, and a variant or two beside them.
pub const MAX_ENTRIES: usize = 5;

/// The beam's width: how many sets of each size the search grows by one entry.
pub const BEAM: usize = 5;

/// The regions a hypothesis fails in (from its failures, "… (lit)"); `None` where it fails on
/// the whole frame or its interior, which any entry may mend.
fn failing_regions(h: &Hypothesis) -> Option<Vec<&str>> {
    let mut out = vec![];
    for f in &h.failures {
        let region = f.rsplit_once(" (").map_or("all", |(_, r)| r.trim_end_matches(')'));
        if region == "all" || region == "interior" {
            return None;
        }
        out.push(region);
    }
    Some(out)
}

/// `members` (in catalogue order) with `m` added, in catalogue order; `None` where `m` cannot be
/// in one build with them (`Mutant::combines_with`, also `m` itself among them).
fn with_entry(members: &[Mutant], m: Mutant) -> Option<Vec<Mutant>> {
    if !members.iter().all(|&p| p.combines_with(m)) {
        return None;
    }
    let mut set = members.to_vec();
    set.push(m);
    set.sort_by_key(|&m| m as usize);
    Some(set)
}

/// The beam search over combinations of the catalogue's entries, when no single one explains
/// the frame: the [`BEAM`] closest sets of each size grow by one more entry, up to
/// [`MAX_ENTRIES`], until a set passes the gate. An entry joins a set only where it can help:
/// alone, it changed some region of the frame, and that region still fails with the set
/// (pruned by the regions each changes); never two answers to one
/// choice (`Mutant::combines_with`); a set is kept to grow only where it improves on the set it
/// grew from. Entries that work together (mistakes that compensate, each alone further from the
/// frame) join two at once: the contract (whose frame is `contract`) and then the closest set
/// of each step also grow by the pairs predicted to explain what they leave out of the frame
/// (`frame8`, without the `ignored` pixels), from the changes the `singles` make to the
/// contract's frame and the set's children (rendered in the step before) to the set's
/// ([`Predictor::pairs`]). Every set tried is added to `hypotheses`, ranked again.
#[allow(clippy::too_many_arguments)]
fn grow(
    scene: &Scene,
    kept: &reference::Contract,
    judge: &Judge,
    reach: &[(Mutant, Vec<&'static str>)],
    (singles, contract, frame8, ignored): (&Predictor, &[u8], &[[u8; 3]], &[bool]),
    hypotheses: &mut Vec<Hypothesis>,
    progress: &mut dyn FnMut(usize, usize, &str),
    total: usize,
) -> Result<(), ExplainError> {
    use std::collections::HashSet;
    // `reach`: what each entry changes, alone (an entry that helps together with others may
    // not alone: a dimmer cone on a frame that is brighter everywhere).
    let mut beam: Vec<Hypothesis> = distinct(hypotheses.iter().filter(|h| h.size() == 1 && h.fits.is_empty() && reach.iter().any(|(m, _)| h.members() == [*m])).cloned().collect());
    let mut seen: HashSet<Mutants> = hypotheses.iter().map(|h| Mutants::of(&h.members())).collect();
    let mut done = total;
    // Two entries at once: on the contract first, then on the closest set of each step, as the
    // singles change the contract's frame and as its children (rendered in that step) change
    // its own.
    let contract_flip = hypotheses.iter().find(|h| h.size() == 0).map_or(f64::INFINITY, |h| h.flip_mean);
    /// A set that grows by pairs: its entries, FLIP mean, frame (RGBA) and its children's changes.
    struct PairBase {
        members: Vec<Mutant>,
        flip: f64,
        frame: Vec<u8>,
        children: Option<Predictor>,
    }
    let mut base = Some(PairBase { members: vec![], flip: contract_flip, frame: contract.to_vec(), children: None });
    // Each step's sets are larger than the sets they grew from: at most MAX_ENTRIES − 1 steps.
    loop {
        let mut sets: Vec<(Vec<Mutant>, f64)> = vec![];
        if let Some(PairBase { members, flip, frame, children }) = base.take().filter(|b| b.members.len() + 2 <= MAX_ENTRIES) {
            for pair in [Some(singles), children.as_ref()].into_iter().flatten().flat_map(|p| p.pairs(&frame, &members, PREDICTED)) {
                let Some(set) = with_entry(&members, pair[0]).and_then(|s| with_entry(&s, pair[1])) else { continue };
                if seen.insert(Mutants::of(&set)) {
                    sets.push((set, flip));
                }
            }
        }
        for parent in beam.iter().filter(|p| p.size() < MAX_ENTRIES) {
            let members = parent.members();
            let failing = failing_regions(parent);
            for (m, reached) in reach {
                if failing.as_ref().is_some_and(|f| !reached.iter().any(|r| f.contains(r))) {
                    continue;
                }
                let Some(set) = with_entry(&members, *m) else { continue };
                if seen.insert(Mutants::of(&set)) {
                    sets.push((set, parent.flip_mean));
                }
            }
        }
        if sets.is_empty() {
            break;
        }
        let parents: Vec<f64> = sets.iter().map(|s| s.1).collect();
        let n = sets.len();
        let rendered = render_all(scene, kept, sets.into_iter().map(|s| s.0).collect(), progress, done, done + n)?;
        done += n;
        let scored = score_all(judge, &rendered);
        // The closest parent, its frame and its children's, for the next step's pairs.
        if let Some(best) = beam.first().filter(|b| b.size() + 2 <= MAX_ENTRIES) {
            let members = best.members();
            let children: Vec<(Mutant, &[u8])> = rendered
                .iter()
                .filter(|(set, _, _)| set.len() == members.len() + 1 && members.iter().all(|m| set.contains(m)))
                .map(|(set, rgba, _)| (*set.iter().find(|m| !members.contains(m)).expect("a child holds one more entry"), &rgba[..]))
                .collect();
            let frame = render(kept, scene, Mutants::of(&members), None)?.color.rgba;
            let predictor = Predictor::new(frame8, &frame, ignored, &children);
            base = Some(PairBase { members, flip: best.flip_mean, frame, children: Some(predictor) });
        }
        let passes = scored.iter().any(|h| h.passes);
        let next: Vec<Hypothesis> = scored.iter().zip(&parents).filter(|(h, &p)| h.flip_mean < p - TIE).map(|(h, _)| h.clone()).collect();
        hypotheses.extend(scored);
        if passes {
            break;
        }
        beam = distinct(next);
        if beam.is_empty() {
            break;
        }
    }
    rank(hypotheses);
    Ok(())
}

/// The [`BEAM`] closest of `sets`, one of each frame: of sets whose FLIP means are within
/// [`TIE`] (an entry that changes nothing the frame shows, added to one set or another), only
/// the one with the fewest entries, so that the beam holds different frames.
fn distinct(mut sets: Vec<Hypothesis>) -> Vec<Hypothesis> {
    sets.sort_by(|a, b| a.flip_mean.total_cmp(&b.flip_mean).then(a.size().cmp(&b.size())));
    let mut out: Vec<Hypothesis> = vec![];
    for h in sets {
        match out.iter().position(|k| (k.flip_mean - h.flip_mean).abs() <= TIE) {
            Some(i) if h.size() < out[i].size() => out[i] = h,
            Some(_) => {}
            None if out.len() < BEAM => out.push(h),
            None => {}
        }
    }
    out
}

/// What each single entry of `rendered` changes of the contract's frame `contract` (RGBA):
/// the regions where some pixel of its frame differs (the entries that change nothing are left
/// out).
#[allow(clippy::type_complexity)]
fn reach_of(rendered: &[(Vec<Mutant>, Vec<u8>, f64)], contract: &[u8], regions: &[(&'static str, Vec<bool>)]) -> Vec<(Mutant, Vec<&'static str>)> {
    use rayon::prelude::*;
    rendered
        .par_iter()
        .filter(|(set, _, _)| set.len() == 1)
        .map(|(set, rgba, _)| {
            let changed: Vec<bool> = rgba.chunks_exact(4).zip(contract.chunks_exact(4)).map(|(a, b)| a[..3] != b[..3]).collect();
            let reached = regions.iter().filter(|(_, sel)| sel.iter().zip(&changed).any(|(&s, &c)| s && c)).map(|(name, _)| *name).collect();
            (set[0], reached)
        })
        .filter(|(_, r): &(Mutant, Vec<&str>)| !r.is_empty())
        .collect()
}

/// A set that passes may still leave out an entry the frame shows, where the gate's bounds are
/// wide enough to pass without it: the best passing set grows by each entry that changes the
/// frame (`reach`), and a passing set that brings at least [`more_within`] more pixels within
/// one step (losing none in any region) supersedes it (marked [`Hypothesis::incomplete`]),
/// until none does. The sets that may supersede it: those one entry larger, and any scored set
/// with more mistakes (the search may have passed the frame with a variant in place of a
/// mistake the frame shows, and ranks the fewest mistakes first).
fn complete(
    scene: &Scene,
    kept: &reference::Contract,
    judge: &Judge,
    reach: &[(Mutant, Vec<&'static str>)],
    hypotheses: &mut Vec<Hypothesis>,
    progress: &mut dyn FnMut(usize, usize, &str),
    total: usize,
) -> Result<(), ExplainError> {
    rank(hypotheses);
    let mut done = total;
    while hypotheses[0].passes && hypotheses[0].fits.is_empty() && (hypotheses[0].size() < MAX_ENTRIES || !hypotheses[0].variants.is_empty()) {
        let best = hypotheses[0].clone();
        let members = best.members();
        // The sets one entry larger not scored yet; at the search's largest, the sets with a
        // mistake in place of one of its variants.
        let bases: Vec<Vec<Mutant>> = if members.len() < MAX_ENTRIES {
            vec![members.clone()]
        } else {
            best.variants.iter().map(|v| members.iter().copied().filter(|m| m != v).collect()).collect()
        };
        let new: Vec<Vec<Mutant>> = bases
            .iter()
            .flat_map(|base| reach.iter().filter(|(m, _)| members.len() < MAX_ENTRIES || !m.is_variant()).filter_map(|(m, _)| with_entry(base, *m)))
            .filter(|set| !hypotheses.iter().any(|h| h.fits.is_empty() && h.members() == *set))
            .collect();
        let n = new.len();
        let scored = score_all(judge, &render_all(scene, kept, new, progress, done, done + n)?);
        done += n;
        hypotheses.extend(scored);
        let within = |h: &Hypothesis, r: &str| h.regions.iter().find(|x| x.region == r).map_or(0.0, |x| x.within_tolerance * x.pixels as f64);
        // What `h` brings within one step beyond `base` (0 where it loses some region or is no
        // complete passing set).
        let gained = |h: &Hypothesis, base: &Hypothesis| {
            let loses = base.regions.iter().any(|r| within(h, r.region) < within(base, r.region) - MORE_WITHIN_LOSS);
            if loses || !h.passes || h.incomplete { 0.0 } else { within(h, "all") - within(base, "all") }
        };
        let more = more_within(best.regions.first().map_or(0, |r| r.pixels));
        let larger = |h: &Hypothesis| h.size() == members.len() + 1 && members.iter().all(|m| h.members().contains(m));
        let better = hypotheses
            .iter()
            .filter(|h| h.fits.is_empty() && (larger(h) || h.mistakes.len() > best.mistakes.len()))
            .map(|h| (gained(h, &best), h))
            .filter(|(g, _)| *g >= more)
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, h)| h.clone());
        let Some(better) = better else { break };
        // Every complete passing set it supersedes (the best, and those tied with it).
        let set = Mutants::of(&better.members());
        for h in hypotheses.iter_mut() {
            if h.passes && !h.incomplete && h.fits.is_empty() && Mutants::of(&h.members()) != set && gained(&better, h) >= more {
                h.incomplete = true;
            }
        }
        rank(hypotheses);
    }
    Ok(())
}

/// The pixels a set must bring within one step (on the whole frame, of its `pixels`) to
/// supersede a passing set ([`complete`]): the frame shows what it adds ([`SHOWS`]; at least
/// twice the rounding a region may lose).
pub fn more_within(pixels: u64) -> f64 {
    (SHOWS * pixels as f64).max(2.0 * MORE_WITHIN_LOSS)
}

/// The pixels a region may lose within one step when a set grows and still count as losing
/// none (the rounding of two renders' edges).
const MORE_WITHIN_LOSS: f64 = 2.0;

/// Renders hypothesis `h` at full size: from the kept contract, or afresh where a fitted
/// number moves the frame (a light, the camera).
fn render_hypothesis(kept: &reference::Contract, scene: &Scene, h: &Hypothesis, msaa: u32) -> Result<reference::Frame, ExplainError> {
    let settings: Vec<(Param, f64)> = h.fits.iter().map(|f| (f.param, f.value)).collect();
    render_with(kept, scene, Mutants::of(&h.members()), &settings, msaa)
}

/// Renders `scene` with `mistakes` and `settings` at full size (see [`render_hypothesis`]).
fn render_with(kept: &reference::Contract, scene: &Scene, mistakes: Mutants, settings: &[(Param, f64)], msaa: u32) -> Result<reference::Frame, ExplainError> {
    let err = |source| ExplainError::Reference { hypothesis: format!("{mistakes} with {}", settings.iter().map(|(p, v)| format!("{p}={v}")).collect::<Vec<_>>().join(", ")), source };
    let mut changed = scene.clone();
    scene::params::apply(settings, &mut changed).expect("a fitted value stays within its parameter's range");
    crate::fit::render_set(Some(kept), &changed, mistakes, settings, [msaa, 1], None).map_err(err)
}

/// Fits the scene's numbers ([`crate::fit`]) on the contract and on the closest hypothesis of
/// the catalogue (when it holds entries): each fit beyond the noise floor is rendered at full
/// size, scored like every hypothesis and added to `hypotheses` where its region's FLIP
/// improves on its base's; `hypotheses` ranked again. The fits kept, best first, and what was
/// searched.
#[allow(clippy::too_many_arguments)]
fn fit_numbers(
    frame: &Frame,
    ignored: &[bool],
    scene: &Scene,
    msaa: u32,
    kept: &reference::Contract,
    judge: &Judge,
    hypotheses: &mut Vec<Hypothesis>,
    progress: &mut dyn FnMut(usize, usize, &str),
    total: usize,
) -> Result<(Vec<Fit>, Vec<Searched>), ExplainError> {
    let params = Param::of(scene);
    if params.is_empty() {
        return Ok((vec![], vec![]));
    }
    progress(total, total, "fits: the reduced contract");
    let searcher = crate::fit::Searcher::new(frame, ignored, scene, msaa, kept).map_err(|source| ExplainError::Reference { hypothesis: "the reduced contract".into(), source })?;
    // The contract first; then the closest hypothesis of the catalogue, unless a number on the
    // contract already explains the frame (a mistake and a number together).
    let closest = hypotheses[0].members();
    let (mut fits, mut searched) = (vec![], vec![]);
    for (k, base) in [vec![], closest].into_iter().enumerate() {
        let explained = hypotheses[0].passes && hypotheses[0].faults() <= 1;
        if k > 0 && (base.is_empty() || explained || hypotheses.iter().all(|h| h.members() != base)) {
            continue;
        }
        let base_name = Mutants::of(&base).to_string();
        let found = searcher
            .fit(Mutants::of(&base), &params, &mut |what| progress(total, total, &format!("{what} on {base_name}")))
            .map_err(|source| ExplainError::Reference { hypothesis: format!("fits on {base_name}"), source })?;
        searched.extend(found.iter().map(|f| Searched::of(f, &base_name)));
        let Some(base_h) = hypotheses.iter().find(|h| h.members() == base && h.fits.is_empty()).cloned() else { continue };
        // The few that gain the most for their floor (a number far off, the camera's, makes many
        // others gain a little too: each is a full-size render and score).
        for f in found.into_iter().filter(crate::fit::Found::counts).take(crate::fit::CONFIRMED) {
            let t = Instant::now();
            let r = render_with(kept, scene, Mutants::of(&base), &[(f.param, f.best)], msaa)?;
            let (scores, failures, _) = judge.score(&r.color.rgba);
            let mut h = hypothesis(base.clone(), scores, failures, t.elapsed().as_secs_f64());
            let region = f.param.region();
            // The parameter's region, else the lit one (a frame without highlights), else all.
            let region = [region, "lit", "all"].into_iter().find(|&n| base_h.regions.iter().any(|r| r.region == n)).unwrap_or("all");
            let of = |h: &Hypothesis| h.regions.iter().find(|r| r.region == region).cloned();
            let (Some(before), Some(after)) = (of(&base_h), of(&h)) else { continue };
            // Kept only where the region improves at full size too.
            if after.flip_mean >= before.flip_mean - TIE {
                continue;
            }
            let digits = if f.param.whole() { 0 } else { crate::fit::digits_for(f.interval[1] - f.interval[0]) };
            let value = format!("{:.digits$}", f.best);
            h.name = if base.is_empty() { format!("{}={value}", f.param) } else { format!("{base_name} + {}={value}", f.param) };
            h.fits = vec![FitValue { parameter: f.param.name(), value: f.best, param: f.param }];
            fits.push(Fit {
                parameter: f.param.name(),
                what: f.param.what(),
                unit: f.param.unit(),
                base: base_name.clone(),
                scene_value: f.scene_value,
                fitted: f.best,
                interval: f.interval,
                digits,
                region,
                flip_before: before.flip_mean,
                flip_after: after.flip_mean,
                within_before: before.within_tolerance,
                within_after: after.within_tolerance,
                objective: [f.objective[0], f.objective[1], f.floor],
                evaluations: f.evaluations,
                full_size: f.full_size,
            });
            hypotheses.push(h);
        }
        rank(hypotheses);
    }
    fits.sort_by(|a, b| (b.flip_before - b.flip_after).total_cmp(&(a.flip_before - a.flip_after)));
    searched.sort_by(|a, b| b.ratio().total_cmp(&a.ratio()));
    rank(hypotheses);
    Ok((fits, searched))
}

fn hypothesis(set: Vec<Mutant>, regions: Vec<RegionScore>, failures: Vec<String>, seconds: f64) -> Hypothesis {
    let of = |name: &str| regions.iter().find(|r| r.region == name);
    let (variants, mistakes) = set.iter().partition(|m| m.is_variant());
    Hypothesis {
        name: Mutants::of(&set).to_string(),
        flip_mean: of("all").map_or(0.0, |r| r.flip_mean),
        interior_within_tolerance: of("interior").map_or(1.0, |r| r.within_tolerance),
        gain: 0.0,
        passes: failures.is_empty(),
        failures,
        mistakes,
        variants,
        regions,
        fits: vec![],
        seconds,
        incomplete: false,
    }
}

/// Best first. Hypotheses the gate passes come first, the fewest mistakes first (a mistake is
/// named only when the frame needs it), then the lowest FLIP mean; one within [`TIE`] of the
/// best of its group with fewer entries goes before it (a variant is named only when the frame
/// tells it from the contract). The others follow by FLIP mean, then mean error, then the
/// fewest entries (the contract before an entry that changes nothing in this frame).
fn rank(h: &mut [Hypothesis]) {
    let mae = |h: &Hypothesis| h.regions.first().map_or(0.0, |r| r.mean_abs);
    let group = |h: &Hypothesis| if h.passes && !h.incomplete { (0, h.faults()) } else if h.passes { (1, 0) } else { (2, 0) };
    h.sort_by(|a, b| group(a).cmp(&group(b)).then(a.flip_mean.total_cmp(&b.flip_mean)).then(mae(a).total_cmp(&mae(b))).then(a.size().cmp(&b.size())));
    // Within the best group, the fewest entries among those tied with its best.
    let g = group(&h[0]);
    let best = h[0].flip_mean;
    if let Some(i) = (0..h.len()).take_while(|&i| group(&h[i]) == g && h[i].flip_mean - best <= TIE).min_by_key(|&i| (h[i].size(), i)) {
        h[..=i].rotate_right(1);
    }
}

/// The ranking folded into rows: each hypothesis joins the row of the first one before it with
/// the same gate verdict and a FLIP mean within [`TIE`].
fn fold(h: &[Hypothesis]) -> Vec<Row> {
    let mut rows: Vec<Row> = vec![];
    for x in h {
        // An incomplete set is told apart from the larger one that supersedes it (by the pixels
        // it brings within one step), however close their FLIP means.
        match rows.iter_mut().find(|r| r.passes == x.passes && r.incomplete == x.incomplete && (x.flip_mean - r.flip_mean).abs() <= TIE) {
            Some(r) => r.hypotheses.push(x.name.clone()),
            None => rows.push(Row { hypotheses: vec![x.name.clone()], flip_mean: x.flip_mean, passes: x.passes, incomplete: x.incomplete }),
        }
    }
    rows
}

/// What an entry is, for the page: "E17, annex B.2: …" or "variant: … (…)".
fn entry_html(e: &Entry) -> String {
    match e.kind {
        Kind::Mistake => format!("<li><b>{}</b> — {}: {}</li>", esc(e.name), esc(e.breaks), esc(e.what)),
        Kind::Variant => format!("<li><b>{}</b> — a variant, not a mistake: {} <i>({})</i></li>", esc(e.name), esc(e.what), esc(e.breaks)),
    }
}

/// A fitted number, for the page: "spot.opening ≈ 19.0° (18.9–19.1) — the spot opening δ: …".
fn fit_html(f: &Fit) -> String {
    format!("<li><b>{} ≈ {}</b> — {}; the scene says {}: {}</li>", esc(&f.parameter), esc(&f.value_text()), esc(f.what), esc(&f.scene_text()), esc(&f.effect_text()))
}

/// Writes the page: the verdict in words, what each named entry breaks, the frame, the contract
/// and the closest hypothesis's reference, both FLIP maps, the folded ranking; and
/// `explain.json`.
fn write_page(out: &Path, e: &Explanation, frame: &Frame, contract: &scene::Image, contract_flip: &FlipMap, best: &scene::Image, best_flip: &FlipMap) -> Result<(), ExplainError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ExplainError::Write { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    let [w, h] = e.size;
    let png = |name: &str, rgb: &[u8]| -> Result<(), ExplainError> {
        Ok(crate::maps::write_rgb8_png(&out.join(name), w, h, rgb)?)
    };
    // The frame as given, the ignored rectangles outlined in magenta.
    let mut shown = frame.to_rgb8();
    for r in &e.ignored {
        let (x1, y1) = ((r.x + r.w).min(w) - 1, (r.y + r.h).min(h) - 1);
        for y in r.y..=y1 {
            for x in r.x..=x1 {
                let border = x < r.x + 2 || y < r.y + 2 || x + 2 > x1 || y + 2 > y1;
                if border {
                    let i = 3 * (y * w + x) as usize;
                    shown[i..i + 3].copy_from_slice(&[255, 0, 255]);
                }
            }
        }
    }
    png("frame.png", &shown)?;
    crate::report::save_png(&out.join("contract.png"), contract, true)?;
    crate::report::save_png(&out.join("closest.png"), best, true)?;
    png("flip-contract.png", &contract_flip.magma_rgb8())?;
    png("flip-closest.png", &best_flip.magma_rgb8())?;
    let json = serde_json::to_string_pretty(e).expect("an explanation serialises");
    std::fs::write(out.join("explain.json"), json + "\n").map_err(io(&out.join("explain.json")))?;
    let mut rows = String::new();
    for (i, row) in e.rows.iter().enumerate() {
        let hy = e.hypothesis_of(row);
        let regions: Vec<String> = hy.regions.iter().filter(|r| r.region != "all").map(|r| format!("{} {:.4}", r.region, r.flip_mean)).collect();
        let tag = if hy.variants_only() { " <small title='a choice the statement leaves open: not a mistake'>(variant)</small>" } else { "" };
        let name = if row.hypotheses.len() == 1 {
            format!("{}{tag}", esc(&hy.name))
        } else {
            format!("{}{tag} <details><summary>and {} more the frame cannot tell apart</summary>{}</details>", esc(&hy.name), row.hypotheses.len() - 1, esc(&row.hypotheses[1..].join(", ")))
        };
        let gate = if hy.passes { "passes".to_owned() } else { format!("<span title='{}'>fails</span>", esc(&hy.failures.join("; "))) };
        rows += &format!(
            "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{:.5}</td><td>{:.3} %</td><td>{:+.5}</td><td>{}</td></tr>\n",
            if i == 0 { " class=best" } else { "" },
            i + 1,
            name,
            gate,
            hy.flip_mean,
            hy.interior_within_tolerance * 100.0,
            hy.gain,
            esc(&regions.join(", "))
        );
    }
    let closest = &e.hypotheses[0];
    let mut entries: String = e.entries.iter().map(entry_html).collect();
    entries += &e.closest_fits().iter().map(|f| fit_html(f)).collect::<String>();
    let numbers = if e.fits_searched.is_empty() {
        String::new()
    } else if e.fits.is_empty() {
        format!(
            "<h2>Numbers</h2><p>No number of the scene fits beyond the noise floor: the frame's values are the scene's. Searched, the closest first:</p><ul>{}</ul>",
            e.fits_searched.iter().map(|s| format!("<li>{}</li>", esc(&s.summary()))).collect::<String>()
        )
    } else {
        let rows: String = e
            .fits
            .iter()
            .map(|f| {
                format!(
                    "<tr><td><b>{}</b></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4} → {:.4}</td><td>{:.1} % → {:.1} %</td></tr>",
                    esc(&f.parameter),
                    esc(&f.value_text()),
                    esc(&f.scene_text()),
                    esc(&f.base),
                    esc(f.region),
                    f.flip_before,
                    f.flip_after,
                    100.0 * f.within_before,
                    100.0 * f.within_after
                )
            })
            .collect();
        format!(
            "<h2>Numbers fitted</h2><p>Each number of the scene, set to another value, on the contract and on the closest hypothesis of the catalogue: screened and searched on the frame at half size (a quarter for the numbers that move the whole frame), the best refined at full size, kept beyond the noise floor and where the region's FLIP improves; the interval holds every value within the floor of the best.</p>\
<table><tr><th>parameter</th><th>fitted (interval)</th><th>the scene says</th><th>on</th><th>region</th><th>FLIP before → after</th><th>within one step</th></tr>{rows}</table>"
        )
    };
    let why = match e.verdict {
        Verdict::Conforms if closest.variants.is_empty() => "The gate passes the frame against the contract: it is correct.".to_owned(),
        Verdict::Conforms => "The gate passes the frame against the contract with these variants — choices the statement leaves open, which a correct build may make:".to_owned(),
        Verdict::Explained => "The gate fails the frame against the contract, and passes it against the contract with these changes:".to_owned(),
        Verdict::NotExplained => format!("No hypothesis passes the gate (the contract fails: {}). The closest:", esc(&e.contract().failures.join("; "))),
    };
    let tied = if e.tied.is_empty() { String::new() } else { format!("<p>The frame cannot tell this from: {}.</p>", esc(&e.tied.join(", "))) };
    let ignored = if e.ignored.is_empty() {
        String::new()
    } else {
        format!(", {} ignored rectangle{} (taken from each reference)", e.ignored.len(), if e.ignored.len() > 1 { "s" } else { "" })
    };
    let page = format!(
        "<!doctype html><html><head><meta charset=utf-8><title>explain: {scene}</title><style>\
body{{font:14px system-ui,sans-serif;margin:1.5em;background:#fafafa;max-width:1200px}}\
.grid{{display:grid;grid-template-columns:repeat(3,minmax(0,360px));gap:0 1em}}figure{{margin:0 0 1em 0}}img{{width:100%;image-rendering:pixelated;border:1px solid #ccc}}table{{border-collapse:collapse}}\
td,th{{padding:2px 8px;border-bottom:1px solid #ddd;text-align:left;vertical-align:top}}tr.best{{background:#e6f4e6}}details{{display:inline}}summary{{color:#555;cursor:pointer}}\
.verdict{{font-size:1.3em}}</style></head><body>\
<h1>What explains {frame}?</h1><p class=verdict><b>{sentence}</b></p><p>{why}</p><ul>{entries}</ul>{tied}\
<p>Judged by the gate's bounds for <code>{case}</code>; scene <code>{scene}</code>, {w}×{h}, the reference {pattern}{ignored}; {n} hypotheses in {secs:.1} s.</p>\
<div class=grid><figure><img src=frame.png alt=frame><figcaption>the frame{outlined}</figcaption></figure>\
<figure><img src=closest.png alt=closest><figcaption>the reference with {closest}</figcaption></figure>\
<figure><img src=flip-closest.png alt='FLIP closest'><figcaption>FLIP: frame vs {closest}</figcaption></figure>\
<div></div><figure><img src=contract.png alt=contract><figcaption>the reference (contract)</figcaption></figure>\
<figure><img src=flip-contract.png alt='FLIP contract'><figcaption>FLIP: frame vs the contract</figcaption></figure></div>\
<h2>Hypotheses, best first</h2><table><tr><th>rank</th><th>hypothesis</th><th>gate</th><th>FLIP mean</th><th>interior within 1/255</th>\
<th>gain over the contract</th><th>regions (FLIP mean)</th></tr>\n{rows}</table>{numbers}</body></html>\n",
        scene = esc(&e.scene),
        case = esc(&e.case),
        frame = esc(&e.frame.display().to_string()),
        sentence = esc(&e.sentence()),
        pattern = if e.msaa == 4 { "with 4× MSAA" } else { "at pixel centres" },
        outlined = if e.ignored.is_empty() { "" } else { " (ignored: outlined in magenta)" },
        closest = esc(&e.closest),
        n = e.hypotheses.len(),
        secs = e.seconds,
    );
    std::fs::write(out.join("index.html"), page).map_err(io(&out.join("index.html")))
}

/// One frame of a confusion run ([`confusion`]): a realtime frame drawn with an entry of the
/// catalogue (or clean), and what `explain` made of it.
#[derive(Clone, Debug, Serialize)]
pub struct ConfusionRow {
    /// The case (`scene/mode`).
    pub case: String,
    /// The entry drawn (`contract`: the clean frame).
    pub drawn: String,
    /// Whether it is a mistake, a variant, or the clean frame (`None`).
    pub kind: Option<Kind>,
    /// Share of pixels where the drawn frame differs from the clean one by more than one 8-bit
    /// step (0 for the clean frame).
    pub changed: f64,
    /// Whether the entry shows in this frame (at least [`SHOWS`] of its pixels changed).
    pub shows: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// The closest hypothesis.
    pub closest: String,
    /// Those the frame cannot tell from it.
    pub tied: Vec<String>,
    /// Whether `explain` said what was drawn: a clean frame conforms with no variant named; a
    /// variant that shows conforms with that variant named (one that does not show: conforms);
    /// a mistake that shows is explained by it (first or tied), with no other entry.
    pub right: bool,
    /// The drawn entry's rank among the hypotheses (1: closest).
    pub rank: usize,
    /// Hypotheses tried.
    pub hypotheses: usize,
    /// Seconds `explain` took.
    pub seconds: f64,
}

/// An entry *shows* in a frame when it moves at least this share of the frame's pixels by more
/// than one 8-bit step (64 pixels of 800×800): the one rule of what a frame holds, for explain's
/// completeness check ([`more_within`]) and for the measures of what a frame shows.
pub const SHOWS: f64 = 1e-4;

/// Whether the explanation `e` of a frame drawn with `drawn` (`None`: clean) that changes
/// the clean frame visibly (`shows`) says what was drawn (see [`ConfusionRow::right`]).
pub fn says_what_was_drawn(e: &Explanation, drawn: Option<Mutant>, shows: bool) -> bool {
    let best = &e.hypotheses[0];
    let named = |m: Mutant| best.members() == [m] || e.tied.iter().any(|t| t == m.name());
    match drawn {
        None => e.verdict == Verdict::Conforms && best.variants.is_empty(),
        Some(m) if !shows => e.verdict == Verdict::Conforms || named(m),
        Some(m) if m.is_variant() => e.verdict == Verdict::Conforms && named(m),
        Some(m) => e.verdict == Verdict::Explained && named(m),
    }
}

/// Draws each case (a scene file, a mode's overrides) clean and with every entry of the
/// catalogue that applies (`only`: these alone), with the realtime renderer at `msaa` samples
/// (4: as the original's framebuffer draws), and explains each frame with the reference at the
/// same sample pattern: the measure of `explain` (docs/explain.md).
pub fn confusion(
    cases: &[(String, PathBuf, scene::Overrides)],
    only: &[Mutant],
    msaa: u32,
    progress: &mut dyn FnMut(&ConfusionRow),
) -> Result<Vec<ConfusionRow>, ConfusionError> {
    let renderer = realtime::Renderer::new_headless()?;
    let thresholds = bundled_thresholds();
    let mut rows = vec![];
    for (case, path, overrides) in cases {
        let mut scene = scene::load(path)?;
        overrides.apply(&mut scene)?;
        let draw = |inject: Option<Mutant>| -> Result<Frame, ConfusionError> {
            let o = realtime::CaptureOptions { hdr: false, masks: false, msaa, view: scene::View::Color, inject: inject.map_or(Mutants::NONE, Mutants::from) };
            Ok(Frame::from_image(&renderer.capture(&scene, &o)?.color))
        };
        let clean = draw(None)?;
        let drawn_all: Vec<Option<Mutant>> = std::iter::once(None).chain(candidates(&scene).into_iter().filter(|m| only.is_empty() || only.contains(m)).map(Some)).collect();
        for drawn in drawn_all {
            let frame = if drawn.is_some() { draw(drawn)? } else { clean.clone() };
            let changed = changed_share(&frame, &clean);
            let shows = drawn.is_none() || changed >= SHOWS;
            let name = drawn.map_or_else(|| "contract".to_owned(), |m| m.name().to_owned());
            let label = PathBuf::from(format!("{case} with {name}"));
            let e = explain_frame(&frame, &mut ExplainOptions { frame: &label, scene: &scene, thresholds: Some(&thresholds), msaa, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false })?;
            let rank = e.hypotheses.iter().position(|h| h.name == name).map_or(usize::MAX, |i| i + 1);
            let row = ConfusionRow {
                case: case.clone(),
                drawn: name,
                kind: drawn.map(Mutant::kind),
                changed,
                shows,
                verdict: e.verdict,
                right: says_what_was_drawn(&e, drawn, shows),
                closest: e.closest.clone(),
                tied: e.tied.clone(),
                rank,
                hypotheses: e.hypotheses.len(),
                seconds: e.seconds,
            };
            progress(&row);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// Share of pixels where `a` and `b` differ by more than one 8-bit step on some channel.
fn changed_share(a: &Frame, b: &Frame) -> f64 {
    metrics::compute(a, b, None, DEFAULT_TOLERANCE).over_tolerance
}

/// Why a confusion run stops.
#[derive(Debug, thiserror::Error)]
pub enum ConfusionError {
    /// The realtime renderer failed.
    #[error(transparent)]
    Realtime(#[from] realtime::Error),
    /// A scene cannot be loaded.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// A mode cannot be applied.
    #[error(transparent)]
    Overrides(#[from] scene::overrides::OverrideError),
    /// A frame cannot be explained.
    #[error(transparent)]
    Explain(#[from] ExplainError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_thresholds_bound_each_bundled_scene() {
        let t = bundled_thresholds();
        for p in scene::bundled_scenes() {
            let s = scene::load(&p).unwrap();
            let f = bounds_of(&s, &t).flip_mean.unwrap();
            assert!(f > 0.0 && f <= 0.02, "{}: FLIP bound {f}", s.name);
        }
    }

    #[test]
    fn bounds_follow_the_frames_mode() {
        // The gate loosens the FLIP bound of cone-edge's Gouraud/OpenGL cases alone (vertices
        // on the hard cone's edge): a frame in that mode is judged by that bound.
        let t = bundled_thresholds();
        let mut s = scene::load(&scene::assets_dir().join("scenes/hard/cone-edge.toml")).unwrap();
        let mode = |shading, spot| scene::Overrides { shading: Some(shading), blinn: Some(false), spot: Some(spot), ..Default::default() };
        mode(scene::Shading::Phong, scene::SpotModel::Off).apply(&mut s).unwrap();
        let plain = bounds_of(&s, &t).flip_mean.unwrap();
        mode(scene::Shading::Gouraud, scene::SpotModel::OpenGl).apply(&mut s).unwrap();
        assert_eq!(case_of(&s), "hard/cone-edge/gouraud-phong-opengl");
        assert!(bounds_of(&s, &t).flip_mean.unwrap() > 2.0 * plain);
    }

    fn h(name: &str, set: Vec<Mutant>, flip: f64, mae: f64, passes: bool) -> Hypothesis {
        let regions = vec![RegionScore { region: "all", pixels: 1, flip_mean: flip, within_tolerance: 1.0, mean_abs: mae }];
        let h = hypothesis(set, regions, if passes { vec![] } else { vec!["fails".into()] }, 0.0);
        assert_eq!(h.name, name, "a hypothesis is named after its set");
        h
    }

    fn names(v: &[Hypothesis]) -> Vec<&str> {
        v.iter().map(|h| h.name.as_str()).collect()
    }

    #[test]
    fn failing_hypotheses_rank_by_flip_then_error_then_fewest_entries() {
        let mut v = vec![
            h("no-emission", vec![Mutant::NoEmission], 0.002, 0.1, false),
            h("contract", vec![], 0.002, 0.1, false),
            h("d3d-gated", vec![Mutant::D3dGated], 0.001, 0.5, false),
            h("no-global-ambient", vec![Mutant::NoGlobalAmbient], 0.002, 0.05, false),
        ];
        rank(&mut v);
        assert_eq!(names(&v), ["d3d-gated", "no-global-ambient", "contract", "no-emission"]);
    }

    #[test]
    fn passing_comes_first_with_the_fewest_mistakes() {
        // A pair that passes with a lower FLIP does not beat a single mistake that passes; a
        // failing hypothesis with the lowest FLIP of all does not beat either.
        let mut v = vec![
            h("d3d-gated+no-emission", vec![Mutant::D3dGated, Mutant::NoEmission], 0.001, 0.1, true),
            h("d3d-gated", vec![Mutant::D3dGated], 0.002, 0.1, true),
            h("no-global-ambient", vec![Mutant::NoGlobalAmbient], 0.0005, 0.1, false),
            h("contract", vec![], 0.01, 0.1, false),
        ];
        rank(&mut v);
        assert_eq!(names(&v), ["d3d-gated", "d3d-gated+no-emission", "no-global-ambient", "contract"]);
    }

    #[test]
    fn a_variant_is_named_only_when_the_frame_tells_it_from_the_contract() {
        let variant = Mutant::AmbientNotSpotted;
        assert!(variant.is_variant());
        // Tied with the contract: the contract, which holds nothing.
        let mut v = vec![h("ambient-not-spotted", vec![variant], 0.001, 0.1, true), h("contract", vec![], 0.001 + TIE / 2.0, 0.1, true)];
        rank(&mut v);
        assert_eq!(v[0].name, "contract");
        // Clearly closer: the variant, both passing (no mistake either way).
        let mut v = vec![h("contract", vec![], 0.004, 0.1, true), h("ambient-not-spotted", vec![variant], 0.001, 0.1, true)];
        rank(&mut v);
        assert_eq!(v[0].name, "ambient-not-spotted");
        assert!(v[0].mistakes.is_empty() && v[0].variants == [variant], "a variant is no mistake");
    }

    #[test]
    fn ties_fold_into_one_row() {
        let mut v = vec![
            h("contract", vec![], 0.001, 0.1, true),
            h("no-emission", vec![Mutant::NoEmission], 0.001, 0.1, true),
            h("specular-map-ignored", vec![Mutant::SpecularMapIgnored], 0.001 + TIE / 3.0, 0.1, true),
            h("d3d-gated", vec![Mutant::D3dGated], 0.02, 0.1, false),
            h("opengl-no-exponent", vec![Mutant::OpenglNoExponent], 0.001, 0.1, false),
        ];
        rank(&mut v);
        let rows = fold(&v);
        assert_eq!(rows.len(), 3, "{rows:?}");
        assert_eq!(rows[0].hypotheses, ["contract", "no-emission", "specular-map-ignored"]);
        assert_eq!(rows[1].hypotheses, ["opengl-no-exponent"], "a failing hypothesis never joins a passing row");
    }

    #[test]
    fn ignore_rectangles_parse_and_are_checked() {
        assert_eq!(Rect::parse("0,10, 320,400"), Ok(Rect { x: 0, y: 10, w: 320, h: 400 }));
        for bad in ["1,2,3", "a,b,c,d", "0,0,0,5", "-1,0,2,2", "1,2,3,4,5"] {
            assert!(Rect::parse(bad).is_err(), "{bad}");
        }
        let r = Rect { x: 2, y: 1, w: 3, h: 2 };
        assert!(r.contains(2, 1) && r.contains(4, 2) && !r.contains(5, 2) && !r.contains(2, 3) && !r.contains(1, 1));
        let m = ignored_pixels(&[r], [8, 4]).unwrap();
        assert_eq!(m.iter().filter(|&&k| k).count(), 6);
        assert!(m[8 + 2] && !m[8 + 5]);
        assert!(matches!(ignored_pixels(&[Rect { x: 8, y: 0, w: 1, h: 1 }], [8, 4]), Err(ExplainError::Ignore { .. })), "outside");
        assert!(matches!(ignored_pixels(&[Rect { x: 0, y: 0, w: 9, h: 9 }], [8, 4]), Err(ExplainError::Ignore { .. })), "everything");
    }
}
