//! `compare view [SCENE]`: the realtime viewer with a "reference" panel. The panel renders the
//! frame the viewer shows (same scene state, size and debug view) with the Embree reference on a
//! background thread, with progress; a change of camera or parameter cancels the render and
//! starts the next one once the scene holds still for a frame. When it is done the panel
//! compares the two frames as `compare images` does (the same [`compare()`](crate::measure::images::compare) call, metrics
//! table, FLIP and error maps) and can show, instead of the realtime frame, the reference, the
//! FLIP map or the error heat map (key R cycles them); the pixel under the mouse reads out both
//! colours, the error and the reference's object, halo and glass ids there.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Instant;

use realtime::viewer::panels::SetError;
use realtime::viewer::Extension;
use scene::{Image, Scene, View};

use crate::explain::{ExplainError, Explanation};
use crate::measure::images::Comparison;
use crate::measure::maps;
use crate::measure::masks::Masks;
use crate::report::compare_rendered;
use crate::report::compared::save_png;

/// What the viewer shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Display {
    /// The realtime frame (the viewer's own).
    Realtime,
    /// The reference frame.
    Reference,
    /// The FLIP map (magma), as `compare images` writes `flip.png`.
    Flip,
    /// The largest channel error as a heat map, as `compare images` writes `abs.png`.
    Error,
}

impl Display {
    const ALL: [Display; 4] = [Display::Realtime, Display::Reference, Display::Flip, Display::Error];

    /// Its name in the panel and in scripts (`set reference.display flip`).
    pub fn name(self) -> &'static str {
        match self {
            Display::Realtime => "realtime",
            Display::Reference => "reference",
            Display::Flip => "flip",
            Display::Error => "error",
        }
    }

    fn parse(s: &str) -> Result<Display, UnknownDisplay> {
        Display::ALL.into_iter().find(|d| d.name() == s.trim()).ok_or_else(|| UnknownDisplay(s.to_string()))
    }
}

/// A `reference.display` value that is no display (the value as written).
#[derive(Debug, thiserror::Error)]
#[error("unknown display {0:?}: realtime, reference, flip, error")]
pub struct UnknownDisplay(pub String);

/// Why a background comparison has no result.
#[derive(Debug, thiserror::Error)]
enum JobError {
    #[error(transparent)]
    Reference(#[from] reference::Error),
    #[error(transparent)]
    Compared(#[from] crate::report::ComparedError),
}

/// Why `reference.export` writes nothing.
#[derive(Debug, thiserror::Error)]
enum ExportError {
    #[error("nothing to export: the reference of the current view is not done (use idle first)")]
    NotDone,
    #[error("{}: {source}", .dir.display())]
    Dir { dir: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Png(#[from] crate::report::PngWriteError),
}

/// A finished comparison of one scene state.
struct Done {
    key: String,
    realtime: Image,
    reference: Image,
    flip: Image,
    error: Image,
    flip_values: Vec<f32>,
    masks: Masks,
    comparison: Comparison,
    object_names: Vec<String>,
    reference_seconds: f64,
}

/// A render in flight.
struct Job {
    key: String,
    control: reference::Control,
    handle: JoinHandle<Result<Done, JobError>>,
    started: Instant,
}

/// The panel (see the module docs).
pub struct ReferencePanel {
    /// Render whenever the scene state changes (else only on "Render now").
    auto: bool,
    render_now: bool,
    display: Display,
    pointer: Option<[u32; 2]>,
    /// The scene state of the last update, and for how many updates it has held.
    seen: Option<String>,
    held_for: u32,
    job: Option<Job>,
    done: Option<Arc<Done>>,
    /// The display image and its number (changes whenever the image does).
    shown: Option<(u64, Image)>,
    number: u64,
    /// Whether the last update's state is the one `done` compared.
    current: bool,
    message: Option<String>,
    export: Option<PathBuf>,
    /// The state whose render failed (not tried again until the state changes).
    failed: Option<String>,
    /// "Explain" asked for the current frame.
    explain_now: bool,
    /// `compare explain` of a state's realtime frame, in flight.
    explaining: Option<(String, JoinHandle<Result<Explanation, ExplainError>>)>,
    /// The last explanation, and the state it explains.
    explanation: Option<(String, Explanation)>,
}

impl Default for ReferencePanel {
    fn default() -> Self {
        ReferencePanel {
            auto: true,
            render_now: false,
            display: Display::Realtime,
            pointer: None,
            seen: None,
            held_for: 0,
            job: None,
            done: None,
            shown: None,
            number: 0,
            current: false,
            message: None,
            export: None,
            failed: None,
            explain_now: false,
            explaining: None,
            explanation: None,
        }
    }
}

/// What identifies the frame the viewer draws: the scene as a file (camera, lights, every panel
/// value), its size and the view.
fn state_key(scene: &Scene, view: View) -> String {
    // A scene that cannot be written as a file (built in code) is told apart by everything the
    // panels and the camera change.
    let text = scene::file::to_toml(scene).unwrap_or_else(|_| format!("{:?}\n{:?}\n{:?}", scene.camera, scene.lighting, scene.objects));
    format!("{text}\n# {}x{} view {view}", scene.size[0], scene.size[1])
}

fn rgba(w: u32, h: u32, rgb: &[u8]) -> Image {
    Image { width: w, height: h, rgba: rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect() }
}

/// Renders `scene` with the reference and compares the realtime frame with it.
fn run_job(key: String, scene: Scene, view: View, realtime: Image, realtime_masks: Image, control: reference::Control) -> Result<Done, JobError> {
    let t = Instant::now();
    // One core is left to the viewer, so that it keeps drawing while the reference renders.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().saturating_sub(1).max(1));
    // The comparison reads the colour, the mask target and (for the colour view) the specular
    // term, as the report's does.
    let outputs = if view == View::Color { reference::Outputs::COMPARE } else { reference::Outputs::COLOR_AND_MASKS };
    let settings = reference::Settings { view, control: Some(control), threads: Some(threads), outputs, ..Default::default() };
    let frame = reference::render(&scene, &settings)?;
    let envelope = reference::render_envelope(&scene, &settings)?;
    let reference_seconds = t.elapsed().as_secs_f64();
    let highlights = crate::report::backends::highlights_of(&scene, &frame);
    let c = compare_rendered(&scene, ("realtime", &realtime, &realtime_masks), ("reference", &frame.color, &frame.masks), highlights.as_deref(), envelope.as_ref(), None)?;
    let (w, h) = (c.test.width, c.test.height);
    Ok(Done {
        key,
        flip: rgba(w, h, &c.flip.magma_rgb8()),
        error: rgba(w, h, &maps::abs_heat_rgb8(&c.test, &c.reference)),
        flip_values: c.flip.values,
        realtime,
        masks: c.reference_masks,
        reference: frame.color,
        comparison: c.comparison,
        object_names: scene.objects.iter().map(|o| o.name.clone()).collect(),
        reference_seconds,
    })
}

impl ReferencePanel {
    /// A panel that renders on every change and shows the realtime frame.
    pub fn new() -> ReferencePanel {
        ReferencePanel::default()
    }

    fn refresh_shown(&mut self) {
        let image = match (&self.done, self.display) {
            (Some(d), Display::Reference) if self.current => Some(d.reference.clone()),
            (Some(d), Display::Flip) if self.current => Some(d.flip.clone()),
            (Some(d), Display::Error) if self.current => Some(d.error.clone()),
            _ => None,
        };
        self.number += 1;
        self.shown = image.map(|i| (self.number, i));
    }

    fn finish_job(&mut self) {
        let Some(job) = self.job.take_if(|j| j.handle.is_finished()) else { return };
        match job.handle.join() {
            Ok(Ok(done)) => {
                self.message = Some(format!("reference {:.2} s, compared", done.reference_seconds));
                self.done = Some(Arc::new(done));
            }
            Ok(Err(JobError::Reference(reference::Error::Cancelled))) => self.message = Some("cancelled: the view changed".into()),
            Ok(Err(e)) => {
                self.message = Some(format!("failed: {e}"));
                self.failed = Some(job.key);
            }
            Err(_) => {
                self.message = Some("failed: the render thread panicked".into());
                self.failed = Some(job.key);
            }
        }
    }

    /// Starts "Explain" on the current realtime frame (colour view, reference done), and
    /// collects the explanation when its thread is done.
    fn update_explain(&mut self, scene: &Scene, view: View) {
        if let Some((key, handle)) = self.explaining.take_if(|(_, h)| h.is_finished()) {
            match handle.join() {
                Ok(Ok(e)) => self.explanation = Some((key, e)),
                Ok(Err(e)) => self.message = Some(format!("explain failed: {e}")),
                Err(_) => self.message = Some("explain failed: its thread panicked".into()),
            }
        }
        if !self.explain_now {
            return;
        }
        if view != View::Color {
            self.explain_now = false;
            self.message = Some(format!("explain: the colour view only (this is the {view} view)"));
            return;
        }
        // Asked before the reference of this view is done: it starts once it is.
        let Some(d) = self.done.clone().filter(|_| self.current && self.explaining.is_none()) else { return };
        self.explain_now = false;
        let (key, scene) = (d.key.clone(), scene.clone());
        self.explaining = Some((
            key,
            std::thread::spawn(move || {
                let frame = crate::measure::frame::Frame::from_image(&d.realtime);
                let label = PathBuf::from("the realtime frame");
                crate::explain::explain_frame(&frame, &mut crate::explain::ExplainOptions { frame: &label, scene: &scene, thresholds: None, msaa: 1, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: true, screen: None, leave_out: &[] })
            }),
        ));
    }

    /// The explanation of the current view, if one is done.
    pub fn explanation(&self) -> Option<&Explanation> {
        self.explanation.as_ref().filter(|(k, _)| self.current && self.done.as_ref().is_some_and(|d| &d.key == k)).map(|(_, e)| e)
    }

    fn explain_ui(&mut self, ui: &mut egui::Ui) {
        ui.separator();
        let can = self.current && self.explaining.is_none();
        let hint = "Which mistake of the catalogue, or which number of the scene off, explains the realtime frame: the reference renders the contract and each mistake that applies, and fits the numbers the scene calls for, best match first (compare explain)";
        ui.horizontal(|ui| {
            if ui.add_enabled(can, egui::Button::new("Explain")).on_hover_text(hint).clicked() {
                self.explain_now = true;
            }
            if self.explaining.is_some() {
                ui.spinner();
                ui.label("explaining…");
            }
        });
        if let Some(e) = self.explanation() {
            ui.label(egui::RichText::new(e.sentence()).strong());
            for entry in &e.entries {
                ui.label(format!("{}: {}", entry.name, entry.what)).on_hover_text(entry.breaks);
            }
            for f in e.closest_fits() {
                ui.label(format!("{} ≈ {} (the scene says {})", f.parameter, f.value_text(), f.scene_text())).on_hover_text(f.sentence());
            }
            if e.closest_fits().is_empty() && !e.fits_searched.is_empty() {
                ui.label("no number fits beyond the noise floor").on_hover_text(e.fits_searched.iter().map(|s| s.summary()).collect::<Vec<_>>().join("\n"));
            }
            egui::Grid::new("explain").striped(true).show(ui, |ui| {
                ui.label("hypothesis");
                ui.label("gate");
                ui.label("FLIP");
                ui.label("interior");
                ui.end_row();
                for row in e.rows.iter().take(5) {
                    let h = e.hypothesis_of(row);
                    ui.label(e.row_label(row)).on_hover_text(row.hypotheses.join(", "));
                    ui.label(if h.passes { "pass" } else { "fail" }).on_hover_text(h.failures.join("\n"));
                    ui.label(format!("{:.5}", h.flip_mean));
                    ui.label(format!("{:.2} %", h.interior_within_tolerance * 100.0));
                    ui.end_row();
                }
            });
        }
    }

    fn write_export(&self, dir: &Path) -> Result<(), ExportError> {
        let d = self.done.as_ref().filter(|_| self.current).ok_or(ExportError::NotDone)?;
        std::fs::create_dir_all(dir).map_err(|source| ExportError::Dir { dir: dir.to_path_buf(), source })?;
        for (name, img) in [("realtime.png", &d.realtime), ("reference.png", &d.reference), ("flip.png", &d.flip), ("abs.png", &d.error)] {
            save_png(&dir.join(name), img, true)?;
        }
        Ok(())
    }

    fn metrics_ui(ui: &mut egui::Ui, c: &Comparison) {
        egui::Grid::new("reference metrics").striped(true).show(ui, |ui| {
            for h in ["region", "pixels", "FLIP", "MAE", "PSNR", "over"] {
                ui.label(egui::RichText::new(h).strong());
            }
            ui.end_row();
            for r in &c.regions {
                ui.label(&r.region);
                ui.label(r.metrics.pixels.to_string());
                ui.label(format!("{:.5}", r.flip.mean));
                ui.label(format!("{:.6}", r.metrics.mean_abs));
                ui.label(r.metrics.psnr.map_or("inf".into(), |p| format!("{p:.1}")));
                ui.label(format!("{:.3} %", 100.0 * r.metrics.over_tolerance));
                ui.end_row();
            }
        });
        for h in &c.halos {
            ui.label(format!("halo bit {}: IoU {:.4}", h.bit, h.iou));
        }
    }

    fn readout_ui(ui: &mut egui::Ui, d: &Done, [x, y]: [u32; 2]) {
        let w = d.realtime.width;
        if x >= w || y >= d.realtime.height {
            return;
        }
        let i = (y * w + x) as usize;
        let (a, b) = (&d.realtime.rgba[4 * i..4 * i + 3], &d.reference.rgba[4 * i..4 * i + 3]);
        let err = a.iter().zip(b).map(|(p, q)| (*p as i32 - *q as i32).abs()).max().unwrap_or(0);
        ui.label(format!("pixel ({x}, {y})"));
        ui.label(format!("realtime  {:3} {:3} {:3}", a[0], a[1], a[2]));
        ui.label(format!("reference {:3} {:3} {:3}", b[0], b[1], b[2]));
        ui.label(format!("error {err} steps, FLIP {:.4}", d.flip_values[i]));
        let name = |id: u8| if id == 0 { "none".to_string() } else { d.object_names.get(id as usize - 1).cloned().unwrap_or_else(|| format!("object {}", id - 1)) };
        ui.label(format!("object {} · halo {} · glass {}", name(d.masks.object[i]), match d.masks.halo[i] {
            0 => "none".to_string(),
            k => format!("bit {}", k - 1),
        }, name(d.masks.glass[i])));
    }
}

impl Extension for ReferencePanel {
    fn name(&self) -> &str {
        "reference"
    }

    fn update(&mut self, renderer: &realtime::Renderer, scene: &Scene, view: View) {
        let had = self.done.as_ref().map(|d| d.key.clone());
        let was_current = self.current;
        self.finish_job();
        let key = state_key(scene, view);
        self.current = self.done.as_ref().is_some_and(|d| d.key == key);
        if self.seen.as_deref() == Some(&key) {
            self.held_for += 1;
        } else {
            self.seen = Some(key.clone());
            self.held_for = 0;
        }
        // A render of another state is of no use any more.
        if let Some(job) = self.job.as_ref().filter(|j| j.key != key) {
            job.control.cancel();
        }
        if self.auto || self.current {
            // "Render now" is for manual mode, and moot when the view is done already.
            self.render_now = false;
        }
        // An explicit "Render now" also retries a state whose render failed.
        let wanted = !self.current && ((self.auto && self.failed.as_ref() != Some(&key)) || self.render_now);
        // Start once the scene held still for a frame (walking restarts nothing every frame).
        if wanted && self.job.is_none() && (self.held_for >= 1 || !self.auto) {
            self.render_now = false;
            let options = realtime::CaptureOptions { masks: true, view, ..Default::default() };
            match renderer.capture(scene, &options) {
                Ok(f) => {
                    let control = reference::Control::new();
                    let (k, s, c) = (key.clone(), scene.clone(), control.clone());
                    let masks = f.masks.unwrap_or_else(|| Image::solid(scene.size[0], scene.size[1], [0, 0, 0, 255]));
                    let handle = std::thread::spawn(move || run_job(k, s, view, f.color, masks, c));
                    self.job = Some(Job { key, control, handle, started: Instant::now() });
                }
                Err(e) => {
                    self.message = Some(format!("realtime capture failed: {e}"));
                    self.failed = Some(key);
                }
            }
        }
        if self.done.as_ref().map(|d| d.key.clone()) != had || self.current != was_current {
            self.refresh_shown();
        }
        if let Some(dir) = self.export.take() {
            if let Err(e) = self.write_export(&dir) {
                self.message = Some(e.to_string());
            }
        }
        self.update_explain(scene, view);
    }

    fn ui(&mut self, ui: &mut egui::Ui) {
        ui.checkbox(&mut self.auto, "render on every change").on_hover_text("Render the reference whenever the camera or a parameter changes (cancelling a render in flight)");
        if !self.auto && ui.button("Render now").clicked() {
            self.render_now = true;
        }
        match &self.job {
            Some(job) => {
                let p = job.control.progress() as f32;
                ui.add(egui::ProgressBar::new(p).show_percentage().text(format!("rendering {:.0} % ({:.1} s)", 100.0 * p, job.started.elapsed().as_secs_f64())));
            }
            None if self.current => {
                ui.label("up to date with the view");
            }
            None => {
                ui.label(if self.auto { "waiting for the view to hold still" } else { "out of date: Render now" });
            }
        }
        if let Some(m) = &self.message {
            ui.label(m.as_str());
        }
        let before = self.display;
        ui.horizontal(|ui| {
            for d in Display::ALL {
                ui.selectable_value(&mut self.display, d, d.name()).on_hover_text("R: next");
            }
        });
        if self.display != before {
            self.refresh_shown();
        }
        if self.display != Display::Realtime && !self.current {
            ui.label("showing the realtime frame until the reference of this view is done");
        }
        if let Some(d) = self.done.clone().filter(|_| self.current) {
            ui.separator();
            Self::metrics_ui(ui, &d.comparison);
            if let Some(p) = self.pointer {
                ui.separator();
                Self::readout_ui(ui, &d, p);
            }
        }
        self.explain_ui(ui);
    }

    fn display(&self) -> Option<(u64, &Image)> {
        self.shown.as_ref().map(|(n, i)| (*n, i))
    }

    fn next_display(&mut self) {
        let i = Display::ALL.iter().position(|d| *d == self.display).unwrap_or(0);
        self.display = Display::ALL[(i + 1) % Display::ALL.len()];
        self.refresh_shown();
    }

    fn pointer(&mut self, pixel: Option<[u32; 2]>) {
        self.pointer = pixel;
    }

    fn set(&mut self, field: &str, value: &str) -> Result<(), SetError> {
        match field {
            "display" => {
                self.display = Display::parse(value).map_err(|e| SetError::Other(Box::new(e)))?;
                self.refresh_shown();
            }
            "auto" => self.auto = realtime::viewer::panels::parse_bool(value)?,
            "render" => self.render_now = true,
            "export" => self.export = Some(PathBuf::from(value.trim())),
            "explain" => self.explain_now = true,
            _ => return Err(SetError::NoPanelField { panel: "reference", field: field.to_string(), fields: "display, auto, render, export, explain" }),
        }
        Ok(())
    }

    fn busy(&self) -> bool {
        // Also busy while a render is wanted but not started yet (the scene must hold still).
        self.job.is_some() || self.render_now || (self.auto && !self.current && self.failed != self.seen) || self.explain_now || self.explaining.is_some()
    }
}

#[cfg(test)]
mod explain_tests {
    use super::*;

    /// "Explain" on the panel explains the realtime frame of the current view: asked before the
    /// reference is done, it waits for it, and a clean frame is explained by the contract.
    #[test]
    fn explain_button_explains_the_current_frame() {
        let renderer = realtime::Renderer::new_headless().unwrap();
        let mut scene = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).unwrap();
        scene::Overrides { size: Some([200, 200]), ..Default::default() }.apply(&mut scene).unwrap();
        let mut panel = ReferencePanel::new();
        panel.set("explain", "").unwrap();
        let start = Instant::now();
        while panel.busy() {
            panel.update(&renderer, &scene, View::Color);
            assert!(start.elapsed().as_secs() < 120, "explain did not finish");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let e = panel.explanation().expect("an explanation of the current view");
        assert_eq!(e.closest, "contract");
        assert!(e.hypotheses.len() > 5, "the lighting scene's mistakes were tried");
        // Another view of the scene: the explanation is not of it.
        let mut moved = scene.clone();
        moved.size = [160, 160];
        panel.update(&renderer, &moved, View::Color);
        assert!(panel.explanation().is_none());
    }
}
