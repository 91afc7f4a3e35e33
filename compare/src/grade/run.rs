//! `compare grade DIR`: every frame of a build checked first (names, sizes, blank frames: an
//! error names the file before anything is rendered), explained one by one, their evidence
//! added up ([`crate::grade::evidence`]); the page and `grade.json` written into a folder beside
//! the output and moved into place at the end, so that a failed run leaves nothing half-written.

use std::path::{Path, PathBuf};
use std::time::Instant;

use scene::mutants::Mutant;
use scene::Scene;

use crate::explain::{check_frame, explain_frame, ExplainError, ExplainOptions, Rect, Verdict};
use crate::grade::build::{read_build, BuildError, FrameFile, Mode};
use crate::grade::evidence::{grade as add_up, FrameEvidence, FrameGrade, GradeReport};
use crate::grade::numbers::{fit_build, Judged};
use crate::measure::frame::Frame;
use crate::report::gate::Thresholds;

/// Options of [`grade`].
pub struct GradeOptions<'a> {
    /// The build's folder.
    pub dir: &'a Path,
    /// The lighting scene its lighting frames show.
    pub lighting: &'a Path,
    /// The stencil scene its stencil frame shows.
    pub stencil: &'a Path,
    /// The reference's sample pattern: 1, or 4 for frames drawn with 4× MSAA.
    pub msaa: u32,
    /// Rectangles of every frame to leave out (the panel).
    pub ignore: &'a [Rect],
    /// The gate (default: the bundled thresholds).
    pub thresholds: Option<&'a Thresholds>,
    /// Folder for the page (none: no page).
    pub out: Option<&'a Path>,
    /// Progress: (frames done, frames, what now).
    pub progress: &'a mut dyn FnMut(usize, usize, &str),
    /// Search every frame in full (`--thorough`) instead of screening each against the
    /// contract and the mistakes earlier frames named first (`ExplainOptions::screen`).
    pub thorough: bool,
}

/// Why a build has no grade.
#[derive(Debug, thiserror::Error)]
pub enum GradeError {
    /// The folder is not a build.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A scene file cannot be read or does not take the mode.
    #[error("{}: {why}", .path.display())]
    Scene {
        /// The scene file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A frame cannot be judged or explained.
    #[error(transparent)]
    Explain(#[from] ExplainError),
    /// The page cannot be written.
    #[error("{}: {source}", .path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

fn scene_of(path: &Path, mode: Mode) -> Result<Scene, GradeError> {
    let err = |why: String| GradeError::Scene { path: path.to_path_buf(), why };
    let mut s = scene::load(path).map_err(|e| err(e.to_string()))?;
    mode.overrides().apply(&mut s).map_err(|e| err(e.to_string()))?;
    Ok(s)
}

/// Grades the build in `opts.dir`.
pub fn grade(opts: &mut GradeOptions) -> Result<GradeReport, GradeError> {
    let start = Instant::now();
    let files = read_build(opts.dir)?;
    // Every frame read and checked before anything is rendered.
    let mut frames: Vec<(FrameFile, Scene, Frame)> = vec![];
    let mut ignored: Vec<Vec<bool>> = vec![];
    for f in files {
        let scene = scene_of(if f.mode == Mode::Stencil { opts.stencil } else { opts.lighting }, f.mode)?;
        let frame = Frame::load(&f.path).map_err(ExplainError::from)?;
        ignored.push(check_frame(&frame, &f.path, &scene, opts.ignore)?);
        frames.push((f, scene, frame));
    }
    let staging = opts.out.map(|out| {
        let name = out.file_name().map_or("grade".into(), |n| n.to_string_lossy().into_owned());
        out.with_file_name(format!(".{name}.partial-{}", std::process::id()))
    });
    if let Some(s) = &staging {
        let _ = std::fs::remove_dir_all(s);
        std::fs::create_dir_all(s.join("frames")).map_err(|source| GradeError::Write { path: s.clone(), source })?;
    }
    let total = frames.len();
    let mut evidence = vec![];
    let mut lines = vec![];
    let mut entries: Vec<Vec<Mutant>> = vec![];
    // The mistakes and variants earlier frames named, and their answers: what the next frame is
    // screened against.
    let mut earlier = crate::explain::run::Earlier::default();
    for (k, (f, scene, frame)) in frames.iter().enumerate() {
        let stem = f.mode.stem();
        (opts.progress)(k, total, &stem);
        let page = staging.as_ref().map(|s| s.join("frames").join(&stem));
        let e = explain_frame(frame, &mut ExplainOptions { frame: &f.path, scene, thresholds: opts.thresholds, msaa: opts.msaa, ignore: opts.ignore, out: page.as_deref(), progress: &mut |_, _, _| {}, fits: false, screen: (!opts.thorough).then_some(&earlier), leave_out: &[] })?;
        let ev = FrameEvidence::of(&stem, f.mode.shading(), &e);
        // Its mistakes and variants (a build makes one choice of each for every frame), and the
        // entries of the sets it cannot tell from its answer that are no larger: the next frames
        // may tell them apart.
        let smallest = ev.alternatives.iter().map(Vec::len).min().unwrap_or(0);
        earlier.add(&e.entries.iter().filter_map(|x| Mutant::by_name(x.name)).collect::<Vec<_>>());
        for tied in ev.alternatives.iter().filter(|a| a.len() == smallest) {
            earlier.add(tied);
        }
        evidence.push(ev);
        entries.push(if e.verdict == Verdict::NotExplained { vec![] } else { e.entries.iter().filter_map(|x| Mutant::by_name(x.name)).collect() });
        lines.push(FrameGrade {
            file: f.path.clone(),
            mode: stem,
            verdict: match e.verdict {
                Verdict::Conforms => "conforms".into(),
                Verdict::Explained => "explained".into(),
                Verdict::NotExplained => "not explained".into(),
            },
            named: e.entries.iter().map(|x| x.name.to_owned()).collect(),
            closest: e.closest.clone(),
            seconds: e.seconds,
        });
    }
    // The numbers a frame nothing explains is drawn with, one value for the whole build.
    let judged: Vec<Judged> = frames.iter().zip(&ignored).zip(&entries).map(|(((f, scene, frame), ig), en)| Judged { name: f.mode.stem(), scene, frame, ignored: ig, entries: en.clone() }).collect();
    let thresholds = opts.thresholds.cloned().unwrap_or_else(crate::explain::bundled_thresholds);
    let numbers = fit_build(&judged, &mut evidence, &thresholds, opts.msaa, &mut |what| (opts.progress)(total, total, what))?;
    for n in &numbers {
        for (line, ev) in lines.iter_mut().zip(&evidence) {
            if n.frames.contains(&line.mode) {
                line.verdict = "explained".into();
                line.named = ev.named.iter().map(|m| m.name().to_owned()).chain([format!("{}={:.d$}", n.parameter, n.value, d = n.digits)]).collect();
                line.closest = line.named.join("+");
            }
        }
    }
    (opts.progress)(total, total, "adding up");
    // The frames not given in which each mistake applies: what a frame not given would show.
    let given: Vec<Mode> = frames.iter().map(|(f, _, _)| f.mode).collect();
    let scenes: Vec<(Mode, Scene)> = Mode::all().into_iter().filter(|m| !given.contains(m)).filter_map(|m| Some((m, scene_of(if m == Mode::Stencil { opts.stencil } else { opts.lighting }, m).ok()?))).collect();
    let would_show = |m: Mutant| -> Vec<String> { scenes.iter().filter(|(_, s)| m.applies_to(s)).map(|(mode, _)| format!("{}.png", mode.stem())).collect() };
    let grade = add_up(&evidence, &numbers, &would_show);
    let report = GradeReport { build: opts.dir.to_path_buf(), frames: lines, grade, seconds: start.elapsed().as_secs_f64() };
    if let (Some(out), Some(s)) = (opts.out, &staging) {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| GradeError::Write { path, source }
        };
        let json = serde_json::to_string_pretty(&report).expect("the grade serializes");
        std::fs::write(s.join("grade.json"), json + "\n").map_err(io(s))?;
        crate::grade::page::write(s, &report, true).map_err(io(s))?;
        if out.exists() {
            std::fs::remove_dir_all(out).map_err(io(out))?;
        }
        std::fs::rename(s, out).map_err(io(out))?;
    }
    Ok(report)
}
