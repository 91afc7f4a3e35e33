//! The sky's draw in a frame plan ([`SkyPlan`]): where it goes among the steps, its depth test,
//! its matrix and the mistakes of the catalogue that change it. Below the frame plan, beside
//! the passes; what the GPU holds of it is [`super::gpu`].

use glam::{DMat3, DMat4};
use scene::mutants::{Mutant, Mutants};
use scene::{Pass, Scene};
use serde::Serialize;

/// The sky's depth test: the contract's less-or-equal, or `sky-depth-less`'s less.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SkyDepth {
    /// Passes at the far plane against the cleared depth 1 (`GL_LEQUAL`).
    LessEqual,
    /// Never passes at the far plane (`sky-depth-less`).
    Less,
}

/// The sky's draw in a frame plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SkyPlan {
    /// The step of the contract it follows (the scene's `after`; `glass` with `sky-after-glass`).
    pub after: Pass,
    /// It is drawn before `passes[before]` of the plan (after all of them when that is their
    /// number).
    pub before: usize,
    /// Depth test.
    pub depth: SkyDepth,
    /// The view's translation kept (`sky-keeps-translation`).
    pub keeps_translation: bool,
    /// +Z and −Z exchanged (`sky-faces-swapped`).
    pub faces_swapped: bool,
    /// Every face flipped vertically (`sky-flipped`).
    pub flipped: bool,
    /// Face size in texels.
    pub face_size: u32,
    /// Its pipeline's label.
    pub pipeline: String,
}

/// The sky's plan for `scene` in a frame drawn with `inject` whose steps are `order`; `None`
/// without a sky or in a surface view.
pub fn plan(scene: &Scene, inject: Mutants, view: scene::View, order: &[Pass]) -> Option<SkyPlan> {
    let sky = scene.sky.as_ref().filter(|_| !view.is_surface())?;
    let after = inject.sky_after(sky.after);
    let injected = [Mutant::SkyKeepsTranslation, Mutant::SkyDepthLess, Mutant::SkyAfterGlass, Mutant::SkyFacesSwapped, Mutant::SkyFlipped].into_iter().filter(|&m| inject.has(m));
    let mut p = SkyPlan {
        after,
        before: scene::sky::position(after, order),
        depth: if inject.has(Mutant::SkyDepthLess) { SkyDepth::Less } else { SkyDepth::LessEqual },
        keeps_translation: inject.has(Mutant::SkyKeepsTranslation),
        faces_swapped: inject.has(Mutant::SkyFacesSwapped),
        flipped: inject.has(Mutant::SkyFlipped),
        face_size: sky.size(),
        pipeline: String::new(),
    };
    p.pipeline = p.label(&injected.map(Mutant::name).collect::<Vec<_>>());
    Some(p)
}

impl SkyPlan {
    /// The pipeline's label, with the names of the sky's mistakes `injected`.
    fn label(&self, injected: &[&str]) -> String {
        let mut s = format!(
            "sky: cube map {0}x{0} per face, depth {1} write off, cull back, no stencil",
            self.face_size,
            match self.depth {
                SkyDepth::LessEqual => "less-equal",
                SkyDepth::Less => "less",
            }
        );
        if !injected.is_empty() {
            s += &format!(" inject {}", injected.join("+"));
        }
        s
    }

    /// `clip_from_cube` of the frame: the projection times `mat4(mat3(view))` (the contract),
    /// or times the whole view (`sky-keeps-translation`).
    pub fn clip_from_cube(&self, scene: &Scene) -> DMat4 {
        let view = scene.camera.view_from_world();
        let view = if self.keeps_translation { view } else { DMat4::from_mat3(DMat3::from_mat4(view)) };
        scene.camera.clip_from_view(scene.aspect()) * view
    }
}
