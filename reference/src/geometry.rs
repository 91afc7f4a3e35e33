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
//! ([`crate::filters::AlphaTest`]), and rejects the hit below the query's threshold (0.3) so the ray continues.
//!
//! **What the filters know.** Embree hands a filter the f32 ray, its id (the packet lane and
//! flags) and the candidate; everything else comes from the query itself: every query of these
//! scenes passes a [`FilterContext`] (the exact rays of the packet, where the glass filter
//! records its candidates, where the alpha tests count their work), which Embree carries to the
//! filters through its ray query context. Nothing is kept per thread.

use glam::DVec3;
use std::sync::{Arc, OnceLock};

use scene::mutants::{Mutant, Mutants};
use scene::{Effects, Pass, Scene, Texture};

use crate::camera::{PixelRect, RayCamera};
use crate::embree;
use crate::filters::{alpha_source, can_discard_below, record_candidate, AlphaTest, FilterContext, SKIP_MARKERS};
pub use crate::mesh::ObjectGeometry;
use crate::{Error, InternalError};

/// The process-wide Embree device, created on first use (device creation spins up Embree's
/// thread pool: reused by every frame).
pub fn device() -> Result<&'static embree::Device, Error> {
    static DEVICE: OnceLock<Result<embree::Device, embree::Error>> = OnceLock::new();
    DEVICE.get_or_init(|| embree::Device::with_config("verbose=0")).as_ref().map_err(|e| Error::Embree(e.clone()))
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
    if !can_discard_below(&textures[texture], scale, crate::mistakes::mesh::HIGHEST_ALPHA_THRESHOLD) {
        return None;
    }
    b.planned.alpha_tested.push(scene.objects[g.object].name.clone());
    let test = AlphaTest { camera: *camera, geometry: g.clone(), triangles: kept.clone(), textures: textures.clone(), texture, scale, lod_bias: scene.formula.lod_bias };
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
        let mesh = crate::mistakes::mesh::inflated(&scene.meshes[scene.objects[h.object].mesh].mesh, halo.thickness as f32, mistake);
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
            let record: Filter = Box::new(record_candidate);
            // Culling back faces keeps the front-facing triangles, culling front faces the others.
            let (front, back) = (!mistake.has(Mutant::GlassCullsFront), !mistake.has(Mutant::GlassCullsBack));
            let kept = Arc::new((0..g.indices.len()).filter(|&t| if g.front_facing(t) { front } else { back }).map(|t| t as u32).collect());
            b.add(&g, kept, Pass::Glass, Some(record))?;
        }
        Some(b.commit()?)
    };

    Ok(FrameGeometry { camera: *camera, objects, opaque, halo_objects, glass, inflated, textures })
}
