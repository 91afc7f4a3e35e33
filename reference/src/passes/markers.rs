//! Pass 5, light markers: a marker nearer than the passes-1–2 depth overwrites the sample with
//! its light's diffuse colour and takes the depth. It is drawn last, so glass in front of it
//! does not tint it. Pass 1 found the markers (they share the opaque scene).

use glam::DVec3;

use crate::counts::BandStats;
use crate::sample::{Color, Sample};
use crate::surface::Surfaces;
use crate::trace::{DepthStencil, Hit, Packet, Tracer};
use crate::PACKET;

/// Pass 5 for packet `pk` into `out`: the markers pass 1 found in front of everything.
pub(crate) fn pass<'a>(t: &Tracer<'a>, surfaces: &Surfaces, pk: &Packet, markers: &[Option<Hit<'a>>; PACKET], ds: &mut DepthStencil<'a>, st: &mut BandStats, out: &mut [Sample; PACKET]) {
    let rays = &pk.rays;
    for (lane, m) in markers.iter().enumerate() {
        let Some(m) = m else { continue };
        if m.t < ds.depth[lane] {
            ds.owner[lane] = Some(*m);
            let s = &mut out[lane];
            let (at, dir) = m.shaded(rays, lane);
            s.color = Color::opaque(surfaces.shade(&at, dir, rays.pixels[lane], rays.centred, st));
            s.depth = m.t;
            s.normal = if t.keep_normal { surfaces.normal(m) } else { DVec3::ZERO };
            s.object = m.g.object as u32 + 1;
            // A marker owns the depth now: what the specular view shows of it (nothing).
            s.specular = 0;
        }
    }
}
