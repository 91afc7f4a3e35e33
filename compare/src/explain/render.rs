//! The renders and scores behind every hypothesis: the contract's reference kept for them, each
//! set of entries (and fitted numbers) rendered from it, and the frame scored against each
//! rendered set in parallel.

use std::time::Instant;

use scene::mutants::{Mutant, Mutants};
use scene::params::Param;
use scene::Scene;

use crate::explain::score::Judge;
use crate::explain::verdict::{hypothesis, ExplainError, Hypothesis};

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
