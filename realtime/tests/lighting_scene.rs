//! The lighting scene at 256×256: the shading models, highlights, spotlights and maps change
//! the frame where, and only where, the lighting equation says they should. Pixels of the
//! model are found through the mask target (R = object index + 1).

use glam::{DMat4, DVec3, DVec4};
use realtime::Frame;
use scene::shading::{self as sh, SpotModel};
use scene::{MaterialKind, Scene, Shading};

use crate::util::{bundled, capture, id, object, pixels_where};

const SIZE: [u32; 2] = [256, 256];

fn lighting(shading: Shading, blinn: bool, spot: SpotModel) -> Scene {
    let mut s = bundled("lighting");
    scene::Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), size: Some(SIZE), ..Default::default() }.apply(&mut s).unwrap();
    s
}

/// Sets the model's maps.
fn maps(s: &mut Scene, diffuse: bool, specular: bool) {
    let model = object(s, "model");
    let m = s.objects[model].material;
    let MaterialKind::Lit { diffuse_map, specular_map } = s.materials[m].kind else { panic!("the model is lit") };
    s.materials[m].kind = MaterialKind::Lit { diffuse_map: diffuse_map.filter(|_| diffuse), specular_map: specular_map.filter(|_| specular) };
}

fn model_pixels(s: &Scene, f: &Frame) -> Vec<(u32, u32)> {
    let model = object(s, "model");
    pixels_where(f, |m| m[0] == id(model))
}

fn sum_rgb(p: [u8; 4]) -> i32 {
    p[0] as i32 + p[1] as i32 + p[2] as i32
}

#[test]
fn lighting_shading_models_differ_only_on_the_model() {
    let frames: Vec<(Shading, Scene, Frame)> = Shading::ALL
        .into_iter()
        .map(|sh| {
            let s = lighting(sh, false, SpotModel::Off);
            let f = capture(&format!("lighting-{}", sh.name()), &s, false);
            (sh, s, f)
        })
        .collect();
    let (_, s, phong) = &frames[2];
    let model = model_pixels(s, phong);
    assert!(model.len() > 3000, "model pixels: {}", model.len());
    for (sh, _, f) in &frames[..2] {
        // Same geometry and the same per-fragment alpha discard: identical masks.
        assert!(f.masks == phong.masks, "{} and phong masks differ", sh.name());
        // Off the model (background, light markers) nothing changes.
        let m = phong.masks.as_ref().unwrap();
        let mut off_model_diffs = 0;
        let mut diff_sum = 0i64;
        let mut max_diff = 0;
        for y in 0..SIZE[1] {
            for x in 0..SIZE[0] {
                let d = (sum_rgb(f.pixel(x, y)) - sum_rgb(phong.pixel(x, y))).abs();
                if m.texel(x, y)[0] == id(0) {
                    diff_sum += d as i64;
                    max_diff = max_diff.max(d);
                } else if d != 0 {
                    off_model_diffs += 1;
                }
            }
        }
        assert_eq!(off_model_diffs, 0, "{} differs from phong at {off_model_diffs} pixels off the model", sh.name());
        let mean = diff_sum as f64 / model.len() as f64;
        println!("{} vs phong on the model: mean |ΔRGB| {mean:.2}, max {max_diff}", sh.name());
        assert!(mean > 1.0, "{} vs phong: mean |ΔRGB| over the model {mean:.2} (want > 1)", sh.name());
        // Phong's highlight (shininess 100) is narrower than a face: Gouraud and Flat miss or
        // smear it, so somewhere on the model they differ a lot.
        assert!(max_diff > 60, "{} vs phong: max |ΔRGB| {max_diff} (want > 60: the highlight)", sh.name());
    }
    let (_, _, gouraud) = &frames[1];
    let (_, _, flat) = &frames[0];
    let flat_vs_gouraud: i64 = model.iter().map(|&(x, y)| (sum_rgb(flat.pixel(x, y)) - sum_rgb(gouraud.pixel(x, y))).abs() as i64).sum();
    assert!(flat_vs_gouraud > model.len() as i64, "flat vs gouraud: total |ΔRGB| {flat_vs_gouraud}");
}

/// Screen-space position of object-space `p`.
fn project(clip_from_object: &DMat4, p: [f32; 3]) -> Option<(f64, f64)> {
    let c = *clip_from_object * DVec4::new(p[0] as f64, p[1] as f64, p[2] as f64, 1.0);
    (c.w > 1e-6).then(|| ((c.x / c.w + 1.0) * 0.5 * SIZE[0] as f64, (1.0 - c.y / c.w) * 0.5 * SIZE[1] as f64))
}

/// Pixels whose centres lie at least `margin` pixels inside the screen triangle, if it is
/// front-facing.
fn interior_pixels(t: [(f64, f64); 3], margin: f64) -> Vec<(u32, u32)> {
    let [a, b, c] = t;
    // Screen y points down: a counter-clockwise (front) triangle has a negative signed area.
    let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    if area >= 0.0 {
        return vec![];
    }
    let edges = [(a, b), (b, c), (c, a)];
    let dist = |p: (f64, f64), (e0, e1): ((f64, f64), (f64, f64))| {
        let (dx, dy) = (e1.0 - e0.0, e1.1 - e0.1);
        ((p.0 - e0.0) * dy - (p.1 - e0.1) * dx) / (dx * dx + dy * dy).sqrt()
    };
    let (x0, x1) = (a.0.min(b.0).min(c.0).floor().max(0.0) as u32, a.0.max(b.0).max(c.0).ceil().min(SIZE[0] as f64 - 1.0) as u32);
    let (y0, y1) = (a.1.min(b.1).min(c.1).floor().max(0.0) as u32, a.1.max(b.1).max(c.1).ceil().min(SIZE[1] as f64 - 1.0) as u32);
    let mut out = vec![];
    for y in y0..=y1 {
        for x in x0..=x1 {
            let p = (x as f64 + 0.5, y as f64 + 0.5);
            if edges.iter().all(|&e| dist(p, e) >= margin) {
                out.push((x, y));
            }
        }
    }
    out
}

#[test]
fn lighting_flat_is_constant_within_each_face_and_matches_the_cpu() {
    // Closer than the default camera (same direction) so that faces are ~16 pixels wide.
    let mut s = lighting(Shading::Flat, false, SpotModel::Off);
    scene::Overrides { camera: Some(([0.78, 1.06, 2.13], [0.0; 3])), ..Default::default() }.apply(&mut s).unwrap();
    maps(&mut s, false, false);
    let flat = capture("lighting-flat-no-maps", &s, false);
    let mut phong_scene = s.clone();
    phong_scene.lighting.as_mut().unwrap().shading = Shading::Phong;
    let phong = capture("lighting-phong-no-maps", &phong_scene, false);

    let model = object(&s, "model");
    let mesh = &s.meshes[s.objects[model].mesh].mesh;
    let (view_from_object, _) = s.view_from_object(model);
    let clip_from_object = s.camera.clip_from_view(s.aspect()) * view_from_object;
    let l = s.lighting.as_ref().unwrap();
    let (mat, lights, settings) = (l.shading_material::<f64>(), l.shading_lights::<f64>(&s.camera.view_from_world()), l.shading_settings::<f64>(&s.formula));

    let (mut faces, mut pixels, mut phong_varies) = (0, 0, 0);
    for tri in &mesh.indices {
        let p = tri.map(|i| mesh.positions[i as usize]);
        let Some(screen) = p.iter().map(|&v| project(&clip_from_object, v)).collect::<Option<Vec<_>>>() else { continue };
        let inside = interior_pixels([screen[0], screen[1], screen[2]], 1.5);
        let inside: Vec<_> = inside.into_iter().filter(|&(x, y)| flat.mask(x, y).unwrap()[0] == id(model)).collect();
        if inside.len() < 4 {
            continue;
        }
        faces += 1;
        pixels += inside.len();
        let first = flat.pixel(inside[0].0, inside[0].1);
        for &(x, y) in &inside {
            assert_eq!(flat.pixel(x, y), first, "flat face {tri:?}: pixel ({x}, {y}) differs from ({}, {})", inside[0].0, inside[0].1);
        }
        if inside.iter().any(|&(x, y)| phong.pixel(x, y) != phong.pixel(inside[0].0, inside[0].1)) {
            phong_varies += 1;
        }
        // The CPU's lighting equation at the face's centroid, in f64.
        let view = p.map(|v| {
            let q = view_from_object.transform_point3(DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64));
            scene::V3::new(q.x, q.y, q.z)
        });
        let (centroid, normal) = sh::flat_face_inputs(view);
        let c = sh::combine_components(&sh::light_components(centroid, normal, &mat, &lights, &settings), scene::V3::splat(1.0), 1.0);
        let expect = c.to_f64().map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as i32);
        for k in 0..3 {
            assert!((first[k] as i32 - expect[k]).abs() <= 1, "flat face {tri:?} channel {k}: GPU {} vs CPU {} ({first:?} vs {expect:?})", first[k], expect[k]);
        }
    }
    println!("flat: {faces} faces, {pixels} interior pixels checked; phong varies within {phong_varies}");
    assert!(faces > 50 && pixels > 2000, "checked {faces} faces, {pixels} pixels");
    assert!(phong_varies * 2 > faces, "phong varies within only {phong_varies} of {faces} faces");
}

/// Sphere pixels where the specular term alone is visible (ambient and diffuse off, no maps).
fn highlight_pixels(blinn: bool, shininess: f64) -> usize {
    let mut s = lighting(Shading::Phong, blinn, SpotModel::Off);
    maps(&mut s, false, false);
    let m = &mut s.lighting.as_mut().unwrap().material;
    m.ambient = [0.0; 3];
    m.diffuse = [0.0; 3];
    m.shininess = shininess;
    let f = capture(&format!("lighting-specular-only-{}", if blinn { "blinn" } else { "phong" }), &s, false);
    model_pixels(&s, &f).iter().filter(|&&(x, y)| f.pixel(x, y)[..3].iter().any(|&c| c > 8)).count()
}

#[test]
fn lighting_blinn_highlights_are_larger_than_phong_at_the_same_shininess() {
    let (phong, blinn) = (highlight_pixels(false, 100.0), highlight_pixels(true, 100.0));
    assert!(phong > 5, "phong highlight pixels: {phong}");
    assert!(blinn as f64 > 1.5 * phong as f64, "blinn highlight pixels {blinn} vs phong {phong} (want > 1.5×)");
}

#[test]
fn lighting_spotlights_darken_outside_the_cone() {
    let render = |spot: SpotModel| {
        let mut s = lighting(Shading::Phong, false, spot);
        maps(&mut s, false, false);
        let f = capture(&format!("lighting-spot-{}", realtime::plan::spot_name(spot)), &s, false);
        (s, f)
    };
    let (s, off) = render(SpotModel::Off);
    let (_, gl) = render(SpotModel::OpenGl);
    let (_, d3d) = render(SpotModel::Direct3D);
    let model = model_pixels(&s, &off);
    // Outside every cone only emission + mat.ambient · global ambient is left (the spot factor
    // also scales each light's own ambient term): 0.8 · 0.2 → 41.
    let l = s.lighting.as_ref().unwrap();
    let ambient_only = (l.material.ambient[0] * l.global_ambient[0] * 255.0).round() as i32;
    for (name, f) in [("opengl", &gl), ("direct3d", &d3d)] {
        assert!(f.masks == off.masks, "{name}: same coverage as without spotlights");
        let (mut darker, mut outside, mut lit) = (0, 0, 0);
        for &(x, y) in &model {
            let (a, b) = (f.pixel(x, y), off.pixel(x, y));
            for k in 0..3 {
                assert!(a[k] <= b[k].saturating_add(1), "{name}: ({x}, {y}) brighter with spotlights: {a:?} vs {b:?}");
            }
            darker += (sum_rgb(b) - sum_rgb(a) > 30) as usize;
            let flat_ambient = a[..3].iter().all(|&c| (c as i32 - ambient_only).abs() <= 1);
            outside += (flat_ambient && sum_rgb(b) > sum_rgb(a) + 30) as usize;
            lit += (sum_rgb(a) > 3 * ambient_only + 30) as usize;
        }
        println!("{name}: {darker} darker, {outside} at the ambient-only colour, {lit} lit, of {} model pixels", model.len());
        assert!(darker * 5 > model.len(), "{name}: only {darker} of {} model pixels darker", model.len());
        // OpenGL's hard cone leaves much of the model outside; Direct3D's band (20° to 24.4°
        // here) reaches further, but past its outer cone the model is still ambient-only.
        let share = if name == "opengl" { 10 } else { 50 };
        assert!(outside * share > model.len(), "{name}: only {outside} model pixels at the ambient-only colour {ambient_only}");
        assert!(lit > 100, "{name}: only {lit} model pixels lit inside a cone");
    }
    // Direct3D's factor is at least OpenGL's everywhere: 1 inside the cone, where OpenGL's is
    // cos γ^c ≤ 1, and the soft band past the cone, where OpenGL's is 0.
    let stronger = model.iter().filter(|&&(x, y)| sum_rgb(d3d.pixel(x, y)) > sum_rgb(gl.pixel(x, y)) + 3).count();
    let weaker = model.iter().filter(|&&(x, y)| (0..3).any(|k| d3d.pixel(x, y)[k].saturating_add(1) < gl.pixel(x, y)[k])).count();
    assert!(stronger > 50 && weaker == 0, "direct3d vs opengl: {stronger} pixels stronger, {weaker} weaker");
    // The band: pixels OpenGL leaves at the ambient-only colour that Direct3D lights.
    let ambient = |p: [u8; 4]| p[..3].iter().all(|&c| (c as i32 - ambient_only).abs() <= 1);
    let band = model.iter().filter(|&&(x, y)| ambient(gl.pixel(x, y)) && sum_rgb(d3d.pixel(x, y)) > 3 * ambient_only + 6).count();
    assert!(band > 200, "only {band} pixels lit by Direct3D's band outside OpenGL's cone");
}

#[test]
fn lighting_specular_map_masks_highlights() {
    let render = |specular_map: bool| {
        let mut s = lighting(Shading::Phong, false, SpotModel::Off);
        maps(&mut s, true, specular_map);
        s.lighting.as_mut().unwrap().material.shininess = 10.0;
        let f = capture(&format!("lighting-specular-map-{specular_map}"), &s, false);
        (s, f)
    };
    let (s, masked) = render(true);
    let (_, unmasked) = render(false);
    let model = model_pixels(&s, &masked);
    let (mut dimmed, mut kept_bright) = (0, 0);
    for &(x, y) in &model {
        let (a, b) = (masked.pixel(x, y), unmasked.pixel(x, y));
        for k in 0..3 {
            assert!(a[k] <= b[k].saturating_add(1), "({x}, {y}): brighter with the specular map: {a:?} vs {b:?}");
        }
        dimmed += (sum_rgb(b) - sum_rgb(a) > 30) as usize;
        kept_bright += (sum_rgb(b) > 400 && (sum_rgb(b) - sum_rgb(a)).abs() <= 3) as usize;
    }
    assert!(dimmed > 100, "highlight pixels the specular map dims: {dimmed}");
    assert!(kept_bright > 10, "highlight pixels the map's bright bands keep: {kept_bright}");
}

#[test]
fn lighting_alpha_discard_makes_holes_through_the_model() {
    let s = lighting(Shading::Phong, false, SpotModel::Off);
    let holes = capture("lighting-holes", &s, false);
    let mut solid_scene = s.clone();
    maps(&mut solid_scene, false, true);
    let solid = capture("lighting-no-diffuse-map", &solid_scene, false);
    let disc = model_pixels(&s, &solid);
    let through: Vec<_> = disc.iter().filter(|&&(x, y)| holes.mask(x, y).unwrap()[0] == 0).collect();
    assert!(through.len() * 20 > disc.len(), "hole pixels: {} of {} (want > 5%)", through.len(), disc.len());
    // What is behind the model: the frame without it (the sky, drawn last, where nothing is).
    let mut empty_scene = s.clone();
    empty_scene.objects[object(&s, "model")].visible = false;
    let behind = capture("lighting-no-model", &empty_scene, false);
    for &&(x, y) in &through {
        assert_eq!(holes.pixel(x, y), behind.pixel(x, y), "hole at ({x}, {y}) shows what is behind the model");
    }
    // Without the diffuse map nothing is discarded: the model covers its whole disc.
    assert!(model_pixels(&s, &holes).len() + through.len() == disc.len(), "holes and model pixels make up the disc");
}

#[test]
fn lighting_markers_show_their_lights_colours() {
    let s = lighting(Shading::Phong, false, SpotModel::Off);
    let f = capture("lighting-markers", &s, false);
    let l = s.lighting.as_ref().unwrap();
    for name in ["red marker", "green marker", "blue marker"] {
        let i = object(&s, name);
        let light = &l.lights[s.objects[i].light.unwrap()];
        let expect = light.diffuse.map(|c| (c * 255.0).round() as u8);
        let px = pixels_where(&f, |m| m[0] == id(i));
        assert!(px.len() >= 4, "{name}: {} pixels", px.len());
        for &(x, y) in &px {
            assert_eq!(f.pixel(x, y)[..3], expect, "{name} at ({x}, {y})");
        }
    }
}
