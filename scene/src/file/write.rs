//! Writing a scene back as a scene file, so that a state reached by hand (the viewer's "Save
//! frame") can be rendered again by either renderer: `parse(to_toml(s))` is `s`, up to the
//! order of meshes and textures nobody uses.
//!
//! Every value the parser reads is written explicitly (camera, size, clear colour, the whole
//! lighting block, every material, every object with its transform, halo and visibility).
//! Meshes are written from their [`MeshSpec`] and textures from their file, with paths made
//! absolute: the written file may live anywhere.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

use crate::camera::CameraRig;
use crate::model::{MaterialKind, MeshSpec, Role, Scene};
use crate::shading::SpotModel;

/// Why a scene cannot be written as a scene file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WriteError {
    /// A mesh was built in code, not from a scene file's definition.
    #[error("mesh {0:?} was built in code: it has no scene-file definition to write")]
    MeshWithoutSource(String),
    /// A texture was built in code, not loaded from a file.
    #[error("texture {0:?} was built in code: it has no file to name")]
    TextureWithoutSource(String),
    /// A path is not valid UTF-8 (TOML strings are).
    #[error("path {0:?} is not valid UTF-8")]
    NonUtf8Path(PathBuf),
    /// TOML serialisation failed.
    #[error("cannot write TOML: {0}")]
    Toml(String),
}

/// The name the parser gives the plain material of light markers that name none.
const MARKER_MATERIAL: &str = "__marker";

fn floats<const N: usize>(v: [f64; N]) -> Value {
    Value::Array(v.iter().map(|&x| Value::Float(x)).collect())
}

fn absolute(p: &Path) -> Result<String, WriteError> {
    let abs = std::fs::canonicalize(p).or_else(|_| std::path::absolute(p)).unwrap_or_else(|_| p.to_path_buf());
    abs.to_str().map(str::to_owned).ok_or(WriteError::NonUtf8Path(abs.clone()))
}

fn texture_path(scene: &Scene, t: usize) -> Result<Value, WriteError> {
    let tex = &scene.textures[t];
    let src = tex.source.as_ref().ok_or_else(|| WriteError::TextureWithoutSource(tex.name.clone()))?;
    Ok(Value::String(absolute(src)?))
}

fn mesh_value(scene: &Scene, m: usize) -> Result<Value, WriteError> {
    let asset = &scene.meshes[m];
    let mut spec = asset.source.clone().ok_or_else(|| WriteError::MeshWithoutSource(asset.name.clone()))?;
    if let MeshSpec::Obj { path, .. } = &mut spec {
        *path = absolute(Path::new(path))?;
    }
    Value::try_from(&spec).map_err(|e| WriteError::Toml(e.to_string()))
}

fn table(entries: impl IntoIterator<Item = (&'static str, Value)>) -> Table {
    entries.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// Writes `scene` as scene-file TOML (see the module docs). Fails only for meshes or textures
/// built in code, which a file cannot name.
pub fn to_toml(scene: &Scene) -> Result<String, WriteError> {
    let mut root = Table::new();
    root.insert("name".into(), Value::String(scene.name.clone()));
    root.insert("size".into(), Value::Array(scene.size.iter().map(|&v| Value::Integer(v as i64)).collect()));
    root.insert("clear_color".into(), floats(scene.clear_color));

    // Camera.
    let cam = &scene.camera;
    let mut camera = match cam.rig {
        CameraRig::Orbit { target, yaw, pitch, scroll_level } => {
            let mut t = table([
                ("mode", Value::String("orbit".into())),
                ("target", floats(target)),
                ("yaw", Value::Float(yaw)),
                ("pitch", Value::Float(pitch)),
                ("scroll_level", Value::Integer(scroll_level as i64)),
            ]);
            if let Some(p) = scene.player {
                t.insert("player".into(), Value::String(scene.objects[p].name.clone()));
            }
            t
        }
        CameraRig::Fixed { position, target } => {
            table([("mode", Value::String("fixed".into())), ("position", floats(position)), ("target", floats(target))])
        }
    };
    camera.insert("fov_y".into(), Value::Float(cam.fov_y_degrees));
    camera.insert("near".into(), Value::Float(cam.near));
    camera.insert("far".into(), Value::Float(cam.far));
    root.insert("camera".into(), Value::Table(camera));

    // Lighting block.
    if let Some(l) = &scene.lighting {
        let m = &l.material;
        let material = table([
            ("emission", floats(m.emission)),
            ("ambient", floats(m.ambient)),
            ("diffuse", floats(m.diffuse)),
            ("specular", floats(m.specular)),
            ("shininess", Value::Float(m.shininess)),
        ]);
        let lights = l
            .lights
            .iter()
            .map(|x| {
                Value::Table(table([
                    ("name", Value::String(x.name.clone())),
                    ("ambient", floats(x.ambient)),
                    ("diffuse", floats(x.diffuse)),
                    ("specular", floats(x.specular)),
                    ("position", floats(x.position)),
                    ("orientation", floats(x.orientation)),
                ]))
            })
            .collect();
        let lighting = table([
            ("shading", Value::String(l.shading.name().into())),
            ("global_ambient", floats(l.global_ambient)),
            ("blinn", Value::Boolean(l.blinn)),
            ("spotlight", Value::Boolean(l.spot != SpotModel::Off)),
            ("direct3d", Value::Boolean(l.direct3d || l.spot == SpotModel::Direct3D)),
            ("spot_exponent", Value::Float(l.spot_exponent)),
            ("spot_opening", Value::Float(l.spot_opening)),
            ("material", Value::Table(material)),
            ("lights", Value::Array(lights)),
        ]);
        root.insert("lighting".into(), Value::Table(lighting));
    }

    // Materials. The parser's own plain marker material is left for it to make again, unless
    // something other than a light marker uses it.
    let skip_marker_material = |k: usize| {
        let m = &scene.materials[k];
        m.name == MARKER_MATERIAL
            && m.kind == MaterialKind::Unlit { color: [1.0; 4], texture: None }
            && scene.objects.iter().all(|o| o.material != k || o.role == Role::LightMarker)
    };
    let mut materials = Table::new();
    for (k, m) in scene.materials.iter().enumerate() {
        if skip_marker_material(k) {
            continue;
        }
        let mut t = Table::new();
        match &m.kind {
            MaterialKind::Lit { diffuse_map, specular_map } => {
                t.insert("lit".into(), Value::Boolean(true));
                if let Some(d) = diffuse_map {
                    t.insert("diffuse_map".into(), texture_path(scene, *d)?);
                }
                if let Some(s) = specular_map {
                    t.insert("specular_map".into(), texture_path(scene, *s)?);
                }
            }
            MaterialKind::Unlit { color, texture } => {
                t.insert("lit".into(), Value::Boolean(false));
                t.insert("color".into(), floats(*color));
                if let Some(x) = texture {
                    t.insert("texture".into(), texture_path(scene, *x)?);
                }
            }
        }
        // The sampler state of its textures (they share one: the file names it per material).
        let sampler = match m.kind {
            MaterialKind::Lit { diffuse_map, specular_map } => diffuse_map.or(specular_map),
            MaterialKind::Unlit { texture, .. } => texture,
        }
        .map(|t| scene.textures[t].sampler);
        if let Some(s) = sampler.filter(|s| *s != crate::texture::Sampler::default()) {
            t.insert("sampler".into(), Value::try_from(s).expect("a sampler serialises"));
        }
        materials.insert(m.name.clone(), Value::Table(t));
    }
    if !materials.is_empty() {
        root.insert("materials".into(), Value::Table(materials));
    }

    // Objects, in order.
    let mut objects = vec![];
    for o in &scene.objects {
        let mut t = table([("name", Value::String(o.name.clone())), ("mesh", mesh_value(scene, o.mesh)?)]);
        if !(o.role == Role::LightMarker && skip_marker_material(o.material)) {
            t.insert("material".into(), Value::String(scene.materials[o.material].name.clone()));
        }
        let role = match o.role {
            Role::Opaque => "opaque",
            Role::Glass => "glass",
            Role::LightMarker => "light_marker",
        };
        t.insert("role".into(), Value::String(role.into()));
        if let (Some(l), Some(lighting)) = (o.light, &scene.lighting) {
            t.insert("light".into(), Value::String(lighting.lights[l].name.clone()));
        }
        t.insert("translation".into(), floats(o.transform.translation));
        t.insert("rotation".into(), floats(o.transform.rotation));
        t.insert("scale".into(), floats(o.transform.scale));
        if let Some(h) = &o.halo {
            t.insert(
                "halo".into(),
                Value::Table(table([
                    ("color", floats(h.color)),
                    ("ally", Value::Boolean(h.ally)),
                    ("thickness", Value::Float(h.thickness)),
                ])),
            );
        }
        if !o.visible {
            t.insert("visible".into(), Value::Boolean(false));
        }
        objects.push(Value::Table(t));
    }
    root.insert("objects".into(), Value::Array(objects));

    // The sky.
    if let Some(sky) = &scene.sky {
        let mut faces = vec![];
        for (k, src) in sky.sources.iter().enumerate() {
            let src = src.as_ref().ok_or_else(|| WriteError::TextureWithoutSource(format!("sky face {}", crate::sky::FACE_NAMES[k])))?;
            faces.push(Value::String(absolute(src)?));
        }
        root.insert(
            "sky".into(),
            Value::Table(table([
                ("faces", Value::Array(faces)),
                ("sampler", Value::try_from(sky.sampler()).expect("a sampler serialises")),
                ("after", Value::try_from(sky.after).expect("a pass serialises")),
            ])),
        );
    }

    let body = toml::to_string(&root).map_err(|e| WriteError::Toml(e.to_string()))?;
    let from = if scene.source.as_os_str().is_empty() { String::new() } else { format!(" from {}", scene.source.display()) };
    Ok(format!("# Scene {:?}{from}, written back with every value explicit (paths absolute).\n{body}", scene.name))
}
