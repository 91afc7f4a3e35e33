//! Offscreen targets and their readback: colour, depth (with stencil only when the frame has
//! halos) and the optional mask target, with readback buffers whose rows are padded to
//! `COPY_BYTES_PER_ROW_ALIGNMENT` (256 bytes) and unpadded on the CPU. A caller that keeps an
//! `Offscreen` (the viewer, the bench) reuses it frame after frame; `Renderer::capture` builds
//! fresh targets on every call.
//!
//! With MSAA the colour and depth targets are multisampled and the colour is resolved, at the
//! end of the render pass, into a single-sample target of the same format: that one is read
//! back (a multisampled texture cannot be copied to a buffer). The `Rgba8Uint` mask target
//! cannot be resolved (integer formats have no resolve), so a multisampled `Offscreen` has
//! none; [`crate::Renderer::capture`] draws the masks in a second, single-sample frame.

use crate::error::Error;
use crate::formats::MASK_FORMAT;
use crate::renderer::{Renderer, TargetViews};

/// Whether the depth aspect of `format` can be copied to a buffer (WebGPU allows it for 32-bit
/// float depth, not for `Depth24Plus*`), single-sample only.
fn depth_copyable(format: wgpu::TextureFormat, samples: u32) -> bool {
    samples == 1 && matches!(format, wgpu::TextureFormat::Depth32Float | wgpu::TextureFormat::Depth32FloatStencil8)
}

/// Creates a target texture, reporting an allocation the device could not make (lavapipe
/// allocates at most 2 GiB per texture: a 4-sample `Rgba8Unorm` target of 16384x8192) as
/// [`Error::OutOfMemory`] naming the texture, and any other refusal as [`Error::Gpu`].
fn texture(r: &Renderer, desc: &wgpu::TextureDescriptor<'_>) -> Result<wgpu::Texture, Error> {
    let what = || {
        let bytes = desc.format.block_copy_size(None).map(|b| {
            let total = b as u64 * desc.size.width as u64 * desc.size.height as u64 * desc.sample_count as u64;
            format!(", {:.2} GiB", total as f64 / (1u64 << 30) as f64)
        });
        format!(
            "creating the {} ({}x{} {:?}, {} sample{} per pixel{})",
            desc.label.unwrap_or("target"),
            desc.size.width,
            desc.size.height,
            desc.format,
            desc.sample_count,
            if desc.sample_count == 1 { "" } else { "s" },
            bytes.unwrap_or_default()
        )
    };
    r.allocating(what, || r.device().create_texture(desc))
}

/// A readback buffer of one texture aspect: rows padded to `COPY_BYTES_PER_ROW_ALIGNMENT`, as
/// many as fit `max_buffer_size` (the whole frame when it fits: 256 MiB on lavapipe holds 4096
/// rows of a 16384-pixel-wide RGBA8 frame), so a frame of any size the device can draw is read
/// back strip by strip through one buffer.
struct Strips {
    buffer: wgpu::Buffer,
    bytes_per_pixel: u32,
    padded_row: u32,
    /// Rows per strip.
    rows: u32,
}

impl Strips {
    fn new(r: &Renderer, label: &str, size: [u32; 2], bytes_per_pixel: u32) -> Result<Strips, Error> {
        let padded_row = (size[0] * bytes_per_pixel).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let max = r.device().limits().max_buffer_size;
        if padded_row as u64 > max {
            return Err(r.over_limit(
                format!("read back a {}x{} frame", size[0], size[1]),
                format!("{padded_row} bytes per row"),
                "max_buffer_size",
                max,
            ));
        }
        let rows = (max / padded_row as u64).min(size[1] as u64) as u32;
        let bytes = padded_row as u64 * rows as u64;
        let buffer = r.allocating(
            || format!("creating the readback buffer of {label} ({} MiB)", bytes >> 20),
            || {
                r.device().create_buffer(&wgpu::BufferDescriptor {
                    label: Some(&format!("readback: {label}")),
                    size: bytes,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            },
        )?;
        Ok(Strips { buffer, bytes_per_pixel, padded_row, rows })
    }

    /// Strips of a frame `height` rows tall.
    fn count(&self, height: u32) -> u32 {
        height.div_ceil(self.rows)
    }

    /// Records the copy of strip `k` of `source` (rows `k · rows ..`) into the buffer; returns
    /// its row count.
    fn copy(&self, encoder: &mut wgpu::CommandEncoder, source: &wgpu::Texture, aspect: wgpu::TextureAspect, size: [u32; 2], k: u32) -> u32 {
        let y = k * self.rows;
        let rows = self.rows.min(size[1] - y);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo { texture: source, mip_level: 0, origin: wgpu::Origin3d { x: 0, y, z: 0 }, aspect },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(self.padded_row), rows_per_image: Some(rows) },
            },
            wgpu::Extent3d { width: size[0], height: rows, depth_or_array_layers: 1 },
        );
        rows
    }

    /// Appends the first `rows` rows of the mapped buffer to `out` without their padding, and
    /// unmaps it.
    fn unpad_into(&self, out: &mut Vec<u8>, width: u32, rows: u32) -> Result<(), Error> {
        let row = (width * self.bytes_per_pixel) as usize;
        let mapped = self.buffer.get_mapped_range(..).map_err(|e| Error::Readback(e.to_string()))?;
        for y in 0..rows as usize {
            let start = y * self.padded_row as usize;
            out.extend_from_slice(&mapped[start..start + row]);
        }
        drop(mapped);
        self.buffer.unmap();
        Ok(())
    }
}

/// Reads textures back through their strips: strip `k` of every source in one submission, then
/// the next. Returns each source's tightly packed rows, top to bottom.
fn read_strips(r: &Renderer, size: [u32; 2], sources: &[(&wgpu::Texture, wgpu::TextureAspect, &Strips)]) -> Result<Vec<Vec<u8>>, Error> {
    let mut out: Vec<Vec<u8>> =
        sources.iter().map(|(_, _, s)| Vec::with_capacity(size[0] as usize * size[1] as usize * s.bytes_per_pixel as usize)).collect();
    let rounds = sources.iter().map(|(_, _, s)| s.count(size[1])).max().unwrap_or(0);
    for k in 0..rounds {
        let mut encoder = r.device().create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        let rows: Vec<Option<u32>> =
            sources.iter().map(|(texture, aspect, s)| (k < s.count(size[1])).then(|| s.copy(&mut encoder, texture, *aspect, size, k))).collect();
        r.checked(|| "copying the frame out".into(), || r.queue().submit([encoder.finish()]))?;
        let (tx, rx) = std::sync::mpsc::channel();
        let mapping: Vec<&Strips> = sources.iter().zip(&rows).filter(|(_, n)| n.is_some()).map(|((_, _, s), _)| *s).collect();
        for s in &mapping {
            let tx = tx.clone();
            s.buffer.map_async(wgpu::MapMode::Read, .., move |res| {
                let _ = tx.send(res);
            });
        }
        r.wait_idle()?;
        // Another thread's poll may be the one that runs these callbacks (renderers are shared
        // between threads): wait for them rather than expect them to have run already.
        for _ in &mapping {
            match rx.recv_timeout(std::time::Duration::from_secs(60)) {
                Ok(Ok(())) => {}
                Ok(Err(e)) => return Err(Error::Readback(e.to_string())),
                Err(_) => return Err(Error::Readback("the GPU did not map the readback buffer within 60 s".into())),
            }
        }
        for ((out, (_, _, s)), n) in out.iter_mut().zip(sources).zip(&rows) {
            if let Some(n) = n {
                s.unpad_into(out, size[0], *n)?;
            }
        }
    }
    Ok(out)
}

struct Readable {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    strips: Strips,
}

impl Readable {
    fn new(r: &Renderer, label: &str, size: [u32; 2], format: wgpu::TextureFormat) -> Result<Readable, Error> {
        let bytes_per_pixel = format.block_copy_size(None).unwrap_or(4);
        let texture = texture(r, &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        })?;
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let strips = Strips::new(r, label, size, bytes_per_pixel)?;
        Ok(Readable { texture, view, strips })
    }
}

/// What a readback returns: tightly packed rows, top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Readback {
    /// Colour bytes (4 per pixel for `Rgba8Unorm`, 8 for `Rgba16Float`).
    pub color: Vec<u8>,
    /// Mask bytes (RGBA8), when the target has masks.
    pub masks: Option<Vec<u8>>,
}

/// An offscreen frame: colour, depth and optional mask targets of one size, with their
/// readback buffers.
pub struct Offscreen {
    size: [u32; 2],
    color_format: wgpu::TextureFormat,
    depth_format: wgpu::TextureFormat,
    samples: u32,
    /// The frame (single-sample; with MSAA, the resolve target).
    color: Readable,
    /// With MSAA, the multisampled colour target the frame is drawn into (the texture held
    /// for its view).
    multisampled: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// Held for its view.
    #[allow(dead_code)]
    depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
    /// The stencil aspect, for the stencil view (single-sample frames with halos).
    stencil_view: Option<wgpu::TextureView>,
    masks: Option<Readable>,
}

impl std::fmt::Debug for Offscreen {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Offscreen")
            .field("size", &self.size)
            .field("color_format", &self.color_format)
            .field("depth_format", &self.depth_format)
            .field("samples", &self.samples)
            .field("masks", &self.masks.is_some())
            .finish()
    }
}

impl Offscreen {
    /// Single-sample targets of `size` in the given formats, with the mask target if `masks`.
    /// Refuses a size the device cannot draw ([`Renderer::check_frame_size`]: [`Error::Limit`]
    /// past `max_texture_dimension_2d`) and reports an allocation the device could not make
    /// ([`Error::OutOfMemory`]).
    pub fn new(r: &Renderer, size: [u32; 2], color_format: wgpu::TextureFormat, depth_format: wgpu::TextureFormat, masks: bool) -> Result<Offscreen, Error> {
        Self::build(r, size, color_format, depth_format, masks, 1)
    }

    /// Targets of `size` with `samples` MSAA samples per pixel (1 is [`Offscreen::new`] without
    /// masks), the colour resolved into a single-sample target that [`Offscreen::read`] reads.
    /// No mask target: it cannot be resolved. Refuses a count the renderer does not draw with
    /// ([`Error::UnsupportedSamples`]) and sizes as [`Offscreen::new`] does.
    pub fn multisampled(
        r: &Renderer,
        size: [u32; 2],
        color_format: wgpu::TextureFormat,
        depth_format: wgpu::TextureFormat,
        samples: u32,
    ) -> Result<Offscreen, Error> {
        r.check_samples(samples)?;
        Self::build(r, size, color_format, depth_format, false, samples)
    }

    fn build(r: &Renderer, size: [u32; 2], color_format: wgpu::TextureFormat, depth_format: wgpu::TextureFormat, masks: bool, samples: u32) -> Result<Offscreen, Error> {
        r.check_frame_size(size)?;
        Self::create(r, size, color_format, depth_format, masks, samples)
    }

    fn create(r: &Renderer, size: [u32; 2], color_format: wgpu::TextureFormat, depth_format: wgpu::TextureFormat, masks: bool, samples: u32) -> Result<Offscreen, Error> {
        let extent = wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 };
        let stencil_readable = samples == 1 && depth_format.has_stencil_aspect();
        let depth = texture(r, &wgpu::TextureDescriptor {
            label: Some("target: depth"),
            size: extent,
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format: depth_format,
            // COPY_SRC: the depth aspect can be read back (see `read_depth`) where the format
            // allows it. TEXTURE_BINDING: the stencil view reads the stencil aspect.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | if depth_copyable(depth_format, samples) { wgpu::TextureUsages::COPY_SRC } else { wgpu::TextureUsages::empty() }
                | if stencil_readable { wgpu::TextureUsages::TEXTURE_BINDING } else { wgpu::TextureUsages::empty() },
            view_formats: &[],
        })?;
        let depth_view = depth.create_view(&wgpu::TextureViewDescriptor::default());
        let stencil_view = stencil_readable.then(|| {
            depth.create_view(&wgpu::TextureViewDescriptor {
                label: Some("target: stencil aspect"),
                aspect: wgpu::TextureAspect::StencilOnly,
                ..Default::default()
            })
        });
        let multisampled = (samples > 1).then(|| {
            let texture = texture(r, &wgpu::TextureDescriptor {
                label: Some(&format!("target: colour, {samples} samples")),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format: color_format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })?;
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            Ok::<_, Error>((texture, view))
        })
        .transpose()?;
        Ok(Offscreen {
            size,
            color_format,
            depth_format,
            samples,
            color: Readable::new(r, "target: colour", size, color_format)?,
            multisampled,
            depth,
            depth_view,
            stencil_view,
            masks: masks.then(|| Readable::new(r, "target: masks", size, MASK_FORMAT)).transpose()?,
        })
    }

    /// Single-sample targets for `scene` at its size, with the depth format its effects need.
    pub fn for_scene(r: &Renderer, scene: &scene::Scene, color_format: wgpu::TextureFormat, masks: bool) -> Result<Offscreen, Error> {
        Self::new(r, scene.size, color_format, r.depth_format_for(&scene::Effects::of(scene)), masks)
    }

    /// [`Offscreen::multisampled`] targets for `scene` at its size, with the depth format its
    /// effects need.
    pub fn for_scene_multisampled(r: &Renderer, scene: &scene::Scene, color_format: wgpu::TextureFormat, samples: u32) -> Result<Offscreen, Error> {
        Self::multisampled(r, scene.size, color_format, r.depth_format_for(&scene::Effects::of(scene)), samples)
    }

    /// MSAA samples per pixel of the colour and depth targets (1: none).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Whether these targets serve `scene` as it stands (size and depth format), at any sample
    /// count: compare [`Offscreen::samples`] too.
    pub fn fits(&self, r: &Renderer, scene: &scene::Scene, color_format: wgpu::TextureFormat, masks: bool) -> bool {
        self.size == scene.size
            && self.color_format == color_format
            && self.masks.is_some() == masks
            && self.depth_format == r.depth_format_for(&scene::Effects::of(scene))
    }

    /// Size in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The views to draw into.
    pub fn views(&self) -> TargetViews<'_> {
        let (color, resolve) = match &self.multisampled {
            Some((_, view)) => (view, Some(&self.color.view)),
            None => (&self.color.view, None),
        };
        TargetViews {
            size: self.size,
            color,
            color_format: self.color_format,
            depth: &self.depth_view,
            depth_format: self.depth_format,
            masks: self.masks.as_ref().map(|m| &m.view),
            samples: self.samples,
            resolve,
            view: scene::View::Color,
            stencil: self.stencil_view.as_ref(),
            inject: crate::Mutants::NONE,
        }
    }

    /// Reads the depth buffer back as f32 (0 near … 1 far), where the format's depth aspect can
    /// be copied (`Depth32Float`, `Depth32FloatStencil8`, single-sample) and fits one readback
    /// buffer; `None` otherwise (`Depth24PlusStencil8`'s depth is not copyable in WebGPU, and a
    /// depth aspect can only be copied whole, so not in strips: past `max_buffer_size`, 256 MiB,
    /// e.g. above 8192x8192). For the finiteness checks: it allocates its buffer on each call.
    pub fn read_depth(&self, r: &Renderer) -> Result<Option<Vec<f32>>, Error> {
        let padded_row = (self.size[0] * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let whole = padded_row as u64 * self.size[1] as u64 <= r.device().limits().max_buffer_size;
        if !depth_copyable(self.depth_format, self.samples) || !whole {
            return Ok(None);
        }
        let strips = Strips::new(r, "depth", self.size, 4)?;
        let bytes = read_strips(r, self.size, &[(&self.depth, wgpu::TextureAspect::DepthOnly, &strips)])?.remove(0);
        Ok(Some(bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()))
    }

    /// Copies the colour (with MSAA: the resolved colour) and mask targets out and waits for
    /// them, in strips of rows where the frame is larger than one readback buffer can be.
    pub fn read(&self, r: &Renderer) -> Result<Readback, Error> {
        let all = wgpu::TextureAspect::All;
        let mut sources = vec![(&self.color.texture, all, &self.color.strips)];
        if let Some(m) = &self.masks {
            sources.push((&m.texture, all, &m.strips));
        }
        let mut back = read_strips(r, self.size, &sources)?.into_iter();
        let color = back.next().expect("the colour is read");
        Ok(Readback { color, masks: back.next() })
    }
}
