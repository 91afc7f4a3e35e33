//! Outputs on request (`Settings::outputs`): a frame computes the colour always and the HDR
//! track, the layers and the mask target only when asked; what it computes does not depend on
//! what else it was asked for, and what it was not asked for is empty and refuses to be written.

use reference::{render, render_reusing, Frame, Outputs, Settings};
use scene::View;

use crate::util::{bundled, temp_dir};

/// Every subset of the three optional outputs.
fn subsets() -> Vec<Outputs> {
    (0..16).map(|k| Outputs { hdr: k & 1 != 0, layers: k & 2 != 0, masks: k & 4 != 0, specular: k & 8 != 0 }).collect()
}

/// A bundled scene at a size that is not a multiple of the 4×4 packet either way (the last
/// packet of every band and the last band are partial).
fn small(name: &str) -> scene::Scene {
    let mut s = bundled(name);
    s.size = [37, 23];
    s
}

/// `f` holds exactly the outputs `o` asks for, each equal to the same buffer of `full`.
fn assert_holds(f: &Frame, full: &Frame, o: Outputs, what: &str) {
    assert_eq!(f.outputs, o, "{what}: recorded outputs");
    assert_eq!(f.stats.settings.outputs, o, "{what}: stats outputs");
    assert_eq!(f.color, full.color, "{what}: colour");
    // Every pixel written (a written pixel's alpha is 255, in the colour and in the masks).
    assert!(f.color.rgba.chunks_exact(4).all(|p| p[3] == 255), "{what}: a colour pixel not written");
    assert!(f.masks.rgba.chunks_exact(4).all(|p| p[3] == 255), "{what}: a mask pixel not written");
    let bits = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&f.hdr64), if o.hdr { bits(&full.hdr64) } else { vec![] }, "{what}: hdr64");
    let layers = |f: &Frame| (f.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(), f.normal.clone(), f.object_id.clone(), f.halo_masks.clone());
    let none = (vec![], vec![], vec![], vec![]);
    assert_eq!(layers(f), if o.layers { layers(full) } else { none }, "{what}: layers");
    assert_eq!(f.specular, if o.specular { full.specular.clone() } else { vec![] }, "{what}: specular");
    if o.masks {
        assert_eq!(f.masks, full.masks, "{what}: masks");
    } else {
        assert!(f.masks.rgba.is_empty() && f.masks.width == 0, "{what}: masks not asked for but present");
    }
}

#[test]
fn outputs_each_subset_computes_the_same_buffers_and_leaves_the_rest_empty() {
    for name in ["stencil", "lighting"] {
        let scene = small(name);
        // 3: the centre sample is one of the grid's; 2: it is traced apart.
        for spp in [1, 2, 3] {
            let full = render(&scene, &Settings { spp, ..Default::default() }).unwrap();
            assert_eq!(full.outputs, Outputs::ALL);
            assert!(!full.halo_masks.is_empty() || name == "lighting", "the stencil scene has halos");
            for o in subsets() {
                let f = render(&scene, &Settings { spp, outputs: o, ..Default::default() }).unwrap();
                assert_holds(&f, &full, o, &format!("{name} spp {spp} {o:?}"));
            }
        }
    }
}

#[test]
fn outputs_change_between_reused_frames_of_other_scenes() {
    // Two scenes of one size, alternating, so that a buffer left unwritten anywhere (an edge
    // packet, a band) would still hold the other scene's values.
    let scenes = [small("stencil"), small("lighting")];
    let full = scenes.each_ref().map(|s| render(s, &Settings::default()).unwrap());
    assert_ne!(full[0].color, full[1].color);
    assert_ne!(full[0].masks, full[1].masks);
    let mut frame = render(&scenes[1], &Settings::default()).unwrap();
    let steps = [Outputs::COLOR, Outputs::ALL, Outputs::ALL, Outputs::COLOR_AND_MASKS, Outputs { hdr: true, layers: true, masks: false, specular: false }, Outputs::ALL];
    for (k, o) in steps.into_iter().enumerate() {
        let i = k % 2;
        poison(&mut frame);
        frame = render_reusing(&scenes[i], &Settings { outputs: o, ..Default::default() }, frame).unwrap();
        assert_holds(&frame, &full[i], o, &format!("step {k}: {} {o:?}", scenes[i].name));
    }
}

/// Fills every reusable buffer of `f` with values no frame produces (so a pixel left unwritten
/// by the next frame into these buffers shows).
fn poison(f: &mut Frame) {
    f.color.rgba.fill(0xab);
    f.masks.rgba.fill(0xcd);
    f.hdr64.fill([f64::NAN; 3]);
    f.depth.fill(-1.0);
    f.normal.fill([7.0; 3]);
    f.object_id.fill(u32::MAX);
}

#[test]
fn outputs_do_not_change_debug_views() {
    // The normals view needs the normal and the depth view the depth range: both must be there
    // whether or not the layers are computed.
    // Each scene with the views that show something of it (the stencil scene is unlit; the
    // lighting scene has no halos).
    for (name, lit_or_halo) in [("stencil", View::Stencil), ("lighting", View::Diffuse)] {
        let scene = small(name);
        for view in [View::Normals, View::Depth, View::Ids, lit_or_halo] {
            let all = render(&scene, &Settings { view, ..Default::default() }).unwrap();
            let color = render(&scene, &Settings { view, outputs: Outputs::COLOR, ..Default::default() }).unwrap();
            assert_eq!(color.color, all.color, "{name}: {view} view");
            assert!(all.color.rgba.chunks_exact(4).any(|p| p[..3] != [0, 0, 0]), "{name}: {view} view is black");
        }
    }
}

#[test]
fn outputs_not_computed_refuse_to_be_written() {
    let dir = temp_dir("outputs");
    let f = render(&small("stencil"), &Settings { outputs: Outputs::COLOR, ..Default::default() }).unwrap();
    f.write_png(&dir.join("f.png")).unwrap();
    for (file, field, result) in [
        ("f.exr", "hdr", f.write_exr(&dir.join("f.exr"))),
        ("l.exr", "hdr", f.write_layers(&dir.join("l.exr"))),
        ("m.png", "masks", f.write_masks(&dir.join("m.png"))),
    ] {
        let e = result.expect_err(file).to_string();
        assert!(e.contains(file) && e.contains(&format!("Settings::outputs.{field}")), "{file}: {e}");
        assert!(!dir.join(file).exists(), "{file} created anyway");
    }
    // The HDR track alone is enough for the EXR, not for the layers.
    let hdr = render(&small("stencil"), &Settings { outputs: Outputs { hdr: true, layers: false, masks: false, specular: false }, ..Default::default() }).unwrap();
    hdr.write_exr(&dir.join("h.exr")).unwrap();
    let e = hdr.write_layers(&dir.join("l.exr")).expect_err("layers").to_string();
    assert!(e.contains("Settings::outputs.layers"), "{e}");
    // A frame whose buffers were changed after the render is judged by what it holds.
    let mut cut = render(&small("stencil"), &Settings::default()).unwrap();
    cut.hdr64.pop();
    cut.normal.clear();
    cut.masks.rgba.truncate(8);
    assert!(cut.write_exr(&dir.join("c.exr")).is_err() && cut.write_layers(&dir.join("c-l.exr")).is_err());
    assert!(cut.write_masks(&dir.join("c-m.png")).is_err());
}

#[test]
fn the_specular_output_is_the_specular_views_brightest_channel() {
    // What compare's highlights region reads: per pixel, what the `specular` debug view shows
    // there (the depth owner's specular term × specular map), its brightest channel; 0 off the
    // lit surfaces. Lighting in each shading model (a spot, Blinn), the stencil scene (no light).
    for shading in scene::Shading::ALL {
        let mut s = small("lighting");
        s.size = [64, 48];
        let l = s.lighting.as_mut().unwrap();
        (l.shading, l.blinn, l.spot) = (shading, true, scene::SpotModel::Direct3D);
        let f = render(&s, &Settings { outputs: Outputs::COMPARE, ..Default::default() }).unwrap();
        let view = render(&s, &Settings { view: scene::View::Specular, outputs: Outputs::COLOR, ..Default::default() }).unwrap();
        let brightest: Vec<u8> = view.color.rgba.chunks_exact(4).map(|p| p[0].max(p[1]).max(p[2])).collect();
        assert_eq!(f.specular, brightest, "{shading:?}");
        assert!(f.specular.iter().any(|&v| v > 25), "{shading:?}: some highlight");
    }
    let f = render(&small("stencil"), &Settings { outputs: Outputs::COMPARE, ..Default::default() }).unwrap();
    assert!(f.specular.iter().all(|&v| v == 0), "nothing is lit in the stencil scene");
}
