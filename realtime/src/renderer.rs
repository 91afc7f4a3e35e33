//! The [`Renderer`]: the GPU ([`crate::device`]) and the caches of shader modules and pipelines
//! ([`crate::pipelines`]), and the frame itself: it plans a scene ([`crate::plan`]), prepares it
//! ([`Prepared`]) and records the plan's passes. One renderer serves headless capture, the
//! tests, the benchmark and the viewer; they differ only in the target they hand to
//! [`Renderer::render`] or [`Renderer::encode`].

use std::collections::HashMap;

use scene::{Effects, Scene, Shading, View};

use crate::device::{black_pass, quiet_device_select, Gpu, MaterialLayout};
use crate::error::Error;
use crate::flat;
use crate::formats::{DEPTH_FORMAT, MASK_FORMAT};
use crate::pipelines::Pipelines;
use crate::plan::{FramePlan, PipelineKey, PlanTargets, ShaderKind};
use crate::prepared::Prepared;

/// Where a draw pass reads what.
pub(crate) mod group {
    /// Frame uniform.
    pub const FRAME: u32 = 0;
    /// Object uniform (dynamic offset).
    pub const OBJECT: u32 = 1;
    /// The lighting block.
    pub const LIGHTING: u32 = 2;
    /// Textures, per-face components, or the compute pass's buffers.
    pub const MATERIAL: u32 = 3;
}

/// The wgpu renderer of the frame contract.
///
/// Owns the device and queue, the bind group layouts, a sampler per sampler state, and the caches of shader
/// modules and pipelines (compiled on first use, kept for the renderer's life). Scene data
/// lives in a [`Prepared`]. `Renderer` is `Send + Sync`: tests share one.
pub struct Renderer {
    /// The device, its shared layouts and samplers (what a [`Prepared`] is made with).
    gpu: Gpu,
    stencil_format: wgpu::TextureFormat,
    pipelines: Pipelines,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer").field("adapter", &self.gpu.adapter_info().name).field("backend", &self.gpu.adapter_info().backend).finish()
    }
}

/// Features the renderer uses where the adapter has them.
const WANTED_FEATURES: wgpu::Features = wgpu::Features::PRIMITIVE_INDEX.union(wgpu::Features::DEPTH32FLOAT_STENCIL8);

impl Renderer {
    /// A renderer on the first suitable adapter, without a window: Vulkan, Metal or DX12
    /// first, then GL; `WGPU_BACKEND` and the other `wgpu` environment variables apply.
    pub fn new_headless() -> Result<Renderer, Error> {
        quiet_device_select();
        let from_env = std::env::var_os("WGPU_BACKEND").is_some();
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if !from_env {
            desc.backends = wgpu::Backends::PRIMARY;
        }
        let instance = wgpu::Instance::new(desc);
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            ..Default::default()
        };
        let adapter = match pollster::block_on(instance.request_adapter(&options)) {
            Ok(a) => a,
            Err(first) if !from_env => {
                // No Vulkan/Metal/DX12 driver: try GL before giving up.
                let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
                desc.backends = wgpu::Backends::GL;
                let gl = wgpu::Instance::new(desc);
                pollster::block_on(gl.request_adapter(&options)).map_err(|_| Error::NoAdapter(first.to_string()))?
            }
            Err(e) => return Err(Error::NoAdapter(e.to_string())),
        };
        Self::from_adapter(&adapter)
    }

    /// A renderer on a device of its own opened on `adapter`.
    pub fn from_adapter(adapter: &wgpu::Adapter) -> Result<Renderer, Error> {
        let info = adapter.get_info();
        let desc = wgpu::DeviceDescriptor {
            label: Some("verity realtime"),
            required_features: adapter.features() & WANTED_FEATURES,
            required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&desc))
            .map_err(|e| Error::Device { adapter: info.name.clone(), message: e.to_string() })?;
        Ok(Self::new(info, device, queue))
    }

    /// A renderer on an existing device (e.g. the viewer's, which also draws its UI).
    pub fn new(adapter_info: wgpu::AdapterInfo, device: wgpu::Device, queue: wgpu::Queue) -> Renderer {
        let stencil_format = if device.features().contains(wgpu::Features::DEPTH32FLOAT_STENCIL8) {
            wgpu::TextureFormat::Depth32FloatStencil8
        } else {
            wgpu::TextureFormat::Depth24PlusStencil8
        };
        let gpu = Gpu::new(adapter_info, device, queue);
        let pipelines = Pipelines::new(&gpu);
        Renderer { gpu, stencil_format, pipelines }
    }

    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        self.gpu.device()
    }

    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        self.gpu.queue()
    }

    /// The adapter's description (name, backend, driver).
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        self.gpu.adapter_info()
    }

    /// The depth format of frames with halos: `Depth32FloatStencil8` where the device offers it,
    /// else `Depth24PlusStencil8`.
    pub fn stencil_format(&self) -> wgpu::TextureFormat {
        self.stencil_format
    }

    /// Chooses the depth format of frames with halos: `Depth24PlusStencil8`, or
    /// `Depth32FloatStencil8` where the device has `Features::DEPTH32FLOAT_STENCIL8` (the
    /// default when it does). On lavapipe the 24-bit format is the cheaper one.
    pub fn set_stencil_format(&mut self, format: wgpu::TextureFormat) -> Result<(), Error> {
        let ok = match format {
            wgpu::TextureFormat::Depth24PlusStencil8 => true,
            wgpu::TextureFormat::Depth32FloatStencil8 => self.device().features().contains(wgpu::Features::DEPTH32FLOAT_STENCIL8),
            _ => false,
        };
        if !ok {
            return Err(Error::Mismatch(format!("{format:?} is not a depth-stencil format this device can use for halos")));
        }
        self.stencil_format = format;
        Ok(())
    }

    /// The depth format a frame with these effects needs: with halos
    /// [`Renderer::stencil_format`], without them [`DEPTH_FORMAT`] (no stencil aspect).
    pub fn depth_format_for(&self, effects: &Effects) -> wgpu::TextureFormat {
        if effects.halos.is_empty() {
            DEPTH_FORMAT
        } else {
            self.stencil_format
        }
    }

    /// Whether Flat shading can run (needs `Features::PRIMITIVE_INDEX`).
    pub fn supports_flat(&self) -> bool {
        self.gpu.supports_flat()
    }

    /// The plan of `scene` drawn at its size into a colour target of `color_format`, with or
    /// without the mask target, with the depth format its effects need, without MSAA.
    pub fn plan(&self, scene: &Scene, color_format: wgpu::TextureFormat, masks: bool) -> FramePlan {
        self.plan_with_samples(scene, color_format, masks, 1)
    }

    /// As [`Renderer::plan`], with `samples` MSAA samples per pixel (the plan of the colour
    /// frame a capture at that count draws; see [`crate::CaptureOptions::msaa`]).
    pub fn plan_with_samples(&self, scene: &Scene, color_format: wgpu::TextureFormat, masks: bool, samples: u32) -> FramePlan {
        let depth_format = self.depth_format_for(&Effects::of(scene));
        FramePlan::build(scene, &PlanTargets { size: scene.size, color_format, depth_format, masks, samples, view: View::Color, inject: crate::Mutants::NONE })
    }

    /// The plan of debug view `view` of `scene` (single-sample; see `scene::view`).
    pub fn plan_with_view(&self, scene: &Scene, color_format: wgpu::TextureFormat, masks: bool, view: View) -> FramePlan {
        self.plan_with(scene, color_format, masks, 1, view, crate::Mutants::NONE)
    }

    /// The plan a capture with these options draws: `samples` per pixel, view `view`, and the
    /// mistake `inject` of the catalogue, if any ([`crate::mutants`]).
    pub fn plan_with(
        &self,
        scene: &Scene,
        color_format: wgpu::TextureFormat,
        masks: bool,
        samples: u32,
        view: View,
        inject: crate::Mutants,
    ) -> FramePlan {
        let depth_format = self.depth_format_for(&Effects::of(scene));
        FramePlan::build(scene, &PlanTargets { size: scene.size, color_format, depth_format, masks, samples, view, inject })
    }

    /// The MSAA sample counts this renderer draws with: 1 and 4, the counts WebGPU guarantees
    /// for every format the frame uses (colour, HDR colour, every depth format). wgpu refuses
    /// any other count unless the device was opened with
    /// `Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES`, which this renderer does not ask
    /// for: the frame must not depend on what one adapter happens to offer.
    pub fn sample_counts(&self) -> &'static [u32] {
        &[1, 4]
    }

    /// `Ok` if `samples` is one of [`Renderer::sample_counts`], else
    /// [`Error::UnsupportedSamples`].
    pub fn check_samples(&self, samples: u32) -> Result<(), Error> {
        if self.sample_counts().contains(&samples) {
            Ok(())
        } else {
            Err(Error::UnsupportedSamples { adapter: self.adapter_info().name.clone(), samples, supported: self.sample_counts().to_vec() })
        }
    }

    /// Runs `f` inside a validation error scope and turns a captured error into [`Error::Gpu`].
    pub(crate) fn checked<T>(&self, what: impl FnOnce() -> String, f: impl FnOnce() -> T) -> Result<T, Error> {
        self.gpu.checked(what, f)
    }

    /// As [`Renderer::checked`], also catching out-of-memory errors (see [`Gpu::allocating`]).
    pub(crate) fn allocating<T>(&self, what: impl FnOnce() -> String, f: impl FnOnce() -> T) -> Result<T, Error> {
        self.gpu.allocating(what, f)
    }

    /// The error for `what` needing `needed` past the device limit `limit` (`value`).
    pub(crate) fn over_limit(&self, what: String, needed: String, limit: &'static str, value: u64) -> Error {
        self.gpu.over_limit(what, needed, limit, value)
    }

    /// `Ok` if a frame of `size` fits this device's targets: at least one pixel, each side at
    /// most `max_texture_dimension_2d` (16384 on lavapipe). The readback has no limit of its
    /// own: it copies the frame out in strips of rows that fit `max_buffer_size`.
    pub fn check_frame_size(&self, size: [u32; 2]) -> Result<(), Error> {
        let [w, h] = size;
        if w == 0 || h == 0 {
            return Err(Error::Mismatch(format!("a {w}x{h} frame has no pixels: width and height must be at least 1")));
        }
        let max = self.device().limits().max_texture_dimension_2d;
        for (side, v) in [("width", w), ("height", h)] {
            if v > max {
                return Err(self.over_limit(format!("draw a {w}x{h} frame"), format!("{side} {v}"), "max_texture_dimension_2d", max as u64));
            }
        }
        Ok(())
    }

    /// The render pipeline of `key`, compiled on first use.
    pub fn pipeline(&self, key: &PipelineKey) -> Result<wgpu::RenderPipeline, Error> {
        self.pipelines.render(&self.gpu, key)
    }

    /// How many render pipelines have been compiled so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.count()
    }

    /// Uploads `scene`'s meshes and textures and creates its buffers and bind groups (see
    /// [`Prepared`]). Pipelines are compiled on first use by [`Renderer::render`].
    pub fn prepare(&self, scene: &Scene) -> Result<Prepared, Error> {
        self.allocating(|| format!("preparing scene {:?}", scene.name), || Prepared::new(&self.gpu, scene, None))?
    }

    /// [`Renderer::prepare`] with meshes split into parts of at most `vertices` vertices
    /// (for tests, which split small meshes to check that parts change nothing; meshes are
    /// split where they pass the device's limits anyway).
    #[doc(hidden)]
    pub fn prepare_in_parts(&self, scene: &Scene, vertices: usize) -> Result<Prepared, Error> {
        self.allocating(|| format!("preparing scene {:?}", scene.name), || Prepared::new(&self.gpu, scene, Some(vertices)))?
    }

    /// Records the frame of `scene` into `encoder`: the Flat compute pass if the plan has one,
    /// then one render pass with one clear. Writes this frame's uniforms through the queue (they
    /// take effect at the next submission). Returns the plan it ran.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        prepared: &Prepared,
        scene: &Scene,
        target: &TargetViews<'_>,
    ) -> Result<FramePlan, Error> {
        prepared.check(scene)?;
        if target.size != scene.size {
            return Err(Error::Mismatch(format!(
                "the target is {}x{} but scene {:?} is {}x{}: set scene.size to the target's size",
                target.size[0], target.size[1], scene.name, scene.size[0], scene.size[1]
            )));
        }
        self.check_samples(target.samples)?;
        match (target.samples, target.resolve, target.masks) {
            (1, None, _) => {}
            (1, Some(_), _) => return Err(Error::Mismatch("a single-sample target has no resolve target: set resolve to None".into())),
            (_, None, _) => {
                return Err(Error::Mismatch(format!(
                    "a {}-sample colour target needs a single-sample resolve target to receive the frame",
                    target.samples
                )))
            }
            (_, Some(_), Some(_)) => {
                return Err(Error::Mismatch(format!(
                    "the mask target ({MASK_FORMAT:?}) cannot be resolved: draw masks in a single-sample frame, not with {} samples",
                    target.samples
                )))
            }
            (_, Some(_), None) => {}
        }
        if target.view != View::Color && target.samples != 1 {
            return Err(Error::Mismatch(format!(
                "the {} view is single-sample (it shows what each pixel centre sees): draw it without MSAA, not with {} samples",
                target.view, target.samples
            )));
        }
        // The stencil view's second pass reads the stencil aspect; without one (no halos) the
        // stencil is all zero and the pass's black clear is the view.
        let stencil_pass = target.view == View::Stencil;
        let stencil_aspect = match target.stencil {
            _ if !(stencil_pass && target.depth_format.has_stencil_aspect()) => None,
            Some(v) => Some(v),
            None => return Err(Error::Mismatch("the stencil view reads the stencil aspect: give TargetViews::stencil (a StencilOnly view of the depth texture)".into())),
        };
        let effects = Effects::of(scene);
        if !effects.halos.is_empty() && !target.depth_format.has_stencil_aspect() {
            return Err(Error::Mismatch(format!(
                "scene {:?} has halos: its depth target needs a stencil aspect, got {:?}",
                scene.name, target.depth_format
            )));
        }
        let plan = FramePlan::build(
            scene,
            &PlanTargets {
                size: target.size,
                color_format: target.color_format,
                depth_format: target.depth_format,
                masks: target.masks.is_some(),
                samples: target.samples,
                view: target.view,
                inject: target.inject,
            },
        );
        let pipelines: Vec<wgpu::RenderPipeline> = plan.draws().map(|d| self.pipeline(&d.key)).collect::<Result<_, _>>()?;
        let compute = plan.compute.as_ref().map(|c| self.pipelines.compute(&self.gpu, c.key)).transpose()?;
        prepared.write_uniforms(&self.gpu, scene, &effects, target.view);
        let sky = match (&plan.sky, &prepared.sky) {
            (Some(s), Some(res)) => {
                let key = crate::sky::gpu::SkyKey {
                    color_format: target.color_format,
                    depth_format: target.depth_format,
                    masks: target.masks.is_some(),
                    samples: target.samples,
                    depth: s.depth,
                    faces_swapped: s.faces_swapped,
                    flipped: s.flipped,
                };
                res.write(&self.gpu, scene, s);
                Some((s.before, res, self.pipelines.sky(&self.gpu, key, &s.pipeline)?))
            }
            (Some(_), None) => return Err(Error::Mismatch(format!("scene {:?} has a sky it did not have when it was prepared: prepare it again", scene.name))),
            _ => None,
        };

        // Flat's faces buffers exist only once a frame shades an object Flat: built here, before
        // anything is recorded, for every object this frame shades Flat.
        let mut flat_resources = HashMap::new();
        for d in plan.passes.iter().flat_map(|p| &p.draws).filter(|d| matches!(d.shader, ShaderKind::Lit { shading: Shading::Flat, .. })) {
            flat_resources.insert(d.object, prepared.flat(&self.gpu, scene, d.object)?);
        }
        if let Some(c) = &plan.compute {
            for d in &c.dispatches {
                if let std::collections::hash_map::Entry::Vacant(e) = flat_resources.entry(d.object) {
                    e.insert(prepared.flat(&self.gpu, scene, d.object)?);
                }
            }
        }
        if let (Some(c), Some(pipeline)) = (&plan.compute, &compute) {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(&c.label), timestamp_writes: None });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(group::FRAME, &prepared.frame_group, &[]);
            pass.set_bind_group(group::LIGHTING, prepared.lighting_group()?, &[]);
            for d in &c.dispatches {
                pass.push_debug_group(&format!("flat faces: {} (object {}, {} faces)", d.object_name, d.object, d.faces));
                pass.set_bind_group(group::OBJECT, &prepared.object_group, &[prepared.object_offset(d.object)]);
                // One dispatch per range of faces (one range unless the mesh is larger than one
                // storage binding); ranges are multiples of the workgroup size, so only a
                // part's last range has a partial workgroup.
                for chunk in &flat_resources[&d.object].chunks {
                    pass.set_bind_group(group::MATERIAL, &chunk.compute_group, &[]);
                    pass.dispatch_workgroups(chunk.faces.div_ceil(flat::WORKGROUP_SIZE), 1, 1);
                }
                pass.pop_debug_group();
            }
        }

        // A surface view shows black where no surface is.
        let [r, g, b, a] = if target.view.is_surface() { [0.0, 0.0, 0.0, 1.0] } else { scene.clear_color };
        // With MSAA the samples are resolved into `target.resolve` at the end of the pass and
        // are not needed after it.
        let color_store = if target.resolve.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store };
        let mut color_attachments = vec![Some(wgpu::RenderPassColorAttachment {
            view: target.color,
            depth_slice: None,
            resolve_target: target.resolve,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }), store: color_store },
        })];
        if let Some(masks) = target.masks {
            color_attachments.push(Some(wgpu::RenderPassColorAttachment {
                view: masks,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), store: wgpu::StoreOp::Store },
            }));
        }
        // Depth and stencil are not needed after the pass: their contents need not be stored.
        let depth_ops = wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard };
        // The stencil view reads the stencil in a second pass.
        let stencil_store = if stencil_pass { wgpu::StoreOp::Store } else { wgpu::StoreOp::Discard };
        let stencil_ops = wgpu::Operations { load: wgpu::LoadOp::Clear(0), store: stencil_store };
        let stencil_pipeline = stencil_pass.then(|| self.pipelines.stencil_view(&self.gpu, target.color_format)).transpose()?;
        let label = format!("frame: {}", scene.name);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(&label),
            color_attachments: &color_attachments,
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: target.depth,
                depth_ops: Some(depth_ops),
                stencil_ops: target.depth_format.has_stencil_aspect().then_some(stencil_ops),
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(group::FRAME, &prepared.frame_group, &[]);
        // Debug groups name each step and draw as the frame contract does, so that a graphics
        // debugger's capture (F12 in the viewer, under RenderDoc) reads like the contract.
        let mut draws = plan.passes.iter().enumerate().flat_map(|(i, p)| p.draws.iter().enumerate().map(move |(k, d)| (i, p, k, d))).zip(&pipelines).peekable();
        // The sky goes before the first draw of step `before` or later (after every draw when
        // there is none); it binds a group 0 of its own, so the frame's is bound again after it.
        let mut sky = sky;
        let mut draw_sky = |pass: &mut wgpu::RenderPass<'_>, i: usize| {
            if let Some((_, res, sky_pipeline)) = sky.take_if(|(before, _, _)| *before <= i) {
                res.draw(pass, &sky_pipeline);
                pass.set_bind_group(group::FRAME, &prepared.frame_group, &[]);
            }
        };
        while let Some(((i, step, k, draw), pipeline)) = draws.next() {
            draw_sky(&mut pass, i);
            if k == 0 {
                pass.push_debug_group(&format!("step {}: {}", step.pass.step(), step.pass.name()));
            }
            pass.push_debug_group(&draw.label);
            pass.set_pipeline(pipeline);
            pass.set_bind_group(group::OBJECT, &prepared.object_group, &[prepared.object_offset(draw.object)]);
            match draw.shader {
                // Bound per range of faces below.
                ShaderKind::Lit { shading: Shading::Flat, .. } => {}
                ShaderKind::Lit { .. } => {
                    pass.set_bind_group(group::LIGHTING, prepared.lighting_group()?, &[]);
                    if MaterialLayout::of(draw.shader).is_some() {
                        pass.set_bind_group(group::MATERIAL, prepared.material(draw.object)?, &[]);
                    }
                }
                ShaderKind::Unlit { textured: true, .. } => {
                    pass.set_bind_group(group::MATERIAL, prepared.material(draw.object)?, &[]);
                }
                ShaderKind::Unlit { textured: false, .. } | ShaderKind::Halo => {}
            }
            if let Some(s) = draw.state.stencil {
                pass.set_stencil_reference(s.reference);
            }
            let mesh = prepared.mesh_of(draw.object);
            let flat_ranges = flat_resources.get(&draw.object).filter(|_| matches!(draw.shader, ShaderKind::Lit { shading: Shading::Flat, .. }));
            // One part unless the mesh passes a buffer limit; parts in triangle order.
            for (p, part) in mesh.parts.iter().enumerate() {
                pass.set_vertex_buffer(0, part.vertices.slice(..));
                pass.set_index_buffer(part.indices.slice(..), wgpu::IndexFormat::Uint32);
                match flat_ranges {
                    // One draw per range of faces: the primitive index restarts at 0 in each
                    // draw, as the face index does in the range's faces buffer.
                    Some(resources) => {
                        for chunk in resources.chunks.iter().filter(|c| c.part == p) {
                            pass.set_bind_group(group::MATERIAL, &chunk.draw_group, &[]);
                            pass.draw_indexed(3 * chunk.first_face..3 * (chunk.first_face + chunk.faces), 0, 0..1);
                        }
                    }
                    None => pass.draw_indexed(0..3 * part.faces, 0, 0..1),
                }
            }
            pass.pop_debug_group();
            if draws.peek().is_none_or(|((_, _, next, _), _)| *next == 0) {
                pass.pop_debug_group();
            }
        }
        draw_sky(&mut pass, usize::MAX);
        drop(pass);
        if let Some(pipeline) = stencil_pipeline {
            let mut pass = black_pass(encoder, target.color, "view stencil: the stencil bits after the frame");
            if let Some(stencil) = stencil_aspect {
                let group = self.device().create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("view stencil: the stencil aspect"),
                    layout: self.pipelines.stencil_view_layout(),
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(stencil) }],
                });
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.draw(0..3, 0..1);
            }
        }
        Ok(plan)
    }

    /// Records and submits the frame of `scene` into `target` (see [`Renderer::encode`]);
    /// returns the plan it ran and the submission.
    pub fn render(&self, prepared: &Prepared, scene: &Scene, target: &TargetViews<'_>) -> Result<(FramePlan, wgpu::SubmissionIndex), Error> {
        let mut encoder = self.device().create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        let plan = self.encode(&mut encoder, prepared, scene, target)?;
        let index = self.checked(|| format!("drawing scene {:?}", scene.name), || self.queue().submit([encoder.finish()]))?;
        Ok((plan, index))
    }

    /// Blocks until all submitted work has finished.
    pub fn wait_idle(&self) -> Result<(), Error> {
        self.device()
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| Error::Gpu { what: "waiting for the GPU".into(), message: e.to_string() })
    }
}

/// The views a frame is drawn into.
#[derive(Clone, Copy, Debug)]
pub struct TargetViews<'a> {
    /// Size in pixels (must equal the scene's size).
    pub size: [u32; 2],
    /// Colour target: the frame itself, or with `samples > 1` the multisampled target whose
    /// samples are resolved into `resolve`.
    pub color: &'a wgpu::TextureView,
    /// Its format.
    pub color_format: wgpu::TextureFormat,
    /// Depth (and stencil) target.
    pub depth: &'a wgpu::TextureView,
    /// Its format: with halos it needs a stencil aspect.
    pub depth_format: wgpu::TextureFormat,
    /// The mask target ([`MASK_FORMAT`]), if masks are wanted (single-sample frames only: an
    /// integer target cannot be resolved).
    pub masks: Option<&'a wgpu::TextureView>,
    /// MSAA samples per pixel of `color` and `depth` (1: none; see
    /// [`Renderer::sample_counts`]).
    pub samples: u32,
    /// With `samples > 1`, the single-sample colour target (same format) that receives the
    /// resolved frame; `None` with 1 sample.
    pub resolve: Option<&'a wgpu::TextureView>,
    /// What the frame shows (`scene::view`; anything but the colour needs `samples == 1`).
    pub view: View,
    /// A `StencilOnly` view of `depth` (its texture with `TEXTURE_BINDING` usage), which the
    /// stencil view reads; needed only for that view of a frame with halos.
    pub stencil: Option<&'a wgpu::TextureView>,
    /// The mistakes (and variants) of the catalogue drawn into the frame ([`crate::mutants`]);
    /// none (the contract) everywhere but `compare mutants`, `compare explain`'s benches and
    /// `--inject`.
    pub inject: crate::Mutants,
}
