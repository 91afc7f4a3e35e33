//! The command line: outputs written, clear errors with exit code 2.

use std::process::Command;

use crate::util::temp_dir;

fn reference() -> Command {
    Command::new(env!("CARGO_BIN_EXE_reference"))
}

fn scene_path(name: &str) -> String {
    scene::assets_dir().join("scenes").join(name).display().to_string()
}

#[test]
fn cli_render_writes_every_output() {
    let dir = temp_dir("cli");
    let p = |n: &str| dir.join(n).display().to_string();
    let out = reference()
        .args(["render", &scene_path("stencil.toml"), "--out", &p("f.png"), "--exr", &p("f.exr"), "--layers", &p("l.exr")])
        .args(["--masks", &p("m.png"), "--stats", &p("s.json"), "--size", "48x32", "--spp", "2", "--threads", "2"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["f.png", "f.exr", "l.exr", "m.png", "s.json"] {
        assert!(std::fs::metadata(dir.join(f)).is_ok_and(|m| m.len() > 0), "{f} not written");
    }
    let masks = scene::Image::load_png(&dir.join("m.png")).unwrap();
    assert_eq!((masks.width, masks.height), (48, 32));
    let stats: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
    assert_eq!(stats["settings"]["spp"], 2);
    assert_eq!(stats["settings"]["size"], serde_json::json!([48, 32]));
    assert!(stats["seconds"]["write"].as_f64().unwrap() > 0.0);
    assert_eq!(stats["settings"]["outputs"], serde_json::json!({"hdr": true, "layers": true, "masks": true, "specular": false}));
}

#[test]
fn cli_msaa_4_renders_the_gpu_pattern_and_records_it() {
    let dir = temp_dir("cli-msaa");
    let stats = dir.join("s.json");
    let out = reference()
        .args(["render", &scene_path("lighting.toml"), "--out"])
        .arg(dir.join("f.png"))
        .args(["--msaa", "4", "--size", "40x30", "--stats"])
        .arg(&stats)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("4x MSAA"), "the summary says so");
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(stats).unwrap()).unwrap();
    assert_eq!(s["settings"]["msaa"], 4);
    // Four samples per pixel, the colour alone: no centre sample.
    assert_eq!(s["rays"]["primary"], 4 * 40 * 30);
}

#[test]
fn cli_lighting_options_apply() {
    let dir = temp_dir("cli-lighting");
    let stats = dir.join("s.json");
    let out = reference()
        .args(["render", &scene_path("lighting.toml"), "--out"])
        .arg(dir.join("f.png"))
        .args(["--shading", "gouraud", "--blinn", "--spot", "direct3d", "--precision", "f32", "--size", "32x32", "--camera", "-1,2,4:0,0,0", "--stats"])
        .arg(&stats)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(stats).unwrap()).unwrap();
    assert_eq!(s["settings"]["shading"], "gouraud");
    assert_eq!(s["settings"]["spot"], "direct3d");
    assert_eq!(s["settings"]["blinn"], true);
    assert_eq!(s["settings"]["precision"], "f32");
    // Only the PNG was asked for: nothing else is computed.
    assert_eq!(s["settings"]["outputs"], serde_json::json!({"hdr": false, "layers": false, "masks": false, "specular": false}));
}

#[test]
fn cli_missing_scene_exits_2_naming_the_file() {
    let dir = temp_dir("cli-missing");
    let out = reference().args(["render", "/nonexistent/nowhere.toml", "--out"]).arg(dir.join("f.png")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/nowhere.toml"), "{err}");
    assert!(!dir.join("f.png").exists());
}

#[test]
fn cli_invalid_scene_exits_2_with_line_and_field() {
    let dir = temp_dir("cli-invalid");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "name = \"bad\"\nsize = [64, 64]\ncolour = 3\n").unwrap();
    let out = reference().args(["render"]).arg(&bad).arg("--out").arg(dir.join("f.png")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:3") && err.contains("colour"), "{err}");
}

#[test]
fn cli_unwritable_output_exits_2_before_rendering() {
    let out = reference().args(["render", &scene_path("stencil.toml"), "--out", "/nonexistent/dir/f.png"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/dir/f.png") && !err.contains("render"), "{err}");
}

#[test]
fn cli_one_file_for_two_outputs_exits_2_before_rendering() {
    let dir = temp_dir("cli-same-file");
    let f = dir.join("f.png");
    let out = reference().args(["render", &scene_path("stencil.toml"), "--out"]).arg(&f).arg("--layers").arg(dir.join("l.exr")).arg("--stats").arg(dir.join(".").join("f.png")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--out and --stats both name") && err.contains("f.png"), "{err}");
    assert!(!f.exists() && !dir.join("l.exr").exists(), "nothing is written");
}

#[test]
fn cli_bad_options_exit_2() {
    let dir = temp_dir("cli-bad");
    let f = dir.join("f.png").display().to_string();
    let cases: [&[&str]; 12] = [
        &["--msaa", "3"],
        &["--msaa", "4", "--spp", "2"],
        &["--msaa", "4", "--view", "depth"],
        &["--view", "albedo"],
        &["--view", "depth", "--spp", "2"],
        &["--spp", "0"],
        &["--spp", "x"],
        &["--shading", "toon"],
        &["--size", "0x10"],
        &["--camera", "1,2:3"],
        &["--threads", "0"],
        &["--blinn", "--phong-highlights"],
    ];
    for extra in cases {
        let out = reference().args(["render", &scene_path("lighting.toml"), "--out", &f]).args(extra).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    // Lighting options on a scene without lighting.
    let out = reference().args(["render", &scene_path("stencil.toml"), "--out", &f, "--shading", "flat"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [lighting] block"));
}

#[test]
fn cli_view_writes_the_view_prints_its_legend_and_records_it() {
    let dir = temp_dir("cli-view");
    let p = |n: &str| dir.join(n).display().to_string();
    let out = reference()
        .args(["render", &scene_path("stencil.toml"), "--out", &p("v.png"), "--stats", &p("s.json"), "--size", "64x64", "--view", "ids"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let legend = String::from_utf8_lossy(&out.stdout);
    assert!(legend.contains("ids: #") && legend.contains("rock (object 1)"), "{legend}");
    let stats: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
    assert_eq!(stats["settings"]["view"], "ids");
    // Every pixel is black or one of the objects' id colours.
    let img = scene::Image::load_png(&dir.join("v.png")).unwrap();
    let scene = scene::load(std::path::Path::new(&scene_path("stencil.toml"))).unwrap();
    let colours: Vec<[u8; 3]> = (0..=scene.objects.len() as u32).map(scene::view::id_color).collect();
    assert!(img.rgba.chunks_exact(4).all(|px| colours.iter().any(|c| c[..] == px[..3])), "only id colours");
}
