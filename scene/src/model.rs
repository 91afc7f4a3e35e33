//! The resolved scene: what a scene file describes, with meshes and textures loaded and every
//! reference checked. Both renderers read this and nothing else.

use glam::{DMat3, DMat4, DQuat, DVec3, EulerRot};
use std::path::PathBuf;

use crate::camera::Camera;
use crate::lighting::Lighting;
use crate::mesh::{Mesh, MeshReport};
use crate::texture::Texture;

/// A loaded scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Name (from the file, else its stem).
    pub name: String,
    /// The scene file it came from (empty for scenes built in code).
    pub source: PathBuf,
    /// Render size `[width, height]`.
    pub size: [u32; 2],
    /// Clear colour (the original's is white).
    pub clear_color: [f64; 4],
    /// Camera.
    pub camera: Camera,
    /// The lighting block, present when some object is lit.
    pub lighting: Option<Lighting>,
    /// Materials, referenced by index.
    pub materials: Vec<Material>,
    /// Objects in file order (the draw order within each pass).
    pub objects: Vec<Object>,
    /// Meshes, referenced by index; an OBJ or primitive used twice is loaded once.
    pub meshes: Vec<MeshAsset>,
    /// Textures, referenced by index.
    pub textures: Vec<Texture>,
    /// The object that is the player's model: it stands at the orbit camera's target, turned
    /// with its yaw, and is hidden in first person.
    pub player: Option<usize>,
    /// The constants of the annex's formulas (the statement's unless a parameter sets one:
    /// `crate::params`).
    pub formula: crate::formula::Formula,
    /// The cube-map sky, if the scene has one (`crate::sky`).
    pub sky: Option<crate::sky::Sky>,
}

/// A mesh and what loading it found.
#[derive(Clone, Debug)]
pub struct MeshAsset {
    /// What it is (file name or primitive with parameters), for reports.
    pub name: String,
    /// The mesh.
    pub mesh: Mesh,
    /// Validation report.
    pub report: MeshReport,
    /// How the scene file defined it (OBJ paths made absolute), so that the scene can be
    /// written back ([`crate::file::to_toml`]); `None` for a mesh built in code.
    pub source: Option<MeshSpec>,
}

/// An object's `mesh = { kind = … }` as the file gives it: an OBJ file or a generated
/// primitive with its parameters. Kept in each [`MeshAsset`] (`source`) so that a scene can be
/// written back ([`crate::file::to_toml`]).
#[derive(serde::Deserialize, serde::Serialize, Debug, Clone, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MeshSpec {
    /// An OBJ file (relative to the scene file; absolute once loaded).
    Obj {
        /// Path of the OBJ file.
        path: String,
        /// What loading does with the file's normals.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        normals: Option<crate::mesh::NormalPolicy>,
    },
    /// [`crate::primitives::uv_sphere`].
    Sphere {
        /// Segments around the axis.
        segments: u32,
        /// Rings from pole to pole.
        rings: u32,
    },
    /// [`crate::primitives::cube`].
    Cube {},
    /// [`crate::primitives::plane`].
    Plane {
        /// Edge length.
        size: f32,
        /// Subdivisions per edge (default 1).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        divisions: Option<u32>,
        /// Texture repeats across the plane (default 1).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        uv_repeat: Option<f32>,
    },
    /// [`crate::primitives::ground`].
    Ground {},
    /// [`crate::primitives::rock`].
    Rock {
        /// Noise seed.
        seed: u32,
        /// Roughness (default 0.25).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        roughness: Option<f32>,
    },
    /// [`crate::primitives::glass_wall`].
    GlassWall {},
    /// [`crate::primitives::skybox`].
    Skybox {},
}

/// How an object is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Depth-tested and written, back faces culled.
    Opaque,
    /// Alpha-blended after every opaque object, both sides visible.
    Glass,
    /// Shows a light's position, emissive in the light's diffuse colour.
    LightMarker,
}

/// A material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name in the file.
    pub name: String,
    /// Lit or unlit.
    pub kind: MaterialKind,
}

/// Lit by the lighting block, or a plain colour.
#[derive(Clone, Debug, PartialEq)]
pub enum MaterialKind {
    /// Shaded with the lighting block's material and the scene's shading model.
    Lit {
        /// Texture index of the diffuse map (on ambient and diffuse terms; alpha discard).
        diffuse_map: Option<usize>,
        /// Texture index of the one-channel specular map (red channel, on the specular term).
        specular_map: Option<usize>,
    },
    /// `texture × color` (alpha discard below 0.3 where textured).
    Unlit {
        /// RGBA colour; for glass, alpha multiplies the texture's.
        color: [f64; 4],
        /// Texture index.
        texture: Option<usize>,
    },
}

/// A halo drawn around an object with the stencil buffer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Halo {
    /// Flat RGB colour.
    pub color: [f64; 3],
    /// Ally (true): shows through everything. Enemy (false): only where nothing hides it.
    pub ally: bool,
    /// Inflation along the normalized object normal, object space (the original's 0.1).
    pub thickness: f64,
}

/// Default halo inflation.
pub const HALO_THICKNESS: f64 = 0.1;
/// At most this many halo objects (one stencil bit each).
pub const MAX_HALOS: usize = 8;

/// Translation, rotation (degrees, applied about x, then y, then z) and scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// World translation.
    pub translation: [f64; 3],
    /// Rotation in degrees: `Rz · Ry · Rx`.
    pub rotation: [f64; 3],
    /// Scale per axis (may be zero or negative: the normal matrix is defined for both).
    pub scale: [f64; 3],
}

impl Default for Transform {
    fn default() -> Self {
        Self { translation: [0.0; 3], rotation: [0.0; 3], scale: [1.0; 3] }
    }
}

impl Transform {
    /// `world_from_object = T · Rz · Ry · Rx · S`.
    pub fn world_from_object(&self) -> DMat4 {
        let [rx, ry, rz] = self.rotation.map(f64::to_radians);
        let q = DQuat::from_euler(EulerRot::ZYX, rz, ry, rx);
        DMat4::from_scale_rotation_translation(DVec3::from(self.scale), q, DVec3::from(self.translation))
    }
}

/// An object of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Name in the file.
    pub name: String,
    /// Mesh index.
    pub mesh: usize,
    /// Material index (unused by light markers).
    pub material: usize,
    /// Role.
    pub role: Role,
    /// Transform (a light marker's translation is its light's position).
    pub transform: Transform,
    /// Halo, if any.
    pub halo: Option<Halo>,
    /// For light markers, the light's index.
    pub light: Option<usize>,
    /// Hidden objects are not drawn (the player's model in first person, or a panel toggle).
    pub visible: bool,
}

impl Scene {
    /// `world_from_object` of object `i` (light markers follow their light).
    pub fn world_from_object(&self, i: usize) -> DMat4 {
        let o = &self.objects[i];
        let mut t = o.transform;
        if let (Some(l), Some(lighting)) = (o.light, &self.lighting) {
            t.translation = lighting.lights[l].position;
        }
        t.world_from_object()
    }

    /// `view_from_object` and its normal matrix, both in f64.
    pub fn view_from_object(&self, i: usize) -> (DMat4, DMat3) {
        let m = self.camera.view_from_world() * self.world_from_object(i);
        (m, crate::camera::normal_matrix(DMat3::from_mat4(m)))
    }

    /// Moves the player's model to the camera (see [`Scene::player`]).
    pub fn sync_player(&mut self) {
        let Some(p) = self.player else { return };
        if let crate::camera::CameraRig::Orbit { target, yaw, .. } = self.camera.rig {
            let first_person = self.camera.is_first_person();
            let o = &mut self.objects[p];
            o.transform.translation = target;
            o.transform.rotation = [0.0, yaw + 180.0, 0.0];
            o.visible = !first_person;
        }
    }

    /// Aspect ratio of the render size.
    pub fn aspect(&self) -> f64 {
        self.size[0] as f64 / self.size[1] as f64
    }

    /// The material of object `i`.
    pub fn material_of(&self, i: usize) -> &Material {
        &self.materials[self.objects[i].material]
    }

    /// The objects that are drawn.
    pub fn visible_objects(&self) -> impl Iterator<Item = (usize, &Object)> {
        self.objects.iter().enumerate().filter(|(_, o)| o.visible)
    }

    /// How object `i` is coloured, the rule both renderers follow: a light marker (role
    /// `light_marker` with a light, in a scene with lighting) is its light's diffuse colour,
    /// whatever its material; every other object is its material.
    pub fn surface_of(&self, i: usize) -> ObjectMaterial {
        let o = &self.objects[i];
        if let (Role::LightMarker, Some(l), Some(lighting)) = (o.role, o.light, &self.lighting) {
            return ObjectMaterial::Marker { color: lighting.lights[l].diffuse };
        }
        match self.material_of(i).kind {
            MaterialKind::Lit { diffuse_map, specular_map } => ObjectMaterial::Lit { diffuse_map, specular_map },
            MaterialKind::Unlit { color, texture } => ObjectMaterial::Unlit { color, texture },
        }
    }

    /// [`Scene::surface_of`] of every object, in file order.
    pub fn surfaces(&self) -> Vec<ObjectMaterial> {
        (0..self.objects.len()).map(|i| self.surface_of(i)).collect()
    }
}

/// How an object is coloured, resolved from its role, light and material
/// ([`Scene::surface_of`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ObjectMaterial {
    /// The lighting equation with optional maps (texture indices).
    Lit {
        /// Diffuse map.
        diffuse_map: Option<usize>,
        /// Specular map.
        specular_map: Option<usize>,
    },
    /// `texture × color`.
    Unlit {
        /// RGBA colour.
        color: [f64; 4],
        /// Texture.
        texture: Option<usize>,
    },
    /// A light marker: its light's diffuse colour, unlit.
    Marker {
        /// The colour.
        color: [f64; 3],
    },
}

impl ObjectMaterial {
    /// The colour an unlit draw multiplies its texture (if any) by: the unlit colour, a
    /// marker's light colour with alpha 1, white for lit objects (unused there).
    pub fn unlit_color(&self) -> [f64; 4] {
        match *self {
            ObjectMaterial::Marker { color } => [color[0], color[1], color[2], 1.0],
            ObjectMaterial::Unlit { color, .. } => color,
            ObjectMaterial::Lit { .. } => [1.0; 4],
        }
    }
}
