//! `compare view`: the viewer with the reference panel, in a real window under Xvfb, driven by
//! a script. Without `xvfb-run`, or when it cannot start, the test prints `SKIPPED: …` and
//! passes — unless `VERITY_REQUIRE_DISPLAY` is set (CI's `.ci/run` sets it): then it fails.

use std::path::{Path, PathBuf};
use std::process::Command;

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-compare-view-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn compare_view_script_shows_the_error_map_that_compare_images_computes() {
    if !Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success()) {
        realtime::viewer::skip_without_display("xvfb-run is not installed (Debian: apt-get install xvfb); the viewer needs a display");
        return;
    }
    let d = temp("error-map");
    // The normals view of the lighting scene: wait for the reference, then R three times
    // (reference, FLIP, error) and a shot of the frame as shown.
    let script = "\
set frame.view normals
wait 1
idle
key R
key R
screenshot-frame flip.png
key R
screenshot-frame error.png
set reference.export pair
wait 1
quit
";
    std::fs::write(d.join("script.txt"), script).unwrap();
    let scene = scene::assets_dir().join("scenes/lighting.toml");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24", env!("CARGO_BIN_EXE_compare"), "view"])
        .arg(&scene)
        .args(["--script", "script.txt"])
        .current_dir(&d)
        .output()
        .expect("run xvfb-run");
    let err = text(&out.stderr);
    if !out.status.success() && (err.contains("Xvfb failed to start") || err.contains("xvfb-run: error")) {
        realtime::viewer::skip_without_display(&format!("Xvfb did not start: {err}"));
        return;
    }
    assert!(out.status.success(), "compare view exited {:?}\nstderr:\n{err}", out.status.code());

    // The pair the panel compared is the normals view of this scene at the window's size: the
    // reference's half is what `reference render` writes for it.
    let pair = d.join("pair");
    let shown = rgb(&d.join("error.png"));
    let (w, h) = shown.dimensions();
    let headless = d.join("reference-headless.png");
    let mut s = scene::load(&scene).unwrap();
    s.size = [w, h];
    let frame = reference::render(&s, &reference::Settings { view: scene::View::Normals, ..Default::default() }).unwrap();
    frame.write_png(&headless).unwrap();
    assert_eq!(rgb(&pair.join("reference.png")), rgb(&headless), "the panel's reference is the normals view at {w}x{h}");

    // `compare images` on the same pair writes the same maps the viewer showed.
    let maps = d.join("maps");
    let o = Command::new(env!("CARGO_BIN_EXE_compare"))
        .args(["images"])
        .arg(pair.join("realtime.png"))
        .arg(pair.join("reference.png"))
        .arg("--out")
        .arg(&maps)
        .output()
        .unwrap();
    assert!(o.status.code().is_some_and(|c| c == 0 || c == 1), "compare images: {}", text(&o.stderr));
    assert_eq!(shown, rgb(&maps.join("abs.png")), "the error display is compare images' abs.png");
    assert_eq!(rgb(&d.join("flip.png")), rgb(&maps.join("flip.png")), "the FLIP display is compare images' flip.png");
    assert_ne!(rgb(&d.join("flip.png")), shown, "R switched the display");
    std::fs::remove_dir_all(&d).ok();
}
