//! `compare explain`: which known mistake explains a frame that differs from the contract.
//!
//! Given a frame of a scene (Verity's realtime renderer's, or another program's saved at the
//! scene's size and camera), the reference renders the scene under the contract and under
//! every mistake of the catalogue (`scene::mutants`) that can change it ([`Mutant::applies_to`]:
//! only the effects the scene calls for are simulated), each as its own alternative evaluation
//! (`reference::mistakes`). The frame is compared with each of them, and the hypotheses are
//! ranked by FLIP mean over the frame, best first: the closest is the mistake the frame most
//! likely holds. When even the closest stays above the noise floor (the gate's FLIP bound for
//! the scene: what a correct frame reaches), no single mistake explains the frame and pairs
//! are tried greedily: the closest mistake with each other one.
//!
//! The regions are the contract's (its mask frame for both sides): the frame's own masks are
//! not needed, so a frame from any program can be explained. Only the contract's render
//! computes masks; the hypotheses' renders compute the colour alone, into reused buffers.

use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

use scene::mutants::{Mutant, Mutants};
use scene::{Effects, Scene};

use crate::flip::{flip_map, FlipMap};
use crate::html::esc;
use crate::frame::{Frame, FrameError};
use crate::masks::{regions, Masks};
use crate::metrics::{self, DEFAULT_TOLERANCE};

/// Hypotheses whose FLIP means differ by at most this much are tied: the frame cannot tell
/// them apart (e.g. a spot axis reversed, or lights left in world space, when either way the
/// cones point away from everything seen).
pub const TIE: f64 = 1e-5;

/// The gate's thresholds as bundled (the noise floor's source).
const THRESHOLDS: &str = include_str!("../thresholds.toml");

/// How one region of the frame agrees with a hypothesis.
#[derive(Clone, Debug, Serialize)]
pub struct RegionScore {
    /// `all`, `halos`, `glass`, `lit`, `edges` or `interior` (only the regions with pixels).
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

/// One hypothesis: the contract, or the contract with one or two mistakes.
#[derive(Clone, Debug, Serialize)]
pub struct Hypothesis {
    /// `contract`, a mistake's name, or two joined by `+`.
    pub name: String,
    /// The mistakes (empty for the contract).
    pub mistakes: Vec<Mutant>,
    /// FLIP mean over the whole frame (the ranking's key).
    pub flip_mean: f64,
    /// Share of interior pixels within one 8-bit step.
    pub interior_within_tolerance: f64,
    /// How much better than the contract it explains the frame: the contract's FLIP mean minus
    /// its own (positive: better).
    pub gain: f64,
    /// Per region.
    pub regions: Vec<RegionScore>,
    /// Seconds to render and compare it.
    pub seconds: f64,
}

/// What `explain` found.
#[derive(Clone, Debug, Serialize)]
pub struct Explanation {
    /// The frame explained.
    pub frame: PathBuf,
    /// The scene's name.
    pub scene: String,
    /// Width and height.
    pub size: [u32; 2],
    /// Every hypothesis tried, best first (the contract among them, as `contract`).
    pub hypotheses: Vec<Hypothesis>,
    /// The best hypothesis's name.
    pub closest: String,
    /// The others that explain the frame as well as the closest one (FLIP mean within
    /// [`TIE`]): mistakes this frame cannot tell apart.
    pub tied: Vec<String>,
    /// The noise floor: a FLIP mean at or below it is what a correct frame reaches.
    pub floor: f64,
    /// Whether the closest hypothesis reaches the floor.
    pub explained: bool,
    /// Whether pairs were tried (no single mistake reached the floor).
    pub pairs_tried: bool,
    /// Seconds in all.
    pub seconds: f64,
}

impl Explanation {
    /// The contract's hypothesis.
    pub fn contract(&self) -> &Hypothesis {
        self.hypotheses.iter().find(|h| h.mistakes.is_empty()).expect("the contract is always tried")
    }

    /// The short table `compare explain` prints.
    pub fn table(&self) -> String {
        let best = &self.hypotheses[0];
        let c = self.contract();
        let mut s = format!(
            "closest: {}{}, FLIP {:.4}, {:.2} % within 1/255; the contract: FLIP {:.4}{}\n",
            best.name,
            if self.tied.is_empty() { String::new() } else { format!(" (tied with {})", self.tied.join(", ")) },
            best.flip_mean,
            best.interior_within_tolerance * 100.0,
            c.flip_mean,
            if self.explained { String::new() } else { format!(" (nothing reaches the noise floor {:.4})", self.floor) }
        );
        s += &format!("{:<4} {:<52} {:>8} {:>9} {:>9}  regions (FLIP)\n", "rank", "hypothesis", "FLIP", "interior", "gain");
        for (i, h) in self.hypotheses.iter().enumerate() {
            let regions: Vec<String> = h.regions.iter().filter(|r| r.region != "all").map(|r| format!("{} {:.4}", r.region, r.flip_mean)).collect();
            s += &format!(
                "{:<4} {:<52} {:>8.5} {:>8.3}% {:>+9.5}  {}\n",
                i + 1,
                h.name,
                h.flip_mean,
                h.interior_within_tolerance * 100.0,
                h.gain,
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
    #[error("{} is {}x{}, the scene renders {}x{}: save the frame at the scene's size (or pass --size)", .path.display(), .frame[0], .frame[1], .scene[0], .scene[1])]
    Size {
        /// The frame.
        path: PathBuf,
        /// Its size.
        frame: [u32; 2],
        /// The scene's.
        scene: [u32; 2],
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

/// The noise floor of `scene`: the gate's FLIP bound for its case in the bundled thresholds.
pub fn noise_floor(scene: &Scene) -> f64 {
    let thresholds: crate::gate::Thresholds = toml::from_str(THRESHOLDS).expect("the bundled thresholds parse (tested)");
    let case = match &scene.lighting {
        Some(l) if Effects::of(scene).lighting.is_some() => format!("{}/{}", scene.name, crate::report::mode_name(l.shading, l.blinn, l.spot)),
        _ => format!("{}/default", scene.name),
    };
    thresholds.bounds(&scene.name, &case).flip_mean.unwrap_or(0.005)
}

/// The mistakes that can change a frame of `scene` (in catalogue order).
pub fn candidates(scene: &Scene) -> Vec<Mutant> {
    Mutant::ALL.iter().copied().filter(|m| m.applies_to(scene)).collect()
}

/// What the comparisons share: the frame and the contract's regions.
struct Judge<'a> {
    frame: &'a Frame,
    regions: Vec<(&'static str, Vec<bool>)>,
}

impl Judge<'_> {
    /// The frame against `reference`: per region, and the FLIP map.
    fn score(&self, reference: &Frame) -> (Vec<RegionScore>, FlipMap) {
        let flip = flip_map(self.frame, reference);
        let scores = self
            .regions
            .iter()
            .map(|(name, sel)| {
                let m = metrics::compute(self.frame, reference, Some(sel), DEFAULT_TOLERANCE);
                RegionScore { region: name, pixels: m.pixels, flip_mean: flip.mean(Some(sel)), within_tolerance: 1.0 - m.over_tolerance, mean_abs: m.mean_abs }
            })
            .collect();
        (scores, flip)
    }
}

/// Options of [`explain`].
pub struct ExplainOptions<'a> {
    /// The frame (PNG or EXR) at the scene's size.
    pub frame: &'a Path,
    /// The scene, its overrides applied (the mode the frame was drawn in).
    pub scene: &'a Scene,
    /// The noise floor (default: [`noise_floor`]).
    pub floor: Option<f64>,
    /// Folder for the page (`index.html`, `explain.json`, the pictures); none: no page.
    pub out: Option<&'a Path>,
    /// Progress: (hypotheses done, hypotheses planned, what now).
    pub progress: &'a mut dyn FnMut(usize, usize, &str),
}

/// Renders the reference of `scene` with `mistakes`, into `previous`'s buffers.
fn render(scene: &Scene, mistakes: Mutants, masks: bool, previous: Option<reference::Frame>) -> Result<reference::Frame, ExplainError> {
    let settings = reference::Settings {
        outputs: if masks { reference::Outputs::COLOR_AND_MASKS } else { reference::Outputs::COLOR },
        mistakes,
        ..Default::default()
    };
    let r = match previous {
        Some(p) => reference::render_reusing(scene, &settings, p),
        None => reference::render(scene, &settings),
    };
    r.map_err(|source| ExplainError::Reference { hypothesis: mistakes.to_string(), source })
}

/// Renders each of `sets` (one after the other, each into the previous one's buffers: the
/// reference parallelises within a frame), then compares the frame with them in parallel.
fn evaluate(scene: &Scene, judge: &Judge, sets: Vec<Vec<Mutant>>, progress: &mut dyn FnMut(usize, usize, &str), done: usize, total: usize) -> Result<Vec<Hypothesis>, ExplainError> {
    use rayon::prelude::*;
    let mut buffers: Option<reference::Frame> = None;
    let mut rendered = Vec::with_capacity(sets.len());
    for (i, set) in sets.into_iter().enumerate() {
        let name = Mutants::of(&set).to_string();
        progress(done + i, total, &name);
        let t = Instant::now();
        let r = render(scene, Mutants::of(&set), false, buffers.take())?;
        rendered.push((set, Frame::from_image(&r.color), t.elapsed().as_secs_f64()));
        buffers = Some(r);
    }
    progress(done + rendered.len(), total, "comparing");
    Ok(rendered
        .into_par_iter()
        .map(|(set, frame, render_seconds)| {
            let t = Instant::now();
            let (scores, _) = judge.score(&frame);
            hypothesis(set, scores, render_seconds + t.elapsed().as_secs_f64())
        })
        .collect())
}

/// Explains the frame in file `opts.frame`: every hypothesis, best first.
pub fn explain(opts: &mut ExplainOptions) -> Result<Explanation, ExplainError> {
    let frame = Frame::load(opts.frame)?;
    explain_frame(&frame, opts)
}

/// Explains `frame` (already read; `opts.frame` only names it): every hypothesis, best first.
pub fn explain_frame(frame: &Frame, opts: &mut ExplainOptions) -> Result<Explanation, ExplainError> {
    let start = Instant::now();
    let scene = opts.scene;
    if [frame.width, frame.height] != scene.size {
        return Err(ExplainError::Size { path: opts.frame.to_path_buf(), frame: [frame.width, frame.height], scene: scene.size });
    }
    let floor = opts.floor.unwrap_or_else(|| noise_floor(scene));
    let singles = candidates(scene);
    let total = 1 + singles.len();
    (opts.progress)(0, total, "contract");

    let t = Instant::now();
    let contract = render(scene, Mutants::NONE, true, None)?;
    let masks = Masks::from_image(&contract.masks);
    let lit = crate::report::lit_objects(scene);
    let judge = Judge { frame, regions: regions(&masks, &masks, &lit).named.into_iter().filter(|(_, s)| s.iter().any(|&b| b)).collect() };
    let (scores, _) = judge.score(&Frame::from_image(&contract.color));
    let mut hypotheses = vec![hypothesis(vec![], scores, t.elapsed().as_secs_f64())];
    hypotheses.extend(evaluate(scene, &judge, singles.iter().map(|&m| vec![m]).collect(), opts.progress, 1, total)?);
    rank(&mut hypotheses);
    // No single mistake reaches the floor: the closest one with each other one.
    let pairs_tried = hypotheses[0].flip_mean > floor && !singles.is_empty();
    if pairs_tried {
        let first = hypotheses.iter().find(|h| h.mistakes.len() == 1).map(|h| h.mistakes[0]).expect("singles were tried");
        let pairs: Vec<Vec<Mutant>> = singles
            .iter()
            .filter(|&&m| m != first)
            .map(|&m| {
                let mut pair = vec![first, m];
                pair.sort_by_key(|&m| m as usize);
                pair
            })
            .collect();
        let n = pairs.len();
        hypotheses.extend(evaluate(scene, &judge, pairs, opts.progress, total, total + n)?);
        rank(&mut hypotheses);
    }
    let contract_fm = hypotheses.iter().find(|h| h.mistakes.is_empty()).map_or(0.0, |h| h.flip_mean);
    for h in &mut hypotheses {
        h.gain = contract_fm - h.flip_mean;
    }
    let e = Explanation {
        frame: opts.frame.to_path_buf(),
        scene: scene.name.clone(),
        size: scene.size,
        closest: hypotheses[0].name.clone(),
        tied: hypotheses[1..].iter().filter(|h| h.flip_mean - hypotheses[0].flip_mean <= TIE).map(|h| h.name.clone()).collect(),
        explained: hypotheses[0].flip_mean <= floor,
        floor,
        pairs_tried,
        hypotheses,
        seconds: start.elapsed().as_secs_f64(),
    };
    if let Some(out) = opts.out {
        // The closest hypothesis rendered again (cheaper than keeping every frame).
        let closest = render(scene, Mutants::of(&e.hypotheses[0].mistakes), false, None)?;
        let contract_frame = Frame::from_image(&contract.color);
        let closest_frame = Frame::from_image(&closest.color);
        write_page(out, &e, frame, &contract.color, &flip_map(frame, &contract_frame), &closest.color, &flip_map(frame, &closest_frame))?;
    }
    Ok(e)
}

fn hypothesis(mistakes: Vec<Mutant>, regions: Vec<RegionScore>, seconds: f64) -> Hypothesis {
    let of = |name: &str| regions.iter().find(|r| r.region == name);
    Hypothesis {
        name: Mutants::of(&mistakes).to_string(),
        flip_mean: of("all").map_or(0.0, |r| r.flip_mean),
        interior_within_tolerance: of("interior").map_or(1.0, |r| r.within_tolerance),
        gain: 0.0,
        mistakes,
        regions,
        seconds,
    }
}

/// Best first: the lowest FLIP mean, then the lowest mean error, then the fewest mistakes (the
/// contract before a mistake that changes nothing in this frame).
fn rank(h: &mut [Hypothesis]) {
    let mae = |h: &Hypothesis| h.regions.first().map_or(0.0, |r| r.mean_abs);
    h.sort_by(|a, b| a.flip_mean.total_cmp(&b.flip_mean).then(mae(a).total_cmp(&mae(b))).then(a.mistakes.len().cmp(&b.mistakes.len())));
}

/// Writes the page: the frame, the contract and the closest hypothesis's reference, both FLIP
/// maps, the ranking; and `explain.json`.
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
    png("frame.png", &frame.to_rgb8())?;
    crate::report::save_png(&out.join("contract.png"), contract, true)?;
    crate::report::save_png(&out.join("closest.png"), best, true)?;
    png("flip-contract.png", &contract_flip.magma_rgb8())?;
    png("flip-closest.png", &best_flip.magma_rgb8())?;
    let json = serde_json::to_string_pretty(e).expect("an explanation serialises");
    std::fs::write(out.join("explain.json"), json + "\n").map_err(io(&out.join("explain.json")))?;
    let mut rows = String::new();
    for (i, hy) in e.hypotheses.iter().enumerate() {
        let regions: Vec<String> = hy.regions.iter().filter(|r| r.region != "all").map(|r| format!("{} {:.4}", r.region, r.flip_mean)).collect();
        rows += &format!(
            "<tr{}><td>{}</td><td>{}</td><td>{:.5}</td><td>{:.3} %</td><td>{:+.5}</td><td>{}</td></tr>\n",
            if i == 0 { " class=best" } else { "" },
            i + 1,
            esc(&hy.name),
            hy.flip_mean,
            hy.interior_within_tolerance * 100.0,
            hy.gain,
            esc(&regions.join(", "))
        );
    }
    let verdict = if e.explained {
        format!("closest: <b>{}</b> (FLIP {:.4}; the contract: {:.4})", esc(&e.closest), e.hypotheses[0].flip_mean, e.contract().flip_mean)
    } else {
        format!("no hypothesis reaches the noise floor {:.4}; closest: <b>{}</b> (FLIP {:.4})", e.floor, esc(&e.closest), e.hypotheses[0].flip_mean)
    };
    let page = format!(
        "<!doctype html><html><head><meta charset=utf-8><title>explain: {scene}</title><style>\
body{{font:14px system-ui,sans-serif;margin:1.5em;background:#fafafa}}\
.grid{{display:grid;grid-template-columns:repeat(3,minmax(0,360px));gap:0 1em}}figure{{margin:0 0 1em 0}}img{{width:100%;image-rendering:pixelated;border:1px solid #ccc}}table{{border-collapse:collapse}}\
td,th{{padding:2px 8px;border-bottom:1px solid #ddd;text-align:left}}tr.best{{background:#e6f4e6}}</style></head><body>\
<h1>Which mistake explains {frame}?</h1><p>{verdict}. Scene <code>{scene}</code>, {w}×{h}, {n} hypotheses in {secs:.1} s.</p>\
<div class=grid><figure><img src=frame.png alt=frame><figcaption>the frame</figcaption></figure>\
<figure><img src=closest.png alt=closest><figcaption>the reference with {closest}</figcaption></figure>\
<figure><img src=flip-closest.png alt='FLIP closest'><figcaption>FLIP: frame vs {closest}</figcaption></figure>\
<div></div><figure><img src=contract.png alt=contract><figcaption>the reference (contract)</figcaption></figure>\
<figure><img src=flip-contract.png alt='FLIP contract'><figcaption>FLIP: frame vs the contract</figcaption></figure></div>\
<h2>Hypotheses, best first</h2><table><tr><th>rank</th><th>hypothesis</th><th>FLIP mean</th><th>interior within 1/255</th>\
<th>gain over the contract</th><th>regions (FLIP mean)</th></tr>\n{rows}</table></body></html>\n",
        scene = esc(&e.scene),
        frame = esc(&e.frame.display().to_string()),
        closest = esc(&e.closest),
        n = e.hypotheses.len(),
        secs = e.seconds,
    );
    std::fs::write(out.join("index.html"), page).map_err(io(&out.join("index.html")))
}

/// One frame of a confusion run ([`confusion`]): a realtime frame drawn with a mistake (or
/// clean), and what `explain` made of it.
#[derive(Clone, Debug, Serialize)]
pub struct ConfusionRow {
    /// The case (`scene/mode`).
    pub case: String,
    /// The mistake drawn (`contract`: the clean frame).
    pub drawn: String,
    /// Share of pixels where the drawn frame differs from the clean one by more than one 8-bit
    /// step (0 for the clean frame).
    pub changed: f64,
    /// Whether the mistake shows in this frame (at least [`SHOWS`] of its pixels changed).
    pub shows: bool,
    /// The closest hypothesis.
    pub closest: String,
    /// The drawn mistake's rank among the hypotheses (1: closest).
    pub rank: usize,
    /// Whether the drawn mistake is the closest or tied with it.
    pub first_or_tied: bool,
    /// Hypotheses tried.
    pub hypotheses: usize,
    /// Seconds `explain` took.
    pub seconds: f64,
}

/// The share of a frame's pixels a mistake must change to show in it (64 pixels of 800×800).
pub const SHOWS: f64 = 1e-4;

/// Draws each case (a scene file, a mode's overrides) clean and with every mistake of the
/// catalogue that applies (`only`: these alone), with the realtime renderer, and explains each
/// frame: the measure of `explain` (docs/explain.md).
pub fn confusion(
    cases: &[(String, PathBuf, scene::Overrides)],
    only: &[Mutant],
    progress: &mut dyn FnMut(&ConfusionRow),
) -> Result<Vec<ConfusionRow>, ConfusionError> {
    let renderer = realtime::Renderer::new_headless()?;
    let mut rows = vec![];
    for (case, path, overrides) in cases {
        let mut scene = scene::load(path)?;
        overrides.apply(&mut scene)?;
        let draw = |inject: Option<Mutant>| -> Result<Frame, ConfusionError> {
            let o = realtime::CaptureOptions { hdr: false, masks: false, msaa: 1, view: scene::View::Color, inject };
            Ok(Frame::from_image(&renderer.capture(&scene, &o)?.color))
        };
        let clean = draw(None)?;
        let mistakes: Vec<Option<Mutant>> = std::iter::once(None).chain(candidates(&scene).into_iter().filter(|m| only.is_empty() || only.contains(m)).map(Some)).collect();
        for drawn in mistakes {
            let frame = if drawn.is_some() { draw(drawn)? } else { clean.clone() };
            let changed = changed_share(&frame, &clean);
            let name = drawn.map_or_else(|| "contract".to_owned(), |m| m.name().to_owned());
            let label = PathBuf::from(format!("{case} with {name}"));
            let e = explain_frame(&frame, &mut ExplainOptions { frame: &label, scene: &scene, floor: None, out: None, progress: &mut |_, _, _| {} })?;
            let rank = e.hypotheses.iter().position(|h| h.name == name).map_or(usize::MAX, |i| i + 1);
            let row = ConfusionRow {
                case: case.clone(),
                drawn: name.clone(),
                changed,
                shows: drawn.is_none() || changed >= SHOWS,
                first_or_tied: rank == 1 || e.tied.contains(&name),
                closest: e.closest.clone(),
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
    fn bundled_thresholds_give_each_bundled_scene_a_floor() {
        for p in scene::bundled_scenes() {
            let s = scene::load(&p).unwrap();
            let f = noise_floor(&s);
            assert!(f > 0.0 && f <= 0.02, "{}: floor {f}", s.name);
        }
    }

    #[test]
    fn floor_follows_the_frames_mode() {
        // The gate loosens the FLIP bound of cone-edge's Gouraud/OpenGL cases alone (vertices
        // on the hard cone's edge): the floor of a frame in that mode is that bound, not the
        // scene's.
        let mut s = scene::load(&scene::assets_dir().join("scenes/hard/cone-edge.toml")).unwrap();
        let mode = |shading, spot| scene::Overrides { shading: Some(shading), blinn: Some(false), spot: Some(spot), ..Default::default() };
        mode(scene::Shading::Phong, scene::SpotModel::Off).apply(&mut s).unwrap();
        let plain = noise_floor(&s);
        mode(scene::Shading::Gouraud, scene::SpotModel::OpenGl).apply(&mut s).unwrap();
        assert!(noise_floor(&s) > 2.0 * plain, "{} vs {plain}", noise_floor(&s));
    }

    fn h(name: &str, mistakes: Vec<Mutant>, flip: f64, mae: f64) -> Hypothesis {
        let regions = vec![RegionScore { region: "all", pixels: 1, flip_mean: flip, within_tolerance: 1.0, mean_abs: mae }];
        Hypothesis { name: name.into(), mistakes, flip_mean: flip, interior_within_tolerance: 1.0, gain: 0.0, regions, seconds: 0.0 }
    }

    #[test]
    fn ranking_is_flip_then_error_then_fewest_mistakes() {
        let mut v = vec![
            h("no-emission", vec![Mutant::NoEmission], 0.002, 0.1),
            h("contract", vec![], 0.002, 0.1),
            h("d3d-gated", vec![Mutant::D3dGated], 0.001, 0.5),
            h("no-global-ambient", vec![Mutant::NoGlobalAmbient], 0.002, 0.05),
        ];
        rank(&mut v);
        let names: Vec<&str> = v.iter().map(|h| h.name.as_str()).collect();
        assert_eq!(names, ["d3d-gated", "no-global-ambient", "contract", "no-emission"]);
    }
}
