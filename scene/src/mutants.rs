//! The catalogue of realistic rendering mistakes, by name: what both renderers can be asked to
//! draw instead of the contract. The realtime renderer injects them into its pipelines
//! (`realtime render --inject NAME`, `realtime::mutants`) to measure what the gate catches
//! (`compare mutants`); the reference evaluates them as alternatives of its shading and pass
//! logic (`reference::Settings::mistake`) to say which one explains a wrong frame
//! (`compare explain`).
//!
//! Each mistake is one people make implementing this assignment or a renderer like it.
//!
//! The catalogue also holds the **variants**: the choices the statement leaves open, which a
//! correct build may take either way (the original program's conventions: does the spot scale a
//! light's ambient term? the course code's `dot(D, N) ≥ 0` gate on the spot? the light markers
//! lit, as the skeleton draws them, or unlit?). The contract
//! takes one side of each (its default); a variant is the other side. Both renderers draw a
//! variant as they draw a mistake, but a variant is never a mistake: `compare mutants` does not
//! ask the gate to catch it, and `compare explain` reports a frame explained by the contract
//! and variants as a correct frame, naming its variants ([`Kind`]).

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

/// Whether an entry of the catalogue is a mistake or a variant (an open choice of the statement).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Breaks a requirement of the statement: a frame with it is wrong.
    Mistake,
    /// The other side of a choice the statement leaves open: a frame with it is correct.
    Variant,
}

macro_rules! catalogue {
    ($( $variant:ident = $name:literal, $kind:ident, $effect:ident, $breaks:literal, $models:literal; )*) => {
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

            /// A mistake, or a variant.
            pub fn kind(self) -> Kind {
                match self { $(Mutant::$variant => Kind::$kind),* }
            }

            /// The effect it breaks.
            pub fn effect(self) -> Effect {
                match self { $(Mutant::$variant => Effect::$effect),* }
            }

            /// The requirement of the assignment (E1–E22, annex B) or the contract it breaks; for
            /// a variant, what the statement leaves open.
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
    NormalizeBeforeRaster = "normalize-before-raster", Mistake, Lighting, "E19",
        "N normalized per vertex and interpolated, never renormalized per fragment (shorter normals inside triangles)";
    NoNormalMatrix = "no-normal-matrix", Mistake, Lighting, "Part 2: apply the normal matrix",
        "normals transformed by the model-view 3x3 instead of its inverse transpose (wrong under non-uniform scales)";
    SpotDirNotNegated = "spot-dir-not-negated", Mistake, Lighting, "annex B.2 (spotDir = mat3(view) * -spotDirection)",
        "the spot axis D taken as mat3(view) * spotDirection, without the minus: the cone points away from where it shines";
    D3dGated = "d3d-gated", Mistake, Lighting, "E17, annex B.2 (Direct3D)",
        "the Direct3D smoothstep evaluated only inside the inner cone (cos γ > cos δ): a hard disc, the band and the exponent lost";
    OpenglNoExponent = "opengl-no-exponent", Mistake, Lighting, "E17, annex B.2 (OpenGL cos(γ)^c)",
        "the OpenGL spot factor 1 inside the cone, the exponent c ignored";
    BlinnHalfUnnormalized = "blinn-half-unnormalized", Mistake, Lighting, "E16, annex B.1 (B = normalize(L + O))",
        "Blinn's half vector L + O used without normalizing it";
    SpecularWithoutNdotl = "specular-without-ndotl", Mistake, Lighting, "E13 (no highlight where N·L ≤ 0)",
        "highlights computed where the light is behind the surface (N·L ≤ 0)";
    NoGlobalAmbient = "no-global-ambient", Mistake, Lighting, "E20 (mat.ambient · light_model_ambient)",
        "the global ambient term mat.ambient · light_model_ambient left out";
    AmbientNotSpotted = "ambient-not-spotted", Variant, Lighting, "annex B.2 leaves open which terms the spot factor scales (\"multiplies the spot's light intensity\"); the contract scales the whole light, as OpenGL's fixed function does",
        "the spot factor applied to the light's diffuse and specular terms only, not to its ambient term (the course's example shaders)";
    MarkersLit = "markers-lit", Variant, Lighting, "the statement leaves the light markers to the skeleton, which draws them through the model's lit shader with the material's emission set to the light's diffuse colour; the contract draws them unlit in that colour",
        "the light markers drawn lit: the model's material, with the light's diffuse colour as emission and no maps, in the scene's shading model (the original's skeleton)";
    SpotFacingGate = "spot-facing-gate", Variant, Lighting, "annex B.2 does not gate the spot on the surface's orientation; the course's example code does (dot(D, N) >= 0)",
        "the spot factor set to 0 where the surface faces away from the spot's axis (dot(D, N) < 0), as the course's example code does";
    Shininess90pct = "shininess-90pct", Mistake, Lighting, "E20 (the material's shininess)",
        "the highlight exponent off by 10 % (e.g. a shininess slider mapped to the wrong range)";
    NoEmission = "no-emission", Mistake, Lighting, "E20 (the material's emission)",
        "the material's emission left out of the sum";
    WorldSpaceLights = "world-space-lights", Mistake, Lighting, "E18 (lighting in view space)",
        "light positions and spot directions used in world space while P and N are in view space (the view transform forgotten)";
    SpecularMapIgnored = "specular-map-ignored", Mistake, Maps, "E21 (the specular map on the specular term)",
        "the specular map bound but never applied";
    DiffuseMapOnSpecular = "diffuse-map-on-specular", Mistake, Maps, "E21, E22 (the diffuse map only on ambient and diffuse)",
        "the diffuse map multiplied into the specular term too";
    DiffuseMapOnEmission = "diffuse-map-on-emission", Mistake, Maps, "E21 (the diffuse map only on ambient and diffuse)",
        "the diffuse map multiplied into the emission too";
    AlphaThreshold05 = "alpha-threshold-0.5", Mistake, Maps, "Part 2: discard where alpha < 0.3",
        "the alpha discard threshold 0.5 instead of 0.3";
    NoAlphaDiscard = "no-alpha-discard", Mistake, Maps, "Part 2: discard where alpha < 0.3",
        "the alpha discard left out (holes in the diffuse map drawn)";
    FlatFirstVertexNormal = "flat-first-vertex-normal", Mistake, Interpolation, "E15 (face normal cross(v1 − v0, v2 − v0))",
        "Flat shading with the first vertex's normal instead of the face normal";
    FlatVertex0NotCentroid = "flat-vertex0-not-centroid", Mistake, Interpolation, "E15 (lit at the face's centre)",
        "Flat shading evaluated at the first vertex instead of the face's centroid";
    GouraudOneColour = "gouraud-one-colour", Mistake, Interpolation, "E14, E21 (four components sent separately)",
        "Gouraud sends one summed colour, so the fragment applies the diffuse map to emission and specular too";
    EnemyDepthAlways = "enemy-depth-always", Mistake, Halos, "E6 (an enemy's halo only where nothing hides it)",
        "the enemies' halos drawn with depth test always, like the ally's: visible through walls";
    AllyDepthLess = "ally-depth-less", Mistake, Halos, "E7 (the ally's halo visible through everything)",
        "the ally's halo drawn with depth test less, like an enemy's: hidden behind obstacles";
    OneStencilBit = "one-stencil-bit", Mistake, Halos, "E3, E5 (one stencil bit per monkey)",
        "every halo object writes and every halo reads bit 0: one monkey's silhouette suppresses another's halo";
    HaloThickness012 = "halo-thickness-0.12", Mistake, Halos, "E2 (inflation by 0.1)",
        "the halo inflated by 0.12 instead of 0.1";
    HalosBeforeGlass = "halos-before-glass", Mistake, Halos, "E11 (halos seen through the glass, drawn after it)",
        "the halos drawn before the glass, so the glass tints them";
    AllyNoWriteOnDepthFail = "ally-no-write-on-depth-fail", Mistake, Halos, "E7 (the ally's whole silhouette marked)",
        "the ally keeps the stencil on depth failure, so where it is hidden its halo fills its silhouette";
    HaloNormalUnnormalized = "halo-normal-unnormalized", Mistake, Halos, "E2 (\"n'oubliez pas de normaliser votre normale\")",
        "the halo inflated along the normal as stored, not normalized";
    GlassWritesDepth = "glass-writes-depth", Mistake, Glass, "E11 (glass writes no depth, halos show through it)",
        "the glass drawn with depth writes on: halos and markers behind it disappear";
    GlassCullsBack = "glass-culls-back", Mistake, Glass, "E12 (the wall visible from both sides)",
        "the glass drawn with back faces culled: invisible from behind";
    GlassBlendAdditive = "glass-blend-additive", Mistake, Glass, "E10 (src·α + dst·(1 − α))",
        "the glass blended additively (src·α + dst) instead of over";
    GlassBeforeOpaque = "glass-before-opaque", Mistake, Glass, "E10, E11 (glass after every opaque object)",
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
            SpotDirNotNegated | AmbientNotSpotted | SpotFacingGate => spot,
            MarkersLit => lit.is_some() && !e.light_markers.is_empty(),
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

    /// Whether it is a variant (an open choice, never a mistake).
    pub fn is_variant(self) -> bool {
        self.kind() == Kind::Variant
    }

    /// The mistakes of the catalogue (no variant), in catalogue order.
    pub fn mistakes() -> impl Iterator<Item = Mutant> {
        Mutant::ALL.iter().copied().filter(|m| !m.is_variant())
    }

    /// The variants of the catalogue, in catalogue order.
    pub fn variants() -> impl Iterator<Item = Mutant> {
        Mutant::ALL.iter().copied().filter(|m| m.is_variant())
    }

    /// The requirement and what it is, in a sentence: "E17, annex B.2 (Direct3D): the Direct3D
    /// smoothstep evaluated only inside the inner cone …" (a variant: "variant: …").
    pub fn sentence(self) -> String {
        match self.kind() {
            Kind::Mistake => format!("{}: {}", self.breaks(), self.models()),
            Kind::Variant => format!("variant: {} ({})", self.models(), self.breaks()),
        }
    }

    /// The catalogue, one line per entry (what `--inject list` prints): the mistakes, then the
    /// variants.
    pub fn list() -> String {
        let width = Mutant::ALL.iter().map(|m| m.name().len()).max().unwrap_or(0);
        let line = |m: Mutant| match m.kind() {
            Kind::Mistake => format!("{:width$}  [{}] {} — breaks {}\n", m.name(), m.effect().region(), m.models(), m.breaks()),
            Kind::Variant => format!("{:width$}  [{}] variant: {} — {}\n", m.name(), m.effect().region(), m.models(), m.breaks()),
        };
        Mutant::mistakes().chain(Mutant::variants()).map(line).collect()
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
    fn variants_are_the_statements_open_choices_and_listed_apart() {
        // original.md: the spot on the ambient term, the course code's dot(D, N) gate, and the
        // markers drawn lit are conventions a correct build may take, not mistakes.
        let variants: Vec<&str> = Mutant::variants().map(|m| m.name()).collect();
        assert_eq!(variants, ["ambient-not-spotted", "markers-lit", "spot-facing-gate"]);
        assert!(Mutant::mistakes().all(|m| !m.is_variant()) && Mutant::mistakes().count() + variants.len() == Mutant::ALL.len());
        for m in Mutant::variants() {
            assert!(m.sentence().starts_with("variant: "), "{m}: {}", m.sentence());
        }
        assert!(Mutant::D3dGated.sentence().starts_with("E17, annex B.2"), "a mistake's sentence starts with the requirement it breaks");
        // `--inject list`: every mistake, then every variant, marked.
        let list = Mutant::list();
        let first_variant = list.lines().position(|l| l.contains("variant: ")).unwrap();
        assert_eq!(first_variant, Mutant::mistakes().count());
        assert_eq!(list.lines().filter(|l| l.contains("variant: ")).count(), variants.len());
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
