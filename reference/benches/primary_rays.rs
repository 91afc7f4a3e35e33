//! Primary-ray throughput of the Embree 4.4 binding: single rays (`rtcIntersect1`), 4×4 packets
//! (`rtcIntersect16`) and 4×4 occlusion packets (`rtcOccluded16`), the packets with Embree's
//! default (incoherent) and coherent query flags, on one and two threads, at 1280×720 and
//! 800×800, over a ~1,000-triangle scene (a UV sphere on a plane) generated here.
//!
//! `cargo bench -p reference --bench primary_rays` prints the median of 10 frames per case in
//! Mrays/s and the two-thread / one-thread ratio. Set `PRIMARY_RAYS_REPEATS` to change the
//! number of frames. The target for packets is 40 Mrays/s or more on one thread. Ray
//! generation and reading the hits back are included in the times, as in a renderer.

use std::time::{Duration, Instant};

use reference::embree::{Coherence, Device, Ray16, RayHit, RayHit16, Scene, SceneBuilder};

/// A UV sphere of radius 1 at the origin (`segments` around, `rings` from pole to pole).
fn uv_sphere(segments: u32, rings: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let mut positions = vec![[0.0, 1.0, 0.0]];
    for ring in 1..rings {
        let theta = std::f32::consts::PI * ring as f32 / rings as f32;
        for s in 0..segments {
            let phi = 2.0 * std::f32::consts::PI * s as f32 / segments as f32;
            positions.push([theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin()]);
        }
    }
    positions.push([0.0, -1.0, 0.0]);
    let bottom = positions.len() as u32 - 1;
    let at = |ring: u32, s: u32| 1 + (ring - 1) * segments + s % segments;
    let mut indices = Vec::new();
    for s in 0..segments {
        indices.push([0, at(1, s + 1), at(1, s)]);
        indices.push([bottom, at(rings - 1, s), at(rings - 1, s + 1)]);
    }
    for ring in 1..rings - 1 {
        for s in 0..segments {
            let (a, b, c, d) = (at(ring, s), at(ring, s + 1), at(ring + 1, s), at(ring + 1, s + 1));
            indices.push([a, b, d]);
            indices.push([a, d, c]);
        }
    }
    (positions, indices)
}

/// A grid of `nx × nz` quads in the plane y = -1 over x in [-6, 6], z in [-6, 3].
fn ground(nx: u32, nz: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for j in 0..=nz {
        for i in 0..=nx {
            positions.push([-6.0 + 12.0 * i as f32 / nx as f32, -1.0, -6.0 + 9.0 * j as f32 / nz as f32]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..nz {
        for i in 0..nx {
            let a = j * (nx + 1) + i;
            let (b, c, d) = (a + 1, a + nx + 1, a + nx + 2);
            indices.push([a, c, b]);
            indices.push([b, c, d]);
        }
    }
    (positions, indices)
}

/// A pinhole camera at (0, 0.6, 4) looking at the origin, 50° vertical field of view.
struct Camera {
    origin: [f32; 3],
    right: [f32; 3],
    up: [f32; 3],
    forward: [f32; 3],
    width: u32,
    height: u32,
}

impl Camera {
    fn new(width: u32, height: u32) -> Self {
        let origin = [0.0, 0.6, 4.0];
        let f = normalize([-origin[0], -origin[1], -origin[2]]);
        let r = normalize(cross(f, [0.0, 1.0, 0.0]));
        let u = cross(r, f);
        let tan = (25.0f32).to_radians().tan();
        let aspect = width as f32 / height as f32;
        Camera {
            origin,
            right: r.map(|c| c * tan * aspect),
            up: u.map(|c| c * tan),
            forward: f,
            width,
            height,
        }
    }

    /// Direction through the centre of pixel (x, y), not normalized.
    #[inline]
    fn direction(&self, x: u32, y: u32) -> [f32; 3] {
        let sx = 2.0 * (x as f32 + 0.5) / self.width as f32 - 1.0;
        let sy = 1.0 - 2.0 * (y as f32 + 0.5) / self.height as f32;
        [0, 1, 2].map(|i| self.forward[i] + sx * self.right[i] + sy * self.up[i])
    }
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|c| c / l)
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Single,
    Packet16(Coherence),
    Occluded16(Coherence),
}

impl Mode {
    fn name(self) -> &'static str {
        match self {
            Mode::Single => "rtcIntersect1",
            Mode::Packet16(Coherence::Incoherent) => "rtcIntersect16",
            Mode::Packet16(Coherence::Coherent) => "rtcIntersect16 coherent",
            Mode::Occluded16(Coherence::Incoherent) => "rtcOccluded16",
            Mode::Occluded16(Coherence::Coherent) => "rtcOccluded16 coherent",
        }
    }
}

/// Casts the rows of 4×4 tiles with `tile_row % threads == thread`; returns the number of hits.
fn cast_share(scene: &Scene, camera: &Camera, mode: Mode, thread: u32, threads: u32) -> u64 {
    let mut hits = 0u64;
    let tiles_x = camera.width / 4;
    let tiles_y = camera.height / 4;
    let all = [-1i32; 16];
    for ty in (thread..tiles_y).step_by(threads as usize) {
        for tx in 0..tiles_x {
            match mode {
                Mode::Single => {
                    for lane in 0..16 {
                        let (x, y) = (tx * 4 + lane % 4, ty * 4 + lane / 4);
                        let mut ray = RayHit::new(camera.origin, camera.direction(x, y));
                        scene.intersect1(&mut ray);
                        hits += u64::from(ray.hit().is_some());
                    }
                }
                Mode::Packet16(coherence) => {
                    let mut packet = RayHit16::new();
                    for lane in 0..16 {
                        let (x, y) = (tx * 4 + lane as u32 % 4, ty * 4 + lane as u32 / 4);
                        packet.set(lane, camera.origin, camera.direction(x, y), 0.0, f32::INFINITY);
                    }
                    scene.intersect16_with(&all, &mut packet, coherence);
                    hits += (0..16).filter(|&lane| packet.hit(lane).is_some()).count() as u64;
                }
                Mode::Occluded16(coherence) => {
                    let mut packet = Ray16::new();
                    for lane in 0..16 {
                        let (x, y) = (tx * 4 + lane as u32 % 4, ty * 4 + lane as u32 / 4);
                        packet.set(lane, camera.origin, camera.direction(x, y), 0.0, f32::INFINITY);
                    }
                    scene.occluded16_with(&all, &mut packet, coherence);
                    hits += (0..16).filter(|&lane| packet.is_occluded(lane)).count() as u64;
                }
            }
        }
    }
    hits
}

/// One frame on `threads` threads; returns (time, hits).
fn frame(scene: &Scene, camera: &Camera, mode: Mode, threads: u32) -> (Duration, u64) {
    let start = Instant::now();
    let hits = if threads == 1 {
        cast_share(scene, camera, mode, 0, 1)
    } else {
        std::thread::scope(|s| {
            let workers: Vec<_> =
                (0..threads).map(|t| s.spawn(move || cast_share(scene, camera, mode, t, threads))).collect();
            workers.into_iter().map(|w| w.join().expect("bench thread")).sum()
        })
    };
    (start.elapsed(), hits)
}

/// Median Mrays/s over `repeats` frames (after one warm-up frame) and the hit count.
fn measure(scene: &Scene, camera: &Camera, mode: Mode, threads: u32, repeats: usize) -> (f64, u64) {
    let (_, hits) = frame(scene, camera, mode, threads);
    let mut times: Vec<f64> = (0..repeats)
        .map(|_| {
            let (time, h) = frame(scene, camera, mode, threads);
            assert_eq!(h, hits, "{} gave different hits between frames", mode.name());
            time.as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let median = if repeats % 2 == 1 {
        times[repeats / 2]
    } else {
        0.5 * (times[repeats / 2 - 1] + times[repeats / 2])
    };
    let rays = f64::from(camera.width * camera.height);
    (rays / median / 1e6, hits)
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument is a filter we do not support.
    let repeats: usize = std::env::var("PRIMARY_RAYS_REPEATS").ok().and_then(|s| s.parse().ok()).unwrap_or(10);
    let repeats = repeats.max(1);

    let device = Device::new().expect("Embree device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    let (sphere_p, sphere_i) = uv_sphere(32, 15);
    let (ground_p, ground_i) = ground(10, 5);
    builder.add_triangle_mesh(&sphere_p, &sphere_i).expect("sphere");
    builder.add_triangle_mesh(&ground_p, &ground_i).expect("ground");
    let scene = builder.commit().expect("commit");
    let triangles = sphere_i.len() + ground_i.len();

    let (major, minor, patch) = device.version();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!(
        "primary rays: Embree {major}.{minor}.{patch}, {triangles} triangles (UV sphere + plane), \
         {cores} cores visible, median of {repeats} frames"
    );
    println!("{:<10} {:<24} {:>10} {:>10} {:>7} {:>7}", "size", "query (4x4 tiles)", "1 thread", "2 threads", "2t/1t", "hits");
    for (width, height) in [(1280, 720), (800, 800)] {
        let camera = Camera::new(width, height);
        let modes = [
            Mode::Single,
            Mode::Packet16(Coherence::Incoherent),
            Mode::Packet16(Coherence::Coherent),
            Mode::Occluded16(Coherence::Incoherent),
            Mode::Occluded16(Coherence::Coherent),
        ];
        for mode in modes {
            let (one, hits1) = measure(&scene, &camera, mode, 1, repeats);
            let (two, hits2) = measure(&scene, &camera, mode, 2, repeats);
            assert_eq!(hits1, hits2, "{} hits differ between 1 and 2 threads", mode.name());
            let fraction = hits1 as f64 / f64::from(width * height);
            println!(
                "{:<10} {:<24} {:>6.1} M/s {:>6.1} M/s {:>6.2}x {:>6.1}%",
                format!("{width}x{height}"),
                mode.name(),
                one,
                two,
                two / one,
                100.0 * fraction
            );
        }
    }
}
