//! Each WGSL shading function of `shaders/lighting.wgsl`, run in a compute pass on lavapipe over
//! a table of inputs that includes every hard case, against the Rust f32 function of the same
//! name in `scene::shading`.
//!
//! Tolerance: `|gpu − cpu| ≤ 1e-5 + r·|cpu|` with `r = 1e-5`, except
//! - cases marked exact — defined values reached through the same comparisons on both sides
//!   (zero vectors, `pow(x, 0)`, `pow(0, e)`, step edges, exactly on or outside the cone, light
//!   behind) — which must be equal;
//! - cases where a `pow` with a large exponent `e` enters: `r = max(1e-5, e·1e-7)`. The GPU's
//!   `pow(x, e)` is `exp2(e·log2 x)`, so its relative error grows with `e` (Vulkan allows about
//!   `e·3.3e-7`; lavapipe was measured at 6e-5 for `pow(0.999, 1000)`).
//!
//! `light_components` runs in all six specialisations (Phong/Blinn × spot off/OpenGL/Direct3D).

use scene::real::V3;
use scene::shading::{self as sh, Components, ShadingLight, ShadingMaterial, ShadingSettings, SpotModel};

use crate::util::renderer;

type V = V3<f32>;

fn v(x: f32, y: f32, z: f32) -> V {
    V::new(x, y, z)
}

fn arr(x: V) -> [f32; 3] {
    [x.x, x.y, x.z]
}

#[derive(Clone, Copy, Debug)]
#[allow(clippy::large_enum_variant)] // a test table of a hundred entries
enum Call {
    Normalize(V),
    Pow(f32, f32),
    Smoothstep(f32, f32, f32),
    Phong(V, V, V, f32),
    Blinn(V, V, V, f32),
    CosCutoff(f32),
    SpotOpenGl(f32, f32, f32),
    SpotDirect3D(f32, f32, f32),
    Diffuse(V, V),
    Components { p: V, n: V, mat: ShadingMaterial<f32>, lights: [ShadingLight<f32>; 3], global_ambient: V, exponent: f32, cos_cutoff: f32 },
    FaceInputs([V; 3]),
    Combine(Components<f32>, V, f32),
}

struct Case {
    name: &'static str,
    call: Call,
    exact: bool,
    /// Largest pow exponent involved (widens the relative tolerance, see the module docs).
    exponent: f32,
}

impl Call {
    fn kind(&self) -> u32 {
        match self {
            Call::Normalize(..) => 0,
            Call::Pow(..) => 1,
            Call::Smoothstep(..) => 2,
            Call::Phong(..) => 3,
            Call::Blinn(..) => 4,
            Call::CosCutoff(..) => 5,
            Call::SpotOpenGl(..) => 6,
            Call::SpotDirect3D(..) => 7,
            Call::Diffuse(..) => 8,
            Call::Components { .. } => 9,
            Call::FaceInputs(..) => 10,
            Call::Combine(..) => 11,
        }
    }

    fn inputs(&self) -> Vec<f32> {
        let mut i = vec![];
        let p3 = |i: &mut Vec<f32>, x: V| i.extend(arr(x));
        match *self {
            Call::Normalize(a) => p3(&mut i, a),
            Call::Pow(a, b) => i.extend([a, b]),
            Call::Smoothstep(a, b, c) | Call::SpotOpenGl(a, b, c) | Call::SpotDirect3D(a, b, c) => i.extend([a, b, c]),
            Call::Phong(n, l, o, s) | Call::Blinn(n, l, o, s) => {
                p3(&mut i, n);
                p3(&mut i, l);
                p3(&mut i, o);
                i.push(s);
            }
            Call::CosCutoff(a) => i.push(a),
            Call::Diffuse(n, l) => {
                p3(&mut i, n);
                p3(&mut i, l);
            }
            Call::Components { p, n, mat, lights, global_ambient, exponent, cos_cutoff } => {
                for x in [p, n, mat.emission, mat.ambient, mat.diffuse, mat.specular] {
                    p3(&mut i, x);
                }
                i.push(mat.shininess);
                for l in lights {
                    for x in [l.ambient, l.diffuse, l.specular, l.position, l.spot_axis] {
                        p3(&mut i, x);
                    }
                }
                p3(&mut i, global_ambient);
                i.extend([exponent, cos_cutoff]);
            }
            Call::FaceInputs(vs) => vs.into_iter().for_each(|x| p3(&mut i, x)),
            Call::Combine(c, d, s) => {
                for x in [c.emission, c.ambient, c.diffuse, c.specular, d] {
                    p3(&mut i, x);
                }
                i.push(s);
            }
        }
        assert!(i.len() <= 96);
        i
    }

    /// The Rust function's result in the given specialisation.
    fn expected(&self, blinn: bool, spot: SpotModel) -> Vec<f32> {
        match *self {
            Call::Normalize(a) => arr(sh::safe_normalize(a)).to_vec(),
            Call::Pow(x, e) => vec![sh::safe_pow(x, e)],
            Call::Smoothstep(a, b, x) => vec![sh::spot_smoothstep(a, b, x)],
            Call::Phong(n, l, o, s) => vec![sh::phong_specular(n, l, o, s)],
            Call::Blinn(n, l, o, s) => vec![sh::blinn_specular(n, l, o, s)],
            Call::CosCutoff(a) => vec![sh::spot_cos_cutoff(a)],
            Call::SpotOpenGl(g, d, c) => vec![sh::spot_factor_opengl(g, d, c)],
            Call::SpotDirect3D(g, d, c) => vec![sh::spot_factor_direct3d(g, d, c)],
            Call::Diffuse(n, l) => vec![sh::diffuse_factor(n, l)],
            Call::Components { p, n, mat, lights, global_ambient, exponent, cos_cutoff } => {
                let s = ShadingSettings { global_ambient, blinn, spot, spot_exponent: exponent, cos_cutoff, d3d_exponent: scene::shading::D3D_STATEMENT };
                let c = sh::light_components(p, n, &mat, &lights, &s);
                [c.emission, c.ambient, c.diffuse, c.specular].into_iter().flat_map(arr).collect()
            }
            Call::FaceInputs(vs) => {
                let (c, n) = sh::flat_face_inputs(vs);
                [c, n].into_iter().flat_map(arr).collect()
            }
            Call::Combine(c, d, s) => arr(sh::combine_components(&c, d, s)).to_vec(),
        }
    }
}

fn material(shininess: f32) -> ShadingMaterial<f32> {
    ShadingMaterial { emission: v(0.01, 0.02, 0.03), ambient: V::splat(0.8), diffuse: V::splat(0.8), specular: V::splat(1.0), shininess }
}

fn light(position: V, axis: V) -> ShadingLight<f32> {
    ShadingLight { ambient: v(0.1, 0.0, 0.05), diffuse: v(1.0, 0.2, 0.2), specular: v(0.5, 0.1, 0.1), position, spot_axis: axis }
}

fn components(name: &'static str, p: V, n: V, shininess: f32, lights: [ShadingLight<f32>; 3], exponent: f32, opening: f32) -> Case {
    Case {
        name,
        call: Call::Components {
            p,
            n,
            mat: material(shininess),
            lights,
            global_ambient: V::splat(0.2),
            exponent,
            cos_cutoff: sh::spot_cos_cutoff(opening),
        },
        exact: false,
        exponent: shininess.max(exponent),
    }
}

fn cases() -> Vec<Case> {
    let z = V::ZERO;
    let up = v(0.0, 0.0, 1.0);
    let l45 = sh::safe_normalize(v(1.0, 0.0, 1.0));
    let o_mirror = sh::safe_normalize(v(-1.0, 0.0, 1.0));
    let cd20 = sh::spot_cos_cutoff(20.0f32);
    let cd90 = sh::spot_cos_cutoff(90.0f32);
    let cd91 = sh::spot_cos_cutoff(91.0f32);
    let cd180 = sh::spot_cos_cutoff(180.0f32);
    let exact = |name, call| Case { name, call, exact: true, exponent: 0.0 };
    let near = |name, call: Call| {
        let exponent = match call {
            Call::Pow(_, e) | Call::Phong(.., e) | Call::Blinn(.., e) | Call::SpotOpenGl(_, _, e) => e,
            Call::SpotDirect3D(_, _, c) => 1.01 + c / 2.0,
            _ => 0.0,
        };
        Case { name, call, exact: false, exponent }
    };
    let mut c = vec![
        // safe_normalize
        exact("normalize zero", Call::Normalize(z)),
        exact("normalize below the 1e-30 floor", Call::Normalize(v(1e-16, 0.0, 0.0))),
        near("normalize just above the floor", Call::Normalize(v(1e-14, 0.0, 0.0))),
        exact("normalize NaN", Call::Normalize(v(f32::NAN, 0.0, 0.0))),
        exact("normalize infinity", Call::Normalize(v(f32::INFINITY, 1.0, 0.0))),
        exact("normalize overflowing length", Call::Normalize(v(1e30, 0.0, 0.0))),
        near("normalize 3-4-0", Call::Normalize(v(3.0, 4.0, 0.0))),
        near("normalize negative", Call::Normalize(v(-2.0, 0.5, -0.25))),
        near("normalize large finite", Call::Normalize(v(1e18, -1e18, 3e17))),
        // safe_pow
        exact("pow(0, 0) = 1", Call::Pow(0.0, 0.0)),
        exact("pow(0, 5) = 0", Call::Pow(0.0, 5.0)),
        exact("pow(-0, 3) = 0", Call::Pow(-0.0, 3.0)),
        exact("pow(-3, 0) = 1", Call::Pow(-3.0, 0.0)),
        near("pow of a negative base", Call::Pow(-0.5, 2.0)),
        near("pow(0.5, 1)", Call::Pow(0.5, 1.0)),
        near("pow(0.99, 500)", Call::Pow(0.99, 500.0)),
        near("pow(0.999, 1000)", Call::Pow(0.999, 1000.0)),
        near("pow(1, 1000)", Call::Pow(1.0, 1000.0)),
        near("pow(0.9, 0.5)", Call::Pow(0.9, 0.5)),
        near("pow(2, 10)", Call::Pow(2.0, 10.0)),
        // spot_smoothstep
        exact("smoothstep equal edges at the edge", Call::Smoothstep(0.5, 0.5, 0.5)),
        exact("smoothstep equal edges below", Call::Smoothstep(0.5, 0.5, 0.4999)),
        exact("smoothstep reversed edges above", Call::Smoothstep(0.2, -0.1, 0.0)),
        exact("smoothstep reversed edges below", Call::Smoothstep(0.2, -0.1, -0.2)),
        exact("smoothstep reversed edges at e1", Call::Smoothstep(0.2, -0.1, -0.1)),
        near("smoothstep middle", Call::Smoothstep(0.0, 1.0, 0.5)),
        exact("smoothstep above", Call::Smoothstep(0.0, 1.0, 2.0)),
        exact("smoothstep below", Call::Smoothstep(0.0, 1.0, -2.0)),
        near("smoothstep ramp", Call::Smoothstep(0.9, 0.95, 0.93)),
        // phong_specular
        exact("phong light behind", Call::Phong(up, v(0.0, 0.0, -1.0), up, 10.0)),
        exact("phong light behind, shininess 0", Call::Phong(up, v(0.0, 0.0, -1.0), up, 0.0)),
        exact("phong grazing light", Call::Phong(up, v(1.0, 0.0, 0.0), up, 1.0)),
        exact("phong shininess 0 in front", Call::Phong(up, sh::safe_normalize(v(1.0, 0.0, 0.2)), sh::safe_normalize(v(1.0, 0.0, 0.1)), 0.0)),
        exact("phong zero normal", Call::Phong(z, l45, o_mirror, 5.0)),
        near("phong mirror peak, shininess 100", Call::Phong(up, l45, o_mirror, 100.0)),
        near("phong off peak, shininess 1", Call::Phong(up, l45, sh::safe_normalize(v(-0.3, 0.2, 1.0)), 1.0)),
        near("phong off peak, shininess 1000", Call::Phong(up, l45, sh::safe_normalize(v(-0.98, 0.0, 1.0)), 1000.0)),
        // blinn_specular
        exact("blinn light behind", Call::Blinn(up, v(0.0, 0.0, -1.0), up, 10.0)),
        exact("blinn grazing light", Call::Blinn(up, v(1.0, 0.0, 0.0), up, 1.0)),
        exact("blinn zero half vector", Call::Blinn(up, v(0.6, 0.0, 0.8), v(-0.6, 0.0, -0.8), 7.0)),
        exact("blinn zero half vector, shininess 0", Call::Blinn(up, v(0.6, 0.0, 0.8), v(-0.6, 0.0, -0.8), 0.0)),
        near("blinn half vector, shininess 8", Call::Blinn(up, l45, up, 8.0)),
        near("blinn shininess 1000", Call::Blinn(up, l45, sh::safe_normalize(v(-0.9, 0.1, 1.0)), 1000.0)),
        // spot_cos_cutoff (GPU cos: tolerance)
        near("cos cutoff 0", Call::CosCutoff(0.0)),
        near("cos cutoff 20", Call::CosCutoff(20.0)),
        near("cos cutoff 45", Call::CosCutoff(45.0)),
        near("cos cutoff 90", Call::CosCutoff(90.0)),
        near("cos cutoff 91", Call::CosCutoff(91.0)),
        near("cos cutoff 180", Call::CosCutoff(180.0)),
        near("cos cutoff 270", Call::CosCutoff(270.0)),
        near("cos cutoff 360", Call::CosCutoff(360.0)),
        // spot_factor_opengl
        exact("opengl exactly on the cone edge", Call::SpotOpenGl(cd20, cd20, 1.0)),
        exact("opengl just outside", Call::SpotOpenGl(cd20 - 1e-6, cd20, 1.0)),
        near("opengl inside, exponent 3", Call::SpotOpenGl(0.99, cd20, 3.0)),
        exact("opengl inside, exponent 0", Call::SpotOpenGl(0.99, cd20, 0.0)),
        near("opengl inside, exponent 500", Call::SpotOpenGl(0.9999, cd20, 500.0)),
        exact("opengl opening 0", Call::SpotOpenGl(1.0, 1.0, 1.0)),
        exact("opengl opening 180, negative cos clamped", Call::SpotOpenGl(-0.5, cd180, 1.0)),
        exact("opengl opening 180, exponent 0", Call::SpotOpenGl(-0.5, cd180, 0.0)),
        near("opengl opening 90 inside", Call::SpotOpenGl(0.5, cd90, 2.0)),
        exact("opengl opening 91, negative cos inside", Call::SpotOpenGl(-0.01, cd91, 2.0)),
        // spot_factor_direct3d
        exact("direct3d exactly on the inner edge", Call::SpotDirect3D(cd20, cd20, 1.0)),
        exact("direct3d inside the inner cone", Call::SpotDirect3D(0.99, cd20, 3.0)),
        near("direct3d in the band, exponent 1", Call::SpotDirect3D((22.0f32).to_radians().cos(), cd20, 1.0)),
        near("direct3d in the band, exponent 10", Call::SpotDirect3D((33.0f32).to_radians().cos(), cd20, 10.0)),
        exact("direct3d past the outer edge, exponent 1", Call::SpotDirect3D((25.0f32).to_radians().cos(), cd20, 1.0)),
        exact("direct3d behind the light, exponent 500", Call::SpotDirect3D(-0.5, cd20, 500.0)),
        near("direct3d just inside the edge, exponent 500", Call::SpotDirect3D(cd20 + 1e-4, cd20, 500.0)),
        near("direct3d just inside the edge, exponent 0", Call::SpotDirect3D(cd20 + 1e-4, cd20, 0.0)),
        exact("direct3d opening 0", Call::SpotDirect3D(1.0, 1.0, 1.0)),
        exact("direct3d opening 90", Call::SpotDirect3D(0.3, cd90, 1.0)),
        exact("direct3d opening 91, negative base", Call::SpotDirect3D(-0.01, cd91, 500.0)),
        exact("direct3d opening 91 outside", Call::SpotDirect3D(cd91 - 1e-3, cd91, 1.0)),
        exact("direct3d opening 180, equal edges", Call::SpotDirect3D(-0.999, cd180, 1.0)),
        // diffuse_factor
        exact("diffuse perpendicular", Call::Diffuse(up, v(1.0, 0.0, 0.0))),
        exact("diffuse from behind", Call::Diffuse(up, v(0.0, 0.0, -1.0))),
        exact("diffuse zero light vector", Call::Diffuse(up, z)),
        near("diffuse 45°", Call::Diffuse(up, l45)),
        // flat_face_inputs
        near("face counter-clockwise", Call::FaceInputs([z, v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)])),
        near("face degenerate (collinear)", Call::FaceInputs([z, v(1.0, 1.0, 1.0), v(2.0, 2.0, 2.0)])),
        near("face degenerate (one point)", Call::FaceInputs([v(1.0, 2.0, 3.0); 3])),
        near("face general", Call::FaceInputs([v(0.3, -0.2, -4.0), v(1.1, 0.4, -3.5), v(-0.2, 0.9, -4.4)])),
        // combine_components
        near(
            "combine",
            Call::Combine(Components { emission: V::splat(0.1), ambient: V::splat(0.2), diffuse: v(0.3, 0.5, 0.7), specular: V::splat(0.4) }, v(0.5, 1.0, 0.0), 0.25),
        ),
        near("combine without maps", Call::Combine(Components { emission: V::splat(0.1), ambient: V::splat(0.2), diffuse: V::splat(0.3), specular: V::splat(0.4) }, V::splat(1.0), 1.0)),
    ];

    // light_components: ordinary and hard cases.
    let p = v(0.3, -0.2, -4.0);
    let n = v(0.1, 0.9, 0.3);
    let axis_down = v(0.0, -1.0, 0.0);
    let ordinary = [
        light(v(1.5, 2.0, 1.0), sh::safe_normalize(v(0.4, 0.8, 1.0))),
        light(v(-1.0, 1.0, -2.0), sh::safe_normalize(v(-0.3, 0.9, 0.5))),
        light(v(0.0, -3.0, -4.0), axis_down),
    ];
    c.push(components("components ordinary", p, n, 100.0, ordinary, 1.0, 20.0));
    c.push(components("components ordinary, wide cone", p, n, 100.0, ordinary, 2.0, 60.0));
    c.push(components("components shininess 0", p, n, 0.0, ordinary, 1.0, 45.0));
    c.push(components("components shininess 1000", v(0.0, 0.0, -5.0), up, 1000.0, [light(v(3.0, 0.0, -2.0), v(1.0, 0.0, 0.0)); 3], 1.0, 30.0));
    c.push(components("components exponent 0", p, n, 10.0, ordinary, 0.0, 50.0));
    c.push(components("components exponent 500", p, n, 10.0, ordinary, 500.0, 50.0));
    for (name, opening) in [("components opening 0", 0.0), ("components opening 90", 90.0), ("components opening 91", 91.0), ("components opening 180", 180.0)] {
        c.push(components(name, p, n, 50.0, ordinary, 1.0, opening));
    }
    let at_point = light(p, up);
    c.push(components("components light at the point", p, n, 100.0, [at_point, at_point, ordinary[0]], 1.0, 20.0));
    c.push(components("components zero normal", p, z, 100.0, ordinary, 1.0, 20.0));
    c.push(components("components point at the eye", z, up, 100.0, ordinary, 1.0, 20.0));
    c.push(components("components degenerate face (zero normal at centroid)", v(1.0, 1.0, 1.0), z, 100.0, ordinary, 1.0, 20.0));
    // Light straight above the point, spot axis along L: cosγ = 1 exactly, and opening 0 puts
    // the point exactly on the cone's edge (outside); a 1° opening puts it inside.
    let above = light(v(0.0, 2.0, -5.0), v(0.0, 1.0, 0.0));
    c.push(components("components exactly on the cone edge (opening 0)", v(0.0, 0.0, -5.0), v(0.0, 1.0, 0.0), 20.0, [above; 3], 1.0, 0.0));
    c.push(components("components on the axis (opening 1)", v(0.0, 0.0, -5.0), v(0.0, 1.0, 0.0), 20.0, [above; 3], 1.0, 1.0));
    c.push(components("components far outside the cone", v(0.0, 0.0, -5.0), v(0.0, 1.0, 0.0), 20.0, [light(v(0.0, 2.0, -5.0), axis_down); 3], 1.0, 20.0));
    c
}

const IN: usize = 96;
const OUT: usize = 16;

/// Runs every case through the WGSL functions specialised for `(blinn, spot)`.
fn run_gpu(cases: &[Case], blinn: bool, spot: SpotModel) -> Vec<[f32; OUT]> {
    let r = renderer();
    let device = r.device();
    let source = realtime::shaders::compose(&[realtime::shaders::LIGHTING, include_str!("shading_functions.wgsl")]);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("shading functions"), source: wgpu::ShaderSource::Wgsl(source.into()) });
    let spot_value = match spot {
        SpotModel::Off => 0.0,
        SpotModel::OpenGl => 1.0,
        SpotModel::Direct3D => 2.0,
    };
    let constants = [("USE_BLINN", blinn as u32 as f64), ("SPOT_MODEL", spot_value)];
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("shading functions"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false },
        cache: None,
    });
    let kinds: Vec<u32> = cases.iter().map(|c| c.call.kind()).collect();
    let mut inputs = vec![0f32; IN * cases.len()];
    for (i, c) in cases.iter().enumerate() {
        let x = c.call.inputs();
        inputs[i * IN..i * IN + x.len()].copy_from_slice(&x);
    }
    use wgpu::util::DeviceExt;
    let storage = |label, bytes: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: bytes, usage: wgpu::BufferUsages::STORAGE })
    };
    let kinds_buf = storage("kinds", bytemuck::cast_slice(&kinds));
    let inputs_buf = storage("inputs", bytemuck::cast_slice(&inputs));
    let size = (OUT * cases.len() * 4) as u64;
    let outputs = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("outputs"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: kinds_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: inputs_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: outputs.as_entire_binding() },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((cases.len() as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&outputs, 0, &readback, 0, size);
    r.queue().submit([encoder.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    readback.map_async(wgpu::MapMode::Read, .., move |res| {
        let _ = tx.send(res);
    });
    r.wait_idle().expect("wait");
    // Another test's poll may run the callback: wait for it.
    rx.recv_timeout(std::time::Duration::from_secs(60)).expect("mapped in time").expect("map");
    let data = readback.get_mapped_range(..).expect("mapped");
    let floats: &[f32] = bytemuck::cast_slice(&data);
    floats.chunks_exact(OUT).map(|c| c.try_into().unwrap()).collect()
}

fn within(gpu: f32, cpu: f32, case: &Case) -> bool {
    if case.exact {
        gpu == cpu
    } else {
        let relative = (case.exponent * 1e-7).max(1e-5);
        (gpu - cpu).abs() <= 1e-5 + relative * cpu.abs()
    }
}

#[test]
fn shading_functions_wgsl_match_rust_in_every_specialisation() {
    let cases = cases();
    let mut failures = vec![];
    for blinn in [false, true] {
        for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
            let gpu = run_gpu(&cases, blinn, spot);
            for (case, out) in cases.iter().zip(&gpu) {
                let expect = case.call.expected(blinn, spot);
                for (k, (&g, &c)) in out.iter().zip(&expect).enumerate() {
                    assert!(c.is_finite(), "{}: the Rust value itself is not finite", case.name);
                    if !within(g, c, case) {
                        failures.push(format!(
                            "{} [blinn {blinn}, spot {spot:?}] output {k}: WGSL {g:e} vs Rust {c:e}{}",
                            case.name,
                            if case.exact { " (exact case)" } else { "" }
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn shading_functions_hard_cases_have_the_defined_values() {
    // The table's exact cases really hit the defined values (not merely agreeing by accident).
    let gpu = run_gpu(&cases(), false, SpotModel::Off);
    let by_name = |name: &str| {
        let cases = cases();
        let i = cases.iter().position(|c| c.name == name).unwrap_or_else(|| panic!("no case {name:?}"));
        gpu[i]
    };
    assert_eq!(by_name("normalize zero")[..3], [0.0; 3]);
    assert_eq!(by_name("normalize NaN")[..3], [0.0; 3]);
    assert_eq!(by_name("pow(0, 0) = 1")[0], 1.0);
    assert_eq!(by_name("pow(0, 5) = 0")[0], 0.0);
    assert_eq!(by_name("pow of a negative base")[0], -0.25);
    assert_eq!(by_name("smoothstep equal edges at the edge")[0], 0.0, "the strict step");
    assert_eq!(by_name("opengl exactly on the cone edge")[0], 0.0);
    assert_eq!(by_name("direct3d opening 180, equal edges")[0], 1.0);
    // The annex's Direct3D band on the GPU: 1 on the inner edge, 0 past the outer one, between.
    assert_eq!(by_name("direct3d exactly on the inner edge")[0], 1.0);
    assert_eq!(by_name("direct3d past the outer edge, exponent 1")[0], 0.0);
    for band in ["direct3d in the band, exponent 1", "direct3d in the band, exponent 10"] {
        let f = by_name(band)[0];
        assert!(f > 0.0 && f < 1.0, "{band}: {f}");
    }
    assert_eq!(by_name("face degenerate (collinear)")[3..6], [0.0; 3]);
    let at_point = by_name("components light at the point");
    assert!(at_point.iter().all(|x| x.is_finite()), "{at_point:?}");
}
