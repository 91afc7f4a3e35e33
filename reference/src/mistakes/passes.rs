//! The mistakes of pass logic: depth tests, stencil bits, culling, blending and draw order, as
//! the passes read them ([`PassMistakes`]).

use scene::mutants::Mutant::*;
use scene::mutants::Mutants;

/// The mistakes of pass logic, as the passes read them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PassMistakes {
    /// Enemies' halos with depth test always (`enemy-depth-always`).
    pub enemy_halo_always: bool,
    /// The ally's halo with depth test less (`ally-depth-less`).
    pub ally_halo_less: bool,
    /// The ally's halo object keeps the stencil on depth failure (`ally-no-write-on-depth-fail`).
    pub ally_keeps_on_depth_fail: bool,
    /// Every halo object and halo on bit 0 (`one-stencil-bit`).
    pub one_stencil_bit: bool,
    /// Halos drawn before the glass (`halos-before-glass`).
    pub halos_before_glass: bool,
    /// Glass writes depth (`glass-writes-depth`).
    pub glass_writes_depth: bool,
    /// Glass back faces culled (`glass-culls-back`).
    pub glass_culls_back: bool,
    /// Glass drawn before the opaque objects (`glass-before-opaque`).
    pub glass_first: bool,
    /// Glass drawn between the plain objects and the halo objects (`glass-before-halo-objects`).
    pub glass_before_halo_objects: bool,
    /// Glass with depth test always (`glass-depth-always`).
    pub glass_depth_always: bool,
    /// How the glass blends (`scene::mutants::Mutants::glass_blend`).
    pub glass_blend: scene::mutants::GlassBlend,
    /// Halos drawn where their bit is set (`halo-stencil-inverted`).
    pub halo_stencil_inverted: bool,
    /// Halos compare with reference 1 (`halo-stencil-reference-1`).
    pub halo_reference_one: bool,
    /// Halo objects write no stencil (`halo-objects-write-mask-0`).
    pub objects_write_nothing: bool,
}

impl Default for PassMistakes {
    /// The contract's pass logic.
    fn default() -> Self {
        PassMistakes::of(Mutants::NONE)
    }
}

impl PassMistakes {
    /// The pass logic the mistakes `m` change.
    pub fn of(m: Mutants) -> Self {
        PassMistakes {
            enemy_halo_always: m.has(EnemyDepthAlways),
            ally_halo_less: m.has(AllyDepthLess),
            ally_keeps_on_depth_fail: m.has(AllyNoWriteOnDepthFail),
            one_stencil_bit: m.has(OneStencilBit),
            halos_before_glass: m.has(HalosBeforeGlass),
            glass_writes_depth: m.has(GlassWritesDepth),
            glass_culls_back: m.has(GlassCullsBack),
            glass_first: m.has(GlassBeforeOpaque),
            glass_before_halo_objects: m.has(GlassBeforeHaloObjects),
            glass_depth_always: m.has(GlassDepthAlways),
            glass_blend: m.glass_blend(),
            halo_stencil_inverted: m.has(HaloStencilInverted),
            halo_reference_one: m.has(HaloStencilReference1),
            objects_write_nothing: m.has(HaloObjectsWriteMask0),
        }
    }

    /// The stencil bit a halo object or halo of bit `bit` uses.
    pub fn bit(&self, bit: u32) -> u32 {
        if self.one_stencil_bit {
            0
        } else {
            bit
        }
    }

    /// Whether a halo (`ally` or enemy) is depth-tested against the passes-1–2 depth.
    pub fn halo_depth_tested(&self, ally: bool) -> bool {
        if ally {
            self.ally_halo_less
        } else {
            !self.enemy_halo_always
        }
    }

    /// Whether a halo object sets its bit where it is hidden (replace on depth failure).
    pub fn marks_hidden(&self, ally: bool) -> bool {
        ally && !self.ally_keeps_on_depth_fail && !self.objects_write_nothing
    }

    /// Whether a halo object sets its bit where it is drawn (replace where both tests pass).
    pub fn marks_drawn(&self) -> bool {
        !self.objects_write_nothing
    }

    /// Whether a halo of stencil bit `bit` passes its stencil test on the stencil `bits`: the
    /// contract's `(bits & 1 << bit) == (0 & 1 << bit)`, the reference 1, or not-equal.
    pub fn halo_stencil_passes(&self, bits: u8, bit: u32) -> bool {
        let mask = 1u32 << bit;
        let reference = if self.halo_reference_one { 1 } else { 0 };
        ((bits as u32 & mask) == (reference & mask)) != self.halo_stencil_inverted
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::mutants::Mutant;

    fn one(m: Mutant) -> Mutants {
        Mutants::from(m)
    }

    #[test]
    fn pass_logic() {
        let none = PassMistakes::of(Mutants::NONE);
        assert_eq!(none, PassMistakes::default());
        assert!(none.halo_depth_tested(false) && !none.halo_depth_tested(true) && none.marks_hidden(true) && !none.marks_hidden(false));
        assert_eq!(none.bit(3), 3);
        assert!(!PassMistakes::of(one(Mutant::EnemyDepthAlways)).halo_depth_tested(false));
        assert!(PassMistakes::of(one(Mutant::AllyDepthLess)).halo_depth_tested(true));
        assert!(!PassMistakes::of(one(Mutant::AllyNoWriteOnDepthFail)).marks_hidden(true));
        assert_eq!(PassMistakes::of(one(Mutant::OneStencilBit)).bit(3), 0);
        let both = PassMistakes::of(Mutants::of(&[Mutant::GlassWritesDepth, Mutant::GlassBlendAdditive]));
        assert!(both.glass_writes_depth && both.glass_blend == scene::mutants::GlassBlend::Additive && !both.glass_first);
    }
}
