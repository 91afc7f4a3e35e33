//! `compare images A B`: metrics of a test frame against a reference frame, the error maps, and
//! with masks the per-halo agreement and per-region metrics.

use serde::Serialize;
use std::path::{Path, PathBuf};

use crate::measure::flip::{flip_map, FlipMap, FlipStats};
use crate::measure::frame::Frame;
use crate::measure::maps;
use crate::measure::masks::{halo_agreement, regions, HaloAgreement, Masks};
use crate::measure::metrics::{self, Metrics};

/// Metrics of one region.
#[derive(Clone, Debug, Serialize)]
pub struct RegionMetrics {
    /// Region name (`all`, `halo`, `glass`, `lit`, `edges`, `interior`).
    pub region: String,
    /// Pixel metrics.
    pub metrics: Metrics,
    /// FLIP statistics over the region.
    pub flip: FlipStats,
}

/// Everything `compare images` reports.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// Width and height.
    pub size: [u32; 2],
    /// Per region, `all` first; only `all` without masks.
    pub regions: Vec<RegionMetrics>,
    /// Per halo, with masks.
    pub halos: Vec<HaloAgreement>,
    /// Pixels whose object id differs between the mask frames (with masks).
    pub object_mismatch_pixels: Option<u64>,
    /// Error map files written.
    pub maps: Vec<PathBuf>,
}

impl Comparison {
    /// The metrics of a region by name.
    pub fn region(&self, name: &str) -> Option<&RegionMetrics> {
        self.regions.iter().find(|r| r.region == name)
    }
}

/// Inputs of a comparison.
pub struct Inputs<'a> {
    /// Test frame (the realtime one).
    pub test: &'a Frame,
    /// Reference frame.
    pub reference: &'a Frame,
    /// Both mask frames, with the number of halos and the lit objects.
    pub masks: Option<(&'a Masks, &'a Masks, u32, &'a [usize])>,
    /// The `highlights` region ([`crate::measure::masks::highlights`], from the reference), with masks:
    /// a region of its own where the scene is lit.
    pub highlights: Option<&'a [bool]>,
    /// With masks: the frame's scene has a sky, so the `sky` region is measured
    /// ([`crate::measure::masks::push_sky`]).
    pub sky: bool,
    /// Tolerance for "over tolerance".
    pub tolerance: f64,
    /// Where to write `flip.png`, `abs.png`, `signed.exr` (none: no maps).
    pub maps_dir: Option<&'a Path>,
}

/// Why two frames cannot be compared, or their maps not written.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A mask frame of another size than the frames.
    #[error("mask size {}x{} / {}x{} differs from the frame size {}x{}", .test[0], .test[1], .reference[0], .reference[1], .frame[0], .frame[1])]
    MaskSize {
        /// The test mask's size.
        test: [u32; 2],
        /// The reference mask's size.
        reference: [u32; 2],
        /// The frames' size.
        frame: [u32; 2],
    },
    /// The maps' folder cannot be made.
    #[error("{}: {source}", .dir.display())]
    MapsDir {
        /// The folder.
        dir: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A map cannot be written.
    #[error(transparent)]
    Map(#[from] maps::MapWriteError),
}

/// Compares two frames (already checked comparable).
pub fn compare(inputs: &Inputs) -> Result<Comparison, CompareError> {
    compare_keeping_flip(inputs).map(|(c, _)| c)
}

/// [`compare`], also giving the FLIP map it computed (for a caller that shows it).
pub fn compare_keeping_flip(inputs: &Inputs) -> Result<(Comparison, FlipMap), CompareError> {
    let (t, r) = (inputs.test, inputs.reference);
    let flip = flip_map(t, r);
    let mut out = Comparison { size: [t.width, t.height], regions: vec![], halos: vec![], object_mismatch_pixels: None, maps: vec![] };
    match inputs.masks {
        None => out.regions.push(RegionMetrics {
            region: "all".into(),
            metrics: metrics::compute(t, r, None, inputs.tolerance),
            flip: flip.stats(None),
        }),
        Some((mt, mr, halos, lit)) => {
            if (mt.width, mt.height) != (t.width, t.height) || (mr.width, mr.height) != (t.width, t.height) {
                return Err(CompareError::MaskSize { test: [mt.width, mt.height], reference: [mr.width, mr.height], frame: [t.width, t.height] });
            }
            let mut named = regions(mt, mr, lit).named;
            if let Some(h) = inputs.highlights {
                crate::measure::masks::push_highlights(&mut named, h);
            }
            if inputs.sky {
                crate::measure::masks::push_sky(&mut named, mt, mr);
            }
            for (name, sel) in named {
                out.regions.push(RegionMetrics {
                    region: name.into(),
                    metrics: metrics::compute(t, r, Some(&sel), inputs.tolerance),
                    flip: flip.stats(Some(&sel)),
                });
            }
            out.halos = halo_agreement(mt, mr, halos);
            out.object_mismatch_pixels = Some(mt.object.iter().zip(&mr.object).filter(|(a, b)| a != b).count() as u64);
        }
    }
    if let Some(dir) = inputs.maps_dir {
        std::fs::create_dir_all(dir).map_err(|source| CompareError::MapsDir { dir: dir.to_path_buf(), source })?;
        let (w, h) = (t.width, t.height);
        let p = dir.join("flip.png");
        maps::write_rgb8_png(&p, w, h, &flip.magma_rgb8())?;
        out.maps.push(p);
        let p = dir.join("abs.png");
        maps::write_rgb8_png(&p, w, h, &maps::abs_heat_rgb8(t, r))?;
        out.maps.push(p);
        let p = dir.join("signed.exr");
        maps::write_signed_exr(&p, t, r)?;
        out.maps.push(p);
    }
    Ok((out, flip))
}

fn fmt_psnr(p: Option<f64>) -> String {
    p.map_or("inf".into(), |v| format!("{v:.2}"))
}

/// The comparison as a plain-text table.
pub fn table(c: &Comparison) -> String {
    let mut s = format!("{}x{} pixels\n", c.size[0], c.size[1]);
    s += &format!(
        "{:<9} {:>8} {:>22} {:>22} {:>22} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
        "region", "pixels", "max|R| at", "max|G| at", "max|B| at", "MAE", "RMSE", "PSNR", "over", "FLIP", "p95", "max"
    );
    for r in &c.regions {
        let m = &r.metrics;
        let ch = |k: usize| format!("{:.4} ({},{})", m.channels[k].max_abs, m.channels[k].max_at[0], m.channels[k].max_at[1]);
        s += &format!(
            "{:<9} {:>8} {:>22} {:>22} {:>22} {:>9.6} {:>9.6} {:>8} {:>7.3}% {:>8.5} {:>8.5} {:>8.5}\n",
            r.region,
            m.pixels,
            ch(0),
            ch(1),
            ch(2),
            m.mean_abs,
            m.rmse,
            fmt_psnr(m.psnr),
            m.over_tolerance * 100.0,
            r.flip.mean,
            r.flip.p95,
            r.flip.max
        );
    }
    if let Some(n) = c.object_mismatch_pixels {
        s += &format!("object id mismatch: {n} pixels\n");
    }
    for h in &c.halos {
        s += &format!("halo bit {}: IoU {:.5}  both {}  only test {}  only reference {}\n", h.bit, h.iou, h.both, h.only_test, h.only_reference);
    }
    for p in &c.maps {
        s += &format!("wrote {}\n", p.display());
    }
    s
}
