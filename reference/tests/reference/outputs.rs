//! Outputs on request (`Settings::outputs`): a frame computes the colour always and the HDR
//! track, the layers and the mask target only when asked; what it computes does not depend on
//! what else it was asked for, and what it was not asked for is empty and refuses to be written.

use reference::{render, render_reusing, Frame, Outputs, Settings};

use crate::util::{bundled, temp_dir};

/// Every subset of the three optional outputs.
fn subsets() -> Vec<Outputs> {
    (0..8).map(|k| Outputs { hdr: k & 1 != 0, layers: k & 2 != 0, masks: k & 4 != 0 }).collect()
}

fn small(name: &str) -> scene::Scene {
    let mut s = bundled(name);
    s.size = [96, 64];
    s
}

/// `f` holds exactly the outputs `o` asks for, each equal to the same buffer of `full`.
fn assert_holds(f: &Frame, full: &Frame, o: Outputs, what: &str) {
    assert_eq!(f.outputs, o, "{what}: recorded outputs");
    assert_eq!(f.stats.settings.outputs, o, "{what}: stats outputs");
    assert_eq!(f.color, full.color, "{what}: colour");
    let bits = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&f.hdr64), if o.hdr { bits(&full.hdr64) } else { vec![] }, "{what}: hdr64");
    let layers = |f: &Frame| (f.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(), f.normal.clone(), f.object_id.clone(), f.halo_masks.clone());
    let none = (vec![], vec![], vec![], vec![]);
    assert_eq!(layers(f), if o.layers { layers(full) } else { none }, "{what}: layers");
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
        for spp in [1, 2] {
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
fn outputs_change_between_reused_frames() {
    let scene = small("stencil");
    let full = render(&scene, &Settings::default()).unwrap();
    // From everything to the colour alone and back: nothing stale survives either way.
    let mut frame = render(&scene, &Settings::default()).unwrap();
    for o in [Outputs::COLOR, Outputs::ALL, Outputs::COLOR_AND_MASKS, Outputs { hdr: true, layers: true, masks: false }, Outputs::ALL] {
        frame = render_reusing(&scene, &Settings { outputs: o, ..Default::default() }, frame).unwrap();
        assert_holds(&frame, &full, o, &format!("reused {o:?}"));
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
    let hdr = render(&small("stencil"), &Settings { outputs: Outputs { hdr: true, layers: false, masks: false }, ..Default::default() }).unwrap();
    hdr.write_exr(&dir.join("h.exr")).unwrap();
    let e = hdr.write_layers(&dir.join("l.exr")).expect_err("layers").to_string();
    assert!(e.contains("Settings::outputs.layers"), "{e}");
}
