//! The scenes the viewer cycles through with T, each with its own state: the scene itself
//! (camera included), its GPU resources and its panel values. The panel parts are written
//! into the scene only when they change; a change of model mesh or lightmaps asks for a new
//! `prepare` (the only edits that change GPU resources), every other change is a uniform.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use scene::file::MeshSpec;
use scene::{MaterialKind, Mesh, MeshAsset, Role, Scene};

use super::options::ViewerError;
use super::panels::{LightPanel, LightingPanel, Model, SetError, StencilPanel};
use crate::Prepared;

/// The sphere of the original's model choice (as in `assets/scenes/lighting.toml`).
const SPHERE: (u32, u32) = (32, 16);

/// The model meshes, made once and shared by every scene.
#[derive(Default)]
pub struct ModelMeshes {
    cache: HashMap<Model, MeshAsset>,
}

fn suzanne() -> PathBuf {
    scene::assets_dir().join("models").join("suzanne.obj")
}

/// Why a panel model's mesh cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The scene file's own model is the scene's, not the cache's.
    #[error("the file's own model is not cached")]
    FileNotCached,
    /// The model's OBJ file does not load.
    #[error("{}: {source}", .path.display())]
    Load {
        /// The OBJ file.
        path: PathBuf,
        /// Why it does not load.
        source: scene::MeshError,
    },
}

/// Why a script's `set PANEL.FIELD VALUE` does not apply to a scene.
#[derive(Debug, thiserror::Error)]
pub enum SlotSetError {
    /// A name without a `.`.
    #[error("{0:?}: expected PANEL.FIELD")]
    NotPanelField(String),
    /// A `light.` name without the light's name.
    #[error("{0:?}: expected light.NAME.FIELD, e.g. light.red.position")]
    NotLightField(String),
    /// The scene has no such panel (`panel`: what the panel is, e.g. "lighting").
    #[error("scene {scene:?} has no {panel} panel")]
    NoPanel {
        /// The scene's name.
        scene: String,
        /// The panel, in words.
        panel: &'static str,
    },
    /// The scene has no light of that name.
    #[error("scene {scene:?} has no light {light:?} (lights: {})", .lights.join(", "))]
    NoLight {
        /// The scene's name.
        scene: String,
        /// The light as written.
        light: String,
        /// The scene's lights.
        lights: Vec<String>,
    },
    /// No panel of that name.
    #[error("no panel {0:?}: lighting, light, stencil")]
    NoSuchPanel(String),
    /// The panel refuses the value.
    #[error(transparent)]
    Set(#[from] SetError),
    /// The new model's mesh cannot be had.
    #[error(transparent)]
    Model(#[from] ModelError),
}

impl ModelMeshes {
    /// The mesh of `model` (sphere and cube generated, suzanne loaded), cached.
    pub fn get(&mut self, model: Model) -> Result<MeshAsset, ModelError> {
        if let Some(m) = self.cache.get(&model) {
            return Ok(m.clone());
        }
        let asset = match model {
            Model::File => return Err(ModelError::FileNotCached),
            Model::Sphere => MeshAsset {
                name: format!("sphere {}x{}", SPHERE.0, SPHERE.1),
                mesh: scene::primitives::uv_sphere(SPHERE.0, SPHERE.1),
                report: Default::default(),
                source: Some(MeshSpec::Sphere { segments: SPHERE.0, rings: SPHERE.1 }),
            },
            Model::Cube => MeshAsset { name: "cube".into(), mesh: scene::primitives::cube(), report: Default::default(), source: Some(MeshSpec::Cube {}) },
            Model::Monkey => {
                let path = suzanne();
                let (mesh, report) = Mesh::load_obj(&path).map_err(|source| ModelError::Load { path: path.clone(), source })?;
                MeshAsset {
                    name: "suzanne.obj".into(),
                    mesh,
                    report,
                    source: Some(MeshSpec::Obj { path: path.display().to_string(), normals: None }),
                }
            }
        };
        self.cache.insert(model, asset.clone());
        Ok(asset)
    }
}

/// Which of the panel's models a mesh definition is.
fn model_of(spec: Option<&MeshSpec>) -> Model {
    match spec {
        Some(MeshSpec::Sphere { segments, rings }) if (*segments, *rings) == SPHERE => Model::Sphere,
        Some(MeshSpec::Cube {}) => Model::Cube,
        Some(MeshSpec::Obj { path, normals: None }) if Path::new(path).file_name().is_some_and(|n| n == "suzanne.obj") => Model::Monkey,
        _ => Model::File,
    }
}

/// Every panel part of one scene (absent parts are hidden).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panels {
    /// Model, material, shading, spotlights, lightmaps (scenes with a lighting block).
    pub lighting: Option<LightingPanel>,
    /// One per light.
    pub lights: Vec<LightPanel>,
    /// Halos and glass (scenes that have them).
    pub stencil: Option<StencilPanel>,
}

/// One scene of the cycle and its state.
pub struct SceneSlot {
    /// The scene as shown (camera, size and panel values applied).
    pub scene: Scene,
    /// Its GPU resources; `None` when they must be made again.
    pub prepared: Option<Prepared>,
    /// Its panel values.
    pub panels: Panels,
    /// The lit models (opaque objects with a lit material).
    models: Vec<usize>,
    /// Mesh index in `scene.meshes` per model choice, per lit model.
    model_meshes: HashMap<(usize, Model), usize>,
    /// The lit materials' maps as loaded: `(material, diffuse, specular)`.
    maps: Vec<(usize, Option<usize>, Option<usize>)>,
}

impl SceneSlot {
    /// Loads a scene file and makes its panels.
    pub fn load(path: &Path) -> Result<SceneSlot, scene::SceneError> {
        Ok(SceneSlot::new(scene::load(path)?))
    }

    /// A slot for `scene`.
    pub fn new(scene: Scene) -> SceneSlot {
        let models: Vec<usize> = scene
            .objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.role == Role::Opaque && matches!(scene.materials[o.material].kind, MaterialKind::Lit { .. }))
            .map(|(i, _)| i)
            .collect();
        let mut model_meshes = HashMap::new();
        for &i in &models {
            let mesh = scene.objects[i].mesh;
            model_meshes.insert((i, model_of(scene.meshes[mesh].source.as_ref())), mesh);
        }
        let maps: Vec<_> = scene
            .materials
            .iter()
            .enumerate()
            .filter_map(|(k, m)| match m.kind {
                MaterialKind::Lit { diffuse_map, specular_map } if diffuse_map.is_some() || specular_map.is_some() => Some((k, diffuse_map, specular_map)),
                _ => None,
            })
            .collect();
        let lighting = scene.lighting.as_ref().map(|l| {
            let first = models.first().map_or(Model::Sphere, |&i| model_of(scene.meshes[scene.objects[i].mesh].source.as_ref()));
            LightingPanel { model: first, has_file_model: first == Model::File, has_lightmaps: !maps.is_empty(), lightmaps: true, ..LightingPanel::of(l) }
        });
        let lights = scene.lighting.as_ref().map_or(vec![], |l| l.lights.iter().map(LightPanel::of).collect());
        let stencil = StencilPanel::of(&scene);
        SceneSlot { scene, prepared: None, panels: Panels { lighting, lights, stencil }, models, model_meshes, maps }
    }

    /// Writes into the scene the panel values that differ from `before`; a new model mesh or
    /// lightmaps drop the GPU resources so that they are prepared again.
    pub fn apply_panels(&mut self, before: &Panels, meshes: &mut ModelMeshes) -> Result<(), ModelError> {
        if self.panels == *before {
            return Ok(());
        }
        let panels = self.panels.clone();
        if let (Some(p), Some(b), Some(l)) = (&panels.lighting, &before.lighting, self.scene.lighting.as_mut()) {
            p.write(l);
            if p.model != b.model {
                self.set_model(p.model, meshes)?;
            }
            if p.lightmaps != b.lightmaps {
                self.set_lightmaps(p.lightmaps);
            }
        }
        if let Some(l) = self.scene.lighting.as_mut() {
            for (p, light) in panels.lights.iter().zip(l.lights.iter_mut()) {
                p.write(light);
            }
        }
        if let (Some(p), Some(b)) = (&panels.stencil, &before.stencil) {
            p.write_changes(b, &mut self.scene);
        }
        Ok(())
    }

    fn set_model(&mut self, model: Model, meshes: &mut ModelMeshes) -> Result<(), ModelError> {
        for &i in &self.models {
            let index = match self.model_meshes.get(&(i, model)) {
                Some(&k) => k,
                None => {
                    let asset = meshes.get(model)?;
                    self.scene.meshes.push(asset);
                    let k = self.scene.meshes.len() - 1;
                    self.model_meshes.insert((i, model), k);
                    k
                }
            };
            self.scene.objects[i].mesh = index;
        }
        self.prepared = None;
        Ok(())
    }

    fn set_lightmaps(&mut self, on: bool) {
        for &(k, d, s) in &self.maps {
            self.scene.materials[k].kind = if on { MaterialKind::Lit { diffuse_map: d, specular_map: s } } else { MaterialKind::Lit { diffuse_map: None, specular_map: None } };
        }
        self.prepared = None;
    }

    /// Sets a panel value by its script name (`lighting.FIELD`, `light.NAME.FIELD`,
    /// `stencil.FIELD`), as if typed into the panel.
    pub fn set(&mut self, name: &str, value: &str, meshes: &mut ModelMeshes) -> Result<(), SlotSetError> {
        let before = self.panels.clone();
        let (panel, field) = name.split_once('.').ok_or_else(|| SlotSetError::NotPanelField(name.to_string()))?;
        let scene = self.scene.name.clone();
        match panel {
            "lighting" => self.panels.lighting.as_mut().ok_or_else(|| SlotSetError::NoPanel { scene: scene.clone(), panel: "lighting" })?.set(field, value)?,
            "light" => {
                let (light, field) = field.split_once('.').ok_or_else(|| SlotSetError::NotLightField(name.to_string()))?;
                let names: Vec<String> = self.panels.lights.iter().map(|l| l.name.clone()).collect();
                let p = self
                    .panels
                    .lights
                    .iter_mut()
                    .find(|l| l.name == light)
                    .ok_or_else(|| SlotSetError::NoLight { scene: scene.clone(), light: light.to_string(), lights: names })?;
                p.set(field, value)?;
            }
            "stencil" => self.panels.stencil.as_mut().ok_or_else(|| SlotSetError::NoPanel { scene: scene.clone(), panel: "halo or glass" })?.set(field, value)?,
            _ => return Err(SlotSetError::NoSuchPanel(panel.to_string())),
        }
        Ok(self.apply_panels(&before, meshes)?)
    }
}

/// Loads the scenes of the T cycle: the bundled ones, then the named one (unless it is one of
/// them). Returns them with the index to start on.
pub(super) fn load_scenes(named: Option<&Path>) -> Result<(Vec<SceneSlot>, usize), ViewerError> {
    let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let bundled = scene::bundled_scenes();
    let named_index = named.and_then(|n| bundled.iter().position(|p| canonical(p) == canonical(n)));
    // The named scene loads first, so that its errors are the ones reported.
    let extra = match (named, named_index) {
        (Some(n), None) => Some(SceneSlot::load(n)?),
        _ => None,
    };
    let mut slots = bundled.iter().map(|p| SceneSlot::load(p)).collect::<Result<Vec<_>, _>>()?;
    let start = match (extra, named_index) {
        (Some(slot), _) => {
            slots.push(slot);
            slots.len() - 1
        }
        (None, Some(i)) => i,
        (None, None) => 0,
    };
    Ok((slots, start))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slot(name: &str) -> SceneSlot {
        SceneSlot::load(&scene::assets_dir().join("scenes").join(format!("{name}.toml"))).unwrap()
    }

    #[test]
    fn scene_slot_swaps_the_model_and_back() {
        let mut s = slot("lighting");
        let mut meshes = ModelMeshes::default();
        let model = s.models[0];
        let original = s.scene.objects[model].mesh;
        assert_eq!(s.panels.lighting.as_ref().unwrap().model, Model::Sphere);
        s.prepared = None;
        s.set("lighting.model", "monkey", &mut meshes).unwrap();
        let monkey = s.scene.objects[model].mesh;
        assert_ne!(monkey, original);
        assert_eq!(s.scene.meshes[monkey].name, "suzanne.obj");
        s.set("lighting.model", "cube", &mut meshes).unwrap();
        s.set("lighting.model", "monkey", &mut meshes).unwrap();
        assert_eq!(s.scene.objects[model].mesh, monkey, "cached, not loaded twice");
        s.set("lighting.model", "sphere", &mut meshes).unwrap();
        assert_eq!(s.scene.objects[model].mesh, original, "the file's sphere again");
        assert_eq!(s.scene.meshes.len(), 4, "two markers' and model's meshes plus cube and monkey");
    }

    #[test]
    fn scene_slot_lightmaps_and_lights_reach_the_scene() {
        let mut s = slot("lighting");
        let mut meshes = ModelMeshes::default();
        s.set("lighting.lightmaps", "off", &mut meshes).unwrap();
        assert!(s.scene.materials.iter().all(|m| !matches!(m.kind, MaterialKind::Lit { diffuse_map: Some(_), .. })));
        s.set("light.green.position", "1,2,3", &mut meshes).unwrap();
        assert_eq!(s.scene.lighting.as_ref().unwrap().lights[1].position, [1.0, 2.0, 3.0]);
        s.set("lighting.shading", "gouraud", &mut meshes).unwrap();
        assert_eq!(s.scene.lighting.as_ref().unwrap().shading, scene::Shading::Gouraud);
        assert!(s.set("light.pink.position", "1,2,3", &mut meshes).unwrap_err().to_string().contains("red, green, blue"));
        assert!(s.set("stencil.glass", "off", &mut meshes).is_err(), "no glass in the lighting scene");
        s.set("lighting.lightmaps", "on", &mut meshes).unwrap();
        assert!(s.scene.materials.iter().any(|m| matches!(m.kind, MaterialKind::Lit { diffuse_map: Some(_), specular_map: Some(_) })));
    }
}
