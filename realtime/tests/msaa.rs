//! MSAA (`CaptureOptions::msaa`): 4 samples change the frame only where a pixel is partly
//! covered, move silhouette pixels towards their true coverage, are recorded in the plan, and
//! leave the masks (drawn in a single-sample frame) as they are; other counts are refused.

use realtime::{CaptureOptions, Error, Frame, COLOR_FORMAT};
use scene::shading::SpotModel;
use scene::{MaterialKind, Scene, Shading};

use crate::util::{bundled, id, object, out_dir, renderer};

const SIZE: [u32; 2] = [256, 256];

/// The lighting scene at `size`, Phong, without maps (no alpha holes: every edge is geometry)
/// and without its sky.
fn sphere_scene(size: [u32; 2]) -> Scene {
    let mut s = bundled("lighting");
    scene::Overrides { shading: Some(Shading::Phong), blinn: Some(false), spot: Some(SpotModel::Off), size: Some(size), ..Default::default() }
        .apply(&mut s)
        .unwrap();
    let m = s.objects[object(&s, "model")].material;
    s.materials[m].kind = MaterialKind::Lit { diffuse_map: None, specular_map: None };
    // On the white clear colour, without the sky: a pixel's colour then says how much of it the
    // sphere covers, and a resolved highlight sample (above 1 before the 8-bit clamp) keeps an
    // edge pixel's HDR average above 1 too.
    s.sky = None;
    s
}

/// The sphere in one plain colour on the white background, markers hidden: a pixel's colour
/// says how much of it the sphere covers.
fn plain_sphere(size: [u32; 2]) -> Scene {
    let mut s = sphere_scene(size);
    let m = s.objects[object(&s, "model")].material;
    s.materials[m].kind = MaterialKind::Unlit { color: [0.2, 0.4, 0.8, 1.0], texture: None };
    for name in ["red marker", "green marker", "blue marker"] {
        let i = object(&s, name);
        s.objects[i].visible = false;
    }
    s
}

fn capture(name: &str, scene: &Scene, options: CaptureOptions) -> Frame {
    let f = renderer().capture(scene, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
    realtime::output::write_color_png(&out_dir().join(format!("{name}.png")), &f.color).expect("write png");
    f
}

fn msaa(samples: u32, masks: bool) -> CaptureOptions {
    CaptureOptions { hdr: false, masks, msaa: samples, ..Default::default() }
}

#[test]
fn msaa_matches_single_sample_inside_the_sphere() {
    let s = sphere_scene(SIZE);
    let one = capture("msaa-sphere-1", &s, msaa(1, true));
    let four = capture("msaa-sphere-4", &s, msaa(4, false));
    let model = id(object(&s, "model"));
    let m = one.masks.as_ref().unwrap();
    // Interior: the pixel and every pixel within 2 of it are the model's, so all four samples of
    // each are covered by the sphere and the fragment is shaded at the pixel centre, as with 1.
    let interior = |x: u32, y: u32| {
        (x >= 2 && y >= 2 && x + 2 < SIZE[0] && y + 2 < SIZE[1])
            && (y - 2..=y + 2).all(|v| (x - 2..=x + 2).all(|u| m.texel(u, v)[0] == model))
    };
    let (mut checked, mut max_diff, mut over) = (0, 0, vec![]);
    for y in 0..SIZE[1] {
        for x in 0..SIZE[0] {
            if !interior(x, y) {
                continue;
            }
            checked += 1;
            let (a, b) = (one.pixel(x, y), four.pixel(x, y));
            let d = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).max().unwrap();
            max_diff = max_diff.max(d);
            if d > 1 {
                over.push(((x, y), a, b));
            }
        }
    }
    println!("msaa interior: {checked} pixels, max |Δ| {max_diff}/255");
    assert!(checked > 2000, "interior pixels checked: {checked}");
    assert!(over.is_empty(), "{} interior pixels differ by more than 1/255 between msaa 1 and 4, e.g. {:?}", over.len(), &over[..over.len().min(5)]);
}

/// Coverage of the plain sphere per pixel, from the red channel: 0 background, 1 sphere.
fn coverage(f: &Frame) -> Vec<f64> {
    let (bg, obj) = (255.0, (0.2f64 * 255.0).round());
    f.color.rgba.chunks_exact(4).map(|p| (bg - p[0] as f64) / (bg - obj)).collect()
}

/// Pixels strictly between the sphere's colour and the background's in every channel.
fn intermediate(f: &Frame) -> usize {
    let (bg, obj) = ([255u8; 3], [0.2, 0.4, 0.8].map(|c: f64| (c * 255.0).round() as u8));
    f.color
        .rgba
        .chunks_exact(4)
        .filter(|p| (0..3).all(|k| p[k] > bg[k].min(obj[k]) && p[k] < bg[k].max(obj[k])))
        .count()
}

#[test]
fn msaa_blends_the_silhouette_towards_its_coverage() {
    let one = capture("msaa-plain-1", &plain_sphere(SIZE), msaa(1, false));
    let four = capture("msaa-plain-4", &plain_sphere(SIZE), msaa(4, false));
    // The true coverage, near enough: the same frame at 4× the size (16 samples per pixel on a
    // regular grid), box-filtered down.
    let big = capture("msaa-plain-1-x4", &plain_sphere([SIZE[0] * 4, SIZE[1] * 4]), msaa(1, false));
    let big_cov = coverage(&big);
    let truth: Vec<f64> = (0..SIZE[1] as usize)
        .flat_map(|y| (0..SIZE[0] as usize).map(move |x| (y, x)))
        .map(|(y, x)| {
            let w = SIZE[0] as usize * 4;
            (0..4).flat_map(|j| (0..4).map(move |i| (j, i))).map(|(j, i)| big_cov[(4 * y + j) * w + 4 * x + i]).sum::<f64>() / 16.0
        })
        .collect();

    let (n1, n4) = (intermediate(&one), intermediate(&four));
    println!("pixels between sphere and background: msaa 1 {n1}, msaa 4 {n4}");
    assert_eq!(n1, 0, "msaa 1 has only sphere and background colours");
    assert!(n4 > 100, "msaa 4 pixels between sphere and background: {n4} (want > 100: the silhouette)");

    // Along the silhouette (where the true coverage is partial), msaa 4 is closer to it.
    let (c1, c4) = (coverage(&one), coverage(&four));
    let edge: Vec<usize> = (0..truth.len()).filter(|&i| truth[i] > 0.05 && truth[i] < 0.95).collect();
    let err = |c: &[f64]| edge.iter().map(|&i| (c[i] - truth[i]).abs()).sum::<f64>() / edge.len() as f64;
    let (e1, e4) = (err(&c1), err(&c4));
    println!("silhouette: {} pixels, mean |coverage − truth| msaa 1 {e1:.3}, msaa 4 {e4:.3}", edge.len());
    assert!(edge.len() > 100, "silhouette pixels: {}", edge.len());
    assert!(e4 < 0.6 * e1, "mean coverage error along the silhouette: msaa 4 {e4:.3} vs msaa 1 {e1:.3} (want < 0.6×)");
    // Smoother: the steps between neighbouring pixels along the edge are smaller.
    let rough = |c: &[f64]| {
        let w = SIZE[0] as usize;
        edge.iter().filter(|&&i| i % w + 1 < w).map(|&i| (c[i + 1] - c[i]).powi(2) + c.get(i + w).map_or(0.0, |v| (v - c[i]).powi(2))).sum::<f64>()
    };
    let (r1, r4) = (rough(&c1), rough(&c4));
    println!("silhouette roughness (sum of squared neighbour steps): msaa 1 {r1:.1}, msaa 4 {r4:.1}");
    assert!(r4 < r1, "msaa 4 edge roughness {r4:.1} vs msaa 1 {r1:.1}");
}

#[test]
fn msaa_plan_records_the_sample_count() {
    let s = sphere_scene([64, 64]);
    let one = capture("msaa-plan-1", &s, msaa(1, false));
    let four = capture("msaa-plan-4", &s, msaa(4, false));
    assert_eq!(one.plan.samples, 1);
    assert_eq!(four.plan.samples, 4);
    assert_eq!(one.plan, renderer().plan(&s, COLOR_FORMAT, false));
    assert_eq!(four.plan, renderer().plan_with_samples(&s, COLOR_FORMAT, false, 4));
    for d in four.plan.draws() {
        assert_eq!(d.key.samples, 4, "{}", d.label);
        assert!(d.pipeline.ends_with(" msaa4"), "pipeline label {:?} names the sample count", d.pipeline);
    }
    for d in one.plan.draws() {
        assert!(!d.pipeline.contains("msaa"), "{}", d.pipeline);
    }
    // The sample count is part of the pipeline's key: the two frames use different pipelines.
    let keys = |f: &Frame| f.plan.draws().map(|d| d.key).collect::<Vec<_>>();
    assert!(keys(&one).iter().all(|k| !keys(&four).contains(k)));
    assert!(four.plan.to_string().contains("msaa: 4 samples per pixel"), "{}", four.plan);
    assert_eq!(serde_json::to_value(&four.plan).unwrap()["samples"], 4);
}

#[test]
fn msaa_refuses_unsupported_sample_counts() {
    let s = sphere_scene([32, 32]);
    assert_eq!(renderer().sample_counts(), [1, 4]);
    for n in [0, 2, 3, 8] {
        match renderer().capture(&s, &msaa(n, false)) {
            Err(Error::UnsupportedSamples { samples, supported, .. }) => {
                assert_eq!((samples, supported), (n, vec![1, 4]));
            }
            other => panic!("msaa {n}: {:?}", other.map(|f| f.plan.samples)),
        }
    }
    let e = renderer().capture(&s, &msaa(3, false)).unwrap_err().to_string();
    assert!(e.contains("3 samples per pixel") && e.contains("[1, 4]"), "{e}");
}

#[test]
fn msaa_masks_come_from_a_single_sample_frame() {
    // The stencil scene runs every kind of pipeline (textures, glass blending, halo stencil).
    for name in ["lighting", "stencil"] {
        let mut s = bundled(name);
        s.size = SIZE;
        let one = capture(&format!("msaa-masks-{name}-1"), &s, msaa(1, true));
        let four = capture(&format!("msaa-masks-{name}-4"), &s, msaa(4, true));
        assert!(four.masks.is_some() && four.masks == one.masks, "{name}: msaa 4 masks equal msaa 1 masks");
        assert!(four.timings.masks_ms.is_some() && one.timings.masks_ms.is_none(), "{name}: {:?} / {:?}", four.timings, one.timings);
        assert!(!four.plan.masks, "{name}: the multisampled frame has no mask target");
        let differ = one.color.rgba.chunks_exact(4).zip(four.color.rgba.chunks_exact(4)).filter(|(a, b)| a != b).count();
        println!("{name}: msaa 4 changes {differ} of {} pixels", SIZE[0] * SIZE[1]);
        assert!(differ > 0, "{name}: msaa 4 changes some pixels");
    }
}

#[test]
fn msaa_hdr_copy_is_resolved_too() {
    let s = sphere_scene([64, 64]);
    let f = renderer().capture(&s, &CaptureOptions { hdr: true, masks: false, msaa: 4, ..Default::default() }).unwrap();
    let hdr = f.hdr.as_ref().unwrap();
    for (i, (h, p)) in hdr.iter().zip(f.color.rgba.chunks_exact(4)).enumerate() {
        for k in 0..3 {
            assert!(h[k].is_finite(), "pixel {i}: {h:?}");
            if (0.0..=1.0).contains(&h[k]) {
                assert!((h[k] * 255.0 - p[k] as f32).abs() <= 2.0, "pixel {i} channel {k}: hdr {} vs png {}", h[k], p[k]);
            }
        }
    }
}

#[test]
fn msaa_encode_refuses_a_mask_target_and_a_missing_resolve() {
    let s = sphere_scene([32, 32]);
    let r = renderer();
    let prepared = r.prepare(&s).unwrap();
    let four = realtime::Offscreen::for_scene_multisampled(r, &s, COLOR_FORMAT, 4).unwrap();
    let one = realtime::Offscreen::for_scene(r, &s, COLOR_FORMAT, true).unwrap();
    let mut with_masks = four.views();
    with_masks.masks = one.views().masks;
    let mut no_resolve = four.views();
    no_resolve.resolve = None;
    for (what, views) in [("a mask target", with_masks), ("no resolve target", no_resolve)] {
        let mut encoder = r.device().create_command_encoder(&Default::default());
        match r.encode(&mut encoder, &prepared, &s, &views) {
            Err(Error::Mismatch(m)) => println!("{what}: {m}"),
            other => panic!("{what}: {:?}", other.map(|p| p.samples)),
        }
    }
    assert!(matches!(realtime::Offscreen::for_scene_multisampled(r, &s, COLOR_FORMAT, 3), Err(Error::UnsupportedSamples { samples: 3, .. })));
}
