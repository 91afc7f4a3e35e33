//! A scene's GPU resources: meshes, textures (every mip level as the `scene` crate built it),
//! the uniform buffers and bind groups. Built once by [`crate::Renderer::prepare`]; each frame
//! only rewrites the uniforms (matrices, lighting block) in place.

use scene::{Effects, MaterialKind, Scene};
use wgpu::util::DeviceExt;

use crate::error::Error;
use crate::renderer::{MaterialLayout, Renderer, VERTEX_BYTES};
use crate::shaders::{Maps, DIFFUSE_MAP_BINDING, FACES_BINDING, SAMPLER_BINDING, SPECULAR_MAP_BINDING};
use crate::uniforms::{FrameUniform, ObjectUniform};

pub(crate) struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
}

pub(crate) struct FlatResources {
    /// Four components per face, written by the compute pass (held here; the bind groups
    /// below are what the passes use).
    #[allow(dead_code)]
    pub faces: wgpu::Buffer,
    pub draw_group: wgpu::BindGroup,
    pub compute_group: wgpu::BindGroup,
}

#[derive(Default)]
pub(crate) struct ObjectResources {
    /// Group 3 of Phong/Gouraud (maps) or of a textured unlit object.
    pub material: Option<wgpu::BindGroup>,
    /// Group 3 of Flat draws, and the compute pass's buffers (lit objects only).
    pub flat: Option<FlatResources>,
}

/// The GPU resources of one scene (see the module docs). It fits the scene it was made from and
/// any edit of it that keeps its objects, meshes and textures (camera, lights, shading, blinn,
/// spot model, visibility, transforms, sizes); other edits need a new `prepare`.
pub struct Prepared {
    scene: String,
    counts: [usize; 4],
    meshes: Vec<GpuMesh>,
    object_meshes: Vec<usize>,
    /// Held for the bind groups that sample them.
    #[allow(dead_code)]
    textures: Vec<(wgpu::Texture, wgpu::TextureView)>,
    frame_buffer: wgpu::Buffer,
    pub(crate) frame_group: wgpu::BindGroup,
    object_buffer: wgpu::Buffer,
    object_stride: u64,
    pub(crate) object_group: wgpu::BindGroup,
    lighting: Option<(wgpu::Buffer, wgpu::BindGroup)>,
    objects: Vec<ObjectResources>,
}

impl std::fmt::Debug for Prepared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Prepared").field("scene", &self.scene).field("meshes", &self.meshes.len()).field("objects", &self.objects.len()).finish()
    }
}

fn counts(scene: &Scene) -> [usize; 4] {
    [scene.objects.len(), scene.meshes.len(), scene.textures.len(), scene.materials.len()]
}

impl Prepared {
    pub(crate) fn new(r: &Renderer, scene: &Scene) -> Result<Prepared, Error> {
        let device = r.device();
        let scene_error = |message: String| Error::Scene { scene: scene.name.clone(), message };

        let meshes = scene
            .meshes
            .iter()
            .map(|asset| {
                let m = &asset.mesh;
                let mut data = Vec::with_capacity(m.positions.len() * 8);
                for ((p, n), uv) in m.positions.iter().zip(&m.normals).zip(&m.uvs) {
                    data.extend_from_slice(p);
                    data.extend_from_slice(n);
                    data.extend_from_slice(uv);
                }
                let usage = wgpu::BufferUsages::STORAGE;
                GpuMesh {
                    vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(&format!("vertices: {}", asset.name)),
                        contents: bytemuck::cast_slice(&data),
                        usage: wgpu::BufferUsages::VERTEX | usage,
                    }),
                    indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(&format!("indices: {}", asset.name)),
                        contents: bytemuck::cast_slice(&m.indices),
                        usage: wgpu::BufferUsages::INDEX | usage,
                    }),
                    index_count: (m.indices.len() * 3) as u32,
                }
            })
            .collect::<Vec<_>>();
        debug_assert_eq!(VERTEX_BYTES, 32);

        let textures = scene
            .textures
            .iter()
            .map(|t| {
                let (w, h) = t.size();
                let texture = device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(&format!("texture: {}", t.name)),
                    size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
                    mip_level_count: t.levels.len() as u32,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: wgpu::TextureFormat::Rgba8Unorm,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                    view_formats: &[],
                });
                for (level, img) in t.levels.iter().enumerate() {
                    r.queue().write_texture(
                        wgpu::TexelCopyTextureInfo {
                            texture: &texture,
                            mip_level: level as u32,
                            origin: wgpu::Origin3d::ZERO,
                            aspect: wgpu::TextureAspect::All,
                        },
                        &img.rgba,
                        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * img.width), rows_per_image: Some(img.height) },
                        wgpu::Extent3d { width: img.width, height: img.height, depth_or_array_layers: 1 },
                    );
                }
                let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
                (texture, view)
            })
            .collect::<Vec<_>>();

        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("uniform: frame"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &r.layouts.frame,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() }],
        });

        let object_size = std::mem::size_of::<ObjectUniform>() as u64;
        let object_stride = object_size.div_ceil(r.uniform_alignment()) * r.uniform_alignment();
        let object_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("uniform: objects"),
            size: object_stride * scene.objects.len().max(1) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let object_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("objects"),
            layout: &r.layouts.object,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &object_buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(object_size),
                }),
            }],
        });

        let lighting = scene.lighting.as_ref().map(|_| {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("uniform: lighting block"),
                size: scene::LIGHTING_BLOCK_SIZE as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("lighting block"),
                layout: &r.layouts.lighting,
                entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
            });
            (buffer, group)
        });

        let view = |t: usize| &textures[t].1;
        let sampler_entry = wgpu::BindGroupEntry { binding: SAMPLER_BINDING, resource: wgpu::BindingResource::Sampler(&r.sampler) };
        let mut objects = Vec::with_capacity(scene.objects.len());
        for o in &scene.objects {
            let mut res = ObjectResources::default();
            match scene.materials[o.material].kind {
                MaterialKind::Unlit { texture: Some(t), .. } => {
                    res.material = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some(&format!("unlit texture: {}", o.name)),
                        layout: &r.material_layout(MaterialLayout::UnlitTexture),
                        entries: &[
                            sampler_entry.clone(),
                            wgpu::BindGroupEntry { binding: DIFFUSE_MAP_BINDING, resource: wgpu::BindingResource::TextureView(view(t)) },
                        ],
                    }));
                }
                MaterialKind::Unlit { texture: None, .. } => {}
                MaterialKind::Lit { diffuse_map, specular_map } => {
                    let maps = Maps { diffuse: diffuse_map.is_some(), specular: specular_map.is_some() };
                    let mut map_entries = vec![];
                    if maps.diffuse || maps.specular {
                        map_entries.push(sampler_entry.clone());
                    }
                    if let Some(t) = diffuse_map {
                        map_entries.push(wgpu::BindGroupEntry { binding: DIFFUSE_MAP_BINDING, resource: wgpu::BindingResource::TextureView(view(t)) });
                    }
                    if let Some(t) = specular_map {
                        map_entries.push(wgpu::BindGroupEntry { binding: SPECULAR_MAP_BINDING, resource: wgpu::BindingResource::TextureView(view(t)) });
                    }
                    if !map_entries.is_empty() {
                        res.material = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                            label: Some(&format!("maps: {}", o.name)),
                            layout: &r.material_layout(MaterialLayout::Maps(maps)),
                            entries: &map_entries,
                        }));
                    }
                    let mesh = &meshes[o.mesh];
                    let faces_count = scene.meshes[o.mesh].mesh.indices.len() as u64;
                    if faces_count.div_ceil(crate::flat::WORKGROUP_SIZE as u64) > device.limits().max_compute_workgroups_per_dimension as u64 {
                        return Err(scene_error(format!("object {:?} has {faces_count} triangles: too many for one Flat dispatch", o.name)));
                    }
                    let faces = device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(&format!("flat faces: {}", o.name)),
                        size: faces_count * crate::flat::FACE_BYTES,
                        usage: wgpu::BufferUsages::STORAGE,
                        mapped_at_creation: false,
                    });
                    let mut draw_entries = vec![wgpu::BindGroupEntry { binding: FACES_BINDING, resource: faces.as_entire_binding() }];
                    draw_entries.extend(map_entries);
                    let draw_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some(&format!("flat draw: {}", o.name)),
                        layout: &r.material_layout(MaterialLayout::Flat(maps)),
                        entries: &draw_entries,
                    });
                    let compute_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some(&format!("flat compute: {}", o.name)),
                        layout: &r.material_layout(MaterialLayout::FlatCompute),
                        entries: &[
                            wgpu::BindGroupEntry { binding: 0, resource: mesh.vertices.as_entire_binding() },
                            wgpu::BindGroupEntry { binding: 1, resource: mesh.indices.as_entire_binding() },
                            wgpu::BindGroupEntry { binding: 2, resource: faces.as_entire_binding() },
                        ],
                    });
                    res.flat = Some(FlatResources { faces, draw_group, compute_group });
                }
            }
            objects.push(res);
        }

        Ok(Prepared {
            scene: scene.name.clone(),
            counts: counts(scene),
            meshes,
            object_meshes: scene.objects.iter().map(|o| o.mesh).collect(),
            textures,
            frame_buffer,
            frame_group,
            object_buffer,
            object_stride,
            object_group,
            lighting,
            objects,
        })
    }

    /// Whether this fits `scene` (same objects, meshes, textures and materials as prepared).
    pub fn fits(&self, scene: &Scene) -> bool {
        self.counts == counts(scene) && self.object_meshes.iter().zip(&scene.objects).all(|(&m, o)| m == o.mesh)
    }

    pub(crate) fn check(&self, scene: &Scene) -> Result<(), Error> {
        if self.fits(scene) {
            Ok(())
        } else {
            Err(Error::Mismatch(format!(
                "scene {:?} changed its objects, meshes or textures since it was prepared (as {:?}): prepare it again",
                scene.name, self.scene
            )))
        }
    }

    /// Writes this frame's uniforms: camera, every object's matrices, the lighting block.
    pub(crate) fn write_uniforms(&self, r: &Renderer, scene: &Scene, effects: &Effects, view: scene::View) {
        let frame = FrameUniform::of(scene, view);
        r.queue().write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&frame));
        let clip_from_view = scene.camera.clip_from_view(scene.aspect());
        let stride = self.object_stride as usize;
        let mut bytes = vec![0u8; stride * scene.objects.len()];
        for i in 0..scene.objects.len() {
            let u = ObjectUniform::of(scene, i, &clip_from_view, effects.halo_bit(i));
            bytes[i * stride..i * stride + std::mem::size_of::<ObjectUniform>()].copy_from_slice(bytemuck::bytes_of(&u));
        }
        if !bytes.is_empty() {
            r.queue().write_buffer(&self.object_buffer, 0, &bytes);
        }
        if let (Some((buffer, _)), Some(l)) = (&self.lighting, &scene.lighting) {
            r.queue().write_buffer(buffer, 0, bytemuck::bytes_of(&l.to_raw()));
        }
    }

    pub(crate) fn object_offset(&self, object: usize) -> u32 {
        (object as u64 * self.object_stride) as u32
    }

    pub(crate) fn mesh_of(&self, object: usize) -> &GpuMesh {
        &self.meshes[self.object_meshes[object]]
    }

    pub(crate) fn lighting_group(&self) -> Result<&wgpu::BindGroup, Error> {
        self.lighting.as_ref().map(|(_, g)| g).ok_or_else(|| Error::Mismatch(format!("scene {:?} was prepared without a lighting block", self.scene)))
    }

    pub(crate) fn material(&self, object: usize) -> Result<&wgpu::BindGroup, Error> {
        self.objects[object].material.as_ref().ok_or_else(|| Error::Mismatch(format!("object {object} was prepared without textures")))
    }

    pub(crate) fn flat(&self, object: usize) -> Result<&FlatResources, Error> {
        self.objects[object].flat.as_ref().ok_or_else(|| Error::Mismatch(format!("object {object} is not lit: it has no Flat resources")))
    }
}
