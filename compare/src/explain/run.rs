//! `compare explain`'s run: the contract and every single entry rendered and scored, the beam
//! search when none passes ([`crate::explain::search`]), the numbers fitted
//! ([`crate::explain::fit`]), the verdict assembled ([`crate::explain::verdict`]) and the page
//! written ([`crate::explain::page`]).

use std::path::Path;
use std::time::Instant;

use scene::mutants::{Mutant, Mutants};
use scene::params::Param;
use scene::{Effects, Scene};

use crate::explain::fit::{Fit, FitValue, Searched};
use crate::explain::predict::Predictor;
use crate::explain::score::Judge;
use crate::measure::flip::FlipMap;
use crate::measure::frame::Frame;
use crate::report::gate::{Bounds, Thresholds};
use crate::explain::page::write_page;
pub use crate::explain::render::{candidates, contract_regions};
use crate::explain::render::{contract_envelope, render_all, render_contract, render_hypothesis, render_with, score_all, shown};
pub use crate::explain::screen::{frames_small, shown_small, CLOSER_SHARE};
pub use crate::explain::screen::Earlier;
use crate::explain::screen::{screened, ScreenInput};
use crate::explain::search::{complete, grow, reach_of};
use crate::explain::verdict::{fold, hypothesis, rank, Entry, ExplainError, Explanation, Hypothesis, Rect, Shown, Verdict, NEAR, TIE};

/// The gate's thresholds as bundled (the default bounds).
const THRESHOLDS: &str = include_str!("../../thresholds.toml");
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

/// A frame's judge kept for hypotheses its caller renders itself (`compare grade`'s numbers
/// fitted once for a whole build): the contract's frame and its kept reference, the judge with
/// the contract's comparison as its base and its envelope.
pub struct FrameJudge<'a> {
    /// The contract's frame.
    pub contract: reference::Frame,
    /// The contract's reference kept for hypotheses.
    pub kept: reference::Contract,
    /// The frame's judge.
    pub judge: Judge<'a>,
    msaa: u32,
}

impl<'a> FrameJudge<'a> {
    /// The judge of `frame` (its `ignored` pixels left out) as a frame of `scene` drawn with
    /// sample pattern `msaa`, by `bounds`.
    pub fn new(frame: &'a Frame, ignored: &'a [bool], scene: &Scene, bounds: Bounds, msaa: u32) -> Result<Self, ExplainError> {
        let (contract, kept) = render_contract(scene, msaa)?;
        let envelope = contract_envelope(scene, &contract, msaa)?;
        let regions = contract_regions(scene, &contract, ignored);
        let mut judge = Judge::new(frame, ignored, &regions, bounds).with_envelope(envelope);
        judge.score_as_base(&contract.color.rgba);
        Ok(FrameJudge { contract, kept, judge, msaa })
    }

    /// The frame against `scene` drawn with `set` and `settings`: whether the gate passes it,
    /// and the share of the contract's pixels that drawing moves by more than one step.
    pub fn try_set(&self, scene: &Scene, set: &[Mutant], settings: &[(Param, f64)]) -> Result<(bool, f64), ExplainError> {
        let r = render_with(&self.kept, scene, Mutants::of(set), settings, self.msaa)?;
        let (_, failures, _) = self.judge.score(&r.color.rgba);
        Ok((failures.is_empty(), crate::measure::metrics::moved_share(&r.color.rgba, &self.contract.color.rgba)))
    }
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
    /// Whether to fit the scene's numbers too ([`crate::explain::fit`]; `--no-fits` leaves them out).
    pub fits: bool,
    /// A quick screen before the search ([`crate::explain::screen`]), for a caller that judges
    /// many frames of one build (`compare grade`, which passes what earlier frames named):
    /// where the gate passes the frame against the contract, one of those entries, all of them
    /// (those that apply) or an earlier frame's answer, that is the answer, without the search,
    /// the ties and the fits; else all of them less one each, then the entries that bring the
    /// frame's copy at a quarter of its size clearly closer are tried at full size (alone, with
    /// them, in place of each, together, in pairs) before the whole search. What each entry
    /// would change ([`Explanation::shows`]) is then measured at a quarter of the size.
    /// `None`: the whole search.
    pub screen: Option<&'a Earlier>,
    /// Entries of the catalogue left out of the search (empty: none): the leave-family-out
    /// bench explains frames of a family's mistakes with the rest of the catalogue.
    pub leave_out: &'a [Mutant],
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

/// Refuses a frame `explain` cannot judge, before anything is rendered: one of another size than
/// `scene`'s, `ignore` rectangles outside it or over all of it, a blank frame (every pixel left
/// in one colour). `path` names the frame in the error. The pixels ignored (empty: none).
pub fn check_frame(frame: &Frame, path: &Path, scene: &Scene, ignore: &[Rect]) -> Result<Vec<bool>, ExplainError> {
    if [frame.width, frame.height] != scene.size {
        return Err(ExplainError::Size { path: path.to_path_buf(), frame: [frame.width, frame.height], scene: scene.size });
    }
    let ignored = ignored_pixels(ignore, scene.size)?;
    let mut seen = frame.rgb.iter().enumerate().filter(|(i, _)| !ignored.get(*i).copied().unwrap_or(false)).map(|(_, &p)| crate::measure::frame::rgb8(p));
    let first = seen.next().expect("some pixel is not ignored");
    if seen.all(|p| p == first) {
        return Err(ExplainError::Blank { path: path.to_path_buf(), rgb: first });
    }
    Ok(ignored)
}

/// The frame in file `path`, read and checked for `scene` as [`check_frame`] checks it.
pub fn check_frame_file(path: &Path, scene: &Scene, ignore: &[Rect]) -> Result<Frame, ExplainError> {
    let frame = Frame::load(path)?;
    check_frame(&frame, path, scene, ignore)?;
    Ok(frame)
}

/// Explains `frame` (already read; `opts.frame` only names it): every hypothesis, best first.
pub fn explain_frame(frame: &Frame, opts: &mut ExplainOptions) -> Result<Explanation, ExplainError> {
    let start = Instant::now();
    let scene = opts.scene;
    let ignored = check_frame(frame, opts.frame, scene, opts.ignore)?;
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
    let singles: Vec<Mutant> = candidates(scene).into_iter().filter(|m| !opts.leave_out.contains(m)).collect();
    let total = 1 + singles.len();
    (opts.progress)(0, total, "contract");

    let t = Instant::now();
    let (contract, kept) = render_contract(scene, msaa)?;
    // The contract's envelope, measured by the screen where there is one (and kept for the
    // search where the screen passes nothing), else beside the singles below.
    let mut envelope = None;
    if let Some(first) = opts.screen {
        let offsets = contract_envelope(scene, &contract, msaa)?;
        let input = ScreenInput { frame, ignored: &ignored, scene, earlier: first, leave_out: opts.leave_out };
        match screened(&input, &bounds, &contract, &kept, offsets, opts.progress)? {
            Ok(s) => {
                let e = answer(opts, bounds.clone(), s.hypotheses, Tried { pairs_tried: false, fits: vec![], fits_searched: vec![] }, s.shows, s.judge.has_envelope(), start);
                page(opts, &e, frame, &contract, &s.contract_flip, &kept, &s.judge)?;
                return Ok(e);
            }
            Err(offsets) => envelope = Some(offsets),
        }
    }
    // The contract's comparison (regions, FLIP, tile sums) on a thread of its own while the
    // singles are rendered: the two overlap where either leaves a core idle.
    let (judged, rendered) = std::thread::scope(|threads| {
        let judging = threads.spawn(|| -> Result<_, ExplainError> {
            let envelope = match envelope {
                Some(offsets) => offsets,
                None => contract_envelope(scene, &contract, msaa)?,
            };
            let regions = contract_regions(scene, &contract, &ignored);
            let mut judge = Judge::new(frame, &ignored, &regions, bounds.clone()).with_envelope(envelope);
            let (scores, failures, contract_flip) = judge.score_as_base(&contract.color.rgba);
            Ok((judge, hypothesis(vec![], scores, failures, t.elapsed().as_secs_f64()), contract_flip, regions))
        });
        let rendered = render_all(scene, &kept, singles.iter().map(|&m| vec![m]).collect(), opts.progress, 1, total);
        (judging.join().expect("the contract's comparison does not panic"), rendered)
    });
    let (judge, contract_row, contract_flip, regions) = judged?;
    let rendered = rendered?;
    // What each entry changes of the contract's frame, by region (the search's pruning).
    let reach = reach_of(&rendered, &contract.color.rgba, &regions);
    let shows = shown(&rendered, &contract.color.rgba, &ignored);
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
    let mut e = answer(opts, bounds, hypotheses, Tried { pairs_tried, fits, fits_searched }, shows, judge.has_envelope(), start);
    if e.verdict == Verdict::NotExplained {
        // Nothing passes: where the difference lies, from the closest hypothesis where it comes
        // near the frame, else from the contract.
        let t = Instant::now();
        e.near = e.gain_share() >= NEAR;
        // From the closest hypothesis where it comes near and what it leaves is located with
        // less left over, else from the contract.
        if let Some((_, lit)) = regions.iter().find(|(n, _)| *n == "lit") {
            let basis = crate::explain::locate::Basis::of(scene)?;
            let (from_contract, left_contract) = basis.locate(frame, &contract.color.rgba, lit, "the contract's")?;
            let (from_closest, left_closest) = if e.near { basis.locate(frame, &render_hypothesis(&kept, scene, &e.hypotheses[0], msaa)?.color.rgba, lit, "what the closest set draws")? } else { (vec![], f64::INFINITY) };
            // What the closest set leaves, where it is located and less of the difference is
            // left unexplained than the contract's location leaves: its entries explain their
            // part and the location the rest (a wrong closest set leaves a remainder that is no
            // part of the equation, and is not located) — unless the contract's location
            // explains nearly all of the difference alone, which needs no entry.
            let whole = from_contract.iter().map(|l| l.share).sum::<f64>() >= crate::explain::locate::WHOLE_SHARE;
            e.located_from_closest = !from_closest.is_empty() && (from_contract.is_empty() || (left_closest < left_contract && !whole));
            e.located = if e.located_from_closest { from_closest } else { from_contract };
        }
        if !e.near || (!e.located.is_empty() && !e.located_from_closest) {
            // Its entries are no answer (they come nowhere near, or the difference is located
            // from the contract): not listed as if they were the cause.
            e.entries.clear();
        }
        e.locate_seconds = t.elapsed().as_secs_f64();
        e.seconds = start.elapsed().as_secs_f64();
    }
    page(opts, &e, frame, &contract, &contract_flip, &kept, &judge)?;
    Ok(e)
}

/// Writes explanation `e`'s page where [`ExplainOptions::out`] asks for one: the closest
/// hypothesis rendered again (cheaper than keeping every frame) and scored by `judge`.
fn page(opts: &ExplainOptions, e: &Explanation, frame: &Frame, contract: &reference::Frame, contract_flip: &FlipMap, kept: &reference::Contract, judge: &Judge) -> Result<(), ExplainError> {
    if let Some(out) = opts.out {
        let closest = render_hypothesis(kept, opts.scene, &e.hypotheses[0], opts.msaa)?;
        let (_, _, closest_flip) = judge.score(&closest.color.rgba);
        write_page(out, e, frame, &contract.color, contract_flip, &closest.color, &closest_flip)?;
    }
    Ok(())
}
/// What the search tried beyond the singles: pairs and fits.
struct Tried {
    pairs_tried: bool,
    fits: Vec<Fit>,
    fits_searched: Vec<Searched>,
}

/// The explanation of ranked `hypotheses` (best first): their gains over the contract, the
/// verdict of the best, the ranking folded.
fn answer(opts: &ExplainOptions, bounds: Bounds, mut hypotheses: Vec<Hypothesis>, searched: Tried, shows: Vec<Shown>, envelope: bool, start: Instant) -> Explanation {
    let scene = opts.scene;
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
    Explanation {
        frame: opts.frame.to_path_buf(),
        scene: scene.name.clone(),
        case: case_of(scene),
        size: scene.size,
        msaa: opts.msaa,
        ignored: opts.ignore.to_vec(),
        bounds,
        verdict,
        explained: verdict != Verdict::NotExplained,
        closest: best.name.clone(),
        entries: best.members().into_iter().map(Entry::of).collect(),
        tied: rows[0].hypotheses[1..].to_vec(),
        pairs_tried: searched.pairs_tried,
        shows,
        envelope,
        rows,
        hypotheses,
        fits: searched.fits,
        fits_searched: searched.fits_searched,
        located: vec![],
        located_from_closest: false,
        near: true,
        locate_seconds: 0.0,
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// Fits the scene's numbers ([`crate::explain::fit`]) on the contract and on the closest hypothesis of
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
    let searcher = crate::explain::fit::Searcher::new(frame, ignored, scene, msaa, kept).map_err(|source| ExplainError::Reference { hypothesis: "the reduced contract".into(), source })?;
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
        for f in found.into_iter().filter(crate::explain::fit::Found::counts).take(crate::explain::fit::CONFIRMED) {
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
            let digits = if f.param.whole() { 0 } else { crate::explain::fit::digits_for(f.interval[1] - f.interval[0]) };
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
#[cfg(test)]
mod tests {
    use super::*;
    use crate::explain::score::RegionScore;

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
