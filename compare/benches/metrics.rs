//! Compare's throughput: pixel metrics (one core) and FLIP against `nv-flip` called directly.
//! Prints the figures; targets: metrics ≥ 100 Mpixel/s on one core, FLIP within 1.2× of
//! nv-flip itself.

use compare::measure::flip::flip_map;
use compare::measure::frame::{Format, Frame};
use compare::measure::metrics;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn time<F: FnMut()>(runs: usize, mut f: F) -> (f64, f64, f64) {
    let mut t = vec![];
    for _ in 0..runs {
        let s = Instant::now();
        f();
        t.push(s.elapsed().as_secs_f64());
    }
    let min = t.iter().cloned().fold(f64::INFINITY, f64::min);
    let max = t.iter().cloned().fold(0.0, f64::max);
    (median(t), min, max)
}

fn frame(w: u32, h: u32, seed: u32) -> Frame {
    let rgb = (0..w * h)
        .map(|i| {
            let v = i.wrapping_mul(2654435761).wrapping_add(seed) >> 8;
            [(v & 0xff) as f32 / 255.0, ((v >> 8) & 0xff) as f32 / 255.0, ((i % w) as f32 / w as f32)]
        })
        .collect();
    Frame { width: w, height: h, rgb, format: Format::Png }
}

fn main() {
    let (w, h) = (1920, 1080);
    let a = frame(w, h, 1);
    let b = frame(w, h, 7);
    let px = (w * h) as f64;
    let region: Vec<bool> = (0..w * h).map(|i| i % 3 != 0).collect();

    let (med, min, max) = time(15, || {
        std::hint::black_box(metrics::compute(&a, &b, None, metrics::DEFAULT_TOLERANCE));
    });
    println!("metrics (whole frame, 1 core) {w}x{h}: median {:.2} ms (min {:.2}, max {:.2}) = {:.0} Mpixel/s", med * 1e3, min * 1e3, max * 1e3, px / med / 1e6);
    let (med, _, _) = time(15, || {
        std::hint::black_box(metrics::compute(&a, &b, Some(&region), metrics::DEFAULT_TOLERANCE));
    });
    println!("metrics (region mask, 1 core) {w}x{h}: median {:.2} ms = {:.0} Mpixel/s", med * 1e3, px / med / 1e6);

    // Interleaved, so both see the same machine noise.
    let (ra, rb) = (a.to_rgb8(), b.to_rgb8());
    let (mut direct, mut ours) = (vec![], vec![]);
    for _ in 0..7 {
        let s = Instant::now();
        let r = nv_flip::FlipImageRgb8::with_data(w, h, &rb);
        let t = nv_flip::FlipImageRgb8::with_data(w, h, &ra);
        std::hint::black_box(nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE));
        direct.push(s.elapsed().as_secs_f64());
        let s = Instant::now();
        std::hint::black_box(flip_map(&a, &b));
        ours.push(s.elapsed().as_secs_f64());
    }
    let (direct, ours) = (median(direct), median(ours));
    println!("FLIP {w}x{h}: nv-flip directly {:.1} ms, compare::measure::flip {:.1} ms (with the 8-bit conversion and the copy out), ratio {:.3} (target ≤ 1.2)", direct * 1e3, ours * 1e3, ours / direct);
    let map = flip_map(&a, &b);
    let (stats, _, _) = time(5, || {
        std::hint::black_box(map.stats(None));
    });
    println!("FLIP pooled statistics {w}x{h}: {:.1} ms", stats * 1e3);
}
