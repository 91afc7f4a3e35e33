//! The [`Renderer`]: the device, the bind group layouts, and the caches of shader modules and
//! pipelines. One renderer serves headless capture, the tests, the benchmark and the viewer;
//! they differ only in the target they hand to [`Renderer::render`] or [`Renderer::encode`].

use std::collections::HashMap;
use std::sync::Mutex;

use scene::{Effects, Scene, Shading, View};

use crate::error::Error;
use crate::plan::{Blend, Compare, Cull, FramePlan, MaskChannel, PipelineKey, PlanTargets, ShaderKind, StencilOp};
use crate::prepared::Prepared;
use crate::shaders::Maps;
use crate::{flat, halo, opaque};

/// The colour format of captured frames (not sRGB: values are written as computed).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The colour format of the HDR copy (blending works on it, nothing is clamped).
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The mask target's format: R object, G halo, B glass, A coverage.
pub const MASK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Uint;
/// The depth format of frames without halos (no stencil aspect at all).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Bytes per interleaved vertex: position (3 × f32), normal (3), uv (2).
pub const VERTEX_BYTES: u64 = 32;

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

/// Which material bind group layout (group 3) a pipeline uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum MaterialLayout {
    /// Lit Phong/Gouraud with at least one map.
    Maps(Maps),
    /// Lit Flat: the per-face components, plus maps.
    Flat(Maps),
    /// Unlit with a texture.
    UnlitTexture,
    /// The Flat compute pass: vertices, indices, faces.
    FlatCompute,
}

impl MaterialLayout {
    /// The material layout of a shader, if it binds group 3.
    pub(crate) fn of(shader: ShaderKind) -> Option<MaterialLayout> {
        match shader {
            ShaderKind::Lit { shading: Shading::Flat, maps, .. } => Some(MaterialLayout::Flat(maps)),
            ShaderKind::Lit { maps, .. } if maps.diffuse || maps.specular => Some(MaterialLayout::Maps(maps)),
            ShaderKind::Unlit { textured: true, .. } => Some(MaterialLayout::UnlitTexture),
            _ => None,
        }
    }
}

/// Which WGSL module (before pipeline constants).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum ModuleKey {
    Lit { maps: Maps, masks: bool },
    Flat { maps: Maps, masks: bool },
    Unlit { textured: bool, masks: bool },
    Halo { masks: bool },
    FlatCompute,
}

impl ModuleKey {
    fn of(shader: ShaderKind, masks: bool) -> ModuleKey {
        match shader {
            ShaderKind::Lit { shading: Shading::Flat, maps, .. } => ModuleKey::Flat { maps, masks },
            ShaderKind::Lit { maps, .. } => ModuleKey::Lit { maps, masks },
            ShaderKind::Unlit { textured, .. } => ModuleKey::Unlit { textured, masks },
            ShaderKind::Halo => ModuleKey::Halo { masks },
        }
    }

    fn source(self) -> String {
        match self {
            ModuleKey::Lit { maps, masks } => opaque::lit_source(maps, masks),
            ModuleKey::Flat { maps, masks } => flat::draw_source(maps, masks),
            ModuleKey::Unlit { textured, masks } => opaque::unlit_source(textured, masks),
            ModuleKey::Halo { masks } => halo::source(masks),
            ModuleKey::FlatCompute => flat::compute_source(),
        }
    }
}

pub(crate) struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
    pub lighting: wgpu::BindGroupLayout,
    materials: Mutex<HashMap<MaterialLayout, wgpu::BindGroupLayout>>,
}

/// The wgpu renderer of the frame contract.
///
/// Owns the device and queue, the bind group layouts, a sampler per sampler state, and the caches of shader
/// modules and pipelines (compiled on first use, kept for the renderer's life). Scene data
/// lives in a [`Prepared`]. `Renderer` is `Send + Sync`: tests share one.
pub struct Renderer {
    adapter_info: wgpu::AdapterInfo,
    device: wgpu::Device,
    queue: wgpu::Queue,
    stencil_format: wgpu::TextureFormat,
    uniform_alignment: u64,
    pub(crate) layouts: Layouts,
    /// One sampler per texture sampler state (`scene::texture::Sampler`), made on first use.
    samplers: Mutex<HashMap<scene::texture::Sampler, wgpu::Sampler>>,
    modules: Mutex<HashMap<ModuleKey, wgpu::ShaderModule>>,
    pipelines: Mutex<HashMap<PipelineKey, wgpu::RenderPipeline>>,
    compute_pipelines: Mutex<HashMap<crate::plan::ComputeKey, wgpu::ComputePipeline>>,
    /// The stencil view's pass: its bind group layout and its pipeline per colour format.
    stencil_view_layout: wgpu::BindGroupLayout,
    stencil_view_pipelines: Mutex<HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>>,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer").field("adapter", &self.adapter_info.name).field("backend", &self.adapter_info.backend).finish()
    }
}

/// Features the renderer uses where the adapter has them.
const WANTED_FEATURES: wgpu::Features = wgpu::Features::PRIMITIVE_INDEX.union(wgpu::Features::DEPTH32FLOAT_STENCIL8);

impl Renderer {
    /// The sampler of sampler state `state` (made on first use): the texture object's state of
    /// the original (`glTexParameter`) as a wgpu sampler. No mipmaps is level 0 alone
    /// (`lod_max_clamp = 0`), as `GL_LINEAR` minification reads level 0 only.
    pub(crate) fn sampler(&self, state: scene::texture::Sampler) -> wgpu::Sampler {
        use scene::texture::{Filter, Mipmaps, Wrap};
        let mut cache = self.samplers.lock().expect("sampler cache");
        cache
            .entry(state)
            .or_insert_with(|| {
                let filter = match state.filter {
                    Filter::Linear => wgpu::FilterMode::Linear,
                    Filter::Nearest => wgpu::FilterMode::Nearest,
                };
                let address = match state.wrap {
                    Wrap::Repeat => wgpu::AddressMode::Repeat,
                    Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
                };
                let (mipmap_filter, lod_max_clamp) = match state.mipmaps {
                    Mipmaps::None => (wgpu::MipmapFilterMode::Nearest, 0.0),
                    Mipmaps::Nearest => (wgpu::MipmapFilterMode::Nearest, 32.0),
                    Mipmaps::Linear => (wgpu::MipmapFilterMode::Linear, 32.0),
                };
                self.device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some(&format!("textures: {}", state.label())),
                    address_mode_u: address,
                    address_mode_v: address,
                    address_mode_w: address,
                    mag_filter: filter,
                    min_filter: filter,
                    mipmap_filter,
                    lod_min_clamp: 0.0,
                    lod_max_clamp,
                    ..Default::default()
                })
            })
            .clone()
    }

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
        let uniform_alignment = (device.limits().min_uniform_buffer_offset_alignment as u64).max(256);
        let all = wgpu::ShaderStages::VERTEX_FRAGMENT | wgpu::ShaderStages::COMPUTE;
        let uniform = |binding: u32, dynamic: bool, size: u64| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: all,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: dynamic,
                min_binding_size: wgpu::BufferSize::new(size),
            },
            count: None,
        };
        let layouts = Layouts {
            frame: device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("group 0: frame"),
                entries: &[uniform(0, false, std::mem::size_of::<crate::uniforms::FrameUniform>() as u64)],
            }),
            object: device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("group 1: object"),
                entries: &[uniform(0, true, std::mem::size_of::<crate::uniforms::ObjectUniform>() as u64)],
            }),
            lighting: device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("group 2: lighting block"),
                entries: &[uniform(0, false, scene::LIGHTING_BLOCK_SIZE as u64)],
            }),
            materials: Mutex::new(HashMap::new()),
        };
        let stencil_view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view stencil: the stencil aspect"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        Renderer {
            stencil_view_layout,
            stencil_view_pipelines: Mutex::new(HashMap::new()),
            adapter_info,
            device,
            queue,
            stencil_format,
            uniform_alignment,
            layouts,
            samplers: Mutex::new(HashMap::new()),
            modules: Mutex::new(HashMap::new()),
            pipelines: Mutex::new(HashMap::new()),
            compute_pipelines: Mutex::new(HashMap::new()),
        }
    }

    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The adapter's description (name, backend, driver).
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.adapter_info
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
            wgpu::TextureFormat::Depth32FloatStencil8 => self.device.features().contains(wgpu::Features::DEPTH32FLOAT_STENCIL8),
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
        self.device.features().contains(wgpu::Features::PRIMITIVE_INDEX)
    }

    pub(crate) fn uniform_alignment(&self) -> u64 {
        self.uniform_alignment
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
            Err(Error::UnsupportedSamples { adapter: self.adapter_info.name.clone(), samples, supported: self.sample_counts().to_vec() })
        }
    }

    /// Runs `f` inside a validation error scope and turns a captured error into [`Error::Gpu`].
    pub(crate) fn checked<T>(&self, what: impl FnOnce() -> String, f: impl FnOnce() -> T) -> Result<T, Error> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out = f();
        match pollster::block_on(scope.pop()) {
            None => Ok(out),
            Some(e) => Err(Error::Gpu { what: what(), message: e.to_string() }),
        }
    }

    /// As [`Renderer::checked`], also catching out-of-memory errors (creating targets and
    /// uploading scenes: a large frame or mesh can exhaust the device's memory, on lavapipe the
    /// machine's).
    pub(crate) fn allocating<T>(&self, what: impl FnOnce() -> String, f: impl FnOnce() -> T) -> Result<T, Error> {
        let memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out = f();
        let invalid = pollster::block_on(validation.pop());
        let oom = pollster::block_on(memory.pop());
        if let Some(e) = oom {
            return Err(Error::OutOfMemory { adapter: self.adapter_info.name.clone(), what: what(), message: e.to_string() });
        }
        match invalid {
            None => Ok(out),
            Some(e) => Err(Error::Gpu { what: what(), message: e.to_string() }),
        }
    }

    /// The error for `what` needing `needed` past the device limit `limit` (`value`).
    pub(crate) fn over_limit(&self, what: String, needed: String, limit: &'static str, value: u64) -> Error {
        Error::Limit { adapter: self.adapter_info.name.clone(), what, needed, limit, value }
    }

    /// `Ok` if a frame of `size` fits this device's targets: at least one pixel, each side at
    /// most `max_texture_dimension_2d` (16384 on lavapipe). The readback has no limit of its
    /// own: it copies the frame out in strips of rows that fit `max_buffer_size`.
    pub fn check_frame_size(&self, size: [u32; 2]) -> Result<(), Error> {
        let [w, h] = size;
        if w == 0 || h == 0 {
            return Err(Error::Mismatch(format!("a {w}x{h} frame has no pixels: width and height must be at least 1")));
        }
        let max = self.device.limits().max_texture_dimension_2d;
        for (side, v) in [("width", w), ("height", h)] {
            if v > max {
                return Err(self.over_limit(format!("draw a {w}x{h} frame"), format!("{side} {v}"), "max_texture_dimension_2d", max as u64));
            }
        }
        Ok(())
    }

    pub(crate) fn material_layout(&self, key: MaterialLayout) -> wgpu::BindGroupLayout {
        let mut cache = self.layouts.materials.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry(key)
            .or_insert_with(|| {
                let fragment = wgpu::ShaderStages::FRAGMENT;
                let storage = |binding: u32, read_only: bool, visibility: wgpu::ShaderStages| wgpu::BindGroupLayoutEntry {
                    binding,
                    visibility,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                };
                let texture = |binding: u32| wgpu::BindGroupLayoutEntry {
                    binding,
                    visibility: fragment,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                };
                let sampler = wgpu::BindGroupLayoutEntry {
                    binding: crate::shaders::SAMPLER_BINDING,
                    visibility: fragment,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                };
                let maps_entries = |maps: Maps| {
                    let mut e = vec![];
                    if maps.diffuse || maps.specular {
                        e.push(sampler);
                    }
                    if maps.diffuse {
                        e.push(texture(crate::shaders::DIFFUSE_MAP_BINDING));
                    }
                    if maps.specular {
                        e.push(texture(crate::shaders::SPECULAR_MAP_BINDING));
                    }
                    e
                };
                let (label, entries) = match key {
                    MaterialLayout::Maps(maps) => ("group 3: maps", maps_entries(maps)),
                    MaterialLayout::Flat(maps) => {
                        let mut e = vec![storage(crate::shaders::FACES_BINDING, true, fragment)];
                        e.extend(maps_entries(maps));
                        ("group 3: flat faces + maps", e)
                    }
                    MaterialLayout::UnlitTexture => ("group 3: unlit texture", vec![sampler, texture(crate::shaders::DIFFUSE_MAP_BINDING)]),
                    MaterialLayout::FlatCompute => {
                        let c = wgpu::ShaderStages::COMPUTE;
                        ("group 3: flat compute (vertices, indices, faces)", vec![storage(0, true, c), storage(1, true, c), storage(2, false, c)])
                    }
                };
                self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
            })
            .clone()
    }

    fn module(&self, key: ModuleKey) -> Result<wgpu::ShaderModule, Error> {
        if let Some(m) = self.modules.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return Ok(m.clone());
        }
        let source = key.source();
        let module = self.checked(
            || format!("compiling the WGSL module {key:?}"),
            || {
                self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(&format!("{key:?}")),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
            },
        )?;
        self.modules.lock().unwrap_or_else(|e| e.into_inner()).insert(key, module.clone());
        Ok(module)
    }

    /// The render pipeline of `key`, compiled on first use.
    pub fn pipeline(&self, key: &PipelineKey) -> Result<wgpu::RenderPipeline, Error> {
        if let Some(p) = self.pipelines.lock().unwrap_or_else(|e| e.into_inner()).get(key) {
            return Ok(p.clone());
        }
        let pipeline = self.create_pipeline(key)?;
        self.pipelines.lock().unwrap_or_else(|e| e.into_inner()).insert(*key, pipeline.clone());
        Ok(pipeline)
    }

    /// How many render pipelines have been compiled so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    fn create_pipeline(&self, key: &PipelineKey) -> Result<wgpu::RenderPipeline, Error> {
        if matches!(key.shader, ShaderKind::Lit { shading: Shading::Flat, .. }) && !self.supports_flat() {
            return Err(self.no_primitive_index());
        }
        let module = self.module(ModuleKey::of(key.shader, key.masks))?;
        let material = MaterialLayout::of(key.shader).map(|m| self.material_layout(m));
        let lit = matches!(key.shader, ShaderKind::Lit { shading: Shading::Phong | Shading::Gouraud, .. });
        let groups: [Option<&wgpu::BindGroupLayout>; 4] =
            [Some(&self.layouts.frame), Some(&self.layouts.object), lit.then_some(&self.layouts.lighting), material.as_ref()];
        let label = key.label();
        let layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        let state = key.state();
        let (vs, fs) = key.shader.entry_points(key.view);
        let constants: Vec<(&str, f64)> = key.constants().iter().map(|c| (c.name, c.value)).collect();
        let options = || wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false };
        let blend = state.blend.map(|b| {
            use wgpu::BlendFactor::{One, OneMinusSrcAlpha, SrcAlpha};
            let (src_factor, dst_factor) = match b {
                Blend::AlphaOver => (SrcAlpha, OneMinusSrcAlpha),
                Blend::Additive => (SrcAlpha, One),
                Blend::Premultiplied => (One, OneMinusSrcAlpha),
                Blend::FactorsSwapped => (OneMinusSrcAlpha, SrcAlpha),
            };
            let over = wgpu::BlendComponent { src_factor, dst_factor, operation: wgpu::BlendOperation::Add };
            wgpu::BlendState { color: over, alpha: over }
        });
        let write_mask = if key.writes_color() { wgpu::ColorWrites::ALL } else { wgpu::ColorWrites::empty() };
        let mut targets = vec![Some(wgpu::ColorTargetState { format: key.color_format, blend, write_mask })];
        if key.masks {
            let channel = match state.mask {
                MaskChannel::Object => wgpu::ColorWrites::RED,
                MaskChannel::Halo => wgpu::ColorWrites::GREEN,
                MaskChannel::Glass => wgpu::ColorWrites::BLUE,
            };
            targets.push(Some(wgpu::ColorTargetState {
                format: MASK_FORMAT,
                blend: None,
                write_mask: channel | wgpu::ColorWrites::ALPHA,
            }));
        }
        let stencil = match state.stencil {
            None => wgpu::StencilState::default(),
            Some(s) => {
                let face = wgpu::StencilFaceState {
                    compare: compare(s.compare),
                    fail_op: stencil_op(s.fail_op),
                    depth_fail_op: stencil_op(s.depth_fail_op),
                    pass_op: stencil_op(s.pass_op),
                };
                wgpu::StencilState { front: face, back: face, read_mask: s.read_mask, write_mask: s.write_mask }
            }
        };
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: VERTEX_BYTES,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
        };
        self.checked(
            || format!("creating the pipeline {label:?}"),
            || {
                self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(&label),
                    layout: Some(&layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some(vs),
                        compilation_options: options(),
                        buffers: &[Some(vertex_layout)],
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        front_face: wgpu::FrontFace::Ccw,
                        cull_mode: match state.cull {
                            Cull::Back => Some(wgpu::Face::Back),
                            Cull::None => None,
                            Cull::Front => Some(wgpu::Face::Front),
                        },
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: key.depth_format,
                        depth_write_enabled: Some(state.depth_write),
                        depth_compare: Some(compare(state.depth_compare)),
                        stencil,
                        bias: wgpu::DepthBiasState::default(),
                    }),
                    multisample: wgpu::MultisampleState { count: key.samples, ..Default::default() },
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some(fs),
                        compilation_options: options(),
                        targets: &targets,
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            },
        )
    }

    /// The Flat compute pipeline specialised for `(blinn, spot)`, compiled on first use.
    pub(crate) fn compute_pipeline(&self, key: crate::plan::ComputeKey) -> Result<wgpu::ComputePipeline, Error> {
        if let Some(p) = self.compute_pipelines.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return Ok(p.clone());
        }
        if !self.supports_flat() {
            return Err(self.no_primitive_index());
        }
        let module = self.module(ModuleKey::FlatCompute)?;
        let compute = self.material_layout(MaterialLayout::FlatCompute);
        let groups = [Some(&self.layouts.frame), Some(&self.layouts.object), Some(&self.layouts.lighting), Some(&compute)];
        let mut label = format!("flat: per-face components (blinn {}, spot {})", key.0, crate::plan::spot_name(key.1));
        if !key.2.is_empty() {
            label += &format!(" inject {}", key.2);
        }
        let layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        let constants: Vec<(&str, f64)> = crate::plan::with_mutant(crate::plan::lighting_constants(key.0, key.1), key.2, key.3).iter().map(|c| (c.name, c.value)).collect();
        let pipeline = self.checked(
            || format!("creating the pipeline {label:?}"),
            || {
                self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(&label),
                    layout: Some(&layout),
                    module: &module,
                    entry_point: Some("cs_faces"),
                    compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false },
                    cache: None,
                })
            },
        )?;
        self.compute_pipelines.lock().unwrap_or_else(|e| e.into_inner()).insert(key, pipeline.clone());
        Ok(pipeline)
    }

    fn no_primitive_index(&self) -> Error {
        Error::MissingFeature {
            adapter: self.adapter_info.name.clone(),
            feature: "Features::PRIMITIVE_INDEX",
            needed_for: "Flat shading (per-face components read by primitive index)",
        }
    }

    /// Uploads `scene`'s meshes and textures and creates its buffers and bind groups (see
    /// [`Prepared`]). Pipelines are compiled on first use by [`Renderer::render`].
    pub fn prepare(&self, scene: &Scene) -> Result<Prepared, Error> {
        self.allocating(|| format!("preparing scene {:?}", scene.name), || Prepared::new(self, scene, None))?
    }

    /// [`Renderer::prepare`] with meshes split into parts of at most `vertices` vertices
    /// (for tests, which split small meshes to check that parts change nothing; meshes are
    /// split where they pass the device's limits anyway).
    #[doc(hidden)]
    pub fn prepare_in_parts(&self, scene: &Scene, vertices: usize) -> Result<Prepared, Error> {
        self.allocating(|| format!("preparing scene {:?}", scene.name), || Prepared::new(self, scene, Some(vertices)))?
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
        let compute = plan.compute.as_ref().map(|c| self.compute_pipeline(c.key)).transpose()?;
        prepared.write_uniforms(self, scene, &effects, target.view);

        // Flat's faces buffers exist only once a frame shades an object Flat: built here, before
        // anything is recorded, for every object this frame shades Flat.
        let mut flat_resources = HashMap::new();
        for d in plan.passes.iter().flat_map(|p| &p.draws).filter(|d| matches!(d.shader, ShaderKind::Lit { shading: Shading::Flat, .. })) {
            flat_resources.insert(d.object, prepared.flat(self, scene, d.object)?);
        }
        if let Some(c) = &plan.compute {
            for d in &c.dispatches {
                if let std::collections::hash_map::Entry::Vacant(e) = flat_resources.entry(d.object) {
                    e.insert(prepared.flat(self, scene, d.object)?);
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
        let stencil_pipeline = stencil_pass.then(|| self.stencil_view_pipeline(target.color_format)).transpose()?;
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
        let mut draws = plan.passes.iter().flat_map(|p| p.draws.iter().enumerate().map(move |(k, d)| (p, k, d))).zip(&pipelines).peekable();
        while let Some(((step, k, draw), pipeline)) = draws.next() {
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
            if draws.peek().is_none_or(|((_, next, _), _)| *next == 0) {
                pass.pop_debug_group();
            }
        }
        drop(pass);
        if let Some(pipeline) = stencil_pipeline {
            let mut pass = black_pass(encoder, target.color, "view stencil: the stencil bits after the frame");
            if let Some(stencil) = stencil_aspect {
                let group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("view stencil: the stencil aspect"),
                    layout: &self.stencil_view_layout,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(stencil) }],
                });
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.draw(0..3, 0..1);
            }
        }
        Ok(plan)
    }

    /// The stencil view's full-screen pipeline for colour format `format`.
    fn stencil_view_pipeline(&self, format: wgpu::TextureFormat) -> Result<wgpu::RenderPipeline, Error> {
        if let Some(p) = self.stencil_view_pipelines.lock().unwrap_or_else(|e| e.into_inner()).get(&format) {
            return Ok(p.clone());
        }
        let source = crate::shaders::compose(&[&crate::shaders::stencil_palette_snippet(), crate::shaders::STENCIL_VIEW]);
        let pipeline = self.checked(
            || "creating the stencil view's pipeline".into(),
            || {
                let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("view stencil"),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
                let layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("view stencil"),
                    bind_group_layouts: &[Some(&self.stencil_view_layout)],
                    immediate_size: 0,
                });
                self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("view stencil: full-screen, each bit its colour"),
                    layout: Some(&layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some("vs_fullscreen"),
                        compilation_options: Default::default(),
                        buffers: &[],
                    },
                    primitive: wgpu::PrimitiveState::default(),
                    depth_stencil: None,
                    multisample: wgpu::MultisampleState::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some("fs_stencil"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            },
        )?;
        self.stencil_view_pipelines.lock().unwrap_or_else(|e| e.into_inner()).insert(format, pipeline.clone());
        Ok(pipeline)
    }

    /// Records and submits the frame of `scene` into `target` (see [`Renderer::encode`]);
    /// returns the plan it ran and the submission.
    pub fn render(&self, prepared: &Prepared, scene: &Scene, target: &TargetViews<'_>) -> Result<(FramePlan, wgpu::SubmissionIndex), Error> {
        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        let plan = self.encode(&mut encoder, prepared, scene, target)?;
        let index = self.checked(|| format!("drawing scene {:?}", scene.name), || self.queue.submit([encoder.finish()]))?;
        Ok((plan, index))
    }

    /// Blocks until all submitted work has finished.
    pub fn wait_idle(&self) -> Result<(), Error> {
        self.device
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

/// Mesa's Vulkan device-selection layer (an implicit layer of every Vulkan application) asks
/// Wayland and X11 for a display while the loader enumerates devices, and libwayland prints
/// "error: XDG_RUNTIME_DIR is invalid or not set in the environment." on a headless machine,
/// once per instance. With no display to choose a GPU for, the layer has nothing to do: a
/// headless renderer disables it (its own switch, `NODEVICE_SELECT=1`) unless a display or a
/// device choice is set — once per process, before the first instance. Binaries call it first
/// thing in `main`, before any thread starts; [`Renderer::new_headless`] calls it too.
pub fn quiet_device_select() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let unset = |k: &str| std::env::var_os(k).is_none_or(|v| v.is_empty());
        if unset("WAYLAND_DISPLAY") && unset("DISPLAY") && unset("MESA_VK_DEVICE_SELECT") && unset("NODEVICE_SELECT") {
            std::env::set_var("NODEVICE_SELECT", "1");
        }
    });
}

/// A render pass into `view` alone (no depth), cleared to black: for full-screen passes.
pub(crate) fn black_pass<'e>(encoder: &'e mut wgpu::CommandEncoder, view: &wgpu::TextureView, label: &str) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

fn compare(c: Compare) -> wgpu::CompareFunction {
    match c {
        Compare::Less => wgpu::CompareFunction::Less,
        Compare::Always => wgpu::CompareFunction::Always,
        Compare::Equal => wgpu::CompareFunction::Equal,
        Compare::NotEqual => wgpu::CompareFunction::NotEqual,
    }
}

fn stencil_op(o: StencilOp) -> wgpu::StencilOperation {
    match o {
        StencilOp::Keep => wgpu::StencilOperation::Keep,
        StencilOp::Replace => wgpu::StencilOperation::Replace,
    }
}
