//! Frame times of the realtime renderer: every bundled scene in every mode (lighting: Flat,
//! Gouraud, Phong × Phong/Blinn highlights × spot off/OpenGL/Direct3D; stencil: its one mode)
//! at 800×800 and 1920×1080, as (a) render + readback (submit, copy the colour target out, map
//! it, wait) and (b) render alone (submit and wait until idle, no copy). Median, min and max of
//! `FRAMES` frames after a warm-up that compiles the pipelines.
//!
//! The CPU column is this process's CPU time per frame of (a), all threads together (lavapipe
//! rasterizes on its own threads): with 2 cores and nothing else running, wall time is about
//! half of it; when it is close to the wall time or above, other processes share the cores.
//!
//! Then the lighting scene (Phong, spot off) and the stencil scene again with 4× MSAA
//! (`msaa4` rows: multisampled targets, the colour resolved before readback), for what MSAA
//! costs next to the same rows without it.
//!
//! `cargo bench -p realtime [-- FILTER] [--frames N]`: FILTER keeps the rows whose name
//! contains it.

use std::time::Instant;

use realtime::{Offscreen, Renderer, COLOR_FORMAT};
use scene::shading::SpotModel;
use scene::{Scene, Shading};

const FRAMES: usize = 30;
const WARMUP: usize = 3;
const SIZES: [[u32; 2]; 2] = [[800, 800], [1920, 1080]];

/// CPU time of this process, all threads (Linux: the sum of `/proc/self/task/*/schedstat`), so
/// that a busy machine can be told from a slow frame; `None` elsewhere.
fn cpu_ms() -> Option<f64> {
    let mut ns = 0u64;
    for entry in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(entry.ok()?.path().join("schedstat")).ok()?;
        ns += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 / 1e6)
}

struct Stats {
    median: f64,
    min: f64,
    max: f64,
}

fn stats(mut ms: Vec<f64>) -> Stats {
    ms.sort_by(|a, b| a.total_cmp(b));
    let n = ms.len();
    let median = if n % 2 == 1 { ms[n / 2] } else { 0.5 * (ms[n / 2 - 1] + ms[n / 2]) };
    Stats { median, min: ms[0], max: ms[n - 1] }
}

fn modes() -> Vec<(String, Scene)> {
    let dir = scene::assets_dir().join("scenes");
    let mut out = vec![];
    let lighting = scene::load(&dir.join("lighting.toml")).expect("lighting scene");
    for shading in Shading::ALL {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                let mut s = lighting.clone();
                scene::Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), ..Default::default() }.apply(&mut s).unwrap();
                let name = format!("lighting {} {} spot {}", shading.name(), if blinn { "blinn" } else { "phong" }, realtime::plan::spot_name(spot));
                out.push((name, s));
            }
        }
    }
    out.push(("stencil".into(), scene::load(&dir.join("stencil.toml")).expect("stencil scene")));
    out
}

struct Row {
    name: String,
    size: [u32; 2],
    with_readback: Stats,
    cpu: Option<f64>,
    alone: Stats,
}

/// Times `scene` at `size` on `renderer`, with `samples` MSAA samples per pixel.
fn measure(renderer: &Renderer, name: &str, base: &Scene, size: [u32; 2], frames: usize, samples: u32) -> Row {
    let mut scene = base.clone();
    scene.size = size;
    let prepared = renderer.prepare(&scene).expect("prepare");
    let target = Offscreen::for_scene_multisampled(renderer, &scene, COLOR_FORMAT, samples).expect("targets");
    for _ in 0..WARMUP {
        renderer.render(&prepared, &scene, &target.views()).expect("render");
        target.read(renderer).expect("read");
    }
    let cpu0 = cpu_ms();
    let with_readback: Vec<f64> = (0..frames)
        .map(|_| {
            let t = Instant::now();
            renderer.render(&prepared, &scene, &target.views()).expect("render");
            std::hint::black_box(target.read(renderer).expect("read"));
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let cpu = cpu_ms().zip(cpu0).map(|(b, a)| (b - a) / frames as f64);
    let alone: Vec<f64> = (0..frames)
        .map(|_| {
            let t = Instant::now();
            renderer.render(&prepared, &scene, &target.views()).expect("render");
            renderer.wait_idle().expect("wait");
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    Row { name: name.to_string(), size, with_readback: stats(with_readback), cpu, alone: stats(alone) }
}

fn print(r: &Row) {
    let (a, b) = (&r.with_readback, &r.alone);
    println!(
        "{:<40} {:>9}  {:>8.2} {:>8.2} {:>8.2}  {:>8}  {:>8.2} {:>8.2} {:>8.2}",
        r.name,
        format!("{}x{}", r.size[0], r.size[1]),
        a.median,
        a.min,
        a.max,
        r.cpu.map_or("-".into(), |c| format!("{c:.2}")),
        b.median,
        b.min,
        b.max
    );
}

fn main() {
    let mut args = std::env::args().skip(1).filter(|a| a != "--bench");
    let (mut filter, mut frames) = (String::new(), FRAMES);
    while let Some(a) = args.next() {
        if a == "--frames" {
            frames = args.next().and_then(|n| n.parse().ok()).expect("--frames N");
        } else if !a.starts_with('-') {
            filter = a;
        }
    }
    let mut renderer = Renderer::new_headless().unwrap_or_else(|e| panic!("{e}"));
    let info = renderer.adapter_info().clone();
    println!("realtime frame bench on {} ({:?}, {}), {frames} frames per row after {WARMUP} warm-up frames", info.name, info.backend, info.driver_info);
    println!(
        "{:<40} {:>9}  {:>26}  {:>8}  {:>26}",
        "scene / mode", "size", "render+readback ms med/min/max", "CPU ms", "render alone ms med/min/max"
    );
    let mut medians_800 = vec![];
    let scenes = modes();
    for (name, base) in &scenes {
        if !name.contains(&filter) {
            continue;
        }
        for size in SIZES {
            let row = measure(&renderer, name, base, size, frames, 1);
            if size == [800, 800] {
                medians_800.push((name.clone(), row.with_readback.median));
            }
            print(&row);
        }
    }
    // The stencil scene again with the other depth-stencil format, for comparison.
    let default_format = renderer.stencil_format();
    if let Some((_, stencil)) = scenes.iter().find(|(n, _)| n == "stencil" && n.contains(&filter)) {
        if default_format != wgpu::TextureFormat::Depth24PlusStencil8 && renderer.set_stencil_format(wgpu::TextureFormat::Depth24PlusStencil8).is_ok() {
            for size in SIZES {
                print(&measure(&renderer, "stencil (Depth24PlusStencil8)", stencil, size, frames, 1));
            }
            renderer.set_stencil_format(default_format).expect("restore");
        }
    }
    println!("(stencil rows without a format use {default_format:?})");
    for (name, base) in scenes.iter().filter(|(n, _)| n == "lighting phong phong spot off" || n == "stencil") {
        let name = format!("{name} msaa4");
        if name.contains(&filter) {
            for size in SIZES {
                print(&measure(&renderer, &name, base, size, frames, 4));
            }
        }
    }
    if let Some((worst, ms)) = medians_800.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
        let verdict = if *ms <= 10.0 { "within" } else { "OVER" };
        println!("slowest median at 800x800 (render + readback): {worst} {ms:.2} ms, {verdict} the 10 ms target");
    }
}
