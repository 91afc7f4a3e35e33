//! One light of the lighting scene: its ambient, diffuse and specular colours, position and
//! orientation, as in the original's panel.

use scene::Light;

use super::fields::{color_ui, parse_color, parse_numbers, vec3_ui, SetError, ANY};

/// One light's values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightPanel {
    /// The light's name (`red`, `green`, `blue`): the header and the script name.
    pub name: String,
    /// Ambient colour.
    pub ambient: [f64; 3],
    /// Diffuse colour (also its marker's colour).
    pub diffuse: [f64; 3],
    /// Specular colour.
    pub specular: [f64; 3],
    /// World position.
    pub position: [f64; 3],
    /// Orientation `[a, b]` in degrees: the spot direction is `Ry(b)·Rx(a)·(0, −1, 0)`.
    pub orientation: [f64; 2],
}

impl LightPanel {
    /// The panel showing `light`.
    pub fn of(light: &Light) -> Self {
        Self {
            name: light.name.clone(),
            ambient: light.ambient,
            diffuse: light.diffuse,
            specular: light.specular,
            position: light.position,
            orientation: light.orientation,
        }
    }

    /// Writes the values this panel shows into `light`.
    pub fn write(&self, light: &mut Light) {
        light.ambient = self.ambient;
        light.diffuse = self.diffuse;
        light.specular = self.specular;
        light.position = self.position;
        light.orientation = self.orientation;
    }

    /// The widgets.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let Self { name, ambient, diffuse, specular, position, orientation } = self;
        egui::CollapsingHeader::new(format!("Light {name}")).id_salt(("light", name.as_str())).show(ui, |ui| {
            color_ui(ui, "ambient", ambient, "This light's ambient colour (scaled by its spot factor)");
            color_ui(ui, "diffuse", diffuse, "This light's diffuse colour; also the colour of its marker");
            color_ui(ui, "specular", specular, "This light's specular colour");
            vec3_ui(ui, "position", position, 0.02, "World position of the light (and of its marker)");
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut orientation[0]).speed(0.5).max_decimals(2).prefix("a ").suffix("°"))
                    .on_hover_text("Rotation about X (degrees) applied to (0, −1, 0)");
                ui.add(egui::DragValue::new(&mut orientation[1]).speed(0.5).max_decimals(2).prefix("b ").suffix("°"))
                    .on_hover_text("Then rotation about Y (degrees): the spot direction");
                ui.label("orientation");
            });
        });
    }

    /// Sets a field by its script name.
    pub fn set(&mut self, field: &str, value: &str) -> Result<(), SetError> {
        match field {
            "ambient" => self.ambient = parse_color(value)?,
            "diffuse" => self.diffuse = parse_color(value)?,
            "specular" => self.specular = parse_color(value)?,
            "position" => self.position = parse_numbers::<3>(value, ANY)?,
            "orientation" => self.orientation = parse_numbers::<2>(value, ANY)?,
            _ => return Err(SetError::NoField { field: field.to_string(), fields: "ambient, diffuse, specular, position, orientation" }),
        }
        Ok(())
    }
}
