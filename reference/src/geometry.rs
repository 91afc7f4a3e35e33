//! The frame's geometry: every visible object in f64 view space (where the reference recomputes
//! each hit exactly) and in the Embree scenes the passes query (world space, f32), built only for
//! the effects the scene calls for.
//!
//! Embree scenes, as the frame contract's passes need them:
//! - `opaque`: pass-1 objects (opaque, no halo) and the light markers, the markers tagged so a
//!   ray can skip them ([`SKIP_MARKERS`]);
//! - one per halo object (pass 2), so each stencil bit sees its own object's nearest hit;
//! - `glass`: every glass object, two-sided, its filter recording every candidate;
//! - one per halo's inflated mesh (`Mesh::inflated(thickness)`, then the object's transform).
//!
//! No glass scene without glass, no halo-object or inflated scene without halos.
//!
//! **Back-face culling.** Every ray of a frame starts at the eye, so whether a triangle faces
//! a ray, `dot(cross(v1 − v0, v2 − v0), d) < 0`, does not depend on the ray:
//! `dot(n, d) ∝ dot(n, p − eye) = dot(n, v0 − eye)` for any point `p` of the triangle's plane.
//! The reference therefore evaluates it once per triangle (f64, in view space, which differs
//! from world space by a rigid motion and so gives the same sign) and hands Embree only the
//! front-facing triangles of culled meshes: equivalent to rejecting back-facing hits in a
//! filter, without a callback per candidate. Glass keeps both sides. A zero-area triangle is
//! never front-facing (the GPU draws nothing for it).
//!
//! **Alpha discard.** A textured object whose texture can discard (some texel's alpha, times
//! the colour's alpha for unlit materials, is below 0.3 at some mip level) gets an Embree
//! filter that samples the alpha at the candidate's exact point, at the LOD the GPU would use
//! ([`crate::textures::AlphaTest`]), and rejects the hit below 0.3 so the ray continues.
//!
//! **What the filters know.** Embree hands a filter the f32 ray, its id (the packet lane and
//! flags) and the candidate; everything else comes from the query itself: every query of these
//! scenes passes a [`FilterContext`] (the exact rays of the packet, where the glass filter
//! records its candidates, where the alpha tests count their work), which Embree carries to the
//! filters through its ray query context. Nothing is kept per thread.

use glam::DVec3;
use std::cell::{Cell, RefCell};
use std::sync::{Arc, OnceLock};

use scene::mutants::{Mutant, Mutants};
use scene::{Effects, MaterialKind, Mesh, Pass, Scene, Texture};

use crate::camera::{PacketRays, PixelRect, RayCamera};
use crate::embree;
use crate::glass::Candidate;
use crate::textures::{AlphaTest, TextureCounters};
use crate::{Error, InternalError};

/// Ray-id flag: the opaque scene's light markers reject this ray (used to find the pass-1 hit
/// behind a marker).
pub const SKIP_MARKERS: u32 = 1 << 31;
/// Ray-id bits that hold the packet lane.
pub const LANE_MASK: u32 = 0xff;

/// The process-wide Embree device, created on first use (device creation spins up Embree's
/// thread pool: reused by every frame).
pub fn device() -> Result<&'static embree::Device, Error> {
    static DEVICE: OnceLock<Result<embree::Device, embree::Error>> = OnceLock::new();
    DEVICE.get_or_init(|| embree::Device::with_config("verbose=0")).as_ref().map_err(|e| Error::Embree(e.clone()))
}

/// One mesh in f64 view space, as the reference recomputes its hits.
#[derive(Clone, Debug)]
pub struct ObjectGeometry {
    /// The object's index in the scene.
    pub object: usize,
    /// `view_from_object · p` per vertex.
    pub view_positions: Vec<DVec3>,
    /// `N_i = normal_matrix · n_i` per vertex (view space), not normalized: the GPU interpolates
    /// it as it is and normalizes after rasterization (E19), and so does the reference.
    pub view_normals: Vec<DVec3>,
    /// Texture coordinates per vertex.
    pub uvs: Vec<[f64; 2]>,
    /// Triangles (the mesh's own, in its order).
    pub indices: Vec<[u32; 3]>,
    /// `world_from_object · p` per vertex (f64; Embree gets these rounded to f32).
    pub world_positions: Vec<DVec3>,
    /// Per triangle, its uv as a function of the view direction ([`UvPlane`]).
    pub uv_planes: Vec<UvPlane>,
}

/// A triangle's texture coordinates as a function of the view ray: for a ray `t · d` from the
/// eye, the point where it meets the triangle's plane has `u = d·U / d·C`, `v = d·V / d·C`
/// (Möller–Trumbore's barycentrics are ratios of linear functions of `d`). This is what a
/// GPU's perspective-correct interpolation computes at any pixel, inside the triangle or not
/// (helper lanes), so the texture derivatives cost two dot products and a division per
/// neighbour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UvPlane {
    /// Numerator of u.
    pub u: DVec3,
    /// Numerator of v.
    pub v: DVec3,
    /// Common denominator (`(v2 − v0) × (v1 − v0)`).
    pub c: DVec3,
}

impl UvPlane {
    /// The plane of the view-space triangle `p` with texture coordinates `uv`.
    pub fn new(p: [DVec3; 3], uv: [[f64; 2]; 3]) -> Self {
        let (e1, e2, s) = (p[1] - p[0], p[2] - p[0], -p[0]);
        let (a, b, c) = (e2.cross(s), s.cross(e1), e2.cross(e1));
        let k = |i: usize| c * uv[0][i] + a * (uv[1][i] - uv[0][i]) + b * (uv[2][i] - uv[0][i]);
        Self { u: k(0), v: k(1), c }
    }

    /// The uv where the view ray `d` meets the plane (non-finite where it is parallel).
    #[inline]
    pub fn at(&self, d: DVec3) -> [f64; 2] {
        let inv = 1.0 / d.dot(self.c);
        [d.dot(self.u) * inv, d.dot(self.v) * inv]
    }
}

/// Where the ray `t · dir` (from the origin) meets the plane of triangle `v`: `(t, b1, b2)` with
/// the point `(1 − b1 − b2)·v0 + b1·v1 + b2·v2`, barycentrics not clamped (outside the triangle
/// they extrapolate, as a GPU's helper lanes do). `None` when the ray is parallel to the plane
/// or the triangle is degenerate.
#[inline]
pub fn intersect_plane(v: &[DVec3; 3], dir: DVec3) -> Option<(f64, f64, f64)> {
    // Möller–Trumbore with the origin at 0.
    let e1 = v[1] - v[0];
    let e2 = v[2] - v[0];
    let pvec = dir.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = -v[0];
    let b1 = s.dot(pvec) * inv;
    let qvec = s.cross(e1);
    let b2 = dir.dot(qvec) * inv;
    let t = e2.dot(qvec) * inv;
    Some((t, b1, b2))
}

impl ObjectGeometry {
    /// Object `object` of `scene` with `mesh` (its own, or its halo's inflated copy).
    pub fn new(scene: &Scene, object: usize, mesh: &Mesh) -> Self {
        let (view_from_object, normal_matrix) = scene.view_from_object(object);
        let world_from_object = scene.world_from_object(object);
        let p64 = |p: &[f32; 3]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        let view_normals = mesh
            .normals
            .iter()
            .map(|n| normal_matrix * p64(n))
            .collect();
        let mut g = Self {
            object,
            view_positions: mesh.positions.iter().map(|p| view_from_object.transform_point3(p64(p))).collect(),
            view_normals,
            uvs: mesh.uvs.iter().map(|t| [t[0] as f64, t[1] as f64]).collect(),
            indices: mesh.indices.clone(),
            world_positions: mesh.positions.iter().map(|p| world_from_object.transform_point3(p64(p))).collect(),
            uv_planes: vec![],
        };
        g.uv_planes = (0..g.indices.len()).map(|t| UvPlane::new(g.triangle(t), g.triangle_uvs(t))).collect();
        g
    }

    /// The view-space corners of triangle `tri`.
    #[inline]
    pub fn triangle(&self, tri: usize) -> [DVec3; 3] {
        let [a, b, c] = self.indices[tri];
        [self.view_positions[a as usize], self.view_positions[b as usize], self.view_positions[c as usize]]
    }

    /// The texture coordinates of triangle `tri`'s corners.
    #[inline]
    pub fn triangle_uvs(&self, tri: usize) -> [[f64; 2]; 3] {
        let [a, b, c] = self.indices[tri];
        [self.uvs[a as usize], self.uvs[b as usize], self.uvs[c as usize]]
    }

    /// `(t, [b0, b1, b2])` of the view-space ray `t · dir` on triangle `tri`'s plane.
    #[inline]
    pub fn intersect(&self, tri: usize, dir: DVec3) -> Option<(f64, [f64; 3])> {
        intersect_plane(&self.triangle(tri), dir).map(|(t, b1, b2)| (t, [1.0 - b1 - b2, b1, b2]))
    }

    /// Interpolated texture coordinates.
    #[inline]
    pub fn uv(&self, tri: usize, b: [f64; 3]) -> [f64; 2] {
        let t = self.triangle_uvs(tri);
        [b[0] * t[0][0] + b[1] * t[1][0] + b[2] * t[2][0], b[0] * t[0][1] + b[1] * t[1][1] + b[2] * t[2][1]]
    }

    /// `Σ b_i · N_i` (not normalized).
    #[inline]
    pub fn interpolated_normal(&self, tri: usize, b: [f64; 3]) -> DVec3 {
        let [i0, i1, i2] = self.indices[tri];
        let (i0, i1, i2) = (i0 as usize, i1 as usize, i2 as usize);
        self.view_normals[i0] * b[0] + self.view_normals[i1] * b[1] + self.view_normals[i2] * b[2]
    }

    /// Whether triangle `tri` faces the eye (`dot(cross(v1 − v0, v2 − v0), v0 − eye) < 0`).
    pub fn front_facing(&self, tri: usize) -> bool {
        let v = self.triangle(tri);
        (v[1] - v[0]).cross(v[2] - v[0]).dot(v[0]) < 0.0
    }

    fn world_bounds(&self) -> (DVec3, DVec3) {
        self.world_positions.iter().fold((DVec3::MAX, DVec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    }
}

/// One geometry of an Embree scene.
#[derive(Clone, Debug)]
pub struct GeomInfo {
    /// The scene object it belongs to.
    pub object: usize,
    /// The pass that draws it (the opaque scene also holds the light markers of pass 5).
    pub pass: Pass,
    /// Its f64 mesh.
    pub geometry: Arc<ObjectGeometry>,
    /// Embree primitive id → the mesh's triangle index (culling keeps a subset).
    pub triangles: Arc<Vec<u32>>,
}

/// What the filters of the frame's Embree scenes receive from each query: the packet being cast
/// and where the filters leave what they find.
#[derive(Debug)]
pub struct FilterContext {
    /// The exact rays of the packet (the alpha tests need the f64 ray and its pixel).
    pub rays: PacketRays,
    /// The glass candidates recorded so far (the glass filter records every one).
    pub candidates: RefCell<Vec<Candidate>>,
    /// The texture work of the alpha tests so far.
    pub textures: Cell<TextureCounters>,
    /// The alpha tests discard below this (`None`: they discard nothing). A property of the
    /// query, not of the scene: one frame's Embree scenes serve the contract's threshold and
    /// every mistake's (`crate::mistakes::alpha_threshold`).
    pub alpha_threshold: Option<f64>,
}

impl Default for FilterContext {
    /// No packet yet, the contract's threshold (`scene::shading::ALPHA_DISCARD_THRESHOLD`).
    fn default() -> Self {
        Self {
            rays: PacketRays::default(),
            candidates: RefCell::default(),
            textures: Cell::default(),
            alpha_threshold: Some(scene::shading::ALPHA_DISCARD_THRESHOLD as f64),
        }
    }
}

/// An Embree scene and what is in it.
pub struct TracedScene {
    /// Which pass it serves.
    pub pass: Pass,
    /// The committed Embree scene, queried with a [`FilterContext`].
    pub scene: embree::Scene<FilterContext>,
    /// Geometries by Embree geometry id.
    pub geoms: Vec<GeomInfo>,
    /// Pixels its geometry can cover; packets outside it skip the scene.
    pub rect: PixelRect,
    /// What the plan reports.
    pub planned: PlannedScene,
}

impl TracedScene {
    /// The geometry with Embree id `geom`.
    #[inline]
    pub fn geom(&self, geom: u32) -> &GeomInfo {
        &self.geoms[geom as usize]
    }
}

/// One Embree scene as the stats record it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PlannedScene {
    /// Its name (`opaque`, `halo object "ally"`, `glass`, `inflated halo "ally"`).
    pub name: String,
    /// Which pass it serves.
    pub pass: Pass,
    /// The objects in it, by name.
    pub objects: Vec<String>,
    /// Triangles handed to Embree.
    pub triangles: usize,
    /// Back-facing triangles left out (culled meshes only).
    pub culled_back_faces: usize,
    /// Objects with an alpha-discard filter.
    pub alpha_tested: Vec<String>,
    /// The pixel rectangle its packets are cast in.
    pub screen_rect: PixelRect,
}

/// Everything the passes trace against.
pub struct FrameGeometry {
    /// The camera.
    pub camera: RayCamera,
    /// Per scene object: its f64 mesh, for visible objects of any role.
    pub objects: Vec<Option<Arc<ObjectGeometry>>>,
    /// Pass 1 (+ light markers), if the scene has any.
    pub opaque: Option<TracedScene>,
    /// Pass 2, in `Effects::halos` order.
    pub halo_objects: Vec<TracedScene>,
    /// Pass 3, if the scene has glass.
    pub glass: Option<TracedScene>,
    /// Pass 4, in `Effects::halos` order.
    pub inflated: Vec<TracedScene>,
    /// The textures, shared with the filters.
    pub textures: Arc<[Texture]>,
}

impl FrameGeometry {
    /// The Embree scenes of passes 2–4 (halo objects, glass, halo meshes).
    pub fn pass_scenes(&self) -> impl Iterator<Item = &TracedScene> {
        self.halo_objects.iter().chain(&self.glass).chain(&self.inflated)
    }

    /// The plan: every Embree scene built, in pass order.
    pub fn plan(&self) -> Vec<PlannedScene> {
        let mut v = vec![];
        v.extend(self.opaque.iter().map(|s| s.planned.clone()));
        v.extend(self.halo_objects.iter().map(|s| s.planned.clone()));
        v.extend(self.glass.iter().map(|s| s.planned.clone()));
        v.extend(self.inflated.iter().map(|s| s.planned.clone()));
        v
    }
}

/// The texture and alpha factor whose product decides discards for `object`, when its
/// material is textured (lit with a diffuse map, unlit or glass with a texture).
pub fn alpha_source(scene: &Scene, object: usize) -> Option<(usize, f64)> {
    match scene.material_of(object).kind {
        MaterialKind::Lit { diffuse_map: Some(t), .. } => Some((t, 1.0)),
        MaterialKind::Unlit { texture: Some(t), color } => Some((t, color[3])),
        _ => None,
    }
}

/// Whether sampling `texture` (alpha times `scale`) can give alpha below 0.3 anywhere: filtering
/// only averages texels, so if every texel of every level is at or above the threshold, no
/// sample is below it.
pub fn can_discard(texture: &Texture, scale: f64) -> bool {
    can_discard_below(texture, scale, scene::shading::ALPHA_DISCARD_THRESHOLD as f64)
}

/// [`can_discard`] for alpha threshold `threshold`.
pub fn can_discard_below(texture: &Texture, scale: f64, threshold: f64) -> bool {
    let min = texture.levels.iter().flat_map(|l| l.rgba.chunks_exact(4).map(|p| p[3])).min().unwrap_or(255);
    (min as f64 / 255.0) * scale < threshold + 1e-9
}

struct Builder<'a> {
    scene: &'a Scene,
    camera: &'a RayCamera,
    builder: embree::SceneBuilder<FilterContext>,
    pass: Pass,
    geoms: Vec<GeomInfo>,
    planned: PlannedScene,
    bounds: Option<(DVec3, DVec3)>,
}

impl<'a> Builder<'a> {
    fn new(scene: &'a Scene, camera: &'a RayCamera, pass: Pass, name: String) -> Result<Self, Error> {
        Ok(Self {
            scene,
            camera,
            builder: embree::SceneBuilder::with_context(device()?)?,
            pass,
            geoms: vec![],
            planned: PlannedScene {
                name,
                pass,
                objects: vec![],
                triangles: 0,
                culled_back_faces: 0,
                alpha_tested: vec![],
                screen_rect: PixelRect { x0: 0, y0: 0, x1: 0, y1: 0 },
            },
            bounds: None,
        })
    }

    /// Adds `g` (of object `g.object`) with the triangles `kept`, with `filter`.
    fn add(
        &mut self,
        g: &Arc<ObjectGeometry>,
        kept: Arc<Vec<u32>>,
        pass: Pass,
        filter: Option<Filter>,
    ) -> Result<(), Error> {
        self.planned.objects.push(self.scene.objects[g.object].name.clone());
        self.planned.triangles += kept.len();
        self.planned.culled_back_faces += g.indices.len() - kept.len();
        if kept.is_empty() {
            return Ok(());
        }
        let world: Vec<[f32; 3]> = g.world_positions.iter().map(|p| p.as_vec3().to_array()).collect();
        let indices: Vec<[u32; 3]> = kept.iter().map(|&t| g.indices[t as usize]).collect();
        let id = match filter {
            Some(f) => self.builder.add_triangle_mesh_with_context_filter(&world, &indices, f)?,
            None => self.builder.add_triangle_mesh(&world, &indices)?,
        };
        if id as usize != self.geoms.len() {
            return Err(Error::Internal(InternalError::GeometryId { got: id, expected: self.geoms.len() }));
        }
        self.geoms.push(GeomInfo { object: g.object, pass, geometry: g.clone(), triangles: kept });
        let (lo, hi) = g.world_bounds();
        self.bounds = Some(match self.bounds {
            None => (lo, hi),
            Some((a, b)) => (a.min(lo), b.max(hi)),
        });
        Ok(())
    }

    fn commit(mut self) -> Result<TracedScene, Error> {
        let rect = match self.bounds {
            Some((lo, hi)) => self.camera.screen_rect(lo, hi),
            None => PixelRect { x0: 0, y0: 0, x1: 0, y1: 0 },
        };
        self.planned.screen_rect = rect;
        Ok(TracedScene { pass: self.pass, scene: self.builder.commit()?, geoms: self.geoms, rect, planned: self.planned })
    }
}

/// An Embree filter closure.
type Filter = Box<dyn Fn(&embree::FilterHit, &FilterContext) -> bool + Send + Sync>;

/// The triangles of `g` handed to Embree: the front-facing ones, or all for two-sided meshes.
fn kept_triangles(g: &ObjectGeometry, two_sided: bool) -> Arc<Vec<u32>> {
    Arc::new((0..g.indices.len()).filter(|&t| two_sided || g.front_facing(t)).map(|t| t as u32).collect())
}

/// The alpha-discard filter of object `g` in builder `b`, if its material can discard at the
/// highest threshold a query may ask for (the queries' [`FilterContext::alpha_threshold`]: the
/// contract's or a mistake's).
fn alpha_filter(b: &mut Builder, g: &Arc<ObjectGeometry>, kept: &Arc<Vec<u32>>, textures: &Arc<[Texture]>) -> Option<Filter> {
    let (scene, camera) = (b.scene, b.camera);
    let (texture, scale) = alpha_source(scene, g.object)?;
    if !can_discard_below(&textures[texture], scale, crate::mistakes::HIGHEST_ALPHA_THRESHOLD) {
        return None;
    }
    b.planned.alpha_tested.push(scene.objects[g.object].name.clone());
    let test = AlphaTest { camera: *camera, geometry: g.clone(), triangles: kept.clone(), textures: textures.clone(), texture, scale };
    Some(Box::new(move |c: &embree::FilterHit, context: &FilterContext| test.accepts_candidate(c, context)))
}

/// Builds the geometry of one frame of `scene` (as it stands) seen by `camera`, with mistake
/// `mistake` of the catalogue where it changes the geometry (`crate::mistakes`: the halo
/// meshes, the glass's culling; the alpha test's threshold is the queries').
pub fn build(scene: &Scene, effects: &Effects, camera: &RayCamera, mistake: Mutants) -> Result<FrameGeometry, Error> {
    let textures: Arc<[Texture]> = scene.textures.clone().into();
    let mut objects: Vec<Option<Arc<ObjectGeometry>>> = vec![None; scene.objects.len()];
    let used = effects.opaque.iter().chain(effects.halos.iter().map(|h| &h.object)).chain(&effects.glass).chain(&effects.light_markers);
    for &i in used {
        objects[i] = Some(Arc::new(ObjectGeometry::new(scene, i, &scene.meshes[scene.objects[i].mesh].mesh)));
    }
    let geometry = |i: usize| objects[i].clone().expect("built above");

    let opaque = if effects.opaque.is_empty() && effects.light_markers.is_empty() {
        None
    } else {
        let mut b = Builder::new(scene, camera, Pass::Opaque, Pass::Opaque.name().into())?;
        for &i in &effects.opaque {
            let g = geometry(i);
            let kept = kept_triangles(&g, false);
            let f = alpha_filter(&mut b, &g, &kept, &textures);
            b.add(&g, kept, Pass::Opaque, f)?;
        }
        for &i in &effects.light_markers {
            let g = geometry(i);
            let skip: Filter = Box::new(|c, _| c.ray_id & SKIP_MARKERS == 0);
            b.add(&g, kept_triangles(&g, false), Pass::LightMarkers, Some(skip))?;
        }
        Some(b.commit()?)
    };

    let mut halo_objects = vec![];
    let mut inflated = vec![];
    for h in &effects.halos {
        let name = &scene.objects[h.object].name;
        let g = geometry(h.object);
        let mut b = Builder::new(scene, camera, Pass::HaloObjects, format!("{} {name:?}", Pass::HaloObjects.draw_name()))?;
        let kept = kept_triangles(&g, false);
        let f = alpha_filter(&mut b, &g, &kept, &textures);
        b.add(&g, kept, Pass::HaloObjects, f)?;
        halo_objects.push(b.commit()?);

        let halo = scene.objects[h.object].halo.expect("a halo effect's object has a halo");
        let mesh = crate::mistakes::inflated(&scene.meshes[scene.objects[h.object].mesh].mesh, halo.thickness as f32, mistake);
        let gi = Arc::new(ObjectGeometry::new(scene, h.object, &mesh));
        let mut b = Builder::new(scene, camera, Pass::Halos, format!("{} {name:?}", Pass::Halos.draw_name()))?;
        b.add(&gi, kept_triangles(&gi, false), Pass::Halos, None)?;
        inflated.push(b.commit()?);
    }

    let glass = if effects.glass.is_empty() {
        None
    } else {
        let mut b = Builder::new(scene, camera, Pass::Glass, Pass::Glass.name().into())?;
        for &i in &effects.glass {
            let g = geometry(i);
            let record: Filter = Box::new(crate::glass::record_candidate);
            let two_sided = !mistake.has(Mutant::GlassCullsBack);
            b.add(&g, kept_triangles(&g, two_sided), Pass::Glass, Some(record))?;
        }
        Some(b.commit()?)
    };

    Ok(FrameGeometry { camera: *camera, objects, opaque, halo_objects, glass, inflated, textures })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intersect_plane_finds_point_and_barycentrics() {
        let v = [DVec3::new(-1.0, -1.0, -5.0), DVec3::new(1.0, -1.0, -5.0), DVec3::new(-1.0, 1.0, -5.0)];
        let (t, b1, b2) = intersect_plane(&v, DVec3::new(0.2, 0.1, -1.0)).unwrap();
        let p = DVec3::new(0.2, 0.1, -1.0) * t;
        let q = v[0] * (1.0 - b1 - b2) + v[1] * b1 + v[2] * b2;
        assert!((t - 5.0).abs() < 1e-14 && (p - q).length() < 1e-14, "t {t} p {p} q {q}");
        assert!(intersect_plane(&v, DVec3::new(1.0, 0.0, 0.0)).is_none());
    }

    #[test]
    fn uv_plane_matches_barycentric_interpolation() {
        let v = [DVec3::new(-1.0, -0.5, -4.0), DVec3::new(1.5, -1.0, -6.0), DVec3::new(0.2, 1.2, -5.0)];
        let uv = [[0.1, 0.9], [3.0, 0.2], [-1.5, 7.0]];
        let plane = UvPlane::new(v, uv);
        // Inside and outside the triangle (extrapolated, as helper lanes do).
        for d in [DVec3::new(0.01, 0.02, -1.0), DVec3::new(0.5, -0.4, -1.0), DVec3::new(-0.9, 0.8, -1.0)] {
            let (_, b1, b2) = intersect_plane(&v, d).unwrap();
            let b0 = 1.0 - b1 - b2;
            let want = [0, 1].map(|k| b0 * uv[0][k] + b1 * uv[1][k] + b2 * uv[2][k]);
            let got = plane.at(d);
            assert!((got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12, "{got:?} vs {want:?}");
        }
    }
}
