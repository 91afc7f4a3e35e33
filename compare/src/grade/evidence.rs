//! The evidence of a build's frames added up, requirement by requirement.
//!
//! Per entry of the catalogue (a mistake), across the frames:
//! - *named* in a frame: the frame's explanation holds it;
//! - *shown* by a frame: the entry alone moves at least [`SHOWS`] of its pixels (the frame could
//!   show it);
//! - *contradicted* by a frame: the frame shows it, does not name it, and is explained without it
//!   (it conforms, or other mistakes pass it).
//!
//! An entry named and never contradicted is the build's. One named in some frames and
//! contradicted by others is the build's **confined** to the shading models that name it where
//! it lives in the lighting equation (`scene::mutants::Stage::Equation`: each model's shader has
//! its own copy of it) and no frame of those models contradicts it; otherwise it is
//! **rejected** — no one choice of the build explains both — and the frames that named it are
//! left unexplained.
//!
//! A requirement is then, in this order:
//! - *not checkable from frames*: E1 (matrices computed once) and the code's quality;
//! - *not met — named*: a mistake of the build breaks it (the mistakes, each with its frames);
//! - *not met — not named*: a frame that could show a mistake of it is not explained, and fails
//!   in a region where such a mistake would show, or named an entry of it the other frames
//!   reject (which frames, which regions);
//! - *met*: some frame could show a mistake of it, and every such frame is explained without one;
//! - *not shown by these frames*: no frame given could show any mistake of it (which mode would).
//!
//! E13, E14 and E15 (each shader's illumination model) are judged on the frames of their own
//! shading model alone: a mistake of the shared equation held in Gouraud frames breaks E14, and
//! a Phong frame vouches for E13 only (`Mutant::requirements_in`).

use std::path::PathBuf;

use serde::Serialize;

use scene::mutants::{Kind, Mutant, Stage, REQUIREMENTS};
use scene::Shading;

use crate::explain::{Explanation, Verdict, SHOWS};

/// What one frame of the build says, as the grade reads it.
#[derive(Clone, Debug)]
pub struct FrameEvidence {
    /// The frame's mode (its file stem).
    pub name: String,
    /// Its shading model (none: the stencil scene).
    pub shading: Option<Shading>,
    /// Its verdict.
    pub verdict: Verdict,
    /// The mistakes its explanation holds (none unless explained): the first of `alternatives`
    /// that no other frame rules out, once [`grade`] has weighed them.
    pub named: Vec<Mutant>,
    /// Every set of mistakes that explains it as well (its explanation's, then those it cannot
    /// tell from it, best first).
    pub alternatives: Vec<Vec<Mutant>>,
    /// Each entry it could show: the share of its pixels that entry moves.
    pub shows: Vec<(Mutant, f64)>,
    /// The regions where the contract fails it (`lit`, `halos`, `glass`, `sky`, …).
    pub failing: Vec<String>,
    /// Where nothing explains it: the requirement each located part of its difference governs,
    /// with its words (empty: explained, or not located).
    pub located: Vec<(&'static str, String)>,
}

impl FrameEvidence {
    /// The evidence of frame `name` (of shading model `shading`) in explanation `e`.
    pub fn of(name: &str, shading: Option<Shading>, e: &Explanation) -> Self {
        let named: Vec<Mutant> = if e.verdict == Verdict::NotExplained { vec![] } else { e.entries.iter().filter(|x| x.kind == Kind::Mistake).filter_map(|x| Mutant::by_name(x.name)).collect() };
        let mut alternatives = vec![named.clone()];
        if e.verdict != Verdict::NotExplained {
            // The tied hypotheses made of catalogue entries alone (a fitted number is no entry).
            for t in &e.tied {
                let parts: Option<Vec<Mutant>> = t.split('+').map(Mutant::by_name).collect();
                if let Some(set) = parts {
                    let set: Vec<Mutant> = set.into_iter().filter(|m| m.kind() == Kind::Mistake).collect();
                    if !alternatives.contains(&set) {
                        alternatives.push(set);
                    }
                }
            }
        }
        let shows = e.shows.iter().filter_map(|s| Mutant::by_name(s.entry).map(|m| (m, s.changed))).collect();
        let failing = e.contract().failures.iter().filter_map(|f| f.rsplit_once('(').map(|(_, r)| r.trim_end_matches(')').to_owned())).collect();
        let located = e.located.iter().map(|l| (l.requirement, format!("{} ({:.0} %)", l.words, 100.0 * l.share))).collect();
        FrameEvidence { name: name.to_owned(), shading, verdict: e.verdict, named, alternatives, shows, failing, located }
    }

    /// Whether some set that explains it holds `m`.
    fn may_hold(&self, m: Mutant) -> bool {
        self.alternatives.iter().any(|a| a.contains(&m))
    }

    fn could_show(&self, m: Mutant) -> bool {
        self.shows.iter().any(|&(x, c)| x == m && c >= SHOWS)
    }

    fn names(&self, m: Mutant) -> bool {
        self.named.contains(&m)
    }
}

/// A requirement's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every frame that could show a mistake of it is explained without one.
    Met,
    /// A mistake of the build breaks it.
    NotMetNamed,
    /// Frames that could show it fail where it governs, and nothing of the catalogue passes them.
    NotMetUnnamed,
    /// No frame given could show a mistake of it.
    NotShown,
    /// A matter of code, not of pixels.
    NotCheckable,
}

impl Status {
    /// In words, for the table and the page.
    pub fn words(self) -> &'static str {
        match self {
            Status::Met => "met",
            Status::NotMetNamed => "not met — named",
            Status::NotMetUnnamed => "not met — not named",
            Status::NotShown => "not shown by these frames",
            Status::NotCheckable => "not checkable from frames",
        }
    }
}

/// A mistake of the build, with the frames behind it.
#[derive(Clone, Debug, Serialize)]
pub struct Held {
    /// Its name.
    pub mistake: &'static str,
    /// What it is.
    pub what: &'static str,
    /// Where it lives in a build.
    pub stage: Stage,
    /// The frames that name it.
    pub frames: Vec<String>,
    /// The shading models it is confined to, where frames of other models show it and are
    /// explained without it (empty: every frame that shows it names it).
    pub confined_to: Vec<Shading>,
    /// Other answers that these frames draw alike: of the same choice of a build (each frame
    /// that names this one explains as well with them, or cannot show them), or of another
    /// choice that replaces it in a set each of its frames ties with and no frame rules out —
    /// "or any mistake that draws these frames". A requirement any of them breaks is not met.
    pub alike: Vec<&'static str>,
}

/// A number the build draws off, fitted once for all of its frames.
#[derive(Clone, Debug, Serialize)]
pub struct BuildNumber {
    /// The parameter (`material.shininess`, as `--set NAME=VALUE` names it).
    pub parameter: String,
    /// What it is.
    pub what: &'static str,
    /// Its unit (`°`, or empty).
    pub unit: &'static str,
    /// The scene's value.
    pub scene_value: f64,
    /// The build's value.
    pub value: f64,
    /// The values within the fit's noise floor: `[low, high]`.
    pub interval: [f64; 2],
    /// The decimals its interval allows.
    pub digits: usize,
    /// The frame it was fitted on.
    pub fitted_on: String,
    /// The frames it explains (alone, or with their own entries).
    pub frames: Vec<String>,
    /// The requirements it breaks (empty: a number of the scene or the capture, not of the grid).
    pub requirements: Vec<&'static str>,
}

impl BuildNumber {
    /// `material.shininess = 80 (79.6–80.3; the scene says 100)`.
    pub fn sentence(&self) -> String {
        let d = self.digits;
        format!("{} = {:.d$}{u} ({:.d$}–{:.d$}; the scene says {}{u})", self.parameter, self.value, self.interval[0], self.interval[1], self.scene_value, u = self.unit)
    }
}

/// An entry some frames named and the others rule out.
#[derive(Clone, Debug, Serialize)]
pub struct Rejected {
    /// Its name.
    pub mistake: &'static str,
    /// The frames that named it.
    pub named_by: Vec<String>,
    /// The frames that show it and are explained without it.
    pub contradicted_by: Vec<String>,
}

/// One requirement's grade.
#[derive(Clone, Debug, Serialize)]
pub struct RequirementGrade {
    /// `E17`, `B.2`, `code`.
    pub requirement: &'static str,
    /// Its points in the statement's grid (none: annex B's formulas, graded by E16 and E17).
    pub points: Option<u32>,
    /// The verdict.
    pub verdict: Status,
    /// The build's mistakes that break it.
    pub mistakes: Vec<Held>,
    /// The build's numbers off that break it (fitted once for the build).
    pub numbers: Vec<BuildNumber>,
    /// The frames behind the verdict: those that name its mistakes, those that fail unexplained
    /// where it governs, or those that show it explained.
    pub frames: Vec<String>,
    /// Where frames fail unexplained (for `not_met_unnamed`).
    pub regions: Vec<String>,
    /// The verdict in a sentence.
    pub why: String,
}

/// The grade of one build.
#[derive(Clone, Debug, Serialize)]
pub struct Grade {
    /// Every requirement of the grid, then annex B, then the code's quality.
    pub requirements: Vec<RequirementGrade>,
    /// The mistakes the build holds.
    pub held: Vec<Held>,
    /// Entries some frames named and others rule out.
    pub rejected: Vec<Rejected>,
    /// The numbers the build draws off (fitted by `grade::numbers`), those of no requirement
    /// (a light's place, the camera) too.
    pub numbers: Vec<BuildNumber>,
}

impl Grade {
    /// Whether no requirement is found not met.
    pub fn passes(&self) -> bool {
        !self.requirements.iter().any(|r| matches!(r.verdict, Status::NotMetNamed | Status::NotMetUnnamed))
    }
}

fn shading_name(s: Shading) -> &'static str {
    match s {
        Shading::Phong => "Phong",
        Shading::Gouraud => "Gouraud",
        Shading::Flat => "Flat",
    }
}

/// Each frame's `named` chosen among its alternatives: the first whose every entry no frame rules
/// out — a frame that shows the entry, is explained, and holds it in none of its alternatives —
/// else the first whose entries no frame of its own shading model rules out (an entry of the
/// equation may then be confined to the models that name it: another model's shader may be
/// right). A frame that cannot tell two sets apart thus takes the one the rest of the build
/// agrees with, and one the whole build agrees with before one that needs confining (a Flat
/// frame of `flat-normal-reversed` draws `n-negated`'s, which the Phong frames rule out).
fn choose(frames: &mut [FrameEvidence]) {
    let rules_out = |f: &FrameEvidence, m: Mutant, model: Option<Option<Shading>>| -> bool {
        f.could_show(m) && f.verdict != Verdict::NotExplained && !f.may_hold(m) && (m.stage() != Stage::Equation || model.is_none_or(|model| f.shading == model))
    };
    let chosen: Vec<Vec<Mutant>> = frames
        .iter()
        .map(|f| {
            let agreed = |model: Option<Option<Shading>>| f.alternatives.iter().find(|a| a.iter().all(|&m| !frames.iter().any(|g| rules_out(g, m, model)))).cloned();
            agreed(None).or_else(|| agreed(Some(f.shading))).unwrap_or_else(|| f.named.clone())
        })
        .collect();
    for (f, c) in frames.iter_mut().zip(chosen) {
        f.named = c;
    }
}

/// What every entry named by some frame comes to across the build: held (perhaps confined), or
/// rejected.
fn weigh(frames: &[FrameEvidence]) -> (Vec<Held>, Vec<Rejected>) {
    let (mut held, mut rejected) = (vec![], vec![]);
    for &m in Mutant::ALL.iter().filter(|m| m.kind() == Kind::Mistake) {
        let named: Vec<&FrameEvidence> = frames.iter().filter(|f| f.names(m)).collect();
        if named.is_empty() {
            continue;
        }
        let contra: Vec<&FrameEvidence> = frames.iter().filter(|f| !f.may_hold(m) && f.could_show(m) && f.verdict != Verdict::NotExplained).collect();
        let names = |v: &[&FrameEvidence]| v.iter().map(|f| f.name.clone()).collect::<Vec<_>>();
        if contra.is_empty() {
            held.push(Held { mistake: m.name(), what: m.models(), stage: m.stage(), frames: names(&named), confined_to: vec![], alike: vec![] });
            continue;
        }
        let mut models: Vec<Shading> = named.iter().filter_map(|f| f.shading).collect();
        models.dedup();
        let confinable = m.stage() == Stage::Equation && named.iter().all(|f| f.shading.is_some()) && contra.iter().all(|f| f.shading.is_some_and(|s| !models.contains(&s)));
        if confinable {
            models.sort_by_key(|s| shading_name(*s));
            models.dedup();
            held.push(Held { mistake: m.name(), what: m.models(), stage: m.stage(), frames: names(&named), confined_to: models, alike: vec![] });
        } else {
            rejected.push(Rejected { mistake: m.name(), named_by: names(&named), contradicted_by: names(&contra) });
        }
    }
    (alike_across_choices(fold_alike(held, frames), frames), rejected)
}

/// Each held entry with the entries of other choices its frames cannot tell it from: an entry
/// `x` that in every frame naming it either replaces it in a set that explains that frame as
/// well (its row of ties) or does not show, and that no frame rules out (shows it, is
/// explained, and holds it in none of its sets). The frames then say "this or that", and a
/// requirement either breaks is not met ([`judge`]): the stencil view's glass drawn before the
/// opaque objects draws what the wall culled from the front draws.
fn alike_across_choices(mut held: Vec<Held>, frames: &[FrameEvidence]) -> Vec<Held> {
    let names: Vec<&'static str> = held.iter().map(|h| h.mistake).collect();
    for h in held.iter_mut() {
        let m = Mutant::by_name(h.mistake).expect("a catalogue name");
        let naming: Vec<&FrameEvidence> = frames.iter().filter(|f| h.frames.contains(&f.name)).collect();
        let Some(first) = naming.first() else { continue };
        // The entries that replace `m` alone in a set of the first frame's.
        let swaps: Vec<Mutant> = first
            .alternatives
            .iter()
            .filter(|a| !a.contains(&m))
            .filter_map(|a| {
                let gone: Vec<Mutant> = first.named.iter().copied().filter(|x| !a.contains(x)).collect();
                let extra: Vec<Mutant> = a.iter().copied().filter(|x| !first.named.contains(x)).collect();
                (gone == [m] && extra.len() == 1).then(|| extra[0])
            })
            .collect();
        for x in swaps {
            let told = naming.iter().any(|f| !f.may_hold(x) && f.could_show(x));
            let ruled_out = frames.iter().any(|g| g.could_show(x) && g.verdict != Verdict::NotExplained && !g.may_hold(x));
            if !told && !ruled_out && !names.contains(&x.name()) && !h.alike.contains(&x.name()) {
                h.alike.push(x.name());
            }
        }
    }
    held
}

/// Held entries that answer one choice of a build (`Mutant::choice`) and that every frame
/// naming the later one explains as well with the earlier (or cannot show it) are one answer:
/// the later is folded into the earlier's `alike`.
fn fold_alike(held: Vec<Held>, frames: &[FrameEvidence]) -> Vec<Held> {
    let mut out: Vec<Held> = vec![];
    for h in held {
        let m = Mutant::by_name(h.mistake).expect("a catalogue name");
        let same = out.iter_mut().find(|o| {
            let a = Mutant::by_name(o.mistake).expect("a catalogue name");
            a.choice().is_some() && a.choice() == m.choice() && frames.iter().filter(|f| h.frames.contains(&f.name)).all(|f| f.may_hold(a) || !f.could_show(a))
        });
        match same {
            Some(o) => {
                o.alike.push(h.mistake);
                for f in h.frames {
                    if !o.frames.contains(&f) {
                        o.frames.push(f);
                    }
                }
            }
            None => out.push(h),
        }
    }
    out
}

/// The grade of a build from its frames' evidence. `would_show(mistake)`: the frames (file
/// names) not given in which that mistake applies, to say which frame would show what these do
/// not.
pub fn grade(frames: &[FrameEvidence], numbers: &[BuildNumber], would_show: &dyn Fn(Mutant) -> Vec<String>) -> Grade {
    let mut frames = frames.to_vec();
    choose(&mut frames);
    let frames = &frames[..];
    let (held, rejected) = weigh(frames);
    let mut requirements = vec![];
    for &(req, points) in REQUIREMENTS.iter() {
        requirements.push(judge(req, points, frames, &held, numbers, &rejected, would_show));
    }
    requirements.push(RequirementGrade {
        requirement: "code",
        points: Some(5),
        verdict: Status::NotCheckable,
        mistakes: vec![],
        numbers: vec![],
        frames: vec![],
        regions: vec![],
        why: "the code's quality (section 3.2) is read in the code, not in frames".into(),
    });
    Grade { requirements, held, rejected, numbers: numbers.to_vec() }
}

/// The frames (at most three) in which some of `mistakes` apply, from `would_show`, of shading
/// model `model` where one is given (an illumination model's requirement shows in its own
/// model's frames alone).
fn frames_for(mistakes: &[Mutant], model: Option<Shading>, would_show: &dyn Fn(Mutant) -> Vec<String>) -> Vec<String> {
    let mut out: Vec<String> = vec![];
    let of_model = |f: &str| model.is_none() || crate::grade::build::Mode::of_stem(f.trim_end_matches(".png")).and_then(|m| m.shading()) == model;
    for &m in mistakes {
        for f in would_show(m).into_iter().filter(|f| of_model(f)) {
            if !out.contains(&f) && out.len() < 3 {
                out.push(f);
            }
        }
    }
    out
}

fn judge(req: &'static str, points: Option<u32>, frames: &[FrameEvidence], held: &[Held], numbers: &[BuildNumber], rejected: &[Rejected], would_show: &dyn Fn(Mutant) -> Vec<String>) -> RequirementGrade {
    let mut g = RequirementGrade { requirement: req, points, verdict: Status::NotShown, mistakes: vec![], numbers: vec![], frames: vec![], regions: vec![], why: String::new() };
    if req == "E1" {
        g.verdict = Status::NotCheckable;
        g.why = "the mvp matrices computed once per monkey: the same pixels either way".into();
        return g;
    }
    let of_it: Vec<Mutant> = Mutant::ALL.iter().copied().filter(|m| m.requirements().contains(&req)).collect();
    if of_it.is_empty() {
        g.why = "the catalogue holds no mistake of it yet, so no frame can be said to show one".into();
        return g;
    }
    // An illumination model's requirement (E13 Phong, E14 Gouraud, E15 Flat) is judged on the
    // frames of its model alone: a mistake of the shared equation held in Gouraud frames breaks
    // E14, and a Phong frame vouches for E13 only.
    let model = scene::mutants::model_of_requirement(req);
    let frames: Vec<FrameEvidence> = frames.iter().filter(|f| model.is_none() || f.shading == model).cloned().collect();
    let frames = &frames[..];
    let in_model = |h: &Held| model.is_none() || h.frames.iter().any(|n| frames.iter().any(|f| &f.name == n));
    // A held entry, or one its frames cannot tell it from (`Held::alike`), breaks it.
    let breaks_it = |name: &str| Mutant::by_name(name).is_some_and(|m| of_it.contains(&m));
    let mine: Vec<Held> = held.iter().filter(|h| in_model(h) && (breaks_it(h.mistake) || h.alike.iter().any(|a| breaks_it(a)))).cloned().collect();
    let off: Vec<BuildNumber> = numbers.iter().filter(|n| n.requirements.contains(&req)).cloned().collect();
    if !mine.is_empty() || !off.is_empty() {
        g.verdict = Status::NotMetNamed;
        // The frames of the requirement's model alone (every frame, for another requirement).
        let here = |n: &&String| frames.iter().any(|f| &f.name == *n);
        g.frames = mine.iter().flat_map(|h| h.frames.iter().filter(here).cloned()).chain(off.iter().flat_map(|n| n.frames.clone())).collect();
        let mut seen = vec![];
        g.frames.retain(|f| if seen.contains(f) { false } else { seen.push(f.clone()); true });
        g.why = off
            .iter()
            .map(|n| format!("{}: {}, one value for the build, in {}", n.sentence(), n.what, n.frames.join(", ")))
            .chain(mine
            .iter()
            .map(|h| {
                let confined = if h.confined_to.is_empty() { String::new() } else { format!(" (in {} only)", h.confined_to.iter().map(|s| shading_name(*s)).collect::<Vec<_>>().join(" and ")) };
                let alike = if h.alike.is_empty() { String::new() } else { format!(" (or {}, which these frames draw alike)", h.alike.join(", ")) };
                format!("{}{confined}{alike}: {}, in {}", h.mistake, h.what, h.frames.iter().filter(here).cloned().collect::<Vec<_>>().join(", "))
            }))
            .collect::<Vec<_>>()
            .join("; ");
        g.mistakes = mine;
        g.numbers = off;
        return g;
    }
    let regions_of_it: Vec<&str> = of_it.iter().map(|m| m.effect().region()).collect();
    let could: Vec<&FrameEvidence> = frames.iter().filter(|f| of_it.iter().any(|&m| f.could_show(m))).collect();
    let doubtful: Vec<String> = rejected
        .iter()
        .filter(|r| Mutant::by_name(r.mistake).is_some_and(|m| of_it.contains(&m)))
        .flat_map(|r| r.named_by.iter().filter(|n| frames.iter().any(|f| &f.name == *n)).cloned())
        .collect();
    // A frame nothing explains counts against the requirement its located difference governs,
    // or, where it is not located, against each requirement whose region it fails in.
    let against = |f: &FrameEvidence| {
        if f.located.is_empty() {
            f.failing.iter().any(|r| regions_of_it.contains(&r.as_str()))
        } else {
            f.located.iter().any(|(r, _)| *r == req)
        }
    };
    let unexplained: Vec<&&FrameEvidence> = could.iter().filter(|f| f.verdict == Verdict::NotExplained && against(f)).collect();
    if !unexplained.is_empty() || !doubtful.is_empty() {
        g.verdict = Status::NotMetUnnamed;
        g.frames = unexplained.iter().map(|f| f.name.clone()).chain(doubtful.iter().cloned()).collect();
        g.frames.dedup();
        let mut regions: Vec<String> = unexplained.iter().flat_map(|f| f.failing.iter().filter(|r| regions_of_it.contains(&r.as_str())).cloned()).collect();
        regions.sort();
        regions.dedup();
        g.regions = regions;
        let located: Vec<String> = unexplained.iter().flat_map(|f| f.located.iter().filter(|(r, _)| *r == req).map(|(_, w)| format!("{}: {w}", f.name))).collect();
        g.why = if unexplained.is_empty() {
            format!("{} named a mistake of it that other frames rule out", doubtful.join(", "))
        } else if !located.is_empty() {
            format!("not named — located: {}; no set of the catalogue passes {}", located.join("; "), if unexplained.len() == 1 { "it" } else { "them" })
        } else {
            format!("{} fail{} in {} and no set of the catalogue passes {}", g.frames.join(", "), if g.frames.len() == 1 { "s" } else { "" }, g.regions.join(", "), if g.frames.len() == 1 { "it" } else { "them" })
        };
        return g;
    }
    // A frame whose unexplained difference is located in another requirement's part of the
    // equation vouches for this one as an explained frame does.
    let explained: Vec<String> = could.iter().filter(|f| f.verdict != Verdict::NotExplained || (!f.located.is_empty() && !against(f))).map(|f| f.name.clone()).collect();
    let unshown: Vec<Mutant> = of_it.iter().copied().filter(|&m| !frames.iter().any(|f| f.could_show(m))).collect();
    if !explained.is_empty() {
        g.verdict = Status::Met;
        let shown = of_it.len() - unshown.len();
        let these = if explained.len() == 1 { format!("{} could show", explained[0]) } else { format!("{} frames could show", explained.len()) };
        g.why = format!("{these} {shown} of its {} mistakes in the catalogue, and each is explained without one", of_it.len());
        if !unshown.is_empty() {
            let more = frames_for(&unshown, model, would_show);
            if more.is_empty() {
                g.why += &format!("; the other {} show in no frame of these scenes (another camera or layout would show them)", unshown.len());
            } else {
                g.why += &format!("; the other {} would need {}", unshown.len(), more.join(", "));
            }
        }
        g.frames = explained;
        return g;
    }
    let modes = frames_for(&of_it, model, would_show);
    g.why = if modes.is_empty() { "no frame given could show a mistake of it".into() } else { format!("no frame given could show a mistake of it; a frame that would: {}", modes.join(", ")) };
    g
}

/// One frame's line of the grade.
#[derive(Clone, Debug, Serialize)]
pub struct FrameGrade {
    /// The file.
    pub file: PathBuf,
    /// Its mode (the file stem: `phong-blinn-direct3d`, `stencil`).
    pub mode: String,
    /// Explain's verdict, in words.
    pub verdict: String,
    /// The mistakes it names.
    pub named: Vec<String>,
    /// The closest hypothesis.
    pub closest: String,
    /// Seconds spent explaining it.
    pub seconds: f64,
}

/// The grade of one build.
#[derive(Clone, Debug, Serialize)]
pub struct GradeReport {
    /// The build's folder.
    pub build: PathBuf,
    /// Its frames, in the grid's order.
    pub frames: Vec<FrameGrade>,
    /// Requirement by requirement.
    #[serde(flatten)]
    pub grade: Grade,
    /// Seconds, all of it.
    pub seconds: f64,
}

impl GradeReport {
    /// The grid as a table: requirement, points, verdict, why.
    pub fn table(&self) -> String {
        let mut t = format!("{:<6} {:>6}  {:<26} why\n", "req", "points", "verdict");
        for q in &self.grade.requirements {
            t += &format!("{:<6} {:>6}  {:<26} {}\n", q.requirement, q.points.map_or("—".into(), |p| p.to_string()), q.verdict.words(), q.why);
        }
        for n in self.grade.numbers.iter().filter(|n| n.requirements.is_empty()) {
            t += &format!("also: {}, one value for the build in {} — a number of the scene or of the capture, no requirement of the grid\n", n.sentence(), n.frames.join(", "));
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Mutant::*;

    fn frame(name: &str, shading: Option<Shading>, verdict: Verdict, named: &[Mutant], shows: &[Mutant], failing: &[&str]) -> FrameEvidence {
        FrameEvidence { name: name.into(), shading, verdict, named: named.to_vec(), alternatives: vec![named.to_vec()], shows: shows.iter().map(|&m| (m, 0.01)).collect(), failing: failing.iter().map(|s| s.to_string()).collect(), located: vec![] }
    }

    #[test]
    fn a_frame_that_cannot_tell_two_sets_apart_takes_the_one_the_other_frames_allow() {
        // With Blinn's highlights, O negated and B = normalize(L − O) draw one frame; with Phong's,
        // O negated shows and the frames conform: the build holds the half vector's mistake.
        let mut blinn = frame("phong-blinn-off", Some(Shading::Phong), Verdict::Explained, &[ONegated], &[ONegated, BlinnHalfLMinusO], &["lit"]);
        blinn.alternatives.push(vec![BlinnHalfLMinusO]);
        let frames = [blinn, frame("phong-phong-off", Some(Shading::Phong), Verdict::Conforms, &[], &[ONegated], &[])];
        let g = grade(&frames, &[], NOWHERE);
        assert_eq!(g.held.iter().map(|h| h.mistake).collect::<Vec<_>>(), ["blinn-half-l-minus-o"]);
        assert!(g.rejected.is_empty(), "{:?}", g.rejected);
        assert_eq!(by(&g, "E16").verdict, Status::NotMetNamed);
        assert_eq!(by(&g, "B.1").verdict, Status::NotMetNamed);
        assert_eq!(by(&g, "E13").verdict, Status::Met, "{}", by(&g, "E13").why);
    }

    #[test]
    fn a_requirement_an_answer_the_frames_cannot_rule_out_breaks_is_not_met() {
        // The stencil frame ties the glass drawn before the opaque objects with the wall culled
        // from the front: E12 (which the culling breaks) is not met, said "or …".
        let mut stencil = frame("stencil", None, Verdict::Explained, &[GlassBeforeOpaque], &[GlassBeforeOpaque, GlassCullsFront], &["glass"]);
        stencil.alternatives.push(vec![GlassCullsFront]);
        let g = grade(&[stencil.clone()], &[], NOWHERE);
        assert_eq!(g.held[0].alike, ["glass-culls-front"]);
        let e12 = by(&g, "E12");
        assert_eq!(e12.verdict, Status::NotMetNamed, "{}", e12.why);
        assert!(e12.why.contains("or glass-culls-front"), "{}", e12.why);
        // A second view that shows the culling and is explained without it rules it out: E12 met.
        let behind = frame("stencil-behind", None, Verdict::Explained, &[GlassBeforeOpaque], &[GlassBeforeOpaque, GlassCullsFront], &["glass"]);
        let g = grade(&[stencil, behind], &[], NOWHERE);
        assert!(g.held[0].alike.is_empty());
        assert_eq!(by(&g, "E12").verdict, Status::Met, "{}", by(&g, "E12").why);
    }

    #[test]
    fn an_answer_the_whole_build_agrees_with_comes_before_one_that_needs_confining() {
        // A Flat frame draws flat-normal-reversed's frame, which is n-negated's too; the Phong
        // frame could show n-negated and conforms. n-negated would be held confined to Flat;
        // flat-normal-reversed, which only Flat frames show, no frame rules out: it is held,
        // whole, and Phong's model is met.
        let mut flat = frame("flat-phong-off", Some(Shading::Flat), Verdict::Explained, &[NNegated], &[NNegated, FlatNormalReversed], &["lit"]);
        flat.alternatives.push(vec![FlatNormalReversed]);
        let frames = [flat, frame("phong-phong-off", Some(Shading::Phong), Verdict::Conforms, &[], &[NNegated], &[])];
        let g = grade(&frames, &[], NOWHERE);
        assert_eq!(g.held.iter().map(|h| (h.mistake, h.confined_to.is_empty())).collect::<Vec<_>>(), [("flat-normal-reversed", true)]);
        assert_eq!(by(&g, "E15").verdict, Status::NotMetNamed);
        assert_eq!(by(&g, "E18").verdict, Status::Met, "{}", by(&g, "E18").why);
    }

    #[test]
    fn two_answers_to_one_choice_the_frames_draw_alike_are_one_mistake() {
        // With no emission, the diffuse map on every term draws what it on the specular term draws.
        let mut a = frame("phong-phong-off", Some(Shading::Phong), Verdict::Explained, &[DiffuseMapOnSpecular], &[DiffuseMapOnSpecular, DiffuseMapOnAllTerms], &["lit"]);
        a.alternatives.push(vec![DiffuseMapOnAllTerms]);
        let mut b = frame("flat-phong-off", Some(Shading::Flat), Verdict::Explained, &[DiffuseMapOnAllTerms], &[DiffuseMapOnSpecular, DiffuseMapOnAllTerms], &["lit"]);
        b.alternatives = vec![vec![DiffuseMapOnAllTerms], vec![DiffuseMapOnSpecular]];
        let g = grade(&[a, b], &[], NOWHERE);
        assert_eq!(g.held.len(), 1, "{:?}", g.held);
        assert_eq!(g.held[0].mistake, "diffuse-map-on-specular");
        assert_eq!(g.held[0].alike, ["diffuse-map-on-all-terms"]);
        assert!(by(&g, "E21").why.contains("or diffuse-map-on-all-terms, which these frames draw alike"), "{}", by(&g, "E21").why);
    }

    fn number(parameter: &str, requirements: Vec<&'static str>) -> BuildNumber {
        BuildNumber { parameter: parameter.into(), what: "", unit: "", scene_value: 100.0, value: 80.0, interval: [78.0, 82.0], digits: 0, fitted_on: "phong-phong-off".into(), frames: vec!["phong-phong-off".into()], requirements }
    }

    #[test]
    fn a_number_of_the_build_breaks_its_requirement_and_a_number_of_the_capture_none() {
        let f = frame("phong-phong-off", Some(Shading::Phong), Verdict::Explained, &[], &[Shininess90pct, SpecularTwice], &["highlights"]);
        let g = grade(&[f.clone()], &[number("material.shininess", vec!["E20"])], NOWHERE);
        let e20 = by(&g, "E20");
        assert_eq!(e20.verdict, Status::NotMetNamed);
        assert!(e20.why.starts_with("material.shininess = 80 (78–82; the scene says 100)"), "{}", e20.why);
        assert_eq!(e20.frames, ["phong-phong-off"]);
        assert!(e20.mistakes.is_empty() && e20.numbers.len() == 1);
        // A camera off breaks nothing: the frame, explained by it, meets what it shows.
        let g = grade(&[f], &[number("camera.yaw", vec![])], NOWHERE);
        assert_eq!(by(&g, "E20").verdict, Status::Met, "{}", by(&g, "E20").why);
        assert!(g.passes());
    }

    #[test]
    fn a_located_frame_counts_against_the_requirement_it_is_located_in_alone() {
        // Unexplained, failing in the lit region: without a location every requirement of the
        // lit region it could show is not met; located in the specular term, E20 alone.
        let mut f = frame("phong-phong-off", Some(Shading::Phong), Verdict::NotExplained, &[], &[Shininess90pct, SpecularTwice, NoGlobalAmbient, WorldSpaceLights], &["lit"]);
        let unlocated = grade(&[f.clone()], &[], NOWHERE);
        assert_eq!(by(&unlocated, "E18").verdict, Status::NotMetUnnamed);
        f.located = vec![("E20", "the specular term is 50 % of the contract's over the lit region (93 %)".into())];
        let g = grade(&[f], &[], NOWHERE);
        let e20 = by(&g, "E20");
        assert_eq!(e20.verdict, Status::NotMetUnnamed);
        assert!(e20.why.starts_with("not named — located: phong-phong-off: the specular term is 50 %"), "{}", e20.why);
        assert_eq!(by(&g, "E18").verdict, Status::Met, "{}", by(&g, "E18").why);
    }

    fn by(g: &Grade, req: &str) -> RequirementGrade {
        g.requirements.iter().find(|r| r.requirement == req).cloned().unwrap()
    }

    const NOWHERE: &dyn Fn(Mutant) -> Vec<String> = &|_| vec![];

    #[test]
    fn a_mistake_every_frame_that_shows_it_names_is_the_builds_and_breaks_its_requirements() {
        let frames = [
            frame("phong-phong-off", Some(Shading::Phong), Verdict::Explained, &[SpecularTwice], &[SpecularTwice, NoDiffuse], &["lit"]),
            frame("gouraud-phong-off", Some(Shading::Gouraud), Verdict::Explained, &[SpecularTwice], &[SpecularTwice, NoDiffuse], &["lit"]),
        ];
        let g = grade(&frames, &[], NOWHERE);
        assert_eq!(g.held.len(), 1);
        assert!(g.held[0].confined_to.is_empty());
        // A term counted twice in the equation both shaders share breaks each one's
        // illumination model, with its own model's frames: E13 Phong's, E14 Gouraud's.
        let (e13, e14) = (by(&g, "E13"), by(&g, "E14"));
        assert_eq!((e13.verdict, e14.verdict), (Status::NotMetNamed, Status::NotMetNamed));
        assert_eq!((e13.frames, e14.frames), (vec!["phong-phong-off".to_owned()], vec!["gouraud-phong-off".to_owned()]));
        // Flat's model: no Flat frame was given.
        assert_eq!(by(&g, "E15").verdict, Status::NotShown);
        assert!(!g.passes());
        // E20: no-diffuse shows in both and neither names it; no mistake of E20 is held.
        assert_eq!(by(&g, "E20").verdict, Status::Met, "{}", by(&g, "E20").why);
    }

    #[test]
    fn an_equation_mistake_contradicted_by_another_model_is_confined_and_one_of_a_shared_stage_is_rejected() {
        let frames = [
            frame("phong-phong-off", Some(Shading::Phong), Verdict::Explained, &[SpecularTwice], &[SpecularTwice], &["lit"]),
            frame("phong-blinn-off", Some(Shading::Phong), Verdict::Explained, &[SpecularTwice], &[SpecularTwice], &["lit"]),
            frame("gouraud-phong-off", Some(Shading::Gouraud), Verdict::Conforms, &[], &[SpecularTwice], &[]),
        ];
        let g = grade(&frames, &[], NOWHERE);
        assert_eq!(g.held.len(), 1);
        assert_eq!(g.held[0].confined_to, [Shading::Phong]);
        assert!(by(&g, "E13").why.contains("in Phong only"), "{}", by(&g, "E13").why);
        // Gouraud's model is met: its frame could show the mistake and conforms.
        assert_eq!(by(&g, "E14").verdict, Status::Met, "{}", by(&g, "E14").why);
        // The same, contradicted by a frame of the model that names it: no one choice explains both.
        let frames = [
            frame("phong-phong-off", Some(Shading::Phong), Verdict::Explained, &[SpecularTwice], &[SpecularTwice], &["lit"]),
            frame("phong-blinn-off", Some(Shading::Phong), Verdict::Conforms, &[], &[SpecularTwice], &[]),
        ];
        let g = grade(&frames, &[], NOWHERE);
        assert!(g.held.is_empty());
        assert_eq!(g.rejected.len(), 1);
        assert_eq!(g.rejected[0].contradicted_by, ["phong-blinn-off"]);
        let e13 = by(&g, "E13");
        assert_eq!(e13.verdict, Status::NotMetUnnamed);
        assert_eq!(e13.frames, ["phong-phong-off"]);
        // A mistake of the passes cannot be confined to a shading model.
        let frames = [
            frame("stencil", None, Verdict::Explained, &[GlassBlendAdditive], &[GlassBlendAdditive], &["glass"]),
            frame("stencil-2", None, Verdict::Conforms, &[], &[GlassBlendAdditive], &[]),
        ];
        assert_eq!(grade(&frames, &[], NOWHERE).rejected.len(), 1);
    }

    #[test]
    fn never_met_where_no_frame_could_show_it_and_unexplained_frames_are_located_by_region() {
        // One Phong frame, not explained, failing in the lit region.
        let frames = [frame("phong-phong-off", Some(Shading::Phong), Verdict::NotExplained, &[], &[NoDiffuse, NormalizeBeforeRaster], &["lit", "interior"])];
        let hint = |m: Mutant| if m.stage() == Stage::Flat { vec!["flat-phong-off.png".to_owned()] } else { vec![] };
        let g = grade(&frames, &[], &hint);
        let e13 = by(&g, "E13");
        assert_eq!(e13.verdict, Status::NotMetUnnamed);
        assert_eq!(e13.regions, ["lit"]);
        // Flat's requirement: no Phong frame could show a Flat mistake.
        let e15 = by(&g, "E15");
        assert_eq!(e15.verdict, Status::NotShown);
        assert!(e15.why.contains("flat-phong-off.png"), "{}", e15.why);
        // The stencil scene's requirements: no frame given.
        assert_eq!(by(&g, "E7").verdict, Status::NotShown);
        // E1 and the code are never judged from frames; E8 has no mistake in the catalogue.
        assert_eq!(by(&g, "E1").verdict, Status::NotCheckable);
        assert_eq!(by(&g, "code").verdict, Status::NotCheckable);
        assert_eq!(by(&g, "E8").verdict, Status::NotShown);
        assert!(!g.requirements.iter().any(|r| r.verdict == Status::Met), "nothing is met on an unexplained frame alone");
    }

    #[test]
    fn a_correct_build_meets_what_its_frames_show_and_nothing_else() {
        let frames = [
            frame("phong-phong-direct3d", Some(Shading::Phong), Verdict::Conforms, &[], &[D3dGated, NoDiffuse], &[]),
            frame("stencil", None, Verdict::Conforms, &[], &[AllyDepthLess], &[]),
        ];
        let g = grade(&frames, &[], NOWHERE);
        assert!(g.passes() && g.held.is_empty());
        for (req, want) in [("E17", Status::Met), ("B.2", Status::Met), ("E13", Status::Met), ("E7", Status::Met), ("E15", Status::NotShown), ("E12", Status::NotShown)] {
            assert_eq!(by(&g, req).verdict, want, "{req}");
        }
        // Met as far as the frames show it: the spot's other mistakes are said to need other frames.
        let hint = |m: Mutant| if m == OpenglNoExponent { vec!["phong-phong-opengl.png".to_owned()] } else { vec![] };
        let e17 = by(&grade(&frames, &[], &hint), "E17");
        assert!(e17.why.starts_with("phong-phong-direct3d could show 1 of its") && e17.why.contains("would need phong-phong-opengl.png"), "{}", e17.why);
        assert_eq!(g.requirements.len(), REQUIREMENTS.len() + 1);
    }
}
