//! The lighting equation at a hit: `scene::shading` (never re-implemented here), evaluated in
//! f64 by default or f32 on request. What a surface shows otherwise (unlit materials, light
//! markers, maps, glass, debug views) is `crate::surface`'s.
//!
//! - **Phong**: `light_components(P, Σ b_i·N_i)` per hit, `P` the exact f64 view-space hit
//!   point, `N_i = normal_matrix · n_i` (normalized only there, after interpolation: E19).
//! - **Gouraud**: `light_components(P_i, N_i)` once per vertex per frame (cached), blended with
//!   the hit's barycentrics (`Components::blend`, which is what perspective-correct
//!   interpolation computes), combined with the maps per hit.
//! - **Flat**: `flat_face_inputs` (centroid, face normal of the view-space vertices) and
//!   `light_components` once per face per frame (cached), combined with the maps per hit.
//!
//! In f32 mode the inputs (`P`, `N`, the lighting block) are rounded to f32 and the equation
//! runs in f32, as a GPU's would; texture filtering stays f64 in both modes.

use glam::DVec3;

use scene::shading::{
    flat_face_inputs, safe_normalize, spot_factor, Components, ShadingLight, ShadingMaterial, ShadingSettings,
};
use scene::{Lighting, Real, Scene, Shading, SpotModel, View, V3};

pub use crate::counts::ShadingCounts;
use crate::geometry::FrameGeometry;
use crate::mesh::ObjectGeometry;
use crate::mistakes::lighting as mistakes;
use scene::mutants::Mutants;

/// The map factors at a hit: the diffuse map's rgb and the specular map's red (1 without).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Maps {
    /// Diffuse map rgb.
    pub diffuse: [f64; 3],
    /// Specular map red.
    pub specular: f64,
}

impl Default for Maps {
    /// No maps: both factors 1.
    fn default() -> Self {
        Self { diffuse: [1.0; 3], specular: 1.0 }
    }
}

/// The lighting equation for one frame in precision `T`, with its per-vertex and per-face
/// caches.
pub struct LitShader<T: Real> {
    shading: Shading,
    material: ShadingMaterial<T>,
    lights: Vec<ShadingLight<T>>,
    settings: ShadingSettings<T>,
    /// Gouraud: components per vertex, by object (empty for objects not lit).
    per_vertex: Vec<Vec<Components<T>>>,
    /// Flat: components per face, by object.
    per_face: Vec<Vec<Components<T>>>,
    /// The counts of the caches' construction.
    pub cache_counts: ShadingCounts,
    /// The catalogue's mistake evaluated instead of the contract (`crate::mistakes`).
    mistake: Mutants,
    /// Per object, the vertex normals the mistake interpolates instead of the contract's
    /// `view_normals` (empty: the contract's).
    normals: Vec<Vec<DVec3>>,
}

#[inline]
fn v3<T: Real>(v: DVec3) -> V3<T> {
    V3::new(T::from_f64(v.x), T::from_f64(v.y), T::from_f64(v.z))
}

#[inline]
fn out<T: Real>(v: V3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

impl<T: Real> LitShader<T> {
    /// The shader of `lighting` for the lit objects `lit` of `geometry`, with `mistake` of the
    /// catalogue instead of the contract where it changes the equation or its inputs.
    pub fn new(scene: &Scene, lighting: &Lighting, geometry: &FrameGeometry, lit: &[usize], mistake: Mutants) -> Self {
        let (shading, blinn, spot) = scene::mutants::modes(lighting.shading, lighting.blinn, lighting.spot, mistake);
        let mut settings = mistakes::settings(lighting.shading_settings(&scene.formula), lighting.spot_opening, mistake);
        (settings.blinn, settings.spot) = (blinn, spot);
        let mut s = Self {
            shading,
            material: lighting.shading_material(),
            lights: mistakes::shading_lights(lighting, &scene.camera.view_from_world(), mistake),
            settings,
            per_vertex: vec![vec![]; scene.objects.len()],
            per_face: vec![vec![]; scene.objects.len()],
            cache_counts: ShadingCounts::default(),
            mistake,
            normals: vec![vec![]; scene.objects.len()],
        };
        for &i in lit {
            let Some(g) = &geometry.objects[i] else { continue };
            let object_normals = &scene.meshes[scene.objects[i].mesh].mesh.normals;
            if let Some(n) = mistakes::vertex_normals(mistake, &scene.view_from_object(i).0, object_normals, &g.view_normals) {
                s.normals[i] = n;
            }
        }
        let spot = if s.settings.spot == SpotModel::Off { 0 } else { s.lights.len() as u64 };
        for &i in lit {
            let Some(g) = &geometry.objects[i] else { continue };
            match s.shading {
                Shading::Phong => {}
                Shading::Gouraud => {
                    let normals = if s.normals[i].is_empty() { &g.view_normals } else { &s.normals[i] };
                    s.per_vertex[i] = g
                        .view_positions
                        .iter()
                        .zip(&g.world_positions)
                        .zip(normals)
                        .map(|((p, pw), n)| mistakes::light_components(mistakes::Point::at(v3(*p), v3(*pw)), v3(*n), &s.material, &s.lights, &s.settings, mistake))
                        .collect();
                    s.cache_counts.gouraud_vertices += g.view_positions.len() as u64;
                    s.cache_counts.spot_evaluations += spot * g.view_positions.len() as u64;
                }
                Shading::Flat => {
                    s.per_face[i] = (0..g.indices.len())
                        .map(|t| {
                            let n = g.indices[t].map(|i| v3::<T>(g.view_normals[i as usize]));
                            let (centroid, normal) = mistakes::flat_inputs(g.triangle(t).map(v3::<T>), n, mistake);
                            let world = mistakes::flat_point(g.indices[t].map(|i| v3::<T>(g.world_positions[i as usize])), mistake);
                            mistakes::light_components(mistakes::Point::at(centroid, world), normal, &s.material, &s.lights, &s.settings, mistake)
                        })
                        .collect();
                    s.cache_counts.flat_faces += g.indices.len() as u64;
                    s.cache_counts.spot_evaluations += spot * g.indices.len() as u64;
                }
            }
        }
        s
    }

    /// The four components at a hit of triangle `tri` of `g`: barycentrics `b`, exact view-space
    /// point `p`.
    #[inline]
    pub fn components(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, counts: &mut ShadingCounts) -> Components<T> {
        match self.shading {
            Shading::Phong => {
                counts.lit_evaluations += 1;
                if self.settings.spot != SpotModel::Off {
                    counts.spot_evaluations += self.lights.len() as u64;
                }
                let n = match &self.normals[g.object] {
                    n if n.is_empty() => g.interpolated_normal(tri, b),
                    n => {
                        let [i0, i1, i2] = g.indices[tri].map(|i| i as usize);
                        n[i0] * b[0] + n[i1] * b[1] + n[i2] * b[2]
                    }
                };
                let [i0, i1, i2] = g.indices[tri].map(|i| i as usize);
                let w = &g.world_positions;
                let pw = w[i0] * b[0] + w[i1] * b[1] + w[i2] * b[2];
                let mut at = mistakes::Point::at(v3(p), v3(pw));
                if self.mistake.intersects(mistakes::PER_VERTEX_VECTORS) {
                    let v = &g.view_positions;
                    at.interpolated = Some(mistakes::Interpolated::of([v[i0], v[i1], v[i2]].map(v3::<T>), &self.lights, b.map(T::from_f64)));
                }
                mistakes::light_components(at, v3(n), &self.material, &self.lights, &self.settings, self.mistake)
            }
            Shading::Gouraud => {
                let c = &self.per_vertex[g.object];
                let [i0, i1, i2] = g.indices[tri].map(|i| i as usize);
                Components::blend([&c[i0], &c[i1], &c[i2]], b.map(T::from_f64))
            }
            Shading::Flat => self.per_face[g.object][tri],
        }
    }

    /// A light marker lit as the `markers-lit` variant lights it: the equation with the model's
    /// material, `emission` (its light's diffuse colour) in place of the material's, no maps.
    pub fn shade_marker(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, emission: [f64; 3], counts: &mut ShadingCounts) -> [f64; 3] {
        let mut c = self.components(g, tri, b, p, counts);
        c.emission = V3::new(T::from_f64(emission[0]), T::from_f64(emission[1]), T::from_f64(emission[2]));
        out(mistakes::combine(&c, V3::new(T::ONE, T::ONE, T::ONE), T::ONE, self.shading, self.mistake))
    }

    /// [`LitShader::shade`] and the specular term × specular map, its brightest channel (as
    /// the `specular` view shows it), from one evaluation of the components.
    pub fn shade_with_specular(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, maps: Maps, counts: &mut ShadingCounts) -> ([f64; 3], f64) {
        let c = self.components(g, tri, b, p, counts);
        let spec = specular_term(&c, maps);
        (self.combined(&c, maps), spec[0].max(spec[1]).max(spec[2]))
    }

    /// The colour at a hit, combined with the maps.
    #[inline]
    pub fn shade(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, maps: Maps, counts: &mut ShadingCounts) -> [f64; 3] {
        self.combined(&self.components(g, tri, b, p, counts), maps)
    }

    /// The four components `c` combined with the maps (the frame's colour before the target).
    #[inline]
    fn combined(&self, c: &Components<T>, maps: Maps) -> [f64; 3] {
        let d = V3::new(T::from_f64(maps.diffuse[0]), T::from_f64(maps.diffuse[1]), T::from_f64(maps.diffuse[2]));
        out(mistakes::combine(c, d, T::from_f64(maps.specular), self.shading, self.mistake))
    }
}

/// The specular term × the specular map, as it enters the sum (what the `specular` view shows).
#[inline]
fn specular_term<T: Real>(c: &Components<T>, maps: Maps) -> [f64; 3] {
    out(c.specular.scale(T::from_f64(maps.specular)))
}

impl<T: Real> LitShader<T> {
    /// The spot factor of light `k` at view-space point `p` (1 with the spot model off, 0 for
    /// a light the block does not have).
    fn spot_at(&self, k: usize, p: V3<T>) -> T {
        match self.lights.get(k) {
            Some(light) => spot_factor(safe_normalize(light.position - p), light, &self.settings),
            None => T::ZERO,
        }
    }

    /// What debug view `view` shows of a lit hit (see `scene::view`): one term of the
    /// equation as it enters the sum, or the spot factor of one light where the shading model
    /// evaluates it (per hit for Phong, per vertex blended for Gouraud, at the centroid for
    /// Flat). `None` for the views that are not about lighting.
    pub fn view_value(&self, view: View, at: &SurfacePoint, maps: Maps, counts: &mut ShadingCounts) -> Option<[f64; 3]> {
        let SurfacePoint { g, tri, b, p } = *at;
        let d = V3::new(T::from_f64(maps.diffuse[0]), T::from_f64(maps.diffuse[1]), T::from_f64(maps.diffuse[2]));
        let term = |c: Components<T>| match view {
            View::Emission => Some(out(c.emission)),
            View::Ambient => Some(out(c.ambient.mul_elem(d))),
            View::Diffuse => Some(out(c.diffuse.mul_elem(d))),
            View::Specular => Some(specular_term(&c, maps)),
            _ => None,
        };
        match view {
            View::Emission | View::Ambient | View::Diffuse | View::Specular => term(self.components(g, tri, b, p, counts)),
            View::Spot(k) => {
                let k = k as usize;
                let f = match self.shading {
                    Shading::Phong => self.spot_at(k, v3(p)).to_f64(),
                    Shading::Gouraud => {
                        let [i0, i1, i2] = g.indices[tri].map(|i| i as usize);
                        let s = [i0, i1, i2].map(|i| self.spot_at(k, v3(g.view_positions[i])).to_f64());
                        s[0] * b[0] + s[1] * b[1] + s[2] * b[2]
                    }
                    Shading::Flat => {
                        let (centroid, _) = flat_face_inputs(g.triangle(tri).map(v3::<T>));
                        self.spot_at(k, centroid).to_f64()
                    }
                };
                Some([f; 3])
            }
            _ => None,
        }
    }
}

/// A point on a triangle: triangle `tri` of `g`, barycentrics `b`, exact view-space point `p`.
#[derive(Clone, Copy)]
pub struct SurfacePoint<'g> {
    /// The object's mesh.
    pub g: &'g ObjectGeometry,
    /// Triangle index.
    pub tri: usize,
    /// Barycentrics.
    pub b: [f64; 3],
    /// View-space point.
    pub p: DVec3,
}

/// The lit shader in the precision the settings ask for.
pub enum Shader {
    /// f64 (the default).
    F64(LitShader<f64>),
    /// f32 (what a GPU computes).
    F32(LitShader<f32>),
}

impl Shader {
    /// See [`LitShader::shade`].
    #[inline]
    pub fn shade(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, maps: Maps, counts: &mut ShadingCounts) -> [f64; 3] {
        match self {
            Shader::F64(s) => s.shade(g, tri, b, p, maps, counts),
            Shader::F32(s) => s.shade(g, tri, b, p, maps, counts),
        }
    }

    /// See [`LitShader::shade_with_specular`].
    pub fn shade_with_specular(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, maps: Maps, counts: &mut ShadingCounts) -> ([f64; 3], f64) {
        match self {
            Shader::F64(s) => s.shade_with_specular(g, tri, b, p, maps, counts),
            Shader::F32(s) => s.shade_with_specular(g, tri, b, p, maps, counts),
        }
    }

    /// See [`LitShader::shade_marker`].
    pub fn shade_marker(&self, g: &ObjectGeometry, tri: usize, b: [f64; 3], p: DVec3, emission: [f64; 3], counts: &mut ShadingCounts) -> [f64; 3] {
        match self {
            Shader::F64(s) => s.shade_marker(g, tri, b, p, emission, counts),
            Shader::F32(s) => s.shade_marker(g, tri, b, p, emission, counts),
        }
    }

    /// See [`LitShader::view_value`].
    pub fn view_value(&self, view: View, at: &SurfacePoint, maps: Maps, counts: &mut ShadingCounts) -> Option<[f64; 3]> {
        match self {
            Shader::F64(s) => s.view_value(view, at, maps, counts),
            Shader::F32(s) => s.view_value(view, at, maps, counts),
        }
    }

    /// The counts of building the caches.
    pub fn cache_counts(&self) -> ShadingCounts {
        match self {
            Shader::F64(s) => s.cache_counts,
            Shader::F32(s) => s.cache_counts,
        }
    }

    /// The shading model.
    pub fn shading(&self) -> Shading {
        match self {
            Shader::F64(s) => s.shading,
            Shader::F32(s) => s.shading,
        }
    }
}
