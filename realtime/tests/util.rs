//! Shared helpers: one renderer per test binary, scene loading, captures, mask queries.

use std::path::PathBuf;
use std::sync::OnceLock;

use realtime::{CaptureOptions, Frame, Renderer};
use scene::Scene;

/// The renderer every test shares (wgpu's device is Send + Sync).
pub fn renderer() -> &'static Renderer {
    static RENDERER: OnceLock<Renderer> = OnceLock::new();
    RENDERER.get_or_init(|| Renderer::new_headless().unwrap_or_else(|e| panic!("{e}")))
}

/// A bundled scene by file stem (`lighting`, `stencil`).
pub fn bundled(name: &str) -> Scene {
    let path = scene::assets_dir().join("scenes").join(format!("{name}.toml"));
    scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Where tests write the frames they look at.
pub fn out_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/realtime-tests");
    std::fs::create_dir_all(&dir).expect("create target/realtime-tests");
    dir
}

/// Renders `scene` with masks (and HDR if asked) and writes `NAME.png` / `NAME-masks.png`.
pub fn capture(name: &str, scene: &Scene, hdr: bool) -> Frame {
    let frame = renderer().capture(scene, &CaptureOptions { hdr, masks: true, msaa: 1, ..Default::default() }).unwrap_or_else(|e| panic!("{name}: {e}"));
    let dir = out_dir();
    realtime::output::write_color_png(&dir.join(format!("{name}.png")), &frame.color).expect("write png");
    if let Some(m) = &frame.masks {
        // Stretch the ids so the mask is visible in a viewer.
        let mut vis = m.clone();
        for p in vis.rgba.chunks_exact_mut(4) {
            p[0] = p[0].saturating_mul(30);
            p[1] = p[1].saturating_mul(80);
            p[2] = p[2].saturating_mul(30);
            p[3] = 255;
        }
        realtime::output::write_rgba_png(&dir.join(format!("{name}-masks.png")), &vis).expect("write masks");
    }
    frame
}

/// Index of the object named `name`.
pub fn object(scene: &Scene, name: &str) -> usize {
    scene.objects.iter().position(|o| o.name == name).unwrap_or_else(|| panic!("no object {name:?}"))
}

/// Pixel coordinates where `pred(mask)` holds.
pub fn pixels_where(frame: &Frame, pred: impl Fn([u8; 4]) -> bool) -> Vec<(u32, u32)> {
    let m = frame.masks.as_ref().expect("masks captured");
    let mut out = vec![];
    for y in 0..m.height {
        for x in 0..m.width {
            if pred(m.texel(x, y)) {
                out.push((x, y));
            }
        }
    }
    out
}

/// Mask R value of object `i` (its index + 1).
pub fn id(i: usize) -> u8 {
    (i + 1) as u8
}
