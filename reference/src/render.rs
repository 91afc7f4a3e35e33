//! The renderer: the frame contract's five passes evaluated per sample, over bands of 4 pixel
//! rows in parallel (rayon), each band traced as 4×4 packets (`rtcIntersect16`).
//!
//! Per sample (one packet lane), in the GPU's pass order:
//! 1. **Pass 1** — the opaque scene's nearest front-facing hit (alpha holes rejected in
//!    Embree). If that is a light marker, the lane is cast again skipping markers, to find the
//!    pass-1 surface behind it.
//! 2. **Pass 2** — each halo object's nearest front-facing hit. The passes-1–2 depth is the
//!    nearest of all; its surface gives the colour (a tie goes to the earlier draw: the depth
//!    test is "less"). The stencil bits follow [`crate::halos::stencil_bits`].
//! 3. **Pass 3** — every glass surface with `t` below that depth, in draw order, blended.
//! 4. **Pass 4** — each halo, in file order, where its bit is clear and its inflated mesh is
//!    hit (enemy: in front of the passes-1–2 depth; ally: anywhere), overwrites the colour.
//! 5. **Pass 5** — a light marker nearer than the passes-1–2 depth overwrites the colour with
//!    its light's diffuse colour (drawn last, so glass in front of it does not tint it).
//!
//! Every hit Embree reports is recomputed in f64: the exact view-space ray (origin at the eye)
//! meets the reported triangle's plane, giving `t` (the view depth) and the barycentrics the
//! shading uses. Embree (f32) only decides which triangle is hit.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::DVec3;
use rayon::prelude::*;

use scene::model::MAX_HALOS;
use scene::{view, Effects, Scene, View};

use crate::camera::{self, sample_offsets, PacketRays, RayCamera};
use crate::embree::{self, RayHit16};
use crate::film::{quantize, Color, Frame};
use crate::geometry::{self, FrameGeometry, GeomInfo, ObjectGeometry, Surface, TracedScene, SKIP_MARKERS};
use crate::glass::{self, Candidate, GlassHit};
use crate::halos;
use crate::shading::{LitShader, Maps, ObjectMaterial, Shader, ShadingCounts, SurfacePoint};
use crate::stats::{Plan, RayCounts, Seconds, Stats, StatsSettings};
use crate::textures::{self, lod, sample, uv_derivatives};
use crate::{Error, Precision, PACKET};

/// How to render.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// `N` for `N × N` stratified samples per pixel (box filter); 1..=16, default 1.
    pub spp: u32,
    /// Precision of the lighting equation (default f64).
    pub precision: Precision,
    /// Worker threads (default: rayon's global pool).
    pub threads: Option<usize>,
    /// Show a progress bar on stderr (indicatif; drawn only when stderr is a terminal).
    pub progress: bool,
    /// What the frame shows (`scene::view`; default the colour). Debug views are
    /// single-sample: `spp` must be 1.
    pub view: View,
    /// Cancellation and progress for a render in the background (see [`Control`]).
    pub control: Option<Control>,
    /// Which outputs to compute beyond the colour (default: all of them).
    pub outputs: Outputs,
}

/// Which of a frame's outputs to compute besides [`Frame::color`] (always computed). A buffer
/// not asked for is left empty: the frame neither writes nor allocates it. A frame with every
/// output writes 53 bytes per pixel (34 MB at 800×800), the HDR track and the layers 45 of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Outputs {
    /// [`Frame::hdr64`], the HDR track (the EXR, the layers' colour).
    pub hdr: bool,
    /// [`Frame::depth`], [`Frame::normal`], [`Frame::object_id`] and [`Frame::halo_masks`]
    /// (the layers EXR, [`Frame::write_layers`], also needs `hdr`: it holds the HDR colour).
    pub layers: bool,
    /// [`Frame::masks`] (what `compare` reads besides the colour).
    pub masks: bool,
}

impl Outputs {
    /// Every output.
    pub const ALL: Outputs = Outputs { hdr: true, layers: true, masks: true };
    /// The colour alone.
    pub const COLOR: Outputs = Outputs { hdr: false, layers: false, masks: false };
    /// The colour and the mask target (what `compare` uses).
    pub const COLOR_AND_MASKS: Outputs = Outputs { hdr: false, layers: false, masks: true };
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs::ALL
    }
}

/// Shared between a render and whoever waits for it: a cancel flag, checked before each band
/// (a cancelled [`render`] returns [`Error::Cancelled`]), and the bands done so far.
#[derive(Clone, Debug, Default)]
pub struct Control {
    cancel: Arc<AtomicBool>,
    done: Arc<AtomicU64>,
    total: Arc<AtomicU64>,
}

impl PartialEq for Control {
    /// The same control (not a copy with equal counts).
    fn eq(&self, o: &Self) -> bool {
        Arc::ptr_eq(&self.cancel, &o.cancel)
    }
}

impl Control {
    /// A fresh control: not cancelled, nothing done.
    pub fn new() -> Control {
        Control::default()
    }

    /// Asks the render to stop (it stops before its next band).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether [`Control::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Fraction of the frame's bands done, 0..=1 (0 before the render starts).
    pub fn progress(&self) -> f64 {
        let total = self.total.load(Ordering::Relaxed);
        if total == 0 {
            0.0
        } else {
            self.done.load(Ordering::Relaxed) as f64 / total as f64
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self { spp: 1, precision: Precision::F64, threads: None, progress: false, view: View::Color, control: None, outputs: Outputs::ALL }
    }
}

impl Settings {
    fn validate(&self) -> Result<(), Error> {
        if !(1..=16).contains(&self.spp) {
            return Err(Error::Settings(format!("spp must be 1..=16 (N for N×N samples), got {}", self.spp)));
        }
        if self.view != View::Color && self.spp != 1 {
            return Err(Error::Settings(format!("the {} view is single-sample (it shows what the pixel centre sees): use spp 1, got {}", self.view, self.spp)));
        }
        if self.threads == Some(0) {
            return Err(Error::Settings("threads must be at least 1".into()));
        }
        Ok(())
    }
}

/// Runs `f` on a pool of `threads` workers (rayon's global pool for `None`).
fn in_pool<R: Send>(threads: Option<usize>, f: impl FnOnce() -> R + Send) -> Result<R, Error> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::Threads { threads: n, message: e.to_string() })?;
            Ok(pool.install(f))
        }
    }
}

/// Renders `scene` (as it stands: apply overrides first) exactly as the frame contract
/// specifies.
pub fn render(scene: &Scene, settings: &Settings) -> Result<Frame, Error> {
    settings.validate()?;
    in_pool(settings.threads, || render_in_pool(scene, settings, None))?
}

/// [`render`] into the buffers of `previous`, for a caller that renders frame after frame (a
/// viewer, a benchmark, a study). Each buffer this frame computes is taken from `previous`
/// when it has one of the same length (otherwise a fresh one is allocated) and every pixel of
/// it is written again; buffers this frame does not compute are freed. Reused memory is not
/// requested from the system again: on Linux a fresh 800×800 frame with every output is 34 MB
/// of new pages, each zeroed by the kernel on its first write.
pub fn render_reusing(scene: &Scene, settings: &Settings, previous: Frame) -> Result<Frame, Error> {
    settings.validate()?;
    in_pool(settings.threads, || render_in_pool(scene, settings, Some(previous)))?
}

/// The per-frame state every band reads.
struct Prepared {
    effects: Effects,
    geometry: FrameGeometry,
    materials: Vec<ObjectMaterial>,
    shader: Option<Shader>,
}

fn prepare(scene: &Scene, precision: Precision) -> Result<Prepared, Error> {
    let effects = Effects::of(scene);
    let camera = RayCamera::new(&scene.camera, scene.size);
    let geometry = geometry::build(scene, &effects, &camera)?;
    let materials = ObjectMaterial::of_scene(scene);
    let shader = match (&effects.lighting, &scene.lighting) {
        (Some(_), Some(lighting)) => {
            let lit: Vec<usize> = (0..scene.objects.len())
                .filter(|&i| geometry.objects[i].is_some() && matches!(materials[i], ObjectMaterial::Lit { .. }))
                .collect();
            Some(match precision {
                Precision::F64 => Shader::F64(LitShader::new(scene, lighting, &geometry, &lit)),
                Precision::F32 => Shader::F32(LitShader::new(scene, lighting, &geometry, &lit)),
            })
        }
        _ => None,
    };
    Ok(Prepared { effects, geometry, materials, shader })
}

/// What one band of rows adds to the stats.
#[derive(Clone, Copy, Debug, Default)]
struct BandStats {
    rays: RayCounts,
    shading: ShadingCounts,
    shading_time: Duration,
}

impl std::ops::Add for BandStats {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { rays: self.rays + o.rays, shading: self.shading + o.shading, shading_time: self.shading_time + o.shading_time }
    }
}

impl BandStats {
    /// Adds the texture work counted on this thread since `before`.
    fn add_texture_work(&mut self, before: textures::TextureCounters) {
        let now = textures::counters();
        self.rays.texture_derivative += now.derivative_rays - before.derivative_rays;
        self.shading.texture_samples += now.samples - before.samples;
        self.shading.alpha_tests += now.alpha_tests - before.alpha_tests;
    }
}

/// One sample's result.
#[derive(Clone, Copy, Debug, Default)]
struct Sample {
    color: Color,
    /// View depth of the final depth owner (0: none).
    depth: f64,
    normal: DVec3,
    /// Object index + 1 of the final depth owner.
    object: u32,
    /// Stencil bit + 1 of the last halo drawn.
    halo_last: u8,
    /// Object index + 1 of the last glass object composited.
    glass_last: u8,
    /// Bit k: halo k was drawn.
    halos_drawn: u8,
}

/// A hit recomputed exactly.
#[derive(Clone, Copy)]
struct Hit<'g> {
    g: &'g ObjectGeometry,
    tri: usize,
    t: f64,
    b: [f64; 3],
}

type Hits<'g> = [Option<(&'g GeomInfo, usize, embree::Hit)>; PACKET];

struct Tracer<'a> {
    scene: &'a Scene,
    p: &'a Prepared,
    eye: [f32; 3],
    near: f32,
    far: f32,
    clear: Color,
    view: View,
    depth_range: [f64; 2],
    /// Whether a sample's normal is used (the layers, the normals view).
    keep_normal: bool,
}

/// `v` as f32, rounded up (so a `tfar` from an f64 depth never cuts a hit the exact test keeps).
fn f32_up(v: f64) -> f32 {
    let f = v as f32;
    if (f as f64) < v {
        f.next_up()
    } else {
        f
    }
}

impl<'a> Tracer<'a> {
    fn new(scene: &'a Scene, p: &'a Prepared, view: View, outputs: Outputs) -> Self {
        let cam = &p.geometry.camera;
        let c = scene.clear_color;
        Self {
            scene,
            p,
            eye: cam.eye.as_vec3().to_array(),
            near: cam.near as f32,
            far: f32_up(cam.far),
            clear: Color::opaque([c[0], c[1], c[2]]),
            view,
            // Read from every vertex: only for the view that shows it.
            depth_range: if view == View::Depth { view::depth_range(scene) } else { [0.0, 1.0] },
            keep_normal: outputs.layers || view == View::Normals,
        }
    }

    fn camera(&self) -> &RayCamera {
        &self.p.geometry.camera
    }

    /// Sets up the packet of the 4×4 block at `(bx, by)`, sample `offset`: valid mask, f32
    /// world directions, and the exact rays (also made the thread's packet in flight).
    fn packet(&self, bx: u32, by: u32, offset: [f64; 2]) -> ([i32; PACKET], [[f32; 3]; PACKET], PacketRays, u64) {
        let cam = self.camera();
        let mut valid = [0i32; PACKET];
        let mut dirs = [[0f32; 3]; PACKET];
        let centred = offset == [0.5, 0.5];
        let mut rays = PacketRays { view_dirs: [DVec3::ZERO; PACKET], pixels: [[0; 2]; PACKET], centred };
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
            dirs[lane] = cam.world_direction(sx, sy).as_vec3().to_array();
            rays.pixels[lane] = [x, y];
        }
        camera::set_packet(&rays);
        (valid, dirs, rays, n)
    }

    /// Nearest hits of the lanes `valid` in `ts` over `[near, tfar]`, ray ids `lane | flags`.
    /// `rh` is scratch space (every valid lane is set here; Embree ignores the others).
    fn query<'g>(&self, rh: &mut RayHit16, ts: &'g TracedScene, valid: &[i32; PACKET], dirs: &[[f32; 3]; PACKET], tfar: &[f32; PACKET], flags: u32) -> Hits<'g> {
        for lane in 0..PACKET {
            if valid[lane] != 0 {
                rh.set(lane, self.eye, dirs[lane], self.near, tfar[lane]);
                rh.ray.id[lane] = lane as u32 | flags;
            }
        }
        // Primary rays of a 4×4 tile share their origin and nearly their direction.
        ts.scene.intersect16_with(valid, rh, crate::embree::Coherence::Coherent);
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
    fn exact<'g>(gi: &'g GeomInfo, tri: usize, h: &embree::Hit, dir: DVec3) -> Hit<'g> {
        let g = &*gi.geometry;
        match g.intersect(tri, dir) {
            Some((t, b)) if t.is_finite() && b.iter().all(|v| v.is_finite()) => Hit { g, tri, t, b },
            _ => {
                let (u, v) = (h.u as f64, h.v as f64);
                Hit { g, tri, t: h.t as f64, b: [1.0 - u - v, u, v] }
            }
        }
    }

    /// The colour of the surface `h`, seen along `dir` from pixel `pixel` (`centred`: through
    /// its centre).
    fn shade(&self, h: &Hit, dir: DVec3, pixel: [u32; 2], centred: bool, counts: &mut ShadingCounts) -> [f64; 3] {
        let g = h.g;
        match self.p.materials[g.object] {
            ObjectMaterial::Lit { diffuse_map, specular_map } => {
                let maps = self.maps(h, diffuse_map, specular_map, pixel, centred);
                match &self.p.shader {
                    Some(s) => s.shade(g, h.tri, h.b, dir * h.t, maps, counts),
                    // A lit material without a lighting block (only a scene built in code can
                    // have one): no light at all.
                    None => [0.0; 3],
                }
            }
            ObjectMaterial::Unlit { color, texture } => match texture {
                Some(t) => {
                    let s = self.sample_texture(t, &self.texture_coordinates(h, pixel, centred));
                    [s[0] * color[0], s[1] * color[1], s[2] * color[2]]
                }
                None => [color[0], color[1], color[2]],
            },
            ObjectMaterial::Marker { color } => color,
        }
    }

    /// The unit view-space normal of surface `h` (the face normal for Flat-shaded lit objects).
    fn normal(&self, h: &Hit) -> DVec3 {
        let flat = self.p.shader.as_ref().is_some_and(|s| s.shading() == scene::Shading::Flat)
            && matches!(self.p.materials[h.g.object], ObjectMaterial::Lit { .. });
        let n = if flat {
            let v = h.g.triangle(h.tri);
            (v[1] - v[0]).cross(v[2] - v[0])
        } else {
            h.g.interpolated_normal(h.tri, h.b)
        };
        DVec3::from(scene::shading::safe_normalize(scene::V3::<f64>::from_f64(n.to_array())).to_f64())
    }

    /// What a surface view (`View::is_surface`) shows of sample `s`, whose depth owner is `h`.
    fn view_color(&self, s: &Sample, h: Option<&Hit>, dir: DVec3, pixel: [u32; 2], centred: bool, counts: &mut ShadingCounts) -> Color {
        let Some(h) = h else { return Color::opaque([0.0; 3]) };
        let rgb = match self.view {
            View::Depth => [view::depth_gray(s.depth, self.depth_range); 3],
            View::Normals => view::normal_color(s.normal.to_array()),
            View::Ids => {
                let c = view::id_color(s.object);
                return Color { hdr: c.map(|v| v as f64 / 255.0), ldr: c };
            }
            v => match (self.p.materials[h.g.object], &self.p.shader) {
                (ObjectMaterial::Lit { diffuse_map, specular_map }, Some(shader)) => {
                    let maps = self.maps(h, diffuse_map, specular_map, pixel, centred);
                    let at = SurfacePoint { g: h.g, tri: h.tri, b: h.b, p: dir * h.t };
                    shader.view_value(v, &at, maps, counts).unwrap_or([0.0; 3])
                }
                _ => [0.0; 3],
            },
        };
        Color::opaque(rgb)
    }

    /// The map factors of a lit hit.
    fn maps(&self, h: &Hit, diffuse_map: Option<usize>, specular_map: Option<usize>, pixel: [u32; 2], centred: bool) -> Maps {
        let mut maps = Maps::default();
        if diffuse_map.is_none() && specular_map.is_none() {
            return maps;
        }
        let (uv, ddx, ddy) = self.texture_coordinates(h, pixel, centred);
        let textures = &self.p.geometry.textures;
        // The level of detail depends only on the texture's size and mip count: two maps of
        // the same size (the usual pair) share one.
        let mut last: Option<(usize, f64)> = None;
        let mut lod_of = |t: usize| {
            let tex = &textures[t];
            match last {
                Some((u, l)) if textures[u].size() == tex.size() && textures[u].levels.len() == tex.levels.len() => l,
                _ => {
                    let l = lod(tex, ddx, ddy);
                    last = Some((t, l));
                    l
                }
            }
        };
        if let Some(t) = diffuse_map {
            let s = sample(&textures[t], uv, lod_of(t));
            maps.diffuse = [s[0], s[1], s[2]];
        }
        if let Some(t) = specular_map {
            maps.specular = sample(&textures[t], uv, lod_of(t))[0];
        }
        maps
    }

    /// The uv of hit `h` and its derivatives over pixel `pixel`'s quad (`centred`: the sample
    /// is at the pixel's centre), as the texture lookups there take them.
    fn texture_coordinates(&self, h: &Hit, pixel: [u32; 2], centred: bool) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let uv = h.g.uv(h.tri, h.b);
        let (ddx, ddy) = uv_derivatives(self.camera(), h.g, h.tri, pixel, centred.then_some(uv));
        (uv, ddx, ddy)
    }

    /// Texture `t` sampled at `(uv, ddx, ddy)` from [`Tracer::texture_coordinates`].
    fn sample_texture(&self, t: usize, &(uv, ddx, ddy): &([f64; 2], [f64; 2], [f64; 2])) -> [f64; 4] {
        let texture = &self.p.geometry.textures[t];
        sample(texture, uv, lod(texture, ddx, ddy))
    }

    /// Colour and alpha of a glass surface; `None` where it is discarded.
    fn glass_color(&self, h: &Hit, pixel: [u32; 2], centred: bool) -> Option<([f64; 3], f64)> {
        match self.p.materials[h.g.object] {
            ObjectMaterial::Unlit { color, texture: Some(t) } => {
                let s = self.sample_texture(t, &self.texture_coordinates(h, pixel, centred));
                let a = s[3] * color[3];
                (a >= scene::shading::ALPHA_DISCARD_THRESHOLD as f64).then_some(([s[0] * color[0], s[1] * color[1], s[2] * color[2]], a))
            }
            ObjectMaterial::Unlit { color, texture: None } => Some(([color[0], color[1], color[2]], color[3])),
            // Glass is unlit (the scene file refuses lit glass).
            ObjectMaterial::Lit { .. } | ObjectMaterial::Marker { .. } => None,
        }
    }

    /// Traces one packet: the 4×4 block at `(bx, by)`, sub-pixel `offset`, into `out` (the
    /// lanes inside the frame; the others are left as they were). (Lanes index several
    /// parallel arrays, hence the index loops.)
    #[allow(clippy::needless_range_loop)]
    fn trace_packet(&self, bx: u32, by: u32, offset: [f64; 2], st: &mut BandStats, scratch: &mut Scratch, out: &mut [Sample; PACKET]) {
        let geo = &self.p.geometry;
        let effects = &self.p.effects;
        let (near, far) = (self.camera().near, self.camera().far);
        let (valid, dirs, rays, n) = self.packet(bx, by, offset);
        let tfar_far = [self.far; PACKET];
        const INF: f64 = f64::INFINITY;

        // Pass 1 (and the light markers, for pass 5).
        let mut pass1: [Option<Hit>; PACKET] = [None; PACKET];
        let mut marker: [Option<Hit>; PACKET] = [None; PACKET];
        if let Some(op) = &geo.opaque {
            let hits = self.query(&mut scratch.rays, op, &valid, &dirs, &tfar_far, 0);
            st.rays.primary += n;
            let mut recast = [0i32; PACKET];
            let mut nr = 0;
            for lane in 0..PACKET {
                if let Some((gi, tri, h)) = hits[lane] {
                    let hit = Self::exact(gi, tri, &h, rays.view_dirs[lane]);
                    if gi.surface == Surface::Marker {
                        marker[lane] = Some(hit);
                        recast[lane] = -1;
                        nr += 1;
                    } else {
                        pass1[lane] = Some(hit);
                    }
                }
            }
            if nr > 0 {
                let hits = self.query(&mut scratch.rays, op, &recast, &dirs, &tfar_far, SKIP_MARKERS);
                st.rays.marker_recast += nr;
                for lane in 0..PACKET {
                    if recast[lane] != 0 {
                        pass1[lane] = hits[lane].map(|(gi, tri, h)| Self::exact(gi, tri, &h, rays.view_dirs[lane]));
                    }
                }
            }
        }

        // Pass 2: halo objects, in file order, folded into the passes-1–2 depth as they come
        // (a tie goes to the earlier draw: the depth test is "less").
        let nh = geo.halo_objects.len();
        // The pass-1 depth (for the stencil bits), then the owner of the passes-1–2 depth
        // (pass 1's hit unless a halo object is nearer).
        let t1: [f64; PACKET] = std::array::from_fn(|lane| pass1[lane].map_or(INF, |h| h.t));
        let mut depth12 = t1;
        let mut owner = pass1;
        let mut bits = [0u8; PACKET];
        if nh > 0 {
            // Per lane, each halo object's nearest front-facing t (INF: missed or not cast).
            let mut th = [[INF; MAX_HALOS]; PACKET];
            for (k, hs) in geo.halo_objects.iter().enumerate() {
                if !hs.rect.overlaps(bx, by, 4, 4) {
                    continue;
                }
                let hits = self.query(&mut scratch.rays, hs, &valid, &dirs, &tfar_far, 0);
                st.rays.halo_object += n;
                for lane in 0..PACKET {
                    if let Some((gi, tri, h)) = hits[lane] {
                        let hit = Self::exact(gi, tri, &h, rays.view_dirs[lane]);
                        th[lane][k] = hit.t;
                        if hit.t < depth12[lane] {
                            (owner[lane], depth12[lane]) = (Some(hit), hit.t);
                        }
                    }
                }
            }
            for lane in 0..PACKET {
                if valid[lane] != 0 {
                    bits[lane] = halos::stencil_bits(&effects.halos, t1[lane], &th[lane][..nh]);
                }
            }
        }

        // Colour of passes 1–2 (timed only where there is something to shade).
        let start = (owner.iter().any(Option::is_some) || geo.glass.is_some()).then(Instant::now);
        for lane in 0..PACKET {
            if valid[lane] == 0 {
                continue;
            }
            out[lane] = match &owner[lane] {
                Some(h) => Sample {
                    color: Color::opaque(self.shade(h, rays.view_dirs[lane], rays.pixels[lane], rays.centred, &mut st.shading)),
                    depth: h.t,
                    normal: if self.keep_normal { self.normal(h) } else { DVec3::ZERO },
                    object: h.g.object as u32 + 1,
                    halo_last: 0,
                    glass_last: 0,
                    halos_drawn: 0,
                },
                None => Sample { color: self.clear, depth: 0.0, normal: DVec3::ZERO, object: 0, halo_last: 0, glass_last: 0, halos_drawn: 0 },
            };
        }

        // Pass 3: glass, in draw order, in front of the passes-1–2 depth.
        if let Some(gs) = geo.glass.as_ref().filter(|g| g.rect.overlaps(bx, by, 4, 4)) {
            let mut gvalid = [0i32; PACKET];
            let mut tfar = [0f32; PACKET];
            let mut ng = 0;
            for lane in 0..PACKET {
                if valid[lane] != 0 && depth12[lane] > near {
                    gvalid[lane] = -1;
                    tfar[lane] = f32_up(depth12[lane].min(far));
                    ng += 1;
                }
            }
            if ng > 0 {
                glass::clear_candidates();
                let _ = self.query(&mut scratch.rays, gs, &gvalid, &dirs, &tfar, 0);
                st.rays.glass += ng;
                glass::take_candidates(&mut scratch.candidates);
                for l in scratch.per_lane.iter_mut() {
                    l.clear();
                }
                for c in &scratch.candidates {
                    let lane = c.lane as usize;
                    let gi = gs.geom(c.geom);
                    let tri = gi.triangles[c.prim as usize] as usize;
                    let Some((t, b)) = gi.geometry.intersect(tri, rays.view_dirs[lane]) else { continue };
                    if t >= near && t <= far && t < depth12[lane] {
                        scratch.per_lane[lane].push(GlassHit { geom: c.geom, tri: tri as u32, vertices: gi.geometry.indices[tri], t, b });
                    }
                }
                for lane in 0..PACKET {
                    let hits = &mut scratch.per_lane[lane];
                    if hits.is_empty() {
                        continue;
                    }
                    glass::into_draw_order(hits);
                    let s = &mut out[lane];
                    for gh in hits.iter() {
                        let gi = gs.geom(gh.geom);
                        let h = Hit { g: &gi.geometry, tri: gh.tri as usize, t: gh.t, b: gh.b };
                        if let Some((rgb, a)) = self.glass_color(&h, rays.pixels[lane], rays.centred) {
                            s.color = s.color.blend(rgb, a);
                            s.glass_last = (gi.object + 1).min(255) as u8;
                        }
                    }
                }
            }
        }
        if let Some(start) = start {
            st.shading_time += start.elapsed();
        }

        // Pass 4: halos, in file order.
        for (k, inf) in geo.inflated.iter().enumerate() {
            let he = &effects.halos[k];
            if !inf.rect.overlaps(bx, by, 4, 4) {
                continue;
            }
            let mut hv = [0i32; PACKET];
            let mut tfar = [self.far; PACKET];
            let mut nc = 0;
            for lane in 0..PACKET {
                if valid[lane] == 0 || bits[lane] & (1 << he.bit) != 0 {
                    continue;
                }
                if !he.see_through {
                    if depth12[lane] <= near {
                        continue;
                    }
                    tfar[lane] = f32_up(depth12[lane].min(far));
                }
                hv[lane] = -1;
                nc += 1;
            }
            if nc == 0 {
                continue;
            }
            let hits = self.query(&mut scratch.rays, inf, &hv, &dirs, &tfar, 0);
            st.rays.inflated_halo += nc;
            let color = Color::opaque(self.scene.objects[he.object].halo.map_or([0.0; 3], |h| h.color));
            for lane in 0..PACKET {
                let Some((gi, tri, h)) = hits[lane] else { continue };
                let hit = Self::exact(gi, tri, &h, rays.view_dirs[lane]);
                if hit.t >= near && hit.t <= far && halos::halo_drawn(he, bits[lane], depth12[lane], hit.t) {
                    let s = &mut out[lane];
                    s.color = color;
                    s.halo_last = he.bit as u8 + 1;
                    s.halos_drawn |= 1 << he.bit;
                }
            }
        }

        // Pass 5: light markers.
        for lane in 0..PACKET {
            if let Some(m) = &marker[lane] {
                let s = &mut out[lane];
                if m.t < depth12[lane] {
                    owner[lane] = Some(*m);
                    let rgb = self.shade(m, rays.view_dirs[lane], rays.pixels[lane], rays.centred, &mut st.shading);
                    s.color = Color::opaque(rgb);
                    s.depth = m.t;
                    s.normal = if self.keep_normal { self.normal(m) } else { DVec3::ZERO };
                    s.object = m.g.object as u32 + 1;
                }
            }
        }

        // A debug view replaces the colour: the stencil bits after pass 2, or what it shows of
        // the depth owner.
        if self.view != View::Color {
            for lane in 0..PACKET {
                if valid[lane] == 0 {
                    continue;
                }
                let s = &mut out[lane];
                s.color = if self.view == View::Stencil {
                    Color::opaque(view::stencil_color(bits[lane]))
                } else {
                    self.view_color(s, owner[lane].as_ref(), rays.view_dirs[lane], rays.pixels[lane], rays.centred, &mut st.shading)
                };
            }
        }
    }

    /// Traces band `band` (pixel rows `4·band ..`) into `out` (those rows).
    fn trace_band(&self, band: usize, out: &mut BandOut, offsets: &[[f64; 2]], centre: Option<usize>) -> BandStats {
        let mut st = BandStats::default();
        let before = textures::counters();
        let mut scratch = Scratch::default();
        let cam = self.camera();
        let (w, h, by) = (cam.width, cam.height, band as u32 * 4);
        let inv = 1.0 / offsets.len() as f64;
        let rows = (h - by).min(4) as usize;
        let single = offsets.len() == 1;
        let mut samples = [Sample::default(); PACKET];
        let mut centre_samples = [Sample::default(); PACKET];
        // Sums of the samples' two colour tracks (supersampling only).
        let (mut hdr, mut ldr) = ([[0.0f64; 3]; PACKET], [[0.0f64; 3]; PACKET]);
        for bx in (0..w).step_by(4) {
            let cols = (w - bx).min(4) as usize;
            if single {
                // One sample, the pixel centre: its colours are the pixel's as they are.
                self.trace_packet(bx, by, offsets[0], &mut st, &mut scratch, &mut centre_samples);
            } else {
                (hdr, ldr) = ([[0.0; 3]; PACKET], [[0.0; 3]; PACKET]);
                for (i, off) in offsets.iter().enumerate() {
                    let into = if centre == Some(i) { &mut centre_samples } else { &mut samples };
                    self.trace_packet(bx, by, *off, &mut st, &mut scratch, into);
                    for lane in 0..PACKET {
                        let c = into[lane].color;
                        for k in 0..3 {
                            hdr[lane][k] += c.hdr[k];
                            ldr[lane][k] += c.ldr[k] as f64 / 255.0;
                        }
                    }
                }
                if centre.is_none() {
                    self.trace_packet(bx, by, [0.5, 0.5], &mut st, &mut scratch, &mut centre_samples);
                }
            }
            for r in 0..rows {
                let row = r * w as usize + bx as usize;
                for c in 0..cols {
                    let (lane, s) = (4 * r + c, &centre_samples[4 * r + c]);
                    if single {
                        out.write(row + c, s.color.hdr, s.color.ldr, s);
                    } else {
                        out.write(row + c, hdr[lane].map(|v| v * inv), ldr[lane].map(|v| quantize(v * inv)), s);
                    }
                }
            }
        }
        st.add_texture_work(before);
        st
    }
}

/// The frame's output buffers (empty where the output is not asked for).
struct Buffers {
    color: Vec<u8>,
    hdr64: Vec<[f64; 3]>,
    depth: Vec<f32>,
    normal: Vec<[f32; 3]>,
    object_id: Vec<u32>,
    halo_bits: Vec<u8>,
    masks: Vec<u8>,
}

/// `v` resized to `n` values if `keep`, else emptied (its memory kept only while it is used:
/// every pixel of a kept buffer is written again, so reused values need no clearing).
fn sized<T: Clone + Default>(mut v: Vec<T>, n: usize, keep: bool) -> Vec<T> {
    if !keep {
        return Vec::new();
    }
    if v.len() != n {
        v = vec![T::default(); n];
    }
    v
}

impl Buffers {
    /// Buffers for `n` pixels and `outputs`, from those of frame `previous` where it has them.
    fn new(n: usize, outputs: Outputs, previous: Option<Frame>) -> Self {
        let p = previous.map(|f| (f.color.rgba, f.hdr64, f.depth, f.normal, f.object_id, f.masks.rgba));
        let (color, hdr64, depth, normal, object_id, masks) = p.unwrap_or_default();
        Self {
            color: sized(color, 4 * n, true),
            hdr64: sized(hdr64, n, outputs.hdr),
            depth: sized(depth, n, outputs.layers),
            normal: sized(normal, n, outputs.layers),
            object_id: sized(object_id, n, outputs.layers),
            halo_bits: sized(Vec::new(), n, outputs.layers),
            masks: sized(masks, 4 * n, outputs.masks),
        }
    }

    /// Each band's rows (`rows` pixels) of every buffer.
    fn bands(&mut self, rows: usize) -> Vec<BandOut<'_>> {
        fn split<T>(v: &mut [T], per_band: usize) -> Box<dyn Iterator<Item = Option<&mut [T]>> + '_> {
            if v.is_empty() {
                Box::new(std::iter::repeat_with(|| None))
            } else {
                Box::new(v.chunks_mut(per_band).map(Some))
            }
        }
        let color = self.color.chunks_mut(4 * rows);
        let mut hdr64 = split(&mut self.hdr64, rows);
        let mut depth = split(&mut self.depth, rows);
        let mut normal = split(&mut self.normal, rows);
        let mut object_id = split(&mut self.object_id, rows);
        let mut halo_bits = split(&mut self.halo_bits, rows);
        let mut masks = split(&mut self.masks, 4 * rows);
        color
            .map(|c| BandOut {
                color: bytemuck::cast_slice_mut(c),
                hdr64: hdr64.next().flatten(),
                depth: depth.next().flatten(),
                normal: normal.next().flatten(),
                object_id: object_id.next().flatten(),
                halo_bits: halo_bits.next().flatten(),
                masks: masks.next().flatten().map(bytemuck::cast_slice_mut),
            })
            .collect()
    }
}

/// One band's rows of every output (`None`: not asked for).
struct BandOut<'a> {
    color: &'a mut [[u8; 4]],
    hdr64: Option<&'a mut [[f64; 3]]>,
    depth: Option<&'a mut [f32]>,
    normal: Option<&'a mut [[f32; 3]]>,
    object_id: Option<&'a mut [u32]>,
    halo_bits: Option<&'a mut [u8]>,
    masks: Option<&'a mut [[u8; 4]]>,
}

impl BandOut<'_> {
    /// Pixel `i` (within the band): resolved colour, and the centre sample's layers.
    #[inline(always)]
    fn write(&mut self, i: usize, hdr: [f64; 3], ldr: [u8; 3], c: &Sample) {
        // Whole pixels (one 4-byte store each, not four byte stores).
        self.color[i] = [ldr[0], ldr[1], ldr[2], 255];
        if let Some(v) = self.hdr64.as_deref_mut() {
            v[i] = hdr;
        }
        if let Some(v) = self.depth.as_deref_mut() {
            v[i] = c.depth as f32;
        }
        if let Some(v) = self.normal.as_deref_mut() {
            v[i] = c.normal.as_vec3().to_array();
        }
        if let Some(v) = self.object_id.as_deref_mut() {
            v[i] = c.object;
        }
        if let Some(v) = self.halo_bits.as_deref_mut() {
            v[i] = c.halos_drawn;
        }
        if let Some(v) = self.masks.as_deref_mut() {
            v[i] = [c.object.min(255) as u8, c.halo_last, c.glass_last, 255];
        }
    }
}

/// Per-band buffers reused from packet to packet.
#[derive(Default)]
struct Scratch {
    rays: RayHit16,
    candidates: Vec<Candidate>,
    per_lane: [Vec<GlassHit>; PACKET],
}

fn render_in_pool(scene: &Scene, settings: &Settings, previous: Option<Frame>) -> Result<Frame, Error> {
    let build_start = Instant::now();
    let prepared = prepare(scene, settings.precision)?;
    let build = build_start.elapsed().as_secs_f64();

    let [w, h] = scene.size;
    let n = settings.spp;
    let offsets = sample_offsets(n);
    // The pixel-centre sample is one of the grid's for odd N; for even N it is traced apart.
    let centre = (n % 2 == 1).then_some(((n / 2) * n + n / 2) as usize);
    let tracer = Tracer::new(scene, &prepared, settings.view, settings.outputs);
    let n_px = (w * h) as usize;
    let bands = h.div_ceil(4) as u64;
    let progress = if settings.progress {
        let bar = indicatif::ProgressBar::new(bands);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{spinner} reference {prefix} [{bar:40}] {percent}% {elapsed}/{duration}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(scene.name.clone());
        Some(bar)
    } else {
        None
    };
    if let Some(c) = &settings.control {
        c.done.store(0, Ordering::Relaxed);
        c.total.store(bands, Ordering::Relaxed);
    }
    let render_start = Instant::now();
    // Every pixel of every output asked for is written below: a previous frame's buffers
    // need no clearing.
    let outputs = settings.outputs;
    let mut o = Buffers::new(n_px, outputs, previous);
    let band_stats = o
        .bands(4 * w as usize)
        .into_par_iter()
        .enumerate()
        .map(|(band, mut out)| {
            if settings.control.as_ref().is_some_and(Control::is_cancelled) {
                return BandStats::default();
            }
            let st = tracer.trace_band(band, &mut out, &offsets, centre);
            if let Some(c) = &settings.control {
                c.done.fetch_add(1, Ordering::Relaxed);
            }
            if let Some(bar) = &progress {
                bar.inc(1);
            }
            st
        })
        .reduce(BandStats::default, |a, b| a + b);
    if settings.control.as_ref().is_some_and(Control::is_cancelled) {
        if let Some(bar) = progress {
            bar.finish_and_clear();
        }
        return Err(Error::Cancelled);
    }
    // Empty without the layers (`halo_bits` is empty then too).
    let halo_masks = prepared.effects.halos.iter().filter(|_| outputs.layers).map(|he| o.halo_bits.iter().map(|b| (b >> he.bit) & 1).collect()).collect();
    let render = render_start.elapsed().as_secs_f64();
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }

    let lighting = prepared.effects.lighting;
    let mut shading = band_stats.shading;
    if let Some(s) = &prepared.shader {
        shading = shading + s.cache_counts();
    }
    let stats = Stats {
        scene: scene.name.clone(),
        plan: Plan { effects: prepared.effects.clone(), scenes: prepared.geometry.plan() },
        settings: StatsSettings {
            spp: n,
            precision: settings.precision,
            size: [w, h],
            shading: lighting.map(|l| l.shading),
            spot: lighting.map(|l| l.spot),
            blinn: lighting.map(|l| l.blinn),
            threads: rayon::current_num_threads(),
            view: settings.view,
            outputs,
        },
        rays: band_stats.rays,
        shading,
        seconds: Seconds { build, render, shading: band_stats.shading_time.as_secs_f64(), write: 0.0 },
    };
    Ok(Frame {
        color: scene::Image { width: w, height: h, rgba: o.color },
        hdr64: o.hdr64,
        depth: o.depth,
        normal: o.normal,
        object_id: o.object_id,
        halo_masks,
        masks: scene::Image { width: if outputs.masks { w } else { 0 }, height: if outputs.masks { h } else { 0 }, rgba: o.masks },
        outputs,
        stats,
    })
}

/// Primary rays cast alone, for the benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimaryTiming {
    /// Rays cast.
    pub rays: u64,
    /// Wall-clock seconds of casting them (geometry build excluded).
    pub seconds: f64,
}

/// Casts only the primary rays of `scene` (1 per pixel, pixel centres) into its opaque Embree
/// scene — the same scene, filters, 4×4 packets, bands and threads as [`render`] — and shades
/// nothing: the floor a frame's time is measured against.
pub fn trace_primary_only(scene: &Scene, settings: &Settings) -> Result<PrimaryTiming, Error> {
    settings.validate()?;
    in_pool(settings.threads, || {
        let prepared = prepare(scene, settings.precision)?;
        let Some(op) = &prepared.geometry.opaque else { return Ok(PrimaryTiming { rays: 0, seconds: 0.0 }) };
        let tracer = Tracer::new(scene, &prepared, View::Color, Outputs::COLOR);
        let [w, h] = scene.size;
        let start = Instant::now();
        let rays: u64 = (0..h.div_ceil(4))
            .into_par_iter()
            .map(|band| {
                let mut hits = 0u64;
                let mut n = 0;
                let mut rh = RayHit16::new();
                for bx in (0..w).step_by(4) {
                    let (valid, dirs, _, count) = tracer.packet(bx, band * 4, [0.5, 0.5]);
                    let r = tracer.query(&mut rh, op, &valid, &dirs, &[tracer.far; PACKET], 0);
                    hits += r.iter().filter(|h| h.is_some()).count() as u64;
                    n += count;
                }
                std::hint::black_box(hits);
                n
            })
            .sum();
        Ok(PrimaryTiming { rays, seconds: start.elapsed().as_secs_f64() })
    })?
}
