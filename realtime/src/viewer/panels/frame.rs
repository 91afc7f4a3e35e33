//! The frame part of the panel: which scene is shown, the frame time (smoothed and last),
//! "Save frame", which writes the colour frame and the scene file that renders it again, and
//! the debug view shown (`scene::view`, key V) with its legend.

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
    /// The debug view shown (V: next).
    pub view: scene::View,
    /// What the view's colours mean in this scene (`scene::view::legend`), set by the viewer.
    pub legend: Vec<scene::view::LegendLine>,
}

impl FramePanel {
    /// The widgets.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let Self { scene, size, smoothed_ms, last_ms, save_requested, last_saved, view, legend } = self;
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
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt("view")
                .selected_text(view.name())
                .show_ui(ui, |ui| {
                    for v in scene::View::ALL {
                        ui.selectable_value(view, v, v.name()).on_hover_text(v.describe());
                    }
                })
                .response
                .on_hover_text("V: next view. Debug views draw the same passes and write what they show instead of the colour");
            ui.label("view");
        });
        if *view != scene::View::Color {
            for line in legend.iter() {
                match line.color {
                    // A line about a colour gets a swatch of it.
                    Some([r, g, b]) => {
                        ui.horizontal(|ui| {
                            let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
                            ui.painter().rect_filled(rect, 2.0, egui::Color32::from_rgb(r, g, b));
                            ui.label(format!("{} {}", line.key, line.text).trim_start());
                        });
                    }
                    None => {
                        ui.label(line.text.as_str());
                    }
                }
            }
        }
    }

    /// A script's `set frame.FIELD VALUE`: `view` (a view name).
    pub fn set(&mut self, field: &str, value: &str) -> Result<(), super::fields::SetError> {
        match field {
            "view" => {
                self.view = scene::View::parse(value)?;
                Ok(())
            }
            _ => Err(super::fields::SetError::NoPanelField { panel: "frame", field: field.to_string(), fields: "view" }),
        }
    }
}
