//! Scene files: TOML, one per scene, paths relative to the file. Every error names the file, the
//! line and the field; unknown fields are errors; nothing in a file can make loading panic.

use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;

use crate::camera::{Camera, CameraRig};
use crate::lighting::{Light, LitMaterial, Lighting, Shading};
use crate::mesh::Mesh;
use crate::model::{Halo, Material, MaterialKind, MeshAsset, Object, Role, Scene, Transform, HALO_THICKNESS, MAX_HALOS};
use crate::primitives;
use crate::texture::{Sampler, Texture};

/// What kind of problem a scene file has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file (or a file it names) cannot be read.
    Io,
    /// Not valid TOML, an unknown field, a wrong type or an out-of-range value.
    Invalid,
    /// A mesh or texture it names is broken.
    Asset,
}

/// A scene file error: where, which field, what.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct SceneError {
    /// Kind.
    pub kind: ErrorKind,
    /// The scene file.
    pub file: PathBuf,
    /// 1-based line, when the problem has a place in the file.
    pub line: Option<usize>,
    /// 1-based column.
    pub column: Option<usize>,
    /// Dotted field path (`objects[2].halo.color`), when known.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    fn render(&self) -> String {
        let mut s = self.file.display().to_string();
        if let (Some(l), Some(c)) = (self.line, self.column) {
            s += &format!(":{l}:{c}");
        }
        if let Some(f) = &self.field {
            s += &format!(": field `{f}`");
        }
        s + ": " + &self.message
    }
}

/// Context for errors: the file and its text.
struct Source<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Source<'_> {
    fn error(&self, kind: ErrorKind, span: Option<Range<usize>>, field: Option<String>, message: impl Into<String>) -> SceneError {
        let (line, column) = match &span {
            Some(r) => {
                let start = r.start.min(self.text.len());
                let before = &self.text[..start];
                let line = before.matches('\n').count() + 1;
                let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                (Some(line), Some(column))
            }
            None => (None, None),
        };
        SceneError { kind, file: self.path.to_path_buf(), line, column, field, message: message.into() }
    }

    fn invalid<T>(&self, span: Range<usize>, field: impl Into<String>, message: impl Into<String>) -> Result<T, SceneError> {
        Err(self.error(ErrorKind::Invalid, Some(span), Some(field.into()), message))
    }

    /// The key that serde's "unknown field `name`" error is about, found among the document's
    /// keys with the spans the TOML library records: the key at the error's span, else the key
    /// of that name directly in the table at the span, else the first key of that name after it.
    fn unknown_key(&self, span: Option<&Range<usize>>, message: &str) -> Option<KeyAt> {
        let rest = message.strip_prefix("unknown field `")?;
        // The message quotes the key in backticks and the key may hold some: match whole names.
        let named = |k: &KeyAt| rest.strip_prefix(k.name.as_str()).is_some_and(|r| r.starts_with("`,") || r == "`");
        let mut keys: Vec<KeyAt> = keys_of(self.text).into_iter().filter(named).collect();
        let pick = match span {
            None => (keys.len() == 1).then_some(0),
            Some(s) => keys
                .iter()
                .position(|k| k.span.as_ref() == Some(s))
                .or_else(|| keys.iter().position(|k| k.table.as_ref() == Some(s)))
                .or_else(|| {
                    let after = keys.iter().enumerate().filter(|(_, k)| k.span.as_ref().is_some_and(|r| r.start >= s.start));
                    after.min_by_key(|(_, k)| k.span.as_ref().map(|r| r.start)).map(|(i, _)| i)
                }),
        };
        pick.map(|i| keys.swap_remove(i))
    }

    /// The dotted key path at byte `pos`: the enclosing `[table]` header plus the keys of the
    /// (inline) tables open on that line before `pos`.
    fn field_at(&self, pos: usize) -> Option<String> {
        let pos = pos.min(self.text.len());
        let line_start = self.text[..pos].rfind('\n').map_or(0, |i| i + 1);
        let line = &self.text[line_start..pos];
        let mut path: Vec<String> = vec![];
        // Enclosing header.
        for l in self.text[..line_start].lines().rev() {
            let t = l.trim();
            if t.starts_with('[') {
                path.push(t.trim_matches(|c| c == '[' || c == ']').trim().to_string());
                break;
            }
        }
        let trimmed = line.trim_start();
        if trimmed.starts_with('[') {
            let h = trimmed.trim_matches(|c| c == '[' || c == ']').trim();
            return (!h.is_empty()).then(|| h.to_string());
        }
        // Keys on this line: `a = { b = { c = ` → a.b.c; closing braces pop.
        let mut stack: Vec<String> = vec![];
        let mut token = String::new();
        let mut in_string = false;
        let mut pending: Option<String> = None;
        for ch in line.chars() {
            match ch {
                '"' => in_string = !in_string,
                _ if in_string => {}
                '=' => {
                    pending = Some(token.trim().trim_start_matches([',', '{']).trim().to_string());
                    token.clear();
                }
                '{' => {
                    if let Some(k) = pending.take() {
                        stack.push(k);
                    }
                    token.clear();
                }
                '}' => {
                    stack.pop();
                    token.clear();
                }
                ',' => {
                    pending = None;
                    token.clear();
                }
                c => token.push(c),
            }
        }
        stack.extend(pending);
        path.extend(stack);
        // A key that starts at `pos` itself (an unknown key) is part of the path.
        let rest = &self.text[pos..];
        let key_len = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-')).unwrap_or(rest.len());
        if key_len > 0 && rest[key_len..].trim_start().starts_with('=') {
            path.push(rest[..key_len].to_string());
        }
        (!path.is_empty()).then(|| path.join("."))
    }
}

/// A key of a scene file, as the TOML library parsed it.
struct KeyAt {
    /// Full path (`objects[1].halo.color`, `camera."my key"`).
    path: String,
    /// The key itself, unquoted.
    name: String,
    /// Where the key is written.
    span: Option<Range<usize>>,
    /// Where the table that holds it is (its header or inline braces; none for implicit tables).
    table: Option<Range<usize>>,
}

/// Every key of `text` (nested tables, arrays of tables, inline tables, dotted keys), in
/// document order, with the spans `toml_edit` records; none if `text` is not TOML.
fn keys_of(text: &str) -> Vec<KeyAt> {
    fn table(t: &dyn toml_edit::TableLike, span: Option<Range<usize>>, prefix: &str, out: &mut Vec<KeyAt>) {
        for (name, item) in t.iter() {
            let repr = toml_edit::Key::new(name).display_repr().into_owned();
            let path = if prefix.is_empty() { repr } else { format!("{prefix}.{repr}") };
            out.push(KeyAt { path: path.clone(), name: name.to_string(), span: t.key(name).and_then(|k| k.span()), table: span.clone() });
            match item {
                toml_edit::Item::Table(t) => table(t, t.span(), &path, out),
                toml_edit::Item::ArrayOfTables(a) => {
                    for (i, t) in a.iter().enumerate() {
                        table(t, t.span(), &format!("{path}[{i}]"), out);
                    }
                }
                toml_edit::Item::Value(v) => value(v, &path, out),
                toml_edit::Item::None => {}
            }
        }
    }
    fn value(v: &toml_edit::Value, path: &str, out: &mut Vec<KeyAt>) {
        match v {
            toml_edit::Value::InlineTable(t) => table(t, t.span(), path, out),
            toml_edit::Value::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    value(v, &format!("{path}[{i}]"), out);
                }
            }
            _ => {}
        }
    }
    let mut out = vec![];
    if let Ok(doc) = toml_edit::ImDocument::parse(text) {
        table(doc.as_table(), doc.as_table().span(), "", &mut out);
    }
    out
}

// ---- the file's schema -------------------------------------------------------------------

macro_rules! bounded {
    ($(#[$doc:meta])* $name:ident, $lo:expr, $hi:expr, $what:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        struct $name(f64);
        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = f64::deserialize(d)?;
                if !v.is_finite() || !(($lo..=$hi).contains(&v)) {
                    return Err(serde::de::Error::custom(format!(
                        "{v} is out of range: {} must be {}", $what, stringify!($lo..=$hi).replace(" ", "")
                    )));
                }
                Ok(Self(v))
            }
        }
    };
}

bounded!(/** Any finite number. */ Finite, f64::MIN, f64::MAX, "a finite number");
bounded!(/** A colour channel. */ Channel, 0.0, 1.0, "a colour channel");
bounded!(/** Shininess. */ Shininess, 0.0, 10000.0, "shininess");
bounded!(/** Spot exponent. */ SpotExponent, 0.0, 500.0, "the spot exponent");
bounded!(/** Spot opening (degrees). */ Opening, 0.0, 360.0, "the spot opening angle (degrees)");
bounded!(/** Halo thickness. */ Thickness, 0.0, 10.0, "the halo thickness");
bounded!(/** Pitch. */ Pitch, -89.0, 89.0, "the pitch (degrees)");
bounded!(/** Field of view. */ Fov, 1.0, 179.0, "the vertical field of view (degrees)");

fn fin3(v: [Finite; 3]) -> [f64; 3] {
    v.map(|x| x.0)
}
fn col3(v: [Channel; 3]) -> [f64; 3] {
    v.map(|x| x.0)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: Option<String>,
    size: Spanned<[u32; 2]>,
    clear_color: Option<[Channel; 4]>,
    camera: Spanned<CameraFile>,
    lighting: Option<Spanned<LightingFile>>,
    #[serde(default)]
    materials: BTreeMap<String, Spanned<MaterialFile>>,
    objects: Spanned<Vec<Spanned<ObjectFile>>>,
    /// The cube-map sky (`crate::sky`).
    sky: Option<Spanned<crate::sky::SkyFile>>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum CameraMode {
    Orbit,
    Fixed,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    mode: CameraMode,
    target: Option<[Finite; 3]>,
    position: Option<[Finite; 3]>,
    yaw: Option<Finite>,
    pitch: Option<Pitch>,
    scroll_level: Option<Spanned<u32>>,
    player: Option<Spanned<String>>,
    fov_y: Option<Fov>,
    near: Option<Spanned<Finite>>,
    far: Option<Spanned<Finite>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightingFile {
    shading: Option<Shading>,
    global_ambient: Option<[Channel; 3]>,
    blinn: Option<bool>,
    spotlight: Option<bool>,
    direct3d: Option<bool>,
    spot_exponent: Option<SpotExponent>,
    spot_opening: Option<Opening>,
    material: Option<MaterialValues>,
    lights: Spanned<Vec<LightFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialValues {
    emission: Option<[Channel; 3]>,
    ambient: Option<[Channel; 3]>,
    diffuse: Option<[Channel; 3]>,
    specular: Option<[Channel; 3]>,
    shininess: Option<Shininess>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    name: String,
    ambient: [Channel; 3],
    diffuse: [Channel; 3],
    specular: [Channel; 3],
    position: [Finite; 3],
    orientation: [Finite; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    lit: bool,
    color: Option<[Channel; 4]>,
    texture: Option<Spanned<String>>,
    diffuse_map: Option<Spanned<String>>,
    specular_map: Option<Spanned<String>>,
    /// The sampler state of its textures (default the contract's: linear, linear mipmaps,
    /// repeat).
    sampler: Option<Sampler>,
}

// How the file defines a mesh, also at its old path here (`scene::file::MeshSpec`).
pub use crate::model::MeshSpec;

mod write;
pub use write::{to_toml, WriteError};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    name: String,
    mesh: Spanned<MeshSpec>,
    material: Option<Spanned<String>>,
    role: Option<Role>,
    light: Option<Spanned<String>>,
    translation: Option<[Finite; 3]>,
    rotation: Option<[Finite; 3]>,
    scale: Option<Spanned<ScaleFile>>,
    halo: Option<Spanned<HaloFile>>,
    visible: Option<bool>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ScaleFile {
    Uniform(f64),
    PerAxis([f64; 3]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HaloFile {
    color: [Channel; 3],
    /// Ally (shows through everything) or enemy; `see_through`, the key's old name, still reads.
    #[serde(alias = "see_through")]
    ally: bool,
    thickness: Option<Thickness>,
}

// ---- loading -------------------------------------------------------------------------------

/// Loads a scene file with its meshes and textures.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        kind: ErrorKind::Io,
        file: path.to_path_buf(),
        line: None,
        column: None,
        field: None,
        message: format!("cannot read the scene file: {e}"),
    })?;
    parse(path, &text)
}

/// Parses scene text as if it were the file `path` (relative paths resolve beside it).
pub fn parse(path: &Path, text: &str) -> Result<Scene, SceneError> {
    let src = Source { path, text };
    let file: SceneFile = toml::from_str(text).map_err(|e| {
        let span = e.span();
        let message = e.message().trim().to_string();
        // An unknown key: point at the key itself, named by its full path.
        if let Some(k) = src.unknown_key(span.as_ref(), &message) {
            return src.error(ErrorKind::Invalid, k.span, Some(k.path), message);
        }
        let field = span.as_ref().and_then(|s| src.field_at(s.start));
        src.error(ErrorKind::Invalid, span, field, message)
    })?;
    Resolver { src: &src, dir: path.parent().unwrap_or(Path::new(".")).to_path_buf(), meshes: vec![], mesh_keys: vec![], textures: vec![], texture_keys: vec![] }
        .resolve(file)
}

struct Resolver<'a> {
    src: &'a Source<'a>,
    dir: PathBuf,
    meshes: Vec<MeshAsset>,
    mesh_keys: Vec<MeshSpec>,
    textures: Vec<Texture>,
    /// One texture per file and sampler state (an OpenGL texture object carries its sampler
    /// state, so one image sampled two ways is two textures).
    texture_keys: Vec<(PathBuf, Sampler)>,
}

impl Resolver<'_> {
    fn texture(&mut self, path: &Spanned<String>, field: String, sampler: Sampler) -> Result<usize, SceneError> {
        let full = self.dir.join(path.get_ref());
        if let Some(i) = self.texture_keys.iter().position(|(k, s)| *k == full && *s == sampler) {
            return Ok(i);
        }
        let tex = match self.texture_keys.iter().position(|(k, _)| *k == full) {
            Some(i) => self.textures[i].clone(),
            None => Texture::load(&full).map_err(|e| {
                self.src.error(ErrorKind::Asset, Some(path.span()), Some(field), format!("{}: {e}", full.display()))
            })?,
        };
        self.textures.push(tex.with_sampler(sampler));
        self.texture_keys.push((full, sampler));
        Ok(self.textures.len() - 1)
    }

    fn mesh(&mut self, def: &Spanned<MeshSpec>, field: String) -> Result<usize, SceneError> {
        let mut key = def.get_ref().clone();
        if let MeshSpec::Obj { path, .. } = &mut key {
            *path = self.dir.join(&*path).to_string_lossy().into_owned();
        }
        if let Some(i) = self.mesh_keys.iter().position(|k| *k == key) {
            return Ok(i);
        }
        let bad = |msg: String| self.src.error(ErrorKind::Asset, Some(def.span()), Some(field.clone()), msg);
        let (name, mesh, report) = match &key {
            MeshSpec::Obj { path, normals } => {
                let p = Path::new(path);
                if !p.is_file() {
                    return Err(self.src.error(ErrorKind::Io, Some(def.span()), Some(field + ".path"), format!("no such file: {}", p.display())));
                }
                let (m, r) = Mesh::load_obj_with(p, normals.unwrap_or_default()).map_err(|e| bad(format!("{}: {e}", p.display())))?;
                let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                (name, m, r)
            }
            MeshSpec::Sphere { segments, rings } => {
                if !(3..=4096).contains(segments) || !(2..=4096).contains(rings) {
                    return Err(bad(format!("sphere needs 3..=4096 segments and 2..=4096 rings, got {segments} and {rings}")));
                }
                (format!("sphere {segments}x{rings}"), primitives::uv_sphere(*segments, *rings), Default::default())
            }
            MeshSpec::Cube {} => ("cube".into(), primitives::cube(), Default::default()),
            MeshSpec::Plane { size, divisions, uv_repeat } => {
                let d = divisions.unwrap_or(1);
                let rep = uv_repeat.unwrap_or(1.0);
                if !(size.is_finite() && *size > 0.0) || !(1..=1024).contains(&d) || !rep.is_finite() {
                    return Err(bad("plane needs a positive size, 1..=1024 divisions and a finite uv_repeat".into()));
                }
                (format!("plane {size}"), primitives::plane(*size, d, rep), Default::default())
            }
            MeshSpec::Ground {} => ("ground".into(), primitives::ground(), Default::default()),
            MeshSpec::Rock { seed, roughness } => {
                let r = roughness.unwrap_or(0.25);
                if !(0.0..=0.9).contains(&r) {
                    return Err(bad(format!("rock roughness must be within 0..=0.9, got {r}")));
                }
                (format!("rock {seed}"), primitives::rock(*seed, r), Default::default())
            }
            MeshSpec::GlassWall {} => ("glass wall".into(), primitives::glass_wall(), Default::default()),
            MeshSpec::Skybox {} => ("skybox".into(), primitives::skybox(), Default::default()),
        };
        let report = if matches!(key, MeshSpec::Obj { .. }) {
            report
        } else {
            crate::mesh::MeshReport { vertices: mesh.positions.len(), triangles: mesh.indices.len(), ..Default::default() }
        };
        self.meshes.push(MeshAsset { name, mesh, report, source: Some(key.clone()) });
        self.mesh_keys.push(key);
        Ok(self.meshes.len() - 1)
    }

    fn resolve(mut self, f: SceneFile) -> Result<Scene, SceneError> {
        let src = self.src;
        let [w, h] = *f.size.get_ref();
        if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
            return src.invalid(f.size.span(), "size", format!("{w}x{h} is out of range: width and height must be 1..=16384"));
        }

        // Lighting block.
        let lighting = match &f.lighting {
            None => None,
            Some(l) => {
                let l = l.get_ref();
                let n = l.lights.get_ref().len();
                if n != 3 {
                    return src.invalid(l.lights.span(), "lighting.lights", format!("the lighting block has exactly 3 lights, this file gives {n}"));
                }
                let m = l.material.as_ref();
                let d = LitMaterial::default();
                Some(Lighting {
                    shading: l.shading.unwrap_or(Shading::Phong),
                    global_ambient: l.global_ambient.map_or([0.2; 3], col3),
                    blinn: l.blinn.unwrap_or(false),
                    spot: Lighting::spot_model(l.spotlight.unwrap_or(false), l.direct3d.unwrap_or(false)),
                    direct3d: l.direct3d.unwrap_or(false),
                    spot_exponent: l.spot_exponent.map_or(1.0, |v| v.0),
                    spot_opening: l.spot_opening.map_or(20.0, |v| v.0),
                    material: LitMaterial {
                        emission: m.and_then(|m| m.emission).map_or(d.emission, col3),
                        ambient: m.and_then(|m| m.ambient).map_or(d.ambient, col3),
                        diffuse: m.and_then(|m| m.diffuse).map_or(d.diffuse, col3),
                        specular: m.and_then(|m| m.specular).map_or(d.specular, col3),
                        shininess: m.and_then(|m| m.shininess.map(|s| s.0)).unwrap_or(d.shininess),
                    },
                    lights: l
                        .lights
                        .get_ref()
                        .iter()
                        .map(|l| Light {
                            name: l.name.clone(),
                            ambient: col3(l.ambient),
                            diffuse: col3(l.diffuse),
                            specular: col3(l.specular),
                            position: fin3(l.position),
                            orientation: l.orientation.map(|x| x.0),
                        })
                        .collect(),
                })
            }
        };

        // Materials.
        let mut materials = vec![];
        let mut material_names = vec![];
        for (name, m) in &f.materials {
            let span = m.span();
            let field = format!("materials.{name}");
            let mf = m.get_ref();
            let sampler = mf.sampler.unwrap_or_default();
            let kind = if mf.lit {
                if mf.color.is_some() || mf.texture.is_some() {
                    return src.invalid(span, field, "a lit material takes its colours from the lighting block: use diffuse_map / specular_map, not color / texture");
                }
                if lighting.is_none() {
                    return src.invalid(span, field, "a lit material needs a [lighting] block");
                }
                MaterialKind::Lit {
                    diffuse_map: mf.diffuse_map.as_ref().map(|p| self.texture(p, format!("{field}.diffuse_map"), sampler)).transpose()?,
                    specular_map: mf.specular_map.as_ref().map(|p| self.texture(p, format!("{field}.specular_map"), sampler)).transpose()?,
                }
            } else {
                if mf.diffuse_map.is_some() || mf.specular_map.is_some() {
                    return src.invalid(span, field, "lightmaps belong to lit materials: use texture for an unlit one");
                }
                MaterialKind::Unlit {
                    color: mf.color.map_or([1.0; 4], |c| c.map(|x| x.0)),
                    texture: mf.texture.as_ref().map(|p| self.texture(p, format!("{field}.texture"), sampler)).transpose()?,
                }
            };
            materials.push(Material { name: name.clone(), kind });
            material_names.push(name.clone());
        }

        // Objects.
        let mut objects: Vec<Object> = vec![];
        let mut halos = 0;
        if f.objects.get_ref().is_empty() {
            return src.invalid(f.objects.span(), "objects", "a scene needs at least one object");
        }
        for (i, o) in f.objects.get_ref().iter().enumerate() {
            let span = o.span();
            let o = o.get_ref();
            let field = format!("objects[{i}]");
            if objects.iter().any(|p| p.name == o.name) {
                return src.invalid(span, format!("{field}.name"), format!("two objects are named {:?}", o.name));
            }
            let role = o.role.unwrap_or(Role::Opaque);
            let light = match (&o.light, role) {
                (Some(l), Role::LightMarker) => {
                    let Some(lt) = &lighting else {
                        return src.invalid(l.span(), format!("{field}.light"), "a light marker needs a [lighting] block");
                    };
                    match lt.lights.iter().position(|x| x.name == *l.get_ref()) {
                        Some(k) => Some(k),
                        None => {
                            let names: Vec<_> = lt.lights.iter().map(|x| x.name.as_str()).collect();
                            return src.invalid(l.span(), format!("{field}.light"), format!("no light named {:?} (lights: {})", l.get_ref(), names.join(", ")));
                        }
                    }
                }
                (None, Role::LightMarker) => return src.invalid(span, format!("{field}.light"), "a light_marker names its light"),
                (Some(l), _) => return src.invalid(l.span(), format!("{field}.light"), "only a light_marker names a light"),
                (None, _) => None,
            };
            let material = match (&o.material, role) {
                (Some(m), _) => match material_names.iter().position(|n| n == m.get_ref()) {
                    Some(k) => k,
                    None => {
                        return src.invalid(m.span(), format!("{field}.material"), format!("no material named {:?} (materials: {})", m.get_ref(), material_names.join(", ")))
                    }
                },
                (None, Role::LightMarker) => {
                    // Markers are emissive in their light's colour: give them a plain material.
                    if let Some(k) = material_names.iter().position(|n| n == "__marker") {
                        k
                    } else {
                        materials.push(Material { name: "__marker".into(), kind: MaterialKind::Unlit { color: [1.0; 4], texture: None } });
                        material_names.push("__marker".into());
                        materials.len() - 1
                    }
                }
                (None, _) => return src.invalid(span, format!("{field}.material"), "an object needs a material"),
            };
            if role == Role::Glass && matches!(materials[material].kind, MaterialKind::Lit { .. }) {
                return src.invalid(span, format!("{field}.material"), "glass is unlit: give it an unlit material");
            }
            let halo = match &o.halo {
                None => None,
                Some(hf) => {
                    halos += 1;
                    if halos > MAX_HALOS {
                        return src.invalid(hf.span(), format!("{field}.halo"), format!("at most {MAX_HALOS} objects can have halos (one stencil bit each); this is the {halos}th"));
                    }
                    if role != Role::Opaque {
                        return src.invalid(hf.span(), format!("{field}.halo"), "only opaque objects can have halos");
                    }
                    let h = hf.get_ref();
                    Some(Halo { color: col3(h.color), ally: h.ally, thickness: h.thickness.map_or(HALO_THICKNESS, |t| t.0) })
                }
            };
            let scale = match &o.scale {
                None => [1.0; 3],
                Some(s) => {
                    let v = match s.get_ref() {
                        ScaleFile::Uniform(u) => [*u; 3],
                        ScaleFile::PerAxis(a) => *a,
                    };
                    if v.iter().any(|x| !x.is_finite()) {
                        return src.invalid(s.span(), format!("{field}.scale"), "scale must be finite");
                    }
                    v
                }
            };
            let mesh = self.mesh(&o.mesh, format!("{field}.mesh"))?;
            objects.push(Object {
                name: o.name.clone(),
                mesh,
                material,
                role,
                transform: Transform {
                    translation: o.translation.map_or([0.0; 3], fin3),
                    rotation: o.rotation.map_or([0.0; 3], fin3),
                    scale,
                },
                halo,
                light,
                visible: o.visible.unwrap_or(true),
            });
        }

        // Camera.
        let c = f.camera.get_ref();
        let cspan = f.camera.span();
        let rig = match c.mode {
            CameraMode::Orbit => {
                let Some(target) = c.target else { return src.invalid(cspan, "camera.target", "an orbit camera needs a target") };
                if c.position.is_some() {
                    return src.invalid(cspan, "camera.position", "an orbit camera is placed by target, yaw, pitch and scroll_level, not position");
                }
                let scroll_level = match &c.scroll_level {
                    None => 8,
                    Some(s) if crate::camera::SCROLL_LEVELS.contains(s.get_ref()) => *s.get_ref(),
                    Some(s) => return src.invalid(s.span(), "camera.scroll_level", format!("{} is out of range: the wheel level is 1..=12", s.get_ref())),
                };
                CameraRig::Orbit { target: fin3(target), yaw: c.yaw.map_or(0.0, |v| v.0), pitch: c.pitch.map_or(0.0, |v| v.0), scroll_level }
            }
            CameraMode::Fixed => {
                let (Some(position), Some(target)) = (c.position, c.target) else {
                    return src.invalid(cspan, "camera", "a fixed camera needs position and target");
                };
                if c.yaw.is_some() || c.pitch.is_some() || c.scroll_level.is_some() || c.player.is_some() {
                    return src.invalid(cspan, "camera", "yaw, pitch, scroll_level and player belong to the orbit camera");
                }
                let (p, t) = (fin3(position), fin3(target));
                if p == t {
                    return src.invalid(cspan, "camera.target", "a fixed camera's target must differ from its position");
                }
                CameraRig::Fixed { position: p, target: t }
            }
        };
        let mut camera = Camera::new(rig);
        if let Some(fov) = c.fov_y {
            camera.fov_y_degrees = fov.0;
        }
        if let Some(n) = &c.near {
            camera.near = n.get_ref().0;
        }
        if let Some(fr) = &c.far {
            camera.far = fr.get_ref().0;
        }
        if !(camera.near > 0.0 && camera.far > camera.near) {
            let span = c.near.as_ref().map_or(cspan.clone(), |n| n.span());
            return src.invalid(span, "camera.near", format!("need 0 < near < far, got near {} and far {}", camera.near, camera.far));
        }
        let player = match &c.player {
            None => None,
            Some(p) => match objects.iter().position(|o| o.name == *p.get_ref()) {
                Some(k) => Some(k),
                None => return src.invalid(p.span(), "camera.player", format!("no object named {:?}", p.get_ref())),
            },
        };

        // Sky.
        let sky = match &f.sky {
            None => None,
            Some(s) => {
                let dir = &self.dir;
                let load = |p: &str| {
                    let full = dir.join(p);
                    crate::texture::Image::load_png(&full).map(|img| (full.clone(), img)).map_err(|e| format!("{}: {e}", full.display()))
                };
                match s.get_ref().resolve(load) {
                    Ok(sky) => Some(sky),
                    Err((span, field, message)) => {
                        let kind = if message.contains("cannot load image") { ErrorKind::Asset } else { ErrorKind::Invalid };
                        return Err(src.error(kind, Some(span.unwrap_or(s.span())), Some(field), message));
                    }
                }
            }
        };

        let name = f.name.clone().unwrap_or_else(|| {
            src.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into())
        });
        let mut scene = Scene {
            name,
            source: src.path.to_path_buf(),
            size: [w, h],
            clear_color: f.clear_color.map_or([1.0; 4], |c| c.map(|x| x.0)),
            camera,
            lighting,
            materials,
            objects,
            meshes: self.meshes,
            textures: self.textures,
            player,
            formula: crate::formula::Formula::STATEMENT,
            sky,
        };
        scene.sync_player();
        Ok(scene)
    }
}
