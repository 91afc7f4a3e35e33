//! The benchmark's floor: the primary rays of a frame cast alone, through the very scene,
//! filters, packets, bands and threads a render uses, and nothing shaded
//! ([`trace_primary_only`]). `benches/frame.rs` measures frames against it.

use std::time::Instant;

use rayon::prelude::*;

use scene::{Scene, View};

use crate::embree::RayHit16;
use crate::filters::FilterContext;
use crate::render::{in_pool, prepare};
use crate::settings::{Outputs, Settings};
use crate::{Error, PACKET};

/// Primary rays cast alone, for the benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimaryTiming {
    /// Rays cast.
    pub rays: u64,
    /// Wall-clock seconds of casting them (geometry build excluded).
    pub seconds: f64,
}

/// Casts only the primary rays of `scene` (1 per pixel, pixel centres) into its opaque Embree
/// scene — the same scene, filters, 4×4 packets, bands and threads as [`render`](crate::render()) — and shades
/// nothing: the floor a frame's time is measured against.
pub fn trace_primary_only(scene: &Scene, settings: &Settings) -> Result<PrimaryTiming, Error> {
    settings.validate()?;
    in_pool(settings.threads, || {
        let prepared = prepare(scene, settings.precision, settings.mistakes)?;
        let Some(op) = &prepared.geometry.opaque else { return Ok(PrimaryTiming { rays: 0, seconds: 0.0 }) };
        let (tracer, _) = prepared.tracer(scene, View::Color, Outputs::COLOR, 1);
        let [w, h] = scene.size;
        let start = Instant::now();
        let rays: u64 = (0..h.div_ceil(4))
            .into_par_iter()
            .map(|band| {
                let mut hits = 0u64;
                let mut n = 0;
                let mut rh = RayHit16::new();
                let mut context = FilterContext { alpha_threshold: tracer.alpha_threshold, ..Default::default() };
                for bx in (0..w).step_by(4) {
                    let pk = tracer.packet(bx, band * 4, [0.5, 0.5]);
                    context.rays = pk.rays;
                    let r = tracer.cast(&mut rh, op, &pk, &pk.valid, &[tracer.far; PACKET], 0, &context);
                    hits += r.iter().filter(|h| h.is_some()).count() as u64;
                    n += pk.n;
                }
                std::hint::black_box(hits);
                n
            })
            .sum();
        Ok(PrimaryTiming { rays, seconds: start.elapsed().as_secs_f64() })
    })?
}
