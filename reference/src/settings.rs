//! What a render is asked for: its [`Settings`], the [`Outputs`] to compute besides the colour,
//! and the [`Control`] a caller shares with a render in the background. Kept apart from the
//! renderer so that the public knobs read in one place, without the tracing around them.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

use scene::View;

use crate::Precision;

/// How to render.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// `N` for `N × N` stratified samples per pixel (box filter); 1..=16, default 1.
    pub spp: u32,
    /// `4` for the GPU's 4× MSAA instead: the four standard sample positions
    /// ([`crate::camera::MSAA4_POSITIONS`]) decide visibility (depth, stencil, coverage), each
    /// pixel is shaded once per primitive at its centre, and the samples are averaged (the
    /// resolve). `1` (the default): no MSAA. With `4`, `spp` must be 1.
    pub msaa: u32,
    /// Precision of the lighting equation (default f64).
    pub precision: Precision,
    /// Worker threads (default: rayon's global pool).
    pub threads: Option<usize>,
    /// Show a progress bar on stderr (indicatif; drawn only when stderr is a terminal).
    pub progress: bool,
    /// What the frame shows (`scene::view`; default the colour). Debug views are
    /// single-sample: `spp` must be 1.
    pub view: View,
    /// Cancellation and progress for a render in the background (see [`Control`]).
    pub control: Option<Control>,
    /// Which outputs to compute beyond the colour (default: all of them).
    pub outputs: Outputs,
    /// Mistakes of the catalogue to make instead of the contract (`scene::mutants`; default
    /// none, the contract): what `compare explain` renders to name the mistake behind a wrong
    /// frame.
    pub mistakes: scene::mutants::Mutants,
    /// Which end of the driver's freedom mipmapped lookups take (default the contract's own
    /// choice): what [`crate::render_envelope`] renders the bounds of a frame with.
    pub texture_bound: Bound,
}

/// Which of a frame's outputs to compute besides [`Frame::color`] (always computed). A buffer
/// not asked for is left empty: the frame neither writes nor allocates it. A frame with every
/// output writes 53 bytes per pixel (34 MB at 800×800), the HDR track and the layers 45 of them.
///
/// [`Frame::color`]: crate::Frame::color
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Outputs {
    /// [`Frame::hdr64`], the HDR track (the EXR, the layers' colour).
    ///
    /// [`Frame::hdr64`]: crate::Frame::hdr64
    pub hdr: bool,
    /// [`Frame::depth`], [`Frame::normal`], [`Frame::object_id`] and [`Frame::halo_masks`]
    /// (the layers EXR, [`Frame::write_layers`], also needs `hdr`: it holds the HDR colour).
    ///
    /// [`Frame::depth`]: crate::Frame::depth
    /// [`Frame::normal`]: crate::Frame::normal
    /// [`Frame::object_id`]: crate::Frame::object_id
    /// [`Frame::halo_masks`]: crate::Frame::halo_masks
    /// [`Frame::write_layers`]: crate::Frame::write_layers
    pub layers: bool,
    /// [`Frame::masks`] (what `compare` reads besides the colour).
    ///
    /// [`Frame::masks`]: crate::Frame::masks
    pub masks: bool,
    /// [`Frame::specular`]: the depth owner's specular term × specular map per pixel (what the
    /// `specular` view shows, its brightest channel), from which `compare` takes its
    /// `highlights` region.
    ///
    /// [`Frame::specular`]: crate::Frame::specular
    pub specular: bool,
}

impl Outputs {
    /// Every output.
    pub const ALL: Outputs = Outputs { hdr: true, layers: true, masks: true, specular: true };
    /// The colour alone.
    pub const COLOR: Outputs = Outputs { hdr: false, layers: false, masks: false, specular: false };
    /// The colour and the mask target.
    pub const COLOR_AND_MASKS: Outputs = Outputs { hdr: false, layers: false, masks: true, specular: false };
    /// The colour, the mask target and the specular term (what `compare` uses).
    pub const COMPARE: Outputs = Outputs { hdr: false, layers: false, masks: true, specular: true };
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs::ALL
    }
}

/// Shared between a render and whoever waits for it: a cancel flag, checked before each band
/// (a cancelled [`render`](crate::render()) returns [`crate::Error::Cancelled`]), and the bands done
/// so far.
#[derive(Clone, Debug, Default)]
pub struct Control {
    cancel: Arc<AtomicBool>,
    done: Arc<AtomicU64>,
    total: Arc<AtomicU64>,
}

impl PartialEq for Control {
    /// The same control (not a copy with equal counts).
    fn eq(&self, o: &Self) -> bool {
        Arc::ptr_eq(&self.cancel, &o.cancel)
    }
}

impl Control {
    /// A fresh control: not cancelled, nothing done.
    pub fn new() -> Control {
        Control::default()
    }

    /// Asks the render to stop (it stops before its next band).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether [`Control::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Fraction of the frame's bands done, 0..=1 (0 before the render starts).
    pub fn progress(&self) -> f64 {
        let total = self.total.load(Ordering::Relaxed);
        if total == 0 {
            0.0
        } else {
            self.done.load(Ordering::Relaxed) as f64 / total as f64
        }
    }

    /// A render of `bands` bands starts: nothing done yet.
    pub(crate) fn start(&self, bands: u64) {
        self.done.store(0, Ordering::Relaxed);
        self.total.store(bands, Ordering::Relaxed);
    }

    /// One more band is done.
    pub(crate) fn band_done(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }
}

/// Which end of the driver's freedom a mipmapped lookup takes (`crate::textures::sample_bound`): the contract's
/// own choice, or the lowest or highest value, per colour channel, that a conformant
/// implementation may return there. Lookups without mipmaps are exact in every case: their only
/// freedom, the sub-texel precision of the weights, was measured to stay within the gate's step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum Bound {
    /// The contract's lookup (`crate::textures::sample` at `crate::textures::lod`).
    #[default]
    Contract,
    /// The lowest value per colour channel.
    Low,
    /// The highest value per colour channel.
    High,
}

impl Bound {
    /// `contract`, `low` or `high` (the reference's `--bound`).
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "contract" => Ok(Bound::Contract),
            "low" => Ok(Bound::Low),
            "high" => Ok(Bound::High),
            _ => Err(format!("unknown bound {s:?}: contract, low or high")),
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self { spp: 1, msaa: 1, precision: Precision::F64, threads: None, progress: false, view: View::Color, control: None, outputs: Outputs::ALL, mistakes: scene::mutants::Mutants::NONE, texture_bound: Bound::Contract }
    }
}

impl Settings {
    /// Refuses settings out of range (before anything is built).
    pub(crate) fn validate(&self) -> Result<(), SettingsError> {
        if !(1..=16).contains(&self.spp) {
            return Err(SettingsError::Spp(self.spp));
        }
        if self.msaa != 1 && self.msaa != 4 {
            return Err(SettingsError::Msaa(self.msaa));
        }
        if self.msaa == 4 && self.spp != 1 {
            return Err(SettingsError::MsaaAndSpp(self.spp));
        }
        if self.view != View::Color && (self.spp != 1 || self.msaa != 1) {
            return Err(SettingsError::SingleSampleView { view: self.view, spp: self.spp });
        }
        if self.threads == Some(0) {
            return Err(SettingsError::NoThreads);
        }
        Ok(())
    }
}

/// Settings out of range ([`crate::Error::Settings`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SettingsError {
    /// `spp` outside 1..=16.
    #[error("spp must be 1..=16 (N for N×N samples), got {0}")]
    Spp(u32),
    /// A debug view with supersampling.
    #[error("the {view} view is single-sample (it shows what the pixel centre sees): use spp 1, got {spp}")]
    SingleSampleView {
        /// The view asked for.
        view: View,
        /// The samples per side asked for.
        spp: u32,
    },
    /// `msaa` other than 1 or 4.
    #[error("msaa must be 1 (off) or 4 (the standard 4× pattern), got {0}")]
    Msaa(u32),
    /// MSAA and supersampling at once.
    #[error("msaa 4 takes the GPU's four sample positions: it cannot be combined with spp {0} (use spp 1)")]
    MsaaAndSpp(u32),
    /// `threads` is `Some(0)`.
    #[error("threads must be at least 1")]
    NoThreads,
    /// A contract kept for hypotheses ([`crate::Contract`]) rendered with a debug view or with
    /// mistakes: hypotheses re-render the contract's colour.
    #[error("a contract kept for hypotheses is the colour of the contract: got view {view} and mistakes {mistakes:?}")]
    NotTheContract {
        /// The view asked for.
        view: View,
        /// The mistakes asked for (their names).
        mistakes: String,
    },
    /// A hypothesis asked of a kept contract for a scene other than its own.
    #[error("a contract renders hypotheses of its own scene: got a {}x{} scene (or other objects), the contract's is {}x{}", size[0], size[1], contract[0], contract[1])]
    NotTheContractScene {
        /// The scene's size.
        size: [u32; 2],
        /// The contract's.
        contract: [u32; 2],
    },
}
