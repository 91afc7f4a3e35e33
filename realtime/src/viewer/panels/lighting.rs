//! The lighting part of the panel: the original's model, material, shading and spotlight
//! controls, plus lightmaps on/off. Shown only for scenes with a lighting block.

use scene::{Lighting, Shading, SpotModel};

use super::fields::{color_ui, parse_bool, parse_color, parse_number, SetError};

/// The lit model's mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Model {
    /// The mesh the scene file gives (when it is none of the three below).
    File,
    /// A UV sphere, 32 × 16 (`scene::primitives::uv_sphere`).
    #[default]
    Sphere,
    /// A cube (`scene::primitives::cube`).
    Cube,
    /// Suzanne (`assets/models/suzanne.obj`).
    Monkey,
}

impl Model {
    /// Name in the panel and in scripts.
    pub fn name(self) -> &'static str {
        match self {
            Model::File => "file",
            Model::Sphere => "sphere",
            Model::Cube => "cube",
            Model::Monkey => "monkey",
        }
    }

    /// The choices of the original.
    pub const CHOICES: [Model; 3] = [Model::Sphere, Model::Cube, Model::Monkey];
}

/// Model, material, shading, spotlight controls and lightmaps.
#[derive(Clone, Debug, PartialEq)]
pub struct LightingPanel {
    /// The lit model's mesh.
    pub model: Model,
    /// Whether the scene file's model is none of sphere, cube, monkey (offer "file" then).
    pub has_file_model: bool,
    /// Material emission.
    pub emission: [f64; 3],
    /// Material ambient.
    pub ambient: [f64; 3],
    /// Material diffuse.
    pub diffuse: [f64; 3],
    /// Material specular.
    pub specular: [f64; 3],
    /// Shininess, 0..=1000.
    pub shininess: f64,
    /// Shading model.
    pub shading: Shading,
    /// `light_model_ambient`.
    pub global_ambient: [f64; 3],
    /// Blinn highlights.
    pub blinn: bool,
    /// Spotlights on.
    pub spotlight: bool,
    /// Direct3D-style spot falloff (applies while spotlights are on).
    pub direct3d: bool,
    /// Spot exponent, 0..=500.
    pub spot_exponent: f64,
    /// Spot opening in degrees, 0..=360.
    pub spot_opening: f64,
    /// Whether the scene has lightmaps to switch (the checkbox is hidden otherwise).
    pub has_lightmaps: bool,
    /// Diffuse and specular maps on.
    pub lightmaps: bool,
}

impl Default for LightingPanel {
    /// The original's defaults.
    fn default() -> Self {
        let m = scene::LitMaterial::default();
        Self {
            model: Model::Sphere,
            has_file_model: false,
            emission: m.emission,
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            shininess: m.shininess,
            shading: Shading::Phong,
            global_ambient: [0.2; 3],
            blinn: false,
            spotlight: false,
            direct3d: false,
            spot_exponent: 1.0,
            spot_opening: 20.0,
            has_lightmaps: false,
            lightmaps: true,
        }
    }
}

impl LightingPanel {
    /// The panel showing `lighting` (the model choice and lightmaps are set by the caller).
    pub fn of(lighting: &Lighting) -> Self {
        let m = &lighting.material;
        Self {
            emission: m.emission,
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            shininess: m.shininess,
            shading: lighting.shading,
            global_ambient: lighting.global_ambient,
            blinn: lighting.blinn,
            spotlight: lighting.spot != SpotModel::Off,
            direct3d: lighting.direct3d,
            spot_exponent: lighting.spot_exponent,
            spot_opening: lighting.spot_opening,
            ..Default::default()
        }
    }

    /// Writes the lighting values this panel shows into `lighting` (not the model or the maps,
    /// which need new GPU resources: see `viewer::scenes`).
    pub fn write(&self, lighting: &mut Lighting) {
        let m = &mut lighting.material;
        m.emission = self.emission;
        m.ambient = self.ambient;
        m.diffuse = self.diffuse;
        m.specular = self.specular;
        m.shininess = self.shininess;
        lighting.shading = self.shading;
        lighting.global_ambient = self.global_ambient;
        lighting.blinn = self.blinn;
        lighting.spot = Lighting::spot_model(self.spotlight, self.direct3d);
        lighting.direct3d = self.direct3d;
        lighting.spot_exponent = self.spot_exponent;
        lighting.spot_opening = self.spot_opening;
    }

    /// The widgets.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let Self {
            model,
            has_file_model,
            emission,
            ambient,
            diffuse,
            specular,
            shininess,
            shading,
            global_ambient,
            blinn,
            spotlight,
            direct3d,
            spot_exponent,
            spot_opening,
            has_lightmaps,
            lightmaps,
        } = self;

        ui.horizontal(|ui| {
            ui.label("Model").on_hover_text("The mesh of the lit model at the origin");
            let choices = has_file_model.then_some(Model::File).into_iter().chain(Model::CHOICES);
            for m in choices {
                ui.radio_value(model, m, m.name()).on_hover_text(match m {
                    Model::File => "The mesh the scene file gives",
                    Model::Sphere => "A UV sphere, 32 segments × 16 rings",
                    Model::Cube => "A unit cube with one normal per face",
                    Model::Monkey => "Suzanne, from assets/models/suzanne.obj",
                });
            }
        });

        ui.separator();
        // Closed at first, like the lights, so that the panel leaves the scene in view.
        egui::CollapsingHeader::new("Material").id_salt("material").show(ui, |ui| {
            color_ui(ui, "emission", emission, "Emitted colour, added unlit");
            color_ui(ui, "ambient", ambient, "Reflects the global ambient and each light's ambient colour");
            color_ui(ui, "diffuse", diffuse, "Reflects each light's diffuse colour by N·L");
            color_ui(ui, "specular", specular, "Reflects each light's specular colour in the highlight");
            ui.add(egui::Slider::new(shininess, 0.0..=1000.0).text("shininess"))
                .on_hover_text("Highlight exponent: higher is a smaller, sharper highlight");
        });

        ui.separator();
        ui.horizontal(|ui| {
            ui.label("Shading").on_hover_text("Where the lighting equation is evaluated");
            for s in Shading::ALL {
                let hint = match s {
                    Shading::Flat => "Once per face, at its centroid, with the face normal",
                    Shading::Gouraud => "Per vertex, interpolated across the face",
                    Shading::Phong => "Per fragment, with interpolated normals",
                };
                let label = match s {
                    Shading::Flat => "Flat",
                    Shading::Gouraud => "Gouraud",
                    Shading::Phong => "Phong",
                };
                ui.radio_value(shading, s, label).on_hover_text(hint);
            }
        });
        color_ui(ui, "global ambient", global_ambient, "light_model_ambient: ambient light that reaches everything");
        ui.horizontal(|ui| {
            ui.checkbox(blinn, "Blinn").on_hover_text("Blinn highlights (half vector) instead of Phong's reflection vector");
            ui.checkbox(spotlight, "Spotlight").on_hover_text("Limit each light to a cone around its orientation");
            // Independent of Spotlight, as in the original: it acts only while spotlights are on.
            ui.checkbox(direct3d, "Direct3D").on_hover_text(direct3d_band_text(*spot_opening, *spot_exponent, *spotlight));
        });
        ui.add_enabled(*spotlight, egui::Slider::new(spot_exponent, 0.0..=500.0).text("spot exponent")).on_hover_text(
            "OpenGL: the factor cos(γ)^c inside the cone, higher is a tighter core. \
             Direct3D: the outer cone cos(δ)^(1.01 + c/2), higher is a wider soft band past the opening",
        );
        ui.add_enabled(*spotlight, egui::Slider::new(spot_opening, 0.0..=360.0).text("spot opening").suffix("°"))
            .on_hover_text("Opening angle of the cone (degrees)");
        if *has_lightmaps {
            ui.checkbox(lightmaps, "Lightmaps").on_hover_text("Diffuse map (colour, alpha holes) and specular map (mask) on the model");
        }
    }

    /// Sets a field by its script name.
    pub fn set(&mut self, field: &str, value: &str) -> Result<(), SetError> {
        match field {
            "model" => {
                let v = value.trim().to_ascii_lowercase();
                self.model = Model::CHOICES
                    .into_iter()
                    .chain(self.has_file_model.then_some(Model::File))
                    .find(|m| m.name() == v)
                    .ok_or_else(|| SetError::Choice { expected: "sphere, cube or monkey", got: value.to_string() })?;
            }
            "emission" => self.emission = parse_color(value)?,
            "ambient" => self.ambient = parse_color(value)?,
            "diffuse" => self.diffuse = parse_color(value)?,
            "specular" => self.specular = parse_color(value)?,
            "shininess" => self.shininess = parse_number(value, 0.0..=1000.0)?,
            "shading" => self.shading = scene::overrides::parse_shading(&value.trim().to_ascii_lowercase())?,
            "global_ambient" => self.global_ambient = parse_color(value)?,
            "blinn" => self.blinn = parse_bool(value)?,
            "spotlight" => self.spotlight = parse_bool(value)?,
            "direct3d" => self.direct3d = parse_bool(value)?,
            "spot_exponent" => self.spot_exponent = parse_number(value, 0.0..=500.0)?,
            "spot_opening" => self.spot_opening = parse_number(value, 0.0..=360.0)?,
            "lightmaps" if self.has_lightmaps => self.lightmaps = parse_bool(value)?,
            "lightmaps" => return Err(SetError::NoLightmaps),
            _ => {
                return Err(SetError::NoField {
                    field: field.to_string(),
                    fields: "model, emission, ambient, diffuse, specular, shininess, shading, global_ambient, blinn, spotlight, direct3d, spot_exponent, spot_opening, lightmaps",
                })
            }
        }
        Ok(())
    }
}

/// The Direct3D box's hint, live as the sliders move: what the band is (annex B.2) and the
/// outer cone's angle in degrees for this opening δ and exponent c.
pub fn direct3d_band_text(opening_degrees: f64, exponent: f64, spotlight: bool) -> String {
    let cos_delta = scene::shading::spot_cos_cutoff(opening_degrees);
    let cos_outer = scene::shading::spot_direct3d_outer(cos_delta, exponent);
    let band = if cos_outer < cos_delta {
        let outer = cos_outer.clamp(-1.0, 1.0).acos().to_degrees();
        format!(
            "full light inside δ = {opening_degrees:.1}°, fading smoothly to none at {outer:.1}° \
             (outer cone cos(δ)^(1.01 + c/2) with c = {exponent:.1}; a larger exponent widens the band)"
        )
    } else {
        format!("at δ = {opening_degrees:.1}° the inner and outer cones meet or reverse, so the edge is hard, as OpenGL's")
    };
    let off = if spotlight { "" } else { "\nNo effect while Spotlight is off." };
    format!("Direct3D-style spot: smoothstep from the outer cone to the inner cone δ instead of OpenGL's cos(γ)^c inside δ: {band}.{off}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lighting_panel_round_trips_the_lighting_block() {
        let s = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).unwrap();
        let mut l = s.lighting.clone().unwrap();
        let mut p = LightingPanel::of(&l);
        p.set("shading", "Flat").unwrap();
        p.set("direct3d", "true").unwrap();
        assert_eq!(p.shading, Shading::Flat);
        p.write(&mut l);
        assert_eq!(l.spot, SpotModel::Off, "Direct3D applies only with spotlights on");
        p.set("spotlight", "on").unwrap();
        p.write(&mut l);
        assert_eq!(l.spot, SpotModel::Direct3D);
        assert_eq!(LightingPanel::of(&l).shading, Shading::Flat);
        assert!(p.set("shininess", "1001").is_err());
        assert!(p.set("nope", "1").is_err());
        assert!(p.set("lightmaps", "off").is_err(), "hidden control");
    }

    #[test]
    fn direct3d_hint_shows_the_outer_angle_live() {
        // acos(cos(20°)^(1.01 + c/2)), worked out here: 24.45° for c = 1, 46.5° for c = 10.
        let outer = |c: f64| 20f64.to_radians().cos().powf(1.01 + c / 2.0).acos().to_degrees();
        let t1 = direct3d_band_text(20.0, 1.0, true);
        let t10 = direct3d_band_text(20.0, 10.0, true);
        assert!(t1.contains(&format!("{:.1}°", outer(1.0))) && t1.contains("24.4"), "{t1}");
        assert!(t10.contains(&format!("{:.1}°", outer(10.0))) && t10.contains("46.5"), "{t10}");
        assert!(!t1.contains("No effect"));
        assert!(direct3d_band_text(20.0, 1.0, false).contains("No effect while Spotlight is off"));
        assert!(direct3d_band_text(120.0, 1.0, true).contains("hard"), "past 90° the cones reverse");
    }
}
