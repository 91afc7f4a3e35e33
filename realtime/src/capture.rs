//! Headless capture: render a scene into offscreen targets and read the frame back (colour,
//! optional HDR copy and masks), with the plan that ran and the time each stage took.
//!
//! With MSAA (`CaptureOptions::msaa` > 1) the colour frame (and the HDR copy) is drawn into
//! multisampled targets and resolved before readback. The mask target is `Rgba8Uint`, which
//! cannot be resolved, so masks are then drawn in a second, single-sample frame of the same
//! prepared scene: they hold the object at each pixel's centre, as without MSAA and as the
//! reference's masks do.

use std::time::Instant;

use scene::{Image, Scene};
use serde::Serialize;

use crate::error::Error;
use crate::plan::FramePlan;
use crate::prepared::Prepared;
use crate::formats::{COLOR_FORMAT, HDR_FORMAT};
use crate::renderer::{Renderer, TargetViews};
use crate::target::Offscreen;

/// What to read back besides the colour frame, and how many samples per pixel to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CaptureOptions {
    /// Also render the frame into an `Rgba16Float` target and read it back unclamped.
    pub hdr: bool,
    /// Attach the mask target (R object + 1, G halo bit + 1, B glass object + 1, A 255 where
    /// anything was drawn) and read it back. With `msaa` > 1 the masks come from a second,
    /// single-sample frame (see the module docs).
    pub masks: bool,
    /// MSAA samples per pixel: 1 (none, the default) or another of
    /// [`Renderer::sample_counts`] (4); others are refused with
    /// [`Error::UnsupportedSamples`].
    pub msaa: u32,
    /// What the frame shows (`scene::view`, default the colour); a debug view needs `msaa`
    /// 1. The HDR copy and the masks are of the same view.
    pub view: scene::View,
    /// The mistakes (and variants) of the catalogue to draw into the frame ([`crate::mutants`];
    /// default none, the contract).
    pub inject: crate::Mutants,
}

impl Default for CaptureOptions {
    /// Colour only, no MSAA.
    fn default() -> Self {
        Self { hdr: false, masks: false, msaa: 1, view: scene::View::Color, inject: crate::Mutants::NONE }
    }
}

/// Milliseconds per stage of a capture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    /// Uploading meshes and textures (0 when given a [`Prepared`]).
    pub prepare_ms: f64,
    /// Encoding, submitting and waiting for the frame (pipelines compiled on first use count
    /// here).
    pub render_ms: f64,
    /// Copying the targets out and mapping them.
    pub readback_ms: f64,
    /// Rendering and reading back the HDR copy, when asked for.
    pub hdr_ms: Option<f64>,
    /// Rendering and reading back the single-sample mask frame, when masks are asked for with
    /// MSAA (without MSAA the masks are part of the colour frame).
    pub masks_ms: Option<f64>,
}

/// A captured frame.
#[derive(Clone, Debug)]
pub struct Frame {
    /// The `Rgba8Unorm` frame, alpha set to 255 (PNGs are written as RGB).
    pub color: Image,
    /// The same frame from an `Rgba16Float` target, row-major RGBA, when asked for.
    pub hdr: Option<Vec<[f32; 4]>>,
    /// The mask target, when asked for.
    pub masks: Option<Image>,
    /// The depth buffer of the HDR frame (0 near … 1 far, row-major), when the HDR copy was
    /// asked for and the depth format can be read back (single-sample, 32-bit float depth, in
    /// one readback buffer: up to 256 MiB, e.g. 8192x8192; see [`Offscreen::read_depth`]).
    pub depth: Option<Vec<f32>>,
    /// The plan of the colour frame (with MSAA it has no mask target: the masks' frame is
    /// [`Renderer::plan`] of the scene with masks).
    pub plan: FramePlan,
    /// Time per stage.
    pub timings: Timings,
}

impl Frame {
    /// The colour at `(x, y)` (RGBA8).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        self.color.texel(x, y)
    }

    /// The mask at `(x, y)`, if masks were captured.
    pub fn mask(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        self.masks.as_ref().map(|m| m.texel(x, y))
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Converts `Rgba16Float` bytes to f32 RGBA.
fn hdr_pixels(bytes: &[u8]) -> Vec<[f32; 4]> {
    bytes
        .chunks_exact(8)
        .map(|p| {
            let h = |i: usize| exr::prelude::f16::from_bits(u16::from_le_bytes([p[2 * i], p[2 * i + 1]])).to_f32();
            [h(0), h(1), h(2), h(3)]
        })
        .collect()
}

impl Renderer {
    /// Prepares `scene`, renders it at its size and reads the frame back.
    pub fn capture(&self, scene: &Scene, options: &CaptureOptions) -> Result<Frame, Error> {
        // A size the device cannot draw is refused before the scene is uploaded.
        self.check_frame_size(scene.size)?;
        let t = Instant::now();
        let prepared = self.prepare(scene)?;
        let prepare_ms = ms(t);
        let mut frame = self.capture_prepared(&prepared, scene, options)?;
        frame.timings.prepare_ms = prepare_ms;
        Ok(frame)
    }

    /// Renders an already prepared `scene` and reads the frame back.
    pub fn capture_prepared(&self, prepared: &Prepared, scene: &Scene, options: &CaptureOptions) -> Result<Frame, Error> {
        let samples = options.msaa;
        self.check_samples(samples)?;
        let targets = |format: wgpu::TextureFormat, masks: bool| {
            if samples == 1 {
                Offscreen::for_scene(self, scene, format, masks)
            } else {
                Offscreen::for_scene_multisampled(self, scene, format, samples)
            }
        };
        let target = targets(COLOR_FORMAT, options.masks)?;
        let t = Instant::now();
        let (plan, _) = self.render(prepared, scene, &TargetViews { view: options.view, inject: options.inject, ..target.views() })?;
        self.wait_idle()?;
        let render_ms = ms(t);
        let t = Instant::now();
        let back = target.read(self)?;
        let readback_ms = ms(t);
        let [w, h] = scene.size;
        let mut rgba = back.color;
        for px in rgba.chunks_exact_mut(4) {
            px[3] = 255;
        }
        let color = Image { width: w, height: h, rgba };
        let mut masks = back.masks.map(|rgba| Image { width: w, height: h, rgba });

        let mut masks_ms = None;
        if options.masks && samples > 1 {
            let t = Instant::now();
            let target = Offscreen::for_scene(self, scene, COLOR_FORMAT, true)?;
            self.render(prepared, scene, &TargetViews { view: options.view, inject: options.inject, ..target.views() })?;
            let back = target.read(self)?;
            masks = back.masks.map(|rgba| Image { width: w, height: h, rgba });
            masks_ms = Some(ms(t));
        }

        let (hdr, depth, hdr_ms) = if options.hdr {
            let t = Instant::now();
            let target = targets(HDR_FORMAT, false)?;
            self.render(prepared, scene, &TargetViews { view: options.view, inject: options.inject, ..target.views() })?;
            let back = target.read(self)?;
            let depth = target.read_depth(self)?;
            (Some(hdr_pixels(&back.color)), depth, Some(ms(t)))
        } else {
            (None, None, None)
        };
        Ok(Frame { color, hdr, depth, masks, plan, timings: Timings { prepare_ms: 0.0, render_ms, readback_ms, hdr_ms, masks_ms } })
    }
}
