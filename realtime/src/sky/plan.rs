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

/// The step the sky follows in a frame with the mistakes `inject`: the scene's, or the glass
/// with `sky-after-glass`.
pub fn after(scene_after: Pass, inject: Mutants) -> Pass {
    if inject.has(Mutant::SkyAfterGlass) {
        Pass::Glass
    } else {
        scene_after
    }
}

/// Where the sky goes among the frame's steps `order` (in the order they are drawn, mistakes of
/// order included): right after the last step that comes no later than `after` in the
/// contract's numbering (so a step without draws changes nothing), first when there is none.
pub fn position(after: Pass, order: &[Pass]) -> usize {
    order.iter().rposition(|&p| p <= after).map_or(0, |i| i + 1)
}

/// The sky's plan for `scene` in a frame drawn with `inject` whose steps are `order`; `None`
/// without a sky or in a surface view.
pub fn plan(scene: &Scene, inject: Mutants, view: scene::View, order: &[Pass]) -> Option<SkyPlan> {
    let sky = scene.sky.as_ref().filter(|_| !view.is_surface())?;
    let after = after(sky.after, inject);
    let mut p = SkyPlan {
        after,
        before: position(after, order),
        depth: if inject.has(Mutant::SkyDepthLess) { SkyDepth::Less } else { SkyDepth::LessEqual },
        keeps_translation: inject.has(Mutant::SkyKeepsTranslation),
        faces_swapped: inject.has(Mutant::SkyFacesSwapped),
        flipped: inject.has(Mutant::SkyFlipped),
        face_size: sky.size(),
        pipeline: String::new(),
    };
    p.pipeline = p.label();
    Some(p)
}

impl SkyPlan {
    fn label(&self) -> String {
        let mut s = format!(
            "sky: cube map {0}x{0} per face, depth {1} write off, cull back, no stencil",
            self.face_size,
            match self.depth {
                SkyDepth::LessEqual => "less-equal",
                SkyDepth::Less => "less",
            }
        );
        let injected: Vec<&str> = [
            (self.keeps_translation, "sky-keeps-translation"),
            (self.depth == SkyDepth::Less, "sky-depth-less"),
            (self.after == Pass::Glass, "sky-after-glass"),
            (self.faces_swapped, "sky-faces-swapped"),
            (self.flipped, "sky-flipped"),
        ]
        .into_iter()
        .filter_map(|(on, n)| on.then_some(n))
        .collect();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_follows_the_named_step_in_the_order_drawn() {
        use Pass::*;
        // The stencil scene: after the halo objects, before the glass.
        assert_eq!(position(HaloObjects, &[Opaque, HaloObjects, Glass, Halos]), 2);
        // No halo objects drawn: still before the glass.
        assert_eq!(position(HaloObjects, &[Opaque, Glass]), 1);
        // Glass moved before the opaque objects: the sky comes after the halo objects, so after
        // that glass too.
        assert_eq!(position(HaloObjects, &[Glass, Opaque, HaloObjects, Halos]), 3);
        // The lighting scene: last.
        assert_eq!(position(LightMarkers, &[Opaque, LightMarkers]), 2);
        assert_eq!(position(Glass, &[Opaque, HaloObjects, Glass, Halos]), 3);
    }
}
