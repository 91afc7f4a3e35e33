//! The beam search over combinations of catalogue entries: which sets grow from which (pruned
//! by the regions each entry changes and by the choices a build makes once, with predicted
//! pairs where entries work together), and the completeness check of a passing set.

use scene::mutants::{Mutant, Mutants};
use scene::Scene;

use crate::explain::predict::{Predictor, PREDICTED};
use crate::explain::score::Judge;
use crate::explain::render::{render, render_all, score_all};
use crate::explain::verdict::{rank, ExplainError, Hypothesis, SHOWS, TIE};

/// The most entries (mistakes and variants) a hypothesis of the search holds: builds carry two
/// to four mistakes, and a variant or two beside them.
pub const MAX_ENTRIES: usize = 5;

/// The beam's width: how many sets of each size the search grows by one entry.
pub const BEAM: usize = 5;

/// The regions a hypothesis fails in (from its failures, "… (lit)"); `None` where it fails on
/// the whole frame or its interior, which any entry may mend.
pub(crate) fn failing_regions(h: &Hypothesis) -> Option<Vec<&str>> {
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
pub(crate) fn with_entry(members: &[Mutant], m: Mutant) -> Option<Vec<Mutant>> {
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
pub(crate) fn grow(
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
pub(crate) fn distinct(mut sets: Vec<Hypothesis>) -> Vec<Hypothesis> {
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
pub(crate) fn reach_of(rendered: &[(Vec<Mutant>, Vec<u8>, f64)], contract: &[u8], regions: &[(&'static str, Vec<bool>)]) -> Vec<(Mutant, Vec<&'static str>)> {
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
pub(crate) fn complete(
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
pub(crate) const MORE_WITHIN_LOSS: f64 = 2.0;
