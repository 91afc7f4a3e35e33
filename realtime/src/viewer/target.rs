//! The viewer's offscreen targets: the renderer's frame (`Rgba8Unorm` colour, which the blit
//! also samples, plus the depth format the scene's effects need), and the copy of the composed
//! window for screenshots. Made once per size and reused; read back only on request.

use crate::{Renderer, TargetViews, COLOR_FORMAT};

/// An 8-bit RGBA texture that can be drawn into, sampled and read back.
pub struct ColorTexture {
    /// The texture.
    pub texture: wgpu::Texture,
    /// Its view.
    pub view: wgpu::TextureView,
    /// Its format (`Rgba8Unorm` or `Bgra8Unorm`).
    pub format: wgpu::TextureFormat,
    /// Size in pixels.
    pub size: [u32; 2],
}

impl ColorTexture {
    /// A texture of `size` and `format`.
    pub fn new(device: &wgpu::Device, label: &str, size: [u32; 2], format: wgpu::TextureFormat) -> ColorTexture {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        ColorTexture { texture, view, format, size }
    }

    /// Records a copy into a new readback buffer; [`Pending::finish`] (after the submission)
    /// gives the RGBA rows.
    pub fn copy_out(&self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder) -> Pending {
        let [w, h] = self.size;
        let padded_row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewer readback"),
            size: padded_row as u64 * h as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded_row), rows_per_image: Some(h) },
            },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        Pending { buffer, padded_row, size: self.size, bgra: matches!(self.format, wgpu::TextureFormat::Bgra8Unorm) }
    }
}

/// A readback in flight.
pub struct Pending {
    buffer: wgpu::Buffer,
    padded_row: u32,
    size: [u32; 2],
    bgra: bool,
}

/// Why a readback does not come back.
#[derive(Debug, thiserror::Error)]
pub enum ReadbackError {
    /// Waiting for the GPU failed.
    #[error("waiting for the GPU: {0}")]
    Poll(wgpu::PollError),
    /// The buffer could not be mapped.
    #[error("mapping the readback: {0}")]
    Map(wgpu::BufferAsyncError),
    /// The map callback never ran.
    #[error("the GPU did not map the readback buffer")]
    NotMapped,
    /// The mapped range cannot be read.
    #[error("{0}")]
    Range(wgpu::MapRangeError),
}

impl Pending {
    /// Waits for the copy and returns the image (RGBA, alpha forced to 255 as in the capture).
    pub fn finish(self, device: &wgpu::Device) -> Result<scene::Image, ReadbackError> {
        let (tx, rx) = std::sync::mpsc::channel();
        self.buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(ReadbackError::Poll)?;
        match rx.try_recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(ReadbackError::Map(e)),
            Err(_) => return Err(ReadbackError::NotMapped),
        }
        let [w, h] = self.size;
        let row = (w * 4) as usize;
        let mut rgba = Vec::with_capacity(row * h as usize);
        {
            let mapped = self.buffer.get_mapped_range(..).map_err(ReadbackError::Range)?;
            for y in 0..h as usize {
                let start = y * self.padded_row as usize;
                rgba.extend_from_slice(&mapped[start..start + row]);
            }
        }
        self.buffer.unmap();
        for px in rgba.chunks_exact_mut(4) {
            if self.bgra {
                px.swap(0, 2);
            }
            px[3] = 255;
        }
        Ok(scene::Image { width: w, height: h, rgba })
    }
}

/// The renderer's target for the viewer: its colour is sampled by the blit.
pub struct SceneTarget {
    /// Colour (`Rgba8Unorm`).
    pub color: ColorTexture,
    depth_format: wgpu::TextureFormat,
    _depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
    /// The stencil aspect (frames with halos), read by the stencil view.
    stencil_view: Option<wgpu::TextureView>,
    /// The blit's bind group reading `color`.
    pub blit_group: wgpu::BindGroup,
}

impl SceneTarget {
    /// Targets of `size` with `depth_format`.
    pub fn new(renderer: &Renderer, blit: &super::blit::Blit, size: [u32; 2], depth_format: wgpu::TextureFormat) -> SceneTarget {
        let device = renderer.device();
        let color = ColorTexture::new(device, "viewer: frame", size, COLOR_FORMAT);
        let depth = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer: depth"),
            size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: depth_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | if depth_format.has_stencil_aspect() { wgpu::TextureUsages::TEXTURE_BINDING } else { wgpu::TextureUsages::empty() },
            view_formats: &[],
        });
        let depth_view = depth.create_view(&wgpu::TextureViewDescriptor::default());
        let stencil_view = depth_format.has_stencil_aspect().then(|| {
            depth.create_view(&wgpu::TextureViewDescriptor { label: Some("viewer: stencil aspect"), aspect: wgpu::TextureAspect::StencilOnly, ..Default::default() })
        });
        let blit_group = blit.bind(device, &color.view);
        SceneTarget { color, depth_format, _depth: depth, depth_view, stencil_view, blit_group }
    }

    /// Whether these targets serve a frame of `size` with `depth_format`.
    pub fn fits(&self, size: [u32; 2], depth_format: wgpu::TextureFormat) -> bool {
        self.color.size == size && self.depth_format == depth_format
    }

    /// The views the renderer draws into (no mask target).
    pub fn views(&self) -> TargetViews<'_> {
        TargetViews {
            size: self.color.size,
            color: &self.color.view,
            color_format: self.color.format,
            depth: &self.depth_view,
            depth_format: self.depth_format,
            masks: None,
            samples: 1,
            resolve: None,
            view: scene::View::Color,
            stencil: self.stencil_view.as_ref(),
            inject: crate::Mutants::NONE,
        }
    }
}
