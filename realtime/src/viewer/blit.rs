//! The blit from the renderer's frame to the window: a full-screen triangle that copies the
//! `Rgba8Unorm` frame texel for texel into the surface's format (`blit.wgsl`). A format
//! conversion only (e.g. to `Bgra8Unorm`): the surface is viewed without sRGB, so the bytes
//! the user sees are the bytes the headless capture writes. The same shader, with
//! premultiplied "over" blending, lays the cached panel layer on top.

use std::collections::HashMap;

/// The blit pipelines (one per output format) and their bind group layout.
pub struct Blit {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    pipelines: HashMap<(wgpu::TextureFormat, Mode), wgpu::RenderPipeline>,
}

/// How the blit writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Replaces the target's texels (the scene's frame).
    Copy,
    /// Premultiplied alpha over the target (`One`, `OneMinusSrcAlpha`: egui's own blending,
    /// so a layer of panel drawn over transparency composes as the panel drawn directly).
    Over,
}

impl Blit {
    /// Compiles the shader; pipelines are made per format on first use.
    pub fn new(device: &wgpu::Device) -> Blit {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewer blit: frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::include_wgsl!("blit.wgsl"));
        Blit { layout, pipeline_layout, module, pipelines: HashMap::new() }
    }

    /// A bind group that reads `frame` (a view of the renderer's colour target).
    pub fn bind(&self, device: &wgpu::Device, frame: &wgpu::TextureView) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewer blit: frame"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(frame) }],
        })
    }

    /// Makes the pipelines for `format` if they do not exist yet.
    pub fn prepare(&mut self, device: &wgpu::Device, format: wgpu::TextureFormat) {
        for mode in [Mode::Copy, Mode::Over] {
            self.prepare_mode(device, format, mode);
        }
    }

    fn prepare_mode(&mut self, device: &wgpu::Device, format: wgpu::TextureFormat, mode: Mode) {
        let (layout, module) = (&self.pipeline_layout, &self.module);
        let over = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        };
        let blend = match mode {
            Mode::Copy => None,
            Mode::Over => Some(wgpu::BlendState { color: over, alpha: over }),
        };
        self.pipelines.entry((format, mode)).or_insert_with(|| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(&format!("viewer blit ({mode:?}) → {format:?}")),
                layout: Some(layout),
                vertex: wgpu::VertexState { module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers: &[] },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })],
                }),
                multiview_mask: None,
                cache: None,
            })
        });
    }

    /// Records the blit into `pass` (whose target has `format`, prepared before).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, format: wgpu::TextureFormat, mode: Mode, frame: &wgpu::BindGroup) {
        let Some(pipeline) = self.pipelines.get(&(format, mode)) else { return };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, frame, &[]);
        pass.draw(0..3, 0..1);
    }
}
