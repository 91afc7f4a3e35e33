//! The interactive viewer, run as a person would: the `realtime view` binary in a real window
//! under Xvfb (lavapipe), driven by scripts, its saved frames and screenshots checked against
//! the headless renderer. Two viewer sessions serve all the window tests (each run costs a few
//! seconds of X server and device start-up); without `xvfb-run`, or when it cannot start, those
//! tests print `SKIPPED: …` and pass — unless `VERITY_REQUIRE_DISPLAY` is set (CI's `.ci/run`
//! sets it), where a missing display fails them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use scene::{CameraRig, Scene};

/// Saved frames must match the headless render of their scene file within this many 8-bit
/// steps per channel…
const TOLERANCE: u8 = 1;
/// …on at least this share of pixels (the rest is reported).
const MIN_SHARE: f64 = 0.9999;

fn dir(name: &str) -> PathBuf {
    let d = crate::util::out_dir().join("viewer").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scene_path(name: &str) -> String {
    scene::assets_dir().join("scenes").join(format!("{name}.toml")).display().to_string()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Whether `xvfb-run` is installed.
fn have_xvfb() -> bool {
    Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success())
}

/// Runs `realtime view ARGS --script script.txt` in `dir` under Xvfb. `None` (after printing
/// why) when Xvfb is missing or does not start.
fn view_under_xvfb(dir: &Path, script: &str, args: &[&str]) -> Option<Output> {
    if !have_xvfb() {
        realtime::viewer::skip_without_display("xvfb-run is not installed (Debian: apt-get install xvfb); the viewer needs a display");
        return None;
    }
    std::fs::write(dir.join("script.txt"), script).unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24", env!("CARGO_BIN_EXE_realtime"), "view"])
        .args(args)
        .args(["--script", "script.txt", "--report-frame-times"])
        .current_dir(dir)
        .output()
        .expect("run xvfb-run");
    let err = text(&out.stderr);
    if !out.status.success() && (err.contains("Xvfb failed to start") || err.contains("xvfb-run: error")) {
        realtime::viewer::skip_without_display(&format!("Xvfb did not start: {err}"));
        return None;
    }
    assert!(out.status.success(), "realtime view exited {:?}\nstdout:\n{}\nstderr:\n{err}", out.status.code(), text(&out.stdout));
    Some(out)
}

/// Session A: starts on the lighting scene, changes the shading in the panel, switches to the
/// stencil scene with T.
fn session_lighting() -> Option<&'static PathBuf> {
    static RUN: OnceLock<Option<PathBuf>> = OnceLock::new();
    RUN.get_or_init(|| {
        let d = dir("session-lighting");
        let script = "\
# The lighting scene as it starts, then Flat shading from the panel.
wait 2
save a-lighting.png
screenshot shot-lighting.png
set lighting.shading flat
save b-flat.png
# T: the stencil scene.
key T
save c-stencil.png
screenshot shot-stencil.png
quit
";
        view_under_xvfb(&d, script, &["--screenshot", "final.png"]).map(|o| {
            std::fs::write(d.join("stdout.txt"), &o.stdout).unwrap();
            d
        })
    })
    .as_ref()
}

/// Session B: starts on the stencil scene (named), walks forward, wheels into first person.
fn session_stencil() -> Option<&'static PathBuf> {
    static RUN: OnceLock<Option<PathBuf>> = OnceLock::new();
    RUN.get_or_init(|| {
        let d = dir("session-stencil");
        let script = "\
wait 1
save s0.png
key W hold 20
save s1.png
wheel 10
save s2.png
# Space captures the cursor; then the mouse turns the camera.
mouse 50 0
key Space
mouse 50 0
save s3.png
";
        view_under_xvfb(&d, script, &[&scene_path("stencil")]).map(|o| {
            std::fs::write(d.join("stdout.txt"), &o.stdout).unwrap();
            d
        })
    })
    .as_ref()
}

fn load_saved(d: &Path, name: &str) -> Scene {
    scene::load(&d.join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8()
}

/// Share of channels that differ by more than `TOLERANCE` (the pixel share, really: a pixel
/// counts once) between two images of the same size.
fn mismatching_pixels(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    assert_eq!(a.dimensions(), b.dimensions());
    a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0.iter()).any(|(x, y)| x.abs_diff(*y) > TOLERANCE)).count()
}

fn differing_pixels(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

/// The saved frame `png` against the headless render of the scene file saved with it.
fn assert_saved_frame_matches_headless(d: &Path, png: &str) {
    let toml = Path::new(png).with_extension("toml");
    let s = load_saved(d, toml.to_str().unwrap());
    let frame = crate::util::renderer().capture(&s, &realtime::CaptureOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let headless = d.join(format!("{}-headless.png", toml.file_stem().unwrap().to_string_lossy()));
    realtime::output::write_color_png(&headless, &frame.color).unwrap();
    let (a, b) = (rgb(&d.join(png)), rgb(&headless));
    assert_eq!(a.dimensions(), (s.size[0], s.size[1]), "{png}: the saved scene has the frame's size");
    let bad = mismatching_pixels(&a, &b);
    let total = (a.width() * a.height()) as usize;
    let share = 1.0 - bad as f64 / total as f64;
    assert!(
        share >= MIN_SHARE,
        "{png}: {bad} of {total} pixels differ by more than {TOLERANCE}/255 from `realtime render {}` ({:.4}% within, need {:.2}%)",
        toml.display(),
        share * 100.0,
        MIN_SHARE * 100.0
    );
}

#[test]
fn viewer_t_switches_to_the_next_scene() {
    let Some(d) = session_lighting() else { return };
    let (a, c) = (load_saved(d, "a-lighting.toml"), load_saved(d, "c-stencil.toml"));
    assert_eq!((a.name.as_str(), c.name.as_str()), ("lighting", "stencil"));
    let (fa, fc) = (rgb(&d.join("a-lighting.png")), rgb(&d.join("c-stencil.png")));
    let changed = differing_pixels(&fa, &fc);
    assert!(changed > (fa.width() * fa.height() / 4) as usize, "the stencil scene's frame differs from the lighting scene's ({changed} pixels)");
}

#[test]
fn viewer_panel_shading_change_shows_in_the_next_frame() {
    let Some(d) = session_lighting() else { return };
    let b = load_saved(d, "b-flat.toml");
    assert_eq!(b.lighting.as_ref().unwrap().shading, scene::Shading::Flat);
    assert_eq!(load_saved(d, "a-lighting.toml").lighting.unwrap().shading, scene::Shading::Phong);
    let changed = differing_pixels(&rgb(&d.join("a-lighting.png")), &rgb(&d.join("b-flat.png")));
    assert!(changed > 1000, "Flat shading changes the model's pixels ({changed} changed)");
}

#[test]
fn viewer_saved_frames_match_the_headless_render_lighting() {
    let Some(d) = session_lighting() else { return };
    for png in ["a-lighting.png", "b-flat.png", "c-stencil.png"] {
        assert_saved_frame_matches_headless(d, png);
    }
}

#[test]
fn viewer_screenshot_is_the_frame_with_the_panel_on_top() {
    let Some(d) = session_lighting() else { return };
    for (shot, saved) in [("shot-lighting.png", "a-lighting.png"), ("shot-stencil.png", "c-stencil.png")] {
        let (s, f) = (rgb(&d.join(shot)), rgb(&d.join(saved)));
        assert_eq!(s.dimensions(), f.dimensions(), "{shot}: the window is the frame's size");
        // Right of the panel, the window shows the frame byte for byte (the blit converts
        // nothing).
        let (w, h) = s.dimensions();
        let right: Vec<_> = (0..h).flat_map(|y| (w * 3 / 4..w).map(move |x| (x, y))).collect();
        let off = right.iter().filter(|&&(x, y)| s.get_pixel(x, y) != f.get_pixel(x, y)).count();
        assert_eq!(off, 0, "{shot}: {off} pixels right of the panel differ from the saved frame");
        // The panel covers the bottom left corner.
        let panel = (h - 200..h - 8).flat_map(|y| (8..280).map(move |x| (x, y))).filter(|&(x, y)| s.get_pixel(x, y) != f.get_pixel(x, y)).count();
        assert!(panel > 20_000, "{shot}: the panel is drawn ({panel} pixels differ from the frame)");
    }
    assert!(d.join("final.png").is_file(), "--screenshot writes the last window contents");
    let report = std::fs::read_to_string(d.join("stdout.txt")).unwrap();
    assert!(report.contains("frame times (all):") && report.contains("median"), "{report}");
}

#[test]
fn viewer_w_moves_the_camera_forward() {
    let Some(d) = session_stencil() else { return };
    let (s0, s1) = (load_saved(d, "s0.toml"), load_saved(d, "s1.toml"));
    let (CameraRig::Orbit { target: t0, .. }, CameraRig::Orbit { target: t1, .. }) = (s0.camera.rig, s1.camera.rig) else {
        panic!("orbit cameras expected: {:?} {:?}", s0.camera.rig, s1.camera.rig)
    };
    let f = s0.camera.forward();
    let moved = [t1[0] - t0[0], t1[1] - t0[1], t1[2] - t0[2]];
    let along = moved[0] * f.x + moved[2] * f.z;
    assert!(along > 0.5, "W for 20 frames moves the target forward: {t0:?} → {t1:?} (view direction {f})");
    assert!(moved[1].abs() < 1e-9, "W walks on the ground: {moved:?}");
    let player = s1.player.expect("the stencil scene has a player");
    assert_eq!(s1.objects[player].transform.translation, t1, "the player's model follows the camera");
    assert!(differing_pixels(&rgb(&d.join("s0.png")), &rgb(&d.join("s1.png"))) > 1000);
}

#[test]
fn viewer_wheel_reaches_first_person() {
    let Some(d) = session_stencil() else { return };
    let s2 = load_saved(d, "s2.toml");
    assert!(matches!(s2.camera.rig, CameraRig::Orbit { scroll_level: 1, .. }), "{:?}", s2.camera.rig);
    let player = s2.player.expect("player");
    assert!(!s2.objects[player].visible, "first person hides the player's model");
    assert!(load_saved(d, "s1.toml").objects[player].visible);
    assert!(differing_pixels(&rgb(&d.join("s1.png")), &rgb(&d.join("s2.png"))) > 1000);
}

#[test]
fn viewer_mouse_turns_the_camera_only_while_captured() {
    let Some(d) = session_stencil() else { return };
    let (s2, s3) = (load_saved(d, "s2.toml"), load_saved(d, "s3.toml"));
    let (CameraRig::Orbit { yaw: y2, pitch: p2, .. }, CameraRig::Orbit { yaw: y3, pitch: p3, .. }) = (s2.camera.rig, s3.camera.rig) else {
        panic!("orbit cameras expected")
    };
    // One 50-pixel motion counts (after Space), at 0.01 rad per pixel, to the right.
    let turned = (y2 - y3).rem_euclid(360.0);
    assert!((turned - 0.5f64.to_degrees()).abs() < 1e-9, "yaw {y2} → {y3}: turned {turned}°, expected 28.65°");
    assert_eq!(p2, p3);
}

#[test]
fn viewer_saved_frames_match_the_headless_render_stencil() {
    let Some(d) = session_stencil() else { return };
    for png in ["s0.png", "s1.png", "s2.png", "s3.png"] {
        assert_saved_frame_matches_headless(d, png);
    }
}

#[test]
fn viewer_without_a_display_exits_2_and_says_what_to_do() {
    let o = Command::new(env!("CARGO_BIN_EXE_realtime")).arg("view").env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").env_remove("WAYLAND_SOCKET").output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("DISPLAY") && e.contains("xvfb-run"), "{e}");
}

#[test]
fn viewer_bad_script_exits_2_and_names_the_line() {
    let d = dir("bad-script");
    std::fs::write(d.join("bad.txt"), "wait 1\njump 3\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_realtime")).args(["view", "--script"]).arg(d.join("bad.txt")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("bad.txt:2:") && e.contains("jump"), "{e}");
}
