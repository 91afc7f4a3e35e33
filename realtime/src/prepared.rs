//! A scene's GPU resources: meshes, textures (every mip level as the `scene` crate built it),
//! the uniform buffers and bind groups. Built once by [`crate::Renderer::prepare`]; each frame
//! only rewrites the uniforms (matrices, lighting block) in place.

use scene::{Effects, MaterialKind, Scene};
use wgpu::util::DeviceExt;

use crate::error::Error;
use crate::device::{Gpu, MaterialLayout};
use crate::formats::VERTEX_BYTES;
use crate::shaders::{Maps, DIFFUSE_MAP_BINDING, FACES_BINDING, SAMPLER_BINDING, SPECULAR_MAP_BINDING};
use crate::uniforms::{FrameUniform, ObjectUniform};

/// A run of consecutive triangles of a mesh with its own vertex and index buffers. A mesh is
/// one part unless its vertices pass what one storage binding holds (4,194,304 with the default
/// 128 MiB) or its indices `max_buffer_size` (22,369,621 triangles): then each part holds as
/// many triangles, in order, as fit with the vertices they use, so a mesh of any size is drawn
/// part by part in its own triangle order.
pub(crate) struct MeshPart {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    /// Triangles in this part.
    pub faces: u32,
}

pub(crate) struct GpuMesh {
    pub parts: Vec<MeshPart>,
}

/// The most vertices and triangles one [`MeshPart`] holds on a device with these limits:
/// the vertices fit one storage binding (Flat's compute pass binds a part's vertices whole)
/// and one buffer, the indices one buffer.
pub(crate) fn part_caps(limits: &wgpu::Limits) -> (usize, usize) {
    let binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    ((binding / VERTEX_BYTES) as usize, (limits.max_buffer_size / 12) as usize)
}

/// Interleaved vertex data (position, normal, uv) of vertices `ids` of `m`.
fn interleave(m: &scene::Mesh, ids: impl Iterator<Item = usize>) -> Vec<f32> {
    let mut data = Vec::with_capacity(ids.size_hint().0 * 8);
    for i in ids {
        data.extend_from_slice(&m.positions[i]);
        data.extend_from_slice(&m.normals[i]);
        data.extend_from_slice(&m.uvs[i]);
    }
    data
}

fn upload_mesh(device: &wgpu::Device, asset: &scene::MeshAsset, max_vertices: usize, max_faces: usize) -> GpuMesh {
    let m = &asset.mesh;
    let part = |k: usize, n: usize, data: &[f32], indices: &[[u32; 3]]| {
        let of = if n == 1 { String::new() } else { format!(" (part {} of {n})", k + 1) };
        let usage = wgpu::BufferUsages::STORAGE;
        MeshPart {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&format!("vertices: {}{of}", asset.name)),
                contents: bytemuck::cast_slice(data),
                usage: wgpu::BufferUsages::VERTEX | usage,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&format!("indices: {}{of}", asset.name)),
                contents: bytemuck::cast_slice(indices),
                usage: wgpu::BufferUsages::INDEX | usage,
            }),
            faces: indices.len() as u32,
        }
    };
    if m.positions.len() <= max_vertices && m.indices.len() <= max_faces {
        return GpuMesh { parts: vec![part(0, 1, &interleave(m, 0..m.positions.len()), &m.indices)] };
    }
    // Greedy, in triangle order: a part ends where the next triangle would take it past a cap.
    let mut runs: Vec<(Vec<usize>, Vec<[u32; 3]>)> = vec![];
    let (mut stamp, mut remap) = (vec![usize::MAX; m.positions.len()], vec![0u32; m.positions.len()]);
    let (mut verts, mut tris): (Vec<usize>, Vec<[u32; 3]>) = (vec![], vec![]);
    for t in &m.indices {
        let part_id = runs.len();
        let new = t.iter().filter(|&&i| stamp[i as usize] != part_id).count();
        if !tris.is_empty() && (verts.len() + new > max_vertices || tris.len() + 1 > max_faces) {
            runs.push((std::mem::take(&mut verts), std::mem::take(&mut tris)));
        }
        let part_id = runs.len();
        let mut out = [0u32; 3];
        for (k, &i) in t.iter().enumerate() {
            let i = i as usize;
            if stamp[i] != part_id {
                stamp[i] = part_id;
                remap[i] = verts.len() as u32;
                verts.push(i);
            }
            out[k] = remap[i];
        }
        tris.push(out);
    }
    runs.push((verts, tris));
    let n = runs.len();
    GpuMesh { parts: runs.iter().enumerate().map(|(k, (verts, tris))| part(k, n, &interleave(m, verts.iter().copied()), tris)).collect() }
}

/// One range of a lit object's faces, shaded by one dispatch and drawn by one `draw_indexed`:
/// its faces buffer fits `max_storage_buffer_binding_size`, so a mesh of any size is shaded
/// Flat range by range (the primitive index restarts at 0 in each draw, as the face index does
/// in each range's buffer).
pub(crate) struct FlatChunk {
    /// The mesh part the range is of.
    pub part: usize,
    /// The range's first face (triangle index in the part).
    pub first_face: u32,
    /// Faces in the range.
    pub faces: u32,
    /// Group 3 of the Flat draw: this range's faces, plus maps.
    pub draw_group: wgpu::BindGroup,
    /// Group 3 of the compute pass: its part's vertices, its indices and its faces.
    pub compute_group: wgpu::BindGroup,
}

pub(crate) struct FlatResources {
    /// Four components per face, written by the compute pass, one buffer per range (held
    /// here; the bind groups are what the passes use).
    #[allow(dead_code)]
    buffers: Vec<wgpu::Buffer>,
    pub chunks: Vec<FlatChunk>,
}

/// What a lit object's Flat resources are built from, when a frame first draws it Flat.
#[derive(Clone, Copy)]
struct LitMaps {
    diffuse: Option<usize>,
    specular: Option<usize>,
}

#[derive(Default)]
pub(crate) struct ObjectResources {
    /// Group 3 of Phong/Gouraud (maps) or of a textured unlit object.
    pub material: Option<wgpu::BindGroup>,
    /// A lit object's maps (textures by index), from which its Flat resources are built.
    lit: Option<LitMaps>,
    /// Group 3 of Flat draws and the compute pass's buffers, built by the first frame that
    /// shades the object Flat (a Phong or Gouraud frame never builds them).
    flat: std::sync::OnceLock<FlatResources>,
}

fn range_of(buffer: &wgpu::Buffer, offset: u64, size: u64) -> wgpu::BindingResource<'_> {
    wgpu::BindingResource::Buffer(wgpu::BufferBinding { buffer, offset, size: wgpu::BufferSize::new(size) })
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The smallest `n` such that `n · bytes` is a multiple of `alignment`.
fn aligned_count(bytes: u64, alignment: u64) -> u64 {
    alignment / gcd(alignment, bytes)
}

/// Faces per Flat range on a device with these limits: as many as fit one storage binding
/// (and one buffer, and one dispatch), a multiple of [`crate::flat::WORKGROUP_SIZE`] and of
/// the count whose index bytes keep the next range's offset aligned. 1,398,080 with the
/// default limits (128 MiB bindings).
pub(crate) fn flat_chunk_faces(limits: &wgpu::Limits) -> u32 {
    let binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    let dispatch = u64::from(limits.max_compute_workgroups_per_dimension) * u64::from(crate::flat::WORKGROUP_SIZE);
    let step = {
        let index = aligned_count(12, u64::from(limits.min_storage_buffer_offset_alignment));
        let w = u64::from(crate::flat::WORKGROUP_SIZE);
        index / gcd(index, w) * w
    };
    let faces = (binding / crate::flat::FACE_BYTES).min(dispatch);
    ((faces / step) * step).max(step) as u32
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
    /// Faces per Flat range (see [`flat_chunk_faces`]).
    flat_chunk_faces: u32,
    /// The sky's cube map (`crate::sky`), when the scene has one.
    pub(crate) sky: Option<crate::sky::gpu::Resources>,
}

impl std::fmt::Debug for Prepared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Prepared").field("scene", &self.scene).field("meshes", &self.meshes.len()).field("objects", &self.objects.len()).finish()
    }
}

fn counts(scene: &Scene) -> [usize; 4] {
    [scene.objects.len(), scene.meshes.len(), scene.textures.len(), scene.materials.len()]
}

/// Refuses, before anything is uploaded, a texture or object count past the device's limits
/// (`docs/limits.md`): a texture side past `max_texture_dimension_2d`, the object uniforms (256
/// bytes each) past `max_buffer_size`. Meshes have no such limit: they are split into parts.
fn check_sizes(r: &Gpu, scene: &Scene) -> Result<(), Error> {
    let limits = r.device().limits();
    let max_buffer = limits.max_buffer_size;
    let max_side = limits.max_texture_dimension_2d;
    for t in &scene.textures {
        let (w, h) = t.size();
        if w.max(h) > max_side {
            return Err(r.over_limit(
                format!("upload texture {:?} of scene {:?}", t.name, scene.name),
                format!("a {w}x{h} texture (side {})", w.max(h)),
                "max_texture_dimension_2d",
                max_side as u64,
            ));
        }
    }
    let stride = (std::mem::size_of::<ObjectUniform>() as u64).div_ceil(r.uniform_alignment()) * r.uniform_alignment();
    let objects = scene.objects.len() as u64;
    if stride * objects > max_buffer {
        return Err(r.over_limit(
            format!("draw the {objects} objects of scene {:?}", scene.name),
            format!("{} bytes of object uniforms ({stride} per object)", stride * objects),
            "max_buffer_size",
            max_buffer,
        ));
    }
    Ok(())
}

impl Prepared {
    /// `part_vertices`: at most this many vertices per mesh part (for tests; `None`: as many as
    /// the device allows, see [`part_caps`]).
    pub(crate) fn new(r: &Gpu, scene: &Scene, part_vertices: Option<usize>) -> Result<Prepared, Error> {
        let device = r.device();
        check_sizes(r, scene)?;

        let (max_vertices, max_faces) = part_caps(&device.limits());
        let max_vertices = part_vertices.unwrap_or(max_vertices).min(max_vertices).max(3);
        let meshes = scene.meshes.iter().map(|asset| upload_mesh(device, asset, max_vertices, max_faces)).collect::<Vec<_>>();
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
        // A material's textures share its sampler state (the scene file names it per material).
        let samplers: Vec<wgpu::Sampler> = scene.textures.iter().map(|t| r.sampler(t.sampler)).collect();
        let sampler_entry = |t: usize| wgpu::BindGroupEntry { binding: SAMPLER_BINDING, resource: wgpu::BindingResource::Sampler(&samplers[t]) };
        let mut objects = Vec::with_capacity(scene.objects.len());
        for o in &scene.objects {
            let mut res = ObjectResources::default();
            match scene.materials[o.material].kind {
                MaterialKind::Unlit { texture: Some(t), .. } => {
                    res.material = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some(&format!("unlit texture: {}", o.name)),
                        layout: &r.material_layout(MaterialLayout::UnlitTexture),
                        entries: &[
                            sampler_entry(t),
                            wgpu::BindGroupEntry { binding: DIFFUSE_MAP_BINDING, resource: wgpu::BindingResource::TextureView(view(t)) },
                        ],
                    }));
                }
                // A light marker of a lit scene: unlit, or lit without maps by the
                // `markers-lit` variant (which then needs its Flat resources).
                MaterialKind::Unlit { texture: None, .. } if o.role == scene::Role::LightMarker && scene.lighting.is_some() => {
                    res.lit = Some(LitMaps { diffuse: None, specular: None });
                }
                MaterialKind::Unlit { texture: None, .. } => {}
                MaterialKind::Lit { diffuse_map, specular_map } => {
                    let maps = Maps { diffuse: diffuse_map.is_some(), specular: specular_map.is_some() };
                    let mut map_entries = vec![];
                    if let Some(t) = diffuse_map.or(specular_map) {
                        map_entries.push(sampler_entry(t));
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
                    res.lit = Some(LitMaps { diffuse: diffuse_map, specular: specular_map });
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
            flat_chunk_faces: flat_chunk_faces(&device.limits()),
            sky: crate::sky::gpu::Resources::new(r, scene),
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
    pub(crate) fn write_uniforms(&self, r: &Gpu, scene: &Scene, effects: &Effects, view: scene::View) {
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

    /// How many parts mesh `mesh` (an index into `scene.meshes`) was uploaded in: 1 unless it
    /// passes a buffer limit (see the module's `MeshPart`).
    pub fn mesh_parts(&self, mesh: usize) -> usize {
        self.meshes.get(mesh).map_or(0, |m| m.parts.len())
    }

    /// Faces per Flat range of the Flat resources this will build.
    pub fn flat_chunk_faces(&self) -> u32 {
        self.flat_chunk_faces
    }

    /// Sets the faces per Flat range (rounded up to a multiple of 64, at most the device's
    /// default) for the Flat resources not built yet: for tests, which draw small meshes in
    /// many ranges to check that ranges change nothing.
    #[doc(hidden)]
    pub fn set_flat_chunk_faces(&mut self, faces: u32) {
        let w = crate::flat::WORKGROUP_SIZE;
        self.flat_chunk_faces = faces.max(1).div_ceil(w).saturating_mul(w).min(self.flat_chunk_faces);
    }

    /// How many ranges of faces object `object` is shaded Flat in (one per mesh part unless its
    /// faces buffer would pass `max_storage_buffer_binding_size`), or `None` while no frame has shaded
    /// it Flat (its Flat resources are built by the first frame that does).
    pub fn flat_ranges(&self, object: usize) -> Option<usize> {
        self.objects.get(object).and_then(|o| o.flat.get()).map(|f| f.chunks.len())
    }

    /// Object `object`'s Flat resources, built on first use: its faces buffers, one per range
    /// of [`Prepared::flat_chunk_faces`] faces, and their bind groups.
    pub(crate) fn flat(&self, r: &Gpu, scene: &Scene, object: usize) -> Result<&FlatResources, Error> {
        let res = &self.objects[object];
        if let Some(f) = res.flat.get() {
            return Ok(f);
        }
        let maps = res.lit.ok_or_else(|| Error::Mismatch(format!("object {object} is not lit: it has no Flat resources")))?;
        let o = &scene.objects[object];
        let built = r.allocating(|| format!("building the Flat buffers of object {:?}", o.name), || self.build_flat(r, scene, object, maps))??;
        // Another thread may have built them meanwhile: either copy serves.
        let _ = res.flat.set(built);
        Ok(res.flat.get().expect("set above"))
    }

    fn build_flat(&self, r: &Gpu, scene: &Scene, object: usize, lit: LitMaps) -> Result<FlatResources, Error> {
        let device = r.device();
        let o = &scene.objects[object];
        let mesh = self.mesh_of(object);
        let chunk = self.flat_chunk_faces as usize;
        let maps = Maps { diffuse: lit.diffuse.is_some(), specular: lit.specular.is_some() };
        let mut map_entries = vec![];
        let sampler = lit.diffuse.or(lit.specular).map(|t| r.sampler(scene.textures[t].sampler));
        if let Some(sampler) = &sampler {
            map_entries.push(wgpu::BindGroupEntry { binding: SAMPLER_BINDING, resource: wgpu::BindingResource::Sampler(sampler) });
        }
        if let Some(t) = lit.diffuse {
            map_entries.push(wgpu::BindGroupEntry { binding: DIFFUSE_MAP_BINDING, resource: wgpu::BindingResource::TextureView(&self.textures[t].1) });
        }
        if let Some(t) = lit.specular {
            map_entries.push(wgpu::BindGroupEntry { binding: SPECULAR_MAP_BINDING, resource: wgpu::BindingResource::TextureView(&self.textures[t].1) });
        }
        let draw_layout = r.material_layout(MaterialLayout::Flat(maps));
        let compute_layout = r.material_layout(MaterialLayout::FlatCompute);
        let (mut buffers, mut chunks) = (vec![], vec![]);
        let ranges: Vec<(usize, u32, u32)> =
            mesh.parts.iter().enumerate().flat_map(|(p, part)| (0..part.faces).step_by(chunk).map(move |first| (p, first, (chunk as u32).min(part.faces - first)))).collect();
        for &(p, first_face, faces) in &ranges {
            let part = &mesh.parts[p];
            let label = |what: &str| {
                if ranges.len() == 1 {
                    format!("flat {what}: {}", o.name)
                } else if mesh.parts.len() == 1 {
                    format!("flat {what}: {} (faces {first_face}..{})", o.name, first_face + faces)
                } else {
                    format!("flat {what}: {} (part {} of {}, faces {first_face}..{})", o.name, p + 1, mesh.parts.len(), first_face + faces)
                }
            };
            let face_buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(&label("faces")),
                size: faces as u64 * crate::flat::FACE_BYTES,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            let mut draw_entries = vec![wgpu::BindGroupEntry { binding: FACES_BINDING, resource: face_buffer.as_entire_binding() }];
            draw_entries.extend(map_entries.iter().cloned());
            let draw_group = device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(&label("draw")), layout: &draw_layout, entries: &draw_entries });
            // The part's vertices fit one binding (see `part_caps`); the range's indices are a
            // slice of the part's, at an aligned offset (ranges are multiples of 64 faces).
            let compute_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&label("compute")),
                layout: &compute_layout,
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: part.vertices.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 1, resource: range_of(&part.indices, first_face as u64 * 12, faces as u64 * 12) },
                    wgpu::BindGroupEntry { binding: 2, resource: face_buffer.as_entire_binding() },
                ],
            });
            chunks.push(FlatChunk { part: p, first_face, faces, draw_group, compute_group });
            buffers.push(face_buffer);
        }
        Ok(FlatResources { buffers, chunks })
    }
}
