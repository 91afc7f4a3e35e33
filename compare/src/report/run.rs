//! `compare report`: every bundled scene (or those given), in every mode its effects call for,
//! rendered by both renderers at the same size and camera, compared, gated, and written as
//! offline HTML pages (the overview `index.html`, a page per case with its image comparer,
//! images beside them) and `report.json`. A run may take one shard of the cases
//! (`--shard K/N`: every N-th); [`crate::report::merge()`] combines shards into the report of the whole run.

use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

use scene::{Scene, View};

use crate::measure::images::Comparison;
use crate::report::cases::{cases_of, view_cases_of, Case, CaseRenderer, CaseSet, RenderError, Rendered, Shard};
use crate::report::compared::{compare_rendered, masks_view, ComparedError};
use crate::report::gate::{check, Bounds, Failure, Thresholds};

/// Pass, fail or error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Within every bound.
    Pass,
    /// Some bound missed.
    Fail,
    /// A renderer or the comparison failed.
    Error,
}

/// The outcome of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Outcome.
    pub status: Status,
    /// The error, for `Status::Error`.
    pub error: Option<String>,
    /// Metrics.
    pub comparison: Option<Comparison>,
    /// Bounds applied.
    pub bounds: Bounds,
    /// Bounds missed.
    pub failures: Vec<Failure>,
    /// Plans each renderer ran.
    pub plans: serde_json::Map<String, serde_json::Value>,
    /// Seconds per renderer.
    pub seconds: serde_json::Map<String, serde_json::Value>,
    /// Files of this case, relative to the report folder.
    pub files: Vec<String>,
    /// Position of the case in the whole run (every shard's cases together), from 0.
    pub index: usize,
    /// The modes the case exercises, for the overview's counts and filters (`shading:phong`,
    /// `highlight:blinn`, `spot:opengl`, `view:depth`, or `scene default`).
    pub modes: Vec<String>,
    /// How close the case came to each bound it is gated on, in the gate's order.
    pub margins: Vec<Margin>,
}

/// How close one measured value came to its bound.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Margin {
    /// Metric name, as a failure names it.
    pub metric: String,
    /// Region it was measured over.
    pub region: String,
    /// Measured value.
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// The share of the bound used: value ÷ bound for an upper bound, (1 − value) ÷ (1 − bound)
    /// for a lower bound on a share (IoU, interior pixels within one step). Above 1 exactly when
    /// the gate fails it; a bound of 0 (or 1) that is missed uses 1 + the miss, and a NaN value
    /// 1e6 (JSON has no infinity).
    pub usage: f64,
}

fn margin(metric: &str, region: &str, value: f64, bound: f64, worse_when_higher: bool) -> Margin {
    let usage = if value.is_nan() {
        1e6
    } else if worse_when_higher {
        if bound > 0.0 {
            value / bound
        } else if value > bound {
            1.0 + (value - bound)
        } else {
            0.0
        }
    } else if bound < 1.0 {
        (1.0 - value) / (1.0 - bound)
    } else if value < bound {
        1.0 + (bound - value)
    } else {
        0.0
    };
    Margin { metric: metric.into(), region: region.into(), value, bound, usage }
}

/// Every bound of `b` with the value `c` measured for it, as [`crate::report::gate::check`] tests them
/// (a margin's usage is above 1 exactly when `check` names that metric).
pub fn margins(b: &Bounds, c: &Comparison) -> Vec<Margin> {
    let mut out = vec![];
    if let (Some(bound), Some(all)) = (b.differing, c.region("all")) {
        out.push(margin("differing", "all", all.metrics.differing_pixels as f64 / all.metrics.pixels.max(1) as f64, bound, true));
    }
    if let (Some(bound), Some(all)) = (b.flip_mean, c.region("all")) {
        out.push(margin("flip_mean", "all", all.flip.mean, bound, true));
    }
    if let (Some(bound), Some(r)) = (b.interior_within_tolerance, c.region("interior")) {
        out.push(margin("interior_within_tolerance", "interior", 1.0 - r.metrics.over_tolerance, bound, false));
    }
    for (name, rb) in &b.regions {
        if let (Some(bound), Some(r)) = (rb.flip_mean, c.region(name)) {
            if r.metrics.pixels > 0 {
                out.push(margin(&format!("{name}.flip_mean"), name, r.flip.mean, bound, true));
            }
        }
    }
    if let Some(bound) = b.halo_iou {
        for h in &c.halos {
            out.push(margin(&format!("halo_iou[bit {}]", h.bit), scene::Pass::Halos.name(), h.iou, bound, false));
        }
    }
    if let (Some(bound), Some(n)) = (b.object_mismatch, c.object_mismatch_pixels) {
        let total = (c.size[0] as f64) * (c.size[1] as f64);
        out.push(margin("object_mismatch", "all", n as f64 / total, bound, true));
    }
    out
}

/// The modes a case exercises (see [`CaseResult::modes`]).
fn modes_of(case: &Case) -> Vec<String> {
    let mut m = vec![];
    if let Some(s) = case.shading {
        m.push(format!("shading:{}", s.name()));
    }
    if let Some(b) = case.blinn {
        m.push(format!("highlight:{}", if b { "blinn" } else { "phong" }));
    }
    if let Some(s) = case.spot {
        m.push(format!("spot:{}", s.name()));
    }
    if case.view != View::Color {
        m.push(format!("view:{}", case.view));
    }
    if m.is_empty() {
        m.push("scene default".into());
    }
    m
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Every case, in order.
    pub cases: Vec<CaseResult>,
    /// Scenes that could not be loaded: (path, error).
    pub scene_errors: Vec<(String, String)>,
    /// Render size used (none: each scene's own).
    pub size: Option<[u32; 2]>,
    /// Wall-clock seconds of the whole report.
    pub seconds: f64,
    /// Link to the cost-of-accuracy study, when present beside the report.
    pub cost_study: Option<String>,
    /// Cases of the whole run (all shards together).
    pub total_cases: usize,
    /// The shard this run rendered (none: every case).
    pub shard: Option<Shard>,
    /// Whether the cases were gated on thresholds.
    pub gated: bool,
}

impl Report {
    /// Counts of pass, fail and error.
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = |s: Status| self.cases.iter().filter(|c| c.status == s).count();
        (n(Status::Pass), n(Status::Fail), n(Status::Error) + self.scene_errors.len())
    }
}

/// Options of a report run.
pub struct ReportOptions<'a> {
    /// Scene files.
    pub scenes: Vec<PathBuf>,
    /// Output folder.
    pub out: &'a Path,
    /// Size override for every case.
    pub size: Option<[u32; 2]>,
    /// Thresholds (none: every case passes unless it errors).
    pub thresholds: Option<&'a Thresholds>,
    /// Progress callback: (done, total, case id).
    pub progress: &'a mut dyn FnMut(usize, usize, &str),
    /// Which cases.
    pub cases: CaseSet,
}

/// A case whose frames are drawn, waiting for its comparison, files and page.
struct Drawn {
    /// The scene with the case's overrides applied.
    scene: Scene,
    /// The result so far: plans and render times.
    result: CaseResult,
    /// The bounds the case is gated on.
    bounds: Bounds,
    /// Test and reference frames, with the renderers' names.
    frames: [(&'static str, Rendered); 2],
}

/// Draws one case with both renderers, on the caller's thread (the renderers are not `Send`):
/// the drawn case, or its result when it could not be drawn.
fn draw_case(scene: &Scene, case: &Case, index: usize, test: &mut dyn CaseRenderer, reference: &mut dyn CaseRenderer, opts: &ReportOptions) -> Result<Drawn, CaseResult> {
    let mut bounds = opts.thresholds.map(|t| t.bounds(&case.scene, &case.id())).unwrap_or_default();
    // Stencil bits and object ids are integers: those views must agree exactly.
    if case.view.is_exact() && opts.thresholds.is_some() && bounds.differing.is_none() {
        bounds.differing = Some(0.0);
    }
    let mut result = CaseResult {
        case: case.clone(),
        status: Status::Error,
        error: None,
        comparison: None,
        bounds: bounds.clone(),
        failures: vec![],
        plans: Default::default(),
        seconds: Default::default(),
        files: vec![],
        index,
        modes: modes_of(case),
        margins: vec![],
    };
    let mut s = scene.clone();
    if let Err(e) = case.overrides(opts.size).apply(&mut s) {
        result.error = Some(e.to_string());
        return Err(result);
    }
    let draw = |r: &mut dyn CaseRenderer, result: &mut CaseResult| -> Result<(&'static str, Rendered), CaseError> {
        let name = r.name();
        let out = r.render(&s, case.view).map_err(|source| CaseError::Render { renderer: name, source })?;
        result.plans.insert(name.into(), out.plan.clone());
        result.seconds.insert(name.into(), out.seconds.into());
        Ok((name, out))
    };
    let a = draw(test, &mut result);
    let b = a.as_ref().ok().map(|_| draw(reference, &mut result));
    match (a, b) {
        (Ok(a), Some(Ok(b))) => Ok(Drawn { scene: s, result, bounds, frames: [a, b] }),
        (Err(e), _) | (_, Some(Err(e))) => {
            result.error = Some(e.to_string());
            Err(result)
        }
        (Ok(_), None) => unreachable!("the reference is drawn after the test frame"),
    }
}

/// Compares a drawn case, gates it, writes its files and its page (on a worker thread). An
/// error writing the case's files makes the case an error; one writing its page ends the run.
fn finish_case(d: Drawn, out: &Path) -> Result<CaseResult, RunError> {
    let Drawn { scene: s, mut result, bounds, frames } = d;
    let rel = result.case.id();
    let dir = out.join(&rel);
    let mut stage: Vec<(&str, f64)> = vec![];
    let mut files = vec![];
    let mut outcome = || -> Result<(Comparison, crate::report::page::CasePixels), CaseError> {
        std::fs::create_dir_all(&dir).map_err(file_error(&dir))?;
        let t = Instant::now();
        let sides = [0, 1].map(|k| (frames[k].0, &frames[k].1.color, &frames[k].1.masks));
        let compared = compare_rendered(&s, sides[0], sides[1], frames[1].1.highlights.as_deref(), frames[1].1.envelope.as_ref(), None)?;
        stage.push(("compare", t.elapsed().as_secs_f64()));
        let t = Instant::now();
        let (w, h) = (compared.flip.width, compared.flip.height);
        let mut write = |name: String, bytes: &[u8]| -> Result<(), CaseError> {
            let p = dir.join(&name);
            std::fs::write(&p, bytes).map_err(file_error(&p))?;
            files.push(format!("{rel}/{name}"));
            Ok(())
        };
        let mut colours = vec![];
        let mut masks = vec![];
        for (name, f) in &frames {
            let c = png(&rgb_of(&f.color), w, h, image::ExtendedColorType::Rgb8)?;
            let m = png(&f.masks.rgba, w, h, image::ExtendedColorType::Rgba8)?;
            write(format!("{name}.png"), &c)?;
            write(format!("{name}-masks.png"), &m)?;
            write(format!("{name}-masks-view.png"), &png(&rgb_of(&masks_view(&f.masks)), w, h, image::ExtendedColorType::Rgb8)?)?;
            colours.push(c);
            masks.push(m);
        }
        write("flip.png".into(), &png(&compared.flip.magma_rgb8(), w, h, image::ExtendedColorType::Rgb8)?)?;
        write("abs.png".into(), &png(&crate::measure::maps::abs_heat_rgb8(&compared.test, &compared.reference), w, h, image::ExtendedColorType::Rgb8)?)?;
        crate::measure::maps::write_signed_exr(&dir.join("signed.exr"), &compared.test, &compared.reference)?;
        files.push(format!("{rel}/signed.exr"));
        let flip: Vec<u8> = compared.flip.values.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
        let [realtime_masks, reference_masks]: [Vec<u8>; 2] = masks.try_into().expect("two sides");
        let [realtime, reference]: [Vec<u8>; 2] = colours.try_into().expect("two sides");
        let pixels = crate::report::page::CasePixels { width: w, height: h, realtime, reference, flip: png(&flip, w, h, image::ExtendedColorType::L8)?, realtime_masks, reference_masks };
        stage.push(("encode", t.elapsed().as_secs_f64()));
        let mut c = compared.comparison;
        // The maps as the report's other files: relative to the report folder.
        c.maps = ["flip.png", "abs.png", "signed.exr"].iter().map(|n| PathBuf::from(format!("{rel}/{n}"))).collect();
        Ok((c, pixels))
    };
    let outcome = outcome();
    result.files = files;
    let pixels = match outcome {
        Ok((c, pixels)) => {
            result.failures = check(&bounds, &c);
            result.margins = margins(&bounds, &c);
            result.status = if result.failures.is_empty() { Status::Pass } else { Status::Fail };
            result.comparison = Some(c);
            Some(pixels)
        }
        Err(e) => {
            result.error = Some(e.to_string());
            None
        }
    };
    for (k, v) in stage {
        result.seconds.insert(k.into(), v.into());
    }
    write_case_page(out, &result, pixels.as_ref())?;
    Ok(result)
}

/// The RGB bytes of an RGBA image.
fn rgb_of(img: &scene::Image) -> Vec<u8> {
    img.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// A PNG in memory, for the report's files and pages: the fast deflate level with adaptive row
/// filters (the same pixels as [`scene::output`] writes, at a fifth of its encoding time and
/// files about a quarter larger).
fn png(bytes: &[u8], width: u32, height: u32, kind: image::ExtendedColorType) -> Result<Vec<u8>, image::ImageError> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let mut out = Vec::with_capacity(bytes.len() / 2);
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive).write_image(bytes, width, height, kind)?;
    Ok(out)
}

/// Writes the page of one case into its folder.
///
/// Also writes the case's JSON as `case.json` beside it, the very text `report.json` holds for
/// the case: `compare merge` copies that text, since parsing a number and printing it again
/// may change its last digit (serde_json's default parser is not exact), and a merged report
/// must be the unsharded one.
fn write_case_page(out: &Path, result: &CaseResult, pixels: Option<&crate::report::page::CasePixels>) -> Result<(), RunError> {
    let json = serde_json::to_value(result)?;
    let dir = out.join(crate::report::page::case_dir(&json));
    std::fs::create_dir_all(&dir).map_err(file_error(&dir))?;
    let p = dir.join("case.json");
    std::fs::write(&p, case_text(result)?).map_err(file_error(&p))?;
    let p = dir.join("index.html");
    Ok(std::fs::write(&p, crate::report::page::case_page(&json, pixels)).map_err(file_error(&p))?)
}

/// The JSON text of one case, as `report.json` and `case.json` hold it.
fn case_text(result: &CaseResult) -> Result<String, serde_json::Error> {
    serde_json::to_string(result)
}

/// A report file or folder that cannot be read, made or written: `{path}: {why}`.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", .path.display())]
pub struct FileError {
    /// The file or folder.
    pub path: PathBuf,
    /// Why.
    pub source: std::io::Error,
}

/// The [`FileError`] of `path`, for `map_err`.
pub(crate) fn file_error(path: &Path) -> impl FnOnce(std::io::Error) -> FileError + '_ {
    move |source| FileError { path: path.to_path_buf(), source }
}

/// Why `report.json` and the overview are not written.
#[derive(Debug, thiserror::Error)]
pub enum OverviewError {
    /// The header is not an object.
    #[error("the report is not a JSON object")]
    NotAnObject,
    /// The header does not serialise.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// The assembled `report.json` does not parse back.
    #[error("report.json: {0}")]
    Reparse(serde_json::Error),
    /// A page file (`report.json`, `index.html`) cannot be written.
    #[error("{name}: {source}")]
    Write {
        /// The file's name.
        name: &'static str,
        /// Why.
        source: std::io::Error,
    },
}

/// Why one case is an error (recorded in its result; the run goes on).
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// A renderer failed: `{renderer}: {why}`.
    #[error("{renderer}: {source}")]
    Render {
        /// `realtime` or `reference`.
        renderer: &'static str,
        /// Why.
        source: RenderError,
    },
    /// The two frames cannot be compared.
    #[error(transparent)]
    Compared(#[from] ComparedError),
    /// A file of the case cannot be written.
    #[error(transparent)]
    File(#[from] FileError),
    /// A PNG of the case cannot be encoded.
    #[error(transparent)]
    Encode(#[from] image::ImageError),
    /// The signed-difference map cannot be written.
    #[error(transparent)]
    Map(#[from] crate::measure::maps::MapWriteError),
}

/// Why a report run stops (a case that fails is recorded in the report instead).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A folder or page cannot be made or written.
    #[error(transparent)]
    File(#[from] FileError),
    /// A case or the report does not serialise.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// `report.json` or the overview cannot be written.
    #[error(transparent)]
    Overview(#[from] OverviewError),
}

/// Writes `report.json` (the fields of `header` but `cases`, then the cases' texts in order, one
/// per line) and the overview `index.html` drawn from it into `out`.
pub(crate) fn write_overview(out: &Path, header: &serde_json::Value, case_texts: &[String]) -> Result<(), OverviewError> {
    let mut head = header.clone();
    let fields = head.as_object_mut().ok_or(OverviewError::NotAnObject)?;
    fields.remove("cases");
    let rest = serde_json::to_string(fields)?;
    let mut text = String::from("{\"cases\":[\n");
    text += &case_texts.join(",\n");
    text += "\n]";
    if rest.len() > 2 {
        text += ",";
        text += &rest[1..];
    } else {
        text += "}";
    }
    text += "\n";
    let json: serde_json::Value = serde_json::from_str(&text).map_err(OverviewError::Reparse)?;
    std::fs::write(out.join("report.json"), text).map_err(|source| OverviewError::Write { name: "report.json", source })?;
    std::fs::write(out.join("index.html"), crate::report::page::overview(&json)).map_err(|source| OverviewError::Write { name: "index.html", source })
}

/// Runs the report: every case of every scene; a scene or case that fails is recorded and the
/// others still run. Writes `index.html`, a page per case and `report.json` into `opts.out`.
pub fn run(opts: &mut ReportOptions, test: &mut dyn CaseRenderer, reference: &mut dyn CaseRenderer) -> Result<Report, RunError> {
    run_shard(opts, None, test, reference)
}

/// [`run`] for one shard of the cases (none: all of them).
pub fn run_shard(opts: &mut ReportOptions, shard: Option<Shard>, test: &mut dyn CaseRenderer, reference: &mut dyn CaseRenderer) -> Result<Report, RunError> {
    let start = Instant::now();
    std::fs::create_dir_all(opts.out).map_err(file_error(opts.out))?;
    let mut loaded = vec![];
    let mut scene_errors = vec![];
    for p in &opts.scenes {
        match scene::load(p) {
            Ok(s) => loaded.push(s),
            Err(e) => scene_errors.push((p.display().to_string(), e.to_string())),
        }
    }
    let bundled: Vec<PathBuf> = scene::bundled_scenes().iter().filter_map(|p| p.canonicalize().ok()).collect();
    let set = opts.cases;
    let all: Vec<(usize, Case)> = loaded
        .iter()
        .enumerate()
        .flat_map(|(i, s)| {
            let is_bundled = s.source.canonicalize().is_ok_and(|p| bundled.contains(&p));
            let mut cases = if set == CaseSet::Views { vec![] } else { cases_of(s) };
            if set == CaseSet::Views || (set == CaseSet::All && is_bundled) {
                cases.extend(view_cases_of(s));
            }
            cases.into_iter().map(move |c| (i, c))
        })
        .collect();
    let mine: Vec<(usize, &(usize, Case))> = all.iter().enumerate().filter(|(k, _)| shard.is_none_or(|s| s.takes(*k))).collect();
    // The renderers draw on this thread, one case after the other; workers (one per core)
    // compare, encode and write each drawn case meanwhile. At most `workers` drawn cases wait.
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(1, 8);
    let out = opts.out;
    let (job_tx, job_rx) = std::sync::mpsc::sync_channel::<Drawn>(workers);
    let job_rx = std::sync::Mutex::new(job_rx);
    let (res_tx, res_rx) = std::sync::mpsc::channel::<Result<CaseResult, RunError>>();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let (res_tx, job_rx) = (res_tx.clone(), &job_rx);
            scope.spawn(move || loop {
                let job = job_rx.lock().map_err(|_| ()).and_then(|rx| rx.recv().map_err(|_| ()));
                match job {
                    Ok(d) => {
                        if res_tx.send(finish_case(d, out)).is_err() {
                            break;
                        }
                    }
                    Err(()) => break,
                }
            });
        }
        for (done, (k, (i, case))) in mine.iter().enumerate() {
            (opts.progress)(done, mine.len(), &case.id());
            match draw_case(&loaded[*i], case, *k, test, reference, opts) {
                Ok(d) => {
                    if job_tx.send(d).is_err() {
                        break;
                    }
                }
                Err(r) => {
                    let page = write_case_page(out, &r, None).map(|_| r);
                    let _ = res_tx.send(page);
                }
            }
        }
        drop(job_tx);
    });
    drop(res_tx);
    let mut cases = res_rx.into_iter().collect::<Result<Vec<CaseResult>, RunError>>()?;
    cases.sort_by_key(|c| c.index);
    (opts.progress)(mine.len(), mine.len(), "done");
    let cost = opts.out.join("cost/index.md");
    let report = Report {
        cases,
        scene_errors,
        size: opts.size,
        seconds: start.elapsed().as_secs_f64(),
        cost_study: cost.exists().then(|| "cost/index.md".to_string()),
        total_cases: all.len(),
        shard,
        gated: opts.thresholds.is_some(),
    };
    let texts = report.cases.iter().map(case_text).collect::<Result<Vec<_>, _>>()?;
    write_overview(opts.out, &serde_json::to_value(&report)?, &texts)?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::Shading;
    use crate::report::merge::{counts_of, merge};

    /// Draws every pixel in one colour, with a one-object mask; `fail_on` makes a case error.
    struct Solid {
        name: &'static str,
        value: u8,
        fail_on: Option<Shading>,
    }

    impl CaseRenderer for Solid {
        fn name(&self) -> &'static str {
            self.name
        }
        fn render(&mut self, scene: &Scene, _view: View) -> Result<Rendered, RenderError> {
            if let (Some(f), Some(l)) = (self.fail_on, &scene.lighting) {
                if l.shading == f {
                    return Err(RenderError::Other(format!("{} refuses {}", self.name, f.name())));
                }
            }
            let [w, h] = scene.size;
            Ok(Rendered {
                color: scene::Image::solid(w, h, [self.value, 0, 0, 255]),
                masks: scene::Image::solid(w, h, [1, 0, 0, 255]),
                plan: serde_json::json!({ "renderer": self.name }),
                seconds: 0.0,
                highlights: None,
                envelope: None,
            })
        }
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("verity-report-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn report_records_errors_and_keeps_going() {
        let out = temp_dir("errors");
        let dir = scene::assets_dir().join("scenes");
        let thresholds: Thresholds = toml::from_str("[default]\nflip_mean = 0.005\n").unwrap();
        let mut seen = 0;
        let mut progress = |_: usize, _: usize, _: &str| seen += 1;
        let mut opts = ReportOptions {
            scenes: vec![dir.join("lighting.toml"), dir.join("stencil.toml"), dir.join("missing.toml")],
            out: &out,
            size: Some([16, 16]),
            thresholds: Some(&thresholds),
            progress: &mut progress,
            cases: CaseSet::Modes,
        };
        let mut a = Solid { name: "realtime", value: 100, fail_on: Some(Shading::Flat) };
        let mut b = Solid { name: "reference", value: 100, fail_on: None };
        let report = run(&mut opts, &mut a, &mut b).unwrap();
        assert_eq!(report.cases.len(), 19);
        let (pass, fail, error) = report.counts();
        assert_eq!((pass, fail, error), (13, 0, 6 + 1), "6 flat cases error, one scene is missing");
        let flat = report.cases.iter().find(|c| c.case.name == "flat-phong-nospot").unwrap();
        assert!(flat.error.as_deref().unwrap().contains("refuses flat"));

        // The JSON parses and names every case; the HTML references only files that exist.
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        let ids: Vec<String> = json["cases"].as_array().unwrap().iter().map(|c| format!("{}/{}", c["case"]["scene"].as_str().unwrap(), c["case"]["name"].as_str().unwrap())).collect();
        for c in &report.cases {
            assert!(ids.contains(&c.case.id()));
        }
        // The overview and every case page reference only files that exist, and nothing outside.
        let refs_of = |page: &Path| -> usize {
            let html = std::fs::read_to_string(page).unwrap();
            let dir = page.parent().unwrap();
            let mut refs = 0;
            for part in html.split("src=\"").skip(1).chain(html.split("href=\"").skip(1)) {
                let target = part.split('"').next().unwrap();
                if target.starts_with('#') {
                    continue;
                }
                refs += 1;
                assert!(dir.join(target).exists(), "{} links {target}, which does not exist", page.display());
                assert!(!target.contains("://"), "no external resources: {target}");
            }
            assert!(!html.contains("://"), "{}: no external resources", page.display());
            refs
        };
        assert!(refs_of(&out.join("index.html")) >= 19 * 2 + 13, "a link and a bar per case, a thumbnail per drawn case");
        for c in &report.cases {
            let page = out.join(c.case.id()).join("index.html");
            let refs = refs_of(&page);
            let html = std::fs::read_to_string(&page).unwrap();
            if c.status == Status::Pass {
                assert!(refs >= 9 + 2, "{}: its files, the overview and report.json ({refs} links)", c.case.id());
                assert_eq!(html.matches("data:image/png;base64,").count(), 5, "{}: both frames, FLIP and both masks", c.case.id());
            } else {
                assert!(!html.contains("id=viewport"), "an errored case has no comparer");
            }
        }
        assert!(seen >= 19);
        std::fs::remove_dir_all(&out).ok();
    }

    /// The JSON of a report folder without what depends on the clock.
    fn timeless(dir: &Path) -> serde_json::Value {
        let mut j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
        for c in j["cases"].as_array_mut().unwrap() {
            c["seconds"] = serde_json::Value::Null;
        }
        j["seconds"] = serde_json::Value::Null;
        j
    }

    #[test]
    fn three_shards_merge_into_the_unsharded_report() {
        let dir = scene::assets_dir().join("scenes");
        let thresholds: Thresholds = toml::from_str("[default]\nflip_mean = 0.005\n").unwrap();
        let scenes = vec![dir.join("lighting.toml"), dir.join("stencil.toml"), dir.join("missing.toml")];
        let run_into = |out: &Path, shard: Option<Shard>| {
            let mut progress = |_: usize, _: usize, _: &str| {};
            let mut opts = ReportOptions { scenes: scenes.clone(), out, size: Some([8, 8]), thresholds: Some(&thresholds), progress: &mut progress, cases: CaseSet::All };
            // Flat cases error, the stencil scene fails (its value differs), the rest pass.
            let mut a = Solid { name: "realtime", value: 100, fail_on: Some(Shading::Flat) };
            let mut b = Solid { name: "reference", value: 100, fail_on: None };
            run_shard(&mut opts, shard, &mut a, &mut b).unwrap()
        };
        let whole = temp_dir("whole");
        let full = run_into(&whole, None);
        let shards: Vec<PathBuf> = (1..=3).map(|k| temp_dir(&format!("shard{k}"))).collect();
        let mut sizes = vec![];
        for (k, d) in shards.iter().enumerate() {
            let r = run_into(d, Some(Shard { index: k + 1, count: 3 }));
            assert!(r.cases.iter().all(|c| c.index % 3 == k), "shard {}: every third case", k + 1);
            sizes.push(r.cases.len());
        }
        assert_eq!(sizes.iter().sum::<usize>(), full.cases.len());
        let merged_dir = temp_dir("merged");
        // Any order of the folders.
        let merged = merge(&[shards[2].clone(), shards[0].clone(), shards[1].clone()], &merged_dir).unwrap();
        assert_eq!(counts_of(&merged), full.counts(), "one verdict");
        let (a, mut b) = (timeless(&whole), timeless(&merged_dir));
        assert_eq!(b["shards"], 3);
        b.as_object_mut().unwrap().remove("shards");
        assert_eq!(a, b, "the merged report.json is the unsharded one");
        // The case pages are the same pages, and every file is there.
        for c in &full.cases {
            let id = c.case.id();
            assert_eq!(std::fs::read(whole.join(&id).join("index.html")).unwrap(), std::fs::read(merged_dir.join(&id).join("index.html")).unwrap(), "{id}");
            for f in &c.files {
                assert!(merged_dir.join(f).exists(), "{f}");
            }
        }
        // Refusals: a shard missing, a shard twice, a folder that is no shard.
        assert!(merge(&shards[..2], &temp_dir("bad")).unwrap_err().to_string().contains("shard 3/3 missing"));
        assert!(merge(&[shards[0].clone(), shards[0].clone(), shards[1].clone()], &temp_dir("bad")).unwrap_err().to_string().contains("twice"));
        assert!(merge(&[whole.clone()], &temp_dir("bad")).unwrap_err().to_string().contains("not a shard"));
        for d in shards.iter().chain([&whole, &merged_dir]) {
            std::fs::remove_dir_all(d).ok();
        }
        std::fs::remove_dir_all(temp_dir("bad")).ok();
    }

    #[test]
    fn a_margin_is_over_one_exactly_where_the_gate_fails() {
        use crate::measure::flip::FlipStats;
        use crate::measure::images::RegionMetrics;
        use crate::measure::masks::HaloAgreement;
        use crate::measure::metrics::Metrics;
        let t: Thresholds = toml::from_str(
            "[default]\nflip_mean = 0.005\ninterior_within_tolerance = 0.999\nhalo_iou = 0.999\ndiffering = 0.0\nobject_mismatch = 0.01\n[default.regions.lit]\nflip_mean = 0.015\n",
        )
        .unwrap();
        let b = t.bounds("s", "s/c");
        for (flip, over, iou, differing, lit, mismatch) in
            [(0.004, 0.0005, 0.9995, 0, 0.01, 0), (0.006, 0.002, 0.99, 3, 0.02, 5), (0.005, 0.001, 0.999, 0, 0.015, 1), (f64::NAN, 0.0, 1.0, 0, 0.0, 0)]
        {
            let region = |name: &str, flip: f64, over: f64| RegionMetrics {
                region: name.into(),
                metrics: Metrics { pixels: 100, over_tolerance: over, differing_pixels: differing, ..Default::default() },
                flip: FlipStats { mean: flip, ..Default::default() },
            };
            let c = Comparison {
                size: [10, 10],
                regions: vec![region("all", flip, 0.0), region("interior", 0.0, over), region("lit", lit, 0.0)],
                halos: vec![HaloAgreement { bit: 0, iou, both: 1, only_test: 0, only_reference: 0 }],
                object_mismatch_pixels: Some(mismatch),
                maps: vec![],
            };
            let failing: Vec<String> = check(&b, &c).into_iter().map(|f| f.metric).collect();
            let over_one: Vec<String> = margins(&b, &c).into_iter().filter(|m| m.usage > 1.0).map(|m| m.metric).collect();
            assert_eq!(failing, over_one, "flip {flip}, over {over}, iou {iou}");
            assert!(margins(&b, &c).iter().all(|m| m.usage.is_finite() && m.usage >= 0.0));
        }
        let m = margins(&b, &Comparison { size: [1, 1], regions: vec![], halos: vec![], object_mismatch_pixels: None, maps: vec![] });
        assert!(m.is_empty(), "nothing measured, nothing to show");
    }

    #[test]
    fn report_gate_names_failing_metric() {
        let out = temp_dir("gate");
        let dir = scene::assets_dir().join("scenes");
        let thresholds: Thresholds = toml::from_str("[default]\nflip_mean = 0.005\n").unwrap();
        let mut progress = |_: usize, _: usize, _: &str| {};
        let mut opts = ReportOptions { scenes: vec![dir.join("stencil.toml")], out: &out, size: Some([16, 16]), thresholds: Some(&thresholds), progress: &mut progress, cases: CaseSet::Modes };
        let mut a = Solid { name: "realtime", value: 0, fail_on: None };
        let mut b = Solid { name: "reference", value: 255, fail_on: None };
        let report = run(&mut opts, &mut a, &mut b).unwrap();
        let c = &report.cases[0];
        assert_eq!(c.status, Status::Fail);
        assert_eq!(c.failures[0].metric, "flip_mean");
        assert!(c.failures[0].message.contains("above its bound 0.005"), "{}", c.failures[0].message);
        std::fs::remove_dir_all(&out).ok();
    }

    #[test]
    fn exact_views_fail_on_any_difference_other_views_use_the_flip_bound() {
        let out = temp_dir("views");
        let dir = scene::assets_dir().join("scenes");
        let thresholds: Thresholds = toml::from_str("[default]\nflip_mean = 0.5\n").unwrap();
        let mut progress = |_: usize, _: usize, _: &str| {};
        let mut opts = ReportOptions {
            scenes: vec![dir.join("stencil.toml")],
            out: &out,
            size: Some([16, 16]),
            thresholds: Some(&thresholds),
            progress: &mut progress,
            cases: CaseSet::Views,
        };
        let mut a = Solid { name: "realtime", value: 100, fail_on: None };
        let mut b = Solid { name: "reference", value: 101, fail_on: None };
        let report = run(&mut opts, &mut a, &mut b).unwrap();
        let status = |name: &str| report.cases.iter().find(|c| c.case.name == name).unwrap();
        for exact in ["view-stencil", "view-ids"] {
            let c = status(exact);
            assert_eq!(c.status, Status::Fail, "{exact}");
            assert_eq!(c.failures[0].metric, "differing");
        }
        for near in ["view-depth", "view-normals"] {
            assert_eq!(status(near).status, Status::Pass, "{near}: one step is within FLIP 0.5");
        }
        std::fs::remove_dir_all(&out).ok();
    }
}
