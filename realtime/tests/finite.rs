//! No NaN or infinity ever reaches a pixel: the HDR (Rgba16Float, unclamped) readback of every
//! bundled scene in every mode, and of the lighting scene pushed to the edges of its parameters,
//! is finite; and the HDR copy is the same frame as the PNG's.

use realtime::Frame;
use scene::shading::SpotModel;
use scene::{Scene, Shading};

use crate::util::{bundled, capture};

#[track_caller]
fn assert_finite(name: &str, frame: &Frame) {
    let hdr = frame.hdr.as_ref().expect("hdr captured");
    let bad: Vec<_> = hdr.iter().enumerate().filter(|(_, p)| !p.iter().all(|c| c.is_finite())).take(5).collect();
    assert!(bad.is_empty(), "{name}: non-finite HDR pixels (index, value): {bad:?}");
    // Depth where the format can be read back (32-bit float depth): finite and within [0, 1].
    if let Some(depth) = &frame.depth {
        assert_eq!(depth.len(), hdr.len(), "{name}: one depth per pixel");
        let bad: Vec<_> = depth.iter().enumerate().filter(|(_, d)| !(d.is_finite() && (0.0..=1.0).contains(*d))).take(5).collect();
        assert!(bad.is_empty(), "{name}: depth outside [0, 1] or not finite (index, value): {bad:?}");
    }
}

/// Where the HDR value lies within [0, 1] the 8-bit frame holds it, to rounding and f16.
#[track_caller]
fn assert_hdr_matches_png(name: &str, frame: &Frame) {
    let hdr = frame.hdr.as_ref().expect("hdr captured");
    let mut worst = (0.0f32, 0usize);
    for (i, p) in hdr.iter().enumerate() {
        let c = &frame.color.rgba[4 * i..4 * i + 3];
        for k in 0..3 {
            if (0.0..=1.0).contains(&p[k]) {
                let d = (p[k] * 255.0 - c[k] as f32).abs();
                if d > worst.0 {
                    worst = (d, i);
                }
            }
        }
    }
    assert!(worst.0 <= 2.0, "{name}: HDR and PNG differ by {:.2} LSB at pixel {}", worst.0, worst.1);
}

fn small(mut s: Scene) -> Scene {
    s.size = [96, 96];
    s
}

#[test]
fn finite_hdr_in_every_mode_of_the_lighting_scene() {
    for shading in Shading::ALL {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                let mut s = small(bundled("lighting"));
                scene::Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), ..Default::default() }.apply(&mut s).unwrap();
                let name = format!("lighting-{}-{}-{}", shading.name(), if blinn { "blinn" } else { "phong" }, realtime::plan::spot_name(spot));
                let f = capture(&name, &s, true);
                assert_finite(&name, &f);
                assert_hdr_matches_png(&name, &f);
            }
        }
    }
}

#[test]
fn finite_hdr_of_the_stencil_scene() {
    let f = capture("stencil-hdr", &small(bundled("stencil")), true);
    assert_finite("stencil", &f);
    assert_hdr_matches_png("stencil", &f);
}

#[test]
fn finite_hdr_at_the_edges_of_the_lighting_parameters() {
    // Shininess 0 and 10000, spot exponent 0 and 500, openings 0/90/91/180/360, a light at a
    // vertex of the model, a flattened (singular) and a mirrored model, everything at full
    // strength so that sums exceed 1.
    let cases: &[(&str, f64, f64, f64)] =
        &[("s0-e0-o0", 0.0, 0.0, 0.0), ("s10000-e500-o90", 10000.0, 500.0, 90.0), ("s1-e500-o91", 1.0, 500.0, 91.0), ("s0-e1-o180", 0.0, 1.0, 180.0), ("s1000-e0-o360", 1000.0, 0.0, 360.0)];
    for &(name, shininess, exponent, opening) in cases {
        for (scale_name, scale) in [("singular", [1.0, 0.0, 1.0]), ("mirrored", [-1.0, 1.0, 1.0])] {
            for shading in Shading::ALL {
                for spot in [SpotModel::OpenGl, SpotModel::Direct3D] {
                    let mut s = small(bundled("lighting"));
                    scene::Overrides { shading: Some(shading), blinn: Some(spot == SpotModel::OpenGl), spot: Some(spot), ..Default::default() }.apply(&mut s).unwrap();
                    let l = s.lighting.as_mut().unwrap();
                    l.material = scene::LitMaterial { emission: [1.0; 3], ambient: [1.0; 3], diffuse: [1.0; 3], specular: [1.0; 3], shininess };
                    l.global_ambient = [1.0; 3];
                    l.spot_exponent = exponent;
                    l.spot_opening = opening;
                    l.lights[0].position = [0.0, 1.0, 0.0]; // the sphere's north pole vertex
                    let model = crate::util::object(&s, "model");
                    s.objects[model].transform.scale = scale;
                    let label = format!("lighting-edge-{name}-{scale_name}-{}-{}", shading.name(), realtime::plan::spot_name(spot));
                    let f = crate::util::renderer().capture(&s, &realtime::CaptureOptions { hdr: true, masks: false, msaa: 1, ..Default::default() }).unwrap_or_else(|e| panic!("{label}: {e}"));
                    assert_finite(&label, &f);
                }
            }
        }
    }
}

#[test]
fn finite_hdr_of_every_hard_case_in_every_mode() {
    let dir = scene::assets_dir().join("scenes").join("hard");
    let mut paths: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "toml")).collect();
    paths.sort();
    assert!(paths.len() >= 22, "{} hard cases", paths.len());
    let mut frames = 0;
    for p in paths {
        let base = scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
        let lit = scene::Effects::of(&base).lighting.is_some();
        let modes: Vec<Option<(Shading, bool, SpotModel)>> = if lit {
            Shading::ALL
                .into_iter()
                .flat_map(|s| [false, true].into_iter().flat_map(move |b| [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D].map(|m| Some((s, b, m)))))
                .collect()
        } else {
            vec![None]
        };
        for mode in modes {
            let mut s = small(base.clone());
            if let Some((shading, blinn, spot)) = mode {
                scene::Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), ..Default::default() }.apply(&mut s).unwrap();
            }
            let name = format!("{} {mode:?}", s.name);
            let f = crate::util::renderer()
                .capture(&s, &realtime::CaptureOptions { hdr: true, masks: true, msaa: 1, ..Default::default() })
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_finite(&name, &f);
            assert_hdr_matches_png(&name, &f);
            assert!(f.depth.is_some(), "{name}: the depth of a {} frame is read back", f.plan.depth_format);
            frames += 1;
        }
    }
    assert!(frames > 300, "{frames} frames checked");
}
