//! The set of effects a scene calls for. Both renderers build their work from this and nothing
//! else ("simulate only what the scene calls for"): no stencil work without halos, no blending
//! without glass, no spotlight arithmetic without spotlights, no sampling without textures.

use serde::Serialize;

use crate::lighting::Shading;
use crate::model::{MaterialKind, Role, Scene};
use crate::shading::SpotModel;

/// One halo object and its stencil bit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HaloEffect {
    /// Object index.
    pub object: usize,
    /// Stencil bit `k`: the object writes `1 << k`.
    pub bit: u32,
    /// Ally (shows through everything) or enemy.
    pub ally: bool,
}

/// Lighting work: the shading model and the switches that change the shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct LightingEffect {
    /// Shading model.
    pub shading: Shading,
    /// Blinn highlights.
    pub blinn: bool,
    /// Spot model (Off: no spotlight code at all).
    pub spot: SpotModel,
}

/// Everything a frame of the scene needs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Effects {
    /// Visible opaque objects without halos, in file order.
    pub opaque: Vec<usize>,
    /// Halo objects in file order with their stencil bits.
    pub halos: Vec<HaloEffect>,
    /// Visible glass objects, in file order.
    pub glass: Vec<usize>,
    /// Present when some visible object is lit.
    pub lighting: Option<LightingEffect>,
    /// Some visible lit object has a diffuse map.
    pub diffuse_maps: bool,
    /// Some visible lit object has a specular map.
    pub specular_maps: bool,
    /// Some visible unlit object (opaque or glass) samples a texture.
    pub unlit_textures: bool,
    /// Visible light markers, in file order.
    pub light_markers: Vec<usize>,
}

impl Effects {
    /// Derives the effects of `scene` as it stands (visibility included).
    pub fn of(scene: &Scene) -> Effects {
        let mut e = Effects {
            opaque: vec![],
            halos: vec![],
            glass: vec![],
            lighting: None,
            diffuse_maps: false,
            specular_maps: false,
            unlit_textures: false,
            light_markers: vec![],
        };
        let mut lit = false;
        for (i, o) in scene.visible_objects() {
            match o.role {
                Role::Opaque if o.halo.is_some() => {
                    let bit = e.halos.len() as u32;
                    e.halos.push(HaloEffect { object: i, bit, ally: o.halo.is_some_and(|h| h.ally) });
                }
                Role::Opaque => e.opaque.push(i),
                Role::Glass => e.glass.push(i),
                Role::LightMarker => {
                    e.light_markers.push(i);
                    continue;
                }
            }
            match scene.material_of(i).kind {
                MaterialKind::Lit { diffuse_map, specular_map } => {
                    lit = true;
                    e.diffuse_maps |= diffuse_map.is_some();
                    e.specular_maps |= specular_map.is_some();
                }
                MaterialKind::Unlit { texture, .. } => e.unlit_textures |= texture.is_some(),
            }
        }
        if let (true, Some(l)) = (lit, &scene.lighting) {
            e.lighting = Some(LightingEffect { shading: l.shading, blinn: l.blinn, spot: l.spot });
        }
        e
    }

    /// Whether any texture is sampled at all.
    pub fn samples_textures(&self) -> bool {
        self.diffuse_maps || self.specular_maps || self.unlit_textures
    }

    /// Whether spotlight arithmetic is needed.
    pub fn spotlights(&self) -> bool {
        self.lighting.is_some_and(|l| l.spot != SpotModel::Off)
    }

    /// Stencil bit of the halo of object `i`, if it has one.
    pub fn halo_bit(&self, object: usize) -> Option<u32> {
        self.halos.iter().find(|h| h.object == object).map(|h| h.bit)
    }
}
