//! The film: how a sample's colour is stored (the two tracks a pixel keeps), how samples are
//! resolved into a pixel, and the frame's outputs (PNG, EXR, layers EXR, masks PNG).
//!
//! Each sample carries two colours through the passes:
//! - the **8-bit track**, as an `Rgba8Unorm` target stores it: every draw clamps its output to
//!   [0, 1], blends against the *stored* 8-bit value, and stores `floor(v·255 + 0.5)`;
//! - the **HDR track**, as a float target would: the same draws and blends without clamping or
//!   quantization (written to the EXR).
//!
//! With `N×N` supersampling a pixel is the box-filtered mean of its samples: the mean of the
//! 8-bit values, rounded again (an MSAA resolve), and the mean of the HDR values. Depth,
//! normal, object id and masks come from the pixel-centre sample.
//!
//! The frame's buffers live here too: a band of rows gets its rows of each buffer
//! (`Buffers::bands`), writes each pixel once (`BandOut::write`), and a buffer not asked
//! for is never allocated.

use std::path::Path;


use scene::Image;

pub use crate::sample::{quantize, Color};
use crate::sample::Sample;
use crate::stats::Stats;
use crate::{Error, Outputs, WriteReason};

/// A rendered frame and everything the reference knows about it. Outputs not asked for
/// ([`crate::Settings::outputs`], recorded in [`Frame::outputs`]) are empty.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Colour, RGBA8 (alpha 255), rows top to bottom.
    pub color: Image,
    /// The HDR track (before clamping, after blending) in f64, as computed (what the analytic
    /// tests compare to 1e-9); [`Frame::hdr`] gives it as f32 RGBA.
    pub hdr64: Vec<[f64; 3]>,
    /// View-space depth (distance along −z) of the surface owning the final depth; 0 where
    /// nothing is hit.
    pub depth: Vec<f32>,
    /// View-space unit normal of that surface (zero where nothing is hit).
    pub normal: Vec<[f32; 3]>,
    /// Object index + 1 of that surface (0: background).
    pub object_id: Vec<u32>,
    /// Per halo (stencil bit order): 1 where that halo coloured the pixel.
    pub halo_masks: Vec<Vec<u8>>,
    /// The mask target, in the realtime renderer's layout: RGBA8, R = object index + 1 owning
    /// the final opaque depth (passes 1, 2, 5), G = stencil bit + 1 of the last halo drawn,
    /// B = object index + 1 of the last glass object composited, A = 255 (0 = none).
    pub masks: Image,
    /// Per pixel, the specular term × specular map of the surface owning the final depth,
    /// its brightest channel, 8-bit (`floor(v·255 + 0.5)`, clamped): what the `specular` view
    /// shows there (0 for unlit surfaces and the background). Empty unless
    /// [`crate::Outputs::specular`]; from the pixel-centre sample.
    pub specular: Vec<u8>,
    /// Which outputs besides the colour were computed.
    pub outputs: crate::Outputs,
    /// The plan, settings, rays and times.
    pub stats: Stats,
}

/// The frame's output buffers (empty where the output is not asked for).
pub(crate) struct Buffers {
    pub(crate) color: Vec<u8>,
    pub(crate) hdr64: Vec<[f64; 3]>,
    pub(crate) depth: Vec<f32>,
    pub(crate) normal: Vec<[f32; 3]>,
    pub(crate) object_id: Vec<u32>,
    pub(crate) halo_bits: Vec<u8>,
    pub(crate) masks: Vec<u8>,
    pub(crate) specular: Vec<u8>,
}

/// `v` resized to `n` values if `keep`, else emptied (its memory kept only while it is used:
/// every pixel of a kept buffer is written again, so reused values need no clearing).
fn sized<T: Clone + Default>(mut v: Vec<T>, n: usize, keep: bool) -> Vec<T> {
    if !keep {
        return Vec::new();
    }
    if v.len() != n {
        v = vec![T::default(); n];
    }
    v
}

impl Buffers {
    /// Buffers for `n` pixels and `outputs`, from those of frame `previous` where it has them.
    pub(crate) fn new(n: usize, outputs: Outputs, previous: Option<Frame>) -> Self {
        let p = previous.map(|f| (f.color.rgba, f.hdr64, f.depth, f.normal, f.object_id, f.masks.rgba, f.specular));
        let (color, hdr64, depth, normal, object_id, masks, specular) = p.unwrap_or_default();
        Self {
            color: sized(color, 4 * n, true),
            hdr64: sized(hdr64, n, outputs.hdr),
            depth: sized(depth, n, outputs.layers),
            normal: sized(normal, n, outputs.layers),
            object_id: sized(object_id, n, outputs.layers),
            halo_bits: sized(Vec::new(), n, outputs.layers),
            masks: sized(masks, 4 * n, outputs.masks),
            specular: sized(specular, n, outputs.specular),
        }
    }

    /// Each band's rows (`rows` pixels) of every buffer.
    pub(crate) fn bands(&mut self, rows: usize) -> Vec<BandOut<'_>> {
        fn split<T>(v: &mut [T], per_band: usize) -> Box<dyn Iterator<Item = Option<&mut [T]>> + '_> {
            if v.is_empty() {
                Box::new(std::iter::repeat_with(|| None))
            } else {
                Box::new(v.chunks_mut(per_band).map(Some))
            }
        }
        let color = self.color.chunks_mut(4 * rows);
        let mut hdr64 = split(&mut self.hdr64, rows);
        let mut depth = split(&mut self.depth, rows);
        let mut normal = split(&mut self.normal, rows);
        let mut object_id = split(&mut self.object_id, rows);
        let mut halo_bits = split(&mut self.halo_bits, rows);
        let mut masks = split(&mut self.masks, 4 * rows);
        let mut specular = split(&mut self.specular, rows);
        color
            .map(|c| BandOut {
                color: bytemuck::cast_slice_mut(c),
                hdr64: hdr64.next().flatten(),
                depth: depth.next().flatten(),
                normal: normal.next().flatten(),
                object_id: object_id.next().flatten(),
                halo_bits: halo_bits.next().flatten(),
                masks: masks.next().flatten().map(bytemuck::cast_slice_mut),
                specular: specular.next().flatten(),
            })
            .collect()
    }
}

/// One band's rows of every output (`None`: not asked for).
pub(crate) struct BandOut<'a> {
    color: &'a mut [[u8; 4]],
    hdr64: Option<&'a mut [[f64; 3]]>,
    depth: Option<&'a mut [f32]>,
    normal: Option<&'a mut [[f32; 3]]>,
    object_id: Option<&'a mut [u32]>,
    halo_bits: Option<&'a mut [u8]>,
    masks: Option<&'a mut [[u8; 4]]>,
    specular: Option<&'a mut [u8]>,
}

impl BandOut<'_> {
    /// Pixels `range` (within the band) take the colours `rgba` as they are (the colour alone
    /// is asked for: a hypothesis's block copied from its contract).
    pub(crate) fn copy_color(&mut self, range: std::ops::Range<usize>, rgba: &[[u8; 4]]) {
        self.color[range].copy_from_slice(rgba);
    }

    /// Pixel `i` (within the band): resolved colour, and the centre sample's layers.
    #[inline(always)]
    pub(crate) fn write(&mut self, i: usize, hdr: [f64; 3], ldr: [u8; 3], c: &Sample) {
        // Whole pixels (one 4-byte store each, not four byte stores).
        self.color[i] = [ldr[0], ldr[1], ldr[2], 255];
        if let Some(v) = self.hdr64.as_deref_mut() {
            v[i] = hdr;
        }
        if let Some(v) = self.depth.as_deref_mut() {
            v[i] = c.depth as f32;
        }
        if let Some(v) = self.normal.as_deref_mut() {
            v[i] = c.normal.as_vec3().to_array();
        }
        if let Some(v) = self.object_id.as_deref_mut() {
            v[i] = c.object;
        }
        if let Some(v) = self.halo_bits.as_deref_mut() {
            v[i] = c.halos_drawn;
        }
        if let Some(v) = self.masks.as_deref_mut() {
            v[i] = [c.object.min(255) as u8, c.halo_last, c.glass_last, 255];
        }
        if let Some(v) = self.specular.as_deref_mut() {
            v[i] = c.specular;
        }
    }
}

fn write_error(path: &Path, e: impl Into<WriteReason>) -> Error {
    Error::Write { path: path.to_path_buf(), reason: e.into() }
}

/// The error for writing `path` from an output the frame was rendered without.
fn not_computed(path: &Path, what: &'static str, field: &'static str) -> Error {
    write_error(path, WriteReason::NotComputed { what, field })
}

impl Frame {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.color.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.color.height
    }

    fn pixels(&self) -> usize {
        self.color.width as usize * self.color.height as usize
    }

    /// Whether the HDR track was computed (and is whole).
    fn has_hdr(&self) -> bool {
        self.outputs.hdr && self.hdr64.len() == self.pixels()
    }

    /// Writes the colour as an RGB8 PNG.
    pub fn write_png(&self, path: &Path) -> Result<(), Error> {
        scene::output::write_color_png(path, &self.color).map_err(|e| write_error(path, e))
    }

    /// Writes the mask target as an RGBA8 PNG.
    pub fn write_masks(&self, path: &Path) -> Result<(), Error> {
        if !self.outputs.masks || self.masks.rgba.len() != 4 * self.pixels() {
            return Err(not_computed(path, "its mask target", "masks"));
        }
        scene::output::write_rgba_png(path, &self.masks).map_err(|e| write_error(path, e))
    }

    /// The HDR colour as f32 RGBA (alpha 1), rows top to bottom: [`Frame::hdr64`] rounded
    /// (empty for a frame rendered without its HDR track).
    pub fn hdr(&self) -> Vec<[f32; 4]> {
        self.hdr64.iter().map(|p| [p[0] as f32, p[1] as f32, p[2] as f32, 1.0]).collect()
    }

    /// Writes the HDR colour as an f32 RGBA EXR.
    pub fn write_exr(&self, path: &Path) -> Result<(), Error> {
        if !self.has_hdr() {
            return Err(not_computed(path, "its HDR track", "hdr"));
        }
        scene::output::write_exr(path, self.width(), self.height(), &self.hdr()).map_err(|e| write_error(path, e))
    }

    /// Writes the layers EXR: `R`, `G`, `B` (HDR colour), `depth.Z`, `normal.X/Y/Z`, `id.Y`
    /// (object index + 1, u32), and `halo<k>.Y` (1 where halo `k` coloured the pixel), f32.
    pub fn write_layers(&self, path: &Path) -> Result<(), Error> {
        use exr::prelude::*;
        if !self.has_hdr() {
            return Err(not_computed(path, "its HDR track", "hdr"));
        }
        let n = self.pixels();
        let layers = [self.depth.len(), self.normal.len(), self.object_id.len()].iter().all(|&l| l == n) && self.halo_masks.iter().all(|m| m.len() == n);
        if !self.outputs.layers || !layers {
            return Err(not_computed(path, "its layers", "layers"));
        }
        let (w, h) = (self.width() as usize, self.height() as usize);
        let f = |name: String, v: Vec<f32>| AnyChannel::new(name.as_str(), FlatSamples::F32(v));
        let mut channels = vec![
            f("R".into(), self.hdr64.iter().map(|p| p[0] as f32).collect()),
            f("G".into(), self.hdr64.iter().map(|p| p[1] as f32).collect()),
            f("B".into(), self.hdr64.iter().map(|p| p[2] as f32).collect()),
            f("depth.Z".into(), self.depth.clone()),
            f("normal.X".into(), self.normal.iter().map(|n| n[0]).collect()),
            f("normal.Y".into(), self.normal.iter().map(|n| n[1]).collect()),
            f("normal.Z".into(), self.normal.iter().map(|n| n[2]).collect()),
            AnyChannel::new("id.Y", FlatSamples::U32(self.object_id.clone())),
        ];
        for (k, m) in self.halo_masks.iter().enumerate() {
            channels.push(f(format!("halo{k}.Y"), m.iter().map(|&v| v as f32).collect()));
        }
        let layer = Layer::new((w, h), LayerAttributes::named("reference"), Encoding::FAST_LOSSLESS, AnyChannels::sort(SmallVec::from_vec(channels)));
        Image::from_layer(layer).write().to_file(path).map_err(|e| write_error(path, scene::output::WriteError::from(e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantize_rounds_to_nearest_and_clamps() {
        assert_eq!(quantize(0.0), 0);
        assert_eq!(quantize(1.0), 255);
        assert_eq!(quantize(1.7), 255);
        assert_eq!(quantize(-0.2), 0);
        assert_eq!(quantize(0.5), 128, "127.5 rounds up");
        assert_eq!(quantize(0.4999 / 255.0), 0);
        assert_eq!(quantize(f64::NAN), 0);
        assert_eq!(quantize(f64::INFINITY), 255);
        assert_eq!(quantize(f64::NEG_INFINITY), 0);
        assert_eq!(quantize(254.5 / 255.0), 255, "254.5 rounds up");
        assert_eq!(quantize(254.4999 / 255.0), 254);
    }

    #[test]
    fn color_blend_uses_stored_destination_on_the_8bit_track() {
        let dst = Color::opaque([1.5, 0.2, 0.0]);
        assert_eq!(dst.ldr, [255, 51, 0]);
        let c = dst.blend([0.0, 0.0, 2.0], 0.5);
        // HDR: unclamped on both sides.
        assert_eq!(c.hdr, [0.75, 0.1, 1.0]);
        // 8-bit: src clamped to 1, dst the stored 255 / 51.
        assert_eq!(c.ldr, [quantize(0.5), quantize(51.0 / 255.0 * 0.5), quantize(0.5)]);
    }
}
