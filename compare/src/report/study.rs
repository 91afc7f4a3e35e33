//! What the cost study measures (`compare cost`): the settings of one measurement (precision,
//! supersampling, tessellation), the grid of them per scene, the renderers it drives and the
//! rows it records, below both the study's run ([`crate::report::cost`]) and its chart
//! ([`crate::report::chart`]).

use serde::{Deserialize, Serialize};

use scene::{Scene, Shading};

/// Reference precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// f32 shading.
    F32,
    /// f64 shading.
    F64,
}

/// One setting of the grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "renderer", rename_all = "lowercase")]
pub enum Setting {
    /// The wgpu renderer.
    Realtime {
        /// Shading model (None: the scene is unlit).
        shading: Option<Shading>,
        /// MSAA sample count.
        msaa: u32,
        /// Sphere segments of the lit model (None: not a sphere scene).
        tessellation: Option<u32>,
    },
    /// The Embree reference.
    Reference {
        /// Samples per pixel (N² for N×N).
        spp: u32,
        /// Precision.
        precision: Precision,
        /// Sphere segments of the lit model.
        tessellation: Option<u32>,
    },
}

impl Setting {
    /// Short label for tables and the chart.
    pub fn label(&self) -> String {
        match self {
            Setting::Realtime { shading, msaa, tessellation } => {
                let mut s = format!("rt {}", shading.map_or("unlit", |m| m.name()));
                if let Some(t) = tessellation {
                    s += &format!(" s{t}");
                }
                s + &format!(" msaa{msaa}")
            }
            Setting::Reference { spp, precision, tessellation } => {
                let mut s = format!("ref {spp}spp {precision:?}").to_lowercase();
                if let Some(t) = tessellation {
                    s += &format!(" s{t}");
                }
                s
            }
        }
    }
}

/// Why a scene's cost study stops.
#[derive(Debug, thiserror::Error)]
pub enum CostError {
    /// The grid names no reference sample count.
    #[error("the grid has no reference samples")]
    NoSamples,
    /// A setting's shading does not apply to the scene.
    #[error(transparent)]
    Overrides(#[from] scene::overrides::OverrideError),
    /// The realtime renderer failed.
    #[error(transparent)]
    Realtime(#[from] realtime::Error),
    /// The reference failed.
    #[error(transparent)]
    Reference(#[from] reference::Error),
    /// A sample count the reference cannot lay out as an N×N grid.
    #[error("{0} samples per pixel is not N×N")]
    NotSquare(u32),
}

/// Renders a setting `runs` times: the last frame and each run's seconds.
pub trait CostBackend {
    /// The realtime renderer at `msaa` samples.
    fn realtime(&mut self, scene: &Scene, msaa: u32, runs: usize) -> Result<(scene::Image, Vec<f64>), CostError>;
    /// The reference at `spp` samples per pixel.
    fn reference(&mut self, scene: &Scene, spp: u32, precision: Precision, runs: usize) -> Result<(scene::Image, Vec<f64>), CostError>;
}

/// The grid of one scene.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Realtime shading models (ignored for unlit scenes).
    pub shadings: Vec<Shading>,
    /// MSAA counts.
    pub msaa: Vec<u32>,
    /// Sphere segments (for scenes whose lit model is a sphere).
    pub tessellation: Vec<u32>,
    /// Reference samples per pixel (perfect squares).
    pub spp: Vec<u32>,
    /// Reference precisions.
    pub precisions: Vec<Precision>,
    /// Repeated runs per setting.
    pub runs: usize,
    /// Render size.
    pub size: [u32; 2],
}

impl Grid {
    /// The full study: Flat/Gouraud/Phong × MSAA 1, 4 × 8..128 segments; reference 1, 4, 16, 64
    /// spp × f32, f64; 800×800; 5 runs.
    pub fn full() -> Self {
        Self {
            shadings: Shading::ALL.to_vec(),
            msaa: vec![1, 4],
            tessellation: vec![8, 16, 32, 64, 128],
            spp: vec![1, 4, 16, 64],
            precisions: vec![Precision::F32, Precision::F64],
            runs: 5,
            size: [800, 800],
        }
    }

    /// A small grid for CI: fewer tessellations and samples, 256×256, 3 runs.
    pub fn quick() -> Self {
        Self { tessellation: vec![8, 32], spp: vec![1, 4, 16], runs: 3, size: [256, 256], ..Self::full() }
    }
}

/// One measured row.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Row {
    /// Scene name.
    pub scene: String,
    /// The setting.
    pub setting: Setting,
    /// Label.
    pub label: String,
    /// Median seconds per frame.
    pub median_ms: f64,
    /// Fastest run.
    pub min_ms: f64,
    /// Slowest run.
    pub max_ms: f64,
    /// FLIP mean against the scene's best reference.
    pub flip_mean: f64,
    /// RMSE against it.
    pub rmse: f64,
    /// On the Pareto front (no other row is both faster and more accurate).
    pub pareto: bool,
}

/// The study's result for one scene.
#[derive(Clone, Debug, Serialize)]
pub struct SceneStudy {
    /// Scene name.
    pub scene: String,
    /// What the error is measured against.
    pub best: String,
    /// Rows.
    pub rows: Vec<Row>,
    /// Chart files, relative to the study folder.
    pub charts: Vec<String>,
    /// The written reading.
    pub reading: Vec<String>,
}
