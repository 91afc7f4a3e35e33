//! End to end, in both renderers: a lit plane seen from above under one Direct3D spot pointing
//! straight down. Between the inner radius `h·tan δ` and the outer radius `h·tan θouter`
//! (`cos θouter = cos(δ)^(1.01 + c/2)`, annex B.2 of the assignment) the light falls off as the
//! annex's smoothstep; every pixel of that ring is checked against the closed form written out
//! here, not against the project's shading code.

use glam::DVec3;
use realtime::{CaptureOptions, Renderer};

const HEIGHT: f64 = 2.0;
const OPENING: f64 = 20.0;
const EXPONENT: f64 = 4.0;

fn ring_scene() -> scene::Scene {
    // The block has exactly three lights: the other two are black, far from the plane.
    let dark: String = [5.0, -5.0]
        .iter()
        .enumerate()
        .map(|(k, z)| format!("[[lighting.lights]]\nname = \"off{k}\"\nambient = [0.0, 0.0, 0.0]\ndiffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\nposition = [0.0, 5.0, {z}]\norientation = [0.0, 0.0]\n"))
        .collect();
    let text = format!(
        r#"
name = "direct3d-ring"
size = [128, 128]
[camera]
mode = "fixed"
position = [0.0, 5.0, 0.001]
target = [0.0, 0.0, 0.0]
[lighting]
shading = "phong"
global_ambient = [0.2, 0.2, 0.2]
spotlight = true
direct3d = true
spot_exponent = {EXPONENT}
spot_opening = {OPENING}
[lighting.material]
emission = [0.0, 0.0, 0.0]
ambient = [0.3, 0.3, 0.3]
diffuse = [0.7, 0.6, 0.5]
specular = [0.0, 0.0, 0.0]
shininess = 20.0
[[lighting.lights]]
name = "spot"
ambient = [0.1, 0.1, 0.1]
diffuse = [1.0, 0.9, 0.8]
specular = [0.0, 0.0, 0.0]
position = [0.0, {HEIGHT}, 0.0]
orientation = [0.0, 0.0]
{dark}[materials.m]
lit = true
[[objects]]
name = "plane"
mesh = {{ kind = "plane", size = 8.0 }}
material = "m"
"#
    );
    scene::parse(&std::env::temp_dir().join("direct3d-ring.toml"), &text).unwrap_or_else(|e| panic!("{e}"))
}

/// Where the ray through pixel `(x, y)`'s centre meets the plane y = 0, from the scene's camera
/// matrices.
fn plane_point(scene: &scene::Scene, x: u32, y: u32) -> DVec3 {
    let [w, h] = scene.size;
    let nx = 2.0 * (x as f64 + 0.5) / w as f64 - 1.0;
    let ny = 1.0 - 2.0 * (y as f64 + 0.5) / h as f64;
    let inv = (scene.camera.clip_from_view(scene.aspect()) * scene.camera.view_from_world()).inverse();
    let a = inv.project_point3(DVec3::new(nx, ny, 0.0));
    let b = inv.project_point3(DVec3::new(nx, ny, 1.0));
    let d = b - a;
    a + d * (-a.y / d.y)
}

/// GLSL's smoothstep.
fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The closed form at a plane point `r` from the spot's foot: N = +y, the spot straight down,
/// so `cos γ = N·L = h / √(h² + r²)`. Lighting is rotation-invariant, so world space serves.
fn closed_form(r: f64) -> (DVec3, f64) {
    let cos_gamma = HEIGHT / (HEIGHT * HEIGHT + r * r).sqrt();
    let cos_delta = OPENING.to_radians().cos();
    let spot = smoothstep(cos_delta.powf(1.01 + EXPONENT / 2.0), cos_delta, cos_gamma);
    let mat_ambient = DVec3::splat(0.3);
    let mat_diffuse = DVec3::new(0.7, 0.6, 0.5);
    let color = mat_ambient * 0.2 + spot * (mat_ambient * 0.1 + mat_diffuse * DVec3::new(1.0, 0.9, 0.8) * cos_gamma);
    (color, spot)
}

fn radii() -> (f64, f64) {
    let cos_delta = OPENING.to_radians().cos();
    let outer = cos_delta.powf(1.01 + EXPONENT / 2.0).acos();
    (HEIGHT * OPENING.to_radians().tan(), HEIGHT * outer.tan())
}

/// Checks `pixel(x, y)` (0..1 colour) on every ring pixel within `tol`; returns how many were
/// checked and how many lie strictly inside the band (0 < factor < 1).
fn check_ring(what: &str, scene: &scene::Scene, tol: f64, pixel: impl Fn(u32, u32) -> DVec3) -> (usize, usize) {
    let (inner, outer) = radii();
    let (mut checked, mut band) = (0, 0);
    let mut worst = (0.0f64, 0, 0);
    for y in 0..scene.size[1] {
        for x in 0..scene.size[0] {
            let p = plane_point(scene, x, y);
            let r = (p.x * p.x + p.z * p.z).sqrt();
            // The ring and a margin of its neighbourhood on both sides.
            if r < inner * 0.8 || r > outer * 1.2 {
                continue;
            }
            let (want, spot) = closed_form(r);
            let got = pixel(x, y);
            let err = (got - want).abs().max_element();
            if err > worst.0 {
                worst = (err, x, y);
            }
            assert!(err <= tol, "{what}: pixel ({x}, {y}) at r = {r:.4} (factor {spot:.4}): {got} vs the annex's {want}, error {err:.2e}");
            checked += 1;
            if spot > 0.0 && spot < 1.0 {
                band += 1;
            }
        }
    }
    eprintln!("{what}: {checked} pixels checked, {band} in the band, worst error {:.2e} at ({}, {})", worst.0, worst.1, worst.2);
    (checked, band)
}

#[test]
fn direct3d_ring_matches_the_annex_in_the_reference() {
    let scene = ring_scene();
    let frame = reference::render(&scene, &reference::Settings::default()).unwrap_or_else(|e| panic!("{e}"));
    let w = scene.size[0] as usize;
    let (checked, band) = check_ring("reference", &scene, 1e-9, |x, y| DVec3::from(frame.hdr64[y as usize * w + x as usize]));
    assert!(checked > 1500 && band > 1000, "{checked} pixels checked, {band} in the band: the ring must be in view");
}

#[test]
fn direct3d_ring_matches_the_annex_in_the_realtime_renderer() {
    let scene = ring_scene();
    let renderer = Renderer::new_headless().unwrap_or_else(|e| panic!("{e}"));
    let frame = renderer.capture(&scene, &CaptureOptions { hdr: true, ..Default::default() }).unwrap_or_else(|e| panic!("{e}"));
    let hdr = frame.hdr.as_ref().expect("HDR copy asked for");
    let w = scene.size[0] as usize;
    // f32 arithmetic and a 16-bit float target: within 2e-3 of the closed form.
    let (checked, band) = check_ring("realtime (HDR)", &scene, 2e-3, |x, y| {
        let p = hdr[y as usize * w + x as usize];
        DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
    });
    assert!(checked > 1500 && band > 1000, "{checked} pixels checked, {band} in the band");
    // The 8-bit frame: the closed form rounded, within one step.
    check_ring("realtime (8-bit)", &scene, 1.0 / 255.0 + 1e-6, |x, y| {
        let p = frame.pixel(x, y);
        DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / 255.0
    });
}
