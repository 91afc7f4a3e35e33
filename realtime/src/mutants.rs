//! A catalogue of realistic rendering mistakes, injectable by name, to measure what the gate
//! catches (`realtime render --inject NAME`, [`crate::CaptureOptions::inject`],
//! `compare mutants`).
//!
//! Each mistake is one people make implementing this assignment or a renderer like it. It is
//! injected through the pipeline only — a bit of the `MUTANT_0..MUTANT_3` pipeline constants
//! that one branch of the shared WGSL tests (`mistake(M_*)`; `shaders/lighting.wgsl` declares
//! them), or a change of the plan's pipeline state, draw order or bound pipeline — never a
//! second copy of a shader. Several mistakes are injected at once as a set (`Mutants`). Without
//! an injection no pipeline sets the constants (their default, 0, is the contract) and the
//! plan is the contract's, so every frame is the one the contract draws.

pub use scene::mutants::{Effect, Mutant, Mutants};

use crate::state::{Blend, Compare, Cull, DrawRole, StatePlan, StencilOp, StencilPlan};

/// How a mistake reaches the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Injection {
    /// A bit of the `MUTANT_*` pipeline constants (the WGSL branch it selects).
    Constant(u32),
    /// A change of pipeline state or draw order in the frame plan.
    State,
}

/// How the realtime renderer injects the catalogue's mistakes (`scene::mutants`).
pub trait Inject {
    /// How it is injected.
    fn injection(self) -> Injection;

    /// Its bit of the `MUTANT_*` constants, for mistakes injected through them.
    fn constant(self) -> Option<u32>;
}

impl Inject for Mutant {
    fn injection(self) -> Injection {
        use Injection::{Constant, State};
        use Mutant::*;
        // The constants' values are the WGSL's `M_*` constants in shaders/lighting.wgsl: bit
        // indices into MUTANT_0..MUTANT_3.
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
            HaloThickness012 => Constant(21),
            HaloNormalUnnormalized => Constant(22),
            NNegated => Constant(25),
            NObjectSpace => Constant(26),
            LNegated => Constant(27),
            LNotNormalized => Constant(28),
            ONegated => Constant(29),
            ONotNormalized => Constant(30),
            OAlongZ => Constant(31),
            SpotAxisWorldSpace => Constant(32),
            LightPositionWorldSpace => Constant(33),
            BlinnHalfLMinusO => Constant(34),
            ReflectLNotNegated => Constant(35),
            HaloScaledNotInflated => Constant(37),
            NoLightAmbient => Constant(38),
            NoDiffuse => Constant(39),
            NoSpecular => Constant(40),
            EmissionPerLight => Constant(41),
            GlobalAmbientPerLight => Constant(42),
            DiffuseTwice => Constant(43),
            SpecularTwice => Constant(44),
            SpecularTimesNdotl => Constant(45),
            AmbientTimesNdotl => Constant(46),
            AttenuationInverseSquare => Constant(47),
            AttenuationLinear => Constant(48),
            SpotAppliedTwice => Constant(49),
            SpecularMaterialDiffuse => Constant(50),
            LightSpecularIsDiffuse => Constant(51),
            LightAmbientIsDiffuse => Constant(52),
            DiffuseMapNotOnAmbient => Constant(53),
            DiffuseMapOnAllTerms => Constant(54),
            SpecularMapOnDiffuse => Constant(55),
            SpecularMapInverted => Constant(56),
            DiffuseMapBgr => Constant(57),
            D3dLinearRamp => Constant(58),
            D3dStepAtOuterCone => Constant(59),
            D3dSmoothstepEdgesSwapped => Constant(60),
            D3dExponentGrouped => Constant(61),
            D3dExponentNoHalf => Constant(62),
            SpotCutoffInRadians => Constant(63),
            SpotOpeningHalved => Constant(64),
            OpenglConeInverted => Constant(65),
            FlatLastVertexNormal => Constant(66),
            FlatAveragedNormal => Constant(67),
            FlatNormalReversed => Constant(68),
            FlatLastVertexPosition => Constant(69),
            SpecularMapOnAmbient => Constant(70),
            DiffuseMapIgnored => Constant(71),
            DiffuseMapSrgb => Constant(78),
            LightAmbientTwice => Constant(72),
            SpotOnRunningSum => Constant(73),
            OWorldSpace => Constant(74),
            PWorldSpace => Constant(75),
            LNormalizedPerVertex => Constant(76),
            ONormalizedPerVertex => Constant(77),
            // The plan's state, draw order, or the pipeline it binds.
            EnemyDepthAlways | AllyDepthLess | OneStencilBit | HalosBeforeGlass | AllyNoWriteOnDepthFail | GlassWritesDepth | GlassCullsBack
            | GlassBlendAdditive | GlassBeforeOpaque | SpotModelsSwapped | BlinnPhongSwapped | PhongPerVertex | GouraudPerFragment | HaloStencilInverted
            | HaloStencilReference1 | HaloObjectsWriteMask0 | GlassDepthAlways | GlassCullsFront | GlassBlendPremultiplied
            | GlassBlendFactorsSwapped | GlassBlendOff | GlassBeforeHaloObjects | SpotFlagIgnoredOff | SpotFlagIgnoredOn | BlinnFlagIgnoredPhong
            | BlinnFlagIgnoredBlinn | D3dFlagIgnoredOpengl | D3dFlagIgnoredDirect3d => State,
            // The sky's pass alone: its matrix, depth test, position and lookup (`crate::sky`).
            SkyKeepsTranslation | SkyDepthLess | SkyAfterGlass | SkyFacesSwapped | SkyFlipped => State,
        }
    }

    fn constant(self) -> Option<u32> {
        match self.injection() {
            Injection::Constant(c) => Some(c),
            Injection::State => None,
        }
    }
}

/// Changes the fixed-function state `s` of a draw of role `role` as mistake `m` does (nothing
/// for a mistake that is not one of this role's state).
pub fn change_state(m: Mutant, role: DrawRole, s: &mut StatePlan) {
    use Mutant::*;
    let stencil = |s: &mut StatePlan, f: &dyn Fn(&mut StencilPlan)| {
        if let Some(st) = s.stencil.as_mut() {
            f(st)
        }
    };
    match (m, role) {
        (EnemyDepthAlways, DrawRole::Halo { ally: false, .. }) => s.depth_compare = Compare::Always,
        (AllyDepthLess, DrawRole::Halo { ally: true, .. }) => s.depth_compare = Compare::Less,
        (AllyNoWriteOnDepthFail, DrawRole::HaloObject { ally: true, .. }) => stencil(s, &|st| st.depth_fail_op = StencilOp::Keep),
        (HaloObjectsWriteMask0, DrawRole::HaloObject { .. }) => stencil(s, &|st| st.write_mask = 0),
        (HaloStencilInverted, DrawRole::Halo { .. }) => stencil(s, &|st| st.compare = Compare::NotEqual),
        (HaloStencilReference1, DrawRole::Halo { .. }) => stencil(s, &|st| st.reference = 1),
        (GlassWritesDepth, DrawRole::Glass) => s.depth_write = true,
        (GlassDepthAlways, DrawRole::Glass) => s.depth_compare = Compare::Always,
        (GlassCullsBack, DrawRole::Glass) => s.cull = Cull::Back,
        (GlassCullsFront, DrawRole::Glass) => s.cull = Cull::Front,
        (GlassBlendAdditive, DrawRole::Glass) => s.blend = Some(Blend::Additive),
        (GlassBlendPremultiplied, DrawRole::Glass) => s.blend = Some(Blend::Premultiplied),
        (GlassBlendFactorsSwapped, DrawRole::Glass) => s.blend = Some(Blend::FactorsSwapped),
        (GlassBlendOff, DrawRole::Glass) => s.blend = None,
        _ => {}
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
