//! Debug views across both renderers: every view of every bundled scene within the gate, and
//! the stencil view's bits where the stencil semantics put them.

use std::path::PathBuf;

use compare::report::backends::{Realtime, Reference};
use compare::report::gate::Thresholds;
use compare::report::{run, CaseSet, ReportOptions, Status};
use scene::{Effects, View};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-views-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn every_debug_view_of_the_bundled_scenes_agrees_within_the_gate() {
    let thresholds = Thresholds::load(&scene::assets_dir().join("../compare/thresholds.toml")).unwrap();
    let out = temp_dir("gate");
    let mut progress = |_: usize, _: usize, _: &str| {};
    let mut opts = ReportOptions {
        scenes: scene::bundled_scenes(),
        out: &out,
        size: None,
        thresholds: Some(&thresholds),
        progress: &mut progress,
        cases: CaseSet::Views,
    };
    let mut realtime = Realtime::new().unwrap();
    let mut reference = Reference { settings: reference::Settings::default(), exact_lod: false };
    let report = run(&mut opts, &mut realtime, &mut reference).unwrap();
    // Every view but the colour appears for the lit scene, the geometric ones for the unlit one.
    let views: std::collections::HashSet<View> = report.cases.iter().filter(|c| c.case.scene == "lighting").map(|c| c.case.view).collect();
    assert_eq!(views.len(), View::ALL.len() - 1);
    let mut problems = vec![];
    for c in &report.cases {
        if c.case.view.is_exact() {
            assert!(c.bounds.differing.is_some(), "{}: an exact view is gated on differing pixels", c.case.id());
        }
        match c.status {
            Status::Pass => {}
            _ => problems.push(format!("{}: {:?} {:?} {:?}", c.case.id(), c.status, c.error, c.failures.iter().map(|f| &f.message).collect::<Vec<_>>())),
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
    std::fs::remove_dir_all(&out).ok();
}

/// The stencil bits of each pixel of a stencil-view frame whose halos use bits `0..n`: the
/// subset of bits whose colour sum is the pixel's (unique for the bundled scene's three bits,
/// red, green and blue).
fn decode_bits(img: &scene::Image, n: u32) -> Vec<u8> {
    let table: Vec<(u8, [u8; 3])> =
        (0..1u16 << n).map(|b| (b as u8, scene::view::stencil_color(b as u8).map(reference::film::quantize))).collect();
    img.rgba
        .chunks_exact(4)
        .map(|p| {
            let matches: Vec<u8> = table.iter().filter(|(_, c)| c[..] == p[..3]).map(|(b, _)| *b).collect();
            assert_eq!(matches.len(), 1, "pixel {p:?} is not one stencil value of {n} bits");
            matches[0]
        })
        .collect()
}

#[test]
fn stencil_view_shows_each_halo_bit_over_its_silhouette_and_nowhere_else() {
    let mut scene = scene::load(&scene::assets_dir().join("scenes/stencil.toml")).unwrap();
    scene.size = [400, 400];
    let renderer = realtime::Renderer::new_headless().unwrap();
    let effects = Effects::of(&scene);
    let n = effects.halos.len() as u32;
    assert!(n >= 2, "the stencil scene has an ally and enemies");

    let rt = renderer.capture(&scene, &realtime::CaptureOptions { masks: true, view: View::Stencil, ..Default::default() }).unwrap();
    let rt_bits = decode_bits(&rt.color, n);
    let masks = rt.masks.unwrap();
    let rf = reference::render(&scene, &reference::Settings { view: View::Stencil, ..Default::default() }).unwrap();
    assert_eq!(decode_bits(&rf.color, n), rt_bits, "both renderers' stencil views");

    for h in &effects.halos {
        let id = h.object as u8 + 1;
        // The object's silhouette alone: everything else hidden.
        let mut alone = scene.clone();
        for (i, o) in alone.objects.iter_mut().enumerate() {
            o.visible = i == h.object;
        }
        let solo = renderer.capture(&alone, &realtime::CaptureOptions { masks: true, ..Default::default() }).unwrap().masks.unwrap();
        let silhouette: Vec<bool> = solo.rgba.chunks_exact(4).map(|p| p[0] == id).collect();
        let visible: Vec<bool> = masks.rgba.chunks_exact(4).map(|p| p[0] == id).collect();
        // Ally: the whole silhouette, hidden or not; enemy: where it is the nearest surface.
        let expected = if h.ally { &silhouette } else { &visible };
        let hidden = silhouette.iter().zip(&visible).filter(|(s, v)| **s && !**v).count();
        let name = &scene.objects[h.object].name;
        assert!(expected.iter().any(|&e| e), "{name} is on screen");
        let wrong: Vec<usize> = (0..expected.len()).filter(|&i| ((rt_bits[i] >> h.bit) & 1 == 1) != expected[i]).collect();
        assert!(wrong.is_empty(), "{name} (bit {}): {} pixels where the bit and the silhouette disagree, first {:?}", h.bit, wrong.len(), wrong.first().map(|i| (i % 400, i / 400)));
        if h.ally {
            assert!(hidden > 0, "the ally is partly hidden, so its bit shows through the rock");
        }
    }
}

/// The bundled scenes' view cases run in the scene's own mode (Phong): Gouraud and Flat draw
/// their views through other entry points and the Flat compute pass, checked here.
#[test]
fn gouraud_and_flat_views_agree_with_the_reference() {
    use compare::measure::frame::Frame;
    let thresholds = Thresholds::load(&scene::assets_dir().join("../compare/thresholds.toml")).unwrap();
    let bound = thresholds.bounds("lighting", "lighting/view").flip_mean.expect("a FLIP bound");
    let renderer = realtime::Renderer::new_headless().unwrap();
    let mut checked = 0;
    for shading in [scene::Shading::Gouraud, scene::Shading::Flat] {
        for (view, spot) in [(View::Normals, None), (View::Diffuse, None), (View::Specular, None), (View::Spot(0), Some(scene::SpotModel::OpenGl))] {
            let mut s = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).unwrap();
            s.size = [400, 400];
            let l = s.lighting.as_mut().unwrap();
            l.shading = shading;
            if let Some(spot) = spot {
                l.spot = spot;
            }
            let rt = renderer.capture(&s, &realtime::CaptureOptions { view, ..Default::default() }).unwrap();
            let rf = reference::render(&s, &reference::Settings { view, ..Default::default() }).unwrap();
            let (a, b) = (Frame::from_image(&rt.color), Frame::from_image(&rf.color));
            let flip = compare::measure::flip::flip_map(&a, &b).stats(None).mean;
            assert!(flip <= bound, "{} {view}: FLIP mean {flip} over {bound}", shading.name());
            // The view shows something: not the all-black frame of a view that writes nothing.
            assert!(rt.color.rgba.chunks_exact(4).any(|p| p[..3] != [0, 0, 0]), "{} {view} is black", shading.name());
            checked += 1;
        }
    }
    assert_eq!(checked, 8);
}
