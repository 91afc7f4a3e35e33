//! The `compare` binary's exit codes: 0 within thresholds, 1 over them, 2 on an error, for both
//! `images` and `report`; the report of one small scene, its JSON and its page; and a pipe
//! closed early.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_compare"))
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn png(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) {
    let mut buf = vec![];
    for y in 0..h {
        for x in 0..w {
            buf.extend_from_slice(&f(x, y));
        }
    }
    image::save_buffer(path, &buf, w, h, image::ExtendedColorType::Rgb8).unwrap();
}

fn code(c: &mut Command) -> (i32, String) {
    let out = c.output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr))
}

#[test]
fn images_exit_codes_match_mismatch_error() {
    let d = temp("images");
    let (a, b, c, small) = (d.join("a.png"), d.join("b.png"), d.join("c.png"), d.join("small.png"));
    png(&a, 16, 8, |x, y| [x as u8 * 10, y as u8 * 20, 7]);
    png(&b, 16, 8, |x, y| [x as u8 * 10, y as u8 * 20, 7]);
    png(&c, 16, 8, |x, y| if (x, y) == (3, 4) { [255, 0, 0] } else { [x as u8 * 10, y as u8 * 20, 7] });
    png(&small, 8, 8, |_, _| [0; 3]);
    let maps = d.join("maps");
    let (rc, out) = code(bin().args(["images"]).arg(&a).arg(&b).arg("--out").arg(&maps));
    assert_eq!(rc, 0, "{out}");
    assert!(out.contains("inf"), "identical frames have infinite PSNR: {out}");
    for m in ["flip.png", "abs.png", "signed.exr"] {
        assert!(maps.join(m).exists(), "{m}");
    }
    let (rc, out) = code(bin().args(["images", "--json"]).arg(&c).arg(&a).arg("--out").arg(&maps));
    assert_eq!(rc, 1, "{out}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["regions"][0]["metrics"]["channels"][0]["max_at"], serde_json::json!([3, 4]));
    let (rc, out) = code(bin().args(["images"]).arg(&a).arg(&small).arg("--out").arg(&maps));
    assert_eq!(rc, 2, "size mismatch is an error: {out}");
    assert!(out.contains("size mismatch"), "{out}");
    let (rc, out) = code(bin().args(["images"]).arg(&a).arg(d.join("missing.png")).arg("--out").arg(&maps));
    assert_eq!(rc, 2, "{out}");
    let exr = maps.join("signed.exr");
    let (rc, out) = code(bin().args(["images"]).arg(&a).arg(&exr).arg("--out").arg(d.join("m2")));
    assert_eq!(rc, 2, "format mismatch is an error: {out}");
    assert!(out.contains("format mismatch"), "{out}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn report_exit_codes_and_outputs() {
    let d = temp("report");
    let stencil = scene::assets_dir().join("scenes/stencil.toml");
    let loose = d.join("loose.toml");
    std::fs::write(&loose, "[default]\nflip_mean = 1.0\n").unwrap();
    let strict = d.join("strict.toml");
    std::fs::write(&strict, "[default]\nflip_mean = -1.0\n").unwrap();
    let out = d.join("r");
    let (rc, log) = code(bin().arg("report").arg(&stencil).args(["--size", "96x96", "--gate"]).arg(&loose).arg("--out").arg(&out));
    assert_eq!(rc, 0, "{log}");
    assert!(log.contains("report: "), "the command says where the report is: {log}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let cases = json["cases"].as_array().unwrap();
    // The bundled scene's own case, then its debug views (an unlit scene: the geometric ones).
    let names: Vec<&str> = cases.iter().map(|c| c["case"]["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["default", "view-stencil", "view-depth", "view-normals", "view-ids"]);
    assert!(cases[0]["plans"]["realtime"].is_object() && cases[0]["plans"]["reference"].is_object(), "both plans are recorded");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for part in html.split("src=\"").skip(1) {
        let target = part.split('"').next().unwrap();
        assert!(out.join(target).exists(), "{target}");
    }

    let (rc, log) = code(bin().arg("report").arg(&stencil).args(["--size", "96x96", "--cases", "modes", "--gate"]).arg(&strict).arg("--out").arg(&out));
    assert_eq!(rc, 1, "{log}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["cases"].as_array().unwrap().len(), 1, "--cases modes: no debug views");
    assert!(log.contains("FAIL stencil/default: flip_mean"), "names the metric and case: {log}");

    let (rc, log) = code(bin().arg("report").arg(d.join("nope.toml")).args(["--size", "96x96", "--out"]).arg(&out));
    assert_eq!(rc, 2, "{log}");
    let (rc, log) = code(bin().arg("report").arg(&stencil).arg("--gate").arg(d.join("nope-thresholds.toml")).arg("--out").arg(&out));
    assert_eq!(rc, 2, "{log}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_pipe_closed_early_ends_the_process_quietly() {
    // `compare images … | head -1`: the reader goes away before the table is printed; the
    // process ends (SIGPIPE's default action) instead of panicking on the write's error.
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let d = temp("pipe");
    let (a, b) = (d.join("a.png"), d.join("b.png"));
    png(&a, 16, 8, |x, y| [x as u8 * 10, y as u8 * 20, 7]);
    png(&b, 16, 8, |x, _| [x as u8 * 12, 0, 7]);
    let mut child = bin().args(["images"]).arg(&a).arg(&b).arg("--out").arg(d.join("out")).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(out.status.signal() == Some(SIGPIPE) || out.status.code().is_some_and(|c| c == 0 || c == 1), "{:?}: {stderr}", out.status);
}

/// SIGPIPE's number (Linux, macOS).
const SIGPIPE: i32 = 13;
