//! Analytic scenes with closed-form answers: a plane under one point light (diffuse, Phong and
//! Blinn highlights, both spot models) to 1e-9, the spot cone's conic (Direct3D's outer cone), a sphere's disc and its
//! halo's ring, Gouraud's barycentric blend, Flat's centroid.

use glam::DVec3;

use crate::util::{bundled, idx, parse_scene, pixel_ray, ray_plane, ray_triangle, render, temp_dir, ClosedForm};

const DARK_LIGHTS: &str = r#"
[[lighting.lights]]
name = "off1"
ambient = [0.0, 0.0, 0.0]
diffuse = [0.0, 0.0, 0.0]
specular = [0.0, 0.0, 0.0]
position = [0.0, 5.0, 0.0]
orientation = [0.0, 0.0]

[[lighting.lights]]
name = "off2"
ambient = [0.0, 0.0, 0.0]
diffuse = [0.0, 0.0, 0.0]
specular = [0.0, 0.0, 0.0]
position = [0.0, -5.0, 0.0]
orientation = [0.0, 0.0]
"#;

/// A 40×40 plane at y = 0 under one light at (0.4, 1.5, 0.2), seen from (0.3, 2.5, 3).
fn plane_scene(blinn: bool, spot: &str, specular: f64) -> scene::Scene {
    let (spotlight, direct3d) = match spot {
        "off" => (false, false),
        "opengl" => (true, false),
        _ => (true, true),
    };
    let text = format!(
        r#"
name = "plane"
size = [96, 96]
[camera]
mode = "fixed"
position = [0.3, 2.5, 3.0]
target = [0.0, 0.0, 0.0]
[lighting]
shading = "phong"
global_ambient = [0.2, 0.2, 0.2]
blinn = {blinn}
spotlight = {spotlight}
direct3d = {direct3d}
spot_exponent = 4.0
spot_opening = 30.0
[lighting.material]
emission = [0.05, 0.0, 0.02]
ambient = [0.3, 0.3, 0.3]
diffuse = [0.7, 0.6, 0.5]
specular = [{specular}, {specular}, {specular}]
shininess = 20.0
[[lighting.lights]]
name = "key"
ambient = [0.1, 0.1, 0.1]
diffuse = [1.0, 0.9, 0.8]
specular = [1.0, 1.0, 1.0]
position = [0.4, 1.5, 0.2]
orientation = [25.0, 30.0]
{DARK_LIGHTS}
[materials.m]
lit = true
[[objects]]
name = "plane"
mesh = {{ kind = "plane", size = 40.0 }}
material = "m"
"#
    );
    parse_scene(&temp_dir("plane"), &text)
}

/// Compares every plane pixel's HDR colour with the closed form at the exact ray–plane point;
/// returns (pixels compared, largest specular term seen, pixels inside the spot cone).
fn check_plane(scene: &scene::Scene) -> (usize, f64, usize) {
    let frame = render(scene);
    let closed = ClosedForm::of(scene);
    let view = scene.camera.view_from_world();
    let n_view = view.transform_vector3(DVec3::Y).normalize();
    let (mut compared, mut max_spec, mut inside) = (0, 0.0f64, 0);
    let [w, h] = scene.size;
    for y in 0..h {
        for x in 0..w {
            let (o, d) = pixel_ray(scene, x, y);
            let i = idx(scene, x, y);
            let Some(pw) = ray_plane(o, d, DVec3::Y, 0.0) else {
                assert_eq!(frame.object_id[i], 0, "pixel ({x}, {y}) misses the plane but has id {}", frame.object_id[i]);
                continue;
            };
            let p = view.transform_point3(pw);
            if pw.x.abs() > 19.9 || pw.z.abs() > 19.9 || -p.z > 199.0 {
                continue;
            }
            assert_eq!(frame.object_id[i], 1, "pixel ({x}, {y}) should see the plane");
            let expected = closed.color(p, n_view);
            let got = DVec3::from(frame.hdr64[i]);
            let err = (got - expected).abs().max_element();
            assert!(err <= 1e-9, "pixel ({x}, {y}): reference {got} vs closed form {expected} (error {err:e})");
            compared += 1;
            let l = &closed.lights[0];
            let lv = (l.position - p).normalize();
            let r = -lv - n_view * (2.0 * n_view.dot(-lv));
            max_spec = max_spec.max(r.dot((-p).normalize()).max(0.0).powf(closed.shininess));
            if closed.spot_factor(l, p) > 0.0 {
                inside += 1;
            }
        }
    }
    (compared, max_spec, inside)
}

#[test]
fn plane_diffuse_matches_closed_form() {
    let (n, _, _) = check_plane(&plane_scene(false, "off", 0.0));
    assert!(n > 5000, "only {n} plane pixels compared");
}

#[test]
fn plane_phong_highlight_matches_closed_form() {
    let (n, spec, _) = check_plane(&plane_scene(false, "off", 0.9));
    assert!(n > 5000 && spec > 0.5, "{n} pixels compared, strongest highlight {spec}: the highlight must be in view");
}

#[test]
fn plane_blinn_highlight_matches_closed_form() {
    let (n, spec, _) = check_plane(&plane_scene(true, "off", 0.9));
    assert!(n > 5000 && spec > 0.5, "{n} pixels compared, strongest highlight {spec}");
}

#[test]
fn plane_opengl_spot_matches_closed_form() {
    let (n, _, inside) = check_plane(&plane_scene(false, "opengl", 0.9));
    assert!(inside > 200 && inside + 200 < n, "the cone must cross the view: {inside} of {n} pixels inside");
}

#[test]
fn plane_direct3d_spot_matches_closed_form() {
    let (n, _, inside) = check_plane(&plane_scene(true, "direct3d", 0.9));
    assert!(inside > 200 && inside + 200 < n, "the cone must cross the view: {inside} of {n} pixels inside");
}

#[test]
fn spot_cone_edge_falls_on_predicted_conic() {
    for spot in ["opengl", "direct3d"] {
        let scene = plane_scene(false, spot, 0.9);
        let frame = render(&scene);
        let closed = ClosedForm::of(&scene);
        let view = scene.camera.view_from_world();
        let [w, h] = scene.size;
        // Predicted side of the cone at each pixel centre's point on the plane (None: off the plane).
        let side = |x: i64, y: i64| -> Option<bool> {
            if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
                return None;
            }
            let (o, d) = pixel_ray(&scene, x as u32, y as u32);
            let pw = ray_plane(o, d, DVec3::Y, 0.0)?;
            let p = view.transform_point3(pw);
            if pw.x.abs() > 19.9 || pw.z.abs() > 19.9 || -p.z > 199.0 {
                return None;
            }
            let l = &closed.lights[0];
            Some((l.position - p).normalize().dot(l.axis) > closed.cos_outer())
        };
        // Outside the cone the key light contributes nothing: emission + global ambient only.
        let unlit = closed.emission + closed.ambient * closed.global_ambient;
        let (mut checked, mut near_edge) = (0, 0);
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let Some(inside) = side(x, y) else { continue };
                let edge = (-1..=1).any(|dy| (-1..=1).any(|dx| side(x + dx, y + dy).is_some_and(|s| s != inside)));
                if edge {
                    near_edge += 1;
                    continue;
                }
                let got = DVec3::from(frame.hdr64[idx(&scene, x as u32, y as u32)]);
                let lit = (got - unlit).abs().max_element() > 1e-6;
                assert_eq!(lit, inside, "{spot}: pixel ({x}, {y}) lit {lit} but the conic puts it {}", if inside { "inside" } else { "outside" });
                checked += 1;
            }
        }
        assert!(near_edge > 20 && checked > 5000, "{spot}: {near_edge} pixels along the conic, {checked} checked");
    }
}

/// A sphere of radius 1.2 (256×128 segments) at the origin seen head-on from distance 4, with
/// a halo (ally or enemy).
fn sphere_scene(ally: bool) -> scene::Scene {
    let text = format!(
        r#"
name = "sphere"
size = [160, 160]
[camera]
mode = "fixed"
position = [0.0, 0.0, 4.0]
target = [0.0, 0.0, 0.0]
[materials.m]
lit = false
color = [0.5, 0.5, 0.5, 1.0]
[[objects]]
name = "ball"
mesh = {{ kind = "sphere", segments = 256, rings = 128 }}
material = "m"
scale = 1.2
halo = {{ color = [0.0, 0.0, 1.0], ally = {ally} }}
"#
    );
    parse_scene(&temp_dir("sphere"), &text)
}

/// Projected radius in pixels of a sphere of radius `r` centred on the view axis at distance `dist`.
fn projected_radius(scene: &scene::Scene, r: f64, dist: f64) -> f64 {
    let half = (scene.camera.fov_y_degrees.to_radians() / 2.0).tan();
    (r / dist).asin().tan() / half * scene.size[1] as f64 / 2.0
}

#[test]
fn sphere_covers_analytic_disc_and_halo_ring() {
    for ally in [true, false] {
        let scene = sphere_scene(ally);
        let frame = render(&scene);
        let r = projected_radius(&scene, 1.2, 4.0);
        let rh = projected_radius(&scene, 1.2 * (1.0 + scene::model::HALO_THICKNESS), 4.0);
        let [w, h] = scene.size;
        let (mut disc, mut ring) = (0, 0);
        for y in 0..h {
            for x in 0..w {
                let d = ((x as f64 + 0.5 - w as f64 / 2.0).powi(2) + (y as f64 + 0.5 - h as f64 / 2.0).powi(2)).sqrt();
                let i = idx(&scene, x, y);
                let (id, halo) = (frame.object_id[i], frame.halo_masks[0][i]);
                if d < r - 1.0 {
                    assert!(id == 1 && halo == 0, "pixel ({x}, {y}) at {d:.2} px is inside the disc (radius {r:.2}): id {id}, halo {halo}");
                    disc += 1;
                } else if d > r + 1.0 {
                    assert_eq!(id, 0, "pixel ({x}, {y}) at {d:.2} px is outside the disc (radius {r:.2})");
                }
                if d > r + 1.0 && d < rh - 1.0 {
                    assert_eq!(halo, 1, "pixel ({x}, {y}) at {d:.2} px is in the ring {r:.2}..{rh:.2}, ally {ally}");
                    assert_eq!(frame.color.rgba[i * 4..i * 4 + 3], [0, 0, 255], "ring pixels are the halo's blue");
                    ring += 1;
                } else if d > rh + 1.0 {
                    assert_eq!(halo, 0, "pixel ({x}, {y}) at {d:.2} px is outside the ring (outer radius {rh:.2})");
                }
            }
        }
        assert!(disc > 3000 && ring > 300, "disc {disc} pixels, ring {ring} pixels");
    }
}

/// A lit scene with one light at (0.5, 0.6, 1.2) and the OBJ `obj` at the origin, seen from
/// (0, 0, 3), with `shading`.
fn mesh_scene(name: &str, obj: &str, shading: &str) -> scene::Scene {
    let dir = temp_dir(name);
    std::fs::write(dir.join("mesh.obj"), obj).unwrap();
    let text = format!(
        r#"
name = "{name}"
size = [96, 96]
[camera]
mode = "fixed"
position = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[lighting]
shading = "{shading}"
global_ambient = [0.1, 0.1, 0.1]
[lighting.material]
ambient = [0.3, 0.3, 0.3]
diffuse = [0.7, 0.6, 0.5]
specular = [0.8, 0.8, 0.8]
shininess = 10.0
[[lighting.lights]]
name = "key"
ambient = [0.1, 0.1, 0.1]
diffuse = [1.0, 0.9, 0.8]
specular = [1.0, 1.0, 1.0]
position = [0.5, 0.6, 1.2]
orientation = [0.0, 0.0]
{DARK_LIGHTS}
[materials.m]
lit = true
[[objects]]
name = "mesh"
mesh = {{ kind = "obj", path = "mesh.obj" }}
material = "m"
"#
    );
    parse_scene(&dir, &text)
}

/// The mesh's corners of triangle `t` as loaded (object = world space here).
fn corners(scene: &scene::Scene, t: usize) -> ([DVec3; 3], [DVec3; 3]) {
    let m = &scene.meshes[0].mesh;
    let f = |a: [f32; 3]| DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64);
    let i = m.indices[t].map(|i| i as usize);
    (i.map(|k| f(m.positions[k])), i.map(|k| f(m.normals[k])))
}

#[test]
fn gouraud_triangle_equals_barycentric_blend_of_vertex_colours() {
    let obj = "v -1 -1 0\nv 1 -1 0\nv 0 1 0.3\nvn -0.5 -0.3 1\nvn 0.6 -0.2 1\nvn 0 0.7 0.8\nf 1//1 2//2 3//3\n";
    let scene = mesh_scene("gouraud", obj, "gouraud");
    let frame = render(&scene);
    let closed = ClosedForm::of(&scene);
    let view = scene.camera.view_from_world();
    let (pos, nrm) = corners(&scene, 0);
    let vertex_colour: Vec<DVec3> = (0..3).map(|k| closed.color(view.transform_point3(pos[k]), view.transform_vector3(nrm[k]).normalize())).collect();
    let mut compared = 0;
    for y in 0..scene.size[1] {
        for x in 0..scene.size[0] {
            let (o, d) = pixel_ray(&scene, x, y);
            let Some(b) = ray_triangle(o, d, pos) else { continue };
            if b.iter().any(|&v| v < 1e-6) {
                continue;
            }
            let expected = vertex_colour[0] * b[0] + vertex_colour[1] * b[1] + vertex_colour[2] * b[2];
            let got = DVec3::from(frame.hdr64[idx(&scene, x, y)]);
            assert!((got - expected).abs().max_element() <= 1e-9, "pixel ({x}, {y}): reference {got} vs blend {expected}");
            compared += 1;
        }
    }
    assert!(compared > 1000, "only {compared} pixels inside the triangle");
}

#[test]
fn flat_face_is_constant_and_equals_equation_at_centroid() {
    let obj = "v -1 -1 0\nv 1 -1 0\nv 1 1 0.6\nv -1 1 -0.4\nf 1 2 3\nf 1 3 4\n";
    let scene = mesh_scene("flat", obj, "flat");
    let frame = render(&scene);
    let closed = ClosedForm::of(&scene);
    let view = scene.camera.view_from_world();
    let faces: Vec<([DVec3; 3], DVec3)> = (0..2)
        .map(|t| {
            let (pos, _) = corners(&scene, t);
            let v = pos.map(|p| view.transform_point3(p));
            let centroid = (v[0] + v[1] + v[2]) / 3.0;
            (pos, closed.color(centroid, (v[1] - v[0]).cross(v[2] - v[0]).normalize()))
        })
        .collect();
    assert!((faces[0].1 - faces[1].1).abs().max_element() > 1e-3, "the two faces must differ");
    let mut per_face = [0; 2];
    for y in 0..scene.size[1] {
        for x in 0..scene.size[0] {
            let (o, d) = pixel_ray(&scene, x, y);
            for (f, (pos, expected)) in faces.iter().enumerate() {
                let Some(b) = ray_triangle(o, d, *pos) else { continue };
                if b.iter().any(|&v| v < 1e-6) {
                    continue;
                }
                let got = DVec3::from(frame.hdr64[idx(&scene, x, y)]);
                assert!((got - *expected).abs().max_element() <= 1e-9, "pixel ({x}, {y}) on face {f}: reference {got} vs centroid value {expected}");
                per_face[f] += 1;
            }
        }
    }
    assert!(per_face.iter().all(|&n| n > 500), "pixels per face {per_face:?}");
}

/// Determinism that a second identical run in the same process could not show: the frame does
/// not depend on how its bands are shared out (one worker against several, each taking bands in
/// whatever order the pool gives them).
#[test]
fn lighting_scene_phong_does_not_depend_on_the_thread_count() {
    let mut scene = bundled("lighting");
    scene.size = [64, 64];
    let with = |threads: usize| reference::render(&scene, &reference::Settings { threads: Some(threads), ..Default::default() }).unwrap_or_else(|e| panic!("render failed: {e}"));
    let (one, many) = (with(1), with(7));
    assert_eq!(one.color, many.color);
    assert_eq!(one.hdr64, many.hdr64);
}
