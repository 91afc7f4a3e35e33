//! Reference frame cost at 800×800, 1 spp, for each bundled scene and lighting mode:
//! - Embree primary-ray throughput alone (4×4 packets into the frame's own opaque scene, with
//!   its filters, same bands and threads), Mrays/s;
//! - the full reference frame time, with fresh output buffers (`render`, as a one-off frame)
//!   and with the buffers of the previous frame (`render_reusing`, frame after frame), with
//!   every output and with the colour and mask target alone (`Outputs::COLOR_AND_MASKS`, what
//!   `compare` asks for);
//! - the ratio frame / primary-only (target ≤ 2), and the 1-thread → 2-thread speed-up of the
//!   frame (target ≥ 1.7) and of the primary rays.
//!
//! The last case, the lighting scene without its model, shades almost nothing: its ratio is the
//! floor that per-pixel bookkeeping and output writes alone put under every frame.
//!
//! Run with `cargo bench -p reference --bench frame` (`-- --quick` for one sample each;
//! any other argument keeps only the cases whose name contains it, e.g. `-- stencil`).
//! Times are the minimum of repeated runs on the same machine in the same process (the best
//! estimate of the uncontended time on a shared machine), the kinds of run interleaved round by
//! round so that load on the machine touches them alike; the load average is printed with them.
//! Beside wall-clock time the benchmark reports CPU time summed over all threads of the
//! process (`/proc/self/task/*/schedstat`, Linux), which other processes on a loaded machine
//! do not inflate: the frame / primary ratio in CPU time is the contention-free figure.
//! Each thread count runs in its own long-lived rayon pool (threads persist, so their CPU time
//! stays countable).

use std::time::Instant;

use reference::{render, render_reusing, trace_primary_only, Outputs, Settings};
use scene::{Shading, SpotModel};

/// One figure of a row, from the (wall, CPU) seconds of 2 and 1 threads.
type Figure<'a> = dyn Fn(&[(f64, f64); 2]) -> f64 + 'a;

struct Case {
    name: String,
    scene: scene::Scene,
}

fn cases() -> Vec<Case> {
    let load = |n: &str| {
        let path = scene::assets_dir().join("scenes").join(format!("{n}.toml"));
        let mut s = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        s.size = [800, 800];
        s
    };
    let mut v = vec![];
    for (shading, blinn, spot, label) in [
        (Shading::Flat, false, SpotModel::Off, "lighting flat"),
        (Shading::Gouraud, false, SpotModel::Off, "lighting gouraud"),
        (Shading::Phong, false, SpotModel::Off, "lighting phong"),
        (Shading::Phong, true, SpotModel::OpenGl, "lighting phong blinn opengl-spot"),
        (Shading::Phong, false, SpotModel::Direct3D, "lighting phong direct3d-spot"),
    ] {
        let mut s = load("lighting");
        let l = s.lighting.as_mut().expect("lighting block");
        (l.shading, l.blinn, l.spot) = (shading, blinn, spot);
        v.push(Case { name: label.into(), scene: s });
    }
    v.push(Case { name: "stencil".into(), scene: load("stencil") });
    // The floor of the frame / primary ratio on this machine: the lighting scene without its
    // model (background and light markers), where a frame shades almost nothing and costs its
    // primary rays plus what every pixel costs whatever it shows (the sample's bookkeeping and
    // its outputs).
    let mut empty = load("lighting");
    empty.objects.retain(|o| o.name != "model");
    assert!(empty.objects.len() < load("lighting").objects.len(), "the lighting scene has an object named model");
    v.push(Case { name: "floor: lighting without its model".into(), scene: empty });
    v
}

/// CPU nanoseconds used so far by all live threads of this process (0 where unsupported).
fn cpu_ns() -> u64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else { return 0 };
    tasks
        .filter_map(|t| t.ok())
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next().and_then(|v| v.parse::<u64>().ok()))
        .sum()
}

/// Runs `f` `runs` times; (best wall seconds, best CPU seconds).
fn measure(runs: usize, mut f: impl FnMut()) -> (f64, f64) {
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..runs {
        let (c0, t0) = (cpu_ns(), Instant::now());
        f();
        let (t, c) = (t0.elapsed().as_secs_f64(), cpu_ns().saturating_sub(c0) as f64 * 1e-9);
        wall = wall.min(t);
        cpu = cpu.min(c);
    }
    (wall, cpu)
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg").map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" ")).unwrap_or_else(|_| "unknown".into())
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let filters: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let runs = if quick { 1 } else { 11 };
    // Threads come from the pool each measurement runs in (`threads: None`).
    let settings = Settings::default();
    let pools = [2usize, 1].map(|n| rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("thread pool"));
    // Warm up: Embree device, pools, page cache.
    let warm = cases();
    for pool in &pools {
        pool.install(|| render(&warm[0].scene, &settings).expect("render"));
        pool.install(|| render(&warm[5].scene, &settings).expect("render"));
    }

    println!("reference frame benchmark: 800x800, 1 spp, f64, best of {runs} runs; load average {}", load_average());
    println!();
    println!("Frame columns: fresh output buffers / the previous frame's buffers (render_reusing).");
    println!("Frames compute every output (colour, HDR track, layers, masks) except in the columns");
    println!("\"colour + masks\": what compare, and `reference render --out F --masks M`, ask for.");
    println!();
    println!("| case | primary Mrays/s 2 thr | 1 thr | frame ms 2 thr | 1 thr | frame / primary (wall, 2 thr) | frame / primary (CPU) | frame speed-up 2/1 | primary speed-up 2/1 | frame CPU ms | primary CPU ms | colour + masks: frame ms 2 thr | frame / primary (wall, 2 thr) | speed-up 2/1 |");
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    let mut breakdowns = vec![];
    for case in cases().into_iter().filter(|c| filters.is_empty() || filters.iter().any(|f| c.name.contains(f.as_str()))) {
        // Per thread count, `runs` rounds of: primary rays, fresh frame, reused frame, fresh and
        // reused colour + masks frames. Interleaving them makes a spell of load on the shared
        // machine touch every kind alike, so their ratios stay meaningful; each kind keeps its
        // best run.
        let cm_settings = Settings { outputs: Outputs::COLOR_AND_MASKS, ..settings.clone() };
        let mut best = [[(f64::INFINITY, f64::INFINITY); 5]; 2];
        let mut rays = 0;
        let mut last = None;
        for (k, pool) in pools.iter().enumerate() {
            pool.install(|| {
                let mut previous = [&settings, &cm_settings].map(|s| Some(render(&case.scene, s).expect("render")));
                for _ in 0..runs {
                    let times = [
                        measure(1, || rays = trace_primary_only(&case.scene, &settings).expect("primary rays").rays),
                        measure(1, || {
                            let f = render(&case.scene, &settings).expect("render");
                            if k == 0 {
                                last = Some(f.stats);
                            }
                        }),
                        measure(1, || previous[0] = Some(render_reusing(&case.scene, &settings, previous[0].take().expect("a frame")).expect("render"))),
                        measure(1, || drop(render(&case.scene, &cm_settings).expect("render"))),
                        measure(1, || previous[1] = Some(render_reusing(&case.scene, &cm_settings, previous[1].take().expect("a frame")).expect("render"))),
                    ];
                    for (b, t) in best[k].iter_mut().zip(times) {
                        *b = (b.0.min(t.0), b.1.min(t.1));
                    }
                }
            });
        }
        let kind = |i: usize| [best[0][i], best[1][i]];
        let (prim, frame, reused, cm_frame, cm_reused) = (kind(0), kind(1), kind(2), kind(3), kind(4));
        let pair = |f: &Figure<'_>, digits: usize| format!("{:.*} / {:.*}", digits, f(&frame), digits, f(&reused));
        let cm_pair = |f: &Figure<'_>, digits: usize| format!("{:.*} / {:.*}", digits, f(&cm_frame), digits, f(&cm_reused));
        println!(
            "| {} | {:.1} | {:.1} | {} | {} | {} | {} | {} | {:.2} | {} | {:.1} | {} | {} | {} |",
            case.name,
            rays as f64 / prim[0].0 / 1e6,
            rays as f64 / prim[1].0 / 1e6,
            pair(&|f| f[0].0 * 1e3, 1),
            pair(&|f| f[1].0 * 1e3, 1),
            pair(&|f| f[0].0 / prim[0].0, 2),
            pair(&|f| f[1].1 / prim[1].1, 2),
            pair(&|f| f[1].0 / f[0].0, 2),
            prim[1].0 / prim[0].0,
            pair(&|f| f[1].1 * 1e3, 1),
            prim[1].1 * 1e3,
            cm_pair(&|f| f[0].0 * 1e3, 1),
            cm_pair(&|f| f[0].0 / prim[0].0, 2),
            cm_pair(&|f| f[1].0 / f[0].0, 2),
        );
        breakdowns.push((case.name, last.expect("stats")));
    }
    println!();
    println!("load average at the end: {}", load_average());
    println!();
    println!("Breakdown of the last 2-thread frame (seconds; shading is summed over threads):");
    println!();
    println!("| case | build | render | shading | rays: primary / halo-object / glass / inflated / derivative | lit evals | texture samples | alpha tests |");
    println!("| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: |");
    for (name, st) in breakdowns {
        let r = &st.rays;
        println!(
            "| {name} | {:.4} | {:.4} | {:.4} | {} / {} / {} / {} / {} | {} | {} | {} |",
            st.seconds.build,
            st.seconds.render,
            st.seconds.shading,
            r.primary,
            r.halo_objects,
            r.glass,
            r.halos,
            r.texture_derivative,
            st.shading.lit_evaluations,
            st.shading.texture_samples,
            st.shading.alpha_tests
        );
    }
}
