//! The steps of the frame contract, the one vocabulary of passes: the realtime renderer's plan
//! draws them in this order (`realtime::FramePlan`), the reference evaluates the same effects,
//! and the report's regions are named after what they cover.

/// A step of the frame contract (`docs/frame-contract.md`), in drawing order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pass {
    /// Step 1: visible opaque objects without halos.
    Opaque,
    /// Step 2: the objects with halos, each marking its stencil bit.
    HaloObjects,
    /// Step 3: glass, blended over everything opaque.
    Glass,
    /// Step 4: the halos themselves, the halo objects inflated, where their bit is not set.
    Halos,
    /// Step 5: the light markers, in their lights' colours.
    LightMarkers,
}

impl Pass {
    /// Every step, in drawing order.
    pub const ALL: [Pass; 5] = [Pass::Opaque, Pass::HaloObjects, Pass::Glass, Pass::Halos, Pass::LightMarkers];

    /// The step's number in the frame contract (1..=5).
    pub fn step(self) -> u32 {
        self as u32 + 1
    }

    /// The step's name: `opaque`, `halo objects`, `glass`, `halos`, `light markers`.
    pub fn name(self) -> &'static str {
        match self {
            Pass::Opaque => "opaque",
            Pass::HaloObjects => "halo objects",
            Pass::Glass => "glass",
            Pass::Halos => "halos",
            Pass::LightMarkers => "light markers",
        }
    }

    /// What one draw of the step draws, as draw labels name it: `opaque`, `halo object`,
    /// `glass`, `halo`, `light marker`.
    pub fn draw_name(self) -> &'static str {
        match self {
            Pass::Opaque => "opaque",
            Pass::HaloObjects => "halo object",
            Pass::Glass => "glass",
            Pass::Halos => "halo",
            Pass::LightMarkers => "light marker",
        }
    }

    /// What the step draws, in a sentence.
    pub fn draws(self) -> &'static str {
        match self {
            Pass::Opaque => "visible opaque objects without halos, depth-tested and written",
            Pass::HaloObjects => "objects with halos, with their material, each writing its stencil bit (an ally also where hidden)",
            Pass::Glass => "glass objects, unlit and blended src·α + dst·(1 − α), no depth write",
            Pass::Halos => "each halo object inflated along its normals in flat colour, where its stencil bit is not set",
            Pass::LightMarkers => "light markers, unlit, in their lights' diffuse colours",
        }
    }
}

impl std::fmt::Display for Pass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_numbered_in_order() {
        let steps: Vec<_> = Pass::ALL.iter().map(|p| (p.step(), p.name())).collect();
        assert_eq!(steps, [(1, "opaque"), (2, "halo objects"), (3, "glass"), (4, "halos"), (5, "light markers")]);
        assert!(Pass::ALL.windows(2).all(|w| w[0] < w[1]));
    }
}
