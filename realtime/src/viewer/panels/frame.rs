//! The frame part of the panel: which scene is shown, the frame time (smoothed and last) and
//! "Save frame", which writes the colour frame and the scene file that renders it again.

/// Scene name, frame times and the save button.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FramePanel {
    /// The scene shown, with its position in the T cycle.
    pub scene: String,
    /// Render size in pixels.
    pub size: [u32; 2],
    /// Frame time, exponentially smoothed (ms).
    pub smoothed_ms: f64,
    /// The last frame's time (ms).
    pub last_ms: f64,
    /// Set by the button; the viewer saves the next frame and clears it.
    pub save_requested: bool,
    /// What the last save wrote (or why it failed).
    pub last_saved: Option<String>,
}

impl FramePanel {
    /// The widgets.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let Self { scene, size, smoothed_ms, last_ms, save_requested, last_saved } = self;
        ui.label(format!("{scene}  ({}×{})", size[0], size[1])).on_hover_text("T: next scene (each keeps its camera and panel values)");
        ui.label(format!("frame {smoothed_ms:.2} ms (smoothed), last {last_ms:.2} ms"))
            .on_hover_text("Time per full frame: scene render, blit, panel and present");
        ui.horizontal(|ui| {
            if ui.button("Save frame").on_hover_text("Write frame-N.png and frame-N.toml: `reference render frame-N.toml` renders the same view").clicked() {
                *save_requested = true;
            }
            if let Some(s) = last_saved {
                ui.label(s.as_str());
            }
        });
    }
}
