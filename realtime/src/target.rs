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
use crate::renderer::{Renderer, TargetViews, MASK_FORMAT};

/// Whether the depth aspect of `format` can be copied to a buffer (WebGPU allows it for 32-bit
/// float depth, not for `Depth24Plus*`), single-sample only.
fn depth_copyable(format: wgpu::TextureFormat, samples: u32) -> bool {
    samples == 1 && matches!(format, wgpu::TextureFormat::Depth32Float | wgpu::TextureFormat::Depth32FloatStencil8)
}

struct Readable {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    buffer: wgpu::Buffer,
    bytes_per_pixel: u32,
    padded_row: u32,
}

impl Readable {
    fn new(r: &Renderer, label: &str, size: [u32; 2], format: wgpu::TextureFormat) -> Readable {
        let bytes_per_pixel = format.block_copy_size(None).unwrap_or(4);
        let padded_row = (size[0] * bytes_per_pixel).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let texture = r.device().create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let buffer = r.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some(&format!("readback: {label}")),
            size: padded_row as u64 * size[1] as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Readable { texture, view, buffer, bytes_per_pixel, padded_row }
    }

    fn copy(&self, encoder: &mut wgpu::CommandEncoder, size: [u32; 2]) {
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(self.padded_row), rows_per_image: Some(size[1]) },
            },
            wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
        );
    }

    fn unpad(&self, size: [u32; 2]) -> Result<Vec<u8>, Error> {
        let row = (size[0] * self.bytes_per_pixel) as usize;
        let mapped = self.buffer.get_mapped_range(..).map_err(|e| Error::Readback(e.to_string()))?;
        let mut out = Vec::with_capacity(row * size[1] as usize);
        for y in 0..size[1] as usize {
            let start = y * self.padded_row as usize;
            out.extend_from_slice(&mapped[start..start + row]);
        }
        drop(mapped);
        self.buffer.unmap();
        Ok(out)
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
    pub fn new(r: &Renderer, size: [u32; 2], color_format: wgpu::TextureFormat, depth_format: wgpu::TextureFormat, masks: bool) -> Offscreen {
        Self::build(r, size, color_format, depth_format, masks, 1)
    }

    /// Targets of `size` with `samples` MSAA samples per pixel (1 is [`Offscreen::new`] without
    /// masks), the colour resolved into a single-sample target that [`Offscreen::read`] reads.
    /// No mask target: it cannot be resolved. Refuses a count the renderer does not draw with
    /// ([`Error::UnsupportedSamples`]).
    pub fn multisampled(
        r: &Renderer,
        size: [u32; 2],
        color_format: wgpu::TextureFormat,
        depth_format: wgpu::TextureFormat,
        samples: u32,
    ) -> Result<Offscreen, Error> {
        r.check_samples(samples)?;
        Ok(Self::build(r, size, color_format, depth_format, false, samples))
    }

    fn build(r: &Renderer, size: [u32; 2], color_format: wgpu::TextureFormat, depth_format: wgpu::TextureFormat, masks: bool, samples: u32) -> Offscreen {
        let extent = wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 };
        let stencil_readable = samples == 1 && depth_format.has_stencil_aspect();
        let depth = r.device().create_texture(&wgpu::TextureDescriptor {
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
        });
        let depth_view = depth.create_view(&wgpu::TextureViewDescriptor::default());
        let stencil_view = stencil_readable.then(|| {
            depth.create_view(&wgpu::TextureViewDescriptor {
                label: Some("target: stencil aspect"),
                aspect: wgpu::TextureAspect::StencilOnly,
                ..Default::default()
            })
        });
        let multisampled = (samples > 1).then(|| {
            let texture = r.device().create_texture(&wgpu::TextureDescriptor {
                label: Some(&format!("target: colour, {samples} samples")),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format: color_format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            (texture, view)
        });
        Offscreen {
            size,
            color_format,
            depth_format,
            samples,
            color: Readable::new(r, "target: colour", size, color_format),
            multisampled,
            depth,
            depth_view,
            stencil_view,
            masks: masks.then(|| Readable::new(r, "target: masks", size, MASK_FORMAT)),
        }
    }

    /// Single-sample targets for `scene` at its size, with the depth format its effects need.
    pub fn for_scene(r: &Renderer, scene: &scene::Scene, color_format: wgpu::TextureFormat, masks: bool) -> Offscreen {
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
        }
    }

    /// Reads the depth buffer back as f32 (0 near … 1 far), where the format's depth aspect can
    /// be copied (`Depth32Float`, `Depth32FloatStencil8`, single-sample); `None` otherwise
    /// (`Depth24PlusStencil8`'s depth is not copyable in WebGPU). For the finiteness checks:
    /// it allocates its buffer on each call.
    pub fn read_depth(&self, r: &Renderer) -> Result<Option<Vec<f32>>, Error> {
        if !depth_copyable(self.depth_format, self.samples) {
            return Ok(None);
        }
        let [w, h] = self.size;
        let padded_row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = r.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback: depth"),
            size: padded_row as u64 * h as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = r.device().create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback: depth") });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo { texture: &self.depth, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::DepthOnly },
            wgpu::TexelCopyBufferInfo { buffer: &buffer, layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded_row), rows_per_image: Some(h) } },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        r.queue().submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |res| {
            let _ = tx.send(res);
        });
        r.wait_idle()?;
        match rx.recv_timeout(std::time::Duration::from_secs(60)) {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(Error::Readback(e.to_string())),
            Err(_) => return Err(Error::Readback("the GPU did not map the depth readback within 60 s".into())),
        }
        let mapped = buffer.get_mapped_range(..).map_err(|e| Error::Readback(e.to_string()))?;
        let mut out = Vec::with_capacity((w * h) as usize);
        for y in 0..h as usize {
            let row = &mapped[y * padded_row as usize..][..(w * 4) as usize];
            out.extend(row.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])));
        }
        Ok(Some(out))
    }

    /// Copies the colour (with MSAA: the resolved colour) and mask targets out and waits for
    /// them.
    pub fn read(&self, r: &Renderer) -> Result<Readback, Error> {
        let mut encoder = r.device().create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        self.color.copy(&mut encoder, self.size);
        if let Some(m) = &self.masks {
            m.copy(&mut encoder, self.size);
        }
        r.queue().submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        let buffers: Vec<&wgpu::Buffer> = std::iter::once(&self.color.buffer).chain(self.masks.as_ref().map(|m| &m.buffer)).collect();
        for b in &buffers {
            let tx = tx.clone();
            b.map_async(wgpu::MapMode::Read, .., move |res| {
                let _ = tx.send(res);
            });
        }
        r.wait_idle()?;
        // Another thread's poll may be the one that runs these callbacks (renderers are shared
        // between threads): wait for them rather than expect them to have run already.
        for _ in &buffers {
            match rx.recv_timeout(std::time::Duration::from_secs(60)) {
                Ok(Ok(())) => {}
                Ok(Err(e)) => return Err(Error::Readback(e.to_string())),
                Err(_) => return Err(Error::Readback("the GPU did not map the readback buffer within 60 s".into())),
            }
        }
        Ok(Readback { color: self.color.unpad(self.size)?, masks: self.masks.as_ref().map(|m| m.unpad(self.size)).transpose()? })
    }
}
