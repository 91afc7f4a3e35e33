//! Passes 2 and 4, the stencil halos: the halo objects (pass 2: the passes-1–2 depth and the
//! stencil bits they leave, `objects`) and their rings (pass 4: where each halo is drawn,
//! `rings`).
//!
//! Stencil bit `k` belongs to the `k`-th halo object (`Effects::halos[k].bit`). As the GPU draws
//! them (pass op replace, depth test less, after every pass-1 object, in file order):
//! - an **ally** (replace on depth failure too) sets its bit wherever a front-facing triangle of
//!   its own mesh is hit at all, hidden or not;
//! - an **enemy** sets its bit where its nearest front-facing hit `t_k` is strictly nearer than
//!   everything drawn before it: the pass-1 objects and the halo objects `j < k`. A halo object
//!   drawn later does not clear an earlier one's bit.
//!
//! Pass 4 then draws halo `k` (its inflated mesh, flat colour, back faces culled) where bit `k`
//! is clear and a front-facing triangle of the inflated mesh is hit: at `t < depth` (the depth
//! of passes 1–2) for an enemy, anywhere in the frustum for an ally. Glass writes no depth, so
//! halos show through the glass and its frame (the original's known artefact).

use scene::model::MAX_HALOS;
use scene::HaloEffect;

use crate::counts::BandStats;
use crate::mistakes::passes::PassMistakes;
use crate::sample::{Color, Sample};
use crate::trace::{f32_up, DepthStencil, Hit, Packet, Scratch, Tracer};
use crate::PACKET;

/// Pass 2 for packet `pk` after pass 1 found `pass1`: each halo object's nearest front-facing
/// hit, in file order, folded into the passes-1–2 depth as they come (a tie goes to the earlier
/// draw: the depth test is "less"), and the stencil bits ([`stencil_bits`]). (Lanes index
/// several parallel arrays, hence the index loops.)
#[allow(clippy::needless_range_loop)]
pub(crate) fn objects<'a>(t: &Tracer<'a>, pk: &Packet, pass1: &[Option<Hit<'a>>; PACKET], st: &mut BandStats, scratch: &mut Scratch) -> DepthStencil<'a> {
    const INF: f64 = f64::INFINITY;
    let geometry = t.geometry;
    let nh = geometry.halo_objects.len();
    // The pass-1 depth (for the stencil bits), then the owner of the passes-1–2 depth (pass
    // 1's hit unless a halo object is nearer).
    let t1: [f64; PACKET] = std::array::from_fn(|lane| pass1[lane].map_or(INF, |h| h.t));
    let mut ds = DepthStencil { depth: t1, owner: *pass1, stencil: [0u8; PACKET] };
    if nh == 0 {
        return ds;
    }
    // Per lane, each halo object's nearest front-facing t (INF: missed or not cast).
    let mut th = [[INF; MAX_HALOS]; PACKET];
    let tfar = [t.far; PACKET];
    for (k, hs) in geometry.halo_objects.iter().enumerate() {
        if !pk.meets(hs) {
            continue;
        }
        let hits = t.query(scratch, hs, pk, &pk.valid, &tfar, 0);
        st.rays.halo_objects += pk.n;
        for lane in 0..PACKET {
            if let Some((gi, tri, h)) = hits[lane] {
                let hit = Tracer::exact(gi, tri, &h, pk.rays.view_dirs[lane]);
                th[lane][k] = hit.t;
                if hit.t < ds.depth[lane] {
                    (ds.owner[lane], ds.depth[lane]) = (Some(hit), hit.t);
                }
            }
        }
    }
    for lane in 0..PACKET {
        if pk.valid[lane] != 0 {
            ds.stencil[lane] = stencil_bits_with(&t.effects.halos, t1[lane], &th[lane][..nh], &t.mistakes);
        }
    }
    ds
}

/// Pass 4 for packet `pk` into `out`: each halo, in file order, where its stencil bit is clear
/// and its inflated mesh is hit ([`halo_drawn`]), overwrites the colour. (Lanes index several
/// parallel arrays, hence the index loops.)
#[allow(clippy::needless_range_loop)]
pub(crate) fn rings(t: &Tracer, pk: &Packet, ds: &DepthStencil, st: &mut BandStats, scratch: &mut Scratch, out: &mut [Sample; PACKET]) {
    let (near, far) = (t.camera().near, t.camera().far);
    let mistakes = &t.mistakes;
    for (k, inf) in t.geometry.inflated.iter().enumerate() {
        let he = &t.effects.halos[k];
        let bit = mistakes.bit(he.bit);
        if !pk.meets(inf) {
            continue;
        }
        let mut hv = [0i32; PACKET];
        let mut tfar = [t.far; PACKET];
        let mut nc = 0;
        for lane in 0..PACKET {
            if pk.valid[lane] == 0 || !mistakes.halo_stencil_passes(ds.stencil[lane], bit) {
                continue;
            }
            if mistakes.halo_depth_tested(he.ally) {
                if ds.depth[lane] <= near {
                    continue;
                }
                tfar[lane] = f32_up(ds.depth[lane].min(far));
            }
            hv[lane] = -1;
            nc += 1;
        }
        if nc == 0 {
            continue;
        }
        let hits = t.query(scratch, inf, pk, &hv, &tfar, 0);
        st.rays.halos += nc;
        let color = Color::opaque(t.scene.objects[he.object].halo.map_or([0.0; 3], |h| h.color));
        for lane in 0..PACKET {
            let Some((gi, tri, h)) = hits[lane] else { continue };
            let hit = Tracer::exact(gi, tri, &h, pk.rays.view_dirs[lane]);
            if hit.t >= near && hit.t <= far && halo_drawn_with(he, ds.stencil[lane], ds.depth[lane], hit.t, mistakes) {
                let s = &mut out[lane];
                s.color = color;
                s.halo_last = bit as u8 + 1;
                s.halos_drawn |= 1 << bit;
            }
        }
    }
}

/// The stencil after pass 2 at one sample: `t_pass1` is the nearest pass-1 hit (∞ for none),
/// `t_halo[k]` the nearest front-facing hit of halo object `k` (∞ for none).
pub fn stencil_bits(halos: &[HaloEffect], t_pass1: f64, t_halo: &[f64]) -> u8 {
    stencil_bits_with(halos, t_pass1, t_halo, &PassMistakes::default())
}

/// [`stencil_bits`] with the catalogue's mistakes of pass logic `m` (one bit for all, the
/// ally keeping the stencil on depth failure).
pub fn stencil_bits_with(halos: &[HaloEffect], t_pass1: f64, t_halo: &[f64], m: &PassMistakes) -> u8 {
    let mut bits = 0u8;
    let mut depth = t_pass1;
    for (h, &t) in halos.iter().zip(t_halo) {
        if t.is_finite() {
            if if t < depth { m.marks_drawn() } else { m.marks_hidden(h.ally) } {
                bits |= 1 << m.bit(h.bit);
            }
            depth = depth.min(t);
        }
    }
    bits
}

/// Whether halo `halo` is drawn at a sample with stencil `bits`, passes-1–2 depth `depth`
/// (∞ for none) and nearest front-facing inflated-mesh hit `t_inflated` (∞ for none).
pub fn halo_drawn(halo: &HaloEffect, bits: u8, depth: f64, t_inflated: f64) -> bool {
    halo_drawn_with(halo, bits, depth, t_inflated, &PassMistakes::default())
}

/// [`halo_drawn`] with the catalogue's mistakes of pass logic `m` (one bit for all, the depth
/// test of the ally's or the enemies' halos changed).
pub fn halo_drawn_with(halo: &HaloEffect, bits: u8, depth: f64, t_inflated: f64, m: &PassMistakes) -> bool {
    m.halo_stencil_passes(bits, m.bit(halo.bit)) && t_inflated.is_finite() && (!m.halo_depth_tested(halo.ally) || t_inflated < depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    fn halos() -> Vec<HaloEffect> {
        vec![
            HaloEffect { object: 3, bit: 0, ally: true },
            HaloEffect { object: 4, bit: 1, ally: false },
            HaloEffect { object: 5, bit: 2, ally: false },
        ]
    }

    #[test]
    fn stencil_ally_marks_its_silhouette_even_when_hidden() {
        assert_eq!(stencil_bits(&halos(), 2.0, &[5.0, INF, INF]), 0b001);
    }

    #[test]
    fn stencil_enemy_marks_only_where_nearer_than_earlier_draws() {
        let h = halos();
        assert_eq!(stencil_bits(&h, 2.0, &[INF, 5.0, INF]), 0, "hidden by pass 1");
        assert_eq!(stencil_bits(&h, 9.0, &[INF, 5.0, INF]), 0b010, "in front of pass 1");
        assert_eq!(stencil_bits(&h, 9.0, &[INF, 5.0, 4.0]), 0b110, "a later, nearer halo object keeps the earlier bit");
        assert_eq!(stencil_bits(&h, 9.0, &[INF, 5.0, 6.0]), 0b010, "a later object behind an earlier one fails the depth test");
        assert_eq!(stencil_bits(&h, 9.0, &[3.0, 5.0, INF]), 0b001, "the ally drawn first hides the enemy");
        assert_eq!(stencil_bits(&h, 5.0, &[INF, 5.0, INF]), 0, "equal depth fails `less`");
    }

    #[test]
    fn halo_drawn_follows_bit_and_depth() {
        let h = halos();
        assert!(halo_drawn(&h[0], 0, 1.0, 5.0), "ally shows through");
        assert!(!halo_drawn(&h[0], 0b001, 1.0, 5.0), "not over its own object");
        assert!(!halo_drawn(&h[1], 0, 1.0, 5.0), "enemy hidden");
        assert!(halo_drawn(&h[1], 0b001, 9.0, 5.0), "enemy visible; other bits do not matter");
        assert!(!halo_drawn(&h[1], 0, 9.0, INF), "no inflated hit");
    }
}
