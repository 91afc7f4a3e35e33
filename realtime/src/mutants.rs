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

use serde::Serialize;
use std::fmt;

/// The effect a mistake breaks, and so the report region where it should show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// The lighting equation (lit pixels).
    Lighting,
    /// The diffuse and specular maps (lit pixels).
    Maps,
    /// Flat or Gouraud shading (lit pixels).
    Interpolation,
    /// Stencil halos (halo pixels and masks).
    Halos,
    /// Glass blending (glass pixels).
    Glass,
}

impl Effect {
    /// The report region (`compare`'s region names) where this effect's pixels are: `lit`, or
    /// the pass that draws them (`halos`, `glass`; [`scene::Pass::name`]).
    pub fn region(self) -> &'static str {
        match self {
            Effect::Lighting | Effect::Maps | Effect::Interpolation => "lit",
            Effect::Halos => scene::Pass::Halos.name(),
            Effect::Glass => scene::Pass::Glass.name(),
        }
    }
}

/// How a mistake reaches the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Injection {
    /// A value of the `MUTANT` pipeline constant (the WGSL branch it selects).
    Constant(u32),
    /// A change of pipeline state or draw order in the frame plan.
    State,
}

macro_rules! catalogue {
    ($( $variant:ident = $name:literal, $inj:expr, $effect:ident, $breaks:literal, $models:literal; )*) => {
        /// One mistake of the catalogue.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Mutant {
            $(
                #[doc = $models]
                $variant,
            )*
        }

        impl Mutant {
            /// Every mistake, in catalogue order.
            pub const ALL: &'static [Mutant] = &[$(Mutant::$variant),*];

            /// Its name (`--inject NAME`).
            pub fn name(self) -> &'static str {
                match self { $(Mutant::$variant => $name),* }
            }

            /// How it is injected.
            pub fn injection(self) -> Injection {
                match self { $(Mutant::$variant => $inj),* }
            }

            /// The effect it breaks.
            pub fn effect(self) -> Effect {
                match self { $(Mutant::$variant => Effect::$effect),* }
            }

            /// The requirement of the assignment (E1–E22, annex B) or the contract it breaks.
            pub fn breaks(self) -> &'static str {
                match self { $(Mutant::$variant => $breaks),* }
            }

            /// What the mistake is, as someone would make it.
            pub fn models(self) -> &'static str {
                match self { $(Mutant::$variant => $models),* }
            }
        }
    };
}

use Injection::{Constant, State};

// The constants' values are the WGSL's `M_*` constants in shaders/lighting.wgsl.
catalogue! {
    NormalizeBeforeRaster = "normalize-before-raster", Constant(1), Lighting, "E19",
        "N normalized per vertex and interpolated, never renormalized per fragment (shorter normals inside triangles)";
    NoNormalMatrix = "no-normal-matrix", Constant(2), Lighting, "Part 2: apply the normal matrix",
        "normals transformed by the model-view 3x3 instead of its inverse transpose (wrong under non-uniform scales)";
    SpotDirNotNegated = "spot-dir-not-negated", Constant(3), Lighting, "annex B.2 (spotDir = mat3(view) * -spotDirection)",
        "the spot axis D taken as mat3(view) * spotDirection, without the minus: the cone points away from where it shines";
    D3dGated = "d3d-gated", Constant(4), Lighting, "E17, annex B.2 (Direct3D)",
        "the Direct3D smoothstep evaluated only inside the inner cone (cos γ > cos δ): a hard disc, the band and the exponent lost";
    OpenglNoExponent = "opengl-no-exponent", Constant(5), Lighting, "E17, annex B.2 (OpenGL cos(γ)^c)",
        "the OpenGL spot factor 1 inside the cone, the exponent c ignored";
    BlinnHalfUnnormalized = "blinn-half-unnormalized", Constant(6), Lighting, "E16, annex B.1 (B = normalize(L + O))",
        "Blinn's half vector L + O used without normalizing it";
    SpecularWithoutNdotl = "specular-without-ndotl", Constant(7), Lighting, "E13 (no highlight where N·L ≤ 0)",
        "highlights computed where the light is behind the surface (N·L ≤ 0)";
    NoGlobalAmbient = "no-global-ambient", Constant(8), Lighting, "E20 (mat.ambient · light_model_ambient)",
        "the global ambient term mat.ambient · light_model_ambient left out";
    AmbientNotSpotted = "ambient-not-spotted", Constant(9), Lighting, "E17 (the spot scales the whole light)",
        "the spot factor applied to the diffuse and specular terms but not to the light's ambient term";
    Shininess90pct = "shininess-90pct", Constant(10), Lighting, "E20 (the material's shininess)",
        "the highlight exponent off by 10 % (e.g. a shininess slider mapped to the wrong range)";
    NoEmission = "no-emission", Constant(11), Lighting, "E20 (the material's emission)",
        "the material's emission left out of the sum";
    WorldSpaceLights = "world-space-lights", Constant(12), Lighting, "E18 (lighting in view space)",
        "light positions and spot directions used in world space while P and N are in view space (the view transform forgotten)";
    SpecularMapIgnored = "specular-map-ignored", Constant(13), Maps, "E21 (the specular map on the specular term)",
        "the specular map bound but never applied";
    DiffuseMapOnSpecular = "diffuse-map-on-specular", Constant(14), Maps, "E21, E22 (the diffuse map only on ambient and diffuse)",
        "the diffuse map multiplied into the specular term too";
    DiffuseMapOnEmission = "diffuse-map-on-emission", Constant(15), Maps, "E21 (the diffuse map only on ambient and diffuse)",
        "the diffuse map multiplied into the emission too";
    AlphaThreshold05 = "alpha-threshold-0.5", Constant(16), Maps, "Part 2: discard where alpha < 0.3",
        "the alpha discard threshold 0.5 instead of 0.3";
    NoAlphaDiscard = "no-alpha-discard", Constant(17), Maps, "Part 2: discard where alpha < 0.3",
        "the alpha discard left out (holes in the diffuse map drawn)";
    FlatFirstVertexNormal = "flat-first-vertex-normal", Constant(18), Interpolation, "E15 (face normal cross(v1 − v0, v2 − v0))",
        "Flat shading with the first vertex's normal instead of the face normal";
    FlatVertex0NotCentroid = "flat-vertex0-not-centroid", Constant(19), Interpolation, "E15 (lit at the face's centre)",
        "Flat shading evaluated at the first vertex instead of the face's centroid";
    GouraudOneColour = "gouraud-one-colour", Constant(20), Interpolation, "E14, E21 (four components sent separately)",
        "Gouraud sends one summed colour, so the fragment applies the diffuse map to emission and specular too";
    EnemyDepthAlways = "enemy-depth-always", State, Halos, "E6 (an enemy's halo only where nothing hides it)",
        "the enemies' halos drawn with depth test always, like the ally's: visible through walls";
    AllyDepthLess = "ally-depth-less", State, Halos, "E7 (the ally's halo visible through everything)",
        "the ally's halo drawn with depth test less, like an enemy's: hidden behind obstacles";
    OneStencilBit = "one-stencil-bit", State, Halos, "E3, E5 (one stencil bit per monkey)",
        "every halo object writes and every halo reads bit 0: one monkey's silhouette suppresses another's halo";
    HaloThickness012 = "halo-thickness-0.12", Constant(21), Halos, "E2 (inflation by 0.1)",
        "the halo inflated by 0.12 instead of 0.1";
    HalosBeforeGlass = "halos-before-glass", State, Halos, "E11 (halos seen through the glass, drawn after it)",
        "the halos drawn before the glass, so the glass tints them";
    AllyNoWriteOnDepthFail = "ally-no-write-on-depth-fail", State, Halos, "E7 (the ally's whole silhouette marked)",
        "the ally keeps the stencil on depth failure, so where it is hidden its halo fills its silhouette";
    HaloNormalUnnormalized = "halo-normal-unnormalized", Constant(22), Halos, "E2 (\"n'oubliez pas de normaliser votre normale\")",
        "the halo inflated along the normal as stored, not normalized";
    GlassWritesDepth = "glass-writes-depth", State, Glass, "E11 (glass writes no depth, halos show through it)",
        "the glass drawn with depth writes on: halos and markers behind it disappear";
    GlassCullsBack = "glass-culls-back", State, Glass, "E12 (the wall visible from both sides)",
        "the glass drawn with back faces culled: invisible from behind";
    GlassBlendAdditive = "glass-blend-additive", State, Glass, "E10 (src·α + dst·(1 − α))",
        "the glass blended additively (src·α + dst) instead of over";
    GlassBeforeOpaque = "glass-before-opaque", State, Glass, "E10, E11 (glass after every opaque object)",
        "the glass drawn before the opaque objects, which then overwrite it (it writes no depth)";
}

impl Mutant {
    /// The mistake called `name`.
    pub fn by_name(name: &str) -> Option<Mutant> {
        Mutant::ALL.iter().copied().find(|m| m.name() == name)
    }

    /// The `MUTANT` constant's value, for mistakes injected through it.
    pub fn constant(self) -> Option<u32> {
        match self.injection() {
            Injection::Constant(c) => Some(c),
            Injection::State => None,
        }
    }

    /// Whether this mistake can change a frame of `scene` as it stands (its overrides
    /// applied): only the effects the scene calls for are simulated, so a mistake of glass is
    /// never tried on a scene without glass, nor Flat's on a Phong frame.
    pub fn applies_to(self, scene: &scene::Scene) -> bool {
        use scene::{Shading, SpotModel};
        use Mutant::*;
        let e = scene::Effects::of(scene);
        let lit = e.lighting;
        let spot = lit.is_some_and(|l| l.spot != SpotModel::Off);
        let emission = scene.lighting.as_ref().is_some_and(|l| l.material.emission.iter().any(|&c| c > 0.0));
        match self {
            NormalizeBeforeRaster => lit.is_some_and(|l| l.shading == Shading::Phong),
            // Flat lights a face with the normal of its positions, not the normal matrix's.
            NoNormalMatrix => lit.is_some_and(|l| l.shading != Shading::Flat),
            SpecularWithoutNdotl | NoGlobalAmbient | Shininess90pct | WorldSpaceLights => lit.is_some(),
            SpotDirNotNegated | AmbientNotSpotted => spot,
            D3dGated => lit.is_some_and(|l| l.spot == SpotModel::Direct3D),
            OpenglNoExponent => lit.is_some_and(|l| l.spot == SpotModel::OpenGl),
            BlinnHalfUnnormalized => lit.is_some_and(|l| l.blinn),
            NoEmission => lit.is_some() && emission,
            SpecularMapIgnored => lit.is_some() && e.specular_maps,
            DiffuseMapOnSpecular => lit.is_some() && e.diffuse_maps,
            DiffuseMapOnEmission => lit.is_some() && e.diffuse_maps && emission,
            AlphaThreshold05 | NoAlphaDiscard => (lit.is_some() && e.diffuse_maps) || e.unlit_textures,
            FlatFirstVertexNormal | FlatVertex0NotCentroid => lit.is_some_and(|l| l.shading == Shading::Flat),
            GouraudOneColour => lit.is_some_and(|l| l.shading == Shading::Gouraud),
            EnemyDepthAlways => e.halos.iter().any(|h| !h.ally),
            AllyDepthLess | AllyNoWriteOnDepthFail => e.halos.iter().any(|h| h.ally),
            OneStencilBit => e.halos.len() > 1,
            HaloThickness012 | HaloNormalUnnormalized => !e.halos.is_empty(),
            HalosBeforeGlass => !e.halos.is_empty() && !e.glass.is_empty(),
            GlassWritesDepth | GlassCullsBack | GlassBlendAdditive | GlassBeforeOpaque => !e.glass.is_empty(),
        }
    }

    /// The catalogue, one line per mistake (what `--inject list` prints).
    pub fn list() -> String {
        let width = Mutant::ALL.iter().map(|m| m.name().len()).max().unwrap_or(0);
        Mutant::ALL
            .iter()
            .map(|m| format!("{:width$}  [{}] {} — breaks {}\n", m.name(), m.effect().region(), m.models(), m.breaks()))
            .collect()
    }
}

impl fmt::Display for Mutant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Mutant {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalogue_names_and_constants_are_unique() {
        assert!(Mutant::ALL.len() >= 24, "at least 24 mistakes");
        let mut names: Vec<_> = Mutant::ALL.iter().map(|m| m.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Mutant::ALL.len(), "unique names");
        let mut codes: Vec<_> = Mutant::ALL.iter().filter_map(|m| m.constant()).collect();
        let n = codes.len();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), n, "unique constants");
        assert!(!codes.contains(&0), "0 is the contract");
        for m in Mutant::ALL {
            assert_eq!(Mutant::by_name(m.name()), Some(*m));
        }
        assert_eq!(Mutant::by_name("nope"), None);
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
