//! The numbers of a frame a mistake can shift: the scene's values and the annex's constants,
//! each a [`Param`] that `compare explain` may fit and that both renderers draw shifted
//! (`realtime render --set NAME=VALUE`, `reference render --set NAME=VALUE`) through the very
//! code path a scene file takes: a parameter is a value of the [`Scene`], set before the frame
//! is drawn, never a second shading path.
//!
//! Beside the catalogue of mistakes (`crate::mutants`), which names mistakes written as exact
//! alternatives, this is the list of numbers that can be a little off: a spot opening off by a
//! degree, a shininess slider mapped to the wrong range, the Direct3D band's exponent misread,
//! a halo or a glass alpha slightly off, the camera one wheel step away. Each parameter has its
//! range, its unit and the effect it belongs to ([`Param::effect`]), so that only what a scene
//! calls for is fitted ([`Param::of`]: no spot parameter without spots, no glass alpha without
//! glass).
//!
//! A colour is fitted by its brightness: the value of `material.diffuse` is the material's
//! brightest diffuse channel (0.8 for `[0.8, 0.8, 0.8]`), and setting it scales the three
//! channels together (a term scaled by a factor meant for another, a slider's range). The
//! annex's constants live in [`Formula`], the scene's [`Scene::formula`], whose default is the
//! statement's.

use crate::camera::CameraRig;
use crate::model::{MaterialKind, Role, Scene};
use crate::mutants::{Effect, Mutant};
use crate::shading::SpotModel;
// The annex's constants, also at their old path here (`scene::params::Formula`).
pub use crate::formula::Formula;

/// A colour term of the lit material.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Term {
    /// `mat.emission`.
    Emission,
    /// `mat.ambient`.
    Ambient,
    /// `mat.diffuse`.
    Diffuse,
    /// `mat.specular`.
    Specular,
}

/// A colour of a light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightTerm {
    /// Its ambient colour.
    Ambient,
    /// Its diffuse colour (also the marker's).
    Diffuse,
    /// Its specular colour.
    Specular,
}

/// One number of a frame that `compare explain` may fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Param {
    /// The global ambient `light_model_ambient` (its brightest channel).
    GlobalAmbient,
    /// A colour term of the lit material (its brightest channel).
    Material(Term),
    /// The material's shininess.
    Shininess,
    /// A light's colour (its brightest channel): light 0, 1 or 2.
    LightColour(usize, LightTerm),
    /// A light's position along axis 0 (x), 1 (y) or 2 (z), world units.
    LightPosition(usize, usize),
    /// A light's orientation angle `a` (0) or `b` (1), degrees (`Ry(b)·Rx(a)·(0, −1, 0)`).
    LightOrientation(usize, usize),
    /// The spot opening δ, degrees.
    SpotOpening,
    /// The spot exponent c.
    SpotExponent,
    /// The Direct3D outer cone's exponent constant (1.01).
    D3dExponentBase,
    /// The Direct3D outer cone's exponent factor of c (½).
    D3dExponentSlope,
    /// The alpha-discard threshold (0.3).
    AlphaThreshold,
    /// A bias added to the mipmapped textures' level of detail (0).
    LodBias,
    /// Every halo's thickness (0.1).
    HaloThickness,
    /// The glass materials' alpha factor (1: the texture's alpha as it is).
    GlassAlpha,
    /// The orbit camera's yaw, degrees.
    CameraYaw,
    /// The orbit camera's pitch, degrees.
    CameraPitch,
    /// The orbit camera's wheel level (whole steps).
    CameraScroll,
    /// The vertical field of view, degrees.
    CameraFov,
}

/// What of a frame a parameter changes: the layer a hypothesis with it renders again.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reach {
    /// The shading of lit surfaces and of the light markers (their colour is a light's).
    Shading,
    /// The alpha test's threshold.
    AlphaTest,
    /// The halo meshes.
    HaloMeshes,
    /// The glass's blend.
    Glass,
    /// Everything (a light that moves moves its marker; the camera).
    Frame,
}

/// Why `--set NAME=VALUE` does not apply.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// No parameter of that name.
    #[error("no parameter {name:?}; one of: {all}", name = .0, all = Param::names().join(", "))]
    Unknown(String),
    /// Not `NAME=VALUE` with a finite number.
    #[error("expected NAME=VALUE with a number, e.g. spot.opening=19, got {0:?}")]
    Shape(String),
    /// The scene has nothing this parameter sets.
    #[error("{param} does not apply to scene {scene:?} ({why})")]
    NotInScene {
        /// The parameter.
        param: String,
        /// The scene.
        scene: String,
        /// What it lacks.
        why: &'static str,
    },
    /// The value is outside the parameter's range.
    #[error("{param} = {value} is outside its range {lo}..={hi}")]
    Range {
        /// The parameter.
        param: String,
        /// The value given.
        value: f64,
        /// Lowest value.
        lo: f64,
        /// Highest value.
        hi: f64,
    },
}

const AXES: [&str; 3] = ["x", "y", "z"];
const ANGLES: [&str; 2] = ["a", "b"];

fn brightest(c: [f64; 3]) -> f64 {
    c.into_iter().fold(0.0, f64::max)
}

fn scale_to(c: &mut [f64; 3], v: f64) {
    let m = brightest(*c);
    if m > 0.0 {
        *c = c.map(|x| x * v / m);
    }
}

impl Param {
    /// Every parameter a scene with three lights can have, in a stable order (lighting, spots,
    /// maps, halos, glass, camera).
    pub fn every() -> Vec<Param> {
        use Param::*;
        let mut v = vec![GlobalAmbient, Material(Term::Emission), Material(Term::Ambient), Material(Term::Diffuse), Material(Term::Specular), Shininess];
        for l in 0..3 {
            v.extend([LightTerm::Ambient, LightTerm::Diffuse, LightTerm::Specular].map(|t| LightColour(l, t)));
            v.extend((0..3).map(|a| LightPosition(l, a)));
        }
        v.extend([SpotOpening, SpotExponent, D3dExponentBase, D3dExponentSlope]);
        for l in 0..3 {
            v.extend((0..2).map(|a| LightOrientation(l, a)));
        }
        v.extend([AlphaThreshold, LodBias, HaloThickness, GlassAlpha, CameraYaw, CameraPitch, CameraScroll, CameraFov]);
        v
    }

    /// Every parameter's name.
    pub fn names() -> Vec<String> {
        Param::every().into_iter().map(|p| p.name()).collect()
    }

    /// The parameters that can change a frame of `scene` as it stands (its overrides
    /// applied), in [`Param::every`]'s order.
    pub fn of(scene: &Scene) -> Vec<Param> {
        Param::every().into_iter().filter(|p| p.why_not(scene).is_none()).collect()
    }

    /// Its name (`--set NAME=VALUE`): `spot.opening`, `light2.diffuse`, `camera.yaw`, …
    pub fn name(self) -> String {
        use Param::*;
        let term = |t: LightTerm| match t {
            LightTerm::Ambient => "ambient",
            LightTerm::Diffuse => "diffuse",
            LightTerm::Specular => "specular",
        };
        match self {
            GlobalAmbient => "global-ambient".into(),
            Material(t) => format!(
                "material.{}",
                match t {
                    Term::Emission => "emission",
                    Term::Ambient => "ambient",
                    Term::Diffuse => "diffuse",
                    Term::Specular => "specular",
                }
            ),
            Shininess => "material.shininess".into(),
            LightColour(l, t) => format!("light{}.{}", l + 1, term(t)),
            LightPosition(l, a) => format!("light{}.{}", l + 1, AXES[a]),
            LightOrientation(l, a) => format!("light{}.orientation.{}", l + 1, ANGLES[a]),
            SpotOpening => "spot.opening".into(),
            SpotExponent => "spot.exponent".into(),
            D3dExponentBase => "d3d.exponent-base".into(),
            D3dExponentSlope => "d3d.exponent-slope".into(),
            AlphaThreshold => "alpha-threshold".into(),
            LodBias => "lod-bias".into(),
            HaloThickness => "halo.thickness".into(),
            GlassAlpha => "glass.alpha".into(),
            CameraYaw => "camera.yaw".into(),
            CameraPitch => "camera.pitch".into(),
            CameraScroll => "camera.scroll".into(),
            CameraFov => "camera.fov".into(),
        }
    }

    /// The parameter called `name`.
    pub fn parse(name: &str) -> Result<Param, ParamError> {
        Param::every().into_iter().find(|p| p.name() == name).ok_or_else(|| ParamError::Unknown(name.to_owned()))
    }

    /// Parses `NAME=VALUE` (a clap value parser).
    pub fn parse_setting(s: &str) -> Result<(Param, f64), ParamError> {
        let (n, v) = s.split_once('=').ok_or_else(|| ParamError::Shape(s.to_owned()))?;
        let v: f64 = v.trim().parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| ParamError::Shape(s.to_owned()))?;
        Ok((Param::parse(n.trim())?, v))
    }

    /// What it is, in words.
    pub fn what(self) -> &'static str {
        use Param::*;
        match self {
            GlobalAmbient => "the global ambient light_model_ambient (brightest channel)",
            Material(Term::Emission) => "the material's emission (brightest channel)",
            Material(Term::Ambient) => "the material's ambient reflectance (brightest channel)",
            Material(Term::Diffuse) => "the material's diffuse reflectance (brightest channel)",
            Material(Term::Specular) => "the material's specular reflectance (brightest channel)",
            Shininess => "the material's shininess (the highlight's exponent)",
            LightColour(_, LightTerm::Ambient) => "a light's ambient colour (brightest channel)",
            LightColour(_, LightTerm::Diffuse) => "a light's diffuse colour (brightest channel; its marker's colour)",
            LightColour(_, LightTerm::Specular) => "a light's specular colour (brightest channel)",
            LightPosition(..) => "a light's position (world units; its marker moves with it)",
            LightOrientation(..) => "a light's orientation angle (the spot axis Ry(b)·Rx(a)·(0, −1, 0))",
            SpotOpening => "the spot opening δ",
            SpotExponent => "the spot exponent c",
            D3dExponentBase => "the constant 1.01 of the Direct3D outer cone cosδ^(1.01 + c/2)",
            D3dExponentSlope => "the factor ½ of c in the Direct3D outer cone cosδ^(1.01 + c/2)",
            AlphaThreshold => "the alpha-discard threshold",
            LodBias => "a bias on the mipmapped textures' level of detail (in levels)",
            HaloThickness => "the halos' inflation along the normal",
            GlassAlpha => "a factor on the glass's alpha (its texture's)",
            CameraYaw => "the camera's yaw",
            CameraPitch => "the camera's pitch",
            CameraScroll => "the camera's wheel level (distance = level × 0.75)",
            CameraFov => "the camera's vertical field of view",
        }
    }

    /// Its unit as a value is written after it (`°`, or empty).
    pub fn unit(self) -> &'static str {
        use Param::*;
        match self {
            LightOrientation(..) | SpotOpening | CameraYaw | CameraPitch | CameraFov => "°",
            _ => "",
        }
    }

    /// The effect it belongs to (the camera's: [`Param::region`] is the whole frame).
    pub fn effect(self) -> Option<Effect> {
        use Param::*;
        match self {
            GlobalAmbient | Material(_) | Shininess | LightColour(..) | LightPosition(..) | LightOrientation(..) | SpotOpening | SpotExponent | D3dExponentBase
            | D3dExponentSlope => Some(Effect::Lighting),
            AlphaThreshold | LodBias => Some(Effect::Maps),
            HaloThickness => Some(Effect::Halos),
            GlassAlpha => Some(Effect::Glass),
            CameraYaw | CameraPitch | CameraScroll | CameraFov => None,
        }
    }

    /// The report region where it shows: its effect's (`highlights` for the highlight's
    /// numbers: the shininess and the specular colours), or `all` for the camera.
    pub fn region(self) -> &'static str {
        use Param::*;
        match self {
            Shininess | Material(Term::Specular) | LightColour(_, LightTerm::Specular) => "highlights",
            // A mipmapped texture may be an unlit object's (the stencil scene's ground).
            LodBias => "all",
            _ => self.effect().map_or("all", Effect::region),
        }
    }

    /// The requirements of the statement's grid a build breaks when this number is off (read,
    /// as the catalogue's, from the entry of the catalogue that moves the same number: the
    /// material's numbers and the global ambient that multiplies one from `shininess-90pct`,
    /// E20; the spot's from `opengl-no-exponent`), or none: a number the statement leaves to
    /// the scene or to the capture (a light's colour and place, the camera) or to the driver
    /// (the level-of-detail bias).
    pub fn requirements(self) -> Vec<&'static str> {
        use Param::*;
        let like = match self {
            // The material's numbers, and the global ambient that only ever multiplies one.
            GlobalAmbient | Material(_) | Shininess => Mutant::Shininess90pct,
            // A spot off by a number is a spot implemented wrong (E17), as annex B.2 writes it.
            SpotOpening | SpotExponent => Mutant::OpenglNoExponent,
            D3dExponentBase | D3dExponentSlope => Mutant::D3dExponentNoHalf,
            AlphaThreshold => Mutant::AlphaThreshold05,
            HaloThickness => Mutant::HaloScaledNotInflated,
            GlassAlpha => Mutant::GlassBlendAdditive,
            LightColour(..) | LightPosition(..) | LightOrientation(..) | LodBias | CameraYaw | CameraPitch | CameraScroll | CameraFov => return vec![],
        };
        like.requirements()
    }

    /// What it changes.
    pub fn reach(self) -> Reach {
        use Param::*;
        match self {
            GlobalAmbient | Material(_) | Shininess | LightColour(..) | LightOrientation(..) | SpotOpening | SpotExponent | D3dExponentBase | D3dExponentSlope => Reach::Shading,
            AlphaThreshold => Reach::AlphaTest,
            HaloThickness => Reach::HaloMeshes,
            GlassAlpha => Reach::Glass,
            // Every textured surface, lit or not: a new frame.
            LightPosition(..) | LodBias | CameraYaw | CameraPitch | CameraScroll | CameraFov => Reach::Frame,
        }
    }

    /// The step below which a frame drawn by a GPU cannot tell two values apart, whatever the
    /// reference: the alpha threshold is compared with alpha filtered from an 8-bit texture,
    /// which the GPU computes in 8-bit steps (lavapipe's filtering; most hardware's
    /// sub-texel weights), so a frame places it to 1/255. 0 for the others (their frames tell
    /// finer than the search's noise floor).
    pub fn resolution(self) -> f64 {
        match self {
            Param::AlphaThreshold => 1.0 / 255.0,
            _ => 0.0,
        }
    }

    /// Whether it takes whole values only (the wheel level).
    pub fn whole(self) -> bool {
        self == Param::CameraScroll
    }

    /// Why it cannot change a frame of `scene`, if it cannot.
    pub fn why_not(self, scene: &Scene) -> Option<&'static str> {
        use Param::*;
        let e = crate::Effects::of(scene);
        let lit = e.lighting.is_some();
        let l = scene.lighting.as_ref();
        let spot = e.lighting.map(|l| l.spot);
        let orbit = matches!(scene.camera.rig, CameraRig::Orbit { .. });
        let no = |ok: bool, why| if ok { None } else { Some(why) };
        match self {
            GlobalAmbient => no(lit && l.is_some_and(|l| brightest(l.global_ambient) > 0.0), "no lit object, or no global ambient"),
            Material(t) => no(
                lit && l.is_some_and(|l| {
                    let m = &l.material;
                    brightest(match t {
                        Term::Emission => m.emission,
                        Term::Ambient => m.ambient,
                        Term::Diffuse => m.diffuse,
                        Term::Specular => m.specular,
                    }) > 0.0
                }),
                "no lit object, or the term is black",
            ),
            Shininess => no(lit, "no lit object"),
            LightColour(i, t) => no(
                lit && l.is_some_and(|l| {
                    l.lights.get(i).is_some_and(|li| {
                        brightest(match t {
                            LightTerm::Ambient => li.ambient,
                            LightTerm::Diffuse => li.diffuse,
                            LightTerm::Specular => li.specular,
                        }) > 0.0
                    })
                }),
                "no lit object, or the light's colour is black",
            ),
            LightPosition(i, _) => no(lit && l.is_some_and(|l| i < l.lights.len()), "no lit object"),
            LightOrientation(i, _) => no(spot.is_some_and(|s| s != SpotModel::Off) && l.is_some_and(|l| i < l.lights.len()), "no spotlights"),
            SpotOpening | SpotExponent => no(spot.is_some_and(|s| s != SpotModel::Off), "no spotlights"),
            D3dExponentBase | D3dExponentSlope => no(spot == Some(SpotModel::Direct3D), "no Direct3D spotlights"),
            AlphaThreshold => no(Mutant::AlphaThreshold05.applies_to(scene), "no texture that can discard"),
            LodBias => no(
                scene.visible_objects().any(|(i, _)| {
                    let t = match scene.material_of(i).kind {
                        MaterialKind::Lit { diffuse_map, specular_map } => diffuse_map.into_iter().chain(specular_map).collect::<Vec<_>>(),
                        MaterialKind::Unlit { texture, .. } => texture.into_iter().collect(),
                    };
                    t.into_iter().any(|t| scene.textures[t].sampler.uses_lod())
                }),
                "no mipmapped texture",
            ),
            HaloThickness => no(!e.halos.is_empty(), "no halos"),
            GlassAlpha => no(!e.glass.is_empty(), "no glass"),
            CameraYaw | CameraPitch | CameraScroll => no(orbit, "the camera is fixed, not an orbit"),
            CameraFov => None,
        }
    }

    /// Its value in `scene` (`None` where it does not apply).
    pub fn get(self, scene: &Scene) -> Option<f64> {
        use Param::*;
        if self.why_not(scene).is_some() {
            return None;
        }
        let l = scene.lighting.as_ref();
        let light = |i: usize| l.map(|l| &l.lights[i]);
        Some(match self {
            GlobalAmbient => brightest(l?.global_ambient),
            Material(t) => {
                let m = &l?.material;
                brightest(match t {
                    Term::Emission => m.emission,
                    Term::Ambient => m.ambient,
                    Term::Diffuse => m.diffuse,
                    Term::Specular => m.specular,
                })
            }
            Shininess => l?.material.shininess,
            LightColour(i, t) => {
                let li = light(i)?;
                brightest(match t {
                    LightTerm::Ambient => li.ambient,
                    LightTerm::Diffuse => li.diffuse,
                    LightTerm::Specular => li.specular,
                })
            }
            LightPosition(i, a) => light(i)?.position[a],
            LightOrientation(i, a) => light(i)?.orientation[a],
            SpotOpening => l?.spot_opening,
            SpotExponent => l?.spot_exponent,
            D3dExponentBase => scene.formula.d3d_exponent_base,
            D3dExponentSlope => scene.formula.d3d_exponent_slope,
            AlphaThreshold => scene.formula.alpha_threshold,
            LodBias => scene.formula.lod_bias,
            HaloThickness => scene.objects.iter().find_map(|o| o.halo.map(|h| h.thickness))?,
            GlassAlpha => scene.objects.iter().filter(|o| o.role == Role::Glass).find_map(|o| match scene.materials[o.material].kind {
                MaterialKind::Unlit { color, .. } => Some(color[3]),
                MaterialKind::Lit { .. } => None,
            })?,
            CameraYaw | CameraPitch | CameraScroll => match scene.camera.rig {
                CameraRig::Orbit { yaw, pitch, scroll_level, .. } => match self {
                    CameraYaw => yaw,
                    CameraPitch => pitch,
                    _ => scroll_level as f64,
                },
                CameraRig::Fixed { .. } => return None,
            },
            CameraFov => scene.camera.fov_y_degrees,
        })
    }

    /// The range it is searched and set in, for a scene where its value is `v`.
    pub fn range(self, v: f64) -> (f64, f64) {
        use Param::*;
        match self {
            GlobalAmbient | Material(_) | LightColour(..) => (0.0, (4.0 * v).max(1.0)),
            Shininess => (1.0, (4.0 * v).max(256.0)),
            LightPosition(..) => (v - 3.0, v + 3.0),
            LightOrientation(..) => (v - 45.0, v + 45.0),
            SpotOpening => (0.5, 89.5),
            SpotExponent => (0.0, (4.0 * v).max(16.0)),
            D3dExponentBase => (0.5, 2.0),
            D3dExponentSlope => (0.0, 2.0),
            // The reference installs its alpha tests for thresholds up to 0.5
            // (`reference::mistakes::mesh::HIGHEST_ALPHA_THRESHOLD`).
            AlphaThreshold => (0.0, 0.5),
            LodBias => (-2.0, 2.0),
            HaloThickness => (0.0, (4.0 * v).max(0.4)),
            GlassAlpha => (0.5, 3.0),
            CameraYaw => (v - 30.0, v + 30.0),
            CameraPitch => ((v - 30.0).max(-89.0), (v + 30.0).min(89.0)),
            CameraScroll => (2.0, 12.0),
            CameraFov => (10.0, 150.0),
        }
    }

    /// A step of the size of a realistic small error, from which the search starts.
    pub fn step(self, v: f64) -> f64 {
        use Param::*;
        match self {
            GlobalAmbient | Material(_) | LightColour(..) | HaloThickness => 0.05 * v.abs().max(0.02),
            Shininess => 0.05 * v.max(1.0),
            LightPosition(..) => 0.1,
            LightOrientation(..) | SpotOpening | CameraYaw | CameraPitch | CameraFov => 1.0,
            SpotExponent => 0.25 * v.max(1.0),
            D3dExponentBase | D3dExponentSlope => 0.05,
            AlphaThreshold => 0.02,
            LodBias => 0.25,
            GlassAlpha => 0.05,
            CameraScroll => 1.0,
        }
    }

    /// Sets it to `v` in `scene` (a scene where it applies, `v` within its range).
    pub fn set(self, scene: &mut Scene, v: f64) -> Result<(), ParamError> {
        use Param::*;
        let Some(now) = self.get(scene) else {
            return Err(ParamError::NotInScene { param: self.name(), scene: scene.name.clone(), why: self.why_not(scene).unwrap_or("it is not in the scene") });
        };
        let (lo, hi) = self.range(now);
        if !(lo..=hi).contains(&v) || (self.whole() && v.fract() != 0.0) {
            return Err(ParamError::Range { param: self.name(), value: v, lo, hi });
        }
        let l = scene.lighting.as_mut();
        match self {
            GlobalAmbient => scale_to(&mut l.expect("applies").global_ambient, v),
            Material(t) => {
                let m = &mut l.expect("applies").material;
                scale_to(
                    match t {
                        Term::Emission => &mut m.emission,
                        Term::Ambient => &mut m.ambient,
                        Term::Diffuse => &mut m.diffuse,
                        Term::Specular => &mut m.specular,
                    },
                    v,
                )
            }
            Shininess => l.expect("applies").material.shininess = v,
            LightColour(i, t) => {
                let li = &mut l.expect("applies").lights[i];
                scale_to(
                    match t {
                        LightTerm::Ambient => &mut li.ambient,
                        LightTerm::Diffuse => &mut li.diffuse,
                        LightTerm::Specular => &mut li.specular,
                    },
                    v,
                )
            }
            LightPosition(i, a) => l.expect("applies").lights[i].position[a] = v,
            LightOrientation(i, a) => l.expect("applies").lights[i].orientation[a] = v,
            SpotOpening => l.expect("applies").spot_opening = v,
            SpotExponent => l.expect("applies").spot_exponent = v,
            D3dExponentBase => scene.formula.d3d_exponent_base = v,
            D3dExponentSlope => scene.formula.d3d_exponent_slope = v,
            AlphaThreshold => scene.formula.alpha_threshold = v,
            LodBias => scene.formula.lod_bias = v,
            HaloThickness => scene.objects.iter_mut().filter_map(|o| o.halo.as_mut()).for_each(|h| h.thickness = v),
            GlassAlpha => {
                let glass: Vec<usize> = scene.objects.iter().filter(|o| o.role == Role::Glass).map(|o| o.material).collect();
                for m in glass {
                    if let MaterialKind::Unlit { color, .. } = &mut scene.materials[m].kind {
                        color[3] = v;
                    }
                }
            }
            CameraYaw | CameraPitch | CameraScroll => {
                if let CameraRig::Orbit { yaw, pitch, scroll_level, .. } = &mut scene.camera.rig {
                    match self {
                        CameraYaw => *yaw = v,
                        CameraPitch => *pitch = v,
                        _ => *scroll_level = v as u32,
                    }
                }
                scene.sync_player();
            }
            CameraFov => scene.camera.fov_y_degrees = v,
        }
        Ok(())
    }

    /// `value` written with `digits` decimals and the unit: `19.0°`, `0.72`.
    pub fn format(self, value: f64, digits: usize) -> String {
        format!("{value:.digits$}{}", self.unit())
    }
}

impl std::fmt::Display for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

/// Applies `settings` (`--set NAME=VALUE`, in order) to `scene`.
pub fn apply(settings: &[(Param, f64)], scene: &mut Scene) -> Result<(), ParamError> {
    settings.iter().try_for_each(|&(p, v)| p.set(scene, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bundled(name: &str) -> Scene {
        crate::load(&crate::assets_dir().join("scenes").join(name)).unwrap()
    }

    #[test]
    fn a_number_off_breaks_the_requirement_that_governs_it() {
        // E20: "the material's properties are used correctly"; E17 and annex B.2: the spots.
        assert_eq!(Param::Shininess.requirements(), ["E20"]);
        assert_eq!(Param::Material(Term::Diffuse).requirements(), ["E20"]);
        assert_eq!(Param::SpotOpening.requirements(), ["E17", "B.2"]);
        assert!(Param::D3dExponentSlope.requirements().contains(&"B.2"));
        // The capture's numbers and the driver's break nothing of the grid.
        for p in [Param::CameraYaw, Param::CameraScroll, Param::LodBias, Param::LightPosition(0, 1)] {
            assert!(p.requirements().is_empty(), "{p}");
        }
    }

    #[test]
    fn names_are_unique_and_parse_back() {
        let all = Param::every();
        let mut names = Param::names();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len());
        for p in all {
            assert_eq!(Param::parse(&p.name()), Ok(p));
        }
        assert_eq!(Param::parse_setting("spot.opening = 19.5"), Ok((Param::SpotOpening, 19.5)));
        for bad in ["spot.opening", "spot.opening=x", "spot.opening=inf", "nope=1"] {
            assert!(Param::parse_setting(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn only_what_the_scene_calls_for() {
        let mut s = bundled("lighting.toml");
        let names = |s: &Scene| Param::of(s).into_iter().map(Param::name).collect::<Vec<_>>();
        let n = names(&s);
        assert!(n.contains(&"material.diffuse".to_owned()) && n.contains(&"light3.z".to_owned()));
        assert!(!n.iter().any(|p| p.starts_with("spot.") || p.starts_with("d3d.") || p.contains("orientation")), "spotlights are off: {n:?}");
        assert!(!n.contains(&"material.emission".to_owned()), "a black emission has nothing to scale");
        assert!(!n.contains(&"halo.thickness".to_owned()) && !n.contains(&"glass.alpha".to_owned()));
        assert!(!n.contains(&"lod-bias".to_owned()), "the lightmaps are not mipmapped: {n:?}");
        crate::Overrides { spot: Some(SpotModel::OpenGl), ..Default::default() }.apply(&mut s).unwrap();
        let n = names(&s);
        assert!(n.contains(&"spot.opening".to_owned()) && n.contains(&"light1.orientation.b".to_owned()) && !n.contains(&"d3d.exponent-base".to_owned()));
        crate::Overrides { spot: Some(SpotModel::Direct3D), ..Default::default() }.apply(&mut s).unwrap();
        assert!(names(&s).contains(&"d3d.exponent-slope".to_owned()));
        let n = names(&bundled("stencil.toml"));
        assert!(n.contains(&"halo.thickness".to_owned()) && n.contains(&"glass.alpha".to_owned()) && n.contains(&"camera.scroll".to_owned()));
        assert!(n.contains(&"lod-bias".to_owned()), "the stencil scene's ground is mipmapped");
        assert!(!n.iter().any(|p| p.starts_with("material.") || p.starts_with("light")), "nothing is lit: {n:?}");
    }

    #[test]
    fn set_changes_the_scene_value_and_get_reads_it_back() {
        let mut s = bundled("lighting.toml");
        crate::Overrides { spot: Some(SpotModel::Direct3D), ..Default::default() }.apply(&mut s).unwrap();
        for p in Param::of(&s) {
            let v = p.get(&s).unwrap();
            let (lo, hi) = p.range(v);
            assert!(lo <= v && v <= hi, "{p}: the scene's value {v} is in its range {lo}..{hi}");
            let w = if p.whole() { v + 1.0 } else { v + 0.5 * p.step(v) };
            let mut t = s.clone();
            p.set(&mut t, w).unwrap();
            assert!((p.get(&t).unwrap() - w).abs() < 1e-12, "{p}");
        }
        // A colour keeps its hue: light 1's diffuse [1, 0.2, 0.2] at 0.5 is [0.5, 0.1, 0.1].
        let mut t = s.clone();
        Param::LightColour(0, LightTerm::Diffuse).set(&mut t, 0.5).unwrap();
        let d = t.lighting.as_ref().unwrap().lights[0].diffuse;
        assert!((d[0] - 0.5).abs() < 1e-15 && (d[1] - 0.1).abs() < 1e-15 && (d[2] - 0.1).abs() < 1e-15, "{d:?}");
        assert!(matches!(Param::SpotOpening.set(&mut t, 95.0), Err(ParamError::Range { .. })));
        assert!(matches!(Param::HaloThickness.set(&mut t, 0.2), Err(ParamError::NotInScene { .. })));
    }

    #[test]
    fn the_camera_moves_the_player_with_it() {
        let mut s = bundled("stencil.toml");
        let player = s.player.unwrap();
        let before = s.objects[player].transform.rotation[1];
        Param::CameraYaw.set(&mut s, 100.0).unwrap();
        assert_eq!(s.objects[player].transform.rotation[1], before + 10.0);
        assert!(Param::CameraScroll.set(&mut s, 7.5).is_err(), "whole steps only");
        Param::CameraScroll.set(&mut s, 7.0).unwrap();
        assert_eq!(Param::CameraScroll.get(&s), Some(7.0));
    }
}
