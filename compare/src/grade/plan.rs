//! `compare grade --plan`: which frames to capture so that together they show every mistake the
//! catalogue can show in these scenes, and tell each apart from every other entry. Each
//! candidate frame — each lighting scene given (by default the bundled one and its copies with
//! the cube and the monkey as the model, `assets/scenes/capture/`) in its 18 modes, the stencil
//! scene, and other layouts (the hard cases with halos or glass, or scene files given) — is
//! rendered by the reference under the contract and under each entry that applies, at a quarter
//! of its size (`explain::screen::frames_small`). An entry *shows* in a frame when it moves at
//! least `SHOWS` of its pixels; a frame *tells two entries apart* when their frames differ there
//! by as much; a mistake is *separated* once the frames chosen tell it apart from the contract
//! and from every other entry of the catalogue (mistakes and variants). Some real mistakes hide
//! in the default view: an observer taken in object space is −N on a sphere at the origin, so
//! that build draws what a build without highlights draws; the cube or the monkey tells them
//! apart.
//!
//! The plan picks frames greedily: the one that newly separates the most mistakes first (then
//! the one that newly shows the most), until no candidate adds either; it says which mistakes no
//! candidate shows and which no set of candidates separates (with an entry each is drawn alike
//! with).

use std::path::{Path, PathBuf};

use serde::Serialize;

use scene::mutants::{Kind, Mutant};

use crate::explain::screen::frames_small;
use crate::explain::{ExplainError, SHOWS};
use crate::grade::build::Mode;

/// One frame of the plan.
#[derive(Clone, Debug, Serialize)]
pub struct Step {
    /// The file to capture (`phong-blinn-direct3d.png`), or the layout's scene file and mode.
    pub frame: String,
    /// The scene file it shows.
    pub scene: PathBuf,
    /// How many mistakes it shows.
    pub shows: usize,
    /// The mistakes it shows that no earlier step shows.
    pub new: Vec<&'static str>,
    /// The mistakes it separates that no earlier steps separate.
    pub separates: Vec<&'static str>,
}

/// A mistake no candidate tells from another entry.
#[derive(Clone, Debug, Serialize)]
pub struct Unseparated {
    /// The mistake.
    pub mistake: &'static str,
    /// An entry every candidate draws alike with it (`contract`: it never shows).
    pub alike: &'static str,
}

/// The plan.
#[derive(Clone, Debug, Serialize)]
pub struct Plan {
    /// The frames, best first.
    pub steps: Vec<Step>,
    /// Mistakes of the catalogue no candidate frame shows.
    pub unseen: Vec<&'static str>,
    /// Mistakes shown but never told apart from some other entry.
    pub unseparated: Vec<Unseparated>,
    /// Mistakes in the catalogue.
    pub mistakes: usize,
}

/// What one candidate frame tells: per entry of the catalogue (`Mutant::ALL`'s order), the set
/// of entries (bit `x`) and the contract (bit `ALL.len()`) it draws differently from.
struct Tells {
    differs: Vec<u128>,
}

impl Tells {
    /// Renders candidate `scene` at a quarter of its size and compares every pair of entries.
    fn of(scene: &scene::Scene) -> Result<Tells, ExplainError> {
        use rayon::prelude::*;
        let all = Mutant::ALL;
        assert!(all.len() < 128, "a candidate's pairs are bits of a u128");
        let (contract, singles) = frames_small(scene)?;
        let n = contract.len() / 4;
        let least = ((SHOWS * n as f64).ceil() as usize).max(1);
        let apart = crate::measure::metrics::moves;
        // Each entry's frame (the contract's where it does not apply) and the pixels it moves.
        let frames: Vec<&[u8]> = all.iter().map(|m| singles.iter().find(|(s, _)| s == m).map_or(&contract[..], |(_, rgba)| &rgba[..])).collect();
        let moved: Vec<Vec<usize>> = frames.par_iter().map(|f| (0..n).filter(|&i| apart(f, &contract, i)).collect()).collect();
        let differs = (0..all.len())
            .into_par_iter()
            .map(|a| {
                let mut bits = 0u128;
                if moved[a].len() >= least {
                    bits |= 1u128 << all.len();
                }
                for b in 0..all.len() {
                    if b == a || (moved[a].len() < least && moved[b].len() < least) {
                        continue;
                    }
                    // Outside both entries' moved pixels each is within a step of the contract.
                    let mut count = 0;
                    let (ma, mb) = (&moved[a], &moved[b]);
                    let (mut i, mut j) = (0, 0);
                    while (i < ma.len() || j < mb.len()) && count < least {
                        let p = match (ma.get(i), mb.get(j)) {
                            (Some(&x), Some(&y)) if x == y => {
                                i += 1;
                                j += 1;
                                x
                            }
                            (Some(&x), Some(&y)) if x < y => {
                                i += 1;
                                x
                            }
                            (Some(&x), None) => {
                                i += 1;
                                x
                            }
                            (_, Some(&y)) => {
                                j += 1;
                                y
                            }
                            (None, None) => unreachable!(),
                        };
                        count += apart(frames[a], frames[b], p) as usize;
                    }
                    if count >= least {
                        bits |= 1u128 << b;
                    }
                }
                bits
            })
            .collect();
        Ok(Tells { differs })
    }

    fn shows(&self, a: usize) -> bool {
        self.differs[a] >> Mutant::ALL.len() & 1 == 1
    }
}

/// The lighting scene's copies with other models that the plan considers by default: the cube
/// and the monkey (the original's panel offers its other models).
pub fn model_layouts() -> Vec<PathBuf> {
    let dir = scene::assets_dir().join("scenes/capture");
    ["lighting-cube.toml", "lighting-monkey.toml"].iter().map(|n| dir.join(n)).collect()
}

/// The stencil scene's capture layouts the plan considers by default: its monkeys placed so
/// that the stencil mistakes show (a silhouette across another's halo, a pane with only the sky
/// behind it), seen from the camera's side of the glass and from behind it.
pub fn stencil_layouts() -> Vec<PathBuf> {
    let dir = scene::assets_dir().join("scenes/capture");
    ["stencil-capture.toml", "stencil-capture-behind.toml"].iter().map(|n| dir.join(n)).collect()
}

/// The plan over the lighting scenes `lightings` (each in its 18 modes), the stencil scene
/// and `layouts` (scene files drawn in their own mode). `progress(done, total, what)`.
pub fn plan(lightings: &[PathBuf], stencil: &Path, layouts: &[PathBuf], progress: &mut dyn FnMut(usize, usize, &str)) -> Result<Plan, ExplainError> {
    let load = |p: &Path, mode: Option<Mode>| -> Option<scene::Scene> {
        let mut s = scene::load(p).ok()?;
        if let Some(m) = mode {
            m.overrides().apply(&mut s).ok()?;
        }
        Some(s)
    };
    let mut candidates: Vec<(String, PathBuf, scene::Scene)> = vec![];
    for (k, lighting) in lightings.iter().enumerate() {
        let tag = if k == 0 { String::new() } else { format!(" with {}", lighting.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned())) };
        for m in Mode::all().into_iter().filter(|&m| m != Mode::Stencil) {
            if let Some(s) = load(lighting, Some(m)) {
                candidates.push((format!("{}.png{tag}", m.stem()), lighting.clone(), s));
            }
        }
    }
    if let Some(s) = load(stencil, Some(Mode::Stencil)) {
        candidates.push((format!("{}.png", Mode::Stencil.stem()), stencil.to_path_buf(), s));
    }
    for p in layouts {
        if let Some(s) = load(p, None) {
            candidates.push((format!("{} (its own mode)", p.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned())), p.clone(), s));
        }
    }
    let mut tells = vec![];
    for (k, (name, _, s)) in candidates.iter().enumerate() {
        progress(k, candidates.len(), name);
        tells.push(Tells::of(s)?);
    }
    let all = Mutant::ALL;
    let mistakes: Vec<usize> = (0..all.len()).filter(|&a| all[a].kind() == Kind::Mistake).collect();
    // Separated: told from the contract and from every other entry.
    let full = |a: usize| ((1u128 << (all.len() + 1)) - 1) & !(1u128 << a);
    let mut told = vec![0u128; all.len()];
    let mut shown = vec![false; all.len()];
    let (mut steps, mut used) = (vec![], vec![false; candidates.len()]);
    loop {
        let gain = |i: usize| {
            let sep = mistakes.iter().filter(|&&a| told[a] != full(a) && (told[a] | tells[i].differs[a]) == full(a)).count();
            let new = mistakes.iter().filter(|&&a| !shown[a] && tells[i].shows(a)).count();
            (sep, new)
        };
        let best = (0..candidates.len()).filter(|&i| !used[i]).map(|i| (i, gain(i))).max_by_key(|&(i, g)| (g, std::cmp::Reverse(i)));
        let Some((i, (sep, new))) = best else { break };
        if sep == 0 && new == 0 {
            break;
        }
        used[i] = true;
        let t = &tells[i];
        let separates = mistakes.iter().filter(|&&a| told[a] != full(a) && (told[a] | t.differs[a]) == full(a)).map(|&a| all[a].name()).collect();
        let newly = mistakes.iter().filter(|&&a| !shown[a] && t.shows(a)).map(|&a| all[a].name()).collect();
        for &a in &mistakes {
            told[a] |= t.differs[a];
            shown[a] |= t.shows(a);
        }
        steps.push(Step { frame: candidates[i].0.clone(), scene: candidates[i].1.clone(), shows: mistakes.iter().filter(|&&a| t.shows(a)).count(), new: newly, separates });
    }
    let unseen = mistakes.iter().filter(|&&a| !shown[a]).map(|&a| all[a].name()).collect();
    let unseparated = mistakes
        .iter()
        .filter(|&&a| shown[a] && told[a] != full(a))
        .map(|&a| {
            let missing = full(a) & !told[a];
            let b = missing.trailing_zeros() as usize;
            Unseparated { mistake: all[a].name(), alike: if b == all.len() { "contract" } else { all[b].name() } }
        })
        .collect();
    Ok(Plan { steps, unseen, unseparated, mistakes: mistakes.len() })
}

impl Plan {
    /// The plan as lines.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let (mut shown, mut separated) = (0, 0);
        for (k, s) in self.steps.iter().enumerate() {
            shown += s.new.len();
            separated += s.separates.len();
            t += &format!(
                "{:>2}. {:<48} shows {:>3}: {:>3} new ({shown} of {}), separates {:>3} new ({separated})  [{}]\n",
                k + 1,
                s.frame,
                s.shows,
                s.new.len(),
                self.mistakes,
                s.separates.len(),
                s.scene.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned())
            );
        }
        if !self.unseen.is_empty() {
            t += &format!("no candidate frame shows {} mistakes: {}\n", self.unseen.len(), self.unseen.join(", "));
        }
        if !self.unseparated.is_empty() {
            let pairs: Vec<String> = self.unseparated.iter().map(|u| format!("{} (as {})", u.mistake, u.alike)).collect();
            t += &format!("no candidate frames tell {} mistakes from another entry: {}\n", self.unseparated.len(), pairs.join(", "));
        }
        t
    }
}
