//! What the GPU holds of the sky: the cube texture, its matrix and bind group ([`Resources`]),
//! and its pipeline per [`SkyKey`] (the renderer's caches keep them: `crate::pipelines`).

use scene::Scene;

use crate::device::Gpu;
use crate::error::Error;
use crate::formats::MASK_FORMAT;
use crate::sky::plan::{SkyDepth, SkyPlan};

/// The WGSL of the sky pass.
pub const SOURCE: &str = include_str!("draw.wgsl");

/// What tells one sky pipeline from another.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct SkyKey {
    pub color_format: wgpu::TextureFormat,
    pub depth_format: wgpu::TextureFormat,
    pub masks: bool,
    pub samples: u32,
    pub depth: SkyDepth,
    pub faces_swapped: bool,
    pub flipped: bool,
}

/// A prepared scene's sky: the cube texture, its uniform and bind group.
pub(crate) struct Resources {
    #[allow(dead_code)]
    texture: wgpu::Texture,
    uniform: wgpu::Buffer,
    group: wgpu::BindGroup,
}

impl Resources {
    /// Uploads `scene`'s sky (none without one): six layers, row 0 of each image first.
    pub(crate) fn new(r: &Gpu, scene: &Scene) -> Option<Resources> {
        let sky = scene.sky.as_ref()?;
        let device = r.device();
        let n = sky.size();
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("sky: cube map"),
            size: wgpu::Extent3d { width: n, height: n, depth_or_array_layers: 6 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (layer, img) in sky.faces.iter().enumerate() {
            r.queue().write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x: 0, y: 0, z: layer as u32 },
                    aspect: wgpu::TextureAspect::All,
                },
                &img.rgba,
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * n), rows_per_image: Some(n) },
                wgpu::Extent3d { width: n, height: n, depth_or_array_layers: 1 },
            );
        }
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("sky: cube view"),
            dimension: Some(wgpu::TextureViewDimension::Cube),
            array_layer_count: Some(6),
            ..Default::default()
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("uniform: sky"),
            size: 64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sampler = r.sampler(sky.sampler());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sky"),
            layout: &r.layouts.sky,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&view) },
            ],
        });
        Some(Resources { texture, uniform, group })
    }

    /// Writes the frame's matrix (takes effect at the next submission).
    pub(crate) fn write(&self, r: &Gpu, scene: &Scene, plan: &SkyPlan) {
        let m = plan.clip_from_cube(scene).as_mat4().to_cols_array();
        r.queue().write_buffer(&self.uniform, 0, bytemuck::cast_slice(&m));
    }

    /// Records the sky's draw into `pass`.
    pub(crate) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &wgpu::RenderPipeline) {
        pass.push_debug_group("sky: the cube map at the far plane");
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..36, 0..1);
        pass.pop_debug_group();
    }
}

/// Compiles the sky pipeline for the targets and state of `key`, labelled `label`.
pub(crate) fn pipeline(r: &Gpu, key: SkyKey, label: &str) -> Result<wgpu::RenderPipeline, Error> {
    let device = r.device();
    let layout = &r.layouts.sky;
    r.checked(
        || format!("creating the pipeline {label:?}"),
        || {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("sky"), source: wgpu::ShaderSource::Wgsl(SOURCE.into()) });
            let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some(label), bind_group_layouts: &[Some(layout)], immediate_size: 0 });
            let constants: Vec<(&str, f64)> = [("FACES_SWAPPED", key.faces_swapped), ("FLIPPED", key.flipped)]
                .into_iter()
                .filter(|(_, on)| *on)
                .map(|(n, _)| (n, 1.0))
                .collect();
            let options = || wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false };
            let mut targets = vec![Some(wgpu::ColorTargetState { format: key.color_format, blend: None, write_mask: wgpu::ColorWrites::ALL })];
            if key.masks {
                // The sky owns no depth: no channel of the mask target.
                targets.push(Some(wgpu::ColorTargetState { format: MASK_FORMAT, blend: None, write_mask: wgpu::ColorWrites::empty() }));
            }
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pl),
                vertex: wgpu::VertexState { module: &module, entry_point: Some("vs_sky"), compilation_options: options(), buffers: &[] },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: Some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: key.depth_format,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(match key.depth {
                        SkyDepth::LessEqual => wgpu::CompareFunction::LessEqual,
                        SkyDepth::Less => wgpu::CompareFunction::Less,
                    }),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState { count: key.samples, ..Default::default() },
                fragment: Some(wgpu::FragmentState { module: &module, entry_point: Some("fs_sky"), compilation_options: options(), targets: &targets }),
                multiview_mask: None,
                cache: None,
            })
        },
    )
}
