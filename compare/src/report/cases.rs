//! What a report case is and who draws it: the cases of a scene (every mode its effects call
//! for, the debug views), which of them a run takes (`CaseSet`, `--shard K/N`), and the
//! renderers the report drives ([`CaseRenderer`]).

use serde::Serialize;

use scene::{Effects, Overrides, Scene, Shading, SpotModel, View};

/// What a renderer gives the report for one case.
pub struct Rendered {
    /// Colour frame, RGBA8.
    pub color: scene::Image,
    /// Mask frame in the shared layout.
    pub masks: scene::Image,
    /// The plan the renderer ran, as JSON.
    pub plan: serde_json::Value,
    /// Seconds spent rendering (not counting set-up shared across cases).
    pub seconds: f64,
    /// The `highlights` region (the reference's, of a lit colour frame; see
    /// [`crate::measure::masks::highlights`]): `None` from the test side and where nothing is lit.
    pub highlights: Option<Vec<bool>>,
    /// The reference colour frame's envelope under the driver's freedom in mipmapped lookups
    /// (`reference::render_envelope`): `None` from the test side and where the scene samples
    /// no mipmapped texture.
    pub envelope: Option<reference::Envelope>,
}

/// Why a [`CaseRenderer`] draws no frame.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The realtime renderer failed.
    #[error(transparent)]
    Realtime(#[from] realtime::Error),
    /// The reference failed.
    #[error(transparent)]
    Reference(#[from] reference::Error),
    /// The realtime capture came back without its mask target.
    #[error("the realtime renderer returned no masks")]
    NoMasks,
    /// The plan does not serialise.
    #[error(transparent)]
    Plan(#[from] serde_json::Error),
    /// Another renderer's own reason (a test double's).
    #[error("{0}")]
    Other(String),
}

/// A renderer the report can drive.
pub trait CaseRenderer {
    /// Short name ("realtime", "reference").
    fn name(&self) -> &'static str;
    /// Renders `view` of `scene` as it stands (overrides applied).
    fn render(&mut self, scene: &Scene, view: View) -> Result<Rendered, RenderError>;
}

/// One case: a scene and the overrides that select its mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Case {
    /// Scene name.
    pub scene: String,
    /// Case name within the scene (`phong-blinn-opengl`, or `default`).
    pub name: String,
    /// Shading override.
    pub shading: Option<Shading>,
    /// Blinn override.
    pub blinn: Option<bool>,
    /// Spot override.
    pub spot: Option<SpotModel>,
    /// What both renderers show (`color`, or a debug view).
    pub view: View,
}

impl Case {
    /// `scene/name`.
    pub fn id(&self) -> String {
        format!("{}/{}", self.scene, self.name)
    }

    /// The overrides that select this case.
    pub fn overrides(&self, size: Option<[u32; 2]>) -> Overrides {
        Overrides { shading: self.shading, blinn: self.blinn, spot: self.spot, size, camera: None, set: vec![] }
    }
}

/// The name of a lit mode, as the cases are named: `phong-blinn-direct3d`, `flat-phong-nospot`.
pub fn mode_name(shading: Shading, blinn: bool, spot: SpotModel) -> String {
    let spot = if spot == SpotModel::Off { "nospot" } else { spot.name() };
    format!("{}-{}-{spot}", shading.name(), if blinn { "blinn" } else { "phong" })
}

/// The cases of a scene: with lit objects, every shading model × both highlight models × the
/// three spot settings (off, OpenGL, Direct3D); otherwise the scene as it is.
pub fn cases_of(scene: &Scene) -> Vec<Case> {
    let effects = Effects::of(scene);
    if effects.lighting.is_none() {
        return vec![Case { scene: scene.name.clone(), name: "default".into(), shading: None, blinn: None, spot: None, view: View::Color }];
    }
    let mut out = vec![];
    for shading in Shading::ALL {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                out.push(Case {
                    scene: scene.name.clone(),
                    name: mode_name(shading, blinn, spot),
                    shading: Some(shading),
                    blinn: Some(blinn),
                    spot: Some(spot),
                    view: View::Color,
                });
            }
        }
    }
    out
}

/// The debug-view cases of a scene: every view but the colour in the scene's own mode (named
/// `view-NAME`); a lit scene's spot views also with each spot model on
/// (`view-spot1-opengl`, …), since with spotlights off they are all white.
pub fn view_cases_of(scene: &Scene) -> Vec<Case> {
    let lit = Effects::of(scene).lighting.is_some();
    let mut out = vec![];
    for view in View::ALL.into_iter().filter(|v| *v != View::Color) {
        if !lit && view.is_lighting() {
            continue;
        }
        out.push(Case { scene: scene.name.clone(), name: format!("view-{view}"), shading: None, blinn: None, spot: None, view });
        if matches!(view, View::Spot(_)) {
            for (spot, name) in [(SpotModel::OpenGl, "opengl"), (SpotModel::Direct3D, "direct3d")] {
                out.push(Case { scene: scene.name.clone(), name: format!("view-{view}-{name}"), shading: None, blinn: None, spot: Some(spot), view });
            }
        }
    }
    out
}

/// Which cases a report runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CaseSet {
    /// Every mode of every scene, and the debug views of the bundled scenes.
    #[default]
    All,
    /// Every mode, no debug views.
    Modes,
    /// Only the debug views (of every scene given).
    Views,
}

/// One shard of a run: the `index`-th (from 1) of `count`, the cases whose position `i` (from 0)
/// in the whole run has `i % count == index - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Shard {
    /// Which shard, 1..=count.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

/// Why a `--shard K/N` does not parse.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum ShardError {
    /// No `/`.
    #[error("expected K/N (e.g. 2/3), got {0:?}")]
    Shape(String),
    /// K or N is not a number.
    #[error("{0:?} is not a number")]
    NotANumber(String),
    /// Not 1 ≤ K ≤ N.
    #[error("shard {index}/{count}: need 1 ≤ K ≤ N")]
    Range {
        /// K.
        index: usize,
        /// N.
        count: usize,
    },
}

impl std::str::FromStr for Shard {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Self, ShardError> {
        let (k, n) = s.split_once('/').ok_or_else(|| ShardError::Shape(s.to_string()))?;
        let number = |t: &str| t.trim().parse::<usize>().map_err(|_| ShardError::NotANumber(t.to_string()));
        let (index, count) = (number(k)?, number(n)?);
        if count == 0 || index == 0 || index > count {
            return Err(ShardError::Range { index, count });
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// Whether the case at position `i` of the whole run is this shard's.
    pub fn takes(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_cover_modes_the_scene_uses() {
        let dir = scene::assets_dir().join("scenes");
        let lighting = scene::load(&dir.join("lighting.toml")).unwrap();
        let ids: Vec<_> = cases_of(&lighting).iter().map(Case::id).collect();
        assert_eq!(ids.len(), 18);
        assert!(ids.contains(&"lighting/gouraud-blinn-direct3d".to_string()));
        let stencil = scene::load(&dir.join("stencil.toml")).unwrap();
        assert_eq!(cases_of(&stencil).iter().map(Case::id).collect::<Vec<_>>(), ["stencil/default"]);
    }

    #[test]
    fn shard_parses_k_of_n() {
        assert_eq!("2/3".parse::<Shard>().unwrap(), Shard { index: 2, count: 3 });
        for bad in ["0/3", "4/3", "1/0", "3", "a/b"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let s = Shard { index: 2, count: 3 };
        assert_eq!((0..7).filter(|i| s.takes(*i)).collect::<Vec<_>>(), [1, 4]);
    }

    #[test]
    fn view_cases_cover_every_view_and_spot_models() {
        let dir = scene::assets_dir().join("scenes");
        let lighting = scene::load(&dir.join("lighting.toml")).unwrap();
        let ids: Vec<_> = view_cases_of(&lighting).iter().map(Case::id).collect();
        // 11 views, and the 3 spot views again with OpenGL and Direct3D spots.
        assert_eq!(ids.len(), 11 + 6, "{ids:?}");
        assert!(ids.contains(&"lighting/view-spot2-direct3d".to_string()) && ids.contains(&"lighting/view-stencil".to_string()));
        let stencil = scene::load(&dir.join("stencil.toml")).unwrap();
        let names: Vec<_> = view_cases_of(&stencil).into_iter().map(|c| c.name).collect();
        assert_eq!(names, ["view-stencil", "view-depth", "view-normals", "view-ids"], "no lighting views without lit objects");
    }
}
