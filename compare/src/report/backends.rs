//! The two renderers as the report and the cost study drive them: the realtime renderer (one
//! wgpu device for the whole run) and the reference (its settings fixed for a report, chosen
//! per setting for the study). The study's backend lives here, beside the report's, so that
//! both time and render the same way through the same crates.

use std::time::Instant;

use scene::Scene;

use crate::report::study::{CostBackend, CostError, Precision};
use crate::report::cases::{CaseRenderer, RenderError, Rendered};

/// The wgpu renderer, headless.
pub struct Realtime {
    renderer: realtime::Renderer,
    /// The mistakes of the catalogue drawn into every frame (`compare mutants`); none: the
    /// contract.
    pub inject: realtime::Mutants,
}

impl Realtime {
    /// Opens the GPU (lavapipe where there is no GPU).
    pub fn new() -> Result<Self, realtime::Error> {
        Ok(Self { renderer: realtime::Renderer::new_headless()?, inject: realtime::Mutants::NONE })
    }

    /// The adapter's name, for the report.
    pub fn adapter(&self) -> String {
        self.renderer.adapter_info().name.clone()
    }
}

impl CaseRenderer for Realtime {
    fn name(&self) -> &'static str {
        "realtime"
    }

    fn render(&mut self, scene: &Scene, view: scene::View) -> Result<Rendered, RenderError> {
        let t = Instant::now();
        let f = self.renderer.capture(scene, &realtime::CaptureOptions { hdr: false, masks: true, msaa: 1, view, inject: self.inject })?;
        let seconds = t.elapsed().as_secs_f64();
        let masks = f.masks.ok_or(RenderError::NoMasks)?;
        let plan = serde_json::to_value(&f.plan)?;
        Ok(Rendered { color: f.color, masks, plan, seconds, highlights: None, envelope: None })
    }
}

/// The Embree reference.
pub struct Reference {
    /// Settings of every render (its `view` and `outputs` are the case's: the view asked
    /// for, and the colour and mask target, all a case compares).
    pub settings: reference::Settings,
    /// Compare against the contract's own level of detail and mip chain alone, without the
    /// envelope of what a driver may choose (`reference::render_envelope`; `--exact-lod`).
    pub exact_lod: bool,
}

impl CaseRenderer for Reference {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn render(&mut self, scene: &Scene, view: scene::View) -> Result<Rendered, RenderError> {
        let t = Instant::now();
        // Debug views are single-sample.
        let spp = if view == scene::View::Color { self.settings.spp } else { 1 };
        // The report reads the colour, the mask target and (for the highlights region of a lit
        // colour frame) the specular term.
        let outputs = if view == scene::View::Color { reference::Outputs::COMPARE } else { reference::Outputs::COLOR_AND_MASKS };
        let settings = reference::Settings { view, spp, outputs, ..self.settings.clone() };
        let f = reference::render(scene, &settings)?;
        let envelope = if self.exact_lod { None } else { reference::render_envelope(scene, &settings)? };
        let highlights = highlights_of(scene, &f);
        let seconds = t.elapsed().as_secs_f64();
        let plan = serde_json::to_value(&f.stats)?;
        Ok(Rendered { color: f.color, masks: f.masks, plan, seconds, highlights, envelope })
    }
}

/// The `highlights` region of reference frame `f` of `scene` (rendered with
/// [`reference::Outputs::specular`]): its specular term thresholded
/// ([`crate::measure::masks::highlights`]). `None` for a scene without lighting or a frame without the
/// specular term (a debug view).
pub fn highlights_of(scene: &Scene, f: &reference::Frame) -> Option<Vec<bool>> {
    let n = f.color.rgba.len() / 4;
    (scene::Effects::of(scene).lighting.is_some() && f.specular.len() == n).then(|| crate::measure::masks::highlights(&f.specular))
}

/// Both real renderers for the cost study ([`crate::report::cost::study_scene`]).
///
/// Realtime: the scene is prepared once per setting, one frame is drawn and thrown away (it
/// compiles the pipelines of that shading model and sample count), then each run is one
/// `capture_prepared` of the colour frame (no masks, no HDR copy), timed as the capture's own
/// render + readback time (submit, wait, copy out, map; not the allocation of its targets).
/// Reference: each run is one whole `reference::render` of the colour frame (scene build, every
/// ray, shading, film; no HDR track, layers or masks, as on the realtime side), timed around the
/// call, on rayon's global pool.
pub struct CostRenderers {
    realtime: Realtime,
}

impl CostRenderers {
    /// Opens the GPU for the realtime side.
    pub fn new() -> Result<Self, realtime::Error> {
        Ok(Self { realtime: Realtime::new()? })
    }

    /// The wgpu adapter's name.
    pub fn adapter(&self) -> String {
        self.realtime.adapter()
    }
}

/// `N` for `spp = N × N`, if `spp` is a perfect square.
fn side(spp: u32) -> Option<u32> {
    let n = (spp as f64).sqrt().round() as u32;
    (n >= 1 && n * n == spp).then_some(n)
}

impl CostBackend for CostRenderers {
    fn realtime(&mut self, scene: &Scene, msaa: u32, runs: usize) -> Result<(scene::Image, Vec<f64>), CostError> {
        let r = &self.realtime.renderer;
        let prepared = r.prepare(scene)?;
        let options = realtime::CaptureOptions { hdr: false, masks: false, msaa, ..Default::default() };
        let mut frame = r.capture_prepared(&prepared, scene, &options)?;
        let mut secs = Vec::with_capacity(runs);
        for _ in 0..runs.max(1) {
            frame = r.capture_prepared(&prepared, scene, &options)?;
            secs.push((frame.timings.render_ms + frame.timings.readback_ms) / 1e3);
        }
        Ok((frame.color, secs))
    }

    fn reference(&mut self, scene: &Scene, spp: u32, precision: Precision, runs: usize) -> Result<(scene::Image, Vec<f64>), CostError> {
        let n = side(spp).ok_or(CostError::NotSquare(spp))?;
        let settings = reference::Settings {
            spp: n,
            precision: match precision {
                Precision::F32 => reference::Precision::F32,
                Precision::F64 => reference::Precision::F64,
            },
            // The study compares colours.
            outputs: reference::Outputs::COLOR,
            ..Default::default()
        };
        let mut last = None;
        let mut secs = Vec::with_capacity(runs);
        for _ in 0..runs.max(1) {
            let t = Instant::now();
            let f = reference::render(scene, &settings)?;
            secs.push(t.elapsed().as_secs_f64());
            last = Some(f.color);
        }
        Ok((last.expect("at least one run"), secs))
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn side_of_perfect_squares_only() {
        assert_eq!([1, 4, 16, 64].map(super::side), [Some(1), Some(2), Some(4), Some(8)]);
        assert_eq!([0, 2, 8].map(super::side), [None, None, None]);
    }
}
