//! The renders and scores behind every hypothesis: the entries that apply to a scene, the
//! contract's reference kept for them and the regions a frame is judged over, each set of entries
//! (and fitted numbers) rendered from it, the frame scored against each rendered set in
//! parallel, and what each entry changes of the contract's frame.

use std::time::Instant;

use scene::mutants::{Mutant, Mutants};
use scene::params::Param;
use scene::Scene;

use crate::explain::score::Judge;
use crate::explain::verdict::{hypothesis, ExplainError, Hypothesis, Shown};
use crate::measure::masks::{regions, Masks};

/// Renders the contract's reference of `scene` (its colour, masks and specular term: the
/// regions), kept for the hypotheses ([`reference::Contract`]).
pub(crate) fn render_contract(scene: &Scene, msaa: u32) -> Result<(reference::Frame, reference::Contract), ExplainError> {
    let settings = reference::Settings { outputs: reference::Outputs::COMPARE, msaa, ..Default::default() };
    reference::render_contract(scene, &settings).map_err(|source| ExplainError::Reference { hypothesis: "contract".into(), source })
}

/// The envelope of the contract's frame `contract` of `scene` under the driver's freedom in
/// mipmapped lookups, as offsets per RGBA byte (`crate::measure::envelope::offsets`; empty where
/// the scene samples no mipmapped texture): measured once, carried to every hypothesis.
pub(crate) fn contract_envelope(scene: &Scene, contract: &reference::Frame, msaa: u32) -> Result<Vec<[i16; 2]>, ExplainError> {
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, msaa, ..Default::default() };
    let e = reference::render_envelope(scene, &settings).map_err(|source| ExplainError::Reference { hypothesis: "contract's envelope".into(), source })?;
    Ok(e.map_or_else(Vec::new, |e| crate::measure::envelope::offsets(&contract.color, &e.low, &e.high)))
}

/// Renders the reference of `scene` with `mistakes` from `contract` (the blocks they change
/// traced again), into `previous`'s buffers.
pub(crate) fn render(contract: &reference::Contract, scene: &Scene, mistakes: Mutants, previous: Option<reference::Frame>) -> Result<reference::Frame, ExplainError> {
    contract.render(scene, mistakes, previous).map_err(|source| ExplainError::Reference { hypothesis: mistakes.to_string(), source })
}

/// Renders each of `sets` from the contract, one after the other, each into the previous one's
/// buffers (the reference parallelises within a frame): the colour and the seconds of each.
#[allow(clippy::type_complexity)]
pub(crate) fn render_all(scene: &Scene, contract: &reference::Contract, sets: Vec<Vec<Mutant>>, progress: &mut dyn FnMut(usize, usize, &str), done: usize, total: usize) -> Result<Vec<(Vec<Mutant>, Vec<u8>, f64)>, ExplainError> {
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
pub(crate) fn score_all(judge: &Judge, rendered: &[(Vec<Mutant>, Vec<u8>, f64)]) -> Vec<Hypothesis> {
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

/// Renders hypothesis `h` at full size: from the kept contract, or afresh where a fitted
/// number moves the frame (a light, the camera).
pub(crate) fn render_hypothesis(kept: &reference::Contract, scene: &Scene, h: &Hypothesis, msaa: u32) -> Result<reference::Frame, ExplainError> {
    let settings: Vec<(Param, f64)> = h.fits.iter().map(|f| (f.param, f.value)).collect();
    render_with(kept, scene, Mutants::of(&h.members()), &settings, msaa)
}

/// Renders `scene` with `mistakes` and `settings` at full size (see [`render_hypothesis`]).
pub(crate) fn render_with(kept: &reference::Contract, scene: &Scene, mistakes: Mutants, settings: &[(Param, f64)], msaa: u32) -> Result<reference::Frame, ExplainError> {
    let err = |source| ExplainError::Reference { hypothesis: format!("{mistakes} with {}", settings.iter().map(|(p, v)| format!("{p}={v}")).collect::<Vec<_>>().join(", ")), source };
    let mut changed = scene.clone();
    scene::params::apply(settings, &mut changed).expect("a fitted value stays within its parameter's range");
    crate::explain::fit::render_set(Some(kept), &changed, mistakes, settings, [msaa, 1], None).map_err(err)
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
    let lit = crate::report::compared::lit_objects(scene);
    let mut named = regions(&masks, &masks, &lit).named;
    if let Some(h) = crate::report::backends::highlights_of(scene, contract) {
        crate::measure::masks::push_highlights(&mut named, &h);
    }
    if scene.sky.is_some() {
        crate::measure::masks::push_sky(&mut named, &masks, &masks);
    }
    for (_, sel) in named.iter_mut() {
        for (k, &ig) in sel.iter_mut().zip(ignored) {
            *k &= !ig;
        }
    }
    named.into_iter().filter(|(_, s)| s.iter().any(|&b| b)).collect()
}

/// Per single entry rendered, the share of the pixels not `ignored` it moves from `contract` by
/// more than one step on some channel ([`crate::explain::Explanation::shows`]).
pub(crate) fn shown(rendered: &[(Vec<Mutant>, Vec<u8>, f64)], contract: &[u8], ignored: &[bool]) -> Vec<Shown> {
    let kept = |i: usize| !ignored.get(i).copied().unwrap_or(false);
    let n = (0..contract.len() / 4).filter(|&i| kept(i)).count().max(1);
    rendered
        .iter()
        .filter(|(set, _, _)| set.len() == 1)
        .map(|(set, rgba, _)| {
            let moved = (0..contract.len() / 4).filter(|&i| kept(i) && crate::measure::metrics::moves(rgba, contract, i)).count();
            Shown { entry: set[0].name(), changed: moved as f64 / n as f64 }
        })
        .collect()
}

