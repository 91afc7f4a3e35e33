//! What every pass shares: the [`Tracer`] (the frame's geometry and camera limits), the
//! [`Packet`] in flight (a 4×4 block of samples: its valid lanes, f32 directions for Embree and
//! exact f64 rays), one query of an Embree scene for a packet ([`Tracer::query`]), each hit
//! recomputed exactly ([`Hit`]), and what passes 1 and 2 leave for the others
//! ([`DepthStencil`]).
//!
//! Every hit Embree reports is recomputed in f64: the exact view-space ray (origin at the eye)
//! meets the reported triangle's plane, giving `t` (the view depth) and the barycentrics the
//! shading uses. Embree (f32) only decides which triangle is hit.

use glam::DVec3;

use scene::{Effects, Scene};

use crate::camera::{PacketRays, RayCamera};
use crate::counts::TextureCounters;
use crate::embree::{self, RayHit16};
use crate::filters::{Candidate, FilterContext};
use crate::geometry::{FrameGeometry, GeomInfo, TracedScene};
use crate::mesh::ObjectGeometry;
use crate::mistakes::passes::PassMistakes;
use crate::sample::Color;
use crate::PACKET;

/// A hit recomputed exactly: triangle `tri` of `g` at view depth `t`, barycentrics `b`.
#[derive(Clone, Copy)]
pub(crate) struct Hit<'g> {
    pub(crate) g: &'g ObjectGeometry,
    pub(crate) tri: usize,
    pub(crate) t: f64,
    pub(crate) b: [f64; 3],
}

impl<'g> Hit<'g> {
    /// Where lane `lane` of `rays` shades this hit, and along which ray: the hit itself with
    /// supersampling; with MSAA the point where the pixel centre's ray meets the hit
    /// triangle's plane (the sample's own hit where that ray is parallel to the plane).
    #[inline]
    pub(crate) fn shaded(&self, rays: &PacketRays, lane: usize) -> (Hit<'g>, DVec3) {
        if !rays.shade_at_centre {
            return (*self, rays.view_dirs[lane]);
        }
        let dir = rays.shade_dirs[lane];
        match self.g.intersect(self.tri, dir) {
            Some((t, b)) if t.is_finite() && t > 0.0 && b.iter().all(|v| v.is_finite()) => (Hit { t, b, ..*self }, dir),
            _ => (*self, rays.view_dirs[lane]),
        }
    }
}

/// Per lane, Embree's nearest hit: the geometry, the triangle's index in its mesh, the hit.
pub(crate) type Hits<'g> = [Option<(&'g GeomInfo, usize, embree::Hit)>; PACKET];

/// One packet: the 4×4 block at `(bx, by)` at one sub-pixel offset.
pub(crate) struct Packet {
    pub(crate) bx: u32,
    pub(crate) by: u32,
    /// Embree's valid mask: -1 for lanes inside the frame.
    pub(crate) valid: [i32; PACKET],
    /// f32 world directions (Embree's rays).
    pub(crate) dirs: [[f32; 3]; PACKET],
    /// The exact rays and their pixels.
    pub(crate) rays: PacketRays,
    /// Valid lanes.
    pub(crate) n: u64,
}

impl Packet {
    /// Whether the packet's block meets the screen rectangle of `ts`.
    pub(crate) fn meets(&self, ts: &TracedScene) -> bool {
        ts.rect.overlaps(self.bx, self.by, 4, 4)
    }
}

/// What passes 1 and 2 leave per lane for the later passes.
pub(crate) struct DepthStencil<'g> {
    /// The passes-1–2 depth (∞ where nothing was hit).
    pub(crate) depth: [f64; PACKET],
    /// The surface owning the final depth (light markers take it in pass 5).
    pub(crate) owner: [Option<Hit<'g>>; PACKET],
    /// The stencil bits after pass 2.
    pub(crate) stencil: [u8; PACKET],
}

/// A lane's surface shaded at its pixel centre under MSAA: object, triangle, colour, specular
/// term. MSAA shades once per pixel and primitive, so every sample of the pixel that hits the
/// same triangle takes this colour (exactly what shading it again would give).
pub(crate) type Shaded = Option<(usize, usize, [f64; 3], f64)>;

/// One query of a packet as the contract cast it ([`QueryLog`]): its inputs and what it found.
#[derive(Clone, Copy, Debug)]
struct LoggedQuery {
    /// The Embree scene's address (a contract's geometry outlives its log, so no other scene
    /// has it while the log is read).
    scene: usize,
    /// The lanes cast (bit per lane).
    valid: u16,
    flags: u32,
    tfar: [f32; PACKET],
    /// Its hits and glass candidates: ranges of [`QueryLog::hits`] and [`QueryLog::candidates`].
    hits: (u32, u32),
    candidates: (u32, u32),
    /// The alpha tests' work during the query (none: its result does not depend on the
    /// threshold).
    work: TextureCounters,
}

/// The queries of one band of a contract's frame, per packet (block × sample): what a
/// hypothesis's render of those blocks takes instead of casting the same rays again. A query is
/// replayed only when the hypothesis asks exactly the same one (the same scene, lanes, `tfar`
/// and flags: a mistake of pass logic that changes a depth bound casts afresh), and when it ran
/// alpha tests, only if the hypothesis's threshold is the contract's.
#[derive(Default)]
pub(crate) struct QueryLog {
    queries: Vec<LoggedQuery>,
    hits: Vec<(u8, embree::Hit)>,
    candidates: Vec<Candidate>,
    /// Per packet slot, the range of `queries` (empty for the blocks not kept).
    slots: Vec<(u32, u32)>,
}

impl QueryLog {
    /// An empty log of `slots` packet slots.
    pub(crate) fn new(slots: usize) -> Self {
        QueryLog { slots: vec![(0, 0); slots], ..Default::default() }
    }

    /// Where the queries of the next block start (to [`QueryLog::drop_from`]).
    pub(crate) fn mark(&self) -> (usize, usize, usize) {
        (self.queries.len(), self.hits.len(), self.candidates.len())
    }

    /// Forgets the queries logged since `mark` (a block no hypothesis traces again).
    pub(crate) fn drop_from(&mut self, mark: (usize, usize, usize), slots: std::ops::Range<usize>) {
        self.queries.truncate(mark.0);
        self.hits.truncate(mark.1);
        self.candidates.truncate(mark.2);
        for s in &mut self.slots[slots] {
            *s = (0, 0);
        }
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        self.queries.len() * std::mem::size_of::<LoggedQuery>() + self.hits.len() * std::mem::size_of::<(u8, embree::Hit)>() + self.candidates.len() * std::mem::size_of::<Candidate>() + self.slots.len() * 8
    }
}

/// What a band's queries do with a [`QueryLog`]: write the contract's, or read it.
#[derive(Default)]
pub(crate) enum Logging<'l> {
    /// Neither.
    #[default]
    Off,
    /// The contract's render: every query is logged.
    Record(QueryLog),
    /// A hypothesis's render: queries equal to the contract's are read from its log (`alpha`:
    /// whether the hypothesis's alpha threshold is the contract's).
    Replay { log: &'l QueryLog, alpha: bool },
}

/// A glass surface shaded at its pixel centre under MSAA: geometry, triangle, and its colour and
/// alpha (`None`: discarded).
pub(crate) type GlassShaded = (u32, u32, Option<([f64; 3], f64)>);

/// Per-band buffers reused from packet to packet.
#[derive(Default)]
pub(crate) struct Scratch<'l> {
    /// The band's query log, and the packet slot being traced with its queries so far.
    pub(crate) logging: Logging<'l>,
    slot: usize,
    ordinal: u32,
    /// Rays read from the log so far.
    pub(crate) replayed: u64,
    /// Under MSAA, per lane of the 4×4 block being traced, the surface last shaded there
    /// (cleared when the band moves to the next block).
    pub(crate) shaded: [Shaded; PACKET],
    /// Likewise per lane, the glass surfaces shaded there (geometry, triangle, colour and alpha
    /// or a discard), cleared with `shaded`.
    pub(crate) glass_shaded: [Vec<GlassShaded>; PACKET],
    pub(crate) rays: RayHit16,
    pub(crate) candidates: Vec<Candidate>,
    pub(crate) per_lane: [Vec<GlassHit>; PACKET],
    /// What the queries hand the filters: the packet in flight ([`FilterContext::rays`], set
    /// per packet), the glass candidates, the alpha tests' work.
    pub(crate) context: FilterContext,
}

impl<'l> Scratch<'l> {
    /// Fresh buffers, the queries logged or read as `logging` says.
    pub(crate) fn new(logging: Logging<'l>) -> Self {
        Scratch { logging, ..Default::default() }
    }

    /// The next packet traced is packet slot `slot` of the band (its block × its sample).
    pub(crate) fn begin_packet(&mut self, slot: usize) {
        (self.slot, self.ordinal) = (slot, 0);
    }
}

/// The per-frame state every pass reads.
pub(crate) struct Tracer<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) effects: &'a Effects,
    pub(crate) geometry: &'a FrameGeometry,
    eye: [f32; 3],
    near: f32,
    /// `far` as an f32 `tfar` (rounded up).
    pub(crate) far: f32,
    /// The clear colour.
    pub(crate) clear: Color,
    /// Whether a sample's normal is used (the layers, the normals view).
    pub(crate) keep_normal: bool,
    /// MSAA: samples are shaded at their pixel's centre ([`Hit::shaded`]).
    pub(crate) shade_at_centre: bool,
    /// Whether a sample's specular term is kept ([`crate::Outputs::specular`]).
    pub(crate) keep_specular: bool,
    /// The mistake's changes of pass logic (none for the contract).
    pub(crate) mistakes: PassMistakes,
    /// The alpha tests' threshold of every query (`None`: no discard).
    pub(crate) alpha_threshold: Option<f64>,
    /// The sky, when the scene has one (`crate::sky`).
    pub(crate) sky: Option<&'a crate::sky::SkyLookup>,
}

/// `v` as f32, rounded up (so a `tfar` from an f64 depth never cuts a hit the exact test keeps).
pub(crate) fn f32_up(v: f64) -> f32 {
    let f = v as f32;
    if (f as f64) < v {
        f.next_up()
    } else {
        f
    }
}

impl<'a> Tracer<'a> {
    /// The tracer of `scene`'s frame: its effects and geometry.
    pub(crate) fn new(scene: &'a Scene, effects: &'a Effects, geometry: &'a FrameGeometry, keep_normal: bool, mistakes: PassMistakes) -> Self {
        let cam = &geometry.camera;
        let c = scene.clear_color;
        Self {
            scene,
            effects,
            geometry,
            eye: cam.eye.as_vec3().to_array(),
            near: cam.near as f32,
            far: f32_up(cam.far),
            clear: Color::opaque([c[0], c[1], c[2]]),
            keep_normal,
            shade_at_centre: false,
            keep_specular: false,
            mistakes,
            alpha_threshold: Some(scene::shading::ALPHA_DISCARD_THRESHOLD as f64),
            sky: None,
        }
    }

    /// The frame's camera.
    pub(crate) fn camera(&self) -> &RayCamera {
        &self.geometry.camera
    }

    /// Sets up the packet of the 4×4 block at `(bx, by)`, sample `offset`: valid mask, f32
    /// world directions, and the exact rays.
    pub(crate) fn packet(&self, bx: u32, by: u32, offset: [f64; 2]) -> Packet {
        let cam = self.camera();
        let mut valid = [0i32; PACKET];
        let mut dirs = [[0f32; 3]; PACKET];
        let shade_at_centre = self.shade_at_centre && offset != [0.5, 0.5];
        let centred = offset == [0.5, 0.5] || shade_at_centre;
        let mut rays = PacketRays { view_dirs: [DVec3::ZERO; PACKET], shade_dirs: [DVec3::ZERO; PACKET], pixels: [[0; 2]; PACKET], centred, shade_at_centre };
        let mut n = 0;
        for lane in 0..PACKET {
            let (x, y) = (bx + (lane % 4) as u32, by + (lane / 4) as u32);
            if x >= cam.width || y >= cam.height {
                continue;
            }
            valid[lane] = -1;
            n += 1;
            let (sx, sy) = (x as f64 + offset[0], y as f64 + offset[1]);
            rays.view_dirs[lane] = cam.view_direction(sx, sy);
            rays.shade_dirs[lane] = if shade_at_centre { cam.view_direction(x as f64 + 0.5, y as f64 + 0.5) } else { rays.view_dirs[lane] };
            dirs[lane] = cam.world_direction(sx, sy).as_vec3().to_array();
            rays.pixels[lane] = [x, y];
        }
        Packet { bx, by, valid, dirs, rays, n }
    }

    /// Nearest hits of the lanes `valid` of packet `pk` in `ts` over `[near, tfar]`, ray ids
    /// `lane | flags`, the filters given `scratch.context` (which holds `pk`'s rays; the glass
    /// filter leaves its candidates there) — cast, or read from the contract's log
    /// ([`Logging`]), which gives the same hits, candidates and filter work.
    pub(crate) fn query<'g>(&self, scratch: &mut Scratch, ts: &'g TracedScene, pk: &Packet, valid: &[i32; PACKET], tfar: &[f32; PACKET], flags: u32) -> Hits<'g> {
        let ordinal = scratch.ordinal;
        scratch.ordinal += 1;
        let scene = ts as *const TracedScene as usize;
        let lanes = (0..PACKET).filter(|&l| valid[l] != 0).fold(0u16, |m, l| m | 1 << l);
        if let Logging::Replay { log, alpha } = &scratch.logging {
            let (start, end) = log.slots[scratch.slot];
            let same = |q: &LoggedQuery| q.scene == scene && q.valid == lanes && q.flags == flags && (0..PACKET).all(|l| valid[l] == 0 || q.tfar[l].to_bits() == tfar[l].to_bits()) && (*alpha || q.work.alpha_tests == 0);
            if let Some(q) = (start + ordinal < end).then(|| &log.queries[(start + ordinal) as usize]).filter(|q| same(q)) {
                let mut out: Hits<'g> = [None; PACKET];
                for &(lane, h) in &log.hits[q.hits.0 as usize..q.hits.1 as usize] {
                    let gi = ts.geom(h.geom_id);
                    out[lane as usize] = Some((gi, gi.triangles[h.prim_id as usize] as usize, h));
                }
                scratch.context.candidates.borrow_mut().extend_from_slice(&log.candidates[q.candidates.0 as usize..q.candidates.1 as usize]);
                scratch.context.textures.set(scratch.context.textures.get() + q.work);
                scratch.replayed += lanes.count_ones() as u64;
                return out;
            }
        }
        let (before, candidates_before) = (scratch.context.textures.get(), scratch.context.candidates.borrow().len());
        let out = self.cast(&mut scratch.rays, ts, pk, valid, tfar, flags, &scratch.context);
        if let Logging::Record(log) = &mut scratch.logging {
            let after = scratch.context.textures.get();
            let hits_start = log.hits.len() as u32;
            log.hits.extend((0..PACKET).filter_map(|l| out[l].map(|(_, _, h)| (l as u8, h))));
            let c_start = log.candidates.len() as u32;
            log.candidates.extend_from_slice(&scratch.context.candidates.borrow()[candidates_before..]);
            let q = LoggedQuery {
                scene,
                valid: lanes,
                flags,
                tfar: *tfar,
                hits: (hits_start, log.hits.len() as u32),
                candidates: (c_start, log.candidates.len() as u32),
                work: after - before,
            };
            let slot = &mut log.slots[scratch.slot];
            if slot.1 == 0 {
                *slot = (log.queries.len() as u32, log.queries.len() as u32);
            }
            log.queries.push(q);
            slot.1 += 1;
        }
        out
    }

    /// [`Tracer::query`] cast in Embree: `rh` is scratch space (every valid lane is set here;
    /// Embree ignores the others), `context` what the filters get.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn cast<'g>(&self, rh: &mut RayHit16, ts: &'g TracedScene, pk: &Packet, valid: &[i32; PACKET], tfar: &[f32; PACKET], flags: u32, context: &FilterContext) -> Hits<'g> {
        for lane in 0..PACKET {
            if valid[lane] != 0 {
                rh.set(lane, self.eye, pk.dirs[lane], self.near, tfar[lane]);
                rh.ray.id[lane] = lane as u32 | flags;
            }
        }
        // Primary rays of a 4×4 tile share their origin and nearly their direction.
        ts.scene.intersect16_in(valid, rh, crate::embree::Coherence::Coherent, context);
        let mut out: Hits<'g> = [None; PACKET];
        for lane in 0..PACKET {
            if valid[lane] == 0 {
                continue;
            }
            if let Some(h) = rh.hit(lane) {
                let gi = ts.geom(h.geom_id);
                out[lane] = Some((gi, gi.triangles[h.prim_id as usize] as usize, h));
            }
        }
        out
    }

    /// The exact f64 hit of Embree's hit `h` on triangle `tri` of `gi` along view ray `dir`.
    #[inline]
    pub(crate) fn exact<'g>(gi: &'g GeomInfo, tri: usize, h: &embree::Hit, dir: DVec3) -> Hit<'g> {
        let g = &*gi.geometry;
        match g.intersect(tri, dir) {
            Some((t, b)) if t.is_finite() && b.iter().all(|v| v.is_finite()) => Hit { g, tri, t, b },
            _ => {
                let (u, v) = (h.u as f64, h.v as f64);
                Hit { g, tri, t: h.t as f64, b: [1.0 - u - v, u, v] }
            }
        }
    }
}

/// One glass surface on a ray, recomputed exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlassHit {
    /// Embree geometry id: draw order of the object.
    pub geom: u32,
    /// Triangle index within the object's mesh.
    pub tri: u32,
    /// Its three vertex indices (to recognise edge neighbours).
    pub vertices: [u32; 3],
    /// View depth.
    pub t: f64,
    /// Barycentrics.
    pub b: [f64; 3],
}

/// Sorts one ray's glass hits into draw order and drops the second of two edge-adjacent
/// triangles of one object hit at the same depth (the fill rule: see `passes::glass`).
pub fn into_draw_order(hits: &mut Vec<GlassHit>) {
    hits.sort_by_key(|h| (h.geom, h.tri));
    let mut kept: Vec<GlassHit> = Vec::with_capacity(hits.len());
    for h in hits.drain(..) {
        let duplicate = kept.iter().any(|k| {
            k.geom == h.geom
                && (k.t - h.t).abs() <= 1e-9 * h.t.abs().max(k.t.abs())
                && k.vertices.iter().filter(|v| h.vertices.contains(v)).count() >= 2
        });
        if !duplicate {
            kept.push(h);
        }
    }
    *hits = kept;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(geom: u32, tri: u32, vertices: [u32; 3], t: f64) -> GlassHit {
        GlassHit { geom, tri, vertices, t, b: [1.0 / 3.0; 3] }
    }

    #[test]
    fn glass_draw_order_is_object_then_triangle_not_depth() {
        let mut v = vec![hit(1, 0, [0, 1, 2], 1.0), hit(0, 5, [0, 1, 2], 9.0), hit(0, 2, [3, 4, 5], 3.0)];
        into_draw_order(&mut v);
        let order: Vec<_> = v.iter().map(|h| (h.geom, h.tri)).collect();
        assert_eq!(order, vec![(0, 2), (0, 5), (1, 0)]);
    }

    #[test]
    fn glass_shared_edge_hit_composites_once() {
        let mut v = vec![hit(0, 1, [0, 2, 3], 4.0), hit(0, 0, [0, 1, 2], 4.0), hit(1, 0, [0, 2, 3], 4.0)];
        into_draw_order(&mut v);
        let order: Vec<_> = v.iter().map(|h| (h.geom, h.tri)).collect();
        assert_eq!(order, vec![(0, 0), (1, 0)], "the second triangle of object 0 is the same surface point");
    }
}
