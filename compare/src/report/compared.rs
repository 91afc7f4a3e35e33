//! A test frame and a reference frame of one scene compared as a report case compares them,
//! with the helpers every page writer shares (PNGs, the masks' false-colour view).

use std::path::{Path, PathBuf};

use scene::{Effects, MaterialKind, Scene};

use crate::measure::flip::FlipMap;
use crate::measure::frame::Frame;
use crate::measure::images::{compare_keeping_flip, Comparison, Inputs};
use crate::measure::masks::Masks;
use crate::measure::metrics::DEFAULT_TOLERANCE;

/// A test frame and a reference frame of one scene compared as a report case compares them.
pub struct Compared {
    /// The metrics.
    pub comparison: Comparison,
    /// The FLIP map behind them.
    pub flip: FlipMap,
    /// The test colour frame.
    pub test: Frame,
    /// The reference colour frame.
    pub reference: Frame,
    /// The reference's masks.
    pub reference_masks: Masks,
}

/// Why [`compare_rendered`] has no comparison.
#[derive(Debug, thiserror::Error)]
pub enum ComparedError {
    /// The two frames cannot be compared (size, format).
    #[error(transparent)]
    Frames(#[from] crate::measure::frame::FrameError),
    /// The comparison or its maps failed.
    #[error(transparent)]
    Compare(#[from] crate::measure::images::CompareError),
}

/// A PNG that cannot be written: `{path}: {why}`.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", .path.display())]
pub struct PngWriteError {
    /// The file.
    pub path: PathBuf,
    /// Why.
    pub source: scene::output::WriteError,
}

/// One renderer's frame of a case: its name (for errors), colour and mask frames.
pub type Side<'a> = (&'a str, &'a scene::Image, &'a scene::Image);

/// Compares the test and reference colour frames of `scene` with their mask frames: per
/// region (`highlights` too, where the reference gives it; `sky` where the scene has one), per halo, with the scene's lit
/// objects; error maps written into `maps_dir` if given. Frames of different sizes are an
/// error naming both sides. A reference with an `envelope` (the driver's freedom in mipmapped
/// lookups, `reference::render_envelope`) is compared through its colour nearest to the test's
/// ([`crate::measure::envelope::nearest`]): `Compared::reference` is then that colour.
pub fn compare_rendered(scene: &Scene, test: Side, reference: Side, highlights: Option<&[bool]>, envelope: Option<&reference::Envelope>, maps_dir: Option<&Path>) -> Result<Compared, ComparedError> {
    let near = envelope.filter(|e| (e.low.width, e.low.height) == (test.1.width, test.1.height) && (test.1.width, test.1.height) == (reference.1.width, reference.1.height)).map(|e| crate::measure::envelope::nearest(test.1, reference.1, &e.low, &e.high));
    let (ft, fr) = (Frame::from_image(test.1), Frame::from_image(near.as_ref().unwrap_or(reference.1)));
    ft.check_comparable(test.0, &fr, reference.0)?;
    let (mt, mr) = (Masks::from_image(test.2), Masks::from_image(reference.2));
    let lit = lit_objects(scene);
    let halos = Effects::of(scene).halos.len() as u32;
    let (comparison, flip) =
        compare_keeping_flip(&Inputs { test: &ft, reference: &fr, masks: Some((&mt, &mr, halos, &lit)), highlights: highlights.filter(|h| h.len() == mt.object.len()), sky: scene.sky.is_some(), tolerance: DEFAULT_TOLERANCE, maps_dir })?;
    Ok(Compared { comparison, flip, test: ft, reference: fr, reference_masks: mr })
}

pub(crate) fn lit_objects(scene: &Scene) -> Vec<usize> {
    scene.objects.iter().enumerate().filter(|(_, o)| matches!(scene.materials[o.material].kind, MaterialKind::Lit { .. })).map(|(i, _)| i).collect()
}

/// Writes `img` as PNG: RGB8 (`rgb_only`) or RGBA8.
pub(crate) fn save_png(path: &Path, img: &scene::Image, rgb_only: bool) -> Result<(), PngWriteError> {
    let r = if rgb_only { scene::output::write_color_png(path, img) } else { scene::output::write_rgba_png(path, img) };
    r.map_err(|source| PngWriteError { path: path.to_path_buf(), source })
}

/// A false-colour picture of a mask frame for the page (the raw masks store small ids that
/// look black): each object id its own colour, halos drawn over it in white-rimmed yellow
/// shades, glass as a blue tint.
pub fn masks_view(masks: &scene::Image) -> scene::Image {
    let palette = |id: u8| -> [u8; 3] {
        if id == 0 {
            return [0, 0, 0];
        }
        let h = (id as u32).wrapping_mul(2_654_435_761);
        [64 + (h >> 24) as u8 / 2, 64 + (h >> 16) as u8 / 2, 64 + (h >> 8) as u8 / 2]
    };
    let mut out = masks.clone();
    for px in out.rgba.chunks_exact_mut(4) {
        let (object, halo, glass) = (px[0], px[1], px[2]);
        let mut c = palette(object);
        if glass != 0 {
            c = [c[0] / 2, c[1] / 2, c[2] / 2 + 100];
        }
        if halo != 0 {
            let k = halo as u32 - 1;
            c = [255, 255 - (k * 30).min(200) as u8, (k * 30).min(255) as u8];
        }
        px[..3].copy_from_slice(&c);
        px[3] = 255;
    }
    out
}
