//! Panels another crate adds to the viewer without the `realtime` crate depending on it:
//! `compare view` adds the reference (Embree) this way, so that `realtime` never links Embree.
//!
//! An [`Extension`] sees each frame's scene and debug view (and the viewer's renderer), draws
//! its own panel window, may show an image instead of the realtime frame (key R cycles what it
//! shows), reads the frame pixel under the mouse, takes script `set NAME.FIELD VALUE` lines for
//! its own name, and tells scripts (`idle`) whether it still has background work.

use scene::{Image, Scene, View};

use super::panels::SetError;
use crate::Renderer;

/// A panel added to the viewer (see the module docs).
pub trait Extension {
    /// The panel's title, and the prefix of its script fields (`reference` for
    /// `set reference.FIELD VALUE`).
    fn name(&self) -> &str;

    /// Called once per frame, after the panel values were written into the scene and before the
    /// frame is drawn: `scene` is what this frame draws (its size is the frame's), `view` the
    /// debug view it shows. Must return quickly: long work belongs on another thread.
    fn update(&mut self, renderer: &Renderer, scene: &Scene, view: View);

    /// The panel's widgets (in a window of its own).
    fn ui(&mut self, ui: &mut egui::Ui);

    /// What to show instead of the realtime frame: an RGBA8 image and a number that changes
    /// whenever the image does (the viewer uploads it only then). `None`, or an image of
    /// another size than the frame's: the realtime frame.
    fn display(&self) -> Option<(u64, &Image)>;

    /// Key R: show the next of its displays.
    fn next_display(&mut self);

    /// The frame pixel under the mouse (`None`: not over the frame, or over a panel).
    fn pointer(&mut self, pixel: Option<[u32; 2]>);

    /// A script's `set NAME.FIELD VALUE` (`field` without the prefix); an error of the
    /// extension's own goes in [`SetError::Other`].
    fn set(&mut self, field: &str, value: &str) -> Result<(), SetError>;

    /// Whether background work is running (a script's `idle` waits until it is not).
    fn busy(&self) -> bool;
}
