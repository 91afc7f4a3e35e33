//! The record of a frame (`--stats STATS.json`): the plan (which Embree scenes were built for
//! which effect, with their triangle counts), the settings, the rays cast per effect, the
//! lighting work, and the seconds per stage. Tests read it to check that a scene's effects, and
//! nothing else, decided the work.

use serde::Serialize;

use scene::{Effects, Shading, SpotModel};

use crate::geometry::PlannedScene;
use crate::shading::ShadingCounts;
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

/// Rays (and ray-like plane intersections) cast, per effect.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RayCounts {
    /// Camera rays into the opaque scene (pass 1 and light markers).
    pub primary: u64,
    /// Re-cast camera rays that skip light markers, to find the pass-1 hit behind one.
    pub marker_recast: u64,
    /// Camera rays into halo objects' scenes (pass 2).
    pub halo_objects: u64,
    /// Camera rays into the glass scene (pass 3).
    pub glass: u64,
    /// Camera rays into inflated halo meshes (pass 4).
    pub halos: u64,
    /// Neighbour-pixel rays intersected with a triangle's plane for texture derivatives.
    pub texture_derivative: u64,
    /// Of the camera rays above, those read from the contract's log instead of cast (a
    /// hypothesis rendered from a kept contract, `crate::Contract`).
    pub replayed: u64,
}

impl std::ops::Add for RayCounts {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            primary: self.primary + o.primary,
            marker_recast: self.marker_recast + o.marker_recast,
            halo_objects: self.halo_objects + o.halo_objects,
            glass: self.glass + o.glass,
            halos: self.halos + o.halos,
            texture_derivative: self.texture_derivative + o.texture_derivative,
            replayed: self.replayed + o.replayed,
        }
    }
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

/// What one band of rows adds to the stats (summed over the bands when the frame is done).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct BandStats {
    pub(crate) rays: RayCounts,
    pub(crate) shading: ShadingCounts,
    pub(crate) shading_time: std::time::Duration,
}

impl std::ops::Add for BandStats {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { rays: self.rays + o.rays, shading: self.shading + o.shading, shading_time: self.shading_time + o.shading_time }
    }
}
