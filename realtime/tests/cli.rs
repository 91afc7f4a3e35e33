//! The `realtime` binary: its outputs, its exit codes and its error messages.

use std::path::PathBuf;
use std::process::{Command, Output};

fn realtime(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_realtime")).args(args).output().expect("run realtime")
}

fn dir(name: &str) -> PathBuf {
    let d = crate::util::out_dir().join("cli").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scene_path(name: &str) -> String {
    scene::assets_dir().join("scenes").join(format!("{name}.toml")).display().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn cli_render_writes_png_exr_masks_and_json() {
    let d = dir("render");
    let (png, exr, masks) = (d.join("f.png"), d.join("f.exr"), d.join("m.png"));
    let o = realtime(&[
        "render",
        &scene_path("stencil"),
        "--out",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
        "--masks",
        masks.to_str().unwrap(),
        "--size",
        "64x48",
        "--json",
    ]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height(), img.color()), (64, 48, image::ColorType::Rgb8));
    let m = image::open(&masks).unwrap();
    assert_eq!((m.width(), m.height(), m.color()), (64, 48, image::ColorType::Rgba8));
    assert!(std::fs::metadata(&exr).unwrap().len() > 1000, "EXR written");
    let record: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    assert_eq!(record["plan"]["size"], serde_json::json!([64, 48]));
    assert_eq!(record["plan"]["passes"][3]["name"], "halos");
}

#[test]
fn cli_plan_prints_the_table_without_rendering() {
    let o = realtime(&["render", &scene_path("lighting"), "--plan", "--shading", "flat", "--spot", "direct3d", "--blinn"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("compute pass: flat: per-face components (blinn, spot direct3d)"), "{out}");
    assert!(out.contains("Depth32Float (no stencil)"), "{out}");
}

#[test]
fn cli_missing_scene_exits_2_and_names_the_file() {
    let o = realtime(&["render", "/nonexistent/scene.toml", "--out", "/tmp/never.png"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/scene.toml"), "{}", stderr(&o));
}

#[test]
fn cli_invalid_scene_names_file_line_and_field() {
    let d = dir("invalid");
    let text = std::fs::read_to_string(scene_path("lighting")).unwrap().replace("blinn = false", "blinn = false\nbilnn = true");
    let path = d.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let o = realtime(&["render", path.to_str().unwrap(), "--out", d.join("x.png").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("bad.toml:") && e.contains("lighting.bilnn"), "{e}");
    assert!(!d.join("x.png").exists(), "no output for a bad scene");
}

#[test]
fn cli_unwritable_output_fails_before_rendering() {
    let o = realtime(&["render", &scene_path("stencil"), "--out", "/nonexistent-dir/frame.png"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("cannot write the frame /nonexistent-dir/frame.png"), "{e}");
}

#[test]
fn cli_one_file_for_two_outputs_is_refused_before_rendering() {
    let d = dir("cli-same-file");
    let f = d.join("f.png");
    let same = d.join(".").join("f.png");
    let o = realtime(&["render", &scene_path("stencil"), "--out", f.to_str().unwrap(), "--masks", same.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("--out and --masks both name") && e.contains("f.png"), "{e}");
    assert!(!f.exists(), "nothing is written");
}

#[test]
fn cli_lighting_options_on_a_scene_without_lighting_exit_2() {
    let o = realtime(&["render", &scene_path("stencil"), "--blinn", "--out", "/tmp/never.png"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no [lighting] block"), "{}", stderr(&o));
}

#[test]
fn cli_msaa_shows_in_the_plan_and_3_is_refused() {
    let o = realtime(&["render", &scene_path("lighting"), "--plan", "--msaa", "4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("msaa: 4 samples per pixel, colour resolved into a single-sample Rgba8Unorm"), "{out}");
    assert!(out.contains("pipeline  opaque: lit phong") && out.contains(" msaa4"), "{out}");
    let d = dir("msaa");
    let png = d.join("frame.png");
    let o = realtime(&["render", &scene_path("lighting"), "--size", "64x64", "--msaa", "3", "--out", png.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot draw with 3 samples per pixel (MSAA): use one of [1, 4]"), "{}", stderr(&o));
    assert!(!png.exists(), "no output for a refused sample count");
}

#[test]
fn cli_view_prints_its_plan_and_legend_and_refuses_msaa_and_unknown_names() {
    let o = realtime(&["render", &scene_path("stencil"), "--plan", "--view", "stencil"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("render pass 2: view stencil"), "the stencil view's second pass is in the plan: {out}");
    assert!(out.contains("stencil: bit 0 #ff0000: ally (ally)"), "the legend names each bit: {out}");
    let o = realtime(&["render", &scene_path("lighting"), "--plan", "--view", "normals"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("constants USE_BLINN=0 SPOT_MODEL=0 VIEW=3") && out.contains(" view normals"), "{out}");
    let d = dir("view");
    let png = d.join("frame.png");
    let o = realtime(&["render", &scene_path("lighting"), "--size", "32x32", "--view", "depth", "--msaa", "4", "--out", png.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("single-sample"), "{}", stderr(&o));
    assert!(!png.exists(), "no output for a refused view");
    let o = realtime(&["render", &scene_path("lighting"), "--view", "albedo", "--out", png.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown view \"albedo\"") && stderr(&o).contains("spot3"), "{}", stderr(&o));
}

#[test]
fn cli_plan_says_direct3d_without_spotlights_has_no_effect() {
    let d = dir("direct3d-off");
    // The copy sits elsewhere: its relative texture paths point back at the assets.
    let textures = scene::assets_dir().join("textures");
    let text = std::fs::read_to_string(scene_path("lighting"))
        .unwrap()
        .replace("direct3d = false", "direct3d = true")
        .replace("\"../textures/", &format!("\"{}/", textures.display()));
    let path = d.join("lighting.toml");
    std::fs::write(&path, text).unwrap();
    let o = realtime(&["render", path.to_str().unwrap(), "--plan"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "a Direct3D box with spotlights off is a valid scene: {}", stderr(&o));
    assert!(out.contains("spot off"), "{out}");
    assert!(out.contains("note: direct3d = true has no effect: spotlights are off"), "{out}");
    // With spotlights on the note goes and the model is Direct3D.
    let o = realtime(&["render", path.to_str().unwrap(), "--plan", "--spot", "direct3d"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && out.contains("spot direct3d") && !out.contains("has no effect"), "{out}");
}
