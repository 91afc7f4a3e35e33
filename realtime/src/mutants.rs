//! A catalogue of realistic rendering mistakes, injectable by name, to measure what the gate
//! catches (`realtime render --inject NAME`, [`crate::CaptureOptions::inject`],
//! `compare mutants`).
//!
//! Each mistake is one people make implementing this assignment or a renderer like it. It is
//! injected through the pipeline only — a value of the `MUTANT` pipeline constant that one
//! branch of the shared WGSL tests (`shaders/lighting.wgsl` declares it), or a change of the
//! plan's pipeline state or draw order — never a second copy of a shader. Without an injection
//! no pipeline sets `MUTANT` (its default, 0, is the contract) and the plan is the contract's,
//! so every frame is the one the contract draws.

pub use scene::mutants::{Effect, Mutant};

/// How a mistake reaches the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Injection {
    /// A value of the `MUTANT` pipeline constant (the WGSL branch it selects).
    Constant(u32),
    /// A change of pipeline state or draw order in the frame plan.
    State,
}

/// How the realtime renderer injects the catalogue's mistakes (`scene::mutants`).
pub trait Inject {
    /// How it is injected.
    fn injection(self) -> Injection;

    /// The `MUTANT` constant's value, for mistakes injected through it.
    fn constant(self) -> Option<u32>;
}

impl Inject for Mutant {
    fn injection(self) -> Injection {
        use Injection::{Constant, State};
        use Mutant::*;
        // The constants' values are the WGSL's `M_*` constants in shaders/lighting.wgsl.
        match self {
            NormalizeBeforeRaster => Constant(1),
            NoNormalMatrix => Constant(2),
            SpotDirNotNegated => Constant(3),
            D3dGated => Constant(4),
            OpenglNoExponent => Constant(5),
            BlinnHalfUnnormalized => Constant(6),
            SpecularWithoutNdotl => Constant(7),
            NoGlobalAmbient => Constant(8),
            AmbientNotSpotted => Constant(9),
            SpotFacingGate => Constant(23),
            MarkersLit => Constant(24),
            Shininess90pct => Constant(10),
            NoEmission => Constant(11),
            WorldSpaceLights => Constant(12),
            SpecularMapIgnored => Constant(13),
            DiffuseMapOnSpecular => Constant(14),
            DiffuseMapOnEmission => Constant(15),
            AlphaThreshold05 => Constant(16),
            NoAlphaDiscard => Constant(17),
            FlatFirstVertexNormal => Constant(18),
            FlatVertex0NotCentroid => Constant(19),
            GouraudOneColour => Constant(20),
            EnemyDepthAlways => State,
            AllyDepthLess => State,
            OneStencilBit => State,
            HaloThickness012 => Constant(21),
            HalosBeforeGlass => State,
            AllyNoWriteOnDepthFail => State,
            HaloNormalUnnormalized => Constant(22),
            GlassWritesDepth => State,
            GlassCullsBack => State,
            GlassBlendAdditive => State,
            GlassBeforeOpaque => State,
        }
    }

    fn constant(self) -> Option<u32> {
        match self.injection() {
            Injection::Constant(c) => Some(c),
            Injection::State => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_are_unique_and_not_the_contract() {
        let mut codes: Vec<_> = Mutant::ALL.iter().filter_map(|m| m.constant()).collect();
        let n = codes.len();
        assert!(n >= 20, "most mistakes are WGSL branches");
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), n, "unique constants");
        assert!(!codes.contains(&0), "0 is the contract");
    }

    #[test]
    fn wgsl_declares_every_constant_the_catalogue_uses() {
        let wgsl = include_str!("shaders/lighting.wgsl");
        for m in Mutant::ALL {
            if let Some(c) = m.constant() {
                let ident = format!("M_{}", m.name().to_ascii_uppercase().replace(['-', '.'], "_"));
                assert!(wgsl.contains(&format!("const {ident}: u32 = {c}u;")), "lighting.wgsl declares {ident} = {c}");
            }
        }
    }
}
