//! The renderer's shader modules and pipelines ([`Pipelines`]), each compiled on first use and
//! kept for the renderer's life: a render pipeline per [`PipelineKey`] (its fixed-function
//! state translated from the plan's [`StatePlan`](crate::state::StatePlan) into wgpu's), a
//! Flat compute pipeline per [`ComputeKey`], and the stencil view's full-screen pipeline per
//! colour format.

use std::collections::HashMap;
use std::sync::Mutex;

use scene::Shading;

use crate::device::{Gpu, MaterialLayout};
use crate::error::Error;
use crate::formats::{MASK_FORMAT, VERTEX_BYTES};
use crate::plan::{ComputeKey, PipelineKey, ShaderKind};
use crate::shaders::Maps;
use crate::sky::gpu::SkyKey;
use crate::state::{Blend, Compare, Cull, MaskChannel, StencilOp};
use crate::{flat, halo, opaque};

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

/// The caches of shader modules and pipelines (see the module docs).
pub(crate) struct Pipelines {
    modules: Mutex<HashMap<ModuleKey, wgpu::ShaderModule>>,
    render: Mutex<HashMap<PipelineKey, wgpu::RenderPipeline>>,
    compute: Mutex<HashMap<ComputeKey, wgpu::ComputePipeline>>,
    /// The stencil view's pass: its bind group layout and its pipeline per colour format.
    stencil_view_layout: wgpu::BindGroupLayout,
    stencil_view: Mutex<HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>>,
    /// The sky's pipeline per targets and state (`crate::sky`).
    sky: Mutex<HashMap<SkyKey, wgpu::RenderPipeline>>,
}

impl Pipelines {
    /// Empty caches for pipelines on `gpu`.
    pub(crate) fn new(gpu: &Gpu) -> Pipelines {
        let stencil_view_layout = gpu.device().create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
        Pipelines {
            modules: Mutex::new(HashMap::new()),
            render: Mutex::new(HashMap::new()),
            compute: Mutex::new(HashMap::new()),
            stencil_view_layout,
            stencil_view: Mutex::new(HashMap::new()),
            sky: Mutex::new(HashMap::new()),
        }
    }

    /// The layout of the stencil view's bind group (the stencil aspect).
    pub(crate) fn stencil_view_layout(&self) -> &wgpu::BindGroupLayout {
        &self.stencil_view_layout
    }

    fn module(&self, gpu: &Gpu, key: ModuleKey) -> Result<wgpu::ShaderModule, Error> {
        if let Some(m) = self.modules.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return Ok(m.clone());
        }
        let source = key.source();
        let module = gpu.checked(
            || format!("compiling the WGSL module {key:?}"),
            || {
                gpu.device().create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(&format!("{key:?}")),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
            },
        )?;
        self.modules.lock().unwrap_or_else(|e| e.into_inner()).insert(key, module.clone());
        Ok(module)
    }

    /// The render pipeline of `key`, compiled on first use.
    pub(crate) fn render(&self, gpu: &Gpu, key: &PipelineKey) -> Result<wgpu::RenderPipeline, Error> {
        if let Some(p) = self.render.lock().unwrap_or_else(|e| e.into_inner()).get(key) {
            return Ok(p.clone());
        }
        let pipeline = self.create(gpu, key)?;
        self.render.lock().unwrap_or_else(|e| e.into_inner()).insert(*key, pipeline.clone());
        Ok(pipeline)
    }

    /// How many render pipelines have been compiled so far.
    pub(crate) fn count(&self) -> usize {
        self.render.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    fn create(&self, gpu: &Gpu, key: &PipelineKey) -> Result<wgpu::RenderPipeline, Error> {
        if matches!(key.shader, ShaderKind::Lit { shading: Shading::Flat, .. }) && !gpu.supports_flat() {
            return Err(gpu.no_primitive_index());
        }
        let module = self.module(gpu, ModuleKey::of(key.shader, key.masks))?;
        let material = MaterialLayout::of(key.shader).map(|m| gpu.material_layout(m));
        let lit = matches!(key.shader, ShaderKind::Lit { shading: Shading::Phong | Shading::Gouraud, .. });
        let groups: [Option<&wgpu::BindGroupLayout>; 4] =
            [Some(&gpu.layouts.frame), Some(&gpu.layouts.object), lit.then_some(&gpu.layouts.lighting), material.as_ref()];
        let label = key.label();
        let layout = gpu.device().create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        let state = key.state();
        let (vs, fs) = key.entry_points();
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
        gpu.checked(
            || format!("creating the pipeline {label:?}"),
            || {
                gpu.device().create_render_pipeline(&wgpu::RenderPipelineDescriptor {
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

    /// The sky pipeline for `key`, labelled `label` (compiled on first use).
    pub(crate) fn sky(&self, gpu: &Gpu, key: SkyKey, label: &str) -> Result<wgpu::RenderPipeline, Error> {
        if let Some(p) = self.sky.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return Ok(p.clone());
        }
        let pipeline = crate::sky::gpu::pipeline(gpu, key, label)?;
        self.sky.lock().unwrap_or_else(|e| e.into_inner()).insert(key, pipeline.clone());
        Ok(pipeline)
    }

    /// The Flat compute pipeline specialised for `(blinn, spot)`, compiled on first use.
    pub(crate) fn compute(&self, gpu: &Gpu, key: ComputeKey) -> Result<wgpu::ComputePipeline, Error> {
        if let Some(p) = self.compute.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return Ok(p.clone());
        }
        if !gpu.supports_flat() {
            return Err(gpu.no_primitive_index());
        }
        let module = self.module(gpu, ModuleKey::FlatCompute)?;
        let compute = gpu.material_layout(MaterialLayout::FlatCompute);
        let groups = [Some(&gpu.layouts.frame), Some(&gpu.layouts.object), Some(&gpu.layouts.lighting), Some(&compute)];
        let mut label = format!("flat: per-face components (blinn {}, spot {})", key.0, crate::plan::spot_name(key.1));
        if !key.2.is_empty() {
            label += &format!(" inject {}", key.2);
        }
        let layout = gpu.device().create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&label),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        let constants: Vec<(&str, f64)> = crate::plan::with_mutant(crate::plan::lighting_constants(key.0, key.1), key.2, key.3).iter().map(|c| (c.name, c.value)).collect();
        let pipeline = gpu.checked(
            || format!("creating the pipeline {label:?}"),
            || {
                gpu.device().create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(&label),
                    layout: Some(&layout),
                    module: &module,
                    entry_point: Some("cs_faces"),
                    compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false },
                    cache: None,
                })
            },
        )?;
        self.compute.lock().unwrap_or_else(|e| e.into_inner()).insert(key, pipeline.clone());
        Ok(pipeline)
    }

    /// The stencil view's full-screen pipeline for colour format `format`.
    pub(crate) fn stencil_view(&self, gpu: &Gpu, format: wgpu::TextureFormat) -> Result<wgpu::RenderPipeline, Error> {
        if let Some(p) = self.stencil_view.lock().unwrap_or_else(|e| e.into_inner()).get(&format) {
            return Ok(p.clone());
        }
        let source = crate::shaders::compose(&[&crate::shaders::stencil_palette_snippet(), crate::shaders::STENCIL_VIEW]);
        let pipeline = gpu.checked(
            || "creating the stencil view's pipeline".into(),
            || {
                let module = gpu.device().create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("view stencil"),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
                let layout = gpu.device().create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("view stencil"),
                    bind_group_layouts: &[Some(&self.stencil_view_layout)],
                    immediate_size: 0,
                });
                gpu.device().create_render_pipeline(&wgpu::RenderPipelineDescriptor {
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
        self.stencil_view.lock().unwrap_or_else(|e| e.into_inner()).insert(format, pipeline.clone());
        Ok(pipeline)
    }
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
