//! The sky (`crate::sky`): drawn at the far plane with depth test less-or-equal, so it colours
//! a sample exactly where the depth is still the clear value when it is drawn — nothing of
//! passes 1–2 (nor a marker, nor glass that writes depth) hit — with `texel.rgb`; what is drawn
//! after it composites over it. `crate::render` calls [`pass`] at the sky's place in the order.

use crate::sample::{Color, Sample};
use crate::trace::{DepthStencil, Packet, Tracer};
use crate::PACKET;

/// The sky for packet `pk` into `out`, where the depth is clear. Returns whether some lane's
/// depth was clear (its colour depends on the sky).
pub(crate) fn pass(t: &Tracer, pk: &Packet, ds: &DepthStencil, out: &mut [Sample; PACKET]) -> bool {
    let Some(sky) = t.sky else { return false };
    let rays = &pk.rays;
    let mut clear = false;
    for (lane, s) in out.iter_mut().enumerate() {
        if pk.valid[lane] == 0 || ds.owner[lane].is_some() || ds.depth[lane].is_finite() {
            continue;
        }
        clear = true;
        if sky.never_drawn {
            continue;
        }
        // Covered where the sample's own ray meets the sky; shaded where the pixel is (the
        // centre's ray, under MSAA).
        if !sky.covers(rays.view_dirs[lane]) {
            continue;
        }
        let Some(rgb) = sky.color(rays.shade_dirs[lane]).or_else(|| sky.color(rays.view_dirs[lane])) else { continue };
        s.color = Color::opaque(rgb);
    }
    clear
}
