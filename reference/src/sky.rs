//! The reference's own cube-map lookup, as the original's OpenGL samples its skybox: the face
//! chosen by the major axis and its `(s, t)` by the OpenGL 4.6 core specification's table 8.19
//! ([`select`]), each face then filtered on its own and clamped to its edge texels — OpenGL
//! without `GL_TEXTURE_CUBE_MAP_SEAMLESS`, which the original never enables ([`SkyLookup`]).
//! (The GPU behind the realtime renderer filters across faces: `docs/frame-contract.md`, "The
//! sky", measures the difference.)
//!
//! Also here, what the pass order and the catalogue's mistakes make of the sky: where in the
//! order it is drawn ([`SkyLookup::ready`]), its depth test, its matrix (the view's
//! translation kept: a unit cube at the world's origin, [`exit_point`]) and its faces' order
//! and orientation.

use glam::{DMat3, DVec3};
use scene::mutants::{Mutant, Mutants};
use scene::{Pass, Scene, Texture};

/// Face index (OpenGL's order: +X, −X, +Y, −Y, +Z, −Z) and `(s, t)` of the direction `d`, by
/// table 8.19: `s = (sc/|ma| + 1)/2`, `t = (tc/|ma| + 1)/2`. Ties of the major axis (a
/// direction exactly on a cube edge) go to x, then y. `None` for the zero vector or a
/// direction that is not finite.
pub fn select(d: DVec3) -> Option<(usize, f64, f64)> {
    let a = d.abs();
    if !(d.is_finite() && a.max_element() > 0.0) {
        return None;
    }
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 {
            (0, -d.z, -d.y, a.x)
        } else {
            (1, d.z, -d.y, a.x)
        }
    } else if a.y >= a.z {
        if d.y >= 0.0 {
            (2, d.x, d.z, a.y)
        } else {
            (3, d.x, -d.z, a.y)
        }
    } else if d.z >= 0.0 {
        (4, d.x, -d.y, a.z)
    } else {
        (5, -d.x, -d.y, a.z)
    };
    Some((face, (sc / ma + 1.0) / 2.0, (tc / ma + 1.0) / 2.0))
}

/// Where a ray from `eye` along `d` leaves the cube `[−1, 1]³` (the slab test's far
/// intersection), if it meets the cube in front of the eye: what a sky drawn with the view's
/// translation kept shows (its faces face inwards, so only the side the ray leaves through is
/// front-facing).
pub fn exit_point(eye: DVec3, d: DVec3) -> Option<DVec3> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        let (o, v) = (eye[k], d[k]);
        if v == 0.0 {
            if !(-1.0..=1.0).contains(&o) {
                return None;
            }
            continue;
        }
        let (a, b) = ((-1.0 - o) / v, (1.0 - o) / v);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t1 >= t0.max(0.0) && t1 > 0.0).then(|| eye + d * t1)
}

/// The sky of a frame as the reference looks it up: the faces in the order the build uploads
/// them, their sampler, and what the catalogue's mistakes change.
pub struct SkyLookup {
    /// The six faces, each a texture with the sky's sampler (no mipmaps, clamp to edge), in
    /// the order they are looked up (+Z and −Z exchanged with `sky-faces-swapped`).
    faces: Vec<Texture>,
    /// `world_from_view`'s rotation: a view-space ray direction to the world's.
    world_from_view: DMat3,
    /// The eye, for `sky-keeps-translation`.
    eye: DVec3,
    /// `sky-keeps-translation`.
    keeps_translation: bool,
    /// `sky-flipped`.
    flipped: bool,
    /// `sky-depth-less`: the sky never passes its depth test.
    pub never_drawn: bool,
    /// The steps drawn before the sky, in a frame of these mistakes, as a set of
    /// [`step_bit`]s.
    drawn_after: u8,
}

/// Step `pass` in a set of steps (bit `step − 1`).
pub fn step_bit(pass: Pass) -> u8 {
    1 << (pass.step() - 1)
}

impl SkyLookup {
    /// The sky of `scene`'s frame with `mistakes` (none without a sky).
    pub fn new(scene: &Scene, mistakes: Mutants) -> Option<SkyLookup> {
        let sky = scene.sky.as_ref()?;
        let order = if mistakes.has(Mutant::SkyFacesSwapped) { scene::sky::SWAPPED_Z } else { [0, 1, 2, 3, 4, 5] };
        // Level 0 alone: a sky face has no mipmaps (`Sky::sampler`), and its chain, built for
        // every frame, was most of a small frame's time.
        debug_assert!(!sky.sampler().uses_lod());
        let faces = order.iter().map(|&k| Texture { name: scene::sky::FACE_NAMES[k].to_owned(), levels: vec![sky.faces[k].clone()], source: None, sampler: sky.sampler() }).collect();
        let view = scene.camera.view_from_world();
        // The steps in the order a frame with these mistakes draws them (the realtime renderer
        // orders its plan the same way), and the sky after the step it follows.
        let mut steps: Vec<(Pass, ())> = Pass::ALL.iter().map(|&p| (p, ())).collect();
        mistakes.change_order(&mut steps);
        let steps: Vec<Pass> = steps.into_iter().map(|(p, _)| p).collect();
        let at = scene::sky::position(mistakes.sky_after(sky.after), &steps);
        Some(SkyLookup {
            faces,
            world_from_view: DMat3::from_mat4(view).transpose(),
            eye: scene.camera.eye(),
            keeps_translation: mistakes.has(Mutant::SkyKeepsTranslation),
            flipped: mistakes.has(Mutant::SkyFlipped),
            never_drawn: mistakes.has(Mutant::SkyDepthLess),
            drawn_after: steps[..at].iter().map(|&p| step_bit(p)).fold(0, |a, b| a | b),
        })
    }

    /// Whether the sky is drawn once the steps `done` (a set of [`step_bit`]s) are: every step
    /// drawn before it is among them.
    pub fn ready(&self, done: u8) -> bool {
        done & self.drawn_after == self.drawn_after
    }

    /// The face and `(s, t)` the view-space ray direction `view_dir` looks up, or `None` where a
    /// sky with the view's translation kept is not drawn.
    fn looked_up(&self, view_dir: DVec3) -> Option<(usize, f64, f64)> {
        let d = self.world_from_view * view_dir;
        let d = if self.keeps_translation { exit_point(self.eye, d)? } else { d };
        select(d)
    }

    /// Whether the sky covers a sample whose view-space ray direction is `view_dir`.
    pub fn covers(&self, view_dir: DVec3) -> bool {
        self.looked_up(view_dir).is_some()
    }

    /// The sky's colour (`texel.rgb`) for the view-space ray direction `view_dir`, or `None`
    /// where a sky with the view's translation kept is not drawn.
    pub fn color(&self, view_dir: DVec3) -> Option<[f64; 3]> {
        let (face, s, t) = self.looked_up(view_dir)?;
        let t = if self.flipped { 1.0 - t } else { t };
        let c = crate::textures::sample(&self.faces[face], [s, t], 0.0);
        Some([c[0], c[1], c[2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_point_is_the_far_side_of_the_cube() {
        // From (0, 0, 5) looking down −Z: in at z = 1, out at z = −1.
        assert_eq!(exit_point(DVec3::new(0.0, 0.0, 5.0), -DVec3::Z), Some(DVec3::new(0.0, 0.0, -1.0)));
        // From inside, the point ahead.
        assert_eq!(exit_point(DVec3::ZERO, DVec3::X), Some(DVec3::X));
        // Missing it, or with the cube behind.
        assert_eq!(exit_point(DVec3::new(0.0, 3.0, 5.0), -DVec3::Z), None);
        assert_eq!(exit_point(DVec3::new(0.0, 0.0, 5.0), DVec3::Z), None);
    }
}
