//! The sky: a cube map of six images centred on the eye at the far plane, as the original
//! program draws it in both of its scenes (`[sky]` in a scene file).
//!
//! The faces are given in OpenGL's order (`GL_TEXTURE_CUBE_MAP_POSITIVE_X` first): +X, −X, +Y,
//! −Y, +Z, −Z — the original's "Right, Left, Top, Bottom, Front, Back" — each image uploaded
//! row 0 first, as loaded, so that a face's `t = 0` is its image's first row. The sky is drawn
//! in the position of the pass order the scene names (`after`): the original draws it last in
//! its lighting scene and after the opaque objects, before the glass, in its stencil scene.
//! Both renderers select the face and its `(s, t)` by OpenGL's table (`docs/frame-contract.md`,
//! "The sky"); [`direction`] is that table inverted, which the project's own sky faces are
//! generated with.

use glam::DVec3;
use serde::Deserialize;
use std::path::PathBuf;

use crate::pass::Pass;
use crate::texture::{Filter, Image, Mipmaps, Sampler, Wrap};

/// The faces' names in OpenGL's order.
pub const FACE_NAMES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

/// A scene's sky.
#[derive(Clone, Debug, PartialEq)]
pub struct Sky {
    /// The six face images in OpenGL's order (+X, −X, +Y, −Y, +Z, −Z), square, of one size.
    pub faces: [Image; 6],
    /// The files they were loaded from (for writing the scene back; `None` for one built in
    /// code).
    pub sources: [Option<PathBuf>; 6],
    /// How each face is filtered: linear (`GL_LINEAR`, the original's) or nearest; always
    /// clamped to the face's edge texels, no mipmaps.
    pub filter: Filter,
    /// The step of the frame contract after which the sky is drawn (the lighting scene's
    /// `light_markers`: last; the stencil scene's `halo_objects`: after every opaque object,
    /// before the glass).
    pub after: Pass,
}

impl Sky {
    /// A sky of six faces built in code, drawn after `after`.
    pub fn new(faces: [Image; 6], filter: Filter, after: Pass) -> Sky {
        Sky { faces, sources: Default::default(), filter, after }
    }

    /// The edge length of each face in texels.
    pub fn size(&self) -> u32 {
        self.faces[0].width
    }

    /// The sampler state of the faces: `filter`, no mipmaps, clamp to edge (what a scene file
    /// writes back).
    pub fn sampler(&self) -> Sampler {
        Sampler { filter: self.filter, mipmaps: Mipmaps::None, wrap: Wrap::ClampToEdge }
    }
}

/// `[sky]` as a scene file gives it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SkyFile {
    /// Six image paths, +X, −X, +Y, −Y, +Z, −Z (relative to the scene file).
    pub faces: toml::Spanned<Vec<toml::Spanned<String>>>,
    /// The faces' sampler state (default the original's: linear, no mipmaps, clamp to edge).
    pub sampler: Option<toml::Spanned<Sampler>>,
    /// After which step of the contract it is drawn (default `light_markers`: last).
    pub after: Option<Pass>,
}

/// What is wrong with a `[sky]`: the field (under `sky`) and the message; `None` when the
/// problem is the field as a whole.
pub(crate) type SkyProblem = (Option<std::ops::Range<usize>>, String, String);

impl SkyFile {
    /// Resolves the table: loads the faces with `load` (a path relative to the scene file to
    /// its absolute path and image) and checks them.
    pub(crate) fn resolve(&self, load: impl Fn(&str) -> Result<(PathBuf, Image), String>) -> Result<Sky, SkyProblem> {
        let faces = self.faces.get_ref();
        if faces.len() != 6 {
            return Err((Some(self.faces.span()), "sky.faces".into(), format!("a sky has 6 faces (+x, -x, +y, -y, +z, -z), this file gives {}", faces.len())));
        }
        let sampler = self.sampler.as_ref().map_or(Sampler::ORIGINAL, |s| *s.get_ref());
        if sampler.mipmaps != Mipmaps::None || sampler.wrap != Wrap::ClampToEdge {
            let span = self.sampler.as_ref().map(|s| s.span());
            return Err((span, "sky.sampler".into(), format!("a sky is sampled without mipmaps and clamped to each face's edge (the original's state): got {}", sampler.label())));
        }
        let mut images = vec![];
        let mut sources = vec![];
        for (k, f) in faces.iter().enumerate() {
            let field = format!("sky.faces[{k}]");
            let (path, img) = load(f.get_ref()).map_err(|m| (Some(f.span()), field.clone(), m))?;
            if img.width != img.height {
                return Err((Some(f.span()), field, format!("face {} is {}x{}: cube faces are square", FACE_NAMES[k], img.width, img.height)));
            }
            if let Some(first) = images.first().map(|i: &Image| i.width).filter(|&w| w != img.width) {
                return Err((Some(f.span()), field, format!("face {} is {}x{}, face +x {first}x{first}: the faces have one size", FACE_NAMES[k], img.width, img.height)));
            }
            if img.width > 16384 {
                return Err((Some(f.span()), field, format!("face {} is {} texels wide: at most 16384", FACE_NAMES[k], img.width)));
            }
            images.push(img);
            sources.push(Some(path));
        }
        let faces: [Image; 6] = images.try_into().expect("six faces");
        let sources: [Option<PathBuf>; 6] = sources.try_into().expect("six faces");
        Ok(Sky { faces, sources, filter: sampler.filter, after: self.after.unwrap_or(Pass::LightMarkers) })
    }
}

/// The direction whose cube-map lookup is face `face` (0..6, OpenGL's order) at `(s, t)`: the
/// inverse of OpenGL's face selection (OpenGL 4.6 core, table 8.19) with `sc = 2s − 1`,
/// `tc = 2t − 1` and `|ma| = 1`. Not normalized (its major component is ±1).
pub fn direction(face: usize, s: f64, t: f64) -> DVec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        // +X: sc = −rz, tc = −ry.
        0 => DVec3::new(1.0, -tc, -sc),
        // −X: sc = +rz, tc = −ry.
        1 => DVec3::new(-1.0, -tc, sc),
        // +Y: sc = +rx, tc = +rz.
        2 => DVec3::new(sc, 1.0, tc),
        // −Y: sc = +rx, tc = −rz.
        3 => DVec3::new(sc, -1.0, -tc),
        // +Z: sc = +rx, tc = −ry.
        4 => DVec3::new(sc, -tc, 1.0),
        // −Z: sc = −rx, tc = −ry.
        _ => DVec3::new(-sc, -tc, -1.0),
    }
}

/// Where the sky goes among a frame's steps `order` (as they are drawn, mistakes of order
/// included), after the step `after`: right after the last step that comes no later than
/// `after` in the contract's numbering (so a step without draws changes nothing), first when
/// there is none. Both renderers place it so.
pub fn position(after: Pass, order: &[Pass]) -> usize {
    order.iter().rposition(|&p| p <= after).map_or(0, |i| i + 1)
}

/// The order the faces are read in, for a mistake that uploads them in another order: the
/// image at position `k` of the scene's list is uploaded as face `swapped_z[k]` (+Z and −Z
/// exchanged: the "front" and "back" images confused).
pub const SWAPPED_Z: [usize; 6] = [0, 1, 2, 3, 5, 4];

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

    #[test]
    fn direction_of_each_face_centre_is_its_axis() {
        let axes = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
        for (f, a) in axes.iter().enumerate() {
            assert_eq!(direction(f, 0.5, 0.5), *a, "face {}", FACE_NAMES[f]);
        }
    }

    #[test]
    fn direction_of_first_texel_corner_follows_the_table() {
        // s = t = 0 is sc = tc = −1. Table 8.19 read backwards, by hand:
        // +X: −rz = −1, −ry = −1 → (1, 1, 1); +Y: rx = −1, rz = −1 → (−1, 1, −1);
        // −Z: −rx = −1, −ry = −1 → (1, 1, −1).
        assert_eq!(direction(0, 0.0, 0.0), DVec3::new(1.0, 1.0, 1.0));
        assert_eq!(direction(2, 0.0, 0.0), DVec3::new(-1.0, 1.0, -1.0));
        assert_eq!(direction(5, 0.0, 0.0), DVec3::new(1.0, 1.0, -1.0));
    }
}
