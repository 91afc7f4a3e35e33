//! The renderer's orchestration: a frame is prepared (geometry, materials, shader), traced over
//! bands of 4 pixel rows in parallel (rayon), each band as 4×4 packets (`rtcIntersect16`), and
//! each packet through the frame contract's passes in the GPU's order (`trace_packet`):
//!
//! 1. **Pass 1** (`crate::opaque`) — the opaque scene's nearest front-facing hit (alpha holes
//!    rejected in Embree); a light marker in front is kept for pass 5.
//! 2. **Pass 2** (`crate::halo::objects`) — each halo object's nearest front-facing hit: the
//!    passes-1–2 depth, the surface that owns it (whose colour the sample takes), the stencil.
//! 3. **Pass 3** (`crate::glass`) — every glass surface in front of that depth, in draw order,
//!    blended.
//! 4. **Pass 4** (`crate::halo::rings`) — each halo where its stencil bit is clear.
//! 5. **Pass 5** (`crate::markers`) — the light markers in front of everything.
//!
//! What a surface shows is `crate::surface`'s, how a sample is stored and resolved
//! `crate::film`'s; this module only sequences them, sums the bands' stats and reports
//! progress.

use std::time::Instant;

use rayon::prelude::*;

use scene::{view, Effects, Scene, View};

use std::sync::Arc;

use crate::camera::{sample_offsets, RayCamera, MSAA4_POSITIONS};
use crate::counts::BandStats;
use crate::film::{BandOut, Buffers, Frame};
use crate::geometry::{self, FrameGeometry};
use crate::mistakes::changes::Changes;
use crate::mistakes::mesh::alpha_threshold;
use crate::mistakes::passes::PassMistakes;
use crate::passes::{glass, halo, markers, opaque, sky};
use crate::progress::Progress;
use crate::sample::{quantize, Color, Sample};
use crate::settings::{Outputs, Settings};
use crate::shading::{LitShader, Shader};
use crate::stats::{Plan, Seconds, Stats, StatsSettings};
use crate::surface::{ObjectMaterial, Surfaces};
use crate::trace::{Logging, QueryLog, Scratch, Tracer};
use crate::{Error, Precision, PACKET};
use scene::mutants::Mutants;

/// Runs `f` on a pool of `threads` workers (rayon's global pool for `None`).
pub(crate) fn in_pool<R: Send>(threads: Option<usize>, f: impl FnOnce() -> R + Send) -> Result<R, Error> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|reason| Error::Threads { threads: n, reason })?;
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

/// The two ends of a frame's colours under the driver's freedom in mipmapped lookups: per pixel
/// and channel, the lowest and the highest 8-bit colour a conformant implementation may draw
/// there (`crate::textures::Bound`), the contract's own frame between them.
#[derive(Clone, Debug)]
pub struct Envelope {
    /// The frame with every mipmapped lookup at its lowest.
    pub low: scene::Image,
    /// The frame with every mipmapped lookup at its highest.
    pub high: scene::Image,
}

/// Whether `scene` samples a mipmapped texture on an object it draws: the one case where
/// [`render_envelope`] has anything to bound.
pub fn samples_mipmaps(scene: &Scene) -> bool {
    let textures = scene.surfaces();
    let uses = |t: Option<usize>| t.is_some_and(|t| scene.textures.get(t).is_some_and(|t| t.sampler.uses_lod()));
    scene.objects.iter().zip(&textures).any(|(o, m)| {
        o.visible
            && match *m {
                ObjectMaterial::Lit { diffuse_map, specular_map } => uses(diffuse_map) || uses(specular_map),
                ObjectMaterial::Unlit { texture, .. } => uses(texture),
                ObjectMaterial::Marker { .. } => false,
            }
    })
}

/// The envelope of the colour frame `settings` renders of `scene`: the frame rendered twice
/// more, its mipmapped lookups at their lowest and at their highest (colour only); `None`
/// where the scene samples no mipmapped texture (the contract's frame is then the only one a
/// conformant implementation draws, up to the gate's tolerances). The ends are bounds per
/// sample, so their resolve (MSAA, supersampling) bounds the pixel's.
pub fn render_envelope(scene: &Scene, settings: &Settings) -> Result<Option<Envelope>, Error> {
    if settings.view != View::Color || !samples_mipmaps(scene) {
        return Ok(None);
    }
    let at = |bound| -> Result<scene::Image, Error> {
        let s = Settings { outputs: Outputs::COLOR, texture_bound: bound, progress: false, ..settings.clone() };
        Ok(render(scene, &s)?.color)
    };
    Ok(Some(Envelope { low: at(crate::textures::Bound::Low)?, high: at(crate::textures::Bound::High)? }))
}

/// The per-frame state every band reads.
pub(crate) struct Prepared {
    effects: Effects,
    pub(crate) geometry: Arc<FrameGeometry>,
    materials: Vec<ObjectMaterial>,
    shader: Option<Shader>,
    /// The mistake's changes of pass logic (none for the contract).
    mistakes: PassMistakes,
    /// The alpha test's threshold (`None`: no discard).
    alpha_threshold: Option<f64>,
    /// The `markers-lit` variant.
    markers_lit: bool,
    /// The mistakes and variants rendered (none: the contract).
    mistake: Mutants,
    /// The sky as this frame looks it up (`crate::sky`).
    sky: Option<crate::sky::SkyLookup>,
}

/// Builds what every band reads: the effects, the geometry, the materials, the shader.
pub(crate) fn prepare(scene: &Scene, precision: Precision, mistake: Mutants) -> Result<Prepared, Error> {
    let effects = Effects::of(scene);
    let camera = RayCamera::new(&scene.camera, scene.size);
    let geometry = Arc::new(geometry::build(scene, &effects, &camera, mistake)?);
    Ok(prepare_with(scene, precision, mistake, effects, geometry))
}

/// [`prepare`] on a geometry already built for `scene` (with `mistake`'s meshes).
fn prepare_with(scene: &Scene, precision: Precision, mistake: Mutants, effects: Effects, geometry: Arc<FrameGeometry>) -> Prepared {
    let materials = scene.surfaces();
    let shader = match (&effects.lighting, &scene.lighting) {
        (Some(_), Some(lighting)) => {
            // The `markers-lit` variant shades the light markers too.
            let markers_lit = mistake.has(scene::mutants::Mutant::MarkersLit);
            let lit: Vec<usize> = (0..scene.objects.len())
                .filter(|&i| geometry.objects[i].is_some() && (matches!(materials[i], ObjectMaterial::Lit { .. }) || (markers_lit && matches!(materials[i], ObjectMaterial::Marker { .. }))))
                .collect();
            Some(match precision {
                Precision::F64 => Shader::F64(LitShader::new(scene, lighting, &geometry, &lit, mistake)),
                Precision::F32 => Shader::F32(LitShader::new(scene, lighting, &geometry, &lit, mistake)),
            })
        }
        _ => None,
    };
    Prepared {
        effects,
        geometry,
        materials,
        shader,
        mistakes: PassMistakes::of(mistake),
        alpha_threshold: alpha_threshold(scene.formula.alpha_threshold, mistake),
        markers_lit: mistake.has(scene::mutants::Mutant::MarkersLit),
        mistake,
        sky: crate::sky::SkyLookup::new(scene, mistake),
    }
}

impl Prepared {
    /// The tracer of this frame of `scene`, for `view`, `outputs` and `msaa` (4: samples
    /// shaded at their pixel's centre).
    pub(crate) fn tracer<'a>(&'a self, scene: &'a Scene, view: View, outputs: Outputs, msaa: u32) -> (Tracer<'a>, Surfaces<'a>) {
        let mut surfaces = Surfaces::new(scene, &self.materials, self.shader.as_ref(), &self.geometry.textures, &self.geometry.camera, view, self.alpha_threshold);
        surfaces.markers_lit = self.markers_lit;
        surfaces.mistakes = self.mistake;
        let mut t = Tracer::new(scene, &self.effects, &self.geometry, outputs.layers || view == View::Normals, self.mistakes);
        t.keep_specular = outputs.specular && view == View::Color;
        t.shade_at_centre = msaa == 4;
        t.alpha_threshold = self.alpha_threshold;
        t.sky = self.sky.as_ref();
        (t, surfaces)
    }
}

/// Traces one packet: the 4×4 block at `(bx, by)`, sub-pixel `offset`, into `out` (the lanes
/// inside the frame; the others are left as they were): the contract's passes in order.
///
/// Returns what the packet's samples depended on ([`TOUCHED_LIT`], [`TOUCHED_MARKER`]).
#[allow(clippy::too_many_arguments)]
fn trace_packet(t: &Tracer, surfaces: &Surfaces, bx: u32, by: u32, offset: [f64; 2], st: &mut BandStats, scratch: &mut Scratch, out: &mut [Sample; PACKET]) -> u8 {
    let pk = t.packet(bx, by, offset);
    scratch.context.rays = pk.rays;
    let pass1 = opaque::pass(t, &pk, st, scratch);
    let mut ds = halo::objects(t, &pk, &pass1.hits, st, scratch);
    let mut touched = 0;
    if pass1.markers.iter().any(Option::is_some) {
        touched |= TOUCHED_MARKER;
    }
    if ds.owner.iter().flatten().any(|h| matches!(surfaces.materials[h.g.object], ObjectMaterial::Lit { .. })) {
        touched |= TOUCHED_LIT;
    }
    // Shading of passes 1–3 (timed only where there is something to shade).
    let start = (ds.owner.iter().any(Option::is_some) || t.geometry.glass.is_some()).then(Instant::now);
    opaque::color(t, surfaces, &pk, &ds, st, out, &mut scratch.shaded);
    // The sky, where the order puts it: after the last of the steps drawn before it (in the
    // order of this sequence, which draws a glass moved before the opaque objects or the halo
    // objects after them, overwritten where they are: `glass::pass`).
    use crate::sky::step_bit;
    use scene::Pass::{Glass, HaloObjects, Halos, LightMarkers, Opaque};
    let mut done = step_bit(Opaque) | step_bit(HaloObjects);
    let mut sky_done = false;
    let mut sky = |ds: &crate::trace::DepthStencil, out: &mut [Sample; PACKET], done: u8| {
        if t.sky.is_some_and(|s| !sky_done && s.ready(done)) {
            sky_done = true;
            if sky::pass(t, &pk, ds, out) {
                touched |= TOUCHED_SKY;
            }
        }
    };
    sky(&ds, out, done);
    // (The `halos-before-glass` mistake draws pass 4 before pass 3, so the glass tints them.)
    if t.mistakes.halos_before_glass {
        halo::rings(t, &pk, &ds, st, scratch, out);
        done |= step_bit(Halos);
        sky(&ds, out, done);
    }
    glass::pass(t, surfaces, &pk, &mut ds, st, scratch, out);
    if let Some(start) = start {
        st.shading_time += start.elapsed();
    }
    done |= step_bit(Glass);
    sky(&ds, out, done);
    if !t.mistakes.halos_before_glass {
        halo::rings(t, &pk, &ds, st, scratch, out);
        done |= step_bit(Halos);
        sky(&ds, out, done);
    }
    markers::pass(t, surfaces, &pk, &pass1.markers, &mut ds, st, out);
    done |= step_bit(LightMarkers);
    sky(&ds, out, done);

    // A debug view replaces the colour: the stencil bits after pass 2, or what it shows of the
    // depth owner.
    let view = surfaces.view;
    if view != View::Color {
        let rays = &pk.rays;
        for (lane, s) in out.iter_mut().enumerate() {
            if pk.valid[lane] == 0 {
                continue;
            }
            s.color = if view == View::Stencil {
                Color::opaque(view::stencil_color(ds.stencil[lane]))
            } else {
                surfaces.view_color(s, ds.owner[lane].as_ref(), rays.view_dirs[lane], rays.pixels[lane], rays.centred, st)
            };
        }
    }
    touched
}

/// A block's samples shaded a lit surface ([`Changes::lit`]).
const TOUCHED_LIT: u8 = 1;
/// A block's samples met a light marker ([`Changes::markers`]).
const TOUCHED_MARKER: u8 = 2;
/// A query of a block's samples ran an alpha test ([`Changes::alpha`]).
const TOUCHED_ALPHA: u8 = 4;
/// A block's samples had the clear depth where the sky is drawn ([`Changes::sky`]).
const TOUCHED_SKY: u8 = 8;

/// What a hypothesis's frame takes from the contract's ([`Contract::render`]): per 4×4 block
/// (row-major), whether it is traced again; the contract's colour for the others.
struct Reuse<'c> {
    traced: Vec<bool>,
    color: &'c [[u8; 4]],
}

/// Traces band `band` (pixel rows `4·band ..`) into `out` (those rows).
/// `centre`: which of `offsets` is the pixel centre, `None` when none is (then the centre is
/// traced apart where an output needs it: `centre_outputs`).
/// `reuse`: the blocks not traced again take the contract's colour. `logging`: the band's
/// queries are logged (the contract: the log of the blocks a hypothesis may trace again is
/// returned), or read from the contract's log. Returns the band's stats, per block what its
/// samples depended on (`TOUCHED_*`), and the log.
#[allow(clippy::too_many_arguments)]
fn trace_band(t: &Tracer, surfaces: &Surfaces, band: usize, out: &mut BandOut, offsets: &[[f64; 2]], centre: Option<usize>, centre_outputs: bool, reuse: Option<&Reuse>, logging: Logging) -> (BandStats, Vec<u8>, Option<QueryLog>) {
    let mut st = BandStats::default();
    let mut scratch = Scratch::new(logging);
    scratch.context.alpha_threshold = t.alpha_threshold;
    // Packet slots per block: each sample, and the centre traced apart.
    let per_block = offsets.len() + 1;
    let cam = t.camera();
    let (w, h, by) = (cam.width, cam.height, band as u32 * 4);
    let inv = 1.0 / offsets.len() as f64;
    let rows = (h - by).min(4) as usize;
    let single = offsets.len() == 1;
    let mut samples = [Sample::default(); PACKET];
    let mut centre_samples = [Sample::default(); PACKET];
    // Sums of the samples' two colour tracks (supersampling only).
    let (mut hdr, mut ldr) = ([[0.0f64; 3]; PACKET], [[0.0f64; 3]; PACKET]);
    let blocks_x = w.div_ceil(4) as usize;
    let mut touched_blocks = vec![0u8; blocks_x];
    for bx in (0..w).step_by(4) {
        let cols = (w - bx).min(4) as usize;
        if let Some(r) = reuse.filter(|r| !r.traced[band * blocks_x + bx as usize / 4]) {
            for y in 0..rows {
                let row = y * w as usize + bx as usize;
                let from = (by as usize + y) * w as usize + bx as usize;
                out.copy_color(row..row + cols, &r.color[from..from + cols]);
            }
            continue;
        }
        let alpha_tests = scratch.context.textures.get().alpha_tests;
        let block = bx as usize / 4;
        let mark = match &scratch.logging {
            Logging::Record(log) => Some(log.mark()),
            _ => None,
        };
        let touched = &mut touched_blocks[block];
        // MSAA's shading of this block's pixels, per primitive (`opaque::color`).
        scratch.shaded = [None; PACKET];
        scratch.glass_shaded.iter_mut().for_each(Vec::clear);
        if single {
            // One sample, the pixel centre: its colours are the pixel's as they are.
            scratch.begin_packet(block * per_block);
            *touched |= trace_packet(t, surfaces, bx, by, offsets[0], &mut st, &mut scratch, &mut centre_samples);
        } else {
            (hdr, ldr) = ([[0.0; 3]; PACKET], [[0.0; 3]; PACKET]);
            for (i, off) in offsets.iter().enumerate() {
                let into = if centre == Some(i) { &mut centre_samples } else { &mut samples };
                scratch.begin_packet(block * per_block + i);
                *touched |= trace_packet(t, surfaces, bx, by, *off, &mut st, &mut scratch, into);
                for lane in 0..PACKET {
                    let c = into[lane].color;
                    for k in 0..3 {
                        hdr[lane][k] += c.hdr[k];
                        ldr[lane][k] += c.ldr[k] as f64 / 255.0;
                    }
                }
            }
            // The layers, the masks and the specular term are the centre's; the colour alone
            // needs no centre sample.
            if centre.is_none() && centre_outputs {
                scratch.begin_packet(block * per_block + offsets.len());
                *touched |= trace_packet(t, surfaces, bx, by, [0.5, 0.5], &mut st, &mut scratch, &mut centre_samples);
            }
        }
        if scratch.context.textures.get().alpha_tests > alpha_tests {
            *touched |= TOUCHED_ALPHA;
        }
        // The log keeps the blocks a hypothesis may trace again: those its recorded
        // dependencies or a pass's scene rectangle can mark ([`Contract::traced`]).
        if let (Some(mark), Logging::Record(log)) = (mark, &mut scratch.logging) {
            if *touched == 0 && !t.geometry.pass_scenes().any(|s| s.rect.overlaps(bx, by, 4, 4)) {
                log.drop_from(mark, block * per_block..(block + 1) * per_block);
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
    // The alpha tests' work, counted in the queries' context.
    let filters = scratch.context.textures.get();
    st.rays.texture_derivative += filters.derivative_rays;
    st.shading.texture_samples += filters.samples;
    st.shading.alpha_tests += filters.alpha_tests;
    st.rays.replayed += scratch.replayed;
    let log = match scratch.logging {
        Logging::Record(log) => Some(log),
        _ => None,
    };
    (st, touched_blocks, log)
}

/// What a render does with query logs ([`QueryLog`]), per band.
#[derive(Clone, Copy)]
enum Logs<'l> {
    Off,
    Record,
    Replay { logs: &'l [QueryLog], alpha: bool },
}

fn render_in_pool(scene: &Scene, settings: &Settings, previous: Option<Frame>) -> Result<Frame, Error> {
    let build_start = Instant::now();
    let prepared = prepare(scene, settings.precision, settings.mistakes)?;
    let build = build_start.elapsed().as_secs_f64();
    render_prepared(scene, settings, previous, &prepared, build, None, Logs::Off).map(|(frame, _, _)| frame)
}

/// The frame of `prepared` (built in `build` seconds), into `previous`'s buffers, and per 4×4
/// block what its samples depended on (`TOUCHED_*`; 0 for blocks taken from `reuse`).
/// With `Logs::Record`, also the bands' query logs.
#[allow(clippy::type_complexity)]
fn render_prepared(scene: &Scene, settings: &Settings, previous: Option<Frame>, prepared: &Prepared, build: f64, reuse: Option<&Reuse>, logs: Logs) -> Result<(Frame, Vec<u8>, Vec<QueryLog>), Error> {

    let [w, h] = scene.size;
    let n = settings.spp;
    let msaa = settings.msaa == 4;
    let offsets = if msaa { MSAA4_POSITIONS.to_vec() } else { sample_offsets(n) };
    // The pixel-centre sample is one of the grid's for odd N; for even N and MSAA it is traced
    // apart (it gives the masks).
    let centre = (!msaa && n % 2 == 1).then_some(((n / 2) * n + n / 2) as usize);
    let bounded = crate::surface::bound_textures(&prepared.geometry.textures, settings.texture_bound);
    let (tracer, mut surfaces) = prepared.tracer(scene, settings.view, settings.outputs, settings.msaa);
    if let Some(textures) = &bounded {
        surfaces.textures = textures;
        surfaces.bound = settings.texture_bound;
    }
    let n_px = (w * h) as usize;
    let bands = h.div_ceil(4) as u64;
    let progress = Progress::start(settings, &scene.name, bands);
    let render_start = Instant::now();
    // Every pixel of every output asked for is written below: a previous frame's buffers
    // need no clearing.
    let outputs = settings.outputs;
    let mut o = Buffers::new(n_px, outputs, previous);
    let blocks_x = w.div_ceil(4) as usize;
    let slots = blocks_x * (offsets.len() + 1);
    let banded: Vec<(BandStats, Vec<u8>, Option<QueryLog>)> = o
        .bands(4 * w as usize)
        .into_par_iter()
        .enumerate()
        .map(|(band, mut out)| {
            if progress.cancelled() {
                return (BandStats::default(), vec![0; blocks_x], None);
            }
            let logging = match logs {
                Logs::Off => Logging::Off,
                Logs::Record => Logging::Record(QueryLog::new(slots)),
                Logs::Replay { logs, alpha } => Logging::Replay { log: &logs[band], alpha },
            };
            let r = trace_band(&tracer, &surfaces, band, &mut out, &offsets, centre, outputs.layers || outputs.masks || outputs.specular, reuse, logging);
            progress.band_done();
            r
        })
        .collect();
    let mut touched = Vec::with_capacity(banded.len() * blocks_x);
    let mut band_logs = vec![];
    let band_stats = banded.into_iter().fold(BandStats::default(), |a, (b, t, log)| {
        touched.extend(t);
        band_logs.extend(log);
        a + b
    });
    if progress.cancelled() {
        progress.finish();
        return Err(Error::Cancelled);
    }
    // Empty without the layers (`halo_bits` is empty then too).
    let halo_masks = prepared.effects.halos.iter().filter(|_| outputs.layers).map(|he| o.halo_bits.iter().map(|b| (b >> he.bit) & 1).collect()).collect();
    let render = render_start.elapsed().as_secs_f64();
    progress.finish();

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
            msaa: settings.msaa,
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
    let frame = Frame {
        color: scene::Image { width: w, height: h, rgba: o.color },
        hdr64: o.hdr64,
        depth: o.depth,
        normal: o.normal,
        object_id: o.object_id,
        halo_masks,
        masks: scene::Image { width: if outputs.masks { w } else { 0 }, height: if outputs.masks { h } else { 0 }, rgba: o.masks },
        specular: o.specular,
        outputs,
        stats,
    };
    Ok((frame, touched, band_logs))
}

/// The contract's frame of a scene, kept so that hypotheses — the contract with mistakes of the
/// catalogue — are rendered from it ([`Contract::render`]): each traces again only the 4×4
/// blocks whose contract depended on what its mistakes change ([`Changes`]), and takes the
/// others' colour from the contract's. `compare explain` renders dozens of hypotheses of one
/// frame this way.
///
/// What a block depended on is recorded as the contract is traced: whether one of its samples
/// shaded a lit surface, met a light marker, or ran an alpha test; a pass's logic or meshes
/// (halos, glass) change only the blocks their Embree scenes' screen rectangles meet.
pub struct Contract {
    settings: Settings,
    effects: Effects,
    geometry: Arc<FrameGeometry>,
    alpha_threshold: Option<f64>,
    /// Per 4×4 block (row-major), `TOUCHED_*`.
    touched: Vec<u8>,
    /// Per band, the queries of the blocks a hypothesis may trace again.
    logs: Vec<QueryLog>,
    /// The contract's colour.
    color: Vec<[u8; 4]>,
    size: [u32; 2],
    /// The scene's object count (with the size, what tells another scene).
    objects: usize,
}

/// Renders the contract's frame of `scene` with `settings` (no mistakes, the colour view), and
/// keeps what its hypotheses reuse.
pub fn render_contract(scene: &Scene, settings: &Settings) -> Result<(Frame, Contract), Error> {
    settings.validate()?;
    if settings.view != View::Color || settings.mistakes != Mutants::NONE {
        return Err(Error::Settings(crate::SettingsError::NotTheContract { view: settings.view, mistakes: settings.mistakes.to_string() }));
    }
    in_pool(settings.threads, || {
        let build_start = Instant::now();
        let prepared = prepare(scene, settings.precision, Mutants::NONE)?;
        let build = build_start.elapsed().as_secs_f64();
        let (frame, touched, logs) = render_prepared(scene, settings, None, &prepared, build, None, Logs::Record)?;
        let contract = Contract {
            settings: settings.clone(),
            effects: prepared.effects.clone(),
            geometry: prepared.geometry.clone(),
            alpha_threshold: prepared.alpha_threshold,
            touched,
            logs,
            color: bytemuck::cast_slice(&frame.color.rgba).to_vec(),
            size: scene.size,
            objects: scene.objects.len(),
        };
        Ok((frame, contract))
    })?
}

impl Contract {
    /// `scene` — the scene of the contract, as it was (another size or object count is refused:
    /// [`crate::SettingsError::NotTheContractScene`]) — rendered with `mistakes` instead of the
    /// contract, the colour alone, into `previous`'s buffers: byte for byte the frame
    /// [`render`] gives with the contract's settings, these mistakes and [`Outputs::COLOR`]
    /// (tested for every entry of the catalogue on every bundled scene). Only the blocks whose
    /// contract depended on what the mistakes change are traced again; the geometry is the
    /// contract's unless a mistake changes a mesh.
    pub fn render(&self, scene: &Scene, mistakes: Mutants, previous: Option<Frame>) -> Result<Frame, Error> {
        self.render_changed(scene, mistakes, Changes::default(), previous)
    }

    /// [`Contract::render`] of `scene` with some of its numbers changed from the contract's
    /// scene (parameters, `scene::params`: the shading's values, the alpha threshold, the halo
    /// thickness, the glass's alpha), which change `also` of the frame
    /// ([`Changes::of_reach`]): byte for byte the frame [`render`] gives of that scene (tested
    /// for every parameter that does not move the frame's geometry or camera). `also` must
    /// cover what the scene's changed values change: the blocks it does not name are the
    /// contract's.
    pub fn render_changed(&self, scene: &Scene, mistakes: Mutants, also: Changes, previous: Option<Frame>) -> Result<Frame, Error> {
        if scene.size != self.size || scene.objects.len() != self.objects {
            return Err(Error::Settings(crate::SettingsError::NotTheContractScene { size: scene.size, contract: self.size }));
        }
        let settings = Settings { mistakes, outputs: Outputs::COLOR, control: None, progress: false, ..self.settings.clone() };
        in_pool(settings.threads, || {
            let build_start = Instant::now();
            let changes = Changes::of_set(mistakes) | also;
            let geometry = self.geometry_for(scene, mistakes, &changes)?;
            let reuse = Reuse { traced: self.traced(&changes, &geometry), color: &self.color };
            let prepared = prepare_with(scene, settings.precision, mistakes, self.effects.clone(), geometry);
            let build = build_start.elapsed().as_secs_f64();
            // The contract's queries are its geometry's: a mistake that builds its own casts afresh.
            let logs = if changes.geometry() { Logs::Off } else { Logs::Replay { logs: &self.logs, alpha: prepared.alpha_threshold == self.alpha_threshold } };
            render_prepared(scene, &settings, previous, &prepared, build, Some(&reuse), logs).map(|(frame, _, _)| frame)
        })?
    }

    /// The geometry of a hypothesis with `mistakes` (which change `changes`): the contract's,
    /// or its own where a mistake changes a mesh.
    fn geometry_for(&self, scene: &Scene, mistakes: Mutants, changes: &Changes) -> Result<Arc<FrameGeometry>, Error> {
        Ok(if changes.geometry() { Arc::new(geometry::build(scene, &self.effects, &self.geometry.camera, mistakes)?) } else { self.geometry.clone() })
    }

    /// Per block, whether a hypothesis that changes `changes` (with `geometry`, its own or the
    /// contract's) traces it again.
    fn traced(&self, changes: &Changes, geometry: &FrameGeometry) -> Vec<bool> {
        let mut bits = 0;
        if changes.lit {
            bits |= TOUCHED_LIT;
        }
        if changes.markers {
            bits |= TOUCHED_MARKER;
        }
        if changes.alpha {
            bits |= TOUCHED_ALPHA;
        }
        if changes.sky {
            bits |= TOUCHED_SKY;
        }
        // The scenes whose rectangles bound what a pass's change can reach, in either geometry.
        let mut rects = vec![];
        for g in [&*self.geometry, geometry] {
            if changes.halo_passes || changes.halo_meshes {
                rects.extend(g.halo_objects.iter().chain(&g.inflated).map(|s| s.rect));
            }
            if changes.glass || changes.glass_mesh {
                rects.extend(g.glass.iter().map(|s| s.rect));
            }
        }
        let blocks_x = self.size[0].div_ceil(4);
        self.touched
            .iter()
            .enumerate()
            .map(|(b, &t)| {
                let (bx, by) = (4 * (b as u32 % blocks_x), 4 * (b as u32 / blocks_x));
                t & bits != 0 || rects.iter().any(|r| r.overlaps(bx, by, 4, 4))
            })
            .collect()
    }

    /// The memory the contract keeps besides its frame (the query logs, the blocks' record,
    /// its colour), in bytes.
    pub fn kept_bytes(&self) -> usize {
        self.logs.iter().map(QueryLog::bytes).sum::<usize>() + self.touched.len() + 4 * self.color.len()
    }

    /// The share of the frame's blocks a hypothesis with `mistakes` traces again (the rest is
    /// the contract's).
    pub fn traced_share(&self, scene: &Scene, mistakes: Mutants) -> Result<f64, Error> {
        let changes = Changes::of_set(mistakes);
        let traced = self.traced(&changes, &*self.geometry_for(scene, mistakes, &changes)?);
        Ok(traced.iter().filter(|&&t| t).count() as f64 / traced.len().max(1) as f64)
    }
}
