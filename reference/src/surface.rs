//! Surface shading: what a surface shows where a pass meets it. The material of each object
//! (lit, unlit, light marker), the map factors of lit materials, unlit textures, the colour and
//! alpha of glass, and the values of the debug views — everything between "this ray meets this
//! triangle here" ([`Hit`]) and a colour, apart from the lighting equation itself
//! ([`crate::shading`]).
//!
//! Texture lookups take the level of detail from the derivatives of the pixel's 2×2 quad
//! ([`crate::textures`]); each evaluation counts its lookups and derivative rays in the band's
//! stats.

use glam::DVec3;

use scene::{view, Scene, Texture, View};

use crate::camera::RayCamera;
use crate::counts::BandStats;
use crate::mesh::{safe_unit, uv_derivatives, uv_quad_derivatives};
use crate::sample::{Color, Sample};
use crate::shading::{Maps, Shader, SurfacePoint};
use crate::textures::{bound_chain, lod_biased, lod_range, sample, sample_bound, Bound};
use crate::trace::Hit;

/// How an object is coloured: the scene's own rule (`scene::Scene::surface_of`), resolved once
/// per frame; the realtime renderer's uniforms take the same.
pub use scene::ObjectMaterial;

/// Uv at a hit and its quad's derivatives: `ddx` of the pixel's row and of the quad's other row,
/// `ddy` of its column and of the other column (the second of each the first again, not
/// computed, unless the frame takes a [`Bound`]).
struct TextureCoordinates {
    uv: [f64; 2],
    ddx: [[f64; 2]; 2],
    ddy: [[f64; 2]; 2],
}

/// What the frame's surfaces need to be shaded: their materials, the lit shader (when the scene
/// is lit), the textures, the camera (for the quads' derivatives) and the frame's view.
pub(crate) struct Surfaces<'a> {
    pub(crate) materials: &'a [ObjectMaterial],
    pub(crate) shader: Option<&'a Shader>,
    pub(crate) textures: &'a [Texture],
    pub(crate) camera: &'a RayCamera,
    pub(crate) view: View,
    /// The depth view's range (read from every vertex: only for the view that shows it).
    pub(crate) depth_range: [f64; 2],
    /// Glass texels with alpha below this are discarded (`None`: none is).
    alpha_threshold: Option<f64>,
    /// Added to every mipmapped texture's level of detail (`scene::Formula::lod_bias`).
    lod_bias: f64,
    /// The `markers-lit` variant: light markers lit (the shader then caches them too).
    pub(crate) markers_lit: bool,
    /// The mistakes of the frame (the maps' channels as they are read:
    /// `crate::mistakes::lighting::read_maps`).
    pub(crate) mistakes: scene::mutants::Mutants,
    /// Which end of the driver's freedom mipmapped lookups take (`textures` is then the chains
    /// of [`bound_chain`]: see [`bound_textures`]).
    pub(crate) bound: Bound,
}

/// `textures` as a frame taking `bound` samples them: their chains rebuilt at that end of the
/// rounding where they are mipmapped ([`bound_chain`]); `None` for the contract.
pub(crate) fn bound_textures(textures: &[Texture], bound: Bound) -> Option<Vec<Texture>> {
    (bound != Bound::Contract).then(|| textures.iter().map(|t| if t.sampler.uses_lod() { bound_chain(t, bound) } else { t.clone() }).collect())
}

impl<'a> Surfaces<'a> {
    /// The surfaces of `scene` with `materials` and `shader`, seen by `camera` in `view`, glass
    /// discarded below `alpha_threshold`.
    pub(crate) fn new(
        scene: &Scene,
        materials: &'a [ObjectMaterial],
        shader: Option<&'a Shader>,
        textures: &'a [Texture],
        camera: &'a RayCamera,
        view: View,
        alpha_threshold: Option<f64>,
    ) -> Self {
        let depth_range = if view == View::Depth { view::depth_range(scene) } else { [0.0, 1.0] };
        Self { materials, shader, textures, camera, view, depth_range, alpha_threshold, markers_lit: false, lod_bias: scene.formula.lod_bias, mistakes: scene::mutants::Mutants::NONE, bound: Bound::Contract }
    }

    /// The colour of the surface `h`, seen along `dir` from pixel `pixel` (`centred`: through
    /// its centre).
    pub(crate) fn shade(&self, h: &Hit, dir: DVec3, pixel: [u32; 2], centred: bool, st: &mut BandStats) -> [f64; 3] {
        let g = h.g;
        match self.materials[g.object] {
            ObjectMaterial::Lit { diffuse_map, specular_map } => {
                let maps = self.maps(h, diffuse_map, specular_map, pixel, centred, st);
                match self.shader {
                    Some(s) => s.shade(g, h.tri, h.b, dir * h.t, maps, &mut st.shading),
                    // A lit material without a lighting block (only a scene built in code can
                    // have one): no light at all.
                    None => [0.0; 3],
                }
            }
            ObjectMaterial::Unlit { color, texture } => match texture {
                Some(t) => {
                    let s = self.sample_texture(t, &self.texture_coordinates(h, pixel, centred, self.textures[t].sampler.uses_lod(), st), st);
                    [s[0] * color[0], s[1] * color[1], s[2] * color[2]]
                }
                None => [color[0], color[1], color[2]],
            },
            ObjectMaterial::Marker { color } => match self.shader {
                Some(s) if self.markers_lit => s.shade_marker(g, h.tri, h.b, dir * h.t, color, &mut st.shading),
                _ => color,
            },
        }
    }

    /// [`Surfaces::shade`] and the specular term × specular map there, its brightest channel
    /// (what the `specular` view shows; 0 for a surface that is not lit).
    pub(crate) fn shade_with_specular(&self, h: &Hit, dir: DVec3, pixel: [u32; 2], centred: bool, st: &mut BandStats) -> ([f64; 3], f64) {
        match (self.materials[h.g.object], self.shader) {
            (ObjectMaterial::Lit { diffuse_map, specular_map }, Some(s)) => {
                let maps = self.maps(h, diffuse_map, specular_map, pixel, centred, st);
                s.shade_with_specular(h.g, h.tri, h.b, dir * h.t, maps, &mut st.shading)
            }
            _ => (self.shade(h, dir, pixel, centred, st), 0.0),
        }
    }

    /// The unit view-space normal of surface `h` (the face normal for Flat-shaded lit objects).
    pub(crate) fn normal(&self, h: &Hit) -> DVec3 {
        let flat = self.shader.is_some_and(|s| s.shading() == scene::Shading::Flat) && matches!(self.materials[h.g.object], ObjectMaterial::Lit { .. });
        let n = if flat {
            let v = h.g.triangle(h.tri);
            (v[1] - v[0]).cross(v[2] - v[0])
        } else {
            h.g.interpolated_normal(h.tri, h.b)
        };
        safe_unit(n)
    }

    /// What a surface view (`View::is_surface`) shows of sample `s`, whose depth owner is `h`.
    pub(crate) fn view_color(&self, s: &Sample, h: Option<&Hit>, dir: DVec3, pixel: [u32; 2], centred: bool, st: &mut BandStats) -> Color {
        let Some(h) = h else { return Color::opaque([0.0; 3]) };
        let rgb = match self.view {
            View::Depth => [view::depth_gray(s.depth, self.depth_range); 3],
            View::Normals => view::normal_color(s.normal.to_array()),
            View::Ids => {
                let c = view::id_color(s.object);
                return Color { hdr: c.map(|v| v as f64 / 255.0), ldr: c };
            }
            v => match (self.materials[h.g.object], self.shader) {
                (ObjectMaterial::Lit { diffuse_map, specular_map }, Some(shader)) => {
                    let maps = self.maps(h, diffuse_map, specular_map, pixel, centred, st);
                    let at = SurfacePoint { g: h.g, tri: h.tri, b: h.b, p: dir * h.t };
                    shader.view_value(v, &at, maps, &mut st.shading).unwrap_or([0.0; 3])
                }
                _ => [0.0; 3],
            },
        };
        Color::opaque(rgb)
    }

    /// Colour and alpha of a glass surface; `None` where it is discarded.
    pub(crate) fn glass_color(&self, h: &Hit, pixel: [u32; 2], centred: bool, st: &mut BandStats) -> Option<([f64; 3], f64)> {
        match self.materials[h.g.object] {
            ObjectMaterial::Unlit { color, texture: Some(t) } => {
                let s = self.sample_texture(t, &self.texture_coordinates(h, pixel, centred, self.textures[t].sampler.uses_lod(), st), st);
                let a = s[3] * color[3];
                // The discard tests the product; the blend takes it clamped to 1, as a unorm target
                // clamps it (only a glass alpha factor above 1, a parameter's, reaches past 1).
                self.alpha_threshold.is_none_or(|min| a >= min).then_some(([s[0] * color[0], s[1] * color[1], s[2] * color[2]], a.min(1.0)))
            }
            ObjectMaterial::Unlit { color, texture: None } => Some(([color[0], color[1], color[2]], color[3])),
            // Glass is unlit (the scene file refuses lit glass).
            ObjectMaterial::Lit { .. } | ObjectMaterial::Marker { .. } => None,
        }
    }

    /// The map factors of a lit hit.
    fn maps(&self, h: &Hit, diffuse_map: Option<usize>, specular_map: Option<usize>, pixel: [u32; 2], centred: bool, st: &mut BandStats) -> Maps {
        let mut maps = Maps::default();
        if diffuse_map.is_none() && specular_map.is_none() {
            return maps;
        }
        let textures = self.textures;
        let uses_lod = diffuse_map.into_iter().chain(specular_map).any(|t| textures[t].sampler.uses_lod());
        let tc = self.texture_coordinates(h, pixel, centred, uses_lod, st);
        // The level of detail depends only on the texture's size and mip count: two maps of
        // the same size (the usual pair) share one.
        let mut last: Option<(usize, f64)> = None;
        let mut lod_of = |t: usize| {
            let tex = &textures[t];
            match last {
                Some((u, l)) if textures[u].size() == tex.size() && textures[u].levels.len() == tex.levels.len() && textures[u].sampler.mipmaps == tex.sampler.mipmaps => l,
                _ => {
                    let l = lod_biased(tex, tc.ddx[0], tc.ddy[0], self.lod_bias);
                    last = Some((t, l));
                    l
                }
            }
        };
        // Both maps take the same end: every map multiplies a term of the equation that is not
        // negative, so the lowest (highest) colour is the one of the lowest (highest) maps.
        let diffuse = diffuse_map.map(|t| self.lookup(t, &tc, lod_of(t)));
        let specular = specular_map.map(|t| self.lookup(t, &tc, lod_of(t))[0]);
        st.shading.texture_samples += diffuse.is_some() as u64 + specular.is_some() as u64;
        let (diffuse, specular) = crate::mistakes::lighting::read_maps(diffuse, specular, self.mistakes);
        if let Some(s) = diffuse {
            maps.diffuse = [s[0], s[1], s[2]];
        }
        if let Some(s) = specular {
            maps.specular = s;
        }
        maps
    }

    /// The uv of hit `h` and its derivatives over pixel `pixel`'s quad (`centred`: the sample
    /// is at the pixel's centre), as the texture lookups there take them; without a level of
    /// detail to choose (`uses_lod` false: no mipmaps), no derivatives (zero).
    fn texture_coordinates(&self, h: &Hit, pixel: [u32; 2], centred: bool, uses_lod: bool, st: &mut BandStats) -> TextureCoordinates {
        let uv = h.g.uv(h.tri, h.b);
        if !uses_lod {
            return TextureCoordinates { uv, ddx: [[0.0; 2]; 2], ddy: [[0.0; 2]; 2] };
        }
        if self.bound != Bound::Contract {
            // The whole quad: the pixel's row and column and the other ones.
            let (ddx, ddy) = uv_quad_derivatives(self.camera, h.g, h.tri, pixel);
            st.rays.texture_derivative += 4;
            return TextureCoordinates { uv, ddx, ddy };
        }
        let (ddx, ddy) = uv_derivatives(self.camera, h.g, h.tri, pixel, centred.then_some(uv));
        st.rays.texture_derivative += 2;
        TextureCoordinates { uv, ddx: [ddx; 2], ddy: [ddy; 2] }
    }

    /// Texture `t` at `tc` with the contract's level of detail `lod`, or, for a mipmapped
    /// texture in a frame taking a [`Bound`], that end of what the driver may return.
    fn lookup(&self, t: usize, tc: &TextureCoordinates, lod: f64) -> [f64; 4] {
        let texture = &self.textures[t];
        if self.bound == Bound::Contract || !texture.sampler.uses_lod() {
            return sample(texture, tc.uv, lod);
        }
        sample_bound(texture, tc.uv, lod_range(texture, tc.ddx, tc.ddy, self.lod_bias), lod, self.bound)
    }

    /// Texture `t` sampled at `tc` from [`Surfaces::texture_coordinates`].
    fn sample_texture(&self, t: usize, tc: &TextureCoordinates, st: &mut BandStats) -> [f64; 4] {
        let texture = &self.textures[t];
        st.shading.texture_samples += 1;
        self.lookup(t, tc, lod_biased(texture, tc.ddx[0], tc.ddy[0], self.lod_bias))
    }
}
