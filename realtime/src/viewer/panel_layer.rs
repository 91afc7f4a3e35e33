//! The panel's own layer: egui's triangles drawn over transparency into a texture of the
//! window's size, redrawn only when they change, and laid over each frame's blit (premultiplied
//! "over", the blending egui itself uses, limited to the panel's pixels).
//!
//! Why: on a software rasterizer (lavapipe) the panel's few thousand small, blended triangles
//! cost more than the scene itself (measured: about twice the lighting scene's render), while
//! between interactions they are the same every frame. The frame-time readout changes a few
//! times a second, so the panel is redrawn a few times a second.

use std::hash::{Hash, Hasher};

use super::blit::{Blit, Mode};
use super::target::ColorTexture;

/// The cached panel.
pub struct PanelLayer {
    color: ColorTexture,
    group: wgpu::BindGroup,
    signature: Option<u64>,
    /// The pixels the panel covers: `[x, y, width, height]` (`None`: nothing to draw).
    bounds: Option<[u32; 4]>,
}

/// A hash of everything egui asks to draw (`None` if it cannot be cached: paint callbacks).
pub fn signature(paint_jobs: &[egui::ClippedPrimitive], screen: &egui_wgpu::ScreenDescriptor) -> Option<u64> {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    screen.size_in_pixels.hash(&mut h);
    screen.pixels_per_point.to_bits().hash(&mut h);
    for job in paint_jobs {
        let r = job.clip_rect;
        [r.min.x, r.min.y, r.max.x, r.max.y].map(f32::to_bits).hash(&mut h);
        match &job.primitive {
            egui::epaint::Primitive::Mesh(m) => {
                m.texture_id.hash(&mut h);
                bytemuck::cast_slice::<_, u8>(&m.vertices).hash(&mut h);
                m.indices.hash(&mut h);
            }
            egui::epaint::Primitive::Callback(_) => return None,
        }
    }
    Some(h.finish())
}

/// The pixel rectangle the meshes cover (within their clip rectangles and the screen).
fn bounds(paint_jobs: &[egui::ClippedPrimitive], screen: &egui_wgpu::ScreenDescriptor) -> Option<[u32; 4]> {
    let mut rect = egui::Rect::NOTHING;
    for job in paint_jobs {
        if let egui::epaint::Primitive::Mesh(m) = &job.primitive {
            let mesh = m.calc_bounds();
            rect = rect.union(mesh.intersect(job.clip_rect));
        }
    }
    if !rect.is_positive() {
        return None;
    }
    let ppp = screen.pixels_per_point;
    let [w, h] = screen.size_in_pixels;
    let x0 = ((rect.min.x * ppp).floor().max(0.0) as u32).saturating_sub(1).min(w);
    let y0 = ((rect.min.y * ppp).floor().max(0.0) as u32).saturating_sub(1).min(h);
    let x1 = (((rect.max.x * ppp).ceil().max(0.0) as u32) + 1).min(w);
    let y1 = (((rect.max.y * ppp).ceil().max(0.0) as u32) + 1).min(h);
    (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
}

impl PanelLayer {
    /// A layer of `size` in `format` (the window's view format: egui's pipeline is made for it).
    pub fn new(device: &wgpu::Device, blit: &Blit, size: [u32; 2], format: wgpu::TextureFormat) -> PanelLayer {
        let color = ColorTexture::new(device, "viewer: panel layer", size, format);
        let group = blit.bind(device, &color.view);
        PanelLayer { color, group, signature: None, bounds: None }
    }

    /// Whether the layer serves a window of `size` in `format`.
    pub fn fits(&self, size: [u32; 2], format: wgpu::TextureFormat) -> bool {
        self.color.size == size && self.color.format == format
    }

    /// Whether the panel must be drawn again: its triangles changed (`signature`), or a texture
    /// they sample did (`textures_changed`).
    pub fn stale(&self, signature: Option<u64>, textures_changed: bool) -> bool {
        textures_changed || signature.is_none() || signature != self.signature
    }

    /// Draws the panel into the layer (its buffers already updated for this frame).
    pub fn redraw(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        egui_renderer: &egui_wgpu::Renderer,
        paint_jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
        signature: Option<u64>,
    ) {
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("viewer: panel layer"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.color.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        // egui's renderer takes a 'static pass.
        let mut pass = pass.forget_lifetime();
        egui_renderer.render(&mut pass, paint_jobs, screen);
        drop(pass);
        self.signature = signature;
        self.bounds = bounds(paint_jobs, screen);
    }

    /// Lays the panel over what `pass` holds (a target of the layer's size and format).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, blit: &Blit) {
        if let Some([x, y, w, h]) = self.bounds {
            pass.set_scissor_rect(x, y, w, h);
            blit.draw(pass, self.color.format, Mode::Over, &self.group);
        }
    }
}

/// The frame's blit and the panel layer over it (if given), in one render pass into `view`.
pub(super) fn compose(encoder: &mut wgpu::CommandEncoder, view: &wgpu::TextureView, format: wgpu::TextureFormat, blit: &Blit, frame: &wgpu::BindGroup, panel: Option<&PanelLayer>) {
    // The blit covers every pixel: nothing to load.
    let mut pass = crate::device::black_pass(encoder, view, "viewer: blit + panel");
    blit.draw(&mut pass, format, Mode::Copy, frame);
    if let Some(panel) = panel {
        panel.draw(&mut pass, blit);
    }
}
