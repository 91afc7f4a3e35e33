//! The catalogue of realistic rendering mistakes, by name: what both renderers can be asked to
//! draw instead of the contract. The realtime renderer injects them into its pipelines
//! (`realtime render --inject NAME`, `realtime::mutants`) to measure what the gate catches
//! (`compare mutants`); the reference evaluates them as alternatives of its shading and pass
//! logic (`reference::Settings::mistake`) to say which one explains a wrong frame
//! (`compare explain`).
//!
//! Each mistake is one people make implementing this assignment or a renderer like it.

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
    /// the pass that draws them (`halos`, `glass`; [`crate::Pass::name`]).
    pub fn region(self) -> &'static str {
        match self {
            Effect::Lighting | Effect::Maps | Effect::Interpolation => "lit",
            Effect::Halos => crate::Pass::Halos.name(),
            Effect::Glass => crate::Pass::Glass.name(),
        }
    }
}

macro_rules! catalogue {
    ($( $variant:ident = $name:literal, $effect:ident, $breaks:literal, $models:literal; )*) => {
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

catalogue! {
    NormalizeBeforeRaster = "normalize-before-raster", Lighting, "E19",
        "N normalized per vertex and interpolated, never renormalized per fragment (shorter normals inside triangles)";
    NoNormalMatrix = "no-normal-matrix", Lighting, "Part 2: apply the normal matrix",
        "normals transformed by the model-view 3x3 instead of its inverse transpose (wrong under non-uniform scales)";
    SpotDirNotNegated = "spot-dir-not-negated", Lighting, "annex B.2 (spotDir = mat3(view) * -spotDirection)",
        "the spot axis D taken as mat3(view) * spotDirection, without the minus: the cone points away from where it shines";
    D3dGated = "d3d-gated", Lighting, "E17, annex B.2 (Direct3D)",
        "the Direct3D smoothstep evaluated only inside the inner cone (cos γ > cos δ): a hard disc, the band and the exponent lost";
    OpenglNoExponent = "opengl-no-exponent", Lighting, "E17, annex B.2 (OpenGL cos(γ)^c)",
        "the OpenGL spot factor 1 inside the cone, the exponent c ignored";
    BlinnHalfUnnormalized = "blinn-half-unnormalized", Lighting, "E16, annex B.1 (B = normalize(L + O))",
        "Blinn's half vector L + O used without normalizing it";
    SpecularWithoutNdotl = "specular-without-ndotl", Lighting, "E13 (no highlight where N·L ≤ 0)",
        "highlights computed where the light is behind the surface (N·L ≤ 0)";
    NoGlobalAmbient = "no-global-ambient", Lighting, "E20 (mat.ambient · light_model_ambient)",
        "the global ambient term mat.ambient · light_model_ambient left out";
    AmbientNotSpotted = "ambient-not-spotted", Lighting, "E17 (the spot scales the whole light)",
        "the spot factor applied to the diffuse and specular terms but not to the light's ambient term";
    Shininess90pct = "shininess-90pct", Lighting, "E20 (the material's shininess)",
        "the highlight exponent off by 10 % (e.g. a shininess slider mapped to the wrong range)";
    NoEmission = "no-emission", Lighting, "E20 (the material's emission)",
        "the material's emission left out of the sum";
    WorldSpaceLights = "world-space-lights", Lighting, "E18 (lighting in view space)",
        "light positions and spot directions used in world space while P and N are in view space (the view transform forgotten)";
    SpecularMapIgnored = "specular-map-ignored", Maps, "E21 (the specular map on the specular term)",
        "the specular map bound but never applied";
    DiffuseMapOnSpecular = "diffuse-map-on-specular", Maps, "E21, E22 (the diffuse map only on ambient and diffuse)",
        "the diffuse map multiplied into the specular term too";
    DiffuseMapOnEmission = "diffuse-map-on-emission", Maps, "E21 (the diffuse map only on ambient and diffuse)",
        "the diffuse map multiplied into the emission too";
    AlphaThreshold05 = "alpha-threshold-0.5", Maps, "Part 2: discard where alpha < 0.3",
        "the alpha discard threshold 0.5 instead of 0.3";
    NoAlphaDiscard = "no-alpha-discard", Maps, "Part 2: discard where alpha < 0.3",
        "the alpha discard left out (holes in the diffuse map drawn)";
    FlatFirstVertexNormal = "flat-first-vertex-normal", Interpolation, "E15 (face normal cross(v1 − v0, v2 − v0))",
        "Flat shading with the first vertex's normal instead of the face normal";
    FlatVertex0NotCentroid = "flat-vertex0-not-centroid", Interpolation, "E15 (lit at the face's centre)",
        "Flat shading evaluated at the first vertex instead of the face's centroid";
    GouraudOneColour = "gouraud-one-colour", Interpolation, "E14, E21 (four components sent separately)",
        "Gouraud sends one summed colour, so the fragment applies the diffuse map to emission and specular too";
    EnemyDepthAlways = "enemy-depth-always", Halos, "E6 (an enemy's halo only where nothing hides it)",
        "the enemies' halos drawn with depth test always, like the ally's: visible through walls";
    AllyDepthLess = "ally-depth-less", Halos, "E7 (the ally's halo visible through everything)",
        "the ally's halo drawn with depth test less, like an enemy's: hidden behind obstacles";
    OneStencilBit = "one-stencil-bit", Halos, "E3, E5 (one stencil bit per monkey)",
        "every halo object writes and every halo reads bit 0: one monkey's silhouette suppresses another's halo";
    HaloThickness012 = "halo-thickness-0.12", Halos, "E2 (inflation by 0.1)",
        "the halo inflated by 0.12 instead of 0.1";
    HalosBeforeGlass = "halos-before-glass", Halos, "E11 (halos seen through the glass, drawn after it)",
        "the halos drawn before the glass, so the glass tints them";
    AllyNoWriteOnDepthFail = "ally-no-write-on-depth-fail", Halos, "E7 (the ally's whole silhouette marked)",
        "the ally keeps the stencil on depth failure, so where it is hidden its halo fills its silhouette";
    HaloNormalUnnormalized = "halo-normal-unnormalized", Halos, "E2 (\"n'oubliez pas de normaliser votre normale\")",
        "the halo inflated along the normal as stored, not normalized";
    GlassWritesDepth = "glass-writes-depth", Glass, "E11 (glass writes no depth, halos show through it)",
        "the glass drawn with depth writes on: halos and markers behind it disappear";
    GlassCullsBack = "glass-culls-back", Glass, "E12 (the wall visible from both sides)",
        "the glass drawn with back faces culled: invisible from behind";
    GlassBlendAdditive = "glass-blend-additive", Glass, "E10 (src·α + dst·(1 − α))",
        "the glass blended additively (src·α + dst) instead of over";
    GlassBeforeOpaque = "glass-before-opaque", Glass, "E10, E11 (glass after every opaque object)",
        "the glass drawn before the opaque objects, which then overwrite it (it writes no depth)";
}

impl Mutant {
    /// The mistake called `name`.
    pub fn by_name(name: &str) -> Option<Mutant> {
        Mutant::ALL.iter().copied().find(|m| m.name() == name)
    }

    /// The mistake called `name`, or an error that lists the catalogue's names (a clap value
    /// parser).
    pub fn parse(name: &str) -> Result<Mutant, UnknownMutant> {
        Mutant::by_name(name).ok_or_else(|| UnknownMutant(name.to_owned()))
    }

    /// Whether this mistake can change a frame of `scene` as it stands (its overrides
    /// applied): only the effects the scene calls for are simulated, so a mistake of glass is
    /// never tried on a scene without glass, nor Flat's on a Phong frame.
    pub fn applies_to(self, scene: &crate::Scene) -> bool {
        use crate::{Shading, SpotModel};
        use Mutant::*;
        let e = crate::Effects::of(scene);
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

/// A set of the catalogue's mistakes (what a renderer is asked to make together; empty: the
/// contract).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Mutants(u64);

impl Mutants {
    /// No mistake: the contract.
    pub const NONE: Mutants = Mutants(0);

    /// The set of `mistakes`.
    pub fn of(mistakes: &[Mutant]) -> Mutants {
        mistakes.iter().fold(Mutants::NONE, |s, &m| s.with(m))
    }

    /// This set and `m`.
    pub const fn with(self, m: Mutant) -> Mutants {
        Mutants(self.0 | 1 << m as u64)
    }

    /// Whether `m` is in the set.
    pub const fn has(self, m: Mutant) -> bool {
        self.0 & (1 << m as u64) != 0
    }

    /// Whether the two sets share a mistake.
    pub const fn intersects(self, other: Mutants) -> bool {
        self.0 & other.0 != 0
    }

    /// Whether the set is empty (the contract).
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The mistakes of the set, in catalogue order.
    pub fn iter(self) -> impl Iterator<Item = Mutant> {
        Mutant::ALL.iter().copied().filter(move |&m| self.has(m))
    }
}

impl From<Mutant> for Mutants {
    fn from(m: Mutant) -> Mutants {
        Mutants::NONE.with(m)
    }
}

impl fmt::Display for Mutants {
    /// The names joined by `+`, or `contract` for the empty set.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return f.write_str("contract");
        }
        let names: Vec<&str> = self.iter().map(|m| m.name()).collect();
        f.write_str(&names.join("+"))
    }
}

/// A name that is not in the catalogue (the name as given).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no mistake {0:?} in the catalogue; one of: {names}", names = Mutant::ALL.iter().map(|m| m.name()).collect::<Vec<_>>().join(", "))]
pub struct UnknownMutant(pub String);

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
    fn catalogue_names_are_unique_and_found() {
        assert!(Mutant::ALL.len() >= 24, "at least 24 mistakes");
        let mut names: Vec<_> = Mutant::ALL.iter().map(|m| m.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Mutant::ALL.len(), "unique names");
        for m in Mutant::ALL {
            assert_eq!(Mutant::by_name(m.name()), Some(*m));
        }
        assert_eq!(Mutant::by_name("nope"), None);
        assert!(Mutant::parse("nope").unwrap_err().to_string().contains("no-emission"), "the error lists the names");
    }

    #[test]
    fn sets_hold_what_they_are_given() {
        assert!(Mutant::ALL.len() <= 64, "a set is a 64-bit mask");
        let s = Mutants::of(&[Mutant::NoEmission, Mutant::GlassCullsBack]);
        assert!(s.has(Mutant::NoEmission) && s.has(Mutant::GlassCullsBack) && !s.has(Mutant::D3dGated));
        assert_eq!(s.iter().collect::<Vec<_>>(), [Mutant::NoEmission, Mutant::GlassCullsBack]);
        assert_eq!(s.to_string(), "no-emission+glass-culls-back");
        assert_eq!(Mutants::NONE.to_string(), "contract");
        assert!(s.intersects(Mutants::from(Mutant::NoEmission)) && !s.intersects(Mutants::from(Mutant::D3dGated)));
        for &m in Mutant::ALL {
            assert_eq!(Mutants::from(m).iter().collect::<Vec<_>>(), [m], "{m}");
        }
    }
}
