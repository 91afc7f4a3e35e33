//! `#[repr(C)] Pod` mirrors of the WGSL uniform structs of `shaders/common.wgsl`, field for
//! field with explicit padding, and their `of()` constructors from the scene. Matrices are
//! computed in f64 (`scene::Scene::view_from_object`) and rounded to f32 once, here.

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4};
use scene::Scene;

/// `struct Frame` (144 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameUniform {
    /// offset 0
    pub clip_from_view: [[f32; 4]; 4],
    /// offset 64
    pub view_from_world: [[f32; 4]; 4],
    /// offset 128: (near, far, far grey, 0) of the depth view
    pub view_depth_range: [f32; 4],
}

/// `struct Object` (224 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObjectUniform {
    /// offset 0: `clip_from_view · view_from_object`
    pub clip_from_object: [[f32; 4]; 4],
    /// offset 64
    pub view_from_object: [[f32; 4]; 4],
    /// offset 128: mat3x3 columns, each padded to 16 bytes
    pub normal_matrix: [[f32; 4]; 3],
    /// offset 176: unlit colour, or a light marker's light's diffuse colour
    pub color: [f32; 4],
    /// offset 192: halo colour (rgb)
    pub halo_color: [f32; 4],
    /// offset 208
    pub halo_thickness: f32,
    /// offset 212
    pub object_id: u32,
    /// offset 216
    pub halo_bit: u32,
    /// offset 220: 1 for a light marker (the `markers-lit` variant lights it with `color` as
    /// its emission), else 0
    pub marker: u32,
}

const _: () = assert!(std::mem::size_of::<FrameUniform>() == 144);
const _: () = assert!(std::mem::size_of::<ObjectUniform>() == 224);

fn mat4(m: DMat4) -> [[f32; 4]; 4] {
    m.as_mat4().to_cols_array_2d()
}

fn mat3_padded(m: DMat3) -> [[f32; 4]; 3] {
    let c = |v: glam::DVec3| [v.x as f32, v.y as f32, v.z as f32, 0.0];
    [c(m.x_axis), c(m.y_axis), c(m.z_axis)]
}

fn f4(v: [f64; 4]) -> [f32; 4] {
    v.map(|x| x as f32)
}

impl FrameUniform {
    /// The camera's matrices for the scene's render size, and the depth view's range when
    /// `view` is the depth view (it reads every vertex: zero otherwise).
    pub fn of(scene: &Scene, view: scene::View) -> Self {
        Self {
            clip_from_view: mat4(scene.camera.clip_from_view(scene.aspect())),
            view_from_world: mat4(scene.camera.view_from_world()),
            view_depth_range: match view {
                scene::View::Depth => {
                    let [n, f] = scene::view::depth_range(scene);
                    [n as f32, f as f32, scene::view::DEPTH_FAR_GRAY as f32, 0.0]
                }
                _ => [0.0; 4],
            },
        }
    }
}

impl ObjectUniform {
    /// Object `i` of `scene`; `halo_bit` is its stencil bit, if it has a halo.
    pub fn of(scene: &Scene, i: usize, clip_from_view: &DMat4, halo_bit: Option<u32>) -> Self {
        let o = &scene.objects[i];
        let (view_from_object, normal_matrix) = scene.view_from_object(i);
        let color = scene.surface_of(i).unlit_color();
        let (halo_color, halo_thickness) = match o.halo {
            Some(h) => ([h.color[0], h.color[1], h.color[2], 1.0], h.thickness),
            None => ([0.0; 4], 0.0),
        };
        Self {
            clip_from_object: mat4(*clip_from_view * view_from_object),
            view_from_object: mat4(view_from_object),
            normal_matrix: mat3_padded(normal_matrix),
            color: f4(color),
            halo_color: f4(halo_color),
            halo_thickness: halo_thickness as f32,
            object_id: i as u32,
            halo_bit: halo_bit.unwrap_or(0),
            marker: (o.role == scene::Role::LightMarker) as u32,
        }
    }
}
