//! What explain's benches share (`benches/explain.rs`, `benches/foreign.rs`): their cases, and
//! the confusion table of what explain said against what was drawn.

use serde::Serialize;
use std::path::PathBuf;

use scene::mutants::{Kind, Mutant, Mutants};

use crate::measure::frame::Frame;
use crate::measure::metrics::{self, DEFAULT_TOLERANCE};
use crate::explain::run::{bundled_thresholds, candidates, explain_frame, ExplainOptions};
use crate::explain::verdict::{ExplainError, Explanation, SHOWS, Verdict};

/// One frame of a confusion run ([`confusion`]): a realtime frame drawn with an entry of the
/// catalogue (or clean), and what `explain` made of it.
#[derive(Clone, Debug, Serialize)]
pub struct ConfusionRow {
    /// The case (`scene/mode`).
    pub case: String,
    /// The entry drawn (`contract`: the clean frame).
    pub drawn: String,
    /// Whether it is a mistake, a variant, or the clean frame (`None`).
    pub kind: Option<Kind>,
    /// Share of pixels where the drawn frame differs from the clean one by more than one 8-bit
    /// step (0 for the clean frame).
    pub changed: f64,
    /// Whether the entry shows in this frame (at least [`SHOWS`] of its pixels changed).
    pub shows: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// The closest hypothesis.
    pub closest: String,
    /// Those the frame cannot tell from it.
    pub tied: Vec<String>,
    /// Whether `explain` said what was drawn: a clean frame conforms with no variant named; a
    /// variant that shows conforms with that variant named (one that does not show: conforms);
    /// a mistake that shows is explained by it (first or tied), with no other entry.
    pub right: bool,
    /// The drawn entry's rank among the hypotheses (1: closest).
    pub rank: usize,
    /// Hypotheses tried.
    pub hypotheses: usize,
    /// Seconds `explain` took.
    pub seconds: f64,
}
/// Whether the explanation `e` of a frame drawn with `drawn` (`None`: clean) that changes
/// the clean frame visibly (`shows`) says what was drawn (see [`ConfusionRow::right`]).
pub fn says_what_was_drawn(e: &Explanation, drawn: Option<Mutant>, shows: bool) -> bool {
    let best = &e.hypotheses[0];
    let named = |m: Mutant| best.members() == [m] || e.tied.iter().any(|t| t == m.name());
    match drawn {
        None => e.verdict == Verdict::Conforms && best.variants.is_empty(),
        Some(m) if !shows => e.verdict == Verdict::Conforms || named(m),
        Some(m) if m.is_variant() => e.verdict == Verdict::Conforms && named(m),
        Some(m) => e.verdict == Verdict::Explained && named(m),
    }
}

/// Draws each case (a scene file, a mode's overrides) clean and with every entry of the
/// catalogue that applies (`only`: these alone), with the realtime renderer at `msaa` samples
/// (4: as the original's framebuffer draws), and explains each frame with the reference at the
/// same sample pattern: the measure of `explain` (docs/explain.md).
pub fn confusion(
    cases: &[(String, PathBuf, scene::Overrides)],
    only: &[Mutant],
    msaa: u32,
    progress: &mut dyn FnMut(&ConfusionRow),
) -> Result<Vec<ConfusionRow>, ConfusionError> {
    let renderer = realtime::Renderer::new_headless()?;
    let thresholds = bundled_thresholds();
    let mut rows = vec![];
    for (case, path, overrides) in cases {
        let mut scene = scene::load(path)?;
        overrides.apply(&mut scene)?;
        let draw = |inject: Option<Mutant>| -> Result<Frame, ConfusionError> {
            let o = realtime::CaptureOptions { hdr: false, masks: false, msaa, view: scene::View::Color, inject: inject.map_or(Mutants::NONE, Mutants::from) };
            Ok(Frame::from_image(&renderer.capture(&scene, &o)?.color))
        };
        let clean = draw(None)?;
        let drawn_all: Vec<Option<Mutant>> = std::iter::once(None).chain(candidates(&scene).into_iter().filter(|m| only.is_empty() || only.contains(m)).map(Some)).collect();
        for drawn in drawn_all {
            let frame = if drawn.is_some() { draw(drawn)? } else { clean.clone() };
            let changed = changed_share(&frame, &clean);
            let shows = drawn.is_none() || changed >= SHOWS;
            let name = drawn.map_or_else(|| "contract".to_owned(), |m| m.name().to_owned());
            let label = PathBuf::from(format!("{case} with {name}"));
            let e = explain_frame(&frame, &mut ExplainOptions { frame: &label, scene: &scene, thresholds: Some(&thresholds), msaa, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false, screen: None, leave_out: &[] })?;
            let rank = e.hypotheses.iter().position(|h| h.name == name).map_or(usize::MAX, |i| i + 1);
            let row = ConfusionRow {
                case: case.clone(),
                drawn: name,
                kind: drawn.map(Mutant::kind),
                changed,
                shows,
                verdict: e.verdict,
                right: says_what_was_drawn(&e, drawn, shows),
                closest: e.closest.clone(),
                tied: e.tied.clone(),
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

/// The cases explain's benches draw (`benches/explain.rs`, `benches/foreign.rs`): the lighting
/// scene in all 18 modes (Flat, Gouraud, Phong × Phong or Blinn highlights × no spot, OpenGL,
/// Direct3D, in that order), then the stencil scene; `quick`: the lighting scene's
/// Phong/Blinn/Direct3D and Gouraud/Phong/OpenGL modes only. Each at `size`: its name
/// (`lighting/MODE`, `stencil/default`), its file and its overrides.
pub fn bench_cases(quick: bool, size: [u32; 2]) -> Vec<(String, PathBuf, scene::Overrides)> {
    use scene::{Overrides, Shading, SpotModel};
    let scenes = scene::bundled_scenes();
    let mode = |shading: Shading, blinn: bool, spot: SpotModel| Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), size: Some(size), camera: None, set: vec![] };
    let mut cases = vec![];
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                if quick && !matches!((shading, blinn, spot), (Shading::Phong, true, SpotModel::Direct3D) | (Shading::Gouraud, false, SpotModel::OpenGl)) {
                    continue;
                }
                cases.push((format!("lighting/{}", crate::report::mode_name(shading, blinn, spot)), scenes[0].clone(), mode(shading, blinn, spot)));
            }
        }
    }
    cases.push(("stencil/default".into(), scenes[1].clone(), Overrides { size: Some(size), ..Default::default() }));
    cases
}
/// A small deterministic generator (xorshift) for the benches, so that a run draws the same
/// frames.
pub struct Rng(pub u64);

impl Rng {
    /// The next draw in `0..n`.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

