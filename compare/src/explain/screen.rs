//! The screen of a frame whose build's earlier frames named entries (`compare grade`): each
//! entry named, all of them and each earlier frame's answer first, then the named less one
//! each, then the entries that bring a reduced copy of the frame clearly closer to the closest
//! set so far (up to [`ROUNDS`] times), each set rendered from the kept contract and scored at
//! full size — before the whole search of [`crate::explain::search`], which runs only where
//! none passes.
//! Also the quarter-size renders behind it (the reduced contract and every entry that applies),
//! which the grade's capture plan and the frames a gate's bounds pass share.

use scene::mutants::Mutant;
use scene::Scene;

use crate::explain::render::{candidates, contract_regions, render_all, render_contract, score_all, shown};
use crate::explain::score::Judge;
use crate::explain::search::complete;
use crate::explain::verdict::{hypothesis, ExplainError, Hypothesis, Shown, SHOWS};
use crate::measure::flip::FlipMap;
use crate::measure::frame::Frame;
use crate::report::gate::Bounds;

/// What the screen found where a set passes: the hypotheses it scored (ranked), what each entry
/// shows (measured at a quarter of the size), and the judge with the contract's comparison.
pub(crate) struct Screened<'a> {
    pub hypotheses: Vec<Hypothesis>,
    pub shows: Vec<Shown>,
    pub judge: Judge<'a>,
    /// The contract's FLIP map (the page's).
    pub contract_flip: FlipMap,
}

/// What a build's earlier frames named: every entry (in the order they were named) and each
/// frame's answer (its set of entries, and the sets of no more entries it could not tell from it).
#[derive(Debug, Clone, Default)]
pub struct Earlier {
    /// Every entry earlier frames named.
    pub named: Vec<Mutant>,
    /// Each earlier frame's answers, as sets.
    pub answers: Vec<Vec<Mutant>>,
}

impl Earlier {
    /// Adds a frame's answer `set` (and its entries to those named).
    pub fn add(&mut self, set: &[Mutant]) {
        for &m in set {
            if !self.named.contains(&m) {
                self.named.push(m);
            }
        }
        if !set.is_empty() && !self.answers.iter().any(|a| same_set(a, set)) {
            self.answers.push(set.to_vec());
        }
    }
}

/// Whether `a` and `b` hold the same entries.
fn same_set(a: &[Mutant], b: &[Mutant]) -> bool {
    a.len() == b.len() && a.iter().all(|m| b.contains(m))
}

/// What the screen is given: the frame (its `ignored` pixels), its scene, what earlier frames
/// named and the entries left out of the catalogue.
pub(crate) struct ScreenInput<'a> {
    pub frame: &'a Frame,
    pub ignored: &'a [bool],
    pub scene: &'a Scene,
    pub earlier: &'a Earlier,
    pub leave_out: &'a [Mutant],
}

/// Renders each of `sets` from the kept contract and scores the frame against each
/// ([`render_all`], [`score_all`]), added to `hypotheses`.
fn try_sets(scene: &Scene, kept: &reference::Contract, judge: &Judge, sets: Vec<Vec<Mutant>>, hypotheses: &mut Vec<Hypothesis>) -> Result<(), ExplainError> {
    let rendered = render_all(scene, kept, sets, &mut |_, _, _| {}, 0, 0)?;
    hypotheses.extend(score_all(judge, &rendered));
    Ok(())
}

/// The screen (module doc): the contract (its envelope `envelope`), then each entry earlier
/// frames named that applies, all of them together and each earlier frame's answer, then
/// (where none passes) all of them less one each, then the entries that bring the frame's
/// reduced copy closer ([`closer_to`], [`sets_with`]); what it found when a set passes, else
/// the envelope back for the search.
pub(crate) fn screened<'a>(input: &ScreenInput<'a>, bounds: &Bounds, contract: &reference::Frame, kept: &reference::Contract, envelope: Vec<[i16; 2]>, progress: &mut dyn FnMut(usize, usize, &str)) -> Result<Result<Screened<'a>, Vec<[i16; 2]>>, ExplainError> {
    let ScreenInput { frame, ignored, scene, earlier, leave_out } = *input;
    let t = std::time::Instant::now();
    let kept_envelope = envelope.clone();
    let regions = contract_regions(scene, contract, ignored);
    let mut judge = Judge::new(frame, ignored, &regions, bounds.clone()).with_envelope(envelope);
    let (scores, failures, contract_flip) = judge.score_as_base(&contract.color.rgba);
    let mut hypotheses = vec![hypothesis(vec![], scores, failures, t.elapsed().as_secs_f64())];
    // Scored even where the contract passes: a mistake the gate's bounds let pass may still be
    // the better answer (`complete`, as the whole search asks of its best set).
    let apply: Vec<Mutant> = earlier.named.iter().copied().filter(|m| m.applies_to(scene)).collect();
    let mut sets: Vec<Vec<Mutant>> = apply.iter().map(|&m| vec![m]).collect();
    if apply.len() > 1 {
        sets.push(apply.clone());
    }
    // Each earlier frame's answer, of the entries that apply here (a build's mistakes, as a
    // frame of another mode showed them together).
    for answer in &earlier.answers {
        let set: Vec<Mutant> = answer.iter().copied().filter(|m| m.applies_to(scene)).collect();
        if !set.is_empty() && consistent(&set) && !sets.iter().any(|s| same_set(s, &set)) {
            sets.push(set);
        }
    }
    try_sets(scene, kept, &judge, sets, &mut hypotheses)?;
    let mut reach: Vec<(Mutant, Vec<&'static str>)> = apply.iter().map(|&m| (m, vec![])).collect();
    complete(scene, kept, &judge, &reach, &mut hypotheses, progress, 0)?;
    if !hypotheses[0].passes && apply.len() > 2 {
        // An entry earlier frames named may be wrong here (one of another shader's copy, or a
        // stand-in an earlier frame could not tell from the build's): the named less one each.
        let less: Vec<Vec<Mutant>> = (0..apply.len()).map(|i| apply.iter().enumerate().filter(|&(k, _)| k != i).map(|(_, &m)| m).collect()).filter(|set: &Vec<Mutant>| consistent(set)).collect();
        try_sets(scene, kept, &judge, less, &mut hypotheses)?;
        complete(scene, kept, &judge, &reach, &mut hypotheses, progress, 0)?;
    }
    if !hypotheses[0].passes {
        // Nothing earlier frames named passes: from the closest set tried so far (the named, the
        // named less one, an entry of them, or the contract), the entries that bring the frame's
        // reduced copy clearly closer are tried at full size — each added alone, to the base and
        // in place of each entry of it, all of them together, and each pair of the closest few —
        // then again from the closest set then, up to ROUNDS times, before the whole search.
        // The closest added entries first, at most MAX_ADDED of them.
        let mut bases: Vec<Vec<Mutant>> = vec![];
        for _ in 0..ROUNDS {
            let best = hypotheses.iter().find(|h| h.fits.is_empty()).map(|h| h.members()).unwrap_or_default();
            let base = if consistent(&best) { best } else { consistent_part(&apply) };
            if bases.contains(&base) {
                break;
            }
            let added: Vec<Mutant> = closer_to(frame, scene, ignored, &base)?.into_iter().filter(|m| !leave_out.contains(m)).take(MAX_ADDED).collect();
            bases.push(base.clone());
            if added.is_empty() {
                break;
            }
            let new: Vec<Vec<Mutant>> = sets_with(&base, &added).into_iter().filter(|set| !hypotheses.iter().any(|h| h.fits.is_empty() && h.members() == *set)).collect();
            try_sets(scene, kept, &judge, new, &mut hypotheses)?;
            for &m in &added {
                if !reach.iter().any(|(r, _)| *r == m) {
                    reach.push((m, vec![]));
                }
            }
            complete(scene, kept, &judge, &reach, &mut hypotheses, progress, 0)?;
            if hypotheses[0].passes {
                break;
            }
        }
        if !hypotheses[0].passes {
            return Ok(Err(kept_envelope));
        }
    }
    // A frame the gate passes may still show a mistake its bounds let through: the entries
    // whose reduced frames come clearly closer to it than the contract's are checked at full
    // size, as the whole search's completeness check checks every entry.
    // Only where the contract is the answer: a frame with mistakes named differs from the
    // contract where they change it, and its search's completeness check compares sets.
    let small = render_small(scene, ignored)?;
    let conforms = hypotheses[0].members().is_empty();
    let mut closer: Vec<Mutant> = if conforms { closer_small(frame, &small).into_iter().map(|(m, _)| m).filter(|m| !apply.contains(m)).collect() } else { vec![] };
    // In the catalogue's order, as the completeness check takes them.
    closer.sort_by_key(|m| Mutant::ALL.iter().position(|x| x == m));
    if !closer.is_empty() {
        reach.extend(closer.iter().map(|&m| (m, vec![])));
        complete(scene, kept, &judge, &reach, &mut hypotheses, progress, 0)?;
    }
    let shows = shown(&small.singles, &small.contract, &small.ignored);
    Ok(Ok(Screened { hypotheses, shows, judge, contract_flip }))
}

/// How many of the entries [`closer_to`] adds (the closest first) the screen tries in pairs.
const PAIRED: usize = 5;

/// How many times the screen looks for closer entries (each time from the closest set then).
const ROUNDS: usize = 3;

/// The most entries the screen adds to the named, the closest first.
const MAX_ADDED: usize = 6;

/// Whether `set` holds no two entries that cannot be in one build ([`Mutant::combines_with`]).
fn consistent(set: &[Mutant]) -> bool {
    set.iter().enumerate().all(|(i, a)| set[i + 1..].iter().all(|b| a.combines_with(*b)))
}

/// `named` cut to a set one build can hold: each entry kept where it combines with those kept
/// before it.
fn consistent_part(named: &[Mutant]) -> Vec<Mutant> {
    let mut out: Vec<Mutant> = vec![];
    for &m in named {
        if out.iter().all(|k| k.combines_with(m)) {
            out.push(m);
        }
    }
    out
}

/// The sets the screen tries at full size with entries `added` to the `named` ones: each added
/// alone, to the named (without the named it does not combine with) and in place of each one
/// of them, all of them together, and each pair of the first [`PAIRED`]; each set
/// once, none with two answers to one choice.
fn sets_with(named: &[Mutant], added: &[Mutant]) -> Vec<Vec<Mutant>> {
    let with = |extra: &[Mutant]| -> Vec<Mutant> { named.iter().copied().filter(|n| extra.iter().all(|e| e.combines_with(*n))).chain(extra.iter().copied()).collect() };
    let mut sets: Vec<Vec<Mutant>> = vec![];
    let mut push = |set: Vec<Mutant>| {
        if consistent(&set) && !set.is_empty() && !sets.iter().any(|s| s.len() == set.len() && s.iter().all(|m| set.contains(m))) {
            sets.push(set);
        }
    };
    for &a in added {
        push(vec![a]);
        push(with(&[a]));
        if named.len() > 1 {
            for n in named {
                push(with(&[a]).into_iter().filter(|m| m != n).collect());
            }
        }
    }
    if added.len() > 1 {
        push(with(added));
        let closest = &added[..added.len().min(PAIRED)];
        for (i, &a) in closest.iter().enumerate() {
            for &b in &closest[i + 1..] {
                push(with(&[a, b]));
            }
        }
    }
    sets
}

/// The samples per reduced pixel of [`closer_to`]'s renders, `N` for `N × N` (a box filter).
const CLOSER_SPP: u32 = 2;

/// The entries that, added to `named` (the entries of `scene` earlier frames named that apply),
/// bring `frame`'s reduced copy clearly closer than `named` alone ([`closer_small`], the
/// named set's reduced frame in the contract's place): the entries that apply, each rendered
/// with the named at a quarter of the scene's size, one sample per pixel.
fn closer_to(frame: &Frame, scene: &Scene, ignored: &[bool], named: &[Mutant]) -> Result<Vec<Mutant>, ExplainError> {
    let [w, h] = scene.size;
    let (sw, sh) = ((w / 4).max(1), (h / 4).max(1));
    let mut small = scene.clone();
    small.size = [sw, sh];
    // 2 × 2 samples per reduced pixel (a box over its 4 × 4 pixels, as the frame is reduced):
    // a highlight or an edge point-sampled at a quarter of the size differs from the frame's
    // reduced copy by more than many a mistake does.
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, spp: CLOSER_SPP, ..Default::default() };
    let (c, kept) = reference::render_contract(&small, &settings).map_err(|source| ExplainError::Reference { hypothesis: "the reduced contract".into(), source })?;
    let base = if named.is_empty() { c.color.rgba } else { render_all(&small, &kept, vec![named.to_vec()], &mut |_, _, _| {}, 0, 0)?.remove(0).1 };
    let others: Vec<Mutant> = candidates(&small).into_iter().filter(|m| !named.contains(m)).collect();
    let sets: Vec<Vec<Mutant>> = others.iter().map(|&m| named.iter().copied().filter(|n| n.combines_with(m)).chain([m]).collect()).collect();
    let singles = render_all(&small, &kept, sets, &mut |_, _, _| {}, 0, 0)?.into_iter().zip(&others).map(|((_, rgba, t), &m)| (vec![m], rgba, t)).collect();
    Ok(closer_small(frame, &Small { size: [sw, sh], contract: base, singles, ignored: reduced_ignored(ignored, [w, h]) }).into_iter().map(|(m, _)| m).collect())
}

/// `ignored` (of a frame of `size`) sampled at every fourth pixel: the reduced frame's.
fn reduced_ignored(ignored: &[bool], [w, h]: [u32; 2]) -> Vec<bool> {
    let (sw, sh) = ((w / 4).max(1), (h / 4).max(1));
    if ignored.is_empty() {
        vec![]
    } else {
        (0..sh).flat_map(|y| (0..sw).map(move |x| (x, y))).map(|(x, y)| ignored[((4 * y).min(h - 1) * w + (4 * x).min(w - 1)) as usize]).collect()
    }
}

/// The contract and every entry that applies rendered at a quarter of the scene's size (each
/// side), one sample per pixel, with `ignored` sampled at every fourth pixel.
struct Small {
    size: [u32; 2],
    contract: Vec<u8>,
    singles: Vec<(Vec<Mutant>, Vec<u8>, f64)>,
    ignored: Vec<bool>,
}

fn render_small(scene: &Scene, ignored: &[bool]) -> Result<Small, ExplainError> {
    let [w, h] = scene.size;
    let (sw, sh) = ((w / 4).max(1), (h / 4).max(1));
    let mut small = scene.clone();
    small.size = [sw, sh];
    let (c, kept) = render_contract(&small, 1)?;
    let singles = candidates(&small);
    let singles = render_all(&small, &kept, singles.iter().map(|&m| vec![m]).collect(), &mut |_, _, _| {}, 0, 0)?;
    Ok(Small { size: [sw, sh], contract: c.color.rgba, singles, ignored: reduced_ignored(ignored, [w, h]) })
}

/// The contract's frame of `scene` and each entry's that applies, at a quarter of the scene's
/// size (each side), one sample per pixel, as 8-bit RGBA (what [`shown_small`] measures).
pub fn frames_small(scene: &Scene) -> Result<(Vec<u8>, Vec<(Mutant, Vec<u8>)>), ExplainError> {
    let s = render_small(scene, &[])?;
    Ok((s.contract, s.singles.into_iter().map(|(set, rgba, _)| (set[0], rgba)).collect()))
}

/// [`Explanation::shows`] measured at a quarter of the scene's size (each side), one sample per
/// pixel: the contract and every entry that applies, `ignored` sampled at every fourth pixel.
pub fn shown_small(scene: &Scene, ignored: &[bool]) -> Result<Vec<Shown>, ExplainError> {
    let s = render_small(scene, ignored)?;
    Ok(shown(&s.singles, &s.contract, &s.ignored))
}

/// How much closer an entry's reduced frame must come to the reduced frame than the
/// contract's, over the pixels it moves (its squared error there at most this share of the
/// contract's), for [`closer_small`] to name it.
pub const CLOSER_SHARE: f64 = 0.5;

/// The entries of `small` whose reduced frame comes clearly closer to `frame` (box-filtered to
/// the reduced size, 8-bit) than the contract's, over the pixels each moves (at least [`SHOWS`]
/// of them): the mistakes a frame the gate's bounds pass may still show, to be checked at full
/// size, the closest first (with the share of the contract's squared error each leaves). Where a
/// frame's size is no multiple of 4, the blocks at its far edges are cut short.
fn closer_small(frame: &Frame, small: &Small) -> Vec<(Mutant, f64)> {
    let [sw, sh] = small.size;
    let w = frame.width as usize;
    let h = frame.height as usize;
    let reduced: Vec<[f64; 3]> = (0..sh as usize)
        .flat_map(|y| (0..sw as usize).map(move |x| (x, y)))
        .map(|(x, y)| {
            let mut sum = [0.0; 3];
            let mut n = 0.0f64;
            for yy in (4 * y)..(4 * y + 4).min(h) {
                for xx in (4 * x)..(4 * x + 4).min(w) {
                    let p = crate::measure::frame::rgb8(frame.rgb[yy * w + xx]);
                    for c in 0..3 {
                        sum[c] += p[c] as f64;
                    }
                    n += 1.0;
                }
            }
            sum.map(|v| v / n.max(1.0))
        })
        .collect();
    let kept = |i: usize| !small.ignored.get(i).copied().unwrap_or(false);
    let err = |rgba: &[u8], i: usize| (0..3).map(|c| (rgba[4 * i + c] as f64 - reduced[i][c]).powi(2)).sum::<f64>();
    let n = (0..reduced.len()).filter(|&i| kept(i)).count().max(1);
    let mut closer: Vec<(Mutant, f64)> = small
        .singles
        .iter()
        .filter_map(|(set, rgba, _)| {
            let moved: Vec<usize> = (0..reduced.len()).filter(|&i| kept(i) && crate::measure::metrics::moves(rgba, &small.contract, i)).collect();
            if (moved.len() as f64) < SHOWS * n as f64 || moved.is_empty() {
                return None;
            }
            let (by_entry, by_contract): (f64, f64) = moved.iter().fold((0.0, 0.0), |(a, b), &i| (a + err(rgba, i), b + err(&small.contract, i)));
            let share = by_entry / by_contract.max(f64::MIN_POSITIVE);
            (share <= CLOSER_SHARE).then_some((set[0], share))
        })
        .collect();
    closer.sort_by(|a, b| a.1.total_cmp(&b.1));
    closer
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_screen_tries_what_it_adds_alone_with_the_named_together_and_in_pairs() {
        use Mutant::*;
        let sets = sets_with(&[SpecularTwice], &[WorldSpaceLights, NoDiffuse]);
        for want in [vec![WorldSpaceLights], vec![NoDiffuse], vec![SpecularTwice, WorldSpaceLights], vec![SpecularTwice, NoDiffuse], vec![SpecularTwice, WorldSpaceLights, NoDiffuse]] {
            assert!(sets.contains(&want), "{want:?} in {sets:?}");
        }
        // Each set once (the pair with the named is all of them together here).
        assert_eq!(sets.len(), 5, "{sets:?}");
        // An added entry in place of each named one: a named entry may be a stand-in.
        let sets = sets_with(&[SpecularTwice, NoEmission], &[NNegated]);
        for want in [vec![SpecularTwice, NoEmission, NNegated], vec![NoEmission, NNegated], vec![SpecularTwice, NNegated], vec![NNegated]] {
            assert!(sets.contains(&want), "{want:?} in {sets:?}");
        }
        // One answer per choice: no-specular replaces specular-twice (both answer "the specular
        // term"), so with it alone the named set adds nothing.
        assert_eq!(sets_with(&[SpecularTwice], &[NoSpecular]), [vec![NoSpecular]]);
        // Named entries of earlier frames may answer one choice twice (tied alternatives): the
        // screen's base keeps the first answer of each, and no set it tries holds two.
        assert_eq!(consistent_part(&[SpecularTwice, NoSpecular, NoEmission]), [SpecularTwice, NoEmission]);
        assert!(!consistent(&[SpecularTwice, NoSpecular]) && consistent(&[SpecularTwice, NoEmission]));
        // Beyond PAIRED added entries, pairs of the first PAIRED only: each alone, all together,
        // and the pairs of the closest (the sixth in none).
        let many = [WorldSpaceLights, NoDiffuse, NoEmission, DiffuseMapIgnored, SpecularMapIgnored, NoGlobalAmbient];
        let sets = sets_with(&[], &many);
        assert_eq!(sets.len(), many.len() + 1 + PAIRED * (PAIRED - 1) / 2, "{sets:?}");
        assert!(sets.contains(&vec![WorldSpaceLights, NoDiffuse]) && !sets.iter().any(|s| s.len() == 2 && s.contains(&NoGlobalAmbient)));
    }
}

