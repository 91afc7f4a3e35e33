//! Passes 2 and 4, the stencil halos: which stencil bits the halo objects leave, and where each
//! halo is drawn.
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

use scene::HaloEffect;

/// The stencil after pass 2 at one sample: `t_pass1` is the nearest pass-1 hit (∞ for none),
/// `t_halo[k]` the nearest front-facing hit of halo object `k` (∞ for none).
pub fn stencil_bits(halos: &[HaloEffect], t_pass1: f64, t_halo: &[f64]) -> u8 {
    let mut bits = 0u8;
    let mut depth = t_pass1;
    for (h, &t) in halos.iter().zip(t_halo) {
        if t.is_finite() {
            if h.see_through || t < depth {
                bits |= 1 << h.bit;
            }
            depth = depth.min(t);
        }
    }
    bits
}

/// Whether halo `halo` is drawn at a sample with stencil `bits`, passes-1–2 depth `depth`
/// (∞ for none) and nearest front-facing inflated-mesh hit `t_inflated` (∞ for none).
pub fn halo_drawn(halo: &HaloEffect, bits: u8, depth: f64, t_inflated: f64) -> bool {
    bits & (1 << halo.bit) == 0 && t_inflated.is_finite() && (halo.see_through || t_inflated < depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    fn halos() -> Vec<HaloEffect> {
        vec![
            HaloEffect { object: 3, bit: 0, see_through: true },
            HaloEffect { object: 4, bit: 1, see_through: false },
            HaloEffect { object: 5, bit: 2, see_through: false },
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
