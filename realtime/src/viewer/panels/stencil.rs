//! The stencil scene's part of the panel: halo colours (allies, enemies) and thickness, and the
//! glass on or off. Each control is shown only when the scene has what it changes.

use scene::{Role, Scene};

use super::fields::{color_ui, parse_bool, parse_color, parse_number, SetError};

/// Halo and glass controls.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StencilPanel {
    /// Whether the scene has an ally halo (`ally = true` in the scene file).
    pub has_ally: bool,
    /// Whether it has an enemy halo.
    pub has_enemy: bool,
    /// Whether it has glass.
    pub has_glass: bool,
    /// Colour of the allies' halos.
    pub ally_color: [f64; 3],
    /// Colour of the enemies' halos.
    pub enemy_color: [f64; 3],
    /// Inflation of every halo (object space).
    pub halo_thickness: f64,
    /// Glass drawn.
    pub glass: bool,
}

impl StencilPanel {
    /// The panel for `scene`, or `None` when it has neither halos nor glass.
    pub fn of(scene: &Scene) -> Option<Self> {
        let halos: Vec<_> = scene.objects.iter().filter_map(|o| o.halo).collect();
        let glass: Vec<_> = scene.objects.iter().filter(|o| o.role == Role::Glass).collect();
        if halos.is_empty() && glass.is_empty() {
            return None;
        }
        let ally = halos.iter().find(|h| h.ally);
        let enemy = halos.iter().find(|h| !h.ally);
        Some(Self {
            has_ally: ally.is_some(),
            has_enemy: enemy.is_some(),
            has_glass: !glass.is_empty(),
            ally_color: ally.map_or([0.0, 0.0, 1.0], |h| h.color),
            enemy_color: enemy.map_or([1.0, 0.0, 0.0], |h| h.color),
            halo_thickness: halos.first().map_or(scene::model::HALO_THICKNESS, |h| h.thickness),
            glass: glass.iter().any(|o| o.visible),
        })
    }

    /// Writes into `scene` the values that differ from `before` (so that halos of different
    /// colours keep theirs until their colour is changed here).
    pub fn write_changes(&self, before: &Self, scene: &mut Scene) {
        for o in &mut scene.objects {
            if let Some(h) = &mut o.halo {
                if h.ally && self.ally_color != before.ally_color {
                    h.color = self.ally_color;
                }
                if !h.ally && self.enemy_color != before.enemy_color {
                    h.color = self.enemy_color;
                }
                if self.halo_thickness != before.halo_thickness {
                    h.thickness = self.halo_thickness;
                }
            }
            if o.role == Role::Glass && self.glass != before.glass {
                o.visible = self.glass;
            }
        }
    }

    /// The widgets.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let Self { has_ally, has_enemy, has_glass, ally_color, enemy_color, halo_thickness, glass } = self;
        if *has_ally || *has_enemy {
            ui.label("Halos");
        }
        if *has_ally {
            color_ui(ui, "ally halo", ally_color, "Halo of the ally: shown through everything (stencil, depth test always)");
        }
        if *has_enemy {
            color_ui(ui, "enemy halo", enemy_color, "Halo of the enemies: shown only where nothing hides it (depth test less)");
        }
        if *has_ally || *has_enemy {
            ui.add(egui::Slider::new(halo_thickness, 0.0..=1.0).text("halo thickness"))
                .on_hover_text("How far each halo's mesh is pushed out along its normals (object space)");
        }
        if *has_glass {
            ui.checkbox(glass, "Glass").on_hover_text("Draw the stained-glass wall (alpha-blended after every opaque object)");
        }
    }

    /// Sets a field by its script name.
    pub fn set(&mut self, field: &str, value: &str) -> Result<(), SetError> {
        match field {
            "ally_color" if self.has_ally => self.ally_color = parse_color(value)?,
            "enemy_color" if self.has_enemy => self.enemy_color = parse_color(value)?,
            "halo_thickness" if self.has_ally || self.has_enemy => self.halo_thickness = parse_number(value, 0.0..=10.0)?,
            "glass" if self.has_glass => self.glass = parse_bool(value)?,
            "ally_color" | "enemy_color" | "halo_thickness" | "glass" => return Err(SetError::NothingToChange(field.to_string())),
            _ => return Err(SetError::NoField { field: field.to_string(), fields: "ally_color, enemy_color, halo_thickness, glass" }),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stencil_panel_writes_only_what_changed() {
        let mut s = scene::load(&scene::assets_dir().join("scenes/stencil.toml")).unwrap();
        let before = StencilPanel::of(&s).unwrap();
        assert!(before.has_ally && before.has_enemy && before.has_glass && before.glass);
        assert_eq!((before.ally_color, before.enemy_color), ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]));
        let mut p = before.clone();
        p.set("enemy_color", "0,1,0").unwrap();
        p.set("glass", "false").unwrap();
        p.write_changes(&before, &mut s);
        for o in &s.objects {
            if let Some(h) = o.halo {
                assert_eq!(h.color, if h.ally { [0.0, 0.0, 1.0] } else { [0.0, 1.0, 0.0] }, "{}", o.name);
            }
            if o.role == Role::Glass {
                assert!(!o.visible);
            }
        }
        assert_eq!(StencilPanel::of(&s).unwrap(), p);
        let lighting = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).unwrap();
        assert!(StencilPanel::of(&lighting).is_none());
    }
}
