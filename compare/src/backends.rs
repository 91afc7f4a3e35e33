//! The two renderers as the report drives them: the realtime renderer (one wgpu device for the
//! whole report) and the reference (its settings fixed for the run).

use std::time::Instant;

use scene::Scene;

use crate::report::{CaseRenderer, Rendered};

/// The wgpu renderer, headless.
pub struct Realtime {
    renderer: realtime::Renderer,
}

impl Realtime {
    /// Opens the GPU (lavapipe where there is no GPU).
    pub fn new() -> Result<Self, String> {
        Ok(Self { renderer: realtime::Renderer::new_headless().map_err(|e| e.to_string())? })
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

    fn render(&mut self, scene: &Scene) -> Result<Rendered, String> {
        let t = Instant::now();
        let f = self.renderer.capture(scene, &realtime::CaptureOptions { hdr: false, masks: true }).map_err(|e| e.to_string())?;
        let seconds = t.elapsed().as_secs_f64();
        let masks = f.masks.ok_or("the realtime renderer returned no masks")?;
        let plan = serde_json::to_value(&f.plan).map_err(|e| e.to_string())?;
        Ok(Rendered { color: f.color, masks, plan, seconds })
    }
}

/// The Embree reference.
pub struct Reference {
    /// Settings of every render.
    pub settings: reference::Settings,
}

impl CaseRenderer for Reference {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn render(&mut self, scene: &Scene) -> Result<Rendered, String> {
        let t = Instant::now();
        let f = reference::render(scene, &self.settings).map_err(|e| e.to_string())?;
        let seconds = t.elapsed().as_secs_f64();
        let plan = serde_json::to_value(&f.stats).map_err(|e| e.to_string())?;
        Ok(Rendered { color: f.color, masks: f.masks, plan, seconds })
    }
}
