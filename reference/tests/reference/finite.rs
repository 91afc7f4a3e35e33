//! No NaN or infinity in any output of any bundled scene in any mode.

use reference::{Precision, Settings};

use crate::util::bundled;

fn assert_finite(frame: &reference::Frame, what: &str) {
    assert!(frame.hdr().iter().flatten().all(|v| v.is_finite()), "{what}: non-finite HDR colour");
    assert!(frame.hdr64.iter().flatten().all(|v| v.is_finite()), "{what}: non-finite HDR colour (f64)");
    assert!(frame.depth.iter().all(|v| v.is_finite() && *v >= 0.0), "{what}: non-finite or negative depth");
    assert!(frame.normal.iter().flatten().all(|v| v.is_finite()), "{what}: non-finite normal");
    for n in &frame.normal {
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!(l == 0.0 || (l - 1.0).abs() < 1e-5, "{what}: normal {n:?} is neither unit nor zero");
    }
}

#[test]
fn finite_outputs_lighting_every_mode() {
    for shading in scene::Shading::ALL {
        for blinn in [false, true] {
            for spot in [scene::SpotModel::Off, scene::SpotModel::OpenGl, scene::SpotModel::Direct3D] {
                let mut scene = bundled("lighting");
                scene.size = [128, 128];
                let l = scene.lighting.as_mut().unwrap();
                (l.shading, l.blinn, l.spot) = (shading, blinn, spot);
                let frame = crate::util::render(&scene);
                assert_finite(&frame, &format!("lighting {shading:?} blinn {blinn} spot {spot:?}"));
            }
        }
    }
}

#[test]
fn finite_outputs_stencil_and_other_settings() {
    let mut stencil = bundled("stencil");
    stencil.size = [128, 128];
    assert_finite(&crate::util::render(&stencil), "stencil");
    let mut lighting = bundled("lighting");
    lighting.size = [64, 64];
    for (scene, name) in [(&stencil, "stencil"), (&lighting, "lighting")] {
        for settings in [
            Settings { precision: Precision::F32, ..Default::default() },
            Settings { spp: 2, ..Default::default() },
            Settings { spp: 3, threads: Some(1), ..Default::default() },
        ] {
            let frame = reference::render(scene, &settings).unwrap();
            assert_finite(&frame, &format!("{name} {settings:?}"));
        }
    }
}

#[test]
fn supersampling_keeps_masks_from_the_pixel_centre() {
    let mut scene = bundled("stencil");
    scene.size = [64, 64];
    let one = crate::util::render(&scene);
    for spp in [2, 3] {
        let many = reference::render(&scene, &Settings { spp, ..Default::default() }).unwrap();
        assert_eq!(many.masks, one.masks, "spp {spp}: masks come from the centre sample");
        assert_eq!(many.object_id, one.object_id);
        assert_eq!(many.depth, one.depth);
        assert_eq!(many.stats.rays.primary, 64 * 64 * (spp as u64 * spp as u64 + (spp as u64 + 1) % 2));
    }
}

#[test]
fn threads_give_the_same_frame() {
    let mut scene = bundled("lighting");
    scene.size = [64, 48];
    let a = reference::render(&scene, &Settings { threads: Some(1), ..Default::default() }).unwrap();
    let b = reference::render(&scene, &Settings { threads: Some(2), ..Default::default() }).unwrap();
    assert_eq!(a.hdr64, b.hdr64);
    assert_eq!(a.stats.rays, b.stats.rays);
    assert_eq!((a.stats.settings.threads, b.stats.settings.threads), (1, 2));
}

#[test]
fn reused_buffers_give_the_same_frame_as_fresh_ones() {
    let mut stencil = bundled("stencil");
    stencil.size = [64, 48];
    let mut lighting = bundled("lighting");
    lighting.size = [64, 48];
    let settings = Settings::default();
    let fresh = reference::render(&stencil, &settings).unwrap();
    // The buffers of another scene's frame, full of other values, are overwritten everywhere.
    let previous = reference::render(&lighting, &settings).unwrap();
    assert_ne!(previous.color, fresh.color);
    let reused = reference::render_reusing(&stencil, &settings, previous).unwrap();
    assert_eq!(reused.color, fresh.color);
    assert_eq!(reused.masks, fresh.masks);
    assert_eq!((&reused.hdr64, &reused.depth), (&fresh.hdr64, &fresh.depth));
    assert_eq!((&reused.normal, &reused.object_id, &reused.halo_masks), (&fresh.normal, &fresh.object_id, &fresh.halo_masks));
    // A frame of another size is not reused, and still gives the right frame.
    let mut small = stencil.clone();
    small.size = [32, 16];
    let other = reference::render_reusing(&small, &settings, reused).unwrap();
    assert_eq!(other.color, reference::render(&small, &settings).unwrap().color);
}

#[test]
fn finite_outputs_hard_scenes() {
    let dir = scene::assets_dir().join("scenes").join("hard");
    let Ok(entries) = std::fs::read_dir(&dir) else { return };
    let mut files: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
    files.sort();
    for path in files {
        let mut scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scene.size = [48, 48];
        let frame = crate::util::render(&scene);
        assert_finite(&frame, &path.display().to_string());
    }
}
