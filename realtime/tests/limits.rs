//! Device limits and the sizes the scene format accepts: what the renderer does at each limit
//! and one past it (the table of `docs/limits.md`; each of its lines names the tests here).
//!
//! Several of these allocate gigabytes (a 16384x16384 frame is 1 GiB per target on lavapipe,
//! which is the machine's memory): they take [`heavy`] so that no two of them run at once.

use std::process::Command;
use std::sync::{Mutex, MutexGuard};
use std::time::Instant;

use realtime::{CaptureOptions, Error, Frame, COLOR_FORMAT};
use scene::{Mesh, MeshAsset, Scene, Shading};

use crate::util::{bundled, renderer};

/// Serialises the tests that allocate gigabytes.
fn heavy() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// Whether the renderer runs on lavapipe, whose own figures (2 GiB per allocation, 16384 per
/// texture side) the tests check; elsewhere they check only that nothing panics and that what
/// is refused is refused with the right error.
fn lavapipe() -> bool {
    renderer().adapter_info().name.contains("llvmpipe")
}

/// The device's largest texture side (16384 on lavapipe).
fn max_side() -> u32 {
    renderer().device().limits().max_texture_dimension_2d
}

/// On lavapipe, `result` must be `Error::OutOfMemory`; elsewhere (more memory per allocation)
/// it may also succeed.
fn out_of_memory_on_lavapipe<T>(what: &str, result: Result<T, Error>) {
    match result {
        Err(Error::OutOfMemory { .. }) => {}
        Ok(_) if !lavapipe() => {}
        Ok(_) => panic!("{what}: rendered past lavapipe's 2 GiB per texture"),
        Err(e) => panic!("{what}: {e}"),
    }
}

fn sized(name: &str, size: [u32; 2]) -> Scene {
    let mut s = bundled(name);
    s.size = size;
    s
}

fn color_only() -> CaptureOptions {
    CaptureOptions::default()
}

fn limit_of(e: &Error) -> Option<(&'static str, u64)> {
    match e {
        Error::Limit { limit, value, .. } => Some((limit, *value)),
        _ => None,
    }
}

/// The lighting scene with its model's mesh replaced by `mesh`, at `size`, shaded `shading`.
fn lighting_with(mesh: Mesh, size: [u32; 2], shading: Shading) -> Scene {
    let mut s = sized("lighting", size);
    let model = crate::util::object(&s, "model");
    let m = s.objects[model].mesh;
    s.meshes[m] = MeshAsset { name: format!("{} triangles", mesh.indices.len()), mesh, report: Default::default(), source: None };
    s.lighting.as_mut().expect("lit").shading = shading;
    s
}

/// A mesh of `vertices` vertices (on a tiny grid in front of the camera) whose `triangles`
/// triangles are all the first one, except the last, which uses the last three vertices.
fn mesh_of(vertices: usize, triangles: usize) -> Mesh {
    let positions: Vec<[f32; 3]> = (0..vertices).map(|i| [(i % 1024) as f32 * 1e-3 - 0.5, (i / 1024 % 1024) as f32 * 1e-3 - 0.5, 0.0]).collect();
    let mut indices = vec![[0u32, 1, 1024]; triangles];
    let n = vertices as u32;
    *indices.last_mut().expect("a triangle") = [n - 3, n - 2, n - 1];
    Mesh { normals: vec![[0.0, 0.0, 1.0]; vertices], uvs: vec![[0.0, 0.0]; vertices], positions, indices }
}

/// A strip of `vertices - 2` triangles `(i, i + 1, i + 2)` that uses every vertex of
/// [`mesh_of`]'s grid (most of them degenerate: consecutive grid points are collinear).
fn strip(vertices: usize) -> Mesh {
    let mut m = mesh_of(vertices, 1);
    m.indices = (0..vertices as u32 - 2).map(|i| [i, i + 1, i + 2]).collect();
    m
}

fn realtime_cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_realtime")).args(args).output().expect("run realtime")
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scene_path(name: &str) -> String {
    scene::assets_dir().join("scenes").join(format!("{name}.toml")).display().to_string()
}

/// Width and height from a PNG's header.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    use std::io::Read;
    let mut head = [0u8; 24];
    std::fs::File::open(path).expect("open png").read_exact(&mut head).expect("png header");
    (u32::from_be_bytes(head[16..20].try_into().unwrap()), u32::from_be_bytes(head[20..24].try_into().unwrap()))
}

#[test]
fn limits_device_reports_what_docs_limits_says() {
    let l = renderer().device().limits();
    eprintln!("device limits: {l:#?}");
    if lavapipe() {
        assert_eq!(l.max_texture_dimension_2d, 16384, "lavapipe's largest 2D texture side (the frame's limit)");
    }
    assert_eq!(l.max_storage_buffer_binding_size, 128 << 20, "WebGPU's default storage binding");
    assert_eq!(l.max_buffer_size, 256 << 20, "WebGPU's default buffer size");
}

// Frame size --------------------------------------------------------------------------------

/// The frame at 16384x16384 (4 readback strips of 4096 rows) agrees with the same view drawn at
/// 4096x4096, strip by strip: every strip holds the frame, none is missing or shifted.
#[test]
fn limits_frame_16384_squared_reads_back_in_strips() {
    let _heavy = heavy();
    let r = renderer();
    let t = Instant::now();
    let big = r.capture(&sized("lighting", [16384, 16384]), &CaptureOptions { masks: true, ..color_only() }).expect("16384x16384 renders");
    eprintln!("16384x16384 colour + masks: {:.1} s ({:?})", t.elapsed().as_secs_f64(), big.timings);
    let small = r.capture(&sized("lighting", [4096, 4096]), &CaptureOptions { masks: true, ..color_only() }).expect("4096x4096");
    assert_eq!((big.color.width, big.color.height, big.color.rgba.len()), (16384, 16384, 16384 * 16384 * 4));
    let masks = big.masks.as_ref().expect("masks");
    assert_eq!(masks.rgba.len(), 16384 * 16384 * 4);
    // Strip k of the big frame holds rows 4096k.. and small rows 1024k..: compare pixel (x, y)
    // of the small frame with (4x + 2, 4y + 2) of the big one (an eighth of a small pixel off).
    for strip in 0..4u32 {
        let (mut same_id, mut drawn, mut diff, mut n) = (0u64, 0u64, 0u64, 0u64);
        for y in strip * 1024..(strip + 1) * 1024 {
            for x in 0..4096 {
                let (a, b) = (small.mask(x, y).unwrap(), masks.texel(4 * x + 2, 4 * y + 2));
                same_id += u64::from(a[0] == b[0]);
                drawn += u64::from(b[3] == 255);
                let (ca, cb) = (small.pixel(x, y), big.pixel(4 * x + 2, 4 * y + 2));
                diff += (0..3).map(|c| (ca[c] as i32 - cb[c] as i32).unsigned_abs() as u64).sum::<u64>();
                n += 3;
            }
        }
        let agree = same_id as f64 / (1024.0 * 4096.0);
        let mean = diff as f64 / n as f64;
        eprintln!("strip {strip}: object ids agree on {:.4} %, {drawn} pixels drawn, mean colour difference {mean:.3}", agree * 100.0);
        assert!(agree > 0.999, "strip {strip}: object ids agree on only {:.3} %", agree * 100.0);
        assert!(mean < 1.0, "strip {strip}: mean colour difference {mean:.3} of 255");
    }
    // The strips' seams: the rows either side of each match their neighbours as well as any
    // two adjacent rows do (no copy offset, no stale strip).
    let row_diff = |y: u32| -> f64 {
        (0..16384).map(|x| (0..3).map(|c| (big.pixel(x, y)[c] as i32 - big.pixel(x, y + 1)[c] as i32).unsigned_abs() as f64).sum::<f64>()).sum::<f64>()
            / (16384.0 * 3.0)
    };
    for seam in [4095, 8191, 12287] {
        let (at, before) = (row_diff(seam), row_diff(seam - 1));
        assert!(at <= before * 2.0 + 0.05, "seam after row {seam}: {at:.4} vs {before:.4} one row above");
    }
}

/// The widest and tallest frames (one side 16384) render; one pixel more is refused with
/// `Error::Limit` naming `max_texture_dimension_2d`, and a side of 0 with `Error::Mismatch`,
/// before anything is drawn.
#[test]
fn limits_frame_sides_at_16384_render_and_16385_is_refused() {
    let r = renderer();
    let max = max_side();
    for size in [[max, 1], [1, max], [max, 16]] {
        let f = r.capture(&sized("stencil", size), &CaptureOptions { masks: true, hdr: true, ..color_only() }).unwrap_or_else(|e| panic!("{size:?}: {e}"));
        assert_eq!([f.color.width, f.color.height], size);
        assert_eq!(f.hdr.as_ref().map(Vec::len), Some((size[0] * size[1]) as usize));
    }
    for size in [[max + 1, 1], [1, max + 1], [max + 1, max + 1]] {
        let e = r.capture(&sized("stencil", size), &color_only()).expect_err("past max_texture_dimension_2d");
        assert_eq!(limit_of(&e), Some(("max_texture_dimension_2d", max as u64)), "{size:?}: {e}");
        assert!(e.to_string().contains(&format!("max_texture_dimension_2d = {max}")), "{e}");
        let e = realtime::Offscreen::new(r, size, COLOR_FORMAT, realtime::DEPTH_FORMAT, false).expect_err("targets refused too");
        assert_eq!(limit_of(&e), Some(("max_texture_dimension_2d", max as u64)), "{e}");
    }
    for size in [[0, 1], [1, 0]] {
        let e = r.capture(&sized("lighting", size), &color_only()).expect_err("no pixels");
        assert!(matches!(e, Error::Mismatch(_)), "{e}");
    }
}

/// The binary: 16384x16384 (the largest size the scene format and `--size` accept) writes the
/// PNG; 16385 is refused by the format (exit 2, naming the range), never a panic.
#[test]
fn limits_cli_16384_squared_writes_the_frame_16385_exits_2() {
    let _heavy = heavy();
    let d = crate::util::out_dir().join("limits");
    std::fs::create_dir_all(&d).unwrap();
    let png = d.join("lighting-16384.png");
    let t = Instant::now();
    let o = realtime_cli(&["render", &scene_path("lighting"), "--size", "16384x16384", "--out", png.to_str().unwrap()]);
    eprintln!("realtime render --size 16384x16384: {:.1} s: {}", t.elapsed().as_secs_f64(), stderr(&o).trim());
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    assert_eq!(png_size(&png), (16384, 16384));
    let _ = std::fs::remove_file(&png);

    let o = realtime_cli(&["render", &scene_path("lighting"), "--size", "16385x16384", "--out", d.join("past.png").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("1..=16384"), "{}", stderr(&o));
    let file = d.join("past.toml");
    let text = std::fs::read_to_string(scene_path("lighting")).unwrap().replace("size = [800, 800]", "size = [16385, 800]");
    std::fs::write(&file, text.replace("../textures/", &format!("{}/textures/", scene::assets_dir().display()))).unwrap();
    let o = realtime_cli(&["render", file.to_str().unwrap(), "--out", d.join("past.png").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("size") && stderr(&o).contains("16385"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

// MSAA and the HDR copy: lavapipe allocates at most 2 GiB per texture ------------------------

/// 4-sample frames: the colour target is 16 bytes a pixel (4 samples of RGBA8), so 16384x8192
/// is the largest lighting frame (2 GiB); 16384x8193 is answered with `Error::OutOfMemory`
/// naming the target, and the binary exits 2.
#[test]
fn limits_msaa4_16384x8192_renders_and_8193_rows_run_out_of_memory() {
    let _heavy = heavy();
    let r = renderer();
    let t = Instant::now();
    let f = r.capture(&sized("lighting", [16384, 8192]), &CaptureOptions { msaa: 4, ..color_only() }).expect("2 GiB targets");
    eprintln!("lighting 16384x8192 msaa 4: {:.1} s", t.elapsed().as_secs_f64());
    assert_eq!([f.color.width, f.color.height], [16384, 8192]);
    drop(f);
    let past = r.capture(&sized("lighting", [16384, 8193]), &CaptureOptions { msaa: 4, ..color_only() });
    if let Err(e) = &past {
        assert!(e.to_string().contains("4 samples per pixel"), "{e}");
    }
    out_of_memory_on_lavapipe("lighting 16384x8193 msaa 4", past);
    if !lavapipe() {
        return;
    }
    let o = realtime_cli(&["render", &scene_path("lighting"), "--size", "16384x8193", "--msaa", "4", "--out", "/tmp/verity-limits-never.png"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("ran out of memory") && !stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(!std::path::Path::new("/tmp/verity-limits-never.png").exists(), "no frame left behind");
}

/// Frames with halos: lavapipe's `Depth32FloatStencil8` is 8 bytes a sample, so a 4-sample
/// depth-stencil target passes 2 GiB past 16384x4096; at one sample 16384x16384 is 2 GiB. The
/// HDR copy (`Rgba16Float`, 8 bytes a sample) has the same bounds. The depth readback (a
/// depth aspect is copied whole, not in strips) comes with the HDR copy up to 256 MiB
/// (16384x4096) and is left out past it.
#[test]
fn limits_stencil_and_hdr_msaa4_targets_at_2_gib() {
    let _heavy = heavy();
    let r = renderer();
    let t = Instant::now();
    let f = r.capture(&sized("stencil", [16384, 4096]), &CaptureOptions { msaa: 4, ..color_only() }).expect("2 GiB depth-stencil");
    eprintln!("stencil 16384x4096 msaa 4: {:.1} s", t.elapsed().as_secs_f64());
    assert_eq!(f.color.rgba.len(), 16384 * 4096 * 4);
    drop(f);
    let t = Instant::now();
    let f = r.capture(&sized("lighting", [16384, 4096]), &CaptureOptions { msaa: 4, hdr: true, ..color_only() }).expect("a 2 GiB HDR target");
    eprintln!("lighting 16384x4096 msaa 4 + HDR: {:.1} s", t.elapsed().as_secs_f64());
    assert_eq!(f.hdr.as_ref().map(Vec::len), Some(16384 * 4096));
    drop(f);
    for options in [CaptureOptions { msaa: 4, ..color_only() }, CaptureOptions { msaa: 4, hdr: true, ..color_only() }] {
        let scene = if options.hdr { "lighting" } else { "stencil" };
        out_of_memory_on_lavapipe(&format!("{scene} 16384x4097 {options:?}"), r.capture(&sized(scene, [16384, 4097]), &options));
    }
}

/// See [`limits_stencil_and_hdr_msaa4_targets_at_2_gib`]: the single-sample targets.
#[test]
fn limits_stencil_and_hdr_targets_at_16384_squared() {
    let _heavy = heavy();
    let r = renderer();
    let t = Instant::now();
    let f = r.capture(&sized("stencil", [16384, 16384]), &CaptureOptions { masks: true, ..color_only() }).expect("a 2 GiB depth-stencil target");
    eprintln!("stencil 16384x16384 + masks: {:.1} s", t.elapsed().as_secs_f64());
    assert_eq!(f.masks.as_ref().map(|m| m.rgba.len()), Some(16384 * 16384 * 4));
    drop(f);
    for (rows, depth) in [(4096, true), (4097, false)] {
        let f = r.capture(&sized("lighting", [16384, rows]), &CaptureOptions { hdr: true, ..color_only() }).expect("HDR");
        assert_eq!(f.depth.as_ref().map(Vec::len), depth.then_some(16384 * rows as usize), "depth readback at 16384x{rows}");
    }
    let t = Instant::now();
    let f = r.capture(&sized("lighting", [16384, 16384]), &CaptureOptions { hdr: true, ..color_only() }).expect("a 2 GiB HDR target");
    eprintln!("lighting 16384x16384 + HDR: {:.1} s", t.elapsed().as_secs_f64());
    let hdr = f.hdr.as_ref().expect("HDR");
    assert_eq!(hdr.len(), 16384 * 16384);
    assert!(hdr.iter().step_by(4099).all(|p| p.iter().all(|v| v.is_finite())));
    assert!(f.depth.is_none(), "a 1 GiB depth aspect is not read back");
}

// Meshes -----------------------------------------------------------------------------------

/// A 1.96 M-triangle sphere (Flat's faces: 188 MB, past the 128 MiB storage binding) as the
/// lighting scene's model: a Phong or Gouraud frame builds no Flat buffers; a Flat frame
/// builds them in two ranges and agrees with the smooth frames (the faces are far smaller than
/// a pixel, so Flat differs from Gouraud by little more than rounding). Times per mode are
/// printed.
#[test]
fn limits_flat_gouraud_phong_render_a_mesh_past_the_storage_binding() {
    let _heavy = heavy();
    let r = renderer();
    let mesh = scene::primitives::uv_sphere(1400, 701);
    let triangles = mesh.indices.len();
    assert_eq!(triangles, 1_960_000);
    assert!(triangles as u64 * realtime::flat::FACE_BYTES > r.device().limits().max_storage_buffer_binding_size);
    let mut frames: Vec<(Shading, Frame)> = vec![];
    let mut scene = lighting_with(mesh, [128, 128], Shading::Phong);
    // The maps mipmapped (the contract's default sampler): minified about 8× here, the
    // original's unmipmapped maps alias from pixel to pixel, which is not what this test is
    // about (with them, single texels of the specular map at full strength made Flat and
    // Gouraud differ by 4 steps on one pixel of 1109).
    for t in &mut scene.textures {
        t.sampler = scene::texture::Sampler::default();
    }
    let model = crate::util::object(&scene, "model");
    let prepared = r.prepare(&scene).expect("prepare");
    for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat, Shading::Flat] {
        let mut s = scene.clone();
        s.lighting.as_mut().unwrap().shading = shading;
        let t = Instant::now();
        let f = r.capture_prepared(&prepared, &s, &CaptureOptions { masks: true, ..color_only() }).unwrap_or_else(|e| panic!("{shading:?}: {e}"));
        eprintln!("{triangles} triangles, 128x128, {shading:?}: {:.1} ms (render {:.1})", t.elapsed().as_secs_f64() * 1e3, f.timings.render_ms);
        let ranges = prepared.flat_ranges(model);
        match shading {
            Shading::Flat => assert_eq!(ranges, Some(2), "two ranges of at most {} faces", prepared.flat_chunk_faces()),
            _ => assert_eq!(ranges, None, "{shading:?} builds no Flat buffers"),
        }
        frames.push((shading, f));
    }
    let (phong, gouraud, flat) = (&frames[0].1, &frames[1].1, &frames[2].1);
    assert_eq!(flat.color.rgba, frames[3].1.color.rgba, "a second Flat frame reuses the buffers and draws the same");
    let covered = crate::util::pixels_where(flat, |m| m[0] == crate::util::id(model));
    assert!(covered.len() > 1000, "the sphere covers the frame's centre: {} pixels", covered.len());
    for (name, other, tol) in [("Gouraud", gouraud, 3), ("Phong", phong, 3)] {
        let worst = covered.iter().map(|&(x, y)| (0..3).map(|c| (flat.pixel(x, y)[c] as i32 - other.pixel(x, y)[c] as i32).abs()).max().unwrap()).max().unwrap();
        eprintln!("Flat vs {name}: largest channel difference {worst} over {} pixels", covered.len());
        assert!(worst <= tol, "Flat differs from {name} by {worst} somewhere");
    }
    crate::util::capture("limits-big-mesh-flat", &{
        let mut s = scene.clone();
        s.lighting.as_mut().unwrap().shading = Shading::Flat;
        s
    }, false);
}

/// Drawn in ranges of 64 faces (dozens of ranges), the Flat frames of the lighting scene and of
/// lit hard cases (the monkey's folded lips, degenerate triangles, a mirroring scale) are byte
/// for byte the frames drawn in one range: ranges change nothing.
#[test]
fn limits_flat_in_ranges_is_byte_identical() {
    let r = renderer();
    let hard = |n: &str| scene::load(&scene::assets_dir().join("scenes/hard").join(format!("{n}.toml"))).unwrap_or_else(|e| panic!("{e}"));
    for (name, mut s) in [("lighting", bundled("lighting")), ("folded-lip", hard("folded-lip")), ("degenerate", hard("degenerate")), ("mirror-scale", hard("mirror-scale"))] {
        s.size = [256, 256];
        scene::Overrides { shading: Some(Shading::Flat), ..Default::default() }.apply(&mut s).unwrap();
        let whole = r.capture(&s, &CaptureOptions { masks: true, ..color_only() }).unwrap();
        let mut prepared = r.prepare(&s).unwrap();
        prepared.set_flat_chunk_faces(64);
        assert_eq!(prepared.flat_chunk_faces(), 64);
        let ranged = r.capture_prepared(&prepared, &s, &CaptureOptions { masks: true, ..color_only() }).unwrap();
        let lit: Vec<usize> = (0..s.objects.len()).filter(|&i| prepared.flat_ranges(i).is_some()).collect();
        assert!(!lit.is_empty(), "{name}: some object is shaded Flat");
        let most = lit.iter().map(|&i| prepared.flat_ranges(i).unwrap()).max().unwrap();
        eprintln!("{name}: up to {most} ranges of 64 faces");
        if matches!(name, "lighting" | "folded-lip") {
            assert!(most > 1, "{name}: some object in several ranges");
        }
        assert_eq!(whole.color.rgba, ranged.color.rgba, "{name}: colour");
        assert_eq!(whole.masks, ranged.masks, "{name}: masks");
    }
}

/// A mesh part holds at most 4,194,304 vertices (Flat's compute pass binds a part's vertices
/// whole: 128 MiB, `max_storage_buffer_binding_size`) and 22,369,621 triangles (its index
/// buffer: 256 MiB, `max_buffer_size`). At those counts a mesh is one part; one more vertex or
/// triangle makes two, and the mesh renders all the same, in every shading.
#[test]
fn limits_mesh_parts_at_the_buffer_limits() {
    let _heavy = heavy();
    let r = renderer();
    let l = r.device().limits();
    let (vertices, triangles) = ((l.max_storage_buffer_binding_size / 32) as usize, (l.max_buffer_size / 12) as usize);
    assert_eq!((vertices, triangles), (4_194_304, 22_369_621));
    for (v, t, parts) in [(vertices, vertices - 2, 1), (vertices + 1, vertices - 1, 2), (1024 * 1024, triangles, 1), (1024 * 1024, triangles + 1, 2)] {
        let mesh = if t == v - 2 { strip(v) } else { mesh_of(v, t) };
        let s = lighting_with(mesh, [16, 16], Shading::Phong);
        let time = Instant::now();
        let prepared = r.prepare(&s).unwrap_or_else(|e| panic!("{v} vertices, {t} triangles: {e}"));
        let model = crate::util::object(&s, "model");
        assert_eq!(prepared.mesh_parts(s.objects[model].mesh), parts, "{v} vertices, {t} triangles");
        for shading in [Shading::Phong, Shading::Flat] {
            let mut s = s.clone();
            s.lighting.as_mut().unwrap().shading = shading;
            r.capture_prepared(&prepared, &s, &color_only()).unwrap_or_else(|e| panic!("{v} vertices, {t} triangles, {shading:?}: {e}"));
        }
        eprintln!("{v} vertices, {t} triangles ({parts} parts), 16x16 Phong + Flat: {:.1} s", time.elapsed().as_secs_f64());
    }
}

/// Meshes split into parts of 64 vertices (dozens of parts) draw the frames of the whole
/// meshes byte for byte, in every shading, with halos (the inflated halo meshes are drawn part
/// by part too) and with masks.
#[test]
fn limits_mesh_parts_are_byte_identical() {
    let r = renderer();
    let hard = |n: &str| scene::load(&scene::assets_dir().join("scenes/hard").join(format!("{n}.toml"))).unwrap_or_else(|e| panic!("{e}"));
    for (name, s) in [("lighting", bundled("lighting")), ("stencil", bundled("stencil")), ("folded-lip", hard("folded-lip")), ("halos-8", hard("halos-8"))] {
        let shadings: &[Option<Shading>] = if s.lighting.is_some() { &[Some(Shading::Phong), Some(Shading::Gouraud), Some(Shading::Flat)] } else { &[None] };
        for &shading in shadings {
            let mut s = s.clone();
            s.size = [200, 200];
            scene::Overrides { shading, ..Default::default() }.apply(&mut s).unwrap();
            let whole = r.capture(&s, &CaptureOptions { masks: true, ..color_only() }).unwrap();
            let prepared = r.prepare_in_parts(&s, 64).unwrap();
            let most = (0..s.meshes.len()).map(|m| prepared.mesh_parts(m)).max().unwrap();
            assert!(most > 10, "{name}: split into {most} parts");
            let parts = r.capture_prepared(&prepared, &s, &CaptureOptions { masks: true, ..color_only() }).unwrap();
            assert_eq!(whole.color.rgba, parts.color.rgba, "{name} {shading:?}: colour");
            assert_eq!(whole.masks, parts.masks, "{name} {shading:?}: masks");
        }
    }
}

/// The largest mesh the scene format makes: a sphere of 4096 segments and 4096 rings (16.8 M
/// vertices, 33.5 M triangles: five mesh parts, several Flat ranges each) renders in every
/// shading.
#[test]
fn limits_largest_sphere_of_the_format_renders_in_every_shading() {
    let _heavy = heavy();
    let r = renderer();
    let mesh = scene::primitives::uv_sphere(4096, 4096);
    let (v, t) = (mesh.positions.len(), mesh.indices.len());
    let s = lighting_with(mesh, [32, 32], Shading::Phong);
    let model = crate::util::object(&s, "model");
    let time = Instant::now();
    let prepared = r.prepare(&s).expect("prepare");
    eprintln!("sphere 4096x4096 ({v} vertices, {t} triangles): {} parts, prepared in {:.1} s", prepared.mesh_parts(s.objects[model].mesh), time.elapsed().as_secs_f64());
    assert!(prepared.mesh_parts(s.objects[model].mesh) >= 4);
    let mut frames = vec![];
    for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
        let mut s = s.clone();
        s.lighting.as_mut().unwrap().shading = shading;
        let time = Instant::now();
        let f = r.capture_prepared(&prepared, &s, &CaptureOptions { masks: true, ..color_only() }).unwrap_or_else(|e| panic!("{shading:?}: {e}"));
        eprintln!("sphere 4096x4096, 32x32, {shading:?}: {:.1} s", time.elapsed().as_secs_f64());
        frames.push(f);
    }
    let covered = crate::util::pixels_where(&frames[2], |m| m[0] == crate::util::id(model));
    assert!(covered.len() > 50, "{} pixels", covered.len());
    for other in &frames[..2] {
        assert_eq!(other.masks, frames[2].masks, "same coverage");
        let worst = covered.iter().map(|&(x, y)| (0..3).map(|c| (frames[2].pixel(x, y)[c] as i32 - other.pixel(x, y)[c] as i32).abs()).max().unwrap()).max().unwrap();
        assert!(worst <= 3, "Flat differs from the smooth frame by {worst}");
    }
}

/// The scene format's own mesh bounds: a sphere of 4097 segments or rings is refused (exit 2,
/// naming the field); 4096 is the largest (drawn by
/// [`limits_largest_sphere_of_the_format_renders_in_every_shading`]).
#[test]
fn limits_format_refuses_a_sphere_past_4096() {
    let d = crate::util::out_dir().join("limits").join("sphere");
    std::fs::create_dir_all(&d).unwrap();
    let text = std::fs::read_to_string(scene_path("lighting")).unwrap().replace("../textures/", &format!("{}/textures/", scene::assets_dir().display()));
    for (mesh, ok) in [("segments = 4097, rings = 16", false), ("segments = 32, rings = 4097", false), ("segments = 3, rings = 2", true)] {
        let file = d.join("sphere.toml");
        std::fs::write(&file, text.replacen("segments = 32, rings = 16", mesh, 1)).unwrap();
        let o = realtime_cli(&["render", file.to_str().unwrap(), "--size", "16x16", "--out", d.join("f.png").to_str().unwrap()]);
        assert_eq!(o.status.success(), ok, "{mesh}: {}", stderr(&o));
        if !ok {
            assert_eq!(o.status.code(), Some(2), "{mesh}: {}", stderr(&o));
            assert!(stderr(&o).contains("3..=4096") && stderr(&o).contains("objects[0].mesh"), "{mesh}: {}", stderr(&o));
        }
    }
}

/// The binary on the case the issue reports: the lighting scene with a 1.96 M-triangle OBJ as
/// its model renders in Phong, Gouraud and Flat (exit 0; Flat in two ranges of faces).
#[test]
fn limits_cli_renders_a_1_96m_triangle_obj_in_every_shading() {
    use std::io::Write;
    let _heavy = heavy();
    let d = crate::util::out_dir().join("limits").join("obj");
    std::fs::create_dir_all(&d).unwrap();
    let mesh = scene::primitives::uv_sphere(1400, 701);
    let obj = d.join("sphere-1.96m.obj");
    let mut w = std::io::BufWriter::new(std::fs::File::create(&obj).unwrap());
    for ((p, n), uv) in mesh.positions.iter().zip(&mesh.normals).zip(&mesh.uvs) {
        writeln!(w, "v {} {} {}\nvn {} {} {}\nvt {} {}", p[0], p[1], p[2], n[0], n[1], n[2], uv[0], uv[1]).unwrap();
    }
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| i + 1);
        writeln!(w, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
    }
    drop(w);
    let text = std::fs::read_to_string(scene_path("lighting")).unwrap();
    let text = text
        .replacen("mesh = { kind = \"sphere\", segments = 32, rings = 16 }", &format!("mesh = {{ kind = \"obj\", path = {:?} }}", obj.display().to_string()), 1)
        .replace("../textures/", &format!("{}/textures/", scene::assets_dir().display()));
    let file = d.join("lighting-1.96m.toml");
    std::fs::write(&file, text).unwrap();
    for shading in ["phong", "gouraud", "flat"] {
        let png = d.join(format!("{shading}.png"));
        let t = Instant::now();
        let o = realtime_cli(&["render", file.to_str().unwrap(), "--shading", shading, "--size", "128x128", "--out", png.to_str().unwrap(), "--json"]);
        eprintln!("realtime render (1.96 M-triangle OBJ, 128x128) --shading {shading}: {:.1} s", t.elapsed().as_secs_f64());
        assert!(o.status.success(), "{shading}: exit {:?}: {}", o.status.code(), stderr(&o));
        assert_eq!(png_size(&png), (128, 128));
        let record: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        if shading == "flat" {
            assert_eq!(record["plan"]["compute"]["dispatches"][0]["faces"], 1_960_000, "{}", record["plan"]["compute"]);
        }
    }
    let _ = std::fs::remove_file(&obj);
}

// Textures and objects ---------------------------------------------------------------------

/// A texture side of 16384 (`max_texture_dimension_2d`) is drawn; 16385 is refused with
/// `Error::Limit` before anything is uploaded.
#[test]
fn limits_texture_sides_at_16384() {
    let r = renderer();
    let with_map = |w: u32, h: u32| {
        let mut s = sized("lighting", [32, 32]);
        let model = crate::util::object(&s, "model");
        let scene::MaterialKind::Lit { diffuse_map: Some(t), .. } = s.materials[s.objects[model].material].kind else { panic!("the model has a diffuse map") };
        s.textures[t] = scene::Texture::new("wide", scene::Image::solid(w, h, [200, 100, 50, 255]));
        s
    };
    let max = max_side();
    for (w, h) in [(max, 1), (1, max)] {
        r.capture(&with_map(w, h), &color_only()).unwrap_or_else(|e| panic!("{w}x{h}: {e}"));
    }
    for (w, h) in [(max + 1, 1), (1, max + 1)] {
        let e = r.capture(&with_map(w, h), &color_only()).expect_err("past max_texture_dimension_2d");
        assert_eq!(limit_of(&e), Some(("max_texture_dimension_2d", max as u64)), "{w}x{h}: {e}");
    }
}

/// Each object has a 256-byte uniform slot in one buffer: 1,048,576 objects fit
/// `max_buffer_size` (and draw); one more is refused with `Error::Limit`.
#[test]
fn limits_objects_at_max_buffer_size() {
    let _heavy = heavy();
    let r = renderer();
    let max = (r.device().limits().max_buffer_size / 256) as usize;
    assert_eq!(max, 1_048_576);
    let many = |n: usize| {
        let mut s = sized("lighting", [16, 16]);
        let marker = crate::util::object(&s, "red marker");
        let template = s.objects[marker].clone();
        s.objects = vec![template; n];
        s.player = None;
        s
    };
    let t = Instant::now();
    r.capture(&many(max), &color_only()).expect("1,048,576 objects");
    eprintln!("1,048,576 objects, 16x16: {:.1} s", t.elapsed().as_secs_f64());
    let e = r.capture(&many(max + 1), &color_only()).expect_err("past max_buffer_size");
    assert_eq!(limit_of(&e), Some(("max_buffer_size", 256 << 20)), "{e}");
}
