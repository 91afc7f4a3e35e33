//! Pass 3, glass: every glass surface in front of the opaque depth, composited in the GPU's draw
//! order — object file order, then triangle index order within an object — not in depth order.
//!
//! A ray-cast "nearest hit" cannot give that, so the glass scene's Embree filter records every
//! candidate in the query's context and rejects it (traversal goes on, and
//! every glass triangle on the ray's segment `[near, min(far, depth))` is seen once; the scene
//! is built at medium quality, without spatial splits, so no triangle is reported twice).
//! The renderer then recomputes each candidate exactly (f64), keeps those with `t < depth`
//! and, where textured, alpha ≥ 0.3, and blends `c = src.rgb·α + c·(1 − α)` in draw order.
//!
//! A ray through the exact shared edge of two triangles of one glass object can meet both,
//! where the rasterizer's fill rule covers the pixel once: of two edge-adjacent triangles of
//! one object hit at the same depth (relative difference ≤ 1e-9), only the first in triangle
//! order is composited.

use crate::counts::BandStats;
use crate::sample::Sample;
use crate::surface::Surfaces;
use crate::trace::{f32_up, into_draw_order, DepthStencil, GlassHit, Hit, Packet, Scratch, Tracer};
use crate::PACKET;

/// Pass 3 for packet `pk` into `out`: every glass surface in front of the passes-1–2 depth,
/// blended in draw order. (Lanes index several parallel arrays, hence the index loops.)
#[allow(clippy::needless_range_loop)]
///
/// The catalogue's mistakes of this pass (`crate::mistakes::PassMistakes`): glass drawn
/// before the opaque objects shows only where no opaque or halo object is hit; glass that
/// writes depth hides what its later draws and the later passes find behind it (the depth
/// `ds` leaves for them); additive blending adds instead of mixing.
pub(crate) fn pass(t: &Tracer, surfaces: &Surfaces, pk: &Packet, ds: &mut DepthStencil, st: &mut BandStats, scratch: &mut Scratch, out: &mut [Sample; PACKET]) {
    let mistakes = t.mistakes;
    let Some(gs) = t.geometry.glass.as_ref().filter(|g| pk.meets(g)) else { return };
    let (near, far) = (t.camera().near, t.camera().far);
    let mut valid = [0i32; PACKET];
    let mut tfar = [0f32; PACKET];
    let mut ng = 0;
    // Depth test always: every glass surface in the frustum, whatever is in front of it.
    let depth_of = |lane: usize| if mistakes.glass_depth_always { f64::INFINITY } else { ds.depth[lane] };
    for lane in 0..PACKET {
        // Drawn first, glass is overwritten wherever passes 1–2 draw anything; drawn before the
        // halo objects, wherever one of them is the nearest (they test against pass 1 alone).
        let overwritten = (mistakes.glass_first && ds.depth[lane].is_finite())
            || (mistakes.glass_before_halo_objects && ds.owner[lane].is_some_and(|h| t.effects.halos.iter().any(|e| e.object == h.g.object)));
        if pk.valid[lane] != 0 && depth_of(lane) > near && !overwritten {
            valid[lane] = -1;
            tfar[lane] = f32_up(depth_of(lane).min(far));
            ng += 1;
        }
    }
    if ng == 0 {
        return;
    }
    scratch.context.candidates.borrow_mut().clear();
    let _ = t.query(scratch, gs, pk, &valid, &tfar, 0);
    st.rays.glass += ng;
    scratch.candidates.clear();
    scratch.candidates.append(&mut scratch.context.candidates.borrow_mut());
    for l in scratch.per_lane.iter_mut() {
        l.clear();
    }
    let rays = &pk.rays;
    for c in &scratch.candidates {
        let lane = c.lane as usize;
        let gi = gs.geom(c.geom);
        let tri = gi.triangles[c.prim as usize] as usize;
        let Some((t, b)) = gi.geometry.intersect(tri, rays.view_dirs[lane]) else { continue };
        if t >= near && t <= far && t < depth_of(lane) {
            scratch.per_lane[lane].push(GlassHit { geom: c.geom, tri: tri as u32, vertices: gi.geometry.indices[tri], t, b });
        }
    }
    for lane in 0..PACKET {
        let hits = &mut scratch.per_lane[lane];
        if hits.is_empty() {
            continue;
        }
        into_draw_order(hits);
        let s = &mut out[lane];
        for gh in hits.iter() {
            if mistakes.glass_writes_depth && gh.t >= ds.depth[lane] {
                continue;
            }
            let gi = gs.geom(gh.geom);
            let h = Hit { g: &gi.geometry, tri: gh.tri as usize, t: gh.t, b: gh.b };
            // Under MSAA every sample of the pixel that meets this triangle takes its colour at
            // the pixel centre: shaded once.
            let cached = rays.shade_at_centre.then(|| scratch.glass_shaded[lane].iter().find(|c| (c.0, c.1) == (gh.geom, gh.tri)).map(|c| c.2)).flatten();
            let color = match cached {
                Some(c) => c,
                None => {
                    let (at, dir) = h.shaded(rays, lane);
                    let c = surfaces.glass_color(&at, rays.pixels[lane], rays.centred, st);
                    // (Only a colour taken at the centre holds for the pixel's other samples.)
                    if rays.shade_at_centre && dir == rays.shade_dirs[lane] {
                        scratch.glass_shaded[lane].push((gh.geom, gh.tri, c));
                    }
                    c
                }
            };
            if let Some((rgb, a)) = color {
                s.color = s.color.blend_with(rgb, a, mistakes.glass_blend);
                s.glass_last = (gi.object + 1).min(255) as u8;
                if mistakes.glass_writes_depth {
                    ds.depth[lane] = gh.t;
                }
            }
        }
    }
}
