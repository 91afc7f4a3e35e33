//! `compare grade --plan`: which frames to capture so that together they show every mistake the
//! catalogue can show in these scenes. Each candidate frame — the lighting scene in its 18
//! modes, the stencil scene, and other layouts (the hard cases with halos or glass, or scene
//! files given) — is rendered by the reference under the contract and under each entry that
//! applies, at a quarter of its size (`explain::run::shown_small`); an entry *shows* in a frame
//! when it moves at least `SHOWS` of its pixels. The plan picks frames greedily, the one that
//! shows the most mistakes not shown yet first, until no candidate adds one, and says which
//! mistakes no candidate shows (and so which requirements no such frames can judge in full).

use std::path::{Path, PathBuf};

use serde::Serialize;

use scene::mutants::{Kind, Mutant};

use crate::explain::run::shown_small;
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
    /// How many of them no earlier step shows.
    pub new: Vec<&'static str>,
}

/// The plan.
#[derive(Clone, Debug, Serialize)]
pub struct Plan {
    /// The frames, best first.
    pub steps: Vec<Step>,
    /// Mistakes of the catalogue no candidate frame shows.
    pub unseen: Vec<&'static str>,
    /// Mistakes in the catalogue.
    pub mistakes: usize,
}

/// The plan over the bundled (or given) lighting and stencil scenes and `layouts` (scene files
/// drawn in their own mode).
pub fn plan(lighting: &Path, stencil: &Path, layouts: &[PathBuf], progress: &mut dyn FnMut(usize, usize, &str)) -> Result<Plan, ExplainError> {
    let load = |p: &Path, mode: Option<Mode>| -> Option<scene::Scene> {
        let mut s = scene::load(p).ok()?;
        if let Some(m) = mode {
            m.overrides().apply(&mut s).ok()?;
        }
        Some(s)
    };
    let mut candidates: Vec<(String, PathBuf, scene::Scene)> = vec![];
    for m in Mode::all() {
        let path = if m == Mode::Stencil { stencil } else { lighting };
        if let Some(s) = load(path, Some(m)) {
            candidates.push((format!("{}.png", m.stem()), path.to_path_buf(), s));
        }
    }
    for p in layouts {
        if let Some(s) = load(p, None) {
            candidates.push((format!("{} (its own mode)", p.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned())), p.clone(), s));
        }
    }
    let mut shown: Vec<Vec<Mutant>> = vec![];
    for (k, (name, _, s)) in candidates.iter().enumerate() {
        progress(k, candidates.len(), name);
        let sh = shown_small(s, &[])?;
        shown.push(sh.iter().filter(|x| x.changed >= SHOWS).filter_map(|x| Mutant::by_name(x.entry)).filter(|m| m.kind() == Kind::Mistake).collect());
    }
    let mut covered: Vec<Mutant> = vec![];
    let mut steps = vec![];
    let mut used = vec![false; candidates.len()];
    loop {
        let best = (0..candidates.len()).filter(|&i| !used[i]).map(|i| (i, shown[i].iter().filter(|m| !covered.contains(m)).count())).max_by_key(|&(i, n)| (n, std::cmp::Reverse(i)));
        let Some((i, n)) = best else { break };
        if n == 0 {
            break;
        }
        used[i] = true;
        let new: Vec<&'static str> = shown[i].iter().filter(|m| !covered.contains(m)).map(|m| m.name()).collect();
        covered.extend(shown[i].iter().copied().filter(|m| !covered.contains(m)).collect::<Vec<_>>());
        steps.push(Step { frame: candidates[i].0.clone(), scene: candidates[i].1.clone(), shows: shown[i].len(), new });
    }
    let mistakes: Vec<Mutant> = Mutant::ALL.iter().copied().filter(|m| m.kind() == Kind::Mistake).collect();
    let unseen = mistakes.iter().filter(|m| !covered.contains(m)).map(|m| m.name()).collect();
    Ok(Plan { steps, unseen, mistakes: mistakes.len() })
}

impl Plan {
    /// The plan as lines.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let mut total = 0;
        for (k, s) in self.steps.iter().enumerate() {
            total += s.new.len();
            t += &format!("{:>2}. {:<44} shows {:>3}, {:>3} new ({total} of {} mistakes)  [{}]\n", k + 1, s.frame, s.shows, s.new.len(), self.mistakes, s.scene.display());
        }
        if !self.unseen.is_empty() {
            t += &format!("no candidate frame shows {} mistakes: {}\n", self.unseen.len(), self.unseen.join(", "));
        }
        t
    }
}
