//! The lighting block: a `#[repr(C)]` mirror of the original's std140 uniform block (336
//! bytes), shared by every lit pipeline of the realtime renderer and read back by the reference.

use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec3};

use crate::real::{Real, V3};
use crate::shading::{spot_cos_cutoff, ShadingLight, ShadingMaterial, ShadingSettings, SpotModel};

/// Size of the block in bytes (std140).
pub const LIGHTING_BLOCK_SIZE: usize = 336;

/// `struct Material` of the WGSL block.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialRaw {
    /// offset 0
    pub emission: [f32; 3],
    /// std140 padding of the vec3
    pub _pad0: f32,
    /// offset 16
    pub ambient: [f32; 3],
    /// padding
    pub _pad1: f32,
    /// offset 32
    pub diffuse: [f32; 3],
    /// padding
    pub _pad2: f32,
    /// offset 48
    pub specular: [f32; 3],
    /// offset 60
    pub shininess: f32,
}

/// `struct Light` of the WGSL block (80 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightRaw {
    /// offset 0
    pub ambient: [f32; 3],
    /// padding
    pub _pad0: f32,
    /// offset 16
    pub diffuse: [f32; 3],
    /// padding
    pub _pad1: f32,
    /// offset 32
    pub specular: [f32; 3],
    /// padding
    pub _pad2: f32,
    /// offset 48, world space
    pub position: [f32; 3],
    /// padding
    pub _pad3: f32,
    /// offset 64, world space, unit
    pub spot_direction: [f32; 3],
    /// padding
    pub _pad4: f32,
}

/// `struct LightingBlock` of the WGSL block (336 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightingBlockRaw {
    /// offset 0
    pub material: MaterialRaw,
    /// offset 64 + 80·i
    pub lights: [LightRaw; 3],
    /// offset 304
    pub light_model_ambient: [f32; 3],
    /// offset 316 (bool)
    pub use_blinn: u32,
    /// offset 320 (bool)
    pub use_spotlight: u32,
    /// offset 324 (bool)
    pub use_direct3d: u32,
    /// offset 328
    pub spot_exponent: f32,
    /// offset 332, degrees
    pub spot_opening_angle: f32,
}

const _: () = assert!(std::mem::size_of::<LightingBlockRaw>() == LIGHTING_BLOCK_SIZE);

/// One light of the lighting scene, world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// Name from the file (e.g. "red").
    pub name: String,
    /// Ambient colour.
    pub ambient: [f64; 3],
    /// Diffuse colour (also the colour of its marker).
    pub diffuse: [f64; 3],
    /// Specular colour.
    pub specular: [f64; 3],
    /// World position.
    pub position: [f64; 3],
    /// Orientation in degrees (`[a, b]`: `Ry(b)·Rx(a)` applied to (0, −1, 0)).
    pub orientation: [f64; 2],
}

impl Light {
    /// Unit world-space spot direction.
    pub fn spot_direction(&self) -> DVec3 {
        crate::camera::spot_direction(self.orientation)
    }
}

/// The lit material (the block's `material`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LitMaterial {
    /// Emission.
    pub emission: [f64; 3],
    /// Ambient.
    pub ambient: [f64; 3],
    /// Diffuse.
    pub diffuse: [f64; 3],
    /// Specular.
    pub specular: [f64; 3],
    /// Shininess, 0..=1000 in the panel, ≥ 0 in files.
    pub shininess: f64,
}

impl Default for LitMaterial {
    /// The original's defaults.
    fn default() -> Self {
        Self { emission: [0.0; 3], ambient: [0.8; 3], diffuse: [0.8; 3], specular: [1.0; 3], shininess: 100.0 }
    }
}

/// Shading model of lit objects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shading {
    /// Once per face, at the centroid.
    Flat,
    /// Per vertex, interpolated.
    Gouraud,
    /// Per fragment.
    Phong,
}

impl Shading {
    /// All models, cheapest first.
    pub const ALL: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }
}

/// Everything of the lighting block plus the shading model.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting {
    /// Shading model of lit objects.
    pub shading: Shading,
    /// `light_model_ambient`.
    pub global_ambient: [f64; 3],
    /// Blinn highlights.
    pub blinn: bool,
    /// Spot model (`use_spotlight`, `use_direct3d`): [`Lighting::spot_model`] of the two
    /// checkboxes.
    pub spot: SpotModel,
    /// The Direct3D checkbox as written. The original's checkboxes are independent: with
    /// spotlights off this one is kept (a saved scene keeps it) but has no effect, and `spot`
    /// is [`SpotModel::Off`].
    pub direct3d: bool,
    /// Spot exponent 0..=500.
    pub spot_exponent: f64,
    /// Spot opening in degrees 0..=360.
    pub spot_opening: f64,
    /// The material.
    pub material: LitMaterial,
    /// Exactly three lights.
    pub lights: Vec<Light>,
}

fn f3(v: [f64; 3]) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

impl Lighting {
    /// The spot model of the original's two checkboxes: off without spotlights, whatever the
    /// Direct3D box says.
    pub fn spot_model(spotlight: bool, direct3d: bool) -> SpotModel {
        match (spotlight, direct3d) {
            (false, _) => SpotModel::Off,
            (true, false) => SpotModel::OpenGl,
            (true, true) => SpotModel::Direct3D,
        }
    }

    /// Whether the Direct3D box is checked with spotlights off, where it changes nothing.
    pub fn direct3d_has_no_effect(&self) -> bool {
        self.direct3d && self.spot == SpotModel::Off
    }

    /// The std140 block for the GPU.
    pub fn to_raw(&self) -> LightingBlockRaw {
        let m = &self.material;
        let mut lights = [LightRaw::default(); 3];
        for (raw, l) in lights.iter_mut().zip(&self.lights) {
            *raw = LightRaw {
                ambient: f3(l.ambient),
                diffuse: f3(l.diffuse),
                specular: f3(l.specular),
                position: f3(l.position),
                spot_direction: f3(l.spot_direction().to_array()),
                ..Default::default()
            };
        }
        LightingBlockRaw {
            material: MaterialRaw {
                emission: f3(m.emission),
                ambient: f3(m.ambient),
                diffuse: f3(m.diffuse),
                specular: f3(m.specular),
                shininess: m.shininess as f32,
                ..Default::default()
            },
            lights,
            light_model_ambient: f3(self.global_ambient),
            use_blinn: self.blinn as u32,
            use_spotlight: (self.spot != SpotModel::Off) as u32,
            use_direct3d: (self.spot == SpotModel::Direct3D) as u32,
            spot_exponent: self.spot_exponent as f32,
            spot_opening_angle: self.spot_opening as f32,
        }
    }

    /// The material in the precision `T`.
    pub fn shading_material<T: Real>(&self) -> ShadingMaterial<T> {
        let m = &self.material;
        ShadingMaterial {
            emission: V3::from_f64(m.emission),
            ambient: V3::from_f64(m.ambient),
            diffuse: V3::from_f64(m.diffuse),
            specular: V3::from_f64(m.specular),
            shininess: T::from_f64(m.shininess),
        }
    }

    /// The lights moved into view space, in the precision `T`.
    pub fn shading_lights<T: Real>(&self, view_from_world: &DMat4) -> Vec<ShadingLight<T>> {
        self.lights
            .iter()
            .map(|l| {
                let p = view_from_world.transform_point3(DVec3::from(l.position));
                let d = view_from_world.transform_vector3(-l.spot_direction());
                let d = V3::<f64>::from_f64(d.to_array());
                ShadingLight {
                    ambient: V3::from_f64(l.ambient),
                    diffuse: V3::from_f64(l.diffuse),
                    specular: V3::from_f64(l.specular),
                    position: V3::from_f64(p.to_array()),
                    spot_axis: V3::from_f64(crate::shading::safe_normalize(d).to_f64()),
                }
            })
            .collect()
    }

    /// Switches and spot parameters, in the precision `T`, with the annex's constants `formula`
    /// (`Scene::formula`).
    pub fn shading_settings<T: Real>(&self, formula: &crate::formula::Formula) -> ShadingSettings<T> {
        ShadingSettings {
            global_ambient: V3::from_f64(self.global_ambient),
            blinn: self.blinn,
            spot: self.spot,
            spot_exponent: T::from_f64(self.spot_exponent),
            cos_cutoff: spot_cos_cutoff(T::from_f64(self.spot_opening)),
            d3d_exponent: [formula.d3d_exponent_base, formula.d3d_exponent_slope],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::offset_of;

    #[test]
    fn lighting_block_layout_matches_std140() {
        assert_eq!(std::mem::size_of::<LightingBlockRaw>(), 336);
        assert_eq!(std::mem::size_of::<LightRaw>(), 80);
        assert_eq!(offset_of!(LightingBlockRaw, material) + offset_of!(MaterialRaw, emission), 0);
        assert_eq!(offset_of!(MaterialRaw, ambient), 16);
        assert_eq!(offset_of!(MaterialRaw, diffuse), 32);
        assert_eq!(offset_of!(MaterialRaw, specular), 48);
        assert_eq!(offset_of!(MaterialRaw, shininess), 60);
        for (i, field) in [
            offset_of!(LightRaw, ambient),
            offset_of!(LightRaw, diffuse),
            offset_of!(LightRaw, specular),
            offset_of!(LightRaw, position),
            offset_of!(LightRaw, spot_direction),
        ]
        .into_iter()
        .enumerate()
        {
            assert_eq!(field, 16 * i);
        }
        assert_eq!(offset_of!(LightingBlockRaw, lights), 64);
        assert_eq!(offset_of!(LightingBlockRaw, light_model_ambient), 304);
        assert_eq!(offset_of!(LightingBlockRaw, use_blinn), 316);
        assert_eq!(offset_of!(LightingBlockRaw, use_spotlight), 320);
        assert_eq!(offset_of!(LightingBlockRaw, use_direct3d), 324);
        assert_eq!(offset_of!(LightingBlockRaw, spot_exponent), 328);
        assert_eq!(offset_of!(LightingBlockRaw, spot_opening_angle), 332);
    }

    #[test]
    fn lighting_block_bytes_hold_the_values() {
        let lighting = Lighting {
            shading: Shading::Phong,
            global_ambient: [0.2; 3],
            blinn: true,
            spot: SpotModel::Direct3D,
            direct3d: true,
            spot_exponent: 3.0,
            spot_opening: 20.0,
            material: LitMaterial::default(),
            lights: vec![
                Light { name: "a".into(), ambient: [0.1, 0.0, 0.0], diffuse: [1.0, 0.2, 0.2], specular: [0.5; 3], position: [1.5, 2.0, 1.0], orientation: [45.0, 55.0] };
                3
            ],
        };
        let raw = lighting.to_raw();
        let bytes: &[u8] = bytemuck::bytes_of(&raw);
        let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        let u = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        assert_eq!(f(60), 100.0);
        assert_eq!(f(64 + 80 + 48), 1.5);
        assert_eq!(f(304), 0.2f32);
        assert_eq!((u(316), u(320), u(324)), (1, 1, 1));
        assert_eq!((f(328), f(332)), (3.0, 20.0));
    }
}
