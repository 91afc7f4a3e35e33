//! What every pass shares: the [`Tracer`] (the frame's geometry, surfaces and camera limits), the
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
use crate::embree::{self, RayHit16};
use crate::film::Color;
use crate::geometry::{FilterContext, FrameGeometry, GeomInfo, ObjectGeometry, TracedScene};
use crate::glass::{Candidate, GlassHit};
use crate::mistakes::PassMistakes;
use crate::surface::Surfaces;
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

/// Per-band buffers reused from packet to packet.
#[derive(Default)]
pub(crate) struct Scratch {
    /// Under MSAA, per lane of the 4×4 block being traced, the surface last shaded there
    /// (cleared when the band moves to the next block).
    pub(crate) shaded: [Shaded; PACKET],
    pub(crate) rays: RayHit16,
    pub(crate) candidates: Vec<Candidate>,
    pub(crate) per_lane: [Vec<GlassHit>; PACKET],
    /// What the queries hand the filters: the packet in flight ([`FilterContext::rays`], set
    /// per packet), the glass candidates, the alpha tests' work.
    pub(crate) context: FilterContext,
}

/// The per-frame state every pass reads.
pub(crate) struct Tracer<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) effects: &'a Effects,
    pub(crate) geometry: &'a FrameGeometry,
    pub(crate) surfaces: Surfaces<'a>,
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
    /// The tracer of `scene`'s frame: its effects, geometry and surfaces.
    pub(crate) fn new(scene: &'a Scene, effects: &'a Effects, geometry: &'a FrameGeometry, surfaces: Surfaces<'a>, keep_normal: bool, mistakes: PassMistakes) -> Self {
        let cam = &geometry.camera;
        let c = scene.clear_color;
        Self {
            scene,
            effects,
            geometry,
            surfaces,
            eye: cam.eye.as_vec3().to_array(),
            near: cam.near as f32,
            far: f32_up(cam.far),
            clear: Color::opaque([c[0], c[1], c[2]]),
            keep_normal,
            shade_at_centre: false,
            keep_specular: false,
            mistakes,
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
    /// `lane | flags`, the filters given `context` (which holds `pk`'s rays). `rh` is scratch
    /// space (every valid lane is set here; Embree ignores the others).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn query<'g>(&self, rh: &mut RayHit16, ts: &'g TracedScene, pk: &Packet, valid: &[i32; PACKET], tfar: &[f32; PACKET], flags: u32, context: &FilterContext) -> Hits<'g> {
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
