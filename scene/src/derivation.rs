//! The catalogue's derivation from the statement's structure, axis by axis: for each axis of
//! the lighting equation and its shaders (what a stage passes on, each vector's space, sign and
//! normalization, each texture's format and the terms it multiplies, each factor and the terms
//! it scales, each term, the annex's formulas, each flag read in one shader), each value it can
//! take in a build and what that value yields: the contract's own, an entry of the catalogue
//! (`crate::mutants`), or why no entry — it draws what another entry or the contract draws in
//! every frame of these scenes, it cannot be written in the skeleton, it changes no frame — or,
//! honestly, that the catalogue does not hold it yet ([`Outcome::Missing`]).
//!
//! [`markdown`] prints the table (docs/mutants.md, "The derivation", kept equal to it by a
//! test); [`Cell::missing`] lists what is left to add.

use crate::mutants::Mutant;

/// What one value of an axis yields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The contract's own value (the statement's).
    Contract,
    /// An entry of the catalogue (a mistake or a variant).
    Entry(Mutant),
    /// Draws what another entry (or, for `None`, the contract) draws in every frame of these
    /// scenes, for the reason given.
    Same(Option<Mutant>, &'static str),
    /// Changes no frame, for the reason given.
    Invisible(&'static str),
    /// A mistake the axis yields that the catalogue does not hold yet.
    Missing,
}

/// One value of one axis.
#[derive(Clone, Copy, Debug)]
pub struct Cell {
    /// The axis (`Flat: the face's attribute`).
    pub axis: &'static str,
    /// What on the axis (`normal`, `L`, `diffuse map`).
    pub subject: &'static str,
    /// The value a build may take.
    pub value: &'static str,
    /// The shaders it applies in (`all`, `Phong`, `Flat`, …).
    pub shaders: &'static str,
    /// What it yields.
    pub outcome: Outcome,
}

impl Cell {
    /// Whether the catalogue still lacks it.
    pub fn missing(&self) -> bool {
        self.outcome == Outcome::Missing
    }
}

const fn c(axis: &'static str, subject: &'static str, value: &'static str, shaders: &'static str, outcome: Outcome) -> Cell {
    Cell { axis, subject, value, shaders, outcome }
}

use Outcome::{Contract, Entry, Invisible, Missing, Same};

const FLAT: &str = "Flat: the face's attribute";
const STAGE: &str = "what a stage passes on";
const VEC: &str = "vectors: space, sign, normalization, where";
const TEX: &str = "textures: format and channels";
const MAPS: &str = "textures × the terms they multiply";
const FACTORS: &str = "factors × the terms they scale";
const TERMS: &str = "terms and colours";
const FORMULAS: &str = "the annex's formulas";
const FLAGS: &str = "flags read in one shader";

/// The derivation, axis by axis.
pub const TABLE: &[Cell] = &[
    c(FLAT, "normal", "cross(v1 − v0, v2 − v0), the face's", "Flat", Contract),
    c(FLAT, "normal", "the first vertex's", "Flat", Entry(Mutant::FlatFirstVertexNormal)),
    c(FLAT, "normal", "the last vertex's", "Flat", Entry(Mutant::FlatLastVertexNormal)),
    c(FLAT, "normal", "the average of the vertices'", "Flat", Entry(Mutant::FlatAveragedNormal)),
    c(FLAT, "normal", "the cross product reversed", "Flat", Entry(Mutant::FlatNormalReversed)),
    c(FLAT, "position", "the centroid", "Flat", Contract),
    c(FLAT, "position", "the first vertex", "Flat", Entry(Mutant::FlatVertex0NotCentroid)),
    c(FLAT, "position", "the last vertex", "Flat", Entry(Mutant::FlatLastVertexPosition)),
    c(FLAT, "position", "the average of the three vertices", "Flat", Same(None, "the average of a triangle's vertices is its centroid")),
    c(FLAT, "texture coordinates", "interpolated per fragment", "Flat", Contract),
    c(FLAT, "texture coordinates", "the first vertex's, or the centroid's, for the whole face", "Flat", Missing),
    c(STAGE, "Gouraud's components", "emission + ambient, diffuse, specular sent separately", "Gouraud", Contract),
    c(STAGE, "Gouraud's components", "summed into one colour", "Gouraud", Entry(Mutant::GouraudOneColour)),
    c(STAGE, "Gouraud's equation", "evaluated per fragment instead", "Gouraud", Entry(Mutant::GouraudPerFragment)),
    c(STAGE, "Phong's equation", "evaluated per vertex instead", "Phong", Entry(Mutant::PhongPerVertex)),
    c(VEC, "N", "view space, through the normal matrix", "all", Contract),
    c(VEC, "N", "object space", "all", Entry(Mutant::NObjectSpace)),
    c(VEC, "N", "through the modelview instead of the normal matrix", "all", Entry(Mutant::NoNormalMatrix)),
    c(VEC, "N", "world space", "all", Same(Some(Mutant::NObjectSpace), "the lit model's transform is the identity: its world space is its object space")),
    c(VEC, "N", "negated", "all", Entry(Mutant::NNegated)),
    c(VEC, "N", "normalized per vertex only, interpolated (E19)", "Phong", Entry(Mutant::NormalizeBeforeRaster)),
    c(VEC, "N", "never normalized", "all", Same(Some(Mutant::NormalizeBeforeRaster), "the models' vertex normals are unit: not normalizing them per vertex is normalizing them there")),
    c(VEC, "L", "view space", "all", Contract),
    c(VEC, "L", "the light's position in world space", "all", Entry(Mutant::LightPositionWorldSpace)),
    c(VEC, "L", "the lights and spot axes in world space", "all", Entry(Mutant::WorldSpaceLights)),
    c(VEC, "L", "the light's position in object space", "all", Same(Some(Mutant::LightPositionWorldSpace), "the lit model's transform is the identity: a position in its object space is one in world space")),
    c(VEC, "L", "negated", "all", Entry(Mutant::LNegated)),
    c(VEC, "L", "not normalized", "all", Entry(Mutant::LNotNormalized)),
    c(VEC, "L", "normalized per vertex only, interpolated (E19)", "Phong", Entry(Mutant::LNormalizedPerVertex)),
    c(VEC, "O", "normalize(−P) in view space", "all", Contract),
    c(VEC, "O", "along −z (a constant view direction)", "all", Entry(Mutant::OAlongZ)),
    c(VEC, "O", "negated", "all", Entry(Mutant::ONegated)),
    c(VEC, "O", "not normalized", "all", Entry(Mutant::ONotNormalized)),
    c(VEC, "O", "world space (−P of the point before the view matrix)", "all", Entry(Mutant::OWorldSpace)),
    c(VEC, "O", "object space (−P of the untransformed point)", "all", Same(Some(Mutant::OWorldSpace), "the lit model's transform is the identity: a point in its object space is one in world space")),
    c(VEC, "O", "normalized per vertex only, interpolated (E19)", "Phong", Entry(Mutant::ONormalizedPerVertex)),
    c(VEC, "P", "view space", "all", Contract),
    c(VEC, "P", "world space (the model matrix alone)", "all", Entry(Mutant::PWorldSpace)),
    c(VEC, "P", "object space (the untransformed position)", "all", Same(Some(Mutant::PWorldSpace), "the lit model's transform is the identity: a point in its object space is one in world space")),
    c(VEC, "D", "mat3(view) · (−spotDirection)", "all", Contract),
    c(VEC, "D", "not negated", "all", Entry(Mutant::SpotDirNotNegated)),
    c(VEC, "D", "world space", "all", Entry(Mutant::SpotAxisWorldSpace)),
    c(VEC, "D", "not normalized", "all", Invisible("Ry(b)·Rx(a)·(0, −1, 0) is a unit vector")),
    c(VEC, "B", "normalize(L + O)", "all", Contract),
    c(VEC, "B", "L + O, not normalized", "all", Entry(Mutant::BlinnHalfUnnormalized)),
    c(VEC, "B", "normalize(L − O)", "all", Entry(Mutant::BlinnHalfLMinusO)),
    c(VEC, "R", "reflect(−L, N)", "all", Contract),
    c(VEC, "R", "reflect(L, N)", "all", Entry(Mutant::ReflectLNotNegated)),
    c(VEC, "R", "not normalized", "all", Invisible("the reflection of a unit vector about a unit normal is a unit vector")),
    c(TEX, "diffuse map", "RGB as stored", "all", Contract),
    c(TEX, "diffuse map", "BGR (uploaded in the other order)", "all", Entry(Mutant::DiffuseMapBgr)),
    c(TEX, "diffuse map", "uploaded as sRGB (decoded to linear)", "all", Entry(Mutant::DiffuseMapSrgb)),
    c(TEX, "specular map", "as stored", "all", Contract),
    c(TEX, "specular map", "inverted (1 − s)", "all", Entry(Mutant::SpecularMapInverted)),
    c(TEX, "specular map", "its channels in another order", "all", Same(None, "the bundled specular map is grey")),
    c(TEX, "alpha", "discard below 0.3", "all", Contract),
    c(TEX, "alpha", "discard below 0.5", "all", Entry(Mutant::AlphaThreshold05)),
    c(TEX, "alpha", "never discarded", "all", Entry(Mutant::NoAlphaDiscard)),
    c(MAPS, "diffuse map", "on ambient and diffuse", "all", Contract),
    c(MAPS, "diffuse map", "on diffuse only", "all", Entry(Mutant::DiffuseMapNotOnAmbient)),
    c(MAPS, "diffuse map", "on specular too", "all", Entry(Mutant::DiffuseMapOnSpecular)),
    c(MAPS, "diffuse map", "on emission too", "all", Entry(Mutant::DiffuseMapOnEmission)),
    c(MAPS, "diffuse map", "on every term", "all", Entry(Mutant::DiffuseMapOnAllTerms)),
    c(MAPS, "diffuse map", "on no term (ignored)", "all", Entry(Mutant::DiffuseMapIgnored)),
    c(MAPS, "specular map", "on specular", "all", Contract),
    c(MAPS, "specular map", "on no term (ignored)", "all", Entry(Mutant::SpecularMapIgnored)),
    c(MAPS, "specular map", "on diffuse too", "all", Entry(Mutant::SpecularMapOnDiffuse)),
    c(MAPS, "specular map", "on ambient too", "all", Entry(Mutant::SpecularMapOnAmbient)),
    c(FACTORS, "spot factor", "the whole light (ambient, diffuse, specular)", "all", Contract),
    c(FACTORS, "spot factor", "diffuse and specular only (the course's convention)", "all", Entry(Mutant::AmbientNotSpotted)),
    c(FACTORS, "spot factor", "applied twice", "all", Entry(Mutant::SpotAppliedTwice)),
    c(FACTORS, "spot factor", "on emission, the global ambient and the earlier lights too (`color *= spot` in the loop)", "all", Entry(Mutant::SpotOnRunningSum)),
    c(FACTORS, "spot factor", "gated by D·N ≥ 0 (the course's example code)", "all", Entry(Mutant::SpotFacingGate)),
    c(FACTORS, "N·L", "on diffuse", "all", Contract),
    c(FACTORS, "N·L", "on specular too", "all", Entry(Mutant::SpecularTimesNdotl)),
    c(FACTORS, "N·L", "on ambient too", "all", Entry(Mutant::AmbientTimesNdotl)),
    c(FACTORS, "N·L > 0", "gating the highlight", "all", Contract),
    c(FACTORS, "N·L > 0", "not gating the highlight", "all", Entry(Mutant::SpecularWithoutNdotl)),
    c(FACTORS, "distance attenuation", "none", "all", Contract),
    c(FACTORS, "distance attenuation", "1/d", "all", Entry(Mutant::AttenuationLinear)),
    c(FACTORS, "distance attenuation", "1/d²", "all", Entry(Mutant::AttenuationInverseSquare)),
    c(TERMS, "each term", "once", "all", Contract),
    c(TERMS, "emission", "left out", "all", Entry(Mutant::NoEmission)),
    c(TERMS, "emission", "added per light", "all", Entry(Mutant::EmissionPerLight)),
    c(TERMS, "global ambient", "left out", "all", Entry(Mutant::NoGlobalAmbient)),
    c(TERMS, "global ambient", "added per light", "all", Entry(Mutant::GlobalAmbientPerLight)),
    c(TERMS, "a light's ambient", "left out", "all", Entry(Mutant::NoLightAmbient)),
    c(TERMS, "a light's ambient", "added twice", "all", Entry(Mutant::LightAmbientTwice)),
    c(TERMS, "diffuse", "left out", "all", Entry(Mutant::NoDiffuse)),
    c(TERMS, "diffuse", "added twice", "all", Entry(Mutant::DiffuseTwice)),
    c(TERMS, "specular", "left out", "all", Entry(Mutant::NoSpecular)),
    c(TERMS, "specular", "added twice", "all", Entry(Mutant::SpecularTwice)),
    c(TERMS, "mat.specular", "mat.diffuse in its place", "all", Entry(Mutant::SpecularMaterialDiffuse)),
    c(TERMS, "light.specular", "light.diffuse in its place", "all", Entry(Mutant::LightSpecularIsDiffuse)),
    c(TERMS, "light.ambient", "light.diffuse in its place", "all", Entry(Mutant::LightAmbientIsDiffuse)),
    c(TERMS, "a number of the material or the lights", "another value (shininess × 0.9; any value: fitted, `scene::params`)", "all", Entry(Mutant::Shininess90pct)),
    c(TERMS, "the light markers", "lit by the model's shader (the skeleton's)", "all", Entry(Mutant::MarkersLit)),
    c(FORMULAS, "Direct3D spot", "smoothstep(cos θouter, cos δ, cos γ)", "all", Contract),
    c(FORMULAS, "Direct3D spot", "evaluated inside the inner cone only", "all", Entry(Mutant::D3dGated)),
    c(FORMULAS, "Direct3D spot", "a linear ramp between the cones", "all", Entry(Mutant::D3dLinearRamp)),
    c(FORMULAS, "Direct3D spot", "a step at the outer cone", "all", Entry(Mutant::D3dStepAtOuterCone)),
    c(FORMULAS, "Direct3D spot", "smoothstep's edges swapped", "all", Entry(Mutant::D3dSmoothstepEdgesSwapped)),
    c(FORMULAS, "Direct3D outer cone", "cos δ^((1.01 + c)/2)", "all", Entry(Mutant::D3dExponentGrouped)),
    c(FORMULAS, "Direct3D outer cone", "cos δ^(1.01 + c)", "all", Entry(Mutant::D3dExponentNoHalf)),
    c(FORMULAS, "OpenGL spot", "cos γ^c inside the cone, 0 outside", "all", Contract),
    c(FORMULAS, "OpenGL spot", "1 inside the cone (c ignored)", "all", Entry(Mutant::OpenglNoExponent)),
    c(FORMULAS, "OpenGL spot", "the cone inverted", "all", Entry(Mutant::OpenglConeInverted)),
    c(FORMULAS, "δ", "in degrees, from the axis to the cone's edge", "all", Contract),
    c(FORMULAS, "δ", "read as radians", "all", Entry(Mutant::SpotCutoffInRadians)),
    c(FORMULAS, "δ", "halved (the cone's full angle)", "all", Entry(Mutant::SpotOpeningHalved)),
    c(FLAGS, "spot model", "OpenGL and Direct3D swapped", "each (the grade confines it to the shaders that show it)", Entry(Mutant::SpotModelsSwapped)),
    c(FLAGS, "spot model", "the Direct3D flag ignored: always OpenGL", "each (the grade confines it to the shaders that show it)", Entry(Mutant::D3dFlagIgnoredOpengl)),
    c(FLAGS, "spot model", "the Direct3D flag ignored: always Direct3D", "each (the grade confines it to the shaders that show it)", Entry(Mutant::D3dFlagIgnoredDirect3d)),
    c(FLAGS, "spot on", "ignored: spots never on", "each (the grade confines it to the shaders that show it)", Entry(Mutant::SpotFlagIgnoredOff)),
    c(FLAGS, "spot on", "ignored: spots always on (OpenGL's where the Direct3D flag is clear)", "each (the grade confines it to the shaders that show it)", Entry(Mutant::SpotFlagIgnoredOn)),
    c(FLAGS, "Blinn", "Phong and Blinn swapped", "each (the grade confines it to the shaders that show it)", Entry(Mutant::BlinnPhongSwapped)),
    c(FLAGS, "Blinn", "ignored: always Phong", "each (the grade confines it to the shaders that show it)", Entry(Mutant::BlinnFlagIgnoredPhong)),
    c(FLAGS, "Blinn", "ignored: always Blinn", "each (the grade confines it to the shaders that show it)", Entry(Mutant::BlinnFlagIgnoredBlinn)),
];

/// The outcome as a table cell.
fn outcome_text(o: Outcome) -> String {
    match o {
        Contract => "the contract".into(),
        Entry(m) if m.is_variant() => format!("`{}` (a variant)", m.name()),
        Entry(m) => format!("`{}`", m.name()),
        Same(Some(m), why) => format!("same frames as `{}`: {why}", m.name()),
        Same(None, why) => format!("same frames as the contract: {why}"),
        Invisible(why) => format!("no frame changes: {why}"),
        Missing => "**missing** from the catalogue".into(),
    }
}

/// The table as Markdown (docs/mutants.md, "The derivation"), with its counts.
pub fn markdown() -> String {
    let mut s = String::from("| axis | subject | value | shaders | yields |\n| --- | --- | --- | --- | --- |\n");
    for cell in TABLE {
        s += &format!("| {} | {} | {} | {} | {} |\n", cell.axis, cell.subject, cell.value, cell.shaders, outcome_text(cell.outcome));
    }
    let count = |f: &dyn Fn(&Outcome) -> bool| TABLE.iter().filter(|c| f(&c.outcome)).count();
    s += &format!(
        "\n{} values: {} the contract's, {} entries of the catalogue, {} drawing what another draws, {} changing no frame, {} missing.\n",
        TABLE.len(),
        count(&|o| *o == Contract),
        count(&|o| matches!(o, Entry(_))),
        count(&|o| matches!(o, Same(..))),
        count(&|o| matches!(o, Invisible(_))),
        count(&|o| *o == Missing)
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mutants::{Effect, Kind};

    #[test]
    fn every_lighting_entry_of_the_catalogue_has_its_place_in_the_derivation() {
        for &m in Mutant::ALL.iter().filter(|m| matches!(m.effect(), Effect::Lighting | Effect::Maps | Effect::Interpolation)) {
            assert!(TABLE.iter().any(|c| c.outcome == Entry(m)), "{} is in no cell of the derivation", m.name());
        }
        // Each axis has its contract's value, or is a list of alternatives to one.
        for cell in TABLE {
            if let Same(Some(m), _) = cell.outcome {
                assert!(TABLE.iter().any(|c| c.outcome == Entry(m)), "{} stands for an entry of the table", m.name());
            }
        }
        assert!(TABLE.iter().filter(|c| matches!(c.outcome, Entry(m) if m.kind() == Kind::Mistake)).count() >= 60);
    }

    #[test]
    fn the_docs_print_the_derivation_as_it_is() {
        let docs = std::fs::read_to_string(crate::assets_dir().join("../docs/mutants.md")).unwrap();
        let table = markdown();
        assert!(docs.contains(&table), "docs/mutants.md, \"The derivation\", must hold scene::derivation::markdown() as it prints:\n{table}");
    }
}
