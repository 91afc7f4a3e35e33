//! Mask frames and regions. Both renderers write the same mask layout (RGBA8): R = index + 1 of
//! the object owning the final opaque depth (0: none), G = stencil bit + 1 of the last halo
//! drawn at the pixel (0: none), B = index + 1 of the last glass object composited there
//! (0: none). From a pair of masks come per-halo agreement (IoU, pixels only one side marks)
//! and the regions that attribute each error to the effect that caused it.

use scene::Pass;
use serde::Serialize;
use std::path::Path;

/// A decoded mask frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Masks {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Object id per pixel (index + 1).
    pub object: Vec<u8>,
    /// Halo id per pixel (bit + 1).
    pub halo: Vec<u8>,
    /// Glass id per pixel (index + 1).
    pub glass: Vec<u8>,
}

impl Masks {
    /// From the RGBA8 mask image.
    pub fn from_image(img: &scene::Image) -> Self {
        let px = img.rgba.chunks_exact(4);
        Self {
            width: img.width,
            height: img.height,
            object: px.clone().map(|p| p[0]).collect(),
            halo: px.clone().map(|p| p[1]).collect(),
            glass: px.map(|p| p[2]).collect(),
        }
    }

    /// Loads a mask PNG.
    pub fn load(path: &Path) -> Result<Self, MaskLoadError> {
        let img = scene::Image::load_png(path).map_err(|source| MaskLoadError { path: path.to_path_buf(), source })?;
        Ok(Self::from_image(&img))
    }
}

/// A mask PNG that does not load: `{path}: {why}`.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", .path.display())]
pub struct MaskLoadError {
    /// The mask file.
    pub path: std::path::PathBuf,
    /// Why it does not load.
    pub source: scene::texture::TextureError,
}

/// Agreement of one halo between two mask frames.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HaloAgreement {
    /// Stencil bit.
    pub bit: u32,
    /// Intersection over union of the halo's pixels (1 when both are empty).
    pub iou: f64,
    /// Pixels both mark.
    pub both: u64,
    /// Pixels only the test frame marks.
    pub only_test: u64,
    /// Pixels only the reference marks.
    pub only_reference: u64,
}

/// Per-halo agreement for bits `0..halos`.
pub fn halo_agreement(test: &Masks, reference: &Masks, halos: u32) -> Vec<HaloAgreement> {
    (0..halos)
        .map(|bit| {
            let id = bit as u8 + 1;
            let (mut both, mut only_test, mut only_reference) = (0u64, 0u64, 0u64);
            for (&a, &b) in test.halo.iter().zip(&reference.halo) {
                match (a == id, b == id) {
                    (true, true) => both += 1,
                    (true, false) => only_test += 1,
                    (false, true) => only_reference += 1,
                    _ => {}
                }
            }
            let union = both + only_test + only_reference;
            let iou = if union == 0 { 1.0 } else { both as f64 / union as f64 };
            HaloAgreement { bit, iou, both, only_test, only_reference }
        })
        .collect()
}

/// The regions of a frame pair, each a per-pixel selection.
#[derive(Clone, Debug)]
pub struct Regions {
    /// Named regions in report order.
    pub named: Vec<(&'static str, Vec<bool>)>,
}

/// Builds the regions from both mask frames and the set of lit object indices:
/// - `all`: every pixel;
/// - `halos`: a halo in either frame (what [`Pass::Halos`] draws);
/// - `glass`: glass in either frame (what [`Pass::Glass`] draws);
/// - `lit`: a lit object owns the pixel in either frame;
/// - `edges`: the 3×3 neighbourhood holds more than one object id (in either frame) — the
///   silhouette edges, where rasterization and ray casting sample coverage differently;
/// - `interior`: neither an edge nor on a halo or glass boundary (the 3×3 neighbourhood has one
///   halo id and one glass id in each frame): where both renderers should agree to the step.
pub fn regions(test: &Masks, reference: &Masks, lit_objects: &[usize]) -> Regions {
    let (w, h) = (test.width as usize, test.height as usize);
    let n = w * h;
    let mut lit_id = [false; 256];
    for &o in lit_objects {
        if o < 255 {
            lit_id[o + 1] = true;
        }
    }
    let varies = |ids: &[u8], x: usize, y: usize| {
        let c = ids[y * w + x];
        let (x0, x1, y0, y1) = (x.saturating_sub(1), (x + 1).min(w - 1), y.saturating_sub(1), (y + 1).min(h - 1));
        (y0..=y1).any(|yy| (x0..=x1).any(|xx| ids[yy * w + xx] != c))
    };
    let mut halo = vec![false; n];
    let mut glass = vec![false; n];
    let mut lit = vec![false; n];
    let mut edges = vec![false; n];
    let mut interior = vec![false; n];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            halo[i] = test.halo[i] != 0 || reference.halo[i] != 0;
            glass[i] = test.glass[i] != 0 || reference.glass[i] != 0;
            lit[i] = lit_id[test.object[i] as usize] || lit_id[reference.object[i] as usize];
            edges[i] = varies(&test.object, x, y) || varies(&reference.object, x, y);
            let boundary = varies(&test.halo, x, y) || varies(&reference.halo, x, y) || varies(&test.glass, x, y) || varies(&reference.glass, x, y);
            interior[i] = !edges[i] && !boundary;
        }
    }
    Regions { named: vec![("all", vec![true; n]), (Pass::Halos.name(), halo), (Pass::Glass.name(), glass), ("lit", lit), ("edges", edges), ("interior", interior)] }
}

/// A highlights pixel has a specular term (× specular map) of at least this much on some
/// channel: at least 26 of its 8-bit steps come from the highlight, a visible share of the
/// colour.
pub const HIGHLIGHT_MIN: f64 = 0.1;

/// The `highlights` region from the reference's specular term (`reference::Frame::specular`:
/// per pixel the specular term × the specular map, its brightest channel, 8-bit — what the
/// `specular` view shows): where it reaches [`HIGHLIGHT_MIN`]. So that a mistake of the
/// highlights alone (their colour, their exponent, their gate) is caught where it is, however
/// few pixels the highlights cover.
pub fn highlights(specular: &[u8]) -> Vec<bool> {
    let min = (HIGHLIGHT_MIN * 255.0).ceil() as u8;
    specular.iter().map(|&v| v >= min).collect()
}

/// Adds the `highlights` region to `named` (the regions of [`regions`]): the highlight pixels
/// off the object edges (an edge pixel's colour is a mix of two surfaces, whose error the
/// `edges` region judges).
pub fn push_highlights(named: &mut Vec<(&'static str, Vec<bool>)>, highlights: &[bool]) {
    let sel = match named.iter().find(|(n, _)| *n == "edges") {
        Some((_, edges)) => highlights.iter().zip(edges).map(|(&h, &e)| h && !e).collect(),
        None => highlights.to_vec(),
    };
    named.push(("highlights", sel));
}

/// Adds the `sky` region to `named` (the regions of [`regions`], for a frame of a scene with a
/// sky): the pixels no object, halo or glass covers in either frame, off the edges — where the
/// sky shows and nothing else, so that a mistake of the sky is caught where it is.
pub fn push_sky(named: &mut Vec<(&'static str, Vec<bool>)>, test: &Masks, reference: &Masks) {
    let edges = named.iter().find(|(n, _)| *n == "edges").map(|(_, e)| e);
    let empty = |m: &Masks, i: usize| m.object[i] == 0 && m.halo[i] == 0 && m.glass[i] == 0;
    let sel = (0..test.object.len()).map(|i| empty(test, i) && empty(reference, i) && !edges.is_some_and(|e| e[i])).collect();
    named.push(("sky", sel));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn masks(w: u32, h: u32, halo: impl Fn(usize, usize) -> u8) -> Masks {
        let n = (w * h) as usize;
        let mut m = Masks { width: w, height: h, object: vec![0; n], halo: vec![0; n], glass: vec![0; n] };
        for y in 0..h as usize {
            for x in 0..w as usize {
                m.halo[y * w as usize + x] = halo(x, y);
            }
        }
        m
    }

    #[test]
    fn iou_of_shifted_disc_matches_count() {
        let disc = |cx: f64| move |x: usize, y: usize| (((x as f64 - cx).powi(2) + (y as f64 - 32.0).powi(2)) <= 100.0) as u8;
        let a = masks(64, 64, disc(30.0));
        let b = masks(64, 64, disc(33.0));
        let ag = &halo_agreement(&a, &b, 1)[0];
        let count = |m: &Masks| m.halo.iter().filter(|&&v| v == 1).count() as u64;
        let both = a.halo.iter().zip(&b.halo).filter(|(&x, &y)| x == 1 && y == 1).count() as u64;
        assert_eq!(ag.both, both);
        assert_eq!(ag.only_test, count(&a) - both);
        assert_eq!(ag.only_reference, count(&b) - both);
        let expect = both as f64 / (count(&a) + count(&b) - both) as f64;
        assert!((ag.iou - expect).abs() < 1e-12 && ag.iou < 1.0 && ag.iou > 0.5, "{}", ag.iou);
        // Identical discs agree fully; empty halos count as agreement.
        assert_eq!(halo_agreement(&a, &a, 2).iter().map(|h| h.iou).collect::<Vec<_>>(), vec![1.0, 1.0]);
    }

    #[test]
    fn regions_edges_surround_object_boundary() {
        let mut a = masks(6, 6, |_, _| 0);
        for y in 0..6 {
            for x in 3..6 {
                a.object[y * 6 + x] = 1;
            }
        }
        let r = regions(&a, &a, &[0]);
        let get = |name: &str| r.named.iter().find(|(n, _)| *n == name).unwrap().1.clone();
        let edges = get("edges");
        for y in 0..6 {
            assert_eq!((0..6).map(|x| edges[y * 6 + x]).collect::<Vec<_>>(), vec![false, false, true, true, false, false]);
        }
        let lit = get("lit");
        assert!(lit[5] && !lit[0], "object 0 (id 1) is lit");
        let interior = get("interior");
        assert!(interior[0] && !interior[2] && interior[5]);
    }

    #[test]
    fn regions_sky_is_where_nothing_is_drawn_off_the_edges() {
        // An object on columns 3..6 of the test frame only; a glass pixel at (0, 0) of the
        // reference's: the sky is columns 0..2 (off the edge at column 2), less that pixel.
        let mut a = masks(6, 6, |_, _| 0);
        for y in 0..6 {
            for x in 3..6 {
                a.object[y * 6 + x] = 1;
            }
        }
        let mut b = masks(6, 6, |_, _| 0);
        b.glass[0] = 1;
        let mut named = regions(&a, &b, &[0]).named;
        push_sky(&mut named, &a, &b);
        let sky = &named.iter().find(|(n, _)| *n == "sky").unwrap().1;
        for y in 0..6 {
            let row: Vec<bool> = (0..6).map(|x| sky[y * 6 + x]).collect();
            let want = if y == 0 { vec![false, true, false, false, false, false] } else { vec![true, true, false, false, false, false] };
            assert_eq!(row, want, "row {y}");
        }
    }
}
