//! One number for the whole build: a number of the scene or of the annex's formulas that the
//! build draws off (a shininess of 80 where the scene says 100) is one value in every frame, so
//! it is fitted once and judged across the frames, as a mistake is.
//!
//! After every frame is explained without fits, a frame nothing explains is searched for a
//! number ([`crate::explain::fit::Searcher`], on the contract), and each fit beyond its noise
//! floor, best first, is tried in every frame its parameter reaches: alone (the frame then holds
//! no mistake of the catalogue, only the number), else with the entries the frame's
//! explanation holds. The first value that passes the frame it was fitted on and that no frame
//! contradicts — a frame explained before, which the number moves by at least `SHOWS` and that
//! fails with it either way — is the build's: the frames it passes take it as their explanation.
//! So a frame that alone cannot tell a number from a mistake (the Gouraud/OpenGL frame of a
//! shininess of 80, which `shininess-90pct` also passes) takes the number the other frames need.
//! At most [`ROUNDS`] numbers are fitted, each on the next frame still unexplained.

use scene::mutants::{Kind, Mutant, Mutants};
use scene::params::Param;
use scene::Scene;

use crate::explain::fit::{digits_for, Found, Searcher, CONFIRMED};
use crate::explain::run::bounds_of;
use crate::explain::{ExplainError, FrameJudge, Verdict, SHOWS};
use crate::grade::evidence::{BuildNumber, FrameEvidence};
use crate::measure::frame::Frame;
use crate::report::gate::Thresholds;

/// At most how many numbers a build is searched for (each on a frame still unexplained).
pub const ROUNDS: usize = 2;

/// One frame of the build as the search for numbers reads it.
pub struct Judged<'a> {
    /// The frame's name (its mode).
    pub name: String,
    /// Its scene, the mode applied.
    pub scene: &'a Scene,
    /// The frame.
    pub frame: &'a Frame,
    /// Its ignored pixels (empty: none).
    pub ignored: &'a [bool],
    /// The entries (mistakes and variants) its explanation holds.
    pub entries: Vec<Mutant>,
}

/// Each frame's judge, made the first time a number is tried in it.
struct Judges<'a, 'b> {
    frames: &'b [Judged<'a>],
    thresholds: &'b Thresholds,
    msaa: u32,
    made: Vec<Option<FrameJudge<'a>>>,
}

impl<'a> Judges<'a, '_> {
    fn of(&mut self, j: usize) -> Result<&FrameJudge<'a>, ExplainError> {
        if self.made[j].is_none() {
            let f = &self.frames[j];
            self.made[j] = Some(FrameJudge::new(f.frame, f.ignored, f.scene, bounds_of(f.scene, self.thresholds), self.msaa)?);
        }
        Ok(self.made[j].as_ref().expect("made above"))
    }
}

/// Searches the build's numbers (module doc) and rewrites the evidence of the frames they
/// explain. `progress(what)`.
pub fn fit_build(frames: &[Judged], evidence: &mut [FrameEvidence], thresholds: &Thresholds, msaa: u32, progress: &mut dyn FnMut(&str)) -> Result<Vec<BuildNumber>, ExplainError> {
    let mut judges = Judges { frames, thresholds, msaa, made: frames.iter().map(|_| None).collect() };
    let mut numbers: Vec<BuildNumber> = vec![];
    let mut searched_on: Vec<usize> = vec![];
    for _ in 0..ROUNDS {
        let Some(k) = (0..frames.len()).find(|&k| evidence[k].verdict == Verdict::NotExplained && !searched_on.contains(&k) && !Param::of(frames[k].scene).is_empty()) else { break };
        searched_on.push(k);
        let params: Vec<Param> = Param::of(frames[k].scene).into_iter().filter(|p| !numbers.iter().any(|n| n.parameter == p.name())).collect();
        let found = {
            let jk = judges.of(k)?;
            let searcher = Searcher::new(frames[k].frame, frames[k].ignored, frames[k].scene, msaa, &jk.kept).map_err(|source| ExplainError::Reference { hypothesis: "the reduced contract".into(), source })?;
            progress(&format!("numbers on {}", frames[k].name));
            searcher.fit(Mutants::of(&[]), &params, &mut |what| progress(&format!("{what} on {}", frames[k].name))).map_err(|source| ExplainError::Reference { hypothesis: "fits on the contract".into(), source })?
        };
        for f in found.into_iter().filter(Found::counts).take(CONFIRMED) {
            progress(&format!("{}={:.4} across the build", f.param, f.best));
            let Some(explained) = across(&mut judges, evidence, &f, k)? else { continue };
            for (j, set) in &explained {
                let e = &mut evidence[*j];
                e.verdict = Verdict::Explained;
                e.named = set.iter().copied().filter(|m| m.kind() == Kind::Mistake).collect();
                e.alternatives = vec![e.named.clone()];
            }
            let digits = if f.param.whole() { 0 } else { digits_for(f.interval[1] - f.interval[0]) };
            numbers.push(BuildNumber {
                parameter: f.param.name(),
                what: f.param.what(),
                unit: f.param.unit(),
                scene_value: f.scene_value,
                value: f.best,
                interval: f.interval,
                digits,
                fitted_on: frames[k].name.clone(),
                frames: explained.iter().map(|(j, _)| frames[*j].name.clone()).collect(),
                requirements: f.param.requirements(),
            });
            break;
        }
    }
    Ok(numbers)
}

/// The frames fit `f` (found on frame `k`) explains, each with the entries it needs besides the
/// number — or none where it does not pass frame `k` or a frame contradicts it.
/// Frame by frame (its index), the entries it needs besides a number.
type Explains = Vec<(usize, Vec<Mutant>)>;

fn across(judges: &mut Judges, evidence: &[FrameEvidence], f: &Found, k: usize) -> Result<Option<Explains>, ExplainError> {
    let setting = [(f.param, f.best)];
    let mut explained = vec![];
    let frames = judges.frames;
    for (j, fr) in frames.iter().enumerate() {
        if !Param::of(fr.scene).contains(&f.param) {
            continue;
        }
        let jj = judges.of(j)?;
        let (alone, moved) = jj.try_set(fr.scene, &[], &setting)?;
        if alone {
            explained.push((j, vec![]));
            continue;
        }
        let own: Vec<Mutant> = fr.entries.iter().copied().filter(|m| m.applies_to(fr.scene)).collect();
        if !own.is_empty() && jj.try_set(fr.scene, &own, &setting)?.0 {
            explained.push((j, own));
            continue;
        }
        if j == k {
            return Ok(None);
        }
        // A frame explained without the number that the number would change: the build cannot
        // hold it.
        if evidence[j].verdict != Verdict::NotExplained && moved >= SHOWS {
            return Ok(None);
        }
    }
    Ok(Some(explained))
}
