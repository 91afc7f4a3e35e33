//! `compare report`: every bundled scene (or those given), in every mode its effects call for,
//! rendered by both renderers at the same size and camera, compared, gated, and written as an
//! offline HTML page (`index.html`, images beside it) and `report.json`.

use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

use scene::{Effects, MaterialKind, Overrides, Scene, Shading, SpotModel, View};

use crate::frame::Frame;
use crate::gate::{check, Bounds, Failure, Thresholds};
use crate::flip::FlipMap;
use crate::images::{compare_keeping_flip, Comparison, Inputs};
use crate::masks::Masks;
use crate::metrics::DEFAULT_TOLERANCE;

/// What a renderer gives the report for one case.
pub struct Rendered {
    /// Colour frame, RGBA8.
    pub color: scene::Image,
    /// Mask frame in the shared layout.
    pub masks: scene::Image,
    /// The plan the renderer ran, as JSON.
    pub plan: serde_json::Value,
    /// Seconds spent rendering (not counting set-up shared across cases).
    pub seconds: f64,
}

/// A renderer the report can drive.
pub trait CaseRenderer {
    /// Short name ("realtime", "reference").
    fn name(&self) -> &'static str;
    /// Renders `view` of `scene` as it stands (overrides applied).
    fn render(&mut self, scene: &Scene, view: View) -> Result<Rendered, String>;
}

/// One case: a scene and the overrides that select its mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Case {
    /// Scene name.
    pub scene: String,
    /// Case name within the scene (`phong-blinn-opengl`, or `default`).
    pub name: String,
    /// Shading override.
    pub shading: Option<Shading>,
    /// Blinn override.
    pub blinn: Option<bool>,
    /// Spot override.
    pub spot: Option<SpotModel>,
    /// What both renderers show (`color`, or a debug view).
    pub view: View,
}

impl Case {
    /// `scene/name`.
    pub fn id(&self) -> String {
        format!("{}/{}", self.scene, self.name)
    }

    /// The overrides that select this case.
    pub fn overrides(&self, size: Option<[u32; 2]>) -> Overrides {
        Overrides { shading: self.shading, blinn: self.blinn, spot: self.spot, size, camera: None }
    }
}

/// The cases of a scene: with lit objects, every shading model × both highlight models × the
/// three spot settings (off, OpenGL, Direct3D); otherwise the scene as it is.
pub fn cases_of(scene: &Scene) -> Vec<Case> {
    let effects = Effects::of(scene);
    if effects.lighting.is_none() {
        return vec![Case { scene: scene.name.clone(), name: "default".into(), shading: None, blinn: None, spot: None, view: View::Color }];
    }
    let mut out = vec![];
    for shading in Shading::ALL {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                let spot_name = match spot {
                    SpotModel::Off => "nospot",
                    SpotModel::OpenGl => "opengl",
                    SpotModel::Direct3D => "direct3d",
                };
                out.push(Case {
                    scene: scene.name.clone(),
                    name: format!("{}-{}-{}", shading.name(), if blinn { "blinn" } else { "phong" }, spot_name),
                    shading: Some(shading),
                    blinn: Some(blinn),
                    spot: Some(spot),
                    view: View::Color,
                });
            }
        }
    }
    out
}

/// The debug-view cases of a scene: every view but the colour in the scene's own mode (named
/// `view-NAME`); a lit scene's spot views also with each spot model on
/// (`view-spot1-opengl`, …), since with spotlights off they are all white.
pub fn view_cases_of(scene: &Scene) -> Vec<Case> {
    let lit = Effects::of(scene).lighting.is_some();
    let mut out = vec![];
    for view in View::ALL.into_iter().filter(|v| *v != View::Color) {
        if !lit && view.is_lighting() {
            continue;
        }
        out.push(Case { scene: scene.name.clone(), name: format!("view-{view}"), shading: None, blinn: None, spot: None, view });
        if matches!(view, View::Spot(_)) {
            for (spot, name) in [(SpotModel::OpenGl, "opengl"), (SpotModel::Direct3D, "direct3d")] {
                out.push(Case { scene: scene.name.clone(), name: format!("view-{view}-{name}"), shading: None, blinn: None, spot: Some(spot), view });
            }
        }
    }
    out
}

/// Which cases a report runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CaseSet {
    /// Every mode of every scene, and the debug views of the bundled scenes.
    #[default]
    All,
    /// Every mode, no debug views.
    Modes,
    /// Only the debug views (of every scene given).
    Views,
}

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

/// A test frame and a reference frame of one scene compared as a report case compares them.
pub struct Compared {
    /// The metrics.
    pub comparison: Comparison,
    /// The FLIP map behind them.
    pub flip: FlipMap,
    /// The test colour frame.
    pub test: Frame,
    /// The reference colour frame.
    pub reference: Frame,
    /// The reference's masks.
    pub reference_masks: Masks,
}

/// One renderer's frame of a case: its name (for errors), colour and mask frames.
pub type Side<'a> = (&'a str, &'a scene::Image, &'a scene::Image);

/// Compares the test and reference colour frames of `scene` with their mask frames: per
/// region, per halo, with the scene's lit objects; error maps written into `maps_dir` if
/// given. Frames of different sizes are an error naming both sides.
pub fn compare_rendered(scene: &Scene, test: Side, reference: Side, maps_dir: Option<&Path>) -> Result<Compared, String> {
    let (ft, fr) = (Frame::from_image(test.1), Frame::from_image(reference.1));
    ft.check_comparable(test.0, &fr, reference.0).map_err(|e| e.to_string())?;
    let (mt, mr) = (Masks::from_image(test.2), Masks::from_image(reference.2));
    let lit = lit_objects(scene);
    let halos = Effects::of(scene).halos.len() as u32;
    let (comparison, flip) =
        compare_keeping_flip(&Inputs { test: &ft, reference: &fr, masks: Some((&mt, &mr, halos, &lit)), tolerance: DEFAULT_TOLERANCE, maps_dir })?;
    Ok(Compared { comparison, flip, test: ft, reference: fr, reference_masks: mr })
}

fn lit_objects(scene: &Scene) -> Vec<usize> {
    scene.objects.iter().enumerate().filter(|(_, o)| matches!(scene.materials[o.material].kind, MaterialKind::Lit { .. })).map(|(i, _)| i).collect()
}

/// Writes `img` as PNG: RGB8 (`rgb_only`) or RGBA8.
pub(crate) fn save_png(path: &Path, img: &scene::Image, rgb_only: bool) -> Result<(), String> {
    let r = if rgb_only { scene::output::write_color_png(path, img) } else { scene::output::write_rgba_png(path, img) };
    r.map_err(|e| format!("{}: {e}", path.display()))
}

/// A false-colour picture of a mask frame for the page (the raw masks store small ids that
/// look black): each object id its own colour, halos drawn over it in white-rimmed yellow
/// shades, glass as a blue tint.
pub fn masks_view(masks: &scene::Image) -> scene::Image {
    let palette = |id: u8| -> [u8; 3] {
        if id == 0 {
            return [0, 0, 0];
        }
        let h = (id as u32).wrapping_mul(2_654_435_761);
        [64 + (h >> 24) as u8 / 2, 64 + (h >> 16) as u8 / 2, 64 + (h >> 8) as u8 / 2]
    };
    let mut out = masks.clone();
    for px in out.rgba.chunks_exact_mut(4) {
        let (object, halo, glass) = (px[0], px[1], px[2]);
        let mut c = palette(object);
        if glass != 0 {
            c = [c[0] / 2, c[1] / 2, c[2] / 2 + 100];
        }
        if halo != 0 {
            let k = halo as u32 - 1;
            c = [255, 255 - (k * 30).min(200) as u8, (k * 30).min(255) as u8];
        }
        px[..3].copy_from_slice(&c);
        px[3] = 255;
    }
    out
}

/// Runs one case: renders with both, writes the frames, compares, gates.
fn run_case(scene: &Scene, case: &Case, test: &mut dyn CaseRenderer, reference: &mut dyn CaseRenderer, opts: &ReportOptions) -> CaseResult {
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
    };
    let mut run = |result: &mut CaseResult| -> Result<Comparison, String> {
        let mut s = scene.clone();
        case.overrides(opts.size).apply(&mut s).map_err(|e| e.to_string())?;
        let rel = format!("{}/{}", case.scene, case.name);
        let dir = opts.out.join(&rel);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut frames = vec![];
        for k in 0..2 {
            let r: &mut dyn CaseRenderer = if k == 0 { &mut *test } else { &mut *reference };
            let name = r.name();
            let out = r.render(&s, case.view).map_err(|e| format!("{name}: {e}"))?;
            save_png(&dir.join(format!("{name}.png")), &out.color, true)?;
            save_png(&dir.join(format!("{name}-masks.png")), &out.masks, false)?;
            save_png(&dir.join(format!("{name}-masks-view.png")), &masks_view(&out.masks), true)?;
            result.files.push(format!("{rel}/{name}.png"));
            result.files.push(format!("{rel}/{name}-masks.png"));
            result.files.push(format!("{rel}/{name}-masks-view.png"));
            result.plans.insert(name.into(), out.plan.clone());
            result.seconds.insert(name.into(), out.seconds.into());
            frames.push(out);
        }
        let sides = [0, 1].map(|k| (if k == 0 { test.name() } else { reference.name() }, &frames[k].color, &frames[k].masks));
        let c = compare_rendered(&s, sides[0], sides[1], Some(&dir))?.comparison;
        for name in ["flip.png", "abs.png", "signed.exr"] {
            result.files.push(format!("{rel}/{name}"));
        }
        Ok(c)
    };
    match run(&mut result) {
        Ok(c) => {
            result.failures = check(&bounds, &c);
            result.status = if result.failures.is_empty() { Status::Pass } else { Status::Fail };
            result.comparison = Some(c);
        }
        Err(e) => result.error = Some(e),
    }
    result
}

/// Runs the report: every case of every scene; a scene or case that fails is recorded and the
/// others still run. Writes `index.html` and `report.json` into `opts.out`.
pub fn run(opts: &mut ReportOptions, test: &mut dyn CaseRenderer, reference: &mut dyn CaseRenderer) -> Result<Report, String> {
    let start = Instant::now();
    std::fs::create_dir_all(opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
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
    let mut cases = vec![];
    for (k, (i, case)) in all.iter().enumerate() {
        (opts.progress)(k, all.len(), &case.id());
        cases.push(run_case(&loaded[*i], case, test, reference, opts));
    }
    (opts.progress)(all.len(), all.len(), "done");
    let cost = opts.out.join("cost/index.md");
    let report = Report {
        cases,
        scene_errors,
        size: opts.size,
        seconds: start.elapsed().as_secs_f64(),
        cost_study: cost.exists().then(|| "cost/index.md".to_string()),
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    std::fs::write(opts.out.join("report.json"), json).map_err(|e| format!("report.json: {e}"))?;
    std::fs::write(opts.out.join("index.html"), crate::html::page(&report)).map_err(|e| format!("index.html: {e}"))?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        fn render(&mut self, scene: &Scene, _view: View) -> Result<Rendered, String> {
            if let (Some(f), Some(l)) = (self.fail_on, &scene.lighting) {
                if l.shading == f {
                    return Err(format!("{} refuses {}", self.name, f.name()));
                }
            }
            let [w, h] = scene.size;
            Ok(Rendered {
                color: scene::Image::solid(w, h, [self.value, 0, 0, 255]),
                masks: scene::Image::solid(w, h, [1, 0, 0, 255]),
                plan: serde_json::json!({ "renderer": self.name }),
                seconds: 0.0,
            })
        }
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("verity-report-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn cases_cover_modes_the_scene_uses() {
        let dir = scene::assets_dir().join("scenes");
        let lighting = scene::load(&dir.join("lighting.toml")).unwrap();
        let ids: Vec<_> = cases_of(&lighting).iter().map(Case::id).collect();
        assert_eq!(ids.len(), 18);
        assert!(ids.contains(&"lighting/gouraud-blinn-direct3d".to_string()));
        let stencil = scene::load(&dir.join("stencil.toml")).unwrap();
        assert_eq!(cases_of(&stencil).iter().map(Case::id).collect::<Vec<_>>(), ["stencil/default"]);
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
        let html = std::fs::read_to_string(out.join("index.html")).unwrap();
        let mut refs = 0;
        for part in html.split("src=\"").skip(1).chain(html.split("href=\"").skip(1)) {
            let target = part.split('"').next().unwrap();
            if target.starts_with('#') {
                continue;
            }
            refs += 1;
            assert!(out.join(target).exists(), "the page links {target}, which does not exist");
            assert!(!target.contains("://"), "no external resources: {target}");
        }
        assert!(refs > 13 * 5, "every passing case shows its images ({refs} links)");
        assert!(seen >= 19);
        std::fs::remove_dir_all(&out).ok();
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
    fn view_cases_cover_every_view_and_spot_models() {
        let dir = scene::assets_dir().join("scenes");
        let lighting = scene::load(&dir.join("lighting.toml")).unwrap();
        let ids: Vec<_> = view_cases_of(&lighting).iter().map(Case::id).collect();
        // 11 views, and the 3 spot views again with OpenGL and Direct3D spots.
        assert_eq!(ids.len(), 11 + 6, "{ids:?}");
        assert!(ids.contains(&"lighting/view-spot2-direct3d".to_string()) && ids.contains(&"lighting/view-stencil".to_string()));
        let stencil = scene::load(&dir.join("stencil.toml")).unwrap();
        let names: Vec<_> = view_cases_of(&stencil).into_iter().map(|c| c.name).collect();
        assert_eq!(names, ["view-stencil", "view-depth", "view-normals", "view-ids"], "no lighting views without lit objects");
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
