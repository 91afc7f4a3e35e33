//! What Embree's filters run on a candidate hit, and what every query hands them
//! ([`FilterContext`]): the exact rays of the packet, where the glass filter records its
//! candidates ([`record_candidate`]), where the alpha tests ([`AlphaTest`]) count their work,
//! and the alpha threshold of the query (the contract's, or a mistake's). The light markers'
//! filter rejects rays flagged [`SKIP_MARKERS`].

use glam::DVec3;
use std::cell::{Cell, RefCell};
use std::sync::Arc;

use scene::{MaterialKind, Scene, Texture};

use crate::camera::{PacketRays, RayCamera};
use crate::counts::TextureCounters;
use crate::embree::FilterHit;
use crate::mesh::{plane_uv, uv_derivatives, ObjectGeometry};
use crate::textures::{lod_biased, sample};

/// Ray-id flag: the opaque scene's light markers reject this ray (used to find the pass-1 hit
/// behind a marker).
pub const SKIP_MARKERS: u32 = 1 << 31;

/// Ray-id bits that hold the packet lane.
pub const LANE_MASK: u32 = 0xff;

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

/// The alpha test of one textured object, run by its Embree filter on every candidate hit.
pub struct AlphaTest {
    /// The frame's camera (for the neighbour pixels' rays).
    pub camera: RayCamera,
    /// The object's f64 mesh.
    pub geometry: Arc<ObjectGeometry>,
    /// Embree primitive id → triangle index.
    pub triangles: Arc<Vec<u32>>,
    /// The scene's textures.
    pub textures: Arc<[Texture]>,
    /// Which texture carries the alpha.
    pub texture: usize,
    /// Factor on the texture's alpha (the unlit colour's alpha; 1 for diffuse maps).
    pub scale: f64,
    /// Added to the level of detail (`scene::Formula::lod_bias`).
    pub lod_bias: f64,
}

impl AlphaTest {
    /// The alpha at the point where view ray `dir` (of pixel `pixel`; `centred`: through its
    /// centre) meets triangle `tri`.
    pub fn alpha(&self, camera: &RayCamera, tri: usize, dir: DVec3, pixel: [u32; 2], centred: bool) -> f64 {
        let g = &self.geometry;
        let uv = plane_uv(g, tri, dir);
        let tex = &self.textures[self.texture];
        if !tex.sampler.uses_lod() {
            return sample(tex, uv, 0.0)[3] * self.scale;
        }
        let (ddx, ddy) = uv_derivatives(camera, g, tri, pixel, centred.then_some(uv));
        sample(tex, uv, lod_biased(tex, ddx, ddy, self.lod_bias))[3] * self.scale
    }

    /// Embree filter body: accept the candidate unless its alpha is below the query's threshold
    /// ([`FilterContext::alpha_threshold`]: the contract's 0.3, `ALPHA_DISCARD_THRESHOLD`, or a
    /// mistake's; none: accept every candidate, untested). The exact f64 ray of the candidate's
    /// lane comes from the query's context, which also counts the work.
    pub fn accepts_candidate(&self, c: &FilterHit, context: &FilterContext) -> bool {
        let Some(threshold) = context.alpha_threshold else { return true };
        let tri = self.triangles[c.prim_id as usize] as usize;
        let mut work = context.textures.get();
        // One alpha test: one lookup, with the quad's two derivative rays.
        work.alpha_tests += 1;
        work.samples += 1;
        if self.textures[self.texture].sampler.uses_lod() {
            work.derivative_rays += 2;
        }
        context.textures.set(work);
        let p = &context.rays;
        let lane = (c.ray_id & LANE_MASK) as usize;
        // With MSAA the fragment's alpha is its pixel centre's: a discard drops every sample
        // its primitive covers.
        self.alpha(&self.camera, tri, p.shade_dirs[lane], p.pixels[lane], p.centred) >= threshold
    }
}

/// A glass candidate recorded by the filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Candidate {
    /// Packet lane.
    pub lane: u32,
    /// Embree geometry id (object file order within the glass scene).
    pub geom: u32,
    /// Embree primitive id.
    pub prim: u32,
}

/// The glass scene's filter: records the candidate in the query's context and rejects it.
pub fn record_candidate(c: &FilterHit, context: &FilterContext) -> bool {
    context.candidates.borrow_mut().push(Candidate { lane: c.ray_id & LANE_MASK, geom: c.geom_id, prim: c.prim_id });
    false
}
