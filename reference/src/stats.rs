//! The record of a frame (`--stats STATS.json`): the plan (which Embree scenes were built for
//! which effect, with their triangle counts), the settings, the rays cast per effect, the
//! lighting work, and the seconds per stage. Tests read it to check that a scene's effects, and
//! nothing else, decided the work.

use serde::Serialize;

use scene::{Effects, Shading, SpotModel};

pub use crate::counts::{RayCounts, ShadingCounts};
use crate::geometry::PlannedScene;
use crate::Precision;

/// Everything recorded about one frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stats {
    /// The scene's name.
    pub scene: String,
    /// What was built.
    pub plan: Plan,
    /// How it was rendered.
    pub settings: StatsSettings,
    /// Rays cast per effect.
    pub rays: RayCounts,
    /// Lighting and texture work.
    pub shading: ShadingCounts,
    /// Seconds per stage.
    pub seconds: Seconds,
}

/// The effects of the scene and the geometry built for them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// The effects (`scene::Effects::of`).
    pub effects: Effects,
    /// Every Embree scene built, in pass order.
    pub scenes: Vec<PlannedScene>,
}

impl Plan {
    /// The planned scenes serving `effect`.
    pub fn scenes_for(&self, pass: scene::Pass) -> impl Iterator<Item = &PlannedScene> {
        self.scenes.iter().filter(move |s| s.pass == pass)
    }
}

/// The settings a frame was rendered with.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StatsSettings {
    /// Samples per pixel along each axis (`spp × spp` samples).
    pub spp: u32,
    /// 4 with the 4× MSAA pattern, else 1.
    pub msaa: u32,
    /// Shading precision.
    pub precision: Precision,
    /// Frame size.
    pub size: [u32; 2],
    /// Shading model (`None` without lit objects).
    pub shading: Option<Shading>,
    /// Spot model (`None` without lit objects).
    pub spot: Option<SpotModel>,
    /// Blinn highlights (`None` without lit objects).
    pub blinn: Option<bool>,
    /// Worker threads.
    pub threads: usize,
    /// What the frame shows (`color`, or a debug view).
    pub view: scene::View,
    /// Which outputs were computed besides the colour.
    pub outputs: crate::Outputs,
}

/// Seconds per stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Seconds {
    /// Geometry (f64 meshes, Embree BVHs) and shading caches.
    pub build: f64,
    /// Tracing and shading every pixel (wall clock).
    pub render: f64,
    /// Time spent shading hits (colour from material and lights), summed over threads.
    pub shading: f64,
    /// Writing the outputs (filled in by whoever writes them, e.g. the CLI).
    pub write: f64,
}

