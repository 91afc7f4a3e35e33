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
use crate::Shading;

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
    /// The cube-map sky (the background: interior pixels).
    Sky,
}

impl Effect {
    /// The report region (`compare`'s region names) where this effect's pixels are: `lit`, or
    /// the pass that draws them (`halos`, `glass`; [`crate::Pass::name`]).
    pub fn region(self) -> &'static str {
        match self {
            Effect::Lighting | Effect::Maps | Effect::Interpolation => "lit",
            Effect::Halos => crate::Pass::Halos.name(),
            Effect::Glass => crate::Pass::Glass.name(),
            // Where only the sky shows (compare's `sky` region).
            Effect::Sky => "sky",
        }
    }
}

/// The part of the statement's structure a mistake comes from: the catalogue is derived family
/// by family (docs/mutants.md, "Families").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// A vector of the equation (P, N, L, O, D, B, R, the halo's inflation) in the wrong
    /// space, with the wrong sign, or not normalized.
    Vectors,
    /// A term of the sum (emission, global ambient, each light's ambient, diffuse, specular)
    /// left out, counted twice, or scaled by a factor meant for another.
    Terms,
    /// A map on the wrong terms or read from the wrong channels; the alpha test.
    Maps,
    /// A formula of annex B replaced by a usual confusion (smoothstep, the exponents, degrees,
    /// the models' flags).
    Formulas,
    /// What each shading model interpolates (per face, per vertex, which vertex).
    Interpolation,
    /// A pass's depth, stencil, blend, cull or order state.
    Passes,
}

impl Family {
    /// Every family, in the order docs/mutants.md lists them.
    pub const ALL: [Family; 6] = [Family::Vectors, Family::Terms, Family::Maps, Family::Formulas, Family::Interpolation, Family::Passes];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Family::Vectors => "vectors",
            Family::Terms => "terms",
            Family::Maps => "maps",
            Family::Formulas => "formulas",
            Family::Interpolation => "interpolation",
            Family::Passes => "passes",
        }
    }
}

/// The part of a build an entry of the catalogue lives in: which shader (or which passes) a
/// student would have to fix. The lighting equation is written once per shading model in the
/// course's skeleton (Phong's fragment shader, Gouraud's vertex shader, Flat's geometry
/// shader), so an [`Stage::Equation`] entry may sit in one copy or in all three: `compare grade`
/// tells which from the frames of each model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The lighting equation and its maps, in whichever shading model's shader computes it.
    Equation,
    /// What only Phong's shaders do (the normal renormalized per fragment, lighting per
    /// fragment).
    Phong,
    /// What only Gouraud's shaders do (the components sent per vertex).
    Gouraud,
    /// What only Flat's geometry shader does (the face's normal and point).
    Flat,
    /// The stencil scene's passes: halos, stencil, glass.
    Passes,
    /// The skybox's shader, texture and state.
    Sky,
}

impl Stage {
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Equation => "the lighting equation (every shading model's shader)",
            Stage::Phong => "Phong's shaders",
            Stage::Gouraud => "Gouraud's shaders",
            Stage::Flat => "Flat's geometry shader",
            Stage::Passes => "the stencil scene's passes",
            Stage::Sky => "the skybox",
        }
    }
}

/// The requirements of the statement's grid (section 3.1, E1–E22, with their points) and the
/// two formulas of its annex (B.1 the highlights, B.2 the spotlights, which carry no points of
/// their own: E16 and E17 grade them).
pub const REQUIREMENTS: [(&str, Option<u32>); 24] = [
    ("E1", Some(1)),
    ("E2", Some(1)),
    ("E3", Some(1)),
    ("E4", Some(1)),
    ("E5", Some(1)),
    ("E6", Some(1)),
    ("E7", Some(2)),
    ("E8", Some(1)),
    ("E9", Some(2)),
    ("E10", Some(2)),
    ("E11", Some(1)),
    ("E12", Some(1)),
    ("E13", Some(5)),
    ("E14", Some(5)),
    ("E15", Some(5)),
    ("E16", Some(2)),
    ("E17", Some(5)),
    ("E18", Some(1)),
    ("E19", Some(1)),
    ("E20", Some(2)),
    ("E21", Some(3)),
    ("E22", Some(1)),
    ("B.1", None),
    ("B.2", None),
];

/// The requirements of each shader's illumination model: E13 Phong, E14 Gouraud, E15 Flat.
pub const MODEL_REQUIREMENTS: [&str; 3] = ["E13", "E14", "E15"];

/// The requirement of shading model `shading`'s illumination model (E13 Phong, E14 Gouraud, E15
/// Flat).
pub fn model_requirement(shading: Shading) -> &'static str {
    match shading {
        Shading::Phong => "E13",
        Shading::Gouraud => "E14",
        Shading::Flat => "E15",
    }
}

/// The shading model whose illumination model requirement `req` is (E13 Phong, E14 Gouraud, E15
/// Flat), or none.
pub fn model_of_requirement(req: &str) -> Option<Shading> {
    [Shading::Phong, Shading::Gouraud, Shading::Flat].into_iter().find(|&s| model_requirement(s) == req)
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
    SpecularWithoutNdotl = "specular-without-ndotl", Mistake, Lighting, "E13, E14, E15 (no highlight where N·L ≤ 0)",
        "highlights computed where the light is behind the surface (N·L ≤ 0)";
    NoGlobalAmbient = "no-global-ambient", Mistake, Lighting, "E13, E14, E15 (the global ambient term mat.ambient · light_model_ambient)",
        "the global ambient term mat.ambient · light_model_ambient left out";
    AmbientNotSpotted = "ambient-not-spotted", Variant, Lighting, "annex B.2 leaves open which terms the spot factor scales (\"multiplies the spot's light intensity\"); the contract scales the whole light, as OpenGL's fixed function does",
        "the spot factor applied to the light's diffuse and specular terms only, not to its ambient term (the course's example shaders)";
    MarkersLit = "markers-lit", Variant, Lighting, "the statement leaves the light markers to the skeleton, which draws them through the model's lit shader with the material's emission set to the light's diffuse colour; the contract draws them unlit in that colour",
        "the light markers drawn lit: the model's material, with the light's diffuse colour as emission and no maps, in the scene's shading model (the original's skeleton)";
    SpotFacingGate = "spot-facing-gate", Variant, Lighting, "annex B.2 does not gate the spot on the surface's orientation; the course's example code does (dot(D, N) >= 0)",
        "the spot factor set to 0 where the surface faces away from the spot's axis (dot(D, N) < 0), as the course's example code does";
    Shininess90pct = "shininess-90pct", Mistake, Lighting, "E20 (the material's shininess)",
        "the highlight exponent off by 10 % (e.g. a shininess slider mapped to the wrong range)";
    NoEmission = "no-emission", Mistake, Lighting, "E13, E14, E15, E20 (the material's emission in the sum)",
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
    // ---- derived from the statement's structure (docs/mutants.md, "Families") ----
    // Vectors of the equation: wrong sign, not normalized, wrong space.
    NNegated = "n-negated", Mistake, Lighting, "E13, E14, E15, E18 (N the outward normal)",
        "the normal N used with the wrong sign (−N): every surface lit from behind";
    NObjectSpace = "n-object-space", Mistake, Lighting, "Part 2: the normal matrix (N in view space)",
        "the normals used as stored, in object space, while P and L are in view space (no normal matrix at all)";
    LNegated = "l-negated", Mistake, Lighting, "E13, E14, E15 (L from the point to the light)",
        "L taken from the light to the point (P − light): lit where the light is not, the spot's cosine negated";
    LNotNormalized = "l-not-normalized", Mistake, Lighting, "E13, E14, E15 (L a unit vector)",
        "L = light − P used without normalizing it: N·L, the highlight and the spot's cos γ scaled by the distance";
    ONegated = "o-negated", Mistake, Lighting, "E13, E14, E15 (O from the point to the eye)",
        "O taken from the eye to the point (normalize(P)): highlights where the eye is not";
    ONotNormalized = "o-not-normalized", Mistake, Lighting, "E13, E14, E15 (O a unit vector)",
        "O = −P used without normalizing it: the highlight's cosine scaled by the distance to the eye";
    OAlongZ = "o-along-z", Mistake, Lighting, "E13, E14, E15, E18 (O = normalize(−P) in view space)",
        "O taken as the view axis (0, 0, 1) at every point, a viewer at infinity: the highlights slide";
    SpotAxisWorldSpace = "spot-axis-world-space", Mistake, Lighting, "E18, annex B.2 (D in view space)",
        "the spot axis D left in world space while the light positions are moved into view space";
    LightPositionWorldSpace = "light-position-world-space", Mistake, Lighting, "E18 (the lights in view space)",
        "the light positions left in world space while the spot axes are moved into view space";
    BlinnHalfLMinusO = "blinn-half-l-minus-o", Mistake, Lighting, "E16, annex B.1 (B = normalize(L + O))",
        "Blinn's half vector taken as normalize(L − O)";
    ReflectLNotNegated = "reflect-l-not-negated", Mistake, Lighting, "E13, E14, E15, annex B.1 (R = reflect(−L, N))",
        "Phong's reflection taken as reflect(L, N), without the minus: the highlight mirrored away";
    HaloScaledNotInflated = "halo-scaled-not-inflated", Mistake, Halos, "E2 (each vertex moved along its normal)",
        "the halo mesh made by scaling the object 1 + thickness times about its origin instead of moving each vertex along its normal";
    // Terms: left out, counted twice, scaled by a factor meant for another.
    NoLightAmbient = "no-light-ambient", Mistake, Lighting, "E13, E14, E15 (each light's ambient mat.ambient · light.ambient)",
        "each light's ambient term left out of the sum";
    NoDiffuse = "no-diffuse", Mistake, Lighting, "E13, E14, E15, E20 (the diffuse term)",
        "the diffuse term left out of the sum";
    NoSpecular = "no-specular", Mistake, Lighting, "E13, E14, E15, E20 (the specular term)",
        "the specular term left out of the sum";
    EmissionPerLight = "emission-per-light", Mistake, Lighting, "E13, E14, E15 (the emission counted once)",
        "the emission added inside the loop over the lights: counted once per light";
    GlobalAmbientPerLight = "global-ambient-per-light", Mistake, Lighting, "E13, E14, E15 (the global ambient counted once)",
        "the global ambient mat.ambient · light_model_ambient added inside the loop over the lights: counted once per light";
    DiffuseTwice = "diffuse-twice", Mistake, Lighting, "E13, E14, E15 (each term once)",
        "the diffuse term added twice";
    SpecularTwice = "specular-twice", Mistake, Lighting, "E13, E14, E15 (each term once)",
        "the specular term added twice";
    SpecularTimesNdotl = "specular-times-ndotl", Mistake, Lighting, "E13, E14, E15 (the highlight is not scaled by N·L)",
        "the specular term scaled by N·L, the diffuse term's factor";
    AmbientTimesNdotl = "ambient-times-ndotl", Mistake, Lighting, "E13, E14, E15 (a light's ambient term does not depend on N·L)",
        "each light's ambient term scaled by N·L, the diffuse term's factor";
    AttenuationInverseSquare = "attenuation-inverse-square", Mistake, Lighting, "E13, E14, E15 (no distance attenuation)",
        "each light's terms divided by the squared distance to the light, an attenuation the statement does not ask for";
    AttenuationLinear = "attenuation-linear", Mistake, Lighting, "E13, E14, E15 (no distance attenuation)",
        "each light's terms divided by the distance to the light, an attenuation the statement does not ask for";
    SpotAppliedTwice = "spot-applied-twice", Mistake, Lighting, "annex B.2 (the spot factor multiplies the light once)",
        "the spot factor multiplied in twice (into the light and again into each term): f²";
    SpecularMaterialDiffuse = "specular-material-diffuse", Mistake, Lighting, "E20 (mat.specular on the specular term)",
        "the specular term computed with the material's diffuse colour instead of its specular colour";
    LightSpecularIsDiffuse = "light-specular-is-diffuse", Mistake, Lighting, "E13, E14, E15 (light.specular on the specular term)",
        "the specular term computed with the light's diffuse colour instead of its specular colour";
    LightAmbientIsDiffuse = "light-ambient-is-diffuse", Mistake, Lighting, "E13, E14, E15 (light.ambient on the ambient term)",
        "each light's ambient term computed with the light's diffuse colour instead of its ambient colour";
    // Maps: on the wrong terms, from the wrong channels.
    DiffuseMapNotOnAmbient = "diffuse-map-not-on-ambient", Mistake, Maps, "E21 (the diffuse map on ambient and diffuse)",
        "the diffuse map multiplied into the diffuse term only, the ambient left unmapped";
    DiffuseMapOnAllTerms = "diffuse-map-on-all-terms", Mistake, Maps, "E21, E22 (the diffuse map only on ambient and diffuse)",
        "every term, emission and specular too, multiplied by the diffuse map";
    SpecularMapOnDiffuse = "specular-map-on-diffuse", Mistake, Maps, "E21 (the specular map on the specular term only)",
        "the specular map multiplied into the ambient and diffuse terms too";
    SpecularMapOnAmbient = "specular-map-on-ambient", Mistake, Maps, "E21 (the specular map on the specular term only)",
        "the specular map multiplied into the ambient term too";
    DiffuseMapIgnored = "diffuse-map-ignored", Mistake, Maps, "E21 (the diffuse map on ambient and diffuse)",
        "the diffuse map multiplied into no term (its alpha test kept): the model in its material's colours";
    SpecularMapInverted = "specular-map-inverted", Mistake, Maps, "E21 (the specular map as stored)",
        "the specular map read inverted (1 − s), a gloss map taken for a roughness map";
    DiffuseMapBgr = "diffuse-map-bgr", Mistake, Maps, "E21 (the diffuse map's channels)",
        "the diffuse map's red and blue channels swapped (an image loaded as BGR uploaded as RGB)";
    DiffuseMapSrgb = "diffuse-map-srgb", Mistake, Maps, "E21 (the diffuse map's format)",
        "the diffuse map uploaded in an sRGB format (GL_SRGB8_ALPHA8): its colours decoded to linear when sampled, so the map darker";
    // Annex B's formulas replaced by their usual confusions.
    D3dLinearRamp = "d3d-linear-ramp", Mistake, Lighting, "annex B.2 (Direct3D: smoothstep between the cones)",
        "the Direct3D falloff a linear ramp between the cones instead of smoothstep";
    D3dStepAtOuterCone = "d3d-step-at-outer-cone", Mistake, Lighting, "annex B.2 (Direct3D: smoothstep between the cones)",
        "the Direct3D falloff a step at the outer cone: full light up to it, none beyond";
    D3dSmoothstepEdgesSwapped = "d3d-smoothstep-edges-swapped", Mistake, Lighting, "annex B.2 (smoothstep(cos θouter, cos δ, cos γ))",
        "smoothstep's edges given in the wrong order (cos δ first), evaluated as GLSL does: dark inside the cone, lit outside";
    D3dExponentGrouped = "d3d-exponent-grouped", Mistake, Lighting, "annex B.2 (cos θouter = cos δ^(1.01 + c/2))",
        "the outer cone's exponent grouped as (1.01 + c)/2";
    D3dExponentNoHalf = "d3d-exponent-no-half", Mistake, Lighting, "annex B.2 (cos θouter = cos δ^(1.01 + c/2))",
        "the outer cone's exponent 1.01 + c, the halving forgotten";
    SpotCutoffInRadians = "spot-cutoff-in-radians", Mistake, Lighting, "annex B.2 (δ in degrees)",
        "cos δ taken of the opening in degrees as if it were radians (cos 20 rad for 20°)";
    SpotOpeningHalved = "spot-opening-halved", Mistake, Lighting, "annex B.2 (δ the angle between the axis and the cone's edge)",
        "the opening read as the cone's full angle, so δ is halved";
    OpenglConeInverted = "opengl-cone-inverted", Mistake, Lighting, "annex B.2 (OpenGL: 0 outside the cone)",
        "the OpenGL cone test reversed: cos γ^c outside the cone, 0 inside";
    SpotModelsSwapped = "spot-models-swapped", Mistake, Lighting, "E17 (the OpenGL and Direct3D spot models)",
        "the OpenGL and Direct3D spot models swapped (the mode's flag read the wrong way)";
    BlinnPhongSwapped = "blinn-phong-swapped", Mistake, Lighting, "E16 (Blinn's highlights when asked for)",
        "Phong and Blinn highlights swapped (the toggle read the wrong way)";
    // Interpolation of each shading model's inputs.
    PhongPerVertex = "phong-per-vertex", Mistake, Interpolation, "E13, E19 (Phong: the equation per fragment)",
        "Phong mode lit per vertex and the colour interpolated (Gouraud's pipeline bound)";
    GouraudPerFragment = "gouraud-per-fragment", Mistake, Interpolation, "E14 (Gouraud: the equation per vertex)",
        "Gouraud mode lit per fragment (Phong's pipeline bound)";
    FlatLastVertexNormal = "flat-last-vertex-normal", Mistake, Interpolation, "E15 (face normal cross(v1 − v0, v2 − v0))",
        "Flat shading with the last vertex's normal instead of the face normal";
    FlatAveragedNormal = "flat-averaged-normal", Mistake, Interpolation, "E15 (face normal cross(v1 − v0, v2 − v0))",
        "Flat shading with the average of the three vertex normals instead of the face normal";
    FlatNormalReversed = "flat-normal-reversed", Mistake, Interpolation, "E15 (face normal cross(v1 − v0, v2 − v0))",
        "the face normal's cross product taken in the wrong order (cross(v2 − v0, v1 − v0)): every face lit from behind";
    FlatLastVertexPosition = "flat-last-vertex-position", Mistake, Interpolation, "E15 (lit at the face's centre)",
        "Flat shading evaluated at the last vertex instead of the face's centroid";
    // Each pass's depth, stencil, blend, cull and order states.
    HaloStencilInverted = "halo-stencil-inverted", Mistake, Halos, "E4 (a halo drawn where its object's bit is clear)",
        "the halos' stencil test inverted (not-equal): each halo drawn over its object instead of around it";
    HaloStencilReference1 = "halo-stencil-reference-1", Mistake, Halos, "E4 (a halo compares its bit with 0)",
        "the halos' stencil reference 1 instead of 0: the halo of bit 0 drawn only over its object";
    HaloObjectsWriteMask0 = "halo-objects-write-mask-0", Mistake, Halos, "E3 (each halo object writes its bit)",
        "the halo objects drawn with a stencil write mask of 0 (left from another pass): no bit set, each halo covers its object";
    GlassDepthAlways = "glass-depth-always", Mistake, Glass, "E10 (glass depth-tested against what is drawn)",
        "the glass drawn with depth test always: it covers the objects in front of it";
    GlassCullsFront = "glass-culls-front", Mistake, Glass, "E12 (the wall visible from both sides)",
        "the glass drawn with front faces culled: seen only from behind";
    GlassBlendPremultiplied = "glass-blend-premultiplied", Mistake, Glass, "E10 (src·α + dst·(1 − α))",
        "the glass blended as if premultiplied (src + dst·(1 − α)): its colour not scaled by α";
    GlassBlendFactorsSwapped = "glass-blend-factors-swapped", Mistake, Glass, "E10 (src·α + dst·(1 − α))",
        "the blend factors swapped (src·(1 − α) + dst·α)";
    GlassBlendOff = "glass-blend-off", Mistake, Glass, "E10 (the glass blended)",
        "blending left disabled for the glass: it replaces what is behind it";
    GlassBeforeHaloObjects = "glass-before-halo-objects", Mistake, Glass, "E10, E11 (glass after every opaque object)",
        "the glass drawn between the plain objects and the halo objects, which then overwrite it";
    // The cube-map sky (original.md, "The sky").
    SkyKeepsTranslation = "sky-keeps-translation", Mistake, Sky, "the skybox centred on the eye (mvp = projection · mat4(mat3(view)))",
        "the sky drawn with the whole view matrix, its translation kept: a unit cube at the world's origin instead of one centred on the eye";
    SkyDepthLess = "sky-depth-less", Mistake, Sky, "the skybox at the far plane drawn with glDepthFunc(GL_LEQUAL)",
        "the sky drawn with depth test LESS: at the far plane (z = w) it never passes against the cleared depth 1, so it never shows";
    SkyAfterGlass = "sky-after-glass", Mistake, Sky, "the stencil scene's skybox drawn before the glass",
        "the sky drawn after the glass, which writes no depth: it replaces the glass wherever only the sky is behind it";
    SkyFacesSwapped = "sky-faces-swapped", Mistake, Sky, "the cube map's faces in OpenGL's order (+X, −X, +Y, −Y, +Z, −Z)",
        "the cube map's front and back images (+Z and −Z) uploaded in each other's place";
    SkyFlipped = "sky-flipped", Mistake, Sky, "the cube map's images uploaded as loaded (t = 0 the first row)",
        "the sky's images flipped vertically on load (stb_image's flip on), so each face's t runs the wrong way";
    // Completing the derivation (scene::derivation): a term twice, a factor on the sum so far,
    // a mode's flag ignored.
    LightAmbientTwice = "light-ambient-twice", Mistake, Lighting, "E13, E14, E15 (each term once)",
        "each light's ambient term added twice";
    SpotOnRunningSum = "spot-on-running-sum", Mistake, Lighting, "annex B.2 (the spot factor multiplies its own light's intensity only)",
        "the colour summed so far multiplied by each light's spot factor (`color *= spot` inside the loop over the lights): the emission, the global ambient and the earlier lights' terms scaled by every later light's spot";
    SpotFlagIgnoredOff = "spot-flag-ignored-off", Mistake, Lighting, "E17 (the spotlights when asked for)",
        "the spot flag never read: the spotlights never on, the modes with spots drawn without them";
    SpotFlagIgnoredOn = "spot-flag-ignored-on", Mistake, Lighting, "E17 (the spotlights only when asked for)",
        "the spot flag never read: the spotlights always on, the modes without spots drawn with the OpenGL spot (the Direct3D flag clear)";
    BlinnFlagIgnoredPhong = "blinn-flag-ignored-phong", Mistake, Lighting, "E16 (Blinn's highlights when asked for)",
        "the Blinn flag never read: Phong's highlights in the Blinn modes too";
    BlinnFlagIgnoredBlinn = "blinn-flag-ignored-blinn", Mistake, Lighting, "E16 (Phong's highlights when asked for)",
        "the Blinn flag never read: Blinn's highlights in the Phong modes too";
    D3dFlagIgnoredOpengl = "d3d-flag-ignored-opengl", Mistake, Lighting, "E17 (the Direct3D spot when asked for)",
        "the Direct3D flag never read: the OpenGL spot in the Direct3D modes too";
    D3dFlagIgnoredDirect3d = "d3d-flag-ignored-direct3d", Mistake, Lighting, "E17 (the OpenGL spot when asked for)",
        "the Direct3D flag never read: the Direct3D spot in the OpenGL modes too";
    // Vectors in a space of their own (the lit model's transform is the identity: its world
    // space is its object space).
    OWorldSpace = "o-world-space", Mistake, Lighting, "E13, E14, E15, E18 (O = normalize(−P) in view space)",
        "O taken as −P of the point in world space (before the view matrix) while P and the lights are in view space: on a model about the origin O is close to −N, and the highlights vanish";
    PWorldSpace = "p-world-space", Mistake, Lighting, "E18 (the calculations in the view's frame)",
        "the point P taken in world space (the model matrix alone, no view matrix) while the lights are in view space: L and O both from the wrong point";
    LNormalizedPerVertex = "l-normalized-per-vertex", Mistake, Lighting, "E19 (every interpolated vector normalized per fragment)",
        "Phong with each light's L computed and normalized per vertex, interpolated, and used as it arrives (shorter inside triangles)";
    ONormalizedPerVertex = "o-normalized-per-vertex", Mistake, Lighting, "E19 (every interpolated vector normalized per fragment)",
        "Phong with O computed and normalized per vertex, interpolated, and used as it arrives (shorter inside triangles)";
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
            NormalizeBeforeRaster | LNormalizedPerVertex | ONormalizedPerVertex => lit.is_some_and(|l| l.shading == Shading::Phong),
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
            NNegated | LNegated | LNotNormalized | ONegated | OAlongZ | LightPositionWorldSpace => lit.is_some(),
            // With Phong's highlights R·(−P) reaches |P| and, raised to the shininess, overflows
            // f32 (a GPU's inf and NaN, not a number the reference can follow): with Blinn's
            // only, where the half vector normalizes it away.
            ONotNormalized => lit.is_some_and(|l| l.blinn),
            NObjectSpace => lit.is_some_and(|l| l.shading != Shading::Flat),
            SpotAxisWorldSpace | SpotAppliedTwice | SpotCutoffInRadians | SpotOpeningHalved | SpotModelsSwapped => spot,
            BlinnHalfLMinusO => lit.is_some_and(|l| l.blinn),
            ReflectLNotNegated => lit.is_some_and(|l| !l.blinn),
            HaloScaledNotInflated | HaloStencilInverted | HaloStencilReference1 | HaloObjectsWriteMask0 => !e.halos.is_empty(),
            NoLightAmbient | NoDiffuse | NoSpecular | DiffuseTwice | SpecularTwice | SpecularTimesNdotl | AmbientTimesNdotl | AttenuationInverseSquare
            | AttenuationLinear | BlinnPhongSwapped => lit.is_some(),
            EmissionPerLight => lit.is_some() && emission,
            GlobalAmbientPerLight => lit.is_some() && scene.lighting.as_ref().is_some_and(|l| l.global_ambient.iter().any(|&c| c > 0.0)),
            // Only where the colours it confuses differ.
            SpecularMaterialDiffuse => lit.is_some() && scene.lighting.as_ref().is_some_and(|l| l.material.specular != l.material.diffuse),
            LightSpecularIsDiffuse => lit.is_some() && scene.lighting.as_ref().is_some_and(|l| l.lights.iter().any(|k| k.specular != k.diffuse)),
            LightAmbientIsDiffuse => lit.is_some() && scene.lighting.as_ref().is_some_and(|l| l.lights.iter().any(|k| k.ambient != k.diffuse)),
            DiffuseMapNotOnAmbient | DiffuseMapBgr | DiffuseMapSrgb | DiffuseMapIgnored => lit.is_some() && e.diffuse_maps,
            // In Gouraud it is `gouraud-one-colour`.
            DiffuseMapOnAllTerms => lit.is_some_and(|l| l.shading != Shading::Gouraud) && e.diffuse_maps,
            SpecularMapOnDiffuse | SpecularMapInverted | SpecularMapOnAmbient => lit.is_some() && e.specular_maps,
            D3dLinearRamp | D3dStepAtOuterCone | D3dSmoothstepEdgesSwapped | D3dExponentGrouped | D3dExponentNoHalf => {
                lit.is_some_and(|l| l.spot == SpotModel::Direct3D)
            }
            OpenglConeInverted => lit.is_some_and(|l| l.spot == SpotModel::OpenGl),
            PhongPerVertex => lit.is_some_and(|l| l.shading == Shading::Phong),
            GouraudPerFragment => lit.is_some_and(|l| l.shading == Shading::Gouraud),
            FlatLastVertexNormal | FlatAveragedNormal | FlatNormalReversed | FlatLastVertexPosition => lit.is_some_and(|l| l.shading == Shading::Flat),
            GlassDepthAlways | GlassCullsFront | GlassBlendPremultiplied | GlassBlendFactorsSwapped | GlassBlendOff => !e.glass.is_empty(),
            GlassBeforeHaloObjects => !e.glass.is_empty() && !e.halos.is_empty(),
            // The sky's translation shows only with the eye away from the origin.
            SkyKeepsTranslation => scene.sky.is_some() && scene.camera.eye().length() > 1e-9,
            SkyDepthLess | SkyFacesSwapped | SkyFlipped => scene.sky.is_some(),
            SkyAfterGlass => scene.sky.as_ref().is_some_and(|s| s.after < crate::Pass::Glass) && !e.glass.is_empty(),
            LightAmbientTwice | OWorldSpace | PWorldSpace => lit.is_some(),
            SpotOnRunningSum | SpotFlagIgnoredOff => spot,
            SpotFlagIgnoredOn => lit.is_some() && !spot,
            BlinnFlagIgnoredPhong => lit.is_some_and(|l| l.blinn),
            BlinnFlagIgnoredBlinn => lit.is_some_and(|l| !l.blinn),
            D3dFlagIgnoredOpengl => lit.is_some_and(|l| l.spot == SpotModel::Direct3D),
            D3dFlagIgnoredDirect3d => lit.is_some_and(|l| l.spot == SpotModel::OpenGl),
        }
    }

    /// The requirements of [`REQUIREMENTS`] it breaks, read from [`Mutant::breaks`]: each `E<n>`
    /// it names, and `B.1` / `B.2` where it names annex B's formulas (a variant breaks none; an
    /// entry of the skybox or of Part 2's instructions, which the grid does not list, none).
    pub fn requirements(self) -> Vec<&'static str> {
        if self.kind() == Kind::Variant {
            return vec![];
        }
        let b = self.breaks();
        let mut out = vec![];
        let bytes = b.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i] == b'E' && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
                let digits: String = b[i + 1..].chars().take_while(|c| c.is_ascii_digit()).collect();
                if let Some(&(name, _)) = REQUIREMENTS.iter().find(|(n, _)| n[1..] == digits) {
                    if !out.contains(&name) {
                        out.push(name);
                    }
                }
            }
            i += 1;
        }
        for (needle, name) in [("annex B.1", "B.1"), ("annex B.2", "B.2")] {
            if b.contains(needle) {
                out.push(name);
            }
        }
        out
    }

    /// The requirements it breaks in a frame of shading model `shading` (none: the stencil
    /// scene): [`Mutant::requirements`] with the illumination models of the other shaders left
    /// out. E13, E14 and E15 are each shader's illumination model ("le modèle d'illumination de
    /// Phong / Gouraud / Flat est implémenté correctement"), so a mistake of the equation every
    /// shader shares, which [`Mutant::breaks`] files under all three, breaks in a Gouraud frame
    /// E14 alone.
    pub fn requirements_in(self, shading: Option<Shading>) -> Vec<&'static str> {
        let own = shading.map(model_requirement);
        self.requirements().into_iter().filter(|r| !MODEL_REQUIREMENTS.contains(r) || Some(*r) == own).collect()
    }

    /// The part of a build it lives in ([`Stage`]).
    pub fn stage(self) -> Stage {
        use Mutant::*;
        match self.effect() {
            Effect::Halos | Effect::Glass => return Stage::Passes,
            Effect::Sky => return Stage::Sky,
            Effect::Lighting | Effect::Maps | Effect::Interpolation => {}
        }
        match self {
            NormalizeBeforeRaster | PhongPerVertex | LNormalizedPerVertex | ONormalizedPerVertex => Stage::Phong,
            GouraudOneColour | GouraudPerFragment => Stage::Gouraud,
            FlatFirstVertexNormal | FlatVertex0NotCentroid | FlatLastVertexNormal | FlatAveragedNormal | FlatNormalReversed | FlatLastVertexPosition => Stage::Flat,
            // The light markers are drawn by the skeleton's passes, not the model's shader.
            MarkersLit => Stage::Passes,
            _ => Stage::Equation,
        }
    }

    /// The family of the statement's structure it comes from (docs/mutants.md, "Families").
    pub fn family(self) -> Family {
        use Mutant::*;
        match self {
            NormalizeBeforeRaster | NoNormalMatrix | SpotDirNotNegated | BlinnHalfUnnormalized | WorldSpaceLights | HaloNormalUnnormalized | NNegated
            | NObjectSpace | LNegated | LNotNormalized | ONegated | ONotNormalized | OAlongZ | SpotAxisWorldSpace | LightPositionWorldSpace | BlinnHalfLMinusO
            | ReflectLNotNegated | HaloScaledNotInflated | OWorldSpace | PWorldSpace | LNormalizedPerVertex | ONormalizedPerVertex => Family::Vectors,
            SpecularWithoutNdotl | NoGlobalAmbient | AmbientNotSpotted | Shininess90pct | NoEmission | NoLightAmbient | NoDiffuse | NoSpecular
            | EmissionPerLight | GlobalAmbientPerLight | DiffuseTwice | SpecularTwice | SpecularTimesNdotl | AmbientTimesNdotl | AttenuationInverseSquare
            | AttenuationLinear | SpotAppliedTwice | SpecularMaterialDiffuse | LightSpecularIsDiffuse | LightAmbientIsDiffuse | LightAmbientTwice
            | SpotOnRunningSum => Family::Terms,
            SpecularMapIgnored | DiffuseMapOnSpecular | DiffuseMapOnEmission | AlphaThreshold05 | NoAlphaDiscard | DiffuseMapNotOnAmbient
            | DiffuseMapOnAllTerms | SpecularMapOnDiffuse | SpecularMapInverted | DiffuseMapBgr | DiffuseMapSrgb | SpecularMapOnAmbient | DiffuseMapIgnored => Family::Maps,
            D3dGated | OpenglNoExponent | SpotFacingGate | D3dLinearRamp | D3dStepAtOuterCone | D3dSmoothstepEdgesSwapped | D3dExponentGrouped
            | D3dExponentNoHalf | SpotCutoffInRadians | SpotOpeningHalved | OpenglConeInverted | SpotModelsSwapped | BlinnPhongSwapped | SpotFlagIgnoredOff
            | SpotFlagIgnoredOn | BlinnFlagIgnoredPhong | BlinnFlagIgnoredBlinn | D3dFlagIgnoredOpengl | D3dFlagIgnoredDirect3d => Family::Formulas,
            FlatFirstVertexNormal | FlatVertex0NotCentroid | GouraudOneColour | PhongPerVertex | GouraudPerFragment | FlatLastVertexNormal
            | FlatAveragedNormal | FlatNormalReversed | FlatLastVertexPosition => Family::Interpolation,
            MarkersLit | EnemyDepthAlways | AllyDepthLess | OneStencilBit | HaloThickness012 | HalosBeforeGlass | AllyNoWriteOnDepthFail
            | GlassWritesDepth | GlassCullsBack | GlassBlendAdditive | GlassBeforeOpaque | HaloStencilInverted | HaloStencilReference1
            | HaloObjectsWriteMask0 | GlassDepthAlways | GlassCullsFront | GlassBlendPremultiplied | GlassBlendFactorsSwapped
            | GlassBlendOff | GlassBeforeHaloObjects | SkyKeepsTranslation | SkyDepthLess | SkyAfterGlass => Family::Passes,
            SkyFacesSwapped | SkyFlipped => Family::Maps,
        }
    }

    /// The one choice of a build it is an answer to, where several entries answer the same
    /// choice (what the diffuse map multiplies, how the glass blends, the Direct3D falloff's
    /// shape …): a build makes one answer, so two entries of one choice are never combined
    /// (`None`: an entry that combines with any other).
    pub fn choice(self) -> Option<&'static str> {
        use Mutant::*;
        Some(match self {
            NormalizeBeforeRaster | NoNormalMatrix | NObjectSpace => "the normals' transform",
            WorldSpaceLights | LightPositionWorldSpace | SpotAxisWorldSpace => "the lights' space",
            LNegated | LNotNormalized | LNormalizedPerVertex => "L",
            ONegated | ONotNormalized | OAlongZ | OWorldSpace | ONormalizedPerVertex => "O",
            BlinnHalfUnnormalized | BlinnHalfLMinusO => "B",
            HaloNormalUnnormalized | HaloScaledNotInflated => "the halo's inflation",
            NoEmission | EmissionPerLight => "the emission",
            NoGlobalAmbient | GlobalAmbientPerLight => "the global ambient",
            NoLightAmbient | AmbientTimesNdotl | LightAmbientIsDiffuse | LightAmbientTwice => "the lights' ambient",
            SpotModelsSwapped | SpotFlagIgnoredOff | SpotFlagIgnoredOn | D3dFlagIgnoredOpengl | D3dFlagIgnoredDirect3d => "the spot flags",
            BlinnPhongSwapped | BlinnFlagIgnoredPhong | BlinnFlagIgnoredBlinn => "the Blinn flag",
            NoDiffuse | DiffuseTwice => "the diffuse term",
            NoSpecular | SpecularTwice | SpecularTimesNdotl | SpecularWithoutNdotl | SpecularMaterialDiffuse | LightSpecularIsDiffuse => "the specular term",
            AttenuationInverseSquare | AttenuationLinear => "attenuation",
            DiffuseMapOnSpecular | DiffuseMapOnEmission | DiffuseMapNotOnAmbient | DiffuseMapOnAllTerms | GouraudOneColour | DiffuseMapIgnored => "the diffuse map's terms",
            SpecularMapIgnored | SpecularMapOnDiffuse | SpecularMapInverted | SpecularMapOnAmbient => "the specular map",
            AlphaThreshold05 | NoAlphaDiscard => "the alpha test",
            D3dGated | D3dLinearRamp | D3dStepAtOuterCone | D3dSmoothstepEdgesSwapped => "the Direct3D falloff",
            D3dExponentGrouped | D3dExponentNoHalf => "the Direct3D exponent",
            OpenglNoExponent | OpenglConeInverted => "the OpenGL cone",
            SpotCutoffInRadians | SpotOpeningHalved => "the cutoff δ",
            PhongPerVertex | GouraudPerFragment => "the shading model",
            FlatFirstVertexNormal | FlatLastVertexNormal | FlatAveragedNormal | FlatNormalReversed => "the flat normal",
            FlatVertex0NotCentroid | FlatLastVertexPosition => "the flat position",
            HaloStencilInverted | HaloStencilReference1 => "the halos' stencil test",
            HaloObjectsWriteMask0 | AllyNoWriteOnDepthFail => "the halo objects' stencil writes",
            GlassBlendAdditive | GlassBlendPremultiplied | GlassBlendFactorsSwapped | GlassBlendOff => "the glass blend",
            HalosBeforeGlass | GlassBeforeOpaque | GlassBeforeHaloObjects => "the glass's place in the order",
            GlassCullsBack | GlassCullsFront => "the glass's culling",
            _ => return None,
        })
    }

    /// Whether `self` and `other` can be in one build: not the same entry, nor two answers to
    /// one choice ([`Mutant::choice`]).
    pub fn combines_with(self, other: Mutant) -> bool {
        use Mutant::*;
        // `o-not-normalized` needs Blinn's half vector ([`Mutant::applies_to`]); glass that
        // writes depth and is drawn out of its place, or with depth test always, hides what is
        // drawn after it in a way the reference does not follow (its glass pass reads the
        // opaque depth, not the glass's own).
        let excluded = |a: Mutant, b: Mutant| {
            // P in world space takes O from the world-space point already.
            matches!(
                (a, b),
                (ONotNormalized, BlinnPhongSwapped) | (GlassWritesDepth, GlassBeforeOpaque | GlassBeforeHaloObjects | GlassDepthAlways) | (PWorldSpace, OWorldSpace)
            )
        };
        if excluded(self, other) || excluded(other, self) {
            return false;
        }
        self != other && (self.choice().is_none() || self.choice() != other.choice())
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

mod set;
pub use set::{modes, GlassBlend, Mutants};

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
    fn requirements_are_read_from_what_each_entry_breaks() {
        use Mutant::*;
        assert_eq!(GouraudOneColour.requirements(), ["E14", "E21"]);
        assert_eq!(D3dGated.requirements(), ["E17", "B.2"]);
        assert_eq!(BlinnHalfUnnormalized.requirements(), ["E16", "B.1"]);
        assert_eq!(GlassBeforeHaloObjects.requirements(), ["E10", "E11"]);
        assert_eq!(NormalizeBeforeRaster.requirements(), ["E19"]);
        // "E1" is not read out of "E10".
        assert_eq!(GlassBlendOff.requirements(), ["E10"]);
        // A variant breaks nothing; Part 2's instructions and the skybox are not in the grid.
        assert!(AmbientNotSpotted.requirements().is_empty());
        assert!(NoAlphaDiscard.requirements().is_empty());
        assert!(SkyFlipped.requirements().is_empty());
        // Every mistake whose words name a requirement of the grid or annex B is read as one.
        for &m in Mutant::ALL.iter().filter(|m| m.kind() == Kind::Mistake) {
            let names = m.breaks().contains('E') && m.breaks().split(|c: char| !c.is_ascii_alphanumeric()).any(|w| w.len() > 1 && w.starts_with('E') && w[1..].chars().all(|c| c.is_ascii_digit()));
            assert_eq!(!m.requirements().is_empty(), names || m.breaks().contains("annex B"), "{m:?}: {}", m.breaks());
        }
    }

    #[test]
    fn a_mistake_of_the_shared_equation_breaks_the_illumination_model_of_the_frame_it_is_in() {
        use Mutant::*;
        // The statement's E13, E14, E15: Phong's, Gouraud's, Flat's illumination model. A term
        // counted twice in the equation every shader shares is each shader's model wrong.
        assert_eq!(DiffuseTwice.requirements(), ["E13", "E14", "E15"]);
        assert_eq!(DiffuseTwice.requirements_in(Some(Shading::Gouraud)), ["E14"]);
        assert_eq!(DiffuseTwice.requirements_in(Some(Shading::Flat)), ["E15"]);
        assert!(DiffuseTwice.requirements_in(None).is_empty());
        // A material's number used wrongly is E20 in every model; a term left out that was the
        // material's one use of a number is both.
        assert_eq!(SpecularMaterialDiffuse.requirements_in(Some(Shading::Phong)), ["E20"]);
        assert_eq!(NoEmission.requirements_in(Some(Shading::Flat)), ["E15", "E20"]);
        assert_eq!(NoSpecular.requirements_in(Some(Shading::Phong)), ["E13", "E20"]);
        // The other requirements stay in every model.
        assert_eq!(OAlongZ.requirements_in(Some(Shading::Gouraud)), ["E14", "E18"]);
        assert_eq!(ReflectLNotNegated.requirements_in(Some(Shading::Flat)), ["E15", "B.1"]);
        // A mistake of one shader names its own model only.
        assert_eq!(PhongPerVertex.requirements(), ["E13", "E19"]);
        assert_eq!(GouraudOneColour.requirements_in(Some(Shading::Gouraud)), ["E14", "E21"]);
        // Every mistake of the equation that names one model's requirement names all three, and
        // every mistake of one shader names no other shader's model.
        for &m in Mutant::ALL.iter().filter(|m| m.kind() == Kind::Mistake) {
            let models: Vec<&str> = m.requirements().into_iter().filter(|r| MODEL_REQUIREMENTS.contains(r)).collect();
            match m.stage() {
                Stage::Equation => assert!(models.is_empty() || models == MODEL_REQUIREMENTS, "{m:?}: {}", m.breaks()),
                Stage::Phong => assert!(models.iter().all(|&r| r == "E13"), "{m:?}"),
                Stage::Gouraud => assert!(models.iter().all(|&r| r == "E14"), "{m:?}"),
                Stage::Flat => assert!(models.iter().all(|&r| r == "E15"), "{m:?}"),
                Stage::Passes | Stage::Sky => assert!(models.is_empty(), "{m:?}"),
            }
        }
        for s in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
            assert_eq!(model_of_requirement(model_requirement(s)), Some(s));
        }
        assert_eq!(model_of_requirement("E20"), None);
    }

    #[test]
    fn each_entry_lives_in_the_stage_of_its_effect_and_model() {
        use Mutant::*;
        assert_eq!(FlatFirstVertexNormal.stage(), Stage::Flat);
        assert_eq!(GouraudOneColour.stage(), Stage::Gouraud);
        assert_eq!(NormalizeBeforeRaster.stage(), Stage::Phong);
        assert_eq!(SpecularTwice.stage(), Stage::Equation);
        assert_eq!(OneStencilBit.stage(), Stage::Passes);
        assert_eq!(SkyFlipped.stage(), Stage::Sky);
        // An entry of one model's own stage applies only to frames of that model.
        let lighting = crate::file::load(&crate::assets_dir().join("scenes/lighting.toml")).expect("lighting scene");
        for (shading, stage) in [(crate::Shading::Phong, Stage::Phong), (crate::Shading::Gouraud, Stage::Gouraud), (crate::Shading::Flat, Stage::Flat)] {
            for &m in Mutant::ALL.iter().filter(|m| matches!(m.stage(), Stage::Phong | Stage::Gouraud | Stage::Flat)) {
                let mut s = lighting.clone();
                s.lighting.as_mut().expect("lit").shading = shading;
                if m.applies_to(&s) {
                    assert_eq!(m.stage(), stage, "{m:?} applies to a {shading:?} frame");
                }
            }
        }
    }

    #[test]
    fn change_order_moves_the_glass_as_the_mistakes_do() {
        use crate::Pass::*;
        let order = |m: Mutants| {
            let mut steps: Vec<_> = crate::Pass::ALL.iter().map(|&p| (p, ())).collect();
            m.change_order(&mut steps);
            steps.into_iter().map(|(p, _)| p).collect::<Vec<_>>()
        };
        assert_eq!(order(Mutants::NONE), [Opaque, HaloObjects, Glass, Halos, LightMarkers]);
        assert_eq!(order(Mutant::HalosBeforeGlass.into()), [Opaque, HaloObjects, Halos, Glass, LightMarkers]);
        assert_eq!(order(Mutant::GlassBeforeOpaque.into()), [Glass, Opaque, HaloObjects, Halos, LightMarkers]);
        assert_eq!(order(Mutant::GlassBeforeHaloObjects.into()), [Opaque, Glass, HaloObjects, Halos, LightMarkers]);
        // A frame without glass keeps its order.
        let mut no_glass = vec![(Opaque, ()), (Halos, ())];
        Mutants::from(Mutant::GlassBeforeOpaque).change_order(&mut no_glass);
        assert_eq!(no_glass, [(Opaque, ()), (Halos, ())]);
    }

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
        assert!(Mutant::ALL.len() <= 128, "a set is a 128-bit mask");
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
