//! The GPU the renderer draws with ([`Gpu`]): the device and queue, the bind group layouts
//! every pipeline shares, one sampler per sampler state, and the error scopes that turn wgpu's
//! validation and out-of-memory errors into [`Error`]s naming what failed.
//!
//! It is the piece the [`crate::Renderer`] (which compiles pipelines and records frames) and
//! the [`crate::Prepared`] scene (whose buffers and bind groups are made on this device, with
//! these layouts) share, so it sits below both: the renderer owns one and hands it to what it
//! prepares, and nothing here knows either of them.

use std::collections::HashMap;
use std::sync::Mutex;

use scene::Shading;

use crate::error::Error;
use crate::plan::ShaderKind;
use crate::shaders::Maps;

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

/// The bind group layouts of groups 0 to 2, shared by every pipeline, and those of group 3
/// made on first use.
pub(crate) struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
    pub lighting: wgpu::BindGroupLayout,
    /// The sky pass's one group: its matrix, sampler and cube map (`crate::sky`).
    pub sky: wgpu::BindGroupLayout,
    materials: Mutex<HashMap<MaterialLayout, wgpu::BindGroupLayout>>,
}

/// The device and what every user of it shares (see the module docs).
pub(crate) struct Gpu {
    adapter_info: wgpu::AdapterInfo,
    device: wgpu::Device,
    queue: wgpu::Queue,
    uniform_alignment: u64,
    pub(crate) layouts: Layouts,
    /// One sampler per texture sampler state (`scene::texture::Sampler`), made on first use.
    samplers: Mutex<HashMap<scene::texture::Sampler, wgpu::Sampler>>,
}

impl Gpu {
    /// The device's shared layouts, made once.
    pub(crate) fn new(adapter_info: wgpu::AdapterInfo, device: wgpu::Device, queue: wgpu::Queue) -> Gpu {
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
            sky: device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("sky: matrix, sampler, cube map"),
                entries: &[
                    wgpu::BindGroupLayoutEntry {
                        binding: 0,
                        visibility: wgpu::ShaderStages::VERTEX,
                        ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: wgpu::BufferSize::new(64) },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 2,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: true },
                            view_dimension: wgpu::TextureViewDimension::Cube,
                            multisampled: false,
                        },
                        count: None,
                    },
                ],
            }),
            materials: Mutex::new(HashMap::new()),
        };
        Gpu { adapter_info, device, queue, uniform_alignment, layouts, samplers: Mutex::new(HashMap::new()) }
    }

    /// The device.
    pub(crate) fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    pub(crate) fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The adapter's description (name, backend, driver).
    pub(crate) fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.adapter_info
    }

    pub(crate) fn uniform_alignment(&self) -> u64 {
        self.uniform_alignment
    }

    /// Whether Flat shading can run (needs `Features::PRIMITIVE_INDEX`).
    pub(crate) fn supports_flat(&self) -> bool {
        self.device.features().contains(wgpu::Features::PRIMITIVE_INDEX)
    }

    pub(crate) fn no_primitive_index(&self) -> Error {
        Error::MissingFeature {
            adapter: self.adapter_info.name.clone(),
            feature: "Features::PRIMITIVE_INDEX",
            needed_for: "Flat shading (per-face components read by primitive index)",
        }
    }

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

    /// The bind group layout of group 3 for `key` (made on first use).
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
}

/// Mesa's Vulkan device-selection layer (an implicit layer of every Vulkan application) asks
/// Wayland and X11 for a display while the loader enumerates devices, and libwayland prints
/// "error: XDG_RUNTIME_DIR is invalid or not set in the environment." on a headless machine,
/// once per instance. With no display to choose a GPU for, the layer has nothing to do: a
/// headless renderer disables it (its own switch, `NODEVICE_SELECT=1`) unless a display or a
/// device choice is set — once per process, before the first instance. Binaries call it first
/// thing in `main`, before any thread starts; [`Renderer::new_headless`](crate::Renderer::new_headless) calls it too.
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
